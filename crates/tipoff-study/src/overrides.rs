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
//! are reported with the dotted key, unknown keys with the nearest valid name. In that JSON
//! form ([`to_json`]) a thrust curve is its reference (`"sha256:<64 hex>"`, module
//! [`crate::curves`]), resolved to the shared curve when the parameters are read back
//! ([`from_json`]): the points are never copied per point.

use std::sync::{Arc, OnceLock};

use serde::Deserialize;
use serde_json::{Map, Value as Json};
use tipoff::{Model, Params, Rigid, ThrustCurve};

use crate::alternatives::{self, Alternative};
use crate::curves::{self, Curve};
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

/// The JSON object form of a parameter set (field order as in the struct), the thrust curve
/// as its reference ([`crate::curves`]): what override tables are merged into and every
/// table, record and hash of the engine reads.
pub fn to_json(p: &Params) -> Json {
    let Some(c) = &p.thrust_curve else {
        return inline_json(p);
    };
    let mut j = inline_json(&without_points(p));
    j[crate::motor::KEY] = Json::String(curves::reference(c));
    j
}

/// The solver's own JSON of a parameter set: the thrust curve's points inline (what a launch
/// file may give and `sweep launch` writes).
pub(crate) fn inline_json(p: &Params) -> Json {
    serde_json::to_value(p).expect("Params serialises to JSON")
}

/// The canonical JSON of a point's parameters (a record's `params`, hashed into its resume
/// key): the solver's serde form, byte for byte, with the thrust curve as its reference.
pub(crate) fn canonical(p: &Params) -> String {
    let Some(c) = &p.thrust_curve else {
        return serde_json::to_string(p).expect("Params serialises");
    };
    let text = serde_json::to_string(&without_points(p)).expect("Params serialises");
    let placeholder = format!("\"{}\":{{\"points\":[]}}", crate::motor::KEY);
    let reference = format!("\"{}\":\"{}\"", crate::motor::KEY, curves::reference(c));
    debug_assert_eq!(text.matches(&placeholder).count(), 1);
    text.replacen(&placeholder, &reference, 1)
}

/// `p` with an empty curve in place of its curve: the JSON of the other fields, the curve's
/// key in its place, without serialising the points.
fn without_points(p: &Params) -> Params {
    static EMPTY: OnceLock<Arc<ThrustCurve>> = OnceLock::new();
    let empty = EMPTY.get_or_init(|| Arc::new(ThrustCurve { points: Vec::new() }));
    Params {
        thrust_curve: Some(Arc::clone(empty)),
        ..p.clone()
    }
}

/// Take a curve reference out of the JSON form of parameters (so that the solver's serde
/// form reads the rest): the shared curve it names, or an error naming the key if this
/// process has read no such curve. `None` if the JSON holds no reference.
fn detach_curve(json: &mut Json, prefix: &str) -> Result<Option<Arc<ThrustCurve>>, KeyError> {
    let key = crate::motor::KEY;
    let Some(Json::String(r)) = json.get(key) else {
        return Ok(None);
    };
    let Some(c) = curves::get(r) else {
        return Err(KeyError::new(
            join(prefix, key),
            format!("`{r}` is not a thrust curve this study has read (a curve is named by a motor file, `thrust_curve = \"NAME.eng\"`)"),
        ));
    };
    if let Some(o) = json.as_object_mut() {
        o.insert(key.into(), Json::Null);
    }
    Ok(Some(c))
}

/// Put a detached curve back ([`detach_curve`]), or share an inline one read by serde.
fn attach_curve(p: &mut Params, detached: Option<Arc<ThrustCurve>>) {
    if detached.is_some() {
        p.thrust_curve = detached;
    } else if let Some(c) = p.thrust_curve.take() {
        p.thrust_curve = Some(curves::share(c).1);
    }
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

/// The wind's parameters (issue 25), which the solver leaves out of its JSON without
/// aerodynamics, with their defaults: an override table may set them, and a study's tables
/// list them only if one of its points sets one ([`has_wind`]), so that the tables of every
/// study without wind stay as they were. `aero` is a table of three numbers or nothing
/// ([`AERO_FIELDS`]).
fn wind_defaults() -> [(&'static str, Json); 5] {
    [
        (AERO_KEY, Json::Null),
        ("wind_speed", Json::from(0.0)),
        ("wind_from", Json::from(0.0)),
        ("air_density", Json::from(tipoff::aero::DEFAULT_AIR_DENSITY)),
        ("e_g_i_g_lateral", Json::Null),
    ]
}

/// The aerodynamics' key and its fields, all three required when it is given.
pub const AERO_KEY: &str = "aero";
/// See [`AERO_KEY`].
pub const AERO_FIELDS: [&str; 3] = ["ref_area", "c_n_alpha", "cp_from_nose"];

/// `aero` as a table of its fields, each `null` (unset), where it was `null` (no
/// aerodynamics): what an override table of `aero.*` keys is merged into.
fn open_aero(obj: &mut Map<String, Json>) {
    if let Some(slot @ Json::Null) = obj.get_mut(AERO_KEY) {
        *slot = Json::Object(
            AERO_FIELDS
                .iter()
                .map(|f| (f.to_string(), Json::Null))
                .collect(),
        );
    }
}

/// An `aero` table missing one of its fields: refused naming it (the solver's serde would say
/// "invalid type: null").
fn check_aero(json: &Json, prefix: &str) -> Result<(), KeyError> {
    let Some(Json::Object(a)) = json.get(AERO_KEY) else {
        return Ok(());
    };
    match AERO_FIELDS.iter().find(|f| a.get(**f).is_none_or(Json::is_null)) {
        Some(f) => Err(KeyError::new(
            join(prefix, &format!("{AERO_KEY}.{f}")),
            format!(
                "the aerodynamics need all of aero.ref_area (m^2), aero.c_n_alpha (1/rad) and aero.cp_from_nose (m); `{f}` is not set"
            ),
        )),
        None => Ok(()),
    }
}

/// Whether a parameter set holds any of the [`wind_defaults`] (or `regime.max_aoa`) away
/// from its default.
pub(crate) fn has_wind(p: &Params) -> bool {
    p.aero.is_some()
        || p.wind_speed != 0.0
        || p.wind_from != 0.0
        || p.air_density != tipoff::aero::DEFAULT_AIR_DENSITY
        || p.e_g_i_g_lateral.is_some()
        || p.regime.max_aoa != tipoff::regime::DEFAULT_MAX_AOA
}

/// The `regime.*` limits the solver leaves out of its JSON at their defaults.
fn optional_regime_defaults() -> [(&'static str, Json); 1] {
    [("max_aoa", Json::from(tipoff::regime::DEFAULT_MAX_AOA))]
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
    for (k, v) in optional_defaults().into_iter().chain(wind_defaults()) {
        obj.entry(k).or_insert(v);
    }
    if let Some(Json::Object(s)) = obj.get_mut("solver") {
        for (k, v) in optional_solver_defaults() {
            s.entry(k).or_insert(v);
        }
    }
    if let Some(Json::Object(r)) = obj.get_mut("regime") {
        for (k, v) in optional_regime_defaults() {
            r.entry(k).or_insert(v);
        }
    }
}

/// The solver's JSON of a parameter set ([`inline_json`], the curve's points inline) with
/// every parameter present: the [`optional_defaults`] it leaves out added at their defaults
/// (last, in their order).
pub(crate) fn full_json(p: &Params) -> Json {
    let mut j = inline_json(p);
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
/// curve as one value (`null`, or its motor file and short reference among the study's
/// `curves`, `motors/NAME.eng (sha256:0123456789abcdef)`, [`crate::curves::label_of`]), the
/// ramp's `t_b` and `p_max` `null` (an empty cell) where a curve replaces the ramp, the shoes
/// as one word ([`shoes_text`]), so that every point of a study has the same quantities.
/// The optional parameters come last, in the order of [`optional_defaults`], at every point
/// (the optional `solver.*` ones last in `solver`).
pub(crate) fn table_json(p: &Params, curves: &[Curve]) -> Json {
    let mut j = to_json(p);
    let obj = j.as_object_mut().expect("Params is a JSON object");
    for (k, default) in optional_defaults() {
        let v = obj.shift_remove(k).unwrap_or(default);
        obj.insert(k.into(), v);
    }
    if let Some(c) = &p.thrust_curve {
        obj.insert(
            crate::motor::KEY.into(),
            Json::from(curves::label_of(c, curves)),
        );
        for ramp in ["t_b", "p_max"] {
            obj.insert(ramp.into(), Json::Null);
        }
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

/// The wind's parameters ([`wind_defaults`], `regime.max_aoa`) moved to the end of a table's
/// JSON of parameters (`regime.max_aoa` to the end of `regime`), at their defaults where a
/// point leaves them, `aero` as its three fields (empty cells without aerodynamics): every
/// point of a study with wind has the same quantities.
pub(crate) fn wind_columns(j: &mut Json) {
    let obj = j.as_object_mut().expect("Params is a JSON object");
    for (k, default) in wind_defaults() {
        let v = obj.shift_remove(k).unwrap_or(default);
        obj.insert(k.into(), v);
    }
    open_aero(obj);
    if let Some(Json::Object(r)) = obj.get_mut("regime") {
        for (k, default) in optional_regime_defaults() {
            let v = r.shift_remove(k).unwrap_or(default);
            r.insert(k.into(), v);
        }
    }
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

/// [`default_json`] with every alternative input ([`crate::alternatives`]) beside its field at
/// its default value (`m_v` = 1600 kg, `theta_e_deg`, ...): the names and types a study may
/// give.
fn input_json() -> &'static Json {
    static D: OnceLock<Json> = OnceLock::new();
    D.get_or_init(|| {
        let mut j = default_json().clone();
        open_aero(j.as_object_mut().expect("Params is a JSON object"));
        let p = Params::default();
        for a in &alternatives::ALTERNATIVES {
            let x = a.value_of(&p);
            let (parent, leaf) = match a.key.rsplit_once('.') {
                Some((parent, leaf)) => (&mut j[parent], leaf),
                None => (&mut j, a.key),
            };
            let obj = parent
                .as_object_mut()
                .expect("an alternative's parent is a table");
            obj.insert(leaf.into(), Json::from(x));
        }
        j
    })
}

/// The default JSON value at a dotted path (`None`: no such parameter); an alternative input
/// (`m_v`, `theta_e_deg`) has its default value in its unit.
pub(crate) fn default_at(path: &str) -> Option<&'static Json> {
    let mut v = input_json();
    for part in path.split('.') {
        v = v.as_object()?.get(part)?;
    }
    Some(v)
}

/// Every parameter name, dotted (`l_g`, ..., `solver.method`, ...), the alternative inputs
/// (`m_v`, `theta_e_deg`, ...) included.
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
    walk("", input_json(), &mut out);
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
            // A motor file's curve, resolved by `motor::resolve_table` to its reference,
            // replaces any curve.
            if let Some(r) = v.as_str().filter(|r| curves::get(r).is_some()) {
                obj.insert(k.clone(), Json::from(r));
                continue;
            }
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
        if top && k == AERO_KEY && v.is_table() {
            open_aero(obj);
        }
        let dotted = join(path, k);
        if let Some(a) = alternatives::by_key(&dotted) {
            if table.contains_key(a.field_leaf()) {
                return Err(both_given(a, prefix));
            }
            obj.insert(k.clone(), alternative_value(a, v, &key)?);
            continue;
        }
        if let Some(a) = alternatives::of_field(&dotted) {
            // The field given: an earlier table's alternative of it no longer applies.
            obj.shift_remove(a.leaf());
        }
        let Some(slot) = obj.get_mut(k) else {
            let mut names: Vec<&str> = obj.keys().map(String::as_str).collect();
            if top {
                names.extend([MODEL_KEY, RIGID_KEY]);
            }
            for a in &alternatives::ALTERNATIVES {
                if a.key.rsplit_once('.').map_or("", |(parent, _)| parent) == path {
                    names.push(a.leaf());
                }
            }
            return Err(KeyError::new(
                excerpt(&key),
                unknown_parameter(k, false, names),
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

/// `alternative` and its field given in the same table (`prefix`): refused, naming both.
fn both_given(a: &Alternative, prefix: &str) -> KeyError {
    KeyError::new(
        join(prefix, a.leaf()),
        format!(
            "`{}` and `{}` are the same parameter ({}); give one of them, not both",
            a.leaf(),
            a.field_leaf(),
            a.relation()
        ),
    )
}

/// The pending JSON of an alternative input's value (module [`crate::alternatives`]): a
/// number, finite (or `inf` for a regime limit, the string `"inf"`).
fn alternative_value(a: &Alternative, v: &toml::Value, key: &str) -> Result<Json, KeyError> {
    let x = match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return Err(KeyError::new(
                key,
                format!(
                    "expected a number ({}, {}), not {other}",
                    a.unit,
                    a.relation()
                ),
            ))
        }
    };
    if x == f64::INFINITY && a.takes_inf {
        return Ok(Json::from(limit_inf()));
    }
    match serde_json::Number::from_f64(x).filter(|_| x.is_finite()) {
        Some(n) => Ok(Json::Number(n)),
        None => Err(KeyError::new(
            key,
            format!(
                "{} is not a finite number{}",
                num(x),
                if a.takes_inf && x.is_infinite() {
                    " (only +inf switches a regime limit off)"
                } else {
                    ""
                }
            ),
        )),
    }
}

/// How the solver's JSON writes an infinite regime limit.
const fn limit_inf() -> &'static str {
    "inf"
}

/// Convert every pending alternative input of the parameters' JSON form into its field and
/// remove it (module [`crate::alternatives`]): degrees to radians, `m_v` to `rho_v_a_v = m_v /
/// l_v` with the JSON's own `l_v`.
pub(crate) fn finish(json: &mut Json) -> Result<(), KeyError> {
    for a in &alternatives::ALTERNATIVES {
        let (parent, leaf) = match a.key.rsplit_once('.') {
            Some((parent, leaf)) => (parent, leaf),
            None => ("", a.key),
        };
        let l_v = json.get("l_v").and_then(Json::as_f64).unwrap_or(f64::NAN);
        let obj = match parent {
            "" => json.as_object_mut(),
            p => json.get_mut(p).and_then(Json::as_object_mut),
        };
        let Some(obj) = obj else { continue };
        let Some(pending) = obj.shift_remove(leaf) else {
            continue;
        };
        let x = match &pending {
            Json::String(s) if s == limit_inf() => f64::INFINITY,
            v => v.as_f64().expect("a pending alternative is a number"),
        };
        let y = a.to_field(x, l_v);
        let field = a.field_leaf();
        let value = if y == f64::INFINITY && a.takes_inf {
            Json::from(limit_inf())
        } else {
            let n = serde_json::Number::from_f64(y).filter(|_| y.is_finite());
            Json::Number(n.ok_or_else(|| {
                KeyError::new(
                    a.key,
                    format!(
                        "{} = {} gives {} = {}, not a finite number (l_v = {})",
                        a.key,
                        num(x),
                        a.field,
                        num(y),
                        num(l_v)
                    ),
                )
            })?)
        };
        obj.insert(field.into(), value);
    }
    Ok(())
}

/// Why `name` (dotted) is not a parameter: a quantity derived from the parameters or an output
/// of a launch says so and what to set instead; any other name gets the nearest of
/// `candidates` and the pointer to the list of parameters (`named`: the message names it,
/// where the key does not).
pub(crate) fn unknown_parameter<'a>(
    name: &str,
    named: bool,
    candidates: impl IntoIterator<Item = &'a str>,
) -> String {
    if let Some((_, relation, set)) = DERIVED.iter().find(|(n, ..)| *n == name) {
        return format!("`{name}` is derived ({name} = {relation}), not an input: set {set}");
    }
    if let Some(o) = crate::outputs::find(name) {
        return format!(
            "`{name}` is an output of a launch ({}), not an input; the inputs are listed in docs/PARAMETERS.md (`sweep params`)",
            o.description
        );
    }
    let shown = match named {
        true => format!(" `{}`", excerpt(name)),
        false => String::new(),
    };
    format!(
        "unknown parameter{shown}{}; the parameters are listed in docs/PARAMETERS.md (`sweep params`)",
        suggest(name, candidates)
    )
}

/// The quantities derived from the parameters that are not inputs of a table: name, how it
/// follows, and what to set instead (`mass_ratio` and `rigidity_ratio` are also axes and
/// uncertain quantities of a study, where they set the guideway).
pub(crate) const DERIVED: [(&str, &str, &str); 3] = [
    ("m_g", "rho_g_a_g * l_g", "one of those (rho_g_a_g, the guideway's mass per length, kg/m)"),
    (
        "mass_ratio",
        "m_v / m_g",
        "m_v or rho_v_a_v and rho_g_a_g; or vary it on an axis, `param = \"mass_ratio\"`, which sets rho_g_a_g",
    ),
    (
        "rigidity_ratio",
        "e_v_i_v / e_g_i_g",
        "e_v_i_v and e_g_i_g; or vary it on an axis, `param = \"rigidity_ratio\"`, which sets e_g_i_g",
    ),
];

/// The parameters that take `inf`: the regime limits, where it switches the check off
/// (docs/REGIME.md). Every other number must be finite.
pub(crate) const INF_PARAMS: [&str; 5] = [
    "regime.max_deflection_ratio",
    "regime.max_slope",
    "regime.max_asin_argument",
    "regime.max_abs_theta",
    "regime.max_aoa",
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
    if let Some(a) = alternatives::by_key(path) {
        let v = alternative_value(a, value, key)?;
        let slot = match a.key.rsplit_once('.') {
            Some((parent, _)) => json.get_mut(parent),
            None => Some(&mut *json),
        };
        let obj = slot
            .and_then(Json::as_object_mut)
            .expect("an alternative's parent is a table");
        obj.insert(a.leaf().into(), v);
        return Ok(());
    }
    if let Some(a) = alternatives::of_field(path) {
        // The field given: an earlier alternative of it no longer applies.
        let parent = match a.key.rsplit_once('.') {
            Some((parent, _)) => json.get_mut(parent),
            None => Some(&mut *json),
        };
        if let Some(o) = parent.and_then(Json::as_object_mut) {
            o.shift_remove(a.leaf());
        }
    }
    if let Some(o) = json.as_object_mut() {
        with_optional(o);
        if path.starts_with("aero.") {
            open_aero(o);
        }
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

/// The JSON form of `base` with the alternative inputs its table `table` gives still pending
/// (module [`crate::alternatives`]): the start of every point's resolution, so that `[base]`'s
/// `m_v` holds the mass while an axis varies `l_v`.
pub(crate) fn pending_json(base: &Params, table: &toml::Table) -> Json {
    let mut json = to_json(base);
    for a in &alternatives::ALTERNATIVES {
        let value = match a.key.rsplit_once('.') {
            Some((parent, leaf)) => table
                .get(parent)
                .and_then(toml::Value::as_table)
                .and_then(|t| t.get(leaf)),
            None => table.get(a.key),
        };
        if let Some(v) = value {
            // Checked when [base] was applied: the value is a number.
            set_path(&mut json, a.key, v, a.key).expect("[base]'s alternative was checked");
        }
    }
    json
}

/// Deserialise parameters from JSON, naming the failing key; pending alternative inputs are
/// converted first ([`finish`]), a curve reference is resolved to the shared curve and an
/// inline curve shared ([`crate::curves`]).
pub(crate) fn from_json(mut v: Json, prefix: &str) -> Result<Params, KeyError> {
    finish(&mut v)?;
    check_aero(&v, prefix)?;
    let curve = detach_curve(&mut v, prefix)?;
    let mut p = match Params::deserialize(&v) {
        Ok(p) => p,
        Err(_) => serde_path_to_error::deserialize::<_, Params>(v).map_err(|e| {
            let path = e.path().to_string();
            KeyError::new(join(prefix, &path), e.into_inner().to_string())
        })?,
    };
    attach_curve(&mut p, curve);
    Ok(p)
}

/// Whether the JSON form of parameters reads back as parameters (pending alternatives
/// converted, [`finish`]): the cheap check before [`from_json`]'s error path.
pub(crate) fn reads_back(mut v: Json) -> bool {
    finish(&mut v).is_ok() && detach_curve(&mut v, "").is_ok() && Params::deserialize(&v).is_ok()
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

/// The dotted parameter keys a table sets (presets resolved against the defaults; an
/// alternative input as the field it sets, `m_v` as `rho_v_a_v`).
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
                _ => out.push(alternatives::field_of(&join(prefix, k)).to_string()),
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
        let j = table_json(
            &Params {
                shoes: Shoes {
                    rear: ShoeKind::Resting,
                    front: ShoeKind::Captive,
                },
                ..Params::default()
            },
            &[],
        );
        assert_eq!(j["shoes"], "rear:resting front:captive");
        let solver: Vec<&String> = j["solver"].as_object().unwrap().keys().collect();
        assert_eq!(solver[solver.len() - 2..], ["max_events", "chatter_speed"]);
    }

    /// The designer's inputs: `m_v` and the degree keys resolve to the fields, bit for bit
    /// as the conversion of `crate::alternatives` computes them; both spellings in one table
    /// are refused naming both; a later field replaces an earlier alternative.
    #[test]
    fn alternative_inputs() {
        let mut p = Params::default();
        apply_table(
            &mut p,
            &table(
                "m_v = 80
l_v = 3.0
theta_e_deg = 85
heading_deg = 90.0
[regime]
max_slope_deg = inf
max_abs_theta_deg = 10",
            ),
            "",
            &[],
        )
        .unwrap();
        assert_eq!(p.rho_v_a_v, 80.0 / 3.0);
        assert_eq!(p.m_v(), 80.0);
        assert_eq!(p.theta_e, 85f64.to_radians());
        assert_eq!(p.heading, std::f64::consts::FRAC_PI_2);
        assert_eq!(p.regime.max_slope, f64::INFINITY);
        assert_eq!(p.regime.max_abs_theta, 10f64.to_radians());
        // Dotted keys and the same through apply_value (axes).
        let mut q = Params::default();
        apply_value(
            &mut q,
            "regime.max_abs_theta_deg",
            &toml::Value::Integer(10),
            "a",
        )
        .unwrap();
        assert_eq!(q.regime.max_abs_theta, 10f64.to_radians());
        // m_v uses the table's l_v whatever the order of the keys.
        let mut q = Params::default();
        apply_table(
            &mut q,
            &table(
                "l_v = 3.0
m_v = 80",
            ),
            "",
            &[],
        )
        .unwrap();
        assert_eq!(q.rho_v_a_v, p.rho_v_a_v);
        for (text, key, other) in [
            (
                "m_v = 80
rho_v_a_v = 20",
                "base.m_v",
                "rho_v_a_v",
            ),
            (
                "theta_e = 0.5
theta_e_deg = 30",
                "base.theta_e_deg",
                "theta_e",
            ),
            (
                "regime.max_slope = 0.1
regime.max_slope_deg = 5",
                "base.regime.max_slope_deg",
                "max_slope",
            ),
        ] {
            let e = apply_table(&mut Params::default(), &table(text), "base", &[]).unwrap_err();
            assert_eq!(e.key, key, "{text}");
            assert!(
                e.reason.contains(other) && e.reason.contains("not both"),
                "{}",
                e.reason
            );
        }
        let e = apply_table(
            &mut Params::default(),
            &table("theta_e_deg = \"85 deg\""),
            "base",
            &[],
        )
        .unwrap_err();
        assert_eq!(e.key, "base.theta_e_deg");
        assert!(e.reason.contains("expected a number (deg"), "{}", e.reason);
        let e = apply_table(&mut Params::default(), &table("m_v = inf"), "base", &[]).unwrap_err();
        assert!(e.reason.contains("not a finite number"), "{}", e.reason);
        // A later field replaces the pending alternative of an earlier table.
        let mut j = to_json(&Params::default());
        set_path(&mut j, "m_v", &toml::Value::Float(80.0), "a").unwrap();
        set_path(&mut j, "rho_v_a_v", &toml::Value::Float(10.0), "b").unwrap();
        assert_eq!(from_json(j, "").unwrap().rho_v_a_v, 10.0);
        assert_eq!(
            fields_set_by(
                &table(
                    "m_v = 1
theta_e_deg = 2"
                ),
                &[]
            ),
            ["rho_v_a_v", "theta_e"]
        );
        assert_eq!(default_at("m_v"), Some(&Json::from(1600.0)));
        assert!(parameter_names().contains(&"regime.max_abs_theta_deg".to_string()));
    }

    /// A derived name or an output given as a key says what it is; other unknown keys point
    /// to the list of parameters.
    #[test]
    fn unknown_keys_explain_themselves() {
        let reason = |t: &str| {
            apply_table(&mut Params::default(), &table(t), "base", &[])
                .unwrap_err()
                .reason
        };
        let r = reason("m_g = 900");
        assert!(
            r.contains("`m_g` is derived (m_g = rho_g_a_g * l_g)"),
            "{r}"
        );
        assert!(reason("mass_ratio = 2").contains("param = \"mass_ratio\""));
        let r = reason("theta_deg = 1");
        assert!(r.contains("is an output of a launch"), "{r}");
        let r = reason("shoe_spacing = 2");
        assert!(
            r.contains("docs/PARAMETERS.md") && r.contains("`sweep params`"),
            "{r}"
        );
        assert!(reason("m_vv = 2").contains("did you mean `m_v`?"));
        assert!(reason("regime.max_slope_dg = 2").contains("did you mean `max_slope_deg`?"));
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
