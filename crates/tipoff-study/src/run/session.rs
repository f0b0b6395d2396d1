//! A results directory held open for a search: locked once, its records read once, then
//! plans of a few points each (the designs a search proposes) evaluated one after the other,
//! each record appended to `points.jsonl` as it arrives, exactly as a run does ([`launches`]).
//!
//! What a search needs of the engine and a run does not give: the points are not known in
//! advance (each batch depends on the last), so the records are kept by key for any point of
//! the same resume identity ([`Plan::resume_sha256`]), and a killed search that proposes the
//! same designs again (a deterministic method and seed) finds them all.

use std::collections::HashMap;
use std::path::PathBuf;

use super::files::{self, POINTS_FILE};
use super::launches::Launches;
use super::lock::DirLock;
use super::options::RunOptions;
use super::quarantine::Quarantined;
use super::resume;
use crate::error::RunError;
use crate::evaluate::Evaluate;
use crate::record::{self, Kept, Rejected};
use crate::study::Plan;

/// An open results directory, for a search ([module docs](self)).
pub struct Session<'a, E: ?Sized> {
    opts: &'a RunOptions,
    evaluator: &'a E,
    /// The plan whose resume identity and tabulated outputs every evaluated plan shares.
    plan: &'a Plan,
    _lock: DirLock,
    pool: rayon::ThreadPool,
    points_path: PathBuf,
    records: HashMap<String, Kept>,
    resumed: usize,
    computed: usize,
    /// Records read back that failed the re-check, not resumed (their designs run again).
    rejected: Rejected,
    /// Damaged lines moved aside when the session opened (`quarantine`).
    quarantined: Quarantined,
}

impl<'a, E: Evaluate + ?Sized> Session<'a, E> {
    /// Open `opts.out_dir` for the plans of `plan` (its [`Plan::design`]s): create and lock
    /// it, delete a killed run's temporaries (and with `opts.force` every results file), and
    /// read the records of `plan`'s resume identity from `points.jsonl`. A record of another
    /// study there is refused ([`RunError::StudyChanged`]). `own` are the caller's files in
    /// the directory, deleted with the engine's by `opts.force`.
    pub fn open(
        plan: &'a Plan,
        opts: &'a RunOptions,
        evaluator: &'a E,
        own: &[&str],
    ) -> Result<Self, RunError> {
        let dir = &opts.out_dir;
        std::fs::create_dir_all(dir).map_err(RunError::io("create", dir))?;
        let waiting = |holder: &str| {
            if opts.verbose {
                eprintln!(
                    "sweep: {} is in use by another sweep run ({holder}); waiting for it to finish",
                    dir.display()
                );
            }
        };
        let lock = DirLock::acquire(dir, &plan.name, opts.wait, waiting)?;
        files::remove_leftover_temporaries(dir)?;
        if opts.force {
            files::discard_results(dir)?;
            for f in own {
                crate::atomic::remove_if_exists(&dir.join(f))?;
            }
        }
        let points_path = dir.join(POINTS_FILE);
        // Records are re-checked against the solver's rules only when the solver made them.
        let checking = evaluator.id() == record::solver_id();
        let (records, rejected, quarantined) =
            read_records(plan, &points_path, checking, opts.quarantine)?;
        files::write_curves(dir, plan)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.jobs)
            .build()?;
        Ok(Session {
            opts,
            evaluator,
            plan,
            _lock: lock,
            pool,
            resumed: 0,
            computed: 0,
            points_path,
            records,
            rejected,
            quarantined,
        })
    }

    /// The records of `batch`'s points, in its order: those found (in the file or evaluated
    /// earlier in the session) and the others launched now, on the session's threads, each
    /// appended as it arrives. `batch` must share the session plan's resume identity
    /// ([`Plan::design`] of it).
    pub fn evaluate(&mut self, batch: &Plan) -> Result<Vec<Kept>, RunError> {
        assert_eq!(
            batch.resume_sha256, self.plan.resume_sha256,
            "a batch of the session's plan"
        );
        let keys: Vec<String> = batch.points.iter().map(|p| self.evaluator.key(p)).collect();
        let (todo, _) = resume::to_do(&keys, &self.records);
        self.resumed += keys.len() - todo.len();
        let launches = Launches {
            plan: batch,
            keys: &keys,
            evaluator: self.evaluator,
            points_path: &self.points_path,
            progress: false,
            stop: &self.opts.stop,
        };
        let times = launches.run(&todo, &self.pool, &mut self.records)?;
        self.computed += times.count;
        Ok(keys
            .iter()
            .map(|k| self.records.get(k).expect("every key evaluated").clone())
            .collect())
    }

    /// Points whose record was found rather than launched, so far.
    pub fn resumed(&self) -> usize {
        self.resumed
    }

    /// Launches of this session so far (invalid points are recorded, not launched).
    pub fn computed(&self) -> usize {
        self.computed
    }

    /// The session's options.
    pub fn options(&self) -> &RunOptions {
        self.opts
    }

    /// Records read back that broke the model's rules (edited or damaged) and were dropped
    /// when the session opened: their designs' points run again.
    pub fn rejected(&self) -> &Rejected {
        &self.rejected
    }

    /// Damaged lines moved aside when the session opened ([`RunOptions::quarantine`]).
    pub fn quarantined(&self) -> &Quarantined {
        &self.quarantined
    }
}

/// Every record of `plan`'s resume identity in `points_path` (the first of each key that
/// passes [`record::recheck`] when `checking`: records of the tipoff solver), an incomplete
/// last line cut off; a record of another study refused. A damaged line is refused, or with
/// `quarantine` moved to the damaged-lines file and dropped from the file (its point is
/// evaluated again).
fn read_records(
    plan: &Plan,
    points_path: &std::path::Path,
    checking: bool,
    quarantine: bool,
) -> Result<(HashMap<String, Kept>, Rejected, Quarantined), RunError> {
    let mut records = HashMap::new();
    let mut other: Option<(String, String)> = None;
    let mut rejected = Rejected::for_search(checking);
    let damage = if quarantine {
        record::Damage::Skip
    } else {
        record::Damage::Refuse
    };
    let scanned = record::scan_points(points_path, damage, |rec, at| {
        if rec.plan != plan.resume_sha256 {
            other.get_or_insert_with(|| (rec.study.clone(), rec.plan.clone()));
        } else if !records.contains_key(&rec.key) && rejected.passes(&rec, plan) {
            let key = rec.key.clone();
            records.insert(key, Kept::of(rec, plan, at));
        }
    })?;
    if let Some((study, found)) = other {
        return Err(RunError::StudyChanged {
            path: points_path.to_path_buf(),
            study,
            found: found.chars().take(16).collect(),
            expected: plan.resume_sha256[..16].to_string(),
        });
    }
    let mut quarantined = Quarantined::default();
    if let Some(mut s) = scanned {
        if s.truncated_tail {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(points_path)
                .map_err(RunError::io("open", points_path))?;
            f.set_len(s.valid_len)
                .map_err(RunError::io("truncate", points_path))?;
        }
        quarantined.take(points_path, &mut s)?;
        if quarantined.count > 0 || rejected.count > 0 {
            super::shard::write_records(points_path, &mut records)?;
        }
    }
    Ok((records, rejected, quarantined))
}
