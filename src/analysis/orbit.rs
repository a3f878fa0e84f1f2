//! The periodic orbit of a model at parameter values: the period (the
//! forcing's, or an expression of the parameters), a start (the closed-form
//! series, rest, or a given state), Newton shooting and the Floquet
//! multipliers.
//!
//! [`OrbitProblem::new`] does the symbolic work once (the system in the form
//! threads can run, the closed-form start compiled); [`OrbitProblem::orbit`]
//! needs no Symbolica. Where the hierarchy meets an operator with periodic
//! coefficients and the model names no `[solve] parametric`, the series
//! start is its leading order computed numerically: the periodic orbit of
//! the O(1) equations q'' = a₀(q, q', τ) by shooting from rest (they are
//! linear block by block, so Newton converges in a step or two).

pub use super::plan::{Denominator, PortableForcing, PortableProblem, PortableSeries};
use super::{AnalysisError, IncompleteError, PeriodError, StartError};
use crate::compile::native::Compiled;
use crate::compile::portable::CompiledModel;
use crate::compile::system::{Native, System};
use crate::derive::Derivation;
use crate::expr::Expr;
use crate::numeric::floquet::{FloquetOrbit, Limits, floquet_within};
use std::collections::HashMap;

/// Where Newton starts.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// The closed-form series at τ = 0 (its numeric leading order where the
    /// hierarchy meets a Hill operator); rest where there is none.
    Series,
    /// The state at rest, all zero.
    Zero,
    /// A given state: coordinates, then velocities.
    State(Vec<f64>),
    /// A state given as expressions of the parameters (`pi` allowed), e.g.
    /// `[0, 1/(Omega^2 - 1)]`, evaluated at each value set.
    Expressions(Vec<Expr>),
}

impl Start {
    /// The state this start gives without a series, at `values` (the
    /// parameters by name): `None` for [`Start::Series`]; rest; the state;
    /// the expressions evaluated (`pi` allowed). `state` names the state.
    pub fn given(
        &self,
        values: &HashMap<String, f64>,
        state: &[String],
    ) -> Result<Option<Vec<f64>>, AnalysisError> {
        let n = state.len();
        let length = |given: usize, y: Vec<f64>| match given == n {
            true => Ok(Some(y)),
            false => Err(AnalysisError::InitialLength {
                expected: n,
                state: state.join(", "),
                given,
            }),
        };
        match self {
            Start::Series => Ok(None),
            Start::Zero => Ok(Some(vec![0.0; n])),
            Start::State(y) => length(y.len(), y.clone()),
            Start::Expressions(es) => {
                let env = with_pi(values);
                let y = es
                    .iter()
                    .map(|e| {
                        e.eval(&env).map_err(|why| StartError::Unevaluable {
                            entry: e.to_string(),
                            why,
                        })
                    })
                    .collect::<Result<Vec<f64>, _>>()?;
                length(es.len(), y)
            }
        }
    }
}

/// `values` with `pi`: the environment of an expression of the parameters.
pub fn with_pi(values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let mut env = values.clone();
    env.insert("pi".into(), std::f64::consts::PI);
    env
}

/// The period of the orbit.
#[derive(Clone, Debug, PartialEq)]
pub enum Period {
    /// 2π/ν, ν the forcing's frequency: a number, or an expression of the
    /// parameters evaluated at each value set.
    Forcing,
    /// An expression of the parameters (`pi` allowed), e.g. `2*pi/w`.
    Given(Expr),
}

enum Rhs {
    Native(&'static Compiled),
    Portable(CompiledModel),
}

enum SeriesStart {
    Native(crate::compile::native::TimeFn),
    Portable(CompiledModel),
    /// The O(1) equations, shot from rest.
    Leading(CompiledModel),
}

/// A model's orbit problem, ready for any number of threads.
///
/// ```
/// use pendula::analysis::{OrbitProblem, Period, SURVEY, Start};
/// use std::collections::HashMap;
/// let m = pendula::Model::load("derivations/elliptic_pendulum.toml".as_ref()).unwrap();
/// let problem = OrbitProblem::new(&pendula::derive(&m, "exact", 0).unwrap()).unwrap();
/// let values: HashMap<String, f64> =
///     [("Omega", 0.5), ("nu", 1.0), ("mu", 5.0)].map(|(k, v)| (k.to_string(), v)).into();
/// let p = problem.param_vector(&values).unwrap();
/// let period = problem.period(&Period::Forcing, &values).unwrap();
/// let guess = problem.guess(&Start::Series, &p, period).unwrap();
/// let orbit = problem.orbit(&p, period, &guess, SURVEY).unwrap();
/// // in the first parametric tongue: a real multiplier beyond -1, and det M = 1
/// let (a, b) = (orbit.multipliers[0], orbit.multipliers[1]);
/// assert!(a.re < -1.0 && a.im.abs() < 1e-9 && ((a * b).re - 1.0).abs() < 1e-6);
/// ```
pub struct OrbitProblem {
    /// The time symbol.
    pub time: String,
    /// State names: coordinates, then velocities.
    pub state: Vec<String>,
    /// The parameters of the equations, in the order systems take them.
    pub params: Vec<String>,
    rhs: Rhs,
    series: Option<SeriesStart>,
    /// The forcing period when it is a number, else the forcing's frequency.
    forcing: Result<f64, Option<Expr>>,
    /// The series' resonant denominators, parsed.
    resonances: Vec<(Denominator, Expr)>,
}

/// An orbit found.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// Its period.
    pub period: f64,
    /// Where Newton started.
    pub guess: Vec<f64>,
    /// The orbit and its multipliers.
    pub floquet: FloquetOrbit,
}

impl OrbitProblem {
    /// Build the problem of a derivation's exact equations: the generated
    /// module where it is current, else the portable form; the closed form
    /// as `solve` gives it (the model's `[solve] parametric` for a Hill
    /// operator), else the O(1) equations' orbit as the series start. The
    /// same problem as [`OrbitProblem::from_portable`] of
    /// [`PortableProblem::of`].
    pub fn new(d: &Derivation) -> Result<OrbitProblem, AnalysisError> {
        OrbitProblem::from_portable(&PortableProblem::of(d)?)
    }

    /// The problem of a portable description, without Symbolica: the
    /// generated module of its model, variant and model-file hash where this
    /// binary holds one, else its portable forms compiled.
    pub fn from_portable(p: &PortableProblem) -> Result<OrbitProblem, AnalysisError> {
        let native = p.native();
        let rhs = match (native, &p.rhs) {
            (Some(c), _) => Rhs::Native(c),
            (None, Some(m)) => Rhs::Portable(m.compile()?),
            (None, None) => {
                return Err(IncompleteError::NoRhs {
                    model: p.model.clone(),
                    variant: p.variant.clone(),
                }
                .into());
            }
        };
        let series = match (native.and_then(|c| c.solution), &p.series) {
            (Some((_, f)), _) => Some(SeriesStart::Native(f)),
            (None, Some(PortableSeries::Closed(m))) => Some(SeriesStart::Portable(m.compile()?)),
            (None, Some(PortableSeries::Leading(m))) => Some(SeriesStart::Leading(m.compile()?)),
            (None, None) => None,
        };
        let forcing = match &p.forcing {
            PortableForcing::Period(t) => Ok(*t),
            PortableForcing::Rate(text) => Err(crate::expr::parse(&format!("2*pi/({text})")).ok()),
            PortableForcing::None => Err(None),
        };
        let mut resonances = Vec::new();
        for r in &p.resonances {
            let e =
                crate::expr::parse(&r.denominator).map_err(|e| IncompleteError::Denominator {
                    denominator: r.denominator.clone(),
                    why: e.message,
                })?;
            resonances.push((r.clone(), e));
        }
        Ok(OrbitProblem {
            time: p.time.clone(),
            state: p.state.clone(),
            params: p.params.clone(),
            rhs,
            series,
            forcing,
            resonances,
        })
    }

    /// Check values against every resonance of the series, as
    /// [`crate::solve::PeriodicSolution::check_parameters`] does: an error
    /// where a denominator vanishes (|Dₙ| ≤ 1e-9 (1 + n²)), a warning for
    /// each within 5 % of vanishing (|Dₙ| < 0.05 (1 + n²)).
    pub fn check_resonances(
        &self,
        values: &HashMap<String, f64>,
    ) -> Result<Vec<String>, crate::solve::PerturbationError> {
        let text = {
            let mut v: Vec<String> = values.iter().map(|(k, x)| format!("{k}={x}")).collect();
            v.sort();
            v.join(", ")
        };
        let mut warnings = Vec::new();
        for (r, e) in &self.resonances {
            let d = e.eval(values).unwrap_or(f64::NAN);
            let scale = 1.0 + (r.harmonic as f64).powi(2);
            if d.abs() <= 1e-9 * scale {
                return Err(crate::solve::PerturbationError::Resonant {
                    values: text,
                    denominator: r.denominator.clone(),
                    harmonic: r.harmonic,
                    order: r.order,
                });
            }
            if d.abs() < 0.05 * scale {
                warnings.push(format!(
                    "near the resonance {} = 0 (harmonic {}, order {}): it is {d:.3e} at {text}",
                    r.denominator, r.harmonic, r.order
                ));
            }
        }
        Ok(warnings)
    }

    /// The parameter vector of `values` in [`Self::params`] order.
    pub fn param_vector(&self, values: &HashMap<String, f64>) -> Result<Vec<f64>, AnalysisError> {
        Ok(crate::compile::evaluate::values_in_order(
            &self.params,
            values,
        )?)
    }

    /// The system at `values` (no Symbolica; `Send`).
    pub fn system(&self, p: &[f64]) -> Box<dyn System + Send> {
        match &self.rhs {
            Rhs::Native(c) => Box::new(Native {
                compiled: c,
                params: p.to_vec(),
            }),
            Rhs::Portable(m) => Box::new(m.system(p)),
        }
    }

    /// The period at `values`.
    pub fn period(
        &self,
        period: &Period,
        values: &HashMap<String, f64>,
    ) -> Result<f64, AnalysisError> {
        let expr = match (period, &self.forcing) {
            (Period::Given(e), _) => e,
            (Period::Forcing, Ok(p)) => return Ok(*p),
            (Period::Forcing, Err(Some(e))) => e,
            (Period::Forcing, Err(None)) => {
                return Err(PeriodError::NoForcing {
                    time: self.time.clone(),
                }
                .into());
            }
        };
        match expr.eval(&with_pi(values)) {
            Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
            Ok(value) => Err(PeriodError::NotPositive {
                expr: expr.to_string(),
                value,
            }
            .into()),
            Err(why) => Err(PeriodError::Unevaluable {
                expr: expr.to_string(),
                why,
            }
            .into()),
        }
    }

    /// The guess of `start` at the parameter vector `p` (and its period).
    pub fn guess(&self, start: &Start, p: &[f64], period: f64) -> Result<Vec<f64>, AnalysisError> {
        let n = self.state.len();
        let zero = vec![0.0; n];
        if *start != Start::Series {
            let values: HashMap<String, f64> =
                self.params.iter().cloned().zip(p.iter().copied()).collect();
            let given = start.given(&values, &self.state)?;
            return Ok(given.expect("a start other than the series"));
        }
        Ok(match &self.series {
            None => zero,
            Some(SeriesStart::Native(f)) => {
                let mut out = zero;
                f(0.0, p, &mut out);
                out
            }
            Some(SeriesStart::Portable(m)) => m.solution(0.0, p).unwrap_or(zero),
            Some(SeriesStart::Leading(m)) => {
                let mut sys = m.system(p);
                match crate::numeric::floquet::periodic_orbit_within(
                    &mut sys, period, &zero, SURVEY,
                ) {
                    Ok((y, _)) => y,
                    Err(_) => zero,
                }
            }
        })
    }

    /// The orbit at `values`: its period, the guess of `start` and Newton
    /// from it within `limits` (no Symbolica; any thread).
    pub fn solve(
        &self,
        values: &HashMap<String, f64>,
        period: &Period,
        start: &Start,
        limits: Limits,
    ) -> Result<Orbit, AnalysisError> {
        let p = self.param_vector(values)?;
        let period = self.period(period, values)?;
        let guess = self.guess(start, &p, period)?;
        if !guess.iter().all(|g| g.is_finite()) {
            return Err(StartError::NotFinite { state: guess }.into());
        }
        let floquet = self.orbit(&p, period, &guess, limits)?;
        Ok(Orbit {
            period,
            guess,
            floquet,
        })
    }

    /// The orbit at parameter vector `p` from `guess`, within `limits`.
    pub fn orbit(
        &self,
        p: &[f64],
        period: f64,
        guess: &[f64],
        limits: Limits,
    ) -> Result<FloquetOrbit, AnalysisError> {
        let mut sys = self.system(p);
        let o = floquet_within(sys.as_mut(), period, guess, limits)
            .map_err(crate::numeric::NumericError::from)?;
        let finite = o.initial.iter().all(|x| x.is_finite())
            && o.multipliers
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite());
        if !finite {
            return Err(crate::numeric::NumericError::NotFinite(
                "the orbit or its Floquet multipliers are not finite".into(),
            )
            .into());
        }
        Ok(o)
    }
}

/// Newton's limits in a survey (charts, the numeric leading order): an orbit
/// near its start needs a few iterations; where there is none, give up early.
pub const SURVEY: Limits = Limits {
    iterations: 12,
    steps: 20_000,
    rtol: crate::numeric::floquet::RTOL,
};

/// The order of the closed-form start (that of the bundled modules'
/// solutions; order 1 with a parametric Hill operator, whose cost grows fast).
const SERIES_ORDER: i64 = 3;

/// The closed form `pendula solve` gives (the model's `[solve] parametric`
/// for a Hill operator, free constants fixed one order up), through the
/// order the bundled modules use, or `None`.
pub(super) fn closed_form(d: &Derivation) -> Option<crate::solve::PeriodicSolution> {
    let order = SERIES_ORDER.min(d.series_order());
    let options = crate::solve::SolveOptions::of_model(&d.model);
    let order = if options.parametric.is_some() {
        order.min(1)
    } else {
        order
    };
    // the caller's derivation when it has that order: no second derivation
    let d0 = if d.order == order {
        d.clone()
    } else {
        crate::derive::derive(&d.model, &d.variant, order).ok()?
    };
    let next = || crate::derive::derive(&d.model, &d.variant, order + 1);
    crate::solve::solve_fixing_constants(&d0, &options, None, next)
        .ok()?
        .ok()
}
