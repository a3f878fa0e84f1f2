//! Equilibria of a model followed in one parameter
//! ([`crate::numeric::continuation`] on f(y; λ) = 0, y = (q, q̇), with the
//! eigenvalues of ∂f/∂y watched): folds, branch points (the pitchforks of
//! symmetric models), Hopf points (a complex pair through the imaginary
//! axis, with the first Lyapunov coefficient there,
//! [`crate::numeric::hopf`]) and, for a flow that preserves volume, Krein
//! collisions (two pairs on the axis meeting and leaving it: the flutter of
//! an undamped system) located; the branch crossing at a branch point
//! switched to.
//!
//! The unknowns are the whole state: the first n rows q̇ = 0 hold the
//! velocities at zero, the last n are the static equations, and ∂f/∂y is at
//! once the Jacobian of the continuation and the matrix whose eigenvalues
//! decide stability.

use super::AnalysisError;
use super::orbit::{OrbitProblem, Start};
use super::watch::{Unwatched, Watch};
use crate::compile::system::System;
use crate::derive::{Derivation, Forcing};
use crate::numeric::continuation::{self as numeric, Branch, Evaluation, Run, Settings, Spectrum};
pub use crate::numeric::continuation::{Stop, Tag};
use crate::numeric::floquet::ShootingError;
pub use crate::numeric::hopf::Hopf;
use nalgebra::{Complex, DMatrix};
use std::collections::HashMap;

/// A continuation of equilibria asked for.
#[derive(Clone, Debug)]
pub struct EquilibriumRequest {
    /// The parameter varied.
    pub vary: String,
    /// λ at the start.
    pub from: f64,
    /// λ where the run ends.
    pub to: f64,
    /// Every other parameter's value.
    pub fixed: HashMap<String, f64>,
    /// Where Newton starts at `from`: a state (velocities ignored: an
    /// equilibrium is at rest) or rest at the origin ([`Start::Series`] and
    /// [`Start::Zero`]).
    pub start: Start,
    /// The first step in arclength H (default |to − from|/50); steps stay
    /// between H/10⁴ and 4H.
    pub step: Option<f64>,
    /// Most points.
    pub max_points: usize,
}

impl EquilibriumRequest {
    /// A run in `vary` from `from` to `to` from rest at the origin, the
    /// default step, at most 400 points.
    pub fn new(vary: &str, (from, to): (f64, f64), fixed: HashMap<String, f64>) -> Self {
        EquilibriumRequest {
            vary: vary.into(),
            from,
            to,
            fixed,
            start: Start::Zero,
            step: None,
            max_points: 400,
        }
    }
}

/// An equilibrium of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchEquilibrium {
    /// The varied parameter.
    pub value: f64,
    /// The coordinates q (the velocities are zero).
    pub coordinates: Vec<f64>,
    /// The eigenvalues of ∂f/∂y, largest real part first.
    pub eigenvalues: Vec<Complex<f64>>,
    /// No eigenvalue with Re μ > 10⁻⁸ max(1, |μ|max): stable or, with
    /// eigenvalues on the axis, neutral to first order.
    pub stable: bool,
    /// The bifurcation located here.
    pub tag: Option<Tag>,
    /// At a Hopf point: its frequency and first Lyapunov coefficient.
    pub hopf: Option<Hopf>,
}

/// A branch of equilibria followed.
#[derive(Clone, Debug)]
pub struct EquilibriumBranch {
    /// Its points in order of arclength.
    pub points: Vec<BranchEquilibrium>,
    /// Why it stopped.
    pub stop: Stop,
    /// The parameter varied.
    pub vary: String,
    run: Run,
}

impl EquilibriumBranch {
    /// Whether it reached where it was asked (λ = to, or the start's λ
    /// again).
    pub fn complete(&self) -> bool {
        self.stop.complete()
    }

    /// Why it stopped, in words.
    pub fn reason(&self) -> String {
        self.stop.describe(&self.vary)
    }
}

/// The problem of a derivation's equilibria: its exact equations, refused
/// where they depend on time (named at the forcing in the model file).
pub fn equilibrium_problem(d: &Derivation) -> Result<OrbitProblem, AnalysisError> {
    if !matches!(d.forcing(), Forcing::Autonomous) {
        return Err(AnalysisError::TimeDependent(
            crate::linear::time_dependence(
                &d.model,
                &d.model.time,
                "equilibria need a model that does not (its periodic orbits: `pendula continue` without --equilibria)",
            ),
        ));
    }
    OrbitProblem::new(d)
}

/// f(y; λ) and ∂f/∂y at parameter values.
struct Statics<'a> {
    problem: &'a OrbitProblem,
    values: HashMap<String, f64>,
    vary: String,
    watch: &'a dyn Watch,
    max_points: usize,
}

impl Statics<'_> {
    fn system(&self, lambda: f64) -> Result<Box<dyn System + Send>, ShootingError> {
        let mut values = self.values.clone();
        values.insert(self.vary.clone(), lambda);
        let p = self
            .problem
            .param_vector(&values)
            .map_err(|e| ShootingError::Outside(e.to_string()))?;
        Ok(self.problem.system(&p))
    }
}

impl Branch for Statics<'_> {
    fn unknowns(&self) -> usize {
        self.problem.state.len()
    }

    fn evaluate(&mut self, x: &[f64], lambda: f64) -> Result<Evaluation, ShootingError> {
        let mut sys = self.system(lambda)?;
        let n = x.len();
        let mut f = vec![0.0; n];
        sys.rhs(0.0, x, &mut f);
        let mut jac = vec![0.0; n * n];
        sys.jacobian(0.0, x, &mut jac);
        let j = DMatrix::from_row_slice(n, n, &jac);
        Ok(Evaluation {
            f,
            fx: j.clone(),
            monodromy: j,
        })
    }

    fn value(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, ShootingError> {
        let mut f = vec![0.0; x.len()];
        self.system(lambda)?.rhs(0.0, x, &mut f);
        Ok(f)
    }

    fn interrupted(&self) -> bool {
        self.watch.interrupted()
    }

    fn found(&self, points: usize) {
        self.watch.progress(points, self.max_points);
    }
}

/// Follow the branch of equilibria through the one near `request.start`.
pub fn equilibrium_continuation(
    problem: &OrbitProblem,
    request: &EquilibriumRequest,
) -> Result<EquilibriumBranch, AnalysisError> {
    equilibrium_continuation_watched(problem, request, &Unwatched)
}

/// [`equilibrium_continuation`] telling `watch` of each point found.
pub fn equilibrium_continuation_watched(
    problem: &OrbitProblem,
    request: &EquilibriumRequest,
    watch: &dyn Watch,
) -> Result<EquilibriumBranch, AnalysisError> {
    check(request)?;
    let mut statics = statics(problem, request, watch);
    let mut values = request.fixed.clone();
    values.insert(request.vary.clone(), request.from);
    let n = problem.state.len();
    let mut x0 = request
        .start
        .given(&values, &problem.state)?
        .unwrap_or_else(|| vec![0.0; n]);
    x0[n / 2..].iter_mut().for_each(|v| *v = 0.0);
    let settings = settings(request);
    let run = numeric::continuation(&mut statics, &x0, &settings).map_err(|e| {
        AnalysisError::NoEquilibrium {
            vary: request.vary.clone(),
            value: request.from,
            why: match e {
                ShootingError::NoConvergence { .. } if !finite_at(problem, &values, &x0) => {
                    let at: Vec<String> = (problem.state[..n / 2].iter().zip(&x0))
                        .map(|(q, v)| format!("{q} = {v}"))
                        .collect();
                    format!(
                        "the equations are not finite at {} (a singular mass matrix there, det M = 0, or a division by zero)",
                        at.join(", ")
                    )
                }
                ShootingError::NoConvergence {
                    iterations,
                    residual,
                } => format!(
                    "Newton did not converge in {iterations} iterations (max |f| = {residual:.3e})"
                ),
                e => e.to_string(),
            },
        }
    })?;
    finish(&mut statics, run)
}

/// Whether f(y) is finite at `y` (not where the mass matrix is singular).
fn finite_at(problem: &OrbitProblem, values: &HashMap<String, f64>, y: &[f64]) -> bool {
    let Ok(p) = problem.param_vector(values) else {
        return true;
    };
    let mut dy = vec![0.0; y.len()];
    problem.system(&p).rhs(0.0, y, &mut dy);
    dy.iter().all(|v| v.is_finite())
}

/// The branch crossing `branch` at its first branch point
/// ([`crate::numeric::branching::crossing_branch`]), followed toward the
/// end of `request` where it moves the parameter; `None` where `branch`
/// has no branch point.
pub fn equilibria_crossing(
    problem: &OrbitProblem,
    request: &EquilibriumRequest,
    branch: &EquilibriumBranch,
) -> Result<Option<EquilibriumBranch>, AnalysisError> {
    let points = &branch.run.points;
    let Some(i) = points.iter().position(|p| p.tag == Some(Tag::BranchPoint)) else {
        return Ok(None);
    };
    let (bp, incoming) = (&points[i], &points[i.saturating_sub(1)].tangent);
    let mut statics = statics(problem, request, &Unwatched);
    let toward = (request.to - request.from).signum();
    let run = crate::numeric::branching::crossing_branch(
        &mut statics,
        bp,
        incoming,
        &settings(request),
        toward,
    )
    .map_err(crate::numeric::NumericError::from)?;
    finish(&mut statics, run).map(Some)
}

fn check(request: &EquilibriumRequest) -> Result<(), AnalysisError> {
    let (from, to) = (request.from, request.to);
    if !(from.is_finite() && to.is_finite()) || from == to {
        return Err(AnalysisError::Invalid {
            field: "vary",
            why: format!(
                "{} from {from} to {to}: two different finite values",
                request.vary
            ),
        });
    }
    super::check_steps(request.step, 1, request.max_points)
}

fn statics<'a>(
    problem: &'a OrbitProblem,
    request: &EquilibriumRequest,
    watch: &'a dyn Watch,
) -> Statics<'a> {
    Statics {
        problem,
        values: request.fixed.clone(),
        vary: request.vary.clone(),
        watch,
        max_points: request.max_points,
    }
}

fn settings(request: &EquilibriumRequest) -> Settings {
    let (from, to) = (request.from, request.to);
    let step = request.step.unwrap_or((to - from).abs() / 50.0);
    Settings {
        from,
        to,
        bounds: (from.min(to), from.max(to)),
        step,
        min_step: step * 1e-4,
        max_step: step * 4.0,
        max_points: request.max_points,
        // a branch switched to sets out steep in the state: steps sized by
        // its first tangent would skip over its curve
        per_lambda: false,
        tolerance: 1e-11,
        trivial: 0,
        spectrum: Spectrum::Eigenvalues,
        located: true,
    }
}

/// The points of a run, a Hopf point's Lyapunov coefficient computed.
fn finish(statics: &mut Statics<'_>, run: Run) -> Result<EquilibriumBranch, AnalysisError> {
    let n = statics.problem.state.len() / 2;
    let mut points = Vec::with_capacity(run.points.len());
    for p in &run.points {
        let hopf = match p.tag == Some(Tag::Hopf) {
            true => {
                let mut sys = statics
                    .system(p.lambda)
                    .map_err(crate::numeric::NumericError::from)?;
                Some(
                    crate::numeric::hopf::first_lyapunov(sys.as_mut(), &p.x)
                        .map_err(crate::numeric::NumericError::from)?,
                )
            }
            false => None,
        };
        let largest = p.multipliers.iter().map(|z| z.norm()).fold(1.0, f64::max);
        points.push(BranchEquilibrium {
            value: p.lambda,
            coordinates: p.x[..n].to_vec(),
            stable: p.multipliers.iter().all(|z| z.re <= 1e-8 * largest),
            eigenvalues: p.multipliers.clone(),
            tag: p.tag,
            hopf,
        });
    }
    let finite = points.iter().all(|p| {
        p.value.is_finite()
            && p.coordinates.iter().all(|v| v.is_finite())
            && p.eigenvalues
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite())
    });
    if !finite {
        return Err(crate::numeric::NumericError::NotFinite(
            "an equilibrium of the branch is not finite".into(),
        )
        .into());
    }
    Ok(EquilibriumBranch {
        points,
        stop: run.stop,
        vary: statics.vary.clone(),
        run,
    })
}
