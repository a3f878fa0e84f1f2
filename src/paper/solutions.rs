//! The paper's printed periodic solutions (eq. 8 and its readings) against
//! the solution of each variant's hierarchy: per coordinate, order and
//! harmonic, the printed and the derived coefficient.

use super::{PaperError, reference_files};
use crate::expr;
use crate::model::{Model, ModelError};
use crate::symbolic::{Printer, Style, atom};
use serde::Deserialize;
use std::collections::BTreeMap;
use symbolica::atom::{Atom, AtomCore};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSolution {
    pub(crate) label: String,
    pub(crate) coordinate: Spanned<String>,
    pub(crate) orders: BTreeMap<String, Spanned<String>>,
}

/// A printed periodic solution `q = Σ_k μ^-k orders[k](τ)`.

#[derive(Clone, Debug)]
pub struct PrintedSolution {
    /// E.g. `eq. (8), reading …`.
    pub label: String,
    /// Scaled coordinate.
    pub coordinate: String,
    /// Each order as harmonics.
    pub orders: BTreeMap<i64, crate::solve::fourier::Trig>,
    /// The `parametric` of its file: how the hierarchy is solved for it.
    pub parametric: Option<(String, u32)>,
    /// The variants compared with it (the file's `readings`; `None`: all).
    pub readings: Option<Vec<String>>,
}

/// The printed solutions for a model (from `paper/` next to its file).
pub fn load_solutions_for(model: &Model) -> Result<Vec<PrintedSolution>, PaperError> {
    let mut out = Vec::new();
    for (file, src, raw) in reference_files(model)? {
        let err = |off: usize, field: &str, message: String| {
            ModelError::at(&file, &src, Some(off), field, message)
        };
        let parametric = match &raw.parametric {
            Some(p) => Some(
                crate::solve::SolveOptions::parse_parametric(p.get_ref())
                    .map_err(|m| err(p.span().start, "parametric", m.to_string()))?,
            ),
            None => None,
        };
        let readings = super::readings_of(&raw, model, (&file, &src))?;
        for (i, s) in raw.solutions.iter().enumerate() {
            if !model
                .scaling
                .coordinates
                .iter()
                .any(|c| c.1 == *s.coordinate.get_ref())
            {
                return Err(err(
                    s.coordinate.span().start,
                    &format!("solutions[{i}].coordinate"),
                    format!("'{}' is not a scaled coordinate", s.coordinate.get_ref()),
                )
                .into());
            }
            let mut orders = BTreeMap::new();
            for (k, v) in &s.orders {
                let field = format!("solutions[{i}].orders.{k}");
                let kk: i64 = k.parse().map_err(|_| {
                    err(
                        v.span().start,
                        &field,
                        format!("'{k}' is not an integer order"),
                    )
                })?;
                let base = v.span().start + 1;
                let e = expr::parse(v.get_ref())
                    .map_err(|e| err(base + e.offset, &field, e.message))?;
                let t = crate::solve::fourier::Trig::from_atom(&atom(&e), &model.scaling.time)
                    .map_err(|e| err(base, &field, e.to_string()))?;
                orders.insert(kk, t.together());
            }
            out.push(PrintedSolution {
                label: s.label.clone(),
                coordinate: s.coordinate.get_ref().clone(),
                orders,
                parametric: parametric.clone(),
                readings: readings.clone(),
            });
        }
    }
    Ok(out)
}

/// One harmonic of one order where a printed solution and a derived one differ.
#[derive(Clone, Debug)]
pub struct HarmonicDifference {
    /// Order k.
    pub order: i64,
    /// `sin(2*tau)` etc.
    pub harmonic: String,
    /// Derived coefficient.
    pub derived: String,
    /// Printed coefficient.
    pub printed: String,
}

/// A printed solution against a derived one.
#[derive(Clone, Debug)]
pub struct SolutionComparison {
    /// Label of the printed solution (with its reading).
    pub label: String,
    /// Variant of the derived solution.
    pub variant: String,
    /// Orders compared.
    pub orders: Vec<i64>,
    /// Differences (empty: agreement).
    pub differences: Vec<HarmonicDifference>,
}

/// Compare printed solutions with the derived solution of one variant, through
/// the printed orders.
pub fn compare_solutions(
    printed: &[PrintedSolution],
    sol: &crate::solve::PeriodicSolution,
    variant: &str,
) -> Vec<SolutionComparison> {
    let p = Printer::new(sol.parameters.iter().cloned());
    printed
        .iter()
        .filter_map(|ps| {
            let i = sol.coordinates.iter().position(|q| *q == ps.coordinate)?;
            let orders: Vec<i64> = ps
                .orders
                .keys()
                .copied()
                .filter(|k| *k <= sol.order)
                .collect();
            let mut differences = Vec::new();
            let none = crate::solve::fourier::Trig::zero();
            for &k in &orders {
                // the hierarchy has no orders below 0
                let derived = if k < 0 {
                    &none
                } else {
                    &sol.orders[i][k as usize]
                };
                let pr = &ps.orders[&k];
                let keys: std::collections::BTreeSet<_> = derived
                    .terms
                    .keys()
                    .chain(pr.terms.keys())
                    .copied()
                    .collect();
                for key in keys {
                    let zero = Atom::num(0);
                    let (a, b) = (
                        derived.terms.get(&key).unwrap_or(&zero),
                        pr.terms.get(&key).unwrap_or(&zero),
                    );
                    if !(a - b).together().is_zero() {
                        let show = |x: &Atom| {
                            if x.is_zero() {
                                "0 (absent)".to_string()
                            } else {
                                p.print(&x.together(), Style::Plain)
                            }
                        };
                        let harmonic = if key.0 == 0 {
                            "1".to_string()
                        } else {
                            format!("{}({}*{})", key.1.name(), key.0, sol.time)
                        };
                        differences.push(HarmonicDifference {
                            order: k,
                            harmonic,
                            derived: show(a),
                            printed: show(b),
                        });
                    }
                }
            }
            Some(SolutionComparison {
                label: ps.label.clone(),
                variant: variant.to_string(),
                orders,
                differences,
            })
        })
        .collect()
}

/// The solution audit as Markdown.
pub fn solutions_text(cmp: &[SolutionComparison]) -> String {
    let mut o = String::from(
        "# Audit of the printed solutions

q = Σₖ μ⁻ᵏ qₖ(τ), compared harmonic by harmonic (exact rational functions).
",
    );
    for c in cmp {
        o += &format!("\n## {} vs variant `{}`\n\n", c.label, c.variant);
        if c.differences.is_empty() {
            o += &format!(
                "Agrees at every harmonic of orders {}..{}.\n",
                c.orders.first().unwrap_or(&0),
                c.orders.last().unwrap_or(&0)
            );
            continue;
        }
        o += "| order | harmonic | derived | printed |\n|---|---|---|---|\n";
        for d in &c.differences {
            o += &format!(
                "| {} | `{}` | `{}` | `{}` |\n",
                d.order, d.harmonic, d.derived, d.printed
            );
        }
    }
    o
}

/// The audit of the printed solutions of a model against every variant's
/// solution through `order` (or the highest printed order, if above it);
/// variants whose hierarchy cannot be solved are named with the reason.
/// `None` when nothing of the model is transcribed.
pub fn audit(m: &Model, order: i64) -> Result<Option<String>, PaperError> {
    let printed = load_solutions_for(m)?;
    if printed.is_empty() {
        return Ok(None);
    }
    let top = audit_order(&printed, order);
    let options = options_for(&printed);
    let mut solved = Vec::new();
    // the variants some printed solution is compared with
    let read = |v: &String| {
        printed
            .iter()
            .any(|p| p.readings.as_ref().is_none_or(|r| r.contains(v)))
    };
    for v in m.variant_names().into_iter().filter(read) {
        let d = crate::derive::derive(m, &v, top)?;
        let next = || crate::derive::derive(m, &v, top + 1);
        solved.push((
            v.clone(),
            crate::solve::solve_fixing_constants(&d, &options, None, next)?,
        ));
    }
    Ok(Some(audit_text(m, top, &printed, &solved)?))
}

/// How the hierarchy is solved for the printed solutions.
fn options_for(printed: &[PrintedSolution]) -> crate::solve::SolveOptions {
    crate::solve::SolveOptions {
        parametric: printed.iter().find_map(|p| p.parametric.clone()),
        ..Default::default()
    }
}

/// The order an audit of `printed` needs: `order`, or the highest printed one.
pub fn audit_order(printed: &[PrintedSolution], order: i64) -> i64 {
    printed
        .iter()
        .flat_map(|p| p.orders.keys().copied())
        .max()
        .unwrap_or(0)
        .max(order)
}

/// The audit document from each variant's solution through `top` (or why
/// it has none, and what the hierarchy can do with that reading instead).
pub fn audit_text(
    m: &Model,
    top: i64,
    printed: &[PrintedSolution],
    solved: &[(
        String,
        Result<crate::solve::PeriodicSolution, crate::solve::PerturbationError>,
    )],
) -> Result<String, PaperError> {
    let mut cmp = Vec::new();
    let mut unsolved = String::new();
    for (v, sol) in solved {
        match sol {
            Ok(sol) => {
                let read: Vec<PrintedSolution> = printed
                    .iter()
                    .filter(|p| p.readings.as_ref().is_none_or(|r| r.contains(v)))
                    .cloned()
                    .collect();
                cmp.extend(compare_solutions(&read, sol, v))
            }
            Err(e) => unsolved += &super::unsolved::reading(m, v, e, top, &options_for(printed)),
        }
    }
    Ok(format!("{}{unsolved}", solutions_text(&cmp)))
}
