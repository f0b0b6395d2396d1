//! Text with subscripts on any plotters backend: the markup of [`super::labels`] (`_{...}` a
//! subscript) drawn run by run, each run placed explicitly, subscripts at 70 % size and
//! lowered, horizontal or rotated a quarter turn (the y-axis and colour-bar labels).
//!
//! Every run is drawn with the same anchor (`VPos::Bottom`, about 0.3 of the text size below
//! the baseline in the bitmap backend, 0.2 in SVG's `-0.5ex`), so runs share a baseline in the
//! PNG and in the SVG alike. Widths come from the embedded font's advances. The two backends
//! draw a text size differently: the bitmap font scales DejaVu's ascent-to-descent height
//! (1.164 em) to the size, the SVG backend writes `font-size` = size / 1.24; so while an SVG
//! is drawn ([`svg_metrics`]) every advance is scaled by 1.164 / 1.24 and the runs meet where
//! a viewer with DejaVu Sans puts them (another sans-serif may leave a pixel or two).

use std::cell::Cell;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{err, text};

/// Subscript size, in units of the text size.
const SUB_SCALE: f64 = 0.7;
/// How far a subscript's baseline sits below the text's, in units of the text size.
const SUB_DROP: f64 = 0.22;
/// The baseline's height above a `VPos::Bottom` anchor, in units of the run's size.
const BASE: f64 = 0.3;
/// Space after a subscript, in units of the text size (so `E_{v}I_{v}` does not run the `v`
/// into the `I`).
const SUB_GAP: f64 = 0.08;

/// Advances in an SVG relative to the bitmap font's (see the module docs).
const SVG_ADVANCE: f64 = 1.164 / 1.24;

thread_local! {
    /// The advance scale of the figure being drawn on this thread.
    static ADVANCE: Cell<f64> = const { Cell::new(1.0) };
}

/// Run `f` (the drawing of an SVG) with the SVG backend's advances.
pub(crate) fn svg_metrics<T>(f: impl FnOnce() -> T) -> T {
    ADVANCE.with(|a| a.set(SVG_ADVANCE));
    let out = f();
    ADVANCE.with(|a| a.set(1.0));
    out
}

/// The advance of a run of plain text `t` at size `s`, for the backend being drawn.
fn advance<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: &str,
    s: f64,
) -> Result<f64, String> {
    let w = f64::from(area.estimate_text_size(t, &text(s)).map_err(err)?.0);
    Ok(w * ADVANCE.with(Cell::get))
}

/// The runs of `markup`: `(text, is_subscript)`; `_{` without its `}` is literal text.
pub(crate) fn parse(markup: &str) -> Vec<(String, bool)> {
    let mut out: Vec<(String, bool)> = Vec::new();
    let mut rest = markup;
    let mut plain = String::new();
    while let Some(i) = rest.find("_{") {
        let Some(j) = rest[i + 2..].find('}') else {
            break;
        };
        plain.push_str(&rest[..i]);
        if !plain.is_empty() {
            out.push((std::mem::take(&mut plain), false));
        }
        let sub = &rest[i + 2..i + 2 + j];
        if !sub.is_empty() {
            out.push((sub.to_string(), true));
        }
        rest = &rest[i + 3 + j..];
    }
    plain.push_str(rest);
    if !plain.is_empty() {
        out.push((plain, false));
    }
    out
}

/// The runs of `markup` at text size `size`: `(text, font size, baseline drop, space after)`.
fn runs(markup: &str, size: f64) -> Vec<(String, f64, f64, f64)> {
    parse(markup)
        .into_iter()
        .map(|(t, sub)| {
            if sub {
                (t, size * SUB_SCALE, size * SUB_DROP, size * SUB_GAP)
            } else {
                (t, size, 0.0, 0.0)
            }
        })
        .collect()
}

/// Width in pixels of `markup` at `size`.
pub(crate) fn width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    markup: &str,
    size: f64,
) -> Result<i32, String> {
    let mut w = 0.0;
    for (t, s, _, gap) in runs(markup, size) {
        w += advance(area, &t, s)? + gap;
    }
    Ok(w.round() as i32)
}

/// A text of a figure, as it is drawn: markup (`_{...}` a subscript), where, how large, anchored
/// how, which way and in which colour. [`Label::new`] is centred on its position, horizontal
/// and black; the other builders change one thing each.
#[derive(Clone, Copy)]
pub(crate) struct Label<'a> {
    /// The markup.
    pub text: &'a str,
    /// The anchor point (pixels of the area it is drawn on).
    pub at: (i32, i32),
    /// Text size (px).
    pub size: f64,
    /// Which point of the text sits at `at`: its start, middle or end along the text ...
    pub h: HPos,
    /// ... and its top, middle or bottom across it (the text box is one `size` high).
    pub v: VPos,
    /// Turned a quarter turn counter-clockwise (reading upwards: y-axis labels).
    pub rotated: bool,
    /// Colour.
    pub colour: RGBColor,
}

impl<'a> Label<'a> {
    /// `text` at `size` px, centred on `at`, horizontal, black.
    pub(crate) fn new(text: &'a str, at: (i32, i32), size: f64) -> Self {
        Label {
            text,
            at,
            size,
            h: HPos::Center,
            v: VPos::Center,
            rotated: false,
            colour: RGBColor(0, 0, 0),
        }
    }

    /// Anchored at its `h` and `v` point instead of its centre.
    pub(crate) fn anchor(self, h: HPos, v: VPos) -> Self {
        Label { h, v, ..self }
    }

    /// Reading upwards.
    pub(crate) fn rotated(self) -> Self {
        Label {
            rotated: true,
            ..self
        }
    }

    /// In `colour`.
    pub(crate) fn colour(self, colour: RGBColor) -> Self {
        Label { colour, ..self }
    }

    /// Draw it on `area`, run by run.
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let size = self.size;
        let total = f64::from(width(area, self.text, size)?);
        let mut along = match self.h {
            HPos::Left => 0.0,
            HPos::Center => -total / 2.0,
            HPos::Right => -total,
        };
        // Offset (down the text) of the main run's bottom anchor from `at`.
        let down0 = match self.v {
            VPos::Top => size,
            VPos::Center => size / 2.0,
            VPos::Bottom => 0.0,
        };
        let pos = self.at;
        for (t, s, drop, gap) in runs(self.text, size) {
            // Same baseline (plus the drop) for every run: anchor = baseline + BASE * its size.
            let down = down0 - BASE * size + drop + BASE * s;
            let mut style = text(s)
                .color(&self.colour)
                .pos(Pos::new(HPos::Left, VPos::Bottom));
            let at = if self.rotated {
                style = style.transform(FontTransform::Rotate270);
                (pos.0 + down.round() as i32, pos.1 - along.round() as i32)
            } else {
                (pos.0 + along.round() as i32, pos.1 + down.round() as i32)
            };
            area.draw(&Text::new(t.clone(), at, style)).map_err(err)?;
            along += advance(area, &t, s)? + gap;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_into_runs() {
        let p = |s: &str| parse(s);
        assert_eq!(
            p("θ(t_{R}) (deg)"),
            [
                ("θ(t".to_string(), false),
                ("R".to_string(), true),
                (") (deg)".to_string(), false)
            ]
        );
        assert_eq!(p("plain text"), [("plain text".to_string(), false)]);
        assert_eq!(
            p("E_{v}I_{v}"),
            [
                ("E".to_string(), false),
                ("v".to_string(), true),
                ("I".to_string(), false),
                ("v".to_string(), true)
            ]
        );
        // Unclosed or bare underscores stay literal.
        assert_eq!(p("a_{b"), [("a_{b".to_string(), false)]);
        assert_eq!(p("file_name"), [("file_name".to_string(), false)]);
        assert!(p("").is_empty());
    }

    #[test]
    fn svg_advances_are_scaled_while_an_svg_is_drawn_only() {
        let scale = || ADVANCE.with(Cell::get);
        assert_eq!(scale(), 1.0);
        let inside = svg_metrics(scale);
        assert!((inside - 0.9387).abs() < 1e-4, "{inside}");
        assert_eq!(scale(), 1.0);
    }
}
