//! A study's `table.json` read back: the typed document that [`crate::table::write_tables`]
//! writes, for the readers of a results directory (the figures, the reproduction's checks, a
//! notebook's binding).
//!
//! `{"format": "tipoff-sweep-table/1", "metadata": {...}, "columns": [...], "rows": [...]}`
//! ([`Table`]): the [`Metadata`] (study, solver, grid, [`Axis`]es with their values and sets,
//! [`Design`], totals, matrices written), the [`Column`]s with their kind, unit and
//! description, and one [`Row`] per point, keyed by column name. [`read`] parses
//! `<dir>/table.json`; every error names the file.
//!
//! `metadata.matrices` and `metadata.design` are optional (tables of earlier engine versions
//! lack them); every other field is required.

use std::collections::BTreeMap;
use std::ops::Index;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::{Map, Value as Json};

use crate::study::{Combine, Couplings};

/// The `format` of the tables this module reads.
pub const FORMAT: &str = "tipoff-sweep-table/1";

/// A `table.json` that cannot be read back. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be read.
    #[error("cannot read {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The file is not JSON.
    #[error("{}: not valid JSON: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error, with line and column.
        #[source]
        source: serde_json::Error,
    },

    /// The file is JSON but not a sweep table: another `format`, or a field missing or of the
    /// wrong type.
    #[error("{}: {reason}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
}

impl ReadError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            ReadError::Io { path, .. }
            | ReadError::Json { path, .. }
            | ReadError::Format { path, .. } => path,
        }
    }
}

/// A study's `table.json`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Table {
    /// [`FORMAT`].
    pub format: String,
    /// What the rows are: the study, the solver, the grid, the design.
    pub metadata: Metadata,
    /// The columns of the rows, in `table.csv`'s order.
    pub columns: Vec<Column>,
    /// One row per point, in grid order.
    pub rows: Vec<Row>,
}

/// `table.json`'s `metadata`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Metadata {
    /// The study's name.
    pub study: String,
    /// The study's description (`[study] description`), if it has one.
    pub description: Option<String>,
    /// The study file's name.
    pub study_file: String,
    /// SHA-256 of the study file.
    pub study_sha256: String,
    /// The plan's hash (the resume identity of the points).
    pub plan_sha256: String,
    /// The solver build that computed the points.
    pub solver: Solver,
    /// The version of the study engine that wrote the table.
    pub sweep_version: String,
    /// The grid's shape as text (`41 (mass_ratio) x 41 (rigidity_ratio)`), for people;
    /// [`Table::dimensions`] gives the dimensions.
    pub grid: String,
    /// `[study] combine`.
    pub combine: Combine,
    /// The axes, in the study file's order.
    pub axes: Vec<Axis>,
    /// `[couplings]`.
    pub couplings: Couplings,
    /// The model options (formulation, integrator settings): each its value, or `"varies"`.
    pub model_options: Map<String, Json>,
    /// Every quantity that is the same at all points.
    pub fixed: Map<String, Json>,
    /// The count of points per status (`points`, `ok`, `failed`, `out_of_regime`,
    /// `invalid`).
    pub totals: BTreeMap<String, u64>,
    /// The outputs written as `<output>.csv` contour matrices, in order; `None` in a table
    /// written before the field (every `<output>.csv` present is then one).
    #[serde(default)]
    pub matrices: Option<Vec<String>>,
    /// The design: a grid, or the sampled design's description.
    #[serde(default)]
    pub design: Design,
    /// The study's `[limits]` (empty: none, or a table written before the field).
    #[serde(default)]
    pub limits: Vec<LimitBounds>,
}

/// One entry of `metadata.limits`: an output's bounds (a value outside them is beyond the
/// limit).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct LimitBounds {
    /// The output (a column of the table).
    pub output: String,
    /// Beyond when the value is below.
    #[serde(default)]
    pub min: Option<f64>,
    /// Beyond when the value is above.
    #[serde(default)]
    pub max: Option<f64>,
    /// Beyond when the magnitude is above.
    #[serde(default)]
    pub abs_max: Option<f64>,
}

impl Metadata {
    /// The axis named `name`.
    pub fn axis(&self, name: &str) -> Option<&Axis> {
        self.axes.iter().find(|a| a.name == name)
    }
}

/// The solver build of `metadata.solver`.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct Solver {
    /// Crate name (`tipoff`).
    pub name: String,
    /// Crate version.
    pub version: String,
    /// The build's fingerprint (16 hex digits).
    pub fingerprint: String,
}

/// One entry of `metadata.axes`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Axis {
    /// The axis's column name.
    pub name: String,
    /// What it varies.
    pub kind: AxisKind,
    /// The parameter it sets (`parameter` axes), the rule it sets one by (the ratios); `None`
    /// for a set axis.
    pub param: Option<String>,
    /// Its values in order: numbers, or a set axis's labels (as the rows hold them).
    pub values: Vec<Json>,
    /// A set axis's sets: label -> the overrides the set assigns, an object (nested tables
    /// as objects).
    #[serde(default)]
    pub sets: Option<BTreeMap<String, Json>>,
}

impl Axis {
    /// The values as numbers, or `None` when one is not (a set axis's labels).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        self.values.iter().map(Json::as_f64).collect()
    }

    /// What set `label` assigns; `None` when the axis has no such set.
    pub fn set(&self, label: &str) -> Option<&Map<String, Json>> {
        self.sets.as_ref()?.get(label)?.as_object()
    }
}

/// What an axis varies, as `metadata.axes[].kind` says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// A parameter (`param`).
    Parameter,
    /// The mass ratio (sets the guideway's mass per length).
    MassRatio,
    /// The rigidity ratio (sets the guideway's rigidity).
    RigidityRatio,
    /// Categorical: each value is a labelled set of overrides.
    Sets,
}

/// `metadata.design`: `"grid"`, or the description of a sampled design.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(try_from = "DesignRepr")]
pub enum Design {
    /// A grid study: one launch per grid point.
    #[default]
    Grid,
    /// A sampled design: the same sample rows at every grid point.
    Sampled(SampledDesign),
}

impl Design {
    /// The sampled design, if it is one.
    pub fn sampled(&self) -> Option<&SampledDesign> {
        match self {
            Design::Grid => None,
            Design::Sampled(s) => Some(s),
        }
    }
}

/// How `metadata.design` is written: a name or an object.
#[derive(Deserialize)]
#[serde(untagged)]
enum DesignRepr {
    Sampled(SampledDesign),
    Name(String),
}

impl TryFrom<DesignRepr> for Design {
    type Error = String;

    fn try_from(r: DesignRepr) -> Result<Self, String> {
        match r {
            DesignRepr::Sampled(s) => Ok(Design::Sampled(s)),
            DesignRepr::Name(n) if n == "grid" => Ok(Design::Grid),
            DesignRepr::Name(n) => Err(format!(
                "metadata.design is `{n}`: expected \"grid\" or a sampled design's object"
            )),
        }
    }
}

/// A sampled design as `metadata.design` describes it (the same object opens `stats.json`
/// and `sensitivity.json`).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct SampledDesign {
    /// The design's kind: `monte_carlo`, `lhs`, `sobol` or `saltelli`.
    #[serde(rename = "design")]
    pub kind: String,
    /// `[study] samples` (base samples of a Saltelli design).
    pub samples: u64,
    /// `[study] seed`.
    pub seed: u64,
    /// Sample rows at each grid point.
    pub rows_per_grid_point: u64,
    /// The grid's shape as text (`no axes` for a purely sampled study).
    pub grid: String,
    /// The uncertain quantities, in the study file's order.
    pub uncertain: Vec<Uncertain>,
}

/// One uncertain quantity of a sampled design.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Uncertain {
    /// The parameter it perturbs (its column name).
    pub param: String,
    /// The distribution as the study gives it (`normal(mean = 70000, sd = 1750)`).
    pub distribution: String,
    /// Its nominal value (`None`: not a finite number).
    pub nominal: Option<f64>,
    /// The distribution's mean.
    pub mean: Option<f64>,
    /// The distribution's standard deviation.
    pub sd: Option<f64>,
}

/// One entry of `table.json`'s `columns`.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct Column {
    /// Column name (a row's key).
    pub name: String,
    /// What the column holds.
    pub kind: ColumnKind,
    /// Its unit (`-` for a dimensionless number); `None` for a column that is not a number
    /// (status, error, flags, set labels).
    pub unit: Option<String>,
    /// What it is (for an axis: how its values were given, e.g. `range (log, ...)`).
    pub description: String,
}

impl Column {
    /// The unit, empty for a column that is not a number.
    pub fn unit_text(&self) -> &str {
        self.unit.as_deref().unwrap_or("")
    }
}

/// The kind of a [`Column`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ColumnKind {
    /// The point index.
    Index,
    /// The sample row at the grid point (sampled designs).
    Sample,
    /// An axis's value.
    Axis,
    /// Another quantity that varies across the points.
    Parameter,
    /// The point's status (`ok`, `failed`, `out_of_regime`, `invalid`).
    Status,
    /// An output of the launch.
    Output,
    /// Why the point is not ok.
    Error,
}

/// One row of `table.json`: the values keyed by column name (`null` where empty).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(transparent)]
pub struct Row(pub Map<String, Json>);

/// What a row gives for a column it does not have.
static NULL: Json = Json::Null;

impl Row {
    /// The value of `column` (`null` when empty or absent).
    pub fn get(&self, column: &str) -> &Json {
        self.0.get(column).unwrap_or(&NULL)
    }

    /// The value of `column` as a number (`None` when empty, absent or not a number).
    pub fn number(&self, column: &str) -> Option<f64> {
        self.get(column).as_f64()
    }

    /// Whether the point's status is `ok` (only those have outputs).
    pub fn is_ok(&self) -> bool {
        self.get("status") == "ok"
    }
}

/// `row[column]`: [`Row::get`].
impl<S: AsRef<str>> Index<S> for Row {
    type Output = Json;

    fn index(&self, column: S) -> &Json {
        self.get(column.as_ref())
    }
}

impl Table {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The output columns, in order.
    pub fn outputs(&self) -> impl Iterator<Item = &Column> {
        self.columns.iter().filter(|c| c.kind == ColumnKind::Output)
    }

    /// The grid's dimensions, slowest first, each the indices (into `metadata.axes`) of its
    /// axes: one axis, or several zipped. With `combine = "zip"` every axis is one dimension;
    /// otherwise two axes share one when their values advance together over the rows (the
    /// axes of a `group`; the axes of different dimensions of at least two values never do),
    /// and an axis of a single value is a dimension of its own.
    pub fn dimensions(&self) -> Vec<Vec<usize>> {
        let axes = &self.metadata.axes;
        if axes.is_empty() {
            return Vec::new();
        }
        if self.metadata.combine == Combine::Zip {
            return vec![(0..axes.len()).collect()];
        }
        // The value index of every axis at every row (`None`: not one of its values).
        let steps: Vec<Vec<Option<usize>>> = axes
            .iter()
            .map(|a| {
                self.rows
                    .iter()
                    .map(|r| a.values.iter().position(|v| *v == r[&a.name]))
                    .collect()
            })
            .collect();
        let mut dims: Vec<Vec<usize>> = Vec::new();
        for (a, axis) in axes.iter().enumerate() {
            let zipped_with = |d: &Vec<usize>| {
                let first = d[0];
                axis.values.len() > 1
                    && axes[first].values.len() == axis.values.len()
                    && steps[first] == steps[a]
            };
            match dims.iter_mut().find(|d| zipped_with(d)) {
                Some(d) => d.push(a),
                None => dims.push(vec![a]),
            }
        }
        dims
    }
}

/// The fields [`read`] looks at first: whether the file is a sweep table at all.
#[derive(Deserialize)]
struct Head {
    #[serde(default)]
    format: Json,
}

/// Read `<dir>/table.json`.
pub fn read(dir: &Path) -> Result<Table, ReadError> {
    let path = dir.join("table.json");
    let text = std::fs::read_to_string(&path).map_err(|source| ReadError::Io {
        path: path.clone(),
        source,
    })?;
    parse(&text, &path)
}

/// Parse the text of a `table.json` (`path` names it in errors): JSON, then a sweep table's
/// `format`, then the document.
pub fn parse(text: &str, path: &Path) -> Result<Table, ReadError> {
    let not_a_table = |e: serde_json::Error| ReadError::Format {
        path: path.to_path_buf(),
        reason: format!("not a sweep table: {e}"),
    };
    serde_json::from_str::<serde::de::IgnoredAny>(text).map_err(|source| ReadError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    let head: Head = serde_json::from_str(text).map_err(not_a_table)?;
    if head.format.as_str() != Some(FORMAT) {
        return Err(ReadError::Format {
            path: path.to_path_buf(),
            reason: format!(
                "not a sweep table (format {}, expected \"{FORMAT}\")",
                head.format
            ),
        });
    }
    serde_json::from_str(text).map_err(not_a_table)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{run, Plan, RunOptions};

    /// `study` run into a temporary directory, its table read back.
    fn run_and_read(study: &str) -> (tempfile::TempDir, Table) {
        let plan = Plan::from_str(study, Path::new("results_test.toml")).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let opts = RunOptions::new(dir.path().join("r"), 1);
        run(&plan, &opts).unwrap();
        let table = read(&opts.out_dir).unwrap();
        (dir, table)
    }

    const RIGID: &str = "[base]\nmodel = \"rigid_rigid\"\n";

    #[test]
    fn a_table_the_engine_writes_reads_back_typed() {
        let study = format!(
            "{RIGID}[study]\nname = \"typed\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0]\n[[axis]]\nname = \"ei\"\nsets = [{{ label = \"a\" }}, {{ label = \"b\", e_v_i_v = 2e6 }}, {{ label = \"c\" }}]\n[outputs]\ncolumns = [\"theta_deg\", \"t_r\"]\n"
        );
        let (_dir, t) = run_and_read(&study);
        assert_eq!(t.format, FORMAT);
        let m = &t.metadata;
        assert_eq!(m.study, "typed");
        assert_eq!(m.study_file, "results_test.toml");
        assert_eq!(m.solver.name, "tipoff");
        assert_eq!(m.grid, "2 (l_g) x 3 (ei)");
        assert_eq!(m.combine, Combine::Product);
        assert_eq!(m.design, Design::Grid);
        assert_eq!(m.totals["points"], 6);
        assert_eq!(m.totals["ok"], 6);
        assert_eq!(m.matrices, Some(vec!["theta_deg".into(), "t_r".into()]));
        let (lg, ei) = (&m.axes[0], &m.axes[1]);
        assert_eq!((lg.name.as_str(), lg.kind), ("l_g", AxisKind::Parameter));
        assert_eq!(lg.numbers(), Some(vec![6.0, 7.0]));
        assert_eq!(lg.param.as_deref(), Some("l_g"));
        assert_eq!((ei.kind, ei.numbers()), (AxisKind::Sets, None));
        assert_eq!(ei.set("b").unwrap()["e_v_i_v"], 2e6);
        assert!(ei.set("a").unwrap().is_empty() && ei.set("z").is_none());
        assert_eq!(m.axis("ei"), Some(ei));

        let kinds: Vec<(&str, ColumnKind)> = t
            .columns
            .iter()
            .map(|c| (c.name.as_str(), c.kind))
            .collect();
        assert_eq!(
            kinds[..3],
            [
                ("index", ColumnKind::Index),
                ("l_g", ColumnKind::Axis),
                ("ei", ColumnKind::Axis)
            ]
        );
        assert_eq!(kinds.last(), Some(&("error", ColumnKind::Error)));
        let outputs: Vec<&str> = t.outputs().map(|c| c.name.as_str()).collect();
        assert_eq!(outputs, ["theta_deg", "t_r"]);
        let theta = t.column("theta_deg").unwrap();
        assert_eq!(
            (theta.unit.as_deref(), theta.unit_text()),
            (Some("deg"), "deg")
        );
        assert_eq!(t.column("status").unwrap().unit_text(), "");

        assert_eq!(t.rows.len(), 6);
        let r = &t.rows[4];
        assert_eq!((r.number("l_g"), &r["ei"]), (Some(7.0), &Json::from("b")));
        assert!(r.is_ok() && r.number("theta_deg").is_some_and(f64::is_finite));
        assert_eq!(
            (&r["error"], &r["no such column"]),
            (&Json::Null, &Json::Null)
        );
        assert_eq!(t.dimensions(), [vec![0], vec![1]]);
    }

    #[test]
    fn dimensions_come_from_the_rows_not_the_grid_text() {
        // `l_g` and `zeta_r` share a group, the set axis between them: two dimensions.
        let study = format!(
            "{RIGID}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0, 8.0]\ngroup = \"g\"\n[[axis]]\nname = \"m\"\nsets = [{{ label = \"a\" }}, {{ label = \"b\" }}]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2, 0.3]\ngroup = \"g\"\n[outputs]\ncolumns = [\"t_r\"]\n"
        );
        let (_dir, t) = run_and_read(&study);
        assert_eq!(t.metadata.grid, "3 (l_g, zeta_r zipped) x 2 (m)");
        assert_eq!(t.dimensions(), [vec![0, 2], vec![1]]);

        // combine = "zip": one dimension; a sampled design with a grid axis: the axis's.
        let zip = format!(
            "{RIGID}[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2]\n[outputs]\ncolumns = [\"t_r\"]\n"
        );
        assert_eq!(run_and_read(&zip).1.dimensions(), [vec![0, 1]]);
        let sampled = format!(
            "{RIGID}[study]\ndesign = \"lhs\"\nsamples = 3\nseed = 7\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 7.0]\n[[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 3500.0\n[outputs]\ncolumns = [\"t_r\"]\n"
        );
        let t = run_and_read(&sampled).1;
        let design = t.metadata.design.sampled().unwrap();
        assert_eq!(
            (
                design.kind.as_str(),
                design.samples,
                design.rows_per_grid_point
            ),
            ("lhs", 3, 3)
        );
        assert_eq!(
            (design.uncertain[0].param.as_str(), design.grid.as_str()),
            ("p_max", "2 (l_g)")
        );
        assert_eq!((t.rows.len(), t.dimensions()), (6, vec![vec![0]]));
    }

    /// The tables committed under `results/` (written by earlier builds of the engine) read
    /// back, with the dimensions their grid text names.
    #[test]
    fn the_committed_tables_read_back() {
        let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results");
        let expect = [
            ("mass_rigidity", 2, false),
            ("resting_shoes", 2, false),
            ("guideway_length", 2, false),
            ("shoe_distance", 2, false),
            ("dispersion", 0, true),
            ("sensitivity", 0, true),
        ];
        for (name, dims, sampled) in expect {
            let t = read(&results.join(name)).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(t.metadata.study, name);
            assert_eq!(t.dimensions().len(), dims, "{name}: {}", t.metadata.grid);
            assert_eq!(t.metadata.design.sampled().is_some(), sampled, "{name}");
            assert_eq!(t.rows.len() as u64, t.metadata.totals["points"], "{name}");
        }
    }

    #[test]
    fn broken_files_are_errors_naming_the_file() {
        let path = Path::new("some/dir/table.json");
        let err = |text: &str| parse(text, path).unwrap_err();
        let e = err("{\"format\": \"something else\"}");
        assert_eq!(
            e.to_string(),
            "some/dir/table.json: not a sweep table (format \"something else\", expected \"tipoff-sweep-table/1\")"
        );
        assert!(matches!(err("[1, 2]"), ReadError::Format { .. }));
        let e = err("{\"format\": ");
        assert!(matches!(e, ReadError::Json { .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("some/dir/table.json: not valid JSON: "),
            "{e}"
        );
        let e = err(&format!("{{\"format\": \"{FORMAT}\", \"columns\": []}}"));
        assert!(
            e.to_string()
                .starts_with("some/dir/table.json: not a sweep table: missing field `metadata`"),
            "{e}"
        );
        assert_eq!(e.path(), path);
        let missing = read(Path::new("/no/such/dir")).unwrap_err();
        assert!(matches!(missing, ReadError::Io { .. }));
        assert_eq!(missing.to_string(), "cannot read /no/such/dir/table.json");
    }

    #[test]
    fn designs_read_as_grid_or_sampled() {
        let d: Design = serde_json::from_str("\"grid\"").unwrap();
        assert_eq!(d, Design::Grid);
        assert!(serde_json::from_str::<Design>("\"lattice\"").is_err());
        let s: Design = serde_json::from_str(
            r#"{"study": "s", "design": "lhs", "samples": 8, "seed": 1, "rows_per_grid_point": 8, "grid": "no axes",
               "uncertain": [{"param": "p_max", "distribution": "normal(mean = 1, sd = 0.1)", "nominal": 1.0, "mean": 1.0, "sd": 0.1}]}"#,
        )
        .unwrap();
        let s = s.sampled().unwrap();
        assert_eq!(
            (s.kind.as_str(), s.samples, s.uncertain[0].param.as_str()),
            ("lhs", 8, "p_max")
        );
    }
}
