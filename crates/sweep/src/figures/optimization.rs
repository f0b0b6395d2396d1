//! The figures of an optimization's directory (`optimum.json`, `evaluations.csv`, as
//! `sweep run` of a `design = "optimize"` study writes them):
//!
//! - `convergence`: the best feasible objective after each evaluation (a line), and every
//!   evaluation's objective, feasible and infeasible apart (markers);
//! - for two or more variables, `designs_<a>_<b>` for each pair: the designs evaluated in the
//!   plane of the two variables, feasible and infeasible apart, the optimum marked.

use std::path::{Path, PathBuf};

use serde_json::Value as Json;
use tipoff_plot::format::four_digits;
use tipoff_plot::labels::typeset;
use tipoff_plot::{line_chart, LineChart, PlotError, Series};

use super::study::axis_label;

/// The designs an optimization evaluated, read back from its files.
struct Evaluations {
    /// The study's name.
    study: String,
    /// The search method.
    method: String,
    /// The variables' names, in order.
    variables: Vec<String>,
    /// The objective's name (a variable, an output, or a design quantity).
    objective: String,
    /// Each evaluation: its variables' values, whether feasible, its objective (NaN: none).
    rows: Vec<(Vec<f64>, bool, f64)>,
    /// The optimum's evaluation index, if one was found.
    best: Option<usize>,
    /// Whether the objective is maximised.
    maximise: bool,
}

/// Whether `dir` holds an optimization's results.
pub(super) fn is_optimization(dir: &Path) -> bool {
    dir.join("optimum.json").is_file() && dir.join("evaluations.csv").is_file()
}

/// Every figure of the optimization in `dir`, into `out`.
pub(super) fn plot_optimization(dir: &Path, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let e = Evaluations::read(dir)?;
    let mut written = line_chart(&e.convergence(), &out.join("convergence"))?;
    for a in 0..e.variables.len() {
        for b in a + 1..e.variables.len() {
            let stem = out.join(format!("designs_{}_{}", e.variables[a], e.variables[b]));
            written.extend(line_chart(&e.designs(a, b), &stem)?);
        }
    }
    Ok(written)
}

impl Evaluations {
    /// `dir/optimum.json` and `dir/evaluations.csv`.
    fn read(dir: &Path) -> Result<Evaluations, PlotError> {
        let path = dir.join("optimum.json");
        let bad = |path: &Path, reason: String| PlotError::Format {
            path: path.to_path_buf(),
            reason,
        };
        let text = std::fs::read_to_string(&path).map_err(PlotError::io("read", &path))?;
        let opt: Json =
            serde_json::from_str(&text).map_err(|e| bad(&path, format!("not valid JSON: {e}")))?;
        let path = dir.join("evaluations.csv");
        let mut r = csv::Reader::from_path(&path).map_err(|e| bad(&path, e.to_string()))?;
        let header: Vec<String> = r
            .headers()
            .map_err(|e| bad(&path, e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let status = header
            .iter()
            .position(|h| h == "status")
            .filter(|&i| i >= 2 && header[0] == "evaluation")
            .ok_or_else(|| {
                bad(
                    &path,
                    "expected the columns evaluation, the variables, status, objective, ...".into(),
                )
            })?;
        let variables = header[1..status].to_vec();
        let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| bad(&path, e.to_string()))?;
            let values = (1..status).map(|i| num(&rec[i])).collect();
            let objective = rec.get(status + 1).map_or(f64::NAN, num);
            rows.push((values, &rec[status] == "feasible", objective));
        }
        Ok(Evaluations {
            study: opt["study"].as_str().unwrap_or_default().to_string(),
            method: opt["method"].as_str().unwrap_or_default().to_string(),
            objective: opt["objective"]["name"]
                .as_str()
                .unwrap_or("objective")
                .to_string(),
            best: opt["evaluation"].as_u64().map(|b| b as usize),
            maximise: opt["objective"]["sense"] == "maximize",
            variables,
            rows,
        })
    }

    /// The label of quantity `name` with its unit.
    fn label(name: &str) -> String {
        let unit = tipoff_study::quantity_unit(name)
            .or_else(|| tipoff_study::outputs::find(name).map(|o| o.unit))
            .unwrap_or("");
        axis_label(name, unit)
    }

    /// The best feasible objective after each evaluation, and every evaluation's.
    fn convergence(&self) -> LineChart {
        let mut best = f64::NAN;
        let mut best_line = Vec::new();
        let (mut feasible, mut infeasible) = (Vec::new(), Vec::new());
        for (i, (_, ok, f)) in self.rows.iter().enumerate() {
            let x = (i + 1) as f64;
            if *ok && f.is_finite() && (best.is_nan() || self.better(*f, best)) {
                best = *f;
            }
            best_line.push((x, best));
            match ok {
                true => feasible.push((x, *f)),
                false => infeasible.push((x, *f)),
            }
        }
        // Blue line, red squares, green triangles: the infeasible in red.
        let series = vec![
            Series {
                label: "best feasible so far".into(),
                points: best_line,
                dashed: false,
                points_only: false,
            },
            Series {
                label: "infeasible design".into(),
                points: infeasible,
                dashed: false,
                points_only: true,
            },
            Series {
                label: "feasible design".into(),
                points: feasible,
                dashed: false,
                points_only: true,
            },
        ];
        LineChart {
            title: format!("{}: convergence ({})", typeset(&self.study), self.method),
            x_label: "designs evaluated (-)".into(),
            y_label: Self::label(&self.objective),
            series,
            markers: Vec::new(),
            log_x: false,
            note: self.best_note(),
        }
    }

    /// Whether objective `a` beats `b` (the study's sense).
    fn better(&self, a: f64, b: f64) -> bool {
        match self.maximise {
            true => a > b,
            false => a < b,
        }
    }

    /// `optimum (evaluation 34): l_g = 9.301, rho_g_a_g = 50.00; m_g = 465.1` (the evaluation
    /// numbered as in `evaluations.csv` and `optimum.json`, from 0), or that none was found.
    fn best_note(&self) -> String {
        match self.best.and_then(|b| self.rows.get(b).map(|r| (b, r))) {
            None => "no feasible design".into(),
            Some((b, (values, _, f))) => {
                let design: Vec<String> = self
                    .variables
                    .iter()
                    .zip(values)
                    .map(|(n, v)| format!("{n} = {}", four_digits(*v)))
                    .collect();
                format!(
                    "optimum (evaluation {}): {}; {} = {}",
                    b,
                    design.join(", "),
                    self.objective,
                    four_digits(*f)
                )
            }
        }
    }

    /// The designs in the plane of variables `a` and `b`.
    fn designs(&self, a: usize, b: usize) -> LineChart {
        let at = |r: &(Vec<f64>, bool, f64)| (r.0[a], r.0[b]);
        let pick = |ok: bool| {
            self.rows
                .iter()
                .filter(|r| r.1 == ok)
                .map(at)
                .collect::<Vec<_>>()
        };
        // Blue circles, red squares, green triangles: the infeasible in red, the optimum
        // drawn last, over its feasible marker.
        let mut series = vec![
            Series {
                label: "feasible design".into(),
                points: pick(true),
                dashed: false,
                points_only: true,
            },
            Series {
                label: "infeasible design".into(),
                points: pick(false),
                dashed: false,
                points_only: true,
            },
        ];
        if let Some(r) = self.best.and_then(|i| self.rows.get(i)) {
            series.push(Series {
                label: "optimum".into(),
                points: vec![at(r)],
                dashed: false,
                points_only: true,
            });
        }
        LineChart {
            title: format!(
                "{}: designs evaluated ({})",
                typeset(&self.study),
                self.method
            ),
            x_label: Self::label(&self.variables[a]),
            y_label: Self::label(&self.variables[b]),
            series,
            markers: Vec::new(),
            log_x: false,
            note: self.best_note(),
        }
    }
}
