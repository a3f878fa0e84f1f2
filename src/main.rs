//! The `pendula` command line.

use clap::{Parser, Subcommand, ValueEnum};
use pendula::cli;
use pendula::report::Format;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "pendula",
    version,
    about = "Symbolic-numeric derivations for Lagrangian mechanics"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Fmt {
    Text,
    Latex,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum SolveFmt {
    Text,
    Latex,
    Json,
    Rust,
}

#[derive(Subcommand)]
enum Command {
    /// Derive the equations of motion and their series in 1/mu.
    Derive {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Highest order of the series in 1/mu.
        #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
        order: i64,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Fmt::Text)]
        format: Fmt,
        /// Compare every variant with the paper's printed equations (derivations/paper/).
        #[arg(long)]
        compare_paper: bool,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the model file's [[checks]] and the Euler-Lagrange check; a verdict per check.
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
        #[arg(long, value_enum, default_value_t = SolveFmt::Text)]
        format: SolveFmt,
        /// Compare every variant's solution with the paper's printed solution (derivations/paper/).
        #[arg(long)]
        compare_paper: bool,
        /// Evaluate at parameter values NAME=VALUE,... (an error at a resonance, a warning near one).
        #[arg(long)]
        set: Option<String>,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The periodic orbit of the exact scaled equations and its Floquet multipliers.
    Stability {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Parameter values NAME=VALUE,...
        #[arg(long)]
        set: String,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Output format.
        #[arg(long, value_parser = ["text", "json"], default_value = "text")]
        format: String,
        /// Write the document to FILE (atomically) instead of standard output (missing folders are created).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Recompute the paper's Tables 1-5 (phi_max of model 1).
    Tables {
        /// Output format.
        #[arg(long, value_parser = ["md", "csv", "json"], default_value = "md")]
        format: String,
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
        /// Series order: of the right-hand side (Rust; default: exact, or the variant's
        /// truncation) and of the solution (default 3).
        #[arg(long)]
        order: Option<i64>,
        /// What to write.
        #[arg(long, value_parser = ["rust", "latex"])]
        to: String,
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
    /// Integrate a model's equations of motion and write the time series (CSV).
    Simulate {
        /// Model file (derivations/*.toml).
        model: PathBuf,
        /// Parameter values NAME=VALUE,...
        #[arg(long)]
        set: String,
        /// Variant of the model (default: the base variant).
        #[arg(long)]
        variant: Option<String>,
        /// Integrator.
        #[arg(long, value_parser = ["dop853", "rk4"], default_value = "dop853")]
        method: String,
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
        /// Initial state (coordinates, then velocities); default: the closed-form
        /// series at t = 0 where the hierarchy solves, else zero.
        #[arg(long, allow_hyphen_values = true)]
        initial: Option<String>,
        /// Write the CSV to FILE (atomically) instead of standard output (missing folders are created).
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

fn fmt(f: Fmt) -> Format {
    match f {
        Fmt::Text => Format::Text,
        Fmt::Latex => Format::Latex,
        Fmt::Json => Format::Json,
    }
}

fn main() {
    let args = Args::parse();
    let result = match args.command {
        Command::Derive {
            model,
            variant,
            order,
            format,
            compare_paper,
            out,
        } => cli::run_derive(
            &model,
            variant.as_deref(),
            order,
            fmt(format),
            compare_paper,
            out.as_deref(),
        ),
        Command::Check {
            model,
            variant,
            out,
        } => cli::run_check(&model, variant.as_deref(), out.as_deref()),
        Command::Solve {
            model,
            variant,
            order,
            format,
            compare_paper,
            set,
            out,
        } => {
            let f = match format {
                SolveFmt::Text => Some(Format::Text),
                SolveFmt::Latex => Some(Format::Latex),
                SolveFmt::Json => Some(Format::Json),
                SolveFmt::Rust => None,
            };
            cli::run_solve(
                &model,
                variant.as_deref(),
                order,
                f,
                compare_paper,
                set.as_deref(),
                out.as_deref(),
            )
        }
        Command::Stability {
            model,
            set,
            variant,
            format,
            out,
        } => cli::run_stability(
            &model,
            variant.as_deref(),
            &set,
            format == "json",
            out.as_deref(),
        ),
        Command::Tables {
            format,
            derivations,
            data,
            out,
        } => cli::run_tables(
            derivations.as_deref(),
            data.as_deref(),
            &format,
            out.as_deref(),
        ),
        Command::Export {
            model,
            variant,
            order,
            to,
            out,
        } => cli::run_export(&model, variant.as_deref(), order, &to, out.as_deref()),
        Command::Generate { derivations, out } => {
            cli::run_generate(derivations.as_deref(), out.as_deref())
        }
        Command::Simulate {
            model,
            set,
            variant,
            method,
            rtol,
            steps,
            t_end,
            samples,
            initial,
            out,
        } => cli::run_simulate(
            &model,
            variant.as_deref(),
            &set,
            cli::SimulateOptions {
                method: if method == "rk4" {
                    pendula::study::Method::Rk4 {
                        steps_per_period: steps,
                    }
                } else {
                    pendula::study::Method::Dop853 { rtol }
                },
                t_end: t_end.unwrap_or(20.0 * std::f64::consts::PI),
                samples,
                initial: initial.as_deref(),
            },
            out.as_deref(),
        ),
        Command::Reproduce {
            out,
            derivations,
            data,
            order,
        } => (|| {
            cli::check_order(order)?;
            let derivations =
                cli::bundled_path(derivations.as_deref(), "--derivations", "derivations")?;
            let data = cli::bundled_path(data.as_deref(), "--data", "data/paper_tables.csv")?;
            pendula::reproduce::run(&derivations, &data, &out, order)
        })(),
    };
    if let Err(e) = result {
        eprintln!("pendula: {e}");
        std::process::exit(2);
    }
}
