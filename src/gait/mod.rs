//! Gait inputs: a signal maps time to the hip load vector, the three hip angles and their
//! rates. The builtin walking cycle lives here; the file readers and the FMU's host inputs
//! implement the same [`GaitSignal`] trait. Frame, sign and side conventions are applied in
//! one place, [`conventions`].

pub mod builtin;
pub mod constant;
pub mod conventions;
pub mod host;
pub mod kinematics;
pub mod lowpass;
pub mod readers;
pub mod spline;
pub mod strides;
pub mod table;
pub mod tabulated;
pub mod trial;

pub use builtin::BuiltinWalking;
pub use constant::ConstantLoad;
pub use conventions::{HipDrive, LoadSpec};
pub use host::HostInput;

use nalgebra::Vector3;

/// The raw input at one instant, in the frame and sign convention of its source's
/// [`LoadSpec`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSample {
    /// Hip load vector, N, as its source gives it (see [`LoadSpec`]).
    pub load: Vector3<f64>,
    /// Hip flexion, adduction, rotation (OpenSim coordinates, body-fixed Z-X-Y), rad.
    pub angles: [f64; 3],
    /// Time derivatives of `angles`, rad/s.
    pub rates: [f64; 3],
}

/// A source of hip loads and angles over time.
pub trait GaitSignal: Send + Sync + std::any::Any {
    /// The input at time `t`, s.
    fn sample(&self, t: f64) -> GaitSample;
    /// Frame and sign convention of [`GaitSample::load`].
    fn load_spec(&self) -> LoadSpec;
    /// The period of the signal if it is a repeating cycle, s.
    fn period(&self) -> Option<f64>;
    /// Whether the signal changes only at communication points set by a host (then each
    /// advance must land exactly on its target time). False for signals known ahead.
    fn is_host_driven(&self) -> bool {
        false
    }
    /// A boxed copy (models are cloned for FMU state snapshots).
    fn clone_box(&self) -> Box<dyn GaitSignal>;
}
