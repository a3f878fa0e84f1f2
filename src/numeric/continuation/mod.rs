//! Pseudo-arclength continuation of the zeros of F(x, λ) = 0, x ∈ ℝᵐ, with
//! F: ℝᵐ⁺¹ → ℝʳ (r ≥ m: a conservative family's shooting has one redundant
//! row), through turning points, with the bifurcations of periodic orbits
//! located on the way.
//!
//! A point is z = (x, λ); the tangent t solves [J; t₋ᵀ] t = (0, 1) for the
//! Jacobian J = (∂F/∂x | ∂F/∂λ) (∂F/∂λ by central differences of F) and the
//! previous tangent t₋, normalised (so the direction never reverses). A step
//! of arclength h predicts z + h t and corrects by Gauss–Newton on
//! (F(z), tᵀ(z − z_pred)) = 0 (least squares through the SVD). Arclength is
//! the Euclidean norm of z: the unknowns as they are (the state at τ = 0,
//! the period where it is one) and the parameter.
//!
//! Test functions, each watched for a change of sign between two points and
//! then located by the Illinois method on the arclength of the step:
//! - fold: t_λ, the parameter's component of the tangent;
//! - branch point: det [J; tᵀ] (square problems only);
//! - period doubling: det(M + I), M the monodromy matrix (a real multiplier
//!   through −1);
//! - Neimark–Sacker: Π (|μ|² − 1) over the complex pairs of multipliers, on
//!   orbits that do not preserve volume (det M ≠ 1), a change counted only
//!   where the test is beyond rounding at one end at least;
//! - Krein collision: on volume-preserving orbits (det M = 1, decided at each
//!   point from its monodromy, not from the model file), the discriminant
//!   of the multipliers' polynomial in ρ = λ + 1/λ, where two pairs on the
//!   unit circle collide and leave it (`circle.rs` has the maths).
//!
//! An equilibrium branch ([`Spectrum::Eigenvalues`]: the evaluation's
//! matrix is the flow's Jacobian ∂f/∂y, its eigenvalues watched instead of
//! multipliers) has the fold and branch-point tests, the Hopf test Π Re μ
//! over the complex pairs of a flow that does not preserve volume, and
//! Krein's test on the squared eigenvalues of one that does (`axis.rs`).
//!
//! A narrow period-doubling tongue or Krein instability interval can lie
//! within one step, both edges at once, so that its test has the same sign
//! at both ends: where the parabola through it at the last three points
//! dips through zero between the last two, the step is halved until the
//! edges are bracketed one by one (or the step is 8 times its minimum).

mod axis;
mod circle;
mod locate;
mod near;
pub use axis::eigenvalues;
use near::at_lambda;
pub use near::{point_near, zero_near};
mod stop;
pub use stop::Stop;

use super::floquet::{ShootingError, multipliers};
use locate::{crosses_unseen, dips_through_zero, locate_all};
use nalgebra::{Complex, DMatrix, DVector};

/// F at (x, λ), with ∂F/∂x and the monodromy matrix of the orbit.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// F(x, λ), r rows.
    pub f: Vec<f64>,
    /// ∂F/∂x, r × m.
    pub fx: DMatrix<f64>,
    /// The monodromy matrix of the orbit from x (for
    /// [`Spectrum::Eigenvalues`], the Jacobian ∂f/∂y of the flow at the
    /// equilibrium x).
    pub monodromy: DMatrix<f64>,
}

/// What the matrix of an [`Evaluation`] is, and so which spectrum the tests
/// watch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spectrum {
    /// A periodic orbit's monodromy matrix: multipliers and the unit circle.
    Multipliers,
    /// An equilibrium's Jacobian: eigenvalues and the imaginary axis.
    Eigenvalues,
}

/// The problem continued: F and its Jacobian in x.
pub trait Branch {
    /// m, the number of unknowns besides λ.
    fn unknowns(&self) -> usize;
    /// F, ∂F/∂x and the monodromy matrix at (x, λ).
    fn evaluate(&mut self, x: &[f64], lambda: f64) -> Result<Evaluation, ShootingError>;
    /// F alone at (x, λ) (for ∂F/∂λ).
    fn value(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, ShootingError>;
    /// Whether the caller asks the run to stop (asked before each step;
    /// the run then ends with [`Stop::Interrupted`] and keeps its points).
    fn interrupted(&self) -> bool {
        false
    }
    /// Told each point found (the first is 1).
    fn found(&self, _points: usize) {}
    /// Whether x has left the region the caller follows the branch in
    /// (besides λ's bounds): the run ends at the first point outside it,
    /// with [`Stop::Left`].
    fn outside(&self, _x: &[f64]) -> bool {
        false
    }
}

/// How a continuation runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// λ at the start.
    pub from: f64,
    /// λ toward which the run sets out.
    pub to: f64,
    /// The interval of λ the run stays in: it ends where the branch leaves
    /// it (from and to, or wider for a branch that starts inside).
    pub bounds: (f64, f64),
    /// The first step's arclength.
    pub step: f64,
    /// The smallest step: below it the run stops, incomplete.
    pub min_step: f64,
    /// The largest step.
    pub max_step: f64,
    /// Whether the largest step is given per unit of λ, to be sized to the
    /// branch: at the first point it is divided by max(|t_λ|, 0.1), the
    /// tangent's λ component, so that steps can grow to move λ about as
    /// much on a branch steep in the state as on a flat one (the first and
    /// the smallest step stay as given: the start is as careful as before).
    pub per_lambda: bool,
    /// Most points.
    pub max_points: usize,
    /// Newton's tolerance: |F| < tolerance (1 + |x|) in the max norm.
    pub tolerance: f64,
    /// How many multipliers equal 1 whatever the orbit (left out of the
    /// multipliers reported).
    pub trivial: usize,
    /// Multipliers of orbits or eigenvalues of equilibria.
    pub spectrum: Spectrum,
    /// Whether the test functions are watched and their zeros located (off
    /// for a curve of bifurcations, whose own special points its caller
    /// finds: there the tests of one-parameter families mean nothing).
    pub located: bool,
}

/// A bifurcation found between two points and located.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Tag {
    /// A turning point of λ.
    Fold,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
    /// A branch point (another branch crosses).
    BranchPoint,
    /// Two pairs of multipliers colliding on the unit circle of a
    /// volume-preserving orbit, leaving it (or coming back to it); of an
    /// equilibrium, two pairs of eigenvalues on the imaginary axis.
    Krein,
    /// A complex pair of an equilibrium's eigenvalues through the imaginary
    /// axis.
    Hopf,
}

impl Tag {
    /// The short name: `fold`, `PD`, `NS`, `BP`, `Krein`, `Hopf`.
    pub fn name(self) -> &'static str {
        match self {
            Tag::Hopf => "Hopf",
            Tag::Fold => "fold",
            Tag::PeriodDoubling => "PD",
            Tag::NeimarkSacker => "NS",
            Tag::BranchPoint => "BP",
            Tag::Krein => "Krein",
        }
    }
}

/// A point of the branch.
#[derive(Clone, Debug)]
pub struct Point {
    /// λ.
    pub lambda: f64,
    /// x.
    pub x: Vec<f64>,
    /// The unit tangent (x, λ).
    pub tangent: Vec<f64>,
    /// The multipliers, the trivial ones left out, largest modulus first
    /// (for [`Spectrum::Eigenvalues`], the eigenvalues, largest real part
    /// first).
    pub multipliers: Vec<Complex<f64>>,
    /// The monodromy matrix (the Jacobian, of an equilibrium).
    pub monodromy: DMatrix<f64>,
    /// The bifurcation located here, if any.
    pub tag: Option<Tag>,
    tests: Tests,
}

/// The values of the test functions at a point.
#[derive(Clone, Copy, Debug)]
struct Tests {
    fold: f64,
    branch: Option<f64>,
    /// The smallest singular value of J (m × (m + 1), rank m − 1 at a
    /// branch point): to first order proportional to the distance to a
    /// branch point, whichever branch the point is on.
    nearness: Option<f64>,
    /// det(M + I), of an orbit.
    doubling: Option<f64>,
    /// Π (|μ|² − 1) over the complex pairs and their count, on an orbit
    /// that does not preserve volume (of an equilibrium: Π Re μ).
    torus: Option<(f64, usize)>,
    /// Krein's discriminant and whether its closest roots meet where pairs
    /// on the circle (the axis) collide, on a volume-preserving orbit
    /// (equilibrium).
    krein: Option<(f64, bool)>,
}

/// A continuation run: its points, and why it stopped.
#[derive(Clone, Debug)]
pub struct Run {
    /// The points in order of arclength.
    pub points: Vec<Point>,
    /// Why it stopped.
    pub stop: Stop,
}

impl Run {
    /// Whether it reached `to` or the start's λ again (not where it stopped
    /// at `max_points`, short of them).
    pub fn complete(&self) -> bool {
        self.stop.complete()
    }
}

/// Continue the branch through (x₀, λ₀ = `settings.from`), a zero of F (the
/// corrector makes it one), toward `settings.to`.
pub fn continuation(
    branch: &mut dyn Branch,
    x0: &[f64],
    settings: &Settings,
) -> Result<Run, ShootingError> {
    let m = branch.unknowns();
    let mut seed = vec![0.0; m + 1];
    seed[m] = (settings.to - settings.from).signum();
    continuation_along(branch, x0, &seed, settings)
}

/// [`continuation`] setting out along `seed` (z = (x, λ)): the first point
/// is corrected on the hyperplane seedᵀ(z − z₀) = 0 and its tangent
/// oriented along `seed`.
pub fn continuation_along(
    branch: &mut dyn Branch,
    x0: &[f64],
    seed: &[f64],
    settings: &Settings,
) -> Result<Run, ShootingError> {
    let mut z0 = x0.to_vec();
    z0.push(settings.from);
    let first = correct(branch, &z0, seed, settings)?;
    let mut points = vec![point(first, seed, settings)?];
    let sized;
    let settings = match settings.per_lambda {
        true => {
            let k = 1.0 / points[0].tangent[points[0].x.len()].abs().max(0.1);
            sized = Settings {
                max_step: k * settings.max_step,
                per_lambda: false,
                ..*settings
            };
            &sized
        }
        false => settings,
    };
    let mut h = settings.step;
    let end = |stop: Stop, points: Vec<Point>| Run { points, stop };
    branch.found(points.len());
    loop {
        if branch.interrupted() {
            let at = points.last().map_or(settings.from, |p| p.lambda);
            return Ok(end(Stop::Interrupted { at }, points));
        }
        // the point limit short of `to` is an incomplete run: the branch
        // goes on, and more points or longer steps follow it
        if points.len() >= settings.max_points {
            let at = points.last().map_or(settings.from, |p| p.lambda);
            let stop = Stop::PointLimit {
                points: points.len(),
                at,
                to: settings.to,
            };
            return Ok(end(stop, points));
        }
        let a = points.last().expect("a point").clone();
        let za = z_of(&a);
        let pred: Vec<f64> = za.iter().zip(&a.tangent).map(|(z, t)| z + h * t).collect();
        let next = correct(branch, &pred, &a.tangent, settings)
            .and_then(|c| Ok((c.iterations, point(c, &a.tangent, settings)?)));
        let (iterations, b) = match next {
            // the corrector kept near the prediction (no hop to another
            // branch) and the tangent turned by less than about 26°
            Ok((k, b)) if dot(&a.tangent, &b.tangent) > 0.9 && dist(&z_of(&b), &pred) < 0.5 * h => {
                (k, b)
            }
            _ => {
                h *= 0.5;
                if h < settings.min_step {
                    let stop = Stop::NoOrbit {
                        min_step: settings.min_step,
                        at: a.lambda,
                    };
                    return Ok(end(stop, points));
                }
                continue;
            }
        };
        let (lo, hi) = settings.bounds;
        let bound = [(b.lambda > hi, hi), (b.lambda < lo, lo)]
            .into_iter()
            .find_map(|(out, at)| out.then_some(at));
        let (b, bound) = match bound {
            // the point at the bound itself; where the corrector fails
            // there, a shorter step comes closer first
            Some(at) => match at_lambda(branch, &a, &b, at, settings) {
                Ok(b) => (b, Some(at)),
                Err(_) if h * 0.5 >= settings.min_step => {
                    h *= 0.5;
                    continue;
                }
                Err(e) => return Err(e),
            },
            None => (b, None),
        };
        // a narrow doubling tongue or Krein interval crossed whole: its
        // test dips through zero and back within the step; a shorter step
        // resolves it
        if bound.is_none()
            && settings.located
            && h > 8.0 * settings.min_step
            && points.len() >= 2
            && dips_through_zero(&points[points.len() - 2], &a, &b)
        {
            h *= 0.5;
            continue;
        }
        // a branch point ahead within the step by the trend of its
        // nearness, yet no change of sign: the corrector may have landed on
        // the crossing branch; a shorter step stays on this one
        if bound.is_none()
            && settings.located
            && h > 8.0 * settings.min_step
            && points.len() >= 2
            && crosses_unseen(&points[points.len() - 2], &a, &b)
        {
            h *= 0.5;
            continue;
        }
        let Some(found) = locate_all(branch, &a, &b, h, settings) else {
            // a bifurcation passed but not located: a shorter step
            h *= 0.5;
            if h < settings.min_step {
                let stop = Stop::Unlocated {
                    from: a.lambda,
                    to: b.lambda,
                    min_step: settings.min_step,
                };
                return Ok(end(stop, points));
            }
            continue;
        };
        points.extend(found);
        // easy steps grow, hard ones shrink
        h = match iterations {
            0..=3 => (h * 1.5).min(settings.max_step),
            4..=6 => h,
            _ => (h * 0.7).max(settings.min_step),
        };
        let lambda = b.lambda;
        let left = branch.outside(&b.x);
        points.push(b);
        branch.found(points.len());
        if left {
            return Ok(end(Stop::Left { at: lambda }, points));
        }
        if let Some(bound) = bound {
            let stop = match bound == settings.from {
                true => Stop::TurnedBack { lambda },
                false => Stop::Reached { lambda },
            };
            return Ok(end(stop, points));
        }
    }
}

/// (x, λ) of a point.
fn z_of(p: &Point) -> Vec<f64> {
    let mut z = p.x.clone();
    z.push(p.lambda);
    z
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A corrected point: z, J and the monodromy matrix there.
struct Corrected {
    z: Vec<f64>,
    iterations: usize,
    jacobian: DMatrix<f64>,
    monodromy: DMatrix<f64>,
}

/// J = (∂F/∂x | ∂F/∂λ) at z, ∂F/∂λ by central differences.
pub(super) fn jacobian(
    branch: &mut dyn Branch,
    z: &[f64],
    e: &Evaluation,
) -> Result<DMatrix<f64>, ShootingError> {
    let m = z.len() - 1;
    let (x, l) = (&z[..m], z[m]);
    let d = 1e-6 * (1.0 + l.abs());
    let (up, down) = (branch.value(x, l + d)?, branch.value(x, l - d)?);
    let r = e.f.len();
    Ok(DMatrix::from_fn(r, m + 1, |i, j| match j < m {
        true => e.fx[(i, j)],
        false => (up[i] - down[i]) / (2.0 * d),
    }))
}

/// Gauss–Newton on (F(z), tᵀ(z − pred)) = 0 from `pred`, at most 12
/// iterations; stops where |F| < tolerance (1 + |x|) after a step below
/// 1e-9 (1 + |z|), or on a tiny residual.
fn correct(
    branch: &mut dyn Branch,
    pred: &[f64],
    t: &[f64],
    s: &Settings,
) -> Result<Corrected, ShootingError> {
    let m = pred.len() - 1;
    let mut z = pred.to_vec();
    let mut residual = f64::INFINITY;
    for iterations in 0..12 {
        let e = branch.evaluate(&z[..m], z[m])?;
        let scale = 1.0 + z[..m].iter().map(|v| v.abs()).fold(0.0, f64::max);
        residual = e.f.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if !residual.is_finite() {
            break;
        }
        let j = jacobian(branch, &z, &e)?;
        let r = e.f.len();
        let mut a = j.clone().insert_row(r, 0.0);
        for k in 0..=m {
            a[(r, k)] = t[k];
        }
        let mut b = DVector::from_iterator(r + 1, e.f.iter().map(|v| -v).chain([0.0]));
        b[r] = -dot(
            t,
            &z.iter().zip(pred).map(|(x, p)| x - p).collect::<Vec<_>>(),
        );
        if residual < s.tolerance * scale && b[r].abs() < 1e-9 * (1.0 + dot(&z, &z).sqrt()) {
            return Ok(Corrected {
                z,
                iterations,
                jacobian: j,
                monodromy: e.monodromy,
            });
        }
        let dz = solve(a, b)?;
        for k in 0..=m {
            z[k] += dz[k];
        }
    }
    Err(ShootingError::NoConvergence {
        iterations: 12,
        residual,
    })
}

/// The least-squares solution of a x = b through the SVD.
fn solve(a: DMatrix<f64>, b: DVector<f64>) -> Result<DVector<f64>, ShootingError> {
    let svd = a.svd(true, true);
    let eps = 1e-13 * svd.singular_values.max();
    svd.solve(&b, eps).map_err(|_| ShootingError::Singular)
}

/// The unit tangent at J oriented along `previous`.
fn tangent(j: &DMatrix<f64>, previous: &[f64]) -> Result<Vec<f64>, ShootingError> {
    let (r, n) = j.shape();
    let mut a = j.clone().insert_row(r, 0.0);
    for k in 0..n {
        a[(r, k)] = previous[k];
    }
    let mut b = DVector::zeros(r + 1);
    b[r] = 1.0;
    let t = solve(a, b)?;
    let norm = t.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(ShootingError::Singular);
    }
    Ok(t.iter().map(|v| v / norm).collect())
}

/// The point of a corrected z: its tangent, multipliers and tests.
fn point(c: Corrected, previous: &[f64], s: &Settings) -> Result<Point, ShootingError> {
    let m = c.z.len() - 1;
    let t = tangent(&c.jacobian, previous)?;
    let n = c.monodromy.nrows();
    let (all, doubling) = match s.spectrum {
        Spectrum::Multipliers => (
            multipliers(&c.monodromy),
            Some((c.monodromy.clone() + DMatrix::<f64>::identity(n, n)).determinant()),
        ),
        Spectrum::Eigenvalues => (eigenvalues(&c.monodromy), None),
    };
    let kept = without_trivial(all.clone(), s.trivial);
    let augmented = (c.jacobian.nrows() == m).then(|| {
        let mut a = c.jacobian.clone().insert_row(m, 0.0);
        for k in 0..=m {
            a[(m, k)] = t[k];
        }
        a
    });
    let branch_test = augmented.as_ref().map(|a| a.determinant());
    let nearness = augmented
        .is_some()
        .then(|| c.jacobian.singular_values().min());
    let (torus, krein) = match s.spectrum {
        Spectrum::Multipliers => {
            let preserving = circle::volume_preserving(&c.monodromy, &all);
            (
                (!preserving).then(|| circle::torus(&kept)),
                preserving.then(|| circle::krein(&kept)),
            )
        }
        Spectrum::Eigenvalues => {
            let preserving = axis::volume_preserving(&c.monodromy, &all);
            (
                (!preserving).then(|| axis::hopf(&kept)),
                preserving.then(|| axis::krein(&kept)),
            )
        }
    };
    Ok(Point {
        lambda: c.z[m],
        x: c.z[..m].to_vec(),
        tests: Tests {
            fold: t[m],
            branch: branch_test,
            nearness,
            doubling,
            torus,
            krein,
        },
        tangent: t,
        multipliers: kept,
        monodromy: c.monodromy,
        tag: None,
    })
}

/// The multipliers without the `k` closest to 1.
fn without_trivial(mut all: Vec<Complex<f64>>, k: usize) -> Vec<Complex<f64>> {
    let one = Complex::new(1.0, 0.0);
    for _ in 0..k.min(all.len()) {
        let i = (0..all.len())
            .min_by(|&a, &b| (all[a] - one).norm().total_cmp(&(all[b] - one).norm()))
            .expect("a multiplier");
        all.remove(i);
    }
    all
}
