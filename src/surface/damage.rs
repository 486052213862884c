//! From the accumulated sums to damage (MODEL.md sections 5-7): cross-shear, wear factors,
//! linear and volumetric wear under each law, creep and total penetration, scaled to a year of
//! service by the year factor.
//!
//! A year of service may be a mix of activities (walking, stair climbing, ...), each a run of
//! its own with its own cycles per year on the same cup mesh. Wear adds up over activities,
//! each with the wear factor of its own motion and pressure; creep follows Eq. 34 of the loaded
//! time summed over the year and the time-weighted mean pressure of all activities (docs/
//! coupling.md). A single run is the mix of one activity.

use super::accumulate::Accumulators;
use super::cross_shear::OrientationTensor;
use super::mesh::CupMesh;
use super::threads::KernelThreads;
use super::wear::{creep_strain, kang_factors};
use crate::params::{CrossShearModel, Params, WearLaw};

/// What the damage figures are computed with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageSettings {
    /// `cycles_per_year * cycle_period / simulated_time`, 1 (MODEL.md section 7).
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
    global_cross_shear: f64,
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

    /// The cross-shear ratio of element `j` in this activity, given its tensor's smaller
    /// eigenvalue (MODEL.md section 5).
    fn cross_shear(&self, tensor: &OrientationTensor, lambda_min: f64) -> f64 {
        match self.settings.cross_shear_model {
            CrossShearModel::Element => tensor.cross_shear_from(lambda_min),
            CrossShearModel::Global => self.global_cross_shear,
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
}

impl ElementDamage {
    /// Creep after `years` of service at this element's loaded time and mean pressure per year
    /// (Eq. 34 of the accumulated loaded time), m.
    pub fn creep_after(&self, years: f64, liner_thickness: f64) -> f64 {
        creep_strain(self.loaded_time * years, self.mean_pressure) * liner_thickness
    }
}

/// Adds up one element's year over the activities; `cross_shear(a)` gives its cross-shear
/// ratio in activity `a`, which is called only where the element was loaded.
fn combine_element(activities: &[Activity], j: usize, mut cross_shear: impl FnMut(usize) -> f64) -> ElementDamage {
    let mut d = ElementDamage::default();
    let (mut pressure_time, mut cross_shear_time, mut factor_time) = (0.0, 0.0, 0.0);
    for (a, activity) in activities.iter().enumerate() {
        let (acc, s) = (activity.acc, &activity.settings);
        let contact_time = acc.contact_time[j];
        if contact_time <= 0.0 {
            continue;
        }
        let cs = cross_shear(a);
        let mean_pressure = acc.pressure_time[j] / contact_time;
        let work = acc.pressure_distance[j] * s.year_factor;
        let [k2008, k2009] = kang_factors(cs, mean_pressure);
        d.wear_kang2008 += k2008 * work;
        d.wear_kang2009 += k2009 * work;
        d.wear_constant += s.constant_wear_factor * work;
        d.work += work;
        let loaded_time = contact_time * s.year_factor;
        d.loaded_time += loaded_time;
        pressure_time += acc.pressure_time[j] * s.year_factor;
        cross_shear_time += cs * loaded_time;
        factor_time += [k2008, k2009, s.constant_wear_factor][law_index(s.wear_law)] * loaded_time;
    }
    if d.loaded_time <= 0.0 {
        return ElementDamage::default();
    }
    let s = &activities[0].settings;
    d.wear = [d.wear_kang2008, d.wear_kang2009, d.wear_constant][law_index(s.wear_law)];
    // Without sliding there is no wear to divide: the factor is then the time-weighted mean.
    d.wear_factor = if d.work > 0.0 {
        d.wear / d.work
    } else {
        factor_time / d.loaded_time
    };
    d.mean_pressure = pressure_time / d.loaded_time;
    d.cross_shear = cross_shear_time / d.loaded_time;
    d.creep = d.creep_after(1.0, s.liner_thickness);
    d.total = d.wear + d.creep;
    d
}

/// The damage of element `j` after one year of a mix of activities.
pub fn element_damage(activities: &[Activity], j: usize) -> ElementDamage {
    combine_element(activities, j, |a| {
        let t = activities[a].acc.tensor(j);
        activities[a].cross_shear(&t, t.lambda_min())
    })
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
    /// Global cross-shear ratio, 1 (in a mix, the activities' ratios weighted by their share
    /// of the year).
    pub cross_shear: f64,
    /// Global PMO angle in (e1, e2), rad.
    pub pmo_angle: f64,
    /// Reported wear factor `V / sum A (sum P ds)` under the selected law, m^3/(N m).
    pub wear_factor: f64,
    /// Largest in-contact mean pressure of an element, Pa.
    pub mean_pressure_max: f64,
    /// Largest `sum ds` of an element per cycle (its sliding in a year over the year's
    /// cycles), m.
    pub distance_per_cycle_max: f64,
}

/// Position of a law in the `[kang2008, kang2009, constant]` arrays.
pub fn law_index(law: WearLaw) -> usize {
    match law {
        WearLaw::Kang2008 => 0,
        WearLaw::Kang2009 => 1,
        WearLaw::Constant => 2,
    }
}

/// Sums and maxima over a run of elements; combined in a fixed order, so that the figures do
/// not depend on how many threads computed them.
#[derive(Debug, Clone, Copy, Default)]
struct Partial {
    linear_max: [f64; 3],
    volume: [f64; 3],
    creep_max: f64,
    total_max: f64,
    mean_pressure_max: f64,
    distance_max: f64,
    work: f64,
    minor: f64,
    trace: f64,
    tensor: OrientationTensor,
}

impl Partial {
    fn merge(mut self, o: &Partial) -> Partial {
        for k in 0..3 {
            self.linear_max[k] = self.linear_max[k].max(o.linear_max[k]);
            self.volume[k] += o.volume[k];
        }
        self.creep_max = self.creep_max.max(o.creep_max);
        self.total_max = self.total_max.max(o.total_max);
        self.mean_pressure_max = self.mean_pressure_max.max(o.mean_pressure_max);
        self.distance_max = self.distance_max.max(o.distance_max);
        self.work += o.work;
        self.minor += o.minor;
        self.trace += o.trace;
        self.tensor.add_scaled(&o.tensor, 1.0);
        self
    }
}

/// Elements per chunk of the damage evaluation (the unit of its fixed summation order).
const CHUNK: usize = 4096;

/// Most activities in a mix whose per-element cross-shear ratios are kept on the stack.
pub const MAX_ACTIVITIES: usize = 16;

fn partial(activities: &[Activity], mesh: &CupMesh, range: std::ops::Range<usize>) -> Partial {
    let mut p = Partial::default();
    let mut cross_shear = [0.0; MAX_ACTIVITIES];
    for j in range {
        let mut distance = 0.0;
        let mut loaded = false;
        let area = mesh.area(j);
        for (a, activity) in activities.iter().enumerate() {
            let (acc, s) = (activity.acc, &activity.settings);
            distance += acc.distance[j] * s.year_factor;
            if acc.contact_time[j] <= 0.0 {
                continue;
            }
            loaded = true;
            let t = acc.tensor(j);
            let (lambda_min, trace) = (t.lambda_min(), t.trace());
            if trace > 0.0 {
                let weight = area * s.year_factor;
                p.tensor
                    .add_scaled(&acc.tensor_in_cup_frame(j, mesh.col_trig[j % mesh.cols()]), weight);
                p.minor += weight * lambda_min;
                p.trace += weight * trace;
            }
            cross_shear[a] = activity.cross_shear(&t, lambda_min);
        }
        p.distance_max = p.distance_max.max(distance);
        if !loaded {
            continue;
        }
        let d = combine_element(activities, j, |a| cross_shear[a]);
        for (k, h) in [d.wear_kang2008, d.wear_kang2009, d.wear_constant]
            .into_iter()
            .enumerate()
        {
            p.linear_max[k] = p.linear_max[k].max(h);
            p.volume[k] += h * area;
        }
        p.creep_max = p.creep_max.max(d.creep);
        p.total_max = p.total_max.max(d.total);
        p.mean_pressure_max = p.mean_pressure_max.max(d.mean_pressure);
        p.work += area * d.work;
    }
    p
}

/// The global cross-shear ratio and PMO angle of the contact paths (the global mode):
/// the activities' path tensors weighted by their share of the year.
fn path_figures(activities: &[Activity]) -> (f64, f64) {
    let (mut tensor, mut minor, mut trace) = (OrientationTensor::default(), 0.0, 0.0);
    for a in activities {
        let (t, w) = (&a.acc.path_tensor, a.settings.year_factor);
        tensor.add_scaled(t, w);
        minor += w * t.lambda_min();
        trace += w * t.trace();
    }
    let cross_shear = if trace > 0.0 { minor / trace } else { 0.0 };
    (cross_shear, tensor.pmo_angle())
}

/// The surface figures after one year of service of a mix of activities (MODEL.md sections
/// 5-7), computed over chunks of elements split between `threads`; the chunks are combined
/// in order, so the result is the same for any thread count. 1 to 16 activities that pass
/// [`check_mix`], all on `mesh`.
pub fn mix_figures_threaded(activities: &[Activity], mesh: &CupMesh, threads: &KernelThreads) -> DamageFigures {
    debug_assert!(check_mix(activities).is_ok() && activities.iter().all(|a| a.acc.contact_time.len() == mesh.len()));
    assert!(
        (1..=MAX_ACTIVITIES).contains(&activities.len()),
        "a mix has 1 to {MAX_ACTIVITIES} activities"
    );
    let chunks: Vec<std::ops::Range<usize>> = (0..mesh.len())
        .step_by(CHUNK)
        .map(|a| a..(a + CHUNK).min(mesh.len()))
        .collect();
    let mut partials = vec![Partial::default(); chunks.len()];
    if !threads.parallel() {
        for (p, r) in partials.iter_mut().zip(&chunks) {
            *p = partial(activities, mesh, r.clone());
        }
    } else {
        // Chunks dealt alternately (the contacted elements gather in a band of rows), each
        // thread keeping its chunks' partials by index.
        let chunks = &chunks;
        let share = |parity: usize, out: &mut Vec<(usize, Partial)>| {
            out.extend(
                (parity..chunks.len())
                    .step_by(2)
                    .map(|i| (i, partial(activities, mesh, chunks[i].clone()))),
            )
        };
        let (mut odd, mut even) = (Vec::new(), Vec::new());
        threads.join(|| share(1, &mut odd), || share(0, &mut even));
        for (i, p) in odd.into_iter().chain(even) {
            partials[i] = p;
        }
    }
    let total = partials.iter().fold(Partial::default(), |a, p| a.merge(p));
    let s = &activities[0].settings;
    let (cross_shear, pmo_angle) = match s.cross_shear_model {
        CrossShearModel::Global => path_figures(activities),
        CrossShearModel::Element => (
            if total.trace > 0.0 {
                total.minor / total.trace
            } else {
                0.0
            },
            total.tensor.pmo_angle(),
        ),
    };
    let cycles_per_year: f64 = activities.iter().map(|a| a.settings.cycles_per_year).sum();
    DamageFigures {
        linear_wear: total.linear_max,
        volumetric_wear: total.volume,
        creep_max: total.creep_max,
        total_penetration_max: total.total_max,
        cross_shear,
        pmo_angle,
        wear_factor: if total.work > 0.0 {
            total.volume[law_index(s.wear_law)] / total.work
        } else {
            0.0
        },
        mean_pressure_max: total.mean_pressure_max,
        distance_per_cycle_max: if cycles_per_year > 0.0 {
            total.distance_max / cycles_per_year
        } else {
            0.0
        },
    }
}

/// The surface figures after one year of service of one run, on up to `threads` threads.
pub fn damage_figures_threaded(
    acc: &Accumulators,
    mesh: &CupMesh,
    s: &DamageSettings,
    threads: &KernelThreads,
) -> DamageFigures {
    mix_figures_threaded(&[Activity::new(acc, *s)], mesh, threads)
}

/// The surface figures after one year of service of one run, on one thread.
pub fn damage_figures(acc: &Accumulators, mesh: &CupMesh, s: &DamageSettings) -> DamageFigures {
    damage_figures_threaded(acc, mesh, s, &KernelThreads::single())
}

/// One year of service under the paper's constant geometry (MODEL.md section 7).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct YearFigures {
    /// The year, from 1.
    pub year: u32,
    /// Largest linear wear of an element in that year (selected law), m.
    pub linear_wear: f64,
    /// Volumetric wear in that year (selected law), m^3.
    pub volumetric_wear: f64,
    /// Largest creep at the end of the year, m.
    pub creep: f64,
    /// Largest wear plus creep of an element at the end of the year, m.
    pub total_penetration: f64,
    /// Peak contact pressure over the year's simulated cycles, Pa.
    pub peak_pressure: f64,
    /// Largest in-contact mean element pressure over the year's simulated cycles, Pa.
    pub mean_pressure_max: f64,
}

/// Year by year under the paper's method (no geometry update) for a mix of activities whose
/// one-year figures are `first` ([`mix_figures_threaded`]): every year wears like the first;
/// creep follows Lee-Pienkowski's log law of the loaded time accumulated to the end of each
/// year, at each element's in-contact mean pressure.
pub fn yearly_constant_geometry(
    activities: &[Activity],
    mesh: &CupMesh,
    first: &DamageFigures,
    years: u32,
    peak_pressure: f64,
) -> Vec<YearFigures> {
    let s = &activities[0].settings;
    let law = law_index(s.wear_law);
    let elements: Vec<ElementDamage> = (0..mesh.len())
        .map(|j| element_damage(activities, j))
        .filter(|d| d.loaded_time > 0.0)
        .collect();
    (1..=years)
        .map(|year| {
            let n = f64::from(year);
            let (mut creep, mut total) = (0.0f64, 0.0f64);
            for d in &elements {
                let c = d.creep_after(n, s.liner_thickness);
                creep = creep.max(c);
                total = total.max(n * d.wear + c);
            }
            YearFigures {
                year,
                linear_wear: first.linear_wear[law],
                volumetric_wear: first.volumetric_wear[law],
                creep,
                total_penetration: total,
                peak_pressure,
                mean_pressure_max: first.mean_pressure_max,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HipModel;
    use crate::params::Params;

    #[test]
    fn the_figures_do_not_depend_on_the_thread_count() {
        let mut model = HipModel::builtin_walking(
            Params {
                mesh_resolution: 90,
                ..Params::default()
            },
            1.0,
        )
        .unwrap();
        model.advance_to(0.6).unwrap();
        let (acc, mesh, s) = (model.accumulators(), model.mesh(), model.damage_settings());
        let one = damage_figures_threaded(acc, mesh, &s, &KernelThreads::single());
        assert_eq!(one, damage_figures_threaded(acc, mesh, &s, &KernelThreads::new(2)));
        assert_eq!(one, damage_figures_threaded(acc, mesh, &s, &KernelThreads::new(3)));
        assert!(one.volumetric_wear[0] > 0.0 && one.cross_shear > 0.0);
    }

    /// One element loaded in two activities with known sums: wear is each activity's
    /// Archard wear at its own factor, creep Eq. 34 of the summed loaded time at the
    /// time-weighted mean pressure (not the sum of the activities' creep).
    #[test]
    fn a_mix_adds_wear_and_takes_creep_from_the_total_loaded_time() {
        let settings = |year_factor, cycles_per_year| DamageSettings {
            year_factor,
            cycles_per_year,
            wear_law: WearLaw::Constant,
            constant_wear_factor: 1e-15,
            cross_shear_model: CrossShearModel::Element,
            liner_thickness: 0.008,
        };
        let loaded = |contact_time: f64, pressure: f64, work: f64| {
            let mut acc = Accumulators::new(1);
            acc.contact_time[0] = contact_time;
            acc.pressure_time[0] = contact_time * pressure;
            acc.pressure_distance[0] = work;
            acc.tensor_xx[0] = 0.75 * work;
            acc
        };
        // Walking: 0.8 s of 5 MPa per 1.1 s cycle, 1e6 cycles; stairs: 1 s of 8 MPa, 5e4.
        let (walk, stairs) = (loaded(0.8, 5e6, 2e4), loaded(1.0, 8e6, 3e4));
        let mix = [
            Activity::new(&walk, settings(1e6, 1e6)),
            Activity::new(&stairs, settings(5e4, 5e4)),
        ];
        let d = element_damage(&mix, 0);
        let (t_walk, t_stairs): (f64, f64) = (0.8e6, 5e4);
        let p = (5e6 * t_walk + 8e6 * t_stairs) / (t_walk + t_stairs);
        let strain = (3.491e-3 + 7.996e-4 * (((t_walk + t_stairs) / 60.0).log10() - 4.0)) * p * 1e-6;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs();
        assert!(close(d.wear, 1e-15 * (2e4 * 1e6 + 3e4 * 5e4)), "{}", d.wear);
        assert!(close(d.loaded_time, t_walk + t_stairs));
        assert!(close(d.mean_pressure, p));
        assert!(close(d.creep, strain * 0.008), "{} {}", d.creep, strain * 0.008);
        assert!(close(d.cross_shear, 0.25), "{}", d.cross_shear);
        let alone = |a: &Activity| element_damage(std::slice::from_ref(a), 0).creep;
        assert!(d.creep < alone(&mix[0]) + alone(&mix[1]));
        assert!(check_mix(&mix).is_ok());
        let other = [
            mix[0],
            Activity::new(
                &stairs,
                DamageSettings {
                    liner_thickness: 0.006,
                    ..settings(5e4, 5e4)
                },
            ),
        ];
        assert!(check_mix(&other).unwrap_err().contains("activity 2"));
    }
}
