//! Statistics of sampled studies: descriptive statistics with distribution-free percentile
//! intervals, exceedance proportions with binomial intervals, and Sobol' indices from a
//! Saltelli design with bootstrap intervals; pure functions with no I/O (issue 11).

pub mod describe;
pub mod interval;
pub mod sobol_indices;

pub use describe::{describe, percentile, Description, Percentile, PERCENTILES};
pub use interval::{
    clopper_pearson, exceedance, order_statistic_interval, wilson, OrderInterval, Proportion, Z95,
};
pub use sobol_indices::{sobol_indices, Index, IndicesError, SobolIndices};
