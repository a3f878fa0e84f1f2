//! Where a chart's cells go as they are computed: the document
//! ([`crate::report::chart_document`]) streamed to `--out` through an atomic
//! file (or gathered for standard output), the figure drawn at the end.

use super::args::{ChartFormat, ChartOutput};
use super::option_error;
use crate::analysis::{Axis, Cell};
use crate::error::{Error, Result};
use crate::io::AtomicFile;
use crate::report::chart::ChartHeader;
use crate::report::chart_document::{ChartDocument, DocumentFormat};

enum Doc {
    File(AtomicFile),
    Memory(String),
}

/// An open chart document (a whole chart, or a shard's part).
pub(super) struct Sink {
    doc: Doc,
    document: ChartDocument,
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
        let (head, format) = match o.format {
            ChartFormat::Json => (json_open, DocumentFormat::Json),
            ChartFormat::Csv => (csv_head, DocumentFormat::Csv),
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
            document: ChartDocument::new(format, state, o.plot.is_some()),
        })
    }

    /// Append cells, in the document's order.
    pub fn push(&mut self, cells: &[Cell]) -> Result<()> {
        let text = self.document.push(cells);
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
        let (cells, live) = self.document.counts();
        if let Some(file) = check_failed
            && live == 0
        {
            return Err(Error::Analysis {
                file: file.to_string(),
                source: crate::analysis::AnalysisError::AllFailed { cells },
            });
        }
        let (end, summary) = (self.document.end(), self.document.summary());
        if let (Some(chart), Some(path)) = (self.document.chart(header), &o.plot) {
            let (svg, png) = crate::report::chart_document::chart_figure(header, &chart)
                .map_err(|e| option_error("--plot", e.to_string()))?;
            super::output::write_figure_file(path, (&svg, &png))?;
        }
        eprintln!("pendula: {summary}");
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

/// Rows computed and written a batch at a time
/// ([`crate::analysis::chart::stream`]).
pub(super) fn stream_rows(
    problem: &crate::analysis::OrbitProblem,
    req: &crate::analysis::ChartRequest,
    rows: &[usize],
    sink: &mut Sink,
) -> Result<()> {
    crate::analysis::chart::stream(problem, req, rows, |cells| sink.push(cells))
}

/// The axes of a header, for the CSV's header line.
pub(super) fn axes(header: &ChartHeader) -> (&Axis, Option<&Axis>) {
    (&header.grid.x, header.grid.y.as_ref())
}

/// The document of a whole chart, open for its cells.
pub(super) fn open(header: &ChartHeader, state: &[String], o: &ChartOutput) -> Result<Sink> {
    let json = crate::report::chart::cells_json_open(&crate::report::chart::ChartJson {
        header: header.clone(),
        cells: &[],
    });
    let (x, y) = axes(header);
    let csv = crate::report::chart::csv_head(x, y, state);
    Sink::open(json, csv, state.len(), o)
}
