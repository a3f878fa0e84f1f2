//! pendula
#![allow(missing_docs)]
pub mod analysis;
pub mod cli;
pub mod derive;
pub mod euler_lagrange;
pub mod expansion;
pub mod expr;
pub mod fourier;
pub mod integrate;
pub mod lagrangian;
pub mod model;
pub mod paper;
pub mod perturbation;
pub mod report;
pub mod solution_report;
pub mod symbolic;
pub mod tables;
