//! `sweep plot DIR`: find what a results directory holds and draw every chart it supports.
//!
//! - A study (`table.json`): a sampled design's figures ([`super::sampled`]), or a grid
//!   study's ([`super::study`]).
//! - An optimization (`optimum.json`): its convergence and designs ([`super::optimization`]).
//! - A launch (`history.json`): its time histories ([`super::launch`]).
//! - Subdirectories holding `history.json`: pitch angle and rate overlaid, one curve each.

use std::path::{Path, PathBuf};

use tipoff_plot::PlotError;

use super::launch::{overlay, Launch};
use super::optimization::{is_optimization, plot_optimization};
use super::sampled::plot_sampled;
use super::study::{read_table, Study};
use tipoff_study::results::LimitBounds;

const NOTHING: &str = "expected table.json (a study's results, `sweep run`), history.json (a launch, `sweep launch`), or subdirectories holding history.json";

/// Every figure of `dir` into `out`, with `limits` added to a two-dimensional study's maps
/// (see [`super::plot_dir`]).
pub(crate) fn plot_dir(
    dir: &Path,
    out: &Path,
    limits: &[LimitBounds],
) -> Result<Vec<PathBuf>, PlotError> {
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
    let no_maps = |what: &str| PlotError::NothingToPlot {
        dir: dir.to_path_buf(),
        expected: format!(
            "--limit draws on the contour maps of a two-dimensional grid study, and this is {what}"
        ),
    };
    if dir.join("table.json").is_file() {
        let table = read_table(dir)?;
        let two_dimensional = table.dimensions().len() == 2;
        if table.metadata.design.sampled().is_some() {
            if !limits.is_empty() {
                return Err(no_maps("a sampled study (its [limits] are counted in stats.csv and marked on the histograms)"));
            }
            return plot_sampled(dir, out, &table);
        }
        if !limits.is_empty() && !two_dimensional {
            return Err(no_maps("a one-dimensional study"));
        }
        let mut all = table.metadata.limits.clone();
        all.extend(limits.iter().cloned());
        return Study {
            dir,
            out,
            table: &table,
            limits: all,
        }
        .figures();
    }
    if !limits.is_empty() {
        return Err(no_maps("no grid study's results"));
    }
    if is_optimization(dir) {
        return plot_optimization(dir, out);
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
