//! Small dense linear systems `A X = B` with several right-hand sides, by Gaussian elimination
//! with partial pivoting (row `k` swapped with the row of the largest `|a_rk|`, `r >= k`; the
//! multipliers `l_r = a_rk / a_kk` applied to `A` and `B` together; back substitution
//! `x_k = (b_k - sum_{c > k} u_kc x_c) / u_kk`).
//!
//! [`dense_solve`] takes any `n` (the start's small systems, the generic span blocks);
//! [`solve_blocks`] is the same elimination, operation for operation (the same results
//! bit for bit), on augmented rows `[A | B]` of fixed width, for the collocation blocks of the
//! grids the spline solver uses (`N = 6, 12, 18, 27`): the loops have known bounds, no bounds
//! checks, and each row update `t_r -= l_r t_k` is one loop over blocks of 4 columns.
//!
//! A pivot below `1e-300` or below `1e-15` times the largest `|a_ij|` counts as singular.

use wide::f64x4;

/// Solves `a X = B` in place for a small dense `a` (row-major `n x n`, overwritten) and `R`
/// right-hand sides `b` (`n` rows of `R`, becomes `X`), by Gaussian elimination with partial
/// pivoting. Returns `false` if a pivot vanishes.
pub(crate) fn dense_solve<const R: usize>(a: &mut [f64], n: usize, b: &mut [[f64; R]]) -> bool {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for r in k + 1..n {
            let v = a[r * n + k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best <= 1e-300 || best <= scale * 1e-15 {
            return false;
        }
        if p != k {
            for c in k..n {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
        }
        let inv = 1.0 / a[k * n + k];
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let prow = &top[k * n + k + 1..(k + 1) * n];
        let (btop, bbottom) = b.split_at_mut(k + 1);
        let brow = btop[k];
        for (row, bro) in bottom.chunks_exact_mut(n).zip(bbottom.iter_mut()) {
            let l = row[k] * inv;
            if l == 0.0 {
                continue;
            }
            for (v, pv) in row[k + 1..].iter_mut().zip(prow) {
                *v -= l * pv;
            }
            for (v, pv) in bro.iter_mut().zip(&brow) {
                *v -= l * pv;
            }
        }
    }
    for k in (0..n).rev() {
        let inv = 1.0 / a[k * n + k];
        let (top, bottom) = b.split_at_mut(k + 1);
        let mut bk = top[k];
        for (akc, x) in a[k * n + k + 1..(k + 1) * n].iter().zip(bottom.iter()) {
            for (v, xv) in bk.iter_mut().zip(x) {
                *v -= akc * xv;
            }
        }
        for v in bk.iter_mut() {
            *v *= inv;
        }
        top[k] = bk;
    }
    true
}

/// [`dense_solve`] for `n = N` and `R` right-hand sides on augmented rows
/// `t_i = [a_i | b_i | 0...]` of `4 B >= N + R` entries in blocks of 4 (the padding stays
/// zero), the solution `X` into `x`: the same operations on the live entries in the same
/// order (the same `X` bit for bit). Each row update `t_r -= l_r t_k` runs over whole blocks
/// from the block of column `k + 1` (entries left of it are dead: column `k` becomes about
/// zero, columns below it are never read again), two SSE2 operations a block. `t` is
/// overwritten.
pub(crate) fn solve_blocks<const N: usize, const R: usize, const B: usize>(
    t: &mut [[[f64; 4]; B]; N],
    x: &mut [[f64; R]; N],
) -> bool {
    const { assert!(4 * B >= N + R) };
    // the largest |a_ij|, four lanes at a time (`v.fast_max(m)` skips a NaN `v`, as `v > m`)
    let mut m4 = f64x4::ZERO;
    let mut scale = 0.0f64;
    for row in t.iter() {
        for blk in &row[..N / 4] {
            m4 = f64x4::new(*blk).abs().fast_max(m4);
        }
        for v in &row.as_flattened()[N / 4 * 4..N] {
            let a = v.abs();
            if a > scale {
                scale = a;
            }
        }
    }
    for v in m4.to_array() {
        if v > scale {
            scale = v;
        }
    }
    for k in 0..N {
        // the first row of the largest |a_rk|, r >= k, in two interleaved chains
        let (mut p, mut best) = (k, t[k].as_flattened()[k].abs());
        let (mut p1, mut best1) = (N, -1.0);
        let mut r = k + 1;
        while r + 1 < N {
            let (u, v) = (
                t[r].as_flattened()[k].abs(),
                t[r + 1].as_flattened()[k].abs(),
            );
            if u > best1 {
                (p1, best1) = (r, u);
            }
            if v > best {
                (p, best) = (r + 1, v);
            }
            r += 2;
        }
        if r < N {
            let u = t[r].as_flattened()[k].abs();
            if u > best1 {
                (p1, best1) = (r, u);
            }
        }
        if best1 > best || (best1 == best && p1 < p) {
            (p, best) = (p1, best1);
        }
        if best <= 1e-300 || best <= scale * 1e-15 {
            return false;
        }
        if p != k {
            t.swap(k, p);
        }
        let inv = 1.0 / t[k].as_flattened()[k];
        let (top, bottom) = t.split_at_mut(k + 1);
        // from the block of column k + 1, a constant in each arm (loops of known length)
        macro_rules! from_block {
            ($($f:literal)*) => {
                match (k + 1) / 4 {
                    $($f => eliminate::<$f, B>(k, inv, &top[k], bottom),)*
                    _ => unreachable!("N <= 44"),
                }
            };
        }
        from_block!(0 1 2 3 4 5 6 7 8 9 10);
    }
    for (xr, row) in x.iter_mut().zip(t.iter()) {
        *xr = *row.as_flattened()[N..].first_chunk().expect("4 B >= N + R");
    }
    for k in (0..N).rev() {
        let row = t[k].as_flattened();
        let inv = 1.0 / row[k];
        let (top, bottom) = x.split_at_mut(k + 1);
        let mut bk = top[k];
        for (akc, xc) in row[k + 1..N].iter().zip(bottom.iter()) {
            for (v, xv) in bk.iter_mut().zip(xc) {
                *v -= akc * xv;
            }
        }
        for v in bk.iter_mut() {
            *v *= inv;
        }
        top[k] = bk;
    }
    true
}

/// The row updates of elimination step `k`: `t_r -= (t_rk / t_kk) t_k` for the rows `t_r` of
/// `bottom` (below `k`), on the blocks `F..B`, two rows at a time (each pivot block loaded
/// once for both). A row whose multiplier is zero is left as it is.
#[inline(always)]
fn eliminate<const F: usize, const B: usize>(
    k: usize,
    inv: f64,
    prow: &[[f64; 4]; B],
    bottom: &mut [[[f64; 4]; B]],
) {
    let (pairs, rest) = bottom.as_chunks_mut::<2>();
    for [r0, r1] in pairs {
        let (l0, l1) = (r0.as_flattened()[k] * inv, r1.as_flattened()[k] * inv);
        if l0 == 0.0 || l1 == 0.0 {
            for (row, l) in [(r0, l0), (r1, l1)] {
                if l != 0.0 {
                    let l = f64x4::new([l; 4]);
                    for b in F..B {
                        row[b] = (f64x4::new(row[b]) - l * f64x4::new(prow[b])).to_array();
                    }
                }
            }
            continue;
        }
        let (l0, l1) = (f64x4::new([l0; 4]), f64x4::new([l1; 4]));
        for b in F..B {
            let pv = f64x4::new(prow[b]);
            r0[b] = (f64x4::new(r0[b]) - l0 * pv).to_array();
            r1[b] = (f64x4::new(r1[b]) - l1 * pv).to_array();
        }
    }
    for row in rest {
        let l = row.as_flattened()[k] * inv;
        if l != 0.0 {
            let l = f64x4::new([l; 4]);
            for b in F..B {
                row[b] = (f64x4::new(row[b]) - l * f64x4::new(prow[b])).to_array();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A well-conditioned but non-symmetric `n x n` matrix that needs row swaps.
    fn matrix(n: usize) -> Vec<f64> {
        (0..n * n)
            .map(|i| {
                let (r, c) = (i / n, i % n);
                (0.9 * (r * 7 + c * 3) as f64).sin() + if c == (r + 1) % n { 2.5 } else { 0.0 }
            })
            .collect()
    }

    fn check<const N: usize, const B: usize>() {
        const R: usize = 3;
        let a = matrix(N);
        let x: Vec<[f64; R]> = (0..N)
            .map(|i| std::array::from_fn(|c| (0.7 * (i * R + c) as f64 + 0.1).cos()))
            .collect();
        let mut b = [[0.0; R]; N];
        for i in 0..N {
            for c in 0..R {
                b[i][c] = (0..N).map(|k| a[i * N + k] * x[k][c]).sum();
            }
        }
        let mut bg = b.to_vec();
        assert!(dense_solve(&mut a.clone(), N, &mut bg));
        let mut t = [[[0.0; 4]; B]; N];
        for (i, row) in t.iter_mut().enumerate() {
            let flat = row.as_flattened_mut();
            flat[..N].copy_from_slice(&a[i * N..(i + 1) * N]);
            flat[N..N + R].copy_from_slice(&b[i]);
        }
        let mut xs = [[0.0; R]; N];
        assert!(solve_blocks::<N, R, B>(&mut t, &mut xs));
        for ((u, v), t) in xs.iter().zip(&bg).zip(&x) {
            // the same operations: the same bits
            assert_eq!(u, v);
            for (ui, ti) in u.iter().zip(t) {
                assert!((ui - ti).abs() < 1e-12, "N {N}: {ui} vs {ti}");
            }
        }
    }

    #[test]
    fn the_fixed_elimination_solves_and_matches_the_generic_one() {
        check::<1, 1>();
        check::<5, 2>();
        check::<8, 3>();
        check::<8, 4>();
        check::<12, 4>();
        check::<18, 6>();
        check::<27, 8>();
    }

    #[test]
    fn singular_matrices_are_refused() {
        let a = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        let mut g = a.as_flattened().to_vec();
        assert!(!dense_solve(&mut g, 3, &mut [[1.0]; 3]));
        let mut t = a.map(|r| [[r[0], r[1], r[2], 1.0]]);
        assert!(!solve_blocks::<3, 1, 1>(&mut t, &mut [[0.0]; 3]));
    }
}

/// A dense row-major matrix, `rows x cols` (the Newton solvers' Jacobians).
#[derive(Clone, Debug, Default)]
pub(crate) struct RowMajor {
    pub rows: usize,
    pub cols: usize,
    /// Row `i` is `data[i * cols..(i + 1) * cols]`.
    pub data: Vec<f64>,
}

impl RowMajor {
    /// Multiplies row `i` by `w[i]` (divides it, with `divide`).
    pub fn scale_rows(&mut self, w: &[f64], divide: bool) {
        for (row, wi) in self.data.chunks_exact_mut(self.cols).zip(w) {
            for v in row {
                if divide {
                    *v /= wi;
                } else {
                    *v *= wi;
                }
            }
        }
    }
}

/// faer's LU with partial pivoting, in place in buffers kept between factorisations (square
/// matrices), or its QR least squares (more rows than columns).
pub(crate) struct DenseLu {
    a: faer::Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: Option<(usize, faer::dyn_stack::MemBuffer)>,
    qr: Option<faer::linalg::solvers::Qr<f64>>,
}

impl Default for DenseLu {
    fn default() -> DenseLu {
        DenseLu {
            a: faer::Mat::new(),
            perm: Vec::new(),
            perm_inv: Vec::new(),
            mem: None,
            qr: None,
        }
    }
}

impl crate::numerics::newton::LinearSolve for DenseLu {
    type Matrix = RowMajor;

    fn factor(&mut self, m: &RowMajor) -> bool {
        use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        use faer::Par;
        if m.data.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let (nr, n) = (m.rows, m.cols);
        if nr != n {
            let a = faer::Mat::<f64>::from_fn(nr, n, |i, j| m.data[i * n + j]);
            self.qr = Some(a.qr());
            return true;
        }
        self.qr = None;
        self.a.resize_with(n, n, |_, _| 0.0);
        for j in 0..n {
            for (i, a) in self.a.col_as_slice_mut(j).iter_mut().enumerate() {
                *a = m.data[i * n + j];
            }
        }
        self.perm.resize(n, 0);
        self.perm_inv.resize(n, 0);
        if self.mem.as_ref().is_none_or(|(k, _)| *k != n) {
            let req = StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default()),
                solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
            ]);
            self.mem = Some((n, MemBuffer::new(req)));
        }
        let stack = MemStack::new(&mut self.mem.as_mut().expect("allocated above").1);
        factor::lu_in_place(
            self.a.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        true
    }

    fn solve_in_place(&mut self, b: &mut [f64]) {
        use faer::linalg::lu::partial_pivoting::solve;
        use faer::linalg::solvers::SolveLstsq;
        use faer::{Conj, MatMut, Par};
        if let Some(qr) = &self.qr {
            let rhs = faer::Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
            let x = qr.solve_lstsq(&rhs);
            let n = x.nrows();
            for (i, v) in b[..n].iter_mut().enumerate() {
                *v = x[(i, 0)];
            }
            return;
        }
        let n = self.perm.len();
        let perm = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let stack = faer::dyn_stack::MemStack::new(&mut self.mem.as_mut().expect("factored").1);
        let rhs = MatMut::from_column_major_slice_mut(&mut b[..n], n, 1);
        solve::solve_in_place_with_conj(
            self.a.as_ref(),
            self.a.as_ref(),
            perm,
            Conj::No,
            rhs,
            Par::Seq,
            stack,
        );
    }
}
