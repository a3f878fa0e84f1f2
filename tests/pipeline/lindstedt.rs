//! Lindstedt–Poincaré in the library: the residual certificate of the
//! strained equations (and that it catches a wrong coefficient), every
//! printed expression read back, and the solutions pinned as snapshots (the
//! independent checks against exact periods, published coefficients and
//! numerical orbits are in tests/cli/lindstedt.rs).

use pendula::derive::{Derivation, derive};
use pendula::solve::lindstedt::{Amplitude, FreeOscillation, LindstedtOptions, lindstedt};
use pendula::symbolic::{eval, parse};
use std::path::PathBuf;
use symbolica::atom::Atom;

fn test_model(name: &str) -> pendula::Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/models/{name}.toml"));
    pendula::Model::load(&p).unwrap()
}

/// (model, order, convention) of every case here.
fn cases() -> Vec<(pendula::Model, i64, Amplitude)> {
    vec![
        (crate::model("simple_pendulum"), 6, Amplitude::FirstHarmonic),
        (crate::model("simple_pendulum"), 6, Amplitude::Initial),
        (test_model("duffing_scaled"), 4, Amplitude::Initial),
        (
            crate::model("van_der_pol_weak"),
            4,
            Amplitude::FirstHarmonic,
        ),
        (test_model("slaved_pair"), 3, Amplitude::FirstHarmonic),
    ]
}

fn solved(m: &pendula::Model, order: i64, c: Amplitude) -> (Derivation, FreeOscillation) {
    let d = derive(m, "exact", order).unwrap();
    let sol = lindstedt(
        &d.series,
        &d.quasilinear,
        &LindstedtOptions::new("q", "A", c),
    )
    .unwrap();
    (d, sol)
}

fn vanishes(r: &[Vec<pendula::solve::fourier::Trig>]) -> bool {
    r.iter().flatten().all(|t| t.is_zero())
}

#[test]
fn strained_residual_vanishes_and_catches_a_wrong_coefficient() {
    for (m, order, c) in cases() {
        let (d, sol) = solved(&m, order, c);
        assert!(vanishes(&sol.residual(&d.series).unwrap()), "{}", m.name);
        // a frequency off by 1/1000 at order 2 leaves a residual at order 2
        let mut wrong = sol.clone();
        wrong.frequency[2] = wrong.frequency[2].clone() + parse("1/1000");
        let r = wrong.residual(&d.series).unwrap();
        assert!(
            !r[sol.oscillator][2].is_zero(),
            "{}: the wrong omega_2 passes",
            m.name
        );
        // and so does a wrong harmonic of the highest order
        let mut wrong = sol.clone();
        let top = order as usize;
        wrong.orders[sol.oscillator][top].add_term(
            3,
            pendula::solve::fourier::Kind::Cos,
            parse("1/7"),
        );
        let r = wrong.residual(&d.series).unwrap();
        assert!(
            !r[sol.oscillator][top].is_zero(),
            "{}: the wrong q_N passes",
            m.name
        );
    }
}

#[test]
fn printed_frequencies_and_orders_read_back() {
    for (m, order, c) in cases() {
        let (_, sol) = solved(&m, order, c);
        let doc = pendula::report::lindstedt::json(&sol, &m.name, "exact");
        // A as well where a limit cycle fixes it (its condition holds A)
        let names: Vec<String> = sol
            .parameters
            .iter()
            .cloned()
            .chain(["A".to_string()])
            .collect();
        let env = pendula::derive::euler_lagrange::sample_point(names.iter().cloned(), &names, 11);
        let check = |text: &str, atom: &Atom| {
            let e = pendula::expr::parse(text).unwrap();
            let (got, want) = (e.eval(&env).unwrap(), eval(atom, &env).unwrap());
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{}: '{text}' {got} {want}",
                m.name
            );
        };
        for (t, w) in doc.frequency.iter().zip(&sol.frequency) {
            check(&t.expr, w);
        }
        for (i, q) in doc.solutions.iter().enumerate() {
            for (o, t) in q.orders.iter().zip(&sol.orders[i]) {
                for (h, (_, c)) in o.harmonics.iter().zip(&t.terms) {
                    check(&h.coefficient, c);
                }
            }
        }
        if let (Some(j), Some(c)) = (&doc.amplitude.limit_cycle, &sol.limit_cycle) {
            check(&j.condition, &c.condition);
            for (t, a) in j.amplitude.iter().zip(&c.amplitude) {
                check(&t.expr, a);
            }
        }
    }
}

#[test]
fn free_oscillations_pinned() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (m, order, c) in cases() {
            let (_, sol) = solved(&m, order, c);
            insta::assert_snapshot!(
                format!("{}.lindstedt.{}.text", m.name, c.name()),
                pendula::report::lindstedt::text(&sol, &m.name, "exact")
            );
        }
    });
}
