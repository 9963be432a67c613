//! LU factorisation with partial pivoting for the driveline's KKT systems, on reused buffers.
//!
//! Two factorisations that give the same factors bit for bit (test
//! `structured_lu_matches_the_dense_port_bit_for_bit`):
//! * [`lu_factor_dense`]: nalgebra 0.34's `LU::new` ported operation for operation (test
//!   `lu_matches_nalgebra_bit_for_bit`), the oracle and the fallback.
//! * [`lu_factor_structured`]: the same operations on the entries that can be nonzero, found from a
//!   sparsity pattern (one bit mask per column) that the KKT assembly records and the elimination
//!   grows by its fill-in. A driveline's system is mostly zeros (the car's Rav-TVD: 12 x 12 with 40
//!   nonzeros, two of its shafts, the front wheels, not coupled at all), so the dense port spends
//!   almost all its time looking at zeros: the pivot search, the row swaps and the column updates
//!   here visit only the pattern.
//!
//! The pattern: bit `r` of `pattern[c]` is set when entry `(r, c)` of the column-major matrix may
//! be nonzero, and every entry outside it is exactly +0. A superset is always safe (a zero inside
//! the pattern is handled as the dense port handles it); a missing nonzero is not.
//!
//! Why the two are the same bit for bit: every entry outside the pattern is exactly +0, so (i) it
//! never wins a pivot search (`|+0| > best` is false, and the search starts at the diagonal as
//! nalgebra's does), (ii) swapping two such entries moves nothing, and (iii) the dense port skips
//! the update of a column whose pivot-row entry is 0 and, in a column it updates, the rows whose
//! multiplier is 0. What is left is the same multiplications and additions on the same values in
//! the same order. The one place where the dense port writes into zeros, the scaling of a column's
//! multipliers (`+0 * (1/diag)` is a signed zero), is done densely here too, so even the signs of
//! the zeros of L agree. The port's special paths for infinite or NaN multipliers and pivots (which
//! only an overflow inside the elimination can produce, the inputs being checked finite) are not
//! reproduced: on meeting one the structured factorisation starts again with the dense port.

/// Largest system the structured factorisation takes (one `u64` bit per row); larger ones use
/// the dense port. The drivelines here have at most 14 rows (8 shafts, 4 gear rows, 2 stuck
/// elements).
pub(super) const STRUCTURED_MAX_DIM: usize = 64;

/// The bit of row `r` in a column's pattern.
#[inline]
pub(super) fn row_bit(r: usize) -> u64 {
    1u64 << r
}

/// The rows strictly below `i`, as a pattern mask.
fn rows_below(i: usize) -> u64 {
    (!0u64).checked_shl(i as u32 + 1).unwrap_or(0)
}

/// Calls `f(r)` for every set bit `r` of `bits`, in increasing order.
#[inline]
pub(super) fn for_each_bit(mut bits: u64, mut f: impl FnMut(usize)) {
    while bits != 0 {
        f(bits.trailing_zeros() as usize);
        bits &= bits - 1;
    }
}

/// Swaps bits `i` and `j` of `mask`.
fn swap_bits(mask: &mut u64, i: usize, j: usize) {
    let (bi, bj) = (*mask >> i & 1, *mask >> j & 1);
    if bi != bj {
        *mask ^= row_bit(i) | row_bit(j);
    }
}

/// [`lu_factor_dense`] on `a` (a copy of `k`), visiting only the entries that `pattern` (that of
/// `k`, `dim <= STRUCTURED_MAX_DIM`) and the fill-in leave possibly nonzero: the same
/// factors and swaps bit for bit (see the module's comment). `pattern` is overwritten with the
/// fill-in pattern. If an infinite or NaN multiplier or pivot appears, `a` is copied from `k`
/// again and factorised by the dense port, whose handling of them is nalgebra's.
pub(super) fn lu_factor_structured(
    a: &mut [f64],
    k: &[f64],
    dim: usize,
    pattern: &mut [u64],
    swaps: &mut Vec<(usize, usize)>,
    nonzero_rows: &mut Vec<usize>,
) {
    debug_assert!(dim <= STRUCTURED_MAX_DIM && pattern.len() == dim && a.len() == dim * dim);
    if !lu_factor_on_pattern(a, dim, pattern, swaps) {
        a.copy_from_slice(k);
        lu_factor_dense(a, dim, swaps, nonzero_rows);
    }
}

/// The elimination of [`lu_factor_structured`]; `false` (factors unfinished) on a non-finite
/// multiplier or pivot.
// `c` indexes both the pattern and the column offset into `a`, as in the dense port
#[allow(clippy::needless_range_loop)]
fn lu_factor_on_pattern(
    a: &mut [f64],
    dim: usize,
    pattern: &mut [u64],
    swaps: &mut Vec<(usize, usize)>,
) -> bool {
    swaps.clear();
    for i in 0..dim {
        let below = rows_below(i);
        let mut piv = i;
        let mut best = a[i + i * dim].abs();
        for_each_bit(pattern[i] & below, |r| {
            let v = a[r + i * dim].abs();
            if v > best {
                best = v;
                piv = r;
            }
        });
        let diag = a[piv + i * dim];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps.push((i, piv));
            // Left of i and in column i, densely as the port does: these columns hold the
            // multipliers, whose zeros may be signed (see the scaling below).
            for c in 0..=i {
                a.swap(i + c * dim, piv + c * dim);
            }
            swap_bits(&mut pattern[i], i, piv);
            // Right of i only where either row may be nonzero: elsewhere both entries are +0.
            let rows = row_bit(i) | row_bit(piv);
            for c in i + 1..dim {
                if pattern[c] & rows != 0 {
                    a.swap(i + c * dim, piv + c * dim);
                    swap_bits(&mut pattern[c], i, piv);
                }
            }
        }
        let inv_diag = 1.0 / diag;
        // Densely, as the port does: a zero times a negative 1/diag is -0, and the forward
        // substitution adds these zeros too.
        for r in i + 1..dim {
            a[r + i * dim] *= inv_diag;
        }
        let mut nonzero = 0u64;
        let mut finite = true;
        for_each_bit(pattern[i] & below, |r| {
            let l = a[r + i * dim];
            finite &= l.is_finite();
            if l != 0.0 {
                nonzero |= row_bit(r);
            }
        });
        if !finite {
            return false;
        }
        let row_i = row_bit(i);
        for c in i + 1..dim {
            if pattern[c] & row_i == 0 {
                continue;
            }
            let (left, right) = a.split_at_mut(c * dim);
            let col_i = &left[i * dim..(i + 1) * dim];
            let col_c = &mut right[..dim];
            let pivot = col_c[i];
            if pivot == 0.0 {
                continue;
            }
            if !pivot.is_finite() {
                return false;
            }
            for_each_bit(nonzero, |r| col_c[r] += -pivot * col_i[r]);
            pattern[c] |= nonzero;
        }
    }
    true
}

/// [`residual_amax`] summing only the entries in `pattern` (that of `k`). The same value bit for
/// bit when `x` is finite: a skipped term is `+0 * x_j`, a signed zero, which leaves any nonzero
/// partial sum as it is and can change only the sign of a zero one, which `|y - r|` does not see.
pub(super) fn residual_amax_structured(
    k: &[f64],
    dim: usize,
    pattern: &[u64],
    x: &[f64],
    rhs: &[f64],
    kx: &mut Vec<f64>,
) -> f64 {
    kx.clear();
    kx.resize(dim, 0.0);
    for (j, (&xj, &col_pattern)) in x.iter().zip(pattern).enumerate() {
        let col = &k[j * dim..(j + 1) * dim];
        for_each_bit(col_pattern, |r| kx[r] += col[r] * xj);
    }
    kx.iter()
        .zip(rhs)
        .fold(0.0, |a: f64, (&y, &r)| a.max((y - r).abs()))
}

/// Largest absolute entry (nalgebra's `amax`: 0 for an empty slice).
pub(super) fn amax(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a: f64, b| a.max(b.abs()))
}

/// `|K x - rhs|_inf`, with `K x` summed column by column as nalgebra's `gemv` does (`y = K[.,0]
/// x0`, then `y = K[.,j] xj + y`; `y += p` here is the same sum, IEEE addition commutes exactly,
/// as in the LU below, where nalgebra's `axpy` computes `-p l + y`).
pub(super) fn residual_amax(
    k: &[f64],
    dim: usize,
    x: &[f64],
    rhs: &[f64],
    kx: &mut Vec<f64>,
) -> f64 {
    kx.clear();
    kx.extend((0..dim).map(|i| k[i] * x[0]));
    for (j, &xj) in x.iter().enumerate().skip(1) {
        let col = &k[j * dim..(j + 1) * dim];
        for (y, &kij) in kx.iter_mut().zip(col) {
            *y += kij * xj;
        }
    }
    kx.iter()
        .zip(rhs)
        .fold(0.0, |a: f64, (&y, &r)| a.max((y - r).abs()))
}

/// In-place LU factorisation with partial (row) pivoting of the column-major `dim x dim` matrix
/// `a`: nalgebra 0.34's `LU::new` (Doolittle, the pivot the first entry of largest magnitude at
/// or below the diagonal; a column with none is skipped). `swaps` receives the row swaps;
/// `nonzero_rows` is a buffer.
pub(super) fn lu_factor_dense(
    a: &mut [f64],
    dim: usize,
    swaps: &mut Vec<(usize, usize)>,
    nonzero_rows: &mut Vec<usize>,
) {
    swaps.clear();
    for i in 0..dim {
        let mut piv = i;
        let mut best = a[i + i * dim].abs();
        for r in i + 1..dim {
            let v = a[r + i * dim].abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        let diag = a[piv + i * dim];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps.push((i, piv));
            // the rows swap in every column: those left of i here, i and right of it below
            for c in 0..=i {
                a.swap(i + c * dim, piv + c * dim);
            }
        }
        let inv_diag = 1.0 / diag;
        for r in i + 1..dim {
            a[r + i * dim] *= inv_diag;
        }
        // Skipped updates, the same bit for bit: `-pivot l` with a zero `l` (or a zero pivot) is a
        // signed zero, and `y + (+-0) = y` for every `y` but -0, which the entries below the
        // diagonal here never are (they start as +0 or nonzero and only ever get sums). The
        // product is a signed zero only while the other factor is finite (zero times infinity is
        // NaN), hence the two checks. KKT systems are mostly zeros: this skips most of the work.
        let col_i = &a[i * dim..(i + 1) * dim];
        let multipliers_finite = col_i[i + 1..].iter().all(|l| l.is_finite());
        nonzero_rows.clear();
        nonzero_rows.extend((i + 1..dim).filter(|&r| col_i[r] != 0.0));
        for c in i + 1..dim {
            // column i (the multipliers) is read while column c is updated: split, so the loop
            // runs on slices without index checks
            let (left, right) = a.split_at_mut(c * dim);
            let col_i = &left[i * dim..(i + 1) * dim];
            let col_c = &mut right[..dim];
            if piv != i {
                col_c.swap(i, piv);
            }
            let pivot = col_c[i];
            if pivot == 0.0 && multipliers_finite {
                continue;
            }
            if pivot.is_finite() {
                for &r in nonzero_rows.iter() {
                    col_c[r] += -pivot * col_i[r];
                }
            } else {
                for (y, &l) in col_c[i + 1..].iter_mut().zip(&col_i[i + 1..]) {
                    *y += -pivot * l;
                }
            }
        }
    }
}

/// Solves `A x = b` in place from the factors of [`lu_factor_dense`] (or [`lu_factor_structured`]), as nalgebra's `LU::solve_mut`:
/// the row swaps, forward substitution with the unit lower factor, back substitution with the
/// upper one. `false` when a diagonal entry of U is zero (singular).
pub(super) fn lu_solve(lu: &[f64], dim: usize, swaps: &[(usize, usize)], b: &mut [f64]) -> bool {
    for &(i, piv) in swaps {
        b.swap(i, piv);
    }
    for i in 0..dim.saturating_sub(1) {
        let coeff = b[i] / 1.0;
        let col = &lu[i * dim..(i + 1) * dim];
        for (y, &l) in b[i + 1..dim].iter_mut().zip(&col[i + 1..]) {
            *y += -coeff * l;
        }
    }
    for i in (0..dim).rev() {
        let col = &lu[i * dim..(i + 1) * dim];
        let diag = col[i];
        if diag == 0.0 {
            return false;
        }
        let coeff = b[i] / diag;
        b[i] = coeff;
        for (y, &u) in b[..i].iter_mut().zip(&col[..i]) {
            *y += -coeff * u;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A small deterministic generator (SplitMix64), so the matrices are the same on every run.
    struct Rng(u64);

    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// A KKT-shaped system `[M, G^T; G, 0]` of `n` shafts and `m` rows, with entries of mixed
    /// magnitude (inertias 1e-3..1e1, gear coefficients about 1) and zeros where a row does not
    /// touch a shaft, so pivoting happens as in the driveline's systems.
    fn kkt(rng: &mut Rng, n: usize, m: usize) -> (Vec<f64>, Vec<f64>) {
        let dim = n + m;
        let mut k = vec![0.0; dim * dim];
        for i in 0..n {
            k[i + i * dim] = 10f64.powf(2.0 * rng.next_f64() - 1.0);
        }
        for r in 0..m {
            for s in 0..n {
                if rng.next_f64() > 0.3 {
                    let c = 3.0 * rng.next_f64();
                    k[(n + r) + s * dim] = c;
                    k[s + (n + r) * dim] = c;
                }
            }
        }
        let rhs = (0..dim).map(|_| 500.0 * rng.next_f64()).collect();
        (k, rhs)
    }

    /// The LU port must reproduce nalgebra's `DMatrix::lu().solve()` bit for bit (the reference
    /// replays depend on it), and the residual nalgebra's `(&k * x - &rhs).amax()`: on regular
    /// and on singular KKT systems of the driveline's sizes.
    #[test]
    fn lu_matches_nalgebra_bit_for_bit() {
        let mut rng = Rng(12);
        let mut compared = 0;
        let mut singular = 0;
        for case in 0..400 {
            let n = 2 + case % 9;
            let m = case % (n + 1);
            let (mut k, rhs) = kkt(&mut rng, n, m);
            if case % 5 == 0 && m >= 2 {
                // a redundant row: the system is singular, as with every brake of a TVD locked
                let dim = n + m;
                for s in 0..n {
                    let c = k[n + s * dim];
                    k[(n + 1) + s * dim] = c;
                    k[s + (n + 1) * dim] = c;
                }
            }
            let dim = n + m;
            let km = DMatrix::from_column_slice(dim, dim, &k);
            let rm = DVector::from_column_slice(&rhs);
            let theirs = km.clone().lu().solve(&rm);
            let mut lu = k.clone();
            let mut swaps = Vec::new();
            lu_factor_dense(&mut lu, dim, &mut swaps, &mut Vec::new());
            let mut ours = rhs.clone();
            let solved = lu_solve(&lu, dim, &swaps, &mut ours);
            match theirs {
                Some(x) => {
                    assert!(solved, "case {case}: nalgebra solved it, the port did not");
                    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&ours), bits(x.as_slice()), "case {case}");
                    let mut kx = Vec::new();
                    let r = residual_amax(&k, dim, &ours, &rhs, &mut kx);
                    assert_eq!(
                        r.to_bits(),
                        (&km * &x - &rm).amax().to_bits(),
                        "case {case}"
                    );
                    assert_eq!(amax(&rhs).to_bits(), rm.amax().to_bits());
                    compared += 1;
                }
                None => {
                    assert!(
                        !solved,
                        "case {case}: the port solved what nalgebra could not"
                    );
                    singular += 1;
                }
            }
        }
        assert!(
            compared >= 250 && singular > 0,
            "{compared} solved, {singular} singular"
        );
    }

    /// The pattern of `k`: every entry that is not +0 (what the KKT assembly records, give or
    /// take the written zeros, which a superset may hold).
    fn pattern_of(k: &[f64], dim: usize) -> Vec<u64> {
        (0..dim)
            .map(|c| {
                (0..dim)
                    .filter(|&r| k[r + c * dim].to_bits() != 0)
                    .fold(0, |m, r| m | row_bit(r))
            })
            .collect()
    }

    /// The structured LU must give the dense port's factors, swaps, solution and residual bit for
    /// bit (signed zeros included, compared as bits): on KKT systems like the driveline's, with
    /// massless shafts (zero diagonal), shafts no row touches (the car's front wheels), redundant
    /// rows (singular), a pattern padded with entries that are in fact zero, and entries so large
    /// that the elimination overflows (where it must hand over to the dense port).
    #[test]
    fn structured_lu_matches_the_dense_port_bit_for_bit() {
        let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        let mut rng = Rng(13);
        let (mut solved, mut singular, mut handed_over) = (0, 0, 0);
        for case in 0..2000 {
            let n = 1 + case % 10;
            let m = case % (n + 1);
            let dim = n + m;
            let (mut k, mut rhs) = kkt(&mut rng, n, m);
            for s in 0..n {
                let u = rng.next_f64();
                if u > 0.7 {
                    // massless, as the car's propshaft (singular when no row touches it)
                    k[s + s * dim] = 0.0;
                } else if u < -0.7 {
                    // free: no row touches it
                    for r in n..dim {
                        k[r + s * dim] = 0.0;
                        k[s + r * dim] = 0.0;
                    }
                }
            }
            if case % 5 == 0 && m >= 2 {
                for s in 0..n {
                    let c = k[n + s * dim];
                    k[(n + 1) + s * dim] = c;
                    k[s + (n + 1) * dim] = c;
                }
            }
            if case % 37 == 0 {
                // overflow inside the elimination: inf or NaN fill-in
                // (partial pivoting keeps |l| <= 1, so only sums near f64::MAX overflow)
                for v in k.iter_mut().chain(rhs.iter_mut()) {
                    *v *= 5e307;
                }
            }
            let mut pattern = pattern_of(&k, dim);
            if case % 3 == 0 {
                for p in pattern.iter_mut() {
                    *p |= (rng.next_f64().to_bits() >> 7) & ((1u64 << dim) - 1);
                }
            }
            let mut dense = k.clone();
            let mut dense_swaps = Vec::new();
            lu_factor_dense(&mut dense, dim, &mut dense_swaps, &mut Vec::new());
            let mut structured = k.clone();
            let mut swaps = Vec::new();
            let mut p = pattern.clone();
            let hands_over = !lu_factor_on_pattern(
                &mut structured.clone(),
                dim,
                &mut p.clone(),
                &mut Vec::new(),
            );
            handed_over += usize::from(hands_over);
            lu_factor_structured(
                &mut structured,
                &k,
                dim,
                &mut p,
                &mut swaps,
                &mut Vec::new(),
            );
            assert_eq!(bits(&structured), bits(&dense), "case {case}: factors");
            assert_eq!(swaps, dense_swaps, "case {case}: swaps");
            // the fill-in pattern covers every entry of the factors that is not +0 (but for the
            // strictly lower multipliers, scaled densely; and unless the dense port took over)
            let factors_pattern = pattern_of(&structured, dim);
            for c in (0..dim).filter(|_| !hands_over) {
                let upper = (!0u64).checked_shl(c as u32 + 1).map_or(!0, |m| !m);
                assert_eq!(
                    factors_pattern[c] & upper & !p[c],
                    0,
                    "case {case}: column {c} has entries outside the pattern"
                );
            }
            let (mut x_dense, mut x) = (rhs.clone(), rhs.clone());
            let ok_dense = lu_solve(&dense, dim, &dense_swaps, &mut x_dense);
            let ok = lu_solve(&structured, dim, &swaps, &mut x);
            assert_eq!(ok, ok_dense);
            assert_eq!(bits(&x), bits(&x_dense), "case {case}: solution");
            if ok && x.iter().all(|v| v.is_finite()) {
                let mut kx = Vec::new();
                let r_dense = residual_amax(&k, dim, &x, &rhs, &mut kx);
                let r = residual_amax_structured(&k, dim, &pattern, &x, &rhs, &mut kx);
                assert_eq!(r.to_bits(), r_dense.to_bits(), "case {case}: residual");
                solved += 1;
            } else {
                singular += 1;
            }
        }
        assert!(
            solved >= 800 && singular >= 100 && handed_over >= 3,
            "{solved} solved, {singular} singular, {handed_over} handed over"
        );
    }
}
