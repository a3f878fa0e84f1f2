//! Stage 2: the derivation pipeline end to end: model → Lagrangian → Euler–Lagrange →
//! accelerations → scaling → series → quasilinear form. One immutable value.

pub mod check;
pub mod euler_lagrange;
pub mod expansion;
pub mod lagrangian;
pub mod mass_series;
pub mod rescale;
pub mod scaling;

use crate::model::{Model, ModelError};
use crate::symbolic::profile::timed;
use euler_lagrange::{Accelerations, EquationsOfMotion, EulerLagrangeError};
use expansion::{ExpansionError, QuasiLinear, SeriesSystem};
use lagrangian::Lagrangian;
use scaling::ScaledSystem;

/// Errors of the whole derivation.
#[derive(Clone, Debug, thiserror::Error)]
pub enum DeriveError {
    /// The model file or variant.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The equations of motion.
    #[error(transparent)]
    EulerLagrange(#[from] EulerLagrangeError),
    /// Scaling and series.
    #[error(transparent)]
    Expansion(#[from] ExpansionError),
    /// The Symbolica lock (one instance per user) could not be taken.
    #[error(transparent)]
    Lock(#[from] crate::symbolic::session::LockError),
}

/// Everything derived for one model, variant and order.
///
/// ```
/// use pendula::derive::Forcing;
/// let m = pendula::Model::load("derivations/elliptic_pendulum.toml".as_ref()).unwrap();
/// let d = pendula::derive(&m, "exact", 1).unwrap();
/// // phi'' + Omega^2 phi = sin(tau) - nu phi cos(tau)/mu + ...: period 2 pi
/// let Forcing::Periodic(t) = d.forcing() else { panic!("periodic") };
/// assert!((t - 2.0 * std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(d.scaled.coordinates, ["phi"]);
/// ```
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The model with the variant applied.
    pub model: Model,
    /// Variant name.
    pub variant: String,
    /// Requested order.
    pub order: i64,
    /// Truncation of the variant, if any.
    pub truncate: Option<i64>,
    /// T, V, L.
    pub lagrangian: Lagrangian,
    /// M q̈ = f.
    pub equations: EquationsOfMotion,
    /// q̈ in physical variables.
    pub accelerations: Accelerations,
    /// Scaled exact accelerations.
    pub scaled: ScaledSystem,
    /// The series in 1/μ.
    pub series: SeriesSystem,
    /// The quasilinear form.
    pub quasilinear: QuasiLinear,
}

/// How the scaled equations depend on time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Forcing {
    /// They do not: any period is possible, none is given.
    Autonomous,
    /// They are periodic with this smallest period (from the harmonics
    /// k·τ of their trigonometric arguments, checked numerically).
    Periodic(f64),
    /// They depend on time, but not periodically with a period found that way.
    NotPeriodic,
}

/// An order asked for beyond a variant's truncation.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{order} exceeds the truncation of variant '{variant}' (its equations stop at {mu}^-{truncation})"
)]
pub struct TruncationError {
    /// The order asked for.
    pub order: i64,
    /// The variant.
    pub variant: String,
    /// The large parameter.
    pub mu: String,
    /// The order the variant's equations stop at.
    pub truncation: i64,
}

impl Derivation {
    /// `order` within the variant's truncation (every order is, without one).
    pub fn within_truncation(&self, order: i64) -> Result<(), TruncationError> {
        match self.truncate.filter(|t| order > *t) {
            Some(truncation) => Err(TruncationError {
                order,
                variant: self.variant.clone(),
                mu: self.scaled.large_parameter.clone(),
                truncation,
            }),
            None => Ok(()),
        }
    }

    /// The order of the series actually derived: the requested order, capped
    /// by the variant's truncation.
    pub fn series_order(&self) -> i64 {
        self.truncate.map_or(self.order, |t| t.min(self.order))
    }

    /// The truncation of the right-hand side the variant asks for (`None`:
    /// the exact equations), capped by the requested order.
    pub fn rhs_truncation(&self) -> Option<i64> {
        self.truncate.map(|t| t.min(self.order))
    }

    /// The series and the quasilinear form with parameter values substituted
    /// (exact numbers; the other fields unchanged), for solvers that work at
    /// given values (harmonic balance).
    pub fn at_values(mut self, values: &[(String, symbolica::atom::Atom)]) -> Derivation {
        use symbolica::atom::AtomCore;
        let put = |a: &mut symbolica::atom::Atom| {
            for (k, v) in values {
                *a = crate::symbolic::subs(a, k, v);
            }
            *a = a.expand();
        };
        self.series
            .series
            .iter_mut()
            .flatten()
            .for_each(|(_, a)| put(a));
        self.quasilinear
            .stiffness
            .iter_mut()
            .chain(self.quasilinear.damping.iter_mut())
            .flatten()
            .for_each(put);
        self.quasilinear
            .forcing
            .iter_mut()
            .flatten()
            .for_each(|(_, a)| put(a));
        self
    }

    /// The forcing period of the scaled equations in their time τ: for
    /// harmonics cos(kᵢτ + cᵢ), sin(kᵢτ + cᵢ) with rational kᵢ, T = 2π/gcd(kᵢ),
    /// accepted when the accelerations agree at τ and τ + T at sample points.
    pub fn forcing(&self) -> Forcing {
        forcing_period(&self.scaled.accelerations, &self.scaled.time)
    }

    /// The forcing's frequency as an expression of the parameters, where
    /// every harmonic's rate kᵢ = ∂argᵢ/∂τ is a rational multiple rᵢ of one
    /// expression B (e.g. `omega`, `2*omega`): gcd(rᵢ)·B, so that the period
    /// is 2π/(gcd(rᵢ)·B) at any values (`None`: no such common rate).
    pub fn forcing_rate(&self) -> Option<symbolica::atom::Atom> {
        use crate::symbolic::{calls_of, diff, name_of, rational};
        use num_integer::Integer;
        let time = &self.scaled.time;
        let mut rates: Vec<symbolica::atom::Atom> = Vec::new();
        for e in &self.scaled.accelerations {
            for call in calls_of(e, time) {
                let symbolica::atom::AtomView::Fun(c) = call.as_view() else {
                    continue;
                };
                if !matches!(name_of(c.get_symbol()).as_str(), "sin" | "cos") {
                    continue;
                }
                if let Some(arg) = c.iter().next().map(|a| a.to_owned()) {
                    rates.push(diff(&arg, time));
                }
            }
        }
        let base = rates.first()?.clone();
        let mut g: Option<num_rational::BigRational> = None;
        for k in &rates {
            let ratio = symbolica::atom::AtomCore::together(&(k.clone() / base.clone()));
            let r = num_traits::Signed::abs(&rational(ratio.as_view())?);
            g = Some(match g {
                None => r,
                Some(g) => num_rational::BigRational::new(
                    g.numer().gcd(r.numer()),
                    g.denom().lcm(r.denom()),
                ),
            });
        }
        let g = g?;
        let (p, q) = (
            num_traits::ToPrimitive::to_i64(g.numer())?,
            num_traits::ToPrimitive::to_i64(g.denom())?,
        );
        Some(symbolica::atom::Atom::num(p) * base / symbolica::atom::Atom::num(q))
    }
}

/// See [`Derivation::forcing`].
pub(crate) fn forcing_period(exprs: &[symbolica::atom::Atom], time: &str) -> Forcing {
    use crate::symbolic::{calls_of, diff, eval, name_of, rational, symbols};
    use num_integer::Integer;
    use num_rational::BigRational;
    if !exprs.iter().any(|e| symbols(e).contains(time)) {
        return Forcing::Autonomous;
    }
    let mut rate: Option<BigRational> = None;
    // every call with τ in its arguments, nested ones included: sin and cos
    // give the harmonics; other functions of them are checked numerically below
    for e in exprs {
        for call in calls_of(e, time) {
            let symbolica::atom::AtomView::Fun(c) = call.as_view() else {
                continue;
            };
            if !matches!(name_of(c.get_symbol()).as_str(), "sin" | "cos") {
                continue;
            }
            let Some(arg) = c.iter().next().map(|a| a.to_owned()) else {
                continue;
            };
            let k = diff(&arg, time);
            let Some(k) = rational(k.as_view()) else {
                return Forcing::NotPeriodic;
            };
            let k = num_traits::Signed::abs(&k);
            rate = Some(match rate {
                None => k,
                Some(r) => BigRational::new(r.numer().gcd(k.numer()), r.denom().lcm(k.denom())),
            });
        }
    }
    let Some(rate) = rate.filter(|r| !num_traits::Zero::is_zero(r)) else {
        return Forcing::NotPeriodic;
    };
    let period = std::f64::consts::TAU / num_traits::ToPrimitive::to_f64(&rate).unwrap_or(f64::NAN);
    if !period.is_finite() {
        return Forcing::NotPeriodic;
    }
    // the harmonics' period is the equations' period only if time enters
    // through them alone: compare at sample points
    for (i, e) in exprs.iter().enumerate() {
        for s in 0..3 {
            let mut env: std::collections::HashMap<String, f64> = symbols(e)
                .into_iter()
                .enumerate()
                .map(|(j, n)| (n, 0.618_034 + 0.297_1 * (j + 2 * s + i) as f64))
                .collect();
            let t0 = 0.4142135624 + s as f64;
            env.insert(time.to_string(), t0);
            let a = eval(e, &env);
            env.insert(time.to_string(), t0 + period);
            let b = eval(e, &env);
            match (a, b) {
                (Ok(a), Ok(b)) if (a - b).abs() <= 1e-9 * (1.0 + a.abs()) => {}
                (Ok(a), Ok(_)) if !a.is_finite() => {}
                _ => return Forcing::NotPeriodic,
            }
        }
    }
    Forcing::Periodic(period)
}

/// Run the pipeline, and check it against the `[[checks]]` bound to the
/// variant (the base variant's, unless a variant declares its own; a mismatch
/// is an error at the check, naming the coordinate, the point and both values).
///
/// ```
/// use pendula::{Model, derive};
/// let m = Model::load("derivations/simple_pendulum.toml".as_ref()).unwrap();
/// // q'' = -mu sin(q/mu) = -q + q^3/(6 mu^2) + O(mu^-4)
/// let d = derive(&m, "exact", 3).unwrap();
/// let series = &pendula::report::json(&d).accelerations[0].series;
/// let terms: Vec<(i64, &str)> = series.iter().map(|t| (t.order, t.expr.as_str())).collect();
/// assert_eq!(terms, [(0, "-q"), (2, "1/6*q^3")]);
/// ```
pub fn derive(model: &Model, variant: &str, order: i64) -> Result<Derivation, DeriveError> {
    let d = derive_unchecked(model, variant, order)?;
    // `d.model` carries the checks bound to this variant (the base's, or its own)
    let outcomes = crate::derive::check::textbook(&d.model, &d.accelerations);
    if let Some((k, o)) = outcomes.iter().enumerate().find(|(_, o)| !o.passed) {
        return Err(check_error(&d.model, k, o).into());
    }
    Ok(d)
}

/// The error of a failed `[[checks]]` entry `k`, at its acceleration.
pub fn check_error(m: &Model, k: usize, o: &crate::derive::check::Outcome) -> ModelError {
    let c = &m.checks[k];
    let message = match c.form {
        crate::model::CheckForm::Acceleration => format!(
            "the derived {}_tt is {:e}, the check gives {:e} at {}",
            o.coordinate, o.derived, o.expected, o.point
        ),
        crate::model::CheckForm::Equation => format!(
            "with the derived accelerations the equation is {:e}, not 0, at {}",
            o.derived, o.point
        ),
    };
    m.error_at(Some(&c.expr), "", message)
}

/// Run the pipeline without the `[[checks]]` (`pendula check` reports them).
pub fn derive_unchecked(
    model: &Model,
    variant: &str,
    order: i64,
) -> Result<Derivation, DeriveError> {
    crate::symbolic::session::acquire_lock()?;
    if !(0..=expansion::MAX_ORDER).contains(&order) {
        return Err(ExpansionError::Order {
            order,
            max: expansion::MAX_ORDER,
        }
        .into());
    }
    let (m, truncate) = model.with_variant(variant)?;
    // no [scaling]: no large parameter, the exact equations only
    let order = if m.scaling.physical { 0 } else { order };
    let t = |stage: &str| format!("derive {} ({variant}, order {order}): {stage}", m.name);
    let lagrangian = timed(|| t("Lagrangian"), || lagrangian::lagrangian(&m));
    let equations = timed(
        || t("Euler-Lagrange"),
        || euler_lagrange::euler_lagrange(&lagrangian),
    );
    let accelerations = timed(
        || t("accelerations"),
        || euler_lagrange::accelerations(&equations, &m),
    )?;
    let scaled = timed(
        || t("scaling"),
        || scaling::scale(&equations, &accelerations, &m),
    )?;
    let file = m.file.display().to_string();
    // coupled systems: series first from the mass-matrix form (only M₀ is
    // inverted); one coordinate, or a singular M₀: the series of the exact
    // accelerations
    let series = timed(
        || t("series"),
        || -> Result<_, DeriveError> {
            Ok(if scaled.coordinates.len() > 1 {
                match mass_series::expand_mass_form(&scaled, order, truncate, &file)? {
                    Ok(s) => s,
                    Err(why) => expansion::SeriesSystem {
                        note: Some(why.to_string()),
                        ..expansion::expand(&scaled, order, truncate, &file)?
                    },
                }
            } else {
                expansion::expand(&scaled, order, truncate, &file)?
            })
        },
    )?;
    let quasilinear = timed(|| t("quasilinear form"), || expansion::quasilinear(&series));
    Ok(Derivation {
        model: m,
        variant: variant.to_string(),
        order,
        truncate,
        lagrangian,
        equations,
        accelerations,
        scaled,
        series,
        quasilinear,
    })
}

/// The pipeline for every variant of a model, the base variant first.
pub fn derive_all(model: &Model, order: i64) -> Result<Vec<Derivation>, DeriveError> {
    model
        .variant_names()
        .iter()
        .map(|v| derive(model, v, order))
        .collect()
}
