//! Benchmarks of the model's core: the contact law, one walking cycle of dynamics alone, and
//! one cycle with full maps at several mesh resolutions and sample intervals.
//! Run: `cargo bench --bench core` (criterion; see BENCHMARKS.md for the figures).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hipwear::contact::ContactLaw;
use hipwear::model::HipModel;
use hipwear::params::Params;
use std::time::Duration;

fn contact_law(c: &mut Criterion) {
    let law = ContactLaw::from_params(&Params::default());
    c.bench_function("contact/elastic_force", |b| {
        b.iter(|| law.elastic_force(black_box(1.3e-5)))
    });
    c.bench_function("contact/normal_force", |b| {
        b.iter(|| law.normal_force(black_box(1.3e-5), black_box(0.01), black_box(1.0)))
    });
}

fn one_cycle(params: Params, surface: bool) -> f64 {
    let model = HipModel::builtin_walking(params, 1.0).unwrap();
    let mut model = if surface { model } else { model.without_surface() };
    model.advance_to(1.1).unwrap();
    model.stats().peak_pressure
}

fn dynamics(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle");
    group.sample_size(20).measurement_time(Duration::from_secs(5));
    group.bench_function("dynamics_only", |b| b.iter(|| one_cycle(Params::default(), false)));
    group.finish();
}

fn maps(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle_with_maps");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    for rho in [90u32, 180, 360, 720] {
        for dt in [1e-4, 7e-4] {
            let params = Params {
                mesh_resolution: rho,
                wear_sample_interval: dt,
                ..Params::default()
            };
            group.bench_function(format!("rho{rho}_dt{dt:e}"), |b| {
                b.iter(|| one_cycle(params.clone(), true))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, contact_law, dynamics, maps);
criterion_main!(benches);
