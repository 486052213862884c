//! The memory of one model instance at rho = 360 (the fixed grid of docs/accuracy.md) stays within the
//! performance issue's 12 MB: the bytes a library model and an FMU instance hold on the heap
//! once stepped through a walking cycle, and the most they held at once on the way (so that
//! an FMU instance never holds two models, and a host rolling back through FMU states copies
//! them in place), counted by a counting allocator (exact, whatever the machine;
//! `cargo bench --bench memory` adds the resident memory); and that a million small steps of
//! an FMU instance leave no more allocated than before them.
//!
//! The counters are the whole process's, so the binary has no test harness: its `main` runs
//! the checks one after another on the main thread ([`support::alone`]); a name on the
//! command line chooses among them (`cargo test --release --test memory -- million`).
#![allow(clippy::disallowed_methods)] // references computed with the standard library

mod support;

use hipwear::model::HipModel;
use hipwear::params::Params;
use support::counting::{live_bytes, peak_bytes, restart_peak, Counting};
use support::fmu::{
    builtin_cycle, fmi2FreeFMUstate, fmi2GetFMUstate, fmi2SerializeFMUstate, fmi2SerializedFMUstateSize,
    fmi2SetFMUstate, Fmi2FmuState, Fmu, OK,
};

#[global_allocator]
static COUNTING: Counting = Counting;

/// The checks, by name, in the order they run.
const CHECKS: [support::alone::Check; 2] = [
    (
        "a_model_instance_at_rho_360_holds_less_than_12_mb",
        a_model_instance_at_rho_360_holds_less_than_12_mb,
    ),
    (
        "a_million_small_steps_do_not_grow_memory",
        a_million_small_steps_do_not_grow_memory,
    ),
];

/// Runs the checks one at a time ([`support::alone`]).
fn main() {
    support::alone::run_checks(&CHECKS);
}

/// The performance issue's bound per model instance at rho = 360, bytes.
const BUDGET: usize = 12_000_000;

/// What `make` made: the bytes it still holds, the most it held at once, and itself.
struct Made<T> {
    held: usize,
    peak: usize,
    value: T,
}

/// Runs `make`, counting the bytes what it returns holds and the most it held at once.
fn held_by<T>(make: impl FnOnce() -> T) -> Made<T> {
    let before = live_bytes();
    restart_peak();
    let value = make();
    Made {
        held: live_bytes().saturating_sub(before),
        peak: peak_bytes().saturating_sub(before),
        value,
    }
}

fn a_model_instance_at_rho_360_holds_less_than_12_mb() {
    // The counter counts what stays allocated, forgets what is freed, and keeps the peak.
    let block = held_by(|| vec![1u8; 1 << 20]);
    assert!(block.held >= 1 << 20, "a live megabyte counted as {} bytes", block.held);
    drop(block.value);
    let freed = held_by(|| drop(std::hint::black_box(vec![1u8; 1 << 20])));
    assert!(
        freed.held < 1 << 20,
        "a freed megabyte still counted: {} bytes",
        freed.held
    );
    assert!(
        freed.peak >= 1 << 20,
        "a freed megabyte missing from the peak: {} bytes",
        freed.peak
    );

    let library = held_by(|| {
        let rho_360 = Params {
            mesh_resolution: 360,
            ..Params::default()
        };
        let mut model = HipModel::builtin_walking(rho_360, 1.0).unwrap();
        assert_eq!(model.params().mesh_resolution, 360);
        model.advance_to(1.1).unwrap();
        assert!(model.damage().volumetric_wear[0] > 0.0);
        model
    });
    drop(library.value);
    // The FMU as a host drives it: initialized, then 1 ms steps through the cycle.
    let fmu = held_by(|| {
        let fmu = builtin_cycle(360);
        assert!(fmu.real("annual_wear_volume") > 0.0);
        fmu
    });
    drop(fmu.value);
    for (what, held, peak) in [
        ("a library model", library.held, library.peak),
        ("an FMU instance", fmu.held, fmu.peak),
    ] {
        eprintln!("{what} at rho 360, after a walking cycle: holds {held} B, held at most {peak} B at once");
        assert!(
            held <= BUDGET,
            "{what} at rho 360 holds {held} bytes after a cycle, above {BUDGET}"
        );
        assert!(
            peak <= BUDGET,
            "{what} at rho 360 held {peak} bytes at once, above {BUDGET}"
        );
    }
    a_rolling_back_host_copies_states_in_place(fmu.held);
}

/// A host that takes a state before each step into the same `fmi2FMUstate` and restores it
/// every other step: the first state holds a copy of the model, and from then on the states
/// are copied in place, with nothing of the model's size allocated and nothing left behind;
/// once the host has saved the state's bytes, the state keeps none of them.
fn a_rolling_back_host_copies_states_in_place(model_bytes: usize) {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 360), OK);
    fmu.init(0.0, None);
    for k in 0..100 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    let first = held_by(|| unsafe { assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), OK) });
    assert!(
        first.held >= model_bytes / 2,
        "a new state holds {} bytes, no copy of the model's {model_bytes}",
        first.held
    );
    let rounds = held_by(|| {
        for k in 100..200 {
            let t = k as f64 * 1e-3;
            unsafe { assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), OK) };
            assert_eq!(fmu.step(t, 1e-3), OK);
            if k % 2 == 0 {
                unsafe { assert_eq!(fmi2SetFMUstate(fmu.c, state), OK) };
                assert_eq!(fmu.step(t, 1e-3), OK);
            }
        }
    });
    eprintln!(
        "100 states overwritten in place, 50 restored: {} B left, at most {} B more at once",
        rounds.held, rounds.peak
    );
    assert!(rounds.held < 1 << 16, "the rounds left {} bytes allocated", rounds.held);
    assert!(
        rounds.peak < model_bytes / 10,
        "the rounds held {} bytes more at once: a copy of the model was allocated",
        rounds.peak
    );
    // Saved by the host, the state keeps no copy of its bytes.
    let mut size = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(fmu.c, state, &mut size), OK) };
    let mut bytes = vec![0 as std::ffi::c_char; size];
    let before = live_bytes();
    unsafe { assert_eq!(fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size), OK) };
    let kept = (live_bytes() + size).saturating_sub(before);
    eprintln!("a state of {size} serialized bytes keeps {kept} B of them once saved");
    assert!(
        kept < size / 10,
        "the saved state still holds {kept} bytes of its {size}"
    );
    unsafe { assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK) };
}

fn a_million_small_steps_do_not_grow_memory() {
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("mesh_resolution", 8), OK);
    assert_eq!(fmu.set_real("hip_force_y", 1500.0), OK);
    fmu.init(0.0, None);
    let h = 1e-6;
    for k in 0..100_000 {
        assert_eq!(fmu.step(k as f64 * h, h), OK);
    }
    let before = live_bytes();
    for k in 100_000..1_000_000 {
        let status = fmu.step(k as f64 * h, h);
        assert_eq!(status, OK, "step {k}");
    }
    let grown = live_bytes().saturating_sub(before);
    assert!(grown < 1024, "live memory grew by {grown} bytes over 900,000 steps");
}
