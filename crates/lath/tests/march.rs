//! Tests of `lath::plane::march::march`: integrating the plane equilibrium equations from start data.

use lath::plane::march::{march, MarchCurve, Params};
use lath::plane::PlaneSolution as Solution;
use lath::{Energy, Error, MarchProblem, PlaneCurve, N_DERIV};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A problem with the given curvature derivatives at the start (`kappa^(j)(0)` in order).
fn problem(energy: Energy, curvature: &[f64], force: [f64; 2], moment: f64) -> MarchProblem {
    let mut c = [0.0; N_DERIV];
    c[..curvature.len()].copy_from_slice(curvature);
    MarchProblem {
        length: 1.0,
        stiffness: 1.0,
        energy,
        point: [0.0, 0.0],
        angle: 0.0,
        curvature: c,
        force,
        moment,
    }
}

fn run(p: &MarchProblem) -> Solution<MarchCurve> {
    march(p, &Params::default()).expect("march succeeds")
}

/// Complete elliptic integrals `(K(m), E(m))` of parameter `m = k^2` by the AGM.
fn ellip_ke(m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    let mut c = m.sqrt();
    let mut sum = 0.5 * c * c; // 2^(n-1) c_n^2 at n = 0
    let mut pow = 0.5;
    for _ in 0..40 {
        if c.abs() < 1e-17 {
            break;
        }
        let an = 0.5 * (a + b);
        c = 0.5 * (a - b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

#[test]
fn elliptic_integrals_reference() {
    let (k, e) = ellip_ke(0.5);
    assert!((k - 1.854_074_677_301_372).abs() < 1e-14, "K(1/2) = {k}");
    assert!((e - 1.350_643_881_047_675).abs() < 1e-14, "E(1/2) = {e}");
    let (k, e) = ellip_ke(0.0);
    assert!((k - PI / 2.0).abs() < 1e-15 && (e - PI / 2.0).abs() < 1e-15);
}

/// R1: the Euler spiral (DES free of force and moment: kappa'' = 0).
#[test]
fn r1_euler_spiral() {
    let mut p = problem(Energy::DES, &[0.5, 3.0], [0.0, 0.0], 0.0);
    p.angle = 0.1;
    let sol = run(&p);
    let end = sol.curve.eval(1.0);
    let want = [0.5639404407930605, 0.6183675279793057];
    let err = (end.point[0] - want[0]).hypot(end.point[1] - want[1]);
    eprintln!(
        "R1: {} steps, end point error {err:.2e}, estimate {:.2e}",
        sol.report.iterations, sol.report.error_estimate
    );
    assert!(err < 1e-10, "end point {:?}, error {err:e}", end.point);
    assert!((end.angle - 2.1).abs() < 1e-10, "end angle {}", end.angle);
    assert!((end.curvature[0] - 3.5).abs() < 1e-10);
    assert!((end.curvature[1] - 3.0).abs() < 1e-10);
    assert_eq!(end.curvature[2], 0.0);
    assert!((sol.energy - 4.5).abs() < 1e-10, "energy {}", sol.energy);
    assert!(sol.report.converged && sol.report.iterations > 0);
    assert_eq!(sol.report.nodes, sol.report.iterations);
    // The estimate (sum of local DOP853 estimates) is conservative here, and near the tolerance.
    let est = sol.report.error_estimate;
    assert!(
        err <= est && est < 100.0 * Params::default().tolerance,
        "estimate {est:e}"
    );
    assert_eq!(sol.report.residual, est);
    assert!(sol.report.notes.is_empty());
    // The clothoid everywhere: lambda = 0.1 + 0.5 s + 1.5 s^2.
    for st in sol.curve.samples(37) {
        let s = st.s;
        assert!((st.angle - (0.1 + 0.5 * s + 1.5 * s * s)).abs() < 1e-10);
        assert!((st.curvature[0] - (0.5 + 3.0 * s)).abs() < 1e-10);
        assert_eq!(st.moment, 0.0);
    }
}

/// A circle of radius 1/2 (DES, kappa = 2, kappa' = 0), also with a length and offset.
#[test]
fn circle() {
    for (length, point, angle) in [(1.0, [0.0, 0.0], 0.0), (5.0, [1.0, -2.0], 0.7)] {
        let mut p = problem(Energy::DES, &[2.0, 0.0], [0.0, 0.0], 0.0);
        p.length = length;
        p.point = point;
        p.angle = angle;
        let sol = run(&p);
        // Centre: start + r N, N = (-sin, cos).
        let centre = [
            point[0] - 0.5 * f64::sin(angle),
            point[1] + 0.5 * f64::cos(angle),
        ];
        for st in sol.curve.samples(51) {
            let r = (st.point[0] - centre[0]).hypot(st.point[1] - centre[1]);
            assert!((r - 0.5).abs() < 1e-10 * length, "s = {}: radius {r}", st.s);
            assert!((st.angle - angle - 2.0 * st.s).abs() < 1e-10 * length);
        }
        // Energy of a circle under DES is zero.
        assert!(sol.energy.abs() < 1e-20);
    }
}

/// A constant moment alone makes kappa a parabola: kappa(0) + kappa'(0) s - m s^2 / (2 beta).
#[test]
fn constant_moment_parabola() {
    let (m, beta, l) = (1.7, 0.6, 1.3);
    let mut p = problem(Energy::DES, &[0.4, -0.8], [0.0, 0.0], m);
    p.stiffness = beta;
    p.length = l;
    p.angle = -0.3;
    let sol = run(&p);
    let mut max_err: f64 = 0.0;
    for st in sol.curve.samples(41) {
        let s = st.s;
        let kappa = 0.4 - 0.8 * s - m * s * s / (2.0 * beta);
        max_err = max_err.max((st.curvature[0] - kappa).abs());
        assert!((st.curvature[1] - (-0.8 - m * s / beta)).abs() < 1e-10);
        assert!((st.curvature[2] + m / beta).abs() < 1e-12);
        assert!((st.moment - m).abs() < 1e-15);
    }
    assert!(max_err < 1e-10, "kappa error {max_err:e}");
    // Energy: beta/2 integral kappa'^2 ds.
    let want =
        0.5 * beta * (0.64 * l + 0.8 * m / beta * l * l + (m / beta).powi(2) * l.powi(3) / 3.0);
    assert!(
        (sol.energy - want).abs() < 1e-10 * want,
        "{} vs {want}",
        sol.energy
    );
}

/// R4 (docs/mathematics.md §9): the pinned-pinned elastica (Euler buckling), half a pendulum
/// period.
#[test]
fn elastica_pinned_pinned() {
    let cases = [
        (30.0f64, 0.9324321554, 0.1619499674, 1.0, 1.0),
        (90.0, 0.4569465810, 0.3813798818, 1.0, 1.0),
        (90.0, 0.4569465810, 0.3813798818, 2.5, 0.7),
    ];
    for (deg, chord_ref, defl_ref, l, beta) in cases {
        let alpha = deg.to_radians();
        let m = (alpha / 2.0).sin().powi(2);
        let (k, e) = ellip_ke(m);
        let p_load = 4.0 * k * k * beta / (l * l);
        let mut p = problem(Energy::ELASTICA, &[], [-p_load, 0.0], 0.0);
        p.length = l;
        p.stiffness = beta;
        p.angle = alpha;
        let sol = run(&p);
        let chord = 2.0 * e / k - 1.0;
        assert!((chord - chord_ref).abs() < 1e-10, "chord formula {chord}");
        let defl = m.sqrt() / k;
        assert!((defl - defl_ref).abs() < 1e-10, "deflection formula {defl}");
        let end = sol.curve.eval(l);
        let mid = sol.curve.eval(l / 2.0);
        let err_end = (end.point[0] / l - chord)
            .abs()
            .max((end.point[1] / l).abs());
        eprintln!(
            "elastica {deg} deg (L = {l}, beta = {beta}): {} steps, end error {err_end:.2e} L, \
             mid error {:.2e} L, estimate {:.2e}",
            sol.report.iterations,
            (mid.point[1] / l - defl).abs(),
            sol.report.error_estimate
        );
        assert!(err_end < 1e-9, "end point {:?}", end.point);
        assert!((end.angle + alpha).abs() < 1e-9, "end angle {}", end.angle);
        assert!(
            (mid.point[1] / l - defl).abs() < 1e-9,
            "mid {:?}",
            mid.point
        );
        assert!((mid.point[0] / l - chord / 2.0).abs() < 1e-9);
        assert!(mid.angle.abs() < 1e-9);
        // Pinned ends: no moment, no curvature.
        assert!(end.moment.abs() < 1e-9 * p_load * l && end.curvature[0].abs() < 1e-9 / l);
        // Symmetric about the middle.
        for st in sol.curve.samples(21) {
            let twin = sol.curve.eval(l - st.s);
            assert!((st.point[1] - twin.point[1]).abs() < 1e-9 * l);
            assert!((st.point[0] + twin.point[0] - chord * l).abs() < 1e-9 * l);
            assert!((st.angle + twin.angle).abs() < 1e-9);
        }
        // Energy: beta/2 integral kappa^2 = 2 P L (1 - chord) ... via the first integral
        // beta kappa^2 / 2 = P (cos lambda - cos alpha): U = P integral (cos lambda - cos alpha)
        // = P (chord L - L cos alpha).
        let want = p_load * l * (chord - alpha.cos());
        assert!(
            (sol.energy - want).abs() < 1e-9 * want,
            "energy {} vs {want}",
            sol.energy
        );
    }
}

/// eval clamps to [0, L] and reproduces the start data.
#[test]
fn eval_clamps_and_starts_right() {
    let mut p = problem(Energy::Order(2), &[0.3, -0.2, 0.5, 1.0], [0.4, -0.7], 0.2);
    p.point = [3.0, 4.0];
    p.angle = 1.0;
    p.length = 2.0;
    let sol = run(&p);
    let c = &sol.curve;
    assert_eq!(c.length(), 2.0);
    assert_eq!(c.eval(-1.0), c.eval(0.0));
    assert_eq!(c.eval(5.0), c.eval(2.0));
    assert_eq!(c.eval(f64::NAN), c.eval(0.0));
    let st = c.eval(0.0);
    assert_eq!(st.point, [3.0, 4.0]);
    assert_eq!(st.angle, 1.0);
    for (j, v) in [0.3, -0.2, 0.5, 1.0].iter().enumerate() {
        assert!((st.curvature[j] - v).abs() < 1e-15, "kappa^({j})");
    }
    assert!((sol.moment0() - 0.2).abs() < 1e-15);
    assert!(st.curvature[5..].iter().all(|&v| v == 0.0));
    assert!((c.eval(2.0).s - 2.0).abs() < 1e-15);
}

/// Central difference of `g` at `s` (4th order).
fn deriv(g: impl Fn(f64) -> f64, s: f64, h: f64) -> f64 {
    (8.0 * (g(s + h) - g(s - h)) - (g(s + 2.0 * h) - g(s - 2.0 * h))) / (12.0 * h)
}

fn energy_strategy() -> impl Strategy<Value = Energy> {
    prop_oneof![
        Just(Energy::Order(0)),
        Just(Energy::Order(1)),
        Just(Energy::Order(2)),
        Just(Energy::Order(3)),
        Just(Energy::DesAlt),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// M(s) = M0 + Fx (y - y0) - Fy (x - x0) = (-1)^n beta kappa^(2n) (order n) or
    /// beta (-kappa'' + 2 kappa^3) (DES-alt), and the state is internally consistent: finite
    /// differences of point, angle and curvature derivatives match the next derivative.
    #[test]
    fn moment_identity(
        energy in energy_strategy(),
        length in 0.5f64..1.5,
        beta in 0.5f64..2.0,
        point in prop::array::uniform2(-3.0f64..3.0),
        angle in -PI..PI,
        curv in prop::array::uniform8(-0.5f64..0.5),
        force in prop::array::uniform2(-2.0f64..2.0),
        moment in -0.5f64..0.5,
    ) {
        let n = energy.order();
        let mut p = problem(energy, &curv[..2 * n], force, moment);
        p.length = length;
        p.stiffness = beta;
        p.point = point;
        p.angle = angle;
        let sol = run(&p);
        let c = &sol.curve;
        for i in 0..=10 {
            let s = length * i as f64 / 10.0;
            let st = c.eval(s);
            let m = moment + force[0] * (st.point[1] - point[1]) - force[1] * (st.point[0] - point[0]);
            prop_assert!((st.moment - m).abs() < 1e-12 * (1.0 + m.abs()));
            let from_kappa = match energy {
                Energy::Order(n) => (-1f64).powi(n as i32) * beta * st.curvature[2 * n],
                Energy::DesAlt => beta * (-st.curvature[2] + 2.0 * st.curvature[0].powi(3)),
            };
            prop_assert!((st.moment - from_kappa).abs() < 1e-12 * (1.0 + m.abs()));
            prop_assert!(st.curvature[2 * n + 1..].iter().all(|&v| v == 0.0));
            // Internal consistency, away from the clamped ends.
            if i == 0 || i == 10 {
                continue;
            }
            let h = 2e-3 * length;
            let tol = 1e-6;
            let dx = deriv(|s| c.eval(s).point[0], s, h);
            let dy = deriv(|s| c.eval(s).point[1], s, h);
            prop_assert!((dx - st.angle.cos()).abs() < tol && (dy - st.angle.sin()).abs() < tol);
            let dl = deriv(|s| c.eval(s).angle, s, h);
            prop_assert!((dl - st.curvature[0]).abs() < tol, "lambda' {} vs {}", dl, st.curvature[0]);
            for j in 0..2 * n {
                let dk = deriv(|s| c.eval(s).curvature[j], s, h);
                let want = st.curvature[j + 1];
                prop_assert!(
                    (dk - want).abs() < tol * (1.0 + want.abs()),
                    "kappa^({}) {} vs {}", j + 1, dk, want
                );
            }
        }
        // The energy against a quadrature of the density (Simpson on many samples: 401 are too
        // few for curvatures that grow like kappa^3 under DES-alt, whose Simpson error reached
        // 4e-8 relative on one case).
        let samples = c.samples(4001);
        let density = |st: &lath::PlaneState| match energy {
            Energy::Order(n) => st.curvature[n].powi(2),
            Energy::DesAlt => st.curvature[1].powi(2) + st.curvature[0].powi(4),
        };
        let h = length / 4000.0;
        let mut integral = density(&samples[0]) + density(&samples[4000]);
        for (i, st) in samples.iter().enumerate().take(4000).skip(1) {
            integral += if i % 2 == 1 { 4.0 } else { 2.0 } * density(st);
        }
        let want = 0.5 * beta * integral * h / 3.0;
        prop_assert!((sol.energy - want).abs() < 1e-8 * (1.0 + want), "energy {} vs {}", sol.energy, want);
    }
}

/// H = beta (kappa'^2 / 2 - kappa kappa'') + F . T is constant along a DES equilibrium.
#[test]
fn conserved_hamiltonian() {
    let force = [2.5, -1.5];
    let beta = 0.8;
    let mut p = problem(Energy::DES, &[1.0, -2.0], force, 0.7);
    p.stiffness = beta;
    p.length = 2.0;
    p.angle = 0.4;
    let sol = run(&p);
    let ham = |st: &lath::PlaneState| {
        let t = st.tangent();
        beta * (st.curvature[1].powi(2) / 2.0 - st.curvature[0] * st.curvature[2])
            + force[0] * t[0]
            + force[1] * t[1]
    };
    let h0 = ham(&sol.curve.eval(0.0));
    let mut worst: f64 = 0.0;
    for st in sol.curve.samples(101) {
        worst = worst.max((ham(&st) - h0).abs());
    }
    assert!(
        worst < 1e-9 * (1.0 + h0.abs()),
        "H drifts by {worst:e} (H = {h0})"
    );
}

/// Tightening the tolerance reduces the end point error, which stays near the tolerance.
#[test]
fn tolerance_sweep() {
    let cases = [
        {
            let mut p = problem(Energy::DES, &[1.0, -2.0], [-6.0, 2.0], 0.5);
            p.angle = 0.3;
            p.length = 2.0;
            p
        },
        {
            let mut p = problem(Energy::ELASTICA, &[], [-30.0, 5.0], 4.0);
            p.angle = 1.0;
            p
        },
        {
            let mut p = problem(Energy::DesAlt, &[0.8, 0.5], [3.0, 1.0], -0.4);
            p.angle = -0.5;
            p
        },
    ];
    for p in cases {
        let reference = march(&p, &Params::default().with_tolerance(1e-13))
            .unwrap()
            .curve
            .eval(p.length);
        let mut previous = f64::INFINITY;
        for tol in [1e-6, 1e-8, 1e-10] {
            let sol = march(&p, &Params::default().with_tolerance(tol)).unwrap();
            let end = sol.curve.eval(p.length);
            let err = (end.point[0] - reference.point[0]).hypot(end.point[1] - reference.point[1])
                / p.length;
            eprintln!(
                "{:?} tol {tol:e}: {} steps, error {err:.2e} L, estimate {:.2e}",
                p.energy, sol.report.iterations, sol.report.error_estimate
            );
            assert!(err < 10.0 * tol, "tol {tol:e}: error {err:e}");
            assert!(
                err < previous,
                "tol {tol:e}: error {err:e} not below {previous:e}"
            );
            previous = err;
        }
    }
}

/// Higher orders march too and keep their start data (order 4: 11 state values).
#[test]
fn order_four_runs() {
    let p = problem(
        Energy::Order(4),
        &[0.2, -0.1, 0.3, 0.0, 0.5, -0.2, 0.1, 0.4],
        [1.0, 0.5],
        0.3,
    );
    let sol = run(&p);
    let end = sol.curve.eval(1.0);
    assert!(end.point.iter().all(|v| v.is_finite()));
    assert!((end.moment - sol.curve.eval(1.0).curvature[8]).abs() < 1e-12);
    // With F = 0 and M0 = 0 the order-n equation makes kappa a polynomial of degree 2n - 1.
    let q = problem(
        Energy::Order(3),
        &[0.1, 0.2, -0.3, 0.4, 0.0, 0.6],
        [0.0, 0.0],
        0.0,
    );
    let sol = run(&q);
    for st in sol.curve.samples(11) {
        let s = st.s;
        let poly =
            0.1 + 0.2 * s - 0.3 * s * s / 2.0 + 0.4 * s.powi(3) / 6.0 + 0.6 * s.powi(5) / 120.0;
        assert!((st.curvature[0] - poly).abs() < 1e-10);
    }
}

#[test]
fn bad_input() {
    let mut p = problem(Energy::DES, &[0.5, 3.0], [0.0, 0.0], 0.0);
    p.angle = f64::NAN;
    match march(&p, &Params::default()) {
        Err(Error::Input { key, .. }) => assert_eq!(key, "start.angle"),
        other => panic!("expected an input error, got {other:?}"),
    }
    let mut p = problem(Energy::DES, &[0.5, 3.0], [0.0, 0.0], 0.0);
    p.length = -1.0;
    match march(&p, &Params::default()) {
        Err(Error::Input { key, .. }) => assert_eq!(key, "length"),
        other => panic!("expected an input error, got {other:?}"),
    }
    let p = problem(Energy::DES, &[0.5, 3.0], [0.0, 0.0], 0.0);
    for tolerance in [0.0, -1e-8, f64::NAN] {
        assert!(matches!(
            march(&p, &Params::default().with_tolerance(tolerance)),
            Err(Error::Input { .. })
        ));
    }
    let p = problem(Energy::Order(5), &[], [0.0, 0.0], 0.0);
    assert!(matches!(
        march(&p, &Params::default()),
        Err(Error::Input { .. })
    ));
}

/// Huge tension: the march grows like exp(s (P/beta)^(1/4)); it must fail cleanly or stay finite.
#[test]
fn huge_tension() {
    for energy in [
        Energy::DES,
        Energy::ELASTICA,
        Energy::DesAlt,
        Energy::Order(3),
    ] {
        let p = problem(
            energy,
            &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0][..2 * energy.order()],
            [1e9, 0.0],
            0.0,
        );
        let p = if energy == Energy::ELASTICA {
            MarchProblem { moment: 1.0, ..p }
        } else {
            p
        };
        match march(&p, &Params::default()) {
            Ok(sol) => {
                assert!(sol.energy.is_finite());
                assert!(sol.report.error_estimate.is_finite());
                for st in sol.curve.samples(101) {
                    assert!(st.point.iter().all(|v| v.is_finite()));
                    assert!(st.angle.is_finite() && st.moment.is_finite());
                    assert!(st.curvature.iter().all(|v| v.is_finite()));
                }
                eprintln!(
                    "{energy:?} huge tension: finite result, {} steps",
                    sol.report.iterations
                );
            }
            Err(Error::Numerical {
                reason,
                iterations,
                residual,
            }) => {
                assert!(!reason.is_empty() && residual.is_finite());
                eprintln!("{energy:?} huge tension: {reason} ({iterations} steps)");
            }
            Err(e) => panic!("unexpected error {e}"),
        }
    }
}
