//! The run summary (INTERFACE.md: the `--json` object and `summary.json`), with units in the
//! key names, and the paper's published figures for comparison (MODEL.md section 8).

use crate::model::HipModel;
use crate::params::{Choice, Params, WearLaw};
use crate::surface::damage::{law_index, yearly_constant_geometry};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The figures of one run (MODEL.md section 7). Wear and creep are for one year of service.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Largest |F_f| (without gravity) at the samples, N.
    #[serde(rename = "peak_load_N")]
    pub peak_load_n: f64,
    /// Largest peak contact pressure at the samples, MPa.
    #[serde(rename = "peak_contact_pressure_MPa")]
    pub peak_contact_pressure_mpa: f64,
    /// Largest in-contact mean pressure of an element, MPa.
    #[serde(rename = "mean_pressure_max_MPa")]
    pub mean_pressure_max_mpa: f64,
    /// Smallest contact radius over samples in contact, mm.
    pub contact_radius_min_mm: f64,
    /// Largest contact radius, mm.
    pub contact_radius_max_mm: f64,
    /// Largest `sum ds` of an element per cycle, mm.
    pub max_sliding_distance_mm: f64,
    /// Contact-path length per cycle, mm.
    pub contact_path_length_mm: f64,
    /// Global cross-shear ratio, 1.
    pub cross_shear_ratio: f64,
    /// Global PMO angle in the cup frame, deg in (-90, 90].
    pub pmo_angle_deg: f64,
    /// Reported wear factor under the selected law, mm^3/(N m).
    #[serde(rename = "wear_factor_mm3_per_Nm")]
    pub wear_factor_mm3_per_nm: f64,
    /// Largest linear wear per year, by law, mm/yr.
    pub linear_wear_mm_per_year: BTreeMap<String, f64>,
    /// Volumetric wear per year, by law, mm^3/yr.
    pub volumetric_wear_mm3_per_year: BTreeMap<String, f64>,
    /// Largest creep after one year, mm.
    pub creep_mm: f64,
    /// Largest selected wear plus creep of an element after one year, mm.
    pub total_penetration_mm: f64,
    /// Whether the patch crossed the cup rim above the dislocation threshold.
    pub edge_loading: bool,
    /// Largest `angle(n, p) + psi_max` above the dislocation threshold, deg.
    pub rim_angle_max_deg: f64,
    /// Gait cycles per year, 1/yr.
    pub cycles_per_year: f64,
    /// Period of one cycle, s.
    pub cycle_period_s: f64,
    /// Simulated (sampled) time, s.
    pub simulated_time_s: f64,
    /// The selected wear law.
    pub wear_law: String,
    /// Wall time of the model run inside the process, s.
    pub run_time_s: f64,
    /// Every parameter with its value.
    pub parameters: Params,
    /// Year by year, when `service_years` > 1 (the paper's constant geometry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yearly: Option<Vec<YearSummary>>,
}

impl YearSummary {
    /// The summary row of a year's figures.
    pub fn of(y: &crate::surface::damage::YearFigures) -> YearSummary {
        YearSummary {
            year: y.year,
            linear_wear_mm: y.linear_wear * 1e3,
            volumetric_wear_mm3: y.volumetric_wear * 1e9,
            creep_mm: y.creep * 1e3,
            total_penetration_mm: y.total_penetration * 1e3,
            peak_contact_pressure_mpa: y.peak_pressure * 1e-6,
            mean_pressure_max_mpa: y.mean_pressure_max * 1e-6,
        }
    }
}

/// One year of service in the `yearly` array.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct YearSummary {
    /// The year, from 1.
    pub year: u32,
    /// Largest linear wear of an element in that year (selected law), mm.
    pub linear_wear_mm: f64,
    /// Volumetric wear in that year (selected law), mm^3.
    pub volumetric_wear_mm3: f64,
    /// Largest creep at the end of the year, mm.
    pub creep_mm: f64,
    /// Largest wear plus creep at the end of the year, mm.
    pub total_penetration_mm: f64,
    /// Peak contact pressure of the simulated cycle, MPa.
    #[serde(rename = "peak_contact_pressure_MPa")]
    pub peak_contact_pressure_mpa: f64,
    /// Largest in-contact mean element pressure of the simulated cycle, MPa.
    #[serde(rename = "mean_pressure_max_MPa")]
    pub mean_pressure_max_mpa: f64,
}

impl Summary {
    /// The summary of a model's run so far; `run_time_s` is the driver's measurement.
    pub fn of(model: &HipModel, run_time_s: f64) -> Summary {
        let p = model.params();
        let stats = model.stats();
        let damage = model.damage();
        let per_cycle = if stats.sampled_time > 0.0 {
            p.cycle_period / stats.sampled_time
        } else {
            0.0
        };
        let mut laws = vec![WearLaw::Kang2008, WearLaw::Kang2009];
        if p.wear_law == WearLaw::Constant {
            laws.push(WearLaw::Constant);
        }
        let by_law = |values: [f64; 3], scale: f64| -> BTreeMap<String, f64> {
            laws.iter()
                .map(|l| (l.name().to_string(), values[law_index(*l)] * scale))
                .collect()
        };
        Summary {
            peak_load_n: stats.peak_load,
            peak_contact_pressure_mpa: stats.peak_pressure * 1e-6,
            mean_pressure_max_mpa: damage.mean_pressure_max * 1e-6,
            contact_radius_min_mm: if stats.contact_radius_min.is_finite() {
                stats.contact_radius_min * 1e3
            } else {
                0.0
            },
            contact_radius_max_mm: stats.contact_radius_max * 1e3,
            max_sliding_distance_mm: damage.distance_max * per_cycle * 1e3,
            contact_path_length_mm: stats.contact_path_length * per_cycle * 1e3,
            cross_shear_ratio: damage.cross_shear,
            pmo_angle_deg: damage.pmo_angle.to_degrees(),
            wear_factor_mm3_per_nm: damage.wear_factor * 1e9,
            linear_wear_mm_per_year: by_law(damage.linear_wear, 1e3),
            volumetric_wear_mm3_per_year: by_law(damage.volumetric_wear, 1e9),
            creep_mm: damage.creep_max * 1e3,
            total_penetration_mm: damage.total_penetration_max * 1e3,
            edge_loading: stats.edge_loading,
            rim_angle_max_deg: stats.rim_angle_max.to_degrees(),
            cycles_per_year: p.cycles_per_year,
            cycle_period_s: p.cycle_period,
            simulated_time_s: stats.sampled_time,
            wear_law: p.wear_law.name().to_string(),
            run_time_s,
            parameters: p.clone(),
            yearly: (p.service_years > 1 && p.geometry_update_cycles == 0).then(|| {
                let settings = model.damage_settings();
                let years = yearly_constant_geometry(
                    model.accumulators(),
                    model.mesh(),
                    &settings,
                    p.service_years,
                    stats.peak_pressure,
                );
                years.iter().map(YearSummary::of).collect()
            }),
        }
    }
}

/// The paper's published figures for one design (MODEL.md section 8); `None` where the paper
/// gives none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PaperFigures {
    /// Linear wear under Eq. 32, mm/yr.
    pub linear_wear_mm_per_year: Option<f64>,
    /// Volumetric wear under Eq. 32, mm^3/yr.
    pub volumetric_wear_mm3_per_year: Option<f64>,
    /// Creep after 1e6 cycles, mm (range).
    pub creep_mm: Option<(f64, f64)>,
    /// Largest mean pressure of an element, MPa.
    pub mean_pressure_max_mpa: Option<f64>,
    /// Contact radius over the cycle, mm (range).
    pub contact_radius_mm: Option<(f64, f64)>,
    /// Sliding distance per cycle (the contact-path length), mm.
    pub contact_path_length_mm: Option<f64>,
    /// Eq. 32 wear factor, mm^3/(N m).
    pub wear_factor_mm3_per_nm: Option<f64>,
}

/// The paper's figures for this design, if it is one the paper reports (80 um clearance,
/// 8 mm liner, the paper's liner material, 22 or 28 mm head).
pub fn paper_figures(p: &Params) -> Option<PaperFigures> {
    let d = Params::default();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    let paper_design = same(p.radial_clearance, 80e-6)
        && same(p.liner_thickness, 0.008)
        && same(p.liner_youngs_modulus, d.liner_youngs_modulus)
        && same(p.liner_poisson_ratio, d.liner_poisson_ratio);
    if !paper_design {
        return None;
    }
    if same(p.head_diameter, 0.028) {
        Some(PaperFigures {
            linear_wear_mm_per_year: Some(0.135),
            volumetric_wear_mm3_per_year: Some(28.3),
            creep_mm: Some((0.158, 0.162)),
            mean_pressure_max_mpa: Some(5.4),
            contact_radius_mm: Some((8.0, 11.6)),
            contact_path_length_mm: Some(23.5),
            wear_factor_mm3_per_nm: Some(1.15e-6),
        })
    } else if same(p.head_diameter, 0.022) {
        Some(PaperFigures {
            linear_wear_mm_per_year: Some(0.151),
            volumetric_wear_mm3_per_year: Some(22.3),
            ..Default::default()
        })
    } else {
        None
    }
}
