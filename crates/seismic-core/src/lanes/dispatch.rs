//! Which lane kernels run on this thread: the CPU's AVX2 and AVX-512F (detected at run time),
//! the lane type for a number of designs ([`with_lanes`]), and [`portable`], which forces the
//! default build's copies.

use std::cell::Cell;

use super::real::{F64x4, Real};
#[cfg(target_arch = "x86_64")]
use super::{avx::Avx4, avx512::Avx8};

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
