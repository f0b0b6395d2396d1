//! `sweep reproduce`: the paper's validation cases and Section 4 studies, its figures, and a
//! report that checks every published number and textual claim (`results/REPRODUCTION.md`).
//!
//! Flow: the validation launches of Sec. 3 (Cases 1-3, modes and tolerance convergence) run
//! in parallel across launches ([`cases`]); the three Section 4 studies run through the same
//! [`tipoff_study::run()`] as `sweep run` (resumable, deterministic tables; `--quick` coarsens their
//! grids) and their tables are read back here; [`section3`] and [`section4`] turn every
//! published number and claim into a check with its numbers (the tests of [`claims`]);
//! [`history`] and [`section4`] build the figures, drawn with `tipoff_plot`; [`report`]
//! writes the Markdown.
//!
//! Layers, each module using only those below it: [`claims`], [`error`] and [`outcome`] (the
//! values passed around) at the bottom; [`cases`]; [`section3`], [`section4`], [`history`],
//! [`report`]; this module on top.
//!
//! A published number outside its tolerance makes [`Outcome::published_ok`] false (the binary
//! exits 1); a failing textual claim is a finding, reported with what we found, not an error,
//! as long as it is a documented one ([`EXPECTED`]): a claim whose verdict changes is a check
//! that broke ([`Outcome::deviations`], exit 1 too).

pub mod cases;
pub mod claims;
mod error;
mod history;
mod outcome;
pub mod report;
mod section3;
mod section4;

use std::path::{Path, PathBuf};

use serde_json::Value as Json;

use claims::{Curves, Grid};
pub use error::ReproduceError;
pub use outcome::{Options, Outcome, StudyRun, EXPECTED};
use section4::{RatioMaps, SetCurves};
use tipoff_plot::{self as plot, labels};
use tipoff_study::{run, Plan, RunOptions};

/// The report's file name in the output directory, beside `figures/`.
pub const REPORT_FILE: &str = "REPRODUCTION.md";

/// The three Section 4 studies, by file stem in `studies/`.
pub const STUDIES: [&str; 3] = ["guideway_length", "shoe_distance", "mass_rigidity"];

/// Coarsen a study for `--quick`: every numeric axis with `steps` gets a quarter of them
/// (at least 4), so the same ranges are covered on a coarser grid.
pub fn coarsen(text: &str) -> Result<String, toml::de::Error> {
    let mut doc: toml::Table = toml::from_str(text)?;
    if let Some(toml::Value::Array(axes)) = doc.get_mut("axis") {
        for axis in axes {
            if let Some(toml::Value::Integer(steps)) = axis.get_mut("steps") {
                *steps = (*steps / 4).max(4);
            }
        }
    }
    Ok(toml::to_string(&doc).expect("a parsed TOML table serializes"))
}

/// Read (and for `--quick` coarsen) a study into its plan: bad input is found before anything
/// runs.
fn load_study(name: &str, opts: &Options) -> Result<Plan, ReproduceError> {
    let path = opts.studies_dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).map_err(|source| ReproduceError::Io {
        path: path.clone(),
        what: "read the study",
        source,
    })?;
    let text = if opts.quick {
        coarsen(&text).map_err(|source| ReproduceError::Coarsen {
            path: path.clone(),
            source,
        })?
    } else {
        text
    };
    Ok(Plan::from_str(&text, &path)?)
}

fn run_study(name: &str, plan: &Plan, opts: &Options) -> Result<StudyRun, ReproduceError> {
    let dir = opts.out_dir.join(name);
    let report = run(
        plan,
        &RunOptions {
            jobs: opts.jobs,
            out_dir: dir.clone(),
            force: opts.force,
            progress: opts.progress,
            verbose: false,
            wait: false,
            quarantine: false,
            stop: Default::default(),
        },
    )?;
    Ok(StudyRun {
        name: name.to_string(),
        dir,
        points: report.totals.points,
        ok: report.totals.ok,
        pulled: Vec::new(),
        out_of_regime: Vec::new(),
    })
}

/// A study's `table.json`, as read back from disk (the tables are the product).
struct Table {
    axes: Vec<(String, Vec<Json>)>,
    rows: Vec<Json>,
    /// `metadata` (what each set assigns, for the legends).
    meta: tipoff_study::results::Metadata,
}

fn read_table(dir: &Path) -> Result<Table, ReproduceError> {
    use tipoff_study::results::{self, ReadError};
    let doc = results::read(dir).map_err(|e| match e {
        ReadError::Io { path, source } => ReproduceError::Io {
            path,
            what: "read the table",
            source,
        },
        ReadError::Json { path, source } => ReproduceError::Table {
            path,
            what: source.to_string(),
        },
        ReadError::Format { path, reason } => ReproduceError::Table { path, what: reason },
    })?;
    let axes = doc
        .metadata
        .axes
        .iter()
        .map(|a| (a.name.clone(), a.values.clone()))
        .collect();
    let table = Table {
        axes,
        rows: doc.rows.into_iter().map(|r| Json::Object(r.0)).collect(),
        meta: doc.metadata,
    };
    // Every row must sit on the grid of the axes (curves and grids are indexed by value: a
    // row that matched nothing would silently become a missing point).
    for (k, r) in table.rows.iter().enumerate() {
        for (name, values) in &table.axes {
            if !values.contains(&r[name]) {
                return Err(ReproduceError::Table {
                    path: dir.join("table.json"),
                    what: format!(
                        "row {k}: {name} = {} is not one of the axis values",
                        r[name]
                    ),
                });
            }
        }
    }
    Ok(table)
}

fn json_f64(v: &Json) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

impl Table {
    /// Points whose shoe force went negative, per set of axis 1 if it is a set axis.
    fn pulled(&self) -> Vec<(String, usize, usize)> {
        let by_set = self.axes.len() == 2 && self.axes[1].1.iter().all(Json::is_string);
        let labels: Vec<String> = if by_set {
            self.axes[1]
                .1
                .iter()
                .map(|v| v.as_str().unwrap_or_default().to_string())
                .collect()
        } else {
            vec!["all".to_string()]
        };
        labels
            .into_iter()
            .map(|l| {
                let rows = self.rows.iter().filter(|r| {
                    r["status"] == "ok" && (!by_set || r[&self.axes[1].0].as_str() == Some(&l))
                });
                let (mut pulled, mut ok) = (0, 0);
                for r in rows {
                    ok += 1;
                    pulled += usize::from(r["contact_pulled"] == Json::Bool(true));
                }
                (l, pulled, ok)
            })
            .collect()
    }

    /// Points out of regime by reason: the error's text up to its first ` = ` or ` |`
    /// (`out of regime: guideway elastic slope`), with the largest `(<r>x the limit)`, in
    /// order of first appearance.
    fn out_of_regime(&self) -> Vec<(String, usize, f64)> {
        let mut out: Vec<(String, usize, f64)> = Vec::new();
        for r in self.rows.iter().filter(|r| r["status"] == "out_of_regime") {
            let text = r["error"].as_str().unwrap_or_default();
            let reason = text
                .trim_start_matches("out of regime: ")
                .split([' '])
                .take_while(|w| !w.starts_with('|') && *w != "=" && *w != "exceeds")
                .collect::<Vec<_>>()
                .join(" ");
            let ratio = text
                .split_once(" (")
                .and_then(|(_, rest)| rest.split_once("x the limit)"))
                .and_then(|(r, _)| r.parse::<f64>().ok())
                .unwrap_or(f64::NAN);
            match out.iter_mut().find(|(n, _, _)| *n == reason) {
                Some(e) => {
                    e.1 += 1;
                    e.2 = e.2.max(ratio);
                }
                None => out.push((reason, 1, ratio)),
            }
        }
        out
    }

    /// Curves of `output` over axis 0 (numeric), one per value of axis 1 (sets).
    fn curves(&self, output: &str) -> Curves {
        self.curves_of(|r| json_f64(&r[output]))
    }

    /// Curves of `value(row)` over axis 0 (numeric), one per value of axis 1 (sets); `NaN`
    /// where no row is.
    fn curves_of(&self, value: impl Fn(&Json) -> f64) -> Curves {
        let (xa, xs) = &self.axes[0];
        let (sa, sets) = &self.axes[1];
        let labels: Vec<String> = sets
            .iter()
            .map(|s| s.as_str().unwrap_or_default().to_string())
            .collect();
        let mut y = vec![vec![f64::NAN; xs.len()]; labels.len()];
        for r in &self.rows {
            let i = xs.iter().position(|x| *x == r[xa]);
            let k = labels.iter().position(|l| r[sa].as_str() == Some(l));
            if let (Some(i), Some(k)) = (i, k) {
                y[k][i] = value(r);
            }
        }
        Curves {
            x: xs.iter().map(json_f64).collect(),
            labels,
            y,
        }
    }

    /// `output` over axis 0 (rows) x axis 1 (columns).
    fn grid(&self, output: &str) -> Grid {
        let (ra, rs) = &self.axes[0];
        let (ca, cs) = &self.axes[1];
        let mut z = vec![vec![f64::NAN; cs.len()]; rs.len()];
        for r in &self.rows {
            let i = rs.iter().position(|x| *x == r[ra]);
            let j = cs.iter().position(|x| *x == r[ca]);
            if let (Some(i), Some(j)) = (i, j) {
                z[i][j] = json_f64(&r[output]);
            }
        }
        Grid {
            rows: rs.iter().map(json_f64).collect(),
            cols: cs.iter().map(json_f64).collect(),
            z,
        }
    }
}

/// Run everything, draw every figure, write the report.
pub fn reproduce(opts: &Options) -> Result<Outcome, ReproduceError> {
    let plans = STUDIES
        .iter()
        .map(|name| load_study(name, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let fig_dir = opts.out_dir.join("figures");
    std::fs::create_dir_all(&fig_dir).map_err(|source| ReproduceError::Io {
        path: fig_dir.clone(),
        what: "create the figures directory",
        source,
    })?;
    let runs = cases::run_all(opts.jobs)?;
    let (studies, tables) = run_studies(&plans, opts)?;
    let (lg, sd) = (set_curves(&tables[0]), set_curves(&tables[1]));
    let mr = ratio_maps(&tables[2]);

    let checks = section3::published(&runs);
    let mut claims = section3::claims(&runs);
    claims.extend(section4::claims(&lg, &sd, &mr));

    let mut figures = Figures {
        dir: fig_dir,
        files: Vec::new(),
        captions: Vec::new(),
    };
    for (stem, chart) in history::figures(&runs) {
        figures.draw(&stem, &chart.title, |p| plot::line_chart(&chart, p))?;
    }
    for (stem, chart) in section4::study_figures(&lg, &sd) {
        figures.draw(&stem, &chart.title, |p| plot::line_chart(&chart, p))?;
    }
    for (stem, map) in section4::contour_figures(&mr) {
        figures.draw(&stem, &map.title, |p| plot::contour_map(&map, p))?;
    }

    let report_path = opts.out_dir.join(REPORT_FILE);
    let text = report::markdown(&report::Input {
        quick: opts.quick,
        checks: &checks,
        claims: &claims,
        studies: &studies,
        figures: &figures.captions,
        cases: &runs,
    });
    std::fs::write(&report_path, text).map_err(|source| ReproduceError::Io {
        path: report_path.clone(),
        what: "write the report",
        source,
    })?;
    Ok(Outcome {
        report: report_path,
        figures: figures.files,
        checks,
        claims,
    })
}

/// Run the [`STUDIES`] (their `plans`, in that order) and read their tables back, each
/// study's pulled and out-of-regime points counted from its table.
fn run_studies(
    plans: &[Plan],
    opts: &Options,
) -> Result<(Vec<StudyRun>, Vec<Table>), ReproduceError> {
    let mut studies = Vec::new();
    for (name, plan) in STUDIES.iter().zip(plans) {
        studies.push(run_study(name, plan, opts)?);
    }
    let tables = studies
        .iter()
        .map(|st| read_table(&st.dir))
        .collect::<Result<Vec<_>, _>>()?;
    for (st, t) in studies.iter_mut().zip(&tables) {
        st.pulled = t.pulled();
        st.out_of_regime = t.out_of_regime();
    }
    Ok((studies, tables))
}

/// What Section 4 reads of a study over a numeric axis by rigidity set: its curves, and each
/// set's legend from what the table's metadata says it assigns.
fn set_curves(t: &Table) -> SetCurves {
    let theta = t.curves("theta_deg");
    let legends = theta
        .labels
        .iter()
        .map(|l| labels::set_legend(l, &crate::figures::set_assigns(&t.meta, &t.axes[1].0, l)))
        .collect();
    SetCurves {
        t_f: t.curves("t_f"),
        t_r: t.curves("t_r"),
        theta,
        rate: t.curves("theta_dot_deg"),
        out_of_regime: t.curves_of(|r| f64::from(u8::from(r["status"] == "out_of_regime"))),
        legends,
    }
}

/// What Section 4 reads of the `mass_rigidity` study: angle and rate over its grid.
fn ratio_maps(t: &Table) -> RatioMaps {
    RatioMaps {
        theta: t.grid("theta_deg"),
        rate: t.grid("theta_dot_deg"),
    }
}

/// The figures drawn so far: their files and the report's `(png path, caption)` of each.
struct Figures {
    /// `<out>/figures`.
    dir: PathBuf,
    /// Every file written (SVG and PNG).
    files: Vec<PathBuf>,
    /// `(figures/<stem>.png, caption)`, in drawing order.
    captions: Vec<(String, String)>,
}

impl Figures {
    /// Draw figure `stem` with `f` (given the path without extension), its title the caption.
    fn draw(
        &mut self,
        stem: &str,
        title: &str,
        f: impl FnOnce(&Path) -> Result<Vec<PathBuf>, plot::PlotError>,
    ) -> Result<(), ReproduceError> {
        let written = f(&self.dir.join(stem)).map_err(|source| ReproduceError::Plot {
            figure: stem.to_string(),
            source,
        })?;
        self.files.extend(written);
        self.captions
            .push((format!("figures/{stem}.png"), labels::markdown(title)));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coarsen_divides_numeric_steps_and_keeps_sets() {
        let text = "[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 80\n\n\
                    [[axis]]\nname = \"ei\"\nsets = [{ label = \"A\", e_v_i_v = 1.0 }]\n";
        let out: toml::Table = toml::from_str(&coarsen(text).unwrap()).unwrap();
        let axes = out["axis"].as_array().unwrap();
        assert_eq!(axes[0]["steps"].as_integer(), Some(20));
        assert_eq!(axes[0]["from"].as_float(), Some(4.0));
        assert!(axes[1].get("steps").is_none());
        assert_eq!(axes[1]["sets"].as_array().unwrap().len(), 1);
        // Small grids keep at least 4 steps.
        let small = coarsen("[[axis]]\nparam = \"d\"\nfrom = 2.0\nto = 3.0\nsteps = 6\n").unwrap();
        let small: toml::Table = toml::from_str(&small).unwrap();
        assert_eq!(small["axis"][0]["steps"].as_integer(), Some(4));
    }
}
