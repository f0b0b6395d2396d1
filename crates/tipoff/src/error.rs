//! Typed errors of the solver: bad parameters and integration failures.
//!
//! Every variant carries the numbers a user needs to act on it: the offending field and value
//! and the rule it breaks, or the time, step size and phase where the integrator gave up.
//! [`ParamError`] lives in a leaf module below the regime (which validates its limits with it)
//! and is re-exported here.

use crate::output::{Phase, Sample, Shoe, Summary};
pub use crate::param_error::ParamError;
use crate::regime::Violation;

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

    /// Resting shoes ([`crate::ShoeKind::Resting`]) on a design whose static initial
    /// equilibrium (Sec. 2.2) needs a resting shoe to pull the vehicle onto the guideway: the
    /// vehicle does not rest on its shoes, and the launch has no initial state.
    #[error("the vehicle does not rest on its shoes: the static equilibrium needs the resting {shoe} shoe to pull it onto the guideway with {pull} N, which a resting shoe cannot (make that shoe captive, or put the centre of gravity further between the shoes)")]
    NotAtRest {
        /// The shoe.
        shoe: Shoe,
        /// The pull it would have to exert, N (> 0).
        pull: f64,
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
    #[error("step budget solver.max_steps = {max_steps} exhausted at t = {t} s in the {phase} phase, which ends at t = {t_end} s; the last step was {h:e} s, so about {remaining:.0} more steps of that size were needed{hint}", remaining = (t_end - t) / h, hint = budget_hint(*h, *t_end, *t))]
    StepBudget {
        /// Time reached (s).
        t: f64,
        /// Last step size (s).
        h: f64,
        /// The budget (`solver.max_steps`).
        max_steps: usize,
        /// Phase of the launch.
        phase: Phase,
        /// End of the phase (s): `t_F` or `t_R`.
        t_end: f64,
    },

    /// More contact events (lift-offs and impacts of resting shoes) than
    /// `solver.max_events` allows: the shoes chatter faster than the chattering speed
    /// `solver.chatter_speed` closes them, or the launch really has that many.
    #[error("contact events exceed solver.max_events = {max_events} at t = {t} s in the {phase} phase (the last: {last}); raise solver.max_events or solver.chatter_speed")]
    TooManyEvents {
        /// Time of the event one past the cap (s).
        t: f64,
        /// The cap (`solver.max_events`).
        max_events: usize,
        /// Phase of the launch.
        phase: Phase,
        /// The last event, in words.
        last: String,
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

/// What a step budget running out says: a budget too small for a normal launch, or a step
/// size that collapsed (the integrator cannot follow the problem at that tolerance).
fn budget_hint(h: f64, t_end: f64, t: f64) -> &'static str {
    // A normal launch covers its phase in well under 10 000 steps (< 6 000 measured,
    // SolverOptions::max_steps): more than a million at the last step size is a collapse.
    if (t_end - t) / h > 1e6 {
        " (the step size collapsed: the integrator cannot follow the problem at this \
         tolerance; see SolverOptions::method)"
    } else {
        " (raise solver.max_steps; the default 50000 covers every normal launch)"
    }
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
        match (&self.then, self.violation.at) {
            (Some(e), crate::regime::Instant::StaticEquilibrium) => write!(f, "; {e}")?,
            (Some(e), _) => write!(f, "; the launch then failed: {e}")?,
            (None, _) => {}
        }
        Ok(())
    }
}
