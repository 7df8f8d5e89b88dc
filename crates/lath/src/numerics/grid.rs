//! Chebyshev-Lobatto nodes on `[0, 1]` ([`Lobatto`]: the nodes, their Clenshaw-Curtis weights,
//! the map to Chebyshev coefficients, repeated spectral integration and [`regrid`]) shared by
//! both collocation grids, and the whole-interval grid of the spectral boundary value solvers
//! ([`Grid`]: the integral-form operators, built once per `(nodes, order)` and shared). The
//! per-span grid of the spline solvers is [`crate::numerics::colloc::SpanGrid`].

use crate::numerics::cheb;
use faer::Mat;
use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Deref;
use std::rc::Rc;

/// `N` Chebyshev-Lobatto nodes `sigma_i = (1 + t_i) / 2`, `t_i = -cos(pi i / (N - 1))`, on
/// `[0, 1]`, with the Clenshaw-Curtis weights and the map from nodal values to the Chebyshev
/// coefficients `a_k` of the interpolant `p(sigma) = sum_k a_k T_k(2 sigma - 1)`.
#[derive(Debug)]
pub(crate) struct Lobatto {
    /// Number of nodes `N`.
    pub n: usize,
    /// The nodes on `[0, 1]`, ascending, both ends included.
    pub sigma: Vec<f64>,
    /// Clenshaw-Curtis weights on `[0, 1]`.
    pub weights: Vec<f64>,
    /// Values at the nodes to Chebyshev coefficients (row-major `N x N`, coefficient `k` in
    /// row `k`).
    pub to_coeffs: Vec<f64>,
}

impl Lobatto {
    /// The `n` nodes.
    pub fn new(n: usize) -> Lobatto {
        let t = cheb::lobatto(n);
        Lobatto {
            n,
            sigma: t.iter().map(|t| 0.5 * (t + 1.0)).collect(),
            weights: cheb::clenshaw_curtis(n).iter().map(|w| 0.5 * w).collect(),
            to_coeffs: cheb::values_to_coeffs(n),
        }
    }

    /// Chebyshev coefficients (in `t = 2 sigma - 1`) of the interpolant of nodal values.
    pub fn coeffs(&self, values: &[f64]) -> Vec<f64> {
        let n = self.n;
        (0..n)
            .map(|k| {
                self.to_coeffs[k * n..(k + 1) * n]
                    .iter()
                    .zip(values)
                    .map(|(a, b)| a * b)
                    .sum()
            })
            .collect()
    }

    /// The values at the nodes of the series `sum_k a_k T_k(2 sigma - 1)`.
    pub fn values(&self, a: &[f64]) -> Vec<f64> {
        self.sigma
            .iter()
            .map(|s| cheb::eval(a, 2.0 * s - 1.0))
            .collect()
    }

    /// The Lagrange basis at the points `at` (in `t = 2 sigma - 1`): `out[i N + c] = l_c(t_i)`,
    /// `l_c` the interpolant of the unit values at node `c`.
    pub fn interpolation(&self, at: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![0.0; at.len() * n];
        for c in 0..n {
            let a: Vec<f64> = (0..n).map(|k| self.to_coeffs[k * n + c]).collect();
            for (i, ti) in at.iter().enumerate() {
                out[i * n + c] = cheb::eval(&a, *ti);
            }
        }
        out
    }

    /// The repeated integrals from `sigma = 0` of the Lagrange basis: `out[j - 1][i N + c]` is
    /// `(J^j l_c)(t_i)`, `J f (sigma) = integral_0^sigma f`, for `j = 1..=d` and the points `at`
    /// (in `t = 2 sigma - 1`), `l_c` the interpolant of the unit values at node `c`.
    pub fn integrals(&self, at: &[f64], d: usize) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut out = vec![vec![0.0; at.len() * n]; d];
        for c in 0..n {
            let mut a: Vec<f64> = (0..n).map(|k| self.to_coeffs[k * n + c]).collect();
            for s in out.iter_mut() {
                // sigma-integral = half the t-integral
                a = cheb::integrate_sigma(&a);
                for (i, ti) in at.iter().enumerate() {
                    s[i * n + c] = cheb::eval(&a, *ti);
                }
            }
        }
        out
    }
}

/// The truncation error indicator of a Chebyshev series `a`: `max_{k >= from} |a_k|` (0 for
/// none).
pub(crate) fn tail(a: &[f64], from: usize) -> f64 {
    a[from.min(a.len())..]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Carries nodal values from one set of nodes to another: each block of `from.n` consecutive
/// values of `w` to the values at `to`'s nodes of its interpolant,
/// `p(sigma_i') = sum_k a_k T_k(2 sigma_i' - 1)` ([`Lobatto::values`]) with `a` the
/// coefficients of the block ([`Lobatto::coeffs`]).
pub(crate) fn regrid(from: &Lobatto, to: &Lobatto, w: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(w.len() / from.n * to.n);
    for block in w.chunks_exact(from.n) {
        out.extend(to.values(&from.coeffs(block)));
    }
    out
}

/// Nodes and integration operators for `N` nodes and an unknown `u = Lambda^(m)`.
///
/// `Lambda^(k)(sigma) = sum_{l=k}^{m-1} c_l sigma^(l-k)/(l-k)! + (I^(m-k) u)(sigma)` with
/// `(I f)(sigma) = integral_0^sigma f`; `ops[k]` is the `N x N` matrix (row-major) of
/// `u -> (I^(m-k) u)(sigma_i)` and `end_ops[k]` the row of `u -> (I^(m-k) u)(1)`.
#[derive(Debug)]
pub(crate) struct Grid {
    /// The nodes (and through them `n`, `sigma`, `weights`, `to_coeffs`).
    pub nodes: Lobatto,
    pub m: usize,
    pub ops: Vec<Vec<f64>>,
    pub end_ops: Vec<Vec<f64>>,
    /// A finer grid for energies and second variations.
    pub fine: Fine,
}

impl Deref for Grid {
    type Target = Lobatto;
    fn deref(&self) -> &Lobatto {
        &self.nodes
    }
}

/// Quadrature on `2N + m` Lobatto nodes, exact for the squared derivatives of `Lambda`, with
/// the maps from the unknowns `(u, c)` to `Lambda^(k)` there.
#[derive(Debug)]
pub(crate) struct Fine {
    /// Clenshaw-Curtis weights on `[0, 1]`.
    pub weights: Vec<f64>,
    /// `e[k]`: `(2N + m) x (N + m)`, `(u, c) -> Lambda^(k)` at the fine nodes, `k < m`.
    pub e: Vec<Mat<f64>>,
    /// `integral (eta^(n+1))^2` as a quadratic form in `(u, c)`, `n = m/2 - 1`.
    pub bend: Mat<f64>,
    /// `integral eta^2` as a quadratic form in `(u, c)`.
    pub mass: Mat<f64>,
}

impl Fine {
    fn new(nodes: &Lobatto, m: usize) -> Fine {
        let n = nodes.n;
        let p = n + m;
        let nf = 2 * n + m;
        let tf = cheb::lobatto(nf);
        let weights: Vec<f64> = cheb::clenshaw_curtis(nf).iter().map(|w| 0.5 * w).collect();
        let ints = nodes.integrals(&tf, m);
        let mut e: Vec<Mat<f64>> = (0..m)
            .map(|k| {
                Mat::<f64>::from_fn(nf, p, |f, j| {
                    if j < n {
                        ints[m - k - 1][f * n + j]
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        for (k, ek) in e.iter_mut().enumerate() {
            for (f, t) in tf.iter().enumerate() {
                let sigma = 0.5 * (t + 1.0);
                for l in k..m {
                    ek[(f, n + l)] = taylor(sigma, l - k);
                }
            }
        }
        let gram = |a: &Mat<f64>| {
            let wa = Mat::<f64>::from_fn(nf, p, |f, j| weights[f] * a[(f, j)]);
            a.transpose() * wa
        };
        let bend = gram(&e[m / 2]);
        let mass = gram(&e[0]);
        Fine {
            weights,
            e,
            bend,
            mass,
        }
    }

    /// `Lambda^(k)` at the fine nodes for the unknowns `z` (`(u, c)` first).
    pub fn values(&self, k: usize, z: &[f64]) -> Vec<f64> {
        let e = &self.e[k];
        let x = faer::ColRef::from_slice(&z[..e.ncols()]);
        let v = e * x;
        v.iter().copied().collect()
    }
}

impl Grid {
    fn new(n: usize, m: usize) -> Grid {
        let nodes = Lobatto::new(n);
        let to_coeffs = &nodes.to_coeffs;
        // T_k(t_i) = cos(k theta_i), theta_i = pi (n-1-i)/(n-1), for k < n + m.
        let len = n + m;
        let d = n - 1;
        let table: Vec<f64> = (0..n)
            .flat_map(|i| {
                (0..len).map(move |k| {
                    let r = (k * (d - i)) % (2 * d);
                    (std::f64::consts::PI * r as f64 / d as f64).cos()
                })
            })
            .collect();
        let mut ops = vec![vec![0.0; n * n]; m];
        let mut end_ops = vec![vec![0.0; n]; m];
        for j in 0..n {
            let mut a: Vec<f64> = (0..n).map(|k| to_coeffs[k * n + j]).collect();
            for k in (0..m).rev() {
                // sigma-integral = half the t-integral
                a = cheb::integrate_sigma(&a);
                for i in 0..n {
                    let row = &table[i * len..i * len + a.len()];
                    ops[k][i * n + j] = row.iter().zip(&a).map(|(x, y)| x * y).sum();
                }
                end_ops[k][j] = a.iter().sum();
            }
        }
        let fine = Fine::new(&nodes, m);
        Grid {
            nodes,
            m,
            ops,
            end_ops,
            fine,
        }
    }

    /// The shared grid for `(n, m)`, built on first use in this thread.
    pub fn get(n: usize, m: usize) -> Rc<Grid> {
        thread_local! {
            static GRIDS: RefCell<HashMap<(usize, usize), Rc<Grid>>> = RefCell::new(HashMap::new());
        }
        GRIDS.with(|g| {
            g.borrow_mut()
                .entry((n, m))
                .or_insert_with(|| Rc::new(Grid::new(n, m)))
                .clone()
        })
    }
}

/// `sigma^p / p!`.
pub(crate) fn taylor(sigma: f64, p: usize) -> f64 {
    let mut v = 1.0;
    for q in 1..=p {
        v *= sigma / q as f64;
    }
    v
}
