//! One Python exception class per kind of the library's [`pendula::Error`],
//! each carrying the one-line message the command line prints (file,
//! line:column, field). A bad keyword value is a `ValueError` naming the
//! keyword ([`option`]).

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::{PyErr, create_exception};

create_exception!(_native, PendulaError, PyException, "Any error of pendula.");
create_exception!(
    _native,
    ModelError,
    PendulaError,
    "A model file or variant is wrong: the message names the file, the field and line:column."
);
create_exception!(_native, DeriveError, PendulaError, "A derivation failed.");
create_exception!(
    _native,
    SolveError,
    PendulaError,
    "The perturbation hierarchy has no periodic solution here; a resonant denominator is named."
);
create_exception!(
    _native,
    AnalysisError,
    PendulaError,
    "A periodic orbit, a chart, a branch or a response could not be computed."
);
create_exception!(
    _native,
    NumericError,
    PendulaError,
    "An integration, a shooting or a Floquet analysis failed."
);
create_exception!(
    _native,
    EvaluateError,
    PendulaError,
    "An evaluator could not be built (a symbol without a value, a division by zero)."
);
create_exception!(
    _native,
    CheckError,
    PendulaError,
    "A derived equation fails a check of the model file."
);

/// The exception classes, added to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PendulaError", py.get_type::<PendulaError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("DeriveError", py.get_type::<DeriveError>())?;
    m.add("SolveError", py.get_type::<SolveError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add("NumericError", py.get_type::<NumericError>())?;
    m.add("EvaluateError", py.get_type::<EvaluateError>())?;
    m.add("CheckError", py.get_type::<CheckError>())?;
    Ok(())
}

/// The library's error as its Python exception, with the same message.
pub(crate) fn raise(e: pendula::Error) -> PyErr {
    use pendula::Error as E;
    let message = e.to_string();
    match e {
        E::Model(_) => ModelError::new_err(message),
        E::Derive(_) => DeriveError::new_err(message),
        E::Solve { .. } => SolveError::new_err(message),
        E::Evaluate(_) => EvaluateError::new_err(message),
        E::Numeric { .. } => NumericError::new_err(message),
        E::Analysis {
            source: pendula::analysis::AnalysisError::Numeric(_),
            ..
        } => NumericError::new_err(message),
        E::Analysis { .. } => AnalysisError::new_err(message),
        E::Check { .. } => CheckError::new_err(message),
        E::Option { .. } => PyValueError::new_err(message),
        _ => PendulaError::new_err(message),
    }
}

/// A bad value of the keyword `name`: a `ValueError` whose message starts
/// with it (`set: 'g' is not a parameter ...`).
pub(crate) fn option(name: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {message}"))
}

/// A failure of the perturbation solver at `file`.
pub(crate) fn solve(file: &str, source: pendula::solve::PerturbationError) -> PyErr {
    raise(pendula::Error::Solve {
        file: file.to_string(),
        source: Box::new(source),
        hint: String::new(),
    })
}

/// A failure of an analysis at `file`.
pub(crate) fn analysis(file: &str, source: pendula::analysis::AnalysisError) -> PyErr {
    raise(pendula::Error::Analysis {
        file: file.to_string(),
        source,
    })
}

/// Any library error that converts into [`pendula::Error`].
pub(crate) fn lib<E: Into<pendula::Error>>(e: E) -> PyErr {
    raise(e.into())
}
