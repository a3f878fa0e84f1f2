//! `pendula stability`: the periodic orbit of the exact scaled equations by
//! shooting and its Floquet multipliers. A forced model's orbit has the
//! forcing period (or `--period`), started from the closed-form series
//! where the hierarchy solves; an autonomous model's period is an unknown
//! ([`crate::numeric::free`]): a limit cycle from `--initial`, a member of a
//! conservative family by `--amplitude`, `--energy` or `--period`.

use super::args::{Command, StabilityFormat};
use super::{emit, option_error, parameter_values, variant_of};
use crate::analysis::{Period, Start};
use crate::derive::{Derivation, Forcing, derive};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::NumericError;
use crate::numeric::free::{Condition, free_orbit, return_period};
use crate::report::stability::{Orbit, Stability};
use std::collections::HashMap;
use std::path::Path;

/// Dispatch `Command::Stability`.
pub(super) fn run(c: Command) -> Result<()> {
    let Command::Stability {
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
    } = c
    else {
        unreachable!("called for `pendula stability` only")
    };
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
        .map(|text| period_value(text, &d.scaled.parameters, &params))
        .transpose()?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let start = super::start::parse(initial.as_deref(), &state, &d.scaled.parameters)?;
    let amplitude = amplitude
        .as_deref()
        .map(|a| parse_amplitude(a, &d.scaled.coordinates))
        .transpose()?;
    let ctx = Context {
        model: &model,
        d: &d,
        params: &params,
        at: set.to_string(),
    };
    let doc = match d.forcing() {
        Forcing::Autonomous if period.is_none() || conservative(&m) => {
            let pick = Pick {
                amplitude,
                energy,
                period,
            };
            autonomous(&ctx, pick, period_guess, &start)?
        }
        forcing => {
            if amplitude.is_some() || energy.is_some() || period_guess.is_some() {
                let option = if amplitude.is_some() {
                    "--amplitude"
                } else if energy.is_some() {
                    "--energy"
                } else {
                    "--period-guess"
                };
                let why = match forcing {
                    Forcing::Autonomous => {
                        "with --period the orbit of a model that is not conservative is shot at that period"
                    }
                    _ => {
                        "the equations depend on time: their orbit's period is the forcing's (or --period)"
                    }
                };
                return Err(option_error(option, format!("{}: {why}", model.display())));
            }
            forced(&ctx, forcing, period, &start)?
        }
    };
    let text = match format {
        StabilityFormat::Json => crate::report::json_text(&doc),
        StabilityFormat::Text => doc.text(),
    };
    emit(&text, out.as_deref())
}

struct Context<'a> {
    model: &'a Path,
    d: &'a Derivation,
    params: &'a HashMap<String, f64>,
    at: String,
}

impl Context<'_> {
    fn numeric(&self, source: NumericError) -> Error {
        Error::Numeric {
            context: format!("{} at {}", self.model.display(), self.at),
            source,
        }
    }

    fn system(&self) -> Result<Box<dyn crate::compile::system::System>> {
        crate::compile::system::system_for(self.d, None, self.params)
            .map_err(|e| self.numeric(e.into()))
    }

    /// The document of an orbit: finite, with Liouville's integral.
    fn document(&self, orbit: Orbit<'_>) -> Result<Stability> {
        let finite = orbit.initial.iter().all(|x| x.is_finite())
            && orbit.period.is_finite()
            && orbit
                .multipliers
                .iter()
                .chain(orbit.trivial)
                .all(|z| z.re.is_finite() && z.im.is_finite());
        if !finite {
            return Err(self.numeric(NumericError::NotFinite(
                "the orbit or its Floquet multipliers are not finite".into(),
            )));
        }
        let mut sys = self.system()?;
        let liouville =
            crate::numeric::floquet::liouville(sys.as_mut(), orbit.period, orbit.initial)
                .map_err(|e| self.numeric(e.into()))?;
        Ok(Stability::new(
            self.d,
            self.params,
            &self.at,
            orbit,
            liouville,
        ))
    }
}

/// `--period`: a number or an expression of the parameters (`pi` allowed),
/// evaluated at the values given; it must be positive.
fn period_value(text: &str, names: &[String], params: &HashMap<String, f64>) -> Result<f64> {
    let crate::analysis::Period::Given(e) = super::chart::period(Some(text), names)? else {
        unreachable!("a period given is Period::Given")
    };
    let mut env = params.clone();
    env.insert("pi".into(), std::f64::consts::PI);
    match e.eval(&env) {
        Ok(p) => super::positive("--period", p),
        Err(err) => Err(option_error("--period", format!("'{text}': {err}"))),
    }
}

/// `NAME=A` with NAME a scaled coordinate: its index and A.
pub(super) fn parse_amplitude(text: &str, coordinates: &[String]) -> Result<(usize, f64)> {
    let bad = |m: String| option_error("--amplitude", m);
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| bad(format!("'{text}' is not NAME=A")))?;
    let k = coordinates
        .iter()
        .position(|c| c == name.trim())
        .ok_or_else(|| {
            bad(format!(
                "'{}' is not a coordinate of the scaled equations ({})",
                name.trim(),
                coordinates.join(", ")
            ))
        })?;
    match value.trim().parse::<f64>() {
        Ok(a) if a.is_finite() && a != 0.0 => Ok((k, a)),
        _ => Err(bad(format!(
            "'{}' is not a finite nonzero number",
            value.trim()
        ))),
    }
}

/// Conservative, as the model file says: no `[dissipation]` and no
/// `[[forces]]` (a force may do work; a potential may not).
pub(super) fn conservative(m: &Model) -> bool {
    m.dissipation.is_none() && m.forces.is_empty()
}

/// A forced orbit: the forcing period or `--period`, from `--initial` or the
/// series (see [`super::start::initial_state`]).
fn forced(
    ctx: &Context<'_>,
    forcing: Forcing,
    period: Option<f64>,
    start: &Start,
) -> Result<Stability> {
    let problem = super::start::problem(ctx.model, ctx.d)?;
    let (period, source) = match (period, forcing) {
        (Some(p), _) => (p, "given"),
        (None, Forcing::Periodic(p)) => (p, "forcing"),
        // a forcing period of the parameters, 2π/ω in physical variables
        (None, _) => match problem.period(&Period::Forcing, ctx.params) {
            Ok(p) => (p, "forcing"),
            Err(_) => {
                return Err(option_error(
                    "--period",
                    format!(
                        "the equations of {} are not periodic in {} with a period pendula can find: give the period of the orbit",
                        ctx.model.display(),
                        ctx.d.scaled.time
                    ),
                ));
            }
        },
    };
    let at = (ctx.model, ctx.d.scaled.time.as_str());
    let guess = super::start::initial_state(at, &problem, ctx.params, start, Some(period))?;
    let mut sys = ctx.system()?;
    let orbit = crate::numeric::floquet::floquet(sys.as_mut(), period, &guess)
        .map_err(|e| ctx.numeric(e.into()))?;
    ctx.document(Orbit {
        period,
        source,
        initial: &orbit.initial,
        multipliers: &orbit.multipliers,
        trivial: &[],
    })
}

/// How a member of a conservative family is picked (at most one is given).
struct Pick {
    amplitude: Option<(usize, f64)>,
    energy: Option<f64>,
    period: Option<f64>,
}

/// An autonomous orbit with its period found (or, for a conservative
/// family, given to pick the member).
fn autonomous(
    ctx: &Context<'_>,
    pick: Pick,
    period_guess: Option<f64>,
    start: &Start,
) -> Result<Stability> {
    let m = &ctx.d.model;
    let n = 2 * ctx.d.scaled.coordinates.len();
    let name = ctx.model.display();
    let cond = match (&pick, conservative(m)) {
        (
            Pick {
                amplitude: Some((coordinate, value)),
                ..
            },
            true,
        ) => Condition::Amplitude {
            coordinate: *coordinate,
            value: *value,
        },
        (
            Pick {
                energy: Some(value),
                ..
            },
            true,
        ) => Condition::Energy {
            coordinate: 0,
            value: *value,
        },
        (
            Pick {
                period: Some(period),
                ..
            },
            true,
        ) => Condition::Period {
            coordinate: 0,
            period: *period,
        },
        (
            Pick {
                amplitude: None,
                energy: None,
                ..
            },
            false,
        ) => Condition::Isolated { coordinate: 0 },
        (_, false) => {
            let option = if pick.amplitude.is_some() {
                "--amplitude"
            } else {
                "--energy"
            };
            return Err(option_error(
                option,
                format!(
                    "{name} is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family; give --initial near one (and --period-guess)"
                ),
            ));
        }
        (_, true) => {
            return Err(option_error(
                "--amplitude",
                format!(
                    "the equations of {name} are autonomous and conservative: their orbits come in families; pick one by --amplitude NAME=A (a turning point), --energy E or --period T"
                ),
            ));
        }
    };
    let mut energy = match cond {
        Condition::Energy { .. } => Some(
            crate::analysis::energy::Energy::new(ctx.d, ctx.params)
                .map_err(|e| option_error("--energy", e.to_string()))?,
        ),
        _ => None,
    };
    let mut sys = ctx.system()?;
    let initial = start
        .given(
            ctx.params,
            &crate::symbolic::names::state_names(&ctx.d.scaled.coordinates),
        )
        .map_err(|e| option_error("--initial", e.to_string()))?;
    let guess = match (initial, cond) {
        (Some(y), _) => y,
        (None, Condition::Amplitude { coordinate, value }) => {
            let mut y = vec![0.0; n];
            y[coordinate] = value;
            y
        }
        (None, Condition::Energy { coordinate, value }) => turning_point(
            &mut |y| energy.as_mut().expect("the energy").at(y).0,
            n,
            coordinate,
            value,
            &ctx.d.scaled.coordinates[coordinate],
        )?,
        (None, _) => {
            return Err(option_error(
                "--initial",
                format!(
                    "{name}: an isolated orbit (a limit cycle) needs a start near it: give --initial a,b,..."
                ),
            ));
        }
    };
    let period_guess = match (period_guess, cond) {
        (_, Condition::Period { period, .. }) => period,
        (Some(t), _) => t,
        (None, _) => {
            // the flow's return time from the start, on the scale of the
            // linearisation at rest
            let scale = crate::numeric::free::time_scale(sys.as_mut());
            let guessed = return_period(sys.as_mut(), &guess, 0, scale);
            guessed.ok_or_else(|| {
                option_error(
                    "--period-guess",
                    format!("{name}: the flow from the start does not come round within 50 times the equations' time scale: give --period-guess T"),
                )
            })?
        }
    };
    let mut energy_fn = energy.as_mut().map(|e| move |y: &[f64]| e.at(y));
    let energy_dyn: Option<crate::numeric::free::EnergyFn<'_>> = energy_fn
        .as_mut()
        .map(|f| f as &mut dyn FnMut(&[f64]) -> (f64, Vec<f64>));
    let orbit = free_orbit(sys.as_mut(), &guess, period_guess, cond, energy_dyn)
        .map_err(|e| ctx.numeric(e.into()))?;
    ctx.document(Orbit {
        period: orbit.period,
        source: if matches!(cond, Condition::Period { .. }) {
            "given"
        } else {
            "found"
        },
        initial: &orbit.initial,
        multipliers: &orbit.multipliers,
        trivial: &orbit.trivial,
    })
}

/// The state at rest but for coordinate k, where E(q e_k, 0) = `value`:
/// bracketed outwards from rest (E = 0 there), then bisected.
pub(super) fn turning_point(
    energy: &mut dyn FnMut(&[f64]) -> f64,
    n: usize,
    k: usize,
    value: f64,
    name: &str,
) -> Result<Vec<f64>> {
    let at = |energy: &mut dyn FnMut(&[f64]) -> f64, q: f64| {
        let mut y = vec![0.0; n];
        y[k] = q;
        energy(&y)
    };
    if value <= 0.0 {
        // rest a minimum (along q_k): no orbit below it; else the search,
        // which goes outwards from rest, cannot start there
        let message = if at(energy, 1e-3) > 0.0 && at(energy, -1e-3) > 0.0 {
            format!(
                "{value} is not above the energy at rest, 0 (the minimum of the potential there): no oscillation has it"
            )
        } else {
            format!(
                "{value} is not above the energy at rest, 0, where the search for a turning point starts: give --initial near the orbit"
            )
        };
        return Err(option_error("--energy", message));
    }
    // outwards in steps of 10 %: E must rise to the value before it falls
    // (past a maximum of the potential the motion does not turn back)
    let none = || {
        option_error(
            "--energy",
            format!(
                "no turning point of {name} has the energy {value} (the motion does not turn back)"
            ),
        )
    };
    let (mut lo, mut hi) = (0.0, 1e-3);
    while at(energy, hi) < value {
        let (e_lo, e_hi) = (at(energy, lo), at(energy, hi));
        if hi > 1e6 || !e_hi.is_finite() {
            return Err(none());
        }
        if e_hi < e_lo {
            // past a maximum: look for the value between, finely
            let step = (hi - lo) / 1000.0;
            let q = (1..=1000)
                .map(|i| lo + step * i as f64)
                .find(|q| at(energy, *q) >= value)
                .ok_or_else(none)?;
            (lo, hi) = (q - step, q);
            break;
        }
        (lo, hi) = (hi, 1.1 * hi);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if at(energy, mid) < value {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut y = vec![0.0; n];
    y[k] = 0.5 * (lo + hi);
    Ok(y)
}
