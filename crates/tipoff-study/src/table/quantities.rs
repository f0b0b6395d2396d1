//! The quantities of a point, flattened: every `Params` field (dotted for `solver.*`) with the
//! optional `d_r`, `j`, `zeta_f` resolved, then `m_v`, `m_g`, `mass_ratio`, `rigidity_ratio`;
//! and, over a plan, which of them vary ([`Quantities`]), so the tables get a column for each
//! varying one and list the fixed ones in `metadata.fixed`.

use rayon::prelude::*;
use serde_json::{Map, Value as Json};
use tipoff::Params;

use crate::curves::Curve;
use crate::overrides::to_json;
use crate::record;
use crate::study::Plan;
use crate::text::join;

/// Every quantity of a parameter set, flattened (module docs), with the optional parameters if
/// it sets one.
#[cfg(test)]
pub(super) fn quantities(p: &Params) -> Vec<(String, Json)> {
    quantities_as(
        p,
        crate::overrides::has_optional(p),
        crate::overrides::has_wind(p),
        &[],
    )
}

/// The quantities of `p` (module docs), with the optional parameters (thrust curve, ...) when `full`
/// (`overrides::table_json`, a curve named among the study's `curves`) and the wind's when
/// `wind` (`overrides::wind_columns`); a study has them at every point if it has them at one.
pub(super) fn quantities_as(
    p: &Params,
    full: bool,
    wind: bool,
    curves: &[Curve],
) -> Vec<(String, Json)> {
    fn walk(prefix: &str, v: &Json, d: &Map<String, Json>, out: &mut Vec<(String, Json)>) {
        for (k, x) in v.as_object().expect("object") {
            let name = join(prefix, k);
            if x.is_object() {
                walk(&name, x, d, out);
            } else if let Some(r) = d.get(&name) {
                out.push((name, r.clone()));
            } else {
                out.push((name, x.clone()));
            }
        }
    }
    let d = record::derived(p);
    let mut out = Vec::new();
    walk("", &params_json(p, full, wind, curves), &d, &mut out);
    for k in ["m_v", "m_g", "mass_ratio", "rigidity_ratio"] {
        out.push((k.to_string(), d[k].clone()));
    }
    out
}

/// The JSON of a point's parameters the quantities walk (with the optional ones if `full`,
/// the wind's if `wind`).
fn params_json(p: &Params, full: bool, wind: bool, curves: &[Curve]) -> Json {
    let mut j = if full {
        crate::overrides::table_json(p, curves)
    } else {
        to_json(p)
    };
    if wind {
        crate::overrides::wind_columns(&mut j);
    }
    j
}

/// The values of [`quantities_as`], without the names (same order).
pub(super) fn quantity_values(p: &Params, full: bool, wind: bool, curves: &[Curve]) -> Vec<Json> {
    fn walk(top: bool, v: &Json, d: &Map<String, Json>, out: &mut Vec<Json>) {
        for (k, x) in v.as_object().expect("object") {
            if x.is_object() {
                walk(false, x, d, out);
            } else if let Some(r) = d.get(k).filter(|_| top) {
                out.push(r.clone());
            } else {
                out.push(x.clone());
            }
        }
    }
    let d = record::derived(p);
    let mut out = Vec::with_capacity(40);
    walk(true, &params_json(p, full, wind, curves), &d, &mut out);
    for k in ["m_v", "m_g", "mass_ratio", "rigidity_ratio"] {
        out.push(d[k].clone());
    }
    out
}

/// The quantities of every point (module docs): which of them vary across the grid, and the
/// values of those at each point (the fixed ones are the first point's).
pub(super) struct Quantities {
    /// Names and values at the first point.
    pub(super) first: Vec<(String, Json)>,
    /// Whether quantity `i` differs from the first point's at some point.
    pub(super) varies: Vec<bool>,
    /// Where quantity `i` is among the varying ones (`None` if fixed).
    slot: Vec<Option<usize>>,
    /// The values of the varying quantities at each point, by grid index (in `first` order).
    varying: Vec<Box<[Json]>>,
}

impl Quantities {
    /// Two passes over the points, in parallel: which quantities vary, then their values (so
    /// a point's fixed quantities are never held: they are most of its ~40).
    pub(super) fn of(plan: &Plan) -> Self {
        // Every point lists the optional parameters (motor curve, ...) if any point sets one,
        // so that every point has the same quantities.
        let full = plan
            .points
            .iter()
            .any(|p| crate::overrides::has_optional(&p.params));
        let wind = plan
            .points
            .iter()
            .any(|p| crate::overrides::has_wind(&p.params));
        let first = quantities_as(&plan.points[0].params, full, wind, &plan.curves);
        let n = first.len();
        let varies = plan.points[1..]
            .par_iter()
            .fold(
                || vec![false; n],
                |mut varies, p| {
                    for (i, v) in quantity_values(&p.params, full, wind, &plan.curves)
                        .iter()
                        .enumerate()
                    {
                        varies[i] |= *v != first[i].1;
                    }
                    varies
                },
            )
            .reduce(
                || vec![false; n],
                |a, b| a.iter().zip(&b).map(|(x, y)| *x || *y).collect(),
            );
        let mut slot = vec![None; n];
        for (s, i) in (0..n).filter(|&i| varies[i]).enumerate() {
            slot[i] = Some(s);
        }
        let varying = plan
            .points
            .par_iter()
            .map(|p| {
                quantity_values(&p.params, full, wind, &plan.curves)
                    .into_iter()
                    .zip(&varies)
                    .filter_map(|(v, keep)| keep.then_some(v))
                    .collect()
            })
            .collect();
        Quantities {
            first,
            varies,
            slot,
            varying,
        }
    }

    /// Quantity `i` at grid point `point` (its first-point value if it is fixed).
    pub(super) fn value(&self, point: usize, i: usize) -> &Json {
        match self.slot[i] {
            Some(s) => &self.varying[point][s],
            None => &self.first[i].1,
        }
    }

    /// The quantities that are the same at every point, by name.
    pub(super) fn fixed(&self) -> Map<String, Json> {
        self.first
            .iter()
            .zip(&self.varies)
            .filter(|(_, v)| !**v)
            .map(|((n, x), _)| (n.clone(), x.clone()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn quantities_resolve_derived_defaults() {
        let q = quantities(&Params::default());
        let values = quantity_values(&Params::default(), false, false, &[]);
        assert_eq!(values, q.iter().map(|(_, v)| v.clone()).collect::<Vec<_>>());
        let get = |n: &str| {
            q.iter()
                .find(|(k, _)| k == n)
                .map(|(_, v)| v.clone())
                .unwrap()
        };
        assert_eq!(get("d_r"), Json::from(0.5 * (4.0 - 3.7)));
        assert_eq!(get("zeta_f"), Json::from(8.0 - 3.7 - 0.1));
        assert_eq!(get("solver.max_steps"), Json::from(50_000));
        assert_eq!(get("mass_ratio"), Json::from(1600.0 / 1200.0));
        assert_eq!(get("times"), Json::from("paper"));
    }

    /// The compact quantities give every point's values as [`quantity_values`] does.
    #[test]
    fn compact_quantities_give_every_value() {
        let text = "[[axis]]\nparam = \"mass_ratio\"\nfrom = 0.5\nto = 2.0\nsteps = 3\n";
        let plan = Plan::from_str(text, Path::new("s.toml")).unwrap();
        let q = Quantities::of(&plan);
        assert!(
            q.varying.iter().all(|v| v.len() < 10),
            "only the varying ones"
        );
        for p in &plan.points {
            let all = quantity_values(&p.params, false, false, &plan.curves);
            for (i, v) in all.iter().enumerate() {
                assert_eq!(q.value(p.index, i), v, "point {}, quantity {i}", p.index);
            }
        }
    }
}
