//! [`Avx8`]: eight `f64` lanes held in one 512-bit AVX-512 register, for the lane kernels'
//! AVX-512 copies: eight designs stepped in 1.36 times the time [`Avx4`](super::Avx4) takes
//! for four (the Newton step is a chain of dependent operations, so a wider register does more
//! work at about the same latency; measured on the nonlinear step). The operations are the same lanewise IEEE ones as
//! `Avx4`'s and `f64`'s (no fused multiply-add; compares and blends are exact), so the same
//! bits; masks are AVX-512's mask registers, one bit a lane.
//!
//! Every operation but `Default`, `Debug` and the mask logic (plain bits) is an AVX-512F
//! instruction, and is operated on only where [`avx512`](super::avx512) has held (the dispatch
//! in the kernels that use `Avx8`, which checks the CPU again, and the unit test): what makes
//! the `unsafe` calls below sound. A zero `Avx8` (`Default`, for work spaces) can be made and
//! printed on any CPU.

use super::real::{Build, Mask, Real};
use std::arch::x86_64::*;
use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, BitXorAssign, Div, DivAssign, Mul, MulAssign,
    Neg, Not, Sub, SubAssign,
};

/// Eight `f64` lanes in an AVX-512 register (operated on only where the CPU has AVX-512F, see
/// the module).
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct Avx8(__m512d);

/// Per-lane truth values of an [`Avx8`]: bit `l` for lane `l`, as AVX-512 compares give them.
#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct AvxMask8(__mmask8);

impl Avx8 {
    /// The lanes as an array (no AVX-512 instruction: a reinterpretation of the bits).
    #[inline(always)]
    fn to_array(self) -> [f64; 8] {
        // SAFETY: `__m512d` is 64 bytes holding eight `f64`s, every bit pattern valid for both.
        unsafe { std::mem::transmute::<__m512d, [f64; 8]>(self.0) }
    }

    /// The lanes' IEEE representations.
    #[inline(always)]
    fn bits(self) -> __m512i {
        // SAFETY: as for every Avx8 operation (module doc).
        unsafe { _mm512_castpd_si512(self.0) }
    }
}

impl Debug for Avx8 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Avx8({:?})", self.to_array())
    }
}

impl Debug for AvxMask8 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "AvxMask8({:08b})", self.0)
    }
}

impl Default for Avx8 {
    /// Zero in every lane, without an AVX-512 instruction (so that a work space of `Avx8` can
    /// be made on any CPU and only used where AVX-512F is).
    fn default() -> Self {
        // SAFETY: all-zero bits are 0.0 in every lane.
        unsafe { std::mem::zeroed() }
    }
}

/// `Avx8` arithmetic as one AVX-512F instruction each.
macro_rules! avx512_ops {
    ($($op:ident $f:ident $assign:ident $fa:ident $intrinsic:ident;)*) => {$(
        impl $op for Avx8 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: as for every Avx8 operation (module doc).
                Self(unsafe { $intrinsic(self.0, o.0) })
            }
        }
        impl $assign for Avx8 {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = <Self as $op>::$f(*self, o);
            }
        }
    )*};
}

avx512_ops! {
    Add add AddAssign add_assign _mm512_add_pd;
    Sub sub SubAssign sub_assign _mm512_sub_pd;
    Mul mul MulAssign mul_assign _mm512_mul_pd;
    Div div DivAssign div_assign _mm512_div_pd;
}

/// `AvxMask8` logic on its bits.
macro_rules! mask_ops {
    ($($op:ident $f:ident $assign:ident $fa:ident $bits:tt;)*) => {$(
        impl $op for AvxMask8 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Self(self.0 $bits o.0)
            }
        }
        impl $assign for AvxMask8 {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = <Self as $op>::$f(*self, o);
            }
        }
    )*};
}

mask_ops! {
    BitAnd bitand BitAndAssign bitand_assign &;
    BitOr bitor BitOrAssign bitor_assign |;
    BitXor bitxor BitXorAssign bitxor_assign ^;
}

impl Neg for Avx8 {
    type Output = Self;
    /// The sign bit flipped, as `-x` does.
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: as for every Avx8 operation (module doc); AVX-512F's 64-bit xor.
        Self(unsafe { _mm512_castsi512_pd(_mm512_xor_si512(self.bits(), _mm512_set1_epi64(i64::MIN))) })
    }
}

impl Not for AvxMask8 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Self(!self.0)
    }
}

impl Mask for AvxMask8 {
    const LANES: usize = 8;
    #[inline(always)]
    fn uniform(b: bool) -> Self {
        Self(if b { 0xff } else { 0 })
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        self.0 as u32
    }
}

/// The mask of the compare `P` (an `_CMP_*` predicate) of `a` and `b`.
#[inline(always)]
fn compare<const P: i32>(a: Avx8, b: Avx8) -> AvxMask8 {
    // SAFETY: as for every Avx8 operation (module doc).
    AvxMask8(unsafe { _mm512_cmp_pd_mask::<P>(a.0, b.0) })
}

impl Real for Avx8 {
    type Mask = AvxMask8;
    const LANES: usize = 8;
    const BUILD: Build = Build::Avx512;
    type PerLane<U: Copy> = [U; 8];
    #[inline(always)]
    fn per_lane<U: Copy>(u: U) -> [U; 8] {
        [u; 8]
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: as for every Avx8 operation (module doc).
        Self(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        let lanes: [f64; 8] = std::array::from_fn(f);
        // SAFETY: as for every Avx8 operation (module doc); the load is unaligned.
        Self(unsafe { _mm512_loadu_pd(lanes.as_ptr()) })
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: as for every Avx8 operation (module doc); AVX-512F's 64-bit and.
        Self(unsafe { _mm512_castsi512_pd(_mm512_and_si512(self.bits(), _mm512_set1_epi64(i64::MAX))) })
    }
    #[inline(always)]
    fn to_sqrt(self) -> Self {
        // SAFETY: as for every Avx8 operation (module doc).
        Self(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn greater(self, other: Self) -> AvxMask8 {
        compare::<_CMP_GT_OQ>(self, other)
    }
    #[inline(always)]
    fn at_most(self, other: Self) -> AvxMask8 {
        compare::<_CMP_LE_OQ>(self, other)
    }
    #[inline(always)]
    fn equals(self, other: Self) -> AvxMask8 {
        compare::<_CMP_EQ_OQ>(self, other)
    }
    #[inline(always)]
    fn finite(self) -> AvxMask8 {
        // |x| < ∞ is false for NaN and ±∞.
        compare::<_CMP_LT_OQ>(self.abs(), Self::splat(f64::INFINITY))
    }
    #[inline(always)]
    fn sign_negative(self) -> AvxMask8 {
        // SAFETY: as for every Avx8 operation (module doc); AVX-512F's 64-bit compare: bits < 0.
        AvxMask8(unsafe { _mm512_cmplt_epi64_mask(self.bits(), _mm512_setzero_si512()) })
    }
    #[inline(always)]
    fn bit_set(self, bit: u32) -> AvxMask8 {
        // SAFETY: as for every Avx8 operation (module doc); AVX-512F's 64-bit test.
        AvxMask8(unsafe { _mm512_test_epi64_mask(self.bits(), _mm512_set1_epi64((1u64 << bit) as i64)) })
    }
    #[inline(always)]
    fn select(mask: AvxMask8, yes: Self, no: Self) -> Self {
        // SAFETY: as for every Avx8 operation (module doc); the blend takes `yes` where the
        // mask's bit is set.
        Self(unsafe { _mm512_mask_blend_pd(mask.0, no.0, yes.0) })
    }
}
