//! OpenSim files: an inverse-kinematics motion (`.mot`, columns `hip_flexion_r`,
//! `hip_adduction_r`, `hip_rotation_r` or `_l`; `inDegrees` honoured) with a JointReaction
//! storage (`.sto`, user-chosen force columns; frame ground, pelvis or femur; the force on the
//! femur or on the pelvis). Both time bases are kept: each channel is its own spline.

use super::{parse_rows, read_text, ReadError, Table};
use crate::gait::kinematics::femur_rotation;
use crate::gait::spline::Spline;
use crate::gait::tabulated::TabulatedGait;
use crate::gait::LoadSpec;
use crate::params::{LoadConvention, LoadFrame, Side};
use nalgebra::Vector3;

/// The frame the force columns are expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceFrame {
    /// OpenSim's ground: converted with the pelvis orientation of the motion.
    Ground,
    /// The pelvis frame.
    Pelvis,
    /// The femur frame.
    Femur,
}

/// The body the force acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceBody {
    /// The pelvis on the femur (`hip_r_on_femur_r`): a joint reaction, `F_f = -F`.
    Femur,
    /// The femur on the pelvis: the drive `F_f` itself.
    Pelvis,
}

/// How to read a motion and a force file.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimOptions {
    /// The hip (`_r` or `_l` columns).
    pub side: Side,
    /// Names of the force columns x, y, z (`None`: `hip_r_on_femur_r_in_femur_r_fx` ...).
    pub force_columns: Option<[String; 3]>,
    /// Frame of the forces.
    pub frame: ForceFrame,
    /// Body the force acts on.
    pub on: ForceBody,
}

/// The default force columns of a JointReaction analysis expressed in the femur.
pub fn default_force_columns(side: Side) -> [String; 3] {
    let s = if side == Side::Left { "l" } else { "r" };
    ["x", "y", "z"].map(|a| format!("hip_{s}_on_femur_{s}_in_femur_{s}_f{a}"))
}

/// Parses an OpenSim storage (`.mot` or `.sto`): header lines up to `endheader`, a line of
/// column labels, rows of numbers. Returns the table and whether angles are in degrees.
pub fn parse_storage(file: &str, text: &str) -> Result<(Table, bool), ReadError> {
    let lines: Vec<(usize, &str)> = text.lines().enumerate().map(|(i, l)| (i + 1, l)).collect();
    let end = lines
        .iter()
        .position(|(_, l)| l.trim().eq_ignore_ascii_case("endheader"))
        .ok_or_else(|| ReadError {
            file: file.into(),
            line: None,
            column: None,
            message: "no `endheader` line: this is not an OpenSim .mot/.sto file".into(),
        })?;
    let in_degrees = lines[..end].iter().any(|(_, l)| {
        let l = l.trim().to_ascii_lowercase().replace(' ', "");
        l == "indegrees=yes" || l == "indegrees=true"
    });
    let mut rest = lines[end + 1..].iter().copied().filter(|(_, l)| !l.trim().is_empty());
    let (label_line, labels) = rest.next().ok_or_else(|| ReadError {
        file: file.into(),
        line: Some(end + 1),
        column: None,
        message: "no column labels after `endheader`".into(),
    })?;
    let names: Vec<String> = split_cells(labels).iter().map(|s| s.trim().to_string()).collect();
    let (rows, row_lines) = parse_rows(file, &names, rest, split_cells)?;
    if rows.is_empty() {
        return Err(ReadError {
            file: file.into(),
            line: Some(label_line),
            column: None,
            message: "the file has column labels but no data rows".into(),
        });
    }
    let units = vec![String::new(); names.len()];
    Ok((
        Table {
            file: file.into(),
            names,
            units,
            rows,
            lines: row_lines,
        },
        in_degrees,
    ))
}

/// Cells of a storage line: tab-separated, or whitespace-separated without tabs.
fn split_cells(line: &str) -> Vec<&str> {
    if line.contains('\t') {
        line.split('\t').collect()
    } else {
        line.split_whitespace().collect()
    }
}

fn splines_of(table: &Table, columns: &[&str], scale: f64) -> Result<Vec<Spline>, ReadError> {
    let time = table.column("time")?;
    table.check_time(time)?;
    let t = table.values(time);
    columns
        .iter()
        .map(|c| {
            let k = table.column(c)?;
            let v: Vec<f64> = table.values(k).iter().map(|x| x * scale).collect();
            Ok(Spline::not_a_knot(&t, &v))
        })
        .collect()
}

/// Reads the motion and the forces as one gait.
pub fn read(motion_path: &str, forces_path: &str, options: &OpenSimOptions) -> Result<TabulatedGait, ReadError> {
    let (motion, degrees) = parse_storage(motion_path, &read_text(motion_path)?)?;
    let (forces, _) = parse_storage(forces_path, &read_text(forces_path)?)?;
    let s = if options.side == Side::Left { "l" } else { "r" };
    let angle_scale = if degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let hip: Vec<String> = ["flexion", "adduction", "rotation"]
        .iter()
        .map(|a| format!("hip_{a}_{s}"))
        .collect();
    let hip_refs: Vec<&str> = hip.iter().map(String::as_str).collect();
    let mut angles = splines_of(&motion, &hip_refs, angle_scale)?.into_iter();
    let columns = options
        .force_columns
        .clone()
        .unwrap_or_else(|| default_force_columns(options.side));
    let time = forces.column("time")?;
    forces.check_time(time)?;
    let t = forces.values(time);
    let ks = columns
        .iter()
        .map(|c| forces.column(c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut vectors: Vec<Vector3<f64>> = forces
        .rows
        .iter()
        .map(|r| Vector3::new(r[ks[0]], r[ks[1]], r[ks[2]]))
        .collect();
    if options.frame == ForceFrame::Ground {
        let pelvis = splines_of(&motion, &["pelvis_tilt", "pelvis_list", "pelvis_rotation"], angle_scale)?;
        for (v, time) in vectors.iter_mut().zip(&t) {
            // Pelvis in ground, body-fixed Z-X-Y like the hip: F_pelvis = R^T F_ground.
            let r = femur_rotation([pelvis[0].value(*time), pelvis[1].value(*time), pelvis[2].value(*time)]);
            *v = r.transpose() * *v;
        }
    }
    let component = |k: usize| Spline::not_a_knot(&t, &vectors.iter().map(|v| v[k]).collect::<Vec<_>>());
    let span_motion = (
        motion.rows[0][motion.column("time")?],
        motion.rows[motion.rows.len() - 1][motion.column("time")?],
    );
    let span = (span_motion.0.max(t[0]), span_motion.1.min(t[t.len() - 1]));
    if span.1 <= span.0 {
        return Err(ReadError {
            file: forces_path.into(),
            line: None,
            column: Some("time".into()),
            message: format!(
                "its time range does not overlap the motion's ({} to {} s)",
                span_motion.0, span_motion.1
            ),
        });
    }
    Ok(TabulatedGait {
        forces: [component(0), component(1), component(2)],
        angles: [
            angles.next().expect("3"),
            angles.next().expect("3"),
            angles.next().expect("3"),
        ],
        spec: LoadSpec {
            convention: match options.on {
                ForceBody::Femur => LoadConvention::JointReaction,
                ForceBody::Pelvis => LoadConvention::Drive,
            },
            frame: match options.frame {
                ForceFrame::Femur => LoadFrame::Femur,
                _ => LoadFrame::Pelvis,
            },
        },
        span,
        period: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storage_headers_and_degrees_are_read() {
        let text = "Coordinates\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\thip_flexion_r\n0\t10\n1\t20\n";
        let (table, degrees) = parse_storage("ik.mot", text).unwrap();
        assert!(degrees);
        assert_eq!(table.names, ["time", "hip_flexion_r"]);
        assert_eq!(table.rows[1], [1.0, 20.0]);
        assert_eq!(table.lines, [8, 9]);
        let err = parse_storage("ik.mot", "time\tx\n0\t1\n").unwrap_err().to_string();
        assert!(err.contains("endheader"), "{err}");
        let err = parse_storage("ik.mot", "endheader\ntime\tx\n0\tabc\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("ik.mot, line 3, column `x`"), "{err}");
    }
}
