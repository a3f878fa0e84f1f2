//! Hill operators: a block whose O(1) operator has periodic coefficients,
//! x'' − (K′ + J̃(τ)) x = g, with J̃ vanishing with a parameter p, solved as
//! x = Σⱼ pʲ xⱼ through p^K: xⱼ'' − K′ xⱼ = \[pʲ\] g + Σ_{l ≥ 1} \[pˡ\] J̃ xⱼ₋ₗ,
//! each a constant-coefficient problem; its resonant denominators are those
//! of K′ at the harmonics the products reach.

use super::PerturbationError;
use super::Resonance;
use super::fourier::Trig;
use super::hierarchy::{Block, Hierarchy, Operators};
use crate::symbolic::profile::timed;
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

/// j! as an exact number.
fn factorial(j: u32) -> Atom {
    Atom::num((1..=j as i64).product::<i64>())
}

/// The Taylor coefficients \[pʲ\] of every coefficient of `t`, j ≤ `order`.
/// A coefficient whose denominator is free of p is read off its expanded
/// numerator; otherwise Symbolica's series.
fn taylor(t: &Trig, p: &str, order: u32, coordinate: &str) -> Result<Vec<Trig>, PerturbationError> {
    use crate::derive::expansion::{EPS, laurent};
    let mut out = vec![Trig::zero(); order as usize + 1];
    let mut clock = crate::symbolic::profile::Clock::new();
    for (&(n, k), c) in &t.terms {
        let (num, den) = fraction(c);
        clock.lap("together of the coefficient");
        if !symbols(&den).contains(p) {
            // [pʲ] num = (1/j!) ∂ʲnum/∂pʲ at p = 0: linear in num's size, where
            // `coefficient_list` over a numerator of thousands of terms is not
            let mut derivative = num.expand();
            clock.lap("expanded numerator");
            for j in 0..=order {
                if derivative.is_zero() {
                    break;
                }
                let cj = subs(&derivative, p, &Atom::num(0)) / (factorial(j) * &den);
                let cj = cj.together();
                if !cj.is_zero() {
                    out[j as usize].add_term(n as i64, k, cj);
                }
                if j < order {
                    derivative = crate::symbolic::diff(&derivative, p);
                }
            }
            clock.lap("each coefficient over the denominator, together");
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
        clock.lap("series in p (p in the denominator)");
    }
    clock.report(|| format!("taylor of {coordinate}'s {} harmonics", t.terms.len()));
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
        let gl: Vec<Vec<Trig>> = timed(
            || format!("order {k}: Hill block: forcing as a series in {p}"),
            || {
                g.iter()
                    .enumerate()
                    .map(|(bi, t)| taylor(t, p, order, name(bi)))
                    .collect::<Result<_, _>>()
            },
        )?;
        let constant = Block {
            rows: op.rows.clone(),
            stiffness: op.stiffness.clone(),
            damping: op.damping.clone(),
            periodic: vec![vec![Trig::zero(); b]; b],
        };
        let mut xs: Vec<Vec<Trig>> = Vec::new();
        for j in 0..=order as usize {
            let started = crate::symbolic::profile::enabled().then(std::time::Instant::now);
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
            if let Some(t) = started {
                let terms: usize = rhs.iter().map(|r| r.terms.len()).sum();
                eprintln!(
                    "profile: order {k}: Hill block: {p}^{j} forcing ({terms} harmonics) {:.3}",
                    t.elapsed().as_secs_f64()
                );
            }
            let x = timed(
                || format!("order {k}: Hill block: {p}^{j} solve"),
                || self.harmonic(&constant, &rhs, k, bidx, dets, resonances),
            )?;
            xs.push(x);
        }
        Ok(timed(
            || format!("order {k}: Hill block: sum over {p}^j"),
            || {
                (0..b)
                    .map(|bi| {
                        xs.iter()
                            .enumerate()
                            .fold(Trig::zero(), |acc, (j, x)| {
                                acc.add(&x[bi].scale(&var(p).pow(Atom::num(j as i64))))
                            })
                            .together()
                    })
                    .collect()
            },
        ))
    }
}

impl Hierarchy<'_> {
    /// A Hill block at numeric coefficients by harmonic balance: the
    /// coefficients of cos nτ, sin nτ (n ≤ H) of every coordinate of the block
    /// such that x'' − K′x − J̃x − g has no harmonic ≤ H (a linear system,
    /// solved in f64 by LU), once with H and once with 2H harmonics; the
    /// solution with 2H, cut at H, is returned with the relative change of
    /// its coefficients from H to 2H, which must stay below 1e-12.
    pub(super) fn balance(
        &self,
        op: &Block,
        g: &[Trig],
        harmonics: u32,
        constants: &[String],
    ) -> Result<(Vec<Trig>, f64), PerturbationError> {
        // g affine in free constants Cⱼ: x = x(g|C=0) + Σ Cⱼ x(∂g/∂Cⱼ)
        let used: Vec<&String> = constants
            .iter()
            .filter(|c| {
                g.iter()
                    .any(|t| t.terms.values().any(|a| symbols(a).contains(*c)))
            })
            .collect();
        if !used.is_empty() {
            let zero: Vec<Trig> = g
                .iter()
                .map(|t| {
                    used.iter().fold(t.clone(), |t, c| {
                        super::blocks::subs_trig(&t, c, &Atom::num(0))
                    })
                })
                .collect();
            let (mut x, mut change) = self.balance(op, &zero, harmonics, &[])?;
            for c in used {
                let part: Vec<Trig> = g
                    .iter()
                    .map(|t| {
                        let mut d = Trig::zero();
                        for (&(n, k), a) in &t.terms {
                            let da = crate::symbolic::diff(a, c).together();
                            if !da.is_zero() {
                                d.add_term(n as i64, k, da);
                            }
                        }
                        d
                    })
                    .collect();
                let (xc, ch) = self.balance(op, &part, harmonics, &[])?;
                change = change.max(ch);
                for (xi, xci) in x.iter_mut().zip(&xc) {
                    *xi = xi.add(&xci.scale(&var(c))).together();
                }
            }
            return Ok((x, change));
        }
        let top_g = g
            .iter()
            .flat_map(|t| t.terms.keys().map(|k| k.0))
            .max()
            .unwrap_or(0);
        let h = harmonics.max(top_g);
        let small = self.balance_at(op, g, h)?;
        let large = self.balance_at(op, g, 2 * h)?;
        let scale = large.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        let mut change = 0.0_f64;
        let b = op.rows.len();
        let per = (2 * h + 1) as usize;
        let per2 = (4 * h + 1) as usize;
        for r in 0..b {
            for i in 0..per {
                change = change.max((small[r * per + i] - large[r * per2 + i]).abs());
            }
        }
        let change = if scale > 0.0 { change / scale } else { 0.0 };
        if change.is_nan() || change >= 1e-12 {
            return Err(PerturbationError::Parametric {
                coordinate: self.coordinates[op.rows[0]].clone(),
                why: format!(
                    "harmonic balance does not converge: the coefficients change by {change:.1e} (relative) from {h} to {} harmonics",
                    2 * h
                ),
            });
        }
        let x = (0..b)
            .map(|r| {
                let mut t = Trig::zero();
                for i in 0..per {
                    let v = large[r * per2 + i];
                    if v != 0.0 {
                        let (n, kind) = basis(i);
                        // the f64 as its shortest decimal, read as an exact rational
                        t.add_term(n as i64, kind, decimal(v));
                    }
                }
                t
            })
            .collect();
        Ok((x, change))
    }

    /// The harmonic-balance coefficients with H harmonics: per coordinate of
    /// the block, [a₀, a₁, b₁, a₂, b₂, …] of Σ aₙ cos nτ + bₙ sin nτ.
    fn balance_at(&self, op: &Block, g: &[Trig], h: u32) -> Result<Vec<f64>, PerturbationError> {
        let b = op.rows.len();
        let per = (2 * h + 1) as usize;
        let n = b * per;
        let value = |c: &Atom| -> Result<f64, PerturbationError> {
            Ok(crate::symbolic::eval(c, &std::collections::HashMap::new())?)
        };
        let index = |(m, kind): (u32, super::fourier::Kind)| -> Option<usize> {
            match kind {
                _ if m > h => None,
                super::fourier::Kind::Cos if m == 0 => Some(0),
                super::fourier::Kind::Cos => Some(2 * m as usize - 1),
                super::fourier::Kind::Sin => Some(2 * m as usize),
            }
        };
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        for c in 0..b {
            for col in 0..per {
                let (m, kind) = basis(col);
                let e = Trig::single(m as i64, kind, Atom::num(1));
                for r in 0..b {
                    // (L e)_r = δ_rc (−m²) e − K′_rc e − J̃_rc e
                    let mut le = Trig::zero();
                    if r == c {
                        le = le.add(&e.scale(&Atom::num(-(m as i64) * (m as i64))));
                    }
                    le = le.add(&e.scale(&(-op.stiffness[r][c].clone())));
                    if !op.periodic[r][c].terms.is_empty() {
                        le = le.add(&op.periodic[r][c].mul(&e).scale(&Atom::num(-1)));
                    }
                    for (&key, v) in &le.terms {
                        if let Some(i) = index(key) {
                            a[(r * per + i, c * per + col)] += value(v)?;
                        }
                    }
                }
            }
        }
        let mut rhs = nalgebra::DVector::<f64>::zeros(n);
        for (r, t) in g.iter().enumerate() {
            for (&key, v) in &t.terms {
                if let Some(i) = index(key) {
                    rhs[r * per + i] += value(v)?;
                }
            }
        }
        let x = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| PerturbationError::Parametric {
                coordinate: self.coordinates[op.rows[0]].clone(),
                why: format!(
                    "the harmonic-balance system with {h} harmonics is singular (a resonance)"
                ),
            })?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(PerturbationError::Parametric {
                coordinate: self.coordinates[op.rows[0]].clone(),
                why: format!("the harmonic-balance solution with {h} harmonics is not finite"),
            });
        }
        Ok(x.iter().copied().collect())
    }
}

/// The harmonic of basis index i: 0 → cos 0, 2m − 1 → cos mτ, 2m → sin mτ.
fn basis(i: usize) -> (u32, super::fourier::Kind) {
    use super::fourier::Kind;
    if i == 0 {
        (0, Kind::Cos)
    } else if i % 2 == 1 {
        (i.div_ceil(2) as u32, Kind::Cos)
    } else {
        ((i / 2) as u32, Kind::Sin)
    }
}

/// The exact rational a decimal (the shortest one that reads back as `v`) is.
pub fn decimal(v: f64) -> Atom {
    let e = crate::expr::parse(&format!("{v}")).expect("a finite f64 prints as a decimal");
    crate::symbolic::atom(&e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::derive::expansion::{EPS, laurent};
    use crate::solve::fourier::Kind;

    /// [pʲ] by derivatives at p = 0 against Symbolica's series of the whole
    /// coefficient, on a numerator that is a product (expanded first), whose
    /// degree in p passes the order asked for, with a term free of p.
    #[test]
    fn taylor_coefficients_by_derivatives_are_the_series_coefficients() {
        let c = crate::symbolic::parse("((1 + 2*b*x)^3*y - b^2*x^2 + 5)/(x^2 + y + 3)");
        let mut t = Trig::zero();
        t.add_term(2, Kind::Sin, c.clone());
        t.add_term(0, Kind::Cos, crate::symbolic::parse("x/(y + 1)"));
        let order = 2;
        let got = taylor(&t, "b", order, "q").unwrap();
        let want = laurent(&subs(&c, "b", &var(EPS)), order as i64).unwrap();
        assert_eq!(want.len(), 3, "{want:?}");
        for (j, w) in want {
            let w = subs(&w, EPS, &var("b"));
            let g = got[j as usize]
                .terms
                .get(&(2, Kind::Sin))
                .expect("a coefficient");
            assert!((g - &w).together().is_zero(), "b^{j}: {g} against {w}");
        }
        // the term free of b sits at b^0 alone
        assert!(got[0].terms.contains_key(&(0, Kind::Cos)));
        assert!(
            got[1..]
                .iter()
                .all(|x| !x.terms.contains_key(&(0, Kind::Cos)))
        );
        assert_eq!(got[0].terms.len(), 2);
    }
}
