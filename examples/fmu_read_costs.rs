//! Where an FMU read's time goes at 1 ms communication steps (BENCHMARKS.md): the builtin
//! walking cycle at the default settings stepped 1 ms at a time as `fmi2DoStep` steps it
//! (`HipModel::advance_to_deferred`), the step's pending samples applied as a damage output's
//! read applies them, and the selected law's figures evaluated twice, the second time on the
//! data the first left in the caches. Prints the three totals over the cycle, best of three.
//!     cargo run --release --example fmu_read_costs [THREADS]    (default 2)

use hipwear::model::HipModel;
use hipwear::params::Params;
use std::time::{Duration, Instant};

fn main() -> std::process::ExitCode {
    let threads = match std::env::args().nth(1).map(|arg| (arg.parse::<usize>(), arg)) {
        None => 2,
        Some((Ok(n), _)) if n >= 1 => n,
        Some((_, arg)) => {
            eprintln!("fmu_read_costs: THREADS must be a whole number of 1 or more, not `{arg}`");
            return std::process::ExitCode::from(2);
        }
    };
    match measure(threads) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu_read_costs: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Prints the three totals of the best of three cycles on `threads` threads.
fn measure(threads: usize) -> Result<(), hipwear::model::ModelError> {
    let mut best = [Duration::MAX; 3];
    for _ in 0..3 {
        let mut model = HipModel::builtin_walking(Params::default(), 1.0)?;
        model.set_kernel_threads(threads);
        let mut totals = [Duration::ZERO; 3];
        let mut checksum = 0.0;
        for k in 1..=1100 {
            model.advance_to_deferred(k as f64 * 1e-3)?;
            let start = Instant::now();
            model.apply_pending_samples();
            let applied = Instant::now();
            checksum += model.selected_law_damage().creep_max;
            let first = Instant::now();
            checksum += model.selected_law_damage().creep_max;
            let second = Instant::now();
            totals[0] += applied - start;
            totals[1] += first - applied;
            totals[2] += second - first;
        }
        std::hint::black_box(checksum);
        for (b, t) in best.iter_mut().zip(totals) {
            *b = (*b).min(t);
        }
    }
    println!(
        "{threads} thread(s), 1100 reads: samples applied {:.3} s, first evaluation {:.3} s, second {:.3} s",
        best[0].as_secs_f64(),
        best[1].as_secs_f64(),
        best[2].as_secs_f64()
    );
    Ok(())
}
