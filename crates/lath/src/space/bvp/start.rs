//! Exact starting states and continuation: the curve of the plane solver for plane data, or the
//! curve marched from the start data; then homotopies in the torque or in the end data.

use super::conditions::{blend, perpendiculars, Resolved};
use super::newton::Solves;
use super::plane::{plane_problem, Embedding};
use super::quat::{self, Quat};
use super::system::{moment, solve_top, Local, System};
use crate::numerics::continuation::{self, Steps};
use crate::numerics::grid::regrid as regrid_nodal;
use crate::space::{march, DVec3, SpaceCurve, SpaceMarchProblem, SpaceProblem};
use crate::{Error, PlaneCurve, N_DERIV};

/// One sample of a known curve, scaled: `k[j] = k^(j)`, `j < m`, the frame, the point.
pub(super) struct Sample {
    pub k: Vec<[f64; 2]>,
    pub frame: [DVec3; 3],
    pub point: DVec3,
}

/// The state `z` of a known curve sampled at the grid nodes, with the scaled force `f`; the
/// highest derivative from the collocation equation.
pub(super) fn state_from(sys: &System, samples: &[Sample], f: DVec3) -> Vec<f64> {
    let n = sys.nodes();
    let mut z = vec![0.0; sys.len()];
    let mut prev: Option<Quat> = None;
    for (i, s) in samples.iter().enumerate() {
        let q = quat::from_frame(&s.frame, prev.as_ref());
        prev = Some(q);
        let mut k = s.k.clone();
        k.push([0.0, 0.0]);
        let w = solve_top(sys.energy, sys.mu, Local { k, q, f });
        z[sys.w(0, i)] = w[0];
        z[sys.w(1, i)] = w[1];
        for c in 0..4 {
            z[sys.q(i, c)] = q[c];
        }
    }
    for j in 0..sys.m {
        for a in 0..2 {
            z[sys.c(j, a)] = samples[0].k[j][a];
        }
    }
    let o = sys.f();
    z[o..o + 3].copy_from_slice(&f.to_array());
    z[o + 3..o + 6].copy_from_slice(&samples[0].point.to_array());
    let q0: Vec<f64> = (0..4).map(|c| z[sys.q(0, c)]).collect();
    z[o + 6..o + 10].copy_from_slice(&q0);
    let _ = n;
    z
}

/// A known curve sampled at the grid nodes, scaled to `L = 1`.
fn sample(curve: &impl SpaceCurve, sys: &System) -> Vec<Sample> {
    let l = curve.length();
    sys.grid
        .sigma
        .iter()
        .map(|&sigma| {
            let st = curve.eval(sigma * l);
            Sample {
                k: (0..sys.m)
                    .map(|j| {
                        let p = l.powi(j as i32 + 1);
                        [st.natural[j][0] * p, st.natural[j][1] * p]
                    })
                    .collect(),
                frame: [st.tangent, st.frame[0], st.frame[1]],
                point: st.point / l,
            }
        })
        .collect()
}

/// Interpolates a state to another grid.
pub(super) fn regrid(from: &System, to: &System, z: &[f64]) -> Vec<f64> {
    let (n0, n1) = (from.nodes(), to.nodes());
    let mut out = vec![0.0; to.len()];
    // `w_1, w_2` (node by node, one after the other), then the quaternion's components
    out[..2 * n1].copy_from_slice(&regrid_nodal(&from.grid, &to.grid, &z[..2 * n0]));
    let q: Vec<f64> = (0..4)
        .flat_map(|c| (0..n0).map(move |i| z[from.q(i, c)]))
        .collect();
    for (k, x) in regrid_nodal(&from.grid, &to.grid, &q)
        .into_iter()
        .enumerate()
    {
        out[to.q(k % n1, k / n1)] = x;
    }
    let tail = from.len() - from.c(0, 0);
    out[to.c(0, 0)..].copy_from_slice(&z[from.c(0, 0)..from.c(0, 0) + tail]);
    out
}

/// The known curve for plane data: the plane solver's curve at torque 0, embedded.
pub(super) fn plane_start(
    problem: &SpaceProblem,
    sys: &System,
    tolerance: f64,
) -> Option<(Vec<f64>, Embedding)> {
    let (plane, emb) = plane_problem(problem)?;
    let params = crate::plane::bvp::Params::default().with_tolerance(tolerance.max(1e-13));
    let sol = crate::plane::bvp::solve(&plane, &params).ok()?;
    let l = problem.length;
    let n = sys.energy.order();
    let scale = l.powi(2 * n as i32 + 2) / problem.stiffness;
    let f = (emb.u * sol.force[0] + emb.v * sol.force[1]) * scale;
    let samples: Vec<Sample> = sys
        .grid
        .sigma
        .iter()
        .map(|&sigma| {
            let st = sol.curve.eval(sigma * l);
            let t = emb.tangent(st.angle);
            let k = (0..sys.m)
                .map(|j| {
                    let v = if j < N_DERIV { st.curvature[j] } else { 0.0 };
                    [v * l.powi(j as i32 + 1), 0.0]
                })
                .collect();
            Sample {
                k,
                frame: [t, emb.n.cross(t), emb.n],
                point: emb.point(st.point) / l,
            }
        })
        .collect();
    Some((state_from(sys, &samples, f), emb))
}

/// The start data of the march: the start point, the prescribed start tangent (else the chord
/// direction, else the end tangent, else `x`), the prescribed start curvature and curvature
/// rate (else 0; where both vanish, a curvature `1/L` towards the end point, since a straight
/// start is symmetric about its axis), no force, and the moment of `k^(2n)(0) = 0` with the
/// problem's torque.
pub(super) fn march_start(problem: &SpaceProblem, sys: &System) -> Result<Vec<f64>, Error> {
    let (s, e) = (&problem.start, &problem.end);
    let l = problem.length;
    let t0 = s
        .tangent
        .or_else(|| match (s.point, e.point) {
            (Some(a), Some(b)) if a.distance(b) > 0.0 => Some(b - a),
            _ => None,
        })
        .or(e.tangent)
        .unwrap_or(DVec3::X)
        .normalize();
    let p0 = s
        .point
        .or(e.point.map(|p| p - t0 * l))
        .unwrap_or(DVec3::ZERO);
    let m1 = perpendiculars(t0)[0];
    let frame = [t0, m1, t0.cross(m1)];
    let n = sys.energy.order();
    let mut kk = vec![[0.0; 2]; sys.m + 1];
    let mut curvature = [DVec3::ZERO; N_DERIV];
    for (j, v) in [(0, s.curvature), (1, s.curvature_rate)] {
        if let Some(v) = v {
            if j < sys.m {
                let v = v - t0 * v.dot(t0);
                kk[j] = [v.dot(frame[1]), v.dot(frame[2])];
                if j < 2 * n {
                    curvature[j] = v;
                }
            }
        }
    }
    if kk.iter().all(|k| k == &[0.0, 0.0]) {
        // a straight start would be symmetric about its axis (a singular start): bend it
        // towards the end point
        let c = match e.point {
            Some(p1) => p1 - p0,
            None => DVec3::ZERO,
        };
        let c = c - t0 * c.dot(t0);
        let dir = if c.length() > 1e-9 * l {
            c.normalize()
        } else {
            m1
        };
        let kick = dir / l;
        kk[0] = [kick.dot(frame[1]), kick.dot(frame[2])];
        if n > 0 {
            curvature[0] = kick;
        }
    }
    let q = quat::from_frame(&frame, None);
    let mm = moment(
        sys.energy,
        sys.mu,
        &Local {
            k: kk,
            q,
            f: DVec3::ZERO,
        }
        .dual(),
    );
    let mscale = problem.stiffness / l.powi(2 * n as i32 + 1);
    let mp = SpaceMarchProblem {
        length: l,
        stiffness: problem.stiffness,
        energy: problem.energy,
        point: p0,
        tangent: t0,
        frame: Some(m1),
        curvature,
        force: DVec3::ZERO,
        moment: DVec3::new(mm[0].v, mm[1].v, mm[2].v) * mscale,
        torque: None,
    };
    let params = crate::plane::march::Params { tolerance: 1e-13 };
    let sol = march(&mp, &params)?;
    let samples = sample(&sol.curve, sys);
    Ok(state_from(sys, &samples, DVec3::ZERO))
}

/// The steps of [`continuation`]: from 1, doubling, halving down to `1/1024`, at most 400.
const PATH_STEPS: Steps = Steps {
    max_steps: 400,
    tried: true,
    ..Steps::new(1.0, 2.0, 1.0, 1.0 / 1024.0)
};

/// Natural continuation in `t` from `z0` (a solution of `make(0)`) to `make(1)`
/// ([`PATH_STEPS`]), each Newton from the secant prediction of the last two solutions. Where
/// the step falls below its floor (a fold of the path), a jump to the target from the curves
/// passed, latest first. The number of steps taken, or `None`.
pub(super) fn continuation(
    make: &dyn Fn(f64) -> System,
    z0: Vec<f64>,
    max_it: usize,
    solves: &mut Solves<'_>,
) -> Option<(Vec<f64>, usize)> {
    let mut z = z0;
    let mut prev: Option<(f64, Vec<f64>)> = None;
    let mut history: Vec<Vec<f64>> = Vec::new();
    let run = continuation::run(&PATH_STEPS, 0.0, |t, next| {
        let last = prev.as_ref().map(|(tp, zp)| (&zp[..], t - tp));
        let guess = continuation::secant(&z, last, next - t);
        match solves.newton(&make(next), guess, max_it) {
            Some(zn) => {
                history.push(z.clone());
                prev = Some((t, std::mem::replace(&mut z, zn)));
                true
            }
            None => false,
        }
    });
    match run {
        Ok(steps) => Some((z, steps)),
        Err(stalled) if stalled.steps <= PATH_STEPS.max_steps => {
            history.push(z);
            history.iter().rev().find_map(|z| {
                let z = solves.newton(&make(1.0), z.clone(), max_it)?;
                Some((z, stalled.steps + 1))
            })
        }
        Err(_) => None,
    }
}

/// A search on one grid: exact start, then continuation; notes say how.
pub(super) fn search(
    problem: &SpaceProblem,
    resolved: &Resolved,
    base: &System,
    tolerance: f64,
    max_it: usize,
    solves: &mut Solves<'_>,
) -> Option<(Vec<f64>, DVec3, Vec<String>)> {
    let mu = base.mu;
    let target = resolved.conds.clone();
    // 1. plane data: the plane solver's curve, then the torque
    let mut gsys = base.clone();
    gsys.mu = 0.0;
    if let Some((z0, emb)) = plane_start(problem, &gsys, tolerance) {
        // gauge: M2(0) . g = 0 with g = M1(0) = n x T(0) of the plane curve
        let q0: Quat = std::array::from_fn(|c| z0[base.q0() + c]);
        let g0 = quat::frame(&q0)[1];
        let make = |m: f64| System {
            mu: m,
            gauge: g0,
            ..base.clone()
        };
        if let Some(z) = solves.newton(&make(0.0), z0, max_it) {
            let mut notes = vec![format!(
                "started from the plane solver's curve in the plane through {} with normal {}",
                emb.origin, emb.n
            )];
            if mu == 0.0 {
                return Some((z, g0, notes));
            }
            if let Some((z, steps)) = continuation(&|t| make(mu * t), z, max_it, solves) {
                notes.push(format!(
                    "continuation in the torque from 0 in {steps} steps"
                ));
                return Some((z, g0, notes));
            }
        }
    }
    // 2. the curve marched from the start data, then the end data; 3. the finite elements
    march_search(problem, &target, base, max_it, solves)
        .or_else(|| fem_search(problem, base, max_it, solves))
}

/// The curve marched from the start data (no force), continued in the end data.
fn march_search(
    problem: &SpaceProblem,
    target: &[super::conditions::Cond],
    base: &System,
    max_it: usize,
    solves: &mut Solves<'_>,
) -> Option<(Vec<f64>, DVec3, Vec<String>)> {
    let z0 = march_start(problem, base).ok()?;
    let q0: Quat = std::array::from_fn(|c| z0[base.q0() + c]);
    let g0 = quat::frame(&q0)[1];
    let plain = System {
        gauge: g0,
        axis: None,
        ..base.clone()
    };
    let known = plain.measure(&z0);
    let make = |t: f64| System {
        conds: blend(&known, target, t),
        gauge: g0,
        axis: if t >= 1.0 { base.axis } else { None },
        ..base.clone()
    };
    let z = solves.newton(&make(0.0), z0, max_it)?;
    let (z, steps) = continuation(&make, z, max_it, solves)?;
    Some((
        z,
        g0,
        vec![format!(
            "started from the curve marched from the start data (no force), continued in the end \
             data in {steps} steps"
        )],
    ))
}

/// The last resort where no continuation reaches the data (a fold in the torque, as in Fig. 7
/// beyond torque 96): the paper's finite elements (quintic, 24 spans, their own torque
/// continuation) give a curve, possibly on another branch, that the collocation Newton polishes.
/// For data symmetric about an axis the curve is first turned about it into the midpoint gauge.
fn fem_search(
    problem: &SpaceProblem,
    base: &System,
    max_it: usize,
    solves: &mut Solves<'_>,
) -> Option<(Vec<f64>, DVec3, Vec<String>)> {
    let params = crate::space::fem::Params {
        degree: 5,
        elements: 24,
        error_estimate: false,
        ..crate::space::fem::Params::default()
    };
    let sol = crate::space::fem::solve(problem, &params).ok()?;
    let l = problem.length;
    // the rotation about the symmetry axis that puts r(L/2) in the gauge plane (scaled units)
    let turn = base.axis.map(|ax| {
        let [n1, n2] = perpendiculars(ax.axis);
        let mid = sol.curve.eval(0.5 * l).point / l - ax.center;
        let angle = -mid.dot(n2).atan2(mid.dot(n1));
        (
            glam::DQuat::from_axis_angle(ax.axis.normalize(), angle),
            ax.center,
        )
    });
    let (rotate, center) = turn.unwrap_or((glam::DQuat::IDENTITY, DVec3::ZERO));
    let samples: Vec<Sample> = sample(&sol.curve, base)
        .into_iter()
        .map(|s| Sample {
            frame: s.frame.map(|v| rotate * v),
            point: center + rotate * (s.point - center),
            k: s.k,
        })
        .collect();
    let n = base.energy.order();
    let f = rotate * sol.force * (l.powi(2 * n as i32 + 2) / problem.stiffness);
    let g0 = samples[0].frame[1];
    let sys = System {
        gauge: g0,
        ..base.clone()
    };
    let z = solves.newton(&sys, state_from(base, &samples, f), max_it)?;
    Some((
        z,
        g0,
        vec![
            "started from the finite element curve (degree 5, 24 spans): no continuation from \
             the plane or marched curve reached the data"
                .into(),
        ],
    ))
}
