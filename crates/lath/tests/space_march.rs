//! Tests of `lath::space::march`: integrating the spatial equilibrium equations from start data.

use glam::{DMat3, DQuat};
use lath::plane::march::Params;
use lath::space::{
    invariants, march, DVec3, SpaceCurve, SpaceMarchCurve, SpaceMarchProblem, SpaceSolution,
    SpaceState,
};
use lath::{Energy, Error, MarchProblem, PlaneCurve, N_DERIV};

/// A tiny deterministic generator (xorshift64*), uniform in `[-1, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (v >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn vec(&mut self) -> DVec3 {
        DVec3::new(self.next(), self.next(), self.next())
    }

    fn rotation(&mut self) -> DQuat {
        loop {
            let q = DQuat::from_xyzw(self.next(), self.next(), self.next(), self.next());
            let l = q.length();
            if l > 0.1 && l < 1.0 {
                return q.normalize();
            }
        }
    }
}

fn params(tol: f64) -> Params {
    Params::default().with_tolerance(tol)
}

fn run(p: &SpaceMarchProblem, tol: f64) -> SpaceSolution<SpaceMarchCurve> {
    march(p, &params(tol)).expect("march succeeds")
}

fn curvature(vs: &[DVec3]) -> [DVec3; N_DERIV] {
    let mut c = [DVec3::ZERO; N_DERIV];
    c[..vs.len()].copy_from_slice(vs);
    c
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// `C = M.T - beta (k1 k2' - k2 k1')` and `H = beta (|k'|^2/2 - k.k'') + F.T` for DES, written
/// out here independently of the library, with a size scale of their terms.
fn des_invariants(beta: f64, f: DVec3, st: &SpaceState) -> ([f64; 2], [f64; 2]) {
    let [k, d, dd] = [st.natural[0], st.natural[1], st.natural[2]];
    let w = k[0] * d[1] - k[1] * d[0];
    let mt = st.moment.dot(st.tangent);
    let c = mt - beta * w;
    let h = beta * (0.5 * dot(d, d) - dot(k, dd)) + f.dot(st.tangent);
    let c_scale = mt.abs() + beta * norm(k) * norm(d);
    let h_scale = beta * (0.5 * dot(d, d) + norm(k) * norm(dd)) + f.length();
    ([c, h], [c_scale, h_scale])
}

/// R6: natural curvature linear in s is an equilibrium with F = 0, M = 0 under the torque
/// mu = -beta (a d - b c).
#[test]
fn r6_linear_natural_curvature() {
    let (a, b, c, d) = (0.5, 1.5, -0.3, 0.8);
    let beta = 1.0;
    let mu = -beta * (a * d - b * c);
    assert!((mu + 0.85f64).abs() < 1e-15);
    let p = SpaceMarchProblem {
        length: 2.0,
        stiffness: beta,
        energy: Energy::DES,
        point: DVec3::ZERO,
        tangent: DVec3::X,
        frame: Some(DVec3::Y),
        curvature: curvature(&[DVec3::new(0.0, a, c), DVec3::new(0.0, b, d)]),
        force: DVec3::ZERO,
        moment: DVec3::ZERO,
        torque: Some(mu),
    };
    // An independent reference: classical RK4 on the frame equations with k(s) prescribed.
    let reference = {
        let steps = 4000;
        let hh = 2.0 / steps as f64;
        type Y = [DVec3; 4];
        let f = |s: f64, y: &Y| -> Y {
            let (k1, k2) = (a + b * s, c + d * s);
            [y[1], k1 * y[2] + k2 * y[3], -k1 * y[1], -k2 * y[1]]
        };
        let add = |y: &Y, k: &Y, h: f64| -> Y { [0, 1, 2, 3].map(|i| y[i] + h * k[i]) };
        let mut y: Y = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        for i in 0..steps {
            let s = i as f64 * hh;
            let q1 = f(s, &y);
            let q2 = f(s + hh / 2.0, &add(&y, &q1, hh / 2.0));
            let q3 = f(s + hh / 2.0, &add(&y, &q2, hh / 2.0));
            let q4 = f(s + hh, &add(&y, &q3, hh));
            y = [0, 1, 2, 3].map(|j| y[j] + hh / 6.0 * (q1[j] + 2.0 * q2[j] + 2.0 * q3[j] + q4[j]));
        }
        y[0]
    };
    for tol in [1e-10, 1e-13] {
        let sol = run(&p, tol);
        let end = sol.curve.eval(2.0);
        let ref_err = (end.point - reference).length();
        eprintln!("R6 tol {tol:e}: difference from an RK4 reference (4000 steps) {ref_err:.2e}");
        assert!(ref_err < 10.0 * tol.max(1e-12), "RK4 reference {reference}");
        let want = DVec3::new(0.28111919, 0.80339854, 0.21063946);
        let err = (end.point - want).abs().max_element();
        eprintln!(
            "R6 tol {tol:e}: {} steps, end point {:.14?}, |error| {err:.2e} (reference has 8 \
             digits), estimate {:.2e}, energy {:.15}",
            sol.report.iterations,
            end.point.to_array(),
            sol.report.error_estimate,
            sol.energy
        );
        assert!(err < 1e-8, "end point {}", end.point);
        assert!((sol.torque - mu).abs() < 1e-14, "torque {}", sol.torque);
        // Energy beta/2 * |k'|^2 * L.
        let e = 0.5 * beta * (b * b + d * d) * 2.0;
        assert!(
            (sol.energy - e).abs() < 1e-9 * e,
            "energy {} vs {e}",
            sol.energy
        );
        for st in sol.curve.samples(41) {
            let s = st.s;
            let k = st.natural;
            let lin = (k[0][0] - (a + b * s))
                .abs()
                .max((k[0][1] - (c + d * s)).abs())
                .max((k[1][0] - b).abs())
                .max((k[1][1] - d).abs())
                .max(k[2][0].abs())
                .max(k[2][1].abs());
            assert!(lin < 1e-12, "k not linear at s = {s}: {k:?}");
            assert!(st.moment.length() < 1e-15);
            let (ch, _) = des_invariants(beta, DVec3::ZERO, &st);
            assert!((ch[0] - mu).abs() < 1e-12, "C = {} at s = {s}", ch[0]);
            let [c_lib, _] = invariants(Energy::DES, beta, DVec3::ZERO, &st);
            assert!((c_lib - ch[0]).abs() < 1e-14);
        }
    }
}

/// R5: a helix is a DES equilibrium under the axial force F = w (mu + beta tau (kappa^2 -
/// tau^2)) with M(0) from the constitutive law; its energy is beta/2 kappa^2 tau^2 L.
#[test]
fn r5_helix() {
    let (kappa, tau, l, beta, mu) = (2.0f64, 0.7f64, 3.0, 1.0, 0.0);
    let w = kappa.hypot(tau);
    let (r, h) = (kappa / (w * w), tau / (w * w));
    let helix = |s: f64| DVec3::new(r * (w * s).cos(), r * (w * s).sin(), h * w * s);
    // Frenet frame at s = 0: T = (0, kappa, tau)/w, N = -x, B = T x N = (0, -tau, kappa)/w.
    let t = DVec3::new(0.0, kappa / w, tau / w);
    let nn = -DVec3::X;
    let bb = t.cross(nn);
    // Natural frame M1 = N(0), M2 = B(0); k = kappa (cos tau s, sin tau s).
    let kj = |j: usize| {
        let a = j as f64 * std::f64::consts::FRAC_PI_2;
        kappa * tau.powi(j as i32) * DVec3::new(a.cos(), a.sin(), 0.0)
    };
    let cv: Vec<DVec3> = (0..2).map(|j| kj(j).x * nn + kj(j).y * bb).collect();
    // docs/mathematics.md §4: M = beta [kappa^2 tau T + (2 kappa' tau + kappa tau') N - (kappa'' -
    // kappa tau^2) B] + mu T, here kappa' = tau' = 0.
    let m0 = beta * (kappa * kappa * tau * t + kappa * tau * tau * bb) + mu * t;
    let f = w * (mu + beta * tau * (kappa * kappa - tau * tau));
    assert!(
        (f - 5.206289658672479f64).abs() < 1e-14,
        "R5 axial force {f} (docs/mathematics.md §9)"
    );
    let mut p = SpaceMarchProblem {
        length: l,
        stiffness: beta,
        energy: Energy::DES,
        point: helix(0.0),
        tangent: t,
        frame: Some(nn),
        curvature: curvature(&cv),
        force: f * DVec3::Z,
        moment: m0,
        torque: Some(mu),
    };
    let sol = run(&p, 1e-13);
    let mut worst: f64 = 0.0;
    for st in sol.curve.samples(61) {
        worst = worst.max((st.point - helix(st.s)).length());
        let a = tau * st.s;
        let k = kappa * DVec3::new(a.cos(), a.sin(), 0.0);
        let kerr = (st.natural[0][0] - k.x)
            .abs()
            .max((st.natural[0][1] - k.y).abs());
        assert!(
            kerr < 1e-9,
            "natural curvature at s = {}: {:?}",
            st.s,
            st.natural[0]
        );
        assert!((st.curvature() - kappa).abs() < 1e-9);
        let tors = st.torsion(1e-6).unwrap();
        assert!((tors - tau).abs() < 1e-9, "torsion {tors}");
    }
    let e = 0.5 * beta * kappa * kappa * tau * tau * l;
    eprintln!(
        "R5 helix: {} steps, max position error {worst:.2e}, estimate {:.2e}, energy {:.15} \
         (want {e}), torque {:.2e}, F = {f:.15}",
        sol.report.iterations, sol.report.error_estimate, sol.energy, sol.torque
    );
    assert!(worst < 1e-9, "position error {worst:e}");
    assert!((e - 2.94).abs() < 1e-12);
    assert!((sol.energy - e).abs() < 1e-9, "energy {}", sol.energy);
    assert!(sol.torque.abs() < 1e-12);

    // The force sign matters: the opposite force does not keep the helix.
    p.force = -p.force;
    let wrong = run(&p, 1e-13);
    let dev = (wrong.curve.eval(l).point - helix(l)).length();
    assert!(
        dev > 1e-2,
        "the reversed force also gives the helix ({dev:e})"
    );
}

/// Plane data in the xy-plane: k2 = 0, F in the plane, M along z.
fn plane_pair(energy: Energy, l: f64) -> (MarchProblem, SpaceMarchProblem) {
    let n = energy.order();
    let (angle, point) = (0.4, [0.2, -0.1]);
    let derivs = [1.1, -0.8, 2.0, 0.5, -1.5, 0.7, 0.3, -0.2];
    let mut c = [0.0; N_DERIV];
    c[..2 * n].copy_from_slice(&derivs[..2 * n]);
    let (force, moment, beta) = ([1.3, -0.6], 0.7, 0.8);
    let plane = MarchProblem {
        length: l,
        stiffness: beta,
        energy,
        point,
        angle,
        curvature: c,
        force,
        moment,
    };
    let t = DVec3::new(angle.cos(), angle.sin(), 0.0);
    let m1 = DVec3::Z.cross(t);
    let space = SpaceMarchProblem {
        length: l,
        stiffness: beta,
        energy,
        point: DVec3::new(point[0], point[1], 0.0),
        tangent: t,
        frame: Some(m1),
        curvature: c.map(|v| v * m1),
        force: DVec3::new(force[0], force[1], 0.0),
        moment: moment * DVec3::Z,
        torque: None,
    };
    (plane, space)
}

/// A plane problem posed in 3D reproduces the plane marcher.
#[test]
fn plane_reduction() {
    for energy in [
        Energy::Order(0),
        Energy::Order(1),
        Energy::Order(2),
        Energy::DesAlt,
    ] {
        let n = energy.order();
        let (pp, sp) = plane_pair(energy, 1.3);
        let plane = lath::plane::march::march(&pp, &params(1e-13)).expect("plane march");
        let space = run(&sp, 1e-13);
        let mut worst: f64 = 0.0;
        for i in 0..=40 {
            let s = 1.3 * i as f64 / 40.0;
            let a = plane.curve.eval(s);
            let b = space.curve.eval(s);
            let pe = (b.point - DVec3::new(a.point[0], a.point[1], 0.0)).length();
            let t = a.tangent();
            let te = (b.tangent - DVec3::new(t[0], t[1], 0.0)).length();
            let me = (b.moment - a.moment * DVec3::Z).length() / (1.0 + a.moment.abs());
            let mut ke: f64 = 0.0;
            for j in 0..=2 * n {
                ke = ke
                    .max((b.natural[j][0] - a.curvature[j]).abs() / (1.0 + a.curvature[j].abs()))
                    .max(b.natural[j][1].abs());
            }
            assert!((b.frame[1] - DVec3::Z).length() < 1e-14, "M2 leaves z");
            worst = worst.max(pe).max(te).max(me).max(ke);
        }
        let de = (space.energy - plane.energy).abs() / plane.energy;
        eprintln!(
            "{energy:?} plane in 3D: {} vs {} steps, max difference {worst:.2e}, energy {de:.1e}",
            space.report.iterations, plane.report.iterations
        );
        assert!(
            worst < 1e-10,
            "{energy:?}: differs from the plane march by {worst:e}"
        );
        assert!(
            de < 1e-10,
            "{energy:?}: energy {} vs {}",
            space.energy,
            plane.energy
        );
        assert!(space.torque.abs() < 1e-15);
    }
}

/// Random spatial start data for `energy`.
///
/// DES-alt's cubic term (`k'' = 2 |k|^2 k + ...`) blows up in finite arc length from large
/// curvature (like `y'' = 2 y^3`, `y = 1/(s0 - s)`), so its curvature is drawn smaller.
fn random_problem(rng: &mut Rng, energy: Energy, l: f64) -> SpaceMarchProblem {
    let n = energy.order();
    let amp = if energy == Energy::DesAlt { 0.5 } else { 1.5 };
    let t = rng.vec().normalize();
    let mut c = [DVec3::ZERO; N_DERIV];
    for (j, cj) in c.iter_mut().enumerate().take(2 * n) {
        let v = rng.vec() * (amp / (j + 1) as f64);
        *cj = v - t * v.dot(t);
    }
    SpaceMarchProblem {
        length: l,
        stiffness: 0.5 + rng.next().abs(),
        energy,
        point: rng.vec(),
        tangent: t * (1.0 + rng.next().abs()),
        frame: Some(rng.vec()),
        curvature: c,
        force: rng.vec() * 2.0,
        moment: rng.vec(),
        torque: None,
    }
}

fn rotate(q: DQuat, p: &SpaceMarchProblem) -> SpaceMarchProblem {
    SpaceMarchProblem {
        point: q * p.point,
        tangent: q * p.tangent,
        frame: p.frame.map(|f| q * f),
        curvature: p.curvature.map(|c| q * c),
        force: q * p.force,
        moment: q * p.moment,
        ..*p
    }
}

/// Rotated data give the rotated curve, for plane and spatial data.
#[test]
fn rotation_invariance() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    for energy in [
        Energy::Order(0),
        Energy::Order(1),
        Energy::Order(2),
        Energy::DesAlt,
    ] {
        let (_, plane) = plane_pair(energy, 1.3);
        let spatial = random_problem(&mut rng, energy, 1.5);
        for p in [plane, spatial] {
            let q = rng.rotation();
            let a = run(&p, 1e-13);
            let b = run(&rotate(q, &p), 1e-13);
            let rot = DMat3::from_quat(q);
            let mut worst: f64 = 0.0;
            for i in 0..=30 {
                let s = p.length * i as f64 / 30.0;
                let (x, y) = (a.curve.eval(s), b.curve.eval(s));
                let d = (rot * x.point - y.point)
                    .length()
                    .max((rot * x.tangent - y.tangent).length())
                    .max((rot * x.frame[0] - y.frame[0]).length())
                    .max((rot * x.frame[1] - y.frame[1]).length())
                    .max((rot * x.moment - y.moment).length() / (1.0 + x.moment.length()));
                let mut dk: f64 = 0.0;
                for j in 0..=2 * energy.order() {
                    let (u, v) = (x.natural[j], y.natural[j]);
                    dk = dk.max(norm([u[0] - v[0], u[1] - v[1]]) / (1.0 + norm(u)));
                }
                worst = worst.max(d).max(dk);
            }
            let de = (a.energy - b.energy).abs() / a.energy;
            eprintln!(
                "{energy:?} rotated: {} / {} steps, max difference {worst:.2e}, energy {de:.1e}",
                a.report.iterations, b.report.iterations
            );
            assert!(
                worst < 1e-10,
                "{energy:?}: rotated curve differs by {worst:e}"
            );
            assert!(de < 1e-10);
            assert!((a.torque - b.torque).abs() < 1e-12 * (1.0 + a.torque.abs()));
        }
    }
}

/// C and H are constant along random marched curves (the DES forms written out in this file,
/// the others from `lath::space::invariants`), and the torque of the result is C.
#[test]
fn conserved_quantities() {
    let mut rng = Rng(0x0bad_cafe_f00d_0042);
    for energy in [
        Energy::Order(0),
        Energy::Order(1),
        Energy::Order(2),
        Energy::Order(3),
        Energy::DesAlt,
    ] {
        let n = energy.order();
        let mut worst = [0.0f64; 2];
        for _ in 0..6 {
            let l = 1.0 + rng.next().abs();
            let p = random_problem(&mut rng, energy, l);
            let sol = run(&p, 1e-12);
            let beta = p.stiffness;
            let states = sol.curve.samples(51);
            let first = invariants(energy, beta, p.force, &states[0]);
            assert!(
                (first[0] - sol.torque).abs() < 1e-12 * (1.0 + sol.torque.abs()),
                "torque {} vs C {}",
                sol.torque,
                first[0]
            );
            for st in &states {
                let v = invariants(energy, beta, p.force, st);
                // Size of the terms: beta sum |k^(j)| |k^(2n-j)| (+ |k|^4), |M|, |F|.
                let k = &st.natural;
                let mut terms: f64 = (0..=2 * n).map(|j| norm(k[j]) * norm(k[2 * n - j])).sum();
                terms += norm(k[0]).powi(4);
                let scale = beta * terms + st.moment.length() + p.force.length();
                for q in 0..2 {
                    worst[q] = worst[q].max((v[q] - first[q]).abs() / scale);
                }
                if energy == Energy::DES {
                    let (d0, _) = des_invariants(beta, p.force, &states[0]);
                    let (d, sc) = des_invariants(beta, p.force, st);
                    assert!(
                        (d[0] - v[0]).abs() < 1e-13 * scale && (d[1] - v[1]).abs() < 1e-13 * scale
                    );
                    for q in 0..2 {
                        let rel = (d[q] - d0[q]).abs() / sc[q].max(1e-300);
                        assert!(
                            rel < 1e-9,
                            "DES invariant {q} drifts by {rel:e} at s = {}",
                            st.s
                        );
                    }
                }
            }
        }
        eprintln!(
            "{energy:?}: max relative drift of C {:.1e}, of H {:.1e}",
            worst[0], worst[1]
        );
        assert!(
            worst[0] < 1e-9 && worst[1] < 1e-9,
            "{energy:?}: drift {worst:?}"
        );
    }
}

/// The integrated frame stays orthonormal to about 1e-12 without re-orthonormalisation, and the
/// tangent is the derivative of the position with unit length.
#[test]
fn frame_stays_orthonormal() {
    let mut rng = Rng(0x1234_5678_9abc_def0);
    // DES-alt blows up in finite arc length from large curvature: a shorter, gentler curve.
    for (energy, l, boost) in [
        (Energy::Order(0), 4.0, 3.0),
        (Energy::DES, 4.0, 3.0),
        (Energy::Order(2), 4.0, 3.0),
        (Energy::DesAlt, 2.0, 1.0),
    ] {
        let mut p = random_problem(&mut rng, energy, l);
        p.curvature[0] *= boost;
        let loose = run(&p, 1e-10);
        let sol = run(&p, 1e-13);
        let drift = sol.curve.frame_drift();
        let mut raw_worst: f64 = 0.0;
        for i in 0..=80 {
            let s = p.length * i as f64 / 80.0;
            let [t, m1, m2] = sol.curve.raw_frame(s);
            let d = (t.length() - 1.0)
                .abs()
                .max((m1.length() - 1.0).abs())
                .max((m2.length() - 1.0).abs())
                .max(t.dot(m1).abs())
                .max(t.dot(m2).abs())
                .max(m1.dot(m2).abs())
                .max((t.cross(m1) - m2).length());
            raw_worst = raw_worst.max(d);
            let st = sol.curve.eval(s);
            let [a, b] = st.frame;
            let out = (st.tangent.length() - 1.0)
                .abs()
                .max(a.dot(st.tangent).abs())
                .max(b.dot(st.tangent).abs())
                .max(a.dot(b).abs())
                .max((st.tangent.cross(a) - b).length());
            assert!(out < 1e-14, "output frame not orthonormal: {out:e}");
            // r' = T: a fourth-order central difference of the position.
            if s > 0.01 && s < p.length - 0.01 {
                let hh = 1e-3;
                let r = |u: f64| sol.curve.eval(u).point;
                let dr = (r(s - 2.0 * hh) - 8.0 * r(s - hh) + 8.0 * r(s + hh) - r(s + 2.0 * hh))
                    / (12.0 * hh);
                assert!((dr - st.tangent).length() < 1e-8, "r' != T at s = {s}");
            }
        }
        eprintln!(
            "{energy:?} over L = {l}: tol 1e-13: {} steps, frame drift {drift:.1e} (stored), \
             {raw_worst:.1e} (dense), estimate {:.1e}; tol 1e-10: {} steps, drift {:.1e}",
            sol.report.iterations,
            sol.report.error_estimate,
            loose.report.iterations,
            loose.curve.frame_drift()
        );
        assert!(
            drift < 1e-12 && raw_worst < 1e-12,
            "drift {drift:e}, {raw_worst:e}"
        );
        // At the default tolerance the drift is at the level of the local error times steps.
        assert!(loose.curve.frame_drift() < 1e-8);
        for s in [&sol, &loose] {
            assert!(s.report.error_estimate >= s.curve.frame_drift());
            assert_eq!(s.report.residual, s.curve.frame_drift());
        }
    }
}

fn input_key(r: Result<SpaceSolution<SpaceMarchCurve>, Error>) -> String {
    match r {
        Err(Error::Input { key, .. }) => key,
        Err(e) => panic!("expected an input error, got {e}"),
        Ok(_) => panic!("expected an input error, got a curve"),
    }
}

/// Bad input is refused with the key at fault.
#[test]
fn bad_input() {
    let good = SpaceMarchProblem {
        curvature: curvature(&[DVec3::new(0.0, 1.0, 0.5), DVec3::new(0.0, -0.3, 0.2)]),
        ..SpaceMarchProblem::default()
    };
    assert!(march(&good, &Params::default()).is_ok());
    let key = |p: SpaceMarchProblem| input_key(march(&p, &Params::default()));

    assert_eq!(
        key(SpaceMarchProblem {
            tangent: DVec3::ZERO,
            ..good
        }),
        "start.tangent"
    );
    let mut p = good;
    p.curvature[0] = DVec3::new(1e-6, 1.0, 0.5);
    assert_eq!(key(p), "start.curvature");
    // Within 1e-9 of the size is accepted.
    p.curvature[0] = DVec3::new(1e-10, 1.0, 0.5);
    assert!(march(&p, &Params::default()).is_ok());
    let mut p = good;
    p.curvature[1] = DVec3::new(0.1, 0.0, 0.2);
    assert_eq!(key(p), "start.curvature_rate");
    let mut p = SpaceMarchProblem {
        energy: Energy::Order(2),
        ..good
    };
    p.curvature[2] = DVec3::new(0.3, 0.0, 1.0);
    assert_eq!(key(p), "start.curvature_derivatives[1]");
    // Ignored entries beyond 2n are not checked.
    let mut p = good;
    p.curvature[4] = DVec3::new(5.0, 0.0, 0.0);
    assert!(march(&p, &Params::default()).is_ok());
    assert_eq!(
        key(SpaceMarchProblem {
            frame: Some(DVec3::X * 2.0),
            ..good
        }),
        "start.frame"
    );

    // Torque: C = M.T - beta (k1 k2' - k2 k1') here (frame M1 = y by the default choice or not:
    // C does not depend on the frame).
    let k = [1.0, 0.5];
    let d = [-0.3, 0.2];
    let moment = DVec3::new(0.7, 0.1, -0.2);
    let beta = 1.5;
    let c = moment.x - beta * (k[0] * d[1] - k[1] * d[0]);
    let p = SpaceMarchProblem {
        stiffness: beta,
        moment,
        torque: Some(c),
        ..good
    };
    for frame in [None, Some(DVec3::Y), Some(DVec3::new(0.3, 1.0, 2.0))] {
        let q = SpaceMarchProblem { frame, ..p };
        assert!(march(&q, &Params::default()).is_ok(), "frame {frame:?}");
    }
    assert_eq!(
        key(SpaceMarchProblem {
            torque: Some(c + 1e-6),
            ..p
        }),
        "load.torque"
    );
    assert!(march(
        &SpaceMarchProblem {
            torque: Some(c * (1.0 + 1e-12)),
            ..p
        },
        &Params::default()
    )
    .is_ok());
    // Order 2: C = M.T + beta (k1 k2''' - k1' k2'' + k1'' k2' - k1''' k2).
    let mut rng = Rng(99);
    let mut q = random_problem(&mut rng, Energy::Order(2), 1.0);
    q.frame = None;
    let sol = run(&q, 1e-10);
    let c2 = sol.torque;
    let st = sol.curve.eval(0.0);
    let k = st.natural;
    let w = k[0][0] * k[3][1] - k[1][0] * k[2][1] + k[2][0] * k[1][1] - k[3][0] * k[0][1];
    let by_hand = st.moment.dot(st.tangent) + q.stiffness * w;
    assert!(
        (by_hand - c2).abs() < 1e-13 * (1.0 + c2.abs()),
        "{by_hand} vs {c2}"
    );
    assert!(march(
        &SpaceMarchProblem {
            torque: Some(c2),
            ..q
        },
        &Params::default()
    )
    .is_ok());
    assert_eq!(
        key(SpaceMarchProblem {
            torque: Some(c2 + 1e-6),
            ..q
        }),
        "load.torque"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            torque: Some(f64::NAN),
            ..q
        }),
        "load.torque"
    );

    // NaN and nonsense.
    let nan = f64::NAN;
    assert_eq!(
        key(SpaceMarchProblem {
            length: nan,
            ..good
        }),
        "length"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            stiffness: -1.0,
            ..good
        }),
        "stiffness"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            energy: Energy::Order(9),
            ..good
        }),
        "order"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            point: DVec3::new(0.0, nan, 0.0),
            ..good
        }),
        "start.point.y"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            tangent: DVec3::new(nan, 1.0, 0.0),
            ..good
        }),
        "start.tangent.x"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            frame: Some(DVec3::splat(nan)),
            ..good
        }),
        "start.frame.x"
    );
    let mut p = good;
    p.curvature[1].z = nan;
    assert_eq!(key(p), "start.curvature_rate.z");
    assert_eq!(
        key(SpaceMarchProblem {
            force: DVec3::new(0.0, 0.0, nan),
            ..good
        }),
        "load.force.z"
    );
    assert_eq!(
        key(SpaceMarchProblem {
            moment: DVec3::new(nan, 0.0, 0.0),
            ..good
        }),
        "load.moment.x"
    );
    assert_eq!(input_key(march(&good, &params(0.0))), "tolerance");
}

/// `eval` clamps `s`, starts at the start data and fills entries beyond 2n with 0.
#[test]
fn eval_clamps_and_starts_right() {
    let mut rng = Rng(7);
    let p = random_problem(&mut rng, Energy::DES, 1.7);
    let sol = run(&p, 1e-10);
    let st = sol.curve.eval(-1.0);
    assert_eq!(st.s, 0.0);
    assert_eq!(sol.curve.eval(f64::NAN).s, 0.0);
    assert_eq!(sol.curve.eval(9.0).s, 1.7);
    assert!((st.point - p.point).length() < 1e-15);
    assert!((st.tangent - p.tangent.normalize()).length() < 1e-15);
    assert!((st.moment - p.moment).length() < 1e-15);
    assert!((st.curvature_vector() - p.curvature[0]).length() < 1e-14);
    assert!((st.curvature_rate_vector() - p.curvature[1]).length() < 1e-14);
    assert!(st.natural[3..].iter().all(|k| *k == [0.0, 0.0]));
    assert_eq!(sol.report.nodes, sol.report.iterations);
    assert_eq!(sol.curve.stored_states(), sol.report.iterations + 1);
    assert!(sol.report.converged && sol.report.notes.is_empty());
    let q = SpaceMarchProblem { frame: None, ..p };
    let s2 = run(&q, 1e-10);
    assert_eq!(s2.report.notes.len(), 1, "the default frame is noted");
    // The frame gauge changes k's components, not the curve.
    let d = (s2.curve.eval(1.7).point - sol.curve.eval(1.7).point).length();
    assert!(d < 1e-10, "frame gauge moves the curve by {d:e}");
}
