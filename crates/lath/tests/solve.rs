//! Tests of `lath::plane::bvp::solve`, the plane boundary value solver, each against independent truth:
//! closed forms (Euler spiral, constant moment, circle), the tabulated reference values of
//! docs/mathematics.md §9 (R1-R4, R7), elliptic integrals by the AGM, Gauss-Legendre quadrature,
//! the invariances of the problem (rigid motion, reversal, mirror, scaling), the first and second
//! variation of the energy, and the independent `march` integrator.

use lath::plane::bvp::{self, ChebCurve, Params};
use lath::plane::march::{self, MarchCurve};
use lath::plane::PlaneSolution as Solution;
use lath::{End, Energy, Error, MarchProblem, PlaneCurve, PlaneProblem, PlaneState, N_DERIV};
use proptest::prelude::*;
use std::f64::consts::PI;

type Sol = Solution<ChebCurve>;

// ---------------------------------------------------------------------------------------------
// helpers

fn params(tolerance: f64) -> Params {
    Params::default().with_tolerance(tolerance)
}

fn run_with(p: &PlaneProblem, prm: &Params) -> Sol {
    match bvp::solve(p, prm) {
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
    if n.is_multiple_of(2) {
        1.0
    } else {
        -1.0
    }
}

/// The constitutive moment `M / beta` of docs/mathematics.md §4 from a state's curvature
/// derivatives.
fn constitutive_moment(energy: Energy, st: &PlaneState) -> f64 {
    match energy {
        Energy::Order(n) => sgn(n) * st.curvature[2 * n],
        Energy::DesAlt => -st.curvature[2] + 2.0 * st.curvature[0].powi(3),
    }
}

/// The energy density (without `beta/2`) of docs/mathematics.md §2 from a state.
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
/// Gauss-Legendre quadrature of `(cos, sin) lam` (accurate to about 3e-16 on pieces turning by
/// at most about 1 rad).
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
/// solution), read off docs/mathematics.md §5 and the `End` documentation independently of the
/// solver: prescribed values, applied loads (`-F(0)`, `-M(0)` at the start, `F(L)`, `M(L)` at the
/// end), natural conditions of free quantities, and the paper's mix (a pair given twice releases
/// the natural condition of the lowest free pair).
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
        if err.is_nan() || err > tol {
            errors.push(format!(
                "{what}: got {got:e}, want {want:e} (error {err:.2e})"
            ));
        }
    };
    for (name, e, s, side) in [("start", &p.start, 0.0, -1.0), ("end", &p.end, l, 1.0)] {
        let st = sol.curve.eval(s);
        match e.point {
            Some(pt) => {
                for (c, (got, want)) in st.point.iter().zip(pt).enumerate() {
                    check(format!("{name}.point[{c}]"), *got, want, l);
                }
            }
            None => {
                let f = e.force.unwrap_or([0.0, 0.0]);
                for (c, (got, want)) in sol.force.iter().zip(f).enumerate() {
                    check(format!("{name}.force[{c}]"), *got, side * want, fscale);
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
                    check(
                        format!("{name}.moment (elastica)"),
                        st.moment,
                        beta * v,
                        mscale,
                    );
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
    march::march(&mp, &march::Params::default().with_tolerance(tol))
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
            assert!(
                rel(yl, y_ref) < 1e-7,
                "d = {d}, L = {length}: y(L/2) = {yl}"
            );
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
    // roots by mpmath (30 digits): 4.73004074486270402602, 7.85320462409583755648 (R2 in
    // docs/mathematics.md §9 quotes m to 16 digits and P = m^4 to 8 decimals)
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
    assert!(
        (sol.force[0] + 0.98 * p1).abs() < 1e-9 * p1,
        "{:?}",
        sol.force
    );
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
        eprintln!(
            "R2 fixed end, d = 1 - {:.0e}: P = {p:.8}, error {err:.2e}",
            1.0 - d
        );
        assert!(err < last, "P does not approach the limit: {p}");
        last = err;
        check_conditions(&pr, &sol, 1e-10).unwrap();
    }
    assert!(last < 1e-4, "d = 1 - 1e-6: relative error {last}");
}

// ---------------------------------------------------------------------------------------------
// 4. R4: elastica pinned-pinned (points fixed, angles free: kappa = 0 at the ends)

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
            assert!(
                rel(p, p_ref) < 1e-8,
                "{alpha_deg} deg: P = {p}, want {p_ref}"
            );
            assert!(
                (y - defl).abs() < 1e-8,
                "{alpha_deg} deg: deflection {y}, want {defl}"
            );
            assert!((a0 - alpha).abs() < 1e-8, "end slope {a0}, want {alpha}");
            assert!(sol.force[1].abs() < 1e-8 * p_ref, "Fy {}", sol.force[1]);
            check_conditions(&pr, &sol, 1e-10).unwrap();
            assert_local_minimum(&pr, &sol, 0, Hold::Point);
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

const INVARIANT_ENERGIES: [Energy; 3] = [Energy::ELASTICA, Energy::DES, Energy::DesAlt];

/// `count` random clamped problems of each energy in `energies`.
fn random_problems(seed: u64, energies: &[Energy], count: usize) -> Vec<PlaneProblem> {
    let mut rng = Rng(seed);
    energies
        .iter()
        .flat_map(|&e| {
            (0..count)
                .map(|_| random_clamped(&mut rng, e))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// `v` and the order-2 problems near a force-free curve (random clamped order-2 problems fail,
/// see `orders_2_3_random_clamped`).
fn with_order2(mut v: Vec<PlaneProblem>) -> Vec<PlaneProblem> {
    v.extend(order2_near_force_free());
    v
}

fn force_close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    dist(a, b) <= tol * (1.0 + a[0].hypot(a[1]))
}

#[test]
fn r7_rigid_motion() {
    let mut rng = Rng(7);
    for p in with_order2(random_problems(11, &INVARIANT_ENERGIES, 3)) {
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
    for p in with_order2(random_problems(12, &INVARIANT_ENERGIES, 3)) {
        let sol = run(&p);
        // s -> L - s: lambda -> lambda + pi, kappa^(j) -> (-1)^(j+1) kappa^(j)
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
    for p in with_order2(random_problems(13, &INVARIANT_ENERGIES, 3)) {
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
    for p in with_order2(random_problems(14, &[Energy::ELASTICA, Energy::DES], 3)) {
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
    for p in with_order2(random_problems(15, &INVARIANT_ENERGIES, 2)) {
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
    for p in with_order2(random_problems(17, &INVARIANT_ENERGIES, 3))
        .into_iter()
        .chain([r3(0.3, 1.0, 1.0)])
    {
        let sol = run(&p);
        let err = moment_identity_error(&p, &sol, 65);
        assert!(
            err < 1e-10,
            "{}: moment identity error {err:e} on {p:?}",
            p.energy.name()
        );
        // and M = -beta kappa'' for DES, the law read directly
        if p.energy == Energy::DES {
            for st in sol.curve.samples(17) {
                assert!(
                    (st.moment + p.stiffness * st.curvature[2]).abs()
                        < 1e-12 * (1.0 + st.moment.abs())
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// polynomials in sigma = s / L (test shapes and force-free solutions)

fn poly_eval(a: &[f64], x: f64) -> f64 {
    a.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

fn poly_der(a: &[f64]) -> Vec<f64> {
    a.iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| k as f64 * c)
        .collect()
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The `k`-th derivative of a polynomial.
fn poly_der_k(a: &[f64], k: usize) -> Vec<f64> {
    let mut d = a.to_vec();
    for _ in 0..k {
        d = poly_der(&d);
        if d.is_empty() {
            d.push(0.0);
        }
    }
    d
}

/// A clamped problem (`L = beta = 1`) whose data are those of the tangent angle
/// `lambda(s) = sum a_k s^k` of degree `2n + 1` (order `n`), with the end point moved by
/// `offset`. With `offset = 0` the solution is that polynomial itself: `lambda^(2n+2) = 0` is the
/// equilibrium with `F = 0` (and constant `M`).
fn polynomial_problem(energy: Energy, a: &[f64], offset: [f64; 2]) -> PlaneProblem {
    let n = energy.order();
    assert_eq!(a.len(), 2 * n + 2);
    let end = integrate_position(|s| poly_eval(a, s), [0.0, 0.0], 1.0);
    let k = |s: f64| -> Vec<f64> {
        (0..n)
            .map(|j| poly_eval(&poly_der_k(a, j + 1), s))
            .collect()
    };
    problem(
        energy,
        1.0,
        1.0,
        clamp([0.0, 0.0], a[0], &k(0.0)),
        clamp(
            [end[0] + offset[0], end[1] + offset[1]],
            poly_eval(a, 1.0),
            &k(1.0),
        ),
    )
}

/// Tangent-angle polynomials with plenty of bending, for orders 0..=3.
fn test_polynomial(n: usize) -> Vec<f64> {
    [0.2, 1.3, -0.9, 2.1, -1.4, 0.6, 0.5, -0.4][..2 * n + 2].to_vec()
}

// ---------------------------------------------------------------------------------------------
// 8. orders 2, 3 and DES-alt

#[test]
fn orders_2_3_force_free_polynomial() {
    for n in [1usize, 2, 3] {
        let a = test_polynomial(n);
        let p = polynomial_problem(Energy::Order(n), &a, [0.0, 0.0]);
        let sol = run(&p);
        check_conditions(&p, &sol, 1e-10).unwrap();
        let err = moment_identity_error(&p, &sol, 65);
        assert!(err < 1e-10, "order {n}: moment identity error {err:e}");
        for st in sol.curve.samples(33) {
            let want = poly_eval(&a, st.s);
            assert!(
                (st.angle - want).abs() < 1e-10,
                "order {n}: lambda({}) = {}, want {want}",
                st.s,
                st.angle
            );
            for j in 0..=2 * n {
                let want = poly_eval(&poly_der_k(&a, j + 1), st.s);
                assert!(
                    (st.curvature[j] - want).abs() < 1e-8 * (1.0 + want.abs()),
                    "order {n}: kappa^({j})({}) = {}, want {want}",
                    st.s,
                    st.curvature[j]
                );
            }
        }
        // the energy of the polynomial, by quadrature of (kappa^(n))^2 = (lambda^(n+1))^2
        let (q, w) = composite_gl(1.0, 8, 10);
        let dn = poly_der_k(&a, n + 1);
        let e: f64 = q
            .iter()
            .zip(&w)
            .map(|(s, w)| 0.5 * w * poly_eval(&dn, *s).powi(2))
            .sum();
        assert!(
            rel(sol.energy, e) < 1e-11,
            "order {n}: energy {} want {e}",
            sol.energy
        );
        // no force: the solver's force is as small as the end point is sensitive to it
        let m = sol.moment0();
        let m_want = sgn(n) * poly_eval(&poly_der_k(&a, 2 * n + 1), 0.0);
        assert!(
            (m - m_want).abs() < 1e-8 * m_want.abs(),
            "order {n}: M0 {m}"
        );
        eprintln!("order {n} force-free: F = {:?}", sol.force);
        assert!(
            sol.force[0].hypot(sol.force[1]) < 1e-2,
            "order {n}: F = {:?}",
            sol.force
        );
    }
}

/// Order 2 near a force-free curve (the solver's direct Newton reaches these).
fn order2_near_force_free() -> Vec<PlaneProblem> {
    let a = test_polynomial(2);
    [[1e-3, -5e-4], [-1e-2, 5e-3], [3e-3, 4e-3]]
        .iter()
        .map(|&o| polynomial_problem(Energy::Order(2), &a, o))
        .collect()
}

#[test]
fn order_2_near_force_free_conditions_and_moment_law() {
    for p in order2_near_force_free() {
        let sol = run(&p);
        assert!(
            sol.force[0].hypot(sol.force[1]) > 1.0,
            "loaded: {:?}",
            sol.force
        );
        check_conditions(&p, &sol, 1e-10).unwrap();
        let err = moment_identity_error(&p, &sol, 65);
        assert!(err < 1e-10, "moment identity error {err:e} on {p:?}");
    }
}

#[test]
fn des_alt_clamped_conditions_and_moment_law() {
    for p in random_problems(21, &[Energy::DesAlt], 6) {
        let sol = run(&p);
        check_conditions(&p, &sol, 1e-10).unwrap();
        let err = moment_identity_error(&p, &sol, 65);
        assert!(err < 1e-10, "moment identity error {err:e} on {p:?}");
        // the energy by independent quadrature of kappa'^2 + kappa^4
        let (q, w) = composite_gl(1.0, 16, 10);
        let e: f64 = q
            .iter()
            .zip(&w)
            .map(|(s, w)| 0.5 * w * density(p.energy, &sol.curve.eval(*s)))
            .sum();
        assert!(
            rel(sol.energy, e) < 1e-10,
            "energy {} quadrature {e}",
            sol.energy
        );
    }
}

#[test]
fn orders_2_3_random_clamped() {
    let mut failures = Vec::new();
    for p in random_problems(22, &[Energy::Order(2), Energy::Order(3)], 4)
        .into_iter()
        .chain([
            polynomial_problem(Energy::Order(3), &test_polynomial(3), [1e-4, 0.0]),
            polynomial_problem(Energy::Order(2), &test_polynomial(2), [-0.05, -0.02]),
            r3(0.9, 1.0, 1.0),
        ])
    {
        let mut p = p;
        if p.energy == Energy::DES {
            // R3 with order 2: lambda = kappa = kappa' = 0 at both ends
            p.energy = Energy::Order(2);
            p.start.curvature[1] = Some(0.0);
            p.end.curvature[1] = Some(0.0);
        }
        match bvp::solve(&p, &Params::default()) {
            Ok(sol) => {
                if let Err(e) = check_conditions(&p, &sol, 1e-10) {
                    failures.push(format!("{p:?}: {e}"));
                }
            }
            Err(e) => failures.push(format!("{p:?}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// 6. the energy is a minimum: admissible perturbations

/// The solution sampled at the nodes of a composite Gauss-Legendre rule.
struct Sampled {
    s: Vec<f64>,
    w: Vec<f64>,
    st: Vec<PlaneState>,
}

fn sampled(sol: &Sol) -> Sampled {
    let (s, w) = composite_gl(sol.curve.length(), 24, 10);
    let st = s.iter().map(|&s| sol.curve.eval(s)).collect();
    Sampled { s, w, st }
}

/// How a perturbed curve is held at the end.
#[derive(Clone, Copy, PartialEq)]
enum Hold {
    /// The end point is kept (two shape functions adjust it).
    Point,
    /// The end carries the applied force `F`: the potential is `U - F . r(L)`.
    Force([f64; 2]),
}

/// The potential energy of `lambda + eps phi + a psi1 + b psi2`, the shapes `sigma^r (1 -
/// sigma)^r q(sigma)` vanishing with their first `r - 1` derivatives at both ends (so that the
/// angle and curvature derivatives prescribed there are kept); with `Hold::Point`, `a, b` are
/// found by Newton so that the end point stays where the unperturbed curve (under the same
/// quadrature) ends. Returns `None` if that Newton fails.
fn perturbed_potential(
    energy: Energy,
    beta: f64,
    smp: &Sampled,
    r: usize,
    phi: &[f64],
    eps: f64,
    hold: Hold,
) -> Option<f64> {
    let len: f64 = smp.w.iter().sum();
    let mut base = vec![1.0];
    for _ in 0..r {
        base = poly_mul(&base, &[0.0, 1.0]);
        base = poly_mul(&base, &[1.0, -1.0]);
    }
    let shapes = [
        poly_mul(&base, phi),
        base.clone(),
        poly_mul(&base, &[0.0, 1.0]),
    ];
    let n = energy.order();
    // derivatives d^k/ds^k of each shape at the nodes, k <= n + 1
    let ders: Vec<Vec<Vec<f64>>> = shapes
        .iter()
        .map(|q| {
            (0..=n + 1)
                .map(|k| {
                    let d = poly_der_k(q, k);
                    smp.s
                        .iter()
                        .map(|s| poly_eval(&d, s / len) / len.powi(k as i32))
                        .collect()
                })
                .collect()
        })
        .collect();
    let angle = |c: [f64; 3], i: usize| -> f64 {
        smp.st[i].angle + (0..3).map(|j| c[j] * ders[j][0][i]).sum::<f64>()
    };
    let end_of = |c: [f64; 3]| -> [f64; 2] {
        let mut r = [0.0; 2];
        for i in 0..smp.s.len() {
            let (sn, cs) = angle(c, i).sin_cos();
            r[0] += smp.w[i] * cs;
            r[1] += smp.w[i] * sn;
        }
        r
    };
    let target = end_of([0.0; 3]);
    let mut c = [eps, 0.0, 0.0];
    if hold == Hold::Point {
        for it in 0.. {
            let r = end_of(c);
            let g = [r[0] - target[0], r[1] - target[1]];
            if g[0].hypot(g[1]) < 1e-15 || (it >= 8 && g[0].hypot(g[1]) < 1e-13) {
                break;
            }
            if it > 30 {
                return None;
            }
            let mut jac = [[0.0; 2]; 2];
            for (i, w) in smp.w.iter().enumerate() {
                let (sn, cs) = angle(c, i).sin_cos();
                for (j, dj) in ders[1..].iter().enumerate() {
                    jac[0][j] -= w * sn * dj[0][i];
                    jac[1][j] += w * cs * dj[0][i];
                }
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            c[1] -= (jac[1][1] * g[0] - jac[0][1] * g[1]) / det;
            c[2] -= (-jac[1][0] * g[0] + jac[0][0] * g[1]) / det;
        }
    }
    let mut u = Sum::default();
    for (i, st) in smp.st.iter().enumerate() {
        let d = |k: usize| {
            c.iter()
                .zip(&ders)
                .map(|(cj, dj)| cj * dj[k][i])
                .sum::<f64>()
        };
        let dens = match energy {
            Energy::Order(n) => (st.curvature[n] + d(n + 1)).powi(2),
            Energy::DesAlt => (st.curvature[1] + d(2)).powi(2) + (st.curvature[0] + d(1)).powi(4),
        };
        u.add(0.5 * beta * smp.w[i] * dens);
    }
    let mut pot = u.value();
    if let Hold::Force(f) = hold {
        let r = end_of(c);
        pot -= f[0] * r[0] + f[1] * r[1];
    }
    Some(pot)
}

/// Checks that `sol` is a strict local minimum of the potential under the admissible
/// perturbations with shapes `qs`: the first variation vanishes (the odd part of
/// `Pi(eps) - Pi(0)` is negligible) and the second is positive.
fn assert_local_minimum(p: &PlaneProblem, sol: &Sol, r: usize, hold: Hold) {
    let smp = sampled(sol);
    let e0 = perturbed_potential(p.energy, p.stiffness, &smp, r, &[1.0], 0.0, hold).unwrap();
    if let Hold::Point = hold {
        assert!(
            rel(e0, sol.energy) < 1e-11,
            "quadrature energy {e0} vs {} on {p:?}",
            sol.energy
        );
    }
    let eps = 1e-4;
    for q in [
        vec![0.3, -2.0, 1.5],
        vec![0.0, 0.0, 1.0],
        vec![1.0, -6.0, 6.0, 0.0, 2.0],
        vec![0.0, 0.0, 0.0, 1.0],
    ] {
        let ep = perturbed_potential(p.energy, p.stiffness, &smp, r, &q, eps, hold).unwrap();
        let em = perturbed_potential(p.energy, p.stiffness, &smp, r, &q, -eps, hold).unwrap();
        let even = ep + em - 2.0 * e0;
        assert!(
            even > 0.0 && ep > e0 && em > e0,
            "not a minimum along {q:?}: Pi(0) = {e0}, Pi(+eps) - Pi(0) = {:e}, Pi(-eps) - Pi(0) = {:e} on {p:?}",
            ep - e0,
            em - e0
        );
        // first variation: odd(eps) = 2 eps Pi1 + 2 eps^3 Pi3; Richardson removes Pi3
        let ep2 = perturbed_potential(p.energy, p.stiffness, &smp, r, &q, 2.0 * eps, hold).unwrap();
        let em2 =
            perturbed_potential(p.energy, p.stiffness, &smp, r, &q, -2.0 * eps, hold).unwrap();
        let pi1 = (8.0 * (ep - em) - (ep2 - em2)) / (12.0 * eps);
        let pi2 = even / (eps * eps);
        assert!(
            pi1.abs() < 1e-7 * (e0.abs() + pi2),
            "first variation along {q:?} does not vanish: {pi1:e} (Pi0 {e0:e}, Pi2 {pi2:e}) on {p:?}"
        );
    }
}

#[test]
fn energy_is_a_local_minimum() {
    // clamped problems: the shapes keep angle and kappa^(j), j < n, at both ends (r = n + 1)
    let mut cases: Vec<PlaneProblem> = random_problems(31, &INVARIANT_ENERGIES, 3);
    cases.extend(order2_near_force_free());
    cases.extend([r3(0.5, 1.0, 1.0), r3(0.9, 2.0, 3.0), r1_clamped()]);
    for p in &cases {
        let sol = run(p);
        let r = match p.energy {
            Energy::Order(n) => n + 1,
            Energy::DesAlt => 2,
        };
        assert_local_minimum(p, &sol, r, Hold::Point);
    }
    // the buckled column under a controlled load (R2), end point free
    let load = 1.02 * beam_root(4.5, 5.0).powi(4);
    let p = r2_force_controlled(load);
    let sol = run(&p);
    assert_local_minimum(&p, &sol, 2, Hold::Force([-load, 0.0]));
}

// ---------------------------------------------------------------------------------------------
// 7. march reproduces the solve

#[test]
fn march_reproduces_solve() {
    let mut cases: Vec<PlaneProblem> = vec![r1_clamped(), r3(0.9, 1.0, 1.0), r3(0.5, 2.0, 3.0)];
    cases.extend(random_problems(41, &INVARIANT_ENERGIES, 2));
    cases.extend(order2_near_force_free());
    cases.push(polynomial_problem(
        Energy::Order(3),
        &test_polynomial(3),
        [0.0, 0.0],
    ));
    cases.push(polynomial_problem(
        Energy::Order(2),
        &test_polynomial(2),
        [0.0, 0.0],
    ));
    for p in &cases {
        let sol = run_with(p, &params(1e-12));
        let m = march_from(p, &sol, 1e-13).unwrap_or_else(|e| panic!("march failed: {e} on {p:?}"));
        let end_s = sol.curve.eval(p.length).point;
        let end_m = m.curve.eval(p.length).point;
        let d = dist(end_s, end_m);
        // the march amplifies the round-off in the start data (1e-13 to 1e-12) by up to
        // exp(L (|F| L^(2n+2) / beta)^(1/(2n+2))), the growth of the linearised equations
        let n = p.energy.order() as i32;
        let f = sol.force[0].hypot(sol.force[1]) * p.length.powi(2 * n + 2) / p.stiffness;
        let growth = f.powf(1.0 / (2 * n + 2) as f64).exp();
        let allowed = (1e-9 + 1e-12 * growth) * p.length;
        eprintln!(
            "{}: march end point differs by {d:.1e} (allowed {allowed:.1e})",
            p.energy.name()
        );
        assert!(
            d < allowed,
            "{}: march ends at {end_m:?}, solve at {end_s:?} ({d:e}) on {p:?}",
            p.energy.name()
        );
        let dc = curve_distance(&sol.curve, &m.curve, 33, false);
        assert!(dc < allowed, "curves differ by {dc:e}");
        assert!(
            rel(m.energy, sol.energy) < 1e-9 + 1e-12 * growth,
            "energy: march {} solve {}",
            m.energy,
            sol.energy
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 9. mixed conditions

#[test]
fn des_free_end_with_applied_moment_is_a_parabola() {
    let (l, beta, a0, k0, m) = (1.5, 2.0, 0.2, 0.5, 2.0);
    let p = problem(
        Energy::DES,
        l,
        beta,
        clamp([0.3, -0.1], a0, &[k0]),
        End {
            moment: Some(m),
            ..End::default()
        },
    );
    let sol = run(&p);
    check_conditions(&p, &sol, 1e-12).unwrap();
    // F = 0, M = m throughout, kappa'' = -m/beta, natural kappa'(L) = 0
    let lam = |s: f64| a0 + k0 * s + m / beta * (l * s * s / 2.0 - s.powi(3) / 6.0);
    assert!(sol.force[0].hypot(sol.force[1]) < 1e-11, "{:?}", sol.force);
    let e = m * m * l.powi(3) / (6.0 * beta);
    assert!(rel(sol.energy, e) < 1e-12, "energy {} want {e}", sol.energy);
    for st in sol.curve.samples(31) {
        let s = st.s;
        assert!((st.angle - lam(s)).abs() < 1e-12, "lambda({s})");
        let k = k0 + m / beta * (l * s - s * s / 2.0);
        assert!((st.curvature[0] - k).abs() < 1e-11, "kappa({s})");
        assert!(
            (st.curvature[1] - m / beta * (l - s)).abs() < 1e-10,
            "kappa'({s})"
        );
        assert!((st.moment - m).abs() < 1e-10, "M({s}) = {}", st.moment);
        let want = integrate_position(lam, [0.3, -0.1], s);
        assert!(
            dist(st.point, want) < 1e-12,
            "r({s}) {:?} want {want:?}",
            st.point
        );
    }
}

#[test]
fn paper_mix_end_angle_free_curvature_and_rate_given() {
    // the Euler spiral of R1 meets: end point, curvature 3.5 and rate 3, angle free
    let mut p = r1_clamped();
    p.end = End {
        point: Some(R1_END),
        curvature: curv(&[3.5, 3.0]),
        ..End::default()
    };
    let sol = run(&p);
    assert_r1(&sol, "paper's mix");
    check_conditions(&p, &sol, 1e-12).unwrap();
    // a transition: from straight (kappa = kappa' = 0) to kappa = 1 with kappa' = 0
    for (end, k1) in [([0.7, 0.4], 1.0), ([0.8, 0.3], 1.5)] {
        let p = problem(
            Energy::DES,
            1.0,
            1.0,
            clamp([0.0, 0.0], 0.0, &[0.0]),
            End {
                point: Some(end),
                curvature: curv(&[k1, 0.0]),
                ..End::default()
            },
        );
        let sol = run(&p);
        check_conditions(&p, &sol, 1e-10).unwrap();
        let err = moment_identity_error(&p, &sol, 65);
        assert!(err < 1e-10, "moment identity {err:e}");
        let m = march_from(&p, &sol, 1e-13).unwrap();
        let d = dist(m.curve.eval(1.0).point, end);
        assert!(d < 1e-9, "march misses the end by {d:e}");
    }
}

#[test]
fn paper_mix_transition_that_exists() {
    // an equilibrium found by shooting with `march` (Newton on kappa'(0), M0, F): it meets the
    // end conditions, so the problem has a solution (energy 57.2197; another has 182.368)
    let (end, k1) = ([0.85, 0.2], 0.6);
    let mut c = [0.0; N_DERIV];
    c[1] = -23.482158319789;
    let mp = MarchProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        point: [0.0, 0.0],
        angle: 0.0,
        curvature: c,
        force: [-1127.1922402454, -325.1599736555],
        moment: -192.1878651783,
    };
    let m = march::march(&mp, &march::Params::default().with_tolerance(1e-13)).unwrap();
    let e = m.curve.eval(1.0);
    assert!(dist(e.point, end) < 1e-8, "{:?}", e.point);
    assert!((e.curvature[0] - k1).abs() < 1e-7 && e.curvature[1].abs() < 1e-6);
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.0, &[0.0]),
        End {
            point: Some(end),
            curvature: curv(&[k1, 0.0]),
            ..End::default()
        },
    );
    let sol = run(&p);
    check_conditions(&p, &sol, 1e-10).unwrap();
}

#[test]
fn elastica_curvature_prescribed_is_a_circle() {
    // order 0: curvature at an end is the moment / beta; a circle of curvature k carries M = beta
    // k and no force
    let (k, l, beta) = (1.0, 1.0, 2.0);
    let circle = |s: f64| [(k * s).sin() / k, (1.0 - (k * s).cos()) / k];
    let cases = [
        // start clamped, end pinned with the curvature given
        problem(
            Energy::ELASTICA,
            l,
            beta,
            End {
                point: Some([0.0, 0.0]),
                angle: Some(0.0),
                ..End::default()
            },
            End {
                point: Some(circle(l)),
                curvature: curv(&[k]),
                ..End::default()
            },
        ),
        // start pinned with the curvature given, end clamped
        problem(
            Energy::ELASTICA,
            l,
            beta,
            End {
                point: Some([0.0, 0.0]),
                curvature: curv(&[k]),
                ..End::default()
            },
            End {
                point: Some(circle(l)),
                angle: Some(k * l),
                ..End::default()
            },
        ),
        // start clamped, end free with the applied moment beta k
        problem(
            Energy::ELASTICA,
            l,
            beta,
            End {
                point: Some([0.0, 0.0]),
                angle: Some(0.0),
                ..End::default()
            },
            End {
                moment: Some(beta * k),
                ..End::default()
            },
        ),
    ];
    for p in &cases {
        let sol = run(p);
        check_conditions(p, &sol, 1e-10).unwrap();
        assert!(
            sol.force[0].hypot(sol.force[1]) < 1e-10,
            "F {:?}",
            sol.force
        );
        for st in sol.curve.samples(17) {
            assert!(dist(st.point, circle(st.s)) < 1e-11, "r({})", st.s);
            assert!((st.curvature[0] - k).abs() < 1e-10);
            assert!((st.moment - beta * k).abs() < 1e-10);
        }
        assert!(rel(sol.energy, 0.5 * beta * k * k * l) < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// 10. high tension

/// An upper bound of the least potential `U - F.r(L)` over DES curves from the origin with
/// `lambda = kappa = 0` at the start and `lambda = a1`, `kappa = 0` at the end, the end free
/// under the applied force `f`: the best of a family of admissible curves made of two smooth
/// steps `3t^2 - 2t^3` of width `w` (to the force direction and back to `a1`).
fn competitor_potential(f: [f64; 2], a1: f64, beta: f64) -> f64 {
    let mut best = f64::INFINITY;
    let (x, w8) = gauss_legendre(10);
    for phi in [0.0, f[1].atan2(f[0]), a1] {
        for i in 0..=60 {
            let w = 0.5 * 10f64.powf(-5.0 * i as f64 / 60.0);
            let lam = |s: f64| {
                let h = |t: f64| {
                    let t = t.clamp(0.0, 1.0);
                    t * t * (3.0 - 2.0 * t)
                };
                phi * h(s / w) + (a1 - phi) * h((s - (1.0 - w)) / w)
            };
            let mut r = [0.0; 2];
            for (a, b) in [(0.0, w), (w, 1.0 - w), (1.0 - w, 1.0)] {
                for (xi, wi) in x.iter().zip(&w8) {
                    let s = a + 0.5 * (b - a) * (xi + 1.0);
                    let (sn, c) = lam(s).sin_cos();
                    r[0] += 0.5 * (b - a) * wi * c;
                    r[1] += 0.5 * (b - a) * wi * sn;
                }
            }
            let u = 6.0 * beta * (phi * phi + (a1 - phi).powi(2)) / w.powi(3);
            best = best.min(u - f[0] * r[0] - f[1] * r[1]);
        }
    }
    best
}

fn tension_force_controlled(f: [f64; 2], a1: f64) -> PlaneProblem {
    problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.0, &[0.0]),
        End {
            force: Some(f),
            angle: Some(a1),
            curvature: curv(&[0.0]),
            ..End::default()
        },
    )
}

fn tension_displacement_controlled(a0: f64, a1: f64, gap: f64) -> PlaneProblem {
    problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], a0, &[0.0]),
        clamp([1.0 - gap, 0.0], a1, &[0.0]),
    )
}

/// Checks a high-tension solution: converged, meets its conditions, agrees with a solve at
/// tolerance 1e-11. At 1e-12 the rounding in the boundary layers (Taylor constants far above
/// the angle cancel against the integrals) can keep the end conditions from being met to the
/// tolerance: that solve is either right or refused for the miss, never returned short of it.
fn check_tension(p: &PlaneProblem, sol: &Sol) {
    assert!(sol.report.converged);
    check_conditions(p, sol, 1e-9).unwrap_or_else(|e| panic!("{e} on {p:?}"));
    match bvp::solve(p, &params(1e-12)) {
        Ok(s) => check_conditions(p, &s, 1e-10).unwrap_or_else(|e| panic!("{e} on {p:?}")),
        Err(Error::Numerical { reason, .. }) => assert!(reason.contains("misses"), "{reason}"),
        Err(e) => panic!("{e}"),
    }
    let tight = run_with(p, &params(1e-11));
    let d = curve_distance(&sol.curve, &tight.curve, 101, false);
    assert!(
        d < 1e-9,
        "tolerance 1e-10 and 1e-11 solutions differ by {d:e} on {p:?}"
    );
    assert!(
        dist(sol.force, tight.force) < 1e-7 * sol.force[0].hypot(sol.force[1]),
        "forces {:?} and {:?}",
        sol.force,
        tight.force
    );
    let err = moment_identity_error(p, sol, 101);
    assert!(err < 1e-9, "moment identity {err:e}");
}

/// Nearly taut arches (end angles +-0.1 and +-0.2, chord 0.999 L): the chord answers the tension
/// only at second order, so Newton and natural continuation stall; arclength continuation and
/// the natural monotonicity test find them.
/// Reference: scipy `solve_bvp` at tol 1e-8 (bench/RESULTS.md): Fx = 12444.2017, M0 = -166.731164,
/// energy 4.23602; shooting from its start data meets the end point to 1.4e-12.
#[test]
fn taut_arch_needs_arclength_continuation() {
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.1, &[0.0]),
        clamp([0.999, 0.0], -0.1, &[0.0]),
    );
    let sol = run(&p);
    check_conditions(&p, &sol, 1e-10).unwrap();
    assert!((sol.force[0] - 12444.2017).abs() < 1e-3, "{:?}", sol.force);
    assert!(
        (sol.moment0() + 166.731164).abs() < 1e-5,
        "{}",
        sol.moment0()
    );
    assert!((sol.energy - 4.23602).abs() < 1e-5, "{}", sol.energy);
    // tauter (angles +-0.2, P L^4/beta = 3.2e6): only the natural monotonicity test gets there;
    // solve_bvp (tol 1e-8): Fx = 3.218e6, M0 = -21416, energy 1072.6
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.2, &[0.0]),
        clamp([0.999, 0.0], -0.2, &[0.0]),
    );
    let sol = run(&p);
    check_conditions(&p, &sol, 1e-10).unwrap();
    assert!(
        (sol.force[0] / 3.218e6 - 1.0).abs() < 2e-4,
        "{:?}",
        sol.force
    );
    assert!(
        (sol.moment0() / -21416.0 - 1.0).abs() < 1e-4,
        "{}",
        sol.moment0()
    );
    assert!((sol.energy - 1072.6).abs() < 0.1, "{}", sol.energy);
}

#[test]
fn high_tension_displacement_controlled() {
    // with lambda = 0 at both ends the clamped column is in compression (R3, P -> 3803.5);
    // end angles that disagree with the chord put it in tension as d -> 1
    for (a0, a1, gap) in [
        (0.1, 0.0, 1e-4),
        (0.1, 0.0, 5e-5),
        (0.3, 0.3, 2e-3),
        (0.3, 0.3, 1e-3),
    ] {
        let p = tension_displacement_controlled(a0, a1, gap);
        let sol = run(&p);
        eprintln!(
            "tension a = ({a0}, {a1}), d = 1 - {gap:e}: P = {:.4e}, {} nodes",
            sol.force[0], sol.report.nodes
        );
        assert!(sol.force[0] > 1e6, "P L^4/beta = {} < 1e6", sol.force[0]);
        check_tension(&p, &sol);
    }
}

#[test]
fn high_tension_force_controlled() {
    for (f, a1) in [
        ([1e6, 1e2], 0.0),
        ([1e8, 1e2], 0.0),
        ([1e5, 0.0], 0.1),
        ([1e4, 0.0], 0.2),
    ] {
        let p = tension_force_controlled(f, a1);
        let sol = run(&p);
        check_tension(&p, &sol);
        let end = sol.curve.eval(1.0).point;
        let pot = sol.energy - f[0] * end[0] - f[1] * end[1];
        let bound = competitor_potential(f, a1, 1.0);
        assert!(
            pot <= bound + 1e-9 * f[0].hypot(f[1]),
            "F = {f:?}, end angle {a1}: potential {pot:e} above the admissible competitor's {bound:e}"
        );
    }
}

#[test]
fn high_tension_hard_cases() {
    let mut failures = Vec::new();
    for (f, a1) in [
        ([1e4, 0.0], 0.3),
        ([1e5, 1e3], 0.0),
        ([1e6, 1e3], 0.0),
        ([1e6, 0.0], 0.01),
        ([1e8, 0.0], 1e-3),
        ([1e8, 1e4], 0.0),
    ] {
        let p = tension_force_controlled(f, a1);
        match bvp::solve(&p, &Params::default()) {
            Ok(sol) => {
                let end = sol.curve.eval(1.0).point;
                let pot = sol.energy - f[0] * end[0] - f[1] * end[1];
                let bound = competitor_potential(f, a1, 1.0);
                if pot > bound + 1e-9 * f[0].hypot(f[1]) {
                    failures.push(format!(
                        "F = {f:?}, end angle {a1}: potential {pot:.6e} > competitor {bound:.6e} \
                         (end {end:?}, notes {:?})",
                        sol.report.notes
                    ));
                }
            }
            Err(e) => failures.push(format!("F = {f:?}, end angle {a1}: {e}")),
        }
    }
    for (a0, a1, gap) in [(0.3, 0.3, 7e-4), (0.1, 0.0, 3e-5)] {
        let p = tension_displacement_controlled(a0, a1, gap);
        if let Err(e) = bvp::solve(&p, &Params::default()) {
            failures.push(format!("angles ({a0}, {a1}), d = 1 - {gap:e}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Beyond the node limit (P L^4/beta near 1e12 here) the solver must say so, not guess.
    let p = tension_displacement_controlled(0.3, 0.3, 1e-4);
    match bvp::solve(&p, &Params::default()) {
        Err(lath::Error::Numerical { reason, .. }) => {
            assert!(reason.contains("nodes"), "unexpected failure: {reason}")
        }
        Err(e) => panic!("expected a numerical failure, got {e}"),
        Ok(sol) => check_tension(&p, &sol),
    }
}

// ---------------------------------------------------------------------------------------------
// 11. property test: random well-posed mixes

/// A random well-posed problem from `u` (12 numbers in [0, 1)): the start clamped (kind 0) or
/// pinned (1) at the origin; the end clamped (0), free under an applied force with the angle or
/// an applied moment (1), or pinned (2); curvature derivatives given or natural.
fn random_mix(energy: Energy, start_kind: usize, end_kind: usize, u: &[f64; 12]) -> PlaneProblem {
    let n = energy.order();
    let phi = PI * (2.0 * u[0] - 1.0);
    let d = 0.3 + 0.6 * u[1];
    let a0 = phi + 2.0 * u[2] - 1.0;
    let a1 = phi + 2.0 * u[3] - 1.0;
    let k = |v: f64, j: usize| 1.5 * (2.0 * v - 1.0) * (j + 1) as f64;
    let k0: Vec<f64> = (0..n).map(|j| k(u[4 + j % 2], j)).collect();
    let k1: Vec<f64> = (0..n).map(|j| k(u[6 + j % 2], j)).collect();
    let (fscale, mscale) = match energy {
        Energy::Order(0) => (3.0, 1.0),
        Energy::Order(1) | Energy::DesAlt => (100.0, 5.0),
        _ => (1000.0, 20.0),
    };
    let f = [
        fscale * u[8] * (2.0 * PI * u[9]).cos(),
        fscale * u[8] * (2.0 * PI * u[9]).sin(),
    ];
    let m = mscale * (2.0 * u[10] - 1.0);
    let natural = u[11] < 0.4;
    // a pinned start needs the end placed
    let start_kind = if end_kind == 1 { 0 } else { start_kind };
    let start = match start_kind {
        0 => clamp([0.0, 0.0], a0, &k0),
        _ => End {
            point: Some([0.0, 0.0]),
            curvature: if natural { [None; N_DERIV] } else { curv(&k0) },
            ..End::default()
        },
    };
    let pt = [d * phi.cos(), d * phi.sin()];
    let end = match end_kind {
        0 => clamp(pt, a1, &k1),
        1 => End {
            force: Some(f),
            angle: (u[11] < 0.7).then_some(a1),
            moment: (u[11] >= 0.7).then_some(m),
            curvature: if natural { [None; N_DERIV] } else { curv(&k1) },
            ..End::default()
        },
        _ => End {
            point: Some(pt),
            curvature: if natural { [None; N_DERIV] } else { curv(&k1) },
            ..End::default()
        },
    };
    problem(energy, 1.0, 1.0, start, end)
}

fn check_any_outcome(p: &PlaneProblem) -> Result<(), TestCaseError> {
    match bvp::solve(p, &Params::default()) {
        Ok(sol) => {
            prop_assert!(sol.report.converged);
            if let Err(e) = check_conditions(p, &sol, 1e-9) {
                return Err(TestCaseError::fail(format!("{e} on {p:?}")));
            }
            // the identity involves kappa^(2n) = lambda^(2n+1), whose spectral accuracy is below
            // the position tolerance (DES-alt case in solve.proptest-regressions: 1.0e-9 at
            // tolerance 1e-10 with 54 nodes, 1e-14 with 81)
            let err = moment_identity_error(p, &sol, 33);
            prop_assert!(err < 1e-8, "moment identity {:e} on {:?}", err, p);
            prop_assert!(sol.energy.is_finite() && sol.energy >= 0.0);
        }
        Err(Error::Numerical { .. } | Error::Input { .. }) => {}
        Err(e) => return Err(TestCaseError::fail(format!("unexpected error {e:?}"))),
    }
    Ok(())
}

fn energy_strategy() -> impl Strategy<Value = Energy> {
    prop_oneof![
        Just(Energy::ELASTICA),
        Just(Energy::DES),
        Just(Energy::DesAlt),
        Just(Energy::Order(2)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn proptest_whatever_is_returned_meets_its_conditions(
        energy in energy_strategy(),
        start_kind in 0usize..2,
        end_kind in 0usize..3,
        u in prop::array::uniform12(0.0f64..1.0),
    ) {
        let p = random_mix(energy, start_kind, end_kind, &u);
        check_any_outcome(&p)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
        fn proptest_elastica_free_angle_never_panics(
        start_kind in 0usize..2,
        end_kind in 1usize..3,
        u in prop::array::uniform12(0.0f64..1.0),
    ) {
        let mut p = random_mix(Energy::ELASTICA, start_kind, end_kind, &u);
        if p.end.angle.is_some() && p.start.angle.is_some() {
            p.end.angle = None;
        }
        check_any_outcome(&p)?;
    }
}

// ---------------------------------------------------------------------------------------------
// 12. bad input

#[track_caller]
fn input_key(p: &PlaneProblem) -> String {
    match bvp::solve(p, &Params::default()) {
        Err(Error::Input { key, .. }) => key,
        other => panic!(
            "expected Error::Input, got {:?} on {p:?}",
            other.map(|s| s.force)
        ),
    }
}

#[test]
fn bad_input_names_the_key() {
    let base = r1_clamped();
    let mut p = base;
    p.length = f64::NAN;
    assert_eq!(input_key(&p), "length");
    p.length = -1.0;
    assert_eq!(input_key(&p), "length");
    let mut p = base;
    p.stiffness = -2.0;
    assert_eq!(input_key(&p), "stiffness");
    p.stiffness = 0.0;
    assert_eq!(input_key(&p), "stiffness");
    // end points farther apart than the length
    let mut p = base;
    p.end.point = Some([0.8, 0.7]);
    assert_eq!(input_key(&p), "end.point");
    let mut p = base;
    p.end.point = Some([f64::INFINITY, 0.0]);
    assert_eq!(input_key(&p), "end.point.x");
    // angle and moment both given
    let mut p = base;
    p.end.moment = Some(1.0);
    assert_eq!(input_key(&p), "end.moment");
    let mut p = base;
    p.start.moment = Some(1.0);
    assert_eq!(input_key(&p), "start.moment");
    // DES: angle, curvature, curvature rate and moment (over-determined)
    let mut p = base;
    p.end.curvature[1] = Some(3.0);
    p.end.moment = Some(0.5);
    assert_eq!(input_key(&p), "end.moment");
    // DES: curvature, curvature rate and moment, angle free (three for two slots)
    let mut p = base;
    p.end.angle = None;
    p.end.curvature[1] = Some(3.0);
    p.end.moment = Some(0.5);
    assert_eq!(input_key(&p), "end");
    // a curvature derivative beyond the order (DES takes kappa, kappa')
    let mut p = base;
    p.end.curvature[2] = Some(1.0);
    assert_eq!(input_key(&p), "end.curvature_derivatives[1]");
    // the elastica: curvature and moment are the same condition
    let p = problem(
        Energy::ELASTICA,
        1.0,
        1.0,
        clamp([0.0, 0.0], 0.0, &[]),
        End {
            point: Some([0.5, 0.0]),
            moment: Some(1.0),
            curvature: curv(&[1.0]),
            ..End::default()
        },
    );
    assert_eq!(input_key(&p), "end.curvature");
    // point and force both given
    let mut p = base;
    p.end.force = Some([1.0, 0.0]);
    assert_eq!(input_key(&p), "end.force");
    // both ends free with unbalanced applied forces
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        End {
            angle: Some(0.0),
            force: Some([1.0, 0.0]),
            ..End::default()
        },
        End {
            force: Some([1.0, 0.0]),
            ..End::default()
        },
    );
    assert_eq!(input_key(&p), "end.force");
    // orientation undetermined: no angle, no force, one end placed, and no redundant moment
    // condition (the end's paper mix releases its moment)
    let p = problem(
        Energy::DES,
        1.0,
        1.0,
        End {
            point: Some([0.0, 0.0]),
            curvature: curv(&[1.0]),
            ..End::default()
        },
        End {
            curvature: curv(&[1.0, 0.0]),
            ..End::default()
        },
    );
    assert_eq!(input_key(&p), "start.angle");
    // ... whereas with both (zero) moments the rotation is a gauge: a unit circle from angle 0
    let mut p = p;
    p.end.curvature = [None; N_DERIV];
    let sol = run(&p);
    assert!(!sol.report.notes.is_empty(), "the gauge choice is reported");
    for st in sol.curve.samples(9) {
        assert!((st.curvature[0] - 1.0).abs() < 1e-12 && (st.angle - st.s).abs() < 1e-12);
    }
    // the order is bounded
    let mut p = base;
    p.energy = Energy::Order(lath::MAX_ORDER + 1);
    assert_eq!(input_key(&p), "order");
    // the tolerance must lie in [1e-14, 1): below, double precision cannot reach it
    for tol in [0.0, -1e-8, 1.0, f64::NAN, 1e-30, 1e-320, 9e-15] {
        match bvp::solve(&base, &params(tol)) {
            Err(Error::Input { key, .. }) => assert_eq!(key, "tolerance"),
            other => panic!("tolerance {tol}: {:?}", other.map(|s| s.force)),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 13. accuracy sweep

#[test]
fn accuracy_sweep_on_a_buckled_case() {
    let p = r3(0.5, 1.0, 1.0);
    let reference = run_with(&p, &params(1e-13));
    let mut nodes = Vec::new();
    for tol in [1e-6, 1e-8, 1e-10, 1e-12] {
        let sol = run_with(&p, &params(tol));
        let d = curve_distance(&sol.curve, &reference.curve, 101, false);
        let df = dist(sol.force, reference.force) / reference.force[0].hypot(reference.force[1]);
        let de = rel(sol.energy, reference.energy);
        eprintln!(
            "tolerance {tol:e}: {} nodes, position error {d:.1e}, force {df:.1e}, energy {de:.1e}, \
             estimate {:.1e}",
            sol.report.nodes, sol.report.error_estimate
        );
        assert!(d < 10.0 * tol, "tolerance {tol:e}: position error {d:e}");
        assert!(
            sol.report.error_estimate <= tol,
            "tolerance {tol:e}: estimate {:e}",
            sol.report.error_estimate
        );
        nodes.push(sol.report.nodes);
    }
    assert!(nodes.windows(2).all(|w| w[0] <= w[1]), "nodes {nodes:?}");
    assert!(nodes[3] > nodes[0], "nodes do not grow: {nodes:?}");
}
