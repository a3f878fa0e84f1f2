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

use super::blocks::{blocks, printed_monomial, subs_trig};
use super::fourier::{Kind, Trig};
use super::order::{Order, Progress};
use super::powers::Powers;
use super::{Monomial, PerturbationError, Resonance, evaluate, monomials, state_series};
use crate::derive::expansion::{QuasiLinear, SeriesSystem};
use crate::symbolic::profile;
use crate::symbolic::{Printer, Style};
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
    pub(super) fn is_parametric(&self) -> bool {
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

/// The forcing monomials of orders 1 through `top`.
fn below(per: &[(i64, Vec<Monomial>)], top: i64) -> impl Iterator<Item = &(i64, Vec<Monomial>)> {
    per.iter().filter(move |(m, _)| *m <= top)
}

/// Context of one solve: the pieces every order uses.
pub(super) struct Hierarchy<'a> {
    pub n: usize,
    pub top: i64,
    pub time: &'a str,
    pub coordinates: &'a [String],
    pub state: Vec<String>,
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

impl<'a> Hierarchy<'a> {
    /// The hierarchy of a series system in quasilinear form: the forcing
    /// split into its O(1) monomials and those of the orders m ≥ 1.
    pub fn of(
        series: &'a SeriesSystem,
        quasi: &'a QuasiLinear,
        options: &'a SolveOptions,
        top_for_constants: bool,
    ) -> Result<Hierarchy<'a>, PerturbationError> {
        let sys = &series.system;
        if sys.large_parameter == crate::model::NO_LARGE_PARAMETER {
            return Err(PerturbationError::NoLargeParameter);
        }
        let n = sys.coordinates.len();
        let state = crate::symbolic::names::interleaved_state(&sys.coordinates);
        // forcing monomials per coordinate: O(1), and the orders m ≥ 1
        let mut order0: Vec<Vec<Monomial>> = Vec::with_capacity(n);
        let mut higher: Vec<Vec<(i64, Vec<Monomial>)>> = Vec::with_capacity(n);
        for (i, f) in quasi.forcing.iter().enumerate() {
            let q = &sys.coordinates[i];
            let (mut zero, mut per) = (Vec::new(), Vec::new());
            for (k, a) in f {
                if *k < 0 {
                    return Err(PerturbationError::NegativeOrder {
                        coordinate: q.clone(),
                        order: *k,
                        term: Printer::new(state.iter().cloned()).print(a, Style::Plain),
                    });
                }
                let monos = monomials(a, &state, &sys.time, q, *k)?;
                if *k == 0 {
                    zero.extend(monos);
                } else {
                    per.push((*k, monos));
                }
            }
            order0.push(zero);
            higher.push(per);
        }
        Ok(Hierarchy {
            n,
            top: series.order,
            time: &sys.time,
            coordinates: &sys.coordinates,
            state,
            stiffness: &quasi.stiffness,
            damping: &quasi.damping,
            order0,
            higher,
            options,
            top_for_constants,
        })
    }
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
    pub(super) fn operator(
        &self,
        rows: &[usize],
        level0: &[Vec<Trig>],
    ) -> Result<Block, PerturbationError> {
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
                        term: printed_monomial(&self.state, m, self.time),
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

    /// Each monomial of order m ≥ 1 with the level it is needed through, top − m.
    fn needed(&self) -> impl Iterator<Item = (&Vec<u32>, usize)> {
        self.higher.iter().flatten().flat_map(move |(m, monos)| {
            monos
                .iter()
                .map(move |mono| (&mono.exponents, (self.top - m).max(0) as usize))
        })
    }

    /// Solve the whole hierarchy, order by order and block by block
    /// ([`super::order`]).
    pub fn solve(&self) -> Result<Solved, PerturbationError> {
        let mut s = self.start();
        self.run(&mut s, 0)?;
        Ok(self.finish(s))
    }

    /// Nothing solved yet.
    pub fn start(&self) -> Progress {
        let n = self.n;
        let blocks = blocks(&self.dependencies());
        Progress {
            orders: vec![Vec::new(); n],
            methods: vec![Vec::new(); n],
            resonances: Vec::new(),
            notes: Vec::new(),
            free: Vec::new(),
            powers: Powers::new(self.needed()),
            operators: (0..blocks.len()).map(|_| None).collect(),
            blocks,
            dets: BTreeMap::new(),
        }
    }

    /// Whether this hierarchy is `lower` carried one order further: the same
    /// O(1) operator and the same forcing at every order `lower` has, so
    /// that `lower`'s progress is this one's through `lower.top`.
    pub fn extends(&self, lower: &Hierarchy<'_>) -> bool {
        self.top == lower.top + 1
            && self.coordinates == lower.coordinates
            && self.stiffness == lower.stiffness
            && self.damping == lower.damping
            && self.order0 == lower.order0
            && self.higher.len() == lower.higher.len()
            && (self.higher.iter().zip(&lower.higher))
                .all(|(a, b)| below(a, lower.top).eq(below(b, lower.top)))
    }

    /// `lower`'s progress through its top, taken over by this hierarchy
    /// (which [`Self::extends`] it): the powers of the state widened to
    /// the levels one order more needs, those already computed kept.
    pub fn adopt(&self, mut s: Progress) -> Progress {
        let reached = s.orders.first().map_or(0, Vec::len) as i64 - 2;
        let state = state_series(&s.orders);
        let old = std::mem::replace(&mut s.powers, Powers::new(std::iter::empty()));
        s.powers = old.widen(self.needed(), &state, reached);
        s
    }

    /// Orders `from` through the top on `s`, which holds the orders below `from`.
    pub fn run(&self, s: &mut Progress, from: i64) -> Result<(), PerturbationError> {
        let n = self.n;
        for k in from..=self.top {
            if k > 0 {
                profile::timed(
                    || format!("order {k}: powers of the solved orders"),
                    || s.powers.extend(&state_series(&s.orders), (k - 1) as usize),
                );
            }
            let mut o = Order {
                k,
                higher: profile::timed(
                    || format!("order {k}: forcing of the higher monomials"),
                    || self.higher_forcing(k, &s.powers),
                ),
                current: vec![None; n],
            };
            for bidx in 0..s.blocks.len() {
                if self.top_for_constants && k == self.top && s.free.iter().all(|f| f.order == k) {
                    break;
                }
                let rows = s.blocks[bidx].clone();
                profile::timed(
                    || {
                        let qs: Vec<&str> =
                            rows.iter().map(|&i| self.coordinates[i].as_str()).collect();
                        format!("order {k}: block {}", qs.join(","))
                    },
                    || self.solve_block(s, &mut o, bidx, &rows),
                )?;
            }
            // (blocks skipped at the top: zero, dropped by the caller)
            for (x, c) in s.orders.iter_mut().zip(o.current) {
                x.push(c.unwrap_or_default());
            }
            for (i, m) in s.methods.iter_mut().enumerate() {
                if m.len() < s.orders[i].len() {
                    m.push(Method::Harmonic);
                }
            }
        }
        Ok(())
    }

    /// The solution from the progress through the top: the constants still
    /// open set to 0, each with a note.
    pub fn finish(&self, s: Progress) -> Solved {
        let Progress {
            mut orders,
            methods,
            mut resonances,
            mut notes,
            free,
            ..
        } = s;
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
        Solved {
            orders,
            methods,
            resonances,
            notes,
        }
    }
}
