//! The one-step interface the phase driver (`solve.rs`) integrates a segment through, its
//! implementation for diffsol's solvers, and what our own integrators (`esdirk.rs`,
//! `rosenbrock.rs`) share in implementing it: the stop-time landing, the minimum step, the
//! trial step after a landing, and their cubic Hermite.
//!
//! A segment is integrated step by step: the driver takes each accepted step's end state
//! `(t, y, y')` for its Hermite dense output, scans it for events, samples the output grid,
//! and moves the stop time on. Two kinds of integrator do that: diffsol's (BDF, TR-BDF2,
//! ESDIRK34 and our tableaus through its SDIRK driver, wrapped in [`Diffsol`]) and our own
//! ESDIRK ([`crate::esdirk`]), which solves every stage with a Newton matrix formed at that
//! stage from the model's diagonal-plus-low-rank Jacobian.

use std::cell::RefCell;
use std::marker::PhantomData;

use diffsol::VectorCommon;
use diffsol::{
    NalgebraMat, NalgebraVec, OdeEquationsImplicit, OdeSolverMethod, OdeSolverStopReason,
};

use crate::output::Stats;

/// The smallest step of our integrators relative to `max(1, |t|)`: below it the step is a
/// failure.
pub(crate) const MIN_RELATIVE_STEP: f64 = 1e-14;

/// `t_stop` as the stop time of an integrator at `t`, or why it cannot be.
pub(crate) fn stop_after(t: f64, t_stop: f64) -> Result<f64, String> {
    if t_stop <= t {
        return Err(format!(
            "stop time {t_stop} s is not after the current time {t} s"
        ));
    }
    Ok(t_stop)
}

/// The attempt of a trial step `h` from `t` of our integrators: a step that would end within
/// 1 % of `h` of the stop ends at it (`true`). Fails below [`MIN_RELATIVE_STEP`].
pub(crate) fn landing(t: f64, h: f64, stop: Option<f64>) -> Result<(f64, bool), String> {
    let to_stop = stop.map(|stop| stop - t);
    let reaches = to_stop.is_some_and(|d| h * 1.01 >= d);
    let h = match (reaches, to_stop) {
        (true, Some(d)) => d,
        _ => h,
    };
    if h.abs() < MIN_RELATIVE_STEP * t.abs().max(1.0) {
        return Err(format!("step size {h:e} s too small at t = {t} s"));
    }
    Ok((h, reaches))
}

/// The next trial step after an accepted step `h` whose controller proposes `proposal`: a
/// step shortened to end at the stop (`reached`) grows no further than the `trial` step it
/// replaced.
pub(crate) fn next_trial(proposal: f64, reached: bool, trial: f64, h: f64) -> f64 {
    if reached {
        proposal.min(trial.max(h))
    } else {
        proposal
    }
}

/// The cubic Hermite weights `(h00, h10, h01, h11)` at the fraction `s` of a step.
pub(crate) fn hermite_weights(s: f64) -> [f64; 4] {
    let r = 1.0 - s;
    [
        (1.0 + 2.0 * s) * r * r,
        s * r * r,
        s * s * (3.0 - 2.0 * s),
        s * s * (s - 1.0),
    ]
}

/// The cubic Hermite of our integrators' last step, from `(t0, y0, y0')` to `(t1, y1, y1')`,
/// at `t` into `out` (`y1` itself for an empty step). The driver interpolates with its own
/// copy of diffsol's formula (module `grid`); this one serves [`Stepper::interpolate`].
pub(crate) fn hermite_between(
    (t0, y0, d0): (f64, &[f64], &[f64]),
    (t1, y1, d1): (f64, &[f64], &[f64]),
    t: f64,
    out: &mut [f64],
) {
    let n = y1.len();
    let h = t1 - t0;
    if h <= 0.0 {
        out.copy_from_slice(y1);
        return;
    }
    let [h00, h10, h01, h11] = hermite_weights((t - t0) / h);
    let (y0, d0, y1, d1) = (&y0[..n], &d0[..n], &y1[..n], &d1[..n]);
    let out = &mut out[..n];
    for x in 0..n {
        out[x] = h00 * y0[x] + h10 * h * d0[x] + h01 * y1[x] + h11 * h * d1[x];
    }
}

/// An integrator at the end of its last accepted step.
pub(crate) trait Stepper {
    /// The time reached, s.
    fn t(&self) -> f64;
    /// The next trial step, s.
    fn h(&self) -> f64;
    /// Set the next trial step, s.
    fn set_h(&mut self, h: f64);
    /// The state at [`Stepper::t`].
    fn y(&self) -> &[f64];
    /// Its time derivative (the right-hand side there).
    fn dy(&self) -> &[f64];
    /// Stop exactly at `t_stop` (a step that would pass it is shortened to end there).
    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), String>;
    /// One accepted step; true when it ended at the stop time (which is then cleared).
    fn step(&mut self) -> Result<bool, String>;
    /// The integrator's own dense output of the last step at `t`.
    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), String>;
    /// The work done so far (right-hand sides where the integrator counts them).
    fn stats(&self) -> Stats;
}

/// A diffsol solver as a [`Stepper`].
pub(crate) struct Diffsol<'a, Eqn, S> {
    solver: S,
    /// Room for one interpolated state.
    dense: RefCell<NalgebraVec<f64>>,
    eqn: PhantomData<&'a Eqn>,
}

impl<'a, Eqn, S> Diffsol<'a, Eqn, S>
where
    Eqn: OdeEquationsImplicit<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    pub(crate) fn new(solver: S) -> Self {
        let dense = RefCell::new(solver.state().y.clone());
        Self {
            solver,
            dense,
            eqn: PhantomData,
        }
    }
}

impl<'a, Eqn, S> Stepper for Diffsol<'a, Eqn, S>
where
    Eqn: OdeEquationsImplicit<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    fn t(&self) -> f64 {
        self.solver.state().t
    }

    fn h(&self) -> f64 {
        self.solver.state().h
    }

    fn set_h(&mut self, h: f64) {
        *self.solver.state_mut().h = h;
    }

    fn y(&self) -> &[f64] {
        self.solver.state().y.inner().as_slice()
    }

    fn dy(&self) -> &[f64] {
        self.solver.state().dy.inner().as_slice()
    }

    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), String> {
        self.solver.set_stop_time(t_stop).map_err(|e| e.to_string())
    }

    fn step(&mut self) -> Result<bool, String> {
        self.solver
            .step()
            .map(|r| matches!(r, OdeSolverStopReason::TstopReached))
            .map_err(|e| e.to_string())
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), String> {
        let mut dense = self.dense.borrow_mut();
        self.solver
            .interpolate_inplace(t, &mut dense)
            .map_err(|e| e.to_string())?;
        out.copy_from_slice(dense.inner().as_slice());
        Ok(())
    }

    fn stats(&self) -> Stats {
        let st = self.solver.get_statistics();
        Stats {
            steps: st.number_of_steps,
            error_test_failures: st.number_of_error_test_failures,
            newton_iterations: st.number_of_nonlinear_solver_iterations,
            newton_failures: st.number_of_nonlinear_solver_fails,
            linear_setups: st.number_of_linear_solver_setups,
            rhs_evals: 0,
        }
    }
}
