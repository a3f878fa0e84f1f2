//! Figures (plotters, SVG and PNG). Every figure is a value that
//! draws itself on any backend; [`render`] gives the SVG text and the PNG
//! bytes, which the caller writes atomically.
//!
//! - [`CaseFigure`]: a model-1 case like the paper's Figs. 3–13: φ(τ) of the
//!   closed-form series against the numerical solution, their difference, and
//!   the phase portrait φ'–φ;
//! - [`ConvergenceFigure`]: series error against μ, log–log, one line per order;
//! - [`StabilityChart`]: the largest Floquet modulus over an (Ω, ν) grid.

use plotters::coord::Shift;
use plotters::prelude::*;

/// A figure that can draw itself on a plotters drawing area.
pub trait Figure {
    /// Size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draw the figure on a plotters drawing area.
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static;
}

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // the bundled DejaVu Sans: PNGs look the same on every machine
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A figure could not be drawn or encoded: the drawing library's message.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FigureError(pub String);

fn err<E: std::fmt::Debug>(e: E) -> FigureError {
    FigureError(format!("{e:?}"))
}

/// The figure as SVG text and PNG bytes.
pub fn render<F: Figure>(fig: &F) -> Result<(String, Vec<u8>), FigureError> {
    register_font();
    let (w, h) = fig.size();
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        fig.draw(&area)?;
        area.present().map_err(err)?;
    }
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        fig.draw(&area)?;
        area.present().map_err(err)?;
    }
    let mut png = Vec::new();
    {
        use image::ImageEncoder;
        image::codecs::png::PngEncoder::new(&mut png)
            .write_image(&rgb, w, h, image::ColorType::Rgb8)
            .map_err(err)?;
    }
    Ok((svg, png))
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-300 + hi.abs() * 1e-12);
    (lo - pad, hi + pad)
}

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
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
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
        c.configure_mesh()
            .x_desc("φ (dimensionless)")
            .y_desc("φ' = dφ/dτ (dimensionless)")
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
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerLeft)
            .draw()
            .map_err(err)?;
        Ok(())
    }
}

/// One cell of a stability chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StabilityCell {
    /// The largest Floquet modulus of the periodic orbit found.
    Modulus(f64),
    /// An orbit was found but left out on purpose (far from the one that
    /// continues from rest: another, coexisting orbit).
    Filtered,
    /// No orbit: shooting did not converge, or the parameters were rejected.
    Failed,
}

/// The largest Floquet modulus on an (Ω, ν) grid.
#[derive(Clone, Debug)]
pub struct StabilityChart {
    /// The title printed above the figure.
    pub title: String,
    /// Ω values (cell centres, increasing).
    pub omega: Vec<f64>,
    /// ν values (cell centres, increasing).
    pub nu: Vec<f64>,
    /// `values[j][i]` at `(omega[i], nu[j])`.
    pub values: Vec<Vec<StabilityCell>>,
    /// What [`StabilityCell::Filtered`] means for this chart (for the legend).
    pub filtered_means: String,
}

impl StabilityChart {
    /// How many cells are filtered and how many failed.
    pub fn counts(&self) -> (usize, usize) {
        let count = |c: StabilityCell| self.values.iter().flatten().filter(|v| **v == c).count();
        (count(StabilityCell::Filtered), count(StabilityCell::Failed))
    }
}

const FILTERED: RGBColor = RGBColor(200, 200, 200);
const FAILED: RGBColor = RGBColor(40, 40, 40);

/// Colour classes of the chart: (upper bound of |λ|max, colour, label).
const CLASSES: [(f64, RGBColor, &str); 5] = [
    (1.0 + 1e-6, RGBColor(220, 232, 245), "stable: |λ| ≤ 1"),
    (1.1, RGBColor(253, 204, 138), "1 < |λ| ≤ 1.1"),
    (2.0, RGBColor(252, 141, 89), "1.1 < |λ| ≤ 2"),
    (10.0, RGBColor(215, 48, 31), "2 < |λ| ≤ 10"),
    (f64::INFINITY, RGBColor(127, 0, 0), "|λ| > 10"),
];

impl Figure for StabilityChart {
    fn size(&self) -> (u32, u32) {
        (1000, 640)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let half = |v: &[f64]| {
            if v.len() > 1 {
                0.5 * (v[1] - v[0])
            } else {
                0.5
            }
        };
        let (ho, hn) = (half(&self.omega), half(&self.nu));
        let (o0, o1) = (self.omega[0] - ho, self.omega[self.omega.len() - 1] + ho);
        let (n0, n1) = (self.nu[0] - hn, self.nu[self.nu.len() - 1] + hn);
        let mut c = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(o0..o1, n0..n1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("Ω (natural over driving frequency, dimensionless)")
            .y_desc("ν = a/b (ellipse aspect, dimensionless)")
            .disable_mesh()
            .draw()
            .map_err(err)?;
        let mut cells = Vec::new();
        for (j, row) in self.values.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                let color = match v {
                    StabilityCell::Filtered => FILTERED,
                    StabilityCell::Failed => FAILED,
                    StabilityCell::Modulus(x) => CLASSES
                        .iter()
                        .find(|c| *x <= c.0)
                        .map_or(CLASSES[4].1, |c| c.1),
                };
                let (o, n) = (self.omega[i], self.nu[j]);
                cells.push(Rectangle::new(
                    [(o - ho, n - hn), (o + ho, n + hn)],
                    color.filled(),
                ));
            }
        }
        c.draw_series(cells).map_err(err)?;
        for (_, color, label) in CLASSES {
            c.draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled())
                });
        }
        let (filtered, failed) = self.counts();
        for (label, color) in [
            (
                format!("{}: {filtered} cells", self.filtered_means),
                FILTERED,
            ),
            (
                format!("no orbit (shooting failed): {failed} cells"),
                FAILED,
            ),
        ] {
            c.draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled())
                });
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
        Ok(())
    }
}
