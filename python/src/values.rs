//! Keyword values from Python: parameter values (`set={"a": 1.0}`), checked
//! against a model's parameters as the command line's `--set` is.

use crate::errors::option;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

/// `set=` as (name, value) pairs in the order given; every value a finite
/// number.
pub(crate) fn pairs(set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let Some(set) = set else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (k, v) in set.iter() {
        let k: String = k.extract().map_err(|_| {
            option(
                "set",
                format!("the key {k} is not a parameter name (a string)"),
            )
        })?;
        let v: f64 = v
            .extract()
            .map_err(|_| option("set", format!("'{k}' = {v} is not a number")))?;
        if !v.is_finite() {
            return Err(option("set", format!("'{k}={v}' is not finite")));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// The text of `set=` as the command line's `--set` writes it: `a=1,b=2`.
pub(crate) fn text(pairs: &[(String, f64)]) -> String {
    pairs
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// The values of `pairs` for `parameters`: each a parameter, each parameter
/// given (the large one only when `large_required`), μ nonzero.
pub(crate) fn of_parameters(
    pairs: &[(String, f64)],
    parameters: &[String],
    large: &str,
    large_required: bool,
) -> PyResult<HashMap<String, f64>> {
    pendula::model::values::assigned(pairs, parameters, large, large_required)
        .map_err(|e| option("set", e))
}

/// The values of `pairs` for the parameters not swept or varied (`taken`,
/// which `phrase` says): each a parameter, none of `taken`, every other
/// parameter given.
pub(crate) fn fixed(
    pairs: &[(String, f64)],
    taken: (&[&str], &str),
    parameters: &[String],
) -> PyResult<HashMap<String, f64>> {
    pendula::model::values::fixed(pairs, taken, parameters).map_err(|e| option("set", e))
}

/// A period, a start or a bound given as an expression of the parameters
/// (`pi` allowed), for the keyword `name`.
pub(crate) fn expression(
    name: &str,
    text: &str,
    parameters: &[String],
) -> PyResult<pendula::expr::Expr> {
    pendula::model::values::expression(text, parameters).map_err(|e| option(name, e))
}
