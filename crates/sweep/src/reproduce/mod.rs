//! `sweep reproduce`: the paper's validation cases and Section 4 studies, its figures, and a
//! report that checks every published number and textual claim (`results/REPRODUCTION.md`).
//!
//! Flow: the validation launches of Sec. 3 (Cases 1-3, modes and tolerance convergence) run
//! in parallel across launches ([`cases`]); the three Section 4 studies run through the same
//! [`tipoff_study::run()`] as `sweep run` (resumable, deterministic tables; `--quick` coarsens their
//! grids); the figures are drawn with `tipoff_plot`; [`claims`] turns every published number
//! and claim into a check with its numbers; [`report`] writes the Markdown.
//!
//! A published number outside its tolerance makes [`Outcome::published_ok`] false (the binary
//! exits 1); a failing textual claim is a finding, reported with what we found, not an error.

pub mod cases;
pub mod claims;
mod error;
pub mod report;

use std::path::{Path, PathBuf};

use serde_json::Value as Json;

use cases::CaseRuns;
use claims::{Check, Claim, Curves, Grid, Tolerance, Verdict};
pub use error::ReproduceError;
use tipoff_plot::{self as plot, labels, ContourMap, LineChart, Marker, Series};
use tipoff_study::{run, Plan, RunOptions};

/// How to reproduce.
#[derive(Clone, Debug)]
pub struct Options {
    /// Where the report, figures and study directories go (`results/` for the full run).
    pub out_dir: PathBuf,
    /// Where the study files are (`studies/`).
    pub studies_dir: PathBuf,
    /// Coarse grids (a quarter of the steps of each numeric axis).
    pub quick: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Progress bars for the studies.
    pub progress: bool,
    /// Discard earlier study results in `out_dir` (as `sweep run --force`).
    pub force: bool,
}

/// One Section 4 study of the reproduction.
#[derive(Clone, Debug)]
pub struct StudyRun {
    /// Study name (`guideway_length`, ...).
    pub name: String,
    /// Its results directory.
    pub dir: PathBuf,
    /// Grid points, ok points.
    pub points: usize,
    /// Points that ran ok.
    pub ok: usize,
    /// Points where a shoe force went negative (the rigid contact pulled), per set of the
    /// second axis (or `("all", ..)`): `(label, pulled, ok points)`.
    pub pulled: Vec<(String, usize, usize)>,
    /// Points outside the model's validity regime, by reason (the check, from the record's
    /// error): `(reason, points, largest excess over the limit)`.
    pub out_of_regime: Vec<(String, usize, f64)>,
}

/// What a reproduction found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The report written.
    pub report: PathBuf,
    /// Every figure file written.
    pub figures: Vec<PathBuf>,
    /// Published numbers.
    pub checks: Vec<Check>,
    /// Textual claims.
    pub claims: Vec<Claim>,
}

impl Outcome {
    /// True unless a published number with a tolerance left it.
    pub fn published_ok(&self) -> bool {
        self.checks.iter().all(|c| c.verdict() != Verdict::Fail)
    }
}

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

fn num(v: &Json) -> f64 {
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
                y[k][i] = num(&r[output]);
            }
        }
        Curves {
            x: xs.iter().map(num).collect(),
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
                z[i][j] = num(&r[output]);
            }
        }
        Grid {
            rows: rs.iter().map(num).collect(),
            cols: cs.iter().map(num).collect(),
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
    let mut studies = Vec::new();
    for (name, plan) in STUDIES.iter().zip(&plans) {
        studies.push(run_study(name, plan, opts)?);
    }
    let lg = read_table(&studies[0].dir)?;
    let sd = read_table(&studies[1].dir)?;
    let mr = read_table(&studies[2].dir)?;
    for (st, t) in studies.iter_mut().zip([&lg, &sd, &mr]) {
        st.pulled = t.pulled();
        st.out_of_regime = t.out_of_regime();
    }

    let checks = published(&runs);
    let mut claims = section3(&runs);
    claims.extend(section4(&lg, &sd, &mr));

    let mut figures = Vec::new();
    let mut captions = Vec::new();
    let mut draw = |stem: &str,
                    caption: String,
                    f: &dyn Fn(&Path) -> Result<Vec<PathBuf>, plot::PlotError>| {
        let written = f(&fig_dir.join(stem)).map_err(|source| ReproduceError::Plot {
            figure: stem.to_string(),
            source,
        })?;
        figures.extend(written);
        captions.push((format!("figures/{stem}.png"), labels::markdown(&caption)));
        Ok::<(), ReproduceError>(())
    };
    for fig in history_figures(&runs) {
        draw(&fig.0, fig.1.title.clone(), &|p| {
            plot::line_chart(&fig.1, p)
        })?;
    }
    for fig in study_figures(&lg, &sd) {
        draw(&fig.0, fig.1.title.clone(), &|p| {
            plot::line_chart(&fig.1, p)
        })?;
    }
    for fig in contour_figures(&mr) {
        draw(&fig.0, fig.1.title.clone(), &|p| {
            plot::contour_map(&fig.1, p)
        })?;
    }

    let report_path = opts.out_dir.join("REPRODUCTION.md");
    let text = report::markdown(&report::Input {
        quick: opts.quick,
        checks: &checks,
        claims: &claims,
        studies: &studies,
        figures: &captions,
        cases: &runs,
    });
    std::fs::write(&report_path, text).map_err(|source| ReproduceError::Io {
        path: report_path.clone(),
        what: "write the report",
        source,
    })?;
    Ok(Outcome {
        report: report_path,
        figures,
        checks,
        claims,
    })
}

/// The published numbers of Sec. 3.3 beside ours.
fn published(r: &CaseRuns) -> Vec<Check> {
    use tipoff::reference as p;
    let ee = &r.get("c3_ee").summary;
    let yz = &r.get("yao_zhang").summary;
    let re = &r.get("c3_re").summary;
    let re_ps = &r.get("c2_ee").summary;
    let switch = Tolerance::Absolute(
        1e-4,
        "the printed 4 decimals (half a unit 5e-5 s) plus the 1e-4 s grid the paper reads them on",
    );
    let one = Tolerance::Relative(
        0.01,
        "docs/MODEL.md: reproduced to ~0.5 %; a 0.012 deg angle bias is unexplained",
    );
    let one_rate = Tolerance::Relative(
        0.01,
        "docs/MODEL.md: the published E.E. take-off values are reproduced to ~0.5 %",
    );
    let half = Tolerance::Relative(
        0.005,
        "issue 2 acceptance (truly rigid bodies, full pivot term)",
    );
    let ((re_dt, re_tt), (re_dr, re_tr)) = max_re_ee_difference(r);
    vec![
        Check {
            quantity: "t_F, Case 3 (paper time convention)".into(),
            source: "Sec. 3.3",
            unit: "s",
            published: p::T_F,
            ours: ee.t_f,
            tolerance: Some(switch),
        },
        Check {
            quantity: "t_R, Case 3 (paper time convention)".into(),
            source: "Sec. 3.3",
            unit: "s",
            published: p::T_R,
            ours: ee.t_r,
            tolerance: Some(switch),
        },
        Check {
            quantity: "E.E. pitch angle theta(t_R), Case 3, N = 10".into(),
            source: p::CASE3_EE.source,
            unit: "deg",
            published: p::CASE3_EE.theta_deg,
            ours: ee.theta_deg(),
            tolerance: Some(one),
        },
        Check {
            quantity: "E.E. pitch rate theta'(t_R), Case 3, N = 10".into(),
            source: p::CASE3_EE.source,
            unit: "deg/s",
            published: p::CASE3_EE.theta_dot_deg,
            ours: ee.theta_dot_deg(),
            tolerance: Some(one_rate),
        },
        Check {
            quantity: "R.R. (Yao & Zhang) pitch angle theta(t_R)".into(),
            source: p::CASE3_RR.source,
            unit: "deg",
            published: p::CASE3_RR.theta_deg,
            ours: yz.theta_deg(),
            tolerance: Some(half),
        },
        Check {
            quantity: "R.R. (Yao & Zhang) pitch rate theta'(t_R)".into(),
            source: p::CASE3_RR.source,
            unit: "deg/s",
            published: p::CASE3_RR.theta_dot_deg,
            ours: yz.theta_dot_deg(),
            tolerance: Some(half),
        },
        Check {
            quantity: "R.E. pitch angle theta(t_R) (ours: truly rigid vehicle)".into(),
            source: p::CASE3_RE.source,
            unit: "deg",
            published: p::CASE3_RE.theta_deg,
            ours: re.theta_deg(),
            tolerance: None,
        },
        Check {
            quantity: "R.E. pitch rate theta'(t_R) (ours: truly rigid vehicle)".into(),
            source: p::CASE3_RE.source,
            unit: "deg/s",
            published: p::CASE3_RE.theta_dot_deg,
            ours: re.theta_dot_deg(),
            tolerance: None,
        },
        Check {
            quantity: "R.E. pitch angle theta(t_R) (ours: EI_v = 1.2e15)".into(),
            source: p::CASE3_RE.source,
            unit: "deg",
            published: p::CASE3_RE.theta_deg,
            ours: re_ps.theta_deg(),
            tolerance: None,
        },
        Check {
            quantity: "R.E. pitch rate theta'(t_R) (ours: EI_v = 1.2e15)".into(),
            source: p::CASE3_RE.source,
            unit: "deg/s",
            published: p::CASE3_RE.theta_dot_deg,
            ours: re_ps.theta_dot_deg(),
            tolerance: None,
        },
        Check {
            quantity: format!(
                "largest R.E. - E.E. pitch-angle difference (paper: at t = 0.6350 s; ours: at \
                 t = {re_tt:.4} s)"
            ),
            source: "Sec. 3.3",
            unit: "deg",
            published: p::CASE3_MAX_RE_EE_ANGLE_DIFF_DEG,
            ours: re_dt,
            tolerance: None,
        },
        Check {
            quantity: format!(
                "largest R.E. - E.E. pitch-rate difference (paper: at t = 0.6876 s; ours: at \
                 t = {re_tr:.4} s)"
            ),
            source: "Sec. 3.3",
            unit: "deg/s",
            published: p::CASE3_MAX_RE_EE_RATE_DIFF_DEG_S,
            ours: re_dr,
            tolerance: None,
        },
    ]
}

/// Largest |R.E. - E.E.| pitch angle and rate over the launch (both phases), deg and deg/s,
/// each with the time it occurs.
fn max_re_ee_difference(r: &CaseRuns) -> ((f64, f64), (f64, f64)) {
    use tipoff::Phase;
    let ee = &r.get("c3_ee").history;
    let re = &r.get("c3_re").history;
    let over = |f: fn(&tipoff::Sample) -> f64| {
        let (a, ta, _) = claims::max_diff(ee, re, Phase::TwoShoe, f);
        let (b, tb, _) = claims::max_diff(ee, re, Phase::TipOff, f);
        let (d, t) = if a >= b { (a, ta) } else { (b, tb) };
        (d.to_degrees(), t)
    };
    (over(|s| s.theta), over(|s| s.theta_dot))
}

fn section3(r: &CaseRuns) -> Vec<Claim> {
    let h = |k: &str| r.get(k).history.as_slice();
    let at_t_r = |k: &str| r.get(k).summary.at_t_r;
    vec![
        claims::rr_zero_in_two_shoe(
            h("rr_true"),
            h("c1_pseudo"),
            h("c1_re"),
            &at_t_r("c1_pseudo"),
        ),
        claims::rigid_rate_straight(h("c1_pseudo"), h("yao_zhang")),
        claims::yao_zhang_differs(&at_t_r("c1_pseudo"), &at_t_r("yao_zhang")),
        claims::case2_guideway_agreement(h("c3_re"), h("c2_ee")),
        claims::case2_tipoff_difference(&at_t_r("c3_re"), &at_t_r("c2_ee")),
        claims::ten_modes_suffice(h("c3_n1"), h("c3_ee"), h("c3_n50")),
        claims::time_increment_suffices(
            &r.tolerance,
            tipoff::SolverOptions::default().rtol,
            &r.grid,
            {
                let p = tipoff::Params::case3();
                p.m_v() * p.g * p.theta_e.cos()
            },
        ),
        claims::ee_higher_rate_in_two_shoe(h("c3_ee"), h("c3_re"), h("rr_true")),
        claims::rr_closer_than_re_in_tipoff(h("c3_ee"), h("c3_re"), h("yao_zhang")),
        claims::models_differ_at_takeoff(
            &at_t_r("c3_ee"),
            &at_t_r("c3_re"),
            &at_t_r("yao_zhang"),
            &at_t_r("rr_true"),
        ),
    ]
}

fn section4(lg: &Table, sd: &Table, mr: &Table) -> Vec<Claim> {
    let (lg_t, lg_r) = (lg.curves("theta_deg"), lg.curves("theta_dot_deg"));
    let (sd_t, sd_r) = (sd.curves("theta_deg"), sd.curves("theta_dot_deg"));
    let lg_text = "Both the pitch angle and pitch rate of the vehicle at take-off generally \
                   decrease as the guideway length increases. [Conclusions:] Increasing the \
                   length of the guideway reduces the pitch angle and pitch rate of the \
                   vehicle at take-off.";
    let sd_text = "As the distance between the shoes of the vehicle increases, the magnitudes \
                   of the pitch angle and pitch rate of the vehicle at take-off increases. \
                   [Conclusions:] Reducing the distance between the shoes of the vehicle has a \
                   similar effect.";
    vec![
        claims::two_shoe_period_grows(&lg.curves("t_f")),
        claims::tipoff_duration(
            "Sec. 4.1",
            "Increasing the length of the guideway ... the duration t_R - t_F is reduced.",
            "L_g",
            &lg.curves("t_f"),
            &lg.curves("t_r"),
            false,
        ),
        claims::magnitude_falls(
            "Sec. 4.1, Fig. 13; Conclusions",
            lg_text,
            "the pitch angle",
            &lg_t,
            false,
        ),
        claims::magnitude_falls(
            "Sec. 4.1, Fig. 14; Conclusions",
            lg_text,
            "the pitch rate",
            &lg_r,
            false,
        ),
        claims::always_smaller(
            "Sec. 4.1, Fig. 13",
            "EI02 always yields a smaller pitch angle and pitch rate of the vehicle than EI03.",
            "pitch angle",
            &lg_t,
            "EI02",
            "EI03",
        ),
        claims::always_smaller(
            "Sec. 4.1, Fig. 14",
            "EI02 always yields a smaller pitch angle and pitch rate of the vehicle than EI03.",
            "pitch rate",
            &lg_r,
            "EI02",
            "EI03",
        ),
        claims::ei01_crosses(&lg_t, &lg_r),
        claims::tipoff_duration(
            "Sec. 4.2",
            "The distance between the shoes of the vehicle is a design factor that critically \
             influences t_R - t_F.",
            "d",
            &sd.curves("t_f"),
            &sd.curves("t_r"),
            true,
        ),
        claims::magnitude_falls(
            "Sec. 4.2, Fig. 15; Conclusions",
            sd_text,
            "the pitch angle",
            &sd_t,
            true,
        ),
        claims::magnitude_falls(
            "Sec. 4.2, Fig. 16; Conclusions",
            sd_text,
            "the pitch rate",
            &sd_r,
            true,
        ),
        claims::always_smaller(
            "Sec. 4.2, Fig. 15",
            "Again, EI02 always gives a smaller pitch angle and pitch rate for the vehicle than \
             EI03.",
            "pitch angle",
            &sd_t,
            "EI02",
            "EI03",
        ),
        claims::always_smaller(
            "Sec. 4.2, Fig. 16",
            "Again, EI02 always gives a smaller pitch angle and pitch rate for the vehicle than \
             EI03.",
            "pitch rate",
            &sd_r,
            "EI02",
            "EI03",
        ),
        claims::always_larger(
            "Sec. 4.2, Fig. 15",
            "Combination EI01 yields a larger pitch angle than combination EI02.",
            "pitch angle",
            &sd_t,
            "EI01",
            "EI02",
        ),
        claims::angle_rr_not_mr(&mr.grid("theta_deg")),
        claims::rate_falls_with_both(&mr.grid("theta_dot_deg")),
        claims::rigidity_ratio_reduces_both(&mr.grid("theta_deg"), &mr.grid("theta_dot_deg")),
        claims::mass_ratio_reduces_rate(&mr.grid("theta_dot_deg")),
    ]
}

fn series(label: &str, h: &[tipoff::Sample], f: impl Fn(&tipoff::Sample) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: h.iter().map(|s| (s.t, f(s))).collect(),
        dashed: false,
        points_only: false,
    }
}

fn dashed(mut s: Series) -> Series {
    s.dashed = true;
    s
}

fn markers(r: &CaseRuns, key: &str) -> Vec<Marker> {
    let s = &r.get(key).summary;
    vec![
        Marker {
            x: s.t_f,
            label: "t_{F}".into(),
        },
        Marker {
            x: s.t_r,
            label: "t_{R}".into(),
        },
    ]
}

fn chart(title: &str, y_label: &str, series: Vec<Series>, markers: Vec<Marker>) -> LineChart {
    LineChart {
        title: title.to_string(),
        x_label: "time t (s)".into(),
        y_label: y_label.to_string(),
        series,
        markers,
        log_x: false,
        note: String::new(),
    }
}

const ANGLE: &str = "pitch angle θ (deg)";
const RATE: &str = "pitch rate θ′ (deg/s)";

fn history_figures(r: &CaseRuns) -> Vec<(String, LineChart)> {
    let h = |k: &str| r.get(k).history.as_slice();
    let th = |s: &tipoff::Sample| s.theta.to_degrees();
    let rate = |s: &tipoff::Sample| s.theta_dot.to_degrees();
    let thg = |s: &tipoff::Sample| s.theta_guideway.to_degrees();
    let rateg = |s: &tipoff::Sample| s.theta_guideway_dot.to_degrees();
    let case1 = |f: &dyn Fn(&tipoff::Sample) -> f64| {
        vec![
            series(
                "E.E., E_{v}I_{v} = E_{g}I_{g} = 1.2×10¹⁵ N m² (paper's 'present')",
                h("c1_pseudo"),
                f,
            ),
            series(
                "R.E., rigid vehicle, E_{g}I_{g} = 1.2×10¹⁵ N m²",
                h("c1_re"),
                f,
            ),
            dashed(series("R.R., rigid bodies, printed pivot", h("rr_true"), f)),
            dashed(series("R.R., Yao & Zhang (full pivot)", h("yao_zhang"), f)),
        ]
    };
    let case2 = |f: &dyn Fn(&tipoff::Sample) -> f64, g: &dyn Fn(&tipoff::Sample) -> f64| {
        vec![
            series(
                "E.E. (E_{v}I_{v} = 1.2×10¹⁵ N m²), vehicle formulation",
                h("c2_ee"),
                f,
            ),
            series("R.E. (rigid vehicle), vehicle formulation", h("c3_re"), f),
            dashed(series(
                "E.E. (E_{v}I_{v} = 1.2×10¹⁵ N m²), guideway formulation (two-shoe phase)",
                h("c2_ee"),
                g,
            )),
            dashed(series(
                "R.E. (rigid vehicle), guideway formulation (two-shoe phase)",
                h("c3_re"),
                g,
            )),
        ]
    };
    let case3 = |f: &dyn Fn(&tipoff::Sample) -> f64| {
        vec![
            series("E.E.", h("c3_ee"), f),
            series("R.E. (rigid vehicle)", h("c3_re"), f),
            dashed(series("R.R. (Yao & Zhang)", h("yao_zhang"), f)),
            dashed(series("R.R. (rigid, printed pivot)", h("rr_true"), f)),
        ]
    };
    let modes = vec![
        series("N = 1", h("c3_n1"), th),
        series("N = 10", h("c3_ee"), th),
        dashed(series("N = 50", h("c3_n50"), th)),
    ];
    let tol = r
        .tolerance_histories
        .iter()
        .map(|(rtol, hist)| series(&format!("rtol = {}", labels::number(*rtol)), hist, th))
        .collect();
    let grids = r
        .grid_histories
        .iter()
        .filter(|(dt, _)| *dt >= 1e-4)
        .map(|(dt, hist)| {
            series(
                &format!("output grid Δt = {} s", labels::number(*dt)),
                hist,
                th,
            )
        })
        .collect();
    // Differences against a reference history on the common output grid (deg).
    let diff = |label: &str, a: &str, b: &str| Series {
        label: label.to_string(),
        points: h(a)
            .iter()
            .zip(h(b))
            .filter(|(x, y)| (x.t - y.t).abs() < 1e-12)
            .map(|(x, y)| (x.t, (x.theta - y.theta).to_degrees()))
            .collect(),
        dashed: false,
        points_only: false,
    };
    let case1_diff = vec![
        diff("R.E. (rigid vehicle) - E.E.", "c1_re", "c1_pseudo"),
        diff("R.R. (rigid, printed pivot) - E.E.", "rr_true", "c1_pseudo"),
        diff("R.R. (Yao & Zhang) - E.E.", "yao_zhang", "c1_pseudo"),
    ];
    let modes_diff = vec![
        diff("N = 1 minus N = 50", "c3_n1", "c3_n50"),
        diff("N = 10 minus N = 50", "c3_ee", "c3_n50"),
    ];
    let case3_diff = vec![
        diff("R.E. (rigid vehicle) - E.E.", "c3_re", "c3_ee"),
        diff("R.R. (Yao & Zhang) - E.E.", "yao_zhang", "c3_ee"),
        diff("R.R. (rigid, printed pivot) - E.E.", "rr_true", "c3_ee"),
    ];
    let dangle = "pitch-angle difference (deg)";
    let m1 = || markers(r, "c1_pseudo");
    let m3 = || markers(r, "c3_ee");
    vec![
        (
            "fig05_case1_theta".into(),
            chart(
                "Fig. 5: Case 1 (rigid vehicle, rigid guideway), pitch angle",
                ANGLE,
                case1(&th),
                m1(),
            ),
        ),
        (
            "fig05b_case1_theta_difference".into(),
            chart(
                "Fig. 5b: Case 1, pitch angle minus the pseudo-rigid E.E.",
                dangle,
                case1_diff,
                m1(),
            ),
        ),
        (
            "fig06_case1_theta_dot".into(),
            chart("Fig. 6: Case 1, pitch rate", RATE, case1(&rate), m1()),
        ),
        (
            "fig07_case2_theta".into(),
            chart(
                "Fig. 7: Case 2 (rigid vehicle, elastic guideway), pitch angle",
                ANGLE,
                case2(&th, &thg),
                m3(),
            ),
        ),
        (
            "fig08_case2_theta_dot".into(),
            chart(
                "Fig. 8: Case 2, pitch rate",
                RATE,
                case2(&rate, &rateg),
                m3(),
            ),
        ),
        (
            "fig09_case3_modes".into(),
            chart(
                "Fig. 9: Case 3 (E.E.), pitch angle with N = 1, 10, 50 modes",
                ANGLE,
                modes,
                m3(),
            ),
        ),
        (
            "fig09b_case3_modes_difference".into(),
            chart(
                "Fig. 9b: Case 3, pitch angle minus the N = 50 solution",
                dangle,
                modes_diff,
                m3(),
            ),
        ),
        (
            "fig10_case3_output_grid".into(),
            chart(
                "Fig. 10: Case 3 (E.E.), pitch angle sampled on three output grids",
                ANGLE,
                grids,
                m3(),
            ),
        ),
        (
            "fig10b_case3_tolerance".into(),
            chart(
                "Fig. 10b: Case 3 (E.E.), pitch angle at four integrator tolerances",
                ANGLE,
                tol,
                m3(),
            ),
        ),
        (
            "fig11_case3_theta".into(),
            chart(
                "Fig. 11: Case 3, pitch angle by model",
                ANGLE,
                case3(&th),
                m3(),
            ),
        ),
        (
            "fig11b_case3_theta_difference".into(),
            chart(
                "Fig. 11b: Case 3, pitch angle minus E.E.",
                dangle,
                case3_diff,
                m3(),
            ),
        ),
        (
            "fig12_case3_theta_dot".into(),
            chart(
                "Fig. 12: Case 3, pitch rate by model",
                RATE,
                case3(&rate),
                m3(),
            ),
        ),
    ]
}

/// A chart of `c` (`output` of `t` over its numeric axis), one curve per set, each legend
/// saying what its set assigns; the Table 1 value marked.
fn curve_chart(
    title: &str,
    (x_label, y_label): (&str, &str),
    t: &Table,
    output: &str,
    table1: f64,
) -> LineChart {
    let c = &t.curves(output);
    LineChart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        series: c
            .labels
            .iter()
            .zip(&c.y)
            .map(|(l, y)| Series {
                label: labels::set_legend(
                    l,
                    &crate::figures::set_assigns(&t.meta, &t.axes[1].0, l),
                ),
                points: c.x.iter().copied().zip(y.iter().copied()).collect(),
                dashed: false,
                points_only: false,
            })
            .collect(),
        markers: vec![Marker {
            x: table1,
            label: "Table 1".into(),
        }],
        log_x: false,
        note: String::new(),
    }
}

fn study_figures(lg: &Table, sd: &Table) -> Vec<(String, LineChart)> {
    let at = "take-off pitch angle θ(t_{R}) (deg)";
    let rt = "take-off pitch rate θ′(t_{R}) (deg/s)";
    let p = tipoff::Params::default();
    vec![
        (
            "fig13_guideway_length_theta".into(),
            curve_chart(
                "Fig. 13: take-off pitch angle vs guideway length",
                ("guideway length L_{g} (m)", at),
                lg,
                "theta_deg",
                p.l_g,
            ),
        ),
        (
            "fig14_guideway_length_theta_dot".into(),
            curve_chart(
                "Fig. 14: take-off pitch rate vs guideway length",
                ("guideway length L_{g} (m)", rt),
                lg,
                "theta_dot_deg",
                p.l_g,
            ),
        ),
        (
            "fig15_shoe_distance_theta".into(),
            curve_chart(
                "Fig. 15: take-off pitch angle vs shoe distance",
                ("distance between the shoes d (m)", at),
                sd,
                "theta_deg",
                p.d,
            ),
        ),
        (
            "fig16_shoe_distance_theta_dot".into(),
            curve_chart(
                "Fig. 16: take-off pitch rate vs shoe distance",
                ("distance between the shoes d (m)", rt),
                sd,
                "theta_dot_deg",
                p.d,
            ),
        ),
    ]
}

fn contour_figures(mr: &Table) -> Vec<(String, ContourMap)> {
    let map = |title: &str, z_label: &str, output: &str, levels: Option<Vec<f64>>| {
        let g = mr.grid(output);
        ContourMap {
            title: title.to_string(),
            x_label: "rigidity ratio R_{r} = E_{v}I_{v}/(E_{g}I_{g})".into(),
            y_label: "mass ratio M_{r} = ρ_{v}A_{v}L_{v}/(ρ_{g}A_{g}L_{g})".into(),
            z_label: z_label.to_string(),
            x: g.cols,
            y: g.rows,
            z: g.z,
            log_x: true,
            log_y: true,
            levels,
        }
    };
    // The take-off angle is flat (-2.47 .. -2.25 deg) over half the map: finer levels there.
    let angle_levels = vec![
        -2.45, -2.4, -2.35, -2.3, -2.25, -2.0, -1.75, -1.5, -1.25, -1.0, -0.75, -0.5, -0.25,
    ];
    vec![
        (
            "fig17_mass_rigidity_theta".into(),
            map(
                "Fig. 17: take-off pitch angle over M_{r} × R_{r}",
                "take-off pitch angle θ(t_{R}) (deg)",
                "theta_deg",
                Some(angle_levels),
            ),
        ),
        (
            "fig18_mass_rigidity_theta_dot".into(),
            map(
                "Fig. 18: take-off pitch rate over M_{r} × R_{r}",
                "take-off pitch rate θ′(t_{R}) (deg/s)",
                "theta_dot_deg",
                None,
            ),
        ),
    ]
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
