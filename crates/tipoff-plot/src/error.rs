//! The error of drawing a figure.

use std::path::PathBuf;

/// A figure that cannot be drawn: its input cannot be read or understood, the directory holds
/// nothing plottable, or writing the SVG/PNG file failed. Every variant names the file or
/// directory.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Reading an input or writing a figure failed.
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done ("read", "create", ...).
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// An input file is not in the expected format (`table.json`, `<output>.csv`,
    /// `history.json`).
    #[error("{}: {reason}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },

    /// The chart has nothing finite to draw (every point missing or NaN).
    #[error("{}: nothing to draw: {reason}", path.display())]
    NoData {
        /// The figure that was to be written (its stem).
        path: PathBuf,
        /// Which data were empty.
        reason: String,
    },

    /// The plotting backend failed to draw or to write a figure.
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The figure file.
        path: PathBuf,
        /// The backend's error.
        message: String,
    },

    /// The directory holds nothing `sweep plot` can draw.
    #[error("{}: nothing to plot: {expected}", dir.display())]
    NothingToPlot {
        /// The directory.
        dir: PathBuf,
        /// What was looked for.
        expected: String,
    },
}

impl PlotError {
    /// The [`PlotError::Io`] of `action` on `path`, for `map_err`.
    pub fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| PlotError::Io {
            action,
            path,
            source,
        }
    }
}
