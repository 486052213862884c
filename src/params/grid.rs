//! The grid a run uses: `mesh_resolution` and `wear_sample_interval` as the user set them, or
//! chosen from `accuracy` by the error model of docs/accuracy.md.
//!
//! The error model bounds the discretisation error of every summary figure of the selected
//! wear law by two terms, one per axis of the grid, each quadratic in its step
//! (docs/accuracy.md, "The error model"):
//!
//! ```text
//! e_mesh <= C_MESH * (h / a)^2,          h = pi R_c / rho (element arc length, m)
//! e_time <= C_TIME * dt_w^2              the head's velocity at each interval's midpoint
//! e_time <= B_MEAN + C_MEAN * dt_w^2     its mean over each interval (`interval_mean`)
//! ```
//!
//! The midpoint velocity carries the head's vibration on the liner, faster than any sample
//! interval, into every element's slip, where the samples catch it at a phase that shifts with
//! `dt_w`: `C_TIME` is the envelope of that error. The interval mean integrates the head's
//! translation over each interval exactly and leaves out the vibration's second-order share of
//! the sliding, the bias `B_MEAN`; what remains grows smoothly with `dt_w`. With
//! `wear_sample_velocity = auto` the grid takes the scheme that needs fewer samples for the
//! target: the interval mean wherever the target leaves room above its bias.
//!
//! `a` is the contact radius of the elastic-foundation law (Eq. 15, Eq. 26) at one body
//! weight, the smallest patch of the stance phase. The constants are the largest of the study's
//! cases (`scripts/accuracy_fit.py`); each term gets half of `accuracy`. The grid depends on the
//! design and the body mass only, not on the gait, so that every activity of a mix, every
//! design of a sweep and a host-driven FMU know their grid before the first load arrives.

use super::{Params, SampleVelocity, BODY_WEIGHT_GRAVITY};
use crate::contact::ContactLaw;
use serde::{Deserialize, Serialize};

/// `mesh_resolution` of the fixed grid, taken when only `wear_sample_interval` is set, 1.
pub const USER_MESH_RESOLUTION: u32 = 360;
/// `wear_sample_interval` of the fixed grid, taken when only `mesh_resolution` is set, s.
pub const USER_WEAR_SAMPLE_INTERVAL: f64 = 1e-4;

/// Mesh constant `C_MESH` of the error model, 1: the largest `e (a/h)^2` of the study's
/// cases at `h/a` below 0.06 (docs/accuracy.md).
pub const C_MESH: f64 = 1.1;
/// Time constant `C_TIME` of the error model, 1/s^2: the largest `e / dt_w^2` of the study's
/// cases (docs/accuracy.md).
pub const C_TIME: f64 = 3300.0;
/// Bias `B_MEAN` of the interval-mean velocity, 1: the largest error of the study's cases at
/// `dt_w` up to 5e-4 s (docs/accuracy.md).
pub const B_MEAN: f64 = 1.8e-4;
/// Time constant `C_MEAN` of the interval-mean velocity, 1/s^2: the largest `(e - B_MEAN) /
/// dt_w^2` of the study's cases (docs/accuracy.md).
pub const C_MEAN: f64 = 950.0;
/// Load at which the reference patch radius `a` is taken, body weights.
pub const REFERENCE_LOAD_BW: f64 = 1.0;

/// Coarsest and finest mesh resolution the rule chooses, 1.
pub const CHOSEN_MESH_RANGE: (u32, u32) = (24, 720);
/// Shortest and longest wear sample interval the rule chooses, s.
pub const CHOSEN_INTERVAL_RANGE: (f64, f64) = (1e-5, 2e-3);

/// Who chose the grid (the summary's `parameters.grid_chosen_by`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridChosenBy {
    /// Both `mesh_resolution` and `wear_sample_interval` were 0: chosen from `accuracy`.
    Accuracy,
    /// The user set at least one of them; the other, if 0, takes the fixed grid's value.
    User,
}

/// The grid of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Mesh resolution `rho`, 1.
    pub mesh_resolution: u32,
    /// Wear sample interval `dt_w`, s.
    pub wear_sample_interval: f64,
    /// The head's velocity in a wear sample's slip: never `auto`.
    pub sample_velocity: SampleVelocity,
    /// Who chose it.
    pub chosen_by: GridChosenBy,
}

/// The wear sample interval the time term allows at the error share `share` with the head's
/// velocity `velocity` (not `auto`), s (unclamped): `sqrt(share / C_TIME)`, or
/// `sqrt((share - B_MEAN) / C_MEAN)` for the interval mean, `None` where `share` is not above
/// its bias.
pub fn interval_for(share: f64, velocity: SampleVelocity) -> Option<f64> {
    match velocity {
        SampleVelocity::IntervalMean => (share > B_MEAN).then(|| ((share - B_MEAN) / C_MEAN).sqrt()),
        _ => Some((share / C_TIME).sqrt()),
    }
}

impl Params {
    /// Whether `mesh_resolution` and `wear_sample_interval` are both left to `accuracy` (0).
    pub fn grid_from_accuracy(&self) -> bool {
        self.mesh_resolution == 0 && self.wear_sample_interval == 0.0
    }

    /// The grid these parameters run on (docs/accuracy.md, "The error model").
    pub fn grid(&self) -> Grid {
        if !self.grid_from_accuracy() {
            return Grid {
                mesh_resolution: match self.mesh_resolution {
                    0 => USER_MESH_RESOLUTION,
                    rho => rho,
                },
                wear_sample_interval: if self.wear_sample_interval == 0.0 {
                    USER_WEAR_SAMPLE_INTERVAL
                } else {
                    self.wear_sample_interval
                },
                sample_velocity: match self.wear_sample_velocity {
                    SampleVelocity::Auto => SampleVelocity::Instantaneous,
                    v => v,
                },
                chosen_by: GridChosenBy::User,
            };
        }
        let law = ContactLaw::from_params(self);
        let load = REFERENCE_LOAD_BW * self.body_mass * BODY_WEIGHT_GRAVITY;
        let a = law.contact_radius(law.penetration_for_force(load));
        let r_c = self.cup_radius();
        let share = 0.5 * self.accuracy;
        // h / a = sqrt(share / C_MESH)  =>  rho = pi R_c / h.
        let h = a * (share / C_MESH).sqrt();
        let rho = (std::f64::consts::PI * r_c / h).ceil();
        // The time term equal to share, by the scheme asked for or the one with the longer
        // interval. An interval mean asked for where its bias leaves no room is refused by
        // `Params::validate`; here it falls back to the midpoint's interval.
        let instantaneous = interval_for(share, SampleVelocity::Instantaneous).unwrap_or(0.0);
        let mean = interval_for(share, SampleVelocity::IntervalMean);
        let (sample_velocity, dt) = match (self.wear_sample_velocity, mean) {
            (SampleVelocity::Instantaneous, _) | (_, None) => (SampleVelocity::Instantaneous, instantaneous),
            (SampleVelocity::IntervalMean, Some(dt)) => (SampleVelocity::IntervalMean, dt),
            (SampleVelocity::Auto, Some(dt)) if dt > instantaneous => (SampleVelocity::IntervalMean, dt),
            (SampleVelocity::Auto, Some(_)) => (SampleVelocity::Instantaneous, instantaneous),
        };
        Grid {
            mesh_resolution: (rho as u32).clamp(CHOSEN_MESH_RANGE.0, CHOSEN_MESH_RANGE.1),
            wear_sample_interval: dt.clamp(CHOSEN_INTERVAL_RANGE.0, CHOSEN_INTERVAL_RANGE.1),
            sample_velocity,
            chosen_by: GridChosenBy::Accuracy,
        }
    }

    /// These parameters with the grid of [`Params::grid`] written in: the values a run uses.
    pub fn with_grid(mut self) -> (Params, GridChosenBy) {
        let g = self.grid();
        self.mesh_resolution = g.mesh_resolution;
        self.wear_sample_interval = g.wear_sample_interval;
        self.wear_sample_velocity = g.sample_velocity;
        (self, g.chosen_by)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_set_by_the_user_is_kept_and_the_other_axis_takes_the_fixed_grid() {
        let only_mesh = Params {
            mesh_resolution: 90,
            ..Params::default()
        };
        let g = only_mesh.grid();
        assert_eq!(
            (g.mesh_resolution, g.wear_sample_interval, g.chosen_by),
            (90, 1e-4, GridChosenBy::User)
        );
        let only_interval = Params {
            wear_sample_interval: 7e-4,
            ..Params::default()
        };
        let g = only_interval.grid();
        assert_eq!(
            (g.mesh_resolution, g.wear_sample_interval),
            (USER_MESH_RESOLUTION, 7e-4)
        );
        assert_eq!(Params::default().grid().chosen_by, GridChosenBy::Accuracy);
    }

    #[test]
    fn the_chosen_grid_meets_each_half_of_the_target_by_the_error_model() {
        for (accuracy, head, clearance) in [(1e-3, 0.028, 80e-6), (1e-4, 0.022, 300e-6), (3e-3, 0.040, 20e-6)] {
            let p = Params {
                accuracy,
                head_diameter: head,
                radial_clearance: clearance,
                ..Params::default()
            };
            let g = p.grid();
            let law = ContactLaw::from_params(&p);
            let a = law.contact_radius(law.penetration_for_force(p.body_mass * BODY_WEIGHT_GRAVITY));
            let h = std::f64::consts::PI * p.cup_radius() / f64::from(g.mesh_resolution);
            let dt = g.wear_sample_interval;
            let e_time = match g.sample_velocity {
                SampleVelocity::IntervalMean => B_MEAN + C_MEAN * dt * dt,
                _ => C_TIME * dt * dt,
            };
            let e_mesh = C_MESH * (h / a).powi(2);
            if g.mesh_resolution < CHOSEN_MESH_RANGE.1 {
                assert!(
                    e_mesh <= 0.5 * accuracy && e_mesh > 0.3 * accuracy,
                    "{accuracy} {head}: {e_mesh:e}"
                );
            }
            assert!((e_time - 0.5 * accuracy).abs() < 1e-9 * accuracy, "{e_time:e}");
        }
    }

    #[test]
    fn the_velocity_is_the_one_with_fewer_samples_and_a_grid_by_hand_keeps_the_midpoint() {
        let at = |accuracy: f64, velocity: SampleVelocity| {
            Params {
                accuracy,
                wear_sample_velocity: velocity,
                ..Params::default()
            }
            .grid()
        };
        // 1e-3: half the target leaves room above the interval mean's bias, and its interval
        // is the longer one.
        let g = at(1e-3, SampleVelocity::Auto);
        assert_eq!(g.sample_velocity, SampleVelocity::IntervalMean);
        assert!((B_MEAN + C_MEAN * g.wear_sample_interval.powi(2) - 5e-4).abs() < 1e-12);
        let midpoint = at(1e-3, SampleVelocity::Instantaneous);
        assert_eq!(midpoint.sample_velocity, SampleVelocity::Instantaneous);
        assert!(g.wear_sample_interval > midpoint.wear_sample_interval);
        assert!((C_TIME * midpoint.wear_sample_interval.powi(2) - 5e-4).abs() < 1e-12);
        // 1e-4: half the target is below the bias, so the midpoint velocity is kept.
        assert_eq!(
            at(1e-4, SampleVelocity::Auto).sample_velocity,
            SampleVelocity::Instantaneous
        );
        // A grid set by hand keeps the midpoint velocity unless the interval mean is asked for.
        let by_hand = |velocity| {
            Params {
                wear_sample_interval: 1e-4,
                wear_sample_velocity: velocity,
                ..Params::default()
            }
            .grid()
            .sample_velocity
        };
        assert_eq!(by_hand(SampleVelocity::Auto), SampleVelocity::Instantaneous);
        assert_eq!(by_hand(SampleVelocity::IntervalMean), SampleVelocity::IntervalMean);
        // The values written in are never `auto`.
        let (p, _) = Params::default().with_grid();
        assert_eq!(p.wear_sample_velocity, SampleVelocity::IntervalMean);
    }

    #[test]
    fn the_interval_mean_asked_for_below_its_bias_is_refused_in_one_sentence() {
        let p = Params {
            accuracy: 1e-4,
            wear_sample_velocity: SampleVelocity::IntervalMean,
            ..Params::default()
        };
        let e = p.validate().expect_err("the target is below the bias");
        assert_eq!(e.name, "wear_sample_velocity");
        let message = e.to_string();
        assert!(
            message.contains("accuracy 1e-4") && message.contains("bias"),
            "{message}"
        );
        assert!(!message.contains('\n'), "{message}");
        // With the interval set by hand the interval mean runs as asked.
        let by_hand = Params {
            wear_sample_interval: 5e-4,
            ..p
        };
        assert!(by_hand.validate().is_ok());
    }

    #[test]
    fn a_tighter_target_or_a_smaller_patch_gives_a_finer_grid() {
        let at = |accuracy: f64, clearance: f64| {
            Params {
                accuracy,
                radial_clearance: clearance,
                ..Params::default()
            }
            .grid()
        };
        let (coarse, fine) = (at(1e-3, 80e-6), at(1e-4, 80e-6));
        assert!(fine.mesh_resolution > coarse.mesh_resolution);
        assert!(fine.wear_sample_interval < coarse.wear_sample_interval);
        // A larger clearance is a less conforming joint: a smaller patch, more elements.
        assert!(at(1e-3, 300e-6).mesh_resolution > coarse.mesh_resolution);
        // The finest grid the rule gives stays within the mesh's limit.
        assert!(at(1e-5, 300e-6).mesh_resolution <= CHOSEN_MESH_RANGE.1);
    }
}
