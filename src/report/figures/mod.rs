//! Figures (plotters, SVG and PNG). Every figure is a value that
//! draws itself on any backend; [`render`] gives the SVG text and the PNG
//! bytes, which the caller writes atomically.
//!
//! - [`CaseFigure`]: a model-1 case like the paper's Figs. 3–13: φ(τ) of the
//!   closed-form series against the numerical solution, their difference, and
//!   the phase portrait φ'–φ;
//! - [`ConvergenceFigure`]: series error against μ, log–log, one line per order;
//! - [`StabilityChart`]: the largest Floquet modulus over a grid of two parameters;
//! - [`StateFigure`]: several coordinates against time and their phase portraits;
//! - [`MotionFigure`]: a drawing of the motion at several instants;
//! - [`ModeFigure`]: the mode shapes of a model's equilibria;
//! - [`ResponseFigure`]: a branch of periodic orbits against a parameter;
//! - [`SteadyFigure`]: every fixed point of a coupled slow flow, one panel per mode.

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

const FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // the bundled DejaVu Sans: PNGs look the same on every machine
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A figure could not be drawn or encoded.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The drawing backend (SVG or bitmap) failed: plotters' error, whose
    /// type depends on the backend.
    #[error("drawing failed: {0}")]
    Drawing(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// The bitmap could not be encoded as PNG.
    #[error("PNG encoding failed: {0}")]
    Png(#[from] image::ImageError),
}

pub(crate) fn err<E: std::error::Error + Send + Sync + 'static>(e: E) -> FigureError {
    FigureError::Drawing(Box::new(e))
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
        image::codecs::png::PngEncoder::new(&mut png).write_image(
            &rgb,
            w,
            h,
            image::ColorType::Rgb8,
        )?;
    }
    Ok((svg, png))
}

pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= 1e-12 * scale || scale == 0.0 {
        // a constant: a window around it that the axis can label
        let pad = if scale == 0.0 { 1.0 } else { 0.1 * scale };
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

mod branch;
mod case;
mod chart;
mod modes;
mod motion;
mod state;
mod steady;

pub use branch::{ResponseFigure, STABILITY};
pub use case::{CaseFigure, ConvergenceFigure, ConvergenceLine};
pub use chart::{StabilityCell, StabilityChart, SweepFigure};
pub use modes::{ModeFigure, ModePanel};
pub use motion::{MotionFigure, Snapshot};
pub use state::{Curve, CurveStyle, StateFigure, StatePanel};
pub use steady::{SteadyFigure, SteadyPoint};

/// The series legend of a chart at `position`: a light box, black border.
pub(crate) fn legend<'a, DB, CT>(
    c: &mut plotters::chart::ChartContext<'a, DB, CT>,
    position: plotters::chart::SeriesLabelPosition,
) -> Result<(), FigureError>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::style::{BLACK, Color, WHITE};
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()
        .map_err(err)
}

/// Tick labels for an axis spanning `span`: enough decimals that ticks
/// down to span/100 apart print distinctly, trailing zeros trimmed, no
/// "-0" (`-10`, `0.25`, `-0.05`, not `-10.000`, `0.250`, `-0.050`).
pub(crate) fn tick_label(span: f64) -> impl Fn(&f64) -> String {
    let decimals = if span.is_finite() && span > 0.0 {
        (2.0 - span.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        let s = match s.contains('.') {
            true => s.trim_end_matches('0').trim_end_matches('.').to_string(),
            false => s,
        };
        match s.as_str() {
            "-0" => "0".to_string(),
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tick_labels_have_the_decimals_their_span_needs() {
        let f = super::tick_label(22.0);
        let labels: Vec<String> = [-10.0, -8.0, 0.0, 2.5, -0.0001].iter().map(&f).collect();
        assert_eq!(labels, ["-10", "-8", "0", "2.5", "0"]);
        let g = super::tick_label(0.45);
        let labels: Vec<String> = [-0.2, 0.05, 0.15000000000000002, 0.025]
            .iter()
            .map(&g)
            .collect();
        assert_eq!(labels, ["-0.2", "0.05", "0.15", "0.025"]);
        let h = super::tick_label(0.45);
        assert_eq!(h(&-20.725), "-20.725");
    }
}
