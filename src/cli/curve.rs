//! `pendula continue --curve`: two parameters checked by name, the orbit
//! problem built once, one curve of bifurcations per start asked for
//! (`--from`), one document and a figure written. A curve that stops early
//! is written too, and the exit code is 4.

use super::args::{ChartFormat, ContinueArgs, CurveKind};
use super::continuation::{check_periods, check_steps, family_and_period, family_error};
use super::option_error;
use crate::analysis::AnalysisError;
use crate::analysis::curve::{Condition, Curve, CurveRequest, Span, curve};
use crate::error::{Error, Result};
use crate::report::curve::CurveHeader;
use std::path::Path;

/// Dispatch `Command::Continue` with `--curve`.
pub(super) fn run(a: ContinueArgs) -> Result<()> {
    let kind = a.curve.expect("--curve");
    let [first, second] = match &a.vary[..] {
        [x, y] => [x.clone(), y.clone()],
        _ => {
            return Err(option_error(
                "--vary",
                format!(
                    "given {} time(s): a curve needs two parameters, --vary A=FROM:TO --vary B=FROM:TO",
                    a.vary.len()
                ),
            ));
        }
    };
    let starts = indices(a.from.as_deref())?;
    // the chart drawn under the curves, read before any work
    let over = a
        .over
        .as_ref()
        .map(|p| {
            std::fs::read_to_string(p).map_err(|e| {
                option_error("--over", format!("{}: cannot read it: {e}", p.display()))
            })
        })
        .transpose()?;
    if let (Some(text), Some(path)) = (&over, &a.over) {
        crate::report::curve::check_over(&first.0, &second.0, text)
            .map_err(|why| option_error("--over", format!("{}: {why}", path.display())))?;
    }
    check_steps(&a.model, a.step, a.segments, a.max_points)?;
    let rtol = super::values::rtol(a.rtol)?;
    if let Some(p) = &a.output.plot {
        super::output::figure_kind(p)?;
    }
    let model = &a.model;
    let (m, variant, d) = super::numeric_model(model, a.variant.as_deref())?;
    let params = d.scaled.parameters.clone();
    for (name, ..) in [&first, &second] {
        super::values::varied_parameter(model, name, &params)?;
    }
    if first.0 == second.0 {
        return Err(option_error(
            "--vary",
            format!(
                "'{}' is varied twice: a curve needs two parameters",
                first.0
            ),
        ));
    }
    let fixed = super::values::fixed_values(
        a.set.as_ref(),
        (
            &[first.0.as_str(), second.0.as_str()],
            "is varied by --vary",
        ),
        &params,
    )?;
    let mut at_from = fixed.clone();
    at_from.insert(first.0.clone(), first.1);
    at_from.insert(second.0.clone(), second.1);
    let (family, period_guess) =
        family_and_period(model, &d, (&first.0, None), &at_from, a.period.as_deref())?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let start = super::start::parse(a.initial.as_deref(), &state, &params)?;
    let problem = super::start::problem(model, &d)?;
    check_periods(model, &problem, (&family, period_guess), &at_from, &start)?;
    let condition = match kind {
        CurveKind::Fold => Condition::Fold,
        CurveKind::Doubling => Condition::Doubling,
        CurveKind::Torus => Condition::Torus,
    };
    let mut request = CurveRequest {
        start,
        period_guess,
        step: a.step,
        max_points: a.max_points,
        rtol,
        segments: a.segments,
        ..CurveRequest::new(
            condition,
            Span::new(&first.0, first.1, first.2),
            Span::new(&second.0, second.1, second.2),
            fixed.clone(),
            family.clone(),
        )
    };
    let mut curves = Vec::with_capacity(starts.len());
    for k in &starts {
        request.index = *k;
        let c = curve(&problem, &request).map_err(|e| failure(model, &d, e))?;
        curves.push((*k, c));
    }
    let command = command_line(&a, &m, &variant, rtol);
    let header = crate::report::curve::header(&m, &variant, &request, &state, command);
    write(model, &curves, header, &a, over.as_deref())
}

/// `--from K[,K...]`: positive whole numbers (default 1).
fn indices(text: Option<&str>) -> Result<Vec<usize>> {
    let Some(text) = text else {
        return Ok(vec![1]);
    };
    text.split(',')
        .map(|k| match k.trim().parse::<usize>() {
            Ok(k) if k >= 1 => Ok(k),
            _ => Err(option_error(
                "--from",
                format!("'{k}' is not a point's number: K[,K...], counted from 1 along the first parameter"),
            )),
        })
        .collect()
}

/// A curve's failure, worded for the command line: the start not found
/// (`--from`), a condition the model cannot meet (`--curve`), else as a
/// branch's.
fn failure(model: &Path, d: &crate::derive::Derivation, e: AnalysisError) -> Error {
    match e {
        AnalysisError::CurveStart { field: "from", why } => {
            option_error("--from", format!("{}: {why}", model.display()))
        }
        AnalysisError::CurveStart { why, .. } => {
            option_error("--curve", format!("{}: {why}", model.display()))
        }
        AnalysisError::Invalid { field: "vary", why } => option_error("--vary", why),
        AnalysisError::Invalid { field: "set", why } => option_error("--set", why),
        AnalysisError::Invalid {
            field: "family",
            why,
        } => option_error("--curve", format!("{}: {why}", model.display())),
        e => family_error(model, d, e),
    }
}

/// The command as given, less the options that only say where it goes.
fn command_line(a: &ContinueArgs, m: &crate::model::Model, variant: &str, rtol: f64) -> String {
    let mut c = format!("pendula continue {}", a.model.display());
    let kind = match a.curve {
        Some(CurveKind::Fold) => "fold",
        Some(CurveKind::Doubling) => "PD",
        _ => "NS",
    };
    c += &format!(" --curve {kind}");
    for (name, from, to) in &a.vary {
        c += &format!(" --vary {name}={from}:{to}");
    }
    if let Some(s) = &a.set {
        c += &format!(" --set {}", s.text);
    }
    let options = [
        ("--from", a.from.clone()),
        ("--variant", super::continuation::variant_given(m, variant)),
        ("--initial", a.initial.clone()),
        ("--period", a.period.clone()),
        ("--max-points", Some(a.max_points.to_string())),
        ("--step", a.step.map(|h| h.to_string())),
        (
            "--segments",
            (a.segments > 1).then(|| a.segments.to_string()),
        ),
        ("--rtol", Some(rtol.to_string())),
    ];
    for (flag, v) in options {
        if let Some(v) = v {
            c += &format!(" {flag} {v}");
        }
    }
    c
}

/// The document and the figure; exit code 4 where a curve stopped early.
fn write(
    model: &Path,
    curves: &[(usize, Curve)],
    header: CurveHeader,
    a: &ContinueArgs,
    over: Option<&str>,
) -> Result<()> {
    let doc = crate::report::curve::json(header, curves);
    let text = match a.output.format {
        ChartFormat::Json => crate::report::json_text(&doc),
        ChartFormat::Csv => crate::report::curve::csv(&doc),
    };
    match (&a.output.plot, over) {
        (Some(plot), Some(chart)) => {
            let f = crate::report::curve::over_chart(&doc, chart).map_err(|why| {
                let path = a.over.as_ref().expect("--over");
                option_error("--over", format!("{}: {why}", path.display()))
            })?;
            super::output::write_figure(plot, &f)?;
        }
        (Some(plot), None) => {
            super::output::write_figure(plot, &crate::report::curve::figure(&doc))?;
        }
        _ => {}
    }
    for line in crate::report::curve::summary(&doc) {
        eprintln!("pendula: {line}");
    }
    super::emit(&text, a.output.out.as_deref())?;
    if let Some((_, c)) = curves.iter().find(|(_, c)| !c.complete()) {
        let points: usize = doc.curves.iter().map(|c| c.points.len()).sum();
        return Err(super::continuation::unfinished(
            model,
            &c.stop,
            c.reason(),
            a.max_points,
            (points, "points"),
        ));
    }
    Ok(())
}
