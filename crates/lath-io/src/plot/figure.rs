//! A figure as data: a grid of panels, each with polylines, segments and markers in its own
//! data coordinates.

use super::PlotError;

/// An RGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    /// Black, for curves.
    pub const BLACK: Color = Color(0, 0, 0);
    /// Red.
    pub const RED: Color = Color(0xd6, 0x27, 0x28);
    /// Blue.
    pub const BLUE: Color = Color(0x1f, 0x77, 0xb4);
    /// Grey.
    pub const GREY: Color = Color(0x80, 0x80, 0x80);
    /// Green.
    pub const GREEN: Color = Color(0x2c, 0xa0, 0x2c);
    /// Orange.
    pub const ORANGE: Color = Color(0xff, 0x7f, 0x0e);
    /// Purple, for pins.
    pub const PURPLE: Color = Color(0x94, 0x67, 0xbd);
}

/// A polyline in a panel's data coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The vertices `[x, y]`, in order.
    pub points: Vec<[f64; 2]>,
    /// Stroke colour.
    pub color: Color,
    /// Stroke width in pixels (drawn rounded to a whole pixel, at least 1).
    pub width: f64,
    /// Drawn dashed.
    pub dashed: bool,
    /// Its entry in the panel's legend, if any.
    pub label: Option<String>,
}

impl Line {
    /// A solid line 1.5 pixels wide, without a label.
    pub fn new(points: Vec<[f64; 2]>, color: Color) -> Line {
        Line {
            points,
            color,
            width: 1.5,
            dashed: false,
            label: None,
        }
    }

    /// The same line with a legend entry.
    pub fn with_label(mut self, label: impl Into<String>) -> Line {
        self.label = Some(label.into());
        self
    }
}

/// Many separate straight segments drawn alike (comb teeth, vectors, truss members).
#[derive(Clone, Debug, PartialEq)]
pub struct Segments {
    /// The segments `[from, to]`.
    pub segments: Vec<[[f64; 2]; 2]>,
    /// Stroke colour.
    pub color: Color,
    /// Stroke width in pixels (drawn rounded to a whole pixel, at least 1).
    pub width: f64,
    /// Its entry in the panel's legend, if any.
    pub label: Option<String>,
}

impl Segments {
    /// Segments 1 pixel wide, without a label.
    pub fn new(segments: Vec<[[f64; 2]; 2]>, color: Color) -> Segments {
        Segments {
            segments,
            color,
            width: 1.0,
            label: None,
        }
    }

    /// The same segments with a legend entry.
    pub fn with_label(mut self, label: impl Into<String>) -> Segments {
        self.label = Some(label.into());
        self
    }
}

/// Points drawn as filled circles (pins, inflections, points where `kappa = kappa' = 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct Markers {
    /// The points `[x, y]`.
    pub points: Vec<[f64; 2]>,
    /// Fill colour.
    pub color: Color,
    /// Radius in pixels.
    pub size: f64,
    /// Its entry in the panel's legend, if any.
    pub label: Option<String>,
}

impl Markers {
    /// Markers of radius 3 pixels, without a label.
    pub fn new(points: Vec<[f64; 2]>, color: Color) -> Markers {
        Markers {
            points,
            color,
            size: 3.0,
            label: None,
        }
    }

    /// The same markers with a legend entry.
    pub fn with_label(mut self, label: impl Into<String>) -> Markers {
        self.label = Some(label.into());
        self
    }
}

/// The largest stroke width or marker radius, pixels.
pub const MAX_WIDTH: f64 = 1000.0;

/// One chart: axes with ticks and labels, and what is drawn in them.
///
/// The axes' ranges are those of the data with a margin of 5% on each side (a range of
/// zero width is widened); with `equal_aspect` the shorter range is widened about its middle
/// so that a unit is as long on both axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The panel's title, above it.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// The same scale on both axes (curve views).
    pub equal_aspect: bool,
    /// Polylines.
    pub lines: Vec<Line>,
    /// Groups of separate segments.
    pub segments: Vec<Segments>,
    /// Groups of markers.
    pub markers: Vec<Markers>,
    /// Draw a legend of the labelled lines, segments and markers (in the upper right corner).
    pub legend: bool,
}

impl Panel {
    /// An empty panel (no equal aspect, no legend).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            equal_aspect: false,
            lines: Vec::new(),
            segments: Vec::new(),
            markers: Vec::new(),
            legend: false,
        }
    }

    /// Every point of the panel's data: vertices, segment ends and markers.
    pub fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        let lines = self.lines.iter().flat_map(|l| l.points.iter().copied());
        let segments = self
            .segments
            .iter()
            .flat_map(|s| s.segments.iter().flat_map(|seg| seg.iter().copied()));
        let markers = self.markers.iter().flat_map(|m| m.points.iter().copied());
        lines.chain(segments).chain(markers)
    }

    /// Fails with [`PlotError::NonFinite`] naming the first series with a non-finite
    /// coordinate, or a width or size that is not a number from 0 to [`MAX_WIDTH`].
    pub fn check(&self) -> Result<(), PlotError> {
        let fault = |what: String| PlotError::NonFinite {
            panel: self.title.clone(),
            what,
        };
        let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        let good_size = |w: f64| (0.0..=MAX_WIDTH).contains(&w);
        for (i, l) in self.lines.iter().enumerate() {
            if let Some(j) = l.points.iter().position(|p| !finite(p)) {
                return Err(fault(format!("line {i}, point {j}")));
            }
            if !good_size(l.width) {
                return Err(fault(format!("line {i}, width {}", l.width)));
            }
        }
        for (i, s) in self.segments.iter().enumerate() {
            if let Some(j) = s
                .segments
                .iter()
                .position(|s| !(finite(&s[0]) && finite(&s[1])))
            {
                return Err(fault(format!("segments {i}, segment {j}")));
            }
            if !good_size(s.width) {
                return Err(fault(format!("segments {i}, width {}", s.width)));
            }
        }
        for (i, m) in self.markers.iter().enumerate() {
            if let Some(j) = m.points.iter().position(|p| !finite(p)) {
                return Err(fault(format!("markers {i}, point {j}")));
            }
            if !good_size(m.size) {
                return Err(fault(format!("markers {i}, size {}", m.size)));
            }
        }
        Ok(())
    }
}

/// A grid of panels, filled row by row, with a title above and caption lines below.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The figure's title, above the panels.
    pub title: Option<String>,
    /// Lines printed under the panels (parameters, deviations).
    pub caption: Vec<String>,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row (at least 1).
    pub columns: usize,
    /// Size of each panel in pixels (SVG user units), title included.
    pub panel_size: (u32, u32),
}

impl Default for Figure {
    /// No title, caption or panels; 2 columns of panels 480 by 360.
    fn default() -> Self {
        Figure {
            title: None,
            caption: Vec::new(),
            panels: Vec::new(),
            columns: 2,
            panel_size: (480, 360),
        }
    }
}
