//! The limit cycles born at a Hopf point, handed to the orbit continuation.
//!
//! At the Hopf point (y*, λ*) with pair ±iω, eigenvector q (|q| = 1) and
//! first Lyapunov coefficient l₁, the centre-manifold normal form
//! ż = (α(λ) + iω) z + c₁ z|z|², Re c₁ = l₁ω, has the cycle
//! |z|² = −α(λ)/(l₁ω), α(λ) ≈ α′(λ*)(λ − λ*) the pair's real part, on the
//! side where that is positive: y(t) ≈ y* + 2 Re(z q e^{iωt}), of period
//! 2π/ω. That orbit, at λ* + δ (|z| = 0.05 (1 + |y*|), at most a fiftieth
//! of the range), starts the continuation of isolated orbits
//! ([`crate::analysis::continuation()`]) toward the end of the range on that
//! side, within the whole range (a family that turns back at a fold of
//! cycles goes on to the other end); a degenerate point (l₁ ≈ 0) predicts no
//! amplitude and is refused.

use super::AnalysisError;
use super::continuation::{Continuation, ContinuationRequest, Family, continuation};
use super::equilibria::{EquilibriumBranch, EquilibriumRequest, Tag};
use super::orbit::{OrbitProblem, Start};
use crate::numeric::hopf::Criticality;
use nalgebra::{Complex, DMatrix};

/// The branch of limit cycles from the first Hopf point of `branch`, set
/// out at λ* + δ, and followed to the end of
/// `request`'s range on the side where the cycles exist, with the request
/// that follows it; `None` where `branch` has no Hopf point.
pub fn cycles_from_hopf(
    problem: &OrbitProblem,
    request: &EquilibriumRequest,
    branch: &EquilibriumBranch,
) -> Result<Option<(ContinuationRequest, Continuation)>, AnalysisError> {
    let points = &branch.points;
    let Some(i) = points.iter().position(|p| p.tag == Some(Tag::Hopf)) else {
        return Ok(None);
    };
    let at = &points[i];
    let hopf = at.hopf.expect("a Hopf point has its coefficient");
    if hopf.criticality() == Criticality::Degenerate {
        return Err(AnalysisError::DegenerateHopf {
            value: at.value,
            lyapunov: hopf.lyapunov,
        });
    }
    let omega = hopf.frequency;
    // α′ from the pair's real part at the neighbouring points of the run
    let pair = |k: usize| {
        let e = &points[k].eigenvalues;
        e.iter()
            .min_by(|a, b| (a.im - omega).abs().total_cmp(&(b.im - omega).abs()))
            .map_or(f64::NAN, |z| z.re)
    };
    let (lo, hi) = (i.saturating_sub(1), (i + 1).min(points.len() - 1));
    let slope = (pair(hi) - pair(lo)) / (points[hi].value - points[lo].value);
    if !slope.is_finite() || slope == 0.0 {
        return Err(AnalysisError::DegenerateHopf {
            value: at.value,
            lyapunov: hopf.lyapunov,
        });
    }
    // δ where the predicted cycle is small, |z| = 0.05 (1 + |y*|), and at
    // most a fiftieth of the range: |z|² = −α′δ/(l₁ω) > 0
    let scale = 1.0 + at.coordinates.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let small = (0.05 * scale).powi(2) * (hopf.lyapunov * omega / slope).abs();
    let size = small.min((request.to - request.from).abs() / 50.0);
    let delta = size * (-slope * hopf.lyapunov).signum();
    let z = (-slope * delta / (hopf.lyapunov * omega)).sqrt();
    let mut values = request.fixed.clone();
    values.insert(request.vary.clone(), at.value);
    let n = at.coordinates.len();
    let mut y0 = at.coordinates.clone();
    y0.extend(std::iter::repeat_n(0.0, n));
    let q = eigenvector(problem, &values, &y0, omega)?;
    // the phase where the velocity that moves most is zero (the orbit
    // continuation's phase condition): q_v e^{iθ} imaginary
    let k = (0..n)
        .max_by(|&a, &b| q[n + a].norm().total_cmp(&q[n + b].norm()))
        .expect("a coordinate");
    let turn = Complex::new(0.0, 1.0) * q[n + k].conj() / q[n + k].norm();
    let start: Vec<f64> = y0
        .iter()
        .zip(&q)
        .map(|(y, qj)| y + 2.0 * z * (qj * turn).re)
        .collect();
    let (lo, hi) = (request.from.min(request.to), request.from.max(request.to));
    let orbits = ContinuationRequest {
        start: Start::State(start),
        period_guess: Some(std::f64::consts::TAU / omega),
        step: request.step,
        max_points: request.max_points,
        bounds: Some((lo, hi)),
        ..ContinuationRequest::new(
            &request.vary,
            (at.value + delta, if delta > 0.0 { hi } else { lo }),
            request.fixed.clone(),
            Family::Isolated { coordinate: k },
        )
    };
    let cycles = continuation(problem, &orbits)?;
    Ok(Some((orbits, cycles)))
}

/// The unit eigenvector of ∂f/∂y at `y` for the eigenvalue iω.
fn eigenvector(
    problem: &OrbitProblem,
    values: &std::collections::HashMap<String, f64>,
    y: &[f64],
    omega: f64,
) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let p = problem.param_vector(values)?;
    let n = y.len();
    let mut jac = vec![0.0; n * n];
    problem.system(&p).jacobian(0.0, y, &mut jac);
    let a = DMatrix::from_row_slice(n, n, &jac);
    let q =
        crate::numeric::hopf::eigenvector(&a, omega).map_err(crate::numeric::NumericError::from)?;
    Ok(q.iter().copied().collect())
}
