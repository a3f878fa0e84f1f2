//! The document of `pendula stability`: the periodic orbit's initial state,
//! its Floquet multipliers and the verdict. The struct is the JSON schema.

use crate::derive::Derivation;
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
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// A multiplier equal to 1 by the orbit's symmetry, and how far it is.
#[derive(Clone, Copy, Debug, Serialize, schemars::JsonSchema)]
pub struct Trivial {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// |λ − 1|.
    pub distance: f64,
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
    /// Where the period comes from: `forcing` (the equations'), `given`
    /// (`--period`) or `found` (an unknown of the shooting: an autonomous
    /// orbit).
    pub period_source: String,
    /// The orbit's state at time 0: coordinates, then velocities.
    pub initial_state: Vec<f64>,
    /// Eigenvalues of the monodromy matrix, the trivial ones left out.
    pub multipliers: Vec<Complex>,
    /// The multipliers that equal 1 whatever the orbit (once for an
    /// autonomous orbit, twice for a member of a conservative family; none
    /// for a forced one), with their distance from 1, a measure of the
    /// accuracy; they are left out of the verdict.
    pub trivial_multipliers: Vec<Trivial>,
    /// No multiplier outside the unit circle (tolerance 1e-6), the trivial
    /// ones left out.
    pub stable: bool,
    /// The product of all the multipliers, trivial ones included (the
    /// monodromy's determinant, real).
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
        orbit: &crate::analysis::PeriodicOrbit,
    ) -> Stability {
        let mut parameters: Vec<Value> = params
            .iter()
            .map(|(k, v)| Value {
                name: k.clone(),
                value: *v,
            })
            .collect();
        parameters.sort_by(|a, b| a.name.cmp(&b.name));
        let stable = orbit.stable();
        Stability {
            model: d.model.name.clone(),
            variant: d.variant.clone(),
            parameters,
            period: orbit.period,
            period_source: orbit.source.as_str().to_string(),
            initial_state: orbit.initial.clone(),
            multipliers: orbit
                .multipliers
                .iter()
                .map(|z| Complex { re: z.re, im: z.im })
                .collect(),
            trivial_multipliers: orbit
                .trivial
                .iter()
                .map(|z| Trivial {
                    re: z.re,
                    im: z.im,
                    distance: (z - nalgebra::Complex::new(1.0, 0.0)).norm(),
                })
                .collect(),
            stable,
            determinant: orbit
                .multipliers
                .iter()
                .chain(&orbit.trivial)
                .fold(nalgebra::Complex::new(1.0, 0.0), |a, z| a * z)
                .re,
            liouville: orbit.liouville,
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
        if !self.trivial_multipliers.is_empty() {
            o += &format!("period {:.12} (found)\n", self.period);
        }
        for z in &self.trivial_multipliers {
            o += &format!(
                "trivial multiplier {:+.12} {:+.12}i  |λ − 1| = {:.3e} (not in the verdict)\n",
                z.re, z.im, z.distance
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
