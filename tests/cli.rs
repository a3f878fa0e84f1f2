//! The command line as a user runs it. This binary never calls Symbolica
//! itself, so that the `pendula` processes it starts may.

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "common/compiled.rs"]
mod compiled;
#[path = "fuzz/fuzz.rs"]
mod fuzz;
#[path = "common/hand_written.rs"]
mod hand_written;
#[path = "common/labels.rs"]
mod labels;
#[path = "common/shooting.rs"]
mod shooting;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[path = "cli/bad_input.rs"]
mod bad_input;
#[path = "cli/charts.rs"]
mod charts;
#[path = "cli/conservative.rs"]
mod conservative;
#[path = "cli/continuation.rs"]
mod continuation;
#[path = "cli/coupled_orbits.rs"]
mod coupled_orbits;
#[path = "cli/curves.rs"]
mod curves;
#[path = "cli/documents.rs"]
mod documents;
#[path = "cli/equilibria.rs"]
mod equilibria;
#[path = "cli/flutter.rs"]
mod flutter;
#[path = "cli/hopf.rs"]
mod hopf;
#[path = "cli/lindstedt.rs"]
mod lindstedt;
#[path = "cli/locking.rs"]
mod locking;
#[path = "cli/modes.rs"]
mod modes;
#[path = "cli/orbits.rs"]
mod orbits;
#[path = "cli/reproduce.rs"]
mod reproduce;
#[path = "cli/resonance.rs"]
mod resonance;
#[path = "cli/schemas.rs"]
mod schemas;
#[path = "cli/second_order.rs"]
mod second_order;
#[path = "cli/shards.rs"]
mod shards;
#[path = "cli/simulate.rs"]
mod simulate;
#[path = "cli/solve.rs"]
mod solve;
#[path = "cli/stability.rs"]
mod stability;
#[path = "cli/torus.rs"]
mod torus;

use bad_input::bad_model_files;
use locking::is_temporary;
use reproduce::small_model_folder;
use schemas::{assert_follows_schema, schema_violation};

fn pendula(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// Run `args` with `--out` a temporary file; it must succeed, and the file
/// is the JSON document returned.
fn json_document(args: &[&str]) -> serde_json::Value {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out.json");
    let o = pendula(&[args, &["--out", out.to_str().unwrap()]].concat());
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap()
}

/// Run `args`, expect exit code 2, exactly one line on stderr equal to
/// `pendula: {expected}` (the lock's waiting notice aside), and no `out` file.
fn expect_error(args: &[&str], expected: &str, out: &Path) {
    let o = pendula(args);
    check_error(args, &o, expected, out);
}

fn check_error(args: &[&str], o: &std::process::Output, expected: &str, out: &Path) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| !l.contains("waiting for it"))
        .collect();
    assert_eq!(o.status.code(), Some(2), "{args:?}: stderr {stderr}");
    assert_eq!(lines.len(), 1, "{args:?}: want one line, got {stderr}");
    assert_eq!(lines[0], format!("pendula: {expected}"), "{args:?}");
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}
