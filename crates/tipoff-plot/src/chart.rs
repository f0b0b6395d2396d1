//! What a line chart and a contour map show: plain data and labels, no drawing.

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
    /// Limits on the map's grid (of this quantity or another): the region beyond each is
    /// greyed and its boundary drawn as a thick red iso-line; a note under the title says
    /// what is grey.
    pub limits: Vec<LimitRegion>,
}

/// A limit drawn on a [`ContourMap`]: the values of a quantity on the same grid, and the
/// interval within which a design holds (`None`: unbounded on that side).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LimitRegion {
    /// What lies beyond, for the note (markup): `|theta_dot| > 20 deg/s`.
    pub label: String,
    /// The limited quantity, `z[iy][ix]` on the map's grid (NaN: unknown, not greyed).
    pub z: Vec<Vec<f64>>,
    /// Beyond when below.
    pub min: Option<f64>,
    /// Beyond when above.
    pub max: Option<f64>,
}
