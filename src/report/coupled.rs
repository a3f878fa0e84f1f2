//! Documents of a coupled slow flow (multiple scales, several modes): text,
//! LaTeX and JSON.

use crate::solve::scales::CoupledFlow;
use crate::solve::scales::angles::combination;
use crate::symbolic::{Printer, Style, latex_name};
use serde::Serialize;
use symbolica::atom::Atom;

/// Polynomials in the slow variables print highest degree first.
pub(crate) fn printer(s: &CoupledFlow) -> Printer {
    let names = s.cartesian.iter().chain(&s.polar).flatten().cloned();
    Printer {
        descending: true,
        ..Printer::new(names)
    }
}

/// `P = P0 + sigma*mu^-k`, each declaration.
fn declared(s: &CoupledFlow, mu: &str) -> String {
    let p = printer(s);
    s.detunings
        .iter()
        .map(|d| {
            format!(
                "{} = {} + {}*{mu}^-{}",
                d.parameter,
                p.print(&d.value, Style::Plain),
                d.detuning,
                d.order
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The resonant angles as text.
fn angles(s: &CoupledFlow) -> String {
    let betas: Vec<String> = s.polar.iter().map(|p| p[1].clone()).collect();
    s.angles
        .iter()
        .map(|h| combination(h, &betas))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The coupled slow flow as plain text.
pub fn text(s: &CoupledFlow, model: &str, variant: &str, time: &str, mu: &str) -> String {
    let p = printer(s);
    let e = |a: &Atom| p.print(a, Style::Plain);
    let k = s.order;
    let mut o = format!(
        "# {model} — variant {variant}: coupled slow flow near {} (multiple scales, first order)\n\n",
        declared(s, mu)
    );
    o += "O(1) modes (q = Phi*eta, eta_i'' + w_i^2*eta_i = 0):\n";
    for (i, w) in s.modes.frequencies.iter().enumerate() {
        let shape: Vec<String> = s
            .modes
            .shapes
            .iter()
            .map(|row| crate::expr::fmt_rational(&row[i]))
            .collect();
        o += &format!(
            "  w{} = {}: ({}) = ({})\n",
            i + 1,
            crate::expr::fmt_rational(w),
            s.coordinates.join(", "),
            shape.join(", ")
        );
    }
    let found: Vec<String> = s
        .resonances
        .iter()
        .map(|f| format!("{} ({})", f.relation, f.kind))
        .collect();
    o += &format!(
        "resonances found: {}\n",
        if found.is_empty() {
            "none".to_string()
        } else {
            found.join(", ")
        }
    );
    o += &format!(
        "the means are over {} of {time} (every w_i is p_i/{})\n\n",
        match s.periods {
            1 => "2*pi".to_string(),
            r => format!("{r}*2*pi"),
        },
        s.periods
    );
    for ((q, g), l) in s.coordinates.iter().zip(&s.forcing).zip(&s.operator) {
        o += &format!(
            "{q}'' + {} = {mu}^-{k}*g_{q} + O({mu}^-{}), g_{q} = {}\n",
            e(l),
            k + 1,
            e(g)
        );
    }
    let t = &s.slow_time;
    o += &format!(
        "slow time {t} = {mu}^-{k}*{time}; eta_i = X_i({t})*cos(w_i*{time}) + Y_i({t})*sin(w_i*{time}) = a_i({t})*cos(w_i*{time} - beta_i({t})):\n"
    );
    for (q, r) in s.coordinates.iter().zip(&s.reconstitution) {
        o += &format!("  {q} = {} + O({mu}^-{k})\n", e(r));
    }
    o += "\nCartesian:\n";
    for (c, f) in s.cartesian.iter().zip(&s.cartesian_flow) {
        o += &format!("  d{}/d{t} = {}\n", c[0], e(&f[0]));
        o += &format!("  d{}/d{t} = {}\n", c[1], e(&f[1]));
    }
    let resonant = angles(s);
    o += &format!(
        "\nPolar (resonant angles: {}):\n",
        if resonant.is_empty() {
            "none"
        } else {
            &resonant
        }
    );
    for (c, f) in s.polar.iter().zip(&s.polar_flow) {
        o += &format!("  d{}/d{t} = {}\n", c[0], e(&f[0]));
        o += &format!("  {}*d{}/d{t} = {}\n", c[0], c[1], e(&f[1]));
    }
    o += &match s.invariants.as_slice() {
        [] => "\nQuadratic integrals: none\n".to_string(),
        list => format!(
            "\nQuadratic integrals (constant along the flow): {}\n",
            list.iter().map(e).collect::<Vec<_>>().join(", ")
        ),
    };
    let vars: Vec<&String> = s.cartesian.iter().flatten().collect();
    o += &format!(
        "\nJacobian of the Cartesian flow in ({}) (a fixed point is stable where every eigenvalue has a negative real part):\n",
        vars.iter()
            .map(|v| v.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for row in &s.jacobian {
        o += &format!("  [{}]\n", row.iter().map(e).collect::<Vec<_>>().join(", "));
    }
    o += &format!(
        "\nKept: the terms of order {mu}^-{k}; {}\n",
        match s.dropped {
            Some(m) => format!("dropped: the orders above (the first terms at {mu}^-{m})"),
            None => "no terms of higher order in the series derived".to_string(),
        }
    );
    o
}

/// The coupled slow flow as a LaTeX fragment (`align*`, amsmath).
pub fn latex(s: &CoupledFlow, model: &str, variant: &str, time: &str, mu: &str) -> String {
    let p = printer(s);
    let e = |a: &Atom| p.print(a, Style::Latex);
    let (tau, t) = (latex_name(time), latex_name(&s.slow_time));
    let mut o = format!(
        "% {model} — variant {variant}: coupled slow flow near {} (multiple scales, first order; generated by pendula)\n\\begin{{align*}}\n",
        declared(s, mu)
    );
    let mut rows = Vec::new();
    for (q, r) in s.coordinates.iter().zip(&s.reconstitution) {
        rows.push(format!("{} &= {}", latex_name(q), e(r)));
    }
    let dt = |v: &str| format!("\\frac{{d{}}}{{d{t}}}", latex_name(v));
    for (c, f) in s.polar.iter().zip(&s.polar_flow) {
        rows.push(format!("{} &= {}", dt(&c[0]), e(&f[0])));
        rows.push(format!(
            "{}{} &= {}",
            latex_name(&c[0]),
            dt(&c[1]),
            e(&f[1])
        ));
    }
    o += &rows.join(" \\\\\n");
    o += "\n\\end{align*}\n";
    o += &format!("% slow time {} = {mu}^-{}*{tau}\n", s.slow_time, s.order);
    crate::symbolic::break_long_rows(&o, crate::symbolic::layout::FRAGMENT_WIDTH)
}

/// One O(1) mode.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ModeJson {
    /// ωᵢ, exact (`1/2`).
    pub frequency: String,
    /// The shape, one entry per coordinate, exact.
    pub shape: Vec<String>,
}

/// One declaration P = P₀ + σ μ⁻ᵏ.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct DetuningJson {
    /// The parameter detuned.
    pub parameter: String,
    /// P₀.
    pub value: String,
    /// σ.
    pub detuning: String,
    /// k.
    pub order: i64,
}

/// A resonance found among the frequencies.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct FoundJson {
    /// `internal`, `combination` or `external`.
    pub kind: String,
    /// The relation (`w2 = 2*w1`).
    pub relation: String,
}

/// The document of `pendula solve --resonance ... --format json` for a
/// coupled flow.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CoupledFlowJson {
    /// Model name.
    pub model: String,
    /// The variant's name.
    pub variant: String,
    /// `multiple_scales_coupled`.
    pub method: String,
    /// The coordinates.
    pub coordinates: Vec<String>,
    /// The declarations.
    pub detunings: Vec<DetuningJson>,
    /// The O(1) modes.
    pub modes: Vec<ModeJson>,
    /// The resonances found.
    pub resonances: Vec<FoundJson>,
    /// r: the means are over r periods of 2π.
    pub periods: u64,
    /// The slow time.
    pub slow_time: String,
    /// g per coordinate.
    pub forcing: Vec<String>,
    /// Per mode, (Xᵢ, Yᵢ) and their flow.
    pub cartesian: Vec<super::slow::FlowJson>,
    /// Per mode, (aᵢ, βᵢ) and (daᵢ/dT, aᵢ dβᵢ/dT).
    pub polar: Vec<super::slow::FlowJson>,
    /// The resonant angles (`2*beta1 - beta2`).
    pub angles: Vec<String>,
    /// ∂(dX₁, dY₁, …)/∂(X₁, Y₁, …), rows.
    pub jacobian: Vec<Vec<String>>,
    /// Each coordinate from the modal amplitudes and phases.
    pub reconstitution: Vec<String>,
    /// Quadratic integrals of the flow.
    pub invariants: Vec<String>,
}

/// The coupled slow flow as JSON (the schema is [`CoupledFlowJson`]).
pub fn json(s: &CoupledFlow, model: &str, variant: &str) -> CoupledFlowJson {
    let p = printer(s);
    let e = |a: &Atom| p.print(a, Style::Plain);
    let flows = |names: &[[String; 2]], f: &[[Atom; 2]]| {
        names
            .iter()
            .zip(f)
            .map(|(n, f)| super::slow::FlowJson {
                variables: n.clone(),
                flow: f.each_ref().map(e),
            })
            .collect()
    };
    let betas: Vec<String> = s.polar.iter().map(|p| p[1].clone()).collect();
    CoupledFlowJson {
        model: model.into(),
        variant: variant.into(),
        method: "multiple_scales_coupled".into(),
        coordinates: s.coordinates.clone(),
        detunings: s
            .detunings
            .iter()
            .map(|d| DetuningJson {
                parameter: d.parameter.clone(),
                value: e(&d.value),
                detuning: d.detuning.clone(),
                order: d.order,
            })
            .collect(),
        modes: (0..s.modes.frequencies.len())
            .map(|i| ModeJson {
                frequency: crate::expr::fmt_rational(&s.modes.frequencies[i]),
                shape: s
                    .modes
                    .shapes
                    .iter()
                    .map(|row| crate::expr::fmt_rational(&row[i]))
                    .collect(),
            })
            .collect(),
        resonances: s
            .resonances
            .iter()
            .map(|f| FoundJson {
                kind: f.kind.into(),
                relation: f.relation.clone(),
            })
            .collect(),
        periods: s.periods,
        slow_time: s.slow_time.clone(),
        forcing: s.forcing.iter().map(e).collect(),
        cartesian: flows(&s.cartesian, &s.cartesian_flow),
        polar: flows(&s.polar, &s.polar_flow),
        angles: s.angles.iter().map(|h| combination(h, &betas)).collect(),
        jacobian: s
            .jacobian
            .iter()
            .map(|r| r.iter().map(e).collect())
            .collect(),
        reconstitution: s.reconstitution.iter().map(e).collect(),
        invariants: s.invariants.iter().map(e).collect(),
    }
}
