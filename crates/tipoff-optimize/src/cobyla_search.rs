//! The cheap method: COBYLA (Powell's Constrained Optimization BY Linear Approximations, the
//! `cobyla` crate's translation of NLopt 2.7.1), for cheap deterministic problems (one launch
//! per design, milliseconds each) and smooth statistics of common random numbers.
//!
//! Local and derivative-free: from the start design ([base]'s values of the variables, or the
//! middle of the box) it builds linear models of the objective and of each constraint on a
//! simplex of k + 1 designs, and shrinks the simplex from a quarter of each variable's range
//! to 1e-4 of it. It evaluates one design at a time (`batch` does not apply; the inner samples
//! of a design run in parallel). Each variable is searched on [0, 1] (its range, or its
//! logarithm's); the objective is scaled to that of the start design (a variable: its unit
//! coordinate), each constraint's excess to its limit (1 for a zero limit), searched
//! [`CONSTRAINT_MARGIN`] inside it. A design that cannot be assessed is infeasible by 10
//! limits, and its objective the worst seen (unless the objective is a variable: then the
//! variable, known without a launch). A problem without constraints is searched with one:
//! that the design can be assessed (0 when it can, violated by 10 limits when not), or its
//! search would see the designs it cannot launch as feasible and converge onto them.

use std::cell::RefCell;

use cobyla::{minimize, Func, RhoBeg, StopTols, SuccessStatus};
use tipoff_study::study::{Optimization, Quantity, Sense};

use crate::assess::Assessed;
use crate::error::OptimizeError;

/// The simplex's first size, in units of each variable's range.
pub const RHO_BEGIN: f64 = 0.25;
/// The simplex's last size (the stop), in units of each variable's range.
pub const RHO_END: f64 = 1e-4;
/// The normalised violation of a design that cannot be assessed.
const UNASSESSED: f64 = 10.0;
/// The margin COBYLA keeps inside each constraint, in units of its limit: its iterates
/// converge onto a constraint's boundary from either side, and the last ones, from outside,
/// would leave the best *feasible* design where the search last crossed into the region
/// (measured on robust_launcher: 0.1 m of guideway short of the boundary). Searched 0.1 %
/// inside (0.03 deg/s of a 30 deg/s limit), they end inside.
pub const CONSTRAINT_MARGIN: f64 = 1e-3;

/// What a search evaluates: a design by its variables' values, assessed.
pub type Evaluator<'e> = dyn FnMut(&[f64]) -> Result<Assessed, OptimizeError> + 'e;

/// Search problem `o` with COBYLA, evaluating designs with `eval`; the reason it stopped.
pub fn search(o: &Optimization, eval: &mut Evaluator<'_>) -> Result<String, OptimizeError> {
    let state = RefCell::new(State {
        eval,
        error: None,
        last: None,
        scale: None,
        worst: f64::NEG_INFINITY,
    });
    let start: Vec<f64> = o.variables.iter().map(|v| v.start_unit()).collect();
    let bounds = vec![(0.0, 1.0); o.variables.len()];
    let st = &state;
    let objective = |u: &[f64], _: &mut ()| st.borrow_mut().objective(o, u);
    type Constraint<'c> = Box<dyn Fn(&[f64], &mut ()) -> f64 + 'c>;
    let mut constraints: Vec<Constraint<'_>> = (0..o.constraints.len())
        .map(|j| -> Constraint<'_> {
            Box::new(move |u: &[f64], _: &mut ()| st.borrow_mut().constraint(o, u, j))
        })
        .collect();
    if constraints.is_empty() {
        // No constraint carries the violation of a design that cannot be assessed: one that
        // does, met by every design that can (module docs).
        constraints.push(Box::new(|u: &[f64], _: &mut ()| {
            st.borrow_mut().assessed(o, u)
        }));
    }
    let cons: Vec<&dyn Func<()>> = constraints.iter().map(|c| c as &dyn Func<()>).collect();
    let stop = StopTols {
        xtol_abs: vec![RHO_END; o.variables.len()],
        ..StopTols::default()
    };
    let outcome = minimize(
        objective,
        &start,
        &bounds,
        &cons,
        (),
        o.max_evaluations,
        RhoBeg::All(RHO_BEGIN),
        Some(stop),
    );
    if let Some(e) = state.borrow_mut().error.take() {
        return Err(e);
    }
    Ok(match outcome {
        Ok((SuccessStatus::XtolReached, ..)) => {
            format!("converged: the simplex shrank to {RHO_END:e} of each variable's range")
        }
        Ok((SuccessStatus::MaxEvalReached, ..)) => "max_evaluations reached".to_string(),
        Ok((s, ..)) => format!("cobyla stopped: {s:?}"),
        Err((s, ..)) => format!("cobyla gave up: {s:?}"),
    })
}

/// The search's view of the evaluations.
struct State<'a, 'e> {
    eval: &'a mut Evaluator<'e>,
    /// The first error: every later call returns at once, and the search reports it.
    error: Option<OptimizeError>,
    /// The last design assessed, by its unit coordinates (COBYLA asks the constraints at the
    /// design it just asked the objective of).
    last: Option<(Vec<f64>, Assessed)>,
    /// The objective's scale (the start design's, when finite and not zero).
    scale: Option<f64>,
    /// The worst scaled objective seen, for designs without one.
    worst: f64,
}

impl State<'_, '_> {
    /// The assessment at unit coordinates `u`, if it could be evaluated.
    fn at(&mut self, o: &Optimization, u: &[f64]) -> Option<&Assessed> {
        if self.error.is_some() {
            return None;
        }
        if self.last.as_ref().is_none_or(|(v, _)| v != u) {
            let values: Vec<f64> = o
                .variables
                .iter()
                .zip(u)
                .map(|(v, &x)| v.from_unit(x))
                .collect();
            match (self.eval)(&values) {
                Ok(a) => self.last = Some((u.to_vec(), a)),
                Err(e) => {
                    self.error = Some(e);
                    return None;
                }
            }
        }
        self.last.as_ref().map(|(_, a)| a)
    }

    /// The scaled objective at `u` (minimised).
    fn objective(&mut self, o: &Optimization, u: &[f64]) -> f64 {
        let sign = match o.objective.sense {
            Sense::Minimize => 1.0,
            Sense::Maximize => -1.0,
        };
        let raw = match (o.objective.quantity, self.at(o, u)) {
            (_, None) => return 0.0,
            (Quantity::Variable(i), Some(_)) => return sign * u[i],
            (Quantity::Output(_) | Quantity::Design(_), Some(a)) => a.objective,
        };
        if !raw.is_finite() {
            return if self.worst.is_finite() {
                self.worst
            } else {
                1.0
            };
        }
        let scale = *self
            .scale
            .get_or_insert(if raw != 0.0 { raw.abs() } else { 1.0 });
        let f = sign * raw / scale;
        self.worst = self.worst.max(f);
        f
    }

    /// Whether the design at `u` could be assessed, as a constraint COBYLA's way: 0 (met) if
    /// it could, violated by [`UNASSESSED`] limits if not. Searched in place of the study's
    /// constraints when it has none, so that such a design is infeasible there too.
    fn assessed(&mut self, o: &Optimization, u: &[f64]) -> f64 {
        match self.at(o, u) {
            Some(a) if a.reason.is_some() => -UNASSESSED,
            _ => 0.0,
        }
    }

    /// Constraint `j` at `u`, COBYLA's way: `>= 0` within.
    fn constraint(&mut self, o: &Optimization, u: &[f64], j: usize) -> f64 {
        let c = &o.constraints[j];
        let scale = match c.bound.limit().abs() {
            0.0 => 1.0,
            l => l,
        };
        match self.at(o, u) {
            None => 0.0,
            Some(a) => {
                let e = a.constraints[j].excess;
                match e.is_finite() && a.reason.is_none() {
                    true => (-e / scale).max(-UNASSESSED) - CONSTRAINT_MARGIN,
                    false => -UNASSESSED,
                }
            }
        }
    }
}
