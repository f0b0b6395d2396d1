//! How the axes combine into the grid's dimensions: each ungrouped axis is one (`combine =
//! "product"`, first axis slowest), the axes of a `group` are one, zipped; `combine = "zip"`
//! zips all of them. Zipped axes need equal lengths.

use super::check::Builder;
use super::grid::{Axis, Dim};
use super::schema::{AxisSpec, Combine};
use crate::error::StudyError;
use crate::text::excerpt;

impl Builder<'_> {
    /// The grid's dimensions: each ungrouped axis is one; the axes of a `group` (with
    /// `combine = "zip"`: all axes) are one, zipped, and need equal lengths.
    pub(super) fn dims(
        &self,
        specs: &[AxisSpec],
        axes: &[Axis],
        combine: Combine,
    ) -> Result<Vec<Dim>, StudyError> {
        let mut dims: Vec<(Option<String>, Dim)> = Vec::new();
        for (a, spec) in specs.iter().enumerate() {
            let group = match (combine, &spec.group) {
                (Combine::Zip, Some(_)) => {
                    return Err(self.err(
                        format!("axis[{a}].group"),
                        "with combine = \"zip\" every axis is zipped already; remove `group` or use combine = \"product\"",
                    ))
                }
                (Combine::Zip, None) => Some(String::new()),
                (Combine::Product, g) => g.clone(),
            };
            let len = axes[a].values.len();
            match dims.iter_mut().find(|(g, _)| g.is_some() && *g == group) {
                Some((g, d)) if d.len != len => {
                    let key = match combine {
                        Combine::Zip => "study.combine".to_string(),
                        Combine::Product => format!("axis[{a}].group"),
                    };
                    let group = g
                        .as_deref()
                        .filter(|g| !g.is_empty())
                        .map(|g| format!(" (group `{}`)", excerpt(g)))
                        .unwrap_or_default();
                    return Err(self.err(
                        key,
                        format!(
                            "zipped axes need equal lengths: `{}` has {} values, `{}` has {len}{group}",
                            axes[d.axes[0]].name, d.len, axes[a].name,
                        ),
                    ));
                }
                Some((_, d)) => d.axes.push(a),
                None => dims.push((group, Dim { axes: vec![a], len })),
            }
        }
        Ok(dims.into_iter().map(|(_, d)| d).collect())
    }
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn zip_and_groups() {
        let p = plan(
            "[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2, 0.3]\n",
        )
        .unwrap();
        let got: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.l_g, x.params.zeta_r))
            .collect();
        assert_eq!(got, [(6.0, 0.1), (8.0, 0.2), (10.0, 0.3)]);
        let p = plan(
            "[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\ngroup = \"g\"\n[[axis]]\nname = \"m\"\nsets = [{label = \"a\"}, {label = \"b\", n_v = 3}, {label = \"c\"}]\n[[axis]]\nparam = \"zeta_r\"\nvalues = [0.1, 0.2]\ngroup = \"g\"\n",
        )
        .unwrap();
        assert_eq!(p.dims.len(), 2);
        assert_eq!(p.dims[0].axes, [0, 2]);
        assert_eq!(p.len(), 6);
        assert_eq!(
            (
                p.points[4].params.l_g,
                p.points[4].params.zeta_r,
                p.points[4].params.n_v
            ),
            (8.0, 0.2, 3)
        );
        let e = plan("[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nvalues = [3.0]\n").unwrap_err();
        assert_eq!(key_of(e).0, "study.combine");
    }
}
