//! The library's errors worded for the command line where several commands
//! share them: the solver's (with the option that mends them), an analysis
//! located at its model file, an energy's failure to pick a member.

use super::option_error;
use crate::analysis::PickError;
use crate::error::Error;
use std::path::Path;

pub(super) fn solve_error(model: &Path, source: crate::solve::PerturbationError) -> Error {
    use crate::solve::PerturbationError as P;
    let hint = match &source {
        P::TimeDependentOperator { term, .. } if term.contains("a Hill operator: solve") => {
            ": give --parametric NAME:ORDER or the model's [solve] parametric key, or --set for harmonic balance".to_string()
        }
        P::MissingParameter(p) => format!(" (give it with --set {p}=...)"),
        _ => String::new(),
    };
    Error::Solve {
        file: model.display().to_string(),
        source: Box::new(source),
        hint,
    }
}

pub(super) fn analysis_error(model: &Path, e: crate::analysis::AnalysisError) -> Error {
    Error::Analysis {
        file: model.display().to_string(),
        source: e,
    }
}

/// An energy's failure to pick a member, for `--energy`.
pub(super) fn energy_error(p: PickError) -> Error {
    match p {
        PickError::BelowRest {
            value,
            minimum: false,
        } => option_error(
            "--energy",
            format!(
                "{value} is not above the energy at rest, 0, where the search for a turning point starts: give --initial near the orbit"
            ),
        ),
        PickError::NotFinite(e) => {
            option_error("--energy", format!("must be a finite number, got {e}"))
        }
        p => option_error("--energy", p.to_string()),
    }
}
