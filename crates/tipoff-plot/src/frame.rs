//! The cartesian set-up every chart shares: where the plotting area sits ([`Layout`]), its
//! mesh (grid lines at the ticks in one grey, axis lines and tick marks in one colour, tick
//! labels at one size), the texts around it ([`Captions`]: title, notes, axis labels, at one
//! set of sizes and places) and the frame drawn around it ([`outline`]).
//!
//! A chart of its own ([`Layout::chart`]: line charts, contour maps, histograms, index bars)
//! and a panel of several ([`Layout::panel`]: the scatter panels) differ only in their sizes.

use std::ops::Range;

use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::rich::Label;
use crate::style::{err, text};
use crate::ticks::Axis;

/// The grid lines at the ticks.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);
/// The notes under a title.
const NOTE_GREY: RGBColor = RGBColor(70, 70, 70);
/// Title size (px).
const TITLE: f64 = 26.0;
/// Note size (px).
const NOTE: f64 = 17.0;
/// Legend text size of the charts whose legend plotters draws (px).
const LEGEND: f64 = 16.0;
/// The title's middle, from the top (px).
const TITLE_Y: i32 = 30;
/// The first note's middle, from the top, and the spacing of further lines (px).
const NOTE_Y: (i32, i32) = (60, 20);

/// The axis lines, the tick marks and the frame around the plotting area.
pub(crate) fn axis_colour() -> RGBAColor {
    BLACK.mix(0.8)
}

/// A chart whose both axes are [`Axis`]es.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Where a chart's plotting area sits in its drawing area, and the sizes of its mesh and
/// axis labels (px).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Layout {
    /// Margin above the plotting area (room for the title and notes).
    pub top: u32,
    /// Margin right of it.
    pub right: u32,
    /// Margin below the x label area.
    pub bottom: u32,
    /// Margin left of the y label area.
    pub left: u32,
    /// Height of the x tick labels' area.
    pub x_area: u32,
    /// Width of the y tick labels' area.
    pub y_area: u32,
    /// Tick label size.
    pub ticks: f64,
    /// Grid lines at the ticks (a contour map has none: its bands fill the area).
    pub grid: bool,
    /// Axis label size.
    pub label: f64,
    /// The x axis label's middle, below the plotting area.
    pub x_label_below: i32,
    /// The y axis label's middle, left of the plotting area.
    pub y_label_left: i32,
}

impl Layout {
    /// A chart of its own, with `notes` lines of notes under its title.
    pub(crate) fn chart(notes: usize) -> Self {
        Layout {
            top: if notes == 0 {
                52
            } else {
                58 + 20 * notes as u32
            },
            right: 36,
            bottom: 12,
            left: 16,
            x_area: 64,
            y_area: 104,
            ticks: 18.0,
            grid: true,
            label: 22.0,
            x_label_below: 44,
            y_label_left: 84,
        }
    }

    /// One panel of several: small margins, ticks and labels; no title.
    pub(crate) fn panel() -> Self {
        Layout {
            top: 8,
            right: 8,
            bottom: 20,
            left: 30,
            x_area: 40,
            y_area: 56,
            ticks: 12.0,
            grid: true,
            label: 15.0,
            x_label_below: 44,
            y_label_left: 62,
        }
    }

    /// The chart on `area` over `x` and `y`, its mesh drawn: tick labels from the axes,
    /// grid lines at the ticks (if [`Layout::grid`]), axis lines and tick marks.
    pub(crate) fn build<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: &Axis,
        y: &Axis,
    ) -> Result<Chart<'a, DB>, String> {
        let mut ch = self
            .builder(area)
            .build_cartesian_2d(x.clone(), y.clone())
            .map_err(err)?;
        let (x_text, y_text) = (|v: &f64| x.label(*v), |v: &f64| y.label(*v));
        let mut mesh = ch.configure_mesh();
        mesh.x_label_formatter(&x_text)
            .y_label_formatter(&y_text)
            .label_style(text(self.ticks))
            .axis_style(axis_colour())
            .light_line_style(TRANSPARENT);
        if self.grid {
            mesh.bold_line_style(GRID);
        } else {
            mesh.disable_mesh();
        }
        mesh.draw().map_err(err)?;
        Ok(ch)
    }

    fn builder<'a, 'b, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> ChartBuilder<'a, 'b, DB> {
        let mut b = ChartBuilder::on(area);
        b.margin_top(self.top)
            .margin_right(self.right)
            .margin_bottom(self.bottom)
            .margin_left(self.left)
            .x_label_area_size(self.x_area)
            .y_label_area_size(self.y_area);
        b
    }
}

/// A chart's plotting area, in pixels of the drawing area its texts are drawn on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct PlotArea {
    /// Its columns.
    pub x: Range<i32>,
    /// Its rows.
    pub y: Range<i32>,
}

impl PlotArea {
    /// The plotting area of `chart` in pixels of `area`.
    pub(crate) fn of<DB, X, Y>(
        area: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> Self
    where
        DB: DrawingBackend,
        X: Ranged,
        Y: Ranged,
    {
        let (px, py) = chart.plotting_area().get_pixel_range();
        let (ox, oy) = area.get_base_pixel();
        PlotArea {
            x: px.start - ox..px.end - ox,
            y: py.start - oy..py.end - oy,
        }
    }

    /// The middle of its columns.
    pub(crate) fn centre_x(&self) -> i32 {
        (self.x.start + self.x.end) / 2
    }

    /// The middle of its rows.
    pub(crate) fn centre_y(&self) -> i32 {
        (self.y.start + self.y.end) / 2
    }
}

/// The texts around a chart's plotting area, all markup: the title and the notes under it
/// (centred on the drawing area; empty ones are not drawn), the axis labels (centred on the
/// plotting area's sides; the y label reads upwards).
#[derive(Clone, Debug, Default)]
pub(crate) struct Captions<'a> {
    /// Above the chart.
    pub title: &'a str,
    /// Lines of smaller text under the title.
    pub notes: Vec<&'a str>,
    /// Under the x axis.
    pub x_label: &'a str,
    /// Left of the y axis.
    pub y_label: &'a str,
}

impl Captions<'_> {
    /// Draw on `area`, around its plotting area `plot`, at `layout`'s sizes.
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        plot: &PlotArea,
        layout: &Layout,
    ) -> Result<(), String> {
        title(area, self.title)?;
        let centre = area.dim_in_pixel().0 as i32 / 2;
        let (first, step) = NOTE_Y;
        for (i, note) in self.notes.iter().enumerate().filter(|n| !n.1.is_empty()) {
            Label::new(note, (centre, first + step * i as i32), NOTE)
                .colour(NOTE_GREY)
                .draw(area)?;
        }
        if !self.x_label.is_empty() {
            let at = (plot.centre_x(), plot.y.end + layout.x_label_below);
            Label::new(self.x_label, at, layout.label).draw(area)?;
        }
        if !self.y_label.is_empty() {
            let at = (plot.x.start - layout.y_label_left, plot.centre_y());
            Label::new(self.y_label, at, layout.label)
                .rotated()
                .draw(area)?;
        }
        Ok(())
    }
}

/// A figure's title (markup), centred at the top of `area`; an empty one is not drawn.
pub(crate) fn title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(), String> {
    if title.is_empty() {
        return Ok(());
    }
    let centre = area.dim_in_pixel().0 as i32 / 2;
    Label::new(title, (centre, TITLE_Y), TITLE).draw(area)
}

/// The legend of the chart's labelled series, in the upper right corner (the charts whose
/// series plotters labels: histogram outlines, index bars).
pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(ch: &mut Chart<'a, DB>) -> Result<(), String> {
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(text(LEGEND))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .draw()
        .map_err(err)
}

/// The frame around the plotting area `plot` of `area`.
pub(crate) fn outline<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &PlotArea,
) -> Result<(), String> {
    area.draw(&Rectangle::new(
        [
            (plot.x.start - 1, plot.y.start - 1),
            (plot.x.end, plot.y.end),
        ],
        axis_colour(),
    ))
    .map_err(err)
}
