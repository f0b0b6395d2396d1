//! Study files: parsing, checking and expansion into a [`Plan`] of resolved launches.
//!
//! The format is documented in `studies/README.md`. In short:
//!
//! ```toml
//! [study]                      # optional
//! name = "guideway_length"     # default: the file stem; names results/<name>/
//! combine = "product"          # or "zip"; axes may also share a `group` to be zipped
//! max_points = 20000           # cap on the grid size (default 20000, at most 200000; 1000000 sharded)
//! on_invalid = "error"         # or "record": invalid points become rows with status "invalid"
//!
//! [base]                       # overrides of Params::default() (Table 1), any field
//! n_v = 10                     # and the presets `model`, `rigid`
//!
//! [[axis]]                     # a parameter, by index: from, to, steps (intervals) or points
//! param = "l_g"
//! from = 4.0
//! to = 12.0
//! steps = 80
//!
//! [[axis]]                     # a categorical axis of named parameter sets
//! name = "ei"
//! sets = [ { label = "EI01", e_v_i_v = 1.2e6, e_g_i_g = 1.2e7 }, ... ]
//!
//! [couplings]
//! r1_d = "follows_d"           # keep r_1 = r1_d / d of [base] as d varies (default "fixed")
//!
//! [outputs]
//! columns = ["theta_deg", "theta_dot_deg"]   # or "all"; default: outputs::DEFAULT_COLUMNS
//! matrices = ["theta_deg"]                   # two-dimensional studies; default: the columns
//! ```
//!
//! Resolution of a point: `Params::default()`, then `[base]`, then each axis's value in axis
//! order, then the couplings (`r1_d` follows `d`) and the derived ratio axes
//! (`rho_g A_g = m_v / (M_r L_g)`, `E_g I_g = E_v I_v / R_r`, computed from the point's own
//! `m_v`, `L_g`, `E_v I_v`). `zeta_F` and `d_R` are never pinned by a study unless it says so
//! explicitly: `zeta_f` is rejected everywhere (the solver derives `L_g - d - zeta_R`), and
//! `d_r`/`j` may not be fixed in `[base]` or a set while an axis varies what their defaults
//! follow (`d`, `l_v`; `rho_v_a_v`, `l_v`). No field is set by two axes (a set's fields count
//! as its axis's), and the name must name a results directory ([`name_rule_broken`]).
//!
//! # Modules
//!
//! Each file holds one part; none depends on this facade, and each only on the parts listed
//! above it:
//!
//! - `names`: the study's own name, the derived axes' names, reserved columns, `zeta_f`;
//!   `schema`: the serde types of the file; `grid`: [`Axis`], [`Dim`] and their text;
//!   `sampled`: [`Sampling`] and its rows; `check`: the `Builder` every check is a method of.
//! - `plan`: [`Plan`] and [`Point`]; `caps`: the caps on the number of points.
//! - The checks of the file's parts: `ranges` and `axes` (one `[[axis]]`), `dims` (product,
//!   zip, groups), `columns` (`[outputs]`), `design` (`[[uncertain]]`), `limits`
//!   (`[limits]`), `conflicts` (what no two parts may set), `invalid` (`on_invalid`).
//! - `optimization`: an optimization's problem ([`Optimization`]: `[[variable]]`,
//!   `[objective]`, `[[constraint]]`) and its checks.
//! - `expand`: every point resolved, and the plan's hashes.
//! - `search`: an optimization study as a plan (its variables as axes of their bounds) and
//!   the plan of one design a search proposes ([`Plan::design`]).
//! - `build`: [`Plan::from_file`], [`Plan::from_str`]: the file read, the checks in the order
//!   the errors are reported, the expansion.

mod axes;
mod build;
mod caps;
mod check;
mod columns;
mod conflicts;
mod design;
mod dims;
mod expand;
mod grid;
mod invalid;
mod limits;
mod names;
pub mod optimization;
mod plan;
mod ranges;
pub mod sampled;
mod schema;
mod search;
#[cfg(test)]
mod testing;

pub use caps::{DEFAULT_MAX_POINTS, HARD_MAX_POINTS, SHARDED_MAX_POINTS};
pub use grid::{Axis, AxisKind, AxisValue, Dim};
pub use names::{name_rule_broken, results_dir, MASS_RATIO, MAX_NAME_BYTES, RIGIDITY_RATIO};
pub use optimization::{
    allowed_exceedances, min_samples, Bound, Constraint, Objective, Optimization, Quantity, Sense,
    Statistic, Variable, DESIGN_QUANTITIES, METHODS, OPTIMIZE, PROBABILITY_CONFIDENCE,
};
pub use plan::{Plan, Point};
pub use sampled::{DesignKind, Limit, Sampling, Target, Uncertain};
pub use schema::{Combine, Couplings, OnInvalid, R1Coupling, StiffnessCoupling};
