//! The baseline: `max_evaluations` designs of a Latin hypercube over the box (each
//! variable's range, or its logarithm's, cut into that many strata, one design in each),
//! drawn from `[study] seed` and evaluated in order, `batch` designs at a time (their launches
//! together); the best feasible one is the answer.
//!
//! Not a method to choose a launcher with: the yardstick a method's answer is compared with at
//! the same number of evaluations (a method that cannot beat it has not earned its
//! evaluations). Deterministic for a seed; a rerun resumes from the records.

use tipoff_stats::LatinHypercube;
use tipoff_study::study::Optimization;

use crate::batch::BatchEvaluator;
use crate::error::OptimizeError;

/// Evaluate problem `o`'s Latin hypercube with `eval`; the reason it stopped.
pub fn search(o: &Optimization, eval: &mut BatchEvaluator<'_>) -> Result<String, OptimizeError> {
    let n = o.max_evaluations as u64;
    let k = o.variables.len() as u32;
    let lhs = LatinHypercube::new(o.seed, n, k);
    let designs: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..k)
                .map(|j| o.variables[j as usize].from_unit(lhs.u(i, j)))
                .collect()
        })
        .collect();
    // In batches of `batch` designs, their launches together.
    for chunk in designs.chunks(o.batch.max(1)) {
        eval(chunk)?;
    }
    Ok(format!(
        "{n} Latin-hypercube designs evaluated (seed {})",
        o.seed
    ))
}
