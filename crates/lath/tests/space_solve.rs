//! Tests of `lath::space::bvp`, the spatial spectral boundary value solver.

mod common;

use common::{clamped, fig7, r1};
use lath::space::bvp::{self as ssolve, Params};
use lath::space::{self, DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{Energy, PlaneCurve, N_DERIV};

fn solve(p: &SpaceProblem) -> lath::space::SpaceSolution<ssolve::SpaceChebCurve> {
    let sol = space::bvp::solve(p, &Params::default()).expect("space solve");
    assert!(sol.report.converged);
    sol
}

#[test]
fn r1_in_3d() {
    let (plane, space) = r1();
    let reference = lath::plane::bvp::solve(&plane, &lath::plane::bvp::Params::default()).unwrap();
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

/// The march from complete start data (a known equilibrium), for end data.
fn marched(mp: &space::SpaceMarchProblem) -> lath::space::SpaceSolution<space::SpaceMarchCurve> {
    let params = lath::plane::march::Params::default().with_tolerance(1e-14);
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

/// Rotation by `angle` about the unit `axis` (Rodrigues).
fn rotate(v: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * (axis.dot(v) * (1.0 - c))
}

fn map_end(e: &SpaceEnd, f: &dyn Fn(DVec3) -> DVec3, g: &dyn Fn(DVec3) -> DVec3) -> SpaceEnd {
    SpaceEnd {
        point: e.point.map(f),
        force: e.force.map(g),
        tangent: e.tangent.map(g),
        moment: e.moment.map(g),
        curvature: e.curvature.map(g),
        curvature_rate: e.curvature_rate.map(g),
    }
}

/// `problem` moved by the rigid motion `p -> o + R p` (`R` a rotation about `axis`).
fn moved(p: &SpaceProblem, axis: DVec3, angle: f64, o: DVec3) -> SpaceProblem {
    let f = move |v: DVec3| o + rotate(v, axis, angle);
    let g = move |v: DVec3| rotate(v, axis, angle);
    SpaceProblem {
        start: map_end(&p.start, &f, &g),
        end: map_end(&p.end, &f, &g),
        ..*p
    }
}

/// The largest distance between two curves over 101 samples, after mapping the first.
fn distance(a: &impl SpaceCurve, b: &impl SpaceCurve, map: &dyn Fn(DVec3) -> DVec3) -> f64 {
    a.samples(101)
        .iter()
        .zip(b.samples(101))
        .map(|(p, q)| map(p.point).distance(q.point))
        .fold(0.0, f64::max)
}

/// The plane solver's curve in 3D, in the plane `z = 0` moved by `p -> o + R p`.
fn plane_distance(
    plane: &impl PlaneCurve,
    c: &impl SpaceCurve,
    axis: DVec3,
    angle: f64,
    o: DVec3,
    flip: bool,
) -> f64 {
    c.samples(101)
        .iter()
        .map(|st| {
            let p = plane.eval(st.s).point;
            let y = if flip { -p[1] } else { p[1] };
            (o + rotate(DVec3::new(p[0], y, 0.0), axis, angle)).distance(st.point)
        })
        .fold(0.0, f64::max)
}

/// Plane problems written in 3D, in the `x, y` plane and in a tilted plane, reproduce the
/// plane solver's curve to 1e-10: R1 (DES), the buckled R3 arches (d = 0.9, 0.5), the elastica
/// and DES-alt between the R1 end data.
#[test]
fn plane_problems_in_3d_reproduce_the_plane_solver() {
    let mut cases = vec![
        r1(),
        clamped(([0.0, 0.0], 0.0, 0.0), ([0.9, 0.0], 0.0, 0.0)),
        clamped(([0.0, 0.0], 0.0, 0.0), ([0.5, 0.0], 0.0, 0.0)),
    ];
    let (mut pe, mut se) = r1();
    pe.energy = Energy::ELASTICA;
    se.energy = Energy::ELASTICA;
    pe.start.curvature[0] = None;
    pe.end.curvature[0] = None;
    se.start.curvature = None;
    se.end.curvature = None;
    cases.push((pe, se));
    let (mut pa, mut sa) = r1();
    pa.energy = Energy::DesAlt;
    sa.energy = Energy::DesAlt;
    cases.push((pa, sa));
    let axis = DVec3::new(1.0, -2.0, 0.7).normalize();
    let o = DVec3::new(0.3, -1.0, 2.0);
    for (plane, space) in cases {
        let reference =
            lath::plane::bvp::solve(&plane, &lath::plane::bvp::Params::default()).unwrap();
        for (angle, o) in [(0.0, DVec3::ZERO), (1.1, o)] {
            let p = moved(&space, axis, angle, o);
            let sol = solve(&p);
            let mut err = plane_distance(&reference.curve, &sol.curve, axis, angle, o, false).min(
                plane_distance(&reference.curve, &sol.curve, axis, angle, o, true),
            );
            if sol
                .report
                .notes
                .iter()
                .any(|n| n.contains("unchanged by rotations"))
            {
                // the data are symmetric about the chord (R3): the solver's gauge picks the
                // plane through the chord; compare along and away from the chord
                let a = p.start.point.unwrap();
                let c = (p.end.point.unwrap() - a).normalize();
                err = sol
                    .curve
                    .samples(101)
                    .iter()
                    .map(|st| {
                        let q = reference.curve.eval(st.s).point;
                        let d = st.point - a;
                        let along = d.dot(c);
                        let away = (d - c * along).length();
                        (along - q[0]).abs().max((away - q[1].abs()).abs())
                    })
                    .fold(0.0, f64::max);
                // the midpoint in the gauge plane: spanned by the chord and perpendiculars(c)[0]
                let mid = sol.curve.eval(0.5).point - a;
                let a0 = if c.z.abs() < 0.9 { DVec3::Z } else { DVec3::X };
                let n2 = c.cross(a0.cross(c).normalize());
                assert!(mid.dot(n2).abs() < 1e-12, "gauge {}", mid.dot(n2));
            }
            println!(
                "{:?} rotated {angle}: {err:.1e}, energy {} (plane {}), {} nodes",
                plane.energy, sol.energy, reference.energy, sol.report.nodes
            );
            assert!(err < 1e-10, "{err}");
            assert!((sol.energy - reference.energy).abs() < 1e-9 * (1.0 + reference.energy));
            let f = rotate(
                DVec3::new(reference.force[0], reference.force[1], 0.0),
                axis,
                angle,
            );
            let fl = rotate(
                DVec3::new(reference.force[0], -reference.force[1], 0.0),
                axis,
                angle,
            );
            let ferr = (sol.force - f).length().min((sol.force - fl).length());
            assert!(
                ferr < 1e-7 * (1.0 + f.length()),
                "force {} vs {f}",
                sol.force
            );
        }
    }
}

/// Clamped at both ends to the data of a marched curve: the solution is that curve.
fn reproduces_march(mp: &space::SpaceMarchProblem, energy: Energy) -> f64 {
    let m = marched(mp);
    let p = clamp_to(&m.curve, energy, m.torque);
    let sol = solve(&p);
    let err = distance(&sol.curve, &m.curve, &|p| p);
    println!(
        "march reproduced to {err:.1e} ({} nodes, {} iterations, force {} vs {})",
        sol.report.nodes, sol.report.iterations, sol.force, m.force
    );
    check_invariants(&sol);
    err
}

fn curvatures(k0: DVec3, k1: DVec3) -> [DVec3; N_DERIV] {
    let mut c = [DVec3::ZERO; N_DERIV];
    c[0] = k0;
    c[1] = k1;
    c
}

/// No Frenet singularity: a non-planar equilibrium (under a force) starting at `kappa = 0`,
/// and one through a near-inflection, solve like any other.
#[test]
fn curves_through_zero_curvature() {
    let base = space::SpaceMarchProblem {
        length: 1.0,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        force: DVec3::new(2.0, -3.0, 5.0),
        moment: DVec3::new(0.0, 1.0, -2.0),
        ..Default::default()
    };
    let zero_start = space::SpaceMarchProblem {
        curvature: curvatures(DVec3::ZERO, DVec3::new(0.0, 2.0, 1.0)),
        ..base
    };
    let m = marched(&zero_start);
    assert!(m.curve.eval(0.0).curvature() == 0.0);
    let zmax = m
        .curve
        .samples(51)
        .iter()
        .map(|s| s.point.z.abs())
        .fold(0.0, f64::max);
    assert!(zmax > 0.05, "non-planar");
    assert!(reproduces_march(&zero_start, Energy::DES) < 1e-10);
    // k = (1, 0.3) + s (-2, -0.6) + a force: kappa dips close to 0 near s = 0.5
    let dip = space::SpaceMarchProblem {
        curvature: curvatures(DVec3::new(0.0, 1.0, 0.3), DVec3::new(0.0, -2.0, -0.6)),
        force: DVec3::new(0.01, 0.02, -0.01),
        moment: DVec3::ZERO,
        ..base
    };
    let m = marched(&dip);
    let kmin = m
        .curve
        .samples(201)
        .iter()
        .map(|s| s.curvature())
        .fold(f64::MAX, f64::min);
    println!("minimum curvature {kmin:.2e}");
    assert!(kmin < 1e-2);
    assert!(reproduces_march(&dip, Energy::DES) < 1e-10);
}

/// Random clamped problems for the other energies: between the end data of marched curves.
#[test]
fn other_energies_reproduce_marched_curves() {
    for energy in [Energy::ELASTICA, Energy::DesAlt, Energy::Order(2)] {
        let mp = space::SpaceMarchProblem {
            length: 1.0,
            energy,
            tangent: DVec3::X,
            frame: Some(DVec3::Y),
            curvature: curvatures(DVec3::new(0.0, 1.0, 0.5), DVec3::new(0.0, -0.5, 1.0)),
            force: DVec3::new(1.0, -2.0, 1.5),
            moment: DVec3::new(0.5, 0.2, 1.0),
            ..Default::default()
        };
        let m = marched(&mp);
        let mut p = clamp_to(&m.curve, energy, m.torque);
        if energy == Energy::ELASTICA {
            p.start.curvature = None;
            p.end.curvature = None;
        }
        if energy == Energy::Order(2) {
            p.start.curvature_rate = Some(m.curve.eval(0.0).curvature_rate_vector());
            p.end.curvature_rate = Some(m.curve.eval(1.0).curvature_rate_vector());
        }
        let sol = solve(&p);
        let err = distance(&sol.curve, &m.curve, &|p| p);
        println!("{energy:?}: {err:.1e}, {} nodes", sol.report.nodes);
        assert!(err < 1e-10, "{energy:?}: {err}");
        check_invariants(&sol);
    }
}

/// R7: `C` and `H` constant along the solution, `C` the torque.
fn check_invariants(sol: &lath::space::SpaceSolution<ssolve::SpaceChebCurve>) {
    let st = sol.curve.samples(41);
    let ih: Vec<[f64; 2]> = st
        .iter()
        .map(|s| space::invariants(sol.energy_kind, sol.stiffness, sol.force, s))
        .collect();
    let scale = 1.0 + sol.force.length() + sol.torque.abs() + ih[0][1].abs();
    for v in &ih {
        assert!(
            (v[0] - sol.torque).abs() < 1e-8 * scale,
            "C {} vs {}",
            v[0],
            sol.torque
        );
        assert!(
            (v[1] - ih[0][1]).abs() < 1e-8 * scale,
            "H {} vs {}",
            v[1],
            ih[0][1]
        );
    }
}

#[test]
fn invariants_on_the_reference_problems() {
    for p in [helix(), fig7(0.6, 30.0, Energy::DES)] {
        check_invariants(&solve(&p));
    }
}

/// A random-looking clamped 3D problem (between marched end data, under a force).
fn random_clamped() -> SpaceProblem {
    let mp = space::SpaceMarchProblem {
        length: 1.0,
        tangent: DVec3::new(0.0, 1.0, 0.0),
        frame: Some(DVec3::Z),
        curvature: curvatures(DVec3::new(1.0, 0.0, 0.2), DVec3::new(-0.4, 0.0, 1.5)),
        force: DVec3::new(-3.0, 4.0, 2.0),
        moment: DVec3::new(1.0, -1.0, 0.5),
        ..Default::default()
    };
    let m = marched(&mp);
    clamp_to(&m.curve, Energy::DES, m.torque)
}

/// dE/d(end point) = F (the end force), by central differences, on torque-free problems (a
/// torque does work on the twist, so E alone is not the potential then).
#[test]
fn energy_gradient_is_the_end_force() {
    let mut p = helix();
    p.end.point = Some(p.end.point.unwrap() + DVec3::new(0.05, -0.1, 0.02));
    let sol = solve(&p);
    assert!(sol.force.x.abs() > 0.1 && sol.force.y.abs() > 0.1);
    let h = 1e-5;
    let e = |d: DVec3| {
        let mut q = p;
        q.end.point = Some(p.end.point.unwrap() + d);
        solve(&q).energy
    };
    let fd = DVec3::new(
        (e(DVec3::X * h) - e(-DVec3::X * h)) / (2.0 * h),
        (e(DVec3::Y * h) - e(-DVec3::Y * h)) / (2.0 * h),
        (e(DVec3::Z * h) - e(-DVec3::Z * h)) / (2.0 * h),
    );
    println!("dE/dr(L) = {fd}, F = {}", sol.force);
    assert!((fd - sol.force).length() < 1e-6 * (1.0 + sol.force.length()));
}

/// Rotating and mirroring the data rotates and mirrors the solution; reversing the direction
/// of the curve gives the same curve.
#[test]
fn rotation_mirror_and_reversal() {
    let p = random_clamped();
    let sol = solve(&p);
    let axis = DVec3::new(0.2, 0.9, -0.4).normalize();
    let o = DVec3::new(1.0, 2.0, 3.0);
    let r = solve(&moved(&p, axis, 2.0, o));
    let err = distance(&sol.curve, &r.curve, &|v| o + rotate(v, axis, 2.0));
    assert!(err < 1e-10, "rotation {err}");
    assert!((r.force - rotate(sol.force, axis, 2.0)).length() < 1e-8 * sol.force.length());
    assert!((r.energy - sol.energy).abs() < 1e-10 * sol.energy);
    let mirror = |v: DVec3| DVec3::new(v.x, v.y, -v.z);
    let mp = SpaceProblem {
        start: map_end(&p.start, &mirror, &mirror),
        end: map_end(&p.end, &mirror, &mirror),
        torque: -p.torque,
        ..p
    };
    let m = solve(&mp);
    let err = distance(&sol.curve, &m.curve, &mirror);
    assert!(err < 1e-10, "mirror {err}");
    // reversal: s -> L - s, T -> -T, K -> K, X -> -X, the torque unchanged
    let rev = |e: &SpaceEnd| SpaceEnd {
        tangent: e.tangent.map(|t| -t),
        curvature_rate: e.curvature_rate.map(|x| -x),
        ..*e
    };
    let rp = SpaceProblem {
        start: rev(&p.end),
        end: rev(&p.start),
        ..p
    };
    let rs = solve(&rp);
    let l = p.length;
    let err = sol
        .curve
        .samples(101)
        .iter()
        .map(|st| st.point.distance(rs.curve.eval(l - st.s).point))
        .fold(0.0, f64::max);
    assert!(err < 1e-10, "reversal {err}");
    assert!((rs.energy - sol.energy).abs() < 1e-10 * sol.energy);
    assert!((rs.torque - sol.torque).abs() < 1e-12);
}

/// R6 under its torque reversed: still solved (a different curve), and the torque in `C`.
#[test]
fn r6_reversed() {
    let mp = space::SpaceMarchProblem {
        length: 2.0,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        curvature: curvatures(DVec3::new(0.0, 0.5, -0.3), DVec3::new(0.0, 1.5, 0.8)),
        torque: Some(-0.85),
        ..Default::default()
    };
    let m = marched(&mp);
    let p = clamp_to(&m.curve, Energy::DES, -0.85);
    let rev = |e: &SpaceEnd| SpaceEnd {
        tangent: e.tangent.map(|t| -t),
        ..*e
    };
    let rp = SpaceProblem {
        start: rev(&p.end),
        end: rev(&p.start),
        ..p
    };
    let rs = solve(&rp);
    let err = m
        .curve
        .samples(101)
        .iter()
        .map(|st| st.point.distance(rs.curve.eval(2.0 - st.s).point))
        .fold(0.0, f64::max);
    println!("R6 reversed: {err:.1e}, force {}", rs.force);
    assert!(err < 1e-10);
    check_invariants(&rs);
}

fn fem(p: &SpaceProblem, elements: usize) -> lath::space::fem::FemSolution {
    let params = lath::space::fem::Params::default()
        .with_degree(5)
        .with_elements(elements);
    lath::space::fem::solve(p, &params).expect("fem")
}

/// The paper's Fig. 7: symmetric in plan, antisymmetric in elevation, `kappa = kappa' = 0` at
/// the ends; the finite elements agree within their error (to a half-turn about the chord, the
/// gauge of the rotation about it).
#[test]
fn fig7_agrees_with_the_finite_elements() {
    for (mu, energy) in [
        (30.0, Energy::DES),
        (60.0, Energy::DES),
        (30.0, Energy::DesAlt),
    ] {
        let p = fig7(0.6, mu, energy);
        let sol = solve(&p);
        let c = &sol.curve;
        let n = 101;
        let st = c.samples(n);
        let (mut plan, mut elev) = (0.0f64, 0.0f64);
        for i in 0..n {
            let (a, b) = (st[i].point, st[n - 1 - i].point);
            plan = plan.max((a.x + b.x).abs()).max((a.y - b.y).abs());
            elev = elev.max((a.z + b.z).abs());
        }
        assert!(plan < 1e-10 && elev < 1e-10, "{plan} {elev}");
        for e in [c.eval(0.0), c.eval(2.0)] {
            assert!(e.curvature() < 1e-10 && e.curvature_rate().abs() < 1e-9);
        }
        let f = fem(&p, 24);
        let half = |v: DVec3| DVec3::new(v.x, -v.y, -v.z);
        let err = distance(&f.curve, c, &|v| v).min(distance(&f.curve, c, &half));
        let ferr = (f.force - sol.force)
            .length()
            .min((half(f.force) - sol.force).length());
        println!(
            "Fig. 7 {energy:?} mu {mu}: fem distance {err:.1e}, energy {} vs {}, force {} vs {},              {} nodes, {} iterations, notes {:?}",
            sol.energy, f.energy, sol.force, f.force, sol.report.nodes, sol.report.iterations,
            sol.report.notes
        );
        assert!(err < 1e-4, "{err}");
        assert!((f.energy - sol.energy).abs() < 1e-4 * sol.energy);
        assert!(ferr < 1e-3 * sol.force.length(), "{ferr}");
        check_invariants(&sol);
    }
}

/// Beyond the fold of the torque continuation (near 96) the finite element curve starts the
/// collocation Newton: Fig. 7 at torque 100 solves, on the finite elements' branch, with the
/// symmetry of the set-up and within their error.
#[test]
fn fig7_beyond_the_torque_fold_starts_from_the_finite_elements() {
    let p = fig7(0.6, 100.0, Energy::DES);
    let sol = solve(&p);
    assert!(
        sol.report
            .notes
            .iter()
            .any(|n| n.contains("finite element curve")),
        "{:?}",
        sol.report.notes
    );
    let c = &sol.curve;
    let n = 101;
    let st = c.samples(n);
    let (mut plan, mut elev) = (0.0f64, 0.0f64);
    for i in 0..n {
        let (a, b) = (st[i].point, st[n - 1 - i].point);
        plan = plan.max((a.x + b.x).abs()).max((a.y - b.y).abs());
        elev = elev.max((a.z + b.z).abs());
    }
    assert!(plan < 1e-9 && elev < 1e-9, "{plan} {elev}");
    let f = fem(&p, 24);
    let half = |v: DVec3| DVec3::new(v.x, -v.y, -v.z);
    let err = distance(&f.curve, c, &|v| v).min(distance(&f.curve, c, &half));
    assert!(err < 1e-4, "{err}");
    assert!((f.energy - sol.energy).abs() < 1e-4 * sol.energy);
    check_invariants(&sol);
}

/// The finite elements agree on R1, R6 and a random clamped problem.
#[test]
fn agrees_with_the_finite_elements() {
    let mp = space::SpaceMarchProblem {
        length: 2.0,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        curvature: curvatures(DVec3::new(0.0, 0.5, -0.3), DVec3::new(0.0, 1.5, 0.8)),
        torque: Some(-0.85),
        ..Default::default()
    };
    let r6 = clamp_to(&marched(&mp).curve, Energy::DES, -0.85);
    for (p, tol) in [(r1().1, 1e-9), (r6, 1e-5), (random_clamped(), 1e-7)] {
        let sol = solve(&p);
        // the finite elements from their default guess, else from this curve
        let params = lath::space::fem::Params::default()
            .with_degree(5)
            .with_elements(32);
        let l = p.length;
        let f = lath::space::fem::solve(&p, &params)
            .or_else(|_| {
                lath::space::fem::solve_with_guess(&p, &params, &|u| sol.curve.eval(u * l).point)
            })
            .expect("fem");
        let err = distance(&f.curve, &sol.curve, &|v| v);
        println!(
            "fem distance {err:.1e}, energy {} vs {}",
            sol.energy, f.energy
        );
        assert!(err < tol, "{err}");
        assert!((f.energy - sol.energy).abs() < 1e2 * tol * (1.0 + sol.energy));
    }
}

#[test]
fn bad_input_is_refused() {
    let (_, p) = r1();
    let input = |p: &SpaceProblem| {
        matches!(
            space::bvp::solve(p, &Params::default()),
            Err(lath::Error::Input { .. })
        )
    };
    let mut taut = fig7(1.0, 0.0, Energy::DES);
    assert!(input(&taut));
    taut.end.point = Some(DVec3::new(1.5, 0.0, 0.0));
    assert!(input(&taut));
    let mut bad = p;
    bad.start.curvature = Some(DVec3::new(0.5, 0.5, 0.0));
    assert!(input(&bad), "curvature not perpendicular to the tangent");
    let mut bad = p;
    bad.start.tangent = Some(DVec3::ZERO);
    assert!(input(&bad));
    let mut bad = p;
    bad.start.force = Some(DVec3::X);
    assert!(input(&bad), "force at a placed end");
    let mut bad = p;
    bad.end.point = Some(DVec3::new(f64::NAN, 0.0, 0.0));
    assert!(input(&bad));
    let mut bad = p;
    bad.length = -1.0;
    assert!(input(&bad));
    let mut bad = p;
    bad.start.tangent = None;
    bad.start.curvature = Some(DVec3::Y);
    assert!(input(&bad), "non-zero curvature with a free tangent");
    let mut bad = p;
    bad.energy = Energy::ELASTICA;
    assert!(
        input(&bad),
        "the elastica takes no curvature with a tangent"
    );
    let free = SpaceProblem {
        start: SpaceEnd {
            point: Some(DVec3::ZERO),
            ..Default::default()
        },
        end: SpaceEnd::default(),
        ..p
    };
    assert!(input(&free), "orientation undetermined");
    let tol = Params::default().with_tolerance(0.0);
    assert!(matches!(
        space::bvp::solve(&p, &tol),
        Err(lath::Error::Input { .. })
    ));
    let few = Params::default().with_max_iterations(0);
    assert!(matches!(
        space::bvp::solve(&random_clamped(), &few),
        Err(lath::Error::Numerical { .. })
    ));
}

mod random {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

        /// Random clamped problems between the end data of marched equilibria (moderate
        /// curvature and force): solved, meeting their end conditions, with constant `H`, `C`.
        #[test]
        fn random_clamped_problems(
            k in prop::array::uniform4(-2.0f64..2.0),
            f in prop::array::uniform3(-5.0f64..5.0),
            m in prop::array::uniform3(-2.0f64..2.0),
        ) {
            let mp = space::SpaceMarchProblem {
                length: 1.0,
                tangent: DVec3::X,
                frame: Some(DVec3::Y),
                curvature: curvatures(DVec3::new(0.0, k[0], k[1]), DVec3::new(0.0, k[2], k[3])),
                force: DVec3::from_array(f),
                moment: DVec3::from_array(m),
                ..Default::default()
            };
            let mc = marched(&mp);
            let p = clamp_to(&mc.curve, Energy::DES, mc.torque);
            let sol = solve(&p);
            for (e, s) in [(&p.start, 0.0), (&p.end, 1.0)] {
                let st = sol.curve.eval(s);
                prop_assert!(st.point.distance(e.point.unwrap()) < 1e-10);
                prop_assert!(st.tangent.distance(e.tangent.unwrap()) < 1e-10);
                prop_assert!(st.curvature_vector().distance(e.curvature.unwrap()) < 1e-8);
            }
            check_invariants(&sol);
        }
    }
}

/// Applied loads at a free end: a cantilever clamped at the start with a force and a moment at
/// its free end; the internal force is the applied one, the end moment's perpendicular part is
/// the applied one's, the finite elements agree, and the reversed problem (the loads applied at
/// the start) gives the same curve.
#[test]
fn applied_loads_at_a_free_end() {
    let force = DVec3::new(0.8, -1.5, 0.6);
    let moment = DVec3::new(0.3, 0.5, -0.4);
    let p = SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: SpaceEnd {
            point: Some(DVec3::ZERO),
            tangent: Some(DVec3::X),
            curvature: Some(DVec3::Y * 0.5),
            ..Default::default()
        },
        end: SpaceEnd {
            force: Some(force),
            moment: Some(moment),
            ..Default::default()
        },
        torque: 0.0,
    };
    let sol = solve(&p);
    assert!((sol.force - force).length() < 1e-10, "{}", sol.force);
    let e = sol.curve.eval(1.0);
    let perp = |m: DVec3| m - e.tangent * m.dot(e.tangent);
    assert!(
        (perp(e.moment) - perp(moment)).length() < 1e-9,
        "{}",
        e.moment
    );
    assert!(e.curvature_rate_vector().length() < 1e-9);
    check_invariants(&sol);
    let params = lath::space::fem::Params::default()
        .with_degree(5)
        .with_elements(16);
    let f =
        lath::space::fem::solve_with_guess(&p, &params, &|u| sol.curve.eval(u).point).expect("fem");
    let err = distance(&f.curve, &sol.curve, &|v| v);
    println!(
        "cantilever: fem distance {err:.1e}, energy {} vs {}",
        sol.energy, f.energy
    );
    assert!(err < 1e-7, "{err}");
    // reversed: the free end first, its loads applied there
    let rp = SpaceProblem {
        start: SpaceEnd {
            force: Some(force),
            moment: Some(moment),
            ..Default::default()
        },
        end: SpaceEnd {
            point: Some(DVec3::ZERO),
            tangent: Some(-DVec3::X),
            curvature: Some(DVec3::Y * 0.5),
            ..Default::default()
        },
        ..p
    };
    let rs = solve(&rp);
    let shift = rs.curve.eval(1.0).point;
    let err = sol
        .curve
        .samples(101)
        .iter()
        .map(|st| st.point.distance(rs.curve.eval(1.0 - st.s).point - shift))
        .fold(0.0, f64::max);
    println!("cantilever reversed: {err:.1e}, force {}", rs.force);
    assert!(err < 1e-10, "{err}");
    assert!(
        (rs.force + force).length() < 1e-10,
        "internal force {}",
        rs.force
    );
}
