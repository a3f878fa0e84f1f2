//! The derivation pipeline end to end: model → Lagrangian → Euler–Lagrange →
//! accelerations → scaling → series → quasilinear form. One immutable value.

use crate::euler_lagrange::{self, Accelerations, EquationsOfMotion, EulerLagrangeError};
use crate::expansion::{self, ExpansionError, QuasiLinear, ScaledSystem, SeriesSystem};
use crate::lagrangian::{self, Lagrangian};
use crate::model::{Model, ModelError};

/// Errors of the whole derivation.
#[derive(Clone, Debug, thiserror::Error)]
pub enum DeriveError {
    /// The model file or variant.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The equations of motion.
    #[error(transparent)]
    EulerLagrange(#[from] EulerLagrangeError),
    /// Scaling and series.
    #[error(transparent)]
    Expansion(#[from] ExpansionError),
}

/// Everything derived for one model, variant and order.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The model with the variant applied.
    pub model: Model,
    /// Variant name.
    pub variant: String,
    /// Requested order.
    pub order: i64,
    /// Truncation of the variant, if any.
    pub truncate: Option<i64>,
    /// T, V, L.
    pub lagrangian: Lagrangian,
    /// M q̈ = f.
    pub equations: EquationsOfMotion,
    /// q̈ in physical variables.
    pub accelerations: Accelerations,
    /// Scaled exact accelerations.
    pub scaled: ScaledSystem,
    /// The series in 1/μ.
    pub series: SeriesSystem,
    /// The quasilinear form.
    pub quasilinear: QuasiLinear,
}

/// Run the pipeline, and check it against the `[[checks]]` bound to the
/// variant (the base variant's, unless a variant declares its own; a mismatch
/// is an error at the check, naming the coordinate, the point and both values).
pub fn derive(model: &Model, variant: &str, order: i64) -> Result<Derivation, DeriveError> {
    let d = derive_unchecked(model, variant, order)?;
    // `d.model` carries the checks bound to this variant (the base's, or its own)
    let outcomes = crate::check::textbook(&d.model, &d.accelerations);
    if let Some((k, o)) = outcomes.iter().enumerate().find(|(_, o)| !o.passed) {
        return Err(check_error(&d.model, k, o).into());
    }
    Ok(d)
}

/// The error of a failed `[[checks]]` entry `k`, at its acceleration.
pub fn check_error(m: &Model, k: usize, o: &crate::check::Outcome) -> ModelError {
    m.error_at(
        Some(&m.checks[k].acceleration),
        "",
        format!(
            "the derived {}_tt is {:e}, the check gives {:e} at {}",
            o.coordinate, o.derived, o.expected, o.point
        ),
    )
}

/// Run the pipeline without the `[[checks]]` (`pendula check` reports them).
pub fn derive_unchecked(
    model: &Model,
    variant: &str,
    order: i64,
) -> Result<Derivation, DeriveError> {
    crate::session::ensure();
    if !(0..=expansion::MAX_ORDER).contains(&order) {
        return Err(ExpansionError::Order {
            order,
            max: expansion::MAX_ORDER,
        }
        .into());
    }
    let (m, truncate) = model.with_variant(variant)?;
    let lagrangian = lagrangian::lagrangian(&m);
    let equations = euler_lagrange::euler_lagrange(&lagrangian);
    let accelerations = euler_lagrange::accelerations(&equations, &m)?;
    let scaled = expansion::scale(&accelerations, &m)?;
    let series = expansion::expand(&scaled, order, truncate, &m.file.display().to_string())?;
    let quasilinear = expansion::quasilinear(&series);
    Ok(Derivation {
        model: m,
        variant: variant.to_string(),
        order,
        truncate,
        lagrangian,
        equations,
        accelerations,
        scaled,
        series,
        quasilinear,
    })
}

/// The pipeline for every variant of a model, the base variant first.
pub fn derive_all(model: &Model, order: i64) -> Result<Vec<Derivation>, DeriveError> {
    model
        .variant_names()
        .iter()
        .map(|v| derive(model, v, order))
        .collect()
}
