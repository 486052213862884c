//! The hot loop never allocates: once a model has applied its first batches (which start the
//! kernel's helper thread), stepping it through the rest of two walking cycles (the library's
//! `advance_to`, the FMU's `fmi2DoStep` on the builtin cycle and driven by host inputs set
//! before each step) and reading every output of the FMU after each step allocate nothing,
//! on the calling thread or the kernel's helper: a model's buffers are reserved for the
//! largest batch its mesh can give when it is made. A counting allocator counts every
//! allocation of the process, so the binary has no test harness: its `main` runs the check on
//! the main thread ([`support::alone`]), and no harness thread allocates beside it.
#![allow(clippy::disallowed_methods)] // references computed with the standard library

mod support;

use hipwear::fmi2::variables::{variables, Causality, VarType};
use hipwear::model::HipModel;
use hipwear::params::Params;
use support::counting::{allocations_in, Counting};
use support::fmu::{fmi2GetBoolean, fmi2GetReal, fmi2SetReal, Fmu, OK};

#[global_allocator]
static COUNTING: Counting = Counting;

/// Runs the check ([`support::alone`]).
fn main() {
    support::alone::run_checks(&[(
        "stepping_and_reading_allocate_nothing_after_the_first_batches",
        stepping_and_reading_allocate_nothing_after_the_first_batches,
    )]);
}

#[allow(unsafe_code)]
fn stepping_and_reading_allocate_nothing_after_the_first_batches() {
    // The counter counts: a test that could not fail would pass here too.
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 64]))) >= 1);

    // The library, on both threads (the kernel's helper is started by the first batches).
    let mut model = HipModel::builtin_walking(
        Params {
            mesh_resolution: 90,
            ..Params::default()
        },
        2.0,
    )
    .unwrap();
    model.set_kernel_threads(2);
    model.advance_to(0.01).unwrap();
    let n = allocations_in(|| model.advance_to(2.2).unwrap());
    assert_eq!(n, 0, "advance_to allocated {n} times");
    let n = allocations_in(|| {
        std::hint::black_box(model.damage());
    });
    assert_eq!(n, 0, "the damage figures allocated {n} times");

    // The FMU at 1 ms steps, every real and Boolean output read after every step, as FMPy
    // records them.
    let references = |causality: Causality, ty: VarType| -> Vec<u32> {
        variables()
            .iter()
            .filter(|v| v.causality == causality && v.ty == ty)
            .map(|v| v.value_reference)
            .collect()
    };
    let (reals, booleans) = (
        references(Causality::Output, VarType::Real),
        references(Causality::Output, VarType::Boolean),
    );
    let (mut real_values, mut boolean_values) = (vec![0.0; reals.len()], vec![0; booleans.len()]);
    let fmu = Fmu::ours();
    assert_eq!(fmu.set_integer("input_source", 2), OK);
    assert_eq!(fmu.set_integer("mesh_resolution", 90), OK);
    fmu.init(0.0, Some(2.2));
    let mut step_and_read = |k: usize| unsafe {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3), OK);
        assert_eq!(
            fmi2GetReal(fmu.c, reals.as_ptr(), reals.len(), real_values.as_mut_ptr()),
            OK
        );
        assert_eq!(
            fmi2GetBoolean(fmu.c, booleans.as_ptr(), booleans.len(), boolean_values.as_mut_ptr()),
            OK
        );
    };
    (0..10).for_each(&mut step_and_read);
    let n = allocations_in(|| (10..2200).for_each(&mut step_and_read));
    assert_eq!(n, 0, "2190 steps and reads of the FMU allocated {n} times");
    assert!(fmu.real("annual_wear_volume") > 0.0);

    // The FMU driven by its host: the six inputs set before every step (a gait-like load and
    // swinging angles), every real output read after it.
    // The six inputs in the table's order: forces x, y, z, then flexion, adduction, rotation.
    let inputs = references(Causality::Input, VarType::Real);
    assert_eq!(inputs.len(), 6);
    let host = Fmu::ours();
    assert_eq!(host.set_integer("mesh_resolution", 90), OK);
    host.init(0.0, None);
    let mut set_step_and_read = |k: usize| unsafe {
        let t = k as f64 * 1e-3;
        let (s, c) = (t * 5.7).sin_cos();
        let values = [100.0 * s, 800.0 + 1000.0 * s.abs(), 50.0, 0.3 * s, 0.05, 0.1 * c];
        assert_eq!(fmi2SetReal(host.c, inputs.as_ptr(), inputs.len(), values.as_ptr()), OK);
        assert_eq!(host.step(t, 1e-3), OK);
        assert_eq!(
            fmi2GetReal(host.c, reals.as_ptr(), reals.len(), real_values.as_mut_ptr()),
            OK
        );
    };
    (0..10).for_each(&mut set_step_and_read);
    let n = allocations_in(|| (10..2200).for_each(&mut set_step_and_read));
    assert_eq!(n, 0, "2190 host-driven steps of the FMU allocated {n} times");
    assert!(host.real("annual_wear_volume") > 0.0);
}
