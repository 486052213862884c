//! The batched, vectorised surface kernel against a direct evaluation of docs/model.md section 5 on
//! every element of the mesh: the contact law's own compression (Eq. 11, its chord form) less
//! the element's depth, the slip `v(q) = omega x (q - x) + x'` of the head surface projected
//! on the element's tangent frame, or the contact centre's slip turned into that frame, and
//! the seven sums. No patch search, no series, no batching: a brute-force loop over all
//! elements and samples, so the kernel's spans, series and arithmetic are all under test.

use crate::support::fuzz::Rng;
use hipwear::contact::ContactLaw;
use hipwear::params::{Params, SlidingModel};
use hipwear::surface::accumulate::{accumulate, flush, Accumulators, Batch};
use hipwear::surface::{ContactSample, CupFrame, CupMesh, KernelThreads};
use nalgebra::Vector3;

/// Walking-like samples: normals scattered about a point 20 deg off the cup pole, penetrations
/// of 5 to 30 um, head velocities and angular velocities of gait's size.
fn samples(law: &ContactLaw, cup: &CupFrame, count: usize) -> Vec<ContactSample> {
    let mut rng = Rng(11);
    let mut rand = || rng.uniform();
    let centre = (cup.pole * 20f64.to_radians().cos() + cup.e1 * 20f64.to_radians().sin()).normalize();
    (0..count)
        .map(|k| {
            let spread = Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5) * 0.4;
            let normal = (centre + spread).normalize();
            let delta = 5e-6 + 2.5e-5 * rand();
            let omega = Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5) * 4.0;
            let velocity = Vector3::new(rand() - 0.5, rand() - 0.5, rand() - 0.5) * 1e-3;
            let position = normal * (law.clearance + delta);
            // The contact centre's slip, v(R_c n).
            let slip = omega.cross(&(normal * law.cup_radius - position)) + velocity;
            ContactSample {
                time: k as f64 * 1e-4,
                weight: 1e-4,
                position,
                velocity,
                omega,
                penetration: delta,
                normal,
                normal_force: 1500.0,
                slip_velocity: slip - normal * slip.dot(&normal),
                drive: Vector3::zeros(),
                force: Vector3::zeros(),
                friction_moment: Vector3::zeros(),
            }
        })
        .collect()
}

/// A comparison: the implant, its mesh, the sliding model, the samples and, on an evolved
/// surface, each element's depth (m).
#[derive(Clone, Copy)]
struct Case<'a> {
    mesh: &'a CupMesh,
    cup: &'a CupFrame,
    law: &'a ContactLaw,
    sliding: SlidingModel,
    samples: &'a [ContactSample],
    depth: Option<&'a [f64]>,
}

/// The seven sums by brute force over every element and sample, `sum P ds dy^2` apart.
fn reference(c: &Case) -> (Accumulators, Vec<f64>) {
    let Case {
        mesh,
        cup,
        law,
        sliding,
        samples,
        depth,
    } = *c;
    let mut acc = Accumulators::new(mesh.len());
    let mut yy = vec![0.0; mesh.len()];
    for s in samples {
        let n = cup.to_cup(&s.normal);
        let (omega, x, x_dot) = (cup.to_cup(&s.omega), cup.to_cup(&s.position), cup.to_cup(&s.velocity));
        // The contact centre's slip direction as an angle in the cup's tangent plane (e1, e2),
        // measured at the centre's own azimuth (docs/model.md section 1).
        let v_c = cup.to_cup(&s.slip_velocity);
        let phi_n = n.y.atan2(n.x);
        let theta_n = n.xy().norm().atan2(n.z);
        let e_theta_n = Vector3::new(theta_n.cos() * phi_n.cos(), theta_n.cos() * phi_n.sin(), -theta_n.sin());
        let e_phi_n = Vector3::new(-phi_n.sin(), phi_n.cos(), 0.0);
        let path_angle = phi_n + v_c.dot(&e_phi_n).atan2(v_c.dot(&e_theta_n));
        for row in 0..mesh.rows() {
            for col in 0..mesh.cols() {
                let j = row * mesh.cols() + col;
                let u = mesh.direction(row, col);
                let compression =
                    law.compression_from_chord2(s.penetration, (u - n).norm_squared()) - depth.map_or(0.0, |d| d[j]);
                if compression <= 0.0 {
                    continue;
                }
                let pressure = law.stiffness * compression;
                let (theta, phi) = (mesh.row_theta[row], mesh.col_phi[col]);
                let e_theta = Vector3::new(theta.cos() * phi.cos(), theta.cos() * phi.sin(), -theta.sin());
                let e_phi = Vector3::new(-phi.sin(), phi.cos(), 0.0);
                let (speed, alpha) = match sliding {
                    SlidingModel::Kinematic => {
                        let v = omega.cross(&(u * law.cup_radius - x)) + x_dot;
                        let (vt, vp) = (v.dot(&e_theta), v.dot(&e_phi));
                        (vt.hypot(vp), vp.atan2(vt))
                    }
                    SlidingModel::ContactPath => (v_c.norm(), path_angle - phi),
                };
                let ds = speed * s.weight;
                let w = pressure * ds;
                acc.pressure_distance[j] += w;
                acc.pressure_time[j] += pressure * s.weight;
                acc.contact_time[j] += s.weight;
                acc.distance[j] += ds;
                acc.tensor_xx[j] += w * alpha.cos() * alpha.cos();
                acc.tensor_xy[j] += w * alpha.cos() * alpha.sin();
                yy[j] += w * alpha.sin() * alpha.sin();
            }
        }
    }
    (acc, yy)
}

/// The kernel's sums: samples batched as the model batches them, the batch applied on
/// `threads` threads whenever it is full.
fn kernel(c: &Case, threads: usize) -> Accumulators {
    let Case {
        mesh,
        cup,
        law,
        sliding,
        samples,
        depth,
    } = *c;
    let mut acc = Accumulators::new(mesh.len());
    let mut batch = Batch::for_mesh(mesh);
    let threads = KernelThreads::new(threads);
    for s in samples {
        accumulate(&mut batch, cup, law, sliding, s);
        if batch.is_full() {
            flush(&mut batch, &mut acc, mesh, &threads, depth);
        }
    }
    flush(&mut batch, &mut acc, mesh, &threads, depth);
    acc
}

/// The seven sums of `acc`, the tensor's `yy` given or from [`Accumulators::tensor`].
fn seven(acc: &Accumulators, yy: Option<&[f64]>) -> [Vec<f64>; 7] {
    let yy = yy.map_or_else(
        || (0..acc.tensor_xx.len()).map(|j| acc.tensor(j).yy).collect(),
        <[f64]>::to_vec,
    );
    [
        acc.pressure_distance.clone(),
        acc.pressure_time.clone(),
        acc.contact_time.clone(),
        acc.distance.clone(),
        acc.tensor_xx.clone(),
        acc.tensor_xy.clone(),
        yy,
    ]
}

/// Largest element difference of each sum relative to the sum's largest element.
fn worst_relative_difference(a: &[Vec<f64>; 7], b: &[Vec<f64>; 7]) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(p, q)| {
            let scale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(scale > 0.0, "a reference sum is zero everywhere");
            p.iter().zip(q).fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
        })
        .fold(0.0, f64::max)
}

fn check(params: Params, sliding: SlidingModel, with_depth: bool) {
    let law = ContactLaw::from_params(&params);
    let cup = CupFrame::from_params(&params);
    let mesh = CupMesh::new(params.mesh_resolution, params.cup_radius(), params.cup_opening_angle);
    let mut rng = Rng(5);
    let depth: Vec<f64> = (0..mesh.len()).map(|_| 4e-6 * rng.uniform()).collect();
    let samples = samples(&law, &cup, 150);
    let case = Case {
        mesh: &mesh,
        cup: &cup,
        law: &law,
        sliding,
        samples: &samples,
        depth: with_depth.then_some(&depth[..]),
    };
    let (expected, yy) = reference(&case);
    let touched = expected.contact_time.iter().filter(|t| **t > 0.0).count();
    assert!(touched > mesh.len() / 20, "only {touched} elements in contact");
    for threads in [1, 2] {
        let got = kernel(&case, threads);
        let worst = worst_relative_difference(&seven(&got, None), &seven(&expected, Some(&yy)));
        assert!(
            worst < 1e-12,
            "rho {}, {sliding:?}, depth {with_depth}, {threads} threads: the kernel differs from the \
             direct sums by {worst:e} of the largest element",
            params.mesh_resolution
        );
    }
}

#[test]
fn the_kernel_gives_the_direct_sums_with_the_kinematic_slip() {
    for rho in [45, 90, 121] {
        let p = Params {
            mesh_resolution: rho,
            ..Params::default()
        };
        check(p, SlidingModel::Kinematic, false);
    }
}

#[test]
fn the_kernel_gives_the_direct_sums_with_the_contact_path_slip() {
    let p = Params {
        mesh_resolution: 90,
        ..Params::default()
    };
    check(p, SlidingModel::ContactPath, false);
}

#[test]
fn the_kernel_gives_the_direct_sums_on_an_evolved_surface() {
    for sliding in [SlidingModel::Kinematic, SlidingModel::ContactPath] {
        let p = Params {
            mesh_resolution: 90,
            ..Params::default()
        };
        check(p, sliding, true);
    }
}

#[test]
fn the_kernel_gives_the_direct_sums_for_a_large_head_and_clearance() {
    // The validated extreme of Eq. 11's series: e close to 0.11 r.
    let p = Params {
        mesh_resolution: 90,
        head_diameter: 0.022,
        radial_clearance: 1.1e-3,
        ..Params::default()
    };
    check(p, SlidingModel::Kinematic, false);
}
