//! Running a plan: resume, parallel launches, `points.jsonl`, tables, `run.json`.
//!
//! Each point is evaluated by an [`Evaluate`] (the solver, [`Solver`], for [`run`] and
//! [`run_part`]; any other through [`run_with`]), one rayon task per launch in a local pool of
//! `jobs` threads ([`launches`]). Each record is appended to `points.jsonl` as one line as it
//! arrives and flushed, so a killed run loses only the launches in flight. When all are done,
//! the tables ([`crate::table`]) and the statistics files ([`crate::export`]) are written from
//! the records in grid order.
//!
//! A run holds the results directory's lock ([`lock`]) from start to end: a second run into
//! the same directory refuses at once, naming the holder (or, with [`RunOptions::wait`], waits
//! for it and then resumes from what it wrote). Holding it, the run first deletes the temporary
//! files a killed run may have left (`.sweep-*.tmp`, and `<file>.tmp`, [`files`]): no other
//! process can be writing them.
//!
//! [`run_part`] runs a part of the work: one shard (`sweep run --shard K/N`: its points only,
//! into its own files, no tables; [`shard`]), or the merge (`sweep merge`: fold the shards'
//! records, tabulate, launch nothing). A whole run folds the shard files too, so a plain
//! `sweep run` after the shards launches only the missing points.
//!
//! The steps of a run are the methods of one value ([`PartRun`]): lock, clear, resume, plan the
//! work, launch, tabulate.

mod files;
mod launches;
pub mod lock;
mod meta;
mod options;
mod quarantine;
mod resume;
mod session;
pub mod shard;

use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};

use crate::atomic::{remove_if_exists, write_atomic};
use crate::error::RunError;
use crate::evaluate::{self, Evaluate, Solver};
use crate::export;
pub use crate::record::damaged_path;
use crate::record::{Kept, PointRecord, Rejected, Totals};
use crate::study::{Plan, Point, HARD_MAX_POINTS};
use crate::table;
pub use files::{results_files, POINTS_FILE, RUN_FILE};
use launches::{LaunchTimes, Launches};
use lock::DirLock;
use meta::RunMeta;
pub use options::{Part, RunOptions, RunReport, Stop};
pub use quarantine::Quarantined;
pub use session::Session;
pub use shard::Shard;

fn now_text() -> String {
    humantime::format_rfc3339_seconds(SystemTime::now()).to_string()
}

/// Compute one point with the solver (never panics: a solver panic is a failed record).
pub fn compute(plan: &Plan, pt: &Point, key: &str) -> PointRecord {
    evaluate::record(&Solver, plan, pt, key)
}

/// Run a plan into `opts.out_dir`, resuming what an earlier run of the same plan left there.
///
/// The steps: lock the directory (refuse, or wait, if another run holds it), resume (read
/// `points.jsonl`, keep this plan's records of this solver build), launch the points still to
/// do (appending each record as it finishes), write the tables and `run.json`.
pub fn run(plan: &Plan, opts: &RunOptions) -> Result<RunReport, RunError> {
    run_part(plan, opts, Part::Whole)
}

/// Run `part` of a plan into `opts.out_dir`: [`run`] for [`Part::Whole`]; a shard launches
/// its points into its own files and writes no tables; a merge folds and tabulates.
pub fn run_part(plan: &Plan, opts: &RunOptions, part: Part) -> Result<RunReport, RunError> {
    run_with(plan, opts, part, &Solver)
}

/// [`run_part`] with the points evaluated by `evaluator` instead of the solver: the same
/// records, resume, threads, shards, tables and statistics files, the evaluator's identity in
/// the resume keys and the metadata ([`Evaluate`]).
pub fn run_with<E: Evaluate + ?Sized>(
    plan: &Plan,
    opts: &RunOptions,
    part: Part,
    evaluator: &E,
) -> Result<RunReport, RunError> {
    if plan.optimization.is_some() {
        return Err(RunError::Optimization {
            study: plan.name.clone(),
        });
    }
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir).map_err(RunError::io("create", dir))?;
    // Held until this function returns, on every path. The run (its wall time, `started`)
    // begins once it is held.
    let _lock = Held::acquire(plan, opts, part)?;
    let run = PartRun::start(plan, opts, part, evaluator);
    run.clear()?;
    let mut found = run.resume()?;
    // The records resumed are this plan's: its curves are the directory's.
    files::write_curves(dir, plan)?;
    let work = run.work(&found.records)?;
    let meta = run.meta(&found, &work);
    if opts.verbose {
        eprintln!("{}", meta.announcement());
    }
    if let Some(missing) = run.missing(&found.records)? {
        // Incomplete: no tables (a single run's never lack a row), no run.json.
        let totals = Totals::of(found.records.values().map(|r| r.status));
        let end = End::new(totals, 0, run.t0.elapsed());
        return Ok(run.report(found, &work, end, Some(missing)));
    }
    write_atomic(&run.run_path, &meta.to_bytes(None))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()?;
    let times = run.launch(&work.todo, &pool, &mut found.records)?;
    let totals = run.tabulate(&pool, &found.records)?;
    let end = End::new(totals, times.count, run.t0.elapsed());
    write_atomic(&run.run_path, &meta.to_bytes(Some(end.finished(&times))))?;
    Ok(run.report(found, &work, end, None))
}

/// The locks a run holds until it returns (never read: held for their `Drop`).
#[allow(dead_code)]
enum Held {
    Dir(DirLock),
    Shard(lock::ShardLock),
}

impl Held {
    /// Lock the results directory for `part`: exclusively for a whole run or a merge, shared
    /// with the shard's own lock for a shard. With `opts.wait`, waits for a holder (saying so
    /// if `opts.verbose`).
    fn acquire(plan: &Plan, opts: &RunOptions, part: Part) -> Result<Held, RunError> {
        let dir = &opts.out_dir;
        let waiting = |holder: &str| {
            if opts.verbose {
                eprintln!(
                    "sweep: {} is in use by another sweep run ({holder}); waiting for it to finish",
                    dir.display()
                );
            }
        };
        Ok(match part {
            Part::Shard(s) => Held::Shard(DirLock::acquire_shard(
                dir,
                &s.lock_file(),
                &plan.name,
                opts.wait,
                waiting,
            )?),
            _ => Held::Dir(DirLock::acquire(dir, &plan.name, opts.wait, waiting)?),
        })
    }
}

/// The records a run holds once it has resumed, and what reading them found.
struct Found {
    /// This plan's records of this evaluator, by key.
    records: HashMap<String, Kept>,
    /// Records of another solver build (or evaluator), ignored.
    stale: usize,
    /// Whether an incomplete last line was cut off.
    truncated_tail: bool,
    /// Records read back that failed the re-check (`record::recheck`), not resumed.
    rejected: Rejected,
    /// Damaged lines moved aside (`--quarantine`).
    quarantined: Quarantined,
    /// What folding the shards' record files found.
    folded: shard::Folded,
}

/// The work a run plans from what it found.
struct Work {
    /// The grid indices to launch.
    todo: Vec<usize>,
    /// Distinct keys among the points.
    unique: usize,
    /// Records taken over from earlier runs (for a shard: of its own points).
    resumed: usize,
}

/// How a run ended: its totals, its launches, its wall time, and when.
struct End {
    totals: Totals,
    computed: usize,
    wall: Duration,
    date: String,
}

impl End {
    fn new(totals: Totals, computed: usize, wall: Duration) -> End {
        End {
            totals,
            computed,
            wall,
            date: now_text(),
        }
    }

    /// The end of the run as `run.json` records it.
    fn finished<'a>(&'a self, times: &'a LaunchTimes) -> meta::Finished<'a> {
        meta::Finished {
            date: self.date.clone(),
            totals: &self.totals,
            wall_s: self.wall.as_secs_f64(),
            times,
        }
    }
}

/// One run of a part of a plan, holding the directory's lock: the steps of [`run_with`].
struct PartRun<'a, E: ?Sized> {
    plan: &'a Plan,
    opts: &'a RunOptions,
    part: Part,
    evaluator: &'a E,
    /// When the lock was held: the start of the wall time.
    t0: Instant,
    /// The same, for `run.json`.
    started: String,
    /// The record file this run appends to (`points.jsonl`, or the shard's).
    points_path: PathBuf,
    /// Its `run.json` (or the shard's).
    run_path: PathBuf,
    /// The resume key of every point, in plan order.
    keys: Vec<String>,
    /// For a shard, the grid indices it launches: its own, each the first with its key.
    own: Vec<usize>,
}

impl<'a, E: Evaluate + ?Sized> PartRun<'a, E> {
    /// The run of `part` of `plan` by `evaluator`, starting now.
    fn start(plan: &'a Plan, opts: &'a RunOptions, part: Part, evaluator: &'a E) -> Self {
        let t0 = Instant::now();
        let started = now_text();
        let dir = &opts.out_dir;
        let (points_path, run_path) = match part {
            Part::Shard(s) => (dir.join(s.points_file()), dir.join(s.run_file())),
            _ => (dir.join(POINTS_FILE), dir.join(RUN_FILE)),
        };
        let keys: Vec<String> = plan.points.iter().map(|p| evaluator.key(p)).collect();
        let own = match part {
            Part::Shard(s) => {
                let first = shard::first_of_key(&keys);
                (0..keys.len())
                    .filter(|&i| s.contains(i) && first[i] == i)
                    .collect()
            }
            _ => Vec::new(),
        };
        PartRun {
            plan,
            opts,
            part,
            evaluator,
            t0,
            started,
            points_path,
            run_path,
            keys,
            own,
        }
    }

    /// `--force` and the leftovers of a killed run: a whole run or a merge deletes the
    /// temporaries a killed run left and, with `--force`, every results file; a shard only its
    /// own files (other shards may be writing their temporaries).
    fn clear(&self) -> Result<(), RunError> {
        let dir = &self.opts.out_dir;
        match self.part {
            Part::Shard(_) if self.opts.force => {
                remove_if_exists(&self.points_path)?;
                remove_if_exists(&self.run_path)
            }
            Part::Shard(_) => Ok(()),
            _ => {
                files::remove_leftover_temporaries(dir)?;
                if self.opts.force {
                    files::discard_results(dir)?;
                }
                Ok(())
            }
        }
    }

    /// Resume: a shard from its own file and `points.jsonl` (read only, its own records
    /// only); a whole run or a merge from `points.jsonl` and every shard file, folded into it.
    fn resume(&self) -> Result<Found, RunError> {
        let dir = &self.opts.out_dir;
        // Records are re-checked against the solver's rules only when the solver made them.
        let checking = self.evaluator.id() == crate::record::solver_id();
        let quarantine = self.opts.quarantine;
        let resumed = resume::resume(
            self.plan,
            &self.keys,
            &self.points_path,
            checking,
            quarantine,
        )?;
        let mut found = Found {
            records: resumed.records,
            stale: resumed.stale,
            truncated_tail: resumed.truncated_tail,
            quarantined: resumed.quarantined,
            rejected: resumed.rejected,
            folded: shard::Folded::default(),
        };
        match self.part {
            Part::Shard(_) => {
                // Only this shard's keys: the merged file of a 10^6-point study is ~2 GB of
                // records, ~11 GB in memory, and each shard needs a hundredth of it.
                let wanted: HashSet<&str> =
                    self.own.iter().map(|&i| self.keys[i].as_str()).collect();
                let merged = dir.join(POINTS_FILE);
                // Read only: a shard never rewrites the merged file, so its damage is refused.
                let (_, _, rejected) = shard::read_into(
                    self.plan,
                    &wanted,
                    &merged,
                    &mut found.records,
                    checking,
                    None,
                )?;
                found.rejected.add(rejected);
            }
            _ => {
                let (plan, keys) = (self.plan, &self.keys);
                found.folded = shard::fold(
                    plan,
                    keys,
                    dir,
                    &self.points_path,
                    &mut found.records,
                    checking,
                    quarantine,
                )?;
                found.stale += found.folded.stale;
                found
                    .rejected
                    .add(std::mem::take(&mut found.folded.rejected));
                found
                    .quarantined
                    .add(std::mem::take(&mut found.folded.quarantined));
            }
        }
        Ok(found)
    }

    /// The points to launch: those without a record (the first of each key), a shard's own
    /// only, none for a merge; refused beyond what one process launches.
    fn work(&self, records: &HashMap<String, Kept>) -> Result<Work, RunError> {
        let (mut todo, unique) = resume::to_do(&self.keys, records);
        let mut resumed = records.len();
        match self.part {
            Part::Shard(s) => {
                resumed = self
                    .own
                    .iter()
                    .filter(|&&i| records.contains_key(&self.keys[i]))
                    .count();
                todo.retain(|&i| s.contains(i));
            }
            Part::Merge { .. } => todo.clear(),
            Part::Whole => {}
        }
        if todo.len() > HARD_MAX_POINTS {
            return Err(RunError::TooManyLaunches {
                study: self.plan.name.clone(),
                points: self.plan.len(),
                launches: todo.len(),
                cap: HARD_MAX_POINTS,
                shards: todo.len().div_ceil(HARD_MAX_POINTS),
            });
        }
        Ok(Work {
            todo,
            unique,
            resumed,
        })
    }

    /// What `run.json` and the `--verbose` line say of this run.
    fn meta(&self, found: &Found, work: &Work) -> RunMeta<'a> {
        RunMeta {
            plan: self.plan,
            opts: self.opts,
            id: self.evaluator.id(),
            started: self.started.clone(),
            unique: work.unique,
            resumed: work.resumed,
            to_compute: work.todo.len(),
            stale: found.stale,
            truncated_tail: found.truncated_tail,
            rejected: found.rejected.clone(),
            quarantined: found.quarantined.clone(),
            part: self.part,
            folded: found.folded.files,
        }
    }

    /// For a merge, the points without a record, by shard, if there are any.
    fn missing(&self, records: &HashMap<String, Kept>) -> Result<Option<shard::Missing>, RunError> {
        let Part::Merge { shards } = self.part else {
            return Ok(None);
        };
        let dir = &self.opts.out_dir;
        let count = shard::known_count(dir, shards)?;
        let missing = shard::missing(dir, &self.keys, records, count);
        Ok((missing.points > 0).then_some(missing))
    }

    /// Launch the points `todo` on `pool` ([`launches`]).
    fn launch(
        &self,
        todo: &[usize],
        pool: &rayon::ThreadPool,
        records: &mut HashMap<String, Kept>,
    ) -> Result<LaunchTimes, RunError> {
        let launches = Launches {
            plan: self.plan,
            keys: &self.keys,
            evaluator: self.evaluator,
            points_path: &self.points_path,
            progress: self.opts.progress,
            stop: &self.opts.stop,
        };
        launches.run(todo, pool, records)
    }

    /// Write the tables and the statistics files (on `pool`), and count the points; a shard
    /// writes none and counts the points it launches (or resumed).
    fn tabulate(
        &self,
        pool: &rayon::ThreadPool,
        records: &HashMap<String, Kept>,
    ) -> Result<Totals, RunError> {
        if let Part::Shard(_) = self.part {
            let own = self.own.iter().filter_map(|&i| records.get(&self.keys[i]));
            return Ok(Totals::of(own.map(|r| r.status)));
        }
        let (plan, keys, dir, id) = (
            self.plan,
            &self.keys,
            &self.opts.out_dir,
            self.evaluator.id(),
        );
        pool.install(|| {
            let totals = table::write_tables(plan, keys, records, dir, id)?;
            let finished = export::Finished {
                plan,
                id,
                keys,
                records,
            };
            export::write(dir, &finished)?;
            Ok(totals)
        })
    }

    /// The report of the run.
    fn report(
        self,
        found: Found,
        work: &Work,
        end: End,
        missing: Option<shard::Missing>,
    ) -> RunReport {
        RunReport {
            out_dir: self.opts.out_dir.clone(),
            points: self.plan.len(),
            unique: work.unique,
            resumed: work.resumed,
            computed: end.computed,
            stale: found.stale,
            truncated_tail: found.truncated_tail,
            quarantined: found.quarantined,
            totals: end.totals,
            wall: end.wall,
            jobs: self.opts.jobs,
            part: self.part,
            folded: found.folded,
            missing,
        }
    }
}
