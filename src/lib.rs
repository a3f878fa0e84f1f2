//! pendula: Lagrangian mechanics from model files to Euler–Lagrange equations,
//! series in a large parameter, closed-form periodic solutions, fast
//! evaluators, exported code, integration and stability.
//!
//! # The pipeline, stage by stage
//!
//! Each stage is a folder and returns an immutable value the next one takes.
//!
//! 1. [`model`]: a model file (`derivations/*.toml`, format in
//!    `derivations/README.md`) becomes a validated [`Model`]: coordinates
//!    q, parameters, body positions r_b(q, t), gravity, springs, inertia, a
//!    scaling τ = κt, q = c·Q to a nondimensional form with a large
//!    parameter μ, and variants.
//! 2. [`mod@derive`]: T = ½ Σ m_b |ṙ_b|² + ½ Σ J_b θ̇_b², V from the potentials,
//!    L = T − V; the Euler–Lagrange equations d/dt ∂L/∂q̇ − ∂L/∂q = 0 as
//!    M(q, t) q̈ = f(q, q̇, t); the accelerations; the scaled equations and
//!    their series q'' = Σₖ μ⁻ᵏ aₖ(q, q', τ); the quasilinear form
//!    q'' − K q = F(q, q', τ; μ) of the large-parameter method. All exact:
//!    1/6 stays 1/6. The result is a [`Derivation`].
//! 3. [`mod@solve`]: the hierarchy q = Σₖ μ⁻ᵏ qₖ(τ), the unknowns in blocks
//!    ordered by their O(1) dependencies, each order of a block
//!    q''ₖ − K′ qₖ = Fₖ(τ) solved harmonic by harmonic with coefficients that
//!    are exact rational functions of the parameters, every resonant
//!    denominator Dₙ = det(−n²I − K′) named; a block with periodic
//!    coefficients (a Hill operator) as a series in a parameter
//!    ([`SolveOptions`]). The result is a [`PeriodicSolution`].
//!    Beside it, [`linear`]: the equilibria of the exact equations, their
//!    linearization, characteristic polynomial, modes and stability.
//! 4. [`compile`]: formulas as fast evaluators of y' = F(τ, y; p),
//!    y = (q, q'): Symbolica's evaluator and JIT, or the generated modules.
//! 5. [`numeric`]: RK4 and DOP853, sampled trajectories, periodic orbits by
//!    shooting, Floquet multipliers (eigenvalues of the monodromy matrix).
//! 6. [`analysis`]: periodic orbits of any model at parameter values, from
//!    a chosen start, and stability charts over one or two parameters on
//!    every core, without Symbolica in the worker threads.
//! 7. [`report`]: documents of all of it (text, LaTeX, JSON structs) and figures.
//! 8. [`export`]: self-contained Rust modules and LaTeX documents that need
//!    neither pendula nor Symbolica.
//! 9. `paper`: everything specific to the seed paper (audit, Tables 1–5,
//!    figures, `reproduce`; feature `paper`); then `cli`, the command line.
//!
//! Helpers below every stage: [`expr`] (the model-file expression syntax,
//! no Symbolica), [`symbolic`] (glue to Symbolica, canonical printing,
//! [`symbolic::names`]), [`io`] (atomic writes). Above them, [`error`]: one
//! [`Error`] that composes every stage's own error without rewording it.
//!
//! # Example: the simple pendulum
//!
//! ```
//! use pendula::{Model, derive, report};
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/simple_pendulum.toml");
//! let model = Model::load(std::path::Path::new(file)).unwrap();
//! // θ'' = −(g/l) sin θ; scaled by τ = √(g/l) t, θ = q/μ:
//! // q'' = −μ sin(q/μ) = −q + q³/(6μ²) + O(μ⁻⁴), exactly
//! let d = derive(&model, &model.default_variant, 2).unwrap();
//! let doc = report::json(&d);
//! let q = &doc.accelerations[0];
//! assert_eq!(q.exact, "-mu*sin(q/mu)");
//! let series: Vec<(i64, &str)> = q.series.iter().map(|t| (t.order, t.expr.as_str())).collect();
//! assert_eq!(series, [(0, "-q"), (2, "1/6*q^3")]);
//! ```
//!
//! # The API
//!
//! The items re-exported at the crate root are the library's surface; each
//! has an example on its page:
//!
//! | step | items |
//! |---|---|
//! | read a model file | [`Model`], [`ModelError`] |
//! | derive | [`derive()`], [`Derivation`] |
//! | solve in closed form | [`SolveRequest`], [`periodic_solution`] (the command line's policy); [`solve()`], [`solve_with`], [`SolveOptions`], [`PeriodicSolution`] |
//! | free oscillations (Lindstedt–Poincaré) | [`LindstedtRequest`], [`free_oscillation`], [`FreeOscillation`]; [`LindstedtOptions`], [`lindstedt()`] on a derivation |
//! | the slow flow near a resonance, its response | [`slow_flow_near`], [`SlowFlow`]; [`ResponseRequest`], [`response()`], [`Response`] |
//! | evaluate | [`Formulas`], [`Evaluator`], [`Backend`], [`System`], [`PortableModel`] (no Symbolica) |
//! | one periodic orbit and its multipliers | [`StabilityRequest`], [`stability()`], [`PeriodicOrbit`], [`Member`], [`OrbitKind`] |
//! | follow a branch of orbits | [`ContinuationRequest`], [`Family`], [`continuation()`], [`Continuation`] |
//! | a trajectory | [`SimulateRequest`], [`simulate()`], [`Simulation`] |
//! | charts of stability | [`OrbitProblem`], [`ChartRequest`], [`Axis`], [`chart()`] |
//! | export | [`rust_module`], [`latex_document`] |
//! | errors | [`Error`], [`Result`] |
//!
//! The stage modules stay public for what the items above return (and for
//! the tests and benches); the command line (`cli`) and the generated modules
//! (`generated`) are not part of the API. Features: `figures` (plotters),
//! `paper` (the seed paper's module) and `cli` (the binary), all on by
//! default; with `default-features = false` the crate compiles none of clap,
//! indicatif, plotters or image.
//!
//! Symbolica is used under its own licence, which the user holds; exported
//! artefacts (Rust, LaTeX, JSON) do not depend on it.

pub mod analysis;
#[cfg(feature = "cli")]
#[doc(hidden)]
pub mod cli;
pub mod compile;
pub mod derive;
pub mod error;
pub mod export;
pub mod expr;
#[allow(missing_docs)]
#[rustfmt::skip]
#[doc(hidden)]
pub mod generated;
pub mod io;
pub mod linear;
pub mod model;
pub mod numeric;
#[cfg(feature = "paper")]
pub mod paper;
pub mod report;
pub mod solve;
pub mod symbolic;

/// The README's code blocks, run as doctests (its library example).
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub use analysis::continuation::{Continuation, ContinuationRequest, Family, continuation};
pub use analysis::response::{Response, ResponseRequest, response};
pub use analysis::{Axis, ChartRequest, OrbitProblem, chart};
pub use analysis::{Member, OrbitKind, PeriodicOrbit, StabilityRequest, stability};
pub use analysis::{SimulateRequest, Simulation, simulate};
pub use compile::evaluate::{Backend, Evaluator, Formulas};
pub use compile::interpret_only;
pub use compile::portable::PortableModel;
pub use compile::system::System;
pub use derive::{Derivation, derive};
pub use error::{Error, Result};
pub use export::{latex_document, rust_module};
pub use model::{Model, ModelError};
pub use solve::lindstedt::{
    FreeOscillation, LindstedtOptions, LindstedtRequest, free_oscillation, lindstedt,
};
pub use solve::scales::{SlowFlow, slow_flow_near};
pub use solve::{
    PeriodicSolution, SolveOptions, SolveRequest, periodic_solution, solve, solve_with,
};
