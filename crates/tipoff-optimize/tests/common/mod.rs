//! What the optimizer's test files share: an analytic evaluator (outputs as functions of a
//! point's parameters, through the engine's evaluator seam, no solver), the run options, and
//! `optimum.json` read back.

#![allow(dead_code)] // each test file uses its own part

use std::path::Path;

use serde_json::{json, Map, Value as Json};
use tipoff_study::study::Point;
use tipoff_study::{Evaluate, Evaluation, RunOptions, SolverId};

/// A launch's outputs by name, or why it failed.
pub type Outputs = Result<Vec<(&'static str, f64)>, String>;

/// An analytic evaluator: each output a function of the point's parameters, or a failure.
pub struct Analytic {
    pub id: SolverId,
    pub f: fn(&Point) -> Outputs,
}

impl Evaluate for Analytic {
    fn id(&self) -> &SolverId {
        &self.id
    }
    fn evaluate(&self, p: &Point) -> Evaluation {
        match (self.f)(p) {
            Ok(outputs) => {
                let m: Map<String, Json> = outputs
                    .into_iter()
                    .map(|(k, v)| (k.to_string(), json!(v)))
                    .collect();
                Evaluation::ok(m)
            }
            Err(e) => Evaluation::failed(e),
        }
    }
}

/// A run into `dir` on `jobs` threads, quiet, not forced.
pub fn options(dir: &Path, jobs: usize) -> RunOptions {
    RunOptions::new(dir, jobs)
}

/// `dir/optimum.json`.
pub fn optimum(dir: &Path) -> Json {
    serde_json::from_slice(&std::fs::read(dir.join("optimum.json")).unwrap()).unwrap()
}
