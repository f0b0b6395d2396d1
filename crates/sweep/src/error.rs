//! Typed errors of the sweep library.
//!
//! [`StudyError`] is bad input: a study or parameter file that cannot be read, parsed, or
//! expanded into valid launches. Every variant names the file, and the key and the reason where
//! there is one. [`RunError`] is a run that cannot proceed (results directory, resume state).
//! A launch that fails to integrate is neither: it is a failed row of the table.
//!
//! The text of messages follows two conventions, each one helper used everywhere: numbers
//! in shortest round-trip form ([`num`]), and user-given strings of any length shortened
//! to a readable excerpt ([`excerpt`]).

use std::path::PathBuf;

use tipoff::ParamError;

/// A number as messages (and `sweep check`) print it: the shortest decimal that reads back
/// as the same `f64` -- plain for moderate magnitudes (`2.5`, `12`, `0.001`), in exponent
/// form outside `1e-5 <= |x| < 1e16` (`1e308`, `5e-324`, `1.2e-7`), where the plain form runs
/// to hundreds of digits. The switch points are those of the JSON numbers of the tables
/// (serde_json's); unlike JSON, a whole number has no `.0` (`12`, as it is written) and a
/// positive exponent no `+` (`1e308`, where JSON writes `1e+308`).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A TOML value as messages print it: numbers through [`num`], strings quoted and shortened
/// by [`excerpt`], anything else in TOML syntax.
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => num(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => format!("\"{}\"", excerpt(s)),
        other => excerpt(&other.to_string()),
    }
}

/// Most characters of a user-given string that a message repeats (see [`excerpt`]).
pub const EXCERPT_CHARS: usize = 60;

/// A user-given string as a message repeats it: whole if it has at most [`EXCERPT_CHARS`]
/// characters, else its start, `...` and its length in bytes (a 10 MB name is not repeated).
pub fn excerpt(s: &str) -> String {
    if s.chars().count() <= EXCERPT_CHARS {
        return s.to_string();
    }
    let head: String = s.chars().take(EXCERPT_CHARS - 20).collect();
    format!("{head}... ({} bytes)", s.len())
}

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

    /// A complete (newline-terminated) line of `points.jsonl` is not a point record.
    #[error("{}: line {line} is not a point record; the file was edited or is not a sweep's (rerun with --force to start over)", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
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

/// A figure that cannot be drawn: its input cannot be read or understood, the directory holds
/// nothing plottable, or writing the SVG/PNG file failed. Every variant names the file or
/// directory.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Reading an input or writing a figure failed.
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done ("read", "create", ...).
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// An input file is not in the expected format (`table.json`, `<output>.csv`,
    /// `history.json`).
    #[error("{}: {reason}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },

    /// The chart has nothing finite to draw (every point missing or NaN).
    #[error("{}: nothing to draw: {reason}", path.display())]
    NoData {
        /// The figure that was to be written (its stem).
        path: PathBuf,
        /// Which data were empty.
        reason: String,
    },

    /// The plotting backend failed to draw or to write a figure.
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The figure file.
        path: PathBuf,
        /// The backend's error.
        message: String,
    },

    /// The directory holds nothing `sweep plot` can draw.
    #[error("{}: nothing to plot: {expected}", dir.display())]
    NothingToPlot {
        /// The directory.
        dir: PathBuf,
        /// What was looked for.
        expected: String,
    },
}

impl PlotError {
    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| PlotError::Io {
            action,
            path,
            source,
        }
    }
}

/// `sweep reproduce` could not finish: a study, a validation launch, a figure or the report.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// A study file is bad input.
    #[error(transparent)]
    Study(#[from] StudyError),

    /// A study run could not proceed.
    #[error(transparent)]
    Run(#[from] RunError),

    /// Reading or writing a file failed.
    #[error("cannot {what}: {}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done.
        what: &'static str,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// A study file could not be coarsened for `--quick`.
    #[error("{}: cannot coarsen the study for --quick", path.display())]
    Coarsen {
        /// The study file.
        path: PathBuf,
        /// The TOML error.
        #[source]
        source: toml::de::Error,
    },

    /// A study table read back from disk is not what `sweep run` writes.
    #[error("{}: unexpected table: {what}", path.display())]
    Table {
        /// The `table.json`.
        path: PathBuf,
        /// What is wrong with it.
        what: String,
    },

    /// A validation launch failed to integrate.
    #[error("validation launch `{case}` failed")]
    Solve {
        /// Which launch.
        case: String,
        /// The solver's error (t, step size).
        #[source]
        source: tipoff::SolveError,
    },

    /// A figure could not be drawn.
    #[error("cannot draw figure {figure}")]
    Plot {
        /// The figure's file stem.
        figure: String,
        /// The plotting error.
        #[source]
        source: crate::plot::PlotError,
    },

    /// The thread pool could not be built.
    #[error("cannot start the thread pool: {0}")]
    Pool(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_shortest_round_trip_form() {
        let cases = [
            (2.5, "2.5"),
            (12.0, "12"),
            (4.0, "4"),
            (3.95, "3.95"),
            (0.1, "0.1"),
            (0.30000000000000004, "0.30000000000000004"),
            (1.2e7, "12000000"),
            (1.2e15, "1200000000000000"),
            (1e16, "1e16"),
            (1e308, "1e308"),
            (f64::MAX, "1.7976931348623157e308"),
            (-1e300, "-1e300"),
            (1e-5, "0.00001"),
            (9.9e-6, "9.9e-6"),
            (5e-324, "5e-324"),
            (2.2250738585072014e-308, "2.2250738585072014e-308"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, text) in cases {
            assert_eq!(num(x), text, "{x:?}");
            assert_eq!(num(x).parse::<f64>().unwrap(), x, "{text} round-trips");
        }
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn long_strings_are_excerpted() {
        assert_eq!(excerpt("guideway_length"), "guideway_length");
        let long = "x".repeat(10 << 20);
        let e = excerpt(&long);
        assert_eq!(e, format!("{}... (10485760 bytes)", "x".repeat(40)));
        assert_eq!(
            excerpt(&"é".repeat(61)),
            format!("{}... (122 bytes)", "é".repeat(40))
        );
        assert_eq!(toml_text(&toml::Value::Float(5e-324)), "5e-324");
        assert_eq!(toml_text(&toml::Value::String("a".into())), "\"a\"");
        assert_eq!(toml_text(&toml::Value::Integer(-3)), "-3");
    }
}
