//! Why a figure cannot be drawn.

/// What went wrong drawing a figure. Bad data is reported, never a panic.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A coordinate is NaN or infinite (or a width or size is not a number from 0 to
    /// [`super::MAX_WIDTH`]).
    #[error("panel `{panel}`: non-finite data in {what}")]
    NonFinite {
        /// The panel's title.
        panel: String,
        /// Which series and point.
        what: String,
    },
    /// The figure cannot be laid out (no panels, no columns, a size out of range) or the data
    /// to plot are inconsistent (series of different lengths).
    #[error("{0}")]
    Invalid(String),
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}
