//! The period-2 branch at a period doubling (`pendula continue --switch`):
//! the doubled-period problem's zero off the period-1 branch, along the
//! eigenvector v of the multiplier −1 (M v = −v), then followed away from
//! the doubling.

use super::AnalysisError;
use super::continuation::{Continuation, ContinuationRequest, Orbits, finish, orbits, settings};
use super::orbit::OrbitProblem;
use crate::numeric::continuation::{self as numeric, Branch, Settings, Tag};
use crate::numeric::floquet::ShootingError;
use nalgebra::DMatrix;

/// The period-2 branch from the first period doubling of `branch`: the
/// doubled problem's zero off the period-1 branch along the eigenvector of
/// the multiplier −1, then followed away from the doubling, toward the end
/// of `request` on that side.
pub fn switch(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    branch: &Continuation,
) -> Result<Option<Continuation>, AnalysisError> {
    let Some(pd) = branch
        .run
        .points
        .iter()
        .find(|p| p.tag == Some(Tag::PeriodDoubling))
    else {
        return Ok(None);
    };
    let mut doubled = orbits(problem, request, 2);
    let n = pd.monodromy.nrows();
    let plus = pd.monodromy.clone() + DMatrix::<f64>::identity(n, n);
    let svd = plus.svd(false, true);
    let smallest = svd.singular_values.argmin().0;
    let v: Vec<f64> = svd
        .v_t
        .expect("v_t")
        .row(smallest)
        .iter()
        .copied()
        .collect();
    let (x2, dx) = lift(problem, request, pd, &v)?;
    let m = x2.len();
    let mut d = dx.clone();
    d.push(0.0);
    if request.segments <= 1 {
        // off the period-1 branch's tangent (single shooting: the same unknowns)
        let along = d.iter().zip(&pd.tangent).map(|(a, b)| a * b).sum::<f64>();
        for (dk, tk) in d.iter_mut().zip(&pd.tangent) {
            *dk -= along * tk;
        }
    }
    let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    d.iter_mut().for_each(|x| *x /= norm);
    let mut z = x2.clone();
    z.push(pd.lambda);
    let scale = 1.0 + x2.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let settings = settings(request);
    // a genuine period-2 orbit: one period from its start does not close it
    let single = ContinuationRequest {
        segments: 1,
        ..request.clone()
    };
    let is_doubled = |zs: &[f64]| {
        let period_one = orbits(problem, &single, 1).value(&zs[..n], zs[m]);
        let gap = period_one
            .map(|f| f.iter().map(|x| x.abs()).fold(0.0, f64::max))
            .unwrap_or(0.0);
        gap > 1e-6 * scale
    };
    let mut found = None;
    for eps in [1e-2, 3e-3, 3e-2, 1e-3] {
        let pred: Vec<f64> = z.iter().zip(&d).map(|(a, b)| a + eps * scale * b).collect();
        if let Ok(zs) = numeric::zero_near(&mut doubled, &pred, &d, &settings)
            && is_doubled(&zs)
        {
            found = Some(zs);
            break;
        }
    }
    if found.is_none() {
        let at = (&z[..], &dx[..]);
        found = at_fixed_parameter(&mut doubled, at, scale, &settings, &is_doubled);
    }
    let zs = found.ok_or_else(|| {
        AnalysisError::Numeric(crate::numeric::NumericError::Shooting(
            ShootingError::Outside(format!(
                "no period-2 orbit found next to the period doubling at {} = {}",
                request.vary, pd.lambda
            )),
        ))
    })?;
    // off the period-1 branch, away from it, within the request's interval
    let settings = Settings {
        from: zs[m],
        ..settings
    };
    let sign = if zs
        .iter()
        .zip(&z)
        .zip(&d)
        .map(|((a, b), dk)| (a - b) * dk)
        .sum::<f64>()
        < 0.0
    {
        -1.0
    } else {
        1.0
    };
    let seed: Vec<f64> = d.iter().map(|v| sign * v).collect();
    let run = numeric::continuation_along(&mut doubled, &zs[..m], &seed, &settings)
        .map_err(crate::numeric::NumericError::from)?;
    finish(&mut doubled, run).map(Some)
}

/// The doubled problem's unknowns at the doubling `pd` and the direction
/// off the period-1 orbit: the period-1 orbit's states at i·2T/K (i < K, K
/// the request's segments) and the eigenvector `v` carried along by the
/// variational equations.
fn lift(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    pd: &crate::numeric::continuation::Point,
    v: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), AnalysisError> {
    let n = v.len();
    let k = request.segments.max(1);
    let mut values = request.fixed.clone();
    values.insert(request.vary.clone(), pd.lambda);
    let crate::analysis::continuation::Family::Forced(period) = &request.family else {
        return Err(AnalysisError::SwitchNotForced);
    };
    let h = 2.0 * problem.period(period, &values)? / k as f64;
    let mut sys = problem.system(&problem.param_vector(&values)?);
    let opts = crate::numeric::floquet::shooting_options();
    let (mut y, mut w) = (pd.x[..n].to_vec(), nalgebra::DVector::from_column_slice(v));
    let (mut x2, mut dx) = (Vec::new(), Vec::new());
    for i in 0..k {
        x2.extend_from_slice(&y);
        dx.extend(w.iter().copied());
        if i + 1 < k {
            let span = (i as f64 * h, (i + 1) as f64 * h);
            let (end, m) = crate::numeric::floquet::monodromy_over(sys.as_mut(), span, &y, &opts)
                .map_err(crate::numeric::NumericError::from)?;
            y = end;
            w = m * w;
        }
    }
    Ok((x2, dx))
}

/// The period-2 orbit by Newton at a fixed parameter next to the doubling
/// z* = (x*, λ*), on either side (λ* ± δ, δ = 10⁻⁴…10⁻² (1 + |λ*|)), from x*
/// moved along `dir` by ε = √δ/10…√δ (1 + |x*|): where the branch bends
/// sharply and the hyperplane corrector does not converge.
fn at_fixed_parameter(
    doubled: &mut Orbits<'_>,
    (z, dir): (&[f64], &[f64]),
    scale: f64,
    settings: &Settings,
    is_doubled: &dyn Fn(&[f64]) -> bool,
) -> Option<Vec<f64>> {
    let m = dir.len();
    let lambda = z[m];
    let mut natural = vec![0.0; m + 1];
    natural[m] = 1.0;
    for delta in [1e-4, 1e-3, 1e-2] {
        for side in [1.0, -1.0] {
            for k in [1.0, 0.3, 0.1] {
                let eps = k * f64::sqrt(delta) * scale;
                let mut pred: Vec<f64> =
                    z[..m].iter().zip(dir).map(|(x, vk)| x + eps * vk).collect();
                pred.push(lambda + side * delta * (1.0 + lambda.abs()));
                if let Ok(zs) = numeric::zero_near(doubled, &pred, &natural, settings)
                    && is_doubled(&zs)
                {
                    return Some(zs);
                }
            }
        }
    }
    None
}

/// The branch crossing `branch` at its first branch point
/// ([`crate::numeric::branching::crossing_branch`]: its tangent from the
/// algebraic bifurcation equation, a zero off the branch point along it,
/// then followed toward the end of `request` where it moves the parameter).
pub fn switch_at_branch_point(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    branch: &Continuation,
) -> Result<Option<Continuation>, AnalysisError> {
    let points = &branch.run.points;
    let Some(i) = points.iter().position(|p| p.tag == Some(Tag::BranchPoint)) else {
        return Ok(None);
    };
    let (bp, incoming) = (&points[i], &points[i.saturating_sub(1)].tangent);
    let mut single = orbits(problem, request, 1);
    let settings = settings(request);
    let toward = (request.to - request.from).signum();
    let run =
        crate::numeric::branching::crossing_branch(&mut single, bp, incoming, &settings, toward)
            .map_err(crate::numeric::NumericError::from)?;
    finish(&mut single, run).map(Some)
}
