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

#[cfg(target_arch = "x86_64")]
mod avx;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod dispatch;
mod real;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx4;
pub use dispatch::{avx2, avx512, portable, width, with_lanes, WithLanes};
pub use real::{Build, F64x4, M64x4, Mask, Real};

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "x86_64")]
    use super::avx512::Avx8;
    use super::*;
    use std::ops::DivAssign;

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
