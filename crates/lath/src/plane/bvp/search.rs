//! Finding an equilibrium without an initial guess: the force-free companion, continuation,
//! restarts along buckling modes, and the choice among candidates.

use super::arclength::arclength;
use super::max_abs;
use super::newton::{newton, newton_with};
use super::system::{Cond, Kind, Layout, System};
use super::variation::{is_variational, potential, second_variation, series};
use crate::numerics::continuation::{self, Steps};
use crate::numerics::counter::Counter;
use crate::numerics::grid::{self, Grid};
use crate::Energy;
use std::rc::Rc;

/// The force-free companion problem: forces zero, the end position released, and the rotation
/// fixed by the chord direction where nothing else fixes it.
pub(super) fn relaxed_conditions(target: &[Cond]) -> Vec<Cond> {
    let start_placed = target.iter().any(|c| !c.at_end && c.kind == Kind::X);
    let mut out: Vec<Cond> = target
        .iter()
        .map(|c| match c.kind {
            Kind::X if c.at_end && start_placed => Cond {
                kind: Kind::Fx,
                value: 0.0,
                ..*c
            },
            Kind::Y if c.at_end && start_placed => Cond {
                kind: Kind::Fy,
                value: 0.0,
                ..*c
            },
            Kind::Fx | Kind::Fy => Cond { value: 0.0, ..*c },
            _ => *c,
        })
        .collect();
    if !out.iter().any(|c| c.kind == Kind::Deriv(0)) {
        let chord = |k: Kind, at_end: bool| {
            target
                .iter()
                .find(|c| c.kind == k && c.at_end == at_end)
                .map(|c| c.value)
        };
        let phi = match (
            chord(Kind::X, false),
            chord(Kind::Y, false),
            chord(Kind::X, true),
            chord(Kind::Y, true),
        ) {
            (Some(x0), Some(y0), Some(x1), Some(y1))
                if start_placed && (x1 - x0).hypot(y1 - y0) > 0.0 =>
            {
                (y1 - y0).atan2(x1 - x0)
            }
            _ => 0.0,
        };
        // With no force the moment is constant: the end's moment condition (or else its last
        // rotational one) repeats the start's; the chord direction replaces it.
        let rotational = |c: &Cond| matches!(c.kind, Kind::Moment | Kind::Deriv(_));
        let q = out
            .iter()
            .position(|c| c.at_end && c.kind == Kind::Moment)
            .or_else(|| out.iter().rposition(|c| c.at_end && rotational(c)))
            .or_else(|| out.iter().rposition(rotational));
        if let Some(q) = q {
            out[q] = Cond {
                at_end: false,
                kind: Kind::Deriv(0),
                value: phi,
            };
        }
    }
    out
}

/// A converged candidate on the working grid.
pub(super) struct Candidate {
    pub(super) z: Vec<f64>,
    pub(super) potential: f64,
    pub(super) stable: Option<bool>,
}

/// Interpolates a state from one grid to another: the nodal values of `u`, then the constants.
pub(super) fn regrid(from: &Grid, to: &Grid, z: &[f64]) -> Vec<f64> {
    let mut out = grid::regrid(from, to, &z[..from.n]);
    out.extend_from_slice(&z[from.n..]);
    out
}

/// Truncation error estimate: the last Chebyshev coefficients of the angle and the position.
pub(super) fn tail_estimate(grid: &Grid, z: &[f64]) -> f64 {
    let ser = series(grid, z);
    let n = grid.n;
    let lam = &ser[0];
    let t_lam = grid::tail(lam, n.saturating_sub(4));
    let nodes = grid.values(lam);
    let cs: Vec<f64> = nodes.iter().map(|l| l.cos()).collect();
    let sn: Vec<f64> = nodes.iter().map(|l| l.sin()).collect();
    let tc = grid.coeffs(&cs);
    let ts = grid.coeffs(&sn);
    let t_pos = grid::tail(&tc, n - 3).max(grid::tail(&ts, n - 3));
    t_lam.max(t_pos / n as f64)
}

/// The whole search on one grid: the force-free companion, a direct Newton solve, continuation,
/// the stability check and restarts along the unstable or softest modes; the stable curve of
/// least potential energy, with notes on how it was found.
pub(super) fn attempt(
    grid: &Rc<Grid>,
    energy: Energy,
    target: &[Cond],
    max_it: usize,
    max_nodes: usize,
    count: &mut Counter,
) -> Option<(Rc<Grid>, Vec<f64>, Vec<String>)> {
    let n0 = grid.n;
    let m = grid.m;
    let order = energy.order();
    let lay = Layout { n: n0, m };
    let sys = System {
        grid,
        energy,
        conds: target.to_vec(),
    };
    let mut notes = Vec::new();

    // 1. the force-free companion (linear for order n; DES-alt starts from DES)
    let relaxed = relaxed_conditions(target);
    let zero = vec![0.0; lay.len()];
    let z_relaxed = {
        let rsys = |e| System {
            grid,
            energy: e,
            conds: relaxed.clone(),
        };
        let first = if energy == Energy::DesAlt {
            Energy::DES
        } else {
            energy
        };
        let mut z = count.take(newton(&rsys(first), zero.clone(), max_it));
        if first != energy {
            z = z.and_then(|z| count.take(newton(&rsys(energy), z, max_it)));
        }
        z.unwrap_or(zero)
    };

    // 2. direct, then continuation in the condition values
    let q0 = sys.quantities(&z_relaxed);
    let mut candidates: Vec<Vec<f64>> = Vec::new();
    // A jump to a large force can land on a far branch: follow the path as well.
    let far = target
        .iter()
        .zip(&q0)
        .any(|(c, q)| matches!(c.kind, Kind::Fx | Kind::Fy) && (c.value - q).abs() > 1e3)
        || pulled_taut(target, &q0);
    if let Some(z) = count.take(newton(&sys, z_relaxed.clone(), max_it)) {
        candidates.push(z);
    }
    if candidates.is_empty() || far {
        if let Some((g, z)) =
            continuation(&sys, &q0, z_relaxed.clone(), 0.0, max_it, max_nodes, count)
        {
            notes.push("found by continuation from the force-free curve".into());
            if g.n != grid.n && candidates.is_empty() {
                return Some((g, z, notes));
            }
            // keep the path's curve first: it is compared by potential below
            candidates.insert(0, regrid(&g, grid, &z));
        }
    }

    if candidates.is_empty() {
        if let Some(z) = arclength(&sys, &q0, z_relaxed.clone(), max_it, count) {
            notes.push("found by arclength continuation from the force-free curve".into());
            candidates.push(z);
        }
    }

    // 3. stability; restarts along unstable or soft modes of the second variation
    let variational = is_variational(target, order);
    let stable = |z: &[f64], modes: bool| second_variation(&sys, z, modes);
    // (base, its homotopy parameter, modes)
    let mut seeds: Vec<(Vec<f64>, f64, Vec<Vec<f64>>)> = Vec::new();
    let mut first_stable = None;
    match candidates.first() {
        Some(z) if variational => {
            let sv = stable(z, false);
            first_stable = sv.as_ref().map(|s| s.0);
            if let Some((false, modes)) = sv {
                seeds.push((z.clone(), 1.0, modes));
            }
        }
        Some(_) => {}
        // nothing converged: restart along the softest modes (for a non-variational mix they
        // are only directions to search in)
        None => {
            if let Some((_, modes)) = stable(&z_relaxed, true) {
                seeds.push((z_relaxed.clone(), 0.0, modes));
            }
        }
    }
    for (base, t_base, modes) in &seeds {
        candidates.extend(restarts(
            &sys, base, *t_base, modes, &q0, max_it, max_nodes, count,
        ));
    }
    if candidates.is_empty() {
        // last: Newton from the force-free curve with the natural monotonicity test
        let z = count.take(newton_with(&sys, z_relaxed, max_it, true))?;
        notes.push("found by Newton with the natural monotonicity test".into());
        candidates.push(z);
    }
    let (best, stable) = choose(&sys, candidates, first_stable, variational);
    if variational && !stable {
        notes.push(
            "the equilibrium found is not a minimum of the energy (its second variation is \
             indefinite)"
                .into(),
        );
    }
    Some((grid.clone(), best, notes))
}

/// Restarts from `base` (an unstable equilibrium at `t = 1`, or the force-free curve at `t = 0`)
/// along each mode, both ways: from the force-free curve a small buckle placed where the end
/// point's path passes it, then continuation; from an equilibrium a ladder of amplitudes.
#[allow(clippy::too_many_arguments)]
fn restarts(
    sys: &System,
    base: &[f64],
    t_base: f64,
    modes: &[Vec<f64>],
    q0: &[f64],
    max_it: usize,
    max_nodes: usize,
    count: &mut Counter,
) -> Vec<Vec<f64>> {
    let lay = sys.layout();
    let end_pos = position_rows(sys);
    let base_lam = sys.state(base).d[0].clone();
    let mut found = Vec::new();
    for mode in modes {
        let mut dz = vec![0.0; lay.len()];
        dz[..lay.n + lay.m].copy_from_slice(mode);
        let scale = max_abs(&sys.state(&dz).d[0]).max(1e-300);
        for v in &mut dz {
            *v /= scale;
        }
        for sgn in [1.0, -1.0] {
            let along = |a: f64| -> Vec<f64> {
                base.iter().zip(&dz).map(|(b, d)| b + sgn * a * d).collect()
            };
            let z = match (end_pos, t_base == 0.0) {
                (Some((ix, iy)), true) => {
                    let zs = along(0.1);
                    let qs = sys.quantities(&zs);
                    let (px, py) = (sys.conds[ix].value - q0[ix], sys.conds[iy].value - q0[iy]);
                    let t_s = (((qs[ix] - q0[ix]) * px + (qs[iy] - q0[iy]) * py)
                        / (px * px + py * py).max(1e-300))
                    .clamp(1e-6, 1.0);
                    let mut conds = sys.conds.clone();
                    homotopy(&mut conds, q0, t_s);
                    let s = System {
                        grid: sys.grid,
                        energy: sys.energy,
                        conds,
                    };
                    count
                        .take(newton(&s, zs, max_it))
                        .and_then(|z| continuation(sys, q0, z, t_s, max_it, max_nodes, count))
                        .map(|(g, z)| regrid(&g, sys.grid, &z))
                }
                _ => [0.05, 0.2, 0.5, 1.0, 1.5].iter().find_map(|&a| {
                    count.take(newton(sys, along(a), max_it)).filter(|z| {
                        let d = &sys.state(z).d[0];
                        d.iter().zip(&base_lam).any(|(a, b)| (a - b).abs() > 1e-6)
                    })
                }),
            };
            found.extend(z);
        }
    }
    found
}

/// The candidate to keep: the stable one (if any is) of least potential energy; with whether it
/// is stable. `first_stable` is the already known stability of the first candidate.
fn choose(
    sys: &System,
    mut candidates: Vec<Vec<f64>>,
    first_stable: Option<bool>,
    variational: bool,
) -> (Vec<f64>, bool) {
    if candidates.len() == 1 {
        return (candidates.swap_remove(0), first_stable != Some(false));
    }
    let mut ranked: Vec<Candidate> = candidates
        .into_iter()
        .enumerate()
        .map(|(i, z)| Candidate {
            potential: potential(sys, &z),
            stable: if i == 0 && first_stable.is_some() {
                first_stable
            } else if variational {
                second_variation(sys, &z, false).map(|s| s.0)
            } else {
                None
            },
            z,
        })
        .collect();
    let any_stable = ranked.iter().any(|c| c.stable == Some(true));
    ranked.retain(|c| !any_stable || c.stable == Some(true));
    ranked.sort_by(|a, b| a.potential.total_cmp(&b.potential));
    (ranked.swap_remove(0).z, any_stable)
}

/// Sets the condition values along the path from `q0` (`t = 0`) to the targets (`t = 1`):
/// linear in `t`, except
/// - large force changes, which grow geometrically, `((1 + |d|)^t - 1) / |d|`, so that the
///   continuation steps are relative steps in the tension;
/// - an end point pulled towards the taut limit (the chord approaching the length), whose gap
///   `1 - |chord|` shrinks geometrically while the chord direction turns linearly: the tension
///   grows like a power of the inverse gap.
pub(super) fn homotopy(conds: &mut [Cond], q0: &[f64], t: f64) {
    let find = |kind: Kind, at_end: bool| {
        conds
            .iter()
            .position(|c| c.kind == kind && c.at_end == at_end)
    };
    let pull = match (
        find(Kind::X, false),
        find(Kind::Y, false),
        find(Kind::X, true),
        find(Kind::Y, true),
    ) {
        (Some(sx), Some(sy), Some(ex), Some(ey)) => {
            let (x0, y0) = (conds[sx].value, conds[sy].value);
            let c0 = (q0[ex] - x0, q0[ey] - y0);
            let c1 = (conds[ex].value - x0, conds[ey].value - y0);
            let (g0, g1) = (1.0 - c0.0.hypot(c0.1), 1.0 - c1.0.hypot(c1.1));
            (g1 < g0 && g1 > 0.0).then(|| {
                let g = g0.powf(1.0 - t) * g1.powf(t);
                let (a0, a1) = (c0.1.atan2(c0.0), c1.1.atan2(c1.0));
                let mut da = a1 - a0;
                da -= std::f64::consts::TAU * (da / std::f64::consts::TAU).round();
                let a = a0 + t * da;
                (ex, ey, x0 + (1.0 - g) * a.cos(), y0 + (1.0 - g) * a.sin())
            })
        }
        _ => None,
    };
    for (c, q) in conds.iter_mut().zip(q0) {
        let d = c.value - q;
        let w = match c.kind {
            Kind::Fx | Kind::Fy if d.abs() > 1.0 => ((1.0 + d.abs()).powf(t) - 1.0) / d.abs(),
            _ => t,
        };
        c.value = q + w * d;
    }
    if let Some((ex, ey, x, y)) = pull {
        conds[ex].value = x;
        conds[ey].value = y;
    }
}

/// Whether the end point is pulled to within a tenth of the force-free curve's gap to the taut
/// limit (`1 - |chord|`): the tension then grows steeply along the path.
pub(super) fn pulled_taut(target: &[Cond], q0: &[f64]) -> bool {
    let find = |kind: Kind, at_end: bool| {
        target
            .iter()
            .position(|c| c.kind == kind && c.at_end == at_end)
    };
    let (Some(sx), Some(sy), Some(ex), Some(ey)) = (
        find(Kind::X, false),
        find(Kind::Y, false),
        find(Kind::X, true),
        find(Kind::Y, true),
    ) else {
        return false;
    };
    let (x0, y0) = (target[sx].value, target[sy].value);
    let g0 = 1.0 - (q0[ex] - x0).hypot(q0[ey] - y0);
    let g1 = 1.0 - (target[ex].value - x0).hypot(target[ey].value - y0);
    g1 < 0.1 * g0
}

/// The rows of the end position conditions when the start is placed too.
pub(super) fn position_rows(sys: &System) -> Option<(usize, usize)> {
    let start_placed = sys.conds.iter().any(|c| !c.at_end && c.kind == Kind::X);
    let ix = sys
        .conds
        .iter()
        .position(|c| c.at_end && c.kind == Kind::X)?;
    let iy = sys
        .conds
        .iter()
        .position(|c| c.at_end && c.kind == Kind::Y)?;
    start_placed.then_some((ix, iy))
}

/// The steps of the condition path: from `1/4` (or what is left, at least `1e-3`) growing by
/// half up to `1/8`, halving down to `1/4096`, at most 24 failures (the path passes boundary
/// layers under tension, where steps must be short).
const PATH_STEPS: Steps = Steps {
    max_failures: 24,
    ..Steps::new(0.25, 1.5, 0.125, 1.0 / 4096.0)
};

/// Natural-parameter continuation of `sys` from `t0` (where `z` meets the conditions at
/// [`homotopy`] parameter `t0`) to `t = 1`, with secant prediction and step halving. The grid
/// grows (up to `max_nodes`) where the path develops features it cannot resolve (boundary
/// layers under tension); the grid reached is returned with the curve.
pub(super) fn continuation(
    sys: &System,
    q0: &[f64],
    mut z: Vec<f64>,
    t0: f64,
    max_it: usize,
    max_nodes: usize,
    count: &mut Counter,
) -> Option<(Rc<Grid>, Vec<f64>)> {
    let mut grid = Grid::get(sys.grid.n, sys.grid.m);
    let mut prev: Option<(Vec<f64>, f64)> = None;
    let rule = Steps {
        start: (0.25f64).min(1.0 - t0).max(1e-3),
        ..PATH_STEPS
    };
    continuation::run(&rule, t0, |t, t1| {
        let mut conds = sys.conds.clone();
        homotopy(&mut conds, q0, t1);
        let s = System {
            grid: &grid,
            energy: sys.energy,
            conds: conds.clone(),
        };
        let guess = continuation::secant(&z, prev.as_ref().map(|(zp, h)| (&zp[..], *h)), t1 - t);
        let found = count.take(newton(&s, guess, max_it.min(25)));
        drop(s);
        let Some(mut zn) = found else {
            return false;
        };
        // keep the path resolved
        while tail_estimate(&grid, &zn) > 1e-9 && grid.n < max_nodes {
            let finer = Grid::get(((grid.n * 3).div_ceil(2)).min(max_nodes), grid.m);
            let s2 = System {
                grid: &finer,
                energy: sys.energy,
                conds: conds.clone(),
            };
            let zc = regrid(&grid, &finer, &zn);
            // the refined curve must be the coarse one, resolved: not a jump to another branch
            let close = |zf: &Vec<f64>| {
                let (a, b) = (s2.state(zf), s2.state(&zc));
                max_abs(
                    &a.d[0]
                        .iter()
                        .zip(&b.d[0])
                        .map(|(x, y)| x - y)
                        .collect::<Vec<_>>(),
                ) < 1e-2
            };
            let Some(zf) = count
                .take(newton(&s2, zc.clone(), max_it.min(25)))
                .filter(close)
            else {
                return false;
            };
            z = regrid(&grid, &finer, &z);
            prev = prev.take().map(|(zp, h)| (regrid(&grid, &finer, &zp), h));
            zn = zf;
            grid = finer;
        }
        prev = Some((std::mem::replace(&mut z, zn), t1 - t));
        true
    })
    .ok()?;
    Some((grid, z))
}
