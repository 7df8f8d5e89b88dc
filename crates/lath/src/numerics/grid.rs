//! The symbolic part of the collocation solver: Chebyshev-Lobatto nodes on `[0, 1]` and the
//! spectral integration operators, built once per `(nodes, order)` and shared.

use crate::numerics::cheb;
use faer::Mat;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// Nodes and integration operators for `N` nodes and an unknown `u = Lambda^(m)`.
///
/// `Lambda^(k)(sigma) = sum_{l=k}^{m-1} c_l sigma^(l-k)/(l-k)! + (I^(m-k) u)(sigma)` with
/// `(I f)(sigma) = integral_0^sigma f`; `ops[k]` is the `N x N` matrix (row-major) of
/// `u -> (I^(m-k) u)(sigma_i)` and `end_ops[k]` the row of `u -> (I^(m-k) u)(1)`.
#[derive(Debug)]
pub(crate) struct Grid {
    pub n: usize,
    pub m: usize,
    /// Nodes on `[0, 1]`, ascending, both ends included.
    pub sigma: Vec<f64>,
    /// Clenshaw-Curtis weights on `[0, 1]`.
    pub weights: Vec<f64>,
    pub ops: Vec<Vec<f64>>,
    pub end_ops: Vec<Vec<f64>>,
    /// Values at the nodes to Chebyshev coefficients (row-major, `N x N`).
    pub to_coeffs: Vec<f64>,
    /// A finer grid for energies and second variations.
    pub fine: Fine,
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
    fn new(n: usize, m: usize, to_coeffs: &[f64]) -> Fine {
        let p = n + m;
        let nf = 2 * n + m;
        let tf = cheb::lobatto(nf);
        let weights: Vec<f64> = cheb::clenshaw_curtis(nf).iter().map(|w| 0.5 * w).collect();
        let mut e = vec![Mat::<f64>::zeros(nf, p); m];
        for j in 0..n {
            let mut a: Vec<f64> = (0..n).map(|k| to_coeffs[k * n + j]).collect();
            for k in (0..m).rev() {
                a = cheb::integrate_sigma(&a);
                for (f, t) in tf.iter().enumerate() {
                    e[k][(f, j)] = cheb::eval(&a, *t);
                }
            }
        }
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
        let t = cheb::lobatto(n);
        let sigma: Vec<f64> = t.iter().map(|t| 0.5 * (t + 1.0)).collect();
        let weights = cheb::clenshaw_curtis(n).iter().map(|w| 0.5 * w).collect();
        let to_coeffs = cheb::values_to_coeffs(n);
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
        let fine = Fine::new(n, m, &to_coeffs);
        Grid {
            n,
            m,
            sigma,
            weights,
            ops,
            end_ops,
            to_coeffs,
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
}

/// `sigma^p / p!`.
pub(crate) fn taylor(sigma: f64, p: usize) -> f64 {
    let mut v = 1.0;
    for q in 1..=p {
        v *= sigma / q as f64;
    }
    v
}
