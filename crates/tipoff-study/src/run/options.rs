//! What a run is asked to do ([`RunOptions`], [`Part`]) and what it did ([`RunReport`]).

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use super::quarantine::Quarantined;
use super::shard::{self, Shard};
use crate::record::Totals;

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
    /// Move damaged lines of the record files (not a record, or a checksum that does not
    /// match) to `<file>.damaged.jsonl` and go on without them (their points run again),
    /// instead of refusing the directory ([`crate::RunError::Corrupt`]).
    pub quarantine: bool,
    /// Stops the run early when set from another thread (Ctrl-C in a binding): no point
    /// starts after it, the launches in flight finish and are recorded, and the run returns
    /// [`crate::RunError::Stopped`] (no tables; a rerun resumes). Default: never set.
    pub stop: Stop,
}

impl RunOptions {
    /// `jobs` threads into `out_dir`, every switch off: resume what is there, no progress bar,
    /// no announcement, refuse a directory in use, refuse damaged records, never stopped.
    pub fn new(out_dir: impl Into<PathBuf>, jobs: usize) -> RunOptions {
        RunOptions {
            jobs,
            out_dir: out_dir.into(),
            force: false,
            progress: false,
            verbose: false,
            wait: false,
            quarantine: false,
            stop: Stop::default(),
        }
    }
}

/// A flag another thread sets to stop a run ([`RunOptions::stop`]); clones share it.
#[derive(Clone, Debug, Default)]
pub struct Stop(Arc<AtomicBool>);

impl Stop {
    /// Ask the run to stop: no point starts after this call.
    pub fn stop(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`Stop::stop`] was called.
    pub fn is_stopped(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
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
    /// Records of another solver build (or another evaluator) that were ignored.
    pub stale: usize,
    /// Whether an incomplete last line (an interrupted run) was dropped.
    pub truncated_tail: bool,
    /// Damaged record lines moved aside ([`RunOptions::quarantine`]).
    pub quarantined: Quarantined,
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
