//! Point records (`points.jsonl`), their counts ([`Totals`]), resume keys and the identity of
//! what computes them ([`SolverId`]).
//!
//! A record is one JSON object on one line, written and flushed as its launch finishes. The key
//! of a point is the SHA-256 of the solver's identity and the point's resolved parameters (their
//! canonical JSON), so a rerun can skip the points already computed by the same solver (or the
//! same evaluator, [`crate::evaluate`], whose identity takes the solver's place). The
//! solver's identity is its crate version and a fingerprint: the hash of the complete outcomes
//! of three cheap reference launches (one truly rigid, one elastic with two modes per beam, one
//! outside the validity regime), which changes whenever the solver's numbers or its regime
//! verdicts change, version bump or not; two more launches give the contact model's and the
//! wind model's identities ([`solver_id`]).
//!
//! Reading tolerates a last line without its newline (a run killed while writing it): that
//! line is dropped and the file is cut back to the last complete line before appending.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use serde_json::{Map, Value as Json};
use tipoff::{Model, Params, Rigid};

use crate::cell::number;
use crate::digest::sha256_hex;
use crate::error::RunError;
use crate::outputs::Output;
use crate::study::Plan;

/// Version of the solver crate. `tipoff` and `sweep` share the workspace version
/// (`version.workspace = true` in both manifests; a test checks it), so this is the solver's.
pub const SOLVER_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Identity of what computes the records: the solver build ([`solver_id`]) or another
/// evaluator ([`crate::evaluate::Evaluate`], [`SolverId::new`]). It enters every resume key
/// ([`point_key`]), so records of another evaluator, or of another build of it, are never
/// resumed; `run.json`, `table.json` and the statistics files name it as their `solver`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SolverId {
    /// Name: `tipoff` for the solver.
    pub name: String,
    /// Version.
    pub version: String,
    /// For the solver, the first 16 hex digits of the hash of three reference launches'
    /// outcomes; for another evaluator, whatever tells its builds apart.
    pub fingerprint: String,
    /// The same of a reference launch with resting shoes that lift off: part of the resume
    /// key of points with resting shoes only ([`point_key_of`]), so that the identity and the
    /// keys of captive launches do not depend on the contact model. Empty for another
    /// evaluator.
    #[serde(skip)]
    pub contact: String,
    /// The same of a reference launch in a crosswind (the aerodynamic force in both planes):
    /// part of the resume key of points with aerodynamics only ([`point_key_of`]). Empty for
    /// another evaluator.
    #[serde(skip)]
    pub wind: String,
}

impl SolverId {
    /// The identity of an evaluator other than the solver. Panics if `name` is `tipoff`, the
    /// solver's name: records of another evaluator must never pass for the solver's.
    pub fn new(
        name: impl Into<String>,
        version: impl Into<String>,
        fingerprint: impl Into<String>,
    ) -> SolverId {
        let name = name.into();
        assert_ne!(name, SOLVER_NAME, "`{SOLVER_NAME}` names the solver only");
        SolverId {
            name,
            version: version.into(),
            fingerprint: fingerprint.into(),
            contact: String::new(),
            wind: String::new(),
        }
    }

    /// `tipoff 0.1.0 (fingerprint 0123456789abcdef)`.
    pub fn text(&self) -> String {
        format!(
            "{} {} (fingerprint {})",
            self.name, self.version, self.fingerprint
        )
    }
}

/// The solver's name in its identity.
const SOLVER_NAME: &str = "tipoff";

/// The solver's identity, computed once per process: five launches of ~15 M instructions in
/// all (callgrind), a fraction of one Table 1 launch. Each is there for one concern, and each
/// is small ([`reference`]: a short tip-off on a coarse output grid), since every `sweep run`
/// pays for them before its first point.
pub fn solver_id() -> &'static SolverId {
    static ID: OnceLock<SolverId> = OnceLock::new();
    ID.get_or_init(|| {
        // Truly rigid R.R. with the full pivot term (0.8 M instructions): the rigid equations
        // of both phases.
        let rigid = reference().with_model(Model::YaoZhang, Rigid::True);
        // E.E. with two modes per beam (4.3 M): the modal equations, their coupling through
        // the shoes, the printed pivot term and the release of the front shoe.
        let elastic = reference();
        // Outside the regime (0.07 M): a guideway soft enough to sag past the slope limit
        // statically, no integration, so that a change in how launches are judged (the
        // regime's checks or messages) also changes the identity, and records judged by
        // another build are recomputed, not resumed.
        let soft = Params {
            e_g_i_g: 1e5,
            ..reference()
        };
        // The outcomes' text without the contact fields of these captive launches (always
        // quiet, [`captive_text`]): the fingerprint of captive launches does not depend on
        // the contact model, which the contact identity below covers.
        let mut text = String::new();
        for p in [rigid, elastic, soft] {
            text.push_str(&windless_text(&captive_text(&format!(
                "{:?}\n",
                tipoff::takeoff(&p)
            ))));
        }
        // Resting shoes on a heavy, stiff guideway (5.1 M): the rear shoe lifts off in
        // tip-off, hits the guideway again and bounces twice (restitution 0.1) before it
        // closes, so the events, gaps and impacts enter this identity.
        let resting = Params {
            shoes: tipoff::Shoes::RESTING,
            restitution: 0.1,
            rho_g_a_g: 2000.0,
            e_g_i_g: 1.2e8,
            ..reference()
        };
        let contact = windless_text(&format!("{:?}\n", tipoff::takeoff(&resting)));
        // A stable vehicle in a crosswind with a head component (4.3 M): the aerodynamic
        // force in both planes, from rest in the static start; one mode per beam, the modal
        // coupling being the fingerprint's.
        let windy = Params {
            n_v: 1,
            n_g: 1,
            aero: Some(tipoff::Aero {
                ref_area: 0.3,
                c_n_alpha: 8.0,
                cp_from_nose: 3.0,
            }),
            wind_speed: 4.0,
            wind_from: 5.5,
            ..reference()
        };
        let wind = format!("{:?}\n", tipoff::takeoff(&windy));
        SolverId {
            name: SOLVER_NAME.to_string(),
            version: SOLVER_VERSION.to_string(),
            fingerprint: sha256_hex(text.as_bytes())[..16].to_string(),
            contact: sha256_hex(contact.as_bytes())[..16].to_string(),
            wind: sha256_hex(wind.as_bytes())[..16].to_string(),
        }
    })
}

/// The launch the identity's launches vary: Table 1's vehicle and guideway made cheap to
/// integrate, every part of a launch still on its path. What costs in a launch is its steps
/// (set by the highest mode and by the length of the flight, the tip-off phase most) and its
/// output grid; against Table 1 with two modes per beam on the 1e-4 s grid (26.3 M
/// instructions, 6 876 grid samples, 107 + 257 steps) this launch is 4.3 M (13 samples,
/// 36 + 69 steps):
/// - `output_dt` 1e-2 s: the summary's extrema over 13 grid samples instead of the 1 238 of
///   the 1e-4 s grid (Table 1 with two modes per beam: 26.3 M on the 1e-4 s grid, 15.7 M on
///   this one; the integration does not depend on the grid);
/// - the rear shoe at the vehicle's rear end (`d_R` = 0), the shoes 2.5 m apart with the
///   centre of gravity 2.0 m ahead of the rear shoe (the beam's midpoint, so the default `J`
///   is the one about it), a start 0.3 m short of the front shoe's release (`zeta_R` =
///   2.6 m on the 8 m guideway): short phases, with a tip-off (the centre of gravity well
///   ahead of the pivot, as in Table 1);
/// - ten times the thrust (`P_max` = 7e5 N, built up in `t_b` = 0.02 s, so that the
///   plateau is reached before release): a flight of 0.12 s instead of 0.69 s;
/// - a vehicle ten times softer (`E_v I_v` = 1.2e6 N m^2): its second mode at 211 rad/s
///   instead of 668, fewer steps.
fn reference() -> Params {
    Params {
        output_dt: 1e-2,
        d_r: Some(0.0),
        d: 2.5,
        r1_d: 2.0,
        zeta_r: 2.6,
        t_b: 0.02,
        p_max: 7e5,
        e_v_i_v: 1.2e6,
        n_v: 2,
        n_g: 2,
        ..Params::default()
    }
}

/// The debug text of a captive launch's outcome without its contact fields: the quiet contact
/// log and the contacts of each sample (those of the phase, for captive shoes), which the
/// fingerprint leaves to the contact identity ([`SolverId::contact`]).
fn captive_text(outcome: &str) -> String {
    let mut t = outcome.replace(&format!(", contact: {:?}", tipoff::ContactLog::quiet()), "");
    for rear in [true, false] {
        for front in [true, false] {
            let on = tipoff::Contacts { rear, front };
            t = t.replace(&format!(", on: {on:?}"), "");
        }
    }
    t
}

/// The debug text of a launch's outcome without the wind's fields, which a launch without
/// aerodynamics has absent (`wind: None`, a violation's `yaw: false`): the fingerprint of
/// such launches does not depend on the wind model, which the wind identity covers
/// ([`SolverId::wind`]).
fn windless_text(outcome: &str) -> String {
    outcome
        .replace(", wind: None", "")
        .replace(", yaw: false", "")
}

/// The record format, in every resume key: raised when the output catalogue grows, so that
/// records without the new outputs are recomputed (3: the catalogue with the take-off state
/// in ENU and the contact log of resting shoes; 4: the wind's outputs).
pub const RECORDS: &str = "records/4";

/// Resume key of a point: SHA-256 of the solver identity, the sweep version and the record
/// format ([`RECORDS`]: a record made by another sweep build may lack outputs this one
/// tabulates) and the SHA-256 of the point's canonical parameters
/// ([`crate::study::Point::params_sha256`]).
pub fn point_key(id: &SolverId, params_sha256: &str) -> String {
    sha256_hex(
        format!(
            "{} {} {}\nsweep {} {RECORDS}\n{params_sha256}",
            id.name,
            id.version,
            id.fingerprint,
            env!("CARGO_PKG_VERSION")
        )
        .as_bytes(),
    )
}

/// Resume key of a point with parameters `p`: [`point_key`], and for resting shoes also the
/// solver's contact identity ([`SolverId::contact`]), with aerodynamics its wind identity
/// ([`SolverId::wind`]).
pub fn point_key_of(id: &SolverId, p: &Params, params_sha256: &str) -> String {
    let mut extra = String::new();
    if p.shoes.any_resting() {
        extra.push_str(&format!("\ncontact {}", id.contact));
    }
    if p.aero.is_some() {
        extra.push_str(&format!("\nwind {}", id.wind));
    }
    if extra.is_empty() {
        point_key(id, params_sha256)
    } else {
        point_key(id, &format!("{params_sha256}{extra}"))
    }
}

/// Outcome of a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The launch was computed.
    Ok,
    /// The launch failed (integration failure, step budget, panic); `error` says why.
    Failed,
    /// The launch left the model's validity regime (`tipoff::Regime`): `error` says which
    /// check failed and by how much; `outputs` holds the values computed anyway (never
    /// tabulated as results).
    OutOfRegime,
    /// The parameters break a rule of the model (`on_invalid = "record"`); nothing ran.
    Invalid,
}

impl Status {
    /// Every status, in the order totals are listed (`table.csv`, `table.json`, `run.json`).
    pub const ALL: [Status; 4] = [
        Status::Ok,
        Status::Failed,
        Status::OutOfRegime,
        Status::Invalid,
    ];

    /// `ok`, `failed`, `out_of_regime`, `invalid`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::OutOfRegime => "out_of_regime",
            Status::Invalid => "invalid",
        }
    }

    /// `ok, failed or invalid`: the names of [`Status::ALL`], as the `status` column's
    /// description.
    pub fn choices_text() -> String {
        let names: Vec<&str> = Status::ALL.iter().map(|s| s.as_str()).collect();
        match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.join(""),
        }
    }
}

/// Counts over points, one field per [`Status`] (serialised in this order into `table.json`
/// and `run.json`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Totals {
    /// Points.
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
    /// The counts of `statuses`.
    pub fn of(statuses: impl IntoIterator<Item = Status>) -> Totals {
        let mut t = Totals::default();
        statuses.into_iter().for_each(|s| t.add(s));
        t
    }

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

/// One line of `points.jsonl`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRecord {
    /// Name of the study that wrote it.
    pub study: String,
    /// Resume identity of the study that wrote it (`Plan::resume_sha256`: the plan hash, or
    /// for an extendable sampled design the hash its every sample count shares).
    pub plan: String,
    /// Resume key ([`point_key`]).
    pub key: String,
    /// Grid index of the (first) point with these parameters.
    pub index: usize,
    /// Axis values of that point.
    pub axes: Map<String, Json>,
    /// Outcome.
    pub status: Status,
    /// Why it failed, if it did.
    pub error: Option<String>,
    /// Wall time of the launch, ms (run-specific: never in table.*).
    pub wall_ms: f64,
    /// Every quantity of [`crate::outputs::CATALOG`], if the launch succeeded; for a launch
    /// out of regime, the values it computed anyway (to look at, not results).
    pub outputs: Option<Map<String, Json>>,
    /// The resolved parameters (their canonical JSON, kept verbatim).
    pub params: Box<RawValue>,
    /// Derived quantities: resolved `d_r`, `j`, `zeta_f`, masses, ratios.
    pub derived: Map<String, Json>,
    /// The line's checksum ([`line`]): the first 16 hex digits of the SHA-256 of the
    /// record's JSON without this field. Written last; `None` in records of earlier builds
    /// (accepted without it) and in a record not yet written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sum: Option<String>,
}

/// The line of a record in a points file (newline included): its JSON with the checksum
/// ([`PointRecord::sum`]) as the last field, so that [`scan_points`] finds a line edited or
/// damaged since it was written. `rec.sum` is ignored (recomputed).
pub fn line(rec: &PointRecord) -> Result<String, serde_json::Error> {
    let mut text = if rec.sum.is_some() {
        let mut bare = rec.clone();
        bare.sum = None;
        serde_json::to_string(&bare)?
    } else {
        serde_json::to_string(rec)?
    };
    let sum = sha256_hex(text.as_bytes());
    text.pop(); // the closing brace
    text.push_str(&format!(",\"sum\":\"{}\"}}\n", &sum[..16]));
    Ok(text)
}

/// Why the line `text` (without its newline) of record `rec` does not match its checksum, if
/// it does not. A record without one (an earlier build's) passes.
fn checksum_mismatch(text: &[u8], rec: &PointRecord) -> Option<String> {
    let sum = rec.sum.as_deref()?;
    let suffix = format!(",\"sum\":\"{sum}\"}}");
    let Some(body) = text.strip_suffix(suffix.as_bytes()) else {
        return Some("its checksum is not its last field".to_string());
    };
    let mut bare = body.to_vec();
    bare.push(b'}');
    let expected = &sha256_hex(&bare)[..16];
    (expected != sum).then(|| format!("its checksum {sum} does not match its content ({expected}): the line was edited or damaged"))
}

/// Why an `ok` record read back from a points file cannot be an `ok` result, if it cannot:
/// the checks a launch passed when the record was written, redone on what the record says
/// (an edited or damaged line, issue 23). Other statuses are not results and pass.
///
/// Of the outputs the record holds (an evaluator other than the solver may give others):
/// - `|theta_deg|` and `max_abs_theta_deg` within the point's `regime.max_abs_theta` (in
///   degrees, with a relative margin of 1e-12 for the radian-to-degree rounding of a value
///   the regime check passed at its limit);
/// - `0 < t_f <= t_r` (the front shoe leaves before the rear; both times positive).
///
/// JSON holds no NaN or infinity, so every number read is finite already.
pub fn recheck(rec: &PointRecord, plan: &Plan) -> Option<String> {
    if rec.status != Status::Ok {
        return None;
    }
    let out = rec.outputs.as_ref()?;
    let get = |name: &str| out.get(name).and_then(Json::as_f64);
    let limit = plan
        .points
        .get(rec.index)
        .map_or(tipoff::Regime::default().max_abs_theta, |p| {
            p.params.regime.max_abs_theta
        })
        .to_degrees()
        * (1.0 + 1e-12);
    for (name, v) in [
        ("theta_deg", get("theta_deg")),
        ("max_abs_theta_deg", get("max_abs_theta_deg")),
    ] {
        if let Some(v) = v.filter(|v| v.abs() > limit) {
            return Some(format!(
                "{name} = {} is outside the regime (|theta| <= {} deg)",
                crate::text::num(v),
                crate::text::num(crate::axis::round15(limit / (1.0 + 1e-12)))
            ));
        }
    }
    if let (Some(t_f), Some(t_r)) = (get("t_f"), get("t_r")) {
        if !(t_f > 0.0 && t_f <= t_r) {
            return Some(format!(
                "t_f = {} s and t_r = {} s break 0 < t_f <= t_r",
                crate::text::num(t_f),
                crate::text::num(t_r)
            ));
        }
    }
    None
}

/// Why a record read back does not hold its point's thrust curve, if it does not: its
/// `params.thrust_curve` must be the reference ([`crate::curves`]) of the curve the study
/// gives point `index` (or absent, for a point without one). A reference the study does not
/// resolve -- an edited one, or one of another study's curve -- is refused, naming it. With
/// `by_index` false (a search's records, whose indices are the designs', not the plan's
/// points) any curve of the study, or none, passes. Free for a study without curves (nothing
/// is parsed).
pub fn curve_mismatch(rec: &PointRecord, plan: &Plan, by_index: bool) -> Option<String> {
    if plan.curves.is_empty() {
        return None;
    }
    #[derive(Deserialize)]
    struct CurveOnly {
        #[serde(default)]
        thrust_curve: Option<Json>,
    }
    let found = match serde_json::from_str::<CurveOnly>(rec.params.get()) {
        Ok(c) => c.thrust_curve.unwrap_or(Json::Null),
        Err(e) => return Some(format!("its params are not a parameter set ({e})")),
    };
    let point = plan.points.get(rec.index).filter(|_| by_index);
    let expected = point.map(|p| p.params.thrust_curve.as_ref().map(crate::curves::reference));
    match (&found, &expected) {
        (Json::Null, Some(None) | None) => None,
        (Json::String(r), Some(Some(e))) if r == e => None,
        (Json::String(r), _) if !plan.curves.iter().any(|c| &c.reference == r) => Some(format!(
            "its thrust_curve `{}` is not a curve of this study (its curves: {})",
            crate::text::excerpt(r),
            plan.curves
                .iter()
                .map(|c| c.label())
                .collect::<Vec<_>>()
                .join(", ")
        )),
        (Json::String(_), None) => None,
        _ => Some(format!(
            "its thrust_curve {} is not point {}'s ({})",
            crate::text::excerpt(&found.to_string()),
            rec.index,
            expected.flatten().as_deref().unwrap_or("none")
        )),
    }
}

/// Records read back that fail [`curve_mismatch`] or [`recheck`]: how many, and the first
/// one's reason.
#[derive(Clone, Debug, Default)]
pub struct Rejected {
    /// Whether records are re-checked against the model's rules ([`recheck`]): only those of
    /// the tipoff solver ([`solver_id`]), whose regime the checks are; another evaluator's
    /// outputs follow its own rules. The thrust curve ([`curve_mismatch`]) is checked always.
    pub checking: bool,
    /// Whether a record's index is its plan point's (a run's records; not a search's, whose
    /// indices are the designs'): [`curve_mismatch`]'s `by_index`.
    pub by_index: bool,
    /// How many.
    pub count: usize,
    /// The first one: its grid index and why.
    pub first: Option<(usize, String)>,
}

impl Rejected {
    /// None yet; re-checking a run's records (indexed by plan point) when `checking`.
    pub fn new(checking: bool) -> Self {
        Rejected {
            checking,
            by_index: true,
            ..Rejected::default()
        }
    }

    /// [`Rejected::new`] for a search's records, whose indices are its designs'.
    pub fn for_search(checking: bool) -> Self {
        Rejected {
            by_index: false,
            ..Rejected::new(checking)
        }
    }

    /// Whether `rec` holds its point's curve ([`curve_mismatch`]) and passes [`recheck`]
    /// (always, when not `checking`); counted here if not.
    pub fn passes(&mut self, rec: &PointRecord, plan: &Plan) -> bool {
        let why = curve_mismatch(rec, plan, self.by_index)
            .or_else(|| self.checking.then(|| recheck(rec, plan)).flatten());
        let Some(why) = why else {
            return true;
        };
        self.count += 1;
        self.first.get_or_insert((rec.index, why));
        false
    }

    /// Add the rejections of another file.
    pub fn add(&mut self, other: Rejected) {
        self.count += other.count;
        if self.first.is_none() {
            self.first = other.first;
        }
    }
}

/// Derived quantities of a parameter set, as recorded and tabulated.
pub fn derived(p: &Params) -> Map<String, Json> {
    [
        ("d_r", p.d_r()),
        ("j", p.j()),
        ("zeta_f", p.zeta_f()),
        ("m_v", p.m_v()),
        ("m_g", p.m_g()),
        ("mass_ratio", p.mass_ratio()),
        ("rigidity_ratio", p.rigidity_ratio()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), number(v)))
    .collect()
}

/// Where a record's line is: the file, its byte offset and length (newline included).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineAt {
    /// The file (shared by all the records read from it).
    pub file: Arc<Path>,
    /// Byte offset of the line.
    pub offset: u64,
    /// Length of the line in bytes, its newline included.
    pub len: u64,
}

/// A record as a run holds it, by key: what the tables, the totals and the exporters read
/// (status, error, the outputs the plan tabulates) and where its full line is on disk, so that
/// `points.jsonl` can be rewritten without holding the records' parameters. A 10^6-point merge
/// holds a million of these (~0.5 KB each; a whole [`PointRecord`] is ~11 KB in memory).
#[derive(Clone, Debug)]
pub struct Kept {
    /// Grid index of the (first) point with these parameters ([`PointRecord::index`]).
    pub index: usize,
    /// Outcome.
    pub status: Status,
    /// Why it failed, if it did.
    pub error: Option<String>,
    /// The record's values of the outputs the plan tabulates ([`tabulated`]), in that order;
    /// `None` when the record has no outputs.
    pub outputs: Option<Box<[(&'static str, Json)]>>,
    /// Where the record's line is.
    pub line: LineAt,
}

impl Kept {
    /// What a run keeps of `rec`, found at `line`.
    pub fn of(rec: PointRecord, plan: &Plan, line: LineAt) -> Kept {
        let outputs = rec.outputs.map(|m| {
            tabulated(plan)
                .filter_map(|o| m.get(o.name).map(|v| (o.name, v.clone())))
                .collect()
        });
        Kept {
            index: rec.index,
            status: rec.status,
            error: rec.error,
            outputs,
            line,
        }
    }

    /// The value of output `name`, if the record has it and the plan tabulates it
    /// ([`tabulated`]).
    pub fn output(&self, name: &str) -> Option<&Json> {
        self.outputs
            .as_deref()?
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
    }
}

/// The outputs the tables and exporters of `plan` read from a record, each once: its columns,
/// then, for a two-dimensional study (the only one with matrices), the matrices' other outputs.
pub fn tabulated(plan: &Plan) -> impl Iterator<Item = &'static Output> + '_ {
    let matrices: &[&'static Output] = if plan.dims.len() == 2 {
        &plan.matrices
    } else {
        &[]
    };
    let in_columns = |o: &&&'static Output| plan.columns.iter().any(|c| c.name == o.name);
    plan.columns
        .iter()
        .chain(matrices.iter().filter(move |o| !in_columns(o)))
        .copied()
}

/// What `points.jsonl` held.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The complete records, in file order.
    pub records: Vec<PointRecord>,
    /// Length in bytes of the complete lines (where to cut a truncated tail).
    pub valid_len: u64,
    /// Whether the last line was incomplete (dropped).
    pub truncated_tail: bool,
}

/// Read `points.jsonl`; `Ok(None)` if it does not exist.
pub fn read_points(path: &Path) -> Result<Option<Loaded>, RunError> {
    read_points_keeping(path, |_| true)
}

/// [`read_points`], keeping only the records `keep` accepts (each is parsed, shown to `keep`
/// and dropped if refused: a shard reading a merged 10^6-point file holds its own records
/// only).
pub fn read_points_keeping(
    path: &Path,
    mut keep: impl FnMut(&PointRecord) -> bool,
) -> Result<Option<Loaded>, RunError> {
    let mut records = Vec::new();
    let Some(scanned) = scan_points(path, Damage::Refuse, |rec, _| {
        if keep(&rec) {
            records.push(rec);
        }
    })?
    else {
        return Ok(None);
    };
    Ok(Some(Loaded {
        records,
        valid_len: scanned.valid_len,
        truncated_tail: scanned.truncated_tail,
    }))
}

/// What [`scan_points`] found besides the records.
#[derive(Debug, Default)]
pub struct Scanned {
    /// Length in bytes of the complete lines (where to cut a truncated tail).
    pub valid_len: u64,
    /// Whether the last line was incomplete (dropped).
    pub truncated_tail: bool,
    /// The damaged lines skipped ([`Damage::Skip`]): each line's number, why, and its bytes
    /// (newline included).
    pub damaged: Vec<(usize, String, Vec<u8>)>,
}

/// What [`scan_points`] does with a complete line that is not a valid record (not a record,
/// or its checksum does not match).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damage {
    /// Stop with [`RunError::Corrupt`].
    Refuse,
    /// Skip it and hand it back in [`Scanned::damaged`].
    Skip,
}

/// Read a points file record by record, handing each to `each` with where its line is, in
/// file order, holding one at a time; `Ok(None)` if the file does not exist. A last line
/// without its newline is dropped (`truncated_tail`), blank lines are skipped; a complete line
/// that is not a record, or whose checksum does not match ([`line`]), is refused or skipped
/// as `damage` says.
pub fn scan_points(
    path: &Path,
    damage: Damage,
    mut each: impl FnMut(PointRecord, LineAt),
) -> Result<Option<Scanned>, RunError> {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(RunError::io("read", path)(e)),
    };
    let shared: Arc<Path> = Arc::from(path);
    let mut reader = BufReader::with_capacity(1 << 20, file);
    let mut out = Scanned::default();
    let mut buf = Vec::new();
    let mut line_no = 0;
    loop {
        buf.clear();
        let n = reader
            .read_until(b'\n', &mut buf)
            .map_err(RunError::io("read", path))?;
        if n == 0 {
            break;
        }
        line_no += 1;
        if buf.last() != Some(&b'\n') {
            // A run was killed while writing this line: drop it.
            out.truncated_tail = true;
            break;
        }
        let text = &buf[..buf.len() - 1];
        if !text.iter().all(u8::is_ascii_whitespace) {
            match parse_line(text) {
                Ok(rec) => {
                    let at = LineAt {
                        file: Arc::clone(&shared),
                        offset: out.valid_len,
                        len: n as u64,
                    };
                    each(rec, at);
                }
                Err(reason) if damage == Damage::Skip => {
                    out.damaged.push((line_no, reason, buf.clone()));
                }
                Err(reason) => {
                    return Err(RunError::Corrupt {
                        path: path.to_path_buf(),
                        line: line_no,
                        reason,
                        damaged: damaged_path(path),
                    })
                }
            }
        }
        out.valid_len += n as u64;
    }
    Ok(Some(out))
}

/// Where the damaged lines of the points file `path` are moved by `--quarantine`
/// (`points.jsonl` -> `points.damaged.jsonl`, `points.3-of-4.jsonl` ->
/// `points.3-of-4.damaged.jsonl`). Never deleted by a run, `--force` included: it is the
/// evidence of what was damaged.
pub fn damaged_path(path: &Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "points".into(), |n| n.to_string_lossy().into_owned());
    let stem = name.strip_suffix(".jsonl").unwrap_or(&name);
    path.with_file_name(format!("{stem}.damaged.jsonl"))
}

/// A complete line as a record, or why it is not one.
fn parse_line(text: &[u8]) -> Result<PointRecord, String> {
    let rec: PointRecord =
        serde_json::from_slice(text).map_err(|e| format!("not a point record ({e})"))?;
    match checksum_mismatch(text, &rec) {
        Some(why) => Err(why),
        None => Ok(rec),
    }
}

/// Read the record whose line is at `at` in `file` (the file `at.file`, already open). The
/// line was read once already: a line that is no longer a record means the file changed
/// since, which the directory's lock rules out; it is an error naming the byte offset.
pub fn read_line_at(file: &mut File, at: &LineAt) -> Result<PointRecord, RunError> {
    use std::io::{Read, Seek, SeekFrom};
    let mut buf = vec![0u8; at.len as usize];
    file.seek(SeekFrom::Start(at.offset))
        .and_then(|_| file.read_exact(&mut buf))
        .map_err(RunError::io("read", &*at.file))?;
    serde_json::from_slice(buf.strip_suffix(b"\n").unwrap_or(&buf)).map_err(|e| {
        let what = format!(
            "the record at byte {} changed since it was read: {e}",
            at.offset
        );
        RunError::io("reread", &*at.file)(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            what,
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solver_identity_is_stable_and_versioned() {
        let a = solver_id();
        assert_eq!(a.fingerprint.len(), 16);
        assert_eq!(a.version, SOLVER_VERSION);
        // The claim behind SOLVER_VERSION: both crates take the workspace version.
        let manifest =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../tipoff/Cargo.toml"))
                .unwrap();
        assert!(manifest.contains("version.workspace = true"));
    }

    #[test]
    fn keys_depend_on_parameters_and_solver() {
        let id = solver_id();
        let p = Params::default();
        let q = Params {
            l_g: 8.000000000000002,
            ..Params::default()
        };
        let jp = serde_json::to_string(&p).unwrap();
        let jq = serde_json::to_string(&q).unwrap();
        assert_ne!(jp, jq, "the canonical JSON keeps every bit");
        let (hp, hq) = (sha256_hex(jp.as_bytes()), sha256_hex(jq.as_bytes()));
        assert_eq!(point_key(id, &hp), point_key(id, &hp));
        assert_ne!(point_key(id, &hp), point_key(id, &hq));
        let other = SolverId {
            fingerprint: "0".repeat(16),
            ..id.clone()
        };
        assert_ne!(point_key(id, &hp), point_key(&other, &hp));
        // Captive points: the key of before; resting ones also carry the contact identity.
        assert_eq!(point_key_of(id, &p, &hp), point_key(id, &hp));
        let r = Params {
            shoes: tipoff::Shoes::RESTING,
            ..Params::default()
        };
        let other = SolverId {
            contact: "0".repeat(16),
            wind: "0".repeat(16),
            ..id.clone()
        };
        assert_ne!(point_key_of(id, &r, &hp), point_key(id, &hp));
        assert_ne!(point_key_of(id, &r, &hp), point_key_of(&other, &r, &hp));
        assert_eq!(point_key_of(id, &p, &hp), point_key_of(&other, &p, &hp));
        // Points with aerodynamics carry the wind identity.
        let w = Params {
            aero: Some(tipoff::Aero {
                ref_area: 0.1,
                c_n_alpha: 8.0,
                cp_from_nose: 3.0,
            }),
            ..Params::default()
        };
        assert_ne!(point_key_of(id, &w, &hp), point_key_of(&other, &w, &hp));
        // JSON round trip gives back the same parameters, bit for bit.
        let back: Params = serde_json::from_str(&jq).unwrap();
        assert_eq!(back, q);
    }

    #[test]
    fn every_status_is_listed_once_under_its_serde_name() {
        let names: Vec<&str> = Status::ALL.iter().map(|s| s.as_str()).collect();
        assert_eq!(names, ["ok", "failed", "out_of_regime", "invalid"]);
        for s in Status::ALL {
            assert_eq!(
                serde_json::to_string(&s).unwrap(),
                format!("\"{}\"", s.as_str())
            );
        }
        assert_eq!(
            Status::choices_text(),
            "ok, failed, out_of_regime or invalid"
        );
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
        let statuses = [Status::Failed, Status::Ok, Status::Failed];
        assert_eq!(Totals::of(statuses), {
            let mut u = Totals::default();
            statuses.into_iter().for_each(|s| u.add(s));
            u
        });
    }

    fn record(i: usize) -> PointRecord {
        PointRecord {
            study: "s".into(),
            plan: "p".into(),
            key: format!("k{i}"),
            index: i,
            axes: Map::new(),
            status: Status::Ok,
            error: None,
            wall_ms: 1.5,
            outputs: Some(
                [("x".to_string(), Json::from(0.1 + 0.2))]
                    .into_iter()
                    .collect(),
            ),
            params: RawValue::from_string("{\"l_g\":8.0}".into()).unwrap(),
            derived: Map::new(),
            sum: None,
        }
    }

    #[test]
    fn reads_records_and_drops_a_truncated_tail() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("points.jsonl");
        assert!(read_points(&path).unwrap().is_none());
        let lines: Vec<String> = (0..3)
            .map(|i| serde_json::to_string(&record(i)).unwrap())
            .collect();
        let full = format!("{}\n{}\n\n{}", lines[0], lines[1], &lines[2][..20]);
        std::fs::write(&path, &full).unwrap();
        let l = read_points(&path).unwrap().unwrap();
        let text = |r: &[PointRecord]| serde_json::to_string(r).unwrap();
        assert_eq!(text(&l.records), text(&[record(0), record(1)]));
        assert_eq!(l.records[1].params.get(), "{\"l_g\":8.0}");
        assert!(l.truncated_tail);
        assert_eq!(l.valid_len as usize, lines[0].len() + lines[1].len() + 3);
        // Floats round-trip exactly.
        assert_eq!(
            l.records[0].outputs.as_ref().unwrap()["x"].as_f64(),
            Some(0.1 + 0.2)
        );
        std::fs::write(&path, format!("{}\nnot json\n{}\n", lines[0], lines[1])).unwrap();
        match read_points(&path) {
            Err(RunError::Corrupt { line, .. }) => assert_eq!(line, 2),
            other => panic!("{other:?}"),
        }
    }

    /// A record holds its point's curve reference: another curve of the study, a reference
    /// the study does not resolve, or a curve on a ramp point are refused; a search's record
    /// (indices of designs) may hold any curve of the study.
    #[test]
    fn a_record_must_hold_its_points_curve() {
        let dir = tempfile::tempdir().unwrap();
        let eng = |p: u32| format!("M 1 1 0 1 2 x\n0.05 {p}\n1.5 {p}\n1.6 0\n");
        std::fs::write(dir.path().join("a.eng"), eng(60000)).unwrap();
        std::fs::write(dir.path().join("b.eng"), eng(61000)).unwrap();
        let text = "[[axis]]\nname = \"m\"\nsets = [{ label = \"a\", thrust_curve = \"a.eng\" }, { label = \"b\", thrust_curve = \"b.eng\" }, { label = \"ramp\" }]\n";
        let plan = Plan::from_str(text, &dir.path().join("s.toml")).unwrap();
        let (ra, rb) = (&plan.curves[0].reference, &plan.curves[1].reference);
        let rec = |index: usize, params: &str| PointRecord {
            index,
            params: RawValue::from_string(params.to_string()).unwrap(),
            ..record(index)
        };
        let own = |i: usize| rec(i, &plan.points[i].params_json);
        for i in 0..3 {
            assert_eq!(curve_mismatch(&own(i), &plan, true), None, "point {i}");
        }
        let swapped = rec(0, &plan.points[0].params_json.replace(ra.as_str(), rb));
        let why = curve_mismatch(&swapped, &plan, true).unwrap();
        assert!(why.contains("is not point 0's"), "{why}");
        assert_eq!(
            curve_mismatch(&swapped, &plan, false),
            None,
            "a search's record"
        );
        let forged = format!("{}0", &ra[..ra.len() - 1]);
        let forged = if &forged == ra {
            format!("{}1", &ra[..ra.len() - 1])
        } else {
            forged
        };
        let unknown = rec(0, &plan.points[0].params_json.replace(ra.as_str(), &forged));
        for by_index in [true, false] {
            let why = curve_mismatch(&unknown, &plan, by_index).unwrap();
            assert!(why.contains("is not a curve of this study"), "{why}");
        }
        let on_ramp = rec(2, &plan.points[0].params_json);
        assert!(curve_mismatch(&on_ramp, &plan, true)
            .unwrap()
            .contains("is not point 2's"));
        // The check is part of what a run's `Rejected` counts, for any evaluator.
        let mut rejected = Rejected::new(false);
        assert!(rejected.passes(&own(1), &plan) && !rejected.passes(&unknown, &plan));
        assert_eq!(rejected.count, 1);
    }

    #[test]
    fn a_line_carries_its_checksum_and_an_edit_breaks_it() {
        let l = line(&record(1)).unwrap();
        assert!(l.ends_with("\"}\n") && l.contains(",\"sum\":\""), "{l}");
        let text = l.trim_end().as_bytes();
        let rec = parse_line(text).expect("the line as written passes");
        assert!(rec.sum.is_some());
        // Written again (with its sum set), the same line.
        assert_eq!(line(&rec).unwrap(), l);
        // One character of the content changed (the index 1 -> 2): still a record, but not the
        // one the sum was made of.
        let edited = l.replacen("\"index\":1", "\"index\":2", 1);
        assert_ne!(edited, l);
        let why = parse_line(edited.trim_end().as_bytes()).unwrap_err();
        assert!(why.contains("does not match its content"), "{why}");
        // Its sum moved from the end: refused too.
        let v: Json = serde_json::from_str(&l).unwrap();
        let mut obj = v.as_object().unwrap().clone();
        obj.remove("sum");
        let mut moved = serde_json::to_string(&obj).unwrap();
        moved.insert_str(1, &format!("\"sum\":{},", v["sum"]));
        assert!(parse_line(moved.as_bytes())
            .unwrap_err()
            .contains("not its last field"));
        // Without a sum (an earlier build's record): accepted.
        assert!(parse_line(serde_json::to_string(&obj).unwrap().as_bytes()).is_ok());
    }
}
