//! Blocks with constant coefficients, solved harmonic by harmonic: x'' − K′x = g
//! has at harmonic n the operator −n² − K′ (cos and sin apart), its
//! determinant the resonant denominator Dₙ.
//!
//! Damped operators: with the velocities in the operator,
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
use crate::derive::euler_lagrange::{cramer_numerators, determinant};
use crate::symbolic::{Printer, Style, symbols};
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
    /// Solve x'' − C x' − K′x = g harmonic by harmonic (no periodic part):
    /// cos and sin apart, or together where the velocities enter (C ≠ 0).
    pub(super) fn harmonic(
        &self,
        op: &Block,
        g: &[Trig],
        k: i64,
        bidx: usize,
        dets: &mut Operators,
        resonances: &mut Vec<Resonance>,
    ) -> Result<Vec<Trig>, PerturbationError> {
        let b = op.rows.len();
        let harmonics: std::collections::BTreeSet<(u32, Kind)> =
            g.iter().flat_map(|t| t.terms.keys().copied()).collect();
        // the kinds solved together at each harmonic, in order
        let mut groups: Vec<(u32, &[Kind])> = Vec::new();
        for (h, kind) in harmonics {
            if h > 0 && op.is_damped() {
                if groups.last().is_none_or(|l| l.0 != h) {
                    groups.push((h, &[Kind::Cos, Kind::Sin]));
                }
            } else {
                groups.push((
                    h,
                    if kind == Kind::Cos {
                        &[Kind::Cos]
                    } else {
                        &[Kind::Sin]
                    },
                ));
            }
        }
        let mut sol = vec![Trig::zero(); b];
        // the free constant's operator is looked up even without a mean
        self.operator_at(op, bidx, 0, dets);
        for (h, kinds) in groups {
            let harmonic = self.operator_at(op, bidx, h, dets).clone();
            self.solve_at(op, k, h, kinds, &harmonic, g, &mut sol, resonances)?;
        }
        Ok(sol)
    }

    /// Harmonic h of kinds `kinds` (cos, or cos and sin together) from its
    /// operator: the coefficients into `sol`, the denominator into
    /// `resonances`; where the operator is singular a forcing is secular.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve_at(
        &self,
        op: &Block,
        k: i64,
        h: u32,
        kinds: &[Kind],
        (a, d, singular): &Harmonic,
        g: &[Trig],
        sol: &mut [Trig],
        resonances: &mut Vec<Resonance>,
    ) -> Result<(), PerturbationError> {
        let b = op.rows.len();
        let rhs: Vec<Atom> = kinds
            .iter()
            .flat_map(|kind| {
                g.iter().map(move |t| {
                    t.terms
                        .get(&(h, *kind))
                        .cloned()
                        .unwrap_or_else(|| Atom::num(0))
                })
            })
            .collect();
        if *singular {
            if let Some((i, c)) = rhs
                .iter()
                .enumerate()
                .find(|(_, c)| !c.together().is_zero())
            {
                return Err(PerturbationError::Secular {
                    coordinate: self.coordinates[op.rows[i % b]].clone(),
                    order: k,
                    n: h,
                    kind: kinds[i / b].name().into(),
                    time: self.time.to_string(),
                    coefficient: Printer::default().print(&c.together(), Style::Plain),
                });
            }
            return Ok(());
        }
        let mut forced = false;
        for (idx, num) in cramer_numerators(a, &rhs).into_iter().enumerate() {
            let c = (num / d).together();
            // cos and sin together (several parameters): the signs of numerator
            // and denominator canonical, whatever order the process made them in
            let c = if kinds.len() > 1 {
                crate::symbolic::canonical(&c)
            } else {
                c
            };
            if !c.is_zero() {
                forced = true;
                sol[idx % b].add_term(h as i64, kinds[idx / b], c);
            }
        }
        if forced
            && !symbols(d).is_empty()
            && !resonances
                .iter()
                .any(|r| r.harmonic == h && r.denominator == *d)
        {
            resonances.push(Resonance {
                factored: d.factor(),
                denominator: d.clone(),
                harmonic: h,
                order: k,
            });
        }
        Ok(())
    }

    /// −h² − K′ of a block, its determinant and whether it vanishes (cached);
    /// with damping and h > 0 the 2b × 2b operator on (cos, sin) coefficients.
    pub(super) fn operator_at<'d>(
        &self,
        op: &Block,
        bidx: usize,
        h: u32,
        dets: &'d mut Operators,
    ) -> &'d Harmonic {
        dets.entry((bidx, h)).or_insert_with(|| {
            let b = op.rows.len();
            let w = Atom::num(-(h as i64) * (h as i64));
            if h > 0 && op.is_damped() {
                return operator(op, h);
            }
            let a: Vec<Vec<Atom>> = (0..b)
                .map(|r| {
                    (0..b)
                        .map(|c| {
                            let diag = if r == c { w.clone() } else { Atom::num(0) };
                            (diag - &op.stiffness[r][c]).expand()
                        })
                        .collect()
                })
                .collect();
            let d = determinant(&a);
            let singular = d.together().is_zero();
            (a, d, singular)
        })
    }
}
