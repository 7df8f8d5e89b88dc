//! Criterion benchmarks of `lath::space::bvp`, the spatial spectral solver (cold solves, no
//! initial guess: the search, continuation and grid refinement included).
//!
//! `cargo bench -p lath --bench space`; one case: `cargo bench -p lath --bench space -- helix`.
//! Each case is solved once before timing and must succeed.
//!
//! Cases (beta = 1):
//! - `space/r5_helix`: R5 (docs/mathematics.md §9), the helix `kappa = 2, tau = 0.7, L = 3` clamped
//!   in position, tangent and curvature vector at both ends to its own data (DES).
//! - `space/r6_torque`: R6, the natural-curvature-linear curve `k = (0.5 + 1.5 s, -0.3 + 0.8 s)`,
//!   `L = 2`, clamped to its own end data under the torque `mu = -0.85`.
//! - `space/random`: a clamped 3D problem between the end data of the equilibrium marched from
//!   `T = y, M1 = z, K = (1, 0, 0.2), X = (-0.4, 0, 1.5), F = (-3, 4, 2), M = (1, -1, 0.5)`, `L = 1`.
//! - `space/fig7`: the paper's Fig. 7 set-up, `L = 2`, ends at `(-+0.6, 0, 0)`, tangents free,
//!   `K = X = 0`, torque 30 (plane start by the plane solver, then continuation in the torque).
//! - `space/r1_in_3d`: R1 written in 3D in the `x, y` plane (plane start).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use lath::space::bvp::Params;
use lath::space::{self, DVec3, SpaceCurve, SpaceEnd, SpaceMarchProblem, SpaceProblem};
use lath::{Energy, N_DERIV};

fn clamp_to(c: &impl SpaceCurve, torque: f64) -> SpaceProblem {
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
        energy: Energy::DES,
        start: end(0.0),
        end: end(c.length()),
        torque,
    }
}

fn marched(mp: SpaceMarchProblem) -> SpaceProblem {
    let m = space::march(
        &mp,
        &lath::plane::march::Params::default().with_tolerance(1e-14),
    )
    .expect("march");
    clamp_to(&m.curve, m.torque)
}

fn curvatures(k: DVec3, x: DVec3) -> [DVec3; N_DERIV] {
    let mut c = [DVec3::ZERO; N_DERIV];
    c[0] = k;
    c[1] = x;
    c
}

fn cases() -> Vec<(&'static str, SpaceProblem)> {
    let (kappa, tau, l) = (2.0f64, 0.7f64, 3.0);
    let w = kappa.hypot(tau);
    let (r, h) = (kappa / (w * w), tau / (w * w));
    let at = |s: f64| {
        let (sn, cs) = (w * s).sin_cos();
        SpaceEnd {
            point: Some(DVec3::new(r * cs, r * sn, h * w * s)),
            tangent: Some(DVec3::new(-r * w * sn, r * w * cs, h * w)),
            curvature: Some(DVec3::new(-r * w * w * cs, -r * w * w * sn, 0.0)),
            ..Default::default()
        }
    };
    let helix = SpaceProblem {
        length: l,
        stiffness: 1.0,
        energy: Energy::DES,
        start: at(0.0),
        end: at(l),
        torque: 0.0,
    };
    let r6 = marched(SpaceMarchProblem {
        length: 2.0,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        curvature: curvatures(DVec3::new(0.0, 0.5, -0.3), DVec3::new(0.0, 1.5, 0.8)),
        torque: Some(-0.85),
        ..Default::default()
    });
    let random = marched(SpaceMarchProblem {
        length: 1.0,
        tangent: DVec3::Y,
        frame: Some(DVec3::Z),
        curvature: curvatures(DVec3::new(1.0, 0.0, 0.2), DVec3::new(-0.4, 0.0, 1.5)),
        force: DVec3::new(-3.0, 4.0, 2.0),
        moment: DVec3::new(1.0, -1.0, 0.5),
        ..Default::default()
    });
    let fig7_end = |x: f64| SpaceEnd {
        point: Some(DVec3::new(x, 0.0, 0.0)),
        curvature: Some(DVec3::ZERO),
        curvature_rate: Some(DVec3::ZERO),
        ..Default::default()
    };
    let fig7 = SpaceProblem {
        length: 2.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: fig7_end(-0.6),
        end: fig7_end(0.6),
        torque: 30.0,
    };
    let r1_end = |p: [f64; 2], a: f64, k: f64| {
        let (s, c) = f64::sin_cos(a);
        SpaceEnd {
            point: Some(DVec3::new(p[0], p[1], 0.0)),
            tangent: Some(DVec3::new(c, s, 0.0)),
            curvature: Some(DVec3::new(-s, c, 0.0) * k),
            ..Default::default()
        }
    };
    let r1 = SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: r1_end([0.0, 0.0], 0.1, 0.5),
        end: r1_end([0.5639404407930605, 0.6183675279793057], 2.1, 3.5),
        torque: 0.0,
    };
    vec![
        ("r5_helix", helix),
        ("r6_torque", r6),
        ("random", random),
        ("fig7", fig7),
        ("r1_in_3d", r1),
    ]
}

fn bench_space(c: &mut Criterion) {
    let params = Params::default();
    let mut g = c.benchmark_group("space");
    g.sampling_mode(SamplingMode::Flat);
    for (name, p) in cases() {
        match space::bvp::solve(&p, &params) {
            Ok(s) => eprintln!(
                "space/{name}: {} nodes, {} Newton iterations, error estimate {:.1e}",
                s.report.nodes, s.report.iterations, s.report.error_estimate
            ),
            Err(e) => panic!("space/{name} fails, nothing to time: {e}"),
        }
        g.bench_function(name, |b| {
            b.iter(|| space::bvp::solve(black_box(&p), &params))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1))
        .sample_size(20);
    targets = bench_space
}
criterion_main!(benches);
