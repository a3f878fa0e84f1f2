//! `pendula simulate`: trajectories of the exact equations against the
//! series, in scaled and in physical variables.

use super::*;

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
