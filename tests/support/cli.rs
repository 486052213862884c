//! Running the `hipwear` binary in tests: its output, a scratch folder, figures of a JSON
//! summary.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `hipwear` with `args`.
pub fn hipwear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hipwear"))
        .args(args)
        .output()
        .expect("runs")
}

/// An empty folder of this test process named after `name`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hipwear-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The one JSON value on a successful run's stdout.
pub fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON value on stdout")
}

/// The number at `path` in a JSON value.
pub fn figure(v: &serde_json::Value, path: &[&str]) -> f64 {
    path.iter()
        .fold(v, |v, k| &v[*k])
        .as_f64()
        .unwrap_or_else(|| panic!("{path:?}"))
}

/// The sentences of a summary's `warnings`.
pub fn warnings(summary: &serde_json::Value) -> Vec<&str> {
    summary["warnings"]
        .as_array()
        .expect("a summary has warnings")
        .iter()
        .map(|w| w.as_str().expect("a warning is a sentence"))
        .collect()
}

/// Relative difference of `a` from `b`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The JSON summary of `hipwear simulate --json --set mesh_resolution=90` with `extra`
/// (the resolution the CLI tests run at).
pub fn simulate_rho90(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["simulate", "--json", "--set", "mesh_resolution=90"];
    args.extend_from_slice(extra);
    json(&hipwear(&args))
}
