//! Building a model from the command line's options, and running it with an optional time
//! series and progress bar.

use crate::args::{GaitChoice, RunOptions};
use hipwear::gait::readers::{csv, opensim};
use hipwear::gait::tabulated::TabulatedGait;
use hipwear::gait::trial::{self, Plan, StrideChoice, TimeWindow};
use hipwear::gait::{GaitSignal, LoadSpec};
use hipwear::model::evolution::WornSurface;
use hipwear::model::{HipModel, ModelError, RunWindow};
use hipwear::params::{InputSource, LoadConvention, LoadFrame, Params};
use hipwear::report::timeseries::{self, Row};
use std::io::{IsTerminal, Write};

/// A model ready to run to `end`.
pub struct Prepared {
    /// The model.
    pub model: HipModel,
    /// Start and end of the run, s.
    pub window: (f64, f64),
    /// Each stride of the run (start, end), s; empty when the run repeats its span as a cycle
    /// a number of times other than one.
    pub strides: Vec<(f64, f64)>,
    /// Strides (cycles) the annual figures divide the run's damage by, 1.
    pub stride_count: f64,
    /// What the gait is, for the table's title.
    pub label: String,
    /// Warnings about the gait (implausible but run).
    pub warnings: Vec<String>,
    /// Notes about the gait (what was left out).
    pub notes: Vec<String>,
    /// Whether the gait comes from a file (the limits' messages then name likely causes).
    pub from_file: bool,
}

/// A file's span repeated as a cycle (`--cycles` other than 1, or `--period`): the span must
/// be one stride, and the period at most the span.
fn repeated(gait: &mut TabulatedGait, o: &RunOptions, window: (f64, f64), label: &str) -> Result<Plan, String> {
    let span = window.1 - window.0;
    if let Some(p) = o.period {
        if p > span + 1e-9 {
            return Err(format!(
                "{label}: `--period {p}` is longer than the data to run ({span:.4} s, from {} to {} s); the period must lie inside the data",
                window.0, window.1
            ));
        }
    }
    if o.strides.is_none() {
        let found = trial::plan(gait, window, StrideChoice::Auto);
        if found.strides.len() > 1 {
            return Err(format!(
                "{label}: `--cycles`/`--period` repeat the span {} to {} s as one cycle, but it holds {} strides; choose one stride with `--from`/`--to`, or give `--strides 1` to repeat the span anyway",
                window.0,
                window.1,
                found.strides.len()
            ));
        }
    }
    gait.span = window;
    let period = o.period.unwrap_or(span);
    let mut warnings = Vec::new();
    if o.period.is_none() {
        let mismatch = gait.closure_mismatch();
        if mismatch > 0.05 {
            warnings.push(format!(
                "the gait's last sample differs from its first by {:.0}% of a signal's range: repeated as a cycle it jumps at every period (give --period, or trim the file to one cycle)",
                mismatch * 100.0
            ));
        }
    }
    gait.period = Some(period);
    let end = window.0 + o.cycles * period;
    Ok(Plan {
        run: (window.0, end),
        strides: if o.cycles == 1.0 {
            vec![(window.0, end)]
        } else {
            Vec::new()
        },
        cycle_period: period,
        notes: Vec::new(),
        warnings,
    })
}

/// The gait's forces and hip angles low-pass filtered where the options ask
/// (`--lowpass-forces`, `--lowpass-angles`), before its strides are found; returns the gait's
/// label, which then says so. Errors name the file.
fn filtered(gait: &mut TabulatedGait, o: &RunOptions, label: String) -> Result<String, String> {
    let mut said = Vec::new();
    if let Some(cutoff) = o.lowpass_forces {
        gait.lowpass_forces(cutoff).map_err(|e| format!("{label}: {e}"))?;
        said.push(format!("forces low-pass filtered at {cutoff} Hz"));
    }
    if let Some(cutoff) = o.lowpass_angles {
        gait.lowpass_angles(cutoff).map_err(|e| format!("{label}: {e}"))?;
        said.push(format!("angles low-pass filtered at {cutoff} Hz"));
    }
    Ok(if said.is_empty() {
        label
    } else {
        format!("{label} ({})", said.join(", "))
    })
}

/// The plan of a file gait: its window, its strides and the checks on its content.
fn file_plan(
    gait: &mut TabulatedGait,
    o: &RunOptions,
    window: TimeWindow,
    body_weight: f64,
    label: &str,
) -> Result<Plan, String> {
    let window = (window.0.unwrap_or(gait.span.0), window.1.unwrap_or(gait.span.1));
    let mut plan = if o.cycles != 1.0 || o.period.is_some() {
        repeated(gait, o, window, label)?
    } else {
        trial::plan(gait, window, o.strides.unwrap_or(StrideChoice::Auto))
    };
    trial::check_peak_load(gait, plan.run, body_weight, label)?;
    let strides = if plan.strides.is_empty() {
        vec![plan.run]
    } else {
        plan.strides.clone()
    };
    plan.warnings.extend(trial::check_flexion(gait, &strides, label)?);
    plan.warnings.extend(trial::check_angle_noise(gait, label));
    Ok(plan)
}

/// The model the options describe, with `window` the part of a gait file to run (s). Errors
/// are bad input (exit status 2).
pub fn prepare(o: &RunOptions) -> Result<Prepared, String> {
    prepare_window(o, o.window)
}

/// [`prepare`] with the window given (an activity's own).
pub fn prepare_window(o: &RunOptions, window: TimeWindow) -> Result<Prepared, String> {
    let mut params: Params = o.params.clone();
    let (signal, plan, label): (Box<dyn GaitSignal>, Plan, String) = match &o.gait {
        GaitChoice::Builtin => {
            params.input_source = InputSource::BuiltinWalking;
            let signal = hipwear::model::builtin_signal(&params).expect("builtin");
            let period = hipwear::gait::builtin::WALKING_PERIOD;
            let plan = Plan {
                run: (0.0, o.cycles * period),
                strides: if o.cycles == 1.0 {
                    vec![(0.0, period)]
                } else {
                    Vec::new()
                },
                cycle_period: period,
                notes: Vec::new(),
                warnings: Vec::new(),
            };
            (signal, plan, "builtin walking".into())
        }
        GaitChoice::Csv(path) => {
            params.input_source = InputSource::Host;
            let spec = LoadSpec {
                convention: params.load_convention,
                frame: params.load_frame,
            };
            let read = csv::read(path, params.body_weight(), spec, window).map_err(|e| e.to_string())?;
            let mut gait = read.gait;
            let shown = filtered(&mut gait, o, path.clone())?;
            let mut plan = file_plan(&mut gait, o, window, params.body_weight(), path)?;
            if read.forces_in_body_weight {
                plan.notes.push(format!(
                    "{path}: the forces in %BW are scaled by body_mass {} kg (--set body_mass=KG for the patient's)",
                    params.body_mass
                ));
            }
            (Box::new(gait), plan, shown)
        }
        GaitChoice::OpenSim {
            motion,
            forces,
            options,
        } => {
            params.input_source = InputSource::Host;
            let mut options = options.clone();
            options.window = window;
            let trial = opensim::read(motion, forces, &options).map_err(|e| e.to_string())?;
            let mut gait = trial.gait;
            params.side = trial.side;
            params.load_convention = gait.spec.convention;
            params.load_frame = gait.spec.frame;
            let label = format!("{motion} + {forces}");
            let shown = filtered(&mut gait, o, label.clone())?;
            let plan = file_plan(&mut gait, o, window, params.body_weight(), &label)?;
            (Box::new(gait), plan, shown)
        }
    };
    if !o.cycle_period_given {
        params.cycle_period = plan.cycle_period;
    }
    debug_assert!(matches!(
        params.load_convention,
        LoadConvention::Drive | LoadConvention::JointReaction
    ));
    debug_assert!(matches!(params.load_frame, LoadFrame::Pelvis | LoadFrame::Femur));
    let (start, end) = plan.run;
    let mut model = HipModel::new(params, signal, RunWindow { start, end: Some(end) }).map_err(|e| e.to_string())?;
    model.set_kernel_threads(o.kernel_threads);
    Ok(Prepared {
        model,
        window: plan.run,
        stride_count: (end - start) / plan.cycle_period,
        strides: plan.strides,
        from_file: !matches!(o.gait, GaitChoice::Builtin),
        label,
        warnings: plan.warnings,
        notes: plan.notes,
    })
}

/// Adds the span keys of a run to its summary: `window_s`, `stride_count`, and `strides`
/// when the run is one stride (its own figures).
pub fn with_span(mut summary: hipwear::summary::Summary, p: &Prepared) -> hipwear::summary::Summary {
    summary.window_s = Some([p.window.0, p.window.1]);
    summary.stride_count = Some(p.stride_count);
    if let [one] = p.strides.as_slice() {
        summary.strides = Some(vec![hipwear::summary::StrideFigures::of(&summary, one.0)]);
    }
    summary
}

/// Runs one stride of a prepared trial on its own (a fresh model from the stride's heel
/// strike, as one cycle) and returns its figures; kernel threads: one.
pub fn stride_figures(p: &Prepared, stride: (f64, f64)) -> Result<hipwear::summary::StrideFigures, ModelError> {
    let mut params = p.model.params().clone();
    params.cycle_period = stride.1 - stride.0;
    let signal = p.model.signal().0.clone_box();
    let mut model = HipModel::new(
        params,
        signal,
        RunWindow {
            start: stride.0,
            end: Some(stride.1),
        },
    )?;
    model.set_kernel_threads(1);
    model.advance_to(stride.1)?;
    Ok(hipwear::summary::StrideFigures::of(
        &hipwear::summary::Summary::of(&model, 0.0),
        stride.0,
    ))
}

/// `f` of every item on `jobs` threads (at most one an item), in the items' order, with a
/// progress bar labelled `label(done, total)` unless `quiet`: the sweep's designs and a
/// trial's strides.
pub fn in_parallel<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    quiet: bool,
    label: impl Fn(usize, usize) -> String + Sync,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<R>>> = items.iter().map(|_| std::sync::Mutex::new(None)).collect();
    let progress = std::sync::Mutex::new(Progress::new(!quiet));
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(items.len()) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(item) = items.get(k) else { break };
                let result = f(item);
                *results[k].lock().expect("a result's slot") = Some(result);
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress
                    .lock()
                    .expect("the progress bar")
                    .show(n as f64, items.len() as f64, &label(n, items.len()));
            });
        }
    });
    progress.into_inner().expect("the progress bar").finish();
    results
        .into_iter()
        .map(|r| r.into_inner().expect("a result's slot").expect("every item ran"))
        .collect()
}

/// A progress bar on standard error, shown only on a terminal and unless quiet.
pub struct Progress {
    shown: bool,
    last: usize,
}

impl Progress {
    /// A bar, visible when `visible` and standard error is a terminal.
    pub fn new(visible: bool) -> Progress {
        Progress {
            shown: visible && std::io::stderr().is_terminal(),
            last: usize::MAX,
        }
    }

    /// Whether the bar is shown.
    pub fn visible(&self) -> bool {
        self.shown
    }

    /// Shows `done` of `total` with a label.
    pub fn show(&mut self, done: f64, total: f64, what: &str) {
        if !self.shown {
            return;
        }
        let percent = ((done / total).clamp(0.0, 1.0) * 100.0) as usize;
        if percent == self.last {
            return;
        }
        self.last = percent;
        let filled = percent * 30 / 100;
        eprint!(
            "\r[{}{}] {percent:3}% {what}",
            "#".repeat(filled),
            " ".repeat(30 - filled)
        );
        let _ = std::io::stderr().flush();
    }

    /// Clears the bar.
    pub fn finish(&mut self) {
        if self.shown && self.last != usize::MAX {
            eprint!("\r{}\r", " ".repeat(60));
        }
    }
}

/// Interval of the recorded time series, s.
pub const SERIES_INTERVAL: f64 = 1e-3;

/// Runs the model to the end of its window, recording the time series when asked (then in
/// steps of [`SERIES_INTERVAL`]; else, with the progress bar shown, in hundredths of the run,
/// and otherwise in one call, so that each full batch is applied while the next one fills:
/// the step sequence does not depend on the pieces).
pub fn run(p: &mut Prepared, record: bool, progress: &mut Progress) -> Result<Vec<Row>, ModelError> {
    let (start, end) = p.window;
    let mut rows = Vec::new();
    let interval = if record {
        SERIES_INTERVAL
    } else if progress.visible() {
        (end - start) / 100.0
    } else {
        end - start
    };
    let chunks = ((end - start) / interval).round().max(1.0) as usize;
    if record {
        rows.push(timeseries::record(&p.model));
    }
    let label = p.label.clone();
    // The pieces for the progress bar and the series need no sums: the samples are applied in
    // whole batches, and the rest at the end (after a failure too).
    let mut outcome = Ok(());
    for k in 1..=chunks {
        let t = if k == chunks { end } else { start + k as f64 * interval };
        outcome = p.model.advance_to_deferred(t);
        if outcome.is_err() {
            break;
        }
        if record {
            rows.push(timeseries::record(&p.model));
        }
        progress.show(k as f64, chunks as f64, &label);
    }
    p.model.apply_pending_samples();
    outcome?;
    progress.finish();
    Ok(rows)
}

/// The summary of a finished run; with `geometry_update_cycles` > 0 the years of service on
/// the updated cup surface are simulated first (their time is part of `run_time_s`), and
/// updates that overshot are warned of (printed, and in the summary's `warnings`); the surface
/// they leave comes beside the summary. `progress` shows the surface updates (year and update)
/// on a terminal.
pub fn summarize(
    model: &HipModel,
    started: std::time::Instant,
    progress: &mut Progress,
) -> Result<(hipwear::summary::Summary, Option<WornSurface>), ModelError> {
    let service = if model.params().geometry_update_cycles > 0 {
        let service = model.evolve_service_reporting(hipwear::model::evolution::CreepForm::Totals, &mut |u| {
            let what = format!(
                "year {} of {}, surface update {} of {}",
                u.year,
                model.params().service_years,
                u.done,
                u.total
            );
            progress.show(u.done as f64, u.total as f64, &what);
        });
        progress.finish();
        Some(service?)
    } else {
        None
    };
    let summary = hipwear::summary::Summary::of(model, started.elapsed().as_secs_f64());
    Ok(match service {
        Some(service) => {
            let years = &service.years;
            let mut summary = summary.with_evolution(years);
            let overshoot = hipwear::model::evolution::overshoot_warning(years, model.params().geometry_update_cycles);
            let unsearched = service.mean_pressure_note.map(str::to_string);
            for w in overshoot.into_iter().chain(unsearched) {
                eprintln!("hipwear: warning: {w}");
                summary.warnings.push(w);
            }
            (summary, Some(service.surface))
        }
        None => (summary, None),
    })
}

/// The warnings a finished run leaves in its model: the model's own (taken from it), then the
/// swing of the head centre's path when it is large.
pub fn model_warnings(model: &mut HipModel) -> Vec<String> {
    let swing = model.stats().swing_warning(model.params(), None);
    let mut warnings = model.take_warnings();
    warnings.extend(swing);
    warnings
}

/// A warning when surface updates run on a grid the user set finer than `accuracy` would
/// choose (each update simulates a cycle, so the cost of the grid is paid once per update).
pub fn slow_update_warning(model: &hipwear::HipModel) -> Option<String> {
    let p = model.params();
    let chosen = hipwear::params::Params {
        mesh_resolution: 0,
        wear_sample_interval: 0.0,
        ..p.clone()
    }
    .grid();
    (p.geometry_update_cycles > 0
        && model.grid_chosen_by() == hipwear::params::GridChosenBy::User
        && (p.mesh_resolution > 2 * chosen.mesh_resolution
            || p.wear_sample_interval < 0.5 * chosen.wear_sample_interval))
        .then(|| {
            format!(
                "updating the cup surface at mesh_resolution {} and wear_sample_interval {:e} s simulates a cycle on that grid at every update; accuracy {:e} would choose {} and {:e} s (docs/accuracy.md)",
                p.mesh_resolution, p.wear_sample_interval, p.accuracy, chosen.mesh_resolution, chosen.wear_sample_interval
            )
        })
}
