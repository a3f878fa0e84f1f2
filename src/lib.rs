//! pendula: Lagrangian mechanics from model files to Euler–Lagrange equations,
//! series in a large parameter, closed-form periodic solutions, fast
//! evaluators, code export, integration and stability.
//!
//! Modules in pipeline order: [`model`] (files) → [`lagrangian`] →
//! [`euler_lagrange`] → [`expansion`] (scaling, series in 1/μ) → [`mod@derive`]
//! (all of it) → [`perturbation`] (the hierarchy) → [`codegen`], [`evaluate`],
//! [`export`], [`native`], [`system`] (numbers and code) → [`integrate`],
//! [`analysis`] (orbits, Floquet) → [`tables`], [`study`], [`figures`] →
//! [`reproduce`]; documents in [`report`], [`solution_report`]; the command
//! line in [`cli`].
#![allow(missing_docs)]
pub mod analysis;
pub mod check;
pub mod cli;
pub mod codegen;
pub mod derive;
pub mod dual;
pub mod euler_lagrange;
pub mod evaluate;
pub mod expansion;
pub mod export;
pub mod expr;
pub mod figures;
pub mod fourier;
#[allow(missing_docs)]
#[rustfmt::skip]
pub mod generated;
pub mod integrate;
pub mod lagrangian;
pub mod model;
pub mod native;
pub mod paper;
pub mod perturbation;
pub mod report;
pub mod reproduce;
pub mod session;
pub mod solution_report;
pub mod study;
pub mod symbolic;
pub mod system;
pub mod tables;
