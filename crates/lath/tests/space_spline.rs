//! Spatial splines through pins: coplanar data against the plane spline, zero-energy shapes,
//! non-planar pins (helix, saddle) with continuity orders and invariants at the pins, corners,
//! invariance under rigid motions and reversal, tension, given length, bad input.

use lath::plane::spline::{self, SplineProblem};
use lath::space::spline::{solve, Params, SpaceSplineProblem, SpaceSplineSolution};
use lath::space::{invariants, DVec3, SpaceCurve, SpaceState};
use lath::{Energy, Error, PlaneCurve};

fn run(p: &SpaceSplineProblem) -> SpaceSplineSolution {
    match solve(p, &Params::default()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

fn open(pins: &[DVec3]) -> SpaceSplineProblem {
    SpaceSplineProblem {
        pins: pins.to_vec(),
        ..SpaceSplineProblem::default()
    }
}

fn closed(pins: &[DVec3]) -> SpaceSplineProblem {
    SpaceSplineProblem {
        pins: pins.to_vec(),
        closed: true,
        ..SpaceSplineProblem::default()
    }
}

fn pins_met(p: &SpaceSplineProblem, s: &SpaceSplineSolution) -> f64 {
    p.pins
        .iter()
        .zip(&s.pin_s)
        .map(|(q, t)| (s.curve.eval(*t).point - *q).length())
        .fold(0.0, f64::max)
}

fn rigid() -> (glam::DQuat, DVec3) {
    (
        glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.6).normalize(), 1.1),
        DVec3::new(0.7, -2.0, 1.5),
    )
}

/// `d^j K / ds^j` of the natural curvature in space: `k1^(j) M1 + k2^(j) M2`.
fn kvec(st: &SpaceState, j: usize) -> DVec3 {
    st.frame[0] * st.natural[j][0] + st.frame[1] * st.natural[j][1]
}

/// Jumps at pin `i` (between the end of the span before and the start of the span after) of
/// position, tangent and `k^(0..3)`, relative to the largest size of each on the curve.
fn jumps(s: &SpaceSplineSolution, i: usize) -> [f64; 6] {
    let m = s.forces.len();
    let a = s.curve.end_of_span((i + m - 1) % m);
    let b = s.curve.eval(s.pin_s[i]);
    let samples = s.curve.samples(400);
    let mut out = [0.0; 6];
    out[0] = (a.point - b.point).length() / s.length;
    out[1] = (a.tangent - b.tangent).length();
    for j in 0..4 {
        let scale = samples
            .iter()
            .fold(0.0f64, |m, st| m.max(kvec(st, j).length()));
        out[2 + j] = (kvec(&b, j) - kvec(&a, j)).length() / scale;
    }
    out
}

fn helix(ts: &[f64]) -> Vec<DVec3> {
    ts.iter()
        .map(|&t| DVec3::new(t.cos(), t.sin(), 0.25 * t))
        .collect()
}

fn saddle(k: usize) -> Vec<DVec3> {
    (0..k)
        .map(|i| {
            let t = std::f64::consts::TAU * (i as f64 + 0.1 * (i % 3) as f64) / k as f64;
            DVec3::new(t.cos(), t.sin(), 0.3 * (2.0 * t).cos())
        })
        .collect()
}

/// Smooth pins: r, T, k, k', k'' continuous, k''' jumps; C = 0 and H = tension on each span.
fn check_smooth(p: &SpaceSplineProblem, s: &SpaceSplineSolution, smooth: &[usize]) {
    assert!(
        pins_met(p, s) < 1e-10,
        "pins missed by {:e}",
        pins_met(p, s)
    );
    let mut third = 0.0f64;
    for &i in smooth {
        let [r, t, k0, k1, k2, k3] = jumps(s, i);
        assert!(
            r < 1e-10 && t < 1e-8 && k0 < 1e-8 && k1 < 1e-8 && k2 < 1e-8,
            "pin {i}: {r:e} {t:e} {k0:e} {k1:e} {k2:e}"
        );
        third = third.max(k3);
    }
    assert!(third > 1e-3, "k''' jumps somewhere: {third:e}");
    for (j, f) in s.forces.iter().enumerate() {
        let a = s.pin_s[j];
        let b = s.pin_s.get(j + 1).copied().unwrap_or(s.length);
        let size = s.curve.eval(a).moment.length().max(1.0);
        for q in 0..=8 {
            let st = s.curve.eval(a + (b - a) * (0.001 + 0.998 * q as f64 / 8.0));
            let [c, h] = invariants(p.energy, p.stiffness, *f, &st);
            assert!(c.abs() < 1e-8 * size, "span {j}: C = {c:e}");
            let want = if p.length.is_some() {
                s.hamiltonian
            } else {
                p.tension
            };
            assert!(
                (h - want).abs() < 1e-7 * size,
                "span {j}: H = {h} vs {want}"
            );
        }
    }
}

#[test]
fn coplanar_pins_give_the_plane_spline_rotated() {
    let (q, shift) = rigid();
    let open_pins = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.7], [3.0, 0.2], [3.5, -0.6]];
    let closed_pins = [[0.0, 0.0], [2.0, -0.3], [3.0, 1.0], [1.5, 2.2], [-0.3, 1.2]];
    for (closed, tension) in [(false, 0.0), (true, 0.0), (false, 0.5)] {
        let flat = if closed { closed_pins } else { open_pins };
        let pp = SplineProblem {
            pins: flat.to_vec(),
            closed,
            tension,
            ..SplineProblem::default()
        };
        let ps = spline::solve(&pp, &spline::Params::default()).unwrap();
        let lift = |u: [f64; 2]| q * DVec3::new(u[0], u[1], 0.0) + shift;
        let p = SpaceSplineProblem {
            pins: flat.iter().map(|u| lift(*u)).collect(),
            closed,
            tension,
            ..SpaceSplineProblem::default()
        };
        let s = run(&p);
        assert!((s.length - ps.length).abs() < 1e-9 * s.length);
        assert!((s.energy - ps.energy).abs() < 1e-9 * (1.0 + ps.energy));
        for (a, b) in s.pin_s.iter().zip(&ps.pin_s) {
            assert!((a - b).abs() < 1e-9);
        }
        for k in 0..=40 {
            let t = s.length * k as f64 / 40.0;
            let (a, b) = (s.curve.eval(t), ps.curve.eval(t));
            assert!((a.point - lift(b.point)).length() < 1e-9);
            assert!((a.curvature() - b.curvature[0].abs()).abs() < 1e-8);
            assert!(a.curvature_torsion().abs() < 1e-9);
        }
    }
}

#[test]
fn cocircular_pins_give_the_arc_and_the_circle() {
    let (q, shift) = rigid();
    let r = 1.5;
    let on = |t: f64| q * DVec3::new(r * t.cos(), r * t.sin(), 0.0) + shift;
    let p = open(&[on(-0.4), on(0.5), on(1.9)]);
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    assert!((s.length - r * 2.3).abs() < 1e-9);
    assert!(s.energy.abs() < 1e-14);
    let p = closed(&[0.1, 1.0, 2.5, 3.1, 4.4, 5.5].map(on));
    let s = run(&p);
    assert!((s.length - std::f64::consts::TAU * r).abs() < 1e-9);
    assert!(s.energy.abs() < 1e-14);
    for st in s.curve.samples(50) {
        assert!((st.curvature() - 1.0 / r).abs() < 1e-8);
        assert!(((st.point - shift).length() - r).abs() < 1e-9);
    }
}

#[test]
fn collinear_pins_give_the_line() {
    let a = DVec3::new(0.2, -0.1, 0.4);
    let d = DVec3::new(1.0, 2.0, -0.5);
    let p = open(&[a, a + d * 0.3, a + d, a + d * 1.7]);
    let s = run(&p);
    assert!((s.length - 1.7 * d.length()).abs() < 1e-9);
    assert!(s.energy.abs() < 1e-16);
    assert!(pins_met(&p, &s) < 1e-10);
}

#[test]
fn helix_pins_open() {
    let p = open(&helix(&[0.0, 0.9, 2.0, 2.8, 4.0]));
    let s = run(&p);
    check_smooth(&p, &s, &[1, 2, 3]);
    // free ends: k' = k'' = 0
    for st in [s.curve.eval(0.0), s.curve.eval(s.length)] {
        assert!(kvec(&st, 1).length() < 1e-8 && kvec(&st, 2).length() < 1e-8);
    }
    assert!(s.report.converged && s.report.error_estimate < 1e-10);
    // the reaction at a pin is perpendicular to the tangent
    for i in 1..4 {
        let t = s.curve.eval(s.pin_s[i]).tangent;
        let df = s.forces[i] - s.forces[i - 1];
        assert!(df.dot(t).abs() <= 1e-7 * df.length().max(1e-3), "pin {i}");
    }
    // reversal gives the same curve
    let mut rev = p.pins.clone();
    rev.reverse();
    let r = run(&open(&rev));
    assert!((r.length - s.length).abs() < 1e-9);
    assert!((r.energy - s.energy).abs() < 1e-9 * s.energy);
    for k in 0..=20 {
        let t = s.length * k as f64 / 20.0;
        assert!((r.curve.eval(s.length - t).point - s.curve.eval(t).point).length() < 1e-9);
    }
}

#[test]
fn saddle_closed_and_rigid_motion() {
    let p = closed(&saddle(7));
    let s = run(&p);
    check_smooth(&p, &s, &[0, 1, 2, 3, 4, 5, 6]);
    assert!(s.energy > 1e-3);
    let (q, shift) = rigid();
    let moved = closed(&p.pins.iter().map(|v| q * *v + shift).collect::<Vec<_>>());
    let m = run(&moved);
    assert!((m.length - s.length).abs() < 1e-9);
    assert!((m.energy - s.energy).abs() < 1e-9 * s.energy);
    for k in 0..=20 {
        let t = s.length * k as f64 / 20.0;
        let want = q * s.curve.eval(t).point + shift;
        assert!((m.curve.eval(t).point - want).length() < 1e-9);
    }
    for (a, b) in m.forces.iter().zip(&s.forces) {
        assert!((*a - q * *b).length() < 1e-7 * (1.0 + b.length()));
    }
}

#[test]
fn saddle_with_corners_breaks_the_tangent_only_there() {
    let p = SpaceSplineProblem {
        corners: vec![0, 4],
        ..closed(&saddle(8))
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    for c in [0, 4] {
        let t = s.pin_s[c];
        let (a, b) = if c == 0 {
            (s.curve.eval(s.length), s.curve.eval(0.0))
        } else {
            (s.curve.eval(t - 1e-9), s.curve.eval(t))
        };
        assert!((a.tangent - b.tangent).length() > 1e-3, "corner {c}");
        for st in [a, b] {
            assert!(kvec(&st, 1).length() < 1e-8 && kvec(&st, 2).length() < 1e-8);
        }
    }
    let [r, t, k0, k1, k2, _] = jumps(&s, 2);
    assert!(r < 1e-10 && t < 1e-8 && k0 < 1e-8 && k1 < 1e-8 && k2 < 1e-8);
}

#[test]
fn tension_shortens_and_length_is_met() {
    let p = open(&helix(&[0.0, 0.9, 2.0, 2.8, 4.0]));
    let s0 = run(&p);
    let p1 = SpaceSplineProblem {
        tension: 2.0,
        ..p.clone()
    };
    let s1 = run(&p1);
    check_smooth(&p1, &s1, &[1, 2, 3]);
    assert!((s1.hamiltonian - 2.0).abs() < 1e-12);
    assert!(s1.length < s0.length);
    let target = s0.length * 1.02;
    let p2 = SpaceSplineProblem {
        length: Some(target),
        ..p.clone()
    };
    let s2 = run(&p2);
    assert!((s2.length - target).abs() < 1e-9 * target);
    assert!(s2.energy > s0.energy);
    check_smooth(&p2, &s2, &[1, 2, 3]);
}

#[test]
fn prescribed_tangent_and_curvature_are_met() {
    let t0 = DVec3::new(0.0, 1.0, 0.6).normalize();
    let k0 = DVec3::new(-0.5, 0.0, 0.0);
    let p = SpaceSplineProblem {
        tangents: vec![(0, t0), (4, DVec3::new(0.0, 0.0, 1.0))],
        curvatures: vec![(0, k0)],
        ..open(&helix(&[0.0, 0.9, 2.0, 2.8, 4.0]))
    };
    let s = run(&p);
    check_smooth(&p, &s, &[1, 2, 3]);
    let a = s.curve.eval(0.0);
    assert!((a.tangent - t0).length() < 1e-9);
    assert!((a.curvature_vector() - k0).length() < 1e-8);
    assert!((s.curve.eval(s.length).tangent - DVec3::Z).length() < 1e-9);
}

#[test]
fn bad_input_is_an_input_error() {
    let key = |p: &SpaceSplineProblem| match solve(p, &Params::default()) {
        Err(Error::Input { key, .. }) => key,
        other => panic!("expected an input error, got {other:?}"),
    };
    let pins = helix(&[0.0, 1.0, 2.0]);
    assert_eq!(key(&open(&pins[..1])), "pins");
    assert_eq!(key(&open(&[pins[0], pins[1], pins[1]])), "pins");
    assert_eq!(key(&closed(&pins[..2])), "pins");
    let with = |f: &dyn Fn(&mut SpaceSplineProblem)| {
        let mut p = open(&pins);
        f(&mut p);
        key(&p)
    };
    assert_eq!(with(&|p| p.corners = vec![3]), "corners");
    assert_eq!(with(&|p| p.corners = vec![0]), "corners");
    assert_eq!(with(&|p| p.tangents = vec![(1, DVec3::ZERO)]), "tangents");
    assert_eq!(with(&|p| p.curvatures = vec![(1, DVec3::X)]), "curvatures");
    assert_eq!(
        with(&|p| {
            p.tangents = vec![(1, DVec3::X)];
            p.curvatures = vec![(1, DVec3::X)];
        }),
        "curvatures"
    );
    assert_eq!(with(&|p| p.energy = Energy::DesAlt), "energy");
    assert_eq!(with(&|p| p.tension = -1.0), "tension");
    assert_eq!(with(&|p| p.length = Some(0.5)), "length");
    assert_eq!(with(&|p| p.stiffness = 0.0), "stiffness");
    assert_eq!(with(&|p| p.pins[1].y = f64::NAN), "pins[1].y");
}

#[test]
fn elastica_spline_in_space() {
    let p = SpaceSplineProblem {
        energy: Energy::ELASTICA,
        tension: 0.5,
        ..open(&helix(&[0.0, 1.0, 2.1, 3.0]))
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    // kappa continuous, kappa' jumps
    let mut first = 0.0f64;
    for i in 1..3 {
        let [_, t, k0, k1, _, _] = jumps(&s, i);
        assert!(t < 1e-8 && k0 < 1e-8, "pin {i}");
        first = first.max(k1);
    }
    assert!(first > 1e-3);
}

#[test]
fn no_curve_near_the_start_is_refused_with_a_suggestion() {
    let (q, shift) = rigid();
    let flat = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.7], [3.0, 0.2], [3.5, -0.6]];
    for lift in [0.0, 0.2] {
        let pins: Vec<DVec3> = flat
            .iter()
            .enumerate()
            .map(|(i, u)| q * DVec3::new(u[0], u[1], lift * (i % 2) as f64) + shift)
            .collect();
        match solve(&closed(&pins), &Params::default()) {
            Err(Error::Numerical { reason, .. }) => {
                assert!(
                    reason.contains("`tension`") && reason.contains("`length`"),
                    "{reason}"
                )
            }
            other => panic!("expected a refusal, got {other:?}"),
        }
    }
}

#[test]
fn two_pins_give_the_segment_and_degenerate_spans_need_tension() {
    let (a, b) = (DVec3::new(0.1, 0.2, 0.3), DVec3::new(1.0, -0.5, 2.0));
    let s = run(&open(&[a, b]));
    assert!((s.length - (b - a).length()).abs() < 1e-12);
    assert!(s.energy.abs() < 1e-20);
    assert!((s.curve.eval(0.5 * s.length).point - 0.5 * (a + b)).length() < 1e-12);
    // a corner next to a free end, pins not coplanar: refused without tension
    let p = SpaceSplineProblem {
        corners: vec![1],
        ..open(&helix(&[0.0, 1.0, 2.0, 3.0]))
    };
    match solve(&p, &Params::default()) {
        Err(Error::Input { key, .. }) => assert_eq!(key, "tension"),
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn order_two_spline_in_space() {
    let p = SpaceSplineProblem {
        energy: Energy::Order(2),
        ..closed(&saddle(6))
    };
    let s = run(&p);
    assert!(pins_met(&p, &s) < 1e-10);
    // k^(0..4) continuous at smooth pins, k^(5) jumps (checked up to k''' here)
    for i in 0..6 {
        let [r, t, k0, k1, k2, k3] = jumps(&s, i);
        assert!(r < 1e-10 && t < 1e-8 && k0 < 1e-8 && k1 < 1e-8 && k2 < 1e-8 && k3 < 1e-7);
    }
    for (j, f) in s.forces.iter().enumerate() {
        let st = s.curve.eval(
            s.pin_s[j] + 0.3 * (s.pin_s.get(j + 1).copied().unwrap_or(s.length) - s.pin_s[j]),
        );
        let [c, h] = invariants(p.energy, 1.0, *f, &st);
        assert!(
            c.abs() < 1e-7 && h.abs() < 1e-7,
            "span {j}: C {c:e} H {h:e}"
        );
    }
}

#[test]
fn energy_derivative_in_the_length_is_minus_h() {
    let base = open(&helix(&[0.0, 0.9, 2.0, 2.8, 4.0]));
    let free = run(&base);
    let with = |l: f64| {
        run(&SpaceSplineProblem {
            length: Some(l),
            ..base.clone()
        })
    };
    let target = free.length * 1.03;
    let s = with(target);
    let dl = 2e-4 * target;
    let fd = (with(target + dl).energy - with(target - dl).energy) / (2.0 * dl);
    assert!(
        (fd + s.hamiltonian).abs() < 1e-4 * s.hamiltonian.abs(),
        "{fd} vs {}",
        -s.hamiltonian
    );
}

#[test]
fn the_circle_start_and_the_plane_continuation_agree() {
    let pins: Vec<DVec3> = (0..9)
        .map(|i| {
            let t = 0.5 * i as f64;
            DVec3::new(t.cos(), t.sin(), 0.3 * t)
        })
        .collect();
    let p = open(&pins);
    let a = run(&p);
    let b = solve(&p, &Params::default().with_circle_start(false)).unwrap();
    assert!(
        a.report.notes[0].contains("circles"),
        "{:?}",
        a.report.notes
    );
    assert!(b.report.notes.iter().any(|n| n.contains("continuation")));
    assert!((a.length - b.length).abs() < 1e-9 * a.length);
    for k in 0..=30 {
        let t = a.length * k as f64 / 30.0;
        assert!((a.curve.eval(t).point - b.curve.eval(t).point).length() < 1e-9);
    }
}

/// The bits of a solution: samples of the curve (position, frame, natural curvature and its
/// derivatives, moment), the pins' arc lengths, forces, energy, length and iterations.
fn fingerprint(s: &SpaceSplineSolution) -> Vec<u64> {
    let mut v: Vec<u64> = Vec::new();
    let bits = |u: DVec3| u.to_array().map(f64::to_bits);
    for st in s.curve.samples(41) {
        v.push(st.s.to_bits());
        for u in [st.point, st.tangent, st.frame[0], st.frame[1], st.moment] {
            v.extend(bits(u));
        }
        v.extend(st.natural.iter().flat_map(|k| k.map(f64::to_bits)));
    }
    v.extend(s.pin_s.iter().map(|x| x.to_bits()));
    v.extend(s.forces.iter().flat_map(|&f| bits(f)));
    v.extend([s.hamiltonian, s.holonomy, s.energy, s.length].map(f64::to_bits));
    v.push(s.report.iterations as u64);
    v
}

#[test]
fn results_do_not_depend_on_what_the_thread_solved_before() {
    let helix_pins = helix(&[0.0, 0.9, 2.0, 2.8, 4.0]);
    let ps = [
        open(&helix_pins),
        closed(&saddle(7)),
        SpaceSplineProblem {
            corners: vec![0, 4],
            ..closed(&saddle(8))
        },
        SpaceSplineProblem {
            tension: 2.0,
            ..open(&helix_pins)
        },
    ];
    let print = |p: &SpaceSplineProblem| fingerprint(&run(p));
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
    let forwards: Vec<usize> = (0..ps.len()).collect();
    let backwards: Vec<usize> = forwards.iter().rev().copied().collect();
    for (order, what) in [(&forwards, "after the others"), (&backwards, "in reverse")] {
        let got: Vec<Vec<u64>> = order.iter().map(|&i| print(&ps[i])).collect();
        check(&got, order, what);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mixed = [2, 0, 3, 3, 1, 0, 2, 1];
    use rayon::prelude::*;
    let got: Vec<Vec<u64>> = pool.install(|| mixed.par_iter().map(|&i| print(&ps[i])).collect());
    check(&got, &mixed, "in a pool of two threads");
}
