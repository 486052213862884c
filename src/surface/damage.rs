//! From the accumulated sums to damage (MODEL.md sections 5-7): cross-shear, wear factors,
//! linear and volumetric wear under each law, creep and total penetration, scaled to a year of
//! service by the year factor.

use super::accumulate::Accumulators;
use super::cross_shear::OrientationTensor;
use super::mesh::CupMesh;
use super::wear::{creep_strain, kang2008, kang2009, wear_factor};
use crate::params::{CrossShearModel, Params, WearLaw};

/// What the damage figures are computed with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageSettings {
    /// `cycles_per_year * cycle_period / simulated_time`, 1 (MODEL.md section 7).
    pub year_factor: f64,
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
            wear_law: p.wear_law,
            constant_wear_factor: p.constant_wear_factor,
            cross_shear_model: p.cross_shear_model,
            liner_thickness: p.liner_thickness,
        }
    }
}

/// One element's damage after one year of service.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementDamage {
    /// Cross-shear ratio used for its wear factor, 1.
    pub cross_shear: f64,
    /// Wear factor of the selected law, m^3/(N m).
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
    /// In-contact mean pressure `sum(P dt)/sum(dt)`, Pa.
    pub mean_pressure: f64,
    /// Contact time over the run, s.
    pub contact_time: f64,
}

/// The surface's figures after one year of service.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DamageFigures {
    /// Largest linear wear per year under Eq. 32, Eq. 33 and the constant law, m/yr.
    pub linear_wear: [f64; 3],
    /// Volumetric wear per year under Eq. 32, Eq. 33 and the constant law, m^3/yr.
    pub volumetric_wear: [f64; 3],
    /// Largest creep after one year, m.
    pub creep_max: f64,
    /// Largest selected wear plus creep of an element after one year, m.
    pub total_penetration_max: f64,
    /// Global cross-shear ratio, 1.
    pub cross_shear: f64,
    /// Global PMO angle in (e1, e2), rad.
    pub pmo_angle: f64,
    /// Reported wear factor `V / sum A (sum P ds)` under the selected law, m^3/(N m).
    pub wear_factor: f64,
    /// Largest in-contact mean pressure of an element, Pa.
    pub mean_pressure_max: f64,
    /// Largest `sum ds` of an element over the run, m.
    pub distance_max: f64,
}

/// Position of a law in the `[kang2008, kang2009, constant]` arrays.
pub fn law_index(law: WearLaw) -> usize {
    match law {
        WearLaw::Kang2008 => 0,
        WearLaw::Kang2009 => 1,
        WearLaw::Constant => 2,
    }
}

/// The damage of element `j`, given the cross-shear ratio of the global mode.
pub fn element_damage(acc: &Accumulators, j: usize, global_cs: f64, s: &DamageSettings) -> ElementDamage {
    let contact_time = acc.contact_time[j];
    if contact_time <= 0.0 {
        return ElementDamage::default();
    }
    let mean_pressure = acc.pressure_time[j] / contact_time;
    let cross_shear = match s.cross_shear_model {
        CrossShearModel::Element => acc.tensor(j).cross_shear(),
        CrossShearModel::Global => global_cs,
    };
    let work = acc.pressure_distance[j] * s.year_factor;
    let wear_kang2008 = kang2008(cross_shear) * work;
    let wear_kang2009 = kang2009(cross_shear, mean_pressure) * work;
    let wear_constant = s.constant_wear_factor * work;
    let wear = [wear_kang2008, wear_kang2009, wear_constant][law_index(s.wear_law)];
    let creep = creep_strain(contact_time * s.year_factor, mean_pressure) * s.liner_thickness;
    ElementDamage {
        cross_shear,
        wear_factor: wear_factor(s.wear_law, cross_shear, mean_pressure, s.constant_wear_factor),
        wear_kang2008,
        wear_kang2009,
        wear_constant,
        wear,
        creep,
        total: wear + creep,
        mean_pressure,
        contact_time,
    }
}

/// The global cross-shear and PMO (MODEL.md section 5): element mode from the area-weighted
/// element tensors, global mode from the contact-path tensor.
pub fn global_cross_shear(acc: &Accumulators, mesh: &CupMesh, model: CrossShearModel) -> (f64, f64) {
    match model {
        CrossShearModel::Global => (acc.path_tensor.cross_shear(), acc.path_tensor.pmo_angle()),
        CrossShearModel::Element => {
            let mut sum = OrientationTensor::default();
            let (mut minor, mut total) = (0.0, 0.0);
            for j in 0..mesh.len() {
                let t = acc.tensor(j);
                if t.trace() > 0.0 {
                    let area = mesh.area(j);
                    sum.add_scaled(&acc.tensor_in_cup_frame(j, mesh.col_trig[j % mesh.cols()]), area);
                    minor += area * t.lambda_min();
                    total += area * t.trace();
                }
            }
            (if total > 0.0 { minor / total } else { 0.0 }, sum.pmo_angle())
        }
    }
}

/// The surface figures after one year of service.
pub fn damage_figures(acc: &Accumulators, mesh: &CupMesh, s: &DamageSettings) -> DamageFigures {
    let (cross_shear, pmo_angle) = global_cross_shear(acc, mesh, s.cross_shear_model);
    let global_cs = acc.path_tensor.cross_shear();
    let mut f = DamageFigures {
        cross_shear,
        pmo_angle,
        ..Default::default()
    };
    let mut work = 0.0;
    for j in 0..mesh.len() {
        f.distance_max = f.distance_max.max(acc.distance[j]);
        if acc.contact_time[j] <= 0.0 {
            continue;
        }
        let d = element_damage(acc, j, global_cs, s);
        let area = mesh.area(j);
        for (k, h) in [d.wear_kang2008, d.wear_kang2009, d.wear_constant]
            .into_iter()
            .enumerate()
        {
            f.linear_wear[k] = f.linear_wear[k].max(h);
            f.volumetric_wear[k] += h * area;
        }
        f.creep_max = f.creep_max.max(d.creep);
        f.total_penetration_max = f.total_penetration_max.max(d.total);
        f.mean_pressure_max = f.mean_pressure_max.max(d.mean_pressure);
        work += area * acc.pressure_distance[j] * s.year_factor;
    }
    f.wear_factor = if work > 0.0 {
        f.volumetric_wear[law_index(s.wear_law)] / work
    } else {
        0.0
    };
    f
}
