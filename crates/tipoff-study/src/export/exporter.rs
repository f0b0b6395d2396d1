//! What an exporter is: the [`Export`] trait, and the finished run it reads ([`Finished`],
//! by grid point [`Group`]).

use std::collections::HashMap;

use serde_json::{Map, Value as Json};

use crate::error::RunError;
use crate::outputs::Output;
use crate::record::{Kept, SolverId, Status, Totals};
use crate::study::{Plan, Point};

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
        self.plan.points.chunks(rows).map(|points| Group { points })
    }

    /// Status counts over some points.
    pub fn totals(&self, points: &[Point]) -> Totals {
        Totals::of(points.iter().map(|p| self.status(p.index)))
    }
}

/// One grid point of a sampled study: its sample rows.
pub struct Group<'a> {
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
    /// The file names it writes: the one list of them (what a `--force` rerun also removes).
    fn files(&self) -> &'static [&'static str];
    /// Whether the design of `plan` asks for these files.
    fn applies(&self, plan: &Plan) -> bool;
    /// The files' bytes, in [`Export::files`] order.
    fn render(&self, run: &Finished<'_>) -> Result<Vec<Vec<u8>>, RunError>;
}
