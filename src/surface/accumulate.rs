//! Per-element accumulators over a run (MODEL.md section 5): `sum P ds`, `sum P dt`, the
//! contact time `sum dt`, `sum ds` and the orientation tensor, updated at each wear sample
//! over the elements of the patch only. The kernel runs over contiguous column spans of a
//! row without branches (elements of the span outside the patch add zeros), so that it
//! vectorises; nothing is allocated per sample.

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
    /// Orientation tensor component `sum P ds dx^2` per element, in (e1, e2), N/m.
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

    /// The orientation tensor of element `j`, in (e1, e2).
    pub fn tensor(&self, j: usize) -> OrientationTensor {
        OrientationTensor {
            xx: self.tensor_xx[j],
            xy: self.tensor_xy[j],
            yy: self.tensor_yy[j],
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
struct SampleTerms {
    normal: Vector3<f64>,
    /// Head angular velocity, rad/s.
    omega: Vector3<f64>,
    /// `x' - omega x x`: the head surface velocity at `R_c u` is `R_c omega x u + offset`, m/s.
    offset: Vector3<f64>,
    /// Contact-path mode: the contact centre's slip speed (m/s) and unit direction in (e1, e2).
    path: Option<(f64, f64, f64)>,
    /// `delta (2 R_h - delta)`, m^2 (numerator of S at psi = 0).
    numerator0: f64,
    /// `R_c e`, m^2.
    radius_ecc: f64,
    /// `R_h^2`, `e^2`, `R_c`, `e`.
    head2: f64,
    ecc2: f64,
    cup: f64,
    ecc: f64,
    stiffness: f64,
    dt: f64,
}

/// One row's span of the kernel, compiled for the best instruction set of this CPU: AVX2
/// where the CPU has it (checked once per call, a cached flag), else the baseline. Both run
/// the same source; Rust never contracts `a * b + c` into an FMA, and vector sqrt and division
/// are exactly rounded, so the two give bit-identical sums.
fn accumulate_span(acc: &mut Accumulators, mesh: &CupMesh, row: usize, cols: std::ops::Range<usize>, t: &SampleTerms) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)]
            // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of
            // calling a function compiled with `target_feature(enable = "avx2")`.
            unsafe {
                return accumulate_span_avx2(acc, mesh, row, cols, t);
            }
        }
    }
    accumulate_span_portable(acc, mesh, row, cols, t)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn accumulate_span_avx2(
    acc: &mut Accumulators,
    mesh: &CupMesh,
    row: usize,
    cols: std::ops::Range<usize>,
    t: &SampleTerms,
) {
    accumulate_span_portable(acc, mesh, row, cols, t)
}

/// One row's span `cols` of the kernel: pressure from Eq. 11 in its chord form, slip of the
/// head surface, and the sums.
#[inline(always)]
fn accumulate_span_portable(
    acc: &mut Accumulators,
    mesh: &CupMesh,
    row: usize,
    cols: std::ops::Range<usize>,
    t: &SampleTerms,
) {
    let (st, ct) = mesh.row_trig[row];
    let base = row * mesh.cols();
    let range = base + cols.start..base + cols.end;
    let (sin_phi, cos_phi) = (&mesh.col_sin[cols.clone()], &mesh.col_cos[cols]);
    let pd = &mut acc.pressure_distance[range.clone()];
    let pt = &mut acc.pressure_time[range.clone()];
    let ct_acc = &mut acc.contact_time[range.clone()];
    let dist = &mut acc.distance[range.clone()];
    let txx = &mut acc.tensor_xx[range.clone()];
    let txy = &mut acc.tensor_xy[range.clone()];
    let tyy = &mut acc.tensor_yy[range];
    let (n, w, b) = (&t.normal, &t.omega, &t.offset);
    for k in 0..sin_phi.len() {
        let (sp, cp) = (sin_phi[k], cos_phi[k]);
        // Unit direction u = (st cp, st sp, ct); chord2 = |u - n|^2 = 2 (1 - u.n).
        let un = st * (cp * n.x + sp * n.y) + ct * n.z;
        let chord2 = 2.0 * (1.0 - un);
        let numerator = t.numerator0 - t.radius_ecc * chord2;
        let sin2 = chord2 * (1.0 - 0.25 * chord2);
        let cos_psi = 1.0 - 0.5 * chord2;
        let denominator = (t.head2 - t.ecc2 * sin2).max(0.0).sqrt() + t.cup - t.ecc * cos_psi;
        let inside = numerator > 0.0;
        let pressure = if inside {
            t.stiffness * numerator / denominator
        } else {
            0.0
        };
        let (speed, gx, gy) = match t.path {
            Some(path) => path,
            None => {
                // (omega x u) . e_theta = omega . e_phi; (omega x u) . e_phi = -omega . e_theta.
                let w_t = ct * (cp * w.x + sp * w.y) - st * w.z;
                let w_p = cp * w.y - sp * w.x;
                let b_t = ct * (cp * b.x + sp * b.y) - st * b.z;
                let b_p = cp * b.y - sp * b.x;
                let v_t = t.cup * w_p + b_t;
                let v_p = b_p - t.cup * w_t;
                let speed = (v_t * v_t + v_p * v_p).sqrt();
                let inv = if speed > 0.0 { 1.0 / speed } else { 0.0 };
                (speed, (cp * v_t - sp * v_p) * inv, (sp * v_t + cp * v_p) * inv)
            }
        };
        let ds = if inside { speed * t.dt } else { 0.0 };
        let work = pressure * ds;
        pd[k] += work;
        pt[k] += pressure * t.dt;
        ct_acc[k] += if inside { t.dt } else { 0.0 };
        dist[k] += ds;
        txx[k] += work * gx * gx;
        txy[k] += work * gx * gy;
        tyy[k] += work * gy * gy;
    }
}

/// Adds one sample to the accumulators: the elements of its patch, and the contact path.
pub fn accumulate(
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
    let terms = SampleTerms {
        normal: n,
        omega,
        offset: cup.to_cup(&s.velocity) - omega.cross(&x),
        path: match sliding {
            SlidingModel::Kinematic => None,
            SlidingModel::ContactPath => Some((path_speed, gx, gy)),
        },
        numerator0: delta * (2.0 * law.head_radius - delta),
        radius_ecc: law.cup_radius * ecc,
        head2: law.head_radius * law.head_radius,
        ecc2: ecc * ecc,
        cup: law.cup_radius,
        ecc,
        stiffness: law.stiffness,
        dt: s.weight,
    };
    let patch = Patch {
        normal: n,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    mesh.patch_spans(&patch, |row, cols| accumulate_span(acc, mesh, row, cols, &terms));
}
