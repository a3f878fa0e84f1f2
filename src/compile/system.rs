//! A first-order system y' = f(t, y) with its Jacobian, at fixed parameter
//! values: the input of the integrators and of the stability analysis.
//!
//! For a bundled model whose generated module is current the functions are
//! the generated Rust ([`Native`]: plain functions, `Send`, usable on any
//! number of threads); otherwise Symbolica's JIT ([`Jit`]: one thread).

use crate::compile::evaluate::{Backend, EvaluateError, Evaluator, first_order, jacobian};
use crate::compile::native::Compiled;
use crate::derive::Derivation;
use std::collections::HashMap;

/// y' = f(t, y) and ∂f/∂y.
///
/// ```
/// use pendula::System;
/// use pendula::numeric::floquet::floquet;
/// // the forced oscillator y'' + 2 y = cos t: its 2 pi-periodic orbit is
/// // y = cos t, and the multipliers exp(+-2 pi i sqrt 2) lie on the unit circle
/// struct Forced;
/// impl System for Forced {
///     fn dim(&self) -> usize { 2 }
///     fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
///         dy[0] = y[1];
///         dy[1] = t.cos() - 2.0 * y[0];
///     }
///     fn jacobian(&mut self, _t: f64, _y: &[f64], jac: &mut [f64]) {
///         jac.copy_from_slice(&[0.0, 1.0, -2.0, 0.0]);
///     }
/// }
/// let o = floquet(&mut Forced, 2.0 * std::f64::consts::PI, &[0.0, 0.0]).unwrap();
/// assert!((o.initial[0] - 1.0).abs() < 1e-9 && o.initial[1].abs() < 1e-9);
/// let phase = 2.0 * std::f64::consts::PI * 2f64.sqrt();
/// for z in &o.multipliers {
///     assert!((z.re - phase.cos()).abs() < 1e-8 && (z.im.abs() - phase.sin().abs()).abs() < 1e-8);
/// }
/// ```
pub trait System {
    /// Dimension of y.
    fn dim(&self) -> usize;
    /// f(t, y).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
    /// ∂fᵢ/∂yⱼ, row-major.
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]);
}

/// A generated module at parameter values.
#[derive(Clone, Debug)]
pub struct Native {
    /// The module.
    pub compiled: &'static Compiled,
    /// Parameter values in the module's order.
    pub params: Vec<f64>,
}

impl System for Native {
    fn dim(&self) -> usize {
        self.compiled.state.len()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.compiled.rhs)(t, y, &self.params, dy)
    }
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) {
        (self.compiled.jacobian)(t, y, &self.params, jac)
    }
}

/// Symbolica JIT evaluators of f and ∂f/∂y, parameters folded in.
pub struct Jit {
    rhs: Evaluator,
    jac: Evaluator,
    n: usize,
}

impl System for Jit {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs.call(t, y, &[], dy)
    }
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) {
        self.jac.call(t, y, &[], jac)
    }
}

/// Plain closures (tests, known systems).
pub struct Closures<F, J> {
    /// The number of state variables (twice the coordinates).
    pub n: usize,
    /// f.
    pub f: F,
    /// ∂f/∂y.
    pub j: J,
}

impl<F, J> System for Closures<F, J>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    J: FnMut(f64, &[f64], &mut [f64]),
{
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) {
        (self.j)(t, y, jac)
    }
}

/// The generated module of a derivation at `params`, when it is current and its
/// right-hand side is the one asked for (`truncate`).
pub fn native(
    d: &Derivation,
    truncate: Option<i64>,
    params: &HashMap<String, f64>,
) -> Option<Result<Native, EvaluateError>> {
    let c = crate::compile::native::find(&d.model, &d.variant)?;
    if c.rhs_order != truncate {
        return None;
    }
    Some(c.param_vector(params).map(|p| Native {
        compiled: c,
        params: p,
    }))
}

/// The system of a derivation at `params`: the generated module when current,
/// else the JIT. `truncate`: the right-hand side's series order (`None`: exact).
pub fn system_for(
    d: &Derivation,
    truncate: Option<i64>,
    params: &HashMap<String, f64>,
) -> Result<Box<dyn System>, EvaluateError> {
    if let Some(n) = native(d, truncate, params) {
        return Ok(Box::new(n?));
    }
    let f = first_order(d, truncate);
    let values = crate::compile::evaluate::values_in_order(&f.params, params)?;
    let fixed: HashMap<String, f64> = f.params.iter().cloned().zip(values).collect();
    Ok(Box::new(Jit {
        n: f.state.len(),
        rhs: Evaluator::new(&f, &fixed, Backend::Jit)?,
        jac: Evaluator::new(&jacobian(&f), &fixed, Backend::Jit)?,
    }))
}
