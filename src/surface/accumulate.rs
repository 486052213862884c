//! Per-element accumulators over a run (docs/model.md section 5): `sum P ds`, `sum P dt`, the
//! contact time `sum dt`, `sum ds` and the orientation tensor, updated at each wear sample
//! over the elements of the patch only.
//!
//! Samples are batched ([`Batch`]) and applied row by row by the surface kernel
//! (`surface/engine/kernel.rs`), every sample of the batch on a chunk of a row while the chunk's sums
//! sit in registers. Rows are independent, so a batch is split between the threads by rows,
//! each thread finding every sample's patch spans on its own rows and then applying them: one
//! hand-over per batch. Each element still receives its samples in time order, so the sums are
//! bit-identical whatever the batch size, the thread count or the split. The batch's buffers
//! are reserved for the largest batch of their mesh ([`Batch::for_mesh`]): taking and applying
//! samples allocates nothing.

pub use super::cross_shear::element_tensor;
use super::cross_shear::OrientationTensor;
pub use super::engine::batch::Batch;
use super::engine::batch::{RowSums, SampleTerms};
use super::engine::kernel::apply_rows;
use super::engine::terms::ElementTerms;
use super::engine::threads::{KernelThreads, SplitKind};
use super::mesh::CupMesh;
use super::patch::Patch;
use super::{ContactSample, CupFrame};
use crate::contact::ContactLaw;
use crate::params::SlidingModel;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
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

/// Views of every row of the sums of `acc` (`cols` columns a row), for the kernel.
pub(crate) fn row_sums<'a>(acc: &'a mut Accumulators, cols: usize, depth: Option<&'a [f64]>) -> RowSums<'a> {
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
        eccentricity: law.clearance + delta,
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

/// [`flush`] while `run` runs on the calling thread before its share of the rows: the helper
/// takes the larger share that keeps the two threads busy alike
/// ([`KernelThreads::helper_share`]). Returns what `run` returns. With one thread the batch
/// is applied first.
pub fn flush_while<R>(
    batch: &mut Batch,
    acc: &mut Accumulators,
    mesh: &CupMesh,
    threads: &KernelThreads,
    depth: Option<&[f64]>,
    run: impl FnOnce() -> R,
) -> R {
    let mut result = None;
    apply_batch(batch, acc, mesh, threads, depth, Some(|| result = Some(run())));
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
    let mut sums = row_sums(acc, mesh.cols(), depth);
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
