//! `pendula continue`: options checked by name, the orbit problem built
//! once, the branch followed from FROM toward TO (and, with `--switch`, the
//! period-2 branch from its first period doubling), one document and a
//! figure written. A branch that stops early is written too, and the exit
//! code is 4.

use super::args::{Assignments, ChartFormat, ChartOutput, Command, SwitchAt};
use super::{option_error, variant_of};
use crate::analysis::continuation::{self, Continuation, ContinuationRequest, Family};
use crate::derive::Forcing;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::continuation::End;
use crate::report::chart::Fixed;
use crate::report::continuation::{ContinuationHeader, ContinuationJson};
use std::collections::HashMap;
use std::path::Path;

/// Dispatch `Command::Continue`.
pub(super) fn run(c: Command) -> Result<()> {
    let Command::Continue {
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
    } = c
    else {
        unreachable!("called for `pendula continue` only")
    };
    check_steps(step, segments, max_points)?;
    let rtol = super::chart::rtol(rtol)?;
    if let Some(p) = &output.plot {
        figure_kind(p)?;
    }
    let m = super::load_model(&model)?;
    let variant = variant_of(&m, variant.as_deref())?;
    let order = if m.scaling.physical {
        0
    } else {
        crate::export::BUNDLED_ORDER
    };
    let d = crate::derive::derive(&m, &variant, order)?;
    let params = d.scaled.parameters.clone();
    let coordinates = d.scaled.coordinates.clone();
    let (name, from, to) = vary.clone();
    let autonomous = d.forcing() == Forcing::Autonomous;
    let conservative = super::stability::conservative(&m);
    if let Some(e) = energy.filter(|e| !e.is_finite()) {
        return Err(option_error(
            "--energy",
            format!("must be a finite number, got {e}"),
        ));
    }
    let family = family(
        &model,
        (&name, &params, &coordinates),
        (autonomous, conservative),
        (amplitude.as_deref(), energy),
    )?;
    let fixed = super::chart::fixed_values(
        set.as_ref(),
        (&[name.as_str()], "is varied by --vary"),
        &params,
    )?;
    let state = crate::symbolic::names::state_names(&coordinates);
    let mut start = super::start::parse(initial.as_deref(), &state, &params)?;
    // the parameters at the start (`pi` is added where an expression is
    // evaluated, not listed among them in messages)
    let mut at_from = fixed.clone();
    if params.contains(&name) {
        at_from.insert(name.clone(), from);
    }
    let family = match family {
        Picked::Energy(value) => energy_family(&d, (&name, from, &at_from), value, &mut start)?,
        Picked::Family(f) => f,
    };
    let (family, period_guess) = match family {
        Family::Forced(_) => {
            let p = super::chart::period(period.as_deref(), &params)?;
            (Family::Forced(p), None)
        }
        f => {
            let guess = period
                .as_deref()
                .map(|t| {
                    let e = super::chart::of_parameters("--period", t, &params)?;
                    e.eval(&crate::analysis::orbit::with_pi(&at_from))
                        .map_err(|err| option_error("--period", format!("'{t}': {err}")))
                })
                .transpose()?;
            (f, guess)
        }
    };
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
    };
    let analysis = |e| super::chart::analysis_error(&model, e);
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
    let header = ContinuationHeader {
        command: command_line(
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
        ),
        model: m.name.clone(),
        variant,
        vary: name,
        from,
        to,
        fixed: sorted(&fixed),
        family: family_name(&family, &coordinates),
        state,
        model_hash: format!("{:016x}", crate::compile::native::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
    write(&model, &branches, header, &output, max_points)
}

/// The members of energy `value` as the parameter `name` varies from
/// `from` (`at_from` the values there), the energy compiled with it free;
/// without a start of the user's, the first orbit from the turning point
/// of the first coordinate at that energy.
fn energy_family(
    d: &crate::derive::Derivation,
    (name, from, at_from): (&str, f64, &HashMap<String, f64>),
    value: f64,
    start: &mut crate::analysis::Start,
) -> Result<Family> {
    let coordinate = 0;
    let coordinates = &d.scaled.coordinates;
    let mut e = crate::analysis::energy::Energy::with_free(d, at_from, Some(name))
        .map_err(|e| option_error("--energy", e.to_string()))?;
    if *start == crate::analysis::Start::Series {
        // no series of a free family: the turning point of that energy
        let mut at = |y: &[f64]| e.at_with(y, from).0;
        let y = super::stability::turning_point(
            &mut at,
            2 * coordinates.len(),
            coordinate,
            value,
            &coordinates[coordinate],
        )?;
        *start = crate::analysis::Start::State(y);
    }
    Ok(Family::Energy {
        coordinate,
        value,
        energy: continuation::EnergyOf::new(move |y, lambda| e.at_with(y, lambda)),
    })
}

/// The period at the start, positive (a forced family's, with a warning
/// near a resonance of the series it starts from), or an autonomous one's
/// guess, positive: refused before any work.
fn check_periods(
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
                .map_err(|e| super::commands::solve_error(model, e))?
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
fn check_steps(step: Option<f64>, segments: usize, max_points: usize) -> Result<()> {
    step.map(|h| super::positive("--step", h)).transpose()?;
    if !(1..=64).contains(&segments) {
        return Err(option_error(
            "--segments",
            format!("must lie in 1..=64, got {segments}"),
        ));
    }
    if max_points < 2 {
        return Err(option_error("--max-points", "must be at least 2"));
    }
    Ok(())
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
        SwitchAt::BranchPoint => (
            continuation::switch_at_branch_point(problem, request, first),
            "branch point",
        ),
    };
    branch
        .map_err(Switch::Analysis)?
        .ok_or(Switch::Nothing(what))
}

/// The variant for the command line: given only when it is not the base one.
fn variant_given(m: &Model, variant: &str) -> Option<String> {
    (variant != m.default_variant).then(|| variant.to_string())
}

/// What the options pick: a family, or the members of an energy (whose
/// function is compiled once the parameters' values are known).
enum Picked {
    Family(Family),
    Energy(f64),
}

/// The family the options and the model ask for.
fn family(
    model: &Path,
    (name, params, coordinates): (&str, &[String], &[String]),
    (autonomous, conservative): (bool, bool),
    (amplitude, energy): (Option<&str>, Option<f64>),
) -> Result<Picked> {
    let file = model.display();
    let coordinate = coordinates.iter().position(|q| q == name);
    if coordinate.is_none() && !params.iter().any(|p| p == name) {
        return Err(option_error(
            "--vary",
            format!(
                "'{name}' is neither a parameter ({}) nor a coordinate ({}) of the equations",
                params.join(", "),
                coordinates.join(", ")
            ),
        ));
    }
    // the member of a conservative family the options pick (clap refuses both)
    let member = match (amplitude, energy) {
        (Some(a), _) => {
            let (k, value) = super::stability::parse_amplitude(a, coordinates)?;
            Some(Member::Amplitude(k, value))
        }
        (None, Some(e)) => Some(Member::Energy(e)),
        (None, None) => None,
    };
    let (flag, by) = match member {
        Some(Member::Energy(_)) => ("--energy", "an energy"),
        _ => ("--amplitude", "an amplitude"),
    };
    match (autonomous, conservative, coordinate, member) {
        (false, _, Some(_), _) | (true, false, Some(_), _) => Err(option_error(
            "--vary",
            format!(
                "'{name}' is a coordinate: only a conservative autonomous model's family has an amplitude to vary, and {file} is {}",
                if autonomous {
                    "not conservative"
                } else {
                    "forced"
                }
            ),
        )),
        (false, _, None, Some(_)) => Err(option_error(
            flag,
            format!(
                "{file} is forced: its orbits have the forcing's period and are isolated, not a family picked by {by}"
            ),
        )),
        (true, false, None, Some(_)) => Err(option_error(
            flag,
            format!(
                "{file} is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family"
            ),
        )),
        (false, _, None, None) => Ok(Picked::Family(Family::Forced(
            crate::analysis::Period::Forcing,
        ))),
        (true, false, None, None) => Ok(Picked::Family(Family::Isolated { coordinate: 0 })),
        (true, true, Some(k), None) => Ok(Picked::Family(Family::Backbone { coordinate: k })),
        (true, true, Some(_), Some(_)) => Err(option_error(
            flag,
            format!("--vary {name} varies the amplitude itself: give no {flag}"),
        )),
        (true, true, None, Some(Member::Amplitude(coordinate, value))) => {
            Ok(Picked::Family(Family::Amplitude { coordinate, value }))
        }
        (true, true, None, Some(Member::Energy(value))) => Ok(Picked::Energy(value)),
        (true, true, None, None) => Err(option_error(
            "--amplitude",
            format!(
                "the equations of {file} are autonomous and conservative: their orbits come in families; pick the members by --amplitude NAME=A or --energy E, or vary the amplitude itself (--vary {}=FROM:TO)",
                coordinates[0]
            ),
        )),
    }
}

/// A member of a conservative family as the options pick it.
enum Member {
    /// The turning point q_k(0) = A.
    Amplitude(usize, f64),
    /// The energy.
    Energy(f64),
}

fn family_name(f: &Family, coordinates: &[String]) -> String {
    match f {
        Family::Forced(_) => "forced".into(),
        Family::Isolated { .. } => "isolated".into(),
        Family::Amplitude { coordinate, value } => {
            format!("amplitude {}={value}", coordinates[*coordinate])
        }
        Family::Backbone { coordinate } => format!("backbone {}", coordinates[*coordinate]),
        Family::Energy { value, .. } => format!("energy E={value}"),
    }
}

/// The values by name, sorted.
pub(super) fn sorted(values: &HashMap<String, f64>) -> Vec<Fixed> {
    let mut v: Vec<Fixed> = values
        .iter()
        .map(|(name, value)| Fixed {
            name: name.clone(),
            value: *value,
        })
        .collect();
    v.sort_by(|a, b| a.name.cmp(&b.name));
    v
}

/// The command as given, less the options that only say where it goes.
fn command_line<const N: usize>(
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
        None => {}
    }
    c
}

/// `svg` or `png`, by the figure file's extension.
pub(super) fn figure_kind(plot: &Path) -> Result<&'static str> {
    match plot.extension().and_then(|e| e.to_str()) {
        Some("svg") => Ok("svg"),
        Some("png") => Ok("png"),
        _ => Err(option_error(
            "--plot",
            format!("{}: give a .png or .svg file", plot.display()),
        )),
    }
}

/// Draw `fig` to `plot` (SVG or PNG by its extension), atomically.
pub(super) fn write_figure(
    plot: &Path,
    fig: &crate::report::figures::ResponseFigure,
) -> Result<()> {
    let (svg, png) =
        crate::report::figures::render(fig).map_err(|e| option_error("--plot", e.to_string()))?;
    match figure_kind(plot)? {
        "svg" => crate::io::write_atomic(plot, &svg)?,
        _ => crate::io::write_atomic_bytes(plot, &png)?,
    }
    eprintln!("pendula: drew {}", plot.display());
    Ok(())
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
        write_figure(plot, &crate::report::continuation::figure(&doc))?;
    }
    super::emit(&text, o.out.as_deref())?;
    if let Some(b) = branches.iter().find(|b| !b.complete()) {
        let points: usize = doc.branches.iter().map(|b| b.points.len()).sum();
        let hint = match b.end {
            End::PointLimit => {
                format!("; to go on, raise --max-points (now {max_points}) or lengthen --step")
            }
            _ => String::new(),
        };
        return Err(Error::Unfinished(format!(
            "{}: the continuation stopped before its end ({}){hint}; the {points} points found are written",
            model.display(),
            b.reason
        )));
    }
    Ok(())
}
