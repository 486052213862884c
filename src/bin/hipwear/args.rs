//! Command-line arguments.

use crate::usage::USAGE;
use clap::{Args, Parser, Subcommand, ValueEnum};
use hipwear::gait::readers::opensim::{ForceBody, ForceFrame, OpenSimOptions};
use hipwear::gait::trial::{StrideChoice, TimeWindow};
use hipwear::params::Params;
use std::path::{Path, PathBuf};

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
    /// Cutoff of the zero-lag low-pass filter on a gait file's forces (`--lowpass-forces`), Hz.
    pub lowpass_forces: Option<f64>,
    /// Cutoff of the zero-lag low-pass filter on a gait file's hip angles (`--lowpass-angles`), Hz.
    pub lowpass_angles: Option<f64>,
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
    let text = hipwear::gait::readers::without_byte_order_mark(&text);
    let parsed = if path.ends_with(".json") {
        Params::from_json_str(text)
    } else if path.ends_with(".toml") {
        Params::from_toml_str(text)
    } else {
        return Err(format!("the parameter file {path} must end in .toml or .json"));
    };
    parsed.map_err(|e| format!("in the parameter file {path}: {e}"))
}

/// The command line as clap reads it (`--help` and `help` print [`USAGE`]).
#[derive(Parser)]
#[command(name = "hipwear", override_help = USAGE, disable_help_subcommand = true, disable_version_flag = true)]
struct Cli {
    #[command(subcommand)]
    command: Sub,
}

#[derive(Subcommand)]
enum Sub {
    /// Prints the help.
    Help,
    /// Lists every FMU variable, or the model description (`--xml`) or the documentation page.
    Describe {
        #[arg(long, conflicts_with = "html")]
        xml: bool,
        #[arg(long)]
        html: bool,
    },
    /// Prints a builtin cycle as CSV.
    Cycle {
        #[arg(value_parser = ["builtin_walking"])]
        name: String,
    },
    /// Runs a gait.
    Simulate {
        #[command(flatten)]
        run: RunArgs,
        #[arg(long = "activity", value_name = "GAIT[@T0:T1]:CYCLES_PER_YEAR")]
        activities: Vec<String>,
    },
    /// Runs a grid of designs.
    Sweep {
        #[command(flatten)]
        run: RunArgs,
        /// The axes NAME=V1,V2,...
        #[arg(value_name = "NAME=V1,V2,...")]
        axes: Vec<String>,
        #[arg(long, value_parser = jobs)]
        jobs: Option<usize>,
    },
}

/// The options `simulate` and `sweep` share.
#[derive(Args)]
struct RunArgs {
    #[arg(long)]
    json: bool,
    #[arg(long)]
    quiet: bool,
    #[arg(long, value_parser = cycles)]
    cycles: Option<f64>,
    #[arg(long, value_parser = period, allow_negative_numbers = true)]
    period: Option<f64>,
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    params: Option<String>,
    #[arg(long = "gait")]
    csv: Option<String>,
    #[arg(long)]
    motion: Option<String>,
    #[arg(long)]
    forces: Option<String>,
    #[arg(long = "force-columns", value_parser = force_columns)]
    columns: Option<[String; 3]>,
    #[arg(long = "force-frame", value_enum)]
    frame: Option<FrameArg>,
    #[arg(long = "force-on", value_enum)]
    on: Option<BodyArg>,
    #[arg(long, value_parser = time, allow_negative_numbers = true)]
    from: Option<f64>,
    #[arg(long, value_parser = time, allow_negative_numbers = true)]
    to: Option<f64>,
    #[arg(long, value_parser = strides)]
    strides: Option<StrideChoice>,
    #[arg(long = "lowpass-forces", value_parser = cutoff, allow_negative_numbers = true)]
    lowpass_forces: Option<f64>,
    #[arg(long = "lowpass-angles", value_parser = cutoff, allow_negative_numbers = true)]
    lowpass_angles: Option<f64>,
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    sets: Vec<String>,
}

/// `--force-frame`.
#[derive(Clone, Copy, ValueEnum)]
enum FrameArg {
    Ground,
    Pelvis,
    Femur,
}

/// `--force-on`.
#[derive(Clone, Copy, ValueEnum)]
enum BodyArg {
    Femur,
    Pelvis,
}

fn cycles(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|c| c.is_finite() && *c > 0.0 && *c <= 1e4)
        .ok_or_else(|| format!("`--cycles` needs a number of cycles above 0 and at most 10000, not `{text}`"))
}

fn period(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|p| p.is_finite() && *p > 0.0)
        .ok_or_else(|| format!("`--period` needs a time > 0 in s, not `{text}`"))
}

fn cutoff(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|f| f.is_finite() && *f > 0.0)
        .ok_or_else(|| format!("`--lowpass-forces` needs a cutoff frequency > 0 in Hz, not `{text}`"))
}

fn time(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|t| t.is_finite())
        .ok_or_else(|| format!("`--from` and `--to` need a time in s, not `{text}`"))
}

fn jobs(text: &str) -> Result<usize, String> {
    text.parse::<usize>()
        .ok()
        .filter(|j| (1..=256).contains(j))
        .ok_or_else(|| format!("`--jobs` needs a number of threads from 1 to 256, not `{text}`"))
}

fn strides(text: &str) -> Result<StrideChoice, String> {
    match text {
        "auto" => Ok(StrideChoice::Auto),
        n => n
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=100_000).contains(n))
            .map(StrideChoice::Count)
            .ok_or_else(|| format!("`--strides` takes auto or a number of strides from 1 to 100000, not `{text}`")),
    }
}

fn force_columns(text: &str) -> Result<[String; 3], String> {
    let parts: Vec<String> = text.split(',').map(|s| s.trim().to_string()).collect();
    parts
        .try_into()
        .map_err(|_| format!("`--force-columns` needs three names X,Y,Z, not `{text}`"))
}

/// The first line of a clap error without its `error: ` prefix: one sentence, as the rest of
/// the command line's messages.
fn clap_sentence(e: &clap::Error) -> String {
    let text = e.to_string();
    let first = text.lines().next().unwrap_or("bad arguments");
    let mut sentence = first.strip_prefix("error: ").unwrap_or(first).to_string();
    if sentence.ends_with(':') {
        // "the following required arguments were not provided:" and the arguments below it.
        let missing: Vec<&str> = text
            .lines()
            .skip(1)
            .map(str::trim)
            .take_while(|l| !l.is_empty())
            .collect();
        sentence = format!("{} {}", sentence, missing.join(", "));
    }
    for line in text.lines().skip(1).map(str::trim) {
        if let Some(values) = line.strip_prefix("[possible values: ") {
            sentence += &format!("; it takes one of {}", values.trim_end_matches(']'));
        } else if let Some(tip) = line.strip_prefix("tip: ") {
            sentence += &format!("; {tip}");
        } else if let Some(usage) = line.strip_prefix("Usage: ") {
            if e.kind() == clap::error::ErrorKind::MissingRequiredArgument {
                sentence += &format!(" (usage: {usage})");
            }
        }
    }
    sentence
}

/// Parses the arguments after the program name: clap reads them, and the checks across
/// options are [`run_options`]'s.
pub fn parse(argv: &[String]) -> Result<Command, String> {
    if argv.is_empty() {
        return Err("no command given; use `hipwear simulate`".into());
    }
    let cli = match Cli::try_parse_from(std::iter::once("hipwear".to_string()).chain(argv.iter().cloned())) {
        Ok(cli) => cli,
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelp => return Ok(Command::Help),
        Err(e) if e.kind() == clap::error::ErrorKind::InvalidSubcommand => {
            return Err(format!(
                "unknown command `{}`; the commands are simulate, sweep, describe, cycle, help",
                argv[0]
            ))
        }
        Err(e) => return Err(clap_sentence(&e)),
    };
    match cli.command {
        Sub::Help => Ok(Command::Help),
        Sub::Describe { xml, html } => Ok(Command::Describe {
            format: if xml {
                DescribeFormat::Xml
            } else if html {
                DescribeFormat::Html
            } else {
                DescribeFormat::Text
            },
        }),
        Sub::Cycle { .. } => Ok(Command::Cycle),
        Sub::Simulate { run, activities } => Ok(Command::Simulate(Box::new(run_options(run, activities, None)?))),
        Sub::Sweep { run, axes, jobs } => {
            let options = run_options(run, Vec::new(), Some(&axes))?;
            let axes = sweep_axes(&axes)?;
            if axes.is_empty() {
                return Err("`sweep` needs at least one axis NAME=V1,V2,...".into());
            }
            Ok(Command::Sweep {
                axes,
                options: Box::new(options),
                jobs: jobs.unwrap_or(0),
            })
        }
    }
}

/// The axes `NAME=V1,V2,...` of a sweep, each value checked against its parameter.
fn sweep_axes(texts: &[String]) -> Result<Vec<(String, Vec<String>)>, String> {
    let mut axes: Vec<(String, Vec<String>)> = Vec::with_capacity(texts.len());
    for axis in texts {
        let Some((name, values)) = axis.split_once('=') else {
            return Err(format!(
                "unknown option `{axis}` for `sweep`; an axis has the form NAME=V1,V2,..."
            ));
        };
        let values: Vec<String> = values
            .split(',')
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
            .collect();
        if values.is_empty() {
            return Err(format!("the sweep axis `{axis}` has no values"));
        }
        let name = name.trim().to_string();
        let spec = hipwear::params::ParamSpec::find(&name)
            .ok_or_else(|| hipwear::params::ParamSpec::unknown_name_message(&name))?;
        if axes.iter().any(|(other, _)| *other == name) {
            return Err(format!(
                "the sweep names `{name}` in two axes; give its values in one, e.g. {name}=V1,V2"
            ));
        }
        let mut parsed: Vec<(&String, hipwear::params::ParamValue)> = Vec::with_capacity(values.len());
        for v in &values {
            let value = spec.parse(v).map_err(|e| format!("sweep axis {name}: {e}"))?;
            if let Some((first, _)) = parsed.iter().find(|(_, p)| *p == value) {
                return Err(format!(
                    "the sweep axis `{name}` gives one value twice (`{first}` and `{v}`), which would run one design twice"
                ));
            }
            parsed.push((v, value));
        }
        axes.push((name, values));
    }
    Ok(axes)
}

/// The options of a run from the parsed arguments: the parameters (file, then `--set`), the
/// gait or the activities, and the checks across options. `sweep_axes` is `Some` for a sweep.
fn run_options(a: RunArgs, activity_texts: Vec<String>, sweep_axes: Option<&[String]>) -> Result<RunOptions, String> {
    let sweep = sweep_axes.is_some();
    let cycles = a.cycles.unwrap_or(1.0);
    let (period, from, to, strides, columns) = (a.period, a.from, a.to, a.strides, a.columns);
    let frame = a.frame.map(|f| match f {
        FrameArg::Ground => ForceFrame::Ground,
        FrameArg::Pelvis => ForceFrame::Pelvis,
        FrameArg::Femur => ForceFrame::Femur,
    });
    let on = a.on.map(|b| match b {
        BodyArg::Femur => ForceBody::Femur,
        BodyArg::Pelvis => ForceBody::Pelvis,
    });
    let mut sets: Vec<(String, String)> = Vec::with_capacity(a.sets.len());
    for text in &a.sets {
        let (name, v) = text
            .split_once('=')
            .ok_or_else(|| format!("`--set {text}` must have the form NAME=VALUE"))?;
        sets.push((name.trim().to_string(), v.trim().to_string()));
    }
    let mut activities: Vec<(String, String, f64)> = Vec::with_capacity(activity_texts.len());
    for text in activity_texts {
        let (gait, n) = parse_activity(&text)?;
        activities.push((text, gait, n));
    }
    let (csv, motion, forces) = (a.csv, a.motion, a.forces);
    let mut params = match &a.params {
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
        if a.lowpass_forces.is_some() {
            return Err("`--lowpass-forces` filters the forces of a gait file; the builtin cycle's are smooth".into());
        }
        if a.lowpass_angles.is_some() {
            return Err("`--lowpass-angles` filters the angles of a gait file; the builtin cycle's are smooth".into());
        }
        if period.is_some() {
            return Err(
                "`--period` repeats a gait file's span as a cycle; the builtin cycle is one (use `--cycles`)".into(),
            );
        }
    }
    let any_trial = if activities.is_empty() {
        matches!(gait, GaitChoice::OpenSim { .. })
    } else {
        activities.iter().any(|a| matches!(a.gait, GaitChoice::OpenSim { .. }))
    };
    if !any_trial {
        let given = [
            (columns.is_some(), "--force-columns"),
            (frame.is_some(), "--force-frame"),
            (on.is_some(), "--force-on"),
        ];
        if let Some((_, option)) = given.iter().find(|(g, _)| *g) {
            let instead = if !activities.is_empty() {
                "no activity is an OpenSim trial (MOTION.mot+FORCES.sto)"
            } else if matches!(gait, GaitChoice::Builtin) {
                "the builtin cycle has none"
            } else {
                "a CSV gait's loads are its hip_force_x, _y, _z, read with the parameters load_frame and load_convention"
            };
            return Err(format!(
                "`{option}` tells how to read an OpenSim force storage (`--forces FILE.sto`); {instead}"
            ));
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
    if let Some(dir) = &a.out {
        output_folder_can_be_written(dir)?;
    }
    let kernel_threads = if sweep {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    };
    Ok(RunOptions {
        gait,
        activities,
        cycles,
        period,
        window: (from, to),
        strides,
        lowpass_forces: a.lowpass_forces,
        lowpass_angles: a.lowpass_angles,
        params,
        cycle_period_given,
        json: a.json,
        out: a.out,
        quiet: a.quiet,
        kernel_threads,
    })
}

/// Refuses, before any work, an `--out` folder that is not a folder that can be written and
/// cannot be made: a file is created and removed in the folder, or in the nearest folder
/// above it that exists, so that bad input leaves nothing behind and a run of minutes is not
/// lost at its end.
fn output_folder_can_be_written(dir: &Path) -> Result<(), String> {
    let shown = dir.display();
    if dir.exists() && !dir.is_dir() {
        return Err(format!("`--out {shown}` is a file, not a folder"));
    }
    let mut existing = dir;
    while !existing.exists() {
        existing = match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    if !existing.is_dir() {
        return Err(format!(
            "`--out {shown}`: the folder cannot be made, as {} is a file",
            existing.display()
        ));
    }
    let probe = existing.join(format!(".hipwear-write-test-{}", std::process::id()));
    match std::fs::OpenOptions::new().write(true).create_new(true).open(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if existing == dir => Err(format!("`--out {shown}`: the folder cannot be written: {e}")),
        Err(e) => Err(format!(
            "`--out {shown}`: the folder cannot be made in {}: {e}",
            existing.display()
        )),
    }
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

/// The gait of an activity: `builtin_walking`, `FILE.csv` or `MOTION.mot+FORCES.sto` (either
/// file `.mot` or `.sto`: a states table is a `.sto` motion).
fn activity_gait(text: &str, gait: &str, options: OpenSimOptions) -> Result<(String, GaitChoice), String> {
    if gait == "builtin_walking" {
        return Ok((gait.into(), GaitChoice::Builtin));
    }
    if gait.ends_with(".csv") {
        return Ok((gait.into(), GaitChoice::Csv(gait.into())));
    }
    if let Some((motion, forces)) = gait.split_once('+') {
        let storage = |path: &str| path.ends_with(".mot") || path.ends_with(".sto");
        if storage(motion) && storage(forces) {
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
