//! `[limits]`: `output = { abs_max = .., min = .., max = .. }`, each a [`Limit`] on a
//! numeric output among the table's columns, whose exceedance a sampled design counts and
//! which a two-dimensional grid study's contour maps draw.

use super::check::Builder;
use super::sampled::Limit;
use crate::error::StudyError;
use crate::outputs::{self, Output};
use crate::overrides;
use crate::text::{excerpt, num, toml_text};

impl Builder<'_> {
    /// `[limits]`: `output = { abs_max = .., min = .., max = .. }`, each output among the
    /// table's columns and numeric.
    pub(super) fn limits(
        &self,
        t: &toml::Table,
        columns: &[&'static Output],
    ) -> Result<Vec<Limit>, StudyError> {
        t.iter()
            .map(|(name, v)| self.limit(name, v, columns))
            .collect()
    }

    /// One entry `name = v` of `[limits]`: a numeric output among the columns, and a table of
    /// at least one bound, `min` below `max`.
    fn limit(
        &self,
        name: &str,
        v: &toml::Value,
        columns: &[&'static Output],
    ) -> Result<Limit, StudyError> {
        let key = format!("limits.{name}");
        let output = outputs::find(name).ok_or_else(|| {
            self.err(
                &key,
                format!(
                    "unknown output `{}`{}",
                    excerpt(name),
                    overrides::suggest(name, outputs::CATALOG.iter().map(|o| o.name))
                ),
            )
        })?;
        if output.flag {
            return Err(self.err(
                &key,
                format!("`{name}` is a flag, not a number; its frequency is in the table"),
            ));
        }
        if !columns.contains(&output) {
            return Err(self.err(
                &key,
                format!("`{name}` is not among outputs.columns; add it there"),
            ));
        }
        let toml::Value::Table(bounds) = v else {
            return Err(self.err(
                &key,
                "expected a table such as { abs_max = 30.0 } (keys abs_max, min, max)",
            ));
        };
        let mut limit = Limit {
            output,
            min: None,
            max: None,
            abs_max: None,
        };
        for (k, b) in bounds {
            self.bound(&key, k, b, &mut limit)?;
        }
        if let (Some(lo), Some(hi)) = (limit.min, limit.max) {
            if lo >= hi {
                return Err(self.err(
                    format!("{key}.max"),
                    format!("must exceed min ({}), not {}", num(lo), num(hi)),
                ));
            }
        }
        if limit.min.is_none() && limit.max.is_none() && limit.abs_max.is_none() {
            return Err(self.err(&key, "give at least one bound: abs_max, min or max"));
        }
        Ok(limit)
    }

    /// One bound `k = b` of the limit at `key`: a finite number, `abs_max` not negative.
    fn bound(
        &self,
        key: &str,
        k: &str,
        b: &toml::Value,
        limit: &mut Limit,
    ) -> Result<(), StudyError> {
        let bk = format!("{key}.{k}");
        let x = b
            .as_float()
            .or_else(|| b.as_integer().map(|i| i as f64))
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                self.err(
                    &bk,
                    format!("must be a finite number, not {}", toml_text(b)),
                )
            })?;
        match k {
            "abs_max" if x < 0.0 => {
                return Err(self.err(
                    &bk,
                    format!("a bound on a magnitude must be >= 0, not {}", num(x)),
                ))
            }
            "abs_max" => limit.abs_max = Some(x),
            "min" => limit.min = Some(x),
            "max" => limit.max = Some(x),
            other => {
                return Err(self.err(
                    &bk,
                    format!(
                        "unknown bound `{}`{}; the bounds are abs_max, min, max",
                        excerpt(other),
                        overrides::suggest(other, ["abs_max", "min", "max"])
                    ),
                ))
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::study::testing::plan;

    #[test]
    fn a_grid_study_keeps_its_limits_for_the_maps() {
        let p = plan(
            "[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0, 3.5]\n[limits]\ntheta_dot_deg = { abs_max = 20.0 }\n",
        )
        .unwrap();
        assert!(p.sampling.is_none());
        assert_eq!(p.limits.len(), 1);
        assert_eq!(p.limits[0].text(), "|theta_dot_deg| > 20");
        assert!(p.limits[0].exceeded(-20.5) && !p.limits[0].exceeded(20.0));
    }
}
