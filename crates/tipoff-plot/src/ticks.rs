//! Axis ticks: "nice" steps (1, 2, 2.5, 5 x 10^k), log-axis ticks at 1, 2, 5 x 10^k, and the
//! axis as a plotters coordinate; the tick labels are [`crate::format`]'s.

use crate::format::{shortest, Fixed};

/// A nice step near `span / target`: 1, 2, 2.5 or 5 times a power of ten.
pub(crate) fn nice_step(span: f64, target: usize) -> f64 {
    let raw = (span / target.max(1) as f64).abs();
    if !raw.is_finite() || raw == 0.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let m = raw / mag;
    let nice = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|&c| c >= m * (1.0 - 1e-9))
        .unwrap_or(10.0);
    nice * mag
}

/// The nice step (1, 2, 2.5, 5 x 10^k) that cuts `span` into the number of intervals nearest
/// `target`.
pub(crate) fn nice_step_near(span: f64, target: usize) -> f64 {
    let raw = (span / target.max(1) as f64).abs();
    if !raw.is_finite() || raw == 0.0 {
        return 1.0;
    }
    let k = raw.log10().floor() as i32;
    let mut best = (f64::INFINITY, 1.0);
    for e in [k - 1, k, k + 1] {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let step = m * 10f64.powi(e);
            let miss = (span.abs() / step - target as f64).abs();
            if miss < best.0 - 1e-9 {
                best = (miss, step);
            }
        }
    }
    best.1
}

/// The multiples of `step` in `[lo, hi]` (computed as `k * step`, never by accumulation; values
/// within 1e-9 step of zero are zero).
pub(crate) fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let tol = step * 1e-9;
    let k0 = ((lo - tol) / step).ceil() as i64;
    let k1 = ((hi + tol) / step).floor() as i64;
    if k1 < k0 || k1 - k0 > 10_000 {
        return Vec::new();
    }
    (k0..=k1)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < tol {
                0.0
            } else {
                v
            }
        })
        .collect()
}

/// One axis as drawn: the coordinate space (log10 of the data for a log axis), its range and
/// its tick positions, and how to label them.
#[derive(Clone, Debug)]
pub(crate) struct Axis {
    /// Log axis: coordinates are log10 of the data.
    pub log: bool,
    /// Range in axis coordinates.
    pub lo: f64,
    /// Range in axis coordinates.
    pub hi: f64,
    /// Tick positions in axis coordinates.
    pub ticks: Vec<f64>,
    format: Fixed,
}

impl Axis {
    /// A data value in axis coordinates (NaN where a log axis cannot show it).
    pub(crate) fn fwd(log: bool, v: f64) -> f64 {
        if !log {
            v
        } else if v > 0.0 {
            v.log10()
        } else {
            f64::NAN
        }
    }

    /// An axis over the data range `[lo, hi]` (in axis coordinates), padded by `pad` of the
    /// span on each side, with about `target` ticks.
    pub(crate) fn new(log: bool, lo: f64, hi: f64, pad: f64, target: usize) -> Self {
        let (mut lo, mut hi) = (lo, hi);
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            let w = if log {
                0.5
            } else if lo != 0.0 {
                lo.abs() * 0.1
            } else {
                1.0
            };
            lo -= w;
            hi += w;
        }
        let span = hi - lo;
        let (lo, hi) = (lo - pad * span, hi + pad * span);
        if log {
            let span = hi - lo;
            let mults: &[f64] = if span <= 1.2 {
                &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
            } else if span <= 3.5 {
                &[1.0, 2.0, 5.0]
            } else {
                &[1.0]
            };
            let step_dec = if span > 12.0 {
                (span / 8.0).ceil() as i64
            } else {
                1
            };
            let mut ticks = Vec::new();
            let mut k = (lo.floor() as i64) - 1;
            while (k as f64) <= hi.ceil() {
                if k.rem_euclid(step_dec) == 0 {
                    for m in mults {
                        let t = m.log10() + k as f64;
                        if t >= lo - 1e-9 && t <= hi + 1e-9 {
                            ticks.push(t);
                        }
                    }
                }
                k += 1;
            }
            Axis {
                log,
                lo,
                hi,
                ticks,
                format: Fixed::new(1.0, 1.0),
            }
        } else {
            let step = nice_step_near(hi - lo, target);
            Axis {
                log,
                lo,
                hi,
                ticks: multiples(lo, hi, step),
                format: Fixed::new(step, lo.abs().max(hi.abs())),
            }
        }
    }

    /// An axis of `n` categories at 0, 1, ..., n - 1, half a step of room at each end, without
    /// ticks (the chart labels the categories itself).
    pub(crate) fn categories(n: usize) -> Self {
        Axis {
            log: false,
            lo: -0.5,
            hi: n as f64 - 0.5,
            ticks: Vec::new(),
            format: Fixed::new(1.0, 1.0),
        }
    }

    /// The label of a tick at `t` (axis coordinates).
    pub(crate) fn label(&self, t: f64) -> String {
        if self.log {
            shortest(10f64.powf(t))
        } else {
            self.format.text(t)
        }
    }
}

/// The axis as a plotters coordinate: linear in axis coordinates, key points at the ticks
/// (labels come from [`Axis::label`] through the mesh's label formatter).
impl plotters::coord::ranged1d::Ranged for Axis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let f = (*value - self.lo) / (self.hi - self.lo);
        let len = limit.1 - limit.0;
        if len == 0 || !f.is_finite() {
            return limit.1;
        }
        limit.0 + (f64::from(len) * f + 1e-3).floor() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_ticks_and_labels_are_nice() {
        assert_eq!(nice_step(1.0, 10), 0.1);
        assert_eq!(nice_step(7.0, 7), 1.0);
        assert_eq!(nice_step(0.69, 7), 0.1);
        assert_eq!(nice_step(23.0, 10), 2.5);
        assert_eq!(nice_step_near(6.0, 10), 0.5);
        assert_eq!(nice_step_near(2.3, 10), 0.25);
        assert_eq!(nice_step_near(23_000.0, 10), 2500.0);
        let t = multiples(-0.05, 0.72, 0.1);
        assert_eq!(t.len(), 8);
        assert_eq!(t[0], 0.0);
        let f = Fixed::new(0.1, 0.7);
        let labels: Vec<String> = t.iter().map(|v| f.text(*v)).collect();
        assert_eq!(
            labels,
            ["0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"]
        );
        assert_eq!(Fixed::new(2.5, 10.0).text(7.5), "7.5");
        assert_eq!(Fixed::new(5.0, 10.0).text(-0.0), "0");
        assert_eq!(Fixed::new(2e4, 1e5).text(60000.0), "60000");
        assert_eq!(Fixed::new(2e5, 2e6).text(1.2e6), "1.2e6");
        assert_eq!(shortest(0.30000000000000004), "0.3");
        let a = Axis::new(true, -1.0, 1.0, 0.0, 7);
        let labels: Vec<String> = a.ticks.iter().map(|t| a.label(*t)).collect();
        assert_eq!(labels, ["0.1", "0.2", "0.5", "1", "2", "5", "10"]);
    }
}
