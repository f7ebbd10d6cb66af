//! The building's part of the equations, written once over [`Real`] for the general model
//! ([`Structure`](super::structure::Structure), one design) and the fixed-size one
//! ([`Packed`](super::packed::Packed), one design or several in lanes): its rows of the residual
//! `M_s (ẍ + 1 a_g) + C_s ẋ + K_s x` and its block of the weighted tangent.

use super::system::{StateRef, TangentWeights};
use crate::lanes::Real;

/// The building's mass as the equations read it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mass<'a, T> {
    /// Lumped floor masses, kg (a diagonal matrix).
    Lumped(&'a [T]),
    /// A full matrix, kg, rows of `stride` entries, with its row sums `M 1`, kg.
    Matrix { matrix: &'a [T], influence: &'a [T] },
}

/// The building's matrices over its `floors` floors: symmetric, each stored as rows of `stride`
/// entries (row `i` of `K_s` is `stiffness[i * stride..][..floors]`), N/m and N·s/m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Floors<'a, T> {
    pub floors: usize,
    pub stride: usize,
    pub mass: Mass<'a, T>,
    pub stiffness: &'a [T],
    pub damping: &'a [T],
}

impl<T: Real> Floors<'_, T> {
    /// Writes the floor rows of the residual (N) into `r[..floors]` at state `s` under ground
    /// acceleration `a_g` (m/s²).
    #[inline(always)]
    pub fn residual(&self, s: StateRef<T>, a_g: T, r: &mut [T]) {
        let (n, w) = (self.floors, self.stride);
        for i in 0..n {
            let mut f = match self.mass {
                Mass::Lumped(m) => m[i] * (s.a[i] + a_g),
                Mass::Matrix { matrix, influence } => {
                    let mut f = influence[i] * a_g;
                    for j in 0..n {
                        f += matrix[i * w + j] * s.a[j];
                    }
                    f
                }
            };
            for j in 0..n {
                f += self.stiffness[i * w + j] * s.q[j] + self.damping[i * w + j] * s.v[j];
            }
            r[i] = f;
        }
    }

    /// Writes the building's block of the weighted tangent into `k` (column-major, `dofs` rows,
    /// the floors first); the caller has zeroed the rest.
    #[inline(always)]
    pub fn tangent(&self, w: TangentWeights, k: &mut [T], dofs: usize) {
        let (ws, wd, wm) = (T::splat(w.stiffness), T::splat(w.damping), T::splat(w.mass));
        let (n, stride) = (self.floors, self.stride);
        for j in 0..n {
            for i in 0..n {
                k[j * dofs + i] = ws * self.stiffness[j * stride + i] + wd * self.damping[j * stride + i];
            }
            match self.mass {
                Mass::Lumped(m) => k[j * dofs + j] += wm * m[j],
                Mass::Matrix { matrix, .. } => {
                    for i in 0..n {
                        k[j * dofs + i] += wm * matrix[j * stride + i];
                    }
                }
            }
        }
    }
}
