//! Checks that run for every user: a model file's `[[checks]]` (known
//! accelerations) and the Euler–Lagrange equations against exact derivatives.
//!
//! A check compares the derived q̈ᵢ = (M⁻¹f)ᵢ with the textbook expression at
//! seeded random points (parameters in [0.6, 1.9], coordinates and velocities
//! in [−0.9, 0.9]), to 1e-9 of the value. The Euler–Lagrange check evaluates
//! Eᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ from the model file alone, without Symbolica, over
//! multidual numbers ([`crate::expr::dual`]: the derivatives are exact, with no step
//! size), and compares it with the symbolic residual. `[[checks]]` bind the base
//! variant: another variant changes the physics the textbook answer describes.

use crate::derive::euler_lagrange::{Accelerations, EquationsOfMotion};
use crate::expr::dual::{self, Md};
use crate::expr::{Expr, sample_point};
use crate::model::{CheckForm, Model, Potential, SpringLength};
use crate::symbolic::names::{acceleration, velocity};
use std::collections::HashMap;

/// Relative tolerance of every check: rounding only (no truncation error).
pub const TOLERANCE: f64 = 1e-9;

/// The outcome of one check at its worst sample point.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// What was checked, e.g. `checks[0]: theta_tt` or `Euler–Lagrange: theta`.
    pub what: String,
    /// The coordinate.
    pub coordinate: String,
    /// Whether every point agreed within [`TOLERANCE`].
    pub passed: bool,
    /// The worst point, `name=value, …` (sorted by name).
    pub point: String,
    /// The derived value there.
    pub derived: f64,
    /// The expected value there (textbook, or exact derivatives).
    pub expected: f64,
}

impl Outcome {
    fn new(
        what: String,
        coordinate: &str,
        samples: &[(HashMap<String, f64>, f64, f64)],
    ) -> Outcome {
        let gap = |(_, d, e): &(HashMap<String, f64>, f64, f64)| {
            let g = (d - e).abs() / (1.0 + e.abs().max(d.abs()));
            if g.is_nan() { f64::INFINITY } else { g }
        };
        let worst = samples
            .iter()
            .max_by(|a, b| gap(a).total_cmp(&gap(b)))
            .expect("at least one sample");
        let mut names: Vec<&String> = worst.0.keys().collect();
        names.sort();
        let point = names
            .iter()
            .map(|n| format!("{n}={:.6}", worst.0[*n]))
            .collect::<Vec<_>>()
            .join(", ");
        Outcome {
            what,
            coordinate: coordinate.to_string(),
            passed: samples.iter().all(|s| gap(s) <= TOLERANCE),
            point,
            derived: worst.1,
            expected: worst.2,
        }
    }
}

/// The sample points of a model: its parameters, coordinates, velocities,
/// accelerations and time.
fn points(m: &Model, count: u64) -> Vec<HashMap<String, f64>> {
    let names: Vec<String> = m
        .parameters
        .iter()
        .cloned()
        .chain(
            m.coordinates
                .iter()
                .flat_map(|q| [q.clone(), velocity(q), acceleration(q)]),
        )
        .chain([m.time.clone()])
        .collect();
    (0..count)
        .map(|seed| sample_point(names.iter().cloned(), &m.parameters, seed + 17))
        .collect()
}

/// Every `[[checks]]` entry of `m` against the derived accelerations: an
/// `acceleration` check compares q̈ᵢ with it; an `equation` check evaluates
/// E(q, q̇, q̈, t) with every q̈ⱼ the derived one, which must give 0.
pub fn textbook(m: &Model, acc: &Accelerations) -> Vec<Outcome> {
    let pts = points(m, 5);
    m.checks
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let i = acc
                .coordinates
                .iter()
                .position(|q| *q == c.coordinate)
                .expect("a check names a coordinate (validated)");
            // the point as reported: the symbols the expressions use
            let derived_exprs: Vec<usize> = match c.form {
                CheckForm::Acceleration => vec![i],
                CheckForm::Equation => (0..acc.exprs.len()).collect(),
            };
            let used: std::collections::BTreeSet<String> = derived_exprs
                .iter()
                .flat_map(|j| crate::symbolic::symbols(&acc.exprs[*j]))
                .chain(c.expr.expr.symbols().into_iter().map(|s| s.0))
                .filter(|s| c.form == CheckForm::Acceleration || !s.ends_with("_tt"))
                .collect();
            let samples: Vec<_> = pts
                .iter()
                .map(|p| {
                    let (derived, expected) = match c.form {
                        CheckForm::Acceleration => (
                            crate::symbolic::eval(&acc.exprs[i], p).unwrap_or(f64::NAN),
                            c.expr.expr.eval(p).unwrap_or(f64::NAN),
                        ),
                        CheckForm::Equation => {
                            let mut at = p.clone();
                            for (j, q) in acc.coordinates.iter().enumerate() {
                                let a = crate::symbolic::eval(&acc.exprs[j], p).unwrap_or(f64::NAN);
                                at.insert(acceleration(q), a);
                            }
                            (c.expr.expr.eval(&at).unwrap_or(f64::NAN), 0.0)
                        }
                    };
                    let shown = p.iter().filter(|(k, _)| used.contains(*k));
                    (
                        shown.map(|(k, v)| (k.clone(), *v)).collect(),
                        derived,
                        expected,
                    )
                })
                .collect();
            let what = match c.form {
                CheckForm::Acceleration => format!("checks[{k}]: {}", acceleration(&c.coordinate)),
                CheckForm::Equation => format!("checks[{k}]: equation of {}", c.coordinate),
            };
            Outcome::new(what, &c.coordinate, &samples)
        })
        .collect()
}

/// L(q, q̇, t) from the model's expressions over multiduals (q, q̇ and t may
/// carry ε₀ and ε₁). The velocity of a position r(q, t) is the ε₂ part of
/// r(q + ε₂ q̇, t + ε₂): exact, like every other derivative here.
pub fn lagrangian(
    m: &Model,
    params: &HashMap<String, f64>,
    q: &[Md],
    qd: &[Md],
    t: Md,
) -> Result<Md, crate::expr::EvalError> {
    let eta = Md::var(0.0, 2, 1.0);
    let mut env: HashMap<String, Md> = params.iter().map(|(k, v)| (k.clone(), Md::c(*v))).collect();
    let mut moving = env.clone();
    env.insert(m.time.clone(), t);
    moving.insert(m.time.clone(), t + eta);
    for (i, n) in m.coordinates.iter().enumerate() {
        env.insert(n.clone(), q[i]);
        moving.insert(n.clone(), q[i] + eta * qd[i]);
    }
    let ev = |e: &Expr| dual::eval(e, &env);
    let rate = |e: &Expr| dual::eval(e, &moving).map(|x| x.d(2));
    let half = Md::c(0.5);
    let mut l = Md::c(0.0);
    for b in &m.bodies {
        let mut v2 = Md::c(0.0);
        for x in &b.position {
            let r = rate(&x.expr)?;
            v2 = v2 + r * r;
        }
        l = l + half * ev(&b.mass.expr)? * v2;
        if let Some((angle, inertia)) = &b.rotation {
            let w = rate(&angle.expr)?;
            l = l + half * ev(&inertia.expr)? * w * w;
        }
    }
    for p in &m.potentials {
        let v = match p {
            Potential::Gravity { g, direction } => {
                let mut v = Md::c(0.0);
                for b in &m.bodies {
                    let mut dr = Md::c(0.0);
                    for (d, x) in direction.iter().zip(&b.position) {
                        dr = dr + ev(&d.expr)? * ev(&x.expr)?;
                    }
                    v = v - ev(&b.mass.expr)? * ev(&g.expr)? * dr;
                }
                v
            }
            Potential::Spring {
                stiffness,
                rest_length,
                length,
            } => {
                let len = match length {
                    SpringLength::Given(l) => ev(&l.expr)?,
                    SpringLength::Between(a, b) => {
                        let mut d2 = Md::c(0.0);
                        for (x, y) in a.iter().zip(b) {
                            let d = ev(&y.expr)? - ev(&x.expr)?;
                            d2 = d2 + d * d;
                        }
                        d2.sqrt()
                    }
                };
                let stretch = len - ev(&rest_length.expr)?;
                half * ev(&stiffness.expr)? * stretch * stretch
            }
            Potential::Expression(v) => ev(&v.expr)?,
        };
        l = l - v;
    }
    Ok(l)
}

/// L(q, q̇, t) over multiduals, as [`euler_lagrange_residual`] takes it.
pub type NumericLagrangian<'a> =
    dyn Fn(&[Md], &[Md], Md) -> Result<Md, crate::expr::EvalError> + 'a;

/// Eᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ at (q, q̇, q̈, t) from any L over multiduals:
/// along q(s) = q + q̇ s the mixed ε₀ε₁ part of L(q(ε₀), q̇ + q̈ε₀ + ε₁eᵢ,
/// t + ε₀) is d/dt ∂L/∂q̇ᵢ, the ε₁ part of L(q + ε₁eᵢ, q̇, t) is ∂L/∂qᵢ.
pub fn euler_lagrange_residual(
    l: &NumericLagrangian<'_>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    t: f64,
    i: usize,
) -> Result<f64, crate::expr::EvalError> {
    let n = q.len();
    let path_q: Vec<Md> = (0..n).map(|j| Md::var(q[j], 0, qd[j])).collect();
    let path_v: Vec<Md> = (0..n)
        .map(|j| Md::var(qd[j], 0, qdd[j]) + Md::var(0.0, 1, f64::from(j == i)))
        .collect();
    let dpdt = l(&path_q, &path_v, Md::var(t, 0, 1.0))?.part(0b011);
    let at_q: Vec<Md> = (0..n)
        .map(|j| Md::var(q[j], 1, f64::from(j == i)))
        .collect();
    let at_v: Vec<Md> = qd.iter().map(|v| Md::c(*v)).collect();
    let dldq = l(&at_q, &at_v, Md::c(t))?.part(0b010);
    Ok(dpdt - dldq)
}

/// ∂R/∂q̇ᵢ − Qᵢ at the point `p` (symbols by name, velocities as `q_t`): the
/// derivative exact, as the ε part of R with q̇ᵢ + ε.
fn nonconservative(
    m: &Model,
    p: &HashMap<String, f64>,
    i: usize,
) -> Result<f64, crate::expr::EvalError> {
    let mut out = 0.0;
    if let Some(r) = &m.dissipation {
        let mut env: HashMap<String, Md> = p.iter().map(|(k, v)| (k.clone(), Md::c(*v))).collect();
        let v = velocity(&m.coordinates[i]);
        env.insert(v.clone(), Md::var(p[&v], 0, 1.0));
        out += dual::eval(&r.expr, &env)?.part(0b001);
    }
    for f in m.forces.iter().filter(|f| f.coordinate == m.coordinates[i]) {
        out -= f.force.expr.eval(p)?;
    }
    Ok(out)
}

/// The symbolic Euler–Lagrange residuals of `m` against exact derivatives of
/// its Lagrangian, one outcome per coordinate.
pub fn euler_lagrange(m: &Model, eom: &EquationsOfMotion) -> Vec<Outcome> {
    let pts = points(m, 3);
    (0..m.coordinates.len())
        .map(|i| {
            let samples: Vec<_> = pts
                .iter()
                .map(|p| {
                    let params: HashMap<String, f64> =
                        m.parameters.iter().map(|k| (k.clone(), p[k])).collect();
                    let of = |f: &dyn Fn(&String) -> String| -> Vec<f64> {
                        m.coordinates.iter().map(|q| p[&f(q)]).collect()
                    };
                    let (q, qd, qdd) = (
                        of(&|q| q.clone()),
                        of(&|q| velocity(q)),
                        of(&|q| acceleration(q)),
                    );
                    let l = |q: &[Md], v: &[Md], t: Md| lagrangian(m, &params, q, v, t);
                    let expected = euler_lagrange_residual(&l, &q, &qd, &qdd, p[&m.time], i)
                        .and_then(|e| Ok(e + nonconservative(m, p, i)?))
                        .unwrap_or(f64::NAN);
                    let derived = crate::symbolic::eval(&eom.residuals[i], p).unwrap_or(f64::NAN);
                    (p.clone(), derived, expected)
                })
                .collect();
            Outcome::new(
                format!("Euler–Lagrange: {}", m.coordinates[i]),
                &m.coordinates[i],
                &samples,
            )
        })
        .collect()
}
