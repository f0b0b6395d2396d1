//! The charts of sampled studies: a histogram with percentiles and limits marked
//! ([`Histogram`]), one output against several inputs in panels ([`Scatter`]), and first-order
//! and total Sobol' indices with their intervals ([`IndexBars`]). Each is a [`Figure`] that
//! [`histogram`](crate::histogram), [`scatter_panels`](crate::scatter_panels) and [`index_bars`](crate::index_bars) write as SVG and PNG.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::frame::{legend, outline, title, Captions, Chart, Layout, PlotArea};
use super::render::Figure;
use super::rich::Label;
use super::style::{err, series_colour, text};
use super::ticks::Axis;

/// A histogram of one output: one or more samples (one outline each when several), vertical
/// markers (percentiles dashed grey, limits solid red), a note under the title.
pub struct Histogram {
    /// Title above the chart (markup).
    pub title: String,
    /// A line of smaller text under the title.
    pub note: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// `(legend label, values)`; one entry is drawn filled, several as outlines.
    pub samples: Vec<(String, Vec<f64>)>,
    /// `(label, x)`, dashed grey.
    pub percentiles: Vec<(String, f64)>,
    /// `(label, x)`, solid red.
    pub limits: Vec<(String, f64)>,
}

/// Scatter panels: one output against each input.
pub struct Scatter {
    /// Title above the panels (markup).
    pub title: String,
    /// Y axis label of every panel, with its unit.
    pub y_label: String,
    /// `(x label, points)`.
    pub panels: Vec<(String, Vec<(f64, f64)>)>,
}

/// First-order and total indices per parameter, with intervals.
pub struct IndexBars {
    /// Title above the chart (markup).
    pub title: String,
    /// A line of smaller text under the title.
    pub note: String,
    /// One per uncertain quantity.
    pub bars: Vec<Bar>,
}

/// Most launches a scatter panel draws: the first ones in sample order (the rows of every
/// design but Saltelli's are exchangeable, so the first 2000 are a fair subset), which keeps
/// an 11-panel SVG near 1.5 MB.
pub const SCATTER_POINTS: usize = 2000;

/// One quantity's bars: `(tick label, S1, S1 interval, ST, ST interval)`.
pub type Bar = (String, f64, (f64, f64), f64, (f64, f64));

/// Bins by the Freedman-Diaconis rule, `h = 2 IQR n^(-1/3)`, clamped to 10..=60 bins over
/// `[lo, hi]` (a sample with no spread gets 10).
fn bin_count(values: &[f64], lo: f64, hi: f64) -> usize {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| tipoff_stats::percentile(&v, p);
    let iqr = q(75.0) - q(25.0);
    let h = 2.0 * iqr / (v.len() as f64).cbrt();
    if h.is_nan() || h <= 0.0 || hi.is_nan() || hi <= lo {
        return 10;
    }
    (((hi - lo) / h).ceil() as usize).clamp(10, 60)
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A data range with some width: a sample with no spread (every value the same, e.g. an
/// east coordinate of a rail heading north) gets +-10 % of its value (+-1 at zero), as the
/// axis does (`ticks::Axis::new`), so its one bar is a tenth of the chart wide.
fn widened((lo, hi): (f64, f64)) -> (f64, f64) {
    if hi > lo {
        return (lo, hi);
    }
    let w = if lo != 0.0 { 0.1 * lo.abs() } else { 1.0 };
    (lo - w, hi + w)
}

/// Counts of `values` in `bins` equal bins over `[lo, hi]` (the top edge in the last bin).
fn histogram(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
    let mut c = vec![0; bins];
    let w = (hi - lo) / bins as f64;
    for &x in values {
        let i = if w > 0.0 {
            ((x - lo) / w).floor() as i64
        } else {
            0
        };
        c[i.clamp(0, bins as i64 - 1) as usize] += 1;
    }
    c
}

/// A histogram's geometry: the data range and its bins, the counts of every sample in them,
/// and the axes (the x axis also reaches the markers within a span of the data).
struct Bins {
    lo: f64,
    hi: f64,
    bins: usize,
    counts: Vec<Vec<usize>>,
    x: Axis,
    y: Axis,
}

impl Histogram {
    fn bins(&self) -> Result<Bins, String> {
        let all = || self.samples.iter().flat_map(|(_, v)| v.iter().copied());
        let (lo, hi) = widened(range(all()).ok_or("no values")?);
        let span = (hi - lo).max(lo.abs() * 1e-9).max(1e-300);
        // Markers within a span of the data widen the axis; farther ones are in the note.
        let near = |x: f64| x >= lo - span && x <= hi + span;
        let marks = self.percentiles.iter().chain(&self.limits).map(|m| m.1);
        let (xlo, xhi) = range(all().chain(marks.filter(|&x| near(x)))).expect("values");
        let bins = bin_count(&all().collect::<Vec<_>>(), lo, hi);
        let counts: Vec<Vec<usize>> = self
            .samples
            .iter()
            .map(|(_, v)| histogram(v, lo, hi, bins))
            .collect();
        let peak = counts.iter().flatten().copied().max().unwrap_or(1) as f64;
        Ok(Bins {
            lo,
            hi,
            bins,
            counts,
            x: Axis::new(false, xlo, xhi, 0.03, 8),
            y: Axis::new(false, 0.0, peak * 1.08, 0.0, 6),
        })
    }

    /// One sample: filled bars; several: an outline each, with a legend entry.
    fn draw_counts<DB: DrawingBackend>(
        &self,
        ch: &mut Chart<'_, DB>,
        b: &Bins,
    ) -> Result<(), String> {
        let w = (b.hi - b.lo) / b.bins as f64;
        let one = self.samples.len() == 1;
        for (k, ((label, _), c)) in self.samples.iter().zip(&b.counts).enumerate() {
            let colour = series_colour(k);
            if one {
                ch.draw_series(c.iter().enumerate().map(|(i, &n)| {
                    let x0 = b.lo + i as f64 * w;
                    Rectangle::new([(x0, 0.0), (x0 + w, n as f64)], colour.mix(0.55).filled())
                }))
                .map_err(err)?;
            } else {
                let mut outline = vec![(b.lo, 0.0)];
                for (i, &n) in c.iter().enumerate() {
                    let x0 = b.lo + i as f64 * w;
                    outline.extend([(x0, n as f64), (x0 + w, n as f64)]);
                }
                outline.push((b.hi, 0.0));
                ch.draw_series(LineSeries::new(outline, colour.stroke_width(2)))
                    .map_err(err)?
                    .label(label.as_str())
                    .legend(move |(lx, ly)| {
                        PathElement::new(vec![(lx, ly), (lx + 24, ly)], colour.stroke_width(3))
                    });
            }
        }
        Ok(())
    }

    /// The percentiles (dashed grey) and limits (solid red) on the axis, labelled at the top
    /// (staggered over four rows).
    fn draw_marks<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ch: &mut Chart<'_, DB>,
        b: &Bins,
    ) -> Result<(), String> {
        let (x, y) = (&b.x, &b.y);
        let grey = BLACK.mix(0.6).stroke_width(2);
        let red = RGBColor(200, 30, 30).stroke_width(3);
        let mut row = 0;
        for (marks, style, dashed) in [(&self.percentiles, grey, true), (&self.limits, red, false)]
        {
            for (label, mx) in marks.iter().filter(|m| m.1 >= x.lo && m.1 <= x.hi) {
                let line = vec![(*mx, 0.0), (*mx, y.hi)];
                if dashed {
                    ch.draw_series(DashedLineSeries::new(line, 9, 6, style))
                        .map_err(err)?;
                } else {
                    ch.draw_series(LineSeries::new(line, style)).map_err(err)?;
                }
                let (px, py) = ch.backend_coord(&(*mx, y.hi));
                let font = text(15.0).color(&style.color);
                root.draw(&Text::new(
                    label.clone(),
                    (px + 5, py + 6 + 18 * (row % 4)),
                    font,
                ))
                .map_err(err)?;
                row += 1;
            }
        }
        Ok(())
    }
}

impl Figure for Histogram {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let b = self.bins()?;
        // The note, one clause a line (`; ` separates them), under the title.
        let notes: Vec<&str> = self.note.split("; ").filter(|l| !l.is_empty()).collect();
        let layout = Layout::chart(notes.len());
        let mut ch = layout.build(root, &b.x, &b.y)?;
        let plot = PlotArea::of(root, &ch);
        let captions = Captions {
            title: &self.title,
            notes,
            x_label: &self.x_label,
            y_label: "launches per bin",
        };
        captions.draw(root, &plot, &layout)?;
        self.draw_counts(&mut ch, &b)?;
        self.draw_marks(root, &mut ch, &b)?;
        outline(root, &plot)?;
        if self.samples.len() > 1 {
            legend(&mut ch)?;
        }
        Ok(())
    }
}

impl Figure for Scatter {
    fn size(&self) -> (u32, u32) {
        (1400, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        title(root, &self.title)?;
        let body = root.margin(48, 0, 0, 0);
        let k = self.panels.len().max(1);
        let cols = (k as f64).sqrt().ceil() as usize;
        let rows = k.div_ceil(cols);
        let areas = body.split_evenly((rows, cols));
        let ys = self.panels.iter().flat_map(|(_, p)| p.iter().map(|q| q.1));
        let (ylo, yhi) = range(ys).ok_or("no values")?;
        let y = Axis::new(false, ylo, yhi, 0.05, 5);
        let layout = Layout::panel();
        for ((label, points), area) in self.panels.iter().zip(areas) {
            let Some((xlo, xhi)) = range(points.iter().map(|p| p.0)) else {
                continue;
            };
            let x = Axis::new(false, xlo, xhi, 0.05, 4);
            let mut ch = layout.build(&area, &x, &y)?;
            let dot = series_colour(0).mix(0.35).filled();
            ch.draw_series(points.iter().map(|&p| Circle::new(p, 1, dot)))
                .map_err(err)?;
            // The panel's texts on the whole figure (they reach beyond the panel's area); the
            // y label on the panels of the first column only.
            let plot = PlotArea::of(root, &ch);
            outline(root, &plot)?;
            let captions = Captions {
                x_label: label,
                y_label: if plot.x.start < 150 {
                    &self.y_label
                } else {
                    ""
                },
                ..Captions::default()
            };
            captions.draw(root, &plot, &layout)?;
        }
        Ok(())
    }
}

impl Figure for IndexBars {
    fn size(&self) -> (u32, u32) {
        (1100, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let ends = self
            .bars
            .iter()
            .flat_map(|b| [b.1, b.2 .0, b.2 .1, b.3, b.4 .0, b.4 .1]);
        let (lo, hi) = range(ends.chain([0.0, 1.0])).expect("finite");
        let y = Axis::new(false, lo.min(0.0), hi, 0.03, 6);
        let layout = Layout::chart(1);
        let mut ch = layout.build(root, &Axis::categories(self.bars.len()), &y)?;
        let plot = PlotArea::of(root, &ch);
        let captions = Captions {
            title: &self.title,
            notes: vec![&self.note],
            x_label: "uncertain quantity",
            y_label: "Sobol' index",
        };
        captions.draw(root, &plot, &layout)?;
        for (i, b) in self.bars.iter().enumerate() {
            let (px, _) = ch.backend_coord(&(i as f64, y.lo));
            Label::new(&b.0, (px, plot.y.end + 18), layout.ticks).draw(root)?;
        }
        self.draw_bars(&mut ch)?;
        outline(root, &plot)?;
        legend(&mut ch)
    }
}

impl IndexBars {
    /// The S1 and ST bars of every quantity side by side, each with its interval's whisker.
    fn draw_bars<DB: DrawingBackend>(&self, ch: &mut Chart<'_, DB>) -> Result<(), String> {
        let w = 0.36;
        for (k, label) in ["S1 (first order)", "ST (total)"].iter().enumerate() {
            let colour = series_colour(k);
            let off = if k == 0 { -w } else { 0.0 };
            ch.draw_series(self.bars.iter().enumerate().map(|(i, b)| {
                let v = if k == 0 { b.1 } else { b.3 };
                let x0 = i as f64 + off;
                Rectangle::new([(x0, 0.0), (x0 + w, v)], colour.mix(0.75).filled())
            }))
            .map_err(err)?
            .label(*label)
            .legend(move |(lx, ly)| {
                Rectangle::new([(lx, ly - 6), (lx + 18, ly + 6)], colour.mix(0.75).filled())
            });
            ch.draw_series(self.bars.iter().enumerate().map(|(i, b)| {
                let (ci_lo, ci_hi) = if k == 0 { b.2 } else { b.4 };
                let xc = i as f64 + off + w / 2.0;
                PathElement::new(vec![(xc, ci_lo), (xc, ci_hi)], BLACK.stroke_width(2))
            }))
            .map_err(err)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_follow_freedman_diaconis_within_their_clamp() {
        // Uniform 0..1 on a lattice of 1000: IQR 0.5, h = 2 * 0.5 / 10 = 0.1 -> 10 bins.
        let v: Vec<f64> = (0..1000).map(|i| i as f64 / 999.0).collect();
        assert_eq!(bin_count(&v, 0.0, 1.0), 10);
        // 10^6 values: h = 0.01 -> 100, clamped to 60.
        let v: Vec<f64> = (0..1_000_000).map(|i| i as f64 / 999_999.0).collect();
        assert_eq!(bin_count(&v, 0.0, 1.0), 60);
        // No spread: 10.
        assert_eq!(bin_count(&[2.0; 5], 2.0, 2.0), 10);
    }

    #[test]
    fn a_sample_without_spread_gets_a_range_and_one_bar() {
        assert_eq!(widened((1.0, 2.0)), (1.0, 2.0));
        assert_eq!(widened((0.0, 0.0)), (-1.0, 1.0));
        assert_eq!(widened((-50.0, -50.0)), (-55.0, -45.0));
        let (lo, hi) = widened((0.0, 0.0));
        let c = histogram(&[0.0; 7], lo, hi, bin_count(&[0.0; 7], lo, hi));
        assert_eq!((c.len(), c[5], c.iter().sum::<usize>()), (10, 7, 7));
    }

    #[test]
    fn every_value_lands_in_one_bin_the_top_edge_in_the_last() {
        let v = [0.0, 0.05, 0.1, 0.5, 0.99, 1.0];
        let c = histogram(&v, 0.0, 1.0, 10);
        assert_eq!(c.iter().sum::<usize>(), v.len());
        assert_eq!((c[0], c[1], c[5], c[9]), (2, 1, 1, 2));
    }
}
