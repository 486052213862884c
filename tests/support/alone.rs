//! A runner for the test binaries that count the whole process's heap (`harness = false` in
//! Cargo.toml): it runs their checks one after another on the main thread, so that no harness
//! thread allocates or frees beside them while they count.
#![allow(dead_code)]

/// A check: its name and the function that panics when it fails.
pub type Check = (&'static str, fn());

/// Runs the checks the command line names, in order: all when it names none, else those whose
/// name contains one of the names given (arguments starting with `-`, such as the flags cargo
/// passes to a harness, are ignored). A failed check panics, so the process exits with an error
/// status.
pub fn run_checks(checks: &[Check]) {
    let names: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let chosen: Vec<&Check> = checks
        .iter()
        .filter(|(name, _)| names.is_empty() || names.iter().any(|n| name.contains(n.as_str())))
        .collect();
    println!("running {} of {} checks, one at a time", chosen.len(), checks.len());
    for (name, check) in chosen {
        check();
        println!("check {name} ... ok");
    }
}
