//! Damped Newton: the one loop every solver runs, generic over the problem ([`Problem`]) and
//! over the linear solve of a step ([`LinearSolve`]).
//!
//! A step `k` from the iterate `x` with residual `r` (weighted by the problem, `|r|_inf` the
//! residual, `|r|_2` the merit; `|z|` the unknowns' `1 + |z|_inf`):
//!
//! 1. a residual that is not finite diverges; `|r|_inf <= target` (after at least
//!    `min_iterations` steps) has converged;
//! 2. the stall rule ([`Stall`], checked here or after the step is solved): the merit (or
//!    `|r|_inf`) more than half of what it was `window` steps before, from step
//!    `max(window, 2)` on, is round-off when `|r|_inf <= floor` (converged), else the end of
//!    the run (failed) when the rule `fails`;
//! 3. out of steps (`k = max_iterations`): failed;
//! 4. the step `J dz = b` (`b = -r`, or what the problem eliminates to); a step that is not
//!    finite or larger than `max_step |z|` diverges;
//! 5. round-off ([`RoundOff`]): `|dz|_inf <= step_tol |z|` with `|r|_inf <= step_floor` ends the
//!    run, converged, at `x` or `x + dz`, or after the line search;
//! 6. the line search: `alpha = 1, 1/2, ...`, accepting the first admissible trial with a
//!    finite merit and `|r(z + alpha dz)|_2 < (1 - decrease alpha) |r|_2` (`<=` with
//!    `or_equal`), or (`natural`) Deuflhard's natural monotonicity test
//!    `|J^-1 r(z + alpha dz)|_s <= (1 - decrease alpha) |dz|_s` in unknowns scaled by
//!    `1 / (1 + |z_i|)`, or any finite trial once `alpha <= forced`. Below `min_step` the run
//!    ends: converged when `|r|_inf` is at most the problem's [`Problem::search_floor`]
//!    (round-off), else failed;
//! 7. an accepted full step (`alpha = 1`) with `|r|_inf < full_target` ends the run, converged
//!    (the next Jacobian would be wasted); the problem may reject the iterate
//!    ([`Problem::accepted`]).

use crate::numerics::dense::{DenseLu, RowMajor};
use crate::numerics::norms::{max_abs, norm};

/// The linear solve of a Newton step: one factorisation, then solves with it.
pub(crate) trait LinearSolve {
    /// The matrix the problem assembles.
    type Matrix: ?Sized;
    /// Factors `a`; `false` when it is singular to working precision (or not finite).
    fn factor(&mut self, a: &Self::Matrix) -> bool;
    /// Solves `A x = b` in place with the last factors (least squares for more rows).
    fn solve_in_place(&mut self, b: &mut [f64]);
}

/// A nonlinear system for [`solve`]: the iterate carries its residual, the problem evaluates
/// it into caller-owned buffers.
pub(crate) trait Problem {
    /// The unknowns and what their evaluation keeps (the residual at least).
    type Iterate;
    /// The Jacobian (or the matrix the step is solved with).
    type Matrix: ?Sized;
    /// The weighted residual of `x` (as last evaluated).
    fn residual<'a>(&self, x: &'a Self::Iterate) -> &'a [f64];
    /// The unknowns the step `dz` is added to.
    fn unknowns<'a>(&self, x: &'a Self::Iterate) -> &'a [f64];
    /// Brings the residual of `x` up to date at the start of a step (new row weights, say),
    /// with the Jacobian for [`Problem::linearise`] when `jacobian`; nothing by default (the
    /// accepted trial's residual stands).
    fn evaluate(&mut self, _x: &mut Self::Iterate, _jacobian: bool) {}
    /// The matrix `J` of the step at `x` and its right-hand side `b` (`J dz = b`, by default
    /// `b = -r`); `None` when there is none.
    fn linearise(&mut self, x: &Self::Iterate, b: &mut Vec<f64>) -> Option<&Self::Matrix>;
    /// Called with the step `dz` once it is solved (to expand it to eliminated unknowns).
    fn solved(&mut self, _x: &Self::Iterate, _dz: &[f64]) {}
    /// Evaluates `x + alpha dz` into `out` (the weights of the last [`Problem::evaluate`]);
    /// `false` when it is not admissible (outside the problem's domain).
    fn trial(&mut self, x: &Self::Iterate, dz: &[f64], alpha: f64, out: &mut Self::Iterate)
        -> bool;
    /// Called on each accepted iterate; `false` ends the run (a runaway iterate).
    fn accepted(&mut self, _x: &mut Self::Iterate) -> bool {
        true
    }
    /// The residual below which a line search that finds no descent counts as converged (the
    /// round-off of the residual at `x`; none by default).
    fn search_floor(&self, _x: &Self::Iterate) -> f64 {
        f64::NEG_INFINITY
    }
}

/// The stall rule: the merit `|r|_2` (`|r|_inf` with `by_max`) more than half of what it was
/// `window` steps before (checked from step `max(window, 2)` on) is round-off (converged) when
/// the residual is at most `floor`, else, when `fails`, the end of the run (stalled).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stall {
    /// Steps to compare over (at most [`MAX_WINDOW`]).
    pub window: usize,
    /// The residual below which a stall is convergence.
    pub floor: f64,
    /// Compare `|r|_inf` rather than `|r|_2`.
    pub by_max: bool,
    /// A stall above the floor ends the run (else the run goes on).
    pub fails: bool,
    /// Checked once the step is solved (and counted), not at the start of the step.
    pub after_solve: bool,
}

/// The longest [`Stall::window`].
pub(crate) const MAX_WINDOW: usize = 16;

/// Where the round-off test of a step is made and what it keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RoundOff {
    /// Before the line search, ending at `x + dz` (the residual evaluated there).
    Step,
    /// Before the line search, ending at `x` (the step is below its digits).
    Stay,
    /// After the line search, ending at the accepted trial (the residual evaluated there).
    Late,
}

/// The rules of a [`solve`] (module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Params {
    /// Most steps.
    pub max_iterations: usize,
    /// Steps to take before the target and the round-off test count.
    pub min_iterations: usize,
    /// The residual to reach at the start of a step, `|r|_inf <= target`.
    pub target: f64,
    /// The residual that ends the run after a full step, `|r|_inf < full_target`.
    pub full_target: f64,
    /// A step larger than `max_step (1 + |z|_inf)` diverges.
    pub max_step: f64,
    /// Round-off: a step of at most `step_tol (1 + |z|_inf)` ...
    pub step_tol: f64,
    /// ... with the residual at most `step_floor` is the last ...
    pub step_floor: f64,
    /// ... tested and kept as this says.
    pub round_off: RoundOff,
    /// The sufficient decrease `c` of the merit: `|r_trial|_2 < (1 - c alpha) |r|_2`.
    pub decrease: f64,
    /// Accept a trial of merit equal to the bound too (`<=`).
    pub or_equal: bool,
    /// Any finite, admissible trial is accepted once `alpha <= forced`.
    pub forced: f64,
    /// The smallest `alpha` tried.
    pub min_step: f64,
    /// Also accept by the natural monotonicity test (needs `b = -r`).
    pub natural: bool,
    /// The stall rule, if any.
    pub stall: Option<Stall>,
}

/// Why a [`solve`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// The residual reached the target.
    Converged,
    /// At the round-off floor: a step below the unknowns' last digits, a stall or a line
    /// search without descent at a residual within the floor.
    RoundOff,
    /// Out of steps.
    MaxIterations,
    /// The merit did not halve over the stall window.
    Stalled,
    /// No admissible descent down to the smallest step.
    LineSearch,
    /// A residual or step that is not finite, or a step far larger than the unknowns.
    Diverged,
    /// No Jacobian, or a singular one.
    Singular,
    /// The problem rejected an accepted iterate.
    Rejected,
}

/// The outcome of a [`solve`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Report {
    /// Steps taken (Jacobians factored).
    pub iterations: usize,
    /// `|r|_inf` at the final iterate (infinite when not finite).
    pub residual: f64,
    /// Why the run ended.
    pub stop: Stop,
}

impl Report {
    /// Whether the run converged ([`Stop::Converged`] or [`Stop::RoundOff`]).
    pub fn converged(&self) -> bool {
        matches!(self.stop, Stop::Converged | Stop::RoundOff)
    }
}

/// The buffers of a [`solve`]: the step, the natural test's simplified correction and scale.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    step: Vec<f64>,
    bar: Vec<f64>,
    /// `1 / (1 + |z_i|)` of the natural test.
    scale: Vec<f64>,
}

/// `|v|_s`: the Euclidean norm of `v_i s_i`, `s_i = 1 / (1 + |z_i|)`.
fn level(v: &[f64], s: &[f64]) -> f64 {
    v.iter()
        .zip(s)
        .map(|(v, s)| {
            let d = v * s;
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

/// Damped Newton on `problem` from `x` (the result left in `x`), the steps solved by `lin`;
/// `trial` is the buffer of the line search (any iterate of the problem). The rules are the
/// module docs'.
pub(crate) fn solve<P, L>(
    problem: &mut P,
    lin: &mut L,
    x: &mut P::Iterate,
    trial: &mut P::Iterate,
    buf: &mut Buffers,
    params: &Params,
) -> Report
where
    P: Problem,
    L: LinearSolve<Matrix = P::Matrix>,
{
    let mut iterations = 0;
    let mut history = [f64::INFINITY; MAX_WINDOW];
    let end = |iterations, residual, stop| Report {
        iterations,
        residual,
        stop,
    };
    // the stall rule at step `k`: `Some(stop)` ends the run
    let mut stall = |k: usize, rn: f64, rmax: f64| -> Option<Stop> {
        let st = params.stall?;
        let slot = k % st.window;
        let now = if st.by_max { rmax } else { rn };
        let stalled = k >= st.window.max(2) && now > 0.5 * history[slot];
        history[slot] = now;
        if stalled && rmax <= st.floor {
            Some(Stop::RoundOff)
        } else if stalled && st.fails {
            Some(Stop::Stalled)
        } else {
            None
        }
    };
    for k in 0.. {
        problem.evaluate(x, true);
        let r = problem.residual(x);
        let (rmax, rn) = (max_abs(r), norm(r));
        if !rn.is_finite() {
            return end(iterations, f64::INFINITY, Stop::Diverged);
        }
        if k >= params.min_iterations && rmax <= params.target {
            return end(iterations, rmax, Stop::Converged);
        }
        let late_stall = params.stall.is_some_and(|st| st.after_solve);
        if !late_stall {
            if let Some(stop) = stall(k, rn, rmax) {
                return end(iterations, rmax, stop);
            }
        }
        if k >= params.max_iterations {
            return end(iterations, rmax, Stop::MaxIterations);
        }
        iterations += 1;
        let Some(jac) = problem.linearise(x, &mut buf.step) else {
            return end(iterations, rmax, Stop::Singular);
        };
        if !lin.factor(jac) {
            return end(iterations, rmax, Stop::Singular);
        }
        lin.solve_in_place(&mut buf.step);
        let dz = &buf.step[..];
        problem.solved(x, dz);
        let z = problem.unknowns(x);
        let (znorm, step) = (1.0 + max_abs(z), max_abs(dz));
        if dz.iter().any(|v| !v.is_finite()) || step > params.max_step * znorm {
            return end(iterations, rmax, Stop::Diverged);
        }
        let round_off = k >= params.min_iterations
            && step <= params.step_tol * znorm
            && rmax <= params.step_floor;
        match params.round_off {
            RoundOff::Step if round_off => {
                if problem.trial(x, dz, 1.0, trial) {
                    std::mem::swap(x, trial);
                }
                problem.evaluate(x, false);
                return end(iterations, max_abs(problem.residual(x)), Stop::RoundOff);
            }
            RoundOff::Stay if round_off => return end(iterations, rmax, Stop::RoundOff),
            _ => {}
        }
        if late_stall {
            if let Some(stop) = stall(k, rn, rmax) {
                return end(iterations, rmax, stop);
            }
        }
        let dn = if params.natural {
            buf.scale.clear();
            buf.scale.extend(z.iter().map(|z| 1.0 / (1.0 + z.abs())));
            level(dz, &buf.scale)
        } else {
            0.0
        };
        let mut alpha = 1.0;
        loop {
            if problem.trial(x, dz, alpha, trial) {
                let rt = problem.residual(trial);
                let tn = norm(rt);
                let bound = 1.0 - params.decrease * alpha;
                let natural = params.natural && tn.is_finite() && {
                    buf.bar.clear();
                    buf.bar.extend(rt.iter().map(|v| -v));
                    lin.solve_in_place(&mut buf.bar);
                    level(&buf.bar, &buf.scale) <= bound * dn
                };
                let descent = if params.or_equal {
                    tn <= bound * rn
                } else {
                    tn < bound * rn
                };
                if tn.is_finite() && (descent || natural || alpha <= params.forced) {
                    break;
                }
            }
            alpha *= 0.5;
            if alpha < params.min_step {
                let stop = if rmax <= problem.search_floor(x) {
                    Stop::RoundOff
                } else {
                    Stop::LineSearch
                };
                return end(iterations, rmax, stop);
            }
        }
        std::mem::swap(x, trial);
        let rt = max_abs(problem.residual(x));
        if alpha == 1.0 && rt < params.full_target {
            return end(iterations, rt, Stop::Converged);
        }
        if params.round_off == RoundOff::Late && round_off {
            problem.evaluate(x, false);
            return end(iterations, max_abs(problem.residual(x)), Stop::RoundOff);
        }
        if !problem.accepted(x) {
            return end(iterations, rmax, Stop::Rejected);
        }
    }
    unreachable!("the loop returns")
}

/// A dense system `r(z) = 0` with row weights `w` (the residual the loop sees is `w_i r_i`,
/// the Jacobian `w_i J_ij`; `r_i / w_i` and `J_ij / w_i` with [`DenseSystem::DIVIDE`]),
/// solved by [`solve_dense`].
pub(crate) trait DenseSystem {
    /// The weights are row scales to divide by.
    const DIVIDE: bool = false;
    /// The residual at `z`, and the row-major Jacobian into `jac` when given.
    fn eval(&self, z: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64>;
    /// The row weights at `z` into `w`: `jac` is the unweighted Jacobian there when the step is
    /// to be computed, `None` for a residual only.
    fn weights(&self, z: &[f64], jac: Option<&RowMajor>, w: &mut Vec<f64>);
    /// [`Problem::search_floor`] at `z`.
    fn search_floor(&self, _z: &[f64]) -> f64 {
        f64::NEG_INFINITY
    }
}

/// An iterate of a [`DenseSystem`]: the unknowns and the weighted residual.
#[derive(Clone, Debug, Default)]
pub(crate) struct Point {
    pub z: Vec<f64>,
    pub r: Vec<f64>,
}

/// The [`Problem`] of a [`DenseSystem`]: the weights of the last evaluation and the Jacobian.
struct Weighted<'a, S> {
    sys: &'a S,
    w: Vec<f64>,
    jac: RowMajor,
}

impl<S: DenseSystem> Weighted<'_, S> {
    fn weigh(&self, r: &mut [f64]) {
        for (v, w) in r.iter_mut().zip(&self.w) {
            if S::DIVIDE {
                *v /= w;
            } else {
                *v *= w;
            }
        }
    }
}

impl<S: DenseSystem> Problem for Weighted<'_, S> {
    type Iterate = Point;
    type Matrix = RowMajor;

    fn residual<'a>(&self, x: &'a Point) -> &'a [f64] {
        &x.r
    }

    fn unknowns<'a>(&self, x: &'a Point) -> &'a [f64] {
        &x.z
    }

    fn evaluate(&mut self, x: &mut Point, jacobian: bool) {
        if jacobian {
            x.r = self.sys.eval(&x.z, Some(&mut self.jac.data));
            (self.jac.rows, self.jac.cols) = (x.r.len(), x.z.len());
            self.sys.weights(&x.z, Some(&self.jac), &mut self.w);
            self.jac.scale_rows(&self.w, S::DIVIDE);
        } else {
            x.r = self.sys.eval(&x.z, None);
            self.sys.weights(&x.z, None, &mut self.w);
        }
        self.weigh(&mut x.r);
    }

    fn linearise(&mut self, x: &Point, b: &mut Vec<f64>) -> Option<&RowMajor> {
        b.clear();
        b.extend(x.r.iter().map(|v| -v));
        Some(&self.jac)
    }

    fn trial(&mut self, x: &Point, dz: &[f64], alpha: f64, out: &mut Point) -> bool {
        out.z.clear();
        out.z.extend(x.z.iter().zip(dz).map(|(a, b)| a + alpha * b));
        out.r = self.sys.eval(&out.z, None);
        self.weigh(&mut out.r);
        true
    }

    fn search_floor(&self, x: &Point) -> f64 {
        self.sys.search_floor(&x.z)
    }
}

/// `max_i |w_i r_i(z)|` of a [`DenseSystem`] (the weights without the Jacobian).
pub(crate) fn weighted_residual<S: DenseSystem>(sys: &S, z: &[f64]) -> f64 {
    let mut w = Vec::new();
    sys.weights(z, None, &mut w);
    sys.eval(z, None).iter().zip(&w).fold(0.0f64, |m, (v, w)| {
        m.max(if S::DIVIDE { v / w } else { v * w }.abs())
    })
}

/// A converged [`solve_dense`]: the unknowns, the steps taken and the final residual.
#[derive(Clone, Debug)]
pub(crate) struct Solved {
    pub z: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

/// Damped Newton on a [`DenseSystem`] from `z`, the steps by `lin` ([`solve`]);
/// `Err((iterations, residual))` when it does not converge.
pub(crate) fn solve_dense<S: DenseSystem>(
    sys: &S,
    z: Vec<f64>,
    lin: &mut DenseLu,
    params: &Params,
) -> Result<Solved, (usize, f64)> {
    let mut problem = Weighted {
        sys,
        w: Vec::new(),
        jac: RowMajor::default(),
    };
    let mut x = Point { z, r: Vec::new() };
    let mut trial = Point::default();
    let report = solve(
        &mut problem,
        lin,
        &mut x,
        &mut trial,
        &mut Buffers::default(),
        params,
    );
    if report.converged() {
        Ok(Solved {
            z: x.z,
            iterations: report.iterations,
            residual: report.residual,
        })
    } else {
        Err((report.iterations, report.residual))
    }
}

/// The rules of the spectral collocation solvers (plane and spatial boundary value problems):
/// residuals relative to the size of their terms, so a full step to below `1e-13` is
/// round-off; a step below `1e-12` of the unknowns at a residual below `1e-9` is round-off too
/// (taken); a step above `1e8` of the unknowns diverges; descent by the sufficient decrease
/// `c = 1/4` (or equal), down to steps of `1/512`.
pub(crate) const SPECTRAL: Params = Params {
    max_iterations: 60,
    min_iterations: 0,
    target: f64::NEG_INFINITY,
    full_target: 1e-13,
    max_step: 1e8,
    step_tol: 1e-12,
    step_floor: 1e-9,
    round_off: RoundOff::Step,
    decrease: 0.25,
    or_equal: true,
    forced: 0.0,
    min_step: 1.0 / 512.0,
    natural: false,
    stall: None,
};
