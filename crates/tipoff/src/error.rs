//! Typed errors of the solver: bad parameters and integration failures.
//!
//! Every variant carries the numbers a user needs to act on it: the offending field and value
//! and the rule it breaks, or the time, step size and phase where the integrator gave up.

use crate::output::{Phase, Sample, Shoe, Summary};
use crate::regime::Violation;

/// A parameter set that breaks a rule of the model.
///
/// Numbers, in `value` and in `rule`, are written in shortest round-trip form (the fewest
/// digits that parse back to the same `f64`; plain for `1e-5 <= |x| < 1e16`, else with an
/// exponent): `1e308`, not its 309 digits.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{field}` = {value}: {rule}")]
pub struct ParamError {
    /// Name of the offending field as spelled in [`crate::Params`] (dotted for nested fields,
    /// e.g. `solver.rtol`).
    pub field: &'static str,
    /// The offending value, as given (a number in shortest round-trip form: parsing it gives
    /// the value back bit for bit).
    pub value: String,
    /// The rule it breaks, in words.
    pub rule: String,
}

impl ParamError {
    pub(crate) fn new(field: &'static str, value: impl Shown, rule: impl Into<String>) -> Self {
        Self {
            field,
            value: value.shown(),
            rule: rule.into(),
        }
    }
}

/// A value a [`ParamError`] can carry: `f64` through [`Num`], integers as they are.
pub(crate) trait Shown {
    /// The value as the error shows it.
    fn shown(self) -> String;
}

impl Shown for f64 {
    fn shown(self) -> String {
        Num(self).to_string()
    }
}

impl Shown for usize {
    fn shown(self) -> String {
        self.to_string()
    }
}

/// An `f64` written as the messages of [`ParamError`] write numbers: the shortest digits that
/// parse back to the same bits (Ryu), in plain decimal for `1e-5 <= |x| < 1e16` and with an
/// exponent otherwise (`1e308`, `5e-324`, `1.2e-14`), without a trailing `.0` (`4`, not
/// `4.0`: integers read as `Display` writes them); `NaN`, `inf`, `-inf` as `Display` does.
/// Rust's `Display` for `f64` never uses an exponent, so it writes 1e308 with 309 digits.
pub(crate) struct Num(pub(crate) f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        let mut buf = ryu::Buffer::new();
        let s = buf.format_finite(x);
        f.write_str(s.strip_suffix(".0").unwrap_or(s))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Expected strings: the shortest decimal that rounds to the value (the literal itself
    /// for these, by construction of f64 literals), placed by the rule of [`Num`].
    #[test]
    fn numbers_are_shortest_round_trip() {
        for (x, expected) in [
            (1e308, "1e308"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (-1e300, "-1e300"),
            (1e-14, "1e-14"),
            (1.2e-14, "1.2e-14"),
            // The plain-decimal range 1e-5 <= |x| < 1e16, both ends.
            (1e-5, "0.00001"),
            (9.99e-6, "9.99e-6"),
            (1e16, "1e16"),
            (9999999999999998.0, "9999999999999998"),
            (1.2e15, "1200000000000000"),
            // Integers without ".0", as Display writes them.
            (4.0, "4"),
            (-1.0, "-1"),
            (0.0, "0"),
            (-0.0, "-0"),
            (15000.0, "15000"),
            (0.1, "0.1"),
            (0.1 + 0.2, "0.30000000000000004"),
            (-2.3505123456789, "-2.3505123456789"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(Num(x).to_string(), expected, "Num({x:e})");
        }
    }

    /// Every written number parses back to the same bits, over values spread across the whole
    /// range (powers of ten times a few mantissas, and the neighbours of each).
    #[test]
    fn numbers_round_trip() {
        for e in -324..=308 {
            for m in [1.0, 1.5, 2.5, 3.7, 9.999_999_999_999_999] {
                let x: f64 = format!("{m}e{e}").parse().unwrap();
                let next = f64::from_bits(x.to_bits() + 1);
                for y in [x, next, -x].into_iter().filter(|y| y.is_finite()) {
                    let s = Num(y).to_string();
                    let back: f64 = s.parse().unwrap();
                    assert_eq!(back.to_bits(), y.to_bits(), "{y:e} written as {s}");
                    // At most 17 significant digits and 4 zeros after the point (1e-5 plain).
                    assert!(s.len() <= 24, "{y:e} written as {s} ({} chars)", s.len());
                }
            }
        }
    }

    #[test]
    fn error_values() {
        let e = ParamError::new("xi_v", 1e308, "a damping ratio must lie in [0, 1)");
        assert_eq!(e.value, "1e308");
        assert_eq!(
            e.to_string(),
            "invalid parameter `xi_v` = 1e308: a damping ratio must lie in [0, 1)"
        );
        assert_eq!(ParamError::new("n_v", 201_usize, "r").value, "201");
    }
}
