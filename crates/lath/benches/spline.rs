//! Criterion bench of the spline solver on libspiro's 15-point test glyph (closed), all pins
//! smooth and with corners at pins 0, 1, 7, 8.

use criterion::{criterion_group, criterion_main, Criterion};
use lath::spline::{solve, Params, SplineProblem};

const GLYPH: [[f64; 2]; 15] = [
    [334.0, 117.0],
    [305.0, 176.0],
    [212.0, 142.0],
    [159.0, 171.0],
    [224.0, 237.0],
    [347.0, 335.0],
    [202.0, 467.0],
    [81.0, 429.0],
    [114.0, 368.0],
    [201.0, 402.0],
    [276.0, 369.0],
    [218.0, 308.0],
    [91.0, 211.0],
    [124.0, 111.0],
    [229.0, 82.0],
];

fn bench(c: &mut Criterion) {
    for (name, corners) in [
        ("glyph smooth", vec![]),
        ("glyph corners", vec![0, 1, 7, 8]),
    ] {
        let p = SplineProblem {
            pins: GLYPH.to_vec(),
            closed: true,
            corners,
            ..SplineProblem::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| solve(std::hint::black_box(&p), &Params::default()).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
