//! Problem files and output formats for [lath]: one way in, one way out.
//!
//! - [`mod@input`]: any problem file (plane or spatial; boundary value problem, march or
//!   spline through pins; TOML or JSON) read into an [`Input`] (a [`lath::Problem`], its
//!   [`lath::Params`] and the output `samples`) by [`read`] or [`parse`] (the kind decided by
//!   the file), [`read_as`] or [`parse_as`] (a [`Kind`] asked for); every input error names
//!   its dotted key.
//! - [`model`]: a [`lath::Solution`] as data ([`Output`]: [`PlaneOutput`] or
//!   [`SpaceOutput`]), sampled uniformly or to a chord tolerance ([`Sampling`]), a plane
//!   spline's samples through its pins; its JSON is the contract for other tools, and reads
//!   back ([`Output::from_json`]).
//! - [`mod@format`]: the one [`render`] of a solution as an [`Export`] says: JSON, CSV, SVG
//!   ([`format::svg`]), Wavefront OBJ and AutoCAD R12 DXF ([`format::cad`]).
//! - [`plot`] (feature `plot`, on by default): figures (panels of curves and profiles, with axes and legends) as SVG or
//!   PNG, and the figure of `lath plot` from an [`Output`] ([`plot::figure`]).
//! - [`figures`] (feature `plot`): the paper's Figs. 1 and 3-8 recomputed with the library's solvers, each a
//!   data struct with its caption and a [`plot::Figure`] (`lath figures`; [`figures::build`],
//!   [`figures::all`]).
//! - [`mod@write`]: atomic file writes ([`write_atomic`], in parts: [`AtomicFile`]) through
//!   symbolic links, keeping the file's permissions; devices and FIFOs written in place;
//!   [`remove_temporary_files`] for a signal handler.
//!
//! ```
//! let input = lath_io::parse(
//!     "length = 1\n[start]\npoint = [0, 0]\nangle = 0\n[end]\npoint = [0.9, 0]\nangle = 0.3\n",
//!     lath_io::InputFormat::Toml,
//! )
//! .unwrap();
//! let solution = lath::solve(&input.problem, &input.params).unwrap();
//! let export = lath_io::Export::new(lath_io::OutputFormat::Csv);
//! let csv = lath_io::render(&solution, &export, input.samples).unwrap();
//! let csv = String::from_utf8(csv).unwrap();
//! assert!(csv.starts_with("s,x,y,angle,curvature,curvature_rate,moment\n"));
//! assert_eq!(csv.lines().count(), 1 + input.samples);
//! ```
//!
//! The README's example, a file through the door to SVG:
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/buckled.toml");
//! let input = lath_io::read(&path)?;
//! let solution = lath::solve(&input.problem, &input.params)?;
//! let export = lath_io::Export::new(lath_io::OutputFormat::Svg);
//! let svg = lath_io::render(&solution, &export, input.samples)?;
//! assert!(String::from_utf8(svg)?.contains("<svg"));
//! assert_eq!(format!("{:.7}", -solution.force.x), "5407.9201640");
//! assert!(solution.report.converged);
//! # Ok(())
//! # }
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;
#[cfg(feature = "plot")]
pub mod figures;
pub mod format;
pub mod input;
pub mod model;
#[cfg(feature = "plot")]
pub mod plot;
pub mod sampling;
pub mod write;

pub use error::Error;
pub use format::svg::{check_accuracy, FIT_ACCURACY};
pub use format::{render, Export, OutputFormat};
pub use input::{
    nearest_branch, parse, parse_as, read, read_as, read_text, Input, InputFormat, Kind,
    DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_ELEMENTS, MAX_SAMPLES,
};
pub use model::{Method, Output, PlaneOutput, SpaceOutput};
pub use sampling::{check_chord_tolerance, Sampling, MAX_ADAPTIVE_VERTICES};
pub use write::{remove_temporary_files, write_atomic, write_stdout, AtomicFile};

#[cfg(test)]
mod tests;
