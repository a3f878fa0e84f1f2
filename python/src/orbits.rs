//! The numeric questions: a trajectory, one periodic orbit and its
//! multipliers, a chart, a branch, a response. Each returns the command
//! line's document (JSON) and NumPy arrays.

use crate::errors::{self, option};
use crate::model::Model;
use crate::symbolic;
use crate::values;
use crate::watch::watched;
use num_complex::Complex64;
use numpy::{PyArray1, PyArray2};
use pendula::analysis::family::Given;
use pendula::analysis::{AnalysisError, Member, PickError, Start};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A document with arrays: the JSON text and the arrays of the result.
type Documented<'py, A, B> = PyResult<(String, Bound<'py, A>, Bound<'py, B>)>;

/// A trajectory's document, times, states and the state's names.
type Trajectory<'py> = PyResult<(
    String,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    Vec<String>,
)>;

/// `initial=`: "series", "zero", numbers, or expressions of the parameters.
pub(crate) fn start(
    initial: Option<&Bound<'_, PyAny>>,
    state: &[String],
    params: &[String],
) -> PyResult<Start> {
    let Some(initial) = initial else {
        return Ok(Start::Series);
    };
    if let Ok(word) = initial.extract::<String>() {
        return match word.as_str() {
            "series" => Ok(Start::Series),
            "zero" => Ok(Start::Zero),
            w => Err(option(
                "initial",
                format!("'{w}' is neither 'series', 'zero' nor a state (a sequence of numbers)"),
            )),
        };
    }
    let entries: Vec<Bound<'_, PyAny>> = initial
        .try_iter()
        .map_err(|_| option("initial", "not 'series', 'zero' or a sequence"))?
        .collect::<PyResult<_>>()?;
    if entries.len() != state.len() {
        return Err(option(
            "initial",
            format!(
                "{} values given, the state has {} ({})",
                entries.len(),
                state.len(),
                state.join(", ")
            ),
        ));
    }
    if let Ok(numbers) = entries
        .iter()
        .map(|e| e.extract::<f64>())
        .collect::<PyResult<Vec<f64>>>()
    {
        if let Some(v) = numbers.iter().find(|v| !v.is_finite()) {
            return Err(option("initial", format!("'{v}' is not finite")));
        }
        return Ok(Start::State(numbers));
    }
    let exprs = entries
        .iter()
        .map(|e| match e.extract::<f64>() {
            Ok(v) => values::expression("initial", &v.to_string(), params),
            Err(_) => values::expression("initial", &e.str()?.to_string(), params),
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Start::Expressions(exprs))
}

/// `initial=` as the command line's `--initial` writes it (`series`,
/// `zero`, or `a,b,...`).
pub(crate) fn initial_text(initial: Option<&Bound<'_, PyAny>>) -> PyResult<Option<String>> {
    let Some(initial) = initial else {
        return Ok(None);
    };
    if let Ok(word) = initial.extract::<String>() {
        return Ok(Some(word));
    }
    let entries: Vec<String> = initial
        .try_iter()?
        .map(|e| e.and_then(|e| Ok(e.str()?.to_string())))
        .collect::<PyResult<_>>()?;
    Ok(Some(entries.join(",")))
}

/// A value of `name` that must be positive and finite.
pub(crate) fn positive(name: &str, v: f64) -> PyResult<f64> {
    match v.is_finite() && v > 0.0 {
        true => Ok(v),
        false => Err(option(name, format!("must be a positive number, got {v}"))),
    }
}

/// A trajectory: the document of `pendula simulate --format json`, the
/// times and the states (one row per sample).
#[pyfunction]
#[pyo3(signature = (model, set, variant=None, t_end=None, samples=1000, method="dop853", rtol=1e-10, steps=100, initial=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn simulate<'py>(
    py: Python<'py>,
    model: &Model,
    set: &Bound<'py, PyDict>,
    variant: Option<String>,
    t_end: Option<f64>,
    samples: usize,
    method: &str,
    rtol: f64,
    steps: usize,
    initial: Option<&Bound<'py, PyAny>>,
) -> Trajectory<'py> {
    use pendula::analysis::{Method, SimulateRequest};
    let method = match method {
        "dop853" => Method::Dop853 { rtol },
        "rk4" => Method::Rk4 {
            steps_per_period: steps,
        },
        m => {
            return Err(option(
                "method",
                format!("'{m}' is neither 'dop853' nor 'rk4'"),
            ));
        }
    };
    let variant = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant)?;
    let (parameters, state) = pendula::analysis::simulate::variables(&d);
    let pairs = values::pairs(Some(set))?;
    let mut request = SimulateRequest::new(values::of_parameters(
        &pairs,
        &parameters,
        &d.scaled.large_parameter,
        true,
    )?);
    request.t_end = t_end.unwrap_or(request.t_end);
    request.samples = samples;
    request.method = method;
    request.check().map_err(|e| match e {
        AnalysisError::Invalid { field, why } => option(
            if field == "steps_per_period" {
                "steps"
            } else {
                field
            },
            why,
        ),
        e => errors::analysis(&model.path, e),
    })?;
    request.start = start(initial, &state, &parameters)?;
    let path = model.path.clone();
    let run = symbolic(py, || pendula::simulate(&d, &request)).map_err(|e| match e {
        AnalysisError::Resonant(e) => errors::solve(&path, *e),
        e => errors::analysis(&path, e),
    })?;
    warn(py, &run.warnings)?;
    let times: Vec<f64> = run.samples.iter().map(|(t, _)| *t).collect();
    let rows: Vec<Vec<f64>> = run.samples.iter().map(|(_, y)| y.clone()).collect();
    let doc =
        pendula::report::trajectory::Trajectory::new(&run.time, &run.state, run.samples.clone());
    Ok((
        pendula::report::json_text(&doc),
        PyArray1::from_vec(py, times),
        PyArray2::from_vec2(py, &rows)?,
        run.state.clone(),
    ))
}

/// `warnings.warn` each line.
fn warn(py: Python<'_>, lines: &[String]) -> PyResult<()> {
    let warnings = py.import("warnings")?;
    for w in lines {
        warnings.call_method1("warn", (format!("pendula: {w}"),))?;
    }
    Ok(())
}

/// The keyword of a given member.
fn keyword(g: Given) -> &'static str {
    match g {
        Given::Amplitude => "amplitude",
        Given::Energy => "energy",
        Given::Period => "period",
        Given::PeriodGuess => "period_guess",
    }
}

/// `amplitude=("q", 0.5)`: the coordinate's index and the value.
pub(crate) fn coordinate_amplitude(
    a: Option<(String, f64)>,
    coordinates: &[String],
) -> PyResult<Option<(usize, f64)>> {
    let Some((name, value)) = a else {
        return Ok(None);
    };
    let k = coordinates.iter().position(|c| *c == name).ok_or_else(|| {
        option(
            "amplitude",
            format!(
                "'{name}' is not a coordinate of the scaled equations ({})",
                coordinates.join(", ")
            ),
        )
    })?;
    match value.is_finite() && value != 0.0 {
        true => Ok(Some((k, value))),
        false => Err(option(
            "amplitude",
            format!("'{value}' is not a finite nonzero number"),
        )),
    }
}

/// A failure to pick an orbit, for the keyword that picks it.
pub(crate) fn pick_error(path: &str, e: AnalysisError) -> PyErr {
    match e {
        AnalysisError::Pick(p) => {
            let name = match &p {
                PickError::Forced(g) | PickError::NotConservative(g) => keyword(*g),
                PickError::GuessWithPeriod | PickError::NoReturn => "period_guess",
                PickError::NoStart => "initial",
                PickError::NoPeriod { .. } => "period",
                PickError::VaryCoordinate { .. } | PickError::UnknownVary { .. } => "vary",
                PickError::AmplitudeVaried { by, .. } => keyword(*by),
                PickError::BelowRest { .. } | PickError::NotFinite(_) => "energy",
                _ => "amplitude",
            };
            option(name, format!("{path}: {p}"))
        }
        AnalysisError::Energy(m) => option("energy", m),
        AnalysisError::Start(_) | AnalysisError::InitialLength { .. } => option("initial", e),
        e => errors::analysis(path, e),
    }
}

/// One periodic orbit and its Floquet multipliers: the document of
/// `pendula stability --format json`, the start state and the multipliers.
#[pyfunction]
#[pyo3(signature = (model, set, variant=None, period=None, amplitude=None, energy=None, period_guess=None, initial=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn stability<'py>(
    py: Python<'py>,
    model: &Model,
    set: &Bound<'py, PyDict>,
    variant: Option<String>,
    period: Option<&Bound<'py, PyAny>>,
    amplitude: Option<(String, f64)>,
    energy: Option<f64>,
    period_guess: Option<f64>,
    initial: Option<&Bound<'py, PyAny>>,
) -> Documented<'py, PyArray1<f64>, PyArray1<Complex64>> {
    use pendula::analysis::{OrbitKind, StabilityRequest};
    period_guess
        .map(|p| positive("period_guess", p))
        .transpose()?;
    let picks = [amplitude.is_some(), energy.is_some(), period.is_some()];
    if picks.iter().filter(|p| **p).count() > 1 {
        return Err(option(
            "amplitude",
            "give one of amplitude, energy and period: each picks one member of a family",
        ));
    }
    if let Some(e) = energy.filter(|e| !e.is_finite()) {
        return Err(option(
            "energy",
            format!("must be a finite number, got {e}"),
        ));
    }
    let variant = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant)?;
    let params = &d.scaled.parameters;
    let pairs = values::pairs(Some(set))?;
    let v = values::of_parameters(&pairs, params, &d.scaled.large_parameter, true)?;
    let period = period
        .map(|p| -> PyResult<f64> {
            let t = match p.extract::<f64>() {
                Ok(t) => t,
                Err(_) => {
                    let text: String = p
                        .extract()
                        .map_err(|_| option("period", "neither a number nor an expression"))?;
                    values::expression("period", &text, params)?
                        .eval(&pendula::analysis::orbit::with_pi(&v))
                        .map_err(|e| option("period", format!("'{text}': {e}")))?
                }
            };
            positive("period", t)
        })
        .transpose()?;
    let state = pendula::symbolic::names::state_names(&d.scaled.coordinates);
    let start = start(initial, &state, params)?;
    let member = match (
        coordinate_amplitude(amplitude, &d.scaled.coordinates)?,
        energy,
        period,
    ) {
        (Some((coordinate, value)), _, _) => Some(Member::Amplitude { coordinate, value }),
        (_, Some(e), _) => Some(Member::Energy(e)),
        (_, _, Some(t)) => Some(Member::Period(t)),
        _ => None,
    };
    let request = StabilityRequest {
        values: v,
        member,
        period_guess,
        start,
    };
    let kind = OrbitKind::of(&d);
    let path = model.path.clone();
    request
        .check(kind)
        .map_err(|e| pick_error(&path, e.into()))?;
    let at = values::text(&pairs);
    let (doc, orbit) = symbolic(py, || -> PyResult<_> {
        let problem = pendula::OrbitProblem::new(&d).map_err(|e| errors::analysis(&path, e))?;
        if request.start == Start::Series && kind != OrbitKind::Conservative {
            let w = problem
                .check_resonances(&request.values)
                .map_err(|e| errors::solve(&path, e))?;
            Python::with_gil(|py| warn(py, &w))?;
        }
        let orbit = pendula::stability(&d, &problem, &request).map_err(|e| pick_error(&path, e))?;
        let doc = pendula::report::stability::Stability::new(&d, &request.values, &at, &orbit);
        Ok((pendula::report::json_text(&doc), orbit))
    })?;
    Ok((
        doc,
        PyArray1::from_vec(py, orbit.initial.clone()),
        PyArray1::from_vec(
            py,
            orbit
                .multipliers
                .iter()
                .map(|z| Complex64::new(z.re, z.im))
                .collect(),
        ),
    ))
}

/// An axis `(name, from, to, n)`.
fn axis(name: &str, a: (String, f64, f64, usize)) -> PyResult<pendula::Axis> {
    let (n_, from, to, n) = a;
    if !(from.is_finite() && to.is_finite()) || n < 1 {
        return Err(option(
            name,
            format!("({n_}, {from}, {to}, {n}): the bounds must be finite and n at least 1"),
        ));
    }
    Ok(pendula::Axis {
        name: n_,
        from,
        to,
        n,
    })
}

/// A stability chart over one or two parameters: the document of `pendula
/// chart --format json`, and per cell the largest multiplier modulus (NaN
/// where no orbit was found) and the class (0 stable, 1 unstable, 2
/// filtered, 3 failed), each of shape (ny, nx).
#[pyfunction]
#[pyo3(signature = (model, x, y=None, set=None, variant=None, period=None, initial=None, rtol=None, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)] // one argument per keyword
pub fn chart<'py>(
    py: Python<'py>,
    model: &Model,
    x: (String, f64, f64, usize),
    y: Option<(String, f64, f64, usize)>,
    set: Option<&Bound<'py, PyDict>>,
    variant: Option<String>,
    period: Option<String>,
    initial: Option<&Bound<'py, PyAny>>,
    rtol: Option<f64>,
    threads: Option<usize>,
    progress: Option<&Bound<'py, PyAny>>,
) -> Documented<'py, PyArray2<f64>, PyArray2<u8>> {
    use pendula::analysis::chart::{AxisError, Which};
    use pendula::analysis::{CellClass, ChartRequest, Period, PortableProblem};
    if threads == Some(0) {
        return Err(option("threads", "must be at least 1"));
    }
    let rtol = rtol_in_range(rtol)?;
    let (x, y) = (axis("x", x)?, y.map(|a| axis("y", a)).transpose()?);
    let variant_name = model.variant(variant.as_deref())?;
    let d = model.numeric_derivation(py, &variant_name)?;
    let params = d.scaled.parameters.clone();
    let mut request = ChartRequest::new(&params, x.clone(), y.clone()).map_err(|e| {
        let name = match e {
            AxisError::NotParameter {
                which: Which::X, ..
            } => "x",
            _ => "y",
        };
        option(name, e)
    })?;
    let swept: Vec<&str> = std::iter::once(&x)
        .chain(y.as_ref())
        .map(|a| a.name.as_str())
        .collect();
    let pairs = values::pairs(set)?;
    request.fixed = values::fixed(&pairs, (&swept, "is swept"), &params)?;
    request.period = match &period {
        None => Period::Forcing,
        Some(t) => Period::Given(values::expression("period", t, &params)?),
    };
    let state = pendula::symbolic::names::state_names(&d.scaled.coordinates);
    request.start = start(initial, &state, &params)?;
    request.limits = pendula::analysis::Limits {
        rtol,
        ..pendula::analysis::SURVEY
    };
    request.threads = threads;
    let path = model.path.clone();
    let (portable, problem) = symbolic(py, || -> PyResult<_> {
        let portable = PortableProblem::of(&d).map_err(|e| errors::analysis(&path, e))?;
        let problem = portable.problem().map_err(|e| errors::analysis(&path, e))?;
        Ok((portable, problem))
    })?;
    let c = watched(py, progress, |w| {
        pendula::analysis::chart_watched(&problem, &request, w)
    })?
    .map_err(|e| errors::analysis(&path, e))?;
    let command = chart_command(&model.path, &x, y.as_ref(), &pairs, &period, rtol);
    let header =
        pendula::report::chart::header(&model.inner, &variant_name, &request, &portable, command);
    let doc = pendula::report::json_text(&pendula::report::chart::ChartJson {
        header,
        cells: &c.cells,
    });
    let (nx, ny) = (x.n, y.as_ref().map_or(1, |a| a.n));
    let mut modulus = vec![vec![f64::NAN; nx]; ny];
    let mut class = vec![vec![3u8; nx]; ny];
    for (k, cell) in c.cells.iter().enumerate() {
        let (j, i) = (k / nx, k % nx);
        modulus[j][i] = cell.max_modulus.unwrap_or(f64::NAN);
        class[j][i] = match cell.class {
            CellClass::Stable => 0,
            CellClass::Unstable => 1,
            CellClass::Filtered => 2,
            CellClass::Failed => 3,
        };
    }
    Ok((
        doc,
        PyArray2::from_vec2(py, &modulus)?,
        PyArray2::from_vec2(py, &class)?,
    ))
}

pub(crate) fn rtol_in_range(rtol: Option<f64>) -> PyResult<f64> {
    pendula::analysis::checked_rtol(rtol).map_err(|why| option("rtol", why))
}

/// The command line that asks the same chart.
fn chart_command(
    path: &str,
    x: &pendula::Axis,
    y: Option<&pendula::Axis>,
    pairs: &[(String, f64)],
    period: &Option<String>,
    rtol: f64,
) -> String {
    let axis = |a: &pendula::Axis| format!("{}={}:{}:{}", a.name, a.from, a.to, a.n);
    let mut c = format!("pendula chart {path} --x {}", axis(x));
    if let Some(y) = y {
        c += &format!(" --y {}", axis(y));
    }
    if !pairs.is_empty() {
        c += &format!(" --set {}", values::text(pairs));
    }
    if let Some(p) = period {
        c += &format!(" --period {p}");
    }
    if rtol != pendula::analysis::RTOL {
        c += &format!(" --rtol {rtol}");
    }
    c
}
