//! Sampled designs (issue 11): `[study] design`, `samples`, `seed`, the `[[uncertain]]`
//! quantities and the `[limits]`, checked and turned into a [`Sampling`] -- the rows of
//! uncertain values that [`super::Plan`] runs at every grid point.
//!
//! The sample set is a function of (study, seed) alone: row `r`'s value of uncertain quantity
//! `j` is the quantile, under `j`'s distribution, of a uniform number that depends only on
//! (seed, r, j) for Monte Carlo and Sobol' (and on N for the Latin hypercube), never on the
//! thread count or the order of work (`tipoff_stats`). The same rows run at every grid point
//! (common random numbers): a difference between two grid points is the design's, not the
//! samples'. Monte Carlo, Sobol' and Saltelli rows are extendable: raising `samples` keeps
//! every earlier row, so a rerun resumes them by key; a Latin hypercube of another size is
//! another set (its strata change).

use serde::Deserialize;

use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides;
use crate::text::{excerpt, num};
use tipoff_stats::{self as sample, Distribution, DistributionError};

use super::{Builder, MASS_RATIO, RIGIDITY_RATIO, ZETA_F_DERIVED};

/// How the points of a study are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignKind {
    /// The axes' grid, one launch per point (default).
    #[default]
    Grid,
    /// Independent pseudo-random samples (ChaCha8 streams per quantity).
    MonteCarlo,
    /// A Latin hypercube: each quantity's N strata hold one sample each.
    Lhs,
    /// Owen-scrambled Sobol' points (quasi-random, lower-discrepancy than Monte Carlo).
    Sobol,
    /// Saltelli's scheme for Sobol' indices: N base samples, N (k + 2) launches.
    Saltelli,
}

impl DesignKind {
    /// Every design, in the order messages list them.
    pub const ALL: [DesignKind; 5] = [
        DesignKind::Grid,
        DesignKind::MonteCarlo,
        DesignKind::Lhs,
        DesignKind::Sobol,
        DesignKind::Saltelli,
    ];

    /// The study-file name.
    pub fn as_str(self) -> &'static str {
        match self {
            DesignKind::Grid => "grid",
            DesignKind::MonteCarlo => "monte_carlo",
            DesignKind::Lhs => "lhs",
            DesignKind::Sobol => "sobol",
            DesignKind::Saltelli => "saltelli",
        }
    }

    /// Whether raising `samples` keeps the earlier rows.
    pub fn extendable(self) -> bool {
        !matches!(self, DesignKind::Lhs)
    }
}

/// What an uncertain quantity sets.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// A real-valued `Params` field (dotted).
    Field(String),
    /// `M_r`: sets `rho_g_a_g = m_v / (M_r l_g)` from the point's own `m_v`, `l_g`.
    MassRatio,
    /// `R_r`: sets `e_g_i_g = e_v_i_v / R_r`.
    RigidityRatio,
}

/// One `[[uncertain]]` quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertain {
    /// The name the study gives (`param`): a `Params` field, `mass_ratio` or `rigidity_ratio`;
    /// the column of the sampled values.
    pub param: String,
    /// What it sets.
    pub target: Target,
    /// Its distribution (checked).
    pub distribution: Distribution,
    /// The value `[base]` (or Table 1) gives, the default centre of the distribution.
    pub nominal: f64,
    /// How it was given, for `sweep check` and the metadata (`normal(mean = 70000, sd = 1750)`).
    pub spec: String,
}

/// One `[limits]` entry: the values of an output the flight control takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The output.
    pub output: &'static Output,
    /// Exceeded when the value is below.
    pub min: Option<f64>,
    /// Exceeded when the value is above.
    pub max: Option<f64>,
    /// Exceeded when the magnitude is above.
    pub abs_max: Option<f64>,
}

impl Limit {
    /// Whether `x` lies beyond the limit (strictly: a value on the bound is inside).
    pub fn exceeded(&self, x: f64) -> bool {
        self.min.is_some_and(|m| x < m)
            || self.max.is_some_and(|m| x > m)
            || self.abs_max.is_some_and(|m| x.abs() > m)
    }

    /// `|theta_dot_deg| > 30`, `theta_deg < -5 or theta_deg > 5`: the event counted.
    pub fn text(&self) -> String {
        let n = self.output.name;
        let mut parts = Vec::new();
        if let Some(m) = self.abs_max {
            parts.push(format!("|{n}| > {}", num(m)));
        }
        if let Some(m) = self.min {
            parts.push(format!("{n} < {}", num(m)));
        }
        if let Some(m) = self.max {
            parts.push(format!("{n} > {}", num(m)));
        }
        parts.join(" or ")
    }
}

/// A checked sampled design: the uncertain quantities and how their rows are drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampling {
    /// The design (never [`DesignKind::Grid`]).
    pub kind: DesignKind,
    /// `[study] samples`: N, the base sample count.
    pub samples: usize,
    /// `[study] seed`.
    pub seed: u64,
    /// The uncertain quantities, in file order (their index is the stream / dimension).
    pub uncertain: Vec<Uncertain>,
    /// The `[limits]`, in output-name order.
    pub limits: Vec<Limit>,
}

impl Sampling {
    /// Launches per grid point: N, or N (k + 2) for Saltelli.
    pub fn rows(&self) -> usize {
        match self.kind {
            DesignKind::Saltelli => self.samples * (self.uncertain.len() + 2),
            _ => self.samples,
        }
    }

    /// The uncertain values of row `r`, in [`Sampling::uncertain`] order.
    pub fn values(&self, r: usize) -> Vec<f64> {
        let k = self.uncertain.len();
        let u: Vec<f64> = match self.kind {
            DesignKind::Grid => unreachable!("a sampled design"),
            DesignKind::MonteCarlo => (0..k)
                .map(|j| sample::monte_carlo_u(self.seed, r as u64, j as u32))
                .collect(),
            DesignKind::Sobol => (0..k)
                .map(|j| sample::sobol_u(self.seed, r as u64, j as u32))
                .collect(),
            DesignKind::Lhs => (0..k)
                .map(|j| sample::lhs_u(self.seed, self.samples as u64, r as u64, j as u32))
                .collect(),
            DesignKind::Saltelli => sample::saltelli_u(self.seed, r as u64, k as u32).1,
        };
        self.uncertain
            .iter()
            .zip(u)
            .map(|(q, u)| q.distribution.quantile(u))
            .collect()
    }

    /// `p_max = 70123.4, theta_e = 0.5012`: the uncertain quantities' values in `p`, as
    /// `sweep check --list` shows a sampled point.
    pub fn values_text(&self, p: &tipoff::Params) -> String {
        let json = overrides::to_json(p);
        let value = |q: &Uncertain| match &q.target {
            Target::MassRatio => p.mass_ratio(),
            Target::RigidityRatio => p.rigidity_ratio(),
            Target::Field(f) if f == "d_r" => p.d_r(),
            Target::Field(f) if f == "j" => p.j(),
            Target::Field(f) => f
                .split('.')
                .try_fold(&json, |node, seg| node.get(seg))
                .and_then(|v| v.as_f64())
                .or_else(|| overrides::default_at(f).and_then(|v| v.as_f64()))
                .unwrap_or(f64::NAN),
        };
        self.uncertain
            .iter()
            .map(|q| format!("{} = {}", q.param, num(value(q))))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The role of row `r` in Saltelli's scheme: `A`, `AB<j>` (1-based, A with quantity j's
    /// column from B) or `B`; `None` for the other designs.
    pub fn saltelli_role(&self, r: usize) -> Option<String> {
        if self.kind != DesignKind::Saltelli {
            return None;
        }
        let k = self.uncertain.len();
        Some(match r % (k + 2) {
            0 => "A".into(),
            m if m == k + 1 => "B".into(),
            m => format!("AB{m}"),
        })
    }
}

/// `[study]`'s design keys, as the file gives them.
pub(super) struct DesignSpec<'a> {
    pub design: Option<&'a str>,
    pub samples: Option<i64>,
    pub seed: Option<u64>,
}

/// One `[[uncertain]]` table as the file gives it.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct UncertainSpec {
    param: Option<String>,
    distribution: Option<String>,
    mean: Option<f64>,
    sd: Option<f64>,
    low: Option<f64>,
    high: Option<f64>,
    mode: Option<f64>,
    tolerance: Option<f64>,
}

/// The distributions by study-file name.
const DISTRIBUTIONS: [&str; 5] = [
    "normal",
    "truncated_normal",
    "uniform",
    "lognormal",
    "triangular",
];

impl Builder<'_> {
    /// The design of `[study]`, `[[uncertain]]` and `[limits]`: `None` for a grid study
    /// (which must then have no uncertain quantities, limits, samples or seed).
    pub(super) fn sampling(
        &self,
        spec: DesignSpec<'_>,
        uncertain: &[UncertainSpec],
        limits: &toml::Table,
        base: &tipoff::Params,
        columns: &[&'static Output],
    ) -> Result<Option<Sampling>, StudyError> {
        let kind = self.design_kind(spec.design)?;
        if kind == DesignKind::Grid {
            #[rustfmt::skip]
            let rules = [
                (spec.samples.is_some(), "study.samples".to_string(), "applies to sampled designs; set `design` (monte_carlo, lhs, sobol, saltelli) or remove it"),
                (spec.seed.is_some(), "study.seed".to_string(), "applies to sampled designs; set `design` (monte_carlo, lhs, sobol, saltelli) or remove it"),
                (!uncertain.is_empty(), "uncertain[0]".to_string(), "uncertain quantities need a sampled design: set `design` in [study] (monte_carlo, lhs, sobol, saltelli)"),
                (!limits.is_empty(), "limits".to_string(), "limits are exceedance probabilities of a sampled design: set `design` in [study] (monte_carlo, lhs, sobol, saltelli)"),
            ];
            self.refuse_first(&rules)?;
            return Ok(None);
        }
        let samples = match spec.samples {
            None => {
                return Err(self.err(
                    "study.samples",
                    format!(
                        "design = \"{}\" needs `samples` (the base sample count N)",
                        kind.as_str()
                    ),
                ))
            }
            Some(n) if n < 1 => {
                return Err(self.err("study.samples", format!("must be at least 1, not {n}")))
            }
            Some(n) => n as usize,
        };
        let uncertain = uncertain
            .iter()
            .enumerate()
            .map(|(j, u)| self.uncertain(j, u, base))
            .collect::<Result<Vec<_>, _>>()?;
        self.uncertain_rules(kind, &uncertain)?;
        self.sobol_capacity(kind, samples, uncertain.len())?;
        let limits = self.limits(limits, columns)?;
        Ok(Some(Sampling {
            kind,
            samples,
            seed: spec.seed.unwrap_or(DEFAULT_SEED),
            uncertain,
            limits,
        }))
    }

    /// `[study] design`: one of [`DesignKind::ALL`].
    fn design_kind(&self, design: Option<&str>) -> Result<DesignKind, StudyError> {
        let Some(d) = design else {
            return Ok(DesignKind::Grid);
        };
        let names = DesignKind::ALL.map(DesignKind::as_str);
        DesignKind::ALL
            .into_iter()
            .find(|k| k.as_str() == d)
            .ok_or_else(|| {
                self.err(
                    "study.design",
                    format!(
                        "unknown design `{}`{}; the designs are: {}",
                        excerpt(d),
                        overrides::suggest(d, names),
                        names.join(", ")
                    ),
                )
            })
    }

    /// The Sobol' sequence holds [`sample::SOBOL_MAX_POINTS`] points of at most
    /// [`sample::SOBOL_MAX_DIMENSIONS`] dimensions (Saltelli uses 2k).
    fn sobol_capacity(&self, kind: DesignKind, n: usize, k: usize) -> Result<(), StudyError> {
        let dims = match kind {
            DesignKind::Sobol => k,
            DesignKind::Saltelli => 2 * k,
            _ => return Ok(()),
        };
        if n as u64 > sample::SOBOL_MAX_POINTS {
            return Err(self.err(
                "study.samples",
                format!(
                    "design = \"{}\" draws from a Sobol' sequence of {} points; {n} is more",
                    kind.as_str(),
                    sample::SOBOL_MAX_POINTS
                ),
            ));
        }
        if dims as u64 > u64::from(sample::SOBOL_MAX_DIMENSIONS) {
            return Err(self.err("uncertain", format!("design = \"{}\" needs {dims} Sobol' dimensions for {k} quantities; the sequence has {}", kind.as_str(), sample::SOBOL_MAX_DIMENSIONS)));
        }
        Ok(())
    }

    /// Rules over all the uncertain quantities: at least one (two for Saltelli), none twice.
    fn uncertain_rules(&self, kind: DesignKind, u: &[Uncertain]) -> Result<(), StudyError> {
        let need = if kind == DesignKind::Saltelli { 2 } else { 1 };
        if u.len() < need {
            return Err(self.err(
                "uncertain",
                format!(
                    "design = \"{}\" needs at least {need} `[[uncertain]]` quantit{}, the study has {}",
                    kind.as_str(),
                    if need == 1 { "y" } else { "ies" },
                    u.len()
                ),
            ));
        }
        for (j, q) in u.iter().enumerate() {
            if let Some(i) = u[..j].iter().position(|p| p.param == q.param) {
                return Err(self.err(
                    format!("uncertain[{j}].param"),
                    format!("`{}` is uncertain[{i}] already", q.param),
                ));
            }
        }
        let sets = |t: &Target| u.iter().any(|q| q.target == *t);
        let field = |f: &str| Target::Field(f.to_string());
        for (ratio, f) in [
            (Target::MassRatio, "rho_g_a_g"),
            (Target::RigidityRatio, "e_g_i_g"),
        ] {
            if sets(&ratio) && sets(&field(f)) {
                let j = u.iter().position(|q| q.target == field(f)).expect("found");
                return Err(self.err(
                    format!("uncertain[{j}].param"),
                    format!("`{f}` is set by the uncertain ratio; sample one of the two"),
                ));
            }
        }
        Ok(())
    }

    /// One `[[uncertain]]` at index `j`: what it sets, its nominal value and distribution.
    fn uncertain(
        &self,
        j: usize,
        spec: &UncertainSpec,
        base: &tipoff::Params,
    ) -> Result<Uncertain, StudyError> {
        let key = |k: &str| format!("uncertain[{j}].{k}");
        let param = spec.param.clone().ok_or_else(|| {
            self.err(
                key("param"),
                "an uncertain quantity needs `param` (a real-valued parameter, `mass_ratio` or `rigidity_ratio`)",
            )
        })?;
        let (target, nominal) = self.uncertain_target(&key("param"), &param, base)?;
        let distribution = self.distribution(j, spec, nominal)?;
        let spec_text = distribution_text(&distribution);
        Ok(Uncertain {
            param,
            target,
            distribution,
            nominal,
            spec: spec_text,
        })
    }

    /// What `param` sets and the value `base` gives it: a real-valued field, or a ratio.
    fn uncertain_target(
        &self,
        key: &str,
        param: &str,
        base: &tipoff::Params,
    ) -> Result<(Target, f64), StudyError> {
        match param {
            MASS_RATIO => return Ok((Target::MassRatio, base.mass_ratio())),
            RIGIDITY_RATIO => {
                if base.rigid_guideway {
                    return Err(self.err(key, "the guideway is truly rigid (rigid_guideway = true), so e_g_i_g and the rigidity ratio have no effect"));
                }
                return Ok((Target::RigidityRatio, base.rigidity_ratio()));
            }
            "zeta_f" => return Err(self.err(key, ZETA_F_DERIVED)),
            "d_r" => return Ok((Target::Field(param.into()), base.d_r())),
            "j" => return Ok((Target::Field(param.into()), base.j())),
            _ => {}
        }
        match overrides::default_at(param) {
            Some(v) if v.is_f64() => {
                // Optional fields (`thrust_scale`, `heading`) are absent from the JSON at
                // their defaults: then the default is the nominal value.
                let x = overrides::to_json(base);
                let value = param
                    .split('.')
                    .try_fold(&x, |node, seg| node.get(seg))
                    .and_then(|v| v.as_f64())
                    .or(v.as_f64())
                    .expect("a float field of Params");
                Ok((Target::Field(param.into()), value))
            }
            Some(v) if !v.is_object() => Err(self.err(
                key,
                format!("`{param}` is not a real number ({v}); only real-valued parameters can be uncertain (vary the others on an axis)"),
            )),
            _ => {
                let names = overrides::parameter_names();
                let mut all: Vec<&str> = names.iter().map(String::as_str).collect();
                all.extend([MASS_RATIO, RIGIDITY_RATIO]);
                Err(self.err(
                    key,
                    format!(
                        "unknown parameter `{}`{}",
                        excerpt(param),
                        overrides::suggest(param, all)
                    ),
                ))
            }
        }
    }

    /// The distribution of `[[uncertain]]` `j`, centred by default on `nominal`.
    fn distribution(
        &self,
        j: usize,
        s: &UncertainSpec,
        nominal: f64,
    ) -> Result<Distribution, StudyError> {
        let key = |k: &str| format!("uncertain[{j}].{k}");
        let name = match (&s.distribution, s.tolerance) {
            (Some(d), _) => d.as_str(),
            (None, Some(_)) => "uniform",
            (None, None) => {
                return Err(self.err(
                    key("distribution"),
                    format!("needs a `distribution` ({}) or a `tolerance` (uniform +- that fraction of the nominal value)", DISTRIBUTIONS.join(", ")),
                ))
            }
        };
        if !DISTRIBUTIONS.contains(&name) {
            return Err(self.err(
                key("distribution"),
                format!(
                    "unknown distribution `{}`{}; the distributions are: {}",
                    excerpt(name),
                    overrides::suggest(name, DISTRIBUTIONS),
                    DISTRIBUTIONS.join(", ")
                ),
            ));
        }
        // Which keys each distribution takes; any other given is an error.
        let allowed: &[&str] = match name {
            "normal" | "lognormal" => &["mean", "sd"],
            "truncated_normal" => &["mean", "sd", "low", "high"],
            "uniform" => &["low", "high", "tolerance", "mean"],
            "triangular" => &["low", "mode", "high"],
            _ => unreachable!("checked above"),
        };
        let given = [
            ("mean", s.mean),
            ("sd", s.sd),
            ("low", s.low),
            ("high", s.high),
            ("mode", s.mode),
            ("tolerance", s.tolerance),
        ];
        for (k, v) in given {
            let Some(v) = v else { continue };
            if !allowed.contains(&k) {
                return Err(self.err(
                    key(k),
                    format!(
                        "`{k}` does not apply to a {name} distribution (it takes {})",
                        allowed.join(", ")
                    ),
                ));
            }
            if !v.is_finite() {
                return Err(self.err(key(k), format!("must be a finite number, not {}", num(v))));
            }
        }
        let need = |k: &str, v: Option<f64>| {
            v.ok_or_else(|| self.err(key(k), format!("a {name} distribution needs `{k}`")))
        };
        let mean = s.mean.unwrap_or(nominal);
        let d = match name {
            "normal" => Distribution::normal(mean, need("sd", s.sd)?),
            "lognormal" => Distribution::lognormal(mean, need("sd", s.sd)?),
            "truncated_normal" => Distribution::truncated_normal(
                mean,
                need("sd", s.sd)?,
                need("low", s.low)?,
                need("high", s.high)?,
            ),
            "triangular" => Distribution::triangular(
                need("low", s.low)?,
                s.mode.unwrap_or(nominal),
                need("high", s.high)?,
            ),
            _ => self.uniform(j, s, nominal)?,
        };
        d.map_err(|e: DistributionError| {
            self.err(
                key(e.field),
                format!("{} ({} = {})", e.rule, e.field, num(e.value)),
            )
        })
    }

    /// A uniform distribution: `low`, `high`, or `tolerance` around `mean` (default: nominal).
    fn uniform(
        &self,
        j: usize,
        s: &UncertainSpec,
        nominal: f64,
    ) -> Result<Result<Distribution, DistributionError>, StudyError> {
        let key = |k: &str| format!("uncertain[{j}].{k}");
        match (s.tolerance, s.low, s.high) {
            (Some(t), None, None) => {
                let centre = s.mean.unwrap_or(nominal);
                if t <= 0.0 {
                    return Err(self.err(
                        key("tolerance"),
                        format!(
                            "must be > 0 (a fraction of the nominal value: 0.05 is +- 5 %), not {}",
                            num(t)
                        ),
                    ));
                }
                if centre == 0.0 {
                    return Err(self.err(key("tolerance"), "a relative tolerance of a quantity whose nominal value is 0 is no range; give `low` and `high`"));
                }
                let half = t * centre.abs();
                Ok(Distribution::uniform(centre - half, centre + half))
            }
            (Some(_), _, _) => Err(self.err(
                key("tolerance"),
                "give `tolerance` or `low` and `high`, not both",
            )),
            (None, Some(low), Some(high)) => {
                if s.mean.is_some() {
                    return Err(self.err(key("mean"), "a uniform distribution on `low`..`high` has its mean at their midpoint; `mean` goes with `tolerance` only"));
                }
                Ok(Distribution::uniform(low, high))
            }
            (None, None, _) => Err(self.err(
                key("low"),
                "a uniform distribution needs `low` and `high`, or `tolerance`",
            )),
            (None, Some(_), None) => Err(self.err(
                key("high"),
                "a uniform distribution needs `low` and `high`, or `tolerance`",
            )),
        }
    }

    /// `[limits]`: `output = { abs_max = .., min = .., max = .. }`, each output among the
    /// table's columns and numeric.
    fn limits(
        &self,
        t: &toml::Table,
        columns: &[&'static Output],
    ) -> Result<Vec<Limit>, StudyError> {
        let mut out = Vec::new();
        for (name, v) in t {
            let key = format!("limits.{name}");
            let output = outputs::find(name).ok_or_else(|| {
                self.err(
                    &key,
                    format!(
                        "unknown output `{}`{}",
                        excerpt(name),
                        overrides::suggest(name, outputs::CATALOG.iter().map(|o| o.name))
                    ),
                )
            })?;
            if output.flag {
                return Err(self.err(
                    &key,
                    format!("`{name}` is a flag, not a number; its frequency is in the table"),
                ));
            }
            if !columns.contains(&output) {
                return Err(self.err(
                    &key,
                    format!("`{name}` is not among outputs.columns; add it there"),
                ));
            }
            let toml::Value::Table(bounds) = v else {
                return Err(self.err(
                    &key,
                    "expected a table such as { abs_max = 30.0 } (keys abs_max, min, max)",
                ));
            };
            let mut limit = Limit {
                output,
                min: None,
                max: None,
                abs_max: None,
            };
            for (k, b) in bounds {
                let bk = format!("{key}.{k}");
                let x = b
                    .as_float()
                    .or_else(|| b.as_integer().map(|i| i as f64))
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        self.err(
                            &bk,
                            format!("must be a finite number, not {}", crate::text::toml_text(b)),
                        )
                    })?;
                match k.as_str() {
                    "abs_max" if x < 0.0 => {
                        return Err(self.err(
                            &bk,
                            format!("a bound on a magnitude must be >= 0, not {}", num(x)),
                        ))
                    }
                    "abs_max" => limit.abs_max = Some(x),
                    "min" => limit.min = Some(x),
                    "max" => limit.max = Some(x),
                    other => {
                        return Err(self.err(
                            &bk,
                            format!(
                                "unknown bound `{}`{}; the bounds are abs_max, min, max",
                                excerpt(other),
                                overrides::suggest(other, ["abs_max", "min", "max"])
                            ),
                        ))
                    }
                }
            }
            if let (Some(lo), Some(hi)) = (limit.min, limit.max) {
                if lo >= hi {
                    return Err(self.err(
                        format!("{key}.max"),
                        format!("must exceed min ({}), not {}", num(lo), num(hi)),
                    ));
                }
            }
            if limit.min.is_none() && limit.max.is_none() && limit.abs_max.is_none() {
                return Err(self.err(&key, "give at least one bound: abs_max, min or max"));
            }
            out.push(limit);
        }
        Ok(out)
    }
}

impl Builder<'_> {
    /// A sampled `p_max` or `t_b` where a point's thrust is a motor curve
    /// (`thrust_curve`): the ramp they describe is not used there, so the samples would be
    /// silently ignored. Sample `thrust_scale` instead.
    pub(super) fn no_ramp_under_a_curve(
        &self,
        sm: &Sampling,
        points: &[super::Point],
    ) -> Result<(), StudyError> {
        let Some(curve) = points.iter().find(|p| p.params.thrust_curve.is_some()) else {
            return Ok(());
        };
        for (j, q) in sm.uncertain.iter().enumerate() {
            if matches!(q.param.as_str(), "p_max" | "t_b") {
                return Err(self.err(
                    format!("uncertain[{j}].param"),
                    format!("`{}` describes the thrust ramp, and point {} (at least) takes its thrust from a `thrust_curve`: sample `thrust_scale` (a factor on the curve) instead", q.param, curve.index),
                ));
            }
        }
        Ok(())
    }
}

/// The resume identity of an extendable sampled design ([`super::Plan::resume_sha256`]):
/// the design's kind and seed, each uncertain quantity with its distribution, and the
/// parameters of sample row 0 at every grid point. Row r depends on (seed, r, quantity)
/// alone, so two such studies that differ only in `samples` share it, and every other change
/// (a distribution, the seed, `[base]`, an axis) changes it.
pub(super) fn family_sha256(sm: &Sampling, points: &[super::Point]) -> String {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update(format!(
        "sweep sampled family v1\n{}\n{}\n",
        sm.kind.as_str(),
        sm.seed
    ));
    for u in &sm.uncertain {
        h.update(format!("{} ~ {:?}\n", u.param, u.distribution));
    }
    for p in points.iter().filter(|p| p.sample == Some(0)) {
        h.update(p.params_sha256.as_bytes());
    }
    crate::digest::hex(&h.finalize())
}

/// The seed of a sampled design that gives none.
pub const DEFAULT_SEED: u64 = 1;

/// `normal(mean = 70000, sd = 1750)`: a distribution as `sweep check` and the metadata show it.
pub fn distribution_text(d: &Distribution) -> String {
    match *d {
        Distribution::Normal { mean, sd } => {
            format!("normal(mean = {}, sd = {})", num(mean), num(sd))
        }
        Distribution::TruncatedNormal {
            mean,
            sd,
            low,
            high,
        } => format!(
            "truncated_normal(mean = {}, sd = {}, low = {}, high = {})",
            num(mean),
            num(sd),
            num(low),
            num(high)
        ),
        Distribution::Uniform { low, high } => {
            format!("uniform(low = {}, high = {})", num(low), num(high))
        }
        Distribution::LogNormal { mean, sd } => {
            format!("lognormal(mean = {}, sd = {})", num(mean), num(sd))
        }
        Distribution::Triangular { low, mode, high } => format!(
            "triangular(low = {}, mode = {}, high = {})",
            num(low),
            num(mode),
            num(high)
        ),
    }
}

impl Builder<'_> {
    /// What an uncertain quantity must not meet: an axis that sets the same field, a
    /// `[base]` value or coupling that pins it (or what it follows).
    pub(super) fn sampled_conflicts(
        &self,
        sm: &Sampling,
        axes: &[super::Axis],
        base_fields: &[String],
        couplings: super::Couplings,
    ) -> Result<(), StudyError> {
        let has = |fields: &[String], f: &str| fields.iter().any(|x| x == f);
        for (j, q) in sm.uncertain.iter().enumerate() {
            let key = format!("uncertain[{j}].param");
            let field = match &q.target {
                Target::Field(f) => f.as_str(),
                Target::MassRatio => "rho_g_a_g",
                Target::RigidityRatio => "e_g_i_g",
            };
            if let Some((a, ax)) = axes
                .iter()
                .enumerate()
                .find(|(_, ax)| has(&ax.fields, field))
            {
                return Err(self.err(
                    key,
                    format!("`{field}` is set by axis[{a}] `{}` as well: a quantity is either an axis or uncertain; sample it at every grid point by removing it from the axis", ax.name),
                ));
            }
            if q.target != Target::Field(field.into()) && has(base_fields, field) {
                return Err(self.err(
                    key,
                    format!("the uncertain {} sets `{field}`, which [base] pins (base.{field}); remove base.{field}", q.param),
                ));
            }
            if field == "r1_d" && couplings.r1_d == super::R1Coupling::FollowsD {
                return Err(self.err(
                    key,
                    "[couplings] r1_d = \"follows_d\" sets r1_d from d at every point; sample d (r1_d follows it) or drop the coupling",
                ));
            }
            // d_r and j follow other fields unless pinned: sampling them pins them, so what
            // they follow must not vary; a [base] pin must not hold them while it does.
            for (follower, follows) in [("d_r", ["d", "l_v"]), ("j", ["rho_v_a_v", "l_v"])] {
                let varied = |f: &str| {
                    axes.iter().any(|ax| has(&ax.fields, f))
                        || sm
                            .uncertain
                            .iter()
                            .any(|u| u.target == Target::Field(f.into()))
                };
                if field == follower {
                    if let Some(f) = follows.iter().find(|f| varied(f)) {
                        return Err(self.err(
                            key,
                            format!("sampling `{follower}` pins it while `{f}` varies, which it follows by default; sample `{f}` alone"),
                        ));
                    }
                }
                if follows.contains(&field) && has(base_fields, follower) {
                    return Err(self.err(
                        key,
                        format!("base.{follower} pins `{follower}` while `{field}` is sampled, which it follows by default; remove base.{follower}"),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::Plan;
    use super::*;

    fn plan(text: &str) -> Result<Plan, StudyError> {
        Plan::from_str(text, Path::new("s.toml"))
    }

    /// The key and reason of a refused study.
    fn refused(text: &str) -> (String, String) {
        match plan(text) {
            Err(StudyError::Key { key, reason, .. }) => (key, reason),
            Err(e) => panic!("not a key error: {e}"),
            Ok(_) => panic!("accepted:\n{text}"),
        }
    }

    const MC: &str = "[study]\ndesign = \"monte_carlo\"\nsamples = 6\n";

    fn mc(uncertain: &str) -> String {
        format!("{MC}[[uncertain]]\n{uncertain}\n")
    }

    #[test]
    fn bad_input_names_the_key_and_the_rule() {
        #[rustfmt::skip]
        let cases: &[(String, &str, &str)] = &[
            (mc("param = \"p_max\"\ndistribution = \"gaussian\"\nsd = 1.0"), "uncertain[0].distribution", "unknown distribution `gaussian`"),
            (mc("param = \"p_max\"\ndistribution = \"normall\"\nsd = 1.0"), "uncertain[0].distribution", "did you mean `normal`?"),
            (mc("param = \"p_max\"\ndistribution = \"normal\"\nsd = 0.0"), "uncertain[0].sd", "sd = 0"),
            (mc("param = \"p_max\"\ndistribution = \"normal\"\nsd = -5.0"), "uncertain[0].sd", "sd = -5"),
            (mc("param = \"p_max\"\ndistribution = \"normal\""), "uncertain[0].sd", "needs `sd`"),
            (mc("param = \"p_max\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 1.0"), "uncertain[0].", "low"),
            (mc("param = \"p_max\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 1.0"), "uncertain[0].", "low"),
            (mc("param = \"p_max\"\ndistribution = \"truncated_normal\"\nsd = 1.0\nlow = 80000.0\nhigh = 90000.0"), "uncertain[0].", "mass"),
            (mc("param = \"p_max\"\ndistribution = \"normal\"\nsd = 1.0\nmode = 3.0"), "uncertain[0].mode", "does not apply to a normal"),
            (mc("param = \"p_max\"\ntolerance = -0.1"), "uncertain[0].tolerance", "must be > 0"),
            (mc("param = \"n_v\"\ntolerance = 0.1"), "uncertain[0].param", "not a real number"),
            (mc("param = \"p_maxx\"\ntolerance = 0.1"), "uncertain[0].param", "did you mean `p_max`?"),
            (mc("param = \"zeta_f\"\ntolerance = 0.1"), "uncertain[0].param", "zeta_f is always derived"),
            (mc("distribution = \"normal\"\nsd = 1.0"), "uncertain[0].param", "needs `param`"),
            ("[study]\ndesign = \"monte_carlo\"\nsamples = 0\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.1\n".into(), "study.samples", "at least 1, not 0"),
            ("[study]\ndesign = \"monte_carlo\"\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.1\n".into(), "study.samples", "needs `samples`"),
            ("[study]\ndesign = \"montecarlo\"\nsamples = 4\n".into(), "study.design", "did you mean `monte_carlo`?"),
            (MC.into(), "uncertain", "at least 1"),
            ("[study]\ndesign = \"saltelli\"\nsamples = 4\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.1\n".into(), "uncertain", "at least 2"),
            ("[study]\nsamples = 4\n".into(), "study.samples", "applies to sampled designs"),
            ("[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.1\n".into(), "uncertain[0]", "need a sampled design"),
            (format!("{}[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.2\n", mc("param = \"p_max\"\ntolerance = 0.1")), "uncertain[1].param", "uncertain[0] already"),
            // An axis, [base] or a coupling pins the quantity (issue 11's last rule).
            (format!("{}[[axis]]\nparam = \"p_max\"\nvalues = [6e4, 7e4]\n", mc("param = \"p_max\"\ntolerance = 0.1")), "uncertain[0].param", "set by axis[0]"),
            (format!("{}[[axis]]\nparam = \"mass_ratio\"\nvalues = [1.0, 2.0]\n", mc("param = \"rho_g_a_g\"\ntolerance = 0.1")), "uncertain[0].param", "set by axis[0]"),
            (format!("{}[base]\nrho_g_a_g = 100.0\n", mc("param = \"mass_ratio\"\ntolerance = 0.1")), "uncertain[0].param", "[base] pins"),
            (format!("{}[couplings]\nr1_d = \"follows_d\"\n", mc("param = \"r1_d\"\ntolerance = 0.1")), "uncertain[0].param", "follows_d"),
            (format!("{}[base]\nd_r = 0.2\n", mc("param = \"d\"\ntolerance = 0.01")), "uncertain[0].param", "base.d_r pins"),
            (format!("{}[[uncertain]]\nparam = \"d\"\ntolerance = 0.01\n", mc("param = \"d_r\"\ntolerance = 0.1")), "uncertain[0].param", "sampling `d_r` pins it"),
            (format!("{}[limits]\ntheta_dot_dg = {{ abs_max = 30.0 }}\n", mc("param = \"p_max\"\ntolerance = 0.1")), "limits.theta_dot_dg", "did you mean `theta_dot_deg`?"),
            (format!("{}[limits]\ntheta_dot_deg = {{ abs_mx = 30.0 }}\n", mc("param = \"p_max\"\ntolerance = 0.1")), "limits.theta_dot_deg.abs_mx", "did you mean `abs_max`?"),
            (format!("{}[limits]\nt_max_abs_theta = {{ max = 1.0 }}\n", mc("param = \"p_max\"\ntolerance = 0.1")), "limits.t_max_abs_theta", "not among outputs.columns"),
            (format!("{}[limits]\ntheta_deg = {{ min = 1.0, max = 1.0 }}\n", mc("param = \"p_max\"\ntolerance = 0.1")), "limits.theta_deg.max", "must exceed min"),
            ("[study]\n[limits]\ntheta_deg = { max = 1.0 }\n".into(), "limits", "sampled design"),
            (format!("{}[outputs]\nmatrices = [\"theta_deg\"]\n", mc("param = \"p_max\"\ntolerance = 0.1")), "outputs.matrices", "no contour matrices"),
            ("[study]\ndesign = \"sobol\"\nsamples = 70000\nmax_points = 200000\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.1\n".into(), "study.samples", "65536 points"),
        ];
        for (text, key, part) in cases {
            let (k, reason) = refused(text);
            assert!(
                k.starts_with(key) && reason.contains(part),
                "got `{k}`: {reason}\nexpected `{key}`...: ...{part}...\n{text}"
            );
        }
    }

    fn p_max(plan: &Plan) -> Vec<f64> {
        plan.points.iter().map(|p| p.params.p_max).collect()
    }

    /// Row r depends on (seed, r, quantity) only: raising `samples` keeps every earlier row
    /// (Monte Carlo, Sobol', Saltelli); a Latin hypercube of another size is another set.
    #[test]
    fn more_samples_keep_the_earlier_rows_except_lhs() {
        let study = |design: &str, n: usize| {
            plan(&format!("[study]\ndesign = \"{design}\"\nsamples = {n}\n[[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0\n[[uncertain]]\nparam = \"theta_e\"\ntolerance = 0.02\n")).unwrap()
        };
        for design in ["monte_carlo", "sobol", "saltelli"] {
            let (a, b) = (p_max(&study(design, 8)), p_max(&study(design, 16)));
            assert_eq!(b.len(), 2 * a.len(), "{design}");
            assert_eq!(a[..], b[..a.len()], "{design}");
        }
        let (a, b) = (p_max(&study("lhs", 8)), p_max(&study("lhs", 16)));
        assert_ne!(a[..], b[..8]);
        // Another seed is another set.
        let other = plan("[study]\ndesign = \"monte_carlo\"\nsamples = 8\nseed = 2\n[[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0\n[[uncertain]]\nparam = \"theta_e\"\ntolerance = 0.02\n").unwrap();
        assert_ne!(p_max(&other), p_max(&study("monte_carlo", 8)));
    }

    /// The same rows at every grid point (common random numbers), grid-major order, and the
    /// axis value applied as well as the sampled one.
    #[test]
    fn every_grid_point_runs_the_same_rows() {
        let p = plan(&format!(
            "{}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n",
            mc("param = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0")
        ))
        .unwrap();
        assert_eq!(p.len(), 18);
        let v = p_max(&p);
        assert_eq!(v[0..6], v[6..12]);
        assert_eq!(v[0..6], v[12..18]);
        assert!(v[..6].windows(2).all(|w| w[0] != w[1]), "{v:?}");
        for (i, pt) in p.points.iter().enumerate() {
            assert_eq!((pt.index, pt.sample), (i, Some(i % 6)));
            assert_eq!(pt.params.l_g, [6.0, 8.0, 10.0][i / 6]);
        }
        assert_eq!(p.shape_text(), "3 (l_g) x 6 samples (monte_carlo)");
    }

    /// Defaults: the distribution is centred on [base]'s value; `tolerance` is a uniform
    /// +- fraction; a sampled ratio sets its guideway field from the point's own values.
    #[test]
    fn nominal_values_come_from_base_and_ratios_resolve() {
        let p = plan(&format!(
            "{}[base]\np_max = 60000.0\n[[uncertain]]\nparam = \"mass_ratio\"\ntolerance = 0.1\n",
            mc("param = \"p_max\"\ntolerance = 0.05")
        ))
        .unwrap();
        let s = p.sampling.as_ref().unwrap();
        assert_eq!(s.uncertain[0].nominal, 60000.0);
        assert_eq!(
            s.uncertain[0].distribution,
            Distribution::Uniform {
                low: 57000.0,
                high: 63000.0
            }
        );
        for pt in &p.points {
            let x = pt.params.p_max;
            assert!((57000.0..=63000.0).contains(&x), "{x}");
            // rho_g_a_g = m_v / (M_r l_g): the sampled M_r reads back (to rounding).
            let m_r = pt.params.mass_ratio();
            assert!(
                (0.9..=1.1).contains(&(m_r / s.uncertain[1].nominal)),
                "{m_r}"
            );
        }
        // Sampled designs record invalid samples by default.
        assert_eq!(p.on_invalid, super::super::OnInvalid::Record);
    }
}
