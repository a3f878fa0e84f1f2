//! A trajectory sampled at equally spaced times: RK4 on a grid that contains
//! the sample times, or DOP853 read off its dense output.

use super::integrate::{DenseStep, IntegrateError, Options, dop853, rk4};
use crate::compile::system::System;

/// Integration method of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Fixed-step RK4 with this many steps per 2π of time.
    Rk4 {
        /// Steps per 2π.
        steps_per_period: usize,
    },
    /// DOP853 with dense output.
    Dop853 {
        /// Relative tolerance (absolute: 1e-3 of it).
        rtol: f64,
    },
}

/// The state at `samples + 1` equally spaced times in [0, t_end].
pub fn simulate(
    sys: &mut dyn System,
    y0: &[f64],
    t_end: f64,
    method: Method,
    samples: usize,
) -> Result<Vec<(f64, Vec<f64>)>, IntegrateError> {
    let times: Vec<f64> = (0..=samples)
        .map(|k| t_end * k as f64 / samples as f64)
        .collect();
    match method {
        Method::Rk4 { steps_per_period } => {
            let steps = ((t_end / std::f64::consts::TAU) * steps_per_period as f64).ceil() as usize;
            let mut out = Vec::new();
            // RK4 on a grid that contains the sample times: steps rounded to a multiple
            let per = steps.div_ceil(samples.max(1)).max(1);
            let mut k = 0usize;
            rk4(
                |t, y, d| sys.rhs(t, y, d),
                0.0,
                y0,
                t_end,
                per * samples,
                |t, y| {
                    if k.is_multiple_of(per) {
                        out.push((t, y.to_vec()));
                    }
                    k += 1;
                },
            )?;
            Ok(out)
        }
        Method::Dop853 { rtol } => {
            let opts = Options {
                rtol,
                atol: rtol * 1e-3,
                ..Options::default()
            };
            let mut steps: Vec<DenseStep> = Vec::new();
            dop853(
                |t, y, d| sys.rhs(t, y, d),
                0.0,
                y0,
                t_end,
                &opts,
                |s| steps.push(s.clone()),
            )?;
            Ok(sample(&steps, &times))
        }
    }
}

/// Dense output at increasing times.
pub fn sample(steps: &[DenseStep], times: &[f64]) -> Vec<(f64, Vec<f64>)> {
    let mut out = Vec::with_capacity(times.len());
    let mut i = 0;
    for &t in times {
        while i + 1 < steps.len() && steps[i].t1 < t {
            i += 1;
        }
        let mut y = vec![0.0; steps[i].y0.len()];
        steps[i].eval(t, &mut y);
        out.push((t, y));
    }
    out
}
