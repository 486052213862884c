//! OpenSim files: an inverse-kinematics motion (`.mot`, columns `hip_flexion_r`,
//! `hip_adduction_r`, `hip_rotation_r` or `_l`, or a states table's
//! `/jointset/hip_r/hip_flexion_r/value`; `inDegrees` honoured) with a JointReaction
//! storage (`.sto`, user-chosen force columns; frame ground, pelvis or femur; the force on the
//! femur or on the pelvis). Both time bases are kept: each channel is its own spline.

use super::{parse_rows, read_text, ReadError, Table};
use crate::gait::kinematics::femur_rotation;
use crate::gait::spline::Spline;
use crate::gait::tabulated::TabulatedGait;
use crate::gait::trial::TimeWindow;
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

/// How to read a motion and a force file. Where an option is `None`, the names of the force
/// columns tell it (OpenSim's JointReaction names `JOINT_on_BODY_in_FRAME_fx`), and where they
/// do not, the default applies; an option that contradicts the names is an error.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimOptions {
    /// The hip (`_r` or `_l` columns); `None`: from the force columns, else right.
    pub side: Option<Side>,
    /// Names of the force columns x, y, z (`None`: the file's one hip joint reaction).
    pub force_columns: Option<[String; 3]>,
    /// Frame of the forces (`None`: from the names, else femur).
    pub frame: Option<ForceFrame>,
    /// Body the force acts on (`None`: from the names, else femur).
    pub on: Option<ForceBody>,
    /// The part of the trial asked for (`--from`, `--to`), s; it must lie inside both files.
    pub window: TimeWindow,
}

/// A motion and a force file read as one gait.
#[derive(Debug, Clone)]
pub struct Trial {
    /// The gait (its `span` is the part both files cover).
    pub gait: TabulatedGait,
    /// The hip the columns are for.
    pub side: Side,
    /// The force columns read, x, y, z.
    pub force_columns: [String; 3],
}

/// The default force columns of a JointReaction analysis expressed in the femur.
pub fn default_force_columns(side: Side) -> [String; 3] {
    let s = side_letter(side);
    ["x", "y", "z"].map(|a| format!("hip_{s}_on_femur_{s}_in_femur_{s}_f{a}"))
}

fn side_letter(side: Side) -> &'static str {
    if side == Side::Left {
        "l"
    } else {
        "r"
    }
}

/// What an OpenSim JointReaction column name `JOINT_on_BODY_in_FRAME_f{x,y,z}` says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReactionName {
    /// `JOINT`, e.g. `hip_r`.
    pub joint: String,
    /// `BODY`, e.g. `femur_r`.
    pub body: String,
    /// `FRAME`, e.g. `ground`.
    pub frame: String,
    /// The component: `x`, `y` or `z`.
    pub axis: char,
}

impl ReactionName {
    /// Parses a column name; `None` if it does not follow OpenSim's pattern for a force.
    pub fn parse(name: &str) -> Option<ReactionName> {
        let (stem, axis) = name.rsplit_once("_f")?;
        let axis = match axis {
            "x" | "y" | "z" => axis.chars().next()?,
            _ => return None,
        };
        let (joint, rest) = stem.split_once("_on_")?;
        let (body, frame) = rest.rsplit_once("_in_")?;
        (!joint.is_empty() && !body.is_empty() && !frame.is_empty()).then(|| ReactionName {
            joint: joint.into(),
            body: body.into(),
            frame: frame.into(),
            axis,
        })
    }

    /// The body the force acts on, if the name tells.
    pub fn force_body(&self) -> Option<ForceBody> {
        body_kind(&self.body).map(|femur| if femur { ForceBody::Femur } else { ForceBody::Pelvis })
    }

    /// The frame of the force, if the name tells.
    pub fn force_frame(&self) -> Option<ForceFrame> {
        if self.frame == "ground" {
            return Some(ForceFrame::Ground);
        }
        body_kind(&self.frame).map(|femur| if femur { ForceFrame::Femur } else { ForceFrame::Pelvis })
    }

    /// The hip side the joint, the body or the frame names (`hip_r`, `femur_l`).
    pub fn side(&self) -> Option<Side> {
        [&self.joint, &self.body, &self.frame].iter().find_map(|n| {
            if n.ends_with("_r") {
                Some(Side::Right)
            } else if n.ends_with("_l") {
                Some(Side::Left)
            } else {
                None
            }
        })
    }

    /// The name's stem `JOINT_on_BODY_in_FRAME`.
    fn stem(&self) -> String {
        format!("{}_on_{}_in_{}", self.joint, self.body, self.frame)
    }
}

/// `Some(true)` for a femur body name, `Some(false)` for a pelvis, else `None`.
fn body_kind(name: &str) -> Option<bool> {
    if name.starts_with("femur") {
        Some(true)
    } else if name.starts_with("pelvis") {
        Some(false)
    } else {
        None
    }
}

fn frame_name(frame: ForceFrame) -> &'static str {
    match frame {
        ForceFrame::Ground => "ground",
        ForceFrame::Pelvis => "pelvis",
        ForceFrame::Femur => "femur",
    }
}

fn body_name(body: ForceBody) -> &'static str {
    match body {
        ForceBody::Femur => "femur",
        ForceBody::Pelvis => "pelvis",
    }
}

fn side_name(side: Side) -> &'static str {
    if side == Side::Left {
        "left"
    } else {
        "right"
    }
}

/// The force columns to read: the given ones, or the file's one hip joint reaction. Where the
/// file has several: the femur-frame reaction on the femur (the default); else, of the hip
/// whose coordinates the motion has (`motion_side`, where it has one hip's only), or where all
/// are one hip's, the one reaction on the femur (a hip's reactions on the femur and on the
/// pelvis in one frame are one force, opposite in sign: JointReaction's `apply_on_bodies`
/// both).
fn choose_force_columns(
    forces: &Table,
    options: &OpenSimOptions,
    motion_side: Option<Side>,
) -> Result<[String; 3], ReadError> {
    if let Some(columns) = &options.force_columns {
        for c in columns {
            forces.column(c)?;
        }
        return Ok(columns.clone());
    }
    // Every complete hip joint reaction of the file, with its side.
    let mut reactions: Vec<(String, Option<Side>)> = Vec::new();
    for name in &forces.names {
        let Some(r) = ReactionName::parse(name) else { continue };
        let stem = r.stem();
        let complete = ["x", "y", "z"]
            .iter()
            .all(|a| forces.names.iter().any(|n| *n == format!("{stem}_f{a}")));
        let hip = r.joint == "hip_r" || r.joint == "hip_l";
        if hip && complete && !reactions.iter().any(|(s, _)| *s == stem) {
            reactions.push((stem, r.side()));
        }
    }
    let stems: Vec<String> = reactions
        .iter()
        .filter(|(_, side)| options.side.is_none_or(|s| *side == Some(s)))
        .map(|(stem, _)| stem.clone())
        .collect();
    if let (Some(side), true, Some((other, Some(other_side)))) = (options.side, stems.is_empty(), reactions.first()) {
        return Err(forces.error(
            Some(forces.header_line()),
            None,
            format!(
                "`--set side={}` contradicts the force columns {other}_fx, _fy, _fz, whose names say they are the {} hip's; drop the option or give the {} hip's columns",
                side_name(side),
                side_name(*other_side),
                side_name(side)
            ),
        ));
    }
    let default = default_force_columns(options.side.unwrap_or(Side::Right));
    let default_stem = default[0].trim_end_matches("_fx").to_string();
    let stem = match stems.as_slice() {
        [one] => one.clone(),
        [] => {
            let side = options
                .side
                .map(|s| format!(" of the {} hip", side_name(s)))
                .unwrap_or_default();
            return Err(forces.error(
                Some(forces.header_line()),
                None,
                format!(
                    "no hip joint reaction columns{side} (JOINT_on_BODY_in_FRAME_fx, _fy, _fz, e.g. {}); name the force columns with `--force-columns X,Y,Z`; {}",
                    default[0],
                    super::closest_names(&default[0], &forces.names)
                ),
            ));
        }
        several if several.contains(&default_stem) => default_stem,
        several => match on_the_femur(several, motion_side) {
            Some(stem) => stem,
            None => {
                return Err(forces.error(
                    Some(forces.header_line()),
                    None,
                    format!(
                        "the file has {} hip joint reactions ({}); choose one with `--force-columns X,Y,Z`",
                        several.len(),
                        several
                            .iter()
                            .map(|s| format!("{s}_fx,_fy,_fz"))
                            .collect::<Vec<_>>()
                            .join("; ")
                    ),
                ))
            }
        },
    };
    Ok(["x", "y", "z"].map(|a| format!("{stem}_f{a}")))
}

/// Of the reactions `stems` (`JOINT_on_BODY_in_FRAME`), those of the hip `side` (all where
/// `None`): where they are all one joint's, the one that acts on the femur, if exactly one does.
fn on_the_femur(stems: &[String], side: Option<Side>) -> Option<String> {
    let of_the_hip: Vec<(&String, ReactionName)> = stems
        .iter()
        .filter_map(|stem| ReactionName::parse(&format!("{stem}_fx")).map(|r| (stem, r)))
        .filter(|(_, r)| side.is_none_or(|s| r.side() == Some(s)))
        .collect();
    let one_joint = of_the_hip.windows(2).all(|w| w[0].1.joint == w[1].1.joint);
    let mut on_femur = of_the_hip
        .iter()
        .filter(|(_, r)| r.force_body() == Some(ForceBody::Femur));
    match (one_joint, on_femur.next(), on_femur.next()) {
        (true, Some((stem, _)), None) => Some((*stem).clone()),
        _ => None,
    }
}

/// Renames the columns of a states table (OpenSim 4's `/jointset/hip_r/hip_flexion_r/value`,
/// as the states of a forward simulation or Moco write them) to their coordinate's name
/// (`hip_flexion_r`) where the table has no column of that name already; the speeds
/// (`.../speed`) and every other column keep theirs.
fn with_coordinate_names(motion: &mut Table) {
    let short: Vec<Option<String>> = motion
        .names
        .iter()
        .map(|n| {
            let path = n.strip_suffix("/value")?;
            path.contains('/')
                .then(|| path.rsplit('/').next().unwrap_or(path).to_string())
        })
        .collect();
    for (k, name) in short.into_iter().enumerate() {
        if let Some(name) = name {
            if !name.is_empty() && !motion.names.contains(&name) {
                motion.names[k] = name;
            }
        }
    }
}

/// The hip whose three coordinates (`hip_flexion_r`, `hip_adduction_r`, `hip_rotation_r` or
/// `_l`) the motion has, where it has one hip's only.
fn motion_side(motion: &Table) -> Option<Side> {
    let has = |s: &str| {
        ["flexion", "adduction", "rotation"]
            .iter()
            .all(|a| motion.names.iter().any(|n| *n == format!("hip_{a}_{s}")))
    };
    match (has("r"), has("l")) {
        (true, false) => Some(Side::Right),
        (false, true) => Some(Side::Left),
        _ => None,
    }
}

/// The option where given (`contradiction(given, told)` if the names say otherwise), else the
/// names' word, else `default`.
fn settle<T: PartialEq + Copy>(
    given: Option<T>,
    told: Option<T>,
    default: T,
    contradiction: impl Fn(T, T) -> ReadError,
) -> Result<T, ReadError> {
    match (given, told) {
        (Some(g), Some(t)) if g != t => Err(contradiction(g, t)),
        (Some(g), _) => Ok(g),
        (None, Some(t)) => Ok(t),
        (None, None) => Ok(default),
    }
}

/// What all three column names say alike, if they do.
fn told<T: PartialEq + Copy>(names: &[Option<ReactionName>], f: impl Fn(&ReactionName) -> Option<T>) -> Option<T> {
    let said: Vec<Option<T>> = names.iter().map(|n| n.as_ref().and_then(&f)).collect();
    said.iter()
        .all(|s| s.is_some() && *s == said[0])
        .then(|| said[0])
        .flatten()
}

/// What the column names say of body, frame and side, checked against the options; the
/// values to use.
fn resolve_meaning(
    forces: &Table,
    columns: &[String; 3],
    options: &OpenSimOptions,
) -> Result<(ForceBody, ForceFrame, Side), ReadError> {
    let header = Some(forces.header_line());
    for c in columns {
        if ["_mx", "_my", "_mz"].iter().any(|m| c.ends_with(m)) {
            return Err(forces.error(
                header,
                Some(c),
                "is a moment column (_mx, _my, _mz), not a force; give the force columns _fx, _fy, _fz to `--force-columns`",
            ));
        }
    }
    let names: Vec<Option<ReactionName>> = columns.iter().map(|c| ReactionName::parse(c)).collect();
    let listed = columns.join(", ");
    let contradiction = |option: String, names_say: String| {
        forces.error(
            header,
            None,
            format!(
                "`{option}` contradicts the force columns {listed}, whose names say {names_say}; drop the option or choose other columns"
            ),
        )
    };
    let on = settle(
        options.on,
        told(&names, ReactionName::force_body),
        ForceBody::Femur,
        |g, t| {
            contradiction(
                format!("--force-on {}", body_name(g)),
                format!("the force acts on the {}", body_name(t)),
            )
        },
    )?;
    let frame = settle(
        options.frame,
        told(&names, ReactionName::force_frame),
        ForceFrame::Femur,
        |g, t| {
            contradiction(
                format!("--force-frame {}", frame_name(g)),
                format!("it is expressed in the {} frame", frame_name(t)),
            )
        },
    )?;
    let side = settle(options.side, told(&names, ReactionName::side), Side::Right, |g, t| {
        contradiction(
            format!("--set side={}", side_name(g)),
            format!("they are the {} hip's", side_name(t)),
        )
    })?;
    Ok((on, frame, side))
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
/// A line's cells: split at tabs where it has any (a tab at the end of the line, as some
/// exporters write, ends the last cell rather than opening an empty one), else at runs of
/// spaces.
fn split_cells(line: &str) -> Vec<&str> {
    let line = line.trim_end();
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

/// Hip angles beyond pi rad (after units) are degrees read as radians: an error naming the
/// column, the line and the header's word.
fn check_angle_units(motion: &Table, columns: &[String], scale: f64, degrees: bool) -> Result<(), ReadError> {
    let header = if degrees {
        "the header says inDegrees=yes, so they are degrees beyond 180"
    } else {
        "the header does not say inDegrees=yes"
    };
    for c in columns {
        motion.check_radians(motion.column(c)?, scale, header)?;
    }
    Ok(())
}

/// The two files must cover the same time, to a sample interval, unless the window asked for
/// lies inside both (checked by [`super::check_window`]).
fn check_time_bases(motion: &Table, forces: &Table, window_given: bool) -> Result<(), ReadError> {
    let (km, kf) = (motion.column("time")?, forces.column("time")?);
    let (m, f) = (motion.time_range(km), forces.time_range(kf));
    let interval = motion.sample_interval(km).max(forces.sample_interval(kf));
    let differ = (m.0 - f.0).abs() > interval * 1.001 || (m.1 - f.1).abs() > interval * 1.001;
    if differ && !window_given {
        return Err(forces.error(
            None,
            Some("time"),
            format!(
                "its time range {} to {} s differs from the motion's ({}: {} to {} s) by more than a sample interval ({:.4} s); choose a part both files cover with `--from T0 --to T1`",
                f.0, f.1, motion.file, m.0, m.1, interval
            ),
        ));
    }
    Ok(())
}

/// Reads the motion and the forces as one gait.
pub fn read(motion_path: &str, forces_path: &str, options: &OpenSimOptions) -> Result<Trial, ReadError> {
    let (mut motion, degrees) = parse_storage(motion_path, &read_text(motion_path)?)?;
    with_coordinate_names(&mut motion);
    let (forces, _) = parse_storage(forces_path, &read_text(forces_path)?)?;
    let (km, kf) = (motion.column("time")?, forces.column("time")?);
    motion.check_time(km)?;
    forces.check_time(kf)?;
    let columns = choose_force_columns(&forces, options, motion_side(&motion))?;
    let (on, frame, side) = resolve_meaning(&forces, &columns, options)?;
    let s = side_letter(side);
    let angle_scale = if degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let hip: Vec<String> = ["flexion", "adduction", "rotation"]
        .iter()
        .map(|a| format!("hip_{a}_{s}"))
        .collect();
    check_angle_units(&motion, &hip, angle_scale, degrees)?;
    let window_given = options.window.0.is_some() || options.window.1.is_some();
    check_time_bases(&motion, &forces, window_given)?;
    let hip_refs: Vec<&str> = hip.iter().map(String::as_str).collect();
    let mut angles = splines_of(&motion, &hip_refs, angle_scale)?.into_iter();
    let t = forces.values(kf);
    let ks = columns
        .iter()
        .map(|c| forces.column(c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut vectors: Vec<Vector3<f64>> = forces
        .rows
        .iter()
        .map(|r| Vector3::new(r[ks[0]], r[ks[1]], r[ks[2]]))
        .collect();
    if frame == ForceFrame::Ground {
        let pelvis = splines_of(&motion, &["pelvis_tilt", "pelvis_list", "pelvis_rotation"], angle_scale)?;
        for (v, time) in vectors.iter_mut().zip(&t) {
            // Pelvis in ground, body-fixed Z-X-Y like the hip: F_pelvis = R^T F_ground.
            let r = femur_rotation([pelvis[0].value(*time), pelvis[1].value(*time), pelvis[2].value(*time)]);
            *v = r.transpose() * *v;
        }
    }
    let component = |k: usize| Spline::not_a_knot(&t, &vectors.iter().map(|v| v[k]).collect::<Vec<_>>());
    let span_motion = motion.time_range(km);
    let span_forces = forces.time_range(kf);
    let span = (span_motion.0.max(span_forces.0), span_motion.1.min(span_forces.1));
    if span.1 <= span.0 {
        return Err(ReadError {
            file: forces_path.into(),
            line: None,
            column: Some("time".into()),
            message: format!(
                "its time range ({} to {} s) does not overlap the motion's ({} to {} s)",
                span_forces.0, span_forces.1, span_motion.0, span_motion.1
            ),
        });
    }
    super::check_window(
        options.window,
        &[(motion_path, span_motion), (forces_path, span_forces)],
    )?;
    let gait = TabulatedGait {
        forces: [component(0), component(1), component(2)],
        angles: [
            angles.next().expect("3"),
            angles.next().expect("3"),
            angles.next().expect("3"),
        ],
        spec: LoadSpec {
            convention: match on {
                ForceBody::Femur => LoadConvention::JointReaction,
                ForceBody::Pelvis => LoadConvention::Drive,
            },
            frame: match frame {
                ForceFrame::Femur => LoadFrame::Femur,
                _ => LoadFrame::Pelvis,
            },
        },
        span,
        period: None,
    };
    Ok(Trial {
        gait,
        side,
        force_columns: columns,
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

    #[test]
    fn a_states_tables_coordinate_paths_are_read_as_coordinate_names() {
        let text = "states\ninDegrees=no\nendheader\ntime\t/jointset/hip_r/hip_flexion_r/value\t\
                    /jointset/hip_r/hip_flexion_r/speed\t/jointset/ground_pelvis/pelvis_tilt/value\thip_adduction_r\t\
                    /jointset/hip_l/hip_adduction_r/value\n0\t0.1\t1\t0.2\t0.3\t0.4\n";
        let (mut table, _) = parse_storage("states.sto", text).unwrap();
        with_coordinate_names(&mut table);
        assert_eq!(
            table.names,
            [
                "time",
                "hip_flexion_r",
                "/jointset/hip_r/hip_flexion_r/speed",
                "pelvis_tilt",
                "hip_adduction_r",
                "/jointset/hip_l/hip_adduction_r/value",
            ],
            "a name the table has already keeps its column"
        );
    }

    #[test]
    fn of_a_hips_reactions_on_both_bodies_the_one_on_the_femur_is_read() {
        let storage = |stems: &[&str]| {
            let names: Vec<String> = std::iter::once("time".to_string())
                .chain(stems.iter().flat_map(|s| ["x", "y", "z"].map(|a| format!("{s}_f{a}"))))
                .collect();
            let row = vec!["0"; names.len()].join("\t");
            let text = format!("JointReaction\nendheader\n{}\n{row}\n{row}\n", names.join("\t"));
            parse_storage("jr.sto", &text).unwrap().0
        };
        let options = OpenSimOptions {
            side: None,
            force_columns: None,
            frame: None,
            on: None,
            window: (None, None),
        };
        let chosen = |table: &Table, motion: Option<Side>| {
            choose_force_columns(table, &options, motion)
                .map(|c| c[0].clone())
                .map_err(|e| e.to_string())
        };
        // JointReaction with apply_on_bodies parent and child, in ground: one force, twice.
        let both = storage(&["hip_r_on_femur_r_in_ground", "hip_r_on_pelvis_in_ground"]);
        assert_eq!(chosen(&both, None).unwrap(), "hip_r_on_femur_r_in_ground_fx");
        // Both hips: the motion's hip decides; a motion with both hips leaves the choice to the
        // user, even where one hip's reaction is on the femur and the other's on the pelvis.
        let two_hips = storage(&[
            "hip_r_on_femur_r_in_ground",
            "hip_r_on_pelvis_in_ground",
            "hip_l_on_femur_l_in_ground",
        ]);
        assert_eq!(
            chosen(&two_hips, Some(Side::Left)).unwrap(),
            "hip_l_on_femur_l_in_ground_fx"
        );
        assert_eq!(
            chosen(&two_hips, Some(Side::Right)).unwrap(),
            "hip_r_on_femur_r_in_ground_fx"
        );
        let err = chosen(&two_hips, None).unwrap_err();
        assert!(
            err.contains("the file has 3 hip joint reactions") && err.contains("--force-columns"),
            "{err}"
        );
        let right_on_femur_left_on_pelvis = storage(&["hip_r_on_femur_r_in_ground", "hip_l_on_pelvis_in_ground"]);
        assert!(chosen(&right_on_femur_left_on_pelvis, None).is_err());
        // The femur-frame reaction on the femur stays the default among several.
        let frames = storage(&["hip_r_on_femur_r_in_ground", "hip_r_on_femur_r_in_femur_r"]);
        assert_eq!(chosen(&frames, None).unwrap(), "hip_r_on_femur_r_in_femur_r_fx");
        // Two frames of the force on the femur, neither the default: the user chooses.
        let ambiguous = storage(&["hip_r_on_femur_r_in_ground", "hip_r_on_femur_r_in_pelvis"]);
        assert!(chosen(&ambiguous, Some(Side::Right)).is_err());
    }

    #[test]
    fn a_tab_at_the_end_of_each_line_opens_no_empty_column() {
        let text = "Coordinates\nendheader\ntime\thip_flexion_r\n0\t10\n1\t20\n";
        let (plain, _) = parse_storage("ik.mot", text).unwrap();
        let (trailing, _) = parse_storage("ik.mot", &text.replace('\n', "\t\r\n")).unwrap();
        assert_eq!((trailing.names, trailing.rows), (plain.names, plain.rows));
        // A cell left empty inside a row is still a fault of that row.
        let err = parse_storage("ik.mot", "endheader\ntime\tx\ty\n0\t\t1\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 3, column `x`"), "{err}");
    }
}
