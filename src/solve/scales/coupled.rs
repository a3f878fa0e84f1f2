//! The slow flow of a model with several coordinates near resonances it finds
//! from its own O(1) operator (multiple scales, first order).
//!
//! With q = Φ η the modes of q'' = K(P₀) q ([`super::modes`]), and every
//! detuning Pₗ = Pₗ₀ + σₗ μ⁻ᵏ at the one order k where damping, forcing and
//! nonlinearity enter (the distinguished limit),
//!
//! η'' + Ω² η = ε Φ⁻¹ g,  g = Σₗ σₗ ∂K/∂Pₗ q + F_k(q, q', τ)|_{P₀},  ε = μ⁻ᵏ.
//!
//! Every ωᵢ is pᵢ/r (and the forcing's frequency r/r), so with s = τ/r,
//! ηᵢ = Xᵢ cos pᵢs + Yᵢ sin pᵢs, and the solvability conditions are
//!
//! dXᵢ/dT = −⟨(Φ⁻¹g)ᵢ sin pᵢs⟩/ωᵢ,  dYᵢ/dT = ⟨(Φ⁻¹g)ᵢ cos pᵢs⟩/ωᵢ,
//!
//! the means over s ∈ [0, 2π). The mean keeps exactly the products whose
//! frequencies cancel: the internal resonances (ωⱼ = 2ωᵢ, ωₖ = ωᵢ + ωⱼ, …) and
//! the external ones are found by the averaging, not declared. In polar form
//! (Xᵢ = aᵢ cos βᵢ, Yᵢ = aᵢ sin βᵢ, ηᵢ = aᵢ cos(ωᵢτ − βᵢ)),
//!
//! daᵢ/dT = cos βᵢ Xᵢ' + sin βᵢ Yᵢ',  aᵢ dβᵢ/dT = cos βᵢ Yᵢ' − sin βᵢ Xᵢ',
//!
//! trigonometric polynomials in the resonant angles ([`super::angles`]).

use super::angles::{Angles, Harmonic};
use super::modes::{Found, Matrix, Modes, ModesError, modes};
use super::{Detuning, fresh_indexed};
use crate::derive::expansion::{QuasiLinear, SeriesSystem};
use crate::solve::fourier::{Kind, Trig};
use crate::solve::{PerturbationError, monomials};
use crate::symbolic::{Printer, Style, diff, rational, subs, symbols, var};
use num_rational::BigRational;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// The slow flow of a coupled model near its resonances.
#[derive(Clone, Debug)]
pub struct CoupledFlow {
    /// The coordinates q.
    pub coordinates: Vec<String>,
    /// The declarations Pₗ = Pₗ₀ + σₗ μ⁻ᵏ.
    pub detunings: Vec<Detuning>,
    /// k, the detunings' order.
    pub order: i64,
    /// The O(1) modes at P₀.
    pub modes: Modes,
    /// r: the means are over r forcing periods (every ωᵢ is pᵢ/r).
    pub periods: u64,
    /// The resonances among the frequencies (and the forcing's).
    pub resonances: Vec<Found>,
    /// Whether the equations depend on the time (a forcing).
    pub forced: bool,
    /// −(K(P₀) q)ⱼ per coordinate: the O(1) operator is qⱼ'' + this.
    pub operator: Vec<Atom>,
    /// g(q, q', τ) per coordinate: q'' − K(P₀) q = ε g.
    pub forcing: Vec<Atom>,
    /// (Xᵢ, Yᵢ) per mode.
    pub cartesian: Vec<[String; 2]>,
    /// (dXᵢ/dT, dYᵢ/dT) per mode.
    pub cartesian_flow: Vec<[Atom; 2]>,
    /// (aᵢ, βᵢ) per mode.
    pub polar: Vec<[String; 2]>,
    /// (daᵢ/dT, aᵢ dβᵢ/dT) per mode.
    pub polar_flow: Vec<[Atom; 2]>,
    /// The harmonics of the angles β present in the polar flow (the
    /// resonant angles, e.g. [2, −1] for 2β₁ − β₂).
    pub angles: Vec<Harmonic>,
    /// ∂(dX₁, dY₁, dX₂, …)/∂(X₁, Y₁, X₂, …).
    pub jacobian: Vec<Vec<Atom>>,
    /// qⱼ = Σᵢ Φⱼᵢ aᵢ cos(ωᵢτ − βᵢ) + O(μ⁻ᵏ).
    pub reconstitution: Vec<Atom>,
    /// Quadratic integrals Σ cᵢ aᵢ² of the flow (Manley–Rowe relations),
    /// each with its first nonzero cᵢ 1.
    pub invariants: Vec<Atom>,
    /// The first order above k where terms were dropped, if any.
    pub dropped: Option<i64>,
    /// The slow time's name.
    pub slow_time: String,
}

impl CoupledFlow {
    /// The parameters the flow depends on (detunings and slow variables
    /// excluded), sorted.
    pub fn parameters(&self) -> Vec<String> {
        let mut names = std::collections::BTreeSet::new();
        for f in self.cartesian_flow.iter().flatten() {
            names.extend(symbols(f));
        }
        for own in self.cartesian.iter().flatten() {
            names.remove(own);
        }
        for d in &self.detunings {
            names.remove(&d.detuning);
        }
        names.into_iter().collect()
    }
}

/// A rational as an atom.
pub(crate) fn number(r: &BigRational) -> Atom {
    crate::symbolic::parse(&crate::expr::fmt_rational(r))
}

/// The slow flow of `series` near the declared detunings (one order k).
pub fn coupled_flow(
    series: &SeriesSystem,
    quasi: &QuasiLinear,
    dets: &[Detuning],
) -> Result<CoupledFlow, PerturbationError> {
    let sys = &series.system;
    let n = sys.coordinates.len();
    let k = dets[0].order;
    let state = crate::symbolic::names::interleaved_state(&sys.coordinates);
    let printer = Printer::new(state.iter().cloned());
    let print = |a: &Atom| printer.print(a, Style::Plain);
    let at0 = |a: &Atom| {
        dets.iter()
            .fold(a.clone(), |x, d| subs(&x, &d.parameter, &d.value))
            .together()
    };
    let stiffness = numeric_stiffness(&quasi.stiffness, &at0, &print)?;
    let modes =
        modes(&stiffness).map_err(|e| PerturbationError::NotResonant { why: e.to_string() })?;
    if let Some(d) = dets.iter().find(|d| {
        quasi
            .stiffness
            .iter()
            .flatten()
            .all(|e| at0(&diff(e, &d.parameter)).is_zero())
    }) {
        return Err(PerturbationError::NotResonant {
            why: format!(
                "{} does not enter the O(1) stiffness: detuning it detunes nothing",
                d.parameter
            ),
        });
    }
    let (at_k, dropped) = ordered(series, quasi, k, &print)?;
    let forcing: Vec<Atom> = (0..n)
        .map(|j| {
            let detuned = dets.iter().fold(Atom::num(0), |acc, d| {
                (0..n).fold(acc, |acc, l| {
                    acc + var(&d.detuning)
                        * at0(&diff(&quasi.stiffness[j][l], &d.parameter))
                        * var(&sys.coordinates[l])
                })
            });
            (detuned + at0(&at_k[j])).expand()
        })
        .collect();
    let forced = forcing.iter().any(|g| symbols(g).contains(&sys.time));
    let mut taken: Vec<&String> = state.iter().chain(&sys.parameters).collect();
    taken.extend(dets.iter().map(|d| &d.detuning));
    taken.push(&sys.time);
    let cartesian = fresh_indexed(&[["X", "Y"], ["U", "V"], ["X_slow", "Y_slow"]], n, &taken);
    let polar = fresh_indexed(
        &[["a", "beta"], ["r", "psi"], ["a_slow", "beta_slow"]],
        n,
        &taken,
    );
    let slow_time = super::averaging::fresh(&["T", "T_slow"], &taken);
    let periods = modes.periods();
    let cartesian_flow = averaged(
        &forcing,
        &modes,
        periods,
        &cartesian,
        (&state, &sys.time),
        k,
    )?;
    let order: Vec<&String> = cartesian.iter().flatten().collect();
    let jacobian = cartesian_flow
        .iter()
        .flatten()
        .map(|f| order.iter().map(|v| diff(f, v).together()).collect())
        .collect();
    let polar_angles = polar_form(&cartesian_flow, &cartesian, &polar);
    let betas: Vec<String> = polar.iter().map(|p| p[1].clone()).collect();
    let mut angles: Vec<Harmonic> = polar_angles
        .iter()
        .flatten()
        .flat_map(Angles::harmonics)
        .collect();
    angles.sort();
    angles.dedup();
    let polar_flow = polar_angles
        .iter()
        .map(|[r, a]| [r.to_atom(&betas), a.to_atom(&betas)])
        .collect();
    let reconstitution = reconstitution(&modes, &polar, &sys.time);
    let operator = stiffness
        .iter()
        .map(|row| {
            row.iter()
                .zip(&sys.coordinates)
                .fold(Atom::num(0), |acc, (kjl, q)| acc - number(kjl) * var(q))
        })
        .collect();
    let invariants = invariants(&cartesian_flow, &cartesian, &polar);
    Ok(CoupledFlow {
        coordinates: sys.coordinates.clone(),
        detunings: dets.to_vec(),
        order: k,
        resonances: modes.resonances(forced),
        modes,
        periods,
        forced,
        operator,
        forcing,
        cartesian,
        cartesian_flow,
        polar,
        polar_flow,
        angles,
        jacobian,
        reconstitution,
        invariants,
        dropped,
        slow_time,
    })
}

/// K(P₀) in exact numbers, or the entry that is not one.
fn numeric_stiffness(
    k: &[Vec<Atom>],
    at0: &dyn Fn(&Atom) -> Atom,
    print: &dyn Fn(&Atom) -> String,
) -> Result<Matrix, PerturbationError> {
    k.iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(|(j, e)| {
                    let v = at0(e);
                    rational(v.as_view()).ok_or_else(|| {
                        let s: Vec<String> = symbols(&v).into_iter().collect();
                        PerturbationError::NotResonant {
                            why: ModesError::NotNumber {
                                row: i + 1,
                                column: j + 1,
                                entry: print(&v),
                                symbols: s.join(", "),
                            }
                            .to_string(),
                        }
                    })
                })
                .collect()
        })
        .collect()
}

/// Per coordinate, what enters at order k; and the first order above k with
/// terms (dropped). What enters below k (an O(1) damping, a forcing or a
/// nonlinearity before the detuning) is named in the error.
fn ordered(
    series: &SeriesSystem,
    quasi: &QuasiLinear,
    k: i64,
    print: &dyn Fn(&Atom) -> String,
) -> Result<(Vec<Atom>, Option<i64>), PerturbationError> {
    let sys = &series.system;
    let mu = &sys.large_parameter;
    let mut misplaced = Vec::new();
    let mut at_k = Vec::new();
    let mut later: Option<i64> = None;
    for (j, q) in sys.coordinates.iter().enumerate() {
        for (l, c) in quasi.damping[j].iter().enumerate() {
            if !c.is_zero() {
                misplaced.push(format!(
                    "the damping ({})*{} at O(1) in the equation of {q}",
                    print(&(-c).together()),
                    crate::symbolic::names::velocity(&sys.coordinates[l])
                ));
            }
        }
        let mut here = Atom::num(0);
        for (m, a) in &quasi.forcing[j] {
            if a.is_zero() {
                continue;
            }
            if *m < k {
                let what = if symbols(a).contains(&sys.time) {
                    "forcing"
                } else {
                    "term"
                };
                misplaced.push(format!(
                    "the {what} {} at order {m} in the equation of {q}",
                    print(a)
                ));
            } else if *m == k {
                here += a;
            } else {
                later = Some(later.map_or(*m, |l| l.min(*m)));
            }
        }
        at_k.push(here);
    }
    if !misplaced.is_empty() {
        return Err(PerturbationError::Ordering {
            why: format!(
                "{}: at the distinguished limit damping, forcing and nonlinearity enter with the detunings at order {k} (scale them to {mu}^-{k})",
                misplaced.join("; ")
            ),
        });
    }
    if series.order < k {
        return Err(PerturbationError::Ordering {
            why: format!(
                "the series stops at order {} below the detunings' order {k}",
                series.order
            ),
        });
    }
    if at_k.iter().all(Atom::is_zero) {
        return Err(PerturbationError::Ordering {
            why: match later {
                Some(m) => format!(
                    "nothing but the detunings enters at order {k}; the first terms enter at order {m}: declare the detunings at {mu}^-{m}"
                ),
                None => format!(
                    "nothing but the detunings enters at order {k}: no nonlinearity, damping or forcing to balance them"
                ),
            },
        });
    }
    Ok((at_k, later))
}

/// The means of the modal forcing against each mode's cos and sin: the
/// Cartesian flow (dXᵢ/dT, dYᵢ/dT).
fn averaged(
    forcing: &[Atom],
    modes: &Modes,
    r: u64,
    cartesian: &[[String; 2]],
    (state, time): (&[String], &str),
    k: i64,
) -> Result<Vec<[Atom; 2]>, PerturbationError> {
    let n = forcing.len();
    let r = r as i64;
    let p: Vec<i64> = modes
        .frequencies
        .iter()
        .map(|w| {
            num_traits::ToPrimitive::to_i64(&(w * BigRational::from_integer(r.into())).to_integer())
                .unwrap_or(0)
        })
        .collect();
    // ηᵢ(s) and qⱼ(s) = Σᵢ Φⱼᵢ ηᵢ(s), qⱼ' = (1/r) dqⱼ/ds
    let eta: Vec<Trig> = (0..n)
        .map(|i| {
            let mut t = Trig::single(p[i], Kind::Cos, var(&cartesian[i][0]));
            t.add_term(p[i], Kind::Sin, var(&cartesian[i][1]));
            t
        })
        .collect();
    let mut fields: Vec<Trig> = Vec::new();
    for j in 0..n {
        let q = (0..n).fold(Trig::zero(), |acc, i| {
            acc.add(&eta[i].scale(&number(&modes.shapes[j][i])))
        });
        let v = q.derivative().scale(&(Atom::num(1) / Atom::num(r)));
        fields.push(q);
        fields.push(v);
    }
    let mut powers: HashMap<(usize, u32), Trig> = HashMap::new();
    let mut g: Vec<Trig> = Vec::new();
    for (j, gj) in forcing.iter().enumerate() {
        let mut sum = Trig::zero();
        for m in monomials(gj, state, time, &state[2 * j], k)? {
            let mut term = Trig::zero();
            for (&(h, kind), a) in &m.coefficient.terms {
                term.add_term(h as i64 * r, kind, a.clone());
            }
            for (v, &e) in m.exponents.iter().enumerate().filter(|(_, e)| **e > 0) {
                let pw = powers
                    .entry((v, e))
                    .or_insert_with(|| fields[v].pow(e).together());
                term = term.mul(pw);
            }
            sum = sum.add(&term);
        }
        g.push(sum.together());
    }
    Ok((0..n)
        .map(|i| {
            let h = (0..n).fold(Trig::zero(), |acc, j| {
                acc.add(&g[j].scale(&number(&modes.inverse[i][j])))
            });
            let w = number(&modes.frequencies[i]);
            let mean = |kind| {
                h.mul(&Trig::single(p[i], kind, Atom::num(1)))
                    .terms
                    .get(&(0, Kind::Cos))
                    .cloned()
                    .unwrap_or_else(|| Atom::num(0))
            };
            [
                (-mean(Kind::Sin) / &w).together(),
                (mean(Kind::Cos) / &w).together(),
            ]
        })
        .collect())
}

/// The Cartesian flow in polar form: (daᵢ/dT, aᵢ dβᵢ/dT) as polynomials in
/// the angles.
fn polar_form(
    flow: &[[Atom; 2]],
    cartesian: &[[String; 2]],
    polar: &[[String; 2]],
) -> Vec<[Angles; 2]> {
    let n = flow.len();
    let names: Vec<String> = cartesian.iter().flatten().cloned().collect();
    let vars: Vec<Atom> = names.iter().map(|v| var(v)).collect();
    let trig = |i: usize, kind| Angles::single(n, i, kind);
    let to_angles = |f: &Atom| {
        let mut out = Angles::default();
        for (key, c) in f.expand().coefficient_list::<u8>(&vars).iter() {
            let e = crate::symbolic::monomial_exponents(key, &names).unwrap_or_default();
            let mut t = Angles::constant(n, c.clone());
            for (i, [a_i, _]) in polar.iter().enumerate() {
                let (ex, ey) = (
                    e.get(2 * i).copied().unwrap_or(0),
                    e.get(2 * i + 1).copied().unwrap_or(0),
                );
                for _ in 0..ex {
                    t = t.mul(&trig(i, Kind::Cos));
                }
                for _ in 0..ey {
                    t = t.mul(&trig(i, Kind::Sin));
                }
                let a = var(a_i).pow(Atom::num(i64::from(ex + ey)));
                t = Angles {
                    terms: t.terms.into_iter().map(|(h, c)| (h, c * &a)).collect(),
                };
            }
            out = out.plus(&t);
        }
        out
    };
    flow.iter()
        .enumerate()
        .map(|(i, [fx, fy])| {
            let (fx, fy) = (to_angles(fx), to_angles(fy));
            let (c, s) = (trig(i, Kind::Cos), trig(i, Kind::Sin));
            let radial = c.mul(&fx).plus(&s.mul(&fy)).together();
            let minus = Angles::constant(n, Atom::num(-1));
            let angular = c.mul(&fy).plus(&s.mul(&fx).mul(&minus)).together();
            [radial, angular]
        })
        .collect()
}

/// qⱼ = Σᵢ Φⱼᵢ aᵢ cos(ωᵢτ − βᵢ).
fn reconstitution(modes: &Modes, polar: &[[String; 2]], time: &str) -> Vec<Atom> {
    modes
        .shapes
        .iter()
        .map(|row| {
            row.iter().enumerate().fold(Atom::num(0), |acc, (i, phi)| {
                let w = crate::expr::fmt_rational(&modes.frequencies[i]);
                let c = crate::symbolic::parse(&format!("cos(({w})*{time} - {})", polar[i][1]));
                acc + number(phi) * var(&polar[i][0]) * c
            })
        })
        .collect()
}

/// The quadratic integrals I = Σ cᵢ (Xᵢ² + Yᵢ²) = Σ cᵢ aᵢ²: dI/dT = 0
/// identically is linear in c, solved exactly over the parameters' field.
fn invariants(flow: &[[Atom; 2]], cartesian: &[[String; 2]], polar: &[[String; 2]]) -> Vec<Atom> {
    let n = flow.len();
    let names: Vec<String> = cartesian.iter().flatten().cloned().collect();
    let vars: Vec<Atom> = names.iter().map(|v| var(v)).collect();
    // column i: Xᵢ dXᵢ/dT + Yᵢ dYᵢ/dT, by its monomials in X, Y
    let mut rows: std::collections::BTreeMap<String, Vec<Atom>> = Default::default();
    for (i, [fx, fy]) in flow.iter().enumerate() {
        let d = (var(&cartesian[i][0]) * fx + var(&cartesian[i][1]) * fy).expand();
        for (key, c) in d.coefficient_list::<u8>(&vars).iter() {
            rows.entry(key.to_string())
                .or_insert_with(|| vec![Atom::num(0); n])[i] = c.together();
        }
    }
    let rows: Vec<Vec<Atom>> = rows.into_values().collect();
    crate::symbolic::null_space(&rows, n)
        .into_iter()
        .map(|c| {
            c.iter().enumerate().fold(Atom::num(0), |acc, (i, ci)| {
                acc + ci * var(&polar[i][0]).pow(Atom::num(2))
            })
        })
        .collect()
}
