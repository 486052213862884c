//! `hipwear`: the command line of the HipWear model (INTERFACE.md).

mod args;
mod report;

use args::{Command, SimulateArgs};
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
        Command::Help => {
            print!("{}", args::USAGE);
            ExitCode::SUCCESS
        }
        Command::Describe { xml } => {
            if xml {
                print!("{}", hipwear::fmi2::xml::model_description());
            } else {
                print!("{}", report::describe());
            }
            ExitCode::SUCCESS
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
            Ok(text) => println!("{text}"),
            Err(e) => {
                eprintln!("hipwear: could not write the summary as JSON: {e}");
                return ExitCode::from(EXIT_RUN);
            }
        }
    } else {
        print!("{}", report::table(&summary, a.cycles));
    }
    ExitCode::SUCCESS
}
