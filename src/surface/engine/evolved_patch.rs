//! The patch sums of the evolved surface's elastic foundation (docs/multiyear.md), in vector
//! lanes: for the head centre `x`, each element of direction `u` in the spherical patch is
//! compressed by `s = x.u + sqrt(R_h^2 - |x|^2 + (x.u)^2) - R_c - depth` (Eq. 11 for a
//! sphere, less the element's depth), and the sums `sum A s u` and `sum A u u^T` over the
//! elements with `s > 0` give the force and the stiffness of
//! [`crate::surface::evolved::surface_contact`]. The quasi-static placement of a multi-year
//! run takes about three of these per wear sample, over up to the whole mesh once the surface
//! has conformed, so they are most of that run's time (BENCHMARKS.md, "The grid chosen from
//! `accuracy`").
//!
//! On a row at polar `(sin t, cos t)` the direction is `u = (st cp, st sp, ct)` with the
//! column's `(sp, cp)`, so every sum is a row constant times a column sum: the lanes run
//! along the columns and sum `s`, `s cp`, `s sp` and the masked `1, cp, sp, cp^2, cp sp, sp^2`;
//! each row then adds its sums, times its area and trigonometry, to the totals.

use super::kernel::InstructionSet;
#[cfg(target_arch = "x86_64")]
use super::lanes::{Avx2, Avx512};
use super::lanes::{Lanes, Portable};
use crate::params::MAX_MESH_RESOLUTION;
use crate::surface::mesh::CupMesh;
use crate::surface::patch::Patch;
use nalgebra::Vector3;

/// The sums over the patch's elements in contact (`s > 0`), cup frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PatchSums {
    /// `sum_j A_j s_j u_j`, m^3.
    pub(crate) compression: [f64; 3],
    /// `sum_j A_j u_j u_j^T` as `xx, xy, xz, yy, yz, zz`, m^2.
    pub(crate) area_tensor: [f64; 6],
    /// The largest compression `s_j`, m (0 where none is in contact).
    pub(crate) largest: f64,
}

/// Where the head is and what it reaches: the centre and the sphere constants of `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HeadPlacement {
    /// Head centre in the cup frame, m.
    pub(crate) centre: Vector3<f64>,
    /// `R_h^2 - |x|^2`, m^2.
    pub(crate) reach2: f64,
    /// Cup radius `R_c`, m.
    pub(crate) cup_radius: f64,
}

/// The sums of `patch` for the head at `head` on the surface of `depth` (m per element), with
/// the best instruction set of this CPU.
pub(crate) fn patch_sums(mesh: &CupMesh, patch: &Patch, head: &HeadPlacement, depth: &[f64]) -> PatchSums {
    patch_sums_as(InstructionSet::detect(), mesh, patch, head, depth)
}

/// [`patch_sums`] with the instruction set `set`, which this CPU must have.
pub(crate) fn patch_sums_as(
    set: InstructionSet,
    mesh: &CupMesh,
    patch: &Patch,
    head: &HeadPlacement,
    depth: &[f64],
) -> PatchSums {
    assert!(set.available(), "{set:?} is not available on this CPU");
    assert_eq!(depth.len(), mesh.len(), "one depth per element");
    match set {
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX-512F (asserted above), the only requirement of a function
        // compiled with `target_feature(enable = "avx512f")`.
        InstructionSet::Avx512 => unsafe { sums_avx512(mesh, patch, head, depth) },
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX2 and FMA (asserted above).
        InstructionSet::Avx2 => unsafe { sums_avx2(mesh, patch, head, depth) },
        _ => sums_with::<Portable>(mesh, patch, head, depth),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn sums_avx512(mesh: &CupMesh, patch: &Patch, head: &HeadPlacement, depth: &[f64]) -> PatchSums {
    sums_with::<Avx512>(mesh, patch, head, depth)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn sums_avx2(mesh: &CupMesh, patch: &Patch, head: &HeadPlacement, depth: &[f64]) -> PatchSums {
    sums_with::<Avx2>(mesh, patch, head, depth)
}

/// Depth of the lanes past a span's end, m: far more than any compression, so that they are
/// never in contact.
const OUTSIDE_DEPTH: f64 = 1.0;

/// Spans of a patch: at most two per row (where it wraps past azimuth 0), on at most
/// `rho + 1` rows (a cup opening of up to pi in steps of pi/rho, and a partial row).
const MAX_SPANS: usize = 2 * (MAX_MESH_RESOLUTION as usize + 1);

/// One row's column sums over its spans.
#[derive(Clone, Copy)]
struct RowSums<L: Lanes> {
    s: L,
    s_cos: L,
    s_sin: L,
    count: L,
    cos: L,
    sin: L,
    cos_cos: L,
    cos_sin: L,
    sin_sin: L,
    largest: L,
}

impl<L: Lanes> RowSums<L> {
    #[inline(always)]
    fn zero() -> RowSums<L> {
        let z = L::splat(0.0);
        RowSums {
            s: z,
            s_cos: z,
            s_sin: z,
            count: z,
            cos: z,
            sin: z,
            cos_cos: z,
            cos_sin: z,
            sin_sin: z,
            largest: z,
        }
    }

    /// Adds the lanes of columns with cosines `cp`, sines `sp` and depths `d`, the row's
    /// `x.u = ax cp + ay sp + az`.
    #[inline(always)]
    fn add(&mut self, (ax, ay, az): (L, L, L), (reach2, minus_cup): (L, L), (cp, sp, d): (L, L, L)) {
        let one = L::splat(1.0);
        let xu = ax.mul_add(cp, ay.mul_add(sp, az));
        let reach = xu.mul_add(xu, reach2).sqrt();
        let s = one.neg_mul_add(d, xu.add(reach).add(minus_cup));
        let touching = s.positive();
        let pressed = s.or_zero(touching);
        self.s = self.s.add(pressed);
        self.s_cos = pressed.mul_add(cp, self.s_cos);
        self.s_sin = pressed.mul_add(sp, self.s_sin);
        self.count = self.count.add_where(one, touching);
        self.cos = self.cos.add_where(cp, touching);
        self.sin = self.sin.add_where(sp, touching);
        self.cos_cos = cp.mul_add_where(cp, self.cos_cos, touching);
        self.cos_sin = cp.mul_add_where(sp, self.cos_sin, touching);
        self.sin_sin = sp.mul_add_where(sp, self.sin_sin, touching);
        self.largest = s.max(self.largest);
    }
}

/// The totals in lanes: the nine sums of [`PatchSums`] and the largest compression.
#[derive(Clone, Copy)]
struct Totals<L: Lanes> {
    compression: [L; 3],
    area_tensor: [L; 6],
    largest: L,
}

/// The sum of the lanes of `v`.
#[inline(always)]
fn lane_sum<L: Lanes>(v: L) -> f64 {
    let mut out = [0.0; 8];
    v.store(&mut out[..L::WIDTH]);
    out[..L::WIDTH].iter().sum()
}

#[inline(always)]
fn sums_with<L: Lanes>(mesh: &CupMesh, patch: &Patch, head: &HeadPlacement, depth: &[f64]) -> PatchSums {
    let zero = L::splat(0.0);
    let mut totals = Totals {
        compression: [zero; 3],
        area_tensor: [zero; 6],
        largest: zero,
    };
    let x = head.centre;
    let constants = (L::splat(head.reach2), L::splat(-head.cup_radius));
    let cols = mesh.cols();
    let width = L::WIDTH;
    // The spans first: a closure does not take its function's target features, so the lanes
    // stay in this function's own loop.
    let mut spans = [(0u32, 0u32, 0u32); MAX_SPANS];
    let mut count = 0;
    mesh.patch_spans(patch, |row, span| {
        spans[count] = (row as u32, span.start as u32, span.end as u32);
        count += 1;
    });
    for &(row, start, end) in &spans[..count] {
        let (row, span) = (row as usize, start as usize..end as usize);
        let (st, ct) = mesh.row_trig[row];
        let forms = (L::splat(x.x * st), L::splat(x.y * st), L::splat(x.z * ct));
        let depth_row = &depth[row * cols..(row + 1) * cols];
        let mut sums = RowSums::<L>::zero();
        let mut col = span.start;
        while col + width <= span.end {
            let r = col..col + width;
            let lanes = (
                L::load(&mesh.col_cos[r.clone()]),
                L::load(&mesh.col_sin[r.clone()]),
                L::load(&depth_row[r]),
            );
            sums.add(forms, constants, lanes);
            col += width;
        }
        if col < span.end {
            // The last lanes: missing columns at azimuth 0 and outside the head's reach.
            let n = span.end - col;
            let mut d = [OUTSIDE_DEPTH; 8];
            d[..n].copy_from_slice(&depth_row[col..span.end]);
            let lanes = (
                L::load(&mesh.col_cos[col..span.end]),
                L::load(&mesh.col_sin[col..span.end]),
                L::load(&d[..width]),
            );
            sums.add(forms, constants, lanes);
        }
        let area = mesh.row_area[row];
        let (a_st, a_ct) = (L::splat(area * st), L::splat(area * ct));
        let [fx, fy, fz] = &mut totals.compression;
        *fx = sums.s_cos.mul_add(a_st, *fx);
        *fy = sums.s_sin.mul_add(a_st, *fy);
        *fz = sums.s.mul_add(a_ct, *fz);
        let (a_ss, a_sc, a_cc) = (
            L::splat(area * st * st),
            L::splat(area * st * ct),
            L::splat(area * ct * ct),
        );
        let [kxx, kxy, kxz, kyy, kyz, kzz] = &mut totals.area_tensor;
        *kxx = sums.cos_cos.mul_add(a_ss, *kxx);
        *kxy = sums.cos_sin.mul_add(a_ss, *kxy);
        *kxz = sums.cos.mul_add(a_sc, *kxz);
        *kyy = sums.sin_sin.mul_add(a_ss, *kyy);
        *kyz = sums.sin.mul_add(a_sc, *kyz);
        *kzz = sums.count.mul_add(a_cc, *kzz);
        totals.largest = sums.largest.max(totals.largest);
    }
    let mut largest = [0.0; 8];
    totals.largest.store(&mut largest[..width]);
    PatchSums {
        compression: totals.compression.map(lane_sum),
        area_tensor: totals.area_tensor.map(lane_sum),
        largest: largest[..width].iter().copied().fold(0.0, f64::max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactLaw;
    use crate::params::Params;

    /// The sums element by element over the whole mesh, in scalars: the reference.
    fn brute_force(mesh: &CupMesh, head: &HeadPlacement, depth: &[f64]) -> PatchSums {
        let mut out = PatchSums::default();
        let x = head.centre;
        for row in 0..mesh.rows() {
            let (st, ct) = mesh.row_trig[row];
            for col in 0..mesh.cols() {
                let (sp, cp) = mesh.col_trig[col];
                let u = Vector3::new(st * cp, st * sp, ct);
                let xu = x.dot(&u);
                let s = xu + (head.reach2 + xu * xu).sqrt() - head.cup_radius - depth[row * mesh.cols() + col];
                if s > 0.0 {
                    let a = mesh.row_area[row];
                    for (k, ui) in u.iter().enumerate() {
                        out.compression[k] += a * s * ui;
                    }
                    let t = [u.x * u.x, u.x * u.y, u.x * u.z, u.y * u.y, u.y * u.z, u.z * u.z];
                    for (k, tk) in t.iter().enumerate() {
                        out.area_tensor[k] += a * tk;
                    }
                    out.largest = out.largest.max(s);
                }
            }
        }
        out
    }

    /// A worn pocket on a rho 90 mesh, the head pressed into it along directions about the
    /// pole and through azimuth 0 (where the patch wraps), at loads from light to deep.
    fn cases() -> Vec<(CupMesh, HeadPlacement, Patch, Vec<f64>)> {
        let p = Params::default();
        let law = ContactLaw::from_params(&p);
        let mut out = Vec::new();
        for rho in [90, 37] {
            let mesh = CupMesh::new(rho, law.cup_radius, p.cup_opening_angle);
            let pocket = Vector3::new(0.3, -0.1, 1.0).normalize();
            let depth: Vec<f64> = (0..mesh.len())
                .map(|j| {
                    let (row, col) = (j / mesh.cols(), j % mesh.cols());
                    let (st, ct) = mesh.row_trig[row];
                    let (sp, cp) = mesh.col_trig[col];
                    let cos_psi = Vector3::new(st * cp, st * sp, ct).dot(&pocket);
                    40e-6 * (4.0 * cos_psi - 3.0).max(0.0) + 1e-7 * (j % 7) as f64
                })
                .collect();
            for (direction, delta) in [
                (pocket, 45e-6),
                (pocket, 60e-6),
                (Vector3::new(1.0, 0.02, 0.4).normalize(), 20e-6),
                (Vector3::new(0.0, 0.0, 1.0), 90e-6),
            ] {
                let e = law.clearance + delta;
                let centre = direction * e;
                let head = HeadPlacement {
                    centre,
                    reach2: law.head_radius * law.head_radius - e * e,
                    cup_radius: law.cup_radius,
                };
                let patch = Patch {
                    normal: direction,
                    half_angle: law.half_angle(delta),
                    chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
                };
                out.push((mesh.clone(), head, patch, depth.clone()));
            }
        }
        out
    }

    /// Every instruction set of this CPU gives the scalar sums over the whole mesh to
    /// round-off: the patch holds every element in contact, the lanes past a span's end
    /// add nothing, and the row constants factor out.
    #[test]
    fn every_instruction_set_gives_the_element_by_element_sums() {
        for (mesh, head, patch, depth) in cases() {
            let expected = brute_force(&mesh, &head, &depth);
            assert!(expected.largest > 0.0, "the case is in contact");
            for set in [InstructionSet::Portable, InstructionSet::Avx2, InstructionSet::Avx512] {
                if !set.available() {
                    continue;
                }
                let got = patch_sums_as(set, &mesh, &patch, &head, &depth);
                let scale_f = expected.compression.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let scale_k = expected.area_tensor.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (a, b) in got.compression.iter().zip(expected.compression) {
                    assert!((a - b).abs() <= 1e-11 * scale_f, "{set:?}: {a:e} against {b:e}");
                }
                for (a, b) in got.area_tensor.iter().zip(expected.area_tensor) {
                    assert!((a - b).abs() <= 1e-13 * scale_k, "{set:?}: {a:e} against {b:e}");
                }
                assert!((got.largest - expected.largest).abs() <= 1e-11 * expected.largest);
            }
        }
    }
}
