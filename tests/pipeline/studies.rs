//! The paper's model-2 studies: the four cases (verdicts confirmed by long
//! integrations, Θ = Φ = 0 in case iv), an unstable orbit of the chart, and
//! the drawing of the motion against the model's geometry.

use pendula::compile::system::Native;
use pendula::numeric::floquet::floquet;
use pendula::paper::model2::{ClosedForm, ORDER, PARAMETRIC, exact_module, load_cases, run_case};
use std::collections::HashMap;
use std::f64::consts::TAU;

#[test]
fn model2_cases_verdicts_hold_over_long_integrations() {
    let m = crate::model("spring_body_ellipse");
    let cases = load_cases(&m)
        .unwrap()
        .expect("the bundled cases of model 2");
    assert_eq!(cases.list.len(), 4, "cases (i)-(iv)");
    let mut cf = ClosedForm::new(&m, ORDER, PARAMETRIC).unwrap();
    let exact = exact_module(&m).unwrap();
    assert_eq!(
        cases.mu,
        [2500.0, 20.0],
        "the values of mu the cases are run at"
    );
    for (mu, case) in cases
        .mu
        .iter()
        .flat_map(|mu| cases.list.iter().map(move |c| (*mu, c)))
    {
        let run = run_case(&mut cf, exact, case, mu, "mu").unwrap();
        // the orbit continues from the series: close to it (at mu = 20 the
        // series' error in 1/mu, at mu = 2500 its cut after b^2, are below 1e-2)
        assert!(
            run.gap.iter().all(|g| *g < 1e-2),
            "case {}, mu = {mu}: {:?}",
            case.name,
            run.gap
        );
        // at mu = 2500 the error in 1/mu is negligible and what is left is
        // the cut of Phi's Hill operator after b^2: below 1e-8 at b = 0
        // (case i, nothing cut), of order b^3 = 8e-3 at b = 0.2 (case ii)
        let largest = run.gap.iter().cloned().fold(0.0, f64::max);
        match (mu, case.name.as_str()) {
            (2500.0, "i") => assert!(largest < 1e-8, "case i: {:?}", run.gap),
            (2500.0, "ii") => assert!((1e-3..1e-2).contains(&run.gap[2]), "case ii: {:?}", run.gap),
            _ => {}
        }
        assert!(
            run.floquet.stable(1e-6),
            "case {}, mu = {mu}: {:?}",
            case.name,
            run.floquet.multipliers
        );
        // a conservative system: the multipliers' product is 1 (Liouville)
        let p = run
            .floquet
            .multipliers
            .iter()
            .fold(nalgebra::Complex::new(1.0, 0.0), |a, z| a * z);
        assert!((p.re - 1.0).abs() < 1e-8 && p.im.abs() < 1e-8, "{p}");
        let params: HashMap<String, f64> = run.params.clone().into_iter().collect();
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&params).unwrap(),
        };
        crate::confirm_verdict(
            &mut sys,
            TAU,
            &run.floquet,
            &format!("case {}, mu = {mu}", case.name),
        );
        if case.values["a"] == 0.0 {
            // case (iv): the body hangs straight, Theta = Phi = 0
            for p in run.series.iter().chain(&run.orbit).chain(&run.rk4) {
                for k in [1, 2, 4, 5] {
                    assert!(
                        p.1[k].abs() < 1e-12,
                        "case {}, mu = {mu}: {:?}",
                        case.name,
                        p.1
                    );
                }
            }
        } else {
            assert!(run.orbit.iter().any(|p| p.1[1].abs() > 1e-3), "Theta moves");
        }
    }
}

#[test]
fn model2_orbit_in_the_principal_tongue_is_unstable_and_a_perturbation_grows_like_its_multiplier() {
    let m = crate::model("spring_body_ellipse");
    let mut cf = ClosedForm::new(&m, ORDER, PARAMETRIC).unwrap();
    let exact = exact_module(&m).unwrap();
    let p = crate::model2_params(0.1, 0.3, 0.6, 20.0);
    let guess = cf.state(0.0, &p).unwrap();
    let mut sys = Native {
        compiled: exact,
        params: exact.param_vector(&p).unwrap(),
    };
    let orbit = floquet(&mut sys, TAU, &guess).unwrap();
    let lambda = orbit.largest();
    assert!(lambda > 1.2, "|lambda|max = {lambda}");
    let d: f64 = orbit
        .initial
        .iter()
        .zip(&guess)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d < 0.05, "the orbit continues from the series: {d}");
    crate::confirm_verdict(&mut sys, TAU, &orbit, "sigma = 0.6, b = 0.3");
}

#[test]
fn motion_drawing_of_model2_keeps_the_spring_and_arm_lengths() {
    let m = crate::model("spring_body_ellipse");
    let scaled = crate::model2_params(0.2, 0.1, 2.3, 20.0);
    let phys = pendula::paper::motion::physical_values(&m, &scaled, &[("omega", 1.0), ("M", 1.0)])
        .unwrap();
    assert!((phys["d"] - 20.0).abs() < 1e-12, "d = mu h");
    // an arbitrary state: beta, Theta, Phi and velocities
    let state = vec![0.3, 4.0, -6.0, 0.0, 0.0, 0.0];
    let fig = pendula::paper::motion::motion_figure(
        &m,
        "test".into(),
        &scaled,
        &pendula::paper::model2::report::SKETCH,
        |_| Ok(state.clone()),
    )
    .unwrap();
    let dist = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).hypot(p.1 - q.1);
    for s in &fig.snapshots {
        // spring: anchor -> end, length d + beta; arm: end -> centre, length h
        assert!((dist(s.anchor, s.links[0]) - 20.3).abs() < 1e-9, "{s:?}");
        assert!((dist(s.links[0], s.body) - 1.0).abs() < 1e-9, "{s:?}");
        // the spring's angle from the vertical is theta = Theta/mu (gravity down)
        let (dx, dy) = (s.links[0].0 - s.anchor.0, s.links[0].1 - s.anchor.1);
        assert!((dx.atan2(-dy) - 0.2).abs() < 1e-9, "{dx} {dy}");
    }
    // the suspension point on the ellipse (a cos tau, b sin tau)
    for p in &fig.anchor_path {
        assert!(((p.0 / 0.2).powi(2) + (p.1 / 0.1).powi(2) - 1.0).abs() < 1e-9);
    }
}

/// Model 2 at μ = 10 has two coexisting 2π-periodic orbits. Newton from
/// the closed-form series finds the one that continues in μ, without a
/// bifurcation, from μ = 40, where the orbit is the series' to its first
/// omitted term (`tests/cli/stability.rs`
/// `model2_stability_finds_the_orbit_the_harmonic_balance_series_describes`:
/// the gap through μ⁻¹ within 1.5 times the μ⁻² term); at μ = 10 itself the
/// series converges too slowly for that bound (Φ(0)'s terms fall by only
/// 0.75–0.9 past μ⁻²). Newton from rest finds another orbit, far from the
/// series. Both verdicts (stable, unstable) are confirmed by long
/// integrations of the perturbed orbits.
#[test]
fn model2_newton_from_rest_and_from_the_series_at_mu_10() {
    use pendula::analysis::{ContinuationRequest, Family, OrbitProblem, Period, continuation};
    let m = crate::model("spring_body_ellipse");
    let mut cf = ClosedForm::new(&m, ORDER, PARAMETRIC).unwrap();
    let exact = exact_module(&m).unwrap();
    let p = crate::model2_params(0.1, 0.1, 2.3, 10.0);
    let guess = cf.state(0.0, &p).unwrap();
    let mut sys = Native {
        compiled: exact,
        params: exact.param_vector(&p).unwrap(),
    };
    let from_series = floquet(&mut sys, TAU, &guess).unwrap();
    let from_rest = floquet(&mut sys, TAU, &[0.0; 6]).unwrap();
    // the branch from the series at mu = 40 down to mu = 10
    let d = pendula::derive(&m, &m.default_variant, 0).unwrap();
    let problem = OrbitProblem::new(&d).unwrap();
    let mut fixed = crate::model2_params(0.1, 0.1, 2.3, 0.0);
    fixed.remove("mu");
    let family = Family::Forced(Period::Forcing);
    let run = continuation(
        &problem,
        &ContinuationRequest::new("mu", (40.0, 10.0), fixed, family),
    )
    .unwrap();
    assert!(run.complete(), "{}", run.stop);
    assert!(
        run.points.iter().all(|q| q.tag.is_none()),
        "a bifurcation on the way"
    );
    let last = run.points.last().unwrap();
    assert!((last.value - 10.0).abs() < 1e-9, "{}", last.value);
    let gap = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let continued = gap(&last.state, &from_series.initial);
    assert!(
        continued < 1e-7,
        "the branch ends {continued:e} from Newton's orbit"
    );
    // from rest: another orbit (measured Phi(0) = -0.77), not that branch's end
    assert!(
        gap(&from_rest.initial, &from_series.initial) > 0.5,
        "{:?}",
        from_rest.initial
    );
    assert!(from_series.stable(1e-6), "{:?}", from_series.multipliers);
    assert!(!from_rest.stable(1e-6), "{:?}", from_rest.multipliers);
    crate::confirm_verdict(&mut sys, TAU, &from_series, "model 2 from the series");
    crate::confirm_verdict(&mut sys, TAU, &from_rest, "model 2 from rest");
}
