//! The Euler–Lagrange equations, mass matrix, forcing and the
//! accelerations solved exactly.
//!
//! Eᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ + ∂R/∂q̇ᵢ − Qᵢ = Σⱼ Mᵢⱼ q̈ⱼ − fᵢ (R the Rayleigh
//! function, Q the generalized forces), so M = ∂E/∂q̈ and f = −E|_{q̈=0};
//! q̈ = M⁻¹ f by Cramer's rule.

use crate::derive::lagrangian::{Lagrangian, total_time_derivative};
use crate::model::{Model, ModelError};
use crate::symbolic::names::{acceleration, velocity};
use crate::symbolic::{diff, eval, subs, symbols};
use symbolica::atom::{Atom, AtomCore};

/// Errors of this stage.
#[derive(Clone, Debug, thiserror::Error)]
pub enum EulerLagrangeError {
    /// The mass matrix is singular (numerically, at random points).
    #[error("{0}")]
    SingularMassMatrix(ModelError),
}

/// Equations of motion in the form M(q, t) q̈ = f(q, q̇, t).
#[derive(Clone, Debug)]
pub struct EquationsOfMotion {
    /// Time symbol.
    pub time: String,
    /// The generalized coordinates, in declared order.
    pub coordinates: Vec<String>,
    /// Eᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ + ∂R/∂q̇ᵢ − Qᵢ.
    pub residuals: Vec<Atom>,
    /// Mᵢⱼ = ∂Eᵢ/∂q̈ⱼ.
    pub mass_matrix: Vec<Vec<Atom>>,
    /// fᵢ = −Eᵢ|_{q̈=0}.
    pub forcing: Vec<Atom>,
}

/// The Euler–Lagrange equations of a Lagrangian.
pub fn euler_lagrange(l: &Lagrangian) -> EquationsOfMotion {
    let qs = &l.coordinates;
    let residuals: Vec<Atom> = qs
        .iter()
        .zip(&l.forces)
        .map(|(q, force)| {
            let p = diff(&l.lagrangian, &velocity(q));
            (total_time_derivative(&p, &l.time, qs) - diff(&l.lagrangian, q)
                + diff(&l.dissipation, &velocity(q))
                - force)
                .expand()
        })
        .collect();
    let mass_matrix = residuals
        .iter()
        .map(|e| {
            qs.iter()
                .map(|q| diff(e, &acceleration(q)).expand())
                .collect()
        })
        .collect();
    let forcing = residuals
        .iter()
        .map(|e| {
            let mut f = e.clone();
            for q in qs {
                f = subs(&f, &acceleration(q), &Atom::num(0));
            }
            (-f).expand()
        })
        .collect();
    EquationsOfMotion {
        time: l.time.clone(),
        coordinates: qs.clone(),
        residuals,
        mass_matrix,
        forcing,
    }
}

/// Accelerations q̈ᵢ = Nᵢ/D solved from the equations of motion.
#[derive(Clone, Debug)]
pub struct Accelerations {
    /// Time symbol.
    pub time: String,
    /// The generalized coordinates, in declared order.
    pub coordinates: Vec<String>,
    /// q̈ᵢ as exact expressions.
    pub exprs: Vec<Atom>,
}

/// det M by Laplace expansion along the first row (zero entries skipped), expanded.
pub fn determinant(m: &[Vec<Atom>]) -> Atom {
    match m.len() {
        0 => Atom::num(1),
        1 => m[0][0].clone(),
        n => {
            let mut s = Atom::num(0);
            for j in 0..n {
                if m[0][j].is_zero() {
                    continue;
                }
                let minor: Vec<Vec<Atom>> = m[1..]
                    .iter()
                    .map(|r| {
                        r.iter()
                            .enumerate()
                            .filter(|(k, _)| *k != j)
                            .map(|(_, a)| a.clone())
                            .collect()
                    })
                    .collect();
                let term = &m[0][j] * determinant(&minor);
                s = if j % 2 == 0 { s + term } else { s - term };
            }
            s.expand()
        }
    }
}

/// Cramer's rule: the numerators det Mᵢ (column i replaced by `rhs`) of
/// the solution xᵢ = det Mᵢ / det M of M x = rhs.
pub fn cramer_numerators(m: &[Vec<Atom>], rhs: &[Atom]) -> Vec<Atom> {
    let n = m.len();
    (0..n)
        .map(|i| {
            let mi: Vec<Vec<Atom>> = (0..n)
                .map(|r| {
                    (0..n)
                        .map(|c| {
                            if c == i {
                                rhs[r].clone()
                            } else {
                                m[r][c].clone()
                            }
                        })
                        .collect()
                })
                .collect();
            determinant(&mi)
        })
        .collect()
}

pub use crate::expr::sample_point;

/// Whether a determinant is zero (or not finite) at three seeded sample points
/// of its symbols: the test of a singular matrix of expressions.
pub(crate) fn vanishes_at_samples(det: &Atom, parameters: &[String]) -> bool {
    let names = symbols(det);
    (0..3).all(|seed| {
        let env = sample_point(names.iter().cloned(), parameters, seed);
        eval(det, &env).map_or(true, |x| x.abs() < 1e-12 || !x.is_finite())
    })
}

/// Solve M q̈ = f exactly. A mass matrix whose determinant vanishes at random
/// points is reported as singular.
pub fn accelerations(
    eom: &EquationsOfMotion,
    model: &Model,
) -> Result<Accelerations, EulerLagrangeError> {
    let m = &eom.mass_matrix;
    let d = determinant(m);
    if vanishes_at_samples(&d, &model.parameters) {
        return Err(EulerLagrangeError::SingularMassMatrix(model.error_at(
            None,
            "bodies",
            format!(
                "the mass matrix is singular (det M = {}): some coordinate carries no inertia",
                crate::symbolic::Printer::default().print(&d, crate::symbolic::Style::Plain)
            ),
        )));
    }
    let n = m.len();
    let exprs = if n == 1 {
        vec![(&eom.forcing[0] / &m[0][0]).expand()]
    } else {
        cramer_numerators(m, &eom.forcing)
            .into_iter()
            .map(|x| x / &d)
            .collect()
    };
    Ok(Accelerations {
        time: eom.time.clone(),
        coordinates: eom.coordinates.clone(),
        exprs,
    })
}
