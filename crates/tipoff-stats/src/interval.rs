//! Binomial confidence intervals: for a proportion (exceedance probabilities: Wilson score and
//! Clopper-Pearson) and for a quantile (the distribution-free interval between two order
//! statistics).

use statrs::distribution::{Beta, Binomial, ContinuousCDF, DiscreteCDF};

use crate::distribution::std_normal_quantile;

/// `z_0.975 = Phi^-1(0.975)`, the half-width factor of two-sided 95 % normal intervals.
pub const Z95: f64 = 1.959963984540054;

/// An estimated proportion `k / n` with its 95 % intervals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proportion {
    /// Successes (e.g. samples beyond a limit).
    pub k: u64,
    /// Trials.
    pub n: u64,
    /// `k / n` (NaN for `n = 0`).
    pub p: f64,
    /// Wilson score 95 % interval (the one to report: near-nominal coverage, never outside
    /// `[0, 1]`, not degenerate at `k = 0`).
    pub ci: (f64, f64),
    /// Clopper-Pearson ("exact") 95 % interval: coverage at least 95 % for every `p`, wider.
    pub clopper_pearson: (f64, f64),
}

/// The proportion `k` of `n` with its 95 % Wilson and Clopper-Pearson intervals; `n = 0` gives
/// `p = NaN` and the uninformative intervals `(0, 1)`.
///
/// # Panics
///
/// If `k > n`.
pub fn exceedance(k: u64, n: u64) -> Proportion {
    Proportion {
        k,
        n,
        p: if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        },
        ci: wilson(k, n, 0.95),
        clopper_pearson: clopper_pearson(k, n, 0.95),
    }
}

fn z_of(conf: f64) -> f64 {
    assert!(
        conf > 0.0 && conf < 1.0,
        "confidence level {conf} not in (0, 1)"
    );
    if conf == 0.95 {
        Z95
    } else {
        std_normal_quantile(0.5 + 0.5 * conf)
    }
}

/// The Wilson score interval of `k` successes in `n` trials at confidence `conf`:
/// `(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)` with `z = Phi^-1((1 + conf)/2)`
/// (Wilson 1927; Newcombe, Stat. Med. 17, 857, 1998, method 3). Exact ends at `k = 0`
/// (`0, z^2/(n + z^2)`) and `k = n`; `n = 0` gives `(0, 1)`.
///
/// # Panics
///
/// If `k > n` or `conf` is not in `(0, 1)`.
pub fn wilson(k: u64, n: u64, conf: f64) -> (f64, f64) {
    assert!(k <= n, "{k} successes in {n} trials");
    let z = z_of(conf);
    if n == 0 {
        return (0.0, 1.0);
    }
    let (kf, nf, z2) = (k as f64, n as f64, z * z);
    let p = kf / nf;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z / denom * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    let lo = if k == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// The Clopper-Pearson interval of `k` successes in `n` trials at confidence `conf`: the
/// `alpha/2` quantile of `Beta(k, n - k + 1)` and the `1 - alpha/2` quantile of
/// `Beta(k + 1, n - k)` (`statrs`), with the ends 0 at `k = 0` and 1 at `k = n`; `n = 0` gives
/// `(0, 1)`.
///
/// # Panics
///
/// If `k > n` or `conf` is not in `(0, 1)`.
pub fn clopper_pearson(k: u64, n: u64, conf: f64) -> (f64, f64) {
    assert!(k <= n, "{k} successes in {n} trials");
    assert!(
        conf > 0.0 && conf < 1.0,
        "confidence level {conf} not in (0, 1)"
    );
    let alpha = 1.0 - conf;
    let (kf, nf) = (k as f64, n as f64);
    let lo = if k == 0 {
        0.0
    } else {
        let beta = Beta::new(kf, nf - kf + 1.0).expect("positive shapes");
        beta.inverse_cdf(0.5 * alpha)
    };
    let hi = if k == n {
        1.0
    } else {
        let beta = Beta::new(kf + 1.0, nf - kf).expect("positive shapes");
        beta.inverse_cdf(1.0 - 0.5 * alpha)
    };
    (lo, hi)
}

/// The ranks of a distribution-free confidence interval for the `p`-quantile from `n` sorted
/// samples.
///
/// With `B ~ Binomial(n, p)` the number of samples below the true quantile `x_p`, the order
/// statistics `X_(l) <= X_(u)` (1-based ranks) cover it with probability
/// `P(l <= B < u) = F(u - 1) - F(l - 1)` for a continuous distribution, whatever it is. We take
/// equal tails: `l` the largest rank with `F(l - 1) <= alpha/2` and `u` the smallest with
/// `F(u - 1) >= 1 - alpha/2`, so the coverage is at least `conf` (e.g. `n = 100`, `p = 0.5`:
/// ranks 40 and 61, coverage 0.9648). When `n` is too small for a side (`(1 - p)^n > alpha/2`
/// for the lower, `p^n > alpha/2` for the upper), that bound is `None`, and the coverage
/// reported is that of the one-sided interval that remains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderInterval {
    /// 1-based rank `l` of the lower bound, `None` if `n` is too small.
    pub lo_rank: Option<u64>,
    /// 1-based rank `u` of the upper bound, `None` if `n` is too small.
    pub hi_rank: Option<u64>,
    /// `P(l <= B < u)` (a missing side counts as the end of the support).
    pub coverage: f64,
}

/// The [`OrderInterval`] of the `p`-quantile (`p` in `(0, 1)`, a fraction, not a percentage)
/// from `n` samples at confidence `conf`; O(log n) binomial CDF evaluations (`statrs`).
///
/// # Panics
///
/// If `p` or `conf` is not in `(0, 1)`.
pub fn order_statistic_interval(n: u64, p: f64, conf: f64) -> OrderInterval {
    assert!(p > 0.0 && p < 1.0, "quantile level {p} not in (0, 1)");
    assert!(
        conf > 0.0 && conf < 1.0,
        "confidence level {conf} not in (0, 1)"
    );
    if n == 0 {
        return OrderInterval {
            lo_rank: None,
            hi_rank: None,
            coverage: 1.0,
        };
    }
    let tail = 0.5 * (1.0 - conf);
    let binomial = Binomial::new(p, n).expect("p in (0, 1)");
    let cdf = |x: u64| binomial.cdf(x);
    // the smallest x in 0..n with pred(x), pred monotone (false..true); n if none
    let first = |pred: &dyn Fn(u64) -> bool| {
        let (mut lo, mut hi) = (0u64, n);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if pred(mid) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        lo
    };
    // lower: the largest x = l - 1 with F(x) <= tail, i.e. (first x with F(x) > tail) - 1
    let x_lo = first(&|x| cdf(x) > tail);
    let lo_rank = (x_lo >= 1).then_some(x_lo);
    // upper: the first x = u - 1 with F(x) >= 1 - tail
    let x_hi = first(&|x| cdf(x) >= 1.0 - tail);
    let hi_rank = (x_hi < n).then_some(x_hi + 1);
    let f_hi = hi_rank.map_or(1.0, |u| cdf(u - 1));
    let f_lo = lo_rank.map_or(0.0, |l| cdf(l - 1));
    OrderInterval {
        lo_rank,
        hi_rank,
        coverage: f_hi - f_lo,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f64, f64), b: (f64, f64), tol: f64) -> bool {
        (a.0 - b.0).abs() < tol && (a.1 - b.1).abs() < tol
    }

    #[test]
    fn wilson_closed_forms() {
        for n in [1u64, 10, 100, 10_000] {
            let nf = n as f64;
            let (lo, hi) = wilson(0, n, 0.95);
            assert_eq!(lo, 0.0);
            assert!((hi - Z95 * Z95 / (nf + Z95 * Z95)).abs() < 1e-15, "n = {n}");
            let (lo, hi) = wilson(n, n, 0.95);
            assert_eq!(hi, 1.0);
            assert!((lo - nf / (nf + Z95 * Z95)).abs() < 1e-15, "n = {n}");
            // symmetric: k and n - k mirror
            let (a, b) = (wilson(n / 3, n, 0.95), wilson(n - n / 3, n, 0.95));
            assert!(close(a, (1.0 - b.1, 1.0 - b.0), 1e-15));
        }
        assert_eq!(wilson(0, 0, 0.95), (0.0, 1.0));
    }

    /// Newcombe (Stat. Med. 17, 857, 1998), Table I, methods 3 (Wilson) and 5 (exact), to the
    /// 4 decimals printed there; the 1e-12 values were computed with
    /// `scipy.stats.binomtest(k, n).proportion_ci(0.95, method="wilson" | "exact")`.
    #[test]
    fn published_examples() {
        // (k, n, Wilson, Clopper-Pearson)
        let table = [
            (81, 263, (0.2553, 0.3662), (0.2527, 0.3676)),
            (15, 148, (0.0624, 0.1605), (0.0578, 0.1617)),
            (0, 20, (0.0, 0.1611), (0.0, 0.1684)),
            (1, 29, (0.0061, 0.1718), (0.0009, 0.1776)),
        ];
        for (k, n, w, cp) in table {
            let p = exceedance(k, n);
            assert!(close(p.ci, w, 5e-5), "{k}/{n}: Wilson {:?}", p.ci);
            assert!(
                close(p.clopper_pearson, cp, 5e-5),
                "{k}/{n}: Clopper-Pearson {:?}",
                p.clopper_pearson
            );
        }
        let p = exceedance(81, 263);
        assert!(close(
            p.ci,
            (0.2552885198782742, 0.36620957698280004),
            1e-12
        ));
        assert!(close(
            p.clopper_pearson,
            (0.25273674558504267, 0.36762192260134746),
            1e-10
        ));
        let p = exceedance(3, 10_000);
        assert!(close(
            p.ci,
            (0.00010203219941781012, 0.0008817357722363797),
            1e-15
        ));
        assert!(close(
            p.clopper_pearson,
            (6.187148574832521e-05, 0.0008764745225646691),
            1e-12
        ));
        assert!(exceedance(0, 0).p.is_nan());
    }

    #[test]
    fn order_statistic_ranks() {
        // the classic table value: median of 100, ranks 40 and 61
        let r = order_statistic_interval(100, 0.5, 0.95);
        assert_eq!((r.lo_rank, r.hi_rank), (Some(40), Some(61)));
        assert!(
            (r.coverage - 0.9647997997822952).abs() < 1e-9,
            "{}",
            r.coverage
        );
        // too few samples for the 99.9th percentile's upper bound: 0.999^n > 0.025 up to n = 3687
        let r = order_statistic_interval(1000, 0.999, 0.95);
        assert_eq!(r.hi_rank, None);
        assert!(r.lo_rank.is_some());
        let r = order_statistic_interval(3688, 0.999, 0.95);
        assert_eq!(r.hi_rank, Some(3688));
        let r = order_statistic_interval(3687, 0.999, 0.95);
        assert_eq!(r.hi_rank, None);
        // and the 0.1th percentile's lower bound mirrors it
        let r = order_statistic_interval(3688, 0.001, 0.95);
        assert_eq!(r.lo_rank, Some(1));
        // n = 5, median: ranks 1 and 5 cover 1 - 2/32 = 0.9375 < 0.95, so one side goes
        let r = order_statistic_interval(5, 0.5, 0.95);
        assert_eq!((r.lo_rank, r.hi_rank), (None, None));
        assert_eq!(r.coverage, 1.0);
        let r = order_statistic_interval(6, 0.5, 0.95);
        assert_eq!((r.lo_rank, r.hi_rank), (Some(1), Some(6)));
        assert!((r.coverage - (1.0 - 2.0 / 64.0)).abs() < 1e-12);
    }

    /// Every reported interval has at least the nominal coverage, and moving either rank
    /// inwards loses it (the ranks are the tightest equal-tailed choice).
    #[test]
    fn order_statistic_coverage() {
        for n in [20u64, 137, 1000, 10_000] {
            for p in [0.001, 0.01, 0.05, 0.5, 0.95, 0.99, 0.999] {
                let r = order_statistic_interval(n, p, 0.95);
                assert!(r.coverage >= 0.95, "n = {n}, p = {p}: {r:?}");
                let b = Binomial::new(p, n).unwrap();
                if let Some(l) = r.lo_rank {
                    assert!(b.cdf(l - 1) <= 0.025 && b.cdf(l) > 0.025);
                }
                if let Some(u) = r.hi_rank {
                    assert!(b.cdf(u - 1) >= 0.975 && (u == 1 || b.cdf(u - 2) < 0.975));
                }
            }
        }
    }
}
