//! Parameter overrides: TOML tables applied to [`tipoff::Params`].
//!
//! A study's `[base]` table, each member of a categorical axis, each axis value, and a
//! `sweep launch` parameter file are override tables: keys are `Params` fields as spelled in
//! the solver crate (`l_g`, `e_v_i_v`, `solver.max_steps`, ...; nested `solver = { ... }` and
//! dotted keys both work), plus two preset keys:
//!
//! - `model = "elastic_elastic" | "rigid_elastic" | "rigid_rigid" | "yao_zhang"` applies
//!   `Params::with_model` before the table's other keys,
//! - `rigid = "pseudo" | "true"` says how that model's rigid bodies are represented (default
//!   `"pseudo"`, EI = 1.2e15, as the paper does it).
//!
//! The table is merged into the JSON form of the current parameters and deserialised back, so
//! the solver's own serde definitions decide what a field accepts; unknown keys and wrong types
//! are reported with the dotted key, unknown keys with the nearest valid name.

use std::sync::OnceLock;

use serde_json::{Map, Value as Json};
use tipoff::{Model, Params, Rigid};

use crate::text::{excerpt, join, num};

/// Preset key: one of the paper's models.
pub const MODEL_KEY: &str = "model";
/// Preset key: how rigid bodies are represented.
pub const RIGID_KEY: &str = "rigid";

/// A rejected key: the full dotted key and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyError {
    /// Dotted key (`base.l_g`, `axis[2].sets[0].solver.rtol`).
    pub key: String,
    /// Why.
    pub reason: String,
}

impl KeyError {
    pub(crate) fn new(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            reason: reason.into(),
        }
    }
}

/// The JSON object form of a parameter set (field order as in the struct).
pub fn to_json(p: &Params) -> Json {
    serde_json::to_value(p).expect("Params serialises to JSON")
}

/// The parameters the solver leaves out of its JSON while they hold their defaults (so that
/// the JSON, and the resume key, of a launch that leaves them at their defaults does not
/// name them), with those defaults: an override table may still set them.
fn optional_defaults() -> [(&'static str, Json); 7] {
    [
        (crate::motor::KEY, Json::Null),
        ("thrust_scale", Json::from(1.0)),
        ("rail_stop", Json::Bool(false)),
        ("heading", Json::from(0.0)),
        // Resting shoes, their restitution, a thrust-line offset.
        ("thrust_offset", Json::from(0.0)),
        (SHOES_KEY, Json::from("captive")),
        ("restitution", Json::from(0.0)),
    ]
}

/// The `solver.*` options the solver leaves out of its JSON at their defaults.
fn optional_solver_defaults() -> [(&'static str, Json); 2] {
    [
        ("max_events", Json::from(tipoff::DEFAULT_MAX_EVENTS)),
        ("chatter_speed", Json::from(tipoff::DEFAULT_CHATTER_SPEED)),
    ]
}

/// The shoes key: one word for both shoes or a table `{ rear, front }`.
pub const SHOES_KEY: &str = "shoes";

/// The words a shoe kind takes, for messages.
const SHOE_NAMES: &str = "`captive` (two-sided, the paper's model) or `resting` (one-sided: lifts off where its force reaches zero)";

/// Check a `shoes` value: a word for both shoes, or a table with `rear` and/or `front`, each
/// a word (a missing one keeps `current`'s kind). Returns the JSON the solver reads.
fn shoes_value(v: &toml::Value, key: &str, current: &Json) -> Result<Json, KeyError> {
    let word = |v: &toml::Value, key: &str| -> Result<&'static str, KeyError> {
        match v.as_str() {
            Some("captive") => Ok("captive"),
            Some("resting") => Ok("resting"),
            Some(s) => Err(KeyError::new(
                key,
                format!("unknown shoe kind `{s}`, expected {SHOE_NAMES}"),
            )),
            None => Err(KeyError::new(
                key,
                format!("expected a shoe kind, {SHOE_NAMES}, not {v}"),
            )),
        }
    };
    match v {
        toml::Value::Table(t) => {
            let now = |k: &str| {
                current
                    .as_str()
                    .or_else(|| current.get(k).and_then(Json::as_str))
                    .unwrap_or("captive")
                    .to_string()
            };
            let (mut rear, mut front) = (now("rear"), now("front"));
            for (k, x) in t {
                let slot = match k.as_str() {
                    "rear" => &mut rear,
                    "front" => &mut front,
                    other => {
                        return Err(KeyError::new(
                            join(key, other),
                            format!(
                                "unknown shoe{}: the table has `rear` and `front`",
                                suggest(other, ["rear", "front"])
                            ),
                        ))
                    }
                };
                *slot = word(x, &join(key, k))?.to_string();
            }
            Ok(serde_json::json!({ "rear": rear, "front": front }))
        }
        toml::Value::String(_) => Ok(Json::from(word(v, key)?)),
        other => Err(KeyError::new(
            key,
            format!(
                "expected {SHOE_NAMES} for both shoes, or a table {{ rear = ..., front = ... }}, not {other}"
            ),
        )),
    }
}

/// Add the [`optional_defaults`] (and [`optional_solver_defaults`]) a JSON object of
/// parameters leaves out.
fn with_optional(obj: &mut Map<String, Json>) {
    for (k, v) in optional_defaults() {
        obj.entry(k).or_insert(v);
    }
    if let Some(Json::Object(s)) = obj.get_mut("solver") {
        for (k, v) in optional_solver_defaults() {
            s.entry(k).or_insert(v);
        }
    }
}

/// The JSON object form of a parameter set with every parameter present: the
/// [`optional_defaults`] it leaves out added at their defaults (last, in their order).
pub(crate) fn full_json(p: &Params) -> Json {
    let mut j = to_json(p);
    with_optional(j.as_object_mut().expect("Params is a JSON object"));
    j
}

/// Whether a parameter set holds any of the [`optional_defaults`] away from its default.
pub(crate) fn has_optional(p: &Params) -> bool {
    p.thrust_curve.is_some()
        || p.thrust_scale != 1.0
        || p.rail_stop
        || p.heading != 0.0
        || p.thrust_offset != 0.0
        || p.shoes != tipoff::Shoes::CAPTIVE
        || p.restitution != 0.0
        || p.solver.max_events != tipoff::DEFAULT_MAX_EVENTS
        || p.solver.chatter_speed != tipoff::DEFAULT_CHATTER_SPEED
}

/// The shoes as one table cell: `captive`, `resting`, or `rear:<kind> front:<kind>`.
pub(crate) fn shoes_text(s: &tipoff::Shoes) -> String {
    let w = |k: tipoff::ShoeKind| match k {
        tipoff::ShoeKind::Captive => "captive",
        tipoff::ShoeKind::Resting => "resting",
    };
    if s.rear == s.front {
        w(s.rear).to_string()
    } else {
        format!("rear:{} front:{}", w(s.rear), w(s.front))
    }
}

/// The JSON of a parameter set for tables: every optional parameter present, the thrust
/// curve as one value (`null`, or `"<n> points, <impulse> N s"`), the shoes as one word
/// ([`shoes_text`]), so that every point of a study has the same quantities.
/// The optional parameters come last, in the order of [`optional_defaults`], at every point
/// (the optional `solver.*` ones last in `solver`).
pub(crate) fn table_json(p: &Params) -> Json {
    let mut j = to_json(p);
    let obj = j.as_object_mut().expect("Params is a JSON object");
    for (k, default) in optional_defaults() {
        let v = obj.shift_remove(k).unwrap_or(default);
        obj.insert(k.into(), v);
    }
    if let Some(c) = &p.thrust_curve {
        obj.insert(
            crate::motor::KEY.into(),
            Json::from(format!("{} points, {} N s", c.points.len(), c.impulse())),
        );
    }
    obj.insert(SHOES_KEY.into(), Json::from(shoes_text(&p.shoes)));
    if let Some(Json::Object(s)) = obj.get_mut("solver") {
        for (k, default) in optional_solver_defaults() {
            let v = s.shift_remove(k).unwrap_or(default);
            s.insert(k.into(), v);
        }
    }
    j
}

/// JSON of `Params::default()` with every optional parameter, the reference for key names and
/// types.
pub(crate) fn default_json() -> &'static Json {
    static D: OnceLock<Json> = OnceLock::new();
    D.get_or_init(|| {
        let mut j = to_json(&Params::default());
        with_optional(j.as_object_mut().expect("Params is a JSON object"));
        j
    })
}

/// The default JSON value at a dotted path (`None`: no such parameter).
pub(crate) fn default_at(path: &str) -> Option<&'static Json> {
    let mut v = default_json();
    for part in path.split('.') {
        v = v.as_object()?.get(part)?;
    }
    Some(v)
}

/// Every parameter name, dotted (`l_g`, ..., `solver.method`, ...).
pub(crate) fn parameter_names() -> Vec<String> {
    fn walk(prefix: &str, v: &Json, out: &mut Vec<String>) {
        if let Some(o) = v.as_object() {
            for (k, v) in o {
                let name = join(prefix, k);
                if v.is_object() {
                    walk(&name, v, out);
                } else {
                    out.push(name);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk("", default_json(), &mut out);
    out
}

/// The most edits a suggestion may be from the name given.
const SUGGEST_MAX_DISTANCE: usize = 3;

/// The closest of `candidates` to `name`, if reasonably close (at most 2 edits, or 3 for a
/// name longer than 5 characters: Damerau-Levenshtein).
///
/// Bounded: a candidate whose length differs from the name's by more than 3 characters is
/// more than 3 edits away (each edit changes the length by at most one), so it is not
/// compared at all, and the distance of the others costs at most `(m + 3) m` steps for a
/// candidate of `m` characters, whatever the name's length (a 10 MB key took 19 s before).
pub(crate) fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let len = name.chars().count();
    let best = candidates
        .into_iter()
        .filter(|c| c.chars().count().abs_diff(len) <= SUGGEST_MAX_DISTANCE)
        .map(|c| (strsim::damerau_levenshtein(name, c), c))
        .min();
    match best {
        Some((d, c)) if d <= 2 || (d <= SUGGEST_MAX_DISTANCE && name.len() > 5) => {
            format!(" (did you mean `{c}`?)")
        }
        _ => String::new(),
    }
}

/// A TOML value as the JSON the solver's deserialisers read.
pub(crate) fn toml_to_json(v: &toml::Value, key: &str) -> Result<Json, KeyError> {
    Ok(match v {
        toml::Value::String(s) => Json::String(s.clone()),
        toml::Value::Integer(i) => Json::from(*i),
        toml::Value::Float(f) => match serde_json::Number::from_f64(*f) {
            Some(n) => Json::Number(n),
            None => {
                return Err(KeyError::new(
                    key,
                    format!("{} is not a finite number", num(*f)),
                ))
            }
        },
        toml::Value::Boolean(b) => Json::Bool(*b),
        toml::Value::Datetime(_) => {
            return Err(KeyError::new(key, "a date is not a parameter value"))
        }
        toml::Value::Array(a) => Json::Array(
            a.iter()
                .enumerate()
                .map(|(i, x)| toml_to_json(x, &format!("{key}[{i}]")))
                .collect::<Result<_, _>>()?,
        ),
        toml::Value::Table(t) => {
            let mut m = Map::new();
            for (k, x) in t {
                m.insert(k.clone(), toml_to_json(x, &join(key, k))?);
            }
            Json::Object(m)
        }
    })
}

/// Parse a preset string (`model`, `rigid`) with the solver's own serde names.
fn preset<T: serde::de::DeserializeOwned>(
    v: &toml::Value,
    key: &str,
    names: &str,
) -> Result<T, KeyError> {
    let s = v
        .as_str()
        .ok_or_else(|| KeyError::new(key, format!("expected a string, one of {names}")))?;
    serde_json::from_value(Json::String(s.to_string()))
        .map_err(|_| KeyError::new(key, format!("unknown value `{s}`, expected one of {names}")))
}

const MODEL_NAMES: &str = "`elastic_elastic`, `rigid_elastic`, `rigid_rigid`, `yao_zhang`";
const RIGID_NAMES: &str = "`pseudo` (EI = 1.2e15, as the paper), `true` (no elastic modes)";

/// The `model`/`rigid` presets of a table, if any.
pub(crate) fn model_preset(
    table: &toml::Table,
    prefix: &str,
) -> Result<Option<(Model, Rigid)>, KeyError> {
    let rigid = match table.get(RIGID_KEY) {
        Some(v) => Some(preset::<Rigid>(v, &join(prefix, RIGID_KEY), RIGID_NAMES)?),
        None => None,
    };
    match table.get(MODEL_KEY) {
        Some(v) => {
            let m = preset::<Model>(v, &join(prefix, MODEL_KEY), MODEL_NAMES)?;
            Ok(Some((m, rigid.unwrap_or(Rigid::Pseudo))))
        }
        None if rigid.is_some() => Err(KeyError::new(
            join(prefix, RIGID_KEY),
            format!("`rigid` says how the rigid bodies of a `model` are represented; give `model` too ({MODEL_NAMES})"),
        )),
        None => Ok(None),
    }
}

/// Merge a TOML table into a JSON object of parameters, checking every key. `path` is the
/// dotted parameter path of `obj` (empty at the top), `prefix` its key for messages.
fn merge(
    obj: &mut Map<String, Json>,
    table: &toml::Table,
    prefix: &str,
    path: &str,
) -> Result<(), KeyError> {
    let top = path.is_empty();
    if top {
        with_optional(obj);
    }
    for (k, v) in table {
        if top && (k == MODEL_KEY || k == RIGID_KEY) {
            continue;
        }
        let key = join(prefix, k);
        if top && k == crate::motor::KEY {
            // A motor file's curve, resolved by `motor::resolve_table`, replaces any curve.
            if v.is_str() {
                return Err(KeyError::new(
                    &key,
                    "a motor file is read where a parameter file, `[base]` or a categorical set names it (not on a value axis)",
                ));
            }
            obj.insert(k.clone(), toml_to_json(v, &key)?);
            continue;
        }
        if top && k == SHOES_KEY {
            // One word or a table of rear/front: replaced whole, whatever form it had.
            let current = obj.get(k).cloned().unwrap_or(Json::Null);
            obj.insert(k.clone(), shoes_value(v, &key, &current)?);
            continue;
        }
        let Some(slot) = obj.get_mut(k) else {
            let mut names: Vec<&str> = obj.keys().map(String::as_str).collect();
            if top {
                names.extend([MODEL_KEY, RIGID_KEY]);
            }
            return Err(KeyError::new(
                excerpt(&key),
                format!("unknown parameter{}", suggest(k, names)),
            ));
        };
        if let Json::Object(inner) = slot {
            let Some(t) = v.as_table() else {
                let fields: Vec<&str> = inner.keys().map(String::as_str).collect();
                return Err(KeyError::new(
                    &key,
                    format!("expected a table of {}", fields.join(", ")),
                ));
            };
            merge(inner, t, &key, &join(path, k))?;
        } else {
            if v.is_table() || v.is_array() {
                return Err(KeyError::new(
                    &key,
                    "expected a single value, not a table or array",
                ));
            }
            *slot = param_value(&join(path, k), v, &key)?;
        }
    }
    Ok(())
}

/// The parameters that take `inf`: the regime limits, where it switches the check off
/// (docs/REGIME.md). Every other number must be finite.
pub(crate) const INF_PARAMS: [&str; 4] = [
    "regime.max_deflection_ratio",
    "regime.max_slope",
    "regime.max_asin_argument",
    "regime.max_abs_theta",
];

/// The JSON of a single value for the parameter at dotted `path`: [`toml_to_json`], except
/// that `+inf` at one of [`INF_PARAMS`] is the string `"inf"` (how the solver writes an
/// infinite regime limit in JSON); `-inf` and NaN stay refused as not finite. (`inf` for
/// `regime.max_asin_argument` is then refused by the solver's rule, at most 1.)
fn param_value(path: &str, v: &toml::Value, key: &str) -> Result<Json, KeyError> {
    match v {
        toml::Value::Float(f) if *f == f64::INFINITY && INF_PARAMS.contains(&path) => {
            Ok(Json::from("inf"))
        }
        toml::Value::Float(f) if *f == f64::INFINITY => Err(KeyError::new(
            key,
            "inf is not a finite number (only the regime limits, regime.*, take inf: it switches their check off)",
        )),
        _ => toml_to_json(v, key),
    }
}

/// Merge an override table without presets into the JSON form of parameters.
pub(crate) fn merge_table(
    json: &mut Json,
    table: &toml::Table,
    prefix: &str,
) -> Result<(), KeyError> {
    let obj = json.as_object_mut().expect("Params is a JSON object");
    merge(obj, table, prefix, "")
}

/// Set one dotted parameter in the JSON form of parameters (no presets).
pub(crate) fn set_path(
    json: &mut Json,
    path: &str,
    value: &toml::Value,
    key: &str,
) -> Result<(), KeyError> {
    if let Some(o) = json.as_object_mut() {
        with_optional(o);
        if path == SHOES_KEY {
            let current = o.get(path).cloned().unwrap_or(Json::Null);
            o.insert(path.into(), shoes_value(value, key, &current)?);
            return Ok(());
        }
    }
    let mut slot = json;
    for part in path.split('.') {
        slot = slot
            .as_object_mut()
            .and_then(|o| o.get_mut(part))
            .ok_or_else(|| KeyError::new(key, format!("unknown parameter `{path}`")))?;
    }
    if slot.is_object() {
        return Err(KeyError::new(
            key,
            format!("`{path}` is a table, not a value"),
        ));
    }
    *slot = param_value(path, value, key)?;
    Ok(())
}

/// Deserialise parameters from JSON, naming the failing key.
pub(crate) fn from_json(v: Json, prefix: &str) -> Result<Params, KeyError> {
    serde_path_to_error::deserialize::<_, Params>(v).map_err(|e| {
        let path = e.path().to_string();
        KeyError::new(join(prefix, &path), e.into_inner().to_string())
    })
}

/// Apply an override table: presets first, then every other key. `prefix` is the table's
/// dotted location for error messages (`base`, `axis[1].sets[0]`, or empty for a launch file).
/// `ignore` lists extra keys of the table that are not parameters (e.g. a set's `label`).
pub fn apply_table(
    p: &mut Params,
    table: &toml::Table,
    prefix: &str,
    ignore: &[&str],
) -> Result<(), KeyError> {
    if let Some((m, r)) = model_preset(table, prefix)? {
        *p = p.clone().with_model(m, r);
    }
    let mut json = to_json(p);
    let obj = json.as_object_mut().expect("Params is a JSON object");
    if ignore.is_empty() {
        merge(obj, table, prefix, "")?;
    } else {
        let mut t = table.clone();
        for k in ignore {
            t.remove(*k);
        }
        merge(obj, &t, prefix, "")?;
    }
    *p = from_json(json, prefix)?;
    Ok(())
}

/// Set one (dotted) parameter to a value; `model` takes a model name (Pseudo rigid bodies).
pub fn apply_value(
    p: &mut Params,
    path: &str,
    value: &toml::Value,
    key: &str,
) -> Result<(), KeyError> {
    let mut v = value.clone();
    for part in path.rsplit('.') {
        let mut t = toml::Table::new();
        t.insert(part.to_string(), v);
        v = toml::Value::Table(t);
    }
    let toml::Value::Table(table) = v else {
        unreachable!("built as a table")
    };
    apply_table(p, &table, "", &[]).map_err(|e| KeyError::new(key, e.reason))
}

/// The dotted fields whose values differ between two parameter sets.
pub(crate) fn changed_fields(a: &Params, b: &Params) -> Vec<String> {
    fn walk(prefix: &str, a: &Json, b: &Json, out: &mut Vec<String>) {
        match (a.as_object(), b.as_object()) {
            (Some(x), Some(y)) if prefix != SHOES_KEY => {
                for (k, va) in x {
                    if let Some(vb) = y.get(k) {
                        walk(&join(prefix, k), va, vb, out);
                    }
                }
            }
            _ => {
                if a != b {
                    out.push(prefix.to_string());
                }
            }
        }
    }
    let mut out = Vec::new();
    walk("", &to_json(a), &to_json(b), &mut out);
    out
}

/// The dotted parameter keys a table sets (presets resolved against the defaults).
pub(crate) fn fields_set_by(table: &toml::Table, ignore: &[&str]) -> Vec<String> {
    fn walk(prefix: &str, t: &toml::Table, ignore: &[&str], out: &mut Vec<String>) {
        for (k, v) in t {
            if prefix.is_empty()
                && (k == MODEL_KEY || k == RIGID_KEY || ignore.contains(&k.as_str()))
            {
                continue;
            }
            match v {
                toml::Value::Table(_) if prefix.is_empty() && k == SHOES_KEY => out.push(k.clone()),
                toml::Value::Table(inner) => walk(&join(prefix, k), inner, ignore, out),
                _ => out.push(join(prefix, k)),
            }
        }
    }
    let mut out = Vec::new();
    walk("", table, ignore, &mut out);
    if let Ok(Some((m, r))) = model_preset(table, "") {
        let d = Params::default();
        for f in changed_fields(&d, &d.clone().with_model(m, r)) {
            if !out.contains(&f) {
                out.push(f);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).unwrap()
    }

    #[test]
    fn overrides_fields_nested_and_dotted() {
        let mut p = Params::default();
        apply_table(
            &mut p,
            &table("l_g = 10\nd = 3.0\nsolver.max_steps = 7\nsolver.rtol = 1e-8\n"),
            "base",
            &[],
        )
        .unwrap();
        assert_eq!(p.l_g, 10.0);
        assert_eq!(p.d, 3.0);
        assert_eq!(p.solver.max_steps, 7);
        assert_eq!(p.solver.rtol, 1e-8);
        assert_eq!(p.zeta_f, None);
        apply_table(&mut p, &table("[solver]\nrtol = 1e-5\n"), "base", &[]).unwrap();
        assert_eq!((p.solver.rtol, p.solver.max_steps), (1e-5, 7));
    }

    #[test]
    fn model_preset_then_fields() {
        let mut p = Params::default();
        apply_table(
            &mut p,
            &table("model = \"rigid_elastic\"\nn_g = 3"),
            "",
            &[],
        )
        .unwrap();
        assert_eq!(
            p,
            Params {
                n_g: 3,
                ..Params::case2()
            }
        );
        let mut p = Params::default();
        apply_table(
            &mut p,
            &table("model = \"rigid_rigid\"\nrigid = \"true\""),
            "",
            &[],
        )
        .unwrap();
        assert!(p.rigid_vehicle && p.rigid_guideway);
        let mut p = Params::default();
        apply_table(&mut p, &table("model = \"yao_zhang\""), "", &[]).unwrap();
        assert_eq!(p.pivot, tipoff::PivotTerm::Full);
    }

    #[test]
    fn unknown_key_with_suggestion() {
        let mut p = Params::default();
        let e = apply_table(&mut p, &table("l_gg = 1.0"), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.l_gg");
        assert!(e.reason.contains("unknown parameter"), "{}", e.reason);
        assert!(e.reason.contains("`l_g`"), "{}", e.reason);
        let e = apply_table(&mut p, &table("[solver]\nmax_step = 1"), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.solver.max_step");
        assert!(e.reason.contains("max_steps"), "{}", e.reason);
    }

    #[test]
    fn wrong_types_name_the_key() {
        let mut p = Params::default();
        let e = apply_table(&mut p, &table("l_g = \"eight\""), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.l_g");
        assert!(e.reason.contains("invalid type"), "{}", e.reason);
        let e = apply_table(&mut p, &table("n_v = 2.5"), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.n_v");
        let e = apply_table(&mut p, &table("times = \"later\""), "x", &[]).unwrap_err();
        assert_eq!(e.key, "x.times");
        assert!(e.reason.contains("geometric"), "{}", e.reason);
        let e = apply_table(&mut p, &table("solver = 3"), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.solver");
        let e = apply_table(&mut p, &table("l_g = nan"), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.l_g");
        let e = apply_table(&mut p, &table("model = \"elastic\""), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.model");
        let e = apply_table(&mut p, &table("rigid = \"true\""), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.rigid");
    }

    #[test]
    fn optional_fields_and_integers_as_floats() {
        let mut p = Params::default();
        apply_table(
            &mut p,
            &table("d_r = 0.2\nj = 2000\np_max = 70000"),
            "",
            &[],
        )
        .unwrap();
        assert_eq!(p.d_r, Some(0.2));
        assert_eq!(p.j, Some(2000.0));
        assert_eq!(p.p_max, 7.0e4);
    }

    #[test]
    fn apply_single_values() {
        let mut p = Params::default();
        apply_value(&mut p, "solver.rtol", &toml::Value::Float(1e-7), "axis[0]").unwrap();
        assert_eq!(p.solver.rtol, 1e-7);
        apply_value(
            &mut p,
            "model",
            &toml::Value::String("rigid_rigid".into()),
            "a",
        )
        .unwrap();
        assert_eq!(p.e_g_i_g, tipoff::params::PSEUDO_RIGID_EI);
        let e =
            apply_value(&mut p, "n_g", &toml::Value::Float(1.5), "axis[0].values[2]").unwrap_err();
        assert_eq!(e.key, "axis[0].values[2]");
    }

    /// `shoes` as one word or a per-shoe table (later tables keep the other
    /// shoe's kind), the other optional parameters, and the words a bad value is told.
    #[test]
    fn shoes_and_the_contact_options() {
        use tipoff::{ShoeKind, Shoes};
        let mut p = Params::default();
        apply_table(&mut p, &table("shoes = \"resting\""), "", &[]).unwrap();
        assert_eq!(p.shoes, Shoes::RESTING);
        apply_table(&mut p, &table("shoes = { front = \"captive\" }"), "", &[]).unwrap();
        assert_eq!(
            p.shoes,
            Shoes {
                rear: ShoeKind::Resting,
                front: ShoeKind::Captive
            }
        );
        apply_value(&mut p, "shoes", &toml::Value::String("captive".into()), "a").unwrap();
        assert_eq!(p.shoes, Shoes::CAPTIVE);
        apply_table(
            &mut p,
            &table("restitution = 0.4\nthrust_offset = 0.01\nsolver.max_events = 20\nsolver.chatter_speed = 0.0"),
            "base",
            &[],
        )
        .unwrap();
        assert_eq!((p.restitution, p.thrust_offset), (0.4, 0.01));
        assert_eq!((p.solver.max_events, p.solver.chatter_speed), (20, 0.0));
        assert!(has_optional(&p));
        assert!(!has_optional(&Params::default()));
        let e = apply_table(&mut p, &table("shoes = \"hooked\""), "base", &[]).unwrap_err();
        assert_eq!(e.key, "base.shoes");
        assert!(
            e.reason.contains("`captive`") && e.reason.contains("`resting`"),
            "{}",
            e.reason
        );
        let e = apply_table(
            &mut p,
            &table("shoes = { back = \"resting\" }"),
            "base",
            &[],
        )
        .unwrap_err();
        assert_eq!(e.key, "base.shoes.back");
        assert_eq!(
            fields_set_by(&table("shoes = { rear = \"resting\" }"), &[]),
            ["shoes"]
        );
        assert_eq!(default_at("solver.max_events"), Some(&Json::from(1000)));
        // Tables: the shoes as one cell, the optional solver options last in `solver`.
        let j = table_json(&Params {
            shoes: Shoes {
                rear: ShoeKind::Resting,
                front: ShoeKind::Captive,
            },
            ..Params::default()
        });
        assert_eq!(j["shoes"], "rear:resting front:captive");
        let solver: Vec<&String> = j["solver"].as_object().unwrap().keys().collect();
        assert_eq!(solver[solver.len() - 2..], ["max_events", "chatter_speed"]);
    }

    #[test]
    fn fields_set_by_tables() {
        let f = fields_set_by(
            &table("l_g = 1\nsolver.rtol = 1e-3\nlabel = \"x\""),
            &["label"],
        );
        assert_eq!(f, ["l_g", "solver.rtol"]);
        let f = fields_set_by(&table("model = \"rigid_elastic\""), &[]);
        assert_eq!(f, ["e_v_i_v"]);
        assert!(parameter_names().contains(&"solver.max_steps".to_string()));
        assert_eq!(default_at("solver.max_steps"), Some(&Json::from(50_000)));
        assert_eq!(default_at("zeta_f"), Some(&Json::Null));
        assert_eq!(default_at("nope"), None);
    }
}
