//! `[solve] parametric = "NAME:ORDER"`: the parameter a Hill operator (an
//! O(1) operator with periodic coefficients) is solved as a series in, and
//! the power the series is cut after; parsed here for the model file and for
//! the command line alike.

use super::validate::Ctx;
use super::{ModelError, Scaling};
use toml::Spanned;

/// A Hill operator solved as a series in a parameter p it vanishes with,
/// cut after p^order (`NAME:ORDER`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Parametric {
    /// The parameter p.
    pub name: String,
    /// The highest power of p kept.
    pub order: u32,
}

/// The highest power of a [`Parametric`] series (the cost grows fast with it).
pub const MAX_PARAMETRIC_ORDER: u32 = 12;

/// Why a `NAME:ORDER` is not a [`Parametric`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ParametricError {
    /// No colon.
    #[error("'{0}' is not NAME:ORDER")]
    Shape(String),
    /// The name is empty or not an identifier.
    #[error("'{0}' is not a parameter name")]
    Name(String),
    /// The order is not a whole number.
    #[error("the order '{0}' is not a whole number")]
    Order(String),
    /// The order is above [`MAX_PARAMETRIC_ORDER`].
    #[error("the order {0} is above {MAX_PARAMETRIC_ORDER}")]
    TooHigh(u32),
}

impl std::str::FromStr for Parametric {
    type Err = ParametricError;

    /// `NAME:ORDER`, ORDER a whole number up to [`MAX_PARAMETRIC_ORDER`].
    fn from_str(s: &str) -> Result<Parametric, ParametricError> {
        let (name, order) = s
            .split_once(':')
            .ok_or_else(|| ParametricError::Shape(s.to_string()))?;
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(ParametricError::Name(name.to_string()));
        }
        let order: u32 = order
            .trim()
            .parse()
            .map_err(|_| ParametricError::Order(order.trim().to_string()))?;
        if order > MAX_PARAMETRIC_ORDER {
            return Err(ParametricError::TooHigh(order));
        }
        Ok(Parametric {
            name: name.to_string(),
            order,
        })
    }
}

impl std::fmt::Display for Parametric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.name, self.order)
    }
}

impl Ctx<'_> {
    /// `[solve] parametric`: NAME:ORDER, NAME a parameter of the scaled
    /// equations other than the large parameter.
    pub(super) fn parametric(
        &self,
        s: &Spanned<String>,
        scaling: &Scaling,
    ) -> Result<Parametric, ModelError> {
        let field = "solve.parametric";
        let at = Some(s.span().start + 1);
        let p: Parametric = s
            .get_ref()
            .parse()
            .map_err(|e: ParametricError| self.err(at, field, e.to_string()))?;
        if scaling.physical {
            return Err(self.err(
                at,
                field,
                "a model without [scaling] has no series to solve",
            ));
        }
        if p.name == scaling.large_parameter || !scaling.parameters.contains(&p.name) {
            return Err(self.err(
                at,
                field,
                format!(
                    "'{}' is not a parameter of the scaled equations other than {} ({})",
                    p.name,
                    scaling.large_parameter,
                    scaling.parameters.join(", ")
                ),
            ));
        }
        Ok(p)
    }
}
