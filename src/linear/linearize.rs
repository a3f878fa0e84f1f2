//! The linearization at an equilibrium q*: with M(q) q̈ = f(q, q̇),
//!
//! M* δq̈ + (C + G) δq̇ + (K + N) δq = 0,
//!
//! M* = M(q*), D = −∂f/∂q̇ and S = −∂f/∂q at (q*, 0), C and G the symmetric
//! (damping) and skew (gyroscopic) parts of D, K and N the symmetric
//! (stiffness) and skew (circulatory: follower forces) parts of S. Exact.

use super::equilibria::{Point, Unknowns};
use super::trig::{NotTrigonometric, to_circle};
use crate::derive::euler_lagrange::EquationsOfMotion;
use crate::symbolic::names::velocity;
use crate::symbolic::{diff, subs};
use symbolica::atom::{Atom, AtomCore};

/// A square matrix of expressions, by rows.
pub type Matrix = Vec<Vec<Atom>>;

/// The linear equations about an equilibrium.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// M(q*).
    pub mass: Matrix,
    /// C = (D + Dᵀ)/2.
    pub damping: Matrix,
    /// G = (D − Dᵀ)/2.
    pub gyroscopic: Matrix,
    /// K = (S + Sᵀ)/2.
    pub stiffness: Matrix,
    /// N = (S − Sᵀ)/2.
    pub circulatory: Matrix,
}

impl Linearization {
    /// D = C + G.
    pub fn velocity_matrix(&self) -> Matrix {
        add(&self.damping, &self.gyroscopic, 1)
    }

    /// S = K + N.
    pub fn position_matrix(&self) -> Matrix {
        add(&self.stiffness, &self.circulatory, 1)
    }

    /// No damping, gyroscopic or circulatory term: M δq̈ + K δq = 0.
    pub fn conservative(&self) -> bool {
        [&self.damping, &self.gyroscopic, &self.circulatory]
            .iter()
            .all(|m| m.iter().flatten().all(|x| x.is_zero()))
    }
}

fn add(a: &Matrix, b: &Matrix, sign: i64) -> Matrix {
    a.iter()
        .zip(b)
        .map(|(r, s)| {
            r.iter()
                .zip(s)
                .map(|(x, y)| (x + &(Atom::num(sign) * y)).expand())
                .collect()
        })
        .collect()
}

fn half(a: &Matrix, sign: i64) -> Matrix {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| ((&a[i][j] + &(Atom::num(sign) * &a[j][i])) / Atom::num(2)).expand())
                .collect()
        })
        .collect()
}

/// The linearization of `eom` at `point`.
pub fn linearize(
    eom: &EquationsOfMotion,
    u: &Unknowns,
    point: &Point,
) -> Result<Linearization, NotTrigonometric> {
    let known: Vec<_> = point.positions.iter().cloned().map(Some).collect();
    let rest = |a: &Atom| -> Result<Atom, NotTrigonometric> {
        let mut a = a.clone();
        for q in &eom.coordinates {
            a = subs(&a, &velocity(q), &Atom::num(0));
        }
        let c = to_circle(&a, &u.angles)?;
        Ok(simplify(&u.substitute(&c, &known)))
    };
    let qs = &eom.coordinates;
    let mut mass = Vec::new();
    let (mut d, mut s) = (Vec::new(), Vec::new());
    for (row, f) in eom.mass_matrix.iter().zip(&eom.forcing) {
        mass.push(row.iter().map(&rest).collect::<Result<Vec<_>, _>>()?);
        d.push(
            qs.iter()
                .map(|q| rest(&-diff(f, &velocity(q))))
                .collect::<Result<Vec<_>, _>>()?,
        );
        s.push(
            qs.iter()
                .map(|q| rest(&-diff(f, q)))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    Ok(Linearization {
        mass,
        damping: half(&d, 1),
        gyroscopic: half(&d, -1),
        stiffness: half(&s, 1),
        circulatory: half(&s, -1),
    })
}

/// Expanded, then over one denominator where that is shorter.
pub fn simplify(a: &Atom) -> Atom {
    let e = a.expand();
    let t = e.together();

    crate::symbolic::canonical(&if t.to_string().len() < e.to_string().len() {
        t
    } else {
        e
    })
}
