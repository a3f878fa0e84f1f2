//! The periodic solution of a model as a user asks for it: which Hill
//! operators are solved as series in a parameter, the checks of the order
//! and of that parameter, the solve policy ([`super::solve_at`]), and where
//! the series starts below O(1), what a larger scaling of the coordinate
//! gives ([`super::resize::larger_scaling`]).

use super::{PeriodicSolution, PerturbationError, SolveOptions};
use crate::derive::{Derivation, DeriveError, TruncationError};
use symbolica::atom::Atom;

/// A periodic solution asked for, of a derivation at the order wanted.
#[derive(Clone, Debug, Default)]
pub struct SolveRequest {
    /// Solve operators with periodic coefficients (Hill operators) as series
    /// in this parameter through this order; `None`: the model file's
    /// `[solve] parametric`, but none where `values` are given.
    pub parametric: Option<(String, u32)>,
    /// Parameter values, exact, at which a Hill operator without a series
    /// is solved by harmonic balance.
    pub values: Option<Vec<(String, Atom)>>,
}

/// Why no periodic solution was found.
#[derive(Clone, Debug, thiserror::Error)]
pub enum SolveError {
    /// The derivation's order is beyond the variant's truncation.
    #[error(transparent)]
    Truncated(#[from] TruncationError),
    /// The parametric series' parameter is not a parameter of the scaled
    /// equations.
    #[error("'{name}' is not a parameter of the scaled equations ({})", .parameters.join(", "))]
    NotParameter {
        /// The name.
        name: String,
        /// The parameters.
        parameters: Vec<String>,
    },
    /// The derivation of the next order failed.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// The hierarchy failed; where its series starts below O(1), what a
    /// larger scaling of the coordinate gives, in words.
    #[error("{error}")]
    Perturbation {
        /// The failure.
        error: Box<PerturbationError>,
        /// The outcome of the larger scaling, if one was tried.
        rescaled: Option<String>,
    },
}

impl SolveRequest {
    /// The options the request gives for `d`'s model.
    pub fn options(&self, d: &Derivation) -> SolveOptions {
        let parametric = match (&self.parametric, &self.values) {
            (Some(p), _) => Some(p.clone()),
            (None, Some(_)) => None,
            (None, None) => SolveOptions::of_model(&d.model).parametric,
        };
        SolveOptions {
            parametric,
            harmonic_balance: None,
        }
    }

    /// The checks before any work: the order within the variant's
    /// truncation, the series' parameter one of the scaled equations.
    pub fn check(&self, d: &Derivation) -> Result<(), SolveError> {
        d.within_truncation(d.order)?;
        if let Some((p, _)) = &self.options(d).parametric
            && !d.scaled.parameters.contains(p)
        {
            return Err(SolveError::NotParameter {
                name: p.clone(),
                parameters: d.scaled.parameters.clone(),
            });
        }
        Ok(())
    }
}

/// The periodic solution `request` asks of `d` through `d.order`, as
/// `pendula solve` gives it.
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::solve::{SolveRequest, periodic_solution};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/elliptic_pendulum.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let d = pendula::derive(&m, "exact", 1).unwrap();
/// let sol = periodic_solution(&d, &SolveRequest::default()).unwrap();
/// // φ₀ = sin τ/(Ω² − 1): at τ = 0 its velocity is 1/(Ω² − 1)
/// let at = [("Omega", 2.5), ("nu", 0.8), ("mu", 1e6)].map(|(k, v)| (k.to_string(), v));
/// let y = sol.state_at(0.0, &at.into()).unwrap();
/// assert!((y[1] - 1.0 / (2.5f64.powi(2) - 1.0)).abs() < 1e-5);
/// ```
pub fn periodic_solution(
    d: &Derivation,
    request: &SolveRequest,
) -> Result<PeriodicSolution, SolveError> {
    request.check(d)?;
    let options = request.options(d);
    let next = || crate::derive::derive(&d.model, &d.variant, d.order + 1);
    let sol = super::solve_at(d, &options, request.values.as_deref(), next)?;
    sol.map_err(|error| {
        // a series that starts below O(1): what the coordinate's forced size gives
        let resized =
            super::resize::larger_scaling(&d.model, &d.variant, &error, d.order, &options);
        SolveError::Perturbation {
            error: Box::new(error),
            rescaled: resized.map(|r| r.outcome),
        }
    })
}
