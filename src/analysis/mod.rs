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
pub mod curve;
pub mod energy;
pub mod equilibria;
mod error;
pub mod family;
pub mod hopf_cycles;
pub mod orbit;
pub mod plan;
pub mod response;
pub mod simulate;
pub mod stability;
pub mod steady;
mod switch;
pub mod watch;

pub use crate::numeric::floquet::{Limits, RTOL, checked_rtol};
pub use branch_start::check_steps;
pub use chart::{Axis, Cell, CellClass, Chart, ChartRequest, Filter, chart, chart_watched};
pub use continuation::{
    Continuation, ContinuationRequest, Family, continuation, continuation_watched,
};
pub use curve::{Condition, Curve, CurvePoint, CurveRequest, Span, Special, curve, curve_watched};
pub use error::{
    AnalysisError, EnergyError, IncompleteError, PeriodError, ResponseError, StartError,
};
pub use family::{Member, OrbitKind, PickError};
pub use orbit::{Orbit, OrbitProblem, Period, SURVEY, Start};
pub use plan::PortableProblem;
pub use simulate::{Method, SimulateRequest, Simulation, simulate};
pub use stability::{PeriodSource, PeriodicOrbit, StabilityRequest, stability};
pub use watch::{Unwatched, Watch};
