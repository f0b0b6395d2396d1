//! Line charts: several series, each in its own colour, dash pattern and (hollow) marker
//! shape, so that coinciding curves stay distinguishable; a legend in the emptiest corner;
//! vertical dashed markers with their labels; linear or log x. Title, axis labels, legend and
//! marker labels are markup ([`super::rich`]: `_{...}` subscripts).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::chart::LineChart;
use super::frame::{outline, Captions, Chart, Layout, PlotArea};
use super::render::{self, Figure};
use super::rich::{self, Label};
use super::style::{err, series_colour};
use super::ticks::Axis;
use crate::error::PlotError;

const SIZE: (u32, u32) = (1000, 700);

struct LineFigure<'a> {
    chart: &'a LineChart,
    /// Per series, its unbroken runs, in axis coordinates.
    runs: Vec<Vec<Vec<(f64, f64)>>>,
    /// Finite markers: (x in axis coordinates, label).
    markers: Vec<(f64, &'a str)>,
    x: Axis,
    y: Axis,
}

/// Split points at NaNs (and at points a log axis cannot show) into unbroken runs, in axis
/// coordinates.
pub(crate) fn runs(points: &[(f64, f64)], log_x: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(x, y) in points {
        let x = Axis::fwd(log_x, x);
        if x.is_finite() && y.is_finite() {
            cur.push((x, y));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Thin a run to at most four points per bucket of `1 / buckets` of the x range: the first,
/// lowest, highest and last point of each bucket, in their order (the M4 scheme: at two
/// buckets per pixel column the drawn line is the same, envelope included).
fn decimate(run: &[(f64, f64)], lo: f64, hi: f64, buckets: usize) -> Vec<(f64, f64)> {
    if run.len() <= 4 * buckets || hi <= lo {
        return run.to_vec();
    }
    let bucket = |x: f64| (((x - lo) / (hi - lo)) * buckets as f64).floor() as i64;
    let mut out = Vec::with_capacity(4 * buckets + 4);
    let mut i = 0;
    while i < run.len() {
        let b = bucket(run[i].0);
        let mut j = i;
        let (mut kmin, mut kmax) = (i, i);
        while j < run.len() && bucket(run[j].0) == b {
            if run[j].1 < run[kmin].1 {
                kmin = j;
            }
            if run[j].1 > run[kmax].1 {
                kmax = j;
            }
            j += 1;
        }
        let mut keep = vec![i, kmin, kmax, j - 1];
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|k| run[k]));
        i = j;
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

pub(crate) fn draw(chart: &LineChart, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let runs: Vec<Vec<Vec<(f64, f64)>>> = chart
        .series
        .iter()
        .map(|s| runs(&s.points, chart.log_x))
        .collect();
    let all = || runs.iter().flatten().flatten();
    let Some((ylo, yhi)) = range(all().map(|p| p.1)) else {
        return Err(PlotError::NoData {
            path: stem.to_path_buf(),
            reason: format!(
                "no finite point in {} series of `{}`",
                chart.series.len(),
                chart.title
            ),
        });
    };
    let markers: Vec<(f64, &str)> = chart
        .markers
        .iter()
        .map(|m| (Axis::fwd(chart.log_x, m.x), m.label.as_str()))
        .filter(|m| m.0.is_finite())
        .collect();
    let (xlo, xhi) =
        range(all().map(|p| p.0).chain(markers.iter().map(|m| m.0))).expect("some finite points");
    let x = Axis::new(chart.log_x, xlo, xhi, 0.01, 8);
    let runs = runs
        .into_iter()
        .map(|rs| {
            rs.iter()
                .map(|r| decimate(r, x.lo, x.hi, SIZE.0 as usize))
                .collect()
        })
        .collect();
    let fig = LineFigure {
        chart,
        x,
        y: Axis::new(false, ylo, yhi, 0.06, 8),
        runs,
        markers,
    };
    render::write(&fig, stem)
}

impl LineFigure<'_> {
    /// The legend corner that hides the least: the one whose box (`w` x `h`, fractions of the
    /// plotting area, margin included) covers the fewest samples of the curves (each segment
    /// sampled every 1/400 of the x range, so a line crossing the box counts even without a
    /// data point in it) and no marker label.
    fn legend_position(&self, w: f64, h: f64) -> SeriesLabelPosition {
        let (w, h) = (w.min(0.9), h.min(0.9));
        let fx = |x: f64| (x - self.x.lo) / (self.x.hi - self.x.lo);
        let fy = |y: f64| (y - self.y.lo) / (self.y.hi - self.y.lo);
        let mut samples: Vec<(f64, f64)> = Vec::new();
        for run in self.runs.iter().flatten() {
            for seg in run.windows(2) {
                let (a, b) = ((fx(seg[0].0), fy(seg[0].1)), (fx(seg[1].0), fy(seg[1].1)));
                let k = (((b.0 - a.0).abs() * 400.0).ceil() as usize).clamp(1, 400);
                for i in 0..k {
                    let f = i as f64 / k as f64;
                    samples.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
                }
            }
            if let Some(&(x, y)) = run.last() {
                samples.push((fx(x), fy(y)));
            }
        }
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        let in_box = |right: bool, upper: bool, (x, y): (f64, f64)| {
            (if right { x > 1.0 - w } else { x < w }) && (if upper { y > 1.0 - h } else { y < h })
        };
        let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
        for (pos, right, upper) in corners {
            let mut count = samples.iter().filter(|&&p| in_box(right, upper, p)).count();
            // Marker labels sit at the top, within ~0.15 of their line.
            if upper {
                for m in &self.markers {
                    let x = fx(m.0);
                    if (right && x > 1.0 - w - 0.15) || (!right && x < w + 0.15) {
                        count += 1_000_000;
                    }
                }
            }
            if count < best.0 {
                best = (count, pos);
            }
        }
        best.1
    }
}

/// Dash patterns (on, off, on, off, ... in px), one per series in turn: solid, dashed,
/// dotted, dash-dot, long dashes, dash-dot-dot.
const DASHES: [&[f64]; 6] = [
    &[],
    &[14.0, 7.0],
    &[3.0, 5.0],
    &[14.0, 5.0, 3.0, 5.0],
    &[26.0, 8.0],
    &[10.0, 4.0, 3.0, 4.0, 3.0, 4.0],
];

/// The dash pattern of series `i`: its own (solid for the first); a series asked to be
/// dashed never gets the solid one.
pub(crate) fn dash_pattern(i: usize, dashed: bool) -> &'static [f64] {
    let k = i % DASHES.len();
    DASHES[if k == 0 && dashed { 1 } else { k }]
}

/// The pieces of the polyline `path` (pixels) that the dash `pattern` draws (the pattern
/// runs on along the whole path, across its vertices); an empty pattern: the path itself.
pub(crate) fn dash(path: &[(f64, f64)], pattern: &[f64]) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() || pattern.iter().sum::<f64>() <= 0.0 {
        return vec![path.to_vec()];
    }
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let (mut k, mut left) = (0usize, pattern[0]); // pattern entry, length left in it
    let mut cur: Vec<(f64, f64)> = path.first().map(|&p| vec![p]).unwrap_or_default();
    for seg in path.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let mut done = 0.0;
        while len - done > left {
            done += left;
            let f = done / len;
            let p = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
            if k % 2 == 0 {
                if cur.last() != Some(&p) {
                    cur.push(p);
                }
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            } else {
                cur = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - done;
        if k % 2 == 0 {
            cur.push(b);
        }
    }
    if k % 2 == 0 && cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Marker shapes, one per series in turn (hollow, so coinciding markers stay visible).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
    Cross,
}

const SHAPES: [Shape; 6] = [
    Shape::Circle,
    Shape::Square,
    Shape::TriangleUp,
    Shape::Diamond,
    Shape::TriangleDown,
    Shape::Cross,
];

/// The marker shape of series `i`.
pub(crate) fn shape(i: usize) -> Shape {
    SHAPES[i % SHAPES.len()]
}

/// Series with at most this many points get a marker on every point.
const EVERY_POINT: usize = 30;
/// Otherwise this many markers across the x range.
const MARKERS: usize = 10;

/// Where series `i` of `n` puts its markers (pixels): on every point when it has at most
/// [`EVERY_POINT`] of them, else at [`MARKERS`] x positions across `[x0, x1]`, shifted by
/// `(i + 1/2) / n` of their spacing so the markers of coinciding curves do not cover each
/// other.
pub(crate) fn marker_points(
    runs: &[Vec<(f64, f64)>],
    i: usize,
    n: usize,
    (x0, x1): (f64, f64),
) -> Vec<(f64, f64)> {
    let points: usize = runs.iter().map(Vec::len).sum();
    if points <= EVERY_POINT {
        return runs.iter().flatten().copied().collect();
    }
    let spacing = (x1 - x0) / MARKERS as f64;
    let phase = (i as f64 + 0.5) / n.max(1) as f64;
    (0..MARKERS)
        .filter_map(|k| {
            let x = x0 + (k as f64 + phase) * spacing;
            runs.iter().find_map(|r| {
                r.windows(2).find_map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
                    (lo <= x && x <= hi).then(|| {
                        let f = if hi > lo {
                            (x - a.0) / (b.0 - a.0)
                        } else {
                            0.0
                        };
                        (x, a.1 + f * (b.1 - a.1))
                    })
                })
            })
        })
        .collect()
}

/// Draw a hollow marker of `shape` centred at `p`.
fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shape: Shape,
    p: (f64, f64),
    colour: RGBColor,
) -> Result<(), String> {
    let (x, y) = (p.0.round() as i32, p.1.round() as i32);
    let style = colour.stroke_width(2);
    let r = 5;
    let closed = |pts: Vec<(i32, i32)>| {
        let mut v = pts.clone();
        v.push(pts[0]);
        PathElement::new(v, style)
    };
    match shape {
        Shape::Circle => root.draw(&Circle::new((x, y), r, style)),
        Shape::Square => root.draw(&closed(vec![
            (x - r + 1, y - r + 1),
            (x + r - 1, y - r + 1),
            (x + r - 1, y + r - 1),
            (x - r + 1, y + r - 1),
        ])),
        Shape::TriangleUp => root.draw(&closed(vec![
            (x, y - r - 1),
            (x + r, y + r - 1),
            (x - r, y + r - 1),
        ])),
        Shape::TriangleDown => root.draw(&closed(vec![
            (x, y + r + 1),
            (x + r, y - r + 1),
            (x - r, y - r + 1),
        ])),
        Shape::Diamond => root.draw(&closed(vec![
            (x, y - r - 1),
            (x + r + 1, y),
            (x, y + r + 1),
            (x - r - 1, y),
        ])),
        Shape::Cross => {
            root.draw(&PathElement::new(
                vec![(x - r, y - r), (x + r, y + r)],
                style,
            ))
            .map_err(err)?;
            root.draw(&PathElement::new(
                vec![(x - r, y + r), (x + r, y - r)],
                style,
            ))
        }
    }
    .map_err(err)
}

/// Draw the polyline `path` (pixels) with a dash `pattern` in `style`.
fn draw_dashed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    path: &[(f64, f64)],
    pattern: &[f64],
    style: ShapeStyle,
) -> Result<(), String> {
    for piece in dash(path, pattern) {
        let px: Vec<(i32, i32)> = piece
            .iter()
            .map(|p| (p.0.round() as i32, p.1.round() as i32))
            .collect();
        root.draw(&PathElement::new(px, style)).map_err(err)?;
    }
    Ok(())
}

/// Legend geometry (px): padding, row height, sample line length, gap before the text, text
/// size, margin from the plotting area's edge.
const LEGEND: (i32, i32, i32, i32, f64, i32) = (10, 26, 46, 10, 18.0, 14);

impl Figure for LineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let note = &self.chart.note;
        let layout = Layout::chart(usize::from(!note.is_empty()));
        let mut ch = layout.build(root, &self.x, &self.y)?;
        let plot = PlotArea::of(root, &ch);
        let captions = Captions {
            title: &self.chart.title,
            notes: vec![note],
            x_label: &self.chart.x_label,
            y_label: &self.chart.y_label,
        };
        captions.draw(root, &plot, &layout)?;
        self.draw_zero_line(&mut ch)?;
        self.draw_series(root, &ch, &plot)?;
        outline(root, &plot)?;
        self.draw_markers(root, &mut ch, &plot)?;
        if !self.chart.series.is_empty() {
            self.draw_legend(root, &plot)?;
        }
        Ok(())
    }
}

impl LineFigure<'_> {
    /// A zero line when the y range straddles zero.
    fn draw_zero_line<DB: DrawingBackend>(&self, ch: &mut Chart<'_, DB>) -> Result<(), String> {
        let (x, y) = (&self.x, &self.y);
        if y.lo < 0.0 && y.hi > 0.0 {
            ch.draw_series(LineSeries::new(
                [(x.lo, 0.0), (x.hi, 0.0)],
                BLACK.mix(0.35).stroke_width(1),
            ))
            .map_err(err)?;
        }
        Ok(())
    }

    /// Each series in its colour, dash pattern and marker shape, so that curves lying on top
    /// of each other all stay visible (the later one's gaps and markers show the earlier).
    fn draw_series<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ch: &Chart<'_, DB>,
        plot: &PlotArea,
    ) -> Result<(), String> {
        let n = self.chart.series.len();
        let to_px = |p: &(f64, f64)| {
            let (a, b) = ch.backend_coord(p);
            (f64::from(a), f64::from(b))
        };
        let xs = (f64::from(plot.x.start), f64::from(plot.x.end));
        for (i, (s, runs)) in self.chart.series.iter().zip(&self.runs).enumerate() {
            let style = series_colour(i).stroke_width(2);
            let px: Vec<Vec<(f64, f64)>> =
                runs.iter().map(|r| r.iter().map(to_px).collect()).collect();
            if s.points_only {
                for &p in px.iter().flatten() {
                    draw_marker(root, shape(i), p, series_colour(i))?;
                }
                continue;
            }
            for run in &px {
                draw_dashed(root, run, dash_pattern(i, s.dashed), style)?;
            }
            for p in marker_points(&px, i, n, xs) {
                draw_marker(root, shape(i), p, series_colour(i))?;
            }
        }
        Ok(())
    }

    /// The vertical markers: dashed lines, their labels at the top (left of the line near the
    /// right edge; staggered down when two are close).
    fn draw_markers<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ch: &mut Chart<'_, DB>,
        plot: &PlotArea,
    ) -> Result<(), String> {
        let y = &self.y;
        let marker_style = BLACK.mix(0.75).stroke_width(2);
        for (mx, _) in &self.markers {
            ch.draw_series(DashedLineSeries::new(
                vec![(*mx, y.lo), (*mx, y.hi)],
                10,
                7,
                marker_style,
            ))
            .map_err(err)?;
        }
        let size = 19.0;
        let mut placed: Vec<(i32, i32, i32)> = Vec::new(); // (x0, x1, row)
        let mut sorted: Vec<&(f64, &str)> = self.markers.iter().collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (mx, label) in sorted {
            let (w, h) = (rich::width(root, label, size)?, size as i32);
            let (px, _) = ch.backend_coord(&(*mx, y.hi));
            let x0 = if px + 8 + w > plot.x.end - 4 {
                px - 8 - w
            } else {
                px + 8
            };
            let mut row = 0;
            while placed
                .iter()
                .any(|&(a, b, r)| r == row && x0 < b + 10 && x0 + w + 10 > a)
            {
                row += 1;
            }
            placed.push((x0, x0 + w, row));
            let top = plot.y.start + 8 + row * (h + 12);
            root.draw(&Rectangle::new(
                [(x0 - 3, top - 2), (x0 + w + 3, top + h + 6)],
                WHITE.mix(0.85).filled(),
            ))
            .map_err(err)?;
            Label::new(label, (x0, top), size)
                .anchor(HPos::Left, VPos::Top)
                .draw(root)?;
        }
        Ok(())
    }
}

impl LineFigure<'_> {
    /// The legend: a box in the emptiest corner, a row per drawn series with its line
    /// (colour, dashes), its marker and its label (markup).
    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        plot: &PlotArea,
    ) -> Result<(), String> {
        let (px, py) = (&plot.x, &plot.y);
        let (pad, row, sample, gap, size, margin) = LEGEND;
        // Series with nothing drawn (every point missing) get no legend row.
        let shown: Vec<(usize, &crate::chart::Series)> = self
            .chart
            .series
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.runs[*i].is_empty())
            .collect();
        if shown.is_empty() {
            return Ok(());
        }
        let n = shown.len() as i32;
        let mut longest = 0;
        for (_, s) in &shown {
            longest = longest.max(rich::width(root, &s.label, size)?);
        }
        let (w, h) = (pad + sample + gap + longest + pad, pad + n * row + pad / 2);
        let (aw, ah) = (f64::from(px.end - px.start), f64::from(py.end - py.start));
        let pos = self.legend_position(f64::from(w + margin) / aw, f64::from(h + margin) / ah);
        let (right, upper) = match pos {
            SeriesLabelPosition::UpperLeft => (false, true),
            SeriesLabelPosition::LowerRight => (true, false),
            SeriesLabelPosition::LowerLeft => (false, false),
            _ => (true, true),
        };
        let x0 = if right {
            px.end - margin - w
        } else {
            px.start + margin
        };
        let y0 = if upper {
            py.start + margin
        } else {
            py.end - margin - h
        };
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            WHITE.mix(0.9).filled(),
        ))
        .map_err(err)?;
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            BLACK.mix(0.5),
        ))
        .map_err(err)?;
        for (r, &(i, s)) in shown.iter().enumerate() {
            let cy = y0 + pad + r as i32 * row + row / 2 - 2;
            let (a, b) = (f64::from(x0 + pad), f64::from(x0 + pad + sample));
            let colour = series_colour(i);
            if !s.points_only {
                draw_dashed(
                    root,
                    &[(a, f64::from(cy)), (b, f64::from(cy))],
                    dash_pattern(i, s.dashed),
                    colour.stroke_width(2),
                )?;
            }
            draw_marker(root, shape(i), ((a + b) / 2.0, f64::from(cy)), colour)?;
            Label::new(&s.label, (x0 + pad + sample + gap, cy), size)
                .anchor(HPos::Left, VPos::Center)
                .draw(root)?;
        }
        Ok(())
    }
}
