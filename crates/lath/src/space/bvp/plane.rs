//! Spatial problems whose data lie in one plane: the plane problem they contain, solved by the
//! plane spectral solver, gives an exact starting curve (with the torque set to 0; the torque
//! is then reached by continuation).

use super::conditions::perpendiculars;
use crate::space::{DVec3, SpaceEnd, SpaceProblem};
use crate::{End, PlaneProblem, N_DERIV};

/// An orthonormal right-handed basis `u, v, n` of a plane through `origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Embedding {
    pub origin: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    pub n: DVec3,
}

impl Embedding {
    /// A plane point to space.
    pub(super) fn point(&self, p: [f64; 2]) -> DVec3 {
        self.origin + self.u * p[0] + self.v * p[1]
    }
    /// The unit tangent of angle `lambda`.
    pub(super) fn tangent(&self, lambda: f64) -> DVec3 {
        let (s, c) = lambda.sin_cos();
        self.u * c + self.v * s
    }
}

const TOL: f64 = 1e-12;

/// The plane containing every datum of `problem` (points, tangents, curvature vectors and
/// forces in it, moments normal to it), with the plane problem at torque 0; `None` if there is
/// no such plane.
pub(super) fn plane_problem(problem: &SpaceProblem) -> Option<(PlaneProblem, Embedding)> {
    let ends = [&problem.start, &problem.end];
    let mut inplane: Vec<DVec3> = Vec::new();
    if let (Some(a), Some(b)) = (problem.start.point, problem.end.point) {
        inplane.push(b - a);
    }
    let mut normal_vs: Vec<DVec3> = Vec::new();
    for e in ends {
        inplane.extend(
            [e.tangent, e.curvature, e.curvature_rate, e.force]
                .into_iter()
                .flatten(),
        );
        normal_vs.extend(e.moment);
    }
    inplane.retain(|v| v.length() > 0.0);
    normal_vs.retain(|v| v.length() > 0.0);
    let big = inplane
        .iter()
        .copied()
        .max_by(|a, b| a.length().total_cmp(&b.length()))?
        .normalize();
    let n = if let Some(m) = normal_vs.first() {
        m.normalize()
    } else {
        let other = inplane
            .iter()
            .map(|v| big.cross(v.normalize()))
            .max_by(|a, b| a.length().total_cmp(&b.length()))
            .unwrap_or(DVec3::ZERO);
        if other.length() > 1e-9 {
            other.normalize()
        } else {
            perpendiculars(big)[1]
        }
    };
    if inplane.iter().any(|v| v.dot(n).abs() > TOL * v.length())
        || normal_vs
            .iter()
            .any(|v| v.cross(n).length() > TOL * v.length())
    {
        return None;
    }
    let u = (big - n * big.dot(n)).normalize();
    let emb = Embedding {
        origin: problem
            .start
            .point
            .or(problem.end.point)
            .unwrap_or(DVec3::ZERO),
        u,
        v: n.cross(u),
        n,
    };
    let angle = |t: DVec3| t.dot(emb.v).atan2(t.dot(emb.u));
    let to_end = |e: &SpaceEnd, near: Option<f64>| -> End {
        let mut curvature = [None; N_DERIV];
        let a = e.tangent.map(|t| {
            let a = angle(t);
            match near {
                // the angle of the end tangent nearest the start's
                Some(a0) => {
                    a + (2.0 * std::f64::consts::PI)
                        * ((a0 - a) / (2.0 * std::f64::consts::PI)).round()
                }
                None => a,
            }
        });
        let normal = e.tangent.map(|t| n.cross(t.normalize()));
        for (j, v) in [(0, e.curvature), (1, e.curvature_rate)] {
            if let Some(v) = v {
                curvature[j] = Some(normal.map_or(0.0, |nn| v.dot(nn)));
            }
        }
        End {
            point: e
                .point
                .map(|p| [(p - emb.origin).dot(u), (p - emb.origin).dot(emb.v)]),
            force: e.force.map(|f| [f.dot(u), f.dot(emb.v)]),
            angle: a,
            moment: e.moment.map(|m| m.dot(n)),
            curvature,
        }
    };
    let start = to_end(&problem.start, None);
    let end = to_end(&problem.end, start.angle);
    Some((
        PlaneProblem {
            length: problem.length,
            stiffness: problem.stiffness,
            energy: problem.energy,
            start,
            end,
        },
        emb,
    ))
}
