//! Numeric evaluators of derived formulas.
//!
//! Every formula is evaluated with one signature, `f(t, state, params) → out`:
//! `state` holds the coordinates qᵢ then their derivatives qᵢ', `params` the
//! free parameters in declared order. Behind the one [`Evaluator`] type sit
//! Symbolica's optimised instruction evaluator and its JIT. Parameters given
//! values at construction are folded into the formulas as exact rationals.

use crate::derive::Derivation;
use crate::solve::PeriodicSolution;
use crate::symbolic::names::velocity;
use crate::symbolic::{diff, subs, symbols, var};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};
use symbolica::evaluate::{ExpressionEvaluator, JITCompilationSettings, JITCompiledEvaluator};

/// Errors of building an evaluator.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvaluateError {
    /// A formula uses a symbol that is neither time, state nor parameter.
    #[error(
        "formula {index} uses '{symbol}', which is not the time, a state variable or a parameter"
    )]
    UnknownSymbol {
        /// Output index.
        index: usize,
        /// The symbol.
        symbol: String,
    },
    /// A fixed value names no parameter.
    #[error("'{0}' is not a parameter (parameters: {1})")]
    UnknownParameter(String, String),
    /// A fixed value is not finite.
    #[error("parameter '{0}' must be finite")]
    NotFinite(String),
    /// A formula divides by an expression that vanishes at the given values.
    #[error("formula {index} divides by {divisor}, which is 0 at {at}")]
    DivisionByZero {
        /// Output index.
        index: usize,
        /// The fixed values, `name=value, …`.
        at: String,
        /// The vanishing divisor.
        divisor: String,
    },
    /// A formula is not finite at the given parameter values (a division by zero).
    #[error("formula {index} is not finite at {at}: it holds {number}")]
    NotFiniteFormula {
        /// Output index.
        index: usize,
        /// The fixed values, `name=value, …`.
        at: String,
        /// The offending number as Symbolica prints it.
        number: String,
    },
    /// A parameter has no value.
    #[error("no value for parameter '{0}'")]
    MissingParameter(String),
    /// Symbolica refused to build the evaluator.
    #[error("cannot build the evaluator: {0}")]
    Build(String),
}

/// Which engine evaluates (both give the same numbers: see [`Evaluator`]).
///
/// ```
/// use pendula::{Backend, Evaluator, compile::evaluate::first_order};
/// let m = pendula::Model::load("derivations/simple_pendulum.toml".as_ref()).unwrap();
/// let f = first_order(&pendula::derive(&m, "exact", 0).unwrap(), None);
/// // q'' = -mu sin(q/mu) at q = 1, mu = 2
/// let mut out = [[0.0; 2]; 2];
/// for (i, b) in [Backend::Interpreted, Backend::Jit].into_iter().enumerate() {
///     let mut e = Evaluator::new(&f, &Default::default(), b).unwrap();
///     e.call(0.0, &[1.0, 0.0], &[2.0], &mut out[i]);
/// }
/// assert!((out[0][1] + 2.0 * 0.5f64.sin()).abs() < 1e-15 && out[0] == out[1]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// Symbolica's optimised instruction evaluator (Horner schemes, shared
    /// subexpressions), interpreted.
    Interpreted,
    /// The same instructions compiled to machine code by Symbolica's JIT.
    Jit,
}

/// A vector of formulas over (time, state, parameters), the common input of
/// evaluators and code export.
///
/// ```
/// let m = pendula::Model::load("derivations/double_pendulum.toml".as_ref()).unwrap();
/// let f = pendula::compile::evaluate::first_order(&pendula::derive(&m, "exact", 0).unwrap(), None);
/// // y' = (q', q''): one formula per state component
/// assert_eq!(f.state.len(), 4);
/// assert_eq!(f.exprs.len(), 4);
/// ```
#[derive(Clone, Debug)]
pub struct Formulas {
    /// Time symbol.
    pub time: String,
    /// State symbols: coordinates, then velocities `q_t`.
    pub state: Vec<String>,
    /// Parameter symbols in declared order.
    pub params: Vec<String>,
    /// The formulas.
    pub exprs: Vec<Atom>,
}

/// The first-order system y' = f(τ, y) of a derivation, y = (q, q'):
/// f = (q', q''), with q'' the exact scaled accelerations, or their series
/// Σₖ≤N μ⁻ᵏ aₖ when `truncate = Some(N)`.
pub fn first_order(d: &Derivation, truncate: Option<i64>) -> Formulas {
    let s = &d.scaled;
    let mu = var(&s.large_parameter);
    let mut exprs: Vec<Atom> = s.coordinates.iter().map(|q| var(&velocity(q))).collect();
    for (i, a) in s.accelerations.iter().enumerate() {
        exprs.push(match truncate {
            None => a.clone(),
            Some(n) => d.series.series[i]
                .iter()
                .filter(|(k, _)| *k <= n)
                .fold(Atom::num(0), |acc, (k, c)| {
                    acc + c.clone() * mu.clone().pow(Atom::num(-k))
                }),
        });
    }
    Formulas {
        time: s.time.clone(),
        state: state_names(&s.coordinates),
        params: s.parameters.clone(),
        exprs,
    }
}

use crate::symbolic::names::state_names;

/// The values of `names` from a name → value map, in the order of `names`;
/// the first name without a value is an error.
pub fn values_in_order<S: AsRef<str>>(
    names: &[S],
    values: &HashMap<String, f64>,
) -> Result<Vec<f64>, EvaluateError> {
    names
        .iter()
        .map(|p| {
            values
                .get(p.as_ref())
                .copied()
                .ok_or_else(|| EvaluateError::MissingParameter(p.as_ref().to_string()))
        })
        .collect()
}

/// The Jacobian ∂fᵢ/∂yⱼ of a first-order system, row-major.
pub fn jacobian(f: &Formulas) -> Formulas {
    let exprs = f
        .exprs
        .iter()
        .flat_map(|e| f.state.iter().map(move |y| diff(e, y)))
        .collect();
    Formulas { exprs, ..f.clone() }
}

/// The closed-form series q = Σₖ μ⁻ᵏ qₖ(τ) and q' (no state; the outputs are
/// the coordinates then their derivatives), over the parameters `params`.
pub fn solution(sol: &PeriodicSolution, params: &[String]) -> Formulas {
    let n = sol.coordinates.len();
    let series =
        |d: bool, i: usize| series_atom(&sol.orders[i], &sol.time, &sol.large_parameter, d);
    let exprs = (0..n)
        .map(|i| series(false, i))
        .chain((0..n).map(|i| series(true, i)))
        .collect();
    Formulas {
        time: sol.time.clone(),
        state: vec![],
        params: params.to_vec(),
        exprs,
    }
}

/// Σₖ μ⁻ᵏ qₖ(t) (or its t-derivative) as one atom.
fn series_atom(
    orders: &[crate::solve::fourier::Trig],
    time: &str,
    mu: &str,
    derivative: bool,
) -> Atom {
    let mu = var(mu);
    orders.iter().enumerate().fold(Atom::num(0), |acc, (k, t)| {
        let t = if derivative {
            t.derivative()
        } else {
            t.clone()
        };
        acc + t.to_atom(time) * mu.clone().pow(Atom::num(-(k as i64)))
    })
}

/// The frequency ω = Σₖ μ⁻ᵏ ωₖ (one formula), and the free oscillation's
/// state at the strained time θ (the formulas' time): qᵢ(θ), then
/// dqᵢ/dτ = ω dqᵢ/dθ.
pub fn free_oscillation(
    sol: &crate::solve::lindstedt::FreeOscillation,
    params: &[String],
) -> (Formulas, Formulas) {
    let mu = var(&sol.large_parameter);
    let omega = sol
        .frequency
        .iter()
        .enumerate()
        .fold(Atom::num(0), |acc, (k, w)| {
            acc + w * mu.clone().pow(Atom::num(-(k as i64)))
        });
    let series =
        |d: bool, i: usize| series_atom(&sol.orders[i], &sol.phase, &sol.large_parameter, d);
    let n = sol.coordinates.len();
    let exprs = (0..n)
        .map(|i| series(false, i))
        .chain((0..n).map(|i| &omega * series(true, i)))
        .collect();
    let formulas = |exprs| Formulas {
        time: sol.phase.clone(),
        state: vec![],
        params: params.to_vec(),
        exprs,
    };
    (formulas(vec![omega.clone()]), formulas(exprs))
}

/// An exact rational atom of an `f64` (every finite double is a dyadic rational).
pub fn exact(v: f64) -> Option<Atom> {
    let r = num_rational::BigRational::from_float(v)?;
    Some(crate::symbolic::parse(&format!(
        "({})/({})",
        r.numer(),
        r.denom()
    )))
}

impl Formulas {
    /// Fold parameter values into the formulas (exactly); the parameters left free
    /// keep their order.
    pub fn fix(&self, fixed: &HashMap<String, f64>) -> Result<Formulas, EvaluateError> {
        let mut names: Vec<&String> = fixed.keys().collect();
        names.sort();
        // a divisor that vanishes at these values: an error before substituting
        for (index, e) in self.exprs.iter().enumerate() {
            if let Some(d) = crate::symbolic::zero_divisor_at(e, fixed) {
                let at: Vec<String> = names.iter().map(|k| format!("{k}={}", fixed[*k])).collect();
                return Err(EvaluateError::DivisionByZero {
                    index,
                    at: at.join(", "),
                    divisor: crate::symbolic::Printer::default()
                        .print(&d, crate::symbolic::Style::Plain),
                });
            }
        }
        let mut exprs = self.exprs.clone();
        for n in names {
            if !self.params.contains(n) {
                return Err(EvaluateError::UnknownParameter(
                    n.clone(),
                    self.params.join(", "),
                ));
            }
            let v = exact(fixed[n]).ok_or_else(|| EvaluateError::NotFinite(n.clone()))?;
            exprs = exprs.iter().map(|e| subs(e, n, &v)).collect();
        }
        Ok(Formulas {
            params: self
                .params
                .iter()
                .filter(|p| !fixed.contains_key(*p))
                .cloned()
                .collect(),
            exprs,
            ..self.clone()
        })
    }

    /// The inputs in evaluation order: time, state, parameters.
    pub fn inputs(&self) -> Vec<String> {
        std::iter::once(self.time.clone())
            .chain(self.state.iter().cloned())
            .chain(self.params.iter().cloned())
            .collect()
    }

    /// Every symbol must be an input.
    pub fn check(&self) -> Result<(), EvaluateError> {
        let inputs = self.inputs();
        for (index, e) in self.exprs.iter().enumerate() {
            if let Some(s) = symbols(e).into_iter().find(|s| !inputs.contains(s)) {
                return Err(EvaluateError::UnknownSymbol { index, symbol: s });
            }
        }
        Ok(())
    }
}

enum Engine {
    Interpreted(ExpressionEvaluator<f64>),
    Jit(JITCompiledEvaluator<f64>),
}

/// A compiled vector function `out = f(t, state, params)`; no allocation per call.
///
/// ```
/// use pendula::{Backend, Evaluator, compile::evaluate::first_order};
/// use std::collections::HashMap;
/// let m = pendula::Model::load("derivations/elliptic_pendulum.toml".as_ref()).unwrap();
/// let f = first_order(&pendula::derive(&m, "exact", 0).unwrap(), None);
/// assert_eq!((f.state.clone(), f.params.clone()), (vec!["phi".into(), "phi_t".into()], vec!["Omega".into(), "nu".into(), "mu".into()]));
/// // phi'' = -Omega^2 mu sin(phi/mu) + cos(phi/mu) sin(tau) - nu cos(tau) sin(phi/mu)
/// let rhs = |t: f64, y: [f64; 2], (om, nu, mu): (f64, f64, f64)| {
///     [y[1], -om * om * mu * (y[0] / mu).sin() + (y[0] / mu).cos() * t.sin()
///         - nu * t.cos() * (y[0] / mu).sin()]
/// };
/// let (t, y) = (0.7, [0.3, -0.2]);
/// let want = rhs(t, y, (2.5, 0.8, 5.0));
/// for backend in [Backend::Interpreted, Backend::Jit] {
///     let mut e = Evaluator::new(&f, &HashMap::new(), backend).unwrap();
///     let mut out = [0.0; 2];
///     e.call(t, &y, &[2.5, 0.8, 5.0], &mut out);
///     assert!((out[1] - want[1]).abs() < 1e-13, "{backend:?}");
/// }
/// ```
pub struct Evaluator {
    engine: Engine,
    input: Vec<f64>,
    n_state: usize,
    n_params: usize,
    n_out: usize,
    /// The free parameters, in the order `params` takes them.
    pub params: Vec<String>,
}

impl Evaluator {
    /// Compile formulas with `fixed` parameters folded in.
    pub fn new(
        f: &Formulas,
        fixed: &HashMap<String, f64>,
        backend: Backend,
    ) -> Result<Evaluator, EvaluateError> {
        let f = f.fix(fixed)?;
        f.check()?;
        for (index, e) in f.exprs.iter().enumerate() {
            if let Some(number) = crate::symbolic::non_finite_number(e) {
                let mut at: Vec<String> = fixed.iter().map(|(k, v)| format!("{k}={v}")).collect();
                at.sort();
                return Err(EvaluateError::NotFiniteFormula {
                    index,
                    at: at.join(", "),
                    number,
                });
            }
        }
        let inputs: Vec<Atom> = f.inputs().iter().map(|s| var(s)).collect();
        let views: Vec<_> = f.exprs.iter().map(|e| e.as_view()).collect();
        let ev = Atom::evaluator_multiple(&views, &inputs)
            .build()
            .map_err(|e| EvaluateError::Build(format!("{e:?}")))?
            .map_coeff(&|x| x.re.to_f64());
        let engine = match backend {
            Backend::Interpreted => Engine::Interpreted(ev),
            Backend::Jit => Engine::Jit(
                ev.jit_compile(JITCompilationSettings::default())
                    .map_err(EvaluateError::Build)?,
            ),
        };
        Ok(Evaluator {
            engine,
            input: vec![0.0; inputs.len()],
            n_state: f.state.len(),
            n_params: f.params.len(),
            n_out: f.exprs.len(),
            params: f.params.clone(),
        })
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.n_out
    }

    /// Evaluate: `out[i] = fᵢ(t, state, params)`.
    ///
    /// # Panics
    /// When a slice has the wrong length.
    pub fn call(&mut self, t: f64, state: &[f64], params: &[f64], out: &mut [f64]) {
        assert_eq!(state.len(), self.n_state, "state length");
        assert_eq!(params.len(), self.n_params, "parameter count");
        assert_eq!(out.len(), self.n_out, "output length");
        self.input[0] = t;
        self.input[1..1 + self.n_state].copy_from_slice(state);
        self.input[1 + self.n_state..].copy_from_slice(params);
        match &mut self.engine {
            Engine::Interpreted(e) => e.evaluate(&self.input, out),
            Engine::Jit(e) => e.evaluate(&self.input, out),
        }
    }
}

/// Evaluate formulas by walking their trees (the reference for tests and benches).
pub fn tree_walk(f: &Formulas, t: f64, state: &[f64], params: &[f64]) -> Vec<f64> {
    let mut env: HashMap<String, f64> = HashMap::new();
    env.insert(f.time.clone(), t);
    for (n, v) in f.state.iter().zip(state) {
        env.insert(n.clone(), *v);
    }
    for (n, v) in f.params.iter().zip(params) {
        env.insert(n.clone(), *v);
    }
    f.exprs
        .iter()
        .map(|e| crate::symbolic::eval(e, &env).unwrap_or(f64::NAN))
        .collect()
}
