//! Integration tests through the real `sweep` binary, on tiny studies (two modes per beam or
//! truly rigid bodies, a few points each), in temporary directories.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::{stderr, sweep, write, BIN};

/// Two modes per beam: ~3 ms a launch in release.
const SMALL: &str = "[base]\nn_v = 2\nn_g = 2\n";

fn run_study(dir: &Path, study: &Path, out: &str, jobs: &str) -> Output {
    sweep(
        dir,
        &[
            "run",
            study.to_str().unwrap(),
            "--out",
            out,
            "--jobs",
            jobs,
            "--quiet",
        ],
    )
}

fn read(dir: &Path, file: &str) -> String {
    fs::read_to_string(dir.join(file))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()))
}

fn json(dir: &Path, file: &str) -> Json {
    serde_json::from_str(&read(dir, file)).unwrap()
}

/// table.csv as a plain CSV reader takes it (no comment or skip options): the header, then
/// the rows.
fn csv_rows(dir: &Path) -> Vec<Vec<String>> {
    let text = read(dir, "table.csv");
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let mut rows = vec![r.headers().unwrap().iter().map(String::from).collect()];
    for rec in r.records() {
        rows.push(rec.unwrap().iter().map(String::from).collect());
    }
    rows
}

fn col(rows: &[Vec<String>], name: &str) -> Vec<String> {
    let i = rows[0]
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", rows[0]));
    rows[1..].iter().map(|r| r[i].clone()).collect()
}

fn assert_same_tables(a: &Path, b: &Path, extra: &[&str]) {
    for f in ["table.csv", "table.json"].iter().chain(extra) {
        assert_eq!(
            read(a, f),
            read(b, f),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn two_axis_grid_gives_tables_matrices_and_records() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "grid.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\nsteps = 2\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n"),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), 7);
    assert_eq!(col(&rows, "index"), ["0", "1", "2", "3", "4", "5"]);
    assert_eq!(
        col(&rows, "l_g"),
        ["6.0", "6.0", "8.0", "8.0", "10.0", "10.0"]
    );
    assert_eq!(col(&rows, "d"), ["3.0", "3.5", "3.0", "3.5", "3.0", "3.5"]);
    assert!(col(&rows, "status").iter().all(|s| s == "ok"));
    // zeta_f follows l_g and d; d_r follows d.
    assert_eq!(col(&rows, "zeta_f")[2], (8.0f64 - 3.0 - 0.1).to_string());
    assert_eq!(col(&rows, "d_r")[1], (0.5 * (4.0f64 - 3.5)).to_string());

    // The numbers are the solver's, bit for bit.
    let p = tipoff::Params {
        n_v: 2,
        n_g: 2,
        l_g: 8.0,
        d: 3.5,
        ..tipoff::Params::default()
    };
    let s = tipoff::takeoff(&p).unwrap();
    let theta: f64 = col(&rows, "theta_deg")[3].parse().unwrap();
    assert_eq!(theta, s.theta_deg());

    // Contour matrix: l_g down, d across.
    let m = read(&out, "theta_deg.csv");
    let lines: Vec<&str> = m.lines().collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0], "l_g\\d,3.0,3.5");
    assert!(lines[2].starts_with("8.0,"));
    assert_eq!(
        lines[2].split(',').nth(2).unwrap().parse::<f64>().unwrap(),
        s.theta_deg()
    );

    // table.json agrees with table.csv and carries the metadata.
    let j = json(&out, "table.json");
    assert_eq!(j["rows"].as_array().unwrap().len(), 6);
    assert_eq!(j["rows"][3]["theta_deg"].as_f64(), Some(s.theta_deg()));
    assert_eq!(j["metadata"]["totals"]["ok"], 6);
    assert_eq!(j["metadata"]["study_file"], "grid.toml");
    assert_eq!(j["metadata"]["solver"]["name"], "tipoff");
    assert_eq!(
        j["metadata"]["model_options"]["solver.method"],
        "esdirk547_fresh"
    );
    assert!(j["metadata"]["fixed"]["l_v"].is_number());
    // table.csv is a plain CSV: the header on line 1, no metadata lines.
    let meta = read(&out, "table.csv");
    assert!(
        meta.starts_with("index,l_g,d,"),
        "line 1 of table.csv: {:?}",
        meta.lines().next()
    );
    assert!(!meta.contains('#'), "no comment lines in table.csv");
    // One unit convention: `-` for dimensionless numbers, null for what is not a number.
    let unit = |name: &str| {
        j["columns"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .map(|c| c["unit"].clone())
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    assert_eq!(unit("index"), "-");
    assert_eq!(unit("l_g"), "m");
    assert_eq!(unit("steps"), "-");
    assert_eq!(unit("status"), Json::Null);
    assert_eq!(unit("contact_pulled"), Json::Null);
    assert_eq!(unit("error"), Json::Null);

    // points.jsonl: one record per point; run.json: the run-specific part.
    let lines: Vec<Json> = read(&out, "points.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 6);
    assert!(lines
        .iter()
        .all(|r| r["status"] == "ok" && r["wall_ms"].is_number() && r["params"]["n_v"] == 2));
    let run = json(&out, "run.json");
    assert_eq!(run["jobs"], 2);
    assert!(run["finished"].is_string() && run["started"].is_string());
    assert_eq!(run["totals"]["points"], 6);
    let date = &run["started"].as_str().unwrap()[..10];
    assert!(
        !meta.contains(date) && !read(&out, "table.json").contains(date),
        "no dates in table.*"
    );
}

/// Dropping a name from `[outputs] matrices` and rerunning (a resume: the plan is the same)
/// deletes that matrix, which the previous `table.json` listed, and nothing else; `sweep plot`
/// draws only the matrices `table.json` lists.
#[test]
fn rerun_without_a_matrix_removes_it_and_plot_skips_it() {
    let t = TempDir::new().unwrap();
    let grid = |matrices: &str| {
        format!("[base]\nmodel = \"yao_zhang\"\nrigid = \"true\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n[outputs]\ncolumns = [\"theta_deg\", \"t_r\"]\nmatrices = [{matrices}]\n")
    };
    let study = write(t.path(), "grid.toml", &grid("\"theta_deg\", \"t_r\""));
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    assert!(out.join("theta_deg.csv").is_file() && out.join("t_r.csv").is_file());
    assert_eq!(
        json(&out, "table.json")["metadata"]["matrices"],
        serde_json::json!(["theta_deg", "t_r"])
    );
    let theta = read(&out, "theta_deg.csv");
    fs::write(out.join("notes.csv"), "mine\n").unwrap();

    write(t.path(), "grid.toml", &grid("\"theta_deg\""));
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !out.join("t_r.csv").exists(),
        "the dropped matrix is deleted"
    );
    assert_eq!(read(&out, "theta_deg.csv"), theta);
    assert_eq!(read(&out, "notes.csv"), "mine\n");
    assert_eq!(
        json(&out, "table.json")["metadata"]["matrices"],
        serde_json::json!(["theta_deg"])
    );
    // The rerun resumed: no point was computed again.
    assert_eq!(json(&out, "run.json")["resumed"], 4);

    // A `t_r.csv` that table.json does not list (say, a stale one) gets no figure.
    fs::write(out.join("t_r.csv"), &theta).unwrap();
    let o = sweep(t.path(), &["plot", "out", "--out", "figs", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let figs = t.path().join("figs");
    assert!(figs.join("theta_deg.svg").is_file() && figs.join("theta_deg.png").is_file());
    assert!(!figs.join("t_r.svg").exists() && !figs.join("t_r.png").exists());
}

#[test]
fn categorical_axis_of_table2_sets() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "cat.toml",
        &format!(
            "{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 9.0]\n[[axis]]\nname = \"ei\"\nsets = [\n  {{ label = \"EI01\", e_v_i_v = 1.2e6, e_g_i_g = 1.2e7 }},\n  {{ label = \"EI02\", e_v_i_v = 1.2e15, e_g_i_g = 1.2e6 }},\n  {{ label = \"RR\", model = \"rigid_rigid\", rigid = \"true\" }},\n]\n"
        ),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let rows = csv_rows(&out);
    assert_eq!(
        col(&rows, "ei"),
        ["EI01", "EI02", "RR", "EI01", "EI02", "RR"]
    );
    assert_eq!(
        col(&rows, "e_v_i_v")[..3],
        ["1200000.0", "1200000000000000.0", "12000000.0"]
    );
    assert_eq!(col(&rows, "rigid_vehicle")[..3], ["false", "false", "true"]);
    let m = read(&out, "theta_dot_deg.csv");
    assert!(m.starts_with("l_g\\ei,EI01,EI02,RR\n"), "{m}");
    let j = json(&out, "table.json");
    assert_eq!(
        j["metadata"]["axes"][1]["sets"]["EI02"]["e_g_i_g"].as_f64(),
        Some(1.2e6)
    );
}

#[test]
fn zipped_axes_pair_their_values() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "zip.toml",
        &format!("[study]\ncombine = \"zip\"\n{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n[[axis]]\nparam = \"theta_e\"\nfrom = 0.3\nto = 0.5\nsteps = 2\n"),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let rows = csv_rows(&out);
    assert_eq!(col(&rows, "l_g"), ["6.0", "8.0", "10.0"]);
    assert_eq!(col(&rows, "theta_e"), ["0.3", "0.4", "0.5"]);
    // One dimension: no matrices.
    assert!(!out.join("theta_deg.csv").exists());
    // Unequal lengths are refused.
    let bad = write(
        t.path(),
        "zip2.toml",
        "[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0]\n",
    );
    let o = run_study(t.path(), &bad, "out2", "1");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("study.combine"), "{}", stderr(&o));
}

#[test]
fn derived_ratio_axes_set_the_guideway() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "ratios.toml",
        &format!("{SMALL}[[axis]]\nparam = \"mass_ratio\"\nvalues = [0.5, 2.0]\n[[axis]]\nparam = \"rigidity_ratio\"\nfrom = 0.1\nto = 10.0\nsteps = 2\nscale = \"log\"\n"),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let rows = csv_rows(&out);
    assert_eq!(
        col(&rows, "mass_ratio"),
        ["0.5", "0.5", "0.5", "2.0", "2.0", "2.0"]
    );
    assert_eq!(
        col(&rows, "rigidity_ratio"),
        ["0.1", "1.0", "10.0", "0.1", "1.0", "10.0"]
    );
    // rho_g A_g = m_v / (M_r L_g), E_g I_g = E_v I_v / R_r; the vehicle is untouched.
    assert_eq!(
        col(&rows, "rho_g_a_g"),
        ["400.0", "400.0", "400.0", "100.0", "100.0", "100.0"]
    );
    assert_eq!(
        col(&rows, "e_g_i_g")[..3],
        ["120000000.0", "12000000.0", "1200000.0"]
    );
    assert!(
        !rows[0].contains(&"e_v_i_v".to_string()) && !rows[0].contains(&"rho_v_a_v".to_string())
    );
    for l in read(&out, "points.jsonl").lines() {
        let r: Json = serde_json::from_str(l).unwrap();
        let mr = r["axes"]["mass_ratio"].as_f64().unwrap();
        assert!((r["derived"]["mass_ratio"].as_f64().unwrap() - mr).abs() < 1e-12 * mr);
    }
}

#[test]
fn one_and_two_threads_give_identical_tables() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "det.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\nsteps = 7\n[[axis]]\nname = \"v\"\nsets = [{{ label = \"soft\", e_v_i_v = 1.2e6 }}, {{ label = \"stiff\", e_v_i_v = 1.2e8 }}, {{ label = \"rigid\", model = \"yao_zhang\" }}]\n[outputs]\ncolumns = \"all\"\n"),
    );
    for (dir, jobs) in [("one", "1"), ("two", "2"), ("two_again", "2")] {
        let o = run_study(t.path(), &study, dir, jobs);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let (one, two) = (t.path().join("one"), t.path().join("two"));
    assert_same_tables(&one, &two, &["theta_deg.csv", "steps.csv"]);
    assert_same_tables(&two, &t.path().join("two_again"), &["theta_dot_deg.csv"]);
    assert_ne!(
        read(&one, "run.json"),
        read(&two, "run.json"),
        "run.json holds the thread count"
    );
}

/// Run a study without interruption, for comparison.
fn reference_run(t: &TempDir, study: &Path) -> PathBuf {
    let o = run_study(t.path(), study, "reference", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    t.path().join("reference")
}

#[test]
fn resume_after_a_truncated_points_file_gives_the_same_tables() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "res.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\nsteps = 9\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n"),
    );
    let reference = reference_run(&t, &study);
    // A first run, then a "kill" in the middle of writing line 9: cut the file mid-line and
    // remove the tables it would not have written.
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0));
    let out = t.path().join("out");
    let text = read(&out, "points.jsonl");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 20);
    let keep: String = lines[..8]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        + &lines[8][..lines[8].len() / 2];
    fs::write(out.join("points.jsonl"), &keep).unwrap();
    for f in ["table.csv", "table.json", "run.json", "theta_deg.csv"] {
        fs::remove_file(out.join(f)).unwrap();
    }
    let o = run_study(t.path(), &study, "out", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_tables(&reference, &out, &["theta_deg.csv"]);
    let run = json(&out, "run.json");
    assert_eq!(run["resumed"], 8);
    assert_eq!(run["to_compute"], 12);
    assert_eq!(run["truncated_tail_dropped"], true);
    // The file is whole again: 20 complete records.
    let text = read(&out, "points.jsonl");
    assert!(text.ends_with('\n'));
    for l in text.lines() {
        serde_json::from_str::<Json>(l).unwrap();
    }
    assert_eq!(text.lines().count(), 20);

    // A rerun of a finished study computes nothing and writes the same bytes.
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(json(&out, "run.json")["to_compute"], 0);
    assert_same_tables(&reference, &out, &["theta_deg.csv"]);
}

#[test]
fn resume_after_killing_the_process_gives_the_same_tables() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "kill.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nfrom = 5.0\nto = 12.0\nsteps = 99\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5, 3.7]\n"),
    );
    let reference = reference_run(&t, &study);
    let out = t.path().join("out");
    let mut child = Command::new(BIN)
        .args([
            "run",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let n = fs::read_to_string(out.join("points.jsonl"))
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if n >= 10 || start.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // Every complete line is a record.
    let text = read(&out, "points.jsonl");
    let complete = text.matches('\n').count();
    assert!(
        (10..300).contains(&complete),
        "killed after {complete} points"
    );
    for l in text.split_inclusive('\n').filter(|l| l.ends_with('\n')) {
        serde_json::from_str::<Json>(l).unwrap();
    }
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = json(&out, "run.json");
    assert!(run["resumed"].as_u64().unwrap() >= 10, "{run}");
    assert!(run["to_compute"].as_u64().unwrap() > 0, "{run}");
    assert_same_tables(&reference, &out, &["theta_deg.csv", "t_r.csv"]);
}

#[test]
fn a_changed_study_is_refused_and_force_starts_over() {
    let t = TempDir::new().unwrap();
    let text = format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n");
    let study = write(t.path(), "chg.toml", &text);
    assert_eq!(
        run_study(t.path(), &study, "out", "2").status.code(),
        Some(0)
    );
    let out = t.path().join("out");
    let before = read(&out, "table.csv");

    // Comments and output selection do not change the plan: resumed, nothing recomputed.
    write(
        t.path(),
        "chg.toml",
        &format!("# tweaked\n{text}[outputs]\ncolumns = [\"theta_deg\"]\n"),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json(&out, "run.json")["to_compute"], 0);
    assert_eq!(col(&csv_rows(&out), "theta_deg").len(), 2);

    // A changed value is refused with a clear message...
    write(
        t.path(),
        "chg.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 9.0]\n"),
    );
    let o = run_study(t.path(), &study, "out", "2");
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("points.jsonl") && e.contains("study changed") && e.contains("--force"),
        "{e}"
    );
    // ...and --force starts over.
    let o = sweep(
        t.path(),
        &[
            "run",
            study.to_str().unwrap(),
            "--out",
            "out",
            "--force",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json(&out, "run.json")["resumed"], 0);
    assert_eq!(col(&csv_rows(&out), "l_g"), ["6.0", "9.0"]);
    assert_ne!(read(&out, "table.csv"), before);
}

#[test]
fn an_impossible_point_is_a_failed_row_and_exit_1() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "fail.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nname = \"budget\"\nsets = [{{ label = \"normal\" }}, {{ label = \"starved\", solver.max_steps = 10 }}]\n"),
    );
    let o = sweep(t.path(), &["run", study.to_str().unwrap(), "--out", "out"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 ok, 2 failed"), "{}", stderr(&o));
    let out = t.path().join("out");
    let rows = csv_rows(&out);
    assert_eq!(col(&rows, "status"), ["ok", "failed", "ok", "failed"]);
    let errors = col(&rows, "error");
    assert!(
        errors[1].contains("step budget solver.max_steps = 10 exhausted"),
        "{}",
        errors[1]
    );
    assert!(errors[0].is_empty());
    assert!(col(&rows, "theta_deg")[1].is_empty());
    assert_eq!(json(&out, "table.json")["metadata"]["totals"]["failed"], 2);
    let m = read(&out, "theta_deg.csv");
    assert!(
        m.lines().nth(1).unwrap().ends_with(','),
        "failed cells are empty: {m}"
    );
}

#[test]
fn invalid_points_can_be_recorded_instead_of_refused() {
    let t = TempDir::new().unwrap();
    let body = format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n");
    let study = write(t.path(), "inv.toml", &body);
    let o = run_study(t.path(), &study, "out", "1");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("zeta_r"), "{}", stderr(&o));
    assert!(
        !t.path().join("out").exists(),
        "nothing runs before every point is checked"
    );
    let study = write(
        t.path(),
        "inv.toml",
        &format!("[study]\non_invalid = \"record\"\n{body}"),
    );
    let o = run_study(t.path(), &study, "out", "1");
    // Every point computed or classified: the invalid row is a finding, exit 0.
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = csv_rows(&t.path().join("out"));
    assert_eq!(col(&rows, "status"), ["invalid", "ok"]);
    assert!(col(&rows, "error")[0].contains("both shoes must start on the guideway"));
}

/// Issue 24's exit-code rule, the same for `run` and `merge`: 0 when every point has its row
/// (an invalid one is a finding, said in a line of its own), 1 with `--strict` when a point is
/// not ok; `--strict` is refused with a shard (a shard's exit says only that its points have
/// records), exit 2 before anything runs; every help says the rule.
#[test]
fn the_exit_code_rule_findings_exit_0_and_strict_exits_1() {
    let t = TempDir::new().unwrap();
    let body = format!(
        "[study]\non_invalid = \"record\"\n{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n"
    );
    let study = write(t.path(), "inv.toml", &body);
    let s = study.to_str().unwrap();
    let o = sweep(t.path(), &["run", s, "--out", "out", "--jobs", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1 point(s) are findings, not failures (1 invalid)"),
        "{}",
        stderr(&o)
    );
    // --strict: the same records (nothing launched), exit 1.
    let o = sweep(t.path(), &["run", s, "--out", "out", "--strict"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("0 launched, 2 resumed"),
        "{}",
        stderr(&o)
    );
    for (strict, code) in [(false, 0), (true, 1)] {
        let mut args = vec!["merge", s, "--out", "out"];
        if strict {
            args.push("--strict");
        }
        let o = sweep(t.path(), &args);
        assert_eq!(
            o.status.code(),
            Some(code),
            "merge {strict}: {}",
            stderr(&o)
        );
    }
    let o = sweep(
        t.path(),
        &["run", s, "--out", "sh", "--shard", "0/2", "--strict"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!t.path().join("sh").exists(), "nothing runs on bad input");
    let o = sweep(t.path(), &["--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("Exit codes (every subcommand):") && help.contains("--strict"),
        "{help}"
    );
    for cmd in ["run", "merge", "launch", "reproduce"] {
        let o = sweep(t.path(), &[cmd, "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(help.contains("Exit codes: 0"), "{cmd}: {help}");
        assert!(
            help.contains("findings") || help.contains("a finding"),
            "{cmd}: {help}"
        );
    }
}

#[test]
fn every_class_of_bad_input_exits_2_naming_the_key() {
    let t = TempDir::new().unwrap();
    let cases: &[(&str, &str, &[&str])] = &[
        ("unknown_key", "[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 8.0\nstepz = 4\n", &["stepz", "line 5"]),
        ("unknown_table", "[bsae]\nl_g = 8.0\n", &["bsae"]),
        ("unknown_param", "[base]\nl_gg = 8.0\n", &["base.l_gg", "did you mean `l_g`"]),
        ("unknown_axis_param", "[[axis]]\nparam = \"rho\"\nvalues = [1.0]\n", &["axis[0].param", "unknown parameter"]),
        ("wrong_type", "[base]\nl_g = \"eight\"\n", &["base.l_g", "invalid type"]),
        ("wrong_type_value", "[[axis]]\nparam = \"n_v\"\nvalues = [2, 2.5]\n", &["axis[0].values[1]"]),
        ("wrong_type_schema", "[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 8.0\nsteps = \"four\"\n", &["steps"]),
        ("out_of_domain", "[base]\nxi_v = 1.5\n", &["xi_v", "base.xi_v", "[0, 1)"]),
        ("invalid_point", "[[axis]]\nparam = \"l_g\"\nvalues = [3.0, 8.0]\n", &["zeta_r", "l_g = 3.0", "1 of 2 points"]),
        ("bad_range", "[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 8.0\nsteps = 0\n", &["axis[0].steps"]),
        ("bad_log", "[[axis]]\nparam = \"mass_ratio\"\nfrom = 0.0\nto = 8.0\nsteps = 4\nscale = \"log\"\n", &["axis[0].from", "> 0"]),
        ("too_large", "[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\npoints = 300\n[[axis]]\nparam = \"d\"\nfrom = 2.0\nto = 3.0\npoints = 300\n", &["study.max_points", "90000 points"]),
        ("pinned_zeta_f", "[base]\nzeta_f = 4.2\n", &["base.zeta_f", "derived"]),
        ("pinned_d_r", "[base]\nd_r = 0.15\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n", &["base.d_r", "follow"]),
        ("ratio_conflict", "[base]\ne_g_i_g = 1e7\n[[axis]]\nparam = \"rigidity_ratio\"\nvalues = [1.0]\n", &["base.e_g_i_g"]),
        ("unknown_output", "[outputs]\ncolumns = [\"theta\"]\n", &["outputs.columns[0]", "unknown output"]),
        ("bad_model", "[base]\nmodel = \"elastic\"\n", &["base.model", "rigid_elastic"]),
        ("syntax", "[base\nl_g = 8\n", &["line 1"]),
        ("two_axes_one_param", "[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n", &["`axis[1].param`: `l_g` is set by two axes, axis[0] `a` and axis[1] `b`"]),
        ("set_and_axis_one_field", "[[axis]]\nparam = \"l_g\"\nvalues = [6, 7]\n[[axis]]\nname = \"s\"\nsets = [{ label = \"long\", l_g = 9 }]\n", &["`axis[1].sets[0].l_g`: `l_g` is set by two axes, axis[0] `l_g` and axis[1] `s`"]),
        ("huge_number", "[[axis]]\nparam = \"mass_ratio\"\nfrom = -1e308\nto = 1.0\nsteps = 2\nscale = \"log\"\n", &["`axis[0].from`: a log range needs both ends > 0, not -1e308"]),
        ("bad_name", "[study]\nname = \"a/b\"\n", &["`study.name`", "`a/b` must be letters, digits"]),
        ("axis_named_after_a_varied_field", "[[axis]]\nparam = \"l_g\"\nname = \"d\"\nvalues = [8.0, 9.0]\n[[axis]]\nname = \"s\"\nsets = [{ label = \"A\", d = 3.0 }, { label = \"B\", d = 3.5 }]\n", &["`axis[0].name`: `d` is a parameter that varies over the points without this axis setting it (3.0 at point 0, 3.5 at point 1)"]),
    ];
    for (name, text, needles) in cases {
        let file = format!("{name}.toml");
        let study = write(t.path(), &file, text);
        for cmd in ["run", "check"] {
            let o = sweep(
                t.path(),
                &[cmd, study.to_str().unwrap(), "--quiet"][..if cmd == "run" { 3 } else { 2 }],
            );
            assert_eq!(o.status.code(), Some(2), "{name} ({cmd}): {}", stderr(&o));
            let e = stderr(&o);
            assert!(e.starts_with("error: "), "{name}: {e}");
            assert!(e.contains(&file), "{name}: the message names the file: {e}");
            for n in *needles {
                assert!(e.contains(n), "{name} ({cmd}): `{n}` not in: {e}");
            }
            assert!(!e.contains("Stack backtrace"), "{e}");
            assert!(e.len() < 2000, "{name}: a short message: {e}");
        }
        assert!(
            !t.path().join("results").exists(),
            "{name}: nothing may run on bad input"
        );
    }
    let o = sweep(t.path(), &["run", "missing.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot read missing.toml"),
        "{}",
        stderr(&o)
    );
    let o = sweep(t.path(), &["run", "x.toml", "--jobs", "0"]);
    assert_eq!(o.status.code(), Some(2));
}

/// `sweep check` refuses what `sweep run` refuses before launching, with the same message:
/// both build the plan with the same function, and the plan's checks include the rules of the
/// results directory that the study name gives (`results/<name>`).
fn assert_check_refuses_as_run_does(dir: &Path, study: &Path, needles: &[&str]) {
    let check = sweep(dir, &["check", study.to_str().unwrap()]);
    let run = sweep(dir, &["run", study.to_str().unwrap(), "--quiet"]);
    for (cmd, o) in [("check", &check), ("run", &run)] {
        assert_eq!(o.status.code(), Some(2), "{cmd}: {}", stderr(o));
        for n in needles {
            assert!(stderr(o).contains(n), "{cmd}: `{n}` not in {}", stderr(o));
        }
    }
    assert_eq!(stderr(&check), stderr(&run));
    assert!(
        !dir.join("results").exists(),
        "nothing may run on bad input"
    );
}

#[test]
fn check_refuses_a_study_name_that_cannot_name_the_results_directory() {
    let t = TempDir::new().unwrap();
    // A 4 MB name (under the 8 MiB cap of a study file) cannot name results/<name> ("File
    // name too long"): check and run refuse it alike.
    let study = write(
        t.path(),
        "long.toml",
        &format!("[study]\nname = \"{}\"\n{SMALL}", "n".repeat(4 << 20)),
    );
    assert_check_refuses_as_run_does(
        t.path(),
        &study,
        &[
            "long.toml: `study.name`: `[study] name` `nnnn",
            "... (4194304 bytes)` has 4194304 bytes, at most 255 are allowed",
        ],
    );
    let check = sweep(t.path(), &["check", study.to_str().unwrap()]);
    assert!(
        stderr(&check).len() < 1000,
        "the name is not repeated in full"
    );
    // 255 bytes is a file name: check shows the directory, run creates it.
    let name = "n".repeat(255);
    let study = write(
        t.path(),
        "longest.toml",
        &format!("[study]\nname = \"{name}\"\n{SMALL}"),
    );
    let check = sweep(t.path(), &["check", study.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    let stdout = String::from_utf8_lossy(&check.stdout);
    assert!(
        stdout.contains(&format!("results    results/{name}/ (or --out)")),
        "{stdout}"
    );
    let run = sweep(t.path(), &["run", study.to_str().unwrap(), "--quiet"]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(t
        .path()
        .join("results")
        .join(&name)
        .join("table.csv")
        .exists());
}

#[test]
fn check_refuses_two_axes_on_one_parameter_as_run_does() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "twice.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n"),
    );
    assert_check_refuses_as_run_does(
        t.path(),
        &study,
        &["twice.toml: `axis[1].param`: `l_g` is set by two axes, axis[0] `a` and axis[1] `b`"],
    );
}

/// The output-sample cap (at most 20,000,000 samples up to t_R) is a rule of
/// `tipoff::Params::validate`, which `check` applies to every point: `check` refuses the study
/// as `run` does.
#[test]
fn check_refuses_an_output_step_that_gives_too_many_samples() {
    let t = TempDir::new().unwrap();
    let study = write(t.path(), "dt.toml", &format!("{SMALL}output_dt = 5e-324\n"));
    assert_check_refuses_as_run_does(t.path(), &study, &["dt.toml", "output_dt", "5e-324"]);
}

#[test]
fn launch_history_header_carries_units_and_grid_times() {
    let t = TempDir::new().unwrap();
    let params = write(t.path(), "c3.toml", "output_dt = 1e-4\n");
    let o = sweep(t.path(), &["launch", params.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dir = t.path().join("results/c3");
    let csv_text = read(&dir, "history.csv");
    let header: Vec<&str> = csv_text.lines().next().unwrap().split(',').collect();
    let expected = [
        "t_s",
        "phase",
        "zeta_m",
        "zeta_dot_m_s",
        "theta_r_deg",
        "theta_r_dot_deg_s",
        "theta_deg",
        "theta_dot_deg_s",
        "theta_dot_plain_deg_s",
        "theta_guideway_deg",
        "theta_guideway_dot_deg_s",
        "w_cg_m",
        "w_cg_dot_m_s",
        "lambda_1_n",
        "lambda_2_n",
        "g_1_m",
        "g_2_m",
        "rear_on",
        "front_on",
    ];
    assert_eq!(header, expected);
    // Every column but `phase` names its unit; the JSON lists the same names with units.
    let j = json(&dir, "history.json");
    let cols = j["metadata"]["columns"].as_array().unwrap();
    let names: Vec<&str> = cols.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, expected);
    let hist: Vec<&String> = j["history"].as_object().unwrap().keys().collect();
    assert_eq!(hist.len(), expected.len());
    for c in cols {
        let name = c["name"].as_str().unwrap();
        assert!(!c["description"].as_str().unwrap().is_empty(), "{c}");
        // `null`: not a number (the tables' convention); only `phase` and the flags.
        let Some(unit) = c["unit"].as_str() else {
            assert!(["phase", "rear_on", "front_on"].contains(&name), "{c}");
            assert_eq!(c["unit"], Json::Null);
            continue;
        };
        let suffix = match unit {
            "s" => "_s",
            "m" => "_m",
            "m/s" => "_m_s",
            "deg" => "_deg",
            "deg/s" => "_deg_s",
            "N" => "_n",
            u => panic!("unexpected unit {u} of {name}"),
        };
        assert!(name.ends_with(suffix), "{name} ({unit})");
        assert!(j["history"][name].is_array(), "{name}");
    }

    // Angles in deg: theta at t_R is the summary's (rad) in deg.
    let last: Vec<&str> = csv_text.lines().last().unwrap().split(',').collect();
    let theta: f64 = last[6].parse().unwrap();
    let theta_r_rad = j["summary"]["at_t_r"]["theta"].as_f64().unwrap();
    assert!((theta - theta_r_rad.to_degrees()).abs() < 1e-12, "{theta}");

    // Grid times are the grid values as decimals; t_F and t_R exact.
    let (t_f, t_r) = (
        j["summary"]["t_f"].as_f64().unwrap(),
        j["summary"]["t_r"].as_f64().unwrap(),
    );
    let mut grid = 0;
    for (k, line) in csv_text.lines().skip(1).enumerate() {
        let field = line.split(',').next().unwrap();
        let v: f64 = field.parse().unwrap();
        assert_eq!(j["history"]["t_s"][k].as_f64(), Some(v), "row {k}");
        if v == t_f || v == t_r {
            continue;
        }
        let i = (v / 1e-4).round() as u64;
        let decimal = format!("{}.{:04}", i / 10_000, i % 10_000);
        assert_eq!(v, decimal.parse::<f64>().unwrap(), "row {k}: {field}");
        let decimals = field.split_once('.').map_or(0, |(_, f)| f.len());
        assert!(decimals <= 4, "row {k}: {field} is not a grid decimal");
        grid += 1;
    }
    assert!(grid > 6000, "{grid} grid rows");
    assert!(
        csv_text.contains("\n0.0003,two_shoe,"),
        "the artifact-prone 3 * 1e-4"
    );
}

#[test]
fn launch_writes_the_full_history() {
    let t = TempDir::new().unwrap();
    let params = write(
        t.path(),
        "yz.toml",
        "# Yao & Zhang R.R.\nmodel = \"yao_zhang\"\nl_g = 9.0\n",
    );
    let o = sweep(t.path(), &["launch", params.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("pitch angle at t_R"), "{stdout}");
    let dir = t.path().join("results/yz");
    let csv_text = read(&dir, "history.csv");
    let header = csv_text.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,phase,zeta_m,zeta_dot_m_s,"),
        "{header}"
    );
    let j = json(&dir, "history.json");
    let n = j["metadata"]["samples"].as_u64().unwrap() as usize;
    assert_eq!(csv_text.lines().count(), n + 1);
    assert_eq!(j["history"]["t_s"].as_array().unwrap().len(), n);
    assert!(csv_text.contains(",tip_off,") && csv_text.contains(",two_shoe,"));
    let p = tipoff::Params {
        l_g: 9.0,
        ..tipoff::Params::default()
    }
    .with_model(tipoff::Model::YaoZhang, tipoff::Rigid::True);
    let sol = tipoff::simulate(&p).unwrap();
    assert_eq!(n, sol.history.len());
    assert_eq!(j["summary"]["t_r"].as_f64(), Some(sol.summary.t_r));
    assert_eq!(j["params"]["l_g"].as_f64(), Some(9.0));
    // theta_guideway is NaN in tip-off: "NaN" in CSV, null in JSON.
    assert!(csv_text.lines().last().unwrap().contains("NaN"));
    assert!(j["history"]["theta_guideway_deg"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .is_null());

    // --out FILE: the CSV there, the JSON beside it.
    let o = sweep(
        t.path(),
        &[
            "launch",
            params.to_str().unwrap(),
            "--out",
            "h/yz.csv",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(read(&t.path().join("h"), "yz.csv"), csv_text);
    assert!(t.path().join("h/yz.json").exists());

    // A launch that fails: exit 1. Bad input: exit 2 naming the key.
    let starved = write(
        t.path(),
        "starved.toml",
        "n_v = 2\nn_g = 2\nsolver.max_steps = 10\n",
    );
    let o = sweep(
        t.path(),
        &["launch", starved.to_str().unwrap(), "--out", "s.csv"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("step budget"), "{}", stderr(&o));
    let bad = write(t.path(), "bad.toml", "n_vv = 2\n");
    let o = sweep(t.path(), &["launch", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.toml: `n_vv`: unknown parameter"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn check_prints_the_plan_without_running() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "plan.toml",
        "[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 80\n[[axis]]\nname = \"ei\"\nsets = [{ label = \"EI01\", e_v_i_v = 1.2e6 }, { label = \"EI02\", e_v_i_v = 1.2e15 }]\n",
    );
    let o = sweep(t.path(), &["check", study.to_str().unwrap(), "--list"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("162 = 81 (l_g) x 2 (ei)"), "{s}");
    assert!(s.contains("all 162 points valid"), "{s}");
    assert!(s.contains("   161  l_g = 12.0, ei = EI02"), "{s}");
    assert!(
        s.contains("couplings  zeta_f = l_g - d - zeta_r; d_r = (l_v - d)/2; r1_d fixed at 2.5\n"),
        "{s}"
    );
    assert!(!t.path().join("results").exists());

    // An axis (or a set) that sets r1_d or d_r: check says so, not "fixed at".
    let study = write(
        t.path(),
        "r1.toml",
        "[base]\nd_r = 0.2\n[[axis]]\nparam = \"r1_d\"\nvalues = [2.0, 2.5]\n[[axis]]\nname = \"s\"\nsets = [{ label = \"a\" }, { label = \"b\", d_r = 0.1 }]\n",
    );
    let o = sweep(t.path(), &["check", study.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains("d_r set by axis `s` in some sets, else fixed at 0.2 in [base]; r1_d set by axis `r1_d`\n"),
        "{s}"
    );
}

#[test]
fn help_shows_examples() {
    let t = TempDir::new().unwrap();
    for cmd in [
        &["--help"][..],
        &["run", "--help"],
        &["launch", "--help"],
        &["check", "--help"],
    ] {
        let o = sweep(t.path(), cmd);
        assert_eq!(o.status.code(), Some(0));
        let s = String::from_utf8_lossy(&o.stdout);
        assert!(
            s.contains("Examples:") && s.contains("sweep "),
            "{cmd:?}: {s}"
        );
    }
}

#[test]
fn shipped_studies_and_parameter_files_are_valid() {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    let t = TempDir::new().unwrap();
    for (f, points) in [
        ("guideway_length", "243 = 81 (l_g) x 3 (ei)"),
        ("shoe_distance", "123 = 41 (d) x 3 (ei)"),
        (
            "mass_rigidity",
            "1681 = 41 (mass_ratio) x 41 (rigidity_ratio)",
        ),
    ] {
        let o = sweep(
            t.path(),
            &["check", studies.join(format!("{f}.toml")).to_str().unwrap()],
        );
        assert_eq!(o.status.code(), Some(0), "{f}: {}", stderr(&o));
        let s = String::from_utf8_lossy(&o.stdout);
        assert!(s.contains(points) && s.contains("points valid"), "{f}: {s}");
    }
    for (f, expected) in [
        ("case1", tipoff::Params::case1()),
        ("case2", tipoff::Params::case2()),
        ("case3", tipoff::Params::case3()),
    ] {
        let input = tipoff_study::launch::load(&studies.join(format!("{f}.toml"))).unwrap();
        assert_eq!(input.params, expected, "{f}");
    }
}

#[test]
fn records_of_another_solver_build_are_ignored_and_recomputed() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "stale.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0, 8.0]\n"),
    );
    let reference = reference_run(&t, &study);
    assert_eq!(
        run_study(t.path(), &study, "out", "2").status.code(),
        Some(0)
    );
    let out = t.path().join("out");
    // Pretend point 1 was computed by another solver build: its key no longer matches.
    let text = read(&out, "points.jsonl");
    let mut lines: Vec<Json> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let stale = lines.iter_mut().find(|r| r["index"] == 1).unwrap();
    stale["key"] = Json::from("0".repeat(64));
    stale["outputs"]["theta_deg"] = Json::from(99.0);
    // (Without its checksum, as an earlier build wrote records: with it, the edit would be
    // refused as damage, tested in `a_damaged_record_line_is_refused_or_quarantined`.)
    stale.as_object_mut().unwrap().remove("sum");
    let edited: String = lines.iter().map(|r| format!("{r}\n")).collect();
    fs::write(out.join("points.jsonl"), edited).unwrap();
    let o = run_study(t.path(), &study, "out", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = json(&out, "run.json");
    assert_eq!(
        (run["stale_ignored"].as_u64(), run["to_compute"].as_u64()),
        (Some(1), Some(1))
    );
    assert_same_tables(&reference, &out, &[]);
    // Compacted: only this build's records remain.
    assert_eq!(read(&out, "points.jsonl").lines().count(), 3);
    assert!(!read(&out, "points.jsonl").contains(&"0".repeat(64)));
}

/// `sweep check --list STUDY | head` closes the pipe early: that is not an error (exit 0, no
/// panic message), as for any well-behaved command-line tool.
#[test]
fn a_closed_stdout_pipe_is_not_a_crash() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut child = Command::new(BIN)
        .args(["check", "--list", "studies/mass_rigidity.toml"])
        .current_dir(&root)
        .env_remove("RUST_BACKTRACE")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the sweep binary runs");
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

/// Invalid points are recorded but never launched: the run summary counts only the launches
/// that happened (one of the two points here).
#[test]
fn invalid_points_are_not_counted_as_launches() {
    let t = TempDir::new().unwrap();
    let body = format!(
        "[study]\non_invalid = \"record\"\n{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n"
    );
    let study = write(t.path(), "inv.toml", &body);
    let o = run_study(t.path(), &study, "out", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run: Json =
        serde_json::from_str(&fs::read_to_string(t.path().join("out/run.json")).unwrap()).unwrap();
    assert_eq!(run["totals"]["invalid"], 1, "{run}");
    assert_eq!(run["launches"]["computed"], 1, "{run}");
}

/// `--jobs` beyond the available parallelism is capped there, with a warning that says so,
/// for `run` and `reproduce` alike.
#[test]
fn too_many_jobs_are_capped_at_the_available_parallelism() {
    let cores = std::thread::available_parallelism().unwrap().get();
    let t = TempDir::new().unwrap();
    let body = format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [8.0, 9.0]\n");
    let study = write(t.path(), "many.toml", &body);
    let o = run_study(t.path(), &study, "out", "1000");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let expected = format!("warning: --jobs 1000 capped at {cores}, the available parallelism");
    assert!(stderr(&o).contains(&expected), "{}", stderr(&o));
    let run = json(&t.path().join("out"), "run.json");
    assert!(
        run.to_string().contains(&format!("\"jobs\":{cores}")),
        "{run}"
    );
    // reproduce caps before it starts: a missing studies directory still fails (exit 2),
    // after the warning.
    let o = sweep(
        t.path(),
        &[
            "reproduce",
            "--quick",
            "--studies",
            "nosuch",
            "--jobs",
            "1000",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(&expected), "{}", stderr(&o));
    // Within the cores: no warning.
    let o = run_study(t.path(), &study, "out2", "1");
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn zero_jobs_must_be_at_least_one() {
    let t = TempDir::new().unwrap();
    for cmd in [
        &["run", "s.toml", "--jobs", "0"][..],
        &["reproduce", "-j", "0"],
    ] {
        let o = sweep(t.path(), cmd);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("invalid value '0' for '--jobs <JOBS>': must be at least 1"),
            "{}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("non-zero type"), "{}", stderr(&o));
    }
    let o = sweep(t.path(), &["run", "s.toml", "--jobs", "many"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("at least 1, not `many`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn plot_of_a_missing_path_says_it_does_not_exist() {
    let t = TempDir::new().unwrap();
    let o = sweep(t.path(), &["plot", "nosuchdir"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("nosuchdir: nothing to plot: does not exist"),
        "{}",
        stderr(&o)
    );
    write(t.path(), "file.txt", "");
    let o = sweep(t.path(), &["plot", "file.txt"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a directory"), "{}", stderr(&o));
}

#[test]
fn an_unknown_axis_param_gets_a_suggestion() {
    let t = TempDir::new().unwrap();
    let body = format!("{SMALL}[[axis]]\nparam = \"l_gg\"\nvalues = [8.0, 9.0]\n");
    let study = write(t.path(), "typo.toml", &body);
    let o = sweep(t.path(), &["check", study.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("`axis[0].param`: unknown parameter `l_gg` (did you mean `l_g`?)"),
        "{}",
        stderr(&o)
    );
}

/// A rerun with every point already done launches nothing: no "0.0 launches/s".
#[test]
fn a_fully_resumed_run_reports_no_rate() {
    let t = TempDir::new().unwrap();
    let body = format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [8.0, 9.0]\n");
    let study = write(t.path(), "again.toml", &body);
    let args = [
        "run",
        study.to_str().unwrap(),
        "--out",
        "out",
        "--jobs",
        "1",
    ];
    let first = sweep(t.path(), &args);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    assert!(
        stderr(&first).contains("launches/s, 1 thread(s)"),
        "{}",
        stderr(&first)
    );
    let again = sweep(t.path(), &args);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    let e = stderr(&again);
    assert!(e.contains("0 launched, 2 resumed"), "{e}");
    assert!(e.contains("(all resumed, nothing launched)"), "{e}");
    assert!(!e.contains("launches/s"), "{e}");
}

/// `sweep --version`: the package version and the commit it was built from, as cargo does.
#[test]
fn version_names_the_commit() {
    let o = sweep(Path::new("."), &["--version"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).trim().to_string();
    let prefix = format!("sweep {} (", env!("CARGO_PKG_VERSION"));
    let inner = out
        .strip_prefix(&prefix)
        .and_then(|r| r.strip_suffix(')'))
        .unwrap_or_else(|| panic!("{out}"));
    if inner != "unknown commit" {
        let (hash, date) = inner.split_once(' ').unwrap_or_else(|| panic!("{out}"));
        assert!(
            hash.len() >= 7 && hash.chars().all(|c| c.is_ascii_hexdigit()),
            "{out}"
        );
        let d: Vec<&str> = date.split('-').collect();
        assert!(
            d.len() == 3 && d.iter().all(|p| p.chars().all(|c| c.is_ascii_digit())),
            "{out}"
        );
    }
}

/// `sweep check` reads a launch parameter file as well as a study (they
/// share `studies/`): valid, with the switch times of Table 1 (0.5136 / 0.6876 s, as the
/// paper publishes them); a bad value is exit 2 naming the key, as `sweep launch` says it.
#[test]
fn check_reads_a_parameter_file() {
    let t = TempDir::new().unwrap();
    let ok = write(t.path(), "c3.toml", "model = \"elastic_elastic\"\n");
    let o = sweep(t.path(), &["check", ok.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("a parameter file for `sweep launch`"), "{out}");
    assert!(
        out.contains("t_F = 0.5136") && out.contains("t_R = 0.6876"),
        "{out}"
    );
    let bad = write(t.path(), "bad.toml", "l_g = -1\n");
    let o = sweep(t.path(), &["check", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("`l_g`") && err.contains("must be > 0"),
        "{err}"
    );
    let l = sweep(t.path(), &["launch", bad.to_str().unwrap()]);
    assert_eq!(l.status.code(), Some(2));
    assert_eq!(stderr(&l), err, "check and launch refuse it alike");
}

/// Oversized input is refused before it is worked through (issue 23, item 5): a study file
/// above the 8 MiB cap (`tipoff_study::input::MAX_STUDY_BYTES`) is not parsed at all; an
/// axis listing more values than the study's cap on points is refused before any value is
/// type-checked (2 x 10^6 values: 19.9 s before, 3.4 s after, the TOML parse; measured, not
/// asserted); an unknown key of 1 MiB gets its "unknown parameter" without a suggestion
/// search over its whole length (1.66 s before, 0.07 s after; measured) and a message that
/// does not repeat it. Each exit 2 naming the key or file, under a 1 GB address-space limit.
#[test]
fn oversized_input_is_refused_early() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let limited = |args: &[&str]| {
        let o = Command::new("bash")
            .arg("-c")
            .arg("ulimit -v 1000000 && exec \"$0\" \"$@\"")
            .arg(BIN)
            .args(args)
            .current_dir(d)
            .env_remove("RUST_BACKTRACE")
            .output()
            .unwrap();
        (o.status.code(), stderr(&o))
    };
    let values = |n: usize| vec!["8.0"; n].join(", ");
    // 8 MiB + ~1 MB: two axes of 500,000 values each would pass the cap on points only
    // sharded; the file is refused by its size first.
    let big = format!(
        "[study]\nmax_points = 1000000\n[[axis]]\nparam = \"l_g\"\nvalues = [{}]\n",
        values(1_800_000)
    );
    assert!(big.len() > 8 << 20);
    write(d, "big.toml", &big);
    let (code, err) = limited(&["check", "big.toml"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("big.toml") && err.contains("above the cap of 8388608 bytes"),
        "{err}"
    );

    write(
        d,
        "long.toml",
        &format!("[[axis]]\nparam = \"l_g\"\nvalues = [{}]\n", values(20_001)),
    );
    for args in [
        &["check", "long.toml"][..],
        &["run", "long.toml", "--out", "r"],
    ] {
        let (code, err) = limited(args);
        assert_eq!(code, Some(2), "{err}");
        assert!(
            err.contains("`axis[0].values`")
                && err.contains("20001 values, more than the study's cap of 20000 points"),
            "{err}"
        );
    }

    write(
        d,
        "key.toml",
        &format!("[base]\n{} = 1\n", "a".repeat(1 << 20)),
    );
    let (code, err) = limited(&["check", "key.toml"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("unknown parameter") && err.len() < 2000,
        "{} bytes",
        err.len()
    );
    assert!(!d.join("r").exists());
}

/// A study name that a command line would read as an option (`--force`, from `name` or the
/// file stem) is refused, exit 2 naming `study.name` (issue 23, item 7): it would name the
/// results directory `results/--force`.
#[test]
fn a_study_name_may_not_start_with_a_dash() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    write(
        d,
        "s.toml",
        &format!("[study]\nname = \"--force\"\n{SMALL}"),
    );
    write(d, "-x.toml", SMALL);
    for args in [
        &["check", "s.toml"][..],
        &["run", "s.toml"],
        &["check", "--", "-x.toml"],
    ] {
        let o = sweep(d, args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("must not start with `-`"), "{args:?}: {err}");
    }
    assert!(!d.join("results").exists());
}

/// Set labels that a spreadsheet would run as formulas go into `table.csv` with a `'` before
/// them (OWASP, "CSV Injection"; issue 23, item 7); `table.json` keeps them as given, and a
/// label without a formula start is untouched.
#[test]
fn csv_cells_that_look_like_formulas_are_neutralised() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let study = write(
        d,
        "s.toml",
        &format!(
            "{SMALL}[[axis]]\nname = \"variant\"\nsets = [{{ label = \"=HYPERLINK(\\\"http://x\\\")\", l_g = 8.0 }}, {{ label = \"@SUM(A1)\", l_g = 9.0 }}, {{ label = \"plain\", l_g = 10.0 }}]\n"
        ),
    );
    let o = run_study(d, &study, "r", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("r/table.csv")).unwrap();
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let labels: Vec<String> = r.records().map(|x| x.unwrap()[1].to_string()).collect();
    assert_eq!(
        labels,
        ["'=HYPERLINK(\"http://x\")", "'@SUM(A1)", "plain"],
        "{csv}"
    );
    let table: Json =
        serde_json::from_str(&fs::read_to_string(d.join("r/table.json")).unwrap()).unwrap();
    assert_eq!(table["rows"][0]["variant"], "=HYPERLINK(\"http://x\")");
}

/// A resumed `ok` record is re-checked (issue 23, item 6): one edited to theta = 123 deg and
/// t_r = -5 s (outside the regime's 15 deg, and before t_f) is not tabulated; the rerun says
/// so, counts it in `run.json` (`rejected_records`), drops it from `points.jsonl` and
/// launches its point again, whose row then equals the first run's. The edited record has no
/// checksum, as an earlier build's records (which are resumed without one): the re-check is
/// what catches it (a record with its checksum is refused as damaged, the next test).
#[test]
fn an_edited_ok_record_is_rechecked_on_resume() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let study = write(
        d,
        "s.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [8.0, 9.0]\n"),
    );
    let o = run_study(d, &study, "r", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first = fs::read_to_string(d.join("r/table.csv")).unwrap();
    let points = fs::read_to_string(d.join("r/points.jsonl")).unwrap();
    let edited: Vec<String> = points
        .lines()
        .map(|l| {
            let mut r: Json = serde_json::from_str(l).unwrap();
            if r["index"] == 1 {
                r["outputs"]["theta_deg"] = Json::from(123.0);
                r["outputs"]["t_r"] = Json::from(-5.0);
                r.as_object_mut().unwrap().remove("sum");
            }
            r.to_string()
        })
        .collect();
    fs::write(d.join("r/points.jsonl"), edited.join("\n") + "\n").unwrap();
    let o = sweep(
        d,
        &["run", study.to_str().unwrap(), "--out", "r", "--jobs", "1"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("WARNING: 1 record(s) read back break the model's rules")
            && err.contains("point 1: theta_deg = 123 is outside the regime (|theta| <= 15 deg)"),
        "{err}"
    );
    let run: Json =
        serde_json::from_str(&fs::read_to_string(d.join("r/run.json")).unwrap()).unwrap();
    assert_eq!(
        (&run["rejected_records"], &run["resumed"]),
        (&Json::from(1), &Json::from(1)),
        "{run}"
    );
    assert_eq!(fs::read_to_string(d.join("r/table.csv")).unwrap(), first);
    let points = fs::read_to_string(d.join("r/points.jsonl")).unwrap();
    assert!(
        !points.contains("123.0") && points.lines().count() == 2,
        "{points}"
    );
}

/// A record line edited or damaged since it was written no longer matches its checksum
/// (issue 23, item 6): the rerun refuses the directory (exit 2), naming the file, the line
/// and both remedies; `--quarantine` moves the line to `points.damaged.jsonl`, says so even
/// with `--quiet`, launches its point again and writes the first run's table; records without
/// a checksum (an earlier build's) are resumed as they are.
#[test]
fn a_damaged_record_line_is_refused_or_quarantined() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let study = write(
        d,
        "s.toml",
        &format!("{SMALL}[[axis]]\nparam = \"l_g\"\nvalues = [8.0, 9.0, 10.0]\n"),
    );
    let o = run_study(d, &study, "r", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first = fs::read_to_string(d.join("r/table.csv")).unwrap();
    let points = fs::read_to_string(d.join("r/points.jsonl")).unwrap();
    assert!(
        points.lines().all(|l| l.contains(",\"sum\":\"")),
        "{points}"
    );
    // One digit of the second line's wall time changed: still a valid record, but not the
    // one written.
    let lines: Vec<&str> = points.lines().collect();
    let at = lines[1].find("\"wall_ms\":").unwrap() + "\"wall_ms\":".len();
    let digit = lines[1].as_bytes()[at];
    let other = if digit == b'9' { '1' } else { '9' };
    let edited = format!("{}{other}{}", &lines[1][..at], &lines[1][at + 1..]);
    fs::write(
        d.join("r/points.jsonl"),
        format!("{}\n{edited}\n{}\n", lines[0], lines[2]),
    )
    .unwrap();
    let args = [
        "run",
        study.to_str().unwrap(),
        "--out",
        "r",
        "--jobs",
        "1",
        "--quiet",
    ];
    let o = sweep(d, &args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("points.jsonl: line 2 is damaged: its checksum")
            && err.contains("--quarantine")
            && err.contains("--force"),
        "{err}"
    );
    let mut q = args.to_vec();
    q.push("--quarantine");
    let o = sweep(d, &q);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("WARNING: moved 1 damaged record line(s) to")
            && err.contains("points.damaged.jsonl (the first, line 2 of"),
        "{err}"
    );
    assert_eq!(
        fs::read_to_string(d.join("r/points.damaged.jsonl")).unwrap(),
        format!("{edited}\n")
    );
    let run: Json =
        serde_json::from_str(&fs::read_to_string(d.join("r/run.json")).unwrap()).unwrap();
    assert_eq!(
        (
            &run["quarantined_lines"],
            &run["resumed"],
            &run["to_compute"]
        ),
        (&Json::from(1), &Json::from(2), &Json::from(1)),
        "{run}"
    );
    assert_eq!(fs::read_to_string(d.join("r/table.csv")).unwrap(), first);

    // Records without a checksum (an earlier build's) resume as they are.
    let points = fs::read_to_string(d.join("r/points.jsonl")).unwrap();
    let bare: Vec<String> = points
        .lines()
        .map(|l| {
            let mut r: Json = serde_json::from_str(l).unwrap();
            r.as_object_mut().unwrap().remove("sum");
            r.to_string()
        })
        .collect();
    fs::write(d.join("r/points.jsonl"), bare.join("\n") + "\n").unwrap();
    let o = sweep(d, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run: Json =
        serde_json::from_str(&fs::read_to_string(d.join("r/run.json")).unwrap()).unwrap();
    assert_eq!(
        (&run["resumed"], &run["to_compute"]),
        (&Json::from(3), &Json::from(0)),
        "{run}"
    );
    assert_eq!(fs::read_to_string(d.join("r/table.csv")).unwrap(), first);
}
