//! The elastic-foundation force on the liner that exists: the contact patch, a spherical cap
//! of half-angle `psi_max` about the normal `n`, cut by the cup's rim (docs/model.md section
//! 2, "The rim").
//!
//! The liner covers the directions `u` with `u . p >= cos(theta_o)` (pole `p`, opening angle
//! `theta_o`). In the patch's own polar coordinates `(psi, phi)` about `n`, with `p = cos(beta)
//! n + sin(beta) e1`, the ring of directions at angle `psi` lies on the liner where
//! `cos(phi) >= q(psi) = (cos(theta_o) - cos(psi) cos(beta)) / (sin(psi) sin(beta))`: all of it
//! for `psi <= theta_o - beta`, none for `psi <= beta - theta_o`, and `|phi| <= phi_0 =
//! acos(q)` in between. The ring's share of the force integrates in closed form over `phi`
//! (`2 phi_0` along `n`, `2 sin(phi_0)` along `e1`), which leaves one integral over `psi`:
//!
//! ```text
//! F = -R^2 int P(psi) sin(psi) [2 phi_0 cos(psi) n + 2 sin(phi_0) sin(psi) e1] dpsi
//! ```
//!
//! (Eq. 15 is the case `phi_0 = pi` everywhere: `F = -H n`.) When the centre lies on the liner
//! the full rings below the cut are taken from the closed form, `F = -H n` minus the missing
//! part of the cut rings, so that the quadrature spans only the cut rings, from
//! `psi_cut = |theta_o - beta|` to `psi_max`. There `phi_0` has a square-root end at `psi_cut`;
//! the substitution `psi = psi_cut + (psi_max - psi_cut) t^2` makes the integrand smooth in `t`,
//! and a Gauss-Legendre rule of [`RIM_NODES`] nodes integrates it to about 1e-13 relative
//! (tested against an independent quadrature about the pole: at most 1.3e-13 over cuts from a
//! sliver to past half; 12 nodes give 7.5e-11, 20 nodes round-off).
//!
//! The rim itself carries nothing beyond the truncated foundation: the liner's edge is taken as
//! sharp, with no chamfer and no stress concentration at the edge.

use super::quadrature::gauss_legendre;
use super::ContactLaw;
use crate::math::PortableMath;
use nalgebra::Vector3;

/// Number of Gauss-Legendre nodes of the quadrature over the cut rings, 1.
pub const RIM_NODES: usize = 16;

/// The liner's extent as the contact sees it: the cup pole and the opening angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rim {
    /// Unit vector to the cup pole `p`, in the frame of the head's position, 1.
    pub pole: Vector3<f64>,
    /// Opening angle `theta_o` of the bearing surface about the pole, rad.
    pub opening_angle: f64,
    /// `cos(theta_o)`, 1.
    pub cos_opening: f64,
}

/// The elastic force of a patch on the liner, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimForce {
    /// Elastic force of the liner on the head, N (the vector of Eq. 15 over the liner).
    pub force: Vector3<f64>,
    /// `H(delta)`, the magnitude of Eq. 15's force over the whole patch, N: what the missing
    /// liner's share is measured against.
    pub whole: f64,
    /// Whether the rim cuts the patch.
    pub cut: bool,
}

impl Rim {
    /// The rim of a cup with pole `pole` (unit) and opening angle `opening_angle` (rad).
    pub fn new(pole: Vector3<f64>, opening_angle: f64) -> Rim {
        let (_, cos_opening) = opening_angle.sin_cos_p();
        Rim {
            pole,
            opening_angle,
            cos_opening,
        }
    }

    /// Whether the cap of half-angle `psi_max` about the unit normal `n` lies on the liner:
    /// `beta + psi_max <= theta_o`, tested as `cos(beta + psi_max) >= cos(theta_o)` without
    /// inverse trigonometry. `one_minus_cos` is `1 - cos(psi_max)` ([`ContactLaw`], Eq. 10).
    pub fn holds_cap(&self, n: &Vector3<f64>, one_minus_cos: f64) -> bool {
        let cos_beta = n.dot(&self.pole);
        let sin_beta = (1.0 - cos_beta * cos_beta).max(0.0).sqrt();
        let cos_psi = 1.0 - one_minus_cos;
        let sin_psi = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
        // beta + psi_max beyond pi cannot be inside a cup of opening below pi.
        cos_beta * cos_psi - sin_beta * sin_psi >= self.cos_opening && cos_beta + cos_psi > 0.0
    }

    /// The elastic force of the patch at penetration `delta` (m) along the unit normal `n` on
    /// the liner, N: `-H(delta) n` (Eq. 15) when the rim does not cut the patch, bit for bit,
    /// and the cut-cap integral of the module docs when it does.
    pub fn elastic_force(&self, law: &ContactLaw, delta: f64, n: &Vector3<f64>) -> RimForce {
        if delta <= 0.0 || self.holds_cap(n, law.one_minus_cos_half_angle(delta)) {
            let whole = law.elastic_force(delta);
            return RimForce {
                force: -*n * whole,
                whole,
                cut: false,
            };
        }
        self.cut_force(law, delta, n)
    }

    /// The elastic force of a patch at penetration `delta` (m) along the unit normal `n` that
    /// the rim cuts ([`Rim::holds_cap`] false), N: the integral of the module docs.
    pub fn cut_force(&self, law: &ContactLaw, delta: f64, n: &Vector3<f64>) -> RimForce {
        let cos_beta = n.dot(&self.pole).clamp(-1.0, 1.0);
        let sin_beta = (1.0 - cos_beta * cos_beta).max(0.0).sqrt();
        let beta = sin_beta.atan2_p(cos_beta);
        let psi_max = law.half_angle(delta);
        let centre_on_liner = beta < self.opening_angle;
        let psi_cut = (self.opening_angle - beta).abs().min(psi_max);
        // e1: the direction towards the pole in the plane normal to n.
        let e1 = if sin_beta > 0.0 {
            (self.pole - *n * cos_beta) / sin_beta
        } else {
            Vector3::zeros()
        };
        let span = psi_max - psi_cut;
        // The nodes' terms a pass at a time: the passes of plain arithmetic (square roots and
        // divisions among it) vectorise, with the same correctly rounded operations and so the
        // same bits as one node at a time, and the trigonometric calls stay two per node.
        let (mut psi, mut jacobian) = ([0.0; RIM_NODES], [0.0; RIM_NODES]);
        for ((psi, jacobian), (t, w)) in psi.iter_mut().zip(&mut jacobian).zip(GAUSS_LEGENDRE_RIM.iter()) {
            // t in [0, 1]: psi = psi_cut + span t^2, dpsi = 2 span t dt.
            *psi = psi_cut + span * t * t;
            *jacobian = 2.0 * span * t * w;
        }
        // One sine and cosine of the half angle per node: sin psi = 2 s c, cos psi = 1 - 2 s^2 and
        // the chord |u - n|^2 = 4 s^2.
        let (mut sin_psi, mut cos_psi, mut chord2) = ([0.0; RIM_NODES], [0.0; RIM_NODES], [0.0; RIM_NODES]);
        for k in 0..RIM_NODES {
            let (s, c) = (0.5 * psi[k]).sin_cos_p();
            sin_psi[k] = 2.0 * s * c;
            cos_psi[k] = 1.0 - 2.0 * s * s;
            chord2[k] = 4.0 * s * s;
        }
        let (mut pressure, mut q) = ([0.0; RIM_NODES], [0.0; RIM_NODES]);
        if delta > 0.0 {
            for (p, chord2) in pressure.iter_mut().zip(&chord2) {
                let (numerator, denominator) = law.compression_quotient(delta, *chord2);
                let compression = numerator / denominator;
                *p = law.stiffness * if numerator <= 0.0 { 0.0 } else { compression };
            }
        }
        for ((q, sin_psi), cos_psi) in q.iter_mut().zip(&sin_psi).zip(&cos_psi) {
            let denominator = sin_psi * sin_beta;
            let ratio = ((self.cos_opening - cos_psi * cos_beta) / denominator).clamp(-1.0, 1.0);
            *q = if denominator > 0.0 {
                ratio
            } else if cos_psi * cos_beta >= self.cos_opening {
                -1.0
            } else {
                1.0
            };
        }
        let missing = if centre_on_liner {
            2.0 * std::f64::consts::PI
        } else {
            0.0
        };
        let (mut along_n, mut along_e1) = (0.0, 0.0);
        for k in 0..RIM_NODES {
            let phi_0 = q[k].acos_p();
            let sin_phi_0 = (1.0 - q[k] * q[k]).max(0.0).sqrt();
            let ring = pressure[k] * sin_psi[k] * jacobian[k];
            along_n += ring * (2.0 * phi_0 - missing) * cos_psi[k];
            along_e1 += ring * 2.0 * sin_phi_0 * sin_psi[k];
        }
        let r2 = law.cup_radius * law.cup_radius;
        let whole = law.elastic_force(delta);
        let full = if centre_on_liner { whole } else { 0.0 };
        RimForce {
            force: -*n * (full + r2 * along_n) - e1 * (r2 * along_e1),
            whole,
            cut: true,
        }
    }
}

/// Gauss-Legendre nodes and weights on [0, 1], [`RIM_NODES`] of them.
static GAUSS_LEGENDRE_RIM: std::sync::LazyLock<[(f64, f64); RIM_NODES]> = std::sync::LazyLock::new(|| {
    let mut rule = [(0.0, 0.0); RIM_NODES];
    for (node, (x, w)) in rule.iter_mut().zip(gauss_legendre(RIM_NODES)) {
        *node = (0.5 * (1.0 - x), 0.5 * w);
    }
    rule
});

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    fn law() -> ContactLaw {
        ContactLaw::from_params(&Params::default())
    }

    /// Double-exponential (tanh-sinh) quadrature of `f` over [a, b]: exact to near machine
    /// precision for integrands with square-root ends.
    fn tanh_sinh(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let (h, half) = (1.0 / 64.0, std::f64::consts::FRAC_PI_2);
        let (mid, radius) = (0.5 * (a + b), 0.5 * (b - a));
        let mut sum = 0.0;
        for k in -400..=400 {
            let t = k as f64 * h;
            let s = half * t.sinh();
            let x = s.tanh();
            let w = half * t.cosh() / (s.cosh() * s.cosh());
            if w < 1e-300 || (1.0 - x.abs()) < 1e-16 {
                continue;
            }
            sum += w * f(mid + radius * x);
        }
        sum * h * radius
    }

    /// The elastic force over the liner by a second, independent route: coordinates about the
    /// cup pole (polar angle theta from the pole, azimuth chi from the plane of pole and n),
    /// where the liner is exactly theta <= theta_o and the patch the azimuths with
    /// u . n >= cos(psi_max); Gauss-Legendre in chi, tanh-sinh in theta.
    fn brute_force(law: &ContactLaw, delta: f64, beta: f64, opening: f64) -> Vector3<f64> {
        let psi_max = law.half_angle(delta);
        let (sb, cb) = beta.sin_cos();
        let cos_psi_max = psi_max.cos();
        // Its own rule in chi, on [0, 1], of twice the nodes of the one under test.
        let rule: Vec<(f64, f64)> = gauss_legendre(32)
            .into_iter()
            .map(|(x, w)| (0.5 * (1.0 - x), 0.5 * w))
            .collect();
        // Frame: pole p = z, n = (sin beta, 0, cos beta).
        let n = Vector3::new(sb, 0.0, cb);
        let ring = |theta: f64| -> Vector3<f64> {
            let (st, ct) = theta.sin_cos();
            let r = if st * sb > 0.0 {
                ((cos_psi_max - ct * cb) / (st * sb)).clamp(-1.0, 1.0)
            } else if ct * cb >= cos_psi_max {
                -1.0
            } else {
                1.0
            };
            let chi_0 = r.acos();
            let mut total = Vector3::zeros();
            for (t, w) in &rule {
                for half in [0.5 * t, 0.5 + 0.5 * t] {
                    let chi = chi_0 * half;
                    let u = Vector3::new(st * chi.cos(), st * chi.sin(), ct);
                    let cos_psi = u.dot(&n).clamp(-1.0, 1.0);
                    let chord2 = 2.0 * (1.0 - cos_psi);
                    let p = law.stiffness * law.compression_from_chord2(delta, chord2);
                    // Both signs of chi: the sideways parts cancel.
                    total += Vector3::new(u.x, 0.0, u.z) * (2.0 * p * st * 0.5 * w * chi_0);
                }
            }
            total
        };
        let lo = (beta - psi_max).max(0.0);
        let hi = (beta + psi_max).min(opening);
        let mut cuts = vec![lo];
        if psi_max - beta > lo && psi_max - beta < hi {
            cuts.push(psi_max - beta);
        }
        cuts.push(hi);
        let r2 = law.cup_radius * law.cup_radius;
        let mut force = Vector3::zeros();
        for pair in cuts.windows(2) {
            if pair[1] <= pair[0] {
                continue;
            }
            for axis in [0, 2] {
                force[axis] -= r2 * tanh_sinh(&|theta| ring(theta)[axis], pair[0], pair[1]);
            }
        }
        force
    }

    fn ours(law: &ContactLaw, delta: f64, beta: f64, opening: f64) -> RimForce {
        let rim = Rim::new(Vector3::z(), opening);
        let n = Vector3::new(beta.sin(), 0.0, beta.cos());
        rim.elastic_force(law, delta, &n)
    }

    #[test]
    fn the_brute_force_quadrature_gives_the_closed_form_on_a_whole_cap() {
        let law = law();
        for (delta, beta) in [(2e-6, 0.3), (10e-6, 0.0), (40e-6, 0.2)] {
            let f = brute_force(&law, delta, beta, 1.5 * std::f64::consts::FRAC_PI_2 + 0.5);
            let h = law.elastic_force(delta);
            let n = Vector3::new(beta.sin(), 0.0, beta.cos());
            assert!((f + n * h).norm() <= 1e-10 * h, "delta {delta:e}: {f:?} against {h}");
        }
    }

    #[test]
    fn a_cut_cap_matches_the_brute_force_quadrature_from_a_sliver_to_past_half() {
        let law = law();
        let opening = std::f64::consts::FRAC_PI_2;
        for delta in [3e-6, 12e-6, 30e-6] {
            let psi_max = law.half_angle(delta);
            // From a sliver of the cap beyond the rim to its centre beyond the rim.
            for cut in [0.01, 0.1, 0.3, 0.5, 0.7, 0.95, 1.2, 1.6] {
                let beta = opening - psi_max + cut * psi_max;
                let r = ours(&law, delta, beta, opening);
                assert!(r.cut);
                let b = brute_force(&law, delta, beta, opening);
                let error = (r.force - b).norm() / b.norm();
                assert!(
                    error <= 1e-12,
                    "delta {delta:e}, cut {cut}: {error:e} ({:?} against {b:?})",
                    r.force
                );
            }
        }
    }

    #[test]
    fn a_cap_inside_the_cup_keeps_the_closed_form_bit_for_bit_and_the_cut_is_continuous() {
        let law = law();
        let opening = std::f64::consts::FRAC_PI_2;
        let delta = 12e-6;
        let psi_max = law.half_angle(delta);
        let inside = ours(&law, delta, opening - psi_max - 1e-9, opening);
        let n = Vector3::new((opening - psi_max - 1e-9).sin(), 0.0, (opening - psi_max - 1e-9).cos());
        assert!(!inside.cut);
        assert_eq!(inside.force, -n * law.elastic_force(delta));
        let just_cut = ours(&law, delta, opening - psi_max + 1e-9, opening);
        assert!(just_cut.cut);
        let jump = (just_cut.force - inside.force).norm() / inside.force.norm();
        assert!(jump < 1e-8, "the force jumps by {jump:e} where the rim starts to cut");
    }

    #[test]
    fn the_cut_force_falls_with_the_lost_part_and_turns_away_from_the_pole() {
        let law = law();
        let opening = std::f64::consts::FRAC_PI_2;
        let delta = 12e-6;
        let psi_max = law.half_angle(delta);
        let h = law.elastic_force(delta);
        let mut last = h;
        for cut in [0.2, 0.5, 1.0, 1.5] {
            let beta = opening - psi_max + cut * psi_max;
            let f = ours(&law, delta, beta, opening).force;
            assert!(f.norm() < last, "cut {cut}: {} not below {last}", f.norm());
            last = f.norm();
            // The liner left is on the pole's side of the patch: it pushes the head away from
            // the pole, out of the cup's opening.
            let n = Vector3::new(beta.sin(), 0.0, beta.cos());
            let towards_pole = (Vector3::z() - n * beta.cos()).normalize();
            assert!(f.dot(&towards_pole) < 0.0, "cut {cut}: {f:?}");
        }
        // The centre on the rim: the rim's great circle through n halves every ring, so the
        // part along n is exactly half of Eq. 15's force.
        let n = Vector3::new(opening.sin(), 0.0, opening.cos());
        let half = ours(&law, delta, opening, opening).force;
        assert!(
            (half.dot(&n) + 0.5 * h).abs() <= 1e-12 * h,
            "{} against {}",
            half.dot(&n),
            -0.5 * h
        );
        // The whole cap beyond the rim: nothing.
        let gone = ours(&law, delta, opening + psi_max * 1.0001, opening).force;
        assert_eq!(gone.norm(), 0.0);
    }
}
