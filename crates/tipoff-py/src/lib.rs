//! `tipoff._native`: the extension module under the Python package `tipoff` (`python/`,
//! built by maturin). The Python layer (`python/tipoff/__init__.py`) gives the public names
//! and their documentation; this module does the work through the study engine's library, so
//! a script, a study file and the `sweep` binary check, launch and tabulate alike.

mod convert;
mod detached;
mod errors;
mod launches;
mod params;
mod study;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add("OutOfRegime", py.get_type::<errors::OutOfRegime>())?;
    m.add_class::<params::Resolved>()?;
    m.add_function(wrap_pyfunction!(params::resolve, m)?)?;
    m.add_function(wrap_pyfunction!(params::case, m)?)?;
    m.add_function(wrap_pyfunction!(launches::takeoff, m)?)?;
    m.add_function(wrap_pyfunction!(launches::takeoff_many, m)?)?;
    m.add_function(wrap_pyfunction!(launches::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(study::run_study, m)?)?;
    let names: Vec<&str> = tipoff_study::outputs::CATALOG
        .iter()
        .map(|o| o.name)
        .collect();
    m.add("OUTPUTS", names)?;
    let catalog: Vec<(&str, &str, &str, bool)> = tipoff_study::outputs::CATALOG
        .iter()
        .map(|o| (o.name, o.unit, o.description, o.flag))
        .collect();
    m.add("CATALOG", catalog)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
