//! Tests of the figure files: SVG text holds the title, the axis labels and every series label;
//! the PNG decodes to the expected size with text and colours actually drawn (the embedded
//! font renders), NaN points split lines and NaN cells stay blank.

use std::path::Path;

use image::RgbImage;

use super::line::runs;
use super::render::{series_colour, with_ext};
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
            },
            Series {
                label: "second series".into(),
                points: wave(3.0),
                dashed: true,
            },
            Series {
                label: "third series".into(),
                points: wave(11.0).iter().map(|&(t, y)| (t, 0.5 * y)).collect(),
                dashed: false,
            },
        ],
        markers: vec![
            Marker {
                x: 0.5136,
                label: "t_F".into(),
            },
            Marker {
                x: 1.0,
                label: "t_R".into(),
            },
        ],
        log_x: false,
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
        "t_F",
        "t_R",
    ] {
        assert!(texts.iter().any(|t| t == text), "`{text}` not in {texts:?}");
    }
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
    // The NaN splits the first series: one more polyline in its colour than the third series
    // (each also has its legend sample).
    let polylines = |c: plotters::style::RGBColor| {
        let hex = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        svg.lines()
            .filter(|l| l.contains("<polyline") && l.contains(&hex))
            .count()
    };
    assert_eq!(polylines(series_colour(0)), polylines(series_colour(2)) + 1);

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
    }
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
    let dark = count(&full, |p| near(render::viridis(0.0), p));
    let light = count(&full, |p| near(render::viridis(1.0), p));
    assert!(dark > 1000 && light > 1000, "{dark} {light}");

    // A quarter of the grid missing: those cells stay white (the plotting area is about
    // 760 x 640 px, so a quarter is ~120 000 px; ask for well over half of that).
    let holed = contour_map(&sample_map(true), &dir.path().join("holed")).unwrap();
    let holed = png(&holed[1]);
    let white = |img: &RgbImage| count(img, |p| p == [255, 255, 255]);
    let extra = white(&holed) as i64 - white(&full) as i64;
    assert!(extra > 70_000, "{extra} more white pixels with the hole");
}
