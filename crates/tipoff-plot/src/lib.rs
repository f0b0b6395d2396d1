//! # tipoff-plot
//!
//! Figures: line charts, filled contour maps with iso-lines, histograms, scatter panels and
//! index bars, each written as SVG and PNG. The only crate of the workspace with `plotters`;
//! it knows nothing of the solver, of study files or of results directories (the `sweep`
//! binary reads those and hands this crate plain numbers and labels).
//!
//! Built on `plotters` (pure Rust). PNG text is rendered with DejaVu Sans embedded in the
//! binary (`assets/DejaVuSans.ttf`, registered once through `plotters::style::register_font`),
//! so figures render the same on a machine without any system fonts; SVG text names the
//! `sans-serif` family and is laid out by the viewer.
//!
//! Every text of a figure but the tick labels (titles, axis and colour-bar labels, legends,
//! marker labels) is *markup*: `_{...}` is a subscript, drawn smaller and lowered (in both
//! backends); everything else is literal. [`labels`] produces it.
//!
//! - [`line_chart`]: several series, each in its own colour, dash pattern and marker shape
//!   (so coinciding curves stay visible), legend, vertical markers (t_F, t_R), optional log
//!   x. NaN points split a line (a gap).
//! - [`contour_map`]: filled bands between levels (sequential viridis colours), iso-lines
//!   labelled with their level, colour bar, optional log axes; NaN cells are left blank.
//! - [`isolines`]: marching squares on a rectilinear grid (the iso-lines the map draws).
//! - [`labels`]: our names and free text as display labels (Greek letters, subscripts).
//! - [`format`]: numbers as figures write them (tick labels, legends, notes).
//! - [`histogram`], [`scatter_panels`], [`index_bars`]: the charts of sampled studies.
//!
//! ```no_run
//! use std::path::Path;
//! use tipoff_plot::{line_chart, LineChart, Series};
//!
//! let chart = LineChart {
//!     title: "sine".into(),
//!     x_label: "t (s)".into(),
//!     y_label: "y (-)".into(),
//!     series: vec![Series {
//!         label: "sin t".into(),
//!         points: (0..100).map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin())).collect(),
//!         dashed: false,
//!         points_only: false,
//!     }],
//!     ..LineChart::default()
//! };
//! let written = line_chart(&chart, Path::new("/tmp/sine"))?; // /tmp/sine.svg, /tmp/sine.png
//! # Ok::<(), tipoff_plot::PlotError>(())
//! ```

mod chart;
mod contour;
mod error;
mod font;
pub mod format;
mod frame;
pub mod labels;
mod line;
mod marching;
mod render;
mod rich;
mod sampled;
mod style;
#[cfg(test)]
mod tests;
mod ticks;

use std::path::{Path, PathBuf};

pub use chart::{ContourMap, LimitRegion, LineChart, Marker, Series};
pub use error::PlotError;
pub use marching::isolines;
pub use sampled::{Bar, Histogram, IndexBars, Scatter, SCATTER_POINTS};

/// Draw a line chart: writes `<stem>.svg` and `<stem>.png` (1000 x 700); returns the paths
/// written.
pub fn line_chart(chart: &LineChart, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    line::draw(chart, stem)
}

/// Draw a filled contour map with labelled iso-lines and a colour bar: writes `<stem>.svg`
/// and `<stem>.png` (1100 x 800); returns the paths written.
pub fn contour_map(map: &ContourMap, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    contour::draw(map, stem)
}

/// Draw a histogram (filled for one sample, outlines for several) with its percentile and
/// limit markers: writes `<stem>.svg` and `<stem>.png`; returns the paths written.
pub fn histogram(chart: &Histogram, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render::write(chart, stem)
}

/// Draw one output against each input, a panel each: writes `<stem>.svg` and `<stem>.png`;
/// returns the paths written.
pub fn scatter_panels(chart: &Scatter, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render::write(chart, stem)
}

/// Draw first-order and total Sobol' indices as bars with interval whiskers: writes
/// `<stem>.svg` and `<stem>.png`; returns the paths written.
pub fn index_bars(chart: &IndexBars, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render::write(chart, stem)
}
