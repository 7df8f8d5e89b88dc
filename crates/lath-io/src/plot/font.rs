//! The bundled font: DejaVu Sans, cut down to Latin-1, Greek and a few mathematical signs.
//!
//! plotters measures text with the registered font for every backend (axis label areas,
//! legends, titles) and draws its glyphs for PNG; SVG names the family `sans-serif` and leaves
//! drawing to the viewer. No system font library is used.
//!
//! `font/DejaVuSans-subset.ttf` was made from DejaVu Sans 2.37 with fontTools:
//! `pyftsubset DejaVuSans.ttf --unicodes=U+0020-007E,U+00A0-00FF,U+0391-03A9,U+03B1-03C9,
//! U+2009,U+2013,U+2014,U+2026,U+2032,U+2033,U+2212,U+221A,U+2248,U+2264,U+2265,U+22C5
//! --no-hinting --layout-features=kern`. Its licence (Bitstream Vera; the DejaVu changes are
//! in the public domain) is `font/LICENSE`.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use super::PlotError;

/// The family name the font is registered under and used by.
pub(crate) const FAMILY: &str = "sans-serif";

static FONT: &[u8] = include_bytes!("font/DejaVuSans-subset.ttf");

/// Registers the bundled font with plotters, once.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Backend("the bundled font cannot be read".into()))
    }
}
