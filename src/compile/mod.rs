//! Stage 4: formulas → numbers. Common subexpressions (`cse`), evaluators
//! of the first-order system y' = F(t, y; p) and of the solution ([`evaluate`]),
//! the registry of generated modules ([`native`]), the portable form that any
//! model compiles to without Symbolica and any thread runs ([`portable`], on
//! the register machine of `tape`), and the [`system::System`] trait the
//! integrators see.

pub(crate) mod cse;
pub mod evaluate;
pub(crate) mod horner;
pub mod native;
pub mod portable;
pub mod system;
pub(crate) mod tape;
