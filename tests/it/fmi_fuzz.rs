//! The FMI property-test driver (`tests/support/fuzz.rs`): random call sequences through the
//! exported C functions, checked against the standard's state machine. A short run in the
//! suite; the full run of 100,000 sequences is an ignored test (RELIABILITY.md).

#[test]
fn random_call_sequences_never_crash_and_get_the_prescribed_statuses() {
    let report = crate::support::fuzz::run(2026, 1500, 25);
    eprintln!("{report:?}");
    assert_eq!(report.sequences, 1500);
    assert!(
        report.illegal > 1000,
        "the driver reaches illegal sequences: {report:?}"
    );
    assert!(report.statuses[0] > 5000, "and legal ones: {report:?}");
    assert!(report.statuses[2] > 0 || report.statuses[1] > 0 || report.statuses[3] > 0);
}

/// A number from the environment variable `name`, else `default`.
fn from_env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The full run: `HIPWEAR_FUZZ_SEQUENCES` sequences (default 100000) from the seed
/// `HIPWEAR_FUZZ_SEED` (default 2026), 25 calls each; prints the count of each status.
#[test]
#[ignore = "minutes long: cargo test --release --test it -- --ignored the_full_fuzz_run --nocapture"]
fn the_full_fuzz_run() {
    let sequences = from_env("HIPWEAR_FUZZ_SEQUENCES", 100_000);
    let seed = from_env("HIPWEAR_FUZZ_SEED", 2026);
    let started = std::time::Instant::now();
    let report = crate::support::fuzz::run(seed, sequences, 25);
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
    assert_eq!(report.sequences, sequences);
    assert_eq!(report.statuses[4], 0, "no call was fatal: {report:?}");
}
