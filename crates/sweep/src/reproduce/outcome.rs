//! The values a reproduction passes around: how to run it ([`Options`]), what each Section 4
//! study gave ([`StudyRun`]) and what the whole run found ([`Outcome`]).

use std::path::PathBuf;

use super::claims::{Check, Claim, Verdict};

/// How to reproduce.
#[derive(Clone, Debug)]
pub struct Options {
    /// Where the report, figures and study directories go (`results/` for the full run).
    pub out_dir: PathBuf,
    /// Where the study files are (`studies/`).
    pub studies_dir: PathBuf,
    /// Coarse grids (a quarter of the steps of each numeric axis).
    pub quick: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Progress bars for the studies.
    pub progress: bool,
    /// Discard earlier study results in `out_dir` (as `sweep run --force`).
    pub force: bool,
}

/// One Section 4 study of the reproduction.
#[derive(Clone, Debug)]
pub struct StudyRun {
    /// Study name (`guideway_length`, ...).
    pub name: String,
    /// Its results directory.
    pub dir: PathBuf,
    /// Grid points, ok points.
    pub points: usize,
    /// Points that ran ok.
    pub ok: usize,
    /// Points where a shoe force went negative (the rigid contact pulled), per set of the
    /// second axis (or `("all", ..)`): `(label, pulled, ok points)`.
    pub pulled: Vec<(String, usize, usize)>,
    /// Points outside the model's validity regime, by reason (the check, from the record's
    /// error): `(reason, points, largest excess over the limit)`.
    pub out_of_regime: Vec<(String, usize, f64)>,
}

/// What a reproduction found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The report written.
    pub report: PathBuf,
    /// Every figure file written.
    pub figures: Vec<PathBuf>,
    /// Published numbers.
    pub checks: Vec<Check>,
    /// Textual claims.
    pub claims: Vec<Claim>,
}

impl Outcome {
    /// True unless a published number with a tolerance left it.
    pub fn published_ok(&self) -> bool {
        self.checks.iter().all(|c| c.verdict() != Verdict::Fail)
    }
}
