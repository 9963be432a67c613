//! The KKT system of one solve held as its two blocks, `H` (diagonal) and `G` (a few short
//! rows), instead of the dense `dim x dim` matrix: what the reduced (Schur complement) solve and
//! its residual test read, without zeroing and filling the dense matrix on every solve.
//!
//! Every entry is the same double the dense assembly of [`super::solve`] writes: `H_ii = I_i - h
//! D_i`, and each entry of G summed with `+=` from +0 over the row's terms in their order (a
//! shaft named twice in one row gets the same two additions). The pattern is the dense one's too:
//! shaft `i`'s column has row `r` when a term of row `r` named `i`, whatever the sum. So the
//! reduced solve and the residual below repeat the dense path's operations in its order and give
//! its answer and its accept/reject decision bit for bit (test
//! `the_sparse_reduced_solve_equals_the_dense_one_bit_for_bit_for_every_driveline_and_stuck_set`).

use super::lu::for_each_bit;

/// `H`'s diagonal and `G` of one KKT system `[H, G^T; G, 0]`, reused from solve to solve.
#[derive(Debug, Clone, Default)]
pub(super) struct SparseKkt {
    /// Shaft count `n`.
    pub(super) n: usize,
    /// Row count `m` of G (ideal constraints, then stuck elements).
    pub(super) m: usize,
    /// `H_ii`, the shafts' diagonal entries (kg m^2).
    pub(super) h: Vec<f64>,
    /// G, `m x n`, column-major by shaft: entry (row `r`, shaft `i`) at `r + i * m`.
    pub(super) g: Vec<f64>,
    /// Per shaft, the rows of G whose terms name it (bit `r`): the dense pattern's rows `n..`
    /// of the shaft's column, shifted down by `n`.
    pub(super) rows_of: Vec<u64>,
    /// `(G x_a)_r` summed in the residual, one per row.
    g_x: Vec<f64>,
}

impl SparseKkt {
    /// Empties the blocks for `n` shafts and `m` rows (`m < 64`), with room for `max_m` rows
    /// (allocates only the first time).
    pub(super) fn clear_for(&mut self, n: usize, m: usize, max_m: usize) {
        debug_assert!(m < 64);
        self.n = n;
        self.m = m;
        self.h.clear();
        self.h.reserve(n);
        self.g.clear();
        self.g.reserve(n * max_m);
        self.g.resize(n * m, 0.0);
        self.rows_of.clear();
        self.rows_of.reserve(n);
        self.rows_of.resize(n, 0);
        self.g_x.clear();
        self.g_x.reserve(max_m);
    }

    /// Adds `coeff` to entry (row `r`, shaft `shaft`) of G, as the dense assembly's `+=` does.
    #[inline]
    pub(super) fn add(&mut self, r: usize, shaft: usize, coeff: f64) {
        self.g[r + shaft * self.m] += coeff;
        self.rows_of[shaft] |= 1u64 << r;
    }

    /// Whether every entry of H and G is finite (the dense check on the pattern: the entries of
    /// G outside it are +0).
    pub(super) fn is_finite(&self) -> bool {
        // a fold, not `all`: no early exit, so the loop is a few vector instructions
        let finite = |v: &[f64]| v.iter().fold(true, |a, x| a & x.is_finite());
        finite(&self.h) & finite(&self.g)
    }

    /// `|K x - rhs|_inf` of the full system, bit for bit as
    /// [`super::lu::residual_amax_structured`] computes it on the dense matrix and its pattern:
    /// each entry of `K x` summed from +0 over the same terms in the same order (column by column:
    /// for a shaft row its diagonal, then its rows of G in increasing order; for a row of G its
    /// shafts in increasing order), then the largest absolute difference in row order.
    pub(super) fn residual_amax(&mut self, x: &[f64], rhs: &[f64]) -> f64 {
        let (n, m) = (self.n, self.m);
        let (xa, xl) = x.split_at(n);
        let (rhs_a, rhs_c) = rhs.split_at(n);
        let (h, g, rows_of) = (&self.h[..n], &self.g[..n * m], &self.rows_of[..n]);
        let xl = &xl[..m];
        self.g_x.clear();
        self.g_x.resize(m, 0.0);
        let g_x = &mut self.g_x[..];
        let mut worst = 0.0_f64;
        for i in 0..n {
            let col = &g[i * m..(i + 1) * m];
            let xi = xa[i];
            let mut kx = 0.0;
            kx += h[i] * xi;
            for_each_bit(rows_of[i], |r| {
                kx += col[r] * xl[r];
                g_x[r] += col[r] * xi;
            });
            worst = worst.max((kx - rhs_a[i]).abs());
        }
        for (&y, &r) in g_x.iter().zip(rhs_c) {
            worst = worst.max((y - r).abs());
        }
        worst
    }
}
