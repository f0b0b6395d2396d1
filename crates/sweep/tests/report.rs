//! `sweep report` and `sweep run --report` through the real binary: one self-contained HTML
//! page (nothing fetched, figures embedded), the study file checked against the tables, the
//! counts and the reasons of the points that are not ok, the same bytes twice, and a clear
//! refusal of a directory with nothing to report.

use std::fs;

use tempfile::TempDir;

mod common;
use common::{stderr, sweep, write};

/// Three guideway rigidities, two modes per beam (tests/regime.rs measured them): 1.2e7 is
/// inside the regime, 3e5 leaves it during the launch (the guideway slope reaches 0.1504 >
/// 0.15 rad), 1e5 before it starts (the static sag's slope 0.46 rad).
const STUDY: &str = "[study]\nname = \"rails\"\ndescription = \"three rails <and> a reason\"\n\n[base]\nn_v = 2\nn_g = 2\n\n[[axis]]\nparam = \"e_g_i_g\"\nvalues = [1.2e7, 3e5, 1e5]\n";

#[test]
fn run_report_writes_one_self_contained_page() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    write(dir, "studies/rails.toml", STUDY);
    let o = sweep(
        dir,
        &[
            "run",
            "studies/rails.toml",
            "--out",
            "r",
            "--report",
            "--quiet",
        ],
    );
    assert!(o.status.code().is_some(), "{}", stderr(&o));
    let html = fs::read_to_string(dir.join("r/report.html")).expect("report.html written");

    // Self-contained: no script, nothing loaded from elsewhere; every figure embedded.
    assert!(!html.contains("<script"), "no script");
    for outside in ["src=\"http", "href=\"http", "src=\"/", "url("] {
        assert!(!html.contains(outside), "the page loads {outside}");
    }
    let figures = fs::read_dir(dir.join("r/figures"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert!(figures > 0, "figures drawn");
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        figures
    );

    // What the page says: the study (escaped), its file as the tables' own, the counts, the
    // reasons of the two out-of-regime points with their axis values.
    assert!(html.contains("three rails &lt;and&gt; a reason"));
    assert!(
        html.contains("(the file the tables were computed from)"),
        "study file matched"
    );
    assert!(
        html.contains("<td>out_of_regime</td><td class=\"n\">2</td>"),
        "counts"
    );
    assert!(html.contains("Points not ok (2)"));
    assert_eq!(
        html.matches("<td>out_of_regime</td><td>").count(),
        2,
        "two rows with reasons"
    );
    assert!(html.contains("slope"), "the reason names the check");

    // The same directory gives the same bytes (no date on the page).
    let again = sweep(
        dir,
        &[
            "report",
            "r",
            "--study",
            "studies/rails.toml",
            "--out",
            "again.html",
        ],
    );
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    assert_eq!(fs::read(dir.join("again.html")).unwrap(), html.as_bytes());
}

#[test]
fn a_changed_study_file_is_flagged() {
    let tmp = TempDir::new().unwrap();
    let dir = tmp.path();
    let study = write(dir, "studies/rails.toml", STUDY);
    sweep(dir, &["run", "studies/rails.toml", "--out", "r", "--quiet"]);
    // A comment: the same plan. Another value: another plan.
    fs::write(&study, format!("# a comment\n{STUDY}")).unwrap();
    let o = sweep(dir, &["report", "r", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = fs::read_to_string(dir.join("r/report.html")).unwrap();
    assert!(html.contains("edited since the tables were written, the same plan"));
    fs::write(&study, STUDY.replace("1e5]", "2e5]")).unwrap();
    sweep(dir, &["report", "r", "--quiet"]);
    let html = fs::read_to_string(dir.join("r/report.html")).unwrap();
    assert!(
        html.contains("the tables are not this file&#39;s"),
        "another plan flagged"
    );
}

#[test]
fn nothing_to_report_is_bad_input() {
    let tmp = TempDir::new().unwrap();
    fs::create_dir(tmp.path().join("empty")).unwrap();
    let o = sweep(tmp.path(), &["report", "empty"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("nothing to report") && err.contains("table.json"),
        "{err}"
    );
}
