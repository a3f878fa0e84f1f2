//! The stability charts' claims, from the charts' own data: the tongues the
//! report names (model 1 at ν = 1; model 2 at b = 0.3), edge by edge to the
//! grid's resolution, and one edge of each located independently here by
//! bisection on the trace of the monodromy matrix (a period doubling: a
//! multiplier through −1, tr M + 2 changes sign for a 2×2 Hamiltonian map).

use pendula::compile::system::Native;
use pendula::numeric::floquet::periodic_orbit;
use pendula::report::figures::StabilityCell;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// The unstable intervals of a chart row: (first, last) unstable x.
fn unstable_runs(xs: &[f64], row: &[StabilityCell]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut open: Option<usize> = None;
    for (i, c) in row.iter().enumerate() {
        let unstable = matches!(c, StabilityCell::Modulus(x) if *x > 1.0 + 1e-6);
        match (unstable, open) {
            (true, None) => open = Some(i),
            (false, Some(a)) => {
                out.push((xs[a], xs[i - 1]));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(a) = open {
        out.push((xs[a], xs[xs.len() - 1]));
    }
    out
}

/// Bisection on x of g(x) between a and b (g(a), g(b) of opposite signs) to `tol`.
fn bisect(mut a: f64, mut b: f64, tol: f64, mut g: impl FnMut(f64) -> f64) -> f64 {
    let ga = g(a);
    assert!(ga * g(b) < 0.0, "no sign change of g on [{a}, {b}]");
    while b - a > tol {
        let m = 0.5 * (a + b);
        if g(m) * ga > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// Model 1 at μ = 5, ν = 1 on the grid `reproduce` uses (Ω = 0.05 + 0.025 i):
/// the first parametric tongue is Ω = 0.425–0.600, and one more unstable
/// cell is Ω = 1.5; the tongue's left edge, by bisection on tr M + 2, lies
/// between the grid's last stable and first unstable cell.
#[test]
fn model1_chart_tongues_have_the_edges_the_report_names() {
    let m = crate::model("elliptic_pendulum");
    let omegas: Vec<f64> = (0..100).map(|i| 0.05 + 0.025 * i as f64).collect();
    let chart = pendula::paper::study::stability_grid(&m, 5.0, &omegas, &[1.0]).unwrap();
    let runs = unstable_runs(&chart.x, &chart.values[0]);
    eprintln!("model 1, nu = 1: unstable {runs:?}");
    let first = runs
        .iter()
        .find(|r| r.0 < 0.5 && r.1 >= 0.5)
        .expect("a tongue around Omega = 1/2");
    assert!(close(first.0, 0.425) && close(first.1, 0.600), "{first:?}");
    // and one unstable cell, Omega = 1.5, nothing else on the row
    assert_eq!(runs.len(), 2, "{runs:?}");
    assert!(close(runs[1].0, 1.5) && close(runs[1].1, 1.5), "{runs:?}");
    // the left edge by bisection, from the orbit of the exact equation
    let exact = pendula::compile::native::find(&m, "exact").unwrap();
    let trace = |omega: f64| {
        let p = pendula::paper::model1_parameters(omega, 1.0, 5.0);
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&p).unwrap(),
        };
        let guess = [0.0, 1.0 / (omega * omega - 1.0)];
        let (_, mm) = periodic_orbit(&mut sys, TAU, &guess).unwrap();
        mm.trace() + 2.0
    };
    let edge = bisect(0.400, 0.425, 1e-6, trace);
    eprintln!("model 1: the tongue's left edge at Omega = {edge:.6}");
    assert!(edge > 0.400 && edge < 0.425, "{edge}");
    // the README quotes it to four digits
    assert!((edge - 0.4135).abs() < 5e-5, "{edge}");
}

/// Model 2 at μ = 20, a = 0.1 on the grid `reproduce` uses (σ = 0.2 +
/// 0.0125 i, b = 0.02 j): at b = 0.3 Φ's principal tongue is σ =
/// 0.550–0.637 (to the grid, 0.5500–0.6375); near 2σ₀ = 3 (σ₀² =
/// σ²G/(G + γ)) one unstable cell; the principal tongue's left edge by
/// bisection lies between the grid's last stable and first unstable cell.
#[test]
fn model2_chart_tongues_have_the_edges_the_report_names() {
    use pendula::paper::model2::{ClosedForm, ORDER, PARAMETRIC, exact_module, stability_grid};
    let m = crate::model("spring_body_ellipse");
    let mut cf = ClosedForm::new(&m, ORDER, PARAMETRIC).unwrap();
    let exact = exact_module(&m).unwrap();
    let base: BTreeMap<String, f64> = crate::model2_params(0.1, 0.3, 2.3, 20.0)
        .into_iter()
        .collect();
    let sigmas: Vec<f64> = (0..225).map(|i| 0.2 + 0.0125 * i as f64).collect();
    let bs = [0.22, 0.24, 0.26, 0.28, 0.30];
    let values =
        stability_grid(&mut cf, exact, &base, ("sigma", &sigmas), ("b", &bs), 0.5).unwrap();
    let runs: Vec<Vec<(f64, f64)>> = values
        .iter()
        .map(|row| unstable_runs(&sigmas, row))
        .collect();
    eprintln!("model 2, b = {bs:?}: unstable {runs:?}");
    let principal = runs[4]
        .iter()
        .find(|r| r.0 < 0.6 && r.1 > 0.6)
        .expect("the principal tongue at b = 0.3");
    assert!(
        close(principal.0, 0.55) && close(principal.1, 0.6375),
        "{principal:?}"
    );
    // 2 sigma0 = 3 lies at sigma = 1.5 sqrt((G + gamma)/G) = 1.837; the
    // narrow tongue the chart shows near it is one cell, sigma = 1.8000,
    // at b = 0.22, 0.24 and 0.26, and is gone at b = 0.28 and 0.30
    for (j, b) in bs.iter().enumerate() {
        let narrow: Vec<&(f64, f64)> = runs[j].iter().filter(|r| r.0 > 1.5).collect();
        if *b < 0.27 {
            assert!(
                narrow.len() == 1 && close(narrow[0].0, 1.8) && close(narrow[0].1, 1.8),
                "b = {b}: {:?}",
                runs[j]
            );
        } else {
            assert!(narrow.is_empty(), "b = {b}: {:?}", runs[j]);
        }
    }
    // the principal tongue's left edge: a multiplier of the 6x6 map through
    // -1; bisection on the stability verdict of the orbit from the series
    let unstable = move |sigma: f64| {
        let mut p = crate::model2_params(0.1, 0.3, sigma, 20.0);
        p.insert("sigma".into(), sigma);
        let guess = cf.state(0.0, &p).unwrap();
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&p).unwrap(),
        };
        let o = pendula::numeric::floquet::floquet(&mut sys, TAU, &guess).unwrap();
        o.largest() - (1.0 + 1e-6)
    };
    let edge = bisect(0.5375, 0.55, 1e-5, unstable);
    eprintln!("model 2: the principal tongue's left edge at sigma = {edge:.5}");
    assert!(edge > 0.5375 && edge < 0.55, "{edge}");
}
