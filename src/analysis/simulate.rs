//! A trajectory of a model's scaled equations (exact, or the variant's
//! truncated series where it says so) from a start, sampled at equally
//! spaced times: the question `pendula simulate` asks.

use super::orbit::{OrbitProblem, Period, Start};
use super::{AnalysisError, StartError};
use crate::derive::Derivation;
pub use crate::numeric::simulate::Method;
use std::collections::HashMap;

/// A trajectory asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateRequest {
    /// Every parameter's value.
    pub values: HashMap<String, f64>,
    /// The state at time 0 (the series: the closed form's, or the O(1)
    /// orbit's, at τ = 0).
    pub start: Start,
    /// The end time, in the model's scaled time.
    pub t_end: f64,
    /// Samples after time 0 (the trajectory has `samples + 1` rows).
    pub samples: usize,
    /// The integrator.
    pub method: Method,
}

impl SimulateRequest {
    /// The command line's defaults: from the series to 20π, 1000 samples,
    /// DOP853 at rtol 1e-10.
    pub fn new(values: HashMap<String, f64>) -> SimulateRequest {
        SimulateRequest {
            values,
            start: Start::Series,
            t_end: 20.0 * std::f64::consts::PI,
            samples: 1000,
            method: Method::Dop853 { rtol: 1e-10 },
        }
    }

    /// The request's own numbers in range: t_end positive and finite, at
    /// least one sample, at least one RK4 step, DOP853's rtol in (0, 1).
    pub fn check(&self) -> Result<(), AnalysisError> {
        let invalid = |field: &'static str, why: String| AnalysisError::Invalid { field, why };
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return Err(invalid(
                "t_end",
                format!("must be a positive number, got {}", self.t_end),
            ));
        }
        if self.samples == 0 {
            return Err(invalid("samples", "must be at least 1".into()));
        }
        match self.method {
            Method::Rk4 {
                steps_per_period: 0,
            } => Err(invalid("steps_per_period", "must be at least 1".into())),
            Method::Dop853 { rtol } if !(rtol > 0.0 && rtol < 1.0) => Err(invalid(
                "rtol",
                format!("must lie strictly between 0 and 1, got {rtol}"),
            )),
            _ => Ok(()),
        }
    }
}

/// The parameters (in the order systems take them) and the state names of
/// the equations [`simulate`] integrates for `d`: the exact ones, or the
/// variant's truncated series, whose parameters may differ.
pub fn variables(d: &Derivation) -> (Vec<String>, Vec<String>) {
    let f = crate::compile::evaluate::first_order(d, d.rhs_truncation());
    (f.params, f.state)
}

/// A trajectory: the time and state names, the samples, and the warnings
/// of a series start near a resonance.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// The time symbol.
    pub time: String,
    /// The state's names: coordinates, then velocities.
    pub state: Vec<String>,
    /// (t, y(t)) at `samples + 1` equally spaced times.
    pub samples: Vec<(f64, Vec<f64>)>,
    /// A warning per resonance of the series near the values (a series
    /// start only).
    pub warnings: Vec<String>,
}

/// The trajectory `request` asks for of `d`'s equations: exact, or the
/// variant's truncated series ([`Derivation::rhs_truncation`]). The series
/// start builds the orbit problem (Symbolica, this thread); an exact
/// resonance of the series is an error.
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::analysis::{SimulateRequest, Start, simulate};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/simple_pendulum.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let d = pendula::derive(&m, &m.default_variant, 1).unwrap();
/// let mut request = SimulateRequest::new([("mu".to_string(), 1e4)].into());
/// request.start = Start::State(vec![1e-3, 0.0]);
/// request.t_end = 1.0;
/// let run = simulate(&d, &request).unwrap();
/// // μ large and q small: q'' = −μ sin(q/μ) ≈ −q, so q(t) = 10⁻³ cos t
/// let (t, y) = run.samples.last().unwrap();
/// assert!((y[0] - 1e-3 * t.cos()).abs() < 1e-9);
/// ```
pub fn simulate(d: &Derivation, request: &SimulateRequest) -> Result<Simulation, AnalysisError> {
    request.check()?;
    let truncate = d.rhs_truncation();
    let f = crate::compile::evaluate::first_order(d, truncate);
    let values = &request.values;
    let mut warnings = Vec::new();
    let y0 = match request.start.given(values, &f.state)? {
        Some(y) => y,
        None => {
            let problem = OrbitProblem::new(d)?;
            warnings = problem
                .check_resonances(values)
                .map_err(|e| AnalysisError::Resonant(Box::new(e)))?;
            let period = problem
                .period(&Period::Forcing, values)
                .unwrap_or(std::f64::consts::TAU);
            let p = problem.param_vector(values)?;
            problem.guess(&request.start, &p, period)?
        }
    };
    StartError::finite(&f.time, &y0)?;
    let mut sys = crate::compile::system::system_for(d, truncate, values)
        .map_err(crate::numeric::NumericError::from)?;
    let samples = crate::numeric::simulate::simulate(
        sys.as_mut(),
        &y0,
        request.t_end,
        request.method,
        request.samples,
    )
    .map_err(crate::numeric::NumericError::from)?;
    Ok(Simulation {
        time: f.time,
        state: f.state,
        samples,
        warnings,
    })
}
