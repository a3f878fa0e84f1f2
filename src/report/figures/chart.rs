//! A stability chart: the largest Floquet modulus over a grid of two parameters.

use super::{Figure, FigureError, err};
use plotters::coord::Shift;
use plotters::prelude::*;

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

/// The largest Floquet modulus on a grid of two parameters (x, y).
#[derive(Clone, Debug)]
pub struct StabilityChart {
    /// The title printed above the figure.
    pub title: String,
    /// The horizontal parameter's values (cell centres, increasing).
    pub x: Vec<f64>,
    /// The vertical parameter's values (cell centres, increasing).
    pub y: Vec<f64>,
    /// Axis descriptions (horizontal, vertical).
    pub axes: (String, String),
    /// Vertical marks with a label, e.g. where a tongue is expected to start.
    pub marks: Vec<(f64, String)>,
    /// Curves drawn as dots with a legend entry each, e.g. where a resonant
    /// denominator of the series vanishes: (label, points).
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
    /// `values[j][i]` at `(x[i], y[j])`.
    pub values: Vec<Vec<StabilityCell>>,
    /// What [`StabilityCell::Filtered`] means for this chart (for the
    /// legend; empty: no filter, no legend entry).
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

/// Colours of curves over a chart (none of the heat map's).
const CURVES: [RGBColor; 6] = [
    RGBColor(0, 90, 255),
    RGBColor(0, 150, 60),
    RGBColor(150, 0, 200),
    RGBColor(0, 170, 190),
    RGBColor(230, 0, 140),
    RGBColor(110, 110, 0),
];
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
        (1300, 640)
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
        let (ho, hn) = (half(&self.x), half(&self.y));
        let (o0, o1) = (self.x[0] - ho, self.x[self.x.len() - 1] + ho);
        let (n0, n1) = (self.y[0] - hn, self.y[self.y.len() - 1] + hn);
        let titled = area.titled(&self.title, ("sans-serif", 20)).map_err(err)?;
        // the legend's panel as wide as its longest entry (about 7 px a
        // character beside a 50 px key), so that no equation is cut
        let longest = self
            .curves
            .iter()
            .map(|c| c.0.chars().count())
            .chain([self.filtered_means.chars().count() + 12, 30])
            .max()
            .unwrap_or(30);
        let side = (7 * longest as u32 + 70).clamp(300, 640);
        let width = titled.dim_in_pixel().0;
        let (area, side) = titled.split_horizontally(width.saturating_sub(side));
        let mut c = ChartBuilder::on(&area)
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(o0..o1, n0..n1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc(self.axes.0.as_str())
            .y_desc(self.axes.1.as_str())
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
                let (o, n) = (self.x[i], self.y[j]);
                cells.push(Rectangle::new(
                    [(o - ho, n - hn), (o + ho, n + hn)],
                    color.filled(),
                ));
            }
        }
        c.draw_series(cells).map_err(err)?;
        for (x, label) in &self.marks {
            c.draw_series(std::iter::once(PathElement::new(
                vec![(*x, n0), (*x, n1)],
                BLACK.stroke_width(1),
            )))
            .map_err(err)?;
            c.draw_series(std::iter::once(Text::new(
                label.clone(),
                (*x + 0.006 * (o1 - o0), n1 - 0.02 * (n1 - n0)),
                ("sans-serif", 14)
                    .into_font()
                    .transform(FontTransform::Rotate90),
            )))
            .map_err(err)?;
        }
        for (k, (_, points)) in self.curves.iter().enumerate() {
            let color = CURVES[k % CURVES.len()];
            c.draw_series(points.iter().map(|p| Circle::new(*p, 2, color.filled())))
                .map_err(err)?;
        }
        let (filtered, failed) = self.counts();
        let mut entries: Vec<(String, RGBColor)> = CLASSES
            .iter()
            .map(|(_, color, label)| (label.to_string(), *color))
            .collect();
        if !self.filtered_means.is_empty() {
            entries.push((
                format!("{}: {filtered} cells", self.filtered_means),
                FILTERED,
            ));
        }
        entries.push((
            format!("no orbit (shooting failed): {failed} cells"),
            FAILED,
        ));
        let boxes = entries.len();
        for (k, (label, _)) in self.curves.iter().enumerate() {
            entries.push((label.clone(), CURVES[k % CURVES.len()]));
        }
        for (k, (label, color)) in entries.iter().enumerate() {
            let y = 60 + 26 * k as i32;
            if k >= boxes {
                side.draw(&Circle::new((18, y), 4, color.filled()))
                    .map_err(err)?;
            } else {
                side.draw(&Rectangle::new([(10, y - 7), (26, y + 7)], color.filled()))
                    .map_err(err)?;
                side.draw(&Rectangle::new(
                    [(10, y - 7), (26, y + 7)],
                    BLACK.stroke_width(1),
                ))
                .map_err(err)?;
            }
            side.draw(&Text::new(
                label.clone(),
                (34, y - 7),
                ("sans-serif", 13).into_font(),
            ))
            .map_err(err)?;
        }
        Ok(())
    }
}

/// A one-parameter sweep: the largest Floquet modulus against the parameter
/// (log scale), stable cells blue, unstable red, failed ones marked at the
/// bottom, a line at |λ| = 1.
#[derive(Clone, Debug)]
pub struct SweepFigure {
    /// The title printed above the figure.
    pub title: String,
    /// The horizontal axis' description.
    pub axis: String,
    /// (x, |λ|max) of each cell, `None` where it failed.
    pub points: Vec<(f64, Option<f64>)>,
    /// (x, |λ|max) of the cells left out by a filter, with what they are.
    pub filtered: (Vec<(f64, f64)>, String),
    /// Vertical marks with a label (where a resonant denominator vanishes).
    pub marks: Vec<(f64, String)>,
}

impl Figure for SweepFigure {
    fn size(&self) -> (u32, u32) {
        (1100, 560)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let xs = super::range(self.points.iter().map(|p| p.0));
        let (mut lo, mut hi) = (1.0f64, 1.0f64);
        let filtered = self.filtered.0.iter().map(|p| p.1);
        for m in self.points.iter().filter_map(|p| p.1).chain(filtered) {
            lo = lo.min(m);
            hi = hi.max(m);
        }
        let (lo, hi) = (lo / 1.5, hi * 1.5);
        let mut c = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(xs.0..xs.1, (lo..hi).log_scale())
            .map_err(err)?;
        c.configure_mesh()
            .x_desc(self.axis.as_str())
            .y_desc("largest Floquet modulus |λ|max")
            .draw()
            .map_err(err)?;
        c.draw_series(std::iter::once(PathElement::new(
            vec![(xs.0, 1.0), (xs.1, 1.0)],
            BLACK.stroke_width(1),
        )))
        .map_err(err)?;
        let stable = RGBColor(40, 90, 200);
        let unstable = RGBColor(200, 40, 30);
        for (color, label, pick) in [(stable, "stable", true), (unstable, "unstable", false)] {
            c.draw_series(
                self.points
                    .iter()
                    .filter_map(|(x, m)| m.map(|m| (*x, m)))
                    .filter(|(_, m)| (*m <= 1.0 + 1e-6) == pick)
                    .map(|p| Circle::new(p, 4, color.filled())),
            )
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x, y), 4, color.filled()));
        }
        if !self.filtered.0.is_empty() {
            let n = self.filtered.0.len();
            c.draw_series(
                self.filtered
                    .0
                    .iter()
                    .map(|p| Circle::new(*p, 4, FILTERED.filled())),
            )
            .map_err(err)?
            .label(format!("{}: {n} cells", self.filtered.1))
            .legend(|(x, y)| Circle::new((x, y), 4, FILTERED.filled()));
        }
        for (k, (x, label)) in self.marks.iter().enumerate() {
            let color = CURVES[k % CURVES.len()];
            c.draw_series(std::iter::once(PathElement::new(
                vec![(*x, lo), (*x, hi)],
                color.stroke_width(1),
            )))
            .map_err(err)?
            .label(label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x - 8, y), (x + 8, y)], color.stroke_width(2))
            });
        }
        let failed = self.points.iter().filter(|p| p.1.is_none()).count();
        c.draw_series(
            self.points
                .iter()
                .filter(|p| p.1.is_none())
                .map(|(x, _)| Cross::new((*x, lo * 1.2), 5, FAILED.stroke_width(2))),
        )
        .map_err(err)?
        .label(format!("no orbit (shooting failed): {failed} cells"))
        .legend(|(x, y)| Cross::new((x, y), 5, FAILED.stroke_width(2)));
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        Ok(())
    }
}
