//! Running a plan: resume, parallel launches, `points.jsonl`, tables, `run.json`.
//!
//! One launch is one rayon task (`with_max_len(1)`, so a slow pseudo-rigid launch never holds
//! up a batch of others) in a local pool of `jobs` threads; each solve is sequential. Workers
//! send finished records over a channel to the calling thread, which appends each as one line
//! to `points.jsonl` and flushes it, so a killed run loses only the launches in flight. When
//! all are done, the tables are written from the records in grid order.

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
use crate::record::{self, point_key, solver_id, PointRecord, Status};
use crate::study::{Plan, Point};
use crate::table::{self, write_atomic, Totals};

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
            Ok(Ok(s)) => (Status::Ok, None, Some(outputs::extract(&s))),
            Ok(Err(tipoff::SolveError::OutOfRegime(o))) => (
                Status::OutOfRegime,
                Some(o.to_string()),
                o.summary.as_ref().map(outputs::extract),
            ),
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
        plan: plan.plan_sha256.clone(),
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
    pb.set_message("0 failed");
    pb
}

/// Run a plan into `opts.out_dir`, resuming what an earlier run of the same plan left there.
pub fn run(plan: &Plan, opts: &RunOptions) -> Result<RunReport, RunError> {
    let t0 = Instant::now();
    let started = now_text();
    let id = solver_id();
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir).map_err(RunError::io("create", dir))?;
    let points_path = dir.join(POINTS_FILE);
    if opts.force {
        for f in [POINTS_FILE, RUN_FILE, "table.csv", "table.json"] {
            remove_if_exists(&dir.join(f))?;
        }
        for o in outputs::CATALOG {
            remove_if_exists(&dir.join(format!("{}.csv", o.name)))?;
        }
    }

    // Resume.
    let keys: Vec<String> = plan
        .points
        .iter()
        .map(|p| point_key(id, &p.params_sha256))
        .collect();
    let wanted: HashSet<&str> = keys.iter().map(String::as_str).collect();
    let mut records: HashMap<String, PointRecord> = HashMap::new();
    let (mut stale, mut truncated_tail) = (0, false);
    if let Some(loaded) = record::read_points(&points_path)? {
        for rec in loaded.records {
            if rec.plan != plan.plan_sha256 {
                return Err(RunError::StudyChanged {
                    path: points_path,
                    study: rec.study,
                    found: rec.plan.chars().take(16).collect(),
                    expected: plan.plan_sha256[..16].to_string(),
                });
            }
            if wanted.contains(rec.key.as_str()) {
                records.entry(rec.key.clone()).or_insert(rec);
            } else {
                stale += 1;
            }
        }
        if loaded.truncated_tail {
            truncated_tail = true;
            let f = OpenOptions::new()
                .write(true)
                .open(&points_path)
                .map_err(RunError::io("open", &points_path))?;
            f.set_len(loaded.valid_len)
                .map_err(RunError::io("truncate", &points_path))?;
        }
    }
    if stale > 0 {
        // Keep only the records of this solver build.
        let mut kept: Vec<&PointRecord> = records.values().collect();
        kept.sort_by_key(|r| r.index);
        let mut bytes = Vec::new();
        for r in kept {
            serde_json::to_writer(&mut bytes, r).map_err(|source| RunError::Serialise {
                what: "a point record",
                source,
            })?;
            bytes.push(b'\n');
        }
        write_atomic(&points_path, &bytes)?;
    }
    let resumed = records.len();
    let mut seen = HashSet::new();
    let todo: Vec<usize> = (0..plan.len())
        .filter(|&i| seen.insert(keys[i].as_str()) && !records.contains_key(&keys[i]))
        .collect();
    let unique = seen.len();

    if opts.verbose {
        let mut notes = String::new();
        if truncated_tail {
            notes.push_str("; dropped the incomplete last line of an interrupted run");
        }
        if stale > 0 {
            notes.push_str(&format!("; ignored {stale} points of another solver build"));
        }
        eprintln!(
            "sweep: {}: {} points ({}); {resumed} already done, {} to run on {} thread(s) -> {}{notes}",
            plan.name,
            plan.len(),
            plan.shape_text(),
            todo.len(),
            opts.jobs,
            dir.display()
        );
    }

    let run_meta = |finished: Option<(&str, &Totals, f64, &LaunchTimes)>| {
        let mut m = json!({
            "study": plan.name,
            "study_file": plan.path.display().to_string(),
            "study_sha256": plan.study_sha256,
            "plan_sha256": plan.plan_sha256,
            "solver": id,
            "sweep_version": env!("CARGO_PKG_VERSION"),
            "started": started,
            "jobs": opts.jobs,
            "points": plan.len(),
            "unique": unique,
            "resumed": resumed,
            "to_compute": todo.len(),
            "stale_ignored": stale,
            "truncated_tail_dropped": truncated_tail,
            "finished": null,
        });
        if let Some((date, totals, wall, times)) = finished {
            m["finished"] = json!(date);
            m["wall_s"] = json!((wall * 1e3).round() / 1e3);
            m["totals"] = json!(totals);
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
    };
    write_atomic(&dir.join(RUN_FILE), &run_meta(None))?;

    // Launches.
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&points_path)
        .map_err(RunError::io("open", &points_path))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()?;
    let pb = progress_bar(todo.len(), opts.progress, &plan.name);
    let abort = AtomicBool::new(false);
    let mut write_error: Option<RunError> = None;
    let mut times = LaunchTimes::default();
    let mut failed = 0usize;
    std::thread::scope(|s| {
        // Workers compute and serialise; this thread only appends lines.
        let (tx, rx) = mpsc::channel::<(Result<String, serde_json::Error>, PointRecord)>();
        let (todo, keys, abort, pool) = (&todo, &keys, &abort, &pool);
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
            if write_error.is_none() {
                let result = line
                    .map_err(|source| RunError::Serialise {
                        what: "a point record",
                        source,
                    })
                    .and_then(|line| {
                        file.write_all(line.as_bytes())
                            .and_then(|_| file.flush())
                            .map_err(RunError::io("append to", &points_path))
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
            if rec.status != Status::Ok {
                failed += 1;
                pb.set_message(format!("{failed} failed"));
            }
            pb.inc(1);
            records.insert(rec.key.clone(), rec);
        }
    });
    pb.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e);
    }
    let computed = times.count;

    // Tables.
    let totals = pool.install(|| table::write_tables(plan, &keys, &records, dir, id))?;
    let wall = t0.elapsed();
    write_atomic(
        &dir.join(RUN_FILE),
        &run_meta(Some((&now_text(), &totals, wall.as_secs_f64(), &times))),
    )?;
    Ok(RunReport {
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
    })
}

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
