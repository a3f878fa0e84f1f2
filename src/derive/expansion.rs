//! The nondimensional scaling and the series in 1/μ.
//!
//! With τ = κt and Qᵢ = cᵢ qᵢ (+ const), d/dt = κ d/dτ, so
//! qᵢ'' = Q̈ᵢ / (cᵢ κ²). Parameter substitutions are applied until none is
//! left; μ → 1/ε and the accelerations are expanded in ε:
//! qᵢ'' = Σₖ μ⁻ᵏ aᵢₖ(q, q', τ) with exact rational coefficients.

use crate::derive::euler_lagrange::{Accelerations, sample_point};
use crate::model::{Model, ModelError};
use crate::symbolic::names::velocity;
use crate::symbolic::{atom, diff, eval, subs, symbols, var};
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
pub const MAX_ORDER: i64 = 30;

/// The equations in scaled variables.
#[derive(Clone, Debug)]
pub struct ScaledSystem {
    /// New time τ.
    pub time: String,
    /// Scaled coordinates.
    pub coordinates: Vec<String>,
    /// Parameters of the scaled equations.
    pub parameters: Vec<String>,
    /// The large parameter μ.
    pub large_parameter: String,
    /// qᵢ'' exactly, in the scaled variables.
    pub accelerations: Vec<Atom>,
}

/// The series qᵢ'' = Σₖ μ⁻ᵏ aᵢₖ.
#[derive(Clone, Debug)]
pub struct SeriesSystem {
    /// The scaled system it expands.
    pub system: ScaledSystem,
    /// Highest order kept.
    pub order: i64,
    /// Per coordinate: (k, aᵢₖ) for increasing k, zero coefficients omitted.
    pub series: Vec<Vec<(i64, Atom)>>,
}

/// Internal symbol for ε = 1/μ.
pub const EPS: &str = "pendula_eps";

fn scaling_err(
    model: &Model,
    l: Option<&crate::model::Located>,
    field: &str,
    msg: String,
) -> ExpansionError {
    ExpansionError::Scaling(model.error_at(l, field, msg))
}

/// The change of variables alone: Qᵢ = expr(qᵢ), Q̇ᵢ = cᵢ κ qᵢ', t = τ/κ, applied
/// to `exprs`. Returns the transformed expressions and the factors cᵢ = ∂Qᵢ/∂qᵢ.
pub fn change_variables(
    exprs: &[Atom],
    time: &str,
    model: &Model,
) -> Result<(Vec<Atom>, Vec<Atom>), ExpansionError> {
    let s = &model.scaling;
    let kappa = atom(&s.time_factor.expr);
    let mut exprs = exprs.to_vec();
    let mut factors = Vec::new();
    for (old, new, by) in &s.coordinates {
        let e = atom(&by.expr);
        let c = diff(&e, new).expand();
        if symbols(&c).contains(new) {
            return Err(scaling_err(
                model,
                Some(by),
                "",
                format!("the scaling of '{old}' must be affine in '{new}'"),
            ));
        }
        if c.is_zero() {
            return Err(scaling_err(
                model,
                Some(by),
                "",
                format!("the scaling of '{old}' does not depend on '{new}'"),
            ));
        }
        let v_new = &c * &kappa * var(&velocity(new));
        for x in exprs.iter_mut() {
            *x = subs(x, &velocity(old), &v_new);
            *x = subs(x, old, &e);
        }
        factors.push(c);
    }
    let t_old = var(&s.time) / &kappa;
    for x in exprs.iter_mut() {
        *x = subs(x, time, &t_old);
    }
    Ok((exprs, factors))
}

/// The scaling's parameter substitutions, applied until none is left (a cycle
/// of substitutions is an error).
pub fn substitute_parameters(exprs: &mut [Atom], model: &Model) -> Result<(), ExpansionError> {
    let s = &model.scaling;
    // a substitution that leads back to its own symbol never terminates
    for start in s.substitute.keys() {
        let mut stack: Vec<String> = vec![start.clone()];
        let mut seen = BTreeSet::new();
        while let Some(p) = stack.pop() {
            let Some(e) = s.substitute.get(&p) else {
                continue;
            };
            for (n, _) in e.expr.symbols() {
                if n == *start {
                    return Err(scaling_err(
                        model,
                        Some(e),
                        "",
                        format!("the substitutions of '{start}' form a cycle (through '{p}')"),
                    ));
                }
                if seen.insert(n.clone()) {
                    stack.push(n);
                }
            }
        }
    }
    // parameter substitutions, until none is left
    for _ in 0..=s.substitute.len() + 1 {
        let mut changed = false;
        for (p, e) in &s.substitute {
            let e = atom(&e.expr);
            for x in exprs.iter_mut() {
                if symbols(x).contains(p) {
                    *x = subs(x, p, &e);
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    Ok(())
}

/// The scaled equations in mass-matrix form M̃(Q, τ) Q'' = f̃(Q, Q', τ): the
/// physical M q̈ = f under the change of variables (q̈ⱼ = cⱼ κ² Qⱼ''), the
/// parameter substitutions applied. Physical symbols that cancel from the
/// accelerations (checked by [`scale`]) are set to 1, which leaves M̃⁻¹ f̃
/// unchanged.
pub fn scaled_mass_matrix_form(
    eom: &crate::derive::euler_lagrange::EquationsOfMotion,
    model: &Model,
) -> Result<(Vec<Vec<Atom>>, Vec<Atom>), ExpansionError> {
    let n = eom.coordinates.len();
    let kappa = atom(&model.scaling.time_factor.expr);
    let flat: Vec<Atom> = eom
        .mass_matrix
        .iter()
        .flatten()
        .chain(eom.forcing.iter())
        .cloned()
        .collect();
    let (mut xs, factors) = change_variables(&flat, &eom.time, model)?;
    for i in 0..n {
        for j in 0..n {
            xs[i * n + j] = &xs[i * n + j] * &factors[j] * &kappa * &kappa;
        }
    }
    substitute_parameters(&mut xs, model)?;
    let (_, allowed) = scaled_symbols(model);
    for x in xs.iter_mut() {
        for leftover in symbols(x).difference(&allowed).cloned().collect::<Vec<_>>() {
            *x = subs(x, &leftover, &Atom::num(1));
        }
        *x = x.expand();
    }
    let f = xs.split_off(n * n);
    let m = xs.chunks(n).map(|r| r.to_vec()).collect();
    Ok((m, f))
}

/// The scaled coordinates, and every symbol the scaled equations may use:
/// time, coordinates, velocities, parameters.
fn scaled_symbols(model: &Model) -> (Vec<String>, BTreeSet<String>) {
    let s = &model.scaling;
    let coordinates: Vec<String> = s.coordinates.iter().map(|c| c.1.clone()).collect();
    let allowed = std::iter::once(s.time.clone())
        .chain(coordinates.iter().cloned())
        .chain(coordinates.iter().map(|q| velocity(q)))
        .chain(s.parameters.iter().cloned())
        .collect();
    (coordinates, allowed)
}

/// Apply the model's scaling to the physical accelerations.
pub fn scale(acc: &Accelerations, model: &Model) -> Result<ScaledSystem, ExpansionError> {
    let s = &model.scaling;
    let kappa = atom(&s.time_factor.expr);
    let (mut exprs, factors) = change_variables(&acc.exprs, &acc.time, model)?;
    for (x, c) in exprs.iter_mut().zip(&factors) {
        *x = (x.clone() / (c * &kappa * &kappa)).expand();
    }
    substitute_parameters(&mut exprs, model)?;
    for x in exprs.iter_mut() {
        *x = x.expand();
    }
    let (coordinates, allowed) = scaled_symbols(model);
    for (i, x) in exprs.iter_mut().enumerate() {
        for leftover in symbols(x).difference(&allowed).cloned().collect::<Vec<_>>() {
            if s.substitute.contains_key(&leftover) {
                return Err(scaling_err(
                    model,
                    None,
                    "scaling.substitute",
                    format!("the substitutions of '{leftover}' form a cycle"),
                ));
            }
            // A physical symbol may cancel without appearing to (x·y/(x·z)):
            // check numerically that the value does not depend on it, then drop it.
            let names = symbols(x);
            let independent = (0..3).all(|seed| {
                let mut env = sample_point(names.iter().cloned(), &s.parameters, seed);
                env.insert(leftover.clone(), 1.0);
                let a = eval(x, &env);
                env.insert(leftover.clone(), 1.7);
                let b = eval(x, &env);
                matches!((a, b), (Ok(a), Ok(b)) if (a - b).abs() <= 1e-10 * (1.0 + a.abs()))
            });
            if !independent {
                return Err(scaling_err(
                    model,
                    None,
                    "scaling",
                    format!(
                        "after scaling, the acceleration of '{}' still depends on '{leftover}': add a substitution for it to scaling.substitute or list it in scaling.parameters",
                        coordinates[i]
                    ),
                ));
            }
            *x = subs(x, &leftover, &Atom::num(1)).expand();
        }
    }
    Ok(ScaledSystem {
        time: s.time.clone(),
        coordinates,
        parameters: s.parameters.clone(),
        large_parameter: s.large_parameter.clone(),
        accelerations: exprs,
    })
}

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

/// The quasilinear form qᵢ'' − Σⱼ Kᵢⱼ qⱼ = Σₖ μ⁻ᵏ Fᵢₖ, where K is the
/// τ-independent linear part of the O(1) accelerations.
#[derive(Clone, Debug)]
pub struct QuasiLinear {
    /// Kᵢⱼ.
    pub stiffness: Vec<Vec<Atom>>,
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
    let mut forcing = Vec::new();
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
        let row: Vec<Atom> = sys
            .coordinates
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
            .collect();
        let linear = sys
            .coordinates
            .iter()
            .zip(&row)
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
        forcing.push(f);
    }
    QuasiLinear { stiffness, forcing }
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
