//! `pendula solve`: the periodic solution of the hierarchy (or the audit
//! of every variant's against the paper's printed one).

use super::args::{Assignments, SolveFormat};
use super::{check_order, emit, option_error, parameter_values, variant_of};
use super::{errors::solve_error, values::DEFAULT_ORDER};
use crate::derive::derive;
use crate::error::{Error, Result};
use crate::paper;
use crate::report;
use crate::solve::{SolveError, SolveRequest, periodic_solution};
use std::path::Path;

/// A failure of the library's periodic solution, for the command line.
fn solve_request_error(model: &Path, e: SolveError) -> Error {
    match e {
        SolveError::Truncated(e) => option_error(
            "--order",
            format!("{e}; solve to --order {} at most", e.truncation),
        ),
        e @ SolveError::NotParameter { .. } => option_error("--parametric", e.to_string()),
        SolveError::Derive(e) => e.into(),
        SolveError::Perturbation { error, rescaled } => {
            let mut err = solve_error(model, *error);
            if let (Some(r), Error::Solve { hint, .. }) = (rescaled, &mut err) {
                *hint += &format!("; rescaled: {r}");
            }
            err
        }
    }
}

/// `pendula solve`: the periodic solution of the hierarchy, or
/// (`--compare-paper`) the audit of every variant's solution.
#[allow(clippy::too_many_arguments)] // one argument per option of the command
pub(super) fn solve(
    model: &Path,
    variant: Option<&str>,
    order: Option<i64>,
    format: SolveFormat,
    compare_paper: bool,
    set: Option<&Assignments>,
    parametric: Option<(String, u32)>,
    out: Option<&Path>,
) -> Result<()> {
    order.map(check_order).transpose()?;
    let m = super::load_model(model)?;
    super::require_scaling(
        &m,
        "the periodic solution is a series in 1/mu, and this model has no [scaling] (no large parameter): see `derive`, `simulate` and `stability`",
    )?;
    let order = order.or(m.solve_order).unwrap_or(DEFAULT_ORDER);
    if compare_paper {
        let doc = paper::solutions::audit(&m, order)?.ok_or_else(|| {
            option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed solution of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            )
        })?;
        return emit(&doc, out);
    }
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order)?;
    let mut request = SolveRequest {
        parametric,
        values: None,
    };
    // a Hill operator at given values: harmonic balance on the equations
    // with the values substituted (exactly, as the decimals given)
    request.values = set.map(|s| s.exact_values(&d.scaled.large_parameter));
    request
        .check(&d)
        .map_err(|e| solve_request_error(model, e))?;
    if let Some(s) = set {
        parameter_values(s, &d.scaled.parameters, &d.scaled.large_parameter, false)?;
    }
    let sol = periodic_solution(&d, &request).map_err(|e| solve_request_error(model, e))?;
    let values = match set {
        Some(s) => {
            let v = parameter_values(s, &sol.parameters, &sol.large_parameter, false)?;
            for w in sol
                .check_parameters(&v)
                .map_err(|e| solve_error(model, e))?
            {
                eprintln!("pendula: warning: {w}");
            }
            let numbers = report::solution::numeric_coefficients(&sol, &v)
                .map_err(|e| solve_error(model, e))?;
            Some((v, numbers))
        }
        None => None,
    };
    let doc = match format {
        SolveFormat::Rust => crate::export::solution_module(&sol, &m.name, &variant)?,
        SolveFormat::Text => {
            let mut t = report::solution::text(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                t += &report::solution::values_text(&sol, v, numbers);
            }
            t
        }
        SolveFormat::Latex => report::solution::latex(&sol, &m.name, &variant),
        SolveFormat::Json => {
            let mut j = report::solution::json(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                j.values = Some(report::solution::values_json(&sol, v, numbers));
            }
            report::json_text(&j)
        }
    };
    emit(&doc, out)
}
