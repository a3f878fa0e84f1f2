//! Why a question asked of the numbers could not be answered: one enum with
//! a variant per failure, and typed parts for the period, the start, the
//! energy, the response and a portable description. `Display` gives the
//! wording the command line prints.

/// Why an orbit or a chart could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The portable form could not be compiled.
    #[error(transparent)]
    Tape(#[from] crate::compile::tape::TapeError),
    /// A parameter has no value, or one is not finite.
    #[error(transparent)]
    Evaluate(#[from] crate::compile::evaluate::EvaluateError),
    /// The period could not be found or evaluated.
    #[error(transparent)]
    Period(#[from] PeriodError),
    /// A given initial state has the wrong length.
    #[error("an initial state needs {expected} values (the state is {state}), got {given}")]
    InitialLength {
        /// The state's length.
        expected: usize,
        /// Its names.
        state: String,
        /// How many were given.
        given: usize,
    },
    /// A closed-form response could not be traced.
    #[error("the closed-form response: {0}")]
    Response(#[from] ResponseError),
    /// The initial state could not be formed.
    #[error("the initial state {0}")]
    Start(#[from] StartError),
    /// Shooting found no orbit.
    #[error(transparent)]
    Numeric(#[from] crate::numeric::NumericError),
    /// A portable problem lacks what this binary needs.
    #[error(transparent)]
    Incomplete(#[from] IncompleteError),
    /// The energy of a model could not be formed or evaluated.
    #[error(transparent)]
    Energy(#[from] EnergyError),
    /// A request's field is out of range.
    #[error("{field}: {why}")]
    Invalid {
        /// The field, as the request names it.
        field: &'static str,
        /// What is wrong with it.
        why: String,
    },
    /// The closed-form series the start comes from is resonant here.
    #[error(transparent)]
    Resonant(Box<crate::solve::PerturbationError>),
    /// The request picks no orbit of the model.
    #[error(transparent)]
    Pick(#[from] super::PickError),
    /// A branch is switched to at a period doubling of a branch that is not
    /// forced.
    #[error("a period doubling is switched at on a forced branch only")]
    SwitchNotForced,
    /// Equilibria asked of a model whose equations depend on time (located
    /// at the forcing).
    #[error(transparent)]
    TimeDependent(crate::model::ModelError),
    /// Newton found no equilibrium near the start.
    #[error("no equilibrium found near the start at {vary} = {value}: {why}")]
    NoEquilibrium {
        /// The parameter varied.
        vary: String,
        /// Its value at the start.
        value: f64,
        /// Newton's failure.
        why: String,
    },
    /// A Hopf point whose first Lyapunov coefficient (or the pair's speed
    /// across the axis) is zero: no cycle amplitude to first order.
    #[error(
        "the Hopf point at {value} is degenerate (l1 = {lyapunov:e}, or the pair does not cross the axis at a rate): its cycles' amplitude is not predicted to first order; continue them from a cycle given by --initial"
    )]
    DegenerateHopf {
        /// The parameter's value there.
        value: f64,
        /// l₁.
        lyapunov: f64,
    },
    /// A curve's start is not where the request puts it: no point of its
    /// kind there, too few, or a condition the model cannot meet.
    #[error("{why}")]
    CurveStart {
        /// The request's field at fault: `from` (no such point) or
        /// `condition` (one the model cannot meet).
        field: &'static str,
        /// Why.
        why: String,
    },
    /// Every cell of a chart failed.
    #[error("no cell of the chart has an orbit ({cells} cells failed)")]
    AllFailed {
        /// The number of cells.
        cells: usize,
    },
    /// The caller's [`Watch`](super::Watch) asked the work to stop.
    #[error("interrupted after {done} of {total} cells")]
    Interrupted {
        /// Cells computed.
        done: usize,
        /// Cells asked for.
        total: usize,
    },
}

/// Why the period of an orbit could not be had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PeriodError {
    /// The equations have no forcing period pendula can find.
    #[error(
        "the equations have no forcing period pendula can find (they do not depend on {time} periodically): give the period"
    )]
    NoForcing {
        /// The time symbol.
        time: String,
    },
    /// The period is not a positive number at these values.
    #[error("the period {expr} is {value} here, not a positive number")]
    NotPositive {
        /// The period's expression.
        expr: String,
        /// Its value.
        value: f64,
    },
    /// The period's expression cannot be evaluated.
    #[error("the period {expr}: {why}")]
    Unevaluable {
        /// The period's expression.
        expr: String,
        /// Why.
        why: crate::expr::EvalError,
    },
}

/// Why an initial state could not be formed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StartError {
    /// An entry given as an expression cannot be evaluated.
    #[error("{entry}: {why}")]
    Unevaluable {
        /// The entry.
        entry: String,
        /// Why.
        why: crate::expr::EvalError,
    },
    /// The state (a series' at time 0, say) is not finite.
    #[error("[{}] is not finite", .state.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "))]
    NotFinite {
        /// The state.
        state: Vec<f64>,
    },
    /// A component of the state at time 0 is not finite.
    #[error("at {time} = 0 is not finite: state component {index} is {value}")]
    Component {
        /// The time symbol.
        time: String,
        /// The component's index.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// Why the energy of a model could not be formed or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EnergyError {
    /// The scaling's change of variables or substitutions failed on h (the
    /// derive stage's message).
    #[error("{0}")]
    Scaling(String),
    /// The energy could not be compiled at the values.
    #[error(transparent)]
    Evaluate(#[from] crate::compile::evaluate::EvaluateError),
    /// The scaled energy depends on names that are not parameters of the
    /// scaled equations.
    #[error("the scaled energy depends on {} (not a parameter of the scaled equations)", .names.join(", "))]
    Unscaled {
        /// The names.
        names: Vec<String>,
    },
}

/// Why a slow flow's closed-form response could not be traced.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ResponseError {
    /// The slow flow has no frequency-response relation.
    #[error("the slow flow has no frequency-response relation")]
    NoRelation,
    /// R is not a polynomial in the detuning.
    #[error("R is not a polynomial in {sigma}")]
    NotPolynomial {
        /// The detuning's name.
        sigma: String,
    },
    /// The phase does not enter the slow flow.
    #[error("the phase does not enter the slow flow")]
    NoPhase,
    /// A coefficient of R is not finite at an amplitude.
    #[error("R's coefficient in the detuning is {value} at amplitude {amplitude}")]
    NotFinite {
        /// The coefficient's value.
        value: f64,
        /// The amplitude.
        amplitude: f64,
    },
    /// The fixed points reach amplitudes beyond 10⁶ over the detunings.
    #[error("fixed points with the detuning in [{}, {}] reach amplitudes beyond 1e6: the response is unbounded there", .sigmas.0, .sigmas.1)]
    Unbounded {
        /// The detunings' range.
        sigmas: (f64, f64),
    },
    /// No fixed point has the detuning in the range at the amplitudes
    /// looked at: up to `a_max`, or (`None`) 1e-6 to 1e6.
    #[error("no fixed point of the slow flow has the detuning in the range at amplitudes {}", match .a_max { Some(a) => format!("up to {a}"), None => "1e-6 to 1e6".to_string() })]
    Empty {
        /// The largest amplitude traced, if given.
        a_max: Option<f64>,
    },
    /// The backbone could not be evaluated.
    #[error("the backbone: {0}")]
    Backbone(String),
    /// An expression of the flow could not be evaluated or expanded.
    #[error("{0}")]
    Symbolic(String),
}

impl StartError {
    /// `y`, the state at time 0, finite; else the first component that is not.
    pub fn finite(time: &str, y: &[f64]) -> Result<(), StartError> {
        match y.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(StartError::Component {
                time: time.into(),
                index,
                value: y[index],
            }),
            None => Ok(()),
        }
    }
}

/// What a portable description lacks.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IncompleteError {
    /// No right-hand side, and no generated module of the model file.
    #[error(
        "the description of {model} ({variant}) holds no right-hand side, and this pendula has no generated module of that model file"
    )]
    NoRhs {
        /// The model's name.
        model: String,
        /// The variant.
        variant: String,
    },
    /// A resonant denominator does not parse.
    #[error("the resonant denominator '{denominator}' does not parse: {why}")]
    Denominator {
        /// The denominator's text.
        denominator: String,
        /// The parser's message.
        why: String,
    },
}
