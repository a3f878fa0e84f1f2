//! A one-coordinate model's Hopf point in closed form: where the linear
//! damping at an equilibrium vanishes, the first Lyapunov coefficient.
//!
//! About the equilibrium, q̈ = A(q, q̇) = −ω² ξ − D/M ξ̇ + F(ξ, ξ̇) with
//! ξ = q − q*. Where D = 0 (a pair ±iω on the axis) the planar formula of
//! Guckenheimer and Holmes (3.4.11), written in (ξ, w = ξ̇) (their u = ξ,
//! v = −w/ω), gives the coefficient of ṙ = a r³:
//!
//! 16 a = F_ξξw + ω² F_www + F_ξw (F_ξξ + ω² F_ww)/ω²,
//!
//! and in the state (ξ, ξ̇) with Kuznetsov's normalization (|q| = 1,
//! ⟨p, q⟩ = 1, as `numeric/hopf.rs` computes it numerically)
//! l₁ = 4a/(ω(1 + ω²)). Exact: a is a rational function of the
//! parameters, on D = 0 (solved for a parameter where D is linear in one).

use super::equilibria::{Point, Unknowns};
use super::linearize::{Linearization, simplify};
use super::spectrum::square_root;
use super::trig::{NotTrigonometric, is_zero, to_circle};
use crate::derive::euler_lagrange::EquationsOfMotion;
use crate::symbolic::names::velocity;
use crate::symbolic::{diff, subs, symbols};
use symbolica::atom::Atom;

/// The Hopf point of a one-coordinate equilibrium, in closed form.
#[derive(Clone, Debug)]
pub struct HopfForm {
    /// D, the linear damping at the equilibrium: the Hopf point is D = 0.
    pub damping: Atom,
    /// The parameter D = 0 is solved for, and its value there (D linear
    /// in it); `None` where D is zero already or is not linear in any.
    pub solved: Option<(String, Atom)>,
    /// ω² = K/M at the Hopf point.
    pub frequency_squared: Atom,
    /// Guckenheimer and Holmes' a (ṙ = a r³), at the Hopf point.
    pub coefficient: Atom,
    /// l₁ = 4a/(ω(1 + ω²)).
    pub lyapunov: Atom,
}

/// The Hopf point of `point`, where the model has one coordinate and its
/// linear damping there can vanish (zero, or depending on a parameter),
/// with a frequency that is not zero and a nonlinearity that decides
/// (a ≠ 0); `None` otherwise.
pub fn hopf_form(
    eom: &EquationsOfMotion,
    u: &Unknowns,
    point: &Point,
    linear: &Linearization,
    parameters: &[String],
) -> Result<Option<HopfForm>, NotTrigonometric> {
    if eom.coordinates.len() != 1 {
        return Ok(None);
    }
    let (q, w) = (&eom.coordinates[0], velocity(&eom.coordinates[0]));
    let m = &linear.mass[0][0];
    let d = simplify(&(&linear.velocity_matrix()[0][0] / m));
    let depends = symbols(&d).iter().any(|s| parameters.contains(s));
    if !is_zero(&d) && !depends {
        return Ok(None);
    }
    let solved = match is_zero(&d) {
        true => None,
        false => solve_linear(&d, parameters),
    };
    let on_hopf = |a: &Atom| match &solved {
        Some((p, v)) => simplify(&subs(a, p, v)),
        None => simplify(a),
    };
    let acceleration = &eom.forcing[0] / &eom.mass_matrix[0][0];
    let known: Vec<_> = point.positions.iter().cloned().map(Some).collect();
    let at_rest = |a: &Atom| -> Result<Atom, NotTrigonometric> {
        let c = to_circle(&subs(a, &w, &Atom::num(0)), &u.angles)?;
        Ok(on_hopf(&u.substitute(&c, &known)))
    };
    let derivative = |by: &[&str]| -> Result<Atom, NotTrigonometric> {
        let mut a = acceleration.clone();
        for v in by {
            a = diff(&a, v);
        }
        at_rest(&a)
    };
    let omega2 = on_hopf(&-derivative(&[q])?);
    if is_zero(&omega2) || super::equilibria::is_number(&omega2) && !positive(&omega2) {
        return Ok(None);
    }
    let (f_qw, f_qq, f_ww) = (
        derivative(&[q, &w])?,
        derivative(&[q, q])?,
        derivative(&[&w, &w])?,
    );
    let (f_qqw, f_www) = (derivative(&[q, q, &w])?, derivative(&[&w, &w, &w])?);
    let sixteen_a =
        &f_qqw + &(&omega2 * &f_www) + &(&f_qw * &(&f_qq + &(&omega2 * &f_ww)) / &omega2);
    let coefficient = on_hopf(&(sixteen_a / Atom::num(16)));
    if is_zero(&coefficient) {
        return Ok(None);
    }
    let lyapunov = simplify(
        &(Atom::num(4) * &coefficient / (square_root(&omega2) * (Atom::num(1) + &omega2))),
    );
    Ok(Some(HopfForm {
        damping: d,
        solved,
        frequency_squared: omega2,
        coefficient,
        lyapunov,
    }))
}

/// The first parameter `d` is linear in (d = α p + β, α and β free of p,
/// α not zero), with its root −β/α.
fn solve_linear(d: &Atom, parameters: &[String]) -> Option<(String, Atom)> {
    parameters.iter().find_map(|p| {
        let alpha = simplify(&diff(d, p));
        let free = !symbols(&alpha).contains(p) && !is_zero(&alpha);
        let beta = simplify(&subs(d, p, &Atom::num(0)));
        free.then(|| (p.clone(), simplify(&(-beta / alpha))))
    })
}

fn positive(a: &Atom) -> bool {
    super::equilibria::number(a) > 0.0
}
