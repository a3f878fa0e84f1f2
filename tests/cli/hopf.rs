//! Hopf points: the first Lyapunov coefficient in closed form (`pendula
//! modes`, one coordinate) against the continuation's numeric one and a
//! formula written in the test; the cycles born at a subcritical Hopf point
//! turning back at a fold of cycles where averaging puts it; and the cycles
//! born at a supercritical one reaching van der Pol's limit cycle at
//! eps = 1 with its published period and amplitude.

use super::json_document;
use super::modes::value;
use std::collections::HashMap;

fn hopf_points(doc: &serde_json::Value) -> Vec<&serde_json::Value> {
    let points = doc["branches"][0]["points"].as_array().unwrap();
    points.iter().filter(|p| p["tag"] == "Hopf").collect()
}

/// A pendulum with Rayleigh's self-excitation,
/// m θ'' − (mu − θ'²) θ' + k sin θ = 0: F_www = −6/m at θ = 0 and
/// mu = 0, ω² = k/m, so a = ω² F_www/16 = −3k/(8m²).
const RAYLEIGH: &str = r#"name = "rayleigh_pendulum"
description = "A pendulum with Rayleigh's self-excitation"
time = "t"
coordinates = ["theta"]
parameters = ["mu", "m", "k"]

[[bodies]]
name = "bob"
mass = "m"
position = ["theta"]

[[potentials]]
kind = "expression"
V = "-k*cos(theta)"

[[forces]]
coordinate = "theta"
Q = "(mu - theta_t^2)*theta_t"
"#;

#[test]
fn the_closed_form_lyapunov_coefficient_is_the_continuations_and_the_planar_formulas() {
    let tmp = tempfile::tempdir().unwrap();
    let rayleigh = tmp.path().join("rayleigh.toml");
    std::fs::write(&rayleigh, RAYLEIGH).unwrap();
    let rayleigh = rayleigh.to_str().unwrap();
    let (m, k) = (2.0_f64, 3.0_f64);
    let w2 = k / m;
    let a = -3.0 * k / (8.0 * m * m);
    // Kuznetsov's normalization in (q, q_t): l1 = 4a/(omega (1 + omega^2))
    let rayleigh_l1 = 4.0 * a / (w2.sqrt() * (1.0 + w2));
    for (model, set, vary, symbolic, expected) in [
        (
            "derivations/self_excited.toml",
            "a=1,b=2",
            "mu=-0.5:0.5",
            "a=1.5,b=-2",
            (1.5 * -2.0 - 1.0) / 4.0,
        ),
        (
            "derivations/subcritical_oscillator.toml",
            "eps=0.05",
            "mu=-0.5:0.5",
            "eps=0.3",
            0.3 / 4.0,
        ),
        (rayleigh, "m=2,k=3", "mu=-0.5:0.5", "m=2,k=3", rayleigh_l1),
    ] {
        // the closed form, every parameter but the varied one given
        let modes = json_document(&["modes", model, "--set", set, "--format", "json"]);
        let rest = &modes["equilibria"][0];
        assert_eq!(rest["position"][0]["label"], "0", "{model}");
        let h = &rest["hopf"];
        assert_eq!(h["solved_for"], "mu", "{model}: {h}");
        assert_eq!(h["solved_value"], "0", "{model}");
        let closed = h["lyapunov_value"].as_f64().unwrap();
        // the numeric one, at the located Hopf point
        let run = json_document(&[
            "continue",
            model,
            "--equilibria",
            "--vary",
            vary,
            "--set",
            set,
        ]);
        let hopf = hopf_points(&run);
        assert_eq!(hopf.len(), 1, "{model}");
        let numeric = hopf[0]["hopf"]["lyapunov"].as_f64().unwrap();
        assert!(
            (closed - numeric).abs() < 1e-7 * closed.abs().max(1.0),
            "{model}: {closed} against {numeric}"
        );
        let criticality = hopf[0]["hopf"]["criticality"].as_str().unwrap();
        assert_eq!(h["criticality"], criticality, "{model}");
        // the closed form with the parameters left symbolic, read back and
        // evaluated elsewhere, against the formula of the test
        let all = json_document(&["modes", model, "--format", "json"]);
        let formula = &all["equilibria"][0]["hopf"]["lyapunov"];
        let at: HashMap<String, f64> = symbolic
            .split(',')
            .map(|kv| {
                let (k, v) = kv.split_once('=').unwrap();
                (k.to_string(), v.parse().unwrap())
            })
            .collect();
        let l1 = value(formula, &at);
        assert!(
            (l1 - expected).abs() < 1e-12 * expected.abs().max(1.0),
            "{model}: {formula} = {l1}, want {expected}"
        );
    }
}

#[test]
fn the_cycles_of_a_subcritical_hopf_point_turn_back_at_a_fold_where_averaging_puts_it() {
    // x'' - eps (mu + x^2 - x^4) x' + x = 0: averaging puts the cycles on
    // mu = r^4/8 - r^2/4, the fold at r = 1, mu = -1/8, to O(eps^2)
    let eps = 0.05;
    let doc = json_document(&[
        "continue",
        "derivations/subcritical_oscillator.toml",
        "--equilibria",
        "--vary",
        "mu=-0.3:0.3",
        "--set",
        &format!("eps={eps}"),
        "--switch",
        "Hopf",
    ]);
    assert_eq!(hopf_points(&doc)[0]["hopf"]["criticality"], "subcritical");
    let cycles = &doc["cycles"];
    assert_eq!(cycles["complete"], true, "{}", cycles["reason"]);
    let points = cycles["branches"][0]["points"].as_array().unwrap();
    let folds: Vec<usize> = (0..points.len())
        .filter(|&i| points[i]["tag"] == "fold")
        .collect();
    assert_eq!(folds.len(), 1, "one fold of cycles");
    let fold = &points[folds[0]];
    let (mu, r) = (
        fold["value"].as_f64().unwrap(),
        fold["max"][0].as_f64().unwrap(),
    );
    assert!((mu + 0.125).abs() < 0.1 * eps * eps, "fold at mu = {mu}");
    assert!((r - 1.0).abs() < 0.1 * eps * eps, "fold at amplitude {r}");
    for (i, p) in points.iter().enumerate() {
        let mu = p["value"].as_f64().unwrap();
        let r = p["max"][0].as_f64().unwrap();
        // the averaged relation between amplitude and mu
        let averaged = r.powi(4) / 8.0 - r * r / 4.0;
        assert!((mu - averaged).abs() < 0.1 * eps * eps, "{mu}: r = {r}");
        if i + 2 < folds[0] {
            assert_eq!(p["stable"], false, "inside the fold: unstable, {mu}");
            assert!(r < 1.0 && mu < 0.0);
        }
        if i > folds[0] + 2 {
            assert_eq!(p["stable"], true, "beyond the fold: stable, {mu}");
            assert!(r > 1.0);
        }
    }
    let last = points.last().unwrap();
    assert!((last["value"].as_f64().unwrap() - 0.3).abs() < 1e-12);
}

#[test]
fn the_cycles_born_at_mu_zero_meet_van_der_pols_limit_cycle_at_eps_one() {
    // a = b = 0 and mu = 1 is van der Pol's x'' - (1 - x^2) x' + x = 0,
    // whose cycle has period 6.663286859 and amplitude 2.008619860
    // (Andersen and Geer 1982; Strogatz fig. 7.5.1)
    let doc = json_document(&[
        "continue",
        "derivations/self_excited.toml",
        "--equilibria",
        "--vary",
        "mu=-0.5:1",
        "--set",
        "a=0,b=0",
        "--switch",
        "Hopf",
    ]);
    let cycles = &doc["cycles"];
    assert_eq!(cycles["complete"], true, "{}", cycles["reason"]);
    let last = cycles["branches"][0]["points"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert!((last["value"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let period = last["period"].as_f64().unwrap();
    let amplitude = last["max"][0].as_f64().unwrap();
    assert!((period - 6.663286859).abs() < 1e-6, "period {period}");
    assert!(
        (amplitude - 2.008619860).abs() < 1e-5,
        "amplitude {amplitude}"
    );
    // and `stability` on the van der Pol model finds the same cycle
    let vdp = json_document(&[
        "stability",
        "derivations/van_der_pol.toml",
        "--set",
        "eps=1",
        "--initial",
        "2,0",
        "--format",
        "json",
    ]);
    let found = vdp["period"].as_f64().unwrap();
    assert!(
        (found - period).abs() < 1e-6,
        "stability's {found}, the family's {period}"
    );
}

#[test]
fn latex_of_hopf_points_and_follower_forces_compiles_within_the_page() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, args) in [
        ("hopf", &["derivations/self_excited.toml"][..]),
        (
            "flutter",
            &[
                "derivations/ziegler.toml",
                "--at",
                "phi1=0,phi2=0",
                "--set",
                "c=0",
            ][..],
        ),
    ] {
        let tex = tmp.path().join(format!("{name}.tex"));
        let o = super::pendula(
            &[
                &["modes"],
                args,
                &["--format", "latex", "--out", tex.to_str().unwrap()],
            ]
            .concat(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let doc = std::fs::read_to_string(&tex).unwrap();
        let o = std::process::Command::new("pdflatex")
            .args([
                "-interaction=nonstopmode",
                "-halt-on-error",
                &format!("{name}.tex"),
            ])
            .current_dir(tmp.path())
            .output()
            .expect("pdflatex is needed by this test: apt-get install texlive-latex-base");
        let log = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(o.status.success(), "{name}: pdflatex failed: {log}");
        let widest = super::compiled::widest_overfull(&log);
        assert!(
            widest <= 10.0,
            "{name}: a row {widest} pt past the margin:\n{doc}"
        );
        match name {
            "hopf" => assert!(doc.contains("\\ell_1 = "), "{doc}"),
            _ => assert!(doc.contains("N = \\begin{pmatrix}"), "{doc}"),
        }
    }
}
