//! The explicit Runge-Kutta integrator shared by the plane and spatial marchers.
//!
//! The embedded pair of Dormand and Prince of order 8 with the 5th and 3rd order error
//! estimators of Hairer's DOP853 (E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., Springer 1993, §II.10), 12 stages a step with the last
//! stage reused as the first of the next step, on an autonomous system `y' = f(y)` whose state is
//! a fixed-size array `[f64; D]` of which the first `dim` components are active.
//!
//! [`integrate`] runs the adaptive step size control over `sigma in [0, 1]`: the mixed
//! absolute/relative local error estimate
//!
//! ```text
//! err = h * e5 / sqrt(e5 + 0.01 e3) / sqrt(d),  e_p = sum_i (est_p,i / (tol (1 + |y_i|)))^2
//! ```
//!
//! stays below 1 (`d` the number of active components), with the step factor `0.9 err^(-1/8)`
//! limited to `[1/3, 6]`. It stores the accepted steps, from which a caller evaluates between
//! them by one [`step`] of the needed (smaller) size.

/// An autonomous system `dy/dsigma = f(y)` on a state array of size `D`.
pub(crate) trait System<const D: usize> {
    /// The number of active components (`<= D`); the others stay 0.
    fn dim(&self) -> usize;
    /// The right-hand side `f(y)`.
    fn rhs(&self, y: &[f64; D]) -> [f64; D];
}

/// Runge-Kutta stages of a step.
pub(crate) const STAGES: usize = 12;
/// Smallest step size relative to the length.
pub(crate) const MIN_STEP: f64 = 1e-14;
/// Largest number of step attempts (accepted plus rejected).
pub(crate) const MAX_STEPS: usize = 200_000;
/// Largest magnitude of a nondimensional state component before the march gives up. Kept well
/// below overflow so that the fourth power in the DES-alt density stays finite.
pub(crate) const STATE_LIMIT: f64 = 1e60;
/// Safety factor of the step size control.
pub(crate) const SAFETY: f64 = 0.9;
/// Largest step growth factor.
pub(crate) const MAX_GROWTH: f64 = 6.0;
/// Largest step reduction factor.
pub(crate) const MAX_SHRINK: f64 = 3.0;

// Dormand-Prince 8(5,3) coefficients (Hairer, Norsett & Wanner; as in DOP853), with the published
// digits kept (hence `excessive_precision` allowed on the tables).

/// Nodes `c_i` (used only to check the tables; the system is autonomous).
#[cfg(test)]
#[allow(clippy::excessive_precision)]
pub(crate) const C: [f64; STAGES] = [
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
pub(crate) const A: [[f64; STAGES]; STAGES] = {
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
pub(crate) const B: [f64; STAGES] = [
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
pub(crate) const BHAT3: [f64; STAGES] = [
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
pub(crate) const E5: [f64; STAGES] = [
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

/// The state at `sigma` of a march stored as the `states` at `nodes` (ascending from 0): one
/// step ([`step`]) from the last node at or before `sigma`, the node's own state at a node.
pub(crate) fn state_at<const D: usize, S: System<D>>(
    sys: &S,
    nodes: &[f64],
    states: &[[f64; D]],
    sigma: f64,
) -> [f64; D] {
    let i = nodes.partition_point(|&t| t <= sigma).max(1) - 1;
    let y = &states[i];
    let h = sigma - nodes[i];
    if h <= 0.0 {
        return *y;
    }
    step(sys, y, &sys.rhs(y), h).y
}

/// One trial step: the 8th order result and the two error estimators (without the factor `h`).
pub(crate) struct Trial<const D: usize> {
    /// The 8th order solution at the step end.
    pub y: [f64; D],
    /// The 5th order error estimator.
    pub e5: [f64; D],
    /// The 3rd order error estimator.
    pub e3: [f64; D],
}

/// One Dormand-Prince 8 step of size `h` from `y` with `k1 = rhs(y)`.
pub(crate) fn step<const D: usize, S: System<D>>(
    sys: &S,
    y: &[f64; D],
    k1: &[f64; D],
    h: f64,
) -> Trial<D> {
    let d = sys.dim();
    let mut k = [[0.0; D]; STAGES];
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
    let mut e5 = [0.0; D];
    let mut e3 = [0.0; D];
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
fn error_norm<const D: usize>(dim: usize, y: &[f64; D], trial: &Trial<D>, h: f64, tol: f64) -> f64 {
    let mut s5 = 0.0;
    let mut s3 = 0.0;
    for (((y0, y1), e5), e3) in y[..dim].iter().zip(&trial.y).zip(&trial.e5).zip(&trial.e3) {
        let sc = tol * (1.0 + y0.abs().max(y1.abs()));
        s5 += (e5 / sc).powi(2);
        s3 += (e3 / sc).powi(2);
    }
    let deno = s5 + 0.01 * s3;
    if deno <= 0.0 {
        return 0.0;
    }
    h.abs() * s5 / (deno * dim as f64).sqrt()
}

/// The unscaled error estimate of a step in the components `comps`: the largest of them.
fn component_error<const D: usize>(trial: &Trial<D>, h: f64, comps: &[usize]) -> f64 {
    comps
        .iter()
        .map(|&c| {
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
fn rms<const D: usize>(dim: usize, v: &[f64; D], y: &[f64; D], tol: f64) -> f64 {
    let sum: f64 = (0..dim)
        .map(|c| (v[c] / (tol * (1.0 + y[c].abs()))).powi(2))
        .sum();
    (sum / dim as f64).sqrt()
}

/// A starting step size (Hairer, Norsett & Wanner, §II.4): an explicit Euler probe.
fn initial_step<const D: usize, S: System<D>>(
    sys: &S,
    y0: &[f64; D],
    f0: &[f64; D],
    tol: f64,
) -> f64 {
    let dim = sys.dim();
    let d0 = rms(dim, y0, y0, tol);
    let d1 = rms(dim, f0, y0, tol);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        (0.01 * d0 / d1).min(1.0)
    };
    let mut y1 = *y0;
    for c in 0..dim {
        y1[c] += h0 * f0[c];
    }
    let f1 = sys.rhs(&y1);
    let mut df = [0.0; D];
    for c in 0..dim {
        df[c] = f1[c] - f0[c];
    }
    let d2 = rms(dim, &df, y0, tol) / h0;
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

/// Whether every component is finite.
pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// The accepted steps of a march over `sigma in [0, 1]`.
pub(crate) struct Path<const D: usize> {
    /// `sigma` of each stored state: `0`, the step ends, `1` last.
    pub nodes: Vec<f64>,
    /// The state at each node.
    pub states: Vec<[f64; D]>,
    /// Accepted steps.
    pub accepted: usize,
    /// Sum over the steps of the local error estimates of the watched components.
    pub error_sum: f64,
}

/// Why [`integrate`] stopped before `sigma = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Failure {
    /// The right-hand side is not finite at the start.
    StartNotFinite,
    /// [`MAX_STEPS`] step attempts were spent; stopped at `sigma`.
    TooManySteps {
        /// Where the march stopped.
        sigma: f64,
    },
    /// The step size fell below [`MIN_STEP`] at `sigma`.
    Underflow {
        /// Where the march stopped.
        sigma: f64,
        /// The last step size tried.
        h: f64,
        /// Whether the last rejection was a non-finite trial state (else the local error).
        nonfinite: bool,
    },
    /// Component `component` exceeded [`STATE_LIMIT`] at `sigma`.
    Overflow {
        /// Where the march stopped.
        sigma: f64,
        /// The offending component.
        component: usize,
    },
}

impl Failure {
    /// A one-line reason for a march of an energy of order `order` (`des_alt` for DES-alt) over
    /// length `l`, with the likely cause: under high tension a marched equilibrium grows like
    /// `exp(s (P/beta)^(1/(2n+2)))`, and DES-alt's cubic term can blow up at a finite arc length.
    pub(crate) fn describe(&self, l: f64, order: usize, des_alt: bool) -> String {
        let cause = format!(
            "under high tension the marched solution grows like exp(s (P/beta)^(1/{})){}",
            2 * order + 2,
            if des_alt {
                ", and DES-alt's kappa^3 term can blow up at a finite arc length"
            } else {
                ""
            }
        );
        match *self {
            Failure::StartNotFinite => "the equations are not finite at the start".into(),
            Failure::TooManySteps { sigma } => format!(
                "too many steps ({MAX_STEPS} attempts) before s = L; stopped at s = {:e}",
                sigma * l
            ),
            Failure::Underflow {
                sigma,
                h,
                nonfinite,
            } => {
                let why = if nonfinite {
                    "the state overflows within a step"
                } else {
                    "the local error cannot be met"
                };
                format!(
                    "step size underflow at s = {:e} (step {h:e} L): {why}; {cause}",
                    sigma * l
                )
            }
            Failure::Overflow { sigma, component } => format!(
                "the state overflows at s = {:e} (component {component} of the nondimensional \
                 state exceeds {STATE_LIMIT:e}); {cause}",
                sigma * l
            ),
        }
    }
}

/// A march tolerance checked as every solver's is (`crate::problem::check_tolerance`).
pub(crate) fn tolerance(tol: f64) -> Result<f64, crate::Error> {
    crate::problem::check_tolerance(tol)?;
    Ok(tol)
}

/// The nondimensional scaling of a march of order `n` over length `l` with stiffness `beta`:
/// `L^-k` for `k <= N_DERIV` (derivatives) and the load scale `L^(2n+1) / beta`; a numerical
/// error where they over- or underflow.
pub(crate) fn scaling(
    l: f64,
    beta: f64,
    n: usize,
) -> Result<([f64; crate::N_DERIV + 1], f64), crate::Error> {
    let mut inv_pow = [0.0; crate::N_DERIV + 1];
    for (k, p) in inv_pow.iter_mut().enumerate() {
        *p = l.powi(-(k as i32));
    }
    let scale = l.powi(2 * n as i32 + 1) / beta;
    if scale.is_normal() && inv_pow.iter().all(|p| p.is_normal()) {
        Ok((inv_pow, scale))
    } else {
        Err(crate::Error::Numerical {
            reason: format!(
                "length {l} and stiffness {beta} are out of range for the nondimensional \
                 scaling (L^{} / beta = {scale:e})",
                2 * n + 1
            ),
            iterations: 0,
            residual: 0.0,
        })
    }
}

/// A failed [`integrate`]: why, and how far it got.
pub(crate) struct Stopped {
    /// Why.
    pub failure: Failure,
    /// Accepted steps.
    pub accepted: usize,
    /// Sum of the local error estimates of the watched components so far.
    pub error_sum: f64,
}

/// Integrates `sys` from `y0` at `sigma = 0` to `sigma = 1` with the adaptive step size control
/// (module documentation) at tolerance `tol` (at least [`crate::MIN_TOLERANCE`]),
/// summing the local error estimates of the components `watched` into [`Path::error_sum`].
pub(crate) fn integrate<const D: usize, S: System<D>>(
    sys: &S,
    y0: [f64; D],
    tol: f64,
    watched: &[usize],
) -> Result<Path<D>, Stopped> {
    let dim = sys.dim();
    let mut y = y0;
    let mut k1 = sys.rhs(&y);
    if !all_finite(&k1) {
        return Err(Stopped {
            failure: Failure::StartNotFinite,
            accepted: 0,
            error_sum: 0.0,
        });
    }
    let mut h = initial_step(sys, &y, &k1, tol);
    let mut sigma = 0.0;
    let mut nodes = vec![0.0];
    let mut states = vec![y];
    let mut accepted = 0usize;
    let mut attempts = 0usize;
    let mut error_sum = 0.0;
    let mut last_rejected = false;
    let mut last_nonfinite = false;
    let stop = |failure, accepted, error_sum| Stopped {
        failure,
        accepted,
        error_sum,
    };
    while sigma < 1.0 {
        if attempts >= MAX_STEPS {
            return Err(stop(Failure::TooManySteps { sigma }, accepted, error_sum));
        }
        if h < MIN_STEP {
            return Err(stop(
                Failure::Underflow {
                    sigma,
                    h,
                    nonfinite: last_nonfinite,
                },
                accepted,
                error_sum,
            ));
        }
        attempts += 1;
        let last = sigma + 1.01 * h >= 1.0;
        if last {
            h = 1.0 - sigma;
        }
        let trial = step(sys, &y, &k1, h);
        let err = error_norm(dim, &y, &trial, h, tol);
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
            error_sum += component_error(&trial, h, watched);
            sigma = if last { 1.0 } else { sigma + h };
            y = trial.y;
            k1 = k_next;
            nodes.push(sigma);
            states.push(y);
            if let Some(c) = (0..dim).find(|&c| y[c].abs() > STATE_LIMIT) {
                return Err(stop(
                    Failure::Overflow {
                        sigma,
                        component: c,
                    },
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
    Ok(Path {
        nodes,
        states,
        accepted,
        error_sum,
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
}
