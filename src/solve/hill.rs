//! Hill operators: a block whose O(1) operator has periodic coefficients,
//! x'' − (K′ + J̃(τ)) x = g, with J̃ vanishing with a parameter p, solved as
//! x = Σⱼ pʲ xⱼ through p^K: xⱼ'' − K′ xⱼ = [pʲ] g + Σ_{l ≥ 1} [pˡ] J̃ xⱼ₋ₗ,
//! each a constant-coefficient problem; its resonant denominators are those
//! of K′ at the harmonics the products reach.

use super::PerturbationError;
use super::Resonance;
use super::fourier::Trig;
use super::hierarchy::{Block, Hierarchy, Operators};
use crate::symbolic::{Printer, Style, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore};

/// c over a common denominator, as (numerator, denominator).
fn fraction(c: &Atom) -> (Atom, Atom) {
    use symbolica::atom::AtomView;
    let c = c.together();
    let factors: Vec<AtomView<'_>> = match c.as_view() {
        AtomView::Mul(m) => m.iter().collect(),
        v => vec![v],
    };
    let (mut num, mut den) = (Atom::num(1), Atom::num(1));
    for f in factors {
        if let AtomView::Pow(pw) = f {
            let (base, e) = pw.get_base_exp();
            if let Some(r) = crate::symbolic::rational(e)
                && num_traits::Signed::is_negative(&r)
                && let Some(e) = num_traits::ToPrimitive::to_i64(&(-r).to_integer())
            {
                den *= base.to_owned().pow(Atom::num(e));
                continue;
            }
        }
        num *= f.to_owned();
    }
    (num, den)
}

/// The Taylor coefficients [pʲ] of every coefficient of `t`, j ≤ `order`.
/// A coefficient whose denominator is free of p is read off its expanded
/// numerator; otherwise Symbolica's series.
fn taylor(t: &Trig, p: &str, order: u32, coordinate: &str) -> Result<Vec<Trig>, PerturbationError> {
    use crate::derive::expansion::{EPS, laurent};
    let mut out = vec![Trig::zero(); order as usize + 1];
    for (&(n, k), c) in &t.terms {
        let (num, den) = fraction(c);
        if !symbols(&den).contains(p) {
            let list = num.expand().coefficient_list::<u8>(&[var(p)]);
            for (key, cj) in list.iter() {
                let j =
                    crate::symbolic::monomial_exponents(key, &[p.to_string()]).map_or(0, |e| e[0]);
                if j <= order {
                    let cj = (cj / &den).together();
                    if !cj.is_zero() {
                        out[j as usize].add_term(n as i64, k, cj);
                    }
                }
            }
            continue;
        }
        let terms = laurent(&subs(c, p, &var(EPS)), order as i64).map_err(|e| {
            PerturbationError::Parametric {
                coordinate: coordinate.to_string(),
                why: format!("cannot expand a coefficient in {p}: {e}"),
            }
        })?;
        for (j, cj) in terms {
            if j < 0 {
                return Err(PerturbationError::Parametric {
                    coordinate: coordinate.to_string(),
                    why: format!("a coefficient has a pole at {p} = 0"),
                });
            }
            let cj = subs(&cj, EPS, &var(p)).together();
            if !cj.is_zero() {
                out[j as usize].add_term(n as i64, k, cj);
            }
        }
    }
    Ok(out)
}

impl Hierarchy<'_> {
    /// A Hill block as a series in the parameter p through p^order.
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::needless_range_loop)] // entries of small matrices
    pub(super) fn parametric(
        &self,
        op: &Block,
        g: &[Trig],
        p: &str,
        order: u32,
        k: i64,
        bidx: usize,
        dets: &mut Operators,
        resonances: &mut Vec<Resonance>,
    ) -> Result<Vec<Trig>, PerturbationError> {
        let b = op.rows.len();
        let name = |bi: usize| self.coordinates[op.rows[bi]].as_str();
        // J̃ = Σ_{l ≥ 1} pˡ J̃ₗ: it must vanish at p = 0
        let mut jl = vec![vec![vec![Trig::zero(); b]; b]; order as usize + 1];
        for bi in 0..b {
            for bj in 0..b {
                let t = taylor(&op.periodic[bi][bj], p, order, name(bi))?;
                if !t[0].terms.is_empty() {
                    return Err(PerturbationError::Parametric {
                        coordinate: name(bi).to_string(),
                        why: format!(
                            "the periodic part of its operator does not vanish at {p} = 0: {}",
                            Printer::new(self.state.to_vec())
                                .print(&t[0].to_atom(self.time), Style::Plain)
                        ),
                    });
                }
                for (l, tl) in t.into_iter().enumerate() {
                    jl[l][bi][bj] = tl;
                }
            }
        }
        let gl: Vec<Vec<Trig>> = g
            .iter()
            .enumerate()
            .map(|(bi, t)| taylor(t, p, order, name(bi)))
            .collect::<Result<_, _>>()?;
        let constant = Block {
            rows: op.rows.clone(),
            stiffness: op.stiffness.clone(),
            periodic: vec![vec![Trig::zero(); b]; b],
        };
        let mut xs: Vec<Vec<Trig>> = Vec::new();
        for j in 0..=order as usize {
            let rhs: Vec<Trig> = (0..b)
                .map(|bi| {
                    let mut r = gl[bi][j].clone();
                    for l in 1..=j {
                        for bj in 0..b {
                            if !jl[l][bi][bj].terms.is_empty() {
                                r = r.add(&jl[l][bi][bj].mul(&xs[j - l][bj]));
                            }
                        }
                    }
                    r.together()
                })
                .collect();
            xs.push(self.harmonic(&constant, &rhs, k, bidx, dets, resonances)?);
        }
        Ok((0..b)
            .map(|bi| {
                xs.iter()
                    .enumerate()
                    .fold(Trig::zero(), |acc, (j, x)| {
                        acc.add(&x[bi].scale(&var(p).pow(Atom::num(j as i64))))
                    })
                    .together()
            })
            .collect())
    }
}
