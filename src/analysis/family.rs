//! Which periodic orbits a model has, and which of them a request picks.
//!
//! The equations decide the kind ([`OrbitKind::of`]):
//! - they depend on time: orbits of the forcing's period, isolated;
//! - they do not, and the model has `[dissipation]` or `[[forces]]`: isolated
//!   orbits (limit cycles) whose period is an unknown;
//! - they do not, and the model has neither: a conservative system, whose
//!   orbits come in one-parameter families; a member is picked by its
//!   amplitude at a turning point, its energy or its period ([`Member`]).
//!
//! A member by its energy E starts at the turning point of the first
//! coordinate where E(q e₀, 0) = E ([`turning_point`]).

use super::AnalysisError;
use super::continuation::Family;
use super::orbit::Period;
use crate::derive::{Derivation, Forcing};
use crate::model::Model;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The kind of periodic orbits of a model's equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrbitKind {
    /// Orbits of the forcing's period (the equations depend on time).
    Forced,
    /// Isolated orbits of autonomous equations that are not conservative:
    /// limit cycles, the period an unknown.
    LimitCycle,
    /// Families of orbits of conservative autonomous equations.
    Conservative,
}

impl OrbitKind {
    /// The kind of `d`'s orbits: forced where the equations depend on time,
    /// else conservative where the model has no `[dissipation]` and no
    /// `[[forces]]` (a force may do work; a potential may not).
    pub fn of(d: &Derivation) -> OrbitKind {
        match d.forcing() {
            Forcing::Autonomous if conservative(&d.model) => OrbitKind::Conservative,
            Forcing::Autonomous => OrbitKind::LimitCycle,
            _ => OrbitKind::Forced,
        }
    }
}

impl Family {
    /// The family a continuation in `vary` (a parameter, or a coordinate for
    /// a conservative family's backbone) follows, `member` picking the
    /// members of a conservative family: the forcing's period for a forced
    /// model, limit cycles (phase on the first coordinate) for one that is
    /// not conservative. A member by energy compiles E(y; λ) with λ = `vary`
    /// free, at `at_from` (Symbolica, this thread).
    pub fn of(
        d: &Derivation,
        vary: &str,
        member: Option<Member>,
        at_from: &HashMap<String, f64>,
    ) -> Result<Family, AnalysisError> {
        let value = match Family::choose(d, vary, member)? {
            Choice::Family(family) => return Ok(family),
            Choice::Energy(value) => value,
        };
        let mut e = super::energy::Energy::with_free(d, at_from, Some(vary))?;
        Ok(Family::Energy {
            coordinate: 0,
            value,
            energy: EnergyOf::new(move |y, lambda| e.at_with(y, lambda)),
        })
    }

    /// The checks of [`Family::of`], made before any work.
    pub fn check(d: &Derivation, vary: &str, member: Option<Member>) -> Result<(), PickError> {
        Family::choose(d, vary, member).map(|_| ())
    }

    /// The family, or the energy of its members (whose E is compiled at
    /// the values).
    fn choose(d: &Derivation, vary: &str, member: Option<Member>) -> Result<Choice, PickError> {
        let (parameters, coordinates) = (&d.scaled.parameters, &d.scaled.coordinates);
        let coordinate = coordinates.iter().position(|q| q == vary);
        if coordinate.is_none() && !parameters.iter().any(|p| p == vary) {
            return Err(PickError::UnknownVary {
                name: vary.into(),
                parameters: parameters.clone(),
                coordinates: coordinates.clone(),
            });
        }
        let kind = OrbitKind::of(d);
        let family = match (kind, coordinate, member) {
            (OrbitKind::Forced | OrbitKind::LimitCycle, Some(_), _) => {
                return Err(PickError::VaryCoordinate {
                    name: vary.into(),
                    kind,
                });
            }
            (OrbitKind::Forced, None, Some(m)) => return Err(PickError::Forced(Given::of(&m))),
            (OrbitKind::LimitCycle, None, Some(m)) => {
                return Err(PickError::NotConservative(Given::of(&m)));
            }
            (OrbitKind::Forced, None, None) => Family::Forced(Period::Forcing),
            (OrbitKind::LimitCycle, None, None) => Family::Isolated { coordinate: 0 },
            (OrbitKind::Conservative, Some(k), None) => Family::Backbone { coordinate: k },
            (OrbitKind::Conservative, Some(_), Some(m)) => {
                return Err(PickError::AmplitudeVaried {
                    name: vary.into(),
                    by: Given::of(&m),
                });
            }
            (OrbitKind::Conservative, None, None) => return Err(PickError::Unpicked),
            (OrbitKind::Conservative, None, Some(Member::Amplitude { coordinate, value })) => {
                Family::Amplitude { coordinate, value }
            }
            (OrbitKind::Conservative, None, Some(Member::Period(_))) => {
                return Err(PickError::PeriodMember);
            }
            (OrbitKind::Conservative, None, Some(Member::Energy(value))) => {
                if !value.is_finite() {
                    return Err(PickError::NotFinite(value));
                }
                return Ok(Choice::Energy(value));
            }
        };
        Ok(Choice::Family(family))
    }
}

/// What the request picks: a family, or the members of an energy.
enum Choice {
    Family(Family),
    Energy(f64),
}

/// Conservative, as the model file says: no `[dissipation]` and no
/// `[[forces]]`.
pub fn conservative(m: &Model) -> bool {
    m.dissipation.is_none() && m.forces.is_empty()
}

/// A member of a conservative family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Member {
    /// The member with the turning point qₖ(0) = A, q̇ₖ(0) = 0.
    Amplitude {
        /// k.
        coordinate: usize,
        /// A.
        value: f64,
    },
    /// The member of energy E (see [`crate::analysis::energy`]).
    Energy(f64),
    /// The member of period T.
    Period(f64),
}

/// What a request gave that picks an orbit, for the errors that name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Given {
    /// An amplitude.
    Amplitude,
    /// An energy.
    Energy,
    /// A period.
    Period,
    /// A guess of the period.
    PeriodGuess,
}

impl Given {
    /// The member's kind.
    pub fn of(member: &Member) -> Given {
        match member {
            Member::Amplitude { .. } => Given::Amplitude,
            Member::Energy(_) => Given::Energy,
            Member::Period(_) => Given::Period,
        }
    }
}

impl std::fmt::Display for Given {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Given::Amplitude => "an amplitude",
            Given::Energy => "an energy",
            Given::Period => "a period",
            Given::PeriodGuess => "a period guess",
        })
    }
}

/// Why a request picks no orbit of the model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PickError {
    /// A member (or a period guess) was given for a forced model.
    #[error(
        "the model is forced: its orbits have the forcing's period and are isolated, not a family picked by {0}"
    )]
    Forced(Given),
    /// A member was given for a model that is not conservative.
    #[error(
        "the model is not conservative (it has [dissipation] or [[forces]]): its periodic orbits are isolated, not a family picked by {0}"
    )]
    NotConservative(Given),
    /// A period guess beside a given period: an orbit that is not
    /// conservative is shot at the period given.
    #[error(
        "with a period given the orbit of a model that is not conservative is shot at that period"
    )]
    GuessWithPeriod,
    /// No member of a conservative family was picked.
    #[error(
        "the equations are autonomous and conservative: their orbits come in families; pick one by an amplitude, an energy or a period"
    )]
    Unpicked,
    /// The equations have no period pendula can find.
    #[error(
        "the equations are not periodic in {time} with a period pendula can find: give the period of the orbit"
    )]
    NoPeriod {
        /// The time symbol.
        time: String,
    },
    /// An isolated autonomous orbit was asked with no start near it.
    #[error("an isolated orbit (a limit cycle) needs a start near it")]
    NoStart,
    /// No period guess, and the flow from the start does not come round.
    #[error(
        "the flow from the start does not come round within 50 times the equations' time scale: give a guess of the period"
    )]
    NoReturn,
    /// An energy not above rest's, 0.
    #[error("{}", below_rest(*.value, *.minimum))]
    BelowRest {
        /// The energy asked.
        value: f64,
        /// Whether rest is a minimum of the potential along the coordinate.
        minimum: bool,
    },
    /// No turning point has the energy.
    #[error(
        "no turning point of {coordinate} has the energy {value} (the motion does not turn back)"
    )]
    NoTurningPoint {
        /// The coordinate's name.
        coordinate: String,
        /// The energy asked.
        value: f64,
    },
    /// The name varied is neither a parameter nor a coordinate.
    #[error("'{name}' is neither a parameter ({}) nor a coordinate ({}) of the equations", parameters.join(", "), coordinates.join(", "))]
    UnknownVary {
        /// The name.
        name: String,
        /// The parameters.
        parameters: Vec<String>,
        /// The coordinates.
        coordinates: Vec<String>,
    },
    /// A coordinate varied (a backbone) where the orbits are isolated.
    #[error(
        "'{name}' is a coordinate: only a conservative autonomous model's family has an amplitude to vary"
    )]
    VaryCoordinate {
        /// The coordinate.
        name: String,
        /// The model's kind of orbits.
        kind: OrbitKind,
    },
    /// A member picked while the amplitude itself is varied.
    #[error("'{name}' varies the amplitude itself: pick no member by {by}")]
    AmplitudeVaried {
        /// The coordinate varied.
        name: String,
        /// The member given.
        by: Given,
    },
    /// A continuation follows members by amplitude or energy, not period.
    #[error(
        "a continuation follows a family's members by an amplitude or an energy, not by a period"
    )]
    PeriodMember,
    /// The energy asked is not finite.
    #[error("the energy must be a finite number, got {0}")]
    NotFinite(f64),
}

fn below_rest(value: f64, minimum: bool) -> String {
    if minimum {
        format!(
            "{value} is not above the energy at rest, 0 (the minimum of the potential there): no oscillation has it"
        )
    } else {
        format!(
            "{value} is not above the energy at rest, 0, where the search for a turning point starts: give a start near the orbit"
        )
    }
}

/// The state at rest but for coordinate k (of `n` state components), where
/// E(q e_k, 0) = `value`: bracketed outwards from rest (E = 0 there) in steps
/// of 10 %, then bisected (200 halvings). `name`: coordinate k's, for the
/// error.
pub fn turning_point(
    energy: &mut dyn FnMut(&[f64]) -> f64,
    (n, k): (usize, usize),
    value: f64,
    name: &str,
) -> Result<Vec<f64>, PickError> {
    let at = |energy: &mut dyn FnMut(&[f64]) -> f64, q: f64| {
        let mut y = vec![0.0; n];
        y[k] = q;
        energy(&y)
    };
    if !value.is_finite() {
        return Err(PickError::NotFinite(value));
    }
    if value <= 0.0 {
        // rest a minimum (along q_k): no orbit below it; else the search,
        // which goes outwards from rest, cannot start there
        let minimum = at(energy, 1e-3) > 0.0 && at(energy, -1e-3) > 0.0;
        return Err(PickError::BelowRest { value, minimum });
    }
    // E must rise to the value before it falls (past a maximum of the
    // potential the motion does not turn back)
    let none = || PickError::NoTurningPoint {
        coordinate: name.to_string(),
        value,
    };
    let (mut lo, mut hi) = (0.0, 1e-3);
    while at(energy, hi) < value {
        let (e_lo, e_hi) = (at(energy, lo), at(energy, hi));
        if hi > 1e6 || !e_hi.is_finite() {
            return Err(none());
        }
        if e_hi < e_lo {
            // past a maximum: look for the value between, finely
            let step = (hi - lo) / 1000.0;
            let q = (1..=1000)
                .map(|i| lo + step * i as f64)
                .find(|q| at(energy, *q) >= value)
                .ok_or_else(none)?;
            (lo, hi) = (q - step, q);
            break;
        }
        (lo, hi) = (hi, 1.1 * hi);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if at(energy, mid) < value {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut y = vec![0.0; n];
    y[k] = 0.5 * (lo + hi);
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pendulum's E = ½ q̇² + 1 − cos q: the turning point of E is
    /// arccos(1 − E), and past the separatrix (E = 2) there is none.
    #[test]
    fn turning_point_of_the_pendulum_is_arccos_one_minus_e() {
        let mut e = |y: &[f64]| 0.5 * y[1] * y[1] + 1.0 - y[0].cos();
        for value in [0.01, 0.5, 1.0, 1.9] {
            let y = turning_point(&mut e, (2, 0), value, "q").unwrap();
            assert!((y[0] - (1.0 - value).acos()).abs() < 1e-12, "E = {value}");
        }
        assert!(matches!(
            turning_point(&mut e, (2, 0), 2.5, "q"),
            Err(PickError::NoTurningPoint { .. })
        ));
        assert_eq!(
            turning_point(&mut e, (2, 0), -1.0, "q"),
            Err(PickError::BelowRest {
                value: -1.0,
                minimum: true
            })
        );
    }
}

/// E(y; λ) and ∂E/∂y of a conservative model, λ the parameter varied: the
/// condition of [`Family::Energy`] (e.g. [`crate::analysis::energy::Energy`]
/// with λ left free). Equal when it is the same function.
#[derive(Clone)]
pub struct EnergyOf(Arc<Mutex<EnergyFn>>);

type EnergyFn = dyn FnMut(&[f64], f64) -> (f64, Vec<f64>) + Send;

impl EnergyOf {
    /// Wrap E(y; λ) → (E, ∂E/∂y).
    pub fn new(f: impl FnMut(&[f64], f64) -> (f64, Vec<f64>) + Send + 'static) -> EnergyOf {
        EnergyOf(Arc::new(Mutex::new(f)))
    }

    /// E(y; λ) and ∂E/∂y.
    pub fn at(&self, y: &[f64], lambda: f64) -> (f64, Vec<f64>) {
        let mut f = self.0.lock().unwrap_or_else(|e| e.into_inner());
        f(y, lambda)
    }
}

impl std::fmt::Debug for EnergyOf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EnergyOf(..)")
    }
}

impl PartialEq for EnergyOf {
    fn eq(&self, other: &EnergyOf) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
