//! Strides of a recorded trial: heel strikes found in the hip load, so that a trial of several
//! strides is annualised per stride (docs/studies.md, "Strides of a trial").
//!
//! A heel strike of the simulated side is where the hip load magnitude rises steeply from its
//! swing level to its stance level. The detector samples |F| every [`SAMPLE_INTERVAL`] over
//! the data, takes the swing level as the 5th percentile and the stance level as the 95th,
//! and marks an upward crossing of 40% of the way between them; it re-arms only after the
//! load has fallen below 20% of the way (the swing), so the mid-stance dip and sensor noise
//! never mark a second strike. Strikes closer than [`MIN_STRIDE`] to the one before are
//! ignored. |F| does not depend on the frame or the sign convention of the force columns.

use super::tabulated::{millisecond_times, TabulatedGait};

/// Largest spacing of the load samples the detector looks at ([`millisecond_times`]), s.
pub const SAMPLE_INTERVAL: f64 = 1e-3;
/// Shortest stride the detector accepts (a fast run's stride is about 0.6 s), s.
pub const MIN_STRIDE: f64 = 0.35;
/// Where a strike is marked: this share of the way from the swing to the stance level, 1.
const STRIKE_LEVEL: f64 = 0.4;
/// Where the detector re-arms: this share of the way from the swing to the stance level, 1.
const REARM_LEVEL: f64 = 0.2;

/// The heel strikes found in a trial's data.
#[derive(Debug, Clone, PartialEq)]
pub struct Strikes {
    /// Times of the heel strikes, s, increasing.
    pub times: Vec<f64>,
}

impl Strikes {
    /// Median time between consecutive strikes (the trial's stride time), s; `None` with
    /// fewer than two strikes.
    pub fn stride_time(&self) -> Option<f64> {
        let mut gaps: Vec<f64> = self.times.windows(2).map(|w| w[1] - w[0]).collect();
        if gaps.is_empty() {
            return None;
        }
        gaps.sort_by(f64::total_cmp);
        Some(gaps[gaps.len() / 2])
    }

    /// The whole strides inside `[from, to]`: pairs of consecutive strikes both inside, s.
    pub fn whole_strides(&self, from: f64, to: f64) -> Vec<(f64, f64)> {
        self.times
            .windows(2)
            .filter(|w| w[0] >= from && w[1] <= to)
            .map(|w| (w[0], w[1]))
            .collect()
    }
}

/// The value at quantile `q` in [0, 1] of `values` (sorted copy, nearest rank).
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The heel strikes in the load magnitude `load` sampled at `times` (same length, increasing).
pub fn strikes_of_load(times: &[f64], load: &[f64]) -> Strikes {
    let mut strikes = Vec::new();
    if load.len() < 3 {
        return Strikes { times: strikes };
    }
    let (swing, stance) = (quantile(load, 0.05), quantile(load, 0.95));
    let range = stance - swing;
    if range.is_nan() || range <= 1e-9 * stance.abs().max(1.0) {
        return Strikes { times: strikes };
    }
    let strike = swing + STRIKE_LEVEL * range;
    let rearm = swing + REARM_LEVEL * range;
    let mut armed = false;
    for k in 1..load.len() {
        if load[k] < rearm {
            armed = true;
        }
        if armed && load[k - 1] < strike && load[k] >= strike {
            let share = (strike - load[k - 1]) / (load[k] - load[k - 1]);
            let t = times[k - 1] + share * (times[k] - times[k - 1]);
            if strikes.last().is_none_or(|last: &f64| t - last >= MIN_STRIDE) {
                strikes.push(t);
            }
            armed = false;
        }
    }
    Strikes { times: strikes }
}

/// The heel strikes of a tabulated trial over its whole data span.
pub fn strikes(gait: &TabulatedGait) -> Strikes {
    let times: Vec<f64> = millisecond_times(gait.span.0, gait.span.1).collect();
    let load: Vec<f64> = times.iter().map(|&t| gait.load_magnitude(t)).collect();
    strikes_of_load(&times, &load)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::builtin::{BuiltinWalking, WALKING_PERIOD};

    fn builtin_load(from: f64, to: f64) -> (Vec<f64>, Vec<f64>) {
        let n = ((to - from) / SAMPLE_INTERVAL).round() as usize;
        let times: Vec<f64> = (0..=n).map(|k| from + k as f64 * SAMPLE_INTERVAL).collect();
        let load = times
            .iter()
            .map(|t| BuiltinWalking::load_percent_bw((t / WALKING_PERIOD).rem_euclid(1.0)))
            .collect();
        (times, load)
    }

    #[test]
    fn the_builtin_cycle_strikes_once_a_period_at_the_same_phase() {
        let (t, load) = builtin_load(-0.55, 4.0 * WALKING_PERIOD + 0.55);
        let s = strikes_of_load(&t, &load);
        assert_eq!(s.times.len(), 5, "{:?}", s.times);
        let phase = s.times[0].rem_euclid(WALKING_PERIOD);
        // The strike lies on the rise of the first load peak (centre 0.15 of the cycle).
        assert!(
            phase > 0.05 * WALKING_PERIOD && phase < 0.15 * WALKING_PERIOD,
            "{phase}"
        );
        for w in s.times.windows(2) {
            assert!((w[1] - w[0] - WALKING_PERIOD).abs() < 1e-6, "{:?}", s.times);
        }
        assert!((s.stride_time().unwrap() - WALKING_PERIOD).abs() < 1e-6);
        assert_eq!(s.whole_strides(0.0, 4.0 * WALKING_PERIOD + 0.55).len(), 4);
    }

    #[test]
    fn noise_and_the_mid_stance_dip_mark_no_second_strike() {
        let (t, mut load) = builtin_load(0.0, 3.0 * WALKING_PERIOD);
        // Deterministic noise of 5% of the stance level.
        let mut x = 12345u64;
        for v in &mut load {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            *v += 12.0 * (((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5);
        }
        let s = strikes_of_load(&t, &load);
        assert_eq!(s.times.len(), 3, "{:?}", s.times);
    }

    #[test]
    fn a_flat_load_has_no_strikes() {
        let t: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
        assert!(strikes_of_load(&t, &vec![800.0; 1000]).times.is_empty());
        assert_eq!(Strikes { times: vec![1.0] }.stride_time(), None);
    }
}
