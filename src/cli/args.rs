//! The command line's grammar (clap): subcommands, typed options and the value
//! parsers of `--set` and the axes, so that a malformed value is rejected
//! before any work, by the option's name.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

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
    /// JSON (schema in derivations/README.md).
    Json,
}

/// Formats of the solution document.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolveFormat {
    /// Plain text.
    Text,
    /// LaTeX (amsmath).
    Latex,
    /// JSON (schema in derivations/README.md).
    Json,
    /// A self-contained Rust module `solution(tau, params, out)`.
    Rust,
}

/// Formats of `stability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StabilityFormat {
    /// Plain text.
    Text,
    /// JSON (schema in derivations/README.md).
    Json,
}

/// Formats of `tables`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TablesFormat {
    /// Markdown with a summary.
    Md,
    /// CSV, one row per printed row.
    Csv,
    /// JSON (schema in derivations/README.md).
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

/// Formats of `chart`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ChartFormat {
    /// `{"header": {..}, "cells": [..]}`.
    Json,
    /// One row per cell.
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
    /// Draw the chart to FILE.png or FILE.svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// `I/N` with 1 ≤ I ≤ N: shard I of N (the value parser of `--shard`).
pub fn parse_shard(s: &str) -> Result<crate::report::chart::Shard, String> {
    let bad = || format!("'{s}' is not I/N (shard I of N, e.g. 2/8)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index == 0 || index > count {
        return Err(format!("'{s}': shards are numbered 1 to N"));
    }
    Ok(crate::report::chart::Shard { index, count })
}

/// Parse `NAME=FROM:TO:N` (the value parser of `--x` and `--y`).
pub fn parse_axis(s: &str) -> Result<crate::analysis::Axis, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not NAME=FROM:TO:N"))?;
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not NAME=FROM:TO:N"));
    }
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(parts[0])?, num(parts[1])?);
    let n: usize = parts[2].trim().parse().map_err(|_| {
        format!(
            "the count '{}' in '{s}' is not a whole number",
            parts[2].trim()
        )
    })?;
    if n < 2 {
        return Err(format!("'{s}': a sweep needs N >= 2 values"));
    }
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok(crate::analysis::Axis {
        name: name.trim().to_string(),
        from,
        to,
        n,
    })
}

/// `NAME=FROM:TO` with FROM ≠ TO, finite (the value parser of `--vary`).
pub fn parse_range(s: &str) -> Result<(String, f64, f64), String> {
    let bad = || format!("'{s}' is not NAME=FROM:TO");
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    let (a, b) = range.split_once(':').ok_or_else(bad)?;
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(a)?, num(b)?);
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok((name.trim().to_string(), from, to))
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

/// `NAME=VALUE,NAME=VALUE`: finite values, each name once, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignments {
    /// The values, in the order given.
    pub values: Vec<(String, f64)>,
    /// The text as given (documents quote it).
    pub text: String,
}

impl Assignments {
    /// The values, all but `skip`, as exact rationals: each f64 as its
    /// shortest decimal (`0.1` and `1e-1` both give 1/10).
    pub fn exact_values(&self, skip: &str) -> Vec<(String, symbolica::atom::Atom)> {
        self.values
            .iter()
            .filter(|(k, _)| k != skip)
            .map(|(k, v)| (k.clone(), crate::solve::hill::decimal(*v)))
            .collect()
    }
}

/// `NAME:ORDER` of `--parametric` (the value parser of clap).
pub fn parse_parametric(s: &str) -> Result<(String, u32), crate::model::ParametricError> {
    crate::solve::SolveOptions::parse_parametric(s)
}

/// `Q:A` of `--lindstedt`: two names (the value parser of clap).
pub fn parse_lindstedt(s: &str) -> Result<(String, String), String> {
    let name = |n: &str| {
        let mut c = n.chars();
        c.next().is_some_and(|f| f.is_ascii_alphabetic())
            && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
    };
    match s.split_once(':') {
        Some((q, a)) if name(q) && name(a) => Ok((q.to_string(), a.to_string())),
        _ => Err(format!(
            "'{s}' is not COORDINATE:AMPLITUDE (two names, e.g. q:A)"
        )),
    }
}

/// Which amplitude the `--lindstedt` amplitude is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Convention {
    /// The amplitude of the first harmonic: q = A cos(theta) + no cos(theta) at orders >= 1.
    FirstHarmonic,
    /// The turning point: q(0) = A, q'(0) = 0.
    Initial,
}

/// Parse the value of `--set` (the value parser of clap).
pub fn parse_set(s: &str) -> Result<Assignments, String> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for p in s.split(',') {
        if p.trim().is_empty() {
            return Err(format!("empty entry in '{s}'"));
        }
        let (k, v) = p
            .split_once('=')
            .ok_or_else(|| format!("'{p}' is not NAME=VALUE"))?;
        let k = k.trim();
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("'{}' in '{p}' is not a number", v.trim()))?;
        if !x.is_finite() {
            return Err(format!("'{p}' is not finite"));
        }
        if out.iter().any(|(n, _)| n == k) {
            return Err(format!("'{k}' is given twice"));
        }
        out.push((k.to_string(), x));
    }
    Ok(Assignments {
        values: out,
        text: s.to_string(),
    })
}

impl std::fmt::Display for Assignments {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// The subcommands.
// parsed once per process: the size of its largest variant costs nothing
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive the equations of motion and their series in 1/mu.
    Derive {
        /// Model file (derivations/*.toml).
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
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Solve the perturbation hierarchy for the periodic, non-resonant solution.
    Solve {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Highest order of the solution in 1/mu.
        #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
        order: i64,
        /// Output format.
        #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
        format: SolveFormat,
        /// Compare every variant's solution with the paper's printed solution (derivations/paper/).
        #[arg(long)]
        compare_paper: bool,
        /// Evaluate at parameter values NAME=VALUE,... (an error at a resonance, a warning near one).
        #[arg(long, value_parser = parse_set)]
        set: Option<Assignments>,
        /// Solve operators with periodic coefficients (Hill equations) that vanish
        /// with the parameter NAME as series in it through NAME^ORDER.
        #[arg(long, value_parser = parse_parametric, value_name = "NAME:ORDER")]
        parametric: Option<(String, u32)>,
        /// The free oscillation of the scaled coordinate Q of an autonomous model
        /// by Lindstedt-Poincare, with amplitude A (a new name): the frequency
        /// omega(A) and the solution in the strained time theta = omega*tau.
        #[arg(long, value_parser = parse_lindstedt, value_name = "Q:A", conflicts_with_all = ["parametric", "compare_paper"])]
        lindstedt: Option<(String, String)>,
        /// The slow flow near a resonance by multiple scales: "P = P0 + SIGMA*mu^-K"
        /// detunes the scaled parameter P from its resonant value P0 by SIGMA (a new
        /// name) at order K, where damping, forcing and nonlinearity must enter too.
        #[arg(long, value_name = "P = P0 + SIGMA*mu^-K", conflicts_with_all = ["parametric", "compare_paper", "lindstedt"])]
        resonance: Option<String>,
        /// Which amplitude A of --lindstedt is: the first harmonic's, or the turning point q(0).
        #[arg(long, value_enum, default_value_t = Convention::FirstHarmonic, requires = "lindstedt")]
        convention: Convention,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The periodic orbit of the exact scaled equations and its Floquet multipliers.
    Stability {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Parameter values NAME=VALUE,...
        #[arg(long, value_parser = parse_set)]
        set: Assignments,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Period of the orbit in the scaled time, a number or an expression of
        /// the parameters (`pi` allowed; default: the forcing period of the
        /// equations; of autonomous ones, found). For a conservative
        /// autonomous model it picks the family member of that period.
        #[arg(long, allow_hyphen_values = true)]
        period: Option<String>,
        /// Autonomous conservative models: the family member with this
        /// turning point, NAME=A (q(0) = A, q'(0) = 0; NAME a scaled coordinate).
        #[arg(long, allow_hyphen_values = true)]
        amplitude: Option<String>,
        /// Autonomous conservative models: the family member of this energy,
        /// E = (h - h(rest)) / (d^2 h / dq0'^2 at rest), h the scaled energy
        /// function (zero at rest; 1/2 q0'^2 + ... for the first coordinate).
        #[arg(long, allow_negative_numbers = true)]
        energy: Option<f64>,
        /// Autonomous models: where Newton starts for the unknown period
        /// (default: the time the flow from the start takes to come round).
        #[arg(long, allow_negative_numbers = true)]
        period_guess: Option<f64>,
        /// The start of Newton: `series` (the closed form, or rest where there
        /// is none; the default), `zero`, or a state a,b,... (coordinates, then
        /// velocities) of numbers or expressions of the parameters.
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = StabilityFormat::Text)]
        format: StabilityFormat,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// A stability chart over one or two parameters: the periodic orbit and its largest Floquet modulus at every cell, on every core.
    Chart {
        /// Model file (derivations/*.toml); none with --plan.
        model: Option<PathBuf>,
        /// The horizontal parameter, NAME=FROM:TO:N (N >= 2 values).
        #[arg(long, value_parser = parse_axis, allow_hyphen_values = true)]
        x: Option<crate::analysis::Axis>,
        /// The vertical parameter, NAME=FROM:TO:M (omitted: a one-parameter sweep).
        #[arg(long, value_parser = parse_axis, allow_hyphen_values = true)]
        y: Option<crate::analysis::Axis>,
        /// Every other parameter's value, NAME=VALUE,...
        #[arg(long, value_parser = parse_set)]
        set: Option<Assignments>,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// The period of the orbits: an expression of the parameters (`pi` allowed, e.g. 2*pi/w); default: the forcing period.
        #[arg(long, allow_hyphen_values = true)]
        period: Option<String>,
        /// Where Newton starts at every cell: `series` (the closed form, default), `zero`, or a state a,b,... of numbers or expressions of the parameters (e.g. 0,1/(Omega^2-1)).
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
        /// The shooting integration's relative tolerance (default 1e-12; Newton stops at 10 rtol).
        #[arg(long)]
        rtol: Option<f64>,
        /// Leave out (class `filtered`) orbits with a state component beyond this bound, an expression of the parameters (e.g. 10*mu).
        #[arg(long, allow_hyphen_values = true)]
        max_state: Option<String>,
        /// Leave out (class `filtered`) orbits farther than this from their start (max norm): another orbit than the start's.
        #[arg(long, allow_negative_numbers = true)]
        max_shift: Option<f64>,
        /// Threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Where the chart goes.
        #[command(flatten)]
        output: ChartOutput,
        /// Derive once and write the chart's plan to PLAN (for --plan ... --shard I/N on any machine) instead of computing it.
        #[arg(long)]
        prepare: Option<PathBuf>,
        /// Compute the chart of a plan written by --prepare, without Symbolica (all of it, or one shard).
        #[arg(long)]
        plan: Option<PathBuf>,
        /// With --plan: compute shard I of N (rows I, I + N, ... of y values) and write a part for `pendula merge`.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<crate::report::chart::Shard>,
    },
    /// Follow a branch of periodic orbits in one parameter (pseudo-arclength), folds, period doublings, Neimark-Sacker and branch points located
    Continue {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// The parameter varied and its range, NAME=FROM:TO (a coordinate's name for a conservative family's backbone, e.g. q=0.05:3).
        #[arg(long, value_parser = parse_range, allow_hyphen_values = true)]
        vary: (String, f64, f64),
        /// Every other parameter's value, NAME=VALUE,...
        #[arg(long, value_parser = parse_set)]
        set: Option<Assignments>,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Where Newton starts at FROM: `series` (default), `zero`, or a state a,b,... of numbers or expressions of the parameters.
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
        /// A conservative autonomous model: follow the members at the turning point NAME=A (NAME a coordinate) as the parameter varies.
        #[arg(long, allow_hyphen_values = true)]
        amplitude: Option<String>,
        /// Forced models: the period, an expression of the parameters (default: the forcing period); autonomous ones: a guess of the first orbit's period.
        #[arg(long, allow_hyphen_values = true)]
        period: Option<String>,
        /// Most points on a branch.
        #[arg(long, default_value_t = 400)]
        max_points: usize,
        /// The first step in arclength, in the units of (state at time 0, period, parameter); steps stay within H/1e4 and 4 H (default |TO - FROM|/50).
        #[arg(long, allow_negative_numbers = true)]
        step: Option<f64>,
        /// At the first period doubling found, switch to the period-2 branch and follow it too.
        #[arg(long)]
        switch: bool,
        /// Forced models: shoot each orbit on K equal segments of its period (multiple shooting, for strongly unstable orbits; default 1, single shooting).
        #[arg(long, default_value_t = 1)]
        segments: usize,
        /// The shooting integration's relative tolerance (default 1e-12; Newton stops at 10 rtol).
        #[arg(long)]
        rtol: Option<f64>,
        /// Where the branch goes.
        #[command(flatten)]
        output: ChartOutput,
    },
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
        /// Model file (derivations/*.toml).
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
        /// Model file (derivations/*.toml).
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
