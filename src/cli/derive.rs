//! `pendula derive` and `pendula check`: the equations of a model, their
//! series, and the checks of the model file against them.

use super::values::DEFAULT_ORDER;
use super::{check_order, emit, option_error, variant_of};
use crate::derive::derive;
use crate::error::{Error, Result};
use crate::paper;
use crate::report::{self, Format};
use std::path::Path;

/// `pendula check`: the `[[checks]]` bound to the variant and the
/// Euler–Lagrange equations against exact derivatives, a verdict per check on
/// the document; a failed check is an error (after the document is printed).
pub(super) fn check(model: &Path, variant: Option<&str>, out: Option<&Path>) -> Result<()> {
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = crate::derive::derive_unchecked(&m, &variant, 0)?;
    let textbook = crate::derive::check::textbook(&d.model, &d.accelerations);
    let el = crate::derive::check::euler_lagrange(&d.model, &d.equations);
    let doc = report::check::text(&m, &variant, &textbook, &el);
    if let Some((k, o)) = textbook.iter().enumerate().find(|(_, o)| !o.passed) {
        print!("{doc}");
        return Err(crate::derive::check_error(&d.model, k, o).into());
    }
    if let Some(o) = el.iter().find(|o| !o.passed) {
        print!("{doc}");
        return Err(Error::Check {
            context: format!("{}: {}", model.display(), o.what),
            derived: o.derived,
            expected: o.expected,
            point: o.point.clone(),
        });
    }
    emit(&doc, out)
}

/// `pendula derive`: one variant's document, or (`--compare-paper`) the audit
/// of every variant against the printed equations.
pub(super) fn derive_command(
    model: &Path,
    variant: Option<&str>,
    order: Option<i64>,
    format: Format,
    compare_paper: bool,
    out: Option<&Path>,
) -> Result<()> {
    let m = super::load_model(model)?;
    let order = match (order, m.scaling.physical) {
        (Some(_), true) => {
            return Err(option_error(
                "--order",
                format!(
                    "{} has no [scaling]: a series in 1/mu needs a large parameter (without --order, derive gives the exact equations in the physical variables)",
                    model.display()
                ),
            ));
        }
        (None, true) => 0,
        (o, false) => o.unwrap_or(DEFAULT_ORDER),
    };
    check_order(order)?;
    let variant = variant_of(&m, variant)?;
    let doc = if compare_paper {
        let refs = paper::equations::load_for(&m)?;
        if refs.is_empty() {
            return Err(option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed equation of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            ));
        }
        let top = order.max(paper::equations::required_order(&refs));
        let all = crate::derive::derive_all(&m, top)?;
        let cmp = paper::equations::compare_all(&refs, &all)?;
        match format {
            Format::Json => report::json_text(&paper::equations::json(&cmp)),
            _ => paper::equations::text(&cmp),
        }
    } else {
        let d = derive(&m, &variant, order)?;
        if let Some(note) = &d.series.note {
            eprintln!("pendula: note: {}: {note}", model.display());
        }
        report::render(&d, format)
    };
    emit(&doc, out)
}
