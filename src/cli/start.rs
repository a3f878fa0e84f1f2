//! `--initial` in every command: `series` (the closed-form series at τ = 0,
//! through the library's orbit problem), `zero`, or a state whose entries
//! are numbers or expressions of the parameters.

use super::option_error;
use crate::analysis::{OrbitProblem, Start};
use crate::derive::Derivation;
use crate::error::Result;
use std::collections::HashMap;
use std::path::Path;

/// `--initial`: `series`, `zero`, or a state `a,b,…` whose entries are
/// numbers or expressions of the parameters (`pi` allowed).
pub(super) fn parse(text: Option<&str>, state: &[String], params: &[String]) -> Result<Start> {
    let bad = |m: String| option_error("--initial", m);
    let t = match text.map(str::trim) {
        None | Some("series") => return Ok(Start::Series),
        Some("zero") => return Ok(Start::Zero),
        Some(t) => t,
    };
    let entries = split_top_level(t);
    if entries.len() != state.len() {
        return Err(bad(format!(
            "{} values given, the state has {} ({})",
            entries.len(),
            state.len(),
            state.join(", ")
        )));
    }
    let mut numbers = Vec::new();
    let mut exprs = Vec::new();
    for e in entries.iter().map(|e| e.trim()) {
        if let Ok(v) = e.parse::<f64>() {
            if !v.is_finite() {
                return Err(bad(format!("'{e}' is not finite")));
            }
            numbers.push(v);
            // the number as an expression too, in case others are not numbers
            let exact = crate::expr::parse(&v.to_string()).expect("a decimal parses");
            exprs.push(exact);
            continue;
        }
        let parsed = crate::expr::parse(e).map_err(|err| {
            bad(format!(
                "'{e}' is neither a number nor an expression: {}",
                err.message
            ))
        })?;
        if let Some((s, _)) = parsed
            .symbols()
            .into_iter()
            .find(|(s, _)| s != "pi" && !params.contains(s))
        {
            return Err(bad(format!(
                "'{s}' in '{e}' is not a parameter ({})",
                params.join(", ")
            )));
        }
        exprs.push(parsed);
    }
    if numbers.len() == entries.len() {
        return Ok(Start::State(numbers));
    }
    Ok(Start::Expressions(exprs))
}

/// `text` split at the commas outside parentheses.
fn split_top_level(text: &str) -> Vec<&str> {
    let (mut depth, mut from, mut out) = (0i32, 0, Vec::new());
    for (i, c) in text.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&text[from..i]);
                from = i + 1;
            }
            _ => {}
        }
    }
    out.push(&text[from..]);
    out
}

/// The orbit problem of `d` (Symbolica, this thread), errors located at `model`.
pub(super) fn problem(model: &Path, d: &Derivation) -> Result<OrbitProblem> {
    OrbitProblem::new(d).map_err(|e| super::errors::analysis_error(model, e))
}

/// A warning on stderr for each resonance of the series near `params`; an
/// error at one.
pub(super) fn warn_resonances(
    model: &Path,
    problem: &OrbitProblem,
    params: &HashMap<String, f64>,
) -> Result<()> {
    let warnings = problem
        .check_resonances(params)
        .map_err(|e| super::errors::solve_error(model, e))?;
    for w in warnings {
        eprintln!("pendula: warning: {w}");
    }
    Ok(())
}
