//! Stages 5–6: a derived first-order system y' = F(τ, y; p) as a fast
//! evaluator (Symbolica's JIT) and as exported Rust source, checked against
//! the bundled generated module of the same model.
//!
//! `cargo run --release --example evaluate_and_export`
use pendula::compile::evaluate::first_order;
use pendula::generated::elliptic_pendulum_exact as generated;
use pendula::{Backend, Evaluator, Model, derive};
use std::collections::HashMap;

fn main() -> pendula::Result<()> {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations/elliptic_pendulum.toml");
    let model = Model::load(&file)?;
    let d = derive(&model, &model.default_variant, 3)?;
    // y = (phi, phi_t), p = (Omega, nu, mu): the exact scaled equations
    let f = first_order(&d, None);
    let mut jit = Evaluator::new(&f, &HashMap::new(), Backend::Jit)?;
    let (t, y, p) = (0.3, [0.2, -0.1], [2.5, 0.8, 5.0]);
    let mut by_jit = [0.0; 2];
    jit.call(t, &y, &p, &mut by_jit);
    let mut by_module = [0.0; 2];
    generated::rhs(t, &y, &p, &mut by_module);
    println!("state {:?}, parameters {:?}", f.state, f.params);
    println!("F by the JIT:              {by_jit:?}");
    println!("F by the generated module: {by_module:?}");
    assert!((by_jit[1] - by_module[1]).abs() <= 1e-12 * (1.0 + by_jit[1].abs()));
    // the same system as a self-contained Rust module (first lines)
    let sol = pendula::solve(&d.series, &d.quasilinear);
    let source = pendula::export::rust_module(&d, None, sol.as_ref())?;
    for line in source.lines().take(12) {
        println!("{line}");
    }
    Ok(())
}
