//! Cross-shear from the 2x2 orientation tensor `T = sum w d d^T` (docs/model.md section 5,
//! Eqs. 30-31): `CS = lambda_min / trace`, the PMO along the `lambda_max` eigenvector.

use crate::math::PortableMath;
use serde::{Deserialize, Serialize};

/// A symmetric 2x2 tensor `[[xx, xy], [xy, yy]]` in the cup's tangent frame (e1, e2).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct OrientationTensor {
    /// `sum w dx^2`.
    pub xx: f64,
    /// `sum w dx dy`.
    pub xy: f64,
    /// `sum w dy^2`.
    pub yy: f64,
}

impl OrientationTensor {
    /// Adds a sample of weight `w` sliding along the unit direction `(dx, dy)`.
    pub fn add(&mut self, w: f64, dx: f64, dy: f64) {
        self.xx += w * dx * dx;
        self.xy += w * dx * dy;
        self.yy += w * dy * dy;
    }

    /// Adds `scale` times another tensor.
    pub fn add_scaled(&mut self, other: &OrientationTensor, scale: f64) {
        self.xx += scale * other.xx;
        self.xy += scale * other.xy;
        self.yy += scale * other.yy;
    }

    /// This tensor, given in an element's tangent frame (e_theta, e_phi), in the cup frame
    /// (e1, e2) at the element's azimuth `(sin, cos)`: a direction at angle alpha from e_theta
    /// has the angle `phi + alpha` there (docs/model.md section 1), so `T' = R(phi) T R(phi)^T`.
    #[inline]
    pub fn turned(&self, (sp, cp): (f64, f64)) -> OrientationTensor {
        OrientationTensor {
            xx: cp * cp * self.xx - 2.0 * sp * cp * self.xy + sp * sp * self.yy,
            xy: sp * cp * (self.xx - self.yy) + (cp * cp - sp * sp) * self.xy,
            yy: sp * sp * self.xx + 2.0 * sp * cp * self.xy + cp * cp * self.yy,
        }
    }

    /// Trace, the total weight `sum w`.
    pub fn trace(&self) -> f64 {
        self.xx + self.yy
    }

    /// Smaller eigenvalue: `sum w sin^2(phi_f - PMO)`.
    #[inline]
    pub fn lambda_min(&self) -> f64 {
        let half = 0.5 * (self.xx - self.yy);
        (0.5 * self.trace() - (half * half + self.xy * self.xy).sqrt()).max(0.0)
    }

    /// Cross-shear ratio `CS = lambda_min / trace` (Eq. 31 at the PMO), 1 (0 with no weight).
    pub fn cross_shear(&self) -> f64 {
        self.cross_shear_from(self.lambda_min())
    }

    /// The cross-shear ratio given this tensor's `lambda_min` (computed once by the caller).
    #[inline]
    pub fn cross_shear_from(&self, lambda_min: f64) -> f64 {
        let trace = self.trace();
        if trace > 0.0 {
            (lambda_min / trace).min(0.5)
        } else {
            0.0
        }
    }

    /// Principal molecular orientation: the angle of the `lambda_max` eigenvector from e1
    /// towards e2, in (-pi/2, pi/2], rad (Eq. 30).
    pub fn pmo_angle(&self) -> f64 {
        let angle = 0.5 * (2.0 * self.xy).atan2_p(self.xx - self.yy);
        if angle <= -std::f64::consts::FRAC_PI_2 {
            angle + std::f64::consts::PI
        } else {
            angle
        }
    }
}

/// An element's orientation tensor from its sums `sum P ds`, `sum P ds dx^2` and
/// `sum P ds dx dy` (N/m), in its own tangent frame (e_theta, e_phi): `yy` is the trace
/// `sum P ds` less `xx` (at least 0 after round-off).
#[inline(always)]
pub fn element_tensor(pressure_distance: f64, xx: f64, xy: f64) -> OrientationTensor {
    OrientationTensor {
        xx,
        xy,
        yy: (pressure_distance - xx).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    /// Eq. 31 written from the samples: CS(phi) = sum w sin^2(phi_f - phi) / sum w.
    fn cs_scan(samples: &[(f64, f64)]) -> (f64, f64) {
        let total: f64 = samples.iter().map(|(w, _)| w).sum();
        (0..1800)
            .map(|k| {
                let phi = -PI / 2.0 + (k + 1) as f64 * 0.1f64.to_radians();
                let cs = samples.iter().map(|(w, f)| w * (f - phi).sin().powi(2)).sum::<f64>() / total;
                (cs, phi)
            })
            .fold((f64::MAX, 0.0), |a, b| if b.0 < a.0 { b } else { a })
    }

    fn tensor(samples: &[(f64, f64)]) -> OrientationTensor {
        let mut t = OrientationTensor::default();
        for (w, f) in samples {
            t.add(*w, f.cos(), f.sin());
        }
        t
    }

    #[test]
    fn reciprocating_slide_has_no_cross_shear() {
        let samples: Vec<(f64, f64)> = (0..100)
            .map(|i| (1.0, if i % 2 == 0 { 0.3 } else { 0.3 + PI }))
            .collect();
        let t = tensor(&samples);
        assert!(t.cross_shear() < 1e-15);
        assert!((t.pmo_angle() - 0.3).abs() < 1e-12);
    }

    #[test]
    fn circular_slide_has_cross_shear_one_half() {
        let samples: Vec<(f64, f64)> = (0..360).map(|i| (2.5, i as f64 * TAU / 360.0)).collect();
        assert!((tensor(&samples).cross_shear() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn tensor_pmo_equals_a_scan_of_eq_31() {
        let mut rand = crate::testing::uniform(12345);
        for _ in 0..20 {
            let samples: Vec<(f64, f64)> = (0..50).map(|_| (rand(), (rand() - 0.5) * 1.6 + 0.4)).collect();
            let t = tensor(&samples);
            let (cs, phi) = cs_scan(&samples);
            // The scan's minimum is within a 0.05 deg half-step of the exact one.
            assert!((t.cross_shear() - cs).abs() < 1e-5, "{} vs {cs}", t.cross_shear());
            let mut d = t.pmo_angle() - phi;
            d -= PI * (d / PI).round();
            assert!(d.abs() < 0.06f64.to_radians(), "PMO {} vs scan {}", t.pmo_angle(), phi);
        }
    }
}
