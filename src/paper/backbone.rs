//! Beyond the paper: the free pendulum's backbone, the frequency of its
//! oscillation against the amplitude θ₀, numerically (the conservative
//! family continued in θ₀, [`crate::analysis::continuation()`]) and in closed
//! form (Lindstedt–Poincaré, [`crate::solve::lindstedt`], θ₀ = q(0) at μ = 1)
//! through orders 2, 4 and 8, on one figure.

use super::PaperError;
use crate::analysis::OrbitProblem;
use crate::analysis::continuation::{Continuation, ContinuationRequest, Family, continuation};
use crate::model::Model;
use crate::report::figures::ResponseFigure;
use crate::solve::lindstedt::{Amplitude, LindstedtOptions, lindstedt};
use std::collections::HashMap;

/// The orders of the closed form drawn.
pub const ORDERS: [i64; 3] = [2, 4, 8];

/// The figure and what it shows.
pub struct Backbone {
    /// The figure.
    pub figure: ResponseFigure,
    /// The numerical backbone: θ₀ and the period at each point.
    pub branch: Continuation,
    /// Per order of [`ORDERS`]: the largest relative error of ω(θ₀) against
    /// the numerical backbone for θ₀ ≤ 1.
    pub errors: Vec<(i64, f64)>,
}

/// The backbone of `model` (the simple pendulum's file: q'' = −μ sin(q/μ),
/// one coordinate q) from θ₀ = 0.05 to 3.
pub fn backbone(model: &Model) -> Result<Backbone, PaperError> {
    let d = crate::derive::derive(model, &model.default_variant, *ORDERS.last().unwrap())?;
    let q = d.scaled.coordinates[0].clone();
    let options = LindstedtOptions::new(&q, "A", Amplitude::Initial);
    let free = lindstedt(&d.series, &d.quasilinear, &options)?;
    let problem = OrbitProblem::new(&crate::derive::derive(model, &model.default_variant, 0)?)?;
    let request = ContinuationRequest::new(
        &q,
        (0.05, 3.0),
        [("mu".to_string(), 1.0)].into(),
        Family::Backbone { coordinate: 0 },
    );
    let branch = continuation(&problem, &request)?;
    let omega = |order: i64, theta0: f64| {
        let at: HashMap<String, f64> = [("mu".to_string(), 1.0), ("A".to_string(), theta0)].into();
        free.truncated(order).frequency_at(&at)
    };
    let mut curves = Vec::new();
    let mut errors = Vec::new();
    for order in ORDERS {
        let curve = (0..=300)
            .map(|i| {
                let theta0 = 0.05 + (3.0 - 0.05) * i as f64 / 300.0;
                Ok((theta0, omega(order, theta0)?))
            })
            .collect::<Result<Vec<_>, crate::solve::PerturbationError>>()?;
        curves.push((
            format!("Lindstedt–Poincaré through μ⁻{}", superscript(order)),
            vec![curve],
        ));
        let mut worst: f64 = 0.0;
        for p in branch.points.iter().filter(|p| p.value <= 1.0) {
            let numeric = std::f64::consts::TAU / p.period;
            let w = omega(order, p.value)?;
            worst = worst.max(((w - numeric) / numeric).abs());
        }
        errors.push((order, worst));
    }
    let figure = ResponseFigure {
        title: "The free pendulum's backbone: frequency against amplitude".into(),
        x_axis: "θ₀, the amplitude (rad)".into(),
        y_axis: "ω = 2π/T over the small-oscillation frequency √(g/l) (dimensionless)".into(),
        branches: vec![(
            "the periodic orbits continued in θ₀ (pendula continue)".into(),
            branch
                .points
                .iter()
                .map(|p| (p.value, std::f64::consts::TAU / p.period, true))
                .collect(),
        )],
        marks: Vec::new(),
        curves,
        stability: None,
        from_zero: false,
    };
    Ok(Backbone {
        figure,
        branch,
        errors,
    })
}

/// n in superscript digits: 12 → ¹².
pub fn superscript(n: i64) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .chars()
        .map(|c| c.to_digit(10).map_or(c, |d| DIGITS[d as usize]))
        .collect()
}
