//! Mode shapes drawn: one panel per mode of each equilibrium, the system at
//! rest (black) and displaced along the mode both ways (blue, red).

use super::motion::panel;
use super::{Figure, FigureError, err};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One panel: a chain of points (the origin, then the bodies) three times.
#[derive(Clone, Debug)]
pub struct ModePanel {
    /// Caption, e.g. `equilibrium 1, mode 2: omega = 1.84`.
    pub caption: String,
    /// At rest.
    pub rest: Vec<(f64, f64)>,
    /// Displaced by +a·shape and by −a·shape.
    pub displaced: [Vec<(f64, f64)>; 2],
}

/// The modes of a model's equilibria.
#[derive(Clone, Debug)]
pub struct ModeFigure {
    /// The title printed above the panels.
    pub title: String,
    /// Panels, row after row.
    pub panels: Vec<ModePanel>,
    /// Panels per row.
    pub columns: usize,
}

const PANEL: u32 = 460;

impl Figure for ModeFigure {
    fn size(&self) -> (u32, u32) {
        let columns = self.columns.max(1) as u32;
        let rows = self.panels.len().div_ceil(self.columns.max(1)).max(1) as u32;
        // the title's width at least
        ((PANEL * columns).max(800), PANEL * rows + 40)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let titled = area.titled(&self.title, ("sans-serif", 20)).map_err(err)?;
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let cells = titled.split_evenly((rows, columns));
        for (p, cell) in self.panels.iter().zip(&cells) {
            let mut all = p.rest.clone();
            all.extend(p.displaced.iter().flatten());
            let mut c = panel(cell, &p.caption, "model units", &all)?;
            for (chain, colour) in p.displaced.iter().zip([BLUE, RED]) {
                c.draw_series(LineSeries::new(
                    chain.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(err)?;
                c.draw_series(
                    chain
                        .iter()
                        .skip(1)
                        .map(|&q| Circle::new(q, 4, colour.filled())),
                )
                .map_err(err)?;
            }
            c.draw_series(LineSeries::new(
                p.rest.iter().copied(),
                BLACK.stroke_width(3),
            ))
            .map_err(err)?;
            c.draw_series(
                p.rest
                    .iter()
                    .skip(1)
                    .map(|&q| Circle::new(q, 6, BLACK.filled())),
            )
            .map_err(err)?;
            c.draw_series(std::iter::once(TriangleMarker::new(
                p.rest[0],
                7,
                BLACK.filled(),
            )))
            .map_err(err)?;
        }
        Ok(())
    }
}
