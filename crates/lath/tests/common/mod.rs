//! Fixtures shared by the spatial solver tests (`fem.rs`, `space_solve.rs`).
// each test binary uses a subset
#![allow(dead_code)]

use lath::space::{DVec3, SpaceEnd, SpaceProblem};
use lath::{End, Energy, PlaneProblem, N_DERIV};

pub fn plane_end(point: [f64; 2], angle: f64, kappa: f64) -> End {
    let mut curvature = [None; N_DERIV];
    curvature[0] = Some(kappa);
    End {
        point: Some(point),
        angle: Some(angle),
        curvature,
        ..Default::default()
    }
}

pub fn space_end(point: [f64; 2], angle: f64, kappa: f64) -> SpaceEnd {
    let (s, c) = angle.sin_cos();
    SpaceEnd {
        point: Some(DVec3::new(point[0], point[1], 0.0)),
        tangent: Some(DVec3::new(c, s, 0.0)),
        curvature: Some(DVec3::new(-s, c, 0.0) * kappa),
        ..Default::default()
    }
}

/// A plane problem clamped in position, angle and curvature at both ends, and its 3D form.
pub fn clamped(a: ([f64; 2], f64, f64), b: ([f64; 2], f64, f64)) -> (PlaneProblem, SpaceProblem) {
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

/// R1, the Euler spiral `lambda = 0.1 + 0.5 s + 1.5 s^2`.
pub fn r1() -> (PlaneProblem, SpaceProblem) {
    clamped(
        ([0.0, 0.0], 0.1, 0.5),
        ([0.5639404407930605, 0.6183675279793057], 2.1, 3.5),
    )
}

/// The paper's Fig. 7 set-up: `L = 2`, ends at `(-a, 0, 0)` and `(a, 0, 0)`, tangents free,
/// `kappa = kappa' = 0` at both ends (the non-variational mix), a torque `mu`.
pub fn fig7(a: f64, mu: f64, energy: Energy) -> SpaceProblem {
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
