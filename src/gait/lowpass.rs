//! A zero-lag low-pass filter for recorded forces (`--lowpass-forces`): a second-order
//! Butterworth section (bilinear transform, cutoff prewarped) run forward and then backward
//! over the samples, the fourth-order zero-lag filter of gait analysis. Its magnitude is exactly
//! `1 / (1 + (tan(pi f / f_s) / tan(pi f_c / f_s))^4)`, 1/2 at the cutoff, and it shifts no
//! phase. Recorded forces with noise above about 200 Hz drive the head's swing in the cup
//! (docs/coupling.md, "The head's swing in the cup"); filtered below 20-50 Hz they keep the
//! hip's loading and lose the noise.
//!
//! The ends are padded by the odd reflection of the samples about the end values (`6 f_s /
//! f_c` samples, 27 time constants `sqrt(2) / (2 pi f_c)` of the section), and each pass starts
//! at rest on its first padded value, so that a constant and a straight line pass unchanged and
//! the ends carry no transient.

use crate::math::PortableMath;
use std::f64::consts::{PI, SQRT_2};

/// Largest spread of the sample intervals around their mean that counts as evenly spaced, 1.
pub const EVEN_SPACING: f64 = 0.01;

/// The coefficients `b0, b1, b2, a1, a2` of the second-order Butterworth low-pass section with
/// cutoff `cutoff` (Hz) at the sample rate `rate` (Hz), unit gain at 0 Hz.
fn section(cutoff: f64, rate: f64) -> [f64; 5] {
    let k = (PI * cutoff / rate).tan_p();
    let norm = 1.0 / (1.0 + SQRT_2 * k + k * k);
    let b0 = k * k * norm;
    [
        b0,
        2.0 * b0,
        b0,
        2.0 * (k * k - 1.0) * norm,
        (1.0 - SQRT_2 * k + k * k) * norm,
    ]
}

/// One pass of the section over `x` in place, starting at rest on `x[0]`.
fn pass(x: &mut [f64], [b0, b1, b2, a1, a2]: [f64; 5]) {
    let (mut x1, mut x2) = (x[0], x[0]);
    let (mut y1, mut y2) = (x[0], x[0]);
    for v in x.iter_mut() {
        let y = b0 * *v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
        (x2, x1, y2, y1) = (x1, *v, y1, y);
        *v = y;
    }
}

/// The mean interval of `times` (s) if they are evenly spaced (every interval within
/// [`EVEN_SPACING`] of the mean), else the smallest and largest interval.
pub fn even_interval(times: &[f64]) -> Result<f64, (f64, f64)> {
    let intervals = times.windows(2).map(|w| w[1] - w[0]);
    let (low, high) = intervals
        .clone()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| (l.min(d), h.max(d)));
    let mean = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    if (high - mean).abs() <= EVEN_SPACING * mean && (mean - low).abs() <= EVEN_SPACING * mean {
        Ok(mean)
    } else {
        Err((low, high))
    }
}

/// `values` sampled every `interval` s, low-pass filtered at `cutoff` Hz without lag. The
/// cutoff must lie below half the sample rate.
pub fn zero_lag_lowpass(values: &[f64], interval: f64, cutoff: f64) -> Vec<f64> {
    let rate = 1.0 / interval;
    assert!(
        cutoff > 0.0 && cutoff < 0.5 * rate,
        "the cutoff lies below half the sample rate"
    );
    let n = values.len();
    if n < 2 {
        return values.to_vec();
    }
    let pad = ((6.0 * rate / cutoff).ceil() as usize).min(n - 1);
    let (first, last) = (values[0], values[n - 1]);
    let mut x: Vec<f64> = (1..=pad).rev().map(|i| 2.0 * first - values[i]).collect();
    x.extend_from_slice(values);
    x.extend((1..=pad).map(|i| 2.0 * last - values[n - 1 - i]));
    let coefficients = section(cutoff, rate);
    pass(&mut x, coefficients);
    x.reverse();
    pass(&mut x, coefficients);
    x.reverse();
    x[pad..pad + n].to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Amplitude and phase (rad) of `y` against `sin(2 pi f t)` over the middle half.
    fn fit(y: &[f64], f: f64, interval: f64) -> (f64, f64) {
        let n = y.len();
        let (mut s, mut c) = (0.0, 0.0);
        let range = n / 4..3 * n / 4;
        let count = range.len() as f64;
        for i in range {
            let w = 2.0 * PI * f * i as f64 * interval;
            s += y[i] * w.sin();
            c += y[i] * w.cos();
        }
        let (s, c) = (2.0 * s / count, 2.0 * c / count);
        (s.hypot(c), c.atan2(s))
    }

    /// A sinusoid comes out scaled by the closed-form magnitude of the zero-lag Butterworth
    /// filter and without a phase shift, below, at and above the cutoff.
    #[test]
    fn a_sinusoid_is_scaled_by_the_butterworth_magnitude_without_lag() {
        let (interval, cutoff) = (1e-3, 30.0);
        let k = (PI * cutoff * interval).tan();
        for f in [3.0, 15.0, 30.0, 60.0, 120.0] {
            // Whole periods over the middle half of 4 s.
            let x: Vec<f64> = (0..4000).map(|i| (2.0 * PI * f * i as f64 * interval).sin()).collect();
            let (gain, phase) = fit(&zero_lag_lowpass(&x, interval, cutoff), f, interval);
            let expected = 1.0 / (1.0 + ((PI * f * interval).tan() / k).powi(4));
            assert!(
                (gain - expected).abs() < 1e-3 * expected.max(1e-2),
                "{f} Hz: {gain} against {expected}"
            );
            assert!(phase.abs() < 1e-3 || gain < 1e-3, "{f} Hz: phase {phase}");
        }
    }

    /// A constant and a straight line pass unchanged, to round-off: the padding and the start at
    /// rest leave the ends without a transient.
    #[test]
    fn constants_and_lines_pass_unchanged() {
        let line: Vec<f64> = (0..500).map(|i| 800.0 + 2.5 * i as f64).collect();
        let out = zero_lag_lowpass(&line, 5e-3, 20.0);
        for (a, b) in out.iter().zip(&line) {
            assert!((a - b).abs() < 1e-9 * b.abs(), "{a} against {b}");
        }
        assert_eq!(zero_lag_lowpass(&[5.0; 40], 5e-3, 20.0), vec![5.0; 40]);
    }

    /// Even spacing within 1% of the mean interval; a gap is named by its interval.
    #[test]
    fn uneven_samples_are_told_apart() {
        let even: Vec<f64> = (0..100).map(|i| 0.1 + i as f64 * 5e-3).collect();
        assert!((even_interval(&even).unwrap() - 5e-3).abs() < 1e-15);
        let mut gap = even.clone();
        for t in gap.iter_mut().skip(50) {
            *t += 5e-3;
        }
        assert_eq!(even_interval(&gap).map_err(|(_, high)| (high * 1e3).round()), Err(10.0));
    }
}
