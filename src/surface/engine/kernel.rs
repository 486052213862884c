//! The surface kernel (docs/model.md section 5): a batch of wear samples applied to the sums of a
//! range of rows.
//!
//! Per row and sample, every per-element quantity is a linear form in the element's
//! `(cos phi, sin phi)` with constants of the row and the sample ([`RowTerms`]). The kernel
//! takes a row's elements a vector of lanes at a time (a "chunk" of [`Lanes::WIDTH`] columns,
//! aligned on the row) and, with the chunk's six sums held in registers, adds every sample of
//! the batch whose patch span covers the chunk, in time order; the sums are read and written
//! once per batch. The samples covering a chunk are the set bits of a mask that toggles where
//! a span starts or ends, so that finding them costs no unpredictable branch. Elements of a
//! chunk outside the patch add zeros (the compression is negative there), so the loop has no
//! per-element branch. An element's arithmetic depends only on its chunk (fixed by the mesh)
//! and its samples, so the sums are bit-identical for any batching and any split of the rows
//! between threads; the instruction sets agree to round-off.
//!
//! Cost (one walking cycle at rho = 360 and 1e-4 s, 5.8e8 element-samples, 97% of them inside
//! the patch): 30 vector operations per chunk and sample with AVX-512 where Eq. 11's series
//! takes three terms, 31 where it takes four (the `(K / Gamma) dt` of the pressure folded into
//! the compression's constants, the compression written in `cos psi` so that `sin^2 psi` is
//! one operation, the masks into the sums' additions), which a core with two 512-bit vector
//! ports retires in 15 cycles at best; such a core runs it in about 21 (BENCHMARKS.md, "What
//! bounds the CLI"), 2.6 cycles per element-sample.

use super::batch::{BatchPart, RowSums, SampleTerms, Span, BATCH_SAMPLES};
#[cfg(target_arch = "x86_64")]
use super::lanes::{Avx2, Avx512};
use super::lanes::{Lanes, Portable};
use super::terms::ElementTerms;
use crate::params::MAX_MESH_RESOLUTION;
use crate::surface::mesh::CupMesh;
use std::ops::Range;

/// The instruction sets the kernel is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InstructionSet {
    /// AVX-512F, eight lanes.
    Avx512,
    /// AVX2 and FMA, four lanes.
    Avx2,
    /// Whatever the target has, four lanes of plain arrays.
    Portable,
}

impl InstructionSet {
    /// The best instruction set of this CPU.
    pub(crate) fn detect() -> InstructionSet {
        [InstructionSet::Avx512, InstructionSet::Avx2]
            .into_iter()
            .find(|set| set.available())
            .unwrap_or(InstructionSet::Portable)
    }

    /// Whether this CPU runs it.
    pub(crate) fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            InstructionSet::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            InstructionSet::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
            }
            InstructionSet::Portable => true,
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// A sample's linear forms on one row, and the chunks its patch span covers there.
#[derive(Debug, Clone, Copy)]
struct RowTerms<'a> {
    /// `cos psi = u . n = a cos phi + b sin phi + c`: `(a, b, c)`, 1.
    cos_psi: [f64; 3],
    /// Head surface slip along e_theta, the same linear form, m/s.
    slip_theta: [f64; 3],
    /// Head surface slip along e_phi, m/s.
    slip_phi: [f64; 3],
    /// The sample's constants of the per-element arithmetic (a reference rather than an index
    /// into the batch, so that the kernel's loop finds them without an index computation or a
    /// bounds check).
    element: &'a ElementTerms,
    /// Chunks `first..end` of the row that the sample's span covers.
    first_chunk: u32,
    end_chunk: u32,
}

impl<'a> RowTerms<'a> {
    /// No sample: what the entries not yet filled hold.
    const NONE: RowTerms<'static> = RowTerms {
        cos_psi: [0.0; 3],
        slip_theta: [0.0; 3],
        slip_phi: [0.0; 3],
        element: &ElementTerms::ZERO,
        first_chunk: 0,
        end_chunk: 0,
    };

    /// The forms of sample `t` on a row at polar `(sin, cos)`, for its span `span`, in chunks
    /// of `width` columns.
    fn new(t: &'a SampleTerms, (st, ct): (f64, f64), span: Span, width: usize) -> RowTerms<'a> {
        let (n, w, b) = (&t.normal, &t.omega, &t.offset);
        // u = (st cp, st sp, ct), e_theta = (ct cp, ct sp, -st), e_phi = (-sp, cp, 0):
        // v_theta = R_c omega . e_phi + b . e_theta and
        // v_phi = b . e_phi - R_c omega . e_theta with b = x' - omega x x.
        RowTerms {
            cos_psi: [st * n.x, st * n.y, ct * n.z],
            slip_theta: [t.cup * w.y + ct * b.x, ct * b.y - t.cup * w.x, -st * b.z],
            slip_phi: [b.y - t.cup * ct * w.x, -b.x - t.cup * ct * w.y, t.cup * st * w.z],
            element: &t.element,
            first_chunk: span.start / width as u32,
            end_chunk: (span.end as usize).div_ceil(width) as u32,
        }
    }
}

/// Row entries per batch: at most two per sample (where a patch wraps past azimuth 0), one
/// bit each in a mask of `MASK_WORDS` words.
const MAX_ENTRIES: usize = 2 * BATCH_SAMPLES;
const MASK_WORDS: usize = MAX_ENTRIES.div_ceil(64);

/// A set of row entries, bit `i` of word `i / 64` for entry `i`.
type EntryMask = [u64; MASK_WORDS];

/// Chunks of the widest row (`2 rho` columns) at the narrowest lanes (four), and one more.
const MAX_CHUNKS: usize = 2 * MAX_MESH_RESOLUTION as usize / 4 + 2;

/// Applies the batch part's samples to the rows of its spans in `sums` (which hold them) with
/// the best instruction set.
pub(crate) fn apply_rows(batch: BatchPart, mesh: &CupMesh, sums: &mut RowSums) {
    apply_rows_as(InstructionSet::detect(), batch, mesh, sums)
}

/// [`apply_rows`] with the instruction set `set`, which this CPU must have.
pub(crate) fn apply_rows_as(set: InstructionSet, batch: BatchPart, mesh: &CupMesh, sums: &mut RowSums) {
    assert!(set.available(), "{set:?} is not available on this CPU");
    let rows = batch.rows();
    let batch = &batch;
    match set {
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX-512F (asserted above), the only requirement of a function
        // compiled with `target_feature(enable = "avx512f")`.
        InstructionSet::Avx512 => unsafe { apply_rows_avx512(batch, mesh, sums, rows) },
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX2 and FMA (asserted above).
        InstructionSet::Avx2 => unsafe { apply_rows_avx2(batch, mesh, sums, rows) },
        _ => apply_rows_with::<Portable>(batch, mesh, sums, rows),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn apply_rows_avx512(batch: &BatchPart, mesh: &CupMesh, sums: &mut RowSums, rows: Range<usize>) {
    apply_rows_with::<Avx512>(batch, mesh, sums, rows)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn apply_rows_avx2(batch: &BatchPart, mesh: &CupMesh, sums: &mut RowSums, rows: Range<usize>) {
    apply_rows_with::<Avx2>(batch, mesh, sums, rows)
}

/// Rows outer; on each row the constants of every sample with a span there, then the chunks.
#[inline(always)]
fn apply_rows_with<L: Lanes>(batch: &BatchPart, mesh: &CupMesh, sums: &mut RowSums, rows: Range<usize>) {
    let n = batch.terms.len();
    if n == 0 {
        return;
    }
    // Each sample's spans are in increasing row order: a cursor per sample walks them.
    let mut cursors = [0usize; BATCH_SAMPLES];
    for (k, cursor) in cursors.iter_mut().enumerate().take(n) {
        let spans = &batch.spans[batch.bounds[k]..batch.bounds[k + 1]];
        *cursor = batch.bounds[k] + spans.partition_point(|s| (s.row as usize) < rows.start);
    }
    let mut entries = [RowTerms::NONE; MAX_ENTRIES];
    // Bit i of `toggles[c - first]` flips where entry i's chunks start or end.
    let mut toggles = [[0u64; MASK_WORDS]; MAX_CHUNKS];
    let path = batch.terms[0].contact_path;
    debug_assert!(
        batch.terms.iter().all(|t| t.contact_path == path),
        "a batch mixes sliding models"
    );
    for row in rows {
        let mut count = 0;
        let (mut first_chunk, mut end_chunk) = (u32::MAX, 0);
        for ((cursor, terms), end) in cursors[..n].iter_mut().zip(batch.terms).zip(&batch.bounds[1..]) {
            let sample_start = count;
            while *cursor < *end && batch.spans[*cursor].row as usize == row {
                let entry = RowTerms::new(terms, mesh.row_trig[row], batch.spans[*cursor], L::WIDTH);
                first_chunk = first_chunk.min(entry.first_chunk);
                end_chunk = end_chunk.max(entry.end_chunk);
                match entries[sample_start..count].last_mut() {
                    // The sample's two spans (a patch wrapping past azimuth 0) share a chunk:
                    // one entry over both, so that no element gets the sample twice (the
                    // columns between the spans lie outside the patch and add zeros).
                    Some(previous)
                        if entry.first_chunk < previous.end_chunk && previous.first_chunk < entry.end_chunk =>
                    {
                        previous.first_chunk = previous.first_chunk.min(entry.first_chunk);
                        previous.end_chunk = previous.end_chunk.max(entry.end_chunk);
                    }
                    _ => {
                        entries[count] = entry;
                        count += 1;
                    }
                }
                *cursor += 1;
            }
        }
        if count == 0 {
            continue;
        }
        let toggles = &mut toggles[..=(end_chunk - first_chunk) as usize];
        toggles.fill([0; MASK_WORDS]);
        for (i, e) in entries[..count].iter().enumerate() {
            toggles[(e.first_chunk - first_chunk) as usize][i / 64] ^= 1 << (i % 64);
            toggles[(e.end_chunk - first_chunk) as usize][i / 64] ^= 1 << (i % 64);
        }
        let chunks = (first_chunk..end_chunk, &*toggles);
        // One copy of the loop per case, so that neither test sits inside it.
        match (sums.depth.is_some(), path) {
            (false, false) => row_kernel::<L, false, false>(sums, mesh, row, &entries, chunks),
            (false, true) => row_kernel::<L, false, true>(sums, mesh, row, &entries, chunks),
            (true, false) => row_kernel::<L, true, false>(sums, mesh, row, &entries, chunks),
            (true, true) => row_kernel::<L, true, true>(sums, mesh, row, &entries, chunks),
        }
    }
}

/// One row: for each chunk, its sums loaded once, every covering sample added, stored once.
/// Pressure from Eq. 11 (less the element's depth on an evolved surface, `EVOLVED`), slip of
/// the head surface or of the contact path (`PATH`); the orientation tensor's `yy` is left to
/// [`super::Accumulators::tensor`]. `entries` is the whole array, so that an entry's index
/// (below `64 MASK_WORDS`) needs no bounds check; the bits of `toggles` select filled ones.
#[inline(always)]
fn row_kernel<L: Lanes, const EVOLVED: bool, const PATH: bool>(
    sums: &mut RowSums,
    mesh: &CupMesh,
    row: usize,
    entries: &[RowTerms; MAX_ENTRIES],
    (chunks, toggles): (Range<u32>, &[EntryMask]),
) {
    let cols = mesh.cols();
    let base = (row - sums.first) * sums.cols;
    let depth = sums.depth.unwrap_or(&[]);
    let mut active: EntryMask = [0; MASK_WORDS];
    for (chunk, toggle) in chunks.zip(toggles) {
        for (a, t) in active.iter_mut().zip(toggle) {
            *a ^= t;
        }
        let j0 = chunk as usize * L::WIDTH;
        let j1 = (j0 + L::WIDTH).min(cols);
        let r = base + j0..base + j1;
        let (cp, sp) = (L::load(&mesh.col_cos[j0..j1]), L::load(&mesh.col_sin[j0..j1]));
        let depth = if EVOLVED {
            L::load(&depth[r.clone()])
        } else {
            L::splat(0.0)
        };
        let mut pd = L::load(&sums.pressure_distance[r.clone()]);
        let mut pt = L::load(&sums.pressure_time[r.clone()]);
        let mut time = L::load(&sums.contact_time[r.clone()]);
        let mut dist = L::load(&sums.distance[r.clone()]);
        let mut txx = L::load(&sums.tensor_xx[r.clone()]);
        let mut txy = L::load(&sums.tensor_xy[r.clone()]);
        for (word, &bits) in active.iter().enumerate() {
            let mut covering = bits;
            while covering != 0 {
                let e = &entries[64 * word + covering.trailing_zeros() as usize];
                covering &= covering - 1;
                let c = e.element;
                let linear = |[a, b, c]: [f64; 3]| L::splat(a).mul_add(cp, L::splat(b).mul_add(sp, L::splat(c)));
                // P dt = (K / Gamma) dt S, positive inside the patch.
                let pressure_dt = compression(c, linear(e.cos_psi));
                let pressure_dt = if EVOLVED {
                    depth.mul_add(L::splat(-c.stiffness_dt), pressure_dt)
                } else {
                    pressure_dt
                };
                let inside = pressure_dt.positive();
                // The sums P dt enters are masked where masked arithmetic costs nothing
                // (AVX-512), else P dt is zeroed outside the patch once: the same sums.
                let pressure_dt = if L::FREE_MASKS {
                    pressure_dt
                } else {
                    pressure_dt.or_zero(inside)
                };
                let add_p = |sum: L, term: L| {
                    if L::FREE_MASKS {
                        sum.add_where(term, inside)
                    } else {
                        sum.add(term)
                    }
                };
                let mul_add_p = |a: L, b: L, sum: L| {
                    if L::FREE_MASKS {
                        a.mul_add_where(b, sum, inside)
                    } else {
                        a.mul_add(b, sum)
                    }
                };
                pt = add_p(pt, pressure_dt);
                time = time.add_where(L::splat(c.dt), inside);
                if PATH {
                    let (g1, g2) = (L::splat(c.path_g1), L::splat(c.path_g2));
                    // The contact centre's direction (e1, e2) turned into this element's
                    // (e_theta, e_phi): rotation by -phi.
                    let dx = cp.mul_add(g1, sp.mul(g2));
                    let dy = cp.mul_add(g2, sp.mul(L::splat(-c.path_g1)));
                    // w = P ds = P dt |v_c|.
                    let work = pressure_dt.mul(L::splat(c.path_speed));
                    pd = add_p(pd, work);
                    dist = dist.add_where(L::splat(c.path_ds), inside);
                    let work_dx = work.mul(dx);
                    txx = mul_add_p(work_dx, dx, txx);
                    txy = mul_add_p(work_dx, dy, txy);
                } else {
                    let v_t = linear(e.slip_theta);
                    let v_p = linear(e.slip_phi);
                    // |v|^2 plus the smallest normal number, so that 1/|v| is finite where the
                    // slip is zero (the terms are then zero, or 1e-154 m/s of speed).
                    let speed2 = v_t.mul_add(v_t, v_p.mul_add(v_p, L::splat(f64::MIN_POSITIVE)));
                    let inverse_speed = speed2.recip_sqrt();
                    let speed = speed2.mul(inverse_speed);
                    // w = P ds = P dt |v|.
                    pd = mul_add_p(pressure_dt, speed, pd);
                    dist = speed.mul_add_where(L::splat(c.dt), dist, inside);
                    // w d d^T with d = v/|v|: P dt v v^T / |v|.
                    let scale_vt = pressure_dt.mul(inverse_speed).mul(v_t);
                    txx = mul_add_p(scale_vt, v_t, txx);
                    txy = mul_add_p(scale_vt, v_p, txy);
                }
            }
        }
        pd.store(&mut sums.pressure_distance[r.clone()]);
        pt.store(&mut sums.pressure_time[r.clone()]);
        time.store(&mut sums.contact_time[r.clone()]);
        dist.store(&mut sums.distance[r.clone()]);
        txx.store(&mut sums.tensor_xx[r.clone()]);
        txy.store(&mut sums.tensor_xy[r]);
    }
}

/// `P dt = (K / Gamma) dt S` (Pa s) of the spring compression `S` (Eq. 11) at
/// `cos_psi = u . n`, without square root or division, the constants scaled by
/// `(K / Gamma) dt` (see [`ElementTerms`]):
/// `S = e cos psi - R + sqrt(r^2 - e^2 sin^2 psi) = (e cos psi - c) - r (1 - sqrt(1 - x))`
/// with `x = (e/r)^2 z`, `z = sin^2 psi = 1 - cos^2 psi`, and `1 - sqrt(1 - x)` by its Taylor
/// series (`SQRT_SERIES`, the powers of `(e/r)^2` folded into the constants) in Horner's form
/// in `z`, to `x^3` or `x^4` where that truncates below `2^-54 delta` in the patch (see
/// [`series_terms`]), else to `x^8`: the validation keeps `e < 0.11 r`, so `x < 0.013` and the
/// truncation is below `r 0.013^9 < 1e-19 m`. `e cos psi - c` is one fused operation, exact
/// but for one rounding of the result; the error is then that of `cos psi` times `e`, as the
/// error of the chord `|u - n|^2 = 2 (1 - cos psi)` was, and the series' terms are below
/// `e^2 / (2 r)` (times `(K / Gamma) dt`).
#[inline(always)]
fn compression<L: Lanes>(c: &ElementTerms, cos_psi: L) -> L {
    let z = cos_psi.neg_mul_add(cos_psi, L::splat(1.0));
    let horner = |terms: &[f64]| {
        let (last, rest) = terms.split_last().unwrap_or((&0.0, &[]));
        rest.iter()
            .rev()
            .fold(L::splat(*last), |p, t| p.mul_add(z, L::splat(*t)))
    };
    // -r (1 - sqrt(1 - x)) = z sum_m (-r c_m (e/r)^(2m)) z^(m-1).
    let series = match c.series_terms {
        3 => horner(&c.series[..3]),
        4 => horner(&c.series[..4]),
        _ => horner(&c.series),
    };
    z.mul_add(series, L::splat(c.ecc).mul_add(cos_psi, L::splat(c.delta_minus_ecc)))
}

#[cfg(test)]
mod tests {
    use super::super::batch::BatchSpans;
    use super::*;
    use crate::contact::ContactLaw;
    use crate::params::{Params, SlidingModel};
    use crate::surface::accumulate::{accumulate, Accumulators, Batch};
    use crate::surface::{ContactSample, CupFrame};
    use nalgebra::Vector3;

    /// A batch of walking-like samples on a mesh of resolution 90 (a row of 180 columns: a
    /// partial last chunk of every width).
    fn batch() -> (CupMesh, Batch, BatchSpans, Accumulators) {
        let p = Params {
            mesh_resolution: 90,
            ..Params::default()
        };
        let law = ContactLaw::from_params(&p);
        let cup = CupFrame::from_params(&p);
        let mesh = CupMesh::new(p.mesh_resolution, p.cup_radius(), p.cup_opening_angle);
        let mut batch = Batch::for_mesh(&mesh);
        let acc = Accumulators::new(mesh.len());
        let mut rand = crate::testing::uniform(3);
        for k in 0..BATCH_SAMPLES {
            let normal = (cup.pole * 2.0 + Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5)).normalize();
            // Penetrations whose patches need each length of Eq. 11's series: 3 terms at 1 nm
            // and up to about 20 um, 4 at 60 um, 8 at 300 um.
            let delta = match k % 5 {
                0 => 1e-9,
                1 => 3e-4,
                2 => 6e-5,
                _ => 5e-6 + 2e-5 * rand(),
            };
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
            accumulate(&mut batch, &cup, &law, SlidingModel::Kinematic, &s);
        }
        assert!(
            [3, 4, 8]
                .iter()
                .all(|n| batch.terms.iter().any(|t| t.element.series_terms == *n)),
            "the batch has every length of the series"
        );
        let mut spans = BatchSpans::default();
        spans.find(&batch.terms, &mesh, 0..mesh.rows());
        (mesh, batch, spans, acc)
    }

    /// Every instruction set of this CPU gives the portable lanes' sums to round-off.
    #[test]
    fn every_instruction_set_gives_the_same_sums() {
        let (mesh, batch, spans, acc) = batch();
        let run = |set: InstructionSet| {
            let mut acc = acc.clone();
            let part = spans.part(&batch.terms);
            apply_rows_as(
                set,
                part,
                &mesh,
                &mut crate::surface::accumulate::row_sums(&mut acc, mesh.cols(), None),
            );
            acc
        };
        let portable = run(InstructionSet::Portable);
        assert!(portable.pressure_distance.iter().any(|x| *x > 0.0));
        for set in [InstructionSet::Avx512, InstructionSet::Avx2] {
            if !set.available() {
                continue;
            }
            let got = run(set);
            for (name, a, b) in [
                ("P ds", &got.pressure_distance, &portable.pressure_distance),
                ("P dt", &got.pressure_time, &portable.pressure_time),
                ("dt", &got.contact_time, &portable.contact_time),
                ("ds", &got.distance, &portable.distance),
                ("T_xx", &got.tensor_xx, &portable.tensor_xx),
                ("T_xy", &got.tensor_xy, &portable.tensor_xy),
            ] {
                let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let worst = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(worst <= 1e-13 * scale, "{set:?}, {name}: {worst:e} of {scale:e}");
            }
        }
    }

    /// The kernel's series form of Eq. 11 equals the contact law's chord form to round-off of
    /// the eccentricity, across the validated geometries, with the series length each sample
    /// chooses: `P dt` is `(K / Gamma) dt S` to a few units of `(K / Gamma) dt e` in the last
    /// place, the error that `cos psi`'s own rounding brings anyway.
    #[test]
    fn the_compression_series_is_the_contact_laws_compression() {
        let mut lengths = Vec::new();
        for (head, clearance) in [(0.022, 20e-6), (0.028, 80e-6), (0.036, 200e-6), (0.022, 1.1e-3)] {
            let law = ContactLaw::from_params(&Params {
                head_diameter: head,
                radial_clearance: clearance,
                ..Params::default()
            });
            for delta in [1e-9, 1e-6, 2e-5, 6e-5, 3e-4] {
                let limit = 2.0 * law.one_minus_cos_half_angle(delta);
                let terms = ElementTerms::new(&law, delta, limit, None, 1e-4);
                lengths.push(terms.series_terms);
                let scale = law.stiffness * 1e-4;
                let ecc = law.clearance + delta;
                for k in 0..=200 {
                    let cos_psi = 1.0 - 0.5 * limit * k as f64 / 200.0;
                    let chord2 = 2.0 * (1.0 - cos_psi);
                    let exact = law.compression_from_chord2(delta, chord2) * scale;
                    let Portable(series) = compression(&terms, Portable::splat(cos_psi));
                    assert!(
                        (series[0] - exact).abs() <= 4.0 * f64::EPSILON * ecc * scale,
                        "head {head}, c {clearance}, delta {delta}, chord2 {chord2}: {} vs {exact}",
                        series[0]
                    );
                }
            }
        }
        for n in [3, 4, 8] {
            assert!(lengths.contains(&n), "no case of {n} terms: {lengths:?}");
        }
    }
}
