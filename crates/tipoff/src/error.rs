//! Typed errors of the solver: bad parameters and integration failures.
//!
//! Every variant carries the numbers a user needs to act on it: the offending field and value
//! and the rule it breaks, or the time, step size and phase where the integrator gave up.

use crate::output::{Phase, Sample, Summary};
use crate::regime::Violation;

/// A parameter set that breaks a rule of the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{field}` = {value}: {rule}")]
pub struct ParamError {
    /// Name of the offending field as spelled in [`crate::Params`] (dotted for nested fields,
    /// e.g. `solver.rtol`).
    pub field: &'static str,
    /// The offending value, as given.
    pub value: String,
    /// The rule it breaks, in words.
    pub rule: String,
}

impl ParamError {
    pub(crate) fn new(field: &'static str, value: impl ToString, rule: impl Into<String>) -> Self {
        Self {
            field,
            value: value.to_string(),
            rule: rule.into(),
        }
    }
}

/// Why a launch could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The parameters are invalid (checked before any work starts).
    #[error(transparent)]
    Param(#[from] ParamError),

    /// The static initial equilibrium (Sec. 2.2, last paragraph) could not be found.
    #[error("static initial equilibrium did not converge after {iterations} iterations (last pitch correction {last_correction:e} rad)")]
    Equilibrium {
        /// Fixed-point iterations performed.
        iterations: usize,
        /// Size of the last pitch-angle update (rad).
        last_correction: f64,
    },

    /// The contact multipliers could not be solved for: the constraint matrix is singular.
    #[error("singular contact matrix at t = {t} s in the {phase} phase")]
    SingularContact {
        /// Time (s).
        t: f64,
        /// Phase of the launch.
        phase: Phase,
    },

    /// The integrator failed (step-size collapse, Newton failure, error-test failures).
    #[error("integration failed at t = {t} s (step size {h:e} s, {steps} steps) in the {phase} phase: {reason}")]
    Integration {
        /// Time reached (s).
        t: f64,
        /// Last step size (s).
        h: f64,
        /// Steps taken in this phase.
        steps: usize,
        /// Phase of the launch.
        phase: Phase,
        /// The integrator's own message.
        reason: String,
    },

    /// The step budget of a phase ran out before the phase ended.
    #[error("step budget of {max_steps} exhausted at t = {t} s (step size {h:e} s) in the {phase} phase; the problem is stiffer than the chosen method handles (see SolverOptions::method)")]
    StepBudget {
        /// Time reached (s).
        t: f64,
        /// Last step size (s).
        h: f64,
        /// The budget (`solver.max_steps`).
        max_steps: usize,
        /// Phase of the launch.
        phase: Phase,
    },

    /// The state became non-finite.
    #[error("state became non-finite at t = {t} s in the {phase} phase")]
    NonFinite {
        /// Time (s).
        t: f64,
        /// Phase of the launch.
        phase: Phase,
    },

    /// The launch left the model's validity regime ([`crate::Regime`]): whatever it computed
    /// is not a result. The values computed anyway are inside, for a look.
    #[error("{0}")]
    OutOfRegime(Box<OutOfRegime>),
}

impl SolveError {
    /// The regime violation, if the launch left the model's validity regime.
    pub fn out_of_regime(&self) -> Option<&OutOfRegime> {
        match self {
            SolveError::OutOfRegime(o) => Some(o),
            _ => None,
        }
    }
}

/// A launch outside the model's validity regime: the first limit it broke and what it
/// computed anyway (never to be used as a result).
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRegime {
    /// The first (earliest) violation; among simultaneous ones, the largest excess.
    pub violation: Violation,
    /// The summary, if the launch went on to `t_R` after leaving the regime; `None` if it
    /// stopped first (a static equilibrium outside the regime is not integrated) or failed.
    pub summary: Option<Summary>,
    /// The samples [`crate::simulate`] recorded (empty from [`crate::takeoff`]).
    pub history: Vec<Sample>,
    /// The error that ended the launch after it left the regime, if one did.
    pub then: Option<Box<SolveError>>,
}

impl std::fmt::Display for OutOfRegime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "out of regime: {}", self.violation)?;
        if let Some(e) = &self.then {
            write!(f, "; the launch then failed: {e}")?;
        }
        Ok(())
    }
}
