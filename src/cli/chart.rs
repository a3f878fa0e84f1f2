//! `pendula chart`: options checked by name, the orbit problem built once,
//! the chart on every core, one document (and a figure) written. With
//! `--prepare PLAN` the problem is written instead (the plan); with `--plan
//! PLAN` it is read back and the chart (or one `--shard`) computed without
//! Symbolica; `pendula merge` joins the shards' parts.

use super::args::{Assignments, ChartOutput as Output};
use super::sink::{Sink, axes, stream_rows};
use super::{option_error, variant_of};
use crate::analysis::orbit::Period;
use crate::analysis::{Axis, ChartRequest, PortableProblem, Start};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::report::chart::{ChartHeader, ChartJson, Fixed, PlanJson, cells_json_open, csv_head};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The options of `pendula chart`.
struct ChartOptions {
    x: Axis,
    y: Option<Axis>,
    set: Option<Assignments>,
    variant: Option<String>,
    period: Option<String>,
    initial: Option<String>,
    threads: Option<usize>,
    output: Output,
    prepare: Option<PathBuf>,
}

/// Dispatch `Command::Chart`.
pub(super) fn run(c: super::args::Command) -> Result<()> {
    let super::args::Command::Chart {
        model,
        x,
        y,
        set,
        variant,
        period,
        initial,
        threads,
        output,
        prepare,
        plan,
        shard,
    } = c
    else {
        unreachable!("called for `pendula chart` only")
    };
    if threads == Some(0) {
        return Err(option_error("--threads", "must be at least 1"));
    }
    if let Some(plan) = plan {
        let given = [
            model.is_some(),
            x.is_some(),
            y.is_some(),
            set.is_some(),
            variant.is_some(),
            period.is_some(),
            initial.is_some(),
            prepare.is_some(),
        ];
        if given.iter().any(|g| *g) {
            return Err(option_error(
                "--plan",
                "the plan holds the model, the grid and the values: give only --shard, --threads, --format, --out and --plot",
            ));
        }
        return super::shard::run(&plan, shard, threads, output);
    }
    if shard.is_some() {
        return Err(option_error(
            "--shard",
            "needs --plan PLAN (written by `pendula chart MODEL ... --prepare PLAN`)",
        ));
    }
    let model = model.ok_or_else(|| option_error("MODEL", "give a model file, or --plan PLAN"))?;
    let x = x.ok_or_else(|| option_error("--x", "missing: the swept parameter NAME=FROM:TO:N"))?;
    if prepare.is_some() && (output.out.is_some() || output.plot.is_some()) {
        return Err(option_error(
            "--prepare",
            "writes the plan only: give --out and --plot to the shards or to `pendula merge`",
        ));
    }
    let o = ChartOptions {
        x,
        y,
        set,
        variant,
        period,
        initial,
        threads,
        output,
        prepare,
    };
    chart(&model, o)
}

/// `--initial`: `series`, `zero` or a state.
fn start(text: Option<&str>, state: &[String]) -> Result<Start> {
    match text.map(str::trim) {
        None | Some("series") => Ok(Start::Series),
        Some("zero") => Ok(Start::Zero),
        Some(t) => {
            let v = super::args::parse_numbers(t).map_err(|m| option_error("--initial", m))?;
            if v.0.len() != state.len() {
                return Err(option_error(
                    "--initial",
                    format!(
                        "{} values given, the state has {} ({})",
                        v.0.len(),
                        state.len(),
                        state.join(", ")
                    ),
                ));
            }
            Ok(Start::State(v.0))
        }
    }
}

/// `--period` as an expression of the parameters.
pub(super) fn period(text: Option<&str>, params: &[String]) -> Result<Period> {
    let Some(t) = text else {
        return Ok(Period::Forcing);
    };
    let e = crate::expr::parse(t)
        .map_err(|e| option_error("--period", format!("'{t}': {}", e.message)))?;
    if let Some((s, _)) = e
        .symbols()
        .into_iter()
        .find(|(s, _)| s != "pi" && !params.contains(s))
    {
        return Err(option_error(
            "--period",
            format!("'{s}' is not a parameter ({})", params.join(", ")),
        ));
    }
    Ok(Period::Given(e))
}

/// Run `pendula chart`.
fn chart(model: &Path, o: ChartOptions) -> Result<()> {
    let m = Model::load(model)?;
    let variant = variant_of(&m, o.variant.as_deref())?;
    let order = if m.scaling.physical {
        0
    } else {
        crate::export::BUNDLED_ORDER
    };
    let d = crate::derive::derive(&m, &variant, order)?;
    let params = d.scaled.parameters.clone();
    let swept: Vec<&Axis> = std::iter::once(&o.x).chain(o.y.as_ref()).collect();
    for (a, option) in swept.iter().zip(["--x", "--y"]) {
        if !params.contains(&a.name) {
            return Err(option_error(
                option,
                format!(
                    "'{}' is not a parameter of the equations ({})",
                    a.name,
                    params.join(", ")
                ),
            ));
        }
    }
    if let Some(y) = &o.y
        && y.name == o.x.name
    {
        return Err(option_error(
            "--y",
            format!("'{}' is swept by --x already", y.name),
        ));
    }
    let cells = o.x.n * o.y.as_ref().map_or(1, |y| y.n);
    if cells > crate::analysis::chart::MAX_CELLS {
        return Err(option_error(
            "--y",
            format!(
                "{cells} cells: at most {} in one run (split the sweep)",
                crate::analysis::chart::MAX_CELLS
            ),
        ));
    }
    let given: Vec<(String, f64)> = o.set.as_ref().map_or(Vec::new(), |s| s.values.clone());
    let mut fixed: HashMap<String, f64> = HashMap::new();
    for (k, v) in &given {
        if swept.iter().any(|a| a.name == *k) {
            return Err(option_error(
                "--set",
                format!("'{k}' is swept: it cannot be set too"),
            ));
        }
        if !params.contains(k) {
            return Err(option_error(
                "--set",
                format!(
                    "'{k}' is not a parameter of the equations ({})",
                    params.join(", ")
                ),
            ));
        }
        fixed.insert(k.clone(), *v);
    }
    if let Some(p) = params
        .iter()
        .find(|p| !fixed.contains_key(*p) && !swept.iter().any(|a| a.name == **p))
    {
        return Err(option_error(
            "--set",
            format!("no value for the parameter '{p}' ({})", params.join(", ")),
        ));
    }
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let request = ChartRequest {
        x: o.x.clone(),
        y: o.y.clone(),
        fixed,
        period: period(o.period.as_deref(), &params)?,
        start: start(o.initial.as_deref(), &state)?,
        threads: o.threads,
    };
    let header = crate::report::chart::ChartHeader {
        command: command_line(model, &o),
        model: m.name.clone(),
        variant: variant.clone(),
        grid: crate::report::chart::Grid {
            x: o.x.clone(),
            y: o.y.clone(),
        },
        model_hash: format!("{:016x}", crate::compile::native::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let problem = PortableProblem::of(&d).map_err(|e| analysis_error(model, e))?;
    if let Some(plan) = &o.prepare {
        let mut fixed: Vec<Fixed> = request
            .fixed
            .iter()
            .map(|(name, value)| Fixed {
                name: name.clone(),
                value: *value,
            })
            .collect();
        fixed.sort_by(|a, b| a.name.cmp(&b.name));
        let doc = PlanJson {
            header,
            model_file: std::path::absolute(model)
                .unwrap_or_else(|_| model.to_path_buf())
                .display()
                .to_string(),
            fixed,
            period: o.period.clone(),
            start: request.start.clone(),
            problem,
        };
        crate::io::write_atomic(plan, &crate::report::json_text(&doc))?;
        eprintln!(
            "pendula: wrote the plan {}: run `pendula chart --plan {} --shard I/N --out PART` for I = 1..N, then `pendula merge PART...`",
            plan.display(),
            plan.display()
        );
        return Ok(());
    }
    let problem = problem.problem().map_err(|e| analysis_error(model, e))?;
    let rows: Vec<usize> = (0..o.y.as_ref().map_or(1, |a| a.n)).collect();
    let mut sink = open(&header, &state, &o.output)?;
    stream_rows(&problem, &request, &rows, &mut sink)?;
    sink.finish(&header, &o.output, Some(&model.display().to_string()))
}

/// The document of a whole chart, open for its cells.
pub(super) fn open(header: &ChartHeader, state: &[String], o: &Output) -> Result<Sink> {
    let json = cells_json_open(&ChartJson {
        header: header.clone(),
        cells: &[],
    });
    let (x, y) = axes(header);
    Sink::open(json, csv_head(x, y, state), state.len(), o)
}

pub(super) fn analysis_error(model: &Path, e: crate::analysis::AnalysisError) -> Error {
    Error::Analysis {
        file: model.display().to_string(),
        source: e,
    }
}

/// The command as given, less the options that only say where it goes.
fn command_line(model: &Path, o: &ChartOptions) -> String {
    let axis = |a: &Axis| format!("{}={}:{}:{}", a.name, a.from, a.to, a.n);
    let mut c = format!("pendula chart {} --x {}", model.display(), axis(&o.x));
    if let Some(y) = &o.y {
        c += &format!(" --y {}", axis(y));
    }
    for (flag, v) in [
        ("--set", o.set.as_ref().map(|s| s.text.clone())),
        ("--variant", o.variant.clone()),
        ("--period", o.period.clone()),
        ("--initial", o.initial.clone()),
    ] {
        if let Some(v) = v {
            c += &format!(" {flag} {v}");
        }
    }
    c
}
