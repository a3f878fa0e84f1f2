//! Numerical studies behind the figures: the paper's five model-1 cases, the
//! convergence of the series in μ, and a stability chart over (Ω, ν). The
//! integrations run on the generated modules, the grid on all cores.

use super::{PaperError, generated_module, model1_parameters};
use crate::analysis::{Axis, ChartRequest, Filter, OrbitProblem, Period, Start};
use crate::compile::system::Native;
use crate::model::Model;
use crate::numeric::NumericError;
use crate::numeric::floquet::{Limits, floquet};
use crate::numeric::simulate::{Method, simulate};
use crate::report::figures::{CaseFigure, ConvergenceFigure, StabilityChart};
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

fn numeric(context: String) -> impl Fn(NumericError) -> PaperError {
    move |source| PaperError::Numeric {
        context: context.clone(),
        source,
    }
}

/// A case: the series of eq. (6) against DOP853 on the exact equation from the
/// series' initial state, over four periods.
pub fn case_figure(model: &Model, case: &Case) -> Result<CaseFigure, PaperError> {
    let paper = generated_module(model, super::MODEL1_EQ6_VARIANT)?;
    let exact = generated_module(model, &model.default_variant)?;
    let params = model1_parameters(case.omega, case.nu, case.mu);
    let fail = numeric(format!("Table {} case", case.table));
    let p = paper.param_vector(&params).map_err(|e| fail(e.into()))?;
    let (_, series) = paper
        .solution
        .ok_or_else(|| PaperError::NoGeneratedSolution {
            variant: paper.variant.to_string(),
        })?;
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
        params: exact.param_vector(&params).map_err(|e| fail(e.into()))?,
    };
    let y0 = [analytic[0].1, analytic[0].2];
    let numeric = simulate(&mut sys, &y0, t_end, Method::Dop853 { rtol: 1e-12 }, n)
        .map_err(|e| fail(e.into()))?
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
) -> Result<ConvergenceFigure, PaperError> {
    use crate::compile::evaluate::{Backend, Evaluator, solution};
    let d = crate::derive::derive(model, &model.default_variant, max_order)?;
    let sol = crate::solve::solve(&d.series, &d.quasilinear)?;
    let exact = generated_module(model, &model.default_variant)?;
    let mut evals = Vec::new();
    for n in 0..=max_order {
        let mut s = sol.clone();
        for o in s.orders.iter_mut() {
            o.truncate(n as usize + 1);
        }
        s.order = n;
        let f = solution(&s, &d.scaled.parameters);
        evals.push(
            Evaluator::new(&f, &HashMap::new(), Backend::Jit)
                .map_err(|e| numeric(format!("the series through order {n}"))(e.into()))?,
        );
    }
    let mut lines: Vec<crate::report::figures::ConvergenceLine> =
        (0..=max_order).map(|n| (n, 0.0, Vec::new())).collect();
    let tau = std::f64::consts::TAU;
    for &mu in mus {
        let params = model1_parameters(omega, nu, mu);
        sol.check_parameters(&params)?;
        let fail = numeric(format!("mu = {mu}"));
        let pv: Vec<f64> = d.scaled.parameters.iter().map(|p| params[p]).collect();
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&params).map_err(|e| fail(e.into()))?,
        };
        let mut guess = [0.0; 2];
        evals[max_order as usize].call(0.0, &[], &pv, &mut guess);
        let (y0, _) = crate::numeric::floquet::periodic_orbit(&mut sys, tau, &guess)
            .map_err(|e| fail(e.into()))?;
        let grid = 64;
        let orbit = simulate(&mut sys, &y0, tau, Method::Dop853 { rtol: 1e-13 }, grid)
            .map_err(|e| fail(e.into()))?;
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
/// equation on an (Ω, ν) grid at μ: the library's chart
/// ([`crate::analysis::chart()`], all cores, the cells independent of the
/// number of threads) with the paper's choices: Newton from the leading
/// order φ₀ = sin τ/(Ω² − 1) within the default limits, orbits with
/// |y| ≥ 10 μ (far from rest) filtered.
pub fn stability_grid(
    model: &Model,
    mu: f64,
    omega: Axis,
    nu: Axis,
) -> Result<StabilityChart, PaperError> {
    let d = crate::derive::derive(model, &model.default_variant, 0)?;
    let problem = OrbitProblem::new(&d)?;
    let parse = |t: &str| crate::expr::parse(t).expect("the chart's expressions parse");
    let request = ChartRequest {
        x: omega,
        y: Some(nu),
        fixed: [("mu".to_string(), mu)].into(),
        period: Period::Forcing,
        start: Start::Expressions(vec![parse("0"), parse("1/(Omega^2 - 1)")]),
        limits: Limits::default(),
        filters: vec![Filter::MaxState(parse("10*mu"))],
        threads: None,
    };
    let chart = crate::analysis::chart(&problem, &request)?;
    let mut figure = crate::report::chart::figure(
        &chart,
        format!(
            "Model 1, exact equation, μ = {mu}: largest Floquet modulus of the 2π-periodic orbit"
        ),
    );
    figure.axes = (
        "Ω (natural over driving frequency, dimensionless)".into(),
        "ν = a/b (ellipse aspect, dimensionless)".into(),
    );
    figure.filtered_means = "far from rest (|y| ≥ 10 μ), left out".into();
    Ok(figure)
}

/// The drawing of model 1's motion: the periodic orbit of the exact equation
/// at Ω = 2.5, ν = 0.8, μ = 5 (b = ℓ/5: the ellipse visible next to the string).
pub fn motion(model: &Model) -> Result<crate::report::figures::MotionFigure, PaperError> {
    let (omega, nu, mu) = (2.5, 0.8, 5.0);
    let exact = generated_module(model, &model.default_variant)?;
    let params = model1_parameters(omega, nu, mu);
    let fail = numeric(format!("Omega = {omega}, nu = {nu}, mu = {mu}"));
    let p = exact.param_vector(&params).map_err(|e| fail(e.into()))?;
    let (_, series) = exact
        .solution
        .ok_or_else(|| PaperError::NoGeneratedSolution {
            variant: exact.variant.to_string(),
        })?;
    let mut guess = vec![0.0; exact.state.len()];
    series(0.0, &p, &mut guess);
    let mut sys = Native {
        compiled: exact,
        params: p,
    };
    let orbit = floquet(&mut sys, std::f64::consts::TAU, &guess).map_err(|e| fail(e.into()))?;
    let samples = super::motion::orbit_samples(exact, &params, &orbit.initial, "motion")?;
    let sketch = super::motion::Sketch {
        anchor: ["a*cos(omega*t)", "b*sin(omega*t)"],
        links: &[],
        free: &[("omega", 1.0), ("M", 1.0), ("ell", 1.0)],
    };
    super::motion::motion_figure(
        model,
        format!(
            "Model 1: one period of the periodic orbit of the exact equation (Ω = {omega}, ν = {nu}, μ = {mu}, ℓ = 1)"
        ),
        &params,
        &sketch,
        |tau| Ok(super::motion::at_tau(&samples, tau)),
    )
}
