//! The orbit problem of a model as data: what [`OrbitProblem::new`] computes
//! with Symbolica (the right-hand side and the series start in the portable
//! form, the forcing period), written as JSON and read back, so that a
//! process without Symbolica (a shard of a chart, on any machine) builds the
//! same problem with [`OrbitProblem::from_portable`].

use super::AnalysisError;
use super::orbit::{OrbitProblem, closed_form};
use crate::compile::native::Compiled;
use crate::compile::portable::PortableModel;
use crate::derive::{Derivation, Forcing};
use serde::{Deserialize, Serialize};

/// The series start of a problem in portable form.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PortableSeries {
    /// The closed form `pendula solve` gives (its `solution`).
    Closed(PortableModel),
    /// The O(1) equations, whose periodic orbit (shot from rest) is the start.
    Leading(PortableModel),
}

/// The forcing period of the equations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PortableForcing {
    /// A number.
    Period(f64),
    /// 2π over this frequency, an expression of the parameters.
    Rate(String),
    /// None that pendula can find: the period must be given.
    None,
}

/// A resonant denominator of the series start: where it vanishes the closed
/// form has a pole (`pendula solve` refuses those values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Denominator {
    /// Dₙ, an expression of the parameters (as `pendula solve` prints it).
    pub denominator: String,
    /// The harmonic n.
    pub harmonic: u32,
    /// The first order at which it divides a coefficient.
    pub order: i64,
}

/// A model's orbit problem as data (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PortableProblem {
    /// The model's name.
    pub model: String,
    /// The variant.
    pub variant: String,
    /// FNV-1a hash of the model file (hex): which generated module fits.
    pub model_hash: String,
    /// The time symbol.
    pub time: String,
    /// State names: coordinates, then velocities.
    pub state: Vec<String>,
    /// Parameter names, in the order systems take them.
    pub params: Vec<String>,
    /// The exact right-hand side (absent when this pendula holds the
    /// model's generated module, which is then used).
    pub rhs: Option<PortableModel>,
    /// The series start (absent when the generated module has the closed
    /// form, or for physical variables).
    pub series: Option<PortableSeries>,
    /// The forcing period.
    pub forcing: PortableForcing,
    /// The resonant denominators of the closed-form series (none where it
    /// does not solve in closed form).
    pub resonances: Vec<Denominator>,
}

impl PortableProblem {
    /// The problem of a derivation's exact equations (Symbolica, one thread).
    pub fn of(d: &Derivation) -> Result<PortableProblem, AnalysisError> {
        let hash = crate::compile::native::source_hash(&d.model.source);
        let native =
            crate::compile::native::find(&d.model, &d.variant).filter(|c| c.rhs_order.is_none());
        let rhs = match native {
            Some(_) => None,
            None => Some(PortableModel::new(d, None, None)),
        };
        let closed = match d.model.scaling.physical {
            true => None,
            false => closed_form(d),
        };
        let series = match native.and_then(|c| c.solution) {
            Some(_) => None,
            None if d.model.scaling.physical => None,
            None => Some(match &closed {
                Some(sol) => PortableSeries::Closed(PortableModel::new(d, None, Some(sol))),
                None => PortableSeries::Leading(PortableModel::new(d, Some(0), None)),
            }),
        };
        let resonances = closed.map_or(Vec::new(), |sol| denominators(&sol));
        let forcing = match d.forcing() {
            Forcing::Periodic(p) => PortableForcing::Period(p),
            _ => match d.forcing_rate() {
                Some(rate) => PortableForcing::Rate(
                    crate::symbolic::Printer::default().print(&rate, crate::symbolic::Style::Plain),
                ),
                None => PortableForcing::None,
            },
        };
        let f = crate::compile::evaluate::first_order(d, None);
        Ok(PortableProblem {
            model: d.model.name.clone(),
            variant: d.variant.clone(),
            model_hash: format!("{hash:016x}"),
            time: f.time,
            state: f.state,
            params: f.params,
            rhs,
            series,
            forcing,
            resonances,
        })
    }

    /// The generated module this binary holds for the model file the
    /// problem was made from (exact right-hand side), if any.
    pub fn native(&self) -> Option<&'static Compiled> {
        let hash = u64::from_str_radix(&self.model_hash, 16).ok()?;
        crate::compile::native::find_by(&self.model, &self.variant, hash)
            .filter(|c| c.rhs_order.is_none())
    }

    /// Build the problem (no Symbolica).
    pub fn problem(&self) -> Result<OrbitProblem, AnalysisError> {
        OrbitProblem::from_portable(self)
    }
}

/// The resonant denominators of a solution, in its order, printed plain
/// (model-file syntax).
fn denominators(sol: &crate::solve::PeriodicSolution) -> Vec<Denominator> {
    let printer = crate::symbolic::Printer {
        descending: true,
        ..crate::symbolic::Printer::new(sol.parameters.iter().cloned())
    };
    let mut out: Vec<Denominator> = Vec::new();
    for r in &sol.resonances {
        let text = printer.print(&r.denominator, crate::symbolic::Style::Plain);
        out.push(Denominator {
            denominator: text,
            harmonic: r.harmonic,
            order: r.order,
        });
    }
    out
}
