//! The hierarchy solved order by order, and within an order block by block.
//!
//! The O(1) equations qᵢ'' = Σⱼ Kᵢⱼ qⱼ + F₀ᵢ(q, q', τ) define which unknowns
//! each coordinate needs (Kᵢⱼ ≠ 0, or qⱼ in a monomial of F₀ᵢ); the strongly
//! connected components of that graph, dependencies first, are the blocks.
//! In block B the O(1) monomials are at most linear in B's coordinates, so
//! around the known solution of the earlier blocks every order k reads
//!
//! q_{B,k}'' − (K_BB + J_B(τ)) q_{B,k} = g_{B,k}(τ),
//!
//! with J_B = ∂F₀_B/∂q_B on the O(1) solution (the same at every order) and
//! g known. The constant part of J_B joins K_BB; with no time-dependent part
//! left, each harmonic is solved exactly, (−n² − K′) cₙ = gₙ. A periodic
//! remainder J̃_B(τ) (a Hill operator) that vanishes with a bookkeeping
//! parameter p is solved as a series in p: x = Σⱼ pʲ xⱼ through p^K, with
//! xⱼ'' − K′ xⱼ = \[pʲ\] g + Σ_{l ≥ 1} \[pˡ\] J̃ xⱼ₋ₗ, each again harmonic by
//! harmonic. A coordinate without restoring term (K′ = 0 at n = 0) gains a
//! free constant at each order; it is fixed by the zero mean that the next
//! order's forcing of that coordinate must have, and substituted everywhere.

use super::blocks::{blocks, printed_monomial, settle, subs_trig};
use super::fourier::{Kind, Trig};
use super::powers::Powers;
use super::{Monomial, PerturbationError, Resonance, evaluate, state_series};
use crate::symbolic::{Printer, Style, symbols, var};
use std::collections::BTreeMap;
use symbolica::atom::{Atom, AtomCore};

/// Options of the solver.
///
/// ```
/// use pendula::SolveOptions;
/// // a model's `[solve] parametric = "b:2"` is its default
/// let m = pendula::Model::load("derivations/spring_body_ellipse.toml".as_ref()).unwrap();
/// assert_eq!(SolveOptions::of_model(&m).parametric, Some(("b".into(), 2)));
/// assert_eq!(SolveOptions::parse_parametric("alpha:3").unwrap(), ("alpha".into(), 3));
/// assert!(SolveOptions::parse_parametric("alpha:x").is_err());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SolveOptions {
    /// A parameter p and an order K: operators with periodic coefficients
    /// that vanish at p = 0 are solved as series in p through p^K.
    pub parametric: Option<(String, u32)>,
    /// Harmonics H of the harmonic balance used for operators with periodic
    /// coefficients when every coefficient is a number (the parameters
    /// substituted) and no `parametric` is given.
    pub harmonic_balance: Option<u32>,
}

impl SolveOptions {
    /// `NAME:ORDER` (ORDER a whole number, at most 12) as a `parametric`.
    pub fn parse_parametric(s: &str) -> Result<(String, u32), crate::model::ParametricError> {
        let p: crate::model::Parametric = s.parse()?;
        Ok((p.name, p.order))
    }

    /// The options of a model by default: its `[solve] parametric`.
    pub fn of_model(m: &crate::model::Model) -> SolveOptions {
        SolveOptions {
            parametric: m.parametric.as_ref().map(|p| (p.name.clone(), p.order)),
            ..Default::default()
        }
    }
}

/// How one order of one coordinate was solved.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// A constant-coefficient operator, harmonic by harmonic, exactly.
    Harmonic,
    /// An operator with periodic coefficients (a Hill equation), as a series
    /// in `parameter` cut after `parameter^order`.
    ParametricSeries {
        /// The bookkeeping parameter p.
        parameter: String,
        /// The highest power of p kept.
        order: u32,
    },
    /// An operator with periodic coefficients at numeric parameter values,
    /// by harmonic balance (Hill's method) truncated at `harmonics`.
    HarmonicBalance {
        /// The truncation H.
        harmonics: u32,
        /// The largest change of a coefficient from H to 2H harmonics,
        /// relative to the largest coefficient: the error estimate.
        change: f64,
    },
}

impl Method {
    /// `harmonic` or `series in b through b^2`.
    pub fn describe(&self) -> String {
        match self {
            Method::Harmonic => "harmonic".to_string(),
            Method::ParametricSeries { parameter, order } => {
                format!("series in {parameter} through {parameter}^{order}")
            }
            Method::HarmonicBalance { harmonics, change } => format!(
                "harmonic balance with {harmonics} harmonics (relative change to {}: {change:.1e})",
                2 * harmonics
            ),
        }
    }
}

/// −n² − K′ of a block at one harmonic, its determinant, whether it vanishes.
pub(super) type Harmonic = (Vec<Vec<Atom>>, Atom, bool);

/// The harmonic operators by (block, harmonic), built once.
pub(super) type Operators = BTreeMap<(usize, u32), Harmonic>;

/// What the reader of a solution must know about one order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Note {
    /// The order concerned.
    pub order: i64,
    /// The note.
    pub text: String,
    /// Whether one order more of the hierarchy would settle it.
    pub open: bool,
}

/// One block's operator q'' − C q' − (K′ + J̃(τ)) q.
pub(super) struct Block {
    pub(super) rows: Vec<usize>,
    /// K′ = K_BB + the constant part of J_B.
    pub(super) stiffness: Vec<Vec<Atom>>,
    /// C = C_BB, the velocities' constant coefficients (0 without dissipation).
    pub(super) damping: Vec<Vec<Atom>>,
    /// J̃: the time-dependent part of J_B (empty Trigs when none).
    pub(super) periodic: Vec<Vec<Trig>>,
}

impl Block {
    fn is_parametric(&self) -> bool {
        self.periodic.iter().flatten().any(|t| !t.terms.is_empty())
    }

    /// Whether the velocities enter the operator (dissipation, gyroscopic terms).
    pub(super) fn is_damped(&self) -> bool {
        self.damping.iter().flatten().any(|c| !c.is_zero())
    }
}

/// A constant of integration not yet fixed: coordinate, order, its symbol.
pub(super) struct Free {
    pub(super) coordinate: usize,
    pub(super) order: i64,
    pub(super) symbol: String,
}

/// Everything the hierarchy produces.
pub(super) struct Solved {
    pub orders: Vec<Vec<Trig>>,
    pub methods: Vec<Vec<Method>>,
    pub resonances: Vec<Resonance>,
    pub notes: Vec<Note>,
}

/// Context of one solve: the pieces every order uses.
pub(super) struct Hierarchy<'a> {
    pub n: usize,
    pub top: i64,
    pub time: &'a str,
    pub coordinates: &'a [String],
    pub state: &'a [String],
    pub stiffness: &'a [Vec<Atom>],
    pub damping: &'a [Vec<Atom>],
    /// O(1) monomials per coordinate.
    pub order0: Vec<Vec<Monomial>>,
    /// Higher orders: per coordinate (m, monomials), m ≥ 1.
    pub higher: Vec<Vec<(i64, Vec<Monomial>)>>,
    pub options: &'a SolveOptions,
    /// Solve the top order only as far as it fixes the free constants of
    /// the order below (the caller keeps the orders below the top).
    pub top_for_constants: bool,
}

impl Hierarchy<'_> {
    /// Whether coordinate i's O(1) equation involves coordinate j.
    fn dependencies(&self) -> Vec<Vec<bool>> {
        let n = self.n;
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        i != j
                            && (!self.stiffness[i][j].is_zero()
                                || !self.damping[i][j].is_zero()
                                || self.order0[i]
                                    .iter()
                                    .any(|m| m.exponents[2 * j] > 0 || m.exponents[2 * j + 1] > 0))
                    })
                    .collect()
            })
            .collect()
    }

    /// The operator of block `rows` from the O(1) solution of the earlier blocks.
    fn operator(&self, rows: &[usize], level0: &[Vec<Trig>]) -> Result<Block, PerturbationError> {
        let known = state_series(level0);
        let b = rows.len();
        let mut j_op = vec![vec![Trig::zero(); b]; b];
        for (bi, &i) in rows.iter().enumerate() {
            for m in &self.order0[i] {
                let degree: u32 = rows
                    .iter()
                    .map(|&j| m.exponents[2 * j] + m.exponents[2 * j + 1])
                    .sum();
                if degree == 0 {
                    continue;
                }
                let velocity = rows.iter().any(|&j| m.exponents[2 * j + 1] > 0);
                if degree > 1 || velocity {
                    return Err(PerturbationError::NonlinearCoupling {
                        coordinate: self.coordinates[i].clone(),
                        term: printed_monomial(self.state, m, self.time),
                    });
                }
                let (bj, &j) = rows
                    .iter()
                    .enumerate()
                    .find(|(_, j)| m.exponents[2 * **j] == 1)
                    .expect("degree 1 in the block");
                let mut rest = m.exponents.clone();
                rest[2 * j] = 0;
                let mono = Monomial {
                    exponents: rest,
                    coefficient: m.coefficient.clone(),
                };
                let v = evaluate(std::slice::from_ref(&mono), &known, 0).swap_remove(0);
                j_op[bi][bj] = j_op[bi][bj].add(&v).together();
            }
        }
        let mut stiffness = vec![vec![Atom::num(0); b]; b];
        let mut periodic = vec![vec![Trig::zero(); b]; b];
        for bi in 0..b {
            for bj in 0..b {
                let mut per = j_op[bi][bj].clone();
                let k0 = &self.stiffness[rows[bi]][rows[bj]];
                stiffness[bi][bj] = match per.terms.remove(&(0, Kind::Cos)) {
                    Some(c) => (k0 + c).together(),
                    None => k0.clone(),
                };
                periodic[bi][bj] = per;
            }
        }
        let damping = rows
            .iter()
            .map(|&i| rows.iter().map(|&j| self.damping[i][j].clone()).collect())
            .collect();
        Ok(Block {
            rows: rows.to_vec(),
            stiffness,
            damping,
            periodic,
        })
    }

    /// Solve the whole hierarchy.
    pub fn solve(&self) -> Result<Solved, PerturbationError> {
        let n = self.n;
        let blocks = blocks(&self.dependencies());
        // a monomial of order m is needed through level top − m
        let mut powers = Powers::new(self.higher.iter().flatten().flat_map(|(m, monos)| {
            monos
                .iter()
                .map(move |mono| (&mono.exponents, (self.top - m).max(0) as usize))
        }));
        let mut operators: Vec<Option<Block>> = (0..blocks.len()).map(|_| None).collect();
        let mut dets: Operators = BTreeMap::new();
        let mut orders: Vec<Vec<Trig>> = vec![Vec::new(); n];
        let mut methods: Vec<Vec<Method>> = vec![Vec::new(); n];
        let mut resonances: Vec<Resonance> = Vec::new();
        let mut notes = Vec::new();
        let mut free: Vec<Free> = Vec::new();
        for k in 0..=self.top {
            if k > 0 {
                powers.extend(&state_series(&orders), (k - 1) as usize);
            }
            // the forcing from the orders m ≥ 1: known before the order starts
            let mut higher: Vec<Trig> = vec![Trig::zero(); n];
            for (i, h) in higher.iter_mut().enumerate() {
                for (m, monos) in &self.higher[i] {
                    if *m > k {
                        continue;
                    }
                    let d = (k - m) as usize;
                    for mono in monos {
                        if mono.exponents.iter().all(|&e| e == 0) {
                            if d == 0 {
                                *h = h.add(&mono.coefficient);
                            }
                            continue;
                        }
                        let p = powers.coefficient(&mono.exponents, d);
                        if !p.terms.is_empty() {
                            *h = h.add(&p.mul(&mono.coefficient));
                        }
                    }
                }
            }
            let mut current: Vec<Option<Trig>> = vec![None; n];
            for (bidx, rows) in blocks.iter().enumerate() {
                if self.top_for_constants && k == self.top && free.iter().all(|f| f.order == k) {
                    break;
                }
                // the orders through k − 1, and order k of the solved blocks
                let partial: Vec<Vec<Trig>> = (0..n)
                    .map(|i| {
                        let mut o = orders[i].clone();
                        o.push(current[i].clone().unwrap_or_default());
                        o
                    })
                    .collect();
                if operators[bidx].is_none() {
                    let level0: Vec<Vec<Trig>> =
                        partial.iter().map(|o| vec![o[0].clone()]).collect();
                    operators[bidx] = Some(self.operator(rows, &level0)?);
                }
                let known = state_series(&partial);
                let mut g: Vec<Trig> = Vec::with_capacity(rows.len());
                for &i in rows {
                    let mut gi = higher[i].clone();
                    for (j, cj) in current.iter().enumerate() {
                        if !rows.contains(&j) && !self.stiffness[i][j].is_zero() {
                            let cj = cj.as_ref().expect("dependencies are solved first");
                            gi = gi.add(&cj.scale(&self.stiffness[i][j]));
                        }
                        if !rows.contains(&j) && !self.damping[i][j].is_zero() {
                            let cj = cj.as_ref().expect("dependencies are solved first");
                            gi = gi.add(&cj.derivative().scale(&self.damping[i][j]));
                        }
                    }
                    // O(1) monomials at order k, this block's order k set to zero
                    let r = evaluate(&self.order0[i], &known, k as usize).swap_remove(k as usize);
                    g.push(gi.add(&r));
                }
                // the mean this block's coordinate must have fixes a free constant
                let op = operators[bidx].as_ref().expect("built above");
                // numbers, but for the free constants the forcing is affine in
                let numeric = || {
                    let free_only = |c: &Atom| {
                        symbols(c)
                            .iter()
                            .all(|n| free.iter().any(|f| f.symbol == *n))
                    };
                    op.stiffness.iter().flatten().all(|e| symbols(e).is_empty())
                        && op
                            .periodic
                            .iter()
                            .flatten()
                            .all(|t| t.terms.values().all(|c| symbols(c).is_empty()))
                        && g.iter().all(|t| t.terms.values().all(free_only))
                };
                if op.is_parametric() && op.is_damped() {
                    return Err(PerturbationError::TimeDependentOperator {
                        coordinate: self.coordinates[rows[0]].clone(),
                        term: "a periodic coefficient next to damping (damped Hill operators are not solved)".into(),
                    });
                }
                let (x, method) = if op.is_parametric()
                    && self.options.parametric.is_none()
                    && let Some(h) = self.options.harmonic_balance
                    && numeric()
                {
                    let constants: Vec<String> = free.iter().map(|f| f.symbol.clone()).collect();
                    let (x, change) = self.balance(op, &g, h, &constants)?;
                    (
                        x,
                        Method::HarmonicBalance {
                            harmonics: h,
                            change,
                        },
                    )
                } else if op.is_parametric() {
                    let Some((p, order)) = self.options.parametric.clone() else {
                        let (bi, bj) = (0..rows.len())
                            .flat_map(|a| (0..rows.len()).map(move |b| (a, b)))
                            .find(|&(a, b)| !op.periodic[a][b].terms.is_empty())
                            .expect("parametric");
                        let term = Printer::new(self.state.to_vec())
                            .print(&op.periodic[bi][bj].to_atom(self.time), Style::Plain);
                        return Err(PerturbationError::TimeDependentOperator {
                            coordinate: self.coordinates[rows[bi]].clone(),
                            term: format!(
                                "({term})*{} (a Hill operator: solve it as a series in a parameter it vanishes with, or at given parameter values)",
                                self.coordinates[rows[bj]]
                            ),
                        });
                    };
                    let x =
                        self.parametric(op, &g, &p, order, k, bidx, &mut dets, &mut resonances)?;
                    (
                        x,
                        Method::ParametricSeries {
                            parameter: p,
                            order,
                        },
                    )
                } else {
                    let fixed = self.fix_free(rows, &g, &mut free)?;
                    if let Some((symbol, value)) = fixed {
                        settle(
                            &symbol,
                            &value,
                            &mut orders,
                            &mut current,
                            [&mut higher, &mut g],
                            &mut powers,
                            &mut operators,
                            &mut dets,
                        );
                    }
                    // a constant of order k − 1 that this order's mean does not fix
                    // stays arbitrary: a family of periodic solutions, 0 chosen
                    if rows.len() == 1 {
                        let mean = g[0].terms.get(&(0, Kind::Cos)).cloned();
                        while let Some(pos) = free.iter().position(|f| {
                            f.coordinate == rows[0]
                                && f.order < k
                                && !mean
                                    .as_ref()
                                    .is_some_and(|m| symbols(m).contains(&f.symbol))
                        }) {
                            let f = free.remove(pos);
                            settle(
                                &f.symbol,
                                &Atom::num(0),
                                &mut orders,
                                &mut current,
                                [&mut higher, &mut g],
                                &mut powers,
                                &mut operators,
                                &mut dets,
                            );
                            notes.push(Note {
                                order: f.order,
                                text: format!(
                                    "the constant part of {}_{} is arbitrary (the equations have a family of periodic solutions): set to 0",
                                    self.coordinates[f.coordinate], f.order
                                ),
                                open: false,
                            });
                        }
                    }
                    let op = operators[bidx].as_ref().expect("built above");
                    let mut x = self.harmonic(op, &g, k, bidx, &mut dets, &mut resonances)?;
                    // a coordinate without restoring term: a free constant
                    if rows.len() == 1 && dets.get(&(bidx, 0)).is_some_and(|d| d.2) {
                        let symbol = format!("pendula_free_{}_{k}", rows[0]);
                        x[0].add_term(0, Kind::Cos, var(&symbol));
                        free.push(Free {
                            coordinate: rows[0],
                            order: k,
                            symbol,
                        });
                    }
                    (x, Method::Harmonic)
                };
                for (bi, &i) in rows.iter().enumerate() {
                    current[i] = Some(x[bi].clone());
                    methods[i].push(method.clone());
                }
            }
            // (blocks skipped at the top: zero, dropped by the caller)
            for (o, c) in orders.iter_mut().zip(current) {
                o.push(c.unwrap_or_default());
            }
            for (i, m) in methods.iter_mut().enumerate() {
                if m.len() < orders[i].len() {
                    m.push(Method::Harmonic);
                }
            }
        }
        // constants the last order leaves open: the next order would fix them
        for f in free {
            for o in orders.iter_mut().flatten() {
                *o = subs_trig(o, &f.symbol, &Atom::num(0));
            }
            notes.push(Note {
                order: f.order,
                text: format!(
                    "the constant part of {}_{} is not fixed at this order (the zero mean of order {}'s forcing fixes it): set to 0",
                    self.coordinates[f.coordinate],
                    f.order,
                    f.order + 1
                ),
                open: true,
            });
        }
        resonances.sort_by_key(|r| r.harmonic);
        Ok(Solved {
            orders,
            methods,
            resonances,
            notes,
        })
    }
}
