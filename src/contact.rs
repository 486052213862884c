//! The elastic-foundation contact law of the paper (Eqs. 1-20) as pure functions, written so
//! that no digits are lost at small penetrations (docs/model.md section 2).
//!
//! Notation: head radius `r`, cup radius `R = r + c`, eccentricity `e = c + delta`.
//! Two exact rewrites remove the cancellations of the paper's forms:
//! - `1 - cos psi_max = delta (2r - delta) / (2 R e)` (Eq. 10 solved for `1 - C`);
//! - `S(psi) = [delta (2r - delta) - 4 R e sin^2(psi/2)] / [sqrt(r^2 - e^2 sin^2 psi) + R - e cos psi]`
//!   (Eq. 11 multiplied by its conjugate);
//!
//! and Eq. 15, expanded in `eps = 1 - C` and `d = -delta (2c + delta)/(2R)` (the identity
//! `R - e C = r + d` at the patch edge), becomes
//! `I = delta^2 (3rc + 2r delta - c^2 - 2c delta - delta^2) / (2 R e^2) - e eps^2 + e eps^3/3
//! + d^2 (R/2 - r)/e^2 - d^3/(3 e^2)`, with `H = 2 pi (K/Gamma) R^2 I`:
//! every term is of order `delta^2`, so the relative error stays near machine precision.

pub mod quadrature;
pub mod rim;

use crate::math::PortableMath;
use crate::params::Params;

/// Geometry and material of one implant's contact, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Head radius `R_h`, m.
    pub head_radius: f64,
    /// Cup radius `R_c = R_h + c`, m.
    pub cup_radius: f64,
    /// Radial clearance `c`, m.
    pub clearance: f64,
    /// Foundation stiffness `K / Gamma`, Pa/m (Eq. 8).
    pub stiffness: f64,
    /// Damping factor `D = (1 - c_e^2)/c_e`, 1 (Eq. 17).
    pub damping: f64,
    /// Floor of the captured impact speed, m/s (Eq. 20).
    pub reference_impact_speed: f64,
}

/// Foundation modulus `K = (1 - nu) E / ((1 + nu)(1 - 2 nu))`, Pa (Eq. 8).
pub fn foundation_modulus(youngs_modulus: f64, poisson_ratio: f64) -> f64 {
    let nu = poisson_ratio;
    (1.0 - nu) * youngs_modulus / ((1.0 + nu) * (1.0 - 2.0 * nu))
}

/// Damping factor `D = (1 - c_e^2)/c_e` of Eq. 17, 1.
pub fn damping_factor(restitution_coefficient: f64) -> f64 {
    (1.0 - restitution_coefficient * restitution_coefficient) / restitution_coefficient
}

/// Ratio of rebound to impact speed implied by Eq. 17 for an impact at or above the floor
/// speed (so `v_imp` is the impact speed itself), 1.
///
/// Along the normal, `m v dv/d delta = -H(delta) (1 + D v / v_imp)`. Dividing by
/// `1 + D v/v_imp` and integrating over the whole contact episode, the right side
/// `-integral H d delta` vanishes (in, then out to the same `delta = 0`), so with `u = v/v_imp`
/// the ratio `r = -u_out` solves `integral_1^-r u/(1 + D u) du = 0`, i.e.
/// `-r D - ln(1 - r D) = D - ln(1 + D)`: a function of `D` alone, independent of `H`, the
/// mass and the impact speed (about 0.67 for `c_e = 0.7`, not 0.7).
pub fn rebound_ratio(damping: f64) -> f64 {
    if damping <= 0.0 {
        return 1.0;
    }
    let target = damping - (1.0 + damping).ln_p();
    // g(r) = -r D - ln(1 - r D) rises monotonically from 0 on r in [0, 1/D); bisect.
    let g = |r: f64| -r * damping - (1.0 - r * damping).ln_p();
    let (mut lo, mut hi) = (0.0, (1.0 / damping).min(1.0));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl ContactLaw {
    /// The contact law of a parameter set.
    pub fn from_params(p: &Params) -> ContactLaw {
        ContactLaw {
            head_radius: p.head_radius(),
            cup_radius: p.cup_radius(),
            clearance: p.radial_clearance,
            stiffness: foundation_modulus(p.liner_youngs_modulus, p.liner_poisson_ratio) / p.liner_thickness,
            damping: damping_factor(p.restitution_coefficient),
            reference_impact_speed: p.reference_impact_speed,
        }
    }

    /// `1 - cos psi_max`, 1 (Eq. 10 rewritten; 0 for delta <= 0).
    pub fn one_minus_cos_half_angle(&self, delta: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        let e = self.clearance + delta;
        delta * (2.0 * self.head_radius - delta) / (2.0 * self.cup_radius * e)
    }

    /// Contact half-angle `psi_max`, rad (Eq. 10).
    pub fn half_angle(&self, delta: f64) -> f64 {
        // psi = 2 asin(sqrt((1 - C)/2)) keeps full precision for small angles.
        2.0 * (0.5 * self.one_minus_cos_half_angle(delta)).sqrt().min(1.0).asin_p()
    }

    /// Contact radius `a = R_c sin psi_max`, m (Eq. 26).
    pub fn contact_radius(&self, delta: f64) -> f64 {
        let eps = self.one_minus_cos_half_angle(delta);
        self.cup_radius * (eps * (2.0 - eps)).max(0.0).sqrt()
    }

    /// Spring compression `S` at a point whose direction makes the angle psi with `n`, given
    /// `chord2 = |u - n|^2 = 4 sin^2(psi/2)` of the unit vectors, m (Eq. 11; 0 outside the
    /// patch).
    pub fn compression_from_chord2(&self, delta: f64, chord2: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        let (numerator, denominator) = self.compression_quotient(delta, chord2);
        if numerator <= 0.0 {
            0.0
        } else {
            numerator / denominator
        }
    }

    /// Eq. 11's compression at `delta > 0` (m) and `chord2` as the quotient
    /// `S = numerator / denominator` (m^2 over m) of [`ContactLaw::compression_from_chord2`],
    /// which is 0 where the numerator is not positive (outside the patch). Branch-free, so that
    /// a loop over many chords vectorises.
    #[inline(always)]
    pub(crate) fn compression_quotient(&self, delta: f64, chord2: f64) -> (f64, f64) {
        let (r, big_r) = (self.head_radius, self.cup_radius);
        let e = self.clearance + delta;
        let numerator = delta * (2.0 * r - delta) - big_r * e * chord2;
        // cos psi = 1 - chord2/2, sin^2 psi = chord2 (1 - chord2/4).
        let cos_psi = 1.0 - 0.5 * chord2;
        let sin2 = chord2 * (1.0 - 0.25 * chord2);
        (numerator, (r * r - e * e * sin2).sqrt() + big_r - e * cos_psi)
    }

    /// Spring compression `S(psi)`, m (Eq. 11).
    pub fn compression(&self, delta: f64, psi: f64) -> f64 {
        let half = (0.5 * psi).sin_p();
        self.compression_from_chord2(delta, 4.0 * half * half)
    }

    /// Contact pressure `P = (K/Gamma) S(psi)`, Pa (Eqs. 8, 28).
    pub fn pressure(&self, delta: f64, psi: f64) -> f64 {
        self.stiffness * self.compression(delta, psi)
    }

    /// Peak pressure, at psi = 0: `(K/Gamma) delta`, Pa.
    pub fn peak_pressure(&self, delta: f64) -> f64 {
        self.stiffness * delta.max(0.0)
    }

    /// Elastic force `H(delta)`, N: the closed form of Eq. 15 in its cancellation-free form
    /// (module docs); 0 for delta <= 0.
    pub fn elastic_force(&self, delta: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        let (r, big_r, c) = (self.head_radius, self.cup_radius, self.clearance);
        let e = c + delta;
        let e2 = e * e;
        let eps = self.one_minus_cos_half_angle(delta);
        let d = -delta * (2.0 * c + delta) / (2.0 * big_r);
        let leading = delta * delta * (3.0 * r * c + 2.0 * r * delta - c * c - 2.0 * c * delta - delta * delta)
            / (2.0 * big_r * e2);
        let integral = leading - e * eps * eps + e * eps * eps * eps / 3.0 + d * d * (0.5 * big_r - r) / e2
            - d * d * d / (3.0 * e2);
        2.0 * std::f64::consts::PI * self.stiffness * big_r * big_r * integral
    }

    /// Penetration at which `H(delta) = force`, m (inverse of Eq. 15, by bisection on the
    /// monotone H; 0 for force <= 0).
    pub fn penetration_for_force(&self, force: f64) -> f64 {
        if force <= 0.0 {
            return 0.0;
        }
        let mut hi = 1e-9;
        while self.elastic_force(hi) < force && hi < self.head_radius {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.elastic_force(mid) < force {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Normal contact force with hysteresis damping, `f_n = H (1 + D delta_dot / v_imp)`,
    /// clamped at 0 (no adhesion), N (Eq. 17). `v_imp` is the captured impact speed (Eq. 20),
    /// floored by `reference_impact_speed` here.
    pub fn normal_force(&self, delta: f64, delta_dot: f64, impact_speed: f64) -> f64 {
        // The same arithmetic as `damping_multiplier`, in the order the closed form has
        // always used, so that a patch inside the cup keeps its bits.
        let h = self.elastic_force(delta);
        if h == 0.0 {
            return 0.0;
        }
        let v_imp = impact_speed.max(self.reference_impact_speed);
        (h * (1.0 + self.damping * delta_dot / v_imp)).max(0.0)
    }

    /// The hysteresis factor of Eq. 17, `max(0, 1 + D delta_dot / v_imp)`, 1: what multiplies
    /// the elastic force of a patch cut by the rim.
    pub fn damping_multiplier(&self, delta_dot: f64, impact_speed: f64) -> f64 {
        let v_imp = impact_speed.max(self.reference_impact_speed);
        (1.0 + self.damping * delta_dot / v_imp).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(head_diameter: f64, clearance: f64) -> ContactLaw {
        ContactLaw::from_params(&Params {
            head_diameter,
            radial_clearance: clearance,
            ..Params::default()
        })
    }

    #[test]
    fn paper_stiffness() {
        let k = foundation_modulus(0.5e9, 0.4);
        assert!((k - 0.6 * 0.5e9 / (1.4 * 0.2)).abs() < 1e-3);
        assert!((damping_factor(0.7) - 0.51 / 0.7).abs() < 1e-15);
    }

    #[test]
    fn half_angle_matches_eq_10() {
        let l = law(0.028, 80e-6);
        for delta in [1e-6, 1e-5, 1e-4] {
            let e = l.clearance + delta;
            let (r, big_r) = (l.head_radius, l.cup_radius);
            let c = (big_r * big_r - r * r + e * e) / (2.0 * big_r * e);
            assert!((l.half_angle(delta).cos() - c).abs() < 1e-12);
            // At psi_max the compression vanishes.
            let s = l.compression(delta, l.half_angle(delta));
            assert!(s.abs() < 1e-12 * delta, "{s}");
        }
    }

    #[test]
    fn compression_matches_eq_11_and_equals_delta_at_the_centre() {
        let l = law(0.028, 80e-6);
        for delta in [1e-9, 1e-7, 1e-5, 3e-4] {
            assert!((l.compression(delta, 0.0) - delta).abs() <= 1e-15 * delta);
            let p0 = l.pressure(delta, 0.0);
            assert!((p0 - l.stiffness * delta).abs() <= 1e-15 * p0);
        }
        let delta = 2e-5;
        let e = l.clearance + delta;
        let psi = 0.5 * l.half_angle(delta);
        let naive =
            e * psi.cos() + l.head_radius * (1.0 - (e / l.head_radius * psi.sin()).powi(2)).sqrt() - l.cup_radius;
        assert!((l.compression(delta, psi) - naive).abs() < 1e-13);
    }

    #[test]
    fn no_force_without_penetration_and_none_negative() {
        let l = law(0.028, 80e-6);
        assert_eq!(l.elastic_force(0.0), 0.0);
        assert_eq!(l.elastic_force(-1e-5), 0.0);
        assert_eq!(l.normal_force(-1e-6, -5.0, 1.0), 0.0);
        // Continuous at 0: H ~ delta^2.
        assert!(l.elastic_force(1e-12) < 1e-9);
        for v in [-100.0, -10.0, -1.0, 0.0, 1.0, 100.0] {
            for delta in [1e-9, 1e-6, 1e-4] {
                assert!(l.normal_force(delta, v, 1.0) >= 0.0);
            }
        }
    }

    #[test]
    fn rebound_ratio_solves_its_equation() {
        let d = damping_factor(0.7);
        let r = rebound_ratio(d);
        assert!((r - 0.67).abs() < 0.005, "{r}");
        let lhs = -r * d - (1.0 - r * d).ln();
        assert!((lhs - (d - (1.0 + d).ln())).abs() < 1e-12);
        assert_eq!(rebound_ratio(0.0), 1.0);
    }

    #[test]
    fn inverse_force_is_consistent() {
        let l = law(0.028, 80e-6);
        let delta = l.penetration_for_force(2000.0);
        assert!((l.elastic_force(delta) - 2000.0).abs() < 1e-9 * 2000.0);
    }
}
