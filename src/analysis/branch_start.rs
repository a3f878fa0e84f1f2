//! The first orbit of a branch, at λ = FROM, before the corrector takes
//! over: Newton from the request's start for a forced orbit (and the
//! starts of its segments under multiple shooting), the free-period orbit
//! under the family's condition for an autonomous one.

use super::AnalysisError;
use super::continuation::{ContinuationRequest, Family, orbits};
use super::orbit::OrbitProblem;
use super::stability::free_orbit;
use crate::numeric::floquet::flow_over;
use crate::numeric::free_period::Condition;

/// The first orbit's unknowns at λ = from: Newton (the forced orbit from the
/// start, or the autonomous one with its period) before the corrector.
pub(super) fn first_orbit(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
) -> Result<Vec<f64>, AnalysisError> {
    let mut values = request.fixed.clone();
    let cond = match request.family {
        Family::Forced(ref period) => {
            values.insert(request.vary.clone(), request.from);
            let limits = crate::numeric::floquet::Limits {
                rtol: request.rtol,
                ..Default::default()
            };
            let orbit = problem.solve(&values, period, &request.start, limits)?;
            return segment_starts(problem, request, orbit.period, orbit.floquet.initial);
        }
        Family::Isolated { coordinate } => Condition::Isolated { coordinate },
        Family::Energy {
            coordinate, value, ..
        } => Condition::Energy { coordinate, value },
        Family::Amplitude { coordinate, value } => Condition::Amplitude { coordinate, value },
        Family::Backbone { coordinate } => Condition::Amplitude {
            coordinate,
            value: request.from,
        },
    };
    if !matches!(request.family, Family::Backbone { .. }) {
        values.insert(request.vary.clone(), request.from);
    }
    let p = problem.param_vector(&values)?;
    let given = request.start.given(&values, &problem.state)?;
    let energy = match &request.family {
        Family::Energy { energy, .. } => Some(energy),
        _ => None,
    };
    let mut at_from = |y: &[f64]| energy.expect("an energy").at(y, request.from);
    let energy_fn: Option<crate::numeric::free_period::EnergyFn> = match energy {
        Some(_) => Some(&mut at_from),
        None => None,
    };
    let o = free_orbit(problem, &p, given, (cond, request.period_guess), energy_fn)?;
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

/// A branch's steps in range before any work: the first step positive,
/// 1 to 64 shooting segments, at least 2 points; an
/// [`AnalysisError::Invalid`] naming the request's field otherwise.
pub fn check_steps(
    step: Option<f64>,
    segments: usize,
    max_points: usize,
) -> Result<(), AnalysisError> {
    let invalid = |field, why: String| Err(AnalysisError::Invalid { field, why });
    match step {
        Some(h) if !(h.is_finite() && h > 0.0) => {
            invalid("step", format!("must be a positive number, got {h}"))
        }
        _ if !(1..=64).contains(&segments) => {
            invalid("segments", format!("must lie in 1..=64, got {segments}"))
        }
        _ if max_points < 2 => invalid("max_points", "must be at least 2".into()),
        _ => Ok(()),
    }
}
