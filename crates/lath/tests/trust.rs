//! No wrong curve reported as converged: cases where a solver once returned a curve that
//! missed its conditions, and seeded random problems whose every returned curve is checked
//! here, independently of the solvers' own check, against the conditions it was given.

use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{End, Energy, Error, PlaneCurve, PlaneProblem};

mod common;
#[path = "../examples/support/grid.rs"]
#[allow(dead_code)]
mod grid;

use common::plane_end;
use grid::Rng;

fn clamp_end(point: DVec3, tangent: DVec3, curvature: DVec3) -> SpaceEnd {
    SpaceEnd {
        point: Some(point),
        tangent: Some(tangent),
        curvature: Some(curvature),
        ..SpaceEnd::default()
    }
}

/// The largest distance of the returned ends from the stated point, tangent and curvature.
fn space_miss(p: &SpaceProblem, c: &impl SpaceCurve) -> f64 {
    let mut worst = 0.0f64;
    for (e, s) in [(&p.start, 0.0), (&p.end, c.length())] {
        let st = c.eval(s);
        worst = worst
            .max(st.point.distance(e.point.unwrap()))
            .max(st.tangent.distance(e.tangent.unwrap()))
            .max(st.curvature_vector().distance(e.curvature.unwrap()) / 10.0);
    }
    worst
}

/// The minimal case: the end tangent (0, -1, 0) once came back as (0, 1, 0), with
/// `converged: true` and residual 1e-14, because `e_j . T = 0` for the two perpendiculars
/// of `t` holds for `T = -t` too.
#[test]
fn a_clamped_end_tangent_is_not_reversed() {
    let p = SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: clamp_end(DVec3::ZERO, DVec3::X, DVec3::ZERO),
        end: clamp_end(DVec3::new(0.5, 0.0, 0.0), -DVec3::Y, 2.0 * DVec3::Z),
        torque: 0.0,
    };
    let sol = lath::space::bvp::solve(&p, &lath::space::bvp::Params::default()).unwrap();
    let end = sol.curve.eval(1.0);
    assert!(
        end.tangent.distance(-DVec3::Y) < 1e-9,
        "end tangent {}",
        end.tangent
    );
    assert!(space_miss(&p, &sol.curve) < 1e-9);
}

/// Seeded random clamped spatial problems (end point within 0.9 L, any tangents, curvatures
/// up to 3 across them): every curve returned meets its end data. Before the tangent rows
/// were made one-sided, about one in eight came back with a reversed end tangent.
#[test]
fn random_clamped_space_problems_meet_their_data() {
    let mut rng = Rng(18);
    let (mut solved, mut refused) = (0, 0);
    for case in 0..24 {
        let mut end = || {
            let t = rng.direction();
            let k = t.cross(rng.direction()).normalize() * rng.uniform(0.0, 3.0);
            (t, k)
        };
        let ((t0, k0), (t1, k1)) = (end(), end());
        let r1 = rng.direction() * rng.uniform(0.1, 0.9);
        let p = SpaceProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            start: clamp_end(DVec3::ZERO, t0, k0),
            end: clamp_end(r1, t1, k1),
            torque: 0.0,
        };
        match lath::space::bvp::solve(&p, &lath::space::bvp::Params::default()) {
            Ok(sol) => {
                let miss = space_miss(&p, &sol.curve);
                assert!(
                    miss < 1e-8,
                    "case {case}: returned a curve missing by {miss:e}"
                );
                solved += 1;
            }
            Err(Error::Numerical { .. }) => refused += 1,
            Err(e) => panic!("case {case}: {e}"),
        }
    }
    println!("solved {solved}, refused {refused}");
    assert!(solved >= 18, "solved {solved} of 24");
}

/// The huge-force plane case (an internal force near 1e10 with boundary layers at the
/// ends): once returned as converged with the end curvature missed by 1.3e-7. Now either a
/// curve that meets every end condition or a numerical refusal.
#[test]
fn a_plane_curve_under_a_huge_force_is_right_or_refused() {
    let p = PlaneProblem {
        start: plane_end([0.0, 0.0], -2.129085630644929, 8.660598928458136),
        end: plane_end(
            [-0.974547328321661, 0.1494803067248639],
            2.5026727240405044,
            -3.650075783161217,
        ),
        ..PlaneProblem::default()
    };
    match lath::plane::bvp::solve(&p, &lath::plane::bvp::Params::default()) {
        Ok(sol) => {
            for (e, s) in [(&p.start, 0.0), (&p.end, 1.0)] {
                let st = sol.curve.eval(s);
                let q = e.point.unwrap();
                assert!((st.point[0] - q[0]).hypot(st.point[1] - q[1]) < 1e-9);
                assert!((st.angle - e.angle.unwrap()).abs() < 1e-9);
                let k = e.curvature[0].unwrap();
                assert!((st.curvature[0] - k).abs() < 1e-9 * (1.0 + k.abs()));
            }
        }
        Err(Error::Numerical { reason, .. }) => assert!(reason.contains("misses"), "{reason}"),
        Err(e) => panic!("{e}"),
    }
}

/// Tolerances below what double precision can reach are bad input, for every solver.
#[test]
fn a_tolerance_out_of_reach_is_bad_input() {
    let problem = lath::Problem::Plane(PlaneProblem {
        start: End {
            point: Some([0.0, 0.0]),
            angle: Some(0.0),
            ..End::default()
        },
        end: End {
            point: Some([0.9, 0.0]),
            angle: Some(0.3),
            ..End::default()
        },
        ..PlaneProblem::default()
    });
    for tol in [1e-30, 1e-320, 0.0, 1.0] {
        match lath::solve(&problem, &lath::Params::default().with_tolerance(tol)) {
            Err(Error::Input { key, .. }) => assert_eq!(key, "tolerance"),
            other => panic!("tolerance {tol}: {:?}", other.map(|s| s.energy)),
        }
    }
    let sol = lath::solve(&problem, &lath::Params::default().with_tolerance(1e-14)).unwrap();
    assert!(sol.report.converged);
    let end = sol.curve.as_plane().unwrap().eval(1.0);
    assert!((end.point[0] - 0.9).abs() < 1e-12 && (end.angle - 0.3).abs() < 1e-12);
}
