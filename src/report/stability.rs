//! The document of `pendula stability`: the periodic orbit's initial state,
//! its Floquet multipliers and the verdict. The struct is the JSON schema.

use crate::derive::Derivation;
use crate::numeric::floquet::FloquetOrbit;
use serde::Serialize;
use std::collections::HashMap;

/// A parameter and its value.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Value {
    /// Parameter name.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// A complex number.
#[derive(Clone, Copy, Debug, Serialize, schemars::JsonSchema)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The stability document (JSON: these fields, in this order).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Stability {
    /// Model name.
    pub model: String,
    /// The variant's name.
    pub variant: String,
    /// Parameter values, sorted by name.
    pub parameters: Vec<Value>,
    /// Period of the orbit in the scaled time.
    pub period: f64,
    /// The orbit's state at time 0: coordinates, then velocities.
    pub initial_state: Vec<f64>,
    /// Eigenvalues of the monodromy matrix.
    pub multipliers: Vec<Complex>,
    /// No multiplier outside the unit circle (tolerance 1e-6).
    pub stable: bool,
    /// The product of the multipliers (the monodromy's determinant, real).
    pub determinant: f64,
    /// Liouville's exp(∫₀ᵀ tr ∂f/∂y dτ) along the orbit: equals `determinant`.
    pub liouville: f64,
    #[serde(skip)]
    state: Vec<String>,
    #[serde(skip)]
    at: String,
}

impl Stability {
    /// The document of an orbit found at `params` (`at`: the values as given).
    pub fn new(
        d: &Derivation,
        params: &HashMap<String, f64>,
        at: &str,
        period: f64,
        orbit: &FloquetOrbit,
        liouville: f64,
    ) -> Stability {
        let mut parameters: Vec<Value> = params
            .iter()
            .map(|(k, v)| Value {
                name: k.clone(),
                value: *v,
            })
            .collect();
        parameters.sort_by(|a, b| a.name.cmp(&b.name));
        Stability {
            model: d.model.name.clone(),
            variant: d.variant.clone(),
            parameters,
            period,
            initial_state: orbit.initial.clone(),
            multipliers: orbit
                .multipliers
                .iter()
                .map(|z| Complex { re: z.re, im: z.im })
                .collect(),
            stable: orbit.stable(1e-6),
            determinant: orbit
                .multipliers
                .iter()
                .fold(nalgebra::Complex::new(1.0, 0.0), |a, z| a * z)
                .re,
            liouville,
            state: crate::symbolic::names::state_names(&d.scaled.coordinates),
            at: at.to_string(),
        }
    }

    /// Plain text: the initial state, one line per multiplier, the verdict.
    pub fn text(&self) -> String {
        let mut o = format!(
            "# {} — variant {}: periodic orbit at {}\n\n",
            self.model, self.variant, self.at
        );
        o += &format!(
            "initial state ({}): {:?}\n",
            self.state.join(", "),
            self.initial_state
        );
        for z in &self.multipliers {
            o += &format!(
                "multiplier {:+.12} {:+.12}i  |λ| = {:.12}\n",
                z.re,
                z.im,
                z.re.hypot(z.im)
            );
        }
        o += &format!(
            "product of the multipliers {:.12}, Liouville's exp(∫₀ᵀ tr ∂f/∂y) {:.12}\n",
            self.determinant, self.liouville
        );
        o += &format!(
            "verdict: {}\n",
            if self.stable {
                "stable (no multiplier outside the unit circle)"
            } else {
                "unstable"
            }
        );
        o
    }
}
