//! The optimum verified: under `[[uncertain]]`, its constraints estimated again on a fresh
//! sample (another seed, [`FACTOR`] times the inner samples), each probability with its
//! two-sided 95 % Wilson and Clopper-Pearson intervals; confirmed when its one-sided 95 %
//! Clopper-Pearson upper bound (the search's own rule, `tipoff_study::study::
//! PROBABILITY_CONFIDENCE`) is within `probability_max` (a statistic: when the fresh
//! sample's is within its bound). A
//! deterministic design has no sampling error: its evaluation is its verification.

use serde_json::{json, Value as Json};
use tipoff_stats::{clopper_pearson, wilson};
use tipoff_study::cell::number;
use tipoff_study::study::{Optimization, Plan};

use crate::assess::Assessed;

/// The verification sample's size, in inner samples.
pub const FACTOR: usize = 10;
/// What the verification sample's seed adds to the study's.
pub const SEED_OFFSET: u64 = 1_000_000;
/// The confidence of the intervals.
pub const CONFIDENCE: f64 = 0.95;

/// The verification's plan of design `values` (`None` for a deterministic study): the same
/// quantities on a fresh sample, indexed from `first_index`.
pub fn plan(
    study: &Plan,
    values: &[f64],
    first_index: usize,
) -> Option<Result<Plan, tipoff_study::StudyError>> {
    let mut sm = study.sampling.clone()?;
    sm.seed = sm.seed.wrapping_add(SEED_OFFSET);
    sm.samples *= FACTOR;
    study.design(values, Some(&sm), first_index)
}

/// One verified constraint.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The assessment's value on the fresh sample.
    pub json: Json,
    /// Whether it confirms the constraint.
    pub confirmed: bool,
}

/// The verification of the optimum from its fresh-sample assessment `a`.
pub fn verdict(o: &Optimization, a: &Assessed, samples: usize, seed: u64) -> Json {
    let checked: Vec<Checked> = o
        .constraints
        .iter()
        .zip(&a.constraints)
        .map(|(c, v)| match (c.probability_max, v.exceedances) {
            (Some(p), Some((k, n))) => {
                let (k64, n64) = (k as u64, n as u64);
                let w = wilson(k64, n64, CONFIDENCE);
                let cp = clopper_pearson(k64, n64, CONFIDENCE);
                let upper = clopper_pearson(k64, n64, 1.0 - 2.0 * (1.0 - CONFIDENCE)).1;
                Checked {
                    json: json!({
                        "constraint": c.text(),
                        "exceedances": k,
                        "samples": n,
                        "probability": number(k as f64 / n as f64),
                        "wilson_95": [number(w.0), number(w.1)],
                        "clopper_pearson_95": [number(cp.0), number(cp.1)],
                        "upper_95_one_sided": number(upper),
                        "probability_max": number(p),
                        "confirmed": upper <= p,
                    }),
                    confirmed: upper <= p,
                }
            }
            _ => Checked {
                json: json!({
                    "constraint": c.text(),
                    "value": number(v.value),
                    "excess": number(v.excess),
                    "confirmed": v.excess <= 0.0,
                }),
                confirmed: v.excess <= 0.0,
            },
        })
        .collect();
    let confirmed = a.reason.is_none() && checked.iter().all(|c| c.confirmed);
    json!({
        "kind": "fresh_sample",
        "seed": seed,
        "samples": samples,
        "launches_ok": a.launches.get(tipoff_study::Status::Ok),
        "objective": number(a.objective),
        "constraints": checked.into_iter().map(|c| c.json).collect::<Vec<_>>(),
        "confirmed": confirmed,
        "rule": "a probability is confirmed when its one-sided 95 % Clopper-Pearson upper bound is within probability_max; a statistic when the fresh sample's value is within its bound",
    })
}

/// The verification of a deterministic optimum `a`.
pub fn deterministic(a: &Assessed) -> Json {
    json!({
        "kind": "deterministic",
        "confirmed": a.feasible,
        "rule": "one launch per design, no sampling error: the optimum's evaluation is its verification (to the solver's tolerance)",
    })
}
