//! Periodic orbits and their stability.
//!
//! The T-periodic orbit of y' = f(t, y) is a zero of G(y₀) = Φ_T(y₀) − y₀, Φ_T
//! the flow over one period. Newton's method needs ∂Φ_T/∂y₀ = M, the monodromy
//! matrix, integrated with the flow from the variational equations
//! M' = (∂f/∂y) M, M(0) = I. The Floquet multipliers are the eigenvalues of M
//! on the orbit: the orbit is linearly stable when none lies outside the unit
//! circle.

use crate::compile::system::System;
use crate::numeric::integrate::{IntegrateError, Options, dop853};
use nalgebra::{Complex, DMatrix};

/// Errors of the shooting method.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// The integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Newton did not converge.
    #[error("shooting did not converge in {iterations} iterations (|G| = {residual:.3e})")]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Last residual.
        residual: f64,
    },
    /// The orbit cannot be formed at these values (a period or a parameter
    /// that cannot be evaluated, a period that is not positive).
    #[error("{0}")]
    Outside(String),
    /// The Jacobian of G is singular (a multiplier equal to 1).
    #[error("the shooting Jacobian is singular (a Floquet multiplier equals 1)")]
    Singular,
}

/// Tolerances of the shooting integrations.
pub fn shooting_options() -> Options {
    Options {
        rtol: RTOL,
        atol: RTOL * 1e-2,
        dense: false,
        ..Options::default()
    }
}

/// Φ_T(y₀) and the monodromy matrix M = ∂Φ_T/∂y₀, by integrating the flow
/// together with the variational equations (n + n² equations, DOP853).
pub fn monodromy(
    sys: &mut dyn System,
    period: f64,
    y0: &[f64],
    opts: &Options,
) -> Result<(Vec<f64>, DMatrix<f64>), ShootingError> {
    monodromy_over(sys, (0.0, period), y0, opts)
}

/// [`monodromy`] over the interval (t₀, t₁) from y(t₀) = `y0`: a segment of
/// multiple shooting.
pub fn monodromy_over(
    sys: &mut dyn System,
    (t0, t1): (f64, f64),
    y0: &[f64],
    opts: &Options,
) -> Result<(Vec<f64>, DMatrix<f64>), ShootingError> {
    let n = sys.dim();
    let mut z0 = vec![0.0; n + n * n];
    z0[..n].copy_from_slice(y0);
    for i in 0..n {
        z0[n + i * n + i] = 1.0; // M stored row-major
    }
    let mut jac = vec![0.0; n * n];
    let (z, _) = dop853(
        |t, z: &[f64], dz: &mut [f64]| {
            let (y, m) = z.split_at(n);
            sys.rhs(t, y, &mut dz[..n]);
            sys.jacobian(t, y, &mut jac);
            for i in 0..n {
                for j in 0..n {
                    dz[n + i * n + j] = (0..n).map(|k| jac[i * n + k] * m[k * n + j]).sum();
                }
            }
        },
        t0,
        &z0,
        t1,
        opts,
        |_| {},
    )?;
    let m = DMatrix::from_row_slice(n, n, &z[n..]);
    Ok((z[..n].to_vec(), m))
}

/// Φ_T(y₀) alone (DOP853, no variational equations).
pub fn flow(
    sys: &mut dyn System,
    period: f64,
    y0: &[f64],
    opts: &Options,
) -> Result<Vec<f64>, ShootingError> {
    flow_over(sys, (0.0, period), y0, opts)
}

/// [`flow`] over the interval (t₀, t₁) from y(t₀) = `y0`.
pub fn flow_over(
    sys: &mut dyn System,
    (t0, t1): (f64, f64),
    y0: &[f64],
    opts: &Options,
) -> Result<Vec<f64>, ShootingError> {
    let rhs = |t, y: &[f64], dy: &mut [f64]| sys.rhs(t, y, dy);
    let (y, _) = dop853(rhs, t0, y0, t1, opts, |_| {})?;
    Ok(y)
}

/// Limits of the Newton iteration of [`periodic_orbit_within`]: its
/// iterations, the integration's steps per period and relative tolerance
/// (absolute tolerance `rtol`/100). Newton stops when |Φ_T(y) − y| <
/// 10 rtol (1 + |y|) in the max norm.
#[derive(
    Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct Limits {
    /// Most Newton iterations.
    pub iterations: usize,
    /// Most integration steps per period.
    pub steps: usize,
    /// The integration's relative tolerance (DOP853).
    pub rtol: f64,
}

/// The shooting tolerance: rtol 1e-12 (atol 1e-14).
pub const RTOL: f64 = 1e-12;

/// A shooting tolerance a caller gives, checked to lie in [1e-14, 1e-3]
/// (`None`: [`RTOL`]); the error says why in words.
pub fn checked_rtol(rtol: Option<f64>) -> Result<f64, String> {
    match rtol {
        None => Ok(RTOL),
        Some(r) if r.is_finite() && (1e-14..=1e-3).contains(&r) => Ok(r),
        Some(r) => Err(format!("must lie in [1e-14, 1e-3], got {r}")),
    }
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            iterations: 30,
            steps: shooting_options().max_steps,
            rtol: RTOL,
        }
    }
}

/// The initial state of the `period`-periodic orbit near `guess` and its
/// monodromy matrix (Newton on Φ_T(y) − y with the variational Jacobian).
pub fn periodic_orbit(
    sys: &mut dyn System,
    period: f64,
    guess: &[f64],
) -> Result<(Vec<f64>, DMatrix<f64>), ShootingError> {
    periodic_orbit_within(sys, period, guess, Limits::default())
}

/// [`periodic_orbit`] within `limits` (a survey gives up early where there is
/// no orbit near the guess).
pub fn periodic_orbit_within(
    sys: &mut dyn System,
    period: f64,
    guess: &[f64],
    limits: Limits,
) -> Result<(Vec<f64>, DMatrix<f64>), ShootingError> {
    let n = guess.len();
    let opts = Options {
        max_steps: limits.steps,
        rtol: limits.rtol,
        atol: limits.rtol * 1e-2,
        ..shooting_options()
    };
    let mut y = guess.to_vec();
    let mut residual = f64::INFINITY;
    for _ in 0..limits.iterations {
        let (end, m) = monodromy(sys, period, &y, &opts)?;
        let g: Vec<f64> = end.iter().zip(&y).map(|(a, b)| a - b).collect();
        residual = g.iter().map(|x| x.abs()).fold(0.0, f64::max);
        if residual < 10.0 * limits.rtol * (1.0 + y.iter().map(|x| x.abs()).fold(0.0, f64::max)) {
            return Ok((y, m));
        }
        let jac = m - DMatrix::<f64>::identity(n, n);
        let rhs = nalgebra::DVector::from_vec(g.iter().map(|x| -x).collect());
        let dy = jac.lu().solve(&rhs).ok_or(ShootingError::Singular)?;
        for j in 0..n {
            y[j] += dy[j];
        }
    }
    Err(ShootingError::NoConvergence {
        iterations: limits.iterations,
        residual,
    })
}

/// A periodic orbit with its Floquet multipliers.
#[derive(Clone, Debug)]
pub struct FloquetOrbit {
    /// Initial state on the orbit.
    pub initial: Vec<f64>,
    /// The multipliers, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
}

impl FloquetOrbit {
    /// Linearly stable when no multiplier lies outside the unit circle (to `tol`).
    pub fn stable(&self, tol: f64) -> bool {
        self.multipliers.iter().all(|m| m.norm() <= 1.0 + tol)
    }

    /// The largest modulus of a multiplier.
    pub fn largest(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.norm())
    }
}

/// Eigenvalues of a monodromy matrix, largest modulus first.
pub fn multipliers(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut v: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    v.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    v
}

/// The periodic orbit near `guess` and its Floquet multipliers.
pub fn floquet(
    sys: &mut dyn System,
    period: f64,
    guess: &[f64],
) -> Result<FloquetOrbit, ShootingError> {
    floquet_within(sys, period, guess, Limits::default())
}

/// [`floquet`] within `limits`.
pub fn floquet_within(
    sys: &mut dyn System,
    period: f64,
    guess: &[f64],
    limits: Limits,
) -> Result<FloquetOrbit, ShootingError> {
    let (initial, m) = periodic_orbit_within(sys, period, guess, limits)?;
    Ok(FloquetOrbit {
        initial,
        multipliers: multipliers(&m),
    })
}

/// Liouville's formula: det M = exp(∫₀ᵀ tr ∂f/∂y dt) along the trajectory from
/// `y0`, the integral taken with the flow (DOP853, the shooting tolerances).
/// On a periodic orbit it equals the product of the Floquet multipliers: 1 for
/// a Hamiltonian system, exp(−δT) for x'' + δx' + … .
pub fn liouville(sys: &mut dyn System, period: f64, y0: &[f64]) -> Result<f64, ShootingError> {
    let n = sys.dim();
    let mut z0 = y0.to_vec();
    z0.push(0.0);
    let mut jac = vec![0.0; n * n];
    let (z, _) = dop853(
        |t, z: &[f64], dz: &mut [f64]| {
            sys.rhs(t, &z[..n], &mut dz[..n]);
            sys.jacobian(t, &z[..n], &mut jac);
            dz[n] = (0..n).map(|i| jac[i * n + i]).sum();
        },
        0.0,
        &z0,
        period,
        &shooting_options(),
        |_| {},
    )?;
    Ok(z[n].exp())
}

/// A long integration of a perturbed orbit: the largest deviation |δ(kT)|∞,
/// k = 1..=periods, between the trajectories from `y0` and from `y0` with every
/// component moved by `eps` (DOP853, the shooting tolerances). On an unstable
/// orbit it grows like |λ|maxᵏ; on a stable one it stays of the order of `eps`.
pub fn perturbed_deviation(
    sys: &mut dyn System,
    period: f64,
    y0: &[f64],
    eps: f64,
    periods: usize,
) -> Result<Vec<f64>, ShootingError> {
    let opts = shooting_options();
    let mut a = y0.to_vec();
    let mut b: Vec<f64> = y0.iter().map(|v| v + eps).collect();
    let mut out = Vec::with_capacity(periods);
    for k in 0..periods {
        let t0 = k as f64 * period;
        for y in [&mut a, &mut b] {
            let (end, _) = dop853(
                |t, z: &[f64], dz: &mut [f64]| sys.rhs(t, z, dz),
                t0,
                y,
                t0 + period,
                &opts,
                |_| {},
            )?;
            *y = end;
        }
        out.push(
            a.iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max),
        );
    }
    Ok(out)
}

/// The late growth per period of a perturbation, from the deviations |δ(kT)|
/// of [`perturbed_deviation`]: (maxₙ₋w<j≤ₙ δⱼ / maxₙ₋ₖ₋w<j≤ₙ₋ₖ δⱼ)^(1/k), n the
/// last period. On an orbit whose largest multiplier is λ it tends to |λ|
/// once that mode dominates; a neutral mode (a Jordan block at λ = 1, e.g. a
/// coordinate without restoring term) grows linearly and gives
/// (n/(n − k))^(1/k) → 1; the windows of w periods smooth the beating of
/// multipliers on the unit circle.
pub fn late_growth(dev: &[f64], k: usize, w: usize) -> f64 {
    assert!(
        w >= 1 && k >= 1 && dev.len() >= k + w,
        "late_growth needs k + w periods"
    );
    let n = dev.len();
    let peak = |end: usize| dev[end - w..end].iter().fold(0.0, |a: f64, b| a.max(*b));
    (peak(n) / peak(n - k)).powf(1.0 / k as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::system::Closures;

    #[test]
    fn forced_linear_oscillator_has_the_known_periodic_orbit() {
        // y'' + w² y = cos t: periodic orbit y = cos t/(w² − 1)
        let w2 = 2.7;
        let mut sys = Closures {
            n: 2,
            f: |t: f64, y: &[f64], d: &mut [f64]| {
                d[0] = y[1];
                d[1] = -w2 * y[0] + t.cos();
            },
            j: |_t: f64, _y: &[f64], j: &mut [f64]| j.copy_from_slice(&[0.0, 1.0, -w2, 0.0]),
        };
        let (y0, m) = periodic_orbit(&mut sys, std::f64::consts::TAU, &[0.0, 0.0]).unwrap();
        assert!((y0[0] - 1.0 / (w2 - 1.0)).abs() < 1e-10, "{y0:?}");
        assert!(y0[1].abs() < 1e-10);
        // M = exp(2π A) for the constant A: a rotation by 2π√w2
        let th = std::f64::consts::TAU * w2.sqrt();
        assert!((m[(0, 0)] - th.cos()).abs() < 1e-9 && (m[(1, 1)] - th.cos()).abs() < 1e-9);
        assert!((m[(0, 1)] - th.sin() / w2.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn mathieu_multipliers_inside_and_outside_the_first_tongue() {
        // y'' + (a + 2 q cos 2t) y = 0, period π: a = 1, q = 0.3 lies in the first
        // instability tongue (|λ| > 1), a = 2.5, q = 0.3 is stable (|λ| = 1)
        let run = |a: f64, q: f64| {
            let mut sys = Closures {
                n: 2,
                f: move |t: f64, y: &[f64], d: &mut [f64]| {
                    d[0] = y[1];
                    d[1] = -(a + 2.0 * q * (2.0 * t).cos()) * y[0];
                },
                j: move |t: f64, _y: &[f64], j: &mut [f64]| {
                    j.copy_from_slice(&[0.0, 1.0, -(a + 2.0 * q * (2.0 * t).cos()), 0.0])
                },
            };
            floquet(&mut sys, std::f64::consts::PI, &[0.0, 0.0]).unwrap()
        };
        let unstable = run(1.0, 0.3);
        assert!(
            !unstable.stable(1e-6) && unstable.largest() > 1.2,
            "{:?}",
            unstable.multipliers
        );
        let stable = run(2.5, 0.3);
        assert!(stable.stable(1e-6), "{:?}", stable.multipliers);
        // Hamiltonian: the product of the multipliers is 1 (Liouville)
        let p = stable.multipliers[0] * stable.multipliers[1];
        assert!((p.re - 1.0).abs() < 1e-9 && p.im.abs() < 1e-9);
    }

    /// x'' − 2ζx' + x = 0 over T = 2π has multipliers of modulus e^{2πζ}; x'' = 0
    /// (a free particle) a Jordan block at 1. Over 1200 periods, the late growth
    /// from 800 to 1200 tells 1.01 from a linear drift and from a rotation.
    #[test]
    fn late_growth_tells_a_multiplier_of_1_01_from_linear_and_neutral_motion() {
        let growth = |zeta: f64, w2: f64| {
            let mut sys = Closures {
                n: 2,
                f: move |_t: f64, y: &[f64], d: &mut [f64]| {
                    d[0] = y[1];
                    d[1] = 2.0 * zeta * y[1] - w2 * y[0];
                },
                j: move |_t: f64, _y: &[f64], j: &mut [f64]| {
                    j.copy_from_slice(&[0.0, 1.0, -w2, 2.0 * zeta])
                },
            };
            let dev =
                perturbed_deviation(&mut sys, std::f64::consts::TAU, &[0.0, 0.0], 1e-12, 1200)
                    .unwrap();
            late_growth(&dev, 400, 100)
        };
        let zeta = 1.01f64.ln() / std::f64::consts::TAU;
        let unstable = growth(zeta, 1.0 + zeta * zeta);
        assert!((unstable - 1.01).abs() < 1e-4, "{unstable}");
        let drift = growth(0.0, 0.0);
        assert!(drift > 1.0 && drift < 1.002, "{drift}");
        let rotation = growth(0.0, 2.0);
        assert!((rotation - 1.0).abs() < 1e-3, "{rotation}");
    }
}
