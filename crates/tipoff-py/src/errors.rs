//! The exceptions: `SolveError` (a launch that could not be computed), its subclass
//! `OutOfRegime` (a launch that left the model's validity regime, with the check, the value,
//! the limit and when), and `ValueError` for a design that breaks a rule of the model.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value as Json;
use tipoff::regime::Instant;
use tipoff::{Params, SolveError as Error};

use crate::convert;

create_exception!(
    tipoff,
    SolveError,
    PyException,
    "A launch that could not be computed (integration failure, step budget, singular contact \
     matrix); the message says why, where and when."
);
create_exception!(
    tipoff,
    OutOfRegime,
    SolveError,
    "A launch that left the linear model's validity regime (docs/REGIME.md): not a result. \
     Attributes: check, beam, value, limit, field, at, t, phase, x, takeoff (the values \
     computed anyway, a dict, or None)."
);

/// The attributes of an [`OutOfRegime`] exception.
fn regime_attrs<'py>(
    py: Python<'py>,
    o: &tipoff::OutOfRegime,
    p: &Params,
) -> PyResult<Bound<'py, PyDict>> {
    let v = &o.violation;
    let d = PyDict::new(py);
    let (check, beam) = match serde_json::to_value(v.check).unwrap_or(Json::Null) {
        Json::Object(m) => m
            .into_iter()
            .next()
            .map_or((Json::Null, Json::Null), |(k, b)| (Json::from(k), b)),
        other => (other, Json::Null),
    };
    d.set_item("check", convert::to_py(py, &check)?)?;
    d.set_item("beam", convert::to_py(py, &beam)?)?;
    d.set_item("value", v.value)?;
    d.set_item("limit", v.limit)?;
    d.set_item("field", v.check.field())?;
    d.set_item("x", v.x)?;
    let (at, t, phase) = match v.at {
        Instant::StaticEquilibrium => ("static_equilibrium", Some(0.0), None),
        Instant::Step { t, phase } => ("step", Some(t), Some(convert::phase_name(phase))),
        Instant::Summary => ("summary", None, None),
    };
    d.set_item("at", at)?;
    d.set_item("t", t)?;
    d.set_item("phase", phase)?;
    let takeoff = match &o.summary {
        Some(s) => Some(convert::to_py(
            py,
            &Json::Object(tipoff_study::outputs::extract(p, s)),
        )?),
        None => None,
    };
    d.set_item("takeoff", takeoff)?;
    Ok(d)
}

/// The Python exception of a launch error of parameters `p`.
pub fn to_py_err(py: Python<'_>, e: Error, p: &Params) -> PyErr {
    match e {
        Error::OutOfRegime(o) => {
            let err = OutOfRegime::new_err(o.to_string());
            let attrs = regime_attrs(py, &o, p);
            let set = attrs.and_then(|a| {
                let value = err.value(py);
                for (k, v) in a.iter() {
                    value.setattr(k.extract::<String>()?, v)?;
                }
                Ok(())
            });
            match set {
                Ok(()) => err,
                Err(e) => e,
            }
        }
        // Resting shoes on a design that does not rest on them: a rule of the model the design
        // breaks (a study records it as `invalid`).
        e @ Error::NotAtRest { .. } => PyValueError::new_err(e.to_string()),
        e => SolveError::new_err(e.to_string()),
    }
}
