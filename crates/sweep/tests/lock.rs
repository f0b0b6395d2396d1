//! One run at a time per results directory, through the real `sweep` binary: a second run
//! refuses naming the holder or, with `--wait`, waits and resumes; a holder killed with
//! SIGKILL blocks nobody; temporary files never outlive a kill or a full disk; and the tables
//! are those of a single run.
//!
//! Where a test needs a holder that stays put, this test process takes the directory's lock
//! itself ([`DirLock`], what `sweep run` takes), so nothing depends on how fast a run is.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value as Json;
use tempfile::TempDir;
use tipoff_study::run::lock::{DirLock, LOCK_FILE};

mod common;
use common::{stderr, BIN};

/// 600 points of two modes per beam (~2 ms a launch in release: ~1.5 s on one thread).
const STUDY: &str = "[base]\nn_v = 2\nn_g = 2\n[[axis]]\nparam = \"l_g\"\nfrom = 5.0\nto = 12.0\nsteps = 199\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5, 3.7]\n";
const POINTS: usize = 600;

const REFUSAL: &str = "is in use by another sweep run";

fn study(t: &TempDir) -> PathBuf {
    let p = t.path().join("lk.toml");
    fs::write(&p, STUDY).unwrap();
    p
}

/// `sweep run STUDY --out OUT EXTRA`, on one thread unless `extra` says otherwise.
fn command(study: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.arg("run").arg(study).arg("--out").arg(out);
    if !extra.contains(&"--jobs") {
        c.args(["--jobs", "1"]);
    }
    c.args(extra).env_remove("RUST_BACKTRACE");
    c
}

fn run(study: &Path, out: &Path, extra: &[&str]) -> Output {
    command(study, out, extra).output().unwrap()
}

fn spawn(study: &Path, out: &Path, extra: &[&str]) -> Child {
    command(study, out, extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// A complete single run of the study, on two threads, the tables to compare with.
fn reference(t: &TempDir, study: &Path) -> PathBuf {
    let dir = t.path().join("reference");
    let o = run(study, &dir, &["--jobs", "2", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    dir
}

/// The deterministic files of a results directory: the tables and every matrix.
fn tables(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n == "table.json" || n.ends_with(".csv"))
        .map(|n| {
            let bytes = fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect();
    files.sort();
    files
}

fn assert_same_tables(reference: &Path, dir: &Path) {
    let (a, b) = (tables(reference), tables(dir));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    assert!(
        a.len() >= 3,
        "table.csv, table.json and matrices: {:?}",
        names(&a)
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs from a single run's");
    }
}

/// Files of `dir` that are temporary files of an atomic write (this or the older naming).
fn temporaries(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

fn lines(dir: &Path) -> usize {
    fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .matches('\n')
        .count()
}

fn run_json(dir: &Path) -> Json {
    serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap()
}

/// Wait until the lock file names process `pid` (it holds the lock) and `points.jsonl` has
/// at least `min_lines` lines.
fn wait_for_holder(dir: &Path, pid: u32, min_lines: usize) {
    let start = Instant::now();
    loop {
        let text = fs::read_to_string(dir.join(LOCK_FILE)).unwrap_or_default();
        let n = fs::read_to_string(dir.join("points.jsonl"))
            .map(|s| s.matches('\n').count())
            .unwrap_or(0);
        if text.contains(&format!("\"pid\":{pid},")) && n >= min_lines {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "pid {pid} never held {} ({n} lines)",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn a_run_into_a_held_directory_refuses_at_once_naming_the_holder() {
    let t = TempDir::new().unwrap();
    let study = study(&t);
    let reference = reference(&t, &study);
    let out = t.path().join("out");
    fs::create_dir(&out).unwrap();
    let lock = DirLock::acquire(&out, "the-holder", false, |_| ()).unwrap();
    let start = Instant::now();
    let o = run(&study, &out, &["--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(start.elapsed() < Duration::from_secs(10), "refused at once");
    assert!(err.contains(REFUSAL), "{err}");
    assert!(
        err.contains(&format!("pid {} on host", std::process::id())),
        "{err}"
    );
    assert!(err.contains("study the-holder"), "{err}");
    assert!(err.contains("--wait"), "{err}");
    // It touched nothing: no records, no run.json, no temporary file.
    let mut left: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, [LOCK_FILE]);
    // --force does not break the lock either.
    let o = run(&study, &out, &["--quiet", "--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    drop(lock);
    let o = run(&study, &out, &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(lines(&out), POINTS);
    assert_same_tables(&reference, &out);
}

#[test]
fn wait_starts_when_the_holder_releases_and_resumes_its_points() {
    let t = TempDir::new().unwrap();
    let study = study(&t);
    let reference = reference(&t, &study);
    let out = t.path().join("out");
    fs::create_dir(&out).unwrap();
    let lock = DirLock::acquire(&out, "the-holder", false, |_| ()).unwrap();
    let mut waiter = spawn(&study, &out, &["--wait"]);
    std::thread::sleep(Duration::from_millis(500));
    assert!(waiter.try_wait().unwrap().is_none(), "still waiting");
    assert!(
        !out.join("run.json").exists(),
        "nothing written while waiting"
    );
    // The holder computes every point (here: the reference run's records), then releases.
    fs::copy(reference.join("points.jsonl"), out.join("points.jsonl")).unwrap();
    drop(lock);
    let o = waiter.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains(&format!("{REFUSAL} (pid {} on host", std::process::id()))
            && err.contains("waiting for it to finish"),
        "{err}"
    );
    let meta = run_json(&out);
    assert_eq!(meta["resumed"], POINTS, "{meta}");
    assert_eq!(meta["to_compute"], 0, "{meta}");
    assert_eq!(lines(&out), POINTS);
    assert_same_tables(&reference, &out);
}

#[test]
fn two_concurrent_runs_one_refuses_and_the_tables_are_a_single_runs() {
    let t = TempDir::new().unwrap();
    let study = study(&t);
    let reference = reference(&t, &study);
    let out = t.path().join("out");

    // A fresh run, and a second one started while the first holds the directory.
    let first = spawn(&study, &out, &["--quiet"]);
    wait_for_holder(&out, first.id(), 1);
    let o = run(&study, &out, &["--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("{REFUSAL} (pid {} on host", first.id())),
        "{err}"
    );
    let o = first.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(lines(&out), POINTS, "one line per point");
    assert_same_tables(&reference, &out);

    // Pairs started at the same instant (fresh, then resuming): each either runs or refuses
    // with the lock message -- never a clash of temporary files -- and one always runs.
    for trial in 0..4 {
        if trial == 0 {
            fs::remove_file(out.join("points.jsonl")).unwrap();
        }
        let pair = [
            spawn(&study, &out, &["--quiet"]),
            spawn(&study, &out, &["--quiet"]),
        ];
        let outputs: Vec<Output> = pair.map(|c| c.wait_with_output().unwrap()).into();
        let mut ran = 0;
        for o in &outputs {
            match o.status.code() {
                Some(0) => ran += 1,
                Some(2) if stderr(o).contains(REFUSAL) => {}
                other => panic!("trial {trial}: exit {other:?}: {}", stderr(o)),
            }
        }
        assert!(ran >= 1, "trial {trial}: neither ran");
        assert_eq!(lines(&out), POINTS, "trial {trial}: one line per point");
        assert_same_tables(&reference, &out);
        assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
    }
}

#[test]
fn a_killed_holder_blocks_nobody_and_its_temporaries_are_removed() {
    let t = TempDir::new().unwrap();
    let study = study(&t);
    let reference = reference(&t, &study);
    let out = t.path().join("out");
    let mut first = spawn(&study, &out, &["--quiet"]);
    wait_for_holder(&out, first.id(), 10);
    first.kill().unwrap(); // SIGKILL: no destructor runs
    first.wait().unwrap();
    // Its text is still there, but the operating system released its lock.
    let text = fs::read_to_string(out.join(LOCK_FILE)).unwrap();
    assert!(text.contains(&format!("\"pid\":{},", first.id())), "{text}");
    // What a run killed in the middle of a table write leaves, and files that are not ours.
    let leftovers = [
        ".sweep-table.csv.Xy12Ab.tmp",
        "table.csv.tmp",
        "run.json.tmp",
    ];
    for f in leftovers {
        fs::write(out.join(f), vec![b'x'; 200_000]).unwrap();
    }
    fs::write(out.join("notes.tmp"), "mine").unwrap();
    fs::write(out.join(".sweep-notes.txt"), "mine").unwrap();

    let start = Instant::now();
    let o = run(&study, &out, &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(start.elapsed() < Duration::from_secs(60));
    let meta = run_json(&out);
    assert!(meta["resumed"].as_u64().unwrap() >= 10, "{meta}");
    assert_eq!(lines(&out), POINTS);
    assert_same_tables(&reference, &out);
    for f in leftovers {
        assert!(!out.join(f).exists(), "{f} left behind");
    }
    assert_eq!(temporaries(&out), ["notes.tmp"]);
    assert!(out.join(".sweep-notes.txt").exists());
    // Released cleanly: the lock file stays, empty.
    assert_eq!(fs::read_to_string(out.join(LOCK_FILE)).unwrap(), "");
}

/// A full disk while the tables are written, simulated by a file size limit (`ulimit -f`,
/// SIGXFSZ ignored so the write fails with EFBIG): the run exits 2 naming the file, the
/// previous table stays whole, and no temporary file is left.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_while_writing_the_tables_leaves_no_temporary_file() {
    let t = TempDir::new().unwrap();
    let study = study(&t);
    let reference = reference(&t, &study);
    let before = tables(&reference);
    let table = fs::read(reference.join("table.csv")).unwrap();
    assert!(table.len() > 100 * 1024, "table.csv exceeds the limit");
    let script = format!(
        "trap '' XFSZ; ulimit -f 64; exec '{BIN}' run '{}' --out '{}' --jobs 1 --quiet",
        study.display(),
        reference.display()
    );
    let o = Command::new("bash").args(["-c", &script]).output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let path = reference.join("table.csv");
    assert!(
        err.contains(&format!("cannot write {}", path.display())),
        "{err}"
    );
    assert!(
        temporaries(&reference).is_empty(),
        "{:?}",
        temporaries(&reference)
    );
    assert_eq!(
        fs::read(&path).unwrap(),
        table,
        "the previous table stays whole"
    );
    // The next run, with room, writes the same tables.
    let o = run(&study, &reference, &["--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(tables(&reference) == before, "the same tables as before");
}
