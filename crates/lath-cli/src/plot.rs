//! `lath plot`: the figure of a result, read from its JSON or computed through the door.

use std::process::ExitCode;

use lath_io::plot::PlotOptions;
use lath_io::{InputFormat, Kind, Output};

use crate::{bad, emit, read_error, solve_input, PlotArgs};

/// An image format of `lath plot`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum PlotFormat {
    Svg,
    Png,
}

pub(crate) fn plot(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    let format =
        match args.output.as_deref().filter(|p| p.as_os_str() != "-") {
            None => PlotFormat::Svg,
            Some(out) => {
                let ext = out
                    .extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase);
                match ext.as_deref() {
                    Some("svg") => PlotFormat::Svg,
                    Some("png") => PlotFormat::Png,
                    _ => return Err(bad(
                        out,
                        "cannot tell the image format from the extension: name it *.svg or *.png",
                    )),
                }
            }
        };
    let file = &args.file;
    let input_format = InputFormat::from_path(file).map_err(|e| read_error(file, e))?;
    let text = lath_io::read_text(file).map_err(|e| read_error(file, e))?;
    // A result from a file: its faults are bad input. A computed one: they are failures.
    let from_file = input_format == InputFormat::Json && Output::looks_like_json(&text);
    let output = if from_file {
        let output = Output::from_json(&text).map_err(|e| read_error(file, e))?;
        if !output.is_finite() {
            return Err(bad(
                file,
                "the result has non-finite numbers (null): nothing to plot",
            ));
        }
        output
    } else {
        // from the text already read (standard input cannot be read twice)
        let input =
            lath_io::parse_as(&text, input_format, Kind::Any).map_err(|e| read_error(file, e))?;
        let (input, solution) = solve_input(file, input)?;
        let output = Output::new(&solution, input.samples);
        if !output.is_finite() {
            anyhow::bail!(
                "{}: the result has non-finite numbers; nothing plotted",
                file.display()
            );
        }
        output
    };
    let options = PlotOptions::default().with_comb(args.comb);
    let drawn = lath_io::plot::figure(&output, options).and_then(|f| match format {
        PlotFormat::Svg => f.to_svg().map(String::into_bytes),
        PlotFormat::Png => f.to_png(),
    });
    let bytes = match drawn {
        Ok(bytes) => bytes,
        Err(e) if from_file => return Err(bad(file, e)),
        Err(e) => anyhow::bail!("{}: cannot plot the result: {e}", file.display()),
    };
    emit(args.output.as_deref(), &bytes)?;
    Ok(ExitCode::SUCCESS)
}
