//! Sampled designs: the distributions of uncertain inputs and the uniform points that drive
//! them, pure functions with no I/O (issue 11).
//!
//! A sample's value of parameter `j` is `distribution_j.quantile(u_ij)`, with `u_ij` in `(0, 1)`
//! from one of the designs of [`design`]: Monte Carlo ([`monte_carlo_u`]), Latin hypercube
//! ([`lhs_u`], [`LatinHypercube`]), Owen-scrambled Sobol' ([`sobol_u`]) or the Saltelli design
//! for Sobol' indices ([`saltelli_u`], analysed by [`crate::stats::sobol_indices()`]). Each `u_ij`
//! depends only on the seed, `i` and `j` (and `n` for the Latin hypercube), never on the
//! thread count or the order of work.
//!
//! ```
//! use sweep::sample::{monte_carlo_u, Distribution};
//!
//! let thrust = Distribution::normal(70_000.0, 1_750.0)?;
//! let x = thrust.quantile(monte_carlo_u(1, 0, 0));
//! assert!((60_000.0..80_000.0).contains(&x));
//! assert_eq!(x, thrust.quantile(monte_carlo_u(1, 0, 0)));
//! # Ok::<(), sweep::sample::DistributionError>(())
//! ```

pub mod design;
pub mod distribution;

pub use design::{
    lhs_u, monte_carlo_u, saltelli_row, saltelli_rows, saltelli_u, sobol_seed, sobol_u,
    LatinHypercube, SaltelliMatrix, SaltelliRow, SOBOL_MAX_DIMENSIONS, SOBOL_MAX_POINTS,
};
pub use distribution::{Distribution, DistributionError, MIN_TRUNCATED_MASS};
