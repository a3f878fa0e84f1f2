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
//! - [`MotionFigure`]: a drawing of the motion at several instants.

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

mod case;
mod chart;
mod motion;
mod state;

pub use case::{CaseFigure, ConvergenceFigure, ConvergenceLine};
pub use chart::{StabilityCell, StabilityChart, SweepFigure};
pub use motion::{MotionFigure, Snapshot};
pub use state::{Curve, CurveStyle, StateFigure, StatePanel};
