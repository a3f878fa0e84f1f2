//! Stage 6: questions asked of the numbers, on top of [`crate::numeric`]:
//! the periodic orbit of a model at parameter values, from a chosen start,
//! with its Floquet multipliers ([`orbit`]), and stability charts of any
//! model over one or two parameters on every core ([`mod@chart`]). What needs
//! Symbolica is done once, on the calling thread ([`orbit::OrbitProblem::new`]);
//! the orbits themselves run on generated modules or on the portable form
//! ([`crate::compile::portable`]), from any number of threads.

mod branch_start;
pub mod chart;
pub mod continuation;
pub mod energy;
pub mod family;
pub mod orbit;
pub mod plan;
pub mod response;
pub mod simulate;
pub mod stability;
mod switch;

pub use crate::numeric::floquet::{Limits, RTOL};
pub use chart::{Axis, Cell, CellClass, Chart, ChartRequest, Filter, chart, chart_rows};
pub use continuation::{Continuation, ContinuationRequest, Family, continuation};
pub use family::{Member, OrbitKind, PickError};
pub use orbit::{Orbit, OrbitProblem, Period, SURVEY, Start};
pub use plan::PortableProblem;
pub use simulate::{Method, SimulateRequest, Simulation, simulate};
pub use stability::{PeriodSource, PeriodicOrbit, StabilityRequest, stability};

/// Why an orbit or a chart could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The portable form could not be compiled.
    #[error(transparent)]
    Tape(#[from] crate::compile::tape::TapeError),
    /// A parameter has no value, or one is not finite.
    #[error(transparent)]
    Evaluate(#[from] crate::compile::evaluate::EvaluateError),
    /// The period could not be found or evaluated.
    #[error("{0}")]
    Period(String),
    /// A given initial state has the wrong length.
    #[error("an initial state needs {expected} values (the state is {state}), got {given}")]
    InitialLength {
        /// The state's length.
        expected: usize,
        /// Its names.
        state: String,
        /// How many were given.
        given: usize,
    },
    /// A closed-form response could not be traced.
    #[error("the closed-form response: {0}")]
    Response(String),
    /// A start given as expressions could not be evaluated.
    #[error("the initial state {0}")]
    Start(String),
    /// Shooting found no orbit.
    #[error(transparent)]
    Numeric(#[from] crate::numeric::NumericError),
    /// A portable problem lacks what this binary needs (its right-hand side,
    /// left out for a generated module this binary does not hold).
    #[error("{0}")]
    Incomplete(String),
    /// The energy of a model could not be formed or evaluated.
    #[error("{0}")]
    Energy(String),
    /// A request's field is out of range.
    #[error("{field}: {why}")]
    Invalid {
        /// The field, as the request names it.
        field: &'static str,
        /// What is wrong with it.
        why: String,
    },
    /// The closed-form series the start comes from is resonant here.
    #[error(transparent)]
    Resonant(Box<crate::solve::PerturbationError>),
    /// The request picks no orbit of the model.
    #[error(transparent)]
    Pick(#[from] PickError),
    /// Every cell of a chart failed.
    #[error("no cell of the chart has an orbit ({cells} cells failed)")]
    AllFailed {
        /// The number of cells.
        cells: usize,
    },
}
