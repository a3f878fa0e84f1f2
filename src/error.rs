//! The crate's one error type, [`Error`]: each stage's own error, wrapped
//! without rewording, plus the command line's own (a bad option). Its
//! `Display` is the one line the binary prints on stderr before exit code 2.

use crate::derive::DeriveError;
use crate::export::ExportError;
use crate::io::IoError;
use crate::model::ModelError;
use crate::numeric::NumericError;
#[cfg(feature = "paper")]
use crate::paper::PaperError;
use crate::solve::PerturbationError;

/// Every way pendula can fail.
///
/// ```
/// // each stage's error converts into it, worded as the stage words it
/// fn load(file: &str) -> pendula::Result<pendula::Model> {
///     Ok(pendula::Model::load(file.as_ref())?)
/// }
/// let e = load("tests/bad_input/02_expression_syntax.toml").unwrap_err();
/// assert!(matches!(e, pendula::Error::Model(_)));
/// assert!(e.to_string().starts_with("tests/bad_input/02_expression_syntax.toml:"));
/// ```
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A model file or variant is wrong (names file, field and line:column).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A derivation failed.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// The perturbation hierarchy of a model file has no periodic solution
    /// (or the parameter values are resonant).
    #[error("{file}: {source}{hint}")]
    Solve {
        /// The model file.
        file: String,
        /// What went wrong, as the failing stage says it.
        source: Box<PerturbationError>,
        /// What the caller can do about it in its own words (the command
        /// line names its options here), e.g. ` (give it with --set nu=...)`;
        /// empty when there is nothing to add.
        hint: String,
    },
    /// An evaluator could not be built (a symbol without a value, a division
    /// by zero at fixed parameters).
    #[error(transparent)]
    Evaluate(#[from] crate::compile::evaluate::EvaluateError),
    /// Code or a document could not be exported.
    #[error(transparent)]
    Export(#[from] ExportError),
    /// The paper's audit, tables, figures or report failed.
    #[cfg(feature = "paper")]
    #[error(transparent)]
    Paper(#[from] PaperError),
    /// Numeric work failed: an integration, a shooting or a Floquet analysis.
    #[error("{context}: {source}")]
    Numeric {
        /// What was being computed: the model file and the parameters.
        context: String,
        /// What went wrong, as the failing stage says it.
        source: NumericError,
    },
    /// An orbit or a chart could not be computed.
    #[error("{file}: {source}")]
    Analysis {
        /// The model file.
        file: String,
        /// What went wrong, as the analysis says it.
        source: crate::analysis::AnalysisError,
    },
    /// The equilibria or modes could not be found.
    #[error("{file}: {source}")]
    Linear {
        /// The model file.
        file: String,
        /// What went wrong, as the stage says it.
        source: crate::linear::LinearError,
    },
    /// A derived equation fails a check against exact derivatives.
    #[error(
        "{context}: the derived residual is {derived:e}, exact derivatives give {expected:e} at {point}"
    )]
    Check {
        /// The model file and the check.
        context: String,
        /// The derived value at the worst point.
        derived: f64,
        /// The exact value there.
        expected: f64,
        /// The point, `name=value, …`.
        point: String,
    },
    /// A command-line option has a wrong value: `--set: 'g' is not a parameter …`.
    #[error("{option}: {message}")]
    Option {
        /// The option, e.g. `--set`.
        option: &'static str,
        /// What is wrong with its value.
        message: String,
    },
    /// A computation that stopped before its end, its partial result
    /// written: exit code 4.
    #[error("{0}")]
    Unfinished(String),
    /// A file could not be written or found.
    #[error(transparent)]
    Io(#[from] IoError),
}

/// `Result` with the crate's [`Error`].
///
/// ```
/// fn order_of(file: &str) -> pendula::Result<usize> {
///     let m = pendula::Model::load(file.as_ref())?;
///     Ok(m.coordinates.len())
/// }
/// assert_eq!(order_of("derivations/double_pendulum.toml").unwrap(), 2);
/// assert!(order_of("derivations/no_such_model.toml").is_err());
/// ```
pub type Result<T, E = Error> = std::result::Result<T, E>;
