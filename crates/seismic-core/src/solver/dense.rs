//! In-place dense solve for the small systems of one Newton iteration or one frequency
//! (no allocation), real or complex.

use nalgebra::{ComplexField, DMatrix};

/// Solves `A x = b` by Gaussian elimination with partial pivoting, overwriting `a` with its
/// factors and `b` with `x`. Returns `false` when `A` is singular to working precision.
pub fn solve_in_place<T: ComplexField<RealField = f64> + Copy>(a: &mut DMatrix<T>, b: &mut [T]) -> bool {
    let n = b.len();
    debug_assert_eq!(a.nrows(), n);
    // Column-major storage: element (i, j) at i + j n.
    let m = a.as_mut_slice();
    let scale = m.iter().fold(0.0, |s: f64, v| s.max(v.norm1()));
    if !(scale.is_finite() && scale > 0.0) {
        return false;
    }
    for col in 0..n {
        let column = &m[col * n..(col + 1) * n];
        let (mut pivot_row, mut pivot_size) = (col, column[col].norm1());
        for (row, v) in column.iter().enumerate().skip(col + 1) {
            if v.norm1() > pivot_size {
                (pivot_row, pivot_size) = (row, v.norm1());
            }
        }
        if pivot_size <= 1e-14 * scale {
            return false;
        }
        if pivot_row != col {
            for k in col..n {
                m.swap(col + k * n, pivot_row + k * n);
            }
            b.swap(col, pivot_row);
        }
        let inv = T::one() / m[col + col * n];
        for row in col + 1..n {
            let factor = m[row + col * n] * inv;
            if factor == T::zero() {
                continue;
            }
            for k in col + 1..n {
                let v = m[col + k * n];
                m[row + k * n] -= factor * v;
            }
            let v = b[col];
            b[row] -= factor * v;
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..n {
            s -= m[row + k * n] * b[k];
        }
        b[row] = s / m[row + row * n];
    }
    true
}

/// [`solve_in_place`] for real systems, written out for speed (the Newton hot path): sizes up
/// to 8 run a copy of the elimination whose size is a compile-time constant.
pub fn solve_real_in_place(a: &mut DMatrix<f64>, b: &mut [f64]) -> bool {
    let m = a.as_mut_slice();
    match b.len() {
        1 => eliminate::<1>(m, b),
        2 => eliminate::<2>(m, b),
        3 => eliminate::<3>(m, b),
        4 => eliminate::<4>(m, b),
        5 => eliminate::<5>(m, b),
        6 => eliminate::<6>(m, b),
        7 => eliminate::<7>(m, b),
        8 => eliminate::<8>(m, b),
        _ => solve_in_place(a, b),
    }
}

/// Elimination on a stack copy whose size is known at compile time (unrolled, no bounds checks).
fn eliminate<const N: usize>(m: &[f64], b: &mut [f64]) -> bool {
    // a[i][j] = A(i, j); the slice is column-major.
    let mut a = [[0.0f64; N]; N];
    for (j, column) in m[..N * N].chunks_exact(N).enumerate() {
        for (i, &v) in column.iter().enumerate() {
            a[i][j] = v;
        }
    }
    let mut x = [0.0f64; N];
    x.copy_from_slice(&b[..N]);
    // Singular to working precision: a pivot below 1e-14 of the largest diagonal entry.
    let scale = (0..N).fold(0.0f64, |s, i| s.max(a[i][i].abs()));
    if !(scale.is_finite() && scale > 0.0) {
        return false;
    }
    let tiny = 1e-14 * scale;
    for col in 0..N {
        let mut p = col;
        for row in col + 1..N {
            if a[row][col].abs() > a[p][col].abs() {
                p = row;
            }
        }
        if !(a[p][col].abs() > tiny) {
            return false;
        }
        if p != col {
            a.swap(col, p);
            x.swap(col, p);
        }
        let inv = 1.0 / a[col][col];
        for row in col + 1..N {
            let f = a[row][col] * inv;
            for k in col + 1..N {
                a[row][k] -= f * a[col][k];
            }
            x[row] -= f * x[col];
        }
    }
    for row in (0..N).rev() {
        let mut s = x[row];
        for k in row + 1..N {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    if !x.iter().all(|v| v.is_finite()) {
        return false;
    }
    b[..N].copy_from_slice(&x);
    true
}
