//! Stage 4: formulas → numbers. Common subexpressions ([`cse`]), evaluators
//! of the first-order system y' = F(t, y; p) and of the solution ([`evaluate`]),
//! the registry of generated modules ([`native`]) and the [`system::System`]
//! trait the integrators see.

pub mod cse;
pub mod evaluate;
pub mod native;
pub mod system;
