//! What a series that starts below O(1) says of its coordinate's size.
//!
//! When the series of Q″ starts at μᴷ (K > 0), the leading forcing makes Q of
//! order μᴷ, not O(1) as the scaling assumed. [`larger_scaling`] rescales Q
//! to that size ([`crate::derive::rescale::rescaled`]) and solves the
//! hierarchy again, once, so that a reader learns what the method can do with
//! the reading, not only that it fails.

use super::{PerturbationError, SolveOptions, solve_fixing_constants};
use crate::model::Model;

/// The outcome of [`larger_scaling`], as sentences for a report.
#[derive(Clone, Debug, PartialEq)]
pub struct Resized {
    /// Why the scaling does not hold: the leading forcing and its order.
    pub why: String,
    /// What the hierarchy gives with the coordinate at its forced size (or
    /// why it cannot be rescaled).
    pub outcome: String,
    /// Whether the rescaled hierarchy has a periodic solution.
    pub solved: bool,
}

/// For a [`PerturbationError::NegativeOrder`] of `variant`: the coordinate's
/// size, and the hierarchy with the coordinate rescaled to it: at O(1),
/// and through order `top` when O(1) solves. `None` for any other error.
pub fn larger_scaling(
    m: &Model,
    variant: &str,
    e: &PerturbationError,
    top: i64,
    options: &SolveOptions,
) -> Option<Resized> {
    let PerturbationError::NegativeOrder {
        coordinate,
        order,
        term,
    } = e
    else {
        return None;
    };
    let mu = &m.scaling.large_parameter;
    let k = -order;
    let (physical, scaling) = m
        .scaling
        .coordinates
        .iter()
        .find(|(_, q, _)| q == coordinate)
        .map(|(p, _, l)| (p.clone(), l.text.clone()))?;
    let why = format!(
        "{coordinate}'' = {mu}^{k}*({term}) + O(1): the leading forcing makes {coordinate} of order {mu}^{k}, \
         not O(1) as the scaling {physical} = {scaling} assumes"
    );
    let (outcome, solved) = match crate::derive::rescale::rescaled(m, coordinate, k) {
        Err(why_not) => (format!("no change of scale mends it: {why_not}"), false),
        Ok((larger, text)) => {
            let with = format!("with {physical} = {text} ({coordinate} {mu}^{k} larger)");
            // the leading order first: where a reading fails, it fails there, cheaply
            let solved = |order: i64| {
                crate::derive::derive(&larger, variant, order).and_then(|d| {
                    solve_fixing_constants(&d, options, None, || {
                        crate::derive::derive(&larger, variant, order + 1)
                    })
                })
            };
            let leading = solved(0);
            let reached = match leading {
                Ok(Ok(_)) if top > 0 => solved(top).map(|r| r.map(|_| top)),
                other => other.map(|r| r.map(|_| 0)),
            };
            match reached {
                Err(de) => (format!("{with} the derivation fails: {de}"), false),
                Ok(Err(pe)) => (format!("{with} the hierarchy fails too: {pe}"), false),
                Ok(Ok(n)) => (
                    format!("{with} the hierarchy has a periodic solution through order {n}"),
                    true,
                ),
            }
        }
    };
    Some(Resized {
        why,
        outcome,
        solved,
    })
}
