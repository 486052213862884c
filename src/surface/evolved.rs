//! The elastic foundation on an evolved bearing surface (docs/multiyear.md): each element's surface lies
//! `depth_j` (its wear plus creep, m) outside the original sphere, so its spring's compression
//! is the spherical one minus the depth, and the force on the head is the sum over the patch
//! `F = -sum_j P_j A_j u_j` instead of the closed form of Eq. 15.

use super::engine::evolved_patch::{patch_sums, HeadPlacement, PatchSums};
use super::mesh::CupMesh;
use super::patch::Patch;
use crate::contact::ContactLaw;
use nalgebra::{Matrix3, Vector3};

/// The contact on the evolved surface at one head position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// Force of the cup on the head (cup frame), N.
    pub force: Vector3<f64>,
    /// `sum_j (K/Gamma) A_j u_j u_j^T` over the elements in contact: minus the Jacobian of the
    /// force in the head position, N/m.
    pub stiffness: Matrix3<f64>,
    /// Largest pressure of an element, Pa.
    pub peak_pressure: f64,
}

/// The force and stiffness of the evolved surface for the head centre at `x` (cup frame, m),
/// summed over the elements of the spherical patch only (a depth only removes contact, so an
/// element outside it never touches). An element of direction `u` is compressed by the head's
/// surface along the ray, `x.u + sqrt(R_h^2 - |x|^2 + (x.u)^2)`, less the cup radius and its
/// depth (Eq. 11 for a sphere); the sums are taken in vector lanes
/// (`src/surface/engine/evolved_patch.rs`).
pub fn surface_contact(mesh: &CupMesh, law: &ContactLaw, depth: &[f64], x: &Vector3<f64>) -> SurfaceContact {
    let mut c = SurfaceContact {
        force: Vector3::zeros(),
        stiffness: Matrix3::zeros(),
        peak_pressure: 0.0,
    };
    let e = x.norm();
    let delta = e - law.clearance;
    if delta <= 0.0 || e == 0.0 {
        return c;
    }
    let patch = Patch {
        normal: x / e,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    let head = HeadPlacement {
        centre: *x,
        reach2: law.head_radius * law.head_radius - e * e,
        cup_radius: law.cup_radius,
    };
    let PatchSums {
        compression: f,
        area_tensor: k,
        largest,
    } = patch_sums(mesh, &patch, &head, depth);
    let stiffness = law.stiffness;
    c.force = -Vector3::new(f[0], f[1], f[2]) * stiffness;
    c.stiffness = Matrix3::new(k[0], k[1], k[2], k[1], k[3], k[4], k[2], k[4], k[5]) * stiffness;
    c.peak_pressure = stiffness * largest;
    c
}

/// No equilibrium found on the evolved surface for a load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoEquilibrium {
    /// The force left unbalanced, N.
    pub residual: f64,
}

/// The head position (cup frame, m) where the evolved surface balances the load `load` (N,
/// cup frame, pushing the head into the cup): Newton on `F(x) + load = 0` from `guess`, with
/// the patch stiffness as the Jacobian and a line search that only accepts a smaller residual.
/// Where few elements touch (the stiffness is then nearly singular) or none, the head is first
/// pushed along the load by the spherical law's estimate of the missing penetration, so Newton
/// starts from the well-posed side, with many elements in contact. Converged when the residual
/// is below 1e-9 of the load (or 1e-9 N). Quasi-static: the head's inertia and the damping
/// are left out, which holds where the load changes slowly against the contact's natural
/// period (about 1e-4 s for the default implant against a walking load varying over 0.05 s).
pub fn equilibrium(
    mesh: &CupMesh,
    law: &ContactLaw,
    depth: &[f64],
    load: &Vector3<f64>,
    guess: &Vector3<f64>,
) -> Result<(Vector3<f64>, SurfaceContact), NoEquilibrium> {
    let magnitude = load.norm();
    let direction = if magnitude > 0.0 {
        load / magnitude
    } else {
        Vector3::z()
    };
    let mut x = *guess;
    if x.norm() <= law.clearance {
        x = direction * (law.clearance + law.penetration_for_force(magnitude).max(1e-9));
    }
    let mut contact = surface_contact(mesh, law, depth, &x);
    let tolerance = 1e-9 * magnitude.max(1.0);
    for _ in 0..100 {
        let residual = contact.force + load;
        if residual.norm() <= tolerance {
            return Ok((x, contact));
        }
        let supported = contact.force.norm() >= 0.25 * magnitude;
        if let Some(inverse) = contact.stiffness.try_inverse().filter(|_| supported) {
            let mut step = inverse * residual;
            let mut accepted = false;
            for _ in 0..30 {
                let trial = surface_contact(mesh, law, depth, &(x + step));
                if (trial.force + load).norm() < residual.norm() {
                    x += step;
                    contact = trial;
                    accepted = true;
                    break;
                }
                step *= 0.5;
            }
            if accepted {
                continue;
            }
        }
        // Too little support: push along the load by the spherical law's missing
        // penetration (at least 0.1 um).
        let missing = law.penetration_for_force(magnitude) - law.penetration_for_force(contact.force.norm());
        x += direction * missing.max(1e-7);
        contact = surface_contact(mesh, law, depth, &x);
    }
    Err(NoEquilibrium {
        residual: (contact.force + load).norm(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    fn setup(rho: u32) -> (CupMesh, ContactLaw) {
        let p = Params {
            mesh_resolution: rho,
            ..Params::default()
        };
        (
            CupMesh::new(rho, p.cup_radius(), p.cup_opening_angle),
            ContactLaw::from_params(&p),
        )
    }

    #[test]
    fn without_wear_the_sum_is_eq_15() {
        let (mesh, law) = setup(360);
        let depth = vec![0.0; mesh.len()];
        let n = Vector3::new(0.2, -0.3, 0.9).normalize();
        for delta in [3e-6, 1.5e-5] {
            let c = surface_contact(&mesh, &law, &depth, &(n * (law.clearance + delta)));
            let h = law.elastic_force(delta);
            assert!(
                (c.force.norm() - h).abs() < 2e-3 * h,
                "delta {delta}: {} vs {h}",
                c.force.norm()
            );
            assert!((c.force.normalize() + n).norm() < 1e-3, "the force points against n");
        }
    }

    #[test]
    fn a_uniform_depth_is_a_larger_clearance() {
        let (mesh, law) = setup(360);
        let h = 5e-6;
        let depth = vec![h; mesh.len()];
        // Worn by h everywhere: the cup of radius R_c + h, clearance c + h.
        let worn = ContactLaw {
            cup_radius: law.cup_radius + h,
            clearance: law.clearance + h,
            ..law
        };
        let n = Vector3::new(0.1, 0.2, 0.97).normalize();
        let delta = 1.2e-5;
        let x = n * (worn.clearance + delta);
        let c = surface_contact(&mesh, &law, &depth, &x);
        // Element areas are on the original sphere: scale by (R_c/(R_c + h))^2 is below 1e-3.
        let expected = worn.elastic_force(delta);
        assert!(
            (c.force.norm() - expected).abs() < 3e-3 * expected,
            "{} vs {expected}",
            c.force.norm()
        );
    }

    #[test]
    fn the_equilibrium_balances_the_load() {
        let (mesh, law) = setup(180);
        let mut depth = vec![0.0; mesh.len()];
        for (j, d) in depth.iter_mut().enumerate() {
            *d = 2e-6 * ((j % 7) as f64 / 7.0);
        }
        let load = Vector3::new(300.0, -200.0, 1800.0);
        let (x, c) = equilibrium(&mesh, &law, &depth, &load, &Vector3::zeros()).unwrap();
        assert!(
            (c.force + load).norm() < 1e-6 * load.norm(),
            "{}",
            (c.force + load).norm()
        );
        assert!(x.norm() > law.clearance);
    }

    #[test]
    fn a_deep_pocket_is_reached_from_outside_it() {
        // Worn 100 um deep within 20 deg of the load: the spherical start (its
        // penetration of about 60 um) touches nothing, and the head must travel into the pocket.
        let (mesh, law) = setup(90);
        let load = Vector3::new(200.0, -150.0, 1900.0);
        let axis = load.normalize();
        let depth: Vec<f64> = (0..mesh.len())
            .map(|j| {
                let u = mesh.direction(j / mesh.cols(), j % mesh.cols());
                if u.dot(&axis) > 20f64.to_radians().cos() {
                    1e-4
                } else {
                    0.0
                }
            })
            .collect();
        let (x, c) = equilibrium(&mesh, &law, &depth, &load, &Vector3::zeros()).unwrap();
        assert!((c.force + load).norm() < 1e-6 * load.norm());
        // Deeper than on the unworn sphere (it rests on the pocket's rim and floor).
        let unworn = law.clearance + law.penetration_for_force(load.norm());
        assert!(
            x.norm() > unworn + 1e-5,
            "the head sits in the pocket: {} vs {unworn}",
            x.norm()
        );
        // And from a start deep beyond it.
        let (_, c) = equilibrium(&mesh, &law, &depth, &load, &(axis * 4e-4)).unwrap();
        assert!((c.force + load).norm() < 1e-6 * load.norm());
    }
}
