//! Launches: one take-off summary, many in parallel (the study engine's evaluation of a point,
//! on a rayon pool, with the interpreter released), one full history.

use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use serde_json::Value as Json;
use tipoff::{Params, Sample};
use tipoff_study::outputs::{self, CATALOG};
use tipoff_study::{Evaluate, Evaluation, Point, Solver};

use crate::convert::{self, array};
use crate::errors::to_py_err;
use crate::params::Resolved;

/// The take-off summary of `params`: every output of the study catalogue by name.
#[pyfunction]
pub fn takeoff<'py>(py: Python<'py>, params: PyRef<'py, Resolved>) -> PyResult<Bound<'py, PyAny>> {
    let p = params.params.clone();
    let out = py.detach(|| tipoff::takeoff(&p));
    match out {
        Ok(s) => convert::to_py(py, &Json::Object(outputs::extract(&p, &s))),
        Err(e) => Err(to_py_err(py, e, &p)),
    }
}

/// The study engine's evaluation of one parameter set (the solver as every study runs it).
fn evaluation(p: &Params) -> Evaluation {
    let point = Point {
        index: 0,
        sample: None,
        coords: Vec::new(),
        params: p.clone(),
        params_json: String::new(),
        params_sha256: String::new(),
        invalid: None,
    };
    Solver.evaluate(&point)
}

/// Evaluate every parameter set on a pool of `jobs` threads with the interpreter released,
/// in order. A pending signal (Ctrl-C) stops the launching of further points; the error is
/// raised once the launches in flight are done.
fn evaluate_all(py: Python<'_>, params: &[Params], jobs: usize) -> PyResult<Vec<Evaluation>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start {jobs} threads: {e}")))?;
    let stop = AtomicBool::new(false);
    let out = crate::detached::run(
        py,
        || {
            pool.install(|| {
                params
                    .par_iter()
                    .with_max_len(1)
                    .map(|p| (!stop.load(Ordering::Relaxed)).then(|| evaluation(p)))
                    .collect::<Vec<Option<Evaluation>>>()
            })
        },
        || stop.store(true, Ordering::Relaxed),
    )?;
    Ok(out.into_iter().flatten().collect())
}

/// A column of outputs: floats (`NaN` where a row has none), or, when every row has one,
/// integers or flags as such; flags with gaps are a list (`None` in the gaps).
fn column<'py>(
    py: Python<'py>,
    values: &[Option<&Json>],
    flag: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let complete = values.iter().all(|v| v.is_some_and(|j| !j.is_null()));
    if flag {
        if complete {
            let v: Vec<bool> = values
                .iter()
                .map(|v| v.and_then(Json::as_bool).unwrap_or(false))
                .collect();
            return array(py, &v);
        }
        let items: Vec<Option<bool>> = values.iter().map(|v| v.and_then(Json::as_bool)).collect();
        return Ok(PyList::new(py, items)?.into_any());
    }
    let integral = values.iter().flatten().all(|j| j.is_u64() || j.is_i64());
    if complete && integral && !values.is_empty() {
        let v: Vec<i64> = values
            .iter()
            .map(|v| v.and_then(Json::as_i64).unwrap_or(0))
            .collect();
        return array(py, &v);
    }
    let v: Vec<f64> = values
        .iter()
        .map(|v| v.and_then(Json::as_f64).unwrap_or(f64::NAN))
        .collect();
    array(py, &v)
}

/// The columns of evaluated rows: `status`, every catalogue output (in the catalogue's
/// order; tabulated for ok rows only, as a study table), `error`.
fn columns<'py>(py: Python<'py>, rows: &[Evaluation]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let status: Vec<&str> = rows.iter().map(|r| r.status.as_str()).collect();
    d.set_item("status", PyList::new(py, status)?)?;
    for o in CATALOG {
        let values: Vec<Option<&Json>> = rows
            .iter()
            .map(|r| match r.status {
                tipoff_study::Status::Ok => r.outputs.as_ref().and_then(|m| m.get(o.name)),
                _ => None,
            })
            .collect();
        d.set_item(o.name, column(py, &values, o.flag)?)?;
    }
    let errors: Vec<Option<&str>> = rows.iter().map(|r| r.error.as_deref()).collect();
    d.set_item("error", PyList::new(py, errors)?)?;
    Ok(d)
}

/// Launch every parameter set on `jobs` threads (default: the available parallelism); the
/// columns of the rows, in order.
#[pyfunction]
#[pyo3(signature = (params, jobs=None))]
pub fn takeoff_many<'py>(
    py: Python<'py>,
    params: Vec<PyRef<'py, Resolved>>,
    jobs: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let jobs = jobs
        .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
        .unwrap_or(1)
        .max(1);
    let list: Vec<Params> = params.iter().map(|r| r.params.clone()).collect();
    drop(params);
    let rows = evaluate_all(py, &list, jobs)?;
    columns(py, &rows)
}

/// One float column of the history.
fn series<'py>(
    py: Python<'py>,
    h: &[Sample],
    f: impl Fn(&Sample) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    array(py, &h.iter().map(f).collect::<Vec<f64>>())
}

/// The history as columns, SI units (m, m/s, rad, rad/s, N): time, phase, the motion, the
/// pitch in its formulations, the CG, the shoe forces, the constraint functions, which shoes
/// bear.
fn history<'py>(py: Python<'py>, h: &[Sample]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    type Get = fn(&Sample) -> f64;
    let cols: [(&str, Get); 16] = [
        ("t", |s| s.t),
        ("zeta", |s| s.zeta),
        ("zeta_dot", |s| s.zeta_dot),
        ("theta_r", |s| s.theta_r),
        ("theta_r_dot", |s| s.theta_r_dot),
        ("theta", |s| s.theta),
        ("theta_dot", |s| s.theta_dot),
        ("theta_dot_plain", |s| s.theta_dot_plain),
        ("theta_guideway", |s| s.theta_guideway),
        ("theta_guideway_dot", |s| s.theta_guideway_dot),
        ("w_cg", |s| s.w_cg),
        ("w_cg_dot", |s| s.w_cg_dot),
        ("lambda_1", |s| s.lambda_1),
        ("lambda_2", |s| s.lambda_2),
        ("g_1", |s| s.g_1),
        ("g_2", |s| s.g_2),
    ];
    for (name, f) in cols {
        d.set_item(name, series(py, h, f)?)?;
    }
    let phase: Vec<&str> = h.iter().map(|s| convert::phase_name(s.phase)).collect();
    d.set_item("phase", PyList::new(py, phase)?)?;
    let on = |f: fn(&Sample) -> bool| array(py, &h.iter().map(f).collect::<Vec<bool>>());
    d.set_item("rear_on", on(|s| s.on.rear)?)?;
    d.set_item("front_on", on(|s| s.on.front)?)?;
    Ok(d)
}

/// The contact events of resting shoes, in time order, as dicts.
fn events<'py>(py: Python<'py>, log: &tipoff::ContactLog) -> PyResult<Bound<'py, PyList>> {
    let items = log
        .events
        .iter()
        .map(|e| {
            let d = PyDict::new(py);
            d.set_item("t", e.t)?;
            d.set_item(
                "shoe",
                match e.shoe {
                    tipoff::Shoe::Rear => "rear",
                    tipoff::Shoe::Front => "front",
                },
            )?;
            d.set_item(
                "kind",
                match e.kind {
                    tipoff::EventKind::LiftOff => "lift_off",
                    tipoff::EventKind::Impact => "impact",
                    tipoff::EventKind::Closure => "closure",
                },
            )?;
            d.set_item("velocity_before", e.velocity_before)?;
            d.set_item("velocity_after", e.velocity_after)?;
            d.set_item("impulse", e.impulse)?;
            d.set_item("energy_lost", e.energy_lost)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

/// One launch with its full history: the summary (as `takeoff`), the history columns, the
/// events, RocketPy's `initial_solution` and the take-off state document (`takeoff.json`).
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    params: PyRef<'py, Resolved>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.params.clone();
    let sol = py
        .detach(|| tipoff::simulate(&p))
        .map_err(|e| to_py_err(py, e, &p))?;
    let s = &sol.summary;
    let d = PyDict::new(py);
    d.set_item(
        "takeoff",
        convert::to_py(py, &Json::Object(outputs::extract(&p, s)))?,
    )?;
    d.set_item("history", history(py, &sol.history)?)?;
    d.set_item("events", events(py, &s.contact)?)?;
    let init = tipoff_study::takeoff::initial_solution(&p, s);
    d.set_item("initial_solution", init.to_vec())?;
    d.set_item(
        "takeoff_state",
        convert::to_py(py, &tipoff_study::takeoff::document(&p, s))?,
    )?;
    Ok(d)
}
