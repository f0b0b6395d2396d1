//! `sweep plot DIR`: find what a results directory holds and draw every chart it supports.
//!
//! - A study (`table.json`): for two dimensions, each `<output>.csv` matrix (first dimension
//!   down, second across, top-left cell `row_axis\column_axis`, empty cell = missing) becomes a
//!   contour map when both axes are numeric, or a line chart with one curve per set when one
//!   is a set axis; only the matrices `metadata.matrices` lists when it is there (tables
//!   written before that field: every output whose `<output>.csv` exists); for one dimension, each numeric output is a line chart against the axis.
//!   An axis is drawn log when `table.json` describes it as a log range (`(log, ...)` in the
//!   axis column's description) or, for explicit values, when they are positive and evenly
//!   spaced in log but not in linear.
//! - A launch (`history.json`): pitch angle and rate (deg, deg/s) of both formulations and the
//!   shoe forces against time, with t_F and t_R marked; with resting shoes that lifted off,
//!   the contact events (lift-offs, impacts, closures) as points on the shoe forces and a
//!   figure of the gaps g_1, g_2 while the shoes are off (`shoe_gaps`).
//! - Subdirectories holding `history.json`: pitch angle and rate overlaid, one curve each.

use std::path::{Path, PathBuf};

use serde_json::Value as Json;

use tipoff_plot::labels::{label, set_legend, typeset, with_unit};
use tipoff_plot::{contour_map, line_chart, ContourMap, LineChart, Marker, PlotError, Series};

const NOTHING: &str = "expected table.json (a study's results, `sweep run`), history.json (a launch, `sweep launch`), or subdirectories holding history.json";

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
    let table = dir.join("table.json");
    if table.is_file() {
        return study(dir, &table, out);
    }
    let history = dir.join("history.json");
    if history.is_file() {
        let l = Launch::load(&history)?;
        return l.plot(out);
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

pub(super) fn read_json(path: &Path) -> Result<Json, PlotError> {
    let text = std::fs::read_to_string(path).map_err(PlotError::io("read", path))?;
    serde_json::from_str(&text).map_err(|e| PlotError::Format {
        path: path.to_path_buf(),
        reason: format!("not valid JSON: {e}"),
    })
}

/// The label of a quantity or axis with its unit (none for dimensionless ones).
pub(super) fn axis_label(name: &str, unit: &str) -> String {
    with_unit(&label(name), unit)
}

/// A short title: the study and the output's description up to its first parenthesis or
/// semicolon when it is long, typeset.
fn title(study: &str, description: &str) -> String {
    let mut d = description.to_string();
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

/// A column of `table.json`.
pub(super) struct Column {
    pub(super) name: String,
    pub(super) kind: String,
    pub(super) unit: String,
    pub(super) description: String,
}

/// The columns of a study's `table.json` (`doc`, read from `table`), checked to be a sweep
/// table.
pub(super) fn table_columns(doc: &Json, table: &Path) -> Result<Vec<Column>, PlotError> {
    let bad = |reason: String| PlotError::Format {
        path: table.to_path_buf(),
        reason,
    };
    if doc["format"].as_str() != Some("tipoff-sweep-table/1") {
        return Err(bad(format!(
            "not a sweep table (format {}, expected \"tipoff-sweep-table/1\")",
            doc["format"]
        )));
    }
    let text = |v: &Json| v.as_str().unwrap_or_default().to_string();
    Ok(doc["columns"]
        .as_array()
        .ok_or_else(|| bad("no `columns` array".into()))?
        .iter()
        .map(|c| Column {
            name: text(&c["name"]),
            kind: text(&c["kind"]),
            unit: text(&c["unit"]),
            description: text(&c["description"]),
        })
        .collect())
}

/// Whether a study's axis is drawn log: `table.json` describes it as a log range (`(log,
/// ...)` in the axis column's description) or its values are positive and evenly spaced in
/// log10 but not in linear.
pub(super) fn is_log(columns: &[Column], axis: &str, values: &[f64]) -> bool {
    if columns
        .iter()
        .any(|c| c.name == axis && c.kind == "axis" && c.description.contains("(log,"))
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

fn study(dir: &Path, table: &Path, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let doc = read_json(table)?;
    let bad = |reason: String| PlotError::Format {
        path: table.to_path_buf(),
        reason,
    };
    let columns = table_columns(&doc, table)?;
    let rows = doc["rows"]
        .as_array()
        .ok_or_else(|| bad("no `rows` array".into()))?;
    let meta = &doc["metadata"];
    let name = meta["study"].as_str().unwrap_or("study").to_string();
    let grid = meta["grid"].as_str().unwrap_or_default();
    let dims = if grid.is_empty() || grid == "no axes" {
        0
    } else {
        grid.split(" x ").count()
    };
    let column = |n: &str| columns.iter().find(|c| c.name == n);
    let is_log = |axis: &str, values: &[f64]| is_log(&columns, axis, values);
    let outputs: Vec<&Column> = columns.iter().filter(|c| c.kind == "output").collect();
    let mut written = Vec::new();
    match dims {
        2 => {
            // The matrices the run wrote; older tables do not say: every `<output>.csv` there.
            let listed: Option<Vec<&str>> = meta["matrices"]
                .as_array()
                .map(|a| a.iter().filter_map(Json::as_str).collect());
            for o in &outputs {
                if listed.as_ref().is_some_and(|l| !l.contains(&o.name.as_str())) {
                    continue;
                }
                let path = dir.join(format!("{}.csv", o.name));
                if !path.is_file() {
                    continue;
                }
                let m = Matrix::read(&path)?;
                let runit = |a: &str| column(a).map(|c| c.unit.clone()).unwrap_or_default();
                let (rnum, cnum) = (numbers(&m.rows), numbers(&m.cols));
                let z_label = axis_label(&o.name, &o.unit);
                let stem = out.join(&o.name);
                match (rnum, cnum) {
                    (Some(r), Some(c)) => {
                        let map = ContourMap {
                            title: title(&name, &o.description),
                            x_label: axis_label(&m.col_axis, &runit(&m.col_axis)),
                            y_label: axis_label(&m.row_axis, &runit(&m.row_axis)),
                            z_label,
                            log_x: is_log(&m.col_axis, &c),
                            log_y: is_log(&m.row_axis, &r),
                            x: c,
                            y: r,
                            z: m.z,
                            levels: None,
                        };
                        keep(contour_map(&map, &stem), &mut written)?;
                    }
                    (Some(r), None) => {
                        // One curve per column (set), against the row axis.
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
                        let chart = LineChart {
                            title: title(&name, &o.description),
                            x_label: axis_label(&m.row_axis, &runit(&m.row_axis)),
                            y_label: z_label,
                            log_x: is_log(&m.row_axis, &r),
                            series,
                            markers: Vec::new(),
                            note: String::new(),
                        };
                        keep(line_chart(&chart, &stem), &mut written)?;
                    }
                    (None, Some(c)) => {
                        let series = m
                            .rows
                            .iter()
                            .zip(&m.z)
                            .map(|(set, row)| Series {
                                label: set_legend(set, &set_assigns(meta, &m.row_axis, set)),
                                points: c.iter().copied().zip(row.iter().copied()).collect(),
                                dashed: false,
                                points_only: false,
                            })
                            .collect();
                        let chart = LineChart {
                            title: title(&name, &o.description),
                            x_label: axis_label(&m.col_axis, &runit(&m.col_axis)),
                            y_label: z_label,
                            log_x: is_log(&m.col_axis, &c),
                            series,
                            markers: Vec::new(),
                            note: String::new(),
                        };
                        keep(line_chart(&chart, &stem), &mut written)?;
                    }
                    (None, None) => {}
                }
            }
            if written.is_empty() {
                return Err(PlotError::NothingToPlot {
                    dir: dir.to_path_buf(),
                    expected: format!(
                        "a two-dimensional study ({grid}): expected <output>.csv contour matrices with at least one numeric axis and some values (none found)"
                    ),
                });
            }
        }
        1 => {
            // The first numeric axis of the one dimension.
            let axes: Vec<&Column> = columns.iter().filter(|c| c.kind == "axis").collect();
            let num = |v: &Json| v.as_f64().unwrap_or(f64::NAN);
            let axis = axes
                .iter()
                .find(|a| rows.iter().all(|r| r[&a.name].is_number()))
                .ok_or_else(|| PlotError::NothingToPlot {
                    dir: dir.to_path_buf(),
                    expected: "a one-dimensional study over sets: expected a numeric axis to plot against".into(),
                })?;
            let xs: Vec<f64> = rows.iter().map(|r| num(&r[&axis.name])).collect();
            let log_x = is_log(&axis.name, &xs);
            for o in &outputs {
                if !rows.iter().any(|r| r[&o.name].is_number()) {
                    continue; // flags, or every point failed
                }
                let chart = LineChart {
                    title: title(&name, &o.description),
                    x_label: axis_label(&axis.name, &axis.unit),
                    y_label: axis_label(&o.name, &o.unit),
                    series: vec![Series {
                        label: label(&o.name),
                        points: xs
                            .iter()
                            .zip(rows)
                            .map(|(&x, r)| (x, num(&r[&o.name])))
                            .collect(),
                        dashed: false,
                        points_only: false,
                    }],
                    markers: Vec::new(),
                    log_x,
                    note: String::new(),
                };
                keep(line_chart(&chart, &out.join(&o.name)), &mut written)?;
            }
            if written.is_empty() {
                return Err(PlotError::NothingToPlot {
                    dir: dir.to_path_buf(),
                    expected: "a one-dimensional study: expected numeric outputs in table.json (none found)".into(),
                });
            }
        }
        n => {
            return Err(PlotError::NothingToPlot {
                dir: dir.to_path_buf(),
                expected: format!(
                    "a study with {n} dimensions ({grid}): figures are drawn for one dimension (a curve per output) or two (from the <output>.csv matrices)"
                ),
            })
        }
    }
    Ok(written)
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
}

/// A launch's history, as `sweep launch` writes it: `tipoff-launch/2` names each column with
/// its unit (`t_s`, `theta_deg`, `lambda_1_n`, ...; angles in deg); `tipoff-launch/1` files
/// (bare field names, SI units, angles in rad) are still read, converted.
struct Launch {
    /// The parameter file's stem (`case3`), or the directory's name.
    name: String,
    /// The model in a few words, from `params` (`E.E., N_{v} = N_{g} = 10`); empty when the
    /// file has none.
    model: String,
    t: Vec<f64>,
    cols: serde_json::Map<String, Json>,
    t_f: f64,
    t_r: f64,
    /// Contact events of resting shoes: time, shoe (`rear`/`front`), kind
    /// (`lift_off`/`impact`/`closure`); empty for captive shoes and older files.
    events: Vec<(f64, String, String)>,
}

impl Launch {
    fn load(path: &Path) -> Result<Launch, PlotError> {
        let doc = read_json(path)?;
        let bad = |reason: &str| PlotError::Format {
            path: path.to_path_buf(),
            reason: reason.to_string(),
        };
        let cols = doc["history"]
            .as_object()
            .cloned()
            .ok_or_else(|| bad("no `history` object (not a `sweep launch` history)"))?;
        let series = |k: &str| -> Option<Vec<f64>> {
            cols.get(k)?
                .as_array()
                .map(|a| a.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
        };
        let t = series("t_s")
            .or_else(|| series("t"))
            .ok_or_else(|| bad("no `history.t_s` array"))?;
        if t.is_empty() {
            return Err(bad("the history has no samples"));
        }
        // t_F: where the phase switches to tip_off (the last two-shoe sample is at t_F);
        // t_R: the last sample. The summary has both; it wins when present.
        let phase_switch = cols.get("phase").and_then(|p| p.as_array()).and_then(|p| {
            let i = p.iter().position(|s| s.as_str() == Some("tip_off"))?;
            Some(t[i.saturating_sub(1)])
        });
        let t_f = doc["summary"]["t_f"]
            .as_f64()
            .or(phase_switch)
            .unwrap_or(f64::NAN);
        let t_r = doc["summary"]["t_r"]
            .as_f64()
            .unwrap_or(*t.last().expect("non-empty"));
        let name = doc["metadata"]["params_file"]
            .as_str()
            .map(|f| f.strip_suffix(".toml").unwrap_or(f).to_string())
            .or_else(|| {
                path.parent()
                    .and_then(|d| d.file_name())
                    .map(|s| s.to_string_lossy().into_owned())
            })
            .unwrap_or_else(|| "launch".into());
        // `events` (tipoff-launch/3), else the summary's contact log.
        let list = doc["events"]
            .as_array()
            .filter(|a| !a.is_empty())
            .or_else(|| doc["summary"]["contact"]["events"].as_array());
        let events = list
            .into_iter()
            .flatten()
            .filter_map(|e| {
                let t = e["t_s"].as_f64().or_else(|| e["t"].as_f64())?;
                let text = |k: &str| e[k].as_str().unwrap_or("").to_string();
                Some((t, text("shoe"), text("kind")))
            })
            .collect();
        Ok(Launch {
            name,
            model: model_tag(&doc["params"]),
            t,
            cols,
            t_f,
            t_r,
            events,
        })
    }

    /// A history column (NaN for null) in its unit: `k` (a name with its unit, e.g.
    /// `theta_deg`) or, in a `tipoff-launch/1` file, `old` (e.g. `theta`, in rad) times
    /// `old_scale`; all NaN when absent.
    fn column(&self, k: &str, old: &str, old_scale: f64) -> Vec<f64> {
        let found = |name: &str, scale: f64| {
            self.cols
                .get(name)
                .and_then(|v| v.as_array())
                .map(|a| -> Vec<f64> {
                    a.iter()
                        .map(|v| v.as_f64().map_or(f64::NAN, |x| x * scale))
                        .collect()
                })
        };
        found(k, 1.0)
            .or_else(|| found(old, old_scale))
            .unwrap_or_else(|| vec![f64::NAN; self.t.len()])
    }

    fn points(&self, k: &str, old: &str, old_scale: f64) -> Vec<(f64, f64)> {
        self.t
            .iter()
            .copied()
            .zip(self.column(k, old, old_scale))
            .collect()
    }

    fn markers(&self, suffix: &str) -> Vec<Marker> {
        vec![
            Marker {
                x: self.t_f,
                label: format!("t_{{F}} = {:.4} s{suffix}", self.t_f),
            },
            Marker {
                x: self.t_r,
                label: format!("t_{{R}} = {:.4} s{suffix}", self.t_r),
            },
        ]
    }

    /// The contact events as point series at height `y(t)`: one series per kind that
    /// happened (lift-offs, impacts, closures), both shoes together.
    fn event_series(&self, y: impl Fn(f64) -> f64) -> Vec<Series> {
        [
            ("lift_off", "lift-offs"),
            ("impact", "impacts"),
            ("closure", "closures (the shoe stays on)"),
        ]
        .into_iter()
        .filter_map(|(kind, label)| {
            let points: Vec<(f64, f64)> = self
                .events
                .iter()
                .filter(|e| e.2 == kind)
                .map(|e| (e.0, y(e.0)))
                .collect();
            let shoes = |shoe: &str| self.events.iter().any(|e| e.2 == kind && e.1 == shoe);
            let which = match (shoes("rear"), shoes("front")) {
                (true, true) => "rear and front shoe",
                (true, false) => "rear shoe",
                _ => "front shoe",
            };
            (!points.is_empty()).then(|| Series {
                label: format!("{label}, {which} ({})", points.len()),
                points,
                dashed: false,
                points_only: true,
            })
        })
        .collect()
    }

    /// `points` (one per sample) with a NaN point before every sample where the shoe's
    /// `on` flag turns true (a closure or impact: the force jumps), splitting the line there.
    fn broken_at_closures(&self, points: &[(f64, f64)], on: &str) -> Vec<(f64, f64)> {
        let Some(flags) = self.cols.get(on).and_then(|v| v.as_array()) else {
            return points.to_vec();
        };
        let mut out = Vec::with_capacity(points.len() + 8);
        for (i, &p) in points.iter().enumerate() {
            let now = flags.get(i).and_then(Json::as_bool).unwrap_or(true);
            let before = i > 0 && flags.get(i - 1).and_then(Json::as_bool).unwrap_or(true);
            if i > 0 && now && !before {
                out.push((p.0, f64::NAN));
            }
            out.push(p);
        }
        out
    }

    /// A shoe's gap while it is off (`g_k` where `<shoe>_on` is false), in mm; NaN where it
    /// bears.
    fn gap_points(&self, gap: &str, on: &str) -> Vec<(f64, f64)> {
        let flags = |k: &str| -> Option<Vec<bool>> {
            let a = self.cols.get(k)?.as_array()?;
            Some(a.iter().map(|v| v.as_bool().unwrap_or(true)).collect())
        };
        let mut on = flags(on).unwrap_or_else(|| vec![true; self.t.len()]);
        if gap == "g_2_m" {
            // The front shoe has left the guideway in tip-off: no gap there.
            if let Some(phase) = self.cols.get("phase").and_then(|p| p.as_array()) {
                for (o, p) in on.iter_mut().zip(phase) {
                    *o |= p.as_str() == Some("tip_off");
                }
            }
        }
        self.points(gap, gap, 1.0)
            .into_iter()
            .zip(on)
            .map(|((t, g), on)| (t, if on { f64::NAN } else { g * 1e3 }))
            .collect()
    }

    /// `<what> of launch <name> (<model>)`.
    fn title(&self, what: &str) -> String {
        let name = typeset(&self.name);
        if self.model.is_empty() {
            format!("{what} of launch {name}")
        } else {
            format!("{what} of launch {name} ({})", self.model)
        }
    }

    fn plot(&self, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let deg = 180.0 / std::f64::consts::PI;
        let with_finite = |s: Series| s.points.iter().any(|p| p.1.is_finite()).then_some(s);
        let mut written = Vec::new();
        for (file, what, y_label, suffix, main, main_label, gw, gw_label) in [
            (
                "pitch_angle",
                "Pitch angle θ",
                "pitch angle θ (deg)",
                "_deg",
                "theta",
                "θ, vehicle formulation (Eq. 2.27)",
                "theta_guideway",
                "θ, guideway formulation (chord between the shoes)",
            ),
            (
                "pitch_rate",
                "Pitch rate θ′",
                "pitch rate θ′ (deg/s)",
                "_deg_s",
                "theta_dot",
                "θ′, Eq. 2.28",
                "theta_guideway_dot",
                "θ′, guideway formulation (chord between the shoes)",
            ),
        ] {
            let series = [
                Series {
                    label: main_label.into(),
                    points: self.points(&format!("{main}{suffix}"), main, deg),
                    dashed: false,
                    points_only: false,
                },
                Series {
                    label: gw_label.into(),
                    points: self.points(&format!("{gw}{suffix}"), gw, deg),
                    dashed: true,
                    points_only: false,
                },
            ]
            .into_iter()
            .filter_map(with_finite)
            .collect();
            let chart = LineChart {
                title: self.title(what),
                x_label: "time t (s)".into(),
                y_label: y_label.into(),
                series,
                markers: self.markers(""),
                log_x: false,
                note: String::new(),
            };
            written.extend(line_chart(&chart, &out.join(file))?);
        }
        let mut forces = LineChart {
            title: self.title("Shoe forces λ_{1}, λ_{2}"),
            x_label: "time t (s)".into(),
            y_label: "shoe force (N)".into(),
            series: vec![
                Series {
                    label: "λ_{1}, rear shoe".into(),
                    points: self.points("lambda_1_n", "lambda_1", 1.0),
                    dashed: false,
                    points_only: false,
                },
                Series {
                    label: "λ_{2}, front shoe (0 after t_{F})".into(),
                    points: self.points("lambda_2_n", "lambda_2", 1.0),
                    dashed: false,
                    points_only: false,
                },
            ],
            markers: self.markers(""),
            log_x: false,
            note: if self.model.starts_with("E.") {
                RINGING.into()
            } else {
                String::new()
            },
        };
        if !self.events.is_empty() {
            // A closure makes the force jump from 0: break the curve there rather than draw
            // the jump (the bitmap backend's wide-line joins spike at such reversals).
            for (s, on) in forces.series.iter_mut().zip(["rear_on", "front_on"]) {
                s.points = self.broken_at_closures(&s.points, on);
            }
            // The events where they happen: every one at zero force (a lift-off is where the
            // force reaches zero; an impact's impulse is no force on this scale).
            forces.series.extend(self.event_series(|_| 0.0));
            forces.note = RESTING.into();
        }
        written.extend(line_chart(&forces, &out.join("shoe_forces"))?);
        if !self.events.is_empty() {
            let mut series: Vec<Series> = [
                ("g_1_m", "rear_on", "g_{1}, rear shoe"),
                ("g_2_m", "front_on", "g_{2}, front shoe"),
            ]
            .into_iter()
            .map(|(gap, on, label)| Series {
                label: label.into(),
                points: self.gap_points(gap, on),
                dashed: false,
                points_only: false,
            })
            .filter(|s| s.points.iter().any(|p| p.1.is_finite()))
            .collect();
            series.extend(self.event_series(|_| 0.0));
            let chart = LineChart {
                title: self.title("Shoe gaps g_{1}, g_{2} while off"),
                x_label: "time t (s)".into(),
                y_label: "gap between shoe and guideway (mm)".into(),
                series,
                markers: self.markers(""),
                log_x: false,
                note: "resting shoes: the gap while a shoe is off the guideway; none drawn while it bears".into(),
            };
            written.extend(line_chart(&chart, &out.join("shoe_gaps"))?);
        }
        Ok(written)
    }
}

/// Why λ_1 oscillates after t_F with an elastic vehicle (measured on Case 3,
/// `results/README.md`, Figures): physics, not sampling.
const RINGING: &str = "after t_{F} λ_{1} rings: the front shoe's release excites the elastic vehicle's bending modes (decaying, 3 % damping)";

/// The note of the shoe forces of a launch whose resting shoes lifted off.
const RESTING: &str =
    "resting shoes: the force is 0 while a shoe is off; the points mark the contact events";

/// The model of a launch in a few words, from its `params`: `E.E.`, `R.E.`, ... (vehicle,
/// guideway; rigid = no modes or a rigidity of 10¹⁴ N m² or more) and the mode counts of the
/// elastic bodies.
fn model_tag(p: &Json) -> String {
    let (Some(ev), Some(eg)) = (p["e_v_i_v"].as_f64(), p["e_g_i_g"].as_f64()) else {
        return String::new();
    };
    let rigid_v = p["rigid_vehicle"].as_bool().unwrap_or(false) || ev >= 1e14;
    let rigid_g = p["rigid_guideway"].as_bool().unwrap_or(false) || eg >= 1e14;
    let letter = |rigid: bool| if rigid { "R" } else { "E" };
    let mut tag = format!("{}.{}.", letter(rigid_v), letter(rigid_g));
    let (nv, ng) = (p["n_v"].as_u64(), p["n_g"].as_u64());
    match (rigid_v, rigid_g, nv, ng) {
        (false, false, Some(a), Some(b)) if a == b => tag += &format!(", N_{{v}} = N_{{g}} = {a}"),
        (false, false, Some(a), Some(b)) => tag += &format!(", N_{{v}} = {a}, N_{{g}} = {b}"),
        (false, true, Some(a), _) => tag += &format!(", N_{{v}} = {a}"),
        (true, false, _, Some(b)) => tag += &format!(", N_{{g}} = {b}"),
        _ => {}
    }
    tag
}

/// Pitch angle and rate of several launches on one chart each.
fn overlay(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let launches: Vec<(String, Launch)> = dirs
        .iter()
        .map(|d| {
            let name = d
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            Launch::load(&d.join("history.json")).map(|l| (name, l))
        })
        .collect::<Result<_, _>>()?;
    let deg = 180.0 / std::f64::consts::PI;
    let names: Vec<&str> = launches.iter().map(|(n, _)| n.as_str()).collect();
    let first = &launches[0];
    let suffix = if launches.len() > 1 {
        format!(" ({})", typeset(&first.0))
    } else {
        String::new()
    };
    let mut written = Vec::new();
    for (file, what, unit, key, old) in [
        ("pitch_angle", "pitch angle θ", "deg", "theta_deg", "theta"),
        (
            "pitch_rate",
            "pitch rate θ′",
            "deg/s",
            "theta_dot_deg_s",
            "theta_dot",
        ),
    ] {
        let chart = LineChart {
            title: format!("{what}: {}", typeset(&names.join(", "))),
            x_label: "time t (s)".into(),
            y_label: format!("{what} ({unit})"),
            series: launches
                .iter()
                .map(|(n, l)| Series {
                    label: typeset(n),
                    points: l.points(key, old, deg),
                    dashed: false,
                    points_only: false,
                })
                .collect(),
            markers: first.1.markers(&suffix),
            log_x: false,
            note: String::new(),
        };
        written.extend(line_chart(&chart, &out.join(file))?);
    }
    Ok(written)
}

/// What set `set` of the set axis `axis` assigns, from a `table.json`'s `metadata.axes[].sets`
/// (numbers only; the rigidities first, vehicle before guideway, then by name): the input of
/// [`set_legend`]. Empty when the metadata does not say.
pub fn set_assigns(meta: &serde_json::Value, axis: &str, set: &str) -> Vec<(String, f64)> {
    let Some(sets) = meta["axes"]
        .as_array()
        .and_then(|a| a.iter().find(|x| x["name"].as_str() == Some(axis)))
        .and_then(|a| a["sets"][set].as_object())
    else {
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

    fn launch(history: Json) -> Launch {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("history.json");
        let doc = serde_json::json!({"summary": {"t_f": 0.1, "t_r": 0.2}, "history": history});
        std::fs::write(&p, doc.to_string()).unwrap();
        Launch::load(&p).unwrap()
    }

    #[test]
    fn histories_with_units_and_old_ones_in_rad_read_alike() {
        let new = launch(serde_json::json!({
            "t_s": [0.0, 0.1, 0.2],
            "theta_deg": [0.0, 90.0, null],
            "lambda_1_n": [1.0, 2.0, 3.0],
        }));
        let old = launch(serde_json::json!({
            "t": [0.0, 0.1, 0.2],
            "theta": [0.0, std::f64::consts::FRAC_PI_2, null],
            "lambda_1": [1.0, 2.0, 3.0],
        }));
        let deg = 180.0 / std::f64::consts::PI;
        for l in [&new, &old] {
            assert_eq!(l.t, [0.0, 0.1, 0.2]);
            let th = l.column("theta_deg", "theta", deg);
            assert!(th[0] == 0.0 && (th[1] - 90.0).abs() < 1e-12 && th[2].is_nan());
            assert_eq!(l.column("lambda_1_n", "lambda_1", 1.0), [1.0, 2.0, 3.0]);
            assert!(l.column("theta_dot_deg_s", "theta_dot", deg)[0].is_nan());
        }
    }

    #[test]
    fn set_assigns_reads_the_sets_of_table_json() {
        let ei = [
            ("e_v_i_v".to_string(), 1.2e6),
            ("e_g_i_g".to_string(), 1.2e7),
        ];
        let meta = serde_json::json!({"axes": [{"name": "l_g"}, {"name": "ei", "sets": {
            "EI01": {"e_g_i_g": 1.2e7, "e_v_i_v": 1.2e6, "model": "elastic_elastic"}}}]});
        assert_eq!(set_assigns(&meta, "ei", "EI01"), ei);
        assert!(set_assigns(&meta, "ei", "EI09").is_empty());
        assert!(set_assigns(&meta, "l_g", "EI01").is_empty());
    }
}
