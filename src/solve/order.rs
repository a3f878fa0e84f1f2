//! One order of the hierarchy, block by block: the per-order context and the
//! method slot. Each block's order k is solved by one [`Solver`], chosen from
//! its operator and forcing:
//!
//! - [`Solver::Harmonic`]: constant coefficients, harmonic by harmonic
//!   (and the free constants of coordinates without restoring term);
//! - [`Solver::Series`]: a Hill operator as a series in a parameter it vanishes with;
//! - [`Solver::Balance`]: a Hill operator at numeric values, by harmonic balance.
//!
//! A new method is a variant and one function over [`Progress`] and [`Order`].
//! Methods that change the whole hierarchy rather than one block (a frequency
//! series: [`super::lindstedt`]) run their own order loop on the same pieces.

use super::blocks::subs_trig;
use super::fourier::{Kind, Trig};
use super::hierarchy::{Block, Free, Hierarchy, Method, Note, Operators};
use super::powers::Powers;
use super::{PerturbationError, Resonance, evaluate, state_series};
use crate::symbolic::{Printer, Style, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore};

/// What the hierarchy has solved so far, and the caches every order shares.
pub(super) struct Progress {
    pub(super) orders: Vec<Vec<Trig>>,
    pub(super) methods: Vec<Vec<Method>>,
    pub(super) resonances: Vec<Resonance>,
    pub(super) notes: Vec<Note>,
    /// Constants of integration not fixed yet.
    pub(super) free: Vec<Free>,
    /// Powers of the state series, for the forcing of the orders m ≥ 1.
    pub(super) powers: Powers,
    /// The blocks (rows of the coupled coordinates), dependencies first.
    pub(super) blocks: Vec<Vec<usize>>,
    /// Each block's operator, built at its first order.
    pub(super) operators: Vec<Option<Block>>,
    /// The harmonic operators by (block, harmonic).
    pub(super) dets: Operators,
}

/// The order k being solved.
pub(super) struct Order {
    pub(super) k: i64,
    /// The forcing from the orders m ≥ 1, per coordinate.
    pub(super) higher: Vec<Trig>,
    /// Order k of the blocks solved so far.
    pub(super) current: Vec<Option<Trig>>,
}

/// How one block's order is solved.
enum Solver {
    /// Constant coefficients, harmonic by harmonic.
    Harmonic,
    /// A Hill operator as a series in a parameter through a power.
    Series(String, u32),
    /// A Hill operator at numeric values with H harmonics.
    Balance(u32),
}

impl Progress {
    /// A constant now known, substituted in the orders solved.
    fn settle_orders(&mut self, symbol: &str, value: &Atom) {
        for x in self.orders.iter_mut().flatten() {
            *x = subs_trig(x, symbol, value);
        }
    }

    /// A constant of integration now known (or chosen): substitute it in
    /// everything solved or cached (but the block's forcing, done already),
    /// and drop the harmonic operators of blocks whose stiffness it entered.
    fn settle(&mut self, symbol: &str, value: &Atom, o: &mut Order) {
        let put = |x: &mut Trig| *x = subs_trig(x, symbol, value);
        self.settle_orders(symbol, value);
        o.current.iter_mut().flatten().for_each(put);
        o.higher.iter_mut().for_each(put);
        self.powers.substitute(symbol, value);
        for (bi, b) in self.operators.iter_mut().enumerate() {
            let Some(b) = b else { continue };
            for t in b.periodic.iter_mut().flatten() {
                *t = subs_trig(t, symbol, value);
            }
            if b.stiffness
                .iter()
                .flatten()
                .any(|e| symbols(e).contains(symbol))
            {
                for e in b.stiffness.iter_mut().flatten() {
                    *e = subs(e, symbol, value).together();
                }
                self.dets.retain(|key, _| key.0 != bi);
            }
        }
    }
}

impl Hierarchy<'_> {
    /// The forcing of order k from the orders m ≥ 1 (known before it starts).
    pub(super) fn higher_forcing(&self, k: i64, powers: &Powers) -> Vec<Trig> {
        let mut higher: Vec<Trig> = vec![Trig::zero(); self.n];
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
        higher
    }

    /// Solve block `bidx` (coordinates `rows`) at order `o.k`.
    pub(super) fn solve_block(
        &self,
        s: &mut Progress,
        o: &mut Order,
        bidx: usize,
        rows: &[usize],
    ) -> Result<(), PerturbationError> {
        let k = o.k;
        // the orders through k − 1, and order k of the solved blocks
        let partial: Vec<Vec<Trig>> = (0..self.n)
            .map(|i| {
                let mut x = s.orders[i].clone();
                x.push(o.current[i].clone().unwrap_or_default());
                x
            })
            .collect();
        if s.operators[bidx].is_none() {
            let level0: Vec<Vec<Trig>> = partial.iter().map(|x| vec![x[0].clone()]).collect();
            s.operators[bidx] = Some(self.operator(rows, &level0)?);
        }
        let known = state_series(&partial);
        let mut g: Vec<Trig> = Vec::with_capacity(rows.len());
        for &i in rows {
            let mut gi = o.higher[i].clone();
            for (j, cj) in o.current.iter().enumerate() {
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
        let started = crate::symbolic::profile::enabled().then(std::time::Instant::now);
        let (x, method) = match self.solver(s, rows, bidx, &g)? {
            Solver::Balance(h) => {
                let constants: Vec<String> = s.free.iter().map(|f| f.symbol.clone()).collect();
                let op = s.operators[bidx].as_ref().expect("built above");
                let (x, change) = self.balance(op, &g, h, &constants)?;
                let method = Method::HarmonicBalance {
                    harmonics: h,
                    change,
                };
                (x, method)
            }
            Solver::Series(p, order) => {
                let op = s.operators[bidx].as_ref().expect("built above");
                let x =
                    self.parametric(op, &g, &p, order, k, bidx, &mut s.dets, &mut s.resonances)?;
                let method = Method::ParametricSeries {
                    parameter: p,
                    order,
                };
                (x, method)
            }
            Solver::Harmonic => (self.by_harmonics(s, o, bidx, rows, g)?, Method::Harmonic),
        };
        if let Some(t) = started {
            // the rest of the block's time is its operator and forcing
            eprintln!(
                "profile: order {k}: block {}: solve ({}) {:.3}",
                rows.iter()
                    .map(|&i| self.coordinates[i].as_str())
                    .collect::<Vec<_>>()
                    .join(","),
                method.describe(),
                t.elapsed().as_secs_f64()
            );
        }
        for (bi, &i) in rows.iter().enumerate() {
            o.current[i] = Some(x[bi].clone());
            s.methods[i].push(method.clone());
        }
        Ok(())
    }

    /// The method of a block's order, from its operator and forcing `g`.
    fn solver(
        &self,
        s: &Progress,
        rows: &[usize],
        bidx: usize,
        g: &[Trig],
    ) -> Result<Solver, PerturbationError> {
        let op = s.operators[bidx].as_ref().expect("built before");
        if !op.is_parametric() {
            return Ok(Solver::Harmonic);
        }
        if op.is_damped() {
            return Err(PerturbationError::TimeDependentOperator {
                coordinate: self.coordinates[rows[0]].clone(),
                term:
                    "a periodic coefficient next to damping (damped Hill operators are not solved)"
                        .into(),
            });
        }
        // numbers, but for the free constants the forcing is affine in
        let free_only = |c: &Atom| {
            symbols(c)
                .iter()
                .all(|n| s.free.iter().any(|f| f.symbol == *n))
        };
        let numeric = op.stiffness.iter().flatten().all(|e| symbols(e).is_empty())
            && op
                .periodic
                .iter()
                .flatten()
                .all(|t| t.terms.values().all(|c| symbols(c).is_empty()))
            && g.iter().all(|t| t.terms.values().all(free_only));
        match (&self.options.parametric, self.options.harmonic_balance) {
            (None, Some(h)) if numeric => Ok(Solver::Balance(h)),
            (Some((p, order)), _) => Ok(Solver::Series(p.clone(), *order)),
            (None, _) => {
                let (bi, bj) = (0..rows.len())
                    .flat_map(|a| (0..rows.len()).map(move |b| (a, b)))
                    .find(|&(a, b)| !op.periodic[a][b].terms.is_empty())
                    .expect("parametric");
                let term = Printer::new(self.state.to_vec())
                    .print(&op.periodic[bi][bj].to_atom(self.time), Style::Plain);
                Err(PerturbationError::TimeDependentOperator {
                    coordinate: self.coordinates[rows[bi]].clone(),
                    term: format!(
                        "({term})*{} (a Hill operator: solve it as a series in a parameter it vanishes with, or at given parameter values)",
                        self.coordinates[rows[bj]]
                    ),
                })
            }
        }
    }

    /// [`Solver::Harmonic`]: fix the free constants this order's mean
    /// decides, solve harmonic by harmonic, and open a free constant where
    /// the coordinate has no restoring term.
    fn by_harmonics(
        &self,
        s: &mut Progress,
        o: &mut Order,
        bidx: usize,
        rows: &[usize],
        mut g: Vec<Trig>,
    ) -> Result<Vec<Trig>, PerturbationError> {
        let k = o.k;
        // the constants this order settles, substituted below
        let mut settled: Vec<(String, Atom)> = Vec::new();
        if let Some(fixed) = self.fix_free(rows, &g, &mut s.free)? {
            settled.push(fixed);
        }
        // a constant of order k − 1 that this order's mean does not fix
        // stays arbitrary: a family of periodic solutions, 0 chosen
        if rows.len() == 1 {
            let mean = g[0].terms.get(&(0, Kind::Cos)).map(|m| {
                (settled.iter()).fold(m.clone(), |m, (symbol, value)| subs(&m, symbol, value))
            });
            while let Some(pos) = s.free.iter().position(|f| {
                f.coordinate == rows[0]
                    && f.order < k
                    && !mean
                        .as_ref()
                        .is_some_and(|m| symbols(m).contains(&f.symbol))
            }) {
                let f = s.free.remove(pos);
                s.notes.push(Note {
                    order: f.order,
                    text: format!(
                        "the constant part of {}_{} is arbitrary (the equations have a family of periodic solutions): set to 0",
                        self.coordinates[f.coordinate], f.order
                    ),
                    open: false,
                });
                settled.push((f.symbol, Atom::num(0)));
            }
        }
        // at the top order kept only for the constants: once they are fixed,
        // the rest of it (the forcing, every cache) is dropped, the orders
        // below kept
        let dropped =
            self.top_for_constants && k == self.top && s.free.iter().all(|f| f.order == k);
        crate::symbolic::profile::timed(
            || format!("order {k}: the constants settled"),
            || {
                for (symbol, value) in &settled {
                    if dropped {
                        s.settle_orders(symbol, value);
                    } else {
                        g.iter_mut().for_each(|x| *x = subs_trig(x, symbol, value));
                        s.settle(symbol, value, o);
                    }
                }
            },
        );
        if dropped {
            return Ok(vec![Trig::zero(); rows.len()]);
        }
        let op = s.operators[bidx].as_ref().expect("built before");
        let mut x = self.harmonic(op, &g, k, bidx, &mut s.dets, &mut s.resonances)?;
        // a coordinate without restoring term: a free constant
        if rows.len() == 1 && s.dets.get(&(bidx, 0)).is_some_and(|d| d.2) {
            let symbol = format!("pendula_free_{}_{k}", rows[0]);
            x[0].add_term(0, Kind::Cos, var(&symbol));
            s.free.push(Free {
                coordinate: rows[0],
                order: k,
                symbol,
            });
        }
        Ok(x)
    }
}
