//! The statistics files of sampled studies, one module per file kind behind [`Export`]
//! (the way hyperfine's `src/export/` does): `stats.csv`/`stats.json` for every sampled
//! design ([`stats`]), `sensitivity.csv`/`sensitivity.json` for Saltelli's ([`sensitivity`]).
//!
//! An exporter only turns the finished records into bytes; [`crate::table::write_tables`]
//! writes them beside the tables (atomically, deterministic like them: the same study and
//! solver give the same bytes for any `--jobs`). The run loop knows none of them.

use std::collections::HashMap;

use serde_json::{Map, Value as Json};

use crate::error::RunError;
use crate::outputs::Output;
use crate::record::{Kept, SolverId, Status};
use crate::study::{DesignKind, Plan, Point};
use crate::table::{cell, Totals};
use crate::text::num;

pub mod sensitivity;
pub mod stats;

/// The records of a finished run, by point.
pub struct Finished<'a> {
    /// The study.
    pub plan: &'a Plan,
    /// The solver that computed the records.
    pub id: &'a SolverId,
    /// The resume key of each point, in plan order.
    pub keys: &'a [String],
    /// The records by key.
    pub records: &'a HashMap<String, Kept>,
}

impl Finished<'_> {
    /// Status of point `i` (`failed` when it has no record).
    pub fn status(&self, i: usize) -> Status {
        self.records
            .get(&self.keys[i])
            .map_or(Status::Failed, |r| r.status)
    }

    /// The value of output `o` at point `i`, when the launch is ok and the value a number.
    pub fn value(&self, i: usize, o: &Output) -> Option<f64> {
        self.records
            .get(&self.keys[i])
            .filter(|r| r.status == Status::Ok)?
            .output(o.name)?
            .as_f64()
    }

    /// The grid points, each with its points (the sample rows, in row order).
    pub fn groups(&self) -> impl Iterator<Item = Group<'_>> + '_ {
        let rows = self.plan.sampling.as_ref().map_or(1, |s| s.rows());
        self.plan
            .points
            .chunks(rows)
            .enumerate()
            .map(|(grid, points)| Group { grid, points })
    }

    /// Status counts over some points.
    pub fn totals(&self, points: &[Point]) -> Totals {
        let mut t = Totals::default();
        for p in points {
            t.add(self.status(p.index));
        }
        t
    }
}

/// One grid point of a sampled study: its sample rows.
pub struct Group<'a> {
    /// Grid index.
    pub grid: usize,
    /// Its points, in sample-row order.
    pub points: &'a [Point],
}

impl Group<'_> {
    /// The axis values of the grid point, by axis name (empty without axes).
    pub fn axes(&self, plan: &Plan) -> Map<String, Json> {
        let coords = &self.points[0].coords;
        plan.axes
            .iter()
            .zip(coords)
            .map(|(a, &i)| (a.name.clone(), a.values[i].label()))
            .collect()
    }
}

/// One kind of statistics file.
pub trait Export {
    /// The file names it writes (also what `--force` discards).
    fn files(&self) -> &'static [&'static str];
    /// The files' bytes, in [`Export::files`] order.
    fn render(&self, run: &Finished<'_>) -> Result<Vec<Vec<u8>>, RunError>;
}

/// The exporters a study's design asks for.
pub fn exporters(plan: &Plan) -> Vec<Box<dyn Export>> {
    let Some(s) = &plan.sampling else {
        return Vec::new();
    };
    let mut out: Vec<Box<dyn Export>> = vec![Box::new(stats::Stats)];
    if s.kind == DesignKind::Saltelli {
        out.push(Box::new(sensitivity::Sensitivity));
    }
    out
}

/// Every file name an exporter may write (what a `--force` rerun removes).
pub const ALL_FILES: &[&str] = &[
    "stats.csv",
    "stats.json",
    "sensitivity.csv",
    "sensitivity.json",
];

/// A number as JSON: `null` for NaN and infinities.
pub(crate) fn number(x: f64) -> Json {
    serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
}

/// `[lo, hi]` as JSON.
pub(crate) fn pair(lo: f64, hi: f64) -> Json {
    Json::Array(vec![number(lo), number(hi)])
}

/// A percent level as a key: `0.1`, `1`, `99.9`.
pub(crate) fn percent_key(p: f64) -> String {
    num(p)
}

/// Pretty JSON with a final newline.
pub(crate) fn json_bytes(doc: &Json, what: &'static str) -> Result<Vec<u8>, RunError> {
    let mut bytes =
        serde_json::to_vec_pretty(doc).map_err(|source| RunError::Serialise { what, source })?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// CSV bytes of a header and rows of JSON cells ([`cell`]).
pub(crate) fn csv_bytes(header: &[String], rows: &[Vec<Json>]) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut w = csv::Writer::from_writer(&mut bytes);
    w.write_record(header).expect("write to memory");
    for row in rows {
        w.write_record(row.iter().map(cell))
            .expect("write to memory");
    }
    w.flush().expect("write to memory");
    drop(w);
    bytes
}

/// The metadata both files open with: the study, the solver, the design.
pub(crate) fn metadata(plan: &Plan, id: &SolverId) -> Json {
    let s = plan.sampling.as_ref().expect("a sampled design");
    let uncertain: Vec<Json> = s
        .uncertain
        .iter()
        .map(|u| {
            serde_json::json!({
                "param": u.param,
                "distribution": u.spec,
                "nominal": number(u.nominal),
                "mean": number(u.distribution.mean()),
                "sd": number(u.distribution.sd()),
            })
        })
        .collect();
    serde_json::json!({
        "study": plan.name,
        "study_file": plan.file_name,
        "study_sha256": plan.study_sha256,
        "plan_sha256": plan.plan_sha256,
        "solver": id,
        "design": s.kind.as_str(),
        "samples": s.samples,
        "seed": s.seed,
        "rows_per_grid_point": s.rows(),
        "grid": plan.grid_shape_text(),
        "uncertain": uncertain,
    })
}
