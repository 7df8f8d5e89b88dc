//! Tests of `lath::space::solve`, the spatial spectral boundary value solver.

use lath::space::solve::{self as ssolve, Params};
use lath::space::{self, DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{End, Energy, PlaneCurve, PlaneProblem, N_DERIV};

fn plane_end(point: [f64; 2], angle: f64, kappa: f64) -> End {
    let mut curvature = [None; N_DERIV];
    curvature[0] = Some(kappa);
    End {
        point: Some(point),
        angle: Some(angle),
        curvature,
        ..Default::default()
    }
}

fn space_end(point: [f64; 2], angle: f64, kappa: f64) -> SpaceEnd {
    let (s, c) = angle.sin_cos();
    SpaceEnd {
        point: Some(DVec3::new(point[0], point[1], 0.0)),
        tangent: Some(DVec3::new(c, s, 0.0)),
        curvature: Some(DVec3::new(-s, c, 0.0) * kappa),
        ..Default::default()
    }
}

/// A plane problem clamped in position, angle and curvature at both ends, and its 3D form.
fn clamped(a: ([f64; 2], f64, f64), b: ([f64; 2], f64, f64)) -> (PlaneProblem, SpaceProblem) {
    let plane = PlaneProblem {
        start: plane_end(a.0, a.1, a.2),
        end: plane_end(b.0, b.1, b.2),
        ..Default::default()
    };
    let space = SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: space_end(a.0, a.1, a.2),
        end: space_end(b.0, b.1, b.2),
        torque: 0.0,
    };
    (plane, space)
}

fn r1() -> (PlaneProblem, SpaceProblem) {
    clamped(
        ([0.0, 0.0], 0.1, 0.5),
        ([0.5639404407930605, 0.6183675279793057], 2.1, 3.5),
    )
}

fn solve(p: &SpaceProblem) -> lath::space::SpaceSolution<ssolve::SpaceChebCurve> {
    let sol = space::solve(p, &Params::default()).expect("space solve");
    assert!(sol.report.converged);
    sol
}

#[test]
fn r1_in_3d() {
    let (plane, space) = r1();
    let reference = lath::solve(&plane, &lath::solve::Params::default()).unwrap();
    let sol = solve(&space);
    println!("{:?}", sol.report);
    let err = sol
        .curve
        .samples(101)
        .iter()
        .map(|st| {
            let p = reference.curve.eval(st.s).point;
            st.point.distance(DVec3::new(p[0], p[1], 0.0))
        })
        .fold(0.0, f64::max);
    println!("err {err:e} energy {} force {}", sol.energy, sol.force);
    assert!(err < 1e-10);
    assert!((sol.energy - 4.5).abs() < 1e-9);
}

#[test]
fn jacobian() {
    let (_, space) = r1();
    for e in [
        Energy::ELASTICA,
        Energy::DES,
        Energy::DesAlt,
        Energy::Order(2),
    ] {
        let mut p = space;
        p.energy = e;
        p.torque = 0.7;
        if e == Energy::ELASTICA {
            p.start.curvature = None;
            p.end.curvature = None;
        }
        let w = ssolve::jacobian_check(&p, 10, 3).unwrap();
        println!("{e:?}: {w:e}");
        assert!(w < 1e-6, "{e:?}: {w}");
    }
}

/// The march from complete start data (a known equilibrium), for end data.
fn marched(mp: &space::SpaceMarchProblem) -> lath::space::SpaceSolution<space::SpaceMarchCurve> {
    let params = lath::march::Params { tolerance: 1e-14 };
    space::march(mp, &params).expect("march")
}

/// Clamped (position, tangent, curvature) at both ends to the data of a known curve.
fn clamp_to(c: &impl SpaceCurve, energy: Energy, torque: f64) -> SpaceProblem {
    let end = |s: f64| {
        let st = c.eval(s);
        SpaceEnd {
            point: Some(st.point),
            tangent: Some(st.tangent),
            curvature: Some(st.curvature_vector()),
            ..Default::default()
        }
    };
    SpaceProblem {
        length: c.length(),
        stiffness: 1.0,
        energy,
        start: end(0.0),
        end: end(c.length()),
        torque,
    }
}

fn helix() -> SpaceProblem {
    let (kappa, tau, l) = (2.0f64, 0.7f64, 3.0);
    let w = kappa.hypot(tau);
    let (r, h) = (kappa / (w * w), tau / (w * w));
    let at = |s: f64| {
        let (sn, cs) = (w * s).sin_cos();
        let t = DVec3::new(-r * w * sn, r * w * cs, h * w);
        let k = DVec3::new(-r * w * w * cs, -r * w * w * sn, 0.0);
        SpaceEnd {
            point: Some(DVec3::new(r * cs, r * sn, h * w * s)),
            tangent: Some(t),
            curvature: Some(k),
            ..Default::default()
        }
    };
    SpaceProblem {
        length: l,
        stiffness: 1.0,
        energy: Energy::DES,
        start: at(0.0),
        end: at(l),
        torque: 0.0,
    }
}

#[test]
fn r5_helix() {
    let p = helix();
    let sol = solve(&p);
    println!(
        "{:?}\nenergy {} force {}",
        sol.report, sol.energy, sol.force
    );
    assert!((sol.energy - 2.94).abs() < 1e-9);
    assert!((sol.force - DVec3::Z * 5.206289658672479).length() < 1e-8);
}

#[test]
fn r6_torque() {
    let mp = space::SpaceMarchProblem {
        length: 2.0,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        curvature: {
            let mut c = [DVec3::ZERO; N_DERIV];
            c[0] = DVec3::new(0.0, 0.5, -0.3);
            c[1] = DVec3::new(0.0, 1.5, 0.8);
            c
        },
        torque: Some(-0.85),
        ..Default::default()
    };
    let m = marched(&mp);
    let p = clamp_to(&m.curve, Energy::DES, -0.85);
    let sol = solve(&p);
    println!(
        "{:?}\nenergy {} force {}",
        sol.report, sol.energy, sol.force
    );
    let end = sol.curve.eval(2.0).point;
    assert!((end - DVec3::new(0.28111919, 0.80339854, 0.21063946)).length() < 1e-8);
    assert!(sol.force.length() < 1e-9);
    for st in sol.curve.samples(11) {
        assert!(st.moment.length() < 1e-9, "{}", st.moment);
    }
}

fn fig7(a: f64, mu: f64, energy: Energy) -> SpaceProblem {
    let end = |x: f64| SpaceEnd {
        point: Some(DVec3::new(x, 0.0, 0.0)),
        curvature: Some(DVec3::ZERO),
        curvature_rate: Some(DVec3::ZERO),
        ..Default::default()
    };
    SpaceProblem {
        length: 2.0,
        stiffness: 1.0,
        energy,
        start: end(-a),
        end: end(a),
        torque: mu,
    }
}

#[test]
fn fig7_vs_fem() {
    let p = fig7(0.6, 30.0, Energy::DES);
    let sol = solve(&p);
    println!(
        "{:?}\nenergy {} force {}",
        sol.report, sol.energy, sol.force
    );
    let params = lath::fem::Params {
        degree: 5,
        elements: 24,
        ..Default::default()
    };
    let f = lath::fem::solve(&p, &params).unwrap();
    println!("fem energy {} force {}", f.energy, f.force);
    for st in sol.curve.samples(5) {
        println!("{} {}", st.point, f.curve.eval(st.s).point);
    }
}
