//! The command line's option parsers, in one place: clap's value parsers
//! (`--set`, the axes, the ranges, shards, `--parametric`, `--lindstedt`),
//! which reject a malformed value before any work, by the option's name; and
//! the checks several commands share once the model is known (the
//! integration's tolerance, a period, expressions of the parameters, the
//! values of the parameters not swept, a member's amplitude, the default
//! order).

use super::option_error;
use crate::analysis::orbit::Period;
use crate::error::Result;
use std::collections::HashMap;

/// `I/N` with 1 ≤ I ≤ N: shard I of N (the value parser of `--shard`).
pub fn parse_shard(s: &str) -> Result<crate::report::chart::Shard, String> {
    let bad = || format!("'{s}' is not I/N (shard I of N, e.g. 2/8)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index == 0 || index > count {
        return Err(format!("'{s}': shards are numbered 1 to N"));
    }
    Ok(crate::report::chart::Shard { index, count })
}

/// Parse `NAME=FROM:TO:N` (the value parser of `--x` and `--y`).
pub fn parse_axis(s: &str) -> Result<crate::analysis::Axis, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not NAME=FROM:TO:N"))?;
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not NAME=FROM:TO:N"));
    }
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(parts[0])?, num(parts[1])?);
    let n: usize = parts[2].trim().parse().map_err(|_| {
        format!(
            "the count '{}' in '{s}' is not a whole number",
            parts[2].trim()
        )
    })?;
    if n < 2 {
        return Err(format!("'{s}': a sweep needs N >= 2 values"));
    }
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok(crate::analysis::Axis {
        name: name.trim().to_string(),
        from,
        to,
        n,
    })
}

/// `NAME=FROM:TO` with FROM ≠ TO, finite (the value parser of `--vary`).
pub fn parse_range(s: &str) -> Result<(String, f64, f64), String> {
    let bad = || format!("'{s}' is not NAME=FROM:TO");
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    let (a, b) = range.split_once(':').ok_or_else(bad)?;
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(a)?, num(b)?);
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok((name.trim().to_string(), from, to))
}

/// `NAME=VALUE,NAME=VALUE`: finite values, each name once, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignments {
    /// The values, in the order given.
    pub values: Vec<(String, f64)>,
    /// The text as given (documents quote it).
    pub text: String,
}

impl Assignments {
    /// The values, all but `skip`, as exact rationals: each f64 as its
    /// shortest decimal (`0.1` and `1e-1` both give 1/10).
    pub fn exact_values(&self, skip: &str) -> Vec<(String, symbolica::atom::Atom)> {
        self.values
            .iter()
            .filter(|(k, _)| k != skip)
            .map(|(k, v)| (k.clone(), crate::solve::hill::decimal(*v)))
            .collect()
    }
}

/// `NAME:ORDER` of `--parametric` (the value parser of clap).
pub fn parse_parametric(s: &str) -> Result<(String, u32), crate::model::ParametricError> {
    crate::solve::SolveOptions::parse_parametric(s)
}

/// `Q:A` of `--lindstedt`: two names (the value parser of clap).
pub fn parse_lindstedt(s: &str) -> Result<(String, String), String> {
    let name = |n: &str| {
        let mut c = n.chars();
        c.next().is_some_and(|f| f.is_ascii_alphabetic())
            && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
    };
    match s.split_once(':') {
        Some((q, a)) if name(q) && name(a) => Ok((q.to_string(), a.to_string())),
        _ => Err(format!(
            "'{s}' is not COORDINATE:AMPLITUDE (two names, e.g. q:A)"
        )),
    }
}

/// Parse the value of `--set` (the value parser of clap).
pub fn parse_set(s: &str) -> Result<Assignments, String> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for p in s.split(',') {
        if p.trim().is_empty() {
            return Err(format!("empty entry in '{s}'"));
        }
        let (k, v) = p
            .split_once('=')
            .ok_or_else(|| format!("'{p}' is not NAME=VALUE"))?;
        let k = k.trim();
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("'{}' in '{p}' is not a number", v.trim()))?;
        if !x.is_finite() {
            return Err(format!("'{p}' is not finite"));
        }
        if out.iter().any(|(n, _)| n == k) {
            return Err(format!("'{k}' is given twice"));
        }
        out.push((k.to_string(), x));
    }
    Ok(Assignments {
        values: out,
        text: s.to_string(),
    })
}

impl std::fmt::Display for Assignments {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// `--rtol` checked to lie in [1e-14, 1e-3]; default
/// [`crate::analysis::RTOL`].
pub(super) fn rtol(rtol: Option<f64>) -> Result<f64> {
    crate::analysis::checked_rtol(rtol).map_err(|why| option_error("--rtol", why))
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
    crate::model::values::expression(text, params).map_err(|e| option_error(option, e.to_string()))
}

/// `--vary`'s `name` checked to be one of the equations' `params` of the
/// model at `model`.
pub(super) fn varied_parameter(
    model: &std::path::Path,
    name: &str,
    params: &[String],
) -> Result<()> {
    match params.iter().any(|p| p == name) {
        true => Ok(()),
        false => Err(super::option_error(
            "--vary",
            format!(
                "'{name}' is not a parameter of {} (parameters: {})",
                model.display(),
                params.join(", ")
            ),
        )),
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
    let given = set.map_or(&[][..], |s| &s.values[..]);
    crate::model::values::fixed(given, (varied, phrase), params)
        .map_err(|e| option_error("--set", e.to_string()))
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
