//! Derive + expand: model 1 at orders 1..10, model 2 at orders 1..4.
//! Run with `cargo bench --bench derive` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pendula::derive::derive;
use pendula::model::Model;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations");
    let mut g = c.benchmark_group("derive");
    g.sample_size(10);
    for (file, orders) in [
        ("elliptic_pendulum.toml", 1..=10),
        ("spring_body_ellipse.toml", 1..=4),
    ] {
        let m = Model::load(&root.join(file)).unwrap();
        for n in orders {
            g.bench_with_input(BenchmarkId::new(m.name.clone(), n), &n, |b, &n| {
                b.iter(|| derive(&m, &m.default_variant, n).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
