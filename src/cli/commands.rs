//! The dispatch of a parsed command line to its command's file, and what
//! several commands share (the solver's errors, the default order).

use super::args::{Command, DeriveFormat, MethodArg};
use super::{bundled_path, check_order};
use crate::analysis::Method;
use crate::error::Result;
use crate::paper;
use crate::report::Format;

/// Dispatch a parsed command line.
pub fn run(command: Command) -> Result<()> {
    match command {
        Command::Derive {
            model,
            variant,
            order,
            format,
            compare_paper,
            out,
        } => {
            let format = match format {
                DeriveFormat::Text => Format::Text,
                DeriveFormat::Latex => Format::Latex,
                DeriveFormat::Json => Format::Json,
            };
            super::derive::derive_command(
                &model,
                variant.as_deref(),
                order,
                format,
                compare_paper,
                out.as_deref(),
            )
        }
        Command::Check {
            model,
            variant,
            out,
        } => super::derive::check(&model, variant.as_deref(), out.as_deref()),
        Command::Solve(a) => match (a.lindstedt.clone(), a.resonance.clone()) {
            (Some(free), _) => super::lindstedt::run(a, free),
            (None, resonances) if !resonances.is_empty() => super::resonance::run(a, resonances),
            (None, _) => super::solve::solve(
                &a.model,
                a.variant.as_deref(),
                a.order,
                a.format,
                a.compare_paper,
                a.set.as_ref(),
                a.parametric,
                a.out.as_deref(),
            ),
        },
        Command::Stability(a) => super::stability::run(a),
        Command::Modes(a) => super::modes::run(a),
        Command::Tables {
            format,
            derivations,
            data,
            out,
        } => super::tables::tables(
            derivations.as_deref(),
            data.as_deref(),
            format,
            out.as_deref(),
        ),
        Command::Export {
            model,
            variant,
            order,
            rhs,
            to,
            out,
        } => super::export::export(&model, variant.as_deref(), order, rhs, to, out.as_deref()),
        Command::Generate { derivations, out } => {
            super::export::generate(derivations.as_deref(), out.as_deref())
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
            format,
            out,
        } => {
            let method = match method {
                MethodArg::Rk4 => Method::Rk4 {
                    steps_per_period: steps,
                },
                MethodArg::Dop853 => Method::Dop853 { rtol },
            };
            super::simulate::simulate(
                &model,
                variant.as_deref(),
                &set,
                super::simulate::SimulateOptions {
                    method,
                    t_end: t_end.unwrap_or(20.0 * std::f64::consts::PI),
                    samples,
                    initial: initial.as_ref(),
                    format,
                },
                out.as_deref(),
            )
        }
        Command::Chart(a) => super::chart::run(a),
        Command::Continue(a) if a.curve.is_some() => super::curve::run(a),
        Command::Continue(a) if a.equilibria => super::equilibria::run(a),
        Command::Continue(a) => super::continuation::run(a),
        Command::Response(a) => super::response::run(a),
        Command::Merge { parts, output } => super::shard::merge(&parts, output),
        Command::Schemas { out } => super::schemas(out.as_deref()),
        Command::Reproduce {
            out,
            derivations,
            data,
            order,
        } => {
            check_order(order)?;
            let derivations = bundled_path(derivations.as_deref(), "--derivations", "derivations")?;
            let data = bundled_path(data.as_deref(), "--data", "data/paper_tables.csv")?;
            Ok(paper::reproduce::run(&derivations, &data, &out, order)?)
        }
    }
}
