//! Lindstedt–Poincaré: the free oscillations of an autonomous model in closed form.
//!
//! With the strained time θ = ωτ, ω = Σₖ μ⁻ᵏ ωₖ, and qᵢ = Σₖ μ⁻ᵏ qᵢₖ(θ), the
//! quasilinear equations q'' = K q + C q' + Σₘ μ⁻ᵐ Fₘ(q, q') read
//!
//! ω² ∂²_θ q = K q + C ω ∂_θ q + Σₘ μ⁻ᵐ Fₘ(q, ω ∂_θ q).
//!
//! The oscillating coordinate p has the O(1) equation p'' = −ω₀² p, so
//! p₀ = A cos θ; every other coordinate is 0 at O(1). At order k
//!
//! ω₀² (pₖ'' + pₖ) = rₖ(θ) + 2 ω₀ ωₖ A cos θ,
//!
//! whose secular terms must vanish: the cos θ of rₖ gives ωₖ; its sin θ
//! vanishes identically for a reversible model (every term even in the
//! velocities). With odd velocity terms the first sin θ condition that does
//! not vanish, Sₘ(A) = 0, is the limit cycle's amplitude, and the cos θ part
//! aⱼ of pⱼ (its first-harmonic amplitude correction) is fixed by the sin θ
//! condition of order j + m. The other coordinates are slaved: at each order
//! ω₀² x'' − ω₀ C x' − K x = rₖ, harmonic by harmonic, with their resonant denominators.
//!
//! ```
//! use pendula::{Model, derive};
//! use pendula::solve::lindstedt::{Amplitude, LindstedtOptions, lindstedt};
//! let m = Model::load("derivations/simple_pendulum.toml".as_ref()).unwrap();
//! let d = derive(&m, "exact", 2).unwrap();
//! let options = LindstedtOptions::new("q", "A", Amplitude::FirstHarmonic);
//! let sol = lindstedt(&d.series, &d.quasilinear, &options).unwrap();
//! // the pendulum's frequency falls with the amplitude: w = 1 - A^2/(16 mu^2)
//! assert_eq!(sol.frequency[2], pendula::symbolic::parse("-1/16*A^2"));
//! ```

mod request;
mod slaved;
mod strain;

pub use request::{LindstedtError, LindstedtRequest, free_oscillation};
pub use strain::lindstedt;
pub(crate) use strain::linear_root;

use super::fourier::{Trig, eval_harmonics};
use super::{Note, PerturbationError, Resonance};
use crate::derive::expansion::SeriesSystem;
use std::collections::HashMap;
use symbolica::atom::Atom;

/// Which amplitude A is: the coefficients beyond the first depend on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amplitude {
    /// A is the first harmonic of q: q = A cos θ + (no cos θ at orders ≥ 1).
    FirstHarmonic,
    /// A is the turning point: q(0) = A, q'(0) = 0.
    Initial,
}

impl Amplitude {
    /// `first_harmonic` or `initial` (the JSON and the option's spelling).
    pub fn name(self) -> &'static str {
        match self {
            Amplitude::FirstHarmonic => "first_harmonic",
            Amplitude::Initial => "initial",
        }
    }

    /// What A is, in words, for coordinate `q`.
    pub fn describe(self, q: &str, a: &str, phase: &str) -> String {
        match self {
            Amplitude::FirstHarmonic => format!(
                "{a} is the amplitude of the first harmonic of {q}: {q} = {a}*cos({phase}) + (no cos({phase}) at orders >= 1)"
            ),
            Amplitude::Initial => format!(
                "{a} is the turning point: {q}({phase} = 0) = {a}, {q}' = 0 there (the orders >= 1 vanish at {phase} = 0)"
            ),
        }
    }
}

/// What to solve: the free oscillation of `coordinate` with amplitude symbol `amplitude`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LindstedtOptions {
    /// The oscillating coordinate (scaled).
    pub coordinate: String,
    /// The name of the amplitude A (not a name of the model).
    pub amplitude: String,
    /// Which amplitude A is.
    pub convention: Amplitude,
}

impl LindstedtOptions {
    /// The options for coordinate `q`, amplitude `a`, convention `c`.
    pub fn new(q: &str, a: &str, c: Amplitude) -> LindstedtOptions {
        LindstedtOptions {
            coordinate: q.into(),
            amplitude: a.into(),
            convention: c,
        }
    }
}

/// A limit cycle: the amplitude fixed by a solvability condition.
#[derive(Clone, Debug)]
pub struct LimitCycle {
    /// Sₘ(A), the sin θ coefficient at order m, whose root is A₀.
    pub condition: Atom,
    /// The order m of the condition.
    pub order: i64,
    /// The first-harmonic amplitude Σₖ μ⁻ᵏ Aₖ, A₀ the root, through `known` orders.
    pub amplitude: Vec<Atom>,
}

/// The free oscillation qᵢ = Σₖ μ⁻ᵏ qᵢₖ(θ), θ = ωτ, ω = Σₖ μ⁻ᵏ ωₖ.
#[derive(Clone, Debug)]
pub struct FreeOscillation {
    /// τ.
    pub time: String,
    /// θ, the strained time (a name the model does not use).
    pub phase: String,
    /// μ.
    pub large_parameter: String,
    /// Scaled coordinates.
    pub coordinates: Vec<String>,
    /// Scaled parameters (μ among them), then A when it is free.
    pub parameters: Vec<String>,
    /// Index of the oscillating coordinate.
    pub oscillator: usize,
    /// The amplitude's name.
    pub amplitude: String,
    /// Which amplitude it is.
    pub convention: Amplitude,
    /// Highest order.
    pub order: i64,
    /// ωₖ, k = 0..=order.
    pub frequency: Vec<Atom>,
    /// `orders[i][k]` = qᵢₖ(θ).
    pub orders: Vec<Vec<Trig>>,
    /// The limit cycle's amplitude, when a solvability condition fixes it.
    pub limit_cycle: Option<LimitCycle>,
    /// The resonant denominators of the slaved coordinates.
    pub resonances: Vec<Resonance>,
    /// What the reader must know.
    pub notes: Vec<Note>,
}

impl FreeOscillation {
    /// The solution through `order` only (≤ self.order).
    pub fn truncated(&self, order: i64) -> FreeOscillation {
        let keep = (order + 1).max(0) as usize;
        let mut s = self.clone();
        s.order = order.min(self.order);
        s.frequency.truncate(keep);
        for o in s.orders.iter_mut() {
            o.truncate(keep);
        }
        if let Some(c) = s.limit_cycle.as_mut() {
            c.amplitude.truncate(keep);
        }
        s.resonances.retain(|r| r.order <= order);
        s.notes.retain(|n| n.order <= order);
        s
    }

    /// ω = Σₖ μ⁻ᵏ ωₖ at parameter values (A among them when it is free).
    pub fn frequency_at(&self, params: &HashMap<String, f64>) -> Result<f64, PerturbationError> {
        let mu = self.mu(params)?;
        self.frequency
            .iter()
            .enumerate()
            .try_fold(0.0, |acc, (k, w)| {
                Ok(acc + crate::symbolic::eval(w, params)? * mu.powi(-(k as i32)))
            })
    }

    /// (q(θ), dq/dτ) of the series at the strained time θ: coordinates, then
    /// their τ-derivatives (dq/dτ = ω dq/dθ).
    pub fn state_at(
        &self,
        phase: f64,
        params: &HashMap<String, f64>,
    ) -> Result<Vec<f64>, PerturbationError> {
        let n = self.coordinates.len();
        let mu = self.mu(params)?;
        let omega = self.frequency_at(params)?;
        let mut y = vec![0.0; 2 * n];
        for i in 0..n {
            for (k, t) in self.orders[i].iter().enumerate() {
                let v = eval_harmonics(&t.numeric(params)?, phase);
                y[i] += v[0] * mu.powi(-(k as i32));
                y[n + i] += omega * v[1] * mu.powi(-(k as i32));
            }
        }
        Ok(y)
    }

    /// Parameter values checked against the slaved coordinates' resonances.
    pub fn check_parameters(
        &self,
        params: &HashMap<String, f64>,
    ) -> Result<Vec<String>, PerturbationError> {
        super::check_resonances(
            &self.resonances,
            &self.parameters,
            &self.large_parameter,
            params,
        )
    }

    fn mu(&self, params: &HashMap<String, f64>) -> Result<f64, PerturbationError> {
        params
            .get(&self.large_parameter)
            .copied()
            .ok_or_else(|| PerturbationError::MissingParameter(self.large_parameter.clone()))
    }

    /// The residual of the strained equations, order by order:
    /// [μ⁻ᵏ] (ω² ∂²_θ qᵢ − Σₘ μ⁻ᵐ aᵢₘ(q, ω ∂_θ q)) for k ≤ N, from the series
    /// coefficients aᵢₘ directly (not from the split the solver uses); it
    /// vanishes identically for a correct solution.
    pub fn residual(&self, series: &SeriesSystem) -> Result<Vec<Vec<Trig>>, PerturbationError> {
        super::strained_residual(
            &self.orders,
            &self.frequency,
            &self.coordinates,
            &self.time,
            series,
            self.order,
        )
    }
}
