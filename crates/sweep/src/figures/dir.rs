//! `sweep plot DIR`: find what a results directory holds and draw every chart it supports.
//!
//! - A study (`table.json`): a sampled design's figures ([`super::sampled`]), or a grid
//!   study's ([`super::study`]).
//! - A launch (`history.json`): its time histories ([`super::launch`]).
//! - Subdirectories holding `history.json`: pitch angle and rate overlaid, one curve each.

use std::path::{Path, PathBuf};

use tipoff_plot::PlotError;

use super::launch::{overlay, Launch};
use super::sampled::plot_sampled;
use super::study::{read_table, Study};

const NOTHING: &str = "expected table.json (a study's results, `sweep run`), history.json (a launch, `sweep launch`), or subdirectories holding history.json";

/// Every figure of `dir` into `out` (see [`super::plot_dir`]).
pub(crate) fn plot_dir(dir: &Path, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    if !dir.is_dir() {
        let what = if dir.exists() {
            "not a directory"
        } else {
            "does not exist"
        };
        return Err(PlotError::NothingToPlot {
            dir: dir.to_path_buf(),
            expected: format!("{what} (expected a results directory)"),
        });
    }
    if dir.join("table.json").is_file() {
        let table = read_table(dir)?;
        if table.metadata.design.sampled().is_some() {
            return plot_sampled(dir, out, &table);
        }
        return Study {
            dir,
            out,
            table: &table,
        }
        .figures();
    }
    let history = dir.join("history.json");
    if history.is_file() {
        return Launch::load(&history)?.plot(out);
    }
    let mut subs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(PlotError::io("read", dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("history.json").is_file())
        .collect();
    subs.sort();
    if subs.is_empty() {
        return Err(PlotError::NothingToPlot {
            dir: dir.to_path_buf(),
            expected: NOTHING.into(),
        });
    }
    overlay(&subs, out)
}
