//! The surrogate-based method: EGO (Efficient Global Optimization, Jones, Schonlau & Welch
//! 1998) by egobox-ego, for expensive evaluations (a launch of seconds, or a design of many
//! inner samples): Kriging surrogates of the objective and of each constraint, fitted to
//! every design evaluated so far, choose the next designs (the expected improvement's
//! logarithm where the constraints' surrogates hold). Global: it starts from a Latin
//! hypercube over the whole box, not from one design.
//!
//! - The box: each continuous variable is searched on [0, 1] (its range, or its logarithm's:
//!   `Variable::from_unit`, as COBYLA's); an integer variable is egobox's integer variable
//!   on its integer range (continuous relaxation; for `scale = "log"` the surrogate sees the
//!   integers on a linear scale).
//! - The budget: `max_evaluations` designs at most, an initial design of experiments of
//!   `max(k + 1, 5)` designs (k variables; egobox's default size) and then iterations of
//!   `batch` designs (egobox's q-points, the kriging believer), the remainder of
//!   `max_evaluations - doe` over the batches added to the initial design. egobox may stop
//!   earlier (a proposal too close to a design it has).
//! - Batches: each iteration's designs (and the whole initial design) are evaluated in one
//!   call, so all their launches run together on the session's threads.
//! - Scaling as COBYLA's: the objective to that of the first design (a variable: its unit
//!   coordinate), each constraint's excess to its limit (1 for a zero limit), egobox's
//!   `c <= 0` within; a design that cannot be assessed is infeasible by 10 limits, and its
//!   objective the worst seen.
//! - `[study] seed` is egobox's seed: its designs, hence the records, depend on nothing else
//!   (its parallel loops reduce in order, so the thread count does not matter).
//! - An engine error stops the search and is returned; egobox's Ctrl-C handler (installed
//!   by its first run in a process) ends the search after the current iteration, returned
//!   as [`OptimizeError::Interrupted`].

use std::cell::RefCell;

use egobox_ego::{
    EgorBuilder, EgorConfig, OptimResult, RuntimeFlags, TerminationReason, TerminationStatus, XType,
};
use ndarray::{Array1, Array2, ArrayView1, ArrayView2};
use tipoff_study::study::{Optimization, Quantity, Sense, Variable};

use crate::assess::Assessed;
use crate::batch::BatchEvaluator;
use crate::error::OptimizeError;

/// The smallest initial design (egobox's default size is `max(k + 1, 5)`).
pub const MIN_DOE: usize = 5;
/// The normalised violation of a design that cannot be assessed.
const UNASSESSED: f64 = 10.0;

/// How `max_evaluations` is spent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The initial design's size.
    pub doe: usize,
    /// The iterations after it, `batch` designs each.
    pub iterations: usize,
}

impl Budget {
    /// The budget of `max_evaluations` designs for `k` variables and `batch` designs per
    /// iteration ([module docs](self)): `doe + iterations * batch == max_evaluations`.
    pub fn of(max_evaluations: usize, k: usize, batch: usize) -> Budget {
        let base = (k + 1).max(MIN_DOE).min(max_evaluations);
        let iterations = (max_evaluations - base) / batch.max(1);
        Budget {
            doe: max_evaluations - iterations * batch.max(1),
            iterations,
        }
    }
}

/// Search problem `o` with EGO, evaluating designs with `eval`; the reason it stopped.
pub fn search(o: &Optimization, eval: &mut BatchEvaluator<'_>) -> Result<String, OptimizeError> {
    let budget = Budget::of(o.max_evaluations, o.variables.len(), o.batch);
    let state = RefCell::new(State {
        eval,
        error: None,
        scale: None,
        worst: f64::NEG_INFINITY,
    });
    let st = &state;
    let objective = move |x: &ArrayView2<f64>| st.borrow_mut().rows(o, x);
    let configure = |c: EgorConfig| {
        c.n_doe(budget.doe)
            .max_iters(budget.iterations)
            .n_cstr(o.constraints.len())
            .cstr_tol(Array1::zeros(o.constraints.len()))
            .configure_qei(|q| q.batch(o.batch))
            .seed(o.seed)
            .stop_on_error(true)
            .runtime_flags(RuntimeFlags::none())
    };
    let builder = EgorBuilder::optimize(objective).configure(configure);
    let outcome = if o.variables.iter().any(|v| v.integer) {
        let xtypes: Vec<XType> = o.variables.iter().map(xtype).collect();
        builder
            .min_within_mixint_space(&xtypes)
            .and_then(|e| e.run())
    } else {
        let k = o.variables.len();
        let unit = Array2::from_shape_fn((k, 2), |(_, j)| j as f64);
        builder.min_within(&unit).and_then(|e| e.run())
    };
    if let Some(e) = state.borrow_mut().error.take() {
        return Err(e);
    }
    let result = outcome.map_err(|e| OptimizeError::Ego {
        message: e.to_string(),
    })?;
    stopped(&result, budget, o.batch)
}

/// Why egobox stopped, or the interruption.
fn stopped(r: &OptimResult<f64>, budget: Budget, batch: usize) -> Result<String, OptimizeError> {
    let n = r.x_doe.nrows();
    Ok(match r.state.get_termination_status() {
        TerminationStatus::Terminated(TerminationReason::MaxItersReached) => format!(
            "max_evaluations reached: {} initial designs and {} iterations of {batch}",
            budget.doe, budget.iterations
        ),
        TerminationStatus::Terminated(TerminationReason::SolverConverged) => {
            format!("converged: egobox proposed no new design after {n}")
        }
        TerminationStatus::Terminated(TerminationReason::Interrupt) => {
            return Err(OptimizeError::Interrupted { evaluations: n })
        }
        s => format!("egobox stopped: {s}"),
    })
}

/// A variable as egobox's: an integer range, or [0, 1].
fn xtype(v: &Variable) -> XType {
    match v.integer {
        true => XType::Int(v.low.ceil() as i32, v.high.floor() as i32),
        false => XType::Float(0.0, 1.0),
    }
}

/// The design at egobox's point `x` (each variable's value).
fn values(o: &Optimization, x: ArrayView1<'_, f64>) -> Vec<f64> {
    o.variables
        .iter()
        .zip(x)
        .map(|(v, &u)| match v.integer {
            true => u.round().clamp(v.low.ceil(), v.high.floor()),
            false => v.from_unit(u),
        })
        .collect()
}

/// The search's view of the evaluations.
struct State<'a, 'e> {
    eval: &'a mut BatchEvaluator<'e>,
    /// The engine's error: the search stops, and reports it.
    error: Option<OptimizeError>,
    /// The objective's scale (the first finite one's magnitude, 1 for zero).
    scale: Option<f64>,
    /// The worst scaled objective seen, for designs without one.
    worst: f64,
}

impl State<'_, '_> {
    /// egobox's rows `[objective, constraint...]` at its points `x` (one design a row),
    /// evaluated together.
    fn rows(&mut self, o: &Optimization, x: &ArrayView2<f64>) -> Result<Array2<f64>, String> {
        if let Some(e) = &self.error {
            return Err(e.to_string());
        }
        let designs: Vec<Vec<f64>> = x.rows().into_iter().map(|r| values(o, r)).collect();
        let assessed = match (self.eval)(&designs) {
            Ok(a) => a,
            Err(e) => {
                let m = e.to_string();
                self.error = Some(e);
                return Err(m);
            }
        };
        let f: Vec<Option<f64>> = assessed.iter().map(|a| self.objective(o, a)).collect();
        let m = 1 + o.constraints.len();
        let mut y = Array2::zeros((designs.len(), m));
        for (i, a) in assessed.iter().enumerate() {
            y[(i, 0)] = f[i].unwrap_or(if self.worst.is_finite() {
                self.worst
            } else {
                1.0
            });
            for j in 0..o.constraints.len() {
                y[(i, 1 + j)] = constraint(o, a, j);
            }
        }
        Ok(y)
    }

    /// The scaled objective of `a` (minimised), if it has one.
    fn objective(&mut self, o: &Optimization, a: &Assessed) -> Option<f64> {
        let sign = match o.objective.sense {
            Sense::Minimize => 1.0,
            Sense::Maximize => -1.0,
        };
        if let Quantity::Variable(i) = o.objective.quantity {
            return Some(sign * o.variables[i].to_unit(a.values[i]));
        }
        if !a.objective.is_finite() {
            return None;
        }
        let raw = a.objective;
        let scale = *self
            .scale
            .get_or_insert(if raw != 0.0 { raw.abs() } else { 1.0 });
        let f = sign * raw / scale;
        self.worst = self.worst.max(f);
        Some(f)
    }
}

/// Constraint `j` of `a`, egobox's way: `<= 0` within, in limits.
fn constraint(o: &Optimization, a: &Assessed, j: usize) -> f64 {
    let scale = match o.constraints[j].bound.limit().abs() {
        0.0 => 1.0,
        l => l,
    };
    let e = a.constraints[j].excess;
    match e.is_finite() && a.reason.is_none() {
        true => (e / scale).min(UNASSESSED),
        false => UNASSESSED,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_is_spent_exactly_the_initial_design_taking_the_remainder() {
        // 60 designs, 1 variable, batches of 2: 5 + 27 x 2 = 59, the 60th in the DOE.
        assert_eq!(
            Budget::of(60, 1, 2),
            Budget {
                doe: 6,
                iterations: 27
            }
        );
        // 8 variables: k + 1 = 9 initial designs; 40 - 9 = 31 = 7 x 4 + 3.
        assert_eq!(
            Budget::of(40, 8, 4),
            Budget {
                doe: 12,
                iterations: 7
            }
        );
        // Fewer than the initial design: the initial design only.
        assert_eq!(
            Budget::of(3, 1, 1),
            Budget {
                doe: 3,
                iterations: 0
            }
        );
        for (n, k, q) in [(100, 2, 1), (61, 3, 7), (2, 4, 64)] {
            let b = Budget::of(n, k, q);
            assert_eq!(b.doe + b.iterations * q, n, "{n} {k} {q}");
        }
    }
}
