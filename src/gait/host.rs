//! Inputs set by a host at communication points (the FMU's six inputs): held over a step, or
//! extrapolated linearly when the host gives first derivatives (INTERFACE.md).

use super::{GaitSample, GaitSignal, LoadSpec};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Number of host inputs: three load components (N) and three hip angles (rad).
pub const HOST_INPUTS: usize = 6;

/// The host's inputs from the last communication point on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HostInput {
    /// The communication point the values belong to, s.
    pub time: f64,
    /// `hip_force_x/y/z` (N) and `hip_flexion/adduction/rotation` (rad) at `time`.
    pub values: [f64; HOST_INPUTS],
    /// First time derivatives given by the host (N/s, rad/s); zero where none was given.
    pub slopes: [f64; HOST_INPUTS],
    /// Whether the host gave the angles' derivatives (then they are the angle rates).
    pub angle_rates_given: bool,
    /// Angle rates from the last two communication points, rad/s (used without derivatives).
    pub history_rates: [f64; 3],
    /// How the load is read (the FMU's `load_convention` and `load_frame`).
    pub spec: LoadSpec,
}

impl HostInput {
    /// Zero inputs at `time`, read with `spec`.
    pub fn new(time: f64, spec: LoadSpec) -> HostInput {
        HostInput {
            time,
            values: [0.0; HOST_INPUTS],
            slopes: [0.0; HOST_INPUTS],
            angle_rates_given: false,
            history_rates: [0.0; 3],
            spec,
        }
    }

    /// Moves to a new communication point `time` with new `values` and optional derivatives.
    /// Without angle derivatives the angle rates come from the rotation between this point
    /// and the previous one (finite difference of the angles).
    pub fn advance(
        &mut self,
        time: f64,
        values: [f64; HOST_INPUTS],
        slopes: Option<[f64; HOST_INPUTS]>,
        angle_rates_given: bool,
    ) {
        let dt = time - self.time;
        if dt > 0.0 {
            for k in 0..3 {
                self.history_rates[k] = (values[3 + k] - self.values[3 + k]) / dt;
            }
        }
        self.time = time;
        self.values = values;
        self.slopes = slopes.unwrap_or([0.0; HOST_INPUTS]);
        self.angle_rates_given = angle_rates_given && slopes.is_some();
    }
}

impl GaitSignal for HostInput {
    fn sample(&self, t: f64) -> GaitSample {
        let dt = t - self.time;
        let v: [f64; HOST_INPUTS] = std::array::from_fn(|k| self.values[k] + self.slopes[k] * dt);
        GaitSample {
            load: Vector3::new(v[0], v[1], v[2]),
            angles: [v[3], v[4], v[5]],
            rates: if self.angle_rates_given {
                [self.slopes[3], self.slopes[4], self.slopes[5]]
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
