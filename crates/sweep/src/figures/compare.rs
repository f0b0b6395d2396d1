//! `sweep plot DIR --compare BASE`: a study's contour matrices beside another study's on the
//! same grid, drawn as the difference `DIR - BASE` (e.g. resting shoes minus captive ones,
//! `results/resting_shoes` against `results/mass_rigidity`): one map `compare_<output>` per
//! matrix both directories hold, with the two studies named in its title.
//!
//! The grids must be the same (axis names and every row and column label); the difference is
//! missing (a blank cell) where either study's point is.

use std::path::{Path, PathBuf};

use super::study::{axis_label, is_log, numbers, read_table, Matrix};
use tipoff_plot::labels::{label, typeset};
use tipoff_plot::{contour_map, ContourMap, PlotError};
use tipoff_study::results::Column;

/// A study's results directory as the comparison reads it.
struct Side {
    dir: PathBuf,
    name: String,
    columns: Vec<Column>,
    /// The matrices its `table.json` lists (or every output's, for older tables).
    matrices: Vec<String>,
}

impl Side {
    fn load(dir: &Path) -> Result<Side, PlotError> {
        if !dir.join("table.json").is_file() {
            return Err(PlotError::NothingToPlot {
                dir: dir.to_path_buf(),
                expected: "table.json (a two-axis study's results, `sweep run`) to compare".into(),
            });
        }
        let table = read_table(dir)?;
        let matrices = match table.metadata.matrices.clone() {
            Some(listed) => listed,
            None => table.outputs().map(|c| c.name.clone()).collect(),
        };
        Ok(Side {
            dir: dir.to_path_buf(),
            name: table.metadata.study,
            columns: table.columns,
            matrices,
        })
    }

    /// The unit of column `name` (empty when it has none or is not there).
    fn unit(&self, name: &str) -> &str {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map_or("", Column::unit_text)
    }
}

/// Draw `compare_<output>` (`dir - base`) into `out` for every numeric-axis matrix both
/// directories have; returns the paths written. Different grids are a
/// [`PlotError::Format`]; no common matrix is [`PlotError::NothingToPlot`].
pub fn compare_dirs(dir: &Path, base: &Path, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let (a, b) = (Side::load(dir)?, Side::load(base)?);
    let mut written = Vec::new();
    for o in a.matrices.iter().filter(|o| b.matrices.contains(o)) {
        let (pa, pb) = (
            a.dir.join(format!("{o}.csv")),
            b.dir.join(format!("{o}.csv")),
        );
        if !pa.is_file() || !pb.is_file() {
            continue;
        }
        let (ma, mb) = (Matrix::read(&pa)?, Matrix::read(&pb)?);
        if (&ma.row_axis, &ma.col_axis, &ma.rows, &ma.cols)
            != (&mb.row_axis, &mb.col_axis, &mb.rows, &mb.cols)
        {
            return Err(PlotError::Format {
                path: pb,
                reason: format!(
                    "not the grid of {} ({} x {} against {} x {}): a comparison needs the same axes and values",
                    pa.display(),
                    ma.row_axis,
                    ma.col_axis,
                    mb.row_axis,
                    mb.col_axis
                ),
            });
        }
        let (Some(r), Some(c)) = (numbers(&ma.rows), numbers(&ma.cols)) else {
            continue;
        };
        let z: Vec<Vec<f64>> =
            ma.z.iter()
                .zip(&mb.z)
                .map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| x - y).collect())
                .collect();
        if !z.iter().flatten().any(|v| v.is_finite()) {
            continue;
        }
        let map = ContourMap {
            title: format!("{}: {} − {}", label(o), typeset(&a.name), typeset(&b.name)),
            x_label: axis_label(&ma.col_axis, a.unit(&ma.col_axis)),
            y_label: axis_label(&ma.row_axis, a.unit(&ma.row_axis)),
            z_label: format!("difference of {}", axis_label(o, a.unit(o))),
            log_x: is_log(&a.columns, &ma.col_axis, &c),
            log_y: is_log(&a.columns, &ma.row_axis, &r),
            x: c,
            y: r,
            z,
            levels: None,
            limits: Vec::new(),
        };
        written.extend(contour_map(&map, &out.join(format!("compare_{o}")))?);
    }
    if written.is_empty() {
        return Err(PlotError::NothingToPlot {
            dir: dir.to_path_buf(),
            expected: format!(
                "a contour matrix (<output>.csv) that {} has too, on numeric axes (none in common)",
                base.display()
            ),
        });
    }
    Ok(written)
}
