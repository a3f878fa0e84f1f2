//! `pendula stability` of forced and damped models: the orbit and its
//! Floquet multipliers against harmonic balance and Liouville's formula.

use super::*;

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
