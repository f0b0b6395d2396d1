//! An optimization study as a plan: its file prepared for the common checks (each variable
//! an axis of its two bounds, the `[[uncertain]]` quantities a Monte Carlo of `samples` inner
//! rows), the messages naming the variables' keys, the resume identity, and the plan of one
//! design a search proposes ([`Plan::design`]).

use sha2::{Digest, Sha256};

use super::check::Builder;
use super::expand::Expansion;
use super::grid::{Axis, AxisKind, AxisValue, Dim};
use super::optimization::{min_samples, Optimization, Quantity, SearchSpec, Variable, OPTIMIZE};
use super::plan::Plan;
use super::sampled::{Sampling, DEFAULT_SEED};
use super::schema::{AxisSpec, Combine, OnInvalid, StudyFile};
use crate::digest::hex;
use crate::error::StudyError;
use crate::outputs::Output;
use crate::overrides;

impl Builder<'_> {
    /// Refuse a bound that breaks a rule of its own parameter alone (`l_g = -1`: a length
    /// must be > 0; `xi_v = 1.5`): a box corner that is invalid by it (`plan`'s points are
    /// the corners, all low then all high) is recorded as a row like any invalid point, and
    /// the search then spends its designs there and may report no feasible design (exit 1)
    /// for what is bad input. "Alone": the corner's rule is reported on the variable's own
    /// field, and set on Table 1 by itself the bound breaks the same rule. A corner invalid
    /// by a rule reported on another field (`l_g` below `zeta_r + d`: on `zeta_r`) stays a
    /// row: the rest of the box may hold designs.
    pub(super) fn bounds_break_no_rule_alone(
        &self,
        plan: &Plan,
        o: &Optimization,
    ) -> Result<(), StudyError> {
        for pt in &plan.points {
            let Some(e) = &pt.invalid else { continue };
            let end = if pt.coords.first() == Some(&0) {
                "low"
            } else {
                "high"
            };
            for (j, v) in o.variables.iter().enumerate() {
                let value = if end == "low" { v.low } else { v.high };
                let Some(alone) = alone_on_table_1(v, value) else {
                    continue;
                };
                let own = crate::alternatives::field_of(&v.param);
                if let Err(a) = alone.validate() {
                    if a.field == own && a.field == e.field && a.rule == e.rule {
                        return Err(self.err(
                            format!("variable[{j}].{end}"),
                            format!("{e}: the bound breaks a rule of `{}` by itself, so the box holds no design at that end; move the bound inside the rule", v.param),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The optimization problem of `file`, and `file` rewritten for the common checks: the
    /// variables as zipped axes of their bounds; with `[[uncertain]]`, a Monte Carlo design of
    /// `samples` rows (the same rows, common random numbers, at every design).
    pub(super) fn search_problem(&self, file: &mut StudyFile) -> Result<Optimization, StudyError> {
        #[rustfmt::skip]
        let rules = [
            (!file.axis.is_empty(), "axis".to_string(), "an optimization searches its `[[variable]]`s; fix the other parameters in [base] (a grid of optimizations is not supported)"),
            (!file.limits.is_empty(), "limits".to_string(), "an optimization states its limits as `[[constraint]]`s"),
            (file.study.on_invalid.is_some(), "study.on_invalid".to_string(), "an optimization records invalid designs as infeasible; remove `on_invalid`"),
            (file.uncertain.is_empty() && file.study.samples.is_some(), "study.samples".to_string(), "`samples` are the inner samples of [[uncertain]] quantities; the study has none"),
        ];
        self.refuse_first(&rules)?;
        let search = SearchSpec {
            method: file.study.method.as_deref(),
            max_evaluations: file.study.max_evaluations,
            batch: file.study.batch,
            seed: file.study.seed.unwrap_or(DEFAULT_SEED),
        };
        let uncertain = !file.uncertain.is_empty();
        if !uncertain {
            // Without inner samples the seed is the search's alone (random, ego): not a design's.
            file.study.seed = None;
        }
        let problem = self.optimization(
            search,
            &file.variable,
            file.objective.as_ref(),
            &file.constraint,
            uncertain,
        )?;
        let mut problem = problem;
        for (j, v) in problem.variables.iter_mut().enumerate() {
            v.start = self.start(j, v, &file.base)?;
        }
        file.axis = problem.variables.iter().map(corners).collect();
        file.study.combine = Combine::Zip;
        file.study.on_invalid = Some(OnInvalid::Record);
        file.study.design = uncertain.then(|| "monte_carlo".to_string());
        match file.study.samples {
            None if uncertain => {
                return Err(self.err(
                    "study.samples",
                    "an optimization under [[uncertain]] needs `samples`: the inner samples each design is estimated on",
                ))
            }
            Some(n) => self.enough_samples(&problem, n)?,
            None => {}
        }
        Ok(problem)
    }

    /// Enough inner samples `n` for every probability constraint to be shown
    /// ([`min_samples`]).
    fn enough_samples(&self, o: &Optimization, n: i64) -> Result<(), StudyError> {
        for (j, c) in o.constraints.iter().enumerate() {
            let Some(p) = c.probability_max else { continue };
            let need = min_samples(p);
            if n < need as i64 {
                return Err(self.err(
                    "study.samples",
                    format!(
                        "constraint[{j}] (probability_max = {}) needs at least {need} inner samples: with fewer, even none beyond the bound leaves the 95 % upper confidence bound of the probability above it; not {n}",
                        crate::text::num(p)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `[base]`'s value of variable `j`'s parameter (the search's start), within its bounds.
    fn start(&self, j: usize, v: &Variable, base: &toml::Table) -> Result<Option<f64>, StudyError> {
        let Some(b) = base.get(&v.param) else {
            return Ok(None);
        };
        let x = b.as_float().or_else(|| b.as_integer().map(|i| i as f64));
        match x {
            Some(x) if (v.low..=v.high).contains(&x) => Ok(Some(x)),
            _ => Err(self.err(
                format!("base.{}", v.param),
                format!(
                    "the search starts from [base]'s value of a variable, so it must lie within variable[{j}]'s bounds [{}, {}], not {}",
                    crate::text::num(v.low),
                    crate::text::num(v.high),
                    crate::text::toml_text(b)
                ),
            )),
        }
    }

    /// A grid or sampled study has none of an optimization's keys.
    pub(super) fn no_search_keys(&self, file: &StudyFile) -> Result<(), StudyError> {
        let why = format!("applies to optimization studies (`design = \"{OPTIMIZE}\"` in [study])");
        #[rustfmt::skip]
        let rules = [
            (!file.variable.is_empty(), "variable".to_string(), &why),
            (file.objective.is_some(), "objective".to_string(), &why),
            (!file.constraint.is_empty(), "constraint".to_string(), &why),
            (file.study.method.is_some(), "study.method".to_string(), &why),
            (file.study.max_evaluations.is_some(), "study.max_evaluations".to_string(), &why),
            (file.study.batch.is_some(), "study.batch".to_string(), &why),
        ];
        self.refuse_first(&rules)
    }
}

/// A variable as the axis of its two bounds (the corners the plan validates).
fn corners(v: &Variable) -> AxisSpec {
    let value = |x: f64| match v.integer {
        true => toml::Value::Integer(x as i64),
        false => toml::Value::Float(x),
    };
    AxisSpec {
        param: Some(v.param.clone()),
        name: None,
        values: Some(toml::Value::Array(vec![value(v.low), value(v.high)])),
        from: None,
        to: None,
        steps: None,
        points: None,
        scale: None,
        sets: None,
        group: None,
    }
}

/// A refusal of the common checks in an optimization's terms: its axes are the variables
/// (`axis[1].values[0]` is `variable[1].low`).
pub(super) fn as_variable_error(e: StudyError) -> StudyError {
    let StudyError::Key { path, key, reason } = e else {
        return e;
    };
    let key = match key.strip_prefix("axis[") {
        Some(rest) => {
            let rest = rest
                .replacen("].values[0]", "].low", 1)
                .replacen("].values[1]", "].high", 1)
                .replacen("].values", "]", 1);
            format!("variable[{rest}")
        }
        None => key,
    };
    StudyError::Key {
        path,
        key,
        reason: reason.replace("axis[", "variable["),
    }
}

/// Table 1 with variable `v`'s parameter alone set to `value` (nested for a dotted key), if
/// it is a parameter (not a derived ratio) and takes the value.
fn alone_on_table_1(v: &Variable, value: f64) -> Option<tipoff::Params> {
    let leaf = if v.integer {
        toml::Value::Integer(value as i64)
    } else {
        toml::Value::Float(value)
    };
    let mut keys = v.param.rsplit('.');
    let mut table = toml::Table::new();
    table.insert(keys.next()?.to_string(), leaf);
    for k in keys {
        let mut outer = toml::Table::new();
        outer.insert(k.to_string(), toml::Value::Table(table));
        table = outer;
    }
    let mut p = tipoff::Params::default();
    overrides::apply_table(&mut p, &table, "", &[]).ok()?;
    Some(p)
}

/// What the records of an optimization's results directory must carry: `[base]` resolved,
/// the variables' parameters and, under `[[uncertain]]`, the inner samples' design (not the
/// bounds, the method or the budget: a record is a launch of its parameters, valid for any
/// search that proposes them).
pub(super) fn optimization_sha256(plan: &Plan, o: &Optimization) -> String {
    let mut h = Sha256::new();
    h.update(b"sweep optimization v1\n");
    h.update(overrides::to_json(&plan.base).to_string().as_bytes());
    for v in &o.variables {
        h.update(format!("\nvariable {}", v.param).as_bytes());
    }
    if let Some(sm) = &plan.sampling {
        h.update(format!("\ninner {} seed {}", sm.kind.as_str(), sm.seed).as_bytes());
        for u in &sm.uncertain {
            h.update(format!("\n{} ~ {:?}", u.param, u.distribution).as_bytes());
        }
    }
    hex(&h.finalize())
}

impl Optimization {
    /// The outputs the objective and the constraints read, each once.
    pub fn outputs(&self) -> Vec<&'static Output> {
        let mut out: Vec<&'static Output> = Vec::new();
        if let Quantity::Output(o) = self.objective.quantity {
            out.push(o);
        }
        for c in &self.constraints {
            if !out.contains(&c.output) {
                out.push(c.output);
            }
        }
        out
    }
}

impl Plan {
    /// The plan of one design of an optimization: the variables at `values` (in
    /// [`Optimization::variables`] order), with the study's inner samples, or with `sampling`
    /// when given (the verification's fresh, larger sample). Its points are the design's
    /// launches (one, or one per inner sample), indexed from `first_index`; it shares the
    /// optimization's resume identity. `None` if the plan is no optimization.
    pub fn design(
        &self,
        values: &[f64],
        sampling: Option<&Sampling>,
        first_index: usize,
    ) -> Option<Result<Plan, StudyError>> {
        let (axes, dims) = self.design_axes(values)?;
        let sampling = sampling.or(self.sampling.as_ref());
        let expansion = Expansion {
            base: &self.base,
            base_table: &self.base_table,
            axes: &axes,
            dims: &dims,
            couplings: self.couplings,
            sampling,
        };
        let total = sampling.map_or(1, Sampling::rows);
        let builder = Builder { path: &self.path };
        Some(
            builder
                .expand(&expansion, total)
                .map_err(as_variable_error)
                .map(|(mut points, plan_sha256)| {
                    for p in &mut points {
                        p.index += first_index;
                    }
                    Plan {
                        path: self.path.clone(),
                        file_name: self.file_name.clone(),
                        name: self.name.clone(),
                        description: self.description.clone(),
                        study_sha256: self.study_sha256.clone(),
                        plan_sha256,
                        resume_sha256: self.resume_sha256.clone(),
                        base: self.base.clone(),
                        base_table: self.base_table.clone(),
                        base_fields: self.base_fields.clone(),
                        axes,
                        dims,
                        combine: self.combine,
                        couplings: self.couplings,
                        on_invalid: self.on_invalid,
                        columns: self.columns.clone(),
                        matrices: Vec::new(),
                        sampling: sampling.cloned(),
                        limits: Vec::new(),
                        optimization: self.optimization.clone(),
                        curves: self.curves.clone(),
                        points,
                    }
                }),
        )
    }

    /// The nominal parameters of the design `values` of an optimization: `[base]` and the
    /// variables, without the inner samples' tolerances (what [`Quantity::Design`] reads).
    /// `None` if the plan is no optimization.
    pub fn nominal(&self, values: &[f64]) -> Option<Result<tipoff::Params, StudyError>> {
        let (axes, dims) = self.design_axes(values)?;
        let expansion = Expansion {
            base: &self.base,
            base_table: &self.base_table,
            axes: &axes,
            dims: &dims,
            couplings: self.couplings,
            sampling: None,
        };
        let builder = Builder { path: &self.path };
        Some(
            builder
                .expand(&expansion, 1)
                .map_err(as_variable_error)
                .map(|(mut points, _)| points.swap_remove(0).params),
        )
    }

    /// The axes of the design `values` (each variable's axis at its one value), zipped.
    fn design_axes(&self, values: &[f64]) -> Option<(Vec<Axis>, Vec<Dim>)> {
        let o = self.optimization.as_ref()?;
        let mut axes = self.axes.clone();
        for ((ax, v), &x) in axes.iter_mut().zip(&o.variables).zip(values) {
            let value = match (&ax.kind, v.integer) {
                (AxisKind::MassRatio | AxisKind::RigidityRatio, _) => AxisValue::Ratio(x),
                (_, true) => AxisValue::Value(toml::Value::Integer(x.round() as i64)),
                (_, false) => AxisValue::Value(toml::Value::Float(x)),
            };
            ax.values = vec![value];
        }
        let dims = vec![Dim {
            axes: (0..axes.len()).collect(),
            len: 1,
        }];
        Some((axes, dims))
    }
}
