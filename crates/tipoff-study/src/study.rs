//! Study files: parsing, checking and expansion into a [`Plan`] of resolved launches.
//!
//! The format is documented in `studies/README.md`. In short:
//!
//! ```toml
//! [study]                      # optional
//! name = "guideway_length"     # default: the file stem; names results/<name>/
//! combine = "product"          # or "zip"; axes may also share a `group` to be zipped
//! max_points = 20000           # cap on the grid size (default 20000, at most 200000; 1000000 sharded)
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
//! follow (`d`, `l_v`; `rho_v_a_v`, `l_v`). No field is set by two axes (a set's fields count
//! as its axis's), and the name must name a results directory ([`name_rule_broken`]).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value as Json;
use sha2::{Digest, Sha256};
use tipoff::{ParamError, Params};

use crate::axis::{self, Scale};
use crate::digest::{hex, sha256_hex};
use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides::{self, KeyError};
use crate::text::join;
use crate::text::{excerpt, json_text, num, toml_text};

pub mod sampled;
pub use sampled::{DesignKind, Limit, Sampling, Target, Uncertain};

/// Default cap on the number of points of a study.
pub const DEFAULT_MAX_POINTS: usize = 20_000;
/// Largest cap of a study run on one machine, and the most launches one process makes.
pub const HARD_MAX_POINTS: usize = 200_000;
/// Largest cap a study may set when it is run sharded (`sweep run --shard K/N`, issue 14):
/// above [`HARD_MAX_POINTS`] a process launches at most that many points (the run refuses
/// more, `crate::run::shard`), so a larger grid runs only in shards. Every shard expands the
/// whole plan: ~1.6 KB of memory a point (studies/README.md, "On a cluster").
pub const SHARDED_MAX_POINTS: usize = 1_000_000;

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
    #[serde(default)]
    uncertain: Vec<sampled::UncertainSpec>,
    #[serde(default)]
    limits: toml::Table,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct StudySection {
    name: Option<String>,
    description: Option<String>,
    #[serde(default)]
    combine: Combine,
    max_points: Option<usize>,
    on_invalid: Option<OnInvalid>,
    design: Option<String>,
    samples: Option<i64>,
    seed: Option<u64>,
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
    /// Point index: grid-major, then the sample row (`grid index * rows + row`; the grid
    /// index alone for a grid study).
    pub index: usize,
    /// The sample row at this grid point (sampled designs).
    pub sample: Option<usize>,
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
    /// What the records of a results directory must carry to be resumed (their `plan`):
    /// [`Plan::plan_sha256`], except for an extendable sampled design, whose sample count
    /// may grow -- there, the hash of the design (kind, seed, the uncertain quantities'
    /// distributions) and of its first row at every grid point, which any sample count
    /// shares.
    pub resume_sha256: String,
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
    /// The sampled design (`None`: a grid study).
    pub sampling: Option<Sampling>,
    /// Every point, in grid order (the sample rows of a grid point together).
    pub points: Vec<Point>,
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
        let mut file = file;
        crate::motor::resolve_study(
            path,
            &mut file.base,
            file.axis
                .iter_mut()
                .map(|a| (a.param.as_deref(), a.sets.as_mut())),
        )?;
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

    /// `81 (l_g) x 3 (ei)`; a sampled design adds its rows: `3 (l_g) x 1000 samples (monte_carlo)`,
    /// or `1000 samples (monte_carlo)` without axes.
    pub fn shape_text(&self) -> String {
        let Some(s) = &self.sampling else {
            return shape_text(&self.axes, &self.dims);
        };
        let rows = match s.kind {
            DesignKind::Saltelli => format!(
                "{} base samples x (k + 2 = {}) (saltelli)",
                s.samples,
                s.uncertain.len() + 2
            ),
            kind => format!("{} samples ({})", s.rows(), kind.as_str()),
        };
        if self.axes.is_empty() {
            rows
        } else {
            format!("{} x {rows}", shape_text(&self.axes, &self.dims))
        }
    }

    /// The grid's shape alone (`no axes` for a purely sampled study).
    pub fn grid_shape_text(&self) -> String {
        shape_text(&self.axes, &self.dims)
    }

    /// Where `sweep run` writes when `--out` is not given: [`results_dir`] of the name.
    pub fn results_dir(&self) -> PathBuf {
        results_dir(&self.name)
    }

    /// The axis that sets a dotted field (at most one does), if any.
    pub fn axis_setting(&self, field: &str) -> Option<&Axis> {
        self.axes.iter().find(|a| has(&a.fields, field))
    }
}

/// Most bytes of a study name: it names the results directory, and file systems allow 255
/// bytes a file name (`NAME_MAX`).
pub const MAX_NAME_BYTES: usize = 255;

/// The rule a study name breaks, if any. The name names the results directory
/// ([`results_dir`]), so it must be one visible, portable file name.
pub fn name_rule_broken(name: &str) -> Option<String> {
    let portable = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.';
    let why = "it names the results directory";
    #[rustfmt::skip]
    let rules = [
        (name.is_empty(), format!("must not be empty ({why})")),
        (!name.chars().all(portable), format!("must be letters, digits, `_`, `-`, `.` ({why})")),
        (name.starts_with('.'), format!("must not start with `.` ({why}: `.`, `..` or hidden)")),
        (name.len() > MAX_NAME_BYTES, format!("has {} bytes, at most {MAX_NAME_BYTES} are allowed ({why}, and a file name has at most {MAX_NAME_BYTES} bytes)", name.len())),
    ];
    rules
        .into_iter()
        .find_map(|(broken, rule)| broken.then_some(rule))
}

/// The results directory of a study named `name` when `sweep run` is given no `--out`:
/// `results/<name>`, relative to the current directory. `sweep check` shows the same.
pub fn results_dir(name: &str) -> PathBuf {
    Path::new("results").join(name)
}

/// `81 (l_g) x 3 (ei)`: each dimension's length and axes.
fn shape_text(axes: &[Axis], dims: &[Dim]) -> String {
    if dims.is_empty() {
        return "no axes".into();
    }
    dims.iter()
        .map(|d| {
            let names: Vec<&str> = d.axes.iter().map(|&a| axes[a].name.as_str()).collect();
            if names.len() == 1 {
                format!("{} ({})", d.len, names[0])
            } else {
                format!("{} ({} zipped)", d.len, names.join(", "))
            }
        })
        .collect::<Vec<_>>()
        .join(" x ")
}

/// The value index of every axis at grid point `index` (row-major, first dimension slowest).
fn grid_coords(index: usize, dims: &[Dim], coords: &mut [usize]) {
    let mut rem = index;
    for d in dims.iter().rev() {
        let i = rem % d.len;
        rem /= d.len;
        for &a in &d.axes {
            coords[a] = i;
        }
    }
}

/// Whether `fields` holds `field`.
fn has(fields: &[String], field: &str) -> bool {
    fields.iter().any(|f| f == field)
}

/// An axis's values as `sweep check` and the tables describe them: all of them up to 8, else
/// the first 4, `...` and the last 2.
fn values_text(values: &[AxisValue]) -> String {
    let mut labels: Vec<String> = values.iter().map(|v| json_text(&v.label())).collect();
    if labels.len() > 8 {
        let tail = labels.split_off(labels.len() - 2);
        labels.truncate(4);
        labels.push("...".into());
        labels.extend(tail);
    }
    labels.join(", ")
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

struct Builder<'a> {
    path: &'a Path,
}

/// What [`Builder::expand`] resolves every point from.
struct Expansion<'a> {
    base: &'a Params,
    axes: &'a [Axis],
    dims: &'a [Dim],
    couplings: Couplings,
    sampling: Option<&'a Sampling>,
}

/// Where the values of a parameter axis come from.
enum Source {
    /// `values = [...]`.
    List(Vec<toml::Value>),
    /// A range, given at `key`: `axis[a]` (its own keys) or `axis[a].values` (inline table).
    Range { key: String, range: RangeSpec },
}

impl Builder<'_> {
    fn err(&self, key: impl Into<String>, reason: impl Into<String>) -> StudyError {
        StudyError::key(self.path, key, reason)
    }

    fn key_err(&self, e: KeyError) -> StudyError {
        self.err(e.key, e.reason)
    }

    /// A table of rules `(broken, key, reason)`, checked in order: the first rule broken is
    /// the error.
    fn refuse_first<R: AsRef<str>>(&self, rules: &[(bool, String, R)]) -> Result<(), StudyError> {
        match rules.iter().find(|(broken, ..)| *broken) {
            Some((_, key, reason)) => Err(self.err(key.clone(), reason.as_ref())),
            None => Ok(()),
        }
    }

    /// Check and expand a parsed study, in the order the errors are reported.
    fn build(&self, file: StudyFile, text: &str) -> Result<Plan, StudyError> {
        let name = self.study_name(&file.study)?;
        let (base, base_fields) = self.base(&file.base)?;
        let axes = file
            .axis
            .iter()
            .enumerate()
            .map(|(a, spec)| self.axis(a, spec, &base))
            .collect::<Result<Vec<_>, _>>()?;
        self.conflicts(&axes, &base_fields, file.couplings)?;
        self.axis_names(&axes)?;
        let combine = file.study.combine;
        let dims = self.dims(&file.axis, &axes, combine)?;
        let columns = self.output_list("outputs.columns", file.outputs.columns.as_ref(), None)?;
        let design = sampled::DesignSpec {
            design: file.study.design.as_deref(),
            samples: file.study.samples,
            seed: file.study.seed,
        };
        let sampling = self.sampling(design, &file.uncertain, &file.limits, &base, &columns)?;
        if let Some(sm) = &sampling {
            self.sampled_conflicts(sm, &axes, &base_fields, file.couplings)?;
        }
        let rows = sampling.as_ref().map(Sampling::rows);
        let total = self.grid_size(&axes, &dims, rows, file.study.max_points)?;
        let matrices = match &sampling {
            // A sampled study's table has many rows per grid point: no matrix of one value
            // per point (its statistics are in stats.csv).
            Some(_) => Vec::new(),
            None => self.output_list(
                "outputs.matrices",
                file.outputs.matrices.as_ref(),
                Some(&columns),
            )?,
        };
        if sampling.is_some() && file.outputs.matrices.is_some() {
            return Err(self.err(
                "outputs.matrices",
                "a sampled design writes no contour matrices (many launches per grid point); its statistics per grid point are in stats.csv",
            ));
        }
        let expansion = Expansion {
            base: &base,
            axes: &axes,
            dims: &dims,
            couplings: file.couplings,
            sampling: sampling.as_ref(),
        };
        let (points, plan_sha256) = self.expand(&expansion, total)?;
        if let Some(sm) = &sampling {
            self.no_ramp_under_a_curve(sm, &points)?;
        }
        let resume_sha256 = match &sampling {
            Some(sm) if sm.kind.extendable() => sampled::family_sha256(sm, &points),
            _ => plan_sha256.clone(),
        };
        // Sampled designs record invalid samples by default: one draw beyond a rule (a
        // normal's far tail) is a counted, excluded row, not a refused study.
        let on_invalid = file.study.on_invalid.unwrap_or(match sampling {
            Some(_) => OnInvalid::Record,
            None => OnInvalid::Error,
        });
        if on_invalid == OnInvalid::Error {
            self.refuse_invalid(&points, &axes, &base_fields, file.couplings)?;
        }
        let path = self.path;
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
            resume_sha256,
            base,
            axes,
            dims,
            combine,
            couplings: file.couplings,
            on_invalid,
            columns,
            matrices,
            sampling,
            points,
        })
    }

    /// `[study] name`, or the file stem; it must pass [`name_rule_broken`].
    fn study_name(&self, study: &StudySection) -> Result<String, StudyError> {
        let stem = self
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into());
        let name = study.name.clone().unwrap_or(stem);
        let Some(rule) = name_rule_broken(&name) else {
            return Ok(name);
        };
        let origin = if study.name.is_some() {
            "`[study] name`"
        } else {
            "the study name (the file stem, unless `[study] name` is set)"
        };
        Err(self.err(
            "study.name",
            format!("{origin} `{}` {rule}", excerpt(&name)),
        ))
    }

    /// `[base]` applied to the defaults, and the fields it sets.
    fn base(&self, table: &toml::Table) -> Result<(Params, Vec<String>), StudyError> {
        let mut base = Params::default();
        overrides::apply_table(&mut base, table, "base", &[]).map_err(|e| self.key_err(e))?;
        let fields = overrides::fields_set_by(table, &[]);
        if fields.iter().any(|f| f == "zeta_f") {
            return Err(self.err("base.zeta_f", ZETA_F_DERIVED));
        }
        Ok((base, fields))
    }

    /// Axis names are table columns: none reserved, none twice.
    fn axis_names(&self, axes: &[Axis]) -> Result<(), StudyError> {
        for (a, ax) in axes.iter().enumerate() {
            let name = excerpt(&ax.name);
            let reserved = format!("`{name}` is a column name the table reserves for an output or its own use; name the axis otherwise");
            let twin = axes[..a].iter().position(|b| b.name == ax.name);
            let twice = format!(
                "axis[{}] is named `{name}` too; give one a `name`",
                twin.unwrap_or_default()
            );
            let key = format!("axis[{a}].name");
            let taken = RESERVED.contains(&ax.name.as_str()) || outputs::find(&ax.name).is_some();
            self.refuse_first(&[(taken, key.clone(), reserved), (twin.is_some(), key, twice)])?;
        }
        Ok(())
    }

    /// The grid's dimensions: each ungrouped axis is one; the axes of a `group` (with
    /// `combine = "zip"`: all axes) are one, zipped, and need equal lengths.
    fn dims(
        &self,
        specs: &[AxisSpec],
        axes: &[Axis],
        combine: Combine,
    ) -> Result<Vec<Dim>, StudyError> {
        let mut dims: Vec<(Option<String>, Dim)> = Vec::new();
        for (a, spec) in specs.iter().enumerate() {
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
                Some((g, d)) if d.len != len => {
                    let key = match combine {
                        Combine::Zip => "study.combine".to_string(),
                        Combine::Product => format!("axis[{a}].group"),
                    };
                    let group = g
                        .as_deref()
                        .filter(|g| !g.is_empty())
                        .map(|g| format!(" (group `{}`)", excerpt(g)))
                        .unwrap_or_default();
                    return Err(self.err(
                        key,
                        format!(
                            "zipped axes need equal lengths: `{}` has {} values, `{}` has {len}{group}",
                            axes[d.axes[0]].name, d.len, axes[a].name,
                        ),
                    ));
                }
                Some((_, d)) => d.axes.push(a),
                None => dims.push((group, Dim { axes: vec![a], len })),
            }
        }
        Ok(dims.into_iter().map(|(_, d)| d).collect())
    }

    /// The number of points (grid points times the sample rows of a sampled design), counted
    /// in integers before anything is expanded: refused above the cap (`[study] max_points`)
    /// and when the count overflows.
    fn grid_size(
        &self,
        axes: &[Axis],
        dims: &[Dim],
        rows: Option<usize>,
        max_points: Option<usize>,
    ) -> Result<usize, StudyError> {
        let cap = match max_points {
            Some(m) if m == 0 || m > SHARDED_MAX_POINTS => {
                return Err(self.err(
                    "study.max_points",
                    format!("must lie in 1..={SHARDED_MAX_POINTS}, not {m}"),
                ))
            }
            Some(m) => m,
            None => DEFAULT_MAX_POINTS,
        };
        let count = dims
            .iter()
            .try_fold(rows.unwrap_or(1), |acc, d| acc.checked_mul(d.len));
        let shape = match rows {
            Some(r) => format!("{} x {r} samples", shape_text(axes, dims)),
            None => shape_text(axes, dims),
        };
        let raise =
            format!("; raise study.max_points (at most {HARD_MAX_POINTS}, or {SHARDED_MAX_POINTS} run sharded) if that is meant");
        let reason = match count {
            Some(n) if n <= cap => return Ok(n),
            Some(n) if cap < SHARDED_MAX_POINTS => {
                format!("the grid has {n} points ({shape}), above the cap of {cap}{raise}")
            }
            Some(n) => {
                format!("the grid has {n} points ({shape}), above the cap of {cap}; split the study")
            }
            None => format!(
                "the grid's number of points ({shape}) overflows a {}-bit count (it exceeds {}), far above the cap of {cap}; split the study",
                usize::BITS,
                usize::MAX
            ),
        };
        Err(self.err("study.max_points", reason))
    }

    /// Every point in grid order, resolved and validated (`Params::validate`), and the plan
    /// hash over their resolved parameters.
    fn expand(&self, e: &Expansion<'_>, total: usize) -> Result<(Vec<Point>, String), StudyError> {
        let base_json = overrides::to_json(e.base);
        let mut plan_hasher = Sha256::new();
        plan_hasher.update(b"sweep plan v1\n");
        let mut points = Vec::with_capacity(total);
        let mut coords = vec![0usize; e.axes.len()];
        let rows = e.sampling.map_or(1, Sampling::rows);
        // The sample rows are the same at every grid point: drawn once.
        let draws: Vec<Vec<f64>> = match e.sampling {
            Some(sm) => (0..rows).map(|r| sm.values(r)).collect(),
            None => vec![Vec::new()],
        };
        for index in 0..total {
            let (grid, row) = (index / rows, index % rows);
            grid_coords(grid, e.dims, &mut coords);
            let sampled = e.sampling.map(|sm| (sm, draws[row].as_slice()));
            let params = self.resolve(e, &base_json, &coords, sampled)?;
            let params_json = serde_json::to_string(&params).expect("Params serialises");
            let params_sha256 = sha256_hex(params_json.as_bytes());
            plan_hasher.update(params_sha256.as_bytes());
            let invalid = params.validate().err();
            points.push(Point {
                index,
                sample: e.sampling.map(|_| row),
                coords: coords.clone(),
                params,
                params_json,
                params_sha256,
                invalid,
            });
        }
        Ok((points, hex(&plan_hasher.finalize())))
    }

    /// With `on_invalid = "error"`: refuse the study at its first invalid point, saying where
    /// the offending field was set and how many points are invalid.
    fn refuse_invalid(
        &self,
        points: &[Point],
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
    ) -> Result<(), StudyError> {
        let mut invalid = points
            .iter()
            .filter_map(|p| p.invalid.as_ref().map(|e| (p, e)));
        let Some((p, e)) = invalid.next() else {
            return Ok(());
        };
        let set_by = source_of(e.field, axes, &p.coords, base_fields, couplings)
            .map(|s| format!(" (`{}` set by {s})", e.field))
            .unwrap_or_default();
        Err(StudyError::InvalidPoint {
            path: self.path.to_path_buf(),
            index: p.index,
            coords: coords_text(axes, &p.coords),
            set_by,
            count: 1 + invalid.count(),
            total: points.len(),
            source: Box::new(e.clone()),
        })
    }

    /// One `[[axis]]`: a categorical axis of sets, or a parameter axis (a field, `model` or a
    /// derived ratio) with its values listed or as a range.
    fn axis(&self, a: usize, spec: &AxisSpec, base: &Params) -> Result<Axis, StudyError> {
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
                    format!(
                        "unknown parameter `{}`{}",
                        excerpt(p),
                        overrides::suggest(p, all)
                    ),
                ))
            }
        }
    }

    /// Where a parameter axis's values come from: `values = [...]`, an inline range table
    /// `values = { from, to, ... }`, or the axis's own range keys.
    fn value_source(&self, a: usize, spec: &AxisSpec) -> Result<Source, StudyError> {
        let at = |k: &str| format!("axis[{a}].{k}");
        match &spec.values {
            Some(toml::Value::Array(v)) => {
                #[rustfmt::skip]
                let rules = [
                    (spec.scale.is_some(), at("scale"), "`scale` applies to ranges only"),
                    (v.is_empty(), at("values"), "needs at least one value"),
                ];
                self.refuse_first(&rules)?;
                Ok(Source::List(v.clone()))
            }
            Some(t @ toml::Value::Table(_)) => {
                let range: RangeSpec = t.clone().try_into().map_err(|e: toml::de::Error| {
                    self.err(at("values"), e.message().to_string())
                })?;
                if spec.scale.is_some() {
                    return Err(
                        self.err(at("scale"), "give `scale` inside the `values` range table")
                    );
                }
                Ok(Source::Range {
                    key: at("values"),
                    range,
                })
            }
            Some(other) => Err(self.err(
                at("values"),
                format!(
                    "expected an array of values or a range table {{ from, to, steps }}, not {}",
                    toml_text(other)
                ),
            )),
            None => Ok(Source::Range {
                key: format!("axis[{a}]"),
                range: RangeSpec {
                    from: spec.from,
                    to: spec.to,
                    steps: spec.steps,
                    points: spec.points,
                    scale: spec.scale,
                },
            }),
        }
    }

    /// The values of a range given at `key` (see [`axis::range`]) and how they were given:
    /// `n` intervals from `from` to `to`, whole numbers for an integer parameter.
    fn range(
        &self,
        key: &str,
        r: &RangeSpec,
        a: usize,
        kind: &AxisKind,
        param: &str,
    ) -> Result<(Vec<toml::Value>, String), StudyError> {
        let k = |f: &str| join(key, f);
        let (Some(from), Some(to)) = (r.from, r.to) else {
            let missing = if r.from.is_none() { "from" } else { "to" };
            return Err(self.err(k(missing), format!("a range needs `{missing}`")));
        };
        let (f, t) = (num(from), num(to));
        #[rustfmt::skip]
        let ends = [
            (!from.is_finite(), k("from"), format!("must be a finite number, not {f}")),
            (!to.is_finite(), k("to"), format!("must be a finite number, not {t}")),
        ];
        self.refuse_first(&ends)?;
        let n = self.intervals(key, r)?;
        let scale = r.scale.unwrap_or_default();
        let log = scale == Scale::Log;
        let count = n as u128 + 1;
        let numeric = match kind {
            AxisKind::Param(p) => {
                overrides::default_at(p).is_some_and(|v| v.is_number() || v.is_null())
            }
            _ => true,
        };
        #[rustfmt::skip]
        let rules = [
            (from == to, k("to"), format!("must differ from `from` (both are {f})")),
            (log && from <= 0.0, k("from"), format!("a log range needs both ends > 0, not {f}")),
            (log && to <= 0.0, k("to"), format!("a log range needs both ends > 0, not {t}")),
            (n >= HARD_MAX_POINTS, k("steps"), format!("at most {HARD_MAX_POINTS} values per axis, not {count}")),
            (!numeric, format!("axis[{a}].param"), format!("`{param}` is not a number; list its values with `values = [...]`")),
        ];
        self.refuse_first(&rules)?;
        let integer = matches!(kind, AxisKind::Param(p) if overrides::default_at(p).is_some_and(|v| v.is_u64() || v.is_i64()));
        let values = axis::range(from, to, n, scale)
            .into_iter()
            .enumerate()
            .map(|(i, x)| match integer {
                true if x.fract() != 0.0 => Err(self.err(
                    k("steps"),
                    format!(
                        "`{param}` takes whole numbers, but value {i} of the range is {}",
                        num(x)
                    ),
                )),
                true => Ok(toml::Value::Integer(x as i64)),
                false => Ok(toml::Value::Float(x)),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let scale_text = match scale {
            Scale::Linear => "linear",
            Scale::Log => "log",
        };
        let how = format!("{count} values, {f} .. {t} ({scale_text}, {n} intervals)");
        Ok((values, how))
    }

    /// The number of intervals of a range at `key`: `steps`, or `points - 1`.
    fn intervals(&self, key: &str, r: &RangeSpec) -> Result<usize, StudyError> {
        let k = |f: &str| join(key, f);
        match (r.steps, r.points) {
            (Some(_), Some(_)) => Err(self.err(
                k("points"),
                "give `steps` (intervals) or `points` (values), not both",
            )),
            (Some(s), None) if s >= 1 => Ok(s),
            (Some(s), None) => Err(self.err(
                k("steps"),
                format!("must be >= 1 (the number of intervals), not {s}"),
            )),
            (None, Some(p)) if p >= 2 => Ok(p - 1),
            (None, Some(p)) => Err(self.err(
                k("points"),
                format!("must be >= 2 (the number of values, ends included), not {p}"),
            )),
            (None, None) => Err(self.err(
                k("steps"),
                "a range needs `steps` (intervals) or `points` (values)",
            )),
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
            AxisKind::Param(p) if p != overrides::MODEL_KEY => fields.push(p.clone()),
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
        if Params::deserialize(&j).is_err() {
            let mut check = base.clone();
            overrides::apply_value(&mut check, p, v, key).map_err(|e| self.key_err(e))?;
        }
        Ok(match v {
            toml::Value::Integer(i) if is_float_field(base_json, p) => {
                toml::Value::Float(*i as f64)
            }
            _ => v.clone(),
        })
    }

    /// Structural checks: what a study must not pin or set twice.
    fn conflicts(
        &self,
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
    ) -> Result<(), StudyError> {
        self.ratio_axes_own_their_fields(axes, base_fields)?;
        self.one_axis_per_field(axes)?;
        self.r1_d_follows_d_alone(axes, couplings)?;
        self.followers_not_pinned(axes, base_fields)
    }

    /// A derived ratio axis owns its guideway field: one such axis, and neither `[base]` nor
    /// another axis sets the field.
    fn ratio_axes_own_their_fields(
        &self,
        axes: &[Axis],
        base_fields: &[String],
    ) -> Result<(), StudyError> {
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
        Ok(())
    }

    /// No field is set by two axes: the later would override the earlier at every point, and
    /// the earlier's column would show values that no launch uses. The fields of a
    /// categorical axis (any set's, a `model` preset's included) count as that axis's.
    fn one_axis_per_field(&self, axes: &[Axis]) -> Result<(), StudyError> {
        for (b, bx) in axes.iter().enumerate() {
            for field in &bx.fields {
                let Some(a) = axes[..b].iter().position(|ax| has(&ax.fields, field)) else {
                    continue;
                };
                let (first, second) = (excerpt(&axes[a].name), excerpt(&bx.name));
                return Err(self.err(
                    self.field_key(b, bx, field),
                    format!("`{field}` is set by two axes, axis[{a}] `{first}` and axis[{b}] `{second}`: every launch would take axis[{b}]'s value while the column `{first}` shows axis[{a}]'s; vary `{field}` on one axis only (to pair its values with another axis's, give both the same `group`)"),
                ));
            }
        }
        Ok(())
    }

    /// `[couplings] r1_d = "follows_d"` sets `r1_d` from `d`: no axis may also set it.
    fn r1_d_follows_d_alone(&self, axes: &[Axis], couplings: Couplings) -> Result<(), StudyError> {
        if couplings.r1_d != R1Coupling::FollowsD {
            return Ok(());
        }
        match axes.iter().enumerate().find(|(_, ax)| has(&ax.fields, "r1_d")) {
            Some((a, ax)) => Err(self.err(
                self.field_key(a, ax, "r1_d"),
                "[couplings] r1_d = \"follows_d\" sets r1_d from d; remove it here (set the ratio through r1_d and d in [base])",
            )),
            None => Ok(()),
        }
    }

    /// Defaults that follow other fields (`d_r`, `j`) must not be pinned in `[base]` or a set
    /// while an axis varies what they follow.
    fn followers_not_pinned(
        &self,
        axes: &[Axis],
        base_fields: &[String],
    ) -> Result<(), StudyError> {
        for (field, follows, rule) in [
            (
                "d_r",
                ["d", "l_v"],
                "d_r = (l_v - d)/2 (docs/MODEL.md, Section 4)",
            ),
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

    /// The parameters of one point: `[base]`, each axis's value, the sampled values, then
    /// the couplings and the ratios (axes' first, then sampled).
    fn resolve(
        &self,
        e: &Expansion<'_>,
        base_json: &Json,
        coords: &[usize],
        sampled: Option<(&Sampling, &[f64])>,
    ) -> Result<Params, StudyError> {
        let (base, axes, couplings) = (e.base, e.axes, e.couplings);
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
                (kind, AxisValue::Ratio(r)) => {
                    ratios.push((format!("axis[{a}].param"), kind.clone(), *r))
                }
                _ => unreachable!("axis kinds and values agree"),
            }
        }
        if let Some((sm, values)) = sampled {
            for (j, (q, &x)) in sm.uncertain.iter().zip(values).enumerate() {
                let key = format!("uncertain[{j}].param");
                match &q.target {
                    Target::Field(path) => {
                        overrides::set_path(&mut json, path, &toml::Value::Float(x), &key)
                            .map_err(|e| self.key_err(e))?
                    }
                    Target::MassRatio => ratios.push((key, AxisKind::MassRatio, x)),
                    Target::RigidityRatio => ratios.push((key, AxisKind::RigidityRatio, x)),
                }
            }
        }
        let mut p = match Params::deserialize(&json) {
            Ok(p) => p,
            Err(_) => overrides::from_json(json, "").map_err(|e| self.key_err(e))?,
        };
        if couplings.r1_d == R1Coupling::FollowsD {
            p.r1_d = base.r1_d * (p.d / base.d);
        }
        for (key, kind, r) in ratios {
            match kind {
                AxisKind::MassRatio => p.rho_g_a_g = p.m_v() / (r * p.l_g),
                AxisKind::RigidityRatio => {
                    if p.rigid_guideway {
                        return Err(self.err(
                            key,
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

const ZETA_F_DERIVED: &str = "zeta_f is always derived as l_g - d - zeta_r (Fig. 1 geometry, docs/MODEL.md Section 4); remove it so that it follows l_g and d";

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
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n[[axis]]\nparam = \"l_g\"\nvalues = [9.0]\n", "axis[1].param"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n[[axis]]\nparam = \"d\"\nname = \"l_g\"\nvalues = [3.0]\n", "axis[1].name"),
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
    fn one_field_is_set_by_one_axis_only() {
        // Issue 9, part 3: column `a` would show 6/7 while every launch used 8/9.
        let (k, r) = key_of(plan("[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n").unwrap_err());
        assert_eq!(k, "axis[1].param");
        assert!(
            r.starts_with("`l_g` is set by two axes, axis[0] `a` and axis[1] `b`"),
            "{r}"
        );
        // Zipped is no different.
        let e = plan("[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].param");
        // A set's field counts as its axis's, whichever axis comes first.
        let l_g = "[[axis]]\nparam = \"l_g\"\nvalues = [6, 7]\n";
        let sets =
            "[[axis]]\nname = \"s\"\nsets = [{ label = \"x\" }, { label = \"y\", l_g = 9 }]\n";
        let (k, r) = key_of(plan(&format!("{l_g}{sets}")).unwrap_err());
        assert_eq!(k, "axis[1].sets[1].l_g");
        assert!(r.contains("axis[0] `l_g` and axis[1] `s`"), "{r}");
        let (k, r) = key_of(plan(&format!("{sets}{l_g}")).unwrap_err());
        assert_eq!(k, "axis[1].param");
        assert!(r.contains("axis[0] `s` and axis[1] `l_g`"), "{r}");
        // So do the fields of a `model` preset.
        let e = plan("[[axis]]\nparam = \"model\"\nvalues = [\"elastic_elastic\", \"rigid_elastic\"]\n[[axis]]\nname = \"ei\"\nsets = [{ label = \"soft\", e_v_i_v = 1.2e6 }]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].sets[0].e_v_i_v");
        // Different fields, or [base] and an axis, are fine.
        assert!(plan(&format!("[base]\nl_g = 10.0\n{l_g}[[axis]]\nname = \"s\"\nsets = [{{ label = \"x\", d = 3.0 }}]\n")).is_ok());
    }

    #[test]
    fn a_study_name_must_fit_a_file_name() {
        let named = |n: &str| plan(&format!("[study]\nname = \"{n}\"\n"));
        assert_eq!(named(&"a".repeat(MAX_NAME_BYTES)).unwrap().name.len(), 255);
        let (k, r) = key_of(named(&"a".repeat(10 << 20)).unwrap_err());
        assert_eq!(k, "study.name");
        assert!(
            r.contains("has 10485760 bytes, at most 255 are allowed"),
            "{r}"
        );
        assert!(
            r.len() < 400,
            "the name is not repeated in full: {} bytes",
            r.len()
        );
        for (n, rule) in [
            ("", "must not be empty"),
            ("a/b", "must be letters, digits"),
            ("..", "must not start with `.`"),
        ] {
            let (k, r) = key_of(named(n).unwrap_err());
            assert_eq!(k, "study.name");
            assert!(r.contains(rule), "{n}: {r}");
        }
        let p = named("my_study").unwrap();
        assert_eq!(p.results_dir(), Path::new("results/my_study"));
    }

    #[test]
    fn numbers_in_messages_are_short() {
        let p = plan("[study]\non_invalid = \"record\"\n[[axis]]\nparam = \"p_max\"\nfrom = 1e300\nto = 1e308\nsteps = 2\n").unwrap();
        assert!(
            p.axes[0]
                .spec
                .starts_with("3 values, 1e300 .. 1e308 (linear, 2 intervals)"),
            "{}",
            p.axes[0].spec
        );
        let p = plan("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 80\n").unwrap();
        assert!(
            p.axes[0]
                .spec
                .starts_with("81 values, 4 .. 12 (linear, 80 intervals): 4.0, 4.1"),
            "{}",
            p.axes[0].spec
        );
        let cases = [
            ("[[axis]]\nparam = \"mass_ratio\"\nfrom = -1e308\nto = 1.0\nsteps = 2\nscale = \"log\"\n", "axis[0].from", "a log range needs both ends > 0, not -1e308"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 5e-324\nto = 5e-324\nsteps = 2\n", "axis[0].to", "must differ from `from` (both are 5e-324)"),
            ("[[axis]]\nparam = \"n_v\"\nfrom = 0\nto = 1e-7\nsteps = 2\n", "axis[0].steps", "`n_v` takes whole numbers, but value 1 of the range is 5e-8"),
            ("[[axis]]\nparam = \"mass_ratio\"\nvalues = [1, -1e-320]\n", "axis[0].values[1]", "a mass_ratio must be a number > 0, not -1e-320"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 1.0\nto = inf\nsteps = 2\n", "axis[0].to", "must be a finite number, not inf"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 1.0\nto = 2.0\nsteps = 200000\n", "axis[0].steps", "at most 200000 values per axis, not 200001"),
        ];
        for (text, key, reason) in cases {
            let (k, r) = key_of(plan(text).unwrap_err());
            assert_eq!((k.as_str(), r.contains(reason)), (key, true), "{text}: {r}");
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
        assert!(r.contains("1000000 points (1000 (l_g) x 1000 (d))"), "{r}");
        assert!(r.contains("above the cap of 20000"), "{r}");
    }

    #[test]
    fn a_grid_count_that_overflows_is_refused_naming_the_axes() {
        // 65 axes of two (empty) sets: 2^65 points, more than a 64-bit count holds.
        let two_sets = |name: String| {
            format!(
                "[[axis]]\nname = \"{name}\"\nsets = [{{ label = \"x\" }}, {{ label = \"y\" }}]\n"
            )
        };
        let axes: String = (0..65).map(|i| two_sets(format!("a{i}"))).collect();
        let (k, r) = key_of(plan(&axes).unwrap_err());
        assert_eq!(k, "study.max_points");
        assert!(r.contains("overflows a 64-bit count"), "{r}");
        assert!(r.contains("(2 (a0) x 2 (a1) x "), "{r}");
        assert!(r.contains(" x 2 (a64))"), "{r}");
        assert!(!r.contains("e+") && !r.contains("000000000000"), "{r}");
        // Below the overflow, the count is exact: 2^40 points.
        let axes: String = (0..40).map(|i| two_sets(format!("z{i}"))).collect();
        let (_, r) = key_of(plan(&format!("[study]\nmax_points = 1000000\n{axes}")).unwrap_err());
        assert!(
            r.contains("the grid has 1099511627776 points (2 (z0) x "),
            "{r}"
        );
        assert!(
            r.contains("above the cap of 1000000; split the study"),
            "{r}"
        );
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
