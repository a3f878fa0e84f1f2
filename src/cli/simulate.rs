//! `pendula simulate`: a trajectory of a model's scaled equations, written
//! as `time,state...` rows.

use super::args::{Assignments, SimulateFormat};
use super::errors::solve_error;
use super::{emit, option_error, parameter_values, variant_of};
use crate::analysis::{AnalysisError, Method, SimulateRequest, Start};
use crate::derive::derive;
use crate::error::{Error, Result};
use crate::report::{self};
use std::path::Path;

/// A failure of the library's simulation, for the command line.
pub(super) fn simulate_error(model: &Path, set: &Assignments, e: AnalysisError) -> Error {
    match e {
        AnalysisError::Invalid { field, why } => {
            let option = match field {
                "t_end" => "--t-end",
                "samples" => "--samples",
                "steps_per_period" => "--steps",
                _ => "--rtol",
            };
            option_error(option, why)
        }
        AnalysisError::Start(_) | AnalysisError::InitialLength { .. } => {
            option_error("--initial", e.to_string())
        }
        AnalysisError::Resonant(e) => solve_error(model, *e),
        AnalysisError::Numeric(source) => Error::Numeric {
            context: format!("{} at {set}", model.display()),
            source,
        },
        e => super::errors::analysis_error(model, e),
    }
}

/// Options of `pendula simulate`.
pub(super) struct SimulateOptions<'a> {
    pub(super) method: Method,
    pub(super) t_end: f64,
    pub(super) samples: usize,
    pub(super) initial: Option<&'a String>,
    pub(super) format: SimulateFormat,
}

/// `pendula simulate`: integrate the scaled exact equations (or the variant's
/// truncated series) and write `time,state...` at equally spaced times.
pub(super) fn simulate(
    model: &Path,
    variant: Option<&str>,
    set: &Assignments,
    opts: SimulateOptions<'_>,
    out: Option<&Path>,
) -> Result<()> {
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, crate::export::BUNDLED_ORDER)?;
    let (parameters, state) = crate::analysis::simulate::variables(&d);
    let values = parameter_values(set, &parameters, &d.scaled.large_parameter, true)?;
    let mut request = SimulateRequest {
        values,
        start: Start::Series,
        t_end: opts.t_end,
        samples: opts.samples,
        method: opts.method,
    };
    let fail = |e| simulate_error(model, set, e);
    request.check().map_err(fail)?;
    request.start = super::start::parse(opts.initial.map(String::as_str), &state, &parameters)?;
    let run = crate::analysis::simulate(&d, &request).map_err(fail)?;
    for w in &run.warnings {
        eprintln!("pendula: warning: {w}");
    }
    let series = report::trajectory::Trajectory::new(&run.time, &run.state, run.samples);
    let doc = match opts.format {
        SimulateFormat::Csv => series.csv(),
        SimulateFormat::Json => report::json_text(&series),
    };
    emit(&doc, out)
}
