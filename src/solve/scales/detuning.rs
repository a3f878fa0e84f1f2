//! The declaration of a resonance, P = P₀ + σ μ⁻ᵏ, parsed from its text.

use crate::symbolic::{diff, rational, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore};

/// The declaration P = P₀ + σ μ⁻ᵏ of `--resonance`.
#[derive(Clone, Debug, PartialEq)]
pub struct Detuning {
    /// The parameter P detuned.
    pub parameter: String,
    /// P₀, where the O(1) operator resonates.
    pub value: Atom,
    /// σ, the detuning's name.
    pub detuning: String,
    /// k: σ enters at μ⁻ᵏ.
    pub order: i64,
}

/// Why a `--resonance` text is not a detuning.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DetuningError {
    /// No `=`.
    #[error("'{text}' is not NAME = VALUE + SIGMA*{mu}^-K")]
    NotAssignment {
        /// The text.
        text: String,
        /// The large parameter.
        mu: String,
    },
    /// The left side is not a parameter of the scaled equations.
    #[error("'{parameter}' is not a parameter of the scaled equations ({})", .parameters.join(", "))]
    NotParameter {
        /// The left side.
        parameter: String,
        /// The parameters (μ left out).
        parameters: Vec<String>,
    },
    /// The right side does not parse.
    #[error("'{rhs}': {why}")]
    Syntax {
        /// The right side.
        rhs: String,
        /// The parser's message.
        why: String,
    },
    /// The right side holds no new name, or several.
    #[error("'{rhs}' must hold one new name, the detuning, besides {mu} (it holds {})", if .names.is_empty() { "none".to_string() } else { .names.join(", ") })]
    NotOneName {
        /// The right side.
        rhs: String,
        /// The large parameter.
        mu: String,
        /// The names besides μ.
        names: Vec<String>,
    },
    /// The detuning's name is a parameter already.
    #[error("the detuning '{detuning}' is already a parameter of the scaled equations")]
    AlreadyParameter {
        /// The name.
        detuning: String,
    },
    /// The resonant value is not a number.
    #[error("{parameter} at {detuning} = 0 is {value}, not a number")]
    NotNumber {
        /// The parameter.
        parameter: String,
        /// The detuning.
        detuning: String,
        /// The value, printed.
        value: String,
    },
    /// The right side is not linear in the detuning with a power of μ⁻¹.
    #[error("'{rhs}' is not {value} + {detuning}*{mu}^-K with K >= 1")]
    NotLinear {
        /// The right side.
        rhs: String,
        /// The resonant value, printed.
        value: String,
        /// The detuning.
        detuning: String,
        /// The large parameter.
        mu: String,
    },
}

impl Detuning {
    /// `P = P0 + sigma*mu^-k` (or `sigma/mu^k`): P a scaled parameter, P₀ a
    /// number, σ a new name, k ≥ 1. The error says what is wrong.
    pub fn parse(text: &str, parameters: &[String], mu: &str) -> Result<Detuning, DetuningError> {
        let (lhs, rhs) = text
            .split_once('=')
            .ok_or_else(|| DetuningError::NotAssignment {
                text: text.into(),
                mu: mu.into(),
            })?;
        let parameter = lhs.trim().to_string();
        if !parameters.contains(&parameter) || parameter == mu {
            return Err(DetuningError::NotParameter {
                parameter,
                parameters: parameters.iter().filter(|p| *p != mu).cloned().collect(),
            });
        }
        let rhs = rhs.trim();
        let e = crate::expr::parse(rhs).map_err(|e| DetuningError::Syntax {
            rhs: rhs.into(),
            why: e.to_string(),
        })?;
        let r = crate::symbolic::atom(&e);
        let names: Vec<String> = symbols(&r).into_iter().filter(|s| s != mu).collect();
        let [detuning] = names.as_slice() else {
            return Err(DetuningError::NotOneName {
                rhs: rhs.into(),
                mu: mu.into(),
                names,
            });
        };
        if parameters.contains(detuning) {
            return Err(DetuningError::AlreadyParameter {
                detuning: detuning.clone(),
            });
        }
        let value = subs(&r, detuning, &Atom::num(0)).together();
        if rational(value.as_view()).is_none() {
            return Err(DetuningError::NotNumber {
                parameter,
                detuning: detuning.clone(),
                value: value.to_string(),
            });
        }
        // dR/dσ = μ⁻ᵏ exactly (free of σ): R is linear in σ
        let slope = diff(&r, detuning).together();
        let order = (1..=crate::derive::expansion::MAX_ORDER)
            .find(|k| (&slope * var(mu).pow(Atom::num(*k))).together() == Atom::num(1))
            .ok_or_else(|| DetuningError::NotLinear {
                rhs: rhs.into(),
                value: value.to_string(),
                detuning: detuning.clone(),
                mu: mu.into(),
            })?;
        Ok(Detuning {
            parameter,
            value,
            detuning: detuning.clone(),
            order,
        })
    }
}
