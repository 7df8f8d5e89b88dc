//! Plane problems: boundary value problems (`lath::plane::bvp`) and marches
//! (`lath::plane::march`).

use lath::{End, MarchProblem, PlaneProblem, N_DERIV};

use super::dimension::{clues, dimension, plane_scalar, Clue, Dimension};
use super::schema::{common, finite, vec2, Common, RawEnd, RawProblem, Table};
use super::{nearest_branch, MarchInput, SolveInput};
use crate::Error;

pub(super) fn curvature(raw: &RawEnd, name: &str) -> Result<[Option<f64>; N_DERIV], Error> {
    let mut c = [None; N_DERIV];
    c[0] = plane_scalar(&format!("{name}.curvature"), &raw.curvature)?;
    c[1] = plane_scalar(&format!("{name}.curvature_rate"), &raw.curvature_rate)?;
    if let Some(d) = &raw.curvature_derivatives {
        let key = format!("{name}.curvature_derivatives");
        if d.len() > N_DERIV - 1 {
            return Err(Error::input(
                key,
                format!(
                    "at most {} entries [kappa', ..., d^{}kappa/ds^{}] are supported, got {}",
                    N_DERIV - 1,
                    N_DERIV - 1,
                    N_DERIV - 1,
                    d.len()
                ),
            ));
        }
        for (i, v) in d.iter().enumerate() {
            let key = format!("{key}[{i}]");
            let v = plane_scalar(&key, &Some(v.clone()))?.unwrap_or_default();
            if i == 0 && raw.curvature_rate.is_some() {
                return Err(Error::input(
                    key,
                    format!("clashes with `{name}.curvature_rate`: both give kappa'"),
                ));
            }
            c[i + 1] = Some(v);
        }
    }
    Ok(c)
}

/// The angle an end gives directly, and its tangent vector if it gives one instead.
pub(super) fn angle_or_tangent(
    raw: &RawEnd,
    name: &str,
) -> Result<(Option<f64>, Option<[f64; 2]>), Error> {
    let angle = raw
        .angle
        .map(|a| finite(&format!("{name}.angle"), a))
        .transpose()?;
    let tangent = match &raw.tangent {
        None => None,
        Some(t) => {
            let key = format!("{name}.tangent");
            if angle.is_some() {
                return Err(Error::input(
                    key,
                    format!("give either `{name}.angle` or `{name}.tangent`, not both"),
                ));
            }
            let t = vec2(&key, t)?;
            if t == [0.0, 0.0] {
                return Err(Error::input(key, "must be nonzero"));
            }
            Some(t)
        }
    };
    Ok((angle, tangent))
}

pub(super) fn plane_end(raw: &RawEnd, name: &str) -> Result<(End, Option<[f64; 2]>), Error> {
    let point = raw
        .point
        .as_deref()
        .map(|p| vec2(&format!("{name}.point"), p))
        .transpose()?;
    let force = raw
        .force
        .as_deref()
        .map(|f| vec2(&format!("{name}.force"), f))
        .transpose()?;
    let (angle, tangent) = angle_or_tangent(raw, name)?;
    let moment = plane_scalar(&format!("{name}.moment"), &raw.moment)?;
    let curvature = curvature(raw, name)?;
    Ok((
        End {
            point,
            force,
            angle,
            moment,
            curvature,
        },
        tangent,
    ))
}

pub(super) fn atan2(t: [f64; 2]) -> f64 {
    t[1].atan2(t[0])
}

pub(super) fn to_solve(raw: RawProblem) -> Result<SolveInput, Error> {
    if raw.load.is_some() {
        return Err(Error::input(
            "load",
            "only march problems take [load]: a boundary value problem gives its applied \
             loads as `force` and `moment` in [start] or [end]",
        ));
    }
    // A 3-vector anywhere makes this a 3D problem, whatever else disagrees.
    let three_d = clues(&raw)?
        .into_iter()
        .find(|c| c.strong && c.dim == Dimension::Space);
    if let Some(Clue { key, .. }) = three_d {
        return Err(Error::input(
            key,
            "3D boundary value problems are not supported yet",
        ));
    }
    if let Some((Dimension::Space, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "3D boundary value problems are not supported yet",
        ));
    }
    plane_solver(&raw)?;
    let c = common(&raw)?;
    let (mut start, start_tangent) =
        plane_end(&raw.start.map(|t| t.0).unwrap_or_default(), "start")?;
    let (mut end, end_tangent) = plane_end(&raw.end.map(|t| t.0).unwrap_or_default(), "end")?;
    if let Some(t) = start_tangent {
        start.angle = Some(atan2(t));
    }
    if let Some(t) = end_tangent {
        let a = atan2(t);
        let chord = match (start.point, end.point) {
            (Some(p), Some(q)) if p != q => Some((q[1] - p[1]).atan2(q[0] - p[0])),
            _ => None,
        };
        end.angle = Some(match start.angle.or(chord) {
            Some(reference) => nearest_branch(a, reference),
            None => a,
        });
    }
    Ok(SolveInput {
        problem: PlaneProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            start,
            end,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}

/// The solver method of a boundary value problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SolverMethod {
    /// The spectral collocation solver, `lath::plane::bvp::solve` (the plane; the default).
    Spectral,
    /// The finite element solver, `lath::space::fem::solve` (space).
    Fem,
}

/// `solver.method`, if given.
pub(super) fn solver_method(raw: &RawProblem) -> Result<Option<SolverMethod>, Error> {
    let Some(Table(solver)) = &raw.solver else {
        return Ok(None);
    };
    let Some(name) = &solver.method else {
        return Ok(None);
    };
    match name.trim().to_ascii_lowercase().as_str() {
        "spectral" => Ok(Some(SolverMethod::Spectral)),
        "fem" => Ok(Some(SolverMethod::Fem)),
        _ => Err(Error::input(
            "solver.method",
            format!(
                "unknown method `{name}`: expected \"spectral\" (plane problems, the default) \
                 or \"fem\" (3D problems)"
            ),
        )),
    }
}

/// A plane boundary value problem's `[solver]`: only `method = "spectral"`.
pub(super) fn plane_solver(raw: &RawProblem) -> Result<(), Error> {
    if solver_method(raw)? == Some(SolverMethod::Fem) {
        return Err(Error::input(
            "solver.method",
            "the finite element method is spatial: a plane problem is solved by \"spectral\" \
             (the default), or give 3-vectors (z = 0) to solve it by \"fem\"",
        ));
    }
    if let Some(Table(solver)) = &raw.solver {
        for (key, given) in [
            ("solver.degree", solver.degree.is_some()),
            ("solver.elements", solver.elements.is_some()),
        ] {
            if given {
                return Err(Error::input(
                    key,
                    "only method = \"fem\" (3D problems) takes this: the spectral solver \
                     chooses its own discretisation",
                ));
            }
        }
    }
    Ok(())
}

/// An integer setting of `[solver]` in `lo..=hi`.
pub(super) fn solver_integer(
    key: &str,
    v: Option<f64>,
    default: usize,
    lo: usize,
    hi: usize,
    expected: &str,
) -> Result<usize, Error> {
    let Some(v) = v else {
        return Ok(default);
    };
    if v.is_finite() && v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64 {
        Ok(v as usize)
    } else {
        Err(Error::input(key, format!("must be {expected}, got {v}")))
    }
}

/// A march problem has no `solver` table.
pub(super) fn reject_solver(raw: &RawProblem) -> Result<(), Error> {
    if raw.solver.is_some() {
        return Err(Error::input(
            "solver",
            "a march problem has no solver settings: remove [solver] (or solve the boundary \
             value problem with `lath solve`)",
        ));
    }
    Ok(())
}

/// A march problem has no `end` table.
pub(super) fn reject_end(raw: &RawProblem) -> Result<(), Error> {
    reject_solver(raw)?;
    if raw.end.is_some() {
        return Err(Error::input(
            "end",
            "a march problem takes start data and [load] only: remove [end] (or solve the \
             boundary value problem with `lath solve`)",
        ));
    }
    Ok(())
}

/// A march problem's start gives neither `force` nor `moment`.
pub(super) fn reject_start_loads(s: &RawEnd) -> Result<(), Error> {
    if s.force.is_some() {
        return Err(Error::input(
            "start.force",
            "a march problem takes its force from [load]: use `load.force`",
        ));
    }
    if s.moment.is_some() {
        return Err(Error::input(
            "start.moment",
            "a march problem takes its moment from [load]: use `load.moment`",
        ));
    }
    Ok(())
}

/// Why `curvature[j]` cannot be given to a march of order `n` (`j + 1 > 2 n`).
pub(super) fn too_many_derivatives(j: usize, n: usize) -> Error {
    let key = match j {
        0 => "start.curvature".to_string(),
        1 => "start.curvature_rate".to_string(),
        _ => format!("start.curvature_derivatives[{}]", j - 1),
    };
    let reason = if n == 0 {
        "the elastica's start curvature is load.moment / stiffness: give `load.moment`".to_string()
    } else {
        format!(
            "a march of order {n} starts from kappa .. d^{m}kappa/ds^{m}; the higher \
             derivatives follow from `load.moment` and the equilibrium",
            m = 2 * n - 1
        )
    };
    Error::input(key, reason)
}

/// What a march of either dimension reads first: it refuses `[end]`, `[solver]` and start
/// loads, and a problem of the dimension `other` (saying `why`); the common keys and the start
/// table (taken from `raw`).
pub(super) fn march_start(
    raw: &mut RawProblem,
    other: Dimension,
    why: &str,
) -> Result<(Common, RawEnd), Error> {
    reject_end(raw)?;
    if let Some((dim, key)) = dimension(raw)? {
        if dim == other {
            return Err(Error::input(key, why));
        }
    }
    let c = common(raw)?;
    let s = raw.start.take().map(|t| t.0).unwrap_or_default();
    reject_start_loads(&s)?;
    Ok((c, s))
}

pub(super) fn to_march(mut raw: RawProblem) -> Result<MarchInput, Error> {
    let (c, s) = march_start(
        &mut raw,
        Dimension::Space,
        "this is a 3D problem: read it as one (parse_space_march, parse_any_march)",
    )?;
    let n = c.energy.order();
    let point = match &s.point {
        Some(p) => vec2("start.point", p)?,
        None => [0.0, 0.0],
    };
    let (angle, tangent) = angle_or_tangent(&s, "start")?;
    let angle = angle.or(tangent.map(atan2)).unwrap_or(0.0);
    let given = curvature(&s, "start")?;
    let mut curvature = [0.0; N_DERIV];
    for (j, v) in given.iter().enumerate() {
        let Some(v) = v else { continue };
        if j + 1 > 2 * n {
            return Err(too_many_derivatives(j, n));
        }
        curvature[j] = *v;
    }
    let load = raw.load.map(|t| t.0).unwrap_or_default();
    let force = match &load.force {
        Some(f) => vec2("load.force", f)?,
        None => [0.0, 0.0],
    };
    let moment = plane_scalar("load.moment", &load.moment)?.unwrap_or(0.0);
    Ok(MarchInput {
        problem: MarchProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            point,
            angle,
            curvature,
            force,
            moment,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}
