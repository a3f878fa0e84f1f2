//! Model 1's part of `pendula reproduce`: Tables 1–5, the five cases, the
//! convergence in μ, the stability chart, the response through the primary
//! resonance and the drawing of the motion, with their paragraphs.

use super::reproduce::{Output, Parts, figure_error, figure_paragraph, tongues};
use super::{PaperError, study, tables};
use crate::model::Model;
use crate::report::figures::StabilityChart;
use indicatif::ProgressBar;
use std::path::Path;

/// Model 1's Tables 1–5 and figures: the five cases, convergence in μ, the
/// stability chart, the response through the primary resonance, the motion.
pub(super) fn model1(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    data: &Path,
    solutions: Option<&[crate::solve::PeriodicSolution]>,
    pb: &ProgressBar,
) -> Result<(), PaperError> {
    pb.set_message("Tables 1-5");
    let rows = tables::load_paper_rows(data)?;
    let computed = match solutions {
        Some(sols) => tables::compute_with(m, sols, &rows)?,
        None => tables::compute(m, &rows)?,
    };
    o.text("tables.md", tables::markdown(&computed));
    o.text("tables.csv", tables::csv(&computed));
    parts.tables = format!(
        "[tables.md](tables.md), [tables.csv](tables.csv).\n\n{}\n",
        tables::summary(&computed)
    );
    pb.inc(1);
    for (k, case) in study::CASES.iter().enumerate() {
        pb.set_message(format!("figure: case {}", k + 1));
        parts.figures += &case_figure(o, m, k, case)?;
        pb.inc(1);
    }
    pb.set_message("figure: convergence");
    convergence(o, parts, m)?;
    pb.inc(1);
    pb.set_message("figure: stability chart (all cores)");
    let mu = 5.0;
    let chart = stability_chart(o, parts, m, mu)?;
    pb.inc(1);
    pb.set_message("figure: response of model 1 (continuation)");
    response(o, parts, m, mu, &chart)?;
    pb.inc(1);
    pb.set_message("figure: motion of model 1");
    let stem = "figures/motion_model1";
    let fig = study::motion(m).map_err(|e| figure_error(stem, e))?;
    o.figure(stem, &fig)?;
    parts.figures += &figure_paragraph(
        "Model 1, the motion",
        "model 1 motion",
        stem,
        "The suspension point A on its ellipse and the string to the bob at eight instants of one period of the periodic orbit of the exact equation (the paper's Figs. 1, 2 and 5), to true scale, and magnified views of A's and the bob's paths. Positions from the model file's expressions (eq. 2).",
    );
    pb.inc(1);
    parts.findings += &format!(
        "- Tables 1–5: {}\n",
        tables::summary(&computed).lines().next().unwrap_or("")
    );
    Ok(())
}

/// Case `k` of Tables 1–5: the series against the exact equation.
fn case_figure(
    o: &mut Output,
    m: &Model,
    k: usize,
    case: &study::Case,
) -> Result<String, PaperError> {
    let stem = format!("figures/case{}", k + 1);
    let fig = study::case_figure(m, case).map_err(|e| figure_error(&stem, e))?;
    o.figure(&stem, &fig)?;
    let gap = fig
        .analytic
        .iter()
        .zip(&fig.numeric)
        .map(|(a, n)| (a.1 - n.1).abs())
        .fold(0.0, f64::max);
    Ok(figure_paragraph(
        &format!(
            "Case {} (Table {}: Ω = {}, ν = {}, μ = {})",
            k + 1,
            case.table,
            case.omega,
            case.nu,
            case.mu
        ),
        &format!("case {}", k + 1),
        &stem,
        &format!(
            "Largest gap between the series of eq. (6) and the exact equation over four periods: {gap:.1e}."
        ),
    ))
}

/// The error of each truncation against the periodic orbit as μ grows.
fn convergence(o: &mut Output, parts: &mut Parts, m: &Model) -> Result<(), PaperError> {
    let mus: Vec<f64> = (0..10).map(|k| 4.0 * 1.45f64.powi(k)).collect();
    let conv = study::convergence(m, 2.5, 0.8, &mus, 4)
        .map_err(|e| figure_error("figures/convergence", e))?;
    o.figure("figures/convergence", &conv)?;
    let slopes: Vec<String> = conv
        .lines
        .iter()
        .map(|(n, s, _)| format!("N = {n}: {s:.2}"))
        .collect();
    parts.figures += &figure_paragraph(
        "Convergence in μ",
        "convergence",
        "figures/convergence",
        &format!(
            "Slopes of log(error) against log μ (expected −(N + 1)): {}.",
            slopes.join(", ")
        ),
    );
    parts.findings += &format!(
        "- The series of the exact model-1 equation converges as the method says: the error of the series through μ⁻ᴺ against the periodic orbit falls with slopes {} (Ω = 2.5, ν = 0.8).\n",
        slopes.join(", ")
    );
    Ok(())
}

/// The Floquet chart in (Ω, ν) at `mu`.
fn stability_chart(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    mu: f64,
) -> Result<StabilityChart, PaperError> {
    let axis = |name: &str, from, to, n| crate::analysis::Axis {
        name: name.into(),
        from,
        to,
        n,
    };
    // Ω = 0.05, 0.075, …, 2.525; ν = 0, 0.05, …, 2
    let (omegas, nus) = (axis("Omega", 0.05, 2.525, 100), axis("nu", 0.0, 2.0, 41));
    let chart = study::stability_grid(m, mu, omegas, nus)
        .map_err(|e| figure_error("figures/stability", e))?;
    o.figure("figures/stability", &chart)?;
    let list = tongues(&chart, 1.0);
    let (filtered, failed) = chart.counts();
    parts.figures += &figure_paragraph(
        "Stability chart",
        "stability",
        "figures/stability",
        &format!(
            "At μ = {mu}, ν = 1 the 2π-periodic orbit is unstable for Ω in {} (grid step 0.025). Of the {} cells, {filtered} hold an orbit far from rest (|y| ≥ 10 μ, left out, light grey) and in {failed} shooting found no orbit (dark grey); a cell whose start failed was tried again from its left neighbour's orbit.",
            list.join(", "),
            chart.x.len() * chart.y.len()
        ),
    );
    parts.findings += &format!(
        "- Stability is not a property of the amplitude alone: at μ = {mu} the periodic orbit of the exact equation has Floquet multipliers outside the unit circle in parametric-resonance tongues (at ν = 1: Ω in {}), which the paper's phase diagrams cannot show.\n",
        list.join(", ")
    );
    Ok(chart)
}

/// Model 1's orbits continued in Ω through the primary resonance.
fn response(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    mu: f64,
    chart: &StabilityChart,
) -> Result<(), PaperError> {
    use crate::numeric::continuation::Tag;
    let stem = "figures/response_model1";
    let r = super::continued_response::response(m, mu, 1.0).map_err(|e| figure_error(stem, e))?;
    o.figure(stem, &r.figure)?;
    let list = |v: Vec<f64>| {
        let v: Vec<String> = v.iter().map(|x| format!("{x:.5}")).collect();
        match v.is_empty() {
            true => "none".to_string(),
            false => v.join(", "),
        }
    };
    let (doublings, folds, above) = (
        list(r.located(0, Tag::PeriodDoubling)),
        list(r.located(1, Tag::Fold)),
        list(r.located(1, Tag::PeriodDoubling)),
    );
    parts.figures += &figure_paragraph(
        "Model 1, the response through the primary resonance",
        "model 1 response",
        stem,
        &format!(
            "Pseudo-arclength continuation in Ω of the 2π-periodic orbit of the exact equation at μ = {mu}, ν = 1 (`pendula continue`), stable solid, unstable dashed, with the closed-form series through μ⁻³ away from its poles. The branch from Ω = 0.3 has period doublings at Ω = {doublings} (the edges of the tongue the chart shows at ν = 1, {}) and ends: {}. The branch from Ω = 1.9 has period doublings at Ω = {above} (the narrow tongue of the chart's cell Ω = 1.5) and folds at Ω = {folds}, and ends: {}.",
            tongues(chart, 1.0).join(", "),
            r.branches[0].reason(),
            r.branches[1].reason()
        ),
    );
    parts.findings += &format!(
        "- Through the resonance Ω = 1 the exact equation has no pole: at μ = {mu}, ν = 1 the branch continued from Ω = 0.3 bends along the pendulum's softening backbone and passes Ω = 1 ({}); the branch from Ω = 1.9 folds at Ω = {folds}. The period-doubling tongue's edges, located: Ω = {doublings}.\n",
        r.branches[0].reason()
    );
    Ok(())
}
