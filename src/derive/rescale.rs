//! A coordinate's scaling made larger by a power of μ: what a series that
//! starts below O(1) says of its coordinate's size.
//!
//! When the series of Q″ starts at μᴷ (K > 0) with a forcing free of Q, the
//! hierarchy's answer is Q = O(μᴷ): the scaling q = c + s(μ) Q assumed Q to be
//! O(1). The consistent scaling replaces Q by μᴷ Q, which is possible when
//! s(μ) μᴷ does not grow with μ (q − c = O(1) at most: an angle or a length
//! cannot be made larger than it physically is by a change of variables).

use crate::expr;
use crate::model::{Located, Model};
use crate::symbolic::{Printer, Style, atom, canonical, diff, rational, subs, symbols, var};
use symbolica::atom::{Atom, AtomCore};

/// Why a coordinate's scaling cannot be made larger.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RescaleError {
    /// The name is not a scaled coordinate.
    #[error("'{name}' is not a scaled coordinate")]
    NotScaled {
        /// The name.
        name: String,
    },
    /// The scaling is not a power of μ times the coordinate.
    #[error("{physical} = {scaling} is not a power of {mu} times {scaled} (plus a constant)")]
    NotPower {
        /// The physical coordinate.
        physical: String,
        /// Its scaling, as written.
        scaling: String,
        /// The large parameter.
        mu: String,
        /// The scaled coordinate.
        scaled: String,
    },
    /// The physical coordinate would grow with μ.
    #[error("with {scaled} {mu}^{by} larger, {physical} = {scaling} would grow like {mu}^{power}")]
    Grows {
        /// The scaled coordinate.
        scaled: String,
        /// The large parameter.
        mu: String,
        /// The power asked.
        by: i64,
        /// The physical coordinate.
        physical: String,
        /// Its scaling, as written.
        scaling: String,
        /// The power it would grow with.
        power: i64,
    },
    /// The rescaled form does not parse back.
    #[error("{text} does not parse back: {why}")]
    Unparsed {
        /// The printed form.
        text: String,
        /// The parser's message.
        why: String,
    },
}

/// The model with the scaled coordinate `scaled` made μ^`by` larger
/// (Q → μ^by Q in its physical coordinate's expression), and that expression
/// in model-file syntax; or why it cannot be (a sentence).
///
/// ```
/// let m = pendula::Model::load("derivations/spring_body_ellipse.toml".as_ref()).unwrap();
/// let (r, text) = pendula::derive::rescale::rescaled(&m, "Theta", 1).unwrap();
/// assert_eq!(text, "Theta");
/// assert!(r.scaling.coordinates.iter().any(|(q, _, l)| q == "theta" && l.text == "Theta"));
/// ```
pub fn rescaled(model: &Model, scaled: &str, by: i64) -> Result<(Model, String), RescaleError> {
    let mu = &model.scaling.large_parameter;
    let Some(k) = model
        .scaling
        .coordinates
        .iter()
        .position(|(_, name, _)| name == scaled)
    else {
        return Err(RescaleError::NotScaled {
            name: scaled.into(),
        });
    };
    let (physical, _, l) = &model.scaling.coordinates[k];
    let e = atom(&l.expr);
    let slope = diff(&e, scaled);
    let Some(p) = mu_power(&slope, mu) else {
        return Err(RescaleError::NotPower {
            physical: physical.clone(),
            scaling: l.text.clone(),
            mu: mu.clone(),
            scaled: scaled.into(),
        });
    };
    if p + by > 0 {
        return Err(RescaleError::Grows {
            scaled: scaled.into(),
            mu: mu.clone(),
            by,
            physical: physical.clone(),
            scaling: l.text.clone(),
            power: p + by,
        });
    }
    let larger = var(scaled) * var(mu).pow(Atom::num(by));
    let text = Printer::default().print(&canonical(&subs(&e, scaled, &larger)), Style::Plain);
    let parsed = expr::parse(&text).map_err(|e| RescaleError::Unparsed {
        text: text.clone(),
        why: e.to_string(),
    })?;
    let mut m = model.clone();
    m.scaling.coordinates[k].2 = Located {
        expr: parsed,
        field: l.field.clone(),
        offset: l.offset,
        text: text.clone(),
    };
    Ok((m, text))
}

/// p when `s` = c μᵖ with c free of μ and p an integer: μ s′/s.
fn mu_power(s: &Atom, mu: &str) -> Option<i64> {
    if s.is_zero() {
        return None;
    }
    if !symbols(s).contains(mu) {
        return Some(0);
    }
    let log_slope = canonical(&(var(mu) * diff(s, mu) / s.clone()));
    let r = rational(log_slope.as_view())?;
    r.is_integer().then(|| i64::try_from(r.to_integer()).ok())?
}
