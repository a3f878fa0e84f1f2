//! The codimension-two points along a curve: each a zero of a test
//! function watched from point to point, located by the Illinois method on
//! the chord between the two points it changes sign between (each trial
//! point corrected back onto the curve).
//!
//! - cusp (CP), on a fold curve: the fold's quadratic coefficient
//!   ⟨p, B(q, q)⟩/2 through zero ([`fold_coefficient`], unit null vectors
//!   oriented from point to point);
//! - fold–flip (LPPD): on a fold curve another multiplier through −1, on a
//!   period-doubling curve one through +1 (Re Π (μ ∓ 1) over the others);
//! - generalized period doubling (GPD): the doubling's cubic coefficient
//!   through zero ([`doubling_coefficient`], forced orbits on one segment);
//! - strong resonances R1–R4: on a Neimark–Sacker curve the pair μμ' = 1 at
//!   e^{±2πi/k}, the test s − 2 cos(2π/k) on its sum s = μ + μ' (R1 and R2
//!   where the pair turns real: the curve goes on as a neutral saddle's);
//!   on a fold curve a second multiplier +1 (R1), on a period-doubling
//!   curve a second −1 (R2);
//! - turn: the curve's tangent along B through zero (an extremum of B: a
//!   tongue's tip).
//!
//! Of volume-preserving orbits (det M = 1 along the whole curve) the
//! multipliers come in pairs μ, 1/μ: a second +1 at a fold, a second −1 at
//! a doubling, always; those tests, and the doubling's cubic coefficient
//! (of a one-dimensional centre manifold, not this double −1), are not
//! watched there.

use super::extended::Extended;
use super::{CurvePoint, Family};
use crate::analysis::AnalysisError;
use crate::numeric::NumericError;
use crate::numeric::continuation::{Point, Settings, point_near};
use crate::numeric::curve::{
    Condition, NullPair, doubling_coefficient, fold_coefficient, others, passes,
};
use crate::numeric::floquet::ShootingError;
use nalgebra::Complex;

/// A codimension-two point on a curve (or its turn in B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Special {
    /// A cusp of a fold curve: the fold's quadratic coefficient vanishes.
    Cusp,
    /// A fold–flip: multipliers +1 and −1 at once.
    FoldFlip,
    /// A generalized period doubling: the doubling's cubic coefficient
    /// vanishes.
    GeneralizedDoubling,
    /// A strong resonance 1:k, k = 1 … 4.
    Resonance(u8),
    /// The curve turns back in its second parameter.
    Turn,
}

impl Special {
    /// The short name: `CP`, `LPPD`, `GPD`, `R1` … `R4`, `turn`.
    pub fn name(self) -> String {
        match self {
            Special::Cusp => "CP".into(),
            Special::FoldFlip => "LPPD".into(),
            Special::GeneralizedDoubling => "GPD".into(),
            Special::Resonance(k) => format!("R{k}"),
            Special::Turn => "turn".into(),
        }
    }

    /// The tests watched along a curve of `condition` (of rest or not).
    pub(super) fn watched(
        condition: Condition,
        rest: bool,
        family: &Family,
        segments: usize,
    ) -> Vec<Special> {
        let mut tests = match condition {
            Condition::Fold if rest => vec![Special::FoldFlip, Special::Resonance(1)],
            Condition::Fold => vec![Special::Cusp, Special::FoldFlip, Special::Resonance(1)],
            Condition::Doubling => {
                let single = matches!(family, Family::Forced(_)) && segments == 1 && !rest;
                let gpd = single.then_some(Special::GeneralizedDoubling);
                gpd.into_iter()
                    .chain([Special::FoldFlip, Special::Resonance(2)])
                    .collect()
            }
            Condition::Torus => (1..=4).map(Special::Resonance).collect(),
        };
        tests.push(Special::Turn);
        tests
    }

    /// Whether this test means nothing on a volume-preserving curve: a
    /// second +1 at a fold, a second −1 at a doubling always (the
    /// multipliers pair as μ, 1/μ), and the doubling's one-dimensional
    /// normal form does not apply to the double −1.
    fn paired(self, condition: Condition) -> bool {
        matches!(
            (condition, self),
            (Condition::Fold, Special::Resonance(1))
                | (
                    Condition::Doubling,
                    Special::Resonance(2) | Special::GeneralizedDoubling
                )
        )
    }
}

/// A sign change counts where the test is beyond this at one end at least
/// (tests of pairs held on the circle flip by rounding).
const NOISE: f64 = 1e-9;

/// The curve's points with their tests, and the zeros of the tests between
/// them located and tagged, in order of arclength.
pub(super) fn points(
    ext: &mut Extended<'_>,
    run: &[Point],
    tests: &[Special],
    s: &Settings,
) -> Result<Vec<CurvePoint>, AnalysisError> {
    let preserving = run
        .iter()
        .all(|p| (p.monodromy.determinant() - 1.0).abs() < 1e-8);
    // the fold's null vector oriented from point to point: its coefficient
    // changes sign with it
    let mut orientation = None;
    let mut measured = Vec::with_capacity(run.len());
    let mut oriented = Vec::with_capacity(run.len());
    for p in run {
        oriented.push(orientation.clone());
        measured.push(measure(ext, p, tests, &mut orientation)?);
    }
    let mut out = Vec::with_capacity(run.len());
    for i in 0..run.len() {
        out.push(measured[i].clone());
        if i + 1 == run.len() {
            break;
        }
        let (a, b) = (&measured[i], &measured[i + 1]);
        let mut found = Vec::new();
        for (k, t) in tests.iter().enumerate() {
            let (x, y) = (a.tests[k], b.tests[k]);
            if preserving && t.paired(ext.condition) {
                continue;
            }
            if x * y < 0.0 && x.abs().max(y.abs()) > NOISE {
                let from = (&run[i], &run[i + 1], oriented[i + 1].clone());
                found.push(locate(ext, from, (x, y), k, tests, s)?);
            }
        }
        found.sort_by(|x, y| x.0.total_cmp(&y.0));
        out.extend(found.into_iter().map(|(_, p)| p));
    }
    // a cusp is a turn in both parameters: one tag
    let cusps: Vec<(f64, f64)> = out
        .iter()
        .filter(|p| p.tag == Some(Special::Cusp))
        .map(|p| (p.first, p.second))
        .collect();
    out.retain(|p| {
        p.tag != Some(Special::Turn)
            || cusps.iter().all(|c| {
                (c.0 - p.first).abs() + (c.1 - p.second).abs()
                    > 1e-4 * (1.0 + c.0.abs() + c.1.abs())
            })
    });
    Ok(out)
}

/// The zero of test `k` on the chord from `a` to `b` (its values there
/// `ends`): (its place on the chord, the point tagged).
fn locate(
    ext: &mut Extended<'_>,
    (a, b, orientation): (&Point, &Point, Option<NullPair>),
    ends: (f64, f64),
    k: usize,
    tests: &[Special],
    s: &Settings,
) -> Result<(f64, CurvePoint), AnalysisError> {
    let z = |p: &Point| -> Vec<f64> { p.x.iter().copied().chain([p.lambda]).collect() };
    let (za, zb) = (z(a), z(b));
    let chord: Vec<f64> = za.iter().zip(&zb).map(|(x, y)| y - x).collect();
    let (mut lo, mut hi) = ((0.0, ends.0), (1.0, ends.1));
    let mut best = None;
    let mut side = 0;
    for _ in 0..60 {
        if hi.0 - lo.0 < 1e-10 {
            break;
        }
        let mut w = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        if !(w > lo.0 && w < hi.0) {
            w = 0.5 * (lo.0 + hi.0);
        }
        let pred: Vec<f64> = za.iter().zip(&chord).map(|(x, c)| x + w * c).collect();
        let p = point_near(ext, &pred, &chord, s).map_err(NumericError::from)?;
        let m = measure(ext, &p, tests, &mut orientation.clone())?;
        let g = m.tests[k];
        best = Some((w, m));
        if g == 0.0 {
            break;
        }
        if g * lo.1 > 0.0 {
            lo = (w, g);
            if side == -1 {
                hi.1 *= 0.5;
            }
            side = -1;
        } else {
            hi = (w, g);
            if side == 1 {
                lo.1 *= 0.5;
            }
            side = 1;
        }
    }
    let (w, mut m) = best.ok_or_else(|| {
        NumericError::Shooting(ShootingError::Outside("a test's zero not bracketed".into()))
    })?;
    m.tag = Some(tests[k]);
    Ok((w, m))
}

/// A point of the run as a curve point: A, B, the orbit, the tests.
fn measure(
    ext: &mut Extended<'_>,
    p: &Point,
    tests: &[Special],
    orientation: &mut Option<NullPair>,
) -> Result<CurvePoint, AnalysisError> {
    let (x, alpha) = ext.split(&p.x);
    let beta = p.lambda;
    let numeric = |e: ShootingError| AnalysisError::from(NumericError::from(e));
    let e = ext.inner(&x, alpha, beta).map_err(numeric)?;
    let (_, forced) = ext.orbits.system(beta).map_err(numeric)?;
    let n = ext.orbits.problem.state.len();
    let period = forced.unwrap_or_else(|| x[x.len() - 1]);
    let condition = ext.condition;
    let sum = pair_sum(&p.multipliers);
    let scale = 1.0 + x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut values = Vec::with_capacity(tests.len());
    for t in tests {
        let v = match (condition, *t) {
            (_, Special::Cusp) => {
                let (a, q) = fold_coefficient(
                    |y: &[f64]| ext.residual(y, alpha, beta),
                    &x,
                    &e.fx,
                    1e-3 * scale,
                    orientation.as_ref(),
                )
                .map_err(numeric)?;
                *orientation = Some(q);
                a
            }
            (_, Special::GeneralizedDoubling) => doubling_coefficient(
                |y: &[f64]| {
                    let f = ext.residual(y, alpha, beta)?;
                    Ok::<_, ShootingError>(f.iter().zip(y).map(|(a, b)| a + b).collect())
                },
                &x,
                &e.monodromy,
                1e-2 * scale,
            )
            .map_err(numeric)?,
            (Condition::Torus, Special::Resonance(k)) => {
                sum - 2.0 * (std::f64::consts::TAU / k as f64).cos()
            }
            // a second multiplier through −1 (fold-flip on a fold curve,
            // 1:2 on a doubling curve) or through +1
            (_, Special::FoldFlip | Special::Resonance(_)) => {
                let minus = matches!(
                    (condition, *t),
                    (Condition::Fold, Special::FoldFlip) | (_, Special::Resonance(2))
                );
                let to = if minus { -1.0 } else { 1.0 };
                passes(&others(condition, p.multipliers.clone()), to)
            }
            (_, Special::Turn) => p.tangent[p.tangent.len() - 1],
        };
        values.push(v);
    }
    if !values.iter().all(|v| v.is_finite()) {
        return Err(NumericError::NotFinite(format!(
            "a test function of the curve is not finite at {alpha}, {beta}"
        ))
        .into());
    }
    Ok(CurvePoint {
        first: alpha,
        second: beta,
        period,
        state: x[..n].to_vec(),
        multipliers: p.multipliers.clone(),
        tests: values,
        torus: (condition == Condition::Torus).then_some(sum.abs() < 2.0),
        tag: None,
    })
}

/// μ + μ' of the pair whose product is closest to 1.
fn pair_sum(all: &[Complex<f64>]) -> f64 {
    let mut best = (f64::INFINITY, f64::NAN);
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            let d = (all[i] * all[j] - 1.0).norm();
            if d < best.0 {
                best = (d, (all[i] + all[j]).re);
            }
        }
    }
    best.1
}
