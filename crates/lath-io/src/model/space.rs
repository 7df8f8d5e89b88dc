//! A spatial result as data ([`SpaceOutput`]).

use lath::space::{SpaceCurve, SpaceState};
use serde::{Deserialize, Serialize};

use super::{nan_if_null, Header, Method};

/// Where the torsion of a sample is undefined: `kappa` below this fraction of the largest
/// `kappa` of the samples.
pub const TORSION_CUTOFF: f64 = 1e-8;

/// A computed spatial curve as data, sampled uniformly in arc length (both ends included), or
/// at the adaptive arc lengths of a chord tolerance ([`crate::Sampling`]).
///
/// Serialised to JSON with exactly these keys, in this order (the contract for other tools).
/// Vectors are `[x, y, z]`. `torsion` is `null` where it is undefined (`kappa` below
/// [`TORSION_CUTOFF`] times the largest `kappa` of the samples); other non-finite numbers
/// (which a successful march does not have) are written as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceOutput {
    /// Arc length `L`.
    pub length: f64,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The energy measure (`lath::Energy::name`).
    pub energy_kind: String,
    /// How the curve was computed.
    pub method: Method,
    /// Whether the computation met its conditions.
    pub converged: bool,
    /// Newton iterations or integration steps.
    pub iterations: usize,
    /// Largest residual (for a march: the drift of the integrated frame from orthonormality).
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
    /// The constant internal force `[Fx, Fy, Fz]`.
    pub force: [f64; 3],
    /// The torque `mu` about the tangent carried by the natural frame.
    #[serde(deserialize_with = "nan_if_null")]
    pub torque: f64,
    /// The internal moment at the start, `M(0)`.
    pub moment0: [f64; 3],
    /// Arc length of each sample.
    pub s: Vec<f64>,
    /// Position of each sample.
    pub point: Vec<[f64; 3]>,
    /// Unit tangent `T` of each sample.
    pub tangent: Vec<[f64; 3]>,
    /// Curvature `kappa = |K|` (never negative) of each sample.
    pub curvature: Vec<f64>,
    /// Curvature vector `K = T'` of each sample.
    pub curvature_vector: Vec<[f64; 3]>,
    /// Curvature rate `kappa'` of each sample (0 where `kappa = 0`).
    pub curvature_rate: Vec<f64>,
    /// Torsion `tau` of each sample, `null` where it is undefined.
    pub torsion: Vec<Option<f64>>,
    /// `kappa tau` of each sample, defined everywhere (0 where `kappa = 0`).
    pub curvature_torsion: Vec<f64>,
    /// Internal moment `M(s)` of each sample.
    pub moment: Vec<[f64; 3]>,
    /// Finite element results only (absent otherwise): the worst stretch
    /// `| |r'(u)|/L - 1 |` of the discrete curve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_stretch_error: Option<f64>,
    /// Splines through pins only: the arc length at each pin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin_s: Option<Vec<f64>>,
    /// Splines through pins only: the constant force `[Fx, Fy, Fz]` of each span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_forces: Option<Vec<[f64; 3]>>,
}

impl SpaceOutput {
    /// `curve` with the rest of its solution, `header`, sampled at the arc lengths `s`.
    pub(crate) fn at<C: SpaceCurve>(header: &Header<'_>, curve: &C, s: &[f64]) -> Self {
        let states: Vec<SpaceState> = s.iter().map(|&s| curve.eval(s)).collect();
        let r = header.report;
        let kmax = states.iter().map(|st| st.curvature()).fold(0.0, f64::max);
        let cutoff = TORSION_CUTOFF * kmax;
        SpaceOutput {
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
            force: header.force.to_array(),
            torque: header.torque,
            moment0: header.moment0.to_array(),
            s: states.iter().map(|st| st.s).collect(),
            point: states.iter().map(|st| st.point.to_array()).collect(),
            tangent: states.iter().map(|st| st.tangent.to_array()).collect(),
            curvature: states.iter().map(|st| st.curvature()).collect(),
            curvature_vector: states
                .iter()
                .map(|st| st.curvature_vector().to_array())
                .collect(),
            curvature_rate: states.iter().map(|st| st.curvature_rate()).collect(),
            torsion: states.iter().map(|st| st.torsion(cutoff)).collect(),
            curvature_torsion: states.iter().map(|st| st.curvature_torsion()).collect(),
            moment: states.iter().map(|st| st.moment.to_array()).collect(),
            max_stretch_error: header.max_stretch_error,
            pin_s: header.pin_s.map(<[f64]>::to_vec),
            span_forces: header
                .span_forces
                .map(|f| f.iter().map(|f| f.to_array()).collect()),
        }
    }

    /// Pretty-printed JSON with a final newline ([`super::Output::to_json`]).
    pub fn to_json(&self) -> String {
        super::pretty(self)
    }

    /// Whether every number in the result is finite (an undefined torsion does not count).
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.length,
            self.stiffness,
            self.energy,
            self.torque,
            self.max_stretch_error.unwrap_or(0.0),
        ];
        let vectors = [&self.force, &self.moment0]
            .into_iter()
            .chain(&self.point)
            .chain(&self.tangent)
            .chain(&self.curvature_vector)
            .chain(&self.moment)
            .flatten();
        let series = [
            &self.s,
            &self.curvature,
            &self.curvature_rate,
            &self.curvature_torsion,
        ];
        scalars.iter().chain(vectors).all(|v| v.is_finite())
            && series.iter().all(|v| v.iter().all(|x| x.is_finite()))
            && self.torsion.iter().flatten().all(|x| x.is_finite())
    }

    /// CSV: the header `s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,
    /// mx,my,mz`, then one row per sample, with an empty field where the torsion is
    /// undefined. Numbers as in [`super::PlaneOutput::to_csv`].
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "s,x,y,z,tx,ty,tz,curvature,curvature_rate,torsion,curvature_torsion,mx,my,mz\n",
        );
        let num = |v: f64| format!("{v:?}");
        for i in 0..self.s.len() {
            let mut row = vec![num(self.s[i])];
            row.extend(self.point[i].map(num));
            row.extend(self.tangent[i].map(num));
            row.push(num(self.curvature[i]));
            row.push(num(self.curvature_rate[i]));
            row.push(self.torsion[i].map(num).unwrap_or_default());
            row.push(num(self.curvature_torsion[i]));
            row.extend(self.moment[i].map(num));
            out.push_str(&row.join(","));
            out.push('\n');
        }
        out
    }
}
