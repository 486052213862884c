//! The surface sums do not depend on how a run is cut up: the batch size (how far each
//! `advance_to` goes), deferring the last samples of each step, copying or serializing a model
//! with samples pending, and the number of kernel threads leave them bit-identical.

use hipwear::model::HipModel;
use hipwear::params::Params;

fn walking() -> HipModel {
    HipModel::builtin_walking(
        Params {
            mesh_resolution: 90,
            ..Params::default()
        },
        1.0,
    )
    .unwrap()
}

fn sums(threads: usize, steps: usize) -> Vec<u64> {
    let mut model = walking();
    model.set_kernel_threads(threads);
    for k in 1..=steps {
        model.advance_to(1.1 * k as f64 / steps as f64).unwrap();
    }
    bits(&model)
}

fn bits(model: &HipModel) -> Vec<u64> {
    let a = model.accumulators();
    [
        &a.pressure_distance,
        &a.pressure_time,
        &a.contact_time,
        &a.distance,
        &a.tensor_xx,
        &a.tensor_xy,
    ]
    .iter()
    .flat_map(|v| v.iter().map(|x| x.to_bits()))
    .collect()
}

#[test]
fn sums_are_bit_identical_for_any_batching_and_thread_count() {
    let reference = sums(1, 1);
    assert!(reference.iter().any(|b| *b != 0));
    assert!(sums(2, 1) == reference, "two threads");
    assert!(sums(1, 1100) == reference, "1 ms steps");
    assert!(sums(2, 1100) == reference, "two threads, 1 ms steps");
    assert!(sums(4, 37) == reference, "four threads, uneven steps");
}

#[test]
fn deferred_samples_copies_and_serialized_states_give_the_same_bits() {
    let reference = sums(1, 1);
    let mut model = walking();
    for k in 1..=550 {
        model.advance_to_deferred(k as f64 * 1e-3).unwrap();
    }
    assert!(
        model.has_pending_samples(),
        "0.55 s in 1 ms steps leaves samples pending"
    );
    let mut copy = model.clone();
    let mut restored = HipModel::from_bytes(&model.to_bytes()).unwrap();
    for m in [&mut model, &mut copy, &mut restored] {
        for k in 551..=1100 {
            m.advance_to_deferred(k as f64 * 1e-3).unwrap();
        }
        m.apply_pending_samples();
        assert!(!m.has_pending_samples());
    }
    assert!(bits(&model) == reference, "1 ms deferred steps");
    assert!(bits(&copy) == reference, "a copy taken with samples pending");
    assert!(bits(&restored) == reference, "a state serialized with samples pending");
}

/// Serializing a copy whose kernel threads never started (an FMU state) starts none, and
/// gives the bytes of the running model it was copied from.
#[test]
fn serializing_a_copy_starts_no_thread_and_gives_the_models_bytes() {
    let mut model = walking();
    model.set_kernel_threads(2);
    for k in 1..=550 {
        model.advance_to_deferred(k as f64 * 1e-3).unwrap();
    }
    assert!(model.has_pending_samples());
    assert!(model.threads().started(), "the running model split its batches");
    let copy = model.clone();
    assert!(!copy.threads().started());
    let bytes = copy.to_bytes();
    assert!(!copy.threads().started(), "serializing the copy started a thread");
    assert!(bytes == model.to_bytes(), "the copy's bytes differ from the model's");
}
