//! A sample's constants of the kernel's per-element arithmetic (docs/model.md sections 2 and
//! 5): the compression of Eq. 11 as a truncated series scaled by `(K / Gamma) dt`, and the
//! contact path's slip.

use crate::contact::ContactLaw;

/// `1 - sqrt(1 - x) = sum_m c_m x^m`: `c_1..c_9` (the kernel sums at most eight terms; the
/// ninth bounds their remainder).
const SQRT_SERIES: [f64; 9] = [
    0.5,
    0.125,
    0.0625,
    0.0390625,
    0.02734375,
    0.0205078125,
    0.01611328125,
    0.013092041015625,
    0.0109100341796875,
];

/// A sample's constants of the per-element arithmetic. The compression's are scaled by the
/// sample's `(K / Gamma) dt`, so that the kernel's `compression` gives `P dt = (K / Gamma) dt S` at once.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElementTerms {
    /// `(K / Gamma) dt e`, Pa s.
    pub(crate) ecc: f64,
    /// `(K / Gamma) dt (delta - e) = -(K / Gamma) dt c`, Pa s.
    pub(crate) delta_minus_ecc: f64,
    /// `-(K / Gamma) dt R_h c_m (e / R_h)^(2m)` of Eq. 11's series in `sin^2 psi` (see the kernel's
    /// `compression`), Pa s.
    pub(crate) series: [f64; 8],
    /// The series' terms the sample needs (3, 4 or 8): see [`series_terms`].
    pub(crate) series_terms: usize,
    /// `(K / Gamma) dt`, Pa s/m.
    pub(crate) stiffness_dt: f64,
    /// Sample weight, s.
    pub(crate) dt: f64,
    /// Contact-path mode: the contact centre's slip speed `|v_c|` (m/s), its sliding distance
    /// `|v_c| dt` (m), and the direction `(g1, g2)` of the slip in (e1, e2), whose components
    /// in an element's (e_theta, e_phi) are `(cp g1 + sp g2, cp g2 - sp g1)`.
    pub(crate) path_speed: f64,
    pub(crate) path_ds: f64,
    pub(crate) path_g1: f64,
    pub(crate) path_g2: f64,
}

impl ElementTerms {
    /// All zero: the constants of no sample.
    pub(crate) const ZERO: ElementTerms = ElementTerms {
        ecc: 0.0,
        delta_minus_ecc: 0.0,
        series: [0.0; 8],
        series_terms: 3,
        stiffness_dt: 0.0,
        dt: 0.0,
        path_speed: 0.0,
        path_ds: 0.0,
        path_g1: 0.0,
        path_g2: 0.0,
    };

    /// The constants of a sample of penetration `delta` (m) and weight `dt` (s), whose patch
    /// edge lies at `edge_chord2 = |u - n|^2` (its `crate::surface::patch::Patch::chord2_limit`),
    /// with the contact centre's slip speed (m/s) and direction in (e1, e2) in contact-path
    /// mode.
    pub(crate) fn new(
        law: &ContactLaw,
        delta: f64,
        edge_chord2: f64,
        path: Option<(f64, f64, f64)>,
        dt: f64,
    ) -> ElementTerms {
        let ecc = law.clearance + delta;
        let x = (ecc / law.head_radius) * (ecc / law.head_radius);
        let (path_speed, path_g1, path_g2) = path.unwrap_or((0.0, 0.0, 0.0));
        let stiffness_dt = law.stiffness * dt;
        ElementTerms {
            ecc: stiffness_dt * ecc,
            delta_minus_ecc: stiffness_dt * delta - stiffness_dt * ecc,
            series: std::array::from_fn(|m| stiffness_dt * -law.head_radius * SQRT_SERIES[m] * x.powi(m as i32 + 1)),
            series_terms: series_terms(law, delta, x, edge_chord2),
            stiffness_dt,
            dt,
            path_speed,
            path_ds: path_speed * dt,
            path_g1,
            path_g2,
        }
    }
}

/// The terms of Eq. 11's series, `1 - sqrt(1 - x) = sum_m c_m x^m`, that a sample of
/// penetration `delta` (m), `(e / R_h)^2 = ecc2_over_head2` and patch edge at
/// `edge_chord2 = 2 (1 - cos psi_max)` needs: the fewest of 3, 4 and 8 whose remainder,
/// `R_h sum_{m>n} c_m x^m <= R_h c_{n+1} x^{n+1} / (1 - x)`, is at most `2^-54 delta` (a
/// quarter of the last unit of delta, against the several units of the sum's round-off)
/// everywhere in the patch, where `x = (e/R_h)^2 sin^2 psi` is below its value at the patch's
/// edge, `sin^2 psi_max = C (1 - C/4)` with `C = 2 (1 - cos psi_max)` (Eq. 10). Outside the
/// patch the truncation only raises `S`, by a remainder that grows as `sin^(2n+2) psi`,
/// while `S` falls below zero as `e (cos psi_max - cos psi)`, at least ten million times
/// faster at the validated geometries (`e < 0.11 R_h`): an element outside can come out
/// inside only within round-off of the edge. Eight terms leave at most
/// `R_h 0.013^9 < 1e-19 m` (see the kernel's `compression`).
fn series_terms(law: &ContactLaw, delta: f64, ecc2_over_head2: f64, edge_chord2: f64) -> usize {
    let edge_chord2 = edge_chord2.min(2.0);
    let x = ecc2_over_head2 * edge_chord2 * (1.0 - 0.25 * edge_chord2);
    let remainder = |n: usize| law.head_radius * SQRT_SERIES[n] * x.powi(n as i32 + 1) / (1.0 - x);
    [3, 4]
        .into_iter()
        .find(|&n| remainder(n) <= delta * 2f64.powi(-54))
        .unwrap_or(8)
}
