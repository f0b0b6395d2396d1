//! Study files: parsing, checking and expansion into a [`Plan`] of resolved launches.
//!
//! The format is documented in `studies/README.md`. In short:
//!
//! ```toml
//! [study]                      # optional
//! name = "guideway_length"     # default: the file stem; names results/<name>/
//! combine = "product"          # or "zip"; axes may also share a `group` to be zipped
//! max_points = 20000           # cap on the grid size (default 20000, at most 200000)
//! on_invalid = "error"         # or "record": invalid points become rows with status "invalid"
//!
//! [base]                       # overrides of Params::default() (Table 1), any field
//! n_v = 10                     # and the presets `model`, `rigid`
//!
//! [[axis]]                     # a parameter, by index: from, to, steps (intervals) or points
//! param = "l_g"
//! from = 4.0
//! to = 12.0
//! steps = 80
//!
//! [[axis]]                     # a categorical axis of named parameter sets
//! name = "ei"
//! sets = [ { label = "EI01", e_v_i_v = 1.2e6, e_g_i_g = 1.2e7 }, ... ]
//!
//! [couplings]
//! r1_d = "follows_d"           # keep r_1 = r1_d / d of [base] as d varies (default "fixed")
//!
//! [outputs]
//! columns = ["theta_deg", "theta_dot_deg"]   # or "all"; default: outputs::DEFAULT_COLUMNS
//! matrices = ["theta_deg"]                   # two-dimensional studies; default: the columns
//! ```
//!
//! Resolution of a point: `Params::default()`, then `[base]`, then each axis's value in axis
//! order, then the couplings (`r1_d` follows `d`) and the derived ratio axes
//! (`rho_g A_g = m_v / (M_r L_g)`, `E_g I_g = E_v I_v / R_r`, computed from the point's own
//! `m_v`, `L_g`, `E_v I_v`). `zeta_F` and `d_R` are never pinned by a study unless it says so
//! explicitly: `zeta_f` is rejected everywhere (the solver derives `L_g - d - zeta_R`), and
//! `d_r`/`j` may not be fixed in `[base]` or a set while an axis varies what their defaults
//! follow (`d`, `l_v`; `rho_v_a_v`, `l_v`).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value as Json;
use sha2::{Digest, Sha256};
use tipoff::{ParamError, Params};

use crate::axis::{self, Scale};
use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides::{self, join, KeyError};

/// Default cap on the number of points of a study.
pub const DEFAULT_MAX_POINTS: usize = 20_000;
/// Largest cap a study may set with `study.max_points`.
pub const HARD_MAX_POINTS: usize = 200_000;

/// Names of the derived ratio axes.
pub const MASS_RATIO: &str = "mass_ratio";
/// See [`MASS_RATIO`].
pub const RIGIDITY_RATIO: &str = "rigidity_ratio";

/// Column names the table reserves.
const RESERVED: &[&str] = &["index", "status", "error"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    #[serde(default)]
    study: StudySection,
    #[serde(default)]
    base: toml::Table,
    #[serde(default)]
    axis: Vec<AxisSpec>,
    #[serde(default)]
    couplings: Couplings,
    #[serde(default)]
    outputs: OutputsSpec,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct StudySection {
    name: Option<String>,
    description: Option<String>,
    #[serde(default)]
    combine: Combine,
    max_points: Option<usize>,
    #[serde(default)]
    on_invalid: OnInvalid,
}

/// How axes without a `group` combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Cartesian product, first axis slowest (default).
    #[default]
    Product,
    /// All axes zipped: point `i` takes value `i` of every axis.
    Zip,
}

/// What to do with expanded points that fail `Params::validate`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OnInvalid {
    /// Refuse the study (exit 2) before anything runs (default).
    #[default]
    Error,
    /// Run the valid points; the invalid ones are rows with status `invalid` (exit 1).
    Record,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisSpec {
    param: Option<String>,
    name: Option<String>,
    values: Option<toml::Value>,
    from: Option<f64>,
    to: Option<f64>,
    steps: Option<usize>,
    points: Option<usize>,
    scale: Option<Scale>,
    sets: Option<Vec<toml::Table>>,
    group: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeSpec {
    from: Option<f64>,
    to: Option<f64>,
    steps: Option<usize>,
    points: Option<usize>,
    scale: Option<Scale>,
}

/// The study's `[couplings]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Couplings {
    /// How `r1_d` (rear shoe to centre of gravity) behaves when `d` varies.
    #[serde(default)]
    pub r1_d: R1Coupling,
}

/// See [`Couplings::r1_d`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum R1Coupling {
    /// `r1_d` keeps its value (default).
    #[default]
    Fixed,
    /// `r1_d = d * (r1_d / d)` of `[base]`: the ratio `r_1` is kept (Section 4 d study).
    FollowsD,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct OutputsSpec {
    columns: Option<toml::Value>,
    matrices: Option<toml::Value>,
}

/// What an axis varies.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisKind {
    /// A `Params` field (dotted) or the `model` preset.
    Param(String),
    /// `M_r`: sets `rho_g_a_g = m_v / (M_r l_g)`.
    MassRatio,
    /// `R_r`: sets `e_g_i_g = e_v_i_v / R_r`.
    RigidityRatio,
    /// Named parameter sets.
    Sets,
}

/// One value of an axis.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisValue {
    /// A parameter value.
    Value(toml::Value),
    /// A ratio of a derived axis.
    Ratio(f64),
    /// A named parameter set.
    Set {
        /// Its label.
        label: String,
        /// Its overrides (without `label`).
        table: toml::Table,
        /// The fields it sets.
        fields: Vec<String>,
    },
}

impl AxisValue {
    /// The value as it appears in the table (number, string, or the set's label).
    pub fn label(&self) -> Json {
        match self {
            AxisValue::Value(v) => overrides::toml_to_json(v, "").unwrap_or(Json::Null),
            AxisValue::Ratio(r) => {
                serde_json::Number::from_f64(*r).map_or(Json::Null, Json::Number)
            }
            AxisValue::Set { label, .. } => Json::String(label.clone()),
        }
    }
}

/// One axis of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Column name.
    pub name: String,
    /// What it varies.
    pub kind: AxisKind,
    /// Its values, in order.
    pub values: Vec<AxisValue>,
    /// How the values were given (for `sweep check`).
    pub spec: String,
    /// Dotted fields the axis sets (union over its values).
    pub fields: Vec<String>,
}

/// A dimension of the grid: one axis, or several zipped axes of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Dim {
    /// Indices into [`Plan::axes`].
    pub axes: Vec<usize>,
    /// Number of values.
    pub len: usize,
}

/// One expanded point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Grid index (row-major over the dimensions, first slowest).
    pub index: usize,
    /// Value index of each axis.
    pub coords: Vec<usize>,
    /// The resolved parameters.
    pub params: Params,
    /// Their canonical JSON.
    pub params_json: String,
    /// SHA-256 of `params_json` (hex): the input of the plan hash and the point key.
    pub params_sha256: String,
    /// Why the point is invalid (only with `on_invalid = "record"`).
    pub invalid: Option<ParamError>,
}

/// A checked, expanded study.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The study file.
    pub path: PathBuf,
    /// Its file name (what the tables record, so that they do not depend on the cwd).
    pub file_name: String,
    /// Study name (`[study] name` or the file stem).
    pub name: String,
    /// `[study] description`.
    pub description: Option<String>,
    /// SHA-256 of the study file's bytes.
    pub study_sha256: String,
    /// SHA-256 of the plan: the resolved parameters of every point in grid order. Edits that
    /// change no launch (comments, `[outputs]`) keep it.
    pub plan_sha256: String,
    /// `[base]` applied to the defaults.
    pub base: Params,
    /// The axes, in file order.
    pub axes: Vec<Axis>,
    /// The grid's dimensions.
    pub dims: Vec<Dim>,
    /// `[study] combine`.
    pub combine: Combine,
    /// `[couplings]`.
    pub couplings: Couplings,
    /// `[study] on_invalid`.
    pub on_invalid: OnInvalid,
    /// Selected table columns.
    pub columns: Vec<&'static Output>,
    /// Outputs that get contour matrices (two-dimensional studies).
    pub matrices: Vec<&'static Output>,
    /// Every point, in grid order.
    pub points: Vec<Point>,
}

/// SHA-256 of bytes, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

impl Plan {
    /// Read, check and expand a study file.
    pub fn from_file(path: &Path) -> Result<Plan, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Plan::from_str(&text, path)
    }

    /// Check and expand a study given as text; `path` names it in messages and gives the
    /// default name.
    pub fn from_str(text: &str, path: &Path) -> Result<Plan, StudyError> {
        let file: StudyFile = match toml::from_str(text) {
            Ok(f) => f,
            Err(source) => {
                // A parameter file (`sweep launch`) given to a study command?
                if let Ok(t) = toml::from_str::<toml::Table>(text) {
                    let known = ["study", "base", "axis", "couplings", "outputs"];
                    if let Some(k) = t.keys().find(|k| {
                        !known.contains(&k.as_str())
                            && (overrides::default_at(k).is_some()
                                || *k == overrides::MODEL_KEY
                                || *k == overrides::RIGID_KEY)
                    }) {
                        return Err(StudyError::key(
                            path,
                            k.as_str(),
                            "a parameter at the top level: in a study, parameters go in [base] or on an [[axis]]; a file of top-level parameters is a parameter file for `sweep launch`",
                        ));
                    }
                }
                return Err(StudyError::Toml {
                    path: path.to_path_buf(),
                    what: "study file",
                    source: Box::new(source),
                });
            }
        };
        Builder { path }.build(file, text)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the plan has no points (never: a study without axes has one).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// `name = value, ...` of a point's axis values.
    pub fn coords_text(&self, coords: &[usize]) -> String {
        coords_text(&self.axes, coords)
    }

    /// Number of points that are invalid (recorded, `on_invalid = "record"`).
    pub fn invalid_count(&self) -> usize {
        self.points.iter().filter(|p| p.invalid.is_some()).count()
    }

    /// `81 (l_g) x 3 (ei)`.
    pub fn shape_text(&self) -> String {
        if self.dims.is_empty() {
            return "no axes".into();
        }
        self.dims
            .iter()
            .map(|d| {
                let names: Vec<&str> = d.axes.iter().map(|&a| self.axes[a].name.as_str()).collect();
                if names.len() == 1 {
                    format!("{} ({})", d.len, names[0])
                } else {
                    format!("{} ({} zipped)", d.len, names.join(", "))
                }
            })
            .collect::<Vec<_>>()
            .join(" x ")
    }
}

/// `name = value, ...` of axis values.
fn coords_text(axes: &[Axis], coords: &[usize]) -> String {
    if axes.is_empty() {
        return "no axes".into();
    }
    axes.iter()
        .zip(coords)
        .map(|(a, &i)| format!("{} = {}", a.name, json_text(&a.values[i].label())))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A JSON value as plain text (strings unquoted).
pub(crate) fn json_text(v: &Json) -> String {
    match v {
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

struct Builder<'a> {
    path: &'a Path,
}

impl Builder<'_> {
    fn err(&self, key: impl Into<String>, reason: impl Into<String>) -> StudyError {
        StudyError::key(self.path, key, reason)
    }

    fn key_err(&self, e: KeyError) -> StudyError {
        self.err(e.key, e.reason)
    }

    fn build(&self, file: StudyFile, text: &str) -> Result<Plan, StudyError> {
        let path = self.path;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into());
        let name = file.study.name.clone().unwrap_or(stem);
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
            || name.starts_with('.')
        {
            let origin = if file.study.name.is_some() {
                "`[study] name`"
            } else {
                "the study name (the file stem, unless `[study] name` is set)"
            };
            return Err(self.err(
                "study.name",
                format!("{origin} `{name}` must be letters, digits, `_`, `-`, `.` (it names the results directory)"),
            ));
        }

        // [base]
        let mut base = Params::default();
        overrides::apply_table(&mut base, &file.base, "base", &[]).map_err(|e| self.key_err(e))?;
        let base_fields = overrides::fields_set_by(&file.base, &[]);
        if base_fields.iter().any(|f| f == "zeta_f") {
            return Err(self.err("base.zeta_f", ZETA_F_DERIVED));
        }

        // Axes.
        let mut axes = Vec::new();
        for (a, spec) in file.axis.iter().enumerate() {
            axes.push(self.axis(a, spec, &base)?);
        }
        for (a, ax) in axes.iter().enumerate() {
            if RESERVED.contains(&ax.name.as_str()) || outputs::find(&ax.name).is_some() {
                return Err(self.err(
                    format!("axis[{a}].name"),
                    format!("`{}` is a column name the table reserves for an output or its own use; name the axis otherwise", ax.name),
                ));
            }
            if axes[..a].iter().any(|b| b.name == ax.name) {
                return Err(self.err(
                    format!("axis[{a}].name"),
                    format!("two axes are named `{}`; give one a `name`", ax.name),
                ));
            }
        }

        // Dimensions.
        let combine = file.study.combine;
        let mut dims: Vec<(Option<String>, Dim)> = Vec::new();
        for (a, spec) in file.axis.iter().enumerate() {
            let group = match (combine, &spec.group) {
                (Combine::Zip, Some(_)) => {
                    return Err(self.err(
                        format!("axis[{a}].group"),
                        "with combine = \"zip\" every axis is zipped already; remove `group` or use combine = \"product\"",
                    ))
                }
                (Combine::Zip, None) => Some(String::new()),
                (Combine::Product, g) => g.clone(),
            };
            let len = axes[a].values.len();
            match dims.iter_mut().find(|(g, _)| g.is_some() && *g == group) {
                Some((g, d)) => {
                    if d.len != len {
                        let other = d.axes[0];
                        let key = if combine == Combine::Zip {
                            "study.combine".to_string()
                        } else {
                            format!("axis[{a}].group")
                        };
                        return Err(self.err(
                            key,
                            format!(
                                "zipped axes need equal lengths: `{}` has {} values, `{}` has {len}{}",
                                axes[other].name,
                                d.len,
                                axes[a].name,
                                g.as_deref()
                                    .filter(|g| !g.is_empty())
                                    .map(|g| format!(" (group `{g}`)"))
                                    .unwrap_or_default()
                            ),
                        ));
                    }
                    d.axes.push(a);
                }
                None => dims.push((group, Dim { axes: vec![a], len })),
            }
        }
        let dims: Vec<Dim> = dims.into_iter().map(|(_, d)| d).collect();

        // Size cap, before anything is expanded.
        let cap = match file.study.max_points {
            Some(m) if m == 0 || m > HARD_MAX_POINTS => {
                return Err(self.err(
                    "study.max_points",
                    format!("must lie in 1..={HARD_MAX_POINTS}"),
                ))
            }
            Some(m) => m,
            None => DEFAULT_MAX_POINTS,
        };
        let total = dims
            .iter()
            .try_fold(1usize, |acc, d| acc.checked_mul(d.len))
            .filter(|&t| t <= cap);
        let Some(total) = total else {
            let sizes: Vec<String> = dims.iter().map(|d| d.len.to_string()).collect();
            let product: f64 = dims.iter().map(|d| d.len as f64).product();
            return Err(self.err(
                "study.max_points",
                format!(
                    "the grid has {product:.0} points ({}), above the cap of {cap}{}",
                    sizes.join(" x "),
                    if cap < HARD_MAX_POINTS {
                        format!(
                            "; raise study.max_points (at most {HARD_MAX_POINTS}) if that is meant"
                        )
                    } else {
                        "; split the study".to_string()
                    }
                ),
            ));
        };

        // Couplings and conflicts.
        self.conflicts(&axes, &base_fields, file.couplings)?;

        // Outputs.
        let columns = self.output_list("outputs.columns", file.outputs.columns.as_ref(), None)?;
        let matrices = self.output_list(
            "outputs.matrices",
            file.outputs.matrices.as_ref(),
            Some(&columns),
        )?;

        // Expansion.
        let mut points = Vec::with_capacity(total);
        let mut invalid: Vec<(usize, ParamError)> = Vec::new();
        let mut coords = vec![0usize; axes.len()];
        let base_json = overrides::to_json(&base);
        let mut plan_hasher = Sha256::new();
        plan_hasher.update(b"sweep plan v1\n");
        for index in 0..total {
            let mut rem = index;
            for d in dims.iter().rev() {
                let i = rem % d.len;
                rem /= d.len;
                for &a in &d.axes {
                    coords[a] = i;
                }
            }
            let params = self.resolve(&base, &base_json, &axes, &coords, file.couplings)?;
            let params_json = serde_json::to_string(&params).expect("Params serialises");
            let params_sha256 = sha256_hex(params_json.as_bytes());
            plan_hasher.update(params_sha256.as_bytes());
            let bad = params.validate().err();
            if let Some(e) = &bad {
                invalid.push((index, e.clone()));
            }
            points.push(Point {
                index,
                coords: coords.clone(),
                params,
                params_json,
                params_sha256,
                invalid: bad,
            });
        }
        if file.study.on_invalid == OnInvalid::Error {
            if let Some((index, e)) = invalid.first() {
                let p = &points[*index];
                let set_by = source_of(e.field, &axes, &p.coords, &base_fields, file.couplings)
                    .map(|s| format!(" (`{}` set by {s})", e.field))
                    .unwrap_or_default();
                return Err(StudyError::InvalidPoint {
                    path: path.to_path_buf(),
                    index: *index,
                    coords: coords_text(&axes, &p.coords),
                    set_by,
                    count: invalid.len(),
                    total,
                    source: Box::new(e.clone()),
                });
            }
        }
        let plan_sha256 = hex(&plan_hasher.finalize());

        Ok(Plan {
            path: path.to_path_buf(),
            file_name: path
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            name,
            description: file.study.description,
            study_sha256: sha256_hex(text.as_bytes()),
            plan_sha256,
            base,
            axes,
            dims,
            combine,
            couplings: file.couplings,
            on_invalid: file.study.on_invalid,
            columns,
            matrices,
            points,
        })
    }

    fn axis(&self, a: usize, spec: &AxisSpec, base: &Params) -> Result<Axis, StudyError> {
        let base_json = overrides::to_json(base);
        let at = |k: &str| format!("axis[{a}].{k}");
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

        if let Some(sets) = &spec.sets {
            if spec.param.is_some() {
                return Err(self.err(
                    at("param"),
                    "a categorical axis (`sets`) sets its own parameters; remove `param`",
                ));
            }
            if spec.scale.is_some() {
                return Err(self.err(at("scale"), "`scale` applies to ranges only"));
            }
            let name = spec.name.clone().ok_or_else(|| {
                self.err(at("name"), "a categorical axis needs a `name` (its column)")
            })?;
            if sets.is_empty() {
                return Err(self.err(at("sets"), "needs at least one set"));
            }
            let mut values = Vec::new();
            let mut fields = Vec::new();
            for (i, t) in sets.iter().enumerate() {
                let key = format!("axis[{a}].sets[{i}]");
                let label = match t.get("label") {
                    Some(toml::Value::String(s)) if !s.is_empty() => s.clone(),
                    Some(_) => {
                        return Err(self.err(join(&key, "label"), "must be a non-empty string"))
                    }
                    None => {
                        return Err(
                            self.err(key, "every set needs a `label` (its name in the table)")
                        )
                    }
                };
                if values
                    .iter()
                    .any(|v| matches!(v, AxisValue::Set { label: l, .. } if *l == label))
                {
                    return Err(self.err(
                        join(&key, "label"),
                        format!("two sets are labelled `{label}`"),
                    ));
                }
                let mut check = base.clone();
                overrides::apply_table(&mut check, t, &key, &["label"])
                    .map_err(|e| self.key_err(e))?;
                let set_fields = overrides::fields_set_by(t, &["label"]);
                for f in &set_fields {
                    if f == "zeta_f" {
                        return Err(self.err(join(&key, "zeta_f"), ZETA_F_DERIVED));
                    }
                    if !fields.contains(f) {
                        fields.push(f.clone());
                    }
                }
                let mut table = t.clone();
                table.remove("label");
                values.push(AxisValue::Set {
                    label,
                    table,
                    fields: set_fields,
                });
            }
            let labels: Vec<String> = values.iter().map(|v| json_text(&v.label())).collect();
            return Ok(Axis {
                name,
                kind: AxisKind::Sets,
                spec: format!("{} sets: {}", values.len(), labels.join(", ")),
                values,
                fields,
            });
        }

        let param = spec.param.clone().ok_or_else(|| {
            self.err(
                at("param"),
                "an axis needs `param` (a parameter, `mass_ratio` or `rigidity_ratio`) or `sets`",
            )
        })?;
        let kind = match param.as_str() {
            MASS_RATIO => AxisKind::MassRatio,
            RIGIDITY_RATIO => AxisKind::RigidityRatio,
            "zeta_f" => return Err(self.err(at("param"), ZETA_F_DERIVED)),
            overrides::RIGID_KEY => {
                return Err(self.err(
                    at("param"),
                    "`rigid` goes with `model`; vary the model with a categorical axis (`sets = [{ label = ..., model = ..., rigid = ... }]`)",
                ))
            }
            overrides::MODEL_KEY => AxisKind::Param(param.clone()),
            p => match overrides::default_at(p) {
                Some(v) if !v.is_object() => AxisKind::Param(param.clone()),
                _ => {
                    let names = overrides::parameter_names();
                    let mut all: Vec<&str> = names.iter().map(String::as_str).collect();
                    all.extend([MASS_RATIO, RIGIDITY_RATIO, overrides::MODEL_KEY]);
                    return Err(self.err(
                        at("param"),
                        format!("unknown parameter `{p}`{}", overrides::suggest(p, all)),
                    ));
                }
            },
        };
        let derived = matches!(kind, AxisKind::MassRatio | AxisKind::RigidityRatio);
        let name = spec.name.clone().unwrap_or_else(|| param.clone());
        if name.is_empty() {
            return Err(self.err(at("name"), "must not be empty"));
        }

        // Range given inline as `values = { from, to, steps }`?
        let (raw_values, range) = match &spec.values {
            Some(toml::Value::Array(v)) => (Some(v.clone()), None),
            Some(t @ toml::Value::Table(_)) => {
                let r: RangeSpec = t.clone().try_into().map_err(|e: toml::de::Error| {
                    self.err(at("values"), e.message().to_string())
                })?;
                if spec.scale.is_some() {
                    return Err(
                        self.err(at("scale"), "give `scale` inside the `values` range table")
                    );
                }
                (None, Some(r))
            }
            Some(_) => {
                return Err(self.err(
                    at("values"),
                    "expected an array of values or a range table { from, to, steps }",
                ))
            }
            None => (
                None,
                Some(RangeSpec {
                    from: spec.from,
                    to: spec.to,
                    steps: spec.steps,
                    points: spec.points,
                    scale: spec.scale,
                }),
            ),
        };

        let (values, spec_text): (Vec<toml::Value>, String) = if let Some(vals) = raw_values {
            if spec.scale.is_some() {
                return Err(self.err(at("scale"), "`scale` applies to ranges only"));
            }
            if vals.is_empty() {
                return Err(self.err(at("values"), "needs at least one value"));
            }
            (vals.clone(), format!("{} values", vals.len()))
        } else {
            let r = range.expect("a range");
            let key_base = if spec.values.is_some() {
                at("values")
            } else {
                format!("axis[{a}]")
            };
            let k = |f: &str| join(&key_base, f);
            let from = r
                .from
                .ok_or_else(|| self.err(k("from"), "a range needs `from`"))?;
            let to =
                r.to.ok_or_else(|| self.err(k("to"), "a range needs `to`"))?;
            for (f, v) in [("from", from), ("to", to)] {
                if !v.is_finite() {
                    return Err(self.err(k(f), "must be a finite number"));
                }
            }
            let n = match (r.steps, r.points) {
                (Some(_), Some(_)) => {
                    return Err(self.err(
                        k("points"),
                        "give `steps` (intervals) or `points` (values), not both",
                    ))
                }
                (Some(s), None) if s >= 1 => s,
                (Some(_), None) => {
                    return Err(self.err(k("steps"), "must be >= 1 (the number of intervals)"))
                }
                (None, Some(p)) if p >= 2 => p - 1,
                (None, Some(_)) => {
                    return Err(self.err(
                        k("points"),
                        "must be >= 2 (the number of values, ends included)",
                    ))
                }
                (None, None) => {
                    return Err(self.err(
                        k("steps"),
                        "a range needs `steps` (intervals) or `points` (values)",
                    ))
                }
            };
            if from == to {
                return Err(self.err(k("to"), "must differ from `from`"));
            }
            let scale = r.scale.unwrap_or_default();
            if scale == Scale::Log && (from <= 0.0 || to <= 0.0) {
                let f = if from <= 0.0 { "from" } else { "to" };
                return Err(self.err(k(f), "a log range needs both ends > 0"));
            }
            if n > HARD_MAX_POINTS {
                return Err(self.err(
                    k("steps"),
                    format!("at most {HARD_MAX_POINTS} values per axis"),
                ));
            }
            let xs = axis::range(from, to, n, scale);
            let integer = matches!(&kind, AxisKind::Param(p) if overrides::default_at(p).is_some_and(|v| v.is_u64() || v.is_i64()));
            if let AxisKind::Param(p) = &kind {
                match overrides::default_at(p) {
                    Some(v) if v.is_number() || v.is_null() => {}
                    _ => {
                        return Err(self.err(
                            format!("axis[{a}].param"),
                            format!("`{p}` is not a number; list its values with `values = [...]`"),
                        ))
                    }
                }
            }
            let mut vals = Vec::with_capacity(xs.len());
            for (i, x) in xs.iter().enumerate() {
                if integer {
                    if x.fract() != 0.0 {
                        return Err(self.err(
                            k("steps"),
                            format!(
                                "`{param}` takes whole numbers, but value {i} of the range is {x}"
                            ),
                        ));
                    }
                    vals.push(toml::Value::Integer(*x as i64));
                } else {
                    vals.push(toml::Value::Float(*x));
                }
            }
            let scale_text = match scale {
                Scale::Linear => "linear",
                Scale::Log => "log",
            };
            (
                vals,
                format!(
                    "{} values, {from} .. {to} ({scale_text}, {n} intervals)",
                    n + 1
                ),
            )
        };

        let mut out = Vec::with_capacity(values.len());
        let mut fields: Vec<String> = Vec::new();
        for (i, v) in values.iter().enumerate() {
            let key = format!("axis[{a}].values[{i}]");
            if v.is_table() || v.is_array() {
                return Err(self.err(key, "expected a single value"));
            }
            if derived {
                let r = v
                    .as_float()
                    .or_else(|| v.as_integer().map(|i| i as f64))
                    .filter(|r| r.is_finite() && *r > 0.0)
                    .ok_or_else(|| self.err(&key, format!("a {param} must be a number > 0")))?;
                out.push(AxisValue::Ratio(r));
            } else {
                let AxisKind::Param(p) = &kind else {
                    unreachable!()
                };
                if p != overrides::MODEL_KEY {
                    // Type check on the JSON form (cheap); the full path only on error.
                    let mut j = base_json.clone();
                    overrides::set_path(&mut j, p, v, &key).map_err(|e| self.key_err(e))?;
                    if Params::deserialize(&j).is_err() {
                        let mut check = base.clone();
                        overrides::apply_value(&mut check, p, v, &key)
                            .map_err(|e| self.key_err(e))?;
                    }
                } else {
                    let mut check = base.clone();
                    overrides::apply_value(&mut check, p, v, &key).map_err(|e| self.key_err(e))?;
                    for f in overrides::changed_fields(base, &check) {
                        if !fields.contains(&f) {
                            fields.push(f);
                        }
                    }
                }
                // An integer given for a float field (`l_g = [6, 8.5]`) is that float: label it
                // as one, so a column does not mix `6` and `8.5` formats.
                let v = match v {
                    toml::Value::Integer(i) if is_float_field(&base_json, p) => {
                        toml::Value::Float(*i as f64)
                    }
                    _ => v.clone(),
                };
                out.push(AxisValue::Value(v));
            }
        }
        match &kind {
            AxisKind::Param(p) if p != overrides::MODEL_KEY => fields.push(p.clone()),
            AxisKind::MassRatio => fields.push("rho_g_a_g".into()),
            AxisKind::RigidityRatio => fields.push("e_g_i_g".into()),
            _ => {}
        }
        let mut labels: Vec<String> = out.iter().map(|v| json_text(&v.label())).collect();
        if labels.len() > 8 {
            let tail = labels.split_off(labels.len() - 2);
            labels.truncate(4);
            labels.push("...".into());
            labels.extend(tail);
        }
        Ok(Axis {
            name,
            kind,
            values: out,
            spec: format!("{spec_text}: {}", labels.join(", ")),
            fields,
        })
    }

    /// Structural checks: what a study must not pin or set twice.
    fn conflicts(
        &self,
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
    ) -> Result<(), StudyError> {
        let has = |fields: &[String], f: &str| fields.iter().any(|x| x == f);
        // Derived ratio axes own their guideway field.
        for (kind, field, what) in [
            (
                AxisKind::MassRatio,
                "rho_g_a_g",
                "rho_g_a_g = m_v / (M_r l_g)",
            ),
            (
                AxisKind::RigidityRatio,
                "e_g_i_g",
                "e_g_i_g = e_v_i_v / R_r",
            ),
        ] {
            let owners: Vec<usize> = (0..axes.len()).filter(|&a| axes[a].kind == kind).collect();
            let Some(&owner) = owners.first() else {
                continue;
            };
            if owners.len() > 1 {
                return Err(self.err(
                    format!("axis[{}].param", owners[1]),
                    format!("a second `{}` axis", axes[owner].name),
                ));
            }
            let reason = format!(
                "`{field}` is set by the {} axis (axis[{owner}]: {what}); remove it here",
                axes[owner].name
            );
            if has(base_fields, field) {
                return Err(self.err(format!("base.{field}"), reason));
            }
            for (a, ax) in axes.iter().enumerate() {
                if a != owner && has(&ax.fields, field) {
                    return Err(self.err(self.field_key(a, ax, field), reason));
                }
            }
        }
        // r1_d follows d: no axis may also set it.
        if couplings.r1_d == R1Coupling::FollowsD {
            for (a, ax) in axes.iter().enumerate() {
                if has(&ax.fields, "r1_d") {
                    return Err(self.err(
                        self.field_key(a, ax, "r1_d"),
                        "[couplings] r1_d = \"follows_d\" sets r1_d from d; remove it here (set the ratio through r1_d and d in [base])",
                    ));
                }
            }
        }
        // Defaults that follow other fields must not be pinned while those vary.
        for (field, follows, rule) in [
            ("d_r", ["d", "l_v"], "d_r = (l_v - d)/2 (NOTES, Section 4)"),
            ("j", ["rho_v_a_v", "l_v"], "j = m_v l_v^2 / 12"),
        ] {
            let varies = |except: Option<usize>| {
                axes.iter().enumerate().find(|(a, ax)| {
                    Some(*a) != except && follows.iter().any(|f| has(&ax.fields, f))
                })
            };
            if has(base_fields, field) {
                if let Some((a, ax)) = varies(None) {
                    return Err(self.err(
                        format!("base.{field}"),
                        format!("pins `{field}` while axis[{a}] `{}` varies {}; leave it unset so that it follows them ({rule}), or vary it on an axis", ax.name, follows.join("/")),
                    ));
                }
            }
            for (a, ax) in axes.iter().enumerate() {
                if ax.kind == AxisKind::Sets && has(&ax.fields, field) {
                    if let Some((b, bx)) = varies(Some(a)) {
                        return Err(self.err(
                            self.field_key(a, ax, field),
                            format!("pins `{field}` while axis[{b}] `{}` varies {}; leave it unset so that it follows them ({rule})", bx.name, follows.join("/")),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The key where an axis sets a field (the first set member that does, for sets).
    fn field_key(&self, a: usize, ax: &Axis, field: &str) -> String {
        if ax.kind == AxisKind::Sets {
            for (i, v) in ax.values.iter().enumerate() {
                if let AxisValue::Set { fields, .. } = v {
                    if fields.iter().any(|f| f == field) {
                        return format!("axis[{a}].sets[{i}].{field}");
                    }
                }
            }
        }
        format!("axis[{a}].param")
    }

    fn resolve(
        &self,
        base: &Params,
        base_json: &Json,
        axes: &[Axis],
        coords: &[usize],
        couplings: Couplings,
    ) -> Result<Params, StudyError> {
        // Work on the JSON form and deserialise once; only a `model` preset needs the
        // parameters themselves in between.
        let mut json = base_json.clone();
        let mut ratios = Vec::new();
        for (a, (ax, &i)) in axes.iter().zip(coords).enumerate() {
            let key = |what: &str| format!("axis[{a}].{what}[{i}]");
            match (&ax.kind, &ax.values[i]) {
                (AxisKind::Param(path), AxisValue::Value(v)) if path == overrides::MODEL_KEY => {
                    let mut p = overrides::from_json(json, "").map_err(|e| self.key_err(e))?;
                    overrides::apply_value(&mut p, path, v, &key("values"))
                        .map_err(|e| self.key_err(e))?;
                    json = overrides::to_json(&p);
                }
                (AxisKind::Param(path), AxisValue::Value(v)) => {
                    overrides::set_path(&mut json, path, v, &key("values"))
                        .map_err(|e| self.key_err(e))?
                }
                (AxisKind::Sets, AxisValue::Set { table, .. }) => {
                    if table.contains_key(overrides::MODEL_KEY) {
                        let mut p = overrides::from_json(json, "").map_err(|e| self.key_err(e))?;
                        overrides::apply_table(&mut p, table, &key("sets"), &[])
                            .map_err(|e| self.key_err(e))?;
                        json = overrides::to_json(&p);
                    } else {
                        overrides::merge_table(&mut json, table, &key("sets"))
                            .map_err(|e| self.key_err(e))?
                    }
                }
                (kind, AxisValue::Ratio(r)) => ratios.push((a, kind.clone(), *r)),
                _ => unreachable!("axis kinds and values agree"),
            }
        }
        let mut p = match Params::deserialize(&json) {
            Ok(p) => p,
            Err(_) => overrides::from_json(json, "").map_err(|e| self.key_err(e))?,
        };
        if couplings.r1_d == R1Coupling::FollowsD {
            p.r1_d = base.r1_d * (p.d / base.d);
        }
        for (a, kind, r) in ratios {
            match kind {
                AxisKind::MassRatio => p.rho_g_a_g = p.m_v() / (r * p.l_g),
                AxisKind::RigidityRatio => {
                    if p.rigid_guideway {
                        return Err(self.err(
                            format!("axis[{a}].param"),
                            "the guideway is truly rigid (rigid_guideway = true), so e_g_i_g and the rigidity ratio have no effect",
                        ));
                    }
                    p.e_g_i_g = p.e_v_i_v / r
                }
                _ => unreachable!(),
            }
        }
        Ok(p)
    }

    fn output_list(
        &self,
        key: &str,
        v: Option<&toml::Value>,
        default: Option<&[&'static Output]>,
    ) -> Result<Vec<&'static Output>, StudyError> {
        let names: Vec<String> = match v {
            None => {
                return Ok(match default {
                    Some(d) => d.iter().copied().filter(|o| !o.flag).collect(),
                    None => outputs::DEFAULT_COLUMNS
                        .iter()
                        .map(|n| outputs::find(n).expect("default outputs exist"))
                        .collect(),
                })
            }
            Some(toml::Value::String(s)) if s == "all" => {
                return Ok(match default {
                    Some(d) => d.iter().copied().filter(|o| !o.flag).collect(),
                    None => outputs::CATALOG.iter().collect(),
                })
            }
            Some(toml::Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    x.as_str().map(str::to_string).ok_or_else(|| {
                        self.err(format!("{key}[{i}]"), "expected an output name (a string)")
                    })
                })
                .collect::<Result<_, _>>()?,
            Some(_) => return Err(self.err(key, "expected \"all\" or an array of output names")),
        };
        let mut out: Vec<&'static Output> = Vec::new();
        let mut seen = BTreeSet::new();
        for (i, n) in names.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let o = outputs::find(n).ok_or_else(|| {
                self.err(
                    &k,
                    format!(
                        "unknown output `{n}`{}; the outputs are: {}",
                        overrides::suggest(n, outputs::CATALOG.iter().map(|o| o.name)),
                        outputs::CATALOG
                            .iter()
                            .map(|o| o.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
            if !seen.insert(o.name) {
                return Err(self.err(&k, format!("`{n}` is listed twice")));
            }
            if let Some(d) = default {
                if o.flag {
                    return Err(self.err(
                        &k,
                        format!("`{n}` is a flag, not a number; it has no matrix"),
                    ));
                }
                if !d.contains(&o) {
                    return Err(self.err(&k, format!("`{n}` is not among outputs.columns")));
                }
            }
            out.push(o);
        }
        Ok(out)
    }
}

const ZETA_F_DERIVED: &str = "zeta_f is always derived as l_g - d - zeta_r (Fig. 1 geometry, NOTES Section 4); remove it so that it follows l_g and d";

/// Where a field of a point was last set: an axis, the couplings, or `[base]`.
fn source_of(
    field: &str,
    axes: &[Axis],
    coords: &[usize],
    base_fields: &[String],
    couplings: Couplings,
) -> Option<String> {
    for (a, ax) in axes.iter().enumerate().rev() {
        let sets_it = match &ax.values[coords[a]] {
            AxisValue::Set { fields, .. } => fields.iter().any(|f| f == field),
            _ => ax.fields.iter().any(|f| f == field),
        };
        if sets_it {
            return Some(match &ax.values[coords[a]] {
                AxisValue::Set { label, .. } => format!("axis[{a}] `{}`, set `{label}`", ax.name),
                _ => format!("axis[{a}] `{}`", ax.name),
            });
        }
    }
    if field == "r1_d" && couplings.r1_d == R1Coupling::FollowsD {
        return Some("[couplings] r1_d = \"follows_d\"".into());
    }
    if base_fields.iter().any(|f| f == field) {
        return Some(format!("base.{field}"));
    }
    None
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
    use super::*;

    fn plan(text: &str) -> Result<Plan, StudyError> {
        Plan::from_str(text, Path::new("studies/test.toml"))
    }

    fn key_of(e: StudyError) -> (String, String) {
        match e {
            StudyError::Key { key, reason, .. } => (key, reason),
            other => panic!("expected a key error, got {other:?}"),
        }
    }

    #[test]
    fn product_order_first_axis_slowest() {
        let p = plan(
            "[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nfrom = 3.0\nto = 3.5\nsteps = 2\n",
        )
        .unwrap();
        assert_eq!(p.name, "test");
        assert_eq!(p.len(), 6);
        let got: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.l_g, x.params.d))
            .collect();
        assert_eq!(
            got,
            [
                (6.0, 3.0),
                (6.0, 3.25),
                (6.0, 3.5),
                (8.0, 3.0),
                (8.0, 3.25),
                (8.0, 3.5)
            ]
        );
        assert_eq!(p.points[4].coords, [1, 1]);
        assert_eq!(p.shape_text(), "2 (l_g) x 3 (d)");
        // zeta_f and d_r stay derived.
        assert!(p
            .points
            .iter()
            .all(|x| x.params.zeta_f.is_none() && x.params.d_r.is_none()));
    }

    #[test]
    fn zip_and_groups() {
        let p = plan(
            "[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2, 0.3]\n",
        )
        .unwrap();
        let got: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.l_g, x.params.zeta_r))
            .collect();
        assert_eq!(got, [(6.0, 0.1), (8.0, 0.2), (10.0, 0.3)]);
        let p = plan(
            "[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\ngroup = \"g\"\n[[axis]]\nname = \"m\"\nsets = [{label = \"a\"}, {label = \"b\", n_v = 3}, {label = \"c\"}]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2]\ngroup = \"g\"\n",
        )
        .unwrap();
        assert_eq!(p.dims.len(), 2);
        assert_eq!(p.dims[0].axes, [0, 2]);
        assert_eq!(p.len(), 6);
        assert_eq!(
            (
                p.points[4].params.l_g,
                p.points[4].params.zeta_r,
                p.points[4].params.n_v
            ),
            (8.0, 0.2, 3)
        );
        let e = plan("[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0]\n").unwrap_err();
        assert_eq!(key_of(e).0, "study.combine");
    }

    #[test]
    fn derived_ratio_axes_vary_the_guideway_only() {
        let p = plan(
            "[base]\nl_g = 10.0\n[[axis]]\nparam = \"mass_ratio\"\nvalues = [0.5, 2]\n[[axis]]\nparam = \"rigidity_ratio\"\nfrom = 0.1\nto = 10\nsteps = 2\nscale = \"log\"\n",
        )
        .unwrap();
        assert_eq!(p.len(), 6);
        for x in &p.points {
            let (mr, rr) = (
                p.axes[0].values[x.coords[0]].label().as_f64().unwrap(),
                p.axes[1].values[x.coords[1]].label().as_f64().unwrap(),
            );
            assert_eq!(x.params.rho_g_a_g, 1600.0 / (mr * 10.0));
            assert_eq!(x.params.e_g_i_g, 1.2e7 / rr);
            assert!((x.params.mass_ratio() - mr).abs() < 1e-12 * mr);
            assert!((x.params.rigidity_ratio() - rr).abs() < 1e-12 * rr);
            assert_eq!(x.params.e_v_i_v, 1.2e7);
            assert_eq!(x.params.rho_v_a_v, 400.0);
        }
        assert_eq!(p.axes[1].values[1].label(), Json::from(1.0));
        let e =
            plan("[base]\nrho_g_a_g = 100.0\n[[axis]]\nparam = \"mass_ratio\"\nvalues = [1.0]\n")
                .unwrap_err();
        assert_eq!(key_of(e).0, "base.rho_g_a_g");
        let e = plan("[[axis]]\nparam = \"mass_ratio\"\nvalues = [1.0, -1.0]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].values[1]");
        let e = plan("[[axis]]\nparam = \"rigidity_ratio\"\nvalues = [1.0]\n[[axis]]\nname = \"s\"\nsets = [{label = \"a\", model = \"rigid_rigid\"}]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].sets[0].e_g_i_g");
    }

    #[test]
    fn shoe_distance_couplings() {
        let p = plan(
            "[couplings]\nr1_d = \"follows_d\"\n[[axis]]\nparam = \"d\"\nfrom = 2.0\nto = 3.7\nsteps = 17\n",
        )
        .unwrap();
        for x in &p.points {
            assert!((x.params.r1_d / x.params.d - 2.5 / 3.7).abs() < 1e-15);
            assert_eq!(x.params.d_r(), (4.0 - x.params.d) / 2.0);
            assert_eq!(x.params.zeta_f(), 8.0 - x.params.d - 0.1);
        }
        assert_eq!(p.points[17].params.r1_d, 2.5);
        assert_eq!(p.points[3].params.d, 2.3);
        let e = plan("[base]\nd_r = 0.15\n[[axis]]\nparam = \"d\"\nvalues = [3.0]\n").unwrap_err();
        let (k, r) = key_of(e);
        assert_eq!(k, "base.d_r");
        assert!(r.contains("axis[0]"), "{r}");
        let e = plan("[base]\nzeta_f = 4.2\n").unwrap_err();
        assert_eq!(key_of(e).0, "base.zeta_f");
        let e = plan("[[axis]]\nparam = \"zeta_f\"\nvalues = [4.2]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].param");
        let e =
            plan("[couplings]\nr1_d = \"follows_d\"\n[[axis]]\nparam = \"r1_d\"\nvalues = [2.0]\n")
                .unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].param");
        // d_r on its own axis is explicit and allowed.
        assert!(plan("[[axis]]\nparam = \"d_r\"\nvalues = [0.1, 0.15]\n").is_ok());
    }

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

    #[test]
    fn bad_axes_name_their_keys() {
        let cases = [
            ("[[axis]]\nparam = \"l_gg\"\nvalues = [1.0]\n", "axis[0].param"),
            ("[[axis]]\nparam = \"l_g\"\n", "axis[0]"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\nfrom = 1.0\n", "axis[0]"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 0\n", "axis[0].steps"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\n", "axis[0].steps"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 4.0\nsteps = 3\n", "axis[0].to"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 0.0\nto = 4.0\nsteps = 3\nscale = \"log\"\n", "axis[0].from"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = { from = 4.0, to = 8.0 }\n", "axis[0].values.steps"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [\"long\"]\n", "axis[0].values[0]"),
            ("[[axis]]\nparam = \"times\"\nfrom = 1.0\nto = 2.0\nsteps = 1\n", "axis[0].param"),
            ("[[axis]]\nsets = [{label = \"a\"}]\n", "axis[0].name"),
            ("[[axis]]\nname = \"s\"\nsets = [{n_v = 2}]\n", "axis[0].sets[0]"),
            ("[[axis]]\nname = \"s\"\nsets = [{label = \"a\", n_vv = 2}]\n", "axis[0].sets[0].n_vv"),
            ("[[axis]]\nname = \"s\"\nsets = [{label = \"a\"}, {label = \"a\"}]\n", "axis[0].sets[1].label"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n[[axis]]\nparam = \"l_g\"\nvalues = [9.0]\n", "axis[1].name"),
            ("[[axis]]\nparam = \"l_g\"\nname = \"theta_deg\"\nvalues = [8.0]\n", "axis[0].name"),
            ("[outputs]\ncolumns = [\"theta\"]\n", "outputs.columns[0]"),
            ("[outputs]\nmatrices = [\"t_max_abs_theta\"]\n", "outputs.matrices[0]"),
            ("[study]\nname = \"../x\"\n", "study.name"),
            ("[study]\nmax_points = 0\n", "study.max_points"),
            ("model = \"rigid_rigid\"\n", "model"),
        ];
        for (text, key) in cases {
            let e = plan(text).unwrap_err();
            assert_eq!(key_of(e).0, key, "{text}");
        }
    }

    #[test]
    fn cap_is_checked_before_expansion() {
        let e = plan(
            "[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\npoints = 1000\n[[axis]]\nparam = \"d\"\nfrom = 3.0\nto = 3.5\npoints = 1000\n",
        )
        .unwrap_err();
        let (k, r) = key_of(e);
        assert_eq!(k, "study.max_points");
        assert!(r.contains("1000000 points (1000 x 1000)"), "{r}");
    }

    #[test]
    fn invalid_points_error_or_record() {
        let text = "[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n";
        match plan(text).unwrap_err() {
            StudyError::InvalidPoint {
                index,
                count,
                source,
                coords,
                ..
            } => {
                assert_eq!((index, count), (0, 1));
                assert_eq!(source.field, "zeta_r");
                assert_eq!(coords, "l_g = 3.5");
            }
            e => panic!("{e:?}"),
        }
        let p = plan(&format!("[study]\non_invalid = \"record\"\n{text}")).unwrap();
        assert_eq!(p.invalid_count(), 1);
        assert!(p.points[1].invalid.is_none());
        match plan("[base]\nxi_v = 1.5\n").unwrap_err() {
            StudyError::InvalidPoint { set_by, .. } => {
                assert!(set_by.contains("base.xi_v"), "{set_by}")
            }
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn plan_hash_ignores_comments_and_outputs_but_not_values() {
        let a = plan("[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n").unwrap();
        let b = plan("# a comment\n[outputs]\ncolumns = [\"theta_deg\"]\n[[axis]]\nparam = \"l_g\"\nvalues = [6, 8]\n").unwrap();
        let c = plan("[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.5]\n").unwrap();
        assert_eq!(a.plan_sha256, b.plan_sha256);
        assert_ne!(a.study_sha256, b.study_sha256);
        assert_ne!(a.plan_sha256, c.plan_sha256);
        assert_eq!(a.plan_sha256.len(), 64);
    }
}
