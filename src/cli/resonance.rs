//! `pendula solve --resonance "P = P0 + SIGMA*mu^-K"`: the slow flow near a
//! resonance by multiple scales (first order), its response relation and
//! backbone.

use super::args::SolveFormat;
use super::errors::solve_error;
use super::{emit, option_error, variant_of};
use crate::derive::{Derivation, derive};
use crate::error::Result;
use crate::model::Model;
use crate::report;
use crate::solve::scales::{Detuning, SlowFlow, slow_flow};
use std::path::Path;

/// The slow flow of `m`'s `variant` near the resonance `text` declares
/// (`--resonance`), with the derivation it comes from.
pub(super) fn flow_of(
    model: &Path,
    m: &Model,
    variant: &str,
    text: &str,
) -> Result<(Derivation, SlowFlow)> {
    super::require_scaling(
        m,
        "the slow flow is an expansion in 1/mu, and this model has no [scaling] (no large parameter)",
    )?;
    let d0 = derive(m, variant, 0)?;
    let det = Detuning::parse(text, &d0.scaled.parameters, &d0.scaled.large_parameter)
        .map_err(|e| option_error("--resonance", e.to_string()))?;
    if d0.truncate.is_some_and(|t| det.order > t) {
        return Err(option_error(
            "--resonance",
            format!(
                "the detuning's order {} is beyond the truncation of variant '{variant}' (its equations stop at {}^-{})",
                det.order,
                d0.scaled.large_parameter,
                d0.truncate.unwrap_or(0)
            ),
        ));
    }
    // two orders more than the detuning's, to name where the terms are when
    // they are not at its order
    let top = (det.order + 2)
        .min(crate::derive::expansion::MAX_ORDER)
        .min(d0.truncate.unwrap_or(i64::MAX));
    let d = derive(m, variant, top)?;
    let s = slow_flow(&d.series, &d.quasilinear, &det).map_err(|e| solve_error(model, e))?;
    Ok((d, s))
}

/// Run `solve` with `--resonance`.
pub(super) fn run(a: super::args::SolveArgs, text: String) -> Result<()> {
    let super::args::SolveArgs {
        model,
        variant,
        format,
        set,
        out,
        ..
    } = a;
    let m = super::load_model(&model)?;
    if set.is_some() {
        return Err(option_error(
            "--set",
            "--resonance gives the slow flow in closed form: its fixed points at numbers are `pendula response` (no --set)",
        ));
    }
    let variant = variant_of(&m, variant.as_deref())?;
    let (d, s) = flow_of(&model, &m, &variant, &text)?;
    let doc = match format {
        SolveFormat::Text => report::slow::text(
            &s,
            &m.name,
            &variant,
            &d.scaled.time,
            &d.scaled.large_parameter,
        ),
        SolveFormat::Json => report::json_text(&report::slow::json(&s, &m.name, &variant)),
        SolveFormat::Latex => report::slow::latex(
            &s,
            &m.name,
            &variant,
            &d.scaled.time,
            &d.scaled.large_parameter,
        ),
        SolveFormat::Rust => crate::export::slow_flow_module(&s, &m.name, &variant)?,
    };
    emit(&doc, out.as_deref())
}
