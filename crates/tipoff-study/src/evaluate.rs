//! The seam for what evaluates a point: the [`Evaluate`] trait, with the solver ([`Solver`])
//! as the implementation every study run uses.
//!
//! The engine (plan -> run -> records -> tables and exporters, resume, threads, shards) only
//! asks an evaluator three things: who it is ([`Evaluate::id`], in every resume key and in the
//! results' metadata), the resume key of a point ([`Evaluate::key`]), and the outcome of a
//! point ([`Evaluate::evaluate`]: status, error, outputs). So an optimizer, a binding or a test
//! can run the engine on another function through [`crate::run::run_with`]:
//!
//! ```
//! use std::path::Path;
//! use serde_json::json;
//! use tipoff_study::{run_with, Evaluate, Evaluation, Part, Plan, Point, RunOptions, SolverId};
//!
//! /// theta_deg = l_g^2, a cheap stand-in for the solver.
//! struct Square(SolverId);
//!
//! impl Evaluate for Square {
//!     fn id(&self) -> &SolverId {
//!         &self.0
//!     }
//!     fn evaluate(&self, point: &Point) -> Evaluation {
//!         let l = point.params.l_g;
//!         Evaluation::ok([("theta_deg".to_string(), json!(l * l))].into_iter().collect())
//!     }
//! }
//!
//! let text = "[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 8.0\nsteps = 2\n\
//!             [outputs]\ncolumns = [\"theta_deg\"]\n";
//! let plan = Plan::from_str(text, Path::new("square.toml"))?;
//! let dir = tempfile::tempdir()?;
//! let opts = RunOptions {
//!     jobs: 1,
//!     out_dir: dir.path().to_path_buf(),
//!     force: false,
//!     progress: false,
//!     verbose: false,
//!     wait: false,
//!     quarantine: false,
//!     stop: Default::default(),
//! };
//! let square = Square(SolverId::new("square", "1", "l_g^2"));
//! let report = run_with(&plan, &opts, Part::Whole, &square)?;
//! assert_eq!((report.computed, report.totals.ok), (3, 3));
//! let table = std::fs::read_to_string(dir.path().join("table.csv"))?;
//! assert!(table.lines().nth(2).unwrap().ends_with(",ok,49.0,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The outputs an evaluator returns are named by the output catalogue ([`crate::outputs`]):
//! the tables show those the study selects, under their catalogue units and descriptions.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use serde_json::{Map, Value as Json};

use crate::outputs;
use crate::record::{self, point_key, point_key_of, solver_id, PointRecord, SolverId, Status};
use crate::study::{Plan, Point};

/// The outcome of evaluating one point: what its record holds besides the point itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The outcome.
    pub status: Status,
    /// Why the point is not ok, if it is not.
    pub error: Option<String>,
    /// The outputs by catalogue name ([`crate::outputs::CATALOG`]): every one for an ok point;
    /// for a point out of regime, the values computed anyway (never tabulated as results).
    pub outputs: Option<Map<String, Json>>,
}

impl Evaluation {
    /// An ok point with its outputs.
    pub fn ok(outputs: Map<String, Json>) -> Evaluation {
        Evaluation {
            status: Status::Ok,
            error: None,
            outputs: Some(outputs),
        }
    }

    /// A point that failed, for the reason `error`.
    pub fn failed(error: impl Into<String>) -> Evaluation {
        Evaluation {
            status: Status::Failed,
            error: Some(error.into()),
            outputs: None,
        }
    }
}

/// What evaluates the points of a plan (module docs).
///
/// The engine calls [`Evaluate::evaluate`] once per distinct resume key still to compute, from
/// the worker threads of the run's pool (hence `Sync`); never for a point the plan marks
/// invalid (recorded as `invalid` without a call); a panic is caught and recorded as a failed
/// point. It times each call for `points.jsonl` and `run.json`.
pub trait Evaluate: Sync {
    /// The evaluator's identity: in every resume key (records of another evaluator, or of
    /// another build of it, are never resumed) and, as `solver`, in `run.json`, `table.json`
    /// and the statistics files. Another evaluator than the solver makes its own with
    /// [`SolverId::new`].
    fn id(&self) -> &SolverId;

    /// The resume key of `point`: by default [`point_key`] of [`Evaluate::id`] and the point's
    /// parameters, so that a point is recomputed whenever either changes.
    fn key(&self, point: &Point) -> String {
        point_key(self.id(), &point.params_sha256)
    }

    /// Evaluate `point` (its parameters are valid: `point.invalid` is `None`).
    fn evaluate(&self, point: &Point) -> Evaluation;
}

/// The tipoff solver: `tipoff::takeoff` of the point's parameters, the outputs extracted from
/// its summary ([`outputs::extract`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Solver;

impl Evaluate for Solver {
    /// [`solver_id`]: the solver's version and fingerprint.
    fn id(&self) -> &SolverId {
        solver_id()
    }

    /// [`point_key_of`]: with the solver's contact identity for resting shoes.
    fn key(&self, point: &Point) -> String {
        point_key_of(self.id(), &point.params, &point.params_sha256)
    }

    fn evaluate(&self, point: &Point) -> Evaluation {
        let p = &point.params;
        match catch_unwind(AssertUnwindSafe(|| tipoff::takeoff(p))) {
            Ok(Ok(s)) => Evaluation::ok(outputs::extract(p, &s)),
            Ok(Err(tipoff::SolveError::OutOfRegime(o))) => Evaluation {
                status: Status::OutOfRegime,
                error: Some(o.to_string()),
                outputs: o.summary.as_ref().map(|s| outputs::extract(p, s)),
            },
            // Resting shoes on a design that does not rest on them: a rule of the model the
            // design breaks (found by its static equilibrium, not by `validate`).
            Ok(Err(e @ tipoff::SolveError::NotAtRest { .. })) => Evaluation {
                status: Status::Invalid,
                error: Some(e.to_string()),
                outputs: None,
            },
            Ok(Err(e)) => Evaluation::failed(e.to_string()),
            Err(payload) => Evaluation::failed(format!(
                "the solver panicked: {}",
                panic_text(payload.as_ref())
            )),
        }
    }
}

/// The message of a panic's payload.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The outcome of `point` by `evaluator`, never panicking: an invalid point is `invalid`
/// without a call, a panic of the evaluator is a failed point.
fn outcome<E: Evaluate + ?Sized>(evaluator: &E, point: &Point) -> Evaluation {
    if let Some(e) = &point.invalid {
        return Evaluation {
            status: Status::Invalid,
            error: Some(e.to_string()),
            outputs: None,
        };
    }
    catch_unwind(AssertUnwindSafe(|| evaluator.evaluate(point))).unwrap_or_else(|payload| {
        Evaluation::failed(format!(
            "the evaluator panicked: {}",
            panic_text(payload.as_ref())
        ))
    })
}

/// The record of point `point` of `plan` under resume key `key`, evaluated by `evaluator` and
/// timed (never panics: see [`Evaluate`]).
pub fn record<E: Evaluate + ?Sized>(
    evaluator: &E,
    plan: &Plan,
    point: &Point,
    key: &str,
) -> PointRecord {
    let t = Instant::now();
    let Evaluation {
        status,
        error,
        outputs,
    } = outcome(evaluator, point);
    let wall_ms = (t.elapsed().as_secs_f64() * 1e6).round() / 1e3;
    let axes: Map<String, Json> = plan
        .axes
        .iter()
        .zip(&point.coords)
        .map(|(a, &i)| (a.name.clone(), a.values[i].label()))
        .collect();
    PointRecord {
        study: plan.name.clone(),
        plan: plan.resume_sha256.clone(),
        key: key.to_string(),
        index: point.index,
        axes,
        status,
        error,
        wall_ms,
        outputs,
        params: serde_json::value::RawValue::from_string(point.params_json.clone())
            .expect("canonical JSON"),
        derived: record::derived(&point.params),
        sum: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Panics at every point.
    struct Panics(SolverId);

    impl Evaluate for Panics {
        fn id(&self) -> &SolverId {
            &self.0
        }
        fn evaluate(&self, _: &Point) -> Evaluation {
            panic!("no model here")
        }
    }

    #[test]
    fn a_panic_is_a_failed_point_and_invalid_points_are_never_evaluated() {
        let plan = Plan::from_str(
            "[study]\non_invalid = \"record\"\n[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n",
            Path::new("s.toml"),
        )
        .unwrap();
        let e = Panics(SolverId::new("panics", "1", "-"));
        let invalid = record(&e, &plan, &plan.points[0], "k0");
        assert_eq!(invalid.status, Status::Invalid);
        assert!(invalid.error.unwrap().contains("l_g"));
        let failed = record(&e, &plan, &plan.points[1], "k1");
        assert_eq!(failed.status, Status::Failed);
        assert_eq!(
            failed.error.as_deref(),
            Some("the evaluator panicked: no model here")
        );
        assert_eq!((failed.key.as_str(), failed.index), ("k1", 1));
    }

    #[test]
    fn the_solver_keys_points_as_the_records_do() {
        let plan = Plan::from_str("[base]\nl_g = 7.0\n", Path::new("s.toml")).unwrap();
        let p = &plan.points[0];
        assert_eq!(
            Solver.key(p),
            point_key_of(solver_id(), &p.params, &p.params_sha256)
        );
        let other = SolverId::new("other", solver_id().version.clone(), "x");
        assert_ne!(point_key(&other, &p.params_sha256), Solver.key(p));
    }

    #[test]
    #[should_panic(expected = "names the solver only")]
    fn another_evaluator_cannot_take_the_solvers_name() {
        SolverId::new("tipoff", "0.1.0", "0123456789abcdef");
    }
}
