//! The FMI property-test driver at full length: random call sequences through the exported C
//! functions, checked against the standard's state machine (RELIABILITY.md).
//! Run: `cargo run --release --example fuzz_fmi -- [SEQUENCES] [SEED]` (default 100000 2026).
#[path = "../tests/support/mod.rs"]
mod support;

fn main() {
    let mut args = std::env::args().skip(1);
    let sequences = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let seed = args.next().and_then(|a| a.parse().ok()).unwrap_or(2026);
    let started = std::time::Instant::now();
    let report = support::fuzz::run(seed, sequences, 25);
    println!(
        "{} sequences, {} calls in {:.1} s: OK {}, Warning {}, Discard {}, Error {}, Fatal {}; {} illegal calls, all fmi2Error",
        report.sequences,
        report.calls,
        started.elapsed().as_secs_f64(),
        report.statuses[0],
        report.statuses[1],
        report.statuses[2],
        report.statuses[3],
        report.statuses[4],
        report.illegal
    );
}
