//! Model 1's response through its primary resonance, by continuation of the
//! 2π-periodic orbit of the exact equation in Ω at fixed μ and ν
//! ([`crate::analysis::continuation()`]): the branch from below Ω = 1, the
//! branch from above, the bifurcations located on them, and the
//! closed-form series through μ⁻³ on the same axes away from its poles.

use super::{PaperError, generated_module, model1_parameters};
use crate::analysis::continuation::{Continuation, ContinuationRequest, Family, continuation};
use crate::analysis::{OrbitProblem, Period};
use crate::model::Model;
use crate::numeric::continuation::Tag;
use crate::report::figures::ResponseFigure;

/// The response figure and what it shows.
pub struct Response {
    /// The figure.
    pub figure: ResponseFigure,
    /// The branches: from Ω = 0.3 upwards, from Ω = 1.9 downwards.
    pub branches: [Continuation; 2],
}

impl Response {
    /// Ω at each bifurcation `tag` located on branch `k`, in order.
    pub fn located(&self, k: usize, tag: Tag) -> Vec<f64> {
        self.branches[k]
            .points
            .iter()
            .filter(|p| p.tag == Some(tag))
            .map(|p| p.value)
            .collect()
    }
}

/// The branches of the exact model-1 equation at μ and ν = `nu`: from Ω =
/// 0.3 to 1.5 and from Ω = 1.9 to 1.01, each from the series at its start.
pub fn response(model: &Model, mu: f64, nu: f64) -> Result<Response, PaperError> {
    let d = crate::derive::derive(model, &model.default_variant, 0)?;
    let problem = OrbitProblem::new(&d)?;
    let run = |from: f64, to: f64| {
        let fixed = [("mu".to_string(), mu), ("nu".to_string(), nu)].into();
        let family = Family::Forced(Period::Forcing);
        let request = ContinuationRequest::new("Omega", (from, to), fixed, family);
        continuation(&problem, &request)
    };
    let branches = [run(0.3, 1.5)?, run(1.9, 1.01)?];
    let names = ["branch from Ω = 0.3", "branch from Ω = 1.9"];
    let figure = ResponseFigure {
        title: format!(
            "Model 1, exact equation, μ = {mu}, ν = {nu}: the 2π-periodic orbit through the primary resonance"
        ),
        x_axis: "Ω (natural over driving frequency, dimensionless)".into(),
        y_axis: "max |φ| over the orbit (φ = μ Φ, Φ the string's angle)".into(),
        branches: branches
            .iter()
            .zip(names)
            .map(|(b, name)| {
                let points = b.points.iter().map(|p| (p.value, p.max[0], p.stable));
                (name.to_string(), points.collect())
            })
            .collect(),
        marks: branches
            .iter()
            .flat_map(|b| b.points.iter())
            .filter_map(|p| {
                let tag = p.tag?;
                Some((
                    p.value,
                    p.max[0],
                    format!("{} Ω = {:.5}", tag.name(), p.value),
                ))
            })
            .collect(),
        curves: vec![(
            "closed-form series through μ⁻³ (Ω ≤ 0.8 and Ω ≥ 1.2, away from its pole at Ω = 1)"
                .into(),
            series_curve(model, mu, nu)?,
        )],
        stability: Some(crate::report::figures::STABILITY),
        from_zero: true,
    };
    Ok(Response { figure, branches })
}

/// max |φ| over τ of the generated series through μ⁻³, at 256 τ per period,
/// on Ω in [0.3, 0.8] and [1.2, 1.9] (|Ω² − 1| ≥ 0.36: nearer the pole
/// the asymptotic series is not a description of the orbit).
fn series_curve(model: &Model, mu: f64, nu: f64) -> Result<Vec<Vec<(f64, f64)>>, PaperError> {
    let exact = generated_module(model, &model.default_variant)?;
    let (_, series) = exact
        .solution
        .ok_or_else(|| PaperError::NoGeneratedSolution {
            variant: exact.variant.to_string(),
        })?;
    let mut pieces = Vec::new();
    for (lo, hi) in [(0.3, 0.8), (1.2, 1.9)] {
        let mut piece = Vec::new();
        for i in 0..=200 {
            let omega = lo + (hi - lo) * i as f64 / 200.0;
            let p = exact
                .param_vector(&model1_parameters(omega, nu, mu))
                .map_err(|e| PaperError::Numeric {
                    context: format!("Omega = {omega}"),
                    source: e.into(),
                })?;
            let mut y = vec![0.0; exact.state.len()];
            let max = (0..256)
                .map(|k| {
                    series(std::f64::consts::TAU * k as f64 / 256.0, &p, &mut y);
                    y[0].abs()
                })
                .fold(0.0, f64::max);
            piece.push((omega, max));
        }
        pieces.push(piece);
    }
    Ok(pieces)
}
