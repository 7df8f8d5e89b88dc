//! Tests of the figure computations (`lath_io::figures`): the data, against analytic facts,
//! the invariants of docs/mathematics.md §4 and the paper's statements.

use lath::space::SpaceCurve;
use lath::PlaneCurve;
use lath_io::figures::*;

/// `H = beta (kappa'^2 / 2 - kappa kappa'') + F . T` (docs/mathematics.md §4, plane form,
/// `beta = 1`) at 41 points of a marched curve: `(min, max)`.
fn h_range(c: &impl PlaneCurve, f: [f64; 2]) -> (f64, f64) {
    let l = c.length();
    let mut r = (f64::INFINITY, -f64::INFINITY);
    for i in 0..=40 {
        let st = c.eval(l * i as f64 / 40.0);
        let [k, k1, k2] = [st.curvature[0], st.curvature[1], st.curvature[2]];
        let t = st.tangent();
        let h = 0.5 * k1 * k1 - k * k2 + f[0] * t[0] + f[1] * t[1];
        r = (r.0.min(h), r.1.max(h));
    }
    r
}

#[test]
fn fig1_truss_converges_to_the_euler_spiral_at_second_order() {
    let f = fig1::compute(&fig1::Params::default()).expect("fig1");
    println!("{:?} order {}", f.study, f.order);
    assert!((f.order - 2.0).abs() < 0.1, "order {}", f.order);
    assert!(f.study.last().unwrap().1 < 2e-5);
    // eq. 1 holds: the third difference of the rotations vanishes
    assert!(f.spiral.truss.residual < 1e-14 && f.circle.truss.residual < 1e-14);
    // the straight truss: pins on the x axis, spacing h
    let h = f.params.length / f.params.diamonds as f64;
    for (j, p) in f.straight.pins.iter().enumerate() {
        assert!((p[0] - j as f64 * h).abs() < 1e-12 && p[1].abs() < 1e-12);
    }
    // the circle truss is a regular polygon: equal chords over two diamonds
    let pins = &f.circle.truss.pins;
    assert_eq!(pins.len(), f.params.diamonds + 1);
    let chord = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let c0 = chord(pins[0], pins[2]);
    assert!(c0 < 2.0 * h * (1.0 - 1e-4), "bent");
    for w in pins.windows(3) {
        assert!((chord(w[0], w[2]) - c0).abs() < 1e-12);
    }
    // exact member lengths: Newton converged; the departure does not fall with h (documented)
    for b in &f.exact {
        assert!(b.truss.residual < 1e-12, "gradient {}", b.truss.residual);
        assert!(b.truss.iterations < 30);
    }
    let ex = &f.exact_study;
    assert!(ex[ex.len() - 1].1 > 0.5 * ex[0].1, "{ex:?}");
}

#[test]
fn fig1_exact_truss_approaches_the_linear_one_for_small_bending() {
    // with the bending scaled down by 100 the nonlinearity (relative size ~ kappa^2/kappa')
    // shrinks by 100 and so does the departure from the spiral, relative to the turning
    let p = fig1::Params::default();
    let small = [p.spiral[0] * 0.01, p.spiral[1] * 0.01];
    let big = fig1::bent(12, p.length, p.half_height, p.spiral, fig1::Model::Exact).unwrap();
    let tiny = fig1::bent(12, p.length, p.half_height, small, fig1::Model::Exact).unwrap();
    let lin = fig1::bent(12, p.length, p.half_height, small, fig1::Model::Linear).unwrap();
    println!("{} {} {}", big.deviation, tiny.deviation, lin.deviation);
    assert!(tiny.deviation < 0.02 * big.deviation);
    assert!(lin.deviation < tiny.deviation);
}

#[test]
fn fig3_curvature_is_the_parabola() {
    let f = fig3::compute(&fig3::Params::default()).expect("fig3");
    let r = f.params.radius;
    assert_eq!(f.curves.len(), 6);
    for c in &f.curves {
        let k0 = if c.left { 1.0 / r } else { -1.0 / r };
        for i in 0..=20 {
            let s = c.curve.length() * i as f64 / 20.0;
            let st = c.curve.eval(s);
            let expect = k0 - 0.5 * c.moment * s * s;
            assert!(
                (st.curvature[0] - expect).abs() < 1e-8,
                "{} {expect}",
                st.curvature[0]
            );
        }
        let start = c.curve.eval(0.0).point;
        assert!((start[1] - r).abs() < 1e-15 && start[0] == 0.0);
    }
}

#[test]
fn fig4_curves_conserve_h_and_have_no_moment_on_the_line() {
    let f = fig4::compute(&fig4::Params::default()).expect("fig4");
    for c in &f.curves {
        let (lo, hi) = h_range(&c.curve, [c.force, 0.0]);
        assert!(hi - lo < 1e-7, "H varies by {}", hi - lo);
        // the moment M = Fx (y - line)
        for st in c.curve.samples(11) {
            let m = c.force * (st.point[1] - f.params.line);
            assert!((st.moment - m).abs() < 1e-9 * (1.0 + m.abs()));
        }
    }
}

#[test]
fn fig5_halves_are_one_equilibrium_in_compression() {
    let f = fig5::compute(&fig5::Params::default()).expect("fig5");
    let fx = f.star.force;
    for (theta, c) in &f.star.curves {
        assert!(fx * theta.cos() < 0.0, "compression at the point");
        // both halves carry the same H (a wrong sign in the reversal would change kappa'')
        let (a0, a1) = h_range(&c.ahead, [fx, 0.0]);
        let (b0, b1) = h_range(&c.back, [-fx, 0.0]);
        assert!(a1 - a0 < 1e-7 && b1 - b0 < 1e-7);
        assert!((a0 - b0).abs() < 1e-7, "H ahead {a0}, back {b0}");
        // kappa = kappa' = 0 at the common point, kappa'' = -Fx h
        let st = c.ahead.eval(0.0);
        assert!((st.curvature[2] + fx * f.params.height).abs() < 1e-12);
        let sb = c.back.eval(0.0);
        assert!((sb.curvature[2] - fx * f.params.height).abs() < 1e-12);
    }
}

#[test]
fn fig6_red_curve_is_symmetric_with_two_flat_zeros() {
    let f = fig6::compute(&fig6::Params::default()).expect("fig6");
    let r = &f.red;
    let l = f.params.length;
    println!(
        "{:?} theta {} asym {:e} march {:e}",
        r.ends, r.theta, r.asymmetry, r.march_agreement
    );
    for e in r.ends {
        assert!(e[0].abs() < 1e-8 && e[1].abs() * l < 1e-8, "{e:?}");
    }
    assert!(r.asymmetry < 1e-8, "asymmetry {}", r.asymmetry);
    let force = r.solution.force;
    assert!(force[0] > 0.0, "tension");
    assert!(
        force[1].abs() < 1e-8 * force[0],
        "horizontal force {force:?}"
    );
    // the march from P1 with the solved data retraces the solved curve
    assert!(r.march_agreement < 1e-6, "{}", r.march_agreement);
    // the two zeros are mirror images about x = 0
    let [p, q] = r.zeros();
    assert!((p[0] + q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
    // the family shares the force and the line of action: M = Fx (y - line) at P1
    let st = r.curve().eval(0.0);
    assert!((st.moment - force[0] * (st.point[1] - f.star.line)).abs() < 1e-9 * force[0]);
}

#[test]
fn fig7_is_symmetric_in_plan_and_antisymmetric_in_elevation() {
    let f = fig7::compute(&fig7::Params::default()).expect("fig7");
    assert!(f.plan_symmetry < 1e-3 && f.elevation_antisymmetry < 1e-2);
    let c = f.curve();
    let zmax = f.points(101).iter().map(|p| p.z.abs()).fold(0.0, f64::max);
    assert!(zmax > 1e-2, "three-dimensional");
    for s in [0.0, c.length()] {
        let st = c.eval(s);
        assert!(st.curvature() < 1e-8 && st.curvature_rate().abs() < 1e-6);
    }
    assert_eq!(f.vectors().len(), f.params.vectors);
}

#[test]
fn fig8_des_follows_the_quartic_and_des_alt_spreads() {
    let f = fig8::compute(&fig7::Params::default()).expect("fig8");
    println!(
        "DES k_max {} dev {}, alt k_max {} dev {}",
        f.des.kappa_max, f.des.deviation, f.alt.kappa_max, f.alt.deviation
    );
    // the paper: almost indistinguishable from the quartic (1.07% measured)
    assert!(f.des.deviation < 0.015, "{}", f.des.deviation);
    // DES-alt: lower peak, curvature spread further
    assert!(f.alt.kappa_max < 0.95 * f.des.kappa_max);
    let at = |p: &fig8::Profile, s: f64| {
        p.kappa
            .iter()
            .min_by(|a, b| (a[0] - s).abs().total_cmp(&(b[0] - s).abs()))
            .unwrap()[1]
    };
    for s in [-0.8, 0.8] {
        assert!(at(&f.alt, s) > at(&f.des, s));
    }
    assert!(f.alt.deviation > f.des.deviation);
}
