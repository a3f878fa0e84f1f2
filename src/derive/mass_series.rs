//! Series first, for coupled systems: the scaled mass-matrix form
//! M̃(Q, τ; μ) Q'' = f̃(Q, Q', τ; μ) is expanded in ε = 1/μ entry by entry,
//! each row shifted so that its lowest order in M̃ is ε⁰, M̃ = Σₖ εᵏ Mₖ,
//! f̃ = Σₖ εᵏ fₖ, and the series Q'' = Σₖ εᵏ aₖ is solved order by order,
//!
//! aₖ = M₀⁻¹ (fₖ − Σ_{j ≥ 1} Mⱼ aₖ₋ⱼ),
//!
//! so that only M₀ is ever inverted (by its adjugate) and the exact
//! accelerations M̃⁻¹ f̃ are never expanded. Where M₀ is singular the caller
//! takes the exact route.

use super::euler_lagrange::{EquationsOfMotion, cramer_numerators, determinant, sample_point};
use super::expansion::{
    EPS, ExpansionError, MAX_ORDER, ScaledSystem, SeriesSystem, laurent, normal_form,
    scaled_mass_matrix_form,
};
use crate::model::Model;
use crate::symbolic::{dynamic_symbols, eval, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore};

/// The coefficients εᵏ of `e` (μ → 1/ε) for k ≤ `order`, as a map k → coefficient.
fn coefficients(
    e: &Atom,
    mu: &str,
    order: i64,
    fail: &dyn Fn(super::expansion::LaurentError) -> ExpansionError,
) -> Result<Vec<(i64, Atom)>, ExpansionError> {
    let inv = Atom::num(1) / var(EPS);
    let terms = laurent(&subs(e, mu, &inv), order).map_err(fail)?;
    Ok(terms.into_iter().filter(|(_, c)| !c.is_zero()).collect())
}

fn at(terms: &[(i64, Atom)], k: i64) -> Atom {
    terms
        .iter()
        .find(|(j, _)| *j == k)
        .map_or_else(|| Atom::num(0), |(_, c)| c.clone())
}

/// The series of `sys` through `order` (orders above `truncate` dropped) by
/// the mass-matrix route; `Ok(None)` when M₀ is singular at sample points.
pub fn expand_mass_form(
    eom: &EquationsOfMotion,
    model: &Model,
    sys: &ScaledSystem,
    order: i64,
    truncate: Option<i64>,
    file: &str,
) -> Result<Option<SeriesSystem>, ExpansionError> {
    let n = sys.coordinates.len();
    let mu = &sys.large_parameter;
    let (m, f) = scaled_mass_matrix_form(eom, model)?;
    let fail_for = |i: usize| {
        let q = sys.coordinates[i].clone();
        move |source| ExpansionError::Series {
            file: file.to_string(),
            coordinate: q.clone(),
            mu: mu.clone(),
            source,
        }
    };
    // the lowest order of each row of M̃
    let mut shift = vec![0i64; n];
    for (i, row) in m.iter().enumerate() {
        let fail = fail_for(i);
        let mut lowest = None;
        let mut probe = 0;
        while lowest.is_none() && probe <= MAX_ORDER {
            for e in row {
                if let Some((k, _)) = coefficients(e, mu, probe, &fail)?.first() {
                    lowest = Some(lowest.map_or(*k, |l: i64| l.min(*k)));
                }
            }
            probe += 4;
        }
        let Some(r) = lowest else {
            return Ok(None);
        };
        shift[i] = r;
    }
    // f'ᵢ = ε^(−rᵢ) fᵢ through `order`, and the lowest order of the solution
    let mut fs = Vec::with_capacity(n);
    for (i, e) in f.iter().enumerate() {
        let terms = coefficients(e, mu, order + shift[i], &fail_for(i))?;
        fs.push(
            terms
                .into_iter()
                .map(|(k, c)| (k - shift[i], c))
                .collect::<Vec<_>>(),
        );
    }
    let kmin = fs
        .iter()
        .filter_map(|t| t.first().map(|x| x.0))
        .min()
        .unwrap_or(0)
        .min(0);
    // M'ᵢⱼ = ε^(−rᵢ) M̃ᵢⱼ through order − kmin
    let mut ms: Vec<Vec<Vec<(i64, Atom)>>> = Vec::with_capacity(n);
    for (i, row) in m.iter().enumerate() {
        let mut out = Vec::with_capacity(n);
        for e in row {
            let terms = coefficients(e, mu, shift[i] + order - kmin, &fail_for(i))?;
            out.push(terms.into_iter().map(|(k, c)| (k - shift[i], c)).collect());
        }
        ms.push(out);
    }
    let m0: Vec<Vec<Atom>> = ms
        .iter()
        .map(|row| row.iter().map(|t| at(t, 0)).collect())
        .collect();
    let det = determinant(&m0);
    let names = symbols(&det);
    let singular = (0..3).all(|seed| {
        let env = sample_point(names.iter().cloned(), &sys.parameters, seed);
        eval(&det, &env).map_or(true, |x| x.abs() < 1e-12 || !x.is_finite())
    });
    if singular {
        return Ok(None);
    }
    // adjugate: column j solves M₀ x = eⱼ (times det)
    let adjugate: Vec<Vec<Atom>> = (0..n)
        .map(|j| {
            let unit: Vec<Atom> = (0..n)
                .map(|r| Atom::num(i64::from(r == j)))
                .collect();
            cramer_numerators(&m0, &unit)
        })
        .collect();
    let dynamic = dynamic_symbols(&sys.coordinates);
    let keep = truncate.map_or(order, |t| t.min(order));
    let mut solved: Vec<Vec<Atom>> = Vec::new(); // solved[k − kmin][i]
    for k in kmin..=order {
        let rhs: Vec<Atom> = (0..n)
            .map(|i| {
                let mut r = at(&fs[i], k);
                for (step, a) in solved.iter().enumerate() {
                    let j = k - (kmin + step as i64);
                    if j < 1 {
                        continue;
                    }
                    for (c, ac) in a.iter().enumerate() {
                        let mij = at(&ms[i][c], j);
                        if !mij.is_zero() && !ac.is_zero() {
                            r = r - mij * ac;
                        }
                    }
                }
                r.expand()
            })
            .collect();
        let a: Vec<Atom> = (0..n)
            .map(|i| {
                let num = (0..n).fold(Atom::num(0), |s, j| s + &adjugate[j][i] * &rhs[j]);
                normal_form(&(num / &det), &dynamic)
            })
            .collect();
        solved.push(a);
    }
    let series = (0..n)
        .map(|i| {
            solved
                .iter()
                .enumerate()
                .map(|(step, a)| (kmin + step as i64, a[i].clone()))
                .filter(|(k, c)| *k <= keep && !c.is_zero())
                .collect()
        })
        .collect();
    Ok(Some(SeriesSystem {
        system: sys.clone(),
        order,
        series,
    }))
}
