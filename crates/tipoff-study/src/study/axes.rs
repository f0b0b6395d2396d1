//! One `[[axis]]` checked into an [`Axis`]: a categorical axis of named parameter sets (each
//! checked on `[base]`), or a parameter axis (a `Params` field, the `model` preset, or a
//! derived ratio) with its values type-checked, and the fields each axis sets.

use serde_json::Value as Json;
use tipoff::Params;

use super::check::Builder;
use super::grid::{values_text, Axis, AxisKind, AxisValue};
use super::names::{MASS_RATIO, RIGIDITY_RATIO, ZETA_F_DERIVED};
use super::ranges::Source;
use super::schema::AxisSpec;
use crate::error::StudyError;
use crate::overrides;
use crate::text::{excerpt, join, json_text, toml_text};

impl Builder<'_> {
    /// One `[[axis]]`: a categorical axis of sets, or a parameter axis (a field, `model` or a
    /// derived ratio) with its values listed or as a range.
    pub(super) fn axis(
        &self,
        a: usize,
        spec: &AxisSpec,
        base: &Params,
    ) -> Result<Axis, StudyError> {
        let is_range = spec.from.is_some()
            || spec.to.is_some()
            || spec.steps.is_some()
            || spec.points.is_some();
        let given = [spec.values.is_some(), is_range, spec.sets.is_some()]
            .iter()
            .filter(|&&b| b)
            .count();
        if given != 1 {
            return Err(self.err(
                format!("axis[{a}]"),
                "give exactly one of `values = [...]`, a range (`from`, `to`, `steps` or `points`), or `sets = [...]`",
            ));
        }
        match &spec.sets {
            Some(sets) => self.sets_axis(a, spec, sets, base),
            None => self.param_axis(a, spec, base),
        }
    }

    /// A categorical axis: named parameter sets, each checked on `[base]`.
    fn sets_axis(
        &self,
        a: usize,
        spec: &AxisSpec,
        sets: &[toml::Table],
        base: &Params,
    ) -> Result<Axis, StudyError> {
        let at = |k: &str| format!("axis[{a}].{k}");
        #[rustfmt::skip]
        let rules = [
            (spec.param.is_some(), at("param"), "a categorical axis (`sets`) sets its own parameters; remove `param`"),
            (spec.scale.is_some(), at("scale"), "`scale` applies to ranges only"),
            (spec.name.is_none(), at("name"), "a categorical axis needs a `name` (its column)"),
            (sets.is_empty(), at("sets"), "needs at least one set"),
        ];
        self.refuse_first(&rules)?;
        let mut values = Vec::with_capacity(sets.len());
        let mut fields: Vec<String> = Vec::new();
        for (i, t) in sets.iter().enumerate() {
            let set = self.set_member(&format!("axis[{a}].sets[{i}]"), t, base, &values)?;
            if let AxisValue::Set { fields: f, .. } = &set {
                for x in f {
                    if !fields.contains(x) {
                        fields.push(x.clone());
                    }
                }
            }
            values.push(set);
        }
        let labels: Vec<String> = values.iter().map(|v| json_text(&v.label())).collect();
        Ok(Axis {
            name: spec.name.clone().expect("checked above"),
            kind: AxisKind::Sets,
            spec: format!("{} sets: {}", values.len(), labels.join(", ")),
            values,
            fields,
        })
    }

    /// One set of a categorical axis, at `key`: its label (unique among `earlier`), its
    /// overrides (checked on `base`) and the fields it sets.
    fn set_member(
        &self,
        key: &str,
        t: &toml::Table,
        base: &Params,
        earlier: &[AxisValue],
    ) -> Result<AxisValue, StudyError> {
        let label = match t.get("label") {
            Some(toml::Value::String(s)) if !s.is_empty() => s.clone(),
            Some(v) => {
                return Err(self.err(
                    join(key, "label"),
                    format!("must be a non-empty string, not {}", toml_text(v)),
                ))
            }
            None => return Err(self.err(key, "every set needs a `label` (its name in the table)")),
        };
        let twice = earlier
            .iter()
            .any(|v| matches!(v, AxisValue::Set { label: l, .. } if *l == label));
        if twice {
            return Err(self.err(
                join(key, "label"),
                format!("two sets are labelled `{}`", excerpt(&label)),
            ));
        }
        let mut check = base.clone();
        overrides::apply_table(&mut check, t, key, &["label"]).map_err(|e| self.key_err(e))?;
        let fields = overrides::fields_set_by(t, &["label"]);
        if fields.iter().any(|f| f == "zeta_f") {
            return Err(self.err(join(key, "zeta_f"), ZETA_F_DERIVED));
        }
        let mut table = t.clone();
        table.remove("label");
        Ok(AxisValue::Set {
            label,
            table,
            fields,
        })
    }

    /// An axis of one parameter, of the `model` preset or of a derived ratio.
    fn param_axis(&self, a: usize, spec: &AxisSpec, base: &Params) -> Result<Axis, StudyError> {
        let param = spec.param.clone().ok_or_else(|| {
            self.err(
                format!("axis[{a}].param"),
                "an axis needs `param` (a parameter, `mass_ratio` or `rigidity_ratio`) or `sets`",
            )
        })?;
        let kind = self.axis_kind(a, &param)?;
        let name = spec.name.clone().unwrap_or_else(|| param.clone());
        if name.is_empty() {
            return Err(self.err(format!("axis[{a}].name"), "must not be empty"));
        }
        let (values, how) = match self.value_source(a, spec)? {
            Source::List(values) => {
                let how = format!("{} values", values.len());
                (values, how)
            }
            Source::Range { key, range } => self.range(&key, &range, a, &kind, &param)?,
        };
        let (values, fields) = self.axis_values(a, &kind, &param, &values, base)?;
        Ok(Axis {
            name,
            kind,
            spec: format!("{how}: {}", values_text(&values)),
            values,
            fields,
        })
    }

    /// What a parameter axis varies: a `Params` field that is not a table, the `model` preset,
    /// or a derived ratio.
    fn axis_kind(&self, a: usize, param: &str) -> Result<AxisKind, StudyError> {
        let key = format!("axis[{a}].param");
        match param {
            MASS_RATIO => Ok(AxisKind::MassRatio),
            RIGIDITY_RATIO => Ok(AxisKind::RigidityRatio),
            "zeta_f" => Err(self.err(key, ZETA_F_DERIVED)),
            overrides::RIGID_KEY => Err(self.err(
                key,
                "`rigid` goes with `model`; vary the model with a categorical axis (`sets = [{ label = ..., model = ..., rigid = ... }]`)",
            )),
            overrides::MODEL_KEY => Ok(AxisKind::Param(param.to_string())),
            p if overrides::default_at(p).is_some_and(|v| !v.is_object()) => {
                Ok(AxisKind::Param(p.to_string()))
            }
            p => {
                let names = overrides::parameter_names();
                let mut all: Vec<&str> = names.iter().map(String::as_str).collect();
                all.extend([MASS_RATIO, RIGIDITY_RATIO, overrides::MODEL_KEY]);
                Err(self.err(
                    key,
                    overrides::unknown_parameter(p, true, all),
                ))
            }
        }
    }

    /// A parameter axis's values, each checked (against the parameter's type; a ratio: a
    /// number > 0), and the fields the axis sets.
    fn axis_values(
        &self,
        a: usize,
        kind: &AxisKind,
        param: &str,
        values: &[toml::Value],
        base: &Params,
    ) -> Result<(Vec<AxisValue>, Vec<String>), StudyError> {
        let base_json = overrides::to_json(base);
        let mut out = Vec::with_capacity(values.len());
        let mut fields: Vec<String> = Vec::new();
        for (i, v) in values.iter().enumerate() {
            let key = format!("axis[{a}].values[{i}]");
            if v.is_table() || v.is_array() {
                return Err(self.err(
                    key,
                    format!("expected a single value, not {}", toml_text(v)),
                ));
            }
            out.push(match kind {
                AxisKind::MassRatio | AxisKind::RigidityRatio => {
                    let r = v
                        .as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .filter(|r| r.is_finite() && *r > 0.0);
                    let r = r.ok_or_else(|| {
                        self.err(
                            &key,
                            format!("a {param} must be a number > 0, not {}", toml_text(v)),
                        )
                    })?;
                    AxisValue::Ratio(r)
                }
                AxisKind::Param(p) if p == overrides::MODEL_KEY => {
                    let mut check = base.clone();
                    overrides::apply_value(&mut check, p, v, &key).map_err(|e| self.key_err(e))?;
                    for f in overrides::changed_fields(base, &check) {
                        if !fields.contains(&f) {
                            fields.push(f);
                        }
                    }
                    AxisValue::Value(v.clone())
                }
                AxisKind::Param(p) => {
                    AxisValue::Value(self.param_value(&key, p, v, base, &base_json)?)
                }
                AxisKind::Sets => unreachable!("a parameter axis"),
            });
        }
        match kind {
            AxisKind::Param(p) if p != overrides::MODEL_KEY => {
                fields.push(crate::alternatives::field_of(p).to_string())
            }
            AxisKind::MassRatio => fields.push("rho_g_a_g".into()),
            AxisKind::RigidityRatio => fields.push("e_g_i_g".into()),
            _ => {}
        }
        Ok((out, fields))
    }

    /// One value of field `p` at `key`, type-checked on `base`: on its JSON form (cheap), the
    /// full path only on error. An integer given for a float field (`l_g = [6, 8.5]`) is that
    /// float, labelled as one, so that a column does not mix `6` and `8.5` formats.
    fn param_value(
        &self,
        key: &str,
        p: &str,
        v: &toml::Value,
        base: &Params,
        base_json: &Json,
    ) -> Result<toml::Value, StudyError> {
        let mut j = base_json.clone();
        overrides::set_path(&mut j, p, v, key).map_err(|e| self.key_err(e))?;
        if !overrides::reads_back(j) {
            let mut check = base.clone();
            overrides::apply_value(&mut check, p, v, key).map_err(|e| self.key_err(e))?;
        }
        Ok(match v {
            toml::Value::Integer(i)
                if is_float_field(base_json, p) || crate::alternatives::by_key(p).is_some() =>
            {
                toml::Value::Float(*i as f64)
            }
            _ => v.clone(),
        })
    }
}

/// True if the dotted `path` names a float-valued field in the serde form of the parameters.
fn is_float_field(params_json: &Json, path: &str) -> bool {
    let mut node = params_json;
    for seg in path.split('.') {
        match node.get(seg) {
            Some(next) => node = next,
            None => return false,
        }
    }
    matches!(node, Json::Number(n) if n.is_f64())
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn integer_ranges_and_model_axis() {
        let p = plan("[[axis]]\nparam = \"n_v\"\nfrom = 1\nto = 4\nsteps = 3\n").unwrap();
        assert_eq!(
            p.points.iter().map(|x| x.params.n_v).collect::<Vec<_>>(),
            [1, 2, 3, 4]
        );
        let e = plan("[[axis]]\nparam = \"n_v\"\nfrom = 1\nto = 4\nsteps = 2\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].steps");
        let p = plan(
            "[[axis]]\nparam = \"model\"\nvalues = [\"elastic_elastic\", \"rigid_elastic\"]\n",
        )
        .unwrap();
        assert_eq!(p.points[1].params.e_v_i_v, tipoff::params::PSEUDO_RIGID_EI);
        let p = plan("[[axis]]\nparam = \"solver.method\"\nvalues = [\"tr_bdf2\", \"esdirk34\"]\n")
            .unwrap();
        assert_eq!(p.points[0].params.solver.method, tipoff::Method::TrBdf2);
    }
}
