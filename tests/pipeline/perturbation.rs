//! The perturbation solver: the residual certificate (exact, order by order)
//! and the numeric residual against the exact, unexpanded equation.

use pendula::derive::derive;
use pendula::solve::fourier::Kind;
use pendula::solve::{PerturbationError, residual, solve};
use pendula::symbolic::eval;
use std::collections::HashMap;

fn trig_value(t: &pendula::solve::fourier::Trig, tau: f64, env: &HashMap<String, f64>) -> [f64; 3] {
    pendula::solve::fourier::eval_harmonics(&t.numeric(env).unwrap(), tau)
}

#[test]
fn the_solution_satisfies_the_expanded_equations_exactly_through_its_order() {
    for (model, variant, order) in [
        ("elliptic_pendulum", "exact", 5),
        ("elliptic_pendulum", "paper", 4),
        ("simple_pendulum", "exact", 3),
        ("double_pendulum", "exact", 2),
    ] {
        let m = crate::model(model);
        let d = derive(&m, variant, order).unwrap();
        let sol = solve(&d.series, &d.quasilinear).unwrap();
        for (i, r) in residual(&sol, &d.series).unwrap().iter().enumerate() {
            for (k, t) in r.iter().enumerate() {
                assert!(
                    t.is_zero(),
                    "{model}/{variant}: residual of {} at order {k}: {:?}",
                    sol.coordinates[i],
                    t.terms
                );
            }
        }
    }
}

#[test]
fn a_wrong_coefficient_leaves_a_residual() {
    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "exact", 2).unwrap();
    let mut sol = solve(&d.series, &d.quasilinear).unwrap();
    sol.orders[0][1].add_term(
        2,
        Kind::Sin,
        symbolica::atom::Atom::num(1) / symbolica::atom::Atom::num(1000),
    );
    let r = residual(&sol, &d.series).unwrap();
    assert!(!r[0][1].is_zero());
}

#[test]
fn residual_in_the_exact_equation_falls_like_mu_to_minus_order_plus_one() {
    let m = crate::model("elliptic_pendulum");
    for order in [1, 2, 3, 5] {
        let d = derive(&m, "exact", order).unwrap();
        let sol = solve(&d.series, &d.quasilinear).unwrap();
        let mut errs = Vec::new();
        for mu in [10.0, 20.0, 40.0] {
            let env: HashMap<String, f64> = [("Omega", 2.7), ("nu", 0.8), ("mu", mu)]
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect();
            let mut worst: f64 = 0.0;
            for j in 0..16 {
                let tau = j as f64 * std::f64::consts::TAU / 16.0;
                let mut q = [0.0; 3];
                for (k, t) in sol.orders[0].iter().enumerate() {
                    let v = trig_value(t, tau, &env);
                    for x in 0..3 {
                        q[x] += mu.powi(-(k as i32)) * v[x];
                    }
                }
                let mut at = env.clone();
                at.insert("phi".into(), q[0]);
                at.insert("phi_t".into(), q[1]);
                at.insert("tau".into(), tau);
                worst = worst.max((q[2] - eval(&d.scaled.accelerations[0], &at).unwrap()).abs());
            }
            errs.push(worst);
        }
        let slope = (errs[1] / errs[2]).log2();
        assert!(
            slope > order as f64 + 0.7,
            "order {order}: residuals {errs:?}, slope {slope:.2}"
        );
    }
}

#[test]
fn a_time_dependent_leading_operator_is_reported() {
    // Kapitza: q'' + Omega^2 q = -alpha q cos(tau) + ...: Mathieu-type operator at O(1)
    let m = crate::model("kapitza_pendulum");
    let d = derive(&m, "exact", 1).unwrap();
    let e = solve(&d.series, &d.quasilinear).unwrap_err();
    assert!(
        matches!(&e, PerturbationError::TimeDependentOperator { coordinate, term } if coordinate == "q" && term.contains("cos(tau)")),
        "{e}"
    );
}

#[test]
fn a_series_with_negative_orders_is_reported() {
    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "b_over_ell", 1).unwrap();
    assert!(matches!(
        solve(&d.series, &d.quasilinear),
        Err(PerturbationError::NegativeOrder { order: -2, .. })
    ));
}

#[test]
fn eq8_is_the_paper_variant_with_a_minus_between_the_order_3_fractions() {
    let m = crate::model("elliptic_pendulum");
    let printed = pendula::paper::solutions::load_solutions_for(&m).unwrap();
    assert_eq!(printed.len(), 2);
    let d = derive(&m, "paper", 3).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    let cmp = pendula::paper::solutions::compare_solutions(&printed, &sol, "paper");
    let minus = cmp.iter().find(|c| c.label.contains("'-'")).unwrap();
    assert!(minus.differences.is_empty(), "{:?}", minus.differences);
    let plus = cmp.iter().find(|c| c.label.contains("'+'")).unwrap();
    assert_eq!(
        plus.differences
            .iter()
            .map(|d| (d.order, d.harmonic.as_str()))
            .collect::<Vec<_>>(),
        vec![(3, "sin(4*tau)")]
    );
    // the exact equation's extra Omega^2 phi^3/6 changes the solution from order 2 on
    let d = derive(&m, "exact", 3).unwrap();
    let exact = pendula::paper::solutions::compare_solutions(
        &printed,
        &solve(&d.series, &d.quasilinear).unwrap(),
        "exact",
    );
    assert!(
        exact
            .iter()
            .all(|c| c.differences.iter().all(|d| d.order >= 2)
                && c.differences.iter().any(|d| d.order == 2))
    );
}

#[test]
fn resonances_of_model_1_are_omega_squared_minus_n_squared() {
    // independent of the solver: D_n = Omega^2 - n^2 for q'' + Omega^2 q = F
    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "exact", 4).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    let env: HashMap<String, f64> = [("Omega".to_string(), 1.37)].into();
    let got: Vec<(u32, f64)> = sol
        .resonances
        .iter()
        .map(|r| (r.harmonic, eval(&r.denominator, &env).unwrap()))
        .collect();
    assert_eq!(got.len(), 5, "{got:?}");
    for (n, v) in got {
        assert!(
            (v - (1.37f64.powi(2) - (n * n) as f64)).abs() < 1e-12,
            "harmonic {n}: {v}"
        );
    }
}

#[test]
fn coupled_forced_oscillators_match_the_hand_solution() {
    // (−I − K) c = f at the driving harmonic: c1 = Ω²(2Ω²−1)/D, c2 = Ω⁴/D, D = (Ω²−1)(3Ω²−1)
    let m = crate::model("coupled_oscillators");
    let d = derive(&m, "exact", 1).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    let w = 1.7f64;
    let env: HashMap<String, f64> = [("Omega".to_string(), w)].into();
    let den = (w * w - 1.0) * (3.0 * w * w - 1.0);
    let c = |i: usize| eval(sol.orders[i][0].terms.get(&(1, Kind::Cos)).unwrap(), &env).unwrap();
    assert!(
        (c(0) - w * w * (2.0 * w * w - 1.0) / den).abs() < 1e-12,
        "c1 = {}",
        c(0)
    );
    assert!((c(1) - w.powi(4) / den).abs() < 1e-12, "c2 = {}", c(1));
    // the resonance is the determinant, vanishing at both normal modes
    let r = &sol.resonances[0];
    for root in [1.0, 1.0 / 3f64.sqrt()] {
        let at: HashMap<String, f64> = [("Omega".to_string(), root)].into();
        assert!(eval(&r.denominator, &at).unwrap().abs() < 1e-12);
    }
    for (i, r) in residual(&sol, &d.series).unwrap().iter().enumerate() {
        assert!(
            r.iter().all(|t| t.is_zero()),
            "residual of {}",
            sol.coordinates[i]
        );
    }
}

#[test]
fn a_forcing_with_a_mean_on_a_free_particle_is_secular() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/secular_drift.toml");
    let m = pendula::model::Model::load(&p).unwrap();
    let d = derive(&m, "exact", 0).unwrap();
    let e = solve(&d.series, &d.quasilinear).unwrap_err();
    assert!(
        matches!(&e, PerturbationError::Secular { n: 0, order: 0, .. }),
        "{e}"
    );
}

#[test]
fn series_matches_the_periodic_orbit_of_the_exact_equation_found_by_shooting() {
    // model 1, exact equation: the 2π-periodic orbit by Newton shooting (RK4), against the
    // series through order N on a grid of τ; the gap falls like μ^-(N+1)
    let m = crate::model("elliptic_pendulum");
    let order = 3;
    let d = derive(&m, "exact", order).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    let accel = d.scaled.accelerations[0].clone();
    let (steps, grid) = (1200, 24);
    let mut gaps = Vec::new();
    let mus = [5.0, 10.0, 20.0];
    for mu in mus {
        let params: HashMap<String, f64> = [("Omega", 2.5), ("nu", 0.8), ("mu", mu)]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
        let series_at = |tau: f64| -> [f64; 2] {
            let mut q = [0.0; 2];
            for (k, t) in sol.orders[0].iter().enumerate() {
                let v = trig_value(t, tau, &params);
                q[0] += mu.powi(-(k as i32)) * v[0];
                q[1] += mu.powi(-(k as i32)) * v[1];
            }
            q
        };
        let mut env = params.clone();
        let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
            env.insert("phi".into(), y[0]);
            env.insert("phi_t".into(), y[1]);
            env.insert("tau".into(), t);
            dy[0] = y[1];
            dy[1] = eval(&accel, &env).unwrap();
        };
        let tau_period = std::f64::consts::TAU;
        // shooting on the generated module (variational equations, DOP853); the gap is
        // then measured along RK4 on the tree-walked expression: two independent codes
        let mut sys = pendula::compile::system::system_for(&d, None, &params).unwrap();
        let (y0, _) =
            pendula::numeric::floquet::periodic_orbit(sys.as_mut(), tau_period, &series_at(0.0))
                .unwrap();
        let mut gap: f64 = 0.0;
        let mut s = 0usize;
        pendula::numeric::integrate::rk4(&mut rhs, 0.0, &y0, tau_period, steps, |t, y| {
            if s.is_multiple_of(steps / grid) {
                gap = gap.max((y[0] - series_at(t)[0]).abs());
            }
            s += 1;
        })
        .unwrap();
        gaps.push(gap);
    }
    eprintln!("shooting gaps at mu = {mus:?}: {gaps:?}");
    for w in gaps.windows(2) {
        let slope = (w[0] / w[1]).log2();
        assert!(
            slope > order as f64 + 0.6,
            "gaps {gaps:?}: slope {slope:.2} below {}",
            order + 1
        );
    }
}

#[test]
fn table_rows_follow_the_leading_order_amplitude() {
    // at mu = 5000, nu = 0 the periodic solution is sin(tau)/(Omega^2 - 1) up to O(mu^-2):
    // phi_max = 1/(Omega^2 - 1) for the series and for the shooting orbit alike
    let m = crate::model("elliptic_pendulum");
    let rows = vec![pendula::paper::tables::PaperRow {
        table: 1,
        omega: 2.5,
        nu: 0.0,
        mu: 5000.0,
        analytic: "0.1905422".into(),
        numeric: "0.1905665".into(),
        analytic_value: 0.1905422,
        numeric_value: 0.1905665,
    }];
    let r = &pendula::paper::tables::compute(&m, &rows).unwrap()[0];
    let want = 1.0 / (2.5f64.powi(2) - 1.0);
    for (what, x) in [
        ("series eq. 6", r.analytic_paper),
        ("series exact", r.analytic_exact),
        ("orbit eq. 6", r.numeric_paper),
        ("orbit exact", r.numeric_exact),
    ] {
        assert!((x - want).abs() < 1e-7, "{what}: {x} vs {want}");
    }
    // RK4 (h = 2π/100) from the series' initial state: near, not on, the periodic orbit
    assert!((r.rk4_paper - want).abs() < 2e-6, "RK4: {}", r.rk4_paper);
    // the printed values are not reproduced (they differ in the fourth digit)
    assert!(!pendula::paper::tables::reproduces(
        r.analytic_paper,
        &rows[0].analytic
    ));
}

#[test]
fn floquet_verdicts_agree_with_long_integrations_of_a_perturbed_orbit() {
    // model 1, exact equation: Omega = 0.5 lies in the first parametric tongue of the
    // nu*phi*cos(tau)/mu term (unstable at small mu); Omega = 0.7 does not
    let m = crate::model("elliptic_pendulum");
    let d = derive(&m, "exact", 1).unwrap();
    for (omega, expect_stable) in [(0.5, false), (0.7, true)] {
        let params: HashMap<String, f64> = [("Omega", omega), ("nu", 1.0), ("mu", 5.0)]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
        let mut sys = pendula::compile::system::system_for(&d, None, &params).unwrap();
        let orbit = pendula::numeric::floquet::floquet(
            sys.as_mut(),
            std::f64::consts::TAU,
            &[0.0, 1.0 / (omega * omega - 1.0)],
        )
        .unwrap();
        assert_eq!(
            orbit.stable(1e-6),
            expect_stable,
            "Omega = {omega}: {:?}",
            orbit.multipliers
        );
        // a conservative system: the multipliers multiply to 1
        let product = orbit.multipliers[0] * orbit.multipliers[1];
        assert!(
            (product.re - 1.0).abs() < 1e-8 && product.im.abs() < 1e-8,
            "{product}"
        );
        if !expect_stable {
            // the figures the README quotes
            let mut re: Vec<f64> = orbit.multipliers.iter().map(|z| z.re).collect();
            re.sort_by(f64::total_cmp);
            assert!(
                (re[0] + 1.854).abs() < 5e-4 && (re[1] + 0.539).abs() < 5e-4,
                "{re:?}"
            );
        }
        // the same question by brute force: 20 periods from a perturbed initial state
        // brute force on the tree-walked exact acceleration (independent of the module)
        let accel = d.scaled.accelerations[0].clone();
        let mut env = params.clone();
        let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
            env.insert("tau".into(), t);
            env.insert("phi".into(), y[0]);
            env.insert("phi_t".into(), y[1]);
            dy[0] = y[1];
            dy[1] = eval(&accel, &env).unwrap();
        };
        let y0 = orbit.initial.clone();
        let mut yp = y0.clone();
        yp[0] += 1e-8;
        let a = pendula::numeric::integrate::rk4(
            &mut rhs,
            0.0,
            &y0,
            20.0 * std::f64::consts::TAU,
            20_000,
            |_, _| {},
        )
        .unwrap();
        let b = pendula::numeric::integrate::rk4(
            &mut rhs,
            0.0,
            &yp,
            20.0 * std::f64::consts::TAU,
            20_000,
            |_, _| {},
        )
        .unwrap();
        let growth = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() / 1e-8;
        if expect_stable {
            assert!(
                growth < 50.0,
                "Omega = {omega}: perturbation grew by {growth}"
            );
        } else {
            // over 20 periods a perturbation grows like |λ|²⁰ of the largest multiplier
            let rate = growth.ln() / 20.0;
            assert!(
                (rate - orbit.largest().ln()).abs() < 0.15,
                "Omega = {omega}: perturbation grew by {growth}, |λ|^20 = {}",
                orbit.largest().powi(20)
            );
        }
    }
}

/// Model 2's parameters of these tests (h = G = 1, ω_n = 3.2, γ = 0.5, σ = 2.3).
fn model2_params(a: f64, b: f64, mu: f64) -> HashMap<String, f64> {
    [
        ("a", a),
        ("b", b),
        ("h", 1.0),
        ("G", 1.0),
        ("omega_n", 3.2),
        ("gamma", 0.5),
        ("sigma", 2.3),
        ("mu", mu),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect()
}

/// The largest gap, over the state components `which`, between the series'
/// initial state and that of the 2π-periodic orbit of the exact equations
/// found by shooting from it.
fn shooting_gap(
    d: &pendula::Derivation,
    sol: &pendula::PeriodicSolution,
    params: &HashMap<String, f64>,
    which: &[usize],
) -> f64 {
    let guess = sol.state_at(0.0, params).unwrap();
    let mut sys = pendula::compile::system::system_for(d, None, params).unwrap();
    let (y0, _) =
        pendula::numeric::floquet::periodic_orbit(sys.as_mut(), std::f64::consts::TAU, &guess)
            .unwrap();
    which
        .iter()
        .map(|&i| (y0[i] - guess[i]).abs())
        .fold(0.0, f64::max)
}

/// Model 2 (rigid body on a spring): block by block. β and Θ have constant
/// coefficients; Φ meets β₀(τ) in its O(1) operator (a Hill equation), solved
/// as a series in b; Θ, without restoring term, gains a constant fixed by the
/// zero mean of the next order. The residual certificate: the β and Θ rows
/// vanish exactly, the Φ rows like b³ (the series in b is cut after b²).
#[test]
fn model2_is_solved_block_by_block_with_its_hill_operator_as_a_series_in_b() {
    use pendula::solve::{Method, SolveOptions, solve_below_top};
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 2).unwrap();
    let options = SolveOptions {
        parametric: Some(("b".into(), 2)),
        ..Default::default()
    };
    let sol = solve_below_top(&d.series, &d.quasilinear, &options).unwrap();
    assert_eq!(sol.order, 1);
    let series = Method::ParametricSeries {
        parameter: "b".into(),
        order: 2,
    };
    assert_eq!(
        sol.methods,
        vec![
            vec![Method::Harmonic; 2],
            vec![Method::Harmonic; 2],
            vec![series.clone(), series]
        ]
    );
    assert!(sol.notes.is_empty(), "{:?}", sol.notes);
    // without a parameter the Hill operator is an error naming it
    let err = pendula::solve::solve(&d.series, &d.quasilinear).unwrap_err();
    assert!(
        matches!(&err, PerturbationError::TimeDependentOperator { coordinate, .. } if coordinate == "Phi"),
        "{err}"
    );
    let r = residual(&sol, &d.series).unwrap();
    for (i, q) in sol.coordinates.iter().enumerate() {
        for (k, t) in r[i].iter().enumerate() {
            if q != "Phi" {
                assert!(t.is_zero(), "{q} order {k}: residual {t:?}");
                continue;
            }
            // Φ: every coefficient falls like b³
            for c in t.terms.values() {
                let at = |b: f64| eval(c, &model2_params(0.1, b, 1.0)).unwrap();
                let (r1, r2) = (at(0.02), at(0.01));
                assert!(
                    r1.abs() < 1e-4 && (r1 / r2).log2() > 2.6,
                    "Phi order {k}: residual {r1:e} at b = 0.02, {r2:e} at 0.01"
                );
            }
        }
    }
    // against the periodic orbit of the exact equations (shooting from the
    // series): the gap in the initial state falls like μ⁻² for N = 1
    let mus = [10.0, 20.0, 40.0];
    let gaps: Vec<f64> = mus
        .iter()
        .map(|&mu| shooting_gap(&d, &sol, &model2_params(0.1, 0.02, mu), &[0, 1, 2, 3, 4, 5]))
        .collect();
    eprintln!("model 2 shooting gaps at mu = {mus:?}: {gaps:?}");
    for w in gaps.windows(2) {
        let slope = (w[0] / w[1]).log2();
        assert!(slope > 1.6, "gaps {gaps:?}: slope {slope:.2} below 2");
    }
}

/// The Kapitza pendulum's leading operator is a Mathieu operator; with the
/// drive's amplitude as the parameter the hierarchy goes through (and the
/// hanging state is the periodic solution).
#[test]
fn kapitza_goes_through_the_parametric_path() {
    use pendula::solve::{Method, SolveOptions, solve_with};
    let m = crate::model("kapitza_pendulum");
    let d = derive(&m, "exact", 2).unwrap();
    assert!(solve(&d.series, &d.quasilinear).is_err());
    let sol = solve_with(
        &d.series,
        &d.quasilinear,
        &SolveOptions {
            parametric: Some(("alpha".into(), 2)),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(sol.methods[0][0], Method::ParametricSeries { .. }));
    assert!(
        residual(&sol, &d.series).unwrap()[0]
            .iter()
            .all(|t| t.is_zero())
    );
}

/// The closed form of model 2 cut after b^K, against the periodic orbit of
/// the exact equations at a large μ (where the error in 1/μ is far below the
/// error in b): the gap falls like b^(K+1).
#[test]
fn model2_closed_form_error_falls_like_b_to_the_order_plus_one() {
    use pendula::solve::{SolveOptions, solve_below_top};
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 2).unwrap();
    let mu = 400.0;
    for k in [0u32, 1] {
        let sol = solve_below_top(
            &d.series,
            &d.quasilinear,
            &SolveOptions {
                parametric: Some(("b".into(), k)),
                ..Default::default()
            },
        )
        .unwrap();
        let bs = [0.2, 0.1];
        // Φ and Φ' carry the error in b (β and Θ are exact in b)
        let gaps: Vec<f64> = bs
            .iter()
            .map(|&b| shooting_gap(&d, &sol, &model2_params(0.1, b, mu), &[2, 5]))
            .collect();
        let slope = (gaps[0] / gaps[1]).log2();
        eprintln!("K = {k}: gaps {gaps:?} at b = {bs:?}, slope {slope:.2}");
        assert!(
            slope > k as f64 + 0.6,
            "K = {k}: gaps {gaps:?}: slope {slope:.2} below {}",
            k + 1
        );
    }
}

/// Harmonic balance (Hill's method) at numeric parameter values: the Hill
/// block of model 2 solved on the equations with the values substituted; its
/// error estimate is tiny, and the series through μ⁻¹ meets the periodic
/// orbit of the exact equations found by shooting with a gap falling like μ⁻².
#[test]
fn model2_by_harmonic_balance_matches_shooting() {
    use pendula::solve::{Method, SolveOptions, solve_below_top};
    let m = crate::model("spring_body_ellipse");
    let values: Vec<(String, symbolica::atom::Atom)> = [
        ("a", "1/10"),
        ("b", "1/10"),
        ("h", "1"),
        ("G", "1"),
        ("omega_n", "16/5"),
        ("gamma", "1/2"),
        ("sigma", "23/10"),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), pendula::symbolic::parse(v)))
    .collect();
    let d = derive(&m, "exact", 2).unwrap().at_values(&values);
    let options = SolveOptions {
        harmonic_balance: Some(12),
        ..Default::default()
    };
    let sol = solve_below_top(&d.series, &d.quasilinear, &options).unwrap();
    for k in 0..2 {
        match &sol.methods[2][k] {
            Method::HarmonicBalance { harmonics, change } => {
                assert_eq!(*harmonics, 12);
                assert!(*change < 1e-12, "{change}");
            }
            other => panic!("Phi order {k}: {other:?}"),
        }
    }
    let mus = [10.0, 20.0, 40.0];
    let gaps: Vec<f64> = mus
        .iter()
        .map(|&mu| shooting_gap(&d, &sol, &model2_params(0.1, 0.1, mu), &[0, 1, 2, 3, 4, 5]))
        .collect();
    eprintln!("harmonic balance: shooting gaps at mu = {mus:?}: {gaps:?}");
    for w in gaps.windows(2) {
        let slope = (w[0] / w[1]).log2();
        assert!(slope > 1.6, "gaps {gaps:?}: slope {slope:.2} below 2");
    }
}
