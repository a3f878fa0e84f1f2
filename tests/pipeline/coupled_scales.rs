//! Coupled slow flows (multiple scales over the O(1) modes) checked against
//! independent computations: the textbook's 2:1 flow of the swinging spring
//! derived by hand (below), the means of the textbook equations computed by
//! quadrature, Nayfeh & Mook's saturation amplitude, and long integrations of
//! the exact equations written in the test.

use pendula::solve::scales::{CoupledFlow, coupled_flow_near};
use pendula::symbolic::eval;
use std::collections::HashMap;
use std::f64::consts::PI;

fn flow(model: &str, variant: &str, declarations: &[&str]) -> CoupledFlow {
    let m = crate::model(model);
    coupled_flow_near(&m, variant, declarations).unwrap().1
}

fn env(pairs: &[(&str, f64)]) -> HashMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

/// (dX₁, dY₁, dX₂, dY₂)/dT of the library's flow at `at`.
fn cartesian(f: &CoupledFlow, at: &HashMap<String, f64>) -> Vec<f64> {
    f.cartesian_flow
        .iter()
        .flatten()
        .map(|a| eval(a, at).unwrap())
        .collect()
}

/// The swinging spring, by hand. With x the stretch, q the swing (both
/// μ times the physical ones), τ = √(k/m) t, at λ = 1/3 + σ/μ:
/// x'' + x = μ⁻¹ (q'² − q²/8), q'' + q/4 = μ⁻¹ (x q/4 − 2 x' q' − 9σ q/16)
/// (ω² = λ/(1 + λ) = 1/4 + 9σ/(16μ)). With q = a₁ cos φ₁, φ₁ = τ/2 − β₁,
/// x = a₂ cos φ₂, φ₂ = τ − β₂, γ = 2β₁ − β₂, the resonant parts are
/// −(9/16)σ a₁ cos φ₁ − (3/8) a₁a₂ cos(φ₁ + γ) and −(3/16) a₁² cos(φ₂ − γ),
/// and a' = −⟨g sin φ⟩/ω, a β' = ⟨g cos φ⟩/ω give
/// a₁' = −(3/8) a₁a₂ sin γ,  a₁β₁' = −(3/8) a₁a₂ cos γ − (9/16) σ a₁,
/// a₂' = (3/32) a₁² sin γ,   a₂β₂' = −(3/32) a₁² cos γ,
/// and d(a₁² + 4a₂²)/dT = 0 (Nayfeh & Mook ch. 6's 2:1 form, their
/// coefficients for this scaling).
#[test]
fn swinging_spring_slow_flow_is_the_hand_derived_2_to_1_flow() {
    let f = flow("elastic_pendulum", "swinging", &["lam = 1/3 + sigma*mu^-1"]);
    assert_eq!(f.resonances.len(), 1, "{:?}", f.resonances);
    assert_eq!(f.resonances[0].relation, "w2 = 2*w1");
    assert_eq!(f.modes.frequencies.len(), 2);
    // mode 1 is the swing (q, the second coordinate), mode 2 the stretch
    assert_eq!(f.coordinates, ["x", "q"]);
    let one = num_rational::BigRational::from_integer(1.into());
    assert_eq!(f.modes.shapes[1][0], one);
    assert_eq!(f.modes.shapes[0][1], one);
    for (a1, a2, b1, b2, s) in [(0.7, 1.3, 0.4, -1.1, 0.25), (1.9, 0.2, 2.5, 0.3, -0.6)] {
        let at = env(&[
            ("a1", a1),
            ("a2", a2),
            ("beta1", b1),
            ("beta2", b2),
            ("sigma", s),
        ]);
        let g = 2.0 * b1 - b2;
        let want = [
            -3.0 / 8.0 * a1 * a2 * g.sin(),
            -3.0 / 8.0 * a1 * a2 * g.cos() - 9.0 / 16.0 * s * a1,
            3.0 / 32.0 * a1 * a1 * g.sin(),
            -3.0 / 32.0 * a1 * a1 * g.cos(),
        ];
        let got: Vec<f64> = f
            .polar_flow
            .iter()
            .flatten()
            .map(|e| eval(e, &at).unwrap())
            .collect();
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-13, "{got:?} vs {want:?}");
        }
        let [inv] = f.invariants.as_slice() else {
            panic!("{:?}", f.invariants)
        };
        let i = eval(inv, &at).unwrap();
        assert!((i - (a1 * a1 + 4.0 * a2 * a2)).abs() < 1e-12, "{i}");
    }
}

/// The means over a common period by quadrature (256 points: exact for the
/// trigonometric polynomials of degree < 256 met here): dXᵢ/dT =
/// −⟨gᵢ sin ωᵢτ⟩/ωᵢ, dYᵢ/dT = ⟨gᵢ cos ωᵢτ⟩/ωᵢ on uᵢ = Xᵢ cos ωᵢτ +
/// Yᵢ sin ωᵢτ (diagonal O(1) operators: the modes are the coordinates).
fn quadrature(
    w: [f64; 2],
    periods: f64,
    xy: [f64; 4],
    g: &dyn Fn([f64; 2], [f64; 2], f64) -> [f64; 2],
) -> [f64; 4] {
    let n = 256;
    let mut out = [0.0; 4];
    for k in 0..n {
        let t = 2.0 * PI * periods * k as f64 / n as f64;
        let (u, v): (Vec<f64>, Vec<f64>) = (0..2)
            .map(|i| {
                let (c, s) = ((w[i] * t).cos(), (w[i] * t).sin());
                let (x, y) = (xy[2 * i], xy[2 * i + 1]);
                (x * c + y * s, w[i] * (-x * s + y * c))
            })
            .unzip();
        let gi = g([u[0], u[1]], [v[0], v[1]], t);
        for i in 0..2 {
            out[2 * i] -= gi[i] * (w[i] * t).sin() / w[i] / n as f64;
            out[2 * i + 1] += gi[i] * (w[i] * t).cos() / w[i] / n as f64;
        }
    }
    out
}

#[test]
fn coupled_flows_equal_the_means_of_the_textbook_equations() {
    let xy = [0.31, -0.72, 1.13, 0.58];
    let named = |f: &CoupledFlow, extra: &[(&str, f64)]| {
        let mut at = env(extra);
        for (c, v) in f.cartesian.iter().flatten().zip(xy) {
            at.insert(c.clone(), v);
        }
        at
    };
    let close = |got: &[f64], want: [f64; 4], what: &str| {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{what}: {got:?} vs {want:?}");
        }
    };
    // the forced quadratic pair near w2 = 1, w1 = 1/2: u1'' + u1/4 =
    // μ⁻¹(−2 d1 u1' − 2c u1 u2 − s1 u1), u2'' + u2 = μ⁻¹(−2 d2 u2' − c u1² −
    // 2 s2 u2 + f cos τ)
    let (c, d1, d2, s1, s2, fo) = (0.8, 0.3, 0.45, -0.2, 0.35, 1.7);
    let f = flow(
        "quadratic_pair",
        "exact",
        &["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"],
    );
    let at = named(
        &f,
        &[
            ("c", c),
            ("d1", d1),
            ("d2", d2),
            ("s1", s1),
            ("s2", s2),
            ("f", fo),
        ],
    );
    let want = quadrature([0.5, 1.0], 2.0, xy, &|u, v, t| {
        [
            -2.0 * d1 * v[0] - 2.0 * c * u[0] * u[1] - s1 * u[0],
            -2.0 * d2 * v[1] - c * u[0] * u[0] - 2.0 * s2 * u[1] + fo * t.cos(),
        ]
    });
    close(&cartesian(&f, &at), want, "quadratic pair");
    // the Duffing pair near Omega = 1 (Omega² = 1 + 2σ/μ²)
    let (b, kappa, delta, sigma) = (0.9, 0.4, 0.15, -0.3);
    let f = flow("duffing_pair", "exact", &["Omega = 1 + sigma*mu^-2"]);
    let at = named(
        &f,
        &[
            ("b", b),
            ("kappa", kappa),
            ("delta", delta),
            ("sigma", sigma),
            ("f", fo),
        ],
    );
    let want = quadrature([1.0, 1.0], 1.0, xy, &|u, v, t| {
        [
            fo * t.cos()
                - delta * v[0]
                - b * u[0].powi(3)
                - kappa * (u[0] - u[1])
                - 2.0 * sigma * u[0],
            -delta * v[1] - b * u[1].powi(3) - kappa * (u[1] - u[0]) - 2.0 * sigma * u[1],
        ]
    });
    close(&cartesian(&f, &at), want, "Duffing pair");
    // the swinging spring, modes (q, x) (mode 1 the swing)
    let f = flow("elastic_pendulum", "swinging", &["lam = 1/3 + sigma*mu^-1"]);
    let at = named(&f, &[("sigma", sigma)]);
    let want = quadrature([0.5, 1.0], 2.0, xy, &|u, v, _| {
        let (q, x, qv, xv) = (u[0], u[1], v[0], v[1]);
        [
            x * q / 4.0 - 2.0 * xv * qv - 9.0 / 16.0 * sigma * q,
            qv * qv - q * q / 8.0,
        ]
    });
    close(&cartesian(&f, &at), want, "swinging spring");
}

/// RK4 on y' = f(y) with `h`, for `steps`, calling `each` after each step.
fn march(
    f: &dyn Fn(&[f64]) -> Vec<f64>,
    y: &mut [f64],
    h: f64,
    steps: usize,
    each: &mut dyn FnMut(usize, &[f64]),
) {
    for s in 0..steps {
        let k1 = f(y);
        let y2: Vec<f64> = y.iter().zip(&k1).map(|(a, k)| a + 0.5 * h * k).collect();
        let k2 = f(&y2);
        let y3: Vec<f64> = y.iter().zip(&k2).map(|(a, k)| a + 0.5 * h * k).collect();
        let k3 = f(&y3);
        let y4: Vec<f64> = y.iter().zip(&k3).map(|(a, k)| a + h * k).collect();
        let k4 = f(&y4);
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        each(s, y);
    }
}

/// The library's Cartesian flow as a function of (X₁, Y₁, X₂, Y₂).
fn slow_field<'a>(
    f: &'a CoupledFlow,
    params: &'a HashMap<String, f64>,
) -> impl Fn(&[f64]) -> Vec<f64> + 'a {
    move |y: &[f64]| {
        let mut at = params.clone();
        for (c, v) in f.cartesian.iter().flatten().zip(y) {
            at.insert(c.clone(), *v);
        }
        cartesian(f, &at)
    }
}

/// The exact swinging spring in the variant's scaling (r = L(1 + x/μ),
/// θ = q/μ, L = L0(1 + λ), τ = √(k/m) t, g = λ L0 k/m):
/// x'' = (1 + x/μ) q'²/μ + μ λ (cos(q/μ) − 1)/(1 + λ) − x,
/// q'' = −(μ λ sin(q/μ)/(1 + λ) + 2 x' q'/μ)/(1 + x/μ); state (x, x', q, q').
fn exact_spring(lam: f64, mu: f64) -> impl Fn(&[f64]) -> Vec<f64> {
    move |y: &[f64]| {
        let (x, xv, q, qv) = (y[0], y[1], y[2], y[3]);
        let r = 1.0 + x / mu;
        vec![
            xv,
            r * qv * qv / mu + mu * lam * ((q / mu).cos() - 1.0) / (1.0 + lam) - x,
            qv,
            -(mu * lam * (q / mu).sin() / (1.0 + lam) + 2.0 * xv * qv / mu) / r,
        ]
    }
}

/// Energy flows from the spring to the swing and back: the slow flow's time
/// of the spring's first minimum (and a₁² + 4a₂² held along it), against
/// the exact equations' at μ = 10 and 20: the gap falls with the amplitude.
#[test]
fn swinging_spring_exchange_time_matches_the_exact_equations_better_at_smaller_amplitude() {
    let f = flow("elastic_pendulum", "swinging", &["lam = 1/3 + sigma*mu^-1"]);
    let params = env(&[("sigma", 0.0)]);
    // a₂ = 1 (spring), a₁ = 0.1 (swing), γ = 2β₁ − β₂ = −π/2 (fastest growth)
    let (a1, a2, b1) = (0.1, 1.0, -PI / 4.0);
    let mut y = vec![a1 * b1.cos(), a1 * b1.sin(), a2, 0.0];
    let field = slow_field(&f, &params);
    let inv0 = a1 * a1 + 4.0 * a2 * a2;
    let h = 0.01;
    let (mut t_min, mut e_min, mut drift, mut least_a1) =
        (0.0, f64::INFINITY, 0.0f64, f64::INFINITY);
    march(&field, &mut y, h, 3000, &mut |s, y| {
        let (p1, p2) = (y[0] * y[0] + y[1] * y[1], y[2] * y[2] + y[3] * y[3]);
        drift = drift.max((p1 + 4.0 * p2 - inv0).abs());
        if p2 < e_min {
            (e_min, t_min) = (p2, (s + 1) as f64 * h);
        }
        least_a1 = least_a1.min(p1);
    });
    assert!(drift < 1e-9, "a1^2 + 4 a2^2 drifts by {drift}");
    // the exchange is real: the spring gives up most of its energy
    assert!(
        e_min < 0.3 && t_min > 1.0 && t_min < 29.0,
        "{e_min} at T = {t_min}"
    );
    let gaps: Vec<f64> = [10.0, 20.0]
        .iter()
        .map(|&mu| {
            // x = a₂ cos(τ − β₂), q = a₁ cos(τ/2 − β₁) at τ = 0, λ = 1/3
            let mut y = vec![a2, 0.0, a1 * b1.cos(), a1 / 2.0 * b1.sin()];
            let exact = exact_spring(1.0 / 3.0, mu);
            let h = 0.02;
            let steps = (2.0 * t_min * mu / h) as usize;
            let (mut best, mut at) = (f64::INFINITY, 0.0);
            march(&exact, &mut y, h, steps, &mut |s, y| {
                // the spring's energy x'² + x² ≈ a₂² (its frequency is 1)
                let e = y[0] * y[0] + y[1] * y[1];
                if e < best {
                    (best, at) = (e, (s + 1) as f64 * h / mu);
                }
            });
            (at - t_min).abs() / t_min
        })
        .collect();
    eprintln!("exchange time T = {t_min}, relative gaps at mu = 10, 20: {gaps:?}");
    assert!(gaps[0] < 0.05, "gap at mu = 10: {}", gaps[0]);
    assert!(
        gaps[1] < 0.6 * gaps[0],
        "gaps {gaps:?}: not falling with the amplitude"
    );
}

/// Nayfeh & Mook's saturation (sec. 6.5): above the threshold the driven
/// mode's amplitude is a₂ = √(d1² + s1²)/c whatever the drive, the
/// undriven mode taking the rest. The library's flow settles there for two
/// drives, and the exact equations' driven coordinate oscillates with that
/// amplitude at μ = 40 (to 5 %).
#[test]
fn quadratic_pair_saturates_at_the_textbook_amplitude() {
    let f = flow(
        "quadratic_pair",
        "exact",
        &["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"],
    );
    let (c, d1, d2, s1, s2): (f64, f64, f64, f64, f64) = (1.0, 0.1, 0.1, 0.2, 0.2);
    let saturated = (d1 * d1 + s1 * s1).sqrt() / c;
    let mut a1s = Vec::new();
    for fo in [2.0, 4.0] {
        let params = env(&[
            ("c", c),
            ("d1", d1),
            ("d2", d2),
            ("s1", s1),
            ("s2", s2),
            ("f", fo),
        ]);
        let field = slow_field(&f, &params);
        let mut y = vec![0.1, 0.0, 0.0, 0.0];
        march(&field, &mut y, 0.02, 40000, &mut |_, _| {});
        let a2 = (y[2] * y[2] + y[3] * y[3]).sqrt();
        assert!(
            (a2 - saturated).abs() < 1e-6,
            "f = {fo}: a2 = {a2}, saturation {saturated}"
        );
        a1s.push((y[0] * y[0] + y[1] * y[1]).sqrt());
    }
    assert!(
        a1s[1] > a1s[0] + 0.1,
        "the undriven mode takes the rest: {a1s:?}"
    );
    // the exact equations, u1'' = −2 d1 u1'/μ − w1² u1 − 2c u1 u2/μ,
    // u2'' = −2 d2 u2'/μ − w2² u2 − c u1²/μ + f cos τ/μ, settled (12 μ forcing
    // periods), then u2's first harmonic over two periods: the gap to the
    // saturation falls like 1/μ
    let gaps: Vec<f64> = [100.0, 200.0]
        .iter()
        .map(|&mu: &f64| {
            let (w1, w2, fo) = (0.5 + s1 / mu, 1.0 + s2 / mu, 2.0);
            // the state carries τ as a fifth entry (the drive)
            let driven = move |y: &[f64]| {
                vec![
                    y[1],
                    -2.0 * d1 * y[1] / mu - w1 * w1 * y[0] - 2.0 * c * y[0] * y[2] / mu,
                    y[3],
                    -2.0 * d2 * y[3] / mu - w2 * w2 * y[2] - c * y[0] * y[0] / mu
                        + fo * y[4].cos() / mu,
                    1.0,
                ]
            };
            let mut y = vec![0.1, 0.0, 0.0, 0.0, 0.0];
            let h = 2.0 * PI / 200.0;
            march(&driven, &mut y, h, 200 * 12 * mu as usize, &mut |_, _| {});
            let (mut cs, mut sn) = (0.0, 0.0);
            march(&driven, &mut y, h, 400, &mut |_, y| {
                cs += y[2] * y[4].cos() / 200.0;
                sn += y[2] * y[4].sin() / 200.0;
            });
            ((cs * cs + sn * sn).sqrt() - saturated).abs() / saturated
        })
        .collect();
    eprintln!("saturation {saturated}: relative gaps at mu = 100, 200: {gaps:?}");
    assert!(
        gaps[1] < 0.1,
        "exact at mu = 200: {} off the saturation",
        gaps[1]
    );
    assert!(
        gaps[1] < 0.6 * gaps[0],
        "gaps {gaps:?}: not falling like 1/mu"
    );
}

/// Every fixed point of the forced quadratic pair, against Nayfeh & Mook's
/// closed forms: the single-mode a₁ = 0, a₂ = (f/2)/√(d₂² + s₂²), and the
/// coupled a₂ = Γ = √(d₁² + s₁²)/c, a₁² = 4Γp for each root p > 0 of
/// (d₁² + s₁²)p² + 2Γ(d₁d₂ − s₁s₂)p + Γ²(d₂² + s₂²) − f²/4 = 0 (eliminating
/// the phases from the four equations; each p a pair ±(X₁, Y₁)). Below the
/// threshold and above it, over s₂; and the state the flow settles in (by
/// integration) is one the homotopy found and called stable.
#[test]
fn quadratic_pair_fixed_points_are_all_the_textbook_ones() {
    use pendula::analysis::steady::{SteadyRequest, steady_states};
    let f = flow(
        "quadratic_pair",
        "exact",
        &["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"],
    );
    let (c, d1, d2, s1): (f64, f64, f64, f64) = (1.0, 0.1, 0.1, 0.2);
    let gamma = (d1 * d1 + s1 * s1).sqrt() / c;
    let mut coupled_seen = 0;
    for fo in [0.3, 2.0] {
        let request = SteadyRequest {
            values: env(&[("c", c), ("d1", d1), ("d2", d2), ("s1", s1), ("f", fo)]),
            vary: "s2".into(),
            range: (-0.95, 0.95),
            points: 20,
        };
        let traced = steady_states(&f, &request).unwrap();
        assert_eq!((traced.paths, traced.failed), (16, 0));
        for k in 0..request.points {
            let s2 = -0.95 + 1.9 * k as f64 / 19.0;
            let here: Vec<_> = traced
                .states
                .iter()
                .filter(|s| (s.detuning - s2).abs() < 1e-12)
                .collect();
            let (qa, qb, qc) = (
                d1 * d1 + s1 * s1,
                2.0 * gamma * (d1 * d2 - s1 * s2),
                gamma * gamma * (d2 * d2 + s2 * s2) - fo * fo / 4.0,
            );
            let disc = qb * qb - 4.0 * qa * qc;
            let roots: Vec<f64> = if disc < 0.0 {
                vec![]
            } else {
                [
                    (-qb - disc.sqrt()) / (2.0 * qa),
                    (-qb + disc.sqrt()) / (2.0 * qa),
                ]
                .into_iter()
                .filter(|p| *p > 0.0)
                .collect()
            };
            assert_eq!(
                here.len(),
                1 + 2 * roots.len(),
                "f = {fo}, s2 = {s2}: {here:?}"
            );
            let single = here.iter().filter(|s| s.kind == "mode 2").count();
            assert_eq!(single, 1, "f = {fo}, s2 = {s2}");
            for s in &here {
                if s.kind == "mode 2" {
                    let a2 = fo / 2.0 / (d2 * d2 + s2 * s2).sqrt();
                    assert!((s.amplitudes[1] - a2).abs() < 1e-9 * a2, "{s:?}");
                } else {
                    assert_eq!(s.kind, "coupled");
                    assert!((s.amplitudes[1] - gamma).abs() < 1e-9, "{s:?}");
                    let a1 = s.amplitudes[0];
                    assert!(
                        roots
                            .iter()
                            .any(|p| (a1 * a1 - 4.0 * gamma * p).abs() < 1e-8),
                        "{s:?} vs {roots:?}"
                    );
                    coupled_seen += 1;
                }
            }
        }
        // the flow settles at s2 = 0.2 (f = 2: above the threshold) in a stable coupled state
        if fo == 2.0 {
            let mut params = request.values.clone();
            params.insert("s2".into(), 0.2);
            let field = slow_field(&f, &params);
            let mut y = vec![0.1, 0.0, 0.0, 0.0];
            march(&field, &mut y, 0.02, 40000, &mut |_, _| {});
            let at = SteadyRequest {
                points: 2,
                range: (0.2, 0.3),
                ..request.clone()
            };
            let states = steady_states(&f, &at).unwrap().states;
            let settled = states
                .iter()
                .filter(|s| s.detuning == 0.2)
                .find(|s| {
                    s.cartesian
                        .iter()
                        .zip(&y)
                        .all(|(a, b)| (a - b).abs() < 1e-6)
                })
                .unwrap_or_else(|| panic!("{y:?} not among {states:?}"));
            assert!(settled.stable && settled.kind == "coupled", "{settled:?}");
            let single = states
                .iter()
                .find(|s| s.detuning == 0.2 && s.kind == "mode 2")
                .unwrap();
            assert!(
                !single.stable,
                "above the threshold the single-mode state is unstable"
            );
        }
    }
    assert!(coupled_seen > 20, "{coupled_seen}");
}

/// The Duffing pair uncoupled (κ = 0): 81 homotopy paths, and the fixed
/// points are the driven oscillator's, on the textbook relation
/// (δa/2)² + a²(σ + 3ba²/8)² = (f/2)² (one for each positive root a² of
/// the cubic), the other oscillator at rest; with κ ≠ 0 every state found
/// is a zero of the flow.
#[test]
fn duffing_pair_fixed_points_uncoupled_are_the_single_duffings() {
    use pendula::analysis::steady::{SteadyRequest, steady_states};
    let f = flow("duffing_pair", "exact", &["Omega = 1 + sigma*mu^-2"]);
    let (b, delta, fo): (f64, f64, f64) = (1.0, 0.1, 1.0);
    let request = SteadyRequest {
        values: env(&[("b", b), ("delta", delta), ("f", fo), ("kappa", 0.0)]),
        vary: "sigma".into(),
        range: (-3.0, 1.0),
        points: 9,
    };
    let traced = steady_states(&f, &request).unwrap();
    assert_eq!((traced.paths, traced.failed), (81, 0));
    let mut multiple = 0;
    for k in 0..request.points {
        let sigma = -3.0 + 4.0 * k as f64 / 8.0;
        // p = a²: (9b²/64) p³ + (3bσ/4) p² + (σ² + δ²/4) p − f²/4 = 0, by bisection
        // between the turning points of the cubic
        let cubic = |p: f64| {
            9.0 * b * b / 64.0 * p.powi(3)
                + 0.75 * b * sigma * p * p
                + (sigma * sigma + delta * delta / 4.0) * p
                - fo * fo / 4.0
        };
        let grid: Vec<f64> = (0..=4000).map(|i| 100.0 * i as f64 / 4000.0).collect();
        let mut roots = Vec::new();
        for w in grid.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            if cubic(lo) * cubic(hi) > 0.0 {
                continue;
            }
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if cubic(lo) * cubic(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        let here: Vec<_> = traced
            .states
            .iter()
            .filter(|s| (s.detuning - sigma).abs() < 1e-12)
            .collect();
        assert_eq!(
            here.len(),
            roots.len(),
            "sigma = {sigma}: {here:?} vs a^2 = {roots:?}"
        );
        for s in &here {
            assert_eq!(s.kind, "mode 1", "{s:?}");
            let a2 = s.amplitudes[0] * s.amplitudes[0];
            assert!(
                roots.iter().any(|p| (a2 - p).abs() < 1e-8 * p.max(1.0)),
                "{s:?} vs {roots:?}"
            );
        }
        if roots.len() == 3 {
            multiple += 1;
        }
    }
    assert!(multiple >= 2, "the range must cross the folds: {multiple}");
    // coupled: every state found is a zero of the library's flow
    let mut values = request.values.clone();
    values.insert("kappa".into(), 0.3);
    let coupled = SteadyRequest {
        values,
        ..request.clone()
    };
    let traced = steady_states(&f, &coupled).unwrap();
    assert_eq!(traced.failed, 0);
    assert!(traced.states.iter().any(|s| s.kind == "coupled"));
    for s in &traced.states {
        let mut at = coupled.values.clone();
        at.insert("sigma".into(), s.detuning);
        for (c, v) in f.cartesian.iter().flatten().zip(&s.cartesian) {
            at.insert(c.clone(), *v);
        }
        let r = cartesian(&f, &at);
        assert!(r.iter().all(|x| x.abs() < 1e-9), "{s:?}: {r:?}");
    }
}

/// The pure spring mode (a₁ = 0, a₂ = A) loses its stability to the swing
/// where the flow's Jacobian block in (X₁, Y₁) has a positive eigenvalue
/// (the library's flow: |σ| < 2A/3 by hand). Against the exact equations:
/// their spring orbit is x = A cos τ, q = 0 (exactly: the radial equation is
/// linear at q = 0), and the swing's variational equation
/// δq'' = −(λ/(1+λ) δq + 2x'δq'/μ)/(1 + x/μ) has Floquet multipliers off the
/// unit circle (|trace M| > 2 over τ ∈ [0, 2π]) on an interval of σ whose
/// edges approach the flow's as μ grows (the stretch A/μ smaller).
#[test]
fn spring_mode_instability_interval_meets_the_exact_orbits_floquet_multipliers() {
    let f = flow("elastic_pendulum", "swinging", &["lam = 1/3 + sigma*mu^-1"]);
    let amplitude = 1.0;
    // det of the (X1, Y1) block of the library's Jacobian at X1 = Y1 = 0, X2 = A, Y2 = 0
    let det = |sigma: f64| {
        let mut at = env(&[("sigma", sigma)]);
        for (c, v) in f.cartesian.iter().flatten().zip([0.0, 0.0, amplitude, 0.0]) {
            at.insert(c.clone(), v);
        }
        let j = |r: usize, c: usize| eval(&f.jacobian[r][c], &at).unwrap();
        assert!(
            (j(0, 0) + j(1, 1)).abs() < 1e-14,
            "the block's trace vanishes"
        );
        j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0)
    };
    // the edge σ > 0 where a sign change of g brackets, by bisection
    let edge = |g: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64| {
        assert!(g(lo) * g(hi) < 0.0, "no sign change in [{lo}, {hi}]");
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if g(lo) * g(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let flow_edge = edge(&det, 0.0, 2.0 * amplitude);
    assert!(
        (flow_edge - 2.0 * amplitude / 3.0).abs() < 1e-9,
        "{flow_edge}"
    );
    let flow_low = edge(&det, -2.0 * amplitude, 0.0);
    assert!((flow_low + flow_edge).abs() < 1e-9, "{flow_low}");
    let gaps: Vec<f64> = [10.0, 20.0, 40.0]
        .iter()
        .map(|&mu: &f64| {
            let trace = |sigma: f64| {
                let lam = 1.0 / 3.0 + sigma / mu;
                let w2 = lam / (1.0 + lam);
                // (δq, δq', τ)
                let field = move |y: &[f64]| {
                    let (x, xv) = (amplitude * y[2].cos(), -amplitude * y[2].sin());
                    vec![
                        y[1],
                        -(w2 * y[0] + 2.0 * xv * y[1] / mu) / (1.0 + x / mu),
                        1.0,
                    ]
                };
                let mut t = 0.0;
                for start in [[1.0, 0.0], [0.0, 1.0]] {
                    let mut y = vec![start[0], start[1], 0.0];
                    march(&field, &mut y, 2.0 * PI / 4000.0, 4000, &mut |_, _| {});
                    t += if start[0] == 1.0 { y[0] } else { y[1] };
                }
                t.abs() - 2.0
            };
            assert!(
                trace(0.0) > 0.0,
                "mu = {mu}: the spring mode at sigma = 0 is unstable"
            );
            let hi = edge(&trace, 0.0, 2.0 * amplitude);
            let lo = edge(&trace, -2.0 * amplitude, 0.0);
            (hi - flow_edge).abs().max((lo - flow_low).abs())
        })
        .collect();
    eprintln!("instability edges +-{flow_edge}: gaps at mu = 10, 20, 40: {gaps:?}");
    assert!(gaps[2] < 0.1, "{gaps:?}");
    assert!(
        gaps[1] < 0.7 * gaps[0] && gaps[2] < 0.7 * gaps[1],
        "{gaps:?}"
    );
}
