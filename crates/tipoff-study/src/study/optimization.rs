//! Optimization studies (`[study] design = "optimize"`): the [`Optimization`] a study's
//! `[[variable]]`s, `[objective]` and `[[constraint]]`s check into, and the checks.
//!
//! The engine does not search: it states the problem (what varies within which bounds, what
//! is minimised, what must hold) and evaluates the designs a search proposes
//! ([`Plan::design`](super::Plan::design)); the methods are the optimizer's
//! (`tipoff-optimize`). Each variable is checked as a parameter axis of its two bounds
//! would be (the same parameter names, types and conflicts), so `sweep check` validates the
//! box's corners.

use tipoff_stats::{clopper_pearson, percentile};

use super::check::Builder;
use super::names::{MASS_RATIO, RIGIDITY_RATIO};
use super::schema::{ConstraintSpec, ObjectiveSpec, VariableSpec};
use crate::axis::Scale;
use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides;
use crate::text::{excerpt, num, toml_text};

/// `[study] design` of an optimization study.
pub const OPTIMIZE: &str = "optimize";

/// The search methods a study may name (`[study] method`), the default first: `cobyla`
/// (cheap, local, one design at a time), `ego` (a Kriging surrogate, global, batches; an
/// optional part of the optimizer) and `random` (a Latin hypercube of `max_evaluations`
/// designs over the box: the baseline a method is compared with).
pub const METHODS: [&str; 3] = ["cobyla", "ego", "random"];

/// `[study] max_evaluations` when absent.
pub const DEFAULT_MAX_EVALUATIONS: usize = 100;

/// The largest `[study] max_evaluations`.
pub const MAX_EVALUATIONS: usize = 10_000;

/// The largest `[study] batch`.
pub const MAX_BATCH: usize = 64;

/// The confidence of a probability constraint: it holds when the one-sided Clopper-Pearson
/// upper bound of the exceedance probability at this confidence is within `probability_max`.
pub const PROBABILITY_CONFIDENCE: f64 = 0.95;

/// The most of `n` samples that may exceed a bound for the [`PROBABILITY_CONFIDENCE`]
/// Clopper-Pearson upper bound of the probability to stay within `p` (`None`: even none is
/// too many for `n` samples, fewer than [`min_samples`]).
pub fn allowed_exceedances(p: f64, n: usize) -> Option<usize> {
    // The one-sided bound at c is the two-sided interval's upper end at 1 - 2 (1 - c).
    let two_sided = 1.0 - 2.0 * (1.0 - PROBABILITY_CONFIDENCE);
    let within = |k: usize| clopper_pearson(k as u64, n as u64, two_sided).1 <= p;
    if n == 0 || !within(0) {
        return None;
    }
    // The upper bound grows with k: the last k within.
    let (mut lo, mut hi) = (0, n);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if within(mid) {
            lo = mid
        } else {
            hi = mid
        }
    }
    Some(lo)
}

/// The fewest samples with which a probability `p` can be shown at [`PROBABILITY_CONFIDENCE`]:
/// none exceeding, `1 - (1 - c)^(1/n) <= p`, i.e. `n >= ln(1 - c) / ln(1 - p)`.
pub fn min_samples(p: f64) -> usize {
    let n = ((1.0 - PROBABILITY_CONFIDENCE).ln() / (1.0 - p).ln()).ceil() as usize;
    // The closed form can land one short of the exact bound by rounding.
    (n.saturating_sub(1)..n + 3)
        .find(|&m| allowed_exceedances(p, m).is_some())
        .unwrap_or(n)
}

/// A checked optimization problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimization {
    /// `[study] method`, one of [`METHODS`].
    pub method: String,
    /// `[study] max_evaluations`: designs evaluated at most (the verification not counted).
    pub max_evaluations: usize,
    /// `[study] batch`: designs proposed (and evaluated in parallel) per iteration.
    pub batch: usize,
    /// `[study] seed`: the search's seed and, under `[[uncertain]]`, the inner samples'.
    pub seed: u64,
    /// The design variables, in file order.
    pub variables: Vec<Variable>,
    /// What is minimised or maximised.
    pub objective: Objective,
    /// What must hold, in file order.
    pub constraints: Vec<Constraint>,
}

/// One `[[variable]]`: a parameter the search varies between two bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The parameter (a `Params` field, `mass_ratio` or `rigidity_ratio`).
    pub param: String,
    /// Lower bound.
    pub low: f64,
    /// Upper bound (> `low`).
    pub high: f64,
    /// How the search sees the range: `log` searches the logarithm (bounds > 0).
    pub scale: Scale,
    /// Whether only integers are designs.
    pub integer: bool,
    /// Where the search starts: `[base]`'s value of the parameter, if it sets one (else
    /// the middle of the range, [`Variable::start_unit`]).
    pub start: Option<f64>,
}

impl Variable {
    /// The value at `u` in [0, 1] of the search's unit range (rounded for an integer
    /// variable; `u` outside [0, 1] is clamped).
    pub fn from_unit(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let x = match self.scale {
            Scale::Linear => self.low + u * (self.high - self.low),
            Scale::Log => (self.low.ln() + u * (self.high.ln() - self.low.ln())).exp(),
        };
        let x = x.clamp(self.low, self.high);
        if self.integer {
            x.round()
        } else {
            x
        }
    }

    /// The unit-range coordinate of `x` (the inverse of [`Variable::from_unit`] off integers).
    pub fn to_unit(&self, x: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (x - self.low) / (self.high - self.low),
            Scale::Log => (x.ln() - self.low.ln()) / (self.high.ln() - self.low.ln()),
        };
        u.clamp(0.0, 1.0)
    }

    /// The unit-range coordinate the search starts from: [`Variable::start`]'s, or 0.5.
    pub fn start_unit(&self) -> f64 {
        self.start.map_or(0.5, |x| self.to_unit(x))
    }

    /// `l_g in [4, 14]`, `e_g_i_g in [1e6, 1e8] (log)`, `n_v in [4, 20] (integer)`.
    pub fn text(&self) -> String {
        let mut t = format!("{} in [{}, {}]", self.param, num(self.low), num(self.high));
        if self.scale == Scale::Log {
            t.push_str(" (log)");
        }
        if self.integer {
            t.push_str(" (integer)");
        }
        t
    }
}

/// Minimise or maximise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// `minimize = ...`.
    Minimize,
    /// `maximize = ...`.
    Maximize,
}

/// What an objective reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    /// Design variable `i`.
    Variable(usize),
    /// An output of the launch.
    Output(&'static Output),
    /// A quantity of the design's parameters that is not one of them
    /// ([`DESIGN_QUANTITIES`]: `m_g`, ...), computed at the design's nominal parameters
    /// (without the `[[uncertain]]` tolerances).
    Design(&'static str),
}

/// A quantity of a design's parameters: its name, what it is (with its unit), and how it is
/// computed.
pub type DesignQuantity = (&'static str, &'static str, fn(&tipoff::Params) -> f64);

/// The quantities of a design's parameters an objective can read beside the variables and
/// the outputs: the vehicle's and the guideway's masses (kg) and the paper's two ratios.
pub const DESIGN_QUANTITIES: [DesignQuantity; 4] = [
    ("m_v", "vehicle mass rho_v A_v L_v, kg", tipoff::Params::m_v),
    (
        "m_g",
        "guideway mass rho_g A_g L_g, kg",
        tipoff::Params::m_g,
    ),
    ("mass_ratio", "M_r = m_v / m_g", tipoff::Params::mass_ratio),
    (
        "rigidity_ratio",
        "R_r = E_v I_v / E_g I_g",
        tipoff::Params::rigidity_ratio,
    ),
];

impl Quantity {
    /// The name the study file gives it.
    pub fn name(self, variables: &[Variable]) -> String {
        match self {
            Quantity::Variable(i) => variables[i].param.clone(),
            Quantity::Output(o) => o.name.to_string(),
            Quantity::Design(n) => n.to_string(),
        }
    }

    /// Its value at the design's nominal parameters `p`, for a design quantity (`None`
    /// otherwise).
    pub fn of_design(self, p: &tipoff::Params) -> Option<f64> {
        let Quantity::Design(n) = self else {
            return None;
        };
        DESIGN_QUANTITIES
            .iter()
            .find(|(name, ..)| *name == n)
            .map(|(.., f)| f(p))
    }
}

/// A statistic of an output over a design's inner samples (`[[uncertain]]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Statistic {
    /// The sample mean.
    Mean,
    /// The sample standard deviation (n - 1).
    Sd,
    /// A percentile, 0..=100 (linear interpolation between order statistics).
    Percentile(f64),
}

impl Statistic {
    /// Parse `mean`, `sd` or `p<percent>` (`p99`, `p99.9`).
    pub fn parse(s: &str) -> Option<Statistic> {
        match s {
            "mean" => Some(Statistic::Mean),
            "sd" => Some(Statistic::Sd),
            _ => {
                let p: f64 = s.strip_prefix('p')?.parse().ok()?;
                (0.0..=100.0)
                    .contains(&p)
                    .then_some(Statistic::Percentile(p))
            }
        }
    }

    /// The statistic of `values` (finite ones; NaN for too few).
    pub fn of(self, values: &[f64]) -> f64 {
        let n = values.len();
        match self {
            _ if n == 0 => f64::NAN,
            Statistic::Mean => values.iter().sum::<f64>() / n as f64,
            Statistic::Sd if n < 2 => f64::NAN,
            Statistic::Sd => {
                let m = values.iter().sum::<f64>() / n as f64;
                let ss: f64 = values.iter().map(|v| (v - m) * (v - m)).sum();
                (ss / (n - 1) as f64).sqrt()
            }
            Statistic::Percentile(p) => {
                let mut s = values.to_vec();
                s.sort_by(f64::total_cmp);
                percentile(&s, p)
            }
        }
    }

    /// `mean`, `sd`, `p99`: as the study file names it.
    pub fn text(self) -> String {
        match self {
            Statistic::Mean => "mean".into(),
            Statistic::Sd => "sd".into(),
            Statistic::Percentile(p) => format!("p{}", num(p)),
        }
    }
}

/// `[objective]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// Minimise or maximise.
    pub sense: Sense,
    /// What it reads.
    pub quantity: Quantity,
    /// Under `[[uncertain]]`, the statistic of an output over the inner samples (`mean` when
    /// not given); `None` for a variable or a deterministic study.
    pub statistic: Option<Statistic>,
}

impl Objective {
    /// `minimize l_g`, `minimize sd(theta_dot_deg)`.
    pub fn text(&self, variables: &[Variable]) -> String {
        let sense = match self.sense {
            Sense::Minimize => "minimize",
            Sense::Maximize => "maximize",
        };
        let name = self.quantity.name(variables);
        match self.statistic {
            Some(s) => format!("{sense} {}({name})", s.text()),
            None => format!("{sense} {name}"),
        }
    }
}

/// A constraint's bound on an output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// `max = x`: the value is at most x.
    Max(f64),
    /// `min = x`: the value is at least x.
    Min(f64),
    /// `abs_max = x`: the magnitude is at most x.
    AbsMax(f64),
}

impl Bound {
    /// How far `v` lies beyond the bound (> 0: violated; <= 0: within, by that margin).
    pub fn excess(self, v: f64) -> f64 {
        match self {
            Bound::Max(x) => v - x,
            Bound::Min(x) => x - v,
            Bound::AbsMax(x) => v.abs() - x,
        }
    }

    /// The bound's number.
    pub fn limit(self) -> f64 {
        match self {
            Bound::Max(x) | Bound::Min(x) | Bound::AbsMax(x) => x,
        }
    }

    /// `max`, `min` or `abs_max`.
    pub fn key(self) -> &'static str {
        match self {
            Bound::Max(_) => "max",
            Bound::Min(_) => "min",
            Bound::AbsMax(_) => "abs_max",
        }
    }

    /// `|theta_dot_deg| <= 25`, `t_r <= 0.5`, `speed_t_r >= 20`.
    pub fn text(self, name: &str) -> String {
        match self {
            Bound::Max(x) => format!("{name} <= {}", num(x)),
            Bound::Min(x) => format!("{name} >= {}", num(x)),
            Bound::AbsMax(x) => format!("|{name}| <= {}", num(x)),
        }
    }
}

/// One `[[constraint]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// The output.
    pub output: &'static Output,
    /// Its bound.
    pub bound: Bound,
    /// Under `[[uncertain]]`: the largest probability of lying beyond the bound, shown at
    /// [`PROBABILITY_CONFIDENCE`] on each design's inner samples ([`allowed_exceedances`]).
    pub probability_max: Option<f64>,
    /// Under `[[uncertain]]`: the statistic the bound applies to (instead of a probability).
    pub statistic: Option<Statistic>,
}

impl Constraint {
    /// `|theta_dot_deg| <= 25`, `P(|theta_dot_deg| > 25) <= 0.001`, `p99(t_r) <= 0.5`.
    pub fn text(&self) -> String {
        let name = self.output.name;
        if let Some(p) = self.probability_max {
            let beyond = match self.bound {
                Bound::Max(x) => format!("{name} > {}", num(x)),
                Bound::Min(x) => format!("{name} < {}", num(x)),
                Bound::AbsMax(x) => format!("|{name}| > {}", num(x)),
            };
            return format!("P({beyond}) <= {}", num(p));
        }
        match self.statistic {
            Some(s) => self.bound.text(&format!("{}({name})", s.text())),
            None => self.bound.text(name),
        }
    }
}

/// `[study]`'s keys of an optimization, as the file gives them.
pub(super) struct SearchSpec<'a> {
    /// `method`.
    pub method: Option<&'a str>,
    /// `max_evaluations`.
    pub max_evaluations: Option<i64>,
    /// `batch`.
    pub batch: Option<i64>,
    /// `seed`.
    pub seed: u64,
}

impl Builder<'_> {
    /// The optimization problem of a study with `design = "optimize"`; `uncertain`: whether
    /// it has `[[uncertain]]` quantities (statistics and probabilities need them).
    pub(super) fn optimization(
        &self,
        search: SearchSpec<'_>,
        variables: &[VariableSpec],
        objective: Option<&ObjectiveSpec>,
        constraints: &[ConstraintSpec],
        uncertain: bool,
    ) -> Result<Optimization, StudyError> {
        let method = self.method(search.method)?;
        let max_evaluations = self.count(
            "study.max_evaluations",
            search.max_evaluations,
            DEFAULT_MAX_EVALUATIONS,
            2,
            MAX_EVALUATIONS,
        )?;
        let batch = self.count("study.batch", search.batch, 1, 1, MAX_BATCH)?;
        if variables.is_empty() {
            return Err(self.err(
                "variable",
                "an optimization needs at least one `[[variable]]` (param, low, high)",
            ));
        }
        let variables = variables
            .iter()
            .enumerate()
            .map(|(j, v)| self.variable(j, v))
            .collect::<Result<Vec<_>, _>>()?;
        for (j, v) in variables.iter().enumerate() {
            if let Some(i) = variables[..j].iter().position(|w| w.param == v.param) {
                return Err(self.err(
                    format!("variable[{j}].param"),
                    format!("`{}` is variable[{i}] already", v.param),
                ));
            }
        }
        let objective = self.objective(objective, &variables, uncertain)?;
        let constraints = constraints
            .iter()
            .enumerate()
            .map(|(j, c)| self.constraint(j, c, uncertain))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Optimization {
            method,
            max_evaluations,
            batch,
            seed: search.seed,
            variables,
            objective,
            constraints,
        })
    }

    /// `[study] method`: one of [`METHODS`], the first by default.
    fn method(&self, m: Option<&str>) -> Result<String, StudyError> {
        let m = m.unwrap_or(METHODS[0]);
        if METHODS.contains(&m) {
            return Ok(m.to_string());
        }
        Err(self.err(
            "study.method",
            format!(
                "unknown method `{}`{}; the methods are: {}",
                excerpt(m),
                overrides::suggest(m, METHODS),
                METHODS.join(", ")
            ),
        ))
    }

    /// A count at `key`: `default` when absent, else within `lo..=hi`.
    fn count(
        &self,
        key: &str,
        v: Option<i64>,
        default: usize,
        lo: usize,
        hi: usize,
    ) -> Result<usize, StudyError> {
        match v {
            None => Ok(default),
            Some(n) if n >= lo as i64 && n <= hi as i64 => Ok(n as usize),
            Some(n) => Err(self.err(key, format!("must lie in {lo}..={hi}, not {n}"))),
        }
    }

    /// `[[variable]]` `j`: a parameter, bounds `low < high` (> 0 on a log scale, integers
    /// for an integer variable).
    fn variable(&self, j: usize, v: &VariableSpec) -> Result<Variable, StudyError> {
        let key = |k: &str| format!("variable[{j}].{k}");
        let param = v.param.clone().ok_or_else(|| {
            self.err(
                key("param"),
                "a variable needs `param` (a parameter, `mass_ratio` or `rigidity_ratio`)",
            )
        })?;
        let known = overrides::default_at(&param).is_some_and(|d| !d.is_object())
            || [MASS_RATIO, RIGIDITY_RATIO].contains(&param.as_str());
        if !known {
            let names = overrides::parameter_names();
            let mut all: Vec<&str> = names.iter().map(String::as_str).collect();
            all.extend([MASS_RATIO, RIGIDITY_RATIO]);
            return Err(self.err(
                key("param"),
                overrides::unknown_parameter(&param, true, all),
            ));
        }
        let integer = v.integer.unwrap_or(false);
        let bound = |k: &str, b: &Option<toml::Value>| -> Result<f64, StudyError> {
            let b = b
                .as_ref()
                .ok_or_else(|| self.err(key(k), format!("a variable needs `{k}`")))?;
            let x = match b {
                toml::Value::Integer(i) => *i as f64,
                toml::Value::Float(x) if !integer => *x,
                other => {
                    let what = if integer { "an integer" } else { "a number" };
                    return Err(
                        self.err(key(k), format!("must be {what}, not {}", toml_text(other)))
                    );
                }
            };
            if !x.is_finite() {
                return Err(self.err(key(k), format!("must be finite, not {}", num(x))));
            }
            Ok(x)
        };
        let (low, high) = (bound("low", &v.low)?, bound("high", &v.high)?);
        let scale = v.scale.unwrap_or_default();
        #[rustfmt::skip]
        let rules = [
            (low >= high, key("high"), format!("must exceed low ({}), not {}", num(low), num(high))),
            (scale == Scale::Log && low <= 0.0, key("low"), format!("a log scale needs bounds > 0, not {}", num(low))),
        ];
        self.refuse_first(&rules)?;
        Ok(Variable {
            param,
            low,
            high,
            scale,
            integer,
            start: None,
        })
    }

    /// `[objective]`: `minimize` or `maximize` a variable or a numeric output; under
    /// `[[uncertain]]` an output's `statistic` (mean by default).
    fn objective(
        &self,
        spec: Option<&ObjectiveSpec>,
        variables: &[Variable],
        uncertain: bool,
    ) -> Result<Objective, StudyError> {
        let spec = spec.ok_or_else(|| {
            self.err(
                "objective",
                "an optimization needs an `[objective]`: minimize = \"...\" or maximize = \"...\" (a variable, an output, or m_g, m_v, mass_ratio, rigidity_ratio)",
            )
        })?;
        let (sense, name, key) =
            match (&spec.minimize, &spec.maximize) {
                (Some(n), None) => (Sense::Minimize, n, "objective.minimize"),
                (None, Some(n)) => (Sense::Maximize, n, "objective.maximize"),
                (Some(_), Some(_)) => {
                    return Err(self.err("objective", "give `minimize` or `maximize`, not both"))
                }
                (None, None) => return Err(self.err(
                    "objective",
                    "give `minimize = \"...\"` or `maximize = \"...\"` (a variable, an output, or m_g, m_v, mass_ratio, rigidity_ratio)",
                )),
            };
        let design = DESIGN_QUANTITIES.iter().find(|(n, ..)| n == name);
        let quantity = match (variables.iter().position(|v| v.param == *name), design) {
            (Some(i), _) => Quantity::Variable(i),
            (None, Some((n, ..))) => Quantity::Design(n),
            (None, None) => Quantity::Output(self.numeric_output(key, name, variables)?),
        };
        let statistic = match (&spec.statistic, quantity, uncertain) {
            (Some(_), _, false) => {
                return Err(self.err(
                    "objective.statistic",
                    "a statistic is taken over [[uncertain]] samples; the study has none",
                ))
            }
            (Some(_), Quantity::Variable(_), true) => {
                return Err(self.err(
                    "objective.statistic",
                    "the objective is a design variable, the same in every sample",
                ))
            }
            (Some(_), Quantity::Design(n), true) => {
                return Err(self.err(
                    "objective.statistic",
                    format!("`{n}` is computed from the design's nominal parameters (without the tolerances), one value per design; remove `statistic`"),
                ))
            }
            (Some(s), Quantity::Output(_), true) => Some(self.statistic("objective.statistic", s)?),
            (None, Quantity::Output(_), true) => Some(Statistic::Mean),
            (None, _, _) => None,
        };
        Ok(Objective {
            sense,
            quantity,
            statistic,
        })
    }

    /// A numeric output of the catalogue named `name` at `key`.
    fn numeric_output(
        &self,
        key: &str,
        name: &str,
        variables: &[Variable],
    ) -> Result<&'static Output, StudyError> {
        let o = outputs::find(name).ok_or_else(|| {
            let names = variables
                .iter()
                .map(|v| v.param.as_str())
                .chain(
                    DESIGN_QUANTITIES
                        .iter()
                        .map(|(n, ..)| *n)
                        .filter(|_| !variables.is_empty()),
                )
                .chain(outputs::CATALOG.iter().map(|o| o.name));
            let what = match variables.is_empty() {
                true => "output",
                false => "output or variable",
            };
            self.err(
                key,
                format!(
                    "unknown {what} `{}`{}",
                    excerpt(name),
                    overrides::suggest(name, names)
                ),
            )
        })?;
        if o.flag {
            return Err(self.err(
                key,
                format!("`{name}` is a flag (true/false), not a number to optimize"),
            ));
        }
        Ok(o)
    }

    /// A statistic's name at `key`: `mean`, `sd` or `p<percent>`.
    fn statistic(&self, key: &str, s: &str) -> Result<Statistic, StudyError> {
        Statistic::parse(s).ok_or_else(|| {
            self.err(
                key,
                format!(
                    "unknown statistic `{}`; the statistics are mean, sd and p<percent> (p50, p99, p99.9)",
                    excerpt(s)
                ),
            )
        })
    }

    /// `[[constraint]]` `j`: a numeric output, exactly one bound; under `[[uncertain]]` a
    /// `probability_max` in (0, 1) or a `statistic`.
    fn constraint(
        &self,
        j: usize,
        c: &ConstraintSpec,
        uncertain: bool,
    ) -> Result<Constraint, StudyError> {
        let key = |k: &str| format!("constraint[{j}].{k}");
        let name = c.output.as_deref().ok_or_else(|| {
            self.err(
                key("output"),
                "a constraint needs `output` (a column of the table)",
            )
        })?;
        let output = self.numeric_output(&key("output"), name, &[])?;
        let bounds: Vec<Bound> = [
            c.max.map(Bound::Max),
            c.min.map(Bound::Min),
            c.abs_max.map(Bound::AbsMax),
        ]
        .into_iter()
        .flatten()
        .collect();
        let [bound] = bounds[..] else {
            return Err(self.err(
                format!("constraint[{j}]"),
                format!(
                    "give exactly one bound of max, min, abs_max; it has {}",
                    bounds.len()
                ),
            ));
        };
        let x = bound.limit();
        #[rustfmt::skip]
        let rules = [
            (!x.is_finite(), key(bound.key()), format!("must be a finite number, not {}", num(x))),
            (matches!(bound, Bound::AbsMax(_)) && x < 0.0, key("abs_max"), format!("a bound on a magnitude must be >= 0, not {}", num(x))),
            (c.probability_max.is_some() && !uncertain, key("probability_max"), "a probability is over [[uncertain]] samples; the study has none: add [[uncertain]] quantities and `samples`, or remove it".to_string()),
            (c.statistic.is_some() && !uncertain, key("statistic"), "a statistic is over [[uncertain]] samples; the study has none".to_string()),
            (c.probability_max.is_some() && c.statistic.is_some(), key("statistic"), "give `probability_max` or `statistic`, not both".to_string()),
            (uncertain && c.probability_max.is_none() && c.statistic.is_none(), format!("constraint[{j}]"), "under [[uncertain]] a constraint needs `probability_max` (the largest probability of lying beyond the bound) or a `statistic` the bound applies to (mean, sd, p99)".to_string()),
        ];
        self.refuse_first(&rules)?;
        if let Some(p) = c.probability_max {
            if !(p > 0.0 && p < 1.0) {
                return Err(self.err(
                    key("probability_max"),
                    format!("must lie strictly between 0 and 1, not {}", num(p)),
                ));
            }
        }
        let statistic = match &c.statistic {
            Some(s) => Some(self.statistic(&key("statistic"), s)?),
            None => None,
        };
        Ok(Constraint {
            output,
            bound,
            probability_max: c.probability_max,
            statistic,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::testing::{key_of, plan, refused};

    /// The shortest-guideway problem: one variable, a deterministic constraint.
    const SHORTEST: &str = "[study]\ndesign = \"optimize\"\nmax_evaluations = 30\n\
        [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
        [objective]\nminimize = \"l_g\"\n\
        [[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 25.0\n";

    /// A variable over a designer's input (`m_v`, `theta_e_deg`): the box's corners and a
    /// proposed design set the field; an uncertain quantity about it in the same key is taken
    /// about the design, in the other spelling it is a conflict.
    #[test]
    fn variables_over_a_designers_inputs() {
        let text = "[study]\ndesign = \"optimize\"\nmax_evaluations = 30\n\
            [base]\nm_v = 1500\n\
            [[variable]]\nparam = \"m_v\"\nlow = 1400.0\nhigh = 1800.0\n\
            [[variable]]\nparam = \"theta_e_deg\"\nlow = 20.0\nhigh = 40.0\n\
            [objective]\nminimize = \"m_v\"\n\
            [[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 25.0\n";
        let p = plan(text).unwrap();
        let o = p.optimization.as_ref().unwrap();
        // [base]'s 1500 kg is the start: (1500 - 1400) / 400 = 0.25 of the box.
        assert_eq!(o.variables[0].start_unit(), 0.25);
        let corners: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.rho_v_a_v, x.params.theta_e))
            .collect();
        assert_eq!(
            corners,
            [
                (1400.0 / 4.0, 20f64.to_radians()),
                (1800.0 / 4.0, 40f64.to_radians())
            ]
        );
        let d = p.design(&[1600.0, 30.0], None, 0).unwrap().unwrap();
        assert_eq!(d.points[0].params.rho_v_a_v, 400.0);
        assert_eq!(d.points[0].params.theta_e, 30f64.to_radians());
        let uncertain = |param: &str| {
            format!("{text}statistic = \"mean\"\n[[uncertain]]\nparam = \"{param}\"\ntolerance = 0.01\n").replace(
                "max_evaluations = 30\n",
                "max_evaluations = 30\nsamples = 4\n",
            )
        };
        let p = plan(&uncertain("m_v")).unwrap();
        assert!(p.sampling.unwrap().uncertain[0].about_design);
        let (key, reason) = key_of(plan(&uncertain("rho_v_a_v")).unwrap_err());
        assert_eq!(key, "uncertain[0].param");
        assert!(reason.contains("`rho_v_a_v` is set by"), "{reason}");
    }

    #[test]
    fn an_optimization_checks_into_its_problem_and_the_box_corners() {
        let p = plan(SHORTEST).unwrap();
        let o = p.optimization.as_ref().unwrap();
        assert_eq!(
            (o.method.as_str(), o.max_evaluations, o.batch),
            ("cobyla", 30, 1)
        );
        assert_eq!(o.variables[0].text(), "l_g in [4, 14]");
        assert_eq!(o.variables[0].start_unit(), 0.5);
        let from_base = plan(&format!("{SHORTEST}[base]\nl_g = 6.5\n")).unwrap();
        assert_eq!(
            from_base.optimization.unwrap().variables[0].start_unit(),
            0.25
        );
        assert_eq!(o.objective.text(&o.variables), "minimize l_g");
        assert_eq!(o.constraints[0].text(), "|theta_dot_deg| <= 25");
        // The corners: all low, all high.
        let l: Vec<f64> = p.points.iter().map(|x| x.params.l_g).collect();
        assert_eq!(l, [4.0, 14.0]);
        assert!(p.columns.iter().any(|c| c.name == "theta_dot_deg"));
        // A design: its one launch, the optimization's resume identity.
        let d = p.design(&[9.25], None, 7).unwrap().unwrap();
        assert_eq!(d.len(), 1);
        assert_eq!((d.points[0].params.l_g, d.points[0].index), (9.25, 7));
        assert_eq!(d.resume_sha256, p.resume_sha256);
        // The bounds and the budget are not in the resume identity; [base] is.
        let wider = plan(&SHORTEST.replace("high = 14.0", "high = 16.0")).unwrap();
        assert_eq!(wider.resume_sha256, p.resume_sha256);
        let other = plan(&format!("{SHORTEST}[base]\nd = 3.5\n")).unwrap();
        assert_ne!(other.resume_sha256, p.resume_sha256);
        // Without [[uncertain]] the seed is the search's (ego's) alone: accepted, kept in the
        // problem, and neither a sampled design nor in the resume identity.
        let seeded = plan(&SHORTEST.replace("[study]\n", "[study]\nseed = 9\n")).unwrap();
        assert_eq!(seeded.optimization.as_ref().unwrap().seed, 9);
        assert!(seeded.sampling.is_none());
        assert_eq!(seeded.resume_sha256, p.resume_sha256);
    }

    #[test]
    fn a_bound_that_breaks_its_own_rule_is_refused_and_one_between_parameters_is_a_row() {
        // l_g = -1: "a length must be > 0", whatever else the design is.
        let (key, reason) = key_of(plan(&SHORTEST.replace("low = 4.0", "low = -1.0")).unwrap_err());
        assert_eq!(key, "variable[0].low");
        assert!(
            reason.contains("`l_g` = -1: a length must be > 0"),
            "{reason}"
        );
        let (key, _) = key_of(
            plan(
                &SHORTEST
                    .replace("high = 14.0", "high = -1.0")
                    .replace("low = 4.0", "low = -2.0"),
            )
            .unwrap_err(),
        );
        assert_eq!(key, "variable[0].low");
        // l_g = 3 breaks zeta_r + d < l_g (3.8 with Table 1), a rule between parameters:
        // the corner is a recorded invalid row, the rest of the box is searched.
        let p = plan(&SHORTEST.replace("low = 4.0", "low = 3.0")).unwrap();
        assert_eq!(
            p.points[0].invalid.as_ref().map(|e| e.field),
            Some("zeta_r")
        );
    }

    #[test]
    fn under_uncertainty_each_design_runs_the_same_inner_samples() {
        let text = format!(
            "{}probability_max = 0.01\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.05\n",
            SHORTEST.replace("[study]\n", "[study]\nseed = 3\nsamples = 300\n")
        );
        let p = plan(&text).unwrap();
        let o = p.optimization.as_ref().unwrap();
        assert_eq!(o.constraints[0].text(), "P(|theta_dot_deg| > 25) <= 0.01");
        let (a, b) = (
            p.design(&[6.0], None, 0).unwrap().unwrap(),
            p.design(&[11.0], None, 8).unwrap().unwrap(),
        );
        assert_eq!((a.len(), b.len()), (300, 300));
        for (x, y) in a.points.iter().zip(&b.points) {
            assert_eq!(x.params.p_max, y.params.p_max, "common random numbers");
            assert_eq!((x.params.l_g, y.params.l_g), (6.0, 11.0));
        }
        assert_eq!(b.points[0].index, 8);
        let few = plan(&text.replace("samples = 300", "samples = 298")).unwrap_err();
        assert!(
            format!("{few}").contains("needs at least 299 inner samples"),
            "{few}"
        );
    }

    #[test]
    fn a_variable_that_is_uncertain_keeps_its_tolerance_about_the_design() {
        // d: uniform +-2 mm about Table 1's 3.7 m (a spread in metres: added); rho_g_a_g:
        // +-2 % (a fraction: multiplied). At the design (d, rho) = (3.2, 60) every sample is
        // moved by its own deviation from the nominal value, the same draws at every design.
        let text = format!(
            "{}probability_max = 0.01\n\
             [[variable]]\nparam = \"d\"\nlow = 3.0\nhigh = 3.9\n\
             [[variable]]\nparam = \"rho_g_a_g\"\nlow = 50.0\nhigh = 300.0\n\
             [[uncertain]]\nparam = \"d\"\ndistribution = \"uniform\"\nlow = 3.698\nhigh = 3.702\n\
             [[uncertain]]\nparam = \"rho_g_a_g\"\ntolerance = 0.02\n\
             [[uncertain]]\nparam = \"p_max\"\ntolerance = 0.05\n",
            SHORTEST.replace("[study]\n", "[study]\nsamples = 300\n")
        );
        let p = plan(&text).unwrap();
        let sm = p.sampling.as_ref().unwrap();
        let flags: Vec<(bool, bool)> = sm
            .uncertain
            .iter()
            .map(|u| (u.about_design, u.relative))
            .collect();
        assert_eq!(flags, [(true, false), (true, true), (false, true)]);
        let nominal = p.design(&[9.0, 3.7, 150.0], None, 0).unwrap().unwrap();
        let moved = p.design(&[9.0, 3.2, 60.0], None, 0).unwrap().unwrap();
        for (a, b) in nominal.points.iter().zip(&moved.points) {
            // Within rounding of one addition / one multiplication and division (ulps of
            // the values: 1e-15 relative).
            let (dd, dr) = (
                b.params.d - (3.2 + (a.params.d - 3.7)),
                b.params.rho_g_a_g - 60.0 * a.params.rho_g_a_g / 150.0,
            );
            assert!(dd.abs() < 1e-14 && dr.abs() < 1e-13, "d {dd:e}, rho {dr:e}");
            assert!((3.698..=3.702).contains(&a.params.d), "{}", a.params.d);
            assert_eq!(
                a.params.p_max, b.params.p_max,
                "not a variable: the same draw"
            );
        }
        // The nominal parameters: the variables, no tolerance.
        let n = p.nominal(&[9.0, 3.2, 60.0]).unwrap().unwrap();
        assert_eq!(
            (n.l_g, n.d, n.rho_g_a_g, n.p_max),
            (9.0, 3.2, 60.0, 70_000.0)
        );
        // Outside an optimization an axis and an uncertain quantity on one field still clash.
        let (key, why) = refused(
            "[study]\ndesign = \"monte_carlo\"\nsamples = 4\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n[[uncertain]]\nparam = \"d\"\ntolerance = 0.01\n",
        );
        assert_eq!(key, "uncertain[0].param");
        assert!(why.contains("either an axis or uncertain"), "{why}");
    }

    #[test]
    fn a_design_quantity_is_an_objective_read_from_the_nominal_design() {
        let text = SHORTEST.replace("minimize = \"l_g\"", "minimize = \"m_g\"");
        let p = plan(&text).unwrap();
        let o = p.optimization.as_ref().unwrap();
        assert_eq!(o.objective.quantity, Quantity::Design("m_g"));
        assert_eq!(o.objective.text(&o.variables), "minimize m_g");
        // m_g = rho_g_a_g l_g = 150 kg/m x 9 m (Table 1's rail at 9 m).
        let n = p.nominal(&[9.0]).unwrap().unwrap();
        assert_eq!(o.objective.quantity.of_design(&n), Some(1350.0));
        let under = "[study]\ndesign = \"optimize\"\nsamples = 10\n\
            [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
            [objective]\nminimize = \"m_g\"\nstatistic = \"mean\"\n\
            [[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 25.0\n\
            [[uncertain]]\nparam = \"p_max\"\ntolerance = 0.05\n";
        let (key, why) = refused(under);
        assert_eq!(key, "objective.statistic");
        assert!(why.contains("nominal parameters"), "{why}");
    }

    #[test]
    fn bad_input_names_the_key_and_the_rule() {
        let opt = |s: &str| format!("[study]\ndesign = \"optimize\"\n{s}");
        let var = "[[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n";
        let obj = "[objective]\nminimize = \"l_g\"\n";
        #[rustfmt::skip]
        let cases: Vec<(String, &str, &str)> = vec![
            (opt(obj), "variable", "at least one"),
            (opt(var), "objective", "needs an `[objective]`"),
            (opt(&format!("{var}[objective]\nminimize = \"theta_dot_dg\"\n")), "objective.minimize", "did you mean `theta_dot_deg`?"),
            (opt(&format!("{var}[objective]\nminimize = \"contact_pulled\"\n")), "objective.minimize", "a flag"),
            (opt(&format!("{var}[objective]\nminimize = \"l_g\"\nmaximize = \"l_g\"\n")), "objective", "not both"),
            (opt(&format!("[[variable]]\nparam = \"l_g\"\nlow = 14.0\nhigh = 4.0\n{obj}")), "variable[0].high", "must exceed low (14)"),
            (opt(&format!("[[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 4.0\n{obj}")), "variable[0].high", "must exceed low"),
            (opt(&format!("[[variable]]\nparam = \"l_g\"\nhigh = 4.0\n{obj}")), "variable[0].low", "needs `low`"),
            (opt(&format!("[[variable]]\nparam = \"l_gg\"\nlow = 4.0\nhigh = 14.0\n{obj}")), "variable[0].param", "did you mean `l_g`?"),
            (opt(&format!("[[variable]]\nparam = \"l_g\"\nlow = 0.0\nhigh = 4.0\nscale = \"log\"\n{obj}")), "variable[0].low", "bounds > 0"),
            (opt(&format!("{var}{var}{obj}")), "variable[1].param", "variable[0] already"),
            (opt(&format!("{var}[[variable]]\nparam = \"zeta_f\"\nlow = 1.0\nhigh = 2.0\n{obj}")), "variable[1].param", "zeta_f is always derived"),
            (opt(&format!("{var}{obj}[[constraint]]\noutput = \"theta_dot_deg\"\n")), "constraint[0]", "exactly one bound"),
            (opt(&format!("{var}{obj}[[constraint]]\noutput = \"theta_dotdeg\"\nmax = 1.0\n")), "constraint[0].output", "did you mean `theta_dot_deg`?"),
            (opt(&format!("{var}{obj}[[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = -1.0\n")), "constraint[0].abs_max", ">= 0"),
            (opt(&format!("{var}{obj}[[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 25.0\nprobability_max = 0.001\n")), "constraint[0].probability_max", "the study has none"),
            (opt(&format!("{var}[objective]\nminimize = \"theta_dot_deg\"\nstatistic = \"sd\"\n")), "objective.statistic", "the study has none"),
            (opt(&format!("method = \"simplex\"\n{var}{obj}")), "study.method", "the methods are: cobyla, ego"),
            (opt(&format!("max_evaluations = 1\n{var}{obj}")), "study.max_evaluations", "2..=10000"),
            (opt(&format!("batch = 0\n{var}{obj}")), "study.batch", "1..=64"),
            (opt(&format!("samples = 10\n{var}{obj}")), "study.samples", "the study has none"),
            (opt(&format!("{var}{obj}[[axis]]\nparam = \"d\"\nvalues = [3.0]\n")), "axis", "searches its `[[variable]]`s"),
            (opt(&format!("{var}{obj}[base]\nl_g = 18.0\n")), "base.l_g", "within variable[0]'s bounds"),
            (format!("{var}{obj}"), "variable", "applies to optimization studies"),
            ("[study]\nmethod = \"cobyla\"\n".into(), "study.method", "applies to optimization studies"),
        ];
        for (text, key, part) in cases {
            let (k, reason) = refused(&text);
            assert!(
                k == key && reason.contains(part),
                "got `{k}`: {reason}\nexpected `{key}`: ...{part}...\n{text}"
            );
        }
    }

    #[test]
    fn statistics_parse_and_compute() {
        assert_eq!(Statistic::parse("p99.9"), Some(Statistic::Percentile(99.9)));
        assert_eq!(Statistic::parse("p101"), None);
        assert_eq!(Statistic::parse("median"), None);
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(Statistic::Mean.of(&v), 2.5);
        // sd with n - 1: sqrt(((1.5^2 + 0.5^2) * 2) / 3) = sqrt(5/3).
        assert_eq!(Statistic::Sd.of(&v), (5.0f64 / 3.0).sqrt());
        // Type 7: h = 3 * 0.5 = 1.5, between 2 and 3.
        assert_eq!(Statistic::Percentile(50.0).of(&v), 2.5);
        assert_eq!(Bound::AbsMax(25.0).excess(-30.0), 5.0);
        assert_eq!(Bound::Min(2.0).excess(3.0), -1.0);
    }

    /// The one-sided 95 % Clopper-Pearson upper bound u solves P(Bin(n, u) <= k) = 0.05. With
    /// no exceedance u = 1 - 0.05^(1/n): within 0.001 from n = ln 0.05 / ln 0.999 = 2994.2 on
    /// (u = 0.00099974 at 2995, 0.00100008 at 2994). Of 200 samples: u = 0.04518 for k = 4,
    /// 0.05184 for k = 5 (bisection on the binomial CDF), so at most 4 may exceed p = 0.05.
    #[test]
    fn probability_constraints_hold_on_the_upper_confidence_bound() {
        assert_eq!(min_samples(1e-3), 2995);
        assert_eq!(allowed_exceedances(1e-3, 2994), None);
        assert_eq!(allowed_exceedances(1e-3, 2995), Some(0));
        assert_eq!(allowed_exceedances(0.05, 200), Some(4));
    }
}
