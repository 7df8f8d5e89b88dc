//! In-process timing of the spatial spline solver: `cargo run --release -p lath --example
//! bench_space_spline [count]`. Cases: 8 pins on the saddle `(cos t, sin t, 0.3 cos 2t)`
//! (closed), 5 pins on a helix (open), 13 pins over two turns of a helix (open), the saddle's
//! pins flattened to `z = 0` (coplanar: the plane spline, lifted).

use lath::space::spline::{solve, Params, SpaceSplineProblem};
use lath::space::{DVec3, SpaceCurve};
use std::f64::consts::TAU;
use std::time::Instant;

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let saddle: Vec<DVec3> = (0..8)
        .map(|i| {
            let t = TAU * i as f64 / 8.0;
            DVec3::new(t.cos(), t.sin(), 0.3 * (2.0 * t).cos())
        })
        .collect();
    let helix = |ts: Vec<f64>, pitch: f64| -> Vec<DVec3> {
        ts.into_iter()
            .map(|t| DVec3::new(t.cos(), t.sin(), pitch * t))
            .collect()
    };
    let cases = [
        ("saddle, 8 pins, closed", saddle.clone(), true),
        (
            "helix, 5 pins, open",
            helix(vec![0.0, 0.9, 2.0, 2.8, 4.0], 0.25),
            false,
        ),
        (
            "helix, 13 pins over two turns, open",
            helix((0..13).map(|i| TAU * 2.0 * i as f64 / 12.0).collect(), 0.5),
            false,
        ),
        (
            "saddle pins at z = 0 (coplanar), closed",
            saddle.iter().map(|p| DVec3::new(p.x, p.y, 0.0)).collect(),
            true,
        ),
    ];
    for (name, pins, closed) in cases {
        let p = SpaceSplineProblem {
            pins,
            closed,
            ..SpaceSplineProblem::default()
        };
        let prm = Params::default();
        let sol = match solve(&p, &prm) {
            Ok(s) => s,
            Err(e) => {
                println!("{name}: {e}");
                continue;
            }
        };
        let miss = p
            .pins
            .iter()
            .zip(&sol.pin_s)
            .map(|(q, s)| (sol.curve.eval(*s).point - *q).length())
            .fold(0.0f64, f64::max);
        let t = Instant::now();
        for _ in 0..count {
            std::hint::black_box(solve(std::hint::black_box(&p), &prm).unwrap());
        }
        let per = t.elapsed().as_secs_f64() / count as f64;
        println!(
            "{name}: {:.3} ms a solve ({count} solves), {} Newton iterations, {} steps a span, \
             pins met to {miss:.1e}, error estimate {:.1e}, length {:.12}, energy {:.12}",
            per * 1e3,
            sol.report.iterations,
            sol.report.nodes,
            sol.report.error_estimate,
            sol.length,
            sol.energy
        );
    }
}
