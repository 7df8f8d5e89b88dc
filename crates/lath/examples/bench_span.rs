//! In-process timing of one spline span's linearisation (`span::linearise`: the collocation
//! block, its dense solve with the `d + 4` right-hand sides, the condensation) and evaluation
//! (`span::eval`), the kernels specialised on `N` against the generic ones, interleaved in one
//! run: `cargo run --release -p lath --features bench-internals --example bench_span [rounds]`. Prints the median ns a
//! call over the rounds of each and the ratio generic / specialised, and checks that both give
//! the same condensed linearisation.

use lath::plane::spline::SpanBench;
use std::hint::black_box;
use std::time::Instant;

/// ns a call of `f` over `reps` calls.
fn time(reps: usize, mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..reps {
        f();
    }
    t.elapsed().as_secs_f64() * 1e9 / reps as f64
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(21);
    println!("order  d   N | linearise ns: generic  fixed  ratio | eval ns: generic  fixed  ratio");
    for (order, nodes) in [
        (1, 6),
        (1, 12),
        (1, 18),
        (1, 27),
        (1, 10),
        (0, 6),
        (0, 18),
        (2, 6),
        (2, 18),
        (4, 6),
        (4, 18),
    ] {
        // `BENCH_SPAN_CASE=order,nodes` times that case alone (for profilers)
        if let Ok(c) = std::env::var("BENCH_SPAN_CASE") {
            if c != format!("{order},{nodes}") {
                continue;
            }
        }
        let mut b = SpanBench::new(order, nodes);
        assert!(b.linearise(false));
        let generic = b.condensed().to_vec();
        assert!(b.linearise(true));
        let diff = generic
            .iter()
            .zip(b.condensed())
            .map(|(u, v)| (u - v).abs())
            .fold(0.0f64, f64::max);
        let reps = 200_000 / nodes;
        // `BENCH_SPAN_KERNEL=fixed` (or `generic`) times that kernel alone (for profilers)
        let only = std::env::var("BENCH_SPAN_KERNEL").ok();
        let (g, f) = match only.as_deref() {
            Some("fixed") => (0, reps),
            Some("generic") => (reps, 0),
            _ => (reps, reps),
        };
        let (mut lg, mut lf, mut eg, mut ef) = (vec![], vec![], vec![], vec![]);
        for _ in 0..rounds {
            lg.push(time(g, || {
                black_box(black_box(&mut b).linearise(false));
            }));
            lf.push(time(f, || {
                black_box(black_box(&mut b).linearise(true));
            }));
            eg.push(time(g, || black_box(&mut b).eval(false)));
            ef.push(time(f, || black_box(&mut b).eval(true)));
        }
        let (lg, lf, eg, ef) = (
            median(&mut lg),
            median(&mut lf),
            median(&mut eg),
            median(&mut ef),
        );
        println!(
            "{order:5} {:3} {nodes:3} | {lg:21.0} {lf:6.0} {:6.2} | {eg:16.0} {ef:6.0} {:6.2}   (max |difference| {diff:.1e})",
            2 * order + 2,
            lg / lf,
            eg / ef
        );
    }
}
