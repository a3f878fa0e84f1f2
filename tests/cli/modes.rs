//! `pendula modes`: equilibria, linearization and modes in closed form,
//! against textbook results evaluated in the test: the double pendulum's
//! frequencies for general masses and lengths (Landau & Lifshitz, Mechanics
//! §23, problem 1) and its mode shapes, and the bead on a rotating hoop
//! (the pitchfork at omega^2 = g/r, cos(theta*) = g/(r omega^2), the
//! frequency squared omega^2 sin^2(theta*) there). Every expression is read
//! back by pendula's own parser and evaluated.

use super::{expect_error, json_document};
use std::collections::HashMap;

/// An expression of a document read back by pendula's parser and evaluated.
pub(super) fn value(text: &serde_json::Value, at: &HashMap<String, f64>) -> f64 {
    let s = text.as_str().expect("an expression");
    pendula::expr::parse(s)
        .unwrap_or_else(|e| panic!("{s} does not parse back: {e}"))
        .eval(at)
        .unwrap()
}

fn point(pairs: &[(&str, f64)]) -> HashMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

#[test]
fn double_pendulum_frequencies_and_shapes_are_the_textbook_closed_forms() {
    let doc = json_document(&[
        "modes",
        "derivations/double_pendulum.toml",
        "--format",
        "json",
    ]);
    let eq = &doc["equilibria"];
    assert_eq!(eq.as_array().unwrap().len(), 4, "0/pi for each rod");
    let hanging = &eq[0];
    assert_eq!(hanging["position"][0]["label"], "0");
    assert_eq!(hanging["position"][1]["label"], "0");
    assert_eq!(hanging["kind"], "frequency_squared");
    for at in [
        point(&[
            ("m1", 1.3),
            ("m2", 0.7),
            ("l1", 0.9),
            ("l2", 1.6),
            ("g", 9.81),
        ]),
        point(&[
            ("m1", 0.2),
            ("m2", 2.5),
            ("l1", 1.7),
            ("l2", 0.4),
            ("g", 1.0),
        ]),
    ] {
        let (m1, m2, l1, l2, g) = (at["m1"], at["m2"], at["l1"], at["l2"], at["g"]);
        let s = m1 + m2;
        let root = (s * (s * (l1 + l2).powi(2) - 4.0 * m1 * l1 * l2)).sqrt();
        let landau = [
            g / (2.0 * m1 * l1 * l2) * (s * (l1 + l2) - root),
            g / (2.0 * m1 * l1 * l2) * (s * (l1 + l2) + root),
        ];
        let modes = hanging["modes"].as_array().unwrap();
        assert_eq!(modes.len(), 2);
        let mut got: Vec<(f64, f64)> = modes
            .iter()
            .map(|m| (value(&m["root"], &at), value(&m["shape"][1], &at)))
            .collect();
        got.sort_by(|a, b| a.0.total_cmp(&b.0));
        for ((lambda, ratio), want) in got.iter().zip(landau) {
            assert!((lambda - want).abs() <= 1e-12 * want, "{lambda} vs {want}");
            // the first row of (K - lambda M) A = 0: A2/A1 = (m1+m2)(g - lambda l1)/(lambda m2 l2)
            let shape = s * (g - want * l1) / (want * m2 * l2);
            assert!(
                (ratio - shape).abs() <= 1e-10 * shape.abs().max(1.0),
                "{ratio} vs {shape}"
            );
        }
    }
}

#[test]
fn double_pendulum_at_equal_masses_and_lengths_has_two_plus_minus_root_two() {
    let doc = json_document(&[
        "modes",
        "derivations/double_pendulum.toml",
        "--at",
        "theta1=0,theta2=0",
        "--set",
        "m1=1,m2=1,l1=1,l2=1,g=1",
        "--format",
        "json",
    ]);
    let e = &doc["equilibria"][0];
    assert_eq!(doc["equilibria"].as_array().unwrap().len(), 1);
    let roots: Vec<&str> = e["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["root"].as_str().unwrap())
        .collect();
    assert_eq!(roots, ["2 - 2^(1/2)", "2 + 2^(1/2)"], "exact at the values");
    // shapes (1, sqrt 2) and (1, -sqrt 2): in phase below, opposite above
    let r2 = 2f64.sqrt();
    let shapes: Vec<f64> = e["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["shape_values"][1].as_f64().unwrap())
        .collect();
    assert!(
        (shapes[0] - r2).abs() < 1e-12 && (shapes[1] + r2).abs() < 1e-12,
        "{shapes:?}"
    );
    assert_eq!(e["stability"], "stable");
    // the four eigenvalues +-i omega
    let omegas = [(2.0 - r2).sqrt(), (2.0 + r2).sqrt()];
    for ev in e["eigenvalues"].as_array().unwrap() {
        let (re, im) = (ev[0].as_f64().unwrap(), ev[1].as_f64().unwrap());
        assert!(
            re.abs() < 1e-12 && omegas.iter().any(|w| (im.abs() - w).abs() < 1e-12),
            "{re} {im}"
        );
    }
}

#[test]
fn bead_on_a_hoop_has_its_pitchfork_at_omega_squared_g_over_r() {
    let doc = json_document(&["modes", "derivations/bead_on_hoop.toml", "--format", "json"]);
    let eq = doc["equilibria"].as_array().unwrap();
    let labels: Vec<&str> = eq
        .iter()
        .map(|e| e["position"][0]["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        ["0", "pi", "acos(g/(omega^2*r))", "-acos(g/(omega^2*r))"]
    );
    for (g, r, w) in [(9.81, 0.5, 5.0), (1.0, 2.0, 0.9)] {
        let at = point(&[("g", g), ("r", r), ("omega", w), ("m", 0.3)]);
        // theta = 0: omega0^2 = g/r - omega^2; theta = pi: -g/r - omega^2
        assert!((value(&eq[0]["modes"][0]["root"], &at) - (g / r - w * w)).abs() < 1e-12);
        assert!((value(&eq[1]["modes"][0]["root"], &at) + (g / r + w * w)).abs() < 1e-12);
        let c = g / (r * w * w);
        assert!((value(&eq[2]["position"][0]["cos"], &at) - c).abs() < 1e-14);
        let exists = value(&eq[2]["exists_where_nonnegative"][0], &at);
        assert_eq!(
            exists >= 0.0,
            c <= 1.0,
            "the side branches exist beyond the pitchfork only"
        );
        if c <= 1.0 {
            let s = value(&eq[2]["position"][0]["sin"], &at);
            assert!((s * s - (1.0 - c * c)).abs() < 1e-12);
            let want = w * w * (1.0 - c * c); // omega^2 sin^2(theta*)
            assert!((value(&eq[2]["modes"][0]["root"], &at) - want).abs() < 1e-12 * want.max(1.0));
        }
    }
    // at numbers: below the pitchfork the bottom is stable and the side branches absent;
    // above it the bottom is unstable and the side branches stable
    let below = json_document(&[
        "modes",
        "derivations/bead_on_hoop.toml",
        "--set",
        "m=1,g=1,r=1,omega=0.5",
        "--format",
        "json",
    ]);
    assert_eq!(below["equilibria"].as_array().unwrap().len(), 2);
    assert_eq!(
        below["absent"].as_array().unwrap().len(),
        1,
        "acos(4): no such angle"
    );
    assert_eq!(below["equilibria"][0]["stability"], "stable");
    assert_eq!(below["equilibria"][1]["stability"], "unstable");
    let above = json_document(&[
        "modes",
        "derivations/bead_on_hoop.toml",
        "--set",
        "m=1,g=1,r=1,omega=2",
        "--format",
        "json",
    ]);
    let words: Vec<&str> = above["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["stability"].as_str().unwrap())
        .collect();
    assert_eq!(words, ["unstable", "unstable", "stable", "stable"]);
    // cos(theta*) = 1/4 exactly, omega0^2 = 4 - 1/4
    assert_eq!(above["equilibria"][2]["position"][0]["cos"], "1/4");
    assert_eq!(above["equilibria"][2]["modes"][0]["root"], "15/4");
}

#[test]
fn modes_refuse_a_forced_model_a_point_that_is_no_equilibrium_and_an_unknown_parameter() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("modes.txt");
    let o = out.to_str().unwrap();
    let forced =
        std::fs::read_to_string(super::root().join("derivations/damped_driven_pendulum.toml"))
            .unwrap();
    let at = forced.find("F*cos(omega*t)").expect("the forcing");
    let line = forced[..at].lines().count();
    let column = at - forced[..at].rfind('\n').map_or(0, |k| k + 1) + 1;
    let o2 = super::pendula(&[
        "modes",
        "derivations/damped_driven_pendulum.toml",
        "--out",
        o,
    ]);
    let stderr = String::from_utf8_lossy(&o2.stderr);
    assert_eq!(o2.status.code(), Some(2), "{stderr}");
    let first = stderr.lines().find(|l| l.starts_with("pendula: ")).unwrap();
    assert!(
        first.starts_with(&format!(
            "pendula: derivations/damped_driven_pendulum.toml:{line}:{column}"
        )),
        "{first}"
    );
    assert!(
        first.contains("depend on the time t through the force on theta"),
        "{first}"
    );
    assert!(!out.exists());
    expect_error(
        &[
            "modes",
            "derivations/simple_pendulum.toml",
            "--at",
            "theta=1",
            "--set",
            "m=1,l=1,g=1",
            "--out",
            o,
        ],
        "--at: not an equilibrium: the generalized force on theta is -sin(1) there, not 0",
        &out,
    );
    expect_error(
        &[
            "modes",
            "derivations/simple_pendulum.toml",
            "--set",
            "k=1",
            "--out",
            o,
        ],
        "--set: 'k' is not a parameter of simple_pendulum (parameters: m, l, g)",
        &out,
    );
}

#[test]
fn modes_draws_the_shapes_as_a_figure_and_refuses_to_without_every_value() {
    let tmp = tempfile::tempdir().unwrap();
    let png = tmp.path().join("modes.png");
    let o = super::pendula(&[
        "modes",
        "derivations/double_pendulum.toml",
        "--set",
        "m1=1,m2=1,l1=1,l2=1,g=9.81",
        "--plot",
        png.to_str().unwrap(),
        "--out",
        tmp.path().join("modes.txt").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let out = tmp.path().join("none.png");
    expect_error(
        &[
            "modes",
            "derivations/double_pendulum.toml",
            "--set",
            "m1=1,m2=1",
            "--plot",
            out.to_str().unwrap(),
        ],
        "--plot: drawing the modes needs every parameter's value: give l1, l2, g with --set",
        &out,
    );
    expect_error(
        &[
            "modes",
            "derivations/self_excited.toml",
            "--set",
            "mu=0.1,a=1,b=2",
            "--plot",
            out.to_str().unwrap(),
        ],
        "--plot: no mode has a shape to draw (modes with damping, gyroscopic or circulatory terms have none here)",
        &out,
    );
}
