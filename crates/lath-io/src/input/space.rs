//! Spatial problems: boundary value problems (`lath::space::bvp`, `lath::space::fem`) and
//! marches (`lath::space::march`).

use lath::space::{DVec3, SpaceEnd, SpaceMarchProblem, SpaceProblem};
use lath::N_DERIV;

use super::dimension::{dimension, space_vector, Dimension};
use super::plane::{
    march_start, solver_integer, solver_method, too_many_derivatives, SolverMethod,
};
use super::schema::{common, finite, vec3, Num, RawEnd, RawProblem};
use super::{SpaceMarchInput, SpaceMethod, SpaceSolveInput, MAX_ELEMENTS};
use crate::Error;

pub(super) fn space_solve_end(raw: &RawEnd, name: &str) -> Result<SpaceEnd, Error> {
    let key = |k: &str| format!("{name}.{k}");
    if raw.angle.is_some() {
        return Err(Error::input(
            key("angle"),
            "`angle` is a plane key: a 3D problem gives `tangent = [tx, ty, tz]`",
        ));
    }
    if raw.frame.is_some() {
        return Err(Error::input(
            key("frame"),
            "a boundary value problem takes no frame (only a march starts from one): remove it",
        ));
    }
    if raw.curvature_derivatives.is_some() {
        return Err(Error::input(
            key("curvature_derivatives"),
            "a spatial boundary value problem takes `curvature` (K) and `curvature_rate` (X) only",
        ));
    }
    let v3 = |k: &str, v: &Option<Vec<f64>>| v.as_deref().map(|v| vec3(&key(k), v)).transpose();
    let num = |k: &str, v: &Option<Num>| v.as_ref().map(|v| space_vector(&key(k), v)).transpose();
    let tangent = match v3("tangent", &raw.tangent)? {
        Some(t) if t == DVec3::ZERO => {
            return Err(Error::input(key("tangent"), "must be nonzero"));
        }
        Some(t) => {
            let n = t / t.length();
            if !n.is_finite() {
                return Err(Error::input(key("tangent"), "cannot be normalised"));
            }
            Some(n)
        }
        None => None,
    };
    Ok(SpaceEnd {
        point: v3("point", &raw.point)?,
        force: v3("force", &raw.force)?,
        tangent,
        moment: num("moment", &raw.moment)?,
        curvature: num("curvature", &raw.curvature)?,
        curvature_rate: num("curvature_rate", &raw.curvature_rate)?,
    })
}

pub(super) fn to_space_solve(raw: RawProblem) -> Result<SpaceSolveInput, Error> {
    if let Some((Dimension::Plane, key)) = dimension(&raw)? {
        return Err(Error::input(
            key,
            "this is a plane problem: a 3D boundary value problem takes 3-vectors",
        ));
    }
    let load = raw.load.as_ref().map(|t| &t.0);
    if let Some(load) = load {
        for (key, given) in [
            ("load.force", load.force.is_some()),
            ("load.moment", load.moment.is_some()),
        ] {
            if given {
                return Err(Error::input(
                    key,
                    "a boundary value problem gives its applied loads as `force` and `moment` \
                     in [start] or [end]; its [load] takes only `torque`",
                ));
            }
        }
    }
    let method = match solver_method(&raw)? {
        Some(SolverMethod::Fem) => SpaceMethod::Fem,
        _ => SpaceMethod::Spectral,
    };
    let solver = raw.solver.as_ref().map(|t| &t.0);
    if method == SpaceMethod::Spectral {
        if let Some(solver) = solver {
            for (key, given) in [
                ("solver.degree", solver.degree.is_some()),
                ("solver.elements", solver.elements.is_some()),
            ] {
                if given {
                    return Err(Error::input(
                        key,
                        "only method = \"fem\" takes this: the spectral solver (the default) \
                         chooses its own discretisation",
                    ));
                }
            }
        }
    }
    let defaults = lath::space::fem::Params::default();
    let degree = solver_integer(
        "solver.degree",
        solver.and_then(|s| s.degree),
        defaults.degree,
        3,
        5,
        "3, 4 or 5",
    )?;
    let elements = solver_integer(
        "solver.elements",
        solver.and_then(|s| s.elements),
        defaults.elements,
        1,
        MAX_ELEMENTS,
        &format!("an integer in 1..={MAX_ELEMENTS}"),
    )?;
    if method == SpaceMethod::Fem && raw.tolerance.is_some() {
        return Err(Error::input(
            "tolerance",
            "the finite element method takes no `tolerance`: its accuracy is set by \
             `solver.degree` and `solver.elements` (compare two element counts), and its Newton \
             iteration always converges to 1e-12 on the row-scaled residual; remove `tolerance`",
        ));
    }
    let c = common(&raw)?;
    let torque = load
        .and_then(|l| l.torque)
        .map(|t| finite("load.torque", t))
        .transpose()?
        .unwrap_or(0.0);
    let start = space_solve_end(
        raw.start
            .as_ref()
            .map(|t| &t.0)
            .unwrap_or(&RawEnd::default()),
        "start",
    )?;
    let end = space_solve_end(
        raw.end.as_ref().map(|t| &t.0).unwrap_or(&RawEnd::default()),
        "end",
    )?;
    Ok(SpaceSolveInput {
        method,
        tolerance: c.tolerance,
        problem: SpaceProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            start,
            end,
            torque,
        },
        samples: c.samples,
        degree,
        elements,
    })
}

pub(super) fn to_space_march(mut raw: RawProblem) -> Result<SpaceMarchInput, Error> {
    let (c, s) = march_start(
        &mut raw,
        Dimension::Plane,
        "this is a plane problem: a 3D march takes 3-vectors",
    )?;
    let n = c.energy.order();
    let point = match &s.point {
        Some(p) => vec3("start.point", p)?,
        None => DVec3::ZERO,
    };
    if s.angle.is_some() {
        return Err(Error::input(
            "start.angle",
            "`angle` is a plane key: a 3D problem gives `tangent = [tx, ty, tz]`",
        ));
    }
    let tangent = match &s.tangent {
        Some(t) => vec3("start.tangent", t)?,
        None => DVec3::X,
    };
    if tangent == DVec3::ZERO {
        return Err(Error::input("start.tangent", "must be nonzero"));
    }
    let tangent = tangent / tangent.length();
    let frame = s
        .frame
        .as_deref()
        .map(|f| vec3("start.frame", f))
        .transpose()?;
    let mut given: Vec<(usize, String, &Num)> = Vec::new();
    if let Some(v) = &s.curvature {
        given.push((0, "start.curvature".into(), v));
    }
    if let Some(v) = &s.curvature_rate {
        given.push((1, "start.curvature_rate".into(), v));
    }
    if let Some(d) = &s.curvature_derivatives {
        if d.len() > N_DERIV - 1 {
            return Err(Error::input(
                "start.curvature_derivatives",
                format!(
                    "at most {} vectors [X, ..., d^{}K/ds^{}] are supported, got {}",
                    N_DERIV - 1,
                    N_DERIV - 1,
                    N_DERIV - 1,
                    d.len()
                ),
            ));
        }
        for (i, v) in d.iter().enumerate() {
            let key = format!("start.curvature_derivatives[{i}]");
            if i == 0 && s.curvature_rate.is_some() {
                return Err(Error::input(
                    key,
                    "clashes with `start.curvature_rate`: both give X = T'' - (T''.T) T",
                ));
            }
            given.push((i + 1, key, v));
        }
    }
    let mut curvature = [DVec3::ZERO; N_DERIV];
    for (j, key, v) in given {
        let v = space_vector(&key, v)?;
        if j + 1 > 2 * n {
            return Err(too_many_derivatives(j, n));
        }
        curvature[j] = v;
    }
    let load = raw.load.map(|t| t.0).unwrap_or_default();
    let force = match &load.force {
        Some(f) => vec3("load.force", f)?,
        None => DVec3::ZERO,
    };
    let moment = match &load.moment {
        Some(m) => space_vector("load.moment", m)?,
        None => DVec3::ZERO,
    };
    let torque = load.torque.map(|t| finite("load.torque", t)).transpose()?;
    Ok(SpaceMarchInput {
        problem: SpaceMarchProblem {
            length: c.length,
            stiffness: c.stiffness,
            energy: c.energy,
            point,
            tangent,
            frame,
            curvature,
            force,
            moment,
            torque,
        },
        samples: c.samples,
        tolerance: c.tolerance,
    })
}
