//! pendula
#![allow(missing_docs)]
pub mod cli;
pub mod derive;
pub mod euler_lagrange;
pub mod expansion;
pub mod expr;
pub mod lagrangian;
pub mod model;
pub mod paper;
pub mod report;
pub mod symbolic;
