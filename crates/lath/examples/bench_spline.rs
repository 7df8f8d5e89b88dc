//! In-process timing of the spline solver on libspiro's 15-point test glyph (closed), all
//! pins smooth and with corners at pins 0, 1, 7, 8: `cargo run --release -p lath --example
//! bench_spline [count] [fresh]`: the solves in one [`Workspace`] (as a thread of `lath batch`
//! solves its lines), or with `fresh` each by `solve` (its own workspace).

use lath::plane::spline::{solve, solve_with, Params, SplineProblem, Workspace};
use lath::PlaneCurve;
use std::time::Instant;
#[path = "../tests/glyph/mod.rs"]
mod glyph;
use glyph::GLYPH;

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let fresh = std::env::args().nth(2).is_some_and(|a| a == "fresh");
    let mut ws = Workspace::new();
    for corners in [vec![], vec![0, 1, 7, 8]] {
        let p = SplineProblem {
            pins: GLYPH.to_vec(),
            closed: true,
            corners: corners.clone(),
            ..SplineProblem::default()
        };
        let prm = Params::default();
        let sol = match solve(&p, &prm) {
            Ok(s) => s,
            Err(e) => {
                println!("corners {corners:?}: {e}");
                continue;
            }
        };
        let miss = p
            .pins
            .iter()
            .zip(&sol.pin_s)
            .map(|(q, s)| {
                let r = sol.curve.eval(*s).point;
                (r[0] - q[0]).hypot(r[1] - q[1])
            })
            .fold(0.0f64, f64::max);
        let t = Instant::now();
        for _ in 0..count {
            let p = std::hint::black_box(&p);
            let sol = if fresh {
                solve(p, &prm)
            } else {
                solve_with(p, &prm, &mut ws)
            };
            std::hint::black_box(sol.unwrap());
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / count as f64;
        println!(
            "corners {corners:?}: {us:.1} us/solve, {} Newton iterations, {} nodes/span, residual {:.1e}, error {:.1e}, pins missed by {miss:.1e}, length {:.3}, energy {:.4e}",
            sol.report.iterations,
            sol.report.nodes,
            sol.report.residual,
            sol.report.error_estimate,
            sol.length,
            sol.energy
        );
    }
}
