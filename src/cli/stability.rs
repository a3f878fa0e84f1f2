//! `pendula stability`: the periodic orbit of the exact scaled equations by
//! shooting and its Floquet multipliers. A forced model's orbit has the
//! forcing period (or `--period`), started from the closed-form series
//! where the hierarchy solves; an autonomous model's period is an unknown
//! ([`crate::numeric::free`]): a limit cycle from `--initial`, a member of a
//! conservative family by `--amplitude` or `--period`.

use super::args::{Command, Numbers, StabilityFormat};
use super::start::series_initial_state;
use super::{emit, option_error, parameter_values, variant_of};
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
        period_guess,
        initial,
        format,
        out,
    } = c
    else {
        unreachable!("called for `pendula stability` only")
    };
    if let Some(p) = period_guess.filter(|p| !(p.is_finite() && *p > 0.0)) {
        return Err(option_error(
            "--period-guess",
            format!("must be a positive number, got {p}"),
        ));
    }
    if amplitude.is_some() && period.is_some() {
        return Err(option_error(
            "--amplitude",
            "give --amplitude or --period, not both: each picks one member of a family",
        ));
    }
    let m = Model::load(&model)?;
    let variant = variant_of(&m, variant.as_deref())?;
    let d = derive(&m, &variant, crate::export::BUNDLED_ORDER)?;
    let params = parameter_values(&set, &d.scaled.parameters, &d.scaled.large_parameter, true)?;
    let period = period
        .as_deref()
        .map(|text| period_value(text, &d.scaled.parameters, &params))
        .transpose()?;
    let n = d.scaled.coordinates.len();
    if let Some(y) = initial.as_ref().filter(|y| y.0.len() != 2 * n) {
        return Err(option_error(
            "--initial",
            format!(
                "{} values given, the state has {} ({})",
                y.0.len(),
                2 * n,
                crate::symbolic::names::state_names(&d.scaled.coordinates).join(", ")
            ),
        ));
    }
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
            autonomous(&ctx, amplitude, period, period_guess, initial.as_ref())?
        }
        forcing => {
            if amplitude.is_some() || period_guess.is_some() {
                let option = if amplitude.is_some() {
                    "--amplitude"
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
            forced(&ctx, forcing, period, initial.as_ref())?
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
        Ok(p) if p.is_finite() && p > 0.0 => Ok(p),
        Ok(p) => Err(option_error(
            "--period",
            format!("must be a positive number, got {p}"),
        )),
        Err(err) => Err(option_error("--period", format!("'{text}': {err}"))),
    }
}

/// `NAME=A` with NAME a scaled coordinate: its index and A.
fn parse_amplitude(text: &str, coordinates: &[String]) -> Result<(usize, f64)> {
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
fn conservative(m: &Model) -> bool {
    m.dissipation.is_none() && m.forces.is_empty()
}

/// A forced orbit: the forcing period or `--period`, from `--initial` or the series.
fn forced(
    ctx: &Context<'_>,
    forcing: Forcing,
    period: Option<f64>,
    initial: Option<&Numbers>,
) -> Result<Stability> {
    let (period, source) = match (period, forcing) {
        (Some(p), _) => (p, "given"),
        (None, Forcing::Periodic(p)) => (p, "forcing"),
        (None, _) => {
            return Err(option_error(
                "--period",
                format!(
                    "the equations of {} are not periodic in {} with a period pendula can find: give the period of the orbit",
                    ctx.model.display(),
                    ctx.d.scaled.time
                ),
            ));
        }
    };
    let guess = match initial {
        Some(y) => y.0.clone(),
        None => series_initial_state(ctx.model, ctx.d, ctx.params)?
            .unwrap_or_else(|| vec![0.0; 2 * ctx.d.scaled.coordinates.len()]),
    };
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

/// An autonomous orbit with its period found (or, for a conservative
/// family, given to pick the member).
fn autonomous(
    ctx: &Context<'_>,
    amplitude: Option<(usize, f64)>,
    period: Option<f64>,
    period_guess: Option<f64>,
    initial: Option<&Numbers>,
) -> Result<Stability> {
    let m = &ctx.d.model;
    let n = 2 * ctx.d.scaled.coordinates.len();
    let name = ctx.model.display();
    let cond = match (amplitude, period, conservative(m)) {
        (Some((coordinate, value)), None, true) => Condition::Amplitude { coordinate, value },
        (None, Some(period), true) => Condition::Period {
            coordinate: 0,
            period,
        },
        (Some(_), _, false) => {
            return Err(option_error(
                "--amplitude",
                format!(
                    "{name} is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family; give --initial near one (and --period-guess)"
                ),
            ));
        }
        (None, None, true) => {
            return Err(option_error(
                "--amplitude",
                format!(
                    "the equations of {name} are autonomous and conservative: their orbits come in families; pick one by --amplitude NAME=A (a turning point) or --period T"
                ),
            ));
        }
        (None, _, false) => Condition::Isolated { coordinate: 0 },
        (Some(_), Some(_), true) => unreachable!("--amplitude with --period is refused first"),
    };
    let mut sys = ctx.system()?;
    let guess = match (initial, cond) {
        (Some(y), _) => y.0.clone(),
        (None, Condition::Amplitude { coordinate, value }) => {
            let mut y = vec![0.0; n];
            y[coordinate] = value;
            y
        }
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
            let scale = time_scale(sys.as_mut());
            let guessed = return_period(sys.as_mut(), &guess, 0, scale);
            guessed.ok_or_else(|| {
                option_error(
                    "--period-guess",
                    format!("{name}: the flow from the start does not come round within 50 times the equations' time scale: give --period-guess T"),
                )
            })?
        }
    };
    let orbit =
        free_orbit(sys.as_mut(), &guess, period_guess, cond).map_err(|e| ctx.numeric(e.into()))?;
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

/// The time scale of the equations: 2π over their lowest frequency
/// linearised at rest, when rest is an equilibrium and they oscillate there;
/// else 2π over the linearisation's spectral radius; else 2π.
fn time_scale(sys: &mut dyn crate::compile::system::System) -> f64 {
    let n = sys.dim();
    let rest = vec![0.0; n];
    let mut f = vec![0.0; n];
    sys.rhs(0.0, &rest, &mut f);
    let tau = 2.0 * std::f64::consts::PI;
    if f.iter().any(|v| v.abs() > 1e-9) {
        return tau;
    }
    let mut jac = vec![0.0; n * n];
    sys.jacobian(0.0, &rest, &mut jac);
    let eig = nalgebra::DMatrix::from_row_slice(n, n, &jac).complex_eigenvalues();
    let lowest = eig
        .iter()
        .map(|z| z.im.abs())
        .filter(|w| *w > 1e-9)
        .min_by(f64::total_cmp);
    let radius = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    match lowest {
        Some(w) => tau / w,
        None if radius > 1e-9 => tau / radius,
        None => tau,
    }
}
