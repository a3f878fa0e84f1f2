//! Periodic orbits of a model followed in one parameter
//! ([`crate::numeric::continuation`] on the shooting residual of an
//! [`OrbitProblem`]), with folds, period doublings, Neimark–Sacker and branch
//! points located, and the period-2 branch switched to at a period doubling.
//!
//! The unknowns and residual F of each [`Family`], y = (q, q̇), n = dim y:
//! - forced, period T(λ) from the forcing (or an expression of the
//!   parameters): x = y₀, F = Φ_T(y₀) − y₀;
//! - autonomous, isolated (a limit cycle): x = (y₀, T), F = (Φ_T(y₀) − y₀,
//!   q̇ₖ(0));
//! - a conservative family's member at the turning point qₖ(0) = A: x = (y₀,
//!   T), F = (Φ_T(y₀) − y₀, q̇ₖ(0), qₖ(0) − A), one row redundant; with λ = A
//!   itself this is the family's backbone.
//!
//! Single shooting by default: the models here have a few degrees of
//! freedom and periods of a few natural periods. Where an orbit is strongly
//! unstable (multipliers beyond about 10⁴) single shooting loses it and the
//! step shrinks until the run stops, saying where; a forced orbit can then
//! be shot on K segments (`segments`, multiple shooting: the unknowns are
//! the K segment starts, each integrated over T/K), which divides the
//! exponent of the growth by K.

use super::AnalysisError;
use super::orbit::{OrbitProblem, Period, Start};
pub use super::switch::switch;
use crate::compile::system::System;
use crate::numeric::continuation::{self as numeric, Branch, Evaluation, Run, Settings, Tag};
use crate::numeric::floquet::{
    ShootingError, flow, flow_over, monodromy, monodromy_over, shooting_options,
};
use crate::numeric::integrate::{Options, dop853};
use nalgebra::{Complex, DMatrix};
use std::collections::HashMap;

/// Which orbits are followed.
#[derive(Clone, Debug, PartialEq)]
pub enum Family {
    /// Orbits of the forcing's period (or of `Period::Given`), the period
    /// varying with λ where it depends on it.
    Forced(Period),
    /// Isolated orbits of an autonomous model (limit cycles), phase
    /// q̇ₖ(0) = 0.
    Isolated {
        /// k.
        coordinate: usize,
    },
    /// Members of a conservative family at the turning point qₖ(0) = A.
    Amplitude {
        /// k.
        coordinate: usize,
        /// A.
        value: f64,
    },
    /// The conservative family itself, λ = qₖ(0) at a turning point: the
    /// backbone (period against amplitude).
    Backbone {
        /// k.
        coordinate: usize,
    },
}

impl Family {
    /// Multipliers equal to 1 whatever the orbit.
    fn trivial(&self) -> usize {
        match self {
            Family::Forced(_) => 0,
            Family::Isolated { .. } => 1,
            Family::Amplitude { .. } | Family::Backbone { .. } => 2,
        }
    }
}

/// A continuation asked for.
#[derive(Clone, Debug)]
pub struct ContinuationRequest {
    /// The parameter varied (a coordinate's name for a backbone).
    pub vary: String,
    /// λ at the start.
    pub from: f64,
    /// λ where the run ends.
    pub to: f64,
    /// Every other parameter's value.
    pub fixed: HashMap<String, f64>,
    /// The orbits followed.
    pub family: Family,
    /// Where the first orbit's Newton starts.
    pub start: Start,
    /// A guess of the first orbit's period (autonomous families).
    pub period_guess: Option<f64>,
    /// The first step in arclength (default |to − from|/50); steps stay
    /// between step/10⁴ and 4 step.
    pub step: Option<f64>,
    /// Most points.
    pub max_points: usize,
    /// The integration's relative tolerance; Newton stops at 10 rtol.
    pub rtol: f64,
    /// Whether the model dissipates (Neimark–Sacker points are looked for).
    pub dissipative: bool,
    /// Shooting segments of a forced orbit: 1, single shooting; K > 1,
    /// multiple shooting on K equal segments of the period (the unknowns
    /// the K segment starts).
    pub segments: usize,
}

impl ContinuationRequest {
    /// A run of `family` in `vary` from `from` to `to` with the command
    /// line's defaults: from the series, no period guess, the default step,
    /// at most 400 points, [`crate::numeric::floquet::RTOL`], no
    /// dissipation, single shooting.
    pub fn new(
        vary: &str,
        (from, to): (f64, f64),
        fixed: HashMap<String, f64>,
        family: Family,
    ) -> ContinuationRequest {
        ContinuationRequest {
            vary: vary.into(),
            from,
            to,
            fixed,
            family,
            start: Start::Series,
            period_guess: None,
            step: None,
            max_points: 400,
            rtol: crate::numeric::floquet::RTOL,
            dissipative: false,
            segments: 1,
        }
    }
}

/// A point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// The varied parameter.
    pub value: f64,
    /// The orbit's period.
    pub period: f64,
    /// Its state at τ = 0.
    pub state: Vec<f64>,
    /// max |qᵢ| over the orbit, per coordinate.
    pub max: Vec<f64>,
    /// The multipliers (the trivial ones left out), largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// No multiplier outside the unit circle (to 1e-6).
    pub stable: bool,
    /// The bifurcation located here.
    pub tag: Option<Tag>,
}

/// A branch followed.
#[derive(Clone, Debug)]
pub struct Continuation {
    /// Its points in order of arclength.
    pub points: Vec<BranchPoint>,
    /// The periods of the forcing per orbit period: 1, or 2 on a branch
    /// switched to at a period doubling.
    pub multiple: usize,
    /// Whether it reached where it was asked (λ = to, the start's λ again
    /// or the most points).
    pub complete: bool,
    /// Why it ended.
    pub reason: String,
    pub(super) run: Run,
}

/// The shooting residual of a family at parameter values.
pub(super) struct Orbits<'a> {
    problem: &'a OrbitProblem,
    values: HashMap<String, f64>,
    vary: String,
    family: Family,
    multiple: usize,
    segments: usize,
    opts: Options,
}

impl Orbits<'_> {
    fn system(&self, lambda: f64) -> Result<(Box<dyn System + Send>, Option<f64>), ShootingError> {
        let mut values = self.values.clone();
        if !matches!(self.family, Family::Backbone { .. }) {
            values.insert(self.vary.clone(), lambda);
        }
        let outside = |m: String| ShootingError::Outside(m);
        let p = self
            .problem
            .param_vector(&values)
            .map_err(|e| outside(e.to_string()))?;
        let period = match &self.family {
            Family::Forced(period) => Some(
                self.problem
                    .period(period, &values)
                    .map_err(|e| outside(e.to_string()))?
                    * self.multiple as f64,
            ),
            _ => None,
        };
        Ok((self.problem.system(&p), period))
    }

    /// The rows of the conditions besides periodicity, and their unit columns.
    fn conditions(&self, y: &[f64], lambda: f64) -> Vec<(usize, f64)> {
        let half = y.len() / 2;
        match self.family {
            Family::Forced(_) => vec![],
            Family::Isolated { coordinate } => vec![(half + coordinate, y[half + coordinate])],
            Family::Amplitude { coordinate, value } => vec![
                (half + coordinate, y[half + coordinate]),
                (coordinate, y[coordinate] - value),
            ],
            Family::Backbone { coordinate } => vec![
                (half + coordinate, y[half + coordinate]),
                (coordinate, y[coordinate] - lambda),
            ],
        }
    }

    /// The forced residual on K segments of the period, h = T/K: Fᵢ =
    /// Φ_(ih, (i+1)h)(yᵢ) − y₍ᵢ₊₁₎ mod K, ∂Fᵢ/∂yᵢ = Mᵢ, ∂Fᵢ/∂yᵢ₊₁ = −I, the
    /// orbit's monodromy M₍K−1₎⋯M₀ (with `jacobian`; else F alone).
    fn segments(
        &self,
        x: &[f64],
        lambda: f64,
        jacobian: bool,
    ) -> Result<Evaluation, ShootingError> {
        let (mut sys, t) = self.system(lambda)?;
        let t = t.expect("a forced period");
        let n = self.problem.state.len();
        let k = self.segments;
        let h = t / k as f64;
        let mut f = vec![0.0; n * k];
        let size = if jacobian { n * k } else { 0 };
        let mut fx = DMatrix::zeros(size, size);
        let mut mono = DMatrix::<f64>::identity(n, n);
        for i in 0..k {
            let (y, next) = (&x[i * n..(i + 1) * n], (i + 1) % k * n);
            let span = (i as f64 * h, (i + 1) as f64 * h);
            let end = if jacobian {
                let (end, m) = monodromy_over(sys.as_mut(), span, y, &self.opts)?;
                for r in 0..n {
                    for c in 0..n {
                        fx[(i * n + r, i * n + c)] += m[(r, c)];
                    }
                    fx[(i * n + r, next + r)] -= 1.0;
                }
                mono = m * mono;
                end
            } else {
                flow_over(sys.as_mut(), span, y, &self.opts)?
            };
            for r in 0..n {
                f[i * n + r] = end[r] - x[next + r];
            }
        }
        Ok(Evaluation {
            f,
            fx,
            monodromy: mono,
        })
    }

    fn split<'x>(&self, x: &'x [f64]) -> Result<(&'x [f64], Option<f64>), ShootingError> {
        match self.family {
            Family::Forced(_) => Ok((x, None)),
            _ => {
                let (y, t) = x.split_at(x.len() - 1);
                if !(t[0].is_finite() && t[0] > 0.0) {
                    return Err(ShootingError::Outside(format!(
                        "the period reached {}, not a positive number",
                        t[0]
                    )));
                }
                Ok((y, Some(t[0])))
            }
        }
    }
}

impl Branch for Orbits<'_> {
    fn unknowns(&self) -> usize {
        let n = self.problem.state.len();
        match self.family {
            Family::Forced(_) => n * self.segments,
            _ => n + 1,
        }
    }

    fn evaluate(&mut self, x: &[f64], lambda: f64) -> Result<Evaluation, ShootingError> {
        if let Family::Forced(_) = self.family {
            return self.segments(x, lambda, true);
        }
        let (y, free_t) = self.split(x)?;
        let (mut sys, forced_t) = self.system(lambda)?;
        let t = free_t.or(forced_t).expect("a period");
        let (end, m) = monodromy(sys.as_mut(), t, y, &self.opts)?;
        let n = y.len();
        let conditions = self.conditions(y, lambda);
        let cols = self.unknowns();
        let mut f: Vec<f64> = end.iter().zip(y).map(|(a, b)| a - b).collect();
        let mut fx = DMatrix::zeros(n + conditions.len(), cols);
        for i in 0..n {
            for j in 0..n {
                fx[(i, j)] = m[(i, j)] - f64::from(i == j);
            }
        }
        if free_t.is_some() {
            let mut f_end = vec![0.0; n];
            sys.rhs(t, &end, &mut f_end);
            for i in 0..n {
                fx[(i, n)] = f_end[i];
            }
        }
        for (r, (column, value)) in conditions.into_iter().enumerate() {
            fx[(n + r, column)] = 1.0;
            f.push(value);
        }
        Ok(Evaluation {
            f,
            fx,
            monodromy: m,
        })
    }

    fn value(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, ShootingError> {
        if let Family::Forced(_) = self.family {
            return Ok(self.segments(x, lambda, false)?.f);
        }
        let (y, free_t) = self.split(x)?;
        let (mut sys, forced_t) = self.system(lambda)?;
        let t = free_t.or(forced_t).expect("a period");
        let end = flow(sys.as_mut(), t, y, &self.opts)?;
        let mut f: Vec<f64> = end.iter().zip(y).map(|(a, b)| a - b).collect();
        f.extend(self.conditions(y, lambda).into_iter().map(|(_, v)| v));
        Ok(f)
    }
}

/// Follow the branch of `request` from its start.
pub fn continuation(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
) -> Result<Continuation, AnalysisError> {
    let mut orbits = orbits(problem, request, 1);
    let x0 = first_orbit(problem, request)?;
    let settings = settings(request, request.from, request.to);
    let run = numeric::continuation(&mut orbits, &x0, &settings)
        .map_err(crate::numeric::NumericError::from)?;
    finish(&mut orbits, run)
}

pub(super) fn orbits<'a>(
    problem: &'a OrbitProblem,
    request: &ContinuationRequest,
    multiple: usize,
) -> Orbits<'a> {
    Orbits {
        problem,
        values: request.fixed.clone(),
        vary: request.vary.clone(),
        family: request.family.clone(),
        multiple,
        segments: request.segments.max(1),
        opts: Options {
            rtol: request.rtol,
            atol: request.rtol * 1e-2,
            ..shooting_options()
        },
    }
}

pub(super) fn settings(request: &ContinuationRequest, from: f64, to: f64) -> Settings {
    let step = request
        .step
        .unwrap_or((request.to - request.from).abs() / 50.0);
    Settings {
        from,
        to,
        bounds: (from.min(to), from.max(to)),
        step,
        min_step: step * 1e-4,
        max_step: step * 4.0,
        max_points: request.max_points,
        tolerance: 10.0 * request.rtol,
        trivial: request.family.trivial(),
        dissipative: request.dissipative,
    }
}

/// The first orbit's unknowns at λ = from: Newton (the forced orbit from the
/// start, or the autonomous one with its period) before the corrector.
fn first_orbit(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
) -> Result<Vec<f64>, AnalysisError> {
    let mut values = request.fixed.clone();
    let n = problem.state.len();
    let (coordinate, amplitude) = match request.family {
        Family::Forced(ref period) => {
            values.insert(request.vary.clone(), request.from);
            let limits = crate::numeric::floquet::Limits {
                rtol: request.rtol,
                ..Default::default()
            };
            let orbit = problem.solve(&values, period, &request.start, limits)?;
            return segment_starts(problem, request, orbit.period, orbit.floquet.initial);
        }
        Family::Isolated { coordinate } => (coordinate, None),
        Family::Amplitude { coordinate, value } => (coordinate, Some(value)),
        Family::Backbone { coordinate } => (coordinate, Some(request.from)),
    };
    if !matches!(request.family, Family::Backbone { .. }) {
        values.insert(request.vary.clone(), request.from);
    }
    let p = problem.param_vector(&values)?;
    let mut sys = problem.system(&p);
    let guess = match (request.start.given(&values, &problem.state)?, amplitude) {
        (Some(y), _) => y,
        (None, Some(a)) => {
            let mut y = vec![0.0; n];
            y[coordinate] = a;
            y
        }
        (None, None) => {
            return Err(AnalysisError::Start(
                "of an isolated orbit (a limit cycle) must be given near it".into(),
            ));
        }
    };
    let period_guess = match request.period_guess {
        Some(t) => t,
        None => {
            let scale = crate::numeric::free::time_scale(sys.as_mut());
            crate::numeric::free::return_period(sys.as_mut(), &guess, coordinate, scale)
                .ok_or_else(|| {
                    AnalysisError::Period(
                        "the flow from the start does not come round within 50 times the equations' time scale: give a guess of the period".into(),
                    )
                })?
        }
    };
    let cond = match amplitude {
        Some(value) => crate::numeric::free::Condition::Amplitude { coordinate, value },
        None => crate::numeric::free::Condition::Isolated { coordinate },
    };
    let o = crate::numeric::free::free_orbit(sys.as_mut(), &guess, period_guess, cond, None)
        .map_err(crate::numeric::NumericError::from)?;
    let mut x = o.initial;
    x.push(o.period);
    Ok(x)
}

/// The starts of the request's segments along the orbit from `y0`.
fn segment_starts(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    period: f64,
    y0: Vec<f64>,
) -> Result<Vec<f64>, AnalysisError> {
    let mut values = request.fixed.clone();
    values.insert(request.vary.clone(), request.from);
    let mut sys = problem.system(&problem.param_vector(&values)?);
    let opts = orbits(problem, request, 1).opts;
    let k = request.segments.max(1);
    let h = period / k as f64;
    let mut x = y0.clone();
    let mut y = y0;
    for i in 1..k {
        let span = ((i - 1) as f64 * h, i as f64 * h);
        y = flow_over(sys.as_mut(), span, &y, &opts).map_err(crate::numeric::NumericError::from)?;
        x.extend_from_slice(&y);
    }
    Ok(x)
}

/// The points of a run, with their periods and extents.
pub(super) fn finish(orbits: &mut Orbits<'_>, run: Run) -> Result<Continuation, AnalysisError> {
    let n = orbits.problem.state.len();
    let mut points = Vec::with_capacity(run.points.len());
    for p in &run.points {
        let (mut sys, forced_t) = orbits
            .system(p.lambda)
            .map_err(crate::numeric::NumericError::from)?;
        let period = forced_t.unwrap_or_else(|| p.x[n]);
        let state = p.x[..n].to_vec();
        let max = extent(sys.as_mut(), period, &state, &orbits.opts)?;
        points.push(BranchPoint {
            value: p.lambda,
            period,
            max,
            stable: p.multipliers.iter().all(|z| z.norm() <= 1.0 + 1e-6),
            multipliers: p.multipliers.clone(),
            state,
            tag: p.tag,
        });
    }
    let finite = points.iter().all(|p| {
        p.state.iter().chain(&p.max).all(|v| v.is_finite())
            && p.period.is_finite()
            && p.multipliers
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite())
    });
    if !finite {
        return Err(crate::numeric::NumericError::NotFinite(
            "a point of the branch is not finite".into(),
        )
        .into());
    }
    Ok(Continuation {
        points,
        multiple: orbits.multiple,
        complete: run.complete,
        // the numeric layer's λ by its name
        reason: {
            let mut r = run.reason.replace('λ', &orbits.vary);
            if !run.complete && orbits.segments == 1 && matches!(orbits.family, Family::Forced(_)) {
                r += "; an orbit this unstable may need multiple shooting (segments K > 1)";
            }
            r
        },
        run,
    })
}

/// max |qᵢ| over one period from `y0`, from the dense output at 16 points
/// of every step.
fn extent(
    sys: &mut dyn System,
    period: f64,
    y0: &[f64],
    opts: &Options,
) -> Result<Vec<f64>, AnalysisError> {
    let half = y0.len() / 2;
    let mut max: Vec<f64> = y0[..half].iter().map(|v| v.abs()).collect();
    let dense = Options {
        dense: true,
        ..*opts
    };
    dop853(
        |t, y: &[f64], dy: &mut [f64]| sys.rhs(t, y, dy),
        0.0,
        y0,
        period,
        &dense,
        |s| {
            for k in 1..=16 {
                let t = s.t0 + (s.t1 - s.t0) * k as f64 / 16.0;
                for (i, m) in max.iter_mut().enumerate() {
                    *m = m.max(s.component(i, t).abs());
                }
            }
        },
    )
    .map_err(|e| crate::numeric::NumericError::from(ShootingError::from(e)))?;
    Ok(max)
}
