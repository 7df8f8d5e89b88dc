//! Marching the spatial equilibrium equations from complete start data.
//!
//! # Equations (docs/mathematics.md §1-§4)
//!
//! In the natural (Bishop) frame `T, M1, M2` (`T x M1 = M2`) with natural curvature
//! `k = (k1, k2)`, `K_j = k1^(j) M1 + k2^(j) M2` and the constant internal force `F`:
//!
//! ```text
//! r' = T,   T' = k1 M1 + k2 M2,   M1' = -k1 T,   M2' = -k2 T,
//! M(s) = M(0) - (r(s) - r(0)) x F,
//! order n:  M.M2 = (-1)^n beta k1^(2n),   M.M1 = -(-1)^n beta k2^(2n)
//!           (M_perp = (-1)^n beta T x K_2n; n = 0 the elastica M.M2 = beta k1, M.M1 = -beta k2;
//!            n = 1 DES: beta k1'' = -M.M2, beta k2'' = M.M1),
//! DES-alt:  beta k1'' = -M.M2 + 2 beta |k|^2 k1,   beta k2'' = M.M1 + 2 beta |k|^2 k2
//!           (M_perp = beta T x (2 |k|^2 K - K_2)).
//! ```
//!
//! The perpendicular moment is `T x E(k)` with `E` the Euler-Lagrange operator of the density
//! in `k` (`E = (-1)^n beta k^(2n)` for `beta/2 |k^(n)|^2`, `E = beta (2 |k|^2 k - k'')` for
//! DES-alt's `beta/2 (|k'|^2 + |k|^4)`, `T''.T'' = |k'|^2 + |k|^4` because
//! `T'' = K_1 - |k|^2 T`). With `k2 = 0`, `M2 = z` they are the plane equations with the plane
//! moment `M.z` (`beta kappa`, `-beta kappa''`, `-beta kappa'' + 2 beta kappa^3`).
//!
//! Conserved along every solution (derived; [`invariants`] evaluates them):
//!
//! ```text
//! C = M.T + (-1)^n beta W_n,   W_n = sum_{j=0}^{2n-1} (-1)^j k1^(j) k2^(2n-1-j)
//!     (elastica C = M.T; DES and DES-alt C = M.T - beta (k1 k2' - k2 k1'));
//! H = beta sum_{j=0}^{n} (-1)^(n-j) k^(j).k^(2n-j) - beta/2 |k^(n)|^2 + F.T
//!     (elastica beta |k|^2 / 2 + F.T; DES beta (|k'|^2 / 2 - k.k'') + F.T);
//! DES-alt: H = beta (|k'|^2 / 2 - k.k'' + 3/2 |k|^4) + F.T.
//! ```
//!
//! `C` is the torque `mu` of the curve (docs/mathematics.md §4): `(M.T)' = M.K` because
//! `M' = -T x F`, and `M.K = (-1)^(n+1) beta (k1 k2^(2n) - k2 k1^(2n)) = (-1)^(n+1) beta W_n'`.
//!
//! # State and scaling
//!
//! Nondimensional as in the plane marcher ([`mod@crate::plane::march`]): `s = L sigma`,
//! `r = r(0) + L X`, `Kappa_j = L^(j+1) k^(j)`, the moment `m = M L^(2n+1) / beta = m0 - X x f`
//! with `f = F L^(2n+2) / beta`. The state is `X, T, M1, M2` (12 values), `Kappa_j` for
//! `j < 2n` (`4n` values; `Kappa_2n` comes from `m`), and the energy accumulator
//! `integral(density) dsigma` (`|Kappa_n|^2`, DES-alt `|Kappa_1|^2 + |Kappa_0|^4`): `13 + 4n`
//! components. The frame vectors are integrated as they are, never re-orthonormalised inside a
//! step; their drift from orthonormality is measured at every stored state, added to the error
//! estimate, and removed only in the output ([`SpaceMarchCurve`] evaluates by Gram-Schmidt of
//! the integrated `T, M1`).
//!
//! # Method
//!
//! The adaptive Dormand-Prince 8(5,3) integrator shared with the plane marcher, with the
//! same tolerance semantics ([`Params`]) and dense output by re-stepping from the stored step
//! starts.

use super::{DVec3, SpaceCurve, SpaceSolution, SpaceState};
use crate::energy::sign;
use crate::numerics::rk;
use crate::plane::march::Params;
use crate::problem::{check_finite, check_positive};
use crate::problem::{curvature_key, MAX_ORDER, N_DERIV};
use crate::{Energy, Error, Report};

/// Storage size of the nondimensional state: `X, T, M1, M2`, `Kappa_0..Kappa_(2n-1)`, energy.
const DIM: usize = 13 + 4 * MAX_ORDER;
/// A nondimensional state; components `>= dim` are unused (kept at 0).
type State = [f64; DIM];
/// First component of `Kappa_0`.
const KAPPA: usize = 12;
/// Relative size of the tangential part allowed in a curvature vector.
const PERPENDICULAR_TOLERANCE: f64 = 1e-9;
/// Relative tolerance of the torque consistency check.
const TORQUE_TOLERANCE: f64 = 1e-9;

/// Complete start data for integrating the spatial equilibrium equations from `s = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpaceMarchProblem {
    /// Arc length `L > 0`.
    pub length: f64,
    /// Bending stiffness `beta > 0`.
    pub stiffness: f64,
    /// Energy measure: `Order(n)` for `n <= MAX_ORDER` or `DesAlt`.
    pub energy: Energy,
    /// Start point `r(0)`.
    pub point: DVec3,
    /// Start tangent `T(0)` (normalised; must not be zero).
    pub tangent: DVec3,
    /// The natural frame vector `M1(0)`, projected onto the plane normal to the tangent and
    /// normalised; `None` takes a perpendicular of the tangent.
    pub frame: Option<DVec3>,
    /// `curvature[j] = d^j K_nat / ds^j (0) = k1^(j) M1 + k2^(j) M2` for `j < 2n` (order `n`;
    /// DES-alt `n = 1`), perpendicular to the tangent; later entries are ignored.
    pub curvature: [DVec3; N_DERIV],
    /// The constant internal force `F`.
    pub force: DVec3,
    /// The internal moment at the start, `M(0)` (sign convention: docs/mathematics.md §1).
    pub moment: DVec3,
    /// The torque `mu` (the conserved `C` of the module documentation); if given it must agree
    /// with `moment` and `curvature` to `1e-9` relative. `None` takes it from them.
    pub torque: Option<f64>,
}

impl Default for SpaceMarchProblem {
    /// A unit DES problem along `+x` from the origin with no curvature and no load.
    fn default() -> Self {
        SpaceMarchProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            point: DVec3::ZERO,
            tangent: DVec3::X,
            frame: None,
            curvature: [DVec3::ZERO; N_DERIV],
            force: DVec3::ZERO,
            moment: DVec3::ZERO,
            torque: None,
        }
    }
}

fn check_vector(key: &str, v: DVec3) -> Result<(), Error> {
    for (c, x) in ["x", "y", "z"].iter().zip(v.to_array()) {
        check_finite(format_args!("{key}.{c}"), x)?;
    }
    Ok(())
}

/// The order `n` of an energy (DES-alt: 1).
fn order(energy: Energy) -> usize {
    energy.order()
}

/// `W_n = sum_{j=0}^{2n-1} (-1)^j k1^(j) k2^(2n-1-j)` and a size scale for its rounding,
/// `sum_j |k^(j)| |k^(2n-1-j)|`.
fn wronskian(n: usize, k: &[[f64; 2]]) -> (f64, f64) {
    let mut w = 0.0;
    let mut size = 0.0;
    for j in 0..2 * n {
        let (a, b) = (k[j], k[2 * n - 1 - j]);
        w += sign(j) * a[0] * b[1];
        size += a[0].hypot(a[1]) * b[0].hypot(b[1]);
    }
    (w, size)
}

/// The conserved torque `C` from `M.T` and the natural curvature derivatives `k[j]`, `j < 2n`,
/// with a size scale for its rounding.
fn torque_of(energy: Energy, beta: f64, mt: f64, k: &[[f64; 2]]) -> (f64, f64) {
    let n = order(energy);
    let (w, size) = wronskian(n, k);
    (mt + sign(n) * beta * w, mt.abs() + beta * size)
}

/// The conserved quantities `[C, H]` of the module documentation at a state of an equilibrium
/// of `energy` with stiffness `beta` and force `F` (uses `natural[j]` for `j <= 2n` and the
/// moment).
///
/// `C` is the torque `mu`; `H` is constant along every solution without distributed loads.
pub fn invariants(energy: Energy, stiffness: f64, force: DVec3, state: &SpaceState) -> [f64; 2] {
    let beta = stiffness;
    let n = order(energy);
    let k = &state.natural;
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let (c, _) = torque_of(energy, beta, state.moment.dot(state.tangent), &k[..2 * n]);
    let ft = force.dot(state.tangent);
    let h = match energy {
        Energy::DesAlt => {
            let kk = dot(k[0], k[0]);
            beta * (0.5 * dot(k[1], k[1]) - dot(k[0], k[2]) + 1.5 * kk * kk) + ft
        }
        Energy::Order(n) => {
            let sum: f64 = (0..=n).map(|j| sign(n - j) * dot(k[j], k[2 * n - j])).sum();
            beta * (sum - 0.5 * dot(k[n], k[n])) + ft
        }
    };
    [c, h]
}

/// The start frame `[T, M1, M2]` (orthonormal, `T x M1 = M2`) of a checked problem.
fn start_frame(p: &SpaceMarchProblem) -> [DVec3; 3] {
    let t = p.tangent / p.tangent.length();
    let m1 = match p.frame {
        Some(f) => f - t * f.dot(t),
        None => {
            // The coordinate axis least aligned with the tangent.
            let a = t.abs();
            let axis = if a.x <= a.y && a.x <= a.z {
                DVec3::X
            } else if a.y <= a.z {
                DVec3::Y
            } else {
                DVec3::Z
            };
            axis - t * axis.dot(t)
        }
    };
    let m1 = m1 / m1.length();
    [t, m1, t.cross(m1)]
}

impl SpaceMarchProblem {
    /// Checks the start data: positive length and stiffness, a supported order, finite values,
    /// a nonzero tangent, a frame vector not parallel to it, curvature vectors perpendicular to
    /// it, and a torque consistent with the moment.
    pub fn check(&self) -> Result<(), Error> {
        check_positive("length", self.length)?;
        check_positive("stiffness", self.stiffness)?;
        let n = order(self.energy);
        if n > MAX_ORDER {
            return Err(Error::input(
                "order",
                format!("at most {MAX_ORDER} is supported, got {n}"),
            ));
        }
        check_vector("start.point", self.point)?;
        check_vector("start.tangent", self.tangent)?;
        let tl = self.tangent.length();
        if !(tl > 0.0 && tl.is_finite()) {
            return Err(Error::input(
                "start.tangent",
                format!("must be a nonzero vector, got {}", self.tangent),
            ));
        }
        let t = self.tangent / tl;
        if let Some(f) = self.frame {
            check_vector("start.frame", f)?;
            let p = (f - t * f.dot(t)).length();
            if p <= 1e-9 * f.length() || p.is_nan() {
                return Err(Error::input(
                    "start.frame",
                    format!("must have a part perpendicular to the tangent, got {f}"),
                ));
            }
        }
        for (j, c) in self.curvature.iter().enumerate().take(2 * n) {
            let key = curvature_key("start", j);
            check_vector(&key, *c)?;
            let along = c.dot(t);
            if along.abs() > PERPENDICULAR_TOLERANCE * c.length() {
                return Err(Error::input(
                    key,
                    format!(
                        "must be perpendicular to the tangent: its tangential part is {along:e} \
                         of a vector of size {:e}",
                        c.length()
                    ),
                ));
            }
        }
        check_vector("load.force", self.force)?;
        check_vector("load.moment", self.moment)?;
        if let Some(mu) = self.torque {
            check_finite("load.torque", mu)?;
            let [t, m1, m2] = start_frame(self);
            let k: Vec<[f64; 2]> = self.curvature[..2 * n]
                .iter()
                .map(|c| [c.dot(m1), c.dot(m2)])
                .collect();
            let (c, size) = torque_of(self.energy, self.stiffness, self.moment.dot(t), &k);
            let scale = mu.abs() + self.moment.length() + size * self.stiffness;
            if (c - mu).abs() > TORQUE_TOLERANCE * scale {
                return Err(Error::input(
                    "load.torque",
                    format!(
                        "{mu} disagrees with the start moment and curvature, which carry the \
                         torque {c} ({})",
                        torque_formula(self.energy)
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The conserved torque `C` in words, for messages.
fn torque_formula(energy: Energy) -> &'static str {
    match energy {
        Energy::Order(0) => "C = M.T",
        Energy::Order(1) | Energy::DesAlt => "C = M.T - beta (k1 k2' - k2 k1')",
        Energy::Order(_) => "C = M.T + (-1)^n beta sum_{j<2n} (-1)^j k1^(j) k2^(2n-1-j)",
    }
}

/// The nondimensional equations (module documentation).
#[derive(Clone, Copy, Debug)]
struct System {
    energy: Energy,
    /// The order `n`.
    n: usize,
    /// Active state components, `13 + 4n`.
    dim: usize,
    /// `m0 = M(0) L^(2n+1) / beta`.
    m0: DVec3,
    /// `f = F L^(2n+2) / beta`.
    f: DVec3,
}

/// The vector at `y[i..i + 3]`.
fn vec_at(y: &State, i: usize) -> DVec3 {
    DVec3::new(y[i], y[i + 1], y[i + 2])
}

fn put(y: &mut State, i: usize, v: DVec3) {
    y[i..i + 3].copy_from_slice(&v.to_array());
}

/// `Kappa_2n` (`k^(2n)` when dimensional) from the moment's components `mm = [m.M1, m.M2]`
/// and `Kappa_0` (DES-alt).
fn top(energy: Energy, mm: [f64; 2], k0: [f64; 2]) -> [f64; 2] {
    match energy {
        Energy::Order(n) => {
            let s = sign(n);
            [s * mm[1], -s * mm[0]]
        }
        Energy::DesAlt => {
            let kk = k0[0] * k0[0] + k0[1] * k0[1];
            [-mm[1] + 2.0 * kk * k0[0], mm[0] + 2.0 * kk * k0[1]]
        }
    }
}

impl System {
    /// The nondimensional moment `m = m0 - X x f`.
    fn moment(&self, y: &State) -> DVec3 {
        self.m0 - vec_at(y, 0).cross(self.f)
    }

    /// `d[j] = Kappa_j` for `j <= 2n` (the last from the moment).
    fn derivs(&self, y: &State) -> [[f64; 2]; N_DERIV] {
        let mut d = [[0.0; 2]; N_DERIV];
        let top_j = 2 * self.n;
        for (j, dj) in d.iter_mut().enumerate().take(top_j) {
            *dj = [y[KAPPA + 2 * j], y[KAPPA + 2 * j + 1]];
        }
        let m = self.moment(y);
        let mm = [m.dot(vec_at(y, 6)), m.dot(vec_at(y, 9))];
        d[top_j] = top(self.energy, mm, d[0]);
        d
    }
}

impl rk::System<DIM> for System {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, y: &State) -> State {
        let mut dy = [0.0; DIM];
        let (t, m1, m2) = (vec_at(y, 3), vec_at(y, 6), vec_at(y, 9));
        let d = self.derivs(y);
        let [k1, k2] = d[0];
        put(&mut dy, 0, t);
        put(&mut dy, 3, m1 * k1 + m2 * k2);
        put(&mut dy, 6, -k1 * t);
        put(&mut dy, 9, -k2 * t);
        for j in 0..2 * self.n {
            dy[KAPPA + 2 * j] = d[j + 1][0];
            dy[KAPPA + 2 * j + 1] = d[j + 1][1];
        }
        let sq = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        dy[self.dim - 1] = match self.energy {
            Energy::Order(n) => sq(d[n]),
            Energy::DesAlt => sq(d[1]) + sq(d[0]) * sq(d[0]),
        };
        dy
    }
}

/// The largest departure of the integrated frame `T, M1, M2` of `y` from orthonormality.
fn frame_drift(y: &State) -> f64 {
    let v = [vec_at(y, 3), vec_at(y, 6), vec_at(y, 9)];
    let mut drift: f64 = 0.0;
    for i in 0..3 {
        for j in i..3 {
            let want = if i == j { 1.0 } else { 0.0 };
            drift = drift.max((v[i].dot(v[j]) - want).abs());
        }
    }
    drift.max((v[0].cross(v[1]) - v[2]).abs().max_element())
}

/// A marched spatial curve: the integrator's accepted steps with dense output.
///
/// [`SpaceCurve::eval`] clamps `s` to `[0, L]` (NaN to 0), takes one Runge-Kutta step from the
/// stored step start at or before `s`, and orthonormalises the integrated frame (Gram-Schmidt:
/// `T`, then `M1`, `M2 = T x M1`). It fills `point`, `tangent`, `frame`, `natural[j]` for
/// `j <= 2n` (the highest from the moment; later entries 0) and the moment
/// `M(s) = M(0) - (r(s) - r(0)) x F`.
#[derive(Clone, Debug)]
pub struct SpaceMarchCurve {
    length: f64,
    stiffness: f64,
    point: DVec3,
    force: DVec3,
    moment0: DVec3,
    sys: System,
    /// `inv_pow[k] = L^-k`.
    inv_pow: [f64; N_DERIV + 1],
    /// Nondimensional arc length `sigma` of each stored state.
    nodes: Vec<f64>,
    /// The nondimensional state at each node.
    states: Vec<State>,
    /// Largest frame drift over the stored states.
    drift: f64,
}

impl SpaceMarchCurve {
    /// The nondimensional state at `sigma` in `[0, 1]`.
    fn state_at(&self, sigma: f64) -> State {
        rk::state_at(&self.sys, &self.nodes, &self.states, sigma)
    }

    /// The largest departure of the integrated (not yet orthonormalised) frame from
    /// orthonormality over the stored steps: `max |v_i . v_j - delta_ij|` and
    /// `|T x M1 - M2|`.
    pub fn frame_drift(&self) -> f64 {
        self.drift
    }

    /// The integrated frame `[T, M1, M2]` at `s` before orthonormalisation (a diagnostic).
    pub fn raw_frame(&self, s: f64) -> [DVec3; 3] {
        let y = self.state_at(self.sigma(s));
        [vec_at(&y, 3), vec_at(&y, 6), vec_at(&y, 9)]
    }

    /// Number of stored states (accepted steps plus one).
    pub fn stored_states(&self) -> usize {
        self.states.len()
    }

    fn clamp(&self, s: f64) -> f64 {
        if s.is_nan() {
            0.0
        } else {
            s.clamp(0.0, self.length)
        }
    }

    fn sigma(&self, s: f64) -> f64 {
        (self.clamp(s) / self.length).clamp(0.0, 1.0)
    }
}

impl SpaceCurve for SpaceMarchCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> SpaceState {
        let l = self.length;
        let s = self.clamp(s);
        let y = self.state_at(self.sigma(s));
        let d = vec_at(&y, 0) * l;
        let moment = self.moment0 - d.cross(self.force);
        let t = vec_at(&y, 3);
        let t = t / t.length();
        let m1 = vec_at(&y, 6);
        let m1 = m1 - t * m1.dot(t);
        let m1 = m1 / m1.length();
        let m2 = t.cross(m1);
        let n = self.sys.n;
        let mut natural = [[0.0; 2]; N_DERIV];
        for (j, k) in natural.iter_mut().enumerate().take(2 * n) {
            let p = self.inv_pow[j + 1];
            *k = [y[KAPPA + 2 * j] * p, y[KAPPA + 2 * j + 1] * p];
        }
        let mb = moment / self.stiffness;
        natural[2 * n] = top(self.sys.energy, [mb.dot(m1), mb.dot(m2)], natural[0]);
        SpaceState {
            s,
            point: self.point + d,
            tangent: t,
            frame: [m1, m2],
            natural,
            moment,
        }
    }
}

/// Integrates the spatial equilibrium equations from complete start data.
///
/// Integrates the natural-frame equations of the module documentation from `s = 0` to `s = L`
/// with the adaptive Dormand-Prince 8(5,3) method of [`mod@crate::plane::march`], together with the energy
/// `beta/2 * integral(density) ds`. The result carries the torque `mu` (the conserved `C`).
///
/// The report gives the number of accepted steps (`iterations` and `nodes`), as `residual` the
/// largest frame drift from orthonormality, and as `error_estimate` the sum of the local
/// position error estimates relative to `L` plus that drift.
///
/// # Errors
///
/// [`Error::Input`] for invalid start data ([`SpaceMarchProblem::check`]) or a tolerance that is
/// not a positive number; [`Error::Numerical`] when the state overflows (under high tension the
/// march grows like `exp(s (P/beta)^(1/(2n+2)))`), the step size underflows, or the step count
/// runs out.
///
/// R6 of docs/mathematics.md §9: the natural curvature `k1 = 0.5 + 1.5 s`, `k2 = -0.3 + 0.8 s`
/// (`L = 2`, `T = x`, `M1 = y`, `M2 = z` at the start) is an equilibrium with `F = 0` and
/// `M = 0` under the torque `mu = -0.85`, with energy `beta/2 (1.5^2 + 0.8^2) L = 2.89`; it
/// ends at `(0.28111919, 0.80339854, 0.21063946)`.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::space::march::{march, SpaceMarchProblem};
/// use lath::space::{DVec3, SpaceCurve};
/// let mut curvature = [DVec3::ZERO; lath::N_DERIV];
/// curvature[0] = DVec3::new(0.0, 0.5, -0.3); // k1 M1 + k2 M2
/// curvature[1] = DVec3::new(0.0, 1.5, 0.8); // k1' M1 + k2' M2
/// let (frame, torque) = (Some(DVec3::Y), Some(-0.85));
/// let problem = SpaceMarchProblem { length: 2.0, frame, curvature, torque, ..Default::default() };
/// let sol = march(&problem, &lath::plane::march::Params::default())?;
/// let end = sol.curve.eval(2.0).point;
/// assert!((end - DVec3::new(0.28111919, 0.80339854, 0.21063946)).abs().max_element() < 1e-8);
/// assert!((sol.energy - 2.89).abs() < 1e-9 && (sol.torque + 0.85).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
pub fn march(
    problem: &SpaceMarchProblem,
    params: &Params,
) -> Result<SpaceSolution<SpaceMarchCurve>, Error> {
    problem.check()?;
    let tol = rk::tolerance(params.tolerance)?;

    let energy = problem.energy;
    let n = order(energy);
    let (l, beta) = (problem.length, problem.stiffness);
    // L^-k for the derivatives, and the load scale L^(2n+1) / beta
    let (inv_pow, scale) = rk::scaling(l, beta, n)?;
    let scaled = |v: DVec3, factor: f64| {
        DVec3::from_array(
            v.to_array()
                .map(|x| if x == 0.0 { 0.0 } else { x * factor }),
        )
    };
    let sys = System {
        energy,
        n,
        dim: 13 + 4 * n,
        m0: scaled(problem.moment, scale),
        f: scaled(problem.force, scale * l),
    };
    let [t, m1, m2] = start_frame(problem);
    let mut y = [0.0; DIM];
    put(&mut y, 3, t);
    put(&mut y, 6, m1);
    put(&mut y, 9, m2);
    let mut k = [[0.0; 2]; N_DERIV];
    for j in 0..2 * n {
        let c = problem.curvature[j];
        k[j] = [c.dot(m1), c.dot(m2)];
        let p = l.powi(j as i32 + 1);
        let [a, b] = k[j].map(|v| if v == 0.0 { 0.0 } else { v * p });
        y[KAPPA + 2 * j] = a;
        y[KAPPA + 2 * j + 1] = b;
    }
    if !(rk::all_finite(&y) && rk::all_finite(&sys.m0.to_array()) && sys.f.is_finite()) {
        return Err(Error::numerical(
            "the start data overflow when made nondimensional with the length",
            0,
            0.0,
        ));
    }
    let torque = match problem.torque {
        Some(mu) => mu,
        None => torque_of(energy, beta, problem.moment.dot(t), &k[..2 * n]).0,
    };

    let path = rk::integrate(&sys, y, tol, &[0, 1, 2]).map_err(|stop| {
        let reason = stop.failure.describe(l, n, energy == Energy::DesAlt);
        Error::numerical(reason, stop.accepted, stop.error_sum)
    })?;
    let drift = path.states.iter().map(frame_drift).fold(0.0, f64::max);
    let e = path.states[path.states.len() - 1][sys.dim - 1];
    let accepted = path.accepted;
    let error_sum = path.error_sum;
    let curve = SpaceMarchCurve {
        length: l,
        stiffness: beta,
        point: problem.point,
        force: problem.force,
        moment0: problem.moment,
        sys,
        inv_pow,
        nodes: path.nodes,
        states: path.states,
        drift,
    };
    let mut notes = Vec::new();
    if problem.frame.is_none() {
        notes.push(format!(
            "gauge: no start frame given; M1(0) = {m1} (a perpendicular of the tangent)"
        ));
    }
    Ok(SpaceSolution {
        curve,
        energy_kind: energy,
        stiffness: beta,
        force: problem.force,
        torque,
        energy: 0.5 * e / scale,
        report: Report {
            converged: true,
            iterations: accepted,
            residual: drift,
            error_estimate: error_sum + drift,
            nodes: accepted,
            notes,
        },
    })
}
