//! Documents of `pendula modes`: the equilibria, their linearizations and
//! modes, as text, LaTeX and JSON. Expressions are in model-file syntax (an
//! angle as the pair cos θ, sin θ; its label, e.g. `acos(g/(r*omega^2))`,
//! is for reading only).

use crate::linear::spectrum::{Kind, VARIABLE};
use crate::linear::{Equilibria, Equilibrium, equilibria::Position};
use crate::symbolic::{Printer, Style, subs, var};
use serde::Serialize;
use symbolica::atom::Atom;

/// The name λ (or s) is printed with: the first of `lambda`, `s`, … that
/// is no name of the model.
pub fn variable_name(e: &Equilibria, kind: Kind) -> String {
    let taken = |n: &str| e.coordinates.iter().chain(&e.parameters).any(|p| p == n);
    let base = match kind {
        Kind::FrequencySquared => "lambda",
        Kind::Eigenvalue => "s",
    };
    let mut n = base.to_string();
    while taken(&n) {
        n.push('_');
    }
    n
}

/// `a` printed, λ as `name` (empty: `a` holds no λ).
fn show(a: &Atom, name: &str, style: Style) -> String {
    match name.is_empty() {
        true => Printer::default().print(a, style),
        false => Printer::default().print(&subs(a, VARIABLE, &var(name)), style),
    }
}

/// One coordinate's value.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct PositionJson {
    /// The coordinate.
    pub coordinate: String,
    /// For reading: `0`, `pi`, `acos(...)`, a value, or `any`.
    pub label: String,
    /// The value (non-angles), model-file syntax.
    pub value: Option<String>,
    /// cos of an angle, model-file syntax.
    pub cos: Option<String>,
    /// sin of an angle, model-file syntax.
    pub sin: Option<String>,
}

/// One closed-form mode.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ModeJson {
    /// The root: λ = ω² (undamped) or an eigenvalue s, model-file syntax.
    pub root: String,
    /// Its value at the given numbers, when it is a number.
    pub value: Option<f64>,
    /// ω = √λ where λ > 0 at numbers.
    pub frequency: Option<f64>,
    /// The shape (first nonzero entry 1), model-file syntax; empty for a damped system.
    pub shape: Vec<String>,
    /// The shape at numbers.
    pub shape_values: Option<Vec<f64>>,
}

/// A one-coordinate equilibrium's Hopf point, in closed form.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HopfJson {
    /// D/M, the linear damping rate at the equilibrium: the Hopf point is where it is 0.
    pub damping: String,
    /// The parameter D = 0 is solved for (D linear in it), absent where D is 0 already or is linear in none.
    pub solved_for: Option<String>,
    /// Its value at the Hopf point, model-file syntax.
    pub solved_value: Option<String>,
    /// omega^2 at the Hopf point.
    pub frequency_squared: String,
    /// Guckenheimer and Holmes' a (dr/dt = a r^3), at the Hopf point.
    pub coefficient: String,
    /// The first Lyapunov coefficient l1 = 4a/(omega (1 + omega^2)) in the state (q, q_t), Kuznetsov's normalization.
    pub lyapunov: String,
    /// l1 where it is a number.
    pub lyapunov_value: Option<f64>,
    /// `subcritical` (l1 > 0) or `supercritical` (l1 < 0) where l1 is a number.
    pub criticality: Option<String>,
}

/// One equilibrium.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct EquilibriumJson {
    /// Where.
    pub position: Vec<PositionJson>,
    /// It exists where each of these is >= 0 (empty: always).
    pub exists_where_nonnegative: Vec<String>,
    /// M(q*), by rows.
    pub mass: Vec<Vec<String>>,
    /// C, the symmetric part of -df/dq_t.
    pub damping: Vec<Vec<String>>,
    /// G, the skew part of -df/dq_t.
    pub gyroscopic: Vec<Vec<String>>,
    /// K, the symmetric part of -df/dq.
    pub stiffness: Vec<Vec<String>>,
    /// N, the skew part of -df/dq (follower forces).
    pub circulatory: Vec<Vec<String>>,
    /// `frequency_squared` (det(K - lambda M), lambda = omega^2) or `eigenvalue` (det(M s^2 + D s + S)).
    pub kind: String,
    /// The name of the variable in `characteristic` and `factors`.
    pub variable: String,
    /// The characteristic polynomial, expanded.
    pub characteristic: String,
    /// Its factors with the variable; a factor of degree > 2 has no closed-form roots here.
    pub factors: Vec<String>,
    /// The shape as a function of the variable (undamped): a column of adj(K - lambda M).
    pub shape_of_root: Vec<String>,
    /// The closed-form roots and shapes.
    pub modes: Vec<ModeJson>,
    /// At numbers: the 2n eigenvalues [re, im] of the first-order system.
    pub eigenvalues: Option<Vec<[f64; 2]>>,
    /// At numbers: `stable`, `asymptotically stable`, `unstable` or `inconclusive`.
    pub stability: Option<String>,
    /// Why.
    pub stability_reason: Option<String>,
    /// One coordinate, its linear damping able to vanish: the Hopf point and its l1.
    pub hopf: Option<HopfJson>,
}

/// A parameter and its value.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ValueJson {
    /// The parameter.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// The document of `pendula modes --format json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ModesJson {
    /// The command that wrote it.
    pub command: String,
    /// Model name.
    pub model: String,
    /// Variant.
    pub variant: String,
    /// The coordinates.
    pub coordinates: Vec<String>,
    /// Those that are angles (given by cos and sin).
    pub angles: Vec<String>,
    /// The parameter values put in (exactly, as their shortest decimals), in the order given.
    pub values: Vec<ValueJson>,
    /// The static equations f_i(q, 0) = 0, left sides.
    pub statics: Vec<String>,
    /// The equilibria.
    pub equilibria: Vec<EquilibriumJson>,
    /// Equilibria that do not exist at the values, with the condition that fails.
    pub absent: Vec<String>,
}

fn matrix(m: &[Vec<Atom>]) -> Vec<Vec<String>> {
    m.iter()
        .map(|r| r.iter().map(|x| show(x, "", Style::Plain)).collect())
        .collect()
}

fn positions(e: &Equilibria, p: &Equilibrium) -> Vec<PositionJson> {
    let plain = |a: &Atom| show(a, "", Style::Plain);
    e.coordinates
        .iter()
        .zip(&p.point.positions)
        .zip(&p.labels)
        .map(|((q, x), label)| {
            let (value, cos, sin) = match x {
                Position::Angle { cos, sin } => (None, Some(plain(cos)), Some(plain(sin))),
                Position::Value(v) => (Some(plain(v)), None, None),
                Position::Free => (None, None, None),
            };
            PositionJson {
                coordinate: q.clone(),
                label: label.clone(),
                value,
                cos,
                sin,
            }
        })
        .collect()
}

fn equilibrium(e: &Equilibria, p: &Equilibrium) -> EquilibriumJson {
    let s = &p.spectrum;
    let name = variable_name(e, s.kind);
    let n = |a: &Atom| show(a, &name, Style::Plain);
    let numbers = p.numbers.as_ref();
    let modes = s
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let value = crate::linear::spectrum::value(&m.root);
            ModeJson {
                root: n(&m.root),
                value,
                frequency: value
                    .filter(|v| *v > 0.0 && s.kind == Kind::FrequencySquared)
                    .map(f64::sqrt),
                shape: m.shape.iter().map(n).collect(),
                shape_values: numbers.and_then(|x| x.shapes.get(i).cloned()),
            }
        })
        .collect();
    EquilibriumJson {
        position: positions(e, p),
        exists_where_nonnegative: p.point.conditions.iter().map(n).collect(),
        mass: matrix(&p.linear.mass),
        damping: matrix(&p.linear.damping),
        gyroscopic: matrix(&p.linear.gyroscopic),
        stiffness: matrix(&p.linear.stiffness),
        circulatory: matrix(&p.linear.circulatory),
        kind: match s.kind {
            Kind::FrequencySquared => "frequency_squared",
            Kind::Eigenvalue => "eigenvalue",
        }
        .into(),
        variable: name.clone(),
        characteristic: n(&s.polynomial),
        factors: s.factors.iter().map(|f| n(&f.polynomial)).collect(),
        shape_of_root: s.shape_of_root.iter().map(n).collect(),
        modes,
        eigenvalues: numbers.map(|x| x.eigenvalues.iter().map(|(a, b)| [*a, *b]).collect()),
        stability: numbers.map(|x| x.verdict.word().to_string()),
        stability_reason: numbers.map(|x| x.verdict.reason()),
        hopf: p.hopf.as_ref().map(hopf),
    }
}

fn hopf(h: &crate::linear::hopf::HopfForm) -> HopfJson {
    let plain = |a: &Atom| show(a, "", Style::Plain);
    let value = crate::linear::spectrum::value(&h.lyapunov);
    HopfJson {
        damping: plain(&h.damping),
        solved_for: h.solved.as_ref().map(|(p, _)| p.clone()),
        solved_value: h.solved.as_ref().map(|(_, v)| plain(v)),
        frequency_squared: plain(&h.frequency_squared),
        coefficient: plain(&h.coefficient),
        lyapunov: plain(&h.lyapunov),
        lyapunov_value: value,
        criticality: value.map(|l| {
            match l > 0.0 {
                true => "subcritical",
                false => "supercritical",
            }
            .to_string()
        }),
    }
}

/// The JSON document.
pub fn json(command: String, e: &Equilibria) -> ModesJson {
    ModesJson {
        command,
        model: e.model.clone(),
        variant: e.variant.clone(),
        coordinates: e.coordinates.clone(),
        angles: e.angles.clone(),
        values: e
            .values
            .iter()
            .map(|(name, value)| ValueJson {
                name: name.clone(),
                value: *value,
            })
            .collect(),
        statics: e.statics.clone(),
        equilibria: e.points.iter().map(|p| equilibrium(e, p)).collect(),
        absent: e
            .absent
            .iter()
            .map(|(l, w)| format!("{}: {w}", crate::linear::pairs(&e.coordinates, l)))
            .collect(),
    }
}

/// The text document.
pub fn text(command: &str, e: &Equilibria) -> String {
    let doc = json(command.to_string(), e);
    let mut t = format!(
        "# {}\n# equilibria and modes of {} ({})\n",
        command, e.model, e.variant
    );
    if !e.values.is_empty() {
        let v: Vec<String> = e.values.iter().map(|(k, x)| format!("{k} = {x}")).collect();
        t += &format!("at {}\n", v.join(", "));
    }
    t += "\nstatic equations f(q, 0) = 0:\n";
    for (q, f) in e.coordinates.iter().zip(&doc.statics) {
        t += &format!("  {q}: {f} = 0\n");
    }
    for (k, q) in doc.equilibria.iter().enumerate() {
        let at: Vec<String> = q
            .position
            .iter()
            .map(|p| format!("{} = {}", p.coordinate, p.label))
            .collect();
        t += &format!("\nequilibrium {}: {}\n", k + 1, at.join(", "));
        for p in q.position.iter().filter(|p| {
            p.cos.is_some() && !["0", "pi", "pi/2", "-pi/2"].contains(&p.label.as_str())
        }) {
            t += &format!(
                "  cos({0}) = {1}, sin({0}) = {2}\n",
                p.coordinate,
                p.cos.as_deref().unwrap_or(""),
                p.sin.as_deref().unwrap_or("")
            );
        }
        for c in &q.exists_where_nonnegative {
            t += &format!("  exists where {c} >= 0\n");
        }
        for (name, m) in [
            ("M", &q.mass),
            ("C", &q.damping),
            ("G", &q.gyroscopic),
            ("K", &q.stiffness),
            ("N", &q.circulatory),
        ] {
            if name != "M" && name != "K" && m.iter().flatten().all(|x| x == "0") {
                continue;
            }
            let rows: Vec<String> = m.iter().map(|r| format!("[{}]", r.join(", "))).collect();
            t += &format!("  {name} = [{}]\n", rows.join(", "));
        }
        let what = match q.kind.as_str() {
            "frequency_squared" => format!("det(K - {} M)", q.variable),
            _ => format!("det(M {0}^2 + (C + G) {0} + K + N)", q.variable),
        };
        t += &format!("  {what} = {}\n", q.characteristic);
        t += &format!("  factors: {}\n", q.factors.join("; "));
        if q.shape_of_root.len() > 1 {
            t += &format!(
                "  shape({}) = ({})\n",
                q.variable,
                q.shape_of_root.join(", ")
            );
        }
        for (i, m) in q.modes.iter().enumerate() {
            let num = m.value.map(|v| format!(" = {v:.12}")).unwrap_or_default();
            t += &format!("  mode {}: {} = {}{num}", i + 1, q.variable, m.root);
            if let Some(w) = m.frequency {
                t += &format!(", omega = {w:.12}");
            }
            t += "\n";
            if m.shape.len() > 1 {
                t += &format!("    shape ({})", m.shape.join(", "));
                if let Some(v) = &m.shape_values {
                    let v: Vec<String> = v.iter().map(|x| format!("{x:.12}")).collect();
                    t += &format!(" = ({})", v.join(", "));
                }
                t += "\n";
            }
        }
        if let Some(h) = &q.hopf {
            let at = match (&h.solved_for, &h.solved_value) {
                (Some(p), Some(v)) => format!(" ({p} = {v})"),
                _ => String::new(),
            };
            let value = match (h.lyapunov_value, &h.criticality) {
                (Some(l), Some(c)) => format!(" = {l:.12}, {c}"),
                _ => String::new(),
            };
            t += &format!(
                "  Hopf point where D/M = {} = 0{at}: omega^2 = {}, dr/dt = ({}) r^3, l1 = {}{value}\n",
                h.damping, h.frequency_squared, h.coefficient, h.lyapunov
            );
        }
        if let (Some(s), Some(r)) = (&q.stability, &q.stability_reason) {
            t += &format!("  {s}: {r}\n");
        } else if q.kind == "frequency_squared" {
            t += &format!(
                "  stable where every {} > 0 (K positive definite: Lagrange-Dirichlet), unstable where one is < 0 (give every parameter with --set for the verdict)\n",
                q.variable
            );
        }
    }
    for a in &doc.absent {
        t += &format!("\nabsent at these values: {a}\n");
    }
    t
}

/// The LaTeX document: each equilibrium's matrices, characteristic
/// polynomial and roots.
pub fn latex(command: &str, e: &Equilibria) -> String {
    let mut t = format!(
        "% {command}\n\\documentclass{{article}}\n\\usepackage{{amsmath}}\n\\begin{{document}}\n\\section*{{Equilibria and modes of {}}}\n",
        e.model.replace('_', "\\_")
    );
    let row = |m: &[Vec<Atom>]| {
        let rows: Vec<String> = m
            .iter()
            .map(|r| {
                r.iter()
                    .map(|x| show(x, "", Style::Latex))
                    .collect::<Vec<_>>()
                    .join(" & ")
            })
            .collect();
        format!(
            "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
            rows.join(" \\\\ ")
        )
    };
    for (k, p) in e.points.iter().enumerate() {
        let name = variable_name(e, p.spectrum.kind);
        let v = crate::symbolic::latex_name(&name);
        let at: Vec<String> = e
            .coordinates
            .iter()
            .zip(&p.labels)
            .map(|(q, l)| {
                format!(
                    "{} = \\text{{{}}}",
                    crate::symbolic::latex_name(q),
                    l.replace('_', "\\_")
                )
            })
            .collect();
        t += &format!(
            "\\subsection*{{Equilibrium {}: ${}$}}\n",
            k + 1,
            at.join(",\\ ")
        );
        t += &format!(
            "\\[ M = {},\\quad K = {} \\]\n",
            row(&p.linear.mass),
            row(&p.linear.stiffness)
        );
        // damping, gyroscopic and circulatory matrices where they are not zero
        let others: Vec<String> = [
            ("C", &p.linear.damping),
            ("G", &p.linear.gyroscopic),
            ("N", &p.linear.circulatory),
        ]
        .iter()
        .filter(|(_, m)| m.iter().flatten().any(|x| !x.is_zero()))
        .map(|(name, m)| format!("{name} = {}", row(m)))
        .collect();
        if !others.is_empty() {
            t += &format!("\\[ {} \\]\n", others.join(",\\quad "));
        }
        let lat = |a: &Atom| show(a, &name, Style::Latex);
        t += &format!("\\[ P({v}) = {} \\]\n", lat(&p.spectrum.polynomial));
        for (i, m) in p.spectrum.modes.iter().enumerate() {
            t += &format!("\\[ {v}_{{{}}} = {} \\]\n", i + 1, lat(&m.root));
        }
        if let Some(h) = &p.hopf {
            let plain = |a: &Atom| show(a, "", Style::Latex);
            let at = match &h.solved {
                Some((q, x)) => format!(" (${} = {}$)", crate::symbolic::latex_name(q), plain(x)),
                None => String::new(),
            };
            t += &format!(
                "Hopf point where $D/M = {} = 0${at}:\n\\[ \\omega^2 = {},\\quad \\dot r = \\left({}\\right) r^3,\\quad \\ell_1 = {} \\]\n",
                plain(&h.damping),
                plain(&h.frequency_squared),
                plain(&h.coefficient),
                plain(&h.lyapunov)
            );
        }
    }
    t + "\\end{document}\n"
}

/// The figure of `--plot`: one panel per drawn mode, a row per equilibrium.
#[cfg(feature = "figures")]
pub fn figure(
    e: &Equilibria,
    drawings: &[crate::linear::drawing::ModeDrawing],
) -> crate::report::figures::ModeFigure {
    use crate::report::figures::{ModeFigure, ModePanel};
    let panels = drawings
        .iter()
        .map(|d| {
            let at = crate::linear::pairs(&e.coordinates, &e.points[d.equilibrium].labels);
            let what = match d.squared > 0.0 {
                true => format!("ω = {:.4}", d.squared.sqrt()),
                false => format!("ω² = {:.4}, divergent", d.squared),
            };
            ModePanel {
                caption: format!("{at} · mode {}: {what}", d.mode + 1),
                rest: d.rest.clone(),
                displaced: [d.plus.clone(), d.minus.clone()],
            }
        })
        .collect();
    let columns = drawings.iter().map(|d| d.mode + 1).max().unwrap_or(1);
    ModeFigure {
        title: format!(
            "{}: mode shapes (black at rest; blue, red displaced along the mode)",
            e.model
        ),
        panels,
        columns,
    }
}
