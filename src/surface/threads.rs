//! The threads the surface work is split between: the calling thread and at most one helper,
//! kept alive (parked) between batches. Spawning a thread for each batch cost about 0.4 ms a
//! batch on the development machine, waking a parked one about 0.1 ms (BENCHMARKS.md); at
//! 172 batches a walking cycle, that is the difference between 2 and 1.3 cores' worth.
//!
//! The helper is a one-thread `rayon_core` pool whose thread we spawn ourselves, so that
//! dropping the [`KernelThreads`] joins it: nothing of ours still runs when a host unloads the
//! FMU after `fmi2FreeInstance`. It starts at the first split, so that copies never stepped
//! (FMU state snapshots) hold no thread.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The calling thread and, for more than one thread, a helper kept between batches.
pub struct KernelThreads {
    /// Threads asked for (the work splits between at most two), 1.
    count: usize,
    /// The helper, started at the first split (`None` inside: one thread, or it could not
    /// be started).
    helper: OnceLock<Option<Helper>>,
    /// The helper's share of a batch applied while the calling thread steps on
    /// ([`KernelThreads::overlap_share`]): the bits of an `f64`.
    overlap_share: AtomicU64,
}

/// A one-thread pool and its thread's handle.
struct Helper {
    /// Always `Some` but while being dropped.
    pool: Option<rayon_core::ThreadPool>,
    /// Set when work is handed over: the helper's busy wait for it ends.
    work_ready: Arc<AtomicBool>,
    thread: Mutex<Option<JoinHandle<()>>>,
}

impl KernelThreads {
    /// `count` threads (at least 1; the work uses at most two). If the helper thread cannot be
    /// started, the work runs on the calling thread alone, with the same results.
    pub fn new(count: usize) -> KernelThreads {
        KernelThreads {
            count: count.max(1),
            helper: OnceLock::new(),
            overlap_share: AtomicU64::new(0.5f64.to_bits()),
        }
    }

    /// The helper's share of the candidate elements of a batch applied while the calling
    /// thread steps the dynamics on before taking its own share: learnt from the batches
    /// before ([`KernelThreads::record_overlap`]), between 0.2 and 0.9, 0.5 at first. The
    /// share changes the balance only, never the sums.
    pub fn overlap_share(&self) -> f64 {
        f64::from_bits(self.overlap_share.load(Ordering::Relaxed))
    }

    /// Learns from one overlapped batch: with the share `f`, the calling thread was done
    /// after `caller` (stepping and its rows) and the helper after `helper`. The share that
    /// would have made them equal, the helper's rows taking time in proportion, is
    /// `f (caller + helper) / (2 helper)`; the share moves half way to it.
    pub fn record_overlap(&self, caller: Duration, helper: Duration) {
        let (caller, helper) = (caller.as_secs_f64(), helper.as_secs_f64());
        if helper <= 0.0 {
            return;
        }
        let share = self.overlap_share();
        let balanced = share * (caller + helper) / (2.0 * helper);
        let next = (0.5 * (share + balanced)).clamp(0.2, 0.9);
        self.overlap_share.store(next.to_bits(), Ordering::Relaxed);
    }

    /// The calling thread alone.
    pub fn single() -> KernelThreads {
        KernelThreads::new(1)
    }

    /// Threads asked for, 1.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether the work is split between two threads.
    pub fn parallel(&self) -> bool {
        self.count > 1
    }

    fn helper(&self) -> Option<&Helper> {
        self.helper
            .get_or_init(|| self.parallel().then(Helper::start).flatten())
            .as_ref()
    }

    /// Runs `theirs` on the helper (or here, without one) and `mine` on the calling thread;
    /// returns when both have. A panic in either is resumed here.
    pub fn join<A: FnOnce() + Send, B: FnOnce()>(&self, theirs: A, mine: B) {
        match self.helper() {
            Some(helper) => {
                let pool = helper
                    .pool
                    .as_ref()
                    .expect("the pool lives until the helper is dropped");
                // Call off the helper's wait, if it is still waiting, for the next job.
                helper.work_ready.store(true, Ordering::Release);
                pool.in_place_scope(|scope| {
                    scope.spawn(|_| theirs());
                    mine();
                });
                helper.wait_for_work(pool);
            }
            None => {
                theirs();
                mine();
            }
        }
    }
}

impl Helper {
    fn start() -> Option<Helper> {
        let thread = Mutex::new(None);
        let pool = rayon_core::ThreadPoolBuilder::new()
            .num_threads(1)
            .thread_name(|_| "hipwear-kernel".into())
            .spawn_handler(|worker| {
                let handle = std::thread::Builder::new()
                    .name("hipwear-kernel".into())
                    .spawn(|| worker.run())?;
                *thread.lock().unwrap_or_else(|e| e.into_inner()) = Some(handle);
                Ok(())
            })
            .build()
            .ok()?;
        Some(Helper {
            pool: Some(pool),
            work_ready: Arc::new(AtomicBool::new(false)),
            thread,
        })
    }

    /// Keeps the helper busy for up to [`BUSY_WAIT`] or until the next job: a thread that
    /// sleeps lets its CPU idle, and waking an idle CPU of a virtual machine took about as long
    /// as spawning a thread (BENCHMARKS.md).
    fn wait_for_work(&self, pool: &rayon_core::ThreadPool) {
        self.work_ready.store(false, Ordering::Release);
        let ready = Arc::clone(&self.work_ready);
        pool.spawn(move || {
            let start = Instant::now();
            while !ready.load(Ordering::Acquire) && start.elapsed() < BUSY_WAIT {
                std::hint::spin_loop();
            }
        });
    }
}

/// How long the helper waits busily for the next job before it sleeps.
const BUSY_WAIT: Duration = Duration::from_millis(1);

impl Drop for Helper {
    fn drop(&mut self) {
        // Dropping the pool tells its thread to finish (after a busy wait, at most
        // BUSY_WAIT); joining waits until it has.
        self.work_ready.store(true, Ordering::Release);
        drop(self.pool.take());
        if let Some(handle) = self.thread.lock().unwrap_or_else(|e| e.into_inner()).take() {
            let _ = handle.join();
        }
    }
}

impl std::fmt::Debug for KernelThreads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KernelThreads")
            .field("count", &self.count)
            .field("helper_started", &self.helper.get().is_some_and(Option::is_some))
            .finish()
    }
}

impl Clone for KernelThreads {
    /// The same number of threads, with a helper of its own once it splits work.
    fn clone(&self) -> KernelThreads {
        KernelThreads::new(self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_helper_starts_at_the_first_split_and_a_copy_without_one() {
        let threads = KernelThreads::new(2);
        assert!(threads.helper.get().is_none(), "no thread before any work");
        let caller = std::thread::current().id();
        let mut ran_on = None;
        threads.join(|| ran_on = Some(std::thread::current().id()), || ());
        assert!(ran_on.is_some_and(|id| id != caller), "the helper runs the other half");
        let copy = threads.clone();
        assert!(
            copy.helper.get().is_none(),
            "a copy holds no thread until it splits work"
        );
        drop(threads);
        let single = KernelThreads::single();
        let mut here = None;
        single.join(|| here = Some(std::thread::current().id()), || ());
        assert_eq!(here, Some(caller));
    }

    #[test]
    fn the_overlap_share_moves_towards_balance_and_stays_bounded() {
        let threads = KernelThreads::new(2);
        assert_eq!(threads.overlap_share(), 0.5);
        // The caller stepped for as long as its rows took: at 0.5 the helper was done in
        // half the caller's time, and the balanced share is 0.75; half way is 0.625.
        threads.record_overlap(Duration::from_millis(2), Duration::from_millis(1));
        assert!((threads.overlap_share() - 0.625).abs() < 1e-12);
        for _ in 0..50 {
            threads.record_overlap(Duration::from_millis(10), Duration::from_millis(1));
        }
        assert_eq!(threads.overlap_share(), 0.9);
        for _ in 0..50 {
            threads.record_overlap(Duration::from_millis(1), Duration::from_millis(10));
        }
        assert_eq!(threads.overlap_share(), 0.2);
        threads.record_overlap(Duration::from_millis(1), Duration::ZERO);
        assert_eq!(threads.overlap_share(), 0.2, "a helper with no time teaches nothing");
    }
}
