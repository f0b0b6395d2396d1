//! Numeric axis values: linear and logarithmic ranges, computed by index.
//!
//! Value `i` of `n` intervals between `from` and `to` is computed on its own from the index,
//! never by adding a step repeatedly (which accumulates round-off):
//!
//! - linear: `v_i = (from (n - i) + to i) / n`,
//! - log:    `v_i = 10^((log10(from) (n - i) + log10(to) i) / n)`,
//!
//! then rounded to 15 significant digits, so that a decimal grid comes out as the decimals one
//! would write (`2.05`, not `2.0500000000000003`; any decimal of at most 15 digits is exact
//! after the rounding). The end points are `from` and `to` exactly.

use serde::{Deserialize, Serialize};

/// Spacing of a range.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Equal differences.
    #[default]
    Linear,
    /// Equal ratios (both ends must be > 0).
    Log,
}

/// Round to 15 significant decimal digits (the most that every f64 round-trips).
pub fn round15(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    format!("{v:.14e}").parse().unwrap_or(v)
}

/// The `n + 1` values of `n` equal intervals from `from` to `to`, by index.
pub fn range(from: f64, to: f64, n: usize, scale: Scale) -> Vec<f64> {
    assert!(n >= 1, "a range needs at least one interval");
    (0..=n)
        .map(|i| {
            if i == 0 {
                return from;
            }
            if i == n {
                return to;
            }
            let (a, b) = ((n - i) as f64, i as f64);
            let v = match scale {
                Scale::Linear => (from * a + to * b) / n as f64,
                Scale::Log => 10f64.powf((from.log10() * a + to.log10() * b) / n as f64),
            };
            round15(v)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_values_are_the_decimals_by_index() {
        let v = range(2.0, 4.0, 40, Scale::Linear);
        assert_eq!(v.len(), 41);
        for (i, x) in v.iter().enumerate() {
            let expected: f64 = format!("{:.2}", 2.0 + 0.05 * i as f64).parse().unwrap();
            assert_eq!(*x, expected, "index {i}");
        }
        assert_eq!(v[1], 2.05);
        assert_eq!(v[6], 2.3);
        assert_eq!(v[40], 4.0);
    }

    #[test]
    fn linear_guideway_lengths_exact() {
        let v = range(4.0, 12.0, 80, Scale::Linear);
        assert_eq!(v[0], 4.0);
        assert_eq!(v[1], 4.1);
        assert_eq!(v[3], 4.3);
        assert_eq!(v[37], 7.7);
        assert_eq!(v[40], 8.0);
        assert_eq!(v[79], 11.9);
        assert_eq!(v[80], 12.0);
        // Accumulating the step would not give these: 4.0 + 0.1 * 3 != 4.3 in f64 steps.
        let mut acc = 4.0;
        for _ in 0..3 {
            acc += 0.1;
        }
        assert_ne!(acc, 4.3);
    }

    #[test]
    fn descending_and_fractional_ends() {
        let v = range(1.0, 0.1, 9, Scale::Linear);
        assert_eq!(v, [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1]);
        let v = range(0.1, 0.3, 2, Scale::Linear);
        assert_eq!(v, [0.1, 0.2, 0.3]);
    }

    #[test]
    fn log_values_by_index() {
        let v = range(0.1, 10.0, 40, Scale::Log);
        assert_eq!(v.len(), 41);
        assert_eq!(v[0], 0.1);
        assert_eq!(v[20], 1.0);
        assert_eq!(v[40], 10.0);
        assert_eq!(v[10], round15(10f64.powf(-0.5)));
        // Equal ratios.
        for w in v.windows(2) {
            assert!((w[1] / w[0] - 10f64.powf(0.05)).abs() < 1e-13);
        }
        let v = range(1.0, 1000.0, 3, Scale::Log);
        assert_eq!(v, [1.0, 10.0, 100.0, 1000.0]);
    }

    #[test]
    fn round15_keeps_short_decimals_and_ends() {
        assert_eq!(round15(0.1 + 0.2), 0.3);
        assert_eq!(round15(2.0500000000000003), 2.05);
        assert_eq!(round15(0.0), 0.0);
        assert_eq!(round15(-1.5), -1.5);
        assert_eq!(round15(1.2e15), 1.2e15);
        assert!(round15(f64::NAN).is_nan());
        let x = 1.0 / 3.0;
        assert!((round15(x) - x).abs() < 1e-15);
    }
}
