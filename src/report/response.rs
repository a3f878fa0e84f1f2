//! The document of `pendula response`: a slow flow's fixed points at
//! numbers, the closed-form response near a resonance, with its folds and
//! the backbone; JSON, CSV and a figure.

use super::chart::Fixed;
use super::slow::ResonanceDeclJson;
use crate::analysis::response::ResponsePoint;
use serde::Serialize;

/// A fixed point of the slow flow.
#[derive(Clone, Copy, Debug, Serialize, schemars::JsonSchema)]
pub struct ResponsePointJson {
    /// The detuning σ.
    pub sigma: f64,
    /// The amplitude a > 0.
    pub amplitude: f64,
    /// Whether the fixed point is stable (the slow flow's Jacobian there has
    /// eigenvalues with negative real parts).
    pub stable: bool,
}

impl From<&ResponsePoint> for ResponsePointJson {
    fn from(p: &ResponsePoint) -> Self {
        ResponsePointJson {
            sigma: p.sigma,
            amplitude: p.amplitude,
            stable: p.stable,
        }
    }
}

/// The document of `pendula response --format json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ResponseJson {
    /// The command that wrote it (less where it went).
    pub command: String,
    /// Model name.
    pub model: String,
    /// The variant's name.
    pub variant: String,
    /// The declared resonance.
    pub resonance: ResonanceDeclJson,
    /// The coordinate whose amplitude a is (q = a cos(nτ − β) + O(μ⁻ᵏ)).
    pub coordinate: String,
    /// R(a, σ), model-file syntax: the fixed points satisfy R = 0.
    pub relation: String,
    /// σ(a) on the backbone, model-file syntax (absent where not derived).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backbone: Option<String>,
    /// The slow flow's parameters' values, by name.
    pub fixed: Vec<Fixed>,
    /// The range of σ, [from, to].
    pub detuning_range: [f64; 2],
    /// The amplitudes traced: equal steps of (0, amplitude_max].
    pub amplitude_max: f64,
    /// The fixed points in pieces of curve, each ordered along the curve.
    pub branches: Vec<Vec<ResponsePointJson>>,
    /// The folds: where σ turns along a piece, σ descending.
    pub folds: Vec<ResponsePointJson>,
    /// The backbone at the traced amplitudes within the range, (σ, a) pairs.
    pub backbone_curve: Vec<[f64; 2]>,
    /// pendula's version.
    pub version: String,
}

/// The document of a traced response: `command` the command line that asks
/// it (documents quote it), `model` and `variant` names.
pub fn json(
    command: String,
    (model, variant): (&str, &str),
    flow: &crate::solve::scales::SlowFlow,
    request: &crate::analysis::response::ResponseRequest,
    traced: &crate::analysis::response::Response,
) -> ResponseJson {
    let printer = super::slow::printer(flow);
    let e = |a: &symbolica::atom::Atom| printer.print(a, crate::symbolic::Style::Plain);
    ResponseJson {
        command,
        model: model.to_string(),
        variant: variant.to_string(),
        resonance: super::slow::resonance_decl(flow),
        coordinate: flow.coordinate.clone(),
        relation: flow.response.as_ref().map(e).unwrap_or_default(),
        backbone: flow.backbone.as_ref().map(e),
        fixed: Fixed::sorted(&request.values),
        detuning_range: [request.sigmas.0, request.sigmas.1],
        amplitude_max: traced.amplitude_max,
        branches: traced
            .pieces
            .iter()
            .map(|p| p.iter().map(ResponsePointJson::from).collect())
            .collect(),
        folds: traced.folds.iter().map(ResponsePointJson::from).collect(),
        backbone_curve: traced.backbone.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}

/// The response as CSV: `piece,sigma,amplitude,stable`, one fixed point a
/// line, pieces numbered from 1.
pub fn csv(doc: &ResponseJson) -> String {
    let mut o = String::from("piece,sigma,amplitude,stable\n");
    for (k, piece) in doc.branches.iter().enumerate() {
        for p in piece {
            o += &format!("{},{},{},{}\n", k + 1, p.sigma, p.amplitude, p.stable);
        }
    }
    o
}

/// The figure: each piece stable solid and unstable dashed, the folds marked,
/// the backbone thin.
#[cfg(feature = "figures")]
pub fn figure(doc: &ResponseJson, mu: &str) -> super::figures::ResponseFigure {
    let r = &doc.resonance;
    let set: Vec<String> = doc
        .fixed
        .iter()
        .map(|f| format!("{} = {}", f.name, f.value))
        .collect();
    let branches = doc
        .branches
        .iter()
        .enumerate()
        .map(|(k, piece)| {
            let name = match k {
                0 => format!(
                    "fixed points of the slow flow (amplitude of {})",
                    doc.coordinate
                ),
                k => format!("fixed points of the slow flow ({})", k + 1),
            };
            (
                name,
                piece
                    .iter()
                    .map(|p| (p.sigma, p.amplitude, p.stable))
                    .collect(),
            )
        })
        .collect();
    let marks = doc
        .folds
        .iter()
        .map(|p| {
            (
                p.sigma,
                p.amplitude,
                format!("fold {} = {:.4}", r.detuning, p.sigma),
            )
        })
        .collect();
    let curves = if doc.backbone_curve.is_empty() {
        Vec::new()
    } else {
        vec![(
            "backbone (no damping, no forcing)".to_string(),
            vec![doc.backbone_curve.iter().map(|p| (p[0], p[1])).collect()],
        )]
    };
    super::figures::ResponseFigure {
        title: format!(
            "{} ({}) near {} = {} + {}·{mu}^-{}: multiple scales, first order{}",
            doc.model,
            doc.variant,
            r.parameter,
            r.value,
            r.detuning,
            r.order,
            if set.is_empty() {
                String::new()
            } else {
                format!(" ({})", set.join(", "))
            }
        ),
        x_axis: format!(
            "{}, the detuning: {} = {} + {}·{mu}^-{}",
            r.detuning, r.parameter, r.value, r.detuning, r.order
        ),
        y_axis: format!("amplitude a of {}", doc.coordinate),
        branches,
        marks,
        curves,
        stability: Some(crate::report::figures::STABILITY),
        from_zero: true,
    }
}
