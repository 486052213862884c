//! Benchmarks of the model's core: the contact law, one walking cycle of dynamics alone, and
//! one cycle with full maps at several mesh resolutions and sample intervals.
//! Run: `cargo bench --bench core` (criterion; see BENCHMARKS.md for the figures).

mod common;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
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
    one_cycle_on(params, surface, 1)
}

fn one_cycle_on(params: Params, surface: bool, threads: usize) -> f64 {
    let model = HipModel::builtin_walking(params, 1.0).unwrap();
    let mut model = if surface { model } else { model.without_surface() };
    model.set_kernel_threads(threads);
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
    // The kernel and the damage split between the calling thread and the kept helper.
    for dt in [1e-4, 7e-4] {
        let params = Params {
            wear_sample_interval: dt,
            ..Params::default()
        };
        group.bench_function(format!("rho360_dt{dt:e}_2_threads"), |b| {
            b.iter(|| one_cycle_on(params.clone(), true, 2))
        });
    }
    group.finish();
}

/// The damage figures over the whole mesh after one cycle (every law, as the summary needs),
/// and the selected law's alone (what each read of a wear or creep output of the FMU costs).
fn damage(c: &mut Criterion) {
    // The fixed grid of docs/accuracy.md (rho 360, 1e-4 s), which the names give.
    let fixed_grid = Params {
        mesh_resolution: 360,
        wear_sample_interval: 1e-4,
        ..Params::default()
    };
    let mut model = HipModel::builtin_walking(fixed_grid, 1.0).unwrap();
    model.advance_to(1.1).unwrap();
    c.bench_function("damage/figures_rho360_1_thread", |b| b.iter(|| model.damage()));
    c.bench_function("damage/selected_law_rho360_1_thread", |b| {
        b.iter(|| model.selected_law_damage())
    });
    model.set_kernel_threads(2);
    c.bench_function("damage/figures_rho360_2_threads", |b| b.iter(|| model.damage()));
    c.bench_function("damage/selected_law_rho360_2_threads", |b| {
        b.iter(|| model.selected_law_damage())
    });
}

/// The summary of one cycle at the default accuracy, every figure with the largest sliding
/// distance and Eq. 33's largest wear found between the element centres: the default design,
/// whose Eq. 33 maximum lies inside the always-loaded region, and the 22 mm head at 300 um,
/// whose two maxima lie on its edge (docs/accuracy.md, "Maxima between the element centres").
fn summary(c: &mut Criterion) {
    let large_clearance = Params {
        head_diameter: 0.022,
        radial_clearance: 300e-6,
        ..Params::default()
    };
    for (name, params) in [
        ("default_design", Params::default()),
        ("head22mm_clearance300um", large_clearance),
    ] {
        let mut model = HipModel::builtin_walking(params, 1.0).unwrap();
        let end = model.params().cycle_period;
        model.advance_to(end).unwrap();
        c.bench_function(&format!("summary/{name}"), |b| {
            b.iter(|| hipwear::Summary::of(&model, 0.0))
        });
    }
}

/// One cycle of `fmi2DoStep` at 1 ms through the C interface, builtin cycle, default settings.
fn fmu_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("fmu");
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    let cycle = |read_every: Option<usize>| common::FmuInstance::new().cycle(read_every);
    group.bench_function("cycle_of_1100_do_steps", |b| b.iter(|| cycle(None)));
    // FMPy at 1 ms communication steps (its steps are its output interval) reads every step.
    group.bench_function("cycle_reading_every_real_output_each_step", |b| {
        b.iter(|| cycle(Some(1)))
    });
    group.bench_function("cycle_reading_every_real_output_each_2_ms", |b| {
        b.iter(|| cycle(Some(2)))
    });
    group.finish();
    // One `fmi2GetReal` of the instantaneous real outputs half way through the cycle: the
    // contact at the instant, computed once for the call.
    let mut instance = common::FmuInstance::new();
    instance.step_through(0..common::CYCLE_STEPS / 2, None);
    let now = instance.instantaneous_outputs();
    c.bench_function("fmu/get_real_of_the_instantaneous_outputs", |b| {
        b.iter(|| instance.read(black_box(&now)))
    });
}

/// Three FMU instances on one host thread, every real output read after every 1 ms step:
/// stepped in turn (a host coupling three models, each step of each in lockstep) and, against
/// it, one after the other. Each instance keeps a helper thread of its own, so that in turn the
/// helpers wait beside each other's work (BENCHMARKS.md, "Decisions measured").
fn fmu_instances(c: &mut Criterion) {
    let mut group = c.benchmark_group("fmu_three_instances");
    group.sample_size(10).measurement_time(Duration::from_secs(30));
    group.bench_function("one_after_another", |b| {
        b.iter(|| {
            for _ in 0..3 {
                black_box(common::FmuInstance::new().cycle(Some(1)));
            }
        })
    });
    group.bench_function("in_turn", |b| {
        b.iter(|| {
            let mut instances: Vec<_> = (0..3).map(|_| common::FmuInstance::new()).collect();
            for k in 0..common::CYCLE_STEPS {
                for instance in &mut instances {
                    instance.step_through(k..k + 1, Some(1));
                }
            }
        })
    });
    group.finish();
}

/// FMU states at rho = 360 (the fixed grid of docs/accuracy.md): `fmi2GetFMUstate` into the
/// same state half way through the builtin cycle (overwritten in place), and a host that may
/// roll back: a cycle of 1 ms steps, a state taken into the same `fmi2FMUstate` before each,
/// every second step taken back (`fmi2SetFMUstate`) and done again (against
/// `fmu/cycle_of_1100_do_steps` on the same grid, BENCHMARKS.md).
fn fmu_states(c: &mut Criterion) {
    use hipwear::fmi2::exports::{fmi2DoStep, fmi2FreeFMUstate, fmi2GetFMUstate, fmi2SetFMUstate, Fmi2FmuState};
    let mut group = c.benchmark_group("fmu_state_rho360");
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    let mut fmu = common::FmuInstance::with_resolution(Some(360));
    fmu.step_through(0..550, None);
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    // SAFETY: live instances and states of their own, freed at the end.
    #[allow(unsafe_code)]
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.component(), &mut state), 0);
        group.bench_function("get_in_place", |b| {
            b.iter(|| assert_eq!(fmi2GetFMUstate(fmu.component(), &mut state), 0))
        });
        assert_eq!(fmi2FreeFMUstate(fmu.component(), &mut state), 0);
        group.bench_function("cycle_rolling_back_every_second_step", |b| {
            b.iter(|| {
                let fmu = common::FmuInstance::with_resolution(Some(360));
                let c_fmu = fmu.component();
                let mut state: Fmi2FmuState = std::ptr::null_mut();
                for k in 0..common::CYCLE_STEPS {
                    let t = k as f64 * 1e-3;
                    assert_eq!(fmi2GetFMUstate(c_fmu, &mut state), 0);
                    assert_eq!(fmi2DoStep(c_fmu, t, 1e-3, 1), 0);
                    if k % 2 == 0 {
                        assert_eq!(fmi2SetFMUstate(c_fmu, state), 0);
                        assert_eq!(fmi2DoStep(c_fmu, t, 1e-3, 1), 0);
                    }
                }
                assert_eq!(fmi2FreeFMUstate(c_fmu, &mut state), 0);
            })
        });
    }
    group.finish();
}

/// A sweep's throughput: four designs at rho = 90, one after the other or on two threads (one
/// design per thread, as `hipwear sweep` runs them).
fn sweep(c: &mut Criterion) {
    let designs: Vec<Params> = [0.022, 0.028, 0.032, 0.036]
        .iter()
        .map(|&d| Params {
            head_diameter: d,
            mesh_resolution: 90,
            ..Params::default()
        })
        .collect();
    let mut group = c.benchmark_group("sweep_4_designs_rho90");
    // Criterion prints the designs per second beside the time ("thrpt").
    group.throughput(Throughput::Elements(designs.len() as u64));
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function("1_thread", |b| {
        b.iter(|| designs.iter().map(|p| one_cycle(p.clone(), true)).sum::<f64>())
    });
    group.bench_function("2_threads", |b| {
        b.iter(|| {
            std::thread::scope(|scope| {
                let halves: Vec<_> = designs
                    .chunks(2)
                    .map(|half| scope.spawn(move || half.iter().map(|p| one_cycle(p.clone(), true)).sum::<f64>()))
                    .collect();
                halves.into_iter().map(|h| h.join().unwrap()).sum::<f64>()
            })
        })
    });
    group.finish();
}

/// The cost of splitting a batch between two threads: a helper kept between batches (what the
/// kernel uses) against a thread spawned for each batch, each half a 20 us job, after 100 us
/// of work on the calling thread alone (as between two batches).
fn thread_split(c: &mut Criterion) {
    use hipwear::surface::KernelThreads;
    let work = |us: u64| {
        let start = std::time::Instant::now();
        while start.elapsed() < Duration::from_micros(us) {
            std::hint::spin_loop();
        }
    };
    let mut group = c.benchmark_group("split_a_batch");
    group.sample_size(20).measurement_time(Duration::from_secs(5));
    let threads = KernelThreads::new(2);
    group.bench_function("kept_helper", |b| {
        b.iter(|| {
            work(100);
            threads.join(|| work(20), || work(20));
        })
    });
    group.bench_function("spawned_thread", |b| {
        b.iter(|| {
            work(100);
            std::thread::scope(|scope| {
                scope.spawn(|| work(20));
                work(20);
            });
        })
    });
    group.finish();
}

/// Independent eight-lane multiply-adds a step of [`reference`]: ten chains, more than the
/// two vector ports times the four cycles of a multiply-add's latency.
const REFERENCE_CHAINS: usize = 10;
/// Steps of [`reference`]: 1e8 vector multiply-adds in all.
const REFERENCE_STEPS: usize = 10_000_000;

/// `REFERENCE_STEPS` steps of `REFERENCE_CHAINS` independent AVX-512 multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn multiply_adds_avx512(seed: f64) -> f64 {
    use std::arch::x86_64::*;
    let (b, c) = (_mm512_set1_pd(0.999_999_999), _mm512_set1_pd(1e-10));
    let mut chains = [_mm512_set1_pd(seed); REFERENCE_CHAINS];
    for _ in 0..REFERENCE_STEPS {
        for x in chains.iter_mut() {
            *x = _mm512_fmadd_pd(*x, b, c);
        }
    }
    chains.iter().map(|x| _mm512_reduce_add_pd(*x)).sum()
}

/// The machine's own speed, to read the other figures against on a shared and noisy VM
/// (BENCHMARKS.md): 1e8 eight-lane multiply-adds in independent chains, so that the vector
/// ports, not a latency, bound them. Vector multiply-adds per second are 1e8 over the time;
/// a core with two 512-bit ports retires two a cycle, one with one port one. Skipped on CPUs
/// without AVX-512.
fn reference(c: &mut Criterion) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        let mut group = c.benchmark_group("reference");
        group.sample_size(20);
        group.bench_function("1e8_avx512_multiply_adds", |b| {
            // SAFETY: the CPU has AVX-512F (checked above), all the function requires.
            #[allow(unsafe_code)]
            b.iter(|| unsafe { multiply_adds_avx512(black_box(1.0)) })
        });
        group.finish();
    }
    let _ = c;
}

criterion_group!(
    benches,
    reference,
    contact_law,
    dynamics,
    maps,
    damage,
    summary,
    fmu_steps,
    fmu_instances,
    fmu_states,
    sweep,
    thread_split
);
criterion_main!(benches);
