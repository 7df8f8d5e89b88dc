//! The discrete collocation system: scaled conditions, the unknowns' layout, residuals and
//! the Jacobian.

use crate::energy::sign;
use crate::numerics::grid::{taylor, Grid};
use crate::problem::{Condition, Resolved};
use crate::{Energy, PlaneProblem};

/// What a scaled condition constrains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Kind {
    X,
    Y,
    Fx,
    Fy,
    /// `Lambda^(k)`.
    Deriv(usize),
    /// `M / (beta / L^(2n+1))`.
    Moment,
}

/// A scalar condition `quantity(at end) = value` in scaled variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Cond {
    pub(super) at_end: bool,
    pub(super) kind: Kind,
    pub(super) value: f64,
}

impl Cond {
    /// A natural (load) condition, as opposed to a geometric one.
    pub(super) fn is_natural(&self, n: usize) -> bool {
        match self.kind {
            Kind::Fx | Kind::Fy | Kind::Moment => true,
            Kind::Deriv(k) => k > n,
            Kind::X | Kind::Y => false,
        }
    }
}

/// Index helpers for the unknown vector `[u (N), c (m), fx, fy, x0, y0]`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Layout {
    pub(super) n: usize,
    pub(super) m: usize,
}

impl Layout {
    pub(super) fn c(&self, k: usize) -> usize {
        self.n + k
    }
    pub(super) fn fx(&self) -> usize {
        self.n + self.m
    }
    pub(super) fn fy(&self) -> usize {
        self.n + self.m + 1
    }
    pub(super) fn x0(&self) -> usize {
        self.n + self.m + 2
    }
    pub(super) fn y0(&self) -> usize {
        self.n + self.m + 3
    }
    pub(super) fn len(&self) -> usize {
        self.n + self.m + 4
    }
}

/// Scaled angle derivatives of a state: `d[k][i] = Lambda^(k)(sigma_i)` for the `k` the field
/// equations need, and `Lambda^(k)`, `k < m`, at the ends.
pub(super) struct State {
    pub(super) d: Vec<Vec<f64>>,
    pub(super) start: Vec<f64>,
    pub(super) end: Vec<f64>,
}

/// The discrete system on one grid.
pub(super) struct System<'a> {
    pub(super) grid: &'a Grid,
    pub(super) energy: Energy,
    pub(super) conds: Vec<Cond>,
}

impl System<'_> {
    pub(super) fn layout(&self) -> Layout {
        Layout {
            n: self.grid.n,
            m: self.grid.m,
        }
    }

    pub(super) fn state(&self, z: &[f64]) -> State {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let u = &z[..n];
        // the field equations need Lambda (and for DES-alt Lambda', Lambda'') at the nodes
        let at_nodes = if self.energy == Energy::DesAlt { 3 } else { 1 };
        let d = (0..at_nodes)
            .map(|k| {
                (0..n)
                    .map(|i| {
                        let row = &g.ops[k][i * n..(i + 1) * n];
                        let v: f64 = row.iter().zip(u).map(|(a, b)| a * b).sum();
                        v + (k..m)
                            .map(|l| z[lay.c(l)] * taylor(g.sigma[i], l - k))
                            .sum::<f64>()
                    })
                    .collect()
            })
            .collect();
        let end = (0..m)
            .map(|k| {
                let v: f64 = g.end_ops[k].iter().zip(u).map(|(a, b)| a * b).sum();
                v + (k..m)
                    .map(|l| z[lay.c(l)] * taylor(1.0, l - k))
                    .sum::<f64>()
            })
            .collect();
        let start = (0..m).map(|k| z[lay.c(k)]).collect();
        State { d, start, end }
    }

    /// Adds `scale * dLambda^(k)(sigma_i)/dz` (node `i`, or the end for `i == None`) to `row`.
    pub(super) fn add_deriv_row(&self, row: &mut [f64], k: usize, i: Option<usize>, scale: f64) {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let (op, sigma) = match i {
            Some(i) => (&g.ops[k][i * n..(i + 1) * n], g.sigma[i]),
            None => (&g.end_ops[k][..], 1.0),
        };
        for (r, o) in row[..n].iter_mut().zip(op) {
            *r += scale * o;
        }
        for l in k..m {
            row[lay.c(l)] += scale * taylor(sigma, l - k);
        }
    }

    /// Residuals, and the Jacobian (row-major) when asked.
    pub(super) fn eval(&self, z: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        let g = self.grid;
        let (n, m) = (g.n, g.m);
        let lay = self.layout();
        let nz = lay.len();
        let st = self.state(z);
        let (fx, fy) = (z[lay.fx()], z[lay.fy()]);
        let mut r = vec![0.0; nz];
        let mut jrows = jac;
        if let Some(j) = jrows.as_deref_mut() {
            j.clear();
            j.resize(nz * nz, 0.0);
        }
        // collocation
        let order = self.energy.order();
        for i in 0..n {
            let lam = st.d[0][i];
            let (s, c) = lam.sin_cos();
            let load = fx * s - fy * c;
            let ft = fx * c + fy * s;
            let (lhs, direct, grads) = match self.energy {
                Energy::Order(_) => (
                    sign(order) * z[i],
                    sign(order),
                    [(0, -ft), (1, 0.0), (2, 0.0)],
                ),
                Energy::DesAlt => {
                    let (k1, k2) = (st.d[1][i], st.d[2][i]);
                    (
                        -z[i] + 6.0 * k1 * k1 * k2,
                        -1.0,
                        [(0, -ft), (1, 12.0 * k1 * k2), (2, 6.0 * k1 * k1)],
                    )
                }
            };
            r[i] = lhs - load;
            if let Some(j) = jrows.as_deref_mut() {
                let row = &mut j[i * nz..(i + 1) * nz];
                row[i] += direct;
                for (k, gk) in grads {
                    if gk != 0.0 {
                        self.add_deriv_row(row, k, Some(i), gk);
                    }
                }
                row[lay.fx()] = -s;
                row[lay.fy()] = c;
            }
        }
        // boundary conditions
        for (q, cond) in self.conds.iter().enumerate() {
            let ri = n + q;
            let d = if cond.at_end { &st.end } else { &st.start };
            let mut row = jrows.as_deref_mut().map(|j| &mut j[ri * nz..(ri + 1) * nz]);
            let value = match cond.kind {
                Kind::X | Kind::Y => {
                    let is_x = cond.kind == Kind::X;
                    let base = if is_x { z[lay.x0()] } else { z[lay.y0()] };
                    if let Some(row) = row.as_deref_mut() {
                        row[if is_x { lay.x0() } else { lay.y0() }] = 1.0;
                    }
                    if cond.at_end {
                        let mut acc = 0.0;
                        for i in 0..n {
                            let (s, c) = st.d[0][i].sin_cos();
                            let w = g.weights[i];
                            acc += w * if is_x { c } else { s };
                            if let Some(row) = row.as_deref_mut() {
                                self.add_deriv_row(row, 0, Some(i), w * if is_x { -s } else { c });
                            }
                        }
                        base + acc
                    } else {
                        base
                    }
                }
                Kind::Fx | Kind::Fy => {
                    let idx = if cond.kind == Kind::Fx {
                        lay.fx()
                    } else {
                        lay.fy()
                    };
                    if let Some(row) = row.as_deref_mut() {
                        row[idx] = 1.0;
                    }
                    z[idx]
                }
                Kind::Deriv(k) => {
                    if let Some(row) = row.as_deref_mut() {
                        if cond.at_end {
                            self.add_deriv_row(row, k, None, 1.0);
                        } else {
                            row[lay.c(k)] = 1.0;
                        }
                    }
                    d[k]
                }
                Kind::Moment => {
                    if let Some(row) = row {
                        for (k, gk) in moment_grad(self.energy, d) {
                            if cond.at_end {
                                self.add_deriv_row(row, k, None, gk);
                            } else {
                                row[lay.c(k)] += gk;
                            }
                        }
                    }
                    self.energy.moment(d)
                }
            };
            r[ri] = value - cond.value;
        }
        let _ = m;
        r
    }

    /// The value each condition's quantity takes at `z` (the residual plus the target).
    pub(super) fn quantities(&self, z: &[f64]) -> Vec<f64> {
        let n = self.grid.n;
        let r = self.eval(z, None);
        self.conds
            .iter()
            .enumerate()
            .map(|(q, c)| r[n + q] + c.value)
            .collect()
    }
}

/// `dM/dd_k` (scaled) as `(k, value)` pairs.
pub(super) fn moment_grad(energy: Energy, d: &[f64]) -> Vec<(usize, f64)> {
    match energy {
        Energy::Order(n) => vec![(2 * n + 1, sign(n))],
        Energy::DesAlt => vec![(3, -1.0), (1, 6.0 * d[1] * d[1])],
    }
}

/// The scaled conditions of a resolved problem.
pub(super) fn scale_conditions(problem: &PlaneProblem, resolved: &Resolved) -> Vec<Cond> {
    let l = problem.length;
    let beta = problem.stiffness;
    let n = problem.energy.order() as i32;
    let mut out = Vec::new();
    for (at_end, list) in [(false, &resolved.start), (true, &resolved.end)] {
        for c in list.iter() {
            let mut push = |kind, value| {
                out.push(Cond {
                    at_end,
                    kind,
                    value,
                })
            };
            match *c {
                Condition::Point(p) => {
                    push(Kind::X, p[0] / l);
                    push(Kind::Y, p[1] / l);
                }
                Condition::Force(f) => {
                    let s = l.powi(2 * n + 2) / beta;
                    push(Kind::Fx, f[0] * s);
                    push(Kind::Fy, f[1] * s);
                }
                Condition::Deriv(k, v) => push(Kind::Deriv(k), v * l.powi(k as i32)),
                Condition::Moment(v) => push(Kind::Moment, v * l.powi(2 * n + 1) / beta),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic Jacobian against central differences, for every energy and every kind of
    /// condition, at random states.
    #[test]
    fn jacobian_matches_finite_differences() {
        let mut seed = 7u64;
        let mut rand = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for energy in [
            Energy::Order(0),
            Energy::DES,
            Energy::Order(2),
            Energy::DesAlt,
        ] {
            let n = energy.order();
            let m = 2 * n + 2;
            let grid = Grid::get(12, m);
            let c = |at_end, kind, value| Cond {
                at_end,
                kind,
                value,
            };
            let mut conds = vec![
                c(false, Kind::X, 0.1),
                c(false, Kind::Y, -0.2),
                c(true, Kind::Fx, 0.5),
                c(true, Kind::Y, 0.3),
                c(false, Kind::Moment, 0.3),
                c(true, Kind::Moment, -0.2),
            ];
            for k in 0..2 * n {
                conds.push(c(k % 2 == 0, Kind::Deriv(k), 0.1));
            }
            assert_eq!(conds.len(), m + 4);
            let sys = System {
                grid: &grid,
                energy,
                conds,
            };
            let lay = sys.layout();
            let nz = lay.len();
            let rows = lay.n + sys.conds.len();
            let z: Vec<f64> = (0..nz).map(|_| rand()).collect();
            let mut jac = Vec::new();
            sys.eval(&z, Some(&mut jac));
            for j in 0..nz {
                let h = 1e-6;
                let mut zp = z.clone();
                let mut zm = z.clone();
                zp[j] += h;
                zm[j] -= h;
                let (rp, rm) = (sys.eval(&zp, None), sys.eval(&zm, None));
                for i in 0..rows {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let an = jac[i * nz + j];
                    assert!(
                        (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                        "{energy:?}: d r[{i}] / d z[{j}]: analytic {an}, differences {fd}"
                    );
                }
            }
        }
    }
}
