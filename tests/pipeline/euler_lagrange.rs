//! The Euler–Lagrange equations against a finite-difference evaluation of
//! d/dt ∂L/∂q̇ − ∂L/∂q built from the model file alone (no Symbolica), and the
//! classics against their textbook accelerations.

use pendula::euler_lagrange::{accelerations, euler_lagrange, sample_point};
use pendula::expr::Expr;
use pendula::lagrangian::{acceleration, lagrangian, velocity};
use pendula::model::{Model, Potential, SpringLength};
use pendula::symbolic::eval;
use std::collections::HashMap;

type Env = HashMap<String, f64>;

fn ev(e: &Expr, env: &Env) -> f64 {
    e.eval(env).unwrap()
}

/// Numeric L(q, q̇, t) from the model's expressions: velocities by central
/// differences of the positions.
fn lagrangian_numeric(m: &Model, params: &Env, q: &[f64], qd: &[f64], t: f64) -> f64 {
    let env_at = |q: &[f64], t: f64| {
        let mut e = params.clone();
        e.insert(m.time.clone(), t);
        for (n, v) in m.coordinates.iter().zip(q) {
            e.insert(n.clone(), *v);
        }
        e
    };
    let h = 1e-6;
    // d/dt of an expression along q(t) = q + q̇ s
    let rate = |x: &Expr| {
        let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + b * h).collect();
        let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - b * h).collect();
        (ev(x, &env_at(&qp, t + h)) - ev(x, &env_at(&qm, t - h))) / (2.0 * h)
    };
    let env = env_at(q, t);
    let mut l = 0.0;
    for b in &m.bodies {
        let mass = ev(&b.mass.expr, &env);
        let v2: f64 = b.position.iter().map(|x| rate(&x.expr).powi(2)).sum();
        l += 0.5 * mass * v2;
        if let Some((angle, inertia)) = &b.rotation {
            l += 0.5 * ev(&inertia.expr, &env) * rate(&angle.expr).powi(2);
        }
    }
    for p in &m.potentials {
        l -= match p {
            Potential::Gravity { g, direction } => m
                .bodies
                .iter()
                .map(|b| {
                    let dr: f64 = direction
                        .iter()
                        .zip(&b.position)
                        .map(|(d, x)| ev(&d.expr, &env) * ev(&x.expr, &env))
                        .sum();
                    -ev(&b.mass.expr, &env) * ev(&g.expr, &env) * dr
                })
                .sum::<f64>(),
            Potential::Spring {
                stiffness,
                rest_length,
                length,
            } => {
                let len = match length {
                    SpringLength::Given(l) => ev(&l.expr, &env),
                    SpringLength::Between(a, b) => a
                        .iter()
                        .zip(b)
                        .map(|(x, y)| (ev(&y.expr, &env) - ev(&x.expr, &env)).powi(2))
                        .sum::<f64>()
                        .sqrt(),
                };
                0.5 * ev(&stiffness.expr, &env) * (len - ev(&rest_length.expr, &env)).powi(2)
            }
            Potential::Expression(v) => ev(&v.expr, &env),
        };
    }
    l
}

fn el_matches_finite_differences(m: &Model) {
    let l = lagrangian(m);
    let eom = euler_lagrange(&l);
    let n = m.coordinates.len();
    for seed in 0..3u64 {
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
        let pt = sample_point(names, &m.parameters, seed + 11);
        let params: Env = m.parameters.iter().map(|p| (p.clone(), pt[p])).collect();
        let q0: Vec<f64> = m.coordinates.iter().map(|q| pt[q]).collect();
        let v0: Vec<f64> = m.coordinates.iter().map(|q| pt[&velocity(q)]).collect();
        let a0: Vec<f64> = m.coordinates.iter().map(|q| pt[&acceleration(q)]).collect();
        let t0 = pt[&m.time];
        let path = |s: f64| -> (Vec<f64>, Vec<f64>) {
            let q = (0..n)
                .map(|i| q0[i] + v0[i] * s + 0.5 * a0[i] * s * s)
                .collect();
            let v = (0..n).map(|i| v0[i] + a0[i] * s).collect();
            (q, v)
        };
        let h = 1e-3;
        for i in 0..n {
            let momentum = |s: f64| {
                let (q, mut v) = path(s);
                v[i] += h;
                let lp = lagrangian_numeric(m, &params, &q, &v, t0 + s);
                v[i] -= 2.0 * h;
                let lm = lagrangian_numeric(m, &params, &q, &v, t0 + s);
                (lp - lm) / (2.0 * h)
            };
            let dpdt = (momentum(h) - momentum(-h)) / (2.0 * h);
            let (q, v) = path(0.0);
            let mut qp = q.clone();
            qp[i] += h;
            let mut qm = q.clone();
            qm[i] -= h;
            let dldq = (lagrangian_numeric(m, &params, &qp, &v, t0)
                - lagrangian_numeric(m, &params, &qm, &v, t0))
                / (2.0 * h);
            let numeric = dpdt - dldq;
            let symbolic = eval(&eom.residuals[i], &pt).unwrap();
            let scale = 1.0 + numeric.abs().max(symbolic.abs());
            assert!(
                (numeric - symbolic).abs() < 1e-4 * scale,
                "{}: E[{}] symbolic {symbolic} vs finite differences {numeric}",
                m.name,
                m.coordinates[i]
            );
        }
    }
}

#[test]
fn euler_lagrange_equations_match_finite_differences_for_every_model_and_variant() {
    for m in crate::models() {
        for v in m.variant_names() {
            let (mv, _) = m.with_variant(&v).unwrap();
            el_matches_finite_differences(&mv);
        }
    }
}

#[test]
fn classics_match_their_textbook_accelerations() {
    let mut checked = 0;
    for m in crate::models() {
        if m.checks.is_empty() {
            continue;
        }
        let eom = euler_lagrange(&lagrangian(&m));
        let acc = accelerations(&eom, &m).unwrap();
        for c in &m.checks {
            let i = m
                .coordinates
                .iter()
                .position(|q| *q == c.coordinate)
                .unwrap();
            for seed in 0..5 {
                let names = m
                    .parameters
                    .iter()
                    .cloned()
                    .chain(m.coordinates.iter().flat_map(|q| [q.clone(), velocity(q)]))
                    .chain([m.time.clone()]);
                let pt = sample_point(names, &m.parameters, seed);
                let derived = eval(&acc.exprs[i], &pt).unwrap();
                let textbook = c.acceleration.expr.eval(&pt).unwrap();
                assert!(
                    (derived - textbook).abs() < 1e-10 * (1.0 + textbook.abs()),
                    "{} {}: derived {derived}, textbook {textbook}",
                    m.name,
                    c.coordinate
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 25, "only {checked} checks ran");
}

#[test]
fn a_perturbed_textbook_answer_is_caught() {
    // the check above must be able to fail: a wrong sign in the simple pendulum
    let m = crate::model("simple_pendulum");
    let acc = accelerations(&euler_lagrange(&lagrangian(&m)), &m).unwrap();
    let wrong = pendula::expr::parse("g/l*sin(theta)").unwrap();
    let pt = sample_point(
        ["m", "l", "g", "theta", "theta_t", "t"].map(String::from),
        &m.parameters,
        3,
    );
    assert!((eval(&acc.exprs[0], &pt).unwrap() - wrong.eval(&pt).unwrap()).abs() > 1e-3);
}

#[test]
fn symbolica_atoms_evaluate_like_the_model_expressions() {
    // the conversion model expression → Symbolica atom must not change a value
    let mut exprs: Vec<pendula::expr::Expr> = [
        "-(x + y)/h",
        "-(x - y)^2*x^-2",
        "2^-(x + 1) - 0.17*(x - y)^3",
        "sqrt(x^2 + h)*cos(-(y*x))",
    ]
    .iter()
    .map(|s| pendula::expr::parse(s).unwrap())
    .collect();
    for m in crate::models() {
        for b in &m.bodies {
            exprs.extend(
                std::iter::once(&b.mass)
                    .chain(&b.position)
                    .map(|l| l.expr.clone()),
            );
        }
        for p in &m.potentials {
            exprs.extend(
                pendula::model::potential_exprs(p)
                    .into_iter()
                    .map(|l| l.expr.clone()),
            );
        }
        exprs.extend(m.checks.iter().map(|c| c.acceleration.expr.clone()));
    }
    for e in &exprs {
        let names = e.symbols().into_iter().map(|s| s.0);
        let mut env = sample_point(names, &[], 4);
        for v in env.values_mut() {
            *v = v.abs() + 0.1; // keep sqrt and powers real
        }
        let want = e.eval(&env).unwrap();
        let got = eval(&pendula::symbolic::atom(e), &env).unwrap();
        assert!(
            (want - got).abs() < 1e-12 * (1.0 + want.abs()),
            "{e}: {want} vs {got}"
        );
    }
}
