//! Branches of periodic orbits and responses near a resonance, each
//! returning the command line's document.

use crate::errors::{self, option};
use crate::model::Model;
use crate::orbits::{coordinate_amplitude, pick_error, positive, rtol_in_range, start};
use crate::symbolic;
use crate::values;
use crate::watch::watched;
use pendula::analysis::Watch;
use pendula::analysis::{AnalysisError, Member};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

/// A branch of periodic orbits followed in one parameter: the document of
/// `pendula continue --format json` (its branches, points and tags), and
/// whether it got where it was asked.
#[pyfunction]
#[pyo3(signature = (model, vary, set=None, variant=None, initial=None, amplitude=None, energy=None, period=None, max_points=200, step=None, segments=1, rtol=None, switch=None, progress=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn continuation<'py>(
    py: Python<'py>,
    model: &Model,
    vary: (String, f64, f64),
    set: Option<&Bound<'py, PyDict>>,
    variant: Option<String>,
    initial: Option<&Bound<'py, PyAny>>,
    amplitude: Option<(String, f64)>,
    energy: Option<f64>,
    period: Option<String>,
    max_points: usize,
    step: Option<f64>,
    segments: usize,
    rtol: Option<f64>,
    switch: Option<String>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, bool)> {
    let switch = match switch.as_deref() {
        None => None,
        Some("PD") => Some(("period doubling", " --switch")),
        Some("BP") => Some(("branch point", " --switch BP")),
        Some(s) => return Err(option("switch", format!("'{s}' is neither 'PD' nor 'BP'"))),
    };
    use pendula::analysis::continuation::{ContinuationRequest, Family};
    pendula::analysis::check_steps(step, segments, max_points).map_err(|e| match e {
        AnalysisError::Invalid { field, why } => option(field, why),
        e => errors::analysis(&model.path, e),
    })?;
    let rtol = rtol_in_range(rtol)?;
    let (name, from, to) = vary.clone();
    if !(from.is_finite() && to.is_finite()) || from == to {
        return Err(option(
            "vary",
            format!("({name}, {from}, {to}): two different finite bounds"),
        ));
    }
    let variant = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant)?;
    let params = d.scaled.parameters.clone();
    let member = match (
        coordinate_amplitude(amplitude.clone(), &d.scaled.coordinates)?,
        energy,
    ) {
        (Some((coordinate, value)), _) => Some(Member::Amplitude { coordinate, value }),
        (None, Some(e)) if e.is_finite() => Some(Member::Energy(e)),
        (None, Some(e)) => {
            return Err(option(
                "energy",
                format!("must be a finite number, got {e}"),
            ));
        }
        (None, None) => None,
    };
    let path = model.path.clone();
    Family::check(&d, &name, member).map_err(|e| pick_error(&path, e.into()))?;
    let pairs = values::pairs(set)?;
    let fixed = values::fixed(&pairs, (&[name.as_str()], "is varied by vary"), &params)?;
    let mut at_from = fixed.clone();
    if params.contains(&name) {
        at_from.insert(name.clone(), from);
    }
    let (family, period_guess) =
        family_and_period(&d, (&name, member), &at_from, period.as_deref(), &path)?;
    let state = pendula::symbolic::names::state_names(&d.scaled.coordinates);
    let start = start(initial, &state, &params)?;
    let initial_text = crate::orbits::initial_text(initial)?;
    let problem =
        symbolic(py, || pendula::OrbitProblem::new(&d)).map_err(|e| errors::analysis(&path, e))?;
    let request = ContinuationRequest {
        period_guess,
        step,
        max_points,
        rtol,
        segments,
        start,
        ..ContinuationRequest::new(&name, (from, to), fixed.clone(), family.clone())
    };
    let branches = watched(py, progress, |w| -> Result<_, AnalysisError> {
        use pendula::analysis::continuation::{switch as period_two, switch_at_branch_point};
        let first = pendula::analysis::continuation_watched(&problem, &request, w)?;
        let second = match switch {
            Some(("period doubling", _)) if !w.interrupted() => {
                Some(period_two(&problem, &request, &first)?)
            }
            Some(_) if !w.interrupted() => {
                Some(switch_at_branch_point(&problem, &request, &first)?)
            }
            _ => None,
        };
        Ok((first, second))
    })?
    .map_err(|e| pick_error(&path, e))?;
    let (first, second) = branches;
    if matches!(
        first.stop,
        pendula::analysis::continuation::Stop::Interrupted { .. }
    ) {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "pendula: the continuation was interrupted",
        ));
    }
    let mut branches = vec![first];
    if let (Some((what, _)), Some(found)) = (switch, second) {
        branches.push(found.ok_or_else(|| {
            option(
                "switch",
                format!(
                    "no {what} was found on the branch from {name} = {from}: nothing to switch to"
                ),
            )
        })?);
    }
    let complete = branches.iter().all(|b| b.complete());
    let header = pendula::report::continuation::header(
        &model.inner,
        &variant,
        &request,
        &state,
        continue_command(
            &model.path,
            &vary,
            &pairs,
            &[
                (
                    "--variant",
                    (variant != model.inner.default_variant).then(|| variant.clone()),
                ),
                ("--initial", initial_text),
                (
                    "--amplitude",
                    amplitude.as_ref().map(|(q, a)| format!("{q}={a}")),
                ),
                ("--energy", energy.map(|e| e.to_string())),
                ("--period", period.clone()),
                ("--max-points", Some(max_points.to_string())),
                ("--step", step.map(|h| h.to_string())),
                ("--segments", (segments > 1).then(|| segments.to_string())),
                ("--rtol", Some(rtol.to_string())),
            ],
        ) + switch.map_or("", |s| s.1),
    );
    let doc = pendula::report::continuation::json(header, &branches);
    Ok((pendula::report::json_text(&doc), complete))
}

/// The family `name` (and `member`) pick at the start's values, with its
/// period: a forced one's from `period` (an expression, default the
/// forcing's), an autonomous one's guess, positive.
pub(crate) fn family_and_period(
    d: &pendula::derive::Derivation,
    (name, member): (&str, Option<Member>),
    at_from: &HashMap<String, f64>,
    period: Option<&str>,
    path: &str,
) -> PyResult<(pendula::analysis::Family, Option<f64>)> {
    use pendula::analysis::Family;
    let params = &d.scaled.parameters;
    let family = Family::of(d, name, member, at_from).map_err(|e| pick_error(path, e))?;
    Ok(match family {
        Family::Forced(_) => (
            Family::Forced(match period {
                None => pendula::analysis::Period::Forcing,
                Some(t) => {
                    pendula::analysis::Period::Given(values::expression("period", t, params)?)
                }
            }),
            None,
        ),
        f => {
            let guess = period
                .map(|t| {
                    values::expression("period", t, params)?
                        .eval(&pendula::analysis::orbit::with_pi(at_from))
                        .map_err(|e| option("period", format!("'{t}': {e}")))
                        .and_then(|g| positive("period", g))
                })
                .transpose()?;
            (f, guess)
        }
    })
}

/// The command line that asks the same branch: `options` the flags given
/// (name, value), in the command line's order.
fn continue_command(
    path: &str,
    vary: &(String, f64, f64),
    pairs: &[(String, f64)],
    options: &[(&str, Option<String>)],
) -> String {
    let mut c = format!(
        "pendula continue {path} --vary {}={}:{}",
        vary.0, vary.1, vary.2
    );
    if !pairs.is_empty() {
        c += &format!(" --set {}", values::text(pairs));
    }
    for (flag, v) in options {
        if let Some(v) = v {
            c += &format!(" {flag} {v}");
        }
    }
    c
}

/// The response near the resonances at numbers: the document of `pendula
/// response --format json`, and whether it is a coupled flow's (every fixed
/// point at each sample of the detuning).
#[pyfunction]
#[pyo3(signature = (model, resonances, vary, set=None, variant=None, amplitude_max=None, points=1000))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn response(
    py: Python<'_>,
    model: &Model,
    resonances: Vec<String>,
    vary: (String, f64, f64),
    set: Option<&Bound<'_, PyDict>>,
    variant: Option<String>,
    amplitude_max: Option<f64>,
    points: usize,
) -> PyResult<(String, bool)> {
    use pendula::analysis::response::ResponseRequest;
    let (name, from, to) = vary;
    let mut request = ResponseRequest {
        amplitude_max,
        points,
        ..ResponseRequest::new(HashMap::new(), (from, to))
    };
    let invalid = |e: AnalysisError, path: &str| match e {
        AnalysisError::Invalid { field, why } => option(
            match field {
                "sigmas" => "vary",
                f => f,
            },
            why,
        ),
        e => errors::analysis(path, e),
    };
    request.check().map_err(|e| invalid(e, &model.path))?;
    let variant = model.variant(variant.as_deref())?;
    let pairs = values::pairs(set)?;
    let m = model.inner.clone();
    let path = model.path.clone();
    symbolic(py, move || {
        let flow = match crate::model::flows(
            &path,
            &m,
            &variant,
            &resonances,
            pendula::solve::scales::Order::First,
        )? {
            (_, pendula::solve::scales::Flow::Single(s)) => *s,
            (_, pendula::solve::scales::Flow::Coupled(c)) => {
                if amplitude_max.is_some() {
                    return Err(option(
                        "amplitude_max",
                        "a coupled flow's fixed points are all found at each detuning: no amplitude range",
                    ));
                }
                let request = pendula::analysis::steady::SteadyRequest {
                    values: pairs.iter().cloned().collect(),
                    vary: name.clone(),
                    range: (from, to),
                    points,
                };
                let traced = pendula::analysis::steady::steady_states(&c, &request).map_err(
                    |e| match e {
                        AnalysisError::Invalid { field, why } => option(
                            match field {
                                "range" => "vary",
                                "values" => "set",
                                "flow" => "resonance",
                                f => f,
                            },
                            why,
                        ),
                        e => errors::analysis(&path, e),
                    },
                )?;
                if traced.failed > 0 {
                    return Err(errors::NumericError::new_err(format!(
                        "{} of the homotopy's paths failed: fixed points may be missing",
                        traced.failed
                    )));
                }
                let set_text = (!pairs.is_empty()).then(|| values::text(&pairs));
                let command = pendula::report::steady::command(
                    &path,
                    &resonances,
                    (&name, from, to),
                    set_text.as_deref(),
                    (variant != m.default_variant).then_some(variant.as_str()),
                    points,
                );
                let doc = pendula::report::steady::json(
                    command,
                    (&m.name, &variant),
                    &c,
                    &request,
                    &traced,
                );
                return Ok((pendula::report::json_text(&doc), true));
            }
        };
        let resonance = resonances[0].clone();
        let sigma = flow.detuning.detuning.clone();
        if name != sigma {
            return Err(option(
                "vary",
                format!("'{name}' is not the detuning: the resonance declares '{sigma}', vary it"),
            ));
        }
        let parameters = flow.parameters();
        request.values = values::fixed(&pairs, (&[], ""), &parameters)?;
        let traced = pendula::response(&flow, &request).map_err(|e| invalid(e, &path))?;
        let mut command = format!(
            "pendula response {path} --resonance \"{resonance}\" --vary {name}={from}:{to}"
        );
        if !pairs.is_empty() {
            command += &format!(" --set {}", values::text(&pairs));
        }
        if variant != m.default_variant {
            command += &format!(" --variant {variant}");
        }
        if let Some(a) = amplitude_max {
            command += &format!(" --amplitude-max {a}");
        }
        command += &format!(" --points {points}");
        let doc =
            pendula::report::response::json(command, (&m.name, &variant), &flow, &request, &traced);
        Ok((pendula::report::json_text(&doc), false))
    })
}

/// A branch of equilibria followed in one parameter: the document of
/// `pendula continue --equilibria --format json` (its points' coordinates,
/// eigenvalues, stability, tags and, at a Hopf point, the first Lyapunov
/// coefficient), and whether it got where it was asked.
#[pyfunction]
#[pyo3(signature = (model, vary, set=None, variant=None, initial=None, max_points=400, step=None, switch=None, progress=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn equilibria<'py>(
    py: Python<'py>,
    model: &Model,
    vary: (String, f64, f64),
    set: Option<&Bound<'py, PyDict>>,
    variant: Option<String>,
    initial: Option<&Bound<'py, PyAny>>,
    max_points: usize,
    step: Option<f64>,
    switch: Option<String>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, bool)> {
    use pendula::analysis::equilibria::{self as eq, EquilibriumRequest};
    let switch = match switch.as_deref() {
        None => None,
        Some(s @ ("BP" | "Hopf")) => Some(s.to_string()),
        Some("PD") => {
            return Err(option(
                "switch",
                "equilibria have no period doubling: switch='BP' follows the branch crossing at a branch point, switch='Hopf' the cycles born at a Hopf point",
            ));
        }
        Some(s) => {
            return Err(option(
                "switch",
                format!("'{s}' is neither 'BP' nor 'Hopf'"),
            ));
        }
    };
    let variant = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant)?;
    let path = model.path.clone();
    let failure = |e: AnalysisError| match e {
        AnalysisError::TimeDependent(located) => errors::lib(located),
        e @ AnalysisError::NoEquilibrium { .. } => option("initial", format!("{path}: {e}")),
        e @ AnalysisError::DegenerateHopf { .. } => option("switch", format!("{path}: {e}")),
        AnalysisError::Invalid { field, why } => option(field, why),
        e => errors::analysis(&path, e),
    };
    let problem = symbolic(py, || eq::equilibrium_problem(&d)).map_err(failure)?;
    let params = d.scaled.parameters.clone();
    let (name, from, to) = vary.clone();
    if !params.contains(&name) {
        return Err(option(
            "vary",
            format!(
                "'{name}' is not a parameter of {path} (parameters: {})",
                params.join(", ")
            ),
        ));
    }
    let pairs = values::pairs(set)?;
    let fixed = values::fixed(&pairs, (&[name.as_str()], "is varied by vary"), &params)?;
    let state = pendula::symbolic::names::state_names(&d.scaled.coordinates);
    let initial_text = crate::orbits::initial_text(initial)?;
    let request = EquilibriumRequest {
        start: start(initial, &state, &params)?,
        step,
        max_points,
        ..EquilibriumRequest::new(&name, (from, to), fixed.clone())
    };
    let (first, second, cycles) = watched(py, progress, |w| -> Result<_, AnalysisError> {
        let first = eq::equilibrium_continuation_watched(&problem, &request, w)?;
        let go = !w.interrupted();
        let second = match switch.as_deref() {
            Some("BP") if go => Some(eq::equilibria_crossing(&problem, &request, &first)?),
            _ => None,
        };
        let cycles = match switch.as_deref() {
            Some("Hopf") if go => Some(pendula::analysis::hopf_cycles::cycles_from_hopf(
                &problem, &request, &first,
            )?),
            _ => None,
        };
        Ok((first, second, cycles))
    })?
    .map_err(failure)?;
    if matches!(first.stop, eq::Stop::Interrupted { .. }) {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "pendula: the continuation was interrupted",
        ));
    }
    let mut branches = vec![first];
    if let Some(found) = second {
        branches.push(found.ok_or_else(|| {
            option(
                "switch",
                format!("no branch point was found on the branch from {name} = {from}: nothing to switch to"),
            )
        })?);
    }
    let cycles = match cycles {
        Some(found) => Some(found.ok_or_else(|| {
            option(
                "switch",
                format!("no Hopf point was found on the branch from {name} = {from}: no cycles to follow"),
            )
        })?),
        None => None,
    };
    let complete =
        branches.iter().all(|b| b.complete()) && cycles.as_ref().is_none_or(|(_, c)| c.complete());
    let command = continue_command(
        &model.path,
        &vary,
        &pairs,
        &[
            (
                "--variant",
                (variant != model.inner.default_variant).then(|| variant.clone()),
            ),
            ("--initial", initial_text),
            ("--max-points", Some(max_points.to_string())),
            ("--step", step.map(|h| h.to_string())),
        ],
    ) + switch
        .as_ref()
        .map_or(String::new(), |s| format!(" --switch {s}"))
        .as_str()
        + " --equilibria";
    // the cycles' document quotes the command that asks them: this one
    let cycles = cycles.map(|(request, branch)| {
        let h = pendula::report::continuation::header(
            &model.inner,
            &variant,
            &request,
            &state,
            command.clone(),
        );
        pendula::report::continuation::json(h, std::slice::from_ref(&branch))
    });
    let header = pendula::report::continuation::header_of(
        &model.inner,
        &variant,
        (&name, from, to),
        &fixed,
        "equilibria".into(),
        &state,
        command,
    );
    let doc = pendula::report::equilibria::json(header, &branches, cycles);
    Ok((pendula::report::json_text(&doc), complete))
}
