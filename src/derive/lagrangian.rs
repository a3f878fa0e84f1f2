//! Kinetic and potential energy, L = T − V, and the non-conservative terms:
//! the Rayleigh function R and the generalized forces Q.
//!
//! Velocities are total time derivatives, so supports that move explicitly in
//! time are handled: ṙ = ∂r/∂t + Σⱼ (∂r/∂qⱼ) q̇ⱼ. A coordinate `q` has the
//! velocity symbol `q_t` and the acceleration symbol `q_tt`.

use crate::model::{Model, Potential, SpringLength};
use crate::symbolic::{atom, diff, var};
use symbolica::atom::{Atom, AtomCore};

/// The Lagrangian of a model, in physical variables.
#[derive(Clone, Debug)]
pub struct Lagrangian {
    /// Time symbol.
    pub time: String,
    /// Generalized coordinates.
    pub coordinates: Vec<String>,
    /// Kinetic energy T.
    pub kinetic: Atom,
    /// Potential energy V.
    pub potential: Atom,
    /// L = T − V (expanded).
    pub lagrangian: Atom,
    /// The Rayleigh dissipation function R(q, q̇, t) (0 when none).
    pub dissipation: Atom,
    /// The generalized force Qᵢ on each coordinate (0 when none).
    pub forces: Vec<Atom>,
}

use crate::symbolic::names::{acceleration, velocity};

/// The total time derivative d/dt a = ∂a/∂t + Σⱼ (∂a/∂qⱼ) q̇ⱼ + (∂a/∂q̇ⱼ) q̈ⱼ.
pub(crate) fn total_time_derivative(a: &Atom, time: &str, coordinates: &[String]) -> Atom {
    let mut out = diff(a, time);
    for q in coordinates {
        let v = velocity(q);
        out += diff(a, q) * var(&v);
        out += diff(a, &v) * var(&acceleration(q));
    }
    out.expand()
}

fn dot(a: &[Atom], b: &[Atom]) -> Atom {
    a.iter().zip(b).fold(Atom::num(0), |s, (x, y)| s + x * y)
}

/// Build T, V and L from the model's bodies and potential terms.
///
/// T = Σ ½ m |ṙ|² + ½ J θ̇² (rigid bodies), V = Σ gravity + springs + free terms,
/// with gravity `V = −m g (d · r)` for the unit vector d and springs `½ k (L − L₀)²`.
pub fn lagrangian(model: &Model) -> Lagrangian {
    let (t, qs) = (&model.time, &model.coordinates);
    let half = Atom::num(1) / Atom::num(2);
    let mut kinetic = Atom::num(0);
    for b in &model.bodies {
        let m = atom(&b.mass.expr);
        let v: Vec<Atom> = b
            .position
            .iter()
            .map(|x| total_time_derivative(&atom(&x.expr), t, qs))
            .collect();
        kinetic += &half * &m * dot(&v, &v);
        if let Some((angle, inertia)) = &b.rotation {
            let w = total_time_derivative(&atom(&angle.expr), t, qs);
            kinetic += &half * atom(&inertia.expr) * &w * &w;
        }
    }
    let mut potential = Atom::num(0);
    for p in &model.potentials {
        potential += match p {
            Potential::Gravity { g, direction } => {
                let d: Vec<Atom> = direction.iter().map(|x| atom(&x.expr)).collect();
                let g = atom(&g.expr);
                model.bodies.iter().fold(Atom::num(0), |s, b| {
                    let r: Vec<Atom> = b.position.iter().map(|x| atom(&x.expr)).collect();
                    s - atom(&b.mass.expr) * &g * dot(&d, &r)
                })
            }
            Potential::Spring {
                stiffness,
                rest_length,
                length,
            } => {
                let l = match length {
                    SpringLength::Given(l) => atom(&l.expr),
                    SpringLength::Between(a, b) => {
                        let d: Vec<Atom> = a
                            .iter()
                            .zip(b)
                            .map(|(x, y)| atom(&y.expr) - atom(&x.expr))
                            .collect();
                        dot(&d, &d).pow(Atom::num(1) / Atom::num(2))
                    }
                };
                let s = l - atom(&rest_length.expr);
                &half * atom(&stiffness.expr) * &s * &s
            }
            Potential::Expression(v) => atom(&v.expr),
        };
    }
    let kinetic = crate::symbolic::trig_normal(&kinetic);
    let potential = crate::symbolic::trig_normal(&potential);
    let lagrangian = (&kinetic - &potential).expand();
    let dissipation = model
        .dissipation
        .as_ref()
        .map_or_else(|| Atom::num(0), |r| atom(&r.expr));
    let forces = qs
        .iter()
        .map(|q| {
            model
                .forces
                .iter()
                .find(|f| f.coordinate == *q)
                .map_or_else(|| Atom::num(0), |f| atom(&f.force.expr))
        })
        .collect();
    Lagrangian {
        time: t.clone(),
        coordinates: qs.clone(),
        kinetic,
        potential,
        lagrangian,
        dissipation,
        forces,
    }
}
