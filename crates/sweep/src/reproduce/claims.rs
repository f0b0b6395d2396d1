//! The paper's published numbers and textual claims, each turned into a check that can fail.
//!
//! Every function here is pure: it takes computed data (time histories, study curves, the
//! M_r x R_r grid) and returns a [`Check`] or [`Claim`] carrying the numbers behind the verdict.
//! How a sentence of the paper is read (signed or magnitude, which models stand for its
//! "R.E." and "R.R.", what "significant" means) is written into the claim's `reading`, so the
//! report says what was tested, not just PASS or FAIL.

use tipoff::{Phase, Sample};

/// Outcome of a claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The claim holds under the stated reading.
    Pass,
    /// The claim does not hold under the stated reading.
    Fail,
    /// Reported, not judged: the paper gives no definition we can test against (docs/MODEL.md).
    Reported,
}

impl Verdict {
    /// The word in the report.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Reported => "REPORTED",
        }
    }

    fn of(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }
}

/// A published number beside ours.
#[derive(Clone, Debug)]
pub struct Check {
    /// What the number is.
    pub quantity: String,
    /// Where the paper prints it.
    pub source: &'static str,
    /// Unit of `published` and `ours`.
    pub unit: &'static str,
    /// The printed value.
    pub published: f64,
    /// Ours.
    pub ours: f64,
    /// The tolerance and its origin; `None`: reported, not asserted.
    pub tolerance: Option<Tolerance>,
}

/// A tolerance on a published number.
#[derive(Clone, Copy, Debug)]
pub enum Tolerance {
    /// `|ours - published| <= value` (same unit).
    Absolute(f64, &'static str),
    /// `|ours - published| <= value * |published|`.
    Relative(f64, &'static str),
}

impl Check {
    /// PASS/FAIL against the tolerance, or REPORTED without one.
    pub fn verdict(&self) -> Verdict {
        let diff = (self.ours - self.published).abs();
        match self.tolerance {
            None => Verdict::Reported,
            Some(Tolerance::Absolute(tol, _)) => Verdict::of(diff <= tol),
            Some(Tolerance::Relative(tol, _)) => Verdict::of(diff <= tol * self.published.abs()),
        }
    }

    /// `ours - published` relative to `|published|`.
    pub fn relative(&self) -> f64 {
        (self.ours - self.published) / self.published.abs()
    }
}

/// One textual claim of the paper and what we found.
#[derive(Clone, Debug)]
pub struct Claim {
    /// Where it is made (section, figures).
    pub source: &'static str,
    /// The paper's words (quoted or closely paraphrased).
    pub text: &'static str,
    /// How we test it: the quantity, the reading, the threshold.
    pub reading: String,
    /// The outcome.
    pub verdict: Verdict,
    /// The numbers behind the verdict.
    pub evidence: String,
}

// ----------------------------------------------------------------------------------------
// Data shapes

/// Curves over one numeric axis, one per set (Figs. 13-16): `y[k][i]` belongs to `labels[k]`
/// at `x[i]`; `NaN` where the point failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// The numeric axis.
    pub x: Vec<f64>,
    /// One label per curve (EI01, EI02, EI03).
    pub labels: Vec<String>,
    /// Values per curve.
    pub y: Vec<Vec<f64>>,
}

impl Curves {
    /// The curve labelled `label`.
    pub fn curve(&self, label: &str) -> Option<&[f64]> {
        self.labels
            .iter()
            .position(|l| l == label)
            .map(|k| self.y[k].as_slice())
    }
}

/// A value over a two-axis grid (Figs. 17-18): `z[i][j]` at `rows[i]` (M_r), `cols[j]` (R_r).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Row axis values (M_r).
    pub rows: Vec<f64>,
    /// Column axis values (R_r).
    pub cols: Vec<f64>,
    /// Values, row-major; `NaN` where the point failed.
    pub z: Vec<Vec<f64>>,
}

// ----------------------------------------------------------------------------------------
// Small statistics, each tested below

/// Of the consecutive steps of `y` (skipping non-finite values), how many go down (strictly),
/// and how many there are.
pub fn steps_down(y: &[f64]) -> (usize, usize) {
    let v: Vec<f64> = y.iter().copied().filter(|v| v.is_finite()).collect();
    let down = v.windows(2).filter(|w| w[1] < w[0]).count();
    (down, v.len().saturating_sub(1))
}

/// How many of the pairs `(a[i], b[i])` (both finite) have `a[i] < b[i]`, and how many pairs.
pub fn count_less(a: &[f64], b: &[f64]) -> (usize, usize) {
    let pairs: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .map(|(&a, &b)| (a, b))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    (pairs.iter().filter(|(a, b)| a < b).count(), pairs.len())
}

/// Number of sign changes of `d` (zeros and non-finite values skipped).
pub fn sign_changes(d: &[f64]) -> usize {
    let s: Vec<bool> = d
        .iter()
        .filter(|v| v.is_finite() && **v != 0.0)
        .map(|v| *v > 0.0)
        .collect();
    s.windows(2).filter(|w| w[0] != w[1]).count()
}

/// Largest and smallest finite value.
fn range(v: impl IntoIterator<Item = f64>) -> f64 {
    let (lo, hi) = v
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if hi >= lo {
        hi - lo
    } else {
        f64::NAN
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Least-squares line through `(t, y)`; returns the largest residual.
pub fn line_fit_max_residual(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (st, sy) = (t.iter().sum::<f64>(), y.iter().sum::<f64>());
    let (mt, my) = (st / n, sy / n);
    let stt: f64 = t.iter().map(|t| (t - mt) * (t - mt)).sum();
    let sty: f64 = t.iter().zip(y).map(|(t, y)| (t - mt) * (y - my)).sum();
    let slope = sty / stt;
    t.iter()
        .zip(y)
        .map(|(t, y)| (y - (my + slope * (t - mt))).abs())
        .fold(0.0, f64::max)
}

fn abs(v: &[f64]) -> Vec<f64> {
    v.iter().map(|v| v.abs()).collect()
}

fn phase<'a>(h: &'a [Sample], p: Phase) -> impl Iterator<Item = &'a Sample> + 'a {
    h.iter().filter(move |s| s.phase == p)
}

/// Largest `|f(a) - f(b)|` over the samples of phase `p` at common times, when it occurred, and
/// how many samples were compared. The histories share the output grid (the switch times do
/// not depend on the model), so samples pair by index; a pair whose times differ is not
/// compared, and a comparison of nothing makes the claims that use it fail.
pub fn max_diff(
    a: &[Sample],
    b: &[Sample],
    p: Phase,
    f: impl Fn(&Sample) -> f64,
) -> (f64, f64, usize) {
    let mut best = (0.0, f64::NAN, 0);
    for (x, y) in a.iter().zip(b) {
        if x.phase == p && y.phase == p && (x.t - y.t).abs() < 1e-12 {
            best.2 += 1;
            let d = (f(x) - f(y)).abs();
            if d > best.0 || best.1.is_nan() {
                best = (d.max(best.0), x.t, best.2);
            }
        }
    }
    best
}

fn deg(v: f64) -> f64 {
    v.to_degrees()
}

// ----------------------------------------------------------------------------------------
// Section 3: the validation cases

/// Sec. 3.1 / 3.3: "In the two-shoe contact phase, the pitch angle and pitch rate of the
/// vehicle in the R.R. model are theoretically zero, while in the R.E. and E.E. models, they
/// have very small values" (pseudo-rigid bodies, Case 1).
pub fn rr_zero_in_two_shoe(
    rr_true: &[Sample],
    pseudo: &[Sample],
    re: &[Sample],
    pseudo_t_r: &Sample,
) -> Claim {
    let two_shoe = |h: &[Sample], f: &dyn Fn(&Sample) -> f64| {
        let v: Vec<f64> = phase(h, Phase::TwoShoe).map(f).collect();
        (v.iter().copied().fold(0.0, f64::max), v.len())
    };
    let (rr_max, n_rr) = two_shoe(rr_true, &|s| s.theta.abs().max(s.theta_dot.abs()));
    let (ps_max, n_ps) = two_shoe(pseudo, &|s| s.theta.abs());
    let (ps_rate, _) = two_shoe(pseudo, &|s| s.theta_dot.abs());
    let (re_max, n_re) = two_shoe(re, &|s| s.theta.abs());
    let (re_rate, _) = two_shoe(re, &|s| s.theta_dot.abs());
    let rate_bound = 1e-3 * pseudo_t_r.theta_dot.abs();
    let bound = 1e-3 * pseudo_t_r.theta.abs();
    // Truly rigid bodies have no pitch coordinate in the two-shoe phase: what is left is
    // round-off of the constraint arithmetic (~1e-18 rad measured).
    let round_off = 1e-12;
    Claim {
        source: "Sec. 3.1, Figs. 5-6",
        text: "In the two-shoe contact phase, the pitch angle and pitch rate of the vehicle in \
               the R.R. model are theoretically zero, while in the R.E. and E.E. models they \
               have very small values.",
        reading: "Case 1 (EI = 1.2e15). R.R. with truly rigid bodies: max |theta|, |theta'| \
                  over the two-shoe phase zero to round-off (below 1e-12 rad, rad/s). E.E. \
                  (both EI = 1.2e15) and R.E. (rigid vehicle, EI_g = 1.2e15): max |theta| and \
                  max |theta'| over the two-shoe phase below 0.1 % of the E.E. take-off values \
                  |theta(t_R)|, |theta'(t_R)|."
            .into(),
        verdict: Verdict::of(
            n_rr > 0
                && n_ps > 0
                && n_re > 0
                && rr_max < round_off
                && ps_max.max(re_max) < bound
                && ps_rate.max(re_rate) < rate_bound,
        ),
        evidence: format!(
            "rigid R.R.: max {rr_max:.1e} (rad, rad/s); E.E.: max |theta| {:.2e} deg, max \
             |theta'| {:.2e} deg/s; R.E.: {:.2e} deg, {:.2e} deg/s; bounds {:.2e} deg, {:.2e} \
             deg/s",
            deg(ps_max),
            deg(ps_rate),
            deg(re_max),
            deg(re_rate),
            deg(bound),
            deg(rate_bound)
        ),
    }
}

/// Sec. 3.1: a rigid vehicle pivoting about its rear shoe keeps a uniform rotational
/// acceleration, so its pitch rate is "a nearly straight line" in the tip-off phase.
pub fn rigid_rate_straight(present: &[Sample], yao_zhang: &[Sample]) -> Claim {
    let stat = |h: &[Sample]| {
        let (t, y): (Vec<f64>, Vec<f64>) =
            phase(h, Phase::TipOff).map(|s| (s.t, s.theta_dot)).unzip();
        let spread = range(y.iter().copied());
        (line_fit_max_residual(&t, &y) / spread, spread)
    };
    let (ours, spread) = stat(present);
    let (yz, _) = stat(yao_zhang);
    Claim {
        source: "Sec. 3.1, Fig. 6",
        text: "A rigid vehicle should maintain its uniform rotational acceleration about its \
               rear shoe ... the slope of the pitch rate should be constant. A nearly straight \
               line was revealed by both the present results and those of Chou et al., \
               whereas those of Yao and Zhang do not show a straight line.",
        reading: "Pseudo-rigid Case 1 (the paper's 'present' model): the largest residual of a \
                  least-squares line through theta'(t) over the tip-off phase below 1 % of the \
                  change of theta' over the phase; our Yao & Zhang model (truly rigid, full \
                  pivot term) at or above 1 %."
            .into(),
        verdict: Verdict::of(ours < 0.01 && yz >= 0.01),
        evidence: format!(
            "present: max residual {:.3} % of {:.2} deg/s; Yao & Zhang (ours): {:.3} %",
            100.0 * ours,
            deg(spread),
            100.0 * yz
        ),
    }
}

/// Sec. 3.1: "The results by Yao and Zhang (R.R. model) for the tip-off phase differ
/// significantly from those based on the other models."
pub fn yao_zhang_differs(present: &Sample, yao_zhang: &Sample) -> Claim {
    let ra = ((yao_zhang.theta - present.theta) / present.theta).abs();
    let rr = ((yao_zhang.theta_dot - present.theta_dot) / present.theta_dot).abs();
    Claim {
        source: "Sec. 3.1, Figs. 5-6",
        text: "The results by Yao and Zhang (R.R. model) for the tip-off phase differ \
               significantly from those based on the other models.",
        reading: "Case 1 take-off values: our Yao & Zhang model (truly rigid, full pivot term; \
                  its published numbers are checked in the table above) against the pseudo-rigid \
                  E.E. model (printed pivot term) differ by more than 1 % in angle and rate \
                  (1 %: well above the numerical error, ~1e-5)."
            .into(),
        verdict: Verdict::of(ra > 0.01 && rr > 0.01),
        evidence: format!(
            "theta(t_R): Yao & Zhang {:.4} deg, pseudo-rigid E.E. {:.4} deg ({:.2} %); \
             theta'(t_R): {:.3} vs {:.3} deg/s ({:.2} %)",
            deg(yao_zhang.theta),
            deg(present.theta),
            100.0 * ra,
            deg(yao_zhang.theta_dot),
            deg(present.theta_dot),
            100.0 * rr
        ),
    }
}

/// Sec. 3.2: "excellent agreement between the results of the R.E. model and those of the E.E.
/// model based on the guideway formulation" (Case 2).
pub fn case2_guideway_agreement(re: &[Sample], ee: &[Sample]) -> Claim {
    let (d, t, n) = max_diff(re, ee, Phase::TwoShoe, |s| s.theta_guideway);
    let scale = phase(ee, Phase::TwoShoe)
        .map(|s| s.theta_guideway.abs())
        .fold(0.0, f64::max);
    Claim {
        source: "Sec. 3.2, Figs. 7-8",
        text: "The excellent agreement between the results of the R.E. model and those of the \
               E.E. model based on the 'guideway formulation' confirms the accuracy of the \
               proposed approach.",
        reading: "Guideway-formulation pitch (chord of the guideway between the shoes) of R.E. \
                  (truly rigid vehicle) and E.E. (EI_v = 1.2e15) over the two-shoe phase, where \
                  the formulation is defined: largest difference below 1 % of the largest \
                  |theta_guideway|. Both stand for a rigid vehicle, so this is a consistency \
                  check of the truly rigid and the pseudo-rigid representations, not a \
                  confirmation of the paper's (E.E. with an elastic vehicle would differ)."
            .into(),
        verdict: Verdict::of(n > 0 && d < 0.01 * scale),
        evidence: format!(
            "max difference {:.3e} deg at t = {t:.4} s over {n} samples; max |theta_guideway| \
             {:.4} deg",
            deg(d),
            deg(scale)
        ),
    }
}

/// Sec. 3.2: "considerable differences in the tip-off phase between the results of the R.E.
/// model and those of the E.E. model based on the vehicle formulation".
pub fn case2_tipoff_difference(re_at_t_r: &Sample, ee_at_t_r: &Sample) -> Claim {
    Claim {
        source: "Sec. 3.2, Figs. 7-8",
        text: "The considerable differences in the tip-off phase between the results of the \
               R.E. model and those of the E.E. model based on the 'vehicle formulation' \
               indicate the importance of the present approach.",
        reading: "Not testable as stated: the paper's R.E. tip-off curve uses a 'guideway \
                  formulation' it never defines for the tip-off phase (docs/MODEL.md). Reported: the \
                  vehicle-formulation take-off values of our R.E. (truly rigid vehicle) and \
                  E.E. (EI_v = 1.2e15)."
            .into(),
        verdict: Verdict::Reported,
        evidence: format!(
            "theta(t_R): R.E. {:.4} deg, E.E. {:.4} deg; theta'(t_R): R.E. {:.3} deg/s, \
             E.E. {:.3} deg/s",
            deg(re_at_t_r.theta),
            deg(ee_at_t_r.theta),
            deg(re_at_t_r.theta_dot),
            deg(ee_at_t_r.theta_dot)
        ),
    }
}

/// Sec. 3.3, Fig. 9: "the solution can be obtained accurately using 10 modes".
pub fn ten_modes_suffice(n1: &[Sample], n10: &[Sample], n50: &[Sample]) -> Claim {
    let all = |a: &[Sample], b: &[Sample]| {
        let (d1, t1, n1) = max_diff(a, b, Phase::TwoShoe, |s| s.theta);
        let (d2, t2, n2) = max_diff(a, b, Phase::TipOff, |s| s.theta);
        if n1 == 0 || n2 == 0 {
            (f64::NAN, f64::NAN)
        } else if d1 >= d2 {
            (d1, t1)
        } else {
            (d2, t2)
        }
    };
    let scale = n50.iter().map(|s| s.theta.abs()).fold(0.0, f64::max);
    let (d10, t10) = all(n10, n50);
    let (d1, _) = all(n1, n50);
    let end = |h: &[Sample]| h.last().map_or(f64::NAN, |s| s.theta);
    Claim {
        source: "Sec. 3.3, Fig. 9",
        text: "The pitch angles obtained using 10 modes are compared with those using 1 and 50 \
               modes, which indicates that the solution can be obtained accurately using 10 \
               modes.",
        reading: "Case 3 E.E. pitch angle theta(t) on the 1e-4 s grid: the largest |theta_10 - \
                  theta_50| over the launch below 0.1 % of max |theta_50| (the issue-2 \
                  criterion); N = 1 reported."
            .into(),
        verdict: Verdict::of(d10 < 1e-3 * scale), // NaN (nothing compared) fails
        evidence: format!(
            "N = 10 vs 50: max {:.2e} deg at t = {t10:.4} s ({:.4} % of {:.4} deg); N = 1 vs \
             50: max {:.3} deg ({:.1} %); theta(t_R) N = 1/10/50: {:.4}/{:.4}/{:.4} deg",
            deg(d10),
            100.0 * d10 / scale,
            deg(scale),
            deg(d1),
            100.0 * d1 / scale,
            deg(end(n1)),
            deg(end(n10)),
            deg(end(n50))
        ),
    }
}

/// One run of the tolerance / output-grid convergence study (Fig. 10).
#[derive(Clone, Debug)]
pub struct ToleranceRun {
    /// Relative tolerance.
    pub rtol: f64,
    /// Pitch angle at t_R, rad.
    pub theta_t_r: f64,
    /// Pitch rate at t_R, rad/s.
    pub theta_dot_t_r: f64,
    /// Accepted steps.
    pub steps: usize,
}

/// One run of the output-grid study: the summary's grid extrema at output spacing `dt`.
#[derive(Clone, Debug)]
pub struct GridRun {
    /// Output spacing, s.
    pub dt: f64,
    /// Smallest rear-shoe force over the grid, N.
    pub min_lambda_1: f64,
    /// Largest |theta| over the grid, rad.
    pub max_abs_theta: f64,
}

/// Sec. 3.3, Fig. 10: "accurate solutions can be obtained using a time increment of 0.0001 s".
///
/// Our integrator is adaptive, so the paper's fixed time increment has two counterparts: the
/// integrator tolerance (the accuracy of the solution) and the output grid (where extrema are
/// looked for). `default_rtol` is the default tolerance; `tol` must contain it and a tighter
/// reference (the smallest rtol); `grid` must contain 1e-4 s and a finer grid (the smallest dt).
pub fn time_increment_suffices(
    tol: &[ToleranceRun],
    default_rtol: f64,
    grid: &[GridRun],
    load_scale: f64,
) -> Claim {
    let reference = tol
        .iter()
        .min_by(|a, b| a.rtol.total_cmp(&b.rtol))
        .expect("tolerance runs");
    let default = tol
        .iter()
        .find(|r| r.rtol == default_rtol)
        .expect("the default tolerance is among the runs");
    let rel_t = ((default.theta_t_r - reference.theta_t_r) / reference.theta_t_r).abs();
    let rel_r = ((default.theta_dot_t_r - reference.theta_dot_t_r) / reference.theta_dot_t_r).abs();
    let fine = grid
        .iter()
        .min_by(|a, b| a.dt.total_cmp(&b.dt))
        .expect("grid runs");
    let paper = grid
        .iter()
        .find(|g| (g.dt - 1e-4).abs() < 1e-15)
        .expect("the 1e-4 s grid is among the runs");
    // The minimum shoe force is close to zero (lift-off is what it watches for), so its error
    // is measured against the load scale m_v g cos(theta_E), not against itself.
    let rel_l = ((paper.min_lambda_1 - fine.min_lambda_1) / load_scale).abs();
    let tol_text = tol
        .iter()
        .map(|r| {
            format!(
                "rtol {:.0e}: {:.6} deg, {:.4} deg/s, {} steps",
                r.rtol,
                deg(r.theta_t_r),
                deg(r.theta_dot_t_r),
                r.steps
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let grid_text = grid
        .iter()
        .map(|g| {
            format!(
                "dt {:.0e} s: min lambda_1 {:.1} N, max |theta| {:.5} deg",
                g.dt,
                g.min_lambda_1,
                deg(g.max_abs_theta)
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    Claim {
        source: "Sec. 3.3, Fig. 10",
        text: "Accurate solutions can be obtained using a time increment of 0.0001 s.",
        reading: format!(
            "Adaptive integration, so two counterparts of the fixed increment: (a) take-off \
             angle and rate at the default rtol {default_rtol:.0e} within 1e-5 (relative) of \
             rtol {:.0e} (the bound of the tolerance test in crates/tipoff/tests/paper.rs); \
             (b) the smallest shoe force found on the 1e-4 s output grid within 0.1 % of the \
             static shoe load m_v g cos(theta_E) = {load_scale:.0} N of the {:.0e} s grid's \
             (the extremum is sampled on the grid; the solution between grid points is the \
             integrator's dense output).",
            reference.rtol, fine.dt
        ),
        verdict: Verdict::of(rel_t < 1e-5 && rel_r < 1e-5 && rel_l < 1e-3),
        evidence: format!(
            "(a) differences {rel_t:.1e} (angle), {rel_r:.1e} (rate); {tol_text}. (b) \
             difference {:.2e} of the load scale; {grid_text}.",
            rel_l
        ),
    }
}

/// Sec. 3.3, Figs. 11-12: the E.E. model "yields a higher result for the pitch rate of the
/// vehicle than the other two models" in the two-shoe phase.
pub fn ee_higher_rate_in_two_shoe(ee: &[Sample], re: &[Sample], rr: &[Sample]) -> Claim {
    let max_rate = |h: &[Sample]| {
        phase(h, Phase::TwoShoe)
            .map(|s| s.theta_dot.abs())
            .fold(0.0, f64::max)
    };
    let (e, r, q) = (max_rate(ee), max_rate(re), max_rate(rr));
    Claim {
        source: "Sec. 3.3, Figs. 11-12",
        text: "In the two-shoe contact phase ... the E.E. model includes the elastic \
               deformations of the vehicle and guideway and yields a higher result for the \
               pitch rate of the vehicle than the other two models.",
        reading: "Largest |theta'| over the two-shoe phase: E.E. above R.E. (truly rigid \
                  vehicle) and above R.R. (truly rigid, zero)."
            .into(),
        verdict: Verdict::of(e > r && e > q), // NaN-free: maxima of absolute values
        evidence: format!(
            "max |theta'|: E.E. {:.3} deg/s, R.E. {:.3} deg/s, R.R. {:.3} deg/s",
            deg(e),
            deg(r),
            deg(q)
        ),
    }
}

/// Sec. 3.3: "In the tip-off phase, the agreement between the results obtained by the R.R. and
/// E.E. models is better than that between those obtained by the R.E. and E.E. models."
pub fn rr_closer_than_re_in_tipoff(ee: &[Sample], re: &[Sample], rr: &[Sample]) -> Claim {
    let (drr, trr, _) = max_diff(rr, ee, Phase::TipOff, |s| s.theta);
    let (dre, tre, _) = max_diff(re, ee, Phase::TipOff, |s| s.theta);
    let p = |m: &tipoff::reference::Published| m.theta_deg;
    use tipoff::reference::{CASE3_EE, CASE3_RE, CASE3_RR};
    Claim {
        source: "Sec. 3.3, Figs. 11-12",
        text: "In the tip-off phase, the agreement between the results obtained by the R.R. \
               and E.E. models is better than that between those obtained by the R.E. and E.E. \
               models.",
        reading: "Not testable with this model: the paper's R.E. tip-off curve uses a \
                  'guideway formulation' it never defines for that phase (docs/MODEL.md). Reported: the \
                  largest pitch-angle differences over the tip-off phase with R.R. = Yao & \
                  Zhang and our R.E. (truly rigid vehicle, vehicle formulation), and the same \
                  comparison on the paper's own printed take-off values."
            .into(),
        verdict: Verdict::Reported,
        evidence: format!(
            "ours: max |R.R. - E.E.| = {:.4} deg at t = {trr:.4} s, max |R.E. - E.E.| = {:.4} \
             deg at t = {tre:.4} s (our R.E. is the closer); paper's take-off values: |R.R. - \
             E.E.| = {:.4} deg, |R.E. - E.E.| = {:.4} deg (the paper's R.R. is the closer)",
            deg(drr),
            deg(dre),
            (p(&CASE3_RR) - p(&CASE3_EE)).abs(),
            (p(&CASE3_RE) - p(&CASE3_EE)).abs()
        ),
    }
}

/// Conclusions: E.E., R.E. and R.R. "yield significantly different pitch angle and pitch rate
/// for the vehicle at take-off".
pub fn models_differ_at_takeoff(
    ee: &Sample,
    re: &Sample,
    rr: &Sample,
    rr_printed: &Sample,
) -> Claim {
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let text = |name: &str, a: &Sample, b: &Sample| {
        format!(
            "{name}: angle {:.2} %, rate {:.2} %",
            100.0 * rel(a.theta, b.theta),
            100.0 * rel(a.theta_dot, b.theta_dot)
        )
    };
    let ok = rel(ee.theta, rr.theta) > 0.01 && rel(ee.theta_dot, rr.theta_dot) > 0.01;
    let ev = [
        text("E.E./R.R. (Yao & Zhang)", ee, rr),
        text(
            "E.E./R.R. (rigid, printed pivot: same equations as E.E.)",
            ee,
            rr_printed,
        ),
        format!(
            "reported, with our R.E.: {}, {}",
            text("E.E./R.E.", ee, re),
            text("R.E./R.R.", re, rr)
        ),
    ];
    Claim {
        source: "Sec. 3.3 and Conclusions",
        text: "The models of elastic vehicle and elastic guideway, rigid vehicle and elastic \
               guideway, and rigid vehicle and rigid guideway yield significantly different \
               pitch angle and pitch rate for the vehicle at take-off.",
        reading: "Case 3 take-off values (vehicle formulation): E.E. and R.R. (Yao & Zhang, \
                  the paper's R.R.) differ by more than 1 % in both angle and rate (1 % is the \
                  reproduction tolerance of the published E.E. numbers, far above the \
                  numerical error, ~1e-5). The pairs with R.E. are reported, not judged: our \
                  R.E. is not the paper's (its tip-off formulation is undefined, docs/MODEL.md); on \
                  the paper's printed values every pair differs by at least 8 %."
            .into(),
        verdict: Verdict::of(ok),
        evidence: ev.join("; "),
    }
}

// ----------------------------------------------------------------------------------------
// Section 4: the parametric studies

fn trend_text(name: &str, y: &[f64], x: &[f64], rising: bool) -> String {
    let a: Vec<f64> = y
        .iter()
        .map(|v| if rising { -v.abs() } else { v.abs() })
        .collect();
    let (down, n) = steps_down(&a);
    let verb = if rising { "grows" } else { "falls" };
    let first = y.iter().zip(x).find(|(v, _)| v.is_finite());
    let last = y.iter().zip(x).rev().find(|(v, _)| v.is_finite());
    match (first, last) {
        (Some((y0, x0)), Some((y1, x1))) => {
            format!("{name}: |y| {verb} in {down}/{n} steps, {y0:.3} at {x0} -> {y1:.3} at {x1}")
        }
        _ => format!("{name}: no finite values"),
    }
}

/// "`quantity` decreases (in magnitude) as the axis increases", for every curve: the last value
/// smaller in magnitude than the first and at least 80 % of the steps going down ("generally").
pub fn magnitude_falls(
    source: &'static str,
    text: &'static str,
    what: &str,
    curves: &Curves,
    rising: bool,
) -> Claim {
    let mut ok = true;
    let mut ev = Vec::new();
    for (label, y) in curves.labels.iter().zip(&curves.y) {
        let a: Vec<f64> = if rising {
            abs(y).iter().map(|v| -v).collect()
        } else {
            abs(y)
        };
        let (down, n) = steps_down(&a);
        let fin: Vec<f64> = a.iter().copied().filter(|v| v.is_finite()).collect();
        let overall = fin.len() >= 2 && fin[fin.len() - 1] < fin[0];
        ok &= n > 0 && overall && down as f64 >= 0.8 * n as f64;
        ev.push(trend_text(label, y, &curves.x, rising));
    }
    Claim {
        source,
        text,
        reading: format!(
            "Magnitude of {what} at take-off {} along the axis for each rigidity set: last \
             value {} than the first and at least 80 % of the grid steps {} ('generally').",
            if rising { "grows" } else { "falls" },
            if rising { "larger" } else { "smaller" },
            if rising { "up" } else { "down" }
        ),
        verdict: Verdict::of(ok),
        evidence: ev.join("; "),
    }
}

/// "Set `a` always yields a smaller `what` than set `b`": signed (docs/MODEL.md: nose-down negative),
/// at every grid point; the magnitude reading is reported beside it.
pub fn always_smaller(
    source: &'static str,
    text: &'static str,
    what: &str,
    curves: &Curves,
    a: &str,
    b: &str,
) -> Claim {
    always_ordered(source, text, what, curves, a, b, '<')
}

/// "Set `a` yields a larger `what` than set `b`" (signed, every point; magnitude reported).
pub fn always_larger(
    source: &'static str,
    text: &'static str,
    what: &str,
    curves: &Curves,
    a: &str,
    b: &str,
) -> Claim {
    always_ordered(source, text, what, curves, a, b, '>')
}

/// `a op b` at every grid point, `op` being `<` or `>`: signed verdict, magnitude reported.
fn always_ordered(
    source: &'static str,
    text: &'static str,
    what: &str,
    curves: &Curves,
    a: &str,
    b: &str,
    op: char,
) -> Claim {
    let (ya, yb) = match (curves.curve(a), curves.curve(b)) {
        (Some(ya), Some(yb)) => (ya, yb),
        _ => {
            return Claim {
                source,
                text,
                reading: format!("curves {a} and {b} needed"),
                verdict: Verdict::Fail,
                evidence: "missing curve".into(),
            }
        }
    };
    // `a > b` is `b < a`.
    let (lo, hi) = if op == '<' { (ya, yb) } else { (yb, ya) };
    let (signed, n) = count_less(lo, hi);
    let (mag, _) = count_less(&abs(lo), &abs(hi));
    let word = if op == '<' { "smaller" } else { "larger" };
    Claim {
        source,
        text,
        reading: format!(
            "Signed {what} at take-off (docs/MODEL.md: '{word}' reads as signed, nose-down negative): \
             {a} {op} {b} at every grid point; the magnitude reading |{a}| {op} |{b}| is \
             reported beside it."
        ),
        verdict: Verdict::of(n > 0 && signed == n),
        evidence: format!(
            "signed {a} {op} {b} at {signed}/{n} points; |{a}| {op} |{b}| at {mag}/{n} points \
             (magnitude reading: {})",
            Verdict::of(n > 0 && mag == n).word()
        ),
    }
}

/// Sec. 4.1: "Combination EI01 yields results that may be larger or smaller than those
/// obtained using the other two combinations, depending on the length of the guideway."
pub fn ei01_crosses(angle: &Curves, rate: &Curves) -> Claim {
    let mut ev = Vec::new();
    let mut ok = true;
    let mut strict = true;
    for (what, c) in [("angle", angle), ("rate", rate)] {
        let e1 = c.curve("EI01").unwrap_or(&[]);
        let mut crossings = 0;
        for other in ["EI02", "EI03"] {
            let e = c.curve(other).unwrap_or(&[]);
            let d: Vec<f64> = e1.iter().zip(e).map(|(a, b)| a - b).collect();
            let k = sign_changes(&d);
            crossings += k;
            strict &= k > 0;
            ev.push(format!("{what}: EI01 - {other} changes sign {k} time(s)"));
        }
        ok &= crossings > 0;
    }
    ev.push(format!(
        "strict reading (EI01 crosses both others, in angle and in rate): {}",
        Verdict::of(strict).word()
    ));
    Claim {
        source: "Sec. 4.1, Figs. 13-14",
        text: "Combination EI01 yields results that may be larger or smaller than those \
               obtained using the other two combinations, depending on the length of the \
               guideway.",
        reading: "For both the take-off angle and rate, EI01 minus EI02 or EI01 minus EI03 \
                  changes sign at least once over L_g (the strict reading, crossing both, is \
                  reported)."
            .into(),
        verdict: Verdict::of(ok),
        evidence: ev.join("; "),
    }
}

/// Sec. 4.3, Fig. 17: "the pitch angle decreases as R_r increases, but a change in M_r has no
/// significant effect".
pub fn angle_rr_not_mr(g: &Grid) -> Claim {
    // Along R_r (columns) per M_r row: magnitude trend and spread; along M_r per R_r column.
    let mut down = 0;
    let mut signed_down = 0;
    let mut steps = 0;
    let mut spread_r = Vec::new();
    for row in &g.z {
        let (d, n) = steps_down(&abs(row));
        down += d;
        signed_down += steps_down(row).0;
        steps += n;
        spread_r.push(range(row.iter().copied()));
    }
    let spread_m: Vec<f64> = (0..g.cols.len())
        .map(|j| range(g.z.iter().map(|r| r[j])))
        .collect();
    let (sm, sr) = (median(spread_m.clone()), median(spread_r));
    let max_m = spread_m.iter().copied().fold(0.0, f64::max);
    let ok = down as f64 >= 0.9 * steps as f64 && sm < 0.1 * sr;
    Claim {
        source: "Sec. 4.3, Fig. 17",
        text: "The pitch angle decreases as R_r increases, but a change in M_r has no \
               significant effect.",
        reading: "|theta(t_R)| falls along R_r in at least 90 % of the grid steps, and the \
                  spread of theta over M_r at fixed R_r (median over the R_r columns) is below \
                  10 % of its spread over R_r at fixed M_r (median over the rows)."
            .into(),
        verdict: Verdict::of(ok),
        evidence: format!(
            "|theta| falls along R_r in {down}/{steps} steps (signed theta falls in \
             {signed_down}/{steps}: it rises towards zero); spread over M_r: median {sm:.3} deg \
             (largest {max_m:.3} deg); spread over R_r: median {sr:.3} deg ({:.1} %)",
            100.0 * sm / sr
        ),
    }
}

/// Sec. 4.3, Fig. 18: "as both R_r and M_r increase, the pitch rate of the vehicle at take-off
/// decreases"; Conclusions: "increasing only the mass ratio significantly reduces the pitch
/// rate".
pub fn rate_falls_with_both(g: &Grid) -> Claim {
    let n = g.rows.len().min(g.cols.len());
    let diag: Vec<f64> = (0..n).map(|k| g.z[k][k].abs()).collect();
    let (down, steps) = steps_down(&diag);
    let signed: Vec<f64> = (0..n).map(|k| g.z[k][k]).collect();
    let (signed_down, _) = steps_down(&signed);
    let corner0 = g.z[0][0].abs();
    let corner1 = g.z[g.rows.len() - 1][g.cols.len() - 1].abs();
    let ok = corner1 < corner0 && down as f64 >= 0.8 * steps as f64;
    Claim {
        source: "Sec. 4.3, Fig. 18; Conclusions",
        text: "As both R_r and M_r increase, the pitch rate of the vehicle at take-off \
               decreases.",
        reading: "|theta'(t_R)| along the diagonal of the grid (M_r and R_r rising together): \
                  the far corner below the near corner and at least 80 % of the diagonal steps \
                  going down."
            .into(),
        verdict: Verdict::of(ok),
        evidence: format!(
            "diagonal: |theta'| falls in {down}/{steps} steps, {corner0:.3} -> {corner1:.3} \
             deg/s; signed theta' falls in {signed_down}/{steps} steps, {:.3} -> {:.3} deg/s \
             (the far corner is nose-up: the rate changes sign)",
            g.z[0][0],
            g.z[g.rows.len() - 1][g.cols.len() - 1],
        ),
    }
}

/// Conclusions: "Increasing the flexural rigidity ratio of the vehicle to the guideway also
/// reduces the pitch angle and pitch rate of the vehicle at take-off".
pub fn rigidity_ratio_reduces_both(angle: &Grid, rate: &Grid) -> Claim {
    let last = angle.cols.len() - 1;
    let reduced = |g: &Grid| {
        g.z.iter()
            .filter(|row| row[last].abs() < row[0].abs())
            .count()
    };
    let (a, r, n) = (reduced(angle), reduced(rate), angle.rows.len());
    Claim {
        source: "Conclusions; Figs. 17-18",
        text: "Increasing the flexural rigidity ratio of the vehicle to the guideway also \
               reduces the pitch angle and pitch rate of the vehicle at take-off.",
        reading: "At every M_r of the grid, |theta(t_R)| and |theta'(t_R)| at the largest R_r \
                  below their values at the smallest R_r."
            .into(),
        verdict: Verdict::of(a == n && r == n),
        evidence: format!(
            "angle reduced at {a}/{n} M_r values, rate reduced at {r}/{n} M_r values (R_r \
             {} -> {})",
            angle.cols[0], angle.cols[last]
        ),
    }
}

/// Conclusions: "increasing only the mass ratio significantly reduces the pitch rate".
pub fn mass_ratio_reduces_rate(rate: &Grid) -> Claim {
    let last = rate.rows.len() - 1;
    let n = rate.cols.len();
    // A handful of columns, evenly spread, for the report (all of them are counted).
    let shown = (n - 1).div_ceil(6).max(1);
    let cols: Vec<String> = (0..n)
        .filter(|j| j % shown == 0 || *j == n - 1)
        .map(|j| {
            format!(
                "R_r {:.3}: {:.2} -> {:.2}",
                rate.cols[j], rate.z[0][j], rate.z[last][j]
            )
        })
        .collect();
    let reduced = (0..n)
        .filter(|&j| rate.z[last][j].abs() < 0.9 * rate.z[0][j].abs())
        .count();
    Claim {
        source: "Conclusions; Fig. 18",
        text: "Increasing only the mass ratio significantly reduces the pitch rate.",
        reading: "At a fixed R_r, |theta'(t_R)| at the largest M_r at least 10 % below its \
                  value at the smallest M_r, in most (more than half) of the R_r columns."
            .into(),
        verdict: Verdict::of(2 * reduced > n),
        evidence: format!(
            "reduced by > 10 % in {reduced}/{n} columns; theta' (deg/s) from M_r {} to {}, \
             some columns: {}",
            rate.rows[0],
            rate.rows[last],
            cols.join(", ")
        ),
    }
}

/// The first finite value of a curve (points that are not ok are NaN gaps), or NaN.
fn first_finite(y: &[f64]) -> f64 {
    y.iter()
        .copied()
        .find(|v| v.is_finite())
        .unwrap_or(f64::NAN)
}

/// The last finite value of a curve, or NaN.
fn last_finite(y: &[f64]) -> f64 {
    y.iter()
        .rev()
        .copied()
        .find(|v| v.is_finite())
        .unwrap_or(f64::NAN)
}

/// Sec. 4.1: "Increasing the length of the guideway increases the period for which the two
/// shoes are in contact with the guideway": `t_F` grows with L_g for every set.
pub fn two_shoe_period_grows(t_f: &Curves) -> Claim {
    let mut ok = true;
    let mut ev = Vec::new();
    for (label, y) in t_f.labels.iter().zip(&t_f.y) {
        let neg: Vec<f64> = y.iter().map(|v| -v).collect();
        let (up, n) = steps_down(&neg);
        ok &= n > 0 && up == n;
        ev.push(format!(
            "{label}: t_F {:.4} s -> {:.4} s, rising in {up}/{n} steps",
            first_finite(y),
            last_finite(y)
        ));
    }
    Claim {
        source: "Sec. 4.1",
        text: "Increasing the length of the guideway increases the period for which the two \
               shoes are in contact with the guideway.",
        reading: "t_F rises strictly with L_g at every grid point, for every rigidity set.".into(),
        verdict: Verdict::of(ok),
        evidence: ev.join("; "),
    }
}

/// Secs. 4.1-4.2: the mechanism, "the duration t_R - t_F" falls as L_g grows (`rising` false)
/// or grows with d (`rising` true).
pub fn tipoff_duration(
    source: &'static str,
    text: &'static str,
    axis: &str,
    t_f: &Curves,
    t_r: &Curves,
    rising: bool,
) -> Claim {
    let mut ok = true;
    let mut ev = Vec::new();
    for (k, label) in t_f.labels.iter().enumerate() {
        let dur: Vec<f64> = t_r.y[k].iter().zip(&t_f.y[k]).map(|(r, f)| r - f).collect();
        let signed: Vec<f64> = dur.iter().map(|v| if rising { -v } else { *v }).collect();
        let (down, n) = steps_down(&signed);
        ok &= n > 0 && down == n;
        ev.push(format!(
            "{label}: {:.4} s -> {:.4} s, monotone in {down}/{n} steps",
            first_finite(&dur),
            last_finite(&dur)
        ));
    }
    Claim {
        source,
        text,
        reading: format!(
            "t_R - t_F at every grid point of the study {} strictly with {axis}, for every \
             rigidity set.",
            if rising { "grows" } else { "falls" }
        ),
        verdict: Verdict::of(ok),
        evidence: ev.join("; "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_down_counts_strict_descents_and_skips_nan() {
        assert_eq!(steps_down(&[3.0, 2.0, 2.0, 1.0]), (2, 3));
        assert_eq!(steps_down(&[3.0, f64::NAN, 1.0]), (1, 1));
        assert_eq!(steps_down(&[]), (0, 0));
    }

    #[test]
    fn count_less_and_sign_changes() {
        assert_eq!(count_less(&[1.0, 5.0, f64::NAN], &[2.0, 4.0, 0.0]), (1, 2));
        assert_eq!(sign_changes(&[1.0, 0.0, 2.0, -1.0, -3.0, 4.0]), 2);
        assert_eq!(sign_changes(&[1.0, 2.0]), 0);
    }

    #[test]
    fn line_fit_residual_is_zero_on_a_line_and_catches_a_kink() {
        let t: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let line: Vec<f64> = t.iter().map(|t| 3.0 - 2.0 * t).collect();
        assert!(line_fit_max_residual(&t, &line) < 1e-12);
        // y = |t - 0.5|: the best line is flat at mean 0.2727; the residual is 0.2727 at t=0.5.
        let kink: Vec<f64> = t.iter().map(|t| (t - 0.5).abs()).collect();
        let r = line_fit_max_residual(&t, &kink);
        assert!((r - 0.3 / 1.1).abs() < 1e-9, "got {r}");
    }

    fn curves(y: Vec<Vec<f64>>) -> Curves {
        Curves {
            x: (0..y[0].len()).map(|i| i as f64).collect(),
            labels: vec!["EI01".into(), "EI02".into(), "EI03".into()][..y.len()].to_vec(),
            y,
        }
    }

    #[test]
    fn magnitude_trend_claim_can_fail() {
        let falling = curves(vec![vec![-5.0, -4.0, -3.0, -2.0]]);
        let c = magnitude_falls("s", "t", "x", &falling, false);
        assert_eq!(c.verdict, Verdict::Pass, "{}", c.evidence);
        // Magnitude falls then grows through zero (EI02 on long guideways): fails.
        let through = curves(vec![vec![-5.0, -1.0, 2.0, 6.0]]);
        let c = magnitude_falls("s", "t", "x", &through, false);
        assert_eq!(c.verdict, Verdict::Fail, "{}", c.evidence);
        let c = magnitude_falls("s", "t", "x", &falling, true);
        assert_eq!(c.verdict, Verdict::Fail, "{}", c.evidence);
    }

    #[test]
    fn always_smaller_is_signed() {
        let c = curves(vec![
            vec![0.0; 3],
            vec![-3.0, -2.0, -1.0],
            vec![-2.0, -1.0, 0.0],
        ]);
        assert_eq!(
            always_smaller("s", "t", "x", &c, "EI02", "EI03").verdict,
            Verdict::Pass
        );
        assert_eq!(
            always_smaller("s", "t", "x", &c, "EI03", "EI02").verdict,
            Verdict::Fail
        );
        assert_eq!(
            always_larger("s", "t", "x", &c, "EI03", "EI02").verdict,
            Verdict::Pass
        );
    }

    #[test]
    fn published_check_tolerances() {
        let mut c = Check {
            quantity: "q".into(),
            source: "s",
            unit: "deg",
            published: -2.0,
            ours: -2.019,
            tolerance: Some(Tolerance::Relative(0.01, "why")),
        };
        assert_eq!(c.verdict(), Verdict::Pass);
        c.ours = -2.021;
        assert_eq!(c.verdict(), Verdict::Fail);
        c.tolerance = None;
        assert_eq!(c.verdict(), Verdict::Reported);
    }

    #[test]
    fn grid_claims_on_synthetic_fields() {
        // theta = -(2 - R_r/10): falls in magnitude along R_r, flat in M_r: passes.
        let rows = vec![0.1, 1.0, 10.0];
        let cols = vec![0.1, 1.0, 10.0];
        let z: Vec<Vec<f64>> = rows
            .iter()
            .map(|_| cols.iter().map(|r| -(2.0 - r / 10.0)).collect())
            .collect();
        let g = Grid {
            rows: rows.clone(),
            cols: cols.clone(),
            z,
        };
        assert_eq!(angle_rr_not_mr(&g).verdict, Verdict::Pass);
        // Add a strong M_r dependence: fails.
        let z: Vec<Vec<f64>> = rows
            .iter()
            .map(|m| cols.iter().map(|r| -(2.0 - r / 10.0) * m).collect())
            .collect();
        let g = Grid { rows, cols, z };
        assert_eq!(angle_rr_not_mr(&g).verdict, Verdict::Fail);
    }
}
