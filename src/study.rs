//! Numerical studies behind the figures: the paper's five model-1 cases, the
//! convergence of the series in μ, and a stability chart over (Ω, ν). The
//! integrations run on the generated modules, the grid on all cores.

use crate::analysis::floquet;
use crate::figures::{CaseFigure, ConvergenceFigure, StabilityCell, StabilityChart};
use crate::integrate::{DenseStep, Options, dop853, rk4};
use crate::model::Model;
use crate::native::Compiled;
use crate::system::{Native, System};
use std::collections::HashMap;

/// One of the paper's model-1 cases (its Tables 1–5).
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Table of the paper.
    pub table: u32,
    /// Ω.
    pub omega: f64,
    /// ν.
    pub nu: f64,
    /// μ.
    pub mu: f64,
}

/// A representative row of each of Tables 1–5.
pub const CASES: [Case; 5] = [
    Case {
        table: 1,
        omega: 2.5,
        nu: 0.0,
        mu: 5000.0,
    },
    Case {
        table: 2,
        omega: 2.5,
        nu: 1.0,
        mu: 5000.0,
    },
    Case {
        table: 3,
        omega: 2.5,
        nu: 1.5,
        mu: 5000.0,
    },
    Case {
        table: 4,
        omega: 1.5,
        nu: 0.5,
        mu: 1250.0,
    },
    Case {
        table: 5,
        omega: 2.5,
        nu: 0.5,
        mu: 1250.0,
    },
];

/// Integration method of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Fixed-step RK4 with this many steps per unit... per 2π of time.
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
) -> Result<Vec<(f64, Vec<f64>)>, crate::integrate::IntegrateError> {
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

fn module(model: &Model, variant: &str) -> Result<&'static Compiled, String> {
    crate::native::find(model, variant).ok_or_else(|| {
        format!(
            "the generated module of {} ({variant}) is stale: run `pendula generate` and rebuild",
            model.name
        )
    })
}

fn params_of(c: &Case) -> HashMap<String, f64> {
    [("Omega", c.omega), ("nu", c.nu), ("mu", c.mu)]
        .iter()
        .map(|(k, v)| (k.to_string(), *v))
        .collect()
}

/// A case: the series of eq. (6) against DOP853 on the exact equation from the
/// series' initial state, over four periods.
pub fn case_figure(model: &Model, case: &Case) -> Result<CaseFigure, String> {
    let paper = module(model, "paper")?;
    let exact = module(model, &model.default_variant)?;
    let params = params_of(case);
    let p = paper.param_vector(&params)?;
    let (_, series) = paper.solution.ok_or("no generated solution of eq. (6)")?;
    let t_end = 4.0 * std::f64::consts::TAU;
    let n = 800;
    let analytic: Vec<(f64, f64, f64)> = (0..=n)
        .map(|k| {
            let t = t_end * k as f64 / n as f64;
            let mut o = [0.0; 2];
            series(t, &p, &mut o);
            (t, o[0], o[1])
        })
        .collect();
    let mut sys = Native {
        compiled: exact,
        params: exact.param_vector(&params)?,
    };
    let y0 = [analytic[0].1, analytic[0].2];
    let numeric = simulate(&mut sys, &y0, t_end, Method::Dop853 { rtol: 1e-12 }, n)
        .map_err(|e| e.to_string())?
        .into_iter()
        .map(|(t, y)| (t, y[0], y[1]))
        .collect();
    Ok(CaseFigure {
        title: format!(
            "Model 1, case of Table {}: Ω = {}, ν = {}, μ = {}",
            case.table, case.omega, case.nu, case.mu
        ),
        analytic_label: "series of eq. (6) through μ^-3".into(),
        numeric_label: "exact equation, DOP853 (rtol 1e-12)".into(),
        analytic,
        numeric,
    })
}

/// Largest |series through μ^-N − periodic orbit| over τ, for N = 0..=max_order
/// and each μ, at Ω and ν; the series from Symbolica's JIT (this thread), the
/// orbit from the generated exact module. Returns the figure.
pub fn convergence(
    model: &Model,
    omega: f64,
    nu: f64,
    mus: &[f64],
    max_order: i64,
) -> Result<ConvergenceFigure, String> {
    use crate::evaluate::{Backend, Evaluator, solution};
    let d = crate::derive::derive(model, &model.default_variant, max_order)
        .map_err(|e| e.to_string())?;
    let sol = crate::perturbation::solve(&d.series, &d.quasilinear).map_err(|e| e.to_string())?;
    let exact = module(model, &model.default_variant)?;
    let mut evals = Vec::new();
    for n in 0..=max_order {
        let mut s = sol.clone();
        for o in s.orders.iter_mut() {
            o.truncate(n as usize + 1);
        }
        s.order = n;
        let f = solution(&s, &d.scaled.parameters);
        evals.push(Evaluator::new(&f, &HashMap::new(), Backend::Jit).map_err(|e| e.to_string())?);
    }
    let mut lines: Vec<crate::figures::ConvergenceLine> =
        (0..=max_order).map(|n| (n, 0.0, Vec::new())).collect();
    let tau = std::f64::consts::TAU;
    for &mu in mus {
        let params: HashMap<String, f64> = [("Omega", omega), ("nu", nu), ("mu", mu)]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
        sol.check_parameters(&params).map_err(|e| e.to_string())?;
        let pv: Vec<f64> = d.scaled.parameters.iter().map(|p| params[p]).collect();
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&params)?,
        };
        let mut guess = [0.0; 2];
        evals[max_order as usize].call(0.0, &[], &pv, &mut guess);
        let (y0, _) = crate::analysis::periodic_orbit(&mut sys, tau, &guess)
            .map_err(|e| format!("mu = {mu}: {e}"))?;
        let grid = 64;
        let orbit = simulate(&mut sys, &y0, tau, Method::Dop853 { rtol: 1e-13 }, grid)
            .map_err(|e| e.to_string())?;
        for (n, ev) in evals.iter_mut().enumerate() {
            let mut gap: f64 = 0.0;
            for (t, y) in &orbit {
                let mut q = [0.0; 2];
                ev.call(*t, &[], &pv, &mut q);
                gap = gap.max((q[0] - y[0]).abs());
            }
            lines[n].2.push((mu, gap));
        }
    }
    // least-squares slope of log(error) against log(μ), above the integrator's floor
    for l in lines.iter_mut() {
        let pts: Vec<(f64, f64)> =
            l.2.iter()
                .filter(|p| p.1 > 1e-11)
                .map(|p| (p.0.ln(), p.1.ln()))
                .collect();
        let m = pts.len() as f64;
        if m >= 2.0 {
            let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let (mx, my) = (sx / m, sy / m);
            let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
                (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx).powi(2))
            });
            l.1 = num / den;
        }
    }
    Ok(ConvergenceFigure {
        title: format!(
            "Model 1, exact equation: error of the series through μ^-N (Ω = {omega}, ν = {nu})"
        ),
        lines,
    })
}

/// The largest Floquet modulus of the 2π-periodic orbit of the exact model-1
/// equation on an (Ω, ν) grid at μ, computed on `threads` threads through the
/// generated module; `None` where shooting finds no orbit.
pub fn stability_grid(
    model: &Model,
    mu: f64,
    omegas: &[f64],
    nus: &[f64],
    threads: usize,
) -> Result<StabilityChart, String> {
    let exact = module(model, &model.default_variant)?;
    let cells: Vec<(usize, usize)> = (0..nus.len())
        .flat_map(|j| (0..omegas.len()).map(move |i| (i, j)))
        .collect();
    let results = crate::system::parallel_map(&cells, threads, |&(i, j)| {
        let (om, nu) = (omegas[i], nus[j]);
        let params: HashMap<String, f64> = [("Omega", om), ("nu", nu), ("mu", mu)]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
        let v = match exact.param_vector(&params) {
            Err(_) => StabilityCell::Failed,
            Ok(p) => {
                let mut sys = Native {
                    compiled: exact,
                    params: p,
                };
                // leading order φ₀ = sin τ/(Ω² − 1) as the guess
                let guess = [0.0, 1.0 / (om * om - 1.0)];
                match floquet(&mut sys, std::f64::consts::TAU, &guess) {
                    Err(_) => StabilityCell::Failed,
                    Ok(o) if o.initial.iter().all(|x| x.abs() < 10.0 * mu) => {
                        StabilityCell::Modulus(o.largest())
                    }
                    Ok(_) => StabilityCell::Filtered,
                }
            }
        };
        (i, j, v)
    });
    let mut values = vec![vec![StabilityCell::Failed; omegas.len()]; nus.len()];
    for (i, j, v) in results {
        values[j][i] = v;
    }
    Ok(StabilityChart {
        title: format!(
            "Model 1, exact equation, μ = {mu}: largest Floquet modulus of the 2π-periodic orbit"
        ),
        omega: omegas.to_vec(),
        nu: nus.to_vec(),
        values,
        filtered_means: "orbit far from rest (|y| > 10 μ), left out".into(),
    })
}
