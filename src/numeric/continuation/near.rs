//! Points of a branch off the run's steps: where it crosses a bound of λ,
//! and where it meets a hyperplane near a prediction (a branch switched to,
//! a caller's own test located).

use super::{Branch, Point, Settings, correct, point, z_of};
use crate::numeric::floquet::ShootingError;

/// The point where the branch from `a` to `b` crosses λ = `bound`: the
/// corrector with λ fixed there, from the chord's interpolation.
pub(super) fn at_lambda(
    branch: &mut dyn Branch,
    a: &Point,
    b: &Point,
    bound: f64,
    s: &Settings,
) -> Result<Point, ShootingError> {
    let w = (bound - a.lambda) / (b.lambda - a.lambda);
    let pred: Vec<f64> = z_of(a)
        .iter()
        .zip(z_of(b))
        .map(|(x, y)| x + w * (y - x))
        .collect();
    let m = pred.len() - 1;
    let mut natural = vec![0.0; m + 1];
    natural[m] = 1.0;
    let c = correct(branch, &pred, &natural, s)?;
    point(c, &a.tangent, s)
}

/// A zero z = (x, λ) of F near `pred` on the hyperplane nᵀ(z − pred) = 0
/// (Gauss–Newton as in a step): a branch switched to, by a predictor off
/// the branch and a hyperplane the branch does not meet.
pub fn zero_near(
    branch: &mut dyn Branch,
    pred: &[f64],
    normal: &[f64],
    settings: &Settings,
) -> Result<Vec<f64>, ShootingError> {
    Ok(correct(branch, pred, normal, settings)?.z)
}

/// The point of the branch near `pred` on the hyperplane nᵀ(z − pred) = 0,
/// its tangent oriented along n: a point between two of a run's, where a
/// caller locates its own test's zero.
pub fn point_near(
    branch: &mut dyn Branch,
    pred: &[f64],
    normal: &[f64],
    settings: &Settings,
) -> Result<Point, ShootingError> {
    let c = correct(branch, pred, normal, settings)?;
    point(c, normal, settings)
}
