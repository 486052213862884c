//! The largest sliding distance on the cup surface, located between the element centres
//! (docs/accuracy.md, "Maxima between the element centres").
//!
//! An element's sliding distance is `sum |v| dt` over the samples whose patch holds its centre
//! (docs/model.md section 5). The field is smooth inside the region that every sample's patch
//! holds, and falls steeply outside it, where an element leaves the patch for part of the
//! cycle; its largest value lies on that region's edge, where the slip is fastest, and
//! [`super::peak_search`] finds it there.

use super::mesh::CupMesh;
use super::peak_search::{largest_between_centres, PeakSample, SurfaceField};
use nalgebra::Vector3;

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
                .and_then(|s| s.path)
                .map(|_| samples.iter().filter_map(|s| s.path).map(|p| p.ds).sum()),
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

/// The year's sliding distance: each run's `sum |v_t| dt` times its weight in the year.
struct SlidingField<'a> {
    activities: &'a [PeakActivity<'a>],
    slips: Vec<Slips>,
}

impl SurfaceField for SlidingField<'_> {
    /// The year's sliding distance at `u` as if every sample were in contact there (smooth), m.
    fn at(&self, u: &Vector3<f64>) -> f64 {
        self.activities
            .iter()
            .zip(&self.slips)
            .map(|(a, s)| a.weight * s.at(u))
            .sum()
    }
}

/// The largest sliding distance of the year on the cup surface (m), at least `element_max`
/// (the largest element value, m): [`largest_between_centres`] of the year's sliding distance,
/// `element_max` where the field is flat (contact-path sliding).
pub(crate) fn distance_max(activities: &[PeakActivity], mesh: &CupMesh, element_max: f64) -> f64 {
    let runs: Vec<&[PeakSample]> = activities.iter().map(|a| a.samples).collect();
    let field = SlidingField {
        activities,
        slips: activities.iter().map(|a| Slips::of(a.samples)).collect(),
    };
    let year = |j: usize| activities.iter().map(|a| a.weight * a.distance[j]).sum::<f64>();
    largest_between_centres(&runs, mesh, &year, &field, element_max)
}

#[cfg(test)]
mod tests {
    use super::super::peak_search::PathSlip;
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
                PeakSample {
                    normal: normal.normalize(),
                    cos_edge: psi.cos(),
                    w,
                    o: Vector3::zeros(),
                    dt: 1.0 / k as f64,
                    eccentricity: 0.0,
                    path: path.then_some(PathSlip {
                        ds: 1e-5,
                        direction: (1.0, 0.0),
                    }),
                }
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
                    .map(|s| s.path.map_or(s.w.cross(&u).norm() * s.dt, |p| p.ds))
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
