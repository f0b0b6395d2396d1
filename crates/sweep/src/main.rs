//! `sweep`: run design studies of the tipoff solver.
//!
//! Exit codes: 0 every point ok, 1 some points (or the launch) failed -- the tables are still
//! complete, 2 bad input (or the run could not proceed); the error chain is printed in full.

mod figures;
mod reproduce;

use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use tipoff_study::run::{run_part, shard, Part, Shard};
use tipoff_study::study::{AxisKind, AxisValue, R1Coupling};
use tipoff_study::text::num;
use tipoff_study::{launch, Plan, RunOptions};

const RUN_EXAMPLES: &str = "\
Examples:
  sweep run studies/mass_rigidity.toml
  sweep run studies/guideway_length.toml --jobs 1 --out /tmp/gl
  sweep run studies/shoe_distance.toml --force     # discard earlier results, start over
  sweep run studies/mass_rigidity.toml --plot      # and draw the figures into <out>/figures

Results go to results/<study name>/ (relative to the current directory) unless --out is
given: points.jsonl (one record per point, appended as points finish), table.csv and
table.json (grid order, deterministic bytes), <output>.csv contour matrices for two-axis
studies, run.json (dates, wall times, threads). Rerunning resumes: finished points are
skipped. --plot draws the figures afterwards, as `sweep plot <out>` does. Exit codes: 0 all
points ok, 1 some points failed (tables complete), 2 bad input.

On a cluster (README, \"On a cluster\"; scripts/slurm/):
  sweep run studies/big.toml --shard 3/100 --jobs 4   # shard 3 of 100: indices i % 100 == 3
  sweep merge studies/big.toml --shards 100           # tables of the whole study
A shard writes points.K-of-N.jsonl and run.K-of-N.json into the results directory, no tables,
and exits 0 once each of its points has a record (failed ones included). Without --shard,
inside a SLURM array task, K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN and
N = SLURM_ARRAY_TASK_COUNT; --shards N takes K from JOB_COMPLETION_INDEX (Kubernetes Indexed
Job), AWS_BATCH_JOB_ARRAY_INDEX or SLURM_ARRAY_TASK_ID. A plain run folds the shard files into
points.jsonl and launches only the points still missing.";

const MERGE_EXAMPLES: &str = "\
Examples:
  sweep merge studies/big.toml --shards 100
  sweep merge studies/big.toml --out /scratch/big

Folds every points.K-of-N.jsonl of the results directory into points.jsonl (each point once;
the shard files are then deleted, run.K-of-N.json kept) and writes table.csv, table.json and
the matrices, byte for byte those of a single-machine run. Launches nothing. Idempotent.
When points have no record, writes no tables, lists them by shard (of --shards N, or of the
run.K-of-N.json files) with what each shard's run file says, and exits 1; rerun those shards,
or a plain `sweep run` launches just them. Exit codes: 0 every point present and ok, 1 points
missing or some failed (tables then complete), 2 bad input.";

const PLOT_EXAMPLES: &str = "\
Examples:
  sweep plot results/mass_rigidity                 # contour maps -> results/mass_rigidity/figures/
  sweep plot results/guideway_length --out /tmp/gl # one curve per EI set
  sweep plot results/case3                         # a launch's time histories
  sweep plot results                               # overlay every launch directory in results/
  sweep plot results/resting_shoes --compare results/mass_rigidity   # and the differences

What is drawn depends on what the directory holds: table.json of a two-axis study: one filled
contour map per <output>.csv matrix (log axes where the axis is log-spaced), or one line chart
per matrix with a curve per set; a one-axis study: a line chart per output; history.json (a
launch): pitch angle, pitch rate and shoe forces against time with t_F and t_R marked (and the
contact events of resting shoes, with a figure of the gaps while they are off);
subdirectories holding history.json: pitch angle and rate overlaid. --compare BASE_DIR adds
compare_<output>: each contour matrix minus BASE_DIR's on the same grid. Each figure is written as
<name>.svg and <name>.png. Exit codes: 0 ok, 2 nothing to plot or bad input.";

const LAUNCH_EXAMPLES: &str = "\
Examples:
  sweep launch studies/case3.toml                  # -> results/case3/history.{csv,json}
  sweep launch studies/case1.toml --out /tmp/c1.csv

The parameter file holds [base]-style overrides of Table 1 at its top level (Params fields,
`model`, `rigid`). Exit codes: 0 ok, 1 the launch failed, 2 bad input.";

const REPRODUCE_EXAMPLES: &str = "\
Examples:
  sweep reproduce                 # full run -> results/REPRODUCTION.md, results/figures/
  sweep reproduce --quick         # coarse grids -> results/quick/

Runs the validation launches of Sec. 3 and the studies guideway_length, shoe_distance and
mass_rigidity (resumable, as `sweep run`), draws Figs. 5-18, and writes REPRODUCTION.md: every
published number beside ours with its tolerance, every textual claim of Secs. 3-4 with PASS,
FAIL or REPORTED and the numbers behind it. Exit codes: 0 every published number within its
tolerance (claims may fail: they are findings), 1 a published number outside its tolerance,
2 the reproduction could not run.";

const CHECK_EXAMPLES: &str = "\
Examples:
  sweep check studies/mass_rigidity.toml
  sweep check studies/shoe_distance.toml --list    # every point's axis values";

/// `sweep --version`: `0.1.0 (abc1234 2026-12-16)`, the commit as build.rs found it.
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("SWEEP_COMMIT"), ")");

/// Design-space sweeps of the tipoff launch solver.
#[derive(Parser)]
#[command(
    name = "sweep",
    version = VERSION,
    about,
    long_about = "Design-space sweeps of the tipoff launch solver (Chou, Cheng & Huang 2013): run \
study files over grids of launch parameters in parallel and resumably, one launch with its full \
time history, check a study without running it, or plot results as SVG and PNG. Study files are \
documented in studies/README.md.",
    after_help = "Examples:\n  sweep run studies/mass_rigidity.toml --plot\n  sweep launch studies/case3.toml\n  sweep check studies/guideway_length.toml\n  sweep plot results/case3"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study: check every point, launch the ones not done yet, write the tables.
    #[command(after_help = RUN_EXAMPLES)]
    Run(RunArgs),
    /// One launch with its full time history (CSV and JSON).
    #[command(after_help = LAUNCH_EXAMPLES)]
    Launch(LaunchArgs),
    /// Reproduce the paper: validation cases, Section 4 studies, figures, REPRODUCTION.md.
    #[command(after_help = REPRODUCE_EXAMPLES)]
    Reproduce(ReproduceArgs),
    /// Draw the figures of a results directory (a study's, a launch's, or a directory of
    /// launches) as SVG and PNG.
    #[command(after_help = PLOT_EXAMPLES)]
    Plot(PlotArgs),
    /// Fold the shards' records of a study and write its tables (launches nothing).
    #[command(after_help = MERGE_EXAMPLES)]
    Merge(MergeArgs),
    /// Check a study and print its plan without running anything.
    #[command(after_help = CHECK_EXAMPLES)]
    Check(CheckArgs),
}

// `sweep run`.
#[derive(Args)]
struct RunArgs {
    /// Study file (TOML).
    study: PathBuf,
    /// Worker threads (default: all cores; at most the available parallelism).
    #[arg(short, long, value_parser = parse_jobs)]
    jobs: Option<NonZeroUsize>,
    /// Results directory (default: results/<study name>).
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// No progress bar and no summary lines (errors are still printed).
    #[arg(short, long)]
    quiet: bool,
    /// Discard the results already in the directory and start over.
    #[arg(long)]
    force: bool,
    /// Draw the figures at the end, into <out>/figures (as `sweep plot`).
    #[arg(long)]
    plot: bool,
    /// If another run is writing into the results directory, wait for it to finish and
    /// resume from its results (default: refuse at once, exit 2).
    #[arg(long)]
    wait: bool,
    /// Run only shard K of N (0-based): the grid indices i with i % N == K, records into
    /// points.K-of-N.jsonl, no tables (merge them with `sweep merge`).
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with_all = ["shards", "plot"])]
    shard: Option<Shard>,
    /// Run shard K of N, K from JOB_COMPLETION_INDEX (Kubernetes Indexed Job),
    /// AWS_BATCH_JOB_ARRAY_INDEX or SLURM_ARRAY_TASK_ID, the first set.
    #[arg(long, value_name = "N", value_parser = parse_shards, conflicts_with = "plot")]
    shards: Option<usize>,
}

// `sweep merge`.
#[derive(Args)]
struct MergeArgs {
    /// Study file (TOML), the one the shards ran.
    study: PathBuf,
    /// Results directory (default: results/<study name>).
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Group missing points by the shards of this count (default: the count of the
    /// run.K-of-N.json files, if they agree).
    #[arg(long, value_name = "N", value_parser = parse_shards)]
    shards: Option<usize>,
    /// No summary lines (errors and missing points are still printed).
    #[arg(short, long)]
    quiet: bool,
    /// If a run or shards are writing into the directory, wait for them to finish.
    #[arg(long)]
    wait: bool,
}

// `sweep launch`.
#[derive(Args)]
struct LaunchArgs {
    /// Parameter file (TOML: overrides of Table 1 at the top level).
    params: PathBuf,
    /// History CSV file; the JSON goes beside it with extension .json
    /// (default: results/<file stem>/history.csv).
    #[arg(short, long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Do not print the summary.
    #[arg(short, long)]
    quiet: bool,
}

// `sweep reproduce`.
#[derive(Args)]
struct ReproduceArgs {
    /// Coarse Section 4 grids (a quarter of the steps): seconds after the build (README, "Timings").
    #[arg(long)]
    quick: bool,
    /// Output directory (default: results, or results/quick with --quick).
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Directory of the study files.
    #[arg(long, value_name = "DIR", default_value = "studies")]
    studies: PathBuf,
    /// Worker threads (default: all cores; at most the available parallelism).
    #[arg(short, long, value_parser = parse_jobs)]
    jobs: Option<NonZeroUsize>,
    /// No progress bars and no summary lines.
    #[arg(short, long)]
    quiet: bool,
    /// Discard earlier study results in the output directory and start over.
    #[arg(long)]
    force: bool,
}

// `sweep plot`.
#[derive(Args)]
struct PlotArgs {
    /// Results directory.
    results: PathBuf,
    /// Where the figures go (default: RESULTS/figures).
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Do not print the files written.
    #[arg(short, long)]
    quiet: bool,
    /// Also draw `compare_<output>`: each contour matrix minus the one of this other study's
    /// results directory on the same grid (e.g. results/mass_rigidity).
    #[arg(long, value_name = "BASE_DIR")]
    compare: Option<PathBuf>,
}

// `sweep check`.
#[derive(Args)]
struct CheckArgs {
    /// Study file (TOML).
    study: PathBuf,
    /// List every point's axis values.
    #[arg(long)]
    list: bool,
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            // The full chain, without a backtrace (RUST_BACKTRACE is for panics).
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                let text = cause.to_string();
                let mut lines = text.trim_end().lines();
                eprintln!("  caused by: {}", lines.next().unwrap_or_default());
                for l in lines {
                    eprintln!("    {l}");
                }
            }
            ExitCode::from(2)
        }
    }
}

/// The validity limits the points are checked against (docs/REGIME.md): those of the first
/// point, or "varies" when an axis changes them.
fn regime_text(plan: &Plan) -> String {
    let r = &plan.points[0].params.regime;
    if plan.points.iter().any(|p| p.params.regime != *r) {
        return "varies across the points (docs/REGIME.md)".into();
    }
    regime_of(&plan.points[0].params)
}

/// The validity limits of one parameter set, as `sweep check` prints them.
fn regime_of(p: &tipoff::Params) -> String {
    let r = &p.regime;
    let n = tipoff_study::text::num;
    format!(
        "|w|/L <= {}, |dw/dx| <= {} rad, arcsine arguments <= {}, |theta| <= {} rad{} (docs/REGIME.md)",
        n(r.max_deflection_ratio),
        n(r.max_slope),
        n(r.max_asin_argument),
        n(r.max_abs_theta),
        if *r == tipoff::Regime::default() { ", the defaults" } else { "" }
    )
}

/// `Ok(true)`: everything ok; `Ok(false)`: some points (or the launch) failed.
fn dispatch(command: Command) -> Result<bool> {
    match command {
        Command::Run(args) => run_study(args),
        Command::Launch(args) => launch_one(args),
        Command::Reproduce(args) => reproduce(args),
        Command::Plot(args) => plot_results(args),
        Command::Check(args) => check_study(args),
        Command::Merge(args) => merge_study(args),
    }
}

/// `--shard K/N`.
fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
}

/// `--shards N`: a positive shard count.
fn parse_shards(s: &str) -> Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("expected a number of shards, at least 1, not `{s}`"))?;
    if n == 0 {
        return Err("the shard count must be at least 1, not 0".into());
    }
    Ok(n)
}

/// `--jobs N`: a positive thread count (clap's own message for 0 is about Rust types).
fn parse_jobs(s: &str) -> Result<NonZeroUsize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("expected a number of threads, at least 1, not `{s}`"))?;
    NonZeroUsize::new(n).ok_or_else(|| "must be at least 1".to_string())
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
fn rate_text(report: &tipoff_study::RunReport) -> String {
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
        plot: draw,
        wait,
        shard: flag,
        shards,
    } = args;
    let selected = shard::select(flag, shards, |v| std::env::var(v).ok())
        .map_err(anyhow::Error::msg)
        .context("cannot tell which shard to run")?;
    if let (Some((s, from)), true) = (&selected, draw) {
        anyhow::bail!("--plot draws a study's tables, and shard {s} ({from}) writes none: plot after `sweep merge`");
    }
    let plan = Plan::from_file(&study)?;
    let part = selected
        .as_ref()
        .map_or(Part::Whole, |(s, _)| Part::Shard(*s));
    let report = run_part(
        &plan,
        &RunOptions {
            jobs: jobs_or_all(jobs),
            out_dir: out.unwrap_or_else(|| plan.results_dir()),
            force,
            progress: !quiet,
            verbose: !quiet,
            wait,
        },
        part,
    )
    .with_context(|| format!("study {} did not complete", study.display()))?;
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
    if draw {
        let figures = report.out_dir.join("figures");
        let written = figures::plot_dir(&report.out_dir, &figures).with_context(|| {
            format!(
                "study {} ran (tables in {}), but its results cannot be plotted",
                study.display(),
                report.out_dir.display()
            )
        })?;
        if !quiet {
            eprintln!(
                "sweep: {} figure files in {}",
                written.len(),
                figures.display()
            );
        }
    }
    Ok(report.all_ok())
}

/// `sweep merge`: fold the shard files and write the tables; points missing is exit 1.
fn merge_study(args: MergeArgs) -> Result<bool> {
    let MergeArgs {
        study,
        out,
        shards,
        quiet,
        wait,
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
    Ok(report.all_ok())
}

/// `sweep launch`: one launch with its full history; a failed launch is exit 1.
fn launch_one(args: LaunchArgs) -> Result<bool> {
    let LaunchArgs { params, out, quiet } = args;
    let input = launch::load(&params)?;
    let sol = match tipoff::simulate(&input.params) {
        Ok(s) => s,
        Err(e @ tipoff::SolveError::OutOfRegime(_)) => {
            // Not a failure of the solver: the design is outside what the model can answer.
            eprintln!("error: {}: {e}", params.display());
            return Ok(false);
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
/// report; a published number outside its tolerance is exit 1.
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
    let start = std::time::Instant::now();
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
        text.push_str(&format!(
            "claims: {} PASS, {} FAIL, {} REPORTED; {} figure files; report {} ({:.1} s)\n",
            n(Verdict::Pass),
            n(Verdict::Fail),
            n(Verdict::Reported),
            outcome.figures.len(),
            outcome.report.display(),
            start.elapsed().as_secs_f64()
        ));
        write_stdout(&text)?;
    }
    if !outcome.published_ok() {
        eprintln!(
            "error: a published number is outside its tolerance (see {})",
            outcome.report.display()
        );
    }
    Ok(outcome.published_ok())
}

/// `sweep plot`: the figures of a results directory.
fn plot_results(args: PlotArgs) -> Result<bool> {
    let PlotArgs {
        results,
        out,
        quiet,
        compare,
    } = args;
    let out = out.unwrap_or_else(|| results.join("figures"));
    let mut written = figures::plot_dir(&results, &out)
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

/// `sweep check`: the plan as [`describe`] prints it, with `--list` every point's axis values.
/// The plan is the one `sweep run` builds (`Plan::from_file`), so check refuses what run does.
fn check_study(args: CheckArgs) -> Result<bool> {
    let CheckArgs { study, list } = args;
    if is_parameter_file(&study) {
        return check_parameter_file(&study);
    }
    let plan = Plan::from_file(&study)?;
    let mut text = describe(&plan);
    if list {
        for p in &plan.points {
            let note = p
                .invalid
                .as_ref()
                .map(|e| format!("  INVALID: {e}"))
                .unwrap_or_default();
            let role = |sm: &tipoff_study::Sampling, r: usize| {
                sm.saltelli_role(r)
                    .map(|x| format!(" ({x})"))
                    .unwrap_or_default()
            };
            let at = match (&plan.sampling, p.sample) {
                (Some(sm), Some(r)) if plan.axes.is_empty() => {
                    format!("sample {r}{}: {}", role(sm, r), sm.values_text(&p.params))
                }
                (Some(sm), Some(r)) => format!(
                    "{}; sample {r}{}: {}",
                    plan.coords_text(&p.coords),
                    role(sm, r),
                    sm.values_text(&p.params)
                ),
                _ => plan.coords_text(&p.coords),
            };
            text.push_str(&format!("{:>6}  {at}{note}\n", p.index));
        }
    }
    write_stdout(&text)?;
    Ok(true)
}

/// A TOML file without any study table (`[study]`, `[base]`, `[[axis]]`, `[couplings]`,
/// `[outputs]`): a parameter file for `sweep launch`. Unreadable or malformed files are left
/// to the study reader, whose errors name the problem.
fn is_parameter_file(path: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return false;
    };
    !["study", "base", "axis", "couplings", "outputs"]
        .iter()
        .any(|k| table.contains_key(*k))
}

/// `sweep check` of a parameter file: resolve and validate it as `sweep launch` does, and say
/// what a launch of it would be.
fn check_parameter_file(path: &Path) -> Result<bool> {
    let input = launch::load(path)?;
    let p = &input.params;
    let kin = tipoff::Kinematics::new(p);
    let (csv, _) = launch::out_paths(path, None);
    let mut s = String::new();
    let mut line = |k: &str, v: String| s.push_str(&format!("{k:<10} {v}\n"));
    line(
        "launch",
        format!(
            "{}: a parameter file for `sweep launch` (no [study], [base] or [[axis]])",
            path.display()
        ),
    );
    line(
        "modes",
        format!("N_v = {}, N_g = {}", p.vehicle_modes(), p.guideway_modes()),
    );
    line(
        "times",
        format!(
            "t_F = {} s, t_R = {} s",
            tipoff_study::text::num(kin.t_f()),
            tipoff_study::text::num(kin.t_r())
        ),
    );
    line("regime", regime_of(p));
    line("check", "valid".into());
    line("results", format!("{} and .json (or --out)", csv.display()));
    write_stdout(&s)?;
    Ok(true)
}

/// The plan as `sweep check` prints it.
fn describe(plan: &Plan) -> String {
    let mut s = String::new();
    let mut line = |k: &str, v: String| s.push_str(&format!("{k:<10} {v}\n"));
    line(
        "study",
        format!(
            "{} ({}, sha256 {})",
            plan.name,
            plan.path.display(),
            &plan.study_sha256[..16]
        ),
    );
    if let Some(d) = &plan.description {
        line("about", d.replace('\n', " "));
    }
    line("points", format!("{} = {}", plan.len(), plan.shape_text()));
    for a in &plan.axes {
        let what = match &a.kind {
            AxisKind::Param(p) if *p == a.name => String::new(),
            AxisKind::Param(p) => format!(" [{p}]"),
            AxisKind::MassRatio => " [rho_g_a_g = m_v / (M_r l_g)]".into(),
            AxisKind::RigidityRatio => " [e_g_i_g = e_v_i_v / R_r]".into(),
            AxisKind::Sets => String::new(),
        };
        line("axis", format!("{}{what}: {}", a.name, a.spec));
    }
    if let Some(sm) = &plan.sampling {
        let extend = if sm.kind.extendable() {
            "extendable: more samples keep these"
        } else {
            "a new set for another sample count"
        };
        let per_point = match plan.axes.is_empty() {
            true => format!("{} launches", sm.rows()),
            false => format!("{} launches at every grid point, the same rows", sm.rows()),
        };
        line(
            "design",
            format!(
                "{}, {} samples, seed {} ({per_point}; {extend})",
                sm.kind.as_str(),
                sm.samples,
                sm.seed,
            ),
        );
        for u in &sm.uncertain {
            line(
                "uncertain",
                format!("{}: {} (nominal {})", u.param, u.spec, num(u.nominal)),
            );
        }
        for l in &sm.limits {
            line("limit", format!("P({}) in stats.csv", l.text()));
        }
    }
    let d_r = match plan.base.d_r {
        Some(v) => format!("fixed at {} in [base]", num(v)),
        None => "= (l_v - d)/2".into(),
    };
    let r1_d = match plan.couplings.r1_d {
        R1Coupling::Fixed => format!("fixed at {}", num(plan.base.r1_d)),
        R1Coupling::FollowsD => format!(
            "follows d (r1_d / d = {} / {})",
            num(plan.base.r1_d),
            num(plan.base.d)
        ),
    };
    line(
        "couplings",
        format!(
            "zeta_f = l_g - d - zeta_r; d_r {}; r1_d {}",
            field_source(plan, "d_r", d_r),
            field_source(plan, "r1_d", r1_d)
        ),
    );
    line(
        "outputs",
        plan.columns
            .iter()
            .map(|o| o.name)
            .collect::<Vec<_>>()
            .join(", "),
    );
    if plan.dims.len() == 2 {
        line(
            "matrices",
            plan.matrices
                .iter()
                .map(|o| o.name)
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    line("regime", regime_text(plan));
    let invalid = plan.invalid_count();
    line(
        "check",
        if invalid == 0 {
            format!("all {} points valid", plan.len())
        } else {
            format!(
                "{invalid} of {} points invalid (recorded as rows, on_invalid = \"record\")",
                plan.len()
            )
        },
    );
    line(
        "results",
        format!("{}/ (or --out)", plan.results_dir().display()),
    );
    s
}

/// Where a field of the plan comes from, as [`describe`] says it: the axis that sets it (at
/// most one does), else `otherwise` (`= (l_v - d)/2`, `fixed at 2.5`).
fn field_source(plan: &Plan, field: &str, otherwise: String) -> String {
    let Some(ax) = plan.axis_setting(field) else {
        return otherwise;
    };
    let some_sets_only = ax
        .values
        .iter()
        .any(|v| matches!(v, AxisValue::Set { fields, .. } if !fields.iter().any(|f| f == field)));
    if some_sets_only {
        format!("set by axis `{}` in some sets, else {otherwise}", ax.name)
    } else {
        format!("set by axis `{}`", ax.name)
    }
}
