//! The files of a results directory: the run loop's own (`points.jsonl`, `run.json`, the
//! shards', `curves.json`), and those of the writers it calls, each asked for its own list (the tables
//! [`crate::table::files`], the exporters [`crate::export::files`]). What `--force` deletes and
//! what a killed run may have left half-written follow from these lists.

use std::path::Path;

use super::shard;
use crate::atomic::{is_temporary, remove_if_exists, write_atomic};
use crate::curves::{self, CURVES_FILE};
use crate::error::RunError;
use crate::study::Plan;
use crate::{export, table};

/// The record file.
pub const POINTS_FILE: &str = "points.jsonl";
/// The run-specific metadata (dates, wall times, threads).
pub const RUN_FILE: &str = "run.json";

/// The files a run writes: records, run metadata, the curves the records reference, and
/// every file the table writer and the exporters may write.
pub fn results_files() -> impl Iterator<Item = String> {
    [POINTS_FILE, RUN_FILE, CURVES_FILE]
        .into_iter()
        .map(String::from)
        .chain(table::files())
        .chain(export::files().map(String::from))
}

/// `curves.json` ([`crate::curves::file_bytes`]): the plan's thrust curves, once each, which
/// its records reference (`"thrust_curve": "sha256:..."`); written before any record (so a
/// killed run's records resolve too) by a run, a shard, a merge and a search, the same bytes
/// for every part of one plan (an atomic replacement, so shards may write it at once).
/// Deleted for a plan without curves, so that it never describes another study's records.
pub(super) fn write_curves(dir: &Path, plan: &Plan) -> Result<(), RunError> {
    let path = dir.join(CURVES_FILE);
    if plan.curves.is_empty() {
        return remove_if_exists(&path);
    }
    let bytes = curves::file_bytes(&plan.curves);
    if std::fs::read(&path).is_ok_and(|old| old == bytes) {
        return Ok(());
    }
    write_atomic(&path, &bytes)
}

/// `--force`: delete every file a run writes, the shards' included.
pub(super) fn discard_results(dir: &Path) -> Result<(), RunError> {
    for f in results_files() {
        remove_if_exists(&dir.join(f))?;
    }
    for (_, f) in shard::points_files(dir)?
        .into_iter()
        .chain(shard::run_files(dir)?)
    {
        remove_if_exists(&f)?;
    }
    Ok(())
}

/// Delete the temporary files of atomic writes that a killed run left in `dir`: every
/// `.sweep-*.tmp` file ([`is_temporary`]), and the `<file>.tmp` of each results file (the
/// fixed temporary name other sweep builds write). Only call it holding the directory's lock.
pub(super) fn remove_leftover_temporaries(dir: &Path) -> Result<(), RunError> {
    let entries = std::fs::read_dir(dir).map_err(RunError::io("list", dir))?;
    for entry in entries {
        let entry = entry.map_err(RunError::io("list", dir))?;
        let name = entry.file_name();
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && is_temporary(&name.to_string_lossy()) {
            remove_if_exists(&entry.path())?;
        }
    }
    for f in results_files() {
        remove_if_exists(&dir.join(format!("{f}.tmp")))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The list is the writers' own: the tables, every matrix, every exporter's files.
    #[test]
    fn the_results_files_are_the_writers_lists() {
        let files: Vec<String> = results_files().collect();
        for f in [
            "points.jsonl",
            "run.json",
            "curves.json",
            "table.csv",
            "table.json",
            "theta_deg.csv",
            "w_cg_t_r.csv",
            "stats.csv",
            "stats.json",
            "sensitivity.csv",
            "sensitivity.json",
        ] {
            assert!(files.iter().any(|g| g == f), "{f}");
        }
        assert_eq!(
            files.len(),
            3 + 2 + crate::outputs::CATALOG.len() + 4,
            "{files:?}"
        );
    }
}
