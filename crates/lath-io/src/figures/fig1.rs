//! Fig. 1: the truss analogy, computed.
//!
//! # The truss
//!
//! A chain of `N` rigid diamonds (the thick, inextensible members), pinned to each other at
//! their tips on the centre line; diamond `i` has length `h = L/N` between its pins `p_i`,
//! `p_(i+1)`, rotation `lambda_i`, and its top and bottom vertices `t_i`, `b_i` at `+-d` from
//! its middle. Over each inner diamond `i` (`1 <= i <= N-2`) two thin elastic members lace the
//! next-but-one diamonds, `t_(i-1)` to `b_(i+1)` and `b_(i-1)` to `t_(i+1)` (the paper's "top to
//! bottom lacing", its §8). At each end two red members join the tops and the bottoms of the
//! first two (last two) diamonds; they are inextensible at lengths changed so that the angle
//! between those diamonds takes a prescribed value: the end curvature is set internally, no
//! load or moment acts on the truss.
//!
//! With the angle changes `c_j = lambda_j - lambda_(j-1)` at the pins, the elastic member over
//! diamond `i` stretches by `+-(h d / l0) (c_(i+1) - c_i) + O(c^2)` (`l0` its rest length), so its
//! tension is the discrete curvature rate and the moment between diamonds `i-1` and `i` is
//! proportional to the difference of the tensions of the members either side, which is the
//! paper's eq. 1, `-(lambda_(i+1) - 3 lambda_i + 3 lambda_(i-1) - lambda_(i-2))`. Unloaded,
//! that vanishes: the angle changes are linear along the truss, a discrete Euler spiral, exact
//! but for the finite angle changes.
//!
//! # Computation
//!
//! The drawn trusses are the equilibrium of eq. 1: with `c_1 = h kappa(h)` and
//! `c_(N-1) = h kappa(L - h)` set by the red members (`kappa` the curvature of the target Euler
//! spiral `kappa(s) = kappa0 + (kappa1 - kappa0) s / L`), the vanishing third difference makes
//! the angle changes `c_j` linear in `j` ([`Model::Linear`]); the diamonds are then placed with
//! exact geometry. As the diamonds shrink the pins approach the continuous spiral at `O(h^2)`:
//! the deviation is the largest distance of a pin `p_j` from the spiral's point at `s = j h`
//! (the spiral marched by [`lath::plane::march::march`](fn@lath::plane::march::march) with no load, started at the first
//! pin with the first diamond along the chord of its first `h`), relative to `L`.
//!
//! [`Model::Exact`] instead minimises the exact elastic energy `U = sum (l - l0)^2 / 2` over
//! the free angle changes `c_2 .. c_(N-2)`, with the member lengths evaluated without any
//! small-angle approximation (Newton with the exact gradient and a tridiagonal Hessian from
//! finite differences of the gradient, until the angle step is below `1e-14`). The two lacings
//! are mirror images, so the energy per diamond is `alpha^2 (c_(i+1) - c_i)^2 + Q^2`, where `Q`,
//! the second-order shortening of a lacing member under uniform bending (`Q ~ c^2`), is of the
//! same order in `h` as the first term: the exact truss does not tend to the Euler spiral but
//! to a curve with an extra `kappa^4` energy, as DES-alt has (the shortening is about
//! `(1 + 2 (d/h)^2) / (d/h) * kappa^2 / kappa'` times the first-order stretch, whatever `h`).
//! The paper attributes the departure from the circle to the "non-linearity caused by the
//! finite angle change"; in this truss that non-linearity does not vanish as the diamonds
//! shrink. The caption states its size.

use crate::plot::{Color, Figure, Panel};
use lath::{AnyPlaneCurve, Energy, Error, MarchProblem, PlaneCurve, N_DERIV};

use super::{figure, line, markers, numerical, segments, spread, view};

/// Parameters of Fig. 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Diamonds in each drawn truss, `N >= 5`.
    pub diamonds: usize,
    /// Length `L` of each truss (pin to pin).
    pub length: f64,
    /// Half-height of a diamond relative to its length, `d / h`.
    pub half_height: f64,
    /// Curvatures `(kappa0, kappa1)` at `s = 0` and `s = L` of the target Euler spiral.
    pub spiral: [f64; 2],
    /// Curvature of the target circle (the right-hand truss).
    pub circle: f64,
    /// Diamond counts of the convergence study (the caption's table).
    pub study: Vec<usize>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            diamonds: 12,
            length: 12.0,
            half_height: 0.35,
            spiral: [0.02, 0.24],
            circle: 0.2,
            study: vec![12, 24, 48, 96],
        }
    }
}

/// How the truss equilibrium is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The paper's eq. 1 (small angle changes): the third difference of the rotations
    /// vanishes, the angle changes are linear along the truss.
    Linear,
    /// The exact member lengths: Newton on the elastic energy.
    Exact,
}

/// One computed truss.
#[derive(Clone, Debug, PartialEq)]
pub struct Truss {
    /// Pins `p_0 .. p_N` on the centre line.
    pub pins: Vec<[f64; 2]>,
    /// Top vertices `t_0 .. t_(N-1)`.
    pub tops: Vec<[f64; 2]>,
    /// Bottom vertices `b_0 .. b_(N-1)`.
    pub bottoms: Vec<[f64; 2]>,
    /// Diamond rotations `lambda_0 .. lambda_(N-1)`.
    pub rotations: Vec<f64>,
    /// Newton iterations (0 for [`Model::Linear`]).
    pub iterations: usize,
    /// The residual of the equilibrium: the largest third difference of the rotations
    /// ([`Model::Linear`]) or the largest entry of the energy gradient ([`Model::Exact`]).
    pub residual: f64,
}

impl Truss {
    /// The thick, inextensible members: the four sides of every diamond.
    pub fn thick_members(&self) -> Vec<[[f64; 2]; 2]> {
        let mut out = Vec::new();
        for i in 0..self.tops.len() {
            let (p, q) = (self.pins[i], self.pins[i + 1]);
            let (t, b) = (self.tops[i], self.bottoms[i]);
            out.extend([[p, t], [t, q], [q, b], [b, p]]);
        }
        out
    }

    /// The thin elastic members over the inner diamonds.
    pub fn elastic_members(&self) -> Vec<[[f64; 2]; 2]> {
        let n = self.tops.len();
        let mut out = Vec::new();
        for i in 1..n - 1 {
            out.push([self.tops[i - 1], self.bottoms[i + 1]]);
            out.push([self.bottoms[i - 1], self.tops[i + 1]]);
        }
        out
    }

    /// The four red end members that set the end curvature.
    pub fn end_members(&self) -> Vec<[[f64; 2]; 2]> {
        let n = self.tops.len();
        vec![
            [self.tops[0], self.tops[1]],
            [self.bottoms[0], self.bottoms[1]],
            [self.tops[n - 2], self.tops[n - 1]],
            [self.bottoms[n - 2], self.bottoms[n - 1]],
        ]
    }
}

/// A truss beside the Euler spiral it approximates.
#[derive(Clone, Debug, PartialEq)]
pub struct Bent {
    /// Target curvatures `(kappa0, kappa1)`.
    pub kappa: [f64; 2],
    /// The truss.
    pub truss: Truss,
    /// The continuous Euler spiral, 201 points.
    pub spiral: Vec<[f64; 2]>,
    /// The largest pin distance from the spiral, relative to `L`.
    pub deviation: f64,
}

/// The data of Fig. 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig1 {
    /// The parameters.
    pub params: Params,
    /// The unbent truss.
    pub straight: Truss,
    /// The truss bent into an Euler spiral.
    pub spiral: Bent,
    /// The truss bent into a circle.
    pub circle: Bent,
    /// `(N, deviation)` of the spiral truss for the study's diamond counts.
    pub study: Vec<(usize, f64)>,
    /// Observed order of the deviation in `h` (least-squares slope over the study).
    pub order: f64,
    /// The spiral and circle trusses with exact member lengths ([`Model::Exact`]).
    pub exact: [Bent; 2],
    /// `(N, deviation)` of the exact spiral truss for the study's diamond counts.
    pub exact_study: Vec<(usize, f64)>,
}

/// The rotation of `v` by `a`.
fn rot(a: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// The lacing over one diamond in its own frame (pins at `(0, 0)` and `(h, 0)`), the
/// neighbours turned by `a` (previous) and `b` (next) about the shared pins: the energy
/// `((l1 - l0)^2 + (l2 - l0)^2) / 2` and its gradient in `(a, b)`.
fn lacing(h: f64, d: f64, a: f64, b: f64) -> (f64, [f64; 2]) {
    let l0 = (4.0 * h * h + 4.0 * d * d).sqrt();
    let mut e = 0.0;
    let mut g = [0.0; 2];
    // member 1: top of the previous to bottom of the next; member 2 its mirror image
    for sign in [1.0, -1.0] {
        let qa = [-0.5 * h, sign * d];
        let qb = [0.5 * h, -sign * d];
        let pa = rot(a, qa);
        let pb = rot(b, qb);
        let dv = [h + pb[0] - pa[0], pb[1] - pa[1]];
        let l = dv[0].hypot(dv[1]);
        // d pa / da = rot(a, J qa) with J (x, y) = (-y, x)
        let da = rot(a, [-qa[1], qa[0]]);
        let db = rot(b, [-qb[1], qb[0]]);
        let la = -(dv[0] * da[0] + dv[1] * da[1]) / l;
        let lb = (dv[0] * db[0] + dv[1] * db[1]) / l;
        e += 0.5 * (l - l0) * (l - l0);
        g[0] += (l - l0) * la;
        g[1] += (l - l0) * lb;
    }
    (e, g)
}

/// The gradient of the truss energy with respect to all angle changes `c_1 .. c_(N-1)`
/// (index `j - 1`).
fn gradient(h: f64, d: f64, c: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; c.len()];
    // diamond i (1..=N-2) has a = -c_i, b = c_(i+1): indices i - 1 and i
    for i in 1..c.len() {
        let (_, gi) = lacing(h, d, -c[i - 1], c[i]);
        g[i - 1] -= gi[0];
        g[i] += gi[1];
    }
    g
}

/// Newton on the exact truss energy over the free angle changes `c[1 .. m-1]` (the ends
/// stay): the iterations and the final gradient.
fn newton(h: f64, d: f64, c: &mut [f64]) -> Result<(usize, Vec<f64>), Error> {
    let m = c.len();
    let free = 1..m - 1;
    let mut iterations = 0;
    loop {
        let grad = gradient(h, d, c);
        // tridiagonal Hessian of the free unknowns by central differences of the gradient
        let k = free.len();
        let eps = 1e-6;
        let mut diag = vec![0.0; k];
        let mut upper = vec![0.0; k];
        let mut lower = vec![0.0; k];
        for (col, j) in free.clone().enumerate() {
            let mut cp = c.to_vec();
            let mut cm = c.to_vec();
            cp[j] += eps;
            cm[j] -= eps;
            let (gp, gm) = (gradient(h, d, &cp), gradient(h, d, &cm));
            let dg = |r: usize| (gp[r] - gm[r]) / (2.0 * eps);
            diag[col] = dg(j);
            if col + 1 < k {
                upper[col] = dg(j + 1);
            }
            if col > 0 {
                lower[col] = dg(j - 1);
            }
        }
        let rhs: Vec<f64> = free.clone().map(|j| -grad[j]).collect();
        let step = thomas(&lower, &diag, &upper, &rhs)
            .ok_or_else(|| numerical("Fig. 1: the truss Hessian is singular", iterations, 0.0))?;
        for (col, j) in free.clone().enumerate() {
            c[j] += step[col];
        }
        iterations += 1;
        let size = step.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        if size < 1e-14 {
            return Ok((iterations, gradient(h, d, c)));
        }
        if iterations >= 30 || !size.is_finite() {
            return Err(numerical(
                "Fig. 1: Newton on the truss energy did not converge",
                iterations,
                size,
            ));
        }
    }
}

/// Solves the truss with `n` diamonds of length `h`, half-height `d`, end angle changes
/// `c_1 = first`, `c_(N-1) = last` and first rotation `lambda0`, by `model`.
pub fn truss(
    n: usize,
    h: f64,
    d: f64,
    [first, last]: [f64; 2],
    lambda0: f64,
    model: Model,
) -> Result<Truss, Error> {
    if n < 5 {
        return Err(Error::input(
            "diamonds",
            format!("must be at least 5, got {n}"),
        ));
    }
    for (k, v) in [("length", h), ("half_height", d)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::input(k, format!("must be positive, got {v}")));
        }
    }
    // c_1 .. c_(N-1), linear to start with (the small-angle solution)
    let m = n - 1;
    let mut c: Vec<f64> = (0..m)
        .map(|j| first + (last - first) * j as f64 / (m - 1) as f64)
        .collect();
    let free = 1..m - 1;
    let (iterations, grad) = match model {
        Model::Exact => newton(h, d, &mut c)?,
        Model::Linear => (0, Vec::new()),
    };
    let mut rotations = vec![lambda0];
    for cj in &c {
        let last = rotations[rotations.len() - 1];
        rotations.push(last + cj);
    }
    let mut pins = vec![[0.0, 0.0]];
    let (mut tops, mut bottoms) = (Vec::new(), Vec::new());
    for &l in &rotations {
        let p = pins[pins.len() - 1];
        let (s, co) = l.sin_cos();
        let q = [p[0] + h * co, p[1] + h * s];
        let mid = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
        tops.push([mid[0] - d * s, mid[1] + d * co]);
        bottoms.push([mid[0] + d * s, mid[1] - d * co]);
        pins.push(q);
    }
    let residual = match model {
        Model::Exact => free.map(|j| grad[j].abs()).fold(0.0, f64::max),
        Model::Linear => rotations
            .windows(4)
            .map(|w| (w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]).abs())
            .fold(0.0, f64::max),
    };
    Ok(Truss {
        pins,
        tops,
        bottoms,
        rotations,
        iterations,
        residual,
    })
}

/// Solves `lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]` (Thomas algorithm, no
/// pivoting; the Hessian is diagonally dominant near the solution).
fn thomas(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut piv = diag[0];
    if piv == 0.0 || !piv.is_finite() {
        return None;
    }
    c[0] = upper[0] / piv;
    d[0] = rhs[0] / piv;
    for i in 1..n {
        piv = diag[i] - lower[i] * c[i - 1];
        if piv == 0.0 || !piv.is_finite() {
            return None;
        }
        c[i] = upper[i] / piv;
        d[i] = (rhs[i] - lower[i] * d[i - 1]) / piv;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c[i] * d[i + 1];
    }
    Some(d)
}

/// The Euler spiral `kappa(s) = k0 + (k1 - k0) s / L` from the origin at angle 0, marched.
fn euler_spiral(length: f64, k: [f64; 2]) -> Result<AnyPlaneCurve, Error> {
    let mut curvature = [0.0; N_DERIV];
    curvature[0] = k[0];
    curvature[1] = (k[1] - k[0]) / length;
    let problem = MarchProblem {
        length,
        stiffness: 1.0,
        energy: Energy::DES,
        point: [0.0, 0.0],
        angle: 0.0,
        curvature,
        force: [0.0, 0.0],
        moment: 0.0,
    };
    super::march(problem, 1e-12)
}

/// The truss with `n` diamonds bent towards the spiral with end curvatures `k` (by `model`),
/// the spiral and the deviation.
pub fn bent(
    n: usize,
    length: f64,
    half_height: f64,
    k: [f64; 2],
    model: Model,
) -> Result<Bent, Error> {
    let curve = &euler_spiral(length, k)?;
    let h = length / n as f64;
    let kappa = |s: f64| k[0] + (k[1] - k[0]) * s / length;
    let p1 = curve.eval(h).point;
    let lambda0 = p1[1].atan2(p1[0]);
    let ends = [h * kappa(h), h * kappa(length - h)];
    let truss = truss(n, h, half_height * h, ends, lambda0, model)?;
    let deviation = truss
        .pins
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let q = curve.eval(j as f64 * h).point;
            (p[0] - q[0]).hypot(p[1] - q[1])
        })
        .fold(0.0, f64::max)
        / length;
    let spiral = spread(0.0, length, 201)
        .map(|s| curve.eval(s).point)
        .collect();
    Ok(Bent {
        kappa: k,
        truss,
        spiral,
        deviation,
    })
}

/// Computes Fig. 1.
pub fn compute(params: &Params) -> Result<Fig1, Error> {
    let n = params.diamonds;
    let (l, r) = (params.length, params.half_height);
    let h = l / n as f64;
    let straight = truss(n, h, r * h, [0.0, 0.0], 0.0, Model::Linear)?;
    let circle = [params.circle, params.circle];
    let spiral = bent(n, l, r, params.spiral, Model::Linear)?;
    let circle_bent = bent(n, l, r, circle, Model::Linear)?;
    let mut study = Vec::new();
    let mut exact_study = Vec::new();
    for &m in &params.study {
        study.push((m, bent(m, l, r, params.spiral, Model::Linear)?.deviation));
        exact_study.push((m, bent(m, l, r, params.spiral, Model::Exact)?.deviation));
    }
    let order = super::observed_order(&study);
    let exact = [
        bent(n, l, r, params.spiral, Model::Exact)?,
        bent(n, l, r, circle, Model::Exact)?,
    ];
    Ok(Fig1 {
        params: params.clone(),
        straight,
        spiral,
        circle: circle_bent,
        study,
        order,
        exact,
        exact_study,
    })
}

impl Fig1 {
    /// The caption: parameters, method and deviations.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        let table = |v: &[(usize, f64)]| {
            v.iter()
                .map(|(n, e)| format!("{n}: {e:.2e}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        vec![
            format!(
                "Trusses of N = {} rigid diamonds (thick; length h = L/N, L = {}, half-height d = \
                 {} h), elastic lacing of next-but-one diamonds (thin), red end members setting \
                 the angle between the end diamonds; no load. Rotations from eq. 1 (third \
                 difference zero: angle changes linear), diamonds placed exactly.",
                p.diamonds, p.length, p.half_height
            ),
            format!(
                "Middle: Euler spiral kappa = {} + {} s/L; right: circle kappa = {} (dashed: \
                 the continuous curves, lath::plane::march with no load). Largest pin distance from \
                 them: {:.2e} L and {:.2e} L; as the diamonds shrink (N = {}) it falls at order \
                 {:.2} in h.",
                p.spiral[0],
                p.spiral[1] - p.spiral[0],
                p.circle,
                self.spiral.deviation,
                self.circle.deviation,
                table(&self.study),
                self.order
            ),
            format!(
                "With exact member lengths (Newton on the member energies, {} and {} \
                 iterations) the pins are {:.2e} L and {:.2e} L from the curves; for the spiral \
                 (N = {}) this does not fall as h shrinks: the lacing also shortens at second \
                 order in the bending, a kappa^4 energy of the same order as kappa'^2.",
                self.exact[0].truss.iterations,
                self.exact[1].truss.iterations,
                self.exact[0].deviation,
                self.exact[1].deviation,
                table(&self.exact_study)
            ),
        ]
    }
}

/// A panel of one truss, with the continuous curve it approximates.
fn truss_panel(title: &str, t: &Truss, curve: Option<(&[[f64; 2]], &str)>) -> Panel {
    let mut p = view(title);
    p.segments.push(segments(
        t.elastic_members(),
        Color::GREY,
        1.0,
        Some("elastic members"),
    ));
    p.segments.push(segments(
        t.thick_members(),
        Color::BLACK,
        2.0,
        Some("inextensible members"),
    ));
    p.segments.push(segments(
        t.end_members(),
        Color::RED,
        2.0,
        Some("end members"),
    ));
    p.markers
        .push(markers(t.pins.clone(), Color::BLACK, 2.0, None));
    if let Some((c, label)) = curve {
        p.lines
            .push(line(c.to_vec(), Color::BLUE, 1.5, true, Some(label.into())));
    }
    p.legend = curve.is_some();
    p
}

impl Fig1 {
    /// The figure: the unbent truss, the truss bent into an Euler spiral and into a circle.
    pub fn figure(&self) -> Figure {
        let mut spiral = truss_panel(
            "bent: Euler spiral",
            &self.spiral.truss,
            Some((&self.spiral.spiral, "Euler spiral")),
        );
        spiral.lines.push(line(
            self.exact[0].truss.pins.clone(),
            Color::ORANGE,
            1.0,
            false,
            Some("exact member lengths".into()),
        ));
        let mut circle = truss_panel(
            "bent: circle",
            &self.circle.truss,
            Some((&self.circle.spiral, "circle")),
        );
        // the legend of the middle panel says it all, and would hide the circle's end
        circle.legend = false;
        let panels = vec![truss_panel("unbent", &self.straight, None), spiral, circle];
        figure(
            "Fig. 1. Truss forming Euler spiral",
            self.caption(),
            panels,
            3,
            (460, 460),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic gradient of the lacing energy against central differences of the energy.
    #[test]
    fn lacing_gradient_matches_finite_differences() {
        let (h, d) = (0.7, 0.3);
        for (a, b) in [(0.1, -0.05), (-0.3, 0.4), (0.0, 0.0), (1.0, 0.7)] {
            let (_, g) = lacing(h, d, a, b);
            let eps = 1e-6;
            let fa = (lacing(h, d, a + eps, b).0 - lacing(h, d, a - eps, b).0) / (2.0 * eps);
            let fb = (lacing(h, d, a, b + eps).0 - lacing(h, d, a, b - eps).0) / (2.0 * eps);
            assert!(
                (g[0] - fa).abs() < 1e-8 && (g[1] - fb).abs() < 1e-8,
                "{g:?} {fa} {fb}"
            );
        }
        // unbent: both lacings at their rest length
        assert_eq!(lacing(h, d, 0.0, 0.0).0, 0.0);
    }

    /// The lacing stretches by `+-(h d / l0) (a + b)` to first order, so that its tension is the
    /// discrete curvature rate (the paper's eq. 1).
    #[test]
    fn lacing_stretch_is_the_second_difference() {
        let (h, d): (f64, f64) = (1.0, 0.35);
        let l0 = (4.0 * h * h + 4.0 * d * d).sqrt();
        let t = 1e-5;
        // energy of one member pair: 2 * (alpha s)^2 / 2 + O(t^4), alpha = h d / l0
        for (a, b) in [(t, 0.0), (t, t), (t, -t * 0.5)] {
            let e = lacing(h, d, a, b).0;
            let alpha = h * d / l0;
            let expect = alpha * alpha * (a + b) * (a + b);
            assert!(
                (e - expect).abs() < 1e-3 * expect.max(1e-30) + 1e-20,
                "{e} {expect}"
            );
        }
    }
}
