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
//! step shrinks until the run stops, saying where; the orbit can then be
//! shot on K segments (`segments`, multiple shooting: the unknowns are the
//! K segment starts, each integrated over T/K, and T where it is free; the
//! family's conditions on the first), which divides the exponent of the growth by K.

use super::AnalysisError;
pub use super::family::EnergyOf;
use super::orbit::{OrbitProblem, Period, Start};
pub use super::switch::{switch, switch_at_branch_point};
use super::watch::{Unwatched, Watch};
use crate::compile::system::System;
use crate::numeric::continuation::{self as numeric, Branch, Evaluation, Run, Settings};
pub use crate::numeric::continuation::{Stop, Tag};
use crate::numeric::floquet::{ShootingError, flow_over, monodromy_over, shooting_options};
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
    /// Members of a conservative family of energy E(y; λ) = value, phase
    /// q̇ₖ(0) = 0.
    Energy {
        /// k.
        coordinate: usize,
        /// The energy.
        value: f64,
        /// E and ∂E/∂y.
        energy: EnergyOf,
    },
}

/// A row of the conditions besides periodicity: its gradient in the state.
enum Row {
    /// A unit vector (the condition reads one component).
    Unit(usize),
    /// A whole gradient.
    Gradient(Vec<f64>),
}

impl Family {
    /// Multipliers equal to 1 whatever the orbit.
    fn trivial(&self) -> usize {
        match self {
            Family::Forced(_) => 0,
            Family::Isolated { .. } => 1,
            Family::Amplitude { .. } | Family::Backbone { .. } | Family::Energy { .. } => 2,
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
    /// The first step in arclength H (default |to − from|/50); steps stay
    /// between H/10⁴ and 4H, and, with the default, 4H/max(|t_λ|, 0.1), t
    /// the unit tangent at the first point (a branch steep in the state
    /// needs longer steps to move λ as far).
    pub step: Option<f64>,
    /// Most points.
    pub max_points: usize,
    /// The integration's relative tolerance; Newton stops at 10 rtol.
    pub rtol: f64,
    /// Shooting segments: 1, single shooting; K > 1, multiple shooting on K
    /// equal segments of the period (the unknowns the K segment starts, and
    /// the period where it is one).
    pub segments: usize,
    /// The interval of λ the run stays in (default: from `from` to `to`);
    /// wider for a branch that sets out inside the range asked.
    pub bounds: Option<(f64, f64)>,
}

impl ContinuationRequest {
    /// A run of `family` in `vary` from `from` to `to` with the command
    /// line's defaults: from the series, no period guess, the default step,
    /// at most 400 points, [`crate::numeric::floquet::RTOL`], single
    /// shooting.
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
            segments: 1,
            bounds: None,
        }
    }
}

/// A point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchOrbit {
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
    pub points: Vec<BranchOrbit>,
    /// The periods of the forcing per orbit period: 1, or 2 on a branch
    /// switched to at a period doubling.
    pub multiple: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// The parameter varied, as [`Continuation::reason`] names it.
    pub vary: String,
    /// Where a run on one shooting segment stopped short at an orbit whose
    /// largest multiplier passed 10⁴, that modulus: such an orbit may need
    /// multiple shooting.
    pub unstable: Option<f64>,
    pub(super) run: Run,
}

impl Continuation {
    /// Whether it reached where it was asked (λ = to, or the start's λ
    /// again); a run stopped short of them (by its point limit, or the step
    /// falling below its minimum) is not.
    pub fn complete(&self) -> bool {
        self.stop.complete()
    }

    /// Why it stopped, in words, with a hint where single shooting lost a
    /// strongly unstable orbit.
    pub fn reason(&self) -> String {
        let mut r = self.stop.describe(&self.vary);
        if let Some(largest) = self.unstable {
            r += &format!(
                "; the largest multiplier there is {largest:.1e}: an orbit this unstable may need multiple shooting (segments K > 1)"
            );
        }
        r
    }
}

/// The shooting residual of a family at parameter values.
pub(super) struct Orbits<'a> {
    pub(super) problem: &'a OrbitProblem,
    pub(super) values: HashMap<String, f64>,
    vary: String,
    pub(super) family: Family,
    multiple: usize,
    pub(super) segments: usize,
    pub(super) opts: Options,
    pub(super) watch: &'a dyn Watch,
    max_points: usize,
}

impl Orbits<'_> {
    pub(super) fn system(
        &self,
        lambda: f64,
    ) -> Result<(Box<dyn System + Send>, Option<f64>), ShootingError> {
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

    /// The conditions besides periodicity: their gradients and values.
    fn conditions(&self, y: &[f64], lambda: f64) -> Vec<(Row, f64)> {
        let half = y.len() / 2;
        let phase = |k: usize| (Row::Unit(half + k), y[half + k]);
        match &self.family {
            Family::Forced(_) => vec![],
            Family::Isolated { coordinate } => vec![phase(*coordinate)],
            Family::Amplitude { coordinate, value } => vec![
                phase(*coordinate),
                (Row::Unit(*coordinate), y[*coordinate] - value),
            ],
            Family::Backbone { coordinate } => vec![
                phase(*coordinate),
                (Row::Unit(*coordinate), y[*coordinate] - lambda),
            ],
            Family::Energy {
                coordinate,
                value,
                energy,
            } => {
                let (e, gradient) = energy.at(y, lambda);
                vec![phase(*coordinate), (Row::Gradient(gradient), e - value)]
            }
        }
    }

    /// The residual on K segments of the period, h = T/K (K = 1: single
    /// shooting): Fᵢ = Φ_(ih, (i+1)h)(yᵢ) − y₍ᵢ₊₁₎ mod K, ∂Fᵢ/∂yᵢ = Mᵢ,
    /// ∂Fᵢ/∂yᵢ₊₁ = −I, and for a free period ∂Fᵢ/∂T = f(Φ(yᵢ))/K (the flow
    /// of an autonomous model depends on the span's length only), then the
    /// family's conditions on y₀; the orbit's monodromy M₍K−1₎⋯M₀ (with
    /// `jacobian`; else F alone).
    fn segments(
        &self,
        x: &[f64],
        lambda: f64,
        jacobian: bool,
    ) -> Result<Evaluation, ShootingError> {
        let (states, free_t) = self.split(x)?;
        let (mut sys, forced_t) = self.system(lambda)?;
        let t = free_t.or(forced_t).expect("a period");
        let n = self.problem.state.len();
        let k = self.segments;
        let h = t / k as f64;
        let conditions = self.conditions(&states[..n], lambda);
        let mut f = vec![0.0; n * k];
        let (rows, cols) = match jacobian {
            true => (n * k + conditions.len(), self.unknowns()),
            false => (0, 0),
        };
        let mut fx = DMatrix::zeros(rows, cols);
        let mut mono = DMatrix::<f64>::identity(n, n);
        let mut f_end = vec![0.0; n];
        for i in 0..k {
            let (y, next) = (&states[i * n..(i + 1) * n], (i + 1) % k * n);
            let span = (i as f64 * h, (i + 1) as f64 * h);
            let end = if jacobian {
                let (end, m) = monodromy_over(sys.as_mut(), span, y, &self.opts)?;
                for r in 0..n {
                    for c in 0..n {
                        fx[(i * n + r, i * n + c)] += m[(r, c)];
                    }
                    fx[(i * n + r, next + r)] -= 1.0;
                }
                if free_t.is_some() {
                    sys.rhs(span.1, &end, &mut f_end);
                    for r in 0..n {
                        fx[(i * n + r, n * k)] = f_end[r] / k as f64;
                    }
                }
                mono = m * mono;
                end
            } else {
                flow_over(sys.as_mut(), span, y, &self.opts)?
            };
            for r in 0..n {
                f[i * n + r] = end[r] - states[next + r];
            }
        }
        for (r, (row, value)) in conditions.into_iter().enumerate() {
            if jacobian {
                match row {
                    Row::Unit(column) => fx[(n * k + r, column)] = 1.0,
                    Row::Gradient(g) => {
                        for (column, v) in g.into_iter().enumerate() {
                            fx[(n * k + r, column)] = v;
                        }
                    }
                }
            }
            f.push(value);
        }
        Ok(Evaluation {
            f,
            fx,
            monodromy: mono,
        })
    }

    pub(super) fn split<'x>(
        &self,
        x: &'x [f64],
    ) -> Result<(&'x [f64], Option<f64>), ShootingError> {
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
            _ => n * self.segments + 1,
        }
    }

    fn evaluate(&mut self, x: &[f64], lambda: f64) -> Result<Evaluation, ShootingError> {
        self.segments(x, lambda, true)
    }

    fn value(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, ShootingError> {
        Ok(self.segments(x, lambda, false)?.f)
    }

    fn interrupted(&self) -> bool {
        self.watch.interrupted()
    }

    fn found(&self, points: usize) {
        self.watch.progress(points, self.max_points);
    }
}

/// Follow the branch of `request` from its start.
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::analysis::{ContinuationRequest, Family, OrbitProblem, Start, continuation};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/simple_pendulum.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let d = pendula::derive(&m, &m.default_variant, 1).unwrap();
/// let problem = OrbitProblem::new(&d).unwrap();
/// // the pendulum's backbone: the period against the amplitude q(0) = μ θ₀
/// let fixed = [("mu".to_string(), 10.0)].into();
/// let family = Family::Backbone { coordinate: 0 };
/// let request = ContinuationRequest::new("q", (0.2, 1.0), fixed, family);
/// let branch = continuation(&problem, &request).unwrap();
/// assert!(branch.complete() && branch.points.len() > 5);
/// for p in &branch.points {
///     // T = 2π (1 + θ₀²/16 + 11 θ₀⁴/3072 + O(θ₀⁶)), θ₀ = q(0)/μ ≤ 0.1
///     let theta = p.value / 10.0;
///     let t = std::f64::consts::TAU * (1.0 + theta.powi(2) / 16.0 + 11.0 * theta.powi(4) / 3072.0);
///     assert!((p.period - t).abs() < 1e-7 * t, "{} {}", p.value, p.period);
/// }
/// ```
pub fn continuation(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
) -> Result<Continuation, AnalysisError> {
    continuation_watched(problem, request, &Unwatched)
}

/// [`continuation`] telling `watch` of each point found; when `watch` asks,
/// the run stops with [`Stop::Interrupted`] and the points finished by then.
pub fn continuation_watched(
    problem: &OrbitProblem,
    request: &ContinuationRequest,
    watch: &dyn Watch,
) -> Result<Continuation, AnalysisError> {
    let mut orbits = orbits(problem, request, 1);
    orbits.watch = watch;
    let x0 = super::branch_start::first_orbit(problem, request)?;
    let settings = settings(request);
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
        watch: &Unwatched,
        max_points: request.max_points,
    }
}

pub(super) fn settings(request: &ContinuationRequest) -> Settings {
    let (from, to) = (request.from, request.to);
    let step = request
        .step
        .unwrap_or((request.to - request.from).abs() / 50.0);
    Settings {
        from,
        to,
        bounds: request.bounds.unwrap_or((from.min(to), from.max(to))),
        step,
        min_step: step * 1e-4,
        max_step: step * 4.0,
        max_points: request.max_points,
        per_lambda: request.step.is_none(),
        tolerance: 10.0 * request.rtol,
        trivial: request.family.trivial(),
        spectrum: numeric::Spectrum::Multipliers,
        located: true,
    }
}

/// The points of a run, with their periods and extents.
pub(super) fn finish(orbits: &mut Orbits<'_>, run: Run) -> Result<Continuation, AnalysisError> {
    let n = orbits.problem.state.len();
    let mut points = Vec::with_capacity(run.points.len());
    for p in &run.points {
        if orbits.watch.interrupted() {
            break;
        }
        let (mut sys, forced_t) = orbits
            .system(p.lambda)
            .map_err(crate::numeric::NumericError::from)?;
        let period = forced_t.unwrap_or_else(|| p.x[p.x.len() - 1]);
        let state = p.x[..n].to_vec();
        // each segment from its own start: one integration over the whole
        // period of an orbit multiple shooting was needed for leaves it
        let k = orbits.segments;
        let h = period / k as f64;
        let mut max = vec![0.0_f64; n / 2];
        for i in 0..k {
            let span = (i as f64 * h, (i + 1) as f64 * h);
            let part = extent(sys.as_mut(), span, &p.x[i * n..(i + 1) * n], &orbits.opts)?;
            max.iter_mut().zip(part).for_each(|(m, v)| *m = m.max(v));
        }
        points.push(BranchOrbit {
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
        stop: run.stop,
        vary: orbits.vary.clone(),
        // single shooting loses orbits whose multipliers pass about 10⁴
        unstable: {
            let largest = run.points.last().map_or(0.0, |p| {
                p.multipliers.iter().map(|z| z.norm()).fold(0.0, f64::max)
            });
            (!run.complete() && orbits.segments == 1 && largest > 1e4).then_some(largest)
        },
        run,
    })
}

/// max |qᵢ| over one period from `y0`, from the dense output at 16 points
/// of every step.
fn extent(
    sys: &mut dyn System,
    (t0, t1): (f64, f64),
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
        t0,
        y0,
        t1,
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
