//! `pendula export` and `pendula generate`: a model as a self-contained
//! Rust module or LaTeX document; the bundled models' generated modules.

use super::args::{ExportTarget, RhsKind};
use super::{bundled_path, check_order, emit, variant_of};
use crate::derive::derive;
use crate::error::Result;
use std::path::Path;

/// `pendula export`: the Rust module or the LaTeX document of a model.
pub(super) fn export(
    model: &Path,
    variant: Option<&str>,
    order: i64,
    rhs: RhsKind,
    to: ExportTarget,
    out: Option<&Path>,
) -> Result<()> {
    check_order(order)?;
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order)?;
    let sol = crate::solve::solve(&d.series, &d.quasilinear);
    let sol = sol.as_ref();
    let doc = match to {
        ExportTarget::Rust => {
            let truncate = match rhs {
                RhsKind::Exact => d.rhs_truncation(),
                RhsKind::Series => Some(d.series_order()),
            };
            crate::export::rust_module(&d, truncate, sol)?
        }
        ExportTarget::Latex => crate::export::latex_document(&d, sol),
    };
    emit(&doc, out)
}

/// `pendula generate`: rewrite the generated modules of the bundled models.
pub(super) fn generate(derivations: Option<&Path>, out: Option<&Path>) -> Result<()> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let out = match out {
        Some(o) => o.to_path_buf(),
        None => bundled_path(None, "--out", "src/generated")?,
    };
    for (name, text) in crate::export::bundled(&derivations)? {
        crate::io::write_atomic(&out.join(&name), &text)?;
        eprintln!("pendula: wrote {}", out.join(&name).display());
    }
    Ok(())
}
