//! Hip rotation kinematics (docs/model.md section 1): OpenSim hip coordinates, body-fixed Z-X-Y.

use crate::math::PortableMath;
use nalgebra::{Matrix3, Vector3};

/// `R = R_femur_in_pelvis = Rz(flex) Rx(add) Ry(rot)`, from angles in rad.
pub fn femur_rotation(angles: [f64; 3]) -> Matrix3<f64> {
    let (sf, cf) = angles[0].sin_cos_p();
    let (sa, ca) = angles[1].sin_cos_p();
    let (sr, cr) = angles[2].sin_cos_p();
    let rz = Matrix3::new(cf, -sf, 0.0, sf, cf, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
    let ry = Matrix3::new(cr, 0.0, sr, 0.0, 1.0, 0.0, -sr, 0.0, cr);
    rz * rx * ry
}

/// Angular velocity of the femur in the pelvis frame, rad/s:
/// `omega = flex' z + add' Rz(flex) x + rot' Rz(flex) Rx(add) y`.
pub fn angular_velocity(angles: [f64; 3], rates: [f64; 3]) -> Vector3<f64> {
    let (sf, cf) = angles[0].sin_cos_p();
    let (sa, ca) = angles[1].sin_cos_p();
    // Rz(flex) x = (cf, sf, 0); Rz(flex) Rx(add) y = Rz(flex) (0, ca, sa) = (-sf ca, cf ca, sa).
    Vector3::new(0.0, 0.0, rates[0])
        + Vector3::new(cf, sf, 0.0) * rates[1]
        + Vector3::new(-sf * ca, cf * ca, sa) * rates[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// omega from the finite-difference rotation, `skew(omega) = R' R^T`.
    #[test]
    fn angular_velocity_matches_the_derivative_of_the_rotation() {
        let angles = [0.4, -0.2, 0.3];
        let rates = [1.5, -0.7, 2.2];
        let h = 1e-6;
        let at = |s: f64| {
            femur_rotation([
                angles[0] + s * rates[0],
                angles[1] + s * rates[1],
                angles[2] + s * rates[2],
            ])
        };
        let r_dot = (at(h) - at(-h)) / (2.0 * h);
        let skew = r_dot * at(0.0).transpose();
        let omega = angular_velocity(angles, rates);
        let from_skew = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
        assert!((omega - from_skew).norm() < 1e-8, "{omega} vs {from_skew}");
    }

    #[test]
    fn rotation_order_is_z_then_x_then_y() {
        let r = femur_rotation([std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
        let r = femur_rotation([0.0, std::f64::consts::FRAC_PI_2, 0.0]);
        assert!((r * Vector3::y() - Vector3::z()).norm() < 1e-15);
    }
}
