//! Launches outside the model's validity regime through the real `sweep` binary: status
//! `out_of_regime` in `points.jsonl` (with the values computed anyway) and in the tables
//! (without them), counted apart from `failed` in `run.json` and the summary; a finding, not
//! a failure: exit code 0 (1 with `--strict`); `sweep launch` says `out of regime` and why,
//! writes no history and prints no NaN (exit 0, 1 with `--strict`).

use std::fs;

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::sweep;

/// Three guideway rigidities, two modes per beam (measured with `sweep launch`):
/// - 1.2e7 (Table 1): inside the regime;
/// - 3e5: the guideway slope reaches 0.1504 rad > 0.15 at its upper support at t = 0.345 s,
///   in the two-shoe phase: out of regime during the launch, which goes on to t_R;
/// - 1e5: the static sag alone gives a slope of 0.46 rad at the lower support (the
///   simply supported beam under its central-load estimate `P L^2 / (16 E I)` = 0.55 rad
///   for the whole weight at mid-span): out of regime before any integration.
const STUDY: &str =
    "[base]\nn_v = 2\nn_g = 2\n\n[[axis]]\nparam = \"e_g_i_g\"\nvalues = [1.2e7, 3e5, 1e5]\n";

#[test]
fn out_of_regime_points_are_counted_apart_and_never_tabulated() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    fs::write(dir.join("s.toml"), STUDY).unwrap();
    let o = sweep(dir, &["run", "s.toml", "--out", "r", "--jobs", "2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    // Every point computed and classified: out of regime is a finding, exit 0 (issue 24's
    // exit-code rule), said in the summary and in a line of its own.
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("1 ok, 0 failed, 2 out_of_regime, 0 invalid"),
        "{err}"
    );
    assert!(
        err.contains("2 point(s) are findings, not failures (2 out_of_regime)"),
        "{err}"
    );
    // --strict: any point not ok exits 1; the rerun resumes all three and launches nothing.
    let o = sweep(dir, &["run", "s.toml", "--out", "r", "--strict"]);
    let strict = common::stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{strict}");
    assert!(
        strict.contains("0 launched, 3 resumed") && strict.contains("--strict: exit 1"),
        "{strict}"
    );

    let recs: Vec<Json> = fs::read_to_string(dir.join("r/points.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let by_index = |i: u64| recs.iter().find(|r| r["index"] == i).unwrap();
    assert_eq!(by_index(0)["status"], "ok");
    let dynamic = by_index(1);
    assert_eq!(dynamic["status"], "out_of_regime");
    let e = dynamic["error"].as_str().unwrap();
    assert!(
        e.starts_with("out of regime: guideway elastic slope") && e.contains("two-shoe phase"),
        "{e}"
    );
    // The launch went on to t_R: its values are in the record, to look at.
    assert!(dynamic["outputs"]["theta_deg"].is_f64(), "{dynamic}");
    let stat = by_index(2);
    assert_eq!(stat["status"], "out_of_regime");
    let e = stat["error"].as_str().unwrap();
    assert!(e.contains("in the static equilibrium"), "{e}");
    assert!(stat["outputs"].is_null(), "not integrated: {stat}");

    let run: Json =
        serde_json::from_str(&fs::read_to_string(dir.join("r/run.json")).unwrap()).unwrap();
    assert_eq!(run["totals"]["out_of_regime"], 2, "{run}");
    assert_eq!(run["totals"]["failed"], 0, "{run}");

    // Tables: the status, the reason, and no values.
    let table: Json =
        serde_json::from_str(&fs::read_to_string(dir.join("r/table.json")).unwrap()).unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows[0]["status"], "ok");
    assert!(rows[0]["theta_deg"].is_f64());
    for r in &rows[1..] {
        assert_eq!(r["status"], "out_of_regime", "{r}");
        assert!(
            r["theta_deg"].is_null() && r["theta_dot_deg"].is_null(),
            "{r}"
        );
        assert!(
            r["error"].as_str().unwrap().starts_with("out of regime: "),
            "{r}"
        );
    }
    let csv = fs::read_to_string(dir.join("r/table.csv")).unwrap();
    assert_eq!(
        csv.lines()
            .filter(|l| l.contains(",out_of_regime,"))
            .count(),
        2,
        "{csv}"
    );
    assert!(!csv.contains("NaN"), "{csv}");
}

/// A design whose guideway deflects -21 m on a 13 m span (NaN without the regime check):
/// `sweep launch` says so, writes no history, prints no NaN; a finding (exit 0), and exit 1
/// with `--strict`.
#[test]
fn launch_out_of_regime_is_a_finding_with_the_reason_and_strict_exits_1() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    fs::write(
        dir.join("p.toml"),
        "e_v_i_v = 121392\ne_g_i_g = 372190\nrho_v_a_v = 937.136\nrho_g_a_g = 24.1069\n\
         xi_v = 0.0191771\nxi_g = 0.015569\nl_g = 13.1137\nd = 2.38007\nr1_d = 1.0598\n\
         theta_e = 0.510845\nt_b = 0.0762325\np_max = 170091\nn_v = 16\nn_g = 18\n",
    )
    .unwrap();
    for (strict, code) in [(false, 0), (true, 1)] {
        let mut args = vec!["launch", "p.toml", "--out", "h.csv"];
        if strict {
            args.push("--strict");
        }
        let o = sweep(dir, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(code), "strict {strict}: {err}");
        assert!(
            err.contains("out of regime: guideway elastic slope")
                && err.contains("no history written"),
            "{err}"
        );
        assert_eq!(err.starts_with("error: "), strict, "{err}");
        assert!(!err.contains("NaN") && !out.contains("NaN"), "{err}{out}");
        assert!(!dir.join("h.csv").exists());
    }
}

/// `inf` switches a regime check off (docs/REGIME.md), and only a regime limit takes it.
/// The guideway of 3e5 N m^2 leaves the slope limit during the launch (0.1504 rad > 0.15,
/// [`STUDY`]) and, later, the deflection limit (0.05006 l_g at t = 0.421 s, measured with
/// the slope check off); with `regime.max_deflection_ratio = inf` in `[base]` and
/// `regime.max_slope = inf` on an axis the same design is `ok`, and the axis value is `inf`
/// in the table. `inf` elsewhere, `-inf` for a limit and `inf` for the
/// arcsine limit (at most 1) are bad input: exit 2 naming the key, nothing run.
#[test]
fn inf_switches_a_regime_check_off() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    fs::write(
        dir.join("s.toml"),
        "[base]\nn_v = 2\nn_g = 2\ne_g_i_g = 3e5\nregime.max_deflection_ratio = inf\n\n[[axis]]\nparam = \"regime.max_slope\"\nvalues = [0.15, inf]\n",
    )
    .unwrap();
    let o = sweep(dir, &["check", "s.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let o = sweep(dir, &["run", "s.toml", "--out", "r", "--jobs", "1"]);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("1 ok, 0 failed, 1 out_of_regime, 0 invalid"),
        "{err}"
    );
    let table: Json =
        serde_json::from_str(&fs::read_to_string(dir.join("r/table.json")).unwrap()).unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows[0]["status"], "out_of_regime", "{}", rows[0]);
    assert!(
        rows[0]["error"].as_str().unwrap().contains("slope"),
        "{}",
        rows[0]
    );
    assert_eq!(rows[1]["status"], "ok", "{}", rows[1]);
    assert!(rows[1]["theta_deg"].is_f64(), "{}", rows[1]);
    let csv = fs::read_to_string(dir.join("r/table.csv")).unwrap();
    let ok = csv.lines().find(|l| l.contains(",ok,")).unwrap();
    assert!(ok.split(',').any(|c| c == "inf"), "{csv}");
    // A rerun resumes both records (the key of an infinite limit reads back).
    let o = sweep(dir, &["run", "s.toml", "--out", "r", "--jobs", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let run: Json =
        serde_json::from_str(&fs::read_to_string(dir.join("r/run.json")).unwrap()).unwrap();
    assert_eq!(run["resumed"], 2, "{run}");

    for (line, key, rule) in [
        ("p_max = inf", "base.p_max", "only the regime limits"),
        (
            "regime.max_slope = -inf",
            "base.regime.max_slope",
            "not a finite number",
        ),
        (
            "regime.max_asin_argument = inf",
            "regime.max_asin_argument",
            "<= 1",
        ),
        (
            "regime.max_abs_theta = nan",
            "base.regime.max_abs_theta",
            "not a finite number",
        ),
    ] {
        fs::write(dir.join("bad.toml"), format!("[base]\n{line}\n")).unwrap();
        for args in [
            &["check", "bad.toml"][..],
            &["run", "bad.toml", "--out", "bad"],
        ] {
            let o = sweep(dir, args);
            let err = common::stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{args:?} {line}: {err}");
            assert!(
                err.contains(key) && err.contains(rule),
                "{args:?} {line}: {err}"
            );
            assert!(!dir.join("bad").exists(), "{line}: nothing run");
        }
    }
}

/// Issue 24's acceptance: the README's `run studies/guideway_length.toml` exits 0 and says
/// that 14 points are out of regime (EI02 past L_g = 10.6 m: README, "Known limits"; the
/// committed table has them). 243 launches, about 1 s.
#[test]
fn the_shipped_guideway_length_study_exits_0_with_14_points_out_of_regime() {
    let tmp = TempDir::new().unwrap();
    let study =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/guideway_length.toml");
    let o = sweep(
        tmp.path(),
        &["run", study.to_str().unwrap(), "--out", "gl", "--jobs", "2"],
    );
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("243 points: 229 ok, 0 failed, 14 out_of_regime, 0 invalid"),
        "{err}"
    );
    assert!(
        err.contains("14 point(s) are findings, not failures (14 out_of_regime)"),
        "{err}"
    );
}
