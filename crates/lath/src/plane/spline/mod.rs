//! Splines through pins: plane curves that pass through given points in order and are
//! stationary for the strain energy (plus `tension * length`) under those conditions.
//!
//! Each pin is a frictionless sliding ring: its reaction is a point force perpendicular to the
//! tangent, so between pins each span is an equilibrium with its own constant force `F_j`
//! (docs/mathematics.md §4, §6), and at a smooth pin the moment `M = (-1)^n beta kappa^(2n)` and
//! all of `lambda, ..., lambda^(2n+1)` are continuous (DES: `kappa, kappa', kappa''` continuous,
//! `kappa'''` jumps). The conserved `H = beta (kappa'^2/2 - kappa kappa'') + F.T` (DES; order
//! `n`: `beta (sum_{k=1}^{n+1} (-1)^(n+1-k) lambda^(2n+2-k) lambda^(k) - (lambda^(n+1))^2/2) + F.T`)
//! is the negative derivative of a span's minimum energy with respect to its length, so a
//! free length gives `H = tension` on every span, a given length one common unknown `H` with
//! `sum L_j = length`. Free open ends take the natural conditions `lambda^(n+1..2n+1) = 0`
//! (DES: `kappa' = kappa'' = 0`, docs/mathematics.md §5); a prescribed tangent replaces the moment
//! condition, a prescribed curvature `lambda^(2n) = 0`. A corner has the conditions of two free
//! ends.
//!
//! Numerics: each span is a Chebyshev collocation polynomial in integral form
//! (the `span` module): its unknowns are `lambda^(2n+2)` at `N` Lobatto points and the `2n + 5` span
//! parameters `(lambda^(0..2n+1)(start), F_j, L_j)`. Damped Newton on the whole spline
//! eliminates each span's collocation block first, leaving the block bidiagonal (cyclic when
//! closed) system of the span parameters, solved by a sparse LU with threshold pivoting.
//!
//! Nested grids: Newton runs on `N = 6` points a span ([`SolveParams::min_nodes`]), then on half
//! more each time but at least 12 (`N = 12, 18, 27, ...`), each grid started from the last
//! one's solution (usually one or two steps). The first grid only has to bring Newton near the
//! solution (the glyph takes as many steps there as on 8 points, each cheaper); its curve is
//! the first of the differences below, which on the estimate test's problems then gave
//! estimates 2 to 4.3 times the true error, as with 8 points. A coarse grid stops at residual
//! `1e-4` (its collocation rows are in units of `lambda^(2n+2)`, whose effect on positions is
//! about `L^(2n+3) / (2n+3)!` of it; on the problems of the estimate test the estimates are the
//! same to three digits as with `1e-5`, which took one more coarse step on the glyph with
//! corners). The distance `D_k` between the curves on grids `k - 1` and `k` (at grid `k`'s
//! points, scaled by the mean chord) is the error of grid `k - 1`. With convergence geometric
//! in `N`, the error of grid `k` is about
//! `D_k (D_k / D_(k-1))^((N_k - N_(k-1)) / (N_(k-1) - N_(k-2)))`; the estimate is three times
//! that (taken only when `D_k <= D_(k-1) / 10`, else `D_k` itself), and at least the round-off
//! of positions, `1e-15` per mean chord of length. The tests check it against the distance to a
//! solution on 40-90 points (it is 1.5 to 5 times the true error there). The solve stops on the
//! first grid whose estimate is within [`SolveParams::tolerance`], polished to the full residual
//! target; the report's `error_estimate` is that estimate and `nodes` the grid.
//!
//! The start: the circle through each pin and its neighbours gives the tangents and curvatures
//! (DES: at the smooth pins corrected by the linearised spline, a quintic a span in its chord's
//! frame with `kappa', kappa''` continuous), the arcs the lengths (a span between two free
//! sides without tension starts straight); the curvature a spline in arc length through those
//! curvatures (`kappa''` continuous at smooth pins, `kappa' = kappa'' = 0` at free sides), the
//! force with `H = 0` and, for DES, `F.N = kappa'''` at the span start, and the collocation
//! values that spline's `kappa'''` (other orders: one Picard step `w = G(lambda)`). The smooth
//! glyph takes 5 Newton steps from there, 6 with the circles' tangents and curvatures. When
//! Newton fails from there, the pins are moved in steps from the line (open) or the circle
//! (closed) through their spacing, where the start is exact, to their places (a note says so).
//! A given length is reached by continuation from the free-length spline.
//!
//! A Newton run that does not halve its residual norm in 10 steps is abandoned (the homotopy
//! and the finer grids then try). The solve refuses (no curve) when Newton fails or a span
//! turns by more than `pi` or grows longer than [`Params::max_stretch`] times its chord
//! (without tension a DES spline can drift towards ever longer loops), saying what the problem
//! lacks (`tension`, a shorter `length`).

mod curve;
mod guess;
pub(crate) mod problem;
#[cfg(test)]
mod shoot;
mod span;
mod system;

pub use crate::spline_problem::MAX_PINS;
pub use curve::SplineCurve;
pub use problem::SplineProblem;
#[cfg(feature = "bench-internals")]
#[doc(hidden)]
pub use span::SpanBench;

use crate::numerics::colloc::SpanGrid;
use crate::numerics::continuation::{self, Steps};
use crate::numerics::linear;
use crate::numerics::newton;
use crate::spline_problem::free_side;
use crate::{Energy, Error, Report, SolveParams};
use problem::PinKind;
use span::{Dims, Eval, SpanParams, SpanWork, MAX_AUG};
use system::{interior, open_end, Cond, System};

params! {
    /// Parameters of [`solve`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::plane::spline::Params;
    ///
    /// let params = Params::default().with_tolerance(1e-12).with_max_stretch(6.0);
    /// assert_eq!(params.tolerance, 1e-12);
    /// assert_eq!(params.max_stretch, 6.0);
    /// assert_eq!(params.max_nodes, 64); // the default
    /// ```
    pub struct Params {
        /// The accuracy and effort ([`SolveParams`], read and written through `Params`):
        /// - `tolerance`: target accuracy of positions relative to the mean chord (default `1e-10`):
        ///   the error estimate must be within it, and the residual of the conditions within `1e-3`
        ///   of it;
        /// - `min_nodes`: collocation points per span on the first grid (default 6; each next grid
        ///   has half more, but at least 12);
        /// - `max_nodes`: most collocation points per span (default 64);
        /// - `max_iterations`: most Newton iterations per solve (default 60).
        solve: SolveParams = SolveParams::new(1e-10, 6, 64, 60) => with_solve;
        /// Refuse a span longer than this many times its chord (default 4).
        max_stretch: f64 = 4.0 => with_max_stretch;
    }
}

solve_params!(Params);

/// A solved spline.
#[derive(Clone, Debug)]
pub struct SplineSolution {
    /// The curve.
    pub curve: SplineCurve,
    /// Arc length at each pin (closed: pin 0 at 0; the curve ends back at pin 0 at `length`).
    pub pin_s: Vec<f64>,
    /// The constant internal force of each span (span `j` from pin `j` to pin `j + 1`).
    pub forces: Vec<[f64; 2]>,
    /// The conserved `H` (common to all spans).
    pub hamiltonian: f64,
    /// Energy measure.
    pub energy_kind: Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The strain energy `beta/2 * integral(density) ds` (without the tension term).
    pub energy: f64,
    /// Total length.
    pub length: f64,
    /// Diagnostics (`nodes`: collocation points per span).
    pub report: Report,
}

/// A numerical failure with its reason, iterations and residual.
pub(crate) fn fail(reason: String, iterations: usize, residual: f64) -> Error {
    Error::Numerical {
        reason,
        iterations,
        residual,
    }
}

/// Refuses span `j` when its tangent turns by more than `pi` (`turn`, radians, either sign) or
/// it is more than `max_stretch` times its chord (`stretch`): the reason, without the
/// suggestion.
pub(crate) fn span_shape(
    j: usize,
    turn: f64,
    stretch: f64,
    max_stretch: f64,
) -> Result<(), String> {
    if turn.abs() > std::f64::consts::PI {
        return Err(format!(
            "span {j} turns by {turn:.3} rad (more than pi): the spline loops"
        ));
    }
    if stretch > max_stretch {
        return Err(format!(
            "span {j} is {stretch:.2} times its chord (more than {max_stretch}): the spline runs into long loops"
        ));
    }
    Ok(())
}

/// What to change when no loop-free spline was found, for a problem with or without a given
/// length and with `tension`.
pub(crate) fn suggest(length_given: bool, tension: f64) -> &'static str {
    if length_given {
        "a shorter `length` (or none) may give one"
    } else if tension > 0.0 {
        "more `tension` pulls the spline towards the polygon of the pins"
    } else {
        "without tension a spline can drift towards ever longer loops: add `tension` (> 0) or give `length`"
    }
}

/// The unknowns of the spline: span parameters `z` (and `H`), collocation values `w`
/// (`N` a span), and the spans evaluated at them.
#[derive(Clone, Debug)]
struct Iterate {
    z: Vec<f64>,
    w: Vec<f64>,
    evals: Vec<Eval>,
    /// The pin conditions, then the collocation residuals.
    residual: Vec<f64>,
}

impl Iterate {
    fn new(sys: &System, grid: &SpanGrid, z: Vec<f64>, w: Vec<f64>) -> Iterate {
        let mut it = Iterate {
            z,
            w,
            evals: vec![Eval::default(); sys.spans()],
            residual: Vec::new(),
        };
        it.update(sys, grid);
        it
    }

    /// Evaluates the spans and the residual at `(z, w)`.
    fn update(&mut self, sys: &System, grid: &SpanGrid) {
        let n = grid.n;
        for (j, ev) in self.evals.iter_mut().enumerate() {
            let sp = sys.span(&self.z, j);
            span::eval(
                sys.dims,
                grid,
                &sp,
                &self.w[j * n..(j + 1) * n],
                sys.pins[j],
                ev,
            );
        }
        sys.eval(&self.z, &self.evals, None, &mut self.residual);
        for ev in &self.evals {
            self.residual.extend_from_slice(&ev.res);
        }
    }
}

/// The buffers of a spline solve ([`solve_with`]): the Jacobian, its factors, the span
/// buffers, the start's fit. A caller that solves many splines passes one to each solve so
/// that their memory is allocated once (a batch: one a thread); nothing numeric is carried
/// from one solve to the next (each solve forgets the pivots its factorisations recorded
/// before, `numerics::linear::Lu`, and overwrites every buffer it reads), so a problem's result does
/// not depend on what the workspace solved before: it is the same bits as [`solve`]'s, alone,
/// anywhere in a batch, with any thread count. Within a solve the factorisations replay the
/// pivots recorded on its first Newton step (the span system's pattern does not depend on
/// the grid).
#[derive(Default)]
pub struct Workspace {
    jac: linear::Matrix,
    lu: linear::Lu,
    /// Each span's `A^(-1) [R | B]` (the `x` of a [`SpanWork`], for [`span::step_w`]); the
    /// other buffers of [`span::linearise`] are `scratch`, one for all spans (not kept per
    /// span: they were most of a solve's memory).
    spans: Vec<SpanWork>,
    scratch: SpanWork,
    ends: Vec<[f64; MAX_AUG]>,
    newton: newton::Buffers,
    dw: Vec<f64>,
    trial: Option<Iterate>,
    /// The iterate of the last solve, for its span buffers (their values are overwritten).
    spare: Option<Iterate>,
    /// The start's fit.
    fit: guess::Fit,
}

workspace!(Workspace);

impl Workspace {
    /// Forgets what the last solve left that could change the next one's numbers: the
    /// recorded pivots of the factorisations.
    fn forget(&mut self) {
        self.lu.forget();
        self.fit.forget();
    }
}

/// How a [`Driver::newton`] run ends: the residual to reach and the iterations it must at least take.
#[derive(Clone, Copy, Debug)]
struct Stop {
    target: f64,
    min_iterations: usize,
}

/// The Newton runs of one solve: parameters, buffers, the iterations over all runs and the
/// latest residual (for the report).
struct Driver<'a> {
    params: &'a Params,
    ws: &'a mut Workspace,
    iterations: usize,
    last: f64,
}

impl Driver<'_> {
    /// The iterate at `(z, w)`, in the span buffers of the last solve's when there is one.
    fn iterate(&mut self, sys: &System, grid: &SpanGrid, z: Vec<f64>, w: Vec<f64>) -> Iterate {
        match self.ws.spare.take() {
            Some(mut x) => {
                x.z = z;
                x.w = w;
                x.evals.resize_with(sys.spans(), Eval::default);
                x.update(sys, grid);
                x
            }
            None => Iterate::new(sys, grid, z, w),
        }
    }

    /// The spline of `sys` by continuation from [`guess::trivial_pins`] (the line or the
    /// circle, solved exactly by the start) to the pins, in steps that grow while Newton
    /// converges and halve when it does not (free length only).
    fn homotopy(
        &mut self,
        sys: &System,
        grid: &SpanGrid,
        kinds: &[PinKind],
        stop: Stop,
    ) -> Option<Iterate> {
        let base = guess::trivial_pins(&sys.pins, sys.closed, sys.winding);
        let at = |t: f64| -> System {
            let mut s = sys.clone();
            for (q, (b, p)) in s.pins.iter_mut().zip(base.iter().zip(&sys.pins)) {
                *q = [b[0] + t * (p[0] - b[0]), b[1] + t * (p[1] - b[1])];
            }
            s
        };
        let first = at(0.0);
        let z = guess::start(
            &first.pins,
            sys.closed,
            kinds,
            &sys.straight,
            sys.dims,
            &mut self.ws.fit,
        )
        .z;
        let mut x = Iterate::new(&first, grid, z, vec![0.0; sys.spans() * grid.n]);
        self.newton(&first, grid, &mut x, stop)?;
        continuation::run(&PIN_STEPS, 0.0, |_, next| {
            let s = at(next);
            let mut trial = x.clone();
            trial.update(&s, grid);
            let done = self.newton(&s, grid, &mut trial, stop).is_some();
            if done {
                x = trial;
            }
            done
        })
        .ok()?;
        x.update(sys, grid);
        Some(x)
    }

    /// Damped Newton from `x` until `stop` ([`newton::solve`] with [`SPLINE_NEWTON`]);
    /// returns the final residual, or `None`.
    fn newton(
        &mut self,
        sys: &System,
        grid: &SpanGrid,
        x: &mut Iterate,
        stop: Stop,
    ) -> Option<f64> {
        let ws = &mut self.ws;
        let m = sys.spans();
        ws.spans.resize_with(m, SpanWork::default);
        ws.ends.resize(m, [0.0; MAX_AUG]);
        ws.dw.resize(m * grid.n, 0.0);
        let mut trial = match ws.trial.take() {
            Some(t) if t.evals.len() == m => t,
            _ => x.clone(),
        };
        let mut problem = Spline {
            sys,
            grid,
            spans: &mut ws.spans,
            scratch: &mut ws.scratch,
            ends: &mut ws.ends,
            jac: &mut ws.jac,
            dw: &mut ws.dw,
            max_stretch: self.params.max_stretch,
        };
        let rules = newton::Params {
            max_iterations: self.params.max_iterations,
            min_iterations: stop.min_iterations,
            target: stop.target,
            step_floor: (1e3 * stop.target).max(1e-11),
            ..SPLINE_NEWTON
        };
        let report = newton::solve(
            &mut problem,
            &mut ws.lu,
            x,
            &mut trial,
            &mut ws.newton,
            &rules,
        );
        ws.trial = Some(trial);
        self.iterations += report.iterations;
        self.last = report.residual;
        report.converged().then_some(report.residual)
    }
}

/// The spline's system for [`newton::solve`]: each span's collocation block eliminated
/// ([`span::linearise`]), the step solved for the span parameters and expanded to the
/// collocation values ([`span::step_w`]).
struct Spline<'a> {
    sys: &'a System,
    grid: &'a SpanGrid,
    spans: &'a mut Vec<SpanWork>,
    /// The buffers of [`span::linearise`] but `x`, shared by the spans.
    scratch: &'a mut SpanWork,
    ends: &'a mut Vec<[f64; MAX_AUG]>,
    jac: &'a mut linear::Matrix,
    /// The step of the collocation values.
    dw: &'a mut Vec<f64>,
    max_stretch: f64,
}

impl Spline<'_> {
    fn length(&self, z: &[f64], j: usize) -> f64 {
        z[j * self.sys.dims.params() + self.sys.dims.d + 2]
    }
}

impl newton::Problem for Spline<'_> {
    type Iterate = Iterate;
    type Matrix = linear::Matrix;

    fn residual<'a>(&self, x: &'a Iterate) -> &'a [f64] {
        &x.residual
    }

    fn unknowns<'a>(&self, x: &'a Iterate) -> &'a [f64] {
        &x.z
    }

    fn linearise(&mut self, x: &Iterate, b: &mut Vec<f64>) -> Option<&linear::Matrix> {
        let (sys, grid, n) = (self.sys, self.grid, self.grid.n);
        for j in 0..sys.spans() {
            let sp = sys.span(&x.z, j);
            let w = &x.w[j * n..(j + 1) * n];
            let (ev, work, out) = (&x.evals[j], &mut *self.scratch, &mut self.ends[j]);
            // the span's own `x` into the shared buffers and back (every entry of the buffers
            // that linearise reads it writes first)
            std::mem::swap(&mut work.x, &mut self.spans[j].x);
            let ok = span::linearise(sys.dims, grid, &sp, w, ev, work, out);
            std::mem::swap(&mut work.x, &mut self.spans[j].x);
            if !ok {
                return None;
            }
        }
        sys.eval(&x.z, self.ends, Some(self.jac), b);
        for v in b.iter_mut() {
            *v = -*v;
        }
        Some(self.jac)
    }

    fn solved(&mut self, _x: &Iterate, dz: &[f64]) {
        let (p, n) = (self.sys.dims.params(), self.grid.n);
        for j in 0..self.sys.spans() {
            let dp = &dz[j * p..(j + 1) * p];
            span::step_w(p, &self.spans[j], dp, &mut self.dw[j * n..(j + 1) * n]);
        }
    }

    /// Admissible with every length positive.
    fn trial(&mut self, x: &Iterate, dz: &[f64], t: f64, out: &mut Iterate) -> bool {
        out.z.clear();
        out.z.extend(x.z.iter().zip(dz).map(|(a, b)| a + t * b));
        if !(0..self.sys.spans()).all(|j| self.length(&out.z, j) > 0.0) {
            return false;
        }
        out.w.clear();
        out.w
            .extend(x.w.iter().zip(self.dw.iter()).map(|(a, b)| a + t * b));
        out.update(self.sys, self.grid);
        true
    }

    /// A span longer than `4 max_stretch` times its chord runs away: stop early.
    fn accepted(&mut self, x: &mut Iterate) -> bool {
        let pins = &self.sys.pins;
        !(0..self.sys.spans()).any(|j| {
            let (a, b) = (pins[j], pins[(j + 1) % pins.len()]);
            self.length(&x.z, j) > 4.0 * self.max_stretch * (a[0] - b[0]).hypot(a[1] - b[1])
        })
    }
}

/// The rules of the spline solvers' Newton ([`newton::solve`]): residuals in their own units,
/// so descent is plain decrease of the residual norm, and a step of at most `1e-3` is taken
/// regardless (down to `1e-4` for admissible lengths: a span's residual can grow while the
/// spline as a whole converges); a run that does not halve its residual norm in
/// [`STALL`] steps is abandoned (the homotopy and the finer grids then try, sooner); at the
/// round-off floor (large residual scales, e.g. strong tension) a step below `1e-14` of the
/// unknowns ends the run. The target and that floor are the caller's.
pub(crate) const SPLINE_NEWTON: newton::Params = newton::Params {
    max_iterations: 60,
    min_iterations: 0,
    target: 0.0,
    full_target: f64::NEG_INFINITY,
    max_step: f64::INFINITY,
    step_tol: 1e-14,
    step_floor: f64::NEG_INFINITY,
    round_off: newton::RoundOff::Stay,
    decrease: 0.0,
    or_equal: false,
    forced: 1e-3,
    min_step: 1e-4,
    natural: false,
    stall: Some(newton::Stall {
        window: STALL,
        floor: f64::NEG_INFINITY,
        by_max: false,
        fails: true,
        after_solve: true,
    }),
};

/// The steps of the pins' homotopy: from `1/4`, growing by half, halving down to `1/64`.
const PIN_STEPS: Steps = Steps::new(0.25, 1.5, f64::INFINITY, 1.0 / 64.0);

/// The steps of the length's continuation from the free-length spline: 8 equal steps, none
/// halved (a failed step leaves the start at the free-length spline).
const LENGTH_STEPS: Steps = Steps::new(1.0 / 8.0, 1.0, 1.0 / 8.0, 1.0 / 8.0);

/// The fewest collocation points a span of a grid after the first has: the coarse first grid
/// (6 points) is followed by 12, 18, 27, ... points, as the estimate's grids were when the
/// first had 8.
const SECOND_GRID: usize = 12;

/// Newton steps over which a run must at least halve its residual norm, or stop.
const STALL: usize = 10;

/// The smallest error estimate claimed, per mean chord of the curve's length: positions are
/// known to round-off only, which accumulates along the spans.
const ROUND_OFF: f64 = 1e-15;

/// The factor on the extrapolated error of a grid (the tests compare the estimate with the
/// distance to a much finer solution: it was up to 1.2 times short without it).
const SAFETY: f64 = 3.0;

/// The coarser level's tangents `(cos, sin) lambda` at its points (span by span) and the
/// span lengths, to compare the next level's curve with: the positions from the same pins are
/// the integrals of the interpolated tangents, as the solve integrates them.
struct Level {
    grid: std::rc::Rc<SpanGrid>,
    lengths: Vec<f64>,
    cs: Vec<f64>,
    sn: Vec<f64>,
}

impl Level {
    fn new(sys: &System, grid: &std::rc::Rc<SpanGrid>, x: &Iterate) -> Level {
        Level {
            grid: grid.clone(),
            lengths: (0..sys.spans()).map(|j| sys.span(&x.z, j).l).collect(),
            cs: x
                .evals
                .iter()
                .flat_map(|ev| ev.cs.iter().copied())
                .collect(),
            sn: x
                .evals
                .iter()
                .flat_map(|ev| ev.sn.iter().copied())
                .collect(),
        }
    }

    /// The largest distance (scaled by the mean chord) between this level's curve and the one
    /// of `x` on `grid` (same pins), span by span at `grid`'s points: `L S_1 (cos, sin) lambda`
    /// there against this level's integrated tangent interpolants at the same `sigma`.
    fn distance(&self, sys: &System, grid: &SpanGrid, x: &Iterate) -> f64 {
        let (n, nc) = (grid.n, self.grid.n);
        let s1 = &grid.s1_panels;
        let integral = &self.grid.transfer(grid).integral;
        let mut worst = 0.0f64;
        let mut q = [vec![0.0; n], vec![0.0; n]];
        let mut c = [vec![0.0; n], vec![0.0; n]];
        for (j, ev) in x.evals.iter().enumerate() {
            let (l, lq) = (sys.span(&x.z, j).l, self.lengths[j]);
            let [q0, q1] = &mut q;
            let (cs, sn) = (
                &self.cs[j * nc..(j + 1) * nc],
                &self.sn[j * nc..(j + 1) * nc],
            );
            integral.mul([cs, sn], [q0, q1]);
            let [c0, c1] = &mut c;
            s1.mul([&ev.cs, &ev.sn], [c0, c1]);
            for i in 0..n {
                let (dx, dy) = (l * c[0][i] - lq * q[0][i], l * c[1][i] - lq * q[1][i]);
                worst = worst.max(dx * dx + dy * dy);
            }
        }
        worst.sqrt()
    }
}

/// Solves a spline problem ([`SplineProblem`]): the curve through the pins in order that is
/// stationary for the energy plus `tension * length`, the pins sliding (module docs).
///
/// Returns [`Error::Input`] for a bad problem and [`Error::Numerical`] (with a suggestion)
/// when no such curve was found near the natural start; never a curve that misses the pins.
///
/// DES vanishes on circles, so three pins on a circle (here of radius 2, spanning 2.3
/// radians) give its arc: curvature `1/2`, length `2 * 2.3`, energy 0.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::plane::spline::{solve, Params, SplineProblem};
/// use lath::PlaneCurve;
/// let on = |t: f64| [2.0 * t.cos(), 2.0 * t.sin()];
/// let problem = SplineProblem { pins: vec![on(-0.4), on(0.5), on(1.9)], ..Default::default() };
/// let sol = solve(&problem, &Params::default())?;
/// assert!((sol.length - 2.0 * 2.3).abs() < 1e-9);
/// assert!((sol.pin_s[1] - 2.0 * 0.9).abs() < 1e-9); // the middle pin, 0.9 rad along
/// assert!((sol.curve.eval(1.0).curvature[0] - 0.5).abs() < 1e-8);
/// assert!(sol.energy.abs() < 1e-14);
/// # Ok(())
/// # }
/// ```
pub fn solve(problem: &SplineProblem, params: &Params) -> Result<SplineSolution, Error> {
    solve_with(problem, params, &mut Workspace::new())
}

/// [`solve`] in the buffers of `ws` (allocated by the first solve, reused by the next): the
/// same result, whatever `ws` solved before ([`Workspace`]).
///
/// Collinear pins give the straight line through them (length the distance from the first
/// to the last, energy 0), to the same bits in a workspace that solved another spline first:
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::plane::spline::{solve, solve_with, Params, SplineProblem, Workspace};
/// let pins = |pins: Vec<[f64; 2]>| SplineProblem { pins, ..Default::default() };
/// let arch = pins(vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]);
/// let line = pins(vec![[0.0, 0.0], [1.0, 0.5], [3.0, 1.5]]);
/// let mut ws = Workspace::new();
/// solve_with(&arch, &Params::default(), &mut ws)?;
/// let a = solve_with(&line, &Params::default(), &mut ws)?;
/// assert!((a.length - 3.0f64.hypot(1.5)).abs() < 1e-9 && a.energy.abs() < 1e-14);
/// let b = solve(&line, &Params::default())?;
/// assert_eq!(a.length.to_bits(), b.length.to_bits());
/// assert_eq!(a.energy.to_bits(), b.energy.to_bits());
/// # Ok(())
/// # }
/// ```
#[allow(clippy::needless_range_loop)]
pub fn solve_with(
    problem: &SplineProblem,
    params: &Params,
    ws: &mut Workspace,
) -> Result<SplineSolution, Error> {
    let kinds = problem.check()?;
    crate::problem::check_tolerance(params.tolerance)?;
    if params.min_nodes < 4 || params.min_nodes > params.max_nodes {
        return Err(Error::input(
            "min_nodes",
            format!(
                "must be at least 4 and at most max_nodes ({}), got {}",
                params.max_nodes, params.min_nodes
            ),
        ));
    }
    let n = problem.energy.order();
    let dims = Dims::new(n);
    let d = dims.d;
    let np = problem.pins.len();
    let closed = problem.closed;
    let m = problem.spans();
    let beta = problem.stiffness;
    // scale: mean chord, origin: the first pin
    let origin = problem.pins[0];
    let chords: Vec<f64> = (0..m)
        .map(|j| {
            let (a, b) = (problem.pins[j], problem.pins[(j + 1) % np]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        })
        .collect();
    let ell = chords.iter().sum::<f64>() / m as f64;
    let pins: Vec<[f64; 2]> = problem
        .pins
        .iter()
        .map(|p| [(p[0] - origin[0]) / ell, (p[1] - origin[1]) / ell])
        .collect();
    let scaled_chords: Vec<f64> = chords.iter().map(|c| c / ell).collect();
    // curvatures scale by ell
    let mut kinds = kinds;
    for k in kinds.iter_mut() {
        k.curvature = k.curvature.map(|c| c * ell);
    }

    let mut length = problem.length.map(|l| l / ell);
    let h_scale = ell.powi(2 * n as i32 + 2) / beta;
    let h = if length.is_some() {
        None
    } else {
        Some(problem.tension * h_scale)
    };
    let free_side = |i: usize| {
        let held = kinds[i].angle.is_some() || kinds[i].curvature.is_some();
        free_side(kinds[i].corner, held, closed, i, np)
    };
    let straight_for = |h: Option<f64>| -> Vec<bool> {
        (0..m)
            .map(|j| n == 1 && h == Some(0.0) && free_side(j) && free_side((j + 1) % np))
            .collect()
    };
    let straight = straight_for(h);
    let mut driver = Driver {
        params,
        ws: {
            ws.forget();
            ws
        },
        iterations: 0,
        last: f64::INFINITY,
    };
    // initial guess
    let p = dims.params();
    let guess::Start {
        mut z,
        w: kappa3,
        lam_starts,
        lam_ends,
        winding,
    } = guess::start(&pins, closed, &kinds, &straight, dims, &mut driver.ws.fit);
    // conditions per pin; prescribed angles to the branch of the guess
    let tau = 2.0 * std::f64::consts::PI;
    let near = |a: f64, r: f64| a + tau * ((r - a) / tau).round();
    let conds: Vec<Vec<Cond>> = (0..np)
        .map(|i| {
            let mut k = kinds[i];
            let reference = if !closed && i + 1 == np {
                lam_ends[m - 1]
            } else {
                lam_starts[i]
            };
            k.angle = k.angle.map(|a| near(a, reference));
            if !closed && i == 0 {
                open_end(&k, n, true)
            } else if !closed && i + 1 == np {
                open_end(&k, n, false)
            } else {
                interior(&k, n)
            }
        })
        .collect();
    if let Some(l) = length {
        // stretch the guess to the given length, H starts at 0
        let tot: f64 = (0..m).map(|j| z[j * p + d + 2]).sum();
        for j in 0..m {
            z[j * p + d + 2] *= l / tot;
        }
        z.push(0.0);
        length = Some(l);
    }
    let mut sys = System {
        straight,
        dims,
        pins,
        closed,
        conds,
        winding,
        h,
        length,
    };
    let mut grid = SpanGrid::get(params.min_nodes, d);
    let zeros = |grid: &SpanGrid| vec![0.0; m * grid.n];
    // the final residual, and the looser one of a coarse grid (its error is far larger),
    // reached after at least one step on the grid
    let exact = Stop {
        target: 1e-3 * params.tolerance,
        min_iterations: 0,
    };
    let coarse = Stop {
        target: exact.target.max(1e-4),
        min_iterations: 1,
    };
    let mut w0 = None;
    let mut free_length = None;
    if let Some(target) = sys.length {
        // continuation in the length from the free-length spline, where that one exists
        let mut free = sys.clone();
        free.length = None;
        free.h = Some(0.0);
        free.straight = straight_for(free.h);
        let mut x0 = Iterate::new(&free, &grid, z[..z.len() - 1].to_vec(), zeros(&grid));
        let run = driver.newton(&free, &grid, &mut x0, exact);
        if run.is_some() {
            let l0: f64 = (0..m).map(|j| x0.z[j * p + d + 2]).sum();
            free_length = Some(l0 * ell);
            x0.z.push(0.0);
            let ok = continuation::run(&LENGTH_STEPS, 0.0, |_, t| {
                sys.length = Some(l0 + (target - l0) * t);
                x0.update(&sys, &grid);
                driver.newton(&sys, &grid, &mut x0, exact).is_some()
            });
            if ok.is_ok() {
                z = x0.z;
                w0 = Some(x0.w);
            }
            sys.length = Some(target);
        }
    }
    // nested grids: each level's solution starts the next; the differences between levels
    // estimate the error (module docs)
    let start = z.clone();
    let not_found = |iterations: usize, residual: f64| {
        match (problem.length, free_length) {
        (Some(l), Some(l0)) => fail(
            format!(
                "no spline of length {l} through the pins was found near the free-length spline (length {l0:.6}): \
                 a length closer to it may have one, or the extra length makes loops"
            ),
            iterations,
            residual,
        ),
        (Some(l), None) => fail(
            format!("no spline of length {l} through the pins was found near the natural start"),
            iterations,
            residual,
        ),
        _ => fail(
            format!(
                "no spline through the pins was found near the natural start; {}",
                suggest(problem.length.is_some(), problem.tension)
            ),
            iterations,
            residual,
        ),
    }
    };
    // the collocation values of the start: DES, the start's kappa''' (its curvature is a
    // spline through the pins); other orders, one Picard step w = G(lambda(w = 0))
    let mut x = match (w0, &kappa3) {
        (Some(w0), _) => driver.iterate(&sys, &grid, z, w0),
        (None, Some(k3)) => {
            let w0 = k3
                .iter()
                .flat_map(|c| grid.sigma.iter().map(|s| c[0] + s * (c[1] + s * c[2])))
                .collect();
            driver.iterate(&sys, &grid, z, w0)
        }
        (None, None) => {
            let mut x = driver.iterate(&sys, &grid, z, zeros(&grid));
            for (w, r) in
                x.w.iter_mut()
                    .zip(x.residual[x.residual.len() - m * grid.n..].iter())
            {
                *w -= r;
            }
            x.update(&sys, &grid);
            x
        }
    };
    let mut previous: Option<Level> = None;
    let mut last_diff: Option<(f64, usize)> = None;
    let mut tried_homotopy = false;
    let mut continued = false;
    let (residual, est) = loop {
        let outcome = driver.newton(&sys, &grid, &mut x, coarse);
        let finer = (grid.n + grid.n / 2).max(SECOND_GRID).min(params.max_nodes);
        let est = match (outcome, &previous) {
            (Some(residual), Some(prev)) => {
                let diff = prev.distance(&sys, &grid, &x);
                // geometric convergence in N: the error of this grid is the difference times
                // the last ratio of differences, to the power of the ratio of the grid steps,
                // and a safety factor
                let est = match last_diff {
                    Some((before, step)) if diff <= 0.1 * before => {
                        let power = (grid.n - prev.grid.n) as f64 / step as f64;
                        let total: f64 = (0..m).map(|j| sys.span(&x.z, j).l).sum();
                        (SAFETY * diff * (diff / before).powf(power)).max(ROUND_OFF * (1.0 + total))
                    }
                    _ => diff,
                };
                if est <= params.tolerance {
                    let polish = if residual <= exact.target {
                        Some(residual)
                    } else {
                        driver.newton(&sys, &grid, &mut x, exact)
                    };
                    match polish {
                        Some(residual) => break (residual, est),
                        None => return Err(not_found(driver.iterations, driver.last)),
                    }
                }
                last_diff = Some((diff, grid.n - prev.grid.n));
                est
            }
            (Some(_), None) => f64::INFINITY,
            (None, None) if !tried_homotopy && sys.length.is_none() => {
                // no convergence from the start: continue from the line or circle
                tried_homotopy = true;
                if let Some(h) = driver.homotopy(&sys, &grid, &kinds, coarse) {
                    x = h;
                    continued = true;
                    continue;
                }
                x = Iterate::new(&sys, &grid, start.clone(), zeros(&grid));
                continue;
            }
            (None, _) if finer > grid.n => {
                // a coarse grid that fails: start again on the next one
                previous = None;
                last_diff = None;
                grid = SpanGrid::get(finer, d);
                x = Iterate::new(&sys, &grid, start.clone(), zeros(&grid));
                continue;
            }
            (None, _) => return Err(not_found(driver.iterations, driver.last)),
        };
        if finer == grid.n {
            return Err(fail(
                format!(
                    "the spans need more than {} collocation points for tolerance {:e} (estimated error {est:.1e})",
                    params.max_nodes, params.tolerance
                ),
                driver.iterations,
                est,
            ));
        }
        previous = Some(Level::new(&sys, &grid, &x));
        let next = SpanGrid::get(finer, d);
        x.w = grid.regrid(&next, &x.w);
        grid = next;
        x.update(&sys, &grid);
    };
    let z = std::mem::take(&mut x.z);
    // refuse loops and runaway spans
    for j in 0..m {
        let sp = sys.span(&z, j);
        let turn = x.evals[j].end[2] - sp.lam[0];
        if let Err(reason) = span_shape(j, turn, sp.l / scaled_chords[j], params.max_stretch) {
            let hint = suggest(problem.length.is_some(), problem.tension);
            return Err(fail(
                format!("{reason}; {hint}"),
                driver.iterations,
                residual,
            ));
        }
    }
    let spans: Vec<SpanParams> = (0..m).map(|j| sys.span(&z, j)).collect();
    let fscale = beta / ell.powi(2 * n as i32 + 2);
    let forces = spans
        .iter()
        .map(|s| [s.f[0] * fscale, s.f[1] * fscale])
        .collect();
    let hv = match sys.h {
        Some(h) => h,
        None => z[z.len() - 1],
    } / h_scale;
    let tangents: Vec<(&[f64], &[f64])> =
        x.evals.iter().map(|ev| (&ev.cs[..], &ev.sn[..])).collect();
    let curve = SplineCurve::new(
        dims,
        &grid,
        &spans,
        &x.w,
        &tangents,
        &sys.pins[..m],
        ell,
        origin,
        beta,
        problem.energy,
    );
    driver.ws.spare = Some(x);
    let energy: f64 = curve.scaled_energy() * beta / ell.powi(2 * n as i32 + 1);
    let mut pin_s = curve.span_starts();
    let total = crate::PlaneCurve::length(&curve);
    if !closed {
        pin_s.push(total);
    }
    let mut notes = Vec::new();
    if continued {
        notes.push(format!(
            "reached by continuation from the {} through the pins' spacing",
            if closed { "circle" } else { "line" }
        ));
    }
    if sys.straight.iter().any(|&b| b) {
        notes.push(
            "spans between two free sides (corners, free ends) are straight: without tension \
             every arc through their pins has zero energy"
                .to_string(),
        );
    }
    if closed {
        notes.push(format!(
            "the tangent turns by {} x 2 pi around the curve",
            winding
        ));
    }
    let mut report = Report::converged(driver.iterations, residual, est, grid.n, notes);
    let limit = crate::verify::limit(params.tolerance);
    crate::verify::plane_pins(&problem.pins, &pin_s, &curve, limit, &mut report)?;
    Ok(SplineSolution {
        curve,
        pin_s,
        forces,
        hamiltonian: hv,
        energy_kind: problem.energy,
        stiffness: beta,
        energy,
        length: total,
        report,
    })
}

#[cfg(test)]
#[path = "../../../tests/glyph/mod.rs"]
pub(crate) mod glyph;

#[cfg(test)]
mod tests {
    use super::*;

    /// Every span of a solved spline, marched from its start by the 8th order Runge-Kutta
    /// steps of [`shoot`] (an independent discretisation), ends on the next pin.
    #[test]
    fn spans_marched_independently_end_on_the_next_pin() {
        for (corners, energy) in [
            (vec![], Energy::DES),
            (vec![0, 1, 7, 8], Energy::DES),
            (vec![], Energy::Order(2)),
        ] {
            let p = SplineProblem {
                pins: glyph::GLYPH.to_vec(),
                closed: true,
                corners,
                energy,
                ..SplineProblem::default()
            };
            let sol = solve(&p, &Params::default()).unwrap();
            let c = &sol.curve;
            let m = c.pieces.len();
            for (j, piece) in c.pieces.iter().enumerate() {
                let end = shoot::march(c.dims, &piece.params, piece.r0, 128, false);
                let next = c.pieces[(j + 1) % m].r0;
                let miss = (end[0] - next[0]).hypot(end[1] - next[1]);
                assert!(miss < 1e-10, "{energy:?} span {j}: {miss:e}");
            }
        }
    }
}
