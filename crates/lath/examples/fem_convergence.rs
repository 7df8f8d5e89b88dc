//! Convergence of `lath::space::fem` on the R1 Euler spiral (docs/mathematics.md §9): position,
//! `kappa'` and energy errors against the element count for cubic and quintic elements, with
//! observed orders. Run with `cargo run --release -p lath --example fem_convergence`.

use lath::space::fem::{self, Params};
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::Energy;

/// R1: `lambda = 0.1 + 0.5 s + 1.5 s^2`, `L = 1`, clamped at both ends.
fn r1() -> SpaceProblem {
    let lam = |s: f64| 0.1 + 0.5 * s + 1.5 * s * s;
    let kap = |s: f64| 0.5 + 3.0 * s;
    let end = |s: f64, p: DVec3| {
        let (sn, cs) = lam(s).sin_cos();
        SpaceEnd {
            point: Some(p),
            tangent: Some(DVec3::new(cs, sn, 0.0)),
            curvature: Some(DVec3::new(-sn, cs, 0.0) * kap(s)),
            ..Default::default()
        }
    };
    SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: end(0.0, DVec3::ZERO),
        end: end(1.0, DVec3::new(0.5639404407930605, 0.6183675279793057, 0.0)),
        torque: 0.0,
    }
}

/// The exact R1 position by 20-point Gauss-Legendre on 64 pieces.
fn exact(s: f64) -> DVec3 {
    let m = 64;
    let (x, w) = gl(20);
    let mut p = DVec3::ZERO;
    for i in 0..m {
        let (a, b) = (s * i as f64 / m as f64, s * (i + 1) as f64 / m as f64);
        for (x, w) in x.iter().zip(&w) {
            let t = a + (b - a) * x;
            let l = 0.1 + 0.5 * t + 1.5 * t * t;
            p += DVec3::new(l.cos(), l.sin(), 0.0) * (w * (b - a));
        }
    }
    p
}

fn gl(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, t);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            let d = p1 / dp;
            t -= d;
            if d.abs() < 1e-16 {
                break;
            }
        }
        x[i] = 0.5 * (1.0 + t);
        w[i] = 1.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

fn main() {
    let problem = r1();
    for degree in [3, 5] {
        println!("degree {degree}");
        println!(
            "{:>6} {:>11} {:>6} {:>11} {:>6} {:>11} {:>6} {:>10} {:>4} {:>9}",
            "E",
            "pos err",
            "order",
            "kappa' err",
            "order",
            "energy err",
            "order",
            "stretch",
            "it",
            "ms"
        );
        let mut prev: Option<(f64, [f64; 3])> = None;
        for e in [4, 8, 16, 32, 64, 128] {
            let params = Params::default().with_degree(degree).with_elements(e);
            let t0 = std::time::Instant::now();
            let sol = match fem::solve(&problem, &params) {
                Ok(s) => s,
                Err(err) => {
                    println!("{e:>6} failed: {err}");
                    continue;
                }
            };
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let n = 201;
            let mut ep = 0.0f64;
            let mut ek = 0.0f64;
            for st in sol.curve.samples(n) {
                ep = ep.max(st.point.distance(exact(st.s)));
                ek = ek.max((st.curvature_rate() - 3.0).abs());
            }
            let errs = [ep, ek, (sol.energy - 4.5).abs()];
            let ord = |k: usize| match prev {
                Some((pe, pv)) => format!("{:6.2}", (pv[k] / errs[k]).ln() / (e as f64 / pe).ln()),
                None => "     -".into(),
            };
            println!(
                "{:>6} {:11.3e} {} {:11.3e} {} {:11.3e} {} {:10.2e} {:>4} {:9.1}",
                e,
                errs[0],
                ord(0),
                errs[1],
                ord(1),
                errs[2],
                ord(2),
                sol.max_stretch_error,
                sol.report.iterations,
                ms
            );
            prev = Some((e as f64, errs));
        }
    }
}
