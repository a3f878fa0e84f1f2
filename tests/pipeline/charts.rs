//! The stability charts' claims, from the charts' own data: the tongues the
//! report names (model 1 at ν = 1; model 2 at b = 0.3), edge by edge to the
//! grid's resolution, and one edge of each located independently here by
//! bisection on the trace of the monodromy matrix (a period doubling: a
//! multiplier through −1, tr M + 2 changes sign for a 2×2 Hamiltonian map)
//! or on det(M + I), and again by the period doubling that pseudo-arclength
//! continuation (its own test function and locator) tags: the two agree to
//! 1e-5.

use pendula::analysis::{ContinuationRequest, Family, OrbitProblem, Period, continuation};
use pendula::compile::system::Native;
use pendula::numeric::continuation::Tag;
use pendula::numeric::floquet::periodic_orbit;
use pendula::report::figures::StabilityCell;
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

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

/// The period doublings continuation tags on the branch of `model`'s
/// 2π-periodic orbits from `from` to `to` in `vary`, the others `fixed`
/// (Newton's first start: the closed-form series).
fn continued_doublings(
    model: &pendula::Model,
    vary: &str,
    (from, to): (f64, f64),
    fixed: std::collections::HashMap<String, f64>,
) -> Vec<f64> {
    let d = pendula::derive(model, &model.default_variant, 0).unwrap();
    let problem = OrbitProblem::new(&d).unwrap();
    let family = Family::Forced(Period::Forcing);
    let mut request = ContinuationRequest::new(vary, (from, to), fixed, family);
    request.step = Some((to - from).abs() / 40.0);
    let run = continuation(&problem, &request).unwrap();
    run.points
        .iter()
        .filter(|p| p.tag == Some(Tag::PeriodDoubling))
        .map(|p| p.value)
        .collect()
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
    let axis = |name: &str, from, to, n| pendula::Axis {
        name: name.into(),
        from,
        to,
        n,
    };
    // Omega = 0.05 + 0.025 i, i < 100; nu = 0.95 and 1
    let (omegas, nus) = (axis("Omega", 0.05, 2.525, 100), axis("nu", 0.95, 1.0, 2));
    let chart = pendula::paper::study::stability_grid(&m, 5.0, omegas, nus).unwrap();
    assert_eq!(chart.y[1], 1.0);
    let runs = unstable_runs(&chart.x, &chart.values[1]);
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
    let edge = bisect(0.400, 0.425, 1e-9, trace);
    eprintln!("model 1: the tongue's left edge at Omega = {edge:.9}");
    assert!(edge > 0.400 && edge < 0.425, "{edge}");
    // the second method: the period doubling continuation in Omega tags
    let fixed = [("mu".to_string(), 5.0), ("nu".to_string(), 1.0)].into();
    let doublings = continued_doublings(&m, "Omega", (0.38, 0.45), fixed);
    eprintln!("model 1: continuation's period doublings {doublings:?}");
    assert_eq!(doublings.len(), 1, "{doublings:?}");
    assert!(
        (doublings[0] - edge).abs() < 1e-5,
        "continuation {} against bisection {edge}",
        doublings[0]
    );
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
    use pendula::paper::model2::{ClosedForm, ORDER, PARAMETRIC, exact_module, stability_chart};
    let m = crate::model("spring_body_ellipse");
    let mut cf = ClosedForm::new(&m, ORDER, PARAMETRIC).unwrap();
    let exact = exact_module(&m).unwrap();
    let base: BTreeMap<String, f64> = crate::model2_params(0.1, 0.3, 2.3, 20.0)
        .into_iter()
        .collect();
    let axis = |name: &str, from, to, n| pendula::Axis {
        name: name.into(),
        from,
        to,
        n,
    };
    // sigma = 0.2 + 0.0125 i, i < 225; b = 0.22, 0.24, ..., 0.30
    let grid = (axis("sigma", 0.2, 3.0, 225), axis("b", 0.22, 0.30, 5));
    let figure = (String::new(), (String::new(), String::new()), Vec::new());
    let chart = stability_chart(&m, &base, grid, 0.5, figure).unwrap();
    let (sigmas, bs, values) = (chart.x, chart.y, chart.values);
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
    // the principal tongue's left edge: a pair of multipliers of the 6x6
    // symplectic map meets at -1 and leaves the circle along the negative
    // axis, so det(M + I) = prod(1 + lambda) goes from > 0 ((1 + e^{i t})(1 +
    // e^{-i t}) = 2 + 2 cos t) to < 0 ((1 - r)(1 - 1/r)): bisection on it
    let det_m_plus_i = move |sigma: f64| {
        let p = crate::model2_params(0.1, 0.3, sigma, 20.0);
        let guess = cf.state(0.0, &p).unwrap();
        let mut sys = Native {
            compiled: exact,
            params: exact.param_vector(&p).unwrap(),
        };
        let o = pendula::numeric::floquet::floquet(&mut sys, TAU, &guess).unwrap();
        let (mut re, mut im) = (1.0, 0.0);
        for l in &o.multipliers {
            (re, im) = (re * (1.0 + l.re) - im * l.im, re * l.im + im * (1.0 + l.re));
        }
        assert!(im.abs() < 1e-9 * re.abs().max(1.0), "{re} + {im} i");
        re
    };
    let edge = bisect(0.5375, 0.55, 1e-9, det_m_plus_i);
    eprintln!("model 2: the principal tongue's left edge at sigma = {edge:.9}");
    assert!(edge > 0.5375 && edge < 0.55, "{edge}");
    // the second method: the period doubling continuation in sigma tags
    let mut fixed = crate::model2_params(0.1, 0.3, 0.0, 20.0);
    fixed.remove("sigma");
    let doublings = continued_doublings(&m, "sigma", (0.50, 0.60), fixed);
    eprintln!("model 2: continuation's period doublings {doublings:?}");
    let nearest = doublings
        .iter()
        .copied()
        .min_by(|a, b| (a - edge).abs().total_cmp(&(b - edge).abs()))
        .expect("a period doubling between sigma = 0.50 and 0.60");
    assert!(
        (nearest - edge).abs() < 1e-5,
        "continuation {nearest} against bisection {edge}"
    );
}

/// Characteristic values of Mathieu's equation by Hill's method, written
/// here: the eigenvalues of the tridiagonal recurrences of the Fourier
/// coefficients (DLMF 28.4), truncated at 40 terms. `even` (cos) or odd
/// (sin), `period_pi` (harmonics 2r) or 2π (harmonics 2r + 1); ascending.
pub(super) fn characteristic(q: f64, cos: bool, period_pi: bool) -> Vec<f64> {
    let n = 40;
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    for r in 0..n {
        let k = if period_pi { 2 * r } else { 2 * r + 1 } as f64;
        m[(r, r)] = k * k;
        if r + 1 < n {
            m[(r, r + 1)] = q;
            m[(r + 1, r)] = q;
        }
    }
    match (cos, period_pi) {
        // ce_2n: A0 couples to A2 with weight 2: symmetrised by sqrt(2)
        (true, true) => {
            m[(0, 1)] = 2f64.sqrt() * q;
            m[(1, 0)] = 2f64.sqrt() * q;
        }
        // se_2n: harmonics 2, 4, ...: drop the r = 0 row
        (false, true) => {
            m = m.remove_row(0).remove_column(0);
        }
        (true, false) => m[(0, 0)] += q,
        (false, false) => m[(0, 0)] -= q,
    }
    let mut e: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

/// The chart of Mathieu's equation over (a, q) is the Ince–Strutt diagram.
/// Hill's method here agrees with DLMF's power series (28.6.1–28.6.5) at
/// q = 0.1; at q = 0.5, 1, 2 each boundary a₀, b₁, a₁, b₂, a₂, located by
/// bisection on tr M ∓ 2 of the library's monodromy matrix over the period
/// π, agrees with Hill's method to 1e-6; and every cell of `pendula
/// chart`'s grid farther than one step from a boundary is stable exactly
/// where a lies in (a₀, b₁) ∪ (a₁, b₂) ∪ (a₂, b₃).
#[test]
fn mathieu_chart_is_the_ince_strutt_diagram() {
    use pendula::analysis::orbit::Period;
    use pendula::analysis::{Axis, CellClass, ChartRequest, OrbitProblem, Start};
    let values = |q: f64| {
        (
            characteristic(q, true, true),
            characteristic(q, false, false),
            characteristic(q, true, false),
            characteristic(q, false, true),
        )
    };
    // DLMF 28.6.1-28.6.5 at q = 0.1
    let q = 0.1f64;
    let series = [
        -q * q / 2.0 + 7.0 * q.powi(4) / 128.0 - 29.0 * q.powi(6) / 2304.0,
        1.0 - q - q * q / 8.0 + q.powi(3) / 64.0 - q.powi(4) / 1536.0 - 11.0 * q.powi(5) / 36864.0,
        1.0 + q - q * q / 8.0 - q.powi(3) / 64.0 - q.powi(4) / 1536.0 + 11.0 * q.powi(5) / 36864.0,
        4.0 - q * q / 12.0 + 5.0 * q.powi(4) / 13824.0,
        4.0 + 5.0 * q * q / 12.0 - 763.0 * q.powi(4) / 13824.0 + 1002401.0 * q.powi(6) / 79626240.0,
    ];
    let (a_even, b_odd, a_odd, b_even) = values(q);
    let hill = [a_even[0], b_odd[0], a_odd[0], b_even[0], a_even[1]];
    for (h, s) in hill.iter().zip(series) {
        assert!((h - s).abs() < 1e-8, "Hill {h} vs DLMF series {s}");
    }
    // the library's monodromy matrix: bisection on tr M - 2 (period pi) or + 2 (2 pi)
    let m = crate::model("mathieu");
    let d = pendula::derive::derive(&m, "exact", 0).unwrap();
    let problem = OrbitProblem::new(&d).unwrap();
    let trace = |a: f64, q: f64| {
        let p = problem
            .param_vector(&[("a".to_string(), a), ("q".to_string(), q)].into())
            .unwrap();
        let mut sys = problem.system(&p);
        let opts = pendula::numeric::floquet::shooting_options();
        let (_, mm) =
            pendula::numeric::floquet::monodromy(sys.as_mut(), PI, &[0.0, 0.0], &opts).unwrap();
        mm.trace()
    };
    for q in [0.5, 1.0, 2.0] {
        let (a_even, b_odd, a_odd, b_even) = values(q);
        for (want, sign) in [
            (a_even[0], 2.0),
            (b_odd[0], -2.0),
            (a_odd[0], -2.0),
            (b_even[0], 2.0),
            (a_even[1], 2.0),
        ] {
            let got = bisect(want - 0.05, want + 0.05, 1e-9, |a| trace(a, q) - sign);
            assert!(
                (got - want).abs() < 1e-6,
                "q = {q}: boundary {got} vs Hill {want}"
            );
        }
    }
    // the chart's cells against the diagram
    let request = ChartRequest {
        x: Axis {
            name: "a".into(),
            from: -1.0,
            to: 6.0,
            n: 141,
        },
        y: Some(Axis {
            name: "q".into(),
            from: 0.25,
            to: 2.0,
            n: 8,
        }),
        fixed: Default::default(),
        period: Period::Forcing,
        start: Start::Zero,
        limits: pendula::analysis::SURVEY,
        filters: Vec::new(),
        threads: None,
    };
    let chart = pendula::analysis::chart(&problem, &request).unwrap();
    let step = 0.05;
    let mut judged = 0;
    for c in &chart.cells {
        let (a_even, b_odd, a_odd, b_even) = values(c.y.unwrap());
        let bounds = [
            a_even[0], b_odd[0], a_odd[0], b_even[0], a_even[1], b_odd[1],
        ];
        if bounds.iter().any(|b| (c.x - b).abs() < step) {
            continue;
        }
        let stable = (c.x > bounds[0] && c.x < bounds[1])
            || (c.x > bounds[2] && c.x < bounds[3])
            || (c.x > bounds[4] && c.x < bounds[5]);
        let want = if stable {
            CellClass::Stable
        } else {
            CellClass::Unstable
        };
        assert_eq!(
            c.class, want,
            "a = {}, q = {:?}: bounds {bounds:?}",
            c.x, c.y
        );
        judged += 1;
    }
    assert!(judged > 900, "{judged} cells judged");
}

/// Kapitza's inverted pendulum (physical variables, l = g = 1): its chart
/// over (support amplitude A, drive frequency ω) shows the upright
/// stabilised above a boundary ω*(A). In z = ωt/2 the linearised equation
/// is Mathieu's with a = −4g/(lω²), q = 2A/l, so ω*² = −4g/(l a₀(q)), a₀ by
/// Hill's method here. Bisection on tr M − 2 of the library's monodromy
/// matrix finds ω* to 1e-6; every column of the chart changes from unstable
/// to stable once, between the two cells around ω*; and the boundary tends
/// to Kapitza's classical A²ω² = 2gl, lying above it by the factor
/// (ω*/ω_c)² = 1 + 7A²/16 + (49/256 − 29/72)A⁴ + O(A⁶) that DLMF 28.6.1
/// gives (asserted to A⁶ at A = 0.02 … 0.2).
#[test]
fn kapitza_chart_stabilises_the_upright_above_the_classical_bound() {
    use pendula::analysis::{Axis, CellClass, ChartRequest, OrbitProblem, Period, Start};
    let m = crate::model("kapitza_inverted");
    let d = pendula::derive::derive(&m, "exact", 0).unwrap();
    let problem = OrbitProblem::new(&d).unwrap();
    let values = |a: f64, w: f64| -> std::collections::HashMap<String, f64> {
        [("m", 1.0), ("l", 1.0), ("g", 1.0), ("A", a), ("omega", w)]
            .map(|(k, v)| (k.to_string(), v))
            .into()
    };
    let boundary = |a: f64| (-4.0 / characteristic(2.0 * a, true, true)[0]).sqrt();
    let trace = |a: f64, w: f64| {
        let v = values(a, w);
        let p = problem.param_vector(&v).unwrap();
        let period = problem.period(&Period::Forcing, &v).unwrap();
        assert!(
            (period - TAU / w).abs() < 1e-12,
            "the forcing period 2 pi/omega"
        );
        let mut sys = problem.system(&p);
        let opts = pendula::numeric::floquet::shooting_options();
        let (_, mm) =
            pendula::numeric::floquet::monodromy(sys.as_mut(), period, &[0.0, 0.0], &opts).unwrap();
        mm.trace()
    };
    let classical = |a: f64| 2f64.sqrt() / a;
    let mut excess = Vec::new();
    for a in [0.02, 0.05, 0.1, 0.2] {
        let want = boundary(a);
        let got = bisect(0.9 * want, 1.1 * want, 1e-8, |w| trace(a, w) - 2.0);
        assert!(
            (got / want - 1.0).abs() < 1e-6,
            "A = {a}: {got} vs Hill {want}"
        );
        let ratio = (want / classical(a)).powi(2) - 1.0;
        eprintln!(
            "A = {a}: omega* = {want:.6}, classical sqrt(2gl)/A = {:.6}, (omega*/omega_c)^2 - 1 = {ratio:.3e}, 7A^2/16 = {:.3e}",
            classical(a),
            7.0 * a * a / 16.0
        );
        excess.push((a, ratio));
    }
    for (a, r) in &excess {
        // (omega*/omega_c)^2 = 1/(1 - 7q^2/64 + 29q^4/2304 - ...) at q = 2A
        // = 1 + 7A^2/16 + (49/256 - 29/72) A^4 + O(A^6)
        let (a2, a4) = (a * a, a.powi(4));
        let two_terms = 7.0 * a2 / 16.0 + (49.0 / 256.0 - 29.0 / 72.0) * a4;
        assert!(
            (r - two_terms).abs() < a.powi(6),
            "A = {a}: excess {r} vs 7A^2/16 + (49/256 - 29/72) A^4 = {two_terms}"
        );
        // the leading term alone misses by the A^4 term
        assert!((r - 7.0 * a2 / 16.0).abs() > 0.1 * a4, "A = {a}");
    }
    // the chart: each column unstable below the boundary, stable above it
    let request = ChartRequest {
        x: Axis {
            name: "A".into(),
            from: 0.05,
            to: 0.2,
            n: 4,
        },
        y: Some(Axis {
            name: "omega".into(),
            from: 5.0,
            to: 35.0,
            n: 61,
        }),
        fixed: [("m", 1.0), ("l", 1.0), ("g", 1.0)]
            .map(|(k, v)| (k.to_string(), v))
            .into(),
        period: Period::Forcing,
        start: Start::Zero,
        limits: pendula::analysis::SURVEY,
        filters: Vec::new(),
        threads: None,
    };
    let chart = pendula::analysis::chart(&problem, &request).unwrap();
    let (xs, ws) = (request.x.values(), request.y.as_ref().unwrap().values());
    for (i, a) in xs.iter().enumerate() {
        let column: Vec<CellClass> = (0..ws.len())
            .map(|j| chart.cells[j * xs.len() + i].class)
            .collect();
        let first = column
            .iter()
            .position(|c| *c == CellClass::Stable)
            .expect("a stable cell in every column");
        assert!(first > 0, "A = {a}: stable at the lowest frequency");
        assert!(
            column[..first].iter().all(|c| *c == CellClass::Unstable)
                && column[first..].iter().all(|c| *c == CellClass::Stable),
            "A = {a}: {column:?}"
        );
        let want = boundary(*a);
        assert!(
            ws[first - 1] < want && want <= ws[first],
            "A = {a}: the chart's boundary lies in ({}, {}], omega* = {want}",
            ws[first - 1],
            ws[first]
        );
    }
}
