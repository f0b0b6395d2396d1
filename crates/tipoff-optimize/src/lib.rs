//! # tipoff-optimize
//!
//! Design optimization for tipoff: which launcher to build. An optimization study
//! (`[study] design = "optimize"`, `studies/README.md`) states a problem -- design variables
//! between bounds, an objective, constraints, optionally under `[[uncertain]]` tolerances --
//! that `tipoff-study` checks into a `Plan`; [`optimize`] searches it, every design evaluated
//! through the study engine ([`tipoff_study::Session`]: records in `points.jsonl`, a killed
//! search resumed without repeating a launch, the same answers on 1 or N threads), and
//! writes `evaluations.csv` (every design tried) and `optimum.json` (the best feasible
//! design, its constraints' margins, the verification).
//!
//! - [`assess`]: a design from its launches' records (the rules for failed and
//!   out-of-regime launches, probabilities searched as quantiles);
//! - [`cobyla_search`]: the cheap method, COBYLA;
//! - `ego_search` (the cargo feature `ego`): the surrogate-based method, egobox-ego's EGO;
//! - [`random_search`]: the baseline, a Latin hypercube of the same number of designs;
//! - [`batch`]: several designs as one plan, their launches run together;
//! - [`log`] and [`optimum`]: the two files;
//! - [`verify`]: the optimum on a fresh, larger sample;
//! - [`search`]: the run that ties them.
//!
//! Failed, invalid and out-of-regime designs are infeasible, never optima.

pub mod assess;
pub mod batch;
pub mod cobyla_search;
#[cfg(feature = "ego")]
pub mod ego_search;
mod error;
pub mod log;
pub mod optimum;
pub mod random_search;
pub mod search;
pub mod verify;

pub use error::OptimizeError;
pub use search::{available, optimize, Report, FILES, UNAVAILABLE};
