//! Line charts: several series in distinct colours (dashed where asked), a legend placed in
//! the emptiest corner, vertical dashed markers with their labels, linear or log x.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::render::{self, err, series_colour, text, Figure};
use super::ticks::Axis;
use super::LineChart;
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
    /// The legend corner that hides the least: the one whose box (sized from the labels)
    /// covers the fewest samples of the curves (each segment sampled every 1/400 of the x
    /// range, so a line crossing the box counts even without a data point in it) and no
    /// marker label.
    fn legend_position(&self) -> SeriesLabelPosition {
        let n = self.chart.series.len() as f64;
        let longest = self
            .chart
            .series
            .iter()
            .map(|s| s.label.chars().count())
            .max()
            .unwrap_or(0) as f64;
        // Plotting area ~ 830 x 560 px; legend rows ~ 24 px, text ~ 9.5 px a character, plus
        // the sample line, padding and the 14 px margin.
        let w = ((longest * 9.5 + 90.0) / 830.0).min(0.9);
        let h = ((n * 24.0 + 40.0) / 560.0).min(0.9);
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

impl Figure for LineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (x, y) = (&self.x, &self.y);
        let mut ch = ChartBuilder::on(root)
            .caption(&self.chart.title, text(26.0))
            .margin_top(12)
            .margin_left(16)
            .margin_right(36)
            .margin_bottom(12)
            .x_label_area_size(64)
            .y_label_area_size(104)
            .build_cartesian_2d(x.clone(), y.clone())
            .map_err(err)?;
        ch.configure_mesh()
            .x_desc(self.chart.x_label.as_str())
            .y_desc(self.chart.y_label.as_str())
            .x_label_formatter(&|v| x.label(*v))
            .y_label_formatter(&|v| y.label(*v))
            .axis_desc_style(text(22.0))
            .label_style(text(18.0))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(TRANSPARENT)
            .axis_style(BLACK.mix(0.8))
            .draw()
            .map_err(err)?;

        // A zero line when the range straddles zero.
        if y.lo < 0.0 && y.hi > 0.0 {
            ch.draw_series(LineSeries::new(
                [(x.lo, 0.0), (x.hi, 0.0)],
                BLACK.mix(0.35).stroke_width(1),
            ))
            .map_err(err)?;
        }

        for (i, (s, runs)) in self.chart.series.iter().zip(&self.runs).enumerate() {
            // Earlier series are drawn wider (up to 4 px), so a curve that another one covers
            // exactly still shows as a border around it.
            let colour = series_colour(i);
            let n = self.chart.series.len();
            let style = colour.stroke_width(2 + (n - 1 - i).min(2) as u32);
            let dashed = s.dashed;
            for (k, run) in runs.iter().enumerate() {
                let anno = if dashed {
                    ch.draw_series(DashedLineSeries::new(run.clone(), 12, 8, style))
                        .map_err(err)?
                } else {
                    ch.draw_series(LineSeries::new(run.iter().copied(), style))
                        .map_err(err)?
                };
                if k == 0 {
                    anno.label(s.label.as_str()).legend(move |(lx, ly)| {
                        let gap = if dashed { 6 } else { 0 };
                        EmptyElement::at((lx, ly))
                            + PathElement::new(vec![(0, 0), (12 - gap / 2, 0)], style)
                            + PathElement::new(vec![(12 + gap / 2, 0), (28, 0)], style)
                    });
                }
            }
        }

        let (px_range, py_range) = ch.plotting_area().get_pixel_range();
        root.draw(&Rectangle::new(
            [
                (px_range.start - 1, py_range.start - 1),
                (px_range.end, py_range.end),
            ],
            BLACK.mix(0.8),
        ))
        .map_err(err)?;

        // Markers: dashed vertical lines, labels at the top (left of the line near the right
        // edge; staggered down when two are close).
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
        let font = text(19.0);
        let mut placed: Vec<(i32, i32, i32)> = Vec::new(); // (x0, x1, row)
        let mut sorted: Vec<&(f64, &str)> = self.markers.iter().collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (mx, label) in sorted {
            let (w, h) = root.estimate_text_size(label, &font).map_err(err)?;
            let (w, h) = (w as i32, h as i32);
            let (px, _) = ch.backend_coord(&(*mx, y.hi));
            let x0 = if px + 8 + w > px_range.end - 4 {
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
            let top = py_range.start + 8 + row * (h + 10);
            root.draw(&Rectangle::new(
                [(x0 - 3, top - 2), (x0 + w + 3, top + h + 4)],
                WHITE.mix(0.85).filled(),
            ))
            .map_err(err)?;
            root.draw(&Text::new(label.to_string(), (x0, top), font.clone()))
                .map_err(err)?;
        }

        if !self.chart.series.is_empty() {
            ch.configure_series_labels()
                .position(self.legend_position())
                .margin(14)
                .legend_area_size(36)
                .label_font(text(18.0))
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK.mix(0.5))
                .draw()
                .map_err(err)?;
        }
        Ok(())
    }
}
