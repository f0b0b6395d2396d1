//! The columns of the tables and their rows: `index`, one per axis, `sample` (sampled designs),
//! one per varying quantity no axis sets, `status`, the selected outputs, `error`; each row
//! made from the point and its record when it is written.

use std::collections::HashMap;

use serde_json::Value as Json;

use super::quantities::Quantities;
use crate::outputs::Output;
use crate::record::{Kept, Status, Totals};
use crate::study::{AxisKind, Plan};

/// What a column holds.
pub(super) enum Kind {
    /// The grid index.
    Index,
    /// The value of axis `i`.
    Axis(usize),
    /// The sample row.
    Sample,
    /// Quantity `i` ([`Quantities`]).
    Quantity(usize),
    /// The status.
    Status,
    /// An output.
    Output(&'static Output),
    /// Why the point is not ok.
    Error,
}

/// A column of the tables.
pub(super) struct Column {
    /// Its name (the header).
    pub(super) name: String,
    /// What it holds.
    pub(super) kind: Kind,
}

/// The columns: `index`, the axes, the varying quantities no axis sets, `status`, the selected
/// outputs, `error`.
pub(super) fn columns(plan: &Plan, quantities: &Quantities) -> Vec<Column> {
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
pub(super) struct Rows<'a> {
    /// The study.
    pub(super) plan: &'a Plan,
    /// The resume key of each point, in plan order.
    pub(super) keys: &'a [String],
    /// The records by key.
    pub(super) records: &'a HashMap<String, Kept>,
    /// The columns.
    pub(super) columns: &'a [Column],
    /// The quantities of the points.
    pub(super) quantities: &'a Quantities,
}

impl Rows<'_> {
    /// The number of rows (grid points).
    pub(super) fn len(&self) -> usize {
        self.plan.points.len()
    }

    /// The record of row `i`, if there is one.
    pub(super) fn record(&self, i: usize) -> Option<&Kept> {
        self.records.get(&self.keys[i])
    }

    /// The counts of the rows' statuses.
    pub(super) fn totals(&self) -> Totals {
        Totals::of((0..self.len()).map(|i| self.record(i).map_or(Status::Failed, |r| r.status)))
    }

    /// Row `i`: one value per column.
    pub(super) fn row(&self, i: usize) -> Vec<Json> {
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
    pub(super) fn object(&self, i: usize) -> Json {
        Json::Object(
            self.columns
                .iter()
                .zip(self.row(i))
                .map(|(c, v)| (c.name.clone(), v))
                .collect(),
        )
    }
}
