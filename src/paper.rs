//! The audit against the paper: its printed equations, transcribed into
//! `derivations/paper/*.toml`, compared order by order and term by term with
//! the derived ones, for every variant of the model.
//!
//! Decimal numbers are compared twice: as printed (`0.17 = 17/100`) and as the
//! nearest simple rational (denominator ≤ 12: `0.17 → 1/6`).

use crate::derive::Derivation;
use crate::expr::{self, Expr};
use crate::model::{Model, ModelError};
use crate::symbolic::{Printer, Style, atom, rational};
use serde::Deserialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use symbolica::atom::{Atom, AtomCore, AtomView};
use toml::Spanned;

/// Errors of the audit.
#[derive(Clone, Debug, thiserror::Error)]
pub enum PaperError {
    /// A reference file is malformed.
    #[error(transparent)]
    File(#[from] ModelError),
    /// A derivation stops below the printed orders.
    #[error(
        "the derivation of variant '{variant}' stops at order {order}; the print needs {needed}"
    )]
    OrderTooLow {
        /// Variant.
        variant: String,
        /// Its order.
        order: i64,
        /// The highest printed order.
        needed: i64,
    },
}

/// Largest denominator of a "simple" rational.
pub const SIMPLE_DENOMINATOR: u64 = 12;

/// One printed equation of the paper.
#[derive(Clone, Debug)]
pub struct PrintedEquation {
    /// E.g. `eq. (6)`.
    pub label: String,
    /// Scaled coordinate whose acceleration it gives.
    pub coordinate: String,
    /// `q'' = Σ_k μ^-k orders[k]`, as printed.
    pub orders: BTreeMap<i64, Expr>,
    /// Reference file.
    pub file: PathBuf,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    model: String,
    equations: Vec<RawEquation>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEquation {
    label: String,
    coordinate: Spanned<String>,
    orders: BTreeMap<String, Spanned<String>>,
}

fn reference_dir(model: &Model) -> PathBuf {
    model.file.parent().unwrap_or(Path::new(".")).join("paper")
}

/// The printed equations for a model (from `paper/` next to its file).
pub fn load_for(model: &Model) -> Result<Vec<PrintedEquation>, PaperError> {
    let mut out = Vec::new();
    for path in crate::cli::toml_files(&reference_dir(model)) {
        let file = path.display().to_string();
        let src = std::fs::read_to_string(&path)
            .map_err(|e| ModelError::whole_file(file.clone(), "file", e.to_string()))?;
        let err = |off: Option<usize>, field: &str, message: String| {
            let (line, column) = off.map_or((0, 0), |o| expr::line_col(&src, o));
            ModelError {
                file: file.clone(),
                line,
                column,
                field: field.to_string(),
                message,
            }
        };
        let raw: RawFile = toml::from_str(&src)
            .map_err(|e| err(e.span().map(|s| s.start), "toml", e.message().to_string()))?;
        if raw.model != model.name {
            continue;
        }
        let scaled: Vec<&String> = model.scaling.coordinates.iter().map(|c| &c.1).collect();
        for (i, eq) in raw.equations.iter().enumerate() {
            if !scaled.contains(&eq.coordinate.get_ref()) {
                return Err(err(
                    Some(eq.coordinate.span().start),
                    &format!("equations[{i}].coordinate"),
                    format!(
                        "'{}' is not a scaled coordinate of {}",
                        eq.coordinate.get_ref(),
                        model.name
                    ),
                )
                .into());
            }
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
                orders.insert(kk, e);
            }
            out.push(PrintedEquation {
                label: eq.label.clone(),
                coordinate: eq.coordinate.get_ref().clone(),
                orders,
                file: path.clone(),
            });
        }
    }
    Ok(out)
}

/// One differing term.
#[derive(Clone, Debug, PartialEq)]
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
    /// Variant.
    pub variant: String,
    /// Reading of the printed numbers: `as printed` or `nearest simple rational`.
    pub reading: String,
    /// Orders compared.
    pub orders: Vec<i64>,
    /// Every differing term.
    pub differences: Vec<TermDifference>,
}

/// Split an expanded atom into (monomial text, rational coefficient).
fn terms(a: &Atom, p: &Printer) -> BTreeMap<String, num_rational::BigRational> {
    let mut out: BTreeMap<String, num_rational::BigRational> = BTreeMap::new();
    let a = a.expand();
    let items: Vec<AtomView<'_>> = match a.as_view() {
        AtomView::Add(s) => s.iter().collect(),
        v => vec![v],
    };
    for t in items {
        if let Some(r) = rational(t) {
            *out.entry("1".into()).or_default() += r;
            continue;
        }
        let mut coef = num_rational::BigRational::from_integer(1.into());
        let mut rest = Atom::num(1);
        match t {
            AtomView::Mul(m) => {
                for f in m.iter() {
                    match rational(f) {
                        Some(r) => coef *= r,
                        None => rest *= f.to_owned(),
                    }
                }
            }
            v => rest = v.to_owned(),
        }
        *out.entry(p.print(&rest, Style::Plain)).or_default() += coef;
    }
    out.retain(|_, v| !num_traits::Zero::is_zero(v));
    out
}

/// The highest order printed in `refs`: derivations compared with them must reach it.
pub fn required_order(refs: &[PrintedEquation]) -> i64 {
    refs.iter()
        .flat_map(|e| e.orders.keys().copied())
        .max()
        .unwrap_or(0)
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
            if d.order < needed {
                return Err(PaperError::OrderTooLow {
                    variant: d.variant.clone(),
                    order: d.order,
                    needed,
                });
            }
            let top = d.order;
            let v = &d.variant;
            let i = d
                .scaled
                .coordinates
                .iter()
                .position(|q| *q == eq.coordinate)
                .expect("checked at load");
            let p = Printer::new(
                d.scaled
                    .coordinates
                    .iter()
                    .flat_map(|q| [q.clone(), format!("{q}_t")]),
            );
            let derived: BTreeMap<i64, Atom> = d.series.series[i].iter().cloned().collect();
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
                let orders: Vec<i64> = (lo..=top).collect();
                let mut differences = Vec::new();
                for &k in &orders {
                    let dk = derived.get(&k).map_or_else(BTreeMap::new, |a| terms(a, &p));
                    let pk = eq
                        .orders
                        .get(&k)
                        .map_or_else(BTreeMap::new, |e| terms(&atom(&f(e)), &p));
                    let keys: std::collections::BTreeSet<&String> =
                        dk.keys().chain(pk.keys()).collect();
                    for key in keys {
                        let (a, b) = (dk.get(key), pk.get(key));
                        if a != b {
                            let show = |x: Option<&num_rational::BigRational>| {
                                x.map_or("0 (absent)".to_string(), expr::fmt_rational)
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
                "{} vs `{}` ({}): {} differing terms",
                c.label,
                c.variant,
                c.reading,
                c.differences.len()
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
            o += &format!(
                "| {} | `{}` | {} | {} |\n",
                mu_power(d.order),
                d.term,
                d.derived,
                d.printed
            );
        }
    }
    o
}

/// The audit as JSON.
pub fn json(cmp: &[Comparison]) -> serde_json::Value {
    serde_json::Value::Array(
        cmp.iter()
            .map(|c| {
                json!({
                    "equation": c.label,
                    "variant": c.variant,
                    "reading": c.reading,
                    "orders": c.orders,
                    "agrees": c.differences.is_empty(),
                    "differences": c.differences.iter().map(|d| json!({"order": d.order, "term": d.term, "derived": d.derived, "printed": d.printed})).collect::<Vec<_>>(),
                })
            })
            .collect(),
    )
}

/// `μ^-k` for display (`μ^0`, `μ^-3`, `μ^2`).
fn mu_power(k: i64) -> String {
    format!("μ^{}", -k)
}
