//! `[study] design`, `samples`, `seed` and the `[[uncertain]]` quantities checked into a
//! [`Sampling`]: the design's kind and size, what each quantity sets, its nominal value (from
//! `[base]`) and its distribution, and the rules over all of them.

use tipoff_stats::{self as sample, Distribution, DistributionError};

use super::check::Builder;
use super::names::{MASS_RATIO, RIGIDITY_RATIO, ZETA_F_DERIVED};
use super::sampled::{distribution_text, DesignKind, Sampling, Target, Uncertain, DEFAULT_SEED};
use super::schema::UncertainSpec;
use crate::error::StudyError;
use crate::overrides;
use crate::text::{excerpt, num};

/// `[study]`'s design keys, as the file gives them.
pub(super) struct DesignSpec<'a> {
    /// `design`.
    pub design: Option<&'a str>,
    /// `samples`.
    pub samples: Option<i64>,
    /// `seed`.
    pub seed: Option<u64>,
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
    /// The design of `[study]` and `[[uncertain]]`: `None` for a grid study (which must then
    /// have no uncertain quantities, samples or seed).
    pub(super) fn sampling(
        &self,
        spec: DesignSpec<'_>,
        uncertain: &[UncertainSpec],
        base: &tipoff::Params,
    ) -> Result<Option<Sampling>, StudyError> {
        let kind = self.design_kind(spec.design)?;
        if kind == DesignKind::Grid {
            #[rustfmt::skip]
            let rules = [
                (spec.samples.is_some(), "study.samples".to_string(), "applies to sampled designs; set `design` (monte_carlo, lhs, sobol, saltelli) or remove it"),
                (spec.seed.is_some(), "study.seed".to_string(), "applies to sampled designs; set `design` (monte_carlo, lhs, sobol, saltelli) or remove it"),
                (!uncertain.is_empty(), "uncertain[0]".to_string(), "uncertain quantities need a sampled design: set `design` in [study] (monte_carlo, lhs, sobol, saltelli)"),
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
        Ok(Some(Sampling {
            kind,
            samples,
            seed: spec.seed.unwrap_or(DEFAULT_SEED),
            uncertain,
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
        let relative =
            spec.tolerance.is_some() || matches!(distribution, Distribution::LogNormal { .. });
        Ok(Uncertain {
            param,
            target,
            distribution,
            nominal,
            spec: spec_text,
            relative,
            about_design: false,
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
        if let Some(a) = crate::alternatives::by_key(param) {
            // `m_v`, `theta_e_deg`, ...: sampled in its own unit, set through its field.
            return Ok((Target::Field(param.into()), a.value_of(base)));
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
                    overrides::unknown_parameter(param, true, all),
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
        let name = self.distribution_name(j, s)?;
        self.distribution_keys(j, s, name)?;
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

    /// The distribution `[[uncertain]]` `j` names: `distribution`, or `uniform` given a
    /// `tolerance` alone; one of [`DISTRIBUTIONS`].
    fn distribution_name<'s>(&self, j: usize, s: &'s UncertainSpec) -> Result<&'s str, StudyError> {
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
        Ok(name)
    }

    /// The keys `[[uncertain]]` `j` gives: each one the distribution `name` takes, and a
    /// finite number.
    fn distribution_keys(&self, j: usize, s: &UncertainSpec, name: &str) -> Result<(), StudyError> {
        let key = |k: &str| format!("uncertain[{j}].{k}");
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
        Ok(())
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::testing::{mc, plan, refused, MC};
    use crate::study::OnInvalid;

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
            // An axis, [base] or a coupling pins the quantity.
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
        assert_eq!(p.on_invalid, OnInvalid::Record);
    }
}
