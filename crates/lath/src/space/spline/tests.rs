//! Unit tests of the span system: the Jacobian against finite differences, the span march
//! against the spatial marcher.

use super::problem::PinKind;
use super::span::{march, Dims, SpanParams, KS};
use super::system::{Iterate, System};
use crate::space::DVec3;

fn kinds(np: usize, corner: Option<usize>, tangent: Option<usize>) -> Vec<PinKind> {
    (0..np)
        .map(|i| {
            let t = DVec3::new(0.8, 0.3, -0.2).normalize();
            let c = DVec3::new(0.1, -0.4, 0.9);
            PinKind {
                corner: corner == Some(i),
                tangent: (tangent == Some(i)).then_some(t),
                curvature: (tangent == Some(i)).then_some(c - t * c.dot(t)),
            }
        })
        .collect()
}

fn iterate(sys: &System) -> Iterate {
    let nu = sys.unknowns();
    let z: Vec<f64> = (0..nu)
        .map(|i| {
            let q = i % sys.dims.params();
            if q == sys.dims.pl() {
                1.1 + 0.1 * (i as f64).sin()
            } else if q < 3 {
                0.0
            } else {
                0.3 * (1.7 * i as f64).cos()
            }
        })
        .collect();
    let frames = (0..sys.spans())
        .map(|j| {
            let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3 * j as f64, 0.2, -0.1);
            [q * DVec3::X, q * DVec3::Y, q * DVec3::Z]
        })
        .collect();
    Iterate { z, frames }
}

#[test]
fn jacobian_matches_finite_differences() {
    let pins = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.4, 0.1),
        DVec3::new(2.0, 0.3, -0.3),
        DVec3::new(2.5, -0.6, 0.2),
    ];
    let np = pins.len();
    for n in [0, 1, 2] {
        for (closed, length, corner, tangent) in [
            (false, None, None, None),
            (false, Some(4.0), Some(2), Some(1)),
            (true, None, None, Some(0)),
            (true, Some(5.0), Some(0), Some(2)),
            (false, None, None, Some(0)),
        ] {
            let mut ks = kinds(np, corner, tangent);
            if n == 0 {
                ks.iter_mut().for_each(|k| k.curvature = None);
            }
            let sys = System {
                dims: Dims { n },
                pins: pins.clone(),
                closed,
                kinds: ks,
                h: if length.is_some() { None } else { Some(0.3) },
                length,
                steps: 5,
            };
            let it = iterate(&sys);
            let nu = sys.unknowns();
            let mut jac = crate::numerics::linear::Matrix::default();
            let r = sys.eval(&it, Some(&mut jac));
            assert_eq!(r.len(), nu);
            for c in 0..nu {
                let h = 1e-6;
                let mut ip = it.clone();
                ip.z[c] += h;
                let mut im = it.clone();
                im.z[c] -= h;
                let (rp, rm) = (sys.eval(&ip, None), sys.eval(&im, None));
                for row in 0..nu {
                    let fd = (rp[row] - rm[row]) / (2.0 * h);
                    let an = jac[(row, c)];
                    assert!(
                        (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                        "n {n} closed {closed} length {length:?}: ({row}, {c}) fd {fd} vs {an}"
                    );
                }
            }
        }
    }
}

/// The span equations agree with the spatial marcher (`crate::space::march`, adaptive, with
/// the moment as its state) started from the same data with zero torque.
#[test]
fn span_agrees_with_the_spatial_marcher() {
    let dims = Dims { n: 1 };
    let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.4, 0.5);
    let frame = [q * DVec3::X, q * DVec3::Y, q * DVec3::Z];
    let mut k = [[0.0; 2]; 2 * crate::MAX_ORDER + 1];
    k[0] = [0.7, -0.2];
    k[1] = [0.3, 0.5];
    k[2] = [-0.4, 0.6];
    let sp = SpanParams {
        frame,
        omega: DVec3::ZERO,
        k,
        f: DVec3::new(0.5, -1.2, 0.8),
        l: 1.3,
    };
    let y = march(dims, &sp, DVec3::ZERO, 64);
    // moment of the span's start: M.M2 = -k1'', M.M1 = k2'', M.T = k1 k2' - k2 k1'
    let mt = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    let m0 = frame[0] * mt + frame[1] * k[2][1] - frame[2] * k[2][0];
    let mp = crate::space::SpaceMarchProblem {
        length: 1.3,
        tangent: frame[0],
        frame: Some(frame[1]),
        curvature: {
            let mut c = [DVec3::ZERO; crate::N_DERIV];
            c[0] = frame[1] * k[0][0] + frame[2] * k[0][1];
            c[1] = frame[1] * k[1][0] + frame[2] * k[1][1];
            c
        },
        force: sp.f,
        moment: m0,
        ..Default::default()
    };
    let params = crate::plane::march::Params { tolerance: 1e-13 };
    let sol = crate::space::march(&mp, &params).unwrap();
    let end = crate::space::SpaceCurve::eval(&sol.curve, 1.3);
    let x = DVec3::new(y[0], y[1], y[2]);
    assert!((x - end.point).length() < 1e-10, "{x} vs {}", end.point);
    let t = DVec3::new(y[3], y[4], y[5]);
    assert!((t - end.tangent).length() < 1e-10);
    for j in 0..3 {
        let kk = frame_k(&y, j);
        let want = end.frame[0] * end.natural[j][0] + end.frame[1] * end.natural[j][1];
        assert!((kk - want).length() < 1e-9, "k^({j}) {kk} vs {want}");
    }
}

fn frame_k(y: &[f64], j: usize) -> DVec3 {
    let m1 = DVec3::new(y[6], y[7], y[8]);
    let m2 = DVec3::new(y[9], y[10], y[11]);
    m1 * y[KS + 2 * j] + m2 * y[KS + 2 * j + 1]
}
