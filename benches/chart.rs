//! Chart cells per second: model 1 on its generated module, and a copy of the
//! Mathieu model kept outside `derivations/` (`benches/models/mathieu.toml`,
//! no generated module: the portable form, the path of a user's model), on
//! one thread and on every core; and the cold start of the user's path
//! (derive, portable form, compile). The cells are those of
//! `benches/peers/scipy_chart.py`, which `benches/peers/chart.sh` runs side by
//! side. Run with `cargo bench --bench chart` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pendula::analysis::{Axis, ChartRequest, OrbitProblem, Period, PortableProblem, SURVEY, Start};
use pendula::model::Model;
use std::path::Path;

fn model(path: &str) -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

fn axis(name: &str, from: f64, to: f64, n: usize) -> Axis {
    Axis {
        name: name.into(),
        from,
        to,
        n,
    }
}

/// Model 1 at μ = 5 over Ω = 0.3…2.5 (12) × ν = 0…2 (5), from the paper's
/// start [0, 1/(Ω² − 1)].
fn model1_request(threads: usize) -> ChartRequest {
    let parse = |t: &str| pendula::expr::parse(t).unwrap();
    ChartRequest {
        x: axis("Omega", 0.3, 2.5, 12),
        y: Some(axis("nu", 0.0, 2.0, 5)),
        fixed: [("mu".to_string(), 5.0)].into(),
        period: Period::Forcing,
        start: Start::Expressions(vec![parse("0"), parse("1/(Omega^2 - 1)")]),
        limits: SURVEY,
        filters: Vec::new(),
        threads: Some(threads),
    }
}

/// Mathieu over a = −1…6 (15) × q = 0.25…2 (4), from rest.
fn mathieu_request(threads: usize) -> ChartRequest {
    ChartRequest {
        x: axis("a", -1.0, 6.0, 15),
        y: Some(axis("q", 0.25, 2.0, 4)),
        fixed: Default::default(),
        period: Period::Forcing,
        start: Start::Zero,
        limits: SURVEY,
        filters: Vec::new(),
        threads: Some(threads),
    }
}

fn group(
    c: &mut Criterion,
    name: &str,
    problem: &OrbitProblem,
    request: impl Fn(usize) -> ChartRequest,
) {
    let cells = request(1).x.n * request(1).y.as_ref().map_or(1, |a| a.n);
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(cells as u64));
    g.sample_size(10);
    for threads in [1, all] {
        let req = request(threads);
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| pendula::analysis::chart(problem, &req).unwrap())
        });
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    let m1 = model("derivations/elliptic_pendulum.toml");
    let d1 = pendula::derive(&m1, "exact", 0).unwrap();
    let p1 = OrbitProblem::new(&d1).unwrap();
    group(c, "chart_model1_generated", &p1, model1_request);
    let mm = model("benches/models/mathieu.toml");
    let dm = pendula::derive(&mm, "exact", 0).unwrap();
    let portable = PortableProblem::of(&dm).unwrap();
    assert!(
        portable.native().is_none() && portable.rhs.is_some(),
        "the portable path"
    );
    let pm = portable.problem().unwrap();
    group(c, "chart_mathieu_portable", &pm, mathieu_request);
    let mut g = c.benchmark_group("chart_mathieu_cold");
    g.sample_size(10);
    g.bench_function("derive_portable_compile", |b| {
        b.iter(|| {
            let d = pendula::derive(&mm, "exact", 0).unwrap();
            PortableProblem::of(&d).unwrap().problem().unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
