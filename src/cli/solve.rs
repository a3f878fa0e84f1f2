//! `pendula solve`: the periodic solution of the hierarchy (or the audit
//! of every variant's against the paper's printed one).

use super::args::{Assignments, SolveFormat};
use super::{check_order, emit, option_error, parameter_values, variant_of};
use super::{errors::solve_error, options::DEFAULT_ORDER};
use crate::derive::derive;
use crate::error::{Error, Result};
use crate::paper;
use crate::report::{self};
use std::path::Path;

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
    // the option overrides the model file's [solve] parametric; with --set
    // and no option a Hill operator is solved at the values by harmonic
    // balance (exact in the parameter the key would cut)
    let parametric = match (parametric, set) {
        (Some(p), _) => Some(p),
        (None, Some(_)) => None,
        (None, None) => crate::solve::SolveOptions::of_model(&m).parametric,
    };
    if let Some(t) = d.truncate.filter(|t| order > *t) {
        return Err(option_error(
            "--order",
            format!(
                "{order} exceeds the truncation of variant '{variant}' (its equations stop at {}^-{t}); solve to --order {t} at most",
                d.scaled.large_parameter
            ),
        ));
    }
    if let Some((p, _)) = &parametric
        && !d.scaled.parameters.contains(p)
    {
        return Err(option_error(
            "--parametric",
            format!(
                "'{p}' is not a parameter of the scaled equations ({})",
                d.scaled.parameters.join(", ")
            ),
        ));
    }
    let options = crate::solve::SolveOptions {
        parametric,
        harmonic_balance: None,
    };
    let next = || derive(&m, &variant, order + 1);
    // a Hill operator at given values: harmonic balance on the equations
    // with the values substituted (exactly, as the decimals given)
    let values = match set {
        Some(s) => {
            parameter_values(s, &d.scaled.parameters, &d.scaled.large_parameter, false)?;
            Some(s.exact_values(&d.scaled.large_parameter))
        }
        None => None,
    };
    let sol = crate::solve::solve_at(&d, &options, values.as_deref(), next)?;
    let sol = sol.map_err(|e| {
        // a series that starts below O(1): what the coordinate's forced size gives
        let resized = crate::solve::resize::larger_scaling(&m, &variant, &e, order, &options);
        let mut err = solve_error(model, e);
        if let (Some(r), Error::Solve { hint, .. }) = (resized, &mut err) {
            *hint += &format!("; rescaled: {}", r.outcome);
        }
        err
    })?;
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
