//! Tests of `lath::solve`, the plane boundary value solver, each against independent truth:
//! closed forms (Euler spiral, constant moment, circle), the tabulated reference values of
//! NUMERICS.md (R1-R4, R7), elliptic integrals by the AGM, Gauss-Legendre quadrature, the
//! invariances of the problem (rigid motion, reversal, mirror, scaling), the first and second
//! variation of the energy, and the independent `march` integrator.

use lath::march::{self, MarchCurve};
use lath::solve::{self, ChebCurve, Params};
use lath::{
    End, Energy, Error, MarchProblem, PlaneCurve, PlaneProblem, PlaneState, Solution, N_DERIV,
};
use proptest::prelude::*;
use std::f64::consts::PI;

type Sol = Solution<ChebCurve>;

// ---------------------------------------------------------------------------------------------
// helpers

fn params(tolerance: f64) -> Params {
    Params {
        tolerance,
        ..Params::default()
    }
}

fn run_with(p: &PlaneProblem, prm: &Params) -> Sol {
    match solve::solve(p, prm) {
        Ok(s) => {
            assert!(s.report.converged, "Ok but not converged: {:?}", s.report);
            s
        }
        Err(e) => panic!("solve failed: {e:?}\nproblem: {p:?}"),
    }
}

fn run(p: &PlaneProblem) -> Sol {
    run_with(p, &Params::default())
}

/// `[Some(v0), Some(v1), ..., None, ...]`.
fn curv(v: &[f64]) -> [Option<f64>; N_DERIV] {
    let mut c = [None; N_DERIV];
    for (a, b) in c.iter_mut().zip(v) {
        *a = Some(*b);
    }
    c
}

/// An end clamped in position, angle and the curvature derivatives `k`.
fn clamp(point: [f64; 2], angle: f64, k: &[f64]) -> End {
    End {
        point: Some(point),
        angle: Some(angle),
        curvature: curv(k),
        ..End::default()
    }
}

fn problem(energy: Energy, length: f64, stiffness: f64, start: End, end: End) -> PlaneProblem {
    PlaneProblem {
        length,
        stiffness,
        energy,
        start,
        end,
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn rot(theta: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn max_over<T>(v: &[T], f: impl Fn(&T) -> f64) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(f(x)))
}

/// `(-1)^n`.
fn sgn(n: usize) -> f64 {
    if n % 2 == 0 {
        1.0
    } else {
        -1.0
    }
}

/// The constitutive moment `M / beta` of SPEC §3 from a state's curvature derivatives.
fn constitutive_moment(energy: Energy, st: &PlaneState) -> f64 {
    match energy {
        Energy::Order(n) => sgn(n) * st.curvature[2 * n],
        Energy::DesAlt => -st.curvature[2] + 2.0 * st.curvature[0].powi(3),
    }
}

/// The energy density (without `beta/2`) of SPEC §2 from a state.
fn density(energy: Energy, st: &PlaneState) -> f64 {
    match energy {
        Energy::Order(n) => st.curvature[n] * st.curvature[n],
        Energy::DesAlt => st.curvature[1].powi(2) + st.curvature[0].powi(4),
    }
}

/// Complete elliptic integrals `(K(m), E(m))` of parameter `m = k^2` by the AGM.
fn ellip_ke(m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    let mut sum = 0.5 * m; // sum 2^(j-1) c_j^2, c_0 = sqrt(m)
    let mut pow = 0.5;
    for _ in 0..60 {
        let c = 0.5 * (a - b);
        if c.abs() < 1e-18 {
            break;
        }
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Gauss-Legendre nodes and weights on `[-1, 1]` (Newton on the Legendre polynomial).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut t = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, t);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            let dt = p1 / dp;
            t -= dt;
            if dt.abs() < 1e-16 {
                break;
            }
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

/// Composite Gauss-Legendre rule on `[0, len]`: `panels` panels of `pts` points.
fn composite_gl(len: f64, panels: usize, pts: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = gauss_legendre(pts);
    let h = len / panels as f64;
    let mut s = Vec::new();
    let mut ws = Vec::new();
    for p in 0..panels {
        for (xi, wi) in x.iter().zip(&w) {
            s.push(h * (p as f64 + 0.5 * (xi + 1.0)));
            ws.push(0.5 * h * wi);
        }
    }
    (s, ws)
}

/// The position at `s` of the curve with tangent angle `lam`, starting at `r0`, by composite
/// Gauss-Legendre quadrature of `(cos, sin) lam` (NUMERICS.md: accurate to about 3e-16).
fn integrate_position(lam: impl Fn(f64) -> f64, r0: [f64; 2], s: f64) -> [f64; 2] {
    let (q, w) = composite_gl(s, 32, 10);
    let (mut x, mut y) = (Sum::default(), Sum::default());
    for (si, wi) in q.iter().zip(&w) {
        let (sn, c) = lam(*si).sin_cos();
        x.add(wi * c);
        y.add(wi * sn);
    }
    [r0[0] + x.value(), r0[1] + y.value()]
}

/// Neumaier's compensated sum.
#[derive(Default)]
struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    fn add(&mut self, v: f64) {
        let t = self.s + v;
        if self.s.abs() >= v.abs() {
            self.c += (self.s - t) + v;
        } else {
            self.c += (v - t) + self.s;
        }
        self.s = t;
    }
    fn value(&self) -> f64 {
        self.s + self.c
    }
}

/// A small deterministic generator (splitmix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random well-posed clamped problem (R7): start at the origin with angle `a0` and curvature
/// derivatives `kappa^(j)`, `j < n`; the end at distance 0.3..0.8 L in a random direction.
fn random_clamped(rng: &mut Rng, energy: Energy) -> PlaneProblem {
    let n = energy.order();
    let phi = rng.uniform(-PI, PI);
    let d = rng.uniform(0.3, 0.8);
    let a0 = phi + rng.uniform(-1.0, 1.0);
    let a1 = phi + rng.uniform(-1.0, 1.0);
    let k0: Vec<f64> = (0..n).map(|_| rng.uniform(-1.5, 1.5)).collect();
    let k1: Vec<f64> = (0..n).map(|_| rng.uniform(-1.5, 1.5)).collect();
    problem(
        energy,
        1.0,
        1.0,
        clamp([0.0, 0.0], a0, &k0),
        clamp([d * phi.cos(), d * phi.sin()], a1, &k1),
    )
}

/// The scale of `kappa^(j)` on a curve: its largest value, or `L^-(j+1)`.
fn curvature_scale(sol: &Sol, samples: &[PlaneState], j: usize) -> f64 {
    let l = sol.curve.length();
    max_over(samples, |s| s.curvature[j].abs()) + l.powi(-(j as i32) - 1)
}

/// The scale of the moment on a curve.
fn moment_scale(p: &PlaneProblem, sol: &Sol, samples: &[PlaneState]) -> f64 {
    let n = p.energy.order() as i32;
    let l = p.length;
    max_over(samples, |s| s.moment.abs())
        + sol.force[0].hypot(sol.force[1]) * l
        + p.stiffness / l.powi(2 * n + 1)
}

/// Checks that `sol` meets the conditions of `p` to `tol` (relative to the scales of the
/// solution), read off SPEC §4 and the `End` documentation independently of the solver:
/// prescribed values, applied loads (`-F(0)`, `-M(0)` at the start, `F(L)`, `M(L)` at the end),
/// natural conditions of free quantities, and the paper's mix (a pair given twice releases the
/// natural condition of the lowest free pair).
fn check_conditions(p: &PlaneProblem, sol: &Sol, tol: f64) -> Result<(), String> {
    let n = p.energy.order();
    let l = p.length;
    let beta = p.stiffness;
    let samples = sol.curve.samples(65);
    let fscale = beta / l.powi(2 * n as i32 + 2) + sol.force[0].hypot(sol.force[1]);
    let mscale = moment_scale(p, sol, &samples);
    let mut errors = Vec::new();
    let mut check = |what: String, got: f64, want: f64, scale: f64| {
        let err = (got - want).abs() / (scale + want.abs());
        if !(err <= tol) {
            errors.push(format!("{what}: got {got:e}, want {want:e} (error {err:.2e})"));
        }
    };
    for (name, e, s, side) in [("start", &p.start, 0.0, -1.0), ("end", &p.end, l, 1.0)] {
        let st = sol.curve.eval(s);
        match e.point {
            Some(pt) => {
                for c in 0..2 {
                    check(format!("{name}.point[{c}]"), st.point[c], pt[c], l);
                }
            }
            None => {
                let f = e.force.unwrap_or([0.0, 0.0]);
                for c in 0..2 {
                    check(format!("{name}.force[{c}]"), sol.force[c], side * f[c], fscale);
                }
            }
        }
        // rotational slots: 0 angle, j + 1 kappa^(j), top = 2n + 1 the moment
        let top = 2 * n + 1;
        let mut given = vec![false; top + 1];
        if let Some(a) = e.angle {
            given[0] = true;
            check(format!("{name}.angle"), st.angle, a, 1.0);
        }
        if let Some(m) = e.moment {
            given[top] = true;
            check(format!("{name}.moment"), st.moment, side * m, mscale);
        }
        for (j, c) in e.curvature.iter().enumerate() {
            if let Some(v) = c {
                given[if n == 0 { top } else { j + 1 }] = true;
                let sc = curvature_scale(sol, &samples, j);
                check(format!("{name}.curvature[{j}]"), st.curvature[j], *v, sc);
                if n == 0 {
                    check(format!("{name}.moment (elastica)"), st.moment, beta * v, mscale);
                }
            }
        }
        let mut release = (0..=n).filter(|&i| given[i] && given[top - i]).count();
        for i in 0..=n {
            if given[i] || given[top - i] {
                continue;
            }
            if release > 0 {
                release -= 1;
                continue;
            }
            if i == 0 {
                check(format!("{name}: natural M = 0"), st.moment, 0.0, mscale);
            } else {
                let j = 2 * n - i;
                let sc = curvature_scale(sol, &samples, j);
                check(
                    format!("{name}: natural kappa^({j}) = 0"),
                    st.curvature[j],
                    0.0,
                    sc,
                );
            }
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("; "))
    }
}

/// The largest violation (relative to the moment scale) at `k` samples of the moment identity
/// `M(s) = M(0) - (r(s) - r(0)) x F` and of the constitutive law `M = (-1)^n beta kappa^(2n)`
/// (order n) or `beta (-kappa'' + 2 kappa^3)` (DES-alt).
fn moment_identity_error(p: &PlaneProblem, sol: &Sol, k: usize) -> f64 {
    let samples = sol.curve.samples(k);
    let s0 = &samples[0];
    let scale = moment_scale(p, sol, &samples);
    max_over(&samples, |st| {
        let dr = [st.point[0] - s0.point[0], st.point[1] - s0.point[1]];
        let m_static = s0.moment - cross(dr, sol.force);
        let m_law = p.stiffness * constitutive_moment(p.energy, st);
        (m_static - m_law).abs().max((m_static - st.moment).abs()) / scale
    })
}

/// Largest distance between the curves at `k` matching samples, `b` possibly reversed.
fn curve_distance(a: &impl PlaneCurve, b: &impl PlaneCurve, k: usize, reversed: bool) -> f64 {
    let (la, lb) = (a.length(), b.length());
    (0..k)
        .map(|i| {
            let t = i as f64 / (k - 1) as f64;
            let sb = if reversed { lb * (1.0 - t) } else { lb * t };
            dist(a.eval(la * t).point, b.eval(sb).point)
        })
        .fold(0.0, f64::max)
}

/// The march from a solution's start data: point, angle, `kappa^(j)(0)` for `j < 2n`, force
/// and `M(0)`.
fn march_from(p: &PlaneProblem, sol: &Sol, tol: f64) -> Result<Solution<MarchCurve>, Error> {
    let st = sol.curve.eval(0.0);
    let mut curvature = [0.0; N_DERIV];
    let n = p.energy.order();
    curvature[..2 * n].copy_from_slice(&st.curvature[..2 * n]);
    let mp = MarchProblem {
        length: p.length,
        stiffness: p.stiffness,
        energy: p.energy,
        point: st.point,
        angle: st.angle,
        curvature,
        force: sol.force,
        moment: st.moment,
    };
    march::march(&mp, &march::Params { tolerance: tol })
}

/// R1: the Euler spiral `lambda = 0.1 + 0.5 s + 1.5 s^2`, `L = 1`, from the origin.
const R1_END: [f64; 2] = [0.5639404407930605, 0.6183675279793057];

fn r1_lambda(s: f64) -> f64 {
    0.1 + 0.5 * s + 1.5 * s * s
}

fn r1_clamped() -> PlaneProblem {
    problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.1, &[0.5]),
        clamp(R1_END, 2.1, &[3.5]),
    )
}

/// Asserts that `sol` is the R1 Euler spiral.
fn assert_r1(sol: &Sol, what: &str) {
    let m0 = sol.moment0();
    assert!(
        sol.force[0].abs() < 1e-11 && sol.force[1].abs() < 1e-11 && m0.abs() < 1e-11,
        "{what}: force {:?}, M(0) {m0:e} should vanish",
        sol.force
    );
    assert!(
        (sol.energy - 4.5).abs() < 1e-12,
        "{what}: energy {} != 4.5",
        sol.energy
    );
    for st in sol.curve.samples(41) {
        let s = st.s;
        assert!(
            (st.angle - r1_lambda(s)).abs() < 1e-12,
            "{what}: lambda({s}) = {} != {}",
            st.angle,
            r1_lambda(s)
        );
        assert!(
            (st.curvature[0] - (0.5 + 3.0 * s)).abs() < 1e-11,
            "{what}: kappa({s}) = {}",
            st.curvature[0]
        );
        assert!(
            (st.curvature[1] - 3.0).abs() < 1e-10,
            "{what}: kappa'({s}) = {} != 3",
            st.curvature[1]
        );
        assert!(
            st.curvature[2].abs() < 1e-9,
            "{what}: kappa''({s}) = {}",
            st.curvature[2]
        );
    }
    for s in [0.25, 0.5, 0.8, 1.0] {
        let want = integrate_position(r1_lambda, [0.0, 0.0], s);
        let got = sol.curve.eval(s).point;
        assert!(
            dist(got, want) < 1e-12,
            "{what}: r({s}) = {got:?}, quadrature {want:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 1. R1

#[test]
fn quadrature_reproduces_r1_end_point() {
    // the independent truth used below: quadrature of the analytic tangent angle
    let end = integrate_position(r1_lambda, [0.0, 0.0], 1.0);
    assert!(dist(end, R1_END) < 1e-15, "{end:?}");
    let (k, e) = ellip_ke(0.5);
    assert!((k - 1.854_074_677_301_372).abs() < 1e-14, "K(1/2) = {k}");
    assert!((e - 1.350_643_881_047_675).abs() < 1e-14, "E(1/2) = {e}");
}

#[test]
fn r1_euler_spiral_clamped() {
    let p = r1_clamped();
    let sol = run(&p);
    assert_r1(&sol, "clamped");
    check_conditions(&p, &sol, 1e-12).unwrap();
}

#[test]
fn r1_euler_spiral_other_end_mixes() {
    // end free (force 0, moment 0) with the curvature rate given
    let mut p = r1_clamped();
    p.end = End {
        curvature: [None, Some(3.0), None, None, None, None, None, None, None],
        ..End::default()
    };
    let sol = run(&p);
    assert_r1(&sol, "free end, curvature rate 3");
    check_conditions(&p, &sol, 1e-12).unwrap();

    // start: point, angle and curvature rate; end free with the curvature given
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        End {
            point: Some([0.0, 0.0]),
            angle: Some(0.1),
            curvature: [None, Some(3.0), None, None, None, None, None, None, None],
            ..End::default()
        },
        End {
            curvature: curv(&[3.5]),
            ..End::default()
        },
    );
    let sol = run(&p);
    assert_r1(&sol, "start rate, end free with curvature 3.5");
    check_conditions(&p, &sol, 1e-12).unwrap();

    // both ends free in position, applied force 0: the start is put at the origin (gauge)
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        End {
            angle: Some(0.1),
            curvature: curv(&[0.5]),
            ..End::default()
        },
        End {
            curvature: [None, Some(3.0), None, None, None, None, None, None, None],
            ..End::default()
        },
    );
    let sol = run(&p);
    assert_r1(&sol, "both ends free");
}

// ---------------------------------------------------------------------------------------------
// 2. R3: post-buckling, symmetric branch

/// `lambda = kappa = 0` at both ends, start at the origin, end at `(d L, 0)`.
fn r3(d: f64, length: f64, stiffness: f64) -> PlaneProblem {
    problem(
        Energy::DES,
        length,
        stiffness,
        clamp([0.0, 0.0], 0.0, &[0.0]),
        clamp([d * length, 0.0], 0.0, &[0.0]),
    )
}

/// `(d, P L^4/beta, |M0| L^3/beta, |y(L/2)|/L)`.
const R3_TABLE: [[f64; 4]; 4] = [
    [0.999, 3805.6800131, 43.3628267, 0.0192234700],
    [0.9, 4032.6524074, 443.4478628, 0.1854378071],
    [0.5, 5407.9201640, 1112.2703874, 0.3459473241],
    [0.3, 6640.2319865, 1428.9562007, 0.3612279307],
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn r3_post_buckling_table() {
    for (length, beta) in [(1.0, 1.0), (2.0, 3.0)] {
        for [d, p_ref, m_ref, y_ref] in R3_TABLE {
            let p = r3(d, length, beta);
            let sol = run(&p);
            let pl = -sol.force[0] * length.powi(4) / beta;
            let ml = sol.moment0().abs() * length.powi(3) / beta;
            let yl = sol.curve.eval(0.5 * length).point[1].abs() / length;
            eprintln!(
                "R3 d = {d}, L = {length}, beta = {beta}: P {pl:.10} M0 {ml:.10} y {yl:.12} \
                 ({} nodes)",
                sol.report.nodes
            );
            assert!(rel(pl, p_ref) < 1e-7, "d = {d}, L = {length}: P = {pl}");
            assert!(rel(ml, m_ref) < 1e-7, "d = {d}, L = {length}: M0 = {ml}");
            assert!(rel(yl, y_ref) < 1e-7, "d = {d}, L = {length}: y(L/2) = {yl}");
            // symmetric branch: no transverse force, the moment at the ends equal
            assert!(
                sol.force[1].abs() < 1e-9 * sol.force[0].abs(),
                "Fy = {}",
                sol.force[1]
            );
            let m1 = sol.curve.eval(length).moment;
            assert!(
                (m1 - sol.moment0()).abs() < 1e-8 * sol.moment0().abs(),
                "M(L) = {m1}, M(0) = {}",
                sol.moment0()
            );
            check_conditions(&p, &sol, 1e-10).unwrap();
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3. R2: linearised buckling

/// The root of `cos m cosh m = 1` in `[a, b]` by bisection.
fn beam_root(mut a: f64, mut b: f64) -> f64 {
    let g = |m: f64| m.cos() - 1.0 / m.cosh();
    assert!(g(a) * g(b) < 0.0);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if g(a) * g(c) <= 0.0 {
            b = c;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Start clamped at the origin, end at angle 0 and curvature 0, free in position under the
/// applied force `(-p, 0)`.
fn r2_force_controlled(p: f64) -> PlaneProblem {
    problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.0, &[0.0]),
        End {
            force: Some([-p, 0.0]),
            angle: Some(0.0),
            curvature: curv(&[0.0]),
            ..End::default()
        },
    )
}

#[test]
fn r2_roots() {
    // roots by mpmath (30 digits): 4.73004074486270402602, 7.85320462409583755648 (NUMERICS.md
    // quotes m to 13 digits, off by 1e-13 and 3e-13; its P values agree)
    let m1 = beam_root(4.5, 5.0);
    let m2 = beam_root(7.5, 8.2);
    assert!((m1 - 4.730_040_744_862_704).abs() < 1e-14, "{m1}");
    assert!((m2 - 7.853_204_624_095_838).abs() < 1e-14, "{m2}");
    assert!(rel(m1.powi(4), 500.56390174) < 1e-10);
    assert!(rel(m2.powi(4), 3803.53708050) < 1e-10);
}

#[test]
fn r2_force_controlled_below_critical_is_straight() {
    let p1 = beam_root(4.5, 5.0).powi(4);
    let pr = r2_force_controlled(0.98 * p1);
    let sol = run(&pr);
    let ymax = max_over(&sol.curve.samples(101), |s| s.point[1].abs());
    assert!(ymax < 1e-9, "max |y| = {ymax}");
    assert!((sol.force[0] + 0.98 * p1).abs() < 1e-9 * p1, "{:?}", sol.force);
    assert!(sol.energy.abs() < 1e-12, "energy {}", sol.energy);
    let end = sol.curve.eval(1.0).point;
    assert!(dist(end, [1.0, 0.0]) < 1e-10, "end {end:?}");
    check_conditions(&pr, &sol, 1e-10).unwrap();
}

#[test]
fn r2_force_controlled_above_critical_buckles() {
    let p1 = beam_root(4.5, 5.0).powi(4);
    let load = 1.02 * p1;
    let pr = r2_force_controlled(load);
    let sol = run(&pr);
    let samples = sol.curve.samples(101);
    let ymax = max_over(&samples, |s| s.point[1].abs());
    eprintln!(
        "R2 1.02 P1: max |y| = {ymax:.6}, energy {:.6}, notes {:?}",
        sol.energy, sol.report.notes
    );
    assert!(ymax > 1e-3, "not buckled: max |y| = {ymax}");
    assert!(
        (sol.force[0] + load).abs() < 1e-9 * load && sol.force[1].abs() < 1e-9 * load,
        "force {:?}",
        sol.force
    );
    check_conditions(&pr, &sol, 1e-10).unwrap();
    // potential energy U - F.r(L): the straight curve (U = 0, x(L) = 1) has P; the buckled
    // one must be lower
    let x1 = sol.curve.eval(1.0).point[0];
    let potential = sol.energy + load * x1;
    assert!(
        potential < load * (1.0 - 1e-6),
        "buckled potential {potential} not below the straight {load}"
    );
}

#[test]
fn r2_transverse_end_fixed_limit() {
    let p_fixed = beam_root(7.5, 8.2).powi(4);
    let mut last = f64::INFINITY;
    for d in [1.0 - 1e-3, 1.0 - 1e-4, 1.0 - 1e-6] {
        let pr = r3(d, 1.0, 1.0);
        let sol = run(&pr);
        let p = -sol.force[0];
        let err = rel(p, p_fixed);
        eprintln!("R2 fixed end, d = 1 - {:.0e}: P = {p:.8}, error {err:.2e}", 1.0 - d);
        assert!(err < last, "P does not approach the limit: {p}");
        last = err;
        check_conditions(&pr, &sol, 1e-10).unwrap();
    }
    assert!(last < 1e-4, "d = 1 - 1e-6: relative error {last}");
}

// ---------------------------------------------------------------------------------------------
// 4. R4: elastica pinned-pinned

#[test]
fn r4_elastica_pinned_pinned() {
    for (alpha_deg, ratio, chord_ref, defl_ref) in [
        (30.0f64, 1.035121, 0.9324321554, 0.1619499674),
        (90.0, 1.393204, 0.4569465810, 0.3813798818),
    ] {
        let alpha = alpha_deg.to_radians();
        let k = (alpha / 2.0).sin();
        let (kk, ee) = ellip_ke(k * k);
        let chord = 2.0 * ee / kk - 1.0;
        let p_ref = 4.0 * kk * kk;
        let defl = k / kk;
        // the AGM values reproduce the table
        assert!((chord - chord_ref).abs() < 1e-10, "chord {chord}");
        assert!((defl - defl_ref).abs() < 1e-10, "deflection {defl}");
        assert!((p_ref / (PI * PI) - ratio).abs() < 1e-6, "P ratio");
        for (length, beta) in [(1.0, 1.0), (2.0, 0.5)] {
            let pr = problem(
                Energy::ELASTICA,
                length,
                beta,
                End {
                    point: Some([0.0, 0.0]),
                    ..End::default()
                },
                End {
                    point: Some([chord * length, 0.0]),
                    ..End::default()
                },
            );
            let sol = run(&pr);
            let p = -sol.force[0] * length * length / beta;
            let y = sol.curve.eval(0.5 * length).point[1].abs() / length;
            let a0 = sol.curve.eval(0.0).angle.abs();
            eprintln!("R4 {alpha_deg} deg, L = {length}: P/P_E = {:.9}", p / PI / PI);
            assert!(rel(p, p_ref) < 1e-8, "{alpha_deg} deg: P = {p}, want {p_ref}");
            assert!(
                (y - defl).abs() < 1e-8,
                "{alpha_deg} deg: deflection {y}, want {defl}"
            );
            assert!((a0 - alpha).abs() < 1e-8, "end slope {a0}, want {alpha}");
            assert!(sol.force[1].abs() < 1e-8 * p_ref, "Fy {}", sol.force[1]);
            check_conditions(&pr, &sol, 1e-10).unwrap();
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. R7: invariants on random clamped problems

/// Maps an end's data: point, angle and `kappa^(j)` values.
fn map_end(
    e: &End,
    point: impl Fn([f64; 2]) -> [f64; 2],
    angle: impl Fn(f64) -> f64,
    curvature: impl Fn(usize, f64) -> f64,
) -> End {
    let mut out = *e;
    out.point = e.point.map(&point);
    out.angle = e.angle.map(&angle);
    for (j, c) in out.curvature.iter_mut().enumerate() {
        *c = c.map(|v| curvature(j, v));
    }
    out
}

const INVARIANT_ENERGIES: [Energy; 3] = [
    Energy::ELASTICA,
    Energy::DES,
    Energy::DesAlt,
];

/// `count` random clamped problems of each energy in `energies`.
fn random_problems(seed: u64, energies: &[Energy], count: usize) -> Vec<PlaneProblem> {
    let mut rng = Rng(seed);
    energies
        .iter()
        .flat_map(|&e| (0..count).map(|_| random_clamped(&mut rng, e)).collect::<Vec<_>>())
        .collect()
}

fn force_close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    dist(a, b) <= tol * (1.0 + a[0].hypot(a[1]))
}

#[test]
fn r7_rigid_motion() {
    let mut rng = Rng(7);
    for p in random_problems(11, &INVARIANT_ENERGIES, 3) {
        let sol = run(&p);
        check_conditions(&p, &sol, 1e-10).unwrap();
        let theta = rng.uniform(-PI, PI);
        let t = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let motion = |q: [f64; 2]| {
            let r = rot(theta, q);
            [r[0] + t[0], r[1] + t[1]]
        };
        let mut q = p;
        q.start = map_end(&p.start, motion, |a| a + theta, |_, v| v);
        q.end = map_end(&p.end, motion, |a| a + theta, |_, v| v);
        let moved = run(&q);
        let what = format!("{} theta {theta}, t {t:?}: {p:?}", p.energy.name());
        assert!(
            rel(moved.energy, sol.energy) < 1e-10,
            "{what}: energy {} vs {}",
            moved.energy,
            sol.energy
        );
        assert!(
            force_close(moved.force, rot(theta, sol.force), 1e-9),
            "{what}: force {:?} vs rotated {:?}",
            moved.force,
            rot(theta, sol.force)
        );
        let a = sol.curve.samples(33);
        let b = moved.curve.samples(33);
        for (sa, sb) in a.iter().zip(&b) {
            assert!(
                dist(motion(sa.point), sb.point) < 1e-9,
                "{what}: s = {}: {:?} vs {:?}",
                sa.s,
                motion(sa.point),
                sb.point
            );
            assert!((sa.angle + theta - sb.angle).abs() < 1e-9, "{what}: angle");
        }
    }
}

#[test]
fn r7_reversal() {
    for p in random_problems(12, &INVARIANT_ENERGIES, 3) {
        let sol = run(&p);
        // s -> L - s: lambda -> lambda + pi, kappa^(j) -> (-1)^(j+1) kappa^(j)
        let flip = |_: usize, v: f64| v;
        let _ = flip;
        let mut q = p;
        q.start = map_end(&p.end, |x| x, |a| a + PI, |j, v| -sgn(j) * v);
        q.end = map_end(&p.start, |x| x, |a| a + PI, |j, v| -sgn(j) * v);
        let rev = run(&q);
        let what = format!("{}: {p:?}", p.energy.name());
        assert!(
            rel(rev.energy, sol.energy) < 1e-10,
            "{what}: energy {} reversed {}",
            sol.energy,
            rev.energy
        );
        let d = curve_distance(&sol.curve, &rev.curve, 33, true);
        assert!(d < 1e-9, "{what}: reversed curve differs by {d:e}");
        // the internal force is the action across a cut: reversing swaps the sides
        assert!(
            force_close(rev.force, [-sol.force[0], -sol.force[1]], 1e-9),
            "{what}: force {:?}, reversed {:?}",
            sol.force,
            rev.force
        );
        for st in sol.curve.samples(9) {
            let sr = rev.curve.eval(p.length - st.s);
            let n = p.energy.order();
            for j in 0..=2 * n {
                let sc = 1.0 + st.curvature[j].abs();
                assert!(
                    (sr.curvature[j] + sgn(j) * st.curvature[j]).abs() < 1e-8 * sc,
                    "{what}: kappa^({j})"
                );
            }
            assert!((sr.moment + st.moment).abs() < 1e-8 * (1.0 + st.moment.abs()));
        }
    }
}

#[test]
fn r7_mirror() {
    for p in random_problems(13, &INVARIANT_ENERGIES, 3) {
        let sol = run(&p);
        let mut q = p;
        let m = |x: [f64; 2]| [x[0], -x[1]];
        q.start = map_end(&p.start, m, |a| -a, |_, v| -v);
        q.end = map_end(&p.end, m, |a| -a, |_, v| -v);
        let mir = run(&q);
        let what = format!("{}: {p:?}", p.energy.name());
        assert!(
            rel(mir.energy, sol.energy) < 1e-10,
            "{what}: energy {} mirrored {}",
            sol.energy,
            mir.energy
        );
        assert!(
            force_close(mir.force, [sol.force[0], -sol.force[1]], 1e-9),
            "{what}: force {:?}, mirrored {:?}",
            sol.force,
            mir.force
        );
        for (a, b) in sol.curve.samples(33).iter().zip(&mir.curve.samples(33)) {
            assert!(dist(m(a.point), b.point) < 1e-9, "{what}: point at {}", a.s);
            assert!((a.angle + b.angle).abs() < 1e-9, "{what}: angle at {}", a.s);
            assert!((a.moment + b.moment).abs() < 1e-8 * (1.0 + a.moment.abs()));
        }
    }
}

#[test]
fn r7_scaling() {
    for p in random_problems(14, &[Energy::ELASTICA, Energy::DES], 3) {
        let sol = run(&p);
        let n = p.energy.order() as i32;
        for c in [0.37, 2.5] {
            let mut q = p;
            q.length *= c;
            let sc = |x: [f64; 2]| [c * x[0], c * x[1]];
            q.start = map_end(&p.start, sc, |a| a, |j, v| v / c.powi(j as i32 + 1));
            q.end = map_end(&p.end, sc, |a| a, |j, v| v / c.powi(j as i32 + 1));
            let big = run(&q);
            let what = format!("{} c = {c}: {p:?}", p.energy.name());
            let e_want = sol.energy * c.powi(-1 - 2 * n);
            assert!(
                rel(big.energy, e_want) < 1e-10,
                "{what}: energy {} want {e_want}",
                big.energy
            );
            let f_want = [
                sol.force[0] * c.powi(-2 - 2 * n),
                sol.force[1] * c.powi(-2 - 2 * n),
            ];
            assert!(
                dist(big.force, f_want) < 1e-9 * (f_want[0].hypot(f_want[1]) + c.powi(-2 - 2 * n)),
                "{what}: force {:?} want {f_want:?}",
                big.force
            );
            let d = (0..33)
                .map(|i| {
                    let s = p.length * i as f64 / 32.0;
                    dist(sc(sol.curve.eval(s).point), big.curve.eval(c * s).point)
                })
                .fold(0.0, f64::max);
            assert!(d < 1e-9 * c, "{what}: scaled curve differs by {d:e}");
        }
    }
}

#[test]
fn r7_energy_gradient_is_end_force() {
    let prm = params(1e-13);
    let h = 1e-6;
    for p in random_problems(15, &INVARIANT_ENERGIES, 2) {
        let sol = run_with(&p, &prm);
        let p1 = p.end.point.unwrap();
        let mut grad = [0.0; 2];
        for (c, g) in grad.iter_mut().enumerate() {
            let mut e = [0.0; 2];
            for (k, sg) in [1.0, -1.0].iter().enumerate() {
                let mut q = p;
                let mut pt = p1;
                pt[c] += sg * h;
                q.end.point = Some(pt);
                e[k] = run_with(&q, &prm).energy;
            }
            *g = (e[0] - e[1]) / (2.0 * h);
        }
        let what = format!("{}: {p:?}", p.energy.name());
        eprintln!("dE/dr1 {grad:?}, F {:?}", sol.force);
        assert!(
            dist(grad, sol.force) < 1e-5 * (1.0 + sol.force[0].hypot(sol.force[1])),
            "{what}: dE/dr(L) = {grad:?}, F = {:?}",
            sol.force
        );
    }
}

#[test]
fn r7_hamiltonian_constant_des() {
    for p in random_problems(16, &[Energy::DES], 6)
        .into_iter()
        .chain([r3(0.5, 1.0, 1.0), r1_clamped()])
    {
        let sol = run(&p);
        let beta = p.stiffness;
        let samples = sol.curve.samples(65);
        let h: Vec<f64> = samples
            .iter()
            .map(|st| {
                let t = st.tangent();
                beta * (0.5 * st.curvature[1].powi(2) - st.curvature[0] * st.curvature[2])
                    + sol.force[0] * t[0]
                    + sol.force[1] * t[1]
            })
            .collect();
        let scale = max_over(&samples, |st| {
            beta * (st.curvature[1].powi(2) + (st.curvature[0] * st.curvature[2]).abs())
        }) + sol.force[0].hypot(sol.force[1]);
        let spread = max_over(&h, |v| (v - h[0]).abs());
        assert!(
            spread < 1e-8 * scale,
            "H varies by {spread:e} (scale {scale:e}) on {p:?}"
        );
    }
}

#[test]
fn r7_moment_identity() {
    for p in random_problems(17, &INVARIANT_ENERGIES, 3)
        .into_iter()
        .chain([r3(0.3, 1.0, 1.0)])
    {
        let sol = run(&p);
        let err = moment_identity_error(&p, &sol, 65);
        assert!(err < 1e-10, "{}: moment identity error {err:e} on {p:?}", p.energy.name());
        // and M = -beta kappa'' for DES, the law read directly
        if p.energy == Energy::DES {
            for st in sol.curve.samples(17) {
                assert!((st.moment + p.stiffness * st.curvature[2]).abs() < 1e-12 * (1.0 + st.moment.abs()));
            }
        }
    }
}
