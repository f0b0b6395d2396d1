//! The engine on a cheap analytic evaluator, through the public API only: a plan runs into
//! tables with the evaluator's values, a rerun resumes without evaluating anything, any thread
//! count gives the same bytes, shards merge into the same tables, a sampled design gets its
//! statistics, and the evaluator's records are never taken for the solver's (nor the
//! solver's for the evaluator's).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::{json, Map, Value as Json};
use tipoff_study::run::Shard;
use tipoff_study::{
    run, run_with, Evaluate, Evaluation, Part, Plan, Point, RunOptions, SolverId, Status,
};

/// `theta_deg = l_g g`, `t_r = l_g / 10`; failed where `l_g > 9` and `g < 9.5`, out of regime
/// where `l_g > 9` and `g > 9.5`. Counts its calls.
struct Analytic {
    id: SolverId,
    calls: AtomicUsize,
}

impl Analytic {
    fn new() -> Analytic {
        Analytic {
            id: SolverId::new("analytic", "1", "theta = l_g g"),
            calls: AtomicUsize::new(0),
        }
    }

    fn calls(&self) -> usize {
        self.calls.load(Ordering::SeqCst)
    }
}

impl Evaluate for Analytic {
    fn id(&self) -> &SolverId {
        &self.id
    }

    fn evaluate(&self, point: &Point) -> Evaluation {
        self.calls.fetch_add(1, Ordering::SeqCst);
        let p = &point.params;
        let (l, g) = (p.l_g, p.g);
        let outputs: Map<String, Json> = [
            ("theta_deg".to_string(), json!(l * g)),
            ("t_r".to_string(), json!(l / 10.0)),
            ("contact_pulled".to_string(), json!(l > g)),
        ]
        .into_iter()
        .collect();
        if l > 9.0 && g < 9.5 {
            Evaluation::failed(format!("l_g = {l} too long"))
        } else if l > 9.0 && g > 9.5 {
            Evaluation {
                status: Status::OutOfRegime,
                error: Some("both large".into()),
                outputs: Some(outputs),
            }
        } else {
            Evaluation::ok(outputs)
        }
    }
}

const GRID: &str = r#"
[study]
name = "analytic"

[base]
model = "rigid_rigid"
rigid = "true"

[[axis]]
param = "l_g"
values = [6.0, 8.0, 10.0]

[[axis]]
param = "g"
values = [9.0, 10.0]

[outputs]
columns = ["theta_deg", "t_r", "contact_pulled"]
matrices = ["theta_deg"]
"#;

fn plan(text: &str) -> Plan {
    Plan::from_str(text, Path::new("analytic.toml")).expect("the study is valid")
}

fn options(dir: &Path, jobs: usize) -> RunOptions {
    RunOptions::new(dir, jobs)
}

/// The bytes of every file in `dir` but the run-specific ones (`points.jsonl`: wall times,
/// line order; `run.json`: dates), by name.
fn deterministic_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("points.") && !n.starts_with("run.") && !n.starts_with('.'))
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect()
}

/// `table.csv` as rows of named cells.
fn table(dir: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(dir.join("table.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|row| {
            let row = row.unwrap();
            header
                .iter()
                .cloned()
                .zip(row.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn temp_dir() -> (tempfile::TempDir, PathBuf) {
    let t = tempfile::tempdir().unwrap();
    let p = t.path().join("out");
    (t, p)
}

#[test]
fn tables_hold_the_evaluators_values() {
    let plan = plan(GRID);
    let (_t, dir) = temp_dir();
    let e = Analytic::new();
    let report = run_with(&plan, &options(&dir, 2), Part::Whole, &e).unwrap();
    assert_eq!((report.points, report.computed, report.resumed), (6, 6, 0));
    assert_eq!(e.calls(), 6);
    let t = report.totals;
    assert_eq!((t.ok, t.failed, t.out_of_regime, t.invalid), (4, 1, 1, 0));

    let rows = table(&dir);
    assert_eq!(rows.len(), 6);
    let expect = [
        // l_g, g, status, theta_deg, t_r, error
        ("6.0", "9.0", "ok", "54.0", "0.6", ""),
        ("6.0", "10.0", "ok", "60.0", "0.6", ""),
        ("8.0", "9.0", "ok", "72.0", "0.8", ""),
        ("8.0", "10.0", "ok", "80.0", "0.8", ""),
        ("10.0", "9.0", "failed", "", "", "l_g = 10 too long"),
        ("10.0", "10.0", "out_of_regime", "", "", "both large"),
    ];
    for (row, (l, g, status, theta, t_r, error)) in rows.iter().zip(expect) {
        let cells = ["l_g", "g", "status", "theta_deg", "t_r", "error"].map(|c| row[c].as_str());
        assert_eq!(cells, [l, g, status, theta, t_r, error], "{row:?}");
    }
    // The matrix: first axis down, second across; only an ok point has its value there, as in
    // table.csv (docs/REGIME.md): the failed and the out-of-regime one are blank (the latter's
    // value, 100, stays in its record).
    let matrix = std::fs::read_to_string(dir.join("theta_deg.csv")).unwrap();
    assert_eq!(
        matrix,
        "l_g\\g,9.0,10.0\n6.0,54.0,60.0\n8.0,72.0,80.0\n10.0,,\n"
    );
    // The metadata names the evaluator as the solver.
    let doc: Json =
        serde_json::from_slice(&std::fs::read(dir.join("table.json")).unwrap()).unwrap();
    assert_eq!(
        doc["metadata"]["solver"],
        json!({"name": "analytic", "version": "1", "fingerprint": "theta = l_g g"})
    );
    assert_eq!(doc["metadata"]["totals"]["failed"], json!(1));
    let run_json: Json =
        serde_json::from_slice(&std::fs::read(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run_json["solver"]["name"], json!("analytic"));
    assert_eq!(run_json["launches"]["computed"], json!(6));
}

#[test]
fn a_rerun_resumes_without_evaluating() {
    let plan = plan(GRID);
    let (_t, dir) = temp_dir();
    let first = Analytic::new();
    run_with(&plan, &options(&dir, 2), Part::Whole, &first).unwrap();
    let tables = deterministic_files(&dir);

    let again = Analytic::new();
    let report = run_with(&plan, &options(&dir, 1), Part::Whole, &again).unwrap();
    assert_eq!(again.calls(), 0, "nothing is evaluated again");
    assert_eq!((report.computed, report.resumed, report.stale), (0, 6, 0));
    assert_eq!(deterministic_files(&dir), tables);

    // `--force` starts over.
    let forced = Analytic::new();
    let opts = RunOptions {
        force: true,
        ..options(&dir, 1)
    };
    let report = run_with(&plan, &opts, Part::Whole, &forced).unwrap();
    assert_eq!((forced.calls(), report.computed, report.resumed), (6, 6, 0));
    assert_eq!(deterministic_files(&dir), tables);
}

#[test]
fn one_and_two_threads_write_the_same_bytes() {
    let plan = plan(GRID);
    let mut outs = Vec::new();
    for jobs in [1, 2] {
        let (t, dir) = temp_dir();
        run_with(&plan, &options(&dir, jobs), Part::Whole, &Analytic::new()).unwrap();
        outs.push((t, deterministic_files(&dir)));
    }
    let names: Vec<&String> = outs[0].1.keys().collect();
    assert_eq!(names, ["table.csv", "table.json", "theta_deg.csv"]);
    assert_eq!(outs[0].1, outs[1].1);
}

#[test]
fn shards_merge_into_the_tables_of_one_run() {
    let plan = plan(GRID);
    let (_t, whole) = temp_dir();
    run_with(&plan, &options(&whole, 1), Part::Whole, &Analytic::new()).unwrap();

    let (_u, dir) = temp_dir();
    let e = Analytic::new();
    for k in 0..2 {
        let s = Shard::new(k, 2).unwrap();
        let r = run_with(&plan, &options(&dir, 1), Part::Shard(s), &e).unwrap();
        assert_eq!(r.computed, 3, "shard {s}");
    }
    assert_eq!(e.calls(), 6);
    let merge = Part::Merge { shards: None };
    let r = run_with(&plan, &options(&dir, 1), merge, &e).unwrap();
    assert!(r.missing.is_none());
    assert_eq!((r.computed, r.folded.files, e.calls()), (0, 2, 6));
    assert_eq!(deterministic_files(&dir), deterministic_files(&whole));
}

#[test]
fn sampled_designs_get_their_statistics() {
    let text = r#"
        [study]
        name = "sampled"
        design = "monte_carlo"
        samples = 40
        seed = 7

        [base]
        model = "rigid_rigid"
        rigid = "true"

        [[uncertain]]
        param = "l_g"
        distribution = "uniform"
        low = 6.0
        high = 9.0

        [outputs]
        columns = ["theta_deg", "t_r"]
    "#;
    let plan = plan(text);
    let (_t, dir) = temp_dir();
    let e = Analytic::new();
    let r = run_with(&plan, &options(&dir, 2), Part::Whole, &e).unwrap();
    assert_eq!((r.computed, r.totals.ok), (40, 40));
    let stats: Json =
        serde_json::from_slice(&std::fs::read(dir.join("stats.json")).unwrap()).unwrap();
    let t_r = &stats["t_r"];
    assert_eq!(t_r["n"], json!(40));
    let mean = t_r["mean"].as_f64().unwrap();
    assert!((0.6..=0.9).contains(&mean), "{mean}");
    assert_eq!(stats["metadata"]["solver"]["name"], json!("analytic"));
    assert!(dir.join("stats.csv").exists());
    assert!(
        !dir.join("sensitivity.csv").exists(),
        "not a Saltelli design"
    );
}

/// The solver and the analytic evaluator share a results directory in turn: neither resumes
/// the other's records (their keys differ), each recomputes every point and counts the other's
/// records as stale.
#[test]
fn the_solvers_records_and_the_evaluators_are_never_confused() {
    let text = "[study]\nname = \"both\"\n[base]\nmodel = \"yao_zhang\"\n\
                [[axis]]\nparam = \"l_g\"\nvalues = [7.0, 8.0]\n\
                [outputs]\ncolumns = [\"theta_deg\", \"t_r\"]\n";
    let plan = plan(text);
    let (_t, dir) = temp_dir();
    let opts = options(&dir, 1);
    let solver = run(&plan, &opts).unwrap();
    assert_eq!((solver.computed, solver.totals.ok), (2, 2));
    let solver_table = std::fs::read(dir.join("table.csv")).unwrap();

    let e = Analytic::new();
    let r = run_with(&plan, &opts, Part::Whole, &e).unwrap();
    assert_eq!((r.computed, r.resumed, r.stale, e.calls()), (2, 0, 2, 2));
    assert_ne!(std::fs::read(dir.join("table.csv")).unwrap(), solver_table);

    let again = run(&plan, &opts).unwrap();
    assert_eq!((again.computed, again.resumed, again.stale), (2, 0, 2));
    assert_eq!(std::fs::read(dir.join("table.csv")).unwrap(), solver_table);
}

/// [`Analytic`], stopping the run (its [`RunOptions::stop`]) at its `after`-th call.
struct StoppingAfter {
    inner: Analytic,
    after: usize,
    stop: tipoff_study::Stop,
}

impl Evaluate for StoppingAfter {
    fn id(&self) -> &SolverId {
        self.inner.id()
    }

    fn evaluate(&self, point: &Point) -> Evaluation {
        let e = self.inner.evaluate(point);
        if self.inner.calls() == self.after {
            self.stop.stop();
        }
        e
    }
}

#[test]
fn a_stopped_run_keeps_its_records_and_a_rerun_resumes_them() {
    let plan = plan(GRID);
    let dir = tempfile::tempdir().unwrap();
    let opts = options(dir.path(), 1);
    let stopping = StoppingAfter {
        inner: Analytic::new(),
        after: 2,
        stop: opts.stop.clone(),
    };
    // One thread: the points start one after the other, so the stop set during the second
    // leaves the other four unstarted.
    let err = run_with(&plan, &opts, Part::Whole, &stopping).unwrap_err();
    match &err {
        tipoff_study::RunError::Stopped { done, left, .. } => assert_eq!((*done, *left), (2, 4)),
        e => panic!("expected Stopped, got {e}"),
    }
    assert!(err.to_string().contains("a rerun resumes"), "{err}");
    assert!(
        !dir.path().join("table.csv").exists(),
        "no tables after a stop"
    );
    let lines = std::fs::read_to_string(dir.path().join("points.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 2);

    let again = Analytic::new();
    let report = run_with(&plan, &options(dir.path(), 2), Part::Whole, &again).unwrap();
    assert_eq!((again.calls(), report.resumed, report.computed), (4, 2, 4));
    let whole = tempfile::tempdir().unwrap();
    run_with(
        &plan,
        &options(whole.path(), 1),
        Part::Whole,
        &Analytic::new(),
    )
    .unwrap();
    assert_eq!(
        deterministic_files(dir.path()),
        deterministic_files(whole.path())
    );
}
