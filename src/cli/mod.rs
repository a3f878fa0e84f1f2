//! The command line: a thin layer over the library. [`args`] is the grammar,
//! `commands` one function per subcommand; each loads a model, calls the
//! stages and writes one document. Options are checked by name before any
//! work; every failure is one line on stderr and exit code 2.
//!
//! Machine-readable output goes through `--out FILE` (written atomically), since
//! an unlicensed Symbolica prints its notice on standard output.

pub mod args;
mod chart;
mod commands;
mod continuation;
mod continue_args;
mod curve;
mod derive;
mod equilibria;
mod errors;
mod export;
mod lindstedt;
mod modes;
mod output;
mod resonance;
mod response;
mod shard;
mod simulate;
mod sink;
mod solve;
mod stability;
mod start;
mod steady;
mod tables;
pub mod values;

use crate::error::{Error, Result};
use crate::model::Model;
use args::{Args, Assignments, Command};
use clap::Parser;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Run the command line: parse the arguments, run the subcommand, and exit
/// with code 2 and one line on stderr on any error.
pub fn main() {
    // the switches the tests and benchmarks set in the environment, read
    // here: the library reads none
    if std::env::var_os("PENDULA_PROFILE").is_some() {
        crate::symbolic::profile::enable(true);
    }
    if std::env::var_os("PENDULA_INTERPRET").is_some() {
        crate::interpret_only(true);
    }
    if let Some(ms) = std::env::var("PENDULA_TEST_PAUSE_IN_WRITE_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        crate::io::pause_in_write(ms);
    }
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => exit_on_clap_error(e),
    };
    if let Err(e) = run(args.command) {
        eprintln!("pendula: {e}");
        // a chart whose every cell failed has its own code: the input was
        // good, no orbit was found
        let code = match e {
            Error::Analysis {
                source: crate::analysis::AnalysisError::AllFailed { .. },
                ..
            } => 3,
            // a continuation that stopped early: its points are written
            Error::Unfinished(_) => 4,
            _ => 2,
        };
        std::process::exit(code);
    }
}

/// `pendula schemas`: every document's JSON Schema into `schemas/` of the
/// checkout (or `--out`), generated from the structs.
fn schemas(out: Option<&Path>) -> Result<()> {
    let out = match out {
        Some(o) => o.to_path_buf(),
        None => crate::io::checkout_root()
            .ok_or_else(|| crate::io::IoError::Locate {
                path: "schemas".into(),
                message: "cannot find the pendula checkout that holds it (the executable is outside one); pass --out".into(),
            })?
            .join("schemas"),
    };
    let docs = crate::report::schema::documents()
        .into_iter()
        .chain(crate::paper::schema_documents());
    for doc in docs {
        crate::io::write_atomic(&out.join(doc.file), &doc.text())?;
        eprintln!("pendula: wrote {}", out.join(doc.file).display());
    }
    Ok(())
}

/// Help and version go to stdout (exit 0); a usage error is one line,
/// `pendula: --set: 'x' in 'Omega=x' is not a number`, and exit code 2.
fn exit_on_clap_error(e: clap::Error) -> ! {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
        || e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    {
        e.exit();
    }
    let option = match e.get(ContextKind::InvalidArg) {
        Some(ContextValue::String(s)) => s.split_whitespace().next().map(str::to_string),
        _ => None,
    };
    let line = match (e.kind(), option, std::error::Error::source(&e)) {
        // a value parser of ours: its own message after the option's name
        (ErrorKind::ValueValidation, Some(o), Some(why)) => format!("{o}: {why}"),
        (ErrorKind::MissingRequiredArgument, _, _) => match e.get(ContextKind::InvalidArg) {
            Some(ContextValue::Strings(names)) => {
                format!("missing required arguments: {}", names.join(", "))
            }
            _ => "missing required arguments".to_string(),
        },
        _ => {
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            let mut line = first.trim_start_matches("error: ").to_string();
            if let Some(ContextValue::Strings(valid)) = e.get(ContextKind::ValidValue) {
                line += &format!(" (possible values: {})", valid.join(", "));
            }
            // clap's tip for a misspelt option or subcommand, on the same line
            match (
                e.get(ContextKind::SuggestedArg),
                e.get(ContextKind::SuggestedSubcommand),
            ) {
                (Some(ContextValue::String(a)), _) => line += &format!("; did you mean '{a}'?"),
                (_, Some(ContextValue::String(c))) => line += &format!("; did you mean '{c}'?"),
                (_, Some(ContextValue::Strings(c))) if !c.is_empty() => {
                    line += &format!("; did you mean '{}'?", c.join("' or '"))
                }
                _ => {}
            }
            line
        }
    };
    eprintln!("pendula: {line}");
    std::process::exit(2);
}

/// Load a model file, with a warning on stderr for each declared parameter
/// that its physics does not use.
pub(super) fn load_model(path: &Path) -> Result<Model> {
    let m = Model::load(path)?;
    for p in m.unused_parameters() {
        eprintln!(
            "pendula: warning: {}: parameters: '{p}' is declared but appears in no body, potential, force, dissipation or scaling",
            path.display()
        );
    }
    Ok(m)
}

/// Run one subcommand.
pub fn run(command: Command) -> Result<()> {
    commands::run(command)
}

/// An error about the value of a command-line option.
pub fn option_error(option: &'static str, message: impl Into<String>) -> Error {
    Error::Option {
        option,
        message: message.into(),
    }
}

/// `value` of `option` must be a positive finite number.
pub(crate) fn positive(option: &'static str, value: f64) -> Result<f64> {
    match value.is_finite() && value > 0.0 {
        true => Ok(value),
        false => Err(option_error(
            option,
            format!("must be a positive number, got {value}"),
        )),
    }
}

/// A model without `[scaling]` is an error at that key, `why` saying what
/// needs the large parameter.
pub fn require_scaling(m: &Model, why: &str) -> Result<()> {
    if m.scaling.physical {
        return Err(crate::model::ModelError::whole_file(
            m.file.display().to_string(),
            "scaling",
            why,
        )
        .into());
    }
    Ok(())
}

/// The variant asked for (`--variant`), or the base variant; an unknown name
/// is an error naming the option and the variants there are.
pub fn variant_of(m: &Model, variant: Option<&str>) -> Result<String> {
    match variant {
        None => Ok(m.default_variant.clone()),
        Some(v) if m.variant_names().iter().any(|n| n == v) => Ok(v.to_string()),
        Some(v) => Err(option_error(
            "--variant",
            format!(
                "{} has no variant '{v}' (variants: {})",
                m.file.display(),
                m.variant_names().join(", ")
            ),
        )),
    }
}

/// `--order` must lie in 0..=[`crate::derive::expansion::MAX_ORDER`].
pub fn check_order(order: i64) -> Result<i64> {
    let max = crate::derive::expansion::MAX_ORDER;
    if (0..=max).contains(&order) {
        Ok(order)
    } else {
        Err(option_error(
            "--order",
            format!("{order} is out of range (0 to {max})"),
        ))
    }
}

/// The values of `--set` checked against the parameters of the equations: each
/// given name must be a parameter, every parameter needs a value (the large
/// parameter only when `large_required`), and the large parameter must be
/// nonzero (the scaled equations divide by it).
pub fn parameter_values(
    set: &Assignments,
    parameters: &[String],
    large_parameter: &str,
    large_required: bool,
) -> Result<HashMap<String, f64>> {
    crate::model::values::assigned(&set.values, parameters, large_parameter, large_required)
        .map_err(|e| option_error("--set", e.to_string()))
}

/// A path given by `option`, which must exist, or by default `relative` in the
/// checkout ([`crate::io::checkout_root`]), so that the bundled models and
/// data are found from any working directory.
pub fn bundled_path(given: Option<&Path>, option: &'static str, relative: &str) -> Result<PathBuf> {
    use crate::io::IoError;
    match given {
        Some(p) if p.exists() => Ok(p.to_path_buf()),
        Some(p) => Err(option_error(
            option,
            format!("{}: no such file or folder", p.display()),
        )),
        None => {
            let root = crate::io::checkout_root().ok_or_else(|| IoError::Locate {
                path: relative.to_string(),
                message: format!(
                    "cannot find the pendula checkout that holds it (the executable is outside one); pass {option}"
                ),
            })?;
            let p = root.join(relative);
            if p.exists() {
                Ok(p)
            } else {
                Err(IoError::Locate {
                    path: p.display().to_string(),
                    message: format!("not found in the checkout; pass {option}"),
                }
                .into())
            }
        }
    }
}

/// The document to `--out` (atomically) or to standard output.
pub(super) fn emit(doc: &str, out: Option<&Path>) -> Result<()> {
    match out {
        Some(p) => {
            crate::io::write_atomic(p, doc)?;
            eprintln!("pendula: wrote {}", p.display());
            Ok(())
        }
        None => {
            print!("{doc}");
            Ok(())
        }
    }
}

/// The model at `path`, its variant (`--variant`, default the base one)
/// and the derivation the numbers run on: the exact equations (a physical
/// model's in its own variables, a scaled one's through the bundled order).
fn numeric_model(
    path: &std::path::Path,
    variant: Option<&str>,
) -> Result<(Model, String, crate::derive::Derivation)> {
    let m = load_model(path)?;
    let variant = variant_of(&m, variant)?;
    let order = match m.scaling.physical {
        true => 0,
        false => crate::export::BUNDLED_ORDER,
    };
    let d = crate::derive::derive(&m, &variant, order)?;
    Ok((m, variant, d))
}
