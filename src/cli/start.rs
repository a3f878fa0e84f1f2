//! Where shooting starts: the closed-form series at τ = 0 (by harmonic
//! balance where the hierarchy meets a Hill operator).

use super::commands::{HARMONICS, solve_error};
use crate::derive::Derivation;
use crate::error::{Error, Result};
use crate::numeric::NumericError;
use std::collections::HashMap;
use std::path::Path;

/// The closed-form series at τ = 0 as an initial state (a warning near a
/// resonance, an error at one), or `None` where the hierarchy does not solve.
pub(super) fn series_initial_state(
    model: &Path,
    d: &Derivation,
    params: &HashMap<String, f64>,
) -> Result<Option<Vec<f64>>> {
    if d.model.scaling.physical {
        // no large parameter: no series to start from
        return Ok(None);
    }
    let sol = match crate::solve::solve(&d.series, &d.quasilinear) {
        Ok(sol) => sol,
        // a Hill operator: harmonic balance at these values
        Err(crate::solve::PerturbationError::TimeDependentOperator { .. }) => {
            let values: Vec<(String, symbolica::atom::Atom)> = params
                .iter()
                .filter(|(k, _)| **k != d.scaled.large_parameter)
                .map(|(k, v)| (k.clone(), crate::solve::hill::decimal(*v)))
                .collect();
            let dv = d.clone().at_values(&values);
            let options = crate::solve::SolveOptions {
                harmonic_balance: Some(HARMONICS),
                ..Default::default()
            };
            match crate::solve::solve_with(&dv.series, &dv.quasilinear, &options) {
                Ok(sol) => sol,
                Err(_) => return Ok(None),
            }
        }
        Err(_) => return Ok(None),
    };
    for w in sol
        .check_parameters(params)
        .map_err(|e| solve_error(model, e))?
    {
        eprintln!("pendula: warning: {w}");
    }
    let y = sol
        .state_at(0.0, params)
        .map_err(|e| solve_error(model, e))?;
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(Error::Numeric {
            context: format!("{}: the series at {} = 0", model.display(), sol.time),
            source: NumericError::NotFinite(format!("state component {i} is {}", y[i])),
        });
    }
    Ok(Some(y))
}
