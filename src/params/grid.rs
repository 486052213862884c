//! The grid a run uses: `mesh_resolution` and `wear_sample_interval` as the user set them, or
//! chosen from `accuracy` by the error model of docs/accuracy.md.
//!
//! The error model bounds the discretisation error of every summary figure of the selected
//! wear law by two terms, one per axis of the grid, each quadratic in its step
//! (docs/accuracy.md, "The error model"):
//!
//! ```text
//! e_mesh <= C_MESH * (h / a)^2,   h = pi R_c / rho (element arc length, m)
//! e_time <= C_TIME * dt_w^2
//! ```
//!
//! `a` is the contact radius of the elastic-foundation law (Eq. 15, Eq. 26) at one body
//! weight, the smallest patch of the stance phase. The constants come from the largest of the
//! study's cases (`scripts/accuracy_fit.py`; `C_MESH` a fifth above it); each term gets half of
//! `accuracy`. The grid depends on the design and the body mass only, not on the gait, so that
//! every activity of a mix, every design of a sweep and a host-driven FMU know their grid
//! before the first load arrives.

use super::{Params, BODY_WEIGHT_GRAVITY};
use crate::contact::ContactLaw;
use serde::{Deserialize, Serialize};

/// `mesh_resolution` of the fixed grid, taken when only `wear_sample_interval` is set, 1.
pub const USER_MESH_RESOLUTION: u32 = 360;
/// `wear_sample_interval` of the fixed grid, taken when only `mesh_resolution` is set, s.
pub const USER_WEAR_SAMPLE_INTERVAL: f64 = 1e-4;

/// Mesh constant `C_MESH` of the error model, 1: the largest `e (a/h)^2` of the study's cases
/// at `h/a` below 0.06, 0.41, with a fifth more for designs outside the study
/// (docs/accuracy.md).
pub const C_MESH: f64 = 0.5;
/// Time constant `C_TIME` of the error model, 1/s^2: the largest `e / dt_w^2` of the study's
/// cases (docs/accuracy.md).
pub const C_TIME: f64 = 3300.0;
/// Load at which the reference patch radius `a` is taken, body weights.
pub const REFERENCE_LOAD_BW: f64 = 1.0;

/// Coarsest and finest mesh resolution the rule chooses, 1. The finest is the finest mesh of
/// the study's references (docs/accuracy.md), so that every grid the rule gives the study's
/// cases at 1e-4 is checked against a finer one; a target that asks for more gets the finest
/// and a warning ([`Params::grid_shortfall`]).
pub const CHOSEN_MESH_RANGE: (u32, u32) = (24, 1440);
/// Shortest and longest wear sample interval the rule chooses, s. The longest is about the
/// default accuracy's interval (3.89e-4 s): longer ones alias the head's vibration into errors
/// above 1e-3 on a cup whose patch the rim cuts all cycle (the 70/40 deg cup of the study: 1.4e-3
/// at 5e-4 s, 1.3e-2 at 1.4e-3 s; docs/accuracy.md), so a target coarser than 1e-3 coarsens the
/// mesh only.
pub const CHOSEN_INTERVAL_RANGE: (f64, f64) = (1e-5, 3.9e-4);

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
    /// Who chose it.
    pub chosen_by: GridChosenBy,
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
                chosen_by: GridChosenBy::User,
            };
        }
        // C_TIME dt_w^2 = half the target.
        let dt = (0.5 * self.accuracy / C_TIME).sqrt();
        Grid {
            mesh_resolution: (self.mesh_resolution_for_accuracy() as u32)
                .clamp(CHOSEN_MESH_RANGE.0, CHOSEN_MESH_RANGE.1),
            wear_sample_interval: dt.clamp(CHOSEN_INTERVAL_RANGE.0, CHOSEN_INTERVAL_RANGE.1),
            chosen_by: GridChosenBy::Accuracy,
        }
    }

    /// The mesh resolution whose mesh term is half of `accuracy` by the error model,
    /// `ceil(pi R_c / (a sqrt(accuracy / (2 C_MESH))))`, before [`CHOSEN_MESH_RANGE`], 1.
    fn mesh_resolution_for_accuracy(&self) -> f64 {
        let law = ContactLaw::from_params(self);
        let load = REFERENCE_LOAD_BW * self.body_mass * BODY_WEIGHT_GRAVITY;
        let a = law.contact_radius(law.penetration_for_force(load));
        // C_MESH (h / a)^2 = half the target  =>  rho = pi R_c / h.
        let h = a * (0.5 * self.accuracy / C_MESH).sqrt();
        (std::f64::consts::PI * self.cup_radius() / h).ceil()
    }

    /// The warning of a grid chosen from `accuracy` whose mesh is capped at the finest the rule
    /// chooses, so that the error model no longer promises the target: the resolution wanted
    /// and the mesh term at the cap, `accuracy / 2 (rho_wanted / rho_max)^2`. `None` for a grid
    /// set by the user or one within the range.
    pub fn grid_shortfall(&self) -> Option<String> {
        if !self.grid_from_accuracy() {
            return None;
        }
        let wanted = self.mesh_resolution_for_accuracy();
        let finest = f64::from(CHOSEN_MESH_RANGE.1);
        (wanted > finest).then(|| {
            format!(
                "accuracy {:e} asks this design for a mesh of rho {wanted} by the error model, above the finest the \
                 rule chooses ({finest}); the run uses {finest}, whose mesh term alone is {:.1e}, so the figures may \
                 miss the target (docs/accuracy.md, \"The error model\")",
                self.accuracy,
                0.5 * self.accuracy * (wanted / finest).powi(2)
            )
        })
    }

    /// These parameters with the grid of [`Params::grid`] written in: the values a run uses.
    pub fn with_grid(mut self) -> (Params, GridChosenBy) {
        let g = self.grid();
        self.mesh_resolution = g.mesh_resolution;
        self.wear_sample_interval = g.wear_sample_interval;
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
            let (e_mesh, e_time) = (C_MESH * (h / a).powi(2), C_TIME * g.wear_sample_interval.powi(2));
            if g.mesh_resolution < CHOSEN_MESH_RANGE.1 {
                assert!(
                    e_mesh <= 0.5 * accuracy && e_mesh > 0.3 * accuracy,
                    "{accuracy} {head}: {e_mesh:e}"
                );
            }
            if g.wear_sample_interval < CHOSEN_INTERVAL_RANGE.1 {
                assert!((e_time - 0.5 * accuracy).abs() < 1e-9 * accuracy, "{e_time:e}");
            } else {
                assert!(e_time < 0.5 * accuracy, "{accuracy}: {e_time:e}");
            }
        }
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
        // The finest grid the rule gives stays within the mesh's limit, and says so.
        let finest = Params {
            accuracy: 1e-5,
            radial_clearance: 300e-6,
            ..Params::default()
        };
        assert_eq!(finest.grid().mesh_resolution, CHOSEN_MESH_RANGE.1);
        let warning = finest.grid_shortfall().expect("capped");
        assert!(
            warning.starts_with("accuracy 1e-5 asks this design for a mesh of rho ")
                && warning.contains("the run uses 1440, whose mesh term alone is"),
            "{warning}"
        );
        assert_eq!(Params::default().grid_shortfall(), None);
        assert_eq!(
            Params {
                mesh_resolution: 90,
                accuracy: 1e-5,
                ..Params::default()
            }
            .grid_shortfall(),
            None,
            "a grid set by hand"
        );
        // A coarser target than the default coarsens the mesh, not the sample interval.
        let (loose, default) = (at(1e-2, 80e-6), at(1e-3, 80e-6));
        assert!(loose.mesh_resolution < default.mesh_resolution);
        assert_eq!(loose.wear_sample_interval, CHOSEN_INTERVAL_RANGE.1);
        assert!(default.wear_sample_interval < CHOSEN_INTERVAL_RANGE.1);
    }
}
