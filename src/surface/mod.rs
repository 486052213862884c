//! The cup's bearing surface: its frame and mesh, the contact patch, and the damage
//! accumulators (docs/model.md sections 4-8).

pub mod accumulate;
pub mod activity;
pub mod cross_shear;
pub mod damage;
pub(crate) mod engine;
pub mod evolved;
pub mod frame;
pub mod mesh;
pub mod patch;
pub mod peak_search;
pub(crate) mod point_sums;
pub mod sliding_peak;
pub mod sums;
pub mod wear;
pub(crate) mod wear_peak;

pub use accumulate::Accumulators;
pub use damage::{DamageFigures, DamageSettings, ElementDamage};
pub use engine::threads::KernelThreads;
pub use frame::CupFrame;
pub use mesh::CupMesh;
pub use sums::{SampleRecord, Surface};

use nalgebra::Vector3;

/// One wear sample's contact state, in the right-hip pelvis frame: everything the surface
/// needs, built by the model from the dense output at the sample's midpoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSample {
    /// Sample time (interval midpoint), s.
    pub time: f64,
    /// Sample weight (interval length), s.
    pub weight: f64,
    /// Head centre relative to the cup centre, m.
    pub position: Vector3<f64>,
    /// Head centre velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Head angular velocity, rad/s.
    pub omega: Vector3<f64>,
    /// Penetration `delta`, m.
    pub penetration: f64,
    /// Contact normal `n = x/|x|`, 1.
    pub normal: Vector3<f64>,
    /// Normal contact force `f_n`, N (Eq. 17).
    pub normal_force: f64,
    /// Slip velocity at the contact centre `v_c`, m/s.
    pub slip_velocity: Vector3<f64>,
    /// The drive F_f of Eq. 35 (without gravity), N.
    pub drive: Vector3<f64>,
    /// Total force of the cup on the head (normal and friction), N (Eq. 18).
    pub force: Vector3<f64>,
    /// Friction moment on the head about its centre, N m.
    pub friction_moment: Vector3<f64>,
}
