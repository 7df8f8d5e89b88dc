//! Tests of `lath::space::fem`, the B-spline finite element method in 3D.

mod common;

use common::{clamped, fig7, r1};
use lath::space::fem::{self, FemSolution, Params};
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{Energy, Error, PlaneCurve, PlaneProblem};

/// Least-squares slope of `log err` against `log elements`, negated: the observed order.
fn order(es: &[usize], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = es.iter().map(|&e| (e as f64).ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// R3, the buckled arch with `d = 0.9`.
fn r3() -> (PlaneProblem, SpaceProblem) {
    clamped(([0.0, 0.0], 0.0, 0.0), ([0.9, 0.0], 0.0, 0.0))
}

fn fem(problem: &SpaceProblem, degree: usize, elements: usize) -> FemSolution {
    let params = Params::default()
        .with_degree(degree)
        .with_elements(elements);
    fem::solve(problem, &params).expect("fem solve")
}

/// The largest distance to the plane reference over 101 arc-length samples.
fn position_error(sol: &FemSolution, reference: &impl PlaneCurve) -> f64 {
    sol.curve
        .samples(101)
        .iter()
        .map(|st| {
            let p = reference.eval(st.s).point;
            st.point.distance(DVec3::new(p[0], p[1], 0.0))
        })
        .fold(0.0, f64::max)
}

#[test]
fn r1_agrees_with_the_spectral_solver_and_converges() {
    let (plane, space) = r1();
    let reference =
        lath::plane::bvp::solve(&plane, &lath::plane::bvp::Params::default()).expect("plane solve");
    for (degree, es, min_order, max_err) in [
        (3, vec![8, 16, 32, 64], 1.9, 1e-5),
        (5, vec![4, 8, 16, 32], 5.5, 1e-10),
    ] {
        let mut errs = Vec::new();
        for &e in &es {
            let sol = fem(&space, degree, e);
            assert!(sol.report.converged && sol.report.iterations <= 10);
            assert!(
                sol.max_stretch_error < 1e-2 / e as f64,
                "{}",
                sol.max_stretch_error
            );
            // the exact curve is force free with energy 4.5
            let force_tol = if degree == 3 {
                4000.0 / (e * e) as f64
            } else {
                200.0 / (e as f64).powi(4)
            };
            println!("degree {degree} E {e}: force {:.3e}", sol.force.length());
            assert!(sol.force.length() < force_tol, "force {}", sol.force);
            errs.push(position_error(&sol, &reference.curve));
        }
        let p = order(&es, &errs);
        println!("R1 degree {degree}: errors {errs:?}, observed order {p:.2}");
        assert!(p >= min_order, "degree {degree}: order {p}");
        assert!(errs[errs.len() - 1] < max_err, "{errs:?}");
    }
}

#[test]
fn r3_buckled_arch_agrees_with_the_spectral_solver() {
    let (plane, space) = r3();
    let reference =
        lath::plane::bvp::solve(&plane, &lath::plane::bvp::Params::default()).expect("plane solve");
    let sol = fem(&space, 5, 16);
    let mid = sol.curve.eval(0.5);
    println!(
        "R3 d = 0.9: y(L/2) = {:.10}, force {:.6}, energy {:.6}, stretch {:.1e}",
        mid.point.y, sol.force, sol.energy, sol.max_stretch_error
    );
    // the default guess bumps towards +y; the reference may have buckled either way
    let sign = reference.curve.eval(0.5).point[1].signum() * mid.point.y.signum();
    let err = sol
        .curve
        .samples(101)
        .iter()
        .map(|st| {
            let p = reference.curve.eval(st.s).point;
            st.point.distance(DVec3::new(p[0], sign * p[1], 0.0))
        })
        .fold(0.0, f64::max);
    assert!(err < 1e-5, "position error {err}");
    assert!((mid.point.y.abs() - 0.1854378071).abs() < 1e-6);
    assert!(
        (sol.force.x + 4032.6524074).abs() < 1e-3 * 4032.0,
        "{}",
        sol.force
    );
    assert!(sol.force.y.abs() < 1.0 && sol.force.z.abs() < 1e-6);
    assert!(mid.point.z.abs() < 1e-12);
}

/// Rotation by `angle` about the unit `axis` (Rodrigues).
fn rotate(v: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * (axis.dot(v) * (1.0 - c))
}

#[test]
fn a_rigid_rotation_rotates_the_solution() {
    let (_, space) = r1();
    let axis = DVec3::new(1.0, -2.0, 0.7).normalize();
    let angle = 1.1;
    let rot = |v: Option<DVec3>| v.map(|v| rotate(v, axis, angle));
    let re = |e: &SpaceEnd| SpaceEnd {
        point: rot(e.point),
        tangent: rot(e.tangent),
        curvature: rot(e.curvature),
        ..*e
    };
    let rotated = SpaceProblem {
        start: re(&space.start),
        end: re(&space.end),
        ..space
    };
    let a = fem(&space, 3, 16);
    let b = fem(&rotated, 3, 16);
    assert!((a.energy - b.energy).abs() < 1e-10 * a.energy);
    assert!((rotate(a.force, axis, angle) - b.force).length() < 1e-8 * (1.0 + a.force.length()));
    let err = a
        .curve
        .samples(51)
        .iter()
        .zip(b.curve.samples(51))
        .map(|(p, q)| rotate(p.point, axis, angle).distance(q.point))
        .fold(0.0, f64::max);
    assert!(err < 1e-11, "rotation error {err}");
}

#[test]
fn bad_input_is_refused() {
    let (_, space) = r1();
    for params in [
        Params::default().with_elements(0),
        Params::default().with_degree(2),
        Params::default().with_degree(6),
    ] {
        assert!(matches!(
            fem::solve(&space, &params),
            Err(Error::Input { .. })
        ));
    }
    let mut bad = space;
    bad.start.point = Some(DVec3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        fem::solve(&bad, &Params::default()),
        Err(Error::Input { .. })
    ));
    let mut bad = space;
    bad.torque = f64::INFINITY;
    assert!(matches!(
        fem::solve(&bad, &Params::default()),
        Err(Error::Input { .. })
    ));
    let mut bad = space;
    bad.energy = Energy::Order(2);
    assert!(matches!(
        fem::solve(&bad, &Params::default()),
        Err(Error::Input { .. })
    ));
    let few = Params::default().with_max_iterations(1);
    assert!(matches!(
        fem::solve(&space, &few),
        Err(Error::Numerical { .. })
    ));
}

/// Continuation in the torque from the plane curve (`mu = 0`).
fn fig7_solve(a: f64, mu: f64, energy: Energy, params: &Params) -> FemSolution {
    // the error estimate (a second solve) only for the last step
    let quiet = params.with_error_estimate(false);
    let mut sol = fem::solve(&fig7(a, 0.0, energy), &quiet).expect("plane start");
    let steps = 8;
    for i in 1..=steps {
        let prev = sol.curve.clone();
        let p = fig7(a, mu * i as f64 / steps as f64, energy);
        let params = if i == steps { params } else { &quiet };
        sol = fem::solve_with_guess(&p, params, &|u| prev.point_at(u)).expect("continuation");
    }
    sol
}

#[test]
fn fig7_torque_curve() {
    let params = Params::default().with_degree(5).with_elements(24);
    let (a, mu) = (0.6, 30.0);
    let sol = fig7_solve(a, mu, Energy::DES, &params);
    let c = &sol.curve;
    let n = 201;
    let st = c.samples(n);
    let kmax = st.iter().map(|s| s.curvature()).fold(0.0, f64::max);
    let mut plan = 0.0f64;
    let mut elev = 0.0f64;
    let mut quartic = 0.0f64;
    for i in 0..n {
        let (p, q) = (st[i].point, st[n - 1 - i].point);
        plan = plan.max((p.x + q.x).abs()).max((p.y - q.y).abs());
        elev = elev.max((p.z + q.z).abs());
        let sig = 2.0 * st[i].s / c.length() - 1.0;
        quartic = quartic.max((st[i].curvature() - kmax * (1.0 - sig * sig).powi(2)).abs());
    }
    let zmax = st.iter().map(|s| s.point.z.abs()).fold(0.0, f64::max);
    let ymax = st.iter().map(|s| s.point.y.abs()).fold(0.0, f64::max);
    println!(
        "Fig. 7 (L = 2, ends at x = -+{a}, mu = {mu}): k_max {kmax:.6}, max |y| {ymax:.4}, max |z| \
         {zmax:.4}, plan symmetry {plan:.1e}, elevation antisymmetry {elev:.1e}, \
         max |kappa - k_max (1 - s^2)^2| = {quartic:.4} ({:.2}% of k_max), force {:.4}, energy \
         {:.4}, stretch {:.1e}, residual {:.1e}",
        100.0 * quartic / kmax,
        sol.force,
        sol.energy,
        sol.max_stretch_error,
        sol.report.residual
    );
    for (i, s) in st.iter().enumerate().step_by(20) {
        let sig = 2.0 * s.s / c.length() - 1.0;
        println!(
            "  s {sig:+.2}: r {:+.4} {:+.4} {:+.4}  kappa {:.4}  quartic {:.4}",
            s.point.x,
            s.point.y,
            s.point.z,
            s.curvature(),
            kmax * (1.0 - sig * sig).powi(2)
        );
        let _ = i;
    }
    let ends = [c.eval(0.0), c.eval(c.length())];
    for e in ends {
        assert!(e.curvature() < 1e-8 && e.curvature_rate().abs() < 1e-6);
    }
    assert!(zmax > 1e-2, "the torque makes the curve three-dimensional");
    // symmetric in plan and antisymmetric in elevation (the half-turn about y, with the
    // direction reversed), to the discrete solution's accuracy
    assert!(plan < 1e-3 * ymax && elev < 1e-2 * zmax);
    assert!(quartic < 0.05 * kmax);
}

/// R6: the natural curvature linear in `s` is an equilibrium with `F = 0`, `M = 0` under the
/// torque `mu = -beta (a d - b c) = -0.85`; clamped to its own end data, the finite element
/// solution with that torque is the curve itself (checks the sign and factor of the torque load
/// `mu T x T''`), and with the opposite torque it is not.
#[test]
fn r6_torque_load_sign() {
    let (l, n) = (2.0, 4000);
    let k = |s: f64| [0.5 + 1.5 * s, -0.3 + 0.8 * s];
    // state: r, T, M1, M2
    let rhs = |s: f64, y: &[DVec3; 4]| {
        let [k1, k2] = k(s);
        [y[1], y[2] * k1 + y[3] * k2, -y[1] * k1, -y[1] * k2]
    };
    let mut y = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let h = l / n as f64;
    let mut path = vec![y[0]];
    let comb = |a: &[DVec3; 4], b: &[DVec3; 4], c: f64| {
        [
            a[0] + b[0] * c,
            a[1] + b[1] * c,
            a[2] + b[2] * c,
            a[3] + b[3] * c,
        ]
    };
    for i in 0..n {
        let s = i as f64 * h;
        let k1 = rhs(s, &y);
        let k2 = rhs(s + 0.5 * h, &comb(&y, &k1, 0.5 * h));
        let k3 = rhs(s + 0.5 * h, &comb(&y, &k2, 0.5 * h));
        let k4 = rhs(s + h, &comb(&y, &k3, h));
        for j in 0..4 {
            y[j] += (k1[j] + k2[j] * 2.0 + k3[j] * 2.0 + k4[j]) * (h / 6.0);
        }
        path.push(y[0]);
    }
    let end_point = DVec3::new(0.28111919, 0.80339854, 0.21063946);
    assert!(y[0].distance(end_point) < 1e-7, "{}", y[0]);
    let [a1, a2] = k(l);
    let problem = |mu: f64| SpaceProblem {
        length: l,
        stiffness: 1.0,
        energy: Energy::DES,
        start: SpaceEnd {
            point: Some(DVec3::ZERO),
            tangent: Some(DVec3::X),
            curvature: Some(DVec3::Y * 0.5 - DVec3::Z * 0.3),
            ..Default::default()
        },
        end: SpaceEnd {
            point: Some(y[0]),
            tangent: Some(y[1]),
            curvature: Some(y[2] * a1 + y[3] * a2),
            ..Default::default()
        },
        torque: mu,
    };
    let params = Params::default().with_degree(5).with_elements(16);
    let guess = |u: f64| path[((u * n as f64).round() as usize).min(n)];
    let err = |mu: f64| {
        let sol = fem::solve_with_guess(&problem(mu), &params, &guess).expect("solve");
        let e = sol
            .curve
            .samples(41)
            .iter()
            .map(|st| st.point.distance(path[(st.s / h).round() as usize]))
            .fold(0.0, f64::max);
        (e, sol)
    };
    let (good, sol) = err(-0.85);
    let (bad, _) = err(0.85);
    println!(
        "R6: position error {good:.2e} with mu = -0.85, {bad:.2e} with +0.85; force {:.2e}, \
         energy {:.6} (exact {:.6})",
        sol.force.length(),
        sol.energy,
        0.5 * (1.5f64.powi(2) + 0.8f64.powi(2)) * l
    );
    assert!(good < 2e-6, "{good}");
    assert!(bad > 1e-3, "{bad}");
    assert!(sol.force.length() < 2e-3);
    // the equilibrium has M = beta (K x X - T x X') + mu T = 0 along the curve (C = M.T -
    // beta kappa^2 tau = mu holds identically for the constitutive moment, so it is no check);
    // M needs X', i.e. the fourth derivative of r, only O(h)-accurate here: a loose bound
    for s in [0.5, 1.0, 1.5] {
        let m = sol.curve.eval(s).moment.length();
        println!("R6: |M({s})| = {m:.2e}");
        assert!(m < 0.2, "|M| = {m}");
    }
}

/// Where Newton fails from the default guess (Fig. 7 at torque 100), `fem::solve` continues in
/// the torque from 0 and says so; the curve meets its end conditions.
#[test]
fn solve_continues_in_the_torque_where_newton_fails() {
    let params = Params::default().with_degree(5).with_elements(24);
    let p = fig7(0.6, 100.0, Energy::DES);
    let sol = fem::solve(&p, &params).expect("continuation in the torque");
    assert!(
        sol.report
            .notes
            .iter()
            .any(|n| n.contains("continuation in the torque")),
        "{:?}",
        sol.report.notes
    );
    let (a, b) = (sol.curve.eval(0.0), sol.curve.eval(sol.curve.length()));
    assert!((a.point - DVec3::new(-0.6, 0.0, 0.0)).length() < 1e-9);
    assert!((b.point - DVec3::new(0.6, 0.0, 0.0)).length() < 1e-9);
    assert!(a.curvature() < 1e-8 && b.curvature() < 1e-8);
    // inextensibility is weak (moments against the multiplier space): pointwise it holds to the
    // discretisation error, 5.5e-6 here
    assert!(
        sol.max_stretch_error < 1e-4,
        "stretch {}",
        sol.max_stretch_error
    );
}

/// R5: the helix `r = (R cos ws, R sin ws, h w s)`, `kappa = 2`, `tau = 0.7`, `L = 3`, clamped
/// to its own end data (no torque): the solution is the helix itself.
fn r5_helix() -> (SpaceProblem, impl Fn(f64) -> DVec3) {
    let (kappa, tau, l) = (2.0f64, 0.7f64, 3.0);
    let w = kappa.hypot(tau);
    let (r, h) = (kappa / (w * w), tau / (w * w));
    let point = move |s: f64| DVec3::new(r * (w * s).cos(), r * (w * s).sin(), h * w * s);
    let end = |s: f64| SpaceEnd {
        point: Some(point(s)),
        tangent: Some(DVec3::new(
            -r * w * (w * s).sin(),
            r * w * (w * s).cos(),
            h * w,
        )),
        curvature: Some(DVec3::new(-(w * s).cos(), -(w * s).sin(), 0.0) * kappa),
        ..Default::default()
    };
    let problem = SpaceProblem {
        length: l,
        stiffness: 1.0,
        energy: Energy::DES,
        start: end(0.0),
        end: end(l),
        torque: 0.0,
    };
    (problem, point)
}

/// A problem's name, the problem, its exact position `r(s)`, a degree and element counts.
type Case<'a> = (
    &'a str,
    &'a SpaceProblem,
    &'a dyn Fn(f64) -> DVec3,
    usize,
    Vec<usize>,
);

/// The a-posteriori estimate (Richardson from a second solve on half the spans) against the
/// true position error relative to `L` on R1 (the Euler spiral, exact by the spectral plane
/// solve) and the R5 helix (exact in closed form): within a factor 3 in the asymptotic range
/// (measured 0.74-2.8).
#[test]
fn error_estimate_brackets_the_true_error() {
    let (plane, r1) = r1();
    let reference =
        lath::plane::bvp::solve(&plane, &lath::plane::bvp::Params::default()).expect("plane solve");
    let r1_exact = |s: f64| {
        let p = reference.curve.eval(s).point;
        DVec3::new(p[0], p[1], 0.0)
    };
    let (helix, helix_exact) = r5_helix();
    let cases: [Case; 5] = [
        ("R1", &r1, &r1_exact, 3, vec![16, 32, 64]),
        ("R1", &r1, &r1_exact, 4, vec![8, 16, 32]),
        ("R1", &r1, &r1_exact, 5, vec![8, 16, 32]),
        ("R5", &helix, &helix_exact, 3, vec![16, 32, 64]),
        ("R5", &helix, &helix_exact, 5, vec![8, 16, 32]),
    ];
    for (name, problem, exact, degree, es) in cases {
        for e in es {
            let l = problem.length;
            let params = Params::default().with_degree(degree).with_elements(e);
            // Newton does not reach the helix (a full turn) from the default guess; start from
            // the helix itself (the estimate's second solve starts from the solution anyway)
            let sol = fem::solve_with_guess(problem, &params, &|u| exact(u * l)).expect("solve");
            let truth = sol
                .curve
                .samples(201)
                .iter()
                .map(|st| st.point.distance(exact(st.s)))
                .fold(0.0, f64::max)
                / l;
            let est = sol.report.error_estimate;
            let ratio = est / truth;
            println!(
                "{name} degree {degree} E {e}: true {truth:.3e}, estimate {est:.3e}, ratio \
                 {ratio:.2}"
            );
            assert!(
                sol.report
                    .notes
                    .iter()
                    .any(|n| n.starts_with("error estimate")),
                "{:?}",
                sol.report.notes
            );
            assert!((1.0 / 3.0..=3.0).contains(&ratio), "ratio {ratio}");
        }
    }
}
