//! The audit's section on a reading whose hierarchy has no periodic
//! solution: why, and what the hierarchy does with the coordinate rescaled
//! to the size the reading gives it ([`crate::solve::resize`]).

use crate::model::Model;
use crate::solve::{PerturbationError, SolveOptions};

/// The Markdown section on variant `v`, whose hierarchy failed with `e`.
pub fn reading(
    m: &Model,
    v: &str,
    e: &PerturbationError,
    top: i64,
    options: &SolveOptions,
) -> String {
    let description = m
        .variants
        .get(v)
        .map_or(m.description.as_str(), |x| x.description.as_str());
    // the audit of the printed equations, beside this one in `reproduce`'s audit/
    let equations = match super::equations::load_for(m) {
        Ok(refs) if !refs.is_empty() => format!(
            " (its equations against the printed ones: [{0}.md]({0}.md))",
            m.name
        ),
        _ => String::new(),
    };
    let mut o = format!(
        "\n## Variant `{v}`: {description}\n\nThe derivation holds in this reading{equations}; \
         its hierarchy has no periodic solution by this method: {e}.\n"
    );
    if let Some(r) = crate::solve::resize::larger_scaling(m, v, e, top, options) {
        o += &format!("\n{}.\n\nRescaled: {}.\n", r.why, r.outcome);
        if !r.solved {
            o += "\nSo the method gives no periodic solution in this reading, and the printed \
                  solutions are compared with none.\n";
        }
    }
    o
}
