//! Series first, for coupled systems: the scaled mass-matrix form
//! M̃(Q, τ; μ) Q'' = f̃(Q, Q', τ; μ) is expanded in ε = 1/μ entry by entry and
//! the series of Q'' solved order by order, so that the exact accelerations
//! M̃⁻¹ f̃ are never expanded and only one matrix is ever inverted.
//!
//! Coordinates of different sizes make the leading matrix singular (one
//! acceleration of order μ, another of order 1), so the unknowns and the rows
//! are balanced first: Q''ⱼ = ε^σⱼ bⱼ and row i divided by ε^ρᵢ with
//! ρᵢ = minⱼ (oᵢⱼ + σⱼ), oᵢⱼ the lowest order of M̃ᵢⱼ, choosing the smallest
//! shifts σ whose leading matrix N₀ is nonsingular. With N = Σₖ εᵏ Nₖ and
//! g = Σₖ εᵏ gₖ the balanced matrix and right-hand side,
//!
//! bₖ = N₀⁻¹ (gₖ − Σ_{j ≥ 1} Nⱼ bₖ₋ⱼ),   N₀⁻¹ = adj N₀ / det N₀.
//!
//! Where no shifts in −3..=3 balance M̃ the caller takes the exact route.

use super::euler_lagrange::{cramer_numerators, determinant, vanishes_at_samples};
use super::expansion::{EPS, ExpansionError, MAX_ORDER, SeriesSystem, laurent, normal_form};
use super::scaling::ScaledSystem;
use crate::symbolic::{dynamic_symbols, subs, var};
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

/// Why the mass-matrix route does not apply: no shifts balance M̃.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unbalanced {
    /// The lowest power of 1/μ of every nonzero entry, as `[qᵢ,qⱼ] μ^-k`.
    pub lowest: Vec<String>,
}

impl std::fmt::Display for Unbalanced {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no shifts in -3..=3 of the unknowns' orders make the leading matrix of the scaled mass matrix nonsingular (lowest orders of its entries: {}), so the series come from the exact accelerations",
            self.lowest.join(", ")
        )
    }
}

/// The series of `sys` through `order` (orders above `truncate` dropped) by
/// the mass-matrix route; `Ok(Err(_))` when no shifts make the leading matrix
/// nonsingular at sample points (the entries' lowest orders named), or `sys`
/// has no mass form.
pub fn expand_mass_form(
    sys: &ScaledSystem,
    order: i64,
    truncate: Option<i64>,
    file: &str,
) -> Result<Result<SeriesSystem, Unbalanced>, ExpansionError> {
    let n = sys.coordinates.len();
    let mu = &sys.large_parameter;
    let Some(form) = &sys.mass_form else {
        return Ok(Err(Unbalanced { lowest: Vec::new() }));
    };
    let (m, f) = (&form.mass_matrix, &form.forcing);
    let fail_for = |i: usize| -> Failure<'_> {
        let q = sys.coordinates[i].clone();
        Box::new(move |source| ExpansionError::Series {
            file: file.to_string(),
            coordinate: q.clone(),
            mu: mu.clone(),
            source,
        })
    };
    // the lowest order oᵢⱼ of every entry of M̃ (None: the entry is zero)
    let mut lowest = vec![vec![None; n]; n];
    for (i, row) in m.iter().enumerate() {
        let fail = fail_for(i);
        for (j, e) in row.iter().enumerate() {
            if e.is_zero() {
                continue;
            }
            let mut probe = 0;
            while lowest[i][j].is_none() && probe <= MAX_ORDER {
                lowest[i][j] = coefficients(e, mu, probe, &fail)?.first().map(|x| x.0);
                probe += 4;
            }
        }
    }
    // Q''ⱼ = ε^σⱼ bⱼ and row i divided by ε^ρᵢ, ρᵢ = minⱼ (oᵢⱼ + σⱼ): the first
    // σ (smallest shifts first) whose leading matrix N₀ is nonsingular
    let Some((sigma, rho, n0, det)) = balance(m, &lowest, mu, sys, &fail_for)? else {
        let q = &sys.coordinates;
        let lowest = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter_map(|(i, j)| lowest[i][j].map(|o| format!("[{},{}] {mu}^{}", q[i], q[j], -o)))
            .collect();
        return Ok(Err(Unbalanced { lowest }));
    };
    let smin = *sigma.iter().min().unwrap_or(&0);
    let top = order - smin; // bⱼ is needed through order − σⱼ ≤ top
    // gᵢ = ε^(−ρᵢ) f̃ᵢ through `top`, and the lowest order of b
    let mut gs = Vec::with_capacity(n);
    for (i, e) in f.iter().enumerate() {
        let terms = coefficients(e, mu, top + rho[i], &fail_for(i))?;
        gs.push(
            terms
                .into_iter()
                .map(|(k, c)| (k - rho[i], c))
                .collect::<Vec<_>>(),
        );
    }
    let kmin = gs
        .iter()
        .filter_map(|t| t.first().map(|x| x.0))
        .min()
        .unwrap_or(0)
        .min(0);
    // Nᵢⱼ = ε^(σⱼ − ρᵢ) M̃ᵢⱼ through top − kmin
    let mut ns: Vec<Vec<Vec<(i64, Atom)>>> = Vec::with_capacity(n);
    for (i, row) in m.iter().enumerate() {
        let mut out = Vec::with_capacity(n);
        for (j, e) in row.iter().enumerate() {
            let shift = sigma[j] - rho[i];
            let terms = coefficients(e, mu, top - kmin - shift, &fail_for(i))?;
            out.push(terms.into_iter().map(|(k, c)| (k + shift, c)).collect());
        }
        ns.push(out);
    }
    // adjugate: column j solves N₀ x = eⱼ (times det)
    let adjugate: Vec<Vec<Atom>> = (0..n)
        .map(|j| {
            let unit: Vec<Atom> = (0..n).map(|r| Atom::num(i64::from(r == j))).collect();
            cramer_numerators(&n0, &unit)
        })
        .collect();
    let dynamic = dynamic_symbols(&sys.coordinates);
    let keep = truncate.map_or(order, |t| t.min(order));
    let mut solved: Vec<Vec<Atom>> = Vec::new(); // solved[k − kmin][j] = b_{j,k}
    for k in kmin..=top {
        let rhs: Vec<Atom> = (0..n)
            .map(|i| {
                let mut r = at(&gs[i], k);
                for (step, b) in solved.iter().enumerate() {
                    let j = k - (kmin + step as i64);
                    for (c, bc) in b.iter().enumerate() {
                        let nij = at(&ns[i][c], j);
                        if !nij.is_zero() && !bc.is_zero() {
                            r -= nij * bc;
                        }
                    }
                }
                r.expand()
            })
            .collect();
        let b: Vec<Atom> = (0..n)
            .map(|i| {
                let num = (0..n).fold(Atom::num(0), |s, j| s + &adjugate[j][i] * &rhs[j]);
                normal_form(&(num / &det), &dynamic)
            })
            .collect();
        solved.push(b);
    }
    // aⱼ,ₖ = bⱼ,ₖ₋σⱼ
    let series = (0..n)
        .map(|j| {
            solved
                .iter()
                .enumerate()
                .map(|(step, b)| (kmin + step as i64 + sigma[j], b[j].clone()))
                .filter(|(k, c)| *k <= keep && !c.is_zero())
                .collect()
        })
        .collect();
    Ok(Ok(SeriesSystem {
        system: sys.clone(),
        order,
        series,
        note: None,
    }))
}

/// How a failed expansion of row i is reported.
type Failure<'a> = Box<dyn Fn(super::expansion::LaurentError) -> ExpansionError + 'a>;

type Balanced = (Vec<i64>, Vec<i64>, Vec<Vec<Atom>>, Atom);

/// Column shifts σ and row shifts ρ that make the leading matrix N₀ of
/// ε^(σⱼ − ρᵢ) M̃ᵢⱼ nonsingular (checked at sample points), smallest |σ| first;
/// with N₀ and its determinant. `None`: no shifts in −3..=3 do.
fn balance<'a>(
    m: &[Vec<Atom>],
    lowest: &[Vec<Option<i64>>],
    mu: &str,
    sys: &ScaledSystem,
    fail_for: &dyn Fn(usize) -> Failure<'a>,
) -> Result<Option<Balanced>, ExpansionError> {
    let n = m.len();
    let mut candidates: Vec<Vec<i64>> = vec![vec![0]];
    for _ in 1..n {
        candidates = candidates
            .into_iter()
            .flat_map(|c| {
                (-3..=3).map(move |s| {
                    let mut c = c.clone();
                    c.push(s);
                    c
                })
            })
            .collect();
    }
    candidates.sort_by_key(|c| (c.iter().map(|s| s.abs()).sum::<i64>(), c.clone()));
    for sigma in candidates {
        let rho: Vec<i64> = (0..n)
            .map(|i| {
                (0..n)
                    .filter_map(|j| lowest[i][j].map(|o| o + sigma[j]))
                    .min()
                    .unwrap_or(0)
            })
            .collect();
        let leading = |i: usize, j: usize| lowest[i][j].is_some_and(|o| o + sigma[j] == rho[i]);
        // structurally nonsingular: some permutation of leading entries
        if !permutation_exists(n, &leading) {
            continue;
        }
        let mut n0 = vec![vec![Atom::num(0); n]; n];
        for i in 0..n {
            for j in 0..n {
                if leading(i, j) {
                    let o = lowest[i][j].unwrap_or(0);
                    n0[i][j] = at(&coefficients(&m[i][j], mu, o, &*fail_for(i))?, o);
                }
            }
        }
        let det = determinant(&n0);
        if !vanishes_at_samples(&det, &sys.parameters) {
            return Ok(Some((sigma, rho, n0, det)));
        }
    }
    Ok(None)
}

fn permutation_exists(n: usize, ok: &dyn Fn(usize, usize) -> bool) -> bool {
    fn go(i: usize, n: usize, used: &mut Vec<bool>, ok: &dyn Fn(usize, usize) -> bool) -> bool {
        if i == n {
            return true;
        }
        for j in 0..n {
            if !used[j] && ok(i, j) {
                used[j] = true;
                if go(i + 1, n, used, ok) {
                    return true;
                }
                used[j] = false;
            }
        }
        false
    }
    go(0, n, &mut vec![false; n], ok)
}
