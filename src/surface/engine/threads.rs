//! The threads the surface work is split between: the calling thread and at most one helper,
//! kept alive between batches. Spawning a thread for each batch cost about 0.4 ms a batch on
//! the development machine, waking a parked one about 0.1 ms (BENCHMARKS.md); at 172 batches a
//! walking cycle, that is the difference between 2 and 1.3 cores' worth.
//!
//! The helper is a thread of our own that takes one job at a time from a slot: the job is the
//! caller's closure, borrowed (a pointer to it and the function that calls it), so that handing
//! work over allocates nothing, and [`KernelThreads::join`] returns only once the helper is done
//! with it, also when the caller's own half panics. Each side waits for the other awake for a
//! while before it sleeps (the helper for its next job, the caller for the helper's end of a
//! job), since waking a sleeping thread of this virtual machine costs tens of microseconds,
//! and yields its CPU at every look, so that waiting takes no time from threads with work:
//! the other side, the helpers of other FMU instances, other processes. Dropping the
//! [`KernelThreads`] joins the helper: nothing of ours still runs when a host unloads the FMU
//! after `fmi2FreeInstance`. It starts at the first split, so that copies never stepped (FMU
//! state snapshots) hold no thread.

use std::any::Any;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The calling thread and, for more than one thread, a helper kept between batches.
pub struct KernelThreads {
    /// Threads asked for (the work splits between at most two), 1.
    count: usize,
    /// The helper, started at the first split (`None` inside: one thread, or it could not
    /// be started).
    helper: OnceLock<Option<Helper>>,
    /// The helper's share of a batch of each [`SplitKind`], in its order
    /// ([`KernelThreads::helper_share`]): the bits of an `f64`.
    shares: [AtomicU64; 2],
}

/// How a batch is split between the threads: each kind learns the helper's share from its own
/// batches ([`KernelThreads::helper_share`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitKind {
    /// The calling thread steps the dynamics on before it takes its rows (a batch applied
    /// within an `advance_to`).
    Overlapped,
    /// Both threads take their rows at once (an FMU read's pending samples, a run's last
    /// batch).
    Plain,
}

/// The helper thread and the slot it takes its jobs from.
struct Helper {
    shared: Arc<Shared>,
    /// Always `Some` but while being dropped.
    thread: Option<JoinHandle<()>>,
}

/// What the calling thread and the helper share.
struct Shared {
    slot: Mutex<Slot>,
    /// Signalled when a job is posted or the helper is to quit.
    posted: Condvar,
    /// Signalled when the helper is done with its job.
    finished: Condvar,
    /// Jobs posted so far: the helper, waiting awake, watches it without the lock.
    jobs_posted: AtomicU64,
    /// Jobs the helper is done with so far: the calling thread, waiting awake, watches it
    /// without the lock.
    jobs_done: AtomicU64,
}

/// The job slot.
#[derive(Default)]
struct Slot {
    job: Option<Job>,
    /// Set when the job taken last is done.
    done: bool,
    /// Its panic, to be resumed on the calling thread.
    panic: Option<Box<dyn Any + Send>>,
    quit: bool,
}

/// A closure of the calling thread's, borrowed: a pointer to an `Option` holding it and the
/// function that takes it out and calls it.
struct Job {
    closure: *mut (),
    call: unsafe fn(*mut ()),
}

// SAFETY: a `Job` only ever points to an `Option<A>` with `A: Send` (see `KernelThreads::join`),
// which the helper takes out and calls while the calling thread waits.
#[allow(unsafe_code)]
unsafe impl Send for Job {}

/// Calls the closure of type `A` that `closure` points to, in its `Option`.
///
/// # Safety
/// `closure` points to a live `Option<A>`, that nothing else touches during the call.
#[allow(unsafe_code)]
unsafe fn call_once<A: FnOnce()>(closure: *mut ()) {
    // SAFETY: the caller's contract.
    let closure = unsafe { &mut *(closure as *mut Option<A>) };
    if let Some(f) = closure.take() {
        f()
    }
}

impl KernelThreads {
    /// `count` threads (at least 1; the work uses at most two). If the helper thread cannot be
    /// started, the work runs on the calling thread alone, with the same results.
    pub fn new(count: usize) -> KernelThreads {
        KernelThreads {
            count: count.max(1),
            helper: OnceLock::new(),
            shares: [const { AtomicU64::new(0.5f64.to_bits()) }; 2],
        }
    }

    /// The helper's share of the candidate elements of a batch split as `kind`: learnt from
    /// the batches of that kind before ([`KernelThreads::record_split`]), between 0.2 and
    /// 0.9, 0.5 at first. Overlapped, the helper takes the larger share while the calling
    /// thread steps the dynamics; plain, the share evens out what else differs between the
    /// threads (the rows' costs, the caches, the two CPUs of a virtual machine: the helper's
    /// upper rows can take 16% longer than the caller's lower ones at an even split of FMU
    /// reads, BENCHMARKS.md, "Decisions measured"). The share changes the balance only,
    /// never the sums.
    pub fn helper_share(&self, kind: SplitKind) -> f64 {
        f64::from_bits(self.shares[kind as usize].load(Ordering::Relaxed))
    }

    /// Learns from one batch split as `kind`: with the share `f`, the calling thread was
    /// done after `caller` (stepping, if it did, and its rows) and the helper after `helper`.
    /// The share that would have made them equal, the helper's rows taking time in
    /// proportion, is `f (caller + helper) / (2 helper)`; the share moves half way to it.
    pub fn record_split(&self, kind: SplitKind, caller: Duration, helper: Duration) {
        let (caller, helper) = (caller.as_secs_f64(), helper.as_secs_f64());
        if helper <= 0.0 {
            return;
        }
        let share = self.helper_share(kind);
        let balanced = share * (caller + helper) / (2.0 * helper);
        let next = (0.5 * (share + balanced)).clamp(0.2, 0.9);
        self.shares[kind as usize].store(next.to_bits(), Ordering::Relaxed);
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

    /// Whether the helper thread runs (it starts at the first split of work).
    pub fn started(&self) -> bool {
        self.helper.get().is_some_and(Option::is_some)
    }

    fn helper(&self) -> Option<&Helper> {
        self.helper
            .get_or_init(|| self.parallel().then(Helper::start).flatten())
            .as_ref()
    }

    /// Runs `theirs` on the helper (or here, without one) and `mine` on the calling thread;
    /// returns when both have. A panic in either is resumed here. Allocates nothing once the
    /// helper has started (its first call spawns it).
    pub fn join<A: FnOnce() + Send, B: FnOnce()>(&self, theirs: A, mine: B) {
        let Some(helper) = self.helper() else {
            theirs();
            mine();
            return;
        };
        let mut theirs = Some(theirs);
        helper.post(Job {
            closure: &mut theirs as *mut Option<A> as *mut (),
            call: call_once::<A>,
        });
        // `theirs` lives on this frame: wait for the helper before leaving it, also when
        // `mine` panics.
        struct WaitForHelper<'a>(&'a Helper);
        impl Drop for WaitForHelper<'_> {
            fn drop(&mut self) {
                if let Some(panic) = self.0.wait() {
                    if !std::thread::panicking() {
                        resume_unwind(panic)
                    }
                }
            }
        }
        let wait = WaitForHelper(helper);
        mine();
        drop(wait);
    }
}

impl Helper {
    fn start() -> Option<Helper> {
        let shared = Arc::new(Shared {
            slot: Mutex::new(Slot::default()),
            posted: Condvar::new(),
            finished: Condvar::new(),
            jobs_posted: AtomicU64::new(0),
            jobs_done: AtomicU64::new(0),
        });
        let theirs = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("hipwear-kernel".into())
            .spawn(move || theirs.serve())
            .ok()?;
        Some(Helper {
            shared,
            thread: Some(thread),
        })
    }

    /// Hands `job` to the helper.
    fn post(&self, job: Job) {
        let mut slot = self.shared.lock();
        debug_assert!(slot.job.is_none(), "a job is posted while one is pending");
        slot.job = Some(job);
        slot.done = false;
        self.shared.jobs_posted.fetch_add(1, Ordering::Release);
        drop(slot);
        self.shared.posted.notify_one();
    }

    /// Waits until the helper is done with the job posted last; its panic, if it panicked.
    /// Awake for up to [`BUSY_WAIT`] first ([`wait_awake`]): a caller asleep on the condition
    /// variable takes 20-36 us a hand-over to wake, about a tenth of an FMU read's share of
    /// the samples (BENCHMARKS.md, "Decisions measured").
    fn wait(&self) -> Option<Box<dyn Any + Send>> {
        let posted = self.shared.jobs_posted.load(Ordering::Relaxed);
        wait_awake(|| self.shared.jobs_done.load(Ordering::Acquire) == posted);
        let mut slot = self.shared.lock();
        while !slot.done {
            slot = self.shared.finished.wait(slot).unwrap_or_else(|e| e.into_inner());
        }
        slot.panic.take()
    }
}

impl Shared {
    /// The slot, also after a panic elsewhere (the slot's state stays consistent: every
    /// change is made in one piece under the lock).
    fn lock(&self) -> MutexGuard<'_, Slot> {
        self.slot.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The helper's loop: take a job, run it, say it is done; between jobs wait awake for up
    /// to [`BUSY_WAIT`] before sleeping ([`wait_awake`]), since a thread that sleeps lets its
    /// CPU idle, and waking an idle CPU of a virtual machine took about as long as spawning a
    /// thread (BENCHMARKS.md).
    fn serve(&self) {
        let mut taken = 0;
        loop {
            wait_awake(|| self.jobs_posted.load(Ordering::Acquire) != taken);
            let mut slot = self.lock();
            let job = loop {
                if slot.quit {
                    return;
                }
                if let Some(job) = slot.job.take() {
                    break job;
                }
                slot = self.posted.wait(slot).unwrap_or_else(|e| e.into_inner());
            };
            drop(slot);
            taken = self.jobs_posted.load(Ordering::Acquire);
            // SAFETY: the job's closure lives until the poster has seen `done` (see
            // `KernelThreads::join`), and nothing else touches it meanwhile.
            #[allow(unsafe_code)]
            let outcome = catch_unwind(AssertUnwindSafe(|| unsafe { (job.call)(job.closure) }));
            let mut slot = self.lock();
            slot.panic = outcome.err();
            slot.done = true;
            self.jobs_done.fetch_add(1, Ordering::Release);
            drop(slot);
            self.finished.notify_one();
        }
    }
}

/// How long the helper waits awake for the next job, and the calling thread for the helper
/// to finish one, before sleeping.
const BUSY_WAIT: Duration = Duration::from_millis(1);

/// Returns once `ready` holds or [`BUSY_WAIT`] has passed, yielding the CPU between looks: a
/// thread with work on the same CPU runs meanwhile (with none, the yield returns at once).
/// Spinning instead takes the CPU from it: three FMU instances stepped in turn by one host
/// thread took twice as long as one after the other, and three CLI runs at once on two cores
/// a quarter longer (BENCHMARKS.md, "Decisions measured").
fn wait_awake(ready: impl Fn() -> bool) {
    let start = Instant::now();
    while !ready() && start.elapsed() < BUSY_WAIT {
        std::thread::yield_now();
    }
}

impl Drop for Helper {
    fn drop(&mut self) {
        self.shared.lock().quit = true;
        self.shared.posted.notify_one();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl std::fmt::Debug for KernelThreads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KernelThreads")
            .field("count", &self.count)
            .field("helper_started", &self.started())
            .finish()
    }
}

impl Clone for KernelThreads {
    /// The same number of threads, with a helper of its own once it splits work.
    fn clone(&self) -> KernelThreads {
        KernelThreads::new(self.count)
    }

    /// The same number of threads, keeping this one's helper where the count is the same (an
    /// FMU state restored into a running instance: no thread started or joined).
    fn clone_from(&mut self, source: &KernelThreads) {
        if self.count != source.count {
            *self = source.clone();
        }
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
    fn every_hand_over_runs_both_halves_once_and_a_panic_comes_back_after_both() {
        let threads = KernelThreads::new(2);
        let (mut theirs, mut mine) = (0u64, 0u64);
        for k in 0..20_000u64 {
            // Alternate quick jobs with ones that outlast the helper's wait awake, so that it
            // is woken from sleep too.
            let pause = if k % 5_000 == 0 {
                Duration::from_millis(3)
            } else {
                Duration::ZERO
            };
            threads.join(
                || {
                    std::thread::sleep(pause);
                    theirs += k
                },
                || mine += 2 * k,
            );
        }
        assert_eq!((theirs, mine), (199_990_000, 399_980_000));

        // The helper's panic is resumed on the calling thread, and the threads work on.
        let caught = std::panic::catch_unwind(AssertUnwindSafe(|| threads.join(|| panic!("the helper's half"), || ())));
        let message = caught.expect_err("the helper's panic comes back");
        assert_eq!(message.downcast_ref::<&str>(), Some(&"the helper's half"));
        // A panic of the caller's half leaves only once the helper is done with its half.
        let helper_done = std::sync::atomic::AtomicBool::new(false);
        let caught = std::panic::catch_unwind(AssertUnwindSafe(|| {
            threads.join(
                || {
                    std::thread::sleep(Duration::from_millis(20));
                    helper_done.store(true, Ordering::SeqCst)
                },
                || panic!("the caller's half"),
            )
        }));
        assert!(caught.is_err() && helper_done.load(Ordering::SeqCst));
        let mut after = 0;
        threads.join(|| after += 1, || ());
        assert_eq!(after, 1);
    }

    #[test]
    fn each_share_moves_towards_balance_and_stays_bounded() {
        let threads = KernelThreads::new(2);
        let (overlapped, plain) = (SplitKind::Overlapped, SplitKind::Plain);
        assert_eq!(
            [threads.helper_share(overlapped), threads.helper_share(plain)],
            [0.5; 2]
        );
        // The caller stepped for as long as its rows took: at 0.5 the helper was done in
        // half the caller's time, and the balanced share is 0.75; half way is 0.625.
        threads.record_split(overlapped, Duration::from_millis(2), Duration::from_millis(1));
        assert!((threads.helper_share(overlapped) - 0.625).abs() < 1e-12);
        assert_eq!(
            threads.helper_share(plain),
            0.5,
            "each kind learns from its own batches"
        );
        for _ in 0..50 {
            threads.record_split(overlapped, Duration::from_millis(10), Duration::from_millis(1));
        }
        assert_eq!(threads.helper_share(overlapped), 0.9);
        for _ in 0..50 {
            threads.record_split(overlapped, Duration::from_millis(1), Duration::from_millis(10));
        }
        assert_eq!(threads.helper_share(overlapped), 0.2);
        threads.record_split(overlapped, Duration::from_millis(1), Duration::ZERO);
        assert_eq!(
            threads.helper_share(overlapped),
            0.2,
            "a helper with no time teaches nothing"
        );
        // A helper 16% slower than the caller at an even split: half way to 0.5 * 2.16 / 2.32.
        threads.record_split(plain, Duration::from_millis(100), Duration::from_millis(116));
        assert!((threads.helper_share(plain) - 0.25 * (1.0 + 2.16 / 2.32)).abs() < 1e-12);
        assert_eq!(threads.helper_share(overlapped), 0.2);
    }
}
