//! The evaluations of a search, in order, and `evaluations.csv`: every design tried, one row
//! each, rewritten (atomically) after each evaluation so a killed search leaves its log.

use serde_json::Value as Json;
use tipoff_study::atomic::write_atomic;
use tipoff_study::cell::{cell, number};
use tipoff_study::record::Status;
use tipoff_study::study::{Optimization, Sense};

use crate::assess::Assessed;
use crate::error::OptimizeError;

/// The file name of the log.
pub const EVALUATIONS_CSV: &str = "evaluations.csv";

/// The designs evaluated so far.
pub struct Log<'a> {
    problem: &'a Optimization,
    /// The assessments, in evaluation order.
    pub designs: Vec<Assessed>,
}

impl<'a> Log<'a> {
    /// An empty log of problem `o`.
    pub fn new(problem: &'a Optimization) -> Log<'a> {
        Log {
            problem,
            designs: Vec::new(),
        }
    }

    /// The assessment of the design `values`, if it was evaluated (bit for bit the same).
    pub fn find(&self, values: &[f64]) -> Option<&Assessed> {
        self.designs.iter().find(|a| same(&a.values, values))
    }

    /// The designs among `designs` not evaluated yet, each once, in order.
    pub fn unseen(&self, designs: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut new: Vec<Vec<f64>> = Vec::new();
        for d in designs {
            if self.find(d).is_none() && !new.iter().any(|n| same(n, d)) {
                new.push(d.clone());
            }
        }
        new
    }

    /// Whether `a` beats `b` (both feasible): a better objective, or the earlier on a tie.
    fn better(&self, a: f64, b: f64) -> bool {
        match self.problem.objective.sense {
            Sense::Minimize => a < b,
            Sense::Maximize => a > b,
        }
    }

    /// The index of the best feasible design among the first `n`, if any.
    pub fn best_of(&self, n: usize) -> Option<usize> {
        let mut best: Option<usize> = None;
        for (i, a) in self.designs[..n].iter().enumerate() {
            if !a.feasible || !a.objective.is_finite() {
                continue;
            }
            if best.is_none_or(|b| self.better(a.objective, self.designs[b].objective)) {
                best = Some(i);
            }
        }
        best
    }

    /// The best feasible design, if any.
    pub fn best(&self) -> Option<usize> {
        self.best_of(self.designs.len())
    }

    /// The header of `evaluations.csv`.
    fn header(&self) -> Vec<String> {
        let o = self.problem;
        let mut h = vec!["evaluation".to_string()];
        h.extend(o.variables.iter().map(|v| v.param.clone()));
        h.extend(["status".into(), "objective".into()]);
        for (j, c) in o.constraints.iter().enumerate() {
            h.push(format!("constraint_{j}_{}", c.output.name));
            h.push(format!("constraint_{j}_excess"));
            if c.probability_max.is_some() {
                h.push(format!("constraint_{j}_exceedances"));
            }
        }
        h.extend([
            "launches".into(),
            "launches_ok".into(),
            "best_objective".into(),
            "reason".into(),
        ]);
        h
    }

    /// Row `i` of `evaluations.csv`.
    fn row(&self, i: usize) -> Vec<String> {
        let (o, a) = (self.problem, &self.designs[i]);
        let n = |x: f64| cell(&number(x));
        let status = match (&a.reason, a.feasible) {
            (Some(_), _) => "not_assessed",
            (None, true) => "feasible",
            (None, false) => "infeasible",
        };
        let mut r = vec![i.to_string()];
        r.extend(a.values.iter().map(|&x| n(x)));
        r.extend([status.to_string(), n(a.objective)]);
        for (c, v) in o.constraints.iter().zip(&a.constraints) {
            r.push(n(v.value));
            r.push(n(v.excess));
            if c.probability_max.is_some() {
                r.push(v.exceedances.map_or(String::new(), |(k, _)| k.to_string()));
            }
        }
        let best = self
            .best_of(i + 1)
            .map_or(f64::NAN, |b| self.designs[b].objective);
        r.extend([
            a.launches
                .counts()
                .map(|(_, k)| k)
                .sum::<usize>()
                .to_string(),
            a.launches.get(Status::Ok).to_string(),
            n(best),
            cell(&a.reason.clone().map_or(Json::Null, Json::String)),
        ]);
        r
    }

    /// `evaluations.csv` in `dir`, written atomically.
    pub fn write(&self, dir: &std::path::Path) -> Result<(), OptimizeError> {
        let mut w = csv_writer();
        w.write_record(self.header()).map_err(csv_error)?;
        for i in 0..self.designs.len() {
            w.write_record(self.row(i)).map_err(csv_error)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| csv_error(csv::Error::from(e.into_error())))?;
        write_atomic(&dir.join(EVALUATIONS_CSV), &bytes)?;
        Ok(())
    }
}

/// The same design, bit for bit.
fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::Writer::from_writer(Vec::new())
}

fn csv_error(e: csv::Error) -> OptimizeError {
    OptimizeError::Write {
        what: EVALUATIONS_CSV,
        source: std::io::Error::other(e),
    }
}
