//! The largest linear wear under Eq. 33 (Kang 2009) on the cup surface, located between the
//! element centres (docs/accuracy.md, "Maxima between the element centres").
//!
//! Eq. 33's factor `exp(-13.1 + 0.19 ln CS - 0.29 p_mean)` takes an element's in-contact mean
//! pressure `p_mean = sum P dt / sum dt` (docs/model.md section 5), which jumps across the edge
//! of the region that every sample's patch holds: a point inside counts the swing phase's low
//! pressures, a point just outside leaves the patch for some of them and does not. The
//! largest wear lies on the inner side of that jump, on the edge, so the largest element
//! converges to first order only. Inside the region every sample is in contact, and each
//! sample's pressure (Eq. 11 on the unworn cup), slip and slip direction at a point are closed
//! forms of the point, so [`super::peak_search`] finds the edge's highest point from the
//! samples.

use super::activity::Activity;
use super::cross_shear::element_tensor;
use super::damage::for_each_element_damage;
use super::mesh::CupMesh;
use super::peak_search::{largest_between_centres, PeakSample, SurfaceField};
use super::point_sums::{tangent_frame, Counted, SampleLanes};
use super::wear::kang2009;
use crate::contact::ContactLaw;
use crate::params::CrossShearModel;
use nalgebra::Vector3;

/// One run's samples in lanes, with what its year takes of them.
struct Pressures {
    samples: SampleLanes,
    /// The run's year factor, 1.
    year_factor: f64,
    /// The run's global cross-shear ratio in the global mode, 1; `None` in the element mode.
    global_cross_shear: Option<f64>,
}

impl Pressures {
    /// The lanes of a run's kept samples, with its activity's year factor and cross-shear
    /// model.
    fn of(samples: &[PeakSample], activity: &Activity) -> Pressures {
        Pressures {
            samples: SampleLanes::of(samples),
            year_factor: activity.settings.year_factor,
            global_cross_shear: match activity.settings.cross_shear_model {
                CrossShearModel::Global => Some(activity.global_cross_shear),
                CrossShearModel::Element => None,
            },
        }
    }

    /// The run's linear wear under Eq. 33 at the unit direction `u` (tangent frame
    /// `(e_theta, e_phi)`), every sample taken as in contact there, m per cycle run.
    fn wear_at(&self, law: &ContactLaw, u: &Vector3<f64>, frame: (&Vector3<f64>, &Vector3<f64>)) -> f64 {
        let s = self.samples.sums(law, u, frame, Counted::Every);
        if s.time <= 0.0 {
            return 0.0;
        }
        let cross_shear = self
            .global_cross_shear
            .unwrap_or_else(|| element_tensor(s.work, s.tensor_xx, s.tensor_xy).cross_shear());
        kang2009(cross_shear, s.pressure_time / s.time) * s.work
    }
}

/// The year's linear wear under Eq. 33: each run's wear with its own cross-shear ratio and
/// mean pressure, times its year factor (docs/coupling.md).
struct Kang2009Field<'a> {
    law: &'a ContactLaw,
    runs: Vec<Pressures>,
}

impl SurfaceField for Kang2009Field<'_> {
    /// The year's linear wear under Eq. 33 at `u` as if every sample were in contact there,
    /// m/yr.
    fn at(&self, u: &Vector3<f64>) -> f64 {
        // Any tangent frame gives the same cross-shear ratio.
        let (e_theta, e_phi) = tangent_frame(u);
        self.runs
            .iter()
            .map(|p| p.year_factor * p.wear_at(self.law, u, (&e_theta, &e_phi)))
            .sum()
    }
}

/// The largest linear wear of the year under Eq. 33 on the cup surface (m/yr), at least
/// `element_max` (the largest element value, m/yr): [`largest_between_centres`] of the year's
/// Eq. 33 wear on the unworn cup of `law`, from each run's samples and its activity (the
/// runs of `samples` and `activities` in the same order).
pub(crate) fn kang2009_wear_max(
    samples: &[&[PeakSample]],
    activities: &[Activity],
    law: &ContactLaw,
    mesh: &CupMesh,
    element_max: f64,
) -> f64 {
    let mut element_wear = vec![0.0; mesh.len()];
    for_each_element_damage(activities, mesh.len(), |j, d| element_wear[j] = d.wear_kang2009);
    let field = Kang2009Field {
        law,
        runs: samples
            .iter()
            .zip(activities)
            .map(|(s, a)| Pressures::of(s, a))
            .collect(),
    };
    largest_between_centres(samples, mesh, &|j| element_wear[j], &field, element_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Params, SlidingModel, WearLaw};
    use crate::surface::accumulate::{accumulate, flush, Accumulators, Batch};
    use crate::surface::{ContactSample, CupFrame, DamageSettings, KernelThreads};
    use std::f64::consts::PI;

    /// Samples per cycle of [`cycle`].
    const SAMPLES: usize = 400;

    /// A cycle of one second: the head pressed along one normal (pelvis frame), its penetration
    /// swinging between 1 um and 61 um, so that the cap of the least is the region every
    /// patch holds and a point just outside it misses the lightest samples; the head turns
    /// about an axis that turns with the cycle, so that its slip crosses.
    fn cycle(law: &ContactLaw, cup: &CupFrame) -> Vec<ContactSample> {
        let normal = (cup.pole * 3.0 + Vector3::new(0.4, -0.2, 0.0)).normalize();
        let across = normal.cross(&Vector3::z()).normalize();
        let along = normal.cross(&across);
        (0..SAMPLES)
            .map(|k| {
                let phase = 2.0 * PI * (k as f64 + 0.5) / SAMPLES as f64;
                let delta = 1e-6 + 6e-5 * (0.5 - 0.5 * phase.cos());
                let omega = (across * (1.0 + 0.4 * phase.cos()) + along * 0.6 * phase.sin() + normal * 0.3) * 2.0;
                ContactSample {
                    time: k as f64 / SAMPLES as f64,
                    weight: 1.0 / SAMPLES as f64,
                    position: normal * (law.clearance + delta),
                    velocity: Vector3::zeros(),
                    omega,
                    penetration: delta,
                    normal,
                    normal_force: 1000.0,
                    slip_velocity: omega.cross(&normal) * law.head_radius,
                    drive: Vector3::zeros(),
                    force: Vector3::zeros(),
                    friction_moment: Vector3::zeros(),
                }
            })
            .collect()
    }

    /// The year's Eq. 33 wear at the unit direction `u` of the cup frame, written from the
    /// samples with every one in contact: Eq. 11's compression in its closed form, the head
    /// surface's slip `omega x (R_c u - x) + x'` tangent to the cup, and the cross-shear ratio
    /// from the eigenvalues of `sum w d d^T` in a tangent frame of `u`, m.
    fn wear_written_out(samples: &[ContactSample], law: &ContactLaw, cup: &CupFrame, u: &Vector3<f64>) -> f64 {
        let t1 = u.cross(&Vector3::x()).normalize();
        let t2 = u.cross(&t1);
        let (mut work, mut pressure_time, mut time) = (0.0, 0.0, 0.0);
        let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
        for s in samples {
            let n = cup.to_cup(&s.normal);
            let e = law.clearance + s.penetration;
            let cos_psi = u.dot(&n);
            let sin2 = 1.0 - cos_psi * cos_psi;
            let compression = e * cos_psi - law.cup_radius + (law.head_radius.powi(2) - e * e * sin2).sqrt();
            let pressure = law.stiffness * compression;
            let x = cup.to_cup(&s.position);
            let v = cup.to_cup(&s.omega).cross(&(u * law.cup_radius - x)) + cup.to_cup(&s.velocity);
            let (a, b) = (v.dot(&t1), v.dot(&t2));
            let speed = (a * a + b * b).sqrt();
            let w = pressure * speed * s.weight;
            work += w;
            pressure_time += pressure * s.weight;
            time += s.weight;
            (xx, xy, yy) = (
                xx + w * a * a / (speed * speed),
                xy + w * a * b / (speed * speed),
                yy + w * b * b / (speed * speed),
            );
        }
        let lambda_min = 0.5 * (xx + yy) - (0.25 * (xx - yy).powi(2) + xy * xy).sqrt();
        let cross_shear = lambda_min / (xx + yy);
        (-13.1 + 0.19 * cross_shear.ln() - 0.29 * pressure_time / time * 1e-6).exp() * 1e-9 * work
    }

    /// The samples of [`cycle`] kept as a run keeps them, with the sums they leave on `mesh`.
    fn kept_run(p: &Params, mesh: &CupMesh, sliding: SlidingModel) -> (Vec<PeakSample>, Accumulators) {
        let (law, cup) = (ContactLaw::from_params(p), CupFrame::from_params(p));
        let mut batch = Batch::for_mesh(mesh);
        let mut acc = Accumulators::new(mesh.len());
        let mut kept = Vec::new();
        for s in &cycle(&law, &cup) {
            accumulate(&mut batch, &cup, &law, sliding, s);
            if batch.is_full() {
                kept.extend(batch.terms.iter().map(PeakSample::of));
                flush(&mut batch, &mut acc, mesh, &KernelThreads::single(), None);
            }
        }
        kept.extend(batch.terms.iter().map(PeakSample::of));
        flush(&mut batch, &mut acc, mesh, &KernelThreads::single(), None);
        (kept, acc)
    }

    #[test]
    fn the_largest_eq33_wear_lies_on_the_edge_of_the_always_loaded_cap_and_is_found() {
        let p = Params::default();
        let law = ContactLaw::from_params(&p);
        let cup = CupFrame::from_params(&p);
        let samples = cycle(&law, &cup);
        // The edge of the least patch, scanned at 20000 points just inside it.
        let n = cup.to_cup(&samples[0].normal);
        let psi_min = law.half_angle(samples.iter().map(|s| s.penetration).fold(f64::INFINITY, f64::min));
        let t1 = n.cross(&Vector3::x()).normalize();
        let t2 = n.cross(&t1);
        let psi = psi_min * (1.0 - 1e-9);
        let scanned = (0..20_000)
            .map(|i| {
                let beta = 2.0 * PI * i as f64 / 20_000.0;
                let u = n * psi.cos() + (t1 * beta.cos() + t2 * beta.sin()) * psi.sin();
                wear_written_out(&samples, &law, &cup, &u)
            })
            .fold(0.0, f64::max);
        // Inside the cap the wear falls away from the edge: the edge holds the largest.
        let inner = |f: f64| {
            let psi = psi_min * f;
            (0..360)
                .map(|i| {
                    let beta = 2.0 * PI * i as f64 / 360.0;
                    let u = n * psi.cos() + (t1 * beta.cos() + t2 * beta.sin()) * psi.sin();
                    wear_written_out(&samples, &law, &cup, &u)
                })
                .fold(0.0, f64::max)
        };
        assert!(
            inner(0.9) < scanned && inner(0.5) < inner(0.9),
            "the field rises to the edge"
        );
        for rho in [90, 137, 210] {
            let mesh = CupMesh::new(rho, p.cup_radius(), p.cup_opening_angle);
            let (kept, acc) = kept_run(&p, &mesh, SlidingModel::Kinematic);
            let settings = DamageSettings {
                wear_law: WearLaw::Kang2009,
                year_factor: 1.0,
                ..DamageSettings::new(&p, 1.0)
            };
            let activity = Activity::new(&acc, settings);
            let mut element_max = 0.0f64;
            for_each_element_damage(&[activity], mesh.len(), |_, d| {
                element_max = element_max.max(d.wear_kang2009)
            });
            let found = kang2009_wear_max(&[&kept], &[activity], &law, &mesh, element_max);
            assert!(
                (found / scanned - 1.0).abs() < 1e-7,
                "rho {rho}: {found} against {scanned}"
            );
            // The largest element falls short by far more (3.7e-4 at rho 90, 6.5e-5 at 137).
            assert!(
                element_max < scanned * (1.0 - 1e-5),
                "rho {rho}: {element_max} against {scanned}"
            );
        }
    }
}
