//! The error of `sweep reproduce`.

use std::path::PathBuf;

use tipoff_study::{RunError, StudyError};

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
        source: tipoff_plot::PlotError,
    },

    /// The thread pool could not be built.
    #[error("cannot start the thread pool: {0}")]
    Pool(String),
}
