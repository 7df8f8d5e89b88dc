//! Drawing a [`Figure`] with plotters: SVG and PNG.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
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
/// Largest figure, pixels (a PNG is drawn at twice the size, three bytes a pixel).
const MAX_PIXELS: u64 = 10_000_000;

/// Font sizes: figure title, panel title, axis labels, tick labels, caption and legend.
const FIGURE_TITLE_SIZE: f64 = 20.0;
const PANEL_TITLE_SIZE: f64 = 16.0;
const AXIS_LABEL_SIZE: f64 = 14.0;
const TICK_SIZE: f64 = 12.0;
const CAPTION_SIZE: f64 = 13.0;

fn rgb(c: PlotColor) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// A stroke width in drawing pixels: `width` display pixels at `scale` drawing pixels each.
fn stroke(width: f64, scale: u32) -> u32 {
    (width * f64::from(scale)).round().max(1.0) as u32
}

/// Drawing pixels per display pixel: plotters draws at whole-pixel coordinates, so the SVG
/// is drawn 4 times larger in a group scaled by 1/4 (its user units are the figure's pixels,
/// its coordinates quarter pixels) and the PNG twice as large and then averaged 2 by 2
/// (anti-aliasing).
const SVG_SCALE: u32 = 4;
const PNG_SCALE: u32 = 2;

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
        let (w, h) = self.size()?;
        ensure_font()?;
        let mut svg = String::new();
        let (dw, dh) = (w * SVG_SCALE, h * SVG_SCALE);
        {
            let root = SVGBackend::with_string(&mut svg, (dw, dh)).into_drawing_area();
            self.draw_on(&root, SVG_SCALE)?;
            root.present().map_err(backend)?;
        }
        // User units are the figure's pixels: the drawing goes in a group scaled down.
        let header = format!(
            "<svg width=\"{dw}\" height=\"{dh}\" viewBox=\"0 0 {dw} {dh}\" \
             xmlns=\"http://www.w3.org/2000/svg\">\n"
        );
        let body = svg
            .strip_prefix(&header)
            .and_then(|rest| rest.trim_end().strip_suffix("</svg>"))
            .ok_or_else(|| PlotError::Backend("unexpected SVG from plotters".into()))?;
        Ok(format!(
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
             xmlns=\"http://www.w3.org/2000/svg\">\n<g transform=\"scale({})\">\n{body}</g>\n</svg>\n",
            1.0 / f64::from(SVG_SCALE)
        ))
    }

    /// The figure as a PNG image (8-bit RGB), its text drawn with the bundled font.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        let (w, h) = self.size()?;
        ensure_font()?;
        let (dw, dh) = (w * PNG_SCALE, h * PNG_SCALE);
        let mut drawn = vec![0u8; dw as usize * dh as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut drawn, (dw, dh)).into_drawing_area();
            self.draw_on(&root, PNG_SCALE)?;
            root.present().map_err(backend)?;
        }
        let pixels = downsample(&drawn, (w as usize, h as usize), PNG_SCALE as usize);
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

    /// Draws the figure on `root`, of the size [`Figure::size`] returns times `scale`.
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: u32,
    ) -> Result<(), PlotError> {
        let sc = f64::from(scale);
        root.fill(&WHITE).map_err(backend)?;
        let (width, _) = root.dim_in_pixel();
        if let Some(title) = &self.title {
            let style = TextStyle::from((FAMILY, FIGURE_TITLE_SIZE * sc).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center));
            let y = (TITLE_HEIGHT * scale) as i32 / 2;
            root.draw_text(title, &style, (width as i32 / 2, y))
                .map_err(backend)?;
        }
        let (pw, ph) = (self.panel_size.0 * scale, self.panel_size.1 * scale);
        let columns = self.columns.min(self.panels.len());
        let top = self.header_height() * scale;
        for (i, panel) in self.panels.iter().enumerate() {
            let (row, col) = ((i / columns) as u32, (i % columns) as u32);
            let area = root.clone().shrink((col * pw, top + row * ph), (pw, ph));
            draw_panel(panel, &area, scale)?;
        }
        let rows = self.panels.len().div_ceil(columns) as u32;
        let mut y = top + rows * ph + 4 * scale;
        let style = TextStyle::from((FAMILY, CAPTION_SIZE * sc).into_font())
            .pos(Pos::new(HPos::Left, VPos::Top));
        for line in &self.caption {
            root.draw_text(line, &style, (12 * scale as i32, y as i32))
                .map_err(backend)?;
            y += CAPTION_LINE * scale;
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

/// The mean of each `k` by `k` block of an RGB image of `k` times the size `(w, h)`.
fn downsample(drawn: &[u8], (w, h): (usize, usize), k: usize) -> Vec<u8> {
    let dw = w * k;
    let mut out = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0usize;
                for dy in 0..k {
                    for dx in 0..k {
                        sum += usize::from(drawn[((y * k + dy) * dw + x * k + dx) * 3 + c]);
                    }
                }
                out[(y * w + x) * 3 + c] = ((sum + k * k / 2) / (k * k)) as u8;
            }
        }
    }
    out
}

/// Refuses axes that cannot be drawn (plotters would not finish laying out their ticks).
fn drawable(panel: &Panel, x: Range, y: Range) -> Result<(), PlotError> {
    for (axis, r) in [("x", x), ("y", y)] {
        if !r.drawable() {
            return Err(PlotError::Invalid(format!(
                "panel `{}`: cannot draw the {axis} axis from {:e} to {:e} (a span between \
                 1e-250 and 1e250, at least 1e-12 of the magnitude)",
                panel.title, r.lo, r.hi
            )));
        }
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, Shift>,
    scale: u32,
) -> Result<(), PlotError> {
    let sc = f64::from(scale);
    let px = |v: u32| v * scale;
    let area = if panel.title.is_empty() {
        area.clone()
    } else {
        area.titled(&panel.title, (FAMILY, PANEL_TITLE_SIZE * sc))
            .map_err(backend)?
    };
    // The y tick labels' room: the widest of a few likely labels, plus the rotated axis label.
    let (x0, y0) = ranges(panel, (1, 1));
    drawable(panel, x0, y0)?;
    let tick_font = TextStyle::from((FAMILY, TICK_SIZE * sc).into_font());
    let fmt_probe = tick_formatter(y0);
    let widest = [y0.lo, y0.hi, 0.5 * (y0.lo + y0.hi), y0.lo + 0.1 * y0.span()]
        .iter()
        .map(|v| {
            area.estimate_text_size(&fmt_probe(v), &tick_font)
                .map(|(w, _)| w)
                .unwrap_or(px(40))
        })
        .max()
        .unwrap_or(px(40));
    let y_area = (widest + px(34)).clamp(px(44), px(140));
    let build = |x: Range, y: Range| {
        ChartBuilder::on(&area)
            .margin_top(px(6))
            .margin_bottom(px(4))
            .margin_left(px(6))
            .margin_right(px(18))
            .x_label_area_size(px(44))
            .y_label_area_size(y_area)
            .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)
            .map_err(backend)
    };
    // Build once to measure the plot area, then again with the ranges for it.
    let plot_px = build(x0, y0)?.plotting_area().dim_in_pixel();
    let (x, y) = ranges(panel, plot_px);
    drawable(panel, x, y)?;
    let mut chart = build(x, y)?;

    let fx = tick_formatter(x);
    let fy = tick_formatter(y);
    let grey = |v: u8| RGBColor(v, v, v).stroke_width(scale);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels((plot_px.0 / px(70)).clamp(3, 12) as usize)
        .y_labels((plot_px.1 / px(45)).clamp(3, 12) as usize)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FAMILY, TICK_SIZE * sc))
        .axis_desc_style((FAMILY, AXIS_LABEL_SIZE * sc))
        .set_all_tick_mark_size(px(4))
        .bold_line_style(grey(225))
        .light_line_style(grey(245))
        .axis_style(grey(60))
        .draw()
        .map_err(backend)?;

    let mut labelled = false;
    let key = px(18) as i32;
    for seg in &panel.segments {
        let style = rgb(seg.color).stroke_width(stroke(seg.width, scale));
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
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + key, y)], style));
        }
    }
    for line in &panel.lines {
        let style = rgb(line.color).stroke_width(stroke(line.width, scale));
        let points = line.points.iter().map(|p| (p[0], p[1]));
        let anno = if line.dashed {
            let (dash, gap) = (px(7) as i32, px(4) as i32);
            chart
                .draw_series(DashedLineSeries::new(points, dash, gap, style))
                .map_err(backend)?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(backend)?
        };
        if let Some(label) = &line.label {
            labelled = true;
            let dashed = line.dashed;
            let (dash, gap) = (px(5) as i32, px(3) as i32);
            anno.label(label.as_str()).legend(move |(x, y)| {
                let ends = vec![(x, y), (x + key, y)];
                if dashed {
                    DashedPathElement::new(ends, dash, gap, style).into_dyn()
                } else {
                    PathElement::new(ends, style).into_dyn()
                }
            });
        }
    }
    for markers in &panel.markers {
        let color = rgb(markers.color);
        let radius = (markers.size * sc).round().max(1.0) as i32;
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
                .legend(move |(x, y)| Circle::new((x + key / 2, y), radius, color.filled()));
        }
    }
    if panel.legend && labelled {
        let position = legend_corner(panel, &chart, &tick_font, scale);
        chart
            .configure_series_labels()
            .position(position)
            .margin(px(8))
            .legend_area_size(px(26))
            .background_style(WHITE.mix(0.85))
            .border_style(grey(160))
            .label_font((FAMILY, TICK_SIZE * sc))
            .draw()
            .map_err(backend)?;
    }
    Ok(())
}

/// The corner of the plot area for the legend: the one over the fewest data points (upper
/// right, upper left, lower right, lower left first on a tie).
fn legend_corner<DB: DrawingBackend>(
    panel: &Panel,
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    font: &TextStyle,
    scale: u32,
) -> SeriesLabelPosition {
    let area = chart.plotting_area();
    let labels = panel
        .segments
        .iter()
        .map(|s| &s.label)
        .chain(panel.lines.iter().map(|l| &l.label))
        .chain(panel.markers.iter().map(|m| &m.label))
        .flatten();
    let (mut width, mut count) = (0, 0);
    for label in labels {
        width = width.max(area.estimate_text_size(label, font).map_or(0, |(w, _)| w));
        count += 1;
    }
    let margin = 8 * scale as i32;
    let w = width as i32 + 26 * scale as i32 + 2 * margin;
    let h = (count as f64 * font.font.get_size() * 1.25) as i32 + 2 * margin;
    let (xr, yr) = area.get_pixel_range();
    let (aw, ah) = (xr.end - xr.start, yr.end - yr.start);
    let inset = 5;
    let corners = [
        (SeriesLabelPosition::UpperRight, aw - w - inset, inset),
        (SeriesLabelPosition::UpperLeft, inset, inset),
        (
            SeriesLabelPosition::LowerRight,
            aw - w - inset,
            ah - h - inset,
        ),
        (SeriesLabelPosition::LowerLeft, inset, ah - h - inset),
    ];
    let covered = |x0: i32, y0: i32| {
        panel
            .points()
            .filter(|p| {
                let (px, py) = chart.backend_coord(&(p[0], p[1]));
                let (px, py) = (px - xr.start, py - yr.start);
                (x0..=x0 + w).contains(&px) && (y0..=y0 + h).contains(&py)
            })
            .count()
    };
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (position, x0, y0) in corners {
        let n = covered(x0, y0);
        if n < best.1 {
            best = (position, n);
        }
    }
    best.0
}
