//! Criterion benchmarks of `lath::plane::bvp::solve` and `lath::plane::march::march`.
//!
//! `cargo bench -p lath` (about two minutes including the build); one case:
//! `cargo bench -p lath -- solve/r1`. Each case is solved once before timing and must succeed.
//!
//! Cases (L = 1, beta = 1):
//! - `solve/r1`: R1 (docs/mathematics.md §9), the Euler spiral between its own end data (DES,
//!   clamped).
//! - `solve/random`: line 1 of `bench/compare.sh`'s `arc` problem set (seed 20130119), a random
//!   moderate clamped DES problem (chord 0.34 L, turning -4.4 rad).
//! - `solve/random_buckled`: line 2 of its `buckled` set, a clamped S-curve under compression
//!   beyond the first buckling loads (chord 0.61 L, |F| L^4 / beta = 4.4e3).
//! - `solve/arch`: R3, the buckled arch, clamped with angle 0 and curvature 0 at both ends,
//!   end at (0.5, 0) (P L^4 / beta = 5408).
//! - `solve/tension`: clamped, angle 0.2 and curvature 0 at both ends, end at (0.999, 0):
//!   pulled nearly straight with boundary layers (P L^4 / beta = 3.8e6).
//! - `solve/tension_extreme`: angle 0.1 at both ends, end at (0.9999, 0) (P L^4 / beta = 1.4e8).
//! - `solve/elastica`: order 0 between the R1 end points and angles.
//! - `solve/order2`: order 2 between the R1 end data with curvature rate 0 at both ends.
//! - `march/r1`: integration of the R1 start data (angle 0.1, kappa 0.5, kappa' 3, no load).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use lath::plane::bvp::solve;
use lath::plane::march;
use lath::{End, Energy, MarchProblem, PlaneProblem, N_DERIV};

const R1_END: [f64; 2] = [0.5639404407930605, 0.6183675279793057];

fn clamped(point: [f64; 2], angle: f64, curvature: f64) -> End {
    let mut e = End {
        point: Some(point),
        angle: Some(angle),
        ..End::default()
    };
    e.curvature[0] = Some(curvature);
    e
}

fn des(start: End, end: End) -> PlaneProblem {
    PlaneProblem {
        energy: Energy::DES,
        start,
        end,
        ..PlaneProblem::default()
    }
}

fn cases() -> Vec<(&'static str, PlaneProblem)> {
    let r1 = des(clamped([0.0, 0.0], 0.1, 0.5), clamped(R1_END, 2.1, 3.5));
    let random = des(
        clamped([0.0, 0.0], 5.087490013630288, -3.828628154763298),
        clamped(
            [-0.32788413304865843, 0.10236731169347967],
            0.6927546005601308,
            -5.070390503080666,
        ),
    );
    let random_buckled = des(
        clamped([0.0, 0.0], -1.6330341146587963, -0.37398918101662293),
        clamped(
            [-0.4106629660129189, -0.4538144088919078],
            -2.136269588344594,
            -1.1735755303394795,
        ),
    );
    let arch = des(clamped([0.0, 0.0], 0.0, 0.0), clamped([0.5, 0.0], 0.0, 0.0));
    let tension = des(
        clamped([0.0, 0.0], 0.2, 0.0),
        clamped([0.999, 0.0], 0.2, 0.0),
    );
    let tension_extreme = des(
        clamped([0.0, 0.0], 0.1, 0.0),
        clamped([0.9999, 0.0], 0.1, 0.0),
    );
    let elastica = PlaneProblem {
        energy: Energy::ELASTICA,
        start: End {
            point: Some([0.0, 0.0]),
            angle: Some(0.1),
            ..End::default()
        },
        end: End {
            point: Some(R1_END),
            angle: Some(2.1),
            ..End::default()
        },
        ..PlaneProblem::default()
    };
    let mut s2 = clamped([0.0, 0.0], 0.1, 0.5);
    s2.curvature[1] = Some(0.0);
    let mut e2 = clamped(R1_END, 2.1, 3.5);
    e2.curvature[1] = Some(0.0);
    let order2 = PlaneProblem {
        energy: Energy::Order(2),
        start: s2,
        end: e2,
        ..PlaneProblem::default()
    };
    vec![
        ("r1", r1),
        ("random", random),
        ("random_buckled", random_buckled),
        ("arch", arch),
        ("tension", tension),
        ("tension_extreme", tension_extreme),
        ("elastica", elastica),
        ("order2", order2),
    ]
}

fn bench_solve(c: &mut Criterion) {
    let params = lath::plane::bvp::Params::default();
    let mut g = c.benchmark_group("solve");
    // Some cases take tens of milliseconds: the same iteration count in every sample.
    g.sampling_mode(SamplingMode::Flat);
    for (name, p) in cases() {
        if let Err(e) = solve(&p, &params) {
            panic!("solve/{name} fails, nothing to time: {e}");
        }
        g.bench_function(name, |b| b.iter(|| solve(black_box(&p), &params)));
    }
    g.finish();
}

fn bench_march(c: &mut Criterion) {
    let mut curvature = [0.0; N_DERIV];
    curvature[0] = 0.5;
    curvature[1] = 3.0;
    let p = MarchProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        point: [0.0, 0.0],
        angle: 0.1,
        curvature,
        force: [0.0, 0.0],
        moment: 0.0,
    };
    let params = march::Params::default();
    march::march(&p, &params).expect("march/r1");
    c.bench_function("march/r1", |b| {
        b.iter(|| march::march(black_box(&p), &params))
    });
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
    targets = bench_solve, bench_march
}
criterion_main!(benches);
