//! `sweep launch`: one launch from a parameter file, with its full time history.
//!
//! A parameter file is a `[base]` table on its own: `Params` fields and the `model`/`rigid`
//! presets at the top level. The history goes to a CSV file (one row per sample, one column
//! per [`COLUMNS`] entry: the `tipoff::Sample` fields with the unit in the column name,
//! angles in deg as in the tables, `NaN` where undefined) and a JSON file beside it
//! (parameters, summary, the column list with units, and the history as one array per
//! column). Grid times are written as the grid values `i * dt` ([`grid_time`]); `t_F` and
//! `t_R` exactly. The contact events of resting shoes (lift-offs, impacts) go to `events.csv`
//! beside the history ([`EVENT_COLUMNS`]; a header alone when there are none) and into the
//! JSON's `events`.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::{json, Map, Value as Json};
use tipoff::{Params, Phase, Sample, Solution};

use crate::atomic::write_atomic;
use crate::cell::number;
use crate::digest::sha256_hex;
use crate::error::{RunError, StudyError};
use crate::motor::{self, Motor};
use crate::overrides;
use crate::record::{self, solver_id};
use crate::text::num;

/// A parsed parameter file.
#[derive(Clone, Debug)]
pub struct LaunchInput {
    /// The file.
    pub path: PathBuf,
    /// SHA-256 of its bytes.
    pub sha256: String,
    /// The resolved, validated parameters.
    pub params: Params,
    /// The motor file named by `thrust_curve`, if any (module [`crate::motor`]).
    pub motor: Option<Motor>,
}

/// Read, resolve and validate a parameter file.
pub fn load(path: &Path) -> Result<LaunchInput, StudyError> {
    let text = crate::input::read_text(path, crate::input::MAX_STUDY_BYTES).map_err(|source| {
        StudyError::Read {
            path: path.to_path_buf(),
            source,
        }
    })?;
    parse(&text, path)
}

/// Resolve and validate a parameter file given as text.
pub fn parse(text: &str, path: &Path) -> Result<LaunchInput, StudyError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|source| StudyError::Toml {
        path: path.to_path_buf(),
        what: "parameter file",
        source: Box::new(source),
    })?;
    if let Some(k) = ["study", "base", "axis", "couplings", "outputs"]
        .iter()
        .find(|k| table.contains_key(**k))
    {
        return Err(StudyError::key(
            path,
            *k,
            "a study table: this is a study file (for `sweep run` or `sweep check`); a parameter file holds the parameters at its top level",
        ));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let motor = motor::resolve_table(&mut table, dir, "")
        .map_err(|(key, reason)| StudyError::key(path, key, reason))?;
    let params = validated(Params::default(), &table, motor.as_ref())
        .map_err(|(key, reason)| StudyError::key(path, key, reason))?;
    Ok(LaunchInput {
        path: path.to_path_buf(),
        sha256: sha256_hex(text.as_bytes()),
        params,
        motor,
    })
}

/// Apply an override table to `base` as a parameter file's top level is applied to Table 1:
/// a `thrust_curve` naming a motor file (relative to `dir`) is read, then the presets, every
/// key and the model's rules, with a parameter file's messages. A `thrust_curve` given inline
/// (`{ points = [[t, P], ...] }`) is taken as it is. `Err((key, reason))` names the key.
pub fn resolve(
    base: Params,
    table: &toml::Table,
    dir: &Path,
) -> Result<(Params, Option<Motor>), (String, String)> {
    let mut table = table.clone();
    let motor = match table.get(motor::KEY) {
        Some(v) if v.is_str() => motor::resolve_table(&mut table, dir, "")?,
        _ => None,
    };
    let params = validated(base, &table, motor.as_ref())?;
    Ok((params, motor))
}

/// `table` applied to `base` and validated (motor files already resolved): the parameters,
/// or the key and the reason.
fn validated(
    base: Params,
    table: &toml::Table,
    motor: Option<&Motor>,
) -> Result<Params, (String, String)> {
    let mut params = base;
    overrides::apply_table(&mut params, table, "", &[]).map_err(|e| (e.key, e.reason))?;
    if let Err(e) = params.validate() {
        if let (Some(m), motor::KEY) = (motor, e.field) {
            return Err((e.field.to_string(), motor::explain(&e, m)));
        }
        if let Some((alt, v)) = crate::alternatives::spelled_in(table, e.field) {
            // Given in a designer's unit (`theta_e_deg = 100`): name that key and value.
            return Err((
                alt.key.to_string(),
                format!("{e} (given as `{}` = {v}: {})", alt.key, alt.relation()),
            ));
        }
        // A field the table gives at its top level is set, whatever its form (an inline
        // thrust curve is a table, whose own keys are not fields).
        let set = table.contains_key(e.field)
            || overrides::fields_set_by(table, &[]).contains(&e.field.to_string());
        return Err((
            e.field.to_string(),
            format!(
                "{e}{}",
                if set {
                    String::new()
                } else {
                    format!(
                        " ({})",
                        crate::parameters::default_note(e.field, "this file")
                    )
                }
            ),
        ));
    }
    Ok(params)
}

/// Every parameter of `p` as JSON, the optional ones at their defaults included: what
/// [`resolve`] reads back (an inline `thrust_curve`) to the same parameters.
pub fn params_json(p: &Params) -> Json {
    overrides::full_json(p)
}

/// Where the CSV and JSON go for `--out FILE` (extension replaced by `csv` / `json`), or by
/// default `results/<file stem>/history.{csv,json}`.
pub fn out_paths(input: &Path, out: Option<&Path>) -> (PathBuf, PathBuf) {
    match out {
        Some(f) => (f.with_extension("csv"), f.with_extension("json")),
        None => {
            let stem = input
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "launch".into());
            let dir = Path::new("results").join(stem);
            (dir.join("history.csv"), dir.join("history.json"))
        }
    }
}

/// One history column: its name (unit suffix: `_s`, `_m`, `_m_s`, `_deg`, `_deg_s`, `_n`;
/// none for the unitless `phase`), unit, description, and its value in a sample.
pub struct HistoryColumn {
    /// Column name, unit included.
    pub name: &'static str,
    /// Unit (`""` for `phase`).
    pub unit: &'static str,
    /// What the column is.
    pub description: &'static str,
    /// The value in a sample (SI, rad) converted to the column's unit.
    value: fn(&Sample) -> Cell,
}

/// A CSV/JSON cell.
#[derive(Clone, Copy, Serialize)]
#[serde(untagged)]
enum Cell {
    Text(&'static str),
    Number(f64),
    /// A flag: `true`/`false` in both files (as the tables write `contact_pulled`).
    Flag(bool),
}

fn phase_name(p: Phase) -> Cell {
    Cell::Text(match p {
        Phase::TwoShoe => "two_shoe",
        Phase::TipOff => "tip_off",
    })
}

macro_rules! col {
    ($name:literal, $unit:literal, $desc:literal, $f:expr) => {
        HistoryColumn {
            name: $name,
            unit: $unit,
            description: $desc,
            value: $f,
        }
    };
}

/// The history's columns, in order. `t_s` is replaced by the grid value on grid samples
/// ([`grid_time`]).
pub const COLUMNS: [HistoryColumn; 19] = [
    col!("t_s", "s", "time", |s| Cell::Number(s.t)),
    col!(
        "phase",
        "",
        "two_shoe (0 <= t <= t_F) or tip_off (t_F < t <= t_R)",
        |s| phase_name(s.phase)
    ),
    col!(
        "zeta_m",
        "m",
        "rear-shoe position along the guideway",
        |s| { Cell::Number(s.zeta) }
    ),
    col!("zeta_dot_m_s", "m/s", "axial speed", |s| Cell::Number(
        s.zeta_dot
    )),
    col!("theta_r_deg", "deg", "rigid-body pitch theta_r", |s| {
        Cell::Number(s.theta_r.to_degrees())
    }),
    col!("theta_r_dot_deg_s", "deg/s", "rigid-body pitch rate", |s| {
        Cell::Number(s.theta_r_dot.to_degrees())
    }),
    col!(
        "theta_deg",
        "deg",
        "pitch angle, vehicle formulation (Eq. 2.27)",
        |s| Cell::Number(s.theta.to_degrees())
    ),
    col!(
        "theta_dot_deg_s",
        "deg/s",
        "pitch rate, vehicle formulation as printed (Eq. 2.28)",
        |s| Cell::Number(s.theta_dot.to_degrees())
    ),
    col!(
        "theta_dot_plain_deg_s",
        "deg/s",
        "pitch rate, plain time derivative of Eq. 2.27",
        |s| Cell::Number(s.theta_dot_plain.to_degrees())
    ),
    col!(
        "theta_guideway_deg",
        "deg",
        "pitch angle, guideway formulation (chord between the shoes); NaN in tip-off",
        |s| Cell::Number(s.theta_guideway.to_degrees())
    ),
    col!(
        "theta_guideway_dot_deg_s",
        "deg/s",
        "rate of theta_guideway; NaN in tip-off",
        |s| Cell::Number(s.theta_guideway_dot.to_degrees())
    ),
    col!(
        "w_cg_m",
        "m",
        "transverse displacement of the CG (Eq. 2.25)",
        |s| Cell::Number(s.w_cg)
    ),
    col!(
        "w_cg_dot_m_s",
        "m/s",
        "transverse velocity of the CG (Eq. 2.26)",
        |s| Cell::Number(s.w_cg_dot)
    ),
    col!(
        "lambda_1_n",
        "N",
        "rear-shoe normal force (positive pushes the vehicle off the guideway)",
        |s| Cell::Number(s.lambda_1)
    ),
    col!(
        "lambda_2_n",
        "N",
        "front-shoe normal force; 0 in tip-off",
        |s| Cell::Number(s.lambda_2)
    ),
    col!(
        "g_1_m",
        "m",
        "rear-shoe constraint function G_1 (Eq. 2.15f): the residual while the shoe bears, the gap (>= 0) while a resting shoe is off",
        |s| Cell::Number(s.g_1)
    ),
    col!(
        "g_2_m",
        "m",
        "front-shoe constraint function G_2 (Eq. 2.15g), as G_1; 0 in tip-off",
        |s| Cell::Number(s.g_2)
    ),
    col!(
        "rear_on",
        "",
        "the rear shoe bears on the guideway (false while a resting shoe is off)",
        |s| Cell::Flag(s.on.rear)
    ),
    col!(
        "front_on",
        "",
        "the front shoe bears on the guideway (false in tip-off and while a resting shoe is off)",
        |s| Cell::Flag(s.on.front)
    ),
];

/// The columns of `events.csv` (and of `events` in the history's JSON), with their units: one
/// row per contact event of a resting shoe ([`tipoff::ContactEvent`]), in time order.
pub const EVENT_COLUMNS: [(&str, &str, &str); 7] = [
    ("t_s", "s", "time of the event"),
    ("shoe", "", "rear or front"),
    (
        "kind",
        "",
        "lift_off (the force reached zero), impact (the gap closed, the shoe bounces) or closure (the gap closed, the shoe stays on)",
    ),
    (
        "velocity_before_m_s",
        "m/s",
        "the shoe's normal velocity relative to the guideway G' just before (negative: closing; 0 at a lift-off)",
    ),
    ("velocity_after_m_s", "m/s", "the same just after"),
    ("impulse_n_s", "N s", "impulse the guideway gave the shoe (0 at a lift-off)"),
    ("energy_lost_j", "J", "kinetic energy of the transverse motion lost (0 at a lift-off)"),
];

/// `events.csv` beside the history's CSV.
pub fn events_path(csv_path: &Path) -> PathBuf {
    csv_path.with_file_name("events.csv")
}

/// A shoe as the events write it.
fn shoe_name(s: tipoff::Shoe) -> &'static str {
    match s {
        tipoff::Shoe::Rear => "rear",
        tipoff::Shoe::Front => "front",
    }
}

/// An event kind as the events write it.
fn kind_name(k: tipoff::EventKind) -> &'static str {
    match k {
        tipoff::EventKind::LiftOff => "lift_off",
        tipoff::EventKind::Impact => "impact",
        tipoff::EventKind::Closure => "closure",
    }
}

/// The cells of one event, in [`EVENT_COLUMNS`] order.
fn event_cells(e: &tipoff::ContactEvent) -> [Cell; 7] {
    [
        Cell::Number(e.t),
        Cell::Text(shoe_name(e.shoe)),
        Cell::Text(kind_name(e.kind)),
        Cell::Number(e.velocity_before),
        Cell::Number(e.velocity_after),
        Cell::Number(e.impulse),
        Cell::Number(e.energy_lost),
    ]
}

/// A cell as JSON (NaN as null).
fn cell_json(c: Cell) -> Json {
    match c {
        Cell::Text(s) => Json::from(s),
        Cell::Number(x) => number(x),
        Cell::Flag(b) => Json::Bool(b),
    }
}

/// The grid time `i * dt` as the decimal it is: the decimal digits of `dt` (its shortest
/// representation) times `i`, parsed to the nearest `f64`, so that it prints as that decimal
/// (`3 * 1e-4` gives 0.0003, not `0.00030000000000000003`).
pub fn grid_time(i: u64, dt: f64) -> f64 {
    let plain = i as f64 * dt;
    let s = format!("{dt}"); // Display: plain decimal, never an exponent
    let (int, frac) = s.split_once('.').unwrap_or((s.as_str(), ""));
    let Ok(m) = format!("{int}{frac}").parse::<u128>() else {
        return plain;
    };
    let Some(n) = m.checked_mul(u128::from(i)) else {
        return plain;
    };
    let k = frac.len();
    let digits = format!("{n:0>width$}", width = k + 1);
    let (a, b) = digits.split_at(digits.len() - k);
    format!("{a}.{b}").parse().unwrap_or(plain)
}

/// A sample's time as written: the grid value for a grid sample (`t == i * dt` as the solver
/// computes it), `t` itself otherwise (`t_F`, `t_R`).
fn written_time(t: f64, dt: f64, t_f: f64, t_r: f64) -> f64 {
    if t == t_f || t == t_r {
        return t;
    }
    let i = (t / dt).round();
    if i >= 0.0 && i < u64::MAX as f64 && i * dt == t {
        grid_time(i as u64, dt)
    } else {
        t
    }
}

/// The history's rows, as written: one cell per [`COLUMNS`] entry.
fn rows(input: &LaunchInput, sol: &Solution) -> Vec<Vec<Cell>> {
    let (dt, t_f, t_r) = (input.params.output_dt, sol.summary.t_f, sol.summary.t_r);
    sol.history
        .iter()
        .map(|s| {
            let mut row: Vec<Cell> = COLUMNS.iter().map(|c| (c.value)(s)).collect();
            row[0] = Cell::Number(written_time(s.t, dt, t_f, t_r));
            row
        })
        .collect()
}

/// Write the history as CSV and JSON, the contact events as `events.csv` beside them, and the
/// take-off state as `takeoff.json`.
pub fn write(
    input: &LaunchInput,
    sol: &Solution,
    csv_path: &Path,
    json_path: &Path,
) -> Result<(), RunError> {
    for p in [csv_path, json_path] {
        if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d).map_err(RunError::io("create", d))?;
        }
    }
    let rows = rows(input, sol);
    let header = COLUMNS.iter().map(|c| c.name);
    write_atomic(csv_path, &csv_bytes(header, &rows, csv_path, csv_path)?)?;

    // The contact events (a header alone for captive shoes, or resting ones that never lift),
    // always written so that an earlier launch's events never stay beside this history.
    let events = &sol.summary.contact.events;
    let events_csv = events_path(csv_path);
    let header = EVENT_COLUMNS.iter().map(|c| c.0);
    let cells = events.iter().map(event_cells);
    write_atomic(
        &events_csv,
        &csv_bytes(header, cells, csv_path, &events_csv)?,
    )?;
    let mut bytes = serde_json::to_vec(&history_json(input, sol, &rows)).map_err(|source| {
        RunError::Serialise {
            what: "the launch",
            source,
        }
    })?;
    bytes.push(b'\n');
    write_atomic(json_path, &bytes)?;
    let doc = crate::takeoff::document(&input.params, &sol.summary);
    let mut bytes = serde_json::to_vec_pretty(&doc).map_err(|source| RunError::Serialise {
        what: "the take-off state",
        source,
    })?;
    bytes.push(b'\n');
    write_atomic(&takeoff_path(json_path), &bytes)
}

/// The CSV bytes of `header` and `rows`; a formatting error names `csv_path` (the history's
/// CSV), a write error `path`.
fn csv_bytes<R: Serialize>(
    header: impl IntoIterator<Item = &'static str>,
    rows: impl IntoIterator<Item = R>,
    csv_path: &Path,
    path: &Path,
) -> Result<Vec<u8>, RunError> {
    let fmt_err = |e: csv::Error| RunError::Io {
        action: "format",
        path: csv_path.to_path_buf(),
        source: std::io::Error::other(e),
    };
    let mut bytes = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut bytes);
        w.write_record(header).map_err(fmt_err)?;
        for row in rows {
            w.serialize(row).map_err(fmt_err)?;
        }
        w.flush().map_err(RunError::io("write", path))?;
    }
    Ok(bytes)
}

/// The history's JSON: metadata (with the column lists and units), parameters, derived
/// quantities, summary, motor, the history as one array per column (NaN as null) and the
/// contact events.
fn history_json(input: &LaunchInput, sol: &Solution, rows: &[Vec<Cell>]) -> Json {
    let events_json: Vec<Json> = sol
        .summary
        .contact
        .events
        .iter()
        .map(|e| {
            let obj: Map<String, Json> = EVENT_COLUMNS
                .iter()
                .zip(event_cells(e))
                .map(|(c, v)| (c.0.to_string(), cell_json(v)))
                .collect();
            Json::Object(obj)
        })
        .collect();
    let event_columns: Vec<Json> = EVENT_COLUMNS
        .iter()
        .map(|(name, unit, description)| {
            let unit = (!unit.is_empty()).then_some(*unit);
            json!({"name": name, "unit": unit, "description": description})
        })
        .collect();
    let mut columns: Map<String, Json> = Map::new();
    for (j, c) in COLUMNS.iter().enumerate() {
        let a = rows.iter().map(|r| cell_json(r[j])).collect();
        columns.insert(c.name.to_string(), Json::Array(a));
    }
    let column_list: Vec<Json> = COLUMNS
        .iter()
        .map(|c| {
            // `null` for `phase` and the flags, the columns that are not numbers (as in
            // table.json).
            let unit = (!c.unit.is_empty()).then_some(c.unit);
            json!({"name": c.name, "unit": unit, "description": c.description})
        })
        .collect();
    json!({
        "format": "tipoff-launch/3",
        "metadata": {
            "params_file": input.path.file_name().map(|s| s.to_string_lossy().into_owned()),
            "params_sha256": input.sha256,
            "solver": solver_id(),
            "sweep_version": env!("CARGO_PKG_VERSION"),
            "samples": sol.history.len(),
            "units": "history: the unit of each column is in its name and in `columns`; angles in deg, NaN is null (theta_guideway in tip-off), rear_on/front_on true/false; events: one object per contact event of a resting shoe, units in `event_columns` (also events.csv); params, derived and summary: SI, rad",
            "columns": column_list,
            "event_columns": event_columns,
        },
        "params": overrides::inline_json(&input.params),
        "derived": record::derived(&input.params),
        "summary": sol.summary,
        "motor": input.motor.as_ref().map(|m| motor_json(m, &input.params, sol.summary.t_r)),
        "history": columns,
        "events": events_json,
    })
}

/// `takeoff.json` beside the history's JSON (module [`crate::takeoff`]).
pub fn takeoff_path(json_path: &Path) -> PathBuf {
    json_path.with_file_name("takeoff.json")
}

/// The motor file of a launch as `history.json` records it: file, hash, RASP header, total
/// impulse, burnout on the rail, propellant burnt on the rail.
fn motor_json(m: &Motor, p: &Params, t_r: f64) -> Json {
    let burnt = motor::propellant_burnt(m, t_r);
    json!({
        "file": m.given,
        "sha256": m.sha256,
        "header": m.header,
        "points": m.curve.points.len(),
        "total_impulse_n_s": m.curve.impulse(),
        "thrust_scale": p.thrust_scale,
        "burnout_on_rail_s": tipoff::Kinematics::new(p).burnout(),
        "propellant_burnt_on_rail_kg": burnt.map(|b| b.0),
        "propellant_kg": burnt.map(|b| b.1),
    })
}

/// The text `sweep launch` prints: [`summary_text`], the wind's lines with aerodynamics
/// ([`wind_text`]), then the motor's lines if the launch names a motor file
/// ([`motor::launch_text`]).
pub fn launch_text(input: &LaunchInput, sol: &Solution) -> String {
    let mut out = summary_text(sol);
    out.push_str(&wind_text(&input.params, &sol.summary));
    if let Some(m) = &input.motor {
        let burnout = tipoff::Kinematics::new(&input.params).burnout();
        out.push_str(&motor::launch_text(
            m,
            &input.params,
            sol.summary.t_r,
            burnout,
        ));
    }
    out
}

/// The wind at the rail and what it did (empty without aerodynamics): the wind and its
/// components, the angle of attack at take-off (total and per plane), the normal force, the
/// yaw at take-off and the lateral shoe loads.
pub fn wind_text(p: &Params, s: &tipoff::Summary) -> String {
    let Some(w) = &s.wind else {
        return String::new();
    };
    let c = p.wind();
    let mut out = String::new();
    let mut line = |k: &str, v: String| out.push_str(&format!("{k:<44} {v}\n"));
    line(
        "wind",
        format!(
            "{} m/s from {} deg (along the rail {:.3}, across it {:.3}, crosswind {:.3} m/s)",
            num(p.wind_speed),
            num(p.wind_from.to_degrees()),
            c.along,
            c.pitch,
            c.yaw
        ),
    );
    line(
        "angle of attack at t_R: total, pitch, yaw",
        format!(
            "{:.3} deg, {:.3} deg, {:.3} deg (airspeed {:.3} m/s)",
            w.aoa().to_degrees(),
            w.aoa_pitch().to_degrees(),
            w.aoa_yaw().to_degrees(),
            w.airspeed
        ),
    );
    line(
        "normal force at t_R: pitch, yaw plane",
        format!("{:.2} N, {:.2} N", w.normal_force_pitch, w.normal_force_yaw),
    );
    line(
        "yaw angle, rate at t_R (Eqs. 2.27-2.28)",
        format!(
            "{:.4} deg, {:.3} deg/s",
            w.psi.to_degrees(),
            w.psi_dot.to_degrees()
        ),
    );
    line(
        "lateral shoe loads: rear, front (min..max)",
        format!(
            "{:.1}..{:.1} N, {:.1}..{:.1} N",
            w.min_lateral_1.value,
            w.max_lateral_1.value,
            w.min_lateral_2.value,
            w.max_lateral_2.value
        ),
    );
    out
}

/// A short text summary of a launch, as `sweep launch` prints it.
pub fn summary_text(sol: &Solution) -> String {
    let s = &sol.summary;
    let (f, r) = (&s.at_t_f, &s.at_t_r);
    let st = s.stats();
    let mut out = String::new();
    let mut line = |k: &str, v: String| out.push_str(&format!("{k:<44} {v}\n"));
    line("t_F, t_R", format!("{:.6} s, {:.6} s", s.t_f, s.t_r));
    line(
        "pitch angle at t_R (Eq. 2.27)",
        format!("{:.4} deg", s.theta_deg()),
    );
    line(
        "pitch rate at t_R (Eq. 2.28)",
        format!("{:.3} deg/s", s.theta_dot_deg()),
    );
    line(
        "pitch rate at t_R (plain derivative)",
        format!("{:.3} deg/s", r.theta_dot_plain.to_degrees()),
    );
    line(
        "guideway-formulation angle, rate at t_F",
        format!(
            "{:.4} deg, {:.3} deg/s",
            f.theta_guideway.to_degrees(),
            f.theta_guideway_dot.to_degrees()
        ),
    );
    line("speed at t_R", format!("{:.4} m/s", r.zeta_dot));
    line(
        "CG displacement, velocity at t_R",
        format!("{:.6} m, {:.5} m/s", r.w_cg, r.w_cg_dot),
    );
    line(
        "min shoe forces lambda_1, lambda_2",
        format!(
            "{:.1} N, {:.1} N{}",
            s.min_lambda_1.value,
            s.min_lambda_2.value,
            if s.contact_pulled() {
                " (negative: the rigid contact pulled)"
            } else {
                ""
            }
        ),
    );
    line(
        "max |theta|",
        format!(
            "{:.4} deg at t = {:.4} s",
            s.max_abs_theta.value.to_degrees(),
            s.max_abs_theta.t
        ),
    );
    line("max constraint drift", format!("{:.3e} m", s.max_drift));
    let c = &s.contact;
    if !c.is_quiet() {
        line(
            "resting shoes: lift-offs, impacts",
            format!(
                "{}, {} (first lift-off at t = {})",
                c.lift_offs,
                c.impacts,
                c.t_first_lift_off
                    .map_or("-".to_string(), |t| format!("{t:.4} s"))
            ),
        );
        line(
            "time off the guideway: rear, front shoe",
            format!("{:.4} s, {:.4} s", c.time_off[0], c.time_off[1]),
        );
        line(
            "max gap, max impact impulse",
            format!(
                "{}, {:.3} N s",
                c.max_gap.map_or("-".to_string(), |g| format!(
                    "{:.3e} m at t = {:.4} s",
                    g.value, g.t
                )),
                c.max_impact_impulse
            ),
        );
    }
    line(
        "integrator",
        format!(
            "{} steps, {} rejected, {} LU set-ups",
            st.steps, st.error_test_failures, st.linear_setups
        ),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_files_resolve_and_name_bad_keys() {
        let p = Path::new("case.toml");
        let i = parse("model = \"rigid_rigid\"\nrigid = \"pseudo\"\n", p).unwrap();
        assert_eq!(i.params, Params::case1());
        let i = parse("", p).unwrap();
        assert_eq!(i.params, Params::case3());
        match parse("l_gg = 3", p).unwrap_err() {
            StudyError::Key { key, .. } => assert_eq!(key, "l_gg"),
            e => panic!("{e:?}"),
        }
        match parse("l_g = 3.5", p).unwrap_err() {
            StudyError::Key { key, reason, .. } => {
                assert_eq!(key, "zeta_r");
                assert!(reason.contains("l_g = 3.5"), "{reason}");
            }
            e => panic!("{e:?}"),
        }
        match parse("[base]\nl_g = 3", p).unwrap_err() {
            StudyError::Key { key, .. } => assert_eq!(key, "base"),
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn a_rule_broken_through_a_designers_key_names_that_key() {
        let t: toml::Table = toml::from_str("theta_e_deg = 100.0").unwrap();
        let (key, reason) = resolve(Params::default(), &t, Path::new(".")).unwrap_err();
        assert_eq!(key, "theta_e_deg");
        assert!(
            reason.ends_with("(given as `theta_e_deg` = 100.0: theta_e = theta_e_deg in radians)"),
            "{reason}"
        );
        let t: toml::Table = toml::from_str("regime.max_slope_deg = -3.0").unwrap();
        assert_eq!(
            resolve(Params::default(), &t, Path::new("."))
                .unwrap_err()
                .0,
            "regime.max_slope_deg"
        );
    }

    #[test]
    fn an_inline_curve_that_breaks_a_rule_is_named_as_set() {
        // The Python binding's form of a curve, `{points = [...]}`: one point is too few
        // (Params::validate), and the message must not call the curve a default.
        let t: toml::Table = toml::from_str("thrust_curve = { points = [[0.0, 1e5]] }").unwrap();
        let (key, reason) = resolve(Params::default(), &t, Path::new(".")).unwrap_err();
        assert_eq!(key, "thrust_curve");
        assert!(reason.contains("at least 2 points (it has 1)"), "{reason}");
        assert!(!reason.contains("not set"), "{reason}");
    }

    #[test]
    fn grid_times_are_the_grid_decimals() {
        assert_eq!(3.0 * 1e-4, 0.00030000000000000003);
        assert_eq!(grid_time(3, 1e-4), 0.0003);
        assert_eq!(grid_time(0, 1e-4), 0.0);
        assert_eq!(grid_time(6876, 1e-4), 0.6876);
        assert_eq!(grid_time(12345, 1e-4), 1.2345);
        assert_eq!(grid_time(7, 2.5e-5), 0.000175);
        assert_eq!(grid_time(3, 0.1), 0.3);
        assert_eq!(grid_time(3, 2.0), 6.0);
        for i in 0..20_000u64 {
            let t = grid_time(i, 1e-4);
            let s = format!("{}.{:04}", i / 10_000, i % 10_000);
            assert_eq!(t, s.parse::<f64>().unwrap(), "{i}");
        }
        // Off-grid times (t_F, t_R) are kept as they are.
        assert_eq!(
            written_time(0.5136335449198414, 1e-4, 0.0, 1.0),
            0.5136335449198414
        );
        assert_eq!(written_time(0.2, 1e-4, 0.2, 1.0), 0.2);
        assert_eq!(written_time(3.0 * 1e-4, 1e-4, 0.0, 1.0), 0.0003);
    }

    #[test]
    fn output_paths() {
        let (c, j) = out_paths(Path::new("studies/case3.toml"), None);
        assert_eq!(c, Path::new("results/case3/history.csv"));
        assert_eq!(j, Path::new("results/case3/history.json"));
        let (c, j) = out_paths(Path::new("x.toml"), Some(Path::new("/tmp/a/c3.csv")));
        assert_eq!(
            (c.as_path(), j.as_path()),
            (Path::new("/tmp/a/c3.csv"), Path::new("/tmp/a/c3.json"))
        );
    }
}
