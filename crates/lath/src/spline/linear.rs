//! Linear algebra of the spline solvers: [`Matrix`], a square matrix that knows each row's
//! band; [`Lu`], a sparse LU with threshold partial pivoting for the banded (or cyclically
//! banded) span system (block bidiagonal, `7` unknowns a span for DES: the work is
//! `O(m b^2)` plus `O(m b)` per wrap row, not `O(m^3)`); and [`dense_solve`], Gaussian
//! elimination of the small dense collocation blocks with several right-hand sides.

/// A square matrix stored densely (row-major) that remembers each row's first and last
/// written column, so that clearing it and reading its rows cost the band, not `n^2`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Matrix {
    n: usize,
    data: Vec<f64>,
    first: Vec<usize>,
    last: Vec<usize>,
}

impl Matrix {
    /// The zero `n x n` matrix (reusing the storage).
    pub fn reset(&mut self, n: usize) {
        if n != self.n {
            self.n = n;
            self.data.clear();
            self.data.resize(n * n, 0.0);
        } else {
            for r in 0..n {
                if self.first[r] <= self.last[r] {
                    self.data[r * n + self.first[r]..=r * n + self.last[r]].fill(0.0);
                }
            }
        }
        self.first.clear();
        self.first.resize(n, usize::MAX);
        self.last.clear();
        self.last.resize(n, 0);
    }

    /// The size `n`.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Row `r` from its first written column: `(first, entries)` (empty if none was written).
    pub fn row(&self, r: usize) -> (usize, &[f64]) {
        let (f, l) = (self.first[r], self.last[r]);
        if f > l {
            (r, &[])
        } else {
            (f, &self.data[r * self.n + f..=r * self.n + l])
        }
    }
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (r, c): (usize, usize)) -> &f64 {
        &self.data[r * self.n + c]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (r, c): (usize, usize)) -> &mut f64 {
        self.first[r] = self.first[r].min(c);
        self.last[r] = self.last[r].max(c);
        &mut self.data[r * self.n + c]
    }
}

/// The factors of `P A = L U` with the rows left in place: pivot `k` is row `pivots[k]`, whose
/// entries from column `k` on are row `k` of `U`; the multipliers of column `k` are listed in
/// `mults[starts[k]..starts[k + 1]]`. Each row is kept as its own contiguous segment from its
/// first nonzero column (`rows[r][c - first[r]]`, growing with the fill), so a step reads
/// only the few rows that reach its column, all of them hot in the cache; rows join the
/// elimination at their first nonzero column.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lu {
    n: usize,
    pivots: Vec<usize>,
    first: Vec<usize>,
    last: Vec<usize>,
    rows: Vec<Vec<f64>>,
    mults: Vec<(usize, f64)>,
    starts: Vec<usize>,
    // scratch
    order: Vec<usize>,
    active: Vec<usize>,
    vals: Vec<f64>,
    y: Vec<f64>,
}

impl Lu {
    /// Factors `a` (left as it is); `false` if a pivot vanishes (the matrix is singular to
    /// working precision).
    pub fn refactor(&mut self, a: &Matrix) -> bool {
        let n = a.size();
        self.n = n;
        self.first.clear();
        self.last.clear();
        self.rows.resize_with(n, Vec::new);
        let mut scale = 0.0f64;
        for r in 0..n {
            let (f, row) = a.row(r);
            if row.is_empty() {
                return false;
            }
            scale = row.iter().fold(scale, |m, v| m.max(v.abs()));
            self.first.push(f);
            self.last.push(f + row.len() - 1);
            self.rows[r].clear();
            self.rows[r].extend_from_slice(row);
        }
        self.order.clear();
        self.order.extend(0..n);
        let first = &self.first;
        self.order.sort_by_key(|&r| first[r]);
        self.pivots.clear();
        self.mults.clear();
        self.starts.clear();
        self.active.clear();
        let mut next = 0;
        for k in 0..n {
            while next < n && self.first[self.order[next]] <= k {
                self.active.push(self.order[next]);
                next += 1;
            }
            // the column's entries in the active rows, once
            self.vals.clear();
            let mut big = 0.0f64;
            for &r in &self.active {
                let v = self.rows[r].get(k - first[r]).copied().unwrap_or(0.0);
                big = big.max(v.abs());
                self.vals.push(v);
            }
            if big <= 1e-300 || big <= scale * 1e-15 {
                return false;
            }
            // threshold pivoting: of the rows within a factor 100 of the largest entry, the
            // one that ends first (a wrap row of a cyclic band as pivot would fill every row)
            let mut pick = 0;
            let mut reach = usize::MAX;
            for (i, (&r, v)) in self.active.iter().zip(&self.vals).enumerate() {
                if v.abs() >= 0.01 * big && self.last[r] < reach {
                    reach = self.last[r];
                    pick = i;
                }
            }
            let p = self.active.swap_remove(pick);
            let piv = self.vals.swap_remove(pick);
            self.pivots.push(p);
            self.starts.push(self.mults.len());
            let prow = std::mem::take(&mut self.rows[p]);
            let (fp, lp) = (first[p], self.last[p]);
            let tail = &prow[k + 1 - fp..];
            for (&r, &v) in self.active.iter().zip(&self.vals) {
                if v == 0.0 {
                    continue;
                }
                let l = v / piv;
                self.mults.push((r, l));
                let fr = first[r];
                let row = &mut self.rows[r];
                if row.len() < lp + 1 - fr {
                    row.resize(lp + 1 - fr, 0.0);
                }
                for (x, pv) in row[k + 1 - fr..=lp - fr].iter_mut().zip(tail) {
                    *x -= l * pv;
                }
                if lp > self.last[r] {
                    self.last[r] = lp;
                }
            }
            self.rows[p] = prow;
        }
        self.starts.push(self.mults.len());
        true
    }

    /// Solves `A x = b` in place with the factors.
    pub fn solve(&mut self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            let bk = b[self.pivots[k]];
            if bk != 0.0 {
                for &(r, l) in &self.mults[self.starts[k]..self.starts[k + 1]] {
                    b[r] -= l * bk;
                }
            }
        }
        // b[pivots[k]] holds entry k of the forward solution: gather it before the back
        // substitution writes x_k to b[k]
        self.y.clear();
        self.y.extend(self.pivots.iter().map(|&p| b[p]));
        for k in (0..n).rev() {
            let p = self.pivots[k];
            let (row, f) = (&self.rows[p], self.first[p]);
            let mut s = self.y[k];
            for c in k + 1..=self.last[p].max(k) {
                s -= row[c - f] * b[c];
            }
            b[k] = s / row[k - f];
        }
    }
}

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

/// Solves `a x = b` in place (`b` becomes `x`) with the factors in `lu`. Returns `false` if a
/// pivot vanishes (the matrix is singular to working precision).
pub(crate) fn solve(lu: &mut Lu, a: &Matrix, b: &mut [f64]) -> bool {
    if !lu.refactor(a) {
        return false;
    }
    lu.solve(b);
    true
}

#[cfg(test)]
mod tests {
    #[test]
    fn solves_a_cyclic_band() {
        let n = 9;
        let mut a = super::Matrix::default();
        a.reset(n);
        for i in 0..n {
            a[(i, i)] = 0.1 + i as f64 * 0.01;
            a[(i, (i + 1) % n)] = 2.0;
            a[(i, (i + 2) % n)] = -1.0;
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|c| a[(i, c)] * x[c]).sum())
            .collect();
        assert!(super::solve(&mut super::Lu::default(), &a, &mut b));
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-12, "{i}: {} {}", b[i], x[i]);
        }
    }

    #[test]
    fn dense_elimination_solves_several_right_hand_sides() {
        let n = 6;
        let a: Vec<f64> = (0..n * n)
            .map(|i| ((i * 5 + 1) % 7) as f64 - 3.0 + if i % (n + 1) == 0 { 0.3 } else { 0.0 })
            .collect();
        const NRHS: usize = 3;
        let x: Vec<[f64; NRHS]> = (0..n)
            .map(|i| std::array::from_fn(|c| (0.7 * (i * NRHS + c) as f64).sin()))
            .collect();
        let mut b = vec![[0.0; NRHS]; n];
        for i in 0..n {
            for c in 0..NRHS {
                b[i][c] = (0..n).map(|k| a[i * n + k] * x[k][c]).sum();
            }
        }
        let mut f = a.clone();
        assert!(super::dense_solve(&mut f, n, &mut b));
        for (u, v) in b.iter().flatten().zip(x.iter().flatten()) {
            assert!((u - v).abs() < 1e-12, "{u} {v}");
        }
    }

    #[test]
    fn one_factorisation_solves_several_right_hand_sides() {
        let n = 7;
        let a: Vec<f64> = (0..n * n)
            .map(|i| ((i * 7 + 3) % 11) as f64 - 5.0 + if i % (n + 1) == 0 { 0.5 } else { 0.0 })
            .collect();
        let mut m = super::Matrix::default();
        m.reset(n);
        for (i, v) in a.iter().enumerate() {
            m[(i / n, i % n)] = *v;
        }
        let mut lu = super::Lu::default();
        assert!(lu.refactor(&m));
        for k in 0..3 {
            let x: Vec<f64> = (0..n).map(|i| (i as f64 + k as f64).cos()).collect();
            let mut b: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|c| a[i * n + c] * x[c]).sum())
                .collect();
            lu.solve(&mut b);
            for i in 0..n {
                assert!((b[i] - x[i]).abs() < 1e-11, "{k} {i}: {} {}", b[i], x[i]);
            }
        }
    }
}
