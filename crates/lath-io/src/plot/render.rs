//! Drawing a [`Figure`] with plotters: SVG and PNG.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{Color as PlotColor, Figure, Panel};
use super::font::{ensure_font, FAMILY};
use super::ticks::{tick_formatter, Range};
use super::PlotError;

/// Height of the figure's title band, pixels.
const TITLE_HEIGHT: u32 = 34;
/// Height of a caption line, pixels.
const CAPTION_LINE: u32 = 18;
/// Smallest and largest side of a panel, pixels.
const PANEL_MIN: u32 = 120;
const PANEL_MAX: u32 = 4000;
/// Largest figure, pixels (a PNG's RGB buffer is three bytes a pixel).
const MAX_PIXELS: u64 = 40_000_000;

/// Font sizes: figure title, panel title, axis labels, tick labels, caption and legend.
const FIGURE_TITLE_SIZE: f64 = 20.0;
const PANEL_TITLE_SIZE: f64 = 16.0;
const AXIS_LABEL_SIZE: f64 = 14.0;
const TICK_SIZE: f64 = 12.0;
const CAPTION_SIZE: f64 = 13.0;

fn rgb(c: PlotColor) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn stroke(width: f64) -> u32 {
    width.round().max(1.0) as u32
}

fn backend<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

impl Figure {
    /// The figure's size in pixels, after checking that it can be laid out and that all its
    /// data are finite.
    pub fn size(&self) -> Result<(u32, u32), PlotError> {
        if self.columns == 0 {
            return Err(PlotError::Invalid(
                "a figure needs at least 1 column".into(),
            ));
        }
        if self.panels.is_empty() {
            return Err(PlotError::Invalid("a figure needs at least 1 panel".into()));
        }
        let (pw, ph) = self.panel_size;
        if !(PANEL_MIN..=PANEL_MAX).contains(&pw) || !(PANEL_MIN..=PANEL_MAX).contains(&ph) {
            return Err(PlotError::Invalid(format!(
                "panel size {pw} x {ph}: each side must be {PANEL_MIN} to {PANEL_MAX} pixels"
            )));
        }
        for panel in &self.panels {
            panel.check()?;
        }
        let columns = self.columns.min(self.panels.len());
        let rows = self.panels.len().div_ceil(columns);
        let width = u64::from(pw) * columns as u64;
        let height =
            self.header_height() as u64 + u64::from(ph) * rows as u64 + self.footer_height() as u64;
        if width * height > MAX_PIXELS {
            return Err(PlotError::Invalid(format!(
                "a figure of {width} x {height} pixels is too large (at most {MAX_PIXELS} pixels)"
            )));
        }
        Ok((width as u32, height as u32))
    }

    fn header_height(&self) -> u32 {
        if self.title.is_some() {
            TITLE_HEIGHT
        } else {
            4
        }
    }

    fn footer_height(&self) -> u32 {
        if self.caption.is_empty() {
            4
        } else {
            CAPTION_LINE * self.caption.len().min(1000) as u32 + 10
        }
    }

    /// The figure as an SVG document. Text is set in `sans-serif` and laid out with the
    /// metrics of the bundled DejaVu Sans.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let size = self.size()?;
        ensure_font()?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            self.draw_on(&root)?;
            root.present().map_err(backend)?;
        }
        Ok(svg)
    }

    /// The figure as a PNG image (8-bit RGB), its text drawn with the bundled font.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        let (w, h) = self.size()?;
        ensure_font()?;
        let mut pixels = vec![0u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
            self.draw_on(&root)?;
            root.present().map_err(backend)?;
        }
        let mut png_bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut png_bytes, w, h);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder
                .write_header()
                .map_err(|e| PlotError::Encode(e.to_string()))?;
            writer
                .write_image_data(&pixels)
                .map_err(|e| PlotError::Encode(e.to_string()))?;
            writer
                .finish()
                .map_err(|e| PlotError::Encode(e.to_string()))?;
        }
        Ok(png_bytes)
    }

    /// Draws the figure on `root` (of the size [`Figure::size`] returns).
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(backend)?;
        let (width, _) = root.dim_in_pixel();
        if let Some(title) = &self.title {
            let style = TextStyle::from((FAMILY, FIGURE_TITLE_SIZE).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center));
            root.draw_text(title, &style, (width as i32 / 2, TITLE_HEIGHT as i32 / 2))
                .map_err(backend)?;
        }
        let (pw, ph) = self.panel_size;
        let columns = self.columns.min(self.panels.len());
        let top = self.header_height();
        for (i, panel) in self.panels.iter().enumerate() {
            let (row, col) = ((i / columns) as u32, (i % columns) as u32);
            let area = root.clone().shrink((col * pw, top + row * ph), (pw, ph));
            draw_panel(panel, &area)?;
        }
        let rows = self.panels.len().div_ceil(columns) as u32;
        let mut y = top + rows * ph + 4;
        let style = TextStyle::from((FAMILY, CAPTION_SIZE).into_font())
            .pos(Pos::new(HPos::Left, VPos::Top));
        for line in &self.caption {
            root.draw_text(line, &style, (12, y as i32))
                .map_err(backend)?;
            y += CAPTION_LINE;
        }
        Ok(())
    }
}

/// The axes' ranges for `panel`: the data's with a margin of 5% a side; widened to the same
/// scale on both axes for a plot area of `w` by `h` pixels if `equal_aspect`.
fn ranges(panel: &Panel, plot_px: (u32, u32)) -> (Range, Range) {
    let mut x = Range::empty();
    let mut y = Range::empty();
    for p in panel.points() {
        x.include(p[0]);
        y.include(p[1]);
    }
    if panel.equal_aspect {
        // Both axes get the larger span's margin, so equal scales stay equal.
        let span = x.span().max(y.span());
        let (mut x, mut y) = (x.widened(span), y.widened(span));
        let (w, h) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
        let per_px = (x.span() / w).max(y.span() / h);
        x = x.with_span(per_px * w);
        y = y.with_span(per_px * h);
        (x, y)
    } else {
        (x.widened(x.span()), y.widened(y.span()))
    }
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    let area = if panel.title.is_empty() {
        area.clone()
    } else {
        area.titled(&panel.title, (FAMILY, PANEL_TITLE_SIZE))
            .map_err(backend)?
    };
    // The y tick labels' room: the widest of a few likely labels, plus the rotated axis label.
    let (x0, y0) = ranges(panel, (1, 1));
    let tick_font = TextStyle::from((FAMILY, TICK_SIZE).into_font());
    let fmt_probe = tick_formatter(y0);
    let widest = [y0.lo, y0.hi, 0.5 * (y0.lo + y0.hi), y0.lo + 0.1 * y0.span()]
        .iter()
        .map(|v| {
            area.estimate_text_size(&fmt_probe(v), &tick_font)
                .map(|(w, _)| w)
                .unwrap_or(40)
        })
        .max()
        .unwrap_or(40);
    let y_area = (widest + 34).clamp(44, 140);
    let build = |x: Range, y: Range| {
        ChartBuilder::on(&area)
            .margin_top(6)
            .margin_bottom(4)
            .margin_left(6)
            .margin_right(18)
            .x_label_area_size(44)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)
            .map_err(backend)
    };
    // Build once to measure the plot area, then again with the ranges for it.
    let plot_px = build(x0, y0)?.plotting_area().dim_in_pixel();
    let (x, y) = ranges(panel, plot_px);
    let mut chart = build(x, y)?;

    let fx = tick_formatter(x);
    let fy = tick_formatter(y);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels((plot_px.0 / 70).clamp(3, 12) as usize)
        .y_labels((plot_px.1 / 45).clamp(3, 12) as usize)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FAMILY, TICK_SIZE))
        .axis_desc_style((FAMILY, AXIS_LABEL_SIZE))
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(RGBColor(245, 245, 245))
        .axis_style(RGBColor(60, 60, 60))
        .draw()
        .map_err(backend)?;

    let mut labelled = false;
    for seg in &panel.segments {
        let style = rgb(seg.color).stroke_width(stroke(seg.width));
        let anno = chart
            .draw_series(
                seg.segments
                    .iter()
                    .map(|s| PathElement::new(vec![(s[0][0], s[0][1]), (s[1][0], s[1][1])], style)),
            )
            .map_err(backend)?;
        if let Some(label) = &seg.label {
            labelled = true;
            anno.label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
    }
    for line in &panel.lines {
        let style = rgb(line.color).stroke_width(stroke(line.width));
        let points = line.points.iter().map(|p| (p[0], p[1]));
        let anno = if line.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 7, 4, style))
                .map_err(backend)?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(backend)?
        };
        if let Some(label) = &line.label {
            labelled = true;
            anno.label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
    }
    for markers in &panel.markers {
        let color = rgb(markers.color);
        let radius = markers.size.round().max(1.0) as i32;
        let anno = chart
            .draw_series(
                markers
                    .points
                    .iter()
                    .map(|p| Circle::new((p[0], p[1]), radius, color.filled())),
            )
            .map_err(backend)?;
        if let Some(label) = &markers.label {
            labelled = true;
            anno.label(label.as_str())
                .legend(move |(x, y)| Circle::new((x + 9, y), radius, color.filled()));
        }
    }
    if panel.legend && labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FAMILY, TICK_SIZE))
            .draw()
            .map_err(backend)?;
    }
    Ok(())
}
