//! `hipwear`: the command line of the HipWear model (docs/interface.md).

mod args;
mod report;
mod run;
mod sweep;
mod usage;

use args::{Command, DescribeFormat, RunOptions};
use hipwear::model::ModelError;
use hipwear::summary::Summary;
use std::process::ExitCode;

/// Exit status for bad input (arguments, parameters, files).
const EXIT_USAGE: u8 = 2;
/// Exit status for a model run that failed (integration).
const EXIT_RUN: u8 = 1;
/// Exit status for a run stopped at a validity limit (pressure, penetration, dislocation).
const EXIT_LIMIT: u8 = 3;

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let command = match args::parse(&argv) {
        Ok(c) => c,
        Err(message) => {
            eprintln!("hipwear: {message}");
            eprintln!("Try `hipwear help`.");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    match command {
        Command::Help => emit(usage::USAGE),
        Command::Describe { format } => emit(&match format {
            DescribeFormat::Text => report::describe(),
            DescribeFormat::Xml => hipwear::fmi2::xml::model_description(),
            DescribeFormat::Html => hipwear::fmi2::docs::documentation_html(),
        }),
        Command::Cycle => {
            let params = hipwear::params::Params::default();
            let signal = hipwear::model::builtin_signal(&params).expect("builtin walking");
            emit(&hipwear::gait::table::to_csv(
                signal.as_ref(),
                hipwear::gait::builtin::WALKING_PERIOD,
                1e-3,
            ))
        }
        Command::Simulate(o) => simulate(&o),
        Command::Sweep { axes, options, jobs } => sweep(&axes, &options, jobs),
    }
}

fn usage_error(message: &str) -> ExitCode {
    eprintln!("hipwear: {message}");
    ExitCode::from(EXIT_USAGE)
}

/// One run that ended, with its wall time, s.
struct Finished {
    prepared: run::Prepared,
    series: Vec<hipwear::report::timeseries::Row>,
    run_time_s: f64,
    /// The warnings printed (the gait's and the run's).
    warnings: Vec<String>,
}

/// Where a validity limit stopped a run on a gait file, the usual causes.
const LIKELY_CAUSES: &str = "with a recorded trial this usually means the force's sign (`--force-on femur|pelvis`, or the parameter load_convention), the angles' units (inDegrees in the .mot header, [deg] or [rad] in a CSV) or the force's frame (`--force-frame`) is wrong";

/// Runs a prepared model (set up in `setup` s, counted in its run time); an error is the
/// exit status to return.
fn run_one(
    o: &RunOptions,
    mut prepared: run::Prepared,
    setup: std::time::Duration,
    progress_label: Option<&str>,
) -> Result<Finished, ExitCode> {
    let started = std::time::Instant::now();
    if let Some(w) = run::slow_update_warning(&prepared.model) {
        eprintln!("hipwear: warning: {w}");
    }
    let prefix = progress_label.map(|l| format!("{l}: ")).unwrap_or_default();
    let mut warnings: Vec<String> = prepared.warnings.iter().map(|w| format!("{prefix}{w}")).collect();
    for w in &warnings {
        eprintln!("hipwear: warning: {w}");
    }
    for n in &prepared.notes {
        eprintln!("hipwear: note: {prefix}{n}");
    }
    let mut progress = run::Progress::new(!o.quiet && prepared.stride_count > 2.0);
    let result = run::run(&mut prepared, o.out.is_some(), &mut progress);
    for w in run::model_warnings(&mut prepared.model) {
        let w = format!("{prefix}{w}");
        eprintln!("hipwear: warning: {w}");
        warnings.push(w);
    }
    let series = result.map_err(|e| {
        let place = progress_label.map(|l| format!(" in {l}")).unwrap_or_default();
        match e {
            ModelError::Limit(v) if prepared.from_file => {
                eprintln!("hipwear: {v}{place}; {LIKELY_CAUSES}");
                ExitCode::from(EXIT_LIMIT)
            }
            ModelError::Limit(v) => {
                eprintln!("hipwear: {v}{place}");
                ExitCode::from(EXIT_LIMIT)
            }
            e => {
                eprintln!(
                    "hipwear: the simulation{place} failed at t = {:.6} s: {e}",
                    prepared.model.time()
                );
                ExitCode::from(EXIT_RUN)
            }
        }
    })?;
    Ok(Finished {
        prepared,
        series,
        run_time_s: (setup + started.elapsed()).as_secs_f64(),
        warnings,
    })
}

/// Prepares every activity of a mix (so that any bad input stops it before a run), runs them
/// and reports the year.
fn simulate_mix(o: &RunOptions) -> ExitCode {
    let started = std::time::Instant::now();
    let mut prepared = Vec::with_capacity(o.activities.len());
    for a in &o.activities {
        let mut one = o.clone();
        one.gait = a.gait.clone();
        one.activities.clear();
        one.params.cycles_per_year = a.cycles_per_year;
        let setup = std::time::Instant::now();
        match run::prepare_window(&one, a.window) {
            Ok(p) => prepared.push((p, setup.elapsed())),
            Err(e) => return usage_error(&e),
        }
    }
    let mut finished = Vec::with_capacity(prepared.len());
    for ((p, setup), activity) in prepared.into_iter().zip(&o.activities) {
        match run_one(o, p, setup, Some(&format!("activity {}", activity.name))) {
            Ok(f) => finished.push(f),
            Err(status) => return status,
        }
    }
    let runs: Vec<hipwear::summary::ActivityRun> = finished
        .iter()
        .zip(&o.activities)
        .map(|(f, a)| hipwear::summary::ActivityRun {
            name: a.name.clone(),
            model: &f.prepared.model,
            run_time_s: f.run_time_s,
        })
        .collect();
    let mut summary = match Summary::of_mix(&runs, started.elapsed().as_secs_f64()) {
        Ok(s) => s,
        Err(e) => return usage_error(&e),
    };
    summary.warnings = finished.iter().flat_map(|f| f.warnings.iter().cloned()).collect();
    for (a, f) in summary.activities.iter_mut().flatten().zip(&finished) {
        a.summary.window_s = Some([f.prepared.window.0, f.prepared.window.1]);
        a.summary.stride_count = Some(f.prepared.stride_count);
    }
    let study: Vec<hipwear::report::StudyRun> = finished
        .iter()
        .map(|f| hipwear::report::StudyRun {
            model: &f.prepared.model,
            series: &f.series,
        })
        .collect();
    report_summary(
        o,
        &summary,
        &study,
        None,
        &format!("activity mix of {}", o.activities.len()),
    )
}

fn simulate(o: &RunOptions) -> ExitCode {
    if !o.activities.is_empty() {
        return simulate_mix(o);
    }
    let started = std::time::Instant::now();
    let prepared = match run::prepare(o) {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    let finished = match run_one(o, prepared, started.elapsed(), None) {
        Ok(f) => f,
        Err(status) => return status,
    };
    let (mut summary, worn) = match run::summarize(&finished.prepared.model, started, &mut run::Progress::new(!o.quiet))
    {
        Ok(s) => s,
        Err(e) if e.is_validity_limit() => {
            eprintln!("hipwear: {e}");
            return ExitCode::from(EXIT_LIMIT);
        }
        Err(e) => {
            eprintln!("hipwear: {e}");
            return ExitCode::from(EXIT_RUN);
        }
    };
    // The run's warnings (the gait's, the model's, the swing's) before the surface updates'.
    summary.warnings.splice(0..0, finished.warnings.iter().cloned());
    let p = &finished.prepared;
    let mut summary = run::with_span(summary, p);
    if p.strides.len() > 1 {
        let figures = each_stride(p, o.quiet);
        let mut strides = Vec::with_capacity(figures.len());
        for (k, f) in figures.into_iter().enumerate() {
            match f {
                Ok(f) => strides.push(f),
                Err(e) => {
                    let w = format!(
                        "stride {} ({:.3} to {:.3} s) run on its own stopped: {e}; it is left out of `strides`",
                        k + 1,
                        p.strides[k].0,
                        p.strides[k].1
                    );
                    eprintln!("hipwear: warning: {w}");
                    summary.warnings.push(w);
                }
            }
        }
        summary.stride_spread = hipwear::summary::StrideSpread::of(&strides);
        summary.strides = Some(strides);
    }
    summary.run_time_s = started.elapsed().as_secs_f64();
    let study = [hipwear::report::StudyRun {
        model: &finished.prepared.model,
        series: &finished.series,
    }];
    report_summary(o, &summary, &study, worn.as_ref(), &finished.prepared.label)
}

/// Each stride of a prepared trial simulated on its own, on all cores (one stride a core).
fn each_stride(p: &run::Prepared, quiet: bool) -> Vec<Result<hipwear::summary::StrideFigures, ModelError>> {
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    run::in_parallel(
        &p.strides,
        jobs,
        quiet,
        |_, _| "strides, each on its own".into(),
        |stride| run::stride_figures(p, *stride),
    )
}

/// Writes the output folder (if asked; with the maps of `worn`, the surface a multi-year run
/// leaves, when there is one) and prints the summary as JSON or as the table; the summary is
/// printed even where the folder could not be written (exit status 1).
fn report_summary(
    o: &RunOptions,
    summary: &Summary,
    study: &[hipwear::report::StudyRun],
    worn: Option<&hipwear::model::evolution::WornSurface>,
    label: &str,
) -> ExitCode {
    let written = o.out.as_ref().map_or(Ok(()), |dir| {
        hipwear::report::write_study(dir, study, summary, worn)
            .map(drop)
            .map_err(|e| format!("could not write the results to {}: {e}", dir.display()))
    });
    let printed = if o.json {
        match serde_json::to_string_pretty(summary) {
            Ok(text) => emit(&(text + "\n")),
            Err(e) => {
                eprintln!("hipwear: could not write the summary as JSON: {e}");
                ExitCode::from(EXIT_RUN)
            }
        }
    } else {
        emit(&report::table(summary, o.cycles, label))
    };
    after_writing(written, printed)
}

/// The exit status once the summary is printed: 1 with the sentence where the output folder
/// could not be written, else the printing's.
fn after_writing(written: Result<(), String>, printed: ExitCode) -> ExitCode {
    match written {
        Ok(()) => printed,
        Err(e) => {
            eprintln!("hipwear: {e}; the summary is on standard output");
            ExitCode::from(EXIT_RUN)
        }
    }
}

fn sweep(axes: &[(String, Vec<String>)], o: &RunOptions, jobs: usize) -> ExitCode {
    let designs = match sweep::designs(axes, o) {
        Ok(d) => d,
        Err(e) => return usage_error(&e),
    };
    // Check every design's inputs before running any.
    if let Some(e) = designs.iter().find_map(|d| run::prepare(&d.options).err()) {
        return usage_error(&e);
    }
    let jobs = if jobs > 0 {
        jobs
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    };
    let summaries = match sweep::run_all(&designs, jobs, o.quiet) {
        Ok(s) => s,
        Err((status, e)) => {
            eprintln!("hipwear: {e}");
            return ExitCode::from(status);
        }
    };
    for (design, summary) in designs.iter().zip(&summaries) {
        for w in &summary.warnings {
            eprintln!("hipwear: warning: design {}: {w}", sweep::describe(&design.values));
        }
    }
    let written = o.out.as_ref().map_or(Ok(()), |dir| {
        let json = serde_json::to_string_pretty(&summaries).unwrap_or_default() + "\n";
        std::fs::create_dir_all(dir)
            .and_then(|()| {
                hipwear::report::write_atomic(&dir.join("sweep.csv"), sweep::csv(&designs, &summaries).as_bytes())
            })
            .and_then(|()| hipwear::report::write_atomic(&dir.join("sweep.json"), json.as_bytes()))
            .map_err(|e| format!("could not write the sweep to {}: {e}", dir.display()))
    });
    let printed = if o.json {
        emit(&(serde_json::to_string_pretty(&summaries).unwrap_or_default() + "\n"))
    } else {
        emit(&sweep::table(&designs, &summaries))
    };
    after_writing(written, printed)
}

/// Writes `text` to stdout; a closed pipe (`| head`) ends quietly, other failures are errors.
fn emit(text: &str) -> ExitCode {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hipwear: could not write to standard output: {e}");
            ExitCode::from(EXIT_RUN)
        }
    }
}
