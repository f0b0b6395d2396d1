//! Typed errors of the study engine.
//!
//! [`StudyError`] is bad input: a study or parameter file that cannot be read, parsed, or
//! expanded into valid launches. Every variant names the file, and the key and the reason where
//! there is one. [`RunError`] is a run that cannot proceed (results directory, resume state).
//! A launch that fails to integrate is neither: it is a failed row of the table.
//!
//! The text of messages follows the conventions of [`crate::text`]: numbers in shortest
//! round-trip form, user-given strings shortened to a readable excerpt.

use std::path::PathBuf;

use tipoff::ParamError;

/// Bad input: the study (or parameter) file is unreadable, malformed or describes invalid
/// launches. Nothing has run when one of these is returned.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The file is not valid TOML, or a key of the study schema is unknown or has the wrong
    /// type (the TOML error shows the line and the key).
    #[error("{}: not a valid {what}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// "study file" or "parameter file".
        what: &'static str,
        /// The parser's error, with line, column and key.
        #[source]
        source: Box<toml::de::Error>,
    },

    /// A key has a value the study cannot use.
    #[error("{}: `{key}`: {reason}", path.display())]
    Key {
        /// The file.
        path: PathBuf,
        /// The key, dotted (`base.l_g`, `axis[1].values[3]`, `outputs.columns[0]`).
        key: String,
        /// Why it is rejected.
        reason: String,
    },

    /// An expanded point breaks a rule of the model (`tipoff::Params::validate`).
    #[error(
        "{}: point {index} ({coords}) is invalid{set_by}; {count} of {total} points are invalid (set `on_invalid = \"record\"` in [study] to run the valid ones and record these as invalid rows)",
        path.display()
    )]
    InvalidPoint {
        /// The file.
        path: PathBuf,
        /// Grid index of the first invalid point.
        index: usize,
        /// Its axis values, `name = value, ...`.
        coords: String,
        /// Where the offending field was set, e.g. ` (l_g set by axis[0] \`l_g\`)`, or empty.
        set_by: String,
        /// Number of invalid points.
        count: usize,
        /// Number of points.
        total: usize,
        /// The rule it breaks.
        #[source]
        source: Box<ParamError>,
    },
}

impl StudyError {
    /// A [`StudyError::Key`].
    pub(crate) fn key(
        path: impl Into<PathBuf>,
        key: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        StudyError::Key {
            path: path.into(),
            key: key.into(),
            reason: reason.into(),
        }
    }
}

/// A run that cannot proceed: results cannot be written, the results directory holds the
/// points of another study, or another run is writing into it.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Reading or writing a results file failed.
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done ("write", "read", "create", ...).
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// A complete (newline-terminated) line of a points file is not a valid point record:
    /// not a record, or its checksum does not match (edited or damaged).
    #[error("{}: line {line} is damaged: {reason}. Rerun with --quarantine to move the damaged lines to {} and keep the other records (their points run again), or with --force to start over", path.display(), damaged.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
        /// Where `--quarantine` would move it (`crate::record::damaged_path`).
        damaged: PathBuf,
    },

    /// `points.jsonl` was written for another plan: the study changed since.
    #[error("{} holds points of study `{study}` with plan {found}, but the study now gives plan {expected}: the study changed since those points were computed (or another study wrote them). Rerun with --force to discard them and start over, or choose another --out directory", path.display())]
    StudyChanged {
        /// The file.
        path: PathBuf,
        /// Study name found in the file.
        study: String,
        /// Plan hash found in the file.
        found: String,
        /// Plan hash of the study as it is now.
        expected: String,
    },

    /// Another process holds the results directory's lock: a run is writing into it.
    #[error("{} is in use by another sweep run ({holder}); wait for it to finish, or rerun with --wait to start when it does (lock file {})", dir.display(), lock.display())]
    Locked {
        /// The results directory.
        dir: PathBuf,
        /// Its lock file.
        lock: PathBuf,
        /// Who holds it, as its lock file says (pid, host, start, study, command line).
        holder: String,
    },

    /// A shard of another shard count runs in the directory: the two partitions of the grid
    /// overlap, so some points would be computed twice.
    #[error("{} is in use by shard {other} of another shard count than this run's {count} ({holder}): shards of one directory must share N, or their partitions overlap and compute points twice; wait for them to finish (lock file {})", dir.display(), lock.display())]
    ShardCount {
        /// The results directory.
        dir: PathBuf,
        /// The other shard's lock file.
        lock: PathBuf,
        /// The other shard, `K-of-M`.
        other: String,
        /// This run's shard count N.
        count: usize,
        /// Who runs it, as its lock file says.
        holder: String,
    },

    /// The run was asked to stop ([`crate::RunOptions::stop`]) before every point started:
    /// the records of the launches done are in the record file; no tables were written.
    #[error("stopped before the end: {done} launches recorded in {}, {left} not started; a rerun resumes from them", path.display())]
    Stopped {
        /// The record file the launches done were appended to.
        path: PathBuf,
        /// Points evaluated (and recorded) by this run before it stopped.
        done: usize,
        /// Points of the run not started.
        left: usize,
    },

    /// More launches than one process makes (a study above the single-machine cap).
    #[error("study `{study}` ({points} points) has {launches} points to launch in one process, more than the {cap} one process launches: run it sharded, in at least {shards} shards (`sweep run STUDY --shard K/N`, scripts/slurm/submit.sh), then `sweep merge STUDY`")]
    TooManyLaunches {
        /// The study.
        study: String,
        /// Its points.
        points: usize,
        /// Points this run would launch.
        launches: usize,
        /// The most one process launches (`study::HARD_MAX_POINTS`).
        cap: usize,
        /// The fewest shards that keep each under the cap.
        shards: usize,
    },

    /// An optimization study given to the run of a grid: its designs are a search's.
    #[error("study `{study}` is an optimization (design = \"optimize\"): a search evaluates its designs (`sweep run` does, through tipoff-optimize), not a run of its points")]
    Optimization {
        /// The study.
        study: String,
    },

    /// The thread pool could not be built.
    #[error("cannot start the thread pool")]
    Pool(#[from] rayon::ThreadPoolBuildError),

    /// Serialising a table failed (should not happen).
    #[error("cannot serialise {what}")]
    Serialise {
        /// What was being serialised.
        what: &'static str,
        /// The serialiser's error.
        #[source]
        source: serde_json::Error,
    },
}

impl RunError {
    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| RunError::Io {
            action,
            path,
            source,
        }
    }
}
