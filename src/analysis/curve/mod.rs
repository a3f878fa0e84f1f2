//! Curves of bifurcations of periodic orbits in two parameters (A, B): the
//! folds, period doublings or Neimark–Sacker points of a one-parameter run
//! followed as both parameters vary, with the codimension-two points on
//! them located.
//!
//! The system continued is minimally augmented (`extended.rs`): the
//! family's shooting residual F(x; A, B) = 0 (single or multiple shooting,
//! forced or autonomous) with one scalar condition g = 0 appended, g = ± the
//! smallest singular value of the matrix singular on the curve
//! ([`crate::numeric::curve`]). One equation more, whatever the dimension,
//! against the n + 1 of a standard augmentation by the null vector: the
//! Jacobian stays (m + 1) × (m + 2), the same pseudo-arclength corrector
//! follows it through the curve's turns in A and in B, and the null vector
//! (needed only for the normal-form coefficients at the points) comes from
//! the SVD.
//!
//! The start is a point of that kind on the one-parameter run in A at B =
//! its FROM (the `index`-th located there), or, for rest, the `index`-th
//! zero of g along A at B = FROM (`start.rs`).
//!
//! Along the curve the test functions of [`Special`] are watched and their
//! zeros located (`special.rs`).

mod extended;
mod special;
mod start;

use super::continuation::{ContinuationRequest, Family, orbits, settings};
use super::orbit::{OrbitProblem, Start};
use super::{AnalysisError, Watch};
use crate::numeric::continuation::{self as numeric, Stop};
pub use crate::numeric::curve::Condition;
use nalgebra::Complex;
pub use special::Special;
use std::collections::HashMap;

/// A parameter and the interval it is followed in.
#[derive(Clone, Debug, PartialEq)]
pub struct Span {
    /// The parameter.
    pub name: String,
    /// Where it starts.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
}

impl Span {
    /// `name` from `from` to `to`.
    pub fn new(name: &str, from: f64, to: f64) -> Span {
        Span {
            name: name.into(),
            from,
            to,
        }
    }
}

/// A curve asked for.
#[derive(Clone, Debug)]
pub struct CurveRequest {
    /// Its points' condition.
    pub condition: Condition,
    /// A: free along the curve, kept within its interval (and the start's
    /// one-parameter run goes over it).
    pub first: Span,
    /// B: the continuation's parameter, from its FROM (where the start is)
    /// toward its TO.
    pub second: Span,
    /// Every other parameter's value.
    pub fixed: HashMap<String, f64>,
    /// The orbits (forced or isolated).
    pub family: Family,
    /// Where the first orbit's Newton starts (of the start's one-parameter
    /// run).
    pub start: Start,
    /// A guess of the first orbit's period (autonomous families).
    pub period_guess: Option<f64>,
    /// Which point of the condition's kind the curve starts from, 1 the
    /// first in order along A.
    pub index: usize,
    /// The first step in arclength (default |TO − FROM|/50 of B, sized to
    /// the curve as for a branch).
    pub step: Option<f64>,
    /// Most points (of the curve, and of the start's run).
    pub max_points: usize,
    /// The integration's relative tolerance.
    pub rtol: f64,
    /// Shooting segments.
    pub segments: usize,
}

impl CurveRequest {
    /// A curve of `condition` in (`first`, `second`) from the first point
    /// of its kind, with [`ContinuationRequest::new`]'s defaults.
    pub fn new(
        condition: Condition,
        first: Span,
        second: Span,
        fixed: HashMap<String, f64>,
        family: Family,
    ) -> CurveRequest {
        CurveRequest {
            condition,
            first,
            second,
            fixed,
            family,
            start: Start::Series,
            period_guess: None,
            index: 1,
            step: None,
            max_points: 400,
            rtol: crate::numeric::floquet::RTOL,
            segments: 1,
        }
    }

    /// The one-parameter request in `parameter` (A for the start's run, B
    /// for the curve's settings) at the other's FROM.
    fn along(&self, parameter: &Span, other: &Span) -> ContinuationRequest {
        let mut fixed = self.fixed.clone();
        fixed.insert(other.name.clone(), other.from);
        ContinuationRequest {
            start: self.start.clone(),
            period_guess: self.period_guess,
            step: self.step,
            max_points: self.max_points,
            rtol: self.rtol,
            segments: self.segments,
            ..ContinuationRequest::new(
                &parameter.name,
                (parameter.from, parameter.to),
                fixed,
                self.family.clone(),
            )
        }
    }
}

/// A point of a curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    /// A.
    pub first: f64,
    /// B.
    pub second: f64,
    /// The orbit's period.
    pub period: f64,
    /// Its state at τ = 0.
    pub state: Vec<f64>,
    /// The multipliers (the trivial ones left out), largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// The values of the curve's test functions, in the order of
    /// [`Curve::tests`].
    pub tests: Vec<f64>,
    /// Of a Neimark–Sacker curve: whether the pair μμ' = 1 is on the unit
    /// circle (a torus bifurcation) rather than real (a neutral saddle).
    pub torus: Option<bool>,
    /// The codimension-two point located here.
    pub tag: Option<Special>,
}

impl CurvePoint {
    /// The value of the test of `special`, if the curve has it.
    pub fn test(&self, curve: &Curve, special: Special) -> Option<f64> {
        let i = curve.tests.iter().position(|s| *s == special)?;
        Some(self.tests[i])
    }
}

/// A curve followed.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Its points' condition.
    pub condition: Condition,
    /// A's name.
    pub first: String,
    /// B's name.
    pub second: String,
    /// Whether it is a curve of rest (x = 0 an orbit at every parameter).
    pub rest: bool,
    /// The tests watched along it (the columns of [`CurvePoint::tests`]).
    pub tests: Vec<Special>,
    /// Its points in order of arclength, the located ones among them.
    pub points: Vec<CurvePoint>,
    /// Why it stopped (λ = B).
    pub stop: Stop,
}

impl Curve {
    /// Whether it reached B's TO, came back to its FROM, or left A's
    /// interval.
    pub fn complete(&self) -> bool {
        self.stop.complete()
    }

    /// Why it stopped, in words.
    pub fn reason(&self) -> String {
        match self.stop {
            Stop::Left { at } => {
                format!("left {}'s interval at {} = {at}", self.first, self.second)
            }
            s => s.describe(&self.second),
        }
    }

    /// The points tagged `special`.
    pub fn tagged(&self, special: Special) -> impl Iterator<Item = &CurvePoint> {
        self.points.iter().filter(move |p| p.tag == Some(special))
    }
}

/// Follow the curve of `request` from its start.
pub fn curve(problem: &OrbitProblem, request: &CurveRequest) -> Result<Curve, AnalysisError> {
    curve_watched(problem, request, &super::Unwatched)
}

/// [`curve`] telling `watch` of each point found.
pub fn curve_watched(
    problem: &OrbitProblem,
    request: &CurveRequest,
    watch: &dyn Watch,
) -> Result<Curve, AnalysisError> {
    check(request)?;
    let rest = start::is_rest(problem, request)?;
    let along = request.along(&request.second, &request.first);
    let mut inner = orbits(problem, &along, 1);
    inner.watch = watch;
    let s = numeric::Settings {
        located: false,
        ..settings(&along)
    };
    let (first, range) = (&request.first, (request.first.from, request.first.to));
    let mut ext = extended::Extended::new(inner, &first.name, range, request.condition, rest);
    let z0 = match rest {
        true => start::rest_start(&mut ext, request)?,
        false => start::orbit_start(problem, request)?,
    };
    let run =
        numeric::continuation(&mut ext, &z0, &s).map_err(crate::numeric::NumericError::from)?;
    let tests = Special::watched(request.condition, rest, &request.family, request.segments);
    let points = special::points(&mut ext, &run.points, &tests, &s)?;
    Ok(Curve {
        condition: request.condition,
        first: first.name.clone(),
        second: request.second.name.clone(),
        rest,
        tests,
        points,
        stop: run.stop,
    })
}

/// The request's own consistency.
fn check(r: &CurveRequest) -> Result<(), AnalysisError> {
    let invalid = |field, why: String| Err(AnalysisError::Invalid { field, why });
    if r.first.name == r.second.name {
        return invalid(
            "vary",
            format!(
                "{} is varied twice: a curve needs two parameters",
                r.first.name
            ),
        );
    }
    for s in [&r.first, &r.second] {
        if !(s.from.is_finite() && s.to.is_finite() && s.from != s.to) {
            return invalid(
                "vary",
                format!(
                    "{}'s interval {}:{} is empty or not finite",
                    s.name, s.from, s.to
                ),
            );
        }
        if r.fixed.contains_key(&s.name) {
            return invalid("set", format!("{} is both varied and set", s.name));
        }
    }
    if r.index == 0 {
        return invalid("from", "points are counted from 1".into());
    }
    if !matches!(r.family, Family::Forced(_) | Family::Isolated { .. }) {
        return invalid(
            "family",
            "curves follow forced orbits or limit cycles, not the members of a conservative family"
                .into(),
        );
    }
    Ok(())
}
