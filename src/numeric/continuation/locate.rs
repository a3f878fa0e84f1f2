//! The test functions' changes of sign between two points, their zeros
//! located on the step, and the two guards on a step: a narrow doubling
//! tongue crossed whole, a branch point passed unseen.

use super::circle::TORUS_TOLERANCE;
use super::{Branch, Point, Settings, Spectrum, Tag, Tests, correct, dist, point, z_of};

/// Whether det(M + I) or Krein's discriminant dips through zero and back
/// within the step from `a` to `b` ([`dips`]): a real multiplier through
/// −1 and back, or two pairs off the unit circle and back on it.
pub(super) fn dips_through_zero(p: &Point, a: &Point, b: &Point) -> bool {
    let krein = |q: &Point| q.tests.krein.map(|(d, _)| d);
    let doubling = |q: &Point| q.tests.doubling;
    [dips(p, a, b, doubling), dips(p, a, b, krein)].contains(&true)
}

/// Whether the parabola through the test `g` at `p`, `a`, `b` (on their
/// chord lengths) has its vertex between `a` and `b` on the other side of
/// zero than both.
fn dips(p: &Point, a: &Point, b: &Point, g: impl Fn(&Point) -> Option<f64>) -> bool {
    let (Some(g0), Some(g1), Some(g2)) = (g(p), g(a), g(b)) else {
        return false;
    };
    if g1 * g2 <= 0.0 || g0 * g1 <= 0.0 {
        return false;
    }
    let (za, zb) = (z_of(a), z_of(b));
    let (s0, s1, s2) = (-dist(&z_of(p), &za), 0.0, dist(&za, &zb));
    // Newton's divided differences: g = g0 + d1 (s − s0) + d2 (s − s0)(s − s1)
    let d01 = (g1 - g0) / (s1 - s0);
    let d12 = (g2 - g1) / (s2 - s1);
    let d2 = (d12 - d01) / (s2 - s0);
    if d2 == 0.0 || !d2.is_finite() {
        return false;
    }
    let vertex = 0.5 * (s0 + s1) - d01 / (2.0 * d2);
    if !(vertex > s1 && vertex < s2) {
        return false;
    }
    let at = g0 + d01 * (vertex - s0) + d2 * (vertex - s0) * (vertex - s1);
    at * g1 < 0.0
}

/// The arclength from `a` at which the nearness to a branch point, falling
/// from `p` to `a`, reaches zero by linear extrapolation; `None` where it
/// does not fall (or is not computed: problems that are not square).
pub(super) fn branch_point_ahead(p: &Point, a: &Point) -> Option<f64> {
    let (np, na) = (p.tests.nearness?, a.tests.nearness?);
    let slope = (na - np) / dist(&z_of(p), &z_of(a));
    (slope < 0.0).then(|| na / -slope)
}

/// Whether a branch point ahead of `a` ([`branch_point_ahead`]) lies within
/// the step from `a` to `b` while the branch-point test keeps its sign: the
/// step passed it unseen, as a step from one branch onto the crossing one
/// does.
pub(super) fn crosses_unseen(p: &Point, a: &Point, b: &Point) -> bool {
    let (Some(x), Some(y)) = (a.tests.branch, b.tests.branch) else {
        return false;
    };
    branch_point_ahead(p, a).is_some_and(|d| d < dist(&z_of(a), &z_of(b))) && x * y > 0.0
}

/// The test functions that change sign from `a` to `b` (a pair through
/// the circle an NS, through the axis a Hopf point, as `spectrum` says).
fn changes(a: &Tests, b: &Tests, spectrum: Spectrum) -> Vec<Tag> {
    let flips = |x: f64, y: f64| x * y < 0.0;
    let mut out = Vec::new();
    if flips(a.fold, b.fold) {
        out.push(Tag::Fold);
    }
    if let (Some(x), Some(y)) = (a.branch, b.branch)
        && flips(x, y)
    {
        out.push(Tag::BranchPoint);
    }
    if let (Some(x), Some(y)) = (a.doubling, b.doubling)
        && flips(x, y)
    {
        out.push(Tag::PeriodDoubling);
    }
    // beyond rounding at one end at least: pairs that sit on the circle
    // to 1e-14 flip the sign of the product by chance
    if let (Some((x, n)), Some((y, k))) = (a.torus, b.torus)
        && n == k
        && n > 0
        && flips(x, y)
        && x.abs().max(y.abs()) > TORUS_TOLERANCE
    {
        out.push(match spectrum {
            Spectrum::Multipliers => Tag::NeimarkSacker,
            Spectrum::Eigenvalues => Tag::Hopf,
        });
    }
    if let (Some((x, _)), Some((y, _))) = (a.krein, b.krein)
        && flips(x, y)
    {
        out.push(Tag::Krein);
    }
    out
}

fn test_of(t: &Tests, tag: Tag) -> f64 {
    match tag {
        Tag::Fold => t.fold,
        Tag::BranchPoint => t.branch.unwrap_or(f64::NAN),
        Tag::PeriodDoubling => t.doubling.unwrap_or(f64::NAN),
        Tag::NeimarkSacker | Tag::Hopf => t.torus.map_or(f64::NAN, |(v, _)| v),
        Tag::Krein => t.krein.map_or(f64::NAN, |(v, _)| v),
    }
}

/// Every bifurcation between `a` and `b` (a step of arclength `h` from `a`),
/// located, in order of arclength; `None` where one could not be located.
pub(super) fn locate_all(
    branch: &mut dyn Branch,
    a: &Point,
    b: &Point,
    h: f64,
    s: &Settings,
) -> Option<Vec<Point>> {
    let mut found = Vec::new();
    let tags = match s.located {
        true => changes(&a.tests, &b.tests, s.spectrum),
        false => vec![],
    };
    for tag in tags {
        found.push(locate(branch, a, b, h, tag, s)?);
    }
    found.sort_by(|x, y| x.0.total_cmp(&y.0));
    // a branch turning where another crosses it (a pitchfork seen from its
    // bifurcating branch) is a branch point, not a fold
    let bp: Vec<f64> = found
        .iter()
        .filter(|(_, p)| p.tag == Some(Tag::BranchPoint))
        .map(|(at, _)| *at)
        .collect();
    found.retain(|(at, p)| {
        p.tag != Some(Tag::Fold) || bp.iter().all(|b| (b - at).abs() > 1e-3 * (1.0 + h))
    });
    // two real pairs off the circle (axis) meeting change no stability
    found.retain(|(_, p)| p.tag != Some(Tag::Krein) || p.tests.krein.is_some_and(|(_, on)| on));
    Some(found.into_iter().map(|(_, p)| p).collect())
}

/// The zero of the test function of `tag` on the step from `a`, by the
/// Illinois method on the step's arclength, to 1e-10 (1 + h) in arclength:
/// (its arclength, the point tagged), or `None` where a corrector fails.
fn locate(
    branch: &mut dyn Branch,
    a: &Point,
    b: &Point,
    h: f64,
    tag: Tag,
    s: &Settings,
) -> Option<(f64, Point)> {
    let za = z_of(a);
    let (mut lo, mut hi) = ((0.0, test_of(&a.tests, tag)), (h, test_of(&b.tests, tag)));
    let mut best: Option<(f64, Point)> = None;
    let mut side = 0i32;
    for _ in 0..40 {
        if (hi.0 - lo.0).abs() < 1e-10 * (1.0 + h) {
            break;
        }
        let mut at = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        if !(at > lo.0.min(hi.0) && at < lo.0.max(hi.0)) {
            at = 0.5 * (lo.0 + hi.0);
        }
        let pred: Vec<f64> = za.iter().zip(&a.tangent).map(|(z, t)| z + at * t).collect();
        let p = correct(branch, &pred, &a.tangent, s)
            .and_then(|c| point(c, &a.tangent, s))
            .ok()?;
        let g = test_of(&p.tests, tag);
        if g * lo.1 > 0.0 {
            lo = (at, g);
            if side == -1 {
                hi.1 *= 0.5;
            }
            side = -1;
        } else {
            hi = (at, g);
            if side == 1 {
                lo.1 *= 0.5;
            }
            side = 1;
        }
        best = Some((at, p));
        if g == 0.0 {
            break;
        }
    }
    best.map(|(at, mut p)| {
        p.tag = Some(tag);
        (at, p)
    })
}
