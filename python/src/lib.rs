//! `pendula._native`: the library's questions as Python calls.
//!
//! The private native module of the `pendula` Python package (the package
//! in `python/pendula/` wraps it in Python classes). Each function takes
//! what a library request takes, named as the command line's options, and
//! returns the library's documents (JSON text, the command line's own) and
//! NumPy arrays. Symbolica work runs on the calling thread, one call at a
//! time ([`symbolic`]); numeric work (charts, branches) runs on the library's
//! thread pool with the GIL released and answers Ctrl-C ([`watch`]).

use pyo3::prelude::*;

mod branches;
mod curves;
mod errors;
mod model;
mod orbits;
mod values;
mod watch;

/// Run `f` holding the process's one right to call Symbolica: one Python
/// thread at a time (a second thread's Symbolica call would abort the
/// process). The library takes the cross-process lock itself before its
/// first Symbolica call; a second process waits for the first to exit.
pub(crate) fn symbolic<T>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> T
where
    T: Send,
{
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    py.allow_threads(|| {
        let _one = ONE.lock().unwrap_or_else(|e| e.into_inner());
        f()
    })
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<model::Model>()?;
    m.add_class::<model::Derivation>()?;
    m.add_class::<model::Solution>()?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(orbits::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(orbits::stability, m)?)?;
    m.add_function(wrap_pyfunction!(orbits::chart, m)?)?;
    m.add_function(wrap_pyfunction!(branches::continuation, m)?)?;
    m.add_function(wrap_pyfunction!(branches::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(curves::curve, m)?)?;
    m.add_function(wrap_pyfunction!(branches::response, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
