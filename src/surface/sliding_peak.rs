//! The largest sliding distance on the cup surface, located between the element centres
//! (docs/accuracy.md, "The largest sliding distance").
//!
//! An element's sliding distance is `sum |v| dt` over the samples whose patch holds its centre
//! (docs/model.md section 5). The field is smooth inside the region that every sample's patch
//! holds, and falls steeply outside it, where an element leaves the patch for part of the
//! cycle; its largest value lies on that region's edge, where the slip is fastest. The largest
//! element value therefore falls short of it by up to the field's gradient times an element,
//! and by how much depends on where the nearest centre happens to fall: first order in the
//! element size, and erratic.
//!
//! Every sample's patch and slip are closed forms of the position on the cup, so the field can
//! be evaluated at any point from the run's samples. From the largest elements, this module
//! walks up the field's gradient to the region's edge (bisection on "inside every sample's
//! patch") and along the edge to its highest point (a scan, then golden-section steps, the
//! region moving on while that point lies at its end), and evaluates the field there. What is left is the samples' own discretisation, of second order
//! in the sample interval.
//!
//! A patch is a cap, `u . n > cos psi_max` (Eq. 10), so on the search region's plane,
//! `p = (u + h (s up + t along)) / N` with `N = sqrt(1 + h^2 (s^2 + t^2))`, being inside is the
//! linear test `c0 + s c1 + t c2 > cos psi_max N`; the cup's opening is one more.

use super::engine::batch::SampleTerms;
use super::mesh::CupMesh;
use crate::math::PortableMath;
use nalgebra::Vector3;

/// Most samples a model keeps for the search ([`PeakSample`]s of 104 bytes, 109 MB in all: some
/// 370 cycles of walking at the default accuracy's 3.9e-4 s); a longer run's largest sliding
/// distance is the largest element's, and its summary says so ([`RECORD_FULL`]).
pub const MAX_RECORDED_SAMPLES: usize = 1 << 20;

/// The warning of a run whose samples were too many to keep.
pub const RECORD_FULL: &str = "the run took more than 1048576 wear samples, too many to keep, so its max_sliding_distance_mm is the largest element's, which falls short of the surface's by up to the sliding distance's gradient times an element (docs/accuracy.md, \"The largest sliding distance\"); run fewer cycles for the surface's";

/// What the search needs of one sample: its patch and the slip of the head surface.
///
/// The head surface's velocity at `R_c u` is `v = w x u + o` with `w = R_c omega` and
/// `o = x' - omega x x`; its part tangent to the cup has `|v_t|^2 = |v|^2 - (o . u)^2
/// = a + c . u - (w . u)^2 - (o . u)^2` with `a = |w|^2 + |o|^2` and `c = 2 o x w` (a unit `u`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakSample {
    /// Contact normal `n` in the cup frame, 1.
    normal: Vector3<f64>,
    /// `cos psi_max` of the patch (Eq. 10), 1.
    cos_edge: f64,
    /// `w = R_c omega`, m/s.
    w: Vector3<f64>,
    /// `o = x' - omega x x`, m/s.
    o: Vector3<f64>,
    /// Sample weight, s.
    dt: f64,
    /// The contact path's sliding distance `|v_c| dt` in contact-path mode (every element in
    /// contact shares it), m; `None` in the head surface's.
    path_ds: Option<f64>,
}

impl PeakSample {
    /// The part of a sample's kernel constants that the search needs.
    pub(crate) fn of(t: &SampleTerms) -> PeakSample {
        PeakSample::new(
            t.normal,
            1.0 - 0.5 * t.patch.chord2_limit,
            (t.omega * t.cup, t.offset),
            t.element.dt,
            t.contact_path.then_some(t.element.path_ds),
        )
    }

    /// A sample whose patch is the cap `u . normal > cos_edge` and whose head surface moves
    /// at `w x u + o` (`(w, o)`, m/s), of weight `dt` (s).
    fn new(
        normal: Vector3<f64>,
        cos_edge: f64,
        (w, o): (Vector3<f64>, Vector3<f64>),
        dt: f64,
        path_ds: Option<f64>,
    ) -> PeakSample {
        PeakSample {
            normal,
            cos_edge,
            w,
            o,
            dt,
            path_ds,
        }
    }
}

/// Samples a block of [`Slips`] holds: the lanes the field's sum runs in.
const LANES: usize = 4;

/// A block of [`LANES`] samples' slips, a lane each (a block's tail past the samples has
/// zeros, which add nothing).
#[derive(Debug, Clone, Copy, Default)]
struct SlipBlock {
    a: [f64; LANES],
    c: [[f64; LANES]; 3],
    w: [[f64; LANES]; 3],
    o: [[f64; LANES]; 3],
    dt: [f64; LANES],
}

/// One run's slips in blocks of lanes, so that the field's sum over the samples runs in vector
/// lanes.
struct Slips {
    blocks: Vec<SlipBlock>,
    /// Contact-path sliding: the run's `sum |v_c| dt` wherever it is in contact, m.
    path: Option<f64>,
}

impl Slips {
    fn of(samples: &[PeakSample]) -> Slips {
        let blocks = samples
            .chunks(LANES)
            .map(|chunk| {
                let mut b = SlipBlock::default();
                for (l, s) in chunk.iter().enumerate() {
                    b.a[l] = s.w.norm_squared() + s.o.norm_squared();
                    let c = s.o.cross(&s.w) * 2.0;
                    for i in 0..3 {
                        (b.c[i][l], b.w[i][l], b.o[i][l]) = (c[i], s.w[i], s.o[i]);
                    }
                    b.dt[l] = s.dt;
                }
                b
            })
            .collect();
        Slips {
            blocks,
            path: samples
                .first()
                .and_then(|s| s.path_ds)
                .map(|_| samples.iter().filter_map(|s| s.path_ds).sum()),
        }
    }

    /// `sum |v_t| dt` at the unit direction `u` over every sample, in contact or not, m.
    fn at(&self, u: &Vector3<f64>) -> f64 {
        if let Some(path) = self.path {
            return path;
        }
        let mut sum = [0.0; LANES];
        for b in &self.blocks {
            for l in 0..LANES {
                let dot = |v: &[[f64; LANES]; 3]| v[0][l] * u.x + v[1][l] * u.y + v[2][l] * u.z;
                let (wu, ou) = (dot(&b.w), dot(&b.o));
                sum[l] += (b.a[l] + dot(&b.c) - wu * wu - ou * ou).max(0.0).sqrt() * b.dt[l];
            }
        }
        sum.iter().sum()
    }
}

/// One run's samples and the weight of its sliding distance in the year (its year factor).
pub(crate) struct PeakActivity<'a> {
    /// Every sample of the run, in time order.
    pub(crate) samples: &'a [PeakSample],
    /// The run's per-element sliding distance `sum ds`, m.
    pub(crate) distance: &'a [f64],
    /// Cycles of the year per cycle run: the factor of its sums in the year, 1.
    pub(crate) weight: f64,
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

/// The year's sliding distance at `u` as if every sample were in contact there (smooth), m.
fn field(activities: &[PeakActivity], slips: &[Slips], u: &Vector3<f64>) -> f64 {
    activities.iter().zip(slips).map(|(a, s)| a.weight * s.at(u)).sum()
}

/// Whether every sample's patch holds the unit direction `u`.
fn held(activities: &[PeakActivity], u: &Vector3<f64>) -> bool {
    activities
        .iter()
        .all(|a| a.samples.iter().all(|s| u.dot(&s.normal) > s.cos_edge))
}

/// The largest sliding distance of the year on the cup surface (m), at least `element_max`
/// (the largest element value, m): the highest point of the always-loaded region's edge near
/// the largest elements, or `element_max` where the largest elements lie outside that region,
/// inside it away from its edge, or where the field is flat (contact-path sliding).
pub(crate) fn distance_max(activities: &[PeakActivity], mesh: &CupMesh, element_max: f64) -> f64 {
    if activities.iter().any(|a| a.samples.is_empty()) {
        return element_max;
    }
    let year = |j: usize| activities.iter().map(|a| a.weight * a.distance[j]).sum::<f64>();
    // The largest elements, largest first.
    let mut top = [usize::MAX; CANDIDATES];
    let mut top_values = [f64::NEG_INFINITY; CANDIDATES];
    for j in 0..mesh.len() {
        let d = year(j);
        if d > top_values[CANDIDATES - 1] {
            let at = top_values.iter().position(|&t| d > t).unwrap_or(CANDIDATES - 1);
            top.copy_within(at..CANDIDATES - 1, at + 1);
            top_values.copy_within(at..CANDIDATES - 1, at + 1);
            (top[at], top_values[at]) = (j, d);
        }
    }
    let cos_opening = mesh.row_bounds.last().map_or(1.0, |b| b.1.cos_p());
    let mut best = element_max;
    // Twice the least rise of the field over a search region found so far: a start whose value
    // stays below the best found by more is not searched.
    let mut rise = f64::INFINITY;
    let slips: Vec<Slips> = activities.iter().map(|a| Slips::of(a.samples)).collect();
    // The starts of the regions searched so far.
    let mut regions: Vec<Vector3<f64>> = Vec::new();
    for (&j, &d) in top.iter().zip(&top_values).take_while(|(&j, _)| j != usize::MAX) {
        let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
        // A start that cannot rise above the best found, or within a region searched already
        // (from where it would find the same highest point), adds nothing.
        if d + rise < best || regions.iter().any(|r| (r - u).norm() < UP * mesh.polar_step) || !held(activities, &u) {
            continue;
        }
        regions.push(u);
        // Up the edge: while the highest point of a region lies at its end, the region moves
        // there.
        let mut from = u;
        for _ in 0..MOVES {
            let Some(peak) = edge_peak(activities, &slips, &from, mesh.polar_step, cos_opening) else {
                break;
            };
            best = best.max(peak.value);
            rise = rise.min(2.0 * peak.rise);
            match peak.next {
                Some(next) if held(activities, &next) => {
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
    activities: &[PeakActivity],
    slips: &[Slips],
    u: &Vector3<f64>,
    step: f64,
    cos_opening: f64,
) -> Option<EdgePeak> {
    // The field's gradient in the tangent plane at u (e_theta, e_phi).
    let e_phi = Vector3::new(-u.y, u.x, 0.0).try_normalize(1e-300)?;
    let e_theta = e_phi.cross(u);
    let eps = 1e-3 * step;
    let at = |a: f64, b: f64| (u + e_theta * a + e_phi * b).normalize();
    let g_theta = field(activities, slips, &at(eps, 0.0)) - field(activities, slips, &at(-eps, 0.0));
    let g_phi = field(activities, slips, &at(0.0, eps)) - field(activities, slips, &at(0.0, -eps));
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
    let bounds: Vec<Bound> = activities
        .iter()
        .flat_map(|a| a.samples.iter().map(|s| bound(&s.normal, s.cos_edge)))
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
        Some((field(activities, slips, &p), (lo, t)))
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
    if !held(activities, &point(s, t)) {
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
    use std::f64::consts::PI;

    const CUP: f64 = 0.0143;

    /// Samples of a head turning at `omega` (rad/s, about `axis`) in caps about `normal` whose
    /// half-angles swing between `psi_min` and `psi_min + 0.3` rad, over one second.
    fn turning(normal: Vector3<f64>, axis: Vector3<f64>, psi_min: f64, omega: f64, path: bool) -> Vec<PeakSample> {
        let k = 500;
        (0..k)
            .map(|i| {
                let phase = 2.0 * PI * i as f64 / k as f64;
                let psi = psi_min + 0.15 * (1.0 - phase.cos());
                let w = axis.normalize() * CUP * omega * (1.0 + 0.5 * phase.sin());
                PeakSample::new(
                    normal.normalize(),
                    psi.cos(),
                    (w, Vector3::zeros()),
                    1.0 / k as f64,
                    path.then_some(1e-5),
                )
            })
            .collect()
    }

    /// Each element's sliding distance, `sum ds` over the samples whose cap holds its centre:
    /// `|w x u| dt` (the head turns about the cup's centre), or the path's `ds`.
    fn element_distances(samples: &[PeakSample], mesh: &CupMesh) -> Vec<f64> {
        (0..mesh.len())
            .map(|j| {
                let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
                samples
                    .iter()
                    .filter(|s| u.dot(&s.normal) > s.cos_edge)
                    .map(|s| s.path_ds.unwrap_or(s.w.cross(&u).norm() * s.dt))
                    .sum()
            })
            .collect()
    }

    fn searched(samples: &[PeakSample], mesh: &CupMesh) -> (f64, f64) {
        let distance = element_distances(samples, mesh);
        let element_max = distance.iter().fold(0.0f64, |a, d| a.max(*d));
        let activity = PeakActivity {
            samples,
            distance: &distance,
            weight: 1.0,
        };
        (element_max, distance_max(&[activity], mesh, element_max))
    }

    /// `R_c sum |omega| dt`: the sliding distance where the head's axis is square to the cup.
    fn turned(samples: &[PeakSample]) -> f64 {
        samples.iter().map(|s| s.w.norm() * s.dt).sum()
    }

    #[test]
    fn the_edge_of_the_loaded_cap_farthest_from_the_turning_axis_is_found() {
        // The always-loaded region is the cap of 0.4 rad about a normal 25 deg off the pole;
        // the head turns about an axis 30 deg further off, so the slip `R_c |omega| sin(angle
        // to the axis)` is largest on the cap's edge farthest from the axis, at 0.4 + 30 deg.
        let tilt = 25f64.to_radians();
        let normal = Vector3::new(tilt.sin(), 0.0, tilt.cos());
        let off = (25f64 + 30.0).to_radians();
        let axis = Vector3::new(off.sin() * 0.6f64.cos(), off.sin() * 0.6f64.sin(), off.cos());
        let samples = turning(normal, axis, 0.4, 3.0, false);
        let angle = normal.angle(&axis);
        let exact = turned(&samples) * (0.4 + angle).sin();
        for rho in [60, 91, 137] {
            let mesh = CupMesh::new(rho, CUP, PI / 2.0);
            let (element_max, found) = searched(&samples, &mesh);
            assert!((found / exact - 1.0).abs() < 1e-7, "rho {rho}: {found} against {exact}");
            // The largest element falls short by a share of an element's rise.
            assert!(element_max < exact * (1.0 - 1e-4), "rho {rho}: {element_max}");
        }
    }

    #[test]
    fn a_region_cut_by_the_cups_opening_peaks_on_the_opening() {
        // Caps about the pole wider than the hemisphere: every element is always loaded, and
        // the slip of a head turning about the pole is largest at the opening.
        let samples = turning(Vector3::z(), Vector3::z(), 1.7, 3.0, false);
        let mesh = CupMesh::new(90, CUP, PI / 2.0);
        let (element_max, found) = searched(&samples, &mesh);
        let exact = turned(&samples);
        assert!((found / exact - 1.0).abs() < 1e-8, "{found} against {exact}");
        assert!(element_max < found);
    }

    #[test]
    fn a_kept_sample_takes_104_bytes() {
        assert_eq!(std::mem::size_of::<PeakSample>(), 104);
    }

    #[test]
    fn a_flat_field_or_a_region_no_element_reaches_keeps_the_largest_element() {
        let normal = Vector3::new(0.3, 0.0, 1.0);
        // Contact-path sliding: every element in contact shares the sample's distance.
        let path = turning(normal, Vector3::y(), 0.4, 3.0, true);
        let mesh = CupMesh::new(60, CUP, PI / 2.0);
        let (element_max, found) = searched(&path, &mesh);
        assert_eq!(found, element_max);
        // A region narrower than an element: no element centre is held by every sample.
        let narrow = turning(normal, Vector3::y(), 0.004, 3.0, false);
        let (element_max, found) = searched(&narrow, &mesh);
        assert_eq!(found, element_max);
    }
}
