//! The first orbit of a branch, at λ = FROM, before the corrector takes
//! over: Newton from the request's start for a forced orbit (and the
//! starts of its segments under multiple shooting), the free-period orbit
//! under the family's condition for an autonomous one.

use super::AnalysisError;
use super::continuation::{ContinuationRequest, Family, orbits};
use super::orbit::OrbitProblem;
use crate::numeric::floquet::flow_over;

/// The first orbit's unknowns at λ = from: Newton (the forced orbit from the
/// start, or the autonomous one with its period) before the corrector.
pub(super) fn first_orbit(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
) -> Result<Vec<f64>, AnalysisError> {
    let mut values = request.fixed.clone();
    let n = problem.state.len();
    let (coordinate, amplitude) = match request.family {
        Family::Forced(ref period) => {
            values.insert(request.vary.clone(), request.from);
            let limits = crate::numeric::floquet::Limits {
                rtol: request.rtol,
                ..Default::default()
            };
            let orbit = problem.solve(&values, period, &request.start, limits)?;
            return segment_starts(problem, request, orbit.period, orbit.floquet.initial);
        }
        Family::Isolated { coordinate } | Family::Energy { coordinate, .. } => (coordinate, None),
        Family::Amplitude { coordinate, value } => (coordinate, Some(value)),
        Family::Backbone { coordinate } => (coordinate, Some(request.from)),
    };
    if !matches!(request.family, Family::Backbone { .. }) {
        values.insert(request.vary.clone(), request.from);
    }
    let p = problem.param_vector(&values)?;
    let mut sys = problem.system(&p);
    let guess = match (request.start.given(&values, &problem.state)?, amplitude) {
        (Some(y), _) => y,
        (None, Some(a)) => {
            let mut y = vec![0.0; n];
            y[coordinate] = a;
            y
        }
        (None, None) => {
            return Err(AnalysisError::Start(
                match request.family {
                    Family::Energy { .. } => "of an orbit of given energy must be given near it",
                    _ => "of an isolated orbit (a limit cycle) must be given near it",
                }
                .into(),
            ));
        }
    };
    let period_guess = match request.period_guess {
        Some(t) => t,
        None => {
            let scale = crate::numeric::free::time_scale(sys.as_mut());
            crate::numeric::free::return_period(sys.as_mut(), &guess, coordinate, scale)
                .ok_or_else(|| {
                    AnalysisError::Period(
                        "the flow from the start does not come round within 50 times the equations' time scale: give a guess of the period".into(),
                    )
                })?
        }
    };
    use crate::numeric::free::Condition;
    let (cond, energy) = match (&request.family, amplitude) {
        (Family::Energy { value, energy, .. }, _) => (
            Condition::Energy {
                coordinate,
                value: *value,
            },
            Some(energy),
        ),
        (_, Some(value)) => (Condition::Amplitude { coordinate, value }, None),
        (_, None) => (Condition::Isolated { coordinate }, None),
    };
    let mut at_from = |y: &[f64]| energy.expect("an energy").at(y, request.from);
    let energy_fn: Option<crate::numeric::free::EnergyFn> = match energy {
        Some(_) => Some(&mut at_from),
        None => None,
    };
    let o = crate::numeric::free::free_orbit(sys.as_mut(), &guess, period_guess, cond, energy_fn)
        .map_err(crate::numeric::NumericError::from)?;
    let mut x = segment_starts(problem, request, o.period, o.initial)?;
    x.push(o.period);
    Ok(x)
}

/// The starts of the request's segments along the orbit from `y0`.
fn segment_starts(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    period: f64,
    y0: Vec<f64>,
) -> Result<Vec<f64>, AnalysisError> {
    let mut values = request.fixed.clone();
    if !matches!(request.family, Family::Backbone { .. }) {
        values.insert(request.vary.clone(), request.from);
    }
    let mut sys = problem.system(&problem.param_vector(&values)?);
    let opts = orbits(problem, request, 1).opts;
    let k = request.segments.max(1);
    let h = period / k as f64;
    let mut x = y0.clone();
    let mut y = y0;
    for i in 1..k {
        let span = ((i - 1) as f64 * h, i as f64 * h);
        y = flow_over(sys.as_mut(), span, &y, &opts).map_err(crate::numeric::NumericError::from)?;
        x.extend_from_slice(&y);
    }
    Ok(x)
}
