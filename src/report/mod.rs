//! Stage 7: documents — of a derivation (text, LaTeX, JSON: [`DerivationJson`]),
//! of a periodic solution ([`solution`]), of the checks, a stability analysis
//! and a trajectory — and the figures ([`figures`]). Every JSON document is a
//! `Serialize` struct whose JSON Schema is generated from it ([`schema`],
//! files in `schemas/`).

pub mod chart;
pub mod chart_document;
pub mod check;
pub mod continuation;
pub mod coupled;
pub mod curve;
pub mod equilibria;
#[cfg(feature = "figures")]
pub mod figures;
pub mod formulas;
pub mod lindstedt;
pub mod modes;
pub mod response;
pub mod schema;
pub mod slow;
pub mod solution;
pub mod stability;
pub mod steady;
pub mod trajectory;

use crate::derive::Derivation;
use crate::symbolic::names::{acceleration, velocity};
use crate::symbolic::{Printer, Style, latex_name};
use serde::Serialize;
use symbolica::atom::{Atom, AtomCore};

/// Output formats of `derive`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Plain text.
    Text,
    /// LaTeX (amsmath `align*`).
    Latex,
    /// JSON.
    Json,
}

fn printers(d: &Derivation) -> (Printer, Printer) {
    let m = &d.model;
    // derivatives in the physical time dotted, in the scaled time primed
    let physical = Printer {
        dots: true,
        ..Printer::new(
            m.coordinates
                .iter()
                .flat_map(|q| [q.clone(), velocity(q), acceleration(q)]),
        )
    };
    let s = &d.scaled;
    let scaled = Printer {
        dots: m.scaling.physical,
        ..Printer::new(
            s.coordinates
                .iter()
                .flat_map(|q| [q.clone(), velocity(q), acceleration(q)]),
        )
    };
    (physical, scaled)
}

fn mu_power(mu: &str, k: i64, style: Style) -> String {
    match (style, k) {
        (_, 0) => String::new(),
        (Style::Plain | Style::Rust, -1) => mu.to_string(),
        (Style::Plain | Style::Rust, k) => format!("{mu}^{}", -k),
        (Style::Latex, -1) => latex_name(mu),
        (Style::Latex, k) => format!("{}^{{{}}}", latex_name(mu), -k),
    }
}

/// `Σₖ μ⁻ᵏ cₖ` as text, each coefficient in parentheses when it is a sum.
pub(crate) fn series_text(p: &Printer, mu: &str, terms: &[(i64, Atom)], style: Style) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let mut out = String::new();
    for (i, (k, c)) in terms.iter().enumerate() {
        let body = p.print(c, style);
        let single = !body[1..].contains(" + ") && !body[1..].contains(" - ");
        let (neg, body) = match body.strip_prefix('-') {
            // a single term, or a bare O(1) sum, carries its sign into the separator
            Some(b) if single || *k == 0 => (true, b.to_string()),
            _ => (false, body.clone()),
        };
        let sep = match (i, neg) {
            (0, true) => "-".to_string(),
            (0, false) => String::new(),
            (_, true) => " - ".into(),
            (_, false) => " + ".into(),
        };
        let pw = mu_power(mu, *k, style);
        // a leading rational coefficient goes before the power of μ
        let (coef, body) = match (single, style) {
            (true, Style::Plain) if body.starts_with(|c: char| c.is_ascii_digit()) => {
                match body.split_once('*') {
                    Some((c, rest)) => (format!("{c}*"), rest.to_string()),
                    None => (String::new(), body),
                }
            }
            (true, Style::Latex)
                if body.starts_with("\\frac{")
                    && body[6..].starts_with(|c: char| c.is_ascii_digit()) =>
            {
                match body.split_once("} ") {
                    Some((c, rest)) if c.matches('{').count() == 2 => {
                        (format!("{c}}} "), rest.to_string())
                    }
                    _ => (String::new(), body),
                }
            }
            _ => (String::new(), body),
        };
        let term = match (style, pw.is_empty(), single) {
            (_, true, _) => format!("{coef}{body}"),
            (Style::Plain | Style::Rust, false, true) => format!("{coef}{pw}*{body}"),
            (Style::Plain | Style::Rust, false, false) => format!("{pw}*({body})"),
            (Style::Latex, false, true) => format!("{coef}{pw} {body}"),
            (Style::Latex, false, false) => format!("{pw} \\left({body}\\right)"),
        };
        out.push_str(&sep);
        out.push_str(&term);
    }
    out
}

/// The left-hand side qᵢ'' − Σⱼ Cᵢⱼ qⱼ' − Σⱼ Kᵢⱼ qⱼ of the quasilinear form,
/// acceleration first.
fn lhs(d: &Derivation, p: &Printer, i: usize, style: Style) -> String {
    let s = &d.scaled;
    let velocities: Vec<String> = s.coordinates.iter().map(|q| velocity(q)).collect();
    let restoring = velocities
        .iter()
        .zip(&d.quasilinear.damping[i])
        .chain(s.coordinates.iter().zip(&d.quasilinear.stiffness[i]))
        .fold(Atom::num(0), |acc, (q, k)| {
            acc - k * crate::symbolic::var(q)
        })
        .expand();
    let a = match style {
        Style::Plain | Style::Rust => acceleration(&s.coordinates[i]),
        Style::Latex => latex_name(&acceleration(&s.coordinates[i])),
    };
    if restoring.is_zero() {
        return a;
    }
    let rest = p.print(&restoring, style);
    match rest.strip_prefix('-') {
        Some(r) => format!("{a} - {r}"),
        None => format!("{a} + {rest}"),
    }
}

/// The Rayleigh function and the non-zero generalized forces: (`R` or
/// `Q[q]`, expression), in the coordinates' order.
fn nonconservative(d: &Derivation) -> Vec<(String, &Atom)> {
    let l = &d.lagrangian;
    let mut out = Vec::new();
    if !l.dissipation.is_zero() {
        out.push(("R".to_string(), &l.dissipation));
    }
    for (q, f) in l.coordinates.iter().zip(&l.forces) {
        if !f.is_zero() {
            out.push((format!("Q[{q}]"), f));
        }
    }
    out
}

/// `physical` for a model without `[scaling]`, else `scaled`.
pub fn variables(d: &Derivation) -> &'static str {
    if d.model.scaling.physical {
        "physical"
    } else {
        "scaled"
    }
}

/// The whole derivation as plain text.
pub fn text(d: &Derivation) -> String {
    let m = &d.model;
    let s = &d.scaled;
    let (pp, sp) = printers(d);
    let mut o = String::new();
    o += &format!(
        "# {} — variant {}, order {}\n\n",
        m.name, d.variant, d.order
    );
    if !m.description.is_empty() {
        o += &format!("{}\n\n", m.description);
    }
    if let Some(v) = m.variants.get(&d.variant) {
        o += &format!("variant: {}\n", v.description);
    }
    o += &format!(
        "physical: time {}, coordinates {}, parameters {}\n",
        m.time,
        m.coordinates.join(", "),
        m.parameters.join(", ")
    );
    let subs: Vec<String> = m
        .scaling
        .substitute
        .iter()
        .map(|(k, v)| format!("{k} = {}", v.text))
        .collect();
    let coords: Vec<String> = m
        .scaling
        .coordinates
        .iter()
        .map(|(o, _, e)| format!("{o} = {}", e.text))
        .collect();
    if m.scaling.physical {
        o += "variables: physical (no [scaling]: the exact equations, no series in 1/mu)\n\n";
    } else {
        o += &format!(
            "scaling: {} = ({})*{}; {}; {}; large parameter {}\n\n",
            s.time,
            m.scaling.time_factor.text,
            m.time,
            coords.join(", "),
            subs.join(", "),
            s.large_parameter
        );
    }
    o += &format!(
        "Lagrangian:\n  T = {}\n  V = {}\n",
        pp.print(&d.lagrangian.kinetic, Style::Plain),
        pp.print(&d.lagrangian.potential, Style::Plain)
    );
    for (name, a) in nonconservative(d) {
        o += &format!("  {name} = {}\n", pp.print(a, Style::Plain));
    }
    o += "\n";
    // the matrix's and the forces' names clash with no name of the model's
    let (mass, force) = (
        unused(m, &["M", "Mass", "MassMatrix"]),
        unused(m, &["f", "F_q", "Force"]),
    );
    o += &format!("Equations of motion {mass} q_tt = {force} (physical variables):\n");
    for (i, qi) in m.coordinates.iter().enumerate() {
        for (j, qj) in m.coordinates.iter().enumerate() {
            o += &format!(
                "  {mass}[{qi},{qj}] = {}\n",
                pp.print(&d.equations.mass_matrix[i][j], Style::Plain)
            );
        }
    }
    for (i, qi) in m.coordinates.iter().enumerate() {
        o += &format!(
            "  {force}[{qi}] = {}\n",
            pp.print(&d.equations.forcing[i], Style::Plain)
        );
    }
    o += &format!("\nExact accelerations ({} variables):\n", variables(d));
    for (q, a) in s.coordinates.iter().zip(&s.accelerations) {
        o += &format!("  {} = {}\n", acceleration(q), sp.print(a, Style::Plain));
    }
    if m.scaling.physical {
        return o;
    }
    let upto = d.series_order();
    if let Some(note) = &d.series.note {
        o += &format!("\nNote: {note}.\n");
    }
    o += &format!(
        "\nQuasilinear form through {}^-{upto}:\n",
        s.large_parameter
    );
    for i in 0..s.coordinates.len() {
        o += &format!(
            "  {} = {} + O({}^-{})\n",
            lhs(d, &sp, i, Style::Plain),
            series_text(
                &sp,
                &s.large_parameter,
                &d.quasilinear.forcing[i],
                Style::Plain
            ),
            s.large_parameter,
            upto + 1
        );
    }
    o
}

/// The derivation as a LaTeX fragment (needs amsmath), its rows broken to
/// fit a default article's width.
pub fn latex(d: &Derivation) -> String {
    crate::symbolic::break_long_rows(&latex_rows(d), crate::symbolic::layout::FRAGMENT_WIDTH)
}

/// [`latex`] with its rows unbroken, for a document of another width.
pub(crate) fn latex_rows(d: &Derivation) -> String {
    let m = &d.model;
    let s = &d.scaled;
    let (pp, sp) = printers(d);
    let mut o = String::new();
    o += &format!(
        "% {} — variant {}, order {} (generated by pendula)\n",
        m.name, d.variant, d.order
    );
    o += "\\begin{align*}\n";
    o += &format!(
        "T &= {} \\\\\n",
        pp.print(&d.lagrangian.kinetic, Style::Latex)
    );
    o += &format!(
        "V &= {} \\\\\n",
        pp.print(&d.lagrangian.potential, Style::Latex)
    );
    for (name, a) in nonconservative(d) {
        let name = match name.split_once('[') {
            Some((_, rest)) => format!("Q_{{{}}}", latex_name(rest.trim_end_matches(']'))),
            None => name,
        };
        o += &format!("{name} &= {} \\\\\n", pp.print(a, Style::Latex));
    }
    match &s.mass_form {
        // coupled: Cramer's rule, the numerators and the determinant named
        Some(f) => {
            for (i, q) in s.coordinates.iter().enumerate() {
                let factor = (Atom::num(1) / &f.column_factors[i]).expand();
                let printed = sp.print(&factor, Style::Latex);
                let factor = if factor == Atom::num(1) {
                    String::new()
                } else if matches!(factor.as_view(), symbolica::atom::AtomView::Add(_)) {
                    format!("\\left({printed}\\right) ")
                } else {
                    format!("{printed} ")
                };
                o += &format!(
                    "{} &= {factor}\\frac{{\\mathcal{{N}}_{{{q}}}}}{{\\mathcal{{D}}}} \\\\\n",
                    scaled_latex_name(d, &acceleration(q)),
                    q = latex_name(q)
                );
            }
            for (i, q) in s.coordinates.iter().enumerate() {
                o += &format!(
                    "\\mathcal{{N}}_{{{}}} &= {} \\\\\n",
                    latex_name(q),
                    sp.print(&f.numerators[i], Style::Latex)
                );
            }
            o += &format!(
                "\\mathcal{{D}} &= {} \\\\\n",
                sp.print(&f.determinant, Style::Latex)
            );
        }
        None => {
            for (q, a) in s.coordinates.iter().zip(&s.accelerations) {
                o += &format!(
                    "{} &= {} \\\\\n",
                    scaled_latex_name(d, &acceleration(q)),
                    sp.print(a, Style::Latex)
                );
            }
        }
    }
    let upto = d.series_order();
    // no [scaling]: the exact equations only
    let n = if d.model.scaling.physical {
        0
    } else {
        s.coordinates.len()
    };
    for i in 0..n {
        o += &format!(
            "{} &= {} + O\\left({}^{{-{}}}\\right){}\n",
            lhs(d, &sp, i, Style::Latex),
            series_text(
                &sp,
                &s.large_parameter,
                &d.quasilinear.forcing[i],
                Style::Latex
            ),
            latex_name(&s.large_parameter),
            upto + 1,
            if i + 1 < n { " \\\\" } else { "" }
        );
    }
    o += "\\end{align*}\n";
    if let Some(note) = &d.series.note {
        o += &format!("% Note: {note}.\n");
    }
    o
}

/// One term μ⁻ᵏ expr of a series.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TermJson {
    /// k.
    pub order: i64,
    /// The coefficient in model-file syntax.
    pub expr: String,
}

/// The acceleration of one scaled coordinate.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct AccelerationJson {
    /// The scaled coordinate q.
    pub coordinate: String,
    /// q'' of the exact scaled equations, in model-file syntax.
    pub exact: String,
    /// q'' = Σₖ μ⁻ᵏ exprₖ through the derived order.
    pub series: Vec<TermJson>,
}

/// The document of `pendula derive --format json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct DerivationJson {
    /// Model name.
    pub model: String,
    /// The variant's name.
    pub variant: String,
    /// `physical` (no `[scaling]`: the exact equations, no series) or `scaled`.
    pub variables: String,
    /// Requested order of the series.
    pub order: i64,
    /// The scaled time.
    pub time: String,
    /// The large parameter μ (absent for `physical` variables).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub large_parameter: Option<String>,
    /// Parameters of the scaled equations.
    pub parameters: Vec<String>,
    /// Scaled coordinates.
    pub coordinates: Vec<String>,
    /// One entry per coordinate.
    pub accelerations: Vec<AccelerationJson>,
    /// Present when a coupled system's series came from the exact
    /// accelerations instead of its mass-matrix form: why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series_note: Option<String>,
}

/// The derivation as JSON: `q_tt = Σ_k μ^-k expr_k` (schema: [`DerivationJson`]).
pub fn json(d: &Derivation) -> DerivationJson {
    let s = &d.scaled;
    let (_, sp) = printers(d);
    DerivationJson {
        model: d.model.name.clone(),
        variant: d.variant.clone(),
        variables: variables(d).to_string(),
        order: d.order,
        time: s.time.clone(),
        large_parameter: (!d.model.scaling.physical).then(|| s.large_parameter.clone()),
        parameters: s.parameters.clone(),
        coordinates: s.coordinates.clone(),
        accelerations: s
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, q)| AccelerationJson {
                coordinate: q.clone(),
                exact: sp.print(&s.accelerations[i], Style::Plain),
                series: d.series.series[i]
                    .iter()
                    .filter(|_| !d.model.scaling.physical)
                    .map(|(k, c)| TermJson {
                        order: *k,
                        expr: sp.print(c, Style::Plain),
                    })
                    .collect(),
            })
            .collect(),
        series_note: d.series.note.clone(),
    }
}

/// Pretty JSON of a document, with a final newline.
pub fn json_text<T: Serialize>(doc: &T) -> String {
    serde_json::to_string_pretty(doc).expect("documents serialize") + "\n"
}

/// Render in a format.
pub fn render(d: &Derivation, f: Format) -> String {
    match f {
        Format::Text => text(d),
        Format::Latex => latex(d),
        Format::Json => json_text(&json(d)),
    }
}

/// The first of `candidates` that is no parameter, coordinate or time of `m`.
fn unused<'a>(m: &crate::model::Model, candidates: &[&'a str]) -> &'a str {
    let taken = |c: &str| m.parameters.iter().chain(&m.coordinates).any(|n| n == c) || m.time == c;
    candidates
        .iter()
        .copied()
        .find(|c| !taken(c))
        .unwrap_or(candidates[candidates.len() - 1])
}

/// A scaled variable's LaTeX name: its time derivatives primed (τ), dotted
/// where the model has no scaling (its time is the physical one).
fn scaled_latex_name(d: &Derivation, n: &str) -> String {
    match d.model.scaling.physical {
        true => crate::symbolic::latex_name_dotted(n),
        false => latex_name(n),
    }
}
