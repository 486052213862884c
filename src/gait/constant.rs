//! A constant load at fixed angles: for static tests and simple studies.

use super::{GaitSample, GaitSignal, LoadSpec};
use nalgebra::Vector3;

/// The same load and angles at every time, with zero angle rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLoad {
    /// Load vector, N, read with `spec`.
    pub load: Vector3<f64>,
    /// Hip angles, rad.
    pub angles: [f64; 3],
    /// How the load is read.
    pub spec: LoadSpec,
}

impl GaitSignal for ConstantLoad {
    fn sample(&self, _t: f64) -> GaitSample {
        GaitSample {
            load: self.load,
            angles: self.angles,
            rates: [0.0; 3],
        }
    }

    fn load_spec(&self) -> LoadSpec {
        self.spec
    }

    fn clone_box(&self) -> Box<dyn GaitSignal> {
        Box::new(*self)
    }

    fn period(&self) -> Option<f64> {
        None
    }
}
