//! How many points a study may have: the caps, and the count of a study's points (grid
//! points times sample rows) checked against its cap in integers, before anything is
//! expanded.

use super::check::Builder;
use super::grid::{shape_text, Axis, Dim};
use crate::error::StudyError;

/// Default cap on the number of points of a study.
pub const DEFAULT_MAX_POINTS: usize = 20_000;
/// Largest cap of a study run on one machine, and the most launches one process makes.
pub const HARD_MAX_POINTS: usize = 200_000;
/// Largest cap a study may set when it is run sharded (`sweep run --shard K/N`):
/// above [`HARD_MAX_POINTS`] a process launches at most that many points (the run refuses
/// more, `crate::run::shard`), so a larger grid runs only in shards. Every shard expands the
/// whole plan: ~1.6 KB of memory a point (studies/README.md, "On a cluster").
pub const SHARDED_MAX_POINTS: usize = 1_000_000;

impl Builder<'_> {
    /// The number of points (grid points times the sample rows of a sampled design), counted
    /// in integers before anything is expanded: refused above the cap (`[study] max_points`)
    /// and when the count overflows.
    pub(super) fn grid_size(
        &self,
        axes: &[Axis],
        dims: &[Dim],
        rows: Option<usize>,
        max_points: Option<usize>,
    ) -> Result<usize, StudyError> {
        let cap = match max_points {
            Some(m) if m == 0 || m > SHARDED_MAX_POINTS => {
                return Err(self.err(
                    "study.max_points",
                    format!("must lie in 1..={SHARDED_MAX_POINTS}, not {m}"),
                ))
            }
            Some(m) => m,
            None => DEFAULT_MAX_POINTS,
        };
        let count = dims
            .iter()
            .try_fold(rows.unwrap_or(1), |acc, d| acc.checked_mul(d.len));
        let shape = match rows {
            Some(r) => format!("{} x {r} samples", shape_text(axes, dims)),
            None => shape_text(axes, dims),
        };
        let raise =
            format!("; raise study.max_points (at most {HARD_MAX_POINTS}, or {SHARDED_MAX_POINTS} run sharded) if that is meant");
        let reason = match count {
            Some(n) if n <= cap => return Ok(n),
            Some(n) if cap < SHARDED_MAX_POINTS => {
                format!("the grid has {n} points ({shape}), above the cap of {cap}{raise}")
            }
            Some(n) => {
                format!("the grid has {n} points ({shape}), above the cap of {cap}; split the study")
            }
            None => format!(
                "the grid's number of points ({shape}) overflows a {}-bit count (it exceeds {}), far above the cap of {cap}; split the study",
                usize::BITS,
                usize::MAX
            ),
        };
        Err(self.err("study.max_points", reason))
    }
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn cap_is_checked_before_expansion() {
        let e = plan(
            "[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\npoints = 1000\n[[axis]]\nparam = \"d\"\nfrom = 3.0\nto = 3.5\npoints = 1000\n",
        )
        .unwrap_err();
        let (k, r) = key_of(e);
        assert_eq!(k, "study.max_points");
        assert!(r.contains("1000000 points (1000 (l_g) x 1000 (d))"), "{r}");
        assert!(r.contains("above the cap of 20000"), "{r}");
    }

    #[test]
    fn a_grid_count_that_overflows_is_refused_naming_the_axes() {
        // 65 axes of two (empty) sets: 2^65 points, more than a 64-bit count holds.
        let two_sets = |name: String| {
            format!(
                "[[axis]]\nname = \"{name}\"\nsets = [{{ label = \"x\" }}, {{ label = \"y\" }}]\n"
            )
        };
        let axes: String = (0..65).map(|i| two_sets(format!("a{i}"))).collect();
        let (k, r) = key_of(plan(&axes).unwrap_err());
        assert_eq!(k, "study.max_points");
        assert!(r.contains("overflows a 64-bit count"), "{r}");
        assert!(r.contains("(2 (a0) x 2 (a1) x "), "{r}");
        assert!(r.contains(" x 2 (a64))"), "{r}");
        assert!(!r.contains("e+") && !r.contains("000000000000"), "{r}");
        // Below the overflow, the count is exact: 2^40 points.
        let axes: String = (0..40).map(|i| two_sets(format!("z{i}"))).collect();
        let (_, r) = key_of(plan(&format!("[study]\nmax_points = 1000000\n{axes}")).unwrap_err());
        assert!(
            r.contains("the grid has 1099511627776 points (2 (z0) x "),
            "{r}"
        );
        assert!(
            r.contains("above the cap of 1000000; split the study"),
            "{r}"
        );
    }
}
