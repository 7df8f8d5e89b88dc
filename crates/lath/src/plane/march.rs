//! Marching the plane equilibrium equations from complete start data.
//!
//! # Equations (docs/mathematics.md §1, §4)
//!
//! With tangent angle `lambda(s)`, signed curvature `kappa = lambda'` and the constant internal
//! force `F = (Fx, Fy)`,
//!
//! ```text
//! x' = cos lambda,   y' = sin lambda,
//! M(s) = M0 + Fx (y - y0) - Fy (x - x0),
//! order n:  lambda^(2n+1) = (-1)^n M / beta         (M = (-1)^n beta kappa^(2n))
//! DES-alt:  lambda'''     = 2 lambda'^3 - M / beta   (M = beta (-kappa'' + 2 kappa^3))
//! ```
//!
//! The state is `[x, y, lambda, lambda', ..., lambda^(2n)]` (`2n + 3` values) plus the energy
//! accumulator `integral(density) ds`, density `(lambda^(n+1))^2 = (kappa^(n))^2` for order `n`
//! and `lambda''^2 + lambda'^4` for DES-alt; the energy is `beta/2` times it.
//!
//! # Scaling
//!
//! Internally the equations are nondimensional: `s = L sigma`, `r = r0 + L (X, Y)`,
//! `lambda = lambda0 + phi`, `Lambda_k = L^k lambda^(k)` (with `Lambda_0 = phi`), the moment
//! `m = M L^(2n+1) / beta = m0 + fx Y - fy X` with `m0 = M0 L^(2n+1) / beta` and
//! `f = F L^(2n+2) / beta`. Then `d Lambda_k / d sigma = Lambda_(k+1)`,
//! `d Lambda_2n / d sigma = (-1)^n m` (order `n`) or `2 Lambda_1^3 - m` (DES-alt), and the energy
//! is `beta / (2 L^(2n+1)) * integral_0^1 density(Lambda) d sigma`. The tolerance then applies to
//! positions relative to `L` and to the dimensionless angle derivatives `L^k lambda^(k)`.
//!
//! # Method
//!
//! The explicit embedded Runge-Kutta pair of Dormand and Prince of order 8 with the 5th and 3rd
//! order error estimators of Hairer's DOP853 (E. Hairer, S. P. Norsett, G. Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., Springer 1993, §II.10), 12 stages a step with the
//! last stage reused as the first of the next step. Step sizes are controlled so that the mixed
//! absolute/relative local error estimate
//!
//! ```text
//! err = h * e5 / sqrt(e5 + 0.01 e3) / sqrt(d),  e_p = sum_i (est_p,i / (tol (1 + |y_i|)))^2
//! ```
//!
//! stays below 1 (`d` the number of state components), with the usual step factor
//! `0.9 err^(-1/8)` limited to `[1/3, 6]` (the integrator is shared with the spatial marcher,
//! [`mod@crate::space::march`]). The accepted steps are stored; [`MarchCurve`]
//! evaluates between them by one Runge-Kutta step of the needed (smaller) size from the stored
//! step start, so dense output has the accuracy of the steps themselves.
//!
//! Under high tension the marched solution grows like `exp(s (P/beta)^(1/(2n+2)))`: when the
//! state overflows, the step size underflows or the step count runs out, [`march`] returns
//! [`Error::Numerical`] instead of a curve.

use crate::energy::sign;
use crate::numerics::rk::{self, all_finite};
use crate::plane::PlaneSolution;
use crate::problem::{MAX_ORDER, N_DERIV};
use crate::{Energy, Error, MarchProblem, PlaneCurve, PlaneState, Report};

/// Storage size of the nondimensional state: `X, Y, Lambda_0..=Lambda_2n`, energy.
const DIM: usize = 2 * MAX_ORDER + 4;
/// A nondimensional state; components `>= dim` of the system are unused (kept at 0).
type State = [f64; DIM];

params! {
    /// Parameters of [`march`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::plane::march::Params;
    ///
    /// let params = Params::default().with_tolerance(1e-12);
    /// assert_eq!(params.tolerance, 1e-12);
    /// ```
    pub struct Params {
        /// Target accuracy of the state relative to the length (default `1e-10`): positions relative
        /// to `L`, angle derivatives `L^k lambda^(k)` in a mixed absolute/relative sense
        /// (`tol (1 + |value|)` per step). Values below `1e-14` are raised to `1e-14`.
        tolerance: f64 = 1e-10 => with_tolerance;
    }
}

/// The nondimensional equations (see the module documentation).
#[derive(Clone, Copy, Debug)]
struct System {
    energy: Energy,
    /// The order `n`.
    n: usize,
    /// Active state components, `2n + 4`.
    dim: usize,
    /// `cos lambda0`, `sin lambda0`.
    c0: f64,
    s0: f64,
    /// `m0 = M0 L^(2n+1) / beta`.
    m0: f64,
    /// `f = F L^(2n+2) / beta`.
    f: [f64; 2],
}

impl System {
    /// The nondimensional moment `m = m0 + fx Y - fy X`.
    fn moment(&self, y: &State) -> f64 {
        self.m0 + self.f[0] * y[1] - self.f[1] * y[0]
    }

    /// `d Lambda_2n / d sigma` from the state and its moment `m`.
    fn top(&self, y: &State, m: f64) -> f64 {
        match self.energy {
            Energy::Order(n) => sign(n) * m,
            Energy::DesAlt => 2.0 * y[3].powi(3) - m,
        }
    }

    /// The right-hand side `d y / d sigma`.
    fn rhs(&self, y: &State) -> State {
        let mut dy = [0.0; DIM];
        let (sp, cp) = y[2].sin_cos();
        dy[0] = self.c0 * cp - self.s0 * sp;
        dy[1] = self.s0 * cp + self.c0 * sp;
        let top = 2 * self.n;
        // d[k] = Lambda_k for k <= 2n, d[2n + 1] its derivative.
        let mut d = [0.0; N_DERIV + 1];
        d[..=top].copy_from_slice(&y[2..=2 + top]);
        d[top + 1] = self.top(y, self.moment(y));
        dy[2..=2 + top].copy_from_slice(&d[1..=top + 1]);
        dy[3 + top] = self.energy.density(&d);
        dy
    }
}

impl rk::System<DIM> for System {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, y: &State) -> State {
        System::rhs(self, y)
    }
}

/// A marched curve: the integrator's accepted steps with dense output.
///
/// [`PlaneCurve::eval`] clamps `s` to `[0, L]` (NaN to 0), finds the stored step that starts at
/// or before `s` and takes one Runge-Kutta step of the remaining length from its start (the step
/// was accepted at a size at least that large, so the accuracy of the march holds everywhere).
/// It fills `point`, `angle`, `curvature[j] = kappa^(j)` for `j <= 2n` (the highest from the
/// moment: `(-1)^n M / beta` for order `n`, `2 kappa^3 - M / beta` for DES-alt; later entries
/// 0) and the moment `M(s) = M0 + Fx (y - y0) - Fy (x - x0)`.
#[derive(Clone, Debug)]
pub struct MarchCurve {
    length: f64,
    stiffness: f64,
    point: [f64; 2],
    angle: f64,
    force: [f64; 2],
    moment0: f64,
    sys: System,
    /// `inv_pow[k] = L^-k`.
    inv_pow: [f64; N_DERIV + 1],
    /// Nondimensional arc length `sigma` of each stored state: `0`, step ends, and `1` last.
    nodes: Vec<f64>,
    /// The nondimensional state at each node.
    states: Vec<State>,
}

impl MarchCurve {
    /// The nondimensional state at `sigma` in `[0, 1]`.
    fn state_at(&self, sigma: f64) -> State {
        rk::state_at(&self.sys, &self.nodes, &self.states, sigma)
    }
}

impl PlaneCurve for MarchCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> PlaneState {
        let l = self.length;
        let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, l) };
        let sigma = (s / l).clamp(0.0, 1.0);
        let y = self.state_at(sigma);
        let (dx, dy) = (l * y[0], l * y[1]);
        let moment = self.moment0 + self.force[0] * dy - self.force[1] * dx;
        let n = self.sys.n;
        let mut curvature = [0.0; N_DERIV];
        for (j, k) in curvature.iter_mut().enumerate().take(2 * n) {
            *k = y[3 + j] * self.inv_pow[j + 1];
        }
        let mb = moment / self.stiffness;
        curvature[2 * n] = match self.sys.energy {
            Energy::Order(n) => sign(n) * mb,
            Energy::DesAlt => 2.0 * curvature[0].powi(3) - mb,
        };
        PlaneState {
            s,
            point: [self.point[0] + dx, self.point[1] + dy],
            angle: self.angle + y[2],
            curvature,
            moment,
        }
    }
}

/// Integrates the plane equilibrium equations from complete start data.
///
/// Integrates `x' = cos lambda`, `y' = sin lambda`, `lambda^(2n+1) = (-1)^n M / beta` (order
/// `n`) or `lambda''' = 2 lambda'^3 - M / beta` (DES-alt), with
/// `M(s) = M0 + Fx (y - y0) - Fy (x - x0)`, from `s = 0` to `s = L` by an adaptive
/// Dormand-Prince 8(5,3) Runge-Kutta method (see the module documentation), together with the
/// energy `beta/2 * integral(density) ds`.
///
/// The report gives the number of accepted steps (`iterations` and `nodes`) and, as `residual`
/// and `error_estimate`, the sum of the local position error estimates relative to `L`.
///
/// R1 of docs/mathematics.md §9: with no force and no moment DES gives `kappa'' = 0`, so from
/// `kappa = 0.5`, `kappa' = 3` the march traces the Euler spiral `lambda = 0.1 + 0.5 s +
/// 1.5 s^2` to its tabulated end point, with energy `beta/2 * 3^2 * L = 4.5`.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::{Energy, MarchProblem, PlaneCurve, N_DERIV};
/// let mut curvature = [0.0; N_DERIV];
/// curvature[..2].copy_from_slice(&[0.5, 3.0]); // kappa(0), kappa'(0)
/// let problem = MarchProblem {
///     length: 1.0, stiffness: 1.0, energy: Energy::DES, point: [0.0, 0.0], angle: 0.1,
///     curvature, force: [0.0, 0.0], moment: 0.0,
/// };
/// let sol = lath::plane::march::march(&problem, &lath::plane::march::Params::default())?;
/// let end = sol.curve.eval(1.0);
/// assert!((end.point[0] - 0.5639404407930605).abs() < 1e-10);
/// assert!((end.point[1] - 0.6183675279793057).abs() < 1e-10);
/// assert!((end.angle - 2.1).abs() < 1e-10 && (end.curvature[0] - 3.5).abs() < 1e-10);
/// assert!((sol.energy - 4.5).abs() < 1e-10);
/// # Ok(())
/// # }
/// ```
///
/// # Errors
///
/// [`Error::Input`] for invalid start data or a tolerance that is not a positive number;
/// [`Error::Numerical`] when the state overflows (high tension makes the march grow like
/// `exp(s (P/beta)^(1/(2n+2)))`), the step size underflows, or the step count runs out.
pub fn march(problem: &MarchProblem, params: &Params) -> Result<PlaneSolution<MarchCurve>, Error> {
    problem.check()?;
    let tol = rk::tolerance(params.tolerance)?;

    let energy = problem.energy;
    let n = energy.order();
    let (l, beta) = (problem.length, problem.stiffness);
    // L^-k for the derivatives, and the load scale L^(2n+1) / beta
    let (inv_pow, scale) = rk::scaling(l, beta, n)?;
    let scaled = |v: f64, factor: f64| if v == 0.0 { 0.0 } else { v * factor };
    let (s0, c0) = problem.angle.sin_cos();
    let sys = System {
        energy,
        n,
        dim: 2 * n + 4,
        c0,
        s0,
        m0: scaled(problem.moment, scale),
        f: [
            scaled(problem.force[0], scale * l),
            scaled(problem.force[1], scale * l),
        ],
    };
    let mut y = [0.0; DIM];
    for j in 0..2 * n {
        // Lambda_(j+1) = L^(j+1) kappa^(j).
        y[3 + j] = scaled(problem.curvature[j], l.powi(j as i32 + 1));
    }
    if !(all_finite(&y) && sys.m0.is_finite() && sys.f.iter().all(|v| v.is_finite())) {
        return Err(Error::numerical(
            "the start data overflow when made nondimensional with the length",
            0,
            0.0,
        ));
    }

    let path = rk::integrate(&sys, y, tol, &[0, 1]).map_err(|stop| {
        let reason = stop
            .failure
            .describe(l, n, problem.energy == Energy::DesAlt);
        Error::numerical(reason, stop.accepted, stop.error_sum)
    })?;
    let rk::Path {
        nodes,
        states,
        accepted,
        error_sum,
    } = path;
    let y = states[states.len() - 1];
    let e = y[sys.dim - 1];
    let curve = MarchCurve {
        length: l,
        stiffness: beta,
        point: problem.point,
        angle: problem.angle,
        force: problem.force,
        moment0: problem.moment,
        sys,
        inv_pow,
        nodes,
        states,
    };
    Ok(PlaneSolution {
        curve,
        energy_kind: energy,
        stiffness: beta,
        force: problem.force,
        energy: 0.5 * e / scale,
        report: Report {
            converged: true,
            iterations: accepted,
            residual: error_sum,
            error_estimate: error_sum,
            nodes: accepted,
            notes: vec![],
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed steps on a nonlinear problem converge at order 8.
    #[test]
    fn eighth_order() {
        // Elastica pendulum with angle phi' = m, m' = f . (sin, -cos): dimensionless, f = (2, 1).
        let sys = System {
            energy: Energy::Order(0),
            n: 0,
            dim: 4,
            c0: 1.0,
            s0: 0.0,
            m0: 1.5,
            f: [2.0, 1.0],
        };
        let run = |steps: usize| {
            let mut y = [0.0; DIM];
            let h = 1.0 / steps as f64;
            for _ in 0..steps {
                y = rk::step(&sys, &y, &sys.rhs(&y), h).y;
            }
            y
        };
        let reference = run(400);
        let err = |steps| {
            let y = run(steps);
            (0..4)
                .map(|c| (y[c] - reference[c]).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(5), err(10));
        let rate = (e1 / e2).log2();
        assert!(rate > 7.5, "observed order {rate} ({e1:e}, {e2:e})");
    }
}
