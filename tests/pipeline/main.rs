//! Library-level tests, in pipeline order. One binary (Symbolica: one thread).

mod charts;
#[path = "../common/compiled.rs"]
mod compiled;
mod coupled_scales;
mod curves;
mod damping;
mod euler_lagrange;
mod evaluate;
#[path = "../common/hand_written.rs"]
mod hand_written;
mod lindstedt;
mod modes;
mod parametric;
mod perturbation;
mod properties;
mod round_trip;
mod scales;
mod series;
#[path = "../common/shooting.rs"]
mod shooting;
mod snapshots;
mod studies;

use pendula::model::Model;
use std::path::PathBuf;

/// All bundled model files (at least the eight bundled today: a loop over
/// them must never pass over none).
pub fn models() -> Vec<Model> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations");
    let all: Vec<Model> = pendula::io::toml_files(&dir)
        .iter()
        .map(|p| Model::load(p).unwrap())
        .collect();
    assert!(all.len() >= 8, "only {} bundled models found", all.len());
    all
}

/// The bundled coupled models, each with the declarations of its resonances.
pub const COUPLED: &[(&str, &str, &[&str])] = &[
    ("elastic_pendulum", "swinging", &["lam = 1/3 + sigma*mu^-1"]),
    (
        "quadratic_pair",
        "exact",
        &["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"],
    ),
    ("duffing_pair", "exact", &["Omega = 1 + sigma*mu^-2"]),
];

/// A model by name.
pub fn model(name: &str) -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("derivations")
        .join(format!("{name}.toml"));
    Model::load(&p).unwrap()
}

/// Series order used for each model in tests and snapshots.
pub fn test_order(m: &Model) -> i64 {
    if m.coordinates.len() > 2 { 1 } else { 3 }
}

/// Model 2's scaled parameters: h = G = 1, omega_n = 3.2, gamma = 0.5 and these.
pub fn model2_params(
    a: f64,
    b: f64,
    sigma: f64,
    mu: f64,
) -> std::collections::HashMap<String, f64> {
    [
        ("a", a),
        ("b", b),
        ("h", 1.0),
        ("G", 1.0),
        ("omega_n", 3.2),
        ("gamma", 0.5),
        ("sigma", sigma),
        ("mu", mu),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect()
}

/// A Floquet verdict confirmed by a long integration of the orbit from
/// `y0` moved by 1e-12 in every component (the deviation's late growth per
/// period, `late_growth`): an orbit called stable grows by less than 1.005
/// per period between periods 800 and 1200 (a multiplier of modulus 1.01
/// gives 1.01, a neutral mode's linear drift 1.001: see the unit test of
/// `late_growth`); an unstable one grows by |λ|max within 2 % once its mode
/// dominates (until the deviation is about 1e-5, still linear).
pub fn confirm_verdict(
    sys: &mut dyn pendula::System,
    period: f64,
    orbit: &pendula::numeric::floquet::FloquetOrbit,
    what: &str,
) {
    use pendula::numeric::floquet::{late_growth, perturbed_deviation};
    let lambda = orbit.largest();
    if orbit.stable(1e-6) {
        let dev = perturbed_deviation(sys, period, &orbit.initial, 1e-12, 1200).unwrap();
        let g = late_growth(&dev, 400, 100);
        assert!(
            g < 1.005,
            "{what}: stable by Floquet, a perturbation grows by {g} per period"
        );
    } else {
        let n = (1e7f64.ln() / lambda.ln()).ceil() as usize;
        assert!(
            n >= 6,
            "{what}: |lambda| = {lambda} grows too fast to measure"
        );
        let dev = perturbed_deviation(sys, period, &orbit.initial, 1e-12, n).unwrap();
        let g = late_growth(&dev, n / 2, 1);
        assert!(
            (g / lambda - 1.0).abs() < 0.02,
            "{what}: |lambda|max = {lambda}, a perturbation grows by {g} per period"
        );
    }
}

/// The periodic solution `pendula solve` gives for a derivation without
/// `--set`: the hierarchy as it stands, or with the model's `[solve]
/// parametric` where it meets a Hill operator, free constants fixed by one
/// order more; `None` where it has none.
pub fn solution_of(d: &pendula::Derivation) -> Option<pendula::PeriodicSolution> {
    use pendula::solve::{PerturbationError, SolveOptions, solve, solve_fixing_constants};
    match solve(&d.series, &d.quasilinear) {
        Ok(s) => Some(s),
        Err(PerturbationError::TimeDependentOperator { .. }) if d.model.parametric.is_some() => {
            let next = || pendula::derive::derive(&d.model, &d.variant, d.order + 1);
            let sol = solve_fixing_constants(d, &SolveOptions::of_model(&d.model), None, next)
                .unwrap()
                .unwrap();
            Some(sol)
        }
        Err(_) => None,
    }
}

/// Model 2 through mu^-order with its Hill operator by harmonic balance at
/// a = b = 0.1, sigma = 2.3 (and h = G = 1, omega_n = 3.2, gamma = 0.5): the
/// derivation with those values substituted exactly, and the solution.
pub fn model2_by_harmonic_balance(order: i64) -> (pendula::Derivation, pendula::PeriodicSolution) {
    use pendula::solve::{SolveOptions, solve_below_top};
    let p = model2_params(0.1, 0.1, 2.3, 1.0);
    let values: Vec<(String, symbolica::atom::Atom)> = p
        .iter()
        .filter(|(k, _)| *k != "mu")
        .map(|(k, v)| (k.clone(), pendula::solve::hill::decimal(*v)))
        .collect();
    let d = pendula::derive::derive(&model("spring_body_ellipse"), "exact", order + 1)
        .unwrap()
        .at_values(&values);
    let options = SolveOptions {
        harmonic_balance: Some(12),
        ..Default::default()
    };
    let sol = solve_below_top(&d.series, &d.quasilinear, &options).unwrap();
    (d, sol)
}
