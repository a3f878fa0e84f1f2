//! Where a chart's cells go as they are computed: its document streamed to
//! `--out` through an atomic file (or gathered for standard output), the
//! figure's values kept when `--plot` asks for one. Memory stays flat in the
//! number of cells, but for the figure's one value per cell.

use super::args::{ChartFormat, ChartOutput};
use super::option_error;
use crate::analysis::{Axis, Cell, CellClass, Chart};
use crate::error::{Error, Result};
use crate::io::AtomicFile;
use crate::report::chart::{CELLS_JSON_END, ChartHeader, cells_json_item, csv_row};

enum Doc {
    File(AtomicFile),
    Memory(String),
}

/// An open chart document (a whole chart, or a shard's part).
pub(super) struct Sink {
    doc: Doc,
    format: ChartFormat,
    state: usize,
    cells: usize,
    live: usize,
    /// Cells per class: stable, unstable, filtered, failed.
    classes: [usize; 4],
    plot: Option<Vec<Cell>>,
}

impl Sink {
    /// Open the document: `json_open` is its JSON text up to the cells
    /// ([`crate::report::chart::cells_json_open`]), `csv_head` its CSV header.
    pub fn open(
        json_open: String,
        csv_head: String,
        state: usize,
        o: &ChartOutput,
    ) -> Result<Sink> {
        let head = match o.format {
            ChartFormat::Json => json_open,
            ChartFormat::Csv => csv_head,
        };
        let doc = match &o.out {
            Some(path) => {
                let mut f = AtomicFile::create(path)?;
                f.write(head.as_bytes())?;
                Doc::File(f)
            }
            None => Doc::Memory(head),
        };
        Ok(Sink {
            doc,
            format: o.format,
            state,
            cells: 0,
            live: 0,
            classes: [0; 4],
            plot: o.plot.as_ref().map(|_| Vec::new()),
        })
    }

    /// Append cells, in the document's order.
    pub fn push(&mut self, cells: &[Cell]) -> Result<()> {
        let mut text = String::new();
        for c in cells {
            text += &match self.format {
                ChartFormat::Json => cells_json_item(c, self.cells == 0),
                ChartFormat::Csv => csv_row(c, self.state),
            };
            self.cells += 1;
            self.live += usize::from(c.class != CellClass::Failed);
            self.classes[match c.class {
                CellClass::Stable => 0,
                CellClass::Unstable => 1,
                CellClass::Filtered => 2,
                CellClass::Failed => 3,
            }] += 1;
            if let Some(p) = &mut self.plot {
                p.push(Cell {
                    state: Vec::new(),
                    start: String::new(),
                    ..c.clone()
                });
            }
        }
        match &mut self.doc {
            Doc::File(f) => f.write(text.as_bytes())?,
            Doc::Memory(s) => *s += &text,
        }
        Ok(())
    }

    /// Close the document and draw the figure; `file` names the input in
    /// the error when every cell failed (`check_failed`: a whole chart, not
    /// a part), which writes nothing.
    pub fn finish(
        self,
        header: &ChartHeader,
        o: &ChartOutput,
        check_failed: Option<&str>,
    ) -> Result<()> {
        if let Some(file) = check_failed
            && self.live == 0
        {
            return Err(Error::Analysis {
                file: file.to_string(),
                source: crate::analysis::AnalysisError::AllFailed { cells: self.cells },
            });
        }
        let end = match self.format {
            ChartFormat::Json => CELLS_JSON_END,
            ChartFormat::Csv => "",
        };
        if let (Some(cells), Some(path)) = (self.plot, &o.plot) {
            let chart = Chart {
                x: header.grid.x.clone(),
                y: header.grid.y.clone(),
                cells,
            };
            draw(header, &chart, path)?;
        }
        let [stable, unstable, filtered, failed] = self.classes;
        let filtered = match filtered {
            0 => String::new(),
            n => format!(", {n} left out by a filter"),
        };
        eprintln!(
            "pendula: {} cells: {stable} stable, {unstable} unstable{filtered}, {failed} with no orbit found",
            self.cells
        );
        if let Some(plot) = &o.plot {
            eprintln!("pendula: drew {}", plot.display());
        }
        match self.doc {
            Doc::File(mut f) => {
                f.write(end.as_bytes())?;
                f.commit()?;
                if let Some(out) = &o.out {
                    eprintln!("pendula: wrote {}", out.display());
                }
                Ok(())
            }
            Doc::Memory(s) => {
                print!("{s}{end}");
                Ok(())
            }
        }
    }
}

/// The chart's figure, SVG or PNG by the file's extension.
fn draw(header: &ChartHeader, chart: &Chart, plot: &std::path::Path) -> Result<()> {
    let title = format!(
        "{}, variant {}: largest Floquet modulus of the periodic orbit",
        header.model, header.variant
    );
    let zeros = crate::report::chart::resonance_zeros(header);
    let label = |d: &str| format!("resonance of the series: {d} = 0");
    let left_out = crate::report::chart::filtered_means(&header.filters);
    let (svg, png) = match &chart.y {
        Some(_) => {
            let mut f = crate::report::chart::figure(chart, title);
            f.curves = zeros.into_iter().map(|(d, p)| (label(&d), p)).collect();
            f.filtered_means = left_out;
            crate::report::figures::render(&f)
        }
        None => {
            let filtered =
                |c: &&crate::analysis::Cell| c.class == crate::analysis::CellClass::Filtered;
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
    }
    .map_err(|e| option_error("--plot", e.to_string()))?;
    match plot.extension().and_then(|e| e.to_str()) {
        Some("svg") => Ok(crate::io::write_atomic(plot, &svg)?),
        Some("png") => Ok(crate::io::write_atomic_bytes(plot, &png)?),
        _ => Err(option_error(
            "--plot",
            format!("{}: give a .png or .svg file", plot.display()),
        )),
    }
}

/// Rows computed and written a batch at a time (about 8192 cells each, so
/// every core has work and memory stays flat).
pub(super) fn stream_rows(
    problem: &crate::analysis::OrbitProblem,
    req: &crate::analysis::ChartRequest,
    rows: &[usize],
    sink: &mut Sink,
) -> Result<()> {
    let per_batch = (8192 / req.x.n).max(1);
    let pool = crate::analysis::chart::pool(req);
    for batch in rows.chunks(per_batch) {
        sink.push(&crate::analysis::chart::chart_rows_in(
            &pool, problem, req, batch,
        ))?;
    }
    Ok(())
}

/// The axes of a header, for the CSV's header line.
pub(super) fn axes(header: &ChartHeader) -> (&Axis, Option<&Axis>) {
    (&header.grid.x, header.grid.y.as_ref())
}
