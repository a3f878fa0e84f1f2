//! Bad input, from the model file or the command line: one line on stderr
//! naming the file, field and place (or the option), exit code 2, nothing
//! written; warnings that do not stop the run.

use super::*;

/// The bad model files: the first line of each says `# expect: MESSAGE`,
/// the whole line the command must print.
pub(crate) fn bad_model_files() -> Vec<(String, String)> {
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
        "tests/models/forced_internal_resonance.toml: the ordering is not a distinguished limit: the forcing F*cos(tau) at order 0 in the equation of q: at the distinguished limit damping, forcing and nonlinearity enter with the detunings at order 1 (scale them to mu^-1)",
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
        "derivations/coupled_oscillators.toml: not a resonance of the O(1) operator: the O(1) frequencies are w1 = 1, w2 = 1.732051: 1 of 2 are rational multiples p/r of the unit frequency (of the forcing, or of the scaled time) (tried: the eigenvalues of -K rounded to (p/r)^2, r <= 24, each checked exactly)",
    ),
    // two detunings of one parameter
    (
        &[
            "solve",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--resonance",
            "w2 = 1 + s3*mu^-1",
            "--out",
            "OUT",
        ],
        "--resonance: 'w2' is detuned twice: one declaration per parameter",
    ),
    // detunings at two orders: no one distinguished limit
    (
        &[
            "solve",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--resonance",
            "w1 = 1/2 + s1*mu^-2",
            "--out",
            "OUT",
        ],
        "--resonance: 'w2' is at mu^-1 and 'w1' at mu^-2: the detunings of one distinguished limit share its order",
    ),
    // the internal resonance not detuned: w1 stays a symbol in the O(1) stiffness
    (
        &[
            "solve",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--out",
            "OUT",
        ],
        "derivations/quadratic_pair.toml: not a resonance of the O(1) operator: the O(1) stiffness K[1][1] = -w1^2 is not a number at P0: the modes are found at numbers (declare w1 = VALUE + SIGMA*mu^-K too)",
    ),
    // the ordering: the swing's quadratic terms enter before the detuning
    (
        &[
            "solve",
            "derivations/elastic_pendulum.toml",
            "--variant",
            "swinging",
            "--resonance",
            "lam = 1/3 + sigma*mu^-2",
            "--out",
            "OUT",
        ],
        "derivations/elastic_pendulum.toml: the ordering is not a distinguished limit: the term -1/2*lam*q^2/(1 + lam) + q_t^2 at order 1 in the equation of x; the term -2*q_t*x_t + lam*q*x/(1 + lam) at order 1 in the equation of q: at the distinguished limit damping, forcing and nonlinearity enter with the detunings at order 2 (scale them to mu^-2)",
    ),
    // the coupled response: the varied name must be a detuning
    (
        &[
            "response",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--resonance",
            "w1 = 1/2 + s1*mu^-1",
            "--vary",
            "c=-1:1",
            "--set",
            "d1=0.1,d2=0.1,s1=0.2,f=0.3,s2=0",
            "--out",
            "OUT",
        ],
        "--vary: 'c' is not a detuning (declared: s2, s1)",
    ),
    // every other parameter needs a value
    (
        &[
            "response",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--resonance",
            "w1 = 1/2 + s1*mu^-1",
            "--vary",
            "s2=-1:1",
            "--set",
            "c=1,d1=0.1,d2=0.1,f=0.3",
            "--out",
            "OUT",
        ],
        "--set: 's1' needs a finite value (the flow's parameters: c, d1, d2, f, s1)",
    ),
    // a free flow's fixed points are not isolated
    (
        &[
            "response",
            "derivations/elastic_pendulum.toml",
            "--variant",
            "swinging",
            "--resonance",
            "lam = 1/3 + sigma*mu^-1",
            "--vary",
            "sigma=-1:1",
            "--out",
            "OUT",
        ],
        "--resonance: the flow has no forcing: its fixed points are not isolated (the phase is free), and its free oscillations are the flow itself",
    ),
    // a coupled flow has no Rust export
    (
        &[
            "solve",
            "derivations/duffing_pair.toml",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--format",
            "rust",
            "--out",
            "OUT",
        ],
        "--format: rust: the coupled slow flow is exported as text, json or latex",
    ),
    // the second order: its bounds
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--order",
            "3",
            "--out",
            "OUT",
        ],
        "--order: 3: the slow flow is built to order 1 or 2 in mu^-K",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--convention",
            "initial",
            "--out",
            "OUT",
        ],
        "--convention: the first-order slow flow has one amplitude (the first harmonic's): the convention is for --order 2",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "weak",
            "--resonance",
            "Omega = 1 + sigma*mu^-2",
            "--order",
            "2",
            "--format",
            "rust",
            "--out",
            "OUT",
        ],
        "--format: rust: the second-order slow flow is exported as text, json or latex (the Rust module is of the first order)",
    ),
    (
        &[
            "solve",
            "derivations/damped_duffing.toml",
            "--variant",
            "hard",
            "--resonance",
            "Omega = 3 + sigma*mu^-2",
            "--order",
            "2",
            "--out",
            "OUT",
        ],
        "derivations/damped_duffing.toml: the second-order slow flow: with a hard forcing (at O(1)) it is not built: its response enters every order",
    ),
    (
        &[
            "solve",
            "derivations/quadratic_pair.toml",
            "--resonance",
            "w2 = 1 + s2*mu^-1",
            "--resonance",
            "w1 = 1/2 + s1*mu^-1",
            "--order",
            "2",
            "--out",
            "OUT",
        ],
        "derivations/quadratic_pair.toml: the second-order slow flow: it is built for one coordinate and one resonance (2 coordinates, 2 declarations here): the coupled slow flow is of the first order",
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
        "invalid value 'NS' for '--switch [<SWITCH>]' (possible values: PD, BP, Hopf)",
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
