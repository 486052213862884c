//! A short run of the FMI property-test driver (`tests/support/fuzz.rs`); the full run of
//! 100,000 sequences is `cargo run --release --example fuzz_fmi` (RELIABILITY.md).

mod support;

#[test]
fn random_call_sequences_never_crash_and_get_the_prescribed_statuses() {
    let report = support::fuzz::run(2026, 1500, 25);
    eprintln!("{report:?}");
    assert_eq!(report.sequences, 1500);
    assert!(
        report.illegal > 1000,
        "the driver reaches illegal sequences: {report:?}"
    );
    assert!(report.statuses[0] > 5000, "and legal ones: {report:?}");
    assert!(report.statuses[2] > 0 || report.statuses[1] > 0 || report.statuses[3] > 0);
}
