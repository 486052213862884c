//! Per-element accumulators over a run (docs/model.md section 5): `sum P ds`, `sum P dt`, the
//! contact time `sum dt`, `sum ds` and the orientation tensor, updated at each wear sample
//! over the elements of the patch only.
//!
//! Samples are batched ([`Batch`]) and applied row by row by the surface kernel
//! (`surface/kernel.rs`), every sample of the batch on a chunk of a row while the chunk's sums
//! sit in registers. Rows are independent, so a batch is split between the threads by rows,
//! each thread finding every sample's patch spans on its own rows and then applying them: one
//! hand-over per batch. Each element still receives its samples in time order, so the sums are
//! bit-identical whatever the batch size, the thread count or the split. The batch's buffers
//! are reserved for the largest batch of their mesh ([`Batch::for_mesh`]): taking and applying
//! samples allocates nothing.

use super::cross_shear::OrientationTensor;
use super::kernel::{apply_rows, ElementTerms};
use super::mesh::CupMesh;
use super::patch::Patch;
use super::threads::{KernelThreads, SplitKind};
use super::{ContactSample, CupFrame};
use crate::contact::ContactLaw;
use crate::params::SlidingModel;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The accumulated sums of every element, row-major like the mesh.
#[derive(Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Accumulators {
    /// `sum P ds` per element, Pa m = N/m (Archard's load times distance per area).
    pub pressure_distance: Vec<f64>,
    /// `sum P dt` per element, Pa s.
    pub pressure_time: Vec<f64>,
    /// `sum dt` while `P > 0` per element, s.
    pub contact_time: Vec<f64>,
    /// `sum ds` per element, m.
    pub distance: Vec<f64>,
    /// Orientation tensor component `sum P ds dx^2` per element, in the element's own tangent
    /// frame (e_theta, e_phi); [`OrientationTensor::turned`] turns it into (e1, e2), N/m.
    pub tensor_xx: Vec<f64>,
    /// Orientation tensor component `sum P ds dx dy`, N/m. The third, `sum P ds dy^2`, is
    /// `sum P ds - sum P ds dx^2` (a unit direction has `dx^2 + dy^2 = 1`): see
    /// [`Accumulators::tensor`].
    pub tensor_xy: Vec<f64>,
    /// Contact-path tensor `sum f_n ds d d^T` of the contact centre (global CS mode), N m.
    pub path_tensor: OrientationTensor,
}

impl Accumulators {
    /// Zeroed sums for `len` elements.
    pub fn new(len: usize) -> Accumulators {
        Accumulators {
            pressure_distance: written_zeros(len),
            pressure_time: written_zeros(len),
            contact_time: written_zeros(len),
            distance: written_zeros(len),
            tensor_xx: written_zeros(len),
            tensor_xy: written_zeros(len),
            path_tensor: OrientationTensor::default(),
        }
    }

    /// The orientation tensor of element `j`, in its own tangent frame (e_theta, e_phi):
    /// [`element_tensor`] of its sums.
    pub fn tensor(&self, j: usize) -> OrientationTensor {
        element_tensor(self.pressure_distance[j], self.tensor_xx[j], self.tensor_xy[j])
    }
}

impl Clone for Accumulators {
    fn clone(&self) -> Accumulators {
        let mut copy = Accumulators::default();
        copy.clone_from(self);
        copy
    }

    /// Copies the sums into this one's buffers, which grow only where they are shorter: an
    /// FMU state overwritten in place allocates nothing (`fmi2GetFMUstate`).
    fn clone_from(&mut self, source: &Accumulators) {
        let Accumulators {
            pressure_distance,
            pressure_time,
            contact_time,
            distance,
            tensor_xx,
            tensor_xy,
            path_tensor,
        } = source;
        self.pressure_distance.clone_from(pressure_distance);
        self.pressure_time.clone_from(pressure_time);
        self.contact_time.clone_from(contact_time);
        self.distance.clone_from(distance);
        self.tensor_xx.clone_from(tensor_xx);
        self.tensor_xy.clone_from(tensor_xy);
        self.path_tensor = *path_tensor;
    }
}

/// `len` zeros, written into memory now rather than left to the allocator's untouched pages.
///
/// Large zeroed allocations come from fresh pages that the kernel maps to its shared zero page
/// on the first read. The surface kernel reads a chunk's sums before it writes them, so that
/// every page of the sums would fault twice during the run, the second time (copy-on-write)
/// with a TLB flush of every CPU the process runs on: a quarter of a run's time at the
/// paper's settings (BENCHMARKS.md). Writing them here faults each page once, before the
/// helper thread exists.
fn written_zeros(len: usize) -> Vec<f64> {
    let mut zeros = Vec::with_capacity(len);
    zeros.resize(len, 0.0);
    zeros
}

/// An element's orientation tensor from its sums `sum P ds`, `sum P ds dx^2` and
/// `sum P ds dx dy` (N/m), in its own tangent frame (e_theta, e_phi): `yy` is the trace
/// `sum P ds` less `xx` (at least 0 after round-off).
#[inline(always)]
pub fn element_tensor(pressure_distance: f64, xx: f64, xy: f64) -> OrientationTensor {
    OrientationTensor {
        xx,
        xy,
        yy: (pressure_distance - xx).max(0.0),
    }
}

/// Tangential components `(v . e_theta, v . e_phi)` of a cup-frame vector at polar
/// `(sin, cos)` and azimuth `(sin, cos)`.
fn tangential(v: &Vector3<f64>, (st, ct): (f64, f64), (sp, cp): (f64, f64)) -> (f64, f64) {
    (ct * (cp * v.x + sp * v.y) - st * v.z, -sp * v.x + cp * v.y)
}

/// A local direction `(a_theta, a_phi)` at azimuth `(sin, cos)` turned into (e1, e2):
/// the angle `phi + alpha` of docs/model.md section 1.
fn to_cup_tangent((a_t, a_p): (f64, f64), (sp, cp): (f64, f64)) -> (f64, f64) {
    (cp * a_t - sp * a_p, sp * a_t + cp * a_p)
}

/// Polar `(sin, cos)` and azimuthal `(sin, cos)` of a unit cup-frame direction.
fn angles_of(n: &Vector3<f64>) -> ((f64, f64), (f64, f64)) {
    let s = n.xy().norm();
    let azimuth = if s > 0.0 { (n.y / s, n.x / s) } else { (0.0, 1.0) };
    ((s, n.z), azimuth)
}

/// Per-sample constants of the kernel, all in the cup frame.
#[derive(Debug, Clone, Copy)]
pub(super) struct SampleTerms {
    /// Contact normal `n`, 1.
    pub(super) normal: Vector3<f64>,
    /// Head angular velocity, rad/s.
    pub(super) omega: Vector3<f64>,
    /// `x' - omega x x`: the head surface velocity at `R_c u` is `R_c omega x u + offset`, m/s.
    pub(super) offset: Vector3<f64>,
    /// `R_c`, m.
    pub(super) cup: f64,
    /// Whether the sliding model is the contact path's.
    pub(super) contact_path: bool,
    /// The contact patch, whose spans are found when the batch is applied.
    pub(super) patch: Patch,
    /// The constants of the per-element arithmetic.
    pub(super) element: ElementTerms,
    /// The sample's weight in the contact-path tensor, `f_n |v_c| dt`, N m, and the
    /// direction `(g1, g2)` of the contact centre's slip in (e1, e2), added when the batch is
    /// applied.
    path_weight: f64,
    path_direction: (f64, f64),
}

/// One run of candidate columns of a sample's patch on one row.
#[derive(Debug, Clone, Copy)]
pub(super) struct Span {
    /// Row index.
    pub(super) row: u32,
    /// First column.
    pub(super) start: u32,
    /// One past the last column.
    pub(super) end: u32,
}

/// Samples taken but not yet applied to the sums: their constants, and the buffers their patch
/// spans are found into when the batch is applied. [`Batch::for_mesh`] reserves every buffer
/// for the largest batch its mesh can give, so that taking and applying samples never
/// allocates; a clone keeps the capacities.
#[derive(Debug)]
pub struct Batch {
    /// Each sample's constants.
    pub(super) terms: Vec<SampleTerms>,
    /// The spans of the rows the calling thread applies (reused).
    mine: BatchSpans,
    /// The spans of the rows the helper thread applies (reused).
    theirs: BatchSpans,
    /// Candidate elements per row of a few samples, to split the batch between threads
    /// (reused).
    row_load: Vec<usize>,
}

/// Every sample's patch spans on a range of rows, sample after sample, each sample's in
/// increasing row order.
#[derive(Debug, Default)]
pub(super) struct BatchSpans {
    spans: Vec<Span>,
    /// `spans[bounds[k]..bounds[k + 1]]` are sample k's.
    bounds: Vec<usize>,
}

impl BatchSpans {
    /// Empty buffers for `samples` samples of at most `spans_per_sample` spans each.
    fn with_capacity(samples: usize, spans_per_sample: usize) -> BatchSpans {
        BatchSpans {
            spans: Vec::with_capacity(samples * spans_per_sample),
            bounds: Vec::with_capacity(samples + 1),
        }
    }

    /// Finds the spans of `terms`' samples on the rows `rows` (replacing any held).
    ///
    /// The buffers are moved into locals while they fill: the two threads' `BatchSpans` sit
    /// side by side in a [`Batch`], so that pushing through `self` wrote both threads' vector
    /// lengths into one cache line, push after push, where both searched at once (the search's
    /// share of a two-thread run, `perf record`, four runs each: 2.7-6.6% before, 2.6-3.1%
    /// after); a local's length also stays in a register.
    pub(super) fn find(&mut self, terms: &[SampleTerms], mesh: &CupMesh, rows: Range<usize>) {
        let mut spans = std::mem::take(&mut self.spans);
        let mut bounds = std::mem::take(&mut self.bounds);
        spans.clear();
        bounds.clear();
        bounds.push(0);
        for t in terms {
            mesh.patch_spans_in(&t.patch, rows.clone(), |row, cols| {
                spans.push(Span {
                    row: row as u32,
                    start: cols.start as u32,
                    end: cols.end as u32,
                })
            });
            bounds.push(spans.len());
        }
        self.spans = spans;
        self.bounds = bounds;
    }

    /// The samples `terms` with these spans, for the kernel.
    pub(super) fn part<'a>(&'a self, terms: &'a [SampleTerms]) -> BatchPart<'a> {
        BatchPart {
            terms,
            spans: &self.spans,
            bounds: &self.bounds,
        }
    }
}

/// What the kernel applies: the samples' constants and their spans on some rows.
#[derive(Debug, Clone, Copy)]
pub(super) struct BatchPart<'a> {
    /// Each sample's constants.
    pub(super) terms: &'a [SampleTerms],
    /// Every sample's spans on the rows, sample after sample.
    pub(super) spans: &'a [Span],
    /// `spans[bounds[k]..bounds[k + 1]]` are sample k's.
    pub(super) bounds: &'a [usize],
}

impl BatchPart<'_> {
    /// The rows the spans lie in (empty without spans).
    pub(super) fn rows(&self) -> Range<usize> {
        let first = self.spans.iter().map(|s| s.row as usize).min().unwrap_or(0);
        let end = self.spans.iter().map(|s| s.row as usize + 1).max().unwrap_or(0);
        first..end.max(first)
    }
}

impl Clone for Batch {
    /// The same samples, in buffers of the same capacities (the spans are found again when the
    /// batch is applied).
    fn clone(&self) -> Batch {
        let mut copy = Batch {
            terms: Vec::new(),
            mine: BatchSpans::default(),
            theirs: BatchSpans::default(),
            row_load: Vec::new(),
        };
        copy.clone_from(self);
        copy
    }

    /// The same samples in this batch's buffers, each reserved to at least the source's
    /// capacity (so that applying them allocates nothing); buffers as large already are
    /// reused, as when an FMU state is overwritten in place.
    fn clone_from(&mut self, source: &Batch) {
        /// Empties `v` and makes room for `capacity` elements, growing it to exactly that
        /// where it is smaller (an amortised `reserve` could double the capacities of a state
        /// and an instance each time one is copied into the other).
        fn emptied_with_room<T>(v: &mut Vec<T>, capacity: usize) {
            v.clear();
            v.reserve_exact(capacity);
        }
        let Batch {
            terms,
            mine,
            theirs,
            row_load,
        } = source;
        emptied_with_room(&mut self.terms, terms.capacity());
        self.terms.extend_from_slice(terms);
        for (to, from) in [(&mut self.mine, mine), (&mut self.theirs, theirs)] {
            emptied_with_room(&mut to.spans, from.spans.capacity());
            emptied_with_room(&mut to.bounds, from.bounds.capacity());
        }
        emptied_with_room(&mut self.row_load, row_load.capacity());
    }
}

/// Samples per batch: a row's sums are read and written once per batch.
pub const BATCH_SAMPLES: usize = 64;

impl Batch {
    /// An empty batch for samples on `mesh`, its buffers reserved for [`BATCH_SAMPLES`]
    /// samples whose patches cover the whole mesh: a patch gives at most two spans per row
    /// (one row's columns wrap around at most once). The span buffers take
    /// `2 BATCH_SAMPLES rows` spans of 12 bytes each, 276 kB at rho = 360; pages never written
    /// to are never resident.
    pub fn for_mesh(mesh: &CupMesh) -> Batch {
        let spans_per_sample = 2 * mesh.rows();
        Batch {
            terms: Vec::with_capacity(BATCH_SAMPLES),
            mine: BatchSpans::with_capacity(BATCH_SAMPLES, spans_per_sample),
            theirs: BatchSpans::with_capacity(BATCH_SAMPLES, spans_per_sample),
            row_load: Vec::with_capacity(mesh.rows()),
        }
    }

    /// Whether the batch holds no sample.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether the batch is full and should be applied.
    pub fn is_full(&self) -> bool {
        self.terms.len() >= BATCH_SAMPLES
    }

    /// The row where the batch splits between two threads: where the share `caller_share`
    /// of the candidate elements of its first, middle and last samples lies below (the
    /// calling thread takes the rows below, the helper the rest; the patch moves little
    /// within a batch, and the split changes only the balance, never the sums). `None` where
    /// the patches cover fewer than eight rows.
    fn split_row(&mut self, mesh: &CupMesh, caller_share: f64) -> Option<usize> {
        let n = self.terms.len();
        let probes = [0, n / 2, n - 1];
        let (row_load, rows) = (&mut self.row_load, mesh.rows());
        row_load.clear();
        row_load.resize(rows, 0);
        let mut total = 0;
        for k in probes {
            mesh.patch_spans_in(&self.terms[k].patch, 0..rows, |row, cols| {
                row_load[row] += cols.len();
                total += cols.len();
            });
        }
        let first = row_load.iter().position(|&c| c > 0)?;
        let end = row_load.iter().rposition(|&c| c > 0)? + 1;
        if end - first < 8 {
            return None;
        }
        let wanted = caller_share * total as f64;
        let mut running = 0;
        let below = row_load[first..end].iter().position(|&c| {
            running += c;
            running as f64 >= wanted
        })?;
        Some((first + below + 1).clamp(first + 1, end - 1))
    }
}

/// Mutable views of the sums of the rows `first..`, for one thread.
pub(super) struct RowSums<'a> {
    /// First row of the views.
    pub(super) first: usize,
    /// Columns per row.
    pub(super) cols: usize,
    /// The rows' `pressure_distance`.
    pub(super) pressure_distance: &'a mut [f64],
    /// The rows' `pressure_time`.
    pub(super) pressure_time: &'a mut [f64],
    /// The rows' `contact_time`.
    pub(super) contact_time: &'a mut [f64],
    /// The rows' `distance`.
    pub(super) distance: &'a mut [f64],
    /// The rows' `tensor_xx`.
    pub(super) tensor_xx: &'a mut [f64],
    /// The rows' `tensor_xy`.
    pub(super) tensor_xy: &'a mut [f64],
    /// Depth of each element's surface below the original sphere (wear plus creep), m; `None`
    /// on the paper's constant geometry.
    pub(super) depth: Option<&'a [f64]>,
}

impl<'a> RowSums<'a> {
    /// Views of every row of `acc`.
    pub(super) fn all(acc: &'a mut Accumulators, cols: usize, depth: Option<&'a [f64]>) -> RowSums<'a> {
        RowSums {
            first: 0,
            cols,
            depth,
            pressure_distance: &mut acc.pressure_distance,
            pressure_time: &mut acc.pressure_time,
            contact_time: &mut acc.contact_time,
            distance: &mut acc.distance,
            tensor_xx: &mut acc.tensor_xx,
            tensor_xy: &mut acc.tensor_xy,
        }
    }

    /// Splits into the rows before `row` and from `row` on.
    fn split_at_row(self, row: usize) -> (RowSums<'a>, RowSums<'a>) {
        let at = (row - self.first) * self.cols;
        let (a0, b0) = self.pressure_distance.split_at_mut(at);
        let (a1, b1) = self.pressure_time.split_at_mut(at);
        let (a2, b2) = self.contact_time.split_at_mut(at);
        let (a3, b3) = self.distance.split_at_mut(at);
        let (a4, b4) = self.tensor_xx.split_at_mut(at);
        let (a5, b5) = self.tensor_xy.split_at_mut(at);
        let (da, db) = match self.depth {
            Some(d) => {
                let (x, y) = d.split_at(at);
                (Some(x), Some(y))
            }
            None => (None, None),
        };
        (
            RowSums {
                first: self.first,
                cols: self.cols,
                depth: da,
                pressure_distance: a0,
                pressure_time: a1,
                contact_time: a2,
                distance: a3,
                tensor_xx: a4,
                tensor_xy: a5,
            },
            RowSums {
                first: row,
                cols: self.cols,
                depth: db,
                pressure_distance: b0,
                pressure_time: b1,
                contact_time: b2,
                distance: b3,
                tensor_xx: b4,
                tensor_xy: b5,
            },
        )
    }
}

/// Adds one sample to the batch (its contact-path weight goes into the path tensor when the
/// batch is applied, in the samples' order).
pub fn accumulate(batch: &mut Batch, cup: &CupFrame, law: &ContactLaw, sliding: SlidingModel, s: &ContactSample) {
    let delta = s.penetration;
    if delta <= 0.0 {
        return;
    }
    let n = cup.to_cup(&s.normal);
    let omega = cup.to_cup(&s.omega);
    let x = cup.to_cup(&s.position);
    let v_c = cup.to_cup(&s.slip_velocity);
    let (n_polar, n_azimuth) = angles_of(&n);
    let path_speed = v_c.norm();
    let (gx, gy) = if path_speed > 0.0 {
        to_cup_tangent(tangential(&(v_c / path_speed), n_polar, n_azimuth), n_azimuth)
    } else {
        (1.0, 0.0)
    };
    let path = match sliding {
        SlidingModel::Kinematic => None,
        SlidingModel::ContactPath => Some((path_speed, gx, gy)),
    };
    let offset = cup.to_cup(&s.velocity) - omega.cross(&x);
    let patch = Patch {
        normal: n,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    batch.terms.push(SampleTerms {
        normal: n,
        omega,
        offset,
        cup: law.cup_radius,
        contact_path: path.is_some(),
        element: ElementTerms::new(law, delta, patch.chord2_limit, path, s.weight),
        patch,
        path_weight: s.normal_force * path_speed * s.weight,
        path_direction: (gx, gy),
    });
}

/// Applies the batch to the sums, split by rows between `threads` (each thread finds the
/// spans of every sample on its own rows, then applies them), and empties it.
pub fn flush(
    batch: &mut Batch,
    acc: &mut Accumulators,
    mesh: &CupMesh,
    threads: &KernelThreads,
    depth: Option<&[f64]>,
) {
    apply_batch(batch, acc, mesh, threads, depth, None::<fn()>);
}

/// [`flush`] (without an evolved surface) while `run` runs on the calling thread before its
/// share of the rows: the helper takes the larger share that keeps the two threads busy
/// alike ([`KernelThreads::helper_share`]). Returns what `run` returns. With one thread the
/// batch is applied first.
pub fn flush_while<R>(
    batch: &mut Batch,
    acc: &mut Accumulators,
    mesh: &CupMesh,
    threads: &KernelThreads,
    run: impl FnOnce() -> R,
) -> R {
    let mut result = None;
    apply_batch(batch, acc, mesh, threads, None, Some(|| result = Some(run())));
    result.expect("apply_batch calls `run` once")
}

/// [`flush`] and `run`, once: where the batch splits between two threads on the calling
/// thread before its rows, else after the batch.
fn apply_batch(
    batch: &mut Batch,
    acc: &mut Accumulators,
    mesh: &CupMesh,
    threads: &KernelThreads,
    depth: Option<&[f64]>,
    run: Option<impl FnOnce()>,
) {
    if batch.is_empty() {
        if let Some(run) = run {
            run();
        }
        return;
    }
    for t in &batch.terms {
        let (gx, gy) = t.path_direction;
        acc.path_tensor.add(t.path_weight, gx, gy);
    }
    let mut sums = RowSums::all(acc, mesh.cols(), depth);
    let kind = if run.is_some() {
        SplitKind::Overlapped
    } else {
        SplitKind::Plain
    };
    let split = if threads.parallel() {
        batch.split_row(mesh, 1.0 - threads.helper_share(kind))
    } else {
        None
    };
    let Batch {
        terms, mine, theirs, ..
    } = batch;
    let terms = &terms[..];
    match split {
        Some(mid) => {
            let (mut low, mut high) = sums.split_at_row(mid);
            let start = Instant::now();
            let helper_done = AtomicU64::new(0);
            // When the calling thread was done (stepping first, where it ran `run`).
            let mut caller_done = Duration::ZERO;
            threads.join(
                || {
                    theirs.find(terms, mesh, mid..mesh.rows());
                    apply_rows(theirs.part(terms), mesh, &mut high);
                    helper_done.store(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
                },
                || {
                    if let Some(run) = run {
                        run();
                    }
                    mine.find(terms, mesh, 0..mid);
                    apply_rows(mine.part(terms), mesh, &mut low);
                    caller_done = start.elapsed();
                },
            );
            threads.record_split(kind, caller_done, Duration::from_nanos(helper_done.into_inner()));
        }
        None => {
            mine.find(terms, mesh, 0..mesh.rows());
            apply_rows(mine.part(terms), mesh, &mut sums);
            if let Some(run) = run {
                run();
            }
        }
    }
    batch.terms.clear();
}
