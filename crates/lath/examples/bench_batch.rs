//! Times `lath::plane::bvp::solve` in-process over the problems of a JSON-lines file (one problem per line,
//! the `lath batch` schema), for `bench/compare.sh`.
//!
//! ```text
//! cargo run --release -p lath --example bench_batch -- PROBLEMS.jsonl [--repeat R] [--times OUT]
//! ```
//!
//! Every problem is solved once as a warm-up (this builds the thread's cached collocation grids),
//! then `R` more times (default 5); a problem's time is the median of its `R` solves. Prints one
//! JSON object with the summary (median, mean, percentiles over the problems, and the failures
//! with their line numbers and errors). `--times OUT` writes one line per problem:
//! `line ok seconds nodes iterations`.
//!
//! The problems are read with a small JSON parser of the examples' own (`support/json.rs`)
//! rather than `lath-io` (see there why). It understands the subset of the schema the
//! benchmark writes: `length`, `stiffness`, `energy` (`des`, `elastica`, `des-alt`, `order-n`),
//! `tolerance`, `samples` (ignored), and in `start` / `end`: `point`, `angle`, `curvature`,
//! `curvature_rate`, `curvature_derivatives`, `force`, `moment`. Anything else is an error.

use std::time::Instant;

use lath::plane::bvp::solve;
use lath::{End, Energy, PlaneProblem};

#[path = "support/json.rs"]
mod json;
use json::{num, nums, parse_json, Json};

fn vec2(v: &Json, key: &str) -> Result<[f64; 2], String> {
    let a = nums(v, key)?;
    if a.len() != 2 {
        return Err(format!("{key}: expected [x, y]"));
    }
    Ok([a[0], a[1]])
}

fn end(v: &Json, name: &str) -> Result<End, String> {
    let Json::Obj(m) = v else {
        return Err(format!("{name}: expected an object"));
    };
    let mut e = End::default();
    for (k, v) in m {
        let key = format!("{name}.{k}");
        match k.as_str() {
            "point" => e.point = Some(vec2(v, &key)?),
            "force" => e.force = Some(vec2(v, &key)?),
            "angle" => e.angle = Some(num(v, &key)?),
            "moment" => e.moment = Some(num(v, &key)?),
            "curvature" => e.curvature[0] = Some(num(v, &key)?),
            "curvature_rate" => e.curvature[1] = Some(num(v, &key)?),
            "curvature_derivatives" => {
                for (j, d) in nums(v, &key)?.into_iter().enumerate() {
                    *e.curvature
                        .get_mut(j + 1)
                        .ok_or_else(|| format!("{key}: too many"))? = Some(d);
                }
            }
            _ => return Err(format!("{key}: not understood by bench_batch")),
        }
    }
    Ok(e)
}

/// A problem line into the problem and its tolerance.
fn problem(line: &str) -> Result<(PlaneProblem, f64), String> {
    let Json::Obj(m) = parse_json(line)? else {
        return Err("expected an object".into());
    };
    let mut p = PlaneProblem::default();
    let mut tol = lath::plane::bvp::Params::default().tolerance;
    for (k, v) in &m {
        match k.as_str() {
            "length" => p.length = num(v, k)?,
            "stiffness" => p.stiffness = num(v, k)?,
            "tolerance" => tol = num(v, k)?,
            "samples" => {}
            "energy" => {
                let Json::Str(s) = v else {
                    return Err("energy: expected a string".into());
                };
                p.energy = match s.as_str() {
                    "des" => Energy::DES,
                    "elastica" => Energy::ELASTICA,
                    "des-alt" => Energy::DesAlt,
                    o => match o.strip_prefix("order-").and_then(|n| n.parse().ok()) {
                        Some(n) => Energy::Order(n),
                        None => return Err(format!("energy: unknown `{o}`")),
                    },
                };
            }
            "start" => p.start = end(v, "start")?,
            "end" => p.end = end(v, "end")?,
            _ => return Err(format!("{k}: not understood by bench_batch")),
        }
    }
    Ok((p, tol))
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = q * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[i]
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut file = None;
    let mut repeat = 5usize;
    let mut times_out = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--repeat" => repeat = it.next().and_then(|v| v.parse().ok()).expect("--repeat R"),
            "--times" => times_out = Some(it.next().expect("--times OUT").clone()),
            _ if file.is_none() => file = Some(a.clone()),
            _ => panic!("usage: bench_batch PROBLEMS.jsonl [--repeat R] [--times OUT]"),
        }
    }
    let file = file.expect("usage: bench_batch PROBLEMS.jsonl [--repeat R] [--times OUT]");
    let text = std::fs::read_to_string(&file).expect("read the problems");
    let mut problems = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let (p, tol) = problem(line).unwrap_or_else(|e| panic!("{file}:{}: {e}", i + 1));
        let params = lath::plane::bvp::Params::default().with_tolerance(tol);
        problems.push((i + 1, p, params));
    }
    let repeat = repeat.max(1);

    // Warm-up pass: records success and the error message.
    let mut outcome: Vec<Result<(usize, usize), String>> = Vec::with_capacity(problems.len());
    let t_warm = Instant::now();
    for (_, p, params) in &problems {
        outcome.push(
            solve(p, params)
                .map(|s| (s.report.nodes, s.report.iterations))
                .map_err(|e| e.to_string()),
        );
    }
    let warm = t_warm.elapsed().as_secs_f64();

    let mut samples = vec![Vec::with_capacity(repeat); problems.len()];
    let t_all = Instant::now();
    for _ in 0..repeat {
        for (k, (_, p, params)) in problems.iter().enumerate() {
            let t = Instant::now();
            let r = solve(std::hint::black_box(p), params);
            let dt = t.elapsed().as_secs_f64();
            std::hint::black_box(&r);
            samples[k].push(dt);
        }
    }
    let total = t_all.elapsed().as_secs_f64();
    let per: Vec<f64> = samples
        .iter_mut()
        .map(|v| {
            v.sort_by(f64::total_cmp);
            percentile(v, 0.5)
        })
        .collect();
    let mut sorted = per.clone();
    sorted.sort_by(f64::total_cmp);
    let ok_times: Vec<f64> = {
        let mut v: Vec<f64> = per
            .iter()
            .zip(&outcome)
            .filter(|(_, o)| o.is_ok())
            .map(|(t, _)| *t)
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    if let Some(out) = times_out {
        let mut s = String::new();
        for (((line, _, _), o), t) in problems.iter().zip(&outcome).zip(&per) {
            let (nodes, iterations) = o.as_ref().copied().unwrap_or((0, 0));
            s.push_str(&format!(
                "{line} {} {t:e} {nodes} {iterations}\n",
                o.is_ok() as u8
            ));
        }
        std::fs::write(out, s).expect("write --times");
    }
    let failures: Vec<String> = problems
        .iter()
        .zip(&outcome)
        .filter_map(|((line, _, _), o)| {
            o.as_ref().err().map(|e| {
                format!(
                    "{{\"line\":{line},\"error\":\"{}\"}}",
                    e.replace('\\', "\\\\").replace('"', "'")
                )
            })
        })
        .collect();
    let us = |x: f64| x * 1e6;
    println!(
        "{{\"problems\":{},\"solved\":{},\"repeat\":{repeat},\"warmup_s\":{warm:.6},\
         \"timed_total_s\":{total:.6},\"median_us\":{:.3},\"mean_us\":{:.3},\"p10_us\":{:.3},\
         \"p90_us\":{:.3},\"p99_us\":{:.3},\"max_us\":{:.3},\"median_solved_us\":{:.3},\
         \"failures\":[{}]}}",
        problems.len(),
        outcome.iter().filter(|o| o.is_ok()).count(),
        us(percentile(&sorted, 0.5)),
        us(per.iter().sum::<f64>() / per.len().max(1) as f64),
        us(percentile(&sorted, 0.1)),
        us(percentile(&sorted, 0.9)),
        us(percentile(&sorted, 0.99)),
        us(sorted.last().copied().unwrap_or(f64::NAN)),
        us(percentile(&ok_times, 0.5)),
        failures.join(",")
    );
}
