//! # tipoff-study
//!
//! The study engine of tipoff: design-space exploration for the [`tipoff`] solver. Thousands of
//! launches over design grids and sampled designs, in parallel, resumable, with deterministic
//! tables and statistics files. The `sweep` binary is its command line (`sweep run | merge |
//! launch | check | plot`); this library is what it is made of, and what an optimizer, a
//! binding, the benchmarks and the tests call directly.
//!
//! ## Entry points
//!
//! - **Reading a study**: [`Plan::from_file`] / [`Plan::from_str`] parse a study file (TOML,
//!   `studies/README.md`) and check it into a [`Plan`]: every [`Point`] resolved to
//!   `tipoff::Params` and validated before anything runs.
//! - **Running a plan**: [`run()`] computes the points not already in the results directory's
//!   `points.jsonl` across a local rayon pool ([`RunOptions`]) and writes `table.csv`,
//!   `table.json`, the contour matrices and, for sampled designs, the statistics files;
//!   [`run_part`] runs one shard of a study or merges the shards' records ([`Part`],
//!   [`run::shard`]). Both return a [`RunReport`] (what was resumed, computed, counted:
//!   [`Totals`] of each [`Status`]).
//! - **The evaluator seam**: [`run_with`] runs the same engine (records, resume, threads,
//!   shards, tables) with the points evaluated by any [`Evaluate`] (an [`Evaluation`] per
//!   point, the evaluator's [`SolverId`] in the resume keys) instead of the solver
//!   ([`Solver`]); see [`evaluate`].
//! - **Searches**: an optimization study (`design = "optimize"`) checks into a [`Plan`] with
//!   its problem ([`study::Optimization`]); a search evaluates the designs it proposes
//!   ([`Plan::design`]) through a [`Session`] on the results directory (records, resume,
//!   threads as a run's). The search methods are the `tipoff-optimize` crate's.
//! - **Launch files**: [`launch`] reads a parameter file and writes one launch's history
//!   (`sweep launch`).
//! - **Errors**: [`StudyError`] (bad input, nothing ran) and [`RunError`] (a run that cannot
//!   proceed).
//!
//! The output catalogue a study selects its columns from is [`outputs::CATALOG`]; the point
//! records are [`record`]'s.
//!
//! ```
//! use std::path::Path;
//! use tipoff_study::Plan;
//!
//! let plan = Plan::from_str(
//!     r#"
//!     [base]
//!     model = "rigid_rigid"
//!     rigid = "true"
//!     [[axis]]
//!     param = "l_g"
//!     from = 6.0
//!     to = 10.0
//!     steps = 4
//!     "#,
//!     Path::new("example.toml"),
//! )?;
//! assert_eq!(plan.len(), 5);
//! assert_eq!(plan.points[1].params.l_g, 7.0);
//! # Ok::<(), tipoff_study::StudyError>(())
//! ```

pub mod alternatives;
pub mod atomic;
mod axis;
pub mod cell;
pub mod curves;
mod design;
mod digest;
pub mod error;
pub mod evaluate;
mod export;
pub mod input;
pub mod launch;
mod motor;
pub mod outputs;
mod overrides;
pub mod parameters;
pub mod record;
pub mod results;
pub mod run;
pub mod study;
mod table;
pub mod takeoff;
pub mod text;

pub use error::{RunError, StudyError};
pub use evaluate::{Evaluate, Evaluation, Solver};
pub use record::{solver_id, SolverId, Status, Totals};
pub use run::{run, run_part, run_with, Part, RunOptions, RunReport, Session, Stop};
pub use study::{Plan, Point, Sampling};
pub use table::quantity_unit;
