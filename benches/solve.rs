//! Derive + solve the perturbation hierarchy of model 1 at orders 1..8, and of
//! model 2 (Φ's Hill operator as a series in b, or by harmonic balance).
//! Run with `cargo bench --bench solve` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pendula::derive::derive;
use pendula::model::Model;
use pendula::solve::{SolveOptions, solve, solve_fixing_constants};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let m = Model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations/elliptic_pendulum.toml"),
    )
    .unwrap();
    let mut g = c.benchmark_group("solve");
    g.sample_size(10);
    for n in 1..=8 {
        g.bench_with_input(BenchmarkId::new("elliptic_pendulum", n), &n, |b, &n| {
            b.iter(|| {
                let d = derive(&m, "exact", n).unwrap();
                solve(&d.series, &d.quasilinear).unwrap()
            })
        });
    }
    let m2 = Model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations/spring_body_ellipse.toml"),
    )
    .unwrap();
    // model 2: derive through mu^-(N+1) (Theta's free constant), solve through mu^-N
    for (n, k) in [(0, 2), (1, 0), (1, 1), (1, 2)] {
        let options = SolveOptions {
            parametric: Some(("b".into(), k)),
            harmonic_balance: None,
        };
        g.bench_with_input(
            BenchmarkId::new("spring_body_ellipse_series_in_b", format!("order{n}_b{k}")),
            &n,
            |b, &n| {
                b.iter(|| {
                    let d = derive(&m2, "exact", n).unwrap();
                    solve_fixing_constants(&d, &options, None, || derive(&m2, "exact", n + 1))
                        .unwrap()
                        .unwrap()
                })
            },
        );
    }
    let values: Vec<(String, symbolica::atom::Atom)> = [
        ("a", 0.1),
        ("b", 0.1),
        ("h", 1.0),
        ("G", 1.0),
        ("omega_n", 3.2),
        ("gamma", 0.5),
        ("sigma", 2.3),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), pendula::solve::hill::decimal(*v)))
    .collect();
    let hb = SolveOptions {
        parametric: None,
        harmonic_balance: Some(12),
    };
    g.bench_function("spring_body_ellipse_harmonic_balance/order1", |b| {
        b.iter(|| {
            let d = derive(&m2, "exact", 1).unwrap();
            solve_fixing_constants(&d, &hb, Some(&values), || derive(&m2, "exact", 2))
                .unwrap()
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
