//! The figures of a study's directory (`table.json`, as `sweep run` writes it), read with the
//! engine's typed reader ([`tipoff_study::results`]):
//!
//! - two dimensions: each `<output>.csv` matrix (first dimension down, second across, top-left
//!   cell `row_axis\column_axis`, empty cell = missing) becomes a contour map when both axes
//!   are numeric, or a line chart with one curve per set when one is a set axis; only the
//!   matrices `metadata.matrices` lists when it is there (tables written before that field:
//!   every output whose `<output>.csv` exists);
//! - one dimension: each numeric output is a line chart against the (first numeric) axis.
//!
//! An axis is drawn log when `table.json` describes it as a log range (`(log, ...)` in the axis
//! column's description) or, for explicit values, when they are positive and evenly spaced in
//! log but not in linear.

use std::path::{Path, PathBuf};

use tipoff_plot::labels::{label, set_legend, typeset, with_unit};
use tipoff_plot::{contour_map, line_chart, ContourMap, LimitRegion, LineChart, PlotError, Series};
use tipoff_study::results::{self, Column, ColumnKind, LimitBounds, Metadata, ReadError, Table};
use tipoff_study::text::num;

/// `dir/table.json`, read; the reader's errors as plot errors, naming the file.
pub(super) fn read_table(dir: &Path) -> Result<Table, PlotError> {
    results::read(dir).map_err(|e| match e {
        ReadError::Io { path, source } => PlotError::Io {
            action: "read",
            path,
            source,
        },
        ReadError::Json { path, source } => PlotError::Format {
            path,
            reason: format!("not valid JSON: {source}"),
        },
        ReadError::Format { path, reason } => PlotError::Format { path, reason },
    })
}

/// The label of a quantity or axis with its unit (none for dimensionless ones).
pub(super) fn axis_label(name: &str, unit: &str) -> String {
    with_unit(&label(name), unit)
}

/// A short title: the study and the output's description without its equation reference
/// (`, Eq. 2.28 as printed`, ` (Eq. 2.27)`, ` of Eq. 2.27`: the paper's numbering is the
/// table's documentation, not a reader's), then up to its first parenthesis or semicolon when
/// it is long, typeset.
fn title(study: &str, description: &str) -> String {
    let mut d = description.to_string();
    if let Some(i) = [", Eq.", " (Eq.", " of Eq."]
        .iter()
        .filter_map(|m| d.find(m))
        .min()
    {
        d.truncate(i);
    }
    if d.len() > 50 {
        if let Some(i) = d.find([';', '(']) {
            d.truncate(i);
        }
    }
    format!(
        "{}: {}",
        typeset(study),
        typeset(d.trim_end().trim_end_matches(','))
    )
}

/// Whether a study's axis is drawn log: `table.json` describes it as a log range (`(log,
/// ...)` in the axis column's description) or its values are positive and evenly spaced in
/// log10 but not in linear.
pub(super) fn is_log(columns: &[Column], axis: &str, values: &[f64]) -> bool {
    if columns
        .iter()
        .any(|c| c.name == axis && c.kind == ColumnKind::Axis && c.description.contains("(log,"))
    {
        return true;
    }
    let even = |v: &[f64]| {
        let d: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
        let m = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
        m > 0.0 && d.iter().all(|x| (x - d[0]).abs() <= 1e-6 * m)
    };
    let logs: Vec<f64> = values.iter().map(|v| v.log10()).collect();
    values.len() >= 3 && values.iter().all(|&v| v > 0.0) && even(&logs) && !even(values)
}

/// What lies beyond limit `l` of an output in `unit`, as markup: `|θ̇| > 20 deg/s`,
/// `θ < -3 deg or θ > 3 deg`.
pub(super) fn limit_label(l: &LimitBounds, unit: &str) -> String {
    let name = label(&l.output);
    let with = |x: f64| match unit {
        "" | "-" => num(x),
        u => format!("{} {u}", num(x)),
    };
    let mut parts = Vec::new();
    if let Some(a) = l.abs_max {
        parts.push(format!("|{name}| > {}", with(a)));
    }
    if let Some(m) = l.min {
        parts.push(format!("{name} < {}", with(m)));
    }
    if let Some(m) = l.max {
        parts.push(format!("{name} > {}", with(m)));
    }
    parts.join(" or ")
}

/// A study's results directory and its table, and where its figures go.
pub(super) struct Study<'a> {
    /// The results directory.
    pub(super) dir: &'a Path,
    /// Where the figures go.
    pub(super) out: &'a Path,
    /// Its `table.json`.
    pub(super) table: &'a Table,
    /// The limits drawn on its contour maps: `metadata.limits` (the study's `[limits]`) and
    /// those `sweep plot --limit` adds.
    pub(super) limits: Vec<LimitBounds>,
}

impl Study<'_> {
    /// Every figure of the study: by its number of dimensions (three or more: none, an error).
    pub(super) fn figures(&self) -> Result<Vec<PathBuf>, PlotError> {
        match self.table.dimensions().len() {
            2 => self.matrix_figures(),
            1 => self.curve_figures(),
            n => Err(PlotError::NothingToPlot {
                dir: self.dir.to_path_buf(),
                expected: format!(
                    "a study with {n} dimensions ({}): figures are drawn for one dimension (a curve per output) or two (from the <output>.csv matrices)",
                    self.table.metadata.grid
                ),
            }),
        }
    }

    /// The figure title of output `o`.
    fn title(&self, o: &Column) -> String {
        title(&self.table.metadata.study, &o.description)
    }

    /// The label of column `name` with its unit.
    fn label(&self, name: &str) -> String {
        let unit = self.table.column(name).map_or("", Column::unit_text);
        axis_label(name, unit)
    }

    fn is_log(&self, axis: &str, values: &[f64]) -> bool {
        is_log(&self.table.columns, axis, values)
    }

    /// Two dimensions: a contour map or set curves per matrix the run wrote.
    fn matrix_figures(&self) -> Result<Vec<PathBuf>, PlotError> {
        let listed = self.table.metadata.matrices.as_ref();
        let mut written = Vec::new();
        for o in self.table.outputs() {
            if listed.is_some_and(|l| !l.contains(&o.name)) {
                continue;
            }
            let path = self.dir.join(format!("{}.csv", o.name));
            if !path.is_file() {
                continue;
            }
            let m = Matrix::read(&path)?;
            let stem = self.out.join(&o.name);
            let drawn = match (numbers(&m.rows), numbers(&m.cols)) {
                (Some(r), Some(c)) => contour_map(&self.contour(o, m, r, c)?, &stem),
                (Some(r), None) => line_chart(&self.set_curves(o, &m, &r), &stem),
                (None, Some(c)) => line_chart(&self.set_curves(o, &m.transposed(), &c), &stem),
                (None, None) => continue,
            };
            keep(drawn, &mut written)?;
        }
        if written.is_empty() {
            return Err(PlotError::NothingToPlot {
                dir: self.dir.to_path_buf(),
                expected: format!(
                    "a two-dimensional study ({}): expected <output>.csv contour matrices with at least one numeric axis and some values (none found)",
                    self.table.metadata.grid
                ),
            });
        }
        Ok(written)
    }

    /// The contour map of output `o`'s matrix `m` on its numeric rows `r` and columns `c`,
    /// with the study's limits.
    fn contour(
        &self,
        o: &Column,
        m: Matrix,
        r: Vec<f64>,
        c: Vec<f64>,
    ) -> Result<ContourMap, PlotError> {
        let limits = self
            .limits
            .iter()
            .map(|l| self.limit_region(l, &m))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ContourMap {
            title: self.title(o),
            x_label: self.label(&m.col_axis),
            y_label: self.label(&m.row_axis),
            z_label: axis_label(&o.name, o.unit_text()),
            log_x: self.is_log(&m.col_axis, &c),
            log_y: self.is_log(&m.row_axis, &r),
            x: c,
            y: r,
            z: m.z,
            levels: None,
            limits,
        })
    }

    /// Limit `l` on the grid of matrix `m`: its output's own matrix (`<output>.csv`, the same
    /// rows and columns).
    fn limit_region(&self, l: &LimitBounds, m: &Matrix) -> Result<LimitRegion, PlotError> {
        let path = self.dir.join(format!("{}.csv", l.output));
        if !path.is_file() {
            return Err(PlotError::Format {
                path,
                reason: format!(
                    "the limit on `{}` is drawn from its contour matrix, which the study did not write (add it to outputs.matrices)",
                    l.output
                ),
            });
        }
        let lm = Matrix::read(&path)?;
        if lm.rows != m.rows || lm.cols != m.cols {
            return Err(PlotError::Format {
                path,
                reason: "not on the same grid as the other matrices".into(),
            });
        }
        let (min, max) = match l.abs_max {
            Some(a) => (
                Some(l.min.map_or(-a, |m| m.max(-a))),
                Some(l.max.map_or(a, |m| m.min(a))),
            ),
            None => (l.min, l.max),
        };
        Ok(LimitRegion {
            label: limit_label(
                l,
                self.table.column(&l.output).map_or("", Column::unit_text),
            ),
            z: lm.z,
            min,
            max,
        })
    }

    /// One curve per column (a set) of output `o`'s matrix `m` against its numeric rows `r`,
    /// each labelled with what its set assigns.
    fn set_curves(&self, o: &Column, m: &Matrix, r: &[f64]) -> LineChart {
        let meta = &self.table.metadata;
        let series = m
            .cols
            .iter()
            .enumerate()
            .map(|(j, set)| Series {
                label: set_legend(set, &set_assigns(meta, &m.col_axis, set)),
                points: r.iter().zip(&m.z).map(|(&x, row)| (x, row[j])).collect(),
                dashed: false,
                points_only: false,
            })
            .collect();
        LineChart {
            title: self.title(o),
            x_label: self.label(&m.row_axis),
            y_label: axis_label(&o.name, o.unit_text()),
            log_x: self.is_log(&m.row_axis, r),
            series,
            markers: Vec::new(),
            note: String::new(),
        }
    }

    /// One dimension: a line chart per numeric output against the first numeric axis.
    fn curve_figures(&self) -> Result<Vec<PathBuf>, PlotError> {
        let rows = &self.table.rows;
        let axis = self
            .table
            .columns
            .iter()
            .filter(|c| c.kind == ColumnKind::Axis)
            .find(|a| rows.iter().all(|r| r[&a.name].is_number()))
            .ok_or_else(|| PlotError::NothingToPlot {
                dir: self.dir.to_path_buf(),
                expected:
                    "a one-dimensional study over sets: expected a numeric axis to plot against"
                        .into(),
            })?;
        let num = |r: &results::Row, name: &str| r.number(name).unwrap_or(f64::NAN);
        let xs: Vec<f64> = rows.iter().map(|r| num(r, &axis.name)).collect();
        let log_x = self.is_log(&axis.name, &xs);
        let mut written = Vec::new();
        for o in self.table.outputs() {
            if !rows.iter().any(|r| r[&o.name].is_number()) {
                continue; // flags, or every point failed
            }
            let chart = LineChart {
                title: self.title(o),
                x_label: axis_label(&axis.name, axis.unit_text()),
                y_label: axis_label(&o.name, o.unit_text()),
                series: vec![Series {
                    label: label(&o.name),
                    points: xs
                        .iter()
                        .zip(rows)
                        .map(|(&x, r)| (x, num(r, &o.name)))
                        .collect(),
                    dashed: false,
                    points_only: false,
                }],
                markers: Vec::new(),
                log_x,
                note: String::new(),
            };
            keep(line_chart(&chart, &self.out.join(&o.name)), &mut written)?;
        }
        if written.is_empty() {
            return Err(PlotError::NothingToPlot {
                dir: self.dir.to_path_buf(),
                expected:
                    "a one-dimensional study: expected numeric outputs in table.json (none found)"
                        .into(),
            });
        }
        Ok(written)
    }
}

/// A study's figure: written, or skipped when every point of it is missing (an output that
/// no launch produced); other errors stop.
fn keep(
    result: Result<Vec<PathBuf>, PlotError>,
    written: &mut Vec<PathBuf>,
) -> Result<(), PlotError> {
    match result {
        Ok(paths) => written.extend(paths),
        Err(PlotError::NoData { .. }) => {}
        Err(e) => return Err(e),
    }
    Ok(())
}

/// All labels as numbers, or `None`.
pub(super) fn numbers(labels: &[String]) -> Option<Vec<f64>> {
    labels
        .iter()
        .map(|s| s.trim().parse::<f64>().ok())
        .collect()
}

/// A contour matrix file.
pub(super) struct Matrix {
    pub(super) row_axis: String,
    pub(super) col_axis: String,
    pub(super) rows: Vec<String>,
    pub(super) cols: Vec<String>,
    /// `z[row][col]`, NaN where the cell is empty.
    pub(super) z: Vec<Vec<f64>>,
}

impl Matrix {
    /// Read a matrix file (`<output>.csv`).
    pub(super) fn read(path: &Path) -> Result<Matrix, PlotError> {
        let bad = |reason: String| PlotError::Format {
            path: path.to_path_buf(),
            reason,
        };
        let bytes = std::fs::read(path).map_err(PlotError::io("read", path))?;
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(bytes.as_slice());
        let mut records = r.records();
        let head = records
            .next()
            .ok_or_else(|| bad("empty file".into()))?
            .map_err(|e| bad(e.to_string()))?;
        let corner = head.get(0).unwrap_or_default();
        let (row_axis, col_axis) = corner.split_once('\\').ok_or_else(|| {
            bad(format!(
                "the top-left cell is `{corner}`, expected `row_axis\\column_axis`"
            ))
        })?;
        let cols: Vec<String> = head.iter().skip(1).map(String::from).collect();
        let (mut rows, mut z) = (Vec::new(), Vec::new());
        for (i, rec) in records.enumerate() {
            let rec = rec.map_err(|e| bad(e.to_string()))?;
            if rec.len() != cols.len() + 1 {
                return Err(bad(format!(
                    "line {}: {} cells, expected {}",
                    i + 2,
                    rec.len(),
                    cols.len() + 1
                )));
            }
            rows.push(rec[0].to_string());
            let mut line = Vec::with_capacity(cols.len());
            for (j, c) in rec.iter().skip(1).enumerate() {
                let v = if c.trim().is_empty() {
                    f64::NAN
                } else {
                    c.trim().parse::<f64>().map_err(|_| {
                        bad(format!(
                            "line {}, column {}: `{c}` is not a number",
                            i + 2,
                            j + 2
                        ))
                    })?
                };
                line.push(v);
            }
            z.push(line);
        }
        if rows.is_empty() || cols.is_empty() {
            return Err(bad("no values".into()));
        }
        Ok(Matrix {
            row_axis: row_axis.to_string(),
            col_axis: col_axis.to_string(),
            rows,
            cols,
            z,
        })
    }

    /// The same matrix with rows and columns exchanged.
    fn transposed(&self) -> Matrix {
        let z = (0..self.cols.len())
            .map(|j| self.z.iter().map(|row| row[j]).collect())
            .collect();
        Matrix {
            row_axis: self.col_axis.clone(),
            col_axis: self.row_axis.clone(),
            rows: self.cols.clone(),
            cols: self.rows.clone(),
            z,
        }
    }
}

/// What set `set` of the set axis `axis` assigns, from a `table.json`'s `metadata.axes[].sets`
/// (numbers only; the rigidities first, vehicle before guideway, then by name): the input of
/// [`set_legend`]. Empty when the metadata does not say.
pub fn set_assigns(meta: &Metadata, axis: &str, set: &str) -> Vec<(String, f64)> {
    let Some(sets) = meta.axis(axis).and_then(|a| a.set(set)) else {
        return Vec::new();
    };
    let rank = |k: &str| match k {
        "e_v_i_v" => 0,
        "e_g_i_g" => 1,
        _ => 2,
    };
    let mut v: Vec<(String, f64)> = sets
        .iter()
        .filter_map(|(k, v)| Some((k.clone(), v.as_f64()?)))
        .collect();
    v.sort_by(|a, b| rank(&a.0).cmp(&rank(&b.0)).then(a.0.cmp(&b.0)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Titles carry no equation numbers (issue 24 item 9); the catalogue's descriptions.
    #[test]
    fn titles_drop_the_papers_equation_references() {
        for (description, shown) in [
            (
                "pitch rate at t_R, Eq. 2.28 as printed",
                "s: pitch rate at t_{R}",
            ),
            (
                "pitch angle at t_R, vehicle formulation (Eq. 2.27)",
                "s: pitch angle at t_{R}, vehicle formulation",
            ),
            (
                "pitch rate at t_R, plain time derivative of Eq. 2.27",
                "s: pitch rate at t_{R}, plain time derivative",
            ),
            ("take-off time", "s: take-off time"),
        ] {
            assert_eq!(title("s", description), shown, "{description}");
        }
    }

    /// A table's metadata with `axes`, the other fields as the engine writes them.
    fn metadata(axes: serde_json::Value) -> Metadata {
        serde_json::from_value(serde_json::json!({
            "study": "s", "description": "", "study_file": "s.toml", "study_sha256": "",
            "plan_sha256": "", "solver": {"name": "tipoff", "version": "0", "fingerprint": ""},
            "sweep_version": "0", "grid": "", "combine": "product", "axes": axes,
            "couplings": {}, "model_options": {}, "fixed": {}, "totals": {},
        }))
        .unwrap()
    }

    #[test]
    fn set_assigns_reads_the_sets_of_table_json() {
        let ei = [
            ("e_v_i_v".to_string(), 1.2e6),
            ("e_g_i_g".to_string(), 1.2e7),
        ];
        let meta = metadata(serde_json::json!([
            {"name": "l_g", "kind": "parameter", "param": "l_g", "values": [6.0]},
            {"name": "ei", "kind": "sets", "param": null, "values": ["EI01"], "sets": {
            "EI01": {"e_g_i_g": 1.2e7, "e_v_i_v": 1.2e6, "model": "elastic_elastic"}}}]));
        assert_eq!(set_assigns(&meta, "ei", "EI01"), ei);
        assert!(set_assigns(&meta, "ei", "EI09").is_empty());
        assert!(set_assigns(&meta, "l_g", "EI01").is_empty());
    }
}
