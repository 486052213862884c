//! Building a model from the command line's options, and running it with an optional time
//! series and progress bar.

use crate::args::{GaitChoice, RunOptions};
use hipwear::gait::readers::{csv, opensim};
use hipwear::gait::tabulated::TabulatedGait;
use hipwear::gait::{GaitSignal, LoadSpec};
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
    /// What the gait is, for the table's title.
    pub label: String,
    /// A warning about the gait, if any.
    pub warning: Option<String>,
}

fn periodic(mut gait: TabulatedGait, o: &RunOptions) -> (TabulatedGait, f64, Option<String>) {
    let period = o.period.unwrap_or_else(|| gait.duration());
    let mut warning = None;
    if o.cycles != 1.0 || o.period.is_some() {
        if o.period.is_none() {
            let mismatch = gait.closure_mismatch();
            if mismatch > 0.05 {
                warning = Some(format!(
                    "the gait's last sample differs from its first by {:.0}% of a signal's range: repeated as a cycle it jumps at every period (give --period, or trim the file to one cycle)",
                    mismatch * 100.0
                ));
            }
        }
        gait.period = Some(period);
    }
    (gait, period, warning)
}

/// The model the options describe. Errors are bad input (exit status 2).
pub fn prepare(o: &RunOptions) -> Result<Prepared, String> {
    let mut params: Params = o.params.clone();
    let (signal, period, start, label, warning): (Box<dyn GaitSignal>, f64, f64, String, Option<String>) = match &o.gait
    {
        GaitChoice::Builtin => {
            params.input_source = InputSource::BuiltinWalking;
            let signal = hipwear::model::builtin_signal(&params).expect("builtin");
            (
                signal,
                hipwear::gait::builtin::WALKING_PERIOD,
                0.0,
                "builtin walking".into(),
                None,
            )
        }
        GaitChoice::Csv(path) => {
            params.input_source = InputSource::Host;
            let spec = LoadSpec {
                convention: params.load_convention,
                frame: params.load_frame,
            };
            let gait = csv::read(path, params.body_weight(), spec).map_err(|e| e.to_string())?;
            let start = gait.span.0;
            let (gait, period, warning) = periodic(gait, o);
            (Box::new(gait), period, start, path.clone(), warning)
        }
        GaitChoice::OpenSim {
            motion,
            forces,
            options,
        } => {
            params.input_source = InputSource::Host;
            let gait = opensim::read(motion, forces, options).map_err(|e| e.to_string())?;
            params.load_convention = gait.spec.convention;
            params.load_frame = gait.spec.frame;
            let start = gait.span.0;
            let (gait, period, warning) = periodic(gait, o);
            (Box::new(gait), period, start, format!("{motion} + {forces}"), warning)
        }
    };
    if !o.cycle_period_given {
        params.cycle_period = period;
    }
    debug_assert!(matches!(
        params.load_convention,
        LoadConvention::Drive | LoadConvention::JointReaction
    ));
    debug_assert!(matches!(params.load_frame, LoadFrame::Pelvis | LoadFrame::Femur));
    let end = start + o.cycles * period;
    let mut model = HipModel::new(params, signal, RunWindow { start, end: Some(end) }).map_err(|e| e.to_string())?;
    model.set_kernel_threads(o.kernel_threads);
    Ok(Prepared {
        model,
        window: (start, end),
        label,
        warning,
    })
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
/// the updated cup surface are simulated first (their time is part of `run_time_s`).
pub fn summarize(model: &HipModel, started: std::time::Instant) -> Result<hipwear::summary::Summary, ModelError> {
    let years = if model.params().geometry_update_cycles > 0 {
        Some(model.evolve_service(hipwear::model::evolution::CreepForm::Totals)?)
    } else {
        None
    };
    let summary = hipwear::summary::Summary::of(model, started.elapsed().as_secs_f64());
    Ok(match years {
        Some(years) => summary.with_evolution(&years),
        None => summary,
    })
}

/// A warning when surface updates run at settings finer than docs/multiyear.md recommends
/// (each update simulates a cycle: at rho 360 and 1e-4 s it costs about 60 times more).
pub fn slow_update_warning(p: &hipwear::params::Params) -> Option<String> {
    (p.geometry_update_cycles > 0 && (p.mesh_resolution > 180 || p.wear_sample_interval < 3.5e-4)).then(|| {
        format!(
            "updating the cup surface at mesh_resolution {} and wear_sample_interval {:e} s takes minutes per year (the first year at 360 and 1e-4 s: about 3 minutes here); docs/multiyear.md recommends 90 and 7e-4 s, which gave that year within 0.1% in 3 s",
            p.mesh_resolution, p.wear_sample_interval
        )
    })
}
