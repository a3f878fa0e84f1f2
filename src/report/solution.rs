//! Documents of a periodic solution: text, LaTeX (in the style of eq. 8) and JSON.

use crate::solve::fourier::{Kind, Trig};
use crate::solve::{PeriodicSolution, PerturbationError};
use crate::symbolic::{Printer, Style, latex_name};
use serde::Serialize;

/// Polynomials in the parameters print highest degree first: `Omega^2 - 4`.
pub(crate) fn printer(sol: &PeriodicSolution) -> Printer {
    let params = sol
        .parameters
        .iter()
        .filter(|p| **p != sol.large_parameter)
        .cloned();
    Printer {
        descending: true,
        ..Printer::new(params)
    }
}

fn harmonic(kind: Kind, n: u32, time: &str, style: Style) -> String {
    match (n, style) {
        (0, _) => String::new(),
        (1, Style::Plain | Style::Rust) => format!("{}({time})", kind.name()),
        (_, Style::Plain | Style::Rust) => format!("{}({n}*{time})", kind.name()),
        (1, Style::Latex) => format!("\\{} {}", kind.name(), latex_name(time)),
        (_, Style::Latex) => format!("\\{} {n}{}", kind.name(), latex_name(time)),
    }
}

/// A numerator of a few terms factored over the rationals (`f*(Omega^2 - 1)`,
/// not `Omega^2*f - f`); a long one as it is (factoring it would cost more
/// than it shows).
fn factored(num: &symbolica::atom::Atom) -> symbolica::atom::Atom {
    match num.as_view() {
        symbolica::atom::AtomView::Add(terms) if terms.iter().count() <= 12 => {
            symbolica::atom::AtomCore::factor(num)
        }
        _ => num.clone(),
    }
}

/// A coefficient as numerator / Π Dₙ^eₙ (eq. 8 style) when that form checks out.
pub(crate) fn coefficient_text(
    c: &symbolica::atom::Atom,
    sol: &PeriodicSolution,
    p: &Printer,
    style: Style,
) -> String {
    let Some((num, powers)) = crate::solve::resonance_form(c, &sol.resonances, &sol.parameters)
    else {
        // numerator and denominator factored where short (`f*(Omega^2 - 1)`)
        let plain = p.print(c, Style::Plain);
        return match plain.len() < 300 {
            true => p.print(&symbolica::atom::AtomCore::factor(c), style),
            false => p.print(c, style),
        };
    };
    if powers.is_empty() {
        return p.print(&num, style);
    }
    let desc = Printer {
        descending: true,
        ..p.clone()
    };
    let factors: Vec<String> = powers
        .iter()
        .map(|&(i, e)| {
            let d = desc.print(&sol.resonances[i].denominator, style);
            match (style, e) {
                (Style::Plain | Style::Rust, 1) => format!("({d})"),
                (Style::Plain | Style::Rust, e) => format!("({d})^{e}"),
                (Style::Latex, 1) => format!("\\left({d}\\right)"),
                (Style::Latex, e) => format!("\\left({d}\\right)^{{{e}}}"),
            }
        })
        .collect();
    let factors: Vec<String> = if factors.len() == 1 && powers[0].1 == 1 && style == Style::Latex {
        vec![desc.print(&sol.resonances[powers[0].0].denominator, style)]
    } else {
        factors
    };
    let n = p.print(&factored(&num), style);
    let sum =
        n.trim_start_matches('-').contains(" + ") || n.trim_start_matches('-').contains(" - ");
    match style {
        Style::Plain | Style::Rust => {
            let n = if sum { format!("({n})") } else { n };
            if factors.len() == 1 {
                format!("{n}/{}", factors[0])
            } else {
                format!("{n}/({})", factors.join("*"))
            }
        }
        Style::Latex => crate::symbolic::layout::fraction(&n, &factors),
    }
}

/// One order qᵢₖ as text.
pub(crate) fn trig_text(t: &Trig, sol: &PeriodicSolution, p: &Printer, style: Style) -> String {
    let time = &sol.time;
    if t.terms.is_empty() {
        return "0".into();
    }
    let mut out = String::new();
    for (i, (&(n, k), c)) in t.terms.iter().enumerate() {
        let coef = coefficient_text(c, sol, p, style);
        let h = harmonic(k, n, time, style);
        let body = match (h.is_empty(), style) {
            (true, _) => coef.clone(),
            (false, Style::Plain | Style::Rust) => format!("({coef})*{h}"),
            (false, Style::Latex) => format!("\\left({coef}\\right) {h}"),
        };
        if i > 0 {
            out.push_str(" + ");
        }
        out.push_str(&body);
    }
    out
}

/// The solution as plain text.
pub fn text(sol: &PeriodicSolution, model: &str, variant: &str) -> String {
    let p = printer(sol);
    let mut o = format!(
        "# {model} — variant {variant}: periodic solution through {}^-{}\n\n",
        sol.large_parameter, sol.order
    );
    for (i, q) in sol.coordinates.iter().enumerate() {
        o += &format!("{q} = sum_k {}^-k {q}_k(tau):\n", sol.large_parameter);
        let method = method_line(sol, i);
        if !method.is_empty() {
            o += &format!("  ({method})\n");
        }
        for (k, t) in sol.orders[i].iter().enumerate() {
            o += &format!("  {q}_{k} = {}\n", trig_text(t, sol, &p, Style::Plain));
        }
        o += "\n";
    }
    for n in &sol.notes {
        o += &format!("Note: {}.\n\n", n.text);
    }
    o += "Resonances (the solution does not exist where a denominator vanishes):\n";
    for r in &sol.resonances {
        let (d, f) = (
            p.print(&r.denominator, Style::Plain),
            p.print(&r.factored, Style::Plain),
        );
        let factored = if d == f {
            String::new()
        } else {
            format!(", i.e. {f} = 0")
        };
        o += &format!(
            "  harmonic {}: {d} = 0{factored} (enters at order {})\n",
            r.harmonic, r.order
        );
    }
    o
}

/// The solution as a LaTeX fragment, its rows broken to fit a default
/// article's width.
pub fn latex(sol: &PeriodicSolution, model: &str, variant: &str) -> String {
    crate::symbolic::break_long_rows(
        &latex_rows(sol, model, variant),
        crate::symbolic::layout::FRAGMENT_WIDTH,
    )
}

/// [`latex`] with its rows unbroken, for a document of another width.
pub(crate) fn latex_rows(sol: &PeriodicSolution, model: &str, variant: &str) -> String {
    let p = printer(sol);
    let mu = latex_name(&sol.large_parameter);
    let mut o = format!(
        "% {model} — variant {variant}: periodic solution (generated by pendula)\n\\begin{{align*}}\n"
    );
    let rows: Vec<String> = sol
        .coordinates
        .iter()
        .enumerate()
        .flat_map(|(i, q)| {
            let qn = latex_name(q);
            sol.orders[i]
                .iter()
                .enumerate()
                .map(move |(k, t)| (qn.clone(), k, t))
                .collect::<Vec<_>>()
        })
        .map(|(qn, k, t)| {
            format!(
                "{} &= {}",
                crate::symbolic::latex_subscript(&qn, &k.to_string()),
                trig_text(t, sol, &p, Style::Latex)
            )
        })
        .collect();
    o += &rows.join(" \\\\\n");
    o += &format!(
        "\n\\end{{align*}}\n% {qs} = \\sum_k {mu}^{{-k}} q_k; resonances: {}\n",
        sol.resonances
            .iter()
            .map(|r| p.print(&r.denominator, Style::Latex))
            .collect::<Vec<_>>()
            .join(", "),
        qs = "q"
    );
    for (i, q) in sol.coordinates.iter().enumerate() {
        let method = method_line(sol, i);
        if !method.is_empty() {
            o += &format!("% {q}: {method}\n");
        }
    }
    for n in &sol.notes {
        o += &format!("% Note: {}.\n", n.text);
    }
    o
}

/// A harmonic `kind(n τ)` with its exact coefficient.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HarmonicJson {
    /// `cos` or `sin`.
    pub kind: &'static str,
    /// The harmonic n.
    pub n: u32,
    /// The coefficient in model-file syntax.
    pub coefficient: String,
}

/// One order qₖ(τ) of a coordinate.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct OrderJson {
    /// k.
    pub order: usize,
    /// qₖ(τ) in model-file syntax.
    pub expr: String,
    /// How it was solved: `harmonic` (a constant-coefficient operator,
    /// exactly) or `series in b through b^K` (a Hill operator).
    pub method: String,
    /// Its harmonics.
    pub harmonics: Vec<HarmonicJson>,
}

/// The series of one coordinate.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CoordinateJson {
    /// The scaled coordinate.
    pub coordinate: String,
    /// q₀, q₁, ….
    pub orders: Vec<OrderJson>,
}

/// A resonant denominator.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ResonanceJson {
    /// The harmonic n whose operator vanishes.
    pub harmonic: u32,
    /// The denominator, expanded, highest degree first.
    pub denominator: String,
    /// The denominator factored.
    pub factored: String,
    /// The order where it first enters.
    pub order: i64,
}

/// The document of `pendula solve --format json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SolutionJson {
    /// Model name.
    pub model: String,
    /// The variant's name.
    pub variant: String,
    /// Highest order solved.
    pub order: i64,
    /// The scaled time.
    pub time: String,
    /// The large parameter μ.
    pub large_parameter: String,
    /// Per coordinate, per order.
    pub solutions: Vec<CoordinateJson>,
    /// Every resonant denominator.
    pub resonances: Vec<ResonanceJson>,
    /// What the reader must know (constants the hierarchy leaves open).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The coefficients at `--set` values, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<ValuesJson>,
}

/// The solution as JSON (the schema is [`SolutionJson`]).
pub fn json(sol: &PeriodicSolution, model: &str, variant: &str) -> SolutionJson {
    let p = printer(sol);
    SolutionJson {
        model: model.to_string(),
        variant: variant.to_string(),
        order: sol.order,
        time: sol.time.clone(),
        large_parameter: sol.large_parameter.clone(),
        solutions: coordinates_json(sol, &p, |i, k| sol.methods[i][k].describe()),
        resonances: resonances_json(sol, &p),
        notes: sol.notes.iter().map(|n| n.text.clone()).collect(),
        values: None,
    }
}

/// Per coordinate, per order: the expression and its harmonics, with the
/// method of order k of coordinate i from `method(i, k)`.
pub(crate) fn coordinates_json(
    sol: &PeriodicSolution,
    p: &Printer,
    method: impl Fn(usize, usize) -> String,
) -> Vec<CoordinateJson> {
    sol.coordinates
        .iter()
        .enumerate()
        .map(|(i, q)| CoordinateJson {
            coordinate: q.clone(),
            orders: sol.orders[i]
                .iter()
                .enumerate()
                .map(|(k, t)| OrderJson {
                    order: k,
                    expr: p.print(&t.to_atom(&sol.time), Style::Plain),
                    method: method(i, k),
                    harmonics: t
                        .terms
                        .iter()
                        .map(|(&(n, kind), c)| HarmonicJson {
                            kind: kind.name(),
                            n,
                            coefficient: coefficient_text(c, sol, p, Style::Plain),
                        })
                        .collect(),
                })
                .collect(),
        })
        .collect()
}

/// The resonant denominators, expanded (highest degree first) and factored.
pub(crate) fn resonances_json(sol: &PeriodicSolution, p: &Printer) -> Vec<ResonanceJson> {
    let descending = Printer {
        descending: true,
        ..p.clone()
    };
    sol.resonances
        .iter()
        .map(|r| ResonanceJson {
            harmonic: r.harmonic,
            denominator: descending.print(&r.denominator, Style::Plain),
            factored: p.print(&r.factored, Style::Plain),
            order: r.order,
        })
        .collect()
}

/// The methods of a coordinate's orders that are not `harmonic`, as one
/// line (empty when every order is).
fn method_line(sol: &PeriodicSolution, i: usize) -> String {
    let mut by: Vec<(String, Vec<String>)> = Vec::new();
    for (k, m) in sol.methods[i].iter().enumerate() {
        if *m == crate::solve::Method::Harmonic {
            continue;
        }
        let d = m.describe();
        match by.iter_mut().find(|(x, _)| *x == d) {
            Some((_, ks)) => ks.push(k.to_string()),
            None => by.push((d, vec![k.to_string()])),
        }
    }
    by.iter()
        .map(|(d, ks)| {
            format!(
                "a Hill operator (periodic coefficients) at order{} {}: {d}",
                if ks.len() > 1 { "s" } else { "" },
                ks.join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Numeric coefficients per coordinate, order and term: `(kind, n, value)`,
/// and the state the series sums to at τ = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficients {
    /// Per coordinate, per order, per term.
    pub harmonics: Vec<Vec<Vec<(Kind, u32, f64)>>>,
    /// (q(0), q'(0)) of the series summed through its order: coordinates,
    /// then velocities (what `stability` starts Newton from); `None`
    /// without a value of the large parameter.
    pub state: Option<Vec<f64>>,
}

/// The numeric value of every coefficient at `values`, per coordinate and
/// order: `(kind, n, value)` in the order of the terms. An error names the
/// first coefficient that cannot be evaluated or is not finite there.
pub fn numeric_coefficients(
    sol: &PeriodicSolution,
    values: &std::collections::HashMap<String, f64>,
) -> Result<Coefficients, PerturbationError> {
    let at = {
        let mut v: Vec<String> = values.iter().map(|(k, x)| format!("{k}={x}")).collect();
        v.sort();
        v.join(", ")
    };
    let harmonics = sol
        .coordinates
        .iter()
        .enumerate()
        .map(|(i, q)| {
            sol.orders[i]
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    t.terms
                        .iter()
                        .map(|(&(n, kind), c)| {
                            let v = crate::symbolic::eval(c, values)?;
                            if !v.is_finite() {
                                return Err(PerturbationError::NotFiniteCoefficient {
                                    kind: kind.name().to_string(),
                                    n,
                                    time: sol.time.clone(),
                                    coordinate: q.clone(),
                                    order: k,
                                    value: v,
                                    at: at.clone(),
                                });
                            }
                            Ok((kind, n, v))
                        })
                        .collect()
                })
                .collect()
        })
        .collect::<Result<_, PerturbationError>>()?;
    Ok(Coefficients {
        harmonics,
        state: match values.contains_key(&sol.large_parameter) {
            true => Some(sol.state_at(0.0, values)?),
            false => None,
        },
    })
}

/// The coefficients of [`numeric_coefficients`] as text.
pub fn values_text(
    sol: &PeriodicSolution,
    values: &std::collections::HashMap<String, f64>,
    numbers: &Coefficients,
) -> String {
    let mut names: Vec<String> = values.iter().map(|(k, v)| format!("{k}={v}")).collect();
    names.sort();
    let mut o = format!("\nNumeric coefficients at {}:\n", names.join(", "));
    for (i, q) in sol.coordinates.iter().enumerate() {
        for (k, terms) in numbers.harmonics[i].iter().enumerate() {
            // a term's sign joins it to the one before: `a - b`, not `a + -b`
            let mut sum = String::new();
            for (j, &(kind, n, v)) in terms.iter().enumerate() {
                let h = harmonic(kind, n, &sol.time, Style::Plain);
                let magnitude = match (j, h.is_empty()) {
                    (0, true) => format!("{v:.10e}"),
                    (0, false) => format!("{v:.10e}*{h}"),
                    (_, true) => format!("{:.10e}", v.abs()),
                    (_, false) => format!("{:.10e}*{h}", v.abs()),
                };
                if j > 0 {
                    sum += if v < 0.0 { " - " } else { " + " };
                }
                sum += &magnitude;
            }
            o += &format!(
                "  {q}_{k} = {}\n",
                if sum.is_empty() { "0".into() } else { sum }
            );
        }
    }
    let Some(y0) = &numbers.state else {
        return o;
    };
    let names = crate::symbolic::names::state_names(&sol.coordinates);
    let state: Vec<String> = names
        .iter()
        .zip(y0)
        .map(|(n, v)| format!("{n} = {v:.10e}"))
        .collect();
    o += &format!(
        "State at {} = 0, the series summed through {}^-{} (where `stability` starts Newton):\n  {}\n",
        sol.time,
        sol.large_parameter,
        sol.order,
        state.join(", ")
    );
    o
}

/// A harmonic's numeric coefficient.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HarmonicValue {
    /// `cos` or `sin`.
    pub kind: &'static str,
    /// The harmonic n.
    pub n: u32,
    /// The coefficient's value.
    pub value: f64,
}

/// One order's numeric coefficients.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct OrderValues {
    /// k.
    pub order: usize,
    /// The harmonics of qₖ.
    pub harmonics: Vec<HarmonicValue>,
}

/// One coordinate's numeric coefficients.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CoordinateValues {
    /// The scaled coordinate.
    pub coordinate: String,
    /// Per order.
    pub orders: Vec<OrderValues>,
}

/// The coefficients at given parameter values (`values` of [`SolutionJson`]).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ValuesJson {
    /// The values, sorted by name.
    pub parameters: Vec<crate::report::stability::Value>,
    /// Per coordinate.
    pub solutions: Vec<CoordinateValues>,
    /// The state at τ = 0 the series sums to, by name (coordinates, then
    /// velocities), when the large parameter has a value.
    pub state: Option<Vec<crate::report::stability::Value>>,
}

/// The coefficients of [`numeric_coefficients`] as JSON.
pub fn values_json(
    sol: &PeriodicSolution,
    values: &std::collections::HashMap<String, f64>,
    numbers: &Coefficients,
) -> ValuesJson {
    let mut parameters: Vec<crate::report::stability::Value> = values
        .iter()
        .map(|(k, v)| crate::report::stability::Value {
            name: k.clone(),
            value: *v,
        })
        .collect();
    parameters.sort_by(|a, b| a.name.cmp(&b.name));
    ValuesJson {
        parameters,
        solutions: sol
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, q)| CoordinateValues {
                coordinate: q.clone(),
                orders: numbers.harmonics[i]
                    .iter()
                    .enumerate()
                    .map(|(k, terms)| OrderValues {
                        order: k,
                        harmonics: terms
                            .iter()
                            .map(|&(kind, n, value)| HarmonicValue {
                                kind: kind.name(),
                                n,
                                value,
                            })
                            .collect(),
                    })
                    .collect(),
            })
            .collect(),
        state: numbers.state.as_ref().map(|y0| {
            crate::symbolic::names::state_names(&sol.coordinates)
                .into_iter()
                .zip(y0)
                .map(|(name, &value)| crate::report::stability::Value { name, value })
                .collect()
        }),
    }
}
