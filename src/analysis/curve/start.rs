//! Where a curve starts: a point of its kind on the one-parameter run in A
//! at B = FROM, or, of rest, a zero of its condition along A there.

use super::extended::Extended;
use super::{CurveRequest, Span};
use crate::analysis::continuation::{Family, Tag, continuation};
use crate::analysis::{AnalysisError, OrbitProblem};
use crate::numeric::continuation::Branch;
use crate::numeric::curve::Condition;
use crate::numeric::floquet::{flow_over, shooting_options};

/// Samples of g along A where a curve of rest starts.
const SAMPLES: usize = 1000;

/// Whether x = 0 is an orbit of the forced family at A's and B's ends and
/// middle: rest, whose F vanishes identically (a parametric model).
pub(super) fn is_rest(problem: &OrbitProblem, r: &CurveRequest) -> Result<bool, AnalysisError> {
    let Family::Forced(period) = &r.family else {
        return Ok(false);
    };
    let mid = |s: &Span| 0.5 * (s.from + s.to);
    let corners = [
        (r.first.from, r.second.from),
        (r.first.to, r.second.to),
        (mid(&r.first), mid(&r.second)),
    ];
    for (a, b) in corners {
        let mut values = r.fixed.clone();
        values.insert(r.first.name.clone(), a);
        values.insert(r.second.name.clone(), b);
        let p = problem.param_vector(&values)?;
        let t = problem.period(period, &values)?;
        let zero = vec![0.0; problem.state.len()];
        let end = flow_over(
            problem.system(&p).as_mut(),
            (0.0, t),
            &zero,
            &shooting_options(),
        )
        .map_err(crate::numeric::NumericError::from)?;
        if end.iter().any(|v| v.abs() > 1e-14) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The `index`-th zero of g(A) at B = FROM along A's interval (sampled at
/// [`SAMPLES`] values, the bracket refined by the Illinois method).
pub(super) fn rest_start(
    ext: &mut Extended<'_>,
    r: &CurveRequest,
) -> Result<Vec<f64>, AnalysisError> {
    let b = r.second.from;
    let (lo, hi) = (r.first.from, r.first.to);
    let m = ext.orbits.unknowns();
    let e = ext
        .inner(&vec![0.0; m], lo, b)
        .map_err(crate::numeric::NumericError::from)?;
    torus_possible(r, &e.monodromy)?;
    let mut g = |a: f64| -> Result<f64, AnalysisError> {
        let v = ext
            .value(&[a], b)
            .map_err(crate::numeric::NumericError::from)?;
        Ok(v[0])
    };
    let at = |k: usize| lo + (hi - lo) * k as f64 / SAMPLES as f64;
    let mut found = 0;
    let mut previous = (at(0), g(at(0))?);
    for k in 1..=SAMPLES {
        let next = (at(k), g(at(k))?);
        if previous.1 * next.1 <= 0.0 && previous.1 != 0.0 {
            found += 1;
            if found == r.index {
                return Ok(vec![illinois(&mut g, previous, next)?]);
            }
        }
        previous = next;
    }
    Err(AnalysisError::CurveStart {
        field: "from",
        why: format!(
            "rest has {found} {} point(s) with {} in [{lo}, {hi}] at {} = {b} ({SAMPLES} samples of its condition), so no point number {}: {}",
            r.condition.name(),
            r.first.name,
            r.second.name,
            r.index,
            hint(r.condition)
        ),
    })
}

/// The zero of g between the bracket's ends, to 1e-13 (1 + |a|).
fn illinois(
    g: &mut impl FnMut(f64) -> Result<f64, AnalysisError>,
    mut lo: (f64, f64),
    mut hi: (f64, f64),
) -> Result<f64, AnalysisError> {
    let mut side = 0;
    for _ in 0..100 {
        if (hi.0 - lo.0).abs() < 1e-13 * (1.0 + lo.0.abs()) {
            break;
        }
        let mut a = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        if !(a > lo.0.min(hi.0) && a < lo.0.max(hi.0)) {
            a = 0.5 * (lo.0 + hi.0);
        }
        let v = g(a)?;
        if v == 0.0 {
            return Ok(a);
        }
        if v * lo.1 > 0.0 {
            lo = (a, v);
            if side == -1 {
                hi.1 *= 0.5;
            }
            side = -1;
        } else {
            hi = (a, v);
            if side == 1 {
                lo.1 *= 0.5;
            }
            side = 1;
        }
    }
    Ok(0.5 * (lo.0 + hi.0))
}

/// The `index`-th point of the condition's tag on the one-parameter run in
/// A at B = FROM: its unknowns and A.
pub(super) fn orbit_start(
    problem: &OrbitProblem,
    r: &CurveRequest,
) -> Result<Vec<f64>, AnalysisError> {
    let request = r.along(&r.first, &r.second);
    let run = continuation(problem, &request)?;
    if r.condition == Condition::Torus
        && let Some(p) = run.run.points.first()
        && (p.monodromy.determinant() - 1.0).abs() < 1e-8
    {
        return Err(AnalysisError::CurveStart {
            field: "condition",
            why: format!(
                "the orbits at {} = {} preserve volume (det M = 1): their multipliers stay on the unit circle or pair off it as they collide (Krein), no Neimark-Sacker curve; a model with dissipation has one",
                r.second.name, r.second.from
            ),
        });
    }
    let tag = match r.condition {
        Condition::Fold => Tag::Fold,
        Condition::Doubling => Tag::PeriodDoubling,
        Condition::Torus => Tag::NeimarkSacker,
    };
    let tagged: Vec<_> = run
        .run
        .points
        .iter()
        .filter(|p| p.tag == Some(tag))
        .collect();
    let Some(p) = tagged.get(r.index - 1) else {
        let tags: Vec<String> = run
            .points
            .iter()
            .filter_map(|p| {
                p.tag
                    .map(|t| format!("{} at {} = {}", t.name(), r.first.name, p.value))
            })
            .collect();
        return Err(AnalysisError::CurveStart {
            field: "from",
            why: format!(
                "the branch in {} from {} to {} at {} = {} has {} {} point(s), so no point number {} (it {}; its points: {}): {}",
                r.first.name,
                r.first.from,
                r.first.to,
                r.second.name,
                r.second.from,
                tagged.len(),
                r.condition.name(),
                r.index,
                run.reason(),
                match tags.is_empty() {
                    true => "none tagged".to_string(),
                    false => tags.join(", "),
                },
                hint(r.condition)
            ),
        });
    };
    let mut z = p.x.clone();
    z.push(p.lambda);
    Ok(z)
}

/// A Neimark–Sacker curve refused where the orbits preserve volume (det M
/// = 1, `m` the monodromy matrix at the start): their multipliers pair off
/// the unit circle only as they collide (Krein), and the condition
/// μᵢμⱼ = 1 holds everywhere.
fn torus_possible(r: &CurveRequest, m: &nalgebra::DMatrix<f64>) -> Result<(), AnalysisError> {
    if r.condition != Condition::Torus || (m.determinant() - 1.0).abs() > 1e-8 {
        return Ok(());
    }
    Err(AnalysisError::CurveStart {
        field: "condition",
        why: format!(
            "the orbits at {} = {} preserve volume (det M = 1): their multipliers stay on the unit circle or leave it in pairs where two collide (Krein), so there is no Neimark-Sacker curve; a model with dissipation has one",
            r.second.name, r.second.from
        ),
    })
}

/// What to try where no start is found.
fn hint(condition: Condition) -> String {
    let kind = match condition {
        Condition::Fold => "fold",
        Condition::Doubling => "period doubling",
        Condition::Torus => "torus bifurcation",
    };
    format!(
        "a wider interval of the first parameter, or another value of the second's FROM, may cross a {kind}"
    )
}
