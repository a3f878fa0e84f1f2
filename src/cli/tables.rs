//! `pendula tables`: the paper's Tables 1–5 recomputed.

use super::args::TablesFormat;
use super::{bundled_path, emit};
use crate::error::Result;
use crate::paper;
use crate::report::{self};
use std::path::Path;

/// `pendula tables`: Tables 1–5 recomputed.
pub(super) fn tables(
    derivations: Option<&Path>,
    data: Option<&Path>,
    format: TablesFormat,
    out: Option<&Path>,
) -> Result<()> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let data = bundled_path(data, "--data", "data/paper_tables.csv")?;
    let m = super::load_model(&derivations.join(paper::MODEL1_FILE))?;
    let rows = paper::tables::load_paper_rows(&data)?;
    let computed = paper::tables::compute(&m, &rows)?;
    let doc = match format {
        TablesFormat::Csv => paper::tables::csv(&computed),
        TablesFormat::Json => report::json_text(&paper::tables::json(&computed)),
        TablesFormat::Md => paper::tables::markdown(&computed),
    };
    emit(&doc, out)
}
