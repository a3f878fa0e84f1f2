//! `pendula response`: the closed-form response near a resonance at
//! numbers — the slow flow of `solve --resonance`, its fixed points traced
//! along the amplitude over a range of the detuning, each with its
//! stability; one document (JSON or CSV) and a figure.

use super::args::ChartFormat;
use super::option_error;
use crate::analysis::response::{amplitude_reach, folds, response_curve};
use crate::error::Result;
use crate::model::Model;
use crate::report::response::{ResponseJson, ResponsePointJson, csv, figure};
use crate::symbolic::Style;
use std::collections::HashMap;

/// Run `pendula response`.
pub(super) fn run(a: super::args::ResponseArgs) -> Result<()> {
    let super::args::ResponseArgs {
        model,
        resonance,
        vary,
        set,
        variant,
        amplitude_max,
        points,
        output,
    } = a;
    let (name, from, to) = vary.clone();
    if !(from.is_finite() && to.is_finite() && from < to) {
        return Err(option_error(
            "--vary",
            format!("the range {from}:{to} must be finite and increasing"),
        ));
    }
    amplitude_max
        .map(|a| super::positive("--amplitude-max", a))
        .transpose()?;
    if !(10..=1_000_000).contains(&points) {
        return Err(option_error(
            "--points",
            format!("must lie in 10..=1000000, got {points}"),
        ));
    }
    if let Some(p) = &output.plot {
        super::continuation::figure_kind(p)?;
    }
    let m = super::load_model(&model)?;
    let variant = super::variant_of(&m, variant.as_deref())?;
    let (d, flow) = super::resonance::flow_of(&model, &m, &variant, &resonance)?;
    let sigma = flow.detuning.detuning.clone();
    if name != sigma {
        return Err(option_error(
            "--vary",
            format!("'{name}' is not the detuning: --resonance declares '{sigma}', vary it"),
        ));
    }
    let parameters = flow.parameters();
    let fixed = slow_values(set.as_ref(), &parameters)?;
    let analysis = |e| super::chart::analysis_error(&model, e);
    let a_max = match amplitude_max {
        Some(a) => a,
        None => amplitude_reach(&flow, &fixed, (from, to))
            .map_err(|e| match e {
                crate::analysis::AnalysisError::Response(why) => option_error(
                    "--amplitude-max",
                    format!("not given, and {why}: give the largest amplitude to trace"),
                ),
                e => analysis(e),
            })?
            .ok_or_else(|| {
                option_error(
                    "--vary",
                    format!(
                        "no fixed point of the slow flow has {sigma} in [{from}, {to}] at amplitudes 1e-6 to 1e6"
                    ),
                )
            })?,
    };
    let pieces = response_curve(&flow, &fixed, a_max, points, (from, to)).map_err(analysis)?;
    if pieces.is_empty() {
        return Err(option_error(
            "--vary",
            format!(
                "no fixed point of the slow flow has {sigma} in [{from}, {to}] at amplitudes up to {a_max}"
            ),
        ));
    }
    let backbone_curve = match &flow.backbone {
        Some(b) => (1..=points)
            .map(|i| {
                let a = a_max * i as f64 / points as f64;
                let mut env = fixed.clone();
                env.insert(flow.polar[0].clone(), a);
                crate::symbolic::eval(b, &env).map(|s| [s, a])
            })
            .filter(|p| p.as_ref().map_or(true, |p| (from..=to).contains(&p[0])))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|e| option_error("--set", format!("the backbone: {e}")))?,
        None => Vec::new(),
    };
    let printer = crate::report::slow::printer(&flow);
    let e = |a: &symbolica::atom::Atom| printer.print(a, Style::Plain);
    let decl = crate::report::slow::resonance_decl(&flow);
    let doc = ResponseJson {
        command: command_line(
            &model,
            &resonance,
            &vary,
            set.as_ref(),
            (&m, &variant),
            amplitude_max,
            points,
        ),
        model: m.name.clone(),
        variant,
        resonance: decl,
        coordinate: flow.coordinate.clone(),
        relation: flow.response.as_ref().map(e).unwrap_or_default(),
        backbone: flow.backbone.as_ref().map(e),
        fixed: super::continuation::sorted(&fixed),
        detuning_range: [from, to],
        amplitude_max: a_max,
        branches: pieces
            .iter()
            .map(|p| p.iter().map(ResponsePointJson::from).collect())
            .collect(),
        folds: folds(&pieces).iter().map(ResponsePointJson::from).collect(),
        backbone_curve,
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let text = match output.format {
        ChartFormat::Json => crate::report::json_text(&doc),
        ChartFormat::Csv => csv(&doc),
    };
    if let Some(plot) = &output.plot {
        super::continuation::write_figure(plot, &figure(&doc, &d.scaled.large_parameter))?;
    }
    super::emit(&text, output.out.as_deref())?;
    let folds: Vec<String> = doc
        .folds
        .iter()
        .map(|p| format!("{} = {:.6} (a = {:.6})", vary.0, p.sigma, p.amplitude))
        .collect();
    let points: usize = doc.branches.iter().map(Vec::len).sum();
    eprintln!(
        "pendula: {points} fixed points on {} curves, {}",
        doc.branches.len(),
        match folds.is_empty() {
            true => "no fold".to_string(),
            false => format!("folds at {}", folds.join(", ")),
        }
    );
    Ok(())
}

/// `--set` against the slow flow's parameters: each named, each given.
fn slow_values(
    set: Option<&super::args::Assignments>,
    parameters: &[String],
) -> Result<HashMap<String, f64>> {
    let list = parameters.join(", ");
    let given = set.map_or(&[][..], |s| &s.values[..]);
    if let Some((k, _)) = given.iter().find(|(k, _)| !parameters.contains(k)) {
        return Err(option_error(
            "--set",
            format!("'{k}' does not enter the slow flow (its parameters: {list})"),
        ));
    }
    if let Some(p) = parameters
        .iter()
        .find(|p| !given.iter().any(|(k, _)| k == *p))
    {
        return Err(option_error(
            "--set",
            format!("no value for the slow flow's parameter '{p}' (its parameters: {list})"),
        ));
    }
    Ok(given.iter().cloned().collect())
}

/// The command as given, less where its output goes.
fn command_line(
    model: &std::path::Path,
    resonance: &str,
    vary: &(String, f64, f64),
    set: Option<&super::args::Assignments>,
    (m, variant): (&Model, &str),
    amplitude_max: Option<f64>,
    points: usize,
) -> String {
    let mut c = format!(
        "pendula response {} --resonance \"{resonance}\" --vary {}={}:{}",
        model.display(),
        vary.0,
        vary.1,
        vary.2
    );
    if let Some(s) = set {
        c += &format!(" --set {}", s.text);
    }
    if variant != m.default_variant {
        c += &format!(" --variant {variant}");
    }
    if let Some(a) = amplitude_max {
        c += &format!(" --amplitude-max {a}");
    }
    c + format!(" --points {points}").as_str()
}
