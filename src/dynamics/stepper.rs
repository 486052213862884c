//! Embedded Runge-Kutta 4(5) of Dormand & Prince with its 4th-order dense output (Hairer,
//! Norsett & Wanner, Solving ODEs I, section II.5-6). The stepper owns only fixed-size
//! arrays: nothing is allocated per step.
//!
//! Error control (docs/model.md section 3): the scaled RMS of `err_i / (atol_i + rtol max|y_i|)`;
//! a step is accepted when it is at most 1. `min_step` is a failure threshold, not a floor.

use crate::math::PortableMath;
use serde::{Deserialize, Serialize};

/// A first-order system `y' = f(t, y)` of dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// The derivative `f(t, y)`.
    fn derivative(&self, t: f64, y: &[f64; N]) -> [f64; N];
}

/// Settings of the error control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "[f64; N]: Serialize", deserialize = "[f64; N]: Deserialize<'de>"))]
pub struct StepperSettings<const N: usize> {
    /// Relative tolerance, 1.
    pub rtol: f64,
    /// Absolute tolerance per component, in the component's unit.
    pub atol: [f64; N],
    /// Failure threshold of the step size, s.
    pub min_step: f64,
    /// Largest step, s.
    pub max_step: f64,
}

/// Why a step could not be taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The error control asked for a step below `min_step`.
    StepTooSmall {
        /// Time at which it happened, s.
        t: f64,
        /// The step size the error control asked for, s.
        h: f64,
    },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::StepTooSmall { t, h } => write!(
                f,
                "the integrator needed a step of {h:.3e} s at t = {t:.9} s, below min_step; the contact is too stiff for the tolerance, or the input jumps"
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// The last accepted step and its dense-output coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "[[f64; N]; 5]: Serialize",
    deserialize = "[[f64; N]; 5]: Deserialize<'de>"
))]
pub struct DenseStep<const N: usize> {
    /// Start of the step, s.
    pub t0: f64,
    /// Length of the step, s.
    pub h: f64,
    coefficients: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// End of the step, s.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolated state at `t` inside the step (4th-order continuous extension).
    pub fn eval(&self, t: f64) -> [f64; N] {
        let theta = if self.h > 0.0 { (t - self.t0) / self.h } else { 0.0 };
        let theta1 = 1.0 - theta;
        let c = &self.coefficients;
        std::array::from_fn(|i| c[0][i] + theta * (c[1][i] + theta1 * (c[2][i] + theta * (c[3][i] + theta1 * c[4][i]))))
    }
}

// Dormand-Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The integrator state: time, state vector, the derivative there (FSAL), the proposed next
/// step and the last accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(bound(
    serialize = "[f64; N]: Serialize, [[f64; N]; 5]: Serialize",
    deserialize = "[f64; N]: Deserialize<'de>, [[f64; N]; 5]: Deserialize<'de>"
))]
pub struct Stepper<const N: usize> {
    /// Current time, s.
    pub t: f64,
    /// Current state.
    pub y: [f64; N],
    k1: [f64; N],
    h_next: f64,
    settings: StepperSettings<N>,
    last: DenseStep<N>,
    accepted: u64,
    rejected: u64,
}

fn combine<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    std::array::from_fn(|i| y[i] + h * terms.iter().map(|(a, k)| a * k[i]).sum::<f64>())
}

impl<const N: usize> Stepper<N> {
    /// A stepper at `(t, y)`; `sys` gives the first derivative.
    pub fn new(sys: &impl OdeSystem<N>, t: f64, y: [f64; N], settings: StepperSettings<N>) -> Self {
        let k1 = sys.derivative(t, &y);
        let mut stepper = Stepper {
            t,
            y,
            k1,
            h_next: 0.0,
            settings,
            last: DenseStep {
                t0: t,
                h: 0.0,
                coefficients: [y, [0.0; N], [0.0; N], [0.0; N], [0.0; N]],
            },
            accepted: 0,
            rejected: 0,
        };
        stepper.h_next = stepper.initial_step(sys);
        stepper
    }

    /// The last accepted step (a zero-length step at the start).
    pub fn last_step(&self) -> &DenseStep<N> {
        &self.last
    }

    /// Numbers of accepted and rejected steps so far.
    pub fn step_counts(&self) -> (u64, u64) {
        (self.accepted, self.rejected)
    }

    /// Hairer's starting step: `0.01 |y|/|f|`, refined by one Euler trial, capped.
    fn initial_step(&self, sys: &impl OdeSystem<N>) -> f64 {
        let scale: [f64; N] = std::array::from_fn(|i| self.settings.atol[i] + self.settings.rtol * self.y[i].abs());
        let norm = |v: &[f64; N]| (v.iter().zip(&scale).map(|(a, s)| (a / s).powi(2)).sum::<f64>() / N as f64).sqrt();
        let (d0, d1) = (norm(&self.y), norm(&self.k1));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(self.settings.max_step);
        let y1 = combine(&self.y, h0, &[(1.0, &self.k1)]);
        let k = sys.derivative(self.t + h0, &y1);
        let diff: [f64; N] = std::array::from_fn(|i| k[i] - self.k1[i]);
        let d2 = norm(&diff) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf_p(0.2)
        };
        (100.0 * h0).min(h1).min(self.settings.max_step)
    }

    /// Takes one accepted step, no further than `t_limit` if given (landing on it exactly),
    /// retrying rejected trials with smaller steps.
    pub fn step(&mut self, sys: &impl OdeSystem<N>, t_limit: Option<f64>) -> Result<(), StepError> {
        let mut h = self.h_next.min(self.settings.max_step);
        let mut rejected_once = false;
        loop {
            let mut lands = false;
            if let Some(limit) = t_limit {
                let remaining = limit - self.t;
                if h >= remaining * (1.0 - 1e-12) {
                    h = remaining;
                    lands = true;
                }
            }
            let (y1, k7, err, coefficients) = self.trial(sys, h);
            if err <= 1.0 {
                let growth = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf_p(-0.2)).clamp(0.2, 5.0)
                };
                let growth = if rejected_once { growth.min(1.0) } else { growth };
                self.last = DenseStep {
                    t0: self.t,
                    h,
                    coefficients,
                };
                self.t = if lands {
                    t_limit.unwrap_or(self.t + h)
                } else {
                    self.t + h
                };
                self.y = y1;
                self.k1 = k7;
                if !lands {
                    self.h_next = (h * growth).min(self.settings.max_step);
                }
                self.accepted += 1;
                return Ok(());
            }
            self.rejected += 1;
            rejected_once = true;
            let shrink = if err.is_finite() {
                (0.9 * err.powf_p(-0.2)).clamp(0.2, 1.0)
            } else {
                0.2
            };
            h *= shrink;
            if h < self.settings.min_step {
                return Err(StepError::StepTooSmall { t: self.t, h });
            }
        }
    }

    /// Returns to the start of the last accepted step (to integrate again up to an event
    /// inside it, without the stages that lay beyond the event).
    pub fn rewind(&mut self, sys: &impl OdeSystem<N>) {
        self.t = self.last.t0;
        self.y = self.last.coefficients[0];
        self.k1 = sys.derivative(self.t, &self.y);
        self.h_next = self.last.h;
    }

    /// Re-evaluates the derivative at the current state (after the system changed, e.g. an
    /// input set by a host).
    pub fn refresh(&mut self, sys: &impl OdeSystem<N>) {
        self.k1 = sys.derivative(self.t, &self.y);
    }

    #[allow(clippy::type_complexity)]
    fn trial(&self, sys: &impl OdeSystem<N>, h: f64) -> ([f64; N], [f64; N], f64, [[f64; N]; 5]) {
        let (t, y, k1) = (self.t, &self.y, &self.k1);
        let k2 = sys.derivative(t + C2 * h, &combine(y, h, &[(A21, k1)]));
        let k3 = sys.derivative(t + C3 * h, &combine(y, h, &[(A31, k1), (A32, &k2)]));
        let k4 = sys.derivative(t + C4 * h, &combine(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]));
        let k5 = sys.derivative(
            t + C5 * h,
            &combine(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
        );
        let k6 = sys.derivative(
            t + h,
            &combine(y, h, &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]),
        );
        let y1 = combine(y, h, &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
        let k7 = sys.derivative(t + h, &y1);
        let mut sum = 0.0;
        for i in 0..N {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = self.settings.atol[i] + self.settings.rtol * y[i].abs().max(y1[i].abs());
            sum += (e / scale).powi(2);
        }
        let err = (sum / N as f64).sqrt();
        let err = if err.is_finite() && y1.iter().all(|v| v.is_finite()) {
            err
        } else {
            f64::INFINITY
        };
        let coefficients = [
            *y,
            std::array::from_fn(|i| y1[i] - y[i]),
            std::array::from_fn(|i| h * k1[i] - (y1[i] - y[i])),
            std::array::from_fn(|i| (y1[i] - y[i]) - h * k7[i] - (h * k1[i] - (y1[i] - y[i]))),
            std::array::from_fn(|i| h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])),
        ];
        (y1, k7, err, coefficients)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = -y as a first-order system: y = (cos t, -sin t).
    struct Oscillator;
    impl OdeSystem<2> for Oscillator {
        fn derivative(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
            [y[1], -y[0]]
        }
    }

    fn settings(rtol: f64) -> StepperSettings<2> {
        StepperSettings {
            rtol,
            atol: [rtol; 2],
            min_step: 1e-12,
            max_step: 1.0,
        }
    }

    /// Fixed steps: the global error falls as h^5; the dense output's as h^5 too (local
    /// h^5 of the 4th-order extension).
    #[test]
    fn convergence_order_is_five_with_fixed_steps() {
        let errors: Vec<(f64, f64)> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&h| {
                let mut s = Stepper::new(&Oscillator, 0.0, [1.0, 0.0], settings(1e3));
                s.h_next = h;
                s.settings.max_step = h;
                let mut dense_err: f64 = 0.0;
                while s.t < 2.0 - 1e-12 {
                    s.step(&Oscillator, Some(2.0)).unwrap();
                    let mid = s.last_step().t0 + 0.37 * s.last_step().h;
                    dense_err = dense_err.max((s.last_step().eval(mid)[0] - mid.cos()).abs());
                }
                (
                    ((s.y[0] - 2f64.cos()).powi(2) + (s.y[1] + 2f64.sin()).powi(2)).sqrt(),
                    dense_err,
                )
            })
            .collect();
        for w in errors.windows(2) {
            let order = (w[0].0 / w[1].0).log2();
            assert!((order - 5.0).abs() < 0.4, "step order {order}: {errors:?}");
            let dense_order = (w[0].1 / w[1].1).log2();
            assert!(dense_order > 4.5, "dense order {dense_order}");
        }
    }

    #[test]
    fn adaptive_error_follows_tolerance_and_lands_exactly() {
        let mut previous = f64::MAX;
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let mut s = Stepper::new(&Oscillator, 0.0, [1.0, 0.0], settings(rtol));
            while s.t < 10.0 {
                s.step(&Oscillator, Some(10.0)).unwrap();
            }
            assert_eq!(s.t, 10.0);
            let err = (s.y[0] - 10f64.cos()).abs();
            assert!(err < 100.0 * rtol, "rtol {rtol}: err {err}");
            assert!(err < previous);
            previous = err;
        }
    }

    #[test]
    fn too_small_a_step_is_an_error() {
        struct Blowup;
        impl OdeSystem<1> for Blowup {
            fn derivative(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
                [y[0] * y[0]]
            }
        }
        let mut s = Stepper::new(
            &Blowup,
            0.0,
            [1.0],
            StepperSettings {
                rtol: 1e-8,
                atol: [1e-8],
                min_step: 1e-6,
                max_step: 0.1,
            },
        );
        let result = (0..100_000).try_for_each(|_| s.step(&Blowup, None));
        assert!(matches!(result, Err(StepError::StepTooSmall { .. })), "{result:?}");
        // y = 1/(1 - t) blows up at t = 1: the stepper gives up just before.
        assert!(s.t > 0.99 && s.t < 1.001 && s.y[0] > 1e3, "t = {}, y = {}", s.t, s.y[0]);
    }
}
