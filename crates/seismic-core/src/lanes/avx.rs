//! [`Avx4`]: four `f64` lanes held in one 256-bit AVX register, for the lane kernels' AVX2
//! copies. [`F64x4`](super::F64x4) is a `[f64; 4]` that the compiler's vectoriser turns into
//! SIMD instructions, and in the larger kernels (the Newton step, the frequency response) it
//! splits the lanes across halves and single values, with shuffles between them; a register
//! type keeps every operation one instruction on all four lanes. The operations are the same
//! lanewise IEEE ones as `F64x4`'s (AVX has no fused multiply-add; compares and blends are
//! exact), so the same bits.
//!
//! Every operation but `Default` is an AVX instruction, and runs only where
//! [`avx2`](super::avx2) has held (the dispatch in the kernels that use `Avx4`, and the unit
//! test): what makes the `unsafe` calls below sound. A zero `Avx4` (`Default`, for work
//! spaces) can be made on any CPU.

use super::real::{Build, Mask, Real};
use std::arch::x86_64::*;
use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, BitXorAssign, Div, DivAssign, Mul, MulAssign,
    Neg, Not, Sub, SubAssign,
};

/// Four `f64` lanes in an AVX register (operated on only where the CPU has AVX2, see the module).
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct Avx4(__m256d);

/// Per-lane truth values of an [`Avx4`]: all bits set or none, as AVX compares give them.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct AvxMask4(__m256d);

impl Avx4 {
    /// The lanes as an array (no AVX instruction: a reinterpretation of the bits).
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        // SAFETY: `__m256d` is 32 bytes holding four `f64`s, every bit pattern valid for both.
        unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
    }
}

impl Debug for Avx4 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Avx4({:?})", self.to_array())
    }
}

impl Debug for AvxMask4 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "AvxMask4({:04b})", self.bitmask())
    }
}

impl Default for Avx4 {
    /// Zero in every lane, without an AVX instruction (so that a work space of `Avx4` can be
    /// made on any CPU and only used where AVX2 is).
    fn default() -> Self {
        // SAFETY: all-zero bits are 0.0 in every lane.
        unsafe { std::mem::zeroed() }
    }
}

/// `Avx4` and `AvxMask4` binary operators as one AVX instruction each.
macro_rules! avx_ops {
    ($($t:ident $op:ident $f:ident $assign:ident $fa:ident $intrinsic:ident;)*) => {$(
        impl $op for $t {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: as for every Avx4 operation (module doc).
                Self(unsafe { $intrinsic(self.0, o.0) })
            }
        }
        impl $assign for $t {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = <Self as $op>::$f(*self, o);
            }
        }
    )*};
}

avx_ops! {
    Avx4 Add add AddAssign add_assign _mm256_add_pd;
    Avx4 Sub sub SubAssign sub_assign _mm256_sub_pd;
    Avx4 Mul mul MulAssign mul_assign _mm256_mul_pd;
    Avx4 Div div DivAssign div_assign _mm256_div_pd;
    AvxMask4 BitAnd bitand BitAndAssign bitand_assign _mm256_and_pd;
    AvxMask4 BitOr bitor BitOrAssign bitor_assign _mm256_or_pd;
    AvxMask4 BitXor bitxor BitXorAssign bitxor_assign _mm256_xor_pd;
}

impl Neg for Avx4 {
    type Output = Self;
    /// The sign bit flipped, as `-x` does.
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl Not for AvxMask4 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
    }
}

impl Mask for AvxMask4 {
    const LANES: usize = 4;
    #[inline(always)]
    fn uniform(b: bool) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_castsi256_pd(_mm256_set1_epi64x(-(b as i64))) })
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        // SAFETY: as for every Avx4 operation (module doc).
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }
}

/// The mask of the compare `P` (an `_CMP_*` predicate) of `a` and `b`.
#[inline(always)]
fn compare<const P: i32>(a: Avx4, b: Avx4) -> AvxMask4 {
    // SAFETY: as for every Avx4 operation (module doc).
    AvxMask4(unsafe { _mm256_cmp_pd::<P>(a.0, b.0) })
}

impl Real for Avx4 {
    type Mask = AvxMask4;
    const LANES: usize = 4;
    const BUILD: Build = Build::Avx2;
    type PerLane<U: Copy> = [U; 4];
    #[inline(always)]
    fn per_lane<U: Copy>(u: U) -> [U; 4] {
        [u; 4]
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        let lanes: [f64; 4] = std::array::from_fn(f);
        // SAFETY: as for every Avx4 operation (module doc); the load is unaligned.
        Self(unsafe { _mm256_loadu_pd(lanes.as_ptr()) })
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn to_sqrt(self) -> Self {
        // SAFETY: as for every Avx4 operation (module doc).
        Self(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn greater(self, other: Self) -> AvxMask4 {
        compare::<_CMP_GT_OQ>(self, other)
    }
    #[inline(always)]
    fn at_most(self, other: Self) -> AvxMask4 {
        compare::<_CMP_LE_OQ>(self, other)
    }
    #[inline(always)]
    fn equals(self, other: Self) -> AvxMask4 {
        compare::<_CMP_EQ_OQ>(self, other)
    }
    #[inline(always)]
    fn finite(self) -> AvxMask4 {
        // |x| < ∞ is false for NaN and ±∞.
        compare::<_CMP_LT_OQ>(self.abs(), Self::splat(f64::INFINITY))
    }
    #[inline(always)]
    fn sign_negative(self) -> AvxMask4 {
        // SAFETY: as for every Avx4 operation (module doc); AVX2's 64-bit compare: 0 > bits.
        AvxMask4(unsafe {
            _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_setzero_si256(), _mm256_castpd_si256(self.0)))
        })
    }
    #[inline(always)]
    fn bit_set(self, bit: u32) -> AvxMask4 {
        // SAFETY: as for every Avx4 operation (module doc); AVX2's 64-bit and and compare.
        AvxMask4(unsafe {
            let one = _mm256_set1_epi64x((1u64 << bit) as i64);
            _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(_mm256_castpd_si256(self.0), one), one))
        })
    }
    #[inline(always)]
    fn select(mask: AvxMask4, yes: Self, no: Self) -> Self {
        // SAFETY: as for every Avx4 operation (module doc); the mask's lanes are all ones or
        // all zeros, so the blend's sign-bit test picks whole lanes.
        Self(unsafe { _mm256_blendv_pd(no.0, yes.0, mask.0) })
    }
}
