//! A Neimark–Sacker point as a user meets it: the forced van der Pol
//! oscillator x'' + x − ε(1 − x²)x' = εF cos(wt) near 1:1 (w = 1 + εσ),
//! whose periodic orbit sheds a torus where first-order averaging puts the
//! Hopf point of its slow flow, F² = 1/2 + 8σ² (tests/models/
//! forced_van_der_pol.toml derives it). `continue` in F must locate it with
//! a complex pair on the unit circle, within the first-order error of the
//! closed form (the gap falling like ε), and with the multipliers' product
//! Liouville's exp ∮ ε(1 − x²) dt, integrated here by a hand-written RK4.

use super::json_document;
use serde_json::Value;
use std::f64::consts::TAU;

const MODEL: &str = "tests/models/forced_van_der_pol.toml";
const SIGMA: f64 = 0.5;

/// The orbit from (x, x') over one forcing period by RK4 (20000 steps,
/// tests/common/shooting.rs), with ∫ ε(1 − x²) dt alongside: the trace of
/// the Jacobian of the flow; exp of it, and the end state.
fn liouville(eps: f64, f: f64, w: f64, y0: [f64; 2]) -> (f64, [f64; 2]) {
    let rhs = move |t: f64, y: &[f64; 3]| {
        let (x, v) = (y[0], y[1]);
        [
            v,
            eps * (1.0 - x * x) * v - x + eps * f * (w * t).cos(),
            eps * (1.0 - x * x),
        ]
    };
    let y = super::shooting::flow(&rhs, TAU / w, &[y0[0], y0[1], 0.0], 20000);
    (y[2].exp(), [y[0], y[1]])
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// The located NS point at ε: F there, after checking its multipliers.
fn torus_point(eps: f64) -> f64 {
    let w = 1.0 + eps * SIGMA;
    let doc = json_document(&[
        "continue",
        MODEL,
        "--vary",
        "F=2.2:1.0",
        "--set",
        &format!("eps={eps},w={w}"),
        "--initial=-2.13,0.38",
    ]);
    let points = doc["branches"][0]["points"].as_array().unwrap();
    let ns: Vec<&Value> = points.iter().filter(|p| p["tag"] == "NS").collect();
    assert_eq!(ns.len(), 1, "ε = {eps}: {}", doc["reason"]);
    let p = ns[0];
    let f = num(&p["value"]);
    // a complex pair on the unit circle
    let m = p["multipliers"].as_array().unwrap();
    assert_eq!(m.len(), 2);
    let (re, im) = (num(&m[0]["re"]), num(&m[0]["im"]));
    assert!(im.abs() > 1e-3, "ε = {eps}: not a complex pair: {m:?}");
    assert!(
        (re.hypot(im) - 1.0).abs() < 1e-6,
        "ε = {eps}: |λ| = {}",
        re.hypot(im)
    );
    // their product is Liouville's, along the orbit integrated here
    let y0 = [num(&p["state"][0]), num(&p["state"][1])];
    let (det, end) = liouville(eps, f, w, y0);
    assert!(
        (end[0] - y0[0]).abs().max((end[1] - y0[1]).abs()) < 1e-8,
        "not an orbit: {end:?} from {y0:?}"
    );
    let product = re * re + im * im;
    assert!(
        (product - det).abs() < 1e-8,
        "ε = {eps}: product {product}, Liouville {det}"
    );
    // stable past it (larger F), unstable before it
    let at = points.iter().position(|q| q["tag"] == "NS").unwrap();
    assert_eq!(points[at - 1]["stable"], true);
    assert_eq!(points[at + 1]["stable"], false);
    f
}

#[test]
fn the_forced_van_der_pol_torus_is_located_where_averaging_puts_it() {
    let closed = (0.5 + 8.0 * SIGMA * SIGMA).sqrt();
    let eps = [0.05, 0.025, 0.0125];
    let gaps: Vec<f64> = eps.iter().map(|&e| torus_point(e) - closed).collect();
    for (e, g) in eps.iter().zip(&gaps) {
        // the first-order error: measured 0.51 ε
        assert!(g.abs() < *e, "ε = {e}: F_NS − {closed} = {g}");
    }
    // and it falls like ε: halving ε halves the gap
    for k in 0..2 {
        let ratio = gaps[k] / gaps[k + 1];
        assert!((1.8..2.2).contains(&ratio), "gaps {gaps:?}");
    }
}
