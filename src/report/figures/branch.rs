//! A branch of periodic orbits against a parameter: the amplitude max |qₖ|
//! of each point, stable parts solid, unstable parts dashed, each located
//! bifurcation marked and named, and any further curves (a closed-form
//! series, an exact law) on the same axes, under the branches.

use super::{Figure, FigureError, err};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A branch's points: (parameter, amplitude, stable).
pub type BranchPoints = Vec<(f64, f64, bool)>;

/// A curve in pieces of (x, y).
pub type Pieces = Vec<Vec<(f64, f64)>>;

/// A response (or backbone) figure.
#[derive(Clone, Debug)]
pub struct ResponseFigure {
    /// The title printed above the figure.
    pub title: String,
    /// The horizontal axis' description.
    pub x_axis: String,
    /// The vertical axis' description.
    pub y_axis: String,
    /// Each branch: its name and its points (x, y, stable).
    pub branches: Vec<(String, BranchPoints)>,
    /// Located bifurcations: (x, y, name).
    pub marks: Vec<(f64, f64, String)>,
    /// Further curves: a name and its pieces of points (drawn thin, one
    /// colour each).
    pub curves: Vec<(String, Pieces)>,
    /// The names of the solid and the dashed parts of the branches, where
    /// the points' flag is drawn ([`STABILITY`]: stable solid, unstable
    /// dashed, said in the legend); without them every branch is solid.
    pub stability: Option<[&'static str; 2]>,
    /// Whether the vertical axis starts at 0.
    pub from_zero: bool,
}

/// The parts of a branch by stability: stable solid, unstable dashed.
pub const STABILITY: [&str; 2] = ["stable", "unstable"];

const BRANCH: [RGBColor; 3] = [
    RGBColor(30, 70, 170),
    RGBColor(150, 40, 140),
    RGBColor(20, 130, 60),
];
const CURVE: [RGBColor; 3] = [
    RGBColor(230, 120, 20),
    RGBColor(120, 120, 120),
    RGBColor(200, 30, 30),
];

impl Figure for ResponseFigure {
    fn size(&self) -> (u32, u32) {
        (1100, 640)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        area.fill(&WHITE).map_err(err)?;
        let all = || {
            let b = self
                .branches
                .iter()
                .flat_map(|b| b.1.iter().map(|p| (p.0, p.1)));
            b.chain(
                self.curves
                    .iter()
                    .flat_map(|c| c.1.iter().flatten().copied()),
            )
        };
        let xs = super::range(all().map(|p| p.0));
        let zero = self.from_zero.then_some(0.0);
        let ys = super::range(all().map(|p| p.1).chain(zero));
        let mut c = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc(self.x_axis.as_str())
            .y_desc(self.y_axis.as_str())
            .x_label_formatter(&super::tick_label(xs.1 - xs.0))
            .y_label_formatter(&super::tick_label(ys.1 - ys.0))
            .draw()
            .map_err(err)?;
        for (k, (name, pieces)) in self.curves.iter().enumerate() {
            let color = CURVE[k % CURVE.len()];
            for (i, piece) in pieces.iter().enumerate() {
                let series = c
                    .draw_series(LineSeries::new(piece.clone(), color.stroke_width(1)))
                    .map_err(err)?;
                if i == 0 {
                    series.label(name.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x - 12, y), (x + 12, y)], color.stroke_width(1))
                    });
                }
            }
        }
        for (k, (name, points)) in self.branches.iter().enumerate() {
            let color = BRANCH[k % BRANCH.len()];
            // runs of equal stability, each joined to the next run's first point
            let mut start = 0;
            let mut labelled = [false, false];
            while start + 1 < points.len() {
                let shown = |i: usize| self.stability.is_none() || points[i].2;
                let stable = shown(start + 1) && shown(start);
                let mut end = start + 1;
                while end + 1 < points.len() && (shown(end + 1) && shown(end)) == stable {
                    end += 1;
                }
                let run: Vec<(f64, f64)> = points[start..=end].iter().map(|p| (p.0, p.1)).collect();
                let style = color.stroke_width(2);
                let series = if stable {
                    c.draw_series(LineSeries::new(run, style)).map_err(err)?
                } else {
                    c.draw_series(DashedLineSeries::new(run, 8, 6, style))
                        .map_err(err)?
                };
                let slot = usize::from(!stable);
                if !labelled[slot] {
                    labelled[slot] = true;
                    let label = match self.stability {
                        Some(kinds) => format!("{name}, {}", kinds[slot]),
                        None => name.clone(),
                    };
                    series.label(label).legend(move |(x, y)| {
                        let s = color.stroke_width(2);
                        match stable {
                            true => PathElement::new(vec![(x - 12, y), (x + 12, y)], s),
                            false => PathElement::new(vec![(x - 12, y), (x - 2, y)], s),
                        }
                    });
                }
                start = end;
            }
        }
        // marks closer than 2 % of both ranges share one label
        let mut marks: Vec<(f64, f64, String)> = Vec::new();
        for (x, y, name) in &self.marks {
            let near = marks.iter_mut().find(|(u, v, _)| {
                (u - x).abs() < 0.02 * (xs.1 - xs.0) && (v - y).abs() < 0.02 * (ys.1 - ys.0)
            });
            match near {
                // a bifurcation passed again (a branch that turns back) once
                Some(m) if m.2.split("; ").any(|n| n == name) => {}
                Some(m) => m.2 = format!("{}; {name}", m.2),
                None => marks.push((*x, *y, name.clone())),
            }
        }
        // each label beside its mark, inside the plot, on no label placed
        // before it (about 8 px a character, 16 px a line)
        let (px, py) = c.plotting_area().get_pixel_range();
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        for (x, y, name) in &marks {
            let font = ("sans-serif", 15).into_font().color(&BLACK);
            let (u, v) = c.backend_coord(&(*x, *y));
            let w = 8 * name.chars().count() as i32;
            let dx = match u + 8 + w > px.end {
                true => (px.start - u).max(-8 - w),
                false => 8,
            };
            let free = |dy: i32| {
                let (l, t) = (u + dx, v + dy);
                let inside = t >= py.start && t + 16 <= py.end;
                inside
                    && placed
                        .iter()
                        .all(|&(a, b, c, d)| l + w <= a || c <= l || t + 16 <= b || d <= t)
            };
            let dy = [-18, 6, -34, 22, -50, 38, -66, 54]
                .into_iter()
                .find(|&dy| free(dy))
                .unwrap_or(-18);
            placed.push((u + dx, v + dy, u + dx + w, v + dy + 16));
            c.draw_series(std::iter::once(
                EmptyElement::at((*x, *y))
                    + Circle::new((0, 0), 5, BLACK.filled())
                    + Text::new(name.clone(), (dx, dy), font),
            ))
            .map_err(err)?;
        }
        let corner = emptiest_corner(all(), xs, ys);
        super::legend(&mut c, corner)
    }
}

/// The corner of the plot whose box (45 % of the width, 30 % of the
/// height) holds the fewest points: where the legend hides the least
/// (upper left on a tie).
pub(super) fn emptiest_corner(
    points: impl Iterator<Item = (f64, f64)>,
    xs: (f64, f64),
    ys: (f64, f64),
) -> SeriesLabelPosition {
    let mut count = [0usize; 4];
    for (x, y) in points {
        let (u, v) = ((x - xs.0) / (xs.1 - xs.0), (y - ys.0) / (ys.1 - ys.0));
        let (left, right, upper, lower) = (u < 0.45, u > 0.55, v > 0.7, v < 0.3);
        for (k, inside) in [left && upper, right && upper, left && lower, right && lower]
            .into_iter()
            .enumerate()
        {
            count[k] += usize::from(inside);
        }
    }
    let best = (0..4).min_by_key(|&k| count[k]).unwrap_or(0);
    [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ][best]
        .clone()
}
