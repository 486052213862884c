//! Wear factor laws (Eqs. 32, 33), Archard wear (Eq. 23) and Lee-Pienkowski creep
//! (Eq. 34 as docs/model.md section 6 reads it). The logarithms and the exponential are
//! the engine's `vecmath` (within 1-2 ulp of the library's), so that the damage evaluation's
//! loops over elements are vectorised; the functions are branch-free for the same reason.

use super::engine::vecmath::{exp, ln, log10};

/// One mm^3/(N m) in m^3/(N m): the literature's wear factor unit, converted once here.
pub const MM3_PER_NM: f64 = 1e-9;

/// Eq. 32 (Kang et al. 2008): `k = 3.28e-7 ln(CS) + 1.62e-6` mm^3/(N m), clamped at 0;
/// returned in m^3/(N m). Inlined, so that a caller's loop over elements vectorises.
#[inline]
pub fn kang2008(cross_shear: f64) -> f64 {
    kang2008_of_ln(ln(cross_shear))
}

/// Eq. 32 of `ln(CS)`, m^3/(N m).
#[inline]
fn kang2008_of_ln(ln_cs: f64) -> f64 {
    (3.28e-7 * ln_cs + 1.62e-6).max(0.0) * MM3_PER_NM
}

/// Eq. 33 (Kang et al. 2009): `k = exp(-13.1 + 0.19 ln(CS) - 0.29 p_mean)` mm^3/(N m) with
/// `p_mean` in MPa; returned in m^3/(N m). `mean_pressure` in Pa.
pub fn kang2009(cross_shear: f64, mean_pressure: f64) -> f64 {
    kang2009_of_ln(ln(cross_shear), mean_pressure)
}

/// Eq. 33 of `ln(CS)` and the mean pressure (Pa), m^3/(N m).
#[inline]
fn kang2009_of_ln(ln_cs: f64, mean_pressure: f64) -> f64 {
    exp(-13.1 + 0.19 * ln_cs - 0.29 * mean_pressure * 1e-6) * MM3_PER_NM
}

/// Eq. 32 and Eq. 33 together, with one logarithm of the cross-shear ratio, m^3/(N m)
/// (bit-identical to [`kang2008`] and [`kang2009`]). `mean_pressure` in Pa.
#[inline]
pub fn kang_factors(cross_shear: f64, mean_pressure: f64) -> [f64; 2] {
    let ln_cs = ln(cross_shear);
    [kang2008_of_ln(ln_cs), kang2009_of_ln(ln_cs, mean_pressure)]
}

/// Creep strain of Lee & Pienkowski (Eq. 34 read as in docs/model.md section 6):
/// `[3.491e-3 + 7.996e-4 (log10(t / min) - 4)] * p_mean / MPa`, clamped at 0.
/// `loaded_time` in s, `mean_pressure` in Pa; returns a strain, 1.
#[inline]
pub fn creep_strain(loaded_time: f64, mean_pressure: f64) -> f64 {
    // A product rather than a quotient (within an ulp of `loaded_time / 60`): the division
    // took a tenth of the damage evaluation's time (BENCHMARKS.md, "Decisions measured").
    let minutes = loaded_time * (1.0 / 60.0);
    let strain = ((3.491e-3 + 7.996e-4 * (log10(minutes) - 4.0)) * mean_pressure * 1e-6).max(0.0);
    if loaded_time > 0.0 && mean_pressure > 0.0 {
        strain
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creep_reproduces_the_papers_worked_example() {
        // Mean pressure 5.4 MPa, 8 mm liner, 1e6 cycles with 0.97 s of contact each: 0.158 mm.
        let creep = creep_strain(0.97 * 1e6, 5.4e6) * 0.008;
        assert!((creep - 0.158e-3).abs() < 0.01 * 0.158e-3, "{creep}");
    }

    #[test]
    fn wear_factors_match_the_papers_figures() {
        // Eq. 32 gives about 1.15e-6 mm^3/(N m) at the CS where Eq. 33 gives 0.87e-6 at 2 MPa.
        let cs = ((0.87e-6f64).ln() + 13.1 + 0.29 * 2.0) / 0.19;
        let cs = cs.exp();
        assert!((kang2009(cs, 2e6) / MM3_PER_NM - 0.87e-6).abs() < 1e-12);
        assert!(
            (kang2008(cs) / MM3_PER_NM - 1.15e-6).abs() < 0.01e-6,
            "{}",
            kang2008(cs) / MM3_PER_NM
        );
        assert_eq!(kang2008(0.0), 0.0);
        assert_eq!(kang2009(0.0, 1e6), 0.0);
        assert_eq!(kang2008(1e-4), 0.0);
    }

    #[test]
    fn the_paired_factors_are_the_single_laws() {
        for cs in [0.0, 1e-6, 0.01, 0.1, 0.3, 0.5] {
            for p in [0.0, 1e6, 5e6] {
                assert_eq!(kang_factors(cs, p), [kang2008(cs), kang2009(cs, p)]);
            }
        }
    }

    #[test]
    fn creep_is_never_negative() {
        assert_eq!(creep_strain(1e-3, 5e6), 0.0);
        assert_eq!(creep_strain(0.0, 5e6), 0.0);
        assert!(creep_strain(1e6, 5e6) > 0.0);
    }
}
