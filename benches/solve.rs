//! Derive + solve the perturbation hierarchy of model 1 at orders 1..8.
//! Run with `cargo bench --bench solve` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pendula::derive::derive;
use pendula::model::Model;
use pendula::solve::solve;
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
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
