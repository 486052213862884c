//! Natural and base-10 logarithms and the exponential on `f64`, written with bit operations,
//! selects and polynomials only: no branch and no library call, so that a loop over elements
//! calling them is vectorised by the compiler (eight elements at a time with AVX-512), where
//! `f64::ln` and `f64::exp` are a call per element. The damage evaluation (docs/model.md sections
//! 5-6: Eqs. 32-34) uses them for every element, so its figures and the maps agree exactly.
//!
//! Accuracy against the standard library (tests below, 200,000 arguments each over the
//! damage evaluation's ranges and beyond): within 1 ulp for `ln` and `exp`, within 2 ulp for
//! `log10`. Special values follow IEEE 754: `ln(0) = -inf`, `ln(x < 0) = NaN`,
//! `ln(inf) = inf`, `exp(-inf) = 0`, `exp(inf) = inf`, NaN stays NaN.

/// `ln 2` split so that `k * LN2_HI` is exact for `|k| < 2^11`: its upper 21 bits.
const LN2_HI: f64 = 0.6931467056274414;
/// `ln 2 - LN2_HI`, to double precision.
const LN2_LO: f64 = 4.7493250390316726e-7;
/// `1 / ln 2`.
const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// `1 / ln 10`.
const LOG10_E: f64 = std::f64::consts::LOG10_E;
/// `2^52`, the float whose last mantissa bit is 1.
const TWO52: f64 = 4503599627370496.0;
/// `1.5 * 2^52`: adding it rounds a float of magnitude below `2^51` to an integer held in the
/// low mantissa bits.
const ROUNDER: f64 = 6755399441055744.0;
/// `2^54`, which lifts a subnormal into the normal range.
const TWO54: f64 = 18014398509481984.0;
const MANTISSA_BITS: u64 = 0x000f_ffff_ffff_ffff;
const EXPONENT_BITS: u64 = 0x7ff;
const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;

/// `2 atanh(s) = 2 s + s R(s^2)` with `R(z) = sum_k 2/(2k+1) z^k` approximated by
/// `z (c_1 + c_2 z + ... + c_7 z^6)`: these `c_k`, the polynomial of least largest error over
/// `0 <= z <= ((sqrt 2 - 1) / (sqrt 2 + 1))^2` (`|s| <= 0.1716`, the reduced mantissa's range),
/// fitted by Remez's exchange in 50-digit arithmetic (`scripts/fit_log_series.py`), whose
/// error is below 3.6e-18 with the coefficients rounded to `f64` (the logarithm's relative
/// error from it, about half that, is under a sixtieth of an ulp). Ten terms of `R`'s own
/// series would be needed for the same accuracy.
const LN_SERIES: [f64; 7] = [
    0.6666666666666734,
    0.3999999999941468,
    0.28571428742387506,
    0.22222198573194624,
    0.18183564325667612,
    0.15314050562235684,
    0.14795949610789685,
];

/// `exp(r) = sum_k r^k / k!`, `k = 0..13` (for `|r| < 0.347`, the next term is below 5e-18).
const EXP_SERIES: [f64; 14] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
    1.0 / 479001600.0,
    1.0 / 6227020800.0,
];

/// A small non-negative integer held in an `u64` as an `f64`, exactly, without an integer
/// conversion instruction (which AVX2 lacks for 64-bit lanes).
#[inline(always)]
fn small_to_f64(n: u64) -> f64 {
    f64::from_bits(TWO52.to_bits() | n) - TWO52
}

/// `2^k` for `-1022 <= k <= 1023`.
#[inline(always)]
fn pow2(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// The natural logarithm, within 1 ulp.
///
/// `x = 2^e m` with `m` in `[sqrt(1/2), sqrt(2))`; `ln m = ln(1 + f) = 2 atanh(s)` with
/// `s = f / (2 + f)`, written as `f - f^2/2 + s (f^2/2 + R)` so that the leading terms are
/// exact (`R` from the fitted polynomial `LN_SERIES`); `e ln 2` is added in two parts.
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let tiny = x < f64::MIN_POSITIVE;
    let scaled = if tiny { x * TWO54 } else { x };
    let bits = scaled.to_bits();
    let mantissa = f64::from_bits((bits & MANTISSA_BITS) | ONE_BITS);
    let large = mantissa > std::f64::consts::SQRT_2;
    let m = if large { 0.5 * mantissa } else { mantissa };
    let exponent = small_to_f64((bits >> 52) & EXPONENT_BITS) - 1023.0 + if large { 1.0 } else { 0.0 }
        - if tiny { 54.0 } else { 0.0 };
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    // Estrin's scheme (pairs, then pairs of pairs in z^2, z^4): a dependency chain half as
    // long as Horner's, at two products more, measured faster in the damage evaluation's
    // loop (BENCHMARKS.md, "Decisions measured").
    let c = &LN_SERIES;
    let z2 = z * z;
    let z4 = z2 * z2;
    let series = ((c[0] + c[1] * z) + (c[2] + c[3] * z) * z2) + ((c[4] + c[5] * z) + c[6] * z2) * z4;
    let r = z * series;
    let half_f2 = 0.5 * f * f;
    let value = exponent * LN2_HI - ((half_f2 - (s * (half_f2 + r) + exponent * LN2_LO)) - f);
    if x == 0.0 {
        f64::NEG_INFINITY
    } else if x == f64::INFINITY {
        x
    } else if x > 0.0 {
        value
    } else {
        f64::NAN
    }
}

/// The base-10 logarithm, `ln(x) / ln 10`, within 2 ulp.
#[inline(always)]
pub fn log10(x: f64) -> f64 {
    ln(x) * LOG10_E
}

/// The exponential, within 1 ulp.
///
/// `x = k ln 2 + r` with the integer `k` nearest `x / ln 2` and `|r| <= ln(2)/2` (`k ln 2`
/// taken off in two parts); `exp(r)` from its series, times `2^k` in two factors so that
/// subnormal results need no special case.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    // Beyond these, the result is 0 or infinite; NaN passes through.
    let x = x.clamp(-746.0, 710.0);
    let rounded = x * LOG2_E + ROUNDER;
    let k = rounded - ROUNDER;
    let k_int = rounded.to_bits() as i64 - ROUNDER.to_bits() as i64;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // The terms from r^2 on by Estrin's scheme, as in `ln`; the first two by Horner's, so that
    // the leading terms keep their accuracy.
    let c = &EXP_SERIES;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let pair = |k: usize| c[k] + c[k + 1] * r;
    let tail = ((pair(2) + pair(4) * r2) + (pair(6) + pair(8) * r2) * r4) + (pair(10) + pair(12) * r2) * r8;
    let series = c[0] + r * (c[1] + r * tail);
    let half = k_int >> 1;
    series * pow2(half) * pow2(k_int - half)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite floats of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert!(
            a.is_finite() && b.is_finite() && (a >= 0.0) == (b >= 0.0),
            "{a} against {b}"
        );
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// `n` uniform numbers in [0, 1), from the unit tests' seeded generator.
    fn uniforms(n: usize) -> impl Iterator<Item = f64> {
        let mut next = crate::testing::uniform(0x9e37_79b9_7f4a_7c15);
        (0..n).map(move |_| next())
    }

    fn worst(f: impl Fn(f64) -> f64, reference: impl Fn(f64) -> f64, args: impl Iterator<Item = f64>) -> u64 {
        args.map(|x| ulps(f(x), reference(x))).max().unwrap()
    }

    #[test]
    fn ln_and_log10_are_within_one_and_two_ulp_of_the_library() {
        // log-uniform over the whole normal and subnormal range, and uniform over [0.5, 2]
        // (where ln is near 0) and (0, 0.5] (the cross-shear ratios).
        let wide = || uniforms(200_000).map(|u| 2f64.powf(-1074.0 + u * 2097.0));
        let near_one = || uniforms(200_000).map(|u| 0.5 + 1.5 * u);
        let ratios = || uniforms(200_000).map(|u| 0.5 * (1.0 - u));
        for (name, args) in [
            ("wide", wide().collect::<Vec<_>>()),
            ("near 1", near_one().collect()),
            ("ratios", ratios().collect()),
        ] {
            let w = worst(ln, f64::ln, args.iter().copied());
            assert!(w <= 1, "ln over the {name} range: {w} ulp");
            let w = worst(log10, f64::log10, args.iter().copied());
            assert!(w <= 2, "log10 over the {name} range: {w} ulp");
        }
        for x in [1.0, 2.0, 0.5, f64::MIN_POSITIVE, 5e-324, f64::MAX, 1e-300] {
            assert!(ulps(ln(x), x.ln()) <= 1, "ln({x})");
        }
    }

    #[test]
    fn exp_is_within_one_ulp_of_the_library() {
        let wide = uniforms(200_000).map(|u| -745.0 + u * (709.7 + 745.0));
        let wear_factor_exponents = uniforms(200_000).map(|u| -60.0 + u * 50.0);
        let small = uniforms(200_000).map(|u| -1.0 + 2.0 * u);
        for (name, args) in [
            ("wide", wide.collect::<Vec<_>>()),
            ("Eq. 33's", wear_factor_exponents.collect()),
            ("small", small.collect()),
        ] {
            // Results below the normal range lose bits in either implementation: compare
            // them absolutely.
            let w = args
                .iter()
                .filter(|x| x.exp() >= f64::MIN_POSITIVE)
                .map(|&x| ulps(exp(x), x.exp()))
                .max()
                .unwrap();
            assert!(w <= 1, "exp over the {name} range: {w} ulp");
        }
        for x in [-740.0, -744.0, -708.5] {
            assert!((exp(x) - x.exp()).abs() <= 2.0 * 5e-324, "exp({x})");
        }
        assert_eq!(exp(0.0), 1.0);
    }

    #[test]
    fn special_values_follow_ieee() {
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert_eq!(ln(-0.0), f64::NEG_INFINITY);
        assert!(ln(-1.0).is_nan() && ln(f64::NAN).is_nan() && ln(f64::NEG_INFINITY).is_nan());
        assert_eq!(ln(f64::INFINITY), f64::INFINITY);
        assert_eq!(log10(0.0), f64::NEG_INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(-800.0), 0.0);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn the_split_constants_are_ln_2() {
        assert_eq!(LN2_HI.to_bits() & 0xffff_ffff, 0);
        assert_eq!(LN2_HI + LN2_LO, std::f64::consts::LN_2);
        assert_eq!(small_to_f64(2046), 2046.0);
        assert_eq!(pow2(-1022), f64::MIN_POSITIVE);
        assert_eq!(pow2(1023), 2f64.powi(1023));
    }
}
