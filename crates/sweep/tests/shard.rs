//! Sharded runs through the real `sweep` binary: the round-robin partition (every
//! point in exactly one shard, for several N, N above the point count included), the merge's
//! tables byte for byte those of a single run, a missing shard (exit 1, its points listed by
//! shard, no tables), resume after a merge, the shard taken from SLURM and Kubernetes
//! variables, the locks (shards side by side, a second copy of a shard and a whole run refused)
//! and bad `--shard` values (exit 2, naming the rule).

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value as Json;
use tempfile::TempDir;
use tipoff_study::run::lock::DirLock;

mod common;
use common::{stderr, BIN};

/// 14 points (7 x 2), truly rigid bodies: well under a millisecond a launch.
const STUDY: &str = "[base]\nmodel = \"rigid_rigid\"\nrigid = \"true\"\n[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 12.0\nsteps = 6\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n";
const POINTS: usize = 14;

fn study(t: &TempDir, text: &str) -> PathBuf {
    let p = t.path().join("sh.toml");
    fs::write(&p, text).unwrap();
    p
}

fn sweep(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args).env_remove("RUST_BACKTRACE");
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
        "AWS_BATCH_JOB_ARRAY_INDEX",
    ] {
        c.env_remove(v);
    }
    c.envs(env.iter().copied());
    c.output().expect("the sweep binary runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(o: Output) -> String {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    stderr(&o)
}

/// The grid indices of the records of a points file, sorted (a shard writes in completion
/// order).
fn indices(path: &Path) -> Vec<usize> {
    let mut v = file_indices(path);
    v.sort();
    v
}

/// The grid indices of the records of a points file, in file order.
fn file_indices(path: &Path) -> Vec<usize> {
    fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| {
            serde_json::from_str::<Json>(l).unwrap()["index"]
                .as_u64()
                .unwrap() as usize
        })
        .collect()
}

/// Every file of a single run's tables: table.csv, table.json and the matrices.
fn table_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv") || n == "table.json")
        .collect();
    v.sort();
    v
}

fn assert_same_tables(single: &Path, merged: &Path) {
    let files = table_files(single);
    assert!(
        files.contains(&"table.csv".to_string()) && files.contains(&"table.json".to_string()),
        "{files:?}"
    );
    assert_eq!(files, table_files(merged));
    for f in files {
        assert!(
            fs::read(single.join(&f)).unwrap() == fs::read(merged.join(&f)).unwrap(),
            "{f} differs between {} and {}",
            single.display(),
            merged.display()
        );
    }
}

fn single(t: &TempDir, st: &Path) -> PathBuf {
    let out = t.path().join("single");
    ok(sweep(
        &["run", s(st), "--out", s(&out), "--jobs", "2", "--quiet"],
        &[],
    ));
    out
}

fn shard_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("points.") && n.contains("-of-"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_point_is_in_exactly_one_shard_and_the_merge_is_a_single_run() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let reference = single(&t, &st);
    assert!(
        table_files(&reference).len() > 2,
        "the matrices are compared too"
    );
    for n in [1, 2, 3, 5, 20] {
        let out = t.path().join(format!("n{n}"));
        let mut seen = vec![0; POINTS];
        for k in 0..n {
            let e = ok(sweep(
                &[
                    "run",
                    s(&st),
                    "--out",
                    s(&out),
                    "--shard",
                    &format!("{k}/{n}"),
                    "--jobs",
                    "1",
                ],
                &[],
            ));
            assert!(e.contains(&format!("shard {k}/{n}")), "{e}");
            let idx = indices(&out.join(format!("points.{k}-of-{n}.jsonl")));
            let expected: Vec<usize> = (0..POINTS).filter(|i| i % n == k).collect();
            let got: BTreeSet<usize> = idx.iter().copied().collect();
            assert_eq!(
                got.into_iter().collect::<Vec<_>>(),
                expected,
                "shard {k}/{n}"
            );
            assert_eq!(idx.len(), expected.len(), "shard {k}/{n}: each point once");
            for i in idx {
                seen[i] += 1;
            }
            assert!(!out.join("table.csv").exists(), "a shard writes no tables");
            let run: Json = serde_json::from_str(
                &fs::read_to_string(out.join(format!("run.{k}-of-{n}.json"))).unwrap(),
            )
            .unwrap();
            assert_eq!(run["shard"]["index"], k);
            assert_eq!(run["shard"]["count"], n);
            assert!(run["finished"].is_string());
        }
        assert!(seen.iter().all(|&c| c == 1), "N = {n}: {seen:?}");
        assert!(!out.join("points.jsonl").exists());
        let e = ok(sweep(&["merge", s(&st), "--out", s(&out)], &[]));
        assert!(
            e.contains(&format!("{n} shard file(s) folded ({POINTS} records)")),
            "{e}"
        );
        assert_same_tables(&reference, &out);
        assert!(shard_files(&out).is_empty(), "folded into points.jsonl");
        let mut merged = indices(&out.join("points.jsonl"));
        assert_eq!(merged.len(), POINTS);
        merged.dedup();
        assert_eq!(
            merged,
            (0..POINTS).collect::<Vec<_>>(),
            "grid order, each once"
        );
        // Idempotent: a second merge writes the same bytes.
        let before = fs::read(out.join("table.json")).unwrap();
        let e = ok(sweep(&["merge", s(&st), "--out", s(&out)], &[]));
        assert!(e.contains("0 shard file(s) folded"), "{e}");
        assert_eq!(fs::read(out.join("table.json")).unwrap(), before);
        assert_same_tables(&reference, &out);
    }
}

#[test]
fn a_repeated_point_is_launched_once_by_the_shard_of_its_first_index() {
    let t = TempDir::new().unwrap();
    // Indices 0 and 2 have the same parameters; 2 is in shard 2/3, 0 in shard 0/3.
    let st = study(&t, "[base]\nmodel = \"rigid_rigid\"\nrigid = \"true\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0, 6.0, 8.0]\n");
    let reference = single(&t, &st);
    let out = t.path().join("sh");
    for k in 0..3 {
        ok(sweep(
            &[
                "run",
                s(&st),
                "--out",
                s(&out),
                "--shard",
                &format!("{k}/3"),
                "--quiet",
            ],
            &[],
        ));
    }
    assert_eq!(indices(&out.join("points.0-of-3.jsonl")), [0, 3]);
    assert_eq!(indices(&out.join("points.1-of-3.jsonl")), [1]);
    assert!(indices(&out.join("points.2-of-3.jsonl")).is_empty());
    ok(sweep(&["merge", s(&st), "--out", s(&out)], &[]));
    assert_same_tables(&reference, &out);
}

#[test]
fn a_missing_shard_is_listed_and_a_plain_run_launches_only_its_points() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let reference = single(&t, &st);
    let out = t.path().join("sh");
    for k in [0, 2] {
        ok(sweep(
            &[
                "run",
                s(&st),
                "--out",
                s(&out),
                "--shard",
                &format!("{k}/4"),
                "--quiet",
            ],
            &[],
        ));
    }
    // Shard 3 started and died: its run file says it never finished.
    let mut run3: Json =
        serde_json::from_str(&fs::read_to_string(out.join("run.2-of-4.json")).unwrap()).unwrap();
    run3["finished"] = Json::Null;
    run3["shard"]["index"] = 3.into();
    fs::write(out.join("run.3-of-4.json"), run3.to_string()).unwrap();
    let o = sweep(&["merge", s(&st), "--out", s(&out)], &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("no tables written: 7 of 14 points have no record"),
        "{e}"
    );
    assert!(
        e.contains("shard 1/4: 4 missing (no run.1-of-4.json: never started): indices 1, 5, 9, 13"),
        "{e}"
    );
    assert!(e.contains("shard 3/4: 3 missing (started "), "{e}");
    assert!(e.contains("never finished"), "{e}");
    assert!(e.contains("indices 3, 7, 11\n"), "{e}");
    assert!(e.contains("--array=1,3"), "{e}");
    assert!(!e.contains("shard 0/4") && !e.contains("shard 2/4"), "{e}");
    assert!(!out.join("table.csv").exists() && !out.join("table.json").exists());
    // The records found were folded all the same; a second merge says the same.
    assert!(shard_files(&out).is_empty());
    assert_eq!(indices(&out.join("points.jsonl")).len(), 7);
    let o = sweep(&["merge", s(&st), "--out", s(&out), "--shards", "4"], &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("shard 1/4: 4 missing"),
        "{}",
        stderr(&o)
    );
    // A rerun of shard 1 after the merge launches its points only; a plain run the rest.
    let e = ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "1/4"],
        &[],
    ));
    assert!(e.contains("4 launched, 0 resumed"), "{e}");
    let e = ok(sweep(
        &["run", s(&st), "--out", s(&out), "--jobs", "1"],
        &[],
    ));
    assert!(e.contains("3 launched, 11 resumed"), "{e}");
    assert_same_tables(&reference, &out);
    // Resume after the merge: nothing left to launch, by any kind of run.
    let e = ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "3/4"],
        &[],
    ));
    assert!(e.contains("0 launched, 3 resumed"), "{e}");
    let e = ok(sweep(&["run", s(&st), "--out", s(&out)], &[]));
    assert!(e.contains("0 launched, 14 resumed"), "{e}");
    ok(sweep(&["merge", s(&st), "--out", s(&out)], &[]));
    assert_same_tables(&reference, &out);
}

#[test]
fn failed_launches_do_not_fail_a_shard_but_the_merge_says_so() {
    let t = TempDir::new().unwrap();
    // Five steps are too few for any launch: every point fails.
    let st = study(&t, "[base]\nn_v = 2\nn_g = 2\nsolver.max_steps = 5\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n");
    let out = t.path().join("sh");
    for k in 0..2 {
        let e = ok(sweep(
            &[
                "run",
                s(&st),
                "--out",
                s(&out),
                "--shard",
                &format!("{k}/2"),
            ],
            &[],
        ));
        assert!(e.contains(" failed"), "{e}");
    }
    let o = sweep(&["merge", s(&st), "--out", s(&out)], &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("3 failed"), "{}", stderr(&o));
    assert!(
        out.join("table.csv").exists(),
        "failed rows are rows: the tables are complete"
    );
}

#[test]
fn the_shard_comes_from_slurm_or_kubernetes_variables() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let out = t.path().join("env");
    // An array 5-7: task 6 is shard 1 of 3.
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "6"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
    ];
    let e = ok(sweep(&["run", s(&st), "--out", s(&out)], &slurm));
    assert!(e.contains("shard 1/3 (SLURM array task 6 of 5..7)"), "{e}");
    assert_eq!(indices(&out.join("points.1-of-3.jsonl")), [1, 4, 7, 10, 13]);
    // --shard wins over the variables.
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "0/3", "--quiet"],
        &slurm,
    ));
    assert_eq!(indices(&out.join("points.0-of-3.jsonl")), [0, 3, 6, 9, 12]);
    // Kubernetes Indexed Job: the index from JOB_COMPLETION_INDEX, the count from --shards.
    let e = ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shards", "3"],
        &[("JOB_COMPLETION_INDEX", "2")],
    ));
    assert!(
        e.contains("shard 2/3 (--shards 3, JOB_COMPLETION_INDEX = 2)"),
        "{e}"
    );
    assert_eq!(indices(&out.join("points.2-of-3.jsonl")), [2, 5, 8, 11]);
    ok(sweep(&["merge", s(&st), "--out", s(&out)], &[]));
    // Wrong or missing variables: exit 2, naming them.
    for (args, env, needle) in [
        (
            vec!["--shards", "3"],
            vec![],
            "none is set; give --shard K/3",
        ),
        (
            vec!["--shards", "3"],
            vec![("JOB_COMPLETION_INDEX", "3")],
            "JOB_COMPLETION_INDEX = 3: the shard index K must be below the shard count N = 3",
        ),
        (
            vec![],
            vec![("SLURM_ARRAY_TASK_ID", "2")],
            "SLURM_ARRAY_TASK_COUNT is not",
        ),
        (
            vec![],
            vec![
                ("SLURM_ARRAY_TASK_ID", "9"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
            "not contiguous",
        ),
    ] {
        let mut a = vec!["run", s(&st), "--out", s(&out)];
        a.extend(args);
        let o = sweep(&a, &env);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{needle}: {}", stderr(&o));
    }
}

#[test]
fn bad_shard_values_exit_2_naming_the_rule() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let out = t.path().join("bad");
    for (args, needle) in [
        (vec!["--shard", "4/4"], "the shard index K must be below the shard count N = 4 (shards are numbered 0 to 3), not 4"),
        (vec!["--shard", "1/0"], "the shard count N must be at least 1, not 0"),
        (vec!["--shard", "one/4"], "expected K/N (shard K of N, 0 <= K < N, e.g. 0/4), not `one/4`"),
        (vec!["--shard", "1"], "expected K/N"),
        (vec!["--shards", "0"], "the shard count must be at least 1, not 0"),
        (vec!["--shard", "0/2", "--plot"], "--plot"),
        (vec!["--shard", "0/2", "--shards", "2"], "cannot be used with"),
    ] {
        let mut a = vec!["run", s(&st), "--out", s(&out)];
        a.extend(args.iter().copied());
        let o = sweep(&a, &[]);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("--shard"), "{args:?} names the flag: {}", stderr(&o));
    }
    assert!(!out.exists(), "nothing ran");
}

#[test]
fn shards_run_side_by_side_but_a_second_copy_or_a_whole_run_is_refused() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let out = t.path().join("lk");
    fs::create_dir_all(&out).unwrap();
    // This process holds shard 0/2, as a running `sweep run --shard 0/2` would.
    let held = DirLock::acquire_shard(&out, ".sweep.0-of-2.lock", "sh", false, |_| ()).unwrap();
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "1/2", "--quiet"],
        &[],
    ));
    let o = sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "0/2", "--quiet"],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is in use by another sweep run")
            && stderr(&o).contains(".sweep.0-of-2.lock"),
        "{}",
        stderr(&o)
    );
    for cmd in [vec!["run"], vec!["merge"]] {
        let mut a = cmd.clone();
        a.extend([s(&st), "--out", s(&out)]);
        let o = sweep(&a, &[]);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        let e = stderr(&o);
        assert!(
            e.contains("shards, as their lock files say: shard 0-of-2: pid "),
            "{cmd:?}: {e}"
        );
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
    }
    assert!(
        out.join("points.1-of-2.jsonl").exists(),
        "nothing was folded while a shard ran"
    );
    drop(held);
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "0/2", "--quiet"],
        &[],
    ));
    ok(sweep(&["merge", s(&st), "--out", s(&out), "--quiet"], &[]));
}

#[test]
fn force_on_a_whole_run_discards_the_shard_files_too() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let out = t.path().join("f");
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "0/2", "--quiet"],
        &[],
    ));
    let e = ok(sweep(&["run", s(&st), "--out", s(&out), "--force"], &[]));
    assert!(e.contains("14 launched, 0 resumed"), "{e}");
    assert!(shard_files(&out).is_empty() && !out.join("run.0-of-2.json").exists());
}

#[test]
fn above_200000_launches_a_study_runs_only_sharded() {
    let t = TempDir::new().unwrap();
    // 250 000 points, truly rigid (the plan is expanded, nothing launches).
    let st = study(&t, "[study]\nmax_points = 250000\n[base]\nmodel = \"rigid_rigid\"\nrigid = \"true\"\n[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 12.0\npoints = 500\n[[axis]]\nparam = \"r1_d\"\nfrom = 2.0\nto = 3.0\npoints = 500\n");
    let out = t.path().join("big");
    let o = sweep(&["run", s(&st), "--out", s(&out)], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("(250000 points) has 250000 points to launch in one process, more than the 200000 one process launches: run it sharded, in at least 2 shards"), "{e}");
    assert!(
        !out.join("points.jsonl").exists() && !out.join("run.json").exists(),
        "nothing ran"
    );
    // The cap itself: at most 10^6.
    let st = study(
        &t,
        "[study]\nmax_points = 1000001\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0]\n",
    );
    let o = sweep(&["check", s(&st)], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`study.max_points`: must lie in 1..=1000000, not 1000001"),
        "{}",
        stderr(&o)
    );
}

/// Shards of another count N on one directory at once are refused (issue 23, item 7): their
/// partitions `i % N` overlap (0/2 and 1/3 share every sixth index), so points would be
/// computed twice (166 of 1,000 in the probe). A shard of 3 refuses while one of 2
/// runs, exit 2 naming it; another shard of 2 runs beside it; the shard of 3 runs once the
/// other count is gone.
#[test]
fn a_second_shard_count_on_one_directory_is_refused() {
    let t = TempDir::new().unwrap();
    let st = study(&t, STUDY);
    let out = t.path().join("n");
    fs::create_dir_all(&out).unwrap();
    // This process holds shard 0/2, as a running `sweep run --shard 0/2` would.
    let held = DirLock::acquire_shard(&out, ".sweep.0-of-2.lock", "sh", false, |_| ()).unwrap();
    let o = sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "1/3", "--quiet"],
        &[],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("is in use by shard 0-of-2 of another shard count than this run's 3")
            && e.contains(&format!("pid {}", std::process::id())),
        "{e}"
    );
    assert!(!out.join("points.1-of-3.jsonl").exists(), "nothing ran");
    // The same count runs beside it.
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "1/2", "--quiet"],
        &[],
    ));
    drop(held);
    ok(sweep(
        &["run", s(&st), "--out", s(&out), "--shard", "1/3", "--quiet"],
        &[],
    ));
}
