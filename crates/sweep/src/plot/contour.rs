//! Filled contour maps: bands between levels in viridis colours, iso-lines with their level
//! written on them (a label per long enough line, placed so labels do not overlap), a colour
//! bar with the levels and `z_label`, linear or log axes. Cells with a NaN corner stay blank.
//!
//! On a log axis the grid is interpolated in log10 of the coordinate (a log-spaced grid is
//! uniform there), and everything is drawn in those coordinates with ticks at 1, 2, 5 x 10^k.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::marching::{band_polygons, isolines};
use super::render::{self, err, text, viridis, Figure};
use super::ticks::{multiples, nice_step, nice_step_near, Axis, Format};
use super::ContourMap;
use crate::error::PlotError;

const SIZE: (u32, u32) = (1100, 800);

type Polyline = Vec<(f64, f64)>;

struct ContourFigure<'a> {
    map: &'a ContourMap,
    /// Grid coordinates in axis space.
    gx: Vec<f64>,
    gy: Vec<f64>,
    x: Axis,
    y: Axis,
    zmin: f64,
    zmax: f64,
    /// Sorted levels strictly inside (zmin, zmax) (the ones that cut the field).
    levels: Vec<f64>,
    format: Format,
}

/// About ten nice levels over `[lo, hi]` (the nice step giving the count nearest 10), and
/// their step.
pub(crate) fn nice_levels(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return (Vec::new(), 1.0);
    }
    let step = nice_step_near(hi - lo, 10);
    let levels = multiples(lo, hi, step)
        .into_iter()
        .filter(|&l| l > lo && l < hi)
        .collect();
    (levels, step)
}

pub(crate) fn draw(map: &ContourMap, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let bad = |reason: String| PlotError::NoData {
        path: stem.to_path_buf(),
        reason,
    };
    let gx: Vec<f64> = map.x.iter().map(|&v| Axis::fwd(map.log_x, v)).collect();
    let gy: Vec<f64> = map.y.iter().map(|&v| Axis::fwd(map.log_y, v)).collect();
    if gx.len() < 2 || gy.len() < 2 || gx.iter().chain(&gy).any(|v| !v.is_finite()) {
        return Err(bad(format!(
            "`{}` needs at least 2 x 2 grid values, finite (and > 0 on a log axis)",
            map.title
        )));
    }
    if map.z.len() != gy.len() || map.z.iter().any(|r| r.len() != gx.len()) {
        return Err(bad(format!(
            "`{}`: z must have {} rows of {} values",
            map.title,
            gy.len(),
            gx.len()
        )));
    }
    let finite = map.z.iter().flatten().copied().filter(|v| v.is_finite());
    let (zmin, zmax) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if zmin > zmax {
        return Err(bad(format!("`{}`: every z value is missing", map.title)));
    }
    let (levels, step) = match &map.levels {
        None => nice_levels(zmin, zmax),
        Some(given) => {
            let mut l: Vec<f64> = given.iter().copied().filter(|v| v.is_finite()).collect();
            l.sort_by(f64::total_cmp);
            l.dedup();
            let step = l
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min);
            let step = if step.is_finite() {
                step
            } else {
                nice_step(zmax - zmin, 10)
            };
            (
                l.into_iter().filter(|&v| v > zmin && v < zmax).collect(),
                step,
            )
        }
    };
    let range = |g: &[f64]| (g[0].min(g[g.len() - 1]), g[0].max(g[g.len() - 1]));
    let ((xlo, xhi), (ylo, yhi)) = (range(&gx), range(&gy));
    let fig = ContourFigure {
        map,
        x: Axis::new(map.log_x, xlo, xhi, 0.0, 8),
        y: Axis::new(map.log_y, ylo, yhi, 0.0, 8),
        gx,
        gy,
        zmin,
        zmax,
        levels,
        format: Format::new(step, zmin.abs().max(zmax.abs())),
    };
    render::write(&fig, stem)
}

impl ContourFigure<'_> {
    /// Colour of band `i` of `n`.
    fn band_colour(i: usize, n: usize) -> RGBColor {
        if n <= 1 {
            viridis(0.5)
        } else {
            viridis(i as f64 / (n - 1) as f64)
        }
    }
}

impl Figure for ContourFigure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (x, y) = (&self.x, &self.y);
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w as i32 - 190);
        let mut ch = ChartBuilder::on(&main)
            .caption(&self.map.title, text(26.0))
            .margin_top(12)
            .margin_left(16)
            .margin_right(24)
            .margin_bottom(12)
            .x_label_area_size(64)
            .y_label_area_size(96)
            .build_cartesian_2d(x.clone(), y.clone())
            .map_err(err)?;
        ch.configure_mesh()
            .x_desc(self.map.x_label.as_str())
            .y_desc(self.map.y_label.as_str())
            .x_label_formatter(&|v| x.label(*v))
            .y_label_formatter(&|v| y.label(*v))
            .axis_desc_style(text(22.0))
            .label_style(text(18.0))
            .disable_mesh()
            .draw()
            .map_err(err)?;

        // Filled bands.
        let z = &self.map.z;
        let bands = band_polygons(&self.gx, &self.gy, z, &self.levels);
        let nb = bands.len();
        for (i, polys) in bands.into_iter().enumerate() {
            let colour = Self::band_colour(i, nb);
            // Every piece also gets an outline in its colour: the rasteriser can leave the
            // last pixel row of a thin polygon empty, and SVG viewers show hairline seams
            // between anti-aliased neighbours.
            for p in polys {
                let mut outline = p.clone();
                outline.push(p[0]);
                ch.draw_series(std::iter::once(PathElement::new(outline, colour)))
                    .map_err(err)?;
                ch.draw_series(std::iter::once(Polygon::new(p, colour.filled())))
                    .map_err(err)?;
            }
        }

        // Iso-lines, then their labels (so no line crosses a label).
        let line_style = BLACK.mix(0.7).stroke_width(1);
        let lines: Vec<(f64, Vec<Polyline>)> = self
            .levels
            .iter()
            .map(|&l| (l, isolines(&self.gx, &self.gy, z, l)))
            .collect();
        for (_, ls) in &lines {
            for l in ls {
                ch.draw_series(std::iter::once(PathElement::new(l.clone(), line_style)))
                    .map_err(err)?;
            }
        }
        let (px_range, py_range) = ch.plotting_area().get_pixel_range();
        let font = text(16.0);
        let mut boxes: Vec<(i32, i32, i32, i32)> = Vec::new();
        for (li, (level, ls)) in lines.iter().enumerate() {
            let label = self.format.text(*level);
            // Neighbouring levels put their labels at different places along their lines,
            // so that near-parallel lines do not get a row of labels.
            let stagger = 0.24 * ((li % 3) as f64 - 1.0);
            let (tw, th) = main.estimate_text_size(&label, &font).map_err(err)?;
            let (tw, th) = (tw as i32 + 6, th as i32 + 4);
            for l in ls {
                let px: Vec<(i32, i32)> = l.iter().map(|p| ch.backend_coord(p)).collect();
                let mut cum = vec![0.0f64];
                for w in px.windows(2) {
                    let d = f64::from(w[1].0 - w[0].0).hypot(f64::from(w[1].1 - w[0].1));
                    cum.push(cum.last().unwrap() + d);
                }
                let len = *cum.last().unwrap();
                if len < 2.5 * f64::from(tw) {
                    continue;
                }
                // Try positions along the line, near the (staggered) middle first.
                let n_labels = if len > 700.0 { 2 } else { 1 };
                let targets: Vec<f64> = (0..n_labels)
                    .map(|k| (k as f64 + 0.5 + stagger) / n_labels as f64)
                    .collect();
                for t in targets {
                    let candidates = [t, t - 0.15, t + 0.15, t - 0.3, t + 0.3];
                    for f in candidates.into_iter().filter(|f| (0.05..=0.95).contains(f)) {
                        let s = f * len;
                        let k = cum.partition_point(|&c| c < s).min(px.len() - 1);
                        let (cx, cy) = px[k];
                        let b = (cx - tw / 2, cy - th / 2, cx + tw / 2, cy + th / 2);
                        let inside = b.0 > px_range.start
                            && b.2 < px_range.end
                            && b.1 > py_range.start
                            && b.3 < py_range.end;
                        let free = boxes.iter().all(|o| {
                            b.2 + 4 < o.0 || o.2 + 4 < b.0 || b.3 + 4 < o.1 || o.3 + 4 < b.1
                        });
                        if inside && free {
                            boxes.push(b);
                            root.draw(&Rectangle::new(
                                [(b.0, b.1), (b.2, b.3)],
                                WHITE.mix(0.8).filled(),
                            ))
                            .map_err(err)?;
                            root.draw(&Text::new(
                                label.clone(),
                                (cx, cy),
                                font.clone().pos(Pos::new(HPos::Center, VPos::Center)),
                            ))
                            .map_err(err)?;
                            break;
                        }
                    }
                }
            }
        }

        // A frame around the map, and a note when cells are blank.
        main.draw(&Rectangle::new(
            [
                (px_range.start - 1, py_range.start - 1),
                (px_range.end, py_range.end),
            ],
            BLACK.mix(0.8),
        ))
        .map_err(err)?;
        if z.iter().flatten().any(|v| !v.is_finite()) {
            root.draw(&Text::new(
                "blank: missing points",
                (px_range.end - 4, py_range.end + 44),
                text(15.0).pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(err)?;
        }

        // Colour bar, aligned with the plotting area: band boundaries proportional to z.
        let (bx0, _) = bar.get_base_pixel();
        let (x0, x1) = (bx0 + 14, bx0 + 44);
        let (top, bottom) = (py_range.start, py_range.end);
        let (zlo, zhi) = if self.zmax > self.zmin {
            (self.zmin, self.zmax)
        } else {
            (self.zmin - 0.5, self.zmax + 0.5)
        };
        let py =
            |v: f64| bottom - ((v - zlo) / (zhi - zlo) * f64::from(bottom - top)).round() as i32;
        let mut bounds = vec![zlo];
        bounds.extend(&self.levels);
        bounds.push(zhi);
        for i in 0..bounds.len() - 1 {
            root.draw(&Rectangle::new(
                [(x0, py(bounds[i + 1])), (x1, py(bounds[i]))],
                Self::band_colour(i, nb).filled(),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.mix(0.8)))
            .map_err(err)?;
        // Labels at the levels (every k-th if they would crowd), and the range ends.
        let tick_font = text(16.0);
        let ticks: Vec<f64> = if self.levels.is_empty() {
            vec![zlo, zhi]
        } else {
            self.levels.clone()
        };
        let spacing = if ticks.len() > 1 {
            (py(ticks[0]) - py(ticks[1])).abs().max(1)
        } else {
            100
        };
        let every = (22 / spacing + 1) as usize;
        for (k, &t) in ticks.iter().enumerate() {
            if k % every != 0 {
                continue;
            }
            let yy = py(t);
            root.draw(&PathElement::new(vec![(x1, yy), (x1 + 6, yy)], BLACK))
                .map_err(err)?;
            root.draw(&Text::new(
                self.format.text(t),
                (x1 + 9, yy),
                tick_font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
        }
        let label_x = bx0 + 150;
        root.draw(&Text::new(
            self.map.z_label.clone(),
            (label_x, (top + bottom) / 2),
            text(20.0)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(err)?;
        Ok(())
    }
}
