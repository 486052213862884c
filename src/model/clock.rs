//! The wear sample clock (docs/model.md section 5): the run is cut into intervals of `dt_w`, each
//! represented by one sample at its midpoint with its length as weight.

/// One sample: its time and weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Midpoint of the interval, s.
    pub time: f64,
    /// Length of the interval, s.
    pub weight: f64,
}

/// Hands out the samples in order; the end of the run, when known, shortens the last one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SampleClock {
    start: f64,
    interval: f64,
    end: Option<f64>,
    next: u64,
}

impl SampleClock {
    /// The first sample's time, s.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Samples of `interval` s from `start` s, up to `end` s if known.
    pub fn new(start: f64, interval: f64, end: Option<f64>) -> SampleClock {
        SampleClock {
            start,
            interval,
            end,
            next: 0,
        }
    }

    /// The next sample, if its midpoint is at or before `reach` (s); advances the clock.
    pub fn next_until(&mut self, reach: f64) -> Option<Sample> {
        let lo = self.start + self.next as f64 * self.interval;
        let mut hi = self.start + (self.next + 1) as f64 * self.interval;
        if let Some(end) = self.end {
            let slack = 1e-9 * self.interval;
            if lo >= end - slack {
                return None;
            }
            if hi > end - slack {
                hi = end;
            }
        }
        let sample = Sample {
            time: 0.5 * (lo + hi),
            weight: hi - lo,
        };
        if sample.time > reach {
            return None;
        }
        self.next += 1;
        Some(sample)
    }

    /// Number of samples handed out so far.
    pub fn count(&self) -> u64 {
        self.next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_cover_the_run_and_the_last_interval_is_partial() {
        let mut clock = SampleClock::new(0.0, 1e-4, Some(1.10005));
        let mut total = 0.0;
        let mut last = Sample { time: 0.0, weight: 0.0 };
        while let Some(s) = clock.next_until(f64::INFINITY) {
            total += s.weight;
            last = s;
        }
        assert_eq!(clock.count(), 11001);
        assert!((total - 1.10005).abs() < 1e-12);
        assert!((last.weight - 5e-5).abs() < 1e-12);
        assert!((last.time - 1.100025).abs() < 1e-12);
    }

    #[test]
    fn a_whole_number_of_intervals_gives_no_sliver() {
        let mut clock = SampleClock::new(0.0, 1e-4, Some(1.1));
        let mut n = 0;
        while let Some(s) = clock.next_until(f64::INFINITY) {
            assert!((s.weight - 1e-4).abs() < 1e-12);
            n += 1;
        }
        assert_eq!(n, 11000);
    }

    #[test]
    fn samples_wait_for_their_midpoint() {
        let mut clock = SampleClock::new(0.0, 1e-4, None);
        assert!(clock.next_until(4.9e-5).is_none());
        assert!(clock.next_until(5e-5).is_some());
        assert!(clock.next_until(1.4e-4).is_none());
    }
}
