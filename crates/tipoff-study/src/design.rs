//! A sampled design as the results files describe it: `table.json`'s `metadata.design` and the
//! `metadata` the statistics files open with (the study, the solver, the design, its uncertain
//! quantities), one function for both.

use serde_json::{json, Value as Json};

use crate::cell::number;
use crate::record::SolverId;
use crate::study::Plan;

/// The metadata of the sampled design of `plan` computed by `id`. Panics for a grid study
/// (`plan.sampling` is `None`).
pub fn metadata(plan: &Plan, id: &SolverId) -> Json {
    let s = plan.sampling.as_ref().expect("a sampled design");
    let uncertain: Vec<Json> = s
        .uncertain
        .iter()
        .map(|u| {
            json!({
                "param": u.param,
                "distribution": u.spec,
                "nominal": number(u.nominal),
                "mean": number(u.distribution.mean()),
                "sd": number(u.distribution.sd()),
            })
        })
        .collect();
    json!({
        "study": plan.name,
        "study_file": plan.file_name,
        "study_sha256": plan.study_sha256,
        "plan_sha256": plan.plan_sha256,
        "solver": id,
        "design": s.kind.as_str(),
        "samples": s.samples,
        "seed": s.seed,
        "rows_per_grid_point": s.rows(),
        "grid": plan.grid_shape_text(),
        "uncertain": uncertain,
    })
}
