//! `pendula chart`: options checked by name, the orbit problem built once,
//! the chart on every core, one document (and a figure) written. With
//! `--prepare PLAN` the problem is written instead (the plan); with `--plan
//! PLAN` it is read back and the chart (or one `--shard`) computed without
//! Symbolica; `pendula merge` joins the shards' parts.

use super::args::{Assignments, ChartOutput as Output};
use super::option_error;
use super::sink::stream_rows;
use crate::analysis::chart::{AxisError, Which};
use crate::analysis::{Axis, ChartRequest, Filter, PortableProblem};
use crate::error::Result;
use crate::report::chart::PlanJson;
use std::path::{Path, PathBuf};

/// The options of `pendula chart`.
struct ChartOptions {
    x: Axis,
    y: Option<Axis>,
    set: Option<Assignments>,
    variant: Option<String>,
    period: Option<String>,
    initial: Option<String>,
    rtol: Option<f64>,
    max_state: Option<String>,
    max_shift: Option<f64>,
    threads: Option<usize>,
    output: Output,
    prepare: Option<PathBuf>,
}

/// Dispatch `Command::Chart`.
pub(super) fn run(a: super::args::ChartArgs) -> Result<()> {
    let super::args::ChartArgs {
        model,
        x,
        y,
        set,
        variant,
        period,
        initial,
        rtol,
        max_state,
        max_shift,
        threads,
        output,
        prepare,
        plan,
        shard,
    } = a;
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
            rtol.is_some(),
            max_state.is_some(),
            max_shift.is_some(),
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
        rtol,
        max_state,
        max_shift,
        threads,
        output,
        prepare,
    };
    chart(&model, o)
}

/// `--max-state` and `--max-shift` as the chart's filters.
fn filters(
    max_state: Option<&str>,
    max_shift: Option<f64>,
    params: &[String],
) -> Result<Vec<Filter>> {
    let mut out = Vec::new();
    if let Some(t) = max_state {
        out.push(Filter::MaxState(super::values::of_parameters(
            "--max-state",
            t,
            params,
        )?));
    }
    if let Some(d) = max_shift {
        out.push(Filter::MaxShift(super::positive("--max-shift", d)?));
    }
    Ok(out)
}

/// `--rtol` as Newton's limits: [`crate::analysis::SURVEY`] at that tolerance.
fn limits(rtol: Option<f64>) -> Result<crate::analysis::Limits> {
    Ok(crate::analysis::Limits {
        rtol: super::values::rtol(rtol)?,
        ..crate::analysis::SURVEY
    })
}

/// Run `pendula chart`.
fn chart(model: &Path, o: ChartOptions) -> Result<()> {
    let (m, variant, d) = super::numeric_model(model, o.variant.as_deref())?;
    let params = d.scaled.parameters.clone();
    let mut request = ChartRequest::new(&params, o.x.clone(), o.y.clone()).map_err(|e| {
        let option = match e {
            AxisError::NotParameter {
                which: Which::X, ..
            } => "--x",
            _ => "--y",
        };
        match e {
            AxisError::Same { name } => {
                option_error(option, format!("'{name}' is swept by --x already"))
            }
            e => option_error(option, e.to_string()),
        }
    })?;
    let names: Vec<&str> = std::iter::once(&o.x)
        .chain(o.y.as_ref())
        .map(|a| a.name.as_str())
        .collect();
    request.fixed = super::values::fixed_values(o.set.as_ref(), (&names, "is swept"), &params)?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    request.period = super::values::period(o.period.as_deref(), &params)?;
    request.start = super::start::parse(o.initial.as_deref(), &state, &params)?;
    request.limits = limits(o.rtol)?;
    request.filters = filters(o.max_state.as_deref(), o.max_shift, &params)?;
    request.threads = o.threads;
    let problem = PortableProblem::of(&d).map_err(|e| super::errors::analysis_error(model, e))?;
    let header =
        crate::report::chart::header(&m, &variant, &request, &problem, command_line(model, &o));
    if let Some(plan) = &o.prepare {
        let doc = PlanJson {
            header,
            model_file: std::path::absolute(model)
                .unwrap_or_else(|_| model.to_path_buf())
                .display()
                .to_string(),
            period: o.period.clone(),
            start: request.start.clone(),
            limits: request.limits,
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
    let problem = problem
        .problem()
        .map_err(|e| super::errors::analysis_error(model, e))?;
    let rows: Vec<usize> = (0..o.y.as_ref().map_or(1, |a| a.n)).collect();
    let mut sink = super::sink::open(&header, &state, &o.output)?;
    stream_rows(&problem, &request, &rows, &mut sink)?;
    sink.finish(&header, &o.output, Some(&model.display().to_string()))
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
        ("--rtol", o.rtol.map(|r| r.to_string())),
        ("--max-state", o.max_state.clone()),
        ("--max-shift", o.max_shift.map(|d| d.to_string())),
    ] {
        if let Some(v) = v {
            c += &format!(" {flag} {v}");
        }
    }
    c
}
