//! Work on other threads while the interpreter is released, with Ctrl-C still heard.

use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// Run `work` on a thread of its own with the interpreter released, looking for pending
/// signals (Ctrl-C) every 20 ms. On the first, `on_signal` is called (to stop the work early)
/// and its error is raised once `work` has returned.
pub fn run<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send,
    on_signal: impl Fn(),
) -> PyResult<T> {
    std::thread::scope(|s| {
        let handle = s.spawn(work);
        let mut pending: Option<PyErr> = None;
        while !handle.is_finished() {
            py.detach(|| std::thread::sleep(Duration::from_millis(20)));
            if pending.is_none() {
                if let Err(e) = py.check_signals() {
                    on_signal();
                    pending = Some(e);
                }
            }
        }
        let out = handle
            .join()
            .map_err(|_| PyRuntimeError::new_err("the work thread panicked"))?;
        match pending {
            Some(e) => Err(e),
            None => Ok(out),
        }
    })
}
