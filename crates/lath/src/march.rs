//! Marching the plane equilibrium equations from complete start data.
//!
//! # Equations (SPEC §1, §3)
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
//! `0.9 err^(-1/8)` limited to `[1/3, 6]`. The accepted steps are stored; [`MarchCurve`]
//! evaluates between them by one Runge-Kutta step of the needed (smaller) size from the stored
//! step start, so dense output has the accuracy of the steps themselves.
//!
//! Under high tension the marched solution grows like `exp(s (P/beta)^(1/(2n+2)))`: when the
//! state overflows, the step size underflows or the step count runs out, [`march`] returns
//! [`Error::Numerical`] instead of a curve.

use crate::energy::sign;
use crate::problem::{MAX_ORDER, N_DERIV};
use crate::{Energy, Error, MarchProblem, PlaneCurve, PlaneState, Report, Solution};

/// Storage size of the nondimensional state: `X, Y, Lambda_0..=Lambda_2n`, energy.
const DIM: usize = 2 * MAX_ORDER + 4;
/// A nondimensional state; components `>= dim` of the system are unused (kept at 0).
type State = [f64; DIM];

/// Runge-Kutta stages of a step.
const STAGES: usize = 12;
/// Smallest tolerance honoured: rounding dominates below it.
const MIN_TOLERANCE: f64 = 1e-14;
/// Smallest step size relative to the length.
const MIN_STEP: f64 = 1e-14;
/// Largest number of step attempts (accepted plus rejected).
const MAX_STEPS: usize = 200_000;
/// Largest magnitude of a nondimensional state component before the march gives up. Kept well
/// below overflow so that the fourth power in the DES-alt density stays finite.
const STATE_LIMIT: f64 = 1e60;
/// Safety factor of the step size control.
const SAFETY: f64 = 0.9;
/// Largest step growth factor.
const MAX_GROWTH: f64 = 6.0;
/// Largest step reduction factor.
const MAX_SHRINK: f64 = 3.0;

// Dormand-Prince 8(5,3) coefficients (Hairer, Norsett & Wanner; as in DOP853), with the published
// digits kept (hence `excessive_precision` allowed on the tables).

/// Nodes `c_i` (used only to check the tables; the system is autonomous).
#[cfg(test)]
#[allow(clippy::excessive_precision)]
const C: [f64; STAGES] = [
    0.0,
    0.526001519587677318785587544488e-1,
    0.789002279381515978178381316732e-1,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    1.0 / 3.0,
    0.25,
    4.0 / 13.0,
    127.0 / 195.0,
    0.6,
    6.0 / 7.0,
    1.0,
];

/// Runge-Kutta matrix `a_ij`, `j < i`.
#[allow(clippy::excessive_precision)]
const A: [[f64; STAGES]; STAGES] = {
    let mut a = [[0.0; STAGES]; STAGES];
    a[1][0] = 5.26001519587677318785587544488e-2;

    a[2][0] = 1.97250569845378994544595329183e-2;
    a[2][1] = 5.91751709536136983633785987549e-2;

    a[3][0] = 2.95875854768068491816892993775e-2;
    a[3][2] = 8.87627564304205475450678981324e-2;

    a[4][0] = 2.41365134159266685502369798665e-1;
    a[4][2] = -8.84549479328286085344864962717e-1;
    a[4][3] = 9.24834003261792003115737966543e-1;

    a[5][0] = 3.7037037037037037037037037037e-2;
    a[5][3] = 1.70828608729473871279604482173e-1;
    a[5][4] = 1.25467687566822425016691814123e-1;

    a[6][0] = 3.7109375e-2;
    a[6][3] = 1.70252211019544039314978060272e-1;
    a[6][4] = 6.02165389804559606850219397283e-2;
    a[6][5] = -1.7578125e-2;

    a[7][0] = 3.70920001185047927108779319836e-2;
    a[7][3] = 1.70383925712239993810214054705e-1;
    a[7][4] = 1.07262030446373284651809199168e-1;
    a[7][5] = -1.53194377486244017527936158236e-2;
    a[7][6] = 8.27378916381402288758473766002e-3;

    a[8][0] = 6.24110958716075717114429577812e-1;
    a[8][3] = -3.36089262944694129406857109825;
    a[8][4] = -8.68219346841726006818189891453e-1;
    a[8][5] = 2.75920996994467083049415600797e1;
    a[8][6] = 2.01540675504778934086186788979e1;
    a[8][7] = -4.34898841810699588477366255144e1;

    a[9][0] = 4.77662536438264365890433908527e-1;
    a[9][3] = -2.48811461997166764192642586468;
    a[9][4] = -5.90290826836842996371446475743e-1;
    a[9][5] = 2.12300514481811942347288949897e1;
    a[9][6] = 1.52792336328824235832596922938e1;
    a[9][7] = -3.32882109689848629194453265587e1;
    a[9][8] = -2.03312017085086261358222928593e-2;

    a[10][0] = -9.3714243008598732571704021658e-1;
    a[10][3] = 5.18637242884406370830023853209;
    a[10][4] = 1.09143734899672957818500254654;
    a[10][5] = -8.14978701074692612513997267357;
    a[10][6] = -1.85200656599969598641566180701e1;
    a[10][7] = 2.27394870993505042818970056734e1;
    a[10][8] = 2.49360555267965238987089396762;
    a[10][9] = -3.0467644718982195003823669022;

    a[11][0] = 2.27331014751653820792359768449;
    a[11][3] = -1.05344954667372501984066689879e1;
    a[11][4] = -2.00087205822486249909675718444;
    a[11][5] = -1.79589318631187989172765950534e1;
    a[11][6] = 2.79488845294199600508499808837e1;
    a[11][7] = -2.85899827713502369474065508674;
    a[11][8] = -8.87285693353062954433549289258;
    a[11][9] = 1.23605671757943030647266201528e1;
    a[11][10] = 6.43392746015763530355970484046e-1;
    a
};

/// Weights `b_i` of the 8th order solution.
#[allow(clippy::excessive_precision)]
const B: [f64; STAGES] = [
    5.42937341165687622380535766363e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566,
    1.89151789931450038304281599044,
    -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
];

/// Weights of the embedded 3rd order solution; the estimator is `sum (b_i - bhat3_i) k_i`.
#[allow(clippy::excessive_precision)]
const BHAT3: [f64; STAGES] = [
    0.244094488188976377952755905512,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.733846688281611857341361741547,
    0.0,
    0.0,
    0.220588235294117647058823529412e-1,
];

/// The 5th order error estimator `e5_i = b_i - bhat5_i`.
#[allow(clippy::excessive_precision)]
const E5: [f64; STAGES] = [
    0.1312004499419488073250102996e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952,
    0.1664377182454986536961530415e1,
    -0.3503288487499736816886487290,
    0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1,
    -0.2235530786388629525884427845e-1,
];

/// Parameters of [`march`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Target accuracy of the state relative to the length (default `1e-10`): positions relative
    /// to `L`, angle derivatives `L^k lambda^(k)` in a mixed absolute/relative sense
    /// (`tol (1 + |value|)` per step). Values below `1e-14` are raised to `1e-14`.
    pub tolerance: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { tolerance: 1e-10 }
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

/// One trial step: the 8th order result and the two error estimators (without the factor `h`).
struct Trial {
    y: State,
    e5: State,
    e3: State,
}

/// One Dormand-Prince 8 step of size `h` from `y` with `k1 = rhs(y)`.
fn rk_step(sys: &System, y: &State, k1: &State, h: f64) -> Trial {
    let d = sys.dim;
    let mut k = [[0.0; DIM]; STAGES];
    k[0] = *k1;
    for i in 1..STAGES {
        let mut yi = *y;
        for (j, kj) in k.iter().enumerate().take(i) {
            let a = A[i][j];
            if a != 0.0 {
                for c in 0..d {
                    yi[c] += h * a * kj[c];
                }
            }
        }
        k[i] = sys.rhs(&yi);
    }
    let mut out = *y;
    let mut e5 = [0.0; DIM];
    let mut e3 = [0.0; DIM];
    for (j, kj) in k.iter().enumerate() {
        let (b, b5, b3) = (B[j], E5[j], B[j] - BHAT3[j]);
        for c in 0..d {
            out[c] += h * b * kj[c];
            e5[c] += b5 * kj[c];
            e3[c] += b3 * kj[c];
        }
    }
    Trial { y: out, e5, e3 }
}

/// Hairer's combined error estimate `h e5 / sqrt(e5 + 0.01 e3)` as a scaled RMS norm.
fn error_norm(sys: &System, y: &State, trial: &Trial, h: f64, tol: f64) -> f64 {
    let mut s5 = 0.0;
    let mut s3 = 0.0;
    let d = sys.dim;
    for (((y0, y1), e5), e3) in y[..d].iter().zip(&trial.y).zip(&trial.e5).zip(&trial.e3) {
        let sc = tol * (1.0 + y0.abs().max(y1.abs()));
        s5 += (e5 / sc).powi(2);
        s3 += (e3 / sc).powi(2);
    }
    let deno = s5 + 0.01 * s3;
    if deno <= 0.0 {
        return 0.0;
    }
    h.abs() * s5 / (deno * sys.dim as f64).sqrt()
}

/// The unscaled estimate of the position error of a step (nondimensional: relative to `L`).
fn position_error(trial: &Trial, h: f64) -> f64 {
    (0..2)
        .map(|c| {
            let (a, b) = (trial.e5[c].powi(2), trial.e3[c].powi(2));
            if a + b > 0.0 {
                h.abs() * a / (a + 0.01 * b).sqrt()
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// Scaled RMS norm of `v` with weights `tol (1 + |y|)`.
fn rms(sys: &System, v: &State, y: &State, tol: f64) -> f64 {
    let sum: f64 = (0..sys.dim)
        .map(|c| (v[c] / (tol * (1.0 + y[c].abs()))).powi(2))
        .sum();
    (sum / sys.dim as f64).sqrt()
}

/// A starting step size (Hairer, Norsett & Wanner, §II.4): an explicit Euler probe.
fn initial_step(sys: &System, y0: &State, f0: &State, tol: f64) -> f64 {
    let d0 = rms(sys, y0, y0, tol);
    let d1 = rms(sys, f0, y0, tol);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        (0.01 * d0 / d1).min(1.0)
    };
    let mut y1 = *y0;
    for c in 0..sys.dim {
        y1[c] += h0 * f0[c];
    }
    let f1 = sys.rhs(&y1);
    let mut df = [0.0; DIM];
    for c in 0..sys.dim {
        df[c] = f1[c] - f0[c];
    }
    let d2 = rms(sys, &df, y0, tol) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(1.0 / 8.0)
    };
    let h = (100.0 * h0).min(h1).min(1.0);
    if h.is_finite() && h > 0.0 {
        h.max(MIN_STEP)
    } else {
        1e-6
    }
}

fn all_finite(y: &State) -> bool {
    y.iter().all(|v| v.is_finite())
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
        let i = self.nodes.partition_point(|&t| t <= sigma).max(1) - 1;
        let y = &self.states[i];
        let h = sigma - self.nodes[i];
        if h <= 0.0 {
            return *y;
        }
        rk_step(&self.sys, y, &self.sys.rhs(y), h).y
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
/// # Errors
///
/// [`Error::Input`] for invalid start data or a tolerance that is not a positive number;
/// [`Error::Numerical`] when the state overflows (high tension makes the march grow like
/// `exp(s (P/beta)^(1/(2n+2)))`), the step size underflows, or the step count runs out.
pub fn march(problem: &MarchProblem, params: &Params) -> Result<Solution<MarchCurve>, Error> {
    problem.check()?;
    let tol = params.tolerance;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(Error::input(
            "tolerance",
            format!("must be a positive number, got {tol}"),
        ));
    }
    let tol = tol.max(MIN_TOLERANCE);
    let numerical = |reason: String, iterations: usize, residual: f64| Error::Numerical {
        reason,
        iterations,
        residual,
    };

    let energy = problem.energy;
    let n = energy.order();
    let (l, beta) = (problem.length, problem.stiffness);
    let mut inv_pow = [0.0; N_DERIV + 1];
    for (k, p) in inv_pow.iter_mut().enumerate() {
        *p = l.powi(-(k as i32));
    }
    // Load scale L^(2n+1) / beta.
    let scale = l.powi(2 * n as i32 + 1) / beta;
    if !(scale.is_normal() && inv_pow.iter().all(|p| p.is_normal())) {
        return Err(numerical(
            format!(
                "length {l} and stiffness {beta} are out of range for the nondimensional \
                 scaling (L^{} / beta = {scale:e})",
                2 * n + 1
            ),
            0,
            0.0,
        ));
    }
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
        return Err(numerical(
            "the start data overflow when made nondimensional with the length".into(),
            0,
            0.0,
        ));
    }

    let mut k1 = sys.rhs(&y);
    if !all_finite(&k1) {
        return Err(numerical(
            "the equations are not finite at the start".into(),
            0,
            0.0,
        ));
    }
    let mut h = initial_step(&sys, &y, &k1, tol);
    let mut sigma = 0.0;
    let mut nodes = vec![0.0];
    let mut states = vec![y];
    let mut accepted = 0usize;
    let mut attempts = 0usize;
    let mut error_sum = 0.0;
    let mut last_rejected = false;
    let mut last_nonfinite = false;
    while sigma < 1.0 {
        if attempts >= MAX_STEPS {
            return Err(numerical(
                format!(
                    "too many steps ({MAX_STEPS} attempts) before s = L; stopped at s = {:e}",
                    sigma * l
                ),
                accepted,
                error_sum,
            ));
        }
        if h < MIN_STEP {
            let why = if last_nonfinite {
                "the state overflows within a step"
            } else {
                "the local error cannot be met"
            };
            return Err(numerical(
                format!(
                    "step size underflow at s = {:e} (step {h:e} L): {why}; under high tension \
                     the marched solution grows like exp(s (P/beta)^(1/{}))",
                    sigma * l,
                    2 * n + 2
                ),
                accepted,
                error_sum,
            ));
        }
        attempts += 1;
        let last = sigma + 1.01 * h >= 1.0;
        if last {
            h = 1.0 - sigma;
        }
        let trial = rk_step(&sys, &y, &k1, h);
        let err = error_norm(&sys, &y, &trial, h, tol);
        if !(err.is_finite() && all_finite(&trial.y)) {
            h *= 0.1;
            last_rejected = true;
            last_nonfinite = true;
            continue;
        }
        last_nonfinite = false;
        let fac = err.powf(1.0 / 8.0) / SAFETY;
        if err <= 1.0 {
            let k_next = sys.rhs(&trial.y);
            if !all_finite(&k_next) {
                h *= 0.1;
                last_rejected = true;
                last_nonfinite = true;
                continue;
            }
            accepted += 1;
            error_sum += position_error(&trial, h);
            sigma = if last { 1.0 } else { sigma + h };
            y = trial.y;
            k1 = k_next;
            nodes.push(sigma);
            states.push(y);
            if let Some(c) = (0..sys.dim).find(|&c| y[c].abs() > STATE_LIMIT) {
                return Err(numerical(
                    format!(
                        "the state overflows at s = {:e} (component {c} of the nondimensional \
                         state exceeds {STATE_LIMIT:e}); under high tension the marched \
                         solution grows like exp(s (P/beta)^(1/{}))",
                        sigma * l,
                        2 * n + 2
                    ),
                    accepted,
                    error_sum,
                ));
            }
            let mut h_new = h / fac.clamp(1.0 / MAX_GROWTH, MAX_SHRINK);
            if last_rejected {
                h_new = h_new.min(h);
            }
            last_rejected = false;
            h = h_new.min(1.0);
        } else {
            h /= fac.min(MAX_SHRINK);
            last_rejected = true;
        }
    }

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
    Ok(Solution {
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

    /// The tables satisfy the simplifying and quadrature order conditions.
    #[test]
    fn order_conditions() {
        for i in 0..STAGES {
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-14, "row {i}: {row} vs {}", C[i]);
        }
        for k in 0..8 {
            let q: f64 = (0..STAGES).map(|i| B[i] * C[i].powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-14, "b c^{k}: {q}");
        }
        // sum_i b_i a_ij c_j^k = 1 / ((k + 1) (k + 2)).
        for k in 0..7 {
            let q: f64 = (0..STAGES)
                .map(|i| B[i] * (0..i).map(|j| A[i][j] * C[j].powi(k)).sum::<f64>())
                .sum();
            let want = 1.0 / ((k + 1) * (k + 2)) as f64;
            assert!((q - want).abs() < 1e-13, "b a c^{k}: {q} vs {want}");
        }
        let e5: f64 = E5.iter().sum();
        let b3: f64 = BHAT3.iter().sum();
        assert!(e5.abs() < 1e-14 && (b3 - 1.0).abs() < 1e-14);
    }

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
                y = rk_step(&sys, &y, &sys.rhs(&y), h).y;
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
