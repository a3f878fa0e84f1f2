//! Coordinates against time, each next to its phase portrait q'–q (the
//! paper's Figs. 14–33 for model 2): one row per panel.

use super::{Figure, FigureError, err, range};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveStyle {
    /// A solid line (blue).
    Line,
    /// Dots at every fourth sample (red).
    Dots,
    /// A dashed line (green).
    Dashed,
}

/// One trajectory of one coordinate: samples (τ, q, q').
#[derive(Clone, Debug)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// How it is drawn.
    pub style: CurveStyle,
    /// Samples (time, coordinate, velocity).
    pub points: Vec<(f64, f64, f64)>,
}

/// One row: a coordinate against time (left), its phase portrait (right).
#[derive(Clone, Debug)]
pub struct StatePanel {
    /// The coordinate's symbol, e.g. `β`.
    pub symbol: String,
    /// What the row shows, e.g. `μ = 20`.
    pub caption: String,
    /// The curves, drawn in order.
    pub curves: Vec<Curve>,
}

/// Rows of coordinates against time and their phase portraits.
#[derive(Clone, Debug)]
pub struct StateFigure {
    /// The title printed above the figure.
    pub title: String,
    /// Axis label of the time.
    pub time: String,
    /// The rows.
    pub panels: Vec<StatePanel>,
}

fn color(s: CurveStyle) -> RGBColor {
    match s {
        CurveStyle::Line => BLUE,
        CurveStyle::Dots => RED,
        CurveStyle::Dashed => RGBColor(0, 140, 60),
    }
}

/// Draw one curve's (x, y) points on a chart, with its legend entry when `legend`.
fn draw_curve<DB: DrawingBackend, CT>(
    c: &mut ChartContext<'_, DB, CT>,
    curve: &Curve,
    pts: Vec<(f64, f64)>,
    legend: bool,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    let col = color(curve.style);
    let anno = match curve.style {
        CurveStyle::Line => c
            .draw_series(LineSeries::new(pts, col.stroke_width(2)))
            .map_err(err)?,
        CurveStyle::Dashed => c
            .draw_series(DashedLineSeries::new(pts, 6, 4, col.stroke_width(2)))
            .map_err(err)?,
        CurveStyle::Dots => c
            .draw_series(
                pts.into_iter()
                    .step_by(4)
                    .map(move |p| Circle::new(p, 2, col.filled())),
            )
            .map_err(err)?,
    };
    if legend {
        anno.label(curve.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3)));
    }
    Ok(())
}

impl Figure for StateFigure {
    fn size(&self) -> (u32, u32) {
        (1300, 40 + 280 * self.panels.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let titled = area.titled(&self.title, ("sans-serif", 20)).map_err(err)?;
        let rows = titled.split_evenly((self.panels.len().max(1), 1));
        for (k, (panel, row)) in self.panels.iter().zip(rows.iter()).enumerate() {
            let (left, right) = row.split_horizontally(820);
            let all = || panel.curves.iter().flat_map(|c| c.points.iter());
            let tmax = all().map(|p| p.0).fold(1e-9, f64::max);
            let (y0, y1) = range(all().map(|p| p.1));
            let q = panel.symbol.as_str();
            let mut c = ChartBuilder::on(&left)
                .margin(8)
                .caption(format!("{q}(τ), {}", panel.caption), ("sans-serif", 15))
                .x_label_area_size(35)
                .y_label_area_size(75)
                .build_cartesian_2d(0.0..tmax, y0..y1)
                .map_err(err)?;
            let fy = super::tick_label(y1 - y0);
            c.configure_mesh()
                .x_desc(self.time.as_str())
                .y_desc(q)
                .y_labels(5)
                .y_label_formatter(&fy)
                .draw()
                .map_err(err)?;
            for curve in &panel.curves {
                let pts = curve.points.iter().map(|p| (p.0, p.1)).collect();
                draw_curve(&mut c, curve, pts, k == 0)?;
            }
            if k == 0 {
                super::legend(&mut c, SeriesLabelPosition::UpperRight)?;
            }
            let (v0, v1) = range(all().map(|p| p.2));
            let mut c = ChartBuilder::on(&right)
                .margin(8)
                .caption(format!("phase portrait {q}'–{q}"), ("sans-serif", 15))
                .x_label_area_size(35)
                .y_label_area_size(75)
                .build_cartesian_2d(y0..y1, v0..v1)
                .map_err(err)?;
            let (fx, fv) = (super::tick_label(y1 - y0), super::tick_label(v1 - v0));
            // the narrow panel: about one label per 90 pixels
            c.configure_mesh()
                .x_desc(q)
                .y_desc(format!("{q}' = d{q}/dτ"))
                .x_labels(5)
                .y_labels(5)
                .x_label_formatter(&fx)
                .y_label_formatter(&fv)
                .draw()
                .map_err(err)?;
            for curve in &panel.curves {
                let pts = curve.points.iter().map(|p| (p.1, p.2)).collect();
                draw_curve(&mut c, curve, pts, false)?;
            }
        }
        Ok(())
    }
}
