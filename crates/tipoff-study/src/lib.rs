//! # sweep
//!
//! Design-space exploration for the [`tipoff`] solver: thousands of launches over design
//! grids, in parallel, resumable, with deterministic tables, and their figures. The `sweep`
//! binary is the user interface (`sweep run | merge | launch | check | plot`); this library is what it is made of, and what the
//! benchmark and tests drive directly.
//!
//! Pipeline: a study file (TOML, `studies/README.md`) is parsed and checked into a
//! [`Plan`] (every point resolved to `tipoff::Params` and validated before anything runs),
//! [`run::run`] computes the points not already in `points.jsonl` across a local rayon pool
//! and writes `table.csv`, `table.json` and the contour matrices; [`plot::plot_dir`] draws them
//! (and launch histories) as SVG and PNG. [`run::run_part`] runs one shard of a study (its
//! own record file, no tables) or merges the shards' records into the same tables
//! ([`run::shard`]).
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

pub mod axis;
pub mod digest;
pub mod error;
pub mod export;
pub mod launch;
pub mod motor;
pub mod outputs;
pub mod overrides;
pub mod record;
pub mod results;
pub mod run;
pub mod study;
pub mod table;
pub mod takeoff;
pub mod text;

pub use error::{RunError, StudyError};
pub use run::{run, RunOptions, RunReport};
pub use study::{Plan, Sampling};
