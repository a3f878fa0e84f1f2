//! Continuation speed: a 200-point branch of the damped Duffing oscillator
//! through its primary resonance (Ω from 1.6 down, δ = 0.1, β₃ = 1, f = 0.1,
//! μ = 1, first step 0.004, capped at 200 points) and a 100-point backbone of
//! the free pendulum (θ₀ from 0.05, first step 0.005, capped at 100 points),
//! both on their generated modules. `benches/peers/scipy_continuation.py`
//! runs the same branches with SciPy; `benches/peers/continuation.sh` runs
//! both side by side. Run with `cargo bench --bench continuation`.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pendula::analysis::{ContinuationRequest, Family, OrbitProblem, Period, Start, continuation};
use pendula::model::Model;
use std::path::Path;

fn problem(path: &str) -> OrbitProblem {
    let m = Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    OrbitProblem::new(&pendula::derive(&m, "exact", 0).unwrap()).unwrap()
}

/// The Duffing branch of the bench and of the peer.
fn duffing() -> ContinuationRequest {
    let fixed = [("delta", 0.1), ("beta3", 1.0), ("f", 0.1), ("mu", 1.0)]
        .map(|(k, v)| (k.to_string(), v))
        .into();
    ContinuationRequest {
        start: Start::Zero,
        step: Some(0.004),
        max_points: 200,
        rtol: 1e-12,
        ..ContinuationRequest::new("Omega", (1.6, 0.2), fixed, Family::Forced(Period::Forcing))
    }
}

/// The pendulum's backbone of the bench and of the peer.
fn backbone() -> ContinuationRequest {
    let fixed = [("mu".to_string(), 1.0)].into();
    ContinuationRequest {
        step: Some(0.005),
        max_points: 100,
        rtol: 1e-12,
        ..ContinuationRequest::new("q", (0.05, 3.0), fixed, Family::Backbone { coordinate: 0 })
    }
}

fn bench(c: &mut Criterion) {
    for (name, path, request, points) in [
        (
            "continuation_duffing",
            "derivations/damped_duffing.toml",
            duffing(),
            200,
        ),
        (
            "continuation_backbone",
            "derivations/simple_pendulum.toml",
            backbone(),
            100,
        ),
    ] {
        let p = problem(path);
        let run = continuation(&p, &request).unwrap();
        assert_eq!(run.points.len(), points, "{name}: {}", run.stop);
        let mut g = c.benchmark_group(name);
        g.throughput(Throughput::Elements(points as u64));
        g.sample_size(10);
        g.bench_function(format!("points_{points}"), |b| {
            b.iter(|| continuation(&p, &request).unwrap())
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
