//! First-order and total Sobol' indices from the outputs of a Saltelli design, with bootstrap
//! confidence intervals, computed as SALib's `sobol.analyze(..., calc_second_order=False)`.
//!
//! Input: the outputs `y` in the launch order of [`crate::saltelli_row`], `k + 2` rows
//! per base sample `i`: `A_i, AB_i^(0..k), B_i`. As SALib, the outputs are first standardised
//! (`y <- (y - mean y) / sd y`, population sd over every row used; the estimators below are
//! not invariant to the shift, so this matters for bit-level agreement), then with
//! `V = var(concat(A, B))` (population variance of the `2N` values):
//!
//! - first order, Saltelli et al. 2010 (CPC 181, 259, Table 2 (b)):
//!   `S1_j = mean(B (AB^(j) - A)) / V`;
//! - total, Jansen 1999 (Saltelli et al. 2010 Table 2 (f)):
//!   `ST_j = mean((A - AB^(j))^2) / (2 V)`.
//!
//! Confidence intervals, SALib's form: `resamples` bootstrap replicates, each `N` base samples
//! drawn with replacement (the same replicates for every parameter and both indices), the
//! estimators recomputed on each (with the replicate's own `V`, and the standardisation of the
//! full sample, as SALib), and the half-width `conf = z_{(1+level)/2} sd(replicates)`
//! (`sd` with `n - 1`); the interval is `estimate -+ conf`. This is a normal-approximation
//! interval, not a percentile one. The replicates come from ChaCha8 keyed by `seed`, stream
//! `r` for replicate `r`, unbiased integers in `0..N`: deterministic, independent of threads.
//!
//! Base samples with any non-finite output (a failed or out-of-regime launch) are dropped
//! whole, and the count is reported ([`SobolIndices::n_used`]); with no variance left
//! (constant output, or fewer than 2 usable base samples) the indices are undefined and
//! reported as NaN, with NaN intervals.

use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

use crate::design::below;
use crate::distribution::std_normal_quantile;

/// The Sobol' indices of one parameter for one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Index {
    /// First-order index (Saltelli 2010 estimator).
    pub s1: f64,
    /// Half-width of its bootstrap interval (SALib's `S1_conf`).
    pub s1_conf: f64,
    /// Its interval, `s1 -+ s1_conf`.
    pub s1_ci: (f64, f64),
    /// Total index (Jansen estimator).
    pub st: f64,
    /// Half-width of its bootstrap interval (SALib's `ST_conf`).
    pub st_conf: f64,
    /// Its interval, `st -+ st_conf`.
    pub st_ci: (f64, f64),
}

impl Index {
    const UNDEFINED: Self = Self {
        s1: f64::NAN,
        s1_conf: f64::NAN,
        s1_ci: (f64::NAN, f64::NAN),
        st: f64::NAN,
        st_conf: f64::NAN,
        st_ci: (f64::NAN, f64::NAN),
    };
}

/// The indices of every parameter for one output.
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// Base samples in the input (`y.len() / (k + 2)`).
    pub n_base: usize,
    /// Base samples used: those with every output of their `k + 2` rows finite.
    pub n_used: usize,
    /// One per parameter, in parameter order.
    pub indices: Vec<Index>,
}

/// Why the indices cannot be computed at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IndicesError {
    /// `k = 0`.
    #[error("Sobol' indices need at least one parameter")]
    NoParameters,
    /// `y` is not whole base samples.
    #[error("{len} outputs are not a whole number of base samples of k + 2 = {per} rows")]
    Length {
        /// `y.len()`.
        len: usize,
        /// `k + 2`.
        per: usize,
    },
    /// Fewer than 2 bootstrap replicates (no spread to measure).
    #[error("{0} bootstrap resamples: at least 2")]
    Resamples(usize),
    /// The confidence level is not in `(0, 1)`.
    #[error("confidence level {0} not in (0, 1)")]
    Level(f64),
}

/// The Saltelli-layout outputs, split: `a[i]`, `b[i]`, `ab[j][i]`.
struct Split {
    a: Vec<f64>,
    b: Vec<f64>,
    ab: Vec<Vec<f64>>,
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

/// `(S1_j, ST_j)` of every `j` on the base samples `rows` (indices into `split`).
fn estimate(split: &Split, rows: &[usize]) -> Vec<(f64, f64)> {
    let n = rows.len() as f64;
    let m = rows.iter().map(|&i| split.a[i] + split.b[i]).sum::<f64>() / (2.0 * n);
    let var = rows
        .iter()
        .map(|&i| (split.a[i] - m).powi(2) + (split.b[i] - m).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    split
        .ab
        .iter()
        .map(|ab| {
            let first = mean(rows.iter().map(|&i| split.b[i] * (ab[i] - split.a[i])));
            let total = 0.5 * mean(rows.iter().map(|&i| (split.a[i] - ab[i]).powi(2)));
            (first / var, total / var)
        })
        .collect()
}

fn sd(xs: &[f64]) -> f64 {
    let m = mean(xs.iter().copied());
    (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}

/// First-order and total Sobol' indices of `k` parameters from the outputs `y` of a Saltelli
/// design (`N (k + 2)` values, layout and estimators in the module docs), with bootstrap
/// intervals at confidence `level` (e.g. 0.95) from `resamples` replicates (SALib's default
/// is 100) seeded by `seed`.
pub fn sobol_indices(
    y: &[f64],
    k: usize,
    resamples: usize,
    seed: u64,
    level: f64,
) -> Result<SobolIndices, IndicesError> {
    if k == 0 {
        return Err(IndicesError::NoParameters);
    }
    let per = k + 2;
    if y.len() % per != 0 {
        return Err(IndicesError::Length { len: y.len(), per });
    }
    if resamples < 2 {
        return Err(IndicesError::Resamples(resamples));
    }
    if !(level > 0.0 && level < 1.0) {
        return Err(IndicesError::Level(level));
    }
    let n_base = y.len() / per;
    let blocks: Vec<&[f64]> = y
        .chunks_exact(per)
        .filter(|block| block.iter().all(|v| v.is_finite()))
        .collect();
    let n_used = blocks.len();
    let undefined = || SobolIndices {
        n_base,
        n_used,
        indices: vec![Index::UNDEFINED; k],
    };
    if n_used < 2 {
        return Ok(undefined());
    }
    // standardise over every row used, as SALib (population sd)
    let all = || blocks.iter().flat_map(|b| b.iter().copied());
    let m = mean(all());
    let s = mean(all().map(|v| (v - m).powi(2))).sqrt();
    if s == 0.0 || !s.is_finite() {
        return Ok(undefined());
    }
    let z = |v: f64| (v - m) / s;
    let split = Split {
        a: blocks.iter().map(|b| z(b[0])).collect(),
        b: blocks.iter().map(|b| z(b[per - 1])).collect(),
        ab: (0..k)
            .map(|j| blocks.iter().map(|b| z(b[j + 1])).collect())
            .collect(),
    };
    let everything: Vec<usize> = (0..n_used).collect();
    let point = estimate(&split, &everything);
    if point
        .iter()
        .any(|(s1, st)| !s1.is_finite() || !st.is_finite())
    {
        // var(concat(A, B)) = 0: only the AB rows vary
        return Ok(undefined());
    }
    let mut replicates = vec![Vec::with_capacity(resamples); k];
    let mut rows = vec![0usize; n_used];
    for r in 0..resamples {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(r as u64);
        for row in rows.iter_mut() {
            *row = below(&mut rng, n_used as u64) as usize;
        }
        for (j, est) in estimate(&split, &rows).into_iter().enumerate() {
            replicates[j].push(est);
        }
    }
    let zq = std_normal_quantile(0.5 + 0.5 * level);
    let indices = point
        .iter()
        .zip(&replicates)
        .map(|(&(s1, st), reps)| {
            let s1s: Vec<f64> = reps.iter().map(|r| r.0).collect();
            let sts: Vec<f64> = reps.iter().map(|r| r.1).collect();
            let (s1_conf, st_conf) = (zq * sd(&s1s), zq * sd(&sts));
            Index {
                s1,
                s1_conf,
                s1_ci: (s1 - s1_conf, s1 + s1_conf),
                st,
                st_conf,
                st_ci: (st - st_conf, st + st_conf),
            }
        })
        .collect();
    Ok(SobolIndices {
        n_base,
        n_used,
        indices,
    })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::{saltelli_rows, saltelli_u, Distribution};

    /// Outputs of `f` over our Saltelli design of `n_base` base samples, inputs mapped through
    /// `dist`.
    fn run(f: impl Fn(&[f64]) -> f64, dist: Distribution, k: u32, n_base: u64) -> Vec<f64> {
        (0..saltelli_rows(n_base, k))
            .map(|launch| {
                let (_, u) = saltelli_u(1, launch, k);
                let x: Vec<f64> = u.iter().map(|&u| dist.quantile(u)).collect();
                f(&x)
            })
            .collect()
    }

    fn within(index: &Index, s1: f64, st: f64, tol: f64) -> Result<(), String> {
        let inside = |(lo, hi): (f64, f64), v: f64| lo <= v && v <= hi;
        if inside(index.s1_ci, s1)
            && inside(index.st_ci, st)
            && (index.s1 - s1).abs() < tol
            && (index.st - st).abs() < tol
        {
            Ok(())
        } else {
            Err(format!("{index:?} vs S1 = {s1}, ST = {st}"))
        }
    }

    /// Ishigami, `f = sin x1 + a sin^2 x2 + b x3^4 sin x1`, `x ~ U(-pi, pi)^3`, a = 7, b = 0.1:
    /// the analytic indices (Saltelli et al. 2010; SALib's documentation) are
    /// S1 = 0.3139, 0.4424, 0 and ST = 0.5576, 0.4424, 0.2437.
    #[test]
    fn ishigami() {
        let (a, b) = (7.0, 0.1);
        let f = |x: &[f64]| x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin();
        let dist = Distribution::uniform(-PI, PI).unwrap();
        let y = run(f, dist, 3, 1 << 13);
        let got = sobol_indices(&y, 3, 100, 7, 0.95).unwrap();
        assert_eq!((got.n_base, got.n_used), (8192, 8192));
        // the exact values, from the variance decomposition: V = a^2/8 + b pi^4/5
        // + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2/2, V2 = a^2/8, V13 = b^2 pi^8 (1/18 - 1/50)
        let pi4 = PI.powi(4);
        let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * pi4 * pi4 * (1.0 / 18.0 - 1.0 / 50.0);
        let v = v1 + v2 + v13;
        let want = [(v1 / v, (v1 + v13) / v), (v2 / v, v2 / v), (0.0, v13 / v)];
        for (w, rounded) in want
            .iter()
            .zip([(0.3139, 0.5576), (0.4424, 0.4424), (0.0, 0.2437)])
        {
            assert!((w.0 - rounded.0).abs() < 5e-5 && (w.1 - rounded.1).abs() < 5e-5);
        }
        for (j, (index, &(s1, st))) in got.indices.iter().zip(&want).enumerate() {
            eprintln!(
                "Ishigami x{}: S1 = {:.4} [{:.4}, {:.4}] (exact {s1:.4}), ST = {:.4} [{:.4}, {:.4}] (exact {st:.4})",
                j + 1, index.s1, index.s1_ci.0, index.s1_ci.1, index.st, index.st_ci.0, index.st_ci.1
            );
            within(index, s1, st, 0.03).unwrap();
        }
    }

    /// Sobol' G-function, `f = prod (|4 x_i - 2| + a_i) / (1 + a_i)`, `x ~ U(0, 1)^k`: the
    /// partial variances are `V_i = 1 / (3 (1 + a_i)^2)`, `V = prod (1 + V_i) - 1`,
    /// `S1_i = V_i / V`, `ST_i = V_i prod_{j != i} (1 + V_j) / V`.
    #[test]
    fn g_function() {
        let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
        let f = |x: &[f64]| {
            x.iter()
                .zip(&a)
                .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
                .product()
        };
        let dist = Distribution::uniform(0.0, 1.0).unwrap();
        let y = run(f, dist, a.len() as u32, 1 << 13);
        let got = sobol_indices(&y, a.len(), 100, 3, 0.95).unwrap();
        let vi: Vec<f64> = a
            .iter()
            .map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a)))
            .collect();
        let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
        for (j, index) in got.indices.iter().enumerate() {
            let s1 = vi[j] / v;
            let others: f64 = (0..a.len())
                .filter(|&i| i != j)
                .map(|i| 1.0 + vi[i])
                .product();
            let st = vi[j] * others / v;
            eprintln!(
                "G a = {}: S1 = {:.4} [{:.4}, {:.4}] (exact {s1:.4}), ST = {:.4} [{:.4}, {:.4}] (exact {st:.4})",
                a[j], index.s1, index.s1_ci.0, index.s1_ci.1, index.st, index.st_ci.0, index.st_ci.1
            );
            within(index, s1, st, 0.03).unwrap();
        }
    }

    /// The point estimates equal SALib's on the same outputs: `SALib.analyze.sobol.analyze(
    /// {'num_vars': 2, ...}, y, calc_second_order=False, num_resamples=100, seed=1)` with
    /// `y = [sin(0.7 i) + 0.05 i i % 3 for i in range(32)]` (SALib 1.5, numpy 2.4).
    #[test]
    fn salib_parity() {
        let y = [
            0.0,
            0.6942176872376911,
            1.18544972998846,
            1.313209366648874,
            1.1349881501559052,
            0.8992167723103801,
            0.9284242275864125,
            1.4675473873756677,
            -0.43126663787232145,
            1.0668139004843495,
            2.656986598718789,
            1.038168233877001,
            2.0545989080882823,
            2.7690983623493532,
            0.43352087074807394,
            1.37030424002833,
            -0.1791777291513167,
            1.8318628877629664,
            1.233623047221136,
            0.7195697621966017,
            2.9906073556948702,
            1.8957468311429349,
            0.5031183567457068,
            2.067928582815997,
            0.9124329664185014,
            0.2743739945318424,
            0.19516717759372015,
            0.5004226878068141,
            0.8819636200681358,
            1.042766405835911,
            0.8366556385360561,
            0.3370526513277327,
        ];
        let got = sobol_indices(&y, 2, 100, 1, 0.95).unwrap();
        let s1 = [-0.22613909283704722, -0.4904642322247691];
        let st = [0.7526874972617016, 1.8727080562273344];
        for j in 0..2 {
            assert!(
                (got.indices[j].s1 - s1[j]).abs() < 1e-12,
                "{:?}",
                got.indices[j]
            );
            assert!(
                (got.indices[j].st - st[j]).abs() < 1e-12,
                "{:?}",
                got.indices[j]
            );
        }
    }

    #[test]
    fn deterministic_and_robust() {
        let f = |x: &[f64]| x[0] + 2.0 * x[1] * x[1];
        let dist = Distribution::uniform(0.0, 1.0).unwrap();
        let mut y = run(f, dist, 2, 256);
        let a = sobol_indices(&y, 2, 50, 11, 0.95).unwrap();
        assert_eq!(a, sobol_indices(&y, 2, 50, 11, 0.95).unwrap());
        assert_ne!(
            a.indices[0].s1_conf,
            sobol_indices(&y, 2, 50, 12, 0.95).unwrap().indices[0].s1_conf
        );
        // a failed launch drops its whole base sample
        y[4 * 3 + 2] = f64::NAN;
        let b = sobol_indices(&y, 2, 50, 11, 0.95).unwrap();
        assert_eq!((b.n_base, b.n_used), (256, 255));
        assert!(b.indices.iter().all(|i| i.s1.is_finite()));
        // constant output: undefined
        let c = sobol_indices(&[3.0; 40], 2, 50, 1, 0.95).unwrap();
        assert!(c
            .indices
            .iter()
            .all(|i| i.s1.is_nan() && i.st_ci.1.is_nan()));
        assert_eq!(
            sobol_indices(&[1.0; 7], 2, 50, 1, 0.95),
            Err(IndicesError::Length { len: 7, per: 4 })
        );
        assert_eq!(
            sobol_indices(&[], 0, 50, 1, 0.95),
            Err(IndicesError::NoParameters)
        );
        assert_eq!(
            sobol_indices(&[1.0; 8], 2, 1, 1, 0.95),
            Err(IndicesError::Resamples(1))
        );
        assert_eq!(
            sobol_indices(&[1.0; 8], 2, 10, 1, 1.0),
            Err(IndicesError::Level(1.0))
        );
    }
}
