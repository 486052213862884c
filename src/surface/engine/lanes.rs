//! Vectors of `f64` lanes for the surface kernel and the damage figures' sums, one type per
//! instruction set: AVX-512 (8 lanes), AVX2 with FMA (4 lanes), and a portable array (4 lanes)
//! that the compiler vectorises for whatever the target has (SSE2, NEON). The kernel is
//! written once, generic over [`Lanes`]; each type computes the same formulas, to round-off:
//! the portable type does not fuse multiply-adds (a fused one is a library call where the
//! target lacks FMA), and the AVX-512 type refines the hardware's 14-bit reciprocal square
//! root by one step of the third order instead of a square root and a division. Additions,
//! differences, products, quotients, square roots and `max`, all that the damage figures' sums
//! and maxima and the point sums of `crate::surface::point_sums` use, agree to the bit.
//!
//! The AVX types call `std::arch` intrinsics. They are created only inside the entry points
//! of [`super::kernel`] and [`super::damage`] compiled with the matching `target_feature` and
//! called after the run-time check of that feature (and in this module's tests): that is the
//! safety invariant of every `unsafe` block below, and why the types are private to the
//! surface module.

/// A vector of `WIDTH` `f64` lanes and the operations of the surface kernel and the damage
/// figures' sums.
pub(crate) trait Lanes: Copy {
    /// Number of lanes.
    const WIDTH: usize;
    /// Whether masked arithmetic (`add_where`, `mul_add_where`) costs no more than unmasked:
    /// then the kernel masks every sum a value enters rather than zeroing the value first.
    const FREE_MASKS: bool;
    /// A per-lane condition.
    type Mask: Copy;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Lanes from `src` (at most `WIDTH` values; missing lanes are 0).
    fn load(src: &[f64]) -> Self;
    /// The first `dst.len()` lanes (at most `WIDTH`) into `dst`.
    fn store(self, dst: &mut [f64]);
    /// Lane-wise sum.
    fn add(self, other: Self) -> Self;
    /// Lane-wise product.
    fn mul(self, other: Self) -> Self;
    /// Lane-wise difference `self - other`.
    fn sub(self, other: Self) -> Self;
    /// Lane-wise quotient `self / other`, correctly rounded (IEEE 754) on every instruction set.
    fn div(self, other: Self) -> Self;
    /// `self * b + c`, fused where the instruction set fuses it.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `c - self * b`, fused where the instruction set fuses it.
    fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// Lane-wise `if self > other { self } else { other }` (so `other` where either is NaN).
    fn max(self, other: Self) -> Self;
    /// Lanes greater than zero.
    fn positive(self) -> Self::Mask;
    /// `self` where `mask` holds, else 0.
    fn or_zero(self, mask: Self::Mask) -> Self;
    /// `self + v` where `mask` holds, else `self`.
    #[inline(always)]
    fn add_where(self, v: Self, mask: Self::Mask) -> Self {
        self.add(v.or_zero(mask))
    }
    /// `self * b + c` where `mask` holds, else `c`.
    #[inline(always)]
    fn mul_add_where(self, b: Self, c: Self, mask: Self::Mask) -> Self {
        c.add_where(self.mul(b), mask)
    }
    /// `1 / sqrt(self)` to a few units in the last place, for `self > 0`.
    fn recip_sqrt(self) -> Self;
    /// `sqrt(self)`, correctly rounded (IEEE 754) on every instruction set.
    fn sqrt(self) -> Self;
}

/// The portable lanes: plain arrays the compiler vectorises (SSE2, NEON), unfused arithmetic.
/// A condition is a lane of 0.0 or 1.0, so that selecting is a product, which vectorises
/// where a `bool` array does not.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Portable(pub(crate) [f64; 4]);

impl Portable {
    #[inline(always)]
    fn map2(self, other: Portable, f: impl Fn(f64, f64) -> f64) -> Portable {
        let mut out = [0.0; 4];
        for ((o, a), b) in out.iter_mut().zip(self.0).zip(other.0) {
            *o = f(a, b);
        }
        Portable(out)
    }
}

impl Lanes for Portable {
    const WIDTH: usize = 4;
    const FREE_MASKS: bool = false;
    type Mask = Portable;

    #[inline(always)]
    fn splat(x: f64) -> Portable {
        Portable([x; 4])
    }

    #[inline(always)]
    fn load(src: &[f64]) -> Portable {
        let mut out = [0.0; 4];
        out[..src.len()].copy_from_slice(src);
        Portable(out)
    }

    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        let n = dst.len();
        dst.copy_from_slice(&self.0[..n]);
    }

    #[inline(always)]
    fn add(self, other: Portable) -> Portable {
        self.map2(other, |a, b| a + b)
    }

    #[inline(always)]
    fn mul(self, other: Portable) -> Portable {
        self.map2(other, |a, b| a * b)
    }

    #[inline(always)]
    fn sub(self, other: Portable) -> Portable {
        self.map2(other, |a, b| a - b)
    }

    #[inline(always)]
    fn div(self, other: Portable) -> Portable {
        self.map2(other, |a, b| a / b)
    }

    #[inline(always)]
    fn mul_add(self, b: Portable, c: Portable) -> Portable {
        self.mul(b).add(c)
    }

    #[inline(always)]
    fn neg_mul_add(self, b: Portable, c: Portable) -> Portable {
        c.map2(self.mul(b), |c, ab| c - ab)
    }

    #[inline(always)]
    fn max(self, other: Portable) -> Portable {
        self.map2(other, |a, b| if a > b { a } else { b })
    }

    #[inline(always)]
    fn positive(self) -> Portable {
        Portable(self.0.map(|x| if x > 0.0 { 1.0 } else { 0.0 }))
    }

    /// `self * mask`: exact for the finite values the kernel selects.
    #[inline(always)]
    fn or_zero(self, mask: Portable) -> Portable {
        self.mul(mask)
    }

    #[inline(always)]
    fn recip_sqrt(self) -> Portable {
        Portable(self.0.map(|x| 1.0 / x.sqrt()))
    }

    #[inline(always)]
    fn sqrt(self) -> Portable {
        Portable(self.0.map(f64::sqrt))
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod x86 {
    use super::Lanes;
    use std::arch::x86_64::*;

    /// Eight lanes in an AVX-512 register.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Avx512(__m512d);

    /// The mask of the first `n` of eight lanes.
    #[inline(always)]
    fn first_lanes8(n: usize) -> __mmask8 {
        ((1u32 << n) - 1) as __mmask8
    }

    impl Lanes for Avx512 {
        const WIDTH: usize = 8;
        const FREE_MASKS: bool = true;
        type Mask = __mmask8;

        // SAFETY (every block of this impl): the CPU has AVX-512F; see the module's doc.
        #[inline(always)]
        fn splat(x: f64) -> Avx512 {
            unsafe { Avx512(_mm512_set1_pd(x)) }
        }

        #[inline(always)]
        fn load(src: &[f64]) -> Avx512 {
            // SAFETY: as above; the masked load reads only the `src.len()` lanes of `src`.
            unsafe {
                if src.len() == 8 {
                    Avx512(_mm512_loadu_pd(src.as_ptr()))
                } else {
                    Avx512(_mm512_maskz_loadu_pd(first_lanes8(src.len()), src.as_ptr()))
                }
            }
        }

        #[inline(always)]
        fn store(self, dst: &mut [f64]) {
            // SAFETY: as above; the masked store writes only the `dst.len()` lanes of `dst`.
            unsafe {
                if dst.len() == 8 {
                    _mm512_storeu_pd(dst.as_mut_ptr(), self.0)
                } else {
                    _mm512_mask_storeu_pd(dst.as_mut_ptr(), first_lanes8(dst.len()), self.0)
                }
            }
        }

        #[inline(always)]
        fn add(self, other: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_add_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn mul(self, other: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_mul_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn sub(self, other: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_sub_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn div(self, other: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_div_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn mul_add(self, b: Avx512, c: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_fmadd_pd(self.0, b.0, c.0)) }
        }

        #[inline(always)]
        fn neg_mul_add(self, b: Avx512, c: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_fnmadd_pd(self.0, b.0, c.0)) }
        }

        /// `vmaxpd`: its first operand where it is the greater, else the second.
        #[inline(always)]
        fn max(self, other: Avx512) -> Avx512 {
            unsafe { Avx512(_mm512_max_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn positive(self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, _mm512_setzero_pd()) }
        }

        #[inline(always)]
        fn or_zero(self, mask: __mmask8) -> Avx512 {
            unsafe { Avx512(_mm512_maskz_mov_pd(mask, self.0)) }
        }

        #[inline(always)]
        fn add_where(self, v: Avx512, mask: __mmask8) -> Avx512 {
            unsafe { Avx512(_mm512_mask_add_pd(self.0, mask, self.0, v.0)) }
        }

        #[inline(always)]
        fn mul_add_where(self, b: Avx512, c: Avx512, mask: __mmask8) -> Avx512 {
            unsafe { Avx512(_mm512_mask3_fmadd_pd(self.0, b.0, c.0, mask)) }
        }

        /// `vrsqrt14pd` (relative error `e0` below 2^-14) refined by one step of the third
        /// order, `y (1 + e/2 + 3e^2/8 + 5e^3/16)` with `e = 1 - x y^2`, whose error
        /// `35 e0^4 / 128` is below 2^-57: within a few units in the last place.
        #[inline(always)]
        fn recip_sqrt(self) -> Avx512 {
            unsafe {
                let y = _mm512_rsqrt14_pd(self.0);
                let e = _mm512_fnmadd_pd(_mm512_mul_pd(self.0, y), y, _mm512_set1_pd(1.0));
                let p = _mm512_fmadd_pd(e, _mm512_set1_pd(0.3125), _mm512_set1_pd(0.375));
                let p = _mm512_fmadd_pd(p, e, _mm512_set1_pd(0.5));
                Avx512(_mm512_fmadd_pd(_mm512_mul_pd(y, e), p, y))
            }
        }

        #[inline(always)]
        fn sqrt(self) -> Avx512 {
            unsafe { Avx512(_mm512_sqrt_pd(self.0)) }
        }
    }

    /// Four lanes in an AVX2 register, multiply-adds fused (FMA3).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Avx2(__m256d);

    /// The mask of the first `n` of four lanes, for `maskload`/`maskstore` (sign bits).
    #[inline(always)]
    fn first_lanes4(n: usize) -> __m256i {
        const LANES: [i64; 8] = [-1, -1, -1, -1, 0, 0, 0, 0];
        // SAFETY: as above; reads four of the eight constants.
        unsafe { _mm256_loadu_si256(LANES[4 - n..].as_ptr().cast()) }
    }

    impl Lanes for Avx2 {
        const WIDTH: usize = 4;
        const FREE_MASKS: bool = false;
        type Mask = __m256d;

        // SAFETY (every block of this impl): the CPU has AVX2 and FMA; see the module's doc.
        #[inline(always)]
        fn splat(x: f64) -> Avx2 {
            unsafe { Avx2(_mm256_set1_pd(x)) }
        }

        #[inline(always)]
        fn load(src: &[f64]) -> Avx2 {
            // SAFETY: as above; the masked load reads only the `src.len()` lanes of `src`.
            unsafe {
                if src.len() == 4 {
                    Avx2(_mm256_loadu_pd(src.as_ptr()))
                } else {
                    Avx2(_mm256_maskload_pd(src.as_ptr(), first_lanes4(src.len())))
                }
            }
        }

        #[inline(always)]
        fn store(self, dst: &mut [f64]) {
            // SAFETY: as above; the masked store writes only the `dst.len()` lanes of `dst`.
            unsafe {
                if dst.len() == 4 {
                    _mm256_storeu_pd(dst.as_mut_ptr(), self.0)
                } else {
                    _mm256_maskstore_pd(dst.as_mut_ptr(), first_lanes4(dst.len()), self.0)
                }
            }
        }

        #[inline(always)]
        fn add(self, other: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_add_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn mul(self, other: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_mul_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn sub(self, other: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_sub_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn div(self, other: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_div_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn mul_add(self, b: Avx2, c: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_fmadd_pd(self.0, b.0, c.0)) }
        }

        #[inline(always)]
        fn neg_mul_add(self, b: Avx2, c: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_fnmadd_pd(self.0, b.0, c.0)) }
        }

        /// `vmaxpd`: its first operand where it is the greater, else the second.
        #[inline(always)]
        fn max(self, other: Avx2) -> Avx2 {
            unsafe { Avx2(_mm256_max_pd(self.0, other.0)) }
        }

        #[inline(always)]
        fn positive(self) -> __m256d {
            unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, _mm256_setzero_pd()) }
        }

        #[inline(always)]
        fn or_zero(self, mask: __m256d) -> Avx2 {
            unsafe { Avx2(_mm256_and_pd(self.0, mask)) }
        }

        /// AVX2 has no double-precision reciprocal square root estimate: a square root and a
        /// division.
        #[inline(always)]
        fn recip_sqrt(self) -> Avx2 {
            unsafe { Avx2(_mm256_div_pd(_mm256_set1_pd(1.0), _mm256_sqrt_pd(self.0))) }
        }

        #[inline(always)]
        fn sqrt(self) -> Avx2 {
            unsafe { Avx2(_mm256_sqrt_pd(self.0)) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pairs with NaN on either side, signed zeros and equal values.
    const A: [f64; 8] = [1.0, -2.0, f64::NAN, 3.0, 0.0, -0.0, f64::INFINITY, 5.0];
    const B: [f64; 8] = [2.0, -3.0, 1.0, f64::NAN, -0.0, 0.0, 7.0, 5.0];

    /// `A.max(B)` in vectors of `L`.
    fn max_in<L: Lanes>() -> [f64; 8] {
        let mut out = [0.0; 8];
        for k in (0..8).step_by(L::WIDTH) {
            let r = k..k + L::WIDTH;
            L::load(&A[r.clone()]).max(L::load(&B[r.clone()])).store(&mut out[r]);
        }
        out
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn max_avx512() -> [f64; 8] {
        max_in::<Avx512>()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn max_avx2() -> [f64; 8] {
        max_in::<Avx2>()
    }

    /// `max` is `if a > b { a } else { b }` lane by lane, to the bit, on every instruction set
    /// of this CPU: the damage figures' maxima depend on it.
    #[test]
    fn max_is_the_same_select_on_every_instruction_set() {
        let expected: Vec<u64> = A
            .iter()
            .zip(B)
            .map(|(a, b)| if *a > b { *a } else { b }.to_bits())
            .collect();
        let bits = |x: [f64; 8]| x.map(f64::to_bits).to_vec();
        assert_eq!(bits(max_in::<Portable>()), expected);
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F (tested here).
                assert_eq!(bits(unsafe { max_avx512() }), expected, "AVX-512");
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU has AVX2 and FMA (tested here).
                assert_eq!(bits(unsafe { max_avx2() }), expected, "AVX2");
            }
        }
    }
}
