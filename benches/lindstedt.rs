//! Derive + Lindstedt–Poincaré for the free pendulum and the undamped
//! Duffing oscillator at orders 2, 4, 8 in 1/μ (the side-by-side run with
//! the `asymptotics` package: `bash benches/peers/lindstedt.sh`).
//! Run with `cargo bench --bench lindstedt` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pendula::derive::derive;
use pendula::model::Model;
use pendula::solve::lindstedt::{Amplitude, LindstedtOptions, lindstedt};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lindstedt");
    g.sample_size(10);
    for (name, path) in [
        ("simple_pendulum", "derivations/simple_pendulum.toml"),
        ("duffing", "tests/models/duffing_scaled.toml"),
    ] {
        let m = Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
        let options = LindstedtOptions::new("q", "A", Amplitude::Initial);
        for n in [2, 4, 8] {
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, &n| {
                b.iter(|| {
                    let d = derive(&m, "exact", n).unwrap();
                    lindstedt(&d.series, &d.quasilinear, &options).unwrap()
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
