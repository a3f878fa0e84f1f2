//! The free oscillation of a model as a user asks for it: the derivation at
//! the order asked (one order further where a limit cycle's amplitude
//! correction needs it), the strained hierarchy, and its certificate, the
//! residual of the strained equations, zero through the order solved.

use super::{Amplitude, FreeOscillation, LindstedtOptions, lindstedt};
use crate::derive::{DeriveError, TruncationError};
use crate::model::Model;
use crate::solve::PerturbationError;

/// A free oscillation asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct LindstedtRequest {
    /// The variant of the model.
    pub variant: String,
    /// The oscillating scaled coordinate, its amplitude's new name and which
    /// amplitude it is.
    pub options: LindstedtOptions,
    /// The highest order in 1/μ.
    pub order: i64,
}

impl LindstedtRequest {
    /// Coordinate `q` of `variant` with amplitude `a` (the first harmonic's),
    /// through 1/μ^`order`.
    pub fn new(variant: &str, q: &str, a: &str, order: i64) -> LindstedtRequest {
        LindstedtRequest {
            variant: variant.into(),
            options: LindstedtOptions::new(q, a, Amplitude::FirstHarmonic),
            order,
        }
    }
}

/// Why no free oscillation was found.
#[derive(Clone, Debug, thiserror::Error)]
pub enum LindstedtError {
    /// The order asked for is beyond the variant's truncation.
    #[error(transparent)]
    Truncated(#[from] TruncationError),
    /// The coordinate is not a scaled coordinate.
    #[error("'{name}' is not a scaled coordinate (scaled coordinates: {})", .coordinates.join(", "))]
    NotCoordinate {
        /// The name given.
        name: String,
        /// The scaled coordinates.
        coordinates: Vec<String>,
    },
    /// The amplitude's name is a name of the model already.
    #[error(
        "the amplitude name '{0}' is already a name of the model (choose another, e.g. {0}_amp)"
    )]
    NameTaken(String),
    /// The derivation failed.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// The strained hierarchy failed, or its residual does not vanish.
    #[error(transparent)]
    Perturbation(#[from] PerturbationError),
}

/// The free oscillation `request` asks of `m`, certified: the strained
/// equations' residual vanishes through the order solved (else
/// [`PerturbationError::Uncertified`]).
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::solve::lindstedt::{LindstedtRequest, free_oscillation};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/van_der_pol_weak.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let request = LindstedtRequest::new(&m.default_variant, "q", "A", 2);
/// let free = free_oscillation(&m, &request).unwrap();
/// // q'' + q = ε (1 − q²) q', ε = 1/μ: the limit cycle has ω = 1 − ε²/16 + O(ε⁴)
/// assert!(free.limit_cycle.is_some());
/// let w = free.frequency_at(&[("mu".to_string(), 10.0)].into()).unwrap();
/// assert!((w - (1.0 - 0.01 / 16.0)).abs() < 1e-12, "{w}");
/// ```
pub fn free_oscillation(
    m: &Model,
    request: &LindstedtRequest,
) -> Result<FreeOscillation, LindstedtError> {
    let (variant, order, options) = (&request.variant, request.order, &request.options);
    let d = crate::derive::derive(m, variant, order)?;
    d.within_truncation(order)?;
    let scaled = &d.scaled.coordinates;
    if !scaled.contains(&options.coordinate) {
        return Err(LindstedtError::NotCoordinate {
            name: options.coordinate.clone(),
            coordinates: scaled.clone(),
        });
    }
    let a = &options.amplitude;
    let used = crate::symbolic::names::state_names(scaled)
        .iter()
        .chain(&d.scaled.parameters)
        .chain([&d.scaled.time, &m.time])
        .chain(&m.coordinates)
        .chain(&m.parameters)
        .any(|n| n == a);
    if used {
        return Err(LindstedtError::NameTaken(a.clone()));
    }
    let mut sol = lindstedt(&d.series, &d.quasilinear, options)?;
    // a limit cycle's amplitude correction of order j is fixed at order j + m
    if let Some(c) = &sol.limit_cycle
        && sol.notes.iter().any(|n| n.open)
        && d.truncate.is_none()
    {
        let more = (order + c.order).min(crate::derive::expansion::MAX_ORDER);
        let d2 = crate::derive::derive(m, variant, more)?;
        sol = lindstedt(&d2.series, &d2.quasilinear, options)?.truncated(order);
    }
    let r = sol.residual(&d.series)?;
    for (i, orders) in r.iter().enumerate() {
        if let Some((k, t)) = orders.iter().enumerate().find(|(_, t)| !t.is_zero()) {
            return Err(PerturbationError::Uncertified {
                coordinate: sol.coordinates[i].clone(),
                order: k,
                residual: t.to_atom(&sol.phase).to_string(),
            }
            .into());
        }
    }
    Ok(sol)
}
