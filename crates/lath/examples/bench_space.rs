//! Times the 3D boundary value solvers in-process over the problems of a JSON-lines file (the
//! `lath batch` 3D schema), for `bench/compare3d.py`.
//!
//! ```text
//! cargo run --release -p lath --example bench_space -- PROBLEMS.jsonl --fem 5:16,5:32 \
//!     [--spectral 1e-10,1e-12] [--repeat R] [--samples N] [--out RESULTS.jsonl]
//! ```
//!
//! `--fem DEGREE:ELEMENTS,...` lists the finite element configurations (`lath::space::fem::solve`),
//! `--spectral TOL,...` the tolerances of the spectral solver (`lath::space::bvp`). For each
//! problem and configuration: one warm-up solve, then `R` timed solves (default 5); for the
//! finite elements with the error estimate off (`fem::Params::error_estimate = false`: the bare
//! solve) and `R` with it on (the default), for the spectral solver both times are the same
//! default solve (its estimate, the Chebyshev tail, is free). A time is the median of its `R`
//! solves. `--out` writes one JSON line per
//! problem and configuration: `line`, `method`, `ok`, `error`, `time_s`, `time_estimate_s`,
//! `iterations`, `nodes`, `error_estimate`, `energy`, `force`, `moment0`, `stretch` (0 for the spectral solver) and the
//! `N` (default 101) positions `points` uniform in arc length. Prints one JSON summary object
//! per configuration (median over the problems of the per-problem medians).
//!
//! Problem keys understood: `length`, `stiffness`, `energy` (`des`, `des-alt`, `elastica`),
//! `samples` and `solver` (ignored: the configuration comes from the command line), in `start` /
//! `end`: `point`, `tangent`, `curvature`, `curvature_rate`, `force`, `moment` (3-vectors), and
//! `load.torque`. Anything else is an error.

use std::time::Instant;

use lath::space::fem;
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::Energy;

#[path = "support/json.rs"]
mod json;
use json::{num, nums, parse_json, Json};

fn vec3(v: &Json, key: &str) -> Result<DVec3, String> {
    let a = nums(v, key)?;
    if a.len() != 3 {
        return Err(format!("{key}: expected [x, y, z]"));
    }
    Ok(DVec3::new(a[0], a[1], a[2]))
}

fn end(v: &Json, name: &str) -> Result<SpaceEnd, String> {
    let Json::Obj(m) = v else {
        return Err(format!("{name}: expected an object"));
    };
    let mut e = SpaceEnd::default();
    for (k, v) in m {
        let key = format!("{name}.{k}");
        let x = Some(vec3(v, &key)?);
        match k.as_str() {
            "point" => e.point = x,
            "force" => e.force = x,
            "tangent" => e.tangent = x,
            "moment" => e.moment = x,
            "curvature" => e.curvature = x,
            "curvature_rate" => e.curvature_rate = x,
            _ => return Err(format!("{key}: not understood by bench_space")),
        }
    }
    Ok(e)
}

fn problem(line: &str) -> Result<SpaceProblem, String> {
    let Json::Obj(m) = parse_json(line)? else {
        return Err("expected an object".into());
    };
    let mut p = SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start: SpaceEnd::default(),
        end: SpaceEnd::default(),
        torque: 0.0,
    };
    for (k, v) in &m {
        match k.as_str() {
            "length" => p.length = num(v, k)?,
            "stiffness" => p.stiffness = num(v, k)?,
            "samples" | "solver" => {}
            "energy" => {
                p.energy = match v {
                    Json::Str(s) if s == "des" => Energy::DES,
                    Json::Str(s) if s == "des-alt" => Energy::DesAlt,
                    Json::Str(s) if s == "elastica" => Energy::ELASTICA,
                    _ => return Err("energy: des, des-alt or elastica".into()),
                }
            }
            "start" => p.start = end(v, "start")?,
            "end" => p.end = end(v, "end")?,
            "load" => {
                let Json::Obj(l) = v else {
                    return Err("load: expected an object".into());
                };
                for (lk, lv) in l {
                    match lk.as_str() {
                        "torque" => p.torque = num(lv, "load.torque")?,
                        _ => return Err(format!("load.{lk}: not understood by bench_space")),
                    }
                }
            }
            _ => return Err(format!("{k}: not understood by bench_space")),
        }
    }
    Ok(p)
}

/// A solver configuration.
#[derive(Clone, Copy, Debug)]
enum Method {
    Fem { degree: usize, elements: usize },
    Spectral { tolerance: f64 },
}

impl Method {
    fn name(&self) -> String {
        match self {
            Method::Fem { degree, elements } => format!("fem:{degree}:{elements}"),
            Method::Spectral { tolerance } => format!("spectral:{tolerance:e}"),
        }
    }
}

/// What one solve gives (the curve's samples and the report).
struct Outcome {
    iterations: usize,
    nodes: usize,
    error_estimate: f64,
    energy: f64,
    force: DVec3,
    moment0: DVec3,
    stretch: f64,
    points: Vec<DVec3>,
}

fn run(m: Method, p: &SpaceProblem, estimate: bool, samples: usize) -> Result<Outcome, String> {
    match m {
        Method::Fem { degree, elements } => {
            let params = fem::Params::default()
                .with_degree(degree)
                .with_elements(elements)
                .with_error_estimate(estimate);
            let s = fem::solve(p, &params).map_err(|e| e.to_string())?;
            Ok(Outcome {
                iterations: s.report.iterations,
                nodes: s.report.nodes,
                error_estimate: s.report.error_estimate,
                energy: s.energy,
                force: s.force,
                moment0: s.curve.eval(0.0).moment,
                stretch: s.max_stretch_error,
                points: if samples > 0 {
                    s.curve.samples(samples).iter().map(|st| st.point).collect()
                } else {
                    Vec::new()
                },
            })
        }
        Method::Spectral { tolerance } => {
            let params = lath::space::bvp::Params::default().with_tolerance(tolerance);
            let s = lath::space::bvp::solve(p, &params).map_err(|e| e.to_string())?;
            Ok(Outcome {
                iterations: s.report.iterations,
                nodes: s.report.nodes,
                error_estimate: s.report.error_estimate,
                energy: s.energy,
                force: s.force,
                moment0: s.moment0(),
                stretch: 0.0,
                points: if samples > 0 {
                    s.curve.samples(samples).iter().map(|st| st.point).collect()
                } else {
                    Vec::new()
                },
            })
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn time(m: Method, p: &SpaceProblem, estimate: bool, repeat: usize) -> f64 {
    let mut t: Vec<f64> = (0..repeat)
        .map(|_| {
            let t0 = Instant::now();
            let r = run(m, std::hint::black_box(p), estimate, 0);
            let dt = t0.elapsed().as_secs_f64();
            std::hint::black_box(&r.is_ok());
            dt
        })
        .collect();
    median(&mut t)
}

fn js(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".into()
    }
}

fn jv(v: DVec3) -> String {
    format!("[{},{},{}]", js(v.x), js(v.y), js(v.z))
}

fn main() {
    let usage = "usage: bench_space PROBLEMS.jsonl [--fem D:E[,D:E..]] [--spectral TOL[,TOL..]] \
                 [--repeat R] [--samples N] [--out RESULTS.jsonl]";
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut file, mut methods, mut repeat, mut samples, mut out) =
        (None, Vec::new(), 5usize, 101usize, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--repeat" => repeat = it.next().and_then(|v| v.parse().ok()).expect(usage),
            "--samples" => samples = it.next().and_then(|v| v.parse().ok()).expect(usage),
            "--out" => out = Some(it.next().expect(usage).clone()),
            "--fem" => {
                for c in it.next().expect(usage).split(',') {
                    let (d, e) = c.split_once(':').expect(usage);
                    methods.push(Method::Fem {
                        degree: d.parse().expect(usage),
                        elements: e.parse().expect(usage),
                    });
                }
            }
            "--spectral" => {
                for t in it.next().expect(usage).split(',') {
                    methods.push(Method::Spectral {
                        tolerance: t.parse().expect(usage),
                    });
                }
            }
            _ if file.is_none() => file = Some(a.clone()),
            _ => panic!("{usage}"),
        }
    }
    let file = file.expect(usage);
    let repeat = repeat.max(1);
    let text = std::fs::read_to_string(&file).expect("read the problems");
    let problems: Vec<(usize, SpaceProblem)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            (
                i + 1,
                problem(l).unwrap_or_else(|e| panic!("{file}:{}: {e}", i + 1)),
            )
        })
        .collect();
    let mut lines = String::new();
    for m in &methods {
        let (mut t, mut te, mut ests, mut solved) = (Vec::new(), Vec::new(), Vec::new(), 0usize);
        for (line, p) in &problems {
            // warm-up, and the result recorded (with the estimate)
            let o = run(*m, p, true, samples);
            let (dt, dte) = match m {
                Method::Fem { .. } => (time(*m, p, false, repeat), time(*m, p, true, repeat)),
                Method::Spectral { .. } => {
                    let t = time(*m, p, true, repeat);
                    (t, t)
                }
            };
            let rec = match &o {
                Ok(o) => {
                    solved += 1;
                    t.push(dt);
                    te.push(dte);
                    ests.push(o.error_estimate);
                    let pts: Vec<String> = o.points.iter().map(|q| jv(*q)).collect();
                    format!(
                        "{{\"line\":{line},\"method\":\"{}\",\"ok\":true,\"time_s\":{},\
                         \"time_estimate_s\":{},\"iterations\":{},\"nodes\":{},\
                         \"error_estimate\":{},\"energy\":{},\"force\":{},\"moment0\":{},\
                         \"stretch\":{},\"points\":[{}]}}",
                        m.name(),
                        js(dt),
                        js(dte),
                        o.iterations,
                        o.nodes,
                        js(o.error_estimate),
                        js(o.energy),
                        jv(o.force),
                        jv(o.moment0),
                        js(o.stretch),
                        pts.join(",")
                    )
                }
                Err(e) => format!(
                    "{{\"line\":{line},\"method\":\"{}\",\"ok\":false,\"error\":\"{}\"}}",
                    m.name(),
                    e.replace('\\', "\\\\").replace('"', "'")
                ),
            };
            lines.push_str(&rec);
            lines.push('\n');
        }
        println!(
            "{{\"method\":\"{}\",\"problems\":{},\"solved\":{solved},\"repeat\":{repeat},\
             \"median_us\":{:.3},\"median_with_estimate_us\":{:.3},\
             \"median_error_estimate\":{}}}",
            m.name(),
            problems.len(),
            median(&mut t) * 1e6,
            median(&mut te) * 1e6,
            js(median(&mut ests))
        );
    }
    if let Some(out) = out {
        std::fs::write(out, lines).expect("write --out");
    }
}
