//! Stage 4: formulas → numbers. Common subexpressions (`cse`), evaluators
//! of the first-order system y' = F(t, y; p) and of the solution ([`evaluate`]),
//! the registry of generated modules ([`native`]), the portable form that any
//! model compiles to without Symbolica and any thread runs ([`portable`]:
//! tapes, straight-line programs run as machine code compiled by Cranelift
//! or, where the host has no back end, by a register machine), and the
//! [`system::System`] trait the integrators see.

pub(crate) mod assembly;
pub(crate) mod cse;
pub mod evaluate;
pub(crate) mod horner;
pub mod native;
pub mod portable;
pub mod system;
pub(crate) mod tape;

static INTERPRETED_ONLY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Compile no machine code from now on in this process: every tape runs on
/// the interpreter (the command line sets it from `PENDULA_INTERPRET`; the
/// library reads no environment). For comparing the two routes.
pub fn interpret_only(on: bool) {
    INTERPRETED_ONLY.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Whether [`interpret_only`] is set.
pub(crate) fn interpreted_only() -> bool {
    INTERPRETED_ONLY.load(std::sync::atomic::Ordering::Relaxed)
}
