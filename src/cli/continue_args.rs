//! The options of `pendula continue` (one branch, its family and start,
//! the switch to another, or a curve of bifurcations in two parameters),
//! and where a document and its figure go, as `chart`, `merge` and
//! `response` share it.

use super::values::{Assignments, parse_range, parse_set};
use clap::ValueEnum;
use std::path::PathBuf;

/// Formats of `chart`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ChartFormat {
    /// JSON: a header, then the chart's cells (chart, merge), the branches (continue) or the response's pieces (response); schemas in schemas/.
    Json,
    /// CSV: one row per cell (chart, merge) or per point (continue, response).
    Csv,
}

/// Where a chart goes: its format, file and figure (`chart` and `merge`).
#[derive(clap::Args, Debug)]
pub struct ChartOutput {
    /// Output format.
    #[arg(long, value_enum, default_value_t = ChartFormat::Json)]
    pub format: ChartFormat,
    /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the figure to FILE.png or FILE.svg: the chart (chart, merge), the branches (continue) or the response curve (response).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The bifurcations `continue --curve` follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CurveKind {
    /// Folds (a multiplier +1; of rest, its branch points).
    #[value(name = "fold")]
    Fold,
    /// Period doublings (a multiplier -1).
    #[value(name = "PD")]
    Doubling,
    /// Neimark-Sacker points (a complex pair on the unit circle).
    #[value(name = "NS")]
    Torus,
}

/// Where `continue --switch` leaves the branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SwitchAt {
    /// At the first period doubling: the period-2 branch.
    #[value(name = "PD")]
    PeriodDoubling,
    /// At the first branch point: the branch crossing there.
    #[value(name = "BP")]
    BranchPoint,
    /// At the first Hopf point of a branch of equilibria: the limit cycles
    /// born there.
    #[value(name = "Hopf")]
    Hopf,
}

/// The options of `pendula continue`.
#[derive(clap::Args, Debug)]
pub struct ContinueArgs {
    /// The model file (TOML, at any path).
    pub model: PathBuf,
    /// The parameter varied and its range, NAME=FROM:TO (a coordinate's name for a conservative family's backbone, e.g. q=0.05:3); with --curve given twice, A=FROM:TO then B=FROM:TO.
    #[arg(long, value_parser = parse_range, allow_hyphen_values = true, required = true)]
    pub vary: Vec<(String, f64, f64)>,
    /// Every other parameter's value, NAME=VALUE,...
    #[arg(long, value_parser = parse_set)]
    pub set: Option<Assignments>,
    /// Variant of the model (default: the base variant).
    #[arg(long)]
    pub variant: Option<String>,
    /// Follow a curve of bifurcations in two parameters (the two --vary, A then B): `fold`, `PD` (period doubling) or `NS` (Neimark-Sacker), from the points of that kind on the branch in A at B = its FROM (of rest, a parametric model's trivial orbit: the zeros of the condition along A), B from FROM toward TO, A free within its interval; codimension-two points located on it.
    #[arg(long, value_enum, conflicts_with_all = ["equilibria", "switch", "amplitude", "energy"])]
    pub curve: Option<CurveKind>,
    /// With --curve: which points of its kind the curves start from, K[,K...] counted from 1 along A (default 1).
    #[arg(long, requires = "curve")]
    pub from: Option<String>,
    /// With --curve and --plot: draw the curves over this chart (a `chart --format json` document over the same two parameters).
    #[arg(long, requires_all = ["curve", "plot"])]
    pub over: Option<PathBuf>,
    /// Where Newton starts at FROM: `series` (default), `zero`, or a state a,b,... of numbers or expressions of the parameters (with --equilibria: rest at the origin by default, the velocities ignored).
    #[arg(long, allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Follow equilibria instead of periodic orbits: the eigenvalues at each, folds, branch points and Hopf points located (at a Hopf point the first Lyapunov coefficient), `--switch BP` onto the branch crossing at the first branch point, `--switch Hopf` onto the limit cycles born at the first Hopf point.
    #[arg(long, conflicts_with_all = ["amplitude", "energy", "period", "segments", "rtol"])]
    pub equilibria: bool,
    /// A conservative autonomous model: follow the members at the turning point NAME=A (NAME a coordinate) as the parameter varies.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "energy")]
    pub amplitude: Option<String>,
    /// A conservative autonomous model: follow the members of energy E (E = 0 at rest, normalised as `stability --energy`) as the parameter varies.
    #[arg(long, allow_negative_numbers = true)]
    pub energy: Option<f64>,
    /// Forced models: the period, an expression of the parameters (default: the forcing period); autonomous ones: a guess of the first orbit's period.
    #[arg(long, allow_hyphen_values = true)]
    pub period: Option<String>,
    /// Most points on a branch.
    #[arg(long, default_value_t = 400)]
    pub max_points: usize,
    /// The first step in arclength, in the units of (state at time 0, period, parameter); steps stay within H/1e4 and 4 H (default H = |TO - FROM|/50, with steps up to 4 H over the first tangent's parameter component, at most 40 H, on a branch steep in the state).
    #[arg(long, allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Switch branches and follow the new one too: `PD` (the default) at the first period doubling found, to the period-2 branch; `BP` at the first branch point, to the branch crossing there; with --equilibria, `Hopf` at the first Hopf point, to the limit cycles born there.
    #[arg(long, value_enum, num_args = 0..=1, default_missing_value = "PD")]
    pub switch: Option<SwitchAt>,
    /// Shoot each orbit on K equal segments of its period (multiple shooting, for strongly unstable orbits; the period an unknown of autonomous ones; default 1, single shooting).
    #[arg(long, default_value_t = 1)]
    pub segments: usize,
    /// The shooting integration's relative tolerance (default 1e-12; Newton stops at 10 rtol).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Where the branch goes.
    #[command(flatten)]
    pub output: ChartOutput,
}
