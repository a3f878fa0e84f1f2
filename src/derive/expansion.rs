//! The series in 1/μ of the scaled accelerations: μ → 1/ε and each is
//! expanded in ε, qᵢ'' = Σₖ μ⁻ᵏ aᵢₖ(q, q', τ) with exact rational
//! coefficients; and the quasilinear form of the series.

use crate::derive::euler_lagrange::sample_point;
use crate::derive::scaling::ScaledSystem;
use crate::model::ModelError;
use crate::symbolic::names::velocity;
use crate::symbolic::{diff, subs, symbols, var};
use std::collections::BTreeSet;
use symbolica::atom::{Atom, AtomCore};

/// Errors of the scaling and expansion stage.
#[derive(Clone, Debug, thiserror::Error)]
pub enum ExpansionError {
    /// The scaling is not affine, has a cycle, or leaves a physical symbol behind.
    #[error("{0}")]
    Scaling(ModelError),
    /// Symbolica could not expand an acceleration.
    #[error("{file}: cannot expand the acceleration of '{coordinate}' in 1/{mu}: {source}")]
    Series {
        /// Model file.
        file: String,
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// Large parameter.
        mu: String,
        /// Why.
        source: LaurentError,
    },
    /// The requested order is out of range.
    #[error("order {order} is out of range (0..={max})")]
    Order {
        /// The order asked for.
        order: i64,
        /// Largest supported.
        max: i64,
    },
}

/// Why a Laurent series in ε = 1/μ could not be formed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LaurentError {
    /// Symbolica's series expansion failed (its message).
    #[error("{0}")]
    Symbolica(String),
    /// The expression has a pole in ε of order above [`MAX_ORDER`].
    #[error("the series has a pole of order above {max}")]
    Pole {
        /// The largest order looked for.
        max: i64,
    },
}

/// Largest order accepted by [`expand`].
pub use crate::model::MAX_ORDER;

/// The series qᵢ'' = Σₖ μ⁻ᵏ aᵢₖ.
#[derive(Clone, Debug)]
pub struct SeriesSystem {
    /// The scaled system it expands.
    pub system: ScaledSystem,
    /// Highest order kept.
    pub order: i64,
    /// Per coordinate: (k, aᵢₖ) for increasing k, zero coefficients omitted.
    pub series: Vec<Vec<(i64, Atom)>>,
    /// Why a coupled system's series came from the exact accelerations
    /// instead of its mass-matrix form (`None`: the usual route).
    pub note: Option<String>,
}

/// Internal symbol for ε = 1/μ.
pub const EPS: &str = "pendula_eps";

/// Expand the scaled accelerations in powers of 1/μ through order `order`
/// (orders above `truncate` dropped).
pub fn expand(
    sys: &ScaledSystem,
    order: i64,
    truncate: Option<i64>,
    file: &str,
) -> Result<SeriesSystem, ExpansionError> {
    if !(0..=MAX_ORDER).contains(&order) {
        return Err(ExpansionError::Order {
            order,
            max: MAX_ORDER,
        });
    }
    let eps = var(EPS);
    let inv = Atom::num(1) / &eps;
    let keep = truncate.map_or(order, |t| t.min(order));
    let dynamic = crate::symbolic::dynamic_symbols(&sys.coordinates);
    let series = sys
        .accelerations
        .iter()
        .zip(&sys.coordinates)
        .map(|(a, q)| {
            let e = subs(a, &sys.large_parameter, &inv);
            let terms = laurent(&e, order).map_err(|source| ExpansionError::Series {
                file: file.to_string(),
                coordinate: q.clone(),
                mu: sys.large_parameter.clone(),
                source,
            })?;
            Ok(terms
                .into_iter()
                .filter(|(k, c)| *k <= keep && !c.is_zero())
                .map(|(k, c)| (k, normal_form(&c, &dynamic)))
                .collect())
        })
        .collect::<Result<_, ExpansionError>>()?;
    Ok(SeriesSystem {
        system: sys.clone(),
        order,
        series,
        note: None,
    })
}

/// Coefficients of εᵏ, k ≤ `order`, of the Laurent series of `e` around ε = 0.
pub fn laurent(e: &Atom, order: i64) -> Result<Vec<(i64, Atom)>, LaurentError> {
    let eps = var(EPS);
    let s = e
        .series(crate::symbolic::sym(EPS), Atom::num(0), order)
        .map_err(|e| LaurentError::Symbolica(format!("{e:?}")))?;
    let poly = s.to_atom().expand();
    // `coefficient_list` knows non-negative powers only: shift by εˢ.
    for shift in 0..=MAX_ORDER {
        let shifted = (&poly * eps.clone().pow(Atom::num(shift))).expand();
        let list = shifted.coefficient_list::<u8>(std::slice::from_ref(&eps));
        if list.iter().any(|(_, c)| symbols(c).contains(EPS)) {
            continue;
        }
        let mut out: Vec<(i64, Atom)> = list
            .iter()
            .map(|(k, c)| (power_of(k) - shift, c.expand()))
            .filter(|(k, _)| *k <= order)
            .collect();
        out.sort_by_key(|x| x.0);
        return Ok(out);
    }
    Err(LaurentError::Pole { max: MAX_ORDER })
}

/// The exponent of ε in a key of `coefficient_list` (`1`, `ε`, `ε^k`).
fn power_of(k: &Atom) -> i64 {
    crate::symbolic::monomial_exponents(k, &[EPS.to_string()]).map_or(0, |e| i64::from(e[0]))
}

/// The quasilinear form qᵢ'' − Σⱼ Kᵢⱼ qⱼ − Σⱼ Cᵢⱼ qⱼ' = Σₖ μ⁻ᵏ Fᵢₖ, where K
/// and C are the τ-independent linear parts of the O(1) accelerations in the
/// coordinates and in the velocities (C = 0 without dissipation).
#[derive(Clone, Debug)]
pub struct QuasiLinear {
    /// Kᵢⱼ.
    pub stiffness: Vec<Vec<Atom>>,
    /// Cᵢⱼ (−C is the damping matrix).
    pub damping: Vec<Vec<Atom>>,
    /// Fᵢₖ per coordinate.
    pub forcing: Vec<Vec<(i64, Atom)>>,
}

/// Move the constant-coefficient linear O(1) terms to the left-hand side.
pub fn quasilinear(s: &SeriesSystem) -> QuasiLinear {
    let sys = &s.system;
    let dynamic: BTreeSet<String> = sys
        .coordinates
        .iter()
        .cloned()
        .chain(sys.coordinates.iter().map(|q| velocity(q)))
        .collect();
    let dynamic_atoms: Vec<Atom> = dynamic.iter().map(|q| var(q)).collect();
    let at_rest = |a: &Atom| {
        dynamic
            .iter()
            .fold(a.clone(), |x, q| subs(&x, q, &Atom::num(0)))
            .expand()
    };
    let mut stiffness = Vec::new();
    let mut damping = Vec::new();
    let mut forcing = Vec::new();
    let velocities: Vec<String> = sys.coordinates.iter().map(|q| velocity(q)).collect();
    for ser in &s.series {
        let c0 = ser
            .iter()
            .find(|(k, _)| *k == 0)
            .map(|x| x.1.clone())
            .unwrap_or_else(|| Atom::num(0));
        // Kᵢⱼ = ∂cᵢ₀/∂qⱼ at rest (q = q' = 0), without the τ-dependent parts (a
        // parametric term like cos(τ) q stays on the right). Where the state 0 is
        // singular (c₀ divides by something that vanishes at rest, like 1/β), the coefficient of the
        // monomial qⱼ itself is used instead.
        let monomials = c0.coefficient_list::<u8>(&dynamic_atoms);
        let tau_free = |k: &Atom| {
            let parts: Vec<Atom> = match k.as_view() {
                symbolica::atom::AtomView::Add(a) => a.iter().map(|t| t.to_owned()).collect(),
                _ => vec![k.clone()],
            };
            parts
                .into_iter()
                .filter(|t| {
                    let used = symbols(t);
                    !used.contains(&sys.time) && used.is_disjoint(&dynamic)
                })
                .fold(Atom::num(0), |a, t| a + t)
                .expand()
        };
        let linear_part = |names: &[String]| -> Vec<Atom> {
            names
                .iter()
                .map(|q| {
                    let derivative = diff(&c0, q);
                    let mut rest = sample_point(symbols(&derivative), &sys.parameters, 1);
                    for x in &dynamic {
                        rest.insert(x.clone(), 0.0);
                    }
                    if !crate::symbolic::divides_by_zero_at(&derivative, &rest) {
                        return tau_free(&at_rest(&derivative));
                    }
                    let qa = var(q);
                    monomials
                        .iter()
                        .find(|(m, _)| *m == qa)
                        .map_or_else(|| Atom::num(0), |(_, k)| tau_free(k))
                })
                .collect()
        };
        let row = linear_part(&sys.coordinates);
        let drow = linear_part(&velocities);
        let linear = sys
            .coordinates
            .iter()
            .zip(&row)
            .chain(velocities.iter().zip(&drow))
            .fold(Atom::num(0), |acc, (q, k)| acc + k * var(q));
        let f: Vec<(i64, Atom)> = ser
            .iter()
            .map(|(k, c)| {
                if *k == 0 {
                    (0, (c - &linear).expand())
                } else {
                    (*k, c.clone())
                }
            })
            .filter(|(_, c)| !c.is_zero())
            .collect();
        stiffness.push(row);
        damping.push(drow);
        forcing.push(f);
    }
    QuasiLinear {
        stiffness,
        damping,
        forcing,
    }
}

/// A canonical form of a series coefficient: a polynomial in the coordinates
/// and velocities whose coefficients are rational functions of the
/// parameters (and of τ through sin, cos), each brought over a common
/// denominator with common factors cancelled.
pub fn normal_form(c: &Atom, dynamic: &[Atom]) -> Atom {
    let list = c.expand().coefficient_list::<u8>(dynamic);
    list.iter()
        .fold(Atom::num(0), |acc, (monomial, coef)| {
            acc + monomial * coef.together()
        })
        .expand_num()
}
