//! The statistics files of sampled studies, one module per file kind behind [`Export`]
//! (the way hyperfine's `src/export/` does): `stats.csv`/`stats.json` for every sampled
//! design ([`stats`]), `sensitivity.csv`/`sensitivity.json` for Saltelli's ([`sensitivity`]).
//!
//! An exporter only turns the finished records into bytes, and names the files it writes
//! ([`Export::files`], the one list of them); [`write`] writes them beside the tables
//! (atomically, deterministic like them: the same study and solver give the same bytes for any
//! `--jobs`). This module is the registry ([`all`]); the trait is in [`exporter`], the
//! formatting the files share in `format`.

pub mod exporter;
mod format;
pub mod sensitivity;
pub mod stats;

use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::RunError;
use crate::study::Plan;
pub use exporter::{Export, Finished};

/// Every exporter, in the order their files are written.
pub fn all() -> [&'static dyn Export; 2] {
    [&stats::Stats, &sensitivity::Sensitivity]
}

/// The exporters a study's design asks for.
pub fn exporters(plan: &Plan) -> impl Iterator<Item = &'static dyn Export> + '_ {
    all().into_iter().filter(|e| e.applies(plan))
}

/// Every file name an exporter may write.
pub fn files() -> impl Iterator<Item = &'static str> {
    all().into_iter().flat_map(|e| e.files().iter().copied())
}

/// Render the files of every exporter `run`'s study asks for and write them into `dir`.
pub fn write(dir: &Path, run: &Finished<'_>) -> Result<(), RunError> {
    for e in exporters(run.plan) {
        for (name, bytes) in e.files().iter().zip(e.render(run)?) {
            write_atomic(&dir.join(name), &bytes)?;
        }
    }
    Ok(())
}
