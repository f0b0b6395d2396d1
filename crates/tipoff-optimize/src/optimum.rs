//! `optimum.json`: the best feasible design, its objective, each constraint's value, limit,
//! margin and whether it is active, the verification, and how the search went.

use serde_json::{json, Value as Json};
use tipoff_study::atomic::write_atomic;
use tipoff_study::cell::number;
use tipoff_study::study::{Optimization, Sense};

use crate::assess::Assessed;
use crate::error::OptimizeError;

/// The file name.
pub const OPTIMUM_JSON: &str = "optimum.json";

/// A constraint is active at the optimum when its margin is within this fraction of its
/// limit (of 1 for a zero limit): the search's stop (1e-4 of each range) moves a smooth
/// output by much less on the studies shipped.
pub const ACTIVE_WITHIN: f64 = 1e-2;

/// What `optimum.json` says of a search.
pub struct Summary<'a> {
    /// The study's name.
    pub study: &'a str,
    /// The problem.
    pub problem: &'a Optimization,
    /// The best feasible design, if any.
    pub best: Option<&'a Assessed>,
    /// Its evaluation number.
    pub best_index: Option<usize>,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Why the search stopped.
    pub stop: &'a str,
    /// The verification, if there is an optimum.
    pub verification: Option<Json>,
}

impl Summary<'_> {
    /// The document.
    pub fn to_json(&self) -> Json {
        let o = self.problem;
        let objective_name = o.objective.quantity.name(&o.variables);
        let sense = match o.objective.sense {
            Sense::Minimize => "minimize",
            Sense::Maximize => "maximize",
        };
        let Some(best) = self.best else {
            return json!({
                "format": "tipoff-optimum/1",
                "study": self.study,
                "method": o.method,
                "status": "no_feasible_design",
                "evaluations": self.evaluations,
                "stop": self.stop,
            });
        };
        let design: serde_json::Map<String, Json> = o
            .variables
            .iter()
            .zip(&best.values)
            .map(|(v, &x)| (v.param.clone(), number(x)))
            .collect();
        let constraints: Vec<Json> = o
            .constraints
            .iter()
            .zip(&best.constraints)
            .map(|(c, v)| {
                let scale = match c.bound.limit().abs() {
                    0.0 => 1.0,
                    l => l,
                };
                json!({
                    "output": c.output.name,
                    "text": c.text(),
                    "bound": c.bound.key(),
                    "limit": number(c.bound.limit()),
                    "probability_max": c.probability_max.map(number),
                    "statistic": c.statistic.map(|s| s.text()),
                    "value": number(v.value),
                    "margin": number(-v.excess),
                    "active": (-v.excess) <= ACTIVE_WITHIN * scale,
                    "exceedances": v.exceedances.map(|(k, n)| json!({"count": k, "samples": n})),
                })
            })
            .collect();
        json!({
            "format": "tipoff-optimum/1",
            "study": self.study,
            "method": o.method,
            "status": "found",
            "evaluations": self.evaluations,
            "evaluation": self.best_index,
            "stop": self.stop,
            "design": design,
            "objective": {
                "name": objective_name,
                "sense": sense,
                "statistic": o.objective.statistic.map(|s| s.text()),
                "value": number(best.objective),
            },
            "constraints": constraints,
            "verification": self.verification,
        })
    }

    /// Write `optimum.json` into `dir` (atomically).
    pub fn write(&self, dir: &std::path::Path) -> Result<(), OptimizeError> {
        let mut bytes =
            serde_json::to_vec_pretty(&self.to_json()).map_err(|e| OptimizeError::Write {
                what: OPTIMUM_JSON,
                source: std::io::Error::other(e),
            })?;
        bytes.push(b'\n');
        write_atomic(&dir.join(OPTIMUM_JSON), &bytes)?;
        Ok(())
    }
}
