//! The KKT solve by eliminating the shafts that have inertia: a Schur complement on the small
//! block of the multipliers.
//!
//! Model: the system the LU solves, `[H, G^T; G, 0] [a; lambda] = [T; c]`, with H diagonal
//! (`H_ii = I_i - h D_i >= I_i >= 0`, see [`super::solve`]). Each shaft E with `H_ii > 0` gives
//! `a_i = (T_i - (G^T lambda)_i) / H_ii`; put into the constraint rows, what is left for the
//! multipliers and the accelerations of the massless shafts Z (`H_jj = 0`: the car's propshaft)
//! is
//!
//! ```text
//!     [ -G_E H_E^-1 G_E^T   G_Z ] [ lambda ]   [ c - G_E H_E^-1 T_E ]
//!     [  G_Z^T              0   ] [ a_Z    ] = [ T_Z                ]
//! ```
//!
//! of size m + |Z|: 5 to 7 for the car's Rav-TVD instead of 12 to 14, its entries summed over
//! the few shafts each pair of rows shares, and solved by Gaussian elimination with partial
//! pivoting. This is the
//! range-space (Schur-complement) method for equality-constrained quadratic programs (Nocedal
//! and Wright, Numerical Optimization, 2nd ed., Springer 2006, section 16.2). The answer is
//! the same as the full LU's to rounding, not bit for bit (another order of operations). It is
//! taken only when it meets the same residual test on the full system; a singular reduced
//! system (every element of a TVD stuck: redundant rows) or an inaccurate one falls back to the
//! full LU, and from there to the SVD, as before.

use super::lu::for_each_bit;
use super::sparse::SparseKkt;

/// The reduced system and its factors, reused from solve to solve.
#[derive(Debug, Clone, Default)]
pub(super) struct SchurBuffers {
    /// The reduced matrix (column-major, `q x q`), then its LU factors.
    s: Vec<f64>,
    /// Its right-hand side, then its solution `[lambda; a_Z]`.
    y: Vec<f64>,
    /// The massless shafts Z, in network order.
    massless: Vec<usize>,
}

impl SchurBuffers {
    /// Empties the buffers with room for a full system of size `max_dim`, whose reduced one is
    /// never larger (allocates only the first time).
    pub(super) fn clear_for(&mut self, max_dim: usize) {
        self.s.clear();
        self.s.reserve(max_dim * max_dim);
        self.massless.clear();
        self.massless.reserve(max_dim);
        self.y.clear();
        self.y.reserve(max_dim);
    }
}

/// The constraint rows touching shaft column `col` (bits of the rows `n..` of its pattern,
/// shifted down to row numbers).
fn constraint_rows(pattern: &[u64], col: usize, n: usize) -> u64 {
    pattern[col].checked_shr(n as u32).unwrap_or(0)
}

/// Solves the KKT system `k x = rhs` (column-major `dim x dim`, its first `n` rows the shafts,
/// `pattern` its row masks per column as the assembly recorded them) through the reduced system
/// above, into `x`. `false` when the reduced system is singular or its solution not finite: the
/// caller then solves the full system. The caller also checks the residual of `x`.
pub(super) fn solve_reduced(
    k: &[f64],
    rhs: &[f64],
    dim: usize,
    n: usize,
    pattern: &[u64],
    buf: &mut SchurBuffers,
    x: &mut Vec<f64>,
) -> bool {
    let m = dim - n;
    buf.massless.clear();
    buf.massless
        .extend((0..n).filter(|&i| k[i + i * dim] == 0.0));
    let q = m + buf.massless.len();
    let (s, y) = (&mut buf.s, &mut buf.y);
    s.clear();
    s.resize(q * q, 0.0);
    y.clear();
    y.extend_from_slice(&rhs[n..]);
    for i in 0..n {
        let h = k[i + i * dim];
        if h == 0.0 {
            continue;
        }
        let col = &k[i * dim..(i + 1) * dim];
        let rows = constraint_rows(pattern, i, n);
        let t_over_h = rhs[i] / h;
        for_each_bit(rows, |r| {
            let g_r = col[n + r];
            y[r] -= g_r * t_over_h;
            let g_r_over_h = g_r / h;
            for_each_bit(rows, |c| s[r + c * q] -= g_r_over_h * col[n + c]);
        });
    }
    for (z, &j) in buf.massless.iter().enumerate() {
        let at = m + z;
        y.push(rhs[j]);
        let col = &k[j * dim..(j + 1) * dim];
        for_each_bit(constraint_rows(pattern, j, n), |r| {
            s[r + at * q] = col[n + r];
            s[at + r * q] = col[n + r];
        });
    }
    if !solve_small(s, q, y) || !y.iter().all(|v| v.is_finite()) {
        return false;
    }
    x.clear();
    x.resize(dim, 0.0);
    x[n..].copy_from_slice(&y[..m]);
    for (z, &j) in buf.massless.iter().enumerate() {
        x[j] = y[m + z];
    }
    for i in 0..n {
        let h = k[i + i * dim];
        if h == 0.0 {
            continue;
        }
        let col = &k[i * dim..(i + 1) * dim];
        let mut t = rhs[i];
        for_each_bit(constraint_rows(pattern, i, n), |r| t -= col[n + r] * y[r]);
        x[i] = t / h;
    }
    true
}

/// [`solve_reduced`] on the blocks of `kkt` (whose entries and pattern are those of the dense
/// matrix, see [`super::sparse`]) instead of the dense matrix: the same operations on the same
/// values in the same order, so the same `x` and the same answer bit for bit, without the dense
/// matrix. `rhs` is the full system's right-hand side (`n + m`).
pub(super) fn solve_reduced_sparse(
    kkt: &SparseKkt,
    rhs: &[f64],
    buf: &mut SchurBuffers,
    x: &mut Vec<f64>,
) -> bool {
    let (n, m) = (kkt.n, kkt.m);
    // Sliced to their lengths once, so the loops below index slices, not vectors.
    let (h, g, rows_of) = (&kkt.h[..n], &kkt.g[..n * m], &kkt.rows_of[..n]);
    let (rhs_a, rhs_c) = rhs.split_at(n);
    buf.massless.clear();
    buf.massless.extend(
        h.iter()
            .enumerate()
            .filter(|(_, hi)| **hi == 0.0)
            .map(|(i, _)| i),
    );
    let q = m + buf.massless.len();
    buf.s.clear();
    buf.s.resize(q * q, 0.0);
    buf.y.clear();
    buf.y.extend_from_slice(rhs_c);
    buf.y.resize(q, 0.0);
    let (s, y) = (&mut buf.s[..], &mut buf.y[..]);
    for i in 0..n {
        let hi = h[i];
        if hi == 0.0 {
            continue;
        }
        let col = &g[i * m..(i + 1) * m];
        let rows = rows_of[i];
        let t_over_h = rhs_a[i] / hi;
        for_each_bit(rows, |r| {
            let g_r = col[r];
            y[r] -= g_r * t_over_h;
            let g_r_over_h = g_r / hi;
            for_each_bit(rows, |c| s[r + c * q] -= g_r_over_h * col[c]);
        });
    }
    for (z, &j) in buf.massless.iter().enumerate() {
        let at = m + z;
        y[at] = rhs_a[j];
        let col = &g[j * m..(j + 1) * m];
        for_each_bit(rows_of[j], |r| {
            s[r + at * q] = col[r];
            s[at + r * q] = col[r];
        });
    }
    if !solve_small_by_columns(s, q, y) || !y.iter().all(|v| v.is_finite()) {
        return false;
    }
    x.clear();
    x.resize(n + m, 0.0);
    let (xa, xl) = x.split_at_mut(n);
    xl.copy_from_slice(&y[..m]);
    for (z, &j) in buf.massless.iter().enumerate() {
        xa[j] = y[m + z];
    }
    let y = &y[..m];
    for i in 0..n {
        let hi = h[i];
        if hi == 0.0 {
            continue;
        }
        let col = &g[i * m..(i + 1) * m];
        let mut t = rhs_a[i];
        for_each_bit(rows_of[i], |r| t -= col[r] * y[r]);
        xa[i] = t / hi;
    }
    true
}

/// Solves the upper triangle of the column-major `q x q` factors `s` (on and above the diagonal)
/// for `y` in place, from the last row up.
fn back_substitute(s: &[f64], q: usize, y: &mut [f64]) {
    for i in (0..q).rev() {
        let mut t = y[i];
        for c in i + 1..q {
            t -= s[i + c * q] * y[c];
        }
        y[i] = t / s[i + i * q];
    }
}

/// Step `i`'s partial pivoting of the column-major `q x q` system `s y' = y`: the row from `i` on
/// with the largest magnitude in column `i` (the first of equals) is swapped into row `i`, in
/// `s` from column `i` on and in `y`. `false` when that column is zero there (singular).
fn pivot(s: &mut [f64], q: usize, y: &mut [f64], i: usize) -> bool {
    pivot_with_stride(s, q, q, y, i)
}

/// [`pivot`] on a system whose columns are `stride` apart (`stride >= q`; the small step keeps
/// its systems in fixed-size buffers, `driveline::small_step`).
#[inline(always)]
pub(super) fn pivot_with_stride(
    s: &mut [f64],
    stride: usize,
    q: usize,
    y: &mut [f64],
    i: usize,
) -> bool {
    let col = &s[i * stride..i * stride + q];
    let mut piv = i;
    let mut best = col[i].abs();
    for (r, v) in col.iter().enumerate().skip(i + 1) {
        let v = v.abs();
        if v > best {
            best = v;
            piv = r;
        }
    }
    if best == 0.0 {
        return false;
    }
    if piv != i {
        for c in i..q {
            s.swap(i + c * stride, piv + c * stride);
        }
        y.swap(i, piv);
    }
    true
}

/// [`solve_small`] with its elimination done column by column, the same operations on the
/// same values and so the same answer bit for bit: at step `i` every entry `(r, c)` below and
/// right of the pivot gets its one update `s_rc - l_r s_ic` (skipped where `l_r == 0`) from
/// values that step does not change, so the order of the entries is free; the multipliers `l_r`
/// are kept in column `i`, which no later step reads. By columns, the inner loop runs down a
/// contiguous column.
fn solve_small_by_columns(s: &mut [f64], q: usize, y: &mut [f64]) -> bool {
    let (s, y) = (&mut s[..q * q], &mut y[..q]);
    for i in 0..q {
        if !pivot(s, q, y, i) {
            return false;
        }
        let (left, right) = s.split_at_mut((i + 1) * q);
        let col_i = &mut left[i * q..];
        let d = col_i[i];
        let below = i + 1..q;
        for l in &mut col_i[below.clone()] {
            *l /= d;
        }
        let l = &col_i[below.clone()];
        let (y_top, y_below) = y.split_at_mut(i + 1);
        let y_i = y_top[i];
        for (yr, &lr) in y_below.iter_mut().zip(l) {
            if lr != 0.0 {
                *yr -= lr * y_i;
            }
        }
        for col_c in right.chunks_exact_mut(q) {
            let s_ic = col_c[i];
            for (src, &lr) in col_c[below.clone()].iter_mut().zip(l) {
                if lr != 0.0 {
                    *src -= lr * s_ic;
                }
            }
        }
    }
    back_substitute(s, q, y);
    true
}

/// Solves the column-major `q x q` system `s y' = y` in place (`y` becomes the solution, `s` is
/// destroyed) by Gaussian elimination with partial pivoting (Golub and Van Loan, Matrix
/// Computations, 4th ed., algorithm 3.4.1), skipping the rows whose multiplier is zero. `false`
/// when a column has no nonzero pivot (singular).
fn solve_small(s: &mut [f64], q: usize, y: &mut [f64]) -> bool {
    for i in 0..q {
        if !pivot(s, q, y, i) {
            return false;
        }
        let d = s[i + i * q];
        for r in i + 1..q {
            let l = s[r + i * q] / d;
            if l == 0.0 {
                continue;
            }
            for c in i + 1..q {
                s[r + c * q] -= l * s[i + c * q];
            }
            y[r] -= l * y[i];
        }
    }
    back_substitute(s, q, y);
    true
}
