//! One design assessed from its launches' records: the objective, each constraint's value and
//! excess, whether the design is feasible, and why not when it cannot be assessed.
//!
//! The rules, for a deterministic study (one launch per design): a launch that is not `ok`
//! (invalid, failed, out of regime) makes the design infeasible, its objective unknown unless
//! the objective is a design variable. Under `[[uncertain]]` (N inner samples per design):
//! - a statistic (objective or constraint) is taken over the `ok` samples;
//! - a sample that is not `ok` counts as beyond every bound of a probability constraint (a
//!   design that cannot be launched is not a design that holds);
//! - a probability constraint `P(beyond) <= p` holds at a design when the 95 % Clopper-Pearson
//!   upper bound of the probability, from its N samples, is within p: when at most k* of them
//!   lie beyond the bound, k* the largest count whose bound is (`tipoff_study::study::
//!   allowed_exceedances`). It is searched on the (k* + 1)-th largest excess (how far beyond
//!   the bound, `<= 0` within): `<= 0` exactly when at most k* samples exceed, and, on common
//!   random numbers, continuous in the design where the count of exceedances is a staircase.
//!   So the search keeps a margin the fresh verification sample can confirm; the estimate
//!   `k / N` is reported beside it;
//! - a design with fewer than half its samples `ok` is not assessed (infeasible).

use tipoff::Params;
use tipoff_study::record::{Kept, Status, Totals};
use tipoff_study::study::{allowed_exceedances, Bound, Constraint, Optimization, Quantity};

/// The excess given to a sample that is not `ok`, beyond any bound (finite, so percentiles
/// interpolate).
const NOT_OK_EXCESS: f64 = 1e300;

/// A constraint at one design.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintValue {
    /// The value the bound applies to: the output (deterministic), its statistic, or under a
    /// probability constraint the output at the (k* + 1)-th largest excess (in the output's
    /// units, so that `value` against `limit` reads as the bound does; [module docs](self)).
    pub value: f64,
    /// How far beyond the bound (`<= 0`: within, by `-excess`), in the output's units.
    pub excess: f64,
    /// Under a probability constraint: the samples beyond the bound (not-`ok` ones included)
    /// and the sample count.
    pub exceedances: Option<(usize, usize)>,
}

/// One design's assessment.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessed {
    /// The design: each variable's value.
    pub values: Vec<f64>,
    /// Its launches by status.
    pub launches: Totals,
    /// The objective's value (NaN when it cannot be computed).
    pub objective: f64,
    /// Each constraint, in the study's order (NaN values when not assessed).
    pub constraints: Vec<ConstraintValue>,
    /// Within every constraint, and assessed.
    pub feasible: bool,
    /// Why the design could not be assessed (the first launch's status and error).
    pub reason: Option<String>,
}

/// Assess the design `values` of problem `o`, whose nominal parameters are `nominal`, from
/// its launches' records (one, or one per inner sample).
pub fn assess(o: &Optimization, values: &[f64], nominal: &Params, records: &[Kept]) -> Assessed {
    let launches = Totals::of(records.iter().map(|r| r.status));
    let ok: Vec<&Kept> = records.iter().filter(|r| r.status == Status::Ok).collect();
    let sampled = records.len() > 1 || o.objective.statistic.is_some();
    let objective_value = |ok: &[&Kept]| match o.objective.quantity {
        Quantity::Variable(i) => values[i],
        q @ Quantity::Design(_) => q.of_design(nominal).unwrap_or(f64::NAN),
        Quantity::Output(out) => {
            let xs = numbers(ok, out.name);
            match o.objective.statistic {
                Some(s) => s.of(&xs),
                None => xs.first().copied().unwrap_or(f64::NAN),
            }
        }
    };
    let assessable = !ok.is_empty() && 2 * ok.len() >= records.len();
    if !assessable {
        let first = records.iter().find(|r| r.status != Status::Ok);
        let reason = first.map(|r| match &r.error {
            Some(e) => format!("{}: {e}", r.status.as_str()),
            None => r.status.as_str().to_string(),
        });
        return Assessed {
            values: values.to_vec(),
            launches,
            objective: match o.objective.quantity {
                Quantity::Variable(i) => values[i],
                q @ Quantity::Design(_) => q.of_design(nominal).unwrap_or(f64::NAN),
                Quantity::Output(_) => f64::NAN,
            },
            constraints: o.constraints.iter().map(|_| unknown()).collect(),
            feasible: false,
            reason,
        };
    }
    let constraints: Vec<ConstraintValue> = o
        .constraints
        .iter()
        .map(|c| constraint_value(c, records, sampled))
        .collect();
    let feasible = constraints.iter().all(|c| c.excess <= 0.0);
    Assessed {
        values: values.to_vec(),
        launches,
        objective: objective_value(&ok),
        constraints,
        feasible,
        reason: None,
    }
}

/// A constraint not assessed.
fn unknown() -> ConstraintValue {
    ConstraintValue {
        value: f64::NAN,
        excess: f64::NAN,
        exceedances: None,
    }
}

/// The finite values of output `name` in `records`, in order.
fn numbers(records: &[&Kept], name: &str) -> Vec<f64> {
    records
        .iter()
        .filter_map(|r| r.output(name).and_then(|v| v.as_f64()))
        .filter(|v| v.is_finite())
        .collect()
}

/// Constraint `c` over `records` (all of a design's launches).
fn constraint_value(c: &Constraint, records: &[Kept], sampled: bool) -> ConstraintValue {
    let name = c.output.name;
    let value_of = |r: &Kept| {
        (r.status == Status::Ok)
            .then(|| r.output(name).and_then(|v| v.as_f64()))
            .flatten()
            .filter(|v| v.is_finite())
    };
    if let Some(p) = c.probability_max {
        let excess: Vec<f64> = records
            .iter()
            .map(|r| value_of(r).map_or(NOT_OK_EXCESS, |v| c.bound.excess(v)))
            .collect();
        let k = excess.iter().filter(|&&e| e > 0.0).count();
        let mut desc = excess.clone();
        desc.sort_by(|a, b| b.total_cmp(a));
        let q = match allowed_exceedances(p, records.len()) {
            Some(k_max) => desc[k_max],
            None => NOT_OK_EXCESS,
        };
        return ConstraintValue {
            value: value_at_excess(c.bound, q),
            excess: q,
            exceedances: Some((k, records.len())),
        };
    }
    let ok: Vec<f64> = records.iter().filter_map(value_of).collect();
    let v = match (c.statistic, sampled) {
        (Some(s), _) => s.of(&ok),
        (None, _) => ok.first().copied().unwrap_or(f64::NAN),
    };
    ConstraintValue {
        value: v,
        excess: c.bound.excess(v),
        exceedances: None,
    }
}

/// The output value whose excess over `bound` is `e` (for `abs_max`, the magnitude).
fn value_at_excess(bound: Bound, e: f64) -> f64 {
    match bound {
        Bound::Max(x) | Bound::AbsMax(x) => x + e,
        Bound::Min(x) => x - e,
    }
}
