//! Numbers that hold one design or several designs stepped in lockstep: [`Real`] is `f64` (one
//! design) or four lanes (four designs, one per SIMD lane): [`F64x4`], or `Avx4` in the lane
//! kernels' AVX2 copies; or eight lanes, `Avx8`, in the Newmark lanes' AVX-512 copy. The
//! model's equations and the
//! fixed-size integrator are written once over `Real`, so a lane does exactly the arithmetic of
//! the same design run alone: every operation here is lanewise IEEE arithmetic without fused
//! multiply-adds, and [`Real::sin_cos`] is one routine for both (libm's would differ in the last
//! bit).
//!
//! `F64x4` is a plain `[f64; 4]` whose operations the compiler turns into SIMD instructions
//! (SSE2 pairs in the default x86-64 build). Where the CPU has AVX2 ([`avx2`]), the lane
//! kernels take their copies compiled for AVX2 over `Avx4` instead: four lanes in one 256-bit
//! register, each operation one AVX instruction (the vectoriser left to itself splits an
//! `F64x4` across halves in the larger kernels: the Newmark lanes 1.32 times and the
//! frequency-response cost 1.28 times slower, measured). Where it has AVX-512F too ([`avx512`]),
//! a sweep steps eight designs at a time in `Avx8`, one 512-bit register (1.47 times the
//! four-lane throughput per design for the nonlinear step, 1.36 times for the linear one,
//! measured). They are written here
//! rather than taken from a SIMD crate because such crates pick their instructions when the
//! crate is compiled (SSE2 for a default build), not when the program runs; both give the same
//! bits (no FMA contraction either way), checked by the tests.

use std::cell::Cell;
use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, BitXorAssign, Div, DivAssign, Mul, MulAssign,
    Neg, Not, Sub, SubAssign,
};

/// Which compiled copy of a lane kernel (the Newmark lanes) a [`Real`] type runs in: each
/// copy does the same operations, so gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Build {
    /// The AVX2 copy where the CPU has it ([`avx2`]), else the default build's (`f64`: one
    /// design).
    Detected,
    /// The default build's ([`F64x4`]).
    Portable,
    /// The AVX2 copy (`Avx4`, made only where [`avx2`] holds).
    Avx2,
    /// The AVX-512 copy (`Avx8`, made only where [`avx512`] holds).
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

thread_local! {
    /// Set on a thread where the lane kernels must take their default-build copies.
    static PORTABLE: Cell<bool> = const { Cell::new(false) };
}

/// True when the lane kernels' AVX2 copies run on this thread: the CPU has AVX2 (detected at
/// run time) and [`portable`] is not in force.
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        !PORTABLE.get() && std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// True when the lane kernels' AVX-512 copies run on this thread: the CPU has AVX-512F and
/// AVX2 (detected at run time) and [`portable`] is not in force.
pub fn avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        avx2() && std::is_x86_feature_detected!("avx512f")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Most designs the lane kernels step at once on this thread: 8 where [`avx512`] holds, else 4.
pub fn width() -> usize {
    if avx512() {
        8
    } else {
        4
    }
}

/// A computation generic over the lane type, run by [`with_lanes`].
pub trait WithLanes {
    /// What the computation gives.
    type Output;
    /// Runs with lane type `T`.
    fn call<T: Real>(self) -> Self::Output;
}

/// Runs `f` with the lane type for `designs` designs on this CPU: `Avx8` (eight lanes in an
/// AVX-512 register) for more than four where the CPU has AVX-512F, `Avx4` (one AVX register)
/// where it has AVX2, else the portable [`F64x4`]; all give the same bits. The AVX types are
/// made only here, once the CPU is known to have them.
pub fn with_lanes<F: WithLanes>(designs: usize, f: F) -> F::Output {
    #[cfg(target_arch = "x86_64")]
    {
        if designs > F64x4::LANES && avx512() {
            return f.call::<Avx8>();
        }
        if avx2() {
            return f.call::<Avx4>();
        }
    }
    let _ = designs;
    f.call::<F64x4>()
}

/// Runs `f` with the lane kernels' default-build copies on this thread even where the CPU has
/// AVX2: what lets a test check that both copies give the same bits.
pub fn portable<R>(f: impl FnOnce() -> R) -> R {
    /// Puts the thread's setting back, also when `f` panics.
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            PORTABLE.set(self.0);
        }
    }
    let _restore = Restore(PORTABLE.replace(true));
    f()
}

#[cfg(target_arch = "x86_64")]
mod avx;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx4;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx512::Avx8;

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

    /// Against the `wide` crate's `f64x4::sin_cos` of a default (SSE2, no FMA) build, whose
    /// operations this one follows: the same bits, including ±0, quadrant boundaries, NaN and ±∞.
    /// (Built with FMA, `wide` fuses its multiply-adds and rounds differently.)
    #[cfg(not(target_feature = "fma"))]
    #[test]
    fn sin_cos_is_bit_for_bit_wides() {
        let mut xs: Vec<f64> = (0..100_001).map(|i| -1e3 + 2e3 * i as f64 / 100_000.0).collect();
        // Magnitudes 1 to 1.1^379 ≈ 5e15, each of both signs.
        xs.extend((0..760).map(|i| 1.1f64.powi(i / 2) * if i % 2 == 0 { 1.0 } else { -1.0 }));
        xs.extend((-40..40).map(|k| k as f64 * std::f64::consts::FRAC_PI_4));
        // Up to the end of the range: 2^52 · π/2 ≈ 7.07e15.
        let edge = 4_503_599_627_370_496.0 * std::f64::consts::FRAC_PI_2;
        xs.extend((1..200).map(|k| edge * (1.0 - k as f64 * 1e-4)));
        xs.extend([0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e15, -3e15, f64::MIN_POSITIVE, 4.0, -5.0]);
        for four in xs.chunks(4) {
            let x = F64x4::from_fn(|l| four[l % four.len()]);
            let (s, c) = Real::sin_cos(x);
            let (ws, wc) = wide::f64x4::new(x.to_array()).sin_cos();
            for l in 0..4 {
                let (x, ws, wc) = (x.lane(l), ws.to_array()[l], wc.to_array()[l]);
                let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || a.is_nan() && b.is_nan();
                assert!(same(s.lane(l), ws), "sin {x}: {} against {ws}", s.lane(l));
                assert!(same(c.lane(l), wc), "cos {x}: {} against {wc}", c.lane(l));
                // One design computes what its lane computes.
                let (s1, c1) = Real::sin_cos(x);
                assert!(same(s1, ws) && same(c1, wc), "f64 at {x}");
            }
        }
    }

    /// Every `Real` and `Mask` operation of `T` against `f64`'s, lane by lane, bit for bit
    /// (any NaN for a NaN from arithmetic, whose payload the compiler may take from either
    /// operand; exact bits from the sign operations): every pair of special values (signed
    /// zeros and NaNs, a signalling NaN, infinities, the smallest normal and subnormal, huge
    /// and ordinary values), a range of angles against a shifted copy, and the `sin_cos`
    /// test's quadrant boundaries and range end.
    fn does_what_f64_does<T: Real + DivAssign>() {
        let specials = [
            0.0,
            -0.0,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e308,
            -1e308,
            0.5,
            -2.5,
            1.0,
            3.0,
        ];
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for a in specials {
            for b in specials {
                xs.push(a);
                ys.push(b);
            }
        }
        let range: Vec<f64> = (0..20_001).map(|i| -1e3 + 2e3 * i as f64 / 20_000.0).collect();
        ys.extend(range.iter().map(|x| -0.37 * x + 1.0));
        xs.extend(range);
        let edge = 4_503_599_627_370_496.0 * std::f64::consts::FRAC_PI_2;
        let angles: Vec<f64> = (-40..40)
            .map(|k| k as f64 * std::f64::consts::FRAC_PI_4)
            .chain((1..200).map(|k| edge * (1.0 - k as f64 * 1e-4)))
            .chain((0..760).map(|i| 1.1f64.powi(i / 2) * if i % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        ys.extend(angles.iter().rev());
        xs.extend(angles);
        assert_eq!(xs.len(), ys.len());
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || a.is_nan() && b.is_nan();
        let n = T::LANES;
        for (group, other) in xs.chunks(n).zip(ys.chunks(n)) {
            let x: Vec<f64> = (0..n).map(|l| group[l % group.len()]).collect();
            let y: Vec<f64> = (0..n).map(|l| other[l % other.len()]).collect();
            let (v, w) = (T::from_fn(|l| x[l]), T::from_fn(|l| y[l]));
            let (s, c) = Real::sin_cos(v);
            let mask = v.greater(w);
            for l in 0..n {
                let (a, b) = (x[l], y[l]);
                let (s1, c1) = Real::sin_cos(a);
                assert!(same(s.lane(l), s1) && same(c.lane(l), c1), "sin_cos {a}");
                for (got, want) in [
                    ((v + w).lane(l), a + b),
                    ((v - w).lane(l), a - b),
                    ((v * w).lane(l), a * b),
                    ((v / w).lane(l), a / b),
                    (v.to_sqrt().lane(l), a.sqrt()),
                    (v.max_nan(w).lane(l), Real::max_nan(a, b)),
                    (T::select(mask, v, w).lane(l), if a > b { a } else { b }),
                ] {
                    assert!(same(got, want), "{a} and {b}: {got} against {want}");
                }
                assert_eq!((-v).lane(l).to_bits(), (-a).to_bits(), "-{a}");
                assert_eq!(v.abs().lane(l).to_bits(), a.abs().to_bits(), "|{a}|");
                assert_eq!(T::splat(a).lane(l).to_bits(), a.to_bits());
                assert_eq!(T::select(v.finite(), w, v).lane(l).to_bits(), if a.is_finite() { b } else { a }.to_bits());
                assert_eq!(mask.holds(l), a > b);
                assert_eq!(v.at_most(w).holds(l), a <= b);
                assert_eq!(v.equals(w).holds(l), a == b);
                assert_eq!(v.finite().holds(l), a.is_finite());
                assert_eq!(v.sign_negative().holds(l), a.is_sign_negative());
                for bit in [0, 1, 52, 63] {
                    assert_eq!(v.bit_set(bit).holds(l), a.to_bits() >> bit & 1 == 1);
                }
                let (m, n) = (mask, v.finite());
                assert_eq!((m & n).holds(l), a > b && a.is_finite());
                assert_eq!((m | n).holds(l), a > b || a.is_finite());
                assert_eq!((m ^ n).holds(l), (a > b) != a.is_finite());
                assert_eq!((!m).holds(l), !(a > b));
            }
            let (mut u, mut z) = (v, v);
            u += w;
            z /= w;
            assert!(same(u.lane(0), x[0] + y[0]) && same(z.lane(0), x[0] / y[0]));
            assert_eq!(mask.some(), (0..n).any(|l| x[l] > y[l]));
            assert_eq!(mask.every(), (0..n).all(|l| x[l] > y[l]));
        }
        assert!(<T::Mask as Mask>::uniform(true).every() && !<T::Mask as Mask>::uniform(false).some());
        assert_eq!(T::default().lane(n - 1).to_bits(), 0.0f64.to_bits());
    }

    /// [`does_what_f64_does`] for `Avx4`, where the CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx4_does_what_f64_does() {
        if avx2() {
            does_what_f64_does::<Avx4>();
        }
    }

    /// [`does_what_f64_does`] for `Avx8`, where the CPU has AVX-512F (CI requires it there:
    /// tests/lanes.rs).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx8_does_what_f64_does() {
        if avx512() {
            does_what_f64_does::<Avx8>();
        }
    }

    /// [`does_what_f64_does`] for `F64x4`.
    #[test]
    fn f64x4_does_what_f64_does() {
        does_what_f64_does::<F64x4>();
    }

    /// `max_nan` of one design is NaN where either side is (the ∞-norm of a vector holding a
    /// NaN must be NaN); the lane types are checked against it above.
    #[test]
    fn max_nan_of_one_design_keeps_a_nan() {
        assert!(Real::max_nan(0.5, f64::NAN).is_nan() && Real::max_nan(f64::NAN, 0.5).is_nan());
        assert_eq!(Real::max_nan(0.5, -1.0), 0.5);
    }
}
