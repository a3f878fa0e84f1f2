//! Model 2's part of `pendula reproduce`: its closed-form solution, the four
//! cases with their figures and data, the stability chart over (σ, b), the
//! drawing of the motion, and the report's paragraphs.

use super::{
    CaseRun, Cases, ClosedForm, ORDER, PARAMETRIC, exact_module, run_case, stability_chart,
};
use crate::analysis::Axis;
use crate::compile::native::Compiled;
use crate::compile::system::Native;
use crate::model::Model;
use crate::numeric::floquet::{floquet, perturbed_deviation};
use crate::paper::PaperError;
use crate::paper::motion::{Sketch, at_tau, motion_figure, orbit_samples};
use crate::paper::reproduce::{Output, figure_error, figure_paragraph, tongues};
use crate::report::figures::{StabilityCell, StabilityChart, StateFigure};
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::TAU;

/// What model 2's section adds to the report.
pub struct Section {
    /// The report's section (Markdown).
    pub text: String,
    /// Lines for the findings.
    pub findings: String,
}

/// The suspension point O₁ and the spring's end, in the model file's symbols.
pub const SKETCH: Sketch<'static> = Sketch {
    anchor: ["a*cos(omega*t)", "b*sin(omega*t)"],
    links: &[[
        "a*cos(omega*t) + (d + beta)*sin(theta)",
        "b*sin(omega*t) + (d + beta)*cos(theta)",
    ]],
    free: &[("omega", 1.0), ("M", 1.0)],
};

/// Coordinates' symbols in the figures.
const SYMBOLS: [&str; 3] = ["β", "Θ", "Φ"];

/// Periods of the long integrations that confirm the verdicts.
const LONG: usize = 200;
/// Periods of the long integration of the unstable orbit.
const UNSTABLE_PERIODS: usize = 80;

fn fmt_params(p: &BTreeMap<String, f64>) -> String {
    p.iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Everything of model 2: files into `o`, the section's text.
pub(in crate::paper) fn section(
    o: &mut Output,
    m: &Model,
    cases: &Cases,
) -> Result<Section, PaperError> {
    let mut cf = ClosedForm::new(m, ORDER, PARAMETRIC)?;
    let exact = exact_module(m)?;
    let mu_name = m.scaling.large_parameter.clone();
    let mut text = closed_form_files(o, m, &cf, &mu_name);
    text += &cases_header(cases);
    let mut parts = Parts::default();
    let moderate_run = run_cases(o, &mut parts, &mut cf, exact, cases, &mu_name)?;
    text += &parts.table;
    text += "\n";
    let base = chart_parameters(cases, &mu_name);
    chart(o, &mut parts, m, (&mut cf, exact), &base, &mu_name)?;
    if let Some(run) = moderate_run {
        parts.figures += &motion(o, m, exact, &run)?;
    }
    text += "\n";
    text += &parts.figures;
    Ok(Section {
        text,
        findings: parts.findings,
    })
}

/// The section's pieces, filled in by the cases, the chart and the motion.
#[derive(Default)]
struct Parts {
    /// Rows of the cases' table.
    table: String,
    figures: String,
    findings: String,
}

/// The closed form's files; returns its paragraph.
fn closed_form_files(o: &mut Output, m: &Model, cf: &ClosedForm, mu_name: &str) -> String {
    let v = &m.default_variant;
    let stem = format!("solutions/{}.{v}.{}{}", m.name, PARAMETRIC.0, PARAMETRIC.1);
    let sol = &cf.solution;
    o.solution(&stem, sol, (&m.name, v));
    format!(
        "### Model 2: periodic solution\n\nThe closed form through {mu_name}^-{ORDER}, with Φ's Hill operator (it meets β₀(τ), which holds b sin τ) as a series in {} through {}^{} ([txt]({stem}.txt) [tex]({stem}.tex) [json]({stem}.json)); {} resonant denominators named.\n\n",
        PARAMETRIC.0,
        PARAMETRIC.0,
        PARAMETRIC.1,
        sol.resonances.len(),
    )
}

/// The cases' paragraph and the head of their table.
fn cases_header(cases: &Cases) -> String {
    format!(
        "### Model 2: the four cases of section 4.2\n\nThe paper gives the shape of each ellipse and μ = 2500 only; the other values are chosen here and recorded in `{}`: {} (lengths in units of h). Each case is computed at μ = {}. Curves: the closed-form series (line), RK4 on the exact equations from the series' state at τ = 0 ({} steps per period, the paper's check; dots), and the 2π-periodic orbit of the exact equations found by shooting from the series (DOP853; dashed). The verdict is that of the orbit's Floquet multipliers, confirmed by integrating the orbit moved by 1e-8 in every component over {LONG} periods.\n\n| case | shape | μ | series − orbit: β, Θ, Φ | RK4 − orbit: β, Θ, Φ | max \\|Θ\\|, \\|Φ\\| on the orbit | \\|λ\\|max | verdict | deviation after {LONG} periods / 1e-8 |\n|---|---|---|---|---|---|---|---|---|\n",
        file_name(&cases.file),
        fmt_params(
            &cases.list[0]
                .values
                .iter()
                .filter(|(k, _)| *k != "a" && *k != "b")
                .map(|(k, v)| (k.clone(), *v))
                .collect()
        ),
        cases
            .mu
            .iter()
            .map(|m| m.to_string())
            .collect::<Vec<_>>()
            .join(" and "),
        super::RK4_STEPS
    )
}

/// "stable" or "unstable" by the Floquet multipliers.
fn verdict(run: &CaseRun) -> &'static str {
    if run.floquet.stable(1e-6) {
        "stable"
    } else {
        "unstable"
    }
}

/// Every case at every μ: the table's rows, the figures, the findings;
/// returns case (ii)'s run at the largest μ, for the motion figure.
fn run_cases(
    o: &mut Output,
    parts: &mut Parts,
    cf: &mut ClosedForm,
    exact: &'static Compiled,
    cases: &Cases,
    mu_name: &str,
) -> Result<Option<CaseRun>, PaperError> {
    let state: Vec<String> = exact.state.iter().map(|s| s.to_string()).collect();
    let state: Vec<&str> = state.iter().map(|s| s.as_str()).collect();
    let mut moderate_run = None;
    // (stable, long-integration deviation / 1e-8) of every run
    let mut verdicts: Vec<(bool, f64)> = Vec::new();
    // the largest series gap in Φ at the largest μ: (gap, μ, case)
    let mu_top = cases.mu.iter().copied().fold(0.0, f64::max);
    let mut phi_gap = (0.0f64, mu_top, String::new(), f64::NAN);
    for (k, case) in cases.list.iter().enumerate() {
        let fstem = format!("figures/model2_case{}", k + 1);
        let mut runs = Vec::new();
        for mu in &cases.mu {
            let run =
                run_case(cf, exact, case, *mu, mu_name).map_err(|e| figure_error(&fstem, e))?;
            let worst = long_deviation(exact, &run, &fstem)?;
            verdicts.push((run.floquet.stable(1e-6), worst));
            if *mu == mu_top && case.values.get(PARAMETRIC.0) == Some(&0.0) {
                phi_gap.3 = run.gap[2];
            }
            if *mu == mu_top && run.gap[2] > phi_gap.0 {
                phi_gap.0 = run.gap[2];
                phi_gap.2 = format!("case ({})", case.name);
            }
            parts.table += &table_row(case, *mu, &run, worst);
            if case.values.get("a") == Some(&0.0) {
                parts.findings += &vertical_finding(case, *mu, &run);
            }
            runs.push(run);
        }
        parts.figures += &case_figure(o, case, &fstem, &runs, (&state, mu_name))?;
        if k == 1 {
            moderate_run = runs.last().cloned();
        }
    }
    let (n_stable, n_all) = (verdicts.iter().filter(|v| v.0).count(), verdicts.len());
    let worst_dev = verdicts.iter().map(|v| v.1).fold(0.0, f64::max);
    parts.findings += &format!(
        "- Model 2, the four cases (parameters chosen here, see the model-2 section): {n_stable} of the {n_all} periodic orbits (four cases, {} values of μ) are stable by their Floquet multipliers; the largest deviation of a long integration ({LONG} periods, start moved by 1e-8) is {worst_dev:.1} × 1e-8. At μ = {} the series' largest gap to the orbit in Φ is {:.1e} ({}) against {:.1e} where {} = 0 (where the series in {} is exact): the gap is that of the cut after {}^{}, not of the series in 1/μ.\n",
        cases.mu.len(),
        phi_gap.1,
        phi_gap.0,
        phi_gap.2,
        phi_gap.3,
        PARAMETRIC.0,
        PARAMETRIC.0,
        PARAMETRIC.0,
        PARAMETRIC.1,
    );
    Ok(moderate_run)
}

/// The largest deviation, in units of 1e-8, of the orbit moved by 1e-8 in
/// every component after [`LONG`] periods.
fn long_deviation(exact: &'static Compiled, run: &CaseRun, stem: &str) -> Result<f64, PaperError> {
    let mut sys = Native {
        compiled: exact,
        params: exact
            .param_vector(&run.params.clone().into_iter().collect())
            .map_err(|e| numeric(stem, e.into()))?,
    };
    let dev = perturbed_deviation(&mut sys, TAU, &run.floquet.initial, 1e-8, LONG)
        .map_err(|e| numeric(stem, e.into()))?;
    Ok(dev.iter().fold(0.0f64, |a, b| a.max(*b)) / 1e-8)
}

/// The largest |coordinate `i`| over the orbit.
fn orbit_amplitude(run: &CaseRun, i: usize) -> f64 {
    run.orbit.iter().map(|p| p.1[i].abs()).fold(0.0, f64::max)
}

/// A case's row of the table at one μ.
fn table_row(case: &super::Case, mu: f64, run: &CaseRun, worst: f64) -> String {
    format!(
        "| ({}) | {} | {mu} | {:.1e}, {:.1e}, {:.1e} | {:.1e}, {:.1e}, {:.1e} | {:.2e}, {:.2e} | {:.9} | {} | {worst:.1} |\n",
        case.name,
        case.shape,
        run.gap[0],
        run.gap[1],
        run.gap[2],
        run.rk4_gap[0],
        run.rk4_gap[1],
        run.rk4_gap[2],
        orbit_amplitude(run, 1),
        orbit_amplitude(run, 2),
        run.floquet.largest(),
        verdict(run),
    )
}

/// The paper's claim for a = 0 (Θ = Φ = 0) against the series and the orbit.
fn vertical_finding(case: &super::Case, mu: f64, run: &CaseRun) -> String {
    let series_amp = |i: usize| run.series.iter().map(|p| p.1[i].abs()).fold(0.0, f64::max);
    let amp = |i| orbit_amplitude(run, i);
    let largest = [series_amp(1), series_amp(2), amp(1), amp(2)]
        .into_iter()
        .fold(0.0, f64::max);
    let holds = if largest < 1e-12 {
        "Θ = Φ = 0 holds, as the paper says (the vertical motion of the suspension point leaves the body hanging straight)"
    } else {
        "Θ = Φ = 0, as the paper says, does not hold"
    };
    format!(
        "- Case ({}) ({}), μ = {mu}: {holds}: the largest |Θ|, |Φ| are {:.1e}, {:.1e} in the series and {:.1e}, {:.1e} on the periodic orbit; that orbit is {} (|λ|max = {:.9}).\n",
        case.name,
        case.shape,
        series_amp(1),
        series_amp(2),
        amp(1),
        amp(2),
        verdict(run),
        run.floquet.largest()
    )
}

/// A case's figure and CSV over all μ; returns its paragraph.
fn case_figure(
    o: &mut Output,
    case: &super::Case,
    fstem: &str,
    runs: &[CaseRun],
    (state, mu_name): (&[&str], &str),
) -> Result<String, PaperError> {
    let fig = StateFigure {
        title: format!(
            "Model 2, case ({}) {}: {}",
            case.name,
            case.shape,
            fmt_params(&case.values)
        ),
        time: "τ = ωt".into(),
        panels: super::case_panels(runs, &SYMBOLS, mu_name),
    };
    o.figure(fstem, &fig)?;
    o.text(
        &format!("{fstem}.csv"),
        super::case_csv(runs, state, mu_name),
    );
    Ok(figure_paragraph(
        &format!("Model 2, case ({}): {}", case.name, case.shape),
        &format!("model 2 case {}", case.name),
        fstem,
        &format!(
            "β(τ), Θ(τ), Φ(τ) and their phase portraits at each μ (the paper's Figs. 14–33); data in [{fstem}.csv]({fstem}.csv)."
        ),
    ))
}

/// The chart's fixed parameters: case (i)'s, the smallest μ, a = 0.1.
fn chart_parameters(cases: &Cases, mu_name: &str) -> BTreeMap<String, f64> {
    let mut base: BTreeMap<String, f64> = cases.list[0].values.clone();
    let mu_chart = cases.mu.iter().copied().fold(f64::INFINITY, f64::min);
    base.insert(mu_name.to_string(), mu_chart);
    base.insert("a".into(), 0.1);
    base
}

/// Φ's parametric resonances 2σ₀ = n, σ₀² = σ² G/(G + γ), as σ and a label.
fn resonance_marks(base: &BTreeMap<String, f64>) -> Vec<(f64, String)> {
    let (g, gamma) = (base["G"], base["gamma"]);
    (1..=4)
        .map(|n| {
            let s = 0.5 * n as f64 * ((g + gamma) / g).sqrt();
            let forced = if n % 2 == 0 {
                format!(", σ₀ = {}", n / 2)
            } else {
                String::new()
            };
            (s, format!("2σ₀ = {n}{forced}"))
        })
        .collect()
}

/// The stability chart over (σ, b), with its most unstable orbit confirmed.
fn chart(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    (cf, exact): (&mut ClosedForm, &'static Compiled),
    base: &BTreeMap<String, f64>,
    mu_name: &str,
) -> Result<(), PaperError> {
    let chart_stem = "figures/model2_stability";
    let marks = resonance_marks(base);
    let fixed: BTreeMap<String, f64> = base
        .iter()
        .filter(|(k, _)| *k != "sigma" && *k != "b")
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    let axis = |name: &str, from, to, n| Axis {
        name: name.into(),
        from,
        to,
        n,
    };
    // σ = 0.2, 0.2125, …, 3; b = 0, 0.02, …, 0.3
    let grid = (axis("sigma", 0.2, 3.0, 225), axis("b", 0.0, 0.3, 16));
    let figure = (
        format!(
            "Model 2, exact equations, {mu_name} = {}, a = {}: largest Floquet modulus of the 2π-periodic orbit",
            base[mu_name], base["a"]
        ),
        (
            "σ (body-rotation frequency parameter, J σ² = M h (G + γ), dimensionless)".into(),
            "b (vertical half-axis of the ellipse, units of h)".into(),
        ),
        marks.clone(),
    );
    let chart =
        stability_chart(m, base, grid, 0.5, figure).map_err(|e| figure_error(chart_stem, e))?;
    o.figure(chart_stem, &chart)?;
    let (sigmas, bs) = (&chart.x, &chart.y);
    let top = bs[bs.len() - 1];
    let list = tongues(&chart, top);
    let (filtered, failed) = chart.counts();
    let unstable = match most_unstable(&chart, marks[1].0) {
        Some(cell) => confirm_unstable(parts, (cf, exact), base, cell, marks[0].0)?,
        None => String::new(),
    };
    parts.figures += &figure_paragraph(
        "Model 2, stability chart",
        "model 2 stability",
        chart_stem,
        &format!(
            "Newton from the closed-form series at each cell, {} cells over σ ∈ [{:.2}, {:.2}] and b ∈ [0, {top:.2}], at {}. Marks: Φ's parametric resonances 2σ₀ = n (σ₀² = σ²G/(G + γ)); at even n also the forced resonances σ₀ = n/2 of the series, where its denominators vanish (no usable start). At b = {top:.2} the orbit is unstable for σ in {}. Of the cells, {filtered} hold an orbit far from the series (left out, light grey) and in {failed} shooting found no orbit (dark grey).{unstable}",
            sigmas.len() * bs.len(),
            sigmas[0],
            sigmas[sigmas.len() - 1],
            fmt_params(&fixed),
            if list.is_empty() {
                "none".into()
            } else {
                list.join(", ")
            },
        ),
    );
    Ok(())
}

/// The chart's most unstable cell left of σ = `left_of`: (σ, b, |λ|max),
/// if unstable at all.
fn most_unstable(chart: &StabilityChart, left_of: f64) -> Option<(f64, f64, f64)> {
    let mut worst: Option<(usize, usize, f64)> = None;
    for (j, row) in chart.values.iter().enumerate() {
        for (i, c) in row.iter().enumerate() {
            if let StabilityCell::Modulus(x) = c
                && chart.x[i] < left_of
                && worst.is_none_or(|w| *x > w.2)
            {
                worst = Some((i, j, *x));
            }
        }
    }
    worst
        .filter(|w| w.2 > 1.0 + 1e-6)
        .map(|(i, j, x)| (chart.x[i], chart.y[j], x))
}

/// The unstable orbit at `(σ, b)` integrated moved by 1e-12 for
/// [`UNSTABLE_PERIODS`]: its growth per period against |λ|max; returns the
/// chart paragraph's sentence and adds the finding.
fn confirm_unstable(
    parts: &mut Parts,
    (cf, exact): (&mut ClosedForm, &'static Compiled),
    base: &BTreeMap<String, f64>,
    (sigma, b, x): (f64, f64, f64),
    tongue: f64,
) -> Result<String, PaperError> {
    let chart_stem = "figures/model2_stability";
    let mut p: HashMap<String, f64> = base.clone().into_iter().collect();
    p.insert("sigma".into(), sigma);
    p.insert("b".into(), b);
    let guess = cf.state(0.0, &p)?;
    let mut sys = Native {
        compiled: exact,
        params: exact
            .param_vector(&p)
            .map_err(|e| numeric(chart_stem, e.into()))?,
    };
    let orbit = floquet(&mut sys, TAU, &guess).map_err(|e| numeric(chart_stem, e.into()))?;
    let (n, last) = (UNSTABLE_PERIODS, 20);
    let dev = perturbed_deviation(&mut sys, TAU, &orbit.initial, 1e-12, n)
        .map_err(|e| numeric(chart_stem, e.into()))?;
    // the growth once the unstable direction dominates: the last periods
    let rate = (dev[n - 1] / dev[n - 1 - last]).powf(1.0 / last as f64);
    parts.findings += &format!(
        "- Model 2 is not always stable: in Φ's principal parametric tongue (2σ₀ = 1, σ ≈ {tongue:.3}) the orbit at σ = {sigma:.4}, b = {b:.2} has |λ|max = {x:.4}, and a perturbation of it grows by {rate:.4} per period in a long integration; the paper's analysis cannot show this.\n",
    );
    Ok(format!(
        " The most unstable orbit left of σ₀ = 1 is at σ = {sigma:.4}, b = {b:.2}: |λ|max = {x:.4}. An integration of that orbit moved by 1e-12 in every component deviates by {:.1e} after one period and {:.1e} after {n}; over the last {last} periods the deviation grows by a factor {rate:.4} per period (|λ|max = {:.4}).",
        dev[0],
        dev[n - 1],
        orbit.largest()
    ))
}

/// The motion of `run` over one period; returns its paragraph.
fn motion(
    o: &mut Output,
    m: &Model,
    exact: &'static Compiled,
    run: &CaseRun,
) -> Result<String, PaperError> {
    let mstem = "figures/motion_model2";
    let scaled: HashMap<String, f64> = run.params.clone().into_iter().collect();
    let samples = orbit_samples(exact, &scaled, &run.floquet.initial, mstem)?;
    let fig = motion_figure(
        m,
        format!(
            "Model 2, case ({}) {}: one period of the periodic orbit ({})",
            run.name,
            run.shape,
            fmt_params(&run.params)
        ),
        &scaled,
        &SKETCH,
        |tau| Ok(at_tau(&samples, tau)),
    )
    .map_err(|e| figure_error(mstem, e))?;
    o.figure(mstem, &fig)?;
    Ok(figure_paragraph(
        "Model 2, the motion",
        "model 2 motion",
        mstem,
        &format!(
            "{} Positions from the model file's expressions (eqs. 10–11) on the periodic orbit of the exact equations. The paper has no such figure for model 2.",
            if fig.true_scale_shown() {
                "The suspension point O₁ on its ellipse, the spring to its end and the rigid arm h to the body's centre at eight instants of one period, to true scale (d = μh: the spring is μ times the arm), and magnified views of O₁'s and the centre's paths."
            } else {
                "The paths of the suspension point O₁ on its ellipse and of the body's centre over one period, magnified, with their positions at eight instants. The true-scale view is left out: with d = μh the spring is μ times the arm and the ellipse is a few per cent of the spring, so that view would be a vertical line."
            }
        ),
    ))
}

fn numeric(stem: &str, source: crate::numeric::NumericError) -> PaperError {
    PaperError::Numeric {
        context: stem.to_string(),
        source,
    }
}

fn file_name(path: &str) -> String {
    let p = std::path::Path::new(path);
    let parent = p
        .parent()
        .and_then(|d| d.file_name())
        .map(|d| d.to_string_lossy().to_string())
        .unwrap_or_default();
    let name = p
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    format!("derivations/{parent}/{name}")
}
