//! `sweep run` of an optimization study (`design = "optimize"`): the search
//! ([`tipoff_optimize::optimize`] with the solver), its summary lines, and the exit status:
//! an optimum found and not refuted by its verification; and the refusal, before anything
//! runs, of a method this build lacks.

use anyhow::{Context, Result};
use serde_json::Value as Json;
use tipoff_study::text::num;
use tipoff_study::{Plan, RunOptions, Solver};

/// An optimization study whose `[study] method` this build lacks (`ego` without the cargo
/// feature `ego`): the error `sweep check` and `sweep run` exit 2 with.
pub fn refuse_unavailable(plan: &Plan) -> Result<()> {
    match &plan.optimization {
        Some(o) if !tipoff_optimize::available(&o.method) => anyhow::bail!(
            "{}: `study.method`: `{}` is not in this build of sweep; {}",
            plan.path.display(),
            o.method,
            tipoff_optimize::UNAVAILABLE
        ),
        _ => Ok(()),
    }
}

/// Search `plan` into `opts.out_dir`; `Ok(true)` when an optimum was found and its
/// verification confirms it. The search runs on a pool of `opts.jobs` threads, so a method's
/// own parallel loops (egobox-ego's surrogate fits) use no more than the launches do.
pub fn run(plan: &Plan, opts: &RunOptions, quiet: bool) -> Result<bool> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .context("cannot start the search's threads")?;
    let report = pool
        .install(|| tipoff_optimize::optimize(plan, opts, &Solver))
        .with_context(|| format!("optimization {} did not complete", plan.name))?;
    let o = plan.optimization.as_ref().expect("an optimization");
    for w in &report.warnings {
        eprintln!("sweep: {}: {w}", plan.name);
    }
    if !quiet {
        eprintln!(
            "sweep: {}: {} designs evaluated ({} launched, {} resumed; {:.1} s, {} thread(s)); {}",
            plan.name,
            report.designs.len(),
            report.computed,
            report.resumed,
            report.wall.as_secs_f64(),
            opts.jobs,
            report.stop
        );
    }
    let Some(b) = report.best else {
        eprintln!(
            "sweep: {}: no feasible design among {} evaluated (evaluations.csv in {} says why)",
            plan.name,
            report.designs.len(),
            opts.out_dir.display()
        );
        return Ok(false);
    };
    if !quiet {
        let best = &report.designs[b];
        let design: Vec<String> = o
            .variables
            .iter()
            .zip(&best.values)
            .map(|(v, &x)| format!("{} = {}", v.param, num(x)))
            .collect();
        eprintln!(
            "sweep: optimum (evaluation {b}): {}; {} = {}",
            design.join(", "),
            o.objective.text(&o.variables),
            num(best.objective)
        );
        for (c, v) in o.constraints.iter().zip(&best.constraints) {
            eprintln!(
                "sweep:   {}: {} (margin {})",
                c.text(),
                num(v.value),
                num(-v.excess)
            );
        }
        eprintln!(
            "sweep:   verification: {}",
            verification_text(report.verification.as_ref())
        );
        eprintln!(
            "sweep: evaluations.csv and optimum.json in {}",
            opts.out_dir.display()
        );
    }
    Ok(report.confirmed != Some(false))
}

/// `deterministic, confirmed`, `2000 fresh samples: P = 0.0125 (upper 0.0171): confirmed`.
fn verification_text(v: Option<&Json>) -> String {
    let Some(v) = v else {
        return "none".into();
    };
    let verdict = match v["confirmed"].as_bool() {
        Some(true) => "confirmed",
        _ => "NOT confirmed",
    };
    if v["kind"] == "deterministic" {
        return format!("deterministic (no sampling error), {verdict}");
    }
    let parts: Vec<String> = v["constraints"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|c| match c.get("probability") {
            Some(p) => format!(
                "{}: P = {} (one-sided 95 % upper bound {})",
                c["constraint"].as_str().unwrap_or(""),
                p,
                c["upper_95_one_sided"]
            ),
            None => format!("{}: {}", c["constraint"].as_str().unwrap_or(""), c["value"]),
        })
        .collect();
    format!(
        "{} fresh samples (seed {}): {}; {verdict}",
        v["samples"],
        v["seed"],
        parts.join("; ")
    )
}
