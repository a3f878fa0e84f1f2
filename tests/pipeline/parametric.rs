//! Operators with periodic coefficients (Hill equations): the parametric path
//! (a series in the parameter the periodic coefficient vanishes with) and
//! harmonic balance at values, each against a solution computed here: a
//! harmonic balance written in the test, the next order of the closed form,
//! and the periodic orbit of the exact equations found by shooting.

use pendula::derive::derive;
use pendula::solve::fourier::{Trig, eval_harmonics};
use pendula::solve::{
    Method, PerturbationError, SolveOptions, residual, solve, solve_below_top,
    solve_fixing_constants, solve_with,
};
use pendula::symbolic::eval;
use std::collections::HashMap;

fn values(pairs: &[(&str, f64)]) -> HashMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn parametric(name: &str, k: u32) -> SolveOptions {
    SolveOptions {
        parametric: Some((name.into(), k)),
        ..Default::default()
    }
}

/// Value of a trigonometric polynomial at τ.
fn at(t: &Trig, tau: f64, env: &HashMap<String, f64>) -> f64 {
    eval_harmonics(&t.numeric(env).unwrap(), tau)[0]
}

/// The 2π-periodic solution of X'' + (Ω² + α cos τ) X = f cos τ by harmonic
/// balance, written here: X = Σₙ₌₀ᴴ aₙ cos nτ (no sine terms: the equation is
/// even in τ), cos τ cos mτ = ½ cos |m − 1|τ + ½ cos (m + 1)τ, solved by LU.
fn forced_mathieu_by_harmonic_balance(omega2: f64, alpha: f64, f: f64, h: usize) -> Vec<f64> {
    let mut a = nalgebra::DMatrix::<f64>::zeros(h + 1, h + 1);
    for n in 0..=h {
        a[(n, n)] += omega2 - (n * n) as f64;
    }
    for m in 0..=h {
        a[((m as i64 - 1).unsigned_abs() as usize, m)] += alpha / 2.0;
        if m < h {
            a[(m + 1, m)] += alpha / 2.0;
        }
    }
    let mut rhs = nalgebra::DVector::<f64>::zeros(h + 1);
    rhs[1] = f;
    a.lu().solve(&rhs).unwrap().iter().copied().collect()
}

/// A forced Mathieu oscillator (tests/models/forced_mathieu.toml): the
/// hierarchy meets a Hill operator at O(1) and is solved as a series in α.
/// Through α^K the O(1) solution differs from the harmonic balance written
/// here by about the first omitted term (the α^(K+1) term of the next
/// solve), falling like α^(K+1); the residual certificate through μ⁻²
/// (the cubic term enters there) falls like α^(K+1) too.
#[test]
fn forced_mathieu_through_the_parametric_path_meets_harmonic_balance() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/forced_mathieu.toml");
    let m = pendula::Model::load(&path).unwrap();
    let d = derive(&m, "exact", 2).unwrap();
    let err = solve(&d.series, &d.quasilinear).unwrap_err();
    assert!(
        matches!(&err, PerturbationError::TimeDependentOperator { coordinate, .. } if coordinate == "X"),
        "{err}"
    );
    let (omega2, f) = (1.7f64 * 1.7, 1.0);
    let env = |alpha: f64| {
        values(&[
            ("Omega", 1.7),
            ("alpha", alpha),
            ("beta3", 0.8),
            ("f", f),
            ("mu", 10.0),
        ])
    };
    // the O(1) solution's largest gap to the harmonic balance, over τ
    let gap = |x0: &Trig, alpha: f64| -> f64 {
        let hb = forced_mathieu_by_harmonic_balance(omega2, alpha, f, 40);
        (0..32)
            .map(|j| {
                let tau = j as f64 * std::f64::consts::TAU / 32.0;
                let want: f64 = hb
                    .iter()
                    .enumerate()
                    .map(|(n, a)| a * (n as f64 * tau).cos())
                    .sum();
                (at(x0, tau, &env(alpha)) - want).abs()
            })
            .fold(0.0, f64::max)
    };
    let sols: Vec<_> = (0..=3)
        .map(|k| solve_with(&d.series, &d.quasilinear, &parametric("alpha", k)).unwrap())
        .collect();
    for (k, sol) in sols.iter().enumerate().take(3) {
        let series = Method::ParametricSeries {
            parameter: "alpha".into(),
            order: k as u32,
        };
        assert_eq!(sol.methods, vec![vec![series; 3]], "K = {k}");
        let x0 = &sol.orders[0][0];
        let (e1, e2) = (gap(x0, 0.2), gap(x0, 0.1));
        let slope = (e1 / e2).log2();
        // the first omitted term, from the solve one power of α further
        let next = sols[k + 1].orders[0][0].add(&x0.scale(&symbolica::atom::Atom::num(-1)));
        let omitted = (0..32)
            .map(|j| at(&next, j as f64 * std::f64::consts::TAU / 32.0, &env(0.1)).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "K = {k}: gaps {e1:e} (alpha = 0.2), {e2:e} (0.1), slope {slope:.2}; first omitted term {omitted:e}"
        );
        assert!(
            (slope - (k as f64 + 1.0)).abs() < 0.3,
            "K = {k}: slope {slope:.2}"
        );
        assert!(
            e2 > 0.5 * omitted && e2 < 1.5 * omitted,
            "K = {k}: gap {e2:e} against the first omitted term {omitted:e}"
        );
    }
    // the residual certificate through mu^-2 at K = 2: every coefficient like alpha^3
    let r = residual(&sols[2], &d.series).unwrap();
    assert_eq!(r[0].len(), 3);
    for (k, t) in r[0].iter().enumerate() {
        // order 0 is cut in alpha; order 1 has no forcing (X_1 = 0 exactly)
        assert_eq!(t.terms.is_empty(), k == 1, "order {k}: {:?}", t.terms);
        for c in t.terms.values() {
            let (r1, r2) = (eval(c, &env(0.02)).unwrap(), eval(c, &env(0.01)).unwrap());
            assert!(
                r1.abs() < 1e-3 && (r1 / r2).log2() > 2.7,
                "order {k}: residual {r1:e} at alpha = 0.02, {r2:e} at 0.01"
            );
        }
    }
}

/// The Kapitza pendulum's leading operator is Mathieu's; unforced, its
/// periodic solution through the parametric path is the hanging state
/// q ≡ 0 at every order, and its residual vanishes exactly.
#[test]
fn kapitza_hanging_state_is_the_parametric_solution_q_equals_zero() {
    let m = crate::model("kapitza_pendulum");
    let d = derive(&m, "exact", 2).unwrap();
    assert!(matches!(
        solve(&d.series, &d.quasilinear),
        Err(PerturbationError::TimeDependentOperator { .. })
    ));
    let sol = solve_with(&d.series, &d.quasilinear, &parametric("alpha", 2)).unwrap();
    assert_eq!(sol.orders[0].len(), 3);
    for (k, t) in sol.orders[0].iter().enumerate() {
        assert!(t.is_zero(), "order {k}: {:?}", t.terms);
        assert!(matches!(sol.methods[0][k], Method::ParametricSeries { .. }));
    }
    assert!(
        residual(&sol, &d.series).unwrap()[0]
            .iter()
            .all(|t| t.is_zero())
    );
}

/// The derivation of model 2 with the values of `p` but μ substituted
/// exactly (as their shortest decimals), for harmonic balance.
fn model2_at(order: i64, p: &HashMap<String, f64>) -> pendula::Derivation {
    let m = crate::model("spring_body_ellipse");
    let values: Vec<(String, symbolica::atom::Atom)> = p
        .iter()
        .filter(|(k, _)| *k != "mu")
        .map(|(k, v)| (k.clone(), pendula::solve::hill::decimal(*v)))
        .collect();
    derive(&m, "exact", order).unwrap().at_values(&values)
}

fn harmonic_balance() -> SolveOptions {
    SolveOptions {
        harmonic_balance: Some(12),
        ..Default::default()
    }
}

/// The initial state of the 2π-periodic orbit of the exact equations found
/// by shooting from the series, minus the series' initial state.
fn shooting_offset(
    d: &pendula::Derivation,
    sol: &pendula::PeriodicSolution,
    params: &HashMap<String, f64>,
) -> Vec<f64> {
    let guess = sol.state_at(0.0, params).unwrap();
    let mut sys = pendula::compile::system::system_for(d, None, params).unwrap();
    let (y0, _) =
        pendula::numeric::floquet::periodic_orbit(sys.as_mut(), std::f64::consts::TAU, &guess)
            .unwrap();
    y0.iter().zip(&guess).map(|(a, b)| a - b).collect()
}

fn largest(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// Model 2 (rigid body on a spring): block by block. β and Θ have constant
/// coefficients; Φ meets β₀(τ) in its O(1) operator (a Hill equation), solved
/// as a series in b; Θ, without restoring term, gains a constant fixed by the
/// zero mean of the next order. The residual certificate: the β and Θ rows
/// vanish exactly, the Φ rows like b³ (the series in b is cut after b²).
#[test]
fn model2_is_solved_block_by_block_with_its_hill_operator_as_a_series_in_b() {
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 2).unwrap();
    let sol = solve_below_top(&d.series, &d.quasilinear, &parametric("b", 2)).unwrap();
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
    let err = solve(&d.series, &d.quasilinear).unwrap_err();
    assert!(
        matches!(&err, PerturbationError::TimeDependentOperator { coordinate, .. } if coordinate == "Phi"),
        "{err}"
    );
    let r = residual(&sol, &d.series).unwrap();
    let mut phi_terms = 0;
    for (i, q) in sol.coordinates.iter().enumerate() {
        assert_eq!(r[i].len(), 2, "{q}: orders 0 and 1");
        for (k, t) in r[i].iter().enumerate() {
            if q != "Phi" {
                assert!(t.is_zero(), "{q} order {k}: residual {t:?}");
                continue;
            }
            // Φ: every coefficient falls like b³
            for c in t.terms.values() {
                let at = |b: f64| eval(c, &crate::model2_params(0.1, b, 2.3, 1.0)).unwrap();
                let (r1, r2) = (at(0.02), at(0.01));
                assert!(
                    r1.abs() < 1e-4 && (r1 / r2).log2() > 2.7,
                    "Phi order {k}: residual {r1:e} at b = 0.02, {r2:e} at 0.01"
                );
                phi_terms += 1;
            }
        }
    }
    assert!(
        phi_terms > 0,
        "the cut series in b leaves a residual in Phi"
    );
}

/// `solve_fixing_constants` solves model 2 through μ⁻ᴺ, finds Θ's constant
/// of order N open, and goes on from that progress to order N + 1, which
/// fixes it: the same solution as the hierarchy solved through N + 1 from
/// the start (`solve_below_top`), which shares none of that progress.
#[test]
fn fixing_constants_from_the_solved_orders_equals_the_solve_from_the_start() {
    let m = crate::model("spring_body_ellipse");
    let options = parametric("b", 1);
    let (d1, d2) = (
        derive(&m, "exact", 1).unwrap(),
        derive(&m, "exact", 2).unwrap(),
    );
    let mut asked = false;
    let resumed = solve_fixing_constants(&d1, &options, None, || {
        asked = true;
        Ok::<_, String>(d2.clone())
    })
    .unwrap()
    .unwrap();
    assert!(
        asked,
        "order 1 leaves Theta's constant open: order 2 is needed"
    );
    let fresh = solve_below_top(&d2.series, &d2.quasilinear, &options).unwrap();
    assert_eq!(resumed.order, 1);
    assert_eq!(resumed.orders, fresh.orders);
    assert_eq!(resumed.methods, fresh.methods);
    assert_eq!(resumed.resonances, fresh.resonances);
    assert_eq!(resumed.notes, fresh.notes);
    assert!(resumed.notes.iter().all(|n| !n.open), "{:?}", resumed.notes);
}

/// Model 2 one order beyond the paper, through μ⁻², certified. The residual
/// certificate with Φ's Hill operator as a series in b through b¹: the β and
/// Θ rows vanish exactly at every order; every coefficient of Φ's rows
/// vanishes with its first derivative in b at b = 0, exactly (it is O(b²)),
/// and some second derivative does not (the cut shows). At b = 0, where the
/// series in b is exact, the closed form against the periodic orbit of the
/// exact equations (shooting): the error of the form through μ⁻² over that
/// through μ⁻¹ falls like μ⁻¹ (halves as μ doubles, 40 → 80 → 160).
#[test]
fn model2_through_mu_to_the_minus_two_is_certified() {
    use pendula::symbolic::{diff, subs};
    use symbolica::atom::AtomCore;
    let m = crate::model("spring_body_ellipse");
    let d3 = derive(&m, "exact", 3).unwrap();
    let sol = solve_below_top(&d3.series, &d3.quasilinear, &parametric("b", 1)).unwrap();
    assert_eq!(sol.order, 2);
    let r = residual(&sol, &d3.series).unwrap();
    let zero = symbolica::atom::Atom::num(0);
    let at_0 = |c: &symbolica::atom::Atom| subs(c, "b", &zero).together();
    let (mut phi_terms, mut cut_shows) = (0, false);
    for (i, q) in sol.coordinates.iter().enumerate() {
        assert_eq!(r[i].len(), 3, "{q}: orders 0 to 2");
        for (k, t) in r[i].iter().enumerate() {
            if q != "Phi" {
                assert!(t.is_zero(), "{q} order {k}: residual {t:?}");
                continue;
            }
            for c in t.terms.values() {
                let slope = diff(c, "b");
                assert!(
                    at_0(c).is_zero() && at_0(&slope).is_zero(),
                    "Phi order {k}: a residual not O(b^2): {c}"
                );
                cut_shows |= !at_0(&diff(&slope, "b")).is_zero();
                phi_terms += 1;
            }
        }
    }
    assert!(
        phi_terms > 0 && cut_shows,
        "the series cut after b leaves an O(b^2) residual in Phi"
    );
    // at b = 0: order 2 against order 1, both against shooting
    let d2 = derive(&m, "exact", 2).unwrap();
    let first = solve_below_top(&d2.series, &d2.quasilinear, &parametric("b", 0)).unwrap();
    let second = solve_below_top(&d3.series, &d3.quasilinear, &parametric("b", 0)).unwrap();
    let ratios: Vec<f64> = [40.0, 80.0, 160.0]
        .iter()
        .map(|&mu| {
            let p = crate::model2_params(0.1, 0.0, 2.3, mu);
            let (e1, e2) = (
                largest(&shooting_offset(&d3, &first, &p)),
                largest(&shooting_offset(&d3, &second, &p)),
            );
            eprintln!("mu = {mu}: error through mu^-1 {e1:e}, through mu^-2 {e2:e}");
            assert!(e2 < e1, "mu = {mu}: {e2:e} not below {e1:e}");
            e2 / e1
        })
        .collect();
    for w in ratios.windows(2) {
        let halving = w[0] / w[1];
        assert!(
            (1.7..2.4).contains(&halving),
            "the ratio of the errors {ratios:?} does not fall like 1/mu"
        );
    }
}

/// Model 2's closed form through μ⁻¹ against the periodic orbit of the exact
/// equations found by shooting from it, at two parameter sets and by both
/// routes through its Hill operator: harmonic balance at a = b = 0.1,
/// σ = 2.3, and the series in b through b² (what `reproduce` uses) at
/// a = 0.15, b = 0.005, σ = 1.7 (b small, so that the cut in b stays below
/// the μ⁻² term). The orbit minus the series is d(μ) = μ⁻² q₂(0) + O(μ⁻³),
/// with q₂ from the harmonic-balance solve one order higher: the Richardson
/// limit 2·160² d(160) − 80² d(80) matches q₂(0) component by component
/// within 3 % of |q₂(0)| (an error in q₁ would leave μ d(μ) finite and
/// miss by a factor μ), and μ² |d(μ)| stays below 1.5 |q₂(0)| for μ ≥ 40.
#[test]
fn model2_series_meets_shooting_to_the_next_order() {
    let sets = [
        ("harmonic balance", crate::model2_params(0.1, 0.1, 2.3, 1.0)),
        (
            "series in b through b^2",
            crate::model2_params(0.15, 0.005, 1.7, 1.0),
        ),
    ];
    let mus = [40.0, 80.0, 160.0];
    for (route, p) in &sets {
        let (d, sol) = if *route == "harmonic balance" {
            let d = model2_at(2, p);
            let sol = solve_below_top(&d.series, &d.quasilinear, &harmonic_balance()).unwrap();
            (d, sol)
        } else {
            let d = derive(&crate::model("spring_body_ellipse"), "exact", 2).unwrap();
            let sol = solve_below_top(&d.series, &d.quasilinear, &parametric("b", 2)).unwrap();
            (d, sol)
        };
        assert_eq!(sol.order, 1);
        // q₂(0), the μ⁻² term, from the solve one order higher
        let d3 = model2_at(3, p);
        let sol2 = solve_below_top(&d3.series, &d3.quasilinear, &harmonic_balance()).unwrap();
        assert_eq!(sol2.order, 2);
        let n = sol2.coordinates.len();
        let mut q2 = vec![0.0; 2 * n];
        for i in 0..n {
            let v = eval_harmonics(&sol2.orders[i][2].numeric(p).unwrap(), 0.0);
            q2[i] = v[0];
            q2[n + i] = v[1];
        }
        let offsets: Vec<Vec<f64>> = mus
            .iter()
            .map(|&mu| {
                let mut pm = p.clone();
                pm.insert("mu".into(), mu);
                shooting_offset(&d, &sol, &pm)
            })
            .collect();
        let scale = largest(&q2);
        eprintln!("model 2, {route}: q2(0) = {q2:?}; offsets {offsets:?}");
        for (o, mu) in offsets.iter().zip(mus) {
            assert!(
                largest(o) * mu * mu < 1.5 * scale,
                "{route}, mu = {mu}: offset {o:?}, q2(0) = {q2:?}"
            );
        }
        for j in 0..2 * n {
            let limit = 2.0 * mus[2].powi(2) * offsets[2][j] - mus[1].powi(2) * offsets[1][j];
            assert!(
                (limit - q2[j]).abs() < 0.03 * scale,
                "{route}, component {j}: Richardson limit {limit:e} against q2(0) = {:e}",
                q2[j]
            );
        }
    }
}

/// The closed form of model 2 cut after b^K, against the periodic orbit of
/// the exact equations at a large μ (where the error in 1/μ is far below the
/// error in b): the gap falls like b^(K+1).
#[test]
fn model2_closed_form_error_falls_like_b_to_the_order_plus_one() {
    let m = crate::model("spring_body_ellipse");
    let d = derive(&m, "exact", 2).unwrap();
    let mu = 400.0;
    for k in [0u32, 1] {
        let sol = solve_below_top(&d.series, &d.quasilinear, &parametric("b", k)).unwrap();
        let bs = [0.2, 0.1];
        // Φ and Φ' carry the error in b (β and Θ are exact in b)
        let gaps: Vec<f64> = bs
            .iter()
            .map(|&b| {
                let o = shooting_offset(&d, &sol, &crate::model2_params(0.1, b, 2.3, mu));
                o[2].abs().max(o[5].abs())
            })
            .collect();
        let slope = (gaps[0] / gaps[1]).log2();
        eprintln!("K = {k}: gaps {gaps:?} at b = {bs:?}, slope {slope:.2}");
        assert!(
            (slope - (k as f64 + 1.0)).abs() < 0.25,
            "K = {k}: gaps {gaps:?}: slope {slope:.2}, not {}",
            k + 1
        );
    }
}

/// Harmonic balance (Hill's method) at numeric parameter values: the Hill
/// block of model 2 solved on the equations with the values substituted, by
/// 12 harmonics and again by 24, the change between them its error estimate.
#[test]
fn model2_by_harmonic_balance_reports_its_error_estimate() {
    let d = model2_at(2, &crate::model2_params(0.1, 0.1, 2.3, 1.0));
    let sol = solve_below_top(&d.series, &d.quasilinear, &harmonic_balance()).unwrap();
    assert_eq!(sol.methods[2].len(), 2);
    for k in 0..2 {
        match &sol.methods[2][k] {
            Method::HarmonicBalance { harmonics, change } => {
                assert_eq!(*harmonics, 12);
                assert!(*change < 1e-12, "{change}");
            }
            other => panic!("Phi order {k}: {other:?}"),
        }
    }
    // beta and Theta have constant coefficients: harmonic at every order
    for i in 0..2 {
        assert!(sol.methods[i].iter().all(|m| *m == Method::Harmonic));
    }
}
