//! The registry of the bundled models as generated Rust (`src/generated/`,
//! written by `pendula generate`): plain functions without Symbolica,
//! callable from any number of threads, found by model, variant and the hash
//! of the model file they were generated from (a stale module is never used).

use crate::model::Model;

pub use crate::generated::{Compiled, StateFn, TimeFn};

/// The generated module of a model's variant, if one exists and was generated
/// from the model file as it is now.
pub fn find(model: &Model, variant: &str) -> Option<&'static Compiled> {
    find_by(&model.name, variant, source_hash(&model.source))
}

/// The generated module of a model's variant generated from the model file
/// whose [`source_hash`] is `hash`, if this binary holds one.
pub fn find_by(model: &str, variant: &str, hash: u64) -> Option<&'static Compiled> {
    crate::generated::ALL
        .iter()
        .find(|c| c.model == model && c.variant == variant && c.source_hash == hash)
}

impl Compiled {
    /// Parameter values in this module's order, from a name → value map.
    pub fn param_vector(
        &self,
        values: &std::collections::HashMap<String, f64>,
    ) -> Result<Vec<f64>, crate::compile::evaluate::EvaluateError> {
        crate::compile::evaluate::values_in_order(self.params, values)
    }
}

pub use crate::model::source_hash;
