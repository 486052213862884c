//! From the accumulated sums to damage (MODEL.md sections 5-7): cross-shear, wear factors,
//! linear and volumetric wear under each law, creep and total penetration, scaled to a year of
//! service by the year factor.

use super::accumulate::Accumulators;
use super::cross_shear::OrientationTensor;
use super::mesh::CupMesh;
use super::wear::{creep_strain, kang_factors};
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
    let cross_shear = match s.cross_shear_model {
        CrossShearModel::Element => acc.tensor(j).cross_shear(),
        CrossShearModel::Global => global_cs,
    };
    damage_with_cross_shear(acc, j, cross_shear, s)
}

/// The damage of element `j` whose cross-shear ratio is already known.
fn damage_with_cross_shear(acc: &Accumulators, j: usize, cross_shear: f64, s: &DamageSettings) -> ElementDamage {
    let contact_time = acc.contact_time[j];
    if contact_time <= 0.0 {
        return ElementDamage::default();
    }
    let mean_pressure = acc.pressure_time[j] / contact_time;
    let work = acc.pressure_distance[j] * s.year_factor;
    // Each law's factor once; the selected one is reported as well.
    let [k2008, k2009] = kang_factors(cross_shear, mean_pressure);
    let factors = [k2008, k2009, s.constant_wear_factor];
    let [wear_kang2008, wear_kang2009, wear_constant] = factors.map(|k| k * work);
    let wear = [wear_kang2008, wear_kang2009, wear_constant][law_index(s.wear_law)];
    let creep = creep_strain(contact_time * s.year_factor, mean_pressure) * s.liner_thickness;
    ElementDamage {
        cross_shear,
        wear_factor: factors[law_index(s.wear_law)],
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

fn partial(
    acc: &Accumulators,
    mesh: &CupMesh,
    s: &DamageSettings,
    global_cs: f64,
    range: std::ops::Range<usize>,
) -> Partial {
    let mut p = Partial::default();
    for j in range {
        p.distance_max = p.distance_max.max(acc.distance[j]);
        if acc.contact_time[j] <= 0.0 {
            continue;
        }
        let area = mesh.area(j);
        let t = acc.tensor(j);
        let (lambda_min, trace) = (t.lambda_min(), t.trace());
        if trace > 0.0 {
            p.tensor
                .add_scaled(&acc.tensor_in_cup_frame(j, mesh.col_trig[j % mesh.cols()]), area);
            p.minor += area * lambda_min;
            p.trace += area * trace;
        }
        let cross_shear = match s.cross_shear_model {
            CrossShearModel::Element => t.cross_shear_from(lambda_min),
            CrossShearModel::Global => global_cs,
        };
        let d = damage_with_cross_shear(acc, j, cross_shear, s);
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
        p.work += area * acc.pressure_distance[j] * s.year_factor;
    }
    p
}

/// The surface figures after one year of service (MODEL.md sections 5-7), computed over
/// chunks of elements on up to `threads` threads; the chunks are combined in order, so the
/// result is the same for any thread count.
pub fn damage_figures_threaded(
    acc: &Accumulators,
    mesh: &CupMesh,
    s: &DamageSettings,
    threads: usize,
) -> DamageFigures {
    let global_cs = acc.path_tensor.cross_shear();
    let chunks: Vec<std::ops::Range<usize>> = (0..mesh.len())
        .step_by(CHUNK)
        .map(|a| a..(a + CHUNK).min(mesh.len()))
        .collect();
    let mut partials = vec![Partial::default(); chunks.len()];
    let threads = threads.clamp(1, chunks.len().max(1));
    if threads == 1 {
        for (p, r) in partials.iter_mut().zip(&chunks) {
            *p = partial(acc, mesh, s, global_cs, r.clone());
        }
    } else {
        // Chunks dealt round-robin (the contacted elements gather in a band of rows), each
        // thread returning its chunks' partials by index.
        let chunks = &chunks;
        let results: Vec<Vec<(usize, Partial)>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|k| {
                    scope.spawn(move || {
                        (k..chunks.len())
                            .step_by(threads)
                            .map(|i| (i, partial(acc, mesh, s, global_cs, chunks[i].clone())))
                            .collect()
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a damage thread does not panic"))
                .collect()
        });
        for (i, p) in results.into_iter().flatten() {
            partials[i] = p;
        }
    }
    let total = partials.iter().fold(Partial::default(), |a, p| a.merge(p));
    let (cross_shear, pmo_angle) = match s.cross_shear_model {
        CrossShearModel::Global => (acc.path_tensor.cross_shear(), acc.path_tensor.pmo_angle()),
        CrossShearModel::Element => (
            if total.trace > 0.0 {
                total.minor / total.trace
            } else {
                0.0
            },
            total.tensor.pmo_angle(),
        ),
    };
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
        distance_max: total.distance_max,
    }
}

/// The surface figures after one year of service, on one thread.
pub fn damage_figures(acc: &Accumulators, mesh: &CupMesh, s: &DamageSettings) -> DamageFigures {
    damage_figures_threaded(acc, mesh, s, 1)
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

/// Year by year under the paper's method (no geometry update): every year wears like the
/// first; creep follows Lee-Pienkowski's log law of the loaded time accumulated to the end of
/// each year, at each element's in-contact mean pressure.
pub fn yearly_constant_geometry(
    acc: &Accumulators,
    mesh: &CupMesh,
    s: &DamageSettings,
    years: u32,
    peak_pressure: f64,
) -> Vec<YearFigures> {
    let global_cs = acc.path_tensor.cross_shear();
    let first = damage_figures(acc, mesh, s);
    let law = law_index(s.wear_law);
    (1..=years)
        .map(|year| {
            let n = f64::from(year);
            let (mut creep, mut total) = (0.0f64, 0.0f64);
            for j in 0..mesh.len() {
                let contact_time = acc.contact_time[j];
                if contact_time <= 0.0 {
                    continue;
                }
                let d = element_damage(acc, j, global_cs, s);
                let c = creep_strain(contact_time * s.year_factor * n, d.mean_pressure) * s.liner_thickness;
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
        let one = damage_figures_threaded(acc, mesh, &s, 1);
        assert_eq!(one, damage_figures_threaded(acc, mesh, &s, 2));
        assert_eq!(one, damage_figures_threaded(acc, mesh, &s, 3));
        assert!(one.volumetric_wear[0] > 0.0 && one.cross_shear > 0.0);
    }
}
