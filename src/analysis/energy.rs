//! The energy of an autonomous model in its scaled variables, the quantity
//! `--energy` picks a member of a conservative family by.
//!
//! h = Σ q̇ᵢ ∂L/∂q̇ᵢ − L of the model's Lagrangian, in the scaled variables
//! (the scaling's change of variables and substitutions), is conserved up to
//! a factor the scaling leaves (m g ℓ for a pendulum); pendula reports
//! E = (h − h(rest)) / (∂²h/∂Q₀'² at rest): zero at rest, and ½ Q₀'² + …
//! for the first coordinate's motion (for the pendulum q'' = −μ sin(q/μ):
//! E = ½ q'² + μ² (1 − cos(q/μ))).

use super::{AnalysisError, EnergyError};
use crate::compile::evaluate::{Backend, Evaluator, Formulas};
use crate::derive::Derivation;
use crate::symbolic::names::velocity;
use crate::symbolic::{diff, subs, symbols, var};
use std::collections::HashMap;
use symbolica::atom::Atom;

/// E and its gradient in the state, compiled at parameter values (one of
/// them, at most, left free).
pub struct Energy {
    evaluator: Evaluator,
    n: usize,
    /// Whether a parameter is left free (E depends on it).
    free: bool,
}

impl Energy {
    /// The energy of `d`'s equations at `params` (Symbolica: once).
    pub fn new(d: &Derivation, params: &HashMap<String, f64>) -> Result<Energy, AnalysisError> {
        Self::with_free(d, params, None)
    }

    /// The energy at `params` with the parameter `free` left free, its
    /// value given at each evaluation ([`Energy::at_with`]); `params` holds
    /// a value of it too, for the checks.
    pub fn with_free(
        d: &Derivation,
        params: &HashMap<String, f64>,
        free: Option<&str>,
    ) -> Result<Energy, AnalysisError> {
        let scaling = |m: String| AnalysisError::from(EnergyError::Scaling(m));
        let l = &d.lagrangian;
        let mut h = -l.lagrangian.clone();
        for q in &l.coordinates {
            let v = velocity(q);
            h += var(&v) * diff(&l.lagrangian, &v);
        }
        let (mut hs, _) = crate::derive::scaling::change_variables(&[h], &l.time, &d.model)
            .map_err(|e| scaling(e.to_string()))?;
        crate::derive::scaling::substitute_parameters(&mut hs, &d.model)
            .map_err(|e| scaling(e.to_string()))?;
        let h = hs.remove(0);
        let s = &d.scaled;
        let state = crate::symbolic::names::state_names(&s.coordinates);
        let at_rest = |a: &Atom| {
            state
                .iter()
                .fold(a.clone(), |acc, y| subs(&acc, y, &Atom::num(0)))
        };
        let first = velocity(&s.coordinates[0]);
        let k = at_rest(&diff(&diff(&h, &first), &first));
        let e = (h.clone() - at_rest(&h)) / k;
        let mut exprs = vec![e.clone()];
        exprs.extend(state.iter().map(|y| diff(&e, y)));
        // what the scaling leaves is a common factor: E does not depend on it
        let mut fixed = params.clone();
        let free_value: Vec<f64> = free
            .filter(|x| symbols(&e).iter().any(|s| s == x))
            .map(|x| {
                fixed.remove(x);
                params.get(x).copied().unwrap_or(1.0)
            })
            .into_iter()
            .collect();
        let left: Vec<String> = symbols(&e)
            .into_iter()
            .filter(|x| !state.contains(x) && !params.contains_key(x) && *x != s.time)
            .collect();
        for x in &left {
            fixed.insert(x.clone(), 1.0);
        }
        let f = Formulas {
            time: s.time.clone(),
            state: state.clone(),
            params: symbols(&e)
                .into_iter()
                .filter(|x| !state.contains(x) && *x != s.time)
                .collect(),
            exprs,
        };
        let mut evaluator =
            Evaluator::new(&f, &fixed, Backend::Interpreted).map_err(EnergyError::from)?;
        if !left.is_empty() {
            let y: Vec<f64> = (0..state.len()).map(|i| 0.3 + 0.1 * i as f64).collect();
            let mut other = fixed.clone();
            for x in &left {
                other.insert(x.clone(), 1.7);
            }
            let mut check =
                Evaluator::new(&f, &other, Backend::Interpreted).map_err(EnergyError::from)?;
            let (mut a, mut b) = (vec![0.0; state.len() + 1], vec![0.0; state.len() + 1]);
            evaluator.call(0.0, &y, &free_value, &mut a);
            check.call(0.0, &y, &free_value, &mut b);
            if (a[0] - b[0]).abs() > 1e-9 * (1.0 + a[0].abs()) {
                return Err(EnergyError::Unscaled {
                    names: left.iter().map(|n| n.to_string()).collect(),
                }
                .into());
            }
        }
        Ok(Energy {
            evaluator,
            n: state.len(),
            free: !free_value.is_empty(),
        })
    }

    /// E(y) and ∂E/∂y.
    ///
    /// # Panics
    /// When a parameter was left free: [`Energy::at_with`].
    pub fn at(&mut self, y: &[f64]) -> (f64, Vec<f64>) {
        assert!(!self.free, "a free parameter: call at_with");
        self.at_with(y, f64::NAN)
    }

    /// E(y) and ∂E/∂y with the free parameter at `value` (ignored where
    /// none was left free, or E does not depend on it).
    pub fn at_with(&mut self, y: &[f64], value: f64) -> (f64, Vec<f64>) {
        let mut out = vec![0.0; self.n + 1];
        let free: &[f64] = if self.free { &[value] } else { &[] };
        self.evaluator.call(0.0, y, free, &mut out);
        (out[0], out[1..].to_vec())
    }
}
