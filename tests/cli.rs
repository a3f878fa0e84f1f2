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

#[path = "cli/charts.rs"]
mod charts;
#[path = "cli/conservative.rs"]
mod conservative;
#[path = "cli/continuation.rs"]
mod continuation;
#[path = "cli/lindstedt.rs"]
mod lindstedt;
#[path = "cli/orbits.rs"]
mod orbits;
#[path = "cli/resonance.rs"]
mod resonance;
#[path = "cli/shards.rs"]
mod shards;
#[path = "cli/torus.rs"]
mod torus;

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

/// The bad model files: the first line of each says `# expect: MESSAGE`,
/// the whole line the command must print.
fn bad_model_files() -> Vec<(String, String)> {
    let dir = root().join("tests/bad_input");
    pendula::io::toml_files(&dir)
        .iter()
        .map(|path| {
            let src = std::fs::read_to_string(path).unwrap();
            let expected = src
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("# expect: "))
                .unwrap_or_else(|| panic!("{} lacks '# expect:'", path.display()))
                .to_string();
            let p = path
                .strip_prefix(root())
                .unwrap()
                .to_str()
                .unwrap()
                .to_string();
            (p, expected)
        })
        .collect()
}

/// Bad command-line options: the arguments and the whole line expected.
/// `OUT` stands for the output file, which must not be written.
const BAD_OPTIONS: &[(&[&str], &str)] = &[
    // a misspelt option keeps clap's tip on its one line
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vray",
            "Omega=1.5:1.6",
            "--out",
            "OUT",
        ],
        "unexpected argument '--vray' found; did you mean '--vary'?",
    ),
    (
        &[
            "solve",
            "derivations/spring_body_ellipse.toml",
            "--variant",
            "h_over_d",
            "--out",
            "OUT",
        ],
        "derivations/spring_body_ellipse.toml: the series of Theta'' starts at order -1 (mu^1, term a*cos(tau)/beta): Theta is larger than its scaling assumes, and the hierarchy needs orders >= 0; rescaled: with theta = Theta (Theta mu^1 larger) the hierarchy fails too: the order-0 term of beta'' is not a polynomial in the coordinates and velocities: cos(Theta), sin(Theta)",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--variant",
            "b_over_ell",
            "--out",
            "OUT",
        ],
        "derivations/elliptic_pendulum.toml: the series of phi'' starts at order -2 (mu^2, term sin(tau)): phi is larger than its scaling assumes, and the hierarchy needs orders >= 0; rescaled: no change of scale mends it: with phi mu^2 larger, Phi = phi/mu would grow like mu^1",
    ),
    (
        &[
            "solve",
            "tests/models/forced_internal_resonance.toml",
            "--resonance",
            "Omega = 1 + sigma*mu^-1",
            "--out",
            "OUT",
        ],
        "tests/models/forced_internal_resonance.toml: the slow flow is built for one coordinate, and this model has 2 (q, r): at Omega = 1 the O(1) frequencies are w1 = 1, w2 = 2, in internal resonance w2 = 2*w1; coupled resonances are not built",
    ),
    (
        &[
            "solve",
            "derivations/coupled_oscillators.toml",
            "--resonance",
            "Omega = 1 + sigma*mu^-1",
            "--out",
            "OUT",
        ],
        "derivations/coupled_oscillators.toml: the slow flow is built for one coordinate, and this model has 2 (x1, x2): at Omega = 1 the O(1) frequencies are w1 = 1, w2 = 1.732051; coupled resonances are not built",
    ),
    (
        &[
            "response",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--vary",
            "sigma=-4:1",
            "--set",
            "delta=0.5,f=1,beta3=1,mu=3",
            "--out",
            "OUT",
        ],
        "--set: 'mu' does not enter the slow flow (its parameters: beta3, delta, f)",
    ),
    (
        &[
            "response",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--vary",
            "s=-4:1",
            "--set",
            "delta=0.5,f=1,beta3=1",
            "--out",
            "OUT",
        ],
        "--vary: 's' is not the detuning: --resonance declares 'sigma', vary it",
    ),
    (
        &[
            "response",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--vary",
            "sigma=-4:1",
            "--set",
            "delta=0.5,f=0,beta3=1",
            "--out",
            "OUT",
        ],
        "--vary: no fixed point of the slow flow has sigma in [-4, 1] at amplitudes 1e-6 to 1e6",
    ),
    (
        &[
            "response",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--vary",
            "sigma=1:-4",
            "--set",
            "delta=0.5,f=1,beta3=1",
            "--out",
            "OUT",
        ],
        "--vary: the range 1:-4 must be finite and increasing",
    ),
    (
        &[
            "response",
            "tests/models/damped_mathieu_weak.toml",
            "--resonance",
            "Omega = 1/2 + sigma*mu^-1",
            "--vary",
            "sigma=-1:1",
            "--set",
            "delta=0.1,eta=1",
            "--out",
            "OUT",
        ],
        "--amplitude-max: not given, and fixed points with the detuning in [-1, 1] reach amplitudes beyond 1e6: the response is unbounded there: give the largest amplitude to trace",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Nu = 1 + sigma*mu^-2",
            "--out",
            "OUT",
        ],
        "--resonance: 'Nu' is not a parameter of the scaled equations (Omega, delta, beta3, f)",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 2/9 + sigma*mu^-2",
            "--out",
            "OUT",
        ],
        "derivations/damped_duffing.toml: not a resonance of the O(1) operator: at Omega = 2/9 the O(1) operator is X'' + (4/81)*X: its frequency is not a rational multiple p/r (r <= 8) of the forcing frequency",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--out",
            "OUT",
        ],
        "derivations/damped_duffing.toml: the ordering is not a distinguished limit: the damping (delta)*X_t at O(1); the forcing f*cos(tau) at order 0: at the distinguished limit damping, forcing and nonlinearity enter with the detuning at order 2 (scale them to mu^-2)",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-1",
            "--out",
            "OUT",
        ],
        "derivations/damped_duffing.toml: the ordering is not a distinguished limit: nothing but the detuning enters at order 1; the first terms enter at order 2: declare the detuning at mu^-2",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + f*mu^-2",
            "--out",
            "OUT",
        ],
        "--resonance: the detuning 'f' is already a parameter of the scaled equations",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--lindstedt",
            "X:A",
            "--out",
            "OUT",
        ],
        "the argument '--resonance <P = P0 + SIGMA*mu^-K>' cannot be used with '--lindstedt <Q:A>'",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--parametric",
            "beta3:2",
            "--out",
            "OUT",
        ],
        "the argument '--resonance <P = P0 + SIGMA*mu^-K>' cannot be used with '--parametric <NAME:ORDER>'",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--variant",
            "paper",
            "--resonance",
            "Omega = 1 + sigma*mu^-4",
            "--out",
            "OUT",
        ],
        "--resonance: the detuning's order 4 is beyond the truncation of variant 'paper' (its equations stop at mu^-3)",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma^2*mu^-2",
            "--out",
            "OUT",
        ],
        "--resonance: '1 + sigma^2*mu^-2' is not 1 + sigma*mu^-K with K >= 1",
    ),
    (
        &[
            "solve",
            "derivations/damped_driven_pendulum.toml",
            "--lindstedt",
            "Theta:A",
            "--out",
            "OUT",
        ],
        "derivations/damped_driven_pendulum.toml: the equation of Theta depends on the time tau (term f*cos(tau) at order 0): Lindstedt-Poincare is for autonomous models",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--lindstedt",
            "x:A",
            "--out",
            "OUT",
        ],
        "--lindstedt: 'x' is not a scaled coordinate of derivations/simple_pendulum.toml (scaled coordinates: q)",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--lindstedt",
            "q:mu",
            "--out",
            "OUT",
        ],
        "--lindstedt: the amplitude name 'mu' is already a name of derivations/simple_pendulum.toml (choose another, e.g. mu_amp)",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--lindstedt",
            "q:A",
            "--parametric",
            "mu:2",
            "--out",
            "OUT",
        ],
        "the argument '--lindstedt <Q:A>' cannot be used with '--parametric <NAME:ORDER>'",
    ),
    (
        &[
            "solve",
            "derivations/elastic_pendulum.toml",
            "--lindstedt",
            "x:A",
            "--out",
            "OUT",
        ],
        "derivations/elastic_pendulum.toml: the O(1) equation of x is not an oscillator (x'' = -w0^2 x): a constant force at O(1) (lam): its equilibrium is not at x = 0 (shift the coordinate)",
    ),
    (
        &[
            "solve",
            "derivations/double_pendulum.toml",
            "--lindstedt",
            "q1:A",
            "--out",
            "OUT",
        ],
        "derivations/double_pendulum.toml: the O(1) equation of q1 is not an oscillator (q1'' = -w0^2 q1): it is coupled at O(1) to q2 (q1'' = ... + (kappa)*q2): its normal modes mix the coordinates (rewrite the model in modal coordinates)",
    ),
    (
        &[
            "solve",
            "tests/models/internal_resonance.toml",
            "--lindstedt",
            "q:A",
            "--out",
            "OUT",
        ],
        "tests/models/internal_resonance.toml: internal resonance: at order 1 the harmonic 2 of the oscillation of q forces r at its own O(1) frequency 2 (the O(1) frequencies are commensurate: no periodic solution with r slaved)",
    ),
    (
        &[
            "solve",
            "tests/models/slaved_pair.toml",
            "--lindstedt",
            "q:A",
            "--set",
            "W=4,c=1,mu=3,A=1",
            "--out",
            "OUT",
        ],
        "tests/models/slaved_pair.toml: A=1, W=4, c=1, mu=3 is resonant: harmonic 2, W - 4 = 0 (enters at order 1); the periodic solution does not exist there",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--lindstedt",
            "q:2A",
            "--out",
            "OUT",
        ],
        "--lindstedt: 'q:2A' is not COORDINATE:AMPLITUDE (two names, e.g. q:A)",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--lindstedt",
            "q:A",
            "--order",
            "2",
            "--set",
            "mu=1,A=20",
            "--out",
            "OUT",
        ],
        "--set: the series gives the frequency -24 at these values: not a frequency (the amplitude is too large for the series)",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--segments",
            "0",
            "--out",
            "OUT",
        ],
        "--segments: must lie in 1..=64, got 0",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "zz=0:1",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--out",
            "OUT",
        ],
        "--vary: 'zz' is neither a parameter (Omega, delta, beta3, f, mu) nor a coordinate (X) of the equations",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=0:1",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1,Omega=2",
            "--out",
            "OUT",
        ],
        "--set: 'Omega' is varied by --vary: it cannot be set too",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1:1",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--out",
            "OUT",
        ],
        "--vary: 'Omega=1:1': FROM and TO are equal",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=0.5:1",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--amplitude",
            "X=1",
            "--out",
            "OUT",
        ],
        "--amplitude: derivations/damped_duffing.toml is forced: its orbits have the forcing's period and are isolated, not a family picked by an amplitude",
    ),
    (
        &[
            "continue",
            "derivations/van_der_pol.toml",
            "--vary",
            "eps=0.1:1",
            "--amplitude",
            "x=1",
            "--out",
            "OUT",
        ],
        "--amplitude: derivations/van_der_pol.toml is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--switch",
            "--out",
            "OUT",
        ],
        "--switch: no period doubling was found on the branch from Omega = 1.5: nothing to switch to",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--switch",
            "BP",
            "--out",
            "OUT",
        ],
        "--switch: no branch point was found on the branch from Omega = 1.5: nothing to switch to",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--switch",
            "NS",
            "--out",
            "OUT",
        ],
        "invalid value 'NS' for '--switch [<SWITCH>]' (possible values: PD, BP)",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--period",
            "-1",
            "--out",
            "OUT",
        ],
        "--period: the period (-1) is -1 here, not a positive number",
    ),
    (
        &[
            "continue",
            "derivations/simple_pendulum.toml",
            "--vary",
            "q=0.1:1",
            "--set",
            "mu=1",
            "--period",
            "0",
            "--out",
            "OUT",
        ],
        "--period: the period guess is 0, not a positive number",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--initial",
            "1,2,3",
            "--out",
            "OUT",
        ],
        "--initial: 3 values given, the state has 2 (X, X_t)",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=1.5:1.6",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--step",
            "0",
            "--out",
            "OUT",
        ],
        "--step: must be a positive number, got 0",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "X=1:2",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--out",
            "OUT",
        ],
        "--vary: 'X' is a coordinate: only a conservative autonomous model's family has an amplitude to vary, and derivations/damped_duffing.toml is forced",
    ),
    (
        &[
            "continue",
            "derivations/simple_pendulum.toml",
            "--vary",
            "mu=1:2",
            "--out",
            "OUT",
        ],
        "--amplitude: the equations of derivations/simple_pendulum.toml are autonomous and conservative: their orbits come in families; pick the members by --amplitude NAME=A or --energy E, or vary the amplitude itself (--vary q=FROM:TO)",
    ),
    (
        &[
            "continue",
            "derivations/damped_duffing.toml",
            "--vary",
            "Omega=0.5:1",
            "--set",
            "delta=0.1,beta3=1,f=0.1,mu=1",
            "--energy",
            "0.5",
            "--out",
            "OUT",
        ],
        "--energy: derivations/damped_duffing.toml is forced: its orbits have the forcing's period and are isolated, not a family picked by an energy",
    ),
    (
        &[
            "continue",
            "derivations/van_der_pol.toml",
            "--vary",
            "eps=0.1:1",
            "--energy",
            "1",
            "--out",
            "OUT",
        ],
        "--energy: derivations/van_der_pol.toml is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family",
    ),
    (
        &[
            "continue",
            "derivations/simple_pendulum.toml",
            "--vary",
            "q=0.1:1",
            "--set",
            "mu=1",
            "--energy",
            "0.5",
            "--out",
            "OUT",
        ],
        "--energy: --vary q varies the amplitude itself: give no --energy",
    ),
    (
        &[
            "continue",
            "derivations/simple_pendulum.toml",
            "--vary",
            "mu=1:2",
            "--energy",
            "-0.5",
            "--out",
            "OUT",
        ],
        "--energy: -0.5 is not above the energy at rest, 0 (the minimum of the potential there): no oscillation has it",
    ),
    (
        &[
            "continue",
            "derivations/simple_pendulum.toml",
            "--vary",
            "mu=1:2",
            "--energy",
            "0.5",
            "--amplitude",
            "q=1",
            "--out",
            "OUT",
        ],
        "the argument '--energy <ENERGY>' cannot be used with '--amplitude <AMPLITUDE>'",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "zz=0:1:3",
            "--set",
            "q=0.5",
            "--out",
            "OUT",
        ],
        "--x: 'zz' is not a parameter of the equations (a, q)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--y",
            "a=0:1:3",
            "--out",
            "OUT",
        ],
        "--y: 'a' is swept by --x already",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=1:1:3",
            "--set",
            "q=0.5",
            "--out",
            "OUT",
        ],
        "--x: 'a=1:1:3': FROM and TO are equal",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:1",
            "--set",
            "q=0.5",
            "--out",
            "OUT",
        ],
        "--x: 'a=0:1:1': a sweep needs N >= 2 values",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:1001",
            "--y",
            "q=0:1:1001",
            "--out",
            "OUT",
        ],
        "--y: 1002001 cells: at most 1000000 in one run (split the sweep)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--initial",
            "1,2,3",
            "--out",
            "OUT",
        ],
        "--initial: 3 values given, the state has 2 (w, w_t)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--threads",
            "0",
            "--out",
            "OUT",
        ],
        "--threads: must be at least 1",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--initial",
            "0,1/zz",
            "--out",
            "OUT",
        ],
        "--initial: 'zz' in '1/zz' is not a parameter (a, q)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--rtol",
            "0.5",
            "--out",
            "OUT",
        ],
        "--rtol: must lie in [1e-14, 1e-3], got 0.5",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--max-shift",
            "-1",
            "--out",
            "OUT",
        ],
        "--max-shift: must be a positive number, got -1",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--max-state",
            "10*zz",
            "--out",
            "OUT",
        ],
        "--max-state: 'zz' is not a parameter (a, q)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "q=0.5",
            "--period",
            "2*pi/zz",
            "--out",
            "OUT",
        ],
        "--period: 'zz' is not a parameter (a, q)",
    ),
    (
        &[
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=0:1:3",
            "--set",
            "a=1,q=0.5",
            "--out",
            "OUT",
        ],
        "--set: 'a' is swept: it cannot be set too",
    ),
    (
        &[
            "solve",
            "derivations/spring_body_ellipse.toml",
            "--parametric",
            "b",
            "--out",
            "OUT",
        ],
        "--parametric: 'b' is not NAME:ORDER",
    ),
    (
        &[
            "solve",
            "derivations/spring_body_ellipse.toml",
            "--parametric",
            "b:two",
            "--out",
            "OUT",
        ],
        "--parametric: the order 'two' is not a whole number",
    ),
    (
        &[
            "solve",
            "derivations/spring_body_ellipse.toml",
            "--parametric",
            "zeta:1",
            "--out",
            "OUT",
        ],
        "--parametric: 'zeta' is not a parameter of the scaled equations (a, b, h, G, omega_n, gamma, sigma, mu)",
    ),
    (
        &[
            "solve",
            "tests/models/forced_mathieu.toml",
            "--order",
            "1",
            "--out",
            "OUT",
        ],
        "tests/models/forced_mathieu.toml: the leading-order operator of X has time-dependent coefficients: term (-alpha*cos(tau))*X (a Hill operator: solve it as a series in a parameter it vanishes with, or at given parameter values) at order 0: give --parametric NAME:ORDER or the model's [solve] parametric key, or --set for harmonic balance",
    ),
    (
        &["derive", "derivations", "--out", "OUT"],
        "derivations: file: is a directory, not a model file",
    ),
    (
        &["derive", "derivations/missing.toml", "--out", "OUT"],
        "derivations/missing.toml: file: cannot read: No such file or directory (os error 2)",
    ),
    (
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "-1",
            "--out",
            "OUT",
        ],
        "--order: -1 is out of range (0 to 30)",
    ),
    (
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "1000",
            "--out",
            "OUT",
        ],
        "--order: 1000 is out of range (0 to 30)",
    ),
    (
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--variant",
            "nope",
            "--out",
            "OUT",
        ],
        "--variant: derivations/simple_pendulum.toml has no variant 'nope' (variants: exact)",
    ),
    (
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--compare-paper",
            "--out",
            "OUT",
        ],
        "--compare-paper: derivations/paper holds no transcription of a printed equation of 'simple_pendulum'",
    ),
    (
        &[
            "solve",
            "derivations/simple_pendulum.toml",
            "--compare-paper",
            "--out",
            "OUT",
        ],
        "--compare-paper: derivations/paper holds no transcription of a printed solution of 'simple_pendulum'",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--variant",
            "paper",
            "--order",
            "4",
            "--out",
            "OUT",
        ],
        "--order: 4 exceeds the truncation of variant 'paper' (its equations stop at mu^-3); solve to --order 3 at most",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2,nu=1",
            "--out",
            "OUT",
        ],
        "derivations/elliptic_pendulum.toml: Omega=2, nu=1 is resonant: harmonic 2, Omega^2 - 4 = 0 (enters at order 1); the periodic solution does not exist there",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5",
            "--out",
            "OUT",
        ],
        "--set: no value for the parameter 'nu' (parameters: Omega, nu, mu)",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=x",
            "--out",
            "OUT",
        ],
        "--set: 'x' in 'Omega=x' is not a number",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=1,g=9.81",
            "--out",
            "OUT",
        ],
        "--set: 'g' is not a parameter of the scaled equations (parameters: Omega, nu, mu)",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omgea=2.5,nu=1",
            "--out",
            "OUT",
        ],
        "--set: 'Omgea' is not a parameter of the scaled equations (parameters: Omega, nu, mu)",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=1.7,Omega=2,nu=1",
            "--out",
            "OUT",
        ],
        "--set: 'Omega' is given twice",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=inf,nu=1",
            "--out",
            "OUT",
        ],
        "--set: 'Omega=inf' is not finite",
    ),
    (
        &[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,,nu=1",
            "--out",
            "OUT",
        ],
        "--set: empty entry in 'Omega=2.5,,nu=1'",
    ),
    (
        // the option overrides the model file's [solve] parametric = "alpha:2"
        &[
            "solve",
            "derivations/kapitza_pendulum.toml",
            "--parametric",
            "Omega:1",
            "--out",
            "OUT",
        ],
        "derivations/kapitza_pendulum.toml: the operator of q with periodic coefficients: the periodic part of its operator does not vanish at Omega = 0: -alpha*cos(tau)",
    ),
    (
        &[
            "stability",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=0",
            "--out",
            "OUT",
        ],
        "--set: mu = 0: the large parameter must be nonzero",
    ),
    (
        &[
            "stability",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5",
            "--out",
            "OUT",
        ],
        "--set: no value for the parameter 'nu' (parameters: Omega, nu, mu)",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8",
            "--out",
            "OUT",
        ],
        "--set: no value for the parameter 'mu' (parameters: Omega, nu, mu)",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=0",
            "--out",
            "OUT",
        ],
        "--set: mu = 0: the large parameter must be nonzero",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--initial",
            "0.1",
            "--out",
            "OUT",
        ],
        "--initial: 1 values given, the state has 2 (phi, phi_t)",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--initial",
            "NaN,0",
            "--out",
            "OUT",
        ],
        "--initial: 'NaN' is not finite",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--method",
            "rk4",
            "--steps",
            "0",
            "--out",
            "OUT",
        ],
        "--steps: must be at least 1",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--rtol",
            "0",
            "--out",
            "OUT",
        ],
        "--rtol: must lie strictly between 0 and 1, got 0",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--rtol",
            "1",
            "--out",
            "OUT",
        ],
        "--rtol: must lie strictly between 0 and 1, got 1",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--t-end",
            "-1",
            "--out",
            "OUT",
        ],
        "--t-end: must be a positive number, got -1",
    ),
    (
        &[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--samples",
            "0",
            "--out",
            "OUT",
        ],
        "--samples: must be at least 1",
    ),
    (
        &["tables", "--derivations", "no/such/folder", "--out", "OUT"],
        "--derivations: no/such/folder: no such file or folder",
    ),
    (
        &["tables", "--data", "no/such/file.csv", "--out", "OUT"],
        "--data: no/such/file.csv: no such file or folder",
    ),
    (
        &[
            "tables",
            "--data",
            "tests/models/bad_rows.csv",
            "--out",
            "OUT",
        ],
        "tests/models/bad_rows.csv:2: nu 'zero' is not a number",
    ),
    (
        &["reproduce", "--data", "no/such/file.csv", "--out", "OUT"],
        "--data: no/such/file.csv: no such file or folder",
    ),
    (
        &[
            "export",
            "tests/models/secular_drift.toml",
            "--variant",
            "nope",
            "--to",
            "rust",
            "--out",
            "OUT",
        ],
        "--variant: tests/models/secular_drift.toml has no variant 'nope' (variants: exact)",
    ),
    (
        &[
            "stability",
            "derivations/double_pendulum.toml",
            "--set",
            "lam=1,kappa=1,mu=5",
            "--out",
            "OUT",
        ],
        "--amplitude: the equations of derivations/double_pendulum.toml are autonomous and conservative: their orbits come in families; pick one by --amplitude NAME=A (a turning point), --energy E or --period T",
    ),
    (
        &[
            "stability",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=0.5,nu=1,mu=5",
            "--period",
            "-1",
            "--out",
            "OUT",
        ],
        "--period: must be a positive number, got -1",
    ),
    (
        &[
            "simulate",
            "derivations/simple_pendulum.toml",
            "--set",
            "mu=2",
            "--method",
            "euler",
            "--out",
            "OUT",
        ],
        "invalid value 'euler' for '--method <METHOD>' (possible values: dop853, rk4)",
    ),
    (
        &[
            "simulate",
            "derivations/simple_pendulum.toml",
            "--set",
            "mu=2",
            "--format",
            "xml",
            "--out",
            "OUT",
        ],
        "invalid value 'xml' for '--format <FORMAT>' (possible values: csv, json)",
    ),
    (
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--bogus",
            "--out",
            "OUT",
        ],
        "unexpected argument '--bogus' found",
    ),
    (
        &[
            "stability",
            "derivations/simple_pendulum.toml",
            "--out",
            "OUT",
        ],
        "missing required arguments: --set <SET>",
    ),
];

#[test]
fn every_bad_input_gets_its_one_line_exit_2_and_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out.json");
    let o = out.to_str().unwrap();
    let files = bad_model_files();
    for (path, expected) in &files {
        expect_error(
            &["derive", path, "--format", "json", "--out", o],
            expected,
            &out,
        );
    }
    for (args, expected) in BAD_OPTIONS {
        let args: Vec<&str> = args
            .iter()
            .map(|a| if *a == "OUT" { o } else { a })
            .collect();
        expect_error(&args, expected, &out);
    }
    let n = files.len() + BAD_OPTIONS.len();
    assert!(
        files.len() >= 35 && BAD_OPTIONS.len() >= 30,
        "only {n} bad inputs"
    );
}

#[test]
fn deep_input_is_an_error_not_a_crash() {
    // run as the binary with the ordinary main-thread stack (RUST_MIN_STACK,
    // set for the tests, would hide an overflow in a spawned thread)
    let tmp = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("derivations/simple_pendulum.toml")).unwrap();
    let out = tmp.path().join("out.json");
    let run = |name: &str, text: String| {
        let path = tmp.path().join(name);
        std::fs::write(&path, text).unwrap();
        let args = [
            "derive",
            path.to_str().unwrap(),
            "--order",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .env_remove("RUST_MIN_STACK")
            .output()
            .unwrap();
        (o, path)
    };
    let deep = format!("{}g{}", "(".repeat(20_000), ")".repeat(20_000));
    let (o, path) = run(
        "deep.toml",
        base.replace("g = \"g\"", &format!("g = \"{deep}\"")),
    );
    check_error(
        &["deep"],
        &o,
        &format!(
            "{}:17:1606: potentials[0].g: expression nested deeper than 1600 levels of parentheses, signs and powers in '{}…'",
            path.display(),
            "(".repeat(60)
        ),
        &out,
    );
    let (o, path) = run(
        "minus.toml",
        base.replace("g = \"g\"", &format!("g = \"{}g\"", "-".repeat(20_000))),
    );
    check_error(
        &["minus"],
        &o,
        &format!(
            "{}:17:1606: potentials[0].g: expression nested deeper than 1600 levels of parentheses, signs and powers in '{}…'",
            path.display(),
            "-".repeat(60)
        ),
        &out,
    );
    let (o, path) = run(
        "array.toml",
        base.replace(
            "direction = [\"1\", \"0\"]",
            &format!("direction = {}1{}", "[".repeat(20_000), "]".repeat(20_000)),
        ),
    );
    check_error(
        &["array"],
        &o,
        &format!("{}:18:92: toml: recursion limit exceeded", path.display()),
        &out,
    );
    // a long flat sum is not deep: it derives (g + g + … = 5000 g), and the
    // model's check, scaled to match, passes
    let sum = vec!["g"; 5000].join(" + ");
    let (o, _) = run(
        "sum.toml",
        base.replace("g = \"g\"", &format!("g = \"{sum}\""))
            .replace("\"-g/l*sin(theta)\"", "\"-5000*g/l*sin(theta)\""),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("q_tt + 5000*q = 0"), "{text}");
}

#[test]
fn derive_json_follows_the_schema() {
    let v = json_document(&[
        "derive",
        "derivations/elliptic_pendulum.toml",
        "--variant",
        "paper",
        "--format",
        "json",
    ]);
    assert_follows_schema("derivation.schema.json", &v);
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

/// `pendula derive` of the simple pendulum through mu^-2 as JSON into `out`,
/// started in the background with its stderr piped.
fn spawn_derive(out: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args([
            "derive",
            "derivations/simple_pendulum.toml",
            "--order",
            "2",
            "--format",
            "json",
            "--out",
        ])
        .arg(out)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// The lock as a user's other process holds it: a run started then says
/// that it waits, writes nothing while it waits, and finishes once the lock
/// is let go.
#[test]
fn a_run_waits_while_the_lock_is_held_and_finishes_once_it_is_free() {
    use fs2::FileExt;
    use std::io::BufRead;
    let path = pendula::symbolic::session::lock_path();
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .unwrap();
    lock.lock_exclusive().unwrap();
    // the holder's line names no live process: the run need not wait for an exit
    lock.set_len(0).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d.json");
    let mut child = spawn_derive(&out);
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut first = String::new();
    stderr.read_line(&mut first).unwrap();
    assert!(
        first.starts_with("pendula: another process is using Symbolica")
            && first.contains("waiting for it to finish"),
        "{first}"
    );
    std::thread::sleep(std::time::Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "it did not wait");
    assert!(!out.exists(), "it wrote while waiting");
    lock.unlock().unwrap();
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stderr, &mut rest).unwrap();
    let status = child.wait().unwrap();
    assert!(status.success(), "{rest}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["accelerations"][0]["series"][0]["expr"], "-q");
}

#[test]
fn runs_started_together_all_finish_with_complete_output() {
    // eight processes at the same instant, several rounds: each waits for the
    // Symbolica lock as long as it needs; none may abort, whatever the order
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference.json");
    let o = pendula(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--order",
        "2",
        "--format",
        "json",
        "--out",
        reference.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want = std::fs::read_to_string(&reference).unwrap();
    let v: serde_json::Value = serde_json::from_str(&want).unwrap();
    assert_eq!(v["accelerations"][0]["series"].as_array().unwrap().len(), 2);
    for round in 0..4 {
        let children: Vec<(PathBuf, std::process::Child)> = (0..8)
            .map(|i| {
                let out = tmp.path().join(format!("r{round}_{i}.json"));
                let child = spawn_derive(&out);
                (out, child)
            })
            .collect();
        for (out, child) in children {
            let o = child.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "round {round}: {:?} {}",
                o.status,
                String::from_utf8_lossy(&o.stderr)
            );
            assert_eq!(
                std::fs::read_to_string(&out).unwrap(),
                want,
                "round {round}"
            );
        }
    }
}

#[test]
fn near_a_resonance_solve_warns_and_still_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s.json");
    let o = out.to_str().unwrap();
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
    // the warning's rule, |D_n| < 0.05 (1 + n^2), from both sides: at harmonic
    // 3, D_3 = Omega^2 - 9 warns at Omega = 3.08 (0.4864 < 0.5) and not at
    // Omega = 3.09 (0.5481)
    for (omega, warns) in [("3.08", true), ("3.09", false)] {
        let r = pendula(&[
            "solve",
            "derivations/elliptic_pendulum.toml",
            "--set",
            &format!("Omega={omega},nu=1"),
            "--out",
            o,
        ]);
        assert!(r.status.success());
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(
            stderr.contains("warning: near the resonance Omega^2 - 9 = 0"),
            warns,
            "Omega = {omega}: {stderr}"
        );
    }
    assert_eq!(v["resonances"].as_array().unwrap().len(), 4);
}

#[test]
fn exported_rust_solution_compiles_alone_and_matches_the_evaluated_coefficients() {
    let tmp = tempfile::tempdir().unwrap();
    let (rs, js) = (tmp.path().join("sol.rs"), tmp.path().join("sol.json"));
    let model = "derivations/elliptic_pendulum.toml";
    let set = "Omega=2.7,nu=0.8,mu=7";
    assert!(
        pendula(&[
            "solve",
            model,
            "--order",
            "4",
            "--format",
            "rust",
            "--out",
            rs.to_str().unwrap()
        ])
        .status
        .success()
    );
    assert!(
        pendula(&[
            "solve",
            model,
            "--order",
            "4",
            "--format",
            "json",
            "--set",
            set,
            "--out",
            js.to_str().unwrap()
        ])
        .status
        .success()
    );
    let bin = compiled::compile(
        tmp.path(),
        "mod sol;\nfn main() {\n    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();\n    let mut out = [0.0; 2];\n    sol::solution(a[0], &a[1..], &mut out);\n    println!(\"{:e} {:e}\", out[0], out[1]);\n}\n",
    );
    // the same series from the JSON harmonics, evaluated here
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&js).unwrap()).unwrap();
    let mu = 7.0f64;
    let orders = v["values"]["solutions"][0]["orders"].as_array().unwrap();
    for tau in [0.0, 0.4, 1.3, 2.9, 5.5] {
        let (mut q, mut dq) = (0.0, 0.0);
        for o in orders {
            let k = o["order"].as_i64().unwrap() as i32;
            for h in o["harmonics"].as_array().unwrap() {
                let (n, c) = (h["n"].as_f64().unwrap(), h["value"].as_f64().unwrap());
                let (s, co) = (n * tau).sin_cos();
                let (f, df) = if h["kind"] == "sin" {
                    (s, n * co)
                } else {
                    (co, -n * s)
                };
                q += mu.powi(-k) * c * f;
                dq += mu.powi(-k) * c * df;
            }
        }
        let args = [tau.to_string(), "2.7".into(), "0.8".into(), "7".into()];
        let got = compiled::run_values(&bin, &args, 2);
        assert!(
            (got[0] - q).abs() <= 1e-12 * q.abs().max(1e-3),
            "tau {tau}: {} vs {q}",
            got[0]
        );
        assert!(
            (got[1] - dq).abs() <= 1e-12 * dq.abs().max(1e-3),
            "tau {tau}: {} vs {dq}",
            got[1]
        );
    }
}

/// A schema in schemas/ (written by `pendula schemas` from the structs).
fn schema(file: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("schemas").join(file))
        .unwrap_or_else(|e| panic!("schemas/{file}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// The schema `s` that applies to `v`: a `$ref` into `$defs` followed, and
/// of `anyOf`/`oneOf` branches (an optional value, an enum with data) the
/// first that is not null and, for an object, has every key of `v`.
fn resolve<'a>(
    root: &'a serde_json::Value,
    s: &'a serde_json::Value,
    v: &serde_json::Value,
) -> &'a serde_json::Value {
    if let Some(r) = s.get("$ref").and_then(|r| r.as_str()) {
        let name = r.strip_prefix("#/$defs/").expect("a local reference");
        return resolve(root, &root["$defs"][name], v);
    }
    let branches = s
        .get("anyOf")
        .or_else(|| s.get("oneOf"))
        .and_then(|a| a.as_array());
    if let Some(branches) = branches {
        let fits = |b: &&serde_json::Value| {
            let b = resolve(root, b, v);
            if b.get("type").and_then(|t| t.as_str()) == Some("null") {
                return false;
            }
            match (
                v.as_object(),
                b.get("properties").and_then(|p| p.as_object()),
            ) {
                (Some(m), Some(props)) => m.keys().all(|k| props.contains_key(k)),
                (Some(_), None) => false,
                _ => true,
            }
        };
        if let Some(b) = branches.iter().find(fits) {
            return resolve(root, b, v);
        }
    }
    s
}

/// The keys of every object of `v` come in the order of its schema's
/// `properties` (JSON Schema cannot say that; the structs' field order is
/// the documented order).
fn assert_key_order(
    root: &serde_json::Value,
    s: &serde_json::Value,
    v: &serde_json::Value,
    path: &str,
) {
    let s = resolve(root, s, v);
    match v {
        serde_json::Value::Object(m) => {
            let props = s["properties"]
                .as_object()
                .unwrap_or_else(|| panic!("{path}: an object where the schema has none"));
            let order: Vec<&String> = props.keys().collect();
            let at: Vec<usize> = m
                .keys()
                .map(|k| {
                    order
                        .iter()
                        .position(|o| *o == k)
                        .unwrap_or_else(|| panic!("{path}.{k}: not in the schema"))
                })
                .collect();
            assert!(
                at.windows(2).all(|w| w[0] < w[1]),
                "{path}: keys {:?} are not in the schema's order {order:?}",
                m.keys().collect::<Vec<_>>()
            );
            for (k, child) in m {
                assert_key_order(root, &props[k], child, &format!("{path}.{k}"));
            }
        }
        serde_json::Value::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                // a list's `items`, or a tuple's `prefixItems`
                let item = s
                    .get("items")
                    .or_else(|| s.get("prefixItems").and_then(|p| p.get(i)))
                    .unwrap_or_else(|| panic!("{path}: an array schema has items"));
                assert_key_order(root, item, e, &format!("{path}[{i}]"));
            }
        }
        _ => {}
    }
}

/// Why `v` does not follow schemas/`file`: validation errors (jsonschema)
/// and, if it validates, a key out of the schema's order. `None` if it follows.
fn schema_violation(file: &str, v: &serde_json::Value) -> Option<String> {
    let root = schema(file);
    let validator = jsonschema::validator_for(&root).expect("a valid schema");
    let errors: Vec<String> = validator
        .iter_errors(v)
        .map(|e| format!("{e} at '{}'", e.instance_path()))
        .collect();
    if !errors.is_empty() {
        return Some(errors.join("; "));
    }
    std::panic::catch_unwind(|| assert_key_order(&root, &root, v, ""))
        .err()
        .map(|p| {
            p.downcast_ref::<String>()
                .cloned()
                .unwrap_or_else(|| "key order".into())
        })
}

/// A document follows its schema: valid, and keys in the documented order.
fn assert_follows_schema(file: &str, v: &serde_json::Value) {
    if let Some(why) = schema_violation(file, v) {
        panic!("schemas/{file}: {why}");
    }
}

/// The ordered keys of each object level of a JSON value, by path (the
/// first object seen at a path; every other must have the same keys).
fn actual_keys(v: &serde_json::Value) -> std::collections::BTreeMap<String, Vec<String>> {
    fn walk(
        v: &serde_json::Value,
        path: &str,
        out: &mut std::collections::BTreeMap<String, Vec<String>>,
    ) {
        match v {
            serde_json::Value::Object(m) => {
                let keys: Vec<String> = m.keys().cloned().collect();
                let seen = out.entry(path.to_string()).or_insert_with(|| keys.clone());
                assert_eq!(*seen, keys, "two objects at {path} differ in their keys");
                for (k, child) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(child, &p, out);
                }
            }
            serde_json::Value::Array(a) => {
                for e in a {
                    walk(e, &format!("{path}[]"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = Default::default();
    walk(v, "", &mut out);
    out
}

#[test]
fn tables_json_has_the_documented_fields() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("t.json");
    let o = pendula(&[
        "tables",
        "--format",
        "json",
        "--data",
        "tests/models/two_rows.csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    // every key documented, in the documented order, none more
    assert_follows_schema("tables.schema.json", &v);
    assert_eq!(actual_keys(&v)["[]"].len(), 16);
    for r in rows {
        let d = r["paper_numeric"].as_f64().unwrap() - r["numeric"].as_f64().unwrap();
        assert!((r["numeric_difference"].as_f64().unwrap() - d).abs() < 1e-15);
    }
    // Omega = 1.5: phi_max = 1/(Omega^2 - 1) = 0.8 to O(mu^-2)
    assert!((rows[0]["analytic"].as_f64().unwrap() - 0.8).abs() < 1e-6);
}

/// A Symbolica lock that cannot be taken: one line naming the lock file,
/// exit code 2, nothing written (the library returns the error; the
/// binary prints it).
#[test]
fn a_lock_that_cannot_be_taken_stops_with_one_line_and_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let (home, out) = (tmp.path().join("home-file"), tmp.path().join("d.txt"));
    std::fs::write(&home, "").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(["derive", "derivations/simple_pendulum.toml", "--out"])
        .arg(&out)
        .current_dir(root())
        .env("HOME", &home)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let lock = home.join(".cache/pendula/symbolica.lock");
    assert!(
        stderr.starts_with(&format!(
            "pendula: cannot take the Symbolica lock {}: ",
            lock.display()
        )),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn stability_json_follows_the_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("st.json");
    let o = pendula(&[
        "stability",
        "derivations/elliptic_pendulum.toml",
        "--set",
        "Omega=2.5,nu=0.8,mu=50",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_follows_schema("stability.schema.json", &v);
    assert_eq!(actual_keys(&v)[""].len(), 11);
    assert_eq!(v["period_source"], "forcing");
    assert!(v["trivial_multipliers"].as_array().unwrap().is_empty());
    assert_eq!(v["stable"], true);
    // a conservative system: the two multipliers multiply to 1; at Omega = 2.5 they sit near -1
    let z: Vec<(f64, f64)> = v["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["re"].as_f64().unwrap(), m["im"].as_f64().unwrap()))
        .collect();
    let (re, im) = (
        z[0].0 * z[1].0 - z[0].1 * z[1].1,
        z[0].0 * z[1].1 + z[0].1 * z[1].0,
    );
    assert!((re - 1.0).abs() < 1e-6 && im.abs() < 1e-6, "{z:?}");
    // the same multipliers by the hand shooting on the equation written by
    // hand, from the leading-order orbit phi = sin(tau)/(Omega^2 - 1)
    let (omega, nu, mu) = (2.5, 0.8, 50.0);
    let rhs = |t: f64, y: &[f64; 2]| {
        let mut dy = [0.0; 2];
        hand_written::model1_exact_rhs(t, y, &[omega, nu, mu], &mut dy);
        dy
    };
    let guess = [0.0, 1.0 / (omega * omega - 1.0)];
    let (_, mm) = shooting::orbit(&rhs, std::f64::consts::TAU, &guess, (4000, 1e-10));
    for w in mm.complex_eigenvalues().iter() {
        let nearest = z
            .iter()
            .map(|(re, im)| (w.re - re).hypot(w.im - im))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-6, "{w} against {z:?}");
    }
    // near -1: the variational equation is d'' + (Omega^2 cos(phi/mu) + nu
    // cos(tau)/mu + ...) d = 0, whose multipliers are exp(+-2 pi i w) with w
    // = Omega = 5/2 up to O((nu/mu)^2, (phi/mu)^2) ~ 3e-4
    for (re, im) in &z {
        let angle = im.atan2(*re).abs();
        assert!(
            (angle - std::f64::consts::PI).abs() < 2.0 * std::f64::consts::PI * 1e-3,
            "{re} + {im} i"
        );
    }
}

#[test]
fn export_writes_the_generated_module_and_a_latex_document() {
    let tmp = tempfile::tempdir().unwrap();
    let rs = tmp.path().join("m.rs");
    let o = pendula(&[
        "export",
        "derivations/elliptic_pendulum.toml",
        "--variant",
        "paper",
        "--to",
        "rust",
        "--out",
        rs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the bundled module is exactly what `export` writes
    assert_eq!(
        std::fs::read_to_string(&rs).unwrap(),
        std::fs::read_to_string(root().join("src/generated/elliptic_pendulum_paper.rs")).unwrap()
    );
    // --order is the order of the series and the solution; --rhs series
    // takes the right-hand side from the series through that order
    for (rhs, header) in [
        (
            "exact",
            "Right-hand side: the exact scaled equations of motion.",
        ),
        (
            "series",
            "Right-hand side: the series of the equations of motion through mu^-2.",
        ),
    ] {
        let o = pendula(&[
            "export",
            "derivations/elliptic_pendulum.toml",
            "--order",
            "2",
            "--rhs",
            rhs,
            "--to",
            "rust",
            "--out",
            rs.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&rs).unwrap();
        assert!(text.contains(header), "{rhs}: {}", &text[..300]);
        assert!(text.contains("pub const SOLUTION_ORDER: i64 = 2;"), "{rhs}");
    }
    let tex = tmp.path().join("m.tex");
    let o = pendula(&[
        "export",
        "derivations/spring_body_ellipse.toml",
        "--to",
        "latex",
        "--out",
        tex.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc = std::fs::read_to_string(&tex).unwrap();
    assert!(doc.starts_with("\\documentclass") && doc.trim_end().ends_with("\\end{document}"));
    assert!(doc.contains("No closed-form solution"), "model 2 has none");
}

#[test]
fn reproduce_from_another_folder_writes_tables_figures_latex_and_an_index_byte_for_byte_again() {
    // run from a folder outside the checkout, with a relative --out: the
    // bundled models and data are found from the executable
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(["reproduce", "--out", "report"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(walk(&out).len() > 70, "only {} files", walk(&out).len());
    for f in [
        "report.md",
        "tables.md",
        "tables.csv",
        "latex/elliptic_pendulum.exact.tex",
        "latex/spring_body_ellipse.exact.tex",
        "audit/elliptic_pendulum.md",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let figures = [
        "case1",
        "case2",
        "case3",
        "case4",
        "case5",
        "convergence",
        "stability",
        "backbone_pendulum",
        "response_weak_duffing",
    ];
    for stem in figures {
        let png = std::fs::read(out.join(format!("figures/{stem}.png"))).unwrap();
        assert!(
            png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000,
            "{stem}.png"
        );
        let svg = std::fs::read_to_string(out.join(format!("figures/{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("dimensionless"),
            "{stem}.svg"
        );
    }
    // model 2: the four cases, the chart, and the drawings of both models
    for stem in [
        "model2_case1",
        "model2_case2",
        "model2_case3",
        "model2_case4",
        "model2_stability",
        "motion_model1",
        "motion_model2",
    ] {
        let png = std::fs::read(out.join(format!("figures/{stem}.png"))).unwrap();
        assert!(
            png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000,
            "{stem}.png"
        );
        let svg = std::fs::read_to_string(out.join(format!("figures/{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("Model"), "{stem}.svg");
    }
    // no label of any figure runs into another, and labels were read: a
    // title, axis descriptions and ticks at least (none parsed would pass
    // the overlap check with nothing checked)
    let mut checked = 0;
    for f in walk(&out) {
        if f.extension().is_some_and(|e| e == "svg") {
            let svg = std::fs::read_to_string(&f).unwrap();
            let read = labels::boxes(&svg).len();
            assert!(read >= 8, "{}: {read} labels read", f.display());
            checked += 1;
            let clashes = labels::overlaps(&svg);
            assert!(clashes.is_empty(), "{}: {clashes:?}", f.display());
        }
    }
    assert!(checked >= 17, "{checked} figures checked");
    for k in 1..=4 {
        let csv = std::fs::read_to_string(out.join(format!("figures/model2_case{k}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 3 + 18, "{header:?}");
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 2 * 801, "two values of mu, 801 samples each");
        for r in &rows {
            for v in r.split(',').skip(1) {
                assert!(v.parse::<f64>().unwrap().is_finite(), "{r}");
            }
        }
    }
    let index = std::fs::read_to_string(out.join("report.md")).unwrap();

    assert!(index.contains("## Findings") && index.contains("figures/stability.png"));
    assert!(index.contains("## Model 2") && index.contains("figures/model2_stability.png"));
    assert!(
        index.contains("Case (iv) (a = 0), μ = 20: Θ = Φ = 0 holds"),
        "the check of case (iv) is in the findings"
    );
    for f in [
        "solutions/spring_body_ellipse.exact.b2.txt",
        "solutions/spring_body_ellipse.exact.b2.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // the convergence slopes reported are those of the method: −(N + 1) for
    // N = 0..=4, each to 0.05 (a slope of −N, the order before, fails)
    for n in 0..=4 {
        let needle = format!("N = {n}: ");
        let at = index
            .find(&needle)
            .unwrap_or_else(|| panic!("{needle} not in the findings"));
        let slope: f64 = index[at + needle.len()..]
            .split([',', ' ', ')'])
            .next()
            .unwrap()
            .parse()
            .unwrap_or_else(|e| panic!("the slope after '{needle}': {e}"));
        assert!(
            (slope + (n as f64 + 1.0)).abs() < 0.05,
            "N = {n}: slope {slope}, not -{}",
            n + 1
        );
    }
    // beyond the paper: the pendulum's Lindstedt series approach its
    // numerical backbone as the order rises (theta_0 <= 1)
    let at = index
        .find("largest relative error against the orbits is ")
        .expect("the backbone's paragraph");
    let errors: Vec<f64> = index[at..]
        .split(" is ")
        .nth(1)
        .unwrap()
        .split(';')
        .next()
        .unwrap()
        .split(", ")
        .map(|e| e.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(errors.len(), 3, "{errors:?}");
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2] && errors[2] < 1e-6,
        "{errors:?}"
    );
    // nothing half-written is left behind
    let leftovers: Vec<_> = walk(&out).into_iter().filter(|p| is_temporary(p)).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // the whole output again, from the checkout with an absolute --out: the
    // same files, byte for byte (the README's claim of determinism)
    let again = tmp.path().join("again");
    let o = pendula(&["reproduce", "--out", again.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (fa, fb) = (walk(&out), walk(&again));
    let names = |files: &[PathBuf], base: &Path| -> Vec<PathBuf> {
        files
            .iter()
            .map(|p| p.strip_prefix(base).unwrap().to_path_buf())
            .collect()
    };
    assert_eq!(names(&fa, &out), names(&fb, &again));
    for (x, y) in fa.iter().zip(&fb) {
        assert!(
            std::fs::read(x).unwrap() == std::fs::read(y).unwrap(),
            "{} differs between two runs",
            x.strip_prefix(&out).unwrap().display()
        );
    }
}

#[test]
fn reproduce_names_a_bad_value_in_the_cases_file_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let models = tmp.path().join("models");
    std::fs::create_dir_all(models.join("paper")).unwrap();
    std::fs::copy(
        root().join("derivations/spring_body_ellipse.toml"),
        models.join("spring_body_ellipse.toml"),
    )
    .unwrap();
    let cases = std::fs::read_to_string(root().join("derivations/paper/cases_model2.toml"))
        .unwrap()
        .replace(
            "values = { a = 0.1, b = 0.2 }",
            "values = { a = 0.1, bb = 0.2 }",
        );
    std::fs::write(models.join("paper/cases_model2.toml"), &cases).unwrap();
    let line = cases.lines().position(|l| l.contains("bb = 0.2")).unwrap() + 1;
    let out = tmp.path().join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .arg("reproduce")
        .arg("--derivations")
        .arg(&models)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("pendula:") && !l.contains("waiting for it"))
        .collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains(&format!("cases_model2.toml:{line}:"))
            && lines[0].contains("cases.list[2].values")
            && lines[0].contains("'bb' is not a scaled parameter"),
        "{}",
        lines[0]
    );
    assert!(!out.exists() || walk(&out).is_empty(), "nothing written");
}

/// A folder with two small bundled models (no paper model: a quick `reproduce`).
fn small_model_folder(tmp: &Path) -> PathBuf {
    let models = tmp.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for m in ["simple_pendulum", "coupled_oscillators"] {
        std::fs::copy(
            root().join(format!("derivations/{m}.toml")),
            models.join(format!("{m}.toml")),
        )
        .unwrap();
    }
    models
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

#[test]
fn reproduce_of_a_folder_without_the_paper_says_why_and_repeats_itself() {
    // two runs over a small model directory give byte-identical files (the
    // whole bundled output is compared in reproduce_from_another_folder_…)
    let tmp = tempfile::tempdir().unwrap();
    let models = small_model_folder(tmp.path());
    let run = |name: &str| {
        let out = tmp.path().join(name);
        let o = pendula(&[
            "reproduce",
            "--derivations",
            models.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (a, b) = (run("a"), run("b"));
    // no section is dropped silently: without model 1 the report says why
    let index = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(
        index.contains("holds no `elliptic_pendulum.toml` (the paper's model 1)"),
        "{index}"
    );
    let (fa, fb) = (walk(&a), walk(&b));
    assert_eq!(fa.len(), fb.len());
    assert!(fa.len() > 5);
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.strip_prefix(&a).unwrap(), y.strip_prefix(&b).unwrap());
        assert_eq!(
            std::fs::read(x).unwrap(),
            std::fs::read(y).unwrap(),
            "{}",
            x.display()
        );
    }
}

#[test]
fn simulate_follows_the_series() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("sim.csv");
    let json = tmp.path().join("sim.json");
    let simulate = |method: &str, format: &str, out: &Path| {
        let o = pendula(&[
            "simulate",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=0.8,mu=20",
            "--method",
            method,
            "--steps",
            "400",
            "--format",
            format,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    // the series' error: its first omitted term, mu^-4 q_4(tau), from `solve --order 4`
    let sol = json_document(&[
        "solve",
        "derivations/elliptic_pendulum.toml",
        "--order",
        "4",
        "--set",
        "Omega=2.5,nu=0.8,mu=20",
        "--format",
        "json",
    ]);
    let q4: Vec<(bool, f64, f64)> = sol["values"]["solutions"][0]["orders"][4]["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| {
            (
                h["kind"] == "cos",
                h["n"].as_f64().unwrap(),
                h["value"].as_f64().unwrap(),
            )
        })
        .collect();
    assert!(!q4.is_empty());
    let omitted = |t: f64| -> f64 {
        q4.iter()
            .map(|(cos, n, c)| c * if *cos { (n * t).cos() } else { (n * t).sin() })
            .sum::<f64>()
            / 20f64.powi(4)
    };
    for method in ["dop853", "rk4"] {
        simulate(method, "csv", &csv);
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("tau,phi,phi_t"));
        let (mut n, mut worst, mut size) = (0, 0.0f64, 0.0f64);
        for l in lines {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let mut s = [0.0; 2];
            pendula::generated::elliptic_pendulum_exact::solution(v[0], &[2.5, 0.8, 20.0], &mut s);
            worst = worst.max((v[1] - s[0]).abs());
            size = size.max(omitted(v[0]).abs());
            n += 1;
        }
        assert_eq!(n, 1001);
        // started on the series (through mu^-3), the motion stays within the
        // series' error: at most 3 times its first omitted term
        assert!(
            worst < 3.0 * size,
            "{method}: gap {worst:e} to the series, its mu^-4 term {size:e}"
        );
        // the same run as JSON holds the same numbers
        simulate(method, "json", &json);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(v["columns"], serde_json::json!(["tau", "phi", "phi_t"]));
        let rows = v["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 1001);
        for (row, line) in rows.iter().zip(text.lines().skip(1)) {
            let from_csv: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let from_json: Vec<f64> = row
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            // CSV prints {:e} (shortest round-trip), JSON the shortest too
            assert_eq!(from_csv, from_json, "{method}");
        }
    }
}

/// `pendula chart` as a user runs it: JSON with its header, the same cells
/// as CSV, the same bytes on one thread and on two (the result does not
/// depend on scheduling), a figure, and exit code 3 with nothing written
/// where no cell has an orbit.
#[test]
fn chart_writes_the_same_cells_on_any_number_of_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "chart",
        "derivations/mathieu.toml",
        "--x",
        "a=-0.5:1.5:9",
        "--y",
        "q=0.2:1:3",
        "--initial",
        "zero",
    ];
    let run = |extra: &[&str], out: &Path| {
        let o = pendula(&[&args[..], extra, &["--out", out.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let plot = tmp.path().join("chart.png");
    let one = run(
        &["--threads", "1", "--plot", plot.to_str().unwrap()],
        &tmp.path().join("1.json"),
    );
    let two = run(&["--threads", "2"], &tmp.path().join("2.json"));
    assert_eq!(one, two, "one thread and two give the same document");
    let png = std::fs::read(&plot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000);
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_follows_schema("chart.schema.json", &v);
    let header = &v["header"];
    assert_eq!(header["model"], "mathieu");
    assert!(
        header["command"]
            .as_str()
            .unwrap()
            .starts_with("pendula chart derivations/mathieu.toml --x a=-0.5:1.5:9 --y q=0.2:1:3")
    );
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 27);
    // the unforced equation's orbit is rest; at a = -0.5 it is unstable, at
    // a = 0.5, q = 0.2 (between a0 and b1) stable
    assert_eq!(cells[0]["class"], "unstable");
    assert_eq!(cells[4]["class"], "stable");
    assert_eq!(cells[4]["state"], serde_json::json!([0.0, 0.0]));
    let csv = run(&["--format", "csv"], &tmp.path().join("c.csv"));
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("a,q,max_modulus,class,start,w,w_t"));
    for (line, cell) in lines.zip(cells) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[3], cell["class"].as_str().unwrap());
        let m: f64 = f[2].parse().unwrap();
        assert_eq!(m, cell["max_modulus"].as_f64().unwrap());
    }
    // a one-parameter sweep: no y in the cells, its figure |lambda|max against a
    let svg = tmp.path().join("sweep.svg");
    let sweep: serde_json::Value = serde_json::from_str(&run(
        &["--plot", svg.to_str().unwrap()][..],
        &tmp.path().join("s.json"),
    ))
    .unwrap();
    assert_eq!(sweep["cells"].as_array().unwrap().len(), 27);
    let o = pendula(&[
        "chart",
        "derivations/mathieu.toml",
        "--x",
        "a=-0.5:1.5:5",
        "--set",
        "q=0.2",
        "--plot",
        svg.to_str().unwrap(),
        "--out",
        tmp.path().join("one.json").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let one_d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("one.json")).unwrap())
            .unwrap();
    assert!(
        one_d["cells"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c.get("y").is_none())
    );
    assert!(one_d["header"]["grid"].get("y").is_none());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("<svg") && text.contains("largest Floquet modulus"),
        "sweep figure"
    );
    // no orbit anywhere: from a state far out Newton fails at every cell
    let out = tmp.path().join("none.json");
    let o = pendula(&[
        "chart",
        "derivations/damped_duffing.toml",
        "--x",
        "Omega=0.5:1.5:3",
        "--set",
        "delta=0.2,beta3=1,f=1,mu=1",
        "--initial",
        "1e8,0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no cell of the chart has an orbit (3 cells failed)"),
        "{err}"
    );
}

#[test]
fn tables_and_generate_work_from_another_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    run(&["tables", "--format", "csv", "--out", "t.csv"]);
    let rows = std::fs::read_to_string(tmp.path().join("t.csv")).unwrap();
    assert_eq!(
        rows.lines().count(),
        1 + 67,
        "a header and the 67 printed rows"
    );
    // the README's finding: none of the 67 printed values reproduces to its
    // printed digits, by any of the five computations
    run(&["tables", "--format", "json", "--out", "t.json"]);
    let text = std::fs::read_to_string(tmp.path().join("t.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 67);
    let data = std::fs::read_to_string(root().join("data/paper_tables.csv")).unwrap();
    let printed: Vec<Vec<&str>> = data
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let digits = |s: &str| s.split_once('.').map_or(0, |(_, d)| d.len() as i32);
    let agrees =
        |x: f64, s: &str| (x - s.parse::<f64>().unwrap()).abs() <= 0.5 * 10f64.powi(-digits(s));
    let mut reproduced = 0;
    for (r, p) in rows.iter().zip(&printed) {
        for (key, column) in [
            ("analytic", 4),
            ("analytic_exact", 4),
            ("numeric", 5),
            ("numeric_exact", 5),
            ("rk4", 5),
        ] {
            reproduced += usize::from(agrees(r[key].as_f64().unwrap(), p[column]));
        }
    }
    assert_eq!(reproduced, 0, "{reproduced} printed values reproduce");
    // generate into a folder of ours: the modules equal the bundled ones
    run(&["generate", "--out", "gen"]);
    let bundled = walk(&root().join("src/generated"));
    assert!(bundled.len() >= 12);
    for f in &bundled {
        let name = f.file_name().unwrap();
        assert_eq!(
            std::fs::read_to_string(tmp.path().join("gen").join(name)).unwrap(),
            std::fs::read_to_string(f).unwrap(),
            "{} is stale or differs",
            name.to_string_lossy()
        );
    }
}

#[test]
fn a_killed_reproduce_leaves_no_partial_file_and_the_next_run_cleans_up() {
    let tmp = tempfile::tempdir().unwrap();
    let models = small_model_folder(tmp.path());
    let out = tmp.path().join("out");
    let args = [
        "reproduce",
        "--derivations",
        models.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    // every write pauses while its temporary exists, so the kill lands then
    let mut child = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(args)
        .current_dir(root())
        .env("PENDULA_TEST_PAUSE_IN_WRITE_MS", "400")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    // wait for the third file's temporary: two files are final by then
    let temporary = loop {
        let files = walk_if_exists(&out);
        let finals = files.iter().filter(|p| !is_temporary(p)).count();
        if let Some(t) = files.iter().find(|p| is_temporary(p))
            && finals >= 2
        {
            break t.clone();
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before it was killed"
        );
        assert!(
            started.elapsed().as_secs() < 300,
            "no temporary seen in 300 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    // SIGKILL while the temporary exists: no chance to clean up
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(temporary.is_file(), "the killed run left its temporary");
    let before: Vec<(PathBuf, Vec<u8>)> = walk(&out)
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    let finals: Vec<&(PathBuf, Vec<u8>)> =
        before.iter().filter(|(p, _)| !is_temporary(p)).collect();
    assert!(finals.len() >= 2);
    // a temporary of another dead process, planted where the next run writes
    let mut gone = Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let planted = out
        .join("derivations")
        .join(format!("{}{dead}-planted", pendula::io::TEMP_PREFIX));
    std::fs::create_dir_all(planted.parent().unwrap()).unwrap();
    std::fs::write(&planted, "half a file").unwrap();
    // the next run completes, removes both temporaries, and every file the
    // killed run had put under its final name is complete: byte for byte
    // what the finished run writes
    let o = pendula(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!temporary.exists(), "{} left", temporary.display());
    assert!(!planted.exists(), "{} left", planted.display());
    let after = walk(&out);
    assert!(after.iter().all(|p| !is_temporary(p)), "{after:?}");
    assert!(
        after.len() > finals.len(),
        "the killed run had written everything"
    );
    for (p, bytes) in finals {
        assert_eq!(
            &std::fs::read(p).unwrap(),
            bytes,
            "{} was partial",
            p.display()
        );
    }
}

fn is_temporary(p: &Path) -> bool {
    p.file_name()
        .unwrap()
        .to_string_lossy()
        .starts_with(pendula::io::TEMP_PREFIX)
}

fn walk_if_exists(dir: &Path) -> Vec<PathBuf> {
    if dir.is_dir() { walk(dir) } else { Vec::new() }
}

#[test]
fn unwritable_output_and_blow_ups_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    // a regular file where a folder is needed (permission bits do not stop root)
    let blocker = tmp.path().join("file");
    std::fs::write(&blocker, "x").unwrap();
    let out = blocker.join("sub/out.json");
    expect_error(
        &[
            "derive",
            "derivations/simple_pendulum.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        &format!(
            "{}: cannot write: Not a directory (os error 20)",
            out.display()
        ),
        &out,
    );
    let dir = blocker.join("report");
    let o = pendula(&[
        "reproduce",
        "--derivations",
        "tests/models",
        "--out",
        dir.to_str().unwrap(),
    ]);
    check_error(
        &["reproduce"],
        &o,
        &format!(
            "{}: cannot write: {} is a file, not a folder",
            dir.display(),
            blocker.display()
        ),
        &dir,
    );
    // q'' = 4 q^3 (V = -q^4) runs off to infinity at t* = 0.927037 (see the model file)
    let csv = tmp.path().join("blow.csv");
    let args = [
        "simulate",
        "tests/models/blow_up.toml",
        "--set",
        "mu=1",
        "--initial",
        "1,0",
        "--t-end",
        "10",
        "--out",
        csv.to_str().unwrap(),
    ];
    let o = pendula(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let line = stderr
        .lines()
        .find(|l| !l.contains("waiting for it"))
        .unwrap_or_default();
    let prefix = "pendula: tests/models/blow_up.toml at mu=1: the step size underflowed at t = ";
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(line.starts_with(prefix), "{line}");
    let t: f64 = line[prefix.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((t - 0.927037).abs() < 1e-5, "blow-up at {t}, want 0.927037");
    assert!(!csv.exists());
}

#[test]
fn check_passes_on_every_bundled_model_and_fails_on_a_wrong_check() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("check.txt");
    let mut models = 0;
    for path in pendula::io::toml_files(&root().join("derivations")) {
        let p = path.to_str().unwrap();
        let o = pendula(&["check", p, "--out", out.to_str().unwrap()]);
        assert!(
            o.status.success(),
            "{p}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let doc = std::fs::read_to_string(&out).unwrap();
        let verdict = doc.lines().last().unwrap();
        assert!(
            verdict.starts_with("verdict: all ") && verdict.ends_with(" checks pass"),
            "{p}: {doc}"
        );
        // one Euler–Lagrange check per coordinate, and one line per
        // textbook check of the base variant, each passed
        let model = pendula::Model::load(&path).unwrap();
        let coordinates = model.coordinates.len();
        assert_eq!(
            doc.matches("Euler–Lagrange: ").count(),
            coordinates,
            "{doc}"
        );
        let checks = model.checks.len();
        assert_eq!(
            doc.matches(": ok (worst:").count(),
            coordinates + checks,
            "{doc}"
        );
        assert!(
            verdict == format!("verdict: all {} checks pass", coordinates + checks),
            "{p}: {verdict}"
        );
        models += 1;
    }
    assert!(models >= 8);
    // a wrong textbook answer: the same one-line error as `derive`, exit 2, nothing written
    let (path, expected) = bad_model_files()
        .into_iter()
        .find(|(p, _)| p.ends_with("38_wrong_check.toml"))
        .unwrap();
    std::fs::remove_file(&out).unwrap();
    let o = pendula(&["check", &path, "--out", out.to_str().unwrap()]);
    check_error(&["check"], &o, &expected, &out);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("checks[0]: theta_tt: FAILED")
            && stdout.contains("verdict: 1 of 2 checks fail"),
        "{stdout}"
    );
}

/// Model 2: `solve --set` reaches its Hill operator by harmonic balance, and
/// the orbit `stability` finds (Newton from the closed form in b, the
/// model's `[solve] parametric`) is the one that series describes: its gap
/// to the series through μ⁻¹ is the μ⁻² term's size (within 1.5 times it,
/// measured 1.1–1.3), and through μ⁻² the gap is less than a third of that;
/// a conservative system's multipliers lie on the unit circle. At μ = 40:
/// at μ = 10 the series converges slowly (Φ(0)'s terms −0.138, 6.1e-3,
/// 8.1e-4, 7.4e-4, 5.6e-4, measured), the denominator 4(G + γ) − Gσ² =
/// 0.71 of the harmonic 2 being small at σ = 2.3.
#[test]
fn model2_stability_finds_the_orbit_the_harmonic_balance_series_describes() {
    let tmp = tempfile::tempdir().unwrap();
    // (1e-1: every number syntax --set takes reaches the exact substitution)
    let (mu, set) = (
        40f64,
        "a=1e-1,b=0.1,h=1,G=1,omega_n=3.2,gamma=0.5,sigma=2.3,mu=40",
    );
    let (sol, st) = (tmp.path().join("sol.json"), tmp.path().join("st.json"));
    let model = "derivations/spring_body_ellipse.toml";
    for args in [
        vec![
            "solve",
            model,
            "--order",
            "2",
            "--set",
            set,
            "--format",
            "json",
            "--out",
            sol.to_str().unwrap(),
        ],
        vec![
            "stability",
            model,
            "--set",
            set,
            "--format",
            "json",
            "--out",
            st.to_str().unwrap(),
        ],
    ] {
        let o = pendula(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let read = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (sol, st) = (read(&sol), read(&st));
    let phi = &sol["solutions"][2];
    assert_eq!(phi["coordinate"], "Phi");
    for o in phi["orders"].as_array().unwrap() {
        assert!(
            o["method"]
                .as_str()
                .unwrap()
                .starts_with("harmonic balance with 12 harmonics"),
            "{o}"
        );
    }
    for (c, name) in ["beta", "Theta", "Phi"].iter().enumerate() {
        // each order's term at tau = 0: its cosine harmonics, mu^-k-weighted
        let values = sol["values"]["solutions"][c]["orders"].as_array().unwrap();
        let terms: Vec<f64> = values
            .iter()
            .map(|o| {
                let k = o["order"].as_i64().unwrap() as i32;
                o["harmonics"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|h| h["kind"] == "cos")
                    .map(|h| h["value"].as_f64().unwrap())
                    .sum::<f64>()
                    * mu.powi(-k)
            })
            .collect();
        assert_eq!(terms.len(), 3, "{name}: orders 0, 1, 2");
        let orbit = st["initial_state"][c].as_f64().unwrap();
        let (gap1, gap2) = (
            (orbit - terms[0] - terms[1]).abs(),
            (orbit - terms[0] - terms[1] - terms[2]).abs(),
        );
        eprintln!("{name}(0): orbit {orbit}, terms {terms:?}, gaps {gap1:e}, {gap2:e}");
        assert!(
            gap1 < 1.5 * terms[2].abs() && gap2 < gap1 / 3.0,
            "{name}(0): the orbit's {orbit}, the series' terms {terms:?}"
        );
    }
    for m in st["multipliers"].as_array().unwrap() {
        let (re, im) = (m["re"].as_f64().unwrap(), m["im"].as_f64().unwrap());
        assert!(((re * re + im * im).sqrt() - 1.0).abs() < 1e-6, "{m}");
    }
}

#[test]
fn the_tutorial_commands_run_and_print_what_it_says() {
    // the ```sh block of derivations/README.md's step-by-step section, run
    // from the checkout as a user would
    let guide = std::fs::read_to_string(root().join("derivations/README.md")).unwrap();
    let section = guide
        .split("## A model step by step")
        .nth(1)
        .expect("the tutorial section");
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("its commands");
    let commands: Vec<&str> = block
        .lines()
        .filter(|l| l.starts_with("pendula "))
        .collect();
    let verbs: Vec<&str> = commands
        .iter()
        .map(|c| c.split_whitespace().nth(1).unwrap())
        .collect();
    assert_eq!(verbs, ["check", "derive", "solve", "stability", "simulate"]);
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let json = |text: &str| -> serde_json::Value {
        serde_json::from_str(&text[text.find('{').expect("a JSON document")..]).unwrap()
    };
    // the parameters of the tutorial's commands, and the textbook linear response
    let set = "Omega=1.5,delta=0.2,f=1,mu=5";
    let (omega, delta, f, mu) = (1.5f64, 0.2f64, 1.0f64, 5.0f64);
    let den = (omega * omega - 1.0).powi(2) + delta * delta;
    let linear = |tau: f64| f * ((omega * omega - 1.0) * tau.cos() + delta * tau.sin()) / den;
    // the mu^-2 term of the closed form at these values: (kind, coefficient)
    let sol = json(&run(&[
        "solve",
        "derivations/damped_driven_pendulum.toml",
        "--order",
        "2",
        "--set",
        set,
        "--format",
        "json",
    ]));
    let second_order: Vec<(String, f64)> = sol["values"]["solutions"][0]["orders"][2]["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| {
            (
                h["kind"].as_str().unwrap().to_string(),
                h["value"].as_f64().unwrap(),
            )
        })
        .collect();
    assert!(!second_order.is_empty());
    for c in &commands {
        let args: Vec<&str> = c.split_whitespace().skip(1).collect();
        let out = run(&args);
        match args[0] {
            "check" => {
                // one textbook check and one Euler–Lagrange check, both ok
                let oks = out.lines().filter(|l| l.contains(": ok (worst:")).count();
                assert_eq!(oks, 2, "{out}");
                assert!(out.contains("verdict: all 2 checks pass"), "{out}");
            }
            "derive" => assert!(
                out.contains("R = 1/2*c*theta_t^2") && out.contains("Q[theta] = F*cos(omega*t)"),
                "{out}"
            ),
            "solve" => {
                // the numbers the tutorial quotes, and the textbook's formula
                for needle in ["7.8003120125e-1*cos(tau)", "1.2480499220e-1*sin(tau)"] {
                    assert!(
                        out.contains(needle)
                            && section.contains(
                                &needle
                                    .replace("*cos(tau)", " cos τ")
                                    .replace("*sin(tau)", "")
                            ),
                        "{needle} in {out}"
                    );
                }
                assert!((f * (omega * omega - 1.0) / den - 7.8003120125e-1).abs() < 1e-11);
                assert!((f * delta / den - 1.2480499220e-1).abs() < 1e-11);
                assert!(section.contains(&format!("amplitude {:.5}", f / den.sqrt())));
            }
            "stability" => {
                let j = json(&run(&[args.as_slice(), &["--format", "json"]].concat()));
                assert_eq!(j["stable"], serde_json::Value::Bool(true));
                // Liouville: the trace of the Jacobian is -delta
                let expected = (-std::f64::consts::TAU * delta).exp();
                for key in ["determinant", "liouville"] {
                    let v = j[key].as_f64().unwrap();
                    assert!((v - expected).abs() < 1e-9, "{key} {v} vs {expected}");
                }
                // the orbit against the linear response: off by about the
                // mu^-2 term of the closed form (from `solve --order 2`)
                let second: f64 = second_order
                    .iter()
                    .filter(|(kind, _)| *kind == "cos")
                    .map(|(_, v)| v)
                    .sum::<f64>()
                    / (mu * mu);
                let theta0 = j["initial_state"][0].as_f64().unwrap();
                let gap = theta0 - linear(0.0);
                assert!(
                    gap > 0.5 * second && gap < 1.5 * second,
                    "orbit {theta0} - linear {} = {gap:e}, the mu^-2 term {second:e}",
                    linear(0.0)
                );
                assert!(
                    (gap - second).abs() < 0.1 * gap.abs(),
                    "{gap:e} vs {second:e}"
                );
            }
            "simulate" => {
                // from the series' state the motion stays on the orbit: within
                // twice the mu^-2 term's largest size of the linear response
                let j = json(&run(&[args.as_slice(), &["--format", "json"]].concat()));
                assert_eq!(j["columns"], serde_json::json!(["tau", "Theta", "Theta_t"]));
                let rows = j["rows"].as_array().unwrap();
                assert_eq!(rows.len(), 1001);
                let bound =
                    2.0 * second_order.iter().map(|(_, v)| v.abs()).sum::<f64>() / (mu * mu);
                for r in rows {
                    let tau = r[0].as_f64().unwrap();
                    let theta = r[1].as_f64().unwrap();
                    assert!(
                        (theta - linear(tau)).abs() < bound,
                        "tau = {tau}: {theta} vs {}",
                        linear(tau)
                    );
                }
                assert!((rows[1000][0].as_f64().unwrap() - 20.0).abs() < 1e-12);
            }
            other => panic!("unexpected command {other}"),
        }
    }
}

#[test]
fn stability_of_a_damped_model_reports_liouvilles_determinant() {
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args([
            "stability",
            "derivations/damped_duffing.toml",
            "--set",
            "Omega=1.6,delta=0.3,beta3=1,f=1,mu=8",
            "--format",
            "json",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let start = text.find('{').expect("a JSON document");
    let j: serde_json::Value = serde_json::from_str(&text[start..]).unwrap();
    let det = j["determinant"].as_f64().unwrap();
    let liouville = j["liouville"].as_f64().unwrap();
    let expected = (-0.3 * std::f64::consts::TAU).exp();
    assert!(
        (det - expected).abs() < 1e-9 && (liouville - expected).abs() < 1e-9,
        "{det} {liouville} {expected}"
    );
    assert_eq!(j["stable"], serde_json::Value::Bool(true));
}

#[test]
fn a_model_without_scaling_derives_simulates_and_finds_orbits_in_physical_variables() {
    let model = "tests/models/unscaled_damped_pendulum.toml";
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(root())
            .output()
            .unwrap()
    };
    // derive without --order: the exact equations, said to be physical
    let o = run(&["derive", model, "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let j: serde_json::Value = serde_json::from_str(&text[text.find('{').unwrap()..]).unwrap();
    assert_eq!(j["variables"], "physical");
    assert!(j.get("large_parameter").is_none(), "{j}");
    assert_eq!(j["time"], "t");
    let acc = &j["accelerations"][0];
    assert_eq!(acc["coordinate"], "theta");
    assert_eq!(acc["series"].as_array().unwrap().len(), 0);
    assert_eq!(
        acc["exact"],
        "F*cos(t*w)/(l^2*m) - c*theta_t/(l^2*m) - g*sin(theta)/l"
    );
    // a scaled model says so too
    let o = run(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--format",
        "json",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    let j: serde_json::Value = serde_json::from_str(&text[text.find('{').unwrap()..]).unwrap();
    assert_eq!(j["variables"], "scaled");
    assert_eq!(j["order"], 3);
    // an explicit --order, and solve, need a large parameter: one line, exit 2
    for (args, needle) in [
        (
            vec!["derive", model, "--order", "2"],
            "pendula: --order: tests/models/unscaled_damped_pendulum.toml has no [scaling]",
        ),
        (
            vec!["solve", model],
            "pendula: tests/models/unscaled_damped_pendulum.toml: scaling: the periodic solution is a series in 1/mu",
        ),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        let lines: Vec<&str> = err
            .lines()
            .filter(|l| l.starts_with("pendula:") && !l.contains("waiting for it"))
            .collect();
        assert!(lines.len() == 1 && lines[0].starts_with(needle), "{err}");
    }
    // stability in physical time (period 2 pi/w), Liouville: exp(-c T/(m l^2))
    let set = "m=1,l=1,g=9.81,c=0.5,F=1,w=2";
    let period = std::f64::consts::PI.to_string();
    let o = run(&[
        "stability",
        model,
        "--set",
        set,
        "--period",
        &period,
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let j: serde_json::Value = serde_json::from_str(&text[text.find('{').unwrap()..]).unwrap();
    let expected = (-0.5 * std::f64::consts::PI).exp();
    let det = j["determinant"].as_f64().unwrap();
    assert!((det - expected).abs() < 1e-9, "{det} vs {expected}");
    // Liouville holds for any trajectory: the orbit itself is checked too.
    // It closes after T = π (simulate from its state, DOP853)...
    let y0: Vec<f64> = (0..2)
        .map(|i| j["initial_state"][i].as_f64().unwrap())
        .collect();
    let o = run(&[
        "simulate",
        model,
        "--set",
        set,
        "--initial",
        &format!("{:e},{:e}", y0[0], y0[1]),
        "--t-end",
        &period,
        "--samples",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let last: Vec<f64> = out[out.find("t,theta,theta_t").unwrap()..]
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let gap = (last[1] - y0[0]).abs().max((last[2] - y0[1]).abs());
    assert!(gap < 1e-8, "the orbit does not close after π: {gap:e}");
    // ...and θ(0) is the one-harmonic response of θ'' + cθ' + g sin θ =
    // F cos wt (m = l = 1): sin(A cos) has the first harmonic 2J₁(A), so the
    // stiffness is k(A) = 2gJ₁(A)/A, A² ((k − w²)² + (cw)²) = F², θ(0) =
    // F (k − w²)/((k − w²)² + (cw)²); the third harmonic it leaves out is
    // about gA³/(24 (9w² − k)) = 8e-5 (the linear response, k = g, is 1e-3 off)
    let (g, c, f, w) = (9.81f64, 0.5, 1.0, 2.0);
    let j1 = |x: f64| x / 2.0 - x.powi(3) / 16.0 + x.powi(5) / 384.0 - x.powi(7) / 18432.0;
    let mut a = f / (g - w * w);
    let mut k = g;
    for _ in 0..50 {
        k = 2.0 * g * j1(a) / a;
        a = f / ((k - w * w).powi(2) + (c * w).powi(2)).sqrt();
    }
    let theta0 = f * (k - w * w) / ((k - w * w).powi(2) + (c * w).powi(2));
    assert!(
        (y0[0] - theta0).abs() < 3e-4,
        "θ(0) = {} against {theta0}",
        y0[0]
    );
    // the exported document says why it has no periodic solution
    let o = run(&["export", model, "--to", "latex"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        String::from_utf8_lossy(&o.stdout)
            .contains("No closed-form solution: the model has no [scaling]"),
        "export"
    );
    // simulate from rest, in t
    let o = run(&["simulate", model, "--set", set, "--t-end", "3"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let csv = &out[out.find("t,theta,theta_t").expect("the header")..];
    assert!(csv.lines().count() > 10, "{csv}");
}

#[test]
fn the_schemas_in_the_repository_are_what_pendula_schemas_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let o = pendula(&["schemas", "--out", tmp.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let written = names(tmp.path());
    assert_eq!(
        written,
        names(&root().join("schemas")),
        "run `pendula schemas`"
    );
    assert_eq!(written.len(), 13);
    for n in &written {
        assert_eq!(
            std::fs::read_to_string(tmp.path().join(n)).unwrap(),
            std::fs::read_to_string(root().join("schemas").join(n)).unwrap(),
            "schemas/{n} is stale: run `pendula schemas`"
        );
    }
}

#[test]
fn the_schema_check_rejects_an_extra_key_a_missing_key_and_a_swapped_order() {
    let v = json_document(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--order",
        "2",
        "--format",
        "json",
    ]);
    let file = "derivation.schema.json";
    assert_eq!(schema_violation(file, &v), None);
    let mut extra = v.clone();
    extra["accelerations"][0]["undocumented"] = 1.into();
    let why = schema_violation(file, &extra).expect("an extra key is a violation");
    assert!(why.contains("undocumented"), "{why}");
    let mut missing = v.clone();
    missing.as_object_mut().unwrap().shift_remove("model");
    let why = schema_violation(file, &missing).expect("a missing key is a violation");
    assert!(why.contains("model"), "{why}");
    let m = v.as_object().unwrap();
    let mut swapped = serde_json::Map::new();
    let keys: Vec<&String> = m.keys().collect();
    swapped.insert(keys[1].clone(), m[keys[1]].clone());
    for k in keys.iter().filter(|k| **k != keys[1]) {
        swapped.insert((*k).clone(), m[*k].clone());
    }
    let why = schema_violation(file, &serde_json::Value::Object(swapped))
        .expect("a swapped key order is a violation");
    assert!(why.contains("schema's order"), "{why}");
}

#[test]
fn every_json_document_follows_its_schema() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["derive", "derivations/mathieu.toml", "--format", "json"],
            "derivation.schema.json",
        ),
        (
            &[
                "derive",
                "derivations/elliptic_pendulum.toml",
                "--compare-paper",
                "--format",
                "json",
            ],
            "comparison.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/elliptic_pendulum.toml",
                "--order",
                "2",
                "--format",
                "json",
            ],
            "solution.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/spring_body_ellipse.toml",
                "--order",
                "0",
                "--set",
                "a=0.1,b=0.1,sigma=2.3,omega_n=3.2,gamma=0.5,h=1,G=1,mu=20",
                "--format",
                "json",
            ],
            "solution.schema.json",
        ),
        (
            &[
                "simulate",
                "derivations/damped_driven_pendulum.toml",
                "--set",
                "Omega=1.5,delta=0.2,f=1,mu=5",
                "--t-end",
                "2",
                "--samples",
                "5",
                "--format",
                "json",
            ],
            "trajectory.schema.json",
        ),
        (
            &[
                "chart",
                "derivations/mathieu.toml",
                "--x",
                "a=0.1:0.4:2",
                "--set",
                "q=0.2",
            ],
            "chart.schema.json",
        ),
        (
            &[
                "continue",
                "derivations/damped_driven_pendulum.toml",
                "--vary",
                "f=0.5:1",
                "--set",
                "Omega=2,delta=0.2,mu=1",
                "--initial",
                "zero",
            ],
            "continuation.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/van_der_pol_weak.toml",
                "--lindstedt",
                "q:A",
                "--order",
                "2",
                "--set",
                "mu=4",
                "--format",
                "json",
            ],
            "free_oscillation.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/damped_duffing.toml",
                "--variant",
                "weak",
                "--resonance",
                "Omega = 1 + sigma*mu^-2",
                "--format",
                "json",
            ],
            "slow_flow.schema.json",
        ),
        (
            &[
                "response",
                "derivations/damped_duffing.toml",
                "--variant",
                "weak",
                "--resonance",
                "Omega = 1 + sigma*mu^-2",
                "--vary",
                "sigma=-4:1",
                "--set",
                "delta=0.5,f=1,beta3=1",
                "--points",
                "50",
            ],
            "response.schema.json",
        ),
    ];
    for (args, file) in cases {
        let v = json_document(args);
        if let Some(why) = schema_violation(file, &v) {
            panic!("{args:?} against schemas/{file}: {why}");
        }
    }
    // the solve document with --set carries its values, the one without does not
    let with = json_document(cases[3].0);
    assert!(with.get("values").is_some());
    assert!(json_document(cases[2].0).get("values").is_none());
}

#[test]
fn tables_refuse_a_stale_generated_module_and_write_nothing() {
    // a copy of the bundled models with model 1's file edited after
    // `pendula generate`: the tables (on all cores, generated code only) stop
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("derivations");
    std::fs::create_dir(&dir).unwrap();
    for e in std::fs::read_dir(root().join("derivations")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let file = dir.join("elliptic_pendulum.toml");
    let text = std::fs::read_to_string(&file).unwrap() + "\n# edited\n";
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("t.md");
    let args = [
        "tables",
        "--derivations",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = pendula(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("is stale: run `pendula generate` and rebuild"),
        "{stderr}"
    );
    assert!(!out.exists());
}

/// The fenced code blocks of a markdown text: (info string, body).
fn fenced_blocks(text: &str) -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    let mut open: Option<(String, String)> = None;
    for line in text.lines() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => open = Some((info.trim().to_string(), String::new())),
            (Some(_), Some("")) => blocks.push(open.take().unwrap()),
            (Some((_, body)), _) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "an unclosed code block");
    blocks
}

/// The text outside fenced code blocks.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

#[test]
fn the_front_page_runs_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        readme.lines().count() <= 200,
        "the front page is read in five minutes"
    );
    let blocks = fenced_blocks(&readme);
    // the two commands, and CI runs the second
    let first = blocks.iter().find(|b| b.0 == "sh").unwrap();
    let commands: Vec<&str> = first
        .1
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .collect();
    assert_eq!(commands, ["cargo run --release -- reproduce", "cargo test"]);
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "INSTA_UPDATE=no cargo test"));
    // the model file, and what derive and solve print for it, from its folder
    let tmp = tempfile::tempdir().unwrap();
    let model = blocks.iter().find(|b| b.0 == "toml").unwrap();
    std::fs::write(tmp.path().join("shaken.toml"), &model.1).unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(tmp.path())
            .output()
            .unwrap()
    };
    let mut printed = 0;
    for pair in blocks.windows(2) {
        let (command, output) = (&pair[0], &pair[1]);
        if command.0 != "sh" || !command.1.starts_with("pendula ") || output.0 != "text" {
            continue;
        }
        let args: Vec<&str> = command.1.split_whitespace().skip(1).collect();
        let o = run(&[&args[..], &["--out", "out.txt"]].concat());
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let got = std::fs::read_to_string(tmp.path().join("out.txt")).unwrap();
        assert_eq!(got, output.1, "README: what `{}` prints", command.1.trim());
        printed += 1;
    }
    assert_eq!(printed, 2, "derive and solve with their output");
    // a pin shows the page is current; what the pinned blocks say is
    // checked against the model by hand: the exact acceleration from the
    // positions (theta'' = (b omega^2 cos(omega t) cos(theta) - g
    // sin(theta))/l, scaled), and phi_2 from phi_0 = A cos(tau), A = 1/(Omega^2
    // - 1): the mu^-2 forcing is A^2 (3 - 2 Omega^2)/(6 (Omega^2 - 1)) cos^3(tau),
    // cos^3 = (3 cos(tau) + cos(3 tau))/4, each harmonic h over Omega^2 - h^2
    let line = |start: &str| -> String {
        let l = blocks
            .iter()
            .filter(|b| b.0 == "text")
            .flat_map(|b| b.1.lines())
            .find(|l| l.trim_start().starts_with(start))
            .unwrap_or_else(|| panic!("no line {start:?} in the README's output"));
        l.split_once(" = ").unwrap().1.to_string()
    };
    let (exact, phi2) = (line("phi_tt = "), line("phi_2 = "));
    let at = |text: &str, v: &[(&str, f64)]| -> f64 {
        let env = v.iter().map(|(k, x)| (k.to_string(), *x)).collect();
        pendula::expr::parse(text).unwrap().eval(&env).unwrap()
    };
    for (w, tau, phi, mu) in [(2.5f64, 0.3f64, 0.7f64, 20.0f64), (0.4, 2.1, -1.3, 5.0)] {
        let by_hand = tau.cos() * (phi / mu).cos() - mu * w * w * (phi / mu).sin();
        let got = at(
            &exact,
            &[("Omega", w), ("tau", tau), ("phi", phi), ("mu", mu)],
        );
        assert!(
            (got - by_hand).abs() < 1e-12,
            "{exact}: {got} against {by_hand}"
        );
        let (w2, c) = (w * w, (3.0 - 2.0 * w * w) / (6.0 * (w * w - 1.0).powi(3)));
        let by_hand = 0.75 * c / (w2 - 1.0) * tau.cos() + 0.25 * c / (w2 - 9.0) * (3.0 * tau).cos();
        let got = at(&phi2, &[("Omega", w), ("tau", tau)]);
        assert!(
            (got - by_hand).abs() < 1e-12 * by_hand.abs().max(1.0),
            "{phi2}: {got} against {by_hand}"
        );
    }
    // every command quoted in the prose runs (the model's folder as working folder)
    let text = prose(&readme);
    let quoted: Vec<String> = text
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|span| span.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|span| span.starts_with("pendula ") && span.contains("shaken.toml"))
        .collect();
    assert!(quoted.len() >= 4, "{quoted:?}");
    for c in &quoted {
        let args: Vec<&str> = c.split(' ').skip(1).collect();
        let o = run(&args);
        assert!(
            o.status.success(),
            "`{c}`: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // the printed phi_2, evaluated at Omega = 2 against the hand computation:
    // the mu^-2 forcing -phi_0^2 cos(tau)/2 + Omega^2 phi_0^3/6 with
    // phi_0 = A cos(tau), A = 1/3, over the operator -n^2 + Omega^2:
    // cos(tau): A^3 (3 - 2 Omega^2)/8 / 3 = -5/648; cos(3 tau): A^3 (3 - 2 Omega^2)/24 / (-5) = 1/648
    let o = run(&[
        "solve",
        "shaken.toml",
        "--order",
        "2",
        "--set",
        "Omega=2,mu=20",
        "--format",
        "json",
        "--out",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("s.json")).unwrap()).unwrap();
    let phi2 = &v["values"]["solutions"][0]["orders"][2]["harmonics"];
    let value = |kind: &str, n: u64| {
        phi2.as_array()
            .unwrap()
            .iter()
            .find(|h| h["kind"] == kind && h["n"] == n)
            .unwrap_or_else(|| panic!("{kind} {n} in {phi2}"))["value"]
            .as_f64()
            .unwrap()
    };
    assert!((value("cos", 1) + 5.0 / 648.0).abs() < 1e-14);
    assert!((value("cos", 3) - 1.0 / 648.0).abs() < 1e-14);
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

#[test]
fn every_relative_link_in_the_documents_resolves() {
    let mut files = vec![
        root().join("README.md"),
        root().join("derivations/README.md"),
        root().join("derivations/paper/README.md"),
    ];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    let anchors = |file: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(file).unwrap();
        prose(&text)
            .lines()
            .filter_map(|l| {
                l.trim_start_matches('#')
                    .strip_prefix(' ')
                    .filter(|_| l.starts_with('#'))
            })
            .map(anchor)
            .collect()
    };
    let mut links = 0;
    for file in &files {
        let text = prose(&std::fs::read_to_string(file).unwrap());
        for piece in text.split("](").skip(1) {
            let target = piece.split(')').next().unwrap();
            if target.starts_with("http://") || target.starts_with("https://") {
                continue;
            }
            let (path, fragment) = target.split_once('#').unwrap_or((target, ""));
            let resolved = if path.is_empty() {
                file.clone()
            } else {
                file.parent().unwrap().join(path)
            };
            assert!(
                resolved.exists(),
                "{}: the link ({target}) leads nowhere",
                file.display()
            );
            if !fragment.is_empty() {
                assert!(
                    anchors(&resolved).iter().any(|a| a == fragment),
                    "{}: no heading #{fragment} in {}",
                    file.display(),
                    resolved.display()
                );
            }
            links += 1;
        }
    }
    assert!(links >= 15, "only {links} links found");
}

#[test]
fn on_every_printed_row_the_series_and_the_orbit_agree_to_5e_10() {
    // Tables 1-5 (mu = 1250 or 5000): the closed-form series and the periodic
    // orbit found by shooting, of eq. (6) and of the exact equation
    let rows = json_document(&["tables", "--format", "json"]);
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 67, "the printed rows of Tables 1-5");
    for r in rows {
        for (series, orbit) in [("analytic", "numeric"), ("analytic_exact", "numeric_exact")] {
            let gap = (r[series].as_f64().unwrap() - r[orbit].as_f64().unwrap()).abs();
            assert!(gap < 5e-10, "{r}: {series} against {orbit}: {gap:e}");
        }
    }
}

/// The label check of `reproduce`'s figures fails for the axis the old
/// true-scale panel had: `-10.000` and `-8.000` at 9.68 px, 43 px apart
/// (0.9 em between them), and passes at 60 px.
#[test]
fn the_label_check_catches_labels_that_run_into_each_other() {
    let axis = |step: f64| {
        let text = |x: f64, s: &str| {
            format!(
                r#"<text x="{x}" y="500" dy="0.76em" text-anchor="middle" font-family="sans-serif" font-size="9.67741935483871">{s}</text>"#
            )
        };
        format!(
            "<svg>{}{}</svg>",
            text(100.0, "-10.000"),
            text(100.0 + step, "-8.000")
        )
    };
    assert_eq!(labels::overlaps(&axis(43.0)).len(), 1);
    assert!(labels::overlaps(&axis(60.0)).is_empty());
}

/// A transcription's `readings` naming a variant the model lacks is one
/// located line, exit 2, and nothing written.
#[test]
fn a_reading_that_is_not_a_variant_is_a_located_error() {
    let tmp = tempfile::tempdir().unwrap();
    let models = tmp.path().join("models");
    std::fs::create_dir_all(models.join("paper")).unwrap();
    std::fs::copy(
        root().join("derivations/elliptic_pendulum.toml"),
        models.join("elliptic_pendulum.toml"),
    )
    .unwrap();
    let eq6 = std::fs::read_to_string(root().join("derivations/paper/eq6.toml"))
        .unwrap()
        .replace("\"b_over_ell\"]", "\"wide\"]");
    std::fs::write(models.join("paper/eq6.toml"), &eq6).unwrap();
    let line = eq6.lines().position(|l| l.starts_with("readings")).unwrap() + 1;
    let out = tmp.path().join("audit.md");
    let model = models.join("elliptic_pendulum.toml");
    let args = [
        "derive",
        model.to_str().unwrap(),
        "--compare-paper",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = pendula(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| !l.contains("waiting for it"))
        .collect();
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].contains(&format!("eq6.toml:{line}:"))
            && lines[0].contains("readings")
            && lines[0].contains("'wide' is not a variant of elliptic_pendulum"),
        "{}",
        lines[0]
    );
    assert!(!out.exists());
}

/// `PENDULA_PROFILE` reports each derivation stage and hierarchy block on
/// stderr and leaves the output as it is.
#[test]
fn profile_reports_the_stages_on_stderr_and_changes_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |profile: bool, out: &Path| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_pendula"));
        c.args([
            "solve",
            "derivations/spring_body_ellipse.toml",
            "--order",
            "1",
        ])
        .args(["--out", out.to_str().unwrap()])
        .current_dir(root());
        if profile {
            c.env("PENDULA_PROFILE", "1");
        } else {
            c.env_remove("PENDULA_PROFILE");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let (plain, profiled) = (
        tmp.path().join("plain.txt"),
        tmp.path().join("profiled.txt"),
    );
    let quiet = run(false, &plain);
    let loud = run(true, &profiled);
    assert!(!quiet.contains("profile:"), "{quiet}");
    for stage in [
        "profile: derive spring_body_ellipse (exact, order 1): series ",
        "profile: order 1: block Phi: solve (series in b through b^2) ",
        "profile: order 1: Hill block: forcing as a series in b ",
    ] {
        assert!(loud.contains(stage), "no {stage:?} in\n{loud}");
    }
    assert_eq!(
        std::fs::read(&plain).unwrap(),
        std::fs::read(&profiled).unwrap()
    );
}

/// Model 2's `[solve] order = 1`: `solve` of the file as it stands goes
/// through μ⁻¹ (with its `[solve] parametric` series in b), and `--order`
/// overrides the key.
#[test]
fn solve_goes_to_the_models_declared_order_and_the_option_overrides_it() {
    let orders = |extra: &[&str]| -> Vec<usize> {
        let v = json_document(
            &[
                &[
                    "solve",
                    "derivations/spring_body_ellipse.toml",
                    "--format",
                    "json",
                ][..],
                extra,
            ]
            .concat(),
        );
        v["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["orders"].as_array().unwrap().len())
            .collect()
    };
    assert_eq!(orders(&[]), [2, 2, 2]);
    assert_eq!(orders(&["--order", "0"]), [1, 1, 1]);
}

/// A declared parameter that no expression of the physics uses is a
/// warning naming it (file and field), and the run still succeeds; one the
/// scaling alone puts into the equations is used.
#[test]
fn a_declared_parameter_used_nowhere_is_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("spare.toml");
    let text = std::fs::read_to_string(root().join("derivations/simple_pendulum.toml")).unwrap();
    let spare = text.replacen("parameters = [", "parameters = [\"k\", ", 1);
    assert_ne!(spare, text, "no parameters line");
    std::fs::write(&model, spare).unwrap();
    let out = tmp.path().join("d.txt");
    let o = pendula(&[
        "derive",
        model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(
        warnings[0].contains("parameters: 'k' is declared but appears in no body"),
        "{stderr}"
    );
    // the bundled file itself: none (its l and g reach the equations
    // through the bodies and the scaling)
    let o = pendula(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("warning"));
}

/// `solve --set` with μ gives the state at τ = 0 the series sums to: the
/// harmonics it prints summed here (cos terms at τ = 0, n times the sin
/// terms for the velocity, each order times μ⁻ᵏ), and within the series'
/// error (its first omitted term, O(μ⁻³)) of the orbit `stability` finds by
/// Newton from it.
#[test]
fn solve_with_values_gives_the_state_the_series_sums_to() {
    let set = "Omega=2.5,nu=0.8,mu=50";
    let sol = json_document(&[
        "solve",
        "derivations/elliptic_pendulum.toml",
        "--order",
        "2",
        "--set",
        set,
        "--format",
        "json",
    ]);
    let values = &sol["values"];
    let mu = 50.0f64;
    let mut summed = [0.0f64; 2];
    for order in values["solutions"][0]["orders"].as_array().unwrap() {
        let k = order["order"].as_u64().unwrap() as i32;
        for h in order["harmonics"].as_array().unwrap() {
            let (n, v) = (h["n"].as_f64().unwrap(), h["value"].as_f64().unwrap());
            match h["kind"].as_str().unwrap() {
                "cos" => summed[0] += v * mu.powi(-k),
                _ => summed[1] += n * v * mu.powi(-k),
            }
        }
    }
    let state: Vec<f64> = values["state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["value"].as_f64().unwrap())
        .collect();
    assert_eq!(values["state"][1]["name"], "phi_t");
    for i in 0..2 {
        assert!(
            (state[i] - summed[i]).abs() < 1e-14,
            "{state:?} against {summed:?}"
        );
    }
    let st = json_document(&[
        "stability",
        "derivations/elliptic_pendulum.toml",
        "--set",
        set,
        "--format",
        "json",
    ]);
    for i in 0..2 {
        let orbit = st["initial_state"][i].as_f64().unwrap();
        assert!(
            (orbit - state[i]).abs() < 5.0 / mu.powi(3),
            "{i}: {orbit} against {}",
            state[i]
        );
    }
}
