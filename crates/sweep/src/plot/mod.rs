//! Figures: line charts and filled contour maps as SVG and PNG, and `sweep plot DIR`, which
//! draws every chart a results directory supports.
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
//! - [`plot_dir`]: a study's directory (`table.json`, `<output>.csv` matrices), a launch's
//!   (`history.json`), or a directory of launch directories (overlays).
//! - [`compare_dirs`]: a study's contour matrices minus another's on the same grid
//!   (`sweep plot DIR --compare BASE`: resting shoes against captive ones).
//!
//! ```no_run
//! use std::path::Path;
//! use sweep::plot::{line_chart, LineChart, Series};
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
//! # Ok::<(), sweep::plot::PlotError>(())
//! ```

mod compare;
mod contour;
mod dir;
mod font;
pub mod labels;
mod line;
mod marching;
mod render;
mod rich;
mod sampled;
#[cfg(test)]
mod tests;
mod ticks;

use std::path::{Path, PathBuf};

pub use crate::error::PlotError;
pub use compare::compare_dirs;
pub use marching::isolines;

/// One curve of a [`LineChart`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend text (markup, `_{...}` a subscript).
    pub label: String,
    /// `(x, y)` in data units; a point with a NaN (or, on a log axis, a non-positive x) splits
    /// the line there.
    pub points: Vec<(f64, f64)>,
    /// Never solid: the first series, which is otherwise solid, gets the second one's dashes
    /// (every other series has a dash pattern of its own anyway).
    pub dashed: bool,
    /// Only the markers, at every point, no line (events at their instants: lift-offs,
    /// impacts); the legend shows the marker alone.
    pub points_only: bool,
}

/// A vertical dashed line across a [`LineChart`] at `x`, labelled (e.g. `t_{F}`, `t_{R}`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marker {
    /// Position in data units.
    pub x: f64,
    /// Text written beside the line, at the top.
    pub label: String,
}

/// Several series against one x axis.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineChart {
    /// Title above the chart.
    pub title: String,
    /// X axis label, with its unit (written as given).
    pub x_label: String,
    /// Y axis label, with its unit (written as given).
    pub y_label: String,
    /// The curves, drawn in order, each in its own colour, dash pattern and marker shape
    /// (solid with circles, dashed with squares, dotted with triangles, ...).
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// Logarithmic x axis (points with x <= 0 are dropped, splitting the line).
    pub log_x: bool,
    /// A line of smaller text under the title (what the reader should know about the
    /// curves); empty: none.
    pub note: String,
}

/// A scalar field on a rectilinear grid, drawn as filled contour bands with labelled iso-lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContourMap {
    /// Title above the map.
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Y axis label, with its unit.
    pub y_label: String,
    /// Colour bar label: the quantity and its unit.
    pub z_label: String,
    /// Grid x values (increasing).
    pub x: Vec<f64>,
    /// Grid y values (increasing).
    pub y: Vec<f64>,
    /// `z[iy][ix]`; NaN = missing point (failed launch): the cells touching it are left blank.
    pub z: Vec<Vec<f64>>,
    /// Logarithmic x axis (the grid is interpolated in log10 x).
    pub log_x: bool,
    /// Logarithmic y axis (the grid is interpolated in log10 y).
    pub log_y: bool,
    /// Contour levels; `None`: about 10 "nice" levels over the finite range of `z`.
    pub levels: Option<Vec<f64>>,
}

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

/// What `sweep plot DIR` does: draw every chart the directory's contents support into `out`
/// (created if needed); returns the paths written.
///
/// - `dir/table.json` (a study): a contour map per `<output>.csv` matrix of a study whose
///   two dimensions are numeric (log axes where the axis is log-spaced); a line chart per
///   matrix, one curve per set, when one dimension is a set axis; for a one-dimensional
///   study a line chart per numeric output against the axis. Files `<output>.{svg,png}`.
/// - `dir/history.json` (a launch, `sweep launch`): `pitch_angle`, `pitch_rate` and
///   `shoe_forces` against time, with t_F and t_R marked.
/// - subdirectories each holding `history.json`: overlays `pitch_angle` and `pitch_rate`, one
///   curve per subdirectory (sorted by name), t_F and t_R of the first.
///
/// - a sampled study's `dir/table.json` (`metadata.design` an object): per numeric output
///   `hist_<output>` (percentiles and limits marked, from `stats.json`), `scatter_<output>`
///   (against each uncertain input) and, for Saltelli, `sobol_<output>` (S1 and ST with their
///   intervals, from `sensitivity.json`); with grid axes, the histograms only, one outline per
///   grid point.
///
/// A study's figure whose points are all missing is skipped. Anything else is
/// [`PlotError::NothingToPlot`], naming the directory.
pub fn plot_dir(dir: &Path, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    if dir.is_dir() {
        if let Some(table) = sampled::sampled_table(dir)? {
            return sampled::plot_sampled(dir, out, &table);
        }
    }
    dir::plot_dir(dir, out)
}
