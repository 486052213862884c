//! From the accumulated sums to damage (docs/model.md sections 5-7): cross-shear, wear factors,
//! linear and volumetric wear under each law, creep and total penetration, scaled to a year of
//! service by the year factor.
//!
//! A year of service may be a mix of activities (walking, stair climbing, ...), each a run of
//! its own with its own cycles per year on the same cup mesh. Wear adds up over activities,
//! each with the wear factor of its own motion and pressure; creep follows Eq. 34 of the loaded
//! time summed over the year and the time-weighted mean pressure of all activities (docs/
//! coupling.md). A single run is the mix of one activity.

use super::accumulate::Accumulators;
pub use super::activity::{check_mix, law_index, Activity, DamageSettings, ElementDamage};
use super::cross_shear::OrientationTensor;
use super::engine::damage_block::DamageBlock;
use super::engine::kernel::InstructionSet;
#[cfg(target_arch = "x86_64")]
use super::engine::lanes::{Avx2, Avx512};
use super::engine::lanes::{Lanes, Portable};
use super::engine::threads::KernelThreads;
use super::mesh::CupMesh;
use crate::params::{CrossShearModel, WearLaw};

/// The damage of element `j` after one year of a mix of activities.
pub fn element_damage(activities: &[Activity], j: usize) -> ElementDamage {
    let mut block = DamageBlock::<1>::new();
    block.evaluate::<true>(activities, j, 1);
    block.element(0)
}

/// Visits the damage of every element `0..len` after one year of a mix of activities, in
/// order: [`element_damage`] of each, evaluated a block at a time.
pub fn for_each_element_damage(activities: &[Activity], len: usize, mut visit: impl FnMut(usize, ElementDamage)) {
    let mut block = DamageBlock::<BLOCK>::new();
    for start in (0..len).step_by(BLOCK) {
        let n = BLOCK.min(len - start);
        block.evaluate::<true>(activities, start, n);
        for i in 0..n {
            visit(start + i, block.element(i));
        }
    }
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

/// Sums and maxima over a run of elements; combined in a fixed order, so that the figures do
/// not depend on how many threads computed them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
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

/// Elements per chunk of the damage evaluation (the unit of its fixed summation order), a
/// multiple of [`BLOCK`].
const CHUNK: usize = 1024;

/// Elements evaluated together in the vectorised loops ([`DamageBlock`]).
const BLOCK: usize = 64;

/// Most activities in a mix.
pub const MAX_ACTIVITIES: usize = 16;

/// The figures' sums and maxima over the elements `range`, with the best instruction set;
/// without `EQ33`, Eq. 33's wear is 0.
fn partial<const EQ33: bool>(activities: &[Activity], mesh: &CupMesh, range: std::ops::Range<usize>) -> Partial {
    partial_as::<EQ33>(InstructionSet::detect(), activities, mesh, range)
}

/// [`partial`] compiled for the instruction set `set`, which this CPU must have (AVX-512 with
/// its DQ part, else AVX2 and FMA for it, else the portable lanes). Each gives the same
/// figures: the loops are the plain ones, vectorised without fused or reordered arithmetic.
fn partial_as<const EQ33: bool>(
    set: InstructionSet,
    activities: &[Activity],
    mesh: &CupMesh,
    range: std::ops::Range<usize>,
) -> Partial {
    assert!(set.available(), "{set:?} is not available on this CPU");
    match set {
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX-512F (asserted above) and DQ (tested here), the only
        // requirement of a function compiled with `target_feature(enable = "avx512f,avx512dq")`.
        InstructionSet::Avx512 if std::arch::is_x86_feature_detected!("avx512dq") => unsafe {
            partial_avx512::<EQ33>(activities, mesh, range)
        },
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX2 and FMA (asserted above for `Avx2`, tested here for
        // `Avx512`), the requirement of `target_feature(enable = "avx2,fma")`.
        InstructionSet::Avx512 | InstructionSet::Avx2
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") =>
        unsafe { partial_avx2::<EQ33>(activities, mesh, range) },
        _ => partial_with::<Portable, EQ33>(activities, mesh, range),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
fn partial_avx512<const EQ33: bool>(activities: &[Activity], mesh: &CupMesh, range: std::ops::Range<usize>) -> Partial {
    partial_with::<Avx512, EQ33>(activities, mesh, range)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn partial_avx2<const EQ33: bool>(activities: &[Activity], mesh: &CupMesh, range: std::ops::Range<usize>) -> Partial {
    partial_with::<Avx2, EQ33>(activities, mesh, range)
}

/// Interleaved parts of each sum and maximum of [`partial_with`], so that its additions
/// vectorise: element `i` of a block goes to part `i % SUM_LANES`, and the parts are added in
/// a fixed order at the end.
const SUM_LANES: usize = 8;

/// Sums of [`Partial`] in [`SUM_LANES`] parts: volume under the three laws, work, the tensor's
/// three components, minor eigenvalue and trace.
const SUMS: usize = 9;

/// Maxima of [`Partial`] in parts: linear wear under the three laws, creep, total, mean
/// pressure, distance.
const MAXIMA: usize = 7;

const _: () = assert!(CHUNK.is_multiple_of(BLOCK) && BLOCK.is_multiple_of(SUM_LANES));

/// Most vectors holding a sum's [`SUM_LANES`] parts: one of eight lanes (AVX-512) or two of
/// four.
const MAX_PARTS: usize = 2;

/// A block at a time: the elements' geometry, their damage ([`DamageBlock`]), then their sums
/// and maxima (a block's tail past the range, and elements that bore no load, add zeros),
/// held in vectors of `L`: part `l` of a sum is lane `l % L::WIDTH` of its vector
/// `l / L::WIDTH`, so that every instruction set adds the same numbers in the same order.
#[inline(always)]
fn partial_with<L: Lanes, const EQ33: bool>(
    activities: &[Activity],
    mesh: &CupMesh,
    range: std::ops::Range<usize>,
) -> Partial {
    const { assert!(SUM_LANES.is_multiple_of(L::WIDTH) && SUM_LANES / L::WIDTH <= MAX_PARTS) };
    let parts = SUM_LANES / L::WIDTH;
    let zero = L::splat(0.0);
    let mut sums = [[zero; MAX_PARTS]; SUMS];
    let mut maxima = [[zero; MAX_PARTS]; MAXIMA];
    let mut block = DamageBlock::<BLOCK>::new();
    let cols = mesh.cols();
    for start in range.clone().step_by(BLOCK) {
        let len = BLOCK.min(range.end - start);
        // A block no activity loaded adds nothing: its sums are all zero. (A fold without an
        // early exit, so that the test vectorises.)
        let loaded = activities.iter().any(|a| {
            a.acc.contact_time[start..start + len]
                .iter()
                .fold(false, |any, t| any | (*t > 0.0))
        });
        if !loaded {
            continue;
        }
        // The block's geometry, a run of columns of each row it crosses at a time.
        let mut i = 0;
        while i < len {
            let (row, col) = ((start + i) / cols, (start + i) % cols);
            let n = (cols - col).min(len - i);
            block.area[i..i + n].fill(mesh.row_area[row]);
            block.sin_phi[i..i + n].copy_from_slice(&mesh.col_sin[col..col + n]);
            block.cos_phi[i..i + n].copy_from_slice(&mesh.col_cos[col..col + n]);
            i += n;
        }
        block.evaluate::<EQ33>(activities, start, len);
        block.clear_tail(len);
        for base in (0..BLOCK).step_by(L::WIDTH) {
            let p = (base / L::WIDTH) % parts;
            let at = |x: &[f64; BLOCK]| L::load(&x[base..base + L::WIDTH]);
            let area = at(&block.area);
            for k in 0..3 {
                let h = at(&block.wear_by_law[k]);
                sums[k][p] = sums[k][p].add(h.mul(area));
                maxima[k][p] = h.max(maxima[k][p]);
            }
            sums[3][p] = sums[3][p].add(area.mul(at(&block.work)));
            for k in 0..3 {
                sums[4 + k][p] = sums[4 + k][p].add(at(&block.tensor[k]));
            }
            sums[7][p] = sums[7][p].add(at(&block.minor));
            sums[8][p] = sums[8][p].add(at(&block.trace));
            maxima[3][p] = at(&block.creep).max(maxima[3][p]);
            maxima[4][p] = at(&block.total).max(maxima[4][p]);
            maxima[5][p] = at(&block.mean_pressure).max(maxima[5][p]);
            maxima[6][p] = at(&block.distance).max(maxima[6][p]);
        }
    }
    // The parts in lane order.
    let lanes = |vectors: &[L; MAX_PARTS]| {
        let mut out = [0.0; SUM_LANES];
        for (p, v) in vectors[..parts].iter().enumerate() {
            v.store(&mut out[p * L::WIDTH..(p + 1) * L::WIDTH]);
        }
        out
    };
    let sum = |k: usize| lanes(&sums[k]).iter().fold(0.0, |a, x| a + x);
    let max = |k: usize| lanes(&maxima[k]).iter().fold(0.0f64, |a, x| a.max(*x));
    Partial {
        linear_max: [max(0), max(1), max(2)],
        volume: [sum(0), sum(1), sum(2)],
        creep_max: max(3),
        total_max: max(4),
        mean_pressure_max: max(5),
        distance_max: max(6),
        work: sum(3),
        minor: sum(7),
        trace: sum(8),
        tensor: OrientationTensor {
            xx: sum(4),
            xy: sum(5),
            yy: sum(6),
        },
    }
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

/// The surface figures after one year of service of a mix of activities (docs/model.md sections
/// 5-7), computed over chunks of elements split between `threads`: the even chunks combined
/// in order, the odd ones likewise, then the two, so the result is the same for any thread
/// count; nothing is allocated. 1 to 16 activities that pass [`check_mix`], all on `mesh`.
pub fn mix_figures_threaded(activities: &[Activity], mesh: &CupMesh, threads: &KernelThreads) -> DamageFigures {
    mix_figures::<true>(activities, mesh, threads)
}

/// [`damage_figures_threaded`] for the selected wear law only: the figures of the other laws
/// (`linear_wear` and `volumetric_wear` at their indices) are NaN, the rest are the same
/// numbers. Where the selected law is not Eq. 33, its exponential is not evaluated: what the
/// FMU's outputs need, about a quarter faster (BENCHMARKS.md).
pub fn selected_law_figures_threaded(
    acc: &Accumulators,
    mesh: &CupMesh,
    s: &DamageSettings,
    threads: &KernelThreads,
) -> DamageFigures {
    let activities = [Activity::new(acc, *s)];
    let law = law_index(s.wear_law);
    let mut figures = match s.wear_law {
        WearLaw::Kang2009 => mix_figures::<true>(&activities, mesh, threads),
        _ => mix_figures::<false>(&activities, mesh, threads),
    };
    for k in (0..3).filter(|&k| k != law) {
        figures.linear_wear[k] = f64::NAN;
        figures.volumetric_wear[k] = f64::NAN;
    }
    figures
}

/// [`mix_figures_threaded`]; without `EQ33`, Eq. 33's wear is 0.
fn mix_figures<const EQ33: bool>(activities: &[Activity], mesh: &CupMesh, threads: &KernelThreads) -> DamageFigures {
    debug_assert!(check_mix(activities).is_ok() && activities.iter().all(|a| a.acc.contact_time.len() == mesh.len()));
    assert!(
        (1..=MAX_ACTIVITIES).contains(&activities.len()),
        "a mix has 1 to {MAX_ACTIVITIES} activities"
    );
    // Chunks dealt alternately to two folds (the contacted elements gather in a band of
    // rows), each in chunk order, the even one's total then merged with the odd one's: the
    // same order on one thread as on two, and nothing to keep per chunk.
    let fold = |parity: usize| {
        (parity * CHUNK..mesh.len())
            .step_by(2 * CHUNK)
            .fold(Partial::default(), |sum, start| {
                sum.merge(&partial::<EQ33>(
                    activities,
                    mesh,
                    start..(start + CHUNK).min(mesh.len()),
                ))
            })
    };
    let (mut even, mut odd) = (Partial::default(), Partial::default());
    threads.join(|| odd = fold(1), || even = fold(0));
    let total = even.merge(&odd);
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

/// One year of service under the paper's constant geometry (docs/model.md section 7).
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
    /// Largest in-contact mean pressure over the year's simulated cycles, Pa: on an updated
    /// surface the surface's, found between the element centres (`crate::model::worn_peak`),
    /// else the largest element's.
    pub mean_pressure_max: f64,
    /// Largest update gain of the year's surface updates, `(K/Gamma) k_j s_j N` over the
    /// elements and blocks (`crate::model::evolution`), 1; 0 under the constant geometry.
    pub update_gain: f64,
    /// Largest update gain per cycle of the year's blocks, `(K/Gamma) k_j s_j`, 1/cycle; 0
    /// under the constant geometry.
    pub gain_per_cycle: f64,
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
    let mut elements: Vec<ElementDamage> = Vec::new();
    for_each_element_damage(activities, mesh.len(), |_, d| {
        if d.loaded_time > 0.0 {
            elements.push(d)
        }
    });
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
                update_gain: 0.0,
                gain_per_cycle: 0.0,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HipModel;
    use crate::params::Params;

    /// A model after most of a walking cycle at rho 90, in the cross-shear mode `model`.
    fn walked(cross_shear_model: CrossShearModel) -> HipModel {
        let mut model = HipModel::builtin_walking(
            Params {
                mesh_resolution: 90,
                cross_shear_model,
                ..Params::default()
            },
            1.0,
        )
        .unwrap();
        model.advance_to(0.8).unwrap();
        model
    }

    #[test]
    fn every_instruction_set_gives_the_same_figures() {
        for mode in [CrossShearModel::Element, CrossShearModel::Global] {
            let model = walked(mode);
            let activities = [Activity::new(model.accumulators(), model.damage_settings())];
            let mesh = model.mesh();
            // The dispatched (vectorised) evaluation against the plain one, element for element
            // and in sum: no fused or reordered arithmetic.
            let plain = partial_as::<true>(InstructionSet::Portable, &activities, mesh, 0..mesh.len());
            for set in [InstructionSet::Avx512, InstructionSet::Avx2] {
                if set.available() {
                    assert_eq!(
                        partial_as::<true>(set, &activities, mesh, 0..mesh.len()),
                        plain,
                        "{set:?}"
                    );
                    assert_eq!(
                        partial_as::<false>(set, &activities, mesh, 0..mesh.len()),
                        partial_as::<false>(InstructionSet::Portable, &activities, mesh, 0..mesh.len()),
                        "{set:?} without Eq. 33"
                    );
                }
            }
            assert!(plain.volume[0] > 0.0 && plain.creep_max > 0.0 && plain.trace > 0.0);
        }
    }

    /// Each element's damage from the sums with the standard library's logarithm and
    /// exponential, as docs/model.md sections 5-7 write it, against the vectorised evaluation; and
    /// the figures' maxima are the elements' maxima.
    #[test]
    fn element_damage_follows_the_model_and_makes_the_figures() {
        let model = walked(CrossShearModel::Element);
        let (acc, mesh, s) = (model.accumulators(), model.mesh(), model.damage_settings());
        let activities = [Activity::new(acc, s)];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs();
        let (mut loaded, mut linear_max, mut creep_max) = (0, 0.0f64, 0.0f64);
        for_each_element_damage(&activities, mesh.len(), |j, d| {
            assert_eq!(d, element_damage(&activities, j));
            linear_max = linear_max.max(d.wear_kang2008);
            creep_max = creep_max.max(d.creep);
            if acc.contact_time[j] <= 0.0 {
                assert_eq!(d, ElementDamage::default());
                return;
            }
            loaded += 1;
            let t = acc.tensor(j);
            let cs = (t.lambda_min() / t.trace()).min(0.5);
            let p = acc.pressure_time[j] / acc.contact_time[j];
            let work = acc.pressure_distance[j] * s.year_factor;
            let k2008 = (3.28e-7 * cs.ln() + 1.62e-6).max(0.0) * 1e-9;
            let k2009 = (-13.1 + 0.19 * cs.ln() - 0.29 * p * 1e-6).exp() * 1e-9;
            let minutes = acc.contact_time[j] * s.year_factor / 60.0;
            let creep = ((3.491e-3 + 7.996e-4 * (minutes.log10() - 4.0)) * p * 1e-6).max(0.0) * s.liner_thickness;
            assert!(close(d.cross_shear, cs) && close(d.mean_pressure, p), "element {j}");
            assert!(
                close(d.wear_kang2008, k2008 * work) && close(d.wear_kang2009, k2009 * work),
                "element {j}"
            );
            assert!(close(d.creep, creep) && close(d.total, d.wear + creep), "element {j}");
        });
        let figures = damage_figures(acc, mesh, &s);
        assert!(loaded > 1000);
        assert_eq!(figures.linear_wear[0], linear_max);
        assert_eq!(figures.creep_max, creep_max);
    }

    /// The selected law's figures are the full evaluation's, for each law and cross-shear
    /// model; the other laws' wear is NaN.
    #[test]
    fn the_selected_laws_figures_are_the_full_evaluations() {
        for mode in [CrossShearModel::Element, CrossShearModel::Global] {
            let model = walked(mode);
            let (acc, mesh) = (model.accumulators(), model.mesh());
            for wear_law in [WearLaw::Kang2008, WearLaw::Kang2009, WearLaw::Constant] {
                let s = DamageSettings {
                    wear_law,
                    ..model.damage_settings()
                };
                let threads = KernelThreads::new(2);
                let (full, selected) = (
                    damage_figures_threaded(acc, mesh, &s, &threads),
                    selected_law_figures_threaded(acc, mesh, &s, &threads),
                );
                let law = law_index(wear_law);
                let mut expected = full;
                for k in (0..3).filter(|&k| k != law) {
                    assert!(selected.linear_wear[k].is_nan() && selected.volumetric_wear[k].is_nan());
                    expected.linear_wear[k] = selected.linear_wear[k];
                    expected.volumetric_wear[k] = selected.volumetric_wear[k];
                }
                assert!(full.volumetric_wear[law] > 0.0 && full.total_penetration_max > full.creep_max);
                assert_eq!(
                    format!("{selected:?}"),
                    format!("{expected:?}"),
                    "{wear_law:?}, {mode:?}"
                );
            }
        }
    }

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
