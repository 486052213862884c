//! Where an FMU read's time goes at 1 ms communication steps (BENCHMARKS.md): the builtin
//! walking cycle at the default settings stepped 1 ms at a time as `fmi2DoStep` steps it
//! (`HipModel::advance_to_deferred`), the step's pending samples applied as a damage output's
//! read applies them, and the selected law's figures evaluated twice, the second time on the
//! data the first left in the caches. Prints the three totals over the cycle, best of three.
//!
//! Then what a read that kept each element's damage between reads would still pay, on one
//! thread: the elements whose sums changed since the last read (counted, and the blocks of 64
//! holding them), today's evaluation over those blocks alone, and the least arithmetic any
//! exact read must do for each of their elements: the tensor's smaller eigenvalue (a square
//! root, which the global cross-shear ratio sums), the element's cross-shear ratio (a division)
//! and Eq. 32's logarithm of it (which the volume sums). The maxima could pass over most
//! elements with bounds; a sum needs each element's exact term.
//!     cargo run --release --example fmu_read_costs [THREADS]    (default 2)

use hipwear::model::HipModel;
use hipwear::params::Params;
use hipwear::surface::accumulate::element_tensor;
use hipwear::surface::damage::selected_law_figures_threaded;
use hipwear::surface::wear::kang2008;
use hipwear::surface::{Accumulators, KernelThreads};
use std::time::{Duration, Instant};

/// Elements per block of the damage evaluation (it skips a block that bore no load).
const BLOCK: usize = 64;

fn main() -> std::process::ExitCode {
    let threads = match std::env::args().nth(1).map(|arg| (arg.parse::<usize>(), arg)) {
        None => 2,
        Some((Ok(n), _)) if n >= 1 => n,
        Some((_, arg)) => {
            eprintln!("fmu_read_costs: THREADS must be a whole number of 1 or more, not `{arg}`");
            return std::process::ExitCode::from(2);
        }
    };
    match measure(threads).and_then(|()| measure_changed()) {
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

/// Prints, for the best of three cycles on one thread: the mean counts of loaded and changed
/// elements and of the changed blocks' elements a read, then the evaluation over every block,
/// over the changed blocks alone, and the changed blocks' least arithmetic.
fn measure_changed() -> Result<(), hipwear::model::ModelError> {
    let single = KernelThreads::single();
    let mut best = [Duration::MAX; 3];
    let mut counts = [0usize; 3];
    for _ in 0..3 {
        let mut model = HipModel::builtin_walking(Params::default(), 1.0)?;
        model.set_kernel_threads(1);
        let len = model.mesh().len();
        let mut before = model.accumulators().clone();
        let mut changed_only = before.clone();
        let mut least = LeastArithmetic::new(len);
        let (mut totals, mut checksum) = ([Duration::ZERO; 3], 0.0);
        counts = [0; 3];
        for k in 1..=1100 {
            model.advance_to_deferred(k as f64 * 1e-3)?;
            model.apply_pending_samples();
            let (now, settings) = (model.accumulators(), model.damage_settings());
            let changed = changed_blocks(now, &before, &mut counts);
            mask_to_blocks(now, &changed, &mut changed_only);
            let start = Instant::now();
            checksum += selected_law_figures_threaded(now, model.mesh(), &settings, &single).creep_max;
            let all = Instant::now();
            checksum += selected_law_figures_threaded(&changed_only, model.mesh(), &settings, &single).creep_max;
            let changed_done = Instant::now();
            checksum += least.evaluate(now, &changed);
            let least_done = Instant::now();
            totals[0] += all - start;
            totals[1] += changed_done - all;
            totals[2] += least_done - changed_done;
            before.clone_from(now);
        }
        std::hint::black_box(checksum);
        for (b, t) in best.iter_mut().zip(totals) {
            *b = (*b).min(t);
        }
    }
    println!(
        "1 thread, 1100 reads: {} loaded elements a read, {} changed, {} in the changed blocks; \
         evaluation over every block {:.3} s, over the changed blocks {:.3} s, \
         the changed blocks' least arithmetic {:.3} s",
        counts[0] / 1100,
        counts[1] / 1100,
        counts[2] / 1100,
        best[0].as_secs_f64(),
        best[1].as_secs_f64(),
        best[2].as_secs_f64()
    );
    Ok(())
}

/// The starts of the blocks holding an element whose contact time changed from `before` to
/// `now`; adds the loaded, changed and changed blocks' element counts to `counts`.
fn changed_blocks(now: &Accumulators, before: &Accumulators, counts: &mut [usize; 3]) -> Vec<usize> {
    let (t, t0) = (&now.contact_time, &before.contact_time);
    counts[0] += t.iter().filter(|x| **x > 0.0).count();
    counts[1] += t.iter().zip(t0).filter(|(a, b)| a != b).count();
    let starts: Vec<usize> = (0..t.len())
        .step_by(BLOCK)
        .filter(|&s| (s..(s + BLOCK).min(t.len())).any(|j| t[j] != t0[j]))
        .collect();
    counts[2] += starts.iter().map(|&s| BLOCK.min(t.len() - s)).sum::<usize>();
    starts
}

/// `out` = `now` on the blocks `starts`, zero elsewhere (no block elsewhere bore load then).
fn mask_to_blocks(now: &Accumulators, starts: &[usize], out: &mut Accumulators) {
    for (dst, src) in [
        (&mut out.pressure_distance, &now.pressure_distance),
        (&mut out.pressure_time, &now.pressure_time),
        (&mut out.contact_time, &now.contact_time),
        (&mut out.distance, &now.distance),
        (&mut out.tensor_xx, &now.tensor_xx),
        (&mut out.tensor_xy, &now.tensor_xy),
    ] {
        dst.fill(0.0);
        for &s in starts {
            let end = (s + BLOCK).min(src.len());
            dst[s..end].copy_from_slice(&src[s..end]);
        }
    }
    out.path_tensor = now.path_tensor;
}

/// The arrays the least arithmetic writes, so that none of it is left out.
struct LeastArithmetic {
    wear_per_work: Vec<f64>,
    lambda_min: Vec<f64>,
}

impl LeastArithmetic {
    fn new(len: usize) -> LeastArithmetic {
        LeastArithmetic {
            wear_per_work: vec![0.0; len],
            lambda_min: vec![0.0; len],
        }
    }

    /// Each element of the blocks `starts`: its smaller eigenvalue and Eq. 32's factor of its
    /// cross-shear ratio. Returns a checksum.
    fn evaluate(&mut self, acc: &Accumulators, starts: &[usize]) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F, which is all `evaluate_avx512` is compiled for.
            #[allow(unsafe_code)]
            return unsafe { self.evaluate_avx512(acc, starts) };
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, which is all `evaluate_avx2` is compiled for.
            #[allow(unsafe_code)]
            return unsafe { self.evaluate_avx2(acc, starts) };
        }
        self.evaluate_portable(acc, starts)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn evaluate_avx512(&mut self, acc: &Accumulators, starts: &[usize]) -> f64 {
        self.evaluate_portable(acc, starts)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn evaluate_avx2(&mut self, acc: &Accumulators, starts: &[usize]) -> f64 {
        self.evaluate_portable(acc, starts)
    }

    #[inline(always)]
    fn evaluate_portable(&mut self, acc: &Accumulators, starts: &[usize]) -> f64 {
        let len = acc.contact_time.len();
        let mut checksum = 0.0;
        // A run of consecutive blocks at a time, so that each loop is long.
        let mut i = 0;
        while i < starts.len() {
            let mut last = i;
            while last + 1 < starts.len() && starts[last + 1] == starts[last] + BLOCK {
                last += 1;
            }
            let range = starts[i]..(starts[last] + BLOCK).min(len);
            let (pd, xx, xy) = (
                &acc.pressure_distance[range.clone()],
                &acc.tensor_xx[range.clone()],
                &acc.tensor_xy[range.clone()],
            );
            let wear = &mut self.wear_per_work[range.clone()];
            let minor = &mut self.lambda_min[range.clone()];
            for j in 0..range.len() {
                let t = element_tensor(pd[j], xx[j], xy[j]);
                let lambda_min = t.lambda_min();
                wear[j] = kang2008(t.cross_shear_from(lambda_min));
                minor[j] = lambda_min;
            }
            checksum += wear[0] + minor[0];
            i = last + 1;
        }
        checksum
    }
}
