//! The Euler–Lagrange equations against d/dt ∂L/∂q̇ − ∂L/∂q evaluated from the
//! model file alone (no Symbolica) with exact derivatives (multidual numbers,
//! `pendula::expr::dual`, through `pendula::derive::check`), and the classics against their
//! textbook accelerations.

use pendula::derive::check::{euler_lagrange_residual, lagrangian as lagrangian_md};
use pendula::derive::euler_lagrange::{accelerations, euler_lagrange, sample_point};
use pendula::derive::lagrangian::{Lagrangian, lagrangian};
use pendula::expr::dual::{self, Md};
use pendula::model::Model;
use pendula::symbolic::eval;
use pendula::symbolic::names::velocity;
use std::collections::HashMap;

type Env = HashMap<String, f64>;

/// |a − b| within rounding of the terms: a tolerance of 1e-9 on the scale of
/// the values (multiduals carry no truncation error, only rounding).
fn assert_close(what: &str, symbolic: f64, exact: f64) {
    let scale = 1.0 + symbolic.abs().max(exact.abs());
    assert!(
        (symbolic - exact).abs() <= 1e-9 * scale,
        "{what}: symbolic {symbolic} vs exact derivatives {exact}"
    );
}

/// The library's check (`pendula::derive::check::euler_lagrange`, exact multidual
/// derivatives of the model file's Lagrangian, no Symbolica) on one model.
fn el_matches_exact_derivatives(m: &Model) {
    let eom = euler_lagrange(&lagrangian(m));
    let outcomes = pendula::derive::check::euler_lagrange(m, &eom);
    assert_eq!(outcomes.len(), m.coordinates.len());
    for o in outcomes {
        assert!(
            o.passed,
            "{}: {}: symbolic {} vs exact derivatives {} at {}",
            m.name, o.what, o.derived, o.expected, o.point
        );
    }
}

#[test]
fn euler_lagrange_equations_match_exact_derivatives_for_every_model_and_variant() {
    for m in crate::models() {
        for v in m.variant_names() {
            let (mv, _) = m.with_variant(&v).unwrap();
            el_matches_exact_derivatives(&mv);
        }
    }
}

#[test]
fn the_exact_derivative_check_catches_a_wrong_equation() {
    // a check that cannot fail proves nothing: a wrong residual (a sign in
    // the gravity term of the simple pendulum) must be told apart
    let m = crate::model("simple_pendulum");
    let params: Env = [("m", 1.3), ("l", 0.8), ("g", 9.8)]
        .iter()
        .map(|(k, v)| (k.to_string(), *v))
        .collect();
    let l = |q: &[Md], v: &[Md], t: Md| lagrangian_md(&m, &params, q, v, t);
    let (q, qd, qdd) = (0.4, -0.3, 0.9);
    let exact = euler_lagrange_residual(&l, &[q], &[qd], &[qdd], 0.2, 0).unwrap();
    // m l² θ'' + m g l sin θ by hand, and the same with the sign flipped
    let right = 1.3 * 0.8 * 0.8 * qdd + 1.3 * 9.8 * 0.8 * f64::sin(q);
    let wrong = 1.3 * 0.8 * 0.8 * qdd - 1.3 * 9.8 * 0.8 * f64::sin(q);
    assert!(
        (exact - right).abs() < 1e-12 * right.abs(),
        "{exact} vs {right}"
    );
    assert!((exact - wrong).abs() > 1.0);
    // the library's check on a derived residual whose gravity term has the
    // wrong sign: it fails, naming the coordinate; on the right one it passes
    let mut eom = euler_lagrange(&lagrangian(&m));
    let right = pendula::derive::check::euler_lagrange(&m, &eom);
    assert_eq!(right.len(), 1);
    assert!(right[0].passed, "{:?}", right[0]);
    let gravity = pendula::symbolic::parse("m*g*l*sin(theta)");
    eom.residuals[0] = eom.residuals[0].clone() - gravity.clone() - gravity;
    let flipped = pendula::derive::check::euler_lagrange(&m, &eom);
    assert_eq!(flipped.len(), 1);
    assert!(
        !flipped[0].passed,
        "a flipped sign passed: {:?}",
        flipped[0]
    );
    assert_eq!(flipped[0].what, "Euler–Lagrange: theta");
    assert!((flipped[0].derived - flipped[0].expected).abs() > 1e-3);
}

/// A random Lagrangian in two coordinates: a sum of terms
/// c · q₁ᵃ q₂ᵇ q̇₁ᶜ q̇₂ᵈ · f(q₁ + k t) with f one of 1, sin, cos.
fn random_lagrangian(seed: u64) -> String {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = |n: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state % n
    };
    let terms = 2 + next(4);
    let mut out = Vec::new();
    for _ in 0..terms {
        let c = format!("{}/{}", next(9) as i64 - 4, 1 + next(5));
        let mut t = vec![c];
        for v in ["q1", "q2", "q1_t", "q2_t"] {
            match next(3) {
                0 => {}
                e => t.push(format!("{v}^{e}")),
            }
        }
        match next(3) {
            0 => {}
            1 => t.push(format!("sin(q1 + {}*t)", next(3))),
            _ => t.push(format!("cos(q2 - {}*t)", next(3))),
        }
        out.push(t.join("*"));
    }
    // keep it regular: a kinetic part with a mass matrix that does not vanish
    out.push("(q1_t^2 + q2_t^2)/2".into());
    out.join(" + ")
}

#[test]
fn random_lagrangians_give_the_euler_lagrange_equations_of_exact_derivatives() {
    let qs = vec!["q1".to_string(), "q2".to_string()];
    let mut checked = 0;
    for seed in 0..40 {
        let src = random_lagrangian(seed);
        let e = pendula::expr::parse(&src).unwrap();
        let atom = pendula::symbolic::atom(&e);
        let l = Lagrangian {
            time: "t".into(),
            coordinates: qs.clone(),
            kinetic: atom.clone(),
            potential: symbolica::atom::Atom::num(0),
            lagrangian: atom,
            dissipation: symbolica::atom::Atom::num(0),
            forces: vec![symbolica::atom::Atom::num(0); 2],
        };
        let eom = euler_lagrange(&l);
        let names = ["q1", "q2", "q1_t", "q2_t", "q1_tt", "q2_tt", "t"].map(String::from);
        let pt = sample_point(names, &[], seed);
        let numeric = |q: &[Md], v: &[Md], t: Md| {
            let env: HashMap<String, Md> = [
                ("q1", q[0]),
                ("q2", q[1]),
                ("q1_t", v[0]),
                ("q2_t", v[1]),
                ("t", t),
            ]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
            dual::eval(&e, &env)
        };
        let q = [pt["q1"], pt["q2"]];
        let qd = [pt["q1_t"], pt["q2_t"]];
        let qdd = [pt["q1_tt"], pt["q2_tt"]];
        for i in 0..2 {
            let exact = euler_lagrange_residual(&numeric, &q, &qd, &qdd, pt["t"], i).unwrap();
            let symbolic = eval(&eom.residuals[i], &pt).unwrap();
            assert_close(&format!("L = {src}: E[{i}]"), symbolic, exact);
            checked += 1;
        }
    }
    assert_eq!(checked, 80);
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
                let mut pt = sample_point(names, &m.parameters, seed);
                let (derived, textbook) = match c.form {
                    pendula::model::CheckForm::Acceleration => (
                        eval(&acc.exprs[i], &pt).unwrap(),
                        c.expr.expr.eval(&pt).unwrap(),
                    ),
                    // the equation, with every derived acceleration substituted, is 0
                    pendula::model::CheckForm::Equation => {
                        for (j, q) in m.coordinates.iter().enumerate() {
                            let a = eval(&acc.exprs[j], &pt).unwrap();
                            pt.insert(pendula::symbolic::names::acceleration(q), a);
                        }
                        (c.expr.expr.eval(&pt).unwrap(), 0.0)
                    }
                };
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
        exprs.extend(m.checks.iter().map(|c| c.expr.expr.clone()));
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
