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
    for it in 0..30 {
        let end = rk4(&mut f, 0.0, &y, period, steps, |_, _| {})?;
        let g: Vec<f64> = end.iter().zip(&y).map(|(a, b)| a - b).collect();
        residual = g.iter().map(|x| x.abs()).fold(0.0, f64::max);
        if residual < 1e-12 * (1.0 + y.iter().map(|x| x.abs()).fold(0.0, f64::max)) {
            return Ok(y);
        }
        let mut jac = nalgebra::DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            let h = 1e-6 * (1.0 + y[j].abs());
            let mut yp = y.clone();
            yp[j] += h;
            let mut ym = y.clone();
            ym[j] -= h;
            let ep = rk4(&mut f, 0.0, &yp, period, steps, |_, _| {})?;
            let em = rk4(&mut f, 0.0, &ym, period, steps, |_, _| {})?;
            for i in 0..n {
                jac[(i, j)] = (ep[i] - em[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let rhs = nalgebra::DVector::from_vec(g.iter().map(|x| -x).collect());
        let dy = jac.lu().solve(&rhs).ok_or(AnalysisError::Singular)?;
        for j in 0..n {
            y[j] += dy[j];
        }
        if it == 29 {
            break;
        }
    }
    Err(AnalysisError::NoConvergence {
        iterations: 30,
        residual,
    })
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
}
