//! The elastic foundation on an evolved bearing surface (issue 9): each element's surface lies
//! `depth_j` (its wear plus creep, m) outside the original sphere, so its spring's compression
//! is the spherical one minus the depth, and the force on the head is the sum over the patch
//! `F = -sum_j P_j A_j u_j` instead of the closed form of Eq. 15.

use super::mesh::CupMesh;
use super::patch::{inside, Patch};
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

/// Compression of the spring along the unit direction `u` for the head centre at `x` (both in
/// the cup frame), m: the head's surface along the ray, `x.u + sqrt(R_h^2 - |x|^2 + (x.u)^2)`,
/// minus the cup radius and the element's depth (Eq. 11 for a sphere).
pub fn compression(law: &ContactLaw, x: &Vector3<f64>, u: &Vector3<f64>, depth: f64) -> f64 {
    let xu = x.dot(u);
    let reach = xu
        + (law.head_radius * law.head_radius - x.norm_squared() + xu * xu)
            .max(0.0)
            .sqrt();
    reach - law.cup_radius - depth
}

/// The force and stiffness of the evolved surface for the head centre at `x` (cup frame, m),
/// summed over the elements of the spherical patch only (a depth only removes contact).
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
    let normal = x / e;
    let patch = Patch {
        normal,
        half_angle: law.half_angle(delta),
        chord2_limit: 2.0 * law.one_minus_cos_half_angle(delta),
    };
    mesh.patch_spans(&patch, |row, cols| {
        for col in cols {
            let u = mesh.direction(row, col);
            if !inside(&u, &patch) {
                continue;
            }
            let j = row * mesh.cols() + col;
            let s = compression(law, x, &u, depth[j]);
            if s > 0.0 {
                let pressure = law.stiffness * s;
                let area = mesh.area(j);
                c.force -= u * (pressure * area);
                c.stiffness += u * u.transpose() * (law.stiffness * area);
                c.peak_pressure = c.peak_pressure.max(pressure);
            }
        }
    });
    c
}

/// The head position (cup frame, m) where the evolved surface balances the load `load` (N,
/// cup frame, pushing the head into the cup): Newton on `F(x) + load = 0` from `guess`, with
/// the patch stiffness as the Jacobian. Quasi-static: the head's inertia and the damping are
/// left out, which holds where the load changes slowly against the contact's natural period
/// (about 1e-4 s for the default implant against a walking load varying over 0.05 s).
pub fn equilibrium(
    mesh: &CupMesh,
    law: &ContactLaw,
    depth: &[f64],
    load: &Vector3<f64>,
    guess: &Vector3<f64>,
) -> (Vector3<f64>, SurfaceContact) {
    let mut x = *guess;
    if x.norm() <= law.clearance {
        // Start in contact along the load, at the spherical law's penetration.
        let magnitude = load.norm();
        let n = if magnitude > 0.0 {
            load / magnitude
        } else {
            Vector3::z()
        };
        x = n * (law.clearance + law.penetration_for_force(magnitude).max(1e-9));
    }
    let mut contact = surface_contact(mesh, law, depth, &x);
    let direction = if load.norm() > 0.0 {
        load.normalize()
    } else {
        Vector3::z()
    };
    let mut reach = 1e-6;
    for _ in 0..200 {
        let residual = contact.force + load;
        if residual.norm() <= 1e-9 * load.norm().max(1.0) {
            break;
        }
        match contact.stiffness.try_inverse().filter(|_| contact.force.norm() > 0.0) {
            // In contact: Newton with the patch stiffness, halved until the residual falls
            // (a few elements in contact make a poor Jacobian).
            Some(inverse) => {
                let mut step = inverse * residual;
                for _ in 0..40 {
                    let trial = surface_contact(mesh, law, depth, &(x + step));
                    if (trial.force + load).norm() < residual.norm() {
                        x += step;
                        contact = trial;
                        break;
                    }
                    step *= 0.5;
                }
            }
            // Out of contact (a worn surface lies deeper): move along the load, doubling the
            // distance until the surface is reached.
            None => {
                x += direction * reach;
                reach *= 2.0;
                contact = surface_contact(mesh, law, depth, &x);
            }
        }
    }
    (x, contact)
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
        let (x, c) = equilibrium(&mesh, &law, &depth, &load, &Vector3::zeros());
        assert!(
            (c.force + load).norm() < 1e-6 * load.norm(),
            "{}",
            (c.force + load).norm()
        );
        assert!(x.norm() > law.clearance);
    }
}
