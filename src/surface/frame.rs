//! The cup's orientation and tangent frame (docs/model.md section 1).

use crate::math::PortableMath;
use crate::params::Params;
use nalgebra::Vector3;

/// The cup in the right-hip pelvis frame: its pole `p`, tangent axes `e1`, `e2` and opening
/// angle. `(e1, e2, p)` is right-handed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CupFrame {
    /// Unit vector to the cup pole, `p = -o`, 1.
    pub pole: Vector3<f64>,
    /// Pelvis X projected onto the plane normal to `p`, normalised, 1.
    pub e1: Vector3<f64>,
    /// `e2 = p x e1`, 1.
    pub e2: Vector3<f64>,
    /// Polar extent of the bearing surface about the pole, rad.
    pub opening_angle: f64,
}

impl CupFrame {
    /// The frame of radiographic inclination `RI` and anteversion `RA` (rad):
    /// opening `o = (sin RA, -cos RA cos RI, cos RA sin RI)`, pole `p = -o`.
    pub fn new(inclination: f64, anteversion: f64, opening_angle: f64) -> CupFrame {
        let (si, ci) = inclination.sin_cos_p();
        let (sa, ca) = anteversion.sin_cos_p();
        let opening = Vector3::new(sa, -ca * ci, ca * si);
        let pole = -opening;
        let x = Vector3::x();
        let mut e1 = x - pole * x.dot(&pole);
        if e1.norm() < 1e-12 {
            // The pole along X (anteversion of 90 deg): take pelvis Y instead.
            let y = Vector3::y();
            e1 = y - pole * y.dot(&pole);
        }
        let e1 = e1.normalize();
        CupFrame {
            pole,
            e1,
            e2: pole.cross(&e1),
            opening_angle,
        }
    }

    /// The frame of a parameter set.
    pub fn from_params(p: &Params) -> CupFrame {
        CupFrame::new(p.cup_inclination, p.cup_anteversion, p.cup_opening_angle)
    }

    /// Polar angle of the unit direction `u` from the pole, rad.
    pub fn polar_angle(&self, u: &Vector3<f64>) -> f64 {
        // atan2 of the tangential and polar parts keeps precision near the pole.
        u.cross(&self.pole).norm().atan2_p(u.dot(&self.pole))
    }

    /// Components of a pelvis-frame vector in the cup frame `(e1, e2, p)`.
    pub fn to_cup(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(v.dot(&self.e1), v.dot(&self.e2), v.dot(&self.pole))
    }

    /// The pelvis-frame vector of cup-frame components `(e1, e2, p)`: the inverse of
    /// [`CupFrame::to_cup`].
    pub fn to_pelvis(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.e1 * v.x + self.e2 * v.y + self.pole * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_cup_opens_inferior_lateral_and_anterior() {
        let f = CupFrame::new(45f64.to_radians(), 15f64.to_radians(), 90f64.to_radians());
        let o = -f.pole;
        assert!(o.x > 0.0 && o.y < 0.0 && o.z > 0.0);
        assert!((f.pole.norm() - 1.0).abs() < 1e-15);
        assert!(f.e1.dot(&f.pole).abs() < 1e-15 && f.e1.x > 0.0);
        assert!((f.e1.cross(&f.e2) - f.pole).norm() < 1e-15);
        assert!(f.polar_angle(&f.pole).abs() < 1e-15);
        assert!((f.polar_angle(&f.e1) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn to_pelvis_undoes_to_cup() {
        let cup = CupFrame::new(0.7, 0.3, 1.5);
        let v = Vector3::new(0.3, -1.2, 2.5);
        assert!((cup.to_pelvis(&cup.to_cup(&v)) - v).norm() < 1e-15);
    }
}
