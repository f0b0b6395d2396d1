//! Resolved parameters: keyword tables checked into `tipoff::Params` exactly as a parameter
//! file is (`tipoff_study::launch::resolve`), and read back as dictionaries.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tipoff::Params;

use crate::convert;

/// One validated parameter set (the Python class `tipoff.Params` wraps it).
#[pyclass(frozen, module = "tipoff._native", name = "Resolved")]
#[derive(Clone)]
pub struct Resolved {
    /// The parameters.
    pub params: Params,
}

#[pymethods]
impl Resolved {
    /// Every parameter, the optional ones at their defaults included (nested `solver`,
    /// `regime`; `None` for an unset optional value).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_py(py, &tipoff_study::launch::params_json(&self.params))
    }

    /// The derived quantities a study records: resolved `d_r`, `j`, `zeta_f`, the masses and
    /// the ratios.
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = tipoff_study::record::derived(&self.params);
        convert::to_py(py, &serde_json::Value::Object(m))
    }

    /// Whether two parameter sets are equal, field by field.
    fn same(&self, other: PyRef<'_, Resolved>) -> bool {
        self.params == other.params
    }
}

/// The ValueError of a rejected key: the parameter-file message without the file name.
pub fn value_error((key, reason): (String, String)) -> PyErr {
    PyValueError::new_err(format!("`{key}`: {reason}"))
}

/// Apply the keyword table `changes` to `base` (Table 1 when `None`) with the checks and
/// messages of a parameter file; motor files are looked up relative to `cwd`.
#[pyfunction]
#[pyo3(signature = (changes, base, cwd))]
pub fn resolve(
    changes: &Bound<'_, PyDict>,
    base: Option<PyRef<'_, Resolved>>,
    cwd: PathBuf,
) -> PyResult<Resolved> {
    let table = convert::table(changes, "")?;
    let base = base.map_or_else(Params::default, |b| b.params.clone());
    let (params, _motor) =
        tipoff_study::launch::resolve(base, &table, &cwd).map_err(value_error)?;
    Ok(Resolved { params })
}

/// The paper's validation cases 1 (R.R.), 2 (R.E.) and 3 (E.E., Table 1).
#[pyfunction]
pub fn case(n: u8) -> PyResult<Resolved> {
    let params = match n {
        1 => Params::case1(),
        2 => Params::case2(),
        3 => Params::case3(),
        _ => {
            return Err(PyValueError::new_err(format!(
                "case {n}: the paper's validation cases are 1, 2 and 3"
            )))
        }
    };
    Ok(Resolved { params })
}
