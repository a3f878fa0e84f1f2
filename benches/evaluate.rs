//! Nanoseconds per evaluation of the right-hand sides of model 1 (eq. 6 as
//! derived, variant `paper`) and model 2 (exact), and of model 1's closed-form
//! solution: tree walk, Symbolica's evaluator, its JIT, the generated Rust
//! (src/generated) and a hand-written function.
//! Run with `cargo bench --bench evaluate` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

#[path = "../tests/common/hand_written.rs"]
mod hand_written;

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use pendula::compile::evaluate::{Backend, Evaluator, Formulas, first_order, solution, tree_walk};
use pendula::derive::derive;
use pendula::generated;
use pendula::model::Model;
use pendula::solve::solve;
use std::collections::HashMap;
use std::path::Path;

type Native = fn(f64, &[f64], &[f64], &mut [f64]);

fn model(name: &str) -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("derivations/{name}.toml")))
        .unwrap()
}

fn group(
    c: &mut Criterion,
    name: &str,
    f: &Formulas,
    y: &[f64],
    p: &[f64],
    generated: Native,
    hand: Option<Native>,
) {
    let mut g = c.benchmark_group(name);
    let mut out = vec![0.0; f.exprs.len()];
    g.bench_function("tree_walk", |b| {
        b.iter(|| tree_walk(f, black_box(0.3), black_box(y), black_box(p)))
    });
    for (label, backend) in [
        ("symbolica_evaluator", Backend::Interpreted),
        ("symbolica_jit", Backend::Jit),
    ] {
        let mut ev = Evaluator::new(f, &HashMap::new(), backend).unwrap();
        g.bench_function(label, |b| {
            b.iter(|| ev.call(black_box(0.3), black_box(y), black_box(p), &mut out))
        });
    }
    g.bench_function("generated_rust", |b| {
        b.iter(|| generated(black_box(0.3), black_box(y), black_box(p), &mut out))
    });
    if let Some(h) = hand {
        g.bench_function("hand_written", |b| {
            b.iter(|| h(black_box(0.3), black_box(y), black_box(p), &mut out))
        });
    }
    g.finish();
}

/// The portable form (tapes compiled from the formulas' text, the route of
/// `pendula chart` for a model without a generated module) side by side with
/// the generated module: right-hand side and Jacobian, each by the tapes'
/// machine code (`native`, the default) and by their interpreter.
fn portable_group(
    c: &mut Criterion,
    name: &str,
    d: &pendula::Derivation,
    y: &[f64],
    p: &[f64],
    generated: (Native, Native),
) {
    use pendula::System;
    let compiled = pendula::compile::portable::PortableModel::new(d, None, None)
        .compile()
        .unwrap();
    assert!(compiled.is_native(), "no machine code on this host");
    let mut native = compiled.system(p);
    let mut interpreted = compiled.interpreted().system(p);
    let n = y.len();
    let mut out = vec![0.0; n * n];
    let mut g = c.benchmark_group(name);
    g.bench_function("rhs_generated", |b| {
        b.iter(|| generated.0(black_box(0.3), black_box(y), black_box(p), &mut out[..n]))
    });
    g.bench_function("rhs_portable_native", |b| {
        b.iter(|| native.rhs(black_box(0.3), black_box(y), &mut out[..n]))
    });
    g.bench_function("rhs_portable_interpreted", |b| {
        b.iter(|| interpreted.rhs(black_box(0.3), black_box(y), &mut out[..n]))
    });
    g.bench_function("jacobian_generated", |b| {
        b.iter(|| generated.1(black_box(0.3), black_box(y), black_box(p), &mut out))
    });
    g.bench_function("jacobian_portable_native", |b| {
        b.iter(|| native.jacobian(black_box(0.3), black_box(y), &mut out))
    });
    g.bench_function("jacobian_portable_interpreted", |b| {
        b.iter(|| interpreted.jacobian(black_box(0.3), black_box(y), &mut out))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let m1 = model("elliptic_pendulum");
    let d1 = derive(&m1, "paper", 3).unwrap();
    let p1 = [0.7, 0.9, 5.0];
    group(
        c,
        "rhs_model1_eq6",
        &first_order(&d1, d1.rhs_truncation()),
        &[0.3, -0.2],
        &p1,
        generated::elliptic_pendulum_paper::rhs,
        Some(hand_written::model1_paper_rhs),
    );
    let m2 = model("spring_body_ellipse");
    let d2 = derive(&m2, "exact", 3).unwrap();
    group(
        c,
        "rhs_model2_exact",
        &first_order(&d2, None),
        &[0.1, 0.3, -0.2, 0.05, -0.1, 0.2],
        &[0.3, 0.5, 1.1, 2.0, 1.7, 0.4, 1.3, 6.0],
        generated::spring_body_ellipse_exact::rhs,
        Some(hand_written::model2_exact_rhs),
    );
    let d1x = derive(&m1, "exact", 3).unwrap();
    portable_group(
        c,
        "portable_model1_exact",
        &d1x,
        &[0.3, -0.2],
        &p1,
        (
            generated::elliptic_pendulum_exact::rhs,
            generated::elliptic_pendulum_exact::jacobian,
        ),
    );
    portable_group(
        c,
        "portable_model2_exact",
        &d2,
        &[0.1, 0.3, -0.2, 0.05, -0.1, 0.2],
        &[0.3, 0.5, 1.1, 2.0, 1.7, 0.4, 1.3, 6.0],
        (
            generated::spring_body_ellipse_exact::rhs,
            generated::spring_body_ellipse_exact::jacobian,
        ),
    );
    let s1 = solve(&d1.series, &d1.quasilinear).unwrap();
    let sf = solution(&s1, &d1.scaled.parameters);
    // the solution has no state: wrap it in the common signature
    fn gen_solution(t: f64, _y: &[f64], p: &[f64], out: &mut [f64]) {
        generated::elliptic_pendulum_paper::solution(t, p, out)
    }
    group(
        c,
        "solution_model1_order3",
        &sf,
        &[],
        &p1,
        gen_solution,
        None,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
