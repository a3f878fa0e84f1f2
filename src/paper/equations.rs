//! The paper's printed equations (accelerations and Lagrangians, order by
//! order in 1/μ) against the derived ones, term by term, for every variant.
//!
//! Decimal numbers are compared twice: as printed (`0.17 = 17/100`) and as the
//! nearest simple rational (denominator ≤ 12: `0.17 → 1/6`).

use super::{PaperError, reference_files};
use crate::derive::Derivation;
use crate::expr::{self, Expr};
use crate::model::{Model, ModelError};
use crate::symbolic::names::{acceleration, velocity};
use crate::symbolic::{Printer, Style, atom};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use symbolica::atom::{Atom, AtomCore};
use toml::Spanned;

/// Largest denominator of a "simple" rational.
pub const SIMPLE_DENOMINATOR: u64 = 12;

/// One printed equation of the paper.
#[derive(Clone, Debug)]
pub struct PrintedEquation {
    /// E.g. `eq. (6)`.
    pub label: String,
    /// What the print gives.
    pub quantity: Quantity,
    /// `quantity = Σ_k μ^-k orders[k]`, as printed.
    pub orders: BTreeMap<i64, Expr>,
    /// Compare through this order only (where the print is complete).
    pub compare_through: Option<i64>,
    /// Reference file.
    pub file: PathBuf,
    /// The variants compared with it (the file's `readings`; `None`: all).
    pub readings: Option<Vec<String>>,
}

/// The quantity a printed equation gives.
#[derive(Clone, Debug)]
pub enum Quantity {
    /// The acceleration q'' of a scaled coordinate.
    Acceleration(String),
    /// `factor · L` in the scaled coordinates and time, physical parameters kept.
    Lagrangian(Expr),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEquation {
    label: String,
    coordinate: Option<Spanned<String>>,
    /// `factor * L` when the print is a Lagrangian
    lagrangian_factor: Option<Spanned<String>>,
    compare_through: Option<i64>,
    orders: BTreeMap<String, Spanned<String>>,
}

/// The printed equations for a model (from `paper/` next to its file).
pub fn load_for(model: &Model) -> Result<Vec<PrintedEquation>, PaperError> {
    let mut out = Vec::new();
    for (file, src, raw) in reference_files(model)? {
        let path = PathBuf::from(&file);
        let err = |off: Option<usize>, field: &str, message: String| {
            ModelError::at(&file, &src, off, field, message)
        };
        let scaled: Vec<&String> = model.scaling.coordinates.iter().map(|c| &c.1).collect();
        let readings = super::readings_of(&raw, model, (&file, &src))?;
        for (i, eq) in raw.equations.iter().enumerate() {
            let field = format!("equations[{i}]");
            let mut allowed: Vec<String> = vec![model.scaling.time.clone()];
            let quantity = match (&eq.coordinate, &eq.lagrangian_factor) {
                (Some(c), None) => {
                    if !scaled.contains(&c.get_ref()) {
                        return Err(err(
                            Some(c.span().start),
                            &format!("{field}.coordinate"),
                            format!("'{}' is not a scaled coordinate of {}", c.get_ref(), model.name),
                        )
                        .into());
                    }
                    allowed.extend(model.scaling.parameters.iter().cloned());
                    for q in &scaled {
                        allowed.extend([q.to_string(), velocity(q), acceleration(q)]);
                    }
                    Quantity::Acceleration(c.get_ref().clone())
                }
                (None, Some(f)) => {
                    // a Lagrangian keeps the physical parameters; mu enters through the coordinates
                    allowed.extend(model.parameters.iter().cloned());
                    allowed.push(model.scaling.large_parameter.clone());
                    for q in &scaled {
                        allowed.extend([q.to_string(), velocity(q)]);
                    }
                    let base = f.span().start + 1;
                    let e = expr::parse(f.get_ref()).map_err(|e| err(Some(base + e.offset), &format!("{field}.lagrangian_factor"), e.message))?;
                    Quantity::Lagrangian(e)
                }
                _ => return Err(ModelError::whole_file(file.clone(), &field, "give either 'coordinate' (an acceleration) or 'lagrangian_factor' (a Lagrangian)").into()),
            };
            let mut orders = BTreeMap::new();
            for (k, v) in &eq.orders {
                let field = format!("equations[{i}].orders.{k}");
                let kk: i64 = k.parse().map_err(|_| {
                    err(
                        Some(v.span().start),
                        &field,
                        format!("'{k}' is not an integer order"),
                    )
                })?;
                let base = v.span().start + 1;
                let e = expr::parse(v.get_ref())
                    .map_err(|e| err(Some(base + e.offset), &field, e.message))?;
                if let Some((name, span)) =
                    e.symbols().into_iter().find(|(n, _)| !allowed.contains(n))
                {
                    return Err(err(
                        Some(base + span.0),
                        &field,
                        format!("unknown symbol '{name}' (not allowed in this equation)"),
                    )
                    .into());
                }
                orders.insert(kk, e);
            }
            out.push(PrintedEquation {
                label: eq.label.clone(),
                quantity,
                compare_through: eq.compare_through,
                orders,
                file: path.clone(),
                readings: readings.clone(),
            });
        }
    }
    Ok(out)
}

/// One differing term.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TermDifference {
    /// Order k (coefficient of μ⁻ᵏ).
    pub order: i64,
    /// The monomial without its number.
    pub term: String,
    /// Derived coefficient.
    pub derived: String,
    /// Printed coefficient.
    pub printed: String,
}

/// The comparison of one equation with one variant.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Equation label.
    pub label: String,
    /// The variant's name.
    pub variant: String,
    /// Reading of the printed numbers: `as printed` or `nearest simple rational`.
    pub reading: String,
    /// Orders compared.
    pub orders: Vec<i64>,
    /// Every differing term.
    pub differences: Vec<TermDifference>,
    /// Accelerations on the printed right-hand side that were replaced by
    /// their derived series before comparing.
    pub substituted: Vec<String>,
}

/// The scaled accelerations `q_tt` that occur in a printed equation.
fn accelerations_in(eq: &PrintedEquation, coordinates: &[String]) -> Vec<String> {
    let used: std::collections::BTreeSet<String> = eq
        .orders
        .values()
        .flat_map(|e| e.symbols().into_iter().map(|s| s.0))
        .collect();
    coordinates
        .iter()
        .map(|q| acceleration(q))
        .filter(|a| used.contains(a))
        .collect()
}

/// The printed equation as a series q'' = Σₖ μ⁻ᵏ pₖ through order `top`.
/// Accelerations of other coordinates on its right-hand side are replaced by
/// the derived series, and the result is re-expanded in 1/μ.
fn printed_series(
    eq: &PrintedEquation,
    reading: &dyn Fn(&Expr) -> Expr,
    d: &Derivation,
    top: i64,
) -> Result<BTreeMap<i64, Atom>, PaperError> {
    let eps = crate::symbolic::var(crate::derive::expansion::EPS);
    let mut total = eq.orders.iter().fold(Atom::num(0), |acc, (k, e)| {
        acc + eps.clone().pow(Atom::num(*k)) * atom(&reading(e))
    });
    // a print may also write the large parameter explicitly; sin² is normalised as in the derivation
    total = crate::symbolic::subs(&total, &d.scaled.large_parameter, &(Atom::num(1) / &eps));
    total = crate::symbolic::trig_normal(&total);
    for (q, ser) in d.scaled.coordinates.iter().zip(&d.series.series) {
        let a = acceleration(q);
        if crate::symbolic::symbols(&total).contains(&a) {
            let series = ser.iter().fold(Atom::num(0), |acc, (k, c)| {
                acc + eps.clone().pow(Atom::num(*k)) * c
            });
            total = crate::symbolic::subs(&total, &a, &series);
        }
    }
    let dynamic = crate::symbolic::dynamic_symbols(&d.scaled.coordinates);
    let coefficients =
        crate::derive::expansion::laurent(&total.expand(), top).map_err(|message| {
            ModelError::whole_file(
                eq.file.display().to_string(),
                "orders",
                format!("cannot expand {} in 1/mu: {message}", eq.label),
            )
        })?;
    Ok(coefficients
        .into_iter()
        .map(|(k, c)| (k, crate::derive::expansion::normal_form(&c, &dynamic)))
        .collect())
}

/// Split an atom into monomials in the state variables and the functions of
/// time (`phi^3*cos(tau)`), each with its coefficient, a rational function of
/// the parameters over a common denominator.
fn terms(a: &Atom, variables: &[Atom], p: &Printer) -> BTreeMap<String, Atom> {
    a.expand()
        .coefficient_list::<u8>(variables)
        .iter()
        .map(|(m, c)| (p.print(m, Style::Plain), c.together()))
        .filter(|(_, c)| !c.is_zero())
        .collect()
}

/// The highest order printed in `refs`: derivations compared with them must reach it.
pub fn required_order(refs: &[PrintedEquation]) -> i64 {
    refs.iter()
        .filter(|e| matches!(e.quantity, Quantity::Acceleration(_)))
        .map(compared_through)
        .max()
        .unwrap_or(0)
}

/// The last order compared for an equation: its last printed order, or `compare_through`.
fn compared_through(eq: &PrintedEquation) -> i64 {
    eq.compare_through
        .unwrap_or_else(|| eq.orders.keys().max().copied().unwrap_or(0))
}

/// `factor · L` in the scaled coordinates and time, expanded in 1/μ through `order`.
fn lagrangian_series(
    d: &Derivation,
    factor: &Expr,
    order: i64,
    dynamic: &[Atom],
    file: &Path,
) -> Result<BTreeMap<i64, Atom>, PaperError> {
    let fail = |m: String| {
        PaperError::File(ModelError::whole_file(
            file.display().to_string(),
            "lagrangian_factor",
            m,
        ))
    };
    let (l, _) = crate::derive::scaling::change_variables(
        std::slice::from_ref(&d.lagrangian.lagrangian),
        &d.model.time,
        &d.model,
    )
    .map_err(|e| fail(e.to_string()))?;
    let eps = crate::symbolic::var(crate::derive::expansion::EPS);
    let scaled = crate::symbolic::subs(
        &(atom(factor) * &l[0]),
        &d.scaled.large_parameter,
        &(Atom::num(1) / eps),
    );
    let terms = crate::derive::expansion::laurent(&scaled.expand(), order)
        .map_err(|e| fail(e.to_string()))?;
    Ok(terms
        .into_iter()
        .map(|(k, c)| (k, crate::derive::expansion::normal_form(&c, dynamic)))
        .collect())
}

/// Compare every printed equation with every derivation (one per variant,
/// each of order at least [`required_order`]).
pub fn compare_all(
    refs: &[PrintedEquation],
    derivations: &[Derivation],
) -> Result<Vec<Comparison>, PaperError> {
    let needed = required_order(refs);
    let mut out = Vec::new();
    for eq in refs {
        for d in derivations {
            let v = &d.variant;
            if eq.readings.as_ref().is_some_and(|r| !r.contains(v)) {
                continue;
            }
            let limit = compared_through(eq);
            let p = Printer::new(
                d.scaled
                    .coordinates
                    .iter()
                    .flat_map(|q| [q.clone(), velocity(q)]),
            );
            let substituted = accelerations_in(eq, &d.scaled.coordinates);
            let dynamic = crate::symbolic::dynamic_symbols(&d.scaled.coordinates);
            let derived: BTreeMap<i64, Atom> = match &eq.quantity {
                Quantity::Acceleration(c) => {
                    if d.order < needed {
                        return Err(PaperError::OrderTooLow {
                            variant: d.variant.clone(),
                            order: d.order,
                            needed,
                        });
                    }
                    let i = d
                        .scaled
                        .coordinates
                        .iter()
                        .position(|q| q == c)
                        .expect("checked at load");
                    d.series.series[i].iter().cloned().collect()
                }
                Quantity::Lagrangian(f) => lagrangian_series(d, f, limit, &dynamic, &eq.file)?,
            };
            type Reading = Box<dyn Fn(&Expr) -> Expr>;
            let readings: Vec<(&str, Reading)> = vec![
                ("as printed", Box::new(|e: &Expr| e.clone())),
                (
                    "nearest simple rational",
                    Box::new(|e: &Expr| {
                        e.map_numbers(&|r| expr::nearest_simple_rational(r, SIMPLE_DENOMINATOR))
                    }),
                ),
            ];
            for (reading, f) in readings {
                if reading != "as printed"
                    && !eq
                        .orders
                        .values()
                        .any(|e| e.has_inexact_decimals(SIMPLE_DENOMINATOR))
                {
                    continue;
                }
                let lo = derived
                    .keys()
                    .min()
                    .copied()
                    .unwrap_or(0)
                    .min(eq.orders.keys().min().copied().unwrap_or(0));
                // orders above the print's last one (or `compare_through`) are not compared
                let orders: Vec<i64> = (lo..=limit).collect();
                let printed = printed_series(eq, &f, d, limit)?;
                let mut differences = Vec::new();
                for &k in &orders {
                    let both = derived
                        .get(&k)
                        .into_iter()
                        .chain(printed.get(&k))
                        .fold(Atom::num(0), |a, x| a + x);
                    let mut variables = dynamic.clone();
                    variables.extend(crate::symbolic::calls_of(&both, &d.scaled.time));
                    let dk = derived
                        .get(&k)
                        .map_or_else(BTreeMap::new, |a| terms(a, &variables, &p));
                    let pk = printed
                        .get(&k)
                        .map_or_else(BTreeMap::new, |a| terms(a, &variables, &p));
                    let keys: std::collections::BTreeSet<&String> =
                        dk.keys().chain(pk.keys()).collect();
                    for key in keys {
                        let zero = Atom::num(0);
                        let (a, b) = (dk.get(key).unwrap_or(&zero), pk.get(key).unwrap_or(&zero));
                        if !(a - b).together().is_zero() {
                            let show = |x: &Atom| {
                                if x.is_zero() {
                                    "0 (absent)".to_string()
                                } else {
                                    p.print(x, Style::Plain)
                                }
                            };
                            differences.push(TermDifference {
                                order: k,
                                term: key.clone(),
                                derived: show(a),
                                printed: show(b),
                            });
                        }
                    }
                }
                out.push(Comparison {
                    substituted: substituted.clone(),
                    label: eq.label.clone(),
                    variant: v.clone(),
                    reading: reading.to_string(),
                    orders,
                    differences,
                });
            }
        }
    }
    Ok(out)
}

/// One sentence per equation: which variant reproduces it.
pub fn summary(cmp: &[Comparison]) -> String {
    let mut parts = Vec::new();
    for c in cmp {
        let through = c.orders.last().copied().unwrap_or(0);
        let s = if c.differences.is_empty() {
            format!(
                "{} = variant `{}` through order {through} ({})",
                c.label, c.variant, c.reading
            )
        } else {
            format!(
                "{} vs `{}` ({}): {} differing term{}",
                c.label,
                c.variant,
                c.reading,
                c.differences.len(),
                if c.differences.len() == 1 { "" } else { "s" }
            )
        };
        parts.push(s);
    }
    parts.join("; ")
}

/// The audit as Markdown.
pub fn text(cmp: &[Comparison]) -> String {
    let mut o = String::from(
        "# Audit against the paper\n\nq'' = Σₖ μ⁻ᵏ cₖ: every term whose coefficient differs between the derivation and the print.\n",
    );
    for c in cmp {
        o += &format!(
            "\n## {} vs variant `{}` (numbers {})\n\n",
            c.label, c.variant, c.reading
        );
        if !c.substituted.is_empty() {
            o += &format!(
                "The printed right-hand side contains {}; each is replaced by its derived series before comparing.\n\n",
                c.substituted
                    .iter()
                    .map(|a| format!("`{a}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        if c.differences.is_empty() {
            o += &format!(
                "Agrees term by term at orders {}..{}.\n",
                c.orders[0],
                c.orders.last().unwrap_or(&0)
            );
            continue;
        }
        o += "| order | term | derived | printed |\n|---|---|---|---|\n";
        for d in &c.differences {
            // the order as the power of μ it multiplies: μ^0, μ^-3
            o += &format!(
                "| μ^{} | `{}` | {} | {} |\n",
                -d.order, d.term, d.derived, d.printed
            );
        }
    }
    o
}

/// One comparison in the audit's JSON.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ComparisonJson<'a> {
    /// Equation label.
    pub equation: &'a str,
    /// The variant's name.
    pub variant: &'a str,
    /// Reading of the printed numbers.
    pub reading: &'a str,
    /// Orders compared.
    pub orders: &'a [i64],
    /// Accelerations replaced by their derived series before comparing.
    pub substituted: &'a [String],
    /// No term differs.
    pub agrees: bool,
    /// Every differing term.
    pub differences: &'a [TermDifference],
}

/// The audit as JSON (an array of [`ComparisonJson`]).
pub fn json(cmp: &[Comparison]) -> Vec<ComparisonJson<'_>> {
    cmp.iter()
        .map(|c| ComparisonJson {
            equation: &c.label,
            variant: &c.variant,
            reading: &c.reading,
            orders: &c.orders,
            substituted: &c.substituted,
            agrees: c.differences.is_empty(),
            differences: &c.differences,
        })
        .collect()
}
