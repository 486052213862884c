//! The run's time series: one row per output interval with the inputs and the contact state.

use crate::gait::conventions::mirror_for_side;
use crate::math::PortableMath;
use crate::model::HipModel;
use std::fmt::Write;

/// One row of `timeseries.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time, s.
    pub time: f64,
    /// The drive F_f (pelvis frame of the modelled side), N.
    pub drive: [f64; 3],
    /// Hip flexion, adduction, rotation, deg.
    pub angles: [f64; 3],
    /// Force of the cup on the head (pelvis frame of the side), N.
    pub contact_force: [f64; 3],
    /// Penetration, m.
    pub penetration: f64,
    /// Peak contact pressure, Pa.
    pub peak_pressure: f64,
    /// Contact radius, m.
    pub contact_radius: f64,
    /// Contact centre `R_c n` (pelvis frame of the side), m.
    pub contact_point: [f64; 3],
    /// Polar angle of the contact centre from the cup pole, rad.
    pub contact_polar: f64,
    /// Azimuth of the contact centre from e1 towards e2, rad.
    pub contact_azimuth: f64,
}

/// The row at the model's current time.
pub fn record(model: &HipModel) -> Row {
    let o = model.outputs();
    let (sample, drive) = model.input_now();
    let side = model.params().side;
    // The contact normal in the right-hip frame: the eccentricity, mirrored back.
    let x = mirror_for_side(o.eccentricity, side);
    let n = if x.norm() > 0.0 { x / x.norm() } else { x };
    let cup = model.cup().to_cup(&n);
    let point = mirror_for_side(n * model.body().law.cup_radius, side);
    let f = mirror_for_side(drive.force, side);
    Row {
        time: model.time(),
        drive: [f.x, f.y, f.z],
        angles: sample.angles.map(f64::to_degrees),
        contact_force: [o.contact_force.x, o.contact_force.y, o.contact_force.z],
        penetration: o.penetration,
        peak_pressure: o.contact_pressure_max,
        contact_radius: o.contact_radius,
        contact_point: [point.x, point.y, point.z],
        contact_polar: cup.xy().norm().atan2_p(cup.z),
        contact_azimuth: cup.y.atan2_p(cup.x).rem_euclid(std::f64::consts::TAU),
    }
}

/// The rows as CSV with names and units.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::with_capacity(rows.len() * 200 + 300);
    out.push_str("time[s],drive_x[N],drive_y[N],drive_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg],contact_force_x[N],contact_force_y[N],contact_force_z[N],penetration[um],peak_pressure[MPa],contact_radius[mm],contact_point_x[mm],contact_point_y[mm],contact_point_z[mm]\n");
    for r in rows {
        let _ = writeln!(
            out,
            "{:.6},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5}",
            r.time,
            r.drive[0],
            r.drive[1],
            r.drive[2],
            r.angles[0],
            r.angles[1],
            r.angles[2],
            r.contact_force[0],
            r.contact_force[1],
            r.contact_force[2],
            r.penetration * 1e6,
            r.peak_pressure * 1e-6,
            r.contact_radius * 1e3,
            r.contact_point[0] * 1e3,
            r.contact_point[1] * 1e3,
            r.contact_point[2] * 1e3
        );
    }
    out
}
