//! What the damage of a year of service is computed from: each activity's sums and settings
//! (docs/model.md section 7), and the damage of one element after a year.

use super::accumulate::Accumulators;
use super::wear::creep_strain;
use crate::params::{CrossShearModel, Params, WearLaw};

/// What the damage figures are computed with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageSettings {
    /// `cycles_per_year * cycle_period / simulated_time`, 1 (docs/model.md section 7).
    pub year_factor: f64,
    /// Gait cycles per year of this run, 1/yr.
    pub cycles_per_year: f64,
    /// Selected wear law.
    pub wear_law: WearLaw,
    /// Constant law's factor, m^3/(N m).
    pub constant_wear_factor: f64,
    /// Element or global cross-shear.
    pub cross_shear_model: CrossShearModel,
    /// Liner thickness, m (creep = strain * thickness).
    pub liner_thickness: f64,
}

impl DamageSettings {
    /// The settings of a parameter set for a run that simulated `simulated_time` s.
    pub fn new(p: &Params, simulated_time: f64) -> DamageSettings {
        DamageSettings {
            year_factor: if simulated_time > 0.0 {
                p.cycles_per_year * p.cycle_period / simulated_time
            } else {
                0.0
            },
            cycles_per_year: p.cycles_per_year,
            wear_law: p.wear_law,
            constant_wear_factor: p.constant_wear_factor,
            cross_shear_model: p.cross_shear_model,
            liner_thickness: p.liner_thickness,
        }
    }
}

/// One activity of a year of service: a run's per-element sums and its settings.
#[derive(Debug, Clone, Copy)]
pub struct Activity<'a> {
    /// The run's per-element sums.
    pub acc: &'a Accumulators,
    /// Its settings (year factor from its own cycles per year and simulated time).
    pub settings: DamageSettings,
    /// Cross-shear ratio of its contact path (the global mode), 1.
    pub(crate) global_cross_shear: f64,
}

impl<'a> Activity<'a> {
    /// An activity from a run's sums and settings.
    pub fn new(acc: &'a Accumulators, settings: DamageSettings) -> Activity<'a> {
        Activity {
            acc,
            settings,
            global_cross_shear: acc.path_tensor.cross_shear(),
        }
    }
}

/// Checks that the activities of a mix can be combined: at least one, and the same wear law,
/// constant wear factor, cross-shear model and liner (everything but the year factor).
pub fn check_mix(activities: &[Activity]) -> Result<(), String> {
    let Some(first) = activities.first() else {
        return Err("an activity mix needs at least one activity".into());
    };
    let same = |a: &DamageSettings| {
        let f = &first.settings;
        a.wear_law == f.wear_law
            && a.constant_wear_factor == f.constant_wear_factor
            && a.cross_shear_model == f.cross_shear_model
            && a.liner_thickness == f.liner_thickness
    };
    match activities.iter().position(|a| !same(&a.settings)) {
        Some(k) => Err(format!(
            "activity {} differs from the first in its wear law, wear factor, cross-shear model or liner thickness; the activities of a mix share the implant",
            k + 1
        )),
        None => Ok(()),
    }
}

/// One element's damage after one year of service.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementDamage {
    /// Cross-shear ratio of its wear factor (in a mix, the mean over activities weighted by
    /// loaded time), 1.
    pub cross_shear: f64,
    /// Wear factor of the selected law (in a mix, its wear over its `sum P ds`), m^3/(N m).
    pub wear_factor: f64,
    /// Linear wear per year under Eq. 32, m/yr.
    pub wear_kang2008: f64,
    /// Linear wear per year under Eq. 33, m/yr.
    pub wear_kang2009: f64,
    /// Linear wear per year under the constant law, m/yr.
    pub wear_constant: f64,
    /// Linear wear per year under the selected law, m/yr.
    pub wear: f64,
    /// Creep after one year, m.
    pub creep: f64,
    /// Selected wear plus creep after one year, m.
    pub total: f64,
    /// In-contact mean pressure `sum(P dt)/sum(dt)` over the year, Pa.
    pub mean_pressure: f64,
    /// Loaded time in one year of service, s.
    pub loaded_time: f64,
    /// `sum P ds` in one year of service, N/m.
    pub work: f64,
    /// `sum ds` in one year of service, m (in contact or not, as the sums add it).
    pub distance: f64,
}

impl ElementDamage {
    /// Creep after `years` of service at this element's loaded time and mean pressure per year
    /// (Eq. 34 of the accumulated loaded time), m.
    pub fn creep_after(&self, years: f64, liner_thickness: f64) -> f64 {
        creep_strain(self.loaded_time * years, self.mean_pressure) * liner_thickness
    }
}

/// Position of a law in the `[kang2008, kang2009, constant]` arrays.
pub fn law_index(law: WearLaw) -> usize {
    match law {
        WearLaw::Kang2008 => 0,
        WearLaw::Kang2009 => 1,
        WearLaw::Constant => 2,
    }
}
