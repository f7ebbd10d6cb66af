//! Numbers that hold one design or several designs stepped in lockstep: [`Real`] is `f64` (one
//! design) or [`F64x4`] (four designs, one per SIMD lane, from the `wide` crate). The model's
//! equations and the fixed-size integrator are written once over `Real`, so a lane does exactly
//! the arithmetic of the same design run alone: every operation here is lanewise, and `f64`'s
//! [`Real::sin_cos`] is the vector one applied to a splat (libm's would differ in the last bit).

use std::fmt::Debug;
use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, MulAssign, Neg, Not, Sub, SubAssign};

use wide::Select;

/// Four `f64` lanes: four designs stepped at once.
pub type F64x4 = wide::f64x4;

/// Per-lane truth values of a [`Real`].
pub trait Mask: Copy + Debug + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// The same value in every lane.
    fn uniform(b: bool) -> Self;
    /// True when every lane is true.
    fn every(self) -> bool;
    /// True when any lane is true.
    fn some(self) -> bool;
    /// Lane `l`.
    fn holds(self, l: usize) -> bool;
}

/// A number holding one value per design in [`Real::LANES`] lanes, with lanewise IEEE arithmetic.
pub trait Real:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// Per-lane truth values.
    type Mask: Mask;
    /// Number of lanes.
    const LANES: usize;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `l` from `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `l`.
    fn lane(self, l: usize) -> f64;
    /// `(sin x, cos x)` lanewise (x in rad).
    fn sin_cos(self) -> (Self, Self);
    /// `|x|` lanewise.
    fn abs(self) -> Self;
    /// `√x` lanewise (correctly rounded).
    fn to_sqrt(self) -> Self;
    /// `self > other` lanewise (false where either is NaN).
    fn greater(self, other: Self) -> Self::Mask;
    /// `self <= other` lanewise (false where either is NaN).
    fn at_most(self, other: Self) -> Self::Mask;
    /// `self == other` lanewise.
    fn equals(self, other: Self) -> Self::Mask;
    /// Neither infinite nor NaN, lanewise.
    fn finite(self) -> Self::Mask;
    /// `yes` where `mask` holds, else `no`, lanewise.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// The larger of the two lanewise, NaN where either is NaN (as the ∞-norm of a vector
    /// holding a NaN must be).
    fn max_nan(self, other: Self) -> Self {
        // `other` where self ≤ other or other is NaN; `self` where self > other or self is NaN.
        Self::select(self.greater(other) | !(self.equals(self)), self, other)
    }
}

impl Mask for bool {
    fn uniform(b: bool) -> Self {
        b
    }
    fn every(self) -> bool {
        self
    }
    fn some(self) -> bool {
        self
    }
    fn holds(self, _l: usize) -> bool {
        self
    }
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _l: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = F64x4::splat(self).sin_cos();
        (s.to_array()[0], c.to_array()[0])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn to_sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn greater(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn at_most(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn equals(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask {
            yes
        } else {
            no
        }
    }
}

impl Mask for F64x4 {
    fn uniform(b: bool) -> Self {
        F64x4::splat(if b { f64::from_bits(u64::MAX) } else { 0.0 })
    }
    #[inline(always)]
    fn every(self) -> bool {
        self.to_bitmask() == 0b1111
    }
    #[inline(always)]
    fn some(self) -> bool {
        self.to_bitmask() != 0
    }
    #[inline(always)]
    fn holds(self, l: usize) -> bool {
        self.to_bitmask() & (1 << l) != 0
    }
}

impl Real for F64x4 {
    type Mask = F64x4;
    const LANES: usize = 4;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x4::splat(x)
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        F64x4::new([f(0), f(1), f(2), f(3)])
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        F64x4::sin_cos(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x4::abs(self)
    }
    #[inline(always)]
    fn to_sqrt(self) -> Self {
        F64x4::sqrt(self)
    }
    #[inline(always)]
    fn greater(self, other: Self) -> Self {
        self.simd_gt(other)
    }
    #[inline(always)]
    fn at_most(self, other: Self) -> Self {
        self.simd_le(other)
    }
    #[inline(always)]
    fn equals(self, other: Self) -> Self {
        self.simd_eq(other)
    }
    #[inline(always)]
    fn finite(self) -> Self {
        F64x4::is_finite(self)
    }
    #[inline(always)]
    fn select(mask: Self, yes: Self, no: Self) -> Self {
        Select::select(mask, yes, no)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against libm (an independent implementation): within 2 ulp over the angles a pendulum
    /// reaches, including whirling ones.
    #[test]
    fn sin_cos_agrees_with_libm_to_two_ulp() {
        let mut worst: f64 = 0.0;
        for i in 0..200_001 {
            let x = -300.0 + 600.0 * i as f64 / 200_000.0;
            let (s, c) = Real::sin_cos(x);
            let ulp = f64::EPSILON;
            worst = worst.max((s - x.sin()).abs() / ulp).max((c - x.cos()).abs() / ulp);
        }
        assert!(worst <= 2.0, "{worst} ulp");
    }

    #[test]
    fn every_lane_does_what_f64_does() {
        let xs = [0.3, -2.0, f64::NAN, 1e300];
        let v = F64x4::new(xs);
        let (s, c) = Real::sin_cos(v);
        for (l, &x) in xs.iter().enumerate() {
            let (s1, c1) = Real::sin_cos(x);
            assert_eq!(Real::lane(s, l).to_bits(), s1.to_bits(), "lane {l}");
            assert_eq!(Real::lane(c, l).to_bits(), c1.to_bits(), "lane {l}");
            assert_eq!(v.greater(F64x4::splat(0.0)).holds(l), x > 0.0);
            assert_eq!(v.finite().holds(l), x.is_finite());
            let m = Real::lane(v.max_nan(F64x4::splat(0.5)), l);
            assert_eq!(m.to_bits(), Real::max_nan(x, 0.5).to_bits(), "lane {l}");
        }
        assert!(Real::max_nan(0.5, f64::NAN).is_nan() && Real::max_nan(f64::NAN, 0.5).is_nan());
    }
}
