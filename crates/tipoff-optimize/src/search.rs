//! An optimization study run: the results directory opened for the search, each design the
//! method proposes evaluated through the engine (records in `points.jsonl`, resumed by key on
//! a rerun), assessed and logged, the optimum verified and reported.

use std::time::{Duration, Instant};

use serde_json::Value as Json;
use tipoff_study::study::Plan;
use tipoff_study::{Evaluate, RunOptions, Session};

use crate::assess::{assess, Assessed};
use crate::error::OptimizeError;
use crate::log::{Log, EVALUATIONS_CSV};
use crate::optimum::{Summary, OPTIMUM_JSON};
use crate::{batch, cobyla_search, random_search, verify};

/// The files a search writes beside the engine's (`--force` deletes them too).
pub const FILES: [&str; 2] = [EVALUATIONS_CSV, OPTIMUM_JSON];

/// How to get a method this build lacks (the only one: `ego` without the `ego` feature).
pub const UNAVAILABLE: &str = "the surrogate-based method (ego) is an optional part of tipoff: \
    build with `--features ego` (`cargo run --release --features ego --bin sweep -- run STUDY`), \
    or use method = \"cobyla\"";

/// Whether this build has method `m` (one of `tipoff_study::study::METHODS`): every one but
/// `ego` without the `ego` feature.
pub fn available(m: &str) -> bool {
    m != "ego" || cfg!(feature = "ego")
}

/// What a search did and found.
#[derive(Debug)]
pub struct Report {
    /// Every design evaluated, in order.
    pub designs: Vec<Assessed>,
    /// The best feasible one's index.
    pub best: Option<usize>,
    /// Why the search stopped.
    pub stop: String,
    /// The verification (`optimum.json`'s).
    pub verification: Option<Json>,
    /// Whether the verification confirms the optimum's constraints.
    pub confirmed: Option<bool>,
    /// Launches whose record was found rather than run.
    pub resumed: usize,
    /// Launches run.
    pub computed: usize,
    /// Wall time.
    pub wall: Duration,
    /// What opening the results directory found wrong with its records (edited or damaged
    /// lines, dropped: their designs ran again), as warnings to print.
    pub warnings: Vec<String>,
}

/// Run the optimization study `plan` into `opts.out_dir`, its designs evaluated by
/// `evaluator` (the solver, `tipoff_study::Solver`, or any other: tests use analytic ones).
pub fn optimize<E: Evaluate + ?Sized>(
    plan: &Plan,
    opts: &RunOptions,
    evaluator: &E,
) -> Result<Report, OptimizeError> {
    let t0 = Instant::now();
    let o = plan
        .optimization
        .as_ref()
        .ok_or_else(|| OptimizeError::NotAnOptimization {
            study: plan.name.clone(),
        })?;
    let mut session = Session::open(plan, opts, evaluator, &FILES)?;
    let warnings = session_warnings(&session);
    let dir = opts.out_dir.clone();
    let rows = plan.sampling.as_ref().map_or(1, |s| s.rows());
    let mut log = Log::new(o);
    let stop = {
        let mut eval = |designs: &[Vec<f64>]| -> Result<Vec<Assessed>, OptimizeError> {
            let new = log.unseen(designs);
            if !new.is_empty() {
                let first = log.designs.len() * rows;
                let records = session.evaluate(&batch::plan(plan, &new, first, rows)?)?;
                for (values, records) in new.iter().zip(records.chunks(rows)) {
                    let nominal = plan.nominal(values).expect("an optimization")?;
                    log.designs.push(assess(o, values, &nominal, records));
                }
                log.write(&dir)?;
            }
            Ok(designs
                .iter()
                .map(|d| log.find(d).expect("evaluated").clone())
                .collect())
        };
        match o.method.as_str() {
            "cobyla" => {
                cobyla_search::search(o, &mut |v: &[f64]| Ok(eval(&[v.to_vec()])?.remove(0)))?
            }
            "random" => random_search::search(o, &mut eval)?,
            #[cfg(feature = "ego")]
            "ego" => crate::ego_search::search(o, &mut eval)?,
            m => {
                return Err(OptimizeError::MethodUnavailable {
                    study: plan.name.clone(),
                    method: m.to_string(),
                    how: UNAVAILABLE,
                })
            }
        }
    };
    log.write(&dir)?;
    let best = log.best();
    let (verification, confirmed) = match best {
        None => (None, None),
        Some(b) => {
            let first = log.designs.len() * rows;
            let v = verification(plan, &log.designs[b], &mut session, first)?;
            let c = v.get("confirmed").and_then(Json::as_bool);
            (Some(v), c)
        }
    };
    let summary = Summary {
        study: &plan.name,
        problem: o,
        best: best.map(|b| &log.designs[b]),
        best_index: best,
        evaluations: log.designs.len(),
        stop: &stop,
        verification: verification.clone(),
    };
    summary.write(&dir)?;
    Ok(Report {
        designs: log.designs.clone(),
        best,
        stop,
        verification,
        confirmed,
        resumed: session.resumed(),
        computed: session.computed(),
        wall: t0.elapsed(),
        warnings,
    })
}

/// The warnings of a session's opening: records that broke the model's rules, damaged lines
/// moved aside.
fn session_warnings<E: Evaluate + ?Sized>(session: &Session<'_, E>) -> Vec<String> {
    let mut out = Vec::new();
    let r = session.rejected();
    if let Some((index, why)) = &r.first {
        out.push(format!(
            "WARNING: {} record(s) read back break the model's rules (edited or damaged; the first, point {index}: {why}): dropped, their designs run again",
            r.count
        ));
    }
    out.extend(session.quarantined().warning());
    out
}

/// The verification of the optimum `best` ([`verify`]).
fn verification<E: Evaluate + ?Sized>(
    plan: &Plan,
    best: &Assessed,
    session: &mut Session<'_, E>,
    first: usize,
) -> Result<Json, OptimizeError> {
    let o = plan.optimization.as_ref().expect("an optimization");
    let Some(fresh) = verify::plan(plan, &best.values, first) else {
        return Ok(verify::deterministic(best));
    };
    let fresh = fresh?;
    let nominal = plan.nominal(&best.values).expect("an optimization")?;
    let records = session.evaluate(&fresh)?;
    let a = assess(o, &best.values, &nominal, &records);
    let sm = fresh.sampling.as_ref().expect("a sampled verification");
    Ok(verify::verdict(o, &a, sm.samples, sm.seed))
}
