//! The distributions of uncertain inputs and their inverse CDFs.
//!
//! A sampled study draws a uniform point `u` in `(0, 1)` per sample and parameter
//! ([`super::design`]) and maps it through [`Distribution::quantile`] (inverse transform
//! sampling). The quantiles rest on `statrs`' `erfc_inv` and `libm`'s `erfc` (musl's, < 1 ulp;
//! `statrs` 0.18's own `erfc` is good to about 1e-10 only); every tail is evaluated
//! where it is small (`Phi(x)` for `x < 0`, the complement `Q(x) = 1 - Phi(x)` for `x > 0`), so
//! quantiles stay accurate to a few ulps far into both tails.
//!
//! Parameterisations (the names are the study-file keys):
//!
//! | variant | keys | notes |
//! |---|---|---|
//! | [`Distribution::Normal`] | `mean`, `sd` | |
//! | [`Distribution::TruncatedNormal`] | `mean`, `sd`, `low`, `high` | the normal conditioned on `[low, high]`; `mean`, `sd` are the parent normal's, not the truncated one's |
//! | [`Distribution::Uniform`] | `low`, `high` | |
//! | [`Distribution::LogNormal`] | `mean`, `sd` | mean and sd **of the quantity itself** (not of its log) |
//! | [`Distribution::Triangular`] | `low`, `mode`, `high` | |
//!
//! Log-normal: with `m`, `s` the mean and sd of the quantity, its log is normal with
//! `sigma^2 = ln(1 + s^2/m^2)` and `mu = ln(m^2 / sqrt(m^2 + s^2)) = ln m - sigma^2/2`, so that
//! `E[X] = exp(mu + sigma^2/2) = m` and `Var[X] = (exp(sigma^2) - 1) exp(2 mu + sigma^2) = s^2`.
//! This needs `m > 0`.

use std::f64::consts::SQRT_2;

use libm::erfc;
use statrs::function::erf::erfc_inv;

/// The smallest probability mass a truncated normal may keep inside `[low, high]`.
pub const MIN_TRUNCATED_MASS: f64 = 1e-12;

/// A rejected distribution parameter: the field, its value and the rule it breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {rule}")]
pub struct DistributionError {
    /// The study-file key of the offending parameter (`sd`, `low`, ...).
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The rule it breaks, in words.
    pub rule: String,
}

impl DistributionError {
    fn new(field: &'static str, value: f64, rule: impl Into<String>) -> Self {
        Self {
            field,
            value,
            rule: rule.into(),
        }
    }
}

/// The distribution of one uncertain input.
///
/// Build it with the validating constructors ([`Distribution::normal`], ...) or check a
/// literal with [`Distribution::check`]; the methods of an unchecked, invalid value return
/// unspecified numbers (typically NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with mean `mean` and standard deviation `sd > 0`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, > 0.
        sd: f64,
    },
    /// The normal `N(mean, sd^2)` conditioned on `[low, high]` (the parent's parameters, not
    /// the truncated distribution's mean and sd).
    TruncatedNormal {
        /// Mean of the parent normal.
        mean: f64,
        /// Standard deviation of the parent normal, > 0.
        sd: f64,
        /// Lower truncation bound.
        low: f64,
        /// Upper truncation bound, > `low`.
        high: f64,
    },
    /// Uniform on `[low, high]`.
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end, > `low`.
        high: f64,
    },
    /// Log-normal with the given mean and standard deviation of the quantity itself (see the
    /// module docs for the conversion to the log's `mu`, `sigma`).
    LogNormal {
        /// Mean of the quantity, > 0.
        mean: f64,
        /// Standard deviation of the quantity, > 0.
        sd: f64,
    },
    /// Triangular on `[low, high]` with its peak at `mode`.
    Triangular {
        /// Lower end.
        low: f64,
        /// Peak, in `[low, high]`.
        mode: f64,
        /// Upper end, > `low`.
        high: f64,
    },
}

fn finite(field: &'static str, value: f64) -> Result<(), DistributionError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(DistributionError::new(
            field,
            value,
            "must be a finite number",
        ))
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), DistributionError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(DistributionError::new(field, value, "must be > 0"))
    }
}

fn ordered(low: f64, high: f64) -> Result<(), DistributionError> {
    finite("low", low)?;
    finite("high", high)?;
    if low < high {
        Ok(())
    } else {
        Err(DistributionError::new(
            "low",
            low,
            format!("must be < high = {high}"),
        ))
    }
}

/// Standard normal CDF `Phi(x)`, accurate where it is small (`x` very negative).
pub fn std_normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / SQRT_2)
}

/// Standard normal survival function `Q(x) = 1 - Phi(x)`, accurate where it is small.
pub fn std_normal_sf(x: f64) -> f64 {
    0.5 * erfc(x / SQRT_2)
}

/// Standard normal quantile `Phi^-1(p)` for `p` in `(0, 1)`, by `erfc_inv` on the smaller
/// tail (`1 - p` is exact for `p >= 0.5`), so both tails keep full relative accuracy.
pub fn std_normal_quantile(p: f64) -> f64 {
    if p < 0.5 {
        -SQRT_2 * erfc_inv(2.0 * p)
    } else {
        SQRT_2 * erfc_inv(2.0 * (1.0 - p))
    }
}

/// The standard normal quantile at the point with lower tail `p` and upper tail `q`
/// (`p + q = 1` mathematically), each given accurately: the smaller one is inverted.
fn std_normal_quantile_tails(p: f64, q: f64) -> f64 {
    if p <= q {
        -SQRT_2 * erfc_inv(2.0 * p)
    } else {
        SQRT_2 * erfc_inv(2.0 * q)
    }
}

fn std_normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Probability mass of `[a, b]` (standardised) under the standard normal, from whichever
/// tails are small.
fn std_normal_mass(a: f64, b: f64) -> f64 {
    if a >= 0.0 {
        std_normal_sf(a) - std_normal_sf(b)
    } else {
        std_normal_cdf(b) - std_normal_cdf(a)
    }
}

impl Distribution {
    /// Normal `N(mean, sd^2)`; `sd > 0`, both finite.
    pub fn normal(mean: f64, sd: f64) -> Result<Self, DistributionError> {
        let d = Self::Normal { mean, sd };
        d.check().map(|()| d)
    }

    /// Normal `N(mean, sd^2)` truncated to `[low, high]`; `sd > 0`, `low < high`, all finite, and
    /// the parent normal must put more than [`MIN_TRUNCATED_MASS`] inside `[low, high]`.
    pub fn truncated_normal(
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
    ) -> Result<Self, DistributionError> {
        let d = Self::TruncatedNormal {
            mean,
            sd,
            low,
            high,
        };
        d.check().map(|()| d)
    }

    /// Uniform on `[low, high]`; `low < high`, both finite.
    pub fn uniform(low: f64, high: f64) -> Result<Self, DistributionError> {
        let d = Self::Uniform { low, high };
        d.check().map(|()| d)
    }

    /// Log-normal with mean `mean > 0` and standard deviation `sd > 0` of the quantity itself.
    pub fn lognormal(mean: f64, sd: f64) -> Result<Self, DistributionError> {
        let d = Self::LogNormal { mean, sd };
        d.check().map(|()| d)
    }

    /// Triangular on `[low, high]` with peak `mode`; `low <= mode <= high`, `low < high`.
    pub fn triangular(low: f64, mode: f64, high: f64) -> Result<Self, DistributionError> {
        let d = Self::Triangular { low, mode, high };
        d.check().map(|()| d)
    }

    /// Checks the parameters (the rules of the constructors), naming the first offending field.
    pub fn check(&self) -> Result<(), DistributionError> {
        match *self {
            Self::Normal { mean, sd } => {
                finite("mean", mean)?;
                positive("sd", sd)
            }
            Self::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                finite("mean", mean)?;
                positive("sd", sd)?;
                ordered(low, high)?;
                let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                let mass = std_normal_mass(a, b);
                if mass > MIN_TRUNCATED_MASS {
                    Ok(())
                } else {
                    // name the bound on the far side of the mean
                    let (field, value) = if a > 0.0 {
                        ("low", low)
                    } else {
                        ("high", high)
                    };
                    Err(DistributionError::new(
                        field,
                        value,
                        format!(
                            "the normal(mean = {mean}, sd = {sd}) puts {mass:e} of its mass in \
                             [low, high] = [{low}, {high}], not more than {MIN_TRUNCATED_MASS:e}"
                        ),
                    ))
                }
            }
            Self::Uniform { low, high } => ordered(low, high),
            Self::LogNormal { mean, sd } => {
                positive("mean", mean)?;
                positive("sd", sd)
            }
            Self::Triangular { low, mode, high } => {
                ordered(low, high)?;
                finite("mode", mode)?;
                if (low..=high).contains(&mode) {
                    Ok(())
                } else {
                    Err(DistributionError::new(
                        "mode",
                        mode,
                        format!("must lie in [low, high] = [{low}, {high}]"),
                    ))
                }
            }
        }
    }

    /// `(mu, sigma)` of the log of a [`Distribution::LogNormal`] with mean `m`, sd `s`:
    /// `sigma^2 = ln(1 + s^2/m^2)`, `mu = ln m - sigma^2/2 = ln(m^2/sqrt(m^2 + s^2))`.
    pub fn lognormal_log_params(m: f64, s: f64) -> (f64, f64) {
        let r = s / m;
        let sigma2 = (r * r).ln_1p();
        (m.ln() - 0.5 * sigma2, sigma2.sqrt())
    }

    /// The inverse CDF at `u` in `(0, 1)` (`u = 0` or `1` give the ends of the support,
    /// infinite for the normal and the log-normal's upper end).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Self::Normal { mean, sd } => mean + sd * std_normal_quantile(u),
            Self::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                // The quantile z solves Phi(z) = (1-u) Phi(a) + u Phi(b); equivalently
                // Q(z) = (1-u) Q(a) + u Q(b). Both right-hand sides are sums of positive
                // terms (no cancellation); the smaller one is inverted, so the tails where
                // Phi(a), Phi(b) are both near 1 (or both near 0) stay accurate.
                let p = (1.0 - u) * std_normal_cdf(a) + u * std_normal_cdf(b);
                let q = (1.0 - u) * std_normal_sf(a) + u * std_normal_sf(b);
                let z = std_normal_quantile_tails(p, q);
                (mean + sd * z).clamp(low, high)
            }
            Self::Uniform { low, high } => low + u * (high - low),
            Self::LogNormal { mean, sd } => {
                let (mu, sigma) = Self::lognormal_log_params(mean, sd);
                (mu + sigma * std_normal_quantile(u)).exp()
            }
            Self::Triangular { low, mode, high } => {
                let width = high - low;
                let f_mode = (mode - low) / width;
                if u <= f_mode {
                    low + (u * width * (mode - low)).sqrt()
                } else {
                    high - ((1.0 - u) * width * (high - mode)).sqrt()
                }
            }
        }
    }

    /// The CDF at `x`.
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Self::Normal { mean, sd } => std_normal_cdf((x - mean) / sd),
            Self::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                if x <= low {
                    0.0
                } else if x >= high {
                    1.0
                } else {
                    let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                    std_normal_mass(a, (x - mean) / sd) / std_normal_mass(a, b)
                }
            }
            Self::Uniform { low, high } => ((x - low) / (high - low)).clamp(0.0, 1.0),
            Self::LogNormal { mean, sd } => {
                if x <= 0.0 {
                    0.0
                } else {
                    let (mu, sigma) = Self::lognormal_log_params(mean, sd);
                    std_normal_cdf((x.ln() - mu) / sigma)
                }
            }
            Self::Triangular { low, mode, high } => {
                if x <= low {
                    0.0
                } else if x >= high {
                    1.0
                } else if x <= mode {
                    (x - low) * (x - low) / ((high - low) * (mode - low))
                } else {
                    1.0 - (high - x) * (high - x) / ((high - low) * (high - mode))
                }
            }
        }
    }

    /// The mean of the distribution (for the truncated normal, of the truncated one).
    pub fn mean(&self) -> f64 {
        match *self {
            Self::Normal { mean, .. } | Self::LogNormal { mean, .. } => mean,
            Self::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                let z = std_normal_mass(a, b);
                mean + sd * (std_normal_pdf(a) - std_normal_pdf(b)) / z
            }
            Self::Uniform { low, high } => 0.5 * (low + high),
            Self::Triangular { low, mode, high } => (low + mode + high) / 3.0,
        }
    }

    /// The standard deviation of the distribution (for the truncated normal, of the truncated
    /// one).
    pub fn sd(&self) -> f64 {
        match *self {
            Self::Normal { sd, .. } | Self::LogNormal { sd, .. } => sd,
            Self::TruncatedNormal {
                mean,
                sd,
                low,
                high,
            } => {
                let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                let z = std_normal_mass(a, b);
                let (pa, pb) = (std_normal_pdf(a), std_normal_pdf(b));
                let shift = (pa - pb) / z;
                sd * (1.0 + (a * pa - b * pb) / z - shift * shift).sqrt()
            }
            Self::Uniform { low, high } => (high - low) / 12f64.sqrt(),
            Self::Triangular { low, mode, high } => {
                ((low * low + mode * mode + high * high - low * mode - low * high - mode * high)
                    / 18.0)
                    .sqrt()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<Distribution> {
        vec![
            Distribution::normal(70_000.0, 1_750.0).unwrap(),
            Distribution::truncated_normal(1.0, 0.2, 0.8, 1.5).unwrap(),
            // both bounds far in the upper tail: Phi(a), Phi(b) ~ 1 - 4e-11
            Distribution::truncated_normal(0.0, 1.0, 6.5, 7.0).unwrap(),
            // and in the lower tail
            Distribution::truncated_normal(0.0, 1.0, -7.0, -6.5).unwrap(),
            Distribution::uniform(-2.0, 3.0).unwrap(),
            Distribution::lognormal(2.0, 0.5).unwrap(),
            Distribution::triangular(1.0, 1.5, 4.0).unwrap(),
            Distribution::triangular(0.0, 0.0, 1.0).unwrap(),
        ]
    }

    #[test]
    fn normal_known_values() {
        let d = Distribution::normal(0.0, 1.0).unwrap();
        assert!((d.quantile(0.975) - 1.959963984540054).abs() < 1e-14);
        assert!((d.quantile(0.025) + 1.959963984540054).abs() < 1e-14);
        assert_eq!(d.quantile(0.5), 0.0);
        // scipy.stats.norm.ppf(1e-10) = -6.361340902404056
        assert!((d.quantile(1e-10) + 6.361340902404056).abs() < 1e-12);
        // scipy.stats.norm.ppf(1 - 1e-10) = 6.361340889697422 (1 - 1e-10 rounds in doubles)
        assert!((d.quantile(1.0 - 1e-10) - 6.361340889697422).abs() < 1e-9);
        let d = Distribution::normal(70_000.0, 1_750.0).unwrap();
        assert!((d.quantile(0.975) - (70_000.0 + 1_750.0 * 1.959963984540054)).abs() < 1e-9);
    }

    #[test]
    fn quantile_inverts_cdf() {
        for d in all() {
            for k in 1..1000 {
                let u = k as f64 / 1000.0;
                let x = d.quantile(u);
                let back = d.cdf(x);
                assert!(
                    (back - u).abs() < 1e-12,
                    "{d:?}: u = {u}, x = {x}, cdf = {back}"
                );
            }
        }
    }

    /// Against `scipy.stats.truncnorm.ppf(u, 6.5, 7)` (scipy 1.17), a window where the naive
    /// `Phi(low) + u (Phi(high) - Phi(low))` keeps 5 of its 16 digits (`Phi(6.5) = 1 - 4e-11`).
    #[test]
    fn truncated_normal_tails() {
        let d = Distribution::truncated_normal(0.0, 1.0, 6.5, 7.0).unwrap();
        let want = [
            (1e-6, 6.500000145642956),
            (0.1, 6.515301137650495),
            (0.5, 6.598836078823299),
            (0.9, 6.801748897866897),
            (1.0 - 1e-6, 6.999995743754338),
        ];
        for (u, x) in want {
            assert!(
                (d.quantile(u) - x).abs() < 1e-12,
                "u = {u}: {} vs {x}",
                d.quantile(u)
            );
        }
        // mirror image in the lower tail
        let m = Distribution::truncated_normal(0.0, 1.0, -7.0, -6.5).unwrap();
        for (u, x) in want {
            assert!((m.quantile(1.0 - u) + x).abs() < 1e-12);
        }
        // mass 7.6e-24: refused, but the quantile formula itself would still hold there
        let far = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            low: 10.0,
            high: 10.5,
        };
        assert!(far.check().is_err());
        let xs: Vec<f64> = [1e-6, 0.5, 1.0 - 1e-6]
            .iter()
            .map(|&u| far.quantile(u))
            .collect();
        assert!(xs.windows(2).all(|w| w[0] < w[1]) && xs[0] > 10.0 && xs[2] < 10.5);
    }

    #[test]
    fn lognormal_conversion() {
        let (m, s) = (2.0, 0.5);
        let (mu, sigma) = Distribution::lognormal_log_params(m, s);
        assert!((mu - (m * m / (m * m + s * s).sqrt()).ln()).abs() < 1e-15);
        assert!((sigma * sigma - (1.0 + s * s / (m * m)).ln()).abs() < 1e-15);
        assert!(((mu + 0.5 * sigma * sigma).exp() - m).abs() < 1e-14);
        let var = ((sigma * sigma).exp() - 1.0) * (2.0 * mu + sigma * sigma).exp();
        assert!((var.sqrt() - s).abs() < 1e-14);
        // median = exp(mu)
        let d = Distribution::lognormal(m, s).unwrap();
        assert!((d.quantile(0.5) - mu.exp()).abs() < 1e-14);
    }

    /// Mean and sd of the quantiles at the midpoints of n equal cells (a deterministic
    /// stand-in for many uniform draws) match the distribution's.
    #[test]
    fn moments_of_quantiles() {
        let n = 200_000;
        for d in all() {
            let xs: Vec<f64> = (0..n)
                .map(|i| d.quantile((i as f64 + 0.5) / n as f64))
                .collect();
            let mean = xs.iter().sum::<f64>() / n as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let (m, s) = (d.mean(), d.sd());
            assert!((mean - m).abs() < 1e-4 * s, "{d:?}: mean {mean} vs {m}");
            // the normal tails beyond the outermost cell are missing: 2e-3 relative
            assert!(
                (var.sqrt() - s).abs() < 2e-3 * s,
                "{d:?}: sd {} vs {s}",
                var.sqrt()
            );
        }
    }

    #[test]
    fn truncated_normal_moments_closed_form() {
        // the untruncated limit and the symmetric case, in closed form
        let wide = Distribution::truncated_normal(1.0, 0.2, -100.0, 100.0).unwrap();
        assert!((wide.mean() - 1.0).abs() < 1e-15 && (wide.sd() - 0.2).abs() < 1e-15);
        let sym = Distribution::truncated_normal(0.0, 1.0, -1.0, 1.0).unwrap();
        assert!(sym.mean().abs() < 1e-16);
        // Var = 1 - 2 phi(1) / (2 Phi(1) - 1) for the standard normal on [-1, 1]
        let want = 1.0 - 2.0 * std_normal_pdf(1.0) / (2.0 * std_normal_cdf(1.0) - 1.0);
        assert!((sym.sd() - want.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn validation_names_the_field() {
        let e = Distribution::normal(1.0, 0.0).unwrap_err();
        assert_eq!((e.field, e.value), ("sd", 0.0));
        assert_eq!(e.to_string(), "sd = 0: must be > 0");
        let e = Distribution::normal(f64::NAN, 1.0).unwrap_err();
        assert_eq!(e.field, "mean");
        let e = Distribution::uniform(2.0, 2.0).unwrap_err();
        assert_eq!(
            (e.field, e.to_string().as_str()),
            ("low", "low = 2: must be < high = 2")
        );
        let e = Distribution::uniform(0.0, f64::INFINITY).unwrap_err();
        assert_eq!(e.field, "high");
        let e = Distribution::lognormal(-1.0, 1.0).unwrap_err();
        assert_eq!(e.field, "mean");
        let e = Distribution::lognormal(1.0, -1.0).unwrap_err();
        assert_eq!(e.field, "sd");
        let e = Distribution::triangular(0.0, 2.0, 1.0).unwrap_err();
        assert_eq!((e.field, e.value), ("mode", 2.0));
        let e = Distribution::triangular(1.0, 1.0, 1.0).unwrap_err();
        assert_eq!(e.field, "low");
        assert!(Distribution::triangular(0.0, 1.0, 1.0).is_ok());
        // 40 sd above the mean: mass ~ 1e-350 = 0
        let e = Distribution::truncated_normal(0.0, 1.0, 40.0, 41.0).unwrap_err();
        assert_eq!(e.field, "low");
        assert!(e.rule.contains("mass"), "{e}");
        let e = Distribution::truncated_normal(0.0, 1.0, -41.0, -40.0).unwrap_err();
        assert_eq!(e.field, "high");
        // a narrow window at the mean keeps its (small) mass
        assert!(Distribution::truncated_normal(0.0, 1.0, 0.0, 1e-9).is_ok());
        let e = Distribution::truncated_normal(0.0, -1.0, 0.0, 1.0).unwrap_err();
        assert_eq!(e.field, "sd");
    }
}
