//! A signal written out as a table (CSV with names and units in the header), e.g. the builtin
//! cycle shipped in the FMU's `resources/`.

use super::GaitSignal;
use std::fmt::Write;

/// Header of a gait table: time, the three load components and the three hip angles.
pub const TABLE_HEADER: &str =
    "time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],hip_flexion[deg],hip_adduction[deg],hip_rotation[deg]";

/// `signal` sampled every `interval` s over `[0, duration]` as CSV (loads as the signal gives
/// them, angles in degrees).
pub fn to_csv(signal: &dyn GaitSignal, duration: f64, interval: f64) -> String {
    let n = (duration / interval).round() as usize;
    let mut out = String::with_capacity((n + 2) * 96);
    out.push_str(TABLE_HEADER);
    out.push('\n');
    for k in 0..=n {
        let t = k as f64 * interval;
        let s = signal.sample(t);
        let _ = writeln!(
            out,
            "{t:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            s.load.x,
            s.load.y,
            s.load.z,
            s.angles[0].to_degrees(),
            s.angles[1].to_degrees(),
            s.angles[2].to_degrees()
        );
    }
    out
}
