//! The model's instantaneous outputs (docs/interface.md), in the pelvis frame of the modelled side.

use super::stats::RunStats;
use crate::dynamics::HeadBody;
use crate::gait::conventions::mirror_for_side;
use crate::surface::ContactSample;
use nalgebra::Vector3;

/// Outputs at one instant; vectors are mirrored back for a left hip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Force of the cup on the head, N (Eq. 18 plus friction).
    pub contact_force: Vector3<f64>,
    /// Its magnitude, N.
    pub contact_force_magnitude: f64,
    /// Penetration `delta = e - c`, m (negative when apart).
    pub penetration: f64,
    /// Head centre relative to the cup centre, m.
    pub eccentricity: Vector3<f64>,
    /// Peak contact pressure now, Pa.
    pub contact_pressure_max: f64,
    /// Contact radius now, m (Eq. 26).
    pub contact_radius: f64,
    /// Contact half-angle now, rad (Eq. 10).
    pub contact_half_angle: f64,
    /// Slip speed at the contact centre now, m/s.
    pub sliding_speed: f64,
    /// Friction moment on the head, N m.
    pub friction_moment: Vector3<f64>,
    /// Contact-path length so far, m.
    pub sliding_distance: f64,
    /// Whether the head is in contact now.
    pub in_contact: bool,
    /// Whether the patch crossed the rim at any sample so far.
    pub edge_loading: bool,
}

impl Outputs {
    /// The outputs of a contact state, with the run figures so far.
    pub fn new(state: &ContactSample, body: &HeadBody, stats: &RunStats) -> Outputs {
        let law = &body.law;
        let delta = state.penetration;
        let in_contact = delta > 0.0;
        let side = body.side;
        Outputs {
            contact_force: mirror_for_side(state.force, side),
            contact_force_magnitude: state.force.norm(),
            penetration: delta,
            eccentricity: mirror_for_side(state.position, side),
            contact_pressure_max: law.peak_pressure(delta),
            contact_radius: if in_contact { law.contact_radius(delta) } else { 0.0 },
            contact_half_angle: if in_contact { law.half_angle(delta) } else { 0.0 },
            sliding_speed: if in_contact { state.slip_velocity.norm() } else { 0.0 },
            friction_moment: mirror_for_side(state.friction_moment, side),
            sliding_distance: stats.contact_path_length,
            in_contact,
            edge_loading: stats.edge_loading,
        }
    }
}
