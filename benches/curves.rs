//! Curves of bifurcations in two parameters: the damped Mathieu
//! oscillator's first tongue (c = 0.05, δ ∈ [0, 0.6], ε from 0.3 to its tip
//! and back) as one period-doubling curve of rest, of about 200 points (step
//! 7·10⁻⁴) and at the default step,
//! against the 100 × 100-cell chart over δ ∈ [0.1, 0.2], ε ∈ [0.05, 0.3]
//! that resolves its left edge to 10⁻³ in δ; and the damped Duffing
//! oscillator's fold curve in (w, F) through its cusp (c = 0.02, γ = 1,
//! 200 points at most), a curve of orbits. Run with `cargo bench --bench
//! curves`.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, criterion_group, criterion_main};
use pendula::analysis::{
    Axis, ChartRequest, Condition, CurveRequest, Family, OrbitProblem, Period, Span, Special,
    Start, chart, curve,
};
use pendula::model::Model;
use std::path::Path;

fn problem(path: &str) -> OrbitProblem {
    let m = Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    OrbitProblem::new(&pendula::derive(&m, "exact", 0).unwrap()).unwrap()
}

fn fixed(pairs: &[(&str, f64)]) -> std::collections::HashMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn tongue(step: Option<f64>) -> CurveRequest {
    let mut r = CurveRequest::new(
        Condition::Doubling,
        Span::new("delta", 0.0, 0.6),
        Span::new("eps", 0.3, 0.0),
        fixed(&[("c", 0.05)]),
        Family::Forced(Period::Forcing),
    );
    r.step = step;
    r
}

fn cusp() -> CurveRequest {
    let mut r = CurveRequest::new(
        Condition::Fold,
        Span::new("w", 0.9, 1.6),
        Span::new("F", 0.02, 0.002),
        fixed(&[("c", 0.02), ("gamma", 1.0)]),
        Family::Forced(Period::Forcing),
    );
    r.index = 2;
    r.max_points = 200;
    r
}

fn bench(c: &mut Criterion) {
    let mathieu = problem("derivations/damped_mathieu.toml");
    for step in [Some(7e-4), None] {
        let t = curve(&mathieu, &tongue(step)).unwrap();
        let tip = t.tagged(Special::Turn).count();
        assert!(t.complete() && tip == 1, "{}", t.reason());
        eprintln!("tongue, step {step:?}: {} points", t.points.len());
    }
    let axis = |name: &str, from, to| Axis {
        name: name.into(),
        from,
        to,
        n: 100,
    };
    let params = ["delta", "eps", "c"].map(String::from);
    let mut grid = ChartRequest::new(
        &params,
        axis("delta", 0.1, 0.2),
        Some(axis("eps", 0.05, 0.3)),
    )
    .unwrap();
    grid.fixed = fixed(&[("c", 0.05)]);
    grid.start = Start::Zero;
    assert_eq!(chart(&mathieu, &grid).unwrap().cells.len(), 10_000);
    let duffing = problem("derivations/forced_duffing.toml");
    let f = curve(&duffing, &cusp()).unwrap();
    assert_eq!(f.tagged(Special::Cusp).count(), 1);
    eprintln!("cusp curve: {} points", f.points.len());
    let mut g = c.benchmark_group("curves");
    g.sample_size(10);
    g.bench_function("pd_curve_damped_mathieu_200_points", |b| {
        b.iter(|| curve(&mathieu, &tongue(Some(7e-4))).unwrap())
    });
    g.bench_function("pd_curve_damped_mathieu_default_step", |b| {
        b.iter(|| curve(&mathieu, &tongue(None)).unwrap())
    });
    g.bench_function("chart_10000_cells_damped_mathieu", |b| {
        b.iter(|| chart(&mathieu, &grid).unwrap())
    });
    g.bench_function("fold_curve_duffing_cusp", |b| {
        b.iter(|| curve(&duffing, &cusp()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
