//! The largest value of a damage field on the cup surface, located between the element centres
//! (docs/accuracy.md, "Maxima between the element centres").
//!
//! Some fields are sums over the samples whose patch holds a point: the sliding distance
//! `sum |v| dt` and Eq. 33's wear `k(CS, p_mean) sum P ds` (docs/model.md section 5). Such a
//! field is smooth inside the region that every sample's patch holds, and falls steeply or
//! jumps across that region's edge, where a point leaves the patch for part of the cycle: its
//! largest value lies on the edge wherever the field rises towards it. The largest element
//! value then falls short of it by up to the field's gradient times an element, and by how
//! much depends on where the nearest centre happens to fall: first order in the element size,
//! and erratic.
//!
//! Every sample's patch, pressure and slip are closed forms of the position on the cup, so such
//! a field can be evaluated at any point from the run's samples (`SurfaceField`). From the
//! largest elements, the search walks up the field's gradient to the region's edge (bisection
//! on "inside every sample's patch") and along the edge to its highest point (a scan, then
//! golden-section steps, the region moving on while that point lies at its end), and evaluates
//! the field there. What is left is the samples' own discretisation, of second order in the
//! sample interval.
//!
//! A patch is a cap, `u . n > cos psi_max` (Eq. 10), so on the search region's plane,
//! `p = (u + h (s up + t along)) / N` with `N = sqrt(1 + h^2 (s^2 + t^2))`, being inside is the
//! linear test `c0 + s c1 + t c2 > cos psi_max N`; the cup's opening is one more.

use super::engine::batch::SampleTerms;
use super::mesh::CupMesh;
use nalgebra::Vector3;

/// Most samples a model keeps for the search ([`PeakSample`]s of 128 bytes, 134 MB in all: some
/// 370 cycles of walking at the default accuracy's 3.9e-4 s); a longer run's surface maxima are
/// the largest elements', and its summary says so ([`RECORD_FULL`]).
pub const MAX_RECORDED_SAMPLES: usize = 1 << 20;

/// The warning of a run whose samples were too many to keep.
pub const RECORD_FULL: &str = "the run took more than 1048576 wear samples, too many to keep, so its max_sliding_distance_mm and linear_wear_mm_per_year[kang2009] are the largest elements', which fall short of the surface's by up to the field's gradient times an element (docs/accuracy.md, \"Maxima between the element centres\"); run fewer cycles for the surface's";

/// The note of a summary whose model kept no samples: an FMU run without a stop time, or a
/// model restored from an FMU's serialized state.
pub const RECORD_OFF: &str = "the run kept no wear samples (an FMU run without a stop time, or one restored from a serialized FMU state), so its max_sliding_distance_mm and linear_wear_mm_per_year[kang2009] are the largest elements', which fall short of the surface's by up to the field's gradient times an element (docs/accuracy.md, \"Maxima between the element centres\")";

/// The contact path's slip of a sample in contact-path mode, which every element in contact
/// shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PathSlip {
    /// `|v_c| dt`, m.
    pub(crate) ds: f64,
    /// The slip's unit direction `(g1, g2)` in the cup frame's tangent axes (e1, e2), 1.
    pub(crate) direction: (f64, f64),
}

/// What the search needs of one sample: its patch, its compression and the slip of the head
/// surface.
///
/// The head surface's velocity at `R_c u` is `v = w x u + o` with `w = R_c omega` and
/// `o = x' - omega x x`; its part tangent to the cup has `|v_t|^2 = |v|^2 - (o . u)^2
/// = a + c . u - (w . u)^2 - (o . u)^2` with `a = |w|^2 + |o|^2` and `c = 2 o x w` (a unit `u`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSample {
    /// Contact normal `n` in the cup frame, 1.
    pub(crate) normal: Vector3<f64>,
    /// `cos psi_max` of the patch (Eq. 10), 1.
    pub(crate) cos_edge: f64,
    /// `w = R_c omega`, m/s.
    pub(crate) w: Vector3<f64>,
    /// `o = x' - omega x x`, m/s.
    pub(crate) o: Vector3<f64>,
    /// Sample weight, s.
    pub(crate) dt: f64,
    /// The head's eccentricity `e = c + delta` (Eq. 11), m.
    pub(crate) eccentricity: f64,
    /// The contact path's slip in contact-path mode; `None` in the head surface's.
    pub(crate) path: Option<PathSlip>,
}

impl PeakSample {
    /// The part of a sample's kernel constants that the search needs.
    pub(crate) fn of(t: &SampleTerms) -> PeakSample {
        PeakSample {
            normal: t.normal,
            cos_edge: 1.0 - 0.5 * t.patch.chord2_limit,
            w: t.omega * t.cup,
            o: t.offset,
            dt: t.element.dt,
            eccentricity: t.eccentricity,
            path: t.contact_path.then_some(PathSlip {
                ds: t.element.path_ds,
                direction: (t.element.path_g1, t.element.path_g2),
            }),
        }
    }
}

/// A field of the year on the cup surface, evaluated at a unit direction `u` of the cup frame
/// as if every sample were in contact there: smooth, and the field itself inside the region
/// that every sample's patch holds.
pub(crate) trait SurfaceField {
    /// The field at the unit direction `u`, in the field's unit.
    fn at(&self, u: &Vector3<f64>) -> f64;
}

/// Element centres the search starts from: the largest few in the always-loaded region.
const CANDIDATES: usize = 8;
/// The search region about a start, in polar steps: up the gradient `0..UP`, along the edge
/// `-ALONG..ALONG`.
const UP: f64 = 2.5;
const ALONG: f64 = 1.5;
/// Points of the first scan along the edge, and golden-section steps after it about the
/// scan's highest point: the bracket, two scan intervals (`4 ALONG / (SCAN - 1)`, one polar
/// step), ends `0.618^GOLDEN_STEPS` of that, 8e-3 of a polar step, where the edge's highest
/// point is a smooth maximum.
const SCAN: usize = 7;
const GOLDEN_STEPS: usize = 10;
/// Bisection steps to the edge: to `UP / 2^18`, 1e-5 of a polar step.
const BISECTIONS: usize = 18;
/// Most times a search moves its region along the edge, towards its highest point: each move
/// goes up to `ALONG` polar steps.
const MOVES: usize = 64;
/// How far inside the edge a moved region starts, polar steps.
const INSET: f64 = 0.5;

/// One side of the always-loaded region on the search region's plane: a point `(s, t)` is on
/// its inner side where `c0 + s c1 + t c2 > edge N(s, t)`.
#[derive(Debug, Clone, Copy)]
struct Bound {
    c0: f64,
    c1: f64,
    c2: f64,
    edge: f64,
}

impl Bound {
    /// Whether `(s, t)` is on the inner side, `n = N(s, t)`.
    fn holds(&self, s: f64, t: f64, n: f64) -> bool {
        self.c0 + s * self.c1 + t * self.c2 > self.edge * n
    }
}

/// Whether every sample's patch of every run holds the unit direction `u`.
fn held(runs: &[&[PeakSample]], u: &Vector3<f64>) -> bool {
    runs.iter().all(|r| r.iter().all(|s| u.dot(&s.normal) > s.cos_edge))
}

/// The largest value of `field` on the cup surface, at least `element_max` (the largest
/// element value, `element_value(j)` of element `j`; the field's unit): the highest point of
/// the always-loaded region's edge near the largest elements, or `element_max` where the
/// largest elements lie outside that region, inside it away from its edge, or where the field
/// is flat. `runs` are the samples of every run that makes up the field, in time order.
pub(crate) fn largest_between_centres(
    runs: &[&[PeakSample]],
    mesh: &CupMesh,
    element_value: &dyn Fn(usize) -> f64,
    field: &dyn SurfaceField,
    element_max: f64,
) -> f64 {
    if runs.iter().any(|r| r.is_empty()) {
        return element_max;
    }
    // The largest elements, largest first.
    let mut top = [usize::MAX; CANDIDATES];
    let mut top_values = [f64::NEG_INFINITY; CANDIDATES];
    for j in 0..mesh.len() {
        let d = element_value(j);
        if d > top_values[CANDIDATES - 1] {
            let at = top_values.iter().position(|&t| d > t).unwrap_or(CANDIDATES - 1);
            top.copy_within(at..CANDIDATES - 1, at + 1);
            top_values.copy_within(at..CANDIDATES - 1, at + 1);
            (top[at], top_values[at]) = (j, d);
        }
    }
    let cos_opening = mesh.cos_opening();
    let mut best = element_max;
    // Twice the least rise of the field over a search region found so far: a start whose value
    // stays below the best found by more is not searched.
    let mut rise = f64::INFINITY;
    // The starts of the regions searched so far.
    let mut regions: Vec<Vector3<f64>> = Vec::new();
    for (&j, &d) in top.iter().zip(&top_values).take_while(|(&j, _)| j != usize::MAX) {
        let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
        // A start that cannot rise above the best found, or within a region searched already
        // (from where it would find the same highest point), adds nothing.
        if d + rise < best || regions.iter().any(|r| (r - u).norm() < UP * mesh.polar_step) || !held(runs, &u) {
            continue;
        }
        regions.push(u);
        // Up the edge: while the highest point of a region lies at its end, the region moves
        // there.
        let mut from = u;
        for _ in 0..MOVES {
            let Some(peak) = edge_peak(runs, field, &from, mesh.polar_step, cos_opening) else {
                break;
            };
            best = best.max(peak.value);
            rise = rise.min(2.0 * peak.rise);
            match peak.next {
                Some(next) if held(runs, &next) => {
                    from = next;
                    regions.push(from);
                }
                _ => break,
            }
        }
    }
    best
}

/// The highest point of the edge in one search region.
struct EdgePeak {
    /// The field there, m.
    value: f64,
    /// The field's gradient at the region's start times the region's radius, m.
    rise: f64,
    /// Where the highest point lies at an end of the region: the start of the next region,
    /// [`INSET`] inside the edge from it.
    next: Option<Vector3<f64>>,
}

/// The highest point of the always-loaded region's edge in the search region about `u` (held
/// by every sample); `None` where the edge does not cross the region or the field has no
/// gradient there. `step` is the polar step, rad.
fn edge_peak(
    runs: &[&[PeakSample]],
    field: &dyn SurfaceField,
    u: &Vector3<f64>,
    step: f64,
    cos_opening: f64,
) -> Option<EdgePeak> {
    // The field's gradient in the tangent plane at u (e_theta, e_phi).
    let e_phi = Vector3::new(-u.y, u.x, 0.0).try_normalize(1e-300)?;
    let e_theta = e_phi.cross(u);
    let eps = 1e-3 * step;
    let at = |a: f64, b: f64| (u + e_theta * a + e_phi * b).normalize();
    let g_theta = field.at(&at(eps, 0.0)) - field.at(&at(-eps, 0.0));
    let g_phi = field.at(&at(0.0, eps)) - field.at(&at(0.0, -eps));
    let gradient = e_theta * g_theta + e_phi * g_phi;
    let up = gradient.try_normalize(1e-300)?;
    let region_rise = gradient.norm() / (2.0 * eps) * (UP * UP + ALONG * ALONG).sqrt() * step;
    let along = u.cross(&up);
    let norm = |s: f64, t: f64| (1.0 + step * step * (s * s + t * t)).sqrt();
    let point = |s: f64, t: f64| (u + (up * s + along * t) * step) / norm(s, t);
    let bound = |n: &Vector3<f64>, edge: f64| Bound {
        c0: u.dot(n),
        c1: step * up.dot(n),
        c2: step * along.dot(n),
        edge,
    };
    // The bounds that may cut the search region: the samples' patches and the cup's opening
    // that do not hold all of it (the least of the left side over the region is not above the
    // most of the right).
    let n_max = norm(UP, ALONG);
    let cuts = |b: &Bound| b.c0 + (UP * b.c1).min(0.0) - ALONG * b.c2.abs() <= (b.edge * n_max).max(b.edge);
    let bounds: Vec<Bound> = runs
        .iter()
        .flat_map(|r| r.iter().map(|s| bound(&s.normal, s.cos_edge)))
        .chain([bound(&Vector3::z(), cos_opening)])
        .filter(cuts)
        .collect();
    if bounds.is_empty() {
        return None;
    }
    let inside = |s: f64, t: f64| {
        let n = norm(s, t);
        bounds.iter().all(|b| b.holds(s, t, n))
    };
    // The edge along the line at `t`: the last point up the gradient inside the region. Only
    // the bounds that the line's far end breaks can cut it: a bound holds on a convex set
    // (`cos psi_max >= 0`, patches within a hemisphere), so one that holds at both ends
    // holds between.
    let mut line: Vec<Bound> = Vec::with_capacity(bounds.len());
    let mut edge = |t: f64| -> Option<(f64, (f64, f64))> {
        if !inside(0.0, t) {
            return None;
        }
        let far = norm(UP, t);
        line.clear();
        line.extend(bounds.iter().filter(|b| !b.holds(UP, t, far)));
        if line.is_empty() {
            return None;
        }
        let (mut lo, mut hi) = (0.0, UP);
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let n = norm(mid, t);
            if line.iter().all(|b| b.holds(mid, t, n)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let p = point(lo, t);
        Some((field.at(&p), (lo, t)))
    };
    // A scan along the edge, then golden-section steps about the highest point of the scan.
    let width = 2.0 * ALONG / (SCAN - 1) as f64;
    let (t_best, (mut best, mut best_at)) = (0..SCAN)
        .map(|i| -ALONG + width * i as f64)
        .filter_map(|t| edge(t).map(|v| (t, v)))
        .max_by(|a, b| a.1 .0.total_cmp(&b.1 .0))?;
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (t_best - width, t_best + width);
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (edge(c), edge(d));
    for k in 0..=GOLDEN_STEPS {
        for (v, at) in [fc, fd].into_iter().flatten() {
            if v > best {
                (best, best_at) = (v, at);
            }
        }
        if k == GOLDEN_STEPS {
            break;
        }
        let value = |f: Option<(f64, (f64, f64))>| f.map_or(f64::NEG_INFINITY, |v| v.0);
        if value(fc) >= value(fd) {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = edge(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = edge(d);
        }
    }
    // The point found is held by every sample (only the bounds that may cut the region
    // decided the search).
    let (s, t) = best_at;
    if !held(runs, &point(s, t)) {
        return None;
    }
    let at_end = t.abs() > ALONG - width;
    Some(EdgePeak {
        value: best,
        rise: region_rise,
        next: at_end.then(|| point((s - INSET).max(0.0), t)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_sample_takes_128_bytes() {
        assert_eq!(std::mem::size_of::<PeakSample>(), 128);
    }
}
