//! Descriptive statistics of one output over the samples: moments, extremes, percentiles with
//! distribution-free confidence intervals.

use super::interval::{order_statistic_interval, OrderInterval};

/// The percentiles [`describe`] reports, in percent.
pub const PERCENTILES: [f64; 7] = [0.1, 1.0, 5.0, 50.0, 95.0, 99.0, 99.9];

/// One percentile of a sample with its distribution-free 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Percentile {
    /// The level in percent (e.g. 99.9).
    pub percent: f64,
    /// The sample percentile, numpy's default (`method = "linear"`, see [`percentile`]).
    pub value: f64,
    /// Lower end of the 95 % interval of the true percentile: the order statistic at
    /// `ranks.lo_rank`; `None` when there are too few samples for one.
    pub lo: Option<f64>,
    /// Upper end, the order statistic at `ranks.hi_rank`; `None` when there are too few samples.
    pub hi: Option<f64>,
    /// The ranks and the exact coverage of the interval (see [`OrderInterval`]).
    pub ranks: OrderInterval,
}

/// The statistics of a sample of one output.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// Sample size.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Standard deviation with `n - 1` in the denominator (NaN for `n = 1`).
    pub sd: f64,
    /// Standard error of the mean, `sd / sqrt(n)` (NaN for `n = 1`).
    pub sem: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// The [`PERCENTILES`], in that order.
    pub percentiles: Vec<Percentile>,
    /// `mean - 3 sd`.
    pub mean_minus_3sd: f64,
    /// `mean + 3 sd`.
    pub mean_plus_3sd: f64,
}

/// The percentile `percent` (in `[0, 100]`) of the sorted sample `sorted`, by linear
/// interpolation between order statistics: virtual index `h = (n - 1) percent/100` (0-based),
/// `x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h])`. This is numpy's default
/// (`numpy.percentile(x, q)`, `method = "linear"`, type 7 of Hyndman & Fan), including its
/// lerp evaluated from the nearer end (`b - (b - a)(1 - t)` for `t >= 0.5`).
///
/// # Panics
///
/// If `sorted` is empty.
pub fn percentile(sorted: &[f64], percent: f64) -> f64 {
    assert!(!sorted.is_empty(), "percentile of no values");
    let n = sorted.len();
    let h = (n - 1) as f64 * (percent / 100.0);
    let below = (h.floor() as usize).min(n - 1);
    let above = (below + 1).min(n - 1);
    let t = h - below as f64;
    let (a, b) = (sorted[below], sorted[above]);
    let d = b - a;
    if t >= 0.5 {
        b - d * (1.0 - t)
    } else {
        a + d * t
    }
}

/// The statistics of `values` (any order), or `None` if there are none or any is not finite
/// (the caller leaves failed and out-of-regime samples out, and says so).
///
/// The mean and sd are two-pass (the mean, corrected by the mean residual, then the sum of
/// squared residuals less the square of their sum over n, Chan, Golub & LeVeque 1983), in the
/// order of `values`, so the result is deterministic and accurate for data with a large offset.
/// Percentiles: [`percentile`]; their 95 % intervals: [`order_statistic_interval`].
pub fn describe(values: &[f64]) -> Option<Description> {
    if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let n = values.len();
    let nf = n as f64;
    let rough = values.iter().sum::<f64>() / nf;
    let resid_sum: f64 = values.iter().map(|v| v - rough).sum();
    let mean = rough + resid_sum / nf;
    let (s1, s2) = values.iter().fold((0.0, 0.0), |(s1, s2), v| {
        let d = v - mean;
        (s1 + d, s2 + d * d)
    });
    let sd = if n > 1 {
        ((s2 - s1 * s1 / nf) / (nf - 1.0)).max(0.0).sqrt()
    } else {
        f64::NAN
    };
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let percentiles = PERCENTILES
        .iter()
        .map(|&percent| {
            let ranks = order_statistic_interval(n as u64, percent / 100.0, 0.95);
            let at = |rank: u64| sorted[rank as usize - 1];
            Percentile {
                percent,
                value: percentile(&sorted, percent),
                lo: ranks.lo_rank.map(at),
                hi: ranks.hi_rank.map(at),
                ranks,
            }
        })
        .collect();
    Some(Description {
        n,
        mean,
        sd,
        sem: sd / nf.sqrt(),
        min: sorted[0],
        max: sorted[n - 1],
        percentiles,
        mean_minus_3sd: mean - 3.0 * sd,
        mean_plus_3sd: mean + 3.0 * sd,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// Values computed with numpy 2.4 from the same data:
    /// `x = np.array([((i*7919) % 1009)*0.37 - 50.0 for i in range(1000)])`,
    /// `x.mean()`, `x.std(ddof=1)`, `np.percentile(x, [0.1, 1, 5, 50, 95, 99, 99.9])`.
    #[test]
    fn against_numpy() {
        let x: Vec<f64> = (0..1000u64)
            .map(|i| ((i * 7919) % 1009) as f64 * 0.37 - 50.0)
            .collect();
        let d = describe(&x).unwrap();
        assert_eq!(d.n, 1000);
        assert!(rel(d.mean, 136.73085999999998) < 1e-14, "{}", d.mean);
        assert!(rel(d.sd, 107.8567981973217) < 1e-13, "{}", d.sd);
        assert_eq!((d.min, d.max), (-50.0, 322.96));
        assert!(rel(d.sem, 107.8567981973217 / 1000f64.sqrt()) < 1e-13);
        let want = [
            -49.63037,
            -46.3037,
            -31.5185,
            137.035,
            304.47849999999994,
            319.2637,
            322.59037,
        ];
        for (p, w) in d.percentiles.iter().zip(want) {
            assert!(rel(p.value, w) < 1e-14, "{}: {} vs {w}", p.percent, p.value);
        }
        assert!((d.mean_plus_3sd - (d.mean + 3.0 * d.sd)).abs() < 1e-12);

        // small sample: y = [3.5, -1.25, 7.0, 2.0, 2.0], same numpy calls
        let y = [3.5, -1.25, 7.0, 2.0, 2.0];
        let d = describe(&y).unwrap();
        assert!(rel(d.mean, 2.65) < 1e-15);
        assert!(rel(d.sd, 2.987473849257931) < 1e-15);
        let want = [
            -1.237,
            -1.12,
            -0.6,
            2.0,
            6.299999999999999,
            6.859999999999999,
            6.9860000000000015,
        ];
        for (p, w) in d.percentiles.iter().zip(want) {
            assert!(rel(p.value, w) < 1e-14, "{}: {} vs {w}", p.percent, p.value);
        }
        // five samples bound no percentile from both sides at 95 %: the median has neither
        // bound, the 0.1 % percentile only an upper one, the smallest value (0.999^5 > 0.975)
        assert_eq!((d.percentiles[3].lo, d.percentiles[3].hi), (None, None));
        assert_eq!(
            (d.percentiles[0].lo, d.percentiles[0].hi),
            (None, Some(-1.25))
        );
        assert_eq!(
            (d.percentiles[6].lo, d.percentiles[6].hi),
            (Some(7.0), None)
        );
    }

    #[test]
    fn large_offset_and_edge_cases() {
        // numpy: z = 1e9 + np.array([0.1*i for i in range(10)]); z.std(ddof=1)
        let z: Vec<f64> = (0..10).map(|i| 1e9 + 0.1 * i as f64).collect();
        let d = describe(&z).unwrap();
        assert!(rel(d.mean, 1000000000.45) < 1e-15);
        assert!(rel(d.sd, 0.3027650266600814) < 1e-7, "{}", d.sd);
        let one = describe(&[4.0]).unwrap();
        assert_eq!((one.mean, one.min, one.max), (4.0, 4.0, 4.0));
        assert!(one.sd.is_nan() && one.sem.is_nan());
        assert!(one.percentiles.iter().all(|p| p.value == 4.0));
        assert_eq!(describe(&[]), None);
        assert_eq!(describe(&[1.0, f64::NAN]), None);
        let c = describe(&[2.5; 7]).unwrap();
        assert_eq!((c.mean, c.sd), (2.5, 0.0));
    }

    #[test]
    fn percentile_intervals_from_order_statistics() {
        // 0, 1, ..., 9999 shuffled deterministically: rank r holds r - 1
        let n = 10_000u64;
        let x: Vec<f64> = (0..n).map(|i| ((i * 7_777) % n) as f64).collect();
        let d = describe(&x).unwrap();
        for p in &d.percentiles {
            let (l, u) = (p.ranks.lo_rank.unwrap(), p.ranks.hi_rank.unwrap());
            assert_eq!((p.lo, p.hi), (Some((l - 1) as f64), Some((u - 1) as f64)));
            assert!(p.lo.unwrap() <= p.value && p.value <= p.hi.unwrap());
            assert!(p.ranks.coverage >= 0.95);
        }
        // the median's interval: +- about z sqrt(n p (1 - p)) = 98 ranks
        let median = &d.percentiles[3];
        let half = (median.hi.unwrap() - median.lo.unwrap()) / 2.0;
        assert!((half - 98.0).abs() < 3.0, "{half}");
    }
}
