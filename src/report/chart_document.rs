//! A chart's document written as its cells come, a batch at a time, so that
//! memory stays flat in the number of cells (but for the figure's one value
//! per cell): the JSON or CSV text of each batch, the tally of the cells by
//! class, and the figure of the whole chart at the end.

use super::chart::{CELLS_JSON_END, ChartHeader, cells_json_item, csv_row};
use crate::analysis::{Cell, CellClass, Chart};

/// The format of a chart's document.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DocumentFormat {
    /// JSON: the header, then the cells (schema: schemas/chart.schema.json).
    Json,
    /// CSV: one row per cell.
    Csv,
}

/// A chart's document being written: what has gone into it so far.
pub struct ChartDocument {
    format: DocumentFormat,
    state: usize,
    cells: usize,
    /// Cells per class: stable, unstable, filtered, failed.
    classes: [usize; 4],
    kept: Option<Vec<Cell>>,
}

impl ChartDocument {
    /// A document of `format` for a state of `state` components; `figure`:
    /// keep each cell's class and modulus for [`ChartDocument::chart`].
    pub fn new(format: DocumentFormat, state: usize, figure: bool) -> ChartDocument {
        ChartDocument {
            format,
            state,
            cells: 0,
            classes: [0; 4],
            kept: figure.then(Vec::new),
        }
    }

    /// The text of `cells`, which follow those pushed before.
    pub fn push(&mut self, cells: &[Cell]) -> String {
        let mut text = String::new();
        for c in cells {
            text += &match self.format {
                DocumentFormat::Json => cells_json_item(c, self.cells == 0),
                DocumentFormat::Csv => csv_row(c, self.state),
            };
            self.cells += 1;
            self.classes[match c.class {
                CellClass::Stable => 0,
                CellClass::Unstable => 1,
                CellClass::Filtered => 2,
                CellClass::Failed => 3,
            }] += 1;
            if let Some(kept) = &mut self.kept {
                kept.push(Cell {
                    state: Vec::new(),
                    start: String::new(),
                    ..c.clone()
                });
            }
        }
        text
    }

    /// The text that closes the document.
    pub fn end(&self) -> &'static str {
        match self.format {
            DocumentFormat::Json => CELLS_JSON_END,
            DocumentFormat::Csv => "",
        }
    }

    /// How many cells were pushed, and how many of them have an orbit.
    pub fn counts(&self) -> (usize, usize) {
        (self.cells, self.cells - self.classes[3])
    }

    /// `N cells: a stable, b unstable, (c left out by a filter, )d with no
    /// orbit found`.
    pub fn summary(&self) -> String {
        let [stable, unstable, filtered, failed] = self.classes;
        let filtered = match filtered {
            0 => String::new(),
            n => format!(", {n} left out by a filter"),
        };
        format!(
            "{} cells: {stable} stable, {unstable} unstable{filtered}, {failed} with no orbit found",
            self.cells
        )
    }

    /// The chart of the cells kept (with `figure` only), on `header`'s grid.
    pub fn chart(self, header: &ChartHeader) -> Option<Chart> {
        Some(Chart {
            x: header.grid.x.clone(),
            y: header.grid.y.clone(),
            cells: self.kept?,
        })
    }
}

/// The figure of a chart as SVG text and PNG bytes: over two parameters the
/// largest modulus per cell with the zeros of the series' resonant
/// denominators drawn on it, over one the modulus against the parameter
/// with those zeros marked; cells a filter left out apart.
#[cfg(feature = "figures")]
pub fn chart_figure(
    header: &ChartHeader,
    chart: &Chart,
) -> Result<(String, Vec<u8>), crate::report::figures::FigureError> {
    use crate::report::chart::{figure, filtered_means, resonance_zeros};
    let title = format!(
        "{}, variant {}: largest Floquet modulus of the periodic orbit",
        header.model, header.variant
    );
    let zeros = resonance_zeros(header);
    let label = |d: &str| format!("resonance of the series: {d} = 0");
    let left_out = filtered_means(&header.filters);
    if chart.y.is_some() {
        let mut f = figure(chart, title);
        f.curves = zeros.into_iter().map(|(d, p)| (label(&d), p)).collect();
        f.filtered_means = left_out;
        return crate::report::figures::render(&f);
    }
    let filtered = |c: &&Cell| c.class == CellClass::Filtered;
    crate::report::figures::render(&crate::report::figures::SweepFigure {
        title,
        axis: chart.x.name.clone(),
        points: chart
            .cells
            .iter()
            .filter(|c| !filtered(c))
            .map(|c| (c.x, c.max_modulus))
            .collect(),
        filtered: (
            chart
                .cells
                .iter()
                .filter(filtered)
                .filter_map(|c| c.max_modulus.map(|m| (c.x, m)))
                .collect(),
            left_out,
        ),
        marks: zeros
            .into_iter()
            .flat_map(|(d, p)| p.into_iter().map(move |(x, _)| (x, label(&d))))
            .collect(),
    })
}
