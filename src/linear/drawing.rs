//! Mode shapes as drawings: every body's position at an equilibrium and
//! displaced along a mode, q = q* ± a·shape (the exact positions of the
//! model file, not their linearization), in picture coordinates.
//!
//! A drawing is a chain from the origin through the bodies in the model
//! file's order (a pendulum's support and bobs; for other mechanisms a
//! reading aid). Gravity, where the model has it, points down the picture:
//! y = −r·d, x = r·d⊥; without it the first two axes are drawn. The
//! amplitude a puts the largest body displacement at 15 % of the system's
//! size (its bodies' largest distance from the origin, or 1).

use super::equilibria::{Position, number};
use super::{Equilibria, LinearError};
use crate::model::{Model, Potential};
use std::collections::HashMap;

/// The share of the system's size the largest displacement is drawn at.
const SHARE: f64 = 0.15;

/// One mode of one equilibrium, drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeDrawing {
    /// The equilibrium's index in [`Equilibria::points`].
    pub equilibrium: usize,
    /// The mode's index among its closed-form modes.
    pub mode: usize,
    /// λ = ω² (negative: a divergence, the shape growing).
    pub squared: f64,
    /// The chain at rest: the origin, then each body.
    pub rest: Vec<(f64, f64)>,
    /// Displaced by +a·shape.
    pub plus: Vec<(f64, f64)>,
    /// Displaced by −a·shape.
    pub minus: Vec<(f64, f64)>,
}

/// Every undamped mode with a shape at numbers, of every equilibrium of
/// `e` (found for `model`'s variant `e.variant`), drawn; an error where a
/// parameter has no value.
pub fn mode_drawings(model: &Model, e: &Equilibria) -> Result<Vec<ModeDrawing>, LinearError> {
    let invalid = |why: String| LinearError::Invalid {
        field: "values",
        why,
    };
    if !e.parameters.is_empty() {
        return Err(invalid(format!(
            "drawing the modes needs every parameter's value: give {} with --set",
            e.parameters.join(", ")
        )));
    }
    let (m, _) = model.with_variant(&e.variant)?;
    let mut env: HashMap<String, f64> = e.values.iter().cloned().collect();
    env.insert(m.time.clone(), 0.0);
    let picture = Picture::of(&m, &env).map_err(invalid)?;
    let mut out = Vec::new();
    for (k, p) in e.points.iter().enumerate() {
        let Some(numbers) = &p.numbers else { continue };
        let rest: Vec<f64> = p.point.positions.iter().map(value).collect();
        let at = |q: &[f64]| chain(&m, &env, &e.coordinates, q, &picture).map_err(invalid);
        let still = at(&rest)?;
        let size = still.iter().map(|p| p.0.hypot(p.1)).fold(0.0, f64::max);
        let size = if size > 1e-12 { size } else { 1.0 };
        for (i, (shape, squared)) in numbers.shapes.iter().zip(&numbers.squared).enumerate() {
            let moved = |a: f64| {
                let q: Vec<f64> = rest.iter().zip(shape).map(|(r, s)| r + a * s).collect();
                at(&q)
            };
            let probe = 1e-4;
            let reach = largest_move(&still, &moved(probe)?) / probe;
            if !reach.is_finite() || reach <= 1e-12 {
                continue;
            }
            // the linear estimate, then rescaled until the exact positions
            // move by the share (a few steps: the correction is of order a²)
            let target = SHARE * size;
            let mut a = target / reach;
            for _ in 0..8 {
                let r = largest_move(&still, &moved(a)?) / target;
                if (r - 1.0).abs() < 1e-13 || !r.is_finite() || r <= 0.0 {
                    break;
                }
                a /= r;
            }
            out.push(ModeDrawing {
                equilibrium: k,
                mode: i,
                squared: *squared,
                rest: still.clone(),
                plus: moved(a)?,
                minus: moved(-a)?,
            });
        }
    }
    Ok(out)
}

/// A coordinate's value at the equilibrium (an angle from its cos and sin).
fn value(p: &Position) -> f64 {
    match p {
        Position::Angle { cos, sin } => number(sin).atan2(number(cos)),
        Position::Value(v) => number(v),
        Position::Free => 0.0,
    }
}

fn largest_move(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p.0 - q.0).hypot(p.1 - q.1))
        .fold(0.0, f64::max)
}

/// How a position vector becomes a point of the picture.
struct Picture {
    /// Unit vectors of the picture's x and y in model space.
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Picture {
    /// Gravity down where the model has it, else the first two axes.
    fn of(m: &Model, env: &HashMap<String, f64>) -> Result<Picture, String> {
        let dim = m.bodies.iter().map(|b| b.position.len()).max().unwrap_or(1);
        let axis = |i: usize| (0..dim).map(|j| f64::from(u8::from(i == j))).collect();
        let gravity = m.potentials.iter().find_map(|p| match p {
            Potential::Gravity { direction, .. } => Some(direction),
            _ => None,
        });
        let Some(direction) = gravity.filter(|d| d.len() == dim && dim >= 2) else {
            return Ok(Picture {
                x: axis(0),
                y: if dim >= 2 { axis(1) } else { vec![0.0; dim] },
            });
        };
        let d = direction
            .iter()
            .map(|c| c.expr.eval(env).map_err(|e| format!("{}: {e}", c.field)))
            .collect::<Result<Vec<f64>, String>>()?;
        let y: Vec<f64> = d.iter().map(|v| -v).collect();
        // in the plane, right-handed: d = (0, -1) draws x as x
        if dim == 2 {
            return Ok(Picture {
                x: vec![-d[1], d[0]],
                y,
            });
        }
        // in space, the axis least along gravity, made orthogonal to it
        let k = (0..dim)
            .min_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
            .unwrap_or(0);
        let mut x: Vec<f64> = (0..dim)
            .map(|j| f64::from(u8::from(j == k)) - d[k] * d[j])
            .collect();
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        x.iter_mut().for_each(|v| *v /= norm);
        Ok(Picture { x, y })
    }

    fn point(&self, r: &[f64]) -> (f64, f64) {
        let dot = |u: &[f64]| u.iter().zip(r).map(|(a, b)| a * b).sum::<f64>();
        (dot(&self.x), dot(&self.y))
    }
}

/// The origin and every body's position at the coordinates `q`.
fn chain(
    m: &Model,
    env: &HashMap<String, f64>,
    coordinates: &[String],
    q: &[f64],
    picture: &Picture,
) -> Result<Vec<(f64, f64)>, String> {
    let mut env = env.clone();
    for (name, v) in coordinates.iter().zip(q) {
        env.insert(name.clone(), *v);
    }
    let mut out = vec![(0.0, 0.0)];
    for b in &m.bodies {
        let r = b
            .position
            .iter()
            .map(|c| c.expr.eval(&env).map_err(|e| format!("{}: {e}", c.field)))
            .collect::<Result<Vec<f64>, String>>()?;
        out.push(picture.point(&r));
    }
    Ok(out)
}
