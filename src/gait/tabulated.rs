//! A gait given as tables (a CSV file, OpenSim `.mot`/`.sto`): each channel is a not-a-knot
//! spline over its own time base, so files with different time bases merge by interpolation;
//! angle rates are the splines' derivatives. One pass, or repeated as a periodic cycle.

use super::lowpass::{even_interval, zero_lag_lowpass};
use super::spline::Spline;
use super::{GaitSample, GaitSignal, LoadSpec};
use nalgebra::Vector3;

/// Loads (N, three splines) and hip angles (rad, three splines), with how to read the loads.
#[derive(Debug, Clone)]
pub struct TabulatedGait {
    /// `hip_force_x/y/z`, N.
    pub forces: [Spline; 3],
    /// `hip_flexion/adduction/rotation`, rad.
    pub angles: [Spline; 3],
    /// How the loads are read.
    pub spec: LoadSpec,
    /// Start and end of the data, s.
    pub span: (f64, f64),
    /// Repeat period if the gait is run as a cycle, s.
    pub period: Option<f64>,
}

/// Times from `a` to `b` (s, both included) at most 1 ms apart, evenly spaced: where the
/// trial checks look at a gait.
pub fn millisecond_times(a: f64, b: f64) -> impl Iterator<Item = f64> {
    let n = ((b - a) / 1e-3).ceil().max(1.0) as usize;
    (0..=n).map(move |k| a + (b - a) * k as f64 / n as f64)
}

/// `splines` low-pass filtered at `cutoff` Hz without lag and splined again on their knots;
/// `option` and `what` name them in the errors (uneven samples, a cutoff not below half the
/// rate).
fn lowpass_splines(splines: &mut [Spline; 3], cutoff: f64, option: &str, what: &str) -> Result<(), String> {
    for spline in splines.iter_mut() {
        let knots = spline.knots().to_vec();
        let interval = even_interval(&knots).map_err(|(low, high)| {
            format!("{option} needs evenly spaced {what} samples; their intervals run from {low} to {high} s")
        })?;
        let rate = 1.0 / interval;
        if !(cutoff > 0.0 && cutoff < 0.5 * rate) {
            return Err(format!(
                "{option} {cutoff} Hz must lie between 0 and half the {what} samples' rate, {} Hz",
                0.5 * rate
            ));
        }
        *spline = Spline::not_a_knot(&knots, &zero_lag_lowpass(&spline.knot_values(), interval, cutoff));
    }
    Ok(())
}

impl TabulatedGait {
    /// The three loads low-pass filtered at `cutoff` Hz without lag (`--lowpass-forces`,
    /// [`super::lowpass`]) and splined again on their knots. The load samples must be evenly
    /// spaced and the cutoff below half their rate; the error says which is not.
    pub fn lowpass_forces(&mut self, cutoff: f64) -> Result<(), String> {
        lowpass_splines(&mut self.forces, cutoff, "--lowpass-forces", "force")
    }

    /// The three hip angles low-pass filtered at `cutoff` Hz without lag (`--lowpass-angles`),
    /// as [`TabulatedGait::lowpass_forces`] filters the loads.
    pub fn lowpass_angles(&mut self, cutoff: f64) -> Result<(), String> {
        lowpass_splines(&mut self.angles, cutoff, "--lowpass-angles", "angle")
    }

    /// The hip angles' content above `cutoff` Hz, rad: for each angle the root mean square of
    /// its samples less their zero-lag low-pass at `cutoff` ([`super::lowpass`]), the largest
    /// of the three. `None` where an angle's samples are not evenly spaced or their rate is
    /// below four times the cutoff (the check then cannot tell noise from motion).
    pub fn angle_content_above(&self, cutoff: f64) -> Option<f64> {
        let mut largest: f64 = 0.0;
        for spline in &self.angles {
            let knots = spline.knots();
            let interval = even_interval(knots).ok()?;
            if 1.0 / interval < 4.0 * cutoff {
                return None;
            }
            let values = spline.knot_values();
            let smooth = zero_lag_lowpass(&values, interval, cutoff);
            let square: f64 = values.iter().zip(&smooth).map(|(v, s)| (v - s) * (v - s)).sum();
            largest = largest.max((square / values.len() as f64).sqrt());
        }
        Some(largest)
    }

    /// Time inside the data: shifted into the first period when the gait repeats.
    fn local_time(&self, t: f64) -> f64 {
        match self.period {
            Some(p) => self.span.0 + (t - self.span.0).rem_euclid(p),
            None => t,
        }
    }

    /// The load magnitude |F| at `t` (inside the data), N: the same in every frame and sign
    /// convention.
    pub fn load_magnitude(&self, t: f64) -> f64 {
        let f = [
            self.forces[0].value(t),
            self.forces[1].value(t),
            self.forces[2].value(t),
        ];
        (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
    }

    /// Duration of the data, s.
    pub fn duration(&self) -> f64 {
        self.span.1 - self.span.0
    }

    /// Relative mismatch between the first and the last sample of the six channels: a measure
    /// of how periodic the data are (0 for a closed cycle).
    pub fn closure_mismatch(&self) -> f64 {
        let (a, b) = self.span;
        self.forces
            .iter()
            .chain(self.angles.iter())
            .map(|s| {
                let range = (0..=100)
                    .map(|k| s.value(a + (b - a) * k as f64 / 100.0))
                    .fold((f64::MAX, f64::MIN), |r, v| (r.0.min(v), r.1.max(v)));
                (s.value(b) - s.value(a)).abs() / (range.1 - range.0).max(1e-12)
            })
            .fold(0.0, f64::max)
    }
}

impl GaitSignal for TabulatedGait {
    fn sample(&self, t: f64) -> GaitSample {
        let u = self.local_time(t);
        GaitSample {
            load: Vector3::new(
                self.forces[0].value(u),
                self.forces[1].value(u),
                self.forces[2].value(u),
            ),
            angles: std::array::from_fn(|k| self.angles[k].value(u)),
            rates: std::array::from_fn(|k| self.angles[k].derivative(u)),
        }
    }

    fn load_spec(&self) -> LoadSpec {
        self.spec
    }

    fn period(&self) -> Option<f64> {
        self.period
    }

    fn clone_box(&self) -> Box<dyn GaitSignal> {
        Box::new(self.clone())
    }
}
