//! Damped harmonic operators. With the velocities in the operator,
//! x'' − C x' − K x = g, harmonic n ≥ 1 couples the cos and the sin
//! coefficients of x = a cos nτ + b sin nτ:
//!
//!   (−n² − K) a − n C b = g_c,   n C a + (−n² − K) b = g_s,
//!
//! a 2b × 2b system whose determinant is |det(−n² − K + i n C)|². For one
//! coordinate x'' + δx' + kx = g it is (k − n²)² + n²δ²: with δ ≠ 0 no
//! harmonic is exactly resonant, and the factor names how near it comes; at
//! δ = 0 it is (k − n²)², which vanishes at the resonance as before.

use super::fourier::{Kind, Trig};
use super::hierarchy::{Block, Harmonic, Hierarchy, Operators};
use super::{PerturbationError, Resonance};
use crate::derive::euler_lagrange::determinant;
use symbolica::atom::{Atom, AtomCore};

/// The 2b × 2b operator of harmonic h ≥ 1 on (cos, sin) coefficients, its
/// determinant and whether it vanishes identically.
pub(super) fn operator(op: &Block, h: u32) -> Harmonic {
    let b = op.rows.len();
    let n = Atom::num(h as i64);
    let w = Atom::num(-(h as i64) * (h as i64));
    let mut a = vec![vec![Atom::num(0); 2 * b]; 2 * b];
    for r in 0..b {
        for c in 0..b {
            let diag = if r == c { w.clone() } else { Atom::num(0) };
            let main = (diag - &op.stiffness[r][c]).expand();
            let cross = (&n * &op.damping[r][c]).expand();
            a[r][c] = main.clone();
            a[b + r][b + c] = main;
            a[r][b + c] = (-&cross).expand();
            a[b + r][c] = cross;
        }
    }
    let d = determinant(&a).expand();
    let singular = d.together().is_zero();
    (a, d, singular)
}

impl Hierarchy<'_> {
    /// Solve x'' − C x' − K′ x = g harmonic by harmonic, cos and sin together.
    pub(super) fn damped(
        &self,
        op: &Block,
        g: &[Trig],
        k: i64,
        bidx: usize,
        dets: &mut Operators,
        resonances: &mut Vec<Resonance>,
    ) -> Result<Vec<Trig>, PerturbationError> {
        let b = op.rows.len();
        let harmonics: std::collections::BTreeSet<u32> = g
            .iter()
            .flat_map(|t| t.terms.keys().map(|(h, _)| *h))
            .collect();
        let mut sol = vec![Trig::zero(); b];
        // the free constant's operator is looked up even without a mean
        self.operator_at(op, bidx, 0, dets);
        for h in harmonics {
            let harmonic = self.operator_at(op, bidx, h, dets).clone();
            let kinds: &[Kind] = if h == 0 {
                &[Kind::Cos]
            } else {
                &[Kind::Cos, Kind::Sin]
            };
            self.solve_at(op, k, h, kinds, &harmonic, g, &mut sol, resonances)?;
        }
        Ok(sol)
    }
}
