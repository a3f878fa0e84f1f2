//! Monomials of the state series, extended one order at a time.
//!
//! With the state xⱼ = Σₗ εˡ xⱼₗ(τ) known through order L, every monomial
//! Pₑ = Π xⱼ^eⱼ the forcing needs is kept as a series whose coefficients
//! through εᴸ are final (they involve only xⱼₗ with l ≤ L). Going from L − 1
//! to L adds one coefficient per monomial, by the Cauchy product with its
//! parent Pₑ = P_{e−uⱼ} · xⱼ (j the last nonzero exponent):
//!
//! \[εᴸ\] Pₑ = Σ_{i=0..L} \[εⁱ\] P_{e−uⱼ} · xⱼ,L−i,
//!
//! parents first (increasing degree). Order N of the hierarchy thus costs
//! O(N) products per monomial, instead of recomputing every power from
//! scratch at every order.

use super::fourier::Trig;
use std::collections::BTreeMap;
use symbolica::atom::Atom;

/// The monomials Pₑ of the state, coefficient by coefficient.
pub struct Powers {
    /// Exponent vectors, parents before children, with the highest level
    /// each is needed at (a parent's at least its children's).
    order: Vec<(Vec<u32>, usize)>,
    /// Pₑ: `series[e][l]` = \[εˡ\] Pₑ for l ≤ the level reached.
    series: BTreeMap<Vec<u32>, Vec<Trig>>,
}

/// Pₑ's parent e − uⱼ and j, for the last j with eⱼ > 0 (`None` for e = 0).
fn parent(e: &[u32]) -> Option<(Vec<u32>, usize)> {
    let j = e.iter().rposition(|&x| x > 0)?;
    let mut p = e.to_vec();
    p[j] -= 1;
    Some((p, j))
}

impl Powers {
    /// The monomials `needed` (exponent vectors over the state, each with
    /// the highest level it is needed at) and every parent on their chains;
    /// no coefficient computed yet.
    pub fn new<'a>(needed: impl IntoIterator<Item = (&'a Vec<u32>, usize)>) -> Powers {
        let mut top: BTreeMap<Vec<u32>, usize> = BTreeMap::new();
        for (e, level) in needed {
            let mut e = e.clone();
            loop {
                let p = parent(&e);
                let t = top.entry(e).or_insert(level);
                *t = (*t).max(level);
                match p {
                    Some((p, _)) => e = p,
                    None => break,
                }
            }
        }
        let series = top.keys().map(|e| (e.clone(), Vec::new())).collect();
        let mut order: Vec<(Vec<u32>, usize)> = top.into_iter().collect();
        order.sort_by_key(|(e, _)| e.iter().sum::<u32>());
        Powers { order, series }
    }

    /// Compute \[εᴸ\] Pₑ, L = `level`, for every monomial needed at level L
    /// that lacks it, from the state series `state` (known through order L);
    /// levels below must be done.
    pub fn extend(&mut self, state: &[Vec<Trig>], level: usize) {
        for (e, top) in &self.order {
            if level > *top || self.series[e].len() > level {
                continue;
            }
            let c = match parent(e) {
                None => {
                    if level == 0 {
                        Trig::constant(Atom::num(1))
                    } else {
                        Trig::zero()
                    }
                }
                // Pᵤⱼ = xⱼ
                Some((p, j)) if p.iter().all(|&x| x == 0) => {
                    state[j].get(level).cloned().unwrap_or_default()
                }
                Some((p, j)) => {
                    let ps = &self.series[&p];
                    let x = &state[j];
                    let mut sum = Trig::zero();
                    for (i, pc) in ps.iter().enumerate().take(level + 1) {
                        let Some(xc) = x.get(level - i) else {
                            continue;
                        };
                        if pc.terms.is_empty() || xc.terms.is_empty() {
                            continue;
                        }
                        sum = sum.add(&pc.mul(xc));
                    }
                    sum.together()
                }
            };
            let s = self.series.get_mut(e).expect("every monomial has a series");
            debug_assert_eq!(s.len(), level);
            s.push(c);
        }
    }

    /// These powers for the monomials `needed` (each at least as high as
    /// here: a hierarchy one order further), the coefficients computed so
    /// far kept and the missing ones through level `reached` computed.
    pub fn widen<'a>(
        self,
        needed: impl IntoIterator<Item = (&'a Vec<u32>, usize)>,
        state: &[Vec<Trig>],
        reached: i64,
    ) -> Powers {
        let mut wider = Powers::new(needed);
        for (e, s) in self.series {
            if let Some(w) = wider.series.get_mut(&e) {
                *w = s;
            }
        }
        for level in 0..=reached {
            wider.extend(state, level as usize);
        }
        wider
    }

    /// Substitute `symbol` → `value` in every coefficient computed so far.
    pub fn substitute(&mut self, symbol: &str, value: &Atom) {
        for t in self.series.values_mut().flatten() {
            *t = super::blocks::subs_trig_where_present(t, symbol, value);
        }
    }

    /// \[εˡ\] Pₑ (computed levels only).
    pub fn coefficient(&self, e: &[u32], l: usize) -> &Trig {
        &self.series[e][l]
    }
}
