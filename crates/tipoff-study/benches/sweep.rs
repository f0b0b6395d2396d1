//! Criterion benchmark of a 1000-launch sweep at 1 and 2 threads, through the library's `run`
//! (plan already expanded; includes writing points.jsonl, table.csv/json and run.json, as a
//! real run does). Throughput is reported in launches (elements) per second.
//!
//! Two workloads of cheap launches, so that the engine's own overhead is visible:
//! `rigid` (the Yao & Zhang R.R. model, truly rigid bodies, ~1 ms a launch) and `elastic_n2`
//! (E.E. with two modes per beam, ~2-3 ms). 1000 distinct guideway lengths 6..10 m.
//!
//! Run: `cargo bench -p tipoff-study --bench sweep`; results in `benches/README.md`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use tipoff_study::{run, Plan, RunOptions};

const LAUNCHES: u64 = 1000;

fn plan(base: &str) -> Plan {
    let text = format!(
        "[base]\n{base}\n[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\npoints = {LAUNCHES}\n"
    );
    Plan::from_str(&text, Path::new("bench.toml")).expect("the benchmark study is valid")
}

fn sweep_1000(c: &mut Criterion) {
    let workloads = [
        ("rigid", plan("model = \"yao_zhang\"")),
        ("elastic_n2", plan("n_v = 2\nn_g = 2")),
    ];
    let mut g = c.benchmark_group("sweep_1000");
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(30))
        .throughput(Throughput::Elements(LAUNCHES));
    for (name, plan) in &workloads {
        assert_eq!(plan.len() as u64, LAUNCHES);
        for jobs in [1, 2] {
            let dir = tempfile::tempdir().expect("temporary directory");
            let opts = RunOptions {
                force: true,
                ..RunOptions::new(dir.path(), jobs)
            };
            g.bench_function(format!("{name}/jobs_{jobs}"), |b| {
                b.iter(|| {
                    let r = run(plan, &opts).expect("the sweep runs");
                    assert_eq!(r.computed as u64, LAUNCHES);
                    r
                })
            });
        }
    }
    g.finish();
}

/// Launches of the sampled-against-grid comparison (the bound it checks: 10,000 sampled
/// launches within 1.2x the time of 10,000 grid launches of similar points).
const DESIGN_LAUNCHES: u64 = 10_000;

/// The same rigid launcher, its guideway length either on a 10,000-point grid (6..10 m) or
/// drawn from uniform(6, 10) by each sampled design: the launches are alike, so the difference
/// is what sampling, its plan expansion and the statistics files cost. Plan expansion is
/// inside the timed loop for both (a sampled plan draws its rows there).
fn sampled_against_grid(c: &mut Criterion) {
    let n = DESIGN_LAUNCHES;
    let base = "[base]\nmodel = \"yao_zhang\"\n";
    let grid = format!("{base}[[axis]]\nparam = \"l_g\"\nfrom = 6.0\nto = 10.0\npoints = {n}\n");
    let sampled = |design: &str| {
        format!("[study]\ndesign = \"{design}\"\nsamples = {n}\n{base}[[uncertain]]\nparam = \"l_g\"\ndistribution = \"uniform\"\nlow = 6.0\nhigh = 10.0\n")
    };
    let studies = [
        ("grid", grid),
        ("monte_carlo", sampled("monte_carlo")),
        ("sobol", sampled("sobol")),
    ];
    let mut g = c.benchmark_group("design_10000");
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(40))
        .throughput(Throughput::Elements(n));
    for (name, text) in &studies {
        let dir = tempfile::tempdir().expect("temporary directory");
        let opts = RunOptions {
            force: true,
            ..RunOptions::new(dir.path(), 2)
        };
        g.bench_function(format!("{name}/jobs_2"), |b| {
            b.iter(|| {
                let plan = Plan::from_str(text, Path::new("bench.toml")).expect("valid");
                let r = run(&plan, &opts).expect("the sweep runs");
                assert_eq!(r.computed as u64, n);
                r
            })
        });
    }
    g.finish();
}

criterion_group!(benches, sweep_1000, sampled_against_grid);
criterion_main!(benches);
