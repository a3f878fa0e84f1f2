//! Integrators on model 1 (exact equation, generated module) over τ ∈ [0, 200π],
//! the whole `tables` computation, and `reproduce` end to end.
//! Run with `cargo bench --bench integrate` (one Symbolica process at a time).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use pendula::compile::system::{Native, System};
use pendula::model::Model;
use pendula::numeric::integrate::{Options, dop853, rk4};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn bench(c: &mut Criterion) {
    let m = Model::load(&root().join("derivations/elliptic_pendulum.toml")).unwrap();
    let exact = pendula::compile::native::find(&m, "exact").expect("generated module");
    let params = [2.5, 0.8, 5.0];
    let mut y0 = [0.0; 2];
    (exact.solution.unwrap().1)(0.0, &params, &mut y0);
    let t_end = 200.0 * std::f64::consts::PI;
    let mut g = c.benchmark_group("integrate_model1_200pi");
    g.sample_size(20);
    for rtol in [1e-8, 1e-12] {
        let opts = Options {
            rtol,
            atol: rtol,
            dense: false,
            ..Options::default()
        };
        g.bench_function(format!("dop853_rtol_{rtol:e}"), |b| {
            b.iter(|| {
                let mut sys = Native {
                    compiled: exact,
                    params: params.to_vec(),
                };
                dop853(
                    |t, y, d| sys.rhs(t, y, d),
                    0.0,
                    black_box(&y0),
                    t_end,
                    &opts,
                    |_| {},
                )
                .unwrap()
            })
        });
    }
    // the limit: the right-hand-side calls alone, as many as DOP853 makes at
    // rtol 1e-12 (67 925), called in a dependent chain as the stages are (each
    // call's input depends on the previous output), so that no two overlap
    let calls = {
        let opts = Options {
            rtol: 1e-12,
            atol: 1e-12,
            dense: false,
            ..Options::default()
        };
        let mut sys = Native {
            compiled: exact,
            params: params.to_vec(),
        };
        let (_, stats) =
            dop853(|t, y, d| sys.rhs(t, y, d), 0.0, &y0, t_end, &opts, |_| {}).unwrap();
        stats.evaluations
    };
    g.bench_function(format!("rhs_calls_alone_{calls}"), |b| {
        b.iter(|| {
            let mut sys = Native {
                compiled: exact,
                params: params.to_vec(),
            };
            let (mut y, mut d) = (black_box(y0), [0.0; 2]);
            let h = black_box(1e-3);
            for k in 0..calls {
                sys.rhs(k as f64 * h, &y, &mut d);
                y[0] += h * d[0];
                y[1] += h * d[1];
            }
            y
        })
    });
    g.bench_function("rk4_100_steps_per_period", |b| {
        b.iter(|| {
            let mut sys = Native {
                compiled: exact,
                params: params.to_vec(),
            };
            rk4(
                |t, y, d| sys.rhs(t, y, d),
                0.0,
                black_box(&y0),
                t_end,
                10_000,
                |_, _| {},
            )
            .unwrap()
        })
    });
    g.finish();

    let rows =
        pendula::paper::tables::load_paper_rows(&root().join("data/paper_tables.csv")).unwrap();
    let mut g = c.benchmark_group("tables");
    g.sample_size(10);
    g.bench_function("tables_1_to_5", |b| {
        b.iter(|| pendula::paper::tables::compute(&m, &rows).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("reproduce");
    g.sample_size(10);
    let out = tempfile::tempdir().unwrap();
    g.bench_function("reproduce_end_to_end", |b| {
        b.iter(|| {
            pendula::paper::reproduce::run(
                &root().join("derivations"),
                &root().join("data/paper_tables.csv"),
                out.path(),
                3,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
