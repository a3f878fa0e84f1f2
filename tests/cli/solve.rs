//! `pendula solve`, `export` and `check`: the closed form, its resonances,
//! its exported Rust and LaTeX, the orders and values asked for.

use super::*;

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
