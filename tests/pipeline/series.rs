//! The truncated series against the exact scaled acceleration: the error of
//! the series through order N falls at least like μ^-(N+1).

use pendula::derive::derive;
use pendula::derive::euler_lagrange::sample_point;
use pendula::symbolic::eval;
use pendula::symbolic::names::velocity;

fn slope_of_error(model: &str, variant: &str, order: i64) -> Vec<f64> {
    let m = crate::model(model);
    let d = derive(&m, variant, order).unwrap();
    let s = &d.scaled;
    let names = s
        .parameters
        .iter()
        .cloned()
        .chain(s.coordinates.iter().flat_map(|q| [q.clone(), velocity(q)]))
        .chain([s.time.clone()]);
    let mut slopes = Vec::new();
    for (i, q) in s.coordinates.iter().enumerate() {
        let mut pt = sample_point(names.clone(), &s.parameters, 5);
        if order >= 4 {
            // larger amplitudes keep the high-order error above round-off
            for q in &s.coordinates {
                *pt.get_mut(q).unwrap() *= 3.0;
            }
        }
        let mut errors = Vec::new();
        // keep the error above round-off: larger orders need smaller mu
        let mus = [8.0, 16.0, 32.0, 64.0];
        for mu in mus {
            pt.insert(s.large_parameter.clone(), mu);
            let exact = eval(&s.accelerations[i], &pt).unwrap();
            let series: f64 = d.series.series[i]
                .iter()
                .map(|(k, c)| mu.powi(-*k as i32) * eval(c, &pt).unwrap())
                .sum();
            errors.push((exact - series).abs().max(1e-300));
        }
        let slope = (errors[2] / errors[3]).log2() / (mus[3] / mus[2]).log2();
        assert!(
            errors[3] < errors[0],
            "{model}/{variant} {q}: errors {errors:?}"
        );
        slopes.push(slope);
    }
    slopes
}

#[test]
fn series_error_falls_like_mu_to_minus_order_plus_one() {
    for (model, variant, orders) in [
        ("elliptic_pendulum", "exact", vec![1, 2, 3, 5]),
        ("elliptic_pendulum", "b_over_ell", vec![1, 2]),
        ("kapitza_pendulum", "exact", vec![2]),
        ("double_pendulum", "exact", vec![2]),
        ("elastic_pendulum", "exact", vec![2]),
        ("spring_body_ellipse", "exact", vec![1]),
    ] {
        for n in orders {
            for slope in slope_of_error(model, variant, n) {
                assert!(
                    slope > n as f64 + 0.8,
                    "{model}/{variant} order {n}: error slope {slope:.2} < {}",
                    n + 1
                );
            }
        }
    }
}

#[test]
fn paper_variant_reproduces_eq6_with_one_sixth() {
    // eq. (6) with 0.17 read as 1/6; an independent transcription, not the snapshot
    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "paper", 3).unwrap();
    let got: Vec<(i64, String)> = d.series.series[0]
        .iter()
        .map(|(k, c)| {
            (
                *k,
                pendula::symbolic::Printer::new(["phi".into()])
                    .print(c, pendula::symbolic::Style::Plain),
            )
        })
        .collect();
    let want = vec![
        (0, "sin(tau) - Omega^2*phi".to_string()),
        (1, "-nu*phi*cos(tau)".into()),
        (2, "-1/2*phi^2*sin(tau)".into()),
        (3, "1/6*nu*phi^3*cos(tau)".into()),
    ];
    assert_eq!(got, want);
}

/// The audit of a model against its printed equations, every variant at `order`.
fn audit(model: &str, order: i64) -> Vec<pendula::paper::equations::Comparison> {
    let m = crate::model(model);
    let refs = pendula::paper::equations::load_for(&m).unwrap();
    let all = pendula::derive::derive_all(&m, order).unwrap();
    pendula::paper::equations::compare_all(&refs, &all).unwrap()
}

/// Numeric value of `derived − printed` of a difference, at a sample point.
fn gap(d: &pendula::paper::equations::TermDifference, at: &[(&str, f64)]) -> f64 {
    let env: std::collections::HashMap<String, f64> =
        at.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let val = |s: &str| {
        if s == "0 (absent)" {
            0.0
        } else {
            pendula::expr::parse(s).unwrap().eval(&env).unwrap()
        }
    };
    val(&d.derived) - val(&d.printed)
}

#[test]
fn exact_variant_differs_from_eq6_by_the_cubic_gravity_term() {
    // sin(phi/mu) mu Omega^2 = Omega^2 phi - Omega^2 phi^3/(6 mu^2) + ...: the print drops the cubic term
    let cmp = audit("elliptic_pendulum", 3);
    let exact = cmp
        .iter()
        .find(|c| c.variant == "exact" && c.reading == "nearest simple rational")
        .unwrap();
    assert_eq!(exact.differences.len(), 1, "{:?}", exact.differences);
    let d = &exact.differences[0];
    assert_eq!(
        (d.order, d.term.as_str(), d.printed.as_str()),
        (2, "phi^3", "0 (absent)")
    );
    assert!((gap(d, &[("Omega", 1.3)]) - 1.3f64.powi(2) / 6.0).abs() < 1e-12);
    let paper = cmp
        .iter()
        .find(|c| c.variant == "paper" && c.reading == "nearest simple rational")
        .unwrap();
    assert!(paper.differences.is_empty(), "{:?}", paper.differences);
    // read as printed, 0.17 differs from 1/6 by 1/6 - 17/100 = -1/300 (times nu)
    let printed = cmp
        .iter()
        .find(|c| c.variant == "paper" && c.reading == "as printed")
        .unwrap();
    let [d] = printed.differences.as_slice() else {
        panic!("{:?}", printed.differences)
    };
    assert_eq!((d.order, d.term.as_str()), (3, "phi^3*cos(tau)"));
    assert!((gap(d, &[("nu", 0.8)]) - 0.8 * (1.0 / 6.0 - 0.17)).abs() < 1e-12);
}

#[test]
fn model2_eq15_differs_only_in_the_sign_of_the_gravity_term() {
    // gravity along the spring: G cos(Theta/mu) = G - G Theta^2/(2 mu^2) + ...; the print has +G Theta^2/2
    let cmp = audit("spring_body_ellipse", 2);
    let exact = cmp
        .iter()
        .find(|c| c.label == "eq. (15)" && c.variant == "exact")
        .unwrap();
    let [d] = exact.differences.as_slice() else {
        panic!("{:?}", exact.differences)
    };
    assert_eq!((d.order, d.term.as_str()), (2, "Theta^2"));
    let at = [("G", 0.7), ("h", 1.1), ("sigma", 1.4)];
    assert!((gap(d, &at) + 0.7).abs() < 1e-12, "gap {}", gap(d, &at));
    // eq. (17) solved for Phi'': its O(1) Theta coefficient equals the derived one only for gamma = 0
    let eq17 = cmp
        .iter()
        .find(|c| c.label == "eq. (17)" && c.variant == "exact")
        .unwrap();
    let theta = eq17
        .differences
        .iter()
        .find(|d| d.order == 0 && d.term == "Theta")
        .unwrap();
    let at = |gamma: f64| [("G", 0.7), ("h", 1.1), ("sigma", 1.4), ("gamma", gamma)];
    assert!(gap(theta, &at(0.0)).abs() < 1e-12 && gap(theta, &at(0.5)).abs() > 1e-3);
    // eq. (14), the Lagrangian: through mu^-2 the print differs only by its gravity factor
    // "M g l omega^2" (M g / omega^2 by dimensions), a time-only term, and the b Phi Phi' cos(tau)
    // term placed at O(1) instead of mu^-2
    let eq14 = cmp
        .iter()
        .find(|c| c.label == "eq. (14)" && c.variant == "exact")
        .unwrap();
    let units = [
        ("M", 1.3),
        ("K", 0.9),
        ("d", 1.2),
        ("l", 1.0),
        ("g", 0.8),
        ("h", 1.1),
        ("a", 0.6),
        ("b", 0.4),
        ("omega", 1.0),
    ];
    let (mut gravity, mut time, mut at_order_0, mut missing_at_2) = (0, 0, 0, 0);
    for d in &eq14.differences {
        let gravity_only = gap(d, &units).abs() < 1e-12;
        let time_only = d.term == "sin(tau)";
        let placed_at_0 =
            d.term == "Phi*Phi_t*cos(tau)" && d.order == 0 && d.derived == "0 (absent)";
        let absent_at_2 =
            d.term == "Phi*Phi_t*cos(tau)" && d.order == 2 && d.printed == "0 (absent)";
        assert!(
            gravity_only || time_only || placed_at_0 || absent_at_2,
            "unexpected difference in eq. (14): {d:?}"
        );
        gravity += usize::from(gravity_only && !time_only);
        time += usize::from(time_only);
        at_order_0 += usize::from(placed_at_0);
        missing_at_2 += usize::from(absent_at_2);
    }
    // and each of the three findings is really there (the loop alone would
    // pass over an empty list)
    assert!(
        gravity >= 1 && time >= 1 && at_order_0 == 1 && missing_at_2 == 1,
        "eq. (14): gravity {gravity}, time-only {time}, misplaced {at_order_0}/{missing_at_2}"
    );
    // with mu = h/d as printed, the h Theta'^2 of order mu^-1 is not there
    let printed_mu = cmp
        .iter()
        .find(|c| c.label == "eq. (15)" && c.variant == "h_over_d")
        .unwrap();
    assert!(
        printed_mu
            .differences
            .iter()
            .any(|d| d.order == 1 && d.term == "Theta_t^2" && d.derived == "0 (absent)")
    );
}

#[test]
fn model2_reading_mu_d_over_h_gives_eq15_through_order_one() {
    // eq. (15): beta'' + omega_n^2 beta = b sin(tau) - gamma + mu^-1 (a Theta cos(tau) + h Theta'^2) + ...
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 1).unwrap();
    let p = pendula::symbolic::Printer::new(
        ["beta", "Theta", "Phi", "beta_t", "Theta_t", "Phi_t"].map(String::from),
    );
    let f: Vec<(i64, String)> = d.quasilinear.forcing[0]
        .iter()
        .map(|(k, c)| (*k, p.print(c, pendula::symbolic::Style::Plain)))
        .collect();
    assert_eq!(
        f,
        vec![
            (0, "b*sin(tau) - gamma".to_string()),
            (1, "a*Theta*cos(tau) + h*Theta_t^2".into())
        ]
    );
}

#[test]
fn quasilinear_form_adds_back_up_to_the_series() {
    // q'' = Σ Kᵢⱼ qⱼ + Σₖ μ⁻ᵏ Fᵢₖ must equal Σₖ μ⁻ᵏ aᵢₖ, for every model and variant
    for m in crate::models() {
        for v in m.variant_names() {
            let d = derive(&m, &v, crate::test_order(&m)).unwrap();
            let s = &d.scaled;
            let names = s
                .parameters
                .iter()
                .cloned()
                .chain(s.coordinates.iter().flat_map(|q| [q.clone(), velocity(q)]))
                .chain([s.time.clone()]);
            let mut pt = sample_point(names, &s.parameters, 9);
            pt.insert(s.large_parameter.clone(), 10.0);
            let sum = |terms: &[(i64, symbolica::atom::Atom)]| -> f64 {
                terms
                    .iter()
                    .map(|(k, c)| 10f64.powi(-*k as i32) * eval(c, &pt).unwrap())
                    .sum()
            };
            for i in 0..s.coordinates.len() {
                // K q + C q' (C: the velocities' O(1) coefficients, dissipation)
                let velocities: Vec<String> = s
                    .coordinates
                    .iter()
                    .map(|q| pendula::symbolic::names::velocity(q))
                    .collect();
                let linear: f64 = s
                    .coordinates
                    .iter()
                    .zip(&d.quasilinear.stiffness[i])
                    .chain(velocities.iter().zip(&d.quasilinear.damping[i]))
                    .map(|(q, k)| eval(k, &pt).unwrap() * pt[q])
                    .sum();
                let (a, b) = (
                    sum(&d.series.series[i]),
                    linear + sum(&d.quasilinear.forcing[i]),
                );
                assert!(
                    (a - b).abs() < 1e-9 * (1.0 + a.abs()),
                    "{}/{v} {}: series {a} vs quasilinear {b}",
                    m.name,
                    s.coordinates[i]
                );
            }
        }
    }
}

/// The forcing period comes from the equations: 2π for every model driven
/// by sin τ, cos τ (π for Mathieu's cos 2z); 2π over a parameter, 2π/ω, for
/// one driven at a frequency of its own in physical variables; none for the
/// autonomous ones. Checked independently: the accelerations repeat after T
/// and not after T/2 (forced), or do not contain τ at all (autonomous).
#[test]
fn the_forcing_period_is_read_from_the_equations() {
    use pendula::derive::Forcing;
    let mut seen = (0, 0, 0);
    for m in crate::models() {
        let d = derive(&m, &m.default_variant, 1).unwrap();
        let s = &d.scaled;
        let uses_time = s
            .accelerations
            .iter()
            .any(|a| pendula::symbolic::symbols(a).contains(&s.time));
        // the accelerations repeat after T(values) and not after T/2
        let repeats = |period: &dyn Fn(&std::collections::HashMap<String, f64>) -> f64| {
            let mut half_differs = false;
            for a in &s.accelerations {
                let mut env: std::collections::HashMap<String, f64> = pendula::symbolic::symbols(a)
                    .into_iter()
                    .enumerate()
                    .map(|(j, n)| (n, 0.37 + 0.29 * j as f64))
                    .collect();
                let t = period(&env);
                let at = |env: &mut std::collections::HashMap<String, f64>, tau: f64| {
                    env.insert(s.time.clone(), tau);
                    eval(a, env).unwrap()
                };
                let (x0, x1, xh) = (
                    at(&mut env, 0.7),
                    at(&mut env, 0.7 + t),
                    at(&mut env, 0.7 + t / 2.0),
                );
                assert!((x0 - x1).abs() <= 1e-9 * (1.0 + x0.abs()), "{}", m.name);
                half_differs |= (x0 - xh).abs() > 1e-6;
            }
            assert!(half_differs, "{}: T/2 is a period too", m.name);
        };
        match d.forcing() {
            Forcing::Autonomous => {
                assert!(!uses_time, "{}", m.name);
                seen.0 += 1;
            }
            Forcing::Periodic(t) => {
                assert!(uses_time, "{}", m.name);
                // Mathieu's equation has cos 2z: period pi; the driven models 2 pi
                let want = if m.name == "mathieu" {
                    std::f64::consts::PI
                } else {
                    std::f64::consts::TAU
                };
                assert!((t - want).abs() < 1e-12, "{}: T = {t}", m.name);
                repeats(&|_| t);
                seen.1 += 1;
            }
            Forcing::NotPeriodic => {
                let rate = d
                    .forcing_rate()
                    .unwrap_or_else(|| panic!("{}: not periodic", m.name));
                let names: Vec<String> = pendula::symbolic::symbols(&rate).into_iter().collect();
                // one parameter, the drive's frequency (omega, or w)
                assert_eq!(names.len(), 1, "{}: {names:?}", m.name);
                assert!(m.parameters.contains(&names[0]), "{}: {names:?}", m.name);
                repeats(&|env| {
                    let mut env = env.clone();
                    env.entry(names[0].clone()).or_insert(1.3);
                    std::f64::consts::TAU / eval(&rate, &env).unwrap()
                });
                seen.2 += 1;
            }
        }
    }
    assert!(seen.0 >= 3 && seen.1 >= 3 && seen.2 >= 1, "{seen:?}");
}

/// Series first (the mass-matrix route) gives the series of the exact route,
/// term by term (equal values at sample points), for every coupled bundled
/// model and variant; and it is the route taken for all of them.
#[test]
fn the_mass_matrix_route_gives_the_same_series() {
    let mut compared = 0;
    for m in crate::models() {
        if m.coordinates.len() < 2 {
            continue;
        }
        for v in m.variant_names() {
            let d = derive(&m, &v, crate::test_order(&m)).unwrap();
            let fast = pendula::derive::mass_series::expand_mass_form(
                &d.scaled, d.order, d.truncate, "test",
            )
            .unwrap()
            .unwrap_or_else(|why| panic!("{} {v}: {why}", m.name));
            assert!(d.series.note.is_none(), "{} {v}", m.name);
            let exact =
                pendula::derive::expansion::expand(&d.scaled, d.order, d.truncate, "test").unwrap();
            for (i, q) in d.scaled.coordinates.iter().enumerate() {
                let orders: std::collections::BTreeSet<i64> = exact.series[i]
                    .iter()
                    .chain(&fast.series[i])
                    .map(|(k, _)| *k)
                    .collect();
                for k in orders {
                    let term = |s: &pendula::derive::expansion::SeriesSystem| {
                        s.series[i]
                            .iter()
                            .find(|(j, _)| *j == k)
                            .map_or_else(|| symbolica::atom::Atom::num(0), |(_, c)| c.clone())
                    };
                    let (a, b) = (term(&exact), term(&fast));
                    for seed in 0..3 {
                        let names = pendula::symbolic::symbols(&a)
                            .union(&pendula::symbolic::symbols(&b))
                            .cloned()
                            .collect::<Vec<_>>();
                        let env = sample_point(names, &d.scaled.parameters, seed);
                        let (x, y) = (eval(&a, &env).unwrap(), eval(&b, &env).unwrap());
                        assert!(
                            (x - y).abs() <= 1e-9 * (1.0 + x.abs()),
                            "{} {v} {q} order {k}: {x} vs {y}",
                            m.name
                        );
                    }
                }
            }
            compared += 1;
        }
    }
    assert!(compared >= 5, "{compared}");
}

/// The exact accelerations of coupled systems, Cramer's rule on the scaled
/// mass-matrix form, take the values of the physical accelerations q̈ = M⁻¹f
/// under the change of variables, Q''ᵢ = q̈ᵢ/(cᵢκ²), at sample points.
#[test]
fn the_scaled_cramer_accelerations_equal_the_scaled_physical_ones() {
    use pendula::derive::scaling::{change_variables, substitute_parameters};
    use symbolica::atom::AtomCore;
    let mut compared = 0;
    for m in crate::models() {
        if m.coordinates.len() < 2 {
            continue;
        }
        for v in m.variant_names() {
            let d = derive(&m, &v, 1).unwrap();
            assert!(d.scaled.mass_form.is_some(), "{} {v}", m.name);
            let (mut old, factors) =
                change_variables(&d.accelerations.exprs, &d.accelerations.time, &d.model).unwrap();
            let kappa = pendula::symbolic::atom(&d.model.scaling.time_factor.expr);
            for (x, c) in old.iter_mut().zip(&factors) {
                *x = x.clone() / (c * &kappa * &kappa);
            }
            substitute_parameters(&mut old, &d.model).unwrap();
            for (i, q) in d.scaled.coordinates.iter().enumerate() {
                let new = &d.scaled.accelerations[i];
                for seed in 0..4 {
                    let names: Vec<String> = pendula::symbolic::symbols(&old[i])
                        .union(&pendula::symbolic::symbols(new))
                        .cloned()
                        .collect();
                    // physical symbols that cancel: 1, as the pipeline sets them
                    // (any positive value would do: sqrt(L²A) = L sqrt(A))
                    let mut env = sample_point(names, &d.scaled.parameters, seed);
                    for p in &d.model.parameters {
                        if let Some(x) = env.get_mut(p) {
                            *x = 1.0;
                        }
                    }
                    let (x, y) = (
                        eval(&old[i].expand(), &env).unwrap(),
                        eval(new, &env).unwrap(),
                    );
                    assert!(
                        (x - y).abs() <= 1e-9 * (1.0 + x.abs()),
                        "{} {v} {q} seed {seed}: {x} vs {y}",
                        m.name
                    );
                }
            }
            compared += 1;
        }
    }
    assert!(compared >= 6, "{compared}");
}

/// A scaled mass matrix that no shift of orders balances: the series come
/// from the exact accelerations, with a note naming the entries' orders, and
/// they are the exact ones (X'' = −μ(X − Y) − X, Y'' = μ(X − Y)).
#[test]
fn an_unbalanceable_mass_matrix_falls_back_with_a_note() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/unbalanced_pair.toml");
    let m = pendula::Model::load(&p).unwrap();
    let d = derive(&m, "exact", 2).unwrap();
    let note = d.series.note.as_deref().unwrap();
    assert!(
        note.contains("[X,X] mu^0, [X,Y] mu^0, [Y,X] mu^0, [Y,Y] mu^0"),
        "{note}"
    );
    let printed: Vec<Vec<(i64, String)>> = d
        .series
        .series
        .iter()
        .map(|s| {
            s.iter()
                .map(|(k, c)| {
                    (
                        *k,
                        pendula::symbolic::Printer::default()
                            .print(c, pendula::symbolic::Style::Plain),
                    )
                })
                .collect()
        })
        .collect();
    assert_eq!(
        printed,
        vec![
            vec![(-1, "-X + Y".to_string()), (0, "-X".to_string())],
            vec![(-1, "X - Y".to_string())]
        ]
    );
}

/// The audit of eqs. (22)–(23) (model 2's printed solution): β agrees through
/// μ⁻¹; Θ₀ has the opposite sign; Φ₀'s printed σ² is the derived
/// σ₀² = σ²G/(G + γ); eq. (23)'s a² cos 2τ term stands at μ¹ in the print,
/// an order the hierarchy does not have.
#[test]
fn model2_printed_solution_audit() {
    let m = crate::model("spring_body_ellipse");
    let text = pendula::paper::solutions::audit(&m, 0).unwrap().unwrap();
    for expected in [
        "## eq. (22), beta vs variant `exact`\n\nAgrees at every harmonic of orders 0..1.",
        "| 0 | `cos(1*tau)` | `-a/h` | `a/h` |",
        "| 0 | `cos(1*tau)` | `G*a*sigma^2/((G + gamma - G*sigma^2)*h)` | `G*a*sigma^2/((1 + sigma)*(1 - sigma)*(G + gamma)*h)` |",
        "| -1 | `cos(2*tau)` | `0 (absent)` | `a^2/((2 + omega_n)*(2 - omega_n)*h)` |",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }
    // the derived column against the periodic orbit of the hand-written
    // equations: the orbit's harmonics tend to the order-0 coefficients as
    // O(1/mu) (gap within 1 % at mu = 1000, over three times smaller at mu =
    // 4000); the printed column stays away from them
    let row = |heading: &str, harmonic: &str| -> (String, String) {
        let section = text.split("## ").find(|s| s.starts_with(heading)).unwrap();
        let cells: Vec<&str> = section
            .lines()
            .find(|l| l.starts_with(&format!("| 0 | `{harmonic}`")))
            .unwrap_or_else(|| panic!("no order-0 {harmonic} row under {heading}"))
            .split('|')
            .map(|c| c.trim().trim_matches('`'))
            .collect();
        (cells[3].to_string(), cells[4].to_string())
    };
    let (near, far) = (
        model2_orbit_harmonics(1000.0),
        model2_orbit_harmonics(4000.0),
    );
    for (k, (heading, harmonic)) in [
        ("eq. (22), Theta", "cos(1*tau)"),
        ("eq. (22), Phi", "cos(1*tau)"),
        ("eq. (22), Phi", "sin(2*tau)"),
    ]
    .into_iter()
    .enumerate()
    {
        let (derived, printed) = row(heading, harmonic);
        let (d, p) = (
            value_at(&derived, &MODEL2_AT),
            value_at(&printed, &MODEL2_AT),
        );
        let gaps = [(d - near[k]).abs(), (d - far[k]).abs()];
        eprintln!(
            "{heading} {harmonic}: derived {d:e}, printed {p:e}; orbit {:e} (mu = 1000), {:e} (mu = 4000)",
            near[k], far[k]
        );
        assert!(
            gaps[0] < 1e-2 * d.abs() && gaps[1] < gaps[0] / 3.0,
            "{heading}, {harmonic}: derived {derived} = {d}: gaps to the orbit {gaps:?}"
        );
        assert!(
            (p - far[k]).abs() > 0.1 * d.abs(),
            "{heading}, {harmonic}: printed {printed} = {p} is the orbit's {}",
            far[k]
        );
    }
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!("spring_body_ellipse.solutions_audit", text));
}

/// Model 2's parameters for the audit's check (μ is the orbit's): b small,
/// so that what the series in b leaves out is far below the O(1/μ) gap (at
/// b = 0.01 a floor of 1.3e-5 in Φ's cos τ showed).
const MODEL2_AT: [(&str, f64); 7] = [
    ("a", 0.1),
    ("b", 0.001),
    ("h", 1.0),
    ("G", 1.0),
    ("omega_n", 3.2),
    ("gamma", 0.5),
    ("sigma", 2.3),
];

/// The 2π-periodic orbit of the hand-written model-2 equations at
/// [`MODEL2_AT`] and `mu` by the hand shooting, from β₀ = −γ/ωₙ² + b sin τ/(ωₙ² − 1),
/// Θ = Φ = 0; its harmonics (1/π)∮Θ cos τ, (1/π)∮Φ cos τ, (1/π)∮Φ sin 2τ
/// by the trapezoidal rule on 400 points (spectrally accurate on a
/// periodic orbit).
fn model2_orbit_harmonics(mu: f64) -> [f64; 3] {
    let mut p: Vec<f64> = MODEL2_AT.iter().map(|(_, v)| *v).collect();
    p.push(mu);
    let rhs_at = |offset: f64| {
        let p = p.clone();
        move |t: f64, y: &[f64; 6]| {
            let mut dy = [0.0; 6];
            crate::hand_written::model2_exact_rhs(t + offset, y, &p, &mut dy);
            dy
        }
    };
    let (b, wn, gamma) = (p[1], p[4], p[5]);
    let guess = [-gamma / (wn * wn), 0.0, 0.0, b / (wn * wn - 1.0), 0.0, 0.0];
    let tau = std::f64::consts::TAU;
    let (y0, mm) = crate::shooting::orbit(&rhs_at(0.0), tau, &guess, (4000, 1e-9));
    // a conservative system: the multipliers on the unit circle
    let moduli = crate::shooting::moduli(&mm);
    assert!((moduli[0] - 1.0).abs() < 1e-4, "{moduli:?}");
    let n = 400;
    let (mut y, mut sums) = (y0, [0.0; 3]);
    for k in 0..n {
        let t = tau * k as f64 / n as f64;
        sums[0] += y[1] * t.cos();
        sums[1] += y[2] * t.cos();
        sums[2] += y[2] * (2.0 * t).sin();
        y = crate::shooting::flow(&rhs_at(t), tau / n as f64, &y, 10);
    }
    sums.map(|s| s * 2.0 / n as f64)
}

/// The value of a printed term at a point, through our own parser.
fn value_at(text: &str, at: &[(&str, f64)]) -> f64 {
    let env = at.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    pendula::expr::parse(text).unwrap().eval(&env).unwrap()
}

/// Every reading of μ is audited: where the hierarchy has no periodic
/// solution, the audit names the leading term of the series and what the
/// hierarchy does with the coordinate at the size that term gives it.
/// By hand: with d = h/μ the spring's length d + β tends to β, and
/// ρ θ'' = a ω² cos(ωt) + … gives Θ'' = μ θ''/ω² = μ a cos τ/β + O(1);
/// unscaled, θ enters through sin θ and cos θ at O(1). With b = μ ℓ the
/// forcing of φ = μ Φ is μ² sin τ, and no scaling of an O(1) angle takes μ².
#[test]
fn every_reading_of_mu_is_audited_with_what_its_hierarchy_can_do() {
    use pendula::solve::PerturbationError;
    let at = [("a", 0.7), ("beta", 1.3), ("tau", 0.4)];
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "h_over_d", 0).unwrap();
    let e = pendula::solve::solve(&d.series, &d.quasilinear).unwrap_err();
    let PerturbationError::NegativeOrder {
        coordinate,
        order,
        term,
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!((coordinate.as_str(), *order), ("Theta", -1));
    let by_hand = 0.7 * 0.4f64.cos() / 1.3;
    assert!((value_at(term, &at) - by_hand).abs() < 1e-14, "{term}");
    let options = pendula::solve::SolveOptions {
        parametric: Some(("b".into(), 1)),
        ..Default::default()
    };
    let r = pendula::solve::resize::larger_scaling(&m, "h_over_d", &e, 1, &options).unwrap();
    assert!(r.why.contains("makes Theta of order mu^1"), "{}", r.why);
    assert!(!r.solved);
    assert!(
        r.outcome
            .starts_with("with theta = Theta (Theta mu^1 larger)")
            && r.outcome.ends_with(
                "not a polynomial in the coordinates and velocities: cos(Theta), sin(Theta)"
            ),
        "{}",
        r.outcome
    );
    let text = pendula::paper::solutions::audit(&m, 0).unwrap().unwrap();
    for expected in [
        "## Variant `h_over_d`: mu = h/d as eq. (12) prints it",
        &format!("Rescaled: {}.", r.outcome),
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }

    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "b_over_ell", 0).unwrap();
    let e = pendula::solve::solve(&d.series, &d.quasilinear).unwrap_err();
    let PerturbationError::NegativeOrder { order, term, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(*order, -2);
    assert!((value_at(term, &at) - 0.4f64.sin()).abs() < 1e-14, "{term}");
    let r = pendula::solve::resize::larger_scaling(&m, "b_over_ell", &e, 1, &Default::default())
        .unwrap();
    assert_eq!(
        r.outcome,
        "no change of scale mends it: with phi mu^2 larger, Phi = phi/mu would grow like mu^1"
    );
}

/// [`pendula::solve::solve_at`], the policy `pendula solve` follows: model
/// 2's Hill operator has no closed form as it stands (the error names it);
/// at given values it is solved by harmonic balance on
/// [`pendula::solve::HARMONICS`] harmonics, and that solution's state at τ =
/// 0 is the closed form's with Φ's Hill operator as a series in b through
/// b² (another method), to the b³ that series leaves out (b = 0.001).
#[test]
fn solve_at_values_balances_the_hill_operator_that_the_series_in_b_solves() {
    use pendula::solve::{PerturbationError, SolveOptions, solve_at};
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 1).unwrap();
    let next = || derive(&m, "exact", 2);
    let none = SolveOptions::default();
    let e = solve_at(&d, &none, None, next).unwrap().unwrap_err();
    assert!(
        matches!(e, PerturbationError::TimeDependentOperator { .. }),
        "{e}"
    );
    let mut at: std::collections::HashMap<String, f64> =
        MODEL2_AT.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    at.insert("mu".into(), 20.0);
    let values: Vec<(String, symbolica::atom::Atom)> = at
        .iter()
        .filter(|(k, _)| *k != "mu")
        .map(|(k, v)| (k.clone(), pendula::solve::hill::decimal(*v)))
        .collect();
    let balanced = solve_at(&d, &none, Some(&values), next).unwrap().unwrap();
    let series_in_b = SolveOptions {
        parametric: Some(("b".into(), 2)),
        ..Default::default()
    };
    let closed = solve_at(&d, &series_in_b, Some(&values), next)
        .unwrap()
        .unwrap();
    let (x, y) = (
        balanced.state_at(0.0, &at).unwrap(),
        closed.state_at(0.0, &at).unwrap(),
    );
    let gap = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("harmonic balance {x:?}\nseries in b {y:?}\ngap {gap:e}");
    assert!(gap < 1e-8, "gap {gap:e}");
    assert!(x.iter().any(|v| v.abs() > 1e-3), "{x:?}");
}
