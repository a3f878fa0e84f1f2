//! Integration of first-order systems y' = f(t, y):
//! the classical fourth-order Runge–Kutta method of the paper ([`rk4`]) and
//! the adaptive Dormand–Prince 8(5,3) method with dense output ([`dop853`]).

pub use super::dop853::{DenseStep, Dop853, Options, Stats, dop853};

/// Errors of the integrators.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The state stopped being finite.
    #[error("the state became non-finite at t = {t:.6e}")]
    NonFinite {
        /// Time of the first non-finite state.
        t: f64,
    },
    /// Zero steps asked for.
    #[error("the number of steps must be positive")]
    NoSteps,
    /// The adaptive step size fell below the resolution of t.
    #[error(
        "the step size underflowed at t = {t:.6e} (h = {h:.3e}): the solution is too stiff or singular there"
    )]
    StepUnderflow {
        /// Time reached.
        t: f64,
        /// Last step size tried.
        h: f64,
    },
    /// Too many steps.
    #[error("more than {max} steps before t = {t:.6e}")]
    TooManySteps {
        /// The limit.
        max: usize,
        /// Time reached.
        t: f64,
    },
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
    fn dop853_error_falls_with_order_eight_in_the_step() {
        // fixed steps (h_max and a loose tolerance): global error ∝ h^8
        let err = |h: f64| {
            let opts = Options {
                rtol: 1.0,
                atol: 1.0,
                h_max: h,
                dense: false,
                ..Options::default()
            };
            let (y, _) = dop853(oscillator, 0.0, &[1.0, 0.0], 10.0, &opts, |_| {}).unwrap();
            ((y[0] - 10f64.cos()).powi(2) + (y[1] + 10f64.sin()).powi(2)).sqrt()
        };
        let slope = (err(0.5) / err(0.25)).log2();
        assert!((slope - 8.0).abs() < 0.6, "slope {slope}");
    }

    #[test]
    fn dop853_meets_its_tolerance_and_its_dense_output_is_accurate() {
        // y' = −2ty, y = exp(−t²); and the oscillator over many periods
        for rtol in [1e-6, 1e-9, 1e-12] {
            let opts = Options {
                rtol,
                atol: rtol * 1e-3,
                ..Options::default()
            };
            // errors relative to the local scale rtol |y| + atol (faer's habit: a
            // tolerance scaled to the problem), not an absolute bound: exp(−9) is
            // 1.2e-4, so an absolute 100 rtol would be most of the value
            let scale = |y: f64| rtol * y.abs() + opts.atol;
            let mut worst: f64 = 0.0;
            let (y, stats) = dop853(
                |t, y, d| d[0] = -2.0 * t * y[0],
                0.0,
                &[1.0],
                3.0,
                &opts,
                |s| {
                    for k in 1..8 {
                        let t = s.t0 + (s.t1 - s.t0) * k as f64 / 8.0;
                        // on the scale of the solution's largest value, 1
                        let exact = (-t * t).exp();
                        worst = worst.max((s.component(0, t) - exact).abs() / scale(1.0));
                    }
                },
            )
            .unwrap();
            let end = (y[0] - (-9f64).exp()).abs() / scale((-9f64).exp());
            // measured 0.70, 0.70, 1.13 at rtol 1e-6, 1e-9, 1e-12
            assert!(end < 2.0, "{rtol}: end error {end} × (rtol |y| + atol)");
            // the interpolant is of order 7, one below the steps (measured
            // 1.6, 1.3, 2.6)
            assert!(
                worst < 4.0,
                "{rtol}: dense error {worst} × (rtol max|y| + atol)"
            );
            assert!(stats.accepted > 0 && stats.evaluations > 12 * stats.accepted);
            let (y, _) = dop853(oscillator, 0.0, &[1.0, 0.0], 200.0, &opts, |_| {}).unwrap();
            // over 32 periods the global error grows with the number of
            // steps: at most one tolerance unit per period (measured 15, 15, 14)
            let e = ((y[0] - 200f64.cos()).powi(2) + (y[1] + 200f64.sin()).powi(2)).sqrt();
            let periods = 200.0 / std::f64::consts::TAU;
            assert!(e < periods * scale(1.0), "{rtol}: oscillator error {e:e}");
        }
    }

    #[test]
    fn dop853_stops_at_a_blow_up_naming_the_time() {
        let e = dop853(
            |_, y, d| d[0] = y[0] * y[0],
            0.0,
            &[1.0],
            2.0,
            &Options::default(),
            |_| {},
        )
        .unwrap_err();
        let t = match e {
            IntegrateError::StepUnderflow { t, .. } | IntegrateError::NonFinite { t } => t,
            other => panic!("{other:?}"),
        };
        assert!((t - 1.0).abs() < 1e-3, "t = {t}");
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
