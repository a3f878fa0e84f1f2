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

/// What the hierarchy of each bundled model and variant gives.
enum Expect {
    /// A periodic solution with constant-coefficient operators (damped ones
    /// with cos and sin together): its residual vanishes exactly.
    Solves,
    /// A Hill operator: certified as a series in a parameter in parametric.rs.
    Parametric,
    /// Refused, with this error.
    Refused(&'static str),
}

/// Every bundled model and variant, and what its hierarchy gives.
const HIERARCHIES: &[(&str, &str, Expect)] = &[
    ("bead_on_hoop", "exact", Expect::Refused("no [scaling]")),
    ("coupled_oscillators", "exact", Expect::Solves),
    ("damped_driven_pendulum", "exact", Expect::Solves),
    ("damped_driven_pendulum", "weak", Expect::Solves),
    ("damped_duffing", "exact", Expect::Solves),
    // damping and drive at the cubic term's order: still non-resonant away from Omega = 1
    ("damped_duffing", "weak", Expect::Solves),
    ("damped_duffing", "hard", Expect::Solves),
    ("double_pendulum", "exact", Expect::Solves),
    // no [scaling]: no series, no hierarchy
    ("duffing_free", "exact", Expect::Refused("no [scaling]")),
    // the coupled pairs away from their resonances: non-resonant hierarchies
    ("duffing_pair", "exact", Expect::Solves),
    // its O(1) term q(lam - lam/(1 + x)^2) is not polynomial in x
    (
        "elastic_pendulum",
        "exact",
        Expect::Refused("not a polynomial"),
    ),
    (
        "elliptic_pendulum",
        "b_over_ell",
        Expect::Refused("starts at order -2"),
    ),
    // autonomous: a forcing-free hierarchy (the coupled slow flow near its
    // 2:1 resonance is tests/pipeline/coupled_scales.rs)
    ("elastic_pendulum", "swinging", Expect::Solves),
    ("elliptic_pendulum", "exact", Expect::Solves),
    ("elliptic_pendulum", "paper", Expect::Solves),
    ("elliptic_pendulum", "weak", Expect::Solves),
    // no [scaling]: no series, no hierarchy
    ("kapitza_inverted", "exact", Expect::Refused("no [scaling]")),
    ("kapitza_pendulum", "exact", Expect::Parametric),
    // no [scaling]: no series, no hierarchy
    ("mathieu", "exact", Expect::Refused("no [scaling]")),
    ("quadratic_pair", "exact", Expect::Solves),
    ("simple_pendulum", "exact", Expect::Solves),
    ("spring_body_ellipse", "exact", Expect::Parametric),
    (
        "spring_body_ellipse",
        "h_over_d",
        Expect::Refused("starts at order -1"),
    ),
    ("spring_pendulum_xy", "exact", Expect::Solves),
    ("van_der_pol", "exact", Expect::Refused("no [scaling]")),
    ("self_excited", "exact", Expect::Refused("no [scaling]")),
    (
        "subcritical_oscillator",
        "exact",
        Expect::Refused("no [scaling]"),
    ),
    ("ziegler", "exact", Expect::Refused("no [scaling]")),
    ("damped_mathieu", "exact", Expect::Refused("no [scaling]")),
    ("forced_duffing", "exact", Expect::Refused("no [scaling]")),
    (
        "forced_van_der_pol",
        "exact",
        Expect::Refused("no [scaling]"),
    ),
    // autonomous: a forcing-free hierarchy (its free oscillation is
    // Lindstedt's, tests/pipeline/lindstedt.rs)
    ("van_der_pol_weak", "exact", Expect::Solves),
];

/// The residual certificate of every bundled model and variant whose
/// hierarchy solves with constant-coefficient operators, damped ones
/// included: [μ⁻ᵏ](q'' − Σ μ⁻ᵐ aₘ(q, q', τ)) vanishes identically through
/// order 3 (order 2 for three coordinates). The table above must name every
/// bundled variant, so a new model is certified or said not to be.
#[test]
fn the_solution_satisfies_the_expanded_equations_exactly_through_its_order() {
    let mut listed = 0;
    let mut certified = 0;
    for m in crate::models() {
        let variants: Vec<String> = std::iter::once(m.default_variant.clone())
            .chain(m.variants.keys().cloned())
            .collect();
        for variant in variants {
            let (_, _, expect) = HIERARCHIES
                .iter()
                .find(|(name, v, _)| *name == m.name && *v == variant)
                .unwrap_or_else(|| panic!("{}/{variant} is not in HIERARCHIES", m.name));
            listed += 1;
            let order = if m.coordinates.len() > 2 { 2 } else { 3 };
            let d = derive(&m, &variant, order).unwrap();
            let sol = solve(&d.series, &d.quasilinear);
            match (expect, sol) {
                (Expect::Solves, Ok(sol)) => {
                    assert_eq!(sol.order, order, "{}/{variant}", m.name);
                    let r = residual(&sol, &d.series).unwrap();
                    assert_eq!(r.len(), m.coordinates.len());
                    for (i, rows) in r.iter().enumerate() {
                        assert_eq!(rows.len(), order as usize + 1);
                        for (k, t) in rows.iter().enumerate() {
                            assert!(
                                t.is_zero(),
                                "{}/{variant}: residual of {} at order {k}: {:?}",
                                m.name,
                                sol.coordinates[i],
                                t.terms
                            );
                        }
                    }
                    certified += 1;
                }
                (Expect::Parametric, Err(PerturbationError::TimeDependentOperator { .. })) => {}
                (Expect::Refused(why), Err(e)) => {
                    assert!(e.to_string().contains(why), "{}/{variant}: {e}", m.name)
                }
                (_, Ok(_)) => panic!("{}/{variant} solved, against the table", m.name),
                (_, Err(e)) => panic!("{}/{variant}: {e}", m.name),
            }
        }
    }
    assert_eq!(
        listed,
        HIERARCHIES.len(),
        "a variant in the table is not bundled"
    );
    let solving = HIERARCHIES
        .iter()
        .filter(|e| matches!(e.2, Expect::Solves))
        .count();
    assert_eq!((certified, solving), (16, 16));
}

/// The damped harmonic solve (cos and sin of a harmonic together) leaves a
/// residual when one of its coefficients is wrong: the certificate above is
/// not blind to the velocity terms.
#[test]
fn a_wrong_damped_coefficient_leaves_a_residual() {
    let m = crate::model("damped_duffing");
    let d = derive(&m, "exact", 2).unwrap();
    let mut sol = solve(&d.series, &d.quasilinear).unwrap();
    assert!(
        residual(&sol, &d.series).unwrap()[0]
            .iter()
            .all(|t| t.is_zero())
    );
    // the sin tau coefficient of X_0 is delta*f/(...): flip its sign
    let c = sol.orders[0][0].terms[&(1, Kind::Sin)].clone();
    sol.orders[0][0].add_term(1, Kind::Sin, -c.clone() - c);
    let r = residual(&sol, &d.series).unwrap();
    assert!(!r[0][0].is_zero());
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
    assert_eq!(exact.len(), 2, "both printed solutions compared");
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
        // the same orbit and multipliers by the hand shooting (RK4 on 4000
        // steps, central differences) on the equation written by hand
        let rhs = |t: f64, y: &[f64; 2]| {
            let mut dy = [0.0; 2];
            crate::hand_written::model1_exact_rhs(t, y, &[omega, 1.0, 5.0], &mut dy);
            dy
        };
        let guess = [0.0, 1.0 / (omega * omega - 1.0)];
        let (y0, mm) = crate::shooting::orbit(&rhs, std::f64::consts::TAU, &guess, (4000, 1e-10));
        let by_hand = mm.complex_eigenvalues();
        for z in &orbit.multipliers {
            let nearest = by_hand
                .iter()
                .map(|w| (w.re - z.re).hypot(w.im - z.im))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-6, "Omega = {omega}: {z} against {by_hand:?}");
        }
        let gap = (0..2)
            .map(|i| (y0[i] - orbit.initial[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            gap < 1e-8,
            "Omega = {omega}: {y0:?} against {:?}",
            orbit.initial
        );
        let largest = crate::shooting::moduli(&mm)[0];
        assert!((largest - orbit.largest()).abs() < 1e-6, "{largest}");
        if !expect_stable {
            // the figures the docs quote (docs/commands.md, docs/findings.md)
            // against the hand shooting's
            let mut re: Vec<f64> = by_hand.iter().map(|z| z.re).collect();
            re.sort_by(f64::total_cmp);
            assert!(
                (re[0] + 1.854).abs() < 5e-4 && (re[1] + 0.539).abs() < 5e-4,
                "{re:?}"
            );
        }
        // the same question by a long integration of a perturbed orbit
        crate::confirm_verdict(
            sys.as_mut(),
            std::f64::consts::TAU,
            &orbit,
            &format!("Omega = {omega}"),
        );
    }
}
