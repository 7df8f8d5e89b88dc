//! Damped Newton (Gauss-Newton where the midpoint gauge adds a row) with row weighting.

use super::system::System;
use crate::numerics::norms::{max_abs, norm};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::linalg::solvers::SolveLstsq;
use faer::{Conj, Mat, Par};
use std::cell::RefCell;

/// Buffers of the linear algebra kept between Newton steps and solves (one per thread): the
/// row-major Jacobian, the dense matrix factored in place, the permutation and faer's scratch.
/// Allocating these (`6N + 4n + 12` squared doubles) for every step cost more than the LU.
struct Work {
    jac: Vec<f64>,
    a: Mat<f64>,
    b: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: Option<(usize, MemBuffer)>,
}

thread_local! {
    static WORK: RefCell<Work> = const {
        RefCell::new(Work {
            jac: Vec::new(),
            a: Mat::new(),
            b: Mat::new(),
            perm: Vec::new(),
            perm_inv: Vec::new(),
            mem: None,
        })
    };
}

impl Work {
    /// Solves `A x = b` for the weighted Jacobian `A = diag(w) J` (`nr x nz`) held in `jac`
    /// and `b = -r`: LU with partial pivoting in place when square, least squares otherwise.
    fn step(&mut self, nr: usize, nz: usize, w: &[f64], r: &[f64]) -> Vec<f64> {
        let jac = &self.jac;
        if nr != nz {
            let a = Mat::<f64>::from_fn(nr, nz, |i, j| jac[i * nz + j] * w[i]);
            let b = Mat::<f64>::from_fn(nr, 1, |i, _| -r[i]);
            let dx = a.qr().solve_lstsq(&b);
            return (0..nz).map(|i| dx[(i, 0)]).collect();
        }
        let n = nz;
        self.a.resize_with(n, n, |_, _| 0.0);
        self.b.resize_with(n, 1, |_, _| 0.0);
        for j in 0..n {
            let col = self.a.col_as_slice_mut(j);
            for (i, (a, wi)) in col.iter_mut().zip(w).enumerate() {
                *a = jac[i * n + j] * wi;
            }
        }
        for (b, ri) in self.b.col_as_slice_mut(0).iter_mut().zip(r) {
            *b = -ri;
        }
        self.perm.resize(n, 0);
        self.perm_inv.resize(n, 0);
        if self.mem.as_ref().is_none_or(|(m, _)| *m != n) {
            let req = StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default()),
                solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
            ]);
            self.mem = Some((n, MemBuffer::new(req)));
        }
        let stack = MemStack::new(&mut self.mem.as_mut().expect("allocated above").1);
        let (_, perm) = factor::lu_in_place(
            self.a.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        solve::solve_in_place_with_conj(
            self.a.as_ref(),
            self.a.as_ref(),
            perm,
            Conj::No,
            self.b.as_mut(),
            Par::Seq,
            stack,
        );
        (0..n).map(|i| self.b[(i, 0)]).collect()
    }
}

/// Outcome of one Newton solve.
pub(super) struct Newton {
    pub z: Vec<f64>,
    pub iterations: usize,
    /// The largest weighted residual at `z`.
    #[allow(dead_code)]
    pub residual: f64,
}

/// The largest weighted residual ([`System::row_scales`]).
pub(super) fn scaled_residual(sys: &System, z: &[f64]) -> f64 {
    let w = sys.row_scales(z);
    sys.eval(z, None)
        .iter()
        .zip(&w)
        .fold(0.0f64, |m, (v, w)| m.max((v * w).abs()))
}

/// Damped Newton from `z` with backtracking on the weighted residual norm; converged on a
/// step at round-off size with the residual below `1e-9`, or a full step to a residual below
/// `1e-13`. `Err((iterations, residual))` when it stalls or diverges.
pub(super) fn newton(sys: &System, z: Vec<f64>, max_iter: usize) -> Result<Newton, (usize, f64)> {
    WORK.with_borrow_mut(|work| newton_in(sys, z, max_iter, work))
}

fn newton_in(
    sys: &System,
    mut z: Vec<f64>,
    max_iter: usize,
    work: &mut Work,
) -> Result<Newton, (usize, f64)> {
    let nz = sys.len();
    let nr = sys.rows();
    let mut iterations = 0;
    let scaled = |mut r: Vec<f64>, w: &[f64]| {
        for (v, w) in r.iter_mut().zip(w) {
            *v *= w;
        }
        r
    };
    loop {
        let w = sys.row_scales(&z);
        let r = scaled(sys.eval(&z, Some(&mut work.jac)), &w);
        let rn = norm(&r);
        let rmax = max_abs(&r);
        if !rn.is_finite() {
            return Err((iterations, f64::INFINITY));
        }
        if iterations >= max_iter {
            return Err((iterations, rmax));
        }
        iterations += 1;
        let dz = work.step(nr, nz, &w, &r);
        let znorm = 1.0 + max_abs(&z);
        if dz.iter().any(|v| !v.is_finite()) || max_abs(&dz) > 1e8 * znorm {
            return Err((iterations, rmax));
        }
        if max_abs(&dz) <= 1e-12 * znorm && rmax < 1e-9 {
            for (zi, d) in z.iter_mut().zip(&dz) {
                *zi += d;
            }
            let residual = scaled_residual(sys, &z);
            return Ok(Newton {
                z,
                iterations,
                residual,
            });
        }
        let mut alpha = 1.0;
        loop {
            let zt: Vec<f64> = z.iter().zip(&dz).map(|(a, b)| a + alpha * b).collect();
            let rv = scaled(sys.eval(&zt, None), &w);
            let rt = norm(&rv);
            if rt.is_finite() && rt <= (1.0 - 0.25 * alpha) * rn {
                z = zt;
                let rm = max_abs(&rv);
                if alpha == 1.0 && rm < 1e-13 {
                    return Ok(Newton {
                        z,
                        iterations,
                        residual: rm,
                    });
                }
                break;
            }
            alpha *= 0.5;
            if alpha < 1.0 / 512.0 {
                let floor = 1e-10 + 1e-15 * max_abs(&z);
                return if rmax < floor {
                    Ok(Newton {
                        z,
                        iterations,
                        residual: rmax,
                    })
                } else {
                    Err((iterations, rmax))
                };
            }
        }
    }
}
