//! `pendula continue`: options checked by name, the orbit problem built
//! once, the branch followed from FROM toward TO (and, with `--switch`, the
//! period-2 branch from its first period doubling), one document and a
//! figure written. A branch that stops early is written too, and the exit
//! code is 4.

use super::args::{Assignments, ChartFormat, ChartOutput, SwitchAt};
use super::option_error;
use crate::analysis::continuation::{self, Continuation, ContinuationRequest, Family, Stop};
use crate::analysis::family::Given;
use crate::analysis::{AnalysisError, Member, OrbitKind, PickError};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::report::continuation::{ContinuationHeader, ContinuationJson};
use std::collections::HashMap;
use std::path::Path;

/// Dispatch `Command::Continue`.
pub(super) fn run(a: super::args::ContinueArgs) -> Result<()> {
    let super::args::ContinueArgs {
        model,
        vary,
        set,
        variant,
        initial,
        amplitude,
        energy,
        period,
        max_points,
        step,
        switch,
        segments,
        rtol,
        output,
        equilibria: _,
        curve: _,
        from: _,
        over: _,
    } = a;
    let vary = one_vary(&vary)?;
    check_steps(&model, step, segments, max_points)?;
    if switch == Some(SwitchAt::Hopf) {
        return Err(option_error(
            "--switch",
            "periodic orbits have no Hopf point: --switch Hopf goes with --equilibria",
        ));
    }
    let rtol = super::values::rtol(rtol)?;
    if let Some(p) = &output.plot {
        super::output::figure_kind(p)?;
    }
    let (m, variant, d) = super::numeric_model(&model, variant.as_deref())?;
    let params = d.scaled.parameters.clone();
    let coordinates = d.scaled.coordinates.clone();
    let (name, from, to) = vary.clone();
    let member = match (amplitude.as_deref(), energy) {
        (Some(a), _) => {
            let (coordinate, value) = super::values::parse_amplitude(a, &coordinates)?;
            Some(Member::Amplitude { coordinate, value })
        }
        (None, Some(e)) => Some(Member::Energy(e)),
        (None, None) => None,
    };
    if let Some(e) = energy.filter(|e| !e.is_finite()) {
        return Err(option_error(
            "--energy",
            format!("must be a finite number, got {e}"),
        ));
    }
    Family::check(&d, &name, member).map_err(|e| family_error(&model, &d, e.into()))?;
    let fixed = super::values::fixed_values(
        set.as_ref(),
        (&[name.as_str()], "is varied by --vary"),
        &params,
    )?;
    // the parameters at the start (`pi` is added where an expression is
    // evaluated, not listed among them in messages)
    let mut at_from = fixed.clone();
    if params.contains(&name) {
        at_from.insert(name.clone(), from);
    }
    let (family, period_guess) =
        family_and_period(&model, &d, (&name, member), &at_from, period.as_deref())?;
    let state = crate::symbolic::names::state_names(&coordinates);
    let start = super::start::parse(initial.as_deref(), &state, &params)?;
    let problem = super::start::problem(&model, &d)?;
    check_periods(&model, &problem, (&family, period_guess), &at_from, &start)?;
    let request = ContinuationRequest {
        vary: name.clone(),
        from,
        to,
        fixed: fixed.clone(),
        family: family.clone(),
        start,
        period_guess,
        step,
        max_points,
        rtol,
        segments,
        bounds: None,
    };
    let analysis = |e| family_error(&model, &d, e);
    let first = continuation::continuation(&problem, &request).map_err(analysis)?;
    let mut branches = vec![first];
    if let Some(at) = switch {
        branches.push(switched(&problem, &request, &branches[0], at).map_err(|e| match e {
            Switch::Analysis(e) => analysis(e),
            Switch::Nothing(what) => option_error(
                "--switch",
                format!("no {what} was found on the branch from {name} = {from}: nothing to switch to"),
            ),
        })?);
    }
    let command = command_line(
        &model,
        &vary,
        set.as_ref(),
        [
            ("--variant", variant_given(&m, &variant)),
            ("--initial", initial.clone()),
            ("--amplitude", amplitude.clone()),
            ("--energy", energy.map(|e| e.to_string())),
            ("--period", period.clone()),
            ("--max-points", Some(max_points.to_string())),
            ("--step", step.map(|h| h.to_string())),
            ("--segments", (segments > 1).then(|| segments.to_string())),
            ("--rtol", Some(rtol.to_string())),
        ],
        switch,
    );
    let header = crate::report::continuation::header(&m, &variant, &request, &state, command);
    write(&model, &branches, header, &output, max_points)
}

/// The one parameter `--vary` gives (without --curve).
pub(super) fn one_vary(vary: &[(String, f64, f64)]) -> Result<(String, f64, f64)> {
    match vary {
        [one] => Ok(one.clone()),
        _ => Err(option_error(
            "--vary",
            format!(
                "given {} times: a branch varies one parameter (two go with --curve)",
                vary.len()
            ),
        )),
    }
}

/// The family the varied parameter (and `member`) pick at the start's
/// values, with its period: a forced one's from `--period` (an expression,
/// default the forcing's), an autonomous one's guess.
pub(super) fn family_and_period(
    model: &Path,
    d: &crate::derive::Derivation,
    (name, member): (&str, Option<Member>),
    at_from: &HashMap<String, f64>,
    period: Option<&str>,
) -> Result<(Family, Option<f64>)> {
    let params = &d.scaled.parameters;
    let family = Family::of(d, name, member, at_from).map_err(|e| family_error(model, d, e))?;
    Ok(match family {
        Family::Forced(_) => {
            let p = super::values::period(period, params)?;
            (Family::Forced(p), None)
        }
        f => {
            let guess = period
                .map(|t| {
                    let e = super::values::of_parameters("--period", t, params)?;
                    e.eval(&crate::analysis::orbit::with_pi(at_from))
                        .map_err(|err| option_error("--period", format!("'{t}': {err}")))
                })
                .transpose()?;
            (f, guess)
        }
    })
}

/// The period at the start, positive (a forced family's, with a warning
/// near a resonance of the series it starts from), or an autonomous one's
/// guess, positive: refused before any work.
pub(super) fn check_periods(
    model: &Path,
    problem: &crate::analysis::OrbitProblem,
    (family, period_guess): (&Family, Option<f64>),
    at_from: &HashMap<String, f64>,
    start: &crate::analysis::Start,
) -> Result<()> {
    if let Family::Forced(p) = &family {
        // the period at the start: positive, or refused before any work
        problem
            .period(p, at_from)
            .map_err(|e| option_error("--period", e.to_string()))?;
        if *start == crate::analysis::Start::Series {
            for w in problem
                .check_resonances(at_from)
                .map_err(|e| super::errors::solve_error(model, e))?
            {
                eprintln!("pendula: warning: {w}");
            }
        }
    }
    if let Some(t) = period_guess
        && !(t.is_finite() && t > 0.0)
    {
        return Err(option_error(
            "--period",
            format!("the period guess is {t}, not a positive number"),
        ));
    }
    Ok(())
}

/// `--step`, `--segments` and `--max-points` in range, before any work.
pub(super) fn check_steps(
    model: &Path,
    step: Option<f64>,
    segments: usize,
    max_points: usize,
) -> Result<()> {
    crate::analysis::check_steps(step, segments, max_points).map_err(|e| match e {
        AnalysisError::Invalid { field, why } => option_error(
            match field {
                "step" => "--step",
                "segments" => "--segments",
                _ => "--max-points",
            },
            why,
        ),
        e => super::errors::analysis_error(model, e),
    })
}

/// Why no branch was switched to.
enum Switch {
    /// The switch failed.
    Analysis(crate::analysis::AnalysisError),
    /// The first branch has no such bifurcation (its name).
    Nothing(&'static str),
}

/// The branch switched to at the first period doubling or branch point of
/// `first`.
fn switched(
    problem: &crate::analysis::OrbitProblem,
    request: &ContinuationRequest,
    first: &Continuation,
    at: SwitchAt,
) -> std::result::Result<Continuation, Switch> {
    let (branch, what) = match at {
        SwitchAt::PeriodDoubling => (
            continuation::switch(problem, request, first),
            "period doubling",
        ),
        SwitchAt::BranchPoint | SwitchAt::Hopf => (
            continuation::switch_at_branch_point(problem, request, first),
            "branch point",
        ),
    };
    branch
        .map_err(Switch::Analysis)?
        .ok_or(Switch::Nothing(what))
}

/// The variant for the command line: given only when it is not the base one.
pub(super) fn variant_given(m: &Model, variant: &str) -> Option<String> {
    (variant != m.default_variant).then(|| variant.to_string())
}

/// A failure to pick the family, worded for the command line.
pub(super) fn family_error(model: &Path, d: &crate::derive::Derivation, e: AnalysisError) -> Error {
    let file = model.display();
    let pick = match e {
        AnalysisError::Pick(p) => p,
        AnalysisError::Energy(m) => return option_error("--energy", m.to_string()),
        e => return super::errors::analysis_error(model, e),
    };
    let flag = |g: Given| match g {
        Given::Energy => "--energy",
        _ => "--amplitude",
    };
    match pick {
        PickError::VaryCoordinate { name, kind } => option_error(
            "--vary",
            format!(
                "'{name}' is a coordinate: only a conservative autonomous model's family has an amplitude to vary, and {file} is {}",
                match kind {
                    OrbitKind::Forced => "forced",
                    _ => "not conservative",
                }
            ),
        ),
        PickError::Forced(g) => option_error(
            flag(g),
            format!(
                "{file} is forced: its orbits have the forcing's period and are isolated, not a family picked by {g}"
            ),
        ),
        PickError::NotConservative(g) => option_error(
            flag(g),
            format!(
                "{file} is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family"
            ),
        ),
        PickError::AmplitudeVaried { name, by } => option_error(
            flag(by),
            format!(
                "--vary {name} varies the amplitude itself: give no {}",
                flag(by)
            ),
        ),
        PickError::Unpicked => option_error(
            "--amplitude",
            format!(
                "the equations of {file} are autonomous and conservative: their orbits come in families; pick the members by --amplitude NAME=A or --energy E, or vary the amplitude itself (--vary {}=FROM:TO)",
                d.scaled.coordinates[0]
            ),
        ),
        p @ PickError::UnknownVary { .. } => option_error("--vary", p.to_string()),
        PickError::NoStart => option_error(
            "--initial",
            format!(
                "{file}: an isolated orbit (a limit cycle) needs a start near it: give --initial a,b,..."
            ),
        ),
        PickError::NoReturn => option_error(
            "--period",
            format!(
                "{file}: the flow from the start does not come round within 50 times the equations' time scale: give --period T, a guess of the period"
            ),
        ),
        p => super::errors::energy_error(p),
    }
}

/// The command as given, less the options that only say where it goes.
pub(super) fn command_line<const N: usize>(
    model: &Path,
    vary: &(String, f64, f64),
    set: Option<&Assignments>,
    options: [(&str, Option<String>); N],
    switch: Option<SwitchAt>,
) -> String {
    let mut c = format!(
        "pendula continue {} --vary {}={}:{}",
        model.display(),
        vary.0,
        vary.1,
        vary.2
    );
    if let Some(s) = set {
        c += &format!(" --set {}", s.text);
    }
    for (flag, v) in options {
        if let Some(v) = v {
            c += &format!(" {flag} {v}");
        }
    }
    match switch {
        Some(SwitchAt::PeriodDoubling) => c += " --switch",
        Some(SwitchAt::BranchPoint) => c += " --switch BP",
        Some(SwitchAt::Hopf) => c += " --switch Hopf",
        None => {}
    }
    c
}

/// The document and the figure; exit code 4 where a branch stopped early.
fn write(
    model: &Path,
    branches: &[Continuation],
    header: ContinuationHeader,
    o: &ChartOutput,
    max_points: usize,
) -> Result<()> {
    let doc: ContinuationJson = crate::report::continuation::json(header, branches);
    let text = match o.format {
        ChartFormat::Json => crate::report::json_text(&doc),
        ChartFormat::Csv => crate::report::continuation::csv(&doc),
    };
    for line in crate::report::continuation::summary(&doc) {
        eprintln!("pendula: {line}");
    }
    if let Some(plot) = &o.plot {
        super::output::write_figure(plot, &crate::report::continuation::figure(&doc))?;
    }
    super::emit(&text, o.out.as_deref())?;
    if let Some(b) = branches.iter().find(|b| !b.complete()) {
        let points: usize = doc.branches.iter().map(|b| b.points.len()).sum();
        return Err(unfinished(
            model,
            &b.stop,
            b.reason(),
            max_points,
            (points, "points"),
        ));
    }
    Ok(())
}

/// The error of a run that stopped before its end, its points written: why
/// (`reason`), with a hint where the point limit stopped it, and how many
/// `things` were found.
pub(super) fn unfinished(
    model: &Path,
    stop: &Stop,
    reason: String,
    max_points: usize,
    (found, things): (usize, &str),
) -> Error {
    let hint = match stop {
        Stop::PointLimit { .. } => {
            format!("; to go on, raise --max-points (now {max_points}) or lengthen --step")
        }
        _ => String::new(),
    };
    Error::Unfinished(format!(
        "{}: the continuation stopped before its end ({reason}){hint}; the {found} {things} found are written",
        model.display(),
    ))
}
