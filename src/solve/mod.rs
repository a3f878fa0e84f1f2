//! Stage 3: the perturbation hierarchy of the large-parameter method.
//!
//! With qᵢ = Σₖ μ⁻ᵏ qᵢₖ(τ) substituted into qᵢ'' − Σⱼ Kᵢⱼ qⱼ = Σₘ μ⁻ᵐ Fᵢₘ(q, q', τ)
//! and powers of 1/μ equated, each order is the linear problem
//! qₖ'' − K qₖ = Fₖ(q₀, …, qₖ₋₁, τ), a trigonometric polynomial. Its periodic
//! solution is found harmonic by harmonic: (−n² I − K) cₙ = fₙ. The
//! determinants Dₙ = det(−n² I − K) are the resonant denominators.

pub mod fourier;
pub mod powers;

use crate::derive::expansion::{QuasiLinear, SeriesSystem};
use crate::solve::fourier::{Kind, NotTrig, Trig};
use crate::symbolic::{Printer, Style, symbols, var};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use symbolica::atom::{Atom, AtomCore};

/// Errors of the perturbation solver.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PerturbationError {
    /// The series has orders below 0: there is no hierarchy starting at O(1).
    #[error("the series of {coordinate}'' starts at order {order} (mu^{}): the hierarchy needs orders >= 0", -order)]
    NegativeOrder {
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// Lowest order.
        order: i64,
    },
    /// The O(1) equation is not linear with constant coefficients.
    #[error(
        "the leading-order operator of {coordinate} has time-dependent or nonlinear coefficients: term {term} at order 0"
    )]
    TimeDependentOperator {
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// The term.
        term: String,
    },
    /// A coefficient is not polynomial in the state.
    #[error(
        "the order-{order} term of {coordinate}'' is not a polynomial in the coordinates and velocities: {term}"
    )]
    NotPolynomial {
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// The order k of the term μ⁻ᵏ.
        order: i64,
        /// The term.
        term: String,
    },
    /// A coefficient is not a trigonometric polynomial in τ.
    #[error("order {order} of {coordinate}'': {source}")]
    NotTrig {
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// The order k of the term μ⁻ᵏ.
        order: i64,
        /// Why the coefficient is not a trigonometric polynomial in τ.
        source: NotTrig,
    },
    /// Parameter values at which a resonant denominator vanishes.
    #[error(
        "{values} is resonant: harmonic {harmonic}, {denominator} = 0 (enters at order {order}); the periodic solution does not exist there"
    )]
    Resonant {
        /// The values, `Omega=2, nu=1`.
        values: String,
        /// The denominator.
        denominator: String,
        /// Harmonic n.
        harmonic: u32,
        /// Order where it enters.
        order: i64,
    },
    /// A coefficient cannot be evaluated at the given values.
    #[error(transparent)]
    Evaluate(#[from] crate::expr::EvalError),
    /// A coefficient is not finite at the given values.
    #[error("the coefficient of {kind}({n}*{time}) in {coordinate}_{order} is {value} at {at}")]
    NotFiniteCoefficient {
        /// Harmonic kind, `cos` or `sin`.
        kind: String,
        /// Harmonic n.
        n: u32,
        /// The time name.
        time: String,
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// The order k of the term μ⁻ᵏ.
        order: usize,
        /// The value.
        value: f64,
        /// The values, `Omega=2, nu=1`.
        at: String,
    },
    /// A parameter value is missing.
    #[error("no value for the parameter '{0}' (give it with --set {0}=...)")]
    MissingParameter(String),
    /// A harmonic of the forcing meets a vanishing operator: no periodic solution.
    #[error(
        "secular term: at order {order} the forcing of {coordinate} has the harmonic {kind}({n} {time}) with coefficient {coefficient}, but the operator vanishes there (no periodic solution)"
    )]
    Secular {
        /// The coordinate whose equation is concerned.
        coordinate: String,
        /// The order k of the term μ⁻ᵏ.
        order: i64,
        /// The harmonic n of the forcing term.
        n: u32,
        /// `cos` or `sin`.
        kind: String,
        /// The time name.
        time: String,
        /// Forcing coefficient.
        coefficient: String,
    },
}

/// A resonant denominator: where it vanishes, the periodic solution does not exist.
#[derive(Clone, Debug)]
pub struct Resonance {
    /// Dₙ = det(−n² I − K).
    pub denominator: Atom,
    /// Dₙ factored over the rationals (Symbolica's `factor`), for display.
    pub factored: Atom,
    /// The harmonic n.
    pub harmonic: u32,
    /// The first order at which it divides a coefficient.
    pub order: i64,
}

/// The periodic, non-resonant solution qᵢ = Σₖ μ⁻ᵏ qᵢₖ(τ).
#[derive(Clone, Debug)]
pub struct PeriodicSolution {
    /// τ.
    pub time: String,
    /// μ.
    pub large_parameter: String,
    /// Scaled coordinates.
    pub coordinates: Vec<String>,
    /// Scaled parameters.
    pub parameters: Vec<String>,
    /// Highest order.
    pub order: i64,
    /// `orders[i][k]` = qᵢₖ.
    pub orders: Vec<Vec<Trig>>,
    /// Every resonant denominator that occurs, by harmonic.
    pub resonances: Vec<Resonance>,
}

/// A monomial Π xⱼ^eⱼ of the state (coordinates and velocities) with a Trig coefficient.
struct Monomial {
    exponents: Vec<u32>,
    coefficient: Trig,
}

fn monomials(
    a: &Atom,
    state: &[String],
    time: &str,
    coordinate: &str,
    order: i64,
) -> Result<Vec<Monomial>, PerturbationError> {
    let vars: Vec<Atom> = state.iter().map(|n| var(n)).collect();
    let names: BTreeSet<String> = state.iter().cloned().collect();
    let mut out = Vec::new();
    for (key, coef) in a.expand().coefficient_list::<u8>(&vars).iter() {
        let bad = || PerturbationError::NotPolynomial {
            coordinate: coordinate.into(),
            order,
            term: format!("{key}*({coef})"),
        };
        if !symbols(coef).is_disjoint(&names) {
            return Err(bad());
        }
        let exponents = crate::symbolic::monomial_exponents(key, state).ok_or_else(bad)?;
        let coefficient =
            Trig::from_atom(coef, time).map_err(|source| PerturbationError::NotTrig {
                coordinate: coordinate.into(),
                order,
                source,
            })?;
        out.push(Monomial {
            exponents,
            coefficient,
        });
    }
    Ok(out)
}

/// A truncated series Σₗ εˡ tₗ of trigonometric polynomials.
type TrigSeries = Vec<Trig>;

fn series_mul(a: &TrigSeries, b: &TrigSeries, upto: usize) -> TrigSeries {
    let mut out = vec![Trig::zero(); upto + 1];
    for (i, x) in a.iter().enumerate().take(upto + 1) {
        if x.terms.is_empty() {
            continue;
        }
        for (j, y) in b.iter().enumerate().take(upto + 1 - i) {
            out[i + j] = out[i + j].add(&x.mul(y));
        }
    }
    out.iter().map(Trig::together).collect()
}

/// [εᵈ] of Σ monomials evaluated on the state series, for d ≤ `upto`.
fn evaluate(monos: &[Monomial], state: &[TrigSeries], upto: usize) -> TrigSeries {
    let mut out = vec![Trig::zero(); upto + 1];
    for m in monos {
        let mut prod: TrigSeries = vec![Trig::constant(Atom::num(1))];
        for (x, &e) in state.iter().zip(&m.exponents) {
            for _ in 0..e {
                prod = series_mul(&prod, x, upto);
            }
        }
        for (d, t) in prod.iter().enumerate().take(upto + 1) {
            out[d] = out[d].add(&t.mul(&m.coefficient));
        }
    }
    out
}

/// The state series (q, q') of every coordinate from the solved orders.
fn state_series(orders: &[Vec<Trig>]) -> Vec<TrigSeries> {
    orders
        .iter()
        .flat_map(|o| [o.clone(), o.iter().map(Trig::derivative).collect()])
        .collect()
}

/// Solve the hierarchy through the series' order.
pub fn solve(
    series: &SeriesSystem,
    quasi: &QuasiLinear,
) -> Result<PeriodicSolution, PerturbationError> {
    let sys = &series.system;
    let n = sys.coordinates.len();
    let state = crate::symbolic::names::interleaved_state(&sys.coordinates);
    let top = series.order;
    // forcing monomials per coordinate and order
    let mut forcing: Vec<Vec<(i64, Vec<Monomial>)>> = Vec::new();
    for (i, f) in quasi.forcing.iter().enumerate() {
        let q = &sys.coordinates[i];
        let mut per = Vec::new();
        for (k, a) in f {
            if *k < 0 {
                return Err(PerturbationError::NegativeOrder {
                    coordinate: q.clone(),
                    order: *k,
                });
            }
            let monos = monomials(a, &state, &sys.time, q, *k)?;
            if *k == 0
                && let Some(m) = monos.iter().find(|m| m.exponents.iter().any(|&e| e > 0))
            {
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
                let coef = Printer::new(state.clone())
                    .print(&m.coefficient.to_atom(&sys.time), Style::Plain);
                return Err(PerturbationError::TimeDependentOperator {
                    coordinate: q.clone(),
                    term: format!("({coef})*{key}"),
                });
            }
            per.push((*k, monos));
        }
        forcing.push(per);
    }
    let mut orders: Vec<Vec<Trig>> = vec![Vec::new(); n];
    let mut resonances: Vec<Resonance> = Vec::new();
    let mut operators: BTreeMap<u32, (Vec<Vec<Atom>>, Atom, bool)> = BTreeMap::new();
    // a monomial of order m is needed through level top − m
    let mut powers = powers::Powers::new(forcing.iter().flatten().flat_map(|(m, monos)| {
        monos
            .iter()
            .map(move |mono| (&mono.exponents, (top - m).max(0) as usize))
    }));
    for k in 0..=top {
        // the forcing at order k: [μ⁻ᵏ] Σₘ μ⁻ᵐ Fₘ(q) with q known through k − 1
        if k > 0 {
            powers.extend(&state_series(&orders), (k - 1) as usize);
        }
        let mut f: Vec<Trig> = vec![Trig::zero(); n];
        for i in 0..n {
            for (m, monos) in &forcing[i] {
                if *m > k || (*m == 0 && k > 0) {
                    continue;
                }
                // order 0: the monomials are constants (checked above)
                let d = (k - m) as usize;
                for mono in monos {
                    if mono.exponents.iter().all(|&e| e == 0) {
                        if d == 0 {
                            f[i] = f[i].add(&mono.coefficient);
                        }
                        continue;
                    }
                    let p = powers.coefficient(&mono.exponents, d);
                    if !p.terms.is_empty() {
                        f[i] = f[i].add(&p.mul(&mono.coefficient));
                    }
                }
            }
        }
        // harmonic by harmonic (the forcing's coefficients are brought to a
        // common denominator only through the solution's: a harmonic whose
        // coefficients cancel gives zero and names no resonance)
        let harmonics: BTreeSet<(u32, Kind)> =
            f.iter().flat_map(|t| t.terms.keys().copied()).collect();
        let mut sol: Vec<Trig> = vec![Trig::zero(); n];
        for (h, kind) in harmonics {
            // the operator at harmonic h, −h² − K, and its determinant: the
            // same at every order
            let (a, d, singular) = operators.entry(h).or_insert_with(|| {
                let w = Atom::num(-(h as i64) * (h as i64));
                let a: Vec<Vec<Atom>> = (0..n)
                    .map(|r| {
                        (0..n)
                            .map(|c| {
                                let diag = if r == c { w.clone() } else { Atom::num(0) };
                                (diag - &quasi.stiffness[r][c]).expand()
                            })
                            .collect()
                    })
                    .collect();
                let d = crate::derive::euler_lagrange::determinant(&a);
                let singular = d.together().is_zero();
                (a, d, singular)
            });
            let rhs: Vec<Atom> = f
                .iter()
                .map(|t| {
                    t.terms
                        .get(&(h, kind))
                        .cloned()
                        .unwrap_or_else(|| Atom::num(0))
                })
                .collect();
            if *singular {
                if let Some((i, c)) = rhs
                    .iter()
                    .enumerate()
                    .find(|(_, c)| !c.together().is_zero())
                {
                    return Err(PerturbationError::Secular {
                        coordinate: sys.coordinates[i].clone(),
                        order: k,
                        n: h,
                        kind: kind.name().into(),
                        time: sys.time.clone(),
                        coefficient: Printer::default().print(&c.together(), Style::Plain),
                    });
                }
                continue;
            }
            let mut forced = false;
            for (si, num) in sol
                .iter_mut()
                .zip(crate::derive::euler_lagrange::cramer_numerators(a, &rhs))
            {
                let c = (num / &*d).together();
                if !c.is_zero() {
                    forced = true;
                    si.add_term(h as i64, kind, c);
                }
            }
            if forced && !symbols(d).is_empty() && !resonances.iter().any(|r| r.harmonic == h) {
                resonances.push(Resonance {
                    factored: d.factor(),
                    denominator: d.clone(),
                    harmonic: h,
                    order: k,
                });
            }
        }
        // one term per harmonic, each already over a common denominator
        orders.iter_mut().zip(sol).for_each(|(o, s)| o.push(s));
    }
    resonances.sort_by_key(|r| r.harmonic);
    Ok(PeriodicSolution {
        time: sys.time.clone(),
        large_parameter: sys.large_parameter.clone(),
        coordinates: sys.coordinates.clone(),
        parameters: sys.parameters.clone(),
        order: top,
        orders,
        resonances,
    })
}

/// The residual of the solution in the expanded equations, order by order:
/// [μ⁻ᵏ] (qᵢ'' − Σₘ μ⁻ᵐ aᵢₘ(q, q', τ)) for k ≤ N. It is computed from the
/// series coefficients aᵢₘ directly (not from the split into K and F used by
/// [`solve`]) and vanishes identically for a correct solution.
pub fn residual(
    sol: &PeriodicSolution,
    series: &SeriesSystem,
) -> Result<Vec<Vec<Trig>>, PerturbationError> {
    let state = crate::symbolic::names::interleaved_state(&sol.coordinates);
    let known = state_series(&sol.orders);
    let top = sol.order as usize;
    let mut out = Vec::new();
    for (i, ser) in series.series.iter().enumerate() {
        let q = &sol.coordinates[i];
        let mut r: Vec<Trig> = (0..=top)
            .map(|k| sol.orders[i][k].derivative().derivative())
            .collect();
        for (m, a) in ser {
            if *m < 0 || *m as usize > top {
                continue;
            }
            let d = top - *m as usize;
            let val = evaluate(&monomials(a, &state, &sol.time, q, *m)?, &known, d);
            for (j, t) in val.iter().enumerate() {
                r[j + *m as usize] = r[j + *m as usize].add(&t.scale(&Atom::num(-1)));
            }
        }
        out.push(r.iter().map(Trig::together).collect());
    }
    Ok(out)
}

impl PeriodicSolution {
    /// (q(τ), q'(τ)) of the series at parameter values: coordinates, then derivatives.
    pub fn state_at(
        &self,
        tau: f64,
        params: &HashMap<String, f64>,
    ) -> Result<Vec<f64>, PerturbationError> {
        let n = self.coordinates.len();
        let mu = *params
            .get(&self.large_parameter)
            .ok_or_else(|| PerturbationError::MissingParameter(self.large_parameter.clone()))?;
        let mut y = vec![0.0; 2 * n];
        for i in 0..n {
            for (k, t) in self.orders[i].iter().enumerate() {
                let v = crate::solve::fourier::eval_harmonics(&t.numeric(params)?, tau);
                y[i] += v[0] * mu.powi(-(k as i32));
                y[n + i] += v[1] * mu.powi(-(k as i32));
            }
        }
        Ok(y)
    }

    /// Check parameter values against every resonance: an error when a
    /// denominator vanishes (|Dₙ| ≤ 1e-9 (1 + n²)), and a warning for each one
    /// within 5 % of vanishing (|Dₙ| < 0.05 (1 + n²)).
    pub fn check_parameters(
        &self,
        params: &std::collections::HashMap<String, f64>,
    ) -> Result<Vec<String>, PerturbationError> {
        for p in &self.parameters {
            if *p != self.large_parameter && !params.contains_key(p) {
                return Err(PerturbationError::MissingParameter(p.clone()));
            }
        }
        let printer = Printer {
            descending: true,
            ..Printer::new(self.parameters.iter().cloned())
        };
        let values = {
            let mut v: Vec<String> = params.iter().map(|(k, x)| format!("{k}={x}")).collect();
            v.sort();
            v.join(", ")
        };
        let mut warnings = Vec::new();
        for r in &self.resonances {
            let d = crate::symbolic::eval(&r.denominator, params)?;
            let scale = 1.0 + (r.harmonic as f64).powi(2);
            let text = printer.print(&r.denominator, Style::Plain);
            if d.abs() <= 1e-9 * scale {
                return Err(PerturbationError::Resonant {
                    values,
                    denominator: text,
                    harmonic: r.harmonic,
                    order: r.order,
                });
            }
            if d.abs() < 0.05 * scale {
                warnings.push(format!("near the resonance {text} = 0 (harmonic {}, order {}): it is {d:.3e} at {values}", r.harmonic, r.order));
            }
        }
        Ok(warnings)
    }
}

/// Write a coefficient as numerator / Π Dₙ^eₙ over the resonant denominators
/// (the style of eq. 8). The pole order eₙ at a zero of each Dₙ is found
/// numerically, then checked: the numerator c · Π Dₙ^eₙ must stay finite at
/// those zeros. `None` when a check fails (the caller keeps c as it is).
pub fn resonance_form(
    c: &Atom,
    resonances: &[Resonance],
    parameters: &[String],
) -> Option<(Atom, Vec<(usize, u32)>)> {
    use crate::derive::euler_lagrange::sample_point;
    use crate::symbolic::eval;
    let base = sample_point(parameters.iter().cloned(), parameters, 7);
    let mut powers = Vec::new();
    let mut zeros = Vec::new();
    for (idx, r) in resonances.iter().enumerate() {
        let x = parameters
            .iter()
            .find(|p| symbols(&r.denominator).contains(*p))?
            .clone();
        // a zero of Dₙ along x, by Newton from the sample point
        let mut env = base.clone();
        let f = |env: &std::collections::HashMap<String, f64>| eval(&r.denominator, env).ok();
        let mut xv = env[&x] + r.harmonic as f64;
        for _ in 0..60 {
            env.insert(x.clone(), xv);
            let y = f(&env)?;
            env.insert(x.clone(), xv + 1e-7);
            let dy = (f(&env)? - y) / 1e-7;
            if dy == 0.0 {
                return None;
            }
            xv -= y / dy;
        }
        env.insert(x.clone(), xv);
        if f(&env)?.abs() > 1e-9 {
            return None;
        }
        let at = |d: f64| {
            let mut e = env.clone();
            e.insert(x.clone(), xv + d);
            eval(c, &e).ok().map(f64::abs)
        };
        let (a, b) = (at(1e-4)?, at(2e-4)?);
        let e = if a == 0.0 && b == 0.0 {
            0.0
        } else {
            (a / b).log2().round()
        };
        if !(0.0..=64.0).contains(&e) {
            return None;
        }
        if e > 0.0 {
            powers.push((idx, e as u32));
        }
        zeros.push((x, xv, env));
    }
    let numerator = powers
        .iter()
        .fold(c.clone(), |acc, &(i, e)| {
            acc * resonances[i].denominator.clone().pow(Atom::num(e as i64))
        })
        .together();
    // the numerator has no pole left at any of the zeros
    for (x, xv, env) in &zeros {
        let at = |d: f64| {
            let mut e = env.clone();
            e.insert(x.clone(), xv + d);
            eval(&numerator, &e).ok()
        };
        let (a, b) = (at(1e-4)?, at(2e-4)?);
        if !a.is_finite() || (a - b).abs() > 1e-2 * (1.0 + a.abs()) {
            return None;
        }
    }
    Some((numerator, powers))
}
