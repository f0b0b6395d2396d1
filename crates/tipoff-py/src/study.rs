//! Studies: a study file run by the study engine exactly as `sweep run` runs it (the same
//! plan, records, resume and tables), from Python.

use std::path::PathBuf;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tipoff_study::{Plan, RunOptions, RunReport};

/// An error and its causes, one line: what `sweep` prints.
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(&format!(": {s}"));
        source = s.source();
    }
    text
}

/// What a run did, as a dict.
fn report<'py>(py: Python<'py>, r: &RunReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("out_dir", r.out_dir.clone())?;
    d.set_item("points", r.points)?;
    d.set_item("unique", r.unique)?;
    d.set_item("resumed", r.resumed)?;
    d.set_item("computed", r.computed)?;
    d.set_item("stale", r.stale)?;
    d.set_item("wall_s", r.wall.as_secs_f64())?;
    d.set_item("jobs", r.jobs)?;
    let totals = PyDict::new(py);
    for (status, n) in r.totals.counts() {
        totals.set_item(status.as_str(), n)?;
    }
    d.set_item("totals", totals)?;
    Ok(d)
}

/// Run the study file `path` into `out` (default: the study's results directory, as `sweep
/// run`), resuming what an earlier run left there (`force`: start over), on `jobs` threads.
#[pyfunction]
#[pyo3(signature = (path, out=None, jobs=None, progress=true, force=false))]
pub fn run_study<'py>(
    py: Python<'py>,
    path: PathBuf,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    progress: bool,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let plan = py
        .detach(|| Plan::from_file(&path))
        .map_err(|e| PyValueError::new_err(chain(&e)))?;
    if plan.optimization.is_some() {
        return Err(PyValueError::new_err(format!(
            "{}: an optimization study (design = \"optimize\") is searched by `sweep run`; run_study runs grid and sampled studies",
            path.display()
        )));
    }
    let opts = RunOptions {
        jobs: jobs
            .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
            .unwrap_or(1)
            .max(1),
        out_dir: out.unwrap_or_else(|| plan.results_dir()),
        force,
        progress,
        verbose: false,
        wait: false,
        quarantine: false,
        stop: Default::default(),
    };
    // Ctrl-C stops the run: no point starts after it, the launches in flight are recorded,
    // and KeyboardInterrupt is raised once they are (no tables; a rerun resumes).
    let stop = opts.stop.clone();
    let done = crate::detached::run(py, || tipoff_study::run(&plan, &opts), || stop.stop());
    let r = done?.map_err(|e| PyRuntimeError::new_err(chain(&e)))?;
    report(py, &r)
}
