//! The document of `pendula check`: one verdict per check.

use crate::derive::check::Outcome;
use crate::model::Model;

/// A line per check (`ok` or `FAILED`, with the worst point) and a verdict.
pub fn text(m: &Model, variant: &str, textbook: &[Outcome], el: &[Outcome]) -> String {
    let mut doc = format!("# {} — variant {variant}: checks\n\n", m.name);
    if textbook.is_empty() {
        doc += if m.checks.is_empty() {
            "no [[checks]] in the model file\n"
        } else {
            "the model's [[checks]] bind the base variant, and this variant declares none\n"
        };
    }
    for o in textbook.iter().chain(el) {
        doc += &format!(
            "{}: {} (worst: derived {:e}, expected {:e} at {})\n",
            o.what,
            if o.passed { "ok" } else { "FAILED" },
            o.derived,
            o.expected,
            o.point
        );
    }
    let total = textbook.len() + el.len();
    let failed = textbook.iter().chain(el).filter(|o| !o.passed).count();
    doc += &format!(
        "verdict: {}\n",
        if failed == 0 {
            format!("all {total} checks pass")
        } else {
            format!("{failed} of {total} checks fail")
        }
    );
    doc
}
