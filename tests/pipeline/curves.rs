//! Curves of bifurcations in two parameters against independent values:
//! Mathieu's transition curves against Hill's method, the damped Mathieu
//! tongue against its first-order closed form, the Duffing oscillator's
//! cusp against its slow flow's.

use super::charts::characteristic;
use pendula::analysis::{
    Condition, ContinuationRequest, Curve, CurveRequest, Family, OrbitProblem, Period, Span,
    Special, continuation, curve,
};
use pendula::numeric::continuation::Tag;
use std::collections::HashMap;

fn problem(name: &str) -> OrbitProblem {
    let m = crate::model(name);
    let d = pendula::derive::derive(&m, &m.default_variant, 0).unwrap();
    OrbitProblem::new(&d).unwrap()
}

fn follow(
    p: &OrbitProblem,
    condition: Condition,
    a: Span,
    b: Span,
    index: usize,
    fixed: &[(&str, f64)],
) -> Curve {
    let fixed: HashMap<String, f64> = fixed.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let mut r = CurveRequest::new(condition, a, b, fixed, Family::Forced(Period::Forcing));
    r.index = index;
    curve(p, &r).unwrap()
}

/// Mathieu's a₀(q), b₁(q), a₁(q), b₂(q), a₂(q) as curves of rest in (a, q),
/// q from 0.5 to 5: multiplier +1 of the period-π map (a₀, b₂, a₂: fold
/// curves of rest) or −1 (b₁, a₁: period doubling), each started from the
/// k-th zero along a at q = 0.5. Every point against Hill's method at its
/// own q, to 1e-8; the curves reach q = 5 with at least 10 points each.
#[test]
fn mathieu_transition_curves_are_hills_characteristic_values() {
    let p = problem("mathieu");
    type Hill = fn(f64) -> f64;
    let curves: [(Condition, usize, Hill); 5] = [
        (Condition::Fold, 1, |q| characteristic(q, true, true)[0]),
        (Condition::Doubling, 1, |q| {
            characteristic(q, false, false)[0]
        }),
        (Condition::Doubling, 2, |q| {
            characteristic(q, true, false)[0]
        }),
        (Condition::Fold, 2, |q| characteristic(q, false, true)[0]),
        (Condition::Fold, 3, |q| characteristic(q, true, true)[1]),
    ];
    for (condition, index, hill) in curves {
        let c = follow(
            &p,
            condition,
            Span::new("a", -8.0, 12.0),
            Span::new("q", 0.5, 5.0),
            index,
            &[],
        );
        assert!(c.rest, "Mathieu's curves are of rest");
        assert!(c.complete(), "{:?} {index}: {}", condition, c.reason());
        assert!(c.points.len() >= 10, "{} points", c.points.len());
        let last = c.points.last().unwrap();
        assert!(
            (last.second - 5.0).abs() < 1e-12,
            "ends at q = {}",
            last.second
        );
        for pt in &c.points {
            let want = hill(pt.second);
            assert!(
                (pt.first - want).abs() < 1e-8,
                "{condition:?} {index} at q = {}: a = {} vs Hill {want}",
                pt.second,
                pt.first
            );
        }
    }
}

/// The first tongue of x'' + c x' + (δ + ε cos t) x = 0 at c = 0.05 in
/// (δ, ε), as the period-doubling curve of rest from its left edge at ε =
/// 0.3 down to its tip and back up its right edge: against the first-order
/// closed form δ = 1/4 ± √(ε² − c²)/2 to 0.15 ε² (the gap is O(ε²)) along
/// both edges, ε > 1.5c; the tip, where the curve turns in ε, at the
/// pumping threshold ε = c to within 2 % (the next order moves it by
/// O(c²)), and nearer c at c = 0.02 relative to c.
#[test]
fn damped_mathieu_tongue_follows_its_first_order_closed_form_to_its_tip() {
    let p = problem("damped_mathieu");
    let mut tips = Vec::new();
    for c in [0.05, 0.02] {
        let t = follow(
            &p,
            Condition::Doubling,
            Span::new("delta", 0.0, 0.6),
            Span::new("eps", 0.3, 0.0),
            1,
            &[("c", c)],
        );
        assert!(t.rest && t.complete(), "{}", t.reason());
        let turns: Vec<_> = t.tagged(Special::Turn).collect();
        assert_eq!(
            turns.len(),
            1,
            "one tip: {:?}",
            t.points
                .iter()
                .map(|p| (p.first, p.second, p.tag))
                .collect::<Vec<_>>()
        );
        let tip = turns[0];
        tips.push((tip.second - c).abs() / c);
        for pt in &t.points {
            let (d, e) = (pt.first, pt.second);
            if e > c * 1.5 {
                let half = (e * e - c * c).sqrt() / 2.0;
                let gap = (d - 0.25).abs() - half;
                assert!(gap.abs() < 0.15 * e * e, "eps {e}: delta {d}, gap {gap:e}");
            }
        }
    }
    assert!(tips[0] < 0.02 && tips[1] < tips[0], "{tips:?}");
}

/// The damped Duffing oscillator x'' + c x' + x + γx³ = F cos(wt), γ = 1:
/// the fold curve in (w, F) from the jump-up fold at F = 5 F₀ (F₀ the
/// closed-form cusp) down to the cusp and back up the jump-down fold. One
/// cusp located, where the fold's quadratic coefficient vanishes, against
/// the first-order slow flow's w = 1 + √3c/2, F² = 32c³/(9√3γ): relative gaps
/// in w − 1 (below 2 %) and F (below 5 %) at c = 0.02 that halve at c = 0.01
/// (first order: they are O(c)). Independently, the one-parameter response
/// in w has two folds at 1.02 times the cusp's F and none at 0.98 times.
#[test]
fn duffing_fold_curve_has_the_slow_flows_cusp() {
    let p = problem("forced_duffing");
    let mut gaps = Vec::new();
    for c in [0.02, 0.01] {
        let f0 = (32.0 * c * c * c / (9.0 * 3f64.sqrt())).sqrt();
        let w0 = 1.0 + 3f64.sqrt() * c / 2.0;
        let t = follow(
            &p,
            Condition::Fold,
            Span::new("w", 0.9, 1.6),
            Span::new("F", 5.0 * f0, 0.5 * f0),
            2,
            &[("c", c), ("gamma", 1.0)],
        );
        assert!(!t.rest && t.complete(), "{}", t.reason());
        let cusps: Vec<_> = t.tagged(Special::Cusp).collect();
        assert_eq!(cusps.len(), 1);
        let cp = cusps[0];
        let gap = ((cp.first - 1.0) / (w0 - 1.0) - 1.0, cp.second / f0 - 1.0);
        gaps.push(gap);
        // the one-parameter response on either side of the cusp's F: two
        // folds just above it, none just below
        for (k, folds) in [(1.02, 2), (0.98, 0)] {
            let fixed = [("c", c), ("gamma", 1.0), ("F", k * cp.second)];
            let fixed = fixed.iter().map(|(n, v)| (n.to_string(), *v)).collect();
            let w = (cp.first - 0.01, cp.first + 0.01);
            let mut r = ContinuationRequest::new("w", w, fixed, Family::Forced(Period::Forcing));
            // this close to the cusp the two folds lie within 1e-4 in w
            r.step = Some(1e-4);
            r.max_points = 5000;
            let run = continuation(&p, &r).unwrap();
            assert!(run.complete(), "{}", run.reason());
            let found = run
                .points
                .iter()
                .filter(|p| p.tag == Some(Tag::Fold))
                .count();
            assert_eq!(found, folds, "F = {k} F_cusp at c = {c}");
        }
    }
    // first order: gaps O(c), halved with c
    assert!(gaps[0].0.abs() < 0.02 && gaps[0].1.abs() < 0.05, "{gaps:?}");
    for (g1, g0) in [(gaps[1].0, gaps[0].0), (gaps[1].1, gaps[0].1)] {
        assert!((g1 / g0 - 0.5).abs() < 0.1, "{gaps:?}");
    }
}

/// The forced van der Pol oscillator x'' − ε(1 − x²)x' + x = F cos(wt) near
/// 1:1, ε = 0.1 and 0.05, in (ν, f) = ((w² − 1)/ε, F/ε), against the
/// first-order averaged system (u' = (ε/2)(u(1 − r²/4) − νv), v' =
/// (ε/2)(v(1 − r²/4) + νu + f), written out in the test's comments): its
/// Hopf curve f² = 1/2 + 2ν² (a torus curve of the map) is a neutral saddle
/// for |ν| < 1/2 and meets the saddle-node curve at the Bogdanov–Takens
/// points ν = ±1/2, f = 1 (the map's 1:1 resonances, R1); the saddle-node
/// curve has its cusps at ν = ±1/√3, f = √(32/27).
/// - the NS curve from f = 1.5 down and back: R1 twice, a neutral saddle
///   between them, a torus outside, its turn at ν = 0, f = 1/√2;
/// - the fold curve from f = 1.05 down: R1 at the NS curve's R1 points (two
///   curves followed apart, meeting to 1e-6);
/// - the fold curves from f = 1.05 up: one cusp each;
/// - every gap to first order (in ν and f) below ε/4, and halved at ε =
///   0.05 (first order: it is O(ε)).
#[test]
fn forced_van_der_pol_locking_curves_meet_where_averaging_says() {
    let p = problem("forced_van_der_pol");
    let mut gaps = Vec::new();
    for eps in [0.1, 0.05] {
        let w = |nu: f64| (1.0f64 + eps * nu).sqrt();
        let nu = |w: f64| (w * w - 1.0) / eps;
        let run = |cond, f: (f64, f64), index| {
            let (a, b) = (
                Span::new("w", w(-2.0), w(2.0)),
                Span::new("F", eps * f.0, eps * f.1),
            );
            let c = follow(&p, cond, a, b, index, &[("eps", eps)]);
            assert!(c.complete(), "{}", c.reason());
            c
        };
        let mut gap = 0.0f64;
        // the torus curve
        let ns = run(Condition::Torus, (1.5, 0.5), 1);
        let r1: Vec<_> = ns.tagged(Special::Resonance(1)).collect();
        assert_eq!(r1.len(), 2);
        for r in &r1 {
            gap = gap
                .max((nu(r.first).abs() - 0.5).abs())
                .max((r.second / eps - 1.0).abs());
        }
        let (lo, hi) = (
            r1[0].second.min(r1[1].second),
            r1[0].second.max(r1[1].second),
        );
        for pt in ns.points.iter().filter(|p| p.tag.is_none()) {
            let between = nu(pt.first).abs() < nu(r1[0].first).abs().min(nu(r1[1].first).abs());
            assert_eq!(pt.torus, Some(!between), "at nu = {}", nu(pt.first));
        }
        let turns: Vec<_> = ns.tagged(Special::Turn).collect();
        assert_eq!(turns.len(), 1);
        gap = gap
            .max(nu(turns[0].first).abs())
            .max((turns[0].second / eps - 0.5f64.sqrt()).abs());
        assert!(turns[0].second < lo.min(hi));
        // the saddle-node curve down to the R1 points
        let sn = run(Condition::Fold, (1.05, 0.5), 1);
        let meets: Vec<_> = sn.tagged(Special::Resonance(1)).collect();
        assert_eq!(meets.len(), 2);
        for m in meets {
            let near = r1
                .iter()
                .map(|r| (r.first - m.first).abs() + (r.second - m.second).abs());
            let d = near.fold(f64::INFINITY, f64::min);
            assert!(
                d < 1e-6,
                "R1 of the fold curve {d:e} from the torus curve's"
            );
        }
        // the cusps
        for index in [1, 4] {
            let up = run(Condition::Fold, (1.05, 1.2), index);
            let cusps: Vec<_> = up.tagged(Special::Cusp).collect();
            assert_eq!(cusps.len(), 1, "fold {index}");
            let cp = cusps[0];
            gap = gap
                .max((nu(cp.first).abs() - 1.0 / 3f64.sqrt()).abs())
                .max((cp.second / eps - (32.0f64 / 27.0).sqrt()).abs());
        }
        assert!(gap < 0.25 * eps, "eps {eps}: gap {gap}");
        gaps.push(gap);
    }
    assert!((gaps[1] / gaps[0] - 0.5).abs() < 0.1, "{gaps:?}");
}

/// Model 1's period-doubling tongue near Ω = 1/2 at μ = 5 in (Ω, ν): its
/// two edges followed from the period doublings of the branch at ν = 1
/// down to ν = 0, where they close at one Ω (to 1e-6). Every cell of a
/// 29 × 10 chart over Ω ∈ [0.38, 0.66], ν ∈ [0.1, 1] lies on its side: a
/// period-doubling instability (a real multiplier beyond −1) exactly
/// between the edges at its ν (the curves interpolated linearly there),
/// but for cells within 2 × 10⁻³ in Ω of an edge (the interpolation's
/// reach); at least 240 cells judged.
#[test]
fn model1_doubling_tongue_bounds_every_cell_of_its_chart() {
    use pendula::analysis::{Axis, CellClass, ChartRequest, Start};
    let m = crate::model("elliptic_pendulum");
    let d = pendula::derive::derive(&m, "exact", pendula::export::BUNDLED_ORDER).unwrap();
    let p = OrbitProblem::new(&d).unwrap();
    let fixed = [("mu", 5.0)];
    let edges: Vec<Curve> = [1, 2]
        .map(|k| {
            follow(
                &p,
                Condition::Doubling,
                Span::new("Omega", 0.38, 0.7),
                Span::new("nu", 1.0, 0.0),
                k,
                &fixed,
            )
        })
        .into();
    for e in &edges {
        assert!(e.complete() && !e.rest, "{}", e.reason());
        assert!(e.points.last().unwrap().second.abs() < 1e-12);
    }
    let close = |e: &Curve| e.points.last().unwrap().first;
    assert!(
        (close(&edges[0]) - close(&edges[1])).abs() < 1e-6,
        "{} {}",
        close(&edges[0]),
        close(&edges[1])
    );
    // Ω of an edge at ν, between the two points of the curve around it
    let at = |e: &Curve, nu: f64| {
        let w = e
            .points
            .windows(2)
            .find(|w| (w[0].second - nu) * (w[1].second - nu) <= 0.0)
            .unwrap();
        let t = (nu - w[0].second) / (w[1].second - w[0].second);
        w[0].first + t * (w[1].first - w[0].first)
    };
    let params = d.scaled.parameters.clone();
    let axis = |name: &str, from, to, n| Axis {
        name: name.into(),
        from,
        to,
        n,
    };
    let mut request = ChartRequest::new(
        &params,
        axis("Omega", 0.38, 0.66, 29),
        Some(axis("nu", 0.1, 1.0, 10)),
    )
    .unwrap();
    request.fixed = fixed.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    request.start = Start::Series;
    let chart = pendula::analysis::chart(&p, &request).unwrap();
    let mut judged = 0;
    for c in &chart.cells {
        let nu = c.y.unwrap();
        let (lo, hi) = (at(&edges[0], nu), at(&edges[1], nu));
        if (c.x - lo).abs() < 2e-3 || (c.x - hi).abs() < 2e-3 {
            continue;
        }
        let inside = c.x > lo && c.x < hi;
        let want = if inside {
            CellClass::Unstable
        } else {
            CellClass::Stable
        };
        assert_eq!(
            c.class, want,
            "Omega = {}, nu = {nu}: edges {lo}, {hi}",
            c.x
        );
        judged += 1;
    }
    assert!(judged >= 240, "{judged} cells judged");
}
