//! One periodic orbit of a model at parameter values and its Floquet
//! multipliers: the question `pendula stability` asks.
//!
//! The orbit's kind ([`OrbitKind`]) decides the unknowns:
//! - forced: y₀ with Φ_T(y₀) = y₀, T the forcing's period (or the one
//!   given), Newton from the request's start (the closed-form series by
//!   default);
//! - a limit cycle: (y₀, T) with the phase q̇₀(0) = 0, from a start near it;
//! - a member of a conservative family: (y₀, T) with the member's condition
//!   ([`Member`]), from its turning point unless a start is given.
//!
//! The result carries Liouville's exp ∮ tr ∂f/∂y along the orbit, which
//! equals the product of all the multipliers: a check of the monodromy.

use super::family::{Given, Member, OrbitKind, PickError, turning_point};
use super::orbit::{OrbitProblem, Period, Start};
use super::{AnalysisError, StartError};
use crate::derive::Derivation;
use crate::numeric::free_period::Condition;
use nalgebra::Complex;
use std::collections::HashMap;

/// The orbit asked for: parameter values, how it is picked and where
/// Newton starts.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityRequest {
    /// Every parameter's value.
    pub values: HashMap<String, f64>,
    /// The member of a conservative family, or the period of a forced orbit
    /// (or of a model that is not conservative, shot at it).
    pub member: Option<Member>,
    /// A guess of an autonomous orbit's period (default: the flow's return
    /// time from the start).
    pub period_guess: Option<f64>,
    /// Where Newton starts.
    pub start: Start,
}

impl StabilityRequest {
    /// The orbit at `values`: no member picked, no period guess, from the
    /// series.
    pub fn new(values: HashMap<String, f64>) -> StabilityRequest {
        StabilityRequest {
            values,
            member: None,
            period_guess: None,
            start: Start::Series,
        }
    }
}

impl StabilityRequest {
    /// Whether the request picks an orbit of a model of `kind`: the checks
    /// [`stability`] makes before any work.
    pub fn check(&self, kind: OrbitKind) -> Result<(), PickError> {
        self.plan(kind).map(|_| ())
    }

    /// The free orbit's condition, or `None` for an orbit of a fixed
    /// period (forced, or shot at the period given).
    fn plan(&self, kind: OrbitKind) -> Result<Option<Condition>, PickError> {
        let fixed = matches!(
            (kind, self.member),
            (OrbitKind::Forced, Some(Member::Period(_)) | None)
                | (OrbitKind::LimitCycle, Some(Member::Period(_)))
        );
        if fixed {
            return match self.period_guess {
                Some(_) if kind == OrbitKind::Forced => Err(PickError::Forced(Given::PeriodGuess)),
                Some(_) => Err(PickError::GuessWithPeriod),
                None => Ok(None),
            };
        }
        match (kind, self.member) {
            (OrbitKind::Forced, Some(m)) => Err(PickError::Forced(Given::of(&m))),
            (OrbitKind::LimitCycle, Some(m)) => Err(PickError::NotConservative(Given::of(&m))),
            (OrbitKind::Conservative, None) => Err(PickError::Unpicked),
            (OrbitKind::Conservative, Some(m)) => condition(m, 0).map(Some),
            _ => Ok(Some(Condition::Isolated { coordinate: 0 })),
        }
    }
}

/// Where an orbit's period comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeriodSource {
    /// The equations' forcing.
    Forcing,
    /// The request.
    Given,
    /// An unknown of the shooting (an autonomous orbit).
    Found,
}

impl PeriodSource {
    /// `forcing`, `given` or `found`.
    pub fn as_str(self) -> &'static str {
        match self {
            PeriodSource::Forcing => "forcing",
            PeriodSource::Given => "given",
            PeriodSource::Found => "found",
        }
    }
}

/// A periodic orbit with its multipliers.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicOrbit {
    /// The period.
    pub period: f64,
    /// Where the period comes from.
    pub source: PeriodSource,
    /// The state at time 0: coordinates, then velocities.
    pub initial: Vec<f64>,
    /// The multipliers that decide stability, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// The multipliers equal to 1 whatever the orbit (one for an autonomous
    /// orbit, two for a member of a conservative family).
    pub trivial: Vec<Complex<f64>>,
    /// Liouville's exp ∮ tr ∂f/∂y dτ: the product of all the multipliers.
    pub liouville: f64,
}

impl PeriodicOrbit {
    /// No multiplier outside the unit circle (to 1e-6), the trivial ones
    /// left out.
    pub fn stable(&self) -> bool {
        self.multipliers.iter().all(|z| z.norm() <= 1.0 + 1e-6)
    }
}

/// The orbit `request` asks for of `d`'s exact equations (`problem` built
/// from `d`; Symbolica, on this thread, for a member by its energy only).
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::analysis::{OrbitProblem, StabilityRequest, stability, family::Member};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/simple_pendulum.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let d = pendula::derive(&m, &m.default_variant, 1).unwrap();
/// let problem = OrbitProblem::new(&d).unwrap();
/// let mut request = StabilityRequest::new([("mu".to_string(), 10.0)].into());
/// request.member = Some(Member::Amplitude { coordinate: 0, value: 1.0 });
/// let orbit = stability(&d, &problem, &request).unwrap();
/// // q'' = −μ sin(q/μ), amplitude 1 = μ θ₀ with θ₀ = 0.1: T = 4 K(sin(θ₀/2))
/// // (K the complete elliptic integral), 2π (1 + θ₀²/16 + 11 θ₀⁴/3072) to O(θ₀⁶)
/// let theta: f64 = 0.1;
/// let t = std::f64::consts::TAU * (1.0 + theta.powi(2) / 16.0 + 11.0 * theta.powi(4) / 3072.0);
/// assert!((orbit.period - t).abs() < 1e-7 * t);
/// assert!(orbit.stable() && (orbit.liouville - 1.0).abs() < 1e-8);
/// ```
pub fn stability(
    d: &Derivation,
    problem: &OrbitProblem,
    request: &StabilityRequest,
) -> Result<PeriodicOrbit, AnalysisError> {
    let guess = request.period_guess;
    let Some(cond) = request.plan(OrbitKind::of(d))? else {
        return forced(problem, request);
    };
    let mut energy = match cond {
        Condition::Energy { .. } => Some(super::energy::Energy::new(d, &request.values)?),
        _ => None,
    };
    let p = problem.param_vector(&request.values)?;
    let mut at = energy.as_mut().map(|e| move |y: &[f64]| e.at(y));
    let energy_fn = at
        .as_mut()
        .map(|f| f as &mut dyn FnMut(&[f64]) -> (f64, Vec<f64>));
    let given = request.start.given(&request.values, &problem.state)?;
    let o = free_orbit(problem, &p, given, (cond, guess), energy_fn)?;
    let source = match cond {
        Condition::Period { .. } => PeriodSource::Given,
        _ => PeriodSource::Found,
    };
    finish(
        problem,
        &p,
        (o.period, source),
        o.initial,
        (o.multipliers, o.trivial),
    )
}

/// The shooting condition of a conservative family's member, the phase on
/// coordinate k.
pub(super) fn condition(member: Member, k: usize) -> Result<Condition, PickError> {
    Ok(match member {
        Member::Amplitude { coordinate, value } => Condition::Amplitude { coordinate, value },
        Member::Energy(value) if !value.is_finite() => return Err(PickError::NotFinite(value)),
        Member::Energy(value) => Condition::Energy {
            coordinate: k,
            value,
        },
        Member::Period(period) => Condition::Period {
            coordinate: k,
            period,
        },
    })
}

/// A forced orbit (or one shot at a given period): the forcing's period or
/// the member's, Newton from the request's start.
fn forced(
    problem: &OrbitProblem,
    request: &StabilityRequest,
) -> Result<PeriodicOrbit, AnalysisError> {
    let values = &request.values;
    let (period, source) = match request.member {
        Some(Member::Period(t)) => (t, PeriodSource::Given),
        _ => match problem.period(&Period::Forcing, values) {
            Ok(t) => (t, PeriodSource::Forcing),
            Err(_) => {
                return Err(PickError::NoPeriod {
                    time: problem.time.clone(),
                }
                .into());
            }
        },
    };
    let p = problem.param_vector(values)?;
    let guess = problem.guess(&request.start, &p, period)?;
    StartError::finite(&problem.time, &guess)?;
    let o = problem.orbit(&p, period, &guess, Default::default())?;
    finish(
        problem,
        &p,
        (period, source),
        o.initial,
        (o.multipliers, vec![]),
    )
}

/// An autonomous orbit under `cond` from `given` (else the condition's own
/// start: the turning point of an amplitude or an energy), its period guess
/// the given one (else the flow's return time from the start).
pub(super) fn free_orbit(
    problem: &OrbitProblem,
    p: &[f64],
    given: Option<Vec<f64>>,
    (cond, period_guess): (Condition, Option<f64>),
    mut energy: Option<crate::numeric::free_period::EnergyFn<'_>>,
) -> Result<crate::numeric::free_period::FreeOrbit, AnalysisError> {
    let n = problem.state.len();
    let mut sys = problem.system(p);
    let guess = match (given, cond) {
        (Some(y), _) => y,
        (None, Condition::Amplitude { coordinate, value }) => {
            let mut y = vec![0.0; n];
            y[coordinate] = value;
            y
        }
        (None, Condition::Energy { coordinate, value }) => {
            let e = energy.as_mut().expect("an energy for an energy's member");
            let name = &problem.state[coordinate];
            turning_point(&mut |y| e(y).0, (n, coordinate), value, name)?
        }
        (None, _) => return Err(PickError::NoStart.into()),
    };
    let coordinate = match cond {
        Condition::Isolated { coordinate }
        | Condition::Amplitude { coordinate, .. }
        | Condition::Period { coordinate, .. }
        | Condition::Energy { coordinate, .. } => coordinate,
    };
    let period_guess = match (period_guess, cond) {
        (_, Condition::Period { period, .. }) => period,
        (Some(t), _) => t,
        (None, _) => {
            // the flow's return time, on the scale of the linearisation at rest
            let scale = crate::numeric::free_period::time_scale(sys.as_mut());
            crate::numeric::free_period::return_period(sys.as_mut(), &guess, coordinate, scale)
                .ok_or(PickError::NoReturn)?
        }
    };
    crate::numeric::free_period::free_orbit(sys.as_mut(), &guess, period_guess, cond, energy)
        .map_err(|e| crate::numeric::NumericError::from(e).into())
}

/// The orbit found, finite, with Liouville's integral along it.
fn finish(
    problem: &OrbitProblem,
    p: &[f64],
    (period, source): (f64, PeriodSource),
    initial: Vec<f64>,
    (multipliers, trivial): (Vec<Complex<f64>>, Vec<Complex<f64>>),
) -> Result<PeriodicOrbit, AnalysisError> {
    let finite = initial.iter().all(|x| x.is_finite())
        && period.is_finite()
        && multipliers
            .iter()
            .chain(&trivial)
            .all(|z| z.re.is_finite() && z.im.is_finite());
    if !finite {
        return Err(crate::numeric::NumericError::NotFinite(
            "the orbit or its Floquet multipliers are not finite".into(),
        )
        .into());
    }
    let mut sys = problem.system(p);
    let liouville = crate::numeric::floquet::liouville(sys.as_mut(), period, &initial)
        .map_err(crate::numeric::NumericError::from)?;
    Ok(PeriodicOrbit {
        period,
        source,
        initial,
        multipliers,
        trivial,
        liouville,
    })
}
