//! Criterion benchmarks of `lath::space::fem::solve`, the B-spline finite elements in 3D.
//!
//! `cargo bench -p lath --bench fem` (about a minute after the build); one case:
//! `cargo bench -p lath --bench fem -- fem/fig7`. Each case is solved once before timing and
//! must succeed; its position accuracy is printed once (the largest distance over 101
//! arc-length samples, relative to `L`, to a quintic solution on 64 spans, whose own error is
//! near `1e-13` on R1), with the solver's own error estimate beside it. The Fig. 7 data are
//! unchanged by rotations about the `x` axis, and the finite element solution's angle about it
//! depends on the discretisation: there the curve is first turned about `x` onto the reference
//! (least squares) before the distance is taken.
//!
//! Cases (beta = 1), each at a few element counts, the bare solve (`error_estimate` off):
//! - `fem/fig7_*`: the paper's Fig. 7 set-up, `L = 2`, ends at `(-+0.6, 0, 0)`, tangents free,
//!   `kappa = kappa' = 0` at both ends, torque `mu = 30`.
//! - `fem/clamped_*`: line 1 of `bench/compare3d.py`'s problem set (seed 20130119), a random
//!   clamped 3D problem, `L = 1` (position, tangent and curvature vector at both ends).
//! - `fem/*_estimate`: one configuration with the error estimate on (the default), for its cost.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use lath::space::fem::{self, Params};
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::Energy;

// the test fixtures (Fig. 7's set-up)
#[path = "../tests/common/mod.rs"]
mod common;

fn clamped() -> SpaceProblem {
    let end = |p: [f64; 3], t: [f64; 3], k: [f64; 3]| SpaceEnd {
        point: Some(DVec3::from_array(p)),
        tangent: Some(DVec3::from_array(t)),
        curvature: Some(DVec3::from_array(k)),
        ..Default::default()
    };
    SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: end(
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.652060306822782, 1.807348177706395],
        ),
        end: end(
            [
                0.38865730909528107,
                -0.42898607842168385,
                0.6063859772444721,
            ],
            [
                -0.40633840013671035,
                -0.40008152291446786,
                0.8214766458012158,
            ],
            [
                -1.2487104096362547,
                0.8191940096623047,
                -0.21869715232418468,
            ],
        ),
        torque: 0.0,
    }
}

/// The largest distance between corresponding points relative to `l`, after the rotation of
/// `pts` about the `x` axis that fits them best to `reference` when `about_x`.
fn distance(pts: &[DVec3], reference: &[DVec3], l: f64, about_x: bool) -> f64 {
    let angle = if about_x {
        let (mut sn, mut cs) = (0.0, 0.0);
        for (p, q) in pts.iter().zip(reference) {
            sn += p.y * q.z - p.z * q.y;
            cs += p.y * q.y + p.z * q.z;
        }
        f64::atan2(sn, cs)
    } else {
        0.0
    };
    let (sn, cs) = angle.sin_cos();
    pts.iter()
        .zip(reference)
        .map(|(p, q)| DVec3::new(p.x, cs * p.y - sn * p.z, sn * p.y + cs * p.z).distance(*q))
        .fold(0.0, f64::max)
        / l
}

fn params(degree: usize, elements: usize, error_estimate: bool) -> Params {
    Params::default()
        .with_degree(degree)
        .with_elements(elements)
        .with_error_estimate(error_estimate)
}

fn bench_fem(c: &mut Criterion) {
    let mut g = c.benchmark_group("fem");
    // Tens of milliseconds per solve: the same iteration count in every sample.
    g.sampling_mode(SamplingMode::Flat);
    for (name, p) in [
        ("fig7", common::fig7(0.6, 30.0, Energy::DES)),
        ("clamped", clamped()),
    ] {
        let reference = fem::solve(&p, &params(5, 64, false))
            .unwrap_or_else(|e| panic!("fem/{name} reference fails: {e}"));
        let ref_pts: Vec<DVec3> = reference
            .curve
            .samples(101)
            .iter()
            .map(|s| s.point)
            .collect();
        for (degree, elements) in [(3, 16), (3, 32), (3, 64), (5, 8), (5, 16), (5, 32)] {
            let id = format!("{name}_deg{degree}_e{elements}");
            let sol = fem::solve(&p, &params(degree, elements, true))
                .unwrap_or_else(|e| panic!("fem/{id} fails, nothing to time: {e}"));
            let pts: Vec<DVec3> = sol.curve.samples(101).iter().map(|s| s.point).collect();
            let err = distance(&pts, &ref_pts, p.length, name == "fig7");
            eprintln!(
                "fem/{id}: position error {err:.2e} L (vs quintic 64 spans), estimate {:.2e}, \
                 {} Newton iterations",
                sol.report.error_estimate, sol.report.iterations
            );
            let bare = params(degree, elements, false);
            g.bench_function(&id, |b| b.iter(|| fem::solve(black_box(&p), &bare)));
        }
        let with = params(5, 16, true);
        g.bench_function(format!("{name}_deg5_e16_estimate"), |b| {
            b.iter(|| fem::solve(black_box(&p), &with))
        });
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_fem
}
criterion_main!(benches);
