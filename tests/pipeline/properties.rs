//! Property tests on random inputs (seeded, so that a failure replays): the
//! harmonic reduction of random trigonometric polynomials against direct
//! evaluation, and random formulas exported as Rust, compiled by rustc,
//! against the evaluator and the tree walk. (Random Lagrangians are in
//! `euler_lagrange.rs`, printed expressions read back in `round_trip.rs`.)

use pendula::compile::evaluate::{Backend, Evaluator, Formulas, tree_walk};
use pendula::expr::parse;
use pendula::solve::fourier::{Trig, eval_harmonics};
use std::collections::HashMap;

/// A small xorshift generator.
pub struct Rng(u64);

impl Rng {
    /// Seeded.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }
    /// Uniform in 0..n.
    pub fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }
    /// Uniform in [a, b).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.below(1 << 30) as f64 / (1u64 << 30) as f64)
    }
}

/// A random trigonometric polynomial in τ with coefficients polynomial in x, y:
/// products and powers of sin(nτ), cos(nτ).
fn random_trig(rng: &mut Rng) -> String {
    let terms = 1 + rng.below(4);
    (0..terms)
        .map(|_| {
            let mut f = vec![format!("{}/{}", rng.below(7) as i64 - 3, 1 + rng.below(4))];
            for v in ["x", "y"] {
                if rng.below(2) == 0 {
                    f.push(format!("{v}^{}", 1 + rng.below(2)));
                }
            }
            for _ in 0..1 + rng.below(3) {
                let kind = if rng.below(2) == 0 { "sin" } else { "cos" };
                let n = rng.below(4);
                let arg = match n {
                    0 => "-tau".to_string(),
                    1 => "tau".to_string(),
                    n => format!("{n}*tau"),
                };
                let p = 1 + rng.below(3);
                f.push(if p == 1 {
                    format!("{kind}({arg})")
                } else {
                    format!("{kind}({arg})^{p}")
                });
            }
            f.join("*")
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

#[test]
fn random_trig_polynomials_reduce_to_harmonics_of_the_same_value() {
    let mut rng = Rng::new(7);
    for case in 0..60 {
        let src = random_trig(&mut rng);
        let e = parse(&src).unwrap();
        let t = Trig::from_atom(&pendula::symbolic::atom(&e), "tau")
            .unwrap_or_else(|err| panic!("{src}: {err}"));
        let d = t.derivative();
        for _ in 0..4 {
            let (x, y, tau) = (
                rng.uniform(-1.5, 1.5),
                rng.uniform(-1.5, 1.5),
                rng.uniform(0.0, 7.0),
            );
            let env: HashMap<String, f64> = [("x", x), ("y", y), ("tau", tau)]
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect();
            let direct = e.eval(&env).unwrap();
            let h = eval_harmonics(&t.numeric(&env).unwrap(), tau);
            assert!(
                (h[0] - direct).abs() < 1e-12 * (1.0 + direct.abs()),
                "case {case}: {src} at {env:?}: harmonics {} direct {direct}",
                h[0]
            );
            // the derivative of the reduction is the reduction's derivative
            let hd = eval_harmonics(&d.numeric(&env).unwrap(), tau);
            assert!(
                (h[1] - hd[0]).abs() < 1e-11 * (1.0 + hd[0].abs()),
                "case {case}: {src}"
            );
        }
    }
}

/// A random formula in t, the state (u, v) and the parameters (a, b), with
/// its values kept finite: divisions by 1 + (…)², square roots of 2 + sin(…).
fn random_formula(rng: &mut Rng, depth: u32) -> String {
    let leaf = |rng: &mut Rng| match rng.below(6) {
        0 => "t".to_string(),
        1 => "u".to_string(),
        2 => "v".to_string(),
        3 => "a".to_string(),
        4 => "b".to_string(),
        _ => format!("{}/{}", rng.below(9) as i64 - 4, 1 + rng.below(6)),
    };
    if depth == 0 {
        return leaf(rng);
    }
    let sub = |rng: &mut Rng| random_formula(rng, depth - 1);
    match rng.below(9) {
        0 | 1 => format!("({} + {})", sub(rng), sub(rng)),
        2 => format!("({} - {})", sub(rng), sub(rng)),
        3 | 4 => format!("{}*{}", sub(rng), sub(rng)),
        5 => format!("{}/(1 + ({})^2)", sub(rng), sub(rng)),
        6 => format!("({})^{}", sub(rng), 2 + rng.below(3)),
        7 => {
            let f = ["sin", "cos"][rng.below(2) as usize];
            format!("{f}({})", sub(rng))
        }
        _ => format!("sqrt(2 + sin({}))", sub(rng)),
    }
}

#[test]
fn random_formulas_exported_as_rust_agree_with_the_evaluator() {
    let mut rng = Rng::new(11);
    let count = 12;
    let sources: Vec<String> = (0..count).map(|_| random_formula(&mut rng, 4)).collect();
    let f = Formulas {
        time: "t".into(),
        state: vec!["u".into(), "v".into()],
        params: vec!["a".into(), "b".into()],
        exprs: sources
            .iter()
            .map(|s| pendula::symbolic::atom(&parse(s).unwrap()))
            .collect(),
    };
    let module = pendula::export::rust_function("f", "Random formulas.", &f, "out").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("model.rs"), &module).unwrap();
    let bin = crate::compiled::compile(
        tmp.path(),
        &format!(
            "mod model;\nfn main() {{\n    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();\n    let mut out = [0.0; {count}];\n    model::f(a[0], &a[1..3], &a[3..5], &mut out);\n    let s: Vec<String> = out.iter().map(|x| format!(\"{{x:e}}\")).collect();\n    println!(\"{{}}\", s.join(\" \"));\n}}\n"
        ),
    );
    let mut jit = Evaluator::new(&f, &HashMap::new(), Backend::Jit).unwrap();
    for _ in 0..5 {
        let point: Vec<f64> = (0..5).map(|_| rng.uniform(-1.2, 1.2)).collect();
        let args: Vec<String> = point.iter().map(|x| format!("{x:e}")).collect();
        let got = crate::compiled::run_values(&bin, &args, count);
        let mut by_jit = vec![0.0; count];
        jit.call(point[0], &point[1..3], &point[3..5], &mut by_jit);
        let walked = tree_walk(&f, point[0], &point[1..3], &point[3..5]);
        for i in 0..count {
            // and the model-file expression itself, parsed and evaluated here
            let env: HashMap<String, f64> = ["t", "u", "v", "a", "b"]
                .iter()
                .zip(&point)
                .map(|(k, v)| (k.to_string(), *v))
                .collect();
            let direct = parse(&sources[i]).unwrap().eval(&env).unwrap();
            for (what, x) in [
                ("rust", got[i]),
                ("jit", by_jit[i]),
                ("tree walk", walked[i]),
            ] {
                assert!(
                    (x - direct).abs() <= 1e-10 * (1.0 + direct.abs()),
                    "formula {i} = {}: {what} {x} vs direct {direct}",
                    sources[i]
                );
            }
        }
    }
}
