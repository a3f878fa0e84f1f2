//! The command line as a user runs it. This binary never calls Symbolica
//! itself, so that the `pendula` processes it starts may.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn pendula(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn expect_error(args: &[&str], expected: &str, out: &Path) {
    let o = pendula(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| !l.contains("waiting for it"))
        .collect();
    assert_eq!(o.status.code(), Some(2), "{args:?}: stderr {stderr}");
    assert_eq!(lines.len(), 1, "{args:?}: want one line, got {stderr}");
    assert!(
        lines[0].starts_with("pendula: ") && lines[0].contains(expected),
        "{args:?}: '{}' lacks '{expected}'",
        lines[0]
    );
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn every_bad_input_gets_one_line_exit_2_and_no_output() {
    let dir = root().join("tests/bad_input");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out.json");
    let mut n = 0;
    for path in pendula::cli::toml_files(&dir) {
        let src = std::fs::read_to_string(&path).unwrap();
        let expected = src
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{} lacks '# expect:'", path.display()));
        let p = path
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        expect_error(
            &[
                "derive",
                &p,
                "--format",
                "json",
                "--out",
                out.to_str().unwrap(),
            ],
            expected,
            &out,
        );
        n += 1;
    }
    assert!(n >= 15, "only {n} bad inputs");
}

#[test]
fn bad_arguments_are_reported_too() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out.txt");
    let o = out.to_str().unwrap();
    expect_error(
        &["derive", "derivations", "--out", o],
        "derivations:0:0: file: is a directory",
        &out,
    );
    expect_error(
        &["derive", "derivations/missing.toml", "--out", o],
        "cannot read",
        &out,
    );
    expect_error(
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "-1",
            "--out",
            o,
        ],
        "order -1 is out of range",
        &out,
    );
    expect_error(
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "1000",
            "--out",
            o,
        ],
        "order 1000 is out of range",
        &out,
    );
    expect_error(
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--variant",
            "nope",
            "--out",
            o,
        ],
        "no variant 'nope'",
        &out,
    );
}

#[test]
fn derive_json_follows_the_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d.json");
    let o = pendula(&[
        "derive",
        "derivations/elliptic_pendulum.toml",
        "--variant",
        "paper",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["model"], "elliptic_pendulum");
    assert_eq!(v["time"], "tau");
    assert_eq!(v["large_parameter"], "mu");
    let acc = &v["accelerations"][0];
    assert_eq!(acc["coordinate"], "phi");
    // every expression is in the plain syntax, re-parsable by the model-file parser
    for s in acc["series"].as_array().unwrap() {
        pendula::expr::parse(s["expr"].as_str().unwrap()).unwrap();
    }
    assert_eq!(acc["series"][2]["expr"], "-1/2*phi^2*sin(tau)");
}

#[test]
fn two_runs_at_once_both_finish() {
    let tmp = tempfile::tempdir().unwrap();
    let spawn = |name: &str| {
        Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args([
                "derive",
                "derivations/double_pendulum.toml",
                "--format",
                "json",
                "--out",
                tmp.path().join(name).to_str().unwrap(),
            ])
            .current_dir(root())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn("a.json"), spawn("b.json"));
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(
        a.status.success() && b.status.success(),
        "{} / {}",
        String::from_utf8_lossy(&a.stderr),
        String::from_utf8_lossy(&b.stderr)
    );
    let (ja, jb) = (
        std::fs::read_to_string(tmp.path().join("a.json")).unwrap(),
        std::fs::read_to_string(tmp.path().join("b.json")).unwrap(),
    );
    assert_eq!(ja, jb);
    // started together, one of them had to wait for the other's Symbolica lock, and said so
    let said = |o: &std::process::Output| {
        String::from_utf8_lossy(&o.stderr).contains("waiting for it to finish")
    };
    assert!(
        said(&a) || said(&b),
        "neither run reported waiting for the lock"
    );
}

#[test]
fn solving_at_a_resonance_is_an_error_that_names_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s.json");
    let o = out.to_str().unwrap();
    expect_error(
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2,nu=1",
            "--out",
            o,
        ],
        "harmonic 2, Omega^2 - 4 = 0 (enters at order 1)",
        &out,
    );
    expect_error(
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5",
            "--out",
            o,
        ],
        "no value for the parameter 'nu'",
        &out,
    );
    expect_error(
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=x",
            "--out",
            o,
        ],
        "--set: 'x' in 'Omega=x' is not a number",
        &out,
    );
    expect_error(
        &["solve", "derivations/kapitza_pendulum.toml", "--out", o],
        "time-dependent or nonlinear coefficients",
        &out,
    );
    // near a resonance: a warning, and the solution is written
    let r = pendula(&[
        "solve",
        "derivations/elliptic_pendulum.toml",
        "--set",
        "Omega=3.01,nu=1",
        "--format",
        "json",
        "--out",
        o,
    ]);
    assert!(r.status.success());
    assert!(
        String::from_utf8_lossy(&r.stderr).contains("warning: near the resonance Omega^2 - 9 = 0")
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["solutions"][0]["coordinate"], "phi");
    assert_eq!(
        v["solutions"][0]["orders"][0]["harmonics"][0]["kind"],
        "sin"
    );
    assert_eq!(v["solutions"][0]["orders"][0]["harmonics"][0]["n"], 1);
    // phi_0 = sin(tau)/(Omega^2 - 1), evaluated independently
    let c0 = v["values"]["solutions"][0]["orders"][0]["harmonics"][0]["value"]
        .as_f64()
        .unwrap();
    assert!((c0 - 1.0 / (3.01f64.powi(2) - 1.0)).abs() < 1e-12);
    assert_eq!(v["resonances"].as_array().unwrap().len(), 4);
}
