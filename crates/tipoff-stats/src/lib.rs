//! # tipoff-stats
//!
//! The sampling and statistics of tipoff's sampled studies: pure functions with no I/O, and no
//! knowledge of the solver or of study files.
//!
//! - Designs ([`design`]): a sample's value of parameter `j` is `distribution_j.quantile(u_ij)`,
//!   with `u_ij` in `(0, 1)` from Monte Carlo ([`monte_carlo_u`]: ChaCha8 streams), a Latin
//!   hypercube ([`lhs_u`], [`LatinHypercube`]), Owen-scrambled Sobol' points ([`sobol_u`]) or
//!   the Saltelli design for Sobol' indices ([`saltelli_u`]). Each `u_ij` depends only on the
//!   seed, `i` and `j` (and `n` for the Latin hypercube), never on the thread count or the
//!   order of work.
//! - Distributions ([`distribution`]): normal, truncated normal, uniform, lognormal, triangular, with
//!   validated constructors and quantiles.
//! - Descriptive statistics ([`describe`]): moments and numpy's percentiles with
//!   distribution-free order-statistic intervals.
//! - Proportions ([`interval`]): exceedance with Wilson and Clopper-Pearson intervals.
//! - Sobol' indices ([`sobol_indices`]): S1 (Saltelli 2010) and ST (Jansen) with bootstrap
//!   intervals, as SALib computes them.
//!
//! ```
//! use tipoff_stats::{monte_carlo_u, Distribution};
//!
//! let thrust = Distribution::normal(70_000.0, 1_750.0)?;
//! let x = thrust.quantile(monte_carlo_u(1, 0, 0));
//! assert!((60_000.0..80_000.0).contains(&x));
//! assert_eq!(x, thrust.quantile(monte_carlo_u(1, 0, 0)));
//! # Ok::<(), tipoff_stats::DistributionError>(())
//! ```

pub mod describe;
pub mod design;
pub mod distribution;
pub mod interval;
pub mod sobol_indices;

pub use describe::{describe, percentile, Description, Percentile, PERCENTILES};
pub use design::{
    lhs_u, monte_carlo_u, saltelli_row, saltelli_rows, saltelli_u, sobol_seed, sobol_u,
    LatinHypercube, SaltelliMatrix, SaltelliRow, SOBOL_MAX_DIMENSIONS, SOBOL_MAX_POINTS,
};
pub use distribution::{Distribution, DistributionError, MIN_TRUNCATED_MASS};
pub use interval::{
    clopper_pearson, exceedance, order_statistic_interval, wilson, OrderInterval, Proportion, Z95,
};
pub use sobol_indices::{sobol_indices, Index, IndicesError, SobolIndices};
