//! Inputs set by a host at communication points (the FMU's six inputs): held over a step, or
//! extrapolated by the Taylor polynomial of the time derivatives the host gives, orders 1 to 3
//! (docs/interface.md; docs/coupling.md, "How a host should feed the FMU").

use super::{GaitSample, GaitSignal, LoadSpec};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Number of host inputs: three load components (N) and three hip angles (rad).
pub const HOST_INPUTS: usize = 6;

/// Highest order of the input derivatives a host may give (`fmi2SetRealInputDerivatives`):
/// a cubic over the step, so that a host can hand over its spline's piece, value and slope
/// continuous at communication points.
pub const MAX_INPUT_ORDER: usize = 3;

/// Time derivatives of the six inputs at a communication point, `[input][order - 1]`, orders 1
/// to [`MAX_INPUT_ORDER`] (N/s^k for the loads, rad/s^k for the angles).
pub type InputDerivatives = [[f64; MAX_INPUT_ORDER]; HOST_INPUTS];

/// The host's inputs from the last communication point on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HostInput {
    /// The communication point the values belong to, s.
    pub time: f64,
    /// `hip_force_x/y/z` (N) and `hip_flexion/adduction/rotation` (rad) at `time`.
    pub values: [f64; HOST_INPUTS],
    /// Time derivatives given by the host, orders 1 to 3; zero where none was given.
    pub derivatives: InputDerivatives,
    /// Whether the host gave the angles' derivatives (then they are the angle rates).
    pub angle_rates_given: bool,
    /// Angle rates from the last two communication points, rad/s (used without derivatives).
    pub history_rates: [f64; 3],
    /// How the load is read (the FMU's `load_convention` and `load_frame`).
    pub spec: LoadSpec,
    /// Whether the host's angles are beyond pi rad since the last warning (an episode).
    pub angles_implausible: bool,
    /// Whether the host's load is above [`HOST_LOAD_MAX_BW`] since the last warning.
    pub load_implausible: bool,
    /// Communication points after the first at which the forces differ from the last point's.
    pub changed_points: u64,
    /// Those of them at which the host gave no force derivatives: the forces held over the
    /// step, so that they jump at the next point.
    pub held_points: u64,
}

/// Share of the communication points with new forces but no force derivatives above which a
/// swing warning names the held inputs as its cause, 1.
pub const HELD_SHARE_FOR_SWING: f64 = 0.5;

/// Largest plausible hip load from a host, in body weights: in vivo hip loads peak at 2.5 to
/// 5 in walking and stairs and below 9 in stumbling; above 12 the load is in other units or
/// from another joint.
pub const HOST_LOAD_MAX_BW: f64 = 12.0;

impl HostInput {
    /// Zero inputs at `time`, read with `spec`.
    pub fn new(time: f64, spec: LoadSpec) -> HostInput {
        HostInput {
            time,
            values: [0.0; HOST_INPUTS],
            derivatives: [[0.0; MAX_INPUT_ORDER]; HOST_INPUTS],
            angle_rates_given: false,
            history_rates: [0.0; 3],
            spec,
            angles_implausible: false,
            load_implausible: false,
            changed_points: 0,
            held_points: 0,
        }
    }

    /// Of the communication points with new forces, the share at which the host gave no
    /// force derivatives (the forces held over the step), 1; `None` before any such point.
    pub fn held_share(&self) -> Option<f64> {
        (self.changed_points > 0).then(|| self.held_points as f64 / self.changed_points as f64)
    }

    /// A warning for each episode of implausible values at this communication point: a hip
    /// angle beyond pi rad, or a load above [`HOST_LOAD_MAX_BW`] times `body_weight` (N). An
    /// episode ends when the values are plausible again; its first point is the one warned of.
    pub fn implausible_values(&mut self, body_weight: f64) -> Vec<String> {
        let mut warnings = Vec::new();
        let names = ["hip_flexion", "hip_adduction", "hip_rotation"];
        let beyond = (0..3).find(|&k| self.values[3 + k].abs() > std::f64::consts::PI);
        if let (Some(k), false) = (beyond, self.angles_implausible) {
            warnings.push(format!(
                "host input at t = {} s: {} = {} rad is beyond pi (180 deg); the FMU takes radians, and the host looks to send degrees",
                self.time,
                names[k],
                self.values[3 + k]
            ));
        }
        self.angles_implausible = beyond.is_some();
        let load = Vector3::new(self.values[0], self.values[1], self.values[2]).norm();
        let heavy = load > HOST_LOAD_MAX_BW * body_weight;
        if heavy && !self.load_implausible {
            warnings.push(format!(
                "host input at t = {} s: the hip load is {load:.0} N, {:.1} body weights, above the plausible {HOST_LOAD_MAX_BW} (in vivo hip loads stay below 9); check the force's units and columns",
                self.time,
                load / body_weight
            ));
        }
        self.load_implausible = heavy;
        warnings
    }

    /// Moves to a new communication point `time` with new `values` and optional derivatives
    /// (orders 1 to 3).
    /// Without angle derivatives the angle rates come from the rotation between this point
    /// and the previous one (finite difference of the angles).
    pub fn advance(
        &mut self,
        time: f64,
        values: [f64; HOST_INPUTS],
        derivatives: Option<InputDerivatives>,
        angle_rates_given: bool,
    ) {
        let dt = time - self.time;
        if dt > 0.0 {
            for k in 0..3 {
                self.history_rates[k] = (values[3 + k] - self.values[3 + k]) / dt;
            }
            if values[..3] != self.values[..3] {
                self.changed_points += 1;
                let slopes = derivatives.map_or([0.0; 3], |d| [d[0][0], d[1][0], d[2][0]]);
                if slopes == [0.0; 3] {
                    self.held_points += 1;
                }
            }
        }
        self.time = time;
        self.values = values;
        self.derivatives = derivatives.unwrap_or([[0.0; MAX_INPUT_ORDER]; HOST_INPUTS]);
        self.angle_rates_given = angle_rates_given && derivatives.is_some();
    }
}

impl GaitSignal for HostInput {
    fn sample(&self, t: f64) -> GaitSample {
        let dt = t - self.time;
        // u(t0 + dt) = u + u' dt + u'' dt^2/2 + u''' dt^3/6, and its derivative for the rates.
        let value = |k: usize| {
            let [d1, d2, d3] = self.derivatives[k];
            self.values[k] + dt * (d1 + dt * (0.5 * d2 + dt * (d3 / 6.0)))
        };
        let rate = |k: usize| {
            let [d1, d2, d3] = self.derivatives[k];
            d1 + dt * (d2 + dt * (0.5 * d3))
        };
        GaitSample {
            load: Vector3::new(value(0), value(1), value(2)),
            angles: [value(3), value(4), value(5)],
            rates: if self.angle_rates_given {
                [rate(3), rate(4), rate(5)]
            } else {
                self.history_rates
            },
        }
    }

    fn load_spec(&self) -> LoadSpec {
        self.spec
    }

    fn period(&self) -> Option<f64> {
        None
    }

    fn is_host_driven(&self) -> bool {
        true
    }

    fn clone_box(&self) -> Box<dyn GaitSignal> {
        Box::new(*self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{LoadConvention, LoadFrame};

    /// A host's inputs at `t = 0`, the drive in the pelvis frame.
    fn host() -> HostInput {
        let spec = LoadSpec {
            convention: LoadConvention::Drive,
            frame: LoadFrame::Pelvis,
        };
        HostInput::new(0.0, spec)
    }

    /// New forces without their derivatives count as held; with them, or unchanged, not.
    #[test]
    fn forces_set_without_derivatives_are_counted_as_held() {
        let mut host = host();
        assert_eq!(host.held_share(), None);
        let values = |f: f64| [f, 2.0 * f, -f, 0.1, 0.0, 0.0];
        host.advance(0.0, values(100.0), None, false);
        host.advance(1e-3, values(100.0), None, false);
        assert_eq!(host.held_share(), None, "the same forces again are no change");
        host.advance(2e-3, values(110.0), None, false);
        let mut slopes = [[0.0; MAX_INPUT_ORDER]; HOST_INPUTS];
        slopes[1][0] = 2e4;
        host.advance(3e-3, values(120.0), Some(slopes), true);
        host.advance(4e-3, values(130.0), Some([[0.0; MAX_INPUT_ORDER]; HOST_INPUTS]), true);
        assert_eq!((host.changed_points, host.held_points), (3, 2));
        assert_eq!(host.held_share(), Some(2.0 / 3.0));
    }

    /// With derivatives of orders 1 to 3 the input over the step is the Taylor cubic, and the
    /// angle rates are its derivative, to round-off.
    #[test]
    fn derivatives_make_each_input_the_taylor_cubic() {
        let mut host = host();
        let values = [100.0, 2000.0, -300.0, 0.4, 0.05, -0.1];
        let derivatives: InputDerivatives = std::array::from_fn(|k| {
            let k = k as f64;
            [10.0 * (k + 1.0), -40.0 * k, 300.0 + k]
        });
        host.advance(0.5, values, Some(derivatives), true);
        for step in [0.0, 1e-4, 3e-4, 1e-3] {
            let t: f64 = 0.5 + step;
            let (sample, dt) = (host.sample(t), t - 0.5);
            let got = [
                sample.load.x,
                sample.load.y,
                sample.load.z,
                sample.angles[0],
                sample.angles[1],
                sample.angles[2],
            ];
            for k in 0..HOST_INPUTS {
                let [a, b, c] = derivatives[k];
                let expected = values[k] + a * dt + b * dt * dt / 2.0 + c * dt * dt * dt / 6.0;
                assert!(
                    (got[k] - expected).abs() <= 1e-15 * values[k].abs().max(1.0),
                    "{k} at {dt}: {} against {expected}",
                    got[k]
                );
                if k >= 3 {
                    let rate = a + b * dt + c * dt * dt / 2.0;
                    assert!((sample.rates[k - 3] - rate).abs() <= 1e-14 * rate.abs().max(1.0), "{k}");
                }
            }
        }
    }

    #[test]
    fn implausible_host_values_are_warned_of_once_per_episode() {
        let mut host = host();
        let walking = [100.0, 2000.0, -300.0, 0.4, 0.05, -0.1];
        let degrees = [100.0, 2000.0, -300.0, 25.0, 3.0, -6.0];
        let newtons_as_millinewtons = [1e5, 2e6, -3e5, 0.4, 0.05, -0.1];
        let mut warned = |t: f64, values| {
            host.advance(t, values, None, false);
            host.implausible_values(833.85)
        };
        assert!(warned(0.001, walking).is_empty());
        let w = warned(0.002, degrees);
        assert!(
            w.len() == 1 && w[0].contains("hip_flexion = 25 rad") && w[0].contains("degrees"),
            "{w:?}"
        );
        assert!(warned(0.003, degrees).is_empty(), "the same episode");
        assert!(warned(0.004, walking).is_empty());
        assert_eq!(warned(0.005, degrees).len(), 1, "a new episode");
        let w = warned(0.006, newtons_as_millinewtons);
        assert!(w.len() == 1 && w[0].contains("body weights"), "{w:?}");
        assert!(warned(0.007, newtons_as_millinewtons).is_empty());
    }
}
