//! `sweep reproduce --quick` through the real binary: the report, its verdicts, every figure,
//! the study tables, resume, and bad input. One quick reproduction is ~4 s in release.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_sweep");

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies")
}

fn reproduce(out: &Path, studies: &Path) -> Output {
    Command::new(BIN)
        .args(["reproduce", "--quick", "--quiet", "--jobs", "2", "--out"])
        .arg(out)
        .arg("--studies")
        .arg(studies)
        .output()
        .expect("the sweep binary runs")
}

/// The figures the report promises (Figs. 5-18 of the paper).
const FIGURES: [&str; 18] = [
    "fig05_case1_theta",
    "fig05b_case1_theta_difference",
    "fig06_case1_theta_dot",
    "fig07_case2_theta",
    "fig08_case2_theta_dot",
    "fig09_case3_modes",
    "fig09b_case3_modes_difference",
    "fig10_case3_output_grid",
    "fig10b_case3_tolerance",
    "fig11_case3_theta",
    "fig11b_case3_theta_difference",
    "fig12_case3_theta_dot",
    "fig13_guideway_length_theta",
    "fig14_guideway_length_theta_dot",
    "fig15_shoe_distance_theta",
    "fig16_shoe_distance_theta_dot",
    "fig17_mass_rigidity_theta",
    "fig18_mass_rigidity_theta_dot",
];

#[test]
fn quick_reproduction_writes_the_report_figures_and_tables_and_resumes() {
    let tmp = TempDir::new().unwrap();
    let out = tmp.path().join("r");
    let o = reproduce(&out, &studies());
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    let report = fs::read_to_string(out.join("REPRODUCTION.md")).unwrap();
    // Every published number with a tolerance passes (exit 0 says so too); the rows exist.
    for q in [
        "t_F, Case 3",
        "t_R, Case 3",
        "E.E. pitch angle",
        "E.E. pitch rate",
        "R.R. (Yao & Zhang) pitch angle",
        "R.E. pitch angle",
    ] {
        assert!(report.contains(q), "report lacks the row {q}");
    }
    assert!(report.contains("**Quick mode**"));
    // Every claim carries a verdict and its numbers.
    let claims = report.matches("\n### ").count() - FIGURES.len();
    assert!(claims >= 20, "only {claims} claims");
    assert_eq!(report.matches("*Found:* ").count(), claims);
    for f in FIGURES {
        assert!(
            report.contains(&format!("](figures/{f}.png)")),
            "{f} not inline"
        );
        for ext in ["svg", "png"] {
            let p = out.join("figures").join(format!("{f}.{ext}"));
            let n = fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(n > 1000, "{} has {n} bytes", p.display());
        }
    }
    for s in ["guideway_length", "shoe_distance", "mass_rigidity"] {
        assert!(out.join(s).join("table.csv").is_file(), "{s}/table.csv");
    }
    let table = fs::read(out.join("mass_rigidity/table.csv")).unwrap();

    // A rerun resumes every study point and writes the same table and report bytes (the
    // report depends only on the results, not on dates or wall times).
    let o = reproduce(&out, &studies());
    assert!(o.status.success());
    assert_eq!(
        fs::read(out.join("mass_rigidity/table.csv")).unwrap(),
        table
    );
    let again = fs::read_to_string(out.join("REPRODUCTION.md")).unwrap();
    assert!(again == report, "the rerun's report differs");
}

#[test]
fn a_missing_study_is_bad_input_naming_the_file() {
    let tmp = TempDir::new().unwrap();
    let o = reproduce(&tmp.path().join("r"), tmp.path());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("guideway_length.toml"), "{err}");
}
