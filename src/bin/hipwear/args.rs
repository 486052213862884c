//! Command-line arguments.

use hipwear::gait::readers::opensim::{ForceBody, ForceFrame, OpenSimOptions};
use hipwear::gait::trial::{StrideChoice, TimeWindow};
use hipwear::params::Params;
use std::path::PathBuf;

/// The help text.
pub const USAGE: &str = "\
hipwear: polyethylene wear and creep of a metal-on-polyethylene hip (Askari & Andersen 2019)

USAGE:
    hipwear simulate [GAIT | --activity GAIT:CYCLES_PER_YEAR...] [--cycles N] [--period T]
                     [--params FILE] [--set NAME=VALUE]... [--json] [--out DIR] [--quiet]
    hipwear sweep NAME=V1,V2,... [NAME=V1,...]... [--set NAME=VALUE]... [--params FILE]
                  [--json] [--out DIR] [--jobs N] [--quiet]
    hipwear describe [--xml | --html]
    hipwear cycle builtin_walking
    hipwear help

simulate   runs a gait (default: the builtin walking cycle, docs/model.md section 9) with the
           paper's implant and prints the summary next to the paper's figures
  GAIT: nothing (the builtin walking cycle), or
  --gait FILE.csv  a CSV table: time[s],hip_force_x[N],hip_force_y[N],hip_force_z[N],
                   hip_flexion[deg],hip_adduction[deg],hip_rotation[deg] (forces in N, kN or
                   %BW, angles in deg or rad, time in s or ms); loads read with the parameters
                   load_convention and load_frame
  --motion FILE.mot --forces FILE.sto
                   an OpenSim inverse-kinematics motion (hip_flexion_r ... or _l by `side`;
                   inDegrees honoured) and a JointReaction storage
  --force-columns X,Y,Z   force columns (default: the file's one hip joint reaction, or
                   hip_r_on_femur_r_in_femur_r_fx,_fy,_fz where it has several)
  --force-frame ground|pelvis|femur   their frame (default: from the column names
                   JOINT_on_BODY_in_FRAME_fx, else femur; ground uses the pelvis orientation
                   pelvis_tilt, pelvis_list, pelvis_rotation of the motion)
  --force-on femur|pelvis   the body they act on (default: from the column names, else
                   femur: the pelvis on the femur); an option the names contradict is an error
  --from T0 --to T1  the part of the trial to run, s of the files' own time (default: all
                   the data both files cover)
  --strides auto|N how many strides the span holds: auto (default) finds the heel strikes in
                   the hip load and runs the whole strides inside the span, annualised per
                   stride, with each stride's figures; N takes the span as N equal strides
                   (1: the span is one cycle)
  --activity GAIT[@T0:T1]:CYCLES_PER_YEAR
                   one activity of a year of service (repeatable, up to 16): GAIT is
                   builtin_walking, FILE.csv or MOTION.mot+FORCES.sto (with the force options
                   above), optionally with a window, e.g. --activity builtin_walking:1.2e6
                   --activity stairs.csv:5e4 --activity ik.mot+jr.sto@2.1:6.3:1e6;
                   wear adds up over the activities, creep follows the year's total loaded
                   time and time-weighted mean pressure (docs/coupling.md); the summary has
                   the total and `activities`, one summary per activity
  --cycles N       cycles to simulate (default 1); a file with N > 1 repeats its span as a
                   cycle (it must hold one stride)
  --period T       repeat the file's span with this period, s (at most the span)
  --json           print the summary as one JSON object on stdout, nothing else
  --out DIR        write summary.json, timeseries.csv, maps.csv, maps.vtk and PNG maps
                   (wear, creep, total penetration, mean pressure) into DIR
  --params FILE    parameters from a TOML (.toml) or JSON (.json) file
  --set NAME=VALUE set one parameter: SI number, or with a unit suffix (45deg, 28mm, 80um,
                   0.5GPa), or an item name for enumerations (wear_law=kang2009); applied
                   after --params; repeatable
  --quiet          no progress bar
  years of service: --set service_years=10 adds the year-by-year figures (the paper's
                   constant geometry); with --set geometry_update_cycles=250000 the cup
                   surface is updated by its wear and creep (docs/multiyear.md: use
                   mesh_resolution=90 and wear_sample_interval=7e-4 there)
sweep      runs the Cartesian grid of designs on all cores and prints one row per design in
           the layout of the paper's Tables 4 and 5, e.g.
           hipwear sweep head_diameter=22mm,28mm,32mm,36mm radial_clearance=40um,80um
  --json           print a JSON array of summaries, one per design, instead of the table
  --out DIR        also write DIR/sweep.csv and DIR/sweep.json
  --jobs N         worker threads (default: the number of cores)
describe   lists every FMU variable and parameter with causality, unit, default, meaning
  --xml            print the FMU's modelDescription.xml instead (generated from the
                   variable table; see modelDescription/README.md)
  --html           print the FMU's documentation page (documentation/index.html)
cycle      prints a builtin cycle as CSV at 1 ms (time, loads in N, angles in deg)

Exit status: 0 success (warnings possible), 2 bad input (arguments, parameters, files, and
contradictions between options and file contents), 3 a run stopped at a
validity limit (contact_pressure_limit, max_penetration_fraction, a dislocation), 1 another
failed run. Warnings (pressure above contact_pressure_warning) go to standard error.
";

/// What `hipwear describe` prints.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum DescribeFormat {
    /// The variable table.
    Text,
    /// `modelDescription.xml`.
    Xml,
    /// The FMU's `documentation/index.html`.
    Html,
}

/// Where the gait comes from.
#[derive(Clone)]
pub enum GaitChoice {
    /// The builtin walking cycle.
    Builtin,
    /// A CSV table.
    Csv(String),
    /// An OpenSim motion and force file.
    OpenSim {
        motion: String,
        forces: String,
        options: OpenSimOptions,
    },
}

/// One activity of an activity mix (`--activity GAIT[@T0:T1]:CYCLES_PER_YEAR`).
#[derive(Clone)]
pub struct ActivityChoice {
    /// Its gait.
    pub gait: GaitChoice,
    /// The part of its trial to run (`@T0:T1`), s.
    pub window: TimeWindow,
    /// Its name in the summary: `builtin_walking` or the gait file(s).
    pub name: String,
    /// Its cycles per year, 1/yr.
    pub cycles_per_year: f64,
}

/// Options shared by `simulate` and `sweep`.
#[derive(Clone)]
pub struct RunOptions {
    /// The gait.
    pub gait: GaitChoice,
    /// The activities of a mix (empty: one run of `gait`).
    pub activities: Vec<ActivityChoice>,
    /// Number of cycles.
    pub cycles: f64,
    /// The file's cycle period, if given, s.
    pub period: Option<f64>,
    /// The part of a gait file to run (`--from`, `--to`), s.
    pub window: TimeWindow,
    /// How many strides the span holds (`--strides`; `None`: not given, auto).
    pub strides: Option<StrideChoice>,
    /// The parameters (validated).
    pub params: Params,
    /// Whether `cycle_period` was set by the user (else the gait sets it).
    pub cycle_period_given: bool,
    /// Print JSON.
    pub json: bool,
    /// Output folder.
    pub out: Option<PathBuf>,
    /// No progress bar.
    pub quiet: bool,
    /// Threads of the surface kernel (all cores for `simulate`, 1 per design for `sweep`).
    pub kernel_threads: usize,
}

/// What to run.
pub enum Command {
    /// `hipwear help`.
    Help,
    /// `hipwear describe`.
    Describe {
        /// What to print.
        format: DescribeFormat,
    },
    /// `hipwear cycle builtin_walking`.
    Cycle,
    /// `hipwear simulate ...`.
    Simulate(Box<RunOptions>),
    /// `hipwear sweep ...`: the grid axes and the shared options.
    Sweep {
        axes: Vec<(String, Vec<String>)>,
        options: Box<RunOptions>,
        jobs: usize,
    },
}

fn read_params_file(path: &str) -> Result<Params, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the parameter file {path}: {e}"))?;
    let parsed = if path.ends_with(".json") {
        Params::from_json_str(&text)
    } else if path.ends_with(".toml") {
        Params::from_toml_str(&text)
    } else {
        return Err(format!("the parameter file {path} must end in .toml or .json"));
    };
    parsed.map_err(|e| format!("in the parameter file {path}: {e}"))
}

/// Parses the arguments after the program name.
pub fn parse(argv: &[String]) -> Result<Command, String> {
    let Some(command) = argv.first() else {
        return Err("no command given; use `hipwear simulate`".into());
    };
    let rest = &argv[1..];
    match command.as_str() {
        "help" | "--help" | "-h" => Ok(Command::Help),
        "describe" => match rest {
            [] => Ok(Command::Describe {
                format: DescribeFormat::Text,
            }),
            [flag] if flag == "--xml" => Ok(Command::Describe {
                format: DescribeFormat::Xml,
            }),
            [flag] if flag == "--html" => Ok(Command::Describe {
                format: DescribeFormat::Html,
            }),
            [extra, ..] => Err(format!("`describe` takes `--xml` or `--html`, but got `{extra}`")),
        },
        "cycle" => match rest {
            [name] if name == "builtin_walking" => Ok(Command::Cycle),
            _ => Err("`cycle` takes the name of a builtin cycle: builtin_walking".into()),
        },
        "simulate" => {
            let (options, axes, _) = parse_run(rest, false)?;
            debug_assert!(axes.is_empty());
            Ok(Command::Simulate(Box::new(options)))
        }
        "sweep" => {
            let (options, axes, jobs) = parse_run(rest, true)?;
            if axes.is_empty() {
                return Err("`sweep` needs at least one axis NAME=V1,V2,...".into());
            }
            Ok(Command::Sweep {
                axes,
                options: Box::new(options),
                jobs,
            })
        }
        other => Err(format!(
            "unknown command `{other}`; the commands are simulate, sweep, describe, cycle, help"
        )),
    }
}

fn choice<T: Copy>(flag: &str, text: &str, items: &[(&str, T)]) -> Result<T, String> {
    items.iter().find(|(n, _)| *n == text).map(|(_, v)| *v).ok_or_else(|| {
        let names: Vec<&str> = items.iter().map(|(n, _)| *n).collect();
        format!("`{flag}` takes one of {}, not `{text}`", names.join(", "))
    })
}

#[allow(clippy::type_complexity)]
fn parse_run(rest: &[String], sweep: bool) -> Result<(RunOptions, Vec<(String, Vec<String>)>, usize), String> {
    let command = if sweep { "sweep" } else { "simulate" };
    let (mut json, mut quiet, mut cycles, mut period) = (false, false, 1.0, None);
    let (mut out, mut params_file, mut jobs) = (None, None, 0usize);
    let (mut csv, mut motion, mut forces, mut columns) = (None, None, None, None);
    let (mut frame, mut on) = (None, None);
    let (mut from, mut to, mut strides) = (None, None, None);
    let mut sets: Vec<(String, String)> = Vec::new();
    let mut activities: Vec<(String, String, f64)> = Vec::new();
    let mut axes: Vec<(String, Vec<String>)> = Vec::new();
    let mut it = rest.iter();
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| it.next().cloned().ok_or_else(|| format!("`{flag}` needs a value"));
        match arg.as_str() {
            "--json" => json = true,
            "--quiet" => quiet = true,
            "--cycles" => {
                let text = value("--cycles")?;
                cycles = text
                    .parse::<f64>()
                    .ok()
                    .filter(|c| c.is_finite() && *c > 0.0 && *c <= 1e4)
                    .ok_or_else(|| format!("`--cycles` needs a number of cycles between 0 and 10000, not `{text}`"))?;
            }
            "--period" => {
                let text = value("--period")?;
                period = Some(
                    text.parse::<f64>()
                        .ok()
                        .filter(|p| p.is_finite() && *p > 0.0)
                        .ok_or_else(|| format!("`--period` needs a time > 0 in s, not `{text}`"))?,
                );
            }
            "--from" | "--to" => {
                let flag = arg.as_str();
                let text = value(flag)?;
                let t = text
                    .parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite())
                    .ok_or_else(|| format!("`{flag}` needs a time in s, not `{text}`"))?;
                if flag == "--from" {
                    from = Some(t);
                } else {
                    to = Some(t);
                }
            }
            "--strides" => {
                let text = value("--strides")?;
                strides = Some(match text.as_str() {
                    "auto" => StrideChoice::Auto,
                    n => StrideChoice::Count(
                        n.parse::<usize>()
                            .ok()
                            .filter(|n| (1..=100_000).contains(n))
                            .ok_or_else(|| {
                                format!("`--strides` takes auto or a number of strides from 1 to 100000, not `{text}`")
                            })?,
                    ),
                });
            }
            "--out" => out = Some(PathBuf::from(value("--out")?)),
            "--params" => params_file = Some(value("--params")?),
            "--gait" => csv = Some(value("--gait")?),
            "--motion" => motion = Some(value("--motion")?),
            "--forces" => forces = Some(value("--forces")?),
            "--force-columns" => {
                let text = value("--force-columns")?;
                let parts: Vec<String> = text.split(',').map(|s| s.trim().to_string()).collect();
                let [x, y, z]: [String; 3] = parts
                    .try_into()
                    .map_err(|_| format!("`--force-columns` needs three names X,Y,Z, not `{text}`"))?;
                columns = Some([x, y, z]);
            }
            "--force-frame" => {
                frame = Some(choice(
                    "--force-frame",
                    &value("--force-frame")?,
                    &[
                        ("ground", ForceFrame::Ground),
                        ("pelvis", ForceFrame::Pelvis),
                        ("femur", ForceFrame::Femur),
                    ],
                )?)
            }
            "--force-on" => {
                on = Some(choice(
                    "--force-on",
                    &value("--force-on")?,
                    &[("femur", ForceBody::Femur), ("pelvis", ForceBody::Pelvis)],
                )?)
            }
            "--activity" if !sweep => {
                let text = value("--activity")?;
                let (gait, n) = parse_activity(&text)?;
                activities.push((text, gait, n));
            }
            "--jobs" if sweep => {
                let text = value("--jobs")?;
                jobs = text
                    .parse::<usize>()
                    .ok()
                    .filter(|j| (1..=256).contains(j))
                    .ok_or_else(|| format!("`--jobs` needs a number of threads from 1 to 256, not `{text}`"))?;
            }
            "--set" => {
                let text = value("--set")?;
                let (name, v) = text
                    .split_once('=')
                    .ok_or_else(|| format!("`--set {text}` must have the form NAME=VALUE"))?;
                sets.push((name.trim().to_string(), v.trim().to_string()));
            }
            axis if sweep && !axis.starts_with('-') && axis.contains('=') => {
                let (name, values) = axis.split_once('=').expect("contains =");
                let values: Vec<String> = values
                    .split(',')
                    .map(|v| v.trim().to_string())
                    .filter(|v| !v.is_empty())
                    .collect();
                if values.is_empty() {
                    return Err(format!("the sweep axis `{axis}` has no values"));
                }
                axes.push((name.trim().to_string(), values));
            }
            other => return Err(format!("unknown option `{other}` for `{command}`")),
        }
    }
    let mut params = match &params_file {
        Some(path) => read_params_file(path)?,
        None => Params::default(),
    };
    let cycle_period_given = sets.iter().any(|(n, _)| n == "cycle_period");
    for (name, v) in &sets {
        params
            .set_from_str(name, v)
            .map_err(|e| format!("--set {name}={v}: {e}"))?;
    }
    params.validate().map_err(|e| e.to_string())?;
    // The side is the user's when given (`--set side`, or a parameter file's other than the
    // default); else the force columns tell it.
    let side = (sets.iter().any(|(n, _)| n == "side") || params.side != Params::default().side).then_some(params.side);
    let opensim_options = |window| OpenSimOptions {
        side,
        force_columns: columns.clone(),
        frame,
        on,
        window,
    };
    let activities = activities
        .into_iter()
        .map(|(text, gait, cycles_per_year)| {
            let (gait, window) = split_activity_window(&text, &gait)?;
            let (name, gait) = activity_gait(&text, &gait, opensim_options(window))?;
            if matches!(gait, GaitChoice::Builtin) && window != (None, None) {
                return Err(format!(
                    "`--activity {text}`: a window `@T0:T1` selects part of a gait file; the builtin cycle has none"
                ));
            }
            Ok(ActivityChoice {
                gait,
                window,
                name,
                cycles_per_year,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    if !activities.is_empty() {
        if csv.is_some() || motion.is_some() || forces.is_some() {
            return Err("give the gaits either as `--activity` or as `--gait`/`--motion`, not both".into());
        }
        if sets.iter().any(|(n, _)| n == "cycles_per_year") {
            return Err(
                "with `--activity` each activity gives its own cycles per year; drop `--set cycles_per_year`".into(),
            );
        }
        if period.is_some() {
            return Err("with `--activity` each gait file is one cycle over its time span; drop `--period`".into());
        }
        if from.is_some() || to.is_some() {
            return Err("with `--activity` each activity takes its own window, `GAIT@T0:T1:CYCLES_PER_YEAR`; drop `--from`/`--to`".into());
        }
        if params.geometry_update_cycles != 0 {
            return Err("updating the cup surface (geometry_update_cycles > 0) runs one gait, not an activity mix; drop one of them".into());
        }
        if activities.len() > hipwear::surface::damage::MAX_ACTIVITIES {
            return Err(format!(
                "an activity mix takes at most {} activities, not {}",
                hipwear::surface::damage::MAX_ACTIVITIES,
                activities.len()
            ));
        }
    }
    let gait = match (csv, motion, forces) {
        (None, None, None) => GaitChoice::Builtin,
        (Some(path), None, None) => GaitChoice::Csv(path),
        (None, Some(motion), Some(forces)) => GaitChoice::OpenSim {
            motion,
            forces,
            options: opensim_options((from, to)),
        },
        (None, Some(_), None) => return Err("`--motion` needs `--forces FILE.sto` with the hip loads".into()),
        (None, None, Some(_)) => return Err("`--forces` needs `--motion FILE.mot` with the hip angles".into()),
        _ => return Err("give either `--gait FILE.csv` or `--motion` with `--forces`, not both".into()),
    };
    if matches!(gait, GaitChoice::Builtin) && activities.is_empty() {
        if from.is_some() || to.is_some() {
            return Err("`--from`/`--to` select part of a gait file (`--gait`, or `--motion` with `--forces`); the builtin cycle has none".into());
        }
        if strides.is_some() {
            return Err(
                "`--strides` tells how many strides a gait file holds; the builtin cycle is one (use `--cycles`)"
                    .into(),
            );
        }
    }
    if period.is_some() && strides.is_some_and(|s| s != StrideChoice::Count(1)) {
        return Err(
            "`--period` repeats the span as one cycle; it cannot be combined with `--strides` other than 1".into(),
        );
    }
    if cycles != 1.0 && strides.is_some_and(|s| s != StrideChoice::Count(1)) {
        return Err(format!(
            "`--cycles {cycles}` repeats the span as one cycle; it cannot be combined with `--strides` other than 1"
        ));
    }
    for (name, values) in &axes {
        let spec = hipwear::params::ParamSpec::find(name)
            .ok_or_else(|| hipwear::params::ParamSpec::unknown_name_message(name))?;
        for v in values {
            spec.parse(v).map_err(|e| format!("sweep axis {name}: {e}"))?;
        }
    }
    let kernel_threads = if sweep {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    };
    Ok((
        RunOptions {
            gait,
            activities,
            cycles,
            period,
            window: (from, to),
            strides,
            params,
            cycle_period_given,
            json,
            out,
            quiet,
            kernel_threads,
        },
        axes,
        jobs,
    ))
}

/// Splits `--activity GAIT[@T0:T1]:CYCLES_PER_YEAR` at its last colon; the number must be
/// positive.
fn parse_activity(text: &str) -> Result<(String, f64), String> {
    let (gait, n) = text.rsplit_once(':').ok_or_else(|| {
        format!("`--activity {text}` must have the form GAIT:CYCLES_PER_YEAR, e.g. builtin_walking:1.2e6")
    })?;
    let cycles = n
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|c| c.is_finite() && *c > 0.0)
        .ok_or_else(|| format!("`--activity {text}`: the cycles per year must be a number > 0, not `{n}`"))?;
    Ok((gait.trim().to_string(), cycles))
}

/// Splits `GAIT@T0:T1` into the gait and its window (`GAIT` alone: no window).
fn split_activity_window(text: &str, gait: &str) -> Result<(String, TimeWindow), String> {
    let Some((gait, window)) = gait.split_once('@') else {
        return Ok((gait.to_string(), (None, None)));
    };
    let bad =
        || format!("`--activity {text}`: the window after `@` must be T0:T1 in s, e.g. ik.mot+jr.sto@2.1:6.3:1e6");
    let (a, b) = window.split_once(':').ok_or_else(bad)?;
    let time = |s: &str| s.trim().parse::<f64>().ok().filter(|t| t.is_finite()).ok_or_else(bad);
    Ok((gait.to_string(), (Some(time(a)?), Some(time(b)?))))
}

/// The gait of an activity: `builtin_walking`, `FILE.csv` or `MOTION.mot+FORCES.sto`.
fn activity_gait(text: &str, gait: &str, options: OpenSimOptions) -> Result<(String, GaitChoice), String> {
    if gait == "builtin_walking" {
        return Ok((gait.into(), GaitChoice::Builtin));
    }
    if gait.ends_with(".csv") {
        return Ok((gait.into(), GaitChoice::Csv(gait.into())));
    }
    if let Some((motion, forces)) = gait.split_once('+') {
        if motion.ends_with(".mot") && forces.ends_with(".sto") {
            return Ok((
                gait.into(),
                GaitChoice::OpenSim {
                    motion: motion.into(),
                    forces: forces.into(),
                    options,
                },
            ));
        }
    }
    Err(format!(
        "`--activity {text}`: the gait must be builtin_walking, a FILE.csv or MOTION.mot+FORCES.sto, not `{gait}`"
    ))
}
