//! Splines through pins: zero-energy shapes, continuity orders at pins, corners, tension,
//! given length, the libspiro glyph, bad input.

use lath::plane::spline::{solve, Params, SplineProblem, SplineSolution};
use lath::{Energy, Error, PlaneCurve};
mod glyph;
use glyph::GLYPH;

fn run(p: &SplineProblem) -> SplineSolution {
    match solve(p, &Params::default()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

fn pins_met(p: &SplineProblem, s: &SplineSolution) -> f64 {
    p.pins
        .iter()
        .zip(&s.pin_s)
        .map(|(q, t)| {
            let r = s.curve.eval(*t).point;
            (r[0] - q[0]).hypot(r[1] - q[1])
        })
        .fold(0.0, f64::max)
}

fn open(pins: &[[f64; 2]]) -> SplineProblem {
    SplineProblem {
        pins: pins.to_vec(),
        ..SplineProblem::default()
    }
}

#[test]
fn three_pins_give_the_circular_arc() {
    let c = [0.3, -0.2];
    let r = 2.0;
    let at = |t: f64| [c[0] + r * t.cos(), c[1] + r * t.sin()];
    let p = open(&[at(-0.4), at(0.5), at(1.9)]);
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    assert!((s.length - r * 2.3).abs() < 1e-9, "{}", s.length);
    for st in s.curve.samples(40) {
        let d = (st.point[0] - c[0]).hypot(st.point[1] - c[1]);
        assert!((d - r).abs() < 1e-9, "{d}");
        assert!((st.curvature[0] - 1.0 / r).abs() < 1e-8);
    }
    assert!(s.energy.abs() < 1e-16);
    assert!((s.pin_s[1] - r * 0.9).abs() < 1e-9);
}

#[test]
fn collinear_pins_give_the_line_and_a_corner_gives_two_lines() {
    let p = open(&[[0.0, 0.0], [1.0, 0.5], [3.0, 1.5], [3.5, 1.75]]);
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    assert!((s.length - 3.5f64.hypot(1.75)).abs() < 1e-9);
    let mut p = open(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]);
    p.corners = vec![1];
    let s = run(&p);
    assert!((s.length - 2.0 * 2f64.sqrt()).abs() < 1e-9, "{}", s.length);
    assert!(s.energy.abs() < 1e-16);
}

#[test]
fn cocircular_closed_pins_give_the_circle() {
    let r = 1.5;
    let pins: Vec<[f64; 2]> = [0.1, 1.0, 2.5, 3.1, 4.4, 5.5]
        .iter()
        .map(|t: &f64| [2.0 + r * t.cos(), -1.0 + r * t.sin()])
        .collect();
    let p = SplineProblem {
        pins,
        closed: true,
        ..SplineProblem::default()
    };
    let s = run(&p);
    assert!((s.length - 2.0 * std::f64::consts::PI * r).abs() < 1e-9);
    for st in s.curve.samples(50) {
        assert!(
            (st.curvature[0] - 1.0 / r).abs() < 1e-8,
            "{}",
            st.curvature[0]
        );
    }
}

/// Jumps of `kappa^(j)` at pin `i`, relative to the largest `|kappa^(j)|` on the curve, from
/// one-sided states `h` before and after.
fn jumps(s: &SplineSolution, i: usize, h: f64) -> [f64; 4] {
    let t = s.pin_s[i];
    let (a, b) = (s.curve.eval(t - h), s.curve.eval(t + h));
    let samples = s.curve.samples(400);
    let mut out = [0.0; 4];
    for (j, o) in out.iter_mut().enumerate() {
        let scale = samples
            .iter()
            .fold(0.0f64, |m, st| m.max(st.curvature[j].abs()));
        *o = (b.curvature[j] - a.curvature[j]).abs() / scale;
    }
    out
}

#[test]
fn glyph_smooth_des_continuity_orders_at_pins() {
    let p = SplineProblem {
        pins: GLYPH.to_vec(),
        closed: true,
        ..SplineProblem::default()
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10 * 300.0);
    assert!(s.report.residual < 1e-10);
    let mut third = 0.0f64;
    for i in 1..15 {
        let [k0, k1, k2, k3] = jumps(&s, i, 1e-6);
        assert!(
            k0 < 1e-7 && k1 < 1e-7 && k2 < 1e-6,
            "pin {i}: {k0:e} {k1:e} {k2:e}"
        );
        third = third.max(k3);
    }
    assert!(third > 1e-3, "kappa''' jumps somewhere: {third:e}");
    // the reaction at a pin is perpendicular to the tangent
    for i in 1..15 {
        let t = s.curve.eval(s.pin_s[i]).tangent();
        let (f0, f1) = (s.forces[i - 1], s.forces[i]);
        let dot = (f1[0] - f0[0]) * t[0] + (f1[1] - f0[1]) * t[1];
        let size = (f1[0] - f0[0]).hypot(f1[1] - f0[1]);
        assert!(dot.abs() <= 1e-6 * size, "pin {i}: {dot:e} vs {size:e}");
    }
}

#[test]
fn glyph_with_corners_breaks_the_tangent_only_there() {
    let p = SplineProblem {
        pins: GLYPH.to_vec(),
        closed: true,
        corners: vec![0, 1, 7, 8],
        ..SplineProblem::default()
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10 * 300.0);
    let (a, b) = (
        s.curve.eval(s.pin_s[1] - 1e-6),
        s.curve.eval(s.pin_s[1] + 1e-6),
    );
    assert!((a.angle - b.angle).abs() > 1e-3);
    // natural conditions on both sides of a corner: kappa' = kappa'' = 0
    let after = s.curve.eval(s.pin_s[1]);
    assert!(after.curvature[1].abs() < 1e-12 && after.curvature[2].abs() < 1e-12);
    // spans between two corners are straight
    let mid = s.curve.eval(0.5 * (s.pin_s[0] + s.pin_s[1]));
    assert!(mid.curvature[0].abs() < 1e-12);
    let [k0, k1, k2, _] = jumps(&s, 4, 1e-6);
    assert!(k0 < 1e-7 && k1 < 1e-7 && k2 < 1e-6);
}

#[test]
fn tension_shortens_and_length_is_met() {
    let base = SplineProblem {
        pins: vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.7], [3.0, 0.6], [4.0, 0.2]],
        ..SplineProblem::default()
    };
    let s0 = run(&base);
    let s1 = run(&SplineProblem {
        tension: 1.0,
        ..base.clone()
    });
    assert!(s0.hamiltonian.abs() < 1e-9);
    assert!((s1.hamiltonian - 1.0).abs() < 1e-9, "{}", s1.hamiltonian);
    assert!(s1.length < s0.length);
    // a given length (the glyph, 1% longer than its free spline)
    let glyph = SplineProblem {
        pins: GLYPH.to_vec(),
        closed: true,
        ..SplineProblem::default()
    };
    let g0 = run(&glyph);
    let target = g0.length * 1.01;
    let with = |l: f64| {
        run(&SplineProblem {
            length: Some(l),
            ..glyph.clone()
        })
    };
    let g1 = with(target);
    assert!((g1.length - target).abs() < 1e-9 * target);
    assert!(pins_met(&glyph, &g1) < 1e-10 * 300.0);
    assert!(g1.energy > g0.energy);
    // dE/dlength = -H at the stationary curve (central difference in the given length)
    let dl = 2e-4 * target;
    let fd = (with(target + dl).energy - with(target - dl).energy) / (2.0 * dl);
    assert!(
        (fd + g1.hamiltonian).abs() < 1e-3 * g1.hamiltonian.abs(),
        "{fd} {}",
        g1.hamiltonian
    );
}

#[test]
fn elastica_spline_has_curvature_continuous_and_kappa_prime_jumping() {
    let p = SplineProblem {
        pins: vec![[0.0, 0.0], [1.0, 0.5], [2.0, 0.7], [3.0, 0.6], [4.0, 0.2]],
        energy: Energy::ELASTICA,
        tension: 0.5,
        ..SplineProblem::default()
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    let [k0, k1, _, _] = jumps(&s, 2, 1e-7);
    assert!(k0 < 1e-5 && k1 > 1e-3, "{k0:e} {k1:e}");
    // free ends of the elastica: kappa = 0
    assert!(s.curve.eval(0.0).curvature[0].abs() < 1e-9);
}

#[test]
fn prescribed_end_tangents_are_met() {
    let p = SplineProblem {
        pins: vec![[0.0, 0.0], [1.0, 0.3], [2.0, 0.0]],
        tangents: vec![(0, 0.6), (2, -0.2)],
        tension: 0.1,
        ..SplineProblem::default()
    };
    let s = run(&p);
    assert!((s.curve.eval(0.0).angle - 0.6).abs() < 1e-10);
    assert!((s.curve.eval(s.length).angle + 0.2).abs() < 1e-10);
}

#[test]
fn bad_input_is_an_input_error() {
    let key = |p: SplineProblem| match solve(&p, &Params::default()) {
        Err(Error::Input { key, .. }) => key,
        other => panic!("{other:?}"),
    };
    assert_eq!(key(open(&[[0.0, 0.0]])), "pins");
    assert_eq!(key(open(&[[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])), "pins");
    let mut p = open(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]);
    p.corners = vec![3];
    assert_eq!(key(p), "corners");
    let mut p = open(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]);
    p.tension = -1.0;
    assert_eq!(key(p), "tension");
    let mut p = open(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]);
    p.length = Some(1.0);
    assert_eq!(key(p), "length");
}

#[test]
fn the_error_estimate_bounds_the_distance_to_a_finer_solution() {
    let glyph = |corners: Vec<usize>| SplineProblem {
        pins: GLYPH.to_vec(),
        closed: true,
        corners,
        ..SplineProblem::default()
    };
    let open_glyph = SplineProblem {
        closed: false,
        ..glyph(vec![])
    };
    let glyph_of = |energy| SplineProblem {
        energy,
        ..glyph(vec![])
    };
    let zigzag = SplineProblem {
        pins: vec![
            [0.0, 0.0],
            [1.0, 1.0],
            [2.0, 0.0],
            [3.0, 1.0],
            [4.0, 0.0],
            [5.0, 1.0],
        ],
        tension: 10.0,
        ..SplineProblem::default()
    };
    let wave = SplineProblem {
        pins: (0..40)
            .map(|i| [0.3 * i as f64, (0.39 * i as f64).sin()])
            .collect(),
        energy: Energy::Order(2),
        ..SplineProblem::default()
    };
    for p in [
        glyph(vec![]),
        glyph(vec![0, 1, 7, 8]),
        glyph(vec![3, 10]),
        open_glyph,
        glyph_of(Energy::Order(0)),
        glyph_of(Energy::Order(2)),
        zigzag,
        wave,
    ] {
        let s = run(&p);
        let fine = solve(
            &p,
            &Params::default()
                .with_tolerance(1e-13)
                .with_min_nodes(40)
                .with_max_nodes(90),
        )
        .unwrap();
        // the estimate is relative to the mean chord
        let m = p.spans() as f64;
        let chords: f64 = (0..p.spans())
            .map(|j| {
                let (a, b) = (p.pins[j], p.pins[(j + 1) % p.pins.len()]);
                (a[0] - b[0]).hypot(a[1] - b[1])
            })
            .sum();
        let ell = chords / m;
        let est = s.report.error_estimate;
        assert!(est <= 1e-10, "{est}");
        let mut worst = 0.0f64;
        for k in 0..=3000 {
            let t = k as f64 / 3000.0;
            let a = s.curve.eval(t * s.length).point;
            let b = fine.curve.eval(t * fine.length).point;
            worst = worst.max((a[0] - b[0]).hypot(a[1] - b[1]) / ell);
        }
        assert!(worst <= est, "true {worst:e} above the estimate {est:e}");
        assert!((s.length - fine.length).abs() <= est * ell * m);
    }
}

#[test]
fn a_steep_zigzag_needs_tension_and_gets_it() {
    let zig = vec![
        [0.0, 0.0],
        [1.0, 1.0],
        [2.0, 0.0],
        [3.0, 1.0],
        [4.0, 0.0],
        [5.0, 1.0],
    ];
    // without tension the spline runs away into loops: refused, with the suggestion, and
    // soon: stagnating Newton runs stop (375 iterations over the homotopy and the finer
    // grids; 947 when every run went on to 60 steps)
    match solve(&open(&zig), &Params::default()) {
        Err(Error::Numerical {
            reason, iterations, ..
        }) => {
            assert!(reason.contains("`tension`"), "{reason}");
            assert!(iterations < 500, "refused after {iterations} iterations");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    for tension in [10.0, 100.0] {
        let p = SplineProblem {
            tension,
            ..open(&zig)
        };
        let s = run(&p);
        assert!(pins_met(&p, &s) < 1e-10);
        assert!((s.hamiltonian - tension).abs() < 1e-8 * tension);
        // more tension: shorter, towards the polygon (7.07)
        assert!(s.length > 50f64.sqrt() && s.length < 8.2, "{}", s.length);
    }
}

/// The bits of a solution: samples of the curve (position, angle, curvature and its
/// derivatives, moment), the pins' arc lengths, forces, energy, length and iterations.
fn fingerprint(s: &SplineSolution) -> Vec<u64> {
    let mut v: Vec<u64> = Vec::new();
    for st in s.curve.samples(41) {
        v.extend([st.s, st.point[0], st.point[1], st.angle, st.moment].map(f64::to_bits));
        v.extend(st.curvature.map(f64::to_bits));
    }
    v.extend(s.pin_s.iter().map(|x| x.to_bits()));
    v.extend(s.forces.iter().flat_map(|f| f.map(f64::to_bits)));
    v.extend([s.hamiltonian, s.energy, s.length].map(f64::to_bits));
    v.push(s.report.iterations as u64);
    v
}

/// Problems of different sizes and patterns (smooth, corners, open and closed, orders 0 to 4,
/// tension, given length, prescribed angles): the glyph's two, a few pins' many (open along a
/// row, closed around a ring).
fn assorted() -> Vec<SplineProblem> {
    let few = [[0.0, 0.0], [1.0, 0.5], [2.2, 0.4], [3.2, -0.1], [4.3, 0.2]];
    let ring = [[0.0, 0.0], [1.0, -0.2], [1.8, 0.5], [1.2, 1.4], [0.1, 1.0]];
    let mut ps = vec![
        SplineProblem {
            pins: GLYPH.to_vec(),
            closed: true,
            ..SplineProblem::default()
        },
        SplineProblem {
            pins: GLYPH.to_vec(),
            closed: true,
            corners: vec![0, 1, 7, 8],
            ..SplineProblem::default()
        },
    ];
    for n in 0..=4 {
        for closed in [false, true] {
            ps.push(SplineProblem {
                pins: if closed { ring.to_vec() } else { few.to_vec() },
                closed,
                corners: if closed { vec![2] } else { vec![] },
                energy: Energy::Order(n),
                ..SplineProblem::default()
            });
        }
    }
    ps.push(SplineProblem {
        pins: few.to_vec(),
        length: Some(5.0),
        ..SplineProblem::default()
    });
    ps.push(SplineProblem {
        pins: few.to_vec(),
        tension: 2.0,
        tangents: vec![(0, 0.3)],
        ..SplineProblem::default()
    });
    ps
}

#[test]
fn results_do_not_depend_on_what_the_thread_solved_before() {
    let ps = assorted();
    let print = |p: &SplineProblem| fingerprint(&run(p));
    // each problem alone, on a thread of its own
    let alone: Vec<Vec<u64>> = ps
        .iter()
        .map(|p| std::thread::scope(|s| s.spawn(|| print(p)).join().unwrap()))
        .collect();
    let check = |got: &[Vec<u64>], order: &[usize], what: &str| {
        for (f, &i) in got.iter().zip(order) {
            assert!(
                *f == alone[i],
                "problem {i} {what}: not the bits of its lone solve"
            );
        }
    };
    // one after the other on this thread, forwards, backwards, and twice each
    let forwards: Vec<usize> = (0..ps.len()).collect();
    let backwards: Vec<usize> = forwards.iter().rev().copied().collect();
    let twice: Vec<usize> = forwards.iter().flat_map(|&i| [i, i]).collect();
    for (order, what) in [
        (&forwards, "after the others"),
        (&backwards, "in reverse"),
        (&twice, "solved twice"),
    ] {
        let got: Vec<Vec<u64>> = order.iter().map(|&i| print(&ps[i])).collect();
        check(&got, order, what);
    }
    // in a pool of two threads, in two interleavings
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut mixed: Vec<usize> = (0..3 * ps.len()).map(|k| k % ps.len()).collect();
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    for i in (1..mixed.len()).rev() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        mixed.swap(i, (seed >> 33) as usize % (i + 1));
    }
    for order in [&mixed, &backwards] {
        use rayon::prelude::*;
        let got: Vec<Vec<u64>> =
            pool.install(|| order.par_iter().map(|&i| print(&ps[i])).collect());
        check(&got, order, "in a pool of two threads");
    }
}

/// Issue #18: the span system is stored by its band, so memory grows linearly with the pins.
/// 3000 pins on a gentle sine row (21000 unknowns: a dense Jacobian and its factors would take
/// 2 x 3.5 GB, and the start's fit 2 x 0.3 GB) solve, open and closed, meeting every pin. (A
/// solve of 10^5 pins takes a few hundred MB: `bench/RESULTS.md`, "Issue #18".)
#[test]
fn thousands_of_pins_solve_in_linear_memory() {
    let np = 3000;
    let row: Vec<[f64; 2]> = (0..np)
        .map(|i| [i as f64, 0.3 * (0.4 * i as f64).sin()])
        .collect();
    let r = np as f64 / std::f64::consts::TAU;
    let circle: Vec<[f64; 2]> = (0..np)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / np as f64;
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    for (pins, closed) in [(row, false), (circle, true)] {
        let p = SplineProblem {
            pins,
            closed,
            ..SplineProblem::default()
        };
        let s = run(&p);
        assert!(pins_met(&p, &s) < 1e-8, "closed {closed}");
    }
}

#[test]
fn more_pins_than_the_limit_are_bad_input() {
    let np = lath::plane::spline::MAX_PINS + 1;
    let p = open(&(0..np).map(|i| [i as f64, 0.0]).collect::<Vec<_>>());
    match solve(&p, &Params::default()) {
        Err(Error::Input { key, reason }) => {
            assert_eq!(key, "pins");
            assert!(reason.contains("at most 1000000 pins"), "{reason}");
        }
        other => panic!("{:?}", other.map(|s| s.length)),
    }
}
