//! `sensitivity.csv` and `sensitivity.json` of a Saltelli study: per grid point, numeric output
//! and uncertain quantity, the first-order index S1 (Saltelli 2010) and the total index ST
//! (Jansen), each with its bootstrap 95 % interval, as SALib's `sobol.analyze` computes them
//! ([`tipoff_stats::sobol_indices`]).
//!
//! A base sample whose `k + 2` launches are not all ok is dropped whole (`n_used` of
//! `n_base` say how many remain). The bootstrap uses [`RESAMPLES`] replicates seeded by the
//! study's seed, so the files are deterministic.
//!
//! `sensitivity.json`: `format`, `metadata`, then `output -> parameter -> {S1, S1_ci, S1_conf,
//! ST, ST_ci, ST_conf, n_base, n_used}` -- at the top level without grid axes, else under
//! `points`, one entry per grid point with its `axes`.

use serde_json::{json, Map, Value as Json};

use super::exporter::{Export, Finished, Group};
use super::format::{csv_bytes, json_bytes, pair};
use crate::cell::number;
use crate::design::metadata;
use crate::error::RunError;
use crate::outputs::Output;
use crate::study::{DesignKind, Plan};
use tipoff_stats::{sobol_indices, SobolIndices};

/// Bootstrap replicates of the intervals (SALib's default is 100; 1000 halves the noise of
/// the interval ends for the cost of milliseconds).
pub const RESAMPLES: usize = 1000;
/// Confidence level of the intervals.
pub const LEVEL: f64 = 0.95;

/// The `sensitivity.*` exporter.
pub struct Sensitivity;

impl Export for Sensitivity {
    fn files(&self) -> &'static [&'static str] {
        &["sensitivity.csv", "sensitivity.json"]
    }

    fn applies(&self, plan: &Plan) -> bool {
        plan.sampling
            .as_ref()
            .is_some_and(|s| s.kind == DesignKind::Saltelli)
    }

    fn render(&self, run: &Finished<'_>) -> Result<Vec<Vec<u8>>, RunError> {
        let groups: Vec<GroupIndices> = run
            .groups()
            .map(|g| (g.axes(run.plan), indices(run, &g)))
            .collect();
        Ok(vec![
            sensitivity_csv(run, &groups),
            json_bytes(&sensitivity_json(run, &groups), "sensitivity.json")?,
        ])
    }
}

/// The indices of every numeric output at one grid point.
fn indices(run: &Finished<'_>, g: &Group<'_>) -> Vec<(&'static Output, SobolIndices)> {
    let s = run.plan.sampling.as_ref().expect("sampled");
    let k = s.uncertain.len();
    run.plan
        .columns
        .iter()
        .copied()
        .filter(|o| !o.flag)
        .map(|o| {
            let y: Vec<f64> = g
                .points
                .iter()
                .map(|p| run.value(p.index, o).unwrap_or(f64::NAN))
                .collect();
            let ix = sobol_indices(&y, k, RESAMPLES, s.seed, LEVEL)
                .expect("a Saltelli plan has whole blocks of k + 2 >= 4 rows");
            (o, ix)
        })
        .collect()
}

/// One grid point's axis values and the indices of each numeric output there.
type GroupIndices = (Map<String, Json>, Vec<(&'static Output, SobolIndices)>);
type Groups = [GroupIndices];

fn sensitivity_csv(run: &Finished<'_>, groups: &Groups) -> Vec<u8> {
    let s = run.plan.sampling.as_ref().expect("sampled");
    let mut header: Vec<String> = run.plan.axes.iter().map(|a| a.name.clone()).collect();
    header.extend(
        [
            "output", "param", "n_base", "n_used", "S1", "S1_lo", "S1_hi", "S1_conf", "ST",
            "ST_lo", "ST_hi", "ST_conf",
        ]
        .map(String::from),
    );
    let mut rows = Vec::new();
    for (axes, outs) in groups {
        for (o, ix) in outs {
            for (u, i) in s.uncertain.iter().zip(&ix.indices) {
                let mut row: Vec<Json> = axes.values().cloned().collect();
                row.extend([
                    Json::from(o.name),
                    Json::from(u.param.as_str()),
                    Json::from(ix.n_base),
                    Json::from(ix.n_used),
                ]);
                row.extend(
                    [
                        i.s1, i.s1_ci.0, i.s1_ci.1, i.s1_conf, i.st, i.st_ci.0, i.st_ci.1,
                        i.st_conf,
                    ]
                    .map(number),
                );
                rows.push(row);
            }
        }
    }
    csv_bytes(&header, &rows)
}

fn sensitivity_json(run: &Finished<'_>, groups: &Groups) -> Json {
    let plan = run.plan;
    let s = plan.sampling.as_ref().expect("sampled");
    let mut meta = metadata(plan, run.id);
    meta.as_object_mut().expect("object").insert(
        "methods".into(),
        json!({
            "S1": "Saltelli et al. 2010 (Table 2 (b)): mean(f_B (f_AB_j - f_A)) / V, V = var(f_A, f_B), outputs standardised first (SALib)",
            "ST": "Jansen 1999 (Saltelli et al. 2010, Table 2 (f)): mean((f_A - f_AB_j)^2) / (2 V)",
            "ci": format!("bootstrap over base samples, {RESAMPLES} replicates: estimate -+ z_0.975 sd(replicates) (SALib's `_conf` half-width), level {LEVEL}"),
            "dropped": "a base sample whose k + 2 launches are not all ok is dropped whole (n_used of n_base)",
        }),
    );
    let outputs = |outs: &[(&'static Output, SobolIndices)]| -> Map<String, Json> {
        outs.iter()
            .map(|(o, ix)| {
                let per: Map<String, Json> = s
                    .uncertain
                    .iter()
                    .zip(&ix.indices)
                    .map(|(u, i)| {
                        (
                            u.param.clone(),
                            json!({
                                "S1": number(i.s1),
                                "S1_ci": pair(i.s1_ci.0, i.s1_ci.1),
                                "S1_conf": number(i.s1_conf),
                                "ST": number(i.st),
                                "ST_ci": pair(i.st_ci.0, i.st_ci.1),
                                "ST_conf": number(i.st_conf),
                                "n_base": ix.n_base,
                                "n_used": ix.n_used,
                            }),
                        )
                    })
                    .collect();
                (o.name.to_string(), Json::Object(per))
            })
            .collect()
    };
    let mut doc = Map::new();
    doc.insert("format".into(), Json::from("tipoff-sweep-sensitivity/1"));
    doc.insert("metadata".into(), meta);
    if plan.axes.is_empty() {
        doc.extend(outputs(&groups[0].1));
    } else {
        let points: Vec<Json> = groups
            .iter()
            .enumerate()
            .map(|(i, (axes, outs))| {
                let mut p = Map::new();
                p.insert("grid_index".into(), Json::from(i));
                p.insert("axes".into(), Json::Object(axes.clone()));
                p.extend(outputs(outs));
                Json::Object(p)
            })
            .collect();
        doc.insert("points".into(), Json::Array(points));
    }
    Json::Object(doc)
}
