//! Criterion benchmark of a 1000-launch sweep at 1 and 2 threads, through the library's `run`
//! (plan already expanded; includes writing points.jsonl, table.csv/json and run.json, as a
//! real run does). Throughput is reported in launches (elements) per second.
//!
//! Two workloads of cheap launches, so that the engine's own overhead is visible:
//! `rigid` (the Yao & Zhang R.R. model, truly rigid bodies, ~1 ms a launch) and `elastic_n2`
//! (E.E. with two modes per beam, ~2-3 ms). 1000 distinct guideway lengths 6..10 m.
//!
//! Run: `cargo bench -p sweep --bench sweep`; results in `benches/README.md`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use sweep::{run, Plan, RunOptions};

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
                jobs,
                out_dir: dir.path().to_path_buf(),
                force: true,
                progress: false,
                verbose: false,
                wait: false,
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

criterion_group!(benches, sweep_1000);
criterion_main!(benches);
