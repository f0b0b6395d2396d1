//! `sweep plot DIR`: the figures of a results directory, read from the files the study engine
//! writes (`table.json`, the `<output>.csv` matrices, `stats.json`, `sensitivity.json`,
//! `history.json`) and drawn with `tipoff_plot`.
//!
//! - [`plot_dir`]: a study's directory, a launch's, or a directory of launch directories.
//! - [`compare_dirs`]: a study's contour matrices minus another's on the same grid
//!   (`sweep plot DIR --compare BASE`: resting shoes against captive ones).

mod compare;
mod dir;
mod launch;
mod optimization;
mod sampled;
mod study;

use std::path::{Path, PathBuf};

pub use compare::compare_dirs;
pub use study::set_assigns;
use tipoff_plot::PlotError;
use tipoff_study::results::LimitBounds;

/// What `sweep plot DIR` does: draw every chart the directory's contents support into `out`
/// (created if needed); returns the paths written.
///
/// - `dir/table.json` (a study): a contour map per `<output>.csv` matrix of a study whose
///   two dimensions are numeric (log axes where the axis is log-spaced); a line chart per
///   matrix, one curve per set, when one dimension is a set axis; for a one-dimensional
///   study a line chart per numeric output against the axis. Files `<output>.{svg,png}`.
/// - `dir/history.json` (a launch, `sweep launch`): `pitch_angle`, `pitch_rate` and
///   `shoe_forces` against time, with t_F and t_R marked.
/// - subdirectories each holding `history.json`: overlays `pitch_angle` and `pitch_rate`, one
///   curve per subdirectory (sorted by name), t_F and t_R of the first.
///
/// - a sampled study's `dir/table.json` (`metadata.design` an object): per numeric output
///   `hist_<output>` (percentiles and limits marked, from `stats.json`), `scatter_<output>`
///   (against each uncertain input) and, for Saltelli, `sobol_<output>` (S1 and ST with their
///   intervals, from `sensitivity.json`); with grid axes, the histograms only, one outline per
///   grid point.
///
/// - an optimization's directory (`optimum.json`, `evaluations.csv`): `convergence` (the best
///   feasible objective after each evaluation, every evaluation's objective) and, per pair of
///   variables, `designs_<a>_<b>` (the designs evaluated, feasible and not, the optimum, the
///   search path).
///
/// A two-dimensional grid study's contour maps carry its `[limits]` (`metadata.limits`) and
/// `limits` (`sweep plot --limit`): the region beyond each greyed, its boundary in red.
///
/// A study's figure whose points are all missing is skipped. Anything else is
/// [`PlotError::NothingToPlot`], naming the directory.
pub fn plot_dir(dir: &Path, out: &Path, limits: &[LimitBounds]) -> Result<Vec<PathBuf>, PlotError> {
    dir::plot_dir(dir, out, limits)
}

#[cfg(test)]
mod tests {
    use tipoff_plot::labels::label;

    #[test]
    fn every_output_has_a_label_without_a_literal_underscore() {
        // No label of a known output keeps a literal underscore outside the subscript markup.
        for o in tipoff_study::outputs::CATALOG {
            let l = label(o.name);
            let bare = l.replace("_{", "");
            assert!(!bare.contains('_'), "{}: {l}", o.name);
        }
    }
}
