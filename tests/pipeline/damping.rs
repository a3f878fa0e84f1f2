//! Dissipation and generalized forces: the bundled damped driven pendulum and
//! damped Duffing oscillator through every stage, against what a textbook or
//! a hand derivation gives.

use pendula::derive::{check, derive};
use pendula::numeric::floquet::floquet;
use pendula::solve::solve;
use std::collections::HashMap;
use std::f64::consts::TAU;

fn values(pairs: &[(&str, f64)]) -> HashMap<String, f64> {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

#[test]
fn damped_models_pass_their_textbook_and_euler_lagrange_checks() {
    for name in ["damped_driven_pendulum", "damped_duffing"] {
        let m = crate::model(name);
        assert!(m.dissipation.is_some() && m.forces.len() == 1, "{name}");
        let d = derive(&m, "exact", 2).unwrap();
        let el = check::euler_lagrange(&d.model, &d.equations);
        let tb = check::textbook(&d.model, &d.accelerations);
        assert!(!el.is_empty() && !tb.is_empty(), "{name}: no check ran");
        for o in el.iter().chain(&tb) {
            assert!(
                o.passed,
                "{name}: {} at {}: {} vs {}",
                o.what, o.point, o.derived, o.expected
            );
        }
    }
}

#[test]
fn the_scaled_damped_pendulum_is_the_physical_one_rewritten() {
    // by hand: theta = Theta/mu, tau = omega t, g = Omega^2 ell omega^2,
    // c = delta M ell^2 omega, F = f M ell^2 omega^2/mu in
    // M ell^2 theta'' + c theta' + M g ell sin(theta) = F cos(omega t) give
    // Theta'' = f cos(tau) - delta Theta' - Omega^2 mu sin(Theta/mu)
    let m = crate::model("damped_driven_pendulum");
    let d = derive(&m, "exact", 3).unwrap();
    let s = &d.scaled;
    for (k, (th, thd, tau)) in [(0.7, -0.4, 0.3), (-1.9, 2.2, 4.1), (3.0, 0.1, -2.0)]
        .iter()
        .enumerate()
    {
        let (om, de, f, mu) = (1.3 + 0.1 * k as f64, 0.25, 0.8, 7.0);
        let mut p = values(&[
            ("Omega", om),
            ("delta", de),
            ("f", f),
            ("mu", mu),
            ("Theta", *th),
            ("Theta_t", *thd),
            ("tau", *tau),
        ]);
        let derived = pendula::symbolic::eval(&s.accelerations[0], &p).unwrap();
        let hand = f * tau.cos() - de * thd - om * om * mu * (th / mu).sin();
        assert!(
            (derived - hand).abs() < 1e-12 * (1.0 + hand.abs()),
            "{derived} vs {hand}"
        );
        p.clear();
    }
    // the series: delta Theta' at O(1), the cubic Omega^2 Theta^3/6 at mu^-2
    let q = &d.quasilinear;
    assert_eq!(
        pendula::symbolic::Printer::default()
            .print(&q.damping[0][0], pendula::symbolic::Style::Plain),
        "-delta"
    );
}

#[test]
fn the_damped_linear_response_is_the_textbook_one() {
    // amplitude f/sqrt((Omega^2 - 1)^2 + delta^2), phase tan(phi) = delta/(Omega^2 - 1)
    let m = crate::model("damped_driven_pendulum");
    let d = derive(&m, "exact", 0).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    for (om, de, f) in [(0.6, 0.1, 1.0), (1.4, 0.3, 0.5), (2.5, 1.2, 2.0)] {
        let p = values(&[("Omega", om), ("delta", de), ("f", f), ("mu", 1e9)]);
        // Theta(0) = A, Theta'(0) = B for Theta = A cos(tau) + B sin(tau)
        let y = sol.state_at(0.0, &p).unwrap();
        let (a, b) = (y[0], y[1]);
        let w = om * om - 1.0;
        let amplitude = f / (w * w + de * de).sqrt();
        assert!(
            (a.hypot(b) - amplitude).abs() < 1e-12,
            "{} vs {amplitude}",
            a.hypot(b)
        );
        // Theta = R cos(tau - phi): tan(phi) = B/A
        assert!(
            (b / a - de / w).abs() < 1e-12 * (1.0 + (de / w).abs()),
            "{}",
            b / a
        );
    }
    // at delta = 0 the resonance Omega = 1 stays an error
    let p = values(&[("Omega", 1.0), ("delta", 0.0), ("f", 1.0), ("mu", 10.0)]);
    let e = sol.check_parameters(&p).unwrap_err().to_string();
    assert!(e.contains("Omega") && e.contains("delta"), "{e}");
    // with delta > 0 Omega = 1 is near, not at, a resonance
    let p = values(&[("Omega", 1.0), ("delta", 0.2), ("f", 1.0), ("mu", 10.0)]);
    assert!(sol.check_parameters(&p).is_ok());
}

#[test]
fn duffing_forced_response_from_the_series_matches_the_periodic_orbit() {
    // X'' + delta X' + Omega^2 X + beta3 X^3/mu^2 = f cos(tau): the series through
    // mu^-2 against shooting, over driving frequencies that avoid Omega = 1 and
    // the superharmonic Omega = 3; the gap falls like mu^-4 (odd orders vanish)
    let m = crate::model("damped_duffing");
    let d = derive(&m, "exact", 2).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    for om in [0.4, 0.7, 1.6, 2.2] {
        let mut gaps = Vec::new();
        for mu in [8.0, 16.0] {
            let p = values(&[
                ("Omega", om),
                ("delta", 0.3),
                ("beta3", 1.0),
                ("f", 1.0),
                ("mu", mu),
            ]);
            sol.check_parameters(&p).unwrap();
            let y0 = sol.state_at(0.0, &p).unwrap();
            let mut sys = pendula::compile::system::system_for(&d, None, &p).unwrap();
            let orbit = floquet(sys.as_mut(), TAU, &y0).unwrap();
            // damped: every multiplier inside the unit circle, product exp(-2 pi delta)
            assert!(orbit.largest() < 1.0, "{:?}", orbit.multipliers);
            let prod = orbit
                .multipliers
                .iter()
                .fold(nalgebra::Complex::new(1.0, 0.0), |a, z| a * z);
            let liouville = (-0.3 * TAU).exp();
            assert!(
                (prod.re - liouville).abs() < 1e-9 && prod.im.abs() < 1e-9,
                "{prod} vs {liouville}"
            );
            let gap = orbit
                .initial
                .iter()
                .zip(&y0)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            gaps.push(gap);
        }
        let slope = (gaps[1] / gaps[0]).log2();
        assert!(
            gaps[1] < 2e-3 && slope < -3.5,
            "Omega = {om}: gaps {gaps:?}, slope {slope}"
        );
    }
}

#[test]
fn damped_pendulum_multipliers_obey_liouville() {
    // det(monodromy) = exp(integral of tr(df/dy)) = exp(-2 pi delta)
    let m = crate::model("damped_driven_pendulum");
    let d = derive(&m, "exact", 2).unwrap();
    let sol = solve(&d.series, &d.quasilinear).unwrap();
    for de in [0.05, 0.4] {
        let p = values(&[("Omega", 1.7), ("delta", de), ("f", 1.0), ("mu", 5.0)]);
        let y0 = sol.state_at(0.0, &p).unwrap();
        let mut sys = pendula::compile::system::system_for(&d, None, &p).unwrap();
        let orbit = floquet(sys.as_mut(), TAU, &y0).unwrap();
        let prod = orbit
            .multipliers
            .iter()
            .fold(nalgebra::Complex::new(1.0, 0.0), |a, z| a * z);
        let expected = (-de * TAU).exp();
        assert!(
            (prod.re / expected - 1.0).abs() < 1e-8 && prod.im.abs() < 1e-9,
            "{prod} vs {expected}"
        );
        assert!(orbit.stable(0.0), "damped: {:?}", orbit.multipliers);
    }
}
