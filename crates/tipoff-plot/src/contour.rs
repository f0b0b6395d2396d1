//! Filled contour maps: bands between levels in viridis colours, iso-lines with their level
//! written on them (a label per long enough line, placed so labels do not overlap), a colour
//! bar with the levels and `z_label`, linear or log axes. Cells with a NaN corner stay blank.
//!
//! The colour bar gives every band the same height and writes the levels at the band
//! boundaries, evenly spaced (as matplotlib's contourf colour bars do): levels chosen finer
//! over part of the range (Fig. 17) stay readable instead of crowding at one end.
//!
//! On a log axis the grid is interpolated in log10 of the coordinate (a log-spaced grid is
//! uniform there), and everything is drawn in those coordinates with ticks at 1, 2, 5 x 10^k.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::chart::ContourMap;
use super::format::Fixed;
use super::frame::{outline, Captions, Chart, Layout, PlotArea};
use super::marching::{band_polygons, isolines};
use super::render::{self, Figure};
use super::rich::Label;
use super::style::{err, text, viridis};
use super::ticks::{multiples, nice_step, nice_step_near, Axis};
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
    format: Fixed,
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
    let shaped = |z: &[Vec<f64>]| z.len() == gy.len() && z.iter().all(|r| r.len() == gx.len());
    if !shaped(&map.z) || !map.limits.iter().all(|l| shaped(&l.z)) {
        return Err(bad(format!(
            "`{}`: z (and every limit's z) must have {} rows of {} values",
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
        format: Fixed::new(step, zmin.abs().max(zmax.abs())),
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
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w as i32 - BAR_WIDTH);
        // No grid (the bands fill the area), and less room on the right: the colour bar follows.
        let notes: Vec<String> = self
            .map
            .limits
            .iter()
            .map(|l| format!("hatched, beyond the red line: {}", l.label))
            .collect();
        let layout = Layout {
            right: 24,
            grid: false,
            ..Layout::chart(notes.len())
        };
        let mut ch = layout.build(&main, &self.x, &self.y)?;
        let plot = PlotArea::of(&main, &ch);
        let captions = Captions {
            title: &self.map.title,
            notes: notes.iter().map(String::as_str).collect(),
            x_label: &self.map.x_label,
            y_label: &self.map.y_label,
        };
        captions.draw(&main, &plot, &layout)?;
        self.draw_bands(&mut ch)?;
        let lines = self.draw_isolines(&mut ch)?;
        self.draw_limits(root, &mut ch)?;
        self.label_isolines(root, &ch, &plot, &lines)?;
        outline(&main, &plot)?;
        if self.map.z.iter().flatten().any(|v| !v.is_finite()) {
            root.draw(&Text::new(
                "blank: no value",
                (plot.x.end - 4, plot.y.end + 44),
                text(15.0).pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(err)?;
        }
        self.draw_colour_bar(root, &bar, &plot)
    }
}

/// Width of the colour bar's area, right of the map (px).
const BAR_WIDTH: i32 = 190;

/// A label's box on the map: left, top, right, bottom (px).
type LabelBox = (i32, i32, i32, i32);

impl ContourFigure<'_> {
    /// The filled bands. Every piece also gets an outline in its colour: the rasteriser can
    /// leave the last pixel row of a thin polygon empty, and SVG viewers show hairline seams
    /// between anti-aliased neighbours.
    fn draw_bands<DB: DrawingBackend>(&self, ch: &mut Chart<'_, DB>) -> Result<(), String> {
        let bands = band_polygons(&self.gx, &self.gy, &self.map.z, &self.levels);
        let nb = bands.len();
        for (i, polys) in bands.into_iter().enumerate() {
            let colour = Self::band_colour(i, nb);
            for p in polys {
                let mut outline = p.clone();
                outline.push(p[0]);
                ch.draw_series(std::iter::once(PathElement::new(outline, colour)))
                    .map_err(err)?;
                ch.draw_series(std::iter::once(Polygon::new(p, colour.filled())))
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    /// Each limit: the region beyond it hatched (the bands below `min` and above `max` of the
    /// limited quantity), and its boundary as a thick red line.
    fn draw_limits<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ch: &mut Chart<'_, DB>,
    ) -> Result<(), String> {
        let hatch = RGBColor(40, 40, 40).stroke_width(1);
        let red = RGBColor(200, 20, 20).stroke_width(3);
        for l in &self.map.limits {
            let bounds: Vec<f64> = [l.min, l.max].into_iter().flatten().collect();
            let bands = band_polygons(&self.gx, &self.gy, &l.z, &bounds);
            let beyond = |i: usize| match (l.min.is_some(), l.max.is_some()) {
                (true, true) => i != 1,
                (true, false) => i == 0,
                (false, _) => i == 1,
            };
            for (i, polys) in bands.into_iter().enumerate() {
                if !beyond(i) {
                    continue;
                }
                for p in polys {
                    let px: Vec<(f64, f64)> = p
                        .iter()
                        .map(|q| {
                            let (x, y) = ch.backend_coord(q);
                            (x as f64, y as f64)
                        })
                        .collect();
                    for (a, b) in hatch_segments(&px, HATCH_SPACING) {
                        root.draw(&PathElement::new(vec![a, b], hatch))
                            .map_err(err)?;
                    }
                }
            }
            for b in bounds {
                for line in isolines(&self.gx, &self.gy, &l.z, b) {
                    ch.draw_series(std::iter::once(PathElement::new(line, red)))
                        .map_err(err)?;
                }
            }
        }
        Ok(())
    }

    /// The iso-lines of every level (their labels come after, so no line crosses a label);
    /// returns them, per level.
    fn draw_isolines<DB: DrawingBackend>(
        &self,
        ch: &mut Chart<'_, DB>,
    ) -> Result<Vec<(f64, Vec<Polyline>)>, String> {
        let line_style = BLACK.mix(0.7).stroke_width(1);
        let lines: Vec<(f64, Vec<Polyline>)> = self
            .levels
            .iter()
            .map(|&l| (l, isolines(&self.gx, &self.gy, &self.map.z, l)))
            .collect();
        for (_, ls) in &lines {
            for l in ls {
                ch.draw_series(std::iter::once(PathElement::new(l.clone(), line_style)))
                    .map_err(err)?;
            }
        }
        Ok(lines)
    }

    /// Each iso-line long enough gets its level written on it, on a light box, where no other
    /// label is.
    fn label_isolines<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ch: &Chart<'_, DB>,
        plot: &PlotArea,
        lines: &[(f64, Vec<Polyline>)],
    ) -> Result<(), String> {
        let font = text(16.0);
        let mut boxes: Vec<LabelBox> = Vec::new();
        for (li, (level, ls)) in lines.iter().enumerate() {
            let label = self.format.text(*level);
            // Neighbouring levels put their labels at different places along their lines,
            // so that near-parallel lines do not get a row of labels.
            let stagger = 0.24 * ((li % 3) as f64 - 1.0);
            let (tw, th) = root.estimate_text_size(&label, &font).map_err(err)?;
            let size = (tw as i32 + 6, th as i32 + 4);
            let mut placed = 0;
            for l in ls {
                if placed >= MAX_LABELS_PER_LEVEL {
                    break;
                }
                let px: Vec<(i32, i32)> = l.iter().map(|p| ch.backend_coord(p)).collect();
                let mut spots = label_spots(&px, size, stagger, plot, &mut boxes);
                // Labels past the cap are not drawn, and their boxes free their place.
                let keep = spots.len().min(MAX_LABELS_PER_LEVEL - placed);
                boxes.truncate(boxes.len() - (spots.len() - keep));
                spots.truncate(keep);
                placed += keep;
                for (cx, cy) in spots {
                    let (w, h) = (size.0 / 2, size.1 / 2);
                    root.draw(&Rectangle::new(
                        [(cx - w, cy - h), (cx + w, cy + h)],
                        WHITE.mix(0.8).filled(),
                    ))
                    .map_err(err)?;
                    root.draw(&Text::new(
                        label.clone(),
                        (cx, cy),
                        font.clone().pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(err)?;
                }
            }
        }
        Ok(())
    }

    /// The colour bar in `bar`, aligned with the plotting area: one equal step per band, the
    /// levels at the boundaries, `z_label` beside it.
    fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        bar: &DrawingArea<DB, Shift>,
        plot: &PlotArea,
    ) -> Result<(), String> {
        let (bx0, _) = bar.get_base_pixel();
        let (x0, x1) = (bx0 + 14, bx0 + 44);
        let (top, bottom) = (plot.y.start, plot.y.end);
        let nbands = self.levels.len() + 1;
        let edge = |i: usize| bar_edge(i, nbands, top, bottom);
        for i in 0..nbands {
            root.draw(&Rectangle::new(
                [(x0, edge(i + 1)), (x1, edge(i))],
                Self::band_colour(i, nbands).filled(),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.mix(0.8)))
            .map_err(err)?;
        let tick_font = text(16.0);
        let range = (self.zmin, self.zmax);
        for (yy, label) in bar_ticks(&self.levels, range, top, bottom, &self.format) {
            root.draw(&PathElement::new(vec![(x1, yy), (x1 + 6, yy)], BLACK))
                .map_err(err)?;
            root.draw(&Text::new(
                label,
                (x1 + 9, yy),
                tick_font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
        }
        Label::new(&self.map.z_label, (bx0 + 150, (top + bottom) / 2), 20.0)
            .rotated()
            .draw(root)
    }
}

/// The most labels one level gets over all its iso-lines, in the order marching squares
/// finds them: a level that breaks into many small loops (the zero of a difference map, as
/// resting minus captive shoes) would otherwise write its value on each of them.
const MAX_LABELS_PER_LEVEL: usize = 3;

/// Where the labels of one iso-line (`px`, pixels) go: one, or two on a line longer than
/// 700 px, near the (staggered) middle first, then at 15 % and 30 % of the length either side;
/// each box of `size` inside the plotting area and clear of the `boxes` already placed (to
/// which it is added). A line shorter than 2.5 labels gets none.
fn label_spots(
    px: &[(i32, i32)],
    (tw, th): (i32, i32),
    stagger: f64,
    plot: &PlotArea,
    boxes: &mut Vec<LabelBox>,
) -> Vec<(i32, i32)> {
    let mut cum = vec![0.0f64];
    for w in px.windows(2) {
        let d = f64::from(w[1].0 - w[0].0).hypot(f64::from(w[1].1 - w[0].1));
        cum.push(cum.last().unwrap() + d);
    }
    let len = *cum.last().unwrap();
    if len < 2.5 * f64::from(tw) {
        return Vec::new();
    }
    let n_labels = if len > 700.0 { 2 } else { 1 };
    let mut spots = Vec::new();
    for k in 0..n_labels {
        let t = (k as f64 + 0.5 + stagger) / n_labels as f64;
        let candidates = [t, t - 0.15, t + 0.15, t - 0.3, t + 0.3];
        for f in candidates.into_iter().filter(|f| (0.05..=0.95).contains(f)) {
            let s = f * len;
            let k = cum.partition_point(|&c| c < s).min(px.len() - 1);
            let (cx, cy) = px[k];
            let b = (cx - tw / 2, cy - th / 2, cx + tw / 2, cy + th / 2);
            let inside =
                b.0 > plot.x.start && b.2 < plot.x.end && b.1 > plot.y.start && b.3 < plot.y.end;
            let free = boxes
                .iter()
                .all(|o| b.2 + 4 < o.0 || o.2 + 4 < b.0 || b.3 + 4 < o.1 || o.3 + 4 < b.1);
            if inside && free {
                boxes.push(b);
                spots.push((cx, cy));
                break;
            }
        }
    }
    spots
}

/// Pixels between the hatch lines of the region beyond a limit.
const HATCH_SPACING: f64 = 14.0;

/// The pieces of the 45-degree hatch lines `x + y = k spacing` (pixels) inside polygon `p`
/// (any simple polygon, even-odd rule), rounded to pixels. The lines are the same for every
/// polygon, so the hatching runs on across the cells of a region.
pub(crate) fn hatch_segments(p: &[(f64, f64)], spacing: f64) -> Vec<((i32, i32), (i32, i32))> {
    let sums: Vec<f64> = p.iter().map(|q| q.0 + q.1).collect();
    let (lo, hi) = sums
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
            (a.min(s), b.max(s))
        });
    let mut out = Vec::new();
    if p.len() < 3 || !lo.is_finite() || !hi.is_finite() {
        return out;
    }
    let mut k = (lo / spacing).ceil();
    while k * spacing <= hi {
        let c = k * spacing;
        // Where the line crosses each edge (half-open in the sum, so a vertex on the line
        // counts once), by x.
        let mut xs: Vec<f64> = Vec::new();
        for i in 0..p.len() {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            let (fa, fb) = (sums[i] - c, sums[(i + 1) % p.len()] - c);
            if (fa < 0.0) != (fb < 0.0) {
                let t = fa / (fa - fb);
                xs.push(a.0 + t * (b.0 - a.0));
            }
        }
        xs.sort_by(f64::total_cmp);
        for w in xs.chunks_exact(2) {
            let at = |x: f64| (x.round() as i32, (c - x).round() as i32);
            // A line through a vertex alone crosses two edges at one point: no piece.
            if at(w[0]) != at(w[1]) {
                out.push((at(w[0]), at(w[1])));
            }
        }
        k += 1.0;
    }
    out
}

/// The pixel row of boundary `i` (0 = bottom) of `n` equal bands between `bottom` and `top`.
pub(crate) fn bar_edge(i: usize, n: usize, top: i32, bottom: i32) -> i32 {
    let f = i as f64 / n.max(1) as f64;
    bottom - (f * f64::from(bottom - top)).round() as i32
}

/// The colour bar's ticks `(pixel row, label)`: the levels at the boundaries of equal bands
/// (level `k` is boundary `k + 1`, the ends being the field's range); every k-th level when
/// they would come closer than 22 px. Without levels (a constant field): its value, centred.
pub(crate) fn bar_ticks(
    levels: &[f64],
    (zmin, zmax): (f64, f64),
    top: i32,
    bottom: i32,
    format: &Fixed,
) -> Vec<(i32, String)> {
    if levels.is_empty() {
        let v = if zmax > zmin {
            0.5 * (zmin + zmax)
        } else {
            zmin
        };
        return vec![((top + bottom) / 2, format.text(v))];
    }
    let n = levels.len() + 1;
    let spacing = (f64::from(bottom - top) / n as f64).max(1.0);
    let every = (22.0 / spacing).ceil().max(1.0) as usize;
    levels
        .iter()
        .enumerate()
        .filter(|(k, _)| k % every == 0)
        .map(|(k, &l)| (bar_edge(k + 1, n, top, bottom), format.text(l)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fig. 17's levels: fine steps over the flat part of the field, coarse ones elsewhere.
    /// Drawn in proportion to z, -2.45 .. -2.25 would fall within 60 of 640 px (13 px apart,
    /// labels on top of each other); on the bar they are as far apart as the others.
    #[test]
    fn colour_bar_ticks_are_evenly_spaced_whatever_the_levels() {
        let levels = [
            -2.45, -2.4, -2.35, -2.3, -2.25, -2.0, -1.75, -1.5, -1.25, -1.0, -0.75, -0.5, -0.25,
        ];
        let format = Fixed::new(0.05, 2.47);
        let (top, bottom) = (64, 704);
        let ticks = bar_ticks(&levels, (-2.47, -0.1), top, bottom, &format);
        assert_eq!(ticks.len(), levels.len(), "every level labelled: {ticks:?}");
        let labels: Vec<&str> = ticks.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(&labels[..3], ["-2.45", "-2.40", "-2.35"]);
        assert_eq!(labels[12], "-0.25");
        let gaps: Vec<i32> = ticks.windows(2).map(|w| w[0].0 - w[1].0).collect();
        let (lo, hi) = (gaps.iter().min().unwrap(), gaps.iter().max().unwrap());
        assert!(hi - lo <= 1 && *lo >= 22, "gaps {gaps:?}");
        // Increasing upwards, inside the bar, off its ends.
        assert!(ticks.iter().all(|t| t.0 > top && t.0 < bottom));
        assert!(ticks.windows(2).all(|w| w[1].0 < w[0].0));

        // Forty levels do not fit at 16 px each: every other one, still evenly spaced.
        let many: Vec<f64> = (1..=40).map(|k| f64::from(k) * 0.1).collect();
        let ticks = bar_ticks(&many, (0.0, 4.1), top, bottom, &Fixed::new(0.1, 4.1));
        assert_eq!(ticks.len(), 20);
        let gaps: Vec<i32> = ticks.windows(2).map(|w| w[0].0 - w[1].0).collect();
        assert!(gaps.iter().all(|&g| (30..=33).contains(&g)), "{gaps:?}");
        // A constant field: one tick, its value.
        let one = bar_ticks(&[], (1.5, 1.5), top, bottom, &Fixed::new(0.1, 1.5));
        assert_eq!(one, [(384, "1.5".to_string())]);
    }
}
