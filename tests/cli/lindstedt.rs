//! `solve --lindstedt`: free oscillations in closed form, against the exact
//! period series of the pendulum, Duffing's elliptic period, van der Pol's
//! numerically found limit cycle, a slaved coordinate solved by hand and the
//! numerical orbit of a coupled pair.

use super::{json_document, pendula};
use pendula::expr::parse;
use std::collections::HashMap;

/// `solve MODEL --lindstedt q:A --order N [extra] --format json`.
fn lindstedt(model: &str, order: usize, extra: &[&str]) -> serde_json::Value {
    let order = order.to_string();
    json_document(
        &[
            &[
                "solve",
                model,
                "--lindstedt",
                "q:A",
                "--order",
                &order,
                "--format",
                "json",
            ],
            extra,
        ]
        .concat(),
    )
}

fn env(values: &[(&str, f64)]) -> HashMap<String, f64> {
    values.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn value(expr: &serde_json::Value, at: &HashMap<String, f64>) -> f64 {
    parse(expr.as_str().unwrap()).unwrap().eval(at).unwrap()
}

/// ωₖ evaluated at `at`, k = 0..=N.
fn frequency_terms(doc: &serde_json::Value, at: &HashMap<String, f64>) -> Vec<f64> {
    doc["frequency"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| value(&t["expr"], at))
        .collect()
}

/// ω = Σ μ⁻ᵏ ωₖ at `at` (μ among the values).
fn frequency(doc: &serde_json::Value, at: &HashMap<String, f64>) -> f64 {
    let mu = at["mu"];
    frequency_terms(doc, at)
        .iter()
        .enumerate()
        .map(|(k, w)| w * mu.powi(-(k as i32)))
        .sum()
}

/// Coordinate `i` of the series and its θ-derivative at the strained time θ.
fn coordinate_at(
    doc: &serde_json::Value,
    i: usize,
    theta: f64,
    at: &HashMap<String, f64>,
) -> (f64, f64) {
    let mu = at["mu"];
    let (mut q, mut dq) = (0.0, 0.0);
    for o in doc["solutions"][i]["orders"].as_array().unwrap() {
        let k = o["order"].as_i64().unwrap() as i32;
        for h in o["harmonics"].as_array().unwrap() {
            let (n, c) = (h["n"].as_f64().unwrap(), value(&h["coefficient"], at));
            let (s, co) = (n * theta).sin_cos();
            let (f, df) = if h["kind"] == "sin" {
                (s, n * co)
            } else {
                (co, -n * s)
            };
            q += mu.powi(-k) * c * f;
            dq += mu.powi(-k) * c * df;
        }
    }
    (q, dq)
}

/// Power series in x, truncated after x^N: product.
fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len()];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate().take(a.len() - i) {
            out[i + j] += x * y;
        }
    }
    out
}

/// 1/a for a[0] ≠ 0.
fn reciprocal(a: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len()];
    out[0] = 1.0 / a[0];
    for k in 1..a.len() {
        let s: f64 = (1..=k).map(|j| a[j] * out[k - j]).sum();
        out[k] = -s / a[0];
    }
    out
}

/// f(g(x)) for g(0) = 0.
fn compose(f: &[f64], g: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; f.len()];
    let mut power = vec![0.0; f.len()];
    power[0] = 1.0;
    for c in f {
        for (o, p) in out.iter_mut().zip(&power) {
            *o += c * p;
        }
        power = mul(&power, g);
    }
    out
}

/// The pendulum's ω(θ₀) = 2π/T to x^N, x = θ₀, from its exact period
/// T = 4K(k²) = 2π Σₙ ((2n)!/(2²ⁿ n!²))² k²ⁿ, k = sin(θ₀/2).
fn pendulum_frequency_series(n: usize) -> Vec<f64> {
    let len = n + 1;
    // sin(x/2) = Σ (−1)ʲ (x/2)^(2j+1)/(2j+1)!
    let mut fact = 1.0;
    let s: Vec<f64> = (0..len)
        .map(|p| {
            if p > 0 {
                fact *= p as f64;
            }
            let sign = if (p / 2) % 2 == 0 { 1.0 } else { -1.0 };
            if p % 2 == 1 {
                sign * 0.5f64.powi(p as i32) / fact
            } else {
                0.0
            }
        })
        .collect();
    let k2 = mul(&s, &s);
    let (mut period, mut power, mut c) = (vec![0.0; len], vec![0.0; len], 1.0);
    power[0] = 1.0;
    for m in 0..=n / 2 {
        if m > 0 {
            // ((2m)!/(2^{2m} m!²)) = Π (2j − 1)/(2j)
            c *= (2.0 * m as f64 - 1.0) / (2.0 * m as f64);
        }
        for (t, p) in period.iter_mut().zip(&power) {
            *t += c * c * p;
        }
        power = mul(&power, &k2);
    }
    reciprocal(&period)
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1e-6),
        "{what}: {got} against {want}"
    );
}

#[test]
fn pendulum_frequency_is_the_exact_period_series_in_both_conventions() {
    // theta = q/mu: with x = A/mu the frequency is sum_k w_k x^k
    let n = 8;
    let exact = pendulum_frequency_series(n);
    assert!((exact[2] + 1.0 / 16.0).abs() < 1e-15 && (exact[4] - 1.0 / 3072.0).abs() < 1e-15);
    let at = env(&[("A", 1.0), ("mu", 1.0)]);
    // q(0) = A: the coefficients are those of omega(theta_0)
    let initial = lindstedt(
        "derivations/simple_pendulum.toml",
        n,
        &["--convention", "initial"],
    );
    assert_eq!(initial["amplitude"]["convention"], "initial");
    for (k, w) in frequency_terms(&initial, &at).iter().enumerate() {
        close(*w, exact[k], &format!("initial, omega_{k}"));
    }
    let (q0, dq0) = coordinate_at(&initial, 0, 0.0, &env(&[("A", 0.7), ("mu", 1.0)]));
    assert!((q0 - 0.7).abs() < 1e-15 && dq0.abs() < 1e-15, "{q0} {dq0}");
    // A the first harmonic: theta_0 = q(0)/mu = sum_k s_k x^(k+1), and
    // omega(A) = omega_exact(theta_0(x)) as series in x
    let first = lindstedt("derivations/simple_pendulum.toml", n, &[]);
    assert_eq!(first["amplitude"]["convention"], "first_harmonic");
    let mut theta0 = vec![0.0; n + 1];
    for o in first["solutions"][0]["orders"].as_array().unwrap() {
        let k = o["order"].as_u64().unwrap() as usize;
        let at_zero: f64 = o["harmonics"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|h| h["kind"] == "cos")
            .map(|h| value(&h["coefficient"], &at))
            .sum();
        if k < n {
            theta0[k + 1] = at_zero;
        }
        // no cos(theta) beyond order 0: that is what A is
        let first_harmonic = o["harmonics"]
            .as_array()
            .unwrap()
            .iter()
            .any(|h| h["kind"] == "cos" && h["n"] == 1);
        assert_eq!(first_harmonic, k == 0, "order {k}");
    }
    let want = compose(&exact, &theta0);
    for (k, w) in frequency_terms(&first, &at).iter().enumerate() {
        close(*w, want[k], &format!("first harmonic, omega_{k}"));
    }
    // the two conventions differ from order 4 on (-1/16 at order 2 in both)
    assert!(
        (want[4] - exact[4]).abs() > 1e-4,
        "{} {}",
        want[4],
        exact[4]
    );
}

/// K(m) by the arithmetic–geometric mean.
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    for _ in 0..40 {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

#[test]
fn duffing_frequency_is_the_elliptic_series_and_its_error_falls_as_the_next_order() {
    // x'' + x + b x^3 = 0, x(0) = X: omega = pi sqrt(1 + b X^2)/(2 K(m)),
    // m = b X^2/(2 (1 + b X^2)); x = q/mu, so X = A/mu (mu = 1 here)
    let exact = |b: f64, x: f64| {
        let w2 = 1.0 + b * x * x;
        std::f64::consts::PI * w2.sqrt() / (2.0 * elliptic_k(b * x * x / (2.0 * w2)))
    };
    // the exact frequency as a series in e = b X^2: K(m) = (pi/2) sum_n
    // c_n^2 m^n, c_n = (2n)!/(2^(2n) n!^2), m = e/(2 (1 + e)), so
    // omega = sqrt(1 + e) / sum_n c_n^2 m^n; through e^4 = order 8 in 1/mu
    let len = 5;
    let mut m = vec![0.0; len]; // e/(2(1 + e)) = sum_k (-1)^(k+1) e^k / 2
    for (k, c) in m.iter_mut().enumerate().skip(1) {
        *c = if k % 2 == 1 { 0.5 } else { -0.5 };
    }
    let (mut k_series, mut power, mut c) = (vec![0.0; len], vec![0.0; len], 1.0);
    power[0] = 1.0;
    for j in 0..len {
        if j > 0 {
            c *= (2.0 * j as f64 - 1.0) / (2.0 * j as f64);
        }
        for (t, p) in k_series.iter_mut().zip(&power) {
            *t += c * c * p;
        }
        power = mul(&power, &m);
    }
    let mut root = vec![0.0; len]; // sqrt(1 + e) = sum binom(1/2, k) e^k
    let mut b = 1.0;
    for (k, r) in root.iter_mut().enumerate() {
        *r = b;
        b *= (0.5 - k as f64) / (k as f64 + 1.0);
    }
    let exact_series = mul(&root, &reciprocal(&k_series));
    let doc = lindstedt(
        "tests/models/duffing_scaled.toml",
        8,
        &["--convention", "initial"],
    );
    let at = env(&[("A", 1.0), ("b", 1.0)]);
    for (k, want) in exact_series.iter().enumerate() {
        let got = value(&doc["frequency"][2 * k]["expr"], &at);
        close(got, *want, &format!("omega_{}", 2 * k));
    }
    // q -> -q is a symmetry: no odd order
    for k in [1, 3, 5, 7] {
        assert_eq!(value(&doc["frequency"][k]["expr"], &at), 0.0, "omega_{k}");
    }
    for n in [2usize, 4, 6] {
        let doc = lindstedt(
            "tests/models/duffing_scaled.toml",
            n,
            &["--convention", "initial"],
        );
        // the textbook's first correction, omega_2 = 3 b A^2/8
        let w2 = value(
            &doc["frequency"][2]["expr"],
            &env(&[("A", 1.0), ("b", 2.0)]),
        );
        close(w2, 0.75, "omega_2 at b = 2");
        let err = |x: f64| {
            let at = env(&[("A", x), ("b", 1.0), ("mu", 1.0)]);
            (frequency(&doc, &at) - exact(1.0, x)).abs()
        };
        // the first omitted term is of order x^(N+2)
        let slope = (err(0.2) / err(0.1)).log2();
        assert!(
            (slope - (n + 2) as f64).abs() < 0.3,
            "order {n}: error {:e} at 0.1, slope {slope}",
            err(0.1)
        );
    }
}

#[test]
fn van_der_pol_cycle_agrees_with_the_numerical_orbit() {
    // q'' + q = (1 - q^2) q'/mu: eps = 1/mu in van_der_pol.toml
    let numerical = |eps: f64| {
        let v = json_document(&[
            "stability",
            "derivations/van_der_pol.toml",
            "--set",
            &format!("eps={eps}"),
            "--initial",
            "2,0",
            "--format",
            "json",
        ]);
        let x0 = v["initial_state"][0].as_f64().unwrap().abs();
        (v["period"].as_f64().unwrap(), x0)
    };
    // the first omitted term of omega, published: 17/3072 after order 2,
    // 35/884736 after order 4 (Andersen and Geer, SIAM J. Appl. Math. 42, 1982)
    for (n, next, eps) in [
        (2usize, 17.0 / 3072.0, [0.2, 0.3]),
        (4, 35.0 / 884736.0, [0.15, 0.2]),
    ] {
        let doc = lindstedt("derivations/van_der_pol_weak.toml", n, &[]);
        let cycle = &doc["amplitude"]["limit_cycle"];
        assert_eq!(cycle["order"], 1);
        // the solvability condition's root, and the published frequency
        // 1 - eps^2/16 + 17 eps^4/3072 + ...
        let at = env(&[("mu", 1.0)]);
        close(value(&cycle["amplitude"][0]["expr"], &at), 2.0, "A_0");
        let w = frequency_terms(&doc, &at);
        close(w[2], -1.0 / 16.0, "omega_2");
        if n >= 4 {
            close(w[4], 17.0 / 3072.0, "omega_4");
        }
        for e in eps {
            let (period, x0) = numerical(e);
            let at = env(&[("mu", 1.0 / e)]);
            let t = std::f64::consts::TAU / frequency(&doc, &at);
            // (T_series - T)/T = (omega - omega_series)/omega ~ next eps^(N+2)
            let predicted = next * e.powi(n as i32 + 2);
            let relative = (t - period) / period;
            assert!(
                (relative / predicted - 1.0).abs() < 0.2,
                "order {n}, eps {e}: period error {relative:e}, the next term {predicted:e}"
            );
            // the amplitude of x: the largest q over a fine grid of theta
            let max = (0..20000)
                .map(|j| coordinate_at(&doc, 0, j as f64 * std::f64::consts::TAU / 2e4, &at).0)
                .fold(f64::MIN, f64::max);
            assert!(
                (max - x0).abs() < 0.1 * e.powi(n as i32 + 1),
                "order {n}, eps {e}: amplitude {max} against {x0}"
            );
        }
    }
}

#[test]
fn slaved_coordinate_follows_the_hand_solution_and_the_numerical_orbit() {
    let model = "tests/models/slaved_pair.toml";
    let doc = lindstedt(model, 4, &["--convention", "initial"]);
    // by hand: r_1 = -c A^2/2 (1/W + cos(2 theta)/(W - 4)), and q's order 2
    // secular term gives omega_2 = -c^2 A^2 (3W - 8)/(4 W (W - 4))
    for (w, c, a) in [(2.5, 1.0, 1.0), (7.0, -0.3, 0.6), (0.4, 2.0, 1.5)] {
        let at = env(&[("W", w), ("c", c), ("A", a), ("mu", 1.0)]);
        let want = -c * c * a * a * (3.0 * w - 8.0) / (4.0 * w * (w - 4.0));
        close(value(&doc["frequency"][2]["expr"], &at), want, "omega_2");
        let r1 = &doc["solutions"][1]["orders"][1]["harmonics"];
        let get = |n: u64| {
            r1.as_array()
                .unwrap()
                .iter()
                .find(|h| h["n"] == n && h["kind"] == "cos")
                .map(|h| value(&h["coefficient"], &at))
                .unwrap()
        };
        close(get(0), -c * a * a / (2.0 * w), "r_1 mean");
        close(get(2), -c * a * a / (2.0 * (w - 4.0)), "r_1 cos(2 theta)");
    }
    let denominators: Vec<&str> = doc["resonances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["denominator"].as_str().unwrap())
        .collect();
    // r is forced at the even harmonics 0, 2, 4 through order 4
    assert_eq!(denominators, ["W", "W - 4", "W - 16"]);
    // the numerically found orbit of the family with q(0) = 1: its period
    // and r(0); the error of order 4 falls as mu^-6
    let mut period_errors = Vec::new();
    for mu in [5.0, 10.0] {
        let v = json_document(&[
            "stability",
            model,
            "--set",
            &format!("W=2.5,c=1,mu={mu}"),
            "--amplitude",
            "q=1",
            "--format",
            "json",
        ]);
        let at = env(&[("W", 2.5), ("c", 1.0), ("A", 1.0), ("mu", mu)]);
        let t = std::f64::consts::TAU / frequency(&doc, &at);
        period_errors.push((t - v["period"].as_f64().unwrap()).abs());
        let r0 = coordinate_at(&doc, 1, 0.0, &at).0;
        let r0_orbit = v["initial_state"][1].as_f64().unwrap();
        assert!(
            (r0 - r0_orbit).abs() < 10.0 * mu.powi(-5),
            "mu {mu}: r(0) {r0} against {r0_orbit}"
        );
    }
    let slope = (period_errors[0] / period_errors[1]).log2();
    assert!(
        (slope - 6.0).abs() < 0.5,
        "{period_errors:?}: slope {slope}"
    );
}

#[test]
fn exported_rust_module_evaluates_the_frequency_and_the_solution() {
    let tmp = tempfile::tempdir().unwrap();
    let rs = tmp.path().join("free.rs");
    let o = pendula(&[
        "solve",
        "tests/models/slaved_pair.toml",
        "--lindstedt",
        "q:A",
        "--order",
        "3",
        "--format",
        "rust",
        "--out",
        rs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc = lindstedt("tests/models/slaved_pair.toml", 3, &[]);
    let bin = super::compiled::compile(
        tmp.path(),
        "mod free;\nfn main() {\n    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();\n    let (mut w, mut s) = ([0.0; 1], [0.0; 4]);\n    free::frequency(0.0, &a[1..], &mut w);\n    free::solution(a[0], &a[1..], &mut s);\n    assert_eq!(free::PARAMS, &[\"W\", \"c\", \"mu\", \"A\"]);\n    println!(\"{:e} {:e} {:e} {:e} {:e}\", w[0], s[0], s[1], s[2], s[3]);\n}\n",
    );
    let at = env(&[("W", 2.5), ("c", 0.8), ("mu", 4.0), ("A", 1.3)]);
    for theta in [0.0, 0.7, 2.9] {
        let args: Vec<String> = [theta, 2.5, 0.8, 4.0, 1.3]
            .iter()
            .map(f64::to_string)
            .collect();
        let got = super::compiled::run_values(&bin, &args, 5);
        let omega = frequency(&doc, &at);
        let (q, dq) = coordinate_at(&doc, 0, theta, &at);
        let (r, dr) = coordinate_at(&doc, 1, theta, &at);
        // the state's derivatives are in tau: omega d/dtheta
        for (g, w) in got.iter().zip([omega, q, r, omega * dq, omega * dr]) {
            assert!(
                (g - w).abs() <= 1e-13 * w.abs().max(1.0),
                "theta {theta}: {got:?}"
            );
        }
    }
}

#[test]
fn latex_of_a_free_oscillation_compiles_within_the_page_and_names_the_amplitude() {
    let tmp = tempfile::tempdir().unwrap();
    let tex = tmp.path().join("free.tex");
    let o = pendula(&[
        "solve",
        "derivations/van_der_pol_weak.toml",
        "--lindstedt",
        "q:A",
        "--order",
        "3",
        "--format",
        "latex",
        "--out",
        tex.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let body = std::fs::read_to_string(&tex).unwrap();
    assert!(
        body.contains("limit cycle") && body.contains("\\omega_{2} &= -\\frac{1}{16}"),
        "{body}"
    );
    let log = super::compiled::pdflatex(tmp.path(), &body);
    let widest = super::compiled::widest_overfull(&log);
    assert!(widest <= 10.0, "a row {widest} pt past the margin:\n{log}");
    // the check reads pdflatex's overfull boxes: a row planted 3 cm too
    // long is caught
    let planted = format!("{body}\\[\\hbox to \\dimexpr\\textwidth+3cm\\relax{{x\\hfil}}\\]\n");
    let log = super::compiled::pdflatex(tmp.path(), &planted);
    assert!(super::compiled::widest_overfull(&log) > 80.0, "{log}");
}

/// A model without `[scaling]` (the bundled `van_der_pol.toml`, ε as it
/// is) cannot be solved by Lindstedt–Poincaré: the error names the scaling
/// to add and the bundled scaled model, and hints only at commands this
/// model takes: `stability --initial` finds its limit cycle (a period near
/// 2π at ε = 0.1, the cycle of amplitude near 2), and the bundled scaled
/// model solves.
#[test]
fn lindstedt_without_a_scaling_says_what_to_add_and_hints_at_commands_that_run() {
    let o = pendula(&[
        "solve",
        "derivations/van_der_pol.toml",
        "--lindstedt",
        "x:A",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let line = stderr.lines().find(|l| l.starts_with("pendula: ")).unwrap();
    assert!(line.contains(r#"substitute = { eps = "1/mu" }"#), "{line}");
    assert!(line.contains("derivations/van_der_pol_weak.toml"), "{line}");
    assert!(
        !line.contains("--amplitude"),
        "hints at a command the model refuses: {line}"
    );
    assert!(line.contains("`stability --initial a,b,...`"), "{line}");
    // the hinted command runs on this model
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cycle.json");
    let run = pendula(&[
        "stability",
        "derivations/van_der_pol.toml",
        "--set",
        "eps=0.1",
        "--initial",
        "2,0",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let period = doc["period"].as_f64().unwrap_or_else(|| panic!("{doc}"));
    // T = 2π (1 + ε²/16 + O(ε⁴)) for van der Pol's cycle
    let expected = std::f64::consts::TAU * (1.0 + 0.01 / 16.0);
    assert!(
        (period - expected).abs() < 1e-4,
        "{period} against {expected}"
    );
    // and the bundled scaled model solves
    let doc = lindstedt("derivations/van_der_pol_weak.toml", 2, &[]);
    assert!(
        doc["frequency"].is_array() || doc["frequency"].is_object(),
        "{doc}"
    );
}
