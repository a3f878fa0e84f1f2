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
use crate::solve::scales::{Flow, ResonanceError, flow_near};
use std::path::Path;

/// The slow flow of `m`'s `variant` near the resonances `texts` declare.
pub(super) fn flows_of(
    model: &Path,
    m: &Model,
    variant: &str,
    texts: &[String],
) -> Result<(Derivation, Flow)> {
    super::require_scaling(
        m,
        "the slow flow is an expansion in 1/mu, and this model has no [scaling] (no large parameter)",
    )?;
    let texts: Vec<&str> = texts.iter().map(String::as_str).collect();
    flow_near(m, variant, &texts).map_err(|e| match e {
        ResonanceError::Perturbation(e) => solve_error(model, e),
        ResonanceError::Derive(e) => e.into(),
        e => option_error("--resonance", e.to_string()),
    })
}

/// Run `solve` with `--resonance`.
pub(super) fn run(a: super::args::SolveArgs, texts: Vec<String>) -> Result<()> {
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
    let (d, flow) = flows_of(&model, &m, &variant, &texts)?;
    let (time, mu) = (&d.scaled.time, &d.scaled.large_parameter);
    let s = match flow {
        Flow::Single(s) => s,
        Flow::Coupled(c) => {
            let doc = match format {
                SolveFormat::Text => report::coupled::text(&c, &m.name, &variant, time, mu),
                SolveFormat::Json => {
                    report::json_text(&report::coupled::json(&c, &m.name, &variant))
                }
                SolveFormat::Latex => report::coupled::latex(&c, &m.name, &variant, time, mu),
                SolveFormat::Rust => {
                    return Err(option_error(
                        "--format",
                        "rust: the coupled slow flow is exported as text, json or latex",
                    ));
                }
            };
            return emit(&doc, out.as_deref());
        }
    };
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
