//! The builtin walking cycle (docs/model.md section 9): a smooth, periodic stand-in for an in vivo
//! hip load record, with analytic angle rates.

use super::{GaitSample, GaitSignal, LoadSpec};
use crate::math::PortableMath;
use crate::params::{LoadConvention, LoadFrame, Side};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Period of the builtin walking cycle, s.
pub const WALKING_PERIOD: f64 = 1.1;

/// The builtin walking cycle for one hip. The load is the drive F_f of Eq. 35 in the pelvis
/// frame; for a left hip it is emitted mirrored (Z -> -Z), as a left hip's record would be,
/// so that the one conversion in [`super::conventions`] applies to it like to any file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuiltinWalking {
    /// Body weight that scales the %BW magnitude, N.
    pub body_weight: f64,
    /// The hip whose record is emitted.
    pub side: Side,
}

/// A term of the periodic bump whose `z^2` exceeds a larger term's by more than this is below
/// `exp(-40) < 2^-57` of it: below an eighth of that term's last unit even with two such terms
/// added together and `exp`'s two units of error, so that adding it cannot change the sum's
/// bits.
const NEGLIGIBLE_Z2_GAP: f64 = 40.0;

/// The periodic bump `sum over u = s-1, s, s+1 of exp(-((u - c)/w)^2)`, 1, summed in that order.
/// A term [`NEGLIGIBLE_Z2_GAP`] below the smallest term kept is not evaluated: the result is bit
/// for bit the three-term sum, with one or two exponentials instead of three (the terms lie
/// `1/w >= 10` apart in `z`, so the farthest one is always left out).
fn periodic_bump(s: f64, centre: f64, width: f64) -> f64 {
    let z2 = [s - 1.0, s, s + 1.0].map(|u| {
        let z = (u - centre) / width;
        z * z
    });
    // The terms from the largest (smallest z^2) down; each is kept while it is within the gap
    // of the last one kept.
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| z2[a].total_cmp(&z2[b]));
    let mut kept = [false; 3];
    let mut last_kept = z2[order[0]];
    for &k in &order {
        if z2[k] <= last_kept + NEGLIGIBLE_Z2_GAP {
            kept[k] = true;
            last_kept = z2[k];
        }
    }
    (0..3).filter(|&k| kept[k]).map(|k| (-z2[k]).exp_p()).sum()
}

impl BuiltinWalking {
    /// Load magnitude in percent of body weight at cycle phase `s` in [0, 1), %BW.
    pub fn load_percent_bw(s: f64) -> f64 {
        25.0 + 205.0 * periodic_bump(s, 0.15, 0.06)
            + 190.0 * periodic_bump(s, 0.48, 0.07)
            + 125.0 * periodic_bump(s, 0.32, 0.10)
    }

    /// Unit drive direction for a right hip in the pelvis frame at phase `s`, 1.
    pub fn drive_direction(s: f64) -> Vector3<f64> {
        let c = (TAU * s).cos_p();
        Vector3::new(0.12 * c, 0.94, -0.31 + 0.03 * c).normalize()
    }

    /// Phase `s = (t mod T)/T` of time `t`, 1.
    pub fn phase(t: f64) -> f64 {
        t.rem_euclid(WALKING_PERIOD) / WALKING_PERIOD
    }
}

impl GaitSignal for BuiltinWalking {
    fn sample(&self, t: f64) -> GaitSample {
        let s = Self::phase(t);
        let (sin, cos) = (TAU * s).sin_cos_p();
        let magnitude = Self::load_percent_bw(s) * 0.01 * self.body_weight;
        let mut load = Vector3::new(0.12 * cos, 0.94, -0.31 + 0.03 * cos).normalize() * magnitude;
        if self.side == Side::Left {
            load.z = -load.z;
        }
        let deg = std::f64::consts::PI / 180.0;
        // d/dt = (1/T) d/ds and d/ds cos(2 pi s) = -2 pi sin(2 pi s).
        let rate = TAU / WALKING_PERIOD * deg;
        // rotation: -4 + 6 cos 2 pi (s - 0.5) = -4 - 6 cos 2 pi s.
        GaitSample {
            load,
            angles: [
                (3.5 + 21.5 * cos) * deg,
                (1.5 + 5.5 * sin) * deg,
                (-4.0 - 6.0 * cos) * deg,
            ],
            rates: [-21.5 * sin * rate, 5.5 * cos * rate, 6.0 * sin * rate],
        }
    }

    fn load_spec(&self) -> LoadSpec {
        LoadSpec {
            convention: LoadConvention::Drive,
            frame: LoadFrame::Pelvis,
        }
    }

    fn clone_box(&self) -> Box<dyn GaitSignal> {
        Box::new(*self)
    }

    fn period(&self) -> Option<f64> {
        Some(WALKING_PERIOD)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BW: f64 = 85.0 * 9.81;

    /// The three-term sum, every term evaluated.
    fn every_term(s: f64, centre: f64, width: f64) -> f64 {
        [s - 1.0, s, s + 1.0]
            .iter()
            .map(|u| {
                let z = (u - centre) / width;
                (-z * z).exp_p()
            })
            .sum()
    }

    #[test]
    fn the_bump_leaves_out_only_terms_that_cannot_change_its_bits() {
        let mut left_out = 0;
        for k in 0..200_000 {
            let s = k as f64 / 200_000.0;
            for (centre, width) in [(0.15, 0.06), (0.48, 0.07), (0.32, 0.10)] {
                let (fast, full) = (periodic_bump(s, centre, width), every_term(s, centre, width));
                assert_eq!(
                    fast.to_bits(),
                    full.to_bits(),
                    "s {s}, centre {centre}: {fast:e} against {full:e}"
                );
                let z2 = |u: f64| ((u - centre) / width).powi(2);
                let smallest = z2(s - 1.0).min(z2(s)).min(z2(s + 1.0));
                left_out += [s - 1.0, s, s + 1.0]
                    .iter()
                    .filter(|&&u| z2(u) > smallest + 40.0)
                    .count();
            }
        }
        // At least the farthest term of each bump is left out, and the middle one often.
        assert!(left_out > 2 * 3 * 200_000 / 2, "{left_out} terms left out");
    }

    #[test]
    fn load_humps_match_model_md() {
        // docs/model.md section 9: 237.2 %BW at s = 0.152, 151 at 0.32, 225 at 0.48, swing 25.
        let peak = (0..=100_000)
            .map(|i| BuiltinWalking::load_percent_bw(i as f64 / 100_000.0))
            .fold(0.0, f64::max);
        assert!((peak - 237.2).abs() < 0.05, "{peak}");
        assert!((peak * 0.01 * BW - 1977.9).abs() < 0.5);
        assert!((BuiltinWalking::load_percent_bw(0.32) - 151.0).abs() < 1.0);
        assert!((BuiltinWalking::load_percent_bw(0.48) - 225.0).abs() < 1.0);
        assert!((BuiltinWalking::load_percent_bw(0.8) - 25.0).abs() < 0.01);
    }

    #[test]
    fn cycle_is_periodic_and_smooth_across_the_seam() {
        let walk = BuiltinWalking {
            body_weight: BW,
            side: Side::Right,
        };
        let a = walk.sample(1e-9);
        let b = walk.sample(WALKING_PERIOD - 1e-9);
        assert!((a.load - b.load).norm() < 1e-5);
        for k in 0..3 {
            assert!((a.angles[k] - b.angles[k]).abs() < 1e-7);
        }
    }

    #[test]
    fn angle_ranges_and_rates_match_the_analytic_derivative() {
        let walk = BuiltinWalking {
            body_weight: BW,
            side: Side::Right,
        };
        let deg = std::f64::consts::PI / 180.0;
        let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
        for i in 0..1100 {
            let t = i as f64 * 1e-3;
            let g = walk.sample(t);
            let h = 1e-6;
            let (p, m) = (walk.sample(t + h), walk.sample(t - h));
            for k in 0..3 {
                lo[k] = lo[k].min(g.angles[k]);
                hi[k] = hi[k].max(g.angles[k]);
                let fd = (p.angles[k] - m.angles[k]) / (2.0 * h);
                assert!((fd - g.rates[k]).abs() < 1e-6, "angle {k} at t = {t}");
            }
        }
        let expect = [(-18.0, 25.0), (-4.0, 7.0), (-10.0, 2.0)];
        for k in 0..3 {
            assert!((lo[k] / deg - expect[k].0).abs() < 1e-3, "{k}");
            assert!((hi[k] / deg - expect[k].1).abs() < 1e-3, "{k}");
        }
    }

    #[test]
    fn drive_points_superior_and_medial() {
        let walk = BuiltinWalking {
            body_weight: BW,
            side: Side::Right,
        };
        let g = walk.sample(0.15 * WALKING_PERIOD);
        assert!(g.load.y > 0.0 && g.load.z < 0.0 && g.load.x > 0.0);
        let left = BuiltinWalking {
            body_weight: BW,
            side: Side::Left,
        }
        .sample(0.3);
        let right = walk.sample(0.3);
        assert_eq!(left.load.z, -right.load.z);
        assert_eq!(left.angles, right.angles);
    }
}
