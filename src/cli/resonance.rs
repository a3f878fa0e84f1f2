//! `pendula solve --resonance "P = P0 + SIGMA*mu^-K"`: the slow flow near a
//! resonance by multiple scales (first order), its response relation and
//! backbone.

use super::args::SolveFormat;
use super::errors::solve_error;
use super::{emit, option_error, variant_of};
use crate::derive::Derivation;
use crate::error::Result;
use crate::model::Model;
use crate::report;
use crate::solve::scales::{ResonanceError, SlowFlow, slow_flow_near};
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
    slow_flow_near(m, variant, text).map_err(|e| match e {
        ResonanceError::Perturbation(e) => solve_error(model, e),
        ResonanceError::Derive(e) => e.into(),
        e => option_error("--resonance", e.to_string()),
    })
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
