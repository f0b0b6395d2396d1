//! Figs. 5-12 of the paper from the validation launches: pitch angle and rate against time
//! for Cases 1-3 by model, the mode-count, output-grid and tolerance runs, and the difference
//! charts (b) the full-scale charts cannot show.

use tipoff::Sample;
use tipoff_plot::{labels, LineChart, Marker, Series};

use super::cases::CaseRuns;

/// The y label of the pitch-angle charts.
const ANGLE: &str = "pitch angle θ (deg)";
/// The y label of the pitch-rate charts.
const RATE: &str = "pitch rate θ′ (deg/s)";
/// The y label of the difference charts.
const DANGLE: &str = "pitch-angle difference (deg)";

/// A quantity of a sample, as a curve draws it.
type Of = dyn Fn(&Sample) -> f64;

/// Pitch angle, deg (vehicle formulation).
fn theta(s: &Sample) -> f64 {
    s.theta.to_degrees()
}

/// Pitch rate, deg/s (vehicle formulation).
fn rate(s: &Sample) -> f64 {
    s.theta_dot.to_degrees()
}

/// Pitch angle, deg (guideway formulation).
fn theta_guideway(s: &Sample) -> f64 {
    s.theta_guideway.to_degrees()
}

/// Pitch rate, deg/s (guideway formulation).
fn rate_guideway(s: &Sample) -> f64 {
    s.theta_guideway_dot.to_degrees()
}

fn series(label: &str, h: &[Sample], f: &Of) -> Series {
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

/// The time-history figures (Figs. 5-12 with their difference charts), `(file stem, chart)`
/// in the report's order.
pub fn figures(r: &CaseRuns) -> Vec<(String, LineChart)> {
    let h = Histories(r);
    let mut out = h.case1_figures();
    out.extend(h.case2_figures());
    out.extend(h.case3_figures());
    out
}

/// The curves of the validation launches, by case key.
struct Histories<'a>(&'a CaseRuns);

impl Histories<'_> {
    /// The history of case `key`.
    fn h(&self, key: &str) -> &[Sample] {
        self.0.get(key).history.as_slice()
    }

    /// t_F and t_R of case `key`.
    fn markers(&self, key: &str) -> Vec<Marker> {
        let s = &self.0.get(key).summary;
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

    /// The difference `a - b` of the pitch angles of two cases on their common output grid
    /// (deg).
    fn diff(&self, label: &str, a: &str, b: &str) -> Series {
        Series {
            label: label.to_string(),
            points: self
                .h(a)
                .iter()
                .zip(self.h(b))
                .filter(|(x, y)| (x.t - y.t).abs() < 1e-12)
                .map(|(x, y)| (x.t, (x.theta - y.theta).to_degrees()))
                .collect(),
            dashed: false,
            points_only: false,
        }
    }

    /// Case 1 by model: `f` of each.
    fn case1(&self, f: &Of) -> Vec<Series> {
        vec![
            series(
                "E.E., E_{v}I_{v} = E_{g}I_{g} = 1.2×10¹⁵ N m² (paper's 'present')",
                self.h("c1_pseudo"),
                f,
            ),
            series(
                "R.E., rigid vehicle, E_{g}I_{g} = 1.2×10¹⁵ N m²",
                self.h("c1_re"),
                f,
            ),
            dashed(series(
                "R.R., rigid bodies, printed pivot",
                self.h("rr_true"),
                f,
            )),
            dashed(series(
                "R.R., Yao & Zhang (full pivot)",
                self.h("yao_zhang"),
                f,
            )),
        ]
    }

    /// Case 2 by model, `f` in the vehicle formulation and `g` in the guideway one.
    fn case2(&self, f: &Of, g: &Of) -> Vec<Series> {
        vec![
            series(
                "E.E. (E_{v}I_{v} = 1.2×10¹⁵ N m²), vehicle formulation",
                self.h("c2_ee"),
                f,
            ),
            series(
                "R.E. (rigid vehicle), vehicle formulation",
                self.h("c3_re"),
                f,
            ),
            dashed(series(
                "E.E. (E_{v}I_{v} = 1.2×10¹⁵ N m²), guideway formulation (two-shoe phase)",
                self.h("c2_ee"),
                g,
            )),
            dashed(series(
                "R.E. (rigid vehicle), guideway formulation (two-shoe phase)",
                self.h("c3_re"),
                g,
            )),
        ]
    }

    /// Case 3 by model: `f` of each.
    fn case3(&self, f: &Of) -> Vec<Series> {
        vec![
            series("E.E.", self.h("c3_ee"), f),
            series("R.E. (rigid vehicle)", self.h("c3_re"), f),
            dashed(series("R.R. (Yao & Zhang)", self.h("yao_zhang"), f)),
            dashed(series("R.R. (rigid, printed pivot)", self.h("rr_true"), f)),
        ]
    }

    /// Figs. 5, 5b and 6: Case 1.
    fn case1_figures(&self) -> Vec<(String, LineChart)> {
        let m1 = || self.markers("c1_pseudo");
        let case1_diff = vec![
            self.diff("R.E. (rigid vehicle) - E.E.", "c1_re", "c1_pseudo"),
            self.diff("R.R. (rigid, printed pivot) - E.E.", "rr_true", "c1_pseudo"),
            self.diff("R.R. (Yao & Zhang) - E.E.", "yao_zhang", "c1_pseudo"),
        ];
        vec![
            (
                "fig05_case1_theta".into(),
                chart(
                    "Fig. 5: Case 1 (rigid vehicle, rigid guideway), pitch angle",
                    ANGLE,
                    self.case1(&theta),
                    m1(),
                ),
            ),
            (
                "fig05b_case1_theta_difference".into(),
                chart(
                    "Fig. 5b: Case 1, pitch angle minus the pseudo-rigid E.E.",
                    DANGLE,
                    case1_diff,
                    m1(),
                ),
            ),
            (
                "fig06_case1_theta_dot".into(),
                chart("Fig. 6: Case 1, pitch rate", RATE, self.case1(&rate), m1()),
            ),
        ]
    }

    /// Figs. 7 and 8: Case 2, both formulations.
    fn case2_figures(&self) -> Vec<(String, LineChart)> {
        let m3 = || self.markers("c3_ee");
        vec![
            (
                "fig07_case2_theta".into(),
                chart(
                    "Fig. 7: Case 2 (rigid vehicle, elastic guideway), pitch angle",
                    ANGLE,
                    self.case2(&theta, &theta_guideway),
                    m3(),
                ),
            ),
            (
                "fig08_case2_theta_dot".into(),
                chart(
                    "Fig. 8: Case 2, pitch rate",
                    RATE,
                    self.case2(&rate, &rate_guideway),
                    m3(),
                ),
            ),
        ]
    }

    /// Figs. 9-12 with 9b, 10b and 11b: Case 3, its convergence runs and its models.
    fn case3_figures(&self) -> Vec<(String, LineChart)> {
        let m3 = || self.markers("c3_ee");
        let mut out = self.convergence_figures();
        out.extend([
            (
                "fig11_case3_theta".into(),
                chart(
                    "Fig. 11: Case 3, pitch angle by model",
                    ANGLE,
                    self.case3(&theta),
                    m3(),
                ),
            ),
            (
                "fig11b_case3_theta_difference".into(),
                chart(
                    "Fig. 11b: Case 3, pitch angle minus E.E.",
                    DANGLE,
                    vec![
                        self.diff("R.E. (rigid vehicle) - E.E.", "c3_re", "c3_ee"),
                        self.diff("R.R. (Yao & Zhang) - E.E.", "yao_zhang", "c3_ee"),
                        self.diff("R.R. (rigid, printed pivot) - E.E.", "rr_true", "c3_ee"),
                    ],
                    m3(),
                ),
            ),
            (
                "fig12_case3_theta_dot".into(),
                chart(
                    "Fig. 12: Case 3, pitch rate by model",
                    RATE,
                    self.case3(&rate),
                    m3(),
                ),
            ),
        ]);
        out
    }

    /// Figs. 9, 9b, 10 and 10b: Case 3 E.E. with N = 1, 10, 50 modes, on three output grids
    /// and at four integrator tolerances.
    fn convergence_figures(&self) -> Vec<(String, LineChart)> {
        let r = self.0;
        let m3 = || self.markers("c3_ee");
        let modes = vec![
            series("N = 1", self.h("c3_n1"), &theta),
            series("N = 10", self.h("c3_ee"), &theta),
            dashed(series("N = 50", self.h("c3_n50"), &theta)),
        ];
        let modes_diff = vec![
            self.diff("N = 1 minus N = 50", "c3_n1", "c3_n50"),
            self.diff("N = 10 minus N = 50", "c3_ee", "c3_n50"),
        ];
        let grids = r
            .grid_histories
            .iter()
            .filter(|(dt, _)| *dt >= 1e-4)
            .map(|(dt, hist)| {
                series(
                    &format!("output grid Δt = {} s", labels::number(*dt)),
                    hist,
                    &theta,
                )
            })
            .collect();
        let tol = r
            .tolerance_histories
            .iter()
            .map(|(rtol, hist)| series(&format!("rtol = {}", labels::number(*rtol)), hist, &theta))
            .collect();
        vec![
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
                    DANGLE,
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
        ]
    }
}
