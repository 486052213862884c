//! The surface sums do not depend on how a run is cut up: the batch size (how far each
//! `advance_to` goes) and the number of kernel threads leave them bit-identical.

use hipwear::model::HipModel;
use hipwear::params::Params;

fn sums(threads: usize, steps: usize) -> Vec<u64> {
    let mut model = HipModel::builtin_walking(
        Params {
            mesh_resolution: 90,
            ..Params::default()
        },
        1.0,
    )
    .unwrap();
    model.set_kernel_threads(threads);
    for k in 1..=steps {
        model.advance_to(1.1 * k as f64 / steps as f64).unwrap();
    }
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
