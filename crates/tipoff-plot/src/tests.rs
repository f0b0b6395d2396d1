//! Tests of the figure files: SVG text holds the title, the axis labels and every series label
//! (subscripts as runs of their own); the PNG decodes to the expected size with text and
//! colours actually drawn (the embedded font renders, every special glyph we use included),
//! NaN points split lines and NaN cells stay blank; dash patterns and markers tell series apart.

use std::path::Path;

use image::RgbImage;

use super::contour::hatch_segments;
use super::line::{dash, dash_pattern, marker_points, runs, shape};
use super::render::with_ext;
use super::style::series_colour;
use super::*;

fn png(path: &Path) -> RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// The text elements of an SVG, trimmed (plotters writes each on its own line).
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

fn distinct_colours(img: &RgbImage) -> usize {
    let mut set: std::collections::HashSet<[u8; 3]> = std::collections::HashSet::new();
    for p in img.pixels() {
        set.insert(p.0);
    }
    set.len()
}

fn count(img: &RgbImage, f: impl Fn([u8; 3]) -> bool) -> usize {
    img.pixels().filter(|p| f(p.0)).count()
}

fn near(c: plotters::style::RGBColor, p: [u8; 3]) -> bool {
    let d = |a: u8, b: u8| (i32::from(a) - i32::from(b)).abs();
    d(c.0, p[0]) + d(c.1, p[1]) + d(c.2, p[2]) < 12
}

fn sample_chart() -> LineChart {
    let wave = |f: f64| -> Vec<(f64, f64)> {
        (0..=400)
            .map(|i| {
                let t = i as f64 * 0.0025;
                (t, (f * t).sin())
            })
            .collect()
    };
    let mut gapped = wave(7.0);
    gapped[200].1 = f64::NAN;
    LineChart {
        title: "Chart title here".into(),
        x_label: "time t (s)".into(),
        y_label: "pitch angle (deg)".into(),
        series: vec![
            Series {
                label: "first series".into(),
                points: gapped,
                dashed: false,
                points_only: false,
            },
            Series {
                label: "second series".into(),
                points: wave(3.0),
                dashed: true,
                points_only: false,
            },
            Series {
                label: "third series".into(),
                points: wave(11.0).iter().map(|&(t, y)| (t, 0.5 * y)).collect(),
                dashed: false,
                points_only: false,
            },
        ],
        markers: vec![
            Marker {
                x: 0.5136,
                label: "t_{F}".into(),
            },
            Marker {
                x: 1.0,
                label: "t_{R}".into(),
            },
        ],
        log_x: false,
        note: String::new(),
    }
}

#[test]
fn nan_points_split_runs() {
    let r = runs(
        &[
            (0.0, 1.0),
            (1.0, f64::NAN),
            (2.0, 3.0),
            (3.0, 4.0),
            (f64::NAN, 1.0),
        ],
        false,
    );
    assert_eq!(r, vec![vec![(0.0, 1.0)], vec![(2.0, 3.0), (3.0, 4.0)]]);
    // On a log axis x <= 0 cannot be shown: a gap too; x is log10 there.
    let r = runs(&[(0.0, 1.0), (1.0, 2.0), (100.0, 3.0)], true);
    assert_eq!(r, vec![vec![(0.0, 2.0), (2.0, 3.0)]]);
}

#[test]
fn line_chart_writes_svg_and_png_with_text_and_colours() {
    let dir = tempfile::TempDir::new().unwrap();
    let stem = dir.path().join("sub/chart.v1");
    let chart = sample_chart();
    let written = line_chart(&chart, &stem).unwrap();
    assert_eq!(
        written,
        vec![with_ext(&stem, "svg"), with_ext(&stem, "png")],
        "both files, the stem's dot kept"
    );

    let svg = std::fs::read_to_string(&written[0]).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    let texts = svg_texts(&svg);
    for text in [
        "Chart title here",
        "time t (s)",
        "pitch angle (deg)",
        "first series",
        "second series",
        "third series",
    ] {
        assert!(texts.iter().any(|t| t == text), "`{text}` not in {texts:?}");
    }
    // Marker labels are markup: `t_{F}` is drawn as "t" and a subscript run "F".
    for sub in ["F", "R"] {
        assert!(
            texts.windows(2).any(|w| w[0] == "t" && w[1] == sub),
            "t_{sub} not in {texts:?}"
        );
    }
    assert!(texts.iter().all(|t| !t.contains('_')), "{texts:?}");
    // Tick labels are printed with the step's decimals, no float noise: x (0..1) every 0.1,
    // y (-1..1 padded by 6 %) every 0.25.
    for tick in ["0.0", "0.3", "0.7", "1.0", "-0.50", "0.25", "0.00", "1.00"] {
        assert!(
            texts.iter().any(|t| t == tick),
            "tick {tick} not in {texts:?}"
        );
    }
    assert!(
        texts.iter().all(|t| !t.contains("0000")),
        "float noise: {texts:?}"
    );
    // The NaN splits the first (solid) series: two polylines in its colour and its legend
    // sample; the others are dashed and dotted: many pieces each.
    let elements = |tag: &str, c: plotters::style::RGBColor| {
        let hex = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        svg.lines()
            .filter(|l| l.contains(tag) && l.contains(&hex))
            .count()
    };
    assert_eq!(elements("<polyline", series_colour(0)), 3);
    assert!(elements("<polyline", series_colour(1)) > 20);
    assert!(elements("<polyline", series_colour(2)) > 40);
    // Markers: 10 hollow circles on the first series (none falls in its gap) and one in the
    // legend; the second series has squares (closed polylines), not circles.
    assert_eq!(elements("<circle", series_colour(0)), 11);
    assert_eq!(elements("<circle", series_colour(1)), 0);

    let img = png(&written[1]);
    assert_eq!(img.dimensions(), (1000, 700));
    assert!(distinct_colours(&img) > 50, "{}", distinct_colours(&img));
    let non_white = count(&img, |p| p != [255, 255, 255]);
    assert!(non_white > 20_000, "{non_white} drawn pixels");
    for i in 0..3 {
        let n = count(&img, |p| near(series_colour(i), p));
        assert!(n > 300, "series {i}: {n} pixels in its colour");
    }
    // The title is text in the top 40 rows: dark, anti-aliased pixels, which only a working
    // font produces there.
    let mut dark = 0;
    for y in 0..40 {
        for x in 0..1000 {
            let p = img.get_pixel(x, y).0;
            dark += usize::from(p.iter().all(|&c| c < 120));
        }
    }
    assert!(dark > 150, "title pixels: {dark}");
}

#[test]
fn empty_charts_are_an_error_naming_the_figure() {
    let dir = tempfile::TempDir::new().unwrap();
    let chart = LineChart {
        title: "nothing".into(),
        series: vec![Series {
            label: "all NaN".into(),
            points: vec![(0.0, f64::NAN), (1.0, f64::NAN)],
            dashed: false,
            points_only: false,
        }],
        ..LineChart::default()
    };
    let e = line_chart(&chart, &dir.path().join("empty")).unwrap_err();
    assert!(matches!(e, PlotError::NoData { .. }), "{e}");
    assert!(e.to_string().contains("empty"), "{e}");
    let map = ContourMap {
        x: vec![1.0, 2.0],
        y: vec![1.0, 2.0],
        z: vec![vec![f64::NAN; 2]; 2],
        ..ContourMap::default()
    };
    assert!(matches!(
        contour_map(&map, &dir.path().join("m")).unwrap_err(),
        PlotError::NoData { .. }
    ));
}

fn sample_map(hole: bool) -> ContourMap {
    let x: Vec<f64> = (0..=30)
        .map(|i| 10f64.powf(-1.0 + i as f64 / 15.0))
        .collect();
    let y = x.clone();
    let z = y
        .iter()
        .enumerate()
        .map(|(iy, &yy)| {
            x.iter()
                .enumerate()
                .map(|(ix, &xx)| {
                    if hole && ix < 15 && iy < 15 {
                        f64::NAN
                    } else {
                        xx.log10() * 2.0 - yy.log10()
                    }
                })
                .collect()
        })
        .collect();
    ContourMap {
        title: "Map title".into(),
        x_label: "rigidity ratio R_r (-)".into(),
        y_label: "mass ratio M_r (-)".into(),
        z_label: "theta_deg (deg)".into(),
        x,
        y,
        z,
        log_x: true,
        log_y: true,
        levels: None,
        limits: Vec::new(),
    }
}

#[test]
fn hatch_segments_fill_a_square_and_stop_at_its_edges() {
    // The unit square scaled to 100 px: the lines x + y = 10 k, k = 1..19, each one segment
    // from (0, c) to (c, 0) up to the diagonal c = 100, then from (c - 100, 100) to
    // (100, c - 100) (the corners, sums 0 and 200, touch a line at a point: no piece).
    let sq = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)];
    let segs = hatch_segments(&sq, 10.0);
    assert_eq!(segs.len(), 19, "{segs:?}");
    for (a, b) in &segs {
        for p in [a, b] {
            assert!(
                (0..=100).contains(&p.0) && (0..=100).contains(&p.1),
                "{p:?} outside"
            );
        }
        assert_eq!(
            a.0 + a.1,
            b.0 + b.1,
            "not on one 45-degree line: {a:?} {b:?}"
        );
    }
    assert!(segs.contains(&((0, 50), (50, 0))), "{segs:?}");
    // A concave L (the square's top-right 60 x 60 cut away): the line x + y = 120 leaves the
    // bottom arm at (80, 40), crosses the notch, and enters the left arm at (40, 80): two
    // pieces, by the even-odd rule.
    let l = [
        (0.0, 0.0),
        (100.0, 0.0),
        (100.0, 40.0),
        (40.0, 40.0),
        (40.0, 100.0),
        (0.0, 100.0),
    ];
    let mut at_120: Vec<_> = hatch_segments(&l, 40.0)
        .into_iter()
        .filter(|(a, _)| a.0 + a.1 == 120)
        .collect();
    at_120.sort();
    assert_eq!(at_120, vec![((20, 100), (40, 80)), ((80, 40), (100, 20))]);
}

#[test]
fn contour_map_hatches_the_region_beyond_a_limit_and_draws_its_boundary() {
    let dir = tempfile::TempDir::new().unwrap();
    let plain = contour_map(&sample_map(false), &dir.path().join("plain")).unwrap();
    let plain = std::fs::read_to_string(&plain[0]).unwrap();
    // z = 2 log10 x - log10 y spans [-3, 3] on the sample grid; |z| <= 1 holds in a band
    // about the line log10 y = 2 log10 x, so both sides of it are beyond.
    let mut map = sample_map(false);
    map.limits = vec![LimitRegion {
        label: "|z| > 1".into(),
        z: map.z.clone(),
        min: Some(-1.0),
        max: Some(1.0),
    }];
    let limited = contour_map(&map, &dir.path().join("limited")).unwrap();
    let svg = std::fs::read_to_string(&limited[0]).unwrap();
    let texts = svg_texts(&svg);
    assert!(
        // (SVG escapes `>`.)
        texts
            .iter()
            .any(|t| t == "hatched, beyond the red line: |z| &gt; 1"),
        "{texts:?}"
    );
    // The hatching (RGB 40, 40, 40) and the red boundary (200, 20, 20): absent without limits.
    for colour in ["#282828", "#C81414"] {
        assert!(!plain.contains(colour), "{colour} without a limit");
        assert!(svg.contains(colour), "{colour} missing with a limit");
    }
    // Two boundaries (z = -1 and z = +1), each one line across the grid.
    let red_lines = svg.matches("stroke=\"#C81414\"").count();
    assert_eq!(
        red_lines, 2,
        "red boundary lines: got {red_lines}, expected 2"
    );
    // A limit's z must have the map's shape.
    map.limits[0].z.pop();
    let e = contour_map(&map, &dir.path().join("bad")).unwrap_err();
    assert!(e.to_string().contains("every limit's z"), "{e}");
}

#[test]
fn contour_map_writes_bands_lines_labels_and_leaves_nan_cells_blank() {
    let dir = tempfile::TempDir::new().unwrap();
    let written = contour_map(&sample_map(false), &dir.path().join("full")).unwrap();
    let svg = std::fs::read_to_string(&written[0]).unwrap();
    let texts = svg_texts(&svg);
    for text in [
        "Map title",
        "rigidity ratio R_r (-)",
        "mass ratio M_r (-)",
        "theta_deg (deg)",
    ] {
        assert!(texts.iter().any(|t| t == text), "`{text}` not in {texts:?}");
    }
    // Log ticks at 1, 2, 5 x 10^k; nice levels (z spans -3..3: step 0.5) labelled on lines
    // and on the colour bar.
    for tick in ["0.1", "0.2", "0.5", "1", "2", "5", "10"] {
        assert!(
            texts.iter().any(|t| t == tick),
            "tick {tick} not in {texts:?}"
        );
    }
    for level in ["-2.5", "-1.0", "0.0", "1.5", "2.5"] {
        assert!(
            texts.iter().filter(|t| *t == level).count() >= 2,
            "level {level}: on a line and on the colour bar"
        );
    }
    assert!(svg.matches("<polygon").count() > 500, "filled cells");

    let full = png(&written[1]);
    assert_eq!(full.dimensions(), (1100, 800));
    assert!(distinct_colours(&full) > 40);
    // Bands in the viridis colours: both ends of the map are present.
    let dark = count(&full, |p| near(style::viridis(0.0), p));
    let light = count(&full, |p| near(style::viridis(1.0), p));
    assert!(dark > 1000 && light > 1000, "{dark} {light}");

    // A quarter of the grid missing: those cells stay white (the plotting area is about
    // 760 x 640 px, so a quarter is ~120 000 px; ask for well over half of that).
    let holed = contour_map(&sample_map(true), &dir.path().join("holed")).unwrap();
    let holed = png(&holed[1]);
    let white = |img: &RgbImage| count(img, |p| p == [255, 255, 255]);
    let extra = white(&holed) as i64 - white(&full) as i64;
    assert!(extra > 70_000, "{extra} more white pixels with the hole");
}

#[test]
fn dashes_cut_a_path_into_pieces_of_the_pattern() {
    // 100 px along two segments (the pattern runs on across the vertex): on 10, off 5.
    let path = [(0.0, 0.0), (40.0, 0.0), (40.0, 60.0)];
    let pieces = dash(&path, &[10.0, 5.0]);
    assert_eq!(pieces.len(), 7, "{pieces:?}");
    let len = |p: &Vec<(f64, f64)>| {
        p.windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .sum::<f64>()
    };
    let on: f64 = pieces.iter().map(len).sum();
    assert!((on - 70.0).abs() < 1e-9, "{on}");
    // A switch right at the vertex leaves no zero-length bit.
    assert_eq!(pieces[2], vec![(30.0, 0.0), (40.0, 0.0)]);
    assert_eq!(pieces[3], vec![(40.0, 5.0), (40.0, 15.0)]);
    // A piece across a vertex bends with the path.
    let bent = dash(&[(0.0, 0.0), (35.0, 0.0), (35.0, 65.0)], &[10.0, 5.0]);
    assert_eq!(bent[2], vec![(30.0, 0.0), (35.0, 0.0), (35.0, 5.0)]);
    // Solid: the path itself.
    assert_eq!(dash(&path, &[]), vec![path.to_vec()]);
    // Every series has its own pattern and shape; a dashed first series is not solid.
    assert!(dash_pattern(0, false).is_empty() && !dash_pattern(0, true).is_empty());
    for i in 1..6 {
        assert!(!dash_pattern(i, false).is_empty());
        assert_ne!(dash_pattern(i, false), dash_pattern(i - 1, false));
        assert_ne!(shape(i), shape(i - 1));
    }
}

#[test]
fn coinciding_curves_put_their_markers_at_different_places() {
    let run: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 * 8.0, 300.0)).collect();
    let runs = vec![run];
    let a = marker_points(&runs, 0, 2, (0.0, 800.0));
    let b = marker_points(&runs, 1, 2, (0.0, 800.0));
    assert_eq!((a.len(), b.len()), (10, 10));
    // Interleaved, 40 px apart: a marker of one curve never hides one of the other.
    for (p, q) in a.iter().zip(&b) {
        assert!((q.0 - p.0 - 40.0).abs() < 1e-9, "{p:?} {q:?}");
        assert_eq!((p.1, q.1), (300.0, 300.0));
    }
    // Few points: a marker on each.
    let short = vec![vec![(0.0, 1.0), (10.0, 2.0), (20.0, 3.0)]];
    assert_eq!(marker_points(&short, 0, 3, (0.0, 20.0)), short[0]);
}

/// Every special glyph the labels use is in the embedded font: drawn alone, it differs from
/// what a character the font lacks draws (the .notdef box), and it draws something.
#[test]
fn the_embedded_font_has_every_glyph_the_labels_use() {
    use plotters::prelude::*;
    super::font::ensure().unwrap();
    let draw = |c: char| -> Vec<u8> {
        let mut buf = vec![255u8; 40 * 40 * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (40, 40)).into_drawing_area();
            root.draw(&Text::new(c.to_string(), (6, 4), style::text(28.0)))
                .unwrap();
            root.present().unwrap();
        }
        buf
    };
    let missing = draw('\u{E000}');
    for c in "θλρζξψφαωΔ′×²³⁰¹⁴⁵⁶⁷⁸⁹⁻|".chars() {
        let img = draw(c);
        assert!(img.iter().any(|&v| v < 128), "`{c}` draws nothing");
        assert_ne!(
            img, missing,
            "`{c}` is not in the embedded font (drawn as .notdef)"
        );
    }
}

/// A level that breaks into many small loops (here 18 bumps of one sign on a 6 x 6
/// checkerboard of sin x sin y) is written on at most three of them (issue 24: the
/// resting-minus-captive map crowded with "0" labels), plus once on the colour bar.
#[test]
fn a_level_of_many_loops_gets_at_most_three_labels() {
    let n = 121;
    // Axes over 10..20 so that no tick reads 0.5.
    let x: Vec<f64> = (0..n)
        .map(|i| 10.0 + 10.0 * i as f64 / (n - 1) as f64)
        .collect();
    let y = x.clone();
    let k = 0.6 * std::f64::consts::PI;
    let z = y
        .iter()
        .map(|&yy| {
            x.iter()
                .map(|&xx| (k * xx).sin() * (k * yy).sin())
                .collect()
        })
        .collect();
    let map = ContourMap {
        title: "bumps".into(),
        x_label: "x (-)".into(),
        y_label: "y (-)".into(),
        z_label: "z (-)".into(),
        x,
        y,
        z,
        log_x: false,
        log_y: false,
        levels: Some(vec![-0.5, 0.0, 0.5]),
        limits: Vec::new(),
    };
    let dir = tempfile::TempDir::new().unwrap();
    let written = contour_map(&map, &dir.path().join("bumps")).unwrap();
    let texts = svg_texts(&std::fs::read_to_string(&written[0]).unwrap());
    let half = texts
        .iter()
        .filter(|t| t.parse::<f64>().ok() == Some(0.5))
        .count();
    // The bar's label, and one to three on the lines (not one on each of the 18 loops).
    assert!((2..=4).contains(&half), "{half} labels of 0.5 in {texts:?}");
}
