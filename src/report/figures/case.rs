//! A model-1 case like the paper's Figs. 3–13, and the convergence figure.

use super::{Figure, FigureError, err, range};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One model-1 case: the series and the numerical solution sampled on τ.
#[derive(Clone, Debug)]
pub struct CaseFigure {
    /// The title printed above the figure.
    pub title: String,
    /// Label of the analytic curve.
    pub analytic_label: String,
    /// Label of the numerical curve.
    pub numeric_label: String,
    /// Samples (τ, φ, φ') of the series.
    pub analytic: Vec<(f64, f64, f64)>,
    /// Samples (τ, φ, φ') of the numerical solution at the same τ.
    pub numeric: Vec<(f64, f64, f64)>,
}

impl Figure for CaseFigure {
    fn size(&self) -> (u32, u32) {
        (1200, 520)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let titled = area.titled(&self.title, ("sans-serif", 20)).map_err(err)?;
        let (left, right) = titled.split_horizontally(760);
        let (top, bottom) = left.split_vertically(300);
        let tmax = self.analytic.last().map_or(1.0, |p| p.0);
        // φ(τ)
        let (y0, y1) = range(self.analytic.iter().chain(&self.numeric).map(|p| p.1));
        let mut c = ChartBuilder::on(&top)
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..tmax, y0..y1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("τ = ωt (dimensionless)")
            .y_desc("φ = μΦ (dimensionless)")
            .draw()
            .map_err(err)?;
        c.draw_series(LineSeries::new(
            self.analytic.iter().map(|p| (p.0, p.1)),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?
        .label(self.analytic_label.as_str())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        c.draw_series(
            self.numeric
                .iter()
                .step_by(4)
                .map(|p| Circle::new((p.0, p.1), 2, RED.filled())),
        )
        .map_err(err)?
        .label(self.numeric_label.as_str())
        .legend(|(x, y)| Circle::new((x + 10, y), 3, RED.filled()));
        super::legend(&mut c, SeriesLabelPosition::UpperRight)?;
        // the difference
        let diff: Vec<(f64, f64)> = self
            .analytic
            .iter()
            .zip(&self.numeric)
            .map(|(a, n)| (a.0, n.1 - a.1))
            .collect();
        let (d0, d1) = range(diff.iter().map(|p| p.1));
        let mut c = ChartBuilder::on(&bottom)
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..tmax, d0..d1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("τ (dimensionless)")
            .y_desc("numerical − series")
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(err)?;
        c.draw_series(LineSeries::new(diff, BLACK.stroke_width(1)))
            .map_err(err)?;
        // phase portrait
        let (p0, p1) = range(self.analytic.iter().chain(&self.numeric).map(|p| p.1));
        let (v0, v1) = range(self.analytic.iter().chain(&self.numeric).map(|p| p.2));
        let mut c = ChartBuilder::on(&right)
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .caption("phase portrait", ("sans-serif", 16))
            .build_cartesian_2d(p0..p1, v0..v1)
            .map_err(err)?;
        let (fp, fv) = (super::tick_label(p1 - p0), super::tick_label(v1 - v0));
        c.configure_mesh()
            .x_desc("φ (dimensionless)")
            .y_desc("φ' = dφ/dτ (dimensionless)")
            .x_labels(6)
            .x_label_formatter(&fp)
            .y_label_formatter(&fv)
            .draw()
            .map_err(err)?;
        c.draw_series(LineSeries::new(
            self.analytic.iter().map(|p| (p.1, p.2)),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?;
        c.draw_series(
            self.numeric
                .iter()
                .step_by(4)
                .map(|p| Circle::new((p.1, p.2), 2, RED.filled())),
        )
        .map_err(err)?;
        Ok(())
    }
}

/// One line of the convergence figure: order N, fitted slope, points (μ, error).
pub type ConvergenceLine = (i64, f64, Vec<(f64, f64)>);

/// Series error against μ for several orders.
#[derive(Clone, Debug)]
pub struct ConvergenceFigure {
    /// The title printed above the figure.
    pub title: String,
    /// One line per order.
    pub lines: Vec<ConvergenceLine>,
}

impl Figure for ConvergenceFigure {
    fn size(&self) -> (u32, u32) {
        (900, 640)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let pts = || self.lines.iter().flat_map(|l| l.2.iter());
        let (x0, x1) = pts().fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        let (e0, e1) = pts()
            .filter(|p| p.1 > 0.0)
            .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.1), a.1.max(p.1)));
        let mut c = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(
                (x0 / 1.1..x1 * 1.1).log_scale(),
                (e0 / 3.0..e1 * 3.0).log_scale(),
            )
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("μ (large parameter, dimensionless)")
            .x_labels(6)
            .x_label_formatter(&|v| super::tick_label(*v)(v))
            .y_desc("max over τ of |series through μ^-N − periodic orbit|")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(err)?;
        for (i, (n, slope, points)) in self.lines.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let good: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.1 > 0.0).collect();
            c.draw_series(LineSeries::new(good.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(format!("N = {n}: slope {slope:.2} (expected −{})", n + 1))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            c.draw_series(good.iter().map(|p| Circle::new(*p, 3, color.filled())))
                .map_err(err)?;
        }
        super::legend(&mut c, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    }
}
