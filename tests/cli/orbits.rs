//! Orbits of autonomous models, whose period is an unknown: free
//! oscillations against elliptic-integral periods computed here, a limit
//! cycle against a long integration, normal modes against linear
//! frequencies; the refusals, one line each.

use super::{check_error, json_document};

/// K(m) = π / (2 AGM(1, √(1 − m))), the complete elliptic integral of the
/// first kind (parameter m = k²).
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    for _ in 0..60 {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

fn stability(args: &[&str]) -> serde_json::Value {
    json_document(&[&["stability"], args, &["--format", "json"]].concat())
}

#[test]
fn the_free_pendulum_has_the_period_of_the_elliptic_integral() {
    // simple_pendulum.toml: q'' = -mu sin(q/mu), tau = sqrt(g/l) t; at mu = 1
    // the amplitude q(0) = theta_0, and T = 4 K(sin^2(theta_0/2))
    for theta in [0.1, 1.0, 2.0, 3.0] {
        let v = stability(&[
            "derivations/simple_pendulum.toml",
            "--set",
            "mu=1",
            "--amplitude",
            &format!("q={theta}"),
        ]);
        let t = v["period"].as_f64().unwrap();
        let want = 4.0 * elliptic_k((theta / 2.0f64).sin().powi(2));
        assert!(
            ((t - want) / want).abs() < 1e-9,
            "theta_0 = {theta}: {t} against {want}"
        );
        assert_eq!(v["period_source"], "found");
        // a conservative family: two trivial multipliers, none left to judge
        assert_eq!(v["trivial_multipliers"].as_array().unwrap().len(), 2);
        assert!(v["multipliers"].as_array().unwrap().is_empty());
        assert!((v["initial_state"][0].as_f64().unwrap() - theta).abs() < 1e-12);
        assert!(v["initial_state"][1].as_f64().unwrap().abs() < 1e-12);
    }
}

#[test]
fn the_undamped_duffing_oscillator_has_the_period_of_its_cnoidal_wave() {
    // x'' + x + b x^3 = 0 from x(0) = A: x = A cn(w t, k), w^2 = 1 + b A^2,
    // k^2 = b A^2 / (2 w^2), T = 4 K(k^2) / w
    let b = 0.7;
    for a in [0.5, 2.0] {
        let v = stability(&[
            "derivations/duffing_free.toml",
            "--set",
            &format!("b={b}"),
            "--amplitude",
            &format!("x={a}"),
        ]);
        let w = (1.0f64 + b * a * a).sqrt();
        let want = 4.0 * elliptic_k(b * a * a / (2.0 * w * w)) / w;
        let t = v["period"].as_f64().unwrap();
        assert!(
            ((t - want) / want).abs() < 1e-9,
            "A = {a}: {t} against {want}"
        );
    }
}

/// Period (mean interval between upward zero crossings of x, by linear
/// interpolation) and amplitude (max |x|) over the last half of a long
/// `simulate` run from (2, 0), independently of the shooting.
fn long_run(eps: f64) -> (f64, f64) {
    let v = json_document(&[
        "simulate",
        "derivations/van_der_pol.toml",
        "--set",
        &format!("eps={eps}"),
        "--initial",
        "2,0",
        "--t-end",
        "400",
        "--samples",
        "400001",
        "--format",
        "json",
    ]);
    let rows: Vec<(f64, f64)> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r[0].as_f64().unwrap(), r[1].as_f64().unwrap()))
        .filter(|(t, _)| *t >= 200.0)
        .collect();
    let ups: Vec<f64> = rows
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let amplitude = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    (period, amplitude)
}

#[test]
fn van_der_pols_limit_cycle_agrees_with_a_long_integration() {
    for eps in [0.1, 2.0] {
        let v = stability(&[
            "derivations/van_der_pol.toml",
            "--set",
            &format!("eps={eps}"),
            "--initial",
            "2,0",
        ]);
        let t = v["period"].as_f64().unwrap();
        let (period, amplitude) = long_run(eps);
        assert!(
            ((t - period) / period).abs() < 1e-6,
            "eps = {eps}: {t} against {period}"
        );
        // the orbit starts at the turning point of x: its amplitude
        let x0 = v["initial_state"][0].as_f64().unwrap();
        assert!(
            (x0.abs() - amplitude).abs() < 1e-6,
            "eps = {eps}: {x0} against {amplitude}"
        );
        // isolated: one trivial multiplier, the other inside the circle,
        // exp(eps * integral of (1 - x^2) dt) by Liouville
        assert_eq!(v["trivial_multipliers"].as_array().unwrap().len(), 1);
        let rest = v["multipliers"].as_array().unwrap();
        assert_eq!(rest.len(), 1);
        let lambda = rest[0]["re"].as_f64().unwrap();
        assert!(lambda > 0.0 && lambda < 1.0, "{lambda}");
        assert!((v["liouville"].as_f64().unwrap() - lambda).abs() < 1e-6 * (1.0 + lambda));
        assert_eq!(v["stable"], true);
    }
    // the weak-nonlinearity expansion, published through eps^6 (Andersen
    // and Geer, SIAM J. Appl. Math. 42, 1982): omega = 1 - eps^2/16 +
    // 17 eps^4/3072 + 35 eps^6/884736 + O(eps^8); at eps = 0.1 the eps^4
    // term moves T by 1e-6, the eps^6 one by 2.5e-10 (measured gap
    // 2026-12-23: 8e-12)
    let t = stability(&[
        "derivations/van_der_pol.toml",
        "--set",
        "eps=0.1",
        "--initial",
        "2,0",
    ])["period"]
        .as_f64()
        .unwrap();
    let two_pi = 2.0 * std::f64::consts::PI;
    let eps: f64 = 0.1;
    let omega =
        1.0 - eps.powi(2) / 16.0 + 17.0 * eps.powi(4) / 3072.0 + 35.0 * eps.powi(6) / 884736.0;
    assert!(
        (t - two_pi / omega).abs() < 1e-10,
        "{t} against {}",
        two_pi / omega
    );
}

#[test]
fn the_double_pendulums_normal_modes_have_the_linear_frequencies() {
    // lam = kappa = 1: omega^2 = 2 -+ sqrt 2, shapes (1, +-sqrt 2); at
    // amplitude 1e-3 (q = mu theta, mu = 1000) the nonlinear shift is ~1e-6
    let r = std::f64::consts::SQRT_2;
    for (shape, w2) in [(r, 2.0 - r), (-r, 2.0 + r)] {
        let v = stability(&[
            "derivations/double_pendulum.toml",
            "--set",
            "lam=1,kappa=1,mu=1000",
            "--amplitude",
            "q1=1",
            "--initial",
            &format!("1,{shape},0,0"),
        ]);
        let t = v["period"].as_f64().unwrap();
        let want = 2.0 * std::f64::consts::PI / w2.sqrt();
        assert!(
            ((t - want) / want).abs() < 1e-5,
            "omega^2 = {w2}: {t} against {want}"
        );
        let q2 = v["initial_state"][1].as_f64().unwrap();
        // the amplitude's O(1e-6) shift (measured 2026-12-23: 3.4e-7, 2.0e-7)
        assert!((q2 - shape).abs() < 2e-6, "the mode's shape: {q2}");
        // a conservative 2-dof family: two trivial multipliers, two on the circle
        assert_eq!(v["trivial_multipliers"].as_array().unwrap().len(), 2);
        for z in v["multipliers"].as_array().unwrap() {
            let m = z["re"].as_f64().unwrap().hypot(z["im"].as_f64().unwrap());
            assert!((m - 1.0).abs() < 1e-6, "{m}");
        }
    }
}

#[test]
fn orbit_options_that_do_not_fit_the_model_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s.json");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 10] = [
        (
            &[
                "derivations/simple_pendulum.toml",
                "--set",
                "mu=1",
                "--energy",
                "-1",
            ],
            "--energy: -1 is not above the energy at rest, 0 (the minimum of the potential there): no oscillation has it",
        ),
        (
            &[
                "derivations/simple_pendulum.toml",
                "--set",
                "mu=1",
                "--energy",
                "2.5",
            ],
            "--energy: no turning point of q has the energy 2.5 (the motion does not turn back)",
        ),
        (
            &[
                "derivations/simple_pendulum.toml",
                "--set",
                "mu=1",
                "--energy",
                "1",
                "--period",
                "7",
            ],
            "--energy: give one of --amplitude, --energy and --period: each picks one member of a family",
        ),
        (
            &[
                "derivations/van_der_pol.toml",
                "--set",
                "eps=1",
                "--energy",
                "1",
            ],
            "--energy: derivations/van_der_pol.toml is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family; give --initial near one (and --period-guess)",
        ),
        (
            &[
                "derivations/simple_pendulum.toml",
                "--set",
                "mu=1",
                "--amplitude",
                "theta=1",
            ],
            "--amplitude: 'theta' is not a coordinate of the scaled equations (q)",
        ),
        (
            &[
                "derivations/elliptic_pendulum.toml",
                "--set",
                "Omega=2.5,nu=1,mu=5",
                "--amplitude",
                "phi=1",
            ],
            "--amplitude: derivations/elliptic_pendulum.toml: the equations depend on time: their orbit's period is the forcing's (or --period)",
        ),
        (
            &[
                "derivations/van_der_pol.toml",
                "--set",
                "eps=1",
                "--amplitude",
                "x=2",
            ],
            "--amplitude: derivations/van_der_pol.toml is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family; give --initial near one (and --period-guess)",
        ),
        (
            &[
                "derivations/van_der_pol.toml",
                "--set",
                "eps=1",
                "--initial",
                "2,0",
                "--period-guess",
                "-1",
            ],
            "--period-guess: must be a positive number, got -1",
        ),
        (
            &[
                "derivations/simple_pendulum.toml",
                "--set",
                "mu=1",
                "--amplitude",
                "q=1",
                "--period",
                "7",
            ],
            "--amplitude: give one of --amplitude, --energy and --period: each picks one member of a family",
        ),
        (
            &["derivations/van_der_pol.toml", "--set", "eps=1"],
            "--initial: derivations/van_der_pol.toml: an isolated orbit (a limit cycle) needs a start near it: give --initial a,b,...",
        ),
    ];
    for (args, expected) in cases {
        let args = [&["stability"], args, &["--out", o]].concat();
        let r = super::pendula(&args);
        check_error(&args, &r, expected, &out);
    }
}

#[test]
fn a_pendulum_of_a_given_period_has_the_amplitude_the_elliptic_integral_says() {
    // --period picks the member of the family: T = 2 pi * 1.1 (an expression),
    // and the amplitude found must satisfy 4 K(sin^2(theta_0/2)) = T
    let v = stability(&[
        "derivations/simple_pendulum.toml",
        "--set",
        "mu=1",
        "--period",
        "2*pi*1.1",
        "--initial",
        "1,0",
    ]);
    let t = 2.0 * std::f64::consts::PI * 1.1;
    assert!((v["period"].as_f64().unwrap() - t).abs() < 1e-12);
    assert_eq!(v["period_source"], "given");
    let (q, dq) = (
        v["initial_state"][0].as_f64().unwrap(),
        v["initial_state"][1].as_f64().unwrap(),
    );
    assert!(dq.abs() < 1e-10, "a turning point: q' = {dq}");
    let k = 4.0 * elliptic_k((q / 2.0).sin().powi(2));
    assert!(
        ((k - t) / t).abs() < 1e-9,
        "theta_0 = {q}: 4K = {k}, T = {t}"
    );
    // a forced model's period given as an expression of its parameters is
    // the forcing period's orbit again
    let args = [
        "derivations/elliptic_pendulum.toml",
        "--set",
        "Omega=2.5,nu=0.8,mu=50",
    ];
    let given = stability(&[&args[..], &["--period", "2*pi*Omega/Omega"]].concat());
    let forcing = stability(&args);
    assert_eq!(given["period_source"], "given");
    assert_eq!(forcing["period_source"], "forcing");
    for i in 0..2 {
        let (a, b) = (
            given["initial_state"][i].as_f64().unwrap(),
            forcing["initial_state"][i].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-10, "{a} {b}");
    }
}

#[test]
fn a_pendulum_and_a_duffing_oscillator_of_a_given_energy_have_the_elliptic_periods() {
    // the pendulum: E = 1/2 q'^2 + mu^2 (1 - cos(q/mu)); at mu = 1 a turning
    // point has 1 - cos(theta_0) = E; E = 1.99 is close to the separatrix (2)
    for e in [0.5, 1.99] {
        let v = stability(&[
            "derivations/simple_pendulum.toml",
            "--set",
            "mu=1",
            "--energy",
            &e.to_string(),
        ]);
        let theta = (1.0f64 - e).acos();
        assert!((v["initial_state"][0].as_f64().unwrap() - theta).abs() < 1e-9);
        let want = 4.0 * elliptic_k((theta / 2.0).sin().powi(2));
        let t = v["period"].as_f64().unwrap();
        assert!(
            ((t - want) / want).abs() < 1e-9,
            "E = {e}: {t} against {want}"
        );
    }
    // Duffing (mass 1): E = x'^2/2 + x^2/2 + b x^4/4, so the amplitude solves
    // b A^4/4 + A^2/2 = E: A^2 = (-1 + sqrt(1 + 4 b E))/b
    let (b, e) = (0.7, 1.0);
    let v = stability(&[
        "derivations/duffing_free.toml",
        "--set",
        "b=0.7",
        "--energy",
        "1",
    ]);
    let a2: f64 = (-1.0 + (1.0f64 + 4.0 * b * e).sqrt()) / b;
    assert!((v["initial_state"][0].as_f64().unwrap() - a2.sqrt()).abs() < 1e-9);
    let w = (1.0 + b * a2).sqrt();
    let want = 4.0 * elliptic_k(b * a2 / (2.0 * w * w)) / w;
    let t = v["period"].as_f64().unwrap();
    assert!(((t - want) / want).abs() < 1e-9, "{t} against {want}");
}
