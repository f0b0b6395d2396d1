//! The result tables: `table.csv`, `table.json` and, for two-dimensional studies, the contour
//! matrices `<output>.csv`.
//!
//! They hold only what the study and the solver determine: rows in grid order, numbers in their
//! shortest round-trip form (the same digits in CSV and JSON), metadata without dates, wall
//! times or thread counts (those go to `run.json` and `points.jsonl`). So the bytes are the
//! same for any `--jobs` and for every rerun with the same study file and solver build.
//!
//! Columns: `index`, one per axis, one per other quantity that varies across the points
//! (parameters by their `Params` names, plus the derived `d_r`, `j`, `zeta_f`, `m_v`, `m_g`,
//! `mass_ratio`, `rigidity_ratio`), `status`, the selected outputs, `error`.
//!
//! `table.json`'s `metadata.matrices` lists the outputs written as matrices. Before writing, a
//! matrix the previous `table.json` listed and this run does not write is deleted, so a name
//! dropped from `[outputs] matrices` leaves no stale `<output>.csv` behind; only files listed
//! there are ever deleted.

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

use rayon::prelude::*;
use serde_json::{json, Map, Value as Json};
use tipoff::Params;

use crate::error::RunError;
use crate::export;
use crate::outputs::Output;
use crate::overrides::to_json;
use crate::record::{self, Kept, SolverId, Status};
use crate::study::{Axis, AxisKind, AxisValue, Plan};
use crate::text::join;

/// Counts over the grid points, one field per [`Status`] (serialised in this order into
/// `table.json` and `run.json`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Totals {
    /// Grid points.
    pub points: usize,
    /// Computed.
    pub ok: usize,
    /// Failed launches.
    pub failed: usize,
    /// Launches outside the model's validity regime (`tipoff::Regime`).
    pub out_of_regime: usize,
    /// Invalid parameters (recorded).
    pub invalid: usize,
}

impl Totals {
    /// The counter of `status`: the one place a status is mapped to its field, so a new status
    /// is a field above and an arm here.
    fn counter(&mut self, status: Status) -> &mut usize {
        match status {
            Status::Ok => &mut self.ok,
            Status::Failed => &mut self.failed,
            Status::OutOfRegime => &mut self.out_of_regime,
            Status::Invalid => &mut self.invalid,
        }
    }

    /// Count one more point, of `status`.
    pub fn add(&mut self, status: Status) {
        self.points += 1;
        *self.counter(status) += 1;
    }

    /// The number of points of `status`.
    pub fn get(&self, status: Status) -> usize {
        let mut copy = *self;
        *copy.counter(status)
    }

    /// Every status with its count, in [`Status::ALL`] order.
    pub fn counts(&self) -> impl Iterator<Item = (Status, usize)> + '_ {
        Status::ALL.into_iter().map(|s| (s, self.get(s)))
    }

    /// `3 ok, 1 failed, 0 invalid`: every status, in [`Status::ALL`] order.
    pub fn counts_text(&self) -> String {
        let parts: Vec<String> = self
            .counts()
            .map(|(s, n)| format!("{n} {}", s.as_str()))
            .collect();
        parts.join(", ")
    }
}

/// The unit of a parameter or derived quantity: `-` for a dimensionless number (the one
/// convention of every table and history file), `None` for what is not a number (flags,
/// choices such as `roots`, set labels), which `table.json` writes as `null`.
fn unit(name: &str) -> Option<&'static str> {
    Some(match name {
        "e_v_i_v" | "e_g_i_g" => "N m^2",
        "rho_v_a_v" | "rho_g_a_g" => "kg/m",
        "l_v" | "l_g" | "d" | "r1_d" | "d_r" | "zeta_r" | "zeta_f" | "thrust_offset" => "m",
        "solver.chatter_speed" => "m/s",
        "theta_e" | "regime.max_slope" | "regime.max_abs_theta" => "rad",
        "j" => "kg m^2",
        "t_b" | "output_dt" | "solver.damped_mode_horizon" => "s",
        "p_max" => "N",
        "g" => "m/s^2",
        "m_v" | "m_g" => "kg",
        // solver.atol applies to every state component in its own unit (m, m/s, rad, rad/s).
        "xi_v"
        | "xi_g"
        | "mass_ratio"
        | "rigidity_ratio"
        | "n_v"
        | "n_g"
        | "solver.rtol"
        | "solver.atol"
        | "solver.max_steps"
        | "solver.max_events"
        | "restitution"
        | "regime.max_deflection_ratio"
        | "regime.max_asin_argument" => "-",
        "solver.baumgarte" => "1/s",
        _ => return None,
    })
}

/// A unit as `table.json` writes it: the text, or `null` for a column that is not a number.
fn unit_json(unit: Option<&str>) -> Json {
    unit.map_or(Json::Null, Json::from)
}

/// Every quantity of a parameter set, flattened: `Params` fields (dotted for `solver.*`) with
/// the optional `d_r`, `j`, `zeta_f` resolved, then `m_v`, `m_g`, `mass_ratio`, `rigidity_ratio`.
pub fn quantities(p: &Params) -> Vec<(String, Json)> {
    quantities_as(p, crate::overrides::has_optional(p))
}

/// [`quantities`], with the optional parameters (thrust curve, ...) when `full`
/// (`overrides::table_json`); a study has them at every point if it has them at one.
fn quantities_as(p: &Params, full: bool) -> Vec<(String, Json)> {
    fn walk(prefix: &str, v: &Json, d: &Map<String, Json>, out: &mut Vec<(String, Json)>) {
        for (k, x) in v.as_object().expect("object") {
            let name = join(prefix, k);
            if x.is_object() {
                walk(&name, x, d, out);
            } else if let Some(r) = d.get(&name) {
                out.push((name, r.clone()));
            } else {
                out.push((name, x.clone()));
            }
        }
    }
    let d = record::derived(p);
    let mut out = Vec::new();
    walk("", &params_json(p, full), &d, &mut out);
    for k in ["m_v", "m_g", "mass_ratio", "rigidity_ratio"] {
        out.push((k.to_string(), d[k].clone()));
    }
    out
}

/// The JSON of a point's parameters the quantities walk (with the optional ones if `full`).
fn params_json(p: &Params, full: bool) -> Json {
    if full {
        crate::overrides::table_json(p)
    } else {
        to_json(p)
    }
}

/// The values of [`quantities_as`], without the names (same order).
fn quantity_values(p: &Params, full: bool) -> Vec<Json> {
    fn walk(top: bool, v: &Json, d: &Map<String, Json>, out: &mut Vec<Json>) {
        for (k, x) in v.as_object().expect("object") {
            if x.is_object() {
                walk(false, x, d, out);
            } else if let Some(r) = d.get(k).filter(|_| top) {
                out.push(r.clone());
            } else {
                out.push(x.clone());
            }
        }
    }
    let d = record::derived(p);
    let mut out = Vec::with_capacity(40);
    walk(true, &params_json(p, full), &d, &mut out);
    for k in ["m_v", "m_g", "mass_ratio", "rigidity_ratio"] {
        out.push(d[k].clone());
    }
    out
}

/// A CSV cell: numbers in shortest round-trip form, strings as they are, `null` empty.
pub fn cell(v: &Json) -> String {
    match v {
        Json::Null => String::new(),
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// How the temporary files of [`write_atomic`] begin: `.sweep-<file name>.<random>.tmp`.
pub const TEMP_PREFIX: &str = ".sweep-";
/// How they end.
pub const TEMP_SUFFIX: &str = ".tmp";

/// Write a file atomically: into a temporary file of its own beside it (a unique name per
/// call, so concurrent writers never share one), flushed to disk, then renamed over `path`.
/// On every error the temporary file is removed and `path` is left as it was.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// [`write_atomic`] with the contents written by `write` (a test can make it fail).
fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), RunError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let prefix = format!("{TEMP_PREFIX}{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(TEMP_SUFFIX);
    #[cfg(unix)]
    {
        // The permissions `std::fs::write` gives (0666 less the umask), not tempfile's 0600.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    // Dropping `tmp` on any error below deletes the temporary file.
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(RunError::io("create a temporary file in", dir))?;
    write(tmp.as_file_mut())
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(RunError::io("write", path))?;
    tmp.persist(path)
        .map_err(|e| RunError::io("rename a temporary file into", path)(e.error))?;
    Ok(())
}

enum Kind {
    Index,
    Axis(usize),
    Sample,
    Quantity(usize),
    Status,
    Output(&'static Output),
    Error,
}

struct Column {
    name: String,
    kind: Kind,
}

/// The outputs the previous `dir/table.json` lists in `metadata.matrices`: `None` when the
/// file is missing, unreadable or not JSON, or has no such list (written before the field).
/// Only names of the output catalogue are returned, so the list can never name another file.
fn previous_matrices(dir: &Path) -> Option<Vec<&'static str>> {
    let text = std::fs::read_to_string(dir.join("table.json")).ok()?;
    let doc: Json = serde_json::from_str(&text).ok()?;
    let list = doc.get("metadata")?.get("matrices")?.as_array()?;
    Some(
        list.iter()
            .filter_map(|v| v.as_str().and_then(crate::outputs::find))
            .map(|o| o.name)
            .collect(),
    )
}

/// Delete `dir/<name>.csv` for every matrix the previous `table.json` listed that is not in
/// `current`. A missing or unreadable previous table means no cleanup; a listed file that is
/// already gone is fine; failing to delete one that exists is an error.
fn remove_stale_matrices(dir: &Path, current: &[&str]) -> Result<(), RunError> {
    let Some(previous) = previous_matrices(dir) else {
        return Ok(());
    };
    for name in previous.iter().filter(|n| !current.contains(n)) {
        let path = dir.join(format!("{name}.csv"));
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(RunError::io("remove", &path)(e)),
        }
    }
    Ok(())
}

/// Write `table.csv`, `table.json` and the matrices into `dir`, first deleting the matrices the
/// previous `table.json` listed that this run no longer writes. `keys[i]` is the record key of
/// grid point `i`. Per-point work runs on the current rayon pool.
///
/// The steps: find which quantities vary ([`Quantities`]), choose the columns, count the
/// statuses, drop the stale matrices, then write `table.csv`, `table.json` and the matrices,
/// each streamed row by row from the same [`Rows`] (no table is ever held in memory whole: a
/// 10^6-point `table.json` is ~1 GB).
pub fn write_tables(
    plan: &Plan,
    keys: &[String],
    records: &HashMap<String, Kept>,
    dir: &Path,
    id: &SolverId,
) -> Result<Totals, RunError> {
    let quantities = Quantities::of(plan);
    let columns = columns(plan, &quantities);
    let rows = Rows {
        plan,
        keys,
        records,
        columns: &columns,
        quantities: &quantities,
    };
    let totals = rows.totals();
    let matrices = matrices(plan);
    let matrix_names: Vec<&str> = matrices.iter().map(|o| o.name).collect();
    remove_stale_matrices(dir, &matrix_names)?;

    let model_options = model_options(&quantities.fixed());
    write_atomic_with(&dir.join("table.csv"), |f| write_table_csv(f, &rows))?;
    let metadata = metadata(plan, id, &quantities, model_options, &totals, &matrix_names);
    let head = table_json_head(metadata, plan, &columns)?;
    write_atomic_with(&dir.join("table.json"), |f| {
        write_table_json(f, &head, &rows)
    })?;
    for o in matrices {
        write_atomic(
            &dir.join(format!("{}.csv", o.name)),
            &matrix_csv(plan, keys, records, o),
        )?;
    }
    let finished = export::Finished {
        plan,
        id,
        keys,
        records,
    };
    for e in export::exporters(plan) {
        for (name, bytes) in e.files().iter().zip(e.render(&finished)?) {
            write_atomic(&dir.join(name), &bytes)?;
        }
    }
    Ok(totals)
}

/// The quantities of every point ([`quantities`]): which of them vary across the grid, and the
/// values of those at each point (the fixed ones are the first point's).
struct Quantities {
    /// Names and values at the first point.
    first: Vec<(String, Json)>,
    /// Whether quantity `i` differs from the first point's at some point.
    varies: Vec<bool>,
    /// Where quantity `i` is among the varying ones (`None` if fixed).
    slot: Vec<Option<usize>>,
    /// The values of the varying quantities at each point, by grid index (in `first` order).
    varying: Vec<Box<[Json]>>,
}

impl Quantities {
    /// Two passes over the points, in parallel: which quantities vary, then their values (so
    /// a point's fixed quantities are never held: they are most of its ~40).
    fn of(plan: &Plan) -> Self {
        // Every point lists the optional parameters (motor curve, ...) if any point sets one,
        // so that every point has the same quantities.
        let full = plan
            .points
            .iter()
            .any(|p| crate::overrides::has_optional(&p.params));
        let first = quantities_as(&plan.points[0].params, full);
        let n = first.len();
        let varies = plan.points[1..]
            .par_iter()
            .fold(
                || vec![false; n],
                |mut varies, p| {
                    for (i, v) in quantity_values(&p.params, full).iter().enumerate() {
                        varies[i] |= *v != first[i].1;
                    }
                    varies
                },
            )
            .reduce(
                || vec![false; n],
                |a, b| a.iter().zip(&b).map(|(x, y)| *x || *y).collect(),
            );
        let mut slot = vec![None; n];
        for (s, i) in (0..n).filter(|&i| varies[i]).enumerate() {
            slot[i] = Some(s);
        }
        let varying = plan
            .points
            .par_iter()
            .map(|p| {
                quantity_values(&p.params, full)
                    .into_iter()
                    .zip(&varies)
                    .filter_map(|(v, keep)| keep.then_some(v))
                    .collect()
            })
            .collect();
        Quantities {
            first,
            varies,
            slot,
            varying,
        }
    }

    /// Quantity `i` at grid point `point` (its first-point value if it is fixed).
    fn value(&self, point: usize, i: usize) -> &Json {
        match self.slot[i] {
            Some(s) => &self.varying[point][s],
            None => &self.first[i].1,
        }
    }

    /// The quantities that are the same at every point, by name.
    fn fixed(&self) -> Map<String, Json> {
        self.first
            .iter()
            .zip(&self.varies)
            .filter(|(_, v)| !**v)
            .map(|((n, x), _)| (n.clone(), x.clone()))
            .collect()
    }
}

/// The columns: `index`, the axes, the varying quantities no axis sets, `status`, the selected
/// outputs, `error`.
fn columns(plan: &Plan, quantities: &Quantities) -> Vec<Column> {
    let axis_param = |name: &str| {
        plan.axes
            .iter()
            .any(|a| a.name == name || matches!(&a.kind, AxisKind::Param(p) if p == name))
    };
    let column = |name: &str, kind| Column {
        name: name.to_string(),
        kind,
    };
    let mut columns = vec![column("index", Kind::Index)];
    for (a, ax) in plan.axes.iter().enumerate() {
        columns.push(column(&ax.name, Kind::Axis(a)));
    }
    if plan.sampling.is_some() {
        columns.push(column("sample", Kind::Sample));
    }
    for (i, (name, _)) in quantities.first.iter().enumerate() {
        if quantities.varies[i] && !axis_param(name) {
            columns.push(column(name, Kind::Quantity(i)));
        }
    }
    columns.push(column("status", Kind::Status));
    for o in &plan.columns {
        columns.push(column(o.name, Kind::Output(o)));
    }
    columns.push(column("error", Kind::Error));
    columns
}

/// The rows of the tables, one per grid point in grid order, each made when it is written. A
/// point without a record is a failed row with the error `no record`.
struct Rows<'a> {
    plan: &'a Plan,
    keys: &'a [String],
    records: &'a HashMap<String, Kept>,
    columns: &'a [Column],
    quantities: &'a Quantities,
}

impl Rows<'_> {
    /// The number of rows (grid points).
    fn len(&self) -> usize {
        self.plan.points.len()
    }

    /// The record of row `i`, if there is one.
    fn record(&self, i: usize) -> Option<&Kept> {
        self.records.get(&self.keys[i])
    }

    /// The counts of the rows' statuses.
    fn totals(&self) -> Totals {
        let mut totals = Totals::default();
        for i in 0..self.len() {
            totals.add(self.record(i).map_or(Status::Failed, |r| r.status));
        }
        totals
    }

    /// Row `i`: one value per column.
    fn row(&self, i: usize) -> Vec<Json> {
        let (plan, pt) = (self.plan, &self.plan.points[i]);
        let rec = self.record(i);
        let status = rec.map_or(Status::Failed, |r| r.status);
        self.columns
            .iter()
            .map(|c| match &c.kind {
                Kind::Index => Json::from(pt.index),
                Kind::Axis(a) => plan.axes[*a].values[pt.coords[*a]].label(),
                Kind::Sample => pt.sample.map_or(Json::Null, Json::from),
                Kind::Quantity(q) => self.quantities.value(pt.index, *q).clone(),
                Kind::Status => Json::from(status.as_str()),
                // Only an ok launch has results: the values an out-of-regime launch computed
                // anyway stay in its record (points.jsonl), never in a table.
                Kind::Output(o) => rec
                    .filter(|r| r.status == Status::Ok)
                    .and_then(|r| r.output(o.name))
                    .cloned()
                    .unwrap_or(Json::Null),
                Kind::Error => match rec {
                    Some(r) => r.error.clone().map_or(Json::Null, Json::String),
                    None => Json::from("no record"),
                },
            })
            .collect()
    }

    /// Row `i` as `table.json` writes it: an object, the column names as keys.
    fn object(&self, i: usize) -> Json {
        Json::Object(
            self.columns
                .iter()
                .zip(self.row(i))
                .map(|(c, v)| (c.name.clone(), v))
                .collect(),
        )
    }
}

/// The outputs written as contour matrices: those of `[outputs] matrices` for a
/// two-dimensional study, none otherwise.
fn matrices(plan: &Plan) -> &[&'static Output] {
    if plan.dims.len() == 2 {
        &plan.matrices
    } else {
        &[]
    }
}

/// The model options (formulation, integrator settings), each its fixed value or `varies`.
fn model_options(fixed: &Map<String, Json>) -> Map<String, Json> {
    const MODEL_KEYS: [&str; 13] = [
        "roots",
        "times",
        "vehicle_form",
        "pivot",
        "rigid_vehicle",
        "rigid_guideway",
        "output_dt",
        "solver.method",
        "solver.rtol",
        "solver.atol",
        "solver.max_steps",
        "solver.baumgarte",
        "solver.damped_mode_horizon",
    ];
    MODEL_KEYS
        .iter()
        .map(|k| {
            (
                k.to_string(),
                fixed
                    .get(*k)
                    .cloned()
                    .unwrap_or_else(|| Json::from("varies")),
            )
        })
        .collect()
}

/// `table.json`'s `metadata`: the study, the solver, the grid and its axes, the model options,
/// the fixed quantities, the totals and the matrices written.
fn metadata(
    plan: &Plan,
    id: &SolverId,
    quantities: &Quantities,
    model_options: Map<String, Json>,
    totals: &Totals,
    matrix_names: &[&str],
) -> Json {
    json!({
        "study": plan.name,
        "description": plan.description,
        "study_file": plan.file_name,
        "study_sha256": plan.study_sha256,
        "plan_sha256": plan.plan_sha256,
        "solver": id,
        "sweep_version": env!("CARGO_PKG_VERSION"),
        "grid": plan.shape_text(),
        "combine": plan.combine,
        "axes": plan.axes.iter().map(axis_metadata).collect::<Vec<_>>(),
        "couplings": plan.couplings,
        "model_options": model_options,
        "fixed": quantities.fixed(),
        "totals": totals,
        "matrices": matrix_names,
        "design": match &plan.sampling {
            Some(_) => export::metadata(plan, id),
            None => json!("grid"),
        },
    })
}

/// One entry of `metadata.axes`: name, kind, what it sets, its values (and a set axis's
/// override tables).
fn axis_metadata(a: &Axis) -> Json {
    let (kind, param) = match &a.kind {
        AxisKind::Param(p) => ("parameter", Json::from(p.as_str())),
        AxisKind::MassRatio => (
            "mass_ratio",
            Json::from("rho_g_a_g = m_v / (mass_ratio l_g)"),
        ),
        AxisKind::RigidityRatio => (
            "rigidity_ratio",
            Json::from("e_g_i_g = e_v_i_v / rigidity_ratio"),
        ),
        AxisKind::Sets => ("sets", Json::Null),
    };
    let mut m = Map::new();
    m.insert("name".into(), Json::from(a.name.as_str()));
    m.insert("kind".into(), Json::from(kind));
    m.insert("param".into(), param);
    m.insert(
        "values".into(),
        Json::Array(a.values.iter().map(AxisValue::label).collect()),
    );
    if a.kind == AxisKind::Sets {
        let sets: Map<String, Json> = a
            .values
            .iter()
            .filter_map(|v| match v {
                AxisValue::Set { label, table, .. } => Some((
                    label.clone(),
                    crate::overrides::toml_to_json(&toml::Value::Table(table.clone()), "")
                        .unwrap_or(Json::Null),
                )),
                _ => None,
            })
            .collect();
        m.insert("sets".into(), Json::Object(sets));
    }
    Json::Object(m)
}

/// One entry of `table.json`'s `columns`: name, kind, unit (`-` dimensionless, `null` for
/// what is not a number), description.
fn column_metadata(plan: &Plan, c: &Column) -> Json {
    let (kind, unit, desc) = match &c.kind {
        Kind::Index => (
            "index",
            Some("-"),
            "grid index (row-major, first axis slowest)".to_string(),
        ),
        Kind::Sample => (
            "sample",
            Some("-"),
            match plan.sampling.as_ref().and_then(|s| s.saltelli_role(0)) {
                Some(_) => {
                    let k = plan.sampling.as_ref().map_or(0, |s| s.uncertain.len());
                    format!("sample row at this grid point; Saltelli blocks of k + 2 = {} rows: A, AB1..AB{k} (A with quantity j's column from B), B", k + 2)
                }
                None => {
                    "sample row at this grid point (the same rows at every grid point)".to_string()
                }
            },
        ),
        Kind::Axis(a) => {
            let u = match &plan.axes[*a].kind {
                AxisKind::Param(p) => unit(p),
                AxisKind::MassRatio | AxisKind::RigidityRatio => Some("-"),
                AxisKind::Sets => None,
            };
            ("axis", u, plan.axes[*a].spec.clone())
        }
        Kind::Quantity(_) => (
            "parameter",
            unit(&c.name),
            "varies with the axes".to_string(),
        ),
        Kind::Status => ("status", None, Status::choices_text()),
        Kind::Output(o) => (
            "output",
            (!o.flag).then_some(o.unit),
            o.description.to_string(),
        ),
        Kind::Error => (
            "error",
            None,
            "why the point is not ok (failed, out of regime: which check and by how much, invalid)"
                .to_string(),
        ),
    };
    json!({ "name": c.name, "kind": kind, "unit": unit_json(unit), "description": desc })
}

/// `table.csv`: a plain CSV, the header on line 1, then one row per point. Everything else
/// (study, solver, grid, model options, totals, units) is in `table.json`, so any CSV reader
/// takes the file with no options.
fn write_table_csv(out: impl Write, rows: &Rows) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(std::io::BufWriter::with_capacity(1 << 20, out));
    w.write_record(rows.columns.iter().map(|c| c.name.as_str()))?;
    for i in 0..rows.len() {
        w.write_record(rows.row(i).iter().map(cell))?;
    }
    w.flush()
}

/// The indentation of `serde_json::to_vec_pretty`, which `table.json` is written in.
const INDENT: &[u8] = b"  ";

/// `table.json` up to its rows: format, metadata and column descriptions, pretty-printed, and
/// `"rows": ` (the rows follow, [`write_table_json`]).
fn table_json_head(metadata: Json, plan: &Plan, columns: &[Column]) -> Result<Vec<u8>, RunError> {
    let doc = json!({
        "format": "tipoff-sweep-table/1",
        "metadata": metadata,
        "columns": columns.iter().map(|c| column_metadata(plan, c)).collect::<Vec<_>>(),
        "rows": [],
    });
    let mut bytes = serde_json::to_vec_pretty(&doc).map_err(|source| RunError::Serialise {
        what: "table.json",
        source,
    })?;
    let tail = b"[]\n}";
    assert!(
        bytes.ends_with(tail),
        "the document ends with its empty rows"
    );
    bytes.truncate(bytes.len() - tail.len());
    Ok(bytes)
}

/// `table.json`: `head` ([`table_json_head`]), then the rows as objects, one at a time, in the
/// bytes `serde_json::to_vec_pretty` gives the whole document: each row pretty-printed on its
/// own and indented two levels deeper (a JSON text has no newline but those the formatter
/// writes, strings escape theirs), then a newline.
fn write_table_json(out: impl Write, head: &[u8], rows: &Rows) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::with_capacity(1 << 20, out);
    let deeper = [b"\n".as_slice(), INDENT, INDENT].concat();
    w.write_all(head)?;
    w.write_all(b"[")?;
    let mut text = Vec::new();
    for i in 0..rows.len() {
        w.write_all(if i == 0 { b"" } else { b"," })?;
        w.write_all(&deeper)?;
        text.clear();
        let formatter = serde_json::ser::PrettyFormatter::with_indent(INDENT);
        let mut ser = serde_json::Serializer::with_formatter(&mut text, formatter);
        serde::Serialize::serialize(&rows.object(i), &mut ser)?;
        for line in text.split(|b| *b == b'\n').enumerate() {
            if line.0 > 0 {
                w.write_all(&deeper)?;
            }
            w.write_all(line.1)?;
        }
    }
    if rows.len() > 0 {
        w.write_all(b"\n")?;
        w.write_all(INDENT)?;
    }
    w.write_all(b"]\n}\n")?;
    w.flush()
}

/// The contour matrix of output `o` of a two-dimensional study: first axis down, second
/// across, an empty cell where the point has no value.
fn matrix_csv(
    plan: &Plan,
    keys: &[String],
    records: &HashMap<String, Kept>,
    o: &Output,
) -> Vec<u8> {
    let (rd, cd) = (&plan.dims[0], &plan.dims[1]);
    let (ra, ca) = (&plan.axes[rd.axes[0]], &plan.axes[cd.axes[0]]);
    let mut bytes = Vec::new();
    let mut w = csv::Writer::from_writer(&mut bytes);
    let mut head = vec![format!("{}\\{}", ra.name, ca.name)];
    head.extend(ca.values.iter().map(|v| cell(&v.label())));
    w.write_record(&head).expect("write to memory");
    for r in 0..rd.len {
        let mut line = vec![cell(&ra.values[r].label())];
        for c in 0..cd.len {
            let key = &keys[r * cd.len + c];
            let v = records
                .get(key)
                .and_then(|rec| rec.output(o.name))
                .map(cell)
                .unwrap_or_default();
            line.push(v);
        }
        w.write_record(&line).expect("write to memory");
    }
    w.flush().expect("write to memory");
    drop(w);
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::PointRecord;

    /// Every numeric quantity of a parameter set has a unit (`-` when dimensionless), and
    /// nothing that is not a number has one: the one convention of `table.json`.
    #[test]
    fn every_number_has_a_unit_and_only_numbers_do() {
        let q = quantities(&Params::default());
        assert!(q.len() > 30, "{} quantities", q.len());
        for (name, v) in &q {
            assert_eq!(
                unit(name).is_some(),
                v.is_number(),
                "{name} = {v}: unit {:?}",
                unit(name)
            );
            assert_ne!(unit(name), Some(""), "{name}: dimensionless is `-`");
        }
    }

    #[test]
    fn cells_are_shortest_round_trip() {
        assert_eq!(cell(&Json::from(4.0)), "4.0");
        assert_eq!(cell(&Json::from(0.1)), "0.1");
        assert_eq!(cell(&Json::from(1.2e15)), "1200000000000000.0");
        assert_eq!(cell(&Json::from(1.2e16)), "1.2e+16");
        assert_eq!(cell(&Json::from(1e-8)), "1e-8");
        assert_eq!(cell(&Json::from(-2.3505123456789)), "-2.3505123456789");
        assert_eq!(cell(&Json::from(17u64)), "17");
        assert_eq!(cell(&Json::Null), "");
        assert_eq!(cell(&Json::from("EI01")), "EI01");
        assert_eq!(cell(&Json::Bool(true)), "true");
    }

    #[test]
    fn totals_count_each_status_and_list_them_in_order() {
        let mut t = Totals::default();
        for s in [
            Status::Ok,
            Status::Invalid,
            Status::Ok,
            Status::Failed,
            Status::OutOfRegime,
            Status::Ok,
        ] {
            t.add(s);
        }
        assert_eq!(
            t,
            Totals {
                points: 6,
                ok: 3,
                failed: 1,
                out_of_regime: 1,
                invalid: 1
            }
        );
        assert_eq!(t.get(Status::Ok), 3);
        assert_eq!(t.get(Status::OutOfRegime), 1);
        assert_eq!(
            t.counts_text(),
            "3 ok, 1 failed, 1 out_of_regime, 1 invalid"
        );
        // The serialised order: points, then Status::ALL.
        assert_eq!(
            serde_json::to_string(&t).unwrap(),
            r#"{"points":6,"ok":3,"failed":1,"out_of_regime":1,"invalid":1}"#
        );
    }

    /// The files of `dir`, sorted.
    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn atomic_writes_leave_no_temporary_file_whatever_fails() {
        let t = tempfile::TempDir::new().unwrap();
        let path = t.path().join("table.csv");
        write_atomic(&path, b"first\n").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"first\n");
        assert_eq!(listing(t.path()), ["table.csv"]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_ne!(
                mode & 0o044,
                0,
                "readable beyond the owner, as before: {mode:o}"
            );
        }

        // A disk that fills up half way through: the old file stays, the temporary goes.
        let e = write_atomic_with(&path, |f| {
            f.write_all(&[b'x'; 200_000])?;
            assert_eq!(
                listing(t.path()).len(),
                2,
                "the temporary exists while writing"
            );
            Err(std::io::Error::from_raw_os_error(28)) // ENOSPC
        })
        .unwrap_err();
        let msg = format!("{e}: {}", std::error::Error::source(&e).unwrap());
        assert!(
            msg.contains("cannot write") && msg.contains("table.csv"),
            "{msg}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"first\n");
        assert_eq!(listing(t.path()), ["table.csv"]);

        // The rename fails (the target is a directory): the temporary goes too.
        let target = t.path().join("table.json");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), "x").unwrap();
        let e = write_atomic(&target, b"{}").unwrap_err();
        assert!(
            e.to_string().contains("rename a temporary file into"),
            "{e}"
        );
        assert_eq!(listing(t.path()), ["table.csv", "table.json"]);

        // The directory is gone: the error names it.
        let gone = t.path().join("gone").join("x.csv");
        let e = write_atomic(&gone, b"x").unwrap_err();
        assert!(e.to_string().contains("gone"), "{e}");
    }

    #[test]
    fn concurrent_atomic_writes_of_one_file_never_collide() {
        let t = tempfile::TempDir::new().unwrap();
        let path = t.path().join("run.json");
        std::thread::scope(|s| {
            for i in 0..8 {
                let path = &path;
                s.spawn(move || {
                    for _ in 0..50 {
                        write_atomic(path, format!("{i}\n").as_bytes()).unwrap();
                    }
                });
            }
        });
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.trim().parse::<u32>().unwrap() < 8, "{text}");
        assert_eq!(listing(t.path()), ["run.json"]);
    }

    #[test]
    fn stale_matrices_are_only_the_listed_ones() {
        let t = tempfile::TempDir::new().unwrap();
        let dir = t.path();
        for f in [
            "theta_deg.csv",
            "t_r.csv",
            "theta_dot_deg.csv",
            "notes.csv",
            "x.csv",
        ] {
            std::fs::write(dir.join(f), "old\n").unwrap();
        }
        let exists = |f: &str| dir.join(f).exists();
        // No table.json, or one without `metadata.matrices`, or not JSON: nothing is deleted.
        remove_stale_matrices(dir, &[]).unwrap();
        std::fs::write(dir.join("table.json"), r#"{"metadata": {"study": "s"}}"#).unwrap();
        remove_stale_matrices(dir, &[]).unwrap();
        std::fs::write(dir.join("table.json"), "{ not json").unwrap();
        remove_stale_matrices(dir, &[]).unwrap();
        assert!(exists("theta_deg.csv") && exists("t_r.csv") && exists("theta_dot_deg.csv"));
        // Listed and no longer written: deleted; names outside the catalogue are ignored; a
        // listed file already gone is fine.
        std::fs::write(
            dir.join("table.json"),
            r#"{"metadata": {"matrices": ["theta_deg", "t_r", "x", "../notes", "w_cg_t_r"]}}"#,
        )
        .unwrap();
        remove_stale_matrices(dir, &["theta_deg"]).unwrap();
        assert!(exists("theta_deg.csv") && !exists("t_r.csv"));
        assert!(exists("theta_dot_deg.csv") && exists("notes.csv") && exists("x.csv"));
        // A listed file that cannot be deleted (here: a directory) is an error naming it.
        std::fs::create_dir(dir.join("t_r.csv")).unwrap();
        let e = remove_stale_matrices(dir, &[]).unwrap_err();
        assert!(e.to_string().contains("t_r.csv"), "{e}");
    }

    #[test]
    fn quantities_resolve_derived_defaults() {
        let q = quantities(&Params::default());
        let values = quantity_values(&Params::default(), false);
        assert_eq!(values, q.iter().map(|(_, v)| v.clone()).collect::<Vec<_>>());
        let get = |n: &str| {
            q.iter()
                .find(|(k, _)| k == n)
                .map(|(_, v)| v.clone())
                .unwrap()
        };
        assert_eq!(get("d_r"), Json::from(0.5 * (4.0 - 3.7)));
        assert_eq!(get("zeta_f"), Json::from(8.0 - 3.7 - 0.1));
        assert_eq!(get("solver.max_steps"), Json::from(50_000));
        assert_eq!(get("mass_ratio"), Json::from(1600.0 / 1200.0));
        assert_eq!(get("times"), Json::from("paper"));
    }

    /// `table.csv` as it was written before streaming: the whole file in memory (the
    /// reference [`write_table_csv`] must equal).
    fn table_csv_in_memory(columns: &[Column], rows: &[Vec<Json>]) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut w = csv::Writer::from_writer(&mut bytes);
        w.write_record(columns.iter().map(|c| c.name.as_str()))
            .expect("write to memory");
        for row in rows {
            w.write_record(row.iter().map(cell))
                .expect("write to memory");
        }
        w.flush().expect("write to memory");
        drop(w);
        bytes
    }

    /// `table.json` as it was written before streaming: one `serde_json::Value` document,
    /// pretty-printed whole (the reference [`write_table_json`] must equal).
    fn table_json_in_memory(
        metadata: Json,
        plan: &Plan,
        columns: &[Column],
        rows: &[Vec<Json>],
    ) -> Vec<u8> {
        let json_rows: Vec<Json> = rows
            .iter()
            .map(|row| {
                Json::Object(
                    columns
                        .iter()
                        .zip(row)
                        .map(|(c, v)| (c.name.clone(), v.clone()))
                        .collect(),
                )
            })
            .collect();
        let doc = json!({
            "format": "tipoff-sweep-table/1",
            "metadata": metadata,
            "columns": columns.iter().map(|c| column_metadata(plan, c)).collect::<Vec<_>>(),
            "rows": json_rows,
        });
        let mut bytes = serde_json::to_vec_pretty(&doc).unwrap();
        bytes.push(b'\n');
        bytes
    }

    /// A record of point `i` with `status`, `error` and, if `ok`-like, every output of the
    /// plan's columns (one missing, one a flag).
    fn kept(plan: &Plan, i: usize, status: Status, error: Option<&str>) -> Kept {
        let outputs: Map<String, Json> = plan
            .columns
            .iter()
            .skip(1)
            .enumerate()
            .map(|(j, o)| {
                let v = if o.flag {
                    Json::Bool(j % 2 == 0)
                } else {
                    Json::from(0.1 + 0.2 * (i * 7 + j) as f64 - 1e-9)
                };
                (o.name.to_string(), v)
            })
            .collect();
        let rec = PointRecord {
            study: plan.name.clone(),
            plan: plan.resume_sha256.clone(),
            key: format!("k{i}"),
            index: i,
            axes: Map::new(),
            status,
            error: error.map(String::from),
            wall_ms: 1.0,
            outputs: (status != Status::Invalid).then_some(outputs),
            params: serde_json::value::RawValue::from_string("{}".into()).unwrap(),
            derived: Map::new(),
        };
        let at = record::LineAt {
            file: std::sync::Arc::from(Path::new("points.jsonl")),
            offset: 0,
            len: 0,
        };
        Kept::of(rec, plan, at)
    }

    /// The streamed `table.csv` and `table.json` equal, byte for byte, the in-memory ones
    /// they replace: rows of every status, a missing record, errors with quotes, a newline
    /// and non-ASCII text, nested metadata with empty objects and arrays; and for a study of
    /// one point.
    #[test]
    fn streamed_tables_equal_the_in_memory_ones() {
        let two_axes = r#"
            [[axis]]
            param = "mass_ratio"
            from = 0.5
            to = 2.0
            steps = 2
            scale = "log"

            [[axis]]
            param = "l_g"
            from = 7.5
            to = 8.0
            steps = 1

            [outputs]
            columns = ["theta_deg", "t_r", "contact_pulled", "min_lambda_1", "steps"]
        "#;
        let one_point = "[base]\nl_g = 7.0\n";
        for text in [two_axes, one_point] {
            let plan = Plan::from_str(text, Path::new("s.toml")).unwrap();
            let keys: Vec<String> = (0..plan.len()).map(|i| format!("k{i}")).collect();
            let errors = [
                (Status::Ok, None),
                (
                    Status::OutOfRegime,
                    Some("|theta| = 0.3 \"rad\" > 0.26\nline two, \u{3b8}"),
                ),
                (Status::Failed, Some("step budget, \\ backslash")),
                (Status::Invalid, Some("l_g: must exceed l_v")),
                (Status::Ok, None),
            ];
            let records: HashMap<String, Kept> = (0..plan.len())
                .filter(|i| i % 6 != 5)
                .map(|i| {
                    let (status, error) = errors[i % 6];
                    (keys[i].clone(), kept(&plan, i, status, error))
                })
                .collect();
            let quantities = Quantities::of(&plan);
            let columns = columns(&plan, &quantities);
            let rows = Rows {
                plan: &plan,
                keys: &keys,
                records: &records,
                columns: &columns,
                quantities: &quantities,
            };
            let all: Vec<Vec<Json>> = (0..rows.len()).map(|i| rows.row(i)).collect();
            let metadata = json!({
                "study": "s",
                "nested": {"a": [1, {"b": null, "c": []}], "d": {}},
                "totals": rows.totals(),
                "fixed": quantities.fixed(),
            });

            let mut csv = Vec::new();
            write_table_csv(&mut csv, &rows).unwrap();
            let expected = table_csv_in_memory(&columns, &all);
            assert_eq!(
                String::from_utf8(csv).unwrap(),
                String::from_utf8(expected).unwrap()
            );

            let head = table_json_head(metadata.clone(), &plan, &columns).unwrap();
            let mut streamed = Vec::new();
            write_table_json(&mut streamed, &head, &rows).unwrap();
            let expected = table_json_in_memory(metadata, &plan, &columns, &all);
            assert_eq!(
                String::from_utf8(streamed).unwrap(),
                String::from_utf8(expected).unwrap()
            );
        }
    }

    /// The compact quantities give every point's values as [`quantity_values`] does.
    #[test]
    fn compact_quantities_give_every_value() {
        let text = "[[axis]]\nparam = \"mass_ratio\"\nfrom = 0.5\nto = 2.0\nsteps = 3\n";
        let plan = Plan::from_str(text, Path::new("s.toml")).unwrap();
        let q = Quantities::of(&plan);
        assert!(
            q.varying.iter().all(|v| v.len() < 10),
            "only the varying ones"
        );
        for p in &plan.points {
            let all = quantity_values(&p.params, false);
            for (i, v) in all.iter().enumerate() {
                assert_eq!(q.value(p.index, i), v, "point {}, quantity {i}", p.index);
            }
        }
    }
}
