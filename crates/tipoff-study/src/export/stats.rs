//! `stats.csv` and `stats.json`: per grid point and numeric output of a sampled study, the
//! statistics over its ok launches, and the exceedance probability of each `[limits]` entry.
//!
//! Only `ok` launches enter a statistic: failed, out-of-regime and invalid samples are
//! excluded and counted (`failed`, `out_of_regime`, `invalid` in every row), so a reader sees
//! what the numbers leave out. Per output: `n`, mean, sd (n - 1), the standard error of the
//! mean and the mean's 95 % normal interval (mean +- 1.959964 sem), min, max, the percentiles
//! 0.1/1/5/50/95/99/99.9 (numpy's linear interpolation) each with its distribution-free 95 %
//! interval (order statistics; empty when n is too small for a side), mean -+ 3 sd; for an
//! output with a limit, the count beyond it among the ok launches, the proportion and its 95 %
//! Wilson score interval.
//!
//! `stats.json`: `format`, `metadata` (study, solver, design, uncertain quantities, methods),
//! then one object per output keyed by its name -- at the top level for a study without grid
//! axes, else under `points`, one entry per grid point with its `axes`.

use serde_json::{json, Map, Value as Json};

use super::exporter::{Export, Finished, Group};
use super::format::{csv_bytes, json_bytes, pair, percent_key};
use crate::cell::number;
use crate::design::metadata;
use crate::error::RunError;
use crate::outputs::Output;
use crate::record::Totals;
use crate::study::{Limit, Plan};
use tipoff_stats::{self as stats, Description, PERCENTILES, Z95};

/// The `stats.*` exporter.
pub struct Stats;

impl Export for Stats {
    fn files(&self) -> &'static [&'static str] {
        &["stats.csv", "stats.json"]
    }

    fn applies(&self, plan: &Plan) -> bool {
        plan.sampling.is_some()
    }

    fn render(&self, run: &Finished<'_>) -> Result<Vec<Vec<u8>>, RunError> {
        let groups: Vec<GroupStats> = run.groups().map(|g| GroupStats::of(run, &g)).collect();
        Ok(vec![
            stats_csv(run.plan, &groups),
            json_bytes(&stats_json(run, &groups), "stats.json")?,
        ])
    }
}

/// The statistics of one output at one grid point.
struct OutputStats {
    output: &'static Output,
    /// `None` when no launch of the group is ok.
    description: Option<Description>,
    /// The limit on this output and its exceedance, if the study sets one.
    limit: Option<(Limit, stats::Proportion)>,
}

/// One grid point's statistics.
struct GroupStats {
    axes: Map<String, Json>,
    totals: Totals,
    outputs: Vec<OutputStats>,
}

impl GroupStats {
    fn of(run: &Finished<'_>, g: &Group<'_>) -> Self {
        let plan = run.plan;
        let limits = &plan.limits;
        let outputs = numeric_outputs(plan)
            .map(|o| {
                let values: Vec<f64> = g
                    .points
                    .iter()
                    .filter_map(|p| run.value(p.index, o))
                    .collect();
                let limit = limits.iter().find(|l| l.output == o).map(|l| {
                    let k = values.iter().filter(|&&x| l.exceeded(x)).count();
                    (l.clone(), stats::exceedance(k as u64, values.len() as u64))
                });
                OutputStats {
                    output: o,
                    description: stats::describe(&values),
                    limit,
                }
            })
            .collect();
        GroupStats {
            axes: g.axes(plan),
            totals: run.totals(g.points),
            outputs,
        }
    }
}

/// The selected outputs that are numbers (flags have no statistics).
fn numeric_outputs(plan: &Plan) -> impl Iterator<Item = &'static Output> + '_ {
    plan.columns.iter().copied().filter(|o| !o.flag)
}

/// `stats.csv`: one row per grid point and output.
fn stats_csv(plan: &Plan, groups: &[GroupStats]) -> Vec<u8> {
    let mut header: Vec<String> = plan.axes.iter().map(|a| a.name.clone()).collect();
    header.extend(
        [
            "output",
            "unit",
            "n",
            "failed",
            "out_of_regime",
            "invalid",
            "mean",
            "sd",
            "sem",
            "mean_ci_lo",
            "mean_ci_hi",
            "min",
            "max",
        ]
        .map(String::from),
    );
    for p in PERCENTILES {
        let k = percent_key(p);
        header.extend([format!("p{k}"), format!("p{k}_lo"), format!("p{k}_hi")]);
    }
    header.extend(
        [
            "mean_minus_3sd",
            "mean_plus_3sd",
            "limit",
            "exceed",
            "p_exceed",
            "p_exceed_lo",
            "p_exceed_hi",
        ]
        .map(String::from),
    );
    let mut rows = Vec::new();
    for g in groups {
        for o in &g.outputs {
            let mut row: Vec<Json> = g.axes.values().cloned().collect();
            row.extend([
                Json::from(o.output.name),
                Json::from(o.output.unit),
                Json::from(o.description.as_ref().map_or(0, |d| d.n)),
                Json::from(g.totals.failed),
                Json::from(g.totals.out_of_regime),
                Json::from(g.totals.invalid),
            ]);
            match &o.description {
                Some(d) => {
                    let (lo, hi) = mean_ci(d);
                    row.extend([d.mean, d.sd, d.sem, lo, hi, d.min, d.max].map(number));
                    for p in &d.percentiles {
                        row.extend([
                            number(p.value),
                            p.lo.map_or(Json::Null, number),
                            p.hi.map_or(Json::Null, number),
                        ]);
                    }
                    row.extend([number(d.mean_minus_3sd), number(d.mean_plus_3sd)]);
                }
                None => row.extend(std::iter::repeat_n(
                    Json::Null,
                    7 + 3 * PERCENTILES.len() + 2,
                )),
            }
            match &o.limit {
                Some((l, p)) => row.extend([
                    Json::from(l.text()),
                    Json::from(p.k),
                    number(p.p),
                    number(p.ci.0),
                    number(p.ci.1),
                ]),
                None => row.extend(std::iter::repeat_n(Json::Null, 5)),
            }
            rows.push(row);
        }
    }
    csv_bytes(&header, &rows)
}

/// The mean's 95 % interval, mean +- z sem (normal approximation; NaN for n = 1).
fn mean_ci(d: &Description) -> (f64, f64) {
    (d.mean - Z95 * d.sem, d.mean + Z95 * d.sem)
}

/// One output's object in `stats.json`.
fn output_json(o: &OutputStats, totals: &Totals) -> Json {
    let mut m = Map::new();
    m.insert("unit".into(), Json::from(o.output.unit));
    m.insert(
        "n".into(),
        Json::from(o.description.as_ref().map_or(0, |d| d.n)),
    );
    m.insert(
        "excluded".into(),
        json!({
            "failed": totals.failed,
            "out_of_regime": totals.out_of_regime,
            "invalid": totals.invalid,
        }),
    );
    if let Some(d) = &o.description {
        let (lo, hi) = mean_ci(d);
        for (k, v) in [
            ("mean", d.mean),
            ("sd", d.sd),
            ("sem", d.sem),
            ("min", d.min),
            ("max", d.max),
        ] {
            m.insert(k.into(), number(v));
        }
        m.insert("mean_ci".into(), pair(lo, hi));
        let percentiles: Map<String, Json> = d
            .percentiles
            .iter()
            .map(|p| {
                (
                    percent_key(p.percent),
                    json!({
                        "value": number(p.value),
                        "ci": [p.lo.map_or(Json::Null, number), p.hi.map_or(Json::Null, number)],
                        "ci_coverage": number(p.ranks.coverage),
                    }),
                )
            })
            .collect();
        m.insert("percentiles".into(), Json::Object(percentiles));
        m.insert("mean_minus_3sd".into(), number(d.mean_minus_3sd));
        m.insert("mean_plus_3sd".into(), number(d.mean_plus_3sd));
    }
    if let Some((l, p)) = &o.limit {
        m.insert(
            "limit".into(),
            json!({
                "event": l.text(),
                "abs_max": l.abs_max,
                "min": l.min,
                "max": l.max,
                "exceed": p.k,
                "n": p.n,
                "p": number(p.p),
                "ci": pair(p.ci.0, p.ci.1),
                "clopper_pearson_ci": pair(p.clopper_pearson.0, p.clopper_pearson.1),
            }),
        );
    }
    Json::Object(m)
}

/// `stats.json`.
fn stats_json(run: &Finished<'_>, groups: &[GroupStats]) -> Json {
    let plan = run.plan;
    let mut meta = metadata(plan, run.id);
    let limits: Vec<Json> = plan
        .limits
        .iter()
        .map(|l| json!({"output": l.output.name, "event": l.text()}))
        .collect();
    let m = meta.as_object_mut().expect("object");
    m.insert("limits".into(), Json::Array(limits));
    m.insert(
        "methods".into(),
        json!({
            "excluded": "only ok launches enter the statistics; failed, out-of-regime and invalid samples are excluded and counted per output (`excluded`)",
            "sd": "sample standard deviation, n - 1 in the denominator",
            "mean_ci": "mean +- 1.959964 sem (normal approximation), 95 %",
            "percentiles": "linear interpolation between order statistics (numpy's default)",
            "percentile_ci": "distribution-free 95 % interval between two order statistics (binomial ranks, equal tails, coverage >= 95 %, `ci_coverage` exact); null where n is too small for that side",
            "limit_ci": "Wilson score 95 % interval (Clopper-Pearson beside it)",
        }),
    );
    let outputs = |g: &GroupStats| -> Map<String, Json> {
        g.outputs
            .iter()
            .map(|o| (o.output.name.to_string(), output_json(o, &g.totals)))
            .collect()
    };
    let mut doc = Map::new();
    doc.insert("format".into(), Json::from("tipoff-sweep-stats/1"));
    doc.insert("metadata".into(), meta);
    if plan.axes.is_empty() {
        doc.extend(outputs(&groups[0]));
    } else {
        let points: Vec<Json> = groups
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let mut p = Map::new();
                p.insert("grid_index".into(), Json::from(i));
                p.insert("axes".into(), Json::Object(g.axes.clone()));
                p.extend(outputs(g));
                Json::Object(p)
            })
            .collect();
        doc.insert("points".into(), Json::Array(points));
    }
    Json::Object(doc)
}
