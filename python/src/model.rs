//! A model file, its derivations and its closed-form solutions.

use crate::errors::{self, lib, option};
use crate::symbolic;
use crate::values;
use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// A model file read and validated (`pendula.load`).
/// A mode drawn: equilibrium, mode, ω², the chain at rest, displaced + and −.
type Drawn = (
    usize,
    usize,
    f64,
    Vec<(f64, f64)>,
    Vec<(f64, f64)>,
    Vec<(f64, f64)>,
);

#[pyclass(frozen, module = "pendula._native")]
pub struct Model {
    pub(crate) inner: Arc<pendula::Model>,
    pub(crate) path: String,
}

/// Read the model file at `path`.
#[pyfunction]
pub fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Model> {
    let m = symbolic(py, || pendula::Model::load(&path)).map_err(lib)?;
    Ok(Model {
        inner: Arc::new(m),
        path: path.display().to_string(),
    })
}

impl Model {
    /// The variant `variant`, or the model's default.
    pub(crate) fn variant(&self, variant: Option<&str>) -> PyResult<String> {
        let m = &self.inner;
        match variant {
            None => Ok(m.default_variant.clone()),
            Some(v) if m.variants.contains_key(v) => Ok(v.to_string()),
            Some(v) => Err(option(
                "variant",
                format!(
                    "{}: no variant '{v}' (variants: {})",
                    self.path,
                    m.variants.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            )),
        }
    }

    /// The derivation the numeric questions take: the series order the
    /// generated modules have (none without a scaling).
    pub(crate) fn numeric_derivation(
        &self,
        py: Python<'_>,
        variant: &str,
    ) -> PyResult<pendula::Derivation> {
        let order = match self.inner.scaling.physical {
            true => 0,
            false => pendula::export::BUNDLED_ORDER,
        };
        let m = self.inner.clone();
        symbolic(py, move || pendula::derive(&m, variant, order)).map_err(lib)
    }
}

#[pymethods]
impl Model {
    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }
    /// The file it was read from.
    #[getter]
    fn path(&self) -> String {
        self.path.clone()
    }
    /// The generalized coordinates.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.inner.coordinates.clone()
    }
    /// The parameters.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.inner.parameters.clone()
    }
    /// The variants' names.
    #[getter]
    fn variants(&self) -> Vec<String> {
        self.inner.variants.keys().cloned().collect()
    }
    /// The default variant.
    #[getter]
    fn default_variant(&self) -> String {
        self.inner.default_variant.clone()
    }
    /// Whether the model has a `[scaling]` (a large parameter).
    #[getter]
    fn has_scaling(&self) -> bool {
        !self.inner.scaling.physical
    }
    /// Parameters declared but used nowhere.
    #[getter]
    fn unused_parameters(&self) -> Vec<String> {
        self.inner.unused_parameters()
    }

    /// The `[[checks]]` of a variant and the Euler–Lagrange equations against
    /// exact derivatives: the report, and the first failure's message (None
    /// when every check passes).
    #[pyo3(signature = (variant=None))]
    fn check(&self, py: Python<'_>, variant: Option<String>) -> PyResult<(String, Option<String>)> {
        let variant = self.variant(variant.as_deref())?;
        let m = self.inner.clone();
        let path = self.path.clone();
        symbolic(py, move || {
            let d = pendula::derive::derive_unchecked(&m, &variant, 0).map_err(lib)?;
            let textbook = pendula::derive::check::textbook(&d.model, &d.accelerations);
            let el = pendula::derive::check::euler_lagrange(&d.model, &d.equations);
            let doc = pendula::report::check::text(&m, &variant, &textbook, &el);
            let failure = match textbook.iter().enumerate().find(|(_, o)| !o.passed) {
                Some((k, o)) => Some(pendula::derive::check_error(&d.model, k, o).to_string()),
                None => el.iter().find(|o| !o.passed).map(|o| {
                    pendula::Error::Check {
                        context: format!("{path}: {}", o.what),
                        derived: o.derived,
                        expected: o.expected,
                        point: o.point.clone(),
                    }
                    .to_string()
                }),
            };
            Ok((doc, failure))
        })
    }

    /// The derivation of a variant to `order` in 1/μ (the exact equations
    /// only, order 0, without a scaling).
    #[pyo3(signature = (order=None, variant=None))]
    fn derive(
        &self,
        py: Python<'_>,
        order: Option<i64>,
        variant: Option<String>,
    ) -> PyResult<Derivation> {
        let variant = self.variant(variant.as_deref())?;
        let order = match (order, self.inner.scaling.physical) {
            (Some(_), true) => {
                return Err(option(
                    "order",
                    format!(
                        "{} has no [scaling]: a series in 1/mu needs a large parameter (without order, derive gives the exact equations in the physical variables)",
                        self.path
                    ),
                ));
            }
            (None, true) => 0,
            (o, false) => order_at_least_zero(o.unwrap_or(3))?,
        };
        let m = self.inner.clone();
        let d = symbolic(py, move || pendula::derive(&m, &variant, order)).map_err(lib)?;
        Ok(Derivation { inner: Arc::new(d) })
    }

    /// The periodic solution of the hierarchy to `order` (`parametric`:
    /// `NAME:ORDER`, a Hill operator as a series in NAME; `set`: harmonic
    /// balance at values, and the coefficients at them).
    #[pyo3(signature = (order=None, variant=None, parametric=None, set=None))]
    fn solve(
        &self,
        py: Python<'_>,
        order: Option<i64>,
        variant: Option<String>,
        parametric: Option<String>,
        set: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Solution> {
        let m = self.inner.clone();
        if m.scaling.physical {
            return Err(option(
                "order",
                format!(
                    "{}: the periodic solution is a series in 1/mu, and this model has no [scaling] (no large parameter)",
                    self.path
                ),
            ));
        }
        let order = order_at_least_zero(order.or(m.solve_order).unwrap_or(3))?;
        let variant = self.variant(variant.as_deref())?;
        let parametric = parametric
            .map(|p| {
                pendula::SolveOptions::parse_parametric(&p).map_err(|e| option("parametric", e))
            })
            .transpose()?;
        let pairs = values::pairs(set)?;
        let path = self.path.clone();
        let v = variant.clone();
        let sol = symbolic(py, move || {
            let d = pendula::derive(&m, &v, order).map_err(lib)?;
            let mu = d.scaled.large_parameter.clone();
            let exact = (!pairs.is_empty()).then(|| {
                pairs
                    .iter()
                    .filter(|(k, _)| *k != mu)
                    .map(|(k, v)| (k.clone(), pendula::solve::hill::decimal(*v)))
                    .collect()
            });
            let request = pendula::SolveRequest {
                parametric,
                values: exact,
            };
            request
                .check(&d)
                .map_err(|e| solve_request_error(&path, e))?;
            pendula::periodic_solution(&d, &request).map_err(|e| solve_request_error(&path, e))
        })?;
        Ok(Solution {
            kind: Kind::Forced(Arc::new(sol)),
            model: self.inner.name.clone(),
            variant,
            path: self.path.clone(),
        })
    }

    /// The free oscillation of `coordinate` with amplitude `amplitude` by
    /// Lindstedt–Poincaré to `order` (`convention`: "first-harmonic" or
    /// "initial").
    #[pyo3(signature = (coordinate, amplitude, order=None, variant=None, convention="first-harmonic"))]
    fn lindstedt(
        &self,
        py: Python<'_>,
        coordinate: String,
        amplitude: String,
        order: Option<i64>,
        variant: Option<String>,
        convention: &str,
    ) -> PyResult<Solution> {
        use pendula::solve::lindstedt::{LindstedtError, LindstedtOptions, LindstedtRequest};
        let convention = amplitude_convention(convention)?;
        let order = order_at_least_zero(order.unwrap_or(3))?;
        let variant = self.variant(variant.as_deref())?;
        if self.inner.scaling.physical {
            return Err(option(
                "coordinate",
                format!(
                    "{}: Lindstedt-Poincare solves a series in 1/mu, and this model has no [scaling] (no large parameter)",
                    self.path
                ),
            ));
        }
        let request = LindstedtRequest {
            variant: variant.clone(),
            options: LindstedtOptions::new(&coordinate, &amplitude, convention),
            order,
        };
        let m = self.inner.clone();
        let path = self.path.clone();
        let sol = symbolic(py, move || pendula::free_oscillation(&m, &request)).map_err(|e| match e {
            LindstedtError::Truncated(e) => option("order", e),
            LindstedtError::NotCoordinate { name, coordinates } => option(
                "coordinate",
                format!("'{name}' is not a scaled coordinate of {path} (scaled coordinates: {})", coordinates.join(", ")),
            ),
            LindstedtError::NameTaken(a) => option(
                "amplitude",
                format!("the amplitude name '{a}' is already a name of {path} (choose another, e.g. {a}_amp)"),
            ),
            LindstedtError::Derive(e) => lib(e),
            LindstedtError::Perturbation(e) => errors::solve(&path, e),
        })?;
        Ok(Solution {
            kind: Kind::Free(Arc::new(sol)),
            model: self.inner.name.clone(),
            variant,
            path: self.path.clone(),
        })
    }

    /// `pendula modes`: every equilibrium of the exact equations (or the
    /// point `at`, one expression per coordinate), with its linearization,
    /// characteristic polynomial, closed-form modes and, with every parameter
    /// in `set`, eigenvalues and stability: (JSON, text, LaTeX).
    #[pyo3(signature = (at=None, set=None, variant=None))]
    fn modes(
        &self,
        py: Python<'_>,
        at: Option<Vec<(String, String)>>,
        set: Option<Vec<(String, f64)>>,
        variant: Option<String>,
    ) -> PyResult<(String, String, String, Vec<Drawn>)> {
        use pendula::linear::LinearError;
        let variant = self.variant(variant.as_deref())?;
        let request = pendula::linear::ModesRequest {
            variant,
            at: at.clone().unwrap_or_default(),
            values: set.clone().unwrap_or_default(),
        };
        let m = self.inner.clone();
        let path = self.path.clone();
        symbolic(py, move || {
            let found = pendula::linear::modes(&m, &request).map_err(|e| match e {
                LinearError::Model(e) => lib(e),
                LinearError::Invalid { field, why } => {
                    option(if field == "at" { "at" } else { "set" }, why)
                }
                source => errors::raise(pendula::Error::Linear {
                    file: path.clone(),
                    source,
                }),
            })?;
            let mut command = format!("pendula modes {path}");
            let pairs = |v: Vec<String>| v.join(",");
            if let Some(at) = &at {
                command += &format!(
                    " --at {}",
                    pairs(at.iter().map(|(k, v)| format!("{k}={v}")).collect())
                );
            }
            if let Some(set) = &set {
                command += &format!(
                    " --set {}",
                    pairs(set.iter().map(|(k, v)| format!("{k}={v}")).collect())
                );
            }
            // the mode shapes drawn, where every parameter has its value
            let drawings = match found.parameters.is_empty() {
                true => pendula::linear::drawing::mode_drawings(&m, &found)
                    .map_err(|e| option("set", e.to_string()))?,
                false => Vec::new(),
            };
            Ok((
                pendula::report::json_text(&pendula::report::modes::json(command.clone(), &found)),
                pendula::report::modes::text(&command, &found),
                pendula::report::modes::latex(&command, &found),
                drawings
                    .into_iter()
                    .map(|d| (d.equilibrium, d.mode, d.squared, d.rest, d.plus, d.minus))
                    .collect(),
            ))
        })
    }

    /// The slow flow near the resonances `resonances` declare (each `P = P0 +
    /// SIGMA*mu^-K`) by first-order multiple scales: its document (JSON), its
    /// LaTeX, and, for a coupled flow (several coordinates or detunings), its
    /// formulas one by one (JSON; `None` for one coordinate). `order` 2 (one
    /// coordinate) adds the terms of order mu^-2K, the backbone's amplitude
    /// in `convention` ("first-harmonic" or "initial").
    #[pyo3(signature = (resonances, variant=None, order=1, convention="first-harmonic"))]
    fn resonance(
        &self,
        py: Python<'_>,
        resonances: Vec<String>,
        variant: Option<String>,
        order: i64,
        convention: &str,
    ) -> PyResult<(String, String, Option<String>)> {
        use pendula::solve::scales::{Flow, Order};
        let order = match (order, amplitude_convention(convention)?) {
            (1, pendula::solve::lindstedt::Amplitude::FirstHarmonic) => Order::First,
            (1, _) => {
                return Err(option(
                    "convention",
                    "the first-order slow flow has one amplitude (the first harmonic's): the convention is for order=2",
                ));
            }
            (2, c) => Order::Second(c),
            (o, _) => {
                return Err(option(
                    "order",
                    format!("{o}: the slow flow is built to order 1 or 2 in mu^-K"),
                ));
            }
        };
        let variant = self.variant(variant.as_deref())?;
        let m = self.inner.clone();
        let path = self.path.clone();
        symbolic(py, move || {
            let (d, flow) = flows(&path, &m, &variant, &resonances, order)?;
            let (time, mu) = (&d.scaled.time, &d.scaled.large_parameter);
            Ok(match flow {
                Flow::Single(s) => (
                    pendula::report::json_text(&pendula::report::slow::json(&s, &m.name, &variant)),
                    pendula::report::slow::latex(&s, &m.name, &variant, time, mu),
                    None,
                ),
                Flow::Coupled(c) => (
                    pendula::report::json_text(&pendula::report::coupled::json(
                        &c, &m.name, &variant,
                    )),
                    pendula::report::coupled::latex(&c, &m.name, &variant, time, mu),
                    Some(
                        serde_json::to_string(&pendula::report::formulas::coupled(&c))
                            .expect("formulas serialise"),
                    ),
                ),
            })
        })
    }
}

/// The slow flow of a variant near the declared resonances, errors worded
/// for Python.
pub(crate) fn flows(
    path: &str,
    m: &pendula::Model,
    variant: &str,
    texts: &[String],
    order: pendula::solve::scales::Order,
) -> PyResult<(pendula::Derivation, pendula::solve::scales::Flow)> {
    use pendula::solve::scales::ResonanceError;
    if m.scaling.physical {
        return Err(option(
            "resonance",
            format!(
                "{path}: the slow flow is an expansion in 1/mu, and this model has no [scaling] (no large parameter)"
            ),
        ));
    }
    let texts: Vec<&str> = texts.iter().map(String::as_str).collect();
    pendula::solve::scales::flow_near_to(m, variant, &texts, order).map_err(|e| match e {
        ResonanceError::Perturbation(e) => errors::solve(path, e),
        ResonanceError::Derive(e) => lib(e),
        e => option("resonance", e),
    })
}

/// "first-harmonic" or "initial".
fn amplitude_convention(c: &str) -> PyResult<pendula::solve::lindstedt::Amplitude> {
    use pendula::solve::lindstedt::Amplitude;
    match c {
        "first-harmonic" => Ok(Amplitude::FirstHarmonic),
        "initial" => Ok(Amplitude::Initial),
        c => Err(option(
            "convention",
            format!("'{c}' is neither 'first-harmonic' nor 'initial'"),
        )),
    }
}

fn order_at_least_zero(order: i64) -> PyResult<i64> {
    match order {
        0.. => Ok(order),
        _ => Err(option("order", format!("must be 0 or more, got {order}"))),
    }
}

fn solve_request_error(path: &str, e: pendula::solve::SolveError) -> PyErr {
    use pendula::solve::SolveError;
    match e {
        SolveError::Truncated(e) => option(
            "order",
            format!("{e}; solve to order {} at most", e.truncation),
        ),
        e @ SolveError::NotParameter { .. } => option("parametric", e),
        SolveError::Derive(e) => lib(e),
        SolveError::Perturbation { error, .. } => errors::solve(path, *error),
    }
}

/// A derivation: the Lagrangian, the Euler–Lagrange equations, the scaled
/// equations and their series.
#[pyclass(frozen, module = "pendula._native")]
pub struct Derivation {
    inner: Arc<pendula::Derivation>,
}

#[pymethods]
impl Derivation {
    /// The document of `pendula derive --format json`.
    fn document(&self, py: Python<'_>) -> String {
        let d = self.inner.clone();
        symbolic(py, move || {
            pendula::report::json_text(&pendula::report::json(&d))
        })
    }
    /// The document of `pendula derive` (text).
    fn text(&self, py: Python<'_>) -> String {
        let d = self.inner.clone();
        symbolic(py, move || pendula::report::text(&d))
    }
    /// The document of `pendula derive --format latex`.
    fn latex(&self, py: Python<'_>) -> String {
        let d = self.inner.clone();
        symbolic(py, move || pendula::report::latex(&d))
    }
    /// Each formula printed in model-file syntax and in LaTeX (JSON).
    fn formulas(&self, py: Python<'_>) -> String {
        let d = self.inner.clone();
        symbolic(py, move || {
            serde_json::to_string(&pendula::report::formulas::derivation(&d))
                .expect("formulas serialise")
        })
    }
}

/// A closed-form solution: forced (the hierarchy's) or free (Lindstedt's).
pub(crate) enum Kind {
    Forced(Arc<pendula::PeriodicSolution>),
    Free(Arc<pendula::FreeOscillation>),
}

/// A closed-form periodic solution.
#[pyclass(frozen, module = "pendula._native")]
pub struct Solution {
    kind: Kind,
    model: String,
    variant: String,
    path: String,
}

#[pymethods]
impl Solution {
    /// Whether it is a free oscillation (Lindstedt–Poincaré).
    #[getter]
    fn free(&self) -> bool {
        matches!(self.kind, Kind::Free(_))
    }

    /// The document of `pendula solve --format json` (with `set`: the
    /// coefficients at those values).
    #[pyo3(signature = (set=None))]
    fn document(&self, py: Python<'_>, set: Option<&Bound<'_, PyDict>>) -> PyResult<String> {
        let pairs = values::pairs(set)?;
        let (model, variant, path) = (self.model.clone(), self.variant.clone(), self.path.clone());
        match &self.kind {
            Kind::Forced(sol) => {
                let sol = sol.clone();
                let v = (!pairs.is_empty())
                    .then(|| {
                        values::of_parameters(&pairs, &sol.parameters, &sol.large_parameter, false)
                    })
                    .transpose()?;
                symbolic(py, move || {
                    let mut j = pendula::report::solution::json(&sol, &model, &variant);
                    if let Some(v) = v {
                        let numbers = pendula::report::solution::numeric_coefficients(&sol, &v)
                            .map_err(|e| errors::solve(&path, e))?;
                        j.values = Some(pendula::report::solution::values_json(&sol, &v, &numbers));
                    }
                    Ok(pendula::report::json_text(&j))
                })
            }
            Kind::Free(sol) => {
                let sol = sol.clone();
                let v = (!pairs.is_empty())
                    .then(|| {
                        values::of_parameters(&pairs, &sol.parameters, &sol.large_parameter, true)
                    })
                    .transpose()?;
                symbolic(py, move || {
                    let mut j = pendula::report::lindstedt::json(&sol, &model, &variant);
                    if let Some(v) = v {
                        let omega = frequency(&sol, &v, &path)?;
                        j.values = Some(pendula::report::lindstedt::FreeValuesJson::new(&v, omega));
                    }
                    Ok(pendula::report::json_text(&j))
                })
            }
        }
    }

    /// The document of `pendula solve --format latex`.
    fn latex(&self, py: Python<'_>) -> String {
        let (model, variant) = (self.model.clone(), self.variant.clone());
        match &self.kind {
            Kind::Forced(sol) => {
                let sol = sol.clone();
                symbolic(py, move || {
                    pendula::report::solution::latex(&sol, &model, &variant)
                })
            }
            Kind::Free(sol) => {
                let sol = sol.clone();
                symbolic(py, move || {
                    pendula::report::lindstedt::latex(&sol, &model, &variant)
                })
            }
        }
    }

    /// Each order (and each frequency term) in model-file syntax and in LaTeX (JSON).
    fn formulas(&self, py: Python<'_>) -> String {
        let f = match &self.kind {
            Kind::Forced(sol) => {
                let sol = sol.clone();
                symbolic(py, move || pendula::report::formulas::solution(&sol))
            }
            Kind::Free(sol) => {
                let sol = sol.clone();
                symbolic(py, move || {
                    pendula::report::formulas::free_oscillation(&sol)
                })
            }
        };
        serde_json::to_string(&f).expect("formulas serialise")
    }

    /// The solution's state (coordinates, then their τ-derivatives) at the
    /// times `tau` and the parameter values `set` (every parameter, μ
    /// included): an array of shape (2n, len(tau)). A resonant value is an
    /// error; one within 5 % of a resonance, a warning in the second element.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        tau: PyReadonlyArray1<'py, f64>,
        set: &Bound<'py, PyDict>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<String>)> {
        let pairs = values::pairs(Some(set))?;
        let tau: Vec<f64> = tau.as_slice()?.to_vec();
        let path = self.path.clone();
        let (rows, warnings) = match &self.kind {
            Kind::Forced(sol) => {
                let sol = sol.clone();
                let v = values::of_parameters(&pairs, &sol.parameters, &sol.large_parameter, true)?;
                symbolic(py, move || -> PyResult<_> {
                    let warnings = sol
                        .check_parameters(&v)
                        .map_err(|e| errors::solve(&path, e))?;
                    let f = pendula::compile::evaluate::solution(&sol, &sol.parameters);
                    Ok((sample(&f, &v, &tau, 1.0)?, warnings))
                })?
            }
            Kind::Free(sol) => {
                let sol = sol.clone();
                let v = values::of_parameters(&pairs, &sol.parameters, &sol.large_parameter, true)?;
                symbolic(py, move || -> PyResult<_> {
                    let warnings = sol
                        .check_parameters(&v)
                        .map_err(|e| errors::solve(&path, e))?;
                    let omega = frequency(&sol, &v, &path)?;
                    let (_, f) =
                        pendula::compile::evaluate::free_oscillation(&sol, &sol.parameters);
                    Ok((sample(&f, &v, &tau, omega)?, warnings))
                })?
            }
        };
        Ok((PyArray2::from_vec2(py, &rows)?, warnings))
    }
}

/// ω of a free oscillation at all its parameters' values, a positive number
/// (or the amplitude is too large for the series).
fn frequency(
    sol: &pendula::FreeOscillation,
    v: &std::collections::HashMap<String, f64>,
    path: &str,
) -> PyResult<f64> {
    let omega = sol.frequency_at(v).map_err(|e| errors::solve(path, e))?;
    match omega.is_finite() && omega > 0.0 {
        true => Ok(omega),
        false => Err(option(
            "set",
            format!(
                "the series gives the frequency {omega} at these values: not a frequency (the amplitude is too large for the series)"
            ),
        )),
    }
}

/// Formulas of the time alone, at all their parameters' values, sampled at
/// θ = ω τ: one row per output.
fn sample(
    f: &pendula::Formulas,
    values: &std::collections::HashMap<String, f64>,
    tau: &[f64],
    omega: f64,
) -> PyResult<Vec<Vec<f64>>> {
    let mut e = pendula::Evaluator::new(f, values, pendula::Backend::Jit).map_err(lib)?;
    let n = e.outputs();
    let mut rows = vec![Vec::with_capacity(tau.len()); n];
    let mut out = vec![0.0; n];
    for t in tau {
        e.call(omega * t, &[], &[], &mut out);
        rows.iter_mut().zip(&out).for_each(|(r, v)| r.push(*v));
    }
    Ok(rows)
}
