//! Running a plan: resume, parallel launches, `points.jsonl`, tables, `run.json`.
//!
//! One launch is one rayon task (`with_max_len(1)`, so a slow pseudo-rigid launch never holds
//! up a batch of others) in a local pool of `jobs` threads; each solve is sequential. Workers
//! send finished records over a channel to the calling thread, which appends each as one line
//! to `points.jsonl` and flushes it, so a killed run loses only the launches in flight. When
//! all are done, the tables are written from the records in grid order.
//!
//! A run holds the results directory's lock ([`lock`]) from start to end: a second run into
//! the same directory refuses at once, naming the holder (or, with [`RunOptions::wait`], waits
//! for it and then resumes from what it wrote). Holding it, the run first deletes the temporary
//! files a killed run may have left (`.sweep-*.tmp`, and the older `<file>.tmp`): no other
//! process can be writing them.
//!
//! [`run_part`] runs a part of the work: one shard (`sweep run --shard K/N`: its points only,
//! into its own files, no tables; [`shard`]), or the merge (`sweep merge`: fold the shards'
//! records, tabulate, launch nothing). A whole run folds the shard files too, so a plain
//! `sweep run` after the shards launches only the missing points.

pub mod lock;
pub mod shard;

use std::collections::{HashMap, HashSet};
use std::fs::OpenOptions;
use std::io::{IsTerminal, Write};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant, SystemTime};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Map, Value as Json};

use crate::error::RunError;
use crate::outputs;
use crate::record::{self, point_key_of, solver_id, Kept, LineAt, PointRecord, SolverId, Status};
use crate::study::{Plan, Point, HARD_MAX_POINTS};
use crate::table::{self, write_atomic, Totals, TEMP_PREFIX, TEMP_SUFFIX};
use lock::DirLock;
pub use shard::Shard;

/// The record file.
pub const POINTS_FILE: &str = "points.jsonl";
/// The run-specific metadata (dates, wall times, threads).
pub const RUN_FILE: &str = "run.json";

/// How to run a plan.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Threads of the local pool (>= 1).
    pub jobs: usize,
    /// Results directory.
    pub out_dir: PathBuf,
    /// Discard earlier results in `out_dir` and start over.
    pub force: bool,
    /// Show a progress bar (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Print what is about to run to stderr.
    pub verbose: bool,
    /// If another run holds the results directory, wait for it to finish (and then resume
    /// what it wrote) instead of refusing.
    pub wait: bool,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// Results directory.
    pub out_dir: PathBuf,
    /// Grid points.
    pub points: usize,
    /// Distinct parameter sets among them.
    pub unique: usize,
    /// Records taken over from an earlier run.
    pub resumed: usize,
    /// Records computed now.
    pub computed: usize,
    /// Records of another solver build that were ignored.
    pub stale: usize,
    /// Whether an incomplete last line (an interrupted run) was dropped.
    pub truncated_tail: bool,
    /// Counts over the grid points.
    pub totals: Totals,
    /// Wall time of the whole run.
    pub wall: Duration,
    /// Threads used.
    pub jobs: usize,
    /// The part of the work this run did.
    pub part: Part,
    /// What folding the shards' record files into `points.jsonl` found (whole runs, merges).
    pub folded: shard::Folded,
    /// A merge that found points without a record: which, by shard (no tables written).
    pub missing: Option<shard::Missing>,
}

/// The part of a study's work a run does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// Every point: fold the shard files, launch what has no record, write the tables.
    Whole,
    /// Fold the shard files and write the tables, launching nothing (`sweep merge`); with
    /// points missing, write no tables and report them, grouped by `shards` (or by the count
    /// of the `run.K-of-N.json` files).
    Merge {
        /// The shard count to group missing points by.
        shards: Option<usize>,
    },
    /// One shard: its points only, records into `points.K-of-N.jsonl`, no tables.
    Shard(Shard),
}

impl RunReport {
    /// Whether every point is ok (exit code 0).
    pub fn all_ok(&self) -> bool {
        self.totals.ok == self.totals.points
    }
}

fn now_text() -> String {
    humantime::format_rfc3339_seconds(SystemTime::now()).to_string()
}

/// Compute one point (never panics: a solver panic is a failed record).
pub fn compute(plan: &Plan, pt: &Point, key: &str) -> PointRecord {
    let t = Instant::now();
    let (status, error, outputs) = match &pt.invalid {
        Some(e) => (Status::Invalid, Some(e.to_string()), None),
        None => match catch_unwind(AssertUnwindSafe(|| tipoff::takeoff(&pt.params))) {
            Ok(Ok(s)) => (Status::Ok, None, Some(outputs::extract(&pt.params, &s))),
            Ok(Err(tipoff::SolveError::OutOfRegime(o))) => (
                Status::OutOfRegime,
                Some(o.to_string()),
                o.summary.as_ref().map(|s| outputs::extract(&pt.params, s)),
            ),
            // Resting shoes on a design that does not rest on them: a rule of the model the
            // design breaks (found by its static equilibrium, not by `validate`).
            Ok(Err(e @ tipoff::SolveError::NotAtRest { .. })) => {
                (Status::Invalid, Some(e.to_string()), None)
            }
            Ok(Err(e)) => (Status::Failed, Some(e.to_string()), None),
            Err(payload) => {
                let msg = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown panic".into());
                (
                    Status::Failed,
                    Some(format!("the solver panicked: {msg}")),
                    None,
                )
            }
        },
    };
    let wall_ms = (t.elapsed().as_secs_f64() * 1e6).round() / 1e3;
    let axes: Map<String, Json> = plan
        .axes
        .iter()
        .zip(&pt.coords)
        .map(|(a, &i)| (a.name.clone(), a.values[i].label()))
        .collect();
    PointRecord {
        study: plan.name.clone(),
        plan: plan.resume_sha256.clone(),
        key: key.to_string(),
        index: pt.index,
        axes,
        status,
        error,
        wall_ms,
        outputs,
        params: serde_json::value::RawValue::from_string(pt.params_json.clone())
            .expect("canonical JSON"),
        derived: record::derived(&pt.params),
    }
}

fn remove_if_exists(path: &Path) -> Result<(), RunError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(RunError::io("remove", path)(e)),
        _ => Ok(()),
    }
}

/// The files a run writes: records, run metadata, tables, every matrix the output catalogue
/// can name, and the statistics files of sampled designs.
fn results_files() -> impl Iterator<Item = String> {
    [POINTS_FILE, RUN_FILE, "table.csv", "table.json"]
        .into_iter()
        .map(String::from)
        .chain(outputs::CATALOG.iter().map(|o| format!("{}.csv", o.name)))
        .chain(crate::export::ALL_FILES.iter().map(|f| f.to_string()))
}

/// `--force`: delete every file a run writes, the shards' included.
fn discard_results(dir: &Path) -> Result<(), RunError> {
    for f in results_files() {
        remove_if_exists(&dir.join(f))?;
    }
    for (_, f) in shard::points_files(dir)?
        .into_iter()
        .chain(shard::run_files(dir)?)
    {
        remove_if_exists(&f)?;
    }
    Ok(())
}

/// Delete the temporary files of atomic writes that a killed run left in `dir`: every
/// `.sweep-*.tmp` file, and the `<file>.tmp` of each results file (the name used before they
/// were unique). Only call it holding the directory's lock.
fn remove_leftover_temporaries(dir: &Path) -> Result<(), RunError> {
    let entries = std::fs::read_dir(dir).map_err(RunError::io("list", dir))?;
    for entry in entries {
        let entry = entry.map_err(RunError::io("list", dir))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && name.starts_with(TEMP_PREFIX) && name.ends_with(TEMP_SUFFIX) {
            remove_if_exists(&entry.path())?;
        }
    }
    for f in results_files() {
        remove_if_exists(&dir.join(format!("{f}.tmp")))?;
    }
    Ok(())
}

fn progress_bar(len: usize, show: bool, name: &str) -> ProgressBar {
    if !show || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    let style =
        ProgressStyle::with_template("{prefix} {wide_bar} {pos}/{len} {rate} ETA {eta} {msg}")
            .expect("valid template")
            .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1} launches/s", s.per_sec());
            });
    pb.set_style(style);
    pb.set_prefix(name.to_string());
    pb.set_message(not_ok_text(&Totals::default()));
    pb
}

/// The progress bar's message: the count of every status but `ok` (`2 failed, 0 invalid`).
fn not_ok_text(totals: &Totals) -> String {
    let parts: Vec<String> = totals
        .counts()
        .filter(|(s, _)| *s != Status::Ok)
        .map(|(s, n)| format!("{n} {}", s.as_str()))
        .collect();
    parts.join(", ")
}

/// Run a plan into `opts.out_dir`, resuming what an earlier run of the same plan left there.
///
/// The steps: lock the directory (refuse, or wait, if another run holds it), resume (read
/// `points.jsonl`, keep this plan's records of this solver build), launch the points still to
/// do (appending each record as it finishes), write the tables and `run.json`.
pub fn run(plan: &Plan, opts: &RunOptions) -> Result<RunReport, RunError> {
    run_part(plan, opts, Part::Whole)
}

/// The locks a run holds until it returns (never read: held for their `Drop`).
#[allow(dead_code)]
enum Held {
    Dir(DirLock),
    Shard(lock::ShardLock),
}

/// Run `part` of a plan into `opts.out_dir`: [`run`] for [`Part::Whole`]; a shard launches
/// its points into its own files and writes no tables; a merge folds and tabulates.
pub fn run_part(plan: &Plan, opts: &RunOptions, part: Part) -> Result<RunReport, RunError> {
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir).map_err(RunError::io("create", dir))?;
    // Held until this function returns, on every path. The run (its wall time, `started`)
    // begins once it is held.
    let waiting = |holder: &str| {
        if opts.verbose {
            eprintln!(
                "sweep: {} is in use by another sweep run ({holder}); waiting for it to finish",
                dir.display()
            );
        }
    };
    let _lock = match part {
        Part::Shard(s) => Held::Shard(DirLock::acquire_shard(
            dir,
            &s.lock_file(),
            &plan.name,
            opts.wait,
            waiting,
        )?),
        _ => Held::Dir(DirLock::acquire(dir, &plan.name, opts.wait, waiting)?),
    };
    let t0 = Instant::now();
    let started = now_text();
    let id = solver_id();
    let (points_path, run_path) = match part {
        Part::Shard(s) => (dir.join(s.points_file()), dir.join(s.run_file())),
        _ => (dir.join(POINTS_FILE), dir.join(RUN_FILE)),
    };
    match part {
        // Other shards may be writing their temporaries: a shard removes only its own files.
        Part::Shard(_) if opts.force => {
            remove_if_exists(&points_path)?;
            remove_if_exists(&run_path)?;
        }
        Part::Shard(_) => {}
        _ => {
            remove_leftover_temporaries(dir)?;
            if opts.force {
                discard_results(dir)?;
            }
        }
    }

    // Resume: a shard from its own file and `points.jsonl` (read only); a whole run or a merge
    // from `points.jsonl` and every shard file, folded into it.
    let keys: Vec<String> = plan
        .points
        .iter()
        .map(|p| point_key_of(id, &p.params, &p.params_sha256))
        .collect();
    let Resumed {
        mut records,
        mut stale,
        truncated_tail,
    } = resume(plan, &keys, &points_path)?;
    let mut folded = shard::Folded::default();
    match part {
        Part::Shard(s) => {
            // Only this shard's keys: the merged file of a 10^6-point study is ~2 GB of
            // records, ~11 GB in memory, and each shard needs a hundredth of it.
            let first = shard::first_of_key(&keys);
            let wanted: HashSet<&str> = (0..keys.len())
                .filter(|&i| s.contains(i) && first[i] == i)
                .map(|i| keys[i].as_str())
                .collect();
            shard::read_into(plan, &wanted, &dir.join(POINTS_FILE), &mut records)?;
        }
        _ => {
            folded = shard::fold(plan, &keys, dir, &points_path, &mut records)?;
            stale += folded.stale;
        }
    }
    let (mut todo, unique) = to_do(&keys, &records);
    let mut resumed = records.len();
    match part {
        Part::Shard(s) => {
            // This shard's launches: the first index of each key, among its indices.
            let first = shard::first_of_key(&keys);
            let mine = (0..keys.len()).filter(|&i| s.contains(i) && first[i] == i);
            resumed = mine.filter(|&i| records.contains_key(&keys[i])).count();
            todo.retain(|&i| s.contains(i));
        }
        Part::Merge { .. } => todo.clear(),
        Part::Whole => {}
    }
    if todo.len() > HARD_MAX_POINTS {
        return Err(RunError::TooManyLaunches {
            study: plan.name.clone(),
            points: plan.len(),
            launches: todo.len(),
            cap: HARD_MAX_POINTS,
            shards: todo.len().div_ceil(HARD_MAX_POINTS),
        });
    }
    let meta = RunMeta {
        plan,
        opts,
        id,
        started,
        unique,
        resumed,
        to_compute: todo.len(),
        stale,
        truncated_tail,
        part,
        folded: folded.files,
    };
    if opts.verbose {
        eprintln!("{}", meta.announcement());
    }
    let report = |totals, computed, wall, folded, missing| RunReport {
        out_dir: dir.clone(),
        points: plan.len(),
        unique,
        resumed,
        computed,
        stale,
        truncated_tail,
        totals,
        wall,
        jobs: opts.jobs,
        part,
        folded,
        missing,
    };
    if let Part::Merge { shards } = part {
        let missing = shard::missing(dir, &keys, &records, shard::known_count(dir, shards)?);
        if missing.points > 0 {
            // Incomplete: no tables (a single run's never lack a row), no run.json.
            let mut totals = Totals::default();
            records.values().for_each(|r| totals.add(r.status));
            return Ok(report(totals, 0, t0.elapsed(), folded, Some(missing)));
        }
    }
    write_atomic(&run_path, &meta.to_bytes(None))?;

    // Launch.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()?;
    let times = launch(plan, &keys, &todo, &pool, &points_path, opts, &mut records)?;

    // Write.
    let totals = match part {
        Part::Shard(s) => {
            // A shard's totals: over the points it launches (or resumed).
            let first = shard::first_of_key(&keys);
            let mut totals = Totals::default();
            (0..keys.len())
                .filter(|&i| s.contains(i) && first[i] == i)
                .filter_map(|i| records.get(&keys[i]))
                .for_each(|r| totals.add(r.status));
            totals
        }
        _ => pool.install(|| table::write_tables(plan, &keys, &records, dir, id))?,
    };
    let wall = t0.elapsed();
    let finished = Finished {
        date: now_text(),
        totals: &totals,
        wall_s: wall.as_secs_f64(),
        times: &times,
    };
    write_atomic(&run_path, &meta.to_bytes(Some(finished)))?;
    Ok(report(totals, times.count, wall, folded, None))
}

/// What an earlier run left in `points.jsonl` that this run can use.
struct Resumed {
    /// The records of this plan and solver build, by key (the first of each key).
    records: HashMap<String, Kept>,
    /// Records of another solver build, dropped from the file.
    stale: usize,
    /// Whether an incomplete last line was cut off.
    truncated_tail: bool,
}

/// Read `points.jsonl` (if any): refuse records of another plan, keep the wanted ones (what a
/// run needs of them, [`Kept`]), cut off an incomplete last line, and rewrite the file without
/// the records of another solver build.
fn resume(plan: &Plan, keys: &[String], points_path: &Path) -> Result<Resumed, RunError> {
    let wanted: HashSet<&str> = keys.iter().map(String::as_str).collect();
    let mut out = Resumed {
        records: HashMap::new(),
        stale: 0,
        truncated_tail: false,
    };
    let mut other_plan: Option<(String, String)> = None;
    let scanned = record::scan_points(points_path, |rec, at| {
        if rec.plan != plan.resume_sha256 {
            other_plan.get_or_insert_with(|| (rec.study.clone(), rec.plan.clone()));
        } else if !wanted.contains(rec.key.as_str()) {
            out.stale += 1;
        } else if !out.records.contains_key(&rec.key) {
            let key = rec.key.clone();
            out.records.insert(key, Kept::of(rec, plan, at));
        }
    })?;
    if let Some((study, found)) = other_plan {
        return Err(RunError::StudyChanged {
            path: points_path.to_path_buf(),
            study,
            found: found.chars().take(16).collect(),
            expected: plan.resume_sha256[..16].to_string(),
        });
    }
    let Some(scanned) = scanned else {
        return Ok(out);
    };
    if scanned.truncated_tail {
        out.truncated_tail = true;
        let f = OpenOptions::new()
            .write(true)
            .open(points_path)
            .map_err(RunError::io("open", points_path))?;
        f.set_len(scanned.valid_len)
            .map_err(RunError::io("truncate", points_path))?;
    }
    if out.stale > 0 {
        // Keep only the records of this solver build.
        shard::write_records(points_path, &mut out.records)?;
    }
    Ok(out)
}

/// The grid indices to launch (the first point of each key without a record), and the number
/// of distinct keys.
fn to_do(keys: &[String], records: &HashMap<String, Kept>) -> (Vec<usize>, usize) {
    let mut seen = HashSet::new();
    let todo: Vec<usize> = (0..keys.len())
        .filter(|&i| seen.insert(keys[i].as_str()) && !records.contains_key(&keys[i]))
        .collect();
    (todo, seen.len())
}

/// Launch the points `todo` on `pool`, appending each record to `points_path` as it arrives
/// and adding it to `records`. The first write error stops the launching of further points
/// and is returned once the points in flight are done.
fn launch(
    plan: &Plan,
    keys: &[String],
    todo: &[usize],
    pool: &rayon::ThreadPool,
    points_path: &Path,
    opts: &RunOptions,
    records: &mut HashMap<String, Kept>,
) -> Result<LaunchTimes, RunError> {
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(points_path)
        .map_err(RunError::io("open", points_path))?;
    // Where each appended line goes, for the records held ([`Kept::line`]).
    let shared: std::sync::Arc<Path> = std::sync::Arc::from(points_path);
    let mut next = LineAt {
        file: shared,
        offset: file
            .metadata()
            .map_err(RunError::io("open", points_path))?
            .len(),
        len: 0,
    };
    let pb = progress_bar(todo.len(), opts.progress, &plan.name);
    let abort = AtomicBool::new(false);
    let mut write_error: Option<RunError> = None;
    let mut times = LaunchTimes::default();
    let mut launched = Totals::default();
    std::thread::scope(|s| {
        // Workers compute and serialise; this thread only appends lines.
        let (tx, rx) = mpsc::channel::<(Result<String, serde_json::Error>, PointRecord)>();
        let abort = &abort;
        s.spawn(move || {
            pool.install(|| {
                todo.par_iter().with_max_len(1).for_each_with(tx, |tx, &i| {
                    if abort.load(Ordering::Relaxed) {
                        return;
                    }
                    let rec = compute(plan, &plan.points[i], &keys[i]);
                    let line = serde_json::to_string(&rec).map(|mut l| {
                        l.push('\n');
                        l
                    });
                    let _ = tx.send((line, rec));
                })
            })
        });
        for (line, rec) in rx {
            let len = line.as_ref().map_or(0, |l| l.len() as u64);
            if write_error.is_none() {
                let result = line
                    .map_err(|source| RunError::Serialise {
                        what: "a point record",
                        source,
                    })
                    .and_then(|line| {
                        file.write_all(line.as_bytes())
                            .and_then(|_| file.flush())
                            .map_err(RunError::io("append to", points_path))
                    });
                if let Err(e) = result {
                    write_error = Some(e);
                    abort.store(true, Ordering::Relaxed);
                }
            }
            if rec.status != Status::Invalid {
                // Invalid points never launched: keep them out of the launch count and rate.
                times.add(rec.wall_ms);
            }
            launched.add(rec.status);
            if rec.status != Status::Ok {
                pb.set_message(not_ok_text(&launched));
            }
            pb.inc(1);
            next.len = len;
            let at = next.clone();
            next.offset += next.len;
            records.insert(rec.key.clone(), Kept::of(rec, plan, at));
        }
    });
    pb.finish_and_clear();
    match write_error {
        Some(e) => Err(e),
        None => Ok(times),
    }
}

/// The contents of `run.json`: what this run found and, once it is done, what it did.
struct RunMeta<'a> {
    plan: &'a Plan,
    opts: &'a RunOptions,
    id: &'a SolverId,
    started: String,
    unique: usize,
    resumed: usize,
    to_compute: usize,
    stale: usize,
    truncated_tail: bool,
    part: Part,
    /// Shard record files folded into `points.jsonl`.
    folded: usize,
}

/// The end of a run, for `run.json`.
struct Finished<'a> {
    date: String,
    totals: &'a Totals,
    wall_s: f64,
    times: &'a LaunchTimes,
}

impl RunMeta<'_> {
    /// The `--verbose` line: the plan, what is already done and what will run where.
    fn announcement(&self) -> String {
        let mut notes = String::new();
        if self.truncated_tail {
            notes.push_str("; dropped the incomplete last line of an interrupted run");
        }
        if self.stale > 0 {
            notes.push_str(&format!(
                "; ignored {} points of another solver build",
                self.stale
            ));
        }
        if self.folded > 0 {
            notes.push_str(&format!(
                "; folded {} shard record file(s) into {POINTS_FILE}",
                self.folded
            ));
        }
        let part = match self.part {
            Part::Shard(s) => format!(", shard {s} (indices i % {} = {})", s.count, s.index),
            Part::Merge { .. } => ", merge".into(),
            Part::Whole => String::new(),
        };
        format!(
            "sweep: {}: {} points ({}){part}; {} already done, {} to run on {} thread(s) -> {}{notes}",
            self.plan.name,
            self.plan.len(),
            self.plan.shape_text(),
            self.resumed,
            self.to_compute,
            self.opts.jobs,
            self.opts.out_dir.display()
        )
    }

    /// `run.json`'s bytes: `finished` is null until the run is done.
    fn to_bytes(&self, finished: Option<Finished>) -> Vec<u8> {
        let plan = self.plan;
        let mut m = json!({
            "study": plan.name,
            "study_file": plan.path.display().to_string(),
            "study_sha256": plan.study_sha256,
            "plan_sha256": plan.plan_sha256,
            "solver": self.id,
            "sweep_version": env!("CARGO_PKG_VERSION"),
            "started": self.started,
            "jobs": self.opts.jobs,
            "points": plan.len(),
            "unique": self.unique,
            "resumed": self.resumed,
            "to_compute": self.to_compute,
            "stale_ignored": self.stale,
            "truncated_tail_dropped": self.truncated_tail,
            "finished": null,
        });
        match self.part {
            Part::Shard(s) => {
                m["shard"] = json!({ "index": s.index, "count": s.count, "rule": "grid index % count == index" });
                m["pid"] = json!(std::process::id());
                m["host"] = json!(lock::host_name());
            }
            Part::Merge { .. } | Part::Whole => {
                m["merge"] = json!(matches!(self.part, Part::Merge { .. }));
                m["shard_files_folded"] = json!(self.folded);
            }
        }
        if let Some(f) = finished {
            let (wall, times) = (f.wall_s, f.times);
            m["finished"] = json!(f.date);
            m["wall_s"] = json!((wall * 1e3).round() / 1e3);
            m["totals"] = json!(f.totals);
            m["launches"] = json!({
                "computed": times.count,
                "wall_ms_sum": (times.sum * 1e3).round() / 1e3,
                "wall_ms_max": times.max,
                "launches_per_s": if wall > 0.0 { ((times.count as f64 / wall) * 10.0).round() / 10.0 } else { 0.0 },
            });
        }
        let mut bytes = serde_json::to_vec_pretty(&m).expect("metadata serialises");
        bytes.push(b'\n');
        bytes
    }
}

/// Wall times of the launches of this run (invalid points excluded: they never launch).
#[derive(Default)]
struct LaunchTimes {
    count: usize,
    sum: f64,
    max: f64,
}

impl LaunchTimes {
    fn add(&mut self, ms: f64) {
        self.count += 1;
        self.sum += ms;
        self.max = self.max.max(ms);
    }
}
