//! Criterion bench of the spline solver on libspiro's 15-point test glyph (closed), all pins
//! smooth and with corners at pins 0, 1, 7, 8.

use criterion::{criterion_group, criterion_main, Criterion};
use lath::plane::spline::{solve, Params, SplineProblem};
#[path = "../tests/glyph/mod.rs"]
mod glyph;
use glyph::GLYPH;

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
