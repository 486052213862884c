//! `hipwear`: the command line of the HipWear model (INTERFACE.md).

mod args;
mod report;

use args::{Command, DescribeFormat, SimulateArgs};
use hipwear::model::HipModel;
use hipwear::summary::Summary;
use std::process::ExitCode;

/// Exit status for bad input (arguments, parameters, files).
const EXIT_USAGE: u8 = 2;
/// Exit status for a model run that failed (integration).
const EXIT_RUN: u8 = 1;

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
        Command::Help => emit(args::USAGE),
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
        Command::Simulate(a) => simulate(&a),
    }
}

fn simulate(a: &SimulateArgs) -> ExitCode {
    let started = std::time::Instant::now();
    let mut model = match HipModel::builtin_walking(a.params.clone(), a.cycles) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("hipwear: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    let end = a.cycles * hipwear::gait::builtin::WALKING_PERIOD;
    if let Err(e) = model.advance_to(end) {
        eprintln!("hipwear: the simulation failed at t = {:.6} s: {e}", model.time());
        return ExitCode::from(EXIT_RUN);
    }
    let summary = Summary::of(&model, started.elapsed().as_secs_f64());
    if a.json {
        match serde_json::to_string_pretty(&summary) {
            Ok(text) => emit(&(text + "\n")),
            Err(e) => {
                eprintln!("hipwear: could not write the summary as JSON: {e}");
                ExitCode::from(EXIT_RUN)
            }
        }
    } else {
        emit(&report::table(&summary, a.cycles))
    }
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
