//! The lane types' traits ([`Real`], [`Mask`]), `f64` as one lane, the portable [`F64x4`],
//! and the one `sin_cos` routine they share.

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, BitXorAssign, Div, DivAssign, Mul, MulAssign,
    Neg, Not, Sub, SubAssign,
};

/// Which compiled copy of a lane kernel (the Newmark lanes) a [`Real`] type runs in: each
/// copy does the same operations, so gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Build {
    /// The AVX2 copy where the CPU has it ([`avx2`](super::avx2)), else the default build's (`f64`: one
    /// design).
    Detected,
    /// The default build's ([`F64x4`]).
    Portable,
    /// The AVX2 copy (`Avx4`, made only where [`avx2`](super::avx2) holds).
    Avx2,
    /// The AVX-512 copy (`Avx8`, made only where [`avx512`](super::avx512) holds).
    Avx512,
}

/// Per-lane truth values of a [`Real`].
pub trait Mask:
    Copy + Debug + BitAnd<Output = Self> + BitOr<Output = Self> + BitXor<Output = Self> + Not<Output = Self>
{
    /// Number of lanes.
    const LANES: usize;
    /// The same value in every lane.
    fn uniform(b: bool) -> Self;
    /// Lane `l`'s truth in bit `l`.
    fn bitmask(self) -> u32;
    /// True when every lane is true.
    #[inline(always)]
    fn every(self) -> bool {
        self.bitmask() == (1 << Self::LANES) - 1
    }
    /// True when any lane is true.
    #[inline(always)]
    fn some(self) -> bool {
        self.bitmask() != 0
    }
    /// Lane `l`.
    #[inline(always)]
    fn holds(self, l: usize) -> bool {
        self.bitmask() & (1 << l) != 0
    }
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
    /// Which compiled copy of the lane kernels steps this type.
    const BUILD: Build;
    /// One lane (`f64`). As a `bool` constant, a kernel's `if T::ONE_LANE` compiles only the
    /// branch a type takes (the compiler leaves out code under a constant-false condition, not
    /// under a comparison or a `match`): what keeps the one-design code out of the lane copies.
    const ONE_LANE: bool = Self::LANES == 1;
    /// [`Build::Detected`], as a `bool` constant (see [`Real::ONE_LANE`]).
    const DETECTED: bool = matches!(Self::BUILD, Build::Detected);
    /// [`Build::Avx2`], as a `bool` constant (see [`Real::ONE_LANE`]).
    const AVX2: bool = matches!(Self::BUILD, Build::Avx2);
    /// [`Build::Avx512`], as a `bool` constant (see [`Real::ONE_LANE`]).
    const AVX512: bool = matches!(Self::BUILD, Build::Avx512);
    /// One `U` per lane, in an array of the lane count (per-lane bookkeeping in the kernels).
    type PerLane<U: Copy>: Copy + AsRef<[U]> + AsMut<[U]>;
    /// `u` in every lane's slot.
    fn per_lane<U: Copy>(u: U) -> Self::PerLane<U>;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `l` from `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `l`.
    fn lane(self, l: usize) -> f64;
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
    /// The sign bit is set (−0.0 too), lanewise.
    fn sign_negative(self) -> Self::Mask;
    /// Bit `bit` of the IEEE representation is set, lanewise.
    fn bit_set(self, bit: u32) -> Self::Mask;
    /// `yes` where `mask` holds, else `no`, lanewise.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// The larger of the two lanewise, NaN where either is NaN (as the ∞-norm of a vector
    /// holding a NaN must be).
    #[inline(always)]
    fn max_nan(self, other: Self) -> Self {
        // `other` where self ≤ other or other is NaN; `self` where self > other or self is NaN.
        Self::select(self.greater(other) | !(self.equals(self)), self, other)
    }
    /// `(sin x, cos x)` lanewise (x in rad), within 2 ulp.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos(self)
    }
}

/// `(sin x, cos x)`: Cephes' reduction to ±π/4 and polynomials, as in Agner Fog's vector class
/// library, with the operations in the order of the `wide` crate's non-FMA `f64x4::sin_cos`
/// (so the same bits, checked by a test, for |x| < 7e15 rad; beyond that no digit of the angle
/// is left and this gives (±0, 1)).
#[inline(always)]
#[allow(clippy::excessive_precision)] // Cephes' constants as published, to check against the source.
fn sin_cos<T: Real>(x: T) -> (T, T) {
    let c = T::splat;
    let xa = x.abs();
    let t = xa * c(2.0 / std::f64::consts::PI);
    // Rounding to the nearest integer, ties to even: below 2^52, `t + 2^52` has an ulp of 1, so
    // the sum is rounded to an integer, whose lowest mantissa bits are the quadrant's.
    let magic = c(4_503_599_627_370_496.0);
    let shifted = t + magic;
    let in_range = t.at_most(magic);
    let y = T::select(in_range, shifted - magic, t);
    let r = xa - y * c(7.853981554508209228515625E-1 * 2.0);
    let r = r - y * c(7.94662735614792836714E-9 * 2.0);
    let r = r - y * c(3.06161699786838294307E-17 * 2.0);
    let r2 = r * r;
    let s = polynomial_5(
        r2,
        [
            -1.66666666666666307295E-1,
            8.33333333332211858878E-3,
            -1.98412698295895385996E-4,
            2.75573136213857245213E-6,
            -2.50507477628578072866E-8,
            1.58962301576546568060E-10,
        ],
    );
    let k = polynomial_5(
        r2,
        [
            4.16666666666665929218E-2,
            -1.38888888888730564116E-3,
            2.48015872888517045348E-5,
            -2.75573141792967388112E-7,
            2.08757008419747316778E-9,
            -1.13585365213876817300E-11,
        ],
    );
    let s = T::select(in_range, r * r2 * s + r, c(0.0));
    let k = T::select(in_range, r2 * r2 * k + (c(1.0) - r2 * c(0.5)), c(1.0));
    let odd = shifted.bit_set(0) & in_range;
    let upper = shifted.bit_set(1) & in_range;
    let (sin, cos) = (T::select(odd, k, s), T::select(odd, s, k));
    let sin = T::select(upper ^ x.sign_negative(), -sin, sin);
    let cos = T::select(upper ^ odd, -cos, cos);
    let finite = x.finite();
    (T::select(finite, sin, c(f64::NAN)), T::select(finite, cos, c(f64::NAN)))
}

/// `p[0] + p[1] x + … + p[5] x⁵` in the `wide` crate's order of operations (Estrin's scheme).
#[inline(always)]
fn polynomial_5<T: Real>(x: T, p: [f64; 6]) -> T {
    let c = T::splat;
    let x2 = x * x;
    let x4 = x2 * x2;
    (c(p[3]) * x + c(p[2])) * x2 + ((c(p[5]) * x + c(p[4])) * x4 + (c(p[1]) * x + c(p[0])))
}

impl Mask for bool {
    const LANES: usize = 1;
    #[inline(always)]
    fn uniform(b: bool) -> Self {
        b
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        self as u32
    }
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    const BUILD: Build = Build::Detected;
    type PerLane<U: Copy> = [U; 1];
    #[inline(always)]
    fn per_lane<U: Copy>(u: U) -> [U; 1] {
        [u]
    }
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
    fn sign_negative(self) -> bool {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn bit_set(self, bit: u32) -> bool {
        (self.to_bits() >> bit) & 1 != 0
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

/// `$lanes` `f64` lanes and their mask type, every operation written out lane by lane (the
/// form the compiler reliably turns into SIMD instructions; loops over the lanes come out
/// slower).
macro_rules! lane_type {
    ($(#[$doc:meta])* $t:ident, $m:ident, $lanes:literal, [$($i:literal)*]) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        #[repr(C, align(32))]
        pub struct $t(pub [f64; $lanes]);

        #[doc = concat!("Per-lane truth values of an [`", stringify!($t), "`]: all bits set or none, as SIMD compares give them.")]
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        #[repr(C, align(32))]
        pub struct $m([u64; $lanes]);

        impl $t {
            /// The lanes.
            #[inline(always)]
            pub fn new(lanes: [f64; $lanes]) -> Self {
                Self(lanes)
            }
            /// The lanes as an array.
            #[inline(always)]
            pub fn to_array(self) -> [f64; $lanes] {
                self.0
            }
            #[inline(always)]
            fn map(self, f: impl Fn(f64) -> f64) -> Self {
                Self([$(f(self.0[$i])),*])
            }
            #[inline(always)]
            fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
                Self([$(f(self.0[$i], o.0[$i])),*])
            }
            #[inline(always)]
            fn test(self, o: Self, f: impl Fn(f64, f64) -> bool) -> $m {
                $m([$((f(self.0[$i], o.0[$i]) as u64).wrapping_neg()),*])
            }
            #[inline(always)]
            fn bit_test(self, f: impl Fn(u64) -> u64) -> $m {
                $m([$(f(self.0[$i].to_bits())),*])
            }
        }

        impl $m {
            #[inline(always)]
            fn zip(self, o: Self, f: impl Fn(u64, u64) -> u64) -> Self {
                Self([$(f(self.0[$i], o.0[$i])),*])
            }
        }

        lanewise! { $t;
            Add add AddAssign add_assign |a, b| a + b;
            Sub sub SubAssign sub_assign |a, b| a - b;
            Mul mul MulAssign mul_assign |a, b| a * b;
            Div div DivAssign div_assign |a, b| a / b;
        }

        lanewise! { $m;
            BitAnd bitand BitAndAssign bitand_assign |a, b| a & b;
            BitOr bitor BitOrAssign bitor_assign |a, b| a | b;
            BitXor bitxor BitXorAssign bitxor_assign |a, b| a ^ b;
        }

        impl Neg for $t {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self.map(|a| -a)
            }
        }

        impl Not for $m {
            type Output = Self;
            #[inline(always)]
            fn not(self) -> Self {
                Self([$(!self.0[$i]),*])
            }
        }

        impl Mask for $m {
            const LANES: usize = $lanes;
            #[inline(always)]
            fn uniform(b: bool) -> Self {
                Self([(b as u64).wrapping_neg(); $lanes])
            }
            #[inline(always)]
            fn bitmask(self) -> u32 {
                0 $(| ((self.0[$i] >> 63) as u32) << $i)*
            }
        }

        impl Real for $t {
            type Mask = $m;
            const LANES: usize = $lanes;
            const BUILD: Build = Build::Portable;
            type PerLane<U: Copy> = [U; $lanes];
            #[inline(always)]
            fn per_lane<U: Copy>(u: U) -> [U; $lanes] {
                [u; $lanes]
            }
            #[inline(always)]
            fn splat(x: f64) -> Self {
                Self([x; $lanes])
            }
            #[inline(always)]
            fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
                Self(std::array::from_fn(f))
            }
            #[inline(always)]
            fn lane(self, l: usize) -> f64 {
                self.0[l]
            }
            #[inline(always)]
            fn abs(self) -> Self {
                self.map(f64::abs)
            }
            #[inline(always)]
            fn to_sqrt(self) -> Self {
                self.map(f64::sqrt)
            }
            #[inline(always)]
            fn greater(self, other: Self) -> $m {
                self.test(other, |a, b| a > b)
            }
            #[inline(always)]
            fn at_most(self, other: Self) -> $m {
                self.test(other, |a, b| a <= b)
            }
            #[inline(always)]
            fn equals(self, other: Self) -> $m {
                self.test(other, |a, b| a == b)
            }
            #[inline(always)]
            fn finite(self) -> $m {
                // |x| < ∞ is false for NaN and ±∞.
                self.abs().test(Self::splat(f64::INFINITY), |a, b| a < b)
            }
            #[inline(always)]
            fn sign_negative(self) -> $m {
                self.bit_test(|x| ((x as i64) >> 63) as u64)
            }
            #[inline(always)]
            fn bit_set(self, bit: u32) -> $m {
                self.bit_test(|x| ((x >> bit) & 1).wrapping_neg())
            }
            #[inline(always)]
            fn select(mask: $m, yes: Self, no: Self) -> Self {
                let pick = |m: u64, y: f64, n: f64| f64::from_bits((m & y.to_bits()) | (!m & n.to_bits()));
                Self([$(pick(mask.0[$i], yes.0[$i], no.0[$i])),*])
            }
        }
    };
}

/// Lanewise binary operators of `$t` from a closure over one lane.
macro_rules! lanewise {
    ($t:ident; $($op:ident $f:ident $assign:ident $fa:ident $body:expr;)*) => {$(
        impl $op for $t {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip(o, $body)
            }
        }
        impl $assign for $t {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = self.zip(o, $body);
            }
        }
    )*};
}

lane_type! {
    /// Four `f64` lanes: four designs stepped at once, or four frequencies of a response curve.
    F64x4, M64x4, 4, [0 1 2 3]
}
