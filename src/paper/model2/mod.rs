//! Model 2 of the paper (rigid body on a spring, eqs. 9–23): its closed-form
//! periodic solution, the four cases of section 4.2 (Figs. 14–33) and a
//! stability chart over (σ, b).
//!
//! Each case is computed three ways: the closed-form series (through μ⁻¹, Φ's
//! Hill operator as a series in b through b²), RK4 on the exact equations from
//! the series' state at τ = 0 (the paper's check), and the 2π-periodic orbit
//! of the exact equations by shooting from the series, with its Floquet
//! multipliers. The case parameters are read from `paper/cases_model2.toml`.

pub mod report;

use super::{PaperError, generated_module, reference_files};
use crate::analysis::{Axis, ChartRequest, Filter, Period, Start};
use crate::compile::evaluate::{Backend, Evaluator, solution};
use crate::compile::native::Compiled;
use crate::compile::system::Native;
use crate::model::{Model, ModelError};
use crate::numeric::NumericError;
use crate::numeric::floquet::{FloquetOrbit, Limits, floquet};
use crate::numeric::simulate::{Method, simulate};
use crate::report::figures::{Curve, CurveStyle, StabilityChart, StatePanel};
use crate::solve::{PeriodicSolution, SolveOptions};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::TAU;
use toml::Spanned;

/// The closed form of the figures: order in 1/μ, and Φ's series in b.
pub const ORDER: i64 = 1;
/// The bookkeeping parameter of Φ's Hill operator and its order.
pub const PARAMETRIC: (&str, u32) = ("b", 2);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCases {
    mu: Spanned<Vec<f64>>,
    common: Spanned<BTreeMap<String, f64>>,
    list: Vec<RawCase>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: String,
    shape: String,
    values: Spanned<BTreeMap<String, f64>>,
}

/// One case: its name (i–iv), the ellipse's shape, every parameter but μ.
#[derive(Clone, Debug)]
pub struct Case {
    /// `i`, `ii`, …
    pub name: String,
    /// E.g. `b = 2a`.
    pub shape: String,
    /// The scaled parameters except μ.
    pub values: BTreeMap<String, f64>,
}

/// The cases of a case file, each computed at every μ of `mu`.
#[derive(Clone, Debug)]
pub struct Cases {
    /// The file they were read from.
    pub file: String,
    /// The values of μ.
    pub mu: Vec<f64>,
    /// The cases.
    pub list: Vec<Case>,
}

/// The cases of `paper/*.toml` for this model (`None`: no file has any).
pub fn load_cases(model: &Model) -> Result<Option<Cases>, PaperError> {
    let mu_name = &model.scaling.large_parameter;
    let wanted: Vec<&String> = model
        .scaling
        .parameters
        .iter()
        .filter(|p| *p != mu_name)
        .collect();
    for (file, src, raw) in reference_files(model)? {
        let Some(c) = raw.cases else { continue };
        let err = |off: usize, field: &str, message: String| -> PaperError {
            ModelError::at(&file, &src, Some(off), field, message).into()
        };
        if c.mu.get_ref().is_empty() || c.mu.get_ref().iter().any(|m| !(m.is_finite() && *m > 0.0))
        {
            return Err(err(
                c.mu.span().start,
                "cases.mu",
                "a list of positive values of μ".into(),
            ));
        }
        let mut list = Vec::new();
        for (i, rc) in c.list.iter().enumerate() {
            let field = format!("cases.list[{i}].values");
            let mut values = c.common.get_ref().clone();
            for (k, v) in rc.values.get_ref() {
                values.insert(k.clone(), *v);
            }
            let at = rc.values.span().start;
            if let Some((k, _)) = values.iter().find(|(_, v)| !v.is_finite()) {
                return Err(err(at, &field, format!("{k} is not finite")));
            }
            if let Some(k) = values.keys().find(|k| !wanted.contains(k)) {
                return Err(err(
                    at,
                    &field,
                    format!(
                        "'{k}' is not a scaled parameter other than {mu_name} ({})",
                        wanted
                            .iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            if let Some(k) = wanted.iter().find(|k| !values.contains_key(k.as_str())) {
                return Err(err(at, &field, format!("no value for {k}")));
            }
            list.push(Case {
                name: rc.name.clone(),
                shape: rc.shape.clone(),
                values,
            });
        }
        return Ok(Some(Cases {
            file,
            mu: c.mu.get_ref().clone(),
            list,
        }));
    }
    Ok(None)
}

/// The closed-form periodic solution and a compiled evaluator of it.
pub struct ClosedForm {
    /// The solution (order [`ORDER`], Φ's Hill operator through b^K).
    pub solution: PeriodicSolution,
    /// The scaled parameters, in the order the evaluator takes them.
    pub parameters: Vec<String>,
    evaluator: Evaluator,
}

impl ClosedForm {
    /// Derive and solve model 2 (variant `exact`) through μ^-order with Φ's Hill
    /// operator as a series in `parametric`.
    pub fn new(model: &Model, order: i64, parametric: (&str, u32)) -> Result<Self, PaperError> {
        let v = &model.default_variant;
        let d = crate::derive::derive(model, v, order)?;
        let options = SolveOptions {
            parametric: Some((parametric.0.to_string(), parametric.1)),
            harmonic_balance: None,
        };
        let next = || crate::derive::derive(model, v, order + 1);
        let sol = crate::solve::solve_fixing_constants(&d, &options, None, next)??;
        let f = solution(&sol, &d.scaled.parameters);
        let evaluator =
            Evaluator::new(&f, &HashMap::new(), Backend::Jit).map_err(|e| PaperError::Numeric {
                context: "model 2's closed-form solution".into(),
                source: e.into(),
            })?;
        Ok(ClosedForm {
            solution: sol,
            parameters: d.scaled.parameters.clone(),
            evaluator,
        })
    }

    /// The series' state (coordinates, velocities) at τ; an error at a resonance.
    pub fn state(
        &mut self,
        tau: f64,
        params: &HashMap<String, f64>,
    ) -> Result<Vec<f64>, PaperError> {
        let pv: Vec<f64> = self.parameters.iter().map(|p| params[p]).collect();
        let mut out = vec![0.0; self.evaluator.outputs()];
        self.evaluator.call(tau, &[], &pv, &mut out);
        Ok(out)
    }
}

/// A case computed at one μ.
#[derive(Clone, Debug)]
pub struct CaseRun {
    /// The case's name (i–iv).
    pub name: String,
    /// The ellipse's shape.
    pub shape: String,
    /// All scaled parameters, μ included.
    pub params: BTreeMap<String, f64>,
    /// Samples (τ, state) of the closed-form series over four periods.
    pub series: Vec<(f64, Vec<f64>)>,
    /// RK4 on the exact equations from the series' state at τ = 0.
    pub rk4: Vec<(f64, Vec<f64>)>,
    /// The periodic orbit of the exact equations (DOP853), same times.
    pub orbit: Vec<(f64, Vec<f64>)>,
    /// The orbit's Floquet multipliers.
    pub floquet: FloquetOrbit,
    /// Per coordinate, max over τ of |series − periodic orbit|.
    pub gap: Vec<f64>,
    /// Per coordinate, max over τ of |RK4 − periodic orbit|.
    pub rk4_gap: Vec<f64>,
}

fn numeric(context: String) -> impl Fn(NumericError) -> PaperError {
    move |source| PaperError::Numeric {
        context: context.clone(),
        source,
    }
}

/// Samples per run (over four periods) and RK4 steps per period.
const SAMPLES: usize = 800;
pub(crate) const RK4_STEPS: usize = 4000;

fn max_gap(a: &[(f64, Vec<f64>)], b: &[(f64, Vec<f64>)], n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x.1[i] - y.1[i]).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// The case at μ: series, RK4 from the series, periodic orbit and multipliers.
pub fn run_case(
    cf: &mut ClosedForm,
    exact: &'static Compiled,
    case: &Case,
    mu: f64,
    mu_name: &str,
) -> Result<CaseRun, PaperError> {
    let mut params: BTreeMap<String, f64> = case.values.clone();
    params.insert(mu_name.to_string(), mu);
    let hp: HashMap<String, f64> = params.clone().into_iter().collect();
    cf.solution.check_parameters(&hp)?;
    let fail = numeric(format!("case ({}) at {mu_name} = {mu}", case.name));
    let t_end = 4.0 * TAU;
    let times: Vec<f64> = (0..=SAMPLES)
        .map(|k| t_end * k as f64 / SAMPLES as f64)
        .collect();
    let series = times
        .iter()
        .map(|t| Ok((*t, cf.state(*t, &hp)?)))
        .collect::<Result<Vec<_>, PaperError>>()?;
    let mut sys = Native {
        compiled: exact,
        params: exact.param_vector(&hp).map_err(|e| fail(e.into()))?,
    };
    let y0 = series[0].1.clone();
    let rk4 = simulate(
        &mut sys,
        &y0,
        t_end,
        Method::Rk4 {
            steps_per_period: RK4_STEPS,
        },
        SAMPLES,
    )
    .map_err(|e| fail(e.into()))?;
    let orbit_fl = floquet(&mut sys, TAU, &y0).map_err(|e| fail(e.into()))?;
    let orbit = simulate(
        &mut sys,
        &orbit_fl.initial,
        t_end,
        Method::Dop853 { rtol: 1e-12 },
        SAMPLES,
    )
    .map_err(|e| fail(e.into()))?;
    let n = exact.state.len() / 2;
    let all_finite = |s: &[(f64, Vec<f64>)]| s.iter().all(|p| p.1.iter().all(|v| v.is_finite()));
    if !(all_finite(&series) && all_finite(&rk4) && all_finite(&orbit)) {
        return Err(fail(NumericError::NotFinite(
            "a trajectory is not finite".into(),
        )));
    }
    Ok(CaseRun {
        name: case.name.clone(),
        shape: case.shape.clone(),
        params,
        gap: max_gap(&series, &orbit, n),
        rk4_gap: max_gap(&rk4, &orbit, n),
        series,
        rk4,
        orbit,
        floquet: orbit_fl,
    })
}

/// The rows of a case's figure: each coordinate at each μ.
pub fn case_panels(runs: &[CaseRun], symbols: &[&str], mu_name: &str) -> Vec<StatePanel> {
    let mut out = Vec::new();
    for run in runs {
        let mu = run.params[mu_name];
        for (i, s) in symbols.iter().enumerate() {
            let n = symbols.len();
            let curve = |label: &str, style, pts: &[(f64, Vec<f64>)]| Curve {
                label: label.to_string(),
                style,
                points: pts.iter().map(|p| (p.0, p.1[i], p.1[n + i])).collect(),
            };
            out.push(StatePanel {
                symbol: s.to_string(),
                caption: format!("μ = {mu}, series gap {:.1e}", run.gap[i]),
                curves: vec![
                    curve("closed-form series", CurveStyle::Line, &run.series),
                    curve("RK4 from the series' state", CurveStyle::Dots, &run.rk4),
                    curve("periodic orbit (shooting)", CurveStyle::Dashed, &run.orbit),
                ],
            });
        }
    }
    out
}

/// The samples of a case's runs as CSV: case, μ, τ, then the state of the
/// series, of RK4 and of the periodic orbit (a zero printed without sign).
pub fn case_csv(runs: &[CaseRun], state: &[&str], mu_name: &str) -> String {
    let mut o = format!("case,{mu_name},tau");
    for src in ["series", "rk4", "orbit"] {
        for s in state {
            o += &format!(",{src}_{s}");
        }
    }
    o += "\n";
    for run in runs {
        let mu = run.params[mu_name];
        for ((s, r), p) in run.series.iter().zip(&run.rk4).zip(&run.orbit) {
            o += &format!("{},{mu},{:.6}", run.name, s.0);
            for v in s.1.iter().chain(&r.1).chain(&p.1) {
                // (+ 0.0: a zero prints as 0, whatever its sign)
                o += &format!(",{:.10e}", v + 0.0);
            }
            o += "\n";
        }
    }
    o
}

/// Newton's limits in a survey: an orbit near the series needs 3–5 iterations
/// of about 150 steps; near a resonance of the series there is none to find.
const SURVEY: Limits = Limits {
    iterations: 12,
    steps: 3000,
    rtol: crate::numeric::floquet::RTOL,
};

/// The stability chart over (σ-like `x`, b-like `y`), the other parameters at
/// `base`: the library's chart ([`crate::analysis::chart()`], all cores) from
/// the closed form at each cell (the model's `[solve] parametric`, through
/// μ⁻¹), within at most 12 Newton iterations of 3000 steps; an orbit farther than `far` (max norm) from the
/// series is another, coexisting orbit and is filtered. `title`, `axes` and
/// `marks` are the figure's.
pub fn stability_chart(
    model: &Model,
    base: &BTreeMap<String, f64>,
    (x, y): (Axis, Axis),
    far: f64,
    (title, axes, marks): (String, (String, String), Vec<(f64, String)>),
) -> Result<StabilityChart, PaperError> {
    let d = crate::derive::derive(model, &model.default_variant, ORDER)?;
    let problem = crate::analysis::OrbitProblem::new(&d)?;
    let request = ChartRequest {
        fixed: base
            .iter()
            .filter(|(k, _)| **k != x.name && **k != y.name)
            .map(|(k, v)| (k.clone(), *v))
            .collect(),
        x,
        y: Some(y),
        period: Period::Forcing,
        start: Start::Series,
        limits: SURVEY,
        filters: vec![Filter::MaxShift(far)],
        threads: None,
    };
    let chart = crate::analysis::chart(&problem, &request)?;
    let mut figure = crate::report::chart::figure(&chart, title);
    figure.axes = axes;
    figure.marks = marks;
    figure.filtered_means = "another orbit, far from the series".into();
    Ok(figure)
}

/// The generated module of model 2's default variant.
pub fn exact_module(model: &Model) -> Result<&'static Compiled, PaperError> {
    generated_module(model, &model.default_variant)
}
