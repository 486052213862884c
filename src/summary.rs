//! The run summary (docs/interface.md: the `--json` object and `summary.json`), with units in the
//! key names, and the paper's published figures for comparison (docs/model.md section 8).

use crate::model::HipModel;
use crate::params::{Choice, GridChosenBy, Params, WearLaw};
use crate::surface::damage::{law_index, mix_figures_threaded, yearly_constant_geometry, Activity, MAX_ACTIVITIES};
use crate::surface::peak_search::PeakSample;
use crate::surface::sliding_peak::PeakActivity;
use crate::surface::KernelThreads;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The figures of one run (docs/model.md section 7). Wear and creep are for one year of service.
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
    /// Share of the simulated time with the patch cut by the rim (above the dislocation
    /// threshold), 1.
    pub rim_time_share: f64,
    /// The head centre's path across the contact normal as a share of the sliding path, 1:
    /// its swing in the cup (below 0.5% on a smooth gait; warned of above
    /// [`crate::model::stats::SWING_SHARE_WARNING`]).
    pub swing_share: f64,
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
    /// Every parameter with the value the run used, and who chose the grid.
    pub parameters: UsedParameters,
    /// Year by year: with `service_years` > 1 under the paper's constant geometry, or with
    /// `geometry_update_cycles` > 0 on the updated surface ([`Summary::with_evolution`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yearly: Option<Vec<YearSummary>>,
    /// Each activity's own summary, when the year is a mix of activities.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub activities: Option<Vec<ActivitySummary>>,
    /// Start and end of the span run (of a trial: its whole strides), s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_s: Option<[f64; 2]>,
    /// Strides (cycles) the annual figures divide the run's damage by, 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stride_count: Option<f64>,
    /// Each stride's own figures, each stride simulated on its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strides: Option<Vec<StrideFigures>>,
    /// The smallest and largest of each figure of `strides`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stride_spread: Option<StrideSpread>,
    /// The warning sentences the run printed (empty when none).
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// The parameters of a run as `summary.json` gives them: every parameter with the value used
/// (the grid written in), plus `grid_chosen_by` (docs/accuracy.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UsedParameters {
    /// Every parameter with the value the run used.
    #[serde(flatten)]
    pub values: Params,
    /// `accuracy` when the grid was chosen from the accuracy target, `user` when set.
    pub grid_chosen_by: GridChosenBy,
}

/// One stride of a trial, simulated on its own as one cycle (docs/studies.md, "Strides of a
/// trial"); wear and creep under the selected law, for a year of such strides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrideFigures {
    /// Heel strike that starts the stride, s.
    pub start_s: f64,
    /// Duration of the stride, s.
    pub duration_s: f64,
    /// Largest |F_f| in the stride, N.
    #[serde(rename = "peak_load_N")]
    pub peak_load_n: f64,
    /// Largest linear wear per year (Eq. 32 under the selected law), mm/yr.
    pub linear_wear_mm_per_year: f64,
    /// Volumetric wear per year (Eq. 32 under the selected law), mm^3/yr.
    pub volumetric_wear_mm3_per_year: f64,
    /// Largest creep after one year (Eq. 31), mm.
    pub creep_mm: f64,
}

impl StrideFigures {
    /// The figures of a one-stride summary that started at `start_s`, s.
    pub fn of(summary: &Summary, start_s: f64) -> StrideFigures {
        let selected = |map: &BTreeMap<String, f64>| map.get(&summary.wear_law).copied().unwrap_or(0.0);
        StrideFigures {
            start_s,
            duration_s: summary.cycle_period_s,
            peak_load_n: summary.peak_load_n,
            linear_wear_mm_per_year: selected(&summary.linear_wear_mm_per_year),
            volumetric_wear_mm3_per_year: selected(&summary.volumetric_wear_mm3_per_year),
            creep_mm: summary.creep_mm,
        }
    }
}

/// The smallest and the largest of each stride figure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StrideSpread {
    /// Each figure's smallest value over the strides (`start_s`: the first stride's).
    pub min: StrideFigures,
    /// Each figure's largest value over the strides (`start_s`: the last stride's).
    pub max: StrideFigures,
}

impl StrideSpread {
    /// The spread of `strides`; `None` when there are none.
    pub fn of(strides: &[StrideFigures]) -> Option<StrideSpread> {
        let first = *strides.first()?;
        let fold = |pick: fn(f64, f64) -> f64| {
            strides.iter().skip(1).fold(first, |a, s| StrideFigures {
                start_s: pick(a.start_s, s.start_s),
                duration_s: pick(a.duration_s, s.duration_s),
                peak_load_n: pick(a.peak_load_n, s.peak_load_n),
                linear_wear_mm_per_year: pick(a.linear_wear_mm_per_year, s.linear_wear_mm_per_year),
                volumetric_wear_mm3_per_year: pick(a.volumetric_wear_mm3_per_year, s.volumetric_wear_mm3_per_year),
                creep_mm: pick(a.creep_mm, s.creep_mm),
            })
        };
        Some(StrideSpread {
            min: fold(f64::min),
            max: fold(f64::max),
        })
    }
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
            update_gain: (y.update_gain > 0.0).then_some(y.update_gain),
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
    /// Largest in-contact mean pressure of the year's simulated cycles, MPa: on an updated
    /// surface the surface's, found between the element centres (docs/accuracy.md, "Maxima
    /// between the element centres"), else the largest element's.
    #[serde(rename = "mean_pressure_max_MPa")]
    pub mean_pressure_max_mpa: f64,
    /// Largest gain of the year's surface updates, `(K/Gamma) k_j s_j N`, 1: above 1 they
    /// overshoot, from 2 on the run stops (docs/multiyear.md, "Stability of the updates");
    /// absent under the constant geometry.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub update_gain: Option<f64>,
}

/// One activity of a mix in the `activities` array: its name and its own summary (its wear
/// and creep as if it were the whole year, at its own cycles per year).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActivitySummary {
    /// The activity: `builtin_walking` or the gait file.
    pub activity: String,
    /// Its summary.
    #[serde(flatten)]
    pub summary: Summary,
}

/// One activity's run for [`Summary::of_mix`]: a name, the model after its run, and the wall
/// time of that run, s.
pub struct ActivityRun<'a> {
    /// The activity's name (`builtin_walking` or the gait file).
    pub name: String,
    /// The model, run.
    pub model: &'a HipModel,
    /// Wall time of its run, s.
    pub run_time_s: f64,
}

/// Every model's kept samples ([`crate::surface::SampleRecord::Whole`]), in the models'
/// order, or `None` where a model kept none.
fn kept_samples<'a>(models: &[&'a HipModel]) -> Option<Vec<&'a [PeakSample]>> {
    models
        .iter()
        .map(|m| match m.sample_record() {
            crate::surface::SampleRecord::Whole(samples, _) => Some(samples.as_slice()),
            _ => None,
        })
        .collect()
}

/// The largest sliding distance per cycle of the year made of the runs of `models` (their
/// `activities`, `cycles_per_year` cycles in all), located between the element centres where
/// every model kept its samples ([`crate::surface::sliding_peak`]), else the largest element's,
/// m.
fn sliding_distance_max(
    models: &[&HipModel],
    activities: &[Activity],
    cycles_per_year: f64,
    damage: &crate::surface::DamageFigures,
) -> f64 {
    let kept: Option<Vec<PeakActivity>> = kept_samples(models).map(|kept| {
        kept.into_iter()
            .zip(activities)
            .map(|(samples, a)| PeakActivity {
                samples,
                distance: &a.acc.distance,
                weight: a.settings.year_factor,
            })
            .collect()
    });
    match kept {
        Some(kept) if cycles_per_year > 0.0 => {
            let element_max = damage.distance_per_cycle_max * cycles_per_year;
            crate::surface::sliding_peak::distance_max(&kept, models[0].mesh(), element_max) / cycles_per_year
        }
        _ => damage.distance_per_cycle_max,
    }
}

/// The largest linear wear per year under Eq. 33 of the year made of the runs of `models`
/// (their `activities`), located between the element centres where every model kept its
/// samples ([`crate::surface::wear_peak`]), else the largest element's, m/yr.
fn kang2009_wear_max(models: &[&HipModel], activities: &[Activity], damage: &crate::surface::DamageFigures) -> f64 {
    let element_max = damage.linear_wear[law_index(WearLaw::Kang2009)];
    match kept_samples(models) {
        Some(samples) => {
            let law = crate::contact::ContactLaw::from_params(models[0].params());
            crate::surface::wear_peak::kang2009_wear_max(&samples, activities, &law, models[0].mesh(), element_max)
        }
        None => element_max,
    }
}

/// Whether two parameter sets describe the same implant and damage settings: equal but for
/// what an activity sets (its cycles per year, cycle period and where its loads come from).
fn same_implant(a: &Params, b: &Params) -> bool {
    let activity_free = |p: &Params| Params {
        cycles_per_year: 1.0,
        cycle_period: 1.0,
        wear_sample_interval: 1.0,
        input_source: Params::default().input_source,
        load_convention: Params::default().load_convention,
        load_frame: Params::default().load_frame,
        ..p.clone()
    };
    activity_free(a) == activity_free(b)
}

impl Summary {
    /// This summary with the years of an updated cup surface
    /// ([`crate::model::HipModel::evolve_service`]) as its `yearly` array.
    pub fn with_evolution(mut self, years: &[crate::surface::damage::YearFigures]) -> Summary {
        self.yearly = Some(years.iter().map(YearSummary::of).collect());
        self
    }

    /// The summary of a model's run so far; `run_time_s` is the driver's measurement.
    pub fn of(model: &HipModel, run_time_s: f64) -> Summary {
        Summary::combine(&[model], run_time_s, model.threads())
    }

    /// The summary of a year of service made of several activities (each a model run on the
    /// same implant with its own gait and cycles per year): wear summed over the activities,
    /// creep from the year's total loaded time and time-weighted mean pressure per element
    /// (docs/coupling.md), the run figures combined as their keys say; `activities` holds each
    /// activity's own summary. `run_time_s` is the whole mix's wall time, s.
    pub fn of_mix(runs: &[ActivityRun], run_time_s: f64) -> Result<Summary, String> {
        let Some(first) = runs.first() else {
            return Err("an activity mix needs at least one activity".into());
        };
        if runs.len() > MAX_ACTIVITIES {
            return Err(format!(
                "an activity mix takes at most {MAX_ACTIVITIES} activities, not {}",
                runs.len()
            ));
        }
        if let Some(k) = runs
            .iter()
            .position(|r| !same_implant(r.model.params(), first.model.params()))
        {
            return Err(format!(
                "activity {} ({}) has other implant parameters than the first; the activities of a mix share the implant",
                k + 1,
                runs[k].name
            ));
        }
        let models: Vec<&HipModel> = runs.iter().map(|r| r.model).collect();
        let mut total = Summary::combine(&models, run_time_s, first.model.threads());
        total.activities = Some(
            runs.iter()
                .map(|r| ActivitySummary {
                    activity: r.name.clone(),
                    summary: Summary::of(r.model, r.run_time_s),
                })
                .collect(),
        );
        Ok(total)
    }

    /// The figures of a year made of the runs of `models` (one model: its own year).
    fn combine(models: &[&HipModel], run_time_s: f64, threads: &KernelThreads) -> Summary {
        let activities: Vec<Activity> = models
            .iter()
            .map(|m| Activity::new(m.accumulators(), m.damage_settings()))
            .collect();
        let mesh = models[0].mesh();
        let mut damage = mix_figures_threaded(&activities, mesh, threads);
        let cycles_per_year: f64 = models.iter().map(|m| m.params().cycles_per_year).sum();
        let distance_max = sliding_distance_max(models, &activities, cycles_per_year, &damage);
        // Eq. 33's largest wear is the surface's, as every figure of the summary takes it.
        damage.linear_wear[law_index(WearLaw::Kang2009)] = kang2009_wear_max(models, &activities, &damage);
        // Cycle-weighted means; with one model exactly its own values.
        let mean_period: f64 = models
            .iter()
            .map(|m| m.params().cycles_per_year / cycles_per_year * m.params().cycle_period)
            .sum();
        let path_per_year: f64 = models
            .iter()
            .map(|m| m.stats().contact_path_length * m.damage_settings().year_factor)
            .sum();
        let stats: Vec<&crate::model::RunStats> = models.iter().map(|m| m.stats()).collect();
        let max = |f: &dyn Fn(&crate::model::RunStats) -> f64| stats.iter().map(|s| f(s)).fold(0.0, f64::max);
        let radius_min = stats.iter().map(|s| s.contact_radius_min).fold(f64::INFINITY, f64::min);
        let peak_pressure = max(&|s| s.peak_pressure);
        let sampled_time: f64 = stats.iter().map(|s| s.sampled_time).sum();
        let p = Params {
            cycles_per_year,
            cycle_period: mean_period,
            ..models[0].params().clone()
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
            peak_load_n: max(&|s| s.peak_load),
            peak_contact_pressure_mpa: peak_pressure * 1e-6,
            mean_pressure_max_mpa: damage.mean_pressure_max * 1e-6,
            contact_radius_min_mm: if radius_min.is_finite() { radius_min * 1e3 } else { 0.0 },
            contact_radius_max_mm: max(&|s| s.contact_radius_max) * 1e3,
            max_sliding_distance_mm: distance_max * 1e3,
            contact_path_length_mm: path_per_year / cycles_per_year * 1e3,
            cross_shear_ratio: damage.cross_shear,
            pmo_angle_deg: damage.pmo_angle.to_degrees(),
            wear_factor_mm3_per_nm: damage.wear_factor * 1e9,
            linear_wear_mm_per_year: by_law(damage.linear_wear, 1e3),
            volumetric_wear_mm3_per_year: by_law(damage.volumetric_wear, 1e9),
            creep_mm: damage.creep_max * 1e3,
            total_penetration_mm: damage.total_penetration_max * 1e3,
            edge_loading: stats.iter().any(|s| s.edge_loading),
            rim_angle_max_deg: max(&|s| s.rim_angle_max).to_degrees(),
            rim_time_share: if sampled_time > 0.0 {
                stats.iter().map(|s| s.rim_time).sum::<f64>() / sampled_time
            } else {
                0.0
            },
            swing_share: {
                let swing: f64 = stats.iter().map(|s| s.swing_path_length).sum();
                let path: f64 = stats.iter().map(|s| s.contact_path_length).sum();
                if path > 0.0 {
                    swing / path
                } else {
                    0.0
                }
            },
            cycles_per_year,
            cycle_period_s: mean_period,
            simulated_time_s: sampled_time,
            wear_law: p.wear_law.name().to_string(),
            run_time_s,
            yearly: (p.service_years > 1 && p.geometry_update_cycles == 0).then(|| {
                yearly_constant_geometry(&activities, mesh, &damage, p.service_years, peak_pressure)
                    .iter()
                    .map(YearSummary::of)
                    .collect()
            }),
            parameters: UsedParameters {
                values: p,
                grid_chosen_by: models[0].grid_chosen_by(),
            },
            activities: None,
            window_s: None,
            stride_count: None,
            strides: None,
            stride_spread: None,
            warnings: Vec::new(),
        }
    }
}

/// The paper's published figures for one design (docs/model.md section 8); `None` where the paper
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

#[cfg(test)]
mod tests {
    use super::*;

    fn run(params: Params) -> HipModel {
        let mut model = HipModel::builtin_walking(params, 1.0).unwrap();
        model.advance_to(0.2).unwrap();
        model
    }

    #[test]
    fn a_mix_shares_one_implant() {
        let design = |head_diameter| Params {
            mesh_resolution: 30,
            head_diameter,
            ..Params::default()
        };
        let (a, b) = (run(design(0.028)), run(design(0.032)));
        let activity = |name: &str, model| ActivityRun {
            name: name.into(),
            model,
            run_time_s: 0.0,
        };
        let e = Summary::of_mix(&[activity("walk", &a), activity("other", &b)], 0.0).unwrap_err();
        assert!(e.contains("activity 2 (other) has other implant parameters"), "{e}");
        assert!(Summary::of_mix(&[], 0.0).unwrap_err().contains("at least one"));
        // Cycles per year and the gait are the activity's own: no refusal.
        let c = run(Params {
            cycles_per_year: 5e4,
            ..design(0.028)
        });
        let mix = Summary::of_mix(&[activity("walk", &a), activity("stairs", &c)], 0.0).unwrap();
        assert_eq!(mix.cycles_per_year, 1.05e6);
        assert_eq!(mix.activities.as_ref().map(Vec::len), Some(2));
    }
}
