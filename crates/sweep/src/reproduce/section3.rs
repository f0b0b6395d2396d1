//! Section 3 of the paper from the validation launches: its published numbers (Sec. 3.3)
//! beside ours, each with its tolerance, and its textual claims.

use tipoff::reference as p;
use tipoff::{Sample, Summary};

use super::cases::CaseRuns;
use super::claims::{self, Check, Claim, Tolerance};

/// Switch times: the printed 4 decimals on the paper's output grid.
const SWITCH: Tolerance = Tolerance::Absolute(
    1e-4,
    "the printed 4 decimals (half a unit 5e-5 s) plus the 1e-4 s grid the paper reads them on",
);

/// The Case 3 E.E. take-off angle.
const ONE: Tolerance = Tolerance::Relative(
    0.01,
    "docs/MODEL.md: reproduced to ~0.5 %; a 0.012 deg angle bias is unexplained",
);

/// The Case 3 E.E. take-off rate.
const ONE_RATE: Tolerance = Tolerance::Relative(
    0.01,
    "docs/MODEL.md: the published E.E. take-off values are reproduced to ~0.5 %",
);

/// Yao & Zhang's R.R. take-off values.
const HALF: Tolerance = Tolerance::Relative(
    0.005,
    "issue 2 acceptance (truly rigid bodies, full pivot term)",
);

/// The published numbers of Sec. 3.3 beside ours, in the report's order.
pub fn published(r: &CaseRuns) -> Vec<Check> {
    let ee = &r.get("c3_ee").summary;
    let mut checks = switch_times(ee);
    checks.extend(case3_ee(ee));
    checks.extend(yao_zhang(&r.get("yao_zhang").summary));
    checks.extend(rigid_elastic(
        &r.get("c3_re").summary,
        &r.get("c2_ee").summary,
    ));
    checks.extend(largest_differences(r));
    checks
}

/// t_F and t_R of Case 3 (paper time convention).
fn switch_times(ee: &Summary) -> Vec<Check> {
    vec![
        Check {
            quantity: "t_F, Case 3 (paper time convention)".into(),
            source: "Sec. 3.3",
            unit: "s",
            published: p::T_F,
            ours: ee.t_f,
            tolerance: Some(SWITCH),
        },
        Check {
            quantity: "t_R, Case 3 (paper time convention)".into(),
            source: "Sec. 3.3",
            unit: "s",
            published: p::T_R,
            ours: ee.t_r,
            tolerance: Some(SWITCH),
        },
    ]
}

/// The E.E. take-off angle and rate of Case 3 (N = 10).
fn case3_ee(ee: &Summary) -> Vec<Check> {
    vec![
        Check {
            quantity: "E.E. pitch angle theta(t_R), Case 3, N = 10".into(),
            source: p::CASE3_EE.source,
            unit: "deg",
            published: p::CASE3_EE.theta_deg,
            ours: ee.theta_deg(),
            tolerance: Some(ONE),
        },
        Check {
            quantity: "E.E. pitch rate theta'(t_R), Case 3, N = 10".into(),
            source: p::CASE3_EE.source,
            unit: "deg/s",
            published: p::CASE3_EE.theta_dot_deg,
            ours: ee.theta_dot_deg(),
            tolerance: Some(ONE_RATE),
        },
    ]
}

/// Yao & Zhang's R.R. take-off angle and rate.
fn yao_zhang(yz: &Summary) -> Vec<Check> {
    vec![
        Check {
            quantity: "R.R. (Yao & Zhang) pitch angle theta(t_R)".into(),
            source: p::CASE3_RR.source,
            unit: "deg",
            published: p::CASE3_RR.theta_deg,
            ours: yz.theta_deg(),
            tolerance: Some(HALF),
        },
        Check {
            quantity: "R.R. (Yao & Zhang) pitch rate theta'(t_R)".into(),
            source: p::CASE3_RR.source,
            unit: "deg/s",
            published: p::CASE3_RR.theta_dot_deg,
            ours: yz.theta_dot_deg(),
            tolerance: Some(HALF),
        },
    ]
}

/// The paper's R.E. take-off values beside our truly rigid vehicle (`re`) and our
/// pseudo-rigid one (`re_ps`, EI_v = 1.2e15): reported, not asserted.
fn rigid_elastic(re: &Summary, re_ps: &Summary) -> Vec<Check> {
    vec![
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
    ]
}

/// The largest R.E. - E.E. angle and rate differences of Case 3, each with when it occurs:
/// reported, not asserted.
fn largest_differences(r: &CaseRuns) -> Vec<Check> {
    let ((re_dt, re_tt), (re_dr, re_tr)) = max_re_ee_difference(r);
    vec![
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
    let over = |f: fn(&Sample) -> f64| {
        let (a, ta, _) = claims::max_diff(ee, re, Phase::TwoShoe, f);
        let (b, tb, _) = claims::max_diff(ee, re, Phase::TipOff, f);
        let (d, t) = if a >= b { (a, ta) } else { (b, tb) };
        (d.to_degrees(), t)
    };
    (over(|s| s.theta), over(|s| s.theta_dot))
}

/// The textual claims of Sec. 3, read from the validation launches.
pub fn claims(r: &CaseRuns) -> Vec<Claim> {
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
