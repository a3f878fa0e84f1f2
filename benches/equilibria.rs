//! Equilibria and modes: `modes` of the double pendulum (Euler–Lagrange,
//! the equilibria of the circle form, four linearizations, characteristic
//! polynomials factored, closed-form roots and shapes; Symbolica), and a
//! continuation of the upright equilibrium of Ziegler's damped column in the
//! follower load P from 0 to 3 (m = l = k = 1, c = 0.05, default step
//! 3/50, its Hopf point at P ≈ 1.4655 located and its first Lyapunov
//! coefficient computed) on its generated module.
//! `benches/peers/equilibria.sh` runs SymPy's `Linearizer` and AUTO-07p
//! on the same problems side by side. Run with `cargo bench --bench equilibria`.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, criterion_group, criterion_main};
use pendula::analysis::equilibria::Tag;
use pendula::analysis::equilibria::{
    EquilibriumRequest, equilibrium_continuation, equilibrium_problem,
};
use pendula::linear::{ModesRequest, modes};
use pendula::model::Model;
use std::path::Path;

fn model(path: &str) -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

/// The Ziegler branch of the bench and of the peer.
fn ziegler() -> EquilibriumRequest {
    let fixed = [("m", 1.0), ("l", 1.0), ("k", 1.0), ("c", 0.05)]
        .map(|(k, v)| (k.to_string(), v))
        .into();
    EquilibriumRequest::new("P", (0.0, 3.0), fixed)
}

fn bench(c: &mut Criterion) {
    let double = model("derivations/double_pendulum.toml");
    let request = ModesRequest::new("exact");
    assert_eq!(modes(&double, &request).unwrap().points.len(), 4);
    let mut g = c.benchmark_group("equilibria");
    g.sample_size(10);
    g.bench_function("modes_double_pendulum", |b| {
        b.iter(|| modes(&double, &request).unwrap())
    });
    let column = model("derivations/ziegler.toml");
    let problem = equilibrium_problem(&pendula::derive(&column, "exact", 0).unwrap()).unwrap();
    let branch = equilibrium_continuation(&problem, &ziegler()).unwrap();
    assert!(branch.complete(), "{}", branch.reason());
    assert_eq!(
        branch
            .points
            .iter()
            .filter(|p| p.tag == Some(Tag::Hopf))
            .count(),
        1
    );
    g.bench_function("continue_ziegler", |b| {
        b.iter(|| equilibrium_continuation(&problem, &ziegler()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
