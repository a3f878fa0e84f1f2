//! Periodic orbits of autonomous equations y' = f(y) whose period T is an
//! unknown: free oscillations and limit cycles.
//!
//! Shooting on the unknowns (y₀, T) with G(y₀, T) = Φ_T(y₀) − y₀ = 0 and
//! conditions that fix what the flow leaves free, solved by Gauss–Newton
//! (least squares through the SVD, since a conservative family makes one
//! row of G redundant); the Jacobian of G is (M − I | f(Φ_T(y₀))), M the
//! monodromy matrix. The conditions, y = (q, q'):
//! - an isolated orbit (a limit cycle): the phase, q̇ₖ(0) = 0 (the orbit
//!   starts at a turning point of coordinate k);
//! - a member of a conservative family by its amplitude: qₖ(0) = A and
//!   q̇ₖ(0) = 0;
//! - a member of a conservative family by its period: T fixed, q̇ₖ(0) = 0;
//! - a member of a conservative family by its energy: E(y₀) = E, q̇ₖ(0) = 0.
//!
//! An autonomous orbit has the multiplier 1 (along f), a conservative family
//! a second one (across the family); they are reported apart, with their
//! distance from 1 as a measure of the accuracy.

use super::floquet::{ShootingError, monodromy, multipliers, shooting_options};
use crate::compile::system::System;
use nalgebra::{Complex, DMatrix, DVector};

/// What fixes the orbit besides periodicity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Condition {
    /// An isolated orbit; its phase by q̇ₖ(0) = 0 (k the coordinate).
    Isolated {
        /// The coordinate k.
        coordinate: usize,
    },
    /// A conservative family member at a turning point qₖ(0) = A, q̇ₖ(0) = 0.
    Amplitude {
        /// The coordinate k.
        coordinate: usize,
        /// A.
        value: f64,
    },
    /// A conservative family member of period T, q̇ₖ(0) = 0.
    Period {
        /// The coordinate k.
        coordinate: usize,
        /// T.
        period: f64,
    },
    /// A conservative family member of energy E (the `energy` function of
    /// [`free_orbit`]), q̇ₖ(0) = 0.
    Energy {
        /// The coordinate k.
        coordinate: usize,
        /// E.
        value: f64,
    },
}

impl Condition {
    /// How many multipliers equal 1 whatever the orbit: 1 for an isolated
    /// orbit, 2 for a member of a conservative family.
    pub fn trivial(&self) -> usize {
        match self {
            Condition::Isolated { .. } => 1,
            _ => 2,
        }
    }
}

/// An orbit found with its period.
#[derive(Clone, Debug)]
pub struct FreeOrbit {
    /// The state at t = 0.
    pub initial: Vec<f64>,
    /// The period.
    pub period: f64,
    /// The multipliers that decide stability, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// The trivial multipliers (closest to 1), whose distance from 1 measures
    /// the accuracy.
    pub trivial: Vec<Complex<f64>>,
}

/// E(y) and ∂E/∂y, for [`Condition::Energy`].
pub type EnergyFn<'a> = &'a mut dyn FnMut(&[f64]) -> (f64, Vec<f64>);

/// The orbit near (`guess`, `period_guess`) under `cond` (Gauss–Newton, at
/// most 40 iterations; the shooting tolerances rtol 1e-12, atol 1e-14);
/// `energy` is needed by [`Condition::Energy`] only.
pub fn free_orbit(
    sys: &mut dyn System,
    guess: &[f64],
    period_guess: f64,
    cond: Condition,
    mut energy: Option<EnergyFn<'_>>,
) -> Result<FreeOrbit, ShootingError> {
    let n = guess.len();
    let half = n / 2;
    let opts = shooting_options();
    let (mut y, mut t) = (guess.to_vec(), period_guess);
    let free_t = !matches!(cond, Condition::Period { .. });
    if let Condition::Period { period, .. } = cond {
        t = period;
    }
    if let Condition::Amplitude { coordinate, value } = cond {
        y[coordinate] = value;
    }
    let mut residual = f64::INFINITY;
    for _ in 0..40 {
        let (end, m) = monodromy(sys, t, &y, &opts)?;
        let mut f_end = vec![0.0; n];
        sys.rhs(t, &end, &mut f_end);
        // rows: G (n), then the conditions
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut r: Vec<f64> = Vec::new();
        for i in 0..n {
            let mut row: Vec<f64> = (0..n).map(|j| m[(i, j)] - f64::from(i == j)).collect();
            if free_t {
                row.push(f_end[i]);
            }
            rows.push(row);
            r.push(end[i] - y[i]);
        }
        let unknowns = n + usize::from(free_t);
        let mut unit = |k: usize, value: f64, rows: &mut Vec<Vec<f64>>| {
            let mut row = vec![0.0; unknowns];
            row[k] = 1.0;
            rows.push(row);
            r.push(value);
        };
        match cond {
            Condition::Isolated { coordinate } | Condition::Period { coordinate, .. } => {
                unit(half + coordinate, y[half + coordinate], &mut rows)
            }
            Condition::Amplitude { coordinate, value } => {
                unit(coordinate, y[coordinate] - value, &mut rows);
                unit(half + coordinate, y[half + coordinate], &mut rows);
            }
            Condition::Energy { coordinate, value } => {
                unit(half + coordinate, y[half + coordinate], &mut rows);
                let f = energy
                    .as_mut()
                    .expect("an energy function for Condition::Energy");
                let (e, grad) = f(&y);
                let mut row = grad;
                row.resize(unknowns, 0.0);
                rows.push(row);
                r.push(e - value);
            }
        }
        let scale = 1.0 + y.iter().map(|x| x.abs()).fold(0.0, f64::max);
        residual = r.iter().map(|x| x.abs()).fold(0.0, f64::max);
        if residual < 1e-11 * scale {
            return Ok(found(y, t, &m, cond));
        }
        let jac = DMatrix::from_fn(rows.len(), unknowns, |i, j| rows[i][j]);
        let b = DVector::from_iterator(r.len(), r.iter().map(|x| -x));
        let step = jac
            .svd(true, true)
            .solve(&b, 1e-13)
            .map_err(|_| ShootingError::Singular)?;
        // a step below the integration's resolution: converged as far as it goes
        let tiny = step.iter().map(|x| x.abs()).fold(0.0, f64::max) < 1e-10 * scale;
        for j in 0..n {
            y[j] += step[j];
        }
        if tiny && residual < 1e-9 * scale {
            return Ok(found(y, t, &m, cond));
        }
        if free_t {
            // a step may not reverse or collapse the period
            t = (t + step[n]).max(0.5 * t);
        }
    }
    Err(ShootingError::NoConvergence {
        iterations: 40,
        residual,
    })
}

/// The orbit at (y, t) with monodromy `m`: its multipliers, the trivial
/// ones of `cond` apart.
fn found(initial: Vec<f64>, period: f64, m: &DMatrix<f64>, cond: Condition) -> FreeOrbit {
    let (trivial, multipliers) = split_trivial(multipliers(m), cond.trivial());
    FreeOrbit {
        initial,
        period,
        multipliers,
        trivial,
    }
}

/// The `k` multipliers closest to 1, and the others (largest modulus first).
fn split_trivial(mut all: Vec<Complex<f64>>, k: usize) -> (Vec<Complex<f64>>, Vec<Complex<f64>>) {
    let one = Complex::new(1.0, 0.0);
    let mut trivial = Vec::new();
    for _ in 0..k.min(all.len()) {
        let i = (0..all.len())
            .min_by(|&a, &b| (all[a] - one).norm().total_cmp(&(all[b] - one).norm()))
            .expect("a multiplier");
        trivial.push(all.remove(i));
    }
    (trivial, all)
}

/// The time the flow from `y0` takes to come round: between the first and
/// the third sign change of q̇ₖ (k = `coordinate`), by RK4 with steps of
/// `scale`/200 over at most 50 `scale` (`scale`: a rough period, e.g. from
/// the linearisation). A period guess that holds at large amplitude, where
/// the linear one is far off.
pub fn return_period(
    sys: &mut dyn System,
    y0: &[f64],
    coordinate: usize,
    scale: f64,
) -> Option<f64> {
    let k = y0.len() / 2 + coordinate;
    let steps = 200 * 50;
    let (mut changes, mut last) = (Vec::new(), None::<(f64, f64)>);
    let _ = crate::numeric::integrate::rk4(
        |t, y, dy| sys.rhs(t, y, dy),
        0.0,
        y0,
        50.0 * scale,
        steps,
        |t, y| {
            let v = y[k];
            if let Some((t0, v0)) = last
                && v0 != 0.0
                && v != 0.0
                && (v0 < 0.0) != (v < 0.0)
            {
                // the crossing by linear interpolation
                changes.push(t0 + (t - t0) * v0 / (v0 - v));
            }
            if v != 0.0 {
                last = Some((t, v));
            }
        },
    );
    match changes[..] {
        [t1, _, t3, ..] => Some(t3 - t1),
        _ => None,
    }
}

/// The time scale of the equations: 2π over their lowest frequency
/// linearised at rest, when rest is an equilibrium and they oscillate there;
/// else 2π over the linearisation's spectral radius; else 2π.
pub fn time_scale(sys: &mut dyn crate::compile::system::System) -> f64 {
    let n = sys.dim();
    let rest = vec![0.0; n];
    let mut f = vec![0.0; n];
    sys.rhs(0.0, &rest, &mut f);
    let tau = 2.0 * std::f64::consts::PI;
    if f.iter().any(|v| v.abs() > 1e-9) {
        return tau;
    }
    let mut jac = vec![0.0; n * n];
    sys.jacobian(0.0, &rest, &mut jac);
    let eig = nalgebra::DMatrix::from_row_slice(n, n, &jac).complex_eigenvalues();
    let lowest = eig
        .iter()
        .map(|z| z.im.abs())
        .filter(|w| *w > 1e-9)
        .min_by(f64::total_cmp);
    let radius = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    match lowest {
        Some(w) => tau / w,
        None if radius > 1e-9 => tau / radius,
        None => tau,
    }
}
