//! `pendula continue --equilibria`: the branch of equilibria through the
//! one near `--initial` at FROM followed toward TO (and, with `--switch BP`,
//! the branch crossing at its first branch point), one document and a
//! figure written. A branch that stops early is written too, and the exit
//! code is 4.

use super::args::{ChartFormat, ContinueArgs, SwitchAt};
use super::continuation::{check_steps, command_line, unfinished, variant_given};
use super::option_error;
use crate::analysis::AnalysisError;
use crate::analysis::continuation::Continuation;
use crate::analysis::equilibria::{self, EquilibriumBranch, EquilibriumRequest};
use crate::error::{Error, Result};
use crate::report::continuation::ContinuationHeader;
use std::path::Path;

/// Dispatch `Command::Continue` with `--equilibria`.
pub(super) fn run(a: ContinueArgs) -> Result<()> {
    check_steps(&a.model, a.step, 1, a.max_points)?;
    if let Some(p) = &a.output.plot {
        super::output::figure_kind(p)?;
    }
    if a.switch == Some(SwitchAt::PeriodDoubling) {
        return Err(option_error(
            "--switch",
            "equilibria have no period doubling: --switch BP follows the branch crossing at a branch point",
        ));
    }
    let model = &a.model;
    let (m, variant, d) = super::numeric_model(model, a.variant.as_deref())?;
    let problem = equilibria::equilibrium_problem(&d).map_err(|e| failure(model, e))?;
    let params = d.scaled.parameters.clone();
    let vary = super::continuation::one_vary(&a.vary)?;
    let (name, from, to) = vary.clone();
    super::values::varied_parameter(model, &name, &params)?;
    let fixed = super::values::fixed_values(
        a.set.as_ref(),
        (&[name.as_str()], "is varied by --vary"),
        &params,
    )?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let start = super::start::parse(a.initial.as_deref(), &state, &params)?;
    let request = EquilibriumRequest {
        start,
        step: a.step,
        max_points: a.max_points,
        ..EquilibriumRequest::new(&name, (from, to), fixed.clone())
    };
    let first =
        equilibria::equilibrium_continuation(&problem, &request).map_err(|e| failure(model, e))?;
    let mut branches = vec![first];
    let cycles = match a.switch == Some(SwitchAt::Hopf) {
        true => Some(
            crate::analysis::hopf_cycles::cycles_from_hopf(&problem, &request, &branches[0])
                .map_err(|e| failure(model, e))?
                .ok_or_else(|| {
                    option_error(
                        "--switch",
                        format!("no Hopf point was found on the branch from {name} = {from}: no cycles to follow"),
                    )
                })?,
        ),
        false => None,
    };
    if a.switch == Some(SwitchAt::BranchPoint) {
        let crossing = equilibria::equilibria_crossing(&problem, &request, &branches[0])
            .map_err(|e| failure(model, e))?
            .ok_or_else(|| {
                option_error(
                    "--switch",
                    format!("no branch point was found on the branch from {name} = {from}: nothing to switch to"),
                )
            })?;
        branches.push(crossing);
    }
    let mut command = command_line(
        model,
        &vary,
        a.set.as_ref(),
        [
            ("--variant", variant_given(&m, &variant)),
            ("--initial", a.initial.clone()),
            ("--max-points", Some(a.max_points.to_string())),
            ("--step", a.step.map(|h| h.to_string())),
        ],
        a.switch,
    );
    command += " --equilibria";
    let header = crate::report::continuation::header_of(
        &m,
        &variant,
        (&name, from, to),
        &fixed,
        "equilibria".into(),
        &state,
        command,
    );
    // the cycles' document quotes the command that asks them: this one
    let cycles = cycles.map(|(request, branch)| {
        let command = header.command.clone();
        let h = crate::report::continuation::header(&m, &variant, &request, &state, command);
        (branch, h)
    });
    write(model, (&branches, cycles), header, &a.output, a.max_points)
}

/// A failure worded for the command line: the forcing located in the model
/// file, no equilibrium near the start named at `--initial`.
fn failure(model: &Path, e: AnalysisError) -> Error {
    match e {
        AnalysisError::TimeDependent(located) => Error::Model(located),
        e @ AnalysisError::NoEquilibrium { .. } => {
            option_error("--initial", format!("{}: {e}", model.display()))
        }
        AnalysisError::Invalid { field: "vary", why } => option_error("--vary", why),
        e @ AnalysisError::DegenerateHopf { .. } => {
            option_error("--switch", format!("{}: {e}", model.display()))
        }
        e => super::errors::analysis_error(model, e),
    }
}

/// The document and the figure; exit code 4 where a branch stopped early.
fn write(
    model: &Path,
    (branches, cycles): (
        &[EquilibriumBranch],
        Option<(Continuation, ContinuationHeader)>,
    ),
    header: ContinuationHeader,
    o: &super::args::ChartOutput,
    max_points: usize,
) -> Result<()> {
    let cycle_doc = cycles
        .as_ref()
        .map(|(c, h)| crate::report::continuation::json(h.clone(), std::slice::from_ref(c)));
    let doc = crate::report::equilibria::json(header, branches, cycle_doc.clone());
    let text = match o.format {
        ChartFormat::Json => crate::report::json_text(&doc),
        ChartFormat::Csv => crate::report::equilibria::csv(&doc),
    };
    for line in crate::report::equilibria::summary(&doc) {
        eprintln!("pendula: {line}");
    }
    for line in cycle_doc
        .iter()
        .flat_map(crate::report::continuation::summary)
    {
        eprintln!("pendula: limit cycles: {line}");
    }
    if let Some(plot) = &o.plot {
        super::output::write_figure(plot, &crate::report::equilibria::figure(&doc))?;
    }
    super::emit(&text, o.out.as_deref())?;
    if let Some(b) = branches.iter().find(|b| !b.complete()) {
        let points: usize = doc.branches.iter().map(|b| b.points.len()).sum();
        let found = (points, "equilibria");
        return Err(unfinished(model, &b.stop, b.reason(), max_points, found));
    }
    if let Some((c, _)) = cycles.as_ref().filter(|(c, _)| !c.complete()) {
        let found = (c.points.len(), "limit cycles");
        return Err(unfinished(model, &c.stop, c.reason(), max_points, found));
    }
    Ok(())
}
