//! What the tests of the study modules share: a study given as text, planned, and the key
//! and reason of its refusal.

use std::path::Path;

use super::Plan;
use crate::error::StudyError;

/// Plan a study given as text, as the file `studies/test.toml` (its name: `test`).
pub(super) fn plan(text: &str) -> Result<Plan, StudyError> {
    Plan::from_str(text, Path::new("studies/test.toml"))
}

/// The key and reason of a [`StudyError::Key`].
pub(super) fn key_of(e: StudyError) -> (String, String) {
    match e {
        StudyError::Key { key, reason, .. } => (key, reason),
        other => panic!("expected a key error, got {other:?}"),
    }
}

/// The key and reason of a refused study.
pub(super) fn refused(text: &str) -> (String, String) {
    match plan(text) {
        Err(StudyError::Key { key, reason, .. }) => (key, reason),
        Err(e) => panic!("not a key error: {e}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

/// A Monte Carlo design of 6 samples.
pub(super) const MC: &str = "[study]\ndesign = \"monte_carlo\"\nsamples = 6\n";

/// [`MC`] with one `[[uncertain]]` quantity.
pub(super) fn mc(uncertain: &str) -> String {
    format!("{MC}[[uncertain]]\n{uncertain}\n")
}

/// The `p_max` of every point.
pub(super) fn p_max(plan: &Plan) -> Vec<f64> {
    plan.points.iter().map(|p| p.params.p_max).collect()
}
