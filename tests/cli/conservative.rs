//! Bifurcations of volume-preserving orbits as a user meets them: a driven,
//! undamped two-coordinate model (a pendulum on a cart on a spring, the
//! drive a `[[forces]]` entry) continued in the drive's frequency. Its
//! multipliers sit on the unit circle, where a Neimark–Sacker test reads
//! rounding; they leave it where two pairs collide (a Krein collision, the
//! combination resonance ω₁ + ω₂ ≈ 2w). Every verdict is checked against
//! Floquet multipliers computed here, from the textbook equations of motion
//! by a hand-written RK4 and Newton's method, without pendula.

use super::json_document;
use nalgebra::{Matrix2, Vector2};
use serde_json::Value;
use std::f64::consts::TAU;

const MODEL: &str = "tests/models/cart_pendulum_driven.toml";
const F: f64 = 0.3;

/// The textbook equations at M = m = l = g = k = 1, drive F cos(w t):
/// 2x'' + θ'' cos θ − θ'² sin θ + x = F cos(w t), x'' cos θ + θ'' + sin θ = 0.
fn rhs(w: f64, t: f64, y: &[f64; 4]) -> [f64; 4] {
    let (x, th, v, om) = (y[0], y[1], y[2], y[3]);
    let (s, c) = th.sin_cos();
    let mass = Matrix2::new(2.0, c, c, 1.0);
    let f = Vector2::new(F * (w * t).cos() + om * om * s - x, -s);
    let a = mass.lu().solve(&f).unwrap();
    [v, om, a[0], a[1]]
}

/// The periodic orbit at `w` near `guess` (tests/common/shooting.rs: RK4 on
/// 3000 steps a period, Newton) and the moduli of its multipliers, largest
/// first.
fn orbit(w: f64, guess: &[f64; 4]) -> ([f64; 4], Vec<f64>) {
    let f = move |t: f64, y: &[f64; 4]| rhs(w, t, y);
    let (y, m) = super::shooting::orbit(&f, TAU / w, guess, (3000, 1e-10));
    (y, super::shooting::moduli(&m))
}

fn state(p: &Value) -> [f64; 4] {
    let s = p["state"].as_array().unwrap();
    std::array::from_fn(|i| s[i].as_f64().unwrap())
}

fn largest(p: &Value) -> f64 {
    p["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| z["re"].as_f64().unwrap().hypot(z["im"].as_f64().unwrap()))
        .fold(0.0, f64::max)
}

#[test]
fn an_undamped_driven_pair_has_no_torus_points_and_its_krein_interval_located() {
    let doc = json_document(&[
        "continue",
        MODEL,
        "--vary",
        "w=1.0:1.3",
        "--set",
        &format!("M=1,m=1,l=1,g=1,k=1,F={F}"),
    ]);
    let points = doc["branches"][0]["points"].as_array().unwrap();
    let tags: Vec<&str> = points
        .iter()
        .filter_map(|p| p["tag"].as_str())
        .filter(|t| !t.is_empty())
        .collect();
    // a drive alone keeps the flow volume preserving: no torus can bifurcate
    assert!(
        !tags.contains(&"NS"),
        "Neimark-Sacker points on a conservative orbit: {tags:?}"
    );
    let krein: Vec<usize> = (0..points.len())
        .filter(|&i| points[i]["tag"] == "Krein")
        .collect();
    assert_eq!(krein.len(), 2, "{tags:?}");
    let at = |i: usize| points[i]["value"].as_f64().unwrap();
    let (enter, leave) = (at(krein[0]), at(krein[1]));
    // where the hand computation below puts them to 1e-4 (the docs quote them)
    assert!(
        (enter - 1.080).abs() < 5e-3 && (leave - 1.091).abs() < 5e-3,
        "{enter} .. {leave}"
    );
    // inside: unstable, pendula's largest multiplier the hand-computed one
    let inside: Vec<usize> = (krein[0] + 1..krein[1]).collect();
    assert!(!inside.is_empty(), "no point between the collisions");
    for &i in &inside {
        let (_, moduli) = orbit(at(i), &state(&points[i]));
        assert!(moduli[0] > 1.0 + 1e-3, "w = {}: {moduli:?}", at(i));
        assert!(
            (largest(&points[i]) - moduli[0]).abs() < 1e-6,
            "w = {}: {} against {moduli:?}",
            at(i),
            largest(&points[i])
        );
        assert_eq!(points[i]["stable"], false);
    }
    // each collision located to 1e-4 in w: on the circle 1e-4 outside,
    // off it 1e-4 inside (the moduli grow like the square root of the
    // distance, to about 0.027 within 0.01)
    for (w, inward) in [(enter, 1e-4), (leave, -1e-4)] {
        let k = if inward > 0.0 { krein[0] } else { krein[1] };
        let (_, out) = orbit(w - inward, &state(&points[k]));
        let (_, inn) = orbit(w + inward, &state(&points[k]));
        assert!(out[0] - 1.0 < 1e-6, "w = {}: {out:?}", w - inward);
        assert!(inn[0] - 1.0 > 1e-4, "w = {}: {inn:?}", w + inward);
    }
    // elsewhere before the fold every multiplier is on the circle: stable,
    // as the hand computation says at every fifth point
    let fold = points
        .iter()
        .position(|p| p["tag"] == "fold")
        .expect("the branch's fold");
    for i in (0..fold)
        .filter(|i| !inside.contains(i) && !krein.contains(i))
        .step_by(5)
    {
        let (_, moduli) = orbit(at(i), &state(&points[i]));
        assert!(moduli[0] - 1.0 < 1e-6, "w = {}: {moduli:?}", at(i));
        assert_eq!(points[i]["stable"], true, "w = {}", at(i));
    }
}
