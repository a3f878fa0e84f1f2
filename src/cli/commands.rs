//! One function per subcommand: load, call the stages, write one document.

use super::args::{
    Assignments, Command, DeriveFormat, ExportTarget, MethodArg, RhsKind, SimulateFormat,
    SolveFormat, TablesFormat,
};
use super::{bundled_path, check_order, emit, option_error, parameter_values, variant_of};
use crate::analysis::{AnalysisError, Method, SimulateRequest, Start};
use crate::derive::derive;
use crate::error::{Error, Result};
use crate::paper;
use crate::report::{self, Format};
use std::path::Path;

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
            derive_command(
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
        } => check(&model, variant.as_deref(), out.as_deref()),
        Command::Solve(a) => match (a.lindstedt.clone(), a.resonance.clone()) {
            (Some(free), _) => super::lindstedt::run(a, free),
            (None, Some(resonance)) => super::resonance::run(a, resonance),
            (None, None) => solve(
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
        Command::Tables {
            format,
            derivations,
            data,
            out,
        } => tables(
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
        } => export(&model, variant.as_deref(), order, rhs, to, out.as_deref()),
        Command::Generate { derivations, out } => generate(derivations.as_deref(), out.as_deref()),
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
            simulate(
                &model,
                variant.as_deref(),
                &set,
                SimulateOptions {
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

pub(super) fn solve_error(model: &Path, source: crate::solve::PerturbationError) -> Error {
    use crate::solve::PerturbationError as P;
    let hint = match &source {
        P::TimeDependentOperator { term, .. } if term.contains("a Hill operator: solve") => {
            ": give --parametric NAME:ORDER or the model's [solve] parametric key, or --set for harmonic balance".to_string()
        }
        P::MissingParameter(p) => format!(" (give it with --set {p}=...)"),
        _ => String::new(),
    };
    Error::Solve {
        file: model.display().to_string(),
        source: Box::new(source),
        hint,
    }
}

/// `pendula check`: the `[[checks]]` bound to the variant and the
/// Euler–Lagrange equations against exact derivatives, a verdict per check on
/// the document; a failed check is an error (after the document is printed).
fn check(model: &Path, variant: Option<&str>, out: Option<&Path>) -> Result<()> {
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = crate::derive::derive_unchecked(&m, &variant, 0)?;
    let textbook = crate::derive::check::textbook(&d.model, &d.accelerations);
    let el = crate::derive::check::euler_lagrange(&d.model, &d.equations);
    let doc = report::check::text(&m, &variant, &textbook, &el);
    if let Some((k, o)) = textbook.iter().enumerate().find(|(_, o)| !o.passed) {
        print!("{doc}");
        return Err(crate::derive::check_error(&d.model, k, o).into());
    }
    if let Some(o) = el.iter().find(|o| !o.passed) {
        print!("{doc}");
        return Err(Error::Check {
            context: format!("{}: {}", model.display(), o.what),
            derived: o.derived,
            expected: o.expected,
            point: o.point.clone(),
        });
    }
    emit(&doc, out)
}

/// `pendula derive`: one variant's document, or (`--compare-paper`) the audit
/// of every variant against the printed equations.
fn derive_command(
    model: &Path,
    variant: Option<&str>,
    order: Option<i64>,
    format: Format,
    compare_paper: bool,
    out: Option<&Path>,
) -> Result<()> {
    let m = super::load_model(model)?;
    let order = match (order, m.scaling.physical) {
        (Some(_), true) => {
            return Err(option_error(
                "--order",
                format!(
                    "{} has no [scaling]: a series in 1/mu needs a large parameter (without --order, derive gives the exact equations in the physical variables)",
                    model.display()
                ),
            ));
        }
        (None, true) => 0,
        (o, false) => o.unwrap_or(DEFAULT_ORDER),
    };
    check_order(order)?;
    let variant = variant_of(&m, variant)?;
    let doc = if compare_paper {
        let refs = paper::equations::load_for(&m)?;
        if refs.is_empty() {
            return Err(option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed equation of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            ));
        }
        let top = order.max(paper::equations::required_order(&refs));
        let all = crate::derive::derive_all(&m, top)?;
        let cmp = paper::equations::compare_all(&refs, &all)?;
        match format {
            Format::Json => report::json_text(&paper::equations::json(&cmp)),
            _ => paper::equations::text(&cmp),
        }
    } else {
        let d = derive(&m, &variant, order)?;
        if let Some(note) = &d.series.note {
            eprintln!("pendula: note: {}: {note}", model.display());
        }
        report::render(&d, format)
    };
    emit(&doc, out)
}

#[allow(clippy::too_many_arguments)] // one argument per option of the command
/// `pendula solve`: the periodic solution of the hierarchy, or
/// (`--compare-paper`) the audit of every variant's solution.
fn solve(
    model: &Path,
    variant: Option<&str>,
    order: Option<i64>,
    format: SolveFormat,
    compare_paper: bool,
    set: Option<&Assignments>,
    parametric: Option<(String, u32)>,
    out: Option<&Path>,
) -> Result<()> {
    order.map(check_order).transpose()?;
    let m = super::load_model(model)?;
    super::require_scaling(
        &m,
        "the periodic solution is a series in 1/mu, and this model has no [scaling] (no large parameter): see `derive`, `simulate` and `stability`",
    )?;
    let order = order.or(m.solve_order).unwrap_or(DEFAULT_ORDER);
    if compare_paper {
        let doc = paper::solutions::audit(&m, order)?.ok_or_else(|| {
            option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed solution of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            )
        })?;
        return emit(&doc, out);
    }
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order)?;
    // the option overrides the model file's [solve] parametric; with --set
    // and no option a Hill operator is solved at the values by harmonic
    // balance (exact in the parameter the key would cut)
    let parametric = match (parametric, set) {
        (Some(p), _) => Some(p),
        (None, Some(_)) => None,
        (None, None) => crate::solve::SolveOptions::of_model(&m).parametric,
    };
    if let Some(t) = d.truncate.filter(|t| order > *t) {
        return Err(option_error(
            "--order",
            format!(
                "{order} exceeds the truncation of variant '{variant}' (its equations stop at {}^-{t}); solve to --order {t} at most",
                d.scaled.large_parameter
            ),
        ));
    }
    if let Some((p, _)) = &parametric
        && !d.scaled.parameters.contains(p)
    {
        return Err(option_error(
            "--parametric",
            format!(
                "'{p}' is not a parameter of the scaled equations ({})",
                d.scaled.parameters.join(", ")
            ),
        ));
    }
    let options = crate::solve::SolveOptions {
        parametric,
        harmonic_balance: None,
    };
    let next = || derive(&m, &variant, order + 1);
    // a Hill operator at given values: harmonic balance on the equations
    // with the values substituted (exactly, as the decimals given)
    let values = match set {
        Some(s) => {
            parameter_values(s, &d.scaled.parameters, &d.scaled.large_parameter, false)?;
            Some(s.exact_values(&d.scaled.large_parameter))
        }
        None => None,
    };
    let sol = crate::solve::solve_at(&d, &options, values.as_deref(), next)?;
    let sol = sol.map_err(|e| {
        // a series that starts below O(1): what the coordinate's forced size gives
        let resized = crate::solve::resize::larger_scaling(&m, &variant, &e, order, &options);
        let mut err = solve_error(model, e);
        if let (Some(r), Error::Solve { hint, .. }) = (resized, &mut err) {
            *hint += &format!("; rescaled: {}", r.outcome);
        }
        err
    })?;
    let values = match set {
        Some(s) => {
            let v = parameter_values(s, &sol.parameters, &sol.large_parameter, false)?;
            for w in sol
                .check_parameters(&v)
                .map_err(|e| solve_error(model, e))?
            {
                eprintln!("pendula: warning: {w}");
            }
            let numbers = report::solution::numeric_coefficients(&sol, &v)
                .map_err(|e| solve_error(model, e))?;
            Some((v, numbers))
        }
        None => None,
    };
    let doc = match format {
        SolveFormat::Rust => crate::export::solution_module(&sol, &m.name, &variant)?,
        SolveFormat::Text => {
            let mut t = report::solution::text(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                t += &report::solution::values_text(&sol, v, numbers);
            }
            t
        }
        SolveFormat::Latex => report::solution::latex(&sol, &m.name, &variant),
        SolveFormat::Json => {
            let mut j = report::solution::json(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                j.values = Some(report::solution::values_json(&sol, v, numbers));
            }
            report::json_text(&j)
        }
    };
    emit(&doc, out)
}

/// The series order of `derive` and `solve` without `--order` (for `solve`,
/// when the model names no `[solve] order` either).
pub(super) const DEFAULT_ORDER: i64 = 3;

/// `pendula tables`: Tables 1–5 recomputed.
fn tables(
    derivations: Option<&Path>,
    data: Option<&Path>,
    format: TablesFormat,
    out: Option<&Path>,
) -> Result<()> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let data = bundled_path(data, "--data", "data/paper_tables.csv")?;
    let m = super::load_model(&derivations.join(paper::MODEL1_FILE))?;
    let rows = paper::tables::load_paper_rows(&data)?;
    let computed = paper::tables::compute(&m, &rows)?;
    let doc = match format {
        TablesFormat::Csv => paper::tables::csv(&computed),
        TablesFormat::Json => report::json_text(&paper::tables::json(&computed)),
        TablesFormat::Md => paper::tables::markdown(&computed),
    };
    emit(&doc, out)
}

/// `pendula export`: the Rust module or the LaTeX document of a model.
fn export(
    model: &Path,
    variant: Option<&str>,
    order: i64,
    rhs: RhsKind,
    to: ExportTarget,
    out: Option<&Path>,
) -> Result<()> {
    check_order(order)?;
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order)?;
    let sol = crate::solve::solve(&d.series, &d.quasilinear);
    let sol = sol.as_ref();
    let doc = match to {
        ExportTarget::Rust => {
            let truncate = match rhs {
                RhsKind::Exact => d.rhs_truncation(),
                RhsKind::Series => Some(d.series_order()),
            };
            crate::export::rust_module(&d, truncate, sol)?
        }
        ExportTarget::Latex => crate::export::latex_document(&d, sol),
    };
    emit(&doc, out)
}

/// `pendula generate`: rewrite the generated modules of the bundled models.
fn generate(derivations: Option<&Path>, out: Option<&Path>) -> Result<()> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let out = match out {
        Some(o) => o.to_path_buf(),
        None => bundled_path(None, "--out", "src/generated")?,
    };
    for (name, text) in crate::export::bundled(&derivations)? {
        crate::io::write_atomic(&out.join(&name), &text)?;
        eprintln!("pendula: wrote {}", out.join(&name).display());
    }
    Ok(())
}

/// A failure of the library's simulation, for the command line.
fn simulate_error(model: &Path, set: &Assignments, e: AnalysisError) -> Error {
    match e {
        AnalysisError::Invalid { field, why } => {
            let option = match field {
                "t_end" => "--t-end",
                "samples" => "--samples",
                "steps_per_period" => "--steps",
                _ => "--rtol",
            };
            option_error(option, why)
        }
        AnalysisError::Start(_) | AnalysisError::InitialLength { .. } => {
            option_error("--initial", e.to_string())
        }
        AnalysisError::Resonant(e) => solve_error(model, *e),
        AnalysisError::Numeric(source) => Error::Numeric {
            context: format!("{} at {set}", model.display()),
            source,
        },
        e => super::chart::analysis_error(model, e),
    }
}

/// Options of `pendula simulate`.
struct SimulateOptions<'a> {
    method: Method,
    t_end: f64,
    samples: usize,
    initial: Option<&'a String>,
    format: SimulateFormat,
}

/// `pendula simulate`: integrate the scaled exact equations (or the variant's
/// truncated series) and write `time,state...` at equally spaced times.
fn simulate(
    model: &Path,
    variant: Option<&str>,
    set: &Assignments,
    opts: SimulateOptions<'_>,
    out: Option<&Path>,
) -> Result<()> {
    let m = super::load_model(model)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, crate::export::BUNDLED_ORDER)?;
    let (parameters, state) = crate::analysis::simulate::variables(&d);
    let values = parameter_values(set, &parameters, &d.scaled.large_parameter, true)?;
    let mut request = SimulateRequest {
        values,
        start: Start::Series,
        t_end: opts.t_end,
        samples: opts.samples,
        method: opts.method,
    };
    let fail = |e| simulate_error(model, set, e);
    request.check().map_err(fail)?;
    request.start = super::start::parse(opts.initial.map(String::as_str), &state, &parameters)?;
    let run = crate::analysis::simulate(&d, &request).map_err(fail)?;
    for w in &run.warnings {
        eprintln!("pendula: warning: {w}");
    }
    let series = report::trajectory::Trajectory::new(&run.time, &run.state, run.samples);
    let doc = match opts.format {
        SimulateFormat::Csv => series.csv(),
        SimulateFormat::Json => report::json_text(&series),
    };
    emit(&doc, out)
}
