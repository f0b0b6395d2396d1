//! The handlers of `sweep`'s subcommands: each takes its parsed arguments, does the work
//! through the `tipoff_study` engine (or [`crate::reproduce`], [`crate::figures`],
//! [`crate::check`]), prints its summary and says whether everything was ok.
//!
//! `Ok(true)` is exit 0, `Ok(false)` exit 1, `Err` exit 2; [`crate::main`] maps them. The rule
//! ([`crate::cli::TOP_HELP`]): a study whose every point was computed and classified exits 0
//! (out-of-regime and invalid points are findings, counted in the summary line); 1 when
//! launches failed, points are missing, a published number leaves its tolerance or a claim's
//! verdict changes, or an optimization finds no confirmed optimum; 2 bad input. `--strict`
//! makes any point that is not `ok` exit 1 ([`points_ok`]).

use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use tipoff_study::run::{run_part, shard, Part};
use tipoff_study::{launch, Plan, RunOptions, RunReport, Status, Totals};

use crate::check;
use crate::cli::{
    CheckArgs, Command, LaunchArgs, MergeArgs, PlotArgs, ReportArgs, ReproduceArgs, RunArgs,
};
use crate::figures;
use crate::report;
use crate::reproduce;

/// `Ok(true)`: everything ok; `Ok(false)`: some points (or the launch) failed.
pub fn dispatch(command: Command) -> Result<bool> {
    match command {
        Command::Run(args) => run_study(args),
        Command::Launch(args) => launch_one(args),
        Command::Reproduce(args) => reproduce(args),
        Command::Plot(args) => plot_results(args),
        Command::Check(args) => check_study(args),
        Command::Merge(args) => merge_study(args),
        Command::Report(args) => write_report(args),
        Command::Params(args) => params(&args),
    }
}

/// `sweep params`: the parameter reference as text, JSON or Markdown on stdout (a closed
/// pipe, `sweep params | head`, ends it quietly).
fn params(args: &crate::cli::ParamsArgs) -> Result<bool> {
    use tipoff_study::parameters;
    let text = match (args.json, args.markdown) {
        (true, _) => format!("{:#}\n", parameters::json()),
        (_, true) => parameters::markdown(),
        _ => parameters::text(),
    };
    write_stdout(&text)?;
    Ok(true)
}

/// `--jobs`, or every core; more than the available parallelism is capped there, with a
/// warning (the launches are CPU-bound: extra threads only cost time and memory).
fn jobs_or_all(jobs: Option<NonZeroUsize>) -> usize {
    let cores = std::thread::available_parallelism().ok();
    match (jobs, cores) {
        (Some(j), Some(c)) if j > c => {
            eprintln!(
                "sweep: warning: --jobs {j} capped at {c}, the available parallelism: the \
                 launches are CPU-bound, so more threads than cores only slow the run and cost memory"
            );
            c.get()
        }
        (Some(j), _) => j.get(),
        (None, c) => c.map_or(1, NonZeroUsize::get),
    }
}

/// The rate part of the run summary: launches per second and threads, or why there is none.
fn rate_text(report: &RunReport) -> String {
    if report.computed > 0 {
        let wall = report.wall.as_secs_f64();
        format!(
            "{:.1} launches/s, {} thread(s)",
            report.computed as f64 / wall.max(1e-9),
            report.jobs
        )
    } else if report.resumed > 0 {
        "all resumed, nothing launched".into()
    } else {
        "nothing launched".into()
    }
}

/// `sweep run`: check the study, run it into `--out` or its results directory, summarise,
/// and with `--plot` draw the figures.
fn run_study(args: RunArgs) -> Result<bool> {
    let RunArgs {
        study,
        jobs,
        out,
        quiet,
        force,
        plot,
        report: page,
        wait,
        quarantine,
        shard: flag,
        shards,
        strict,
    } = args;
    let selected = shard::select(flag, shards, |v| std::env::var(v).ok())
        .map_err(anyhow::Error::msg)
        .context("cannot tell which shard to run")?;
    let draw = plot || page;
    if let (Some((s, from)), true) = (&selected, draw) {
        anyhow::bail!("--plot draws a study's tables, and shard {s} ({from}) writes none: plot after `sweep merge`");
    }
    let plan = Plan::from_file(&study)?;
    crate::optimize::refuse_unavailable(&plan)?;
    let opts = RunOptions {
        jobs: jobs_or_all(jobs),
        out_dir: out.unwrap_or_else(|| plan.results_dir()),
        force,
        progress: !quiet,
        verbose: !quiet,
        wait,
        quarantine,
        stop: Default::default(),
    };
    let after = After {
        study: &study,
        draw,
        page,
        quiet,
    };
    if plan.optimization.is_some() {
        refuse_for_optimization(&study, selected.as_ref().map(|s| &s.0), strict)?;
        let confirmed = crate::optimize::run(&plan, &opts, quiet)?;
        after.run(&opts.out_dir)?;
        return Ok(confirmed);
    }
    let part = selected
        .as_ref()
        .map_or(Part::Whole, |(s, _)| Part::Shard(*s));
    let report = run_part(&plan, &opts, part)
        .with_context(|| format!("study {} did not complete", study.display()))?;
    // Loud, even with --quiet: records were set aside.
    if let Some(w) = report.quarantined.warning() {
        eprintln!("sweep: {}: {w}", plan.name);
    }
    if let Some((s, from)) = selected {
        if !quiet {
            eprintln!(
                "sweep: {}: shard {s} ({from}): {} launches: {}; {} launched, {} resumed; {:.1} s ({}); records in {}",
                plan.name,
                report.totals.points,
                report.totals.counts_text(),
                report.computed,
                report.resumed,
                report.wall.as_secs_f64(),
                rate_text(&report),
                report.out_dir.join(s.points_file()).display()
            );
        }
        // Done once every point has a record: failed launches are rows of the merged table
        // (whose exit code says so), not a failed shard (which would block `afterok`).
        return Ok(true);
    }
    if !quiet {
        let t = &report.totals;
        eprintln!(
            "sweep: {}: {} points: {}; {} launched, {} resumed; {:.1} s ({}); tables in {}",
            plan.name,
            t.points,
            t.counts_text(),
            report.computed,
            report.resumed,
            report.wall.as_secs_f64(),
            rate_text(&report),
            report.out_dir.display()
        );
    }
    after.run(&report.out_dir)?;
    Ok(points_ok(&report.totals, strict, quiet))
}

/// What `sweep run` does once the study has run: `--plot` (or `--report`) draws the figures,
/// `--report` writes the page.
struct After<'a> {
    study: &'a Path,
    draw: bool,
    page: bool,
    quiet: bool,
}

impl After<'_> {
    fn run(&self, out_dir: &Path) -> Result<()> {
        if self.draw {
            plot_study(self.study, out_dir, self.quiet)?;
        }
        if self.page {
            report_study(self.study, out_dir, self.quiet)?;
        }
        Ok(())
    }
}

/// The options of `sweep run` an optimization refuses: a shard (its search runs in one
/// process) and `--strict` (its exit code is its optimum's).
fn refuse_for_optimization(study: &Path, shard: Option<&shard::Shard>, strict: bool) -> Result<()> {
    if let Some(s) = shard {
        anyhow::bail!(
            "study {} is an optimization: its search runs in one process, not as shard {s}",
            study.display()
        );
    }
    if strict {
        anyhow::bail!(
            "study {} is an optimization: --strict is about a study's points, and an \
             optimization's exit code is its optimum's (0 found and confirmed, 1 not)",
            study.display()
        );
    }
    Ok(())
}

/// The exit status of a study whose every point has a record: `true` (exit 0) unless a launch
/// failed, or `strict` and a point is not `ok`. Out-of-regime and invalid points are findings:
/// unless `quiet`, a line says how many and where their reasons are.
fn points_ok(totals: &Totals, strict: bool, quiet: bool) -> bool {
    let findings = totals.points - totals.ok - totals.failed;
    if findings > 0 && !quiet {
        let counts: Vec<String> = [Status::OutOfRegime, Status::Invalid]
            .into_iter()
            .filter(|&s| totals.get(s) > 0)
            .map(|s| format!("{} {}", totals.get(s), s.as_str()))
            .collect();
        eprintln!(
            "sweep: {} point(s) are findings, not failures ({}): their reasons are in the \
             table's `error` column{}",
            findings,
            counts.join(", "),
            if strict { "; --strict: exit 1" } else { "" }
        );
    }
    totals.failed == 0 && (!strict || totals.ok == totals.points)
}

/// `sweep run --plot`: the figures of the study just run, into `<out>/figures`.
fn plot_study(study: &Path, out_dir: &Path, quiet: bool) -> Result<()> {
    let figures = out_dir.join("figures");
    let written = figures::plot_dir(out_dir, &figures, &[]).with_context(|| {
        format!(
            "study {} ran (results in {}), but its results cannot be plotted",
            study.display(),
            out_dir.display()
        )
    })?;
    if !quiet {
        eprintln!(
            "sweep: {} figure files in {}",
            written.len(),
            figures.display()
        );
    }
    Ok(())
}

/// `sweep run --report`: the page of the study just run, `<out>/report.html`.
fn report_study(study: &Path, out_dir: &Path, quiet: bool) -> Result<()> {
    let path = report::write(out_dir, Some(study), None).with_context(|| {
        format!(
            "study {} ran (results in {}), but its report cannot be written",
            study.display(),
            out_dir.display()
        )
    })?;
    if !quiet {
        eprintln!("sweep: report in {}", path.display());
    }
    Ok(())
}

/// `sweep report`: one HTML page of a results directory.
fn write_report(args: ReportArgs) -> Result<bool> {
    let ReportArgs {
        results,
        study,
        out,
        quiet,
    } = args;
    let path = report::write(&results, study.as_deref(), out.as_deref())
        .with_context(|| format!("cannot report on {}", results.display()))?;
    if !quiet {
        write_stdout(&format!("{}\n", path.display()))?;
    }
    Ok(true)
}

/// `sweep merge`: fold the shard files and write the tables; points missing is exit 1.
fn merge_study(args: MergeArgs) -> Result<bool> {
    let MergeArgs {
        study,
        out,
        shards,
        quiet,
        wait,
        strict,
    } = args;
    let plan = Plan::from_file(&study)?;
    let report = run_part(
        &plan,
        &RunOptions {
            jobs: jobs_or_all(None),
            out_dir: out.unwrap_or_else(|| plan.results_dir()),
            force: false,
            progress: false,
            verbose: !quiet,
            wait,
            quarantine: false,
            stop: Default::default(),
        },
        Part::Merge { shards },
    )
    .with_context(|| format!("cannot merge study {}", study.display()))?;
    if let Some(m) = &report.missing {
        eprintln!(
            "error: {}: no tables written: {}",
            report.out_dir.display(),
            m.text(&study)
        );
        return Ok(false);
    }
    if !quiet {
        let t = &report.totals;
        eprintln!(
            "sweep: {}: merged {} points: {}; {} shard file(s) folded ({} records); tables in {}",
            plan.name,
            t.points,
            t.counts_text(),
            report.folded.files,
            report.folded.records,
            report.out_dir.display()
        );
    }
    Ok(points_ok(&report.totals, strict, quiet))
}

/// `sweep launch`: one launch with its full history; a failed launch is exit 1, one out of
/// the model's regime a finding (no history written; exit 0, or 1 with `--strict`).
fn launch_one(args: LaunchArgs) -> Result<bool> {
    let LaunchArgs {
        params,
        out,
        quiet,
        strict,
    } = args;
    let input = launch::load(&params)?;
    let sol = match tipoff::simulate(&input.params) {
        Ok(s) => s,
        Err(e @ tipoff::SolveError::OutOfRegime(_)) => {
            // Not a failure of the solver: the design is outside what the model can answer.
            let what = if strict {
                "error"
            } else {
                "sweep: a finding, not a failure"
            };
            eprintln!(
                "{what}: {}: {e}; no history written (the values computed \
                 anyway are not results){}",
                params.display(),
                if strict { " (--strict: exit 1)" } else { "" }
            );
            return Ok(!strict);
        }
        Err(e) => {
            eprintln!("error: {}: the launch failed: {e}", params.display());
            return Ok(false);
        }
    };
    let (csv, json) = launch::out_paths(&params, out.as_deref());
    launch::write(&input, &sol, &csv, &json)
        .with_context(|| format!("cannot write the history of {}", params.display()))?;
    if !quiet {
        write_stdout(&format!(
            "{}\n{}wrote {} samples to {} and {}, the take-off state to {}\n",
            params.display(),
            launch::launch_text(&input, &sol),
            sol.history.len(),
            csv.display(),
            json.display(),
            launch::takeoff_path(&json).display()
        ))?;
    }
    Ok(true)
}

/// `sweep reproduce`: the validation launches, the Section 4 studies, the figures and the
/// report; a published number outside its tolerance, or a claim whose verdict is not the
/// documented one ([`reproduce::EXPECTED`]), is exit 1.
fn reproduce(args: ReproduceArgs) -> Result<bool> {
    let ReproduceArgs {
        quick,
        out,
        studies,
        jobs,
        quiet,
        force,
    } = args;
    let out_dir = out.unwrap_or_else(|| {
        if quick {
            PathBuf::from("results").join("quick")
        } else {
            PathBuf::from("results")
        }
    });
    let start = Instant::now();
    let outcome = reproduce::reproduce(&reproduce::Options {
        out_dir,
        studies_dir: studies,
        quick,
        jobs: jobs_or_all(jobs),
        progress: !quiet,
        force,
    })
    .context("the reproduction did not complete")?;
    if !quiet {
        write_stdout(&outcome_text(&outcome, start))?;
    }
    if !outcome.published_ok() {
        eprintln!(
            "error: a published number is outside its tolerance (see {})",
            outcome.report.display()
        );
    }
    for d in outcome.deviations() {
        let expected = d.expected.map_or("no claim", |v| v.word());
        eprintln!(
            "error: claim {} ({}): {}, expected {expected} (the documented verdict, \
             reproduce::EXPECTED): a check broke or the model changed (see {})",
            d.number,
            d.source,
            d.found.word(),
            outcome.report.display()
        );
    }
    Ok(outcome.ok())
}

/// The summary `sweep reproduce` prints: one line per published number, then the claim counts,
/// the figures, the report and the time since `start`.
fn outcome_text(outcome: &reproduce::Outcome, start: Instant) -> String {
    use reproduce::claims::Verdict;
    let mut text = String::new();
    for c in &outcome.checks {
        text.push_str(&format!(
            "{:<8} {}: published {} {}, ours {:.6} ({:+.2} %)\n",
            c.verdict().word(),
            c.quantity,
            c.published,
            c.unit,
            c.ours,
            100.0 * c.relative()
        ));
    }
    let n = |v: Verdict| outcome.claims.iter().filter(|c| c.verdict == v).count();
    let findings = outcome
        .claims
        .iter()
        .zip(reproduce::EXPECTED)
        .filter(|(c, e)| c.verdict == Verdict::Fail && *e == Verdict::Fail)
        .count();
    text.push_str(&format!(
        "claims: {} PASS, {} FAIL ({findings} of them documented findings: the paper's text not \
         reproduced, the numbers in the report), {} REPORTED; {} figure files; report {} ({:.1} s)\n",
        n(Verdict::Pass),
        n(Verdict::Fail),
        n(Verdict::Reported),
        outcome.figures.len(),
        outcome.report.display(),
        start.elapsed().as_secs_f64()
    ));
    text
}

/// `sweep plot`: the figures of a results directory.
fn plot_results(args: PlotArgs) -> Result<bool> {
    let PlotArgs {
        results,
        out,
        quiet,
        compare,
        limits,
    } = args;
    let out = out.unwrap_or_else(|| results.join("figures"));
    refuse_reproduction_figures(&out)?;
    let mut written = figures::plot_dir(&results, &out, &limits)
        .with_context(|| format!("cannot plot {}", results.display()))?;
    if let Some(base) = compare {
        written.extend(
            figures::compare_dirs(&results, &base, &out).with_context(|| {
                format!(
                    "cannot compare {} with {}",
                    results.display(),
                    base.display()
                )
            })?,
        );
    }
    if !quiet {
        let text: String = written
            .iter()
            .map(|p| format!("{}\n", p.display()))
            .collect();
        write_stdout(&text)?;
    }
    Ok(true)
}

/// `sweep plot` never draws into a reproduction's figures directory (`results/figures/`, the
/// committed Figs. 5-18): a directory named `figures` beside a `REPRODUCTION.md` is
/// `sweep reproduce`'s alone. Bad input (exit 2), before anything is drawn.
fn refuse_reproduction_figures(out: &Path) -> Result<()> {
    let report = out
        .parent()
        .filter(|_| out.file_name() == Some("figures".as_ref()))
        .map(|d| d.join(reproduce::REPORT_FILE));
    match report {
        Some(r) if r.is_file() => anyhow::bail!(
            "{}: holds the reproduction's figures ({} beside it, written by `sweep reproduce`), \
             and `sweep plot` never writes there; give another directory with --out DIR \
             (e.g. `sweep plot {} --out /tmp/figures`)",
            out.display(),
            r.display(),
            out.parent().map_or(Path::new("."), |p| p).display()
        ),
        _ => Ok(()),
    }
}

/// `sweep check`: the report of [`check::report`] on stdout.
fn check_study(args: CheckArgs) -> Result<bool> {
    let CheckArgs { study, list } = args;
    write_stdout(&check::report(&study, list)?)?;
    Ok(true)
}

/// Write to stdout; a closed pipe (`sweep check --list STUDY | head`) is not an error.
fn write_stdout(text: &str) -> Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::Error::new(e).context("cannot write to stdout"))
        }
        _ => Ok(()),
    }
}
