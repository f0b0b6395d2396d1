//! What stops a search: the engine's errors, a method this build does not have, egobox's errors
//! and an interruption.

use tipoff_study::{RunError, StudyError};

/// An optimization that cannot proceed. A design that fails to launch is not one: it is an
/// infeasible evaluation, recorded with its reason.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// The results directory, the records, the thread pool.
    #[error(transparent)]
    Run(#[from] RunError),

    /// A design's plan could not be expanded (a variable's value breaks a parameter's type).
    #[error(transparent)]
    Study(#[from] StudyError),

    /// The study names a method this build does not include.
    #[error("study `{study}`: method `{method}` is not in this build of tipoff-optimize; {how}")]
    MethodUnavailable {
        /// The study.
        study: String,
        /// The method.
        method: String,
        /// How to get it.
        how: &'static str,
    },

    /// egobox-ego refused the problem or failed (its message).
    #[error("egobox-ego stopped the search: {message}")]
    Ego {
        /// egobox's error.
        message: String,
    },

    /// The search was interrupted (Ctrl-C, caught by egobox-ego between its iterations).
    #[error("the search was interrupted (Ctrl-C) after {evaluations} designs; their records are kept: rerun to resume")]
    Interrupted {
        /// Designs evaluated.
        evaluations: usize,
    },

    /// The plan is not an optimization study.
    #[error("study `{study}` is not an optimization (set design = \"optimize\" in [study])")]
    NotAnOptimization {
        /// The study.
        study: String,
    },

    /// Writing `evaluations.csv` or `optimum.json`.
    #[error("cannot write {what}")]
    Write {
        /// The file.
        what: &'static str,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}
