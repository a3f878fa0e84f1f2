//! The strained hierarchy solved order by order (the maths in [`super`]).

use super::slaved::Slaved;
use super::{Amplitude, FreeOscillation, LimitCycle, LindstedtOptions};
use crate::derive::expansion::{QuasiLinear, SeriesSystem};
use crate::solve::blocks::subs_trig;
use crate::solve::fourier::{Kind, Trig};
use crate::solve::{Monomial, Note, PerturbationError, evaluate, monomials, series_mul};
use crate::symbolic::{Printer, Style, diff, rational, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore, AtomView};

/// The symbol of the first-harmonic amplitude correction of order j.
fn correction(j: usize) -> String {
    format!("pendula_amplitude_{j}")
}

/// The pieces of the strained equations every order uses.
struct Strained<'a> {
    coordinates: &'a [String],
    /// Cᵢⱼ of the O(1) velocities.
    damping: &'a [Vec<Atom>],
    /// Per coordinate: (m, monomials of Fₘ), m ≥ 1.
    higher: Vec<Vec<(i64, Vec<Monomial>)>>,
}

impl Strained<'_> {
    /// rₖ = −[εᵏ](ω² x'' − C ω x' − Σₘ εᵐ Fₘ(x, ω x')) with the order-k
    /// unknowns (qₖ, ωₖ) set to zero; K x contributes only through qₖ.
    fn forcing(&self, x: &[Vec<Trig>], omega: &[Atom], k: usize) -> Vec<Trig> {
        let pad = |s: &[Trig]| {
            let mut s = s.to_vec();
            s.resize(k + 1, Trig::zero());
            s
        };
        let om = pad(&omega
            .iter()
            .map(|w| Trig::constant(w.clone()))
            .collect::<Vec<_>>());
        let om2 = series_mul(&om, &om, k);
        let xs: Vec<Vec<Trig>> = x.iter().map(|o| pad(o)).collect();
        let velocities: Vec<Vec<Trig>> = xs
            .iter()
            .map(|o| series_mul(&om, &o.iter().map(Trig::derivative).collect(), k))
            .collect();
        let state: Vec<Vec<Trig>> = xs
            .iter()
            .zip(&velocities)
            .flat_map(|(a, b)| [a.clone(), b.clone()])
            .collect();
        (0..self.coordinates.len())
            .map(|i| {
                let acc: Vec<Trig> = xs[i].iter().map(|t| t.derivative().derivative()).collect();
                let mut e = series_mul(&om2, &acc, k).swap_remove(k);
                for (j, v) in velocities.iter().enumerate() {
                    if !self.damping[i][j].is_zero() {
                        e = e.add(&v[k].scale(&-&self.damping[i][j]));
                    }
                }
                for (m, monos) in &self.higher[i] {
                    if *m as usize <= k {
                        let d = k - *m as usize;
                        let f = evaluate(monos, &state, d).swap_remove(d);
                        e = e.add(&f.scale(&Atom::num(-1)));
                    }
                }
                e.scale(&Atom::num(-1)).together()
            })
            .collect()
    }
}

/// Solve the strained hierarchy through the series' order.
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::solve::lindstedt::{Amplitude, LindstedtOptions, lindstedt};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/simple_pendulum.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let d = pendula::derive(&m, &m.default_variant, 4).unwrap();
/// let options = LindstedtOptions::new("q", "A", Amplitude::Initial);
/// let free = lindstedt(&d.series, &d.quasilinear, &options).unwrap();
/// // θ₀ = A/μ: from T = 2π (1 + θ₀²/16 + 11 θ₀⁴/3072 + O(θ₀⁶)),
/// // ω = 2π/T = 1 − θ₀²/16 + (12 − 11) θ₀⁴/3072 + O(θ₀⁶)
/// let (a, mu) = (1.0, 10.0);
/// let theta: f64 = a / mu;
/// let exact = 1.0 - theta.powi(2) / 16.0 + theta.powi(4) / 3072.0;
/// let w = free.frequency_at(&[("A".to_string(), a), ("mu".to_string(), mu)].into()).unwrap();
/// assert!((w - exact).abs() < 1e-9, "{w} against {exact}");
/// ```
pub fn lindstedt(
    series: &SeriesSystem,
    quasi: &QuasiLinear,
    options: &LindstedtOptions,
) -> Result<FreeOscillation, PerturbationError> {
    let sys = &series.system;
    if sys.large_parameter == crate::model::NO_LARGE_PARAMETER {
        return Err(PerturbationError::NoLargeParameter);
    }
    let p = oscillator(sys, &options.coordinate)?;
    let state = crate::symbolic::names::interleaved_state(&sys.coordinates);
    let a_name = &options.amplitude;
    let phase = phase_name(sys, &state, a_name);
    let printer = Printer::new(state.iter().cloned());
    let w0 = check_leading(sys, quasi, p, &printer)?;
    let mut higher = Vec::with_capacity(sys.coordinates.len());
    for (i, f) in quasi.forcing.iter().enumerate() {
        let q = &sys.coordinates[i];
        let mut per = Vec::new();
        for (k, a) in f.iter().filter(|(k, _)| *k >= 1) {
            per.push((*k, monomials(a, &state, &sys.time, q, *k)?));
        }
        higher.push(per);
    }
    let reversible = reversible(quasi, &higher);
    let strained = Strained {
        coordinates: &sys.coordinates,
        damping: &quasi.damping,
        higher,
    };
    let mut slaved = Slaved::new(sys, quasi, p, &w0);
    let mut h = Progress::new(sys.coordinates.len(), p, a_name, &w0);
    let w02 = (&w0 * &w0).expand();
    for k in 1..=series.order.max(0) as usize {
        let mut r = strained.forcing(&h.x, &h.omega, k);
        h.solvability(&mut r, k, (a_name, &sys.coordinates[p]), &printer)?;
        let cos1 = coefficient(&r[p], Kind::Cos);
        let wk = (-(&cos1) / (Atom::num(2) * &w0 * &h.amp)).together();
        r[p].terms.remove(&(1, Kind::Cos));
        r[p].terms.remove(&(1, Kind::Sin));
        let mut qk = Trig::zero();
        for (&(n, kind), c) in &r[p].terms {
            let nn = Atom::num(1 - (n as i64) * (n as i64));
            qk.add_term(n as i64, kind, (c / (&w02 * nn)).together());
        }
        if !reversible {
            qk.add_term(1, Kind::Cos, var(&correction(k)));
            h.pending.push(k);
        } else if options.convention == Amplitude::Initial {
            qk.add_term(1, Kind::Cos, -at_zero(&qk));
        }
        let others = slaved.solve(&r, k as i64)?;
        for (i, o) in h.x.iter_mut().enumerate() {
            o.push(if i == p {
                qk.clone()
            } else {
                others[i].clone()
            });
        }
        h.omega.push(wk);
    }
    let top = series.order.max(0);
    let mut notes = h.close_pending(options.convention);
    let has_cycle = h.cycle.is_some();
    if !reversible && !has_cycle && top >= 1 {
        notes.push(Note {
            order: top,
            text: format!(
                "the model has velocity-odd terms but no solvability condition through order {top}: {a_name} stays free at these orders"
            ),
            open: false,
        });
    }
    let mut parameters = sys.parameters.clone();
    if !has_cycle {
        parameters.push(a_name.clone());
    }
    Ok(FreeOscillation {
        time: sys.time.clone(),
        phase,
        large_parameter: sys.large_parameter.clone(),
        coordinates: sys.coordinates.clone(),
        parameters,
        oscillator: p,
        amplitude: a_name.clone(),
        convention: options.convention,
        order: top,
        frequency: h.omega,
        orders: h.x,
        limit_cycle: h.cycle,
        resonances: slaved.resonances,
        notes,
    })
}

/// The index of the oscillating coordinate among the scaled ones.
fn oscillator(
    sys: &crate::derive::scaling::ScaledSystem,
    coordinate: &str,
) -> Result<usize, PerturbationError> {
    sys.coordinates
        .iter()
        .position(|q| q == coordinate)
        .ok_or_else(|| PerturbationError::NotOscillator {
            coordinate: coordinate.to_string(),
            what: format!(
                "it is not a scaled coordinate (those are {})",
                sys.coordinates.join(", ")
            ),
        })
}

/// The phase's name θ = ωτ: the first of theta, vartheta, phase not taken.
fn phase_name(sys: &crate::derive::scaling::ScaledSystem, state: &[String], a: &str) -> String {
    let taken: Vec<&String> = state
        .iter()
        .chain(&sys.parameters)
        .chain(std::iter::once(&sys.time))
        .collect();
    ["theta", "vartheta", "phase"]
        .into_iter()
        .find(|c| !taken.iter().any(|t| t == c) && a != *c)
        .expect("three distinct names")
        .to_string()
}

/// Time reversal τ → −τ maps the equations to themselves (no damping, every
/// term even in the velocities): then there is no limit cycle.
fn reversible(quasi: &QuasiLinear, higher: &[Vec<(i64, Vec<Monomial>)>]) -> bool {
    quasi.damping.iter().flatten().all(Atom::is_zero)
        && higher.iter().flatten().all(|(_, monos)| {
            monos.iter().all(|m| {
                m.exponents
                    .iter()
                    .skip(1)
                    .step_by(2)
                    .sum::<u32>()
                    .is_multiple_of(2)
            })
        })
}

/// The solution so far: each coordinate's orders, ω's, the amplitude
/// corrections not yet fixed, the limit cycle once found.
struct Progress {
    /// The oscillating coordinate's index.
    p: usize,
    x: Vec<Vec<Trig>>,
    omega: Vec<Atom>,
    pending: Vec<usize>,
    cycle: Option<LimitCycle>,
    /// The first-harmonic amplitude: A, or A₀ on a limit cycle.
    amp: Atom,
}

impl Progress {
    /// Order 0: x_p = A cos θ, the others zero, ω = ω₀.
    fn new(n: usize, p: usize, a_name: &str, w0: &Atom) -> Self {
        let a = var(a_name);
        let x = (0..n)
            .map(|i| {
                vec![if i == p {
                    Trig::single(1, Kind::Cos, a.clone())
                } else {
                    Trig::zero()
                }]
            })
            .collect();
        Progress {
            p,
            x,
            omega: vec![w0.clone()],
            pending: Vec::new(),
            cycle: None,
            amp: a,
        }
    }

    /// The sin θ coefficient of rₖ must vanish: its first appearance fixes
    /// the limit cycle's amplitude A₀, later ones the pending amplitude
    /// corrections; the value found is substituted everywhere.
    fn solvability(
        &mut self,
        r: &mut [Trig],
        k: usize,
        (a_name, coordinate): (&String, &String),
        printer: &Printer,
    ) -> Result<(), PerturbationError> {
        let sin1 = coefficient(&r[self.p], Kind::Sin);
        if sin1.is_zero() {
            return Ok(());
        }
        let fixed = match &self.cycle {
            None => {
                let root = amplitude_root(&sin1, a_name).ok_or_else(|| {
                    PerturbationError::AmplitudeCondition {
                        amplitude: a_name.clone(),
                        condition: printer.print(&sin1, Style::Plain),
                        order: k as i64,
                    }
                })?;
                self.cycle = Some(LimitCycle {
                    condition: sin1.clone(),
                    order: k as i64,
                    amplitude: vec![root.clone()],
                });
                self.amp = root.clone();
                (a_name.clone(), root)
            }
            Some(c) => {
                let j = k - c.order as usize;
                let s = correction(j);
                let value = linear_root(&sin1, &s).ok_or_else(|| {
                    PerturbationError::NotOscillator {
                        coordinate: coordinate.clone(),
                        what: format!(
                            "the limit cycle is not hyperbolic: the amplitude correction of order {j} is not fixed by order {k} ({} = 0)",
                            printer.print(&sin1, Style::Plain)
                        ),
                    }
                })?;
                (s, value)
            }
        };
        substitute(&fixed, &mut self.x, &mut self.omega, r);
        if fixed.0 != *a_name {
            self.pending.retain(|j| correction(*j) != fixed.0);
            if let Some(c) = self.cycle.as_mut() {
                c.amplitude.push(fixed.1.clone());
            }
        }
        Ok(())
    }

    /// The amplitude corrections no order fixed: 0 on a limit cycle (with a
    /// note), else by the convention (x_p(0) = A for `Initial`).
    fn close_pending(&mut self, convention: Amplitude) -> Vec<Note> {
        let mut notes = Vec::new();
        for j in std::mem::take(&mut self.pending) {
            let s = correction(j);
            let value = if let Some(c) = &self.cycle {
                notes.push(Note {
                    order: j as i64,
                    text: format!(
                        "the amplitude correction of order {j} is fixed at order {}: set to 0 here",
                        j as i64 + c.order
                    ),
                    open: true,
                });
                Atom::num(0)
            } else if convention == Amplitude::Initial {
                let rest = subs_trig(&self.x[self.p][j], &s, &Atom::num(0));
                -at_zero(&rest)
            } else {
                Atom::num(0)
            };
            let mut none = Vec::new();
            substitute(&(s, value), &mut self.x, &mut self.omega, &mut none);
        }
        notes
    }
}

/// The O(1) equation of p is p'' = −ω₀² p with ω₀ a positive rational, no
/// other coordinate in it nor it in theirs at O(1), and every O(1) equation
/// linear; the model autonomous. Returns ω₀.
fn check_leading(
    sys: &crate::derive::scaling::ScaledSystem,
    quasi: &QuasiLinear,
    p: usize,
    printer: &Printer,
) -> Result<Atom, PerturbationError> {
    let q = &sys.coordinates[p];
    let state = crate::symbolic::names::interleaved_state(&sys.coordinates);
    for (i, f) in quasi.forcing.iter().enumerate() {
        for (k, a) in f {
            if symbols(a).contains(&sys.time) {
                return Err(PerturbationError::Forced {
                    coordinate: sys.coordinates[i].clone(),
                    time: sys.time.clone(),
                    term: format!("{} at order {k}", printer.print(a, Style::Plain)),
                });
            }
            if *k < 0 {
                return Err(PerturbationError::NegativeOrder {
                    coordinate: sys.coordinates[i].clone(),
                    order: *k,
                    term: printer.print(a, Style::Plain),
                });
            }
            if *k == 0 && !a.is_zero() {
                let term = printer.print(a, Style::Plain);
                let constant = symbols(a).iter().all(|s| !state.contains(s));
                let what = if constant {
                    format!(
                        "a constant force at O(1) ({term}): its equilibrium is not at {} = 0 (shift the coordinate)",
                        sys.coordinates[i]
                    )
                } else {
                    format!("it is nonlinear at O(1) ({term})")
                };
                return Err(if i == p {
                    PerturbationError::NotOscillator {
                        coordinate: q.clone(),
                        what,
                    }
                } else {
                    PerturbationError::NotSlaved {
                        coordinate: sys.coordinates[i].clone(),
                        oscillator: q.clone(),
                        why: what.replacen("it is", "its O(1) equation is", 1),
                    }
                });
            }
        }
    }
    let velocity = crate::symbolic::names::velocity(q);
    for j in (0..sys.coordinates.len()).filter(|&j| j != p) {
        let r = &sys.coordinates[j];
        for (name, c) in [
            (format!("{q}'' = ... + ({{}})*{r}"), &quasi.stiffness[p][j]),
            (format!("{q}'' = ... + ({{}})*{r}'"), &quasi.damping[p][j]),
            (format!("{r}'' = ... + ({{}})*{q}"), &quasi.stiffness[j][p]),
            (
                format!("{r}'' = ... + ({{}})*{velocity}"),
                &quasi.damping[j][p],
            ),
        ] {
            if !c.is_zero() {
                let term = name.replace("{}", &printer.print(c, Style::Plain));
                return Err(PerturbationError::NotOscillator {
                    coordinate: q.clone(),
                    what: format!(
                        "it is coupled at O(1) to {r} ({term}): its normal modes mix the coordinates (rewrite the model in modal coordinates)"
                    ),
                });
            }
        }
    }
    let damping = &quasi.damping[p][p];
    if !damping.is_zero() {
        return Err(PerturbationError::NotOscillator {
            coordinate: q.clone(),
            what: format!(
                "it is damped at O(1) ({q}'' = ... + ({})*{velocity}): scale the damping to a higher order in 1/{}",
                printer.print(damping, Style::Plain),
                sys.large_parameter
            ),
        });
    }
    let k = &quasi.stiffness[p][p];
    let what = |why: &str| PerturbationError::NotOscillator {
        coordinate: q.clone(),
        what: format!("{q}'' = ({})*{q}, {why}", printer.print(k, Style::Plain)),
    };
    let Some(kr) = rational(k.as_view()) else {
        return Err(what(
            "a coefficient that is not a number (scale the time so that w0 is a number)",
        ));
    };
    if !num_traits::Signed::is_negative(&kr) {
        return Err(what(if num_traits::Zero::is_zero(&kr) {
            "no restoring force (a free particle at O(1))"
        } else {
            "a repelling force (an unstable equilibrium at O(1))"
        }));
    }
    let w2 = -kr;
    let (num, den) = (w2.numer().sqrt(), w2.denom().sqrt());
    if &num * &num != *w2.numer() || &den * &den != *w2.denom() {
        return Err(what(
            "w0^2 is not the square of a rational number (scale the time so that w0 = 1)",
        ));
    }
    Ok(crate::symbolic::parse(&format!("{num}/{den}")))
}

/// The coefficient of kind(θ) (harmonic 1).
fn coefficient(t: &Trig, kind: Kind) -> Atom {
    t.terms
        .get(&(1, kind))
        .map(|c| c.together())
        .unwrap_or_else(|| Atom::num(0))
}

/// Σ of the cos coefficients: the value at θ = 0.
fn at_zero(t: &Trig) -> Atom {
    t.terms
        .iter()
        .filter(|((_, k), _)| *k == Kind::Cos)
        .fold(Atom::num(0), |acc, (_, c)| acc + c)
        .together()
}

/// `name → value` in the orders, the frequency and the current forcing.
fn substitute(
    (name, value): &(String, Atom),
    x: &mut [Vec<Trig>],
    omega: &mut [Atom],
    r: &mut [Trig],
) {
    for t in x.iter_mut().flatten().chain(r.iter_mut()) {
        *t = subs_trig(t, name, value);
    }
    for w in omega.iter_mut() {
        *w = subs(w, name, value).together();
    }
}

/// The root of S(x) = 0 linear in `x`: −S(0)/S'(0), when S is linear.
pub(crate) fn linear_root(s: &Atom, x: &str) -> Option<Atom> {
    let d = diff(s, x).together();
    if d.is_zero() || symbols(&d).contains(x) {
        return None;
    }
    Some((-subs(s, x, &Atom::num(0)) / d).together())
}

/// A root A₀ ≠ 0 of S(A) = 0 among its factors linear in A: the positive
/// one when the roots are numbers, else the first.
fn amplitude_root(s: &Atom, a: &str) -> Option<Atom> {
    let f = s.together().factor();
    let factors: Vec<Atom> = match f.as_view() {
        AtomView::Mul(m) => m.iter().map(|v| v.to_owned()).collect(),
        v => vec![v.to_owned()],
    };
    let mut roots: Vec<Atom> = Vec::new();
    for f in factors {
        let base = match f.as_view() {
            AtomView::Pow(pw) => {
                let (b, e) = pw.get_base_exp();
                if rational(e).is_none_or(|e| !num_traits::Signed::is_positive(&e)) {
                    continue;
                }
                b.to_owned()
            }
            v => v.to_owned(),
        };
        if !symbols(&base).contains(a) {
            continue;
        }
        if let Some(r) = linear_root(&base, a)
            && !r.is_zero()
        {
            roots.push(r);
        }
    }
    let positive = roots
        .iter()
        .find(|r| rational(r.as_view()).is_some_and(|v| num_traits::Signed::is_positive(&v)));
    match positive {
        Some(r) => Some(r.clone()),
        None => roots.into_iter().find(|r| rational(r.as_view()).is_none()),
    }
}
