//! A plane result as data ([`PlaneOutput`]).

use lath::{PlaneCurve, PlaneState};
use serde::{Deserialize, Serialize};

use super::{nan_if_null, pin_rows, Header, Method};
use crate::format::cad::to_obj;

/// A computed plane curve as data, sampled at the arc lengths `s` (uniform, adaptive, or
/// with a spline's pins merged in).
///
/// Serialised to JSON with exactly these keys, which other tools rely on. Non-finite numbers
/// (which a converged solution does not have) are written as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneOutput {
    /// Arc length `L`.
    pub length: f64,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The energy measure (`lath::Energy::name`: `des`, `elastica`, `des-alt`, `order-n`).
    pub energy_kind: String,
    /// How the curve was computed.
    pub method: Method,
    /// Whether the solver met its conditions.
    pub converged: bool,
    /// Newton iterations or integration steps.
    pub iterations: usize,
    /// Largest residual of the discrete equations.
    #[serde(deserialize_with = "nan_if_null")]
    pub residual: f64,
    /// Estimated position error relative to the length.
    #[serde(deserialize_with = "nan_if_null")]
    pub error_estimate: f64,
    /// Collocation nodes or integration steps.
    pub nodes: usize,
    /// Choices the solver made (gauge fixing) or how it found the solution.
    pub notes: Vec<String>,
    /// The strain energy.
    #[serde(deserialize_with = "nan_if_null")]
    pub energy: f64,
    /// The constant internal force `[Fx, Fy]`.
    pub force: [f64; 2],
    /// The internal moment at the start, `M(0)`.
    #[serde(deserialize_with = "nan_if_null")]
    pub moment0: f64,
    /// Arc length of each sample.
    pub s: Vec<f64>,
    /// Position `[x, y]` of each sample.
    pub point: Vec<[f64; 2]>,
    /// Unit tangent `[tx, ty]` of each sample.
    pub tangent: Vec<[f64; 2]>,
    /// Tangent angle (radians, continuous) of each sample.
    pub angle: Vec<f64>,
    /// Signed curvature `kappa` of each sample.
    pub curvature: Vec<f64>,
    /// Curvature rate `kappa'` of each sample.
    pub curvature_rate: Vec<f64>,
    /// Internal moment `M(s)` of each sample.
    pub moment: Vec<f64>,
    /// Splines through pins only: the arc length at each pin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_s: Option<Vec<f64>>,
    /// Splines through pins only: the constant force `[Fx, Fy]` of each span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_forces: Option<Vec<[f64; 2]>>,
}

impl PlaneOutput {
    /// `curve` with the rest of its solution, `header`, sampled at the arc lengths `s` (the
    /// pins, if any, already among them).
    pub(crate) fn at<C: PlaneCurve>(header: &Header<'_>, curve: &C, s: &[f64]) -> Self {
        let states: Vec<PlaneState> = s.iter().map(|&s| curve.eval(s)).collect();
        let r = header.report;
        PlaneOutput {
            length: curve.length(),
            stiffness: header.stiffness,
            energy_kind: header.energy_kind.name(),
            method: header.method,
            converged: r.converged,
            iterations: r.iterations,
            residual: r.residual,
            error_estimate: r.error_estimate,
            nodes: r.nodes,
            notes: r.notes.clone(),
            energy: header.energy,
            force: [header.force.x, header.force.y],
            moment0: header.moment0.z,
            s: states.iter().map(|st| st.s).collect(),
            point: states.iter().map(|st| st.point).collect(),
            tangent: states.iter().map(|st| st.tangent()).collect(),
            angle: states.iter().map(|st| st.angle).collect(),
            curvature: states.iter().map(|st| st.curvature[0]).collect(),
            curvature_rate: states.iter().map(|st| st.curvature[1]).collect(),
            moment: states.iter().map(|st| st.moment).collect(),
            pin_s: header.pin_s.map(<[f64]>::to_vec),
            span_forces: header
                .span_forces
                .map(|f| f.iter().map(|f| [f.x, f.y]).collect()),
        }
    }

    /// Pretty-printed JSON with a final newline ([`super::Output::to_json`]).
    pub fn to_json(&self) -> String {
        super::pretty(self)
    }

    /// Whether every number in the result is finite.
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.length,
            self.stiffness,
            self.energy,
            self.force[0],
            self.force[1],
            self.moment0,
        ];
        let vectors = self.point.iter().chain(&self.tangent).flatten();
        let series = [
            &self.s,
            &self.angle,
            &self.curvature,
            &self.curvature_rate,
            &self.moment,
        ];
        scalars.iter().chain(vectors).all(|v| v.is_finite())
            && series.iter().all(|v| v.iter().all(|x| x.is_finite()))
    }

    /// CSV: the header `s,x,y,angle,curvature,curvature_rate,moment`, then one row per sample;
    /// a spline's has a last column `pin`, the pin's index at its rows and empty elsewhere
    /// ([`pin_rows`]). Numbers are written in the shortest form that reads back to the same
    /// `f64` (Rust's `{:?}`: `0.1`, `1.0`, `1e-7`).
    pub fn to_csv(&self) -> String {
        let pins = self.pin_s.is_some().then(|| pin_rows(self));
        let mut out = String::from("s,x,y,angle,curvature,curvature_rate,moment");
        if pins.is_some() {
            out.push_str(",pin");
        }
        out.push('\n');
        for i in 0..self.s.len() {
            let row = [
                self.s[i],
                self.point[i][0],
                self.point[i][1],
                self.angle[i],
                self.curvature[i],
                self.curvature_rate[i],
                self.moment[i],
            ];
            let row: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            out.push_str(&row.join(","));
            if let Some(pins) = &pins {
                out.push(',');
                if let Some(j) = pins[i] {
                    out.push_str(&j.to_string());
                }
            }
            out.push('\n');
        }
        out
    }

    /// Wavefront OBJ of the samples ([`to_obj`], `z = 0`); a spline's says in a comment after
    /// the first line which vertices (1-based) are its pins, in pin order.
    pub fn to_obj(&self) -> String {
        let points: Vec<[f64; 3]> = self.point.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let obj = to_obj(&self.energy_kind, self.length, &points);
        let Some(pin_s) = &self.pin_s else {
            return obj;
        };
        let mut vertex = vec![None; pin_s.len()];
        for (i, j) in pin_rows(self).into_iter().enumerate() {
            if let Some(j) = j {
                vertex[j].get_or_insert(i + 1);
            }
        }
        let list: Vec<String> = vertex
            .iter()
            .map(|v| v.map_or("?".into(), |v: usize| v.to_string()))
            .collect();
        let (head, rest) = obj.split_once('\n').unwrap_or((&obj, ""));
        format!(
            "{head}\n# pins at vertices (pin 0, 1, ...): {}\n{rest}",
            list.join(" ")
        )
    }
}
