//! Ziegler's column under a follower force (`derivations/ziegler.toml`):
//! without damping the upright column loses stability by flutter, two
//! pairs of eigenvalues colliding on the imaginary axis (a Krein
//! collision), at Ziegler's P = (7/2 − √2) k/l; with small equal dampers by
//! a Hopf point near P = 41/28 k/l, lower (the destabilization paradox).
//! The references are the published loads and the Routh–Hurwitz condition
//! of the characteristic quartic, written out here.

use super::json_document;

/// det(M s² + C s + K) of the upright column, highest power first:
/// M = m l² [[3, 1], [1, 1]], C = c [[2, −1], [−1, 1]],
/// K = [[2k − P l, −k + P l], [−k, k]].
fn quartic(m: f64, l: f64, k: f64, p: f64, c: f64) -> [f64; 5] {
    let ml2 = m * l * l;
    let entry = |mass: f64, damping: f64, stiffness: f64| [mass, damping, stiffness];
    let a11 = entry(3.0 * ml2, 2.0 * c, 2.0 * k - p * l);
    let a12 = entry(ml2, -c, -k + p * l);
    let a21 = entry(ml2, -c, -k);
    let a22 = entry(ml2, c, k);
    let times = |x: [f64; 3], y: [f64; 3]| {
        let mut out = [0.0; 5];
        for i in 0..3 {
            for j in 0..3 {
                out[i + j] += x[i] * y[j];
            }
        }
        out
    };
    let (d, o) = (times(a11, a22), times(a12, a21));
    std::array::from_fn(|i| d[i] - o[i])
}

/// The Hurwitz determinant H₃ = a₃a₂a₁ − a₄a₁² − a₃²a₀ (a pair on the
/// imaginary axis where it vanishes, the quartic's other minors positive).
fn hurwitz(a: [f64; 5]) -> f64 {
    let [a4, a3, a2, a1, a0] = a;
    a3 * a2 * a1 - a4 * a1 * a1 - a3 * a3 * a0
}

/// The first load in (0, 3 k/l) where H₃ changes sign, by bisection.
fn critical_load(m: f64, l: f64, k: f64, c: f64) -> f64 {
    let h = |p: f64| hurwitz(quartic(m, l, k, p, c));
    let grid: Vec<f64> = (0..=3000)
        .map(|i| 3.0 * k / l * i as f64 / 3000.0)
        .collect();
    let w = grid.windows(2).find(|w| h(w[0]) * h(w[1]) <= 0.0).unwrap();
    let (mut lo, mut hi) = (w[0], w[1]);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        match h(lo) * h(mid) <= 0.0 {
            true => hi = mid,
            false => lo = mid,
        }
    }
    lo
}

fn tagged<'a>(doc: &'a serde_json::Value, tag: &str) -> Vec<&'a serde_json::Value> {
    let points = doc["branches"][0]["points"].as_array().unwrap();
    points.iter().filter(|p| p["tag"] == tag).collect()
}

fn column(set: &str, to: f64) -> serde_json::Value {
    json_document(&[
        "continue",
        "derivations/ziegler.toml",
        "--equilibria",
        "--vary",
        &format!("P=0:{to}"),
        "--set",
        set,
    ])
}

fn stable_below(doc: &serde_json::Value, critical: f64) {
    for p in doc["branches"][0]["points"].as_array().unwrap() {
        let load = p["value"].as_f64().unwrap();
        if (load - critical).abs() > 1e-6 {
            assert_eq!(p["stable"], load < critical, "P = {load}");
        }
    }
}

#[test]
fn the_undamped_column_flutters_at_zieglers_load_seven_halves_minus_root_two_k_over_l() {
    // k/l = 4: the load scales with k/l, not with m
    let (m, l, k) = (1.5, 0.5, 2.0);
    let doc = column("m=1.5,l=0.5,k=2,c=0", 12.0);
    assert_eq!(doc["complete"], true, "{}", doc["reason"]);
    let krein = tagged(&doc, "Krein");
    assert_eq!(krein.len(), 1, "one Krein collision");
    assert!(tagged(&doc, "Hopf").is_empty(), "undamped: no Hopf test");
    let at = krein[0]["value"].as_f64().unwrap();
    let published = (3.5 - 2f64.sqrt()) * k / l;
    assert!(
        (at - published).abs() < 1e-8,
        "flutter at P = {at}, Ziegler {published}"
    );
    // the collision is where the quartic in s, even without damping, has a
    // double root s^2: its discriminant in s^2 vanishes
    let [a4, _, a2, _, a0] = quartic(m, l, k, at, 0.0);
    assert!((a2 * a2 - 4.0 * a4 * a0).abs() < 1e-6 * a2 * a2);
    stable_below(&doc, at);
}

#[test]
fn small_damping_lowers_the_critical_load_to_41_28_k_over_l_the_destabilization_paradox() {
    let (m, l, k) = (1.0, 1.0, 1.0);
    // the published limit, from the test's own Routh-Hurwitz condition
    let limit = critical_load(m, l, k, 1e-6);
    assert!((limit - 41.0 / 28.0).abs() < 1e-6, "{limit}");
    for c in [1e-3, 0.05] {
        let doc = column(&format!("m=1,l=1,k=1,c={c}"), 3.0);
        assert_eq!(doc["complete"], true, "{}", doc["reason"]);
        let hopf = tagged(&doc, "Hopf");
        assert_eq!(hopf.len(), 1, "c = {c}: one Hopf point");
        assert!(tagged(&doc, "Krein").is_empty(), "damped: no Krein test");
        let at = hopf[0]["value"].as_f64().unwrap();
        let expected = critical_load(m, l, k, c);
        assert!(
            (at - expected).abs() < 1e-8,
            "c = {c}: Hopf at {at}, Routh-Hurwitz {expected}"
        );
        // far below the undamped column's 2.086, however small the damping
        assert!(at < 1.5, "c = {c}: {at}");
        // omega^2 = a1/a3 on the axis
        let [_, a3, _, a1, _] = quartic(m, l, k, at, c);
        let omega = hopf[0]["hopf"]["frequency"].as_f64().unwrap();
        assert!((omega - (a1 / a3).sqrt()).abs() < 1e-7, "{omega}");
        stable_below(&doc, at);
    }
}

#[test]
fn the_upright_columns_characteristic_polynomial_has_a_double_root_at_zieglers_load() {
    // modes at the upright column: the follower force's circulatory N and a
    // characteristic polynomial in s read back, evaluated at real s and
    // checked even; at P = (7/2 - sqrt 2) k/l its quadratic in s^2 has a
    // double root
    let doc = json_document(&[
        "modes",
        "derivations/ziegler.toml",
        "--at",
        "phi1=0,phi2=0",
        "--set",
        "m=1,l=1,k=1,c=0",
        "--format",
        "json",
    ]);
    let rest = &doc["equilibria"][0];
    let circulatory = &rest["circulatory"];
    assert_eq!(circulatory[0][0], "0");
    let text = rest["characteristic"].as_str().unwrap();
    let p = pendula::expr::parse(text).unwrap();
    let at = |s: f64, load: f64| {
        let env = [("s".to_string(), s), ("P".to_string(), load)].into();
        p.eval(&env).unwrap()
    };
    let load = 3.5 - 2f64.sqrt();
    for s in [0.5, 1.0, 2.0] {
        assert!((at(s, load) - at(-s, load)).abs() < 1e-12, "even in s");
    }
    // p = a4 s^4 + a2 s^2 + a0 from p(0), p(1), p(2)
    let a0 = at(0.0, load);
    let (p1, p2) = (at(1.0, load) - a0, at(2.0, load) - a0);
    let a4 = (p2 - 4.0 * p1) / 12.0;
    let a2 = p1 - a4;
    let [b4, _, b2, _, b0] = quartic(1.0, 1.0, 1.0, load, 0.0);
    assert!((a4 / a0 - b4 / b0).abs() < 1e-12 && (a2 / a0 - b2 / b0).abs() < 1e-12);
    assert!(
        (a2 * a2 - 4.0 * a4 * a0).abs() < 1e-12,
        "a double root in s^2"
    );
    // the even quartic's roots in closed form: at P = 5 k/l, beyond the
    // flutter interval, s^2 = (2P - 7 +- sqrt(4P^2 - 28P + 41))/4 = 1, 1/2
    let beyond = json_document(&[
        "modes",
        "derivations/ziegler.toml",
        "--at",
        "phi1=0,phi2=0",
        "--set",
        "m=1,l=1,k=1,c=0,P=5",
        "--format",
        "json",
    ]);
    let mut roots: Vec<f64> = beyond["equilibria"][0]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["value"].as_f64().unwrap())
        .collect();
    roots.sort_by(f64::total_cmp);
    let h = 0.5f64.sqrt();
    for (got, want) in roots.iter().zip([-1.0, -h, h, 1.0]) {
        assert!((got - want).abs() < 1e-12, "{roots:?}");
    }
    assert_eq!(beyond["equilibria"][0]["stability"], "unstable");
    // and without --at: the springs' phi beside the force's sin(phi1 - phi2)
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("m.json");
    super::expect_error(
        &[
            "modes",
            "derivations/ziegler.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        "derivations/ziegler.toml: the equations hold phi1 both inside sin(phi1 - phi2) and outside sin and cos: their equilibria are not found in closed form here; linearize at a point with --at, or follow them numerically with `pendula continue --equilibria`",
        &out,
    );
}
