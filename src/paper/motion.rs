//! Drawings of the motion (like the paper's Figs. 1, 2 and 5 of model 1; the
//! paper has none of model 2): the periodic orbit of the exact equations at
//! several τ, turned into physical positions by the model file's own position
//! expressions and scaling, so that the drawing shows what the file defines.
//! Only the suspension point and the links to the body (which the model file
//! does not name) are given here, as expressions in the file's symbols.

use super::PaperError;
use crate::compile::system::Native;
use crate::expr::{self, Expr};
use crate::model::{Model, Potential};
use crate::numeric::simulate::{Method, simulate};
use crate::report::figures::{MotionFigure, Snapshot};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// What to draw besides the bodies: expressions in the model's physical symbols.
pub struct Sketch<'a> {
    /// The suspension point (x, y).
    pub anchor: [&'a str; 2],
    /// Joints between the suspension point and the first body, in order.
    pub links: &'a [[&'a str; 2]],
    /// Values of the physical parameters the scaling leaves free (e.g. ω, M).
    pub free: &'a [(&'a str, f64)],
}

fn parse(s: &str) -> Result<Expr, PaperError> {
    expr::parse(s).map_err(|source| PaperError::SketchSyntax {
        text: s.to_string(),
        source,
    })
}

fn eval(e: &Expr, env: &HashMap<String, f64>, what: &str) -> Result<f64, PaperError> {
    e.eval(env)
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| PaperError::Sketch(format!("cannot evaluate {what} from the scaled values")))
}

/// Physical parameter values from scaled ones: the scaling's substitutions
/// applied until every parameter of the model has a value.
pub fn physical_values(
    model: &Model,
    scaled: &HashMap<String, f64>,
    free: &[(&str, f64)],
) -> Result<HashMap<String, f64>, PaperError> {
    let mut env = scaled.clone();
    for (k, v) in free {
        env.insert(k.to_string(), *v);
    }
    loop {
        let mut progress = false;
        for (k, e) in &model.scaling.substitute {
            if !env.contains_key(k)
                && let Ok(v) = e.expr.eval(&env)
            {
                env.insert(k.clone(), v);
                progress = true;
            }
        }
        if !progress {
            break;
        }
    }
    for p in &model.parameters {
        if !env.contains_key(p) {
            return Err(PaperError::Sketch(format!(
                "no value of {p} follows from the scaled parameters"
            )));
        }
    }
    Ok(env)
}

/// The unit vector gravity pulls along (2-D), `(1, 0)` when there is none.
fn down(model: &Model, env: &HashMap<String, f64>) -> (f64, f64) {
    for p in &model.potentials {
        if let Potential::Gravity { direction, .. } = p
            && direction.len() == 2
        {
            let d: Vec<f64> = direction
                .iter()
                .map(|l| l.expr.eval(env).unwrap_or(0.0))
                .collect();
            let n = d[0].hypot(d[1]);
            if n > 0.0 {
                return (d[0] / n, d[1] / n);
            }
        }
    }
    (1.0, 0.0)
}

/// The drawing of one period: `state(τ)` the orbit's scaled state at τ
/// (coordinates first), `scaled` the scaled parameters.
pub fn motion_figure(
    model: &Model,
    title: String,
    scaled: &HashMap<String, f64>,
    sketch: &Sketch,
    mut state: impl FnMut(f64) -> Result<Vec<f64>, PaperError>,
) -> Result<MotionFigure, PaperError> {
    let env0 = physical_values(model, scaled, sketch.free)?;
    let kappa = eval(&model.scaling.time_factor.expr, &env0, "the time factor")?;
    let anchor = [parse(sketch.anchor[0])?, parse(sketch.anchor[1])?];
    let links: Vec<[Expr; 2]> = sketch
        .links
        .iter()
        .map(|l| Ok([parse(l[0])?, parse(l[1])?]))
        .collect::<Result<_, PaperError>>()?;
    let body = model
        .bodies
        .first()
        .ok_or_else(|| PaperError::Sketch("the model has no body".into()))?;
    let (dx, dy) = down(model, &env0);
    // picture coordinates: horizontal ⟂ gravity, vertical against it
    let picture = |x: f64, y: f64| (x * dy - y * dx, -(x * dx + y * dy));
    let mut at = |tau: f64| -> Result<Snapshot, PaperError> {
        let s = state(tau)?;
        let mut env = env0.clone();
        env.insert(model.scaling.time.clone(), tau);
        env.insert(model.time.clone(), tau / kappa);
        // the state holds the scaled coordinates in the order of the physical ones
        for (k, c) in model.coordinates.iter().enumerate() {
            match model.scaling.coordinates.iter().find(|m| m.0 == *c) {
                Some((_, name, _)) => env.insert(name.clone(), s[k]),
                None => env.insert(c.clone(), s[k]),
            };
        }
        for (phys, _, e) in &model.scaling.coordinates {
            let v = eval(&e.expr, &env, phys)?;
            env.insert(phys.clone(), v);
        }
        let point = |e: &[Expr; 2], what: &str| -> Result<(f64, f64), PaperError> {
            Ok(picture(eval(&e[0], &env, what)?, eval(&e[1], &env, what)?))
        };
        let a = point(&anchor, "the suspension point")?;
        let l = links
            .iter()
            .map(|l| point(l, "a link"))
            .collect::<Result<Vec<_>, _>>()?;
        let b = picture(
            eval(&body.position[0].expr, &env, &body.position[0].field)?,
            eval(&body.position[1].expr, &env, &body.position[1].field)?,
        );
        Ok(Snapshot {
            label: String::new(),
            anchor: a,
            links: l,
            body: b,
        })
    };
    let n = 240;
    let mut anchor_path = Vec::new();
    let mut body_path = Vec::new();
    for k in 0..=n {
        let s = at(std::f64::consts::TAU * k as f64 / n as f64)?;
        anchor_path.push(s.anchor);
        body_path.push(s.body);
    }
    let labels = ["0", "π/4", "π/2", "3π/4", "π", "5π/4", "3π/2", "7π/4"];
    let mut snapshots = Vec::new();
    for (k, label) in labels.iter().enumerate() {
        let s = at(std::f64::consts::FRAC_PI_4 * k as f64)?;
        snapshots.push(Snapshot {
            label: format!("{} = {label}", greek(&model.scaling.time)),
            ..s
        });
    }
    Ok(MotionFigure {
        title,
        unit: "length unit of the model".into(),
        anchor_path,
        body_path,
        snapshots,
    })
}

/// The orbit's state at 241 equally spaced τ over one period (DOP853).
pub fn orbit_samples(
    exact: &'static crate::compile::native::Compiled,
    params: &HashMap<String, f64>,
    y0: &[f64],
    stem: &str,
) -> Result<Vec<(f64, Vec<f64>)>, PaperError> {
    let mut sys = Native {
        compiled: exact,
        params: exact
            .param_vector(params)
            .map_err(|e| PaperError::Numeric {
                context: stem.to_string(),
                source: e.into(),
            })?,
    };
    simulate(&mut sys, y0, TAU, Method::Dop853 { rtol: 1e-12 }, 240).map_err(|e| {
        PaperError::Numeric {
            context: stem.to_string(),
            source: e.into(),
        }
    })
}

/// The sample nearest τ (the drawing asks at the sample times).
pub fn at_tau(samples: &[(f64, Vec<f64>)], tau: f64) -> Vec<f64> {
    let k = ((tau / TAU) * (samples.len() - 1) as f64).round() as usize;
    samples[k.min(samples.len() - 1)].1.clone()
}

/// A time's name as a symbol: `tau` → τ, others unchanged.
fn greek(name: &str) -> &str {
    match name {
        "tau" => "τ",
        "t" => "t",
        other => other,
    }
}
