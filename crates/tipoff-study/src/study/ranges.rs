//! Where a parameter axis's values come from, and a range checked into its values: a list
//! (`values = [...]`), an inline range table (`values = { from, to, ... }`) or the axis's own
//! range keys, `steps` intervals (or `points` values) from `from` to `to`, linear or log
//! ([`crate::axis::range`]), whole numbers for an integer parameter.

use super::caps::HARD_MAX_POINTS;
use super::check::Builder;
use super::grid::AxisKind;
use super::schema::{AxisSpec, RangeSpec};
use crate::axis::{self, Scale};
use crate::error::StudyError;
use crate::overrides;
use crate::text::{join, num, toml_text};

/// Where the values of a parameter axis come from.
pub(super) enum Source {
    /// `values = [...]`.
    List(Vec<toml::Value>),
    /// A range, given at `key`: `axis[a]` (its own keys) or `axis[a].values` (inline table).
    Range { key: String, range: RangeSpec },
}

impl Builder<'_> {
    /// Where a parameter axis's values come from: `values = [...]`, an inline range table
    /// `values = { from, to, ... }`, or the axis's own range keys.
    pub(super) fn value_source(&self, a: usize, spec: &AxisSpec) -> Result<Source, StudyError> {
        let at = |k: &str| format!("axis[{a}].{k}");
        match &spec.values {
            Some(toml::Value::Array(v)) => {
                #[rustfmt::skip]
                let rules = [
                    (spec.scale.is_some(), at("scale"), "`scale` applies to ranges only"),
                    (v.is_empty(), at("values"), "needs at least one value"),
                ];
                self.refuse_first(&rules)?;
                Ok(Source::List(v.clone()))
            }
            Some(t @ toml::Value::Table(_)) => {
                let range: RangeSpec = t.clone().try_into().map_err(|e: toml::de::Error| {
                    self.err(at("values"), e.message().to_string())
                })?;
                if spec.scale.is_some() {
                    return Err(
                        self.err(at("scale"), "give `scale` inside the `values` range table")
                    );
                }
                Ok(Source::Range {
                    key: at("values"),
                    range,
                })
            }
            Some(other) => Err(self.err(
                at("values"),
                format!(
                    "expected an array of values or a range table {{ from, to, steps }}, not {}",
                    toml_text(other)
                ),
            )),
            None => Ok(Source::Range {
                key: format!("axis[{a}]"),
                range: RangeSpec {
                    from: spec.from,
                    to: spec.to,
                    steps: spec.steps,
                    points: spec.points,
                    scale: spec.scale,
                },
            }),
        }
    }

    /// The values of a range given at `key` (see [`axis::range`]) and how they were given:
    /// `n` intervals from `from` to `to`, whole numbers for an integer parameter.
    pub(super) fn range(
        &self,
        key: &str,
        r: &RangeSpec,
        a: usize,
        kind: &AxisKind,
        param: &str,
    ) -> Result<(Vec<toml::Value>, String), StudyError> {
        let k = |f: &str| join(key, f);
        let (Some(from), Some(to)) = (r.from, r.to) else {
            let missing = if r.from.is_none() { "from" } else { "to" };
            return Err(self.err(k(missing), format!("a range needs `{missing}`")));
        };
        let (f, t) = (num(from), num(to));
        #[rustfmt::skip]
        let ends = [
            (!from.is_finite(), k("from"), format!("must be a finite number, not {f}")),
            (!to.is_finite(), k("to"), format!("must be a finite number, not {t}")),
        ];
        self.refuse_first(&ends)?;
        let n = self.intervals(key, r)?;
        let scale = r.scale.unwrap_or_default();
        let log = scale == Scale::Log;
        let count = n as u128 + 1;
        let numeric = match kind {
            AxisKind::Param(p) => {
                overrides::default_at(p).is_some_and(|v| v.is_number() || v.is_null())
            }
            _ => true,
        };
        #[rustfmt::skip]
        let rules = [
            (from == to, k("to"), format!("must differ from `from` (both are {f})")),
            (log && from <= 0.0, k("from"), format!("a log range needs both ends > 0, not {f}")),
            (log && to <= 0.0, k("to"), format!("a log range needs both ends > 0, not {t}")),
            (n >= HARD_MAX_POINTS, k("steps"), format!("at most {HARD_MAX_POINTS} values per axis, not {count}")),
            (!numeric, format!("axis[{a}].param"), format!("`{param}` is not a number; list its values with `values = [...]`")),
        ];
        self.refuse_first(&rules)?;
        let integer = matches!(kind, AxisKind::Param(p) if overrides::default_at(p).is_some_and(|v| v.is_u64() || v.is_i64()));
        let values = axis::range(from, to, n, scale)
            .into_iter()
            .enumerate()
            .map(|(i, x)| match integer {
                true if x.fract() != 0.0 => Err(self.err(
                    k("steps"),
                    format!(
                        "`{param}` takes whole numbers, but value {i} of the range is {}",
                        num(x)
                    ),
                )),
                true => Ok(toml::Value::Integer(x as i64)),
                false => Ok(toml::Value::Float(x)),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let scale_text = match scale {
            Scale::Linear => "linear",
            Scale::Log => "log",
        };
        let how = format!("{count} values, {f} .. {t} ({scale_text}, {n} intervals)");
        Ok((values, how))
    }

    /// The number of intervals of a range at `key`: `steps`, or `points - 1`.
    fn intervals(&self, key: &str, r: &RangeSpec) -> Result<usize, StudyError> {
        let k = |f: &str| join(key, f);
        match (r.steps, r.points) {
            (Some(_), Some(_)) => Err(self.err(
                k("points"),
                "give `steps` (intervals) or `points` (values), not both",
            )),
            (Some(s), None) if s >= 1 => Ok(s),
            (Some(s), None) => Err(self.err(
                k("steps"),
                format!("must be >= 1 (the number of intervals), not {s}"),
            )),
            (None, Some(p)) if p >= 2 => Ok(p - 1),
            (None, Some(p)) => Err(self.err(
                k("points"),
                format!("must be >= 2 (the number of values, ends included), not {p}"),
            )),
            (None, None) => Err(self.err(
                k("steps"),
                "a range needs `steps` (intervals) or `points` (values)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn numbers_in_messages_are_short() {
        let p = plan("[study]\non_invalid = \"record\"\n[[axis]]\nparam = \"p_max\"\nfrom = 1e300\nto = 1e308\nsteps = 2\n").unwrap();
        assert!(
            p.axes[0]
                .spec
                .starts_with("3 values, 1e300 .. 1e308 (linear, 2 intervals)"),
            "{}",
            p.axes[0].spec
        );
        let p = plan("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 80\n").unwrap();
        assert!(
            p.axes[0]
                .spec
                .starts_with("81 values, 4 .. 12 (linear, 80 intervals): 4.0, 4.1"),
            "{}",
            p.axes[0].spec
        );
        let cases = [
            ("[[axis]]\nparam = \"mass_ratio\"\nfrom = -1e308\nto = 1.0\nsteps = 2\nscale = \"log\"\n", "axis[0].from", "a log range needs both ends > 0, not -1e308"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 5e-324\nto = 5e-324\nsteps = 2\n", "axis[0].to", "must differ from `from` (both are 5e-324)"),
            ("[[axis]]\nparam = \"n_v\"\nfrom = 0\nto = 1e-7\nsteps = 2\n", "axis[0].steps", "`n_v` takes whole numbers, but value 1 of the range is 5e-8"),
            ("[[axis]]\nparam = \"mass_ratio\"\nvalues = [1, -1e-320]\n", "axis[0].values[1]", "a mass_ratio must be a number > 0, not -1e-320"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 1.0\nto = inf\nsteps = 2\n", "axis[0].to", "must be a finite number, not inf"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 1.0\nto = 2.0\nsteps = 200000\n", "axis[0].steps", "at most 200000 values per axis, not 200001"),
        ];
        for (text, key, reason) in cases {
            let (k, r) = key_of(plan(text).unwrap_err());
            assert_eq!((k.as_str(), r.contains(reason)), (key, true), "{text}: {r}");
        }
    }
}
