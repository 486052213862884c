//! The damage of a block of consecutive elements (docs/model.md sections 5-7), one array per
//! quantity, in branch-free loops that the compiler vectorises (with [`super::vecmath`]'s
//! logarithm and exponential): the per-element arithmetic behind [`super::damage`]'s element
//! damage, maps and figures, so that all three agree exactly.
//!
//! An element's year adds up over the activities of a mix in their order; each activity
//! contributes only where the element was in contact in it.

use crate::params::CrossShearModel;
use crate::surface::activity::{law_index, Activity, ElementDamage};
use crate::surface::cross_shear::element_tensor;
use crate::surface::wear::{creep_strain, kang2008, kang_factors};

/// `*sum + x` where `cond` holds, `*sum` unchanged elsewhere (a select, no branch); with
/// `FIRST`, `*sum` is taken as zero (the first activity starts the sums).
#[inline(always)]
fn add_where<const FIRST: bool>(cond: bool, sum: &mut f64, x: f64) {
    let before = if FIRST { 0.0 } else { *sum };
    *sum = if cond { before + x } else { before };
}

/// The damage of up to `N` consecutive elements after one year of a mix of activities, and
/// what the surface figures need of them.
#[derive(Debug, Clone)]
pub(crate) struct DamageBlock<const N: usize> {
    /// Each element's area, m^2, set by the caller (0 where the weighted tensor sums are not
    /// wanted).
    pub(crate) area: [f64; N],
    /// Sine of each element's azimuth, set by the caller.
    pub(crate) sin_phi: [f64; N],
    /// Cosine of each element's azimuth, set by the caller.
    pub(crate) cos_phi: [f64; N],
    /// [`ElementDamage::cross_shear`], 1.
    pub(crate) cross_shear: [f64; N],
    /// [`ElementDamage::wear_factor`], m^3/(N m).
    pub(crate) wear_factor: [f64; N],
    /// Linear wear per year under Eq. 32, Eq. 33 and the constant law, m/yr.
    pub(crate) wear_by_law: [[f64; N]; 3],
    /// Linear wear per year under the selected law, m/yr.
    pub(crate) wear: [f64; N],
    /// Creep after one year, m.
    pub(crate) creep: [f64; N],
    /// Selected wear plus creep after one year, m.
    pub(crate) total: [f64; N],
    /// In-contact mean pressure over the year, Pa.
    pub(crate) mean_pressure: [f64; N],
    /// Loaded time in one year of service, s.
    pub(crate) loaded_time: [f64; N],
    /// `sum P ds` in one year of service, N/m.
    pub(crate) work: [f64; N],
    /// `sum ds` in one year of service, m.
    pub(crate) distance: [f64; N],
    /// The element's tensor in the cup frame (e1, e2), weighted by area times year factor
    /// and summed over the activities where it was loaded and slid, N m.
    pub(crate) tensor: [[f64; N]; 3],
    /// Its smaller eigenvalue, weighted and summed alike, N m.
    pub(crate) minor: [f64; N],
    /// Its trace, weighted and summed alike, N m.
    pub(crate) trace: [f64; N],
    /// `sum P dt` in one year of service, Pa s (scratch).
    pressure_time: [f64; N],
    /// Cross-shear ratio times loaded time, s (scratch).
    cross_shear_time: [f64; N],
    /// Selected wear factor times loaded time, m^3 s/(N m) (scratch).
    factor_time: [f64; N],
    /// The activity's cross-shear ratio, 1 (scratch).
    ratio: [f64; N],
    /// The activity's in-contact mean pressure, Pa (scratch).
    pressure: [f64; N],
}

impl<const N: usize> DamageBlock<N> {
    /// A block with zero geometry.
    pub(crate) fn new() -> Self {
        let zero = [0.0; N];
        DamageBlock {
            area: zero,
            sin_phi: zero,
            cos_phi: zero,
            cross_shear: zero,
            wear_factor: zero,
            wear_by_law: [zero; 3],
            wear: zero,
            creep: zero,
            total: zero,
            mean_pressure: zero,
            loaded_time: zero,
            work: zero,
            distance: zero,
            tensor: [zero; 3],
            minor: zero,
            trace: zero,
            pressure_time: zero,
            cross_shear_time: zero,
            factor_time: zero,
            ratio: zero,
            pressure: zero,
        }
    }

    /// Evaluates the elements `start..start + len` (`len <= N`) of a mix of 1 or more
    /// activities that pass [`super::damage::check_mix`], with the geometry set before.
    /// Without `EQ33`, Eq. 33's factor (its exponential) is not evaluated and its wear is 0.
    #[inline(always)]
    pub(crate) fn evaluate<const EQ33: bool>(&mut self, activities: &[Activity], start: usize, len: usize) {
        assert!(len <= N);
        let (first, rest) = activities.split_first().expect("a mix has an activity");
        let (law, liner) = (first.settings.wear_law, first.settings.liner_thickness);
        if rest.is_empty() {
            self.add_activity::<true, true, EQ33>(first, start, len);
            self.finish::<true>(law, liner, len);
        } else {
            self.add_activity::<true, false, EQ33>(first, start, len);
            for activity in rest {
                self.add_activity::<false, false, EQ33>(activity, start, len);
            }
            self.finish::<false>(law, liner, len);
        }
    }

    /// Adds one activity's year to the sums of the elements `start..start + len` (with
    /// `FIRST`, starts them). With `ONLY` (the mix's only activity, so also `FIRST`) it keeps
    /// the activity's own cross-shear ratio, mean pressure and selected wear factor, which are
    /// the year's, instead of the time-weighted sums [`DamageBlock::finish`] divides for a mix.
    /// Without `EQ33`, Eq. 33's factor is taken as 0.
    #[inline(always)]
    fn add_activity<const FIRST: bool, const ONLY: bool, const EQ33: bool>(
        &mut self,
        activity: &Activity,
        start: usize,
        len: usize,
    ) {
        let (acc, s) = (activity.acc, &activity.settings);
        let range = start..start + len;
        let contact_time = &acc.contact_time[range.clone()];
        let pressure_time = &acc.pressure_time[range.clone()];
        let pressure_distance = &acc.pressure_distance[range.clone()];
        let tensor_xx = &acc.tensor_xx[range.clone()];
        let tensor_xy = &acc.tensor_xy[range.clone()];
        let distance = &acc.distance[range];
        let year_factor = s.year_factor;
        let constant = s.constant_wear_factor;
        let law = law_index(s.wear_law);
        let global = match s.cross_shear_model {
            CrossShearModel::Global => Some(activity.global_cross_shear),
            CrossShearModel::Element => None,
        };
        for i in 0..len {
            let loaded = contact_time[i] > 0.0;
            add_where::<FIRST>(true, &mut self.distance[i], distance[i] * year_factor);
            let t = element_tensor(pressure_distance[i], tensor_xx[i], tensor_xy[i]);
            let (lambda_min, trace) = (t.lambda_min(), t.trace());
            let weighed = loaded && trace > 0.0;
            let weight = self.area[i] * year_factor;
            let turned = t.turned((self.sin_phi[i], self.cos_phi[i]));
            add_where::<FIRST>(weighed, &mut self.tensor[0][i], weight * turned.xx);
            add_where::<FIRST>(weighed, &mut self.tensor[1][i], weight * turned.xy);
            add_where::<FIRST>(weighed, &mut self.tensor[2][i], weight * turned.yy);
            add_where::<FIRST>(weighed, &mut self.minor[i], weight * lambda_min);
            add_where::<FIRST>(weighed, &mut self.trace[i], weight * trace);
            self.ratio[i] = match global {
                Some(ratio) => ratio,
                None => t.cross_shear_from(lambda_min),
            };
            self.pressure[i] = pressure_time[i] / contact_time[i];
        }
        // The wear factors in a loop of their own, after the square root and the divisions:
        // measured faster than one loop (BENCHMARKS.md, "Decisions measured").
        for i in 0..len {
            let loaded = contact_time[i] > 0.0;
            let (cross_shear, mean_pressure) = (self.ratio[i], self.pressure[i]);
            let [k2008, k2009] = if EQ33 {
                kang_factors(cross_shear, mean_pressure)
            } else {
                [kang2008(cross_shear), 0.0]
            };
            let work = pressure_distance[i] * year_factor;
            let loaded_time = contact_time[i] * year_factor;
            let factor = match law {
                0 => k2008,
                1 => k2009,
                _ => constant,
            };
            add_where::<FIRST>(loaded, &mut self.wear_by_law[0][i], k2008 * work);
            add_where::<FIRST>(loaded, &mut self.wear_by_law[1][i], k2009 * work);
            add_where::<FIRST>(loaded, &mut self.wear_by_law[2][i], constant * work);
            add_where::<FIRST>(loaded, &mut self.work[i], work);
            add_where::<FIRST>(loaded, &mut self.loaded_time[i], loaded_time);
            if ONLY {
                self.cross_shear[i] = cross_shear;
                self.mean_pressure[i] = mean_pressure;
                self.wear_factor[i] = factor;
            } else {
                add_where::<FIRST>(loaded, &mut self.pressure_time[i], pressure_time[i] * year_factor);
                add_where::<FIRST>(loaded, &mut self.cross_shear_time[i], cross_shear * loaded_time);
                add_where::<FIRST>(loaded, &mut self.factor_time[i], factor * loaded_time);
            }
        }
    }

    /// The elements' year from the sums: zero where an element bore no load. With `SINGLE`
    /// (a mix of one activity) the year's cross-shear ratio, mean pressure and wear factor are
    /// the activity's, kept by [`DamageBlock::add_activity`]: the quotients of its year-scaled
    /// sums would be the same numbers to round-off, at three sums and three divisions per
    /// element more.
    #[inline(always)]
    // One index over a dozen arrays in step is the loop the compiler vectorises.
    #[allow(clippy::needless_range_loop)]
    fn finish<const SINGLE: bool>(&mut self, law: crate::params::WearLaw, liner_thickness: f64, len: usize) {
        let law = law_index(law);
        let selected = self.wear_by_law[law];
        for i in 0..len {
            let loaded_time = self.loaded_time[i];
            let loaded = loaded_time > 0.0;
            let (wear, work) = (selected[i], self.work[i]);
            let (wear_factor, mean_pressure, cross_shear) = if SINGLE {
                (self.wear_factor[i], self.mean_pressure[i], self.cross_shear[i])
            } else {
                // Without sliding there is no wear to divide: the factor is then the
                // time-weighted mean.
                let (numerator, denominator) = if work > 0.0 {
                    (wear, work)
                } else {
                    (self.factor_time[i], loaded_time)
                };
                (
                    numerator / denominator,
                    self.pressure_time[i] / loaded_time,
                    self.cross_shear_time[i] / loaded_time,
                )
            };
            let creep = creep_strain(loaded_time, mean_pressure) * liner_thickness;
            self.cross_shear[i] = if loaded { cross_shear } else { 0.0 };
            self.wear_factor[i] = if loaded { wear_factor } else { 0.0 };
            self.wear[i] = if loaded { wear } else { 0.0 };
            self.creep[i] = if loaded { creep } else { 0.0 };
            self.total[i] = if loaded { wear + creep } else { 0.0 };
            self.mean_pressure[i] = if loaded { mean_pressure } else { 0.0 };
        }
        // The sums of an element without load hold zeros already (every addition was where
        // it was in contact), but for a zero year factor.
        let [wear08, wear09, wear_constant] = &mut self.wear_by_law;
        for sums in [wear08, wear09, wear_constant, &mut self.work] {
            for (x, t) in sums[..len].iter_mut().zip(&self.loaded_time[..len]) {
                *x = if *t > 0.0 { *x } else { 0.0 };
            }
        }
    }

    /// Zeroes, past the first `len` elements, what the surface figures add up: area, wear,
    /// creep, total, mean pressure, work, distance and the weighted tensor sums.
    pub(crate) fn clear_tail(&mut self, len: usize) {
        let [wear08, wear09, wear_constant] = &mut self.wear_by_law;
        let [xx, xy, yy] = &mut self.tensor;
        for values in [
            &mut self.area,
            wear08,
            wear09,
            wear_constant,
            &mut self.creep,
            &mut self.total,
            &mut self.mean_pressure,
            &mut self.work,
            &mut self.distance,
            xx,
            xy,
            yy,
            &mut self.minor,
            &mut self.trace,
        ] {
            values[len..].fill(0.0);
        }
    }

    /// Element `i` of the block.
    pub(crate) fn element(&self, i: usize) -> ElementDamage {
        ElementDamage {
            cross_shear: self.cross_shear[i],
            wear_factor: self.wear_factor[i],
            wear_kang2008: self.wear_by_law[0][i],
            wear_kang2009: self.wear_by_law[1][i],
            wear_constant: self.wear_by_law[2][i],
            wear: self.wear[i],
            creep: self.creep[i],
            total: self.total[i],
            mean_pressure: self.mean_pressure[i],
            loaded_time: self.loaded_time[i],
            work: self.work[i],
            distance: self.distance[i],
        }
    }
}
