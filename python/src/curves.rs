//! Curves of bifurcations in two parameters, returning the command line's
//! document (`pendula continue --curve --format json`).

use crate::branches::family_and_period;
use crate::errors::{self, option};
use crate::model::Model;
use crate::orbits::{pick_error, rtol_in_range, start};
use crate::symbolic;
use crate::values;
use crate::watch::watched;
use pendula::analysis::curve::{Condition, CurveRequest, Span};
use pendula::analysis::{AnalysisError, Watch};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Curves of folds, period doublings or Neimark–Sacker points in
/// (`first`, `second`), one from each of the `starts`-th points of that
/// kind on the branch in `first` at `second`'s FROM: the document of
/// `pendula continue --curve --format json`, and whether every curve got
/// where it was asked.
#[pyfunction]
#[pyo3(signature = (model, kind, first, second, set=None, variant=None, initial=None, period=None, starts=None, max_points=400, step=None, segments=1, rtol=None, progress=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn curve<'py>(
    py: Python<'py>,
    model: &Model,
    kind: String,
    first: (String, f64, f64),
    second: (String, f64, f64),
    set: Option<&Bound<'py, PyDict>>,
    variant: Option<String>,
    initial: Option<&Bound<'py, PyAny>>,
    period: Option<String>,
    starts: Option<Vec<usize>>,
    max_points: usize,
    step: Option<f64>,
    segments: usize,
    rtol: Option<f64>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, bool)> {
    let condition = match kind.as_str() {
        "fold" => Condition::Fold,
        "PD" => Condition::Doubling,
        "NS" => Condition::Torus,
        k => {
            return Err(option(
                "kind",
                format!("'{k}' is none of 'fold', 'PD', 'NS'"),
            ));
        }
    };
    let starts = starts.unwrap_or_else(|| vec![1]);
    if starts.is_empty() || starts.contains(&0) {
        return Err(option("starts", "points are counted from 1 (at least one)"));
    }
    pendula::analysis::check_steps(step, segments, max_points).map_err(|e| match e {
        AnalysisError::Invalid { field, why } => option(field, why),
        e => errors::analysis(&model.path, e),
    })?;
    let rtol = rtol_in_range(rtol)?;
    let variant = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant)?;
    let params = d.scaled.parameters.clone();
    for (keyword, (name, ..)) in [("first", &first), ("second", &second)] {
        if !params.contains(name) {
            return Err(option(
                keyword,
                format!(
                    "'{name}' is not a parameter (parameters: {})",
                    params.join(", ")
                ),
            ));
        }
    }
    let path = model.path.clone();
    let pairs = values::pairs(set)?;
    let varied = [first.0.as_str(), second.0.as_str()];
    let fixed = values::fixed(&pairs, (&varied, "is varied"), &params)?;
    let mut at_from = fixed.clone();
    at_from.insert(first.0.clone(), first.1);
    at_from.insert(second.0.clone(), second.1);
    let (family, period_guess) =
        family_and_period(&d, (&first.0, None), &at_from, period.as_deref(), &path)?;
    let state = pendula::symbolic::names::state_names(&d.scaled.coordinates);
    let start = start(initial, &state, &params)?;
    let initial_text = crate::orbits::initial_text(initial)?;
    let problem =
        symbolic(py, || pendula::OrbitProblem::new(&d)).map_err(|e| errors::analysis(&path, e))?;
    let request = CurveRequest {
        start,
        period_guess,
        step,
        max_points,
        rtol,
        segments,
        ..CurveRequest::new(
            condition,
            Span::new(&first.0, first.1, first.2),
            Span::new(&second.0, second.1, second.2),
            fixed,
            family,
        )
    };
    let curves = watched(py, progress, |w| -> Result<_, AnalysisError> {
        let mut out = Vec::with_capacity(starts.len());
        for k in &starts {
            if w.interrupted() {
                break;
            }
            let r = CurveRequest {
                index: *k,
                ..request.clone()
            };
            out.push((*k, pendula::analysis::curve_watched(&problem, &r, w)?));
        }
        Ok(out)
    })?
    .map_err(|e| match e {
        AnalysisError::CurveStart { field: "from", why } => option("starts", why),
        AnalysisError::CurveStart { why, .. } => option("kind", why),
        AnalysisError::Invalid { field, why } => option(field, why),
        e => pick_error(&path, e),
    })?;
    let interrupted = curves.len() < starts.len()
        || curves.iter().any(|(_, c)| {
            matches!(
                c.stop,
                pendula::analysis::continuation::Stop::Interrupted { .. }
            )
        });
    if interrupted {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "pendula: the curve was interrupted",
        ));
    }
    let complete = curves.iter().all(|(_, c)| c.complete());
    let mut command = format!(
        "pendula continue {} --curve {kind} --vary {}={}:{} --vary {}={}:{}",
        model.path, first.0, first.1, first.2, second.0, second.1, second.2
    );
    if !pairs.is_empty() {
        command += &format!(" --set {}", values::text(&pairs));
    }
    let list: Vec<String> = starts.iter().map(|k| k.to_string()).collect();
    command += &format!(" --from {}", list.join(","));
    let options = [
        (
            "--variant",
            (variant != model.inner.default_variant).then(|| variant.clone()),
        ),
        ("--initial", initial_text),
        ("--period", period.clone()),
        ("--max-points", Some(max_points.to_string())),
        ("--step", step.map(|h| h.to_string())),
        ("--segments", (segments > 1).then(|| segments.to_string())),
        ("--rtol", Some(rtol.to_string())),
    ];
    for (flag, v) in options {
        if let Some(v) = v {
            command += &format!(" {flag} {v}");
        }
    }
    let header = pendula::report::curve::header(&model.inner, &variant, &request, &state, command);
    let doc = pendula::report::curve::json(header, &curves);
    Ok((pendula::report::json_text(&doc), complete))
}
