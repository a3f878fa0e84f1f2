//! Stage 7 (first part): fixed-step integration of first-order systems
//! y' = f(t, y), the classical fourth-order Runge–Kutta method of the paper.

/// Errors of the integrators.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The state stopped being finite.
    #[error("the state became non-finite at t = {t}")]
    NonFinite {
        /// Time of the first non-finite state.
        t: f64,
    },
    /// Zero steps asked for.
    #[error("the number of steps must be positive")]
    NoSteps,
}

/// Integrate from `t0` to `t1` in `steps` equal RK4 steps; `observe(t, y)` is
/// called at the start and after every step. Returns the final state.
pub fn rk4<F, O>(
    mut f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    steps: usize,
    mut observe: O,
) -> Result<Vec<f64>, IntegrateError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(f64, &[f64]),
{
    if steps == 0 {
        return Err(IntegrateError::NoSteps);
    }
    let n = y0.len();
    let h = (t1 - t0) / steps as f64;
    let mut y = y0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    observe(t0, &y);
    for s in 0..steps {
        let t = t0 + s as f64 * h;
        f(t, &y, &mut k1);
        for i in 0..n {
            tmp[i] = y[i] + 0.5 * h * k1[i];
        }
        f(t + 0.5 * h, &tmp, &mut k2);
        for i in 0..n {
            tmp[i] = y[i] + 0.5 * h * k2[i];
        }
        f(t + 0.5 * h, &tmp, &mut k3);
        for i in 0..n {
            tmp[i] = y[i] + h * k3[i];
        }
        f(t + h, &tmp, &mut k4);
        for i in 0..n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if y.iter().any(|x| !x.is_finite()) {
            return Err(IntegrateError::NonFinite { t: t + h });
        }
        observe(t + h, &y);
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(_t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = -y[0];
    }

    #[test]
    fn rk4_converges_with_order_four_on_the_harmonic_oscillator() {
        let err = |steps| {
            let y = rk4(oscillator, 0.0, &[1.0, 0.0], 10.0, steps, |_, _| {}).unwrap();
            ((y[0] - 10f64.cos()).powi(2) + (y[1] + 10f64.sin()).powi(2)).sqrt()
        };
        let slope = (err(200) / err(400)).log2();
        assert!((slope - 4.0).abs() < 0.1, "slope {slope}");
    }

    #[test]
    fn a_blow_up_is_an_error_naming_the_time() {
        // y' = y^2, y(0) = 1 blows up at t = 1
        let e = rk4(
            |_, y, d| d[0] = y[0] * y[0],
            0.0,
            &[1.0],
            2.0,
            2000,
            |_, _| {},
        )
        .unwrap_err();
        let IntegrateError::NonFinite { t } = e else {
            panic!("{e:?}")
        };
        assert!(t > 0.9 && t < 1.2, "t = {t}");
    }
}
