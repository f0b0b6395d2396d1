//! The one-step interface the phase driver (`solve.rs`) integrates a segment through, and its
//! implementation for diffsol's solvers.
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
