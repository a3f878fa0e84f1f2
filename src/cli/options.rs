//! The options several commands share, parsed and checked by name: the
//! integration's tolerance, a period, expressions of the parameters, the
//! values of the parameters not swept, a member's amplitude.

use super::args::Assignments;
use super::option_error;
use crate::analysis::orbit::Period;
use crate::error::Result;
use std::collections::HashMap;

/// `--rtol` checked to lie in [1e-14, 1e-3]; default
/// [`crate::analysis::RTOL`].
pub(super) fn rtol(rtol: Option<f64>) -> Result<f64> {
    match rtol {
        None => Ok(crate::analysis::RTOL),
        Some(r) if r.is_finite() && (1e-14..=1e-3).contains(&r) => Ok(r),
        Some(r) => Err(option_error(
            "--rtol",
            format!("must lie in [1e-14, 1e-3], got {r}"),
        )),
    }
}

/// `--period` as an expression of the parameters.
pub(super) fn period(text: Option<&str>, params: &[String]) -> Result<Period> {
    match text {
        None => Ok(Period::Forcing),
        Some(t) => Ok(Period::Given(of_parameters("--period", t, params)?)),
    }
}

/// The value of `option`, an expression of the parameters `params` (`pi`
/// allowed).
pub(super) fn of_parameters(
    option: &'static str,
    text: &str,
    params: &[String],
) -> Result<crate::expr::Expr> {
    let e = crate::expr::parse(text)
        .map_err(|e| option_error(option, format!("'{text}': {}", e.message)))?;
    match e
        .symbols()
        .into_iter()
        .find(|(s, _)| s != "pi" && !params.contains(s))
    {
        Some((s, _)) => Err(option_error(
            option,
            format!("'{s}' is not a parameter ({})", params.join(", ")),
        )),
        None => Ok(e),
    }
}

/// `--set` checked against the equations' parameters: none of the
/// `varied` ones (each refused as "'k' {phrase}: it cannot be set too"),
/// every other one exactly once.
pub(super) fn fixed_values(
    set: Option<&Assignments>,
    (varied, phrase): (&[&str], &str),
    params: &[String],
) -> Result<HashMap<String, f64>> {
    let mut fixed = HashMap::new();
    for (k, v) in set.map_or(&[][..], |s| &s.values[..]) {
        if varied.contains(&k.as_str()) {
            return Err(option_error(
                "--set",
                format!("'{k}' {phrase}: it cannot be set too"),
            ));
        }
        if !params.contains(k) {
            return Err(option_error(
                "--set",
                format!(
                    "'{k}' is not a parameter of the equations ({})",
                    params.join(", ")
                ),
            ));
        }
        fixed.insert(k.clone(), *v);
    }
    let unset = params
        .iter()
        .find(|p| !fixed.contains_key(*p) && !varied.contains(&p.as_str()));
    if let Some(p) = unset {
        return Err(option_error(
            "--set",
            format!("no value for the parameter '{p}' ({})", params.join(", ")),
        ));
    }
    Ok(fixed)
}

/// `NAME=A` with NAME a scaled coordinate: its index and A.
pub(super) fn parse_amplitude(text: &str, coordinates: &[String]) -> Result<(usize, f64)> {
    let bad = |m: String| option_error("--amplitude", m);
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| bad(format!("'{text}' is not NAME=A")))?;
    let k = coordinates
        .iter()
        .position(|c| c == name.trim())
        .ok_or_else(|| {
            bad(format!(
                "'{}' is not a coordinate of the scaled equations ({})",
                name.trim(),
                coordinates.join(", ")
            ))
        })?;
    match value.trim().parse::<f64>() {
        Ok(a) if a.is_finite() && a != 0.0 => Ok((k, a)),
        _ => Err(bad(format!(
            "'{}' is not a finite nonzero number",
            value.trim()
        ))),
    }
}

/// `--period`: a number or an expression of the parameters (`pi` allowed),
/// evaluated at the values given; it must be positive.
pub(super) fn period_value(
    text: &str,
    names: &[String],
    params: &HashMap<String, f64>,
) -> Result<f64> {
    let e = of_parameters("--period", text, names)?;
    match e.eval(&crate::analysis::orbit::with_pi(params)) {
        Ok(p) => super::positive("--period", p),
        Err(err) => Err(option_error("--period", format!("'{text}': {err}"))),
    }
}

/// The series order of `derive` and `solve` without `--order` (for `solve`,
/// when the model names no `[solve] order` either).
pub(super) const DEFAULT_ORDER: i64 = 3;
