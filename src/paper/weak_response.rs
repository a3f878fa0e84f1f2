//! Beyond the paper: the weak damped Duffing oscillator through its primary
//! resonance, in closed form (the slow flow's fixed points by multiple
//! scales, [`crate::solve::scales`], traced by
//! [`crate::analysis::response::response_curve`]) and numerically (the
//! continuation of the exact equations' 2π-periodic orbits), on one figure
//! in the detuning σ = μ²(Ω − 1).

use super::PaperError;
use crate::analysis::continuation::{Continuation, ContinuationRequest, Family, continuation};
use crate::analysis::response::{folds, response_curve};
use crate::analysis::{OrbitProblem, Period, Start};
use crate::model::Model;
use crate::numeric::continuation::Tag;
use crate::report::figures::ResponseFigure;
use crate::solve::scales::{Detuning, slow_flow};
use std::collections::HashMap;

/// The figure and what it shows.
pub struct WeakResponse {
    /// The figure.
    pub figure: ResponseFigure,
    /// The continued branch.
    pub branch: Continuation,
    /// σ at the closed form's folds (the turning points in σ along a).
    pub closed_folds: Vec<f64>,
}

/// δ = 0.5, f = 1, β₃ = 1 at `mu`, over σ in (−4, 1).
pub fn weak_response(model: &Model, mu: f64) -> Result<WeakResponse, PaperError> {
    let d = crate::derive::derive(model, "weak", 2)?;
    let det = Detuning::parse(
        "Omega = 1 + sigma*mu^-2",
        &d.scaled.parameters,
        &d.scaled.large_parameter,
    )
    .map_err(|e| crate::solve::PerturbationError::NotResonant { why: e.to_string() })?;
    let flow = slow_flow(&d.series, &d.quasilinear, &det)?;
    let values: HashMap<String, f64> = [("delta", 0.5), ("f", 1.0), ("beta3", 1.0)]
        .map(|(k, v)| (k.to_string(), v))
        .into();
    let pieces = response_curve(&flow, &values, 2.5, 1000, (-4.0, 1.0))?;
    let mut fixed = values.clone();
    fixed.insert("mu".into(), mu);
    let problem = OrbitProblem::new(&crate::derive::derive(model, "weak", 0)?)?;
    let request = ContinuationRequest {
        start: Start::Zero,
        step: Some(0.01),
        max_points: 2000,
        ..ContinuationRequest::new(
            "Omega",
            (1.0 + 1.0 / (mu * mu), 1.0 - 4.0 / (mu * mu)),
            fixed,
            Family::Forced(Period::Forcing),
        )
    };
    let branch = continuation(&problem, &request)?;
    let sigma = |omega: f64| mu * mu * (omega - 1.0);
    let closed_folds = folds(&pieces).iter().map(|p| p.sigma).collect();
    let mut branches = vec![(
        format!("continued orbits of the exact equations, μ = {mu} (max |X|)"),
        branch
            .points
            .iter()
            .map(|p| (sigma(p.value), p.max[0], p.stable))
            .collect(),
    )];
    for (k, piece) in pieces.into_iter().enumerate() {
        let name = match k {
            0 => "slow flow's fixed points, first order (amplitude a)".to_string(),
            k => format!("slow flow's fixed points, first order ({})", k + 1),
        };
        branches.push((
            name,
            piece
                .iter()
                .map(|p| (p.sigma, p.amplitude, p.stable))
                .collect(),
        ));
    }
    let marks = branch
        .points
        .iter()
        .filter(|p| p.tag == Some(Tag::Fold))
        .map(|p| {
            (
                sigma(p.value),
                p.max[0],
                format!("fold σ = {:.4}", sigma(p.value)),
            )
        })
        .collect();
    let figure = ResponseFigure {
        title: "The weak damped Duffing oscillator near Ω = 1 + σ/μ²: closed form against continuation (δ = 0.5, f = 1, β₃ = 1)".into(),
        x_axis: "σ = μ²(Ω − 1), the detuning (dimensionless)".into(),
        y_axis: "amplitude of X".into(),
        branches,
        marks,
        curves: Vec::new(),
        stability: Some(crate::report::figures::STABILITY),
        from_zero: true,
    };
    Ok(WeakResponse {
        figure,
        branch,
        closed_folds,
    })
}
