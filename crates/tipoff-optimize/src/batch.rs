//! Several designs as one plan, so that the engine launches all their points together (on the
//! session's threads) in one [`Session::evaluate`](tipoff_study::Session::evaluate) call: the
//! plans of the designs ([`Plan::design`]) concatenated, each axis holding every design's
//! value and each point's coordinates shifted to its own design's.

use tipoff_study::study::Plan;
use tipoff_study::StudyError;

use crate::assess::Assessed;
use crate::error::OptimizeError;

/// What a search evaluates: several designs at once (each variable's values), assessed in
/// their order.
pub type BatchEvaluator<'e> = dyn FnMut(&[Vec<f64>]) -> Result<Vec<Assessed>, OptimizeError> + 'e;

/// The plan of the designs `designs` of optimization `plan` (each variable's values, in
/// order), their points indexed from `first` on, `rows` launches per design (one, or one per
/// inner sample): design `k`'s points are `rows * k .. rows * (k + 1)` of the result.
///
/// # Panics
/// If `plan` is not an optimization, or `designs` is empty.
pub fn plan(
    plan: &Plan,
    designs: &[Vec<f64>],
    first: usize,
    rows: usize,
) -> Result<Plan, StudyError> {
    let one = |k: usize| {
        plan.design(&designs[k], None, first + k * rows)
            .expect("an optimization")
    };
    let mut all = one(0)?;
    for k in 1..designs.len() {
        let next = one(k)?;
        let offsets: Vec<usize> = all.axes.iter().map(|a| a.values.len()).collect();
        for (a, b) in all.axes.iter_mut().zip(next.axes) {
            a.values.extend(b.values);
        }
        for mut p in next.points {
            for (c, o) in p.coords.iter_mut().zip(&offsets) {
                *c += o;
            }
            all.points.push(p);
        }
    }
    for d in &mut all.dims {
        d.len = designs.len();
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn each_design_keeps_its_points_values_and_axis_labels() {
        let text = "[study]\ndesign = \"optimize\"\nsamples = 3\nseed = 2\n\
            [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
            [objective]\nminimize = \"l_g\"\n\
            [[uncertain]]\nparam = \"p_max\"\ntolerance = 0.05\n";
        let p = Plan::from_str(text, Path::new("b.toml")).unwrap();
        let designs = [vec![5.0], vec![7.5], vec![9.0]];
        let all = plan(&p, &designs, 6, 3).unwrap();
        assert_eq!(all.points.len(), 9);
        for (k, d) in designs.iter().enumerate() {
            let alone = p.design(d, None, 6 + 3 * k).unwrap().unwrap();
            for (r, q) in alone.points.iter().enumerate() {
                let m = &all.points[3 * k + r];
                assert_eq!((m.index, &m.params_json), (q.index, &q.params_json));
                let label = |pl: &Plan, pt: &tipoff_study::study::Point| {
                    pl.axes[0].values[pt.coords[0]].label()
                };
                assert_eq!(label(&all, m), label(&alone, q));
            }
        }
    }
}
