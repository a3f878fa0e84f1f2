//! Stage 8 (first part): periodic orbits by Newton shooting.
//!
//! The T-periodic orbit of y' = f(t, y) is a zero of G(y₀) = Φ_T(y₀) − y₀,
//! with Φ_T the flow over one period; Newton's method uses a central
//! finite-difference Jacobian of Φ_T.

use crate::integrate::{IntegrateError, rk4};

/// Errors of the shooting method.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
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
    /// The Jacobian of G is singular (a multiplier equal to 1).
    #[error("the shooting Jacobian is singular")]
    Singular,
}

/// The monodromy matrix ∂Φ_T/∂y₀ by central finite differences of the flow.
pub fn monodromy<F>(
    f: &mut F,
    period: f64,
    y: &[f64],
    steps: usize,
) -> Result<nalgebra::DMatrix<f64>, AnalysisError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let n = y.len();
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let h = 1e-6 * (1.0 + y[j].abs());
        let mut yp = y.to_vec();
        yp[j] += h;
        let mut ym = y.to_vec();
        ym[j] -= h;
        let ep = rk4(&mut *f, 0.0, &yp, period, steps, |_, _| {})?;
        let em = rk4(&mut *f, 0.0, &ym, period, steps, |_, _| {})?;
        for i in 0..n {
            m[(i, j)] = (ep[i] - em[i]) / (2.0 * h);
        }
    }
    Ok(m)
}

/// The initial state of the `period`-periodic orbit near `guess`.
pub fn periodic_orbit<F>(
    mut f: F,
    period: f64,
    guess: &[f64],
    steps: usize,
) -> Result<Vec<f64>, AnalysisError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let n = guess.len();
    let mut y = guess.to_vec();
    let mut residual = f64::INFINITY;
    for _ in 0..30 {
        let end = rk4(&mut f, 0.0, &y, period, steps, |_, _| {})?;
        let g: Vec<f64> = end.iter().zip(&y).map(|(a, b)| a - b).collect();
        residual = g.iter().map(|x| x.abs()).fold(0.0, f64::max);
        if residual < 1e-12 * (1.0 + y.iter().map(|x| x.abs()).fold(0.0, f64::max)) {
            return Ok(y);
        }
        let jac = monodromy(&mut f, period, &y, steps)? - nalgebra::DMatrix::<f64>::identity(n, n);
        let rhs = nalgebra::DVector::from_vec(g.iter().map(|x| -x).collect());
        let dy = jac.lu().solve(&rhs).ok_or(AnalysisError::Singular)?;
        for j in 0..n {
            y[j] += dy[j];
        }
    }
    Err(AnalysisError::NoConvergence {
        iterations: 30,
        residual,
    })
}

/// A periodic orbit with its Floquet multipliers (eigenvalues of the monodromy matrix).
#[derive(Clone, Debug)]
pub struct FloquetOrbit {
    /// Initial state on the orbit.
    pub initial: Vec<f64>,
    /// The multipliers, largest modulus first.
    pub multipliers: Vec<nalgebra::Complex<f64>>,
}

impl FloquetOrbit {
    /// Linearly stable when no multiplier lies outside the unit circle (to `tol`).
    pub fn stable(&self, tol: f64) -> bool {
        self.multipliers.iter().all(|m| m.norm() <= 1.0 + tol)
    }
}

/// The periodic orbit near `guess` and its Floquet multipliers.
pub fn floquet<F>(
    mut f: F,
    period: f64,
    guess: &[f64],
    steps: usize,
) -> Result<FloquetOrbit, AnalysisError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let initial = periodic_orbit(&mut f, period, guess, steps)?;
    let m = monodromy(&mut f, period, &initial, steps)?;
    let mut multipliers: Vec<nalgebra::Complex<f64>> =
        m.complex_eigenvalues().iter().copied().collect();
    multipliers.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(FloquetOrbit {
        initial,
        multipliers,
    })
}

/// The first-order system (q, q') → (q', q'') of a derivation's scaled exact
/// accelerations, evaluated by walking the expression trees at `params`.
pub fn scaled_rhs(
    d: &crate::derive::Derivation,
    params: &std::collections::HashMap<String, f64>,
) -> impl FnMut(f64, &[f64], &mut [f64]) {
    let s = d.scaled.clone();
    let mut env = params.clone();
    move |t: f64, y: &[f64], dy: &mut [f64]| {
        let n = s.coordinates.len();
        env.insert(s.time.clone(), t);
        for (i, q) in s.coordinates.iter().enumerate() {
            env.insert(q.clone(), y[i]);
            env.insert(format!("{q}_t"), y[n + i]);
        }
        for i in 0..n {
            dy[i] = y[n + i];
            dy[n + i] = crate::symbolic::eval(&s.accelerations[i], &env).unwrap_or(f64::NAN);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forced_linear_oscillator_has_the_known_periodic_orbit() {
        // y'' + w² y = cos t: periodic orbit y = cos t/(w² − 1)
        let w2 = 2.7;
        let y0 = periodic_orbit(
            |t, y, d| {
                d[0] = y[1];
                d[1] = -w2 * y[0] + t.cos();
            },
            std::f64::consts::TAU,
            &[0.0, 0.0],
            2000,
        )
        .unwrap();
        assert!((y0[0] - 1.0 / (w2 - 1.0)).abs() < 1e-9, "{y0:?}");
        assert!(y0[1].abs() < 1e-9);
    }

    #[test]
    fn mathieu_multipliers_inside_and_outside_the_first_tongue() {
        // y'' + (a + 2 q cos 2t) y = 0, period π: a = 1, q = 0.3 lies in the first
        // instability tongue (|λ| > 1), a = 2.5, q = 0.3 is stable (|λ| = 1)
        let run = |a: f64, q: f64| {
            floquet(
                move |t, y, d| {
                    d[0] = y[1];
                    d[1] = -(a + 2.0 * q * (2.0 * t).cos()) * y[0];
                },
                std::f64::consts::PI,
                &[0.0, 0.0],
                2000,
            )
            .unwrap()
        };
        let unstable = run(1.0, 0.3);
        assert!(
            !unstable.stable(1e-6) && unstable.multipliers[0].norm() > 1.2,
            "{:?}",
            unstable.multipliers
        );
        let stable = run(2.5, 0.3);
        assert!(stable.stable(1e-6), "{:?}", stable.multipliers);
        // Hamiltonian: the product of the multipliers is 1
        let p = stable.multipliers[0] * stable.multipliers[1];
        assert!((p.re - 1.0).abs() < 1e-8 && p.im.abs() < 1e-8);
    }
}
