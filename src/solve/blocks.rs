//! The blocks of a hierarchy: which unknowns each O(1) equation needs, and
//! the strongly connected components of that graph in dependency order; and
//! small helpers the block solver shares.

use super::fourier::{Kind, Trig};
use super::hierarchy::{Free, Hierarchy};
use super::{Monomial, PerturbationError};
use crate::symbolic::{Printer, Style, subs, symbols};
use symbolica::atom::{Atom, AtomCore};

/// The blocks: strongly connected components of the O(1) dependencies,
/// dependencies first (ties in declared order).
pub(super) fn blocks(deps: &[Vec<bool>]) -> Vec<Vec<usize>> {
    let n = deps.len();
    // reach[i][j]: i depends on j, directly or not
    let mut reach = deps.to_vec();
    for k in 0..n {
        let via = reach[k].clone();
        for row in reach.iter_mut() {
            if row[k] {
                for (r, v) in row.iter_mut().zip(&via) {
                    *r |= *v;
                }
            }
        }
    }
    let mut seen = vec![false; n];
    let mut comps: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        if seen[i] {
            continue;
        }
        let comp: Vec<usize> = (0..n)
            .filter(|&j| j == i || (reach[i][j] && reach[j][i]))
            .collect();
        comp.iter().for_each(|&j| seen[j] = true);
        comps.push(comp);
    }
    // topological: a block after every block it depends on
    let mut out: Vec<Vec<usize>> = Vec::new();
    while !comps.is_empty() {
        let pos = comps
            .iter()
            .position(|c| {
                c.iter().all(|&i| {
                    (0..n).all(|j| {
                        !deps[i][j] || c.contains(&j) || out.iter().any(|b| b.contains(&j))
                    })
                })
            })
            .expect("the condensation of a graph is acyclic");
        out.push(comps.remove(pos));
    }
    out
}

pub(super) fn printed_monomial(state: &[String], m: &Monomial, time: &str) -> String {
    let key = state
        .iter()
        .zip(&m.exponents)
        .filter(|(_, e)| **e > 0)
        .map(|(s, e)| {
            if *e == 1 {
                s.clone()
            } else {
                format!("{s}^{e}")
            }
        })
        .collect::<Vec<_>>()
        .join("*");
    let coef = Printer::new(state.to_vec()).print(&m.coefficient.to_atom(time), Style::Plain);
    format!("({coef})*{key}")
}

/// [`subs_trig`] on the coefficients that hold `from` only, the others kept
/// as they are (not brought to a common denominator again).
pub(super) fn subs_trig_where_present(t: &Trig, from: &str, to: &Atom) -> Trig {
    map_coefficients(t, |c| {
        if symbols(c).contains(from) {
            subs(c, from, to).together()
        } else {
            c.clone()
        }
    })
}

/// `from` → `to` in every coefficient, each brought to a common denominator.
pub(super) fn subs_trig(t: &Trig, from: &str, to: &Atom) -> Trig {
    map_coefficients(t, |c| subs(c, from, to).together())
}

/// `f` of every coefficient, the zeros dropped.
fn map_coefficients(t: &Trig, f: impl Fn(&Atom) -> Atom) -> Trig {
    let mut out = Trig::zero();
    for (&(n, k), c) in &t.terms {
        let c = f(c);
        if !c.is_zero() {
            out.add_term(n as i64, k, c);
        }
    }
    out
}

impl Hierarchy<'_> {
    /// A free constant of an earlier order fixed by the zero mean this
    /// block's forcing must have (a 1×1 block without restoring term).
    pub(super) fn fix_free(
        &self,
        rows: &[usize],
        g: &[Trig],
        free: &mut Vec<Free>,
    ) -> Result<Option<(String, Atom)>, PerturbationError> {
        if rows.len() != 1 {
            return Ok(None);
        }
        let Some(mean) = g[0].terms.get(&(0, Kind::Cos)) else {
            return Ok(None);
        };
        let names = symbols(mean);
        let Some(pos) = free.iter().position(|f| names.contains(&f.symbol)) else {
            return Ok(None);
        };
        let f = free.remove(pos);
        // the mean is affine in the constant: α C + β = 0
        let alpha = crate::symbolic::diff(mean, &f.symbol).together();
        let beta = subs(mean, &f.symbol, &Atom::num(0)).together();
        if alpha.is_zero() || symbols(&alpha).contains(&f.symbol) {
            return Err(PerturbationError::Secular {
                coordinate: self.coordinates[rows[0]].clone(),
                order: f.order + 1,
                n: 0,
                kind: "cos".into(),
                time: self.time.to_string(),
                coefficient: Printer::default().print(&mean.together(), Style::Plain),
            });
        }
        Ok(Some((f.symbol, (-beta / alpha).together())))
    }
}
