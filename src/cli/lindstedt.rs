//! `pendula solve --lindstedt Q:A`: the free oscillation of an autonomous
//! model by Lindstedt–Poincaré, certified by the residual of the strained
//! equations.

use super::args::{Convention, SolveFormat};
use super::errors::solve_error;
use super::{check_order, emit, option_error, parameter_values, variant_of};
use crate::derive::derive;
use crate::error::Result;
use crate::report;
use crate::solve::lindstedt::{Amplitude, FreeOscillation, LindstedtOptions, lindstedt};

/// Run `solve` with `--lindstedt`.
pub(super) fn run(args: super::args::SolveArgs, (q, a): (String, String)) -> Result<()> {
    let super::args::SolveArgs {
        model,
        variant,
        order,
        format,
        set,
        convention,
        out,
        ..
    } = args;
    let order = check_order(order.unwrap_or(super::options::DEFAULT_ORDER))?;
    let m = super::load_model(&model)?;
    // the numeric route the model takes: a family by its amplitude where it
    // is conservative, a limit cycle from a start where it is not
    let numeric = match crate::analysis::family::conservative(&m) {
        true => {
            "`stability --amplitude NAME=A` and `continue --amplitude NAME=A` find its free oscillations without a series"
        }
        false => {
            "`stability --initial a,b,...` and `continue --initial a,b,...` find its limit cycles without a series"
        }
    };
    super::require_scaling(
        &m,
        &format!(
            "Lindstedt-Poincare solves a series in 1/mu, and this model has no [scaling] (no large parameter): add one that puts the nonlinearity at a higher order of 1/mu, by small amplitudes (coordinates = {{ x = \"q/mu\" }}) or a weak coefficient (substitute = {{ eps = \"1/mu\" }}, as derivations/van_der_pol_weak.toml does); {numeric}"
        ),
    )?;
    let variant = variant_of(&m, variant.as_deref())?;
    let d = derive(&m, &variant, order)?;
    if let Some(t) = d.truncate.filter(|t| order > *t) {
        return Err(option_error(
            "--order",
            format!(
                "{order} exceeds the truncation of variant '{variant}' (its equations stop at {}^-{t})",
                d.scaled.large_parameter
            ),
        ));
    }
    let scaled = &d.scaled.coordinates;
    if !scaled.contains(&q) {
        return Err(option_error(
            "--lindstedt",
            format!(
                "'{q}' is not a scaled coordinate of {} (scaled coordinates: {})",
                model.display(),
                scaled.join(", ")
            ),
        ));
    }
    let state = crate::symbolic::names::state_names(scaled);
    let used = state
        .iter()
        .chain(&d.scaled.parameters)
        .chain([&d.scaled.time, &m.time])
        .chain(&m.coordinates)
        .chain(&m.parameters)
        .any(|n| *n == a);
    if used {
        return Err(option_error(
            "--lindstedt",
            format!(
                "the amplitude name '{a}' is already a name of {} (choose another, e.g. {}_amp)",
                model.display(),
                a
            ),
        ));
    }
    let options = LindstedtOptions::new(
        &q,
        &a,
        match convention {
            Convention::FirstHarmonic => Amplitude::FirstHarmonic,
            Convention::Initial => Amplitude::Initial,
        },
    );
    let mut sol =
        lindstedt(&d.series, &d.quasilinear, &options).map_err(|e| solve_error(&model, e))?;
    // a limit cycle's amplitude correction of order j is fixed at order j + m
    if let Some(c) = &sol.limit_cycle
        && sol.notes.iter().any(|n| n.open)
        && d.truncate.is_none()
    {
        let more = (order + c.order).min(crate::derive::expansion::MAX_ORDER);
        let d2 = derive(&m, &variant, more)?;
        sol = lindstedt(&d2.series, &d2.quasilinear, &options)
            .map_err(|e| solve_error(&model, e))?
            .truncated(order);
    }
    certify(&sol, &d.series, &model)?;
    let values = match &set {
        Some(s) => {
            let v = parameter_values(s, &sol.parameters, &sol.large_parameter, true)?;
            for w in sol
                .check_parameters(&v)
                .map_err(|e| solve_error(&model, e))?
            {
                eprintln!("pendula: warning: {w}");
            }
            let omega = sol.frequency_at(&v).map_err(|e| solve_error(&model, e))?;
            if !omega.is_finite() || omega <= 0.0 {
                return Err(option_error(
                    "--set",
                    format!(
                        "the series gives the frequency {omega} at these values: not a frequency (the amplitude is too large for the series)"
                    ),
                ));
            }
            Some((v, omega))
        }
        None => None,
    };
    let doc = match format {
        SolveFormat::Rust => crate::export::free_oscillation_module(&sol, &m.name, &variant)?,
        SolveFormat::Text => {
            let mut t = report::lindstedt::text(&sol, &m.name, &variant);
            if let Some((v, omega)) = &values {
                t += &format!(
                    "\nAt {}: omega = {omega:.12}, period 2*pi/omega = {:.12}\n",
                    report::lindstedt::values_line(v),
                    std::f64::consts::TAU / omega
                );
            }
            t
        }
        SolveFormat::Latex => report::lindstedt::latex(&sol, &m.name, &variant),
        SolveFormat::Json => {
            let mut j = report::lindstedt::json(&sol, &m.name, &variant);
            j.values = values.map(|(at, omega)| report::lindstedt::FreeValuesJson {
                at: {
                    let mut at: Vec<report::chart::Fixed> = at
                        .into_iter()
                        .map(|(name, value)| report::chart::Fixed { name, value })
                        .collect();
                    at.sort_by(|a, b| a.name.cmp(&b.name));
                    at
                },
                frequency: omega,
                period: std::f64::consts::TAU / omega,
            });
            report::json_text(&j)
        }
    };
    emit(&doc, out.as_deref())
}

/// The strained equations' residual must vanish through the order solved.
fn certify(
    sol: &FreeOscillation,
    series: &crate::derive::expansion::SeriesSystem,
    model: &std::path::Path,
) -> Result<()> {
    let r = sol.residual(series).map_err(|e| solve_error(model, e))?;
    for (i, orders) in r.iter().enumerate() {
        if let Some((k, t)) = orders.iter().enumerate().find(|(_, t)| !t.is_zero()) {
            return Err(solve_error(
                model,
                crate::solve::PerturbationError::Uncertified {
                    coordinate: sol.coordinates[i].clone(),
                    order: k,
                    residual: t.to_atom(&sol.phase).to_string(),
                },
            ));
        }
    }
    Ok(())
}
