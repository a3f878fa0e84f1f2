//! The branch crossing a located branch point, by the algebraic bifurcation
//! equation (Keller; Seydel, *Practical Bifurcation and Stability Analysis*,
//! §5.5).
//!
//! At a simple branch point z* of F(z) = 0, z = (x, λ) ∈ ℝᵐ⁺¹, the Jacobian
//! J = ∂F/∂z (m × (m + 1)) has rank m − 1: a two-dimensional null space
//! spanned by φ₁, φ₂ and a left null vector ψ (ψᵀJ = 0). The tangents of
//! both branches through z* are the directions d = αφ₁ + βφ₂ with
//!
//! a₁₁α² + 2a₁₂αβ + a₂₂β² = 0,  aᵢⱼ = ψᵀ F''(z*)[φᵢ, φⱼ],
//!
//! two real roots at a transversal crossing. F'' is needed along three
//! directions only, by second differences of F: ε² F''[u, u] ≈ F(z* + εu) +
//! F(z* − εu) − 2F(z*).

use super::continuation::{self as numeric, Branch, Point, Run, Settings, jacobian};
use super::floquet::ShootingError;
use nalgebra::DVector;

/// The branch crossing the one followed at the branch point `bp`
/// (`incoming` the followed branch's tangent at the point before): its
/// tangent d by [`crossing_direction`], oriented toward `toward` (the sign
/// of the run's direction in λ) where it moves λ, else along its largest
/// component; a zero of F at 0.1, 0.3 or 0.03 of the first step along d (on
/// the hyperplane normal to d) that lies along d rather than along
/// `incoming`; then followed from there.
pub fn crossing_branch(
    branch: &mut dyn Branch,
    bp: &Point,
    incoming: &[f64],
    settings: &Settings,
    toward: f64,
) -> Result<Run, ShootingError> {
    let mut d = crossing_direction(branch, bp, incoming)?;
    let m = bp.x.len();
    let largest = (0..=m)
        .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
        .expect("a component");
    let sign = match d[m].abs() > 1e-6 {
        true => (d[m] * toward).signum(),
        false => d[largest].signum(),
    };
    d.iter_mut().for_each(|v| *v *= sign);
    let mut z = bp.x.clone();
    z.push(bp.lambda);
    let along = |v: &[f64], w: &[f64]| v.iter().zip(w).map(|(a, b)| a * b).sum::<f64>().abs();
    let mut found = None;
    for k in [0.1, 0.3, 0.03] {
        let pred: Vec<f64> = z
            .iter()
            .zip(&d)
            .map(|(a, b)| a + k * settings.step * b)
            .collect();
        if let Ok(zs) = numeric::zero_near(branch, &pred, &d, settings) {
            let off: Vec<f64> = zs.iter().zip(&z).map(|(a, b)| a - b).collect();
            if along(&off, &d) > along(&off, incoming) {
                found = Some(zs);
                break;
            }
        }
    }
    let zs = found.ok_or_else(|| {
        ShootingError::Outside(format!(
            "no zero found on the branch crossing at the branch point λ = {}",
            bp.lambda
        ))
    })?;
    let settings = Settings {
        from: zs[m],
        ..*settings
    };
    numeric::continuation_along(branch, &zs[..m], &d, &settings)
}

/// The unit tangent of the branch crossing the one followed at the branch
/// point `p`, `incoming` the tangent of the branch followed at a regular
/// point before it (at `p` itself [J; tᵀ] is singular and its tangent
/// unreliable): of the two roots of the algebraic bifurcation equation, the
/// one farther from `incoming`. An error where the equation has no two real
/// roots (an isolated point, not a crossing).
pub fn crossing_direction(
    branch: &mut dyn Branch,
    p: &Point,
    incoming: &[f64],
) -> Result<Vec<f64>, ShootingError> {
    let m = p.x.len();
    let mut z = p.x.clone();
    z.push(p.lambda);
    let e = branch.evaluate(&p.x, p.lambda)?;
    let j = jacobian(branch, &z, &e)?;
    // the null space: n₀ orthogonal to every right singular vector, n₁ that
    // of the smallest singular value; φ₁ the followed branch's tangent
    // projected on it, φ₂ orthogonal to φ₁ in it
    let svd = j.svd(true, true);
    let v_t = svd.v_t.as_ref().expect("v_t");
    let smallest = svd.singular_values.argmin().0;
    let psi = svd.u.as_ref().expect("u").column(smallest).into_owned();
    let rows: Vec<DVector<f64>> = (0..v_t.nrows()).map(|k| v_t.row(k).transpose()).collect();
    let n0 = orthogonal_to(&rows, m + 1);
    let n1 = rows[smallest].clone();
    let t = DVector::from_column_slice(incoming);
    let (c0, c1) = (t.dot(&n0), t.dot(&n1));
    let norm = c0.hypot(c1);
    let t = (c0 * &n0 + c1 * &n1) / norm;
    let phi2 = (-c1 * &n0 + c0 * &n1) / norm;
    let scale = 1.0 + z.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let eps = 1e-3 * scale;
    let mut quad = |d: &DVector<f64>| -> Result<f64, ShootingError> {
        let at = |s: f64| -> Vec<f64> { z.iter().zip(d.iter()).map(|(a, b)| a + s * b).collect() };
        let (up, down) = (at(eps), at(-eps));
        let fu = branch.value(&up[..m], up[m])?;
        let fd = branch.value(&down[..m], down[m])?;
        Ok((0..fu.len())
            .map(|i| psi[i] * (fu[i] + fd[i] - 2.0 * e.f[i]))
            .sum::<f64>()
            / (eps * eps))
    };
    let a11 = quad(&t)?;
    let a22 = quad(&phi2)?;
    let a12 = 0.25 * (quad(&(&t + &phi2))? - quad(&(&t - &phi2))?);
    let disc = a12 * a12 - a11 * a22;
    if disc.is_nan() || disc <= 0.0 {
        return Err(ShootingError::Outside(format!(
            "the bifurcation equation at λ = {} has no two real roots (a12² − a11 a22 = {disc:e}): no branch crosses there",
            p.lambda
        )));
    }
    // roots (α, β) of a11 α² + 2 a12 α β + a22 β²: each as (−a12 ∓ √D,
    // a11) or, the same root since (a12² − D) = a11 a22, (a22, −a12 ± √D),
    // whichever is longer (a pitchfork of a symmetric problem has a11 = a22
    // = 0, where one of the two forms vanishes); the one with the larger |β|
    // is the crossing branch
    let root = |sign: f64| -> (f64, f64) {
        let r = sign * disc.sqrt();
        let (first, second) = ((-(a12 + r), a11), (a22, -(a12 - r)));
        match first.0.hypot(first.1) >= second.0.hypot(second.1) {
            true => first,
            false => second,
        }
    };
    let unit = |(a, b): (f64, f64)| {
        let n = a.hypot(b);
        (a / n, b / n)
    };
    let (r1, r2) = (unit(root(1.0)), unit(root(-1.0)));
    let (alpha, beta) = if r1.1.abs() >= r2.1.abs() { r1 } else { r2 };
    let d = alpha * &t + beta * &phi2;
    let n = d.norm();
    if !(n.is_finite() && n > 0.0) {
        return Err(ShootingError::Singular);
    }
    Ok(d.iter().map(|v| v / n).collect())
}

/// A unit vector orthogonal to the orthonormal `rows` (fewer than `dim`):
/// the coordinate vector with the largest remainder after Gram–Schmidt
/// (twice, for rounding), normalised.
fn orthogonal_to(rows: &[DVector<f64>], dim: usize) -> DVector<f64> {
    let mut best = DVector::zeros(dim);
    for k in 0..dim {
        let mut v = DVector::zeros(dim);
        v[k] = 1.0;
        for _ in 0..2 {
            for w in rows {
                let c = w.dot(&v);
                v -= c * w;
            }
        }
        if v.norm() > best.norm() {
            best = v;
        }
    }
    let n = best.norm();
    best / n
}
