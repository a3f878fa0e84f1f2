//! The formulas of a derivation and of a solution one by one, each printed
//! twice: in model-file syntax (it parses back, by [`crate::expr::parse`],
//! to the same value) and in LaTeX. What a host that shows formulas one at a
//! time (a notebook) needs; the documents print them in context.

use super::printers;
use crate::derive::Derivation;
use crate::solve::PeriodicSolution;
use crate::solve::lindstedt::FreeOscillation;
use crate::symbolic::{Printer, Style};
use serde::Serialize;
use symbolica::atom::Atom;

/// One formula, printed twice.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Printed {
    /// Model-file syntax.
    pub text: String,
    /// LaTeX math (no delimiters).
    pub latex: String,
}

impl Printed {
    fn of(p: &Printer, a: &Atom) -> Printed {
        Printed {
            text: p.print(a, Style::Plain),
            latex: p.print(a, Style::Latex),
        }
    }
}

/// The formulas of a [`Derivation`].
#[derive(Clone, Debug, Serialize)]
pub struct DerivationFormulas {
    /// The physical time t.
    pub time: String,
    /// The physical coordinates q (their velocities print as `q_t`, their
    /// accelerations as `q_tt`).
    pub coordinates: Vec<String>,
    /// T.
    pub kinetic: Printed,
    /// V.
    pub potential: Printed,
    /// L = T − V.
    pub lagrangian: Printed,
    /// Eᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ + ∂R/∂q̇ᵢ − Qᵢ, one per physical
    /// coordinate: the equations of motion are Eᵢ = 0.
    pub equations: Vec<Printed>,
    /// The scaled time τ.
    pub scaled_time: String,
    /// The scaled coordinates.
    pub scaled_coordinates: Vec<String>,
    /// q''ᵢ of the scaled equations, exactly.
    pub accelerations: Vec<Printed>,
    /// q''ᵢ = Σₖ μ⁻ᵏ aᵢₖ: (k, aᵢₖ) per scaled coordinate (empty without a
    /// scaling).
    pub series: Vec<Vec<(i64, Printed)>>,
}

/// The formulas of `d`.
pub fn derivation(d: &Derivation) -> DerivationFormulas {
    let (pp, sp) = printers(d);
    let s = &d.scaled;
    DerivationFormulas {
        time: d.equations.time.clone(),
        coordinates: d.equations.coordinates.clone(),
        kinetic: Printed::of(&pp, &d.lagrangian.kinetic),
        potential: Printed::of(&pp, &d.lagrangian.potential),
        lagrangian: Printed::of(&pp, &d.lagrangian.lagrangian),
        equations: d
            .equations
            .residuals
            .iter()
            .map(|e| Printed::of(&pp, e))
            .collect(),
        scaled_time: s.time.clone(),
        scaled_coordinates: s.coordinates.clone(),
        accelerations: s
            .accelerations
            .iter()
            .map(|a| Printed::of(&sp, a))
            .collect(),
        series: (0..s.coordinates.len())
            .map(|i| match d.model.scaling.physical {
                true => Vec::new(),
                false => d.series.series[i]
                    .iter()
                    .map(|(k, c)| (*k, Printed::of(&sp, c)))
                    .collect(),
            })
            .collect(),
    }
}

/// The formulas of a [`PeriodicSolution`] (or of a free oscillation's).
#[derive(Clone, Debug, Serialize)]
pub struct SolutionFormulas {
    /// The solution's time (τ, or the strained time θ of a free oscillation).
    pub time: String,
    /// The large parameter μ.
    pub large_parameter: String,
    /// The coordinates.
    pub coordinates: Vec<String>,
    /// `orders[i][k]` = qᵢₖ.
    pub orders: Vec<Vec<Printed>>,
    /// ω = Σₖ μ⁻ᵏ ωₖ: the ωₖ of a free oscillation (empty for a forced one).
    pub frequency: Vec<Printed>,
    /// Every resonant denominator: (harmonic n, the first order it enters, Dₙ
    /// factored).
    pub resonances: Vec<(u32, i64, Printed)>,
}

/// The formulas of `sol`.
pub fn solution(sol: &PeriodicSolution) -> SolutionFormulas {
    let p = super::solution::printer(sol);
    let term = |t: &crate::solve::fourier::Trig| Printed {
        text: super::solution::trig_text(t, sol, &p, Style::Plain),
        latex: super::solution::trig_text(t, sol, &p, Style::Latex),
    };
    SolutionFormulas {
        time: sol.time.clone(),
        large_parameter: sol.large_parameter.clone(),
        coordinates: sol.coordinates.clone(),
        orders: sol
            .orders
            .iter()
            .map(|o| o.iter().map(term).collect())
            .collect(),
        frequency: Vec::new(),
        resonances: sol
            .resonances
            .iter()
            .map(|r| (r.harmonic, r.order, Printed::of(&p, &r.factored)))
            .collect(),
    }
}

/// The formulas of a free oscillation: its orders in the strained time and
/// its frequency's.
pub fn free_oscillation(sol: &FreeOscillation) -> SolutionFormulas {
    let periodic = super::lindstedt::as_periodic(sol);
    let p = super::solution::printer(&periodic);
    SolutionFormulas {
        frequency: sol.frequency.iter().map(|w| Printed::of(&p, w)).collect(),
        ..solution(&periodic)
    }
}

/// The formulas of a coupled slow flow ([`crate::solve::scales::CoupledFlow`]).
#[derive(Clone, Debug, Serialize)]
pub struct CoupledFormulas {
    /// The slow time.
    pub slow_time: String,
    /// Per mode, (Xᵢ, Yᵢ) and (dXᵢ/dT, dYᵢ/dT).
    pub cartesian: Vec<([String; 2], [Printed; 2])>,
    /// Per mode, (aᵢ, βᵢ) and (daᵢ/dT, aᵢ dβᵢ/dT).
    pub polar: Vec<([String; 2], [Printed; 2])>,
    /// Each coordinate from the modal amplitudes and phases.
    pub reconstitution: Vec<(String, Printed)>,
    /// The quadratic integrals.
    pub invariants: Vec<Printed>,
}

/// The formulas of a coupled slow flow, one by one.
pub fn coupled(s: &crate::solve::scales::CoupledFlow) -> CoupledFormulas {
    let p = super::coupled::printer(s);
    let pair = |names: &[[String; 2]], f: &[[Atom; 2]]| {
        names
            .iter()
            .zip(f)
            .map(|(n, f)| (n.clone(), f.each_ref().map(|a| Printed::of(&p, a))))
            .collect()
    };
    CoupledFormulas {
        slow_time: s.slow_time.clone(),
        cartesian: pair(&s.cartesian, &s.cartesian_flow),
        polar: pair(&s.polar, &s.polar_flow),
        reconstitution: s
            .coordinates
            .iter()
            .zip(&s.reconstitution)
            .map(|(q, r)| (q.clone(), Printed::of(&p, r)))
            .collect(),
        invariants: s.invariants.iter().map(|a| Printed::of(&p, a)).collect(),
    }
}
