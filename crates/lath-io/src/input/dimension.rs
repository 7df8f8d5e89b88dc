//! Plane or space: what the keys of a problem say about its dimension.

use lath::space::DVec3;

use super::schema::{finite, vec3, Num, RawEnd, RawProblem, Table};
use crate::Error;

// ---------------------------------------------------------------------------------------------
// Plane or space.

/// Whether a problem is a plane or a spatial one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Dimension {
    /// 2-vectors, an `angle`, scalar `curvature` and `moment`.
    Plane,
    /// 3-vectors, a `frame`, a `torque`.
    Space,
}

impl Dimension {
    fn name(self) -> &'static str {
        match self {
            Dimension::Plane => "plane",
            Dimension::Space => "3D",
        }
    }
}

/// What a key says about the dimension: a vector's length decides it (strong); a plane-only
/// or space-only key (`angle`, a scalar `curvature`, `frame`, `torque`) only leans (weak).
pub(super) struct Clue {
    pub(super) key: String,
    pub(super) dim: Dimension,
    pub(super) strong: bool,
}

/// The dimension of a vector of `len` components at `key`.
pub(super) fn vector_clue(key: String, len: usize) -> Result<Clue, Error> {
    let dim = match len {
        2 => Dimension::Plane,
        3 => Dimension::Space,
        n => {
            return Err(Error::input(
                key,
                format!("expected 2 numbers [x, y] (plane) or 3 numbers [x, y, z] (3D), got {n}"),
            ))
        }
    };
    Ok(Clue {
        key,
        dim,
        strong: true,
    })
}

/// The dimension of a number-or-vector at `key`: a number is the plane's, a 3-vector space's.
pub(super) fn num_clue(key: String, v: &Num) -> Result<Clue, Error> {
    match v {
        Num::Scalar(_) => Ok(Clue {
            key,
            dim: Dimension::Plane,
            strong: false,
        }),
        Num::Vector(v) if v.len() == 3 => Ok(Clue {
            key,
            dim: Dimension::Space,
            strong: true,
        }),
        Num::Vector(v) => Err(Error::input(
            key,
            format!(
                "expected a number (plane) or 3 numbers [x, y, z] (3D), got {} numbers",
                v.len()
            ),
        )),
    }
}

pub(super) fn end_clues(raw: &RawEnd, name: &str, clues: &mut Vec<Clue>) -> Result<(), Error> {
    let key = |k: &str| format!("{name}.{k}");
    if let Some(p) = &raw.point {
        clues.push(vector_clue(key("point"), p.len())?);
    }
    if raw.angle.is_some() {
        clues.push(Clue {
            key: key("angle"),
            dim: Dimension::Plane,
            strong: false,
        });
    }
    if let Some(t) = &raw.tangent {
        clues.push(vector_clue(key("tangent"), t.len())?);
    }
    if raw.frame.is_some() {
        clues.push(Clue {
            key: key("frame"),
            dim: Dimension::Space,
            strong: false,
        });
    }
    if let Some(c) = &raw.curvature {
        clues.push(num_clue(key("curvature"), c)?);
    }
    if let Some(c) = &raw.curvature_rate {
        clues.push(num_clue(key("curvature_rate"), c)?);
    }
    for (i, c) in raw.curvature_derivatives.iter().flatten().enumerate() {
        clues.push(num_clue(format!("{name}.curvature_derivatives[{i}]"), c)?);
    }
    if let Some(f) = &raw.force {
        clues.push(vector_clue(key("force"), f.len())?);
    }
    if let Some(m) = &raw.moment {
        clues.push(num_clue(key("moment"), m)?);
    }
    Ok(())
}

/// Why a key does not fit a problem of dimension `dim`, decided by the key `by`.
pub(super) fn misfit(clue: &Clue, dim: Dimension, by: &str) -> Error {
    let what = format!("this is a {} problem (see `{by}`)", dim.name());
    let field = clue.key.rsplit('.').next().unwrap_or(&clue.key);
    let field = field.split('[').next().unwrap_or(field);
    let reason = match (clue.strong, dim, field) {
        (true, _, _) => format!(
            "mixed dimensions: a {}-vector, but {what}; give every vector 2 components (plane) \
             or 3 (3D)",
            if dim == Dimension::Plane { 3 } else { 2 }
        ),
        (false, Dimension::Space, "angle") => {
            format!("`angle` is a plane key and {what}: give `tangent = [tx, ty, tz]`")
        }
        (false, Dimension::Space, "moment") => {
            format!("a number is a plane moment and {what}: give the vector [mx, my, mz]")
        }
        (false, Dimension::Space, _) => format!(
            "a number is a plane (signed) curvature and {what}: give the vector [x, y, z], \
             perpendicular to the tangent"
        ),
        (false, Dimension::Plane, _) => {
            format!("`{field}` is a 3D key and {what}: remove it, or give 3-vectors")
        }
    };
    Error::input(clue.key.clone(), reason)
}

/// The dimension of a problem and the key that decides it (`None`: nothing says, which is
/// taken as the plane). Vectors decide; keys of one dimension only (`angle`, a scalar
/// `curvature` or `moment`; `frame`, `torque`) decide only where no vector does. A key that
/// disagrees is an error naming it.
pub(super) fn dimension(raw: &RawProblem) -> Result<Option<(Dimension, String)>, Error> {
    let clues = clues(raw)?;
    let decider = clues.iter().find(|c| c.strong).or_else(|| clues.first());
    let Some(decider) = decider else {
        return Ok(None);
    };
    if let Some(bad) = clues.iter().find(|c| c.dim != decider.dim) {
        return Err(misfit(bad, decider.dim, &decider.key));
    }
    Ok(Some((decider.dim, decider.key.clone())))
}

/// What the keys of a problem say about its dimension, in the order of the schema.
pub(super) fn clues(raw: &RawProblem) -> Result<Vec<Clue>, Error> {
    let mut clues = Vec::new();
    for (name, end) in [("start", &raw.start), ("end", &raw.end)] {
        if let Some(Table(end)) = end {
            end_clues(end, name, &mut clues)?;
        }
    }
    if let Some(Table(load)) = &raw.load {
        if let Some(f) = &load.force {
            clues.push(vector_clue("load.force".into(), f.len())?);
        }
        if let Some(m) = &load.moment {
            clues.push(num_clue("load.moment".into(), m)?);
        }
        if load.torque.is_some() {
            clues.push(Clue {
                key: "load.torque".into(),
                dim: Dimension::Space,
                strong: false,
            });
        }
    }
    Ok(clues)
}

/// A scalar of a problem known to be plane (a vector here was caught by [`dimension`]).
pub(super) fn plane_scalar(key: &str, v: &Option<Num>) -> Result<Option<f64>, Error> {
    match v {
        None => Ok(None),
        Some(Num::Scalar(x)) => finite(key, *x).map(Some),
        Some(Num::Vector(_)) => Err(Error::input(key, "a plane problem takes a number here")),
    }
}

/// A vector of a problem known to be spatial.
pub(super) fn space_vector(key: &str, v: &Num) -> Result<DVec3, Error> {
    match v {
        Num::Vector(v) => vec3(key, v),
        Num::Scalar(_) => Err(Error::input(
            key,
            "a 3D problem takes a vector [x, y, z] here",
        )),
    }
}
