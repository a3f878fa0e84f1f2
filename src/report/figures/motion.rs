//! A drawing of the motion like the paper's Figs. 1, 2 and 5: the path of the
//! suspension point, the pendulum (or spring and body) at several instants,
//! to true scale, next to magnified views of the suspension point's and the
//! body's paths.

use super::{Figure, FigureError, err};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The system at one instant, in picture coordinates (vertical axis up).
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// Label, e.g. `τ = π/2`.
    pub label: String,
    /// The suspension point.
    pub anchor: (f64, f64),
    /// The links from the suspension point to the body (string; spring and rigid arm).
    pub links: Vec<(f64, f64)>,
    /// The body's centre.
    pub body: (f64, f64),
}

/// The motion over one period in picture coordinates (lengths in one unit).
#[derive(Clone, Debug)]
pub struct MotionFigure {
    /// The title printed above the figure.
    pub title: String,
    /// The unit of length, for the axes.
    pub unit: String,
    /// The suspension point's path.
    pub anchor_path: Vec<(f64, f64)>,
    /// The body's path.
    pub body_path: Vec<(f64, f64)>,
    /// The system at several instants.
    pub snapshots: Vec<Snapshot>,
}

impl MotionFigure {
    /// Whether the true-scale panel is drawn: not where the whole system's
    /// extent in one direction is below 5 % of the other (the drawing would
    /// be a line, as model 2's spring 20 times its ellipse is).
    pub fn true_scale_shown(&self) -> bool {
        let mut all: Vec<(f64, f64)> = self.anchor_path.clone();
        all.extend(&self.body_path);
        for s in &self.snapshots {
            all.extend(&s.links);
            all.push(s.body);
        }
        let extent = |v: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            });
            hi - lo
        };
        let (w, h) = (
            extent(&mut all.iter().map(|p| p.0)),
            extent(&mut all.iter().map(|p| p.1)),
        );
        w >= 0.05 * h && h >= 0.05 * w
    }
}

/// Ranges around `pts` with equal scales on both axes for a `w`×`h` pixel area.
fn equal_aspect(pts: &[(f64, f64)], w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if !x0.is_finite() {
        return ((-1.0, 1.0), (-1.0, 1.0));
    }
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let scale = ((x1 - x0) / w).max((y1 - y0) / h).max(1e-12) * 1.15;
    (
        (cx - 0.5 * scale * w, cx + 0.5 * scale * w),
        (cy - 0.5 * scale * h, cy + 0.5 * scale * h),
    )
}

fn colour(k: usize) -> RGBAColor {
    Palette99::pick(k).to_rgba()
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A panel with equal scales on both axes around `pts`.
pub(super) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    unit: &str,
    pts: &[(f64, f64)],
) -> Result<Chart<'a, DB>, FigureError>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let ((x0, x1), (y0, y1)) = equal_aspect(
        pts,
        w.saturating_sub(90) as f64,
        h.saturating_sub(90) as f64,
    );
    let mut c = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let (fx, fy) = (super::tick_label(x1 - x0), super::tick_label(y1 - y0));
    // about one label per 90 pixels: none runs into the next
    let (nx, ny) = (
        (w / 90).clamp(2, 10) as usize,
        (h / 60).clamp(2, 10) as usize,
    );
    c.configure_mesh()
        .x_desc(format!("horizontal ({unit})"))
        .y_desc(format!("vertical, up ({unit})"))
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(err)?;
    Ok(c)
}

impl Figure for MotionFigure {
    fn size(&self) -> (u32, u32) {
        (1500, 560)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let titled = area.titled(&self.title, ("sans-serif", 20)).map_err(err)?;
        // true scale: everything
        let mut all: Vec<(f64, f64)> = self.anchor_path.clone();
        all.extend(&self.body_path);
        for s in &self.snapshots {
            all.extend(&s.links);
            all.push(s.body);
        }
        let shown = self.true_scale_shown();
        let panels = titled.split_evenly((1, if shown { 3 } else { 2 }));
        let (anchor_panel, body_panel) = if shown { (1, 2) } else { (0, 1) };
        if shown {
            let mut c = panel(&panels[0], "true scale", &self.unit, &all)?;
            c.draw_series(LineSeries::new(
                self.anchor_path.iter().copied(),
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            c.draw_series(LineSeries::new(
                self.body_path.iter().copied(),
                BLACK.mix(0.5).stroke_width(1),
            ))
            .map_err(err)?;
            for (k, s) in self.snapshots.iter().enumerate() {
                let col = colour(k);
                let mut line = vec![s.anchor];
                line.extend(&s.links);
                line.push(s.body);
                c.draw_series(LineSeries::new(line, col.stroke_width(2)))
                    .map_err(err)?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3))
                    });
                c.draw_series(std::iter::once(Circle::new(s.body, 6, col.filled())))
                    .map_err(err)?;
            }
            super::legend(&mut c, SeriesLabelPosition::LowerLeft)?;
        }
        // the suspension point, magnified, with the first link's direction
        {
            let mut c = panel(
                &panels[anchor_panel],
                "suspension point (magnified)",
                &self.unit,
                &self.anchor_path,
            )?;
            c.draw_series(LineSeries::new(
                self.anchor_path.iter().copied(),
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            for (k, s) in self.snapshots.iter().enumerate() {
                let col = colour(k);
                let dot = c
                    .draw_series(std::iter::once(Circle::new(s.anchor, 5, col.filled())))
                    .map_err(err)?;
                if !shown {
                    // the instants' legend, which the true-scale panel holds otherwise
                    dot.label(s.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 5, col.filled()));
                }
            }
            if !shown {
                super::legend(&mut c, SeriesLabelPosition::UpperRight)?;
            }
        }
        // the body, magnified
        {
            let mut c = panel(
                &panels[body_panel],
                "body (magnified)",
                &self.unit,
                &self.body_path,
            )?;
            c.draw_series(LineSeries::new(
                self.body_path.iter().copied(),
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            for (k, s) in self.snapshots.iter().enumerate() {
                c.draw_series(std::iter::once(Circle::new(s.body, 5, colour(k).filled())))
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}
