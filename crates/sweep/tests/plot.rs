//! `sweep plot` and `sweep run --plot` through the real binary, on tiny studies of truly rigid
//! launches (about 1 ms each), in temporary directories.

use std::fs;
use std::path::Path;
use std::process::Output;

use tempfile::TempDir;

mod common;
use common::{stderr, sweep, write};

/// Truly rigid bodies: no modes, ~1 ms a launch.
const RIGID: &str = "[base]\nmodel = \"yao_zhang\"\nrigid = \"true\"\n";

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The text elements of an SVG figure.
fn svg_texts(path: &Path) -> Vec<String> {
    let svg = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

/// A PNG of the given size with plenty drawn on it.
fn assert_png(path: &Path, size: (u32, u32)) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!(img.dimensions(), size, "{}", path.display());
    let drawn = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    assert!(drawn > 10_000, "{}: {drawn} pixels drawn", path.display());
}

fn has(texts: &[String], s: &str) -> bool {
    texts.iter().any(|t| t == s)
}

/// Consecutive text elements (runs of one label: a subscript is a run of its own), trimmed.
fn has_runs(texts: &[String], runs: &[&str]) -> bool {
    texts
        .windows(runs.len())
        .any(|w| w.iter().zip(runs).all(|(t, r)| t == r))
}

/// No figure text shows a literal underscore (subscripts are typeset).
fn assert_no_underscore(texts: &[String]) {
    assert!(
        texts.iter().all(|t| !t.contains('_')),
        "literal underscore in {texts:?}"
    );
}

#[test]
fn run_with_plot_draws_contour_maps_with_log_axes() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "map.toml",
        &format!("{RIGID}[[axis]]\nparam = \"mass_ratio\"\nfrom = 0.1\nto = 10.0\nsteps = 4\nscale = \"log\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n[outputs]\ncolumns = [\"theta_deg\", \"theta_dot_deg\", \"contact_pulled\"]\n"),
    );
    let o = sweep(
        t.path(),
        &["run", study.to_str().unwrap(), "--out", "out", "--plot"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("figure files in out/figures"),
        "{}",
        stderr(&o)
    );
    let fig = t.path().join("out/figures");
    for name in ["theta_deg", "theta_dot_deg"] {
        assert_png(&fig.join(format!("{name}.png")), (1100, 800));
        let texts = svg_texts(&fig.join(format!("{name}.svg")));
        // The colour bar: the quantity, θ(t_R) with R a subscript run, and its unit.
        let (what, unit) = if name == "theta_deg" {
            ("take-off pitch angle θ(t", ") (deg)")
        } else {
            ("take-off pitch rate θ′(t", ") (deg/s)")
        };
        assert!(has_runs(&texts, &[what, "R", unit]), "{texts:?}");
        assert!(
            has_runs(&texts, &["guideway length L", "g", "(m)"]),
            "{texts:?}"
        );
        assert!(
            has_runs(&texts, &["mass ratio M", "r", "= m", "v", "/m", "g"]),
            "{texts:?}"
        );
        assert_no_underscore(&texts);
        // mass_ratio is a log range: ticks at 1, 2, 5 x 10^k (a linear axis over 0.1..10
        // would have none of 0.2 and 0.5).
        assert!(has(&texts, "0.2") && has(&texts, "0.5"), "{texts:?}");
    }
    // Flags get no matrix and no figure.
    assert!(!fig.join("contact_pulled.png").exists());
}

#[test]
fn set_axes_give_one_curve_per_set_and_one_axis_studies_a_curve_per_output() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "sets.toml",
        &format!("{RIGID}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0, 8.0, 9.0]\n[[axis]]\nname = \"shoes\"\nsets = [{{ label = \"short\", d = 3.0 }}, {{ label = \"long\", d = 3.7 }}]\n[outputs]\ncolumns = [\"theta_deg\"]\n"),
    );
    let o = sweep(
        t.path(),
        &["run", study.to_str().unwrap(), "--out", "sets", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sweep(t.path(), &["plot", "sets", "--out", "figs"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), "figs/theta_deg.svg\nfigs/theta_deg.png\n");
    let texts = svg_texts(&t.path().join("figs/theta_deg.svg"));
    // Each set's legend says what the set assigns (from table.json's metadata).
    for s in ["short: d = 3 m", "long: d = 3.7 m"] {
        assert!(has(&texts, s), "`{s}` not in {texts:?}");
    }
    assert!(
        has_runs(&texts, &["guideway length L", "g", "(m)"])
            && has_runs(&texts, &["take-off pitch angle θ(t", "R", ") (deg)"]),
        "{texts:?}"
    );
    assert_no_underscore(&texts);
    assert_png(&t.path().join("figs/theta_deg.png"), (1000, 700));

    let study = write(
        t.path(),
        "one.toml",
        &format!("{RIGID}[[axis]]\nparam = \"d\"\nfrom = 2.5\nto = 3.7\nsteps = 4\n[outputs]\ncolumns = [\"theta_deg\", \"t_r\", \"contact_pulled\"]\n"),
    );
    let o = sweep(
        t.path(),
        &[
            "run",
            study.to_str().unwrap(),
            "--out",
            "one",
            "--plot",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let fig = t.path().join("one/figures");
    let texts = svg_texts(&fig.join("t_r.svg"));
    assert!(
        has(&texts, "shoe distance d (m)") && has_runs(&texts, &["take-off time t", "R", "(s)"]),
        "{texts:?}"
    );
    assert_no_underscore(&texts);
    assert!(fig.join("theta_deg.png").exists() && !fig.join("contact_pulled.svg").exists());
}

#[test]
fn plot_a_launch_and_an_overlay_of_launches() {
    let t = TempDir::new().unwrap();
    for (name, l_g) in [("short", 7.0), ("long", 9.0)] {
        let params = write(
            t.path(),
            &format!("{name}.toml"),
            &format!("model = \"yao_zhang\"\nrigid = \"true\"\nl_g = {l_g}\n"),
        );
        let out = format!("launches/{name}/history.csv");
        let o = sweep(
            t.path(),
            &["launch", params.to_str().unwrap(), "--out", &out, "--quiet"],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let summary: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(t.path().join("launches/long/history.json")).unwrap(),
    )
    .unwrap();
    let t_r = summary["summary"]["t_r"].as_f64().unwrap();

    // One launch: three charts into <dir>/figures.
    let o = sweep(t.path(), &["plot", "launches/long"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out_text = stdout(&o);
    let lines: Vec<&str> = out_text.lines().collect();
    assert_eq!(lines.len(), 6, "{lines:?}");
    let fig = t.path().join("launches/long/figures");
    for name in ["pitch_angle", "pitch_rate", "shoe_forces"] {
        assert_png(&fig.join(format!("{name}.png")), (1000, 700));
    }
    let texts = svg_texts(&fig.join("pitch_angle.svg"));
    // Titled by the launch and its model (truly rigid bodies: R.R.), not the file name.
    assert!(
        has(&texts, "Pitch angle θ of launch long (R.R.)") && has(&texts, "pitch angle θ (deg)"),
        "{texts:?}"
    );
    assert!(
        has_runs(&texts, &["t", "R", &format!("= {t_r:.4} s")]),
        "{texts:?}"
    );
    assert!(
        texts
            .windows(3)
            .any(|w| w[0] == "t" && w[1] == "F" && w[2].starts_with("= ")),
        "{texts:?}"
    );
    assert!(
        has(&texts, "θ, guideway formulation (chord between the shoes)"),
        "{texts:?}"
    );
    assert_no_underscore(&texts);
    let texts = svg_texts(&fig.join("shoe_forces.svg"));
    assert!(
        has(&texts, "shoe force (N)")
            && has_runs(&texts, &["λ", "1", ", rear shoe"])
            && has_runs(
                &texts,
                &["Shoe forces λ", "1", ", λ", "2", "of launch long (R.R.)"]
            ),
        "{texts:?}"
    );
    // Rigid bodies have no modes to ring: no note under the title.
    assert!(!texts.iter().any(|t| t.contains("rings")), "{texts:?}");
    assert_no_underscore(&texts);

    // The directory of launches: overlays, one curve per subdirectory (sorted), the first's
    // t_F and t_R. (`figures/` of the launch above holds no history and is not a launch.)
    let o = sweep(
        t.path(),
        &["plot", "launches", "--out", "overlay", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    let texts = svg_texts(&t.path().join("overlay/pitch_rate.svg"));
    assert!(has(&texts, "pitch rate θ′: long, short"), "{texts:?}");
    assert!(
        has(&texts, "long") && has(&texts, "short") && has(&texts, "pitch rate θ′ (deg/s)"),
        "{texts:?}"
    );
    assert!(
        has_runs(&texts, &["t", "R", &format!("= {t_r:.4} s (long)")]),
        "{texts:?}"
    );
    assert_no_underscore(&texts);
    assert_png(&t.path().join("overlay/pitch_angle.png"), (1000, 700));

    // Beside a REPRODUCTION.md, `figures/` is the reproduction's (results/figures/): `sweep
    // plot` refuses to draw there (exit 2, nothing written, pointing to --out), whether the
    // directory is the default or given; elsewhere (--out) it draws.
    write(t.path(), "launches/REPRODUCTION.md", "# a reproduction\n");
    for args in [
        vec!["plot", "launches"],
        vec!["plot", "launches", "--out", "launches/figures"],
    ] {
        let o = sweep(t.path(), &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("holds the reproduction's figures") && e.contains("--out DIR"),
            "{e}"
        );
    }
    assert!(!t.path().join("launches/figures").exists(), "nothing drawn");
    let o = sweep(
        t.path(),
        &["plot", "launches", "--out", "elsewhere", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn nothing_to_plot_exits_2_naming_the_directory() {
    let t = TempDir::new().unwrap();
    fs::create_dir(t.path().join("empty_dir")).unwrap();
    let o = sweep(t.path(), &["plot", "empty_dir"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.starts_with("error: cannot plot empty_dir"), "{e}");
    assert!(
        e.contains("empty_dir: nothing to plot")
            && e.contains("table.json")
            && e.contains("history.json"),
        "{e}"
    );
    assert!(
        !t.path().join("empty_dir/figures").exists(),
        "no figures directory for nothing"
    );
    let o = sweep(t.path(), &["plot", "missing_dir"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing_dir"), "{}", stderr(&o));
    // A damaged table: exit 2 naming the file.
    write(
        t.path(),
        "bad/table.json",
        "{\"format\": \"something else\"}",
    );
    let o = sweep(t.path(), &["plot", "bad"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("table.json") && stderr(&o).contains("not a sweep table"),
        "{}",
        stderr(&o)
    );
    let o = sweep(t.path(), &["plot", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("Examples:") && stdout(&o).contains("sweep plot "));
}

/// Failed launches: the run still exits 1 after plotting; their cells are blank and a starved
/// set has no curve, but the figures are drawn. A study whose every launch failed has nothing
/// to plot (exit 2).
#[test]
fn failed_points_leave_gaps_and_keep_the_run_exit_code() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "fail.toml",
        &format!("{RIGID}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0, 8.0]\n[[axis]]\nname = \"budget\"\nsets = [{{ label = \"normal\" }}, {{ label = \"starved\", solver.max_steps = 2 }}]\n[outputs]\ncolumns = [\"theta_deg\"]\n"),
    );
    let o = sweep(
        t.path(),
        &["run", study.to_str().unwrap(), "--out", "out", "--plot"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let texts = svg_texts(&t.path().join("out/figures/theta_deg.svg"));
    assert!(
        has(&texts, "normal") && !texts.iter().any(|t| t.starts_with("starved")),
        "{texts:?}"
    );

    let all_fail = write(
        t.path(),
        "all_fail.toml",
        "[base]\nmodel = \"yao_zhang\"\nrigid = \"true\"\nsolver.max_steps = 2\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n[outputs]\ncolumns = [\"theta_deg\"]\n",
    );
    let o = sweep(
        t.path(),
        &[
            "run",
            all_fail.to_str().unwrap(),
            "--out",
            "none",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = sweep(t.path(), &["plot", "none"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("none: nothing to plot"),
        "{}",
        stderr(&o)
    );
}

/// A two-dimensional grid's `[limits]` on every contour map (the region beyond hatched, its
/// boundary in red, a note saying so), `--limit` adding one to an existing directory, and
/// `--limit` refused where there is no contour map to draw it on.
#[test]
fn limits_are_drawn_on_the_contour_maps() {
    let t = TempDir::new().unwrap();
    // Rigid launches on l_g 4..12 m: the take-off rate falls with the rail's length, so
    // |theta_dot_deg| <= 40 holds on the long side of the map only.
    let grid = format!(
        "{RIGID}[[axis]]\nparam = \"l_g\"\nvalues = [4.0, 6.0, 8.0, 12.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n[outputs]\ncolumns = [\"theta_deg\", \"theta_dot_deg\"]\n"
    );
    let with_limit = write(
        t.path(),
        "limited.toml",
        &format!("{grid}[limits]\ntheta_dot_deg = {{ abs_max = 40.0 }}\n"),
    );
    let o = sweep(t.path(), &["check", with_limit.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("|theta_dot_deg| > 40 greyed on the contour maps"),
        "{}",
        stdout(&o)
    );
    let o = sweep(
        t.path(),
        &[
            "run",
            with_limit.to_str().unwrap(),
            "--out",
            "lim",
            "--plot",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = fs::read_to_string(t.path().join("lim/table.json")).unwrap();
    assert!(table.contains("\"abs_max\": 40.0"), "metadata.limits");
    for name in ["theta_deg", "theta_dot_deg"] {
        let svg_path = t.path().join(format!("lim/figures/{name}.svg"));
        let texts = svg_texts(&svg_path);
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with("hatched, beyond the red line: |")),
            "{name}: {texts:?}"
        );
        let svg = fs::read_to_string(&svg_path).unwrap();
        assert!(
            svg.contains("#C81414") && svg.contains("#282828"),
            "{name}: no boundary or hatching"
        );
    }
    // An existing directory without [limits]: --limit draws one.
    let plain = write(t.path(), "plain.toml", &grid);
    let o = sweep(
        t.path(),
        &["run", plain.to_str().unwrap(), "--out", "plain", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sweep(
        t.path(),
        &[
            "plot",
            "plain",
            "--out",
            "f",
            "--limit",
            "theta_dot_deg:abs_max=40",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = fs::read_to_string(t.path().join("f/theta_deg.svg")).unwrap();
    assert!(svg.contains("#C81414"), "--limit drawn");
    let o = sweep(t.path(), &["plot", "plain", "--out", "g", "--quiet"]);
    let svg = fs::read_to_string(t.path().join("g/theta_deg.svg")).unwrap();
    assert!(
        o.status.success() && !svg.contains("#C81414"),
        "none without a limit"
    );
    // Bad --limit values and directories without contour maps: exit 2, saying why.
    for (args, why) in [
        (
            vec!["plot", "plain", "--limit", "theta_dot_dg:abs_max=40"],
            "not a numeric output",
        ),
        (
            vec!["plot", "plain", "--limit", "theta_dot_deg:abs_max=-1"],
            "abs_max must be > 0",
        ),
        (
            vec!["plot", "plain", "--limit", "theta_dot_deg:min=2,max=1"],
            "must be below max",
        ),
        (
            vec!["plot", "plain", "--limit", "theta_dot_deg"],
            "expected OUTPUT:KEY=VALUE",
        ),
        (
            vec!["plot", "plain", "--limit", "steps:max=10"],
            "contour matrix",
        ),
    ] {
        let o = sweep(t.path(), &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(why), "{args:?}: {}", stderr(&o));
    }
    let one_d = write(
        t.path(),
        "one.toml",
        &format!("{RIGID}[[axis]]\nparam = \"l_g\"\nvalues = [4.0, 8.0]\n"),
    );
    let o = sweep(
        t.path(),
        &["run", one_d.to_str().unwrap(), "--out", "one", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sweep(
        t.path(),
        &["plot", "one", "--limit", "theta_dot_deg:abs_max=40"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("a one-dimensional study"),
        "{}",
        stderr(&o)
    );
}

/// An optimization's figures: the convergence and, for two variables, the designs.
#[test]
fn an_optimization_plots_its_convergence_and_its_designs() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "opt.toml",
        &format!("{RIGID}[study]\ndesign = \"optimize\"\nmethod = \"random\"\nmax_evaluations = 8\nseed = 3\n\
            [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 12.0\n[[variable]]\nparam = \"d\"\nlow = 3.0\nhigh = 3.7\n\
            [objective]\nminimize = \"l_g\"\n[[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 40.0\n"),
    );
    let o = sweep(
        t.path(),
        &["run", study.to_str().unwrap(), "--out", "o", "--plot"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fig = t.path().join("o/figures");
    assert_png(&fig.join("convergence.png"), (1000, 700));
    let texts = svg_texts(&fig.join("convergence.svg"));
    for s in [
        "best feasible so far",
        "feasible design",
        "infeasible design",
    ] {
        assert!(has(&texts, s), "{s}: {texts:?}");
    }
    let texts = svg_texts(&fig.join("designs_l_g_d.svg"));
    assert!(has(&texts, "optimum"), "{texts:?}");
    assert!(
        texts.iter().any(|t| t.starts_with("optimum (evaluation ")),
        "{texts:?}"
    );
}
