//! The command line of `sweep`: the clap types of every subcommand, their help texts and the
//! parsers of the values clap cannot check by type (`--jobs`, `--shard`, `--shards`).
//!
//! Nothing here runs anything: [`crate::commands`] takes a parsed [`Command`] and does it.

use std::num::NonZeroUsize;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use tipoff_study::results::LimitBounds;
use tipoff_study::run::Shard;

/// `sweep --help`'s epilogue: examples and the exit-code rule every subcommand follows (each
/// subcommand's help says what it means there).
pub const TOP_HELP: &str = "\
Examples:
  sweep run studies/mass_rigidity.toml --plot
  sweep launch studies/case3.toml
  sweep check studies/guideway_length.toml
  sweep plot results/case3

Exit codes (every subcommand):
  0  done: every point computed and classified -- out-of-regime and invalid points are
     findings, counted in the summary line, not failures
  1  launches failed (solver errors), points missing (merge), a published number outside
     its tolerance or a claim's verdict changed (reproduce), no confirmed optimum
     (optimization); with --strict (run, merge, launch) also any point that is not ok
  2  bad input, nothing run (or the run could not proceed: a results directory in use)";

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
skipped. --plot draws the figures afterwards, as `sweep plot <out>` does. Exit codes: 0 every
point has its row (ok, out_of_regime or invalid: the last two are findings, counted in the
summary line), 1 some launches failed (tables complete) or, with --strict, some point is not
ok, 2 bad input. An optimization study exits 0 when an optimum was found and its
verification confirms it, 1 otherwise (--strict is refused there).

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
or a plain `sweep run` launches just them. Exit codes: 0 every point present (out_of_regime
and invalid rows are findings), 1 points missing or some launches failed (tables then
complete) or, with --strict, some point not ok, 2 bad input.";

const PLOT_EXAMPLES: &str = "\
Examples:
  sweep plot results/mass_rigidity                 # contour maps -> results/mass_rigidity/figures/
  sweep plot results/guideway_length --out /tmp/gl # one curve per EI set
  sweep plot results/case3                         # a launch's time histories
  sweep plot results --out /tmp/launches          # overlay every launch directory in results/
  sweep plot results/resting_shoes --compare results/mass_rigidity   # and the differences
  sweep plot results/mass_rigidity --limit theta_dot_deg:abs_max=20 --out /tmp/f  # where |rate| <= 20 holds

What is drawn depends on what the directory holds: table.json of a two-axis study: one filled
contour map per <output>.csv matrix (log axes where the axis is log-spaced), or one line chart
per matrix with a curve per set; a one-axis study: a line chart per output; history.json (a
launch): pitch angle, pitch rate and shoe forces against time with t_F and t_R marked (and the
contact events of resting shoes, with a figure of the gaps while they are off);
subdirectories holding history.json: pitch angle and rate overlaid. --compare BASE_DIR adds
compare_<output>: each contour matrix minus BASE_DIR's on the same grid. Each figure is written as
<name>.svg and <name>.png. Never into a reproduction's figures (a figures/ directory beside
REPRODUCTION.md, as results/figures/: `sweep reproduce` draws those), so `sweep plot results`
needs --out. Exit codes: 0 ok, 2 nothing to plot or bad input.";

const LAUNCH_EXAMPLES: &str = "\
Examples:
  sweep launch studies/case3.toml                  # -> results/case3/history.{csv,json}
  sweep launch studies/case1.toml --out /tmp/c1.csv

The parameter file holds [base]-style overrides of Table 1 at its top level (Params fields,
`model`, `rigid`). Exit codes: 0 ok, or out of the model's regime (a finding: said on
stderr, no history written), 1 the launch failed (a solver error) or, with --strict, is out of
regime, 2 bad input (invalid parameters included).";

const REPRODUCE_EXAMPLES: &str = "\
Examples:
  sweep reproduce                 # full run -> results/REPRODUCTION.md, results/figures/
  sweep reproduce --quick         # coarse grids -> results/quick/

Runs the validation launches of Sec. 3 and the studies guideway_length, shoe_distance and
mass_rigidity (resumable, as `sweep run`), draws Figs. 5-18, and writes REPRODUCTION.md: every
published number beside ours with its tolerance, every textual claim of Secs. 3-4 with PASS,
FAIL or REPORTED and the numbers behind it. Exit codes: 0 every published number within its
tolerance and every claim's verdict the documented one (11 claims FAIL: documented findings,
the paper's text this model does not reproduce), 1 a published number outside its tolerance
or a claim's verdict changed (a check broke, or the model did: the message names the claim),
2 the reproduction could not run.";

const REPORT_EXAMPLES: &str = "\
Examples:
  sweep report results/dispersion                 # -> results/dispersion/report.html
  sweep run studies/guideway_length.toml --report # run, draw the figures, write the page

One HTML file with nothing to fetch (figures embedded): the study file (checked against the
tables' hashes), the plan, the fixed design with units, the counts of ok, out-of-regime,
invalid and failed points, the statistics and Sobol' indices of a sampled design or the
optimum of an optimization, every figure (drawn first if the directory has none), and the
points that are not ok with their reasons. Exit codes: 0 written, 2 nothing to report or bad
input.";

const CHECK_EXAMPLES: &str = "\
Examples:
  sweep check studies/mass_rigidity.toml
  sweep check studies/shoe_distance.toml --list    # every point's axis values";

const PARAMS_EXAMPLES: &str = "\
Examples:
  sweep params
  sweep params --json
  sweep params --markdown > docs/PARAMETERS.md    # regenerate the page";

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
    after_help = TOP_HELP
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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
    /// Write one self-contained HTML page of a results directory (report.html).
    #[command(after_help = REPORT_EXAMPLES)]
    Report(ReportArgs),
    /// List every input parameter: key, meaning, unit, default, rule, the paper's symbol
    /// (docs/PARAMETERS.md).
    #[command(after_help = PARAMS_EXAMPLES)]
    Params(ParamsArgs),
}

/// The arguments of `sweep params`.
#[derive(Args)]
pub struct ParamsArgs {
    /// As JSON: an array of objects (key, group, symbol, unit, meaning, default, rule).
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// As Markdown: docs/PARAMETERS.md.
    #[arg(long)]
    pub markdown: bool,
}

/// The arguments of `sweep report`.
#[derive(Args)]
pub struct ReportArgs {
    /// Results directory of a study (table.json) or an optimization (optimum.json).
    pub results: PathBuf,
    /// The study file, shown on the page and checked against the tables (default:
    /// studies/<the tables' study file>, if it exists).
    #[arg(long, value_name = "FILE")]
    pub study: Option<PathBuf>,
    /// The page's path (default: <results>/report.html).
    #[arg(short, long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Do not print the page's path.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The arguments of `sweep run`.
#[derive(Args)]
pub struct RunArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Worker threads (default: all cores; at most the available parallelism).
    #[arg(short, long, value_parser = parse_jobs)]
    pub jobs: Option<NonZeroUsize>,
    /// Results directory (default: results/<study name>).
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// No progress bar and no summary lines (errors are still printed).
    #[arg(short, long)]
    pub quiet: bool,
    /// Discard the results already in the directory and start over.
    #[arg(long)]
    pub force: bool,
    /// Draw the figures at the end, into <out>/figures (as `sweep plot`).
    #[arg(long)]
    pub plot: bool,
    /// Draw the figures and write <out>/report.html at the end (as `sweep report`).
    #[arg(long, conflicts_with_all = ["shard", "shards"])]
    pub report: bool,
    /// If another run is writing into the results directory, wait for it to finish and
    /// resume from its results (default: refuse at once, exit 2).
    #[arg(long)]
    pub wait: bool,
    /// Move damaged lines of the record files (not a record, or a checksum that does not
    /// match: edited or damaged) to points.damaged.jsonl and go on without them, their
    /// points run again (default: refuse the directory, exit 2).
    #[arg(long)]
    pub quarantine: bool,
    /// Run only shard K of N (0-based): the grid indices i with i % N == K, records into
    /// points.K-of-N.jsonl, no tables (merge them with `sweep merge`).
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with_all = ["shards", "plot"])]
    pub shard: Option<Shard>,
    /// Run shard K of N, K from JOB_COMPLETION_INDEX (Kubernetes Indexed Job),
    /// AWS_BATCH_JOB_ARRAY_INDEX or SLURM_ARRAY_TASK_ID, the first set.
    #[arg(long, value_name = "N", value_parser = parse_shards, conflicts_with = "plot")]
    pub shards: Option<usize>,
    /// Exit 1 when any point is not `ok` (out_of_regime and invalid rows included; by default
    /// they are findings and the run exits 0).
    #[arg(long, conflicts_with_all = ["shard", "shards"])]
    pub strict: bool,
}

/// The arguments of `sweep merge`.
#[derive(Args)]
pub struct MergeArgs {
    /// Study file (TOML), the one the shards ran.
    pub study: PathBuf,
    /// Results directory (default: results/<study name>).
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Group missing points by the shards of this count (default: the count of the
    /// run.K-of-N.json files, if they agree).
    #[arg(long, value_name = "N", value_parser = parse_shards)]
    pub shards: Option<usize>,
    /// No summary lines (errors and missing points are still printed).
    #[arg(short, long)]
    pub quiet: bool,
    /// If a run or shards are writing into the directory, wait for them to finish.
    #[arg(long)]
    pub wait: bool,
    /// Exit 1 when any point is not `ok` (out_of_regime and invalid rows included).
    #[arg(long)]
    pub strict: bool,
}

/// The arguments of `sweep launch`.
#[derive(Args)]
pub struct LaunchArgs {
    /// Parameter file (TOML: overrides of Table 1 at the top level).
    pub params: PathBuf,
    /// History CSV file; the JSON goes beside it with extension .json, and events.csv and
    /// takeoff.json into its directory under those names (another launch there replaces
    /// them) (default: results/<file stem>/history.csv).
    #[arg(short, long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Do not print the summary.
    #[arg(short, long)]
    pub quiet: bool,
    /// Exit 1 when the launch is out of the model's regime (by default a finding, exit 0).
    #[arg(long)]
    pub strict: bool,
}

/// The arguments of `sweep reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// Coarse Section 4 grids (a quarter of the steps): seconds after the build (README, "Timings").
    #[arg(long)]
    pub quick: bool,
    /// Output directory (default: results, or results/quick with --quick).
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Directory of the study files.
    #[arg(long, value_name = "DIR", default_value = "studies")]
    pub studies: PathBuf,
    /// Worker threads (default: all cores; at most the available parallelism).
    #[arg(short, long, value_parser = parse_jobs)]
    pub jobs: Option<NonZeroUsize>,
    /// No progress bars and no summary lines.
    #[arg(short, long)]
    pub quiet: bool,
    /// Discard earlier study results in the output directory and start over.
    #[arg(long)]
    pub force: bool,
}

/// The arguments of `sweep plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// Results directory.
    pub results: PathBuf,
    /// Where the figures go (default: RESULTS/figures).
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Do not print the files written.
    #[arg(short, long)]
    pub quiet: bool,
    /// Also draw `compare_<output>`: each contour matrix minus the one of this other study's
    /// results directory on the same grid (e.g. results/mass_rigidity).
    #[arg(long, value_name = "BASE_DIR")]
    pub compare: Option<PathBuf>,
    /// Draw a limit on every contour map of a two-dimensional study (beside its [limits]):
    /// the region beyond greyed, its boundary in red. OUTPUT:KEY=VALUE[,KEY=VALUE], keys
    /// abs_max, min, max (e.g. theta_dot_deg:abs_max=20); repeatable.
    #[arg(long = "limit", value_name = "LIMIT", value_parser = parse_limit)]
    pub limits: Vec<LimitBounds>,
}

/// `--limit OUTPUT:KEY=VALUE[,KEY=VALUE]`: an output of the catalogue with at least one of
/// `abs_max`, `min`, `max`, finite, `min < max`.
fn parse_limit(s: &str) -> Result<LimitBounds, String> {
    let form = "expected OUTPUT:KEY=VALUE[,KEY=VALUE] with keys abs_max, min, max (e.g. theta_dot_deg:abs_max=20)";
    let (name, bounds) = s.split_once(':').ok_or_else(|| format!("`{s}`: {form}"))?;
    let o = tipoff_study::outputs::find(name)
        .filter(|o| !o.flag)
        .ok_or_else(|| format!("`{name}` is not a numeric output (the names are the table's columns, e.g. theta_dot_deg)"))?;
    let mut l = LimitBounds {
        output: o.name.to_string(),
        min: None,
        max: None,
        abs_max: None,
    };
    for kv in bounds.split(',') {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| format!("`{kv}`: {form}"))?;
        let x: f64 = v
            .trim()
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| format!("{name}: {k} = `{v}` is not a finite number"))?;
        let slot = match k.trim() {
            "abs_max" if x > 0.0 => &mut l.abs_max,
            "abs_max" => return Err(format!("{name}: abs_max must be > 0, not {v}")),
            "min" => &mut l.min,
            "max" => &mut l.max,
            other => return Err(format!("{name}: unknown key `{other}`; {form}")),
        };
        if slot.replace(x).is_some() {
            return Err(format!("{name}: {k} given twice"));
        }
    }
    if let (Some(lo), Some(hi)) = (l.min, l.max) {
        if lo >= hi {
            return Err(format!("{name}: min ({lo}) must be below max ({hi})"));
        }
    }
    Ok(l)
}

/// The arguments of `sweep check`.
#[derive(Args)]
pub struct CheckArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// List every point's axis values.
    #[arg(long)]
    pub list: bool,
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
