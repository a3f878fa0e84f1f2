//! `pendula stability`: the periodic orbit of the exact scaled equations by
//! shooting and its Floquet multipliers. A forced model's orbit has the
//! forcing period (or `--period`), started from the closed-form series
//! where the hierarchy solves; an autonomous model's period is an unknown
//! ([`crate::analysis::stability`]): a limit cycle from `--initial`, a member of a
//! conservative family by `--amplitude`, `--energy` or `--period`.

use super::args::StabilityFormat;
use super::{emit, option_error, parameter_values, variant_of};
use crate::analysis::family::Given;
use crate::analysis::{AnalysisError, Member, OrbitKind, PickError, StabilityRequest, Start};
use crate::derive::{Derivation, derive};
use crate::error::{Error, Result};
use crate::report::stability::Stability;
use std::path::Path;

/// Dispatch `Command::Stability`.
pub(super) fn run(a: super::args::StabilityArgs) -> Result<()> {
    let super::args::StabilityArgs {
        model,
        set,
        variant,
        period,
        amplitude,
        energy,
        period_guess,
        initial,
        format,
        out,
    } = a;
    period_guess
        .map(|p| super::positive("--period-guess", p))
        .transpose()?;
    let picks = [amplitude.is_some(), energy.is_some(), period.is_some()];
    if picks.iter().filter(|p| **p).count() > 1 {
        return Err(option_error(
            if amplitude.is_some() {
                "--amplitude"
            } else {
                "--energy"
            },
            "give one of --amplitude, --energy and --period: each picks one member of a family",
        ));
    }
    if let Some(e) = energy.filter(|e| !e.is_finite()) {
        return Err(option_error(
            "--energy",
            format!("must be a finite number, got {e}"),
        ));
    }
    let m = super::load_model(&model)?;
    let variant = variant_of(&m, variant.as_deref())?;
    let d = derive(&m, &variant, crate::export::BUNDLED_ORDER)?;
    let params = parameter_values(&set, &d.scaled.parameters, &d.scaled.large_parameter, true)?;
    let period = period
        .as_deref()
        .map(|text| super::values::period_value(text, &d.scaled.parameters, &params))
        .transpose()?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let start = super::start::parse(initial.as_deref(), &state, &d.scaled.parameters)?;
    let amplitude = amplitude
        .as_deref()
        .map(|a| super::values::parse_amplitude(a, &d.scaled.coordinates))
        .transpose()?;
    let member = match (amplitude, energy, period) {
        (Some((coordinate, value)), _, _) => Some(Member::Amplitude { coordinate, value }),
        (_, Some(e), _) => Some(Member::Energy(e)),
        (_, _, Some(t)) => Some(Member::Period(t)),
        _ => None,
    };
    let request = StabilityRequest {
        values: params,
        member,
        period_guess,
        start,
    };
    let at = set.to_string();
    let kind = OrbitKind::of(&d);
    let fail = |e: AnalysisError| stability_error((&model, &at), &d, e);
    request.check(kind).map_err(|e| fail(e.into()))?;
    let problem = super::start::problem(&model, &d)?;
    if request.start == Start::Series && kind != OrbitKind::Conservative {
        super::start::warn_resonances(&model, &problem, &request.values)?;
    }
    let orbit = crate::analysis::stability(&d, &problem, &request).map_err(fail)?;
    let doc = Stability::new(&d, &request.values, &at, &orbit);
    let text = match format {
        StabilityFormat::Json => crate::report::json_text(&doc),
        StabilityFormat::Text => doc.text(),
    };
    emit(&text, out.as_deref())
}

/// A failure of the library's stability, worded for the command line: the
/// option it concerns, the model file.
fn stability_error((model, at): (&Path, &str), d: &Derivation, e: AnalysisError) -> Error {
    let name = model.display();
    let pick = match e {
        AnalysisError::Pick(p) => p,
        AnalysisError::Start(_) | AnalysisError::InitialLength { .. } => {
            return option_error("--initial", e.to_string());
        }
        AnalysisError::Energy(m) => return option_error("--energy", m.to_string()),
        AnalysisError::Numeric(source) => {
            return Error::Numeric {
                context: format!("{name} at {at}"),
                source,
            };
        }
        e => return super::errors::analysis_error(model, e),
    };
    let flag = |g: Given| match g {
        Given::Amplitude => "--amplitude",
        Given::Energy => "--energy",
        Given::Period => "--period",
        Given::PeriodGuess => "--period-guess",
    };
    match pick {
        PickError::Forced(g) => option_error(
            flag(g),
            format!(
                "{name}: the equations depend on time: their orbit's period is the forcing's (or --period)"
            ),
        ),
        PickError::GuessWithPeriod => option_error(
            "--period-guess",
            format!(
                "{name}: with --period the orbit of a model that is not conservative is shot at that period"
            ),
        ),
        PickError::NotConservative(g) => option_error(
            flag(g),
            format!(
                "{name} is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family; give --initial near one (and --period-guess)"
            ),
        ),
        PickError::Unpicked => option_error(
            "--amplitude",
            format!(
                "the equations of {name} are autonomous and conservative: their orbits come in families; pick one by --amplitude NAME=A (a turning point), --energy E or --period T"
            ),
        ),
        PickError::NoPeriod { .. } => option_error(
            "--period",
            format!(
                "the equations of {name} are not periodic in {} with a period pendula can find: give the period of the orbit",
                d.scaled.time
            ),
        ),
        PickError::NoStart => option_error(
            "--initial",
            format!(
                "{name}: an isolated orbit (a limit cycle) needs a start near it: give --initial a,b,..."
            ),
        ),
        PickError::NoReturn => option_error(
            "--period-guess",
            format!(
                "{name}: the flow from the start does not come round within 50 times the equations' time scale: give --period-guess T"
            ),
        ),
        p => super::errors::energy_error(p),
    }
}
