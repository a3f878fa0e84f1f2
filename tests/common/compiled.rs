//! Compile a small Rust program with `rustc` and run it: the checks of the
//! exported modules (shared by the test binaries).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Write `main.rs` (next to the modules already in `dir`) and compile it with
/// `rustc -O`; the test fails with rustc's message if it does not compile.
pub fn compile(dir: &Path, main: &str) -> PathBuf {
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let bin = dir.join("bin");
    let c = Command::new("rustc")
        .args(["--edition", "2021", "-O", "main.rs", "-o"])
        .arg(&bin)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        c.status.success(),
        "rustc: {}",
        String::from_utf8_lossy(&c.stderr)
    );
    bin
}

/// Run `bin` with `args`; it must succeed and print exactly `count` numbers.
pub fn run_values(bin: &Path, args: &[String], count: usize) -> Vec<f64> {
    let r = Command::new(bin).args(args).output().unwrap();
    assert!(
        r.status.success(),
        "{}: {:?} {}",
        bin.display(),
        r.status,
        String::from_utf8_lossy(&r.stderr)
    );
    let got: Vec<f64> = String::from_utf8_lossy(&r.stdout)
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(got.len(), count, "{}: one value per output", bin.display());
    got
}

/// Wrap the LaTeX fragment `body` in an amsmath article in `dir`, compile it
/// with pdflatex (the test fails where it does not compile) and return the
/// log (pdflatex's standard output).
pub fn pdflatex(dir: &Path, body: &str) -> String {
    let doc = format!(
        "\\documentclass{{article}}\n\\usepackage{{amsmath}}\n\\begin{{document}}\n{body}\\end{{document}}\n"
    );
    std::fs::write(dir.join("doc.tex"), doc).unwrap();
    let o = Command::new("pdflatex")
        .args(["-interaction=nonstopmode", "-halt-on-error", "doc.tex"])
        .current_dir(dir)
        .output()
        .expect("pdflatex is needed by this test: apt-get install texlive-latex-base");
    let log = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success() && dir.join("doc.pdf").exists(),
        "pdflatex failed: {log}"
    );
    log
}

/// The widest overfull box of a pdflatex log, in pt (0 where none): a row
/// that runs past the margin.
pub fn widest_overfull(log: &str) -> f64 {
    log.lines()
        .filter(|l| l.starts_with("Overfull \\hbox"))
        .map(|line| {
            line.split('(')
                .nth(1)
                .and_then(|r| r.split("pt").next())
                .and_then(|x| x.parse().ok())
                .unwrap_or(f64::INFINITY)
        })
        .fold(0.0, f64::max)
}
