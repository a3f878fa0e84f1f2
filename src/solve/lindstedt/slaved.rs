//! The coordinates that follow the oscillation: with θ = ωτ their order-k
//! equations are ω₀² x'' − ω₀ C x' − K x = rₖ(θ), i.e. x'' − C′x' − K′x = rₖ/ω₀²
//! with C′ = C/ω₀, K′ = K/ω₀², solved harmonic by harmonic as the
//! constant-coefficient blocks of the hierarchy are. Dₙ = det(−n² − K′ + i n C′)
//! vanishing at every parameter value is an internal resonance (an O(1)
//! frequency n ω₀); where it depends on the parameters it is a resonant
//! denominator.

use crate::derive::euler_lagrange::{cramer_numerators, determinant};
use crate::derive::expansion::QuasiLinear;
use crate::solve::fourier::{Kind, Trig};
use crate::solve::hierarchy::Block;
use crate::solve::{PerturbationError, Resonance};
use crate::symbolic::{Printer, Style, symbols};
use symbolica::atom::{Atom, AtomCore};

/// The slaved block and the denominators met so far.
pub(super) struct Slaved {
    oscillator: String,
    names: Vec<String>,
    block: Block,
    w0: Atom,
    w02: Atom,
    /// Every parameter-dependent Dₙ that divides a coefficient.
    pub(super) resonances: Vec<Resonance>,
}

impl Slaved {
    /// The block of every coordinate but `p`.
    pub(super) fn new(
        sys: &crate::derive::scaling::ScaledSystem,
        quasi: &QuasiLinear,
        p: usize,
        w0: &Atom,
    ) -> Slaved {
        let rows: Vec<usize> = (0..sys.coordinates.len()).filter(|&j| j != p).collect();
        let w02 = (w0 * w0).expand();
        let scaled = |m: &[Vec<Atom>], by: &Atom| -> Vec<Vec<Atom>> {
            rows.iter()
                .map(|&i| rows.iter().map(|&j| (&m[i][j] / by).together()).collect())
                .collect()
        };
        let block = Block {
            stiffness: scaled(&quasi.stiffness, &w02),
            damping: scaled(&quasi.damping, w0),
            periodic: Vec::new(),
            rows,
        };
        Slaved {
            oscillator: sys.coordinates[p].clone(),
            names: sys.coordinates.clone(),
            block,
            w0: w0.clone(),
            w02,
            resonances: Vec::new(),
        }
    }

    /// The slaved coordinates' order k from the forcing r (all coordinates;
    /// the oscillator's entry is ignored and returned zero).
    pub(super) fn solve(&mut self, r: &[Trig], k: i64) -> Result<Vec<Trig>, PerturbationError> {
        let mut out = vec![Trig::zero(); self.names.len()];
        let rows = self.block.rows.clone();
        let g: Vec<Trig> = rows
            .iter()
            .map(|&i| r[i].scale(&(Atom::num(1) / &self.w02)))
            .collect();
        let mut harmonics: Vec<u32> = g
            .iter()
            .flat_map(|t| t.terms.keys().map(|(h, _)| *h))
            .collect();
        harmonics.sort_unstable();
        harmonics.dedup();
        for h in harmonics {
            let groups: Vec<&[Kind]> = if h > 0 && self.block.is_damped() {
                vec![&[Kind::Cos, Kind::Sin]]
            } else {
                vec![&[Kind::Cos], &[Kind::Sin]]
            };
            for kinds in groups {
                let rhs: Vec<Atom> = kinds
                    .iter()
                    .flat_map(|kind| {
                        g.iter().map(move |t| {
                            t.terms
                                .get(&(h, *kind))
                                .map(|c| c.together())
                                .unwrap_or_else(|| Atom::num(0))
                        })
                    })
                    .collect();
                if rhs.iter().all(|c| c.is_zero()) {
                    continue;
                }
                let (a, d) = self.operator(h, kinds.len() > 1);
                if d.together().is_zero() {
                    let i = rhs.iter().position(|c| !c.is_zero()).unwrap_or(0) % rows.len();
                    return Err(PerturbationError::InternalResonance {
                        oscillator: self.oscillator.clone(),
                        coordinate: self.names[rows[i]].clone(),
                        n: h,
                        order: k,
                        frequency: Printer::default()
                            .print(&(Atom::num(h as i64) * &self.w0).together(), Style::Plain),
                    });
                }
                let b = rows.len();
                for (idx, num) in cramer_numerators(&a, &rhs).into_iter().enumerate() {
                    let c = crate::symbolic::canonical(&(num / &d).together());
                    if !c.is_zero() {
                        out[rows[idx % b]].add_term(h as i64, kinds[idx / b], c);
                    }
                }
                if !symbols(&d).is_empty()
                    && !self
                        .resonances
                        .iter()
                        .any(|r| r.harmonic == h && r.denominator == d)
                {
                    self.resonances.push(Resonance {
                        factored: d.factor(),
                        denominator: d,
                        harmonic: h,
                        order: k,
                    });
                }
            }
        }
        Ok(out)
    }

    /// −h² − K′ (one kind), or the 2b × 2b operator on (cos, sin) with damping.
    fn operator(&self, h: u32, together: bool) -> (Vec<Vec<Atom>>, Atom) {
        if together {
            let (a, d, _) = crate::solve::harmonics::operator(&self.block, h);
            return (a, d);
        }
        let b = self.block.rows.len();
        let w = Atom::num(-(h as i64) * (h as i64));
        let a: Vec<Vec<Atom>> = (0..b)
            .map(|r| {
                (0..b)
                    .map(|c| {
                        let diag = if r == c { w.clone() } else { Atom::num(0) };
                        (diag - &self.block.stiffness[r][c]).expand()
                    })
                    .collect()
            })
            .collect();
        let d = determinant(&a).expand();
        (a, d)
    }
}
