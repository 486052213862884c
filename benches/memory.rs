//! The memory of model instances at rho = 360 (the fixed grid of docs/accuracy.md; the default
//! accuracy's grid holds about a third as many elements), the performance issue's 12 MB per
//! instance: four library models and then four FMU instances, each stepped
//! through the builtin walking cycle (the FMU at 1 ms, every real output read after every
//! step) and kept alive together; per instance, the bytes they hold on the heap (a counting
//! allocator) and the growth of the process's resident memory (`VmRSS` of
//! `/proc/self/status`, Linux only). Also four FMU states of an instance half way through
//! the cycle, and one's serialized size. Run: `cargo bench --bench memory` (see
//! BENCHMARKS.md).

mod common;
#[path = "../tests/support/counting.rs"]
mod counting;

use counting::{live_bytes, resident_bytes, Counting};
use hipwear::model::HipModel;
use hipwear::params::Params;

#[global_allocator]
static COUNTING: Counting = Counting;

/// Instances kept alive together.
const INSTANCES: usize = 4;
/// The performance issue's bound per model instance at rho = 360, bytes.
const BUDGET: f64 = 12e6;
/// The mesh resolution the instances are measured at.
const RHO: i32 = 360;

/// Gives the memory freed so far back to the system (glibc keeps it for later allocations,
/// which would then add no resident pages), so that a case's resident growth is its own.
fn release_freed_memory() {
    // SAFETY: `malloc_trim` only returns free memory of the allocator to the system.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[allow(unsafe_code)]
    unsafe {
        libc::malloc_trim(0);
    }
}

/// What `make` adds per item, over `INSTANCES` items made and kept alive: heap (bytes, the
/// counting allocator's exact count) and resident memory (bytes, where the system says), with
/// the items.
fn added_per_item<T>(mut make: impl FnMut() -> T) -> (f64, Option<f64>, Vec<T>) {
    release_freed_memory();
    let (heap_before, resident_before) = (live_bytes(), resident_bytes());
    let items: Vec<T> = (0..INSTANCES).map(|_| make()).collect();
    let n = INSTANCES as f64;
    let heap = (live_bytes() - heap_before) as f64 / n;
    let resident = resident_before
        .zip(resident_bytes())
        .map(|(before, after)| (after as f64 - before as f64) / n);
    (heap, resident, items)
}

/// Resident memory in MB, or that the system does not say.
fn megabytes(resident: Option<f64>) -> String {
    resident.map_or_else(|| "not available".into(), |r| format!("{:.2} MB", r / 1e6))
}

/// Makes `INSTANCES` instances with `make`, all alive at the end, and prints the heap and
/// resident memory each adds.
fn measure<T>(name: &str, make: impl FnMut() -> T) {
    let (heap, resident, instances) = added_per_item(make);
    let verdict = if heap.max(resident.unwrap_or(0.0)) <= BUDGET {
        "within"
    } else {
        "above"
    };
    println!(
        "memory/{name}: per instance ({INSTANCES} alive) heap {:.2} MB, resident {}; {verdict} the 12 MB target",
        heap / 1e6,
        megabytes(resident)
    );
    drop(std::hint::black_box(instances));
}

/// The memory of FMU states (`fmi2GetFMUstate`) of an instance half way through the builtin
/// cycle: `INSTANCES` states alive, and the size of one serialized.
fn measure_states() {
    use hipwear::fmi2::exports::{fmi2FreeFMUstate, fmi2GetFMUstate, fmi2SerializedFMUstateSize, Fmi2FmuState};
    let mut fmu = common::FmuInstance::with_resolution(Some(RHO));
    fmu.step_through(0..550, None);
    // SAFETY: a live instance and states of its own, freed below.
    #[allow(unsafe_code)]
    unsafe {
        let (heap, resident, mut states) = added_per_item(|| {
            let mut state: Fmi2FmuState = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(fmu.component(), &mut state), 0);
            state
        });
        let mut serialized = 0usize;
        assert_eq!(
            fmi2SerializedFMUstateSize(fmu.component(), states[0], &mut serialized),
            0
        );
        println!(
            "memory/fmu_state_rho360: per state ({INSTANCES} alive) heap {:.2} MB, resident {}; serialized {:.2} MB",
            heap / 1e6,
            megabytes(resident),
            serialized as f64 / 1e6
        );
        for state in states.iter_mut() {
            assert_eq!(fmi2FreeFMUstate(fmu.component(), state), 0);
        }
    }
}

fn main() {
    // `cargo bench -- FILTER` passes its filters to every bench binary: a case runs when no
    // filter is given or one is part of its name, as in criterion.
    let filters: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let wanted = |name: &str| filters.is_empty() || filters.iter().any(|f| name.contains(f.as_str()));
    if wanted("memory/library_model_rho360") {
        measure("library_model_rho360", || {
            let rho_360 = Params {
                mesh_resolution: RHO as u32,
                ..Params::default()
            };
            let mut model = HipModel::builtin_walking(rho_360, 1.0).unwrap();
            assert_eq!(model.params().mesh_resolution, RHO as u32);
            model.advance_to(1.1).unwrap();
            std::hint::black_box(model.damage());
            model
        });
    }
    if wanted("memory/fmu_instance_rho360") {
        measure("fmu_instance_rho360", || {
            let mut fmu = common::FmuInstance::with_resolution(Some(RHO));
            std::hint::black_box(fmu.cycle(Some(1)));
            fmu
        });
    }
    if wanted("memory/fmu_state_rho360") {
        measure_states();
    }
}
