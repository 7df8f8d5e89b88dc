//! The collocation grid of a span: `N` Chebyshev-Lobatto points in `sigma = s / L in [0, 1]`,
//! Clenshaw-Curtis weights, and the matrices of repeated integration from `sigma = 0`.
//!
//! A polynomial `w` of degree `< N` given by its values at the points has the `j`-fold
//! integral `(J^j w)(sigma) = integral_0^sigma (sigma - t)^(j-1) / (j-1)! w(t) dt`, a
//! polynomial of degree `< N + j` whose values at the points are `S_j w` exactly (built
//! through the Chebyshev coefficients, [`crate::numerics::cheb`]). The last point is `sigma = 1`, so
//! the last row of `S_j` gives the span's end values.

use crate::numerics::cheb;
use crate::numerics::grid::Lobatto;
use std::cell::RefCell;
use std::ops::Deref;
use std::rc::Rc;

/// Points, weights and integration matrices for `N` points and up to `d`-fold integrals.
#[derive(Debug)]
pub(crate) struct SpanGrid {
    /// The points (and through them `n`, `sigma`, `weights`, `to_coeffs`; `sigma_0 = 0`,
    /// `sigma_{N-1} = 1`).
    pub nodes: Lobatto,
    /// `ints[j - 1]` is `S_j` (row-major `N x N`), `j = 1..=d`.
    pub ints: Vec<Vec<f64>>,
    /// `S_d^T` (the last of `ints` column by column), for [`SpanGrid::int_d_t`].
    int_d_t: Vec<f64>,
    /// `to_coeffs` and `S_1` as [`Panels`] (for products with vectors).
    coeffs_panels: Panels,
    pub s1_panels: Panels,
}

impl Deref for SpanGrid {
    type Target = Lobatto;
    fn deref(&self) -> &Lobatto {
        &self.nodes
    }
}

impl SpanGrid {
    fn build(n: usize, d: usize) -> SpanGrid {
        let nodes = Lobatto::new(n);
        let ints = nodes.integrals(&cheb::lobatto(n), d);
        SpanGrid {
            int_d_t: ints.last().map_or(Vec::new(), |s| {
                (0..n * n).map(|k| s[(k % n) * n + k / n]).collect()
            }),
            coeffs_panels: Panels::new(&nodes.to_coeffs, n),
            s1_panels: Panels::new(&ints[0], n),
            ints,
            nodes,
        }
    }

    /// The grid of `n` points with integrals up to `d`-fold (built once per thread).
    pub fn get(n: usize, d: usize) -> Rc<SpanGrid> {
        thread_local! {
            static CACHE: Cache<(usize, usize), SpanGrid> = const { RefCell::new(Vec::new()) };
        }
        cached(&CACHE, (n, d), || SpanGrid::build(n, d))
    }

    /// `S_j` (`j >= 1`).
    pub fn int(&self, j: usize) -> &[f64] {
        &self.ints[j - 1]
    }

    /// `S_d^T` for the grid's `d` (row-major: column `c` of `S_d` in row `c`).
    pub fn int_d_t(&self) -> &[f64] {
        &self.int_d_t
    }

    /// The values at the points of `to` of the interpolant of values at this grid's points
    /// and of its integral from `sigma = 0`, as matrices (built once per thread and pair).
    pub fn transfer(&self, to: &SpanGrid) -> Rc<Transfer> {
        thread_local! {
            static CACHE: Cache<(usize, usize), Transfer> = const { RefCell::new(Vec::new()) };
        }
        cached(&CACHE, (self.n, to.n), || {
            let nf = self.n;
            let at: Vec<f64> = to.sigma.iter().map(|s| 2.0 * s - 1.0).collect();
            Transfer {
                interp: Panels::new(&self.interpolation(&at), nf),
                integral: Panels::new(&self.integrals(&at, 1)[0], nf),
            }
        })
    }

    /// `w` of every span carried to the points of `to`: [`crate::numerics::grid::regrid`] by
    /// the matrix of [`SpanGrid::transfer`] (`p(sigma_i') = sum_c l_c(sigma_i') w_c`).
    pub fn regrid(&self, to: &SpanGrid, w: &[f64]) -> Vec<f64> {
        let interp = &self.transfer(to).interp;
        let mut out = vec![0.0; w.len() / self.n * to.n];
        for (o, v) in out.chunks_exact_mut(to.n).zip(w.chunks_exact(self.n)) {
            interp.mul([v], [o]);
        }
        out
    }

    /// The Chebyshev coefficients (in `t = 2 sigma - 1`) of the values `v[k]` at the points,
    /// into `out[k]`.
    pub fn coeffs<const K: usize>(&self, v: [&[f64]; K], out: [&mut [f64]; K]) {
        self.coeffs_panels.mul(v, out);
    }
}

/// A thread's built values by key.
type Cache<K, V> = RefCell<Vec<(K, Rc<V>)>>;

/// The value for `key` in the thread's `cache`, built by `build` the first time.
fn cached<K: PartialEq + Copy + 'static, V: 'static>(
    cache: &'static std::thread::LocalKey<Cache<K, V>>,
    key: K,
    build: impl FnOnce() -> V,
) -> Rc<V> {
    cache.with(|c| {
        if let Some((_, v)) = c.borrow().iter().find(|(k, _)| *k == key) {
            return v.clone();
        }
        let v = Rc::new(build());
        c.borrow_mut().push((key, v.clone()));
        v
    })
}

/// From one grid to another ([`SpanGrid::transfer`]): `N_to x N_from` matrices taking
/// values at the first grid's points to the values at the second's of their interpolant
/// (`interp`) and of its integral from `sigma = 0` (`integral`).
#[derive(Debug)]
pub(crate) struct Transfer {
    pub interp: Panels,
    pub integral: Panels,
}

/// A matrix stored for products with vectors: panels of 4 rows (the last one padded with zero
/// rows), each column by column (`data[4 (q cols + c) + r] = m[4 q + r][c]`), so that the four
/// entries of a column in a panel are adjacent.
#[derive(Debug)]
pub(crate) struct Panels {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Panels {
    /// The panels of the row-major `m` with `cols` columns.
    fn new(m: &[f64], cols: usize) -> Panels {
        let rows = m.len() / cols;
        let mut data = vec![0.0; rows.div_ceil(4) * 4 * cols];
        for (i, row) in m.chunks_exact(cols).enumerate() {
            for (c, v) in row.iter().enumerate() {
                data[4 * ((i / 4) * cols + c) + i % 4] = *v;
            }
        }
        Panels { rows, cols, data }
    }

    /// `out[k] = M v[k]` for `K` vectors at once (each panel column loaded once for all): each
    /// row's sum from zero in column order, four rows side by side.
    pub fn mul<const K: usize>(&self, v: [&[f64]; K], out: [&mut [f64]; K]) {
        let cols = self.cols;
        if K == 1 {
            return self.mul_cols(|| v[0][..cols].iter().map(|&x| [x; K]), out);
        }
        // the vectors column by column (up to 32 columns on the stack)
        let mut xt = [[0.0; K]; 32];
        if cols <= xt.len() {
            for (c, x) in xt[..cols].iter_mut().enumerate() {
                *x = v.map(|v| v[c]);
            }
            self.mul_cols(|| xt[..cols].iter().copied(), out);
        } else {
            self.mul_cols(|| (0..cols).map(|c| v.map(|v| v[c])), out);
        }
    }

    /// [`Panels::mul`] with the vectors' entries by column from `xs()`.
    #[inline(always)]
    fn mul_cols<const K: usize, I: Iterator<Item = [f64; K]>>(
        &self,
        xs: impl Fn() -> I,
        out: [&mut [f64]; K],
    ) {
        let mut out = out.map(|o| &mut o[..self.rows]);
        for (q, panel) in self.data.chunks_exact(4 * self.cols).enumerate() {
            let mut acc = [[0.0f64; 4]; K];
            for (m, x) in panel.as_chunks::<4>().0.iter().zip(xs()) {
                for (a, xk) in acc.iter_mut().zip(x) {
                    for (ar, mr) in a.iter_mut().zip(m) {
                        *ar += mr * xk;
                    }
                }
            }
            for (o, a) in out.iter_mut().zip(&acc) {
                match o[4 * q..].first_chunk_mut::<4>() {
                    Some(o4) => *o4 = *a,
                    None => {
                        for (ov, av) in o[4 * q..].iter_mut().zip(a) {
                            *ov = *av;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly() {
        let g = SpanGrid::build(9, 4);
        // w = sigma^3: J^j w = 3! sigma^(3+j) / (3+j)!
        let w: Vec<f64> = g.sigma.iter().map(|s| s.powi(3)).collect();
        let fact = |k: i32| (1..=k).map(f64::from).product::<f64>();
        for j in 1..=4usize {
            let s = g.int(j);
            for i in 0..g.n {
                let v: f64 = (0..g.n).map(|c| s[i * g.n + c] * w[c]).sum();
                let exact = 6.0 * g.sigma[i].powi(3 + j as i32) / fact(3 + j as i32);
                assert!((v - exact).abs() < 1e-15, "j {j} i {i}: {v} vs {exact}");
            }
        }
        // the panels' products against the plain sums (odd sizes: the padded last panel; more
        // than 32 columns: the vectors not staged on the stack)
        for (rows, cols) in [(9, 9), (7, 5), (4, 3), (5, 40)] {
            let m: Vec<f64> = (0..rows * cols).map(|i| (0.37 * i as f64).sin()).collect();
            let v: Vec<f64> = (0..cols).map(|c| 1.0 + c as f64).collect();
            let u: Vec<f64> = v.iter().map(|x| -0.5 * x).collect();
            let (mut ov, mut ou) = (vec![0.0; rows], vec![0.0; rows]);
            let panels = Panels::new(&m, cols);
            panels.mul([&v, &u], [&mut ov, &mut ou]);
            // one vector alone (not staged)
            let mut o1 = vec![0.0; rows];
            panels.mul([&v], [&mut o1]);
            assert_eq!(o1, ov);
            for (i, row) in m.chunks_exact(cols).enumerate() {
                let mut e = [0.0, 0.0];
                for (a, (x, y)) in row.iter().zip(v.iter().zip(&u)) {
                    e[0] += a * x;
                    e[1] += a * y;
                }
                assert_eq!([ov[i], ou[i]], e, "{rows} x {cols}, row {i}");
            }
        }
        let area: f64 = g.weights.iter().zip(&w).map(|(a, b)| a * b).sum();
        assert!((area - 0.25).abs() < 1e-15);
    }
}
