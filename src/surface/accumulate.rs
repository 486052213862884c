//! Per-element accumulators over a run (MODEL.md section 5): `sum P ds`, `sum P dt`, the
//! contact time `sum dt`, `sum ds` and the orientation tensor, updated at each wear sample
//! over the elements of the patch only.
//!
//! Samples are batched ([`Batch`]): each sample's patch spans are found when it is taken, and
//! the batch is applied row by row, every sample of the batch on a row before the next row, so
//! that a row's sums are read and written once per batch rather than once per sample (the
//! kernel is bound by memory traffic otherwise). Rows are independent, so a batch may be split
//! between threads by rows; each element still receives its samples in time order, so the sums
//! are bit-identical whatever the batch size or the thread count. The kernel runs over
//! contiguous column spans without branches (elements of a span outside the patch add zeros),
//! so that it vectorises. The batch's buffers keep their capacity: nothing is allocated per
//! sample once the first batch has run.

use super::cross_shear::OrientationTensor;
use super::mesh::CupMesh;
use super::patch::Patch;
use super::{ContactSample, CupFrame};
use crate::contact::ContactLaw;
use crate::params::SlidingModel;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The accumulated sums of every element, row-major like the mesh.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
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
    /// frame (e_theta, e_phi); [`Accumulators::tensor_in_cup_frame`] turns it into (e1, e2), N/m.
    pub tensor_xx: Vec<f64>,
    /// Orientation tensor component `sum P ds dx dy`, N/m.
    pub tensor_xy: Vec<f64>,
    /// Orientation tensor component `sum P ds dy^2`, N/m.
    pub tensor_yy: Vec<f64>,
    /// Contact-path tensor `sum f_n ds d d^T` of the contact centre (global CS mode), N m.
    pub path_tensor: OrientationTensor,
}

impl Accumulators {
    /// Zeroed sums for `len` elements.
    pub fn new(len: usize) -> Accumulators {
        Accumulators {
            pressure_distance: vec![0.0; len],
            pressure_time: vec![0.0; len],
            contact_time: vec![0.0; len],
            distance: vec![0.0; len],
            tensor_xx: vec![0.0; len],
            tensor_xy: vec![0.0; len],
            tensor_yy: vec![0.0; len],
            path_tensor: OrientationTensor::default(),
        }
    }

    /// The orientation tensor of element `j`, in its own tangent frame (e_theta, e_phi).
    pub fn tensor(&self, j: usize) -> OrientationTensor {
        OrientationTensor {
            xx: self.tensor_xx[j],
            xy: self.tensor_xy[j],
            yy: self.tensor_yy[j],
        }
    }

    /// The orientation tensor of element `j` at azimuth `(sin, cos)` turned into the cup frame
    /// (e1, e2): a direction at angle alpha from e_theta has the angle `phi + alpha` there
    /// (MODEL.md section 1), so `T' = R(phi) T R(phi)^T`.
    pub fn tensor_in_cup_frame(&self, j: usize, (sp, cp): (f64, f64)) -> OrientationTensor {
        let t = self.tensor(j);
        OrientationTensor {
            xx: cp * cp * t.xx - 2.0 * sp * cp * t.xy + sp * sp * t.yy,
            xy: sp * cp * (t.xx - t.yy) + (cp * cp - sp * sp) * t.xy,
            yy: sp * sp * t.xx + 2.0 * sp * cp * t.xy + cp * cp * t.yy,
        }
    }
}

/// Tangential components `(v . e_theta, v . e_phi)` of a cup-frame vector at polar
/// `(sin, cos)` and azimuth `(sin, cos)`.
fn tangential(v: &Vector3<f64>, (st, ct): (f64, f64), (sp, cp): (f64, f64)) -> (f64, f64) {
    (ct * (cp * v.x + sp * v.y) - st * v.z, -sp * v.x + cp * v.y)
}

/// A local direction `(a_theta, a_phi)` at azimuth `(sin, cos)` turned into (e1, e2):
/// the angle `phi + alpha` of MODEL.md section 1.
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
struct SampleTerms {
    normal: Vector3<f64>,
    /// Head angular velocity, rad/s.
    omega: Vector3<f64>,
    /// `x' - omega x x`: the head surface velocity at `R_c u` is `R_c omega x u + offset`, m/s.
    offset: Vector3<f64>,
    /// Contact-path mode: the contact centre's slip speed (m/s) and unit direction in (e1, e2).
    path: Option<(f64, f64, f64)>,
    /// Penetration `delta`, m.
    delta: f64,
    /// `(e / R_h)^2`, 1.
    ecc2_over_head2: f64,
    /// `R_h`, `R_c`, `e`, m.
    head: f64,
    cup: f64,
    ecc: f64,
    /// `K / Gamma`, Pa/m.
    stiffness: f64,
    /// Sample weight, s.
    dt: f64,
}

/// One run of candidate columns of a sample's patch on one row.
#[derive(Debug, Clone, Copy)]
struct Span {
    row: u32,
    start: u32,
    end: u32,
}

/// Samples taken but not yet applied to the sums: their constants and patch spans (each
/// sample's spans in increasing row order).
#[derive(Debug, Clone, Default)]
pub struct Batch {
    terms: Vec<SampleTerms>,
    spans: Vec<Span>,
    /// `spans[bounds[k]..bounds[k + 1]]` are sample k's.
    bounds: Vec<usize>,
    /// Candidate elements per row, to split a batch between threads (reused).
    row_load: Vec<usize>,
}

/// Samples per batch: enough that a row's sums are reused many times while it is in cache.
pub const BATCH_SAMPLES: usize = 64;

impl Batch {
    /// Whether the batch holds no sample.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether the batch is full and should be applied.
    pub fn is_full(&self) -> bool {
        self.terms.len() >= BATCH_SAMPLES
    }

    fn clear(&mut self) {
        self.terms.clear();
        self.spans.clear();
        self.bounds.clear();
    }
}

/// Mutable views of the sums of the rows `first_row..`, for one thread.
struct RowSums<'a> {
    first: usize,
    cols: usize,
    pressure_distance: &'a mut [f64],
    pressure_time: &'a mut [f64],
    contact_time: &'a mut [f64],
    distance: &'a mut [f64],
    tensor_xx: &'a mut [f64],
    tensor_xy: &'a mut [f64],
    tensor_yy: &'a mut [f64],
    /// Depth of each element's surface below the original sphere (wear plus creep), m; `None`
    /// on the paper's constant geometry.
    depth: Option<&'a [f64]>,
}

impl<'a> RowSums<'a> {
    fn all(acc: &'a mut Accumulators, cols: usize, depth: Option<&'a [f64]>) -> RowSums<'a> {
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
            tensor_yy: &mut acc.tensor_yy,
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
        let (a6, b6) = self.tensor_yy.split_at_mut(at);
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
                tensor_yy: a6,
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
                tensor_yy: b6,
            },
        )
    }
}

/// One row's span of the kernel, compiled for the best instruction set of this CPU: AVX2
/// where the CPU has it (a cached flag), else the baseline. Both run the same source; Rust
/// never contracts `a * b + c` into an FMA, and vector sqrt and division are exactly rounded,
/// so the two give bit-identical sums.
fn accumulate_span(sums: &mut RowSums, mesh: &CupMesh, span: Span, t: &SampleTerms) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            #[allow(unsafe_code)]
            // SAFETY: the CPU supports AVX-512F (checked just above), the only requirement of
            // calling a function compiled with `target_feature(enable = "avx512f")`.
            unsafe {
                return accumulate_span_avx512(sums, mesh, span, t);
            }
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)]
            // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of
            // calling a function compiled with `target_feature(enable = "avx2")`.
            unsafe {
                return accumulate_span_avx2(sums, mesh, span, t);
            }
        }
    }
    accumulate_span_portable(sums, mesh, span, t)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn accumulate_span_avx512(sums: &mut RowSums, mesh: &CupMesh, span: Span, t: &SampleTerms) {
    accumulate_span_portable(sums, mesh, span, t)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn accumulate_span_avx2(sums: &mut RowSums, mesh: &CupMesh, span: Span, t: &SampleTerms) {
    accumulate_span_portable(sums, mesh, span, t)
}

/// One row's span of the kernel, on the paper's constant geometry or on an evolved surface.
#[inline(always)]
fn accumulate_span_portable(sums: &mut RowSums, mesh: &CupMesh, span: Span, t: &SampleTerms) {
    // One copy of the loop per case, so that neither test sits inside it.
    match (sums.depth.is_some(), t.path.is_some()) {
        (false, false) => span_kernel::<false, false>(sums, mesh, span, t),
        (false, true) => span_kernel::<false, true>(sums, mesh, span, t),
        (true, false) => span_kernel::<true, false>(sums, mesh, span, t),
        (true, true) => span_kernel::<true, true>(sums, mesh, span, t),
    }
}

/// One row's span of the kernel: pressure from Eq. 11 (less the element's depth on an evolved
/// surface), slip of the head surface (or the contact path's, `PATH`), and the sums.
#[inline(always)]
fn span_kernel<const EVOLVED: bool, const PATH: bool>(sums: &mut RowSums, mesh: &CupMesh, span: Span, t: &SampleTerms) {
    let row = span.row as usize;
    let cols = span.start as usize..span.end as usize;
    let (st, ct) = mesh.row_trig[row];
    let base = (row - sums.first) * sums.cols;
    let range = base + cols.start..base + cols.end;
    let (sin_phi, cos_phi) = (&mesh.col_sin[cols.clone()], &mesh.col_cos[cols]);
    let pd = &mut sums.pressure_distance[range.clone()];
    let pt = &mut sums.pressure_time[range.clone()];
    let ct_acc = &mut sums.contact_time[range.clone()];
    let dist = &mut sums.distance[range.clone()];
    let txx = &mut sums.tensor_xx[range.clone()];
    let txy = &mut sums.tensor_xy[range.clone()];
    let depth: &[f64] = match sums.depth {
        Some(d) if EVOLVED => &d[range.clone()],
        _ => &[],
    };
    let tyy = &mut sums.tensor_yy[range];
    let (n, w, b) = (&t.normal, &t.omega, &t.offset);
    // Per row and sample, every per-element quantity is linear in (cos phi, sin phi):
    // u . n = st (cp n.x + sp n.y) + ct n.z, and the slip components
    // v_theta = R_c omega . e_phi + b . e_theta, v_phi = b . e_phi - R_c omega . e_theta with
    // e_theta = (ct cp, ct sp, -st), e_phi = (-sp, cp, 0).
    let (un_c, un_s, un_0) = (st * n.x, st * n.y, ct * n.z);
    let (vt_c, vt_s, vt_0) = (t.cup * w.y + ct * b.x, ct * b.y - t.cup * w.x, -st * b.z);
    let (vp_c, vp_s, vp_0) = (b.y - t.cup * ct * w.x, -b.x - t.cup * ct * w.y, t.cup * st * w.z);
    for k in 0..sin_phi.len() {
        let (sp, cp) = (sin_phi[k], cos_phi[k]);
        // chord2 = |u - n|^2 = 2 (1 - u.n).
        let un = un_c * cp + un_s * sp + un_0;
        let chord2 = 2.0 * (1.0 - un);
        let compression = if EVOLVED {
            compression_series(t, chord2) - depth[k]
        } else {
            compression_series(t, chord2)
        };
        let inside = compression > 0.0;
        let pressure = if inside { t.stiffness * compression } else { 0.0 };
        let (ds, work_xx, work_xy, work_yy) = match t.path.filter(|_| PATH) {
            Some((speed, gx, gy)) => {
                // The contact centre's direction (e1, e2) turned into this element's
                // (e_theta, e_phi): rotation by -phi.
                let (dx, dy) = (cp * gx + sp * gy, cp * gy - sp * gx);
                let ds = if inside { speed * t.dt } else { 0.0 };
                let work = pressure * ds;
                (ds, work * dx * dx, work * dx * dy, work * dy * dy)
            }
            None => {
                let v_t = vt_c * cp + vt_s * sp + vt_0;
                let v_p = vp_c * cp + vp_s * sp + vp_0;
                let speed2 = v_t * v_t + v_p * v_p;
                // The square root and the reciprocal are independent, so the divider unit
                // overlaps them rather than waiting for one before the other.
                let speed = speed2.sqrt();
                let inverse = if speed2 > 0.0 { 1.0 / speed2 } else { 0.0 };
                let ds = if inside { speed * t.dt } else { 0.0 };
                // w d d^T with w = P ds and d = v/|v|: P ds v v^T / |v|^2.
                let scale = pressure * ds * inverse;
                (ds, scale * v_t * v_t, scale * v_t * v_p, scale * v_p * v_p)
            }
        };
        pd[k] += pressure * ds;
        pt[k] += pressure * t.dt;
        ct_acc[k] += if inside { t.dt } else { 0.0 };
        dist[k] += ds;
        txx[k] += work_xx;
        txy[k] += work_xy;
        tyy[k] += work_yy;
    }
}

/// Spring compression `S` (Eq. 11) at `chord2 = |u - n|^2`, without square root or division:
/// `S = e cos psi - R + sqrt(r^2 - e^2 sin^2 psi) = delta - e chord2/2 - r (1 - sqrt(1 - x))`
/// with `x = e^2 sin^2 psi / r^2`, and `1 - sqrt(1 - x)` by its Taylor series to `x^8`. The
/// validation keeps `e < 0.11 r`, so `x < 0.013` and the truncation is below
/// `r 0.013^9 < 1e-19 m`; the terms are exact differences of numbers of the order of delta, so
/// the absolute error is round-off of delta, as for the chord form of the contact law.
#[inline(always)]
fn compression_series(t: &SampleTerms, chord2: f64) -> f64 {
    let sin2 = chord2 * (1.0 - 0.25 * chord2);
    let x = t.ecc2_over_head2 * sin2;
    // 1 - sqrt(1 - x) = x/2 + x^2/8 + x^3/16 + 5x^4/128 + 7x^5/256 + 21x^6/1024 + 33x^7/2048 + 429x^8/32768,
    // evaluated by Estrin's scheme (pairs, then x^2 and x^4), whose chain of dependent
    // operations is a third of Horner's, for the same terms.
    let (x2, x4) = (x * x, x * x * (x * x));
    let low = (0.5 + 0.125 * x) + x2 * (0.0625 + 0.0390625 * x);
    let high = (0.02734375 + 0.0205078125 * x) + x2 * (0.01611328125 + 0.013092041015625 * x);
    let series = x * (low + x4 * high);
    t.delta - 0.5 * t.ecc * chord2 - t.head * series
}

/// Adds one sample to the batch (its patch spans found now) and its contact-path weight to
/// the path tensor.
pub fn accumulate(
    batch: &mut Batch,
    acc: &mut Accumulators,
    mesh: &CupMesh,
    cup: &CupFrame,
    law: &ContactLaw,
    sliding: SlidingModel,
    s: &ContactSample,
) {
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
    acc.path_tensor.add(s.normal_force * path_speed * s.weight, gx, gy);
    let ecc = law.clearance + delta;
    batch.terms.push(SampleTerms {
        normal: n,
        omega,
        offset: cup.to_cup(&s.velocity) - omega.cross(&x),
        path: match sliding {
            SlidingModel::Kinematic => None,
            SlidingModel::ContactPath => Some((path_speed, gx, gy)),
        },
        delta,
        ecc2_over_head2: (ecc / law.head_radius) * (ecc / law.head_radius),
        head: law.head_radius,
        cup: law.cup_radius,
        ecc,
        stiffness: law.stiffness,
        dt: s.weight,
    });
    if batch.bounds.is_empty() {
        batch.bounds.push(0);
    }
    let patch = Patch {
        normal: n,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    let spans = &mut batch.spans;
    mesh.patch_spans(&patch, |row, cols| {
        spans.push(Span {
            row: row as u32,
            start: cols.start as u32,
            end: cols.end as u32,
        })
    });
    batch.bounds.push(batch.spans.len());
}

/// Applies the batch's samples to the rows of `sums`, rows outer, samples in time order inner.
fn apply_rows(batch: &Batch, mesh: &CupMesh, sums: &mut RowSums, rows: std::ops::Range<usize>) {
    // Rows outer: a row's sums stay in cache while every sample of the batch is added.
    let mut cursors: [usize; BATCH_SAMPLES] = [0; BATCH_SAMPLES];
    for (k, cursor) in cursors.iter_mut().enumerate().take(batch.terms.len()) {
        let spans = &batch.spans[batch.bounds[k]..batch.bounds[k + 1]];
        *cursor = batch.bounds[k] + spans.partition_point(|s| (s.row as usize) < rows.start);
    }
    let n = batch.terms.len();
    for row in rows {
        for ((cursor, terms), end) in cursors[..n].iter_mut().zip(&batch.terms).zip(&batch.bounds[1..]) {
            while *cursor < *end && batch.spans[*cursor].row as usize == row {
                accumulate_span(sums, mesh, batch.spans[*cursor], terms);
                *cursor += 1;
            }
        }
    }
}

/// Applies the batch to the sums, on `threads` threads split by rows, and empties it.
pub fn flush(batch: &mut Batch, acc: &mut Accumulators, mesh: &CupMesh, threads: usize, depth: Option<&[f64]>) {
    let mut row_load = std::mem::take(&mut batch.row_load);
    if batch.is_empty() {
        return;
    }
    let first = batch.spans.iter().map(|s| s.row as usize).min().unwrap_or(0);
    let last = batch.spans.iter().map(|s| s.row as usize + 1).max().unwrap_or(0);
    if first < last {
        let mut sums = RowSums::all(acc, mesh.cols(), depth);
        if threads > 1 && last - first >= 8 {
            // Split where half of the batch's candidate elements lie on either side.
            let total: usize = batch.spans.iter().map(|s| (s.end - s.start) as usize).sum();
            row_load.clear();
            row_load.resize(last - first, 0);
            for s in &batch.spans {
                row_load[s.row as usize - first] += (s.end - s.start) as usize;
            }
            let mut running = 0;
            let mid = first
                + row_load
                    .iter()
                    .position(|c| {
                        running += c;
                        2 * running >= total
                    })
                    .unwrap_or(0)
                + 1;
            let (mut low, mut high) = sums.split_at_row(mid.min(last));
            let batch = &*batch;
            std::thread::scope(|scope| {
                scope.spawn(|| apply_rows(batch, mesh, &mut high, mid.min(last)..last));
                apply_rows(batch, mesh, &mut low, first..mid.min(last));
            });
        } else {
            apply_rows(batch, mesh, &mut sums, first..last);
        }
    }
    batch.clear();
    batch.row_load = row_load;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    /// The kernel picked for this CPU (AVX-512, AVX2 or the baseline) and the baseline give
    /// bit-identical sums, on a batch of walking-like samples.
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let p = Params {
            mesh_resolution: 90,
            ..Params::default()
        };
        let law = ContactLaw::from_params(&p);
        let cup = CupFrame::from_params(&p);
        let mesh = CupMesh::new(p.mesh_resolution, p.cup_radius(), p.cup_opening_angle);
        let mut batch = Batch::default();
        let mut acc = Accumulators::new(mesh.len());
        let mut rand = crate::testing::uniform(3);
        for k in 0..40 {
            let normal = (cup.pole * 2.0 + Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5)).normalize();
            let delta = 5e-6 + 2e-5 * rand();
            let s = ContactSample {
                time: k as f64 * 1e-4,
                weight: 1e-4,
                position: normal * (law.clearance + delta),
                velocity: Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5) * 1e-3,
                omega: Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5) * 4.0,
                penetration: delta,
                normal,
                normal_force: 1000.0,
                slip_velocity: Vector3::new(0.01, 0.0, 0.0),
                drive: Vector3::zeros(),
                force: Vector3::zeros(),
                friction_moment: Vector3::zeros(),
            };
            accumulate(&mut batch, &mut acc, &mesh, &cup, &law, SlidingModel::Kinematic, &s);
        }
        let mut baseline = acc.clone();
        {
            let mut sums = RowSums::all(&mut baseline, mesh.cols(), None);
            for k in 0..batch.terms.len() {
                for span in &batch.spans[batch.bounds[k]..batch.bounds[k + 1]] {
                    accumulate_span_portable(&mut sums, &mesh, *span, &batch.terms[k]);
                }
            }
        }
        flush(&mut batch, &mut acc, &mesh, 2, None);
        let bits = |a: &Accumulators| {
            [&a.pressure_distance, &a.contact_time, &a.tensor_xy]
                .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        };
        assert!(acc.pressure_distance.iter().any(|x| *x > 0.0));
        assert!(
            bits(&acc) == bits(&baseline),
            "the vector kernel differs from the baseline"
        );
    }

    /// The kernel's series form of Eq. 11 equals the contact law's chord form to round-off of
    /// delta, across the validated geometries.
    #[test]
    fn the_compression_series_is_the_contact_laws_compression() {
        for (head, clearance) in [(0.022, 20e-6), (0.028, 80e-6), (0.036, 200e-6), (0.022, 1.1e-3)] {
            let law = ContactLaw::from_params(&Params {
                head_diameter: head,
                radial_clearance: clearance,
                ..Params::default()
            });
            for delta in [1e-9, 1e-6, 2e-5, 3e-4] {
                let ecc = law.clearance + delta;
                let t = SampleTerms {
                    normal: Vector3::z(),
                    omega: Vector3::zeros(),
                    offset: Vector3::zeros(),
                    path: None,
                    delta,
                    ecc2_over_head2: (ecc / law.head_radius).powi(2),
                    head: law.head_radius,
                    cup: law.cup_radius,
                    ecc,
                    stiffness: law.stiffness,
                    dt: 1e-4,
                };
                let limit = 2.0 * law.one_minus_cos_half_angle(delta);
                for k in 0..=200 {
                    let chord2 = limit * k as f64 / 200.0;
                    let exact = law.compression_from_chord2(delta, chord2);
                    let series = compression_series(&t, chord2);
                    assert!(
                        (series - exact).abs() <= 8.0 * f64::EPSILON * delta,
                        "head {head}, c {clearance}, delta {delta}, chord2 {chord2}: {series} vs {exact}"
                    );
                }
            }
        }
    }
}
