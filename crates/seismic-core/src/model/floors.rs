//! The building's part of the equations, written once over [`Real`] for the general model
//! ([`Structure`](super::structure::Structure), one design) and the fixed-size one
//! ([`Packed`](super::packed::Packed), one design or several in lanes): its rows of the residual
//! `M_s (ẍ + 1 a_g) + C_s ẋ + K_s x` and its block of the weighted tangent. The matrices are
//! read row by row through [`Rows`], so that the fixed-size model indexes its arrays as arrays
//! (the compiler unrolls those loops) and the general one its matrices' columns.

use super::system::{StateRef, TangentWeights};
use crate::lanes::Real;

/// A symmetric matrix read by rows (equally, columns).
pub(crate) trait Rows<T> {
    /// Row `i`.
    fn row(&self, i: usize) -> &[T];
}

/// A matrix written column by column (the tangent).
pub(crate) trait ColumnsMut<T> {
    /// Column `j`.
    fn column_mut(&mut self, j: usize) -> &mut [T];
}

impl<T, const N: usize> Rows<T> for [[T; N]; N] {
    #[inline(always)]
    fn row(&self, i: usize) -> &[T] {
        &self[i]
    }
}

impl<T, const N: usize> ColumnsMut<T> for [[T; N]; N] {
    #[inline(always)]
    fn column_mut(&mut self, j: usize) -> &mut [T] {
        &mut self[j]
    }
}

/// A matrix stored column-major in a flat slice, `stride` entries a column.
pub(crate) struct Strided<S> {
    pub data: S,
    pub stride: usize,
}

impl<T> Rows<T> for Strided<&[T]> {
    #[inline(always)]
    fn row(&self, i: usize) -> &[T] {
        &self.data[i * self.stride..(i + 1) * self.stride]
    }
}

impl<T> ColumnsMut<T> for Strided<&mut [T]> {
    #[inline(always)]
    fn column_mut(&mut self, j: usize) -> &mut [T] {
        &mut self.data[j * self.stride..(j + 1) * self.stride]
    }
}

/// The building's mass as the equations read it.
pub(crate) enum Mass<'a, T, R> {
    /// Lumped floor masses, kg (a diagonal matrix).
    Lumped(&'a [T]),
    /// A full symmetric matrix, kg, with its row sums `M 1`, kg.
    Matrix { matrix: &'a R, influence: &'a [T] },
}

/// The building's symmetric matrices over its `floors` floors: N/m and N·s/m.
pub(crate) struct Floors<'a, T, R> {
    pub floors: usize,
    pub mass: Mass<'a, T, R>,
    pub stiffness: &'a R,
    pub damping: &'a R,
}

impl<T: Real, R: Rows<T>> Floors<'_, T, R> {
    /// Writes the floor rows of the residual (N) into `r[..floors]` at state `s` under ground
    /// acceleration `a_g` (m/s²).
    #[inline(always)]
    pub fn residual(&self, s: StateRef<T>, a_g: T, r: &mut [T]) {
        let n = self.floors;
        for i in 0..n {
            let mut f = match &self.mass {
                Mass::Lumped(m) => m[i] * (s.a[i] + a_g),
                Mass::Matrix { matrix, influence } => {
                    let m_row = matrix.row(i);
                    let mut f = influence[i] * a_g;
                    for j in 0..n {
                        f += m_row[j] * s.a[j];
                    }
                    f
                }
            };
            let (k_row, c_row) = (self.stiffness.row(i), self.damping.row(i));
            for j in 0..n {
                f += k_row[j] * s.q[j] + c_row[j] * s.v[j];
            }
            r[i] = f;
        }
    }

    /// Writes the building's block of the weighted tangent into `k` (by columns, the floors
    /// first); the caller has zeroed the rest.
    #[inline(always)]
    pub fn tangent(&self, w: TangentWeights, k: &mut impl ColumnsMut<T>) {
        let (ws, wd, wm) = (T::splat(w.stiffness), T::splat(w.damping), T::splat(w.mass));
        let n = self.floors;
        for j in 0..n {
            let (k_col, c_col) = (self.stiffness.row(j), self.damping.row(j));
            let column = k.column_mut(j);
            for i in 0..n {
                column[i] = ws * k_col[i] + wd * c_col[i];
            }
            match &self.mass {
                Mass::Lumped(m) => column[j] += wm * m[j],
                Mass::Matrix { matrix, .. } => {
                    let m_col = matrix.row(j);
                    for i in 0..n {
                        column[i] += wm * m_col[i];
                    }
                }
            }
        }
    }
}
