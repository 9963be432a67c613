//! The linear algebra of one KKT solve: the reduced (Schur complement) system first, then the LU
//! with partial pivoting, then the SVD, each answer held to its residual tolerance.

use nalgebra::{DMatrix, DVector};

use super::super::lu::{
    STRUCTURED_MAX_DIM, amax, for_each_bit, lu_factor_dense, lu_factor_structured, lu_solve,
    residual_amax, residual_amax_structured,
};
use super::super::schur::{solve_reduced, solve_reduced_sparse};
use super::KktBuffers;

/// Relative residual `|K x - rhs|_inf <= tol (1 + |rhs|_inf)` a solution must meet: far above the
/// rounding of a well-posed system of this size (1e-13 here), far below any physical torque.
const KKT_RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Relative residual the reduced system's answer must meet to be taken (else the full LU
/// solves): rounding level, about 50 ulp, so that it is as accurate as the LU's. Measured on every
/// driveline and stuck set (test `the_reduced_kkt_solve_matches_the_dense_lu_for_every_driveline_and_stuck_set`):
/// with no element stuck the reduced residual is 1e-16..1e-15, as the LU's; with elements stuck
/// it can reach 1e-12..1e-11 (the stuck rows tie a 0.01 kg m^2 member to a 2.7 kg m^2 wheel and
/// the elimination loses digits), and those cases go to the full LU.
pub(crate) const REDUCED_RESIDUAL_TOLERANCE: f64 = 1e-14;

/// SVD iteration cap: a few hundred sweeps converge any matrix of this size; a cap makes a
/// pathological one fail (and be reported) instead of looping.
const SVD_MAX_ITERATIONS: usize = 1000;

/// Solves the KKT system `buf.k x = buf.rhs` (of size `dim`) into `buf.x`. Redundant
/// constraint rows (for example every element of a TVD locked at standstill) make it singular;
/// then the minimum-norm multipliers are taken from an SVD, which still gives the unique
/// accelerations. `false` when there is no solution: a non-finite entry, or a singular system
/// that is also inconsistent (say a massless, unconstrained shaft under a torque), which the
/// least-squares solution does not satisfy.
///
/// The first try is the reduced system of [`super::super::schur`] (the shafts with inertia eliminated;
/// `n` is the number of shaft rows), taken when its answer meets the residual test below. The
/// second is nalgebra's LU with partial pivoting (`DMatrix::lu().solve()`), done here on the
/// reused buffers, operation for operation as nalgebra 0.34 does it (so results are the same bit
/// for bit, which `lu_matches_nalgebra_bit_for_bit` checks), on the matrix's pattern
/// (`structured_lu_matches_the_dense_port_bit_for_bit`): a solve allocates nothing. The SVD
/// fallback is rare and uses nalgebra directly.
pub(super) fn solve_symmetric_indefinite(buf: &mut KktBuffers, dim: usize, n: usize) -> bool {
    let structured = buf.pattern.len() == dim && dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
    // Outside the pattern every entry is +0: only the written ones need the check.
    let k_finite = if structured {
        let mut finite = true;
        for (c, &rows) in buf.pattern.iter().enumerate() {
            let col = &buf.k[c * dim..(c + 1) * dim];
            for_each_bit(rows, |r| finite &= col[r].is_finite());
        }
        finite
    } else {
        buf.k.iter().all(|v| v.is_finite())
    };
    if !(k_finite && buf.rhs.iter().all(|v| v.is_finite())) {
        return false;
    }
    buf.reduced = false;
    if structured
        && !buf.full_only
        && solve_reduced(
            &buf.k,
            &buf.rhs,
            dim,
            n,
            &buf.pattern,
            &mut buf.schur,
            &mut buf.x,
        )
        && residual_amax_structured(&buf.k, dim, &buf.pattern, &buf.x, &buf.rhs, &mut buf.kx)
            <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs))
    {
        buf.reduced = true;
        return true;
    }
    solve_full(buf, dim)
}

/// The first try of [`solve_symmetric_indefinite`] on the blocks of `buf.sparse` (which the
/// caller filled for the system of `buf.rhs`), without the dense matrix: the same finiteness
/// check, the same reduced solve and the same residual test, bit for bit. `Some(false)` when an
/// entry is not finite, `Some(true)` when the reduced answer is taken (in `buf.x`), `None` when
/// the full system must be solved: the caller assembles it and calls [`solve_full`].
pub(super) fn solve_reduced_first(buf: &mut KktBuffers, dim: usize) -> Option<bool> {
    if !(buf.sparse.is_finite() & buf.rhs.iter().fold(true, |a, v| a & v.is_finite())) {
        return Some(false);
    }
    debug_assert_eq!(buf.rhs.len(), dim);
    buf.reduced = solve_reduced_sparse(&buf.sparse, &buf.rhs, &mut buf.schur, &mut buf.x)
        && buf.sparse.residual_amax(&buf.x, &buf.rhs)
            <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs));
    buf.reduced.then_some(true)
}

/// The full system `buf.k x = buf.rhs` (finite, of size `dim`; with its pattern in
/// `buf.pattern` when the structured LU runs) by the LU, then the SVD: see
/// [`solve_symmetric_indefinite`].
pub(super) fn solve_full(buf: &mut KktBuffers, dim: usize) -> bool {
    let structured = buf.pattern.len() == dim && dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
    let tolerance = KKT_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs));
    buf.lu.clear();
    buf.lu.extend_from_slice(&buf.k);
    if structured {
        buf.lu_pattern.clear();
        buf.lu_pattern.extend_from_slice(&buf.pattern);
        lu_factor_structured(
            &mut buf.lu,
            &buf.k,
            dim,
            &mut buf.lu_pattern,
            &mut buf.swaps,
            &mut buf.nonzero_rows,
        );
    } else {
        lu_factor_dense(&mut buf.lu, dim, &mut buf.swaps, &mut buf.nonzero_rows);
    }
    buf.x.clear();
    buf.x.extend_from_slice(&buf.rhs);
    if lu_solve(&buf.lu, dim, &buf.swaps, &mut buf.x) && buf.x.iter().all(|v| v.is_finite()) {
        let residual = if structured {
            residual_amax_structured(&buf.k, dim, &buf.pattern, &buf.x, &buf.rhs, &mut buf.kx)
        } else {
            residual_amax(&buf.k, dim, &buf.x, &buf.rhs, &mut buf.kx)
        };
        if residual <= tolerance {
            return true;
        }
    }
    let k = DMatrix::from_column_slice(dim, dim, &buf.k);
    let rhs = DVector::from_column_slice(&buf.rhs);
    let solves = |x: &DVector<f64>| {
        x.iter().all(|v| v.is_finite())
            && (&k * x - &rhs).amax() <= KKT_RESIDUAL_TOLERANCE * (1.0 + rhs.amax())
    };
    let Some(svd) = nalgebra::SVD::try_new(k.clone(), true, true, f64::EPSILON, SVD_MAX_ITERATIONS)
    else {
        return false;
    };
    match svd.solve(&rhs, 1e-12) {
        Ok(x) if solves(&x) => {
            buf.x.clear();
            buf.x.extend(x.iter().copied());
            true
        }
        _ => false,
    }
}
