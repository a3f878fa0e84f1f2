//! Library-level tests, in pipeline order. One binary (Symbolica: one thread).

#[path = "../common/compiled.rs"]
mod compiled;
mod damping;
mod euler_lagrange;
mod evaluate;
#[path = "../common/hand_written.rs"]
mod hand_written;
mod perturbation;
mod properties;
mod round_trip;
mod series;
mod snapshots;
mod studies;

use pendula::model::Model;
use std::path::PathBuf;

/// All bundled model files (at least the eight bundled today: a loop over
/// them must never pass over none).
pub fn models() -> Vec<Model> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations");
    let all: Vec<Model> = pendula::io::toml_files(&dir)
        .iter()
        .map(|p| Model::load(p).unwrap())
        .collect();
    assert!(all.len() >= 8, "only {} bundled models found", all.len());
    all
}

/// A model by name.
pub fn model(name: &str) -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("derivations")
        .join(format!("{name}.toml"));
    Model::load(&p).unwrap()
}

/// Series order used for each model in tests and snapshots.
pub fn test_order(m: &Model) -> i64 {
    if m.coordinates.len() > 2 { 1 } else { 3 }
}
