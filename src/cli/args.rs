//! The command line's grammar (clap): subcommands, typed options and the value
//! parsers of `--set` and the axes, so that a malformed value is rejected
//! before any work, by the option's name.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

pub use super::values::{
    Assignments, parse_axis, parse_lindstedt, parse_parametric, parse_range, parse_set, parse_shard,
};

pub use super::continue_args::{ChartFormat, ChartOutput, ContinueArgs, CurveKind, SwitchAt};

/// `pendula`'s arguments.
#[derive(Parser, Debug)]
#[command(
    name = "pendula",
    version,
    about = "Symbolic-numeric derivations for Lagrangian mechanics",
    after_help = "What each command computes, its documents and its errors: docs/commands.md in the pendula checkout; the model-file language: derivations/README.md."
)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Formats of the derivation document.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DeriveFormat {
    /// Plain text.
    Text,
    /// LaTeX (amsmath).
    Latex,
    /// JSON (schema: schemas/derivation.schema.json).
    Json,
}

/// Formats of the solution document.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolveFormat {
    /// Plain text.
    Text,
    /// LaTeX (amsmath).
    Latex,
    /// JSON (schema: schemas/solution.schema.json).
    Json,
    /// A self-contained Rust module `solution(tau, params, out)`.
    Rust,
}

/// Formats of `modes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModesFormat {
    /// Plain text.
    Text,
    /// LaTeX (amsmath).
    Latex,
    /// JSON (schema: schemas/modes.schema.json).
    Json,
}

/// Options of `pendula modes`.
#[derive(clap::Args, Debug)]
pub struct ModesArgs {
    /// The model file (TOML, at any path).
    pub model: PathBuf,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// Linearize at this point only, every coordinate given: Q=VALUE,... (an angle as a multiple of pi/2, e.g. theta=pi, or an expression without pi); it must be an equilibrium.
    #[arg(long, value_name = "Q=VALUE,...")]
    pub at: Option<String>,
    /// Parameter values, put in exactly (as their shortest decimals): NAME=VALUE,... With every parameter given, the eigenvalues and the stability verdict.
    #[arg(long, value_parser = parse_set)]
    pub set: Option<Assignments>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ModesFormat::Text)]
    pub format: ModesFormat,
    /// Draw the mode shapes of every equilibrium (every parameter given with --set; undamped modes) to FILE (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Formats of `stability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StabilityFormat {
    /// Plain text.
    Text,
    /// JSON (schema: schemas/stability.schema.json).
    Json,
}

/// Formats of `tables`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TablesFormat {
    /// Markdown with a summary.
    Md,
    /// CSV, one row per printed row.
    Csv,
    /// JSON (schema: schemas/tables.schema.json).
    Json,
}

/// What `export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ExportTarget {
    /// A self-contained Rust module.
    Rust,
    /// A standalone LaTeX document.
    Latex,
}

/// The right-hand side an exported Rust module computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RhsKind {
    /// The exact scaled equations (a variant's own truncation still applies).
    Exact,
    /// The series of the equations through 1/mu^ORDER.
    Series,
}

/// Integrators of `simulate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Adaptive Dormand-Prince 8(5,3) with dense output.
    Dop853,
    /// Fixed-step classical Runge-Kutta (the paper's method).
    Rk4,
}

/// Formats of `simulate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SimulateFormat {
    /// `time,state...` rows.
    Csv,
    /// `{"columns": [...], "rows": [[...], ...]}`.
    Json,
}

/// Which amplitude the `--lindstedt` amplitude is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Convention {
    /// The amplitude of the first harmonic: q = A cos(theta) + no cos(theta) at orders >= 1.
    FirstHarmonic,
    /// The turning point: q(0) = A, q'(0) = 0.
    Initial,
}

impl Convention {
    /// The library's amplitude convention.
    pub fn amplitude(self) -> crate::solve::lindstedt::Amplitude {
        match self {
            Convention::FirstHarmonic => crate::solve::lindstedt::Amplitude::FirstHarmonic,
            Convention::Initial => crate::solve::lindstedt::Amplitude::Initial,
        }
    }
}

/// The subcommands.
// parsed once per process: the size of its largest variant costs nothing
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive the equations of motion and their series in 1/mu.
    Derive {
        /// The model file (TOML, at any path).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Highest order of the series in 1/mu (default 3; a model without
        /// `[scaling]` has no series: its exact equations, without --order).
        #[arg(long, allow_negative_numbers = true)]
        order: Option<i64>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = DeriveFormat::Text)]
        format: DeriveFormat,
        /// Compare every variant with the paper's printed equations (derivations/paper/).
        #[arg(long)]
        compare_paper: bool,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the model file's checks and the Euler–Lagrange check.
    #[command(
        about = "Run the model file's [[checks]] and the Euler-Lagrange check; a verdict per check"
    )]
    Check {
        /// The model file (TOML, at any path).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Solve the perturbation hierarchy for the periodic, non-resonant solution.
    Solve(SolveArgs),
    /// The equilibria of the exact equations, their linearization M q'' + (C + G) q' + (K + N) q = 0, characteristic polynomial, natural frequencies, mode shapes and stability
    Modes(ModesArgs),
    /// The periodic orbit of the exact scaled equations and its Floquet multipliers.
    Stability(StabilityArgs),
    /// A stability chart over one or two parameters: the periodic orbit and its largest Floquet modulus at every cell, on every core.
    Chart(ChartArgs),
    /// Follow a branch of periodic orbits in one parameter (pseudo-arclength), folds, period doublings, Neimark-Sacker and branch points located
    Continue(ContinueArgs),
    /// The closed-form response near a resonance (multiple scales): the slow flow's fixed points over a range of the detuning, stable and unstable told apart, with the backbone
    Response(ResponseArgs),
    /// Join the parts of a sharded chart into the chart an unsharded run writes.
    Merge {
        /// The parts (`pendula chart --plan PLAN --shard I/N --out PART`), every shard once.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Where the chart goes.
        #[command(flatten)]
        output: ChartOutput,
    },
    /// Recompute the paper's Tables 1-5 (phi_max of model 1).
    Tables {
        /// Output format.
        #[arg(long, value_enum, default_value_t = TablesFormat::Md)]
        format: TablesFormat,
        /// Directory of model files (default: derivations/ of the pendula checkout).
        #[arg(long)]
        derivations: Option<PathBuf>,
        /// The printed tables (default: data/paper_tables.csv of the checkout).
        #[arg(long)]
        data: Option<PathBuf>,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Export a model as a self-contained Rust module or a standalone LaTeX document.
    Export {
        /// The model file (TOML, at any path).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Order in 1/mu of the series and of the closed-form solution.
        #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
        order: i64,
        /// Right-hand side of the Rust module: the exact equations, or their
        /// series through --order.
        #[arg(long, value_enum, default_value_t = RhsKind::Exact)]
        rhs: RhsKind,
        /// What to write.
        #[arg(long, value_enum)]
        to: ExportTarget,
        /// Write to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Rewrite the generated Rust modules of the bundled models (src/generated/).
    Generate {
        /// Directory of model files (default: derivations/ of the pendula checkout).
        #[arg(long)]
        derivations: Option<PathBuf>,
        /// Output directory (default: src/generated/ of the checkout; created if missing).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Rewrite the JSON Schemas of pendula's documents (schemas/).
    Schemas {
        /// Output directory (default: schemas/ of the checkout; created if missing).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Integrate a model's equations of motion and write the time series.
    Simulate {
        /// The model file (TOML, at any path).
        model: PathBuf,
        /// Parameter values NAME=VALUE,...
        #[arg(long, value_parser = parse_set)]
        set: Assignments,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// The integrator: DOP853 (adaptive, dense output) or RK4 (fixed step).
        #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
        method: MethodArg,
        /// Relative tolerance of DOP853, in (0, 1).
        #[arg(long, default_value_t = 1e-10, allow_negative_numbers = true)]
        rtol: f64,
        /// RK4 steps per 2*pi of time.
        #[arg(long, default_value_t = 100)]
        steps: usize,
        /// End time in the scaled time of the model (default 20*pi).
        #[arg(long, allow_negative_numbers = true)]
        t_end: Option<f64>,
        /// Number of output intervals.
        #[arg(long, default_value_t = 1000)]
        samples: usize,
        /// Initial state: `series` (the closed-form series at t = 0 where the
        /// hierarchy solves, else zero; the default), `zero`, or a state a,b,...
        /// (coordinates, then velocities) of numbers or expressions of the parameters.
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = SimulateFormat::Csv)]
        format: SimulateFormat,
        /// Write the series to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Regenerate everything: derivations, solutions, audits, LaTeX, Tables 1-5, figures.
    Reproduce {
        /// Output directory (created if missing).
        #[arg(long, default_value = "report")]
        out: PathBuf,
        /// Directory of model files (default: derivations/ of the pendula checkout).
        #[arg(long)]
        derivations: Option<PathBuf>,
        /// The printed tables (default: data/paper_tables.csv of the checkout).
        #[arg(long)]
        data: Option<PathBuf>,
        /// Order of the series.
        #[arg(long, default_value_t = 3)]
        order: i64,
    },
}

/// The options of `pendula solve`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("amplitude").args(["lindstedt", "resonance"]).multiple(true)))]
pub struct SolveArgs {
    /// The model file (TOML, at any path).
    pub model: PathBuf,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// Highest order of the solution in 1/mu (default: the model's
    /// `[solve] order`, else 3); with --resonance, the slow flow's order in
    /// mu^-K: 1 (default) or 2.
    #[arg(long, allow_negative_numbers = true)]
    pub order: Option<i64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    pub format: SolveFormat,
    /// Compare every variant's solution with the paper's printed solution (derivations/paper/).
    #[arg(long)]
    pub compare_paper: bool,
    /// Evaluate at parameter values NAME=VALUE,... (an error at a resonance, a warning near one).
    #[arg(long, value_parser = parse_set)]
    pub set: Option<Assignments>,
    /// Solve operators with periodic coefficients (Hill equations) that vanish
    /// with the parameter NAME as series in it through NAME^ORDER.
    #[arg(long, value_parser = parse_parametric, value_name = "NAME:ORDER")]
    pub parametric: Option<(String, u32)>,
    /// The free oscillation of the scaled coordinate Q of an autonomous model
    /// by Lindstedt-Poincare, with amplitude A (a new name): the frequency
    /// omega(A) and the solution in the strained time theta = omega*tau.
    #[arg(long, value_parser = parse_lindstedt, value_name = "Q:A", conflicts_with_all = ["parametric", "compare_paper"])]
    pub lindstedt: Option<(String, String)>,
    /// The slow flow near a resonance by multiple scales: "P = P0 + SIGMA*mu^-K"
    /// detunes the scaled parameter P from its resonant value P0 by SIGMA (a new
    /// name) at order K, where damping, forcing and nonlinearity must enter too.
    /// Repeat it to detune several parameters at one order K (a coupled model's
    /// internal and external resonances); a model with several coordinates
    /// gets its O(1) modes, the resonances among them found, and the coupled
    /// slow flow in modal amplitudes and phases.
    #[arg(long, value_name = "P = P0 + SIGMA*mu^-K", conflicts_with_all = ["parametric", "compare_paper", "lindstedt"])]
    pub resonance: Vec<String>,
    /// Which amplitude A of --lindstedt is (and the backbone's a of a
    /// second-order --resonance): the first harmonic's, or the turning point q(0).
    #[arg(long, value_enum, default_value_t = Convention::FirstHarmonic, requires = "amplitude")]
    pub convention: Convention,
    /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The options of `pendula stability`.
#[derive(clap::Args, Debug)]
pub struct StabilityArgs {
    /// The model file (TOML, at any path).
    pub model: PathBuf,
    /// Parameter values NAME=VALUE,...
    #[arg(long, value_parser = parse_set)]
    pub set: Assignments,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// Period of the orbit in the scaled time, a number or an expression of
    /// the parameters (`pi` allowed; default: the forcing period of the
    /// equations; of autonomous ones, found). For a conservative
    /// autonomous model it picks the family member of that period.
    #[arg(long, allow_hyphen_values = true)]
    pub period: Option<String>,
    /// Autonomous conservative models: the family member with this
    /// turning point, NAME=A (q(0) = A, q'(0) = 0; NAME a scaled coordinate).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude: Option<String>,
    /// Autonomous conservative models: the family member of this energy,
    /// E = (h - h(rest)) / (d^2 h / dq0'^2 at rest), h the scaled energy
    /// function (zero at rest; 1/2 q0'^2 + ... for the first coordinate).
    #[arg(long, allow_negative_numbers = true)]
    pub energy: Option<f64>,
    /// Autonomous models: where Newton starts for the unknown period
    /// (default: the time the flow from the start takes to come round).
    #[arg(long, allow_negative_numbers = true)]
    pub period_guess: Option<f64>,
    /// The start of Newton: `series` (the closed form, or rest where there
    /// is none; the default), `zero`, or a state a,b,... (coordinates, then
    /// velocities) of numbers or expressions of the parameters.
    #[arg(long, allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = StabilityFormat::Text)]
    pub format: StabilityFormat,
    /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The options of `pendula chart`.
#[derive(clap::Args, Debug)]
pub struct ChartArgs {
    /// The model file (TOML, at any path); none with --plan.
    pub model: Option<PathBuf>,
    /// The horizontal parameter, NAME=FROM:TO:N (N >= 2 values).
    #[arg(long, value_parser = parse_axis, allow_hyphen_values = true)]
    pub x: Option<crate::analysis::Axis>,
    /// The vertical parameter, NAME=FROM:TO:M (omitted: a one-parameter sweep).
    #[arg(long, value_parser = parse_axis, allow_hyphen_values = true)]
    pub y: Option<crate::analysis::Axis>,
    /// Every other parameter's value, NAME=VALUE,...
    #[arg(long, value_parser = parse_set)]
    pub set: Option<Assignments>,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// The period of the orbits: an expression of the parameters (`pi` allowed, e.g. 2*pi/w); default: the forcing period.
    #[arg(long, allow_hyphen_values = true)]
    pub period: Option<String>,
    /// Where Newton starts at every cell: `series` (the closed form, default), `zero`, or a state a,b,... of numbers or expressions of the parameters (e.g. 0,1/(Omega^2-1)).
    #[arg(long, allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// The shooting integration's relative tolerance (default 1e-12; Newton stops at 10 rtol).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Leave out (class `filtered`) orbits with a state component beyond this bound, an expression of the parameters (e.g. 10*mu).
    #[arg(long, allow_hyphen_values = true)]
    pub max_state: Option<String>,
    /// Leave out (class `filtered`) orbits farther than this from their start (max norm): another orbit than the start's.
    #[arg(long, allow_negative_numbers = true)]
    pub max_shift: Option<f64>,
    /// Threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Where the chart goes.
    #[command(flatten)]
    pub output: ChartOutput,
    /// Derive once and write the chart's plan to PLAN (for --plan ... --shard I/N on any machine) instead of computing it.
    #[arg(long)]
    pub prepare: Option<PathBuf>,
    /// Compute the chart of a plan written by --prepare, without Symbolica (all of it, or one shard).
    #[arg(long)]
    pub plan: Option<PathBuf>,
    /// With --plan: compute shard I of N (rows I, I + N, ... of y values) and write a part for `pendula merge`.
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<crate::report::chart::Shard>,
}

/// The options of `pendula response`.
#[derive(clap::Args, Debug)]
pub struct ResponseArgs {
    /// The model file (TOML, at any path).
    pub model: PathBuf,
    /// The resonance, "P = P0 + SIGMA*mu^-K" as for `solve --resonance`; repeat it
    /// for a coupled flow (several coordinates or detunings), whose fixed points
    /// are all found at each sample of the detuning (homotopy continuation).
    #[arg(
        long,
        value_name = "P = P0 + SIGMA*mu^-K",
        allow_hyphen_values = true,
        required = true
    )]
    pub resonance: Vec<String>,
    /// The detuning's range, SIGMA=FROM:TO (SIGMA the name --resonance declares).
    #[arg(long, value_parser = parse_range, allow_hyphen_values = true)]
    pub vary: (String, f64, f64),
    /// The value of every parameter the slow flow has, NAME=VALUE,...
    #[arg(long, value_parser = parse_set)]
    pub set: Option<Assignments>,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// The largest amplitude traced (default: 1.1 times the largest with a fixed point in the range).
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude_max: Option<f64>,
    /// Amplitudes traced, equal steps of (0, amplitude-max]; for a coupled flow, the
    /// samples of the detuning (both ends included).
    #[arg(long, default_value_t = 1000)]
    pub points: usize,
    /// Where the response goes.
    #[command(flatten)]
    pub output: ChartOutput,
}
