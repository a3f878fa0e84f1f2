//! `pendula chart`: options checked by name, the orbit problem built once,
//! the chart on every core, one document (and a figure) written. With
//! `--prepare PLAN` the problem is written instead (the plan); with `--plan
//! PLAN` it is read back and the chart (or one `--shard`) computed without
//! Symbolica; `pendula merge` joins the shards' parts.

use super::args::{Assignments, ChartOutput as Output};
use super::sink::{Sink, axes, stream_rows};
use super::{option_error, variant_of};
use crate::analysis::orbit::Period;
use crate::analysis::{Axis, ChartRequest, Filter, PortableProblem};
use crate::error::{Error, Result};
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
        out.push(Filter::MaxState(of_parameters("--max-state", t, params)?));
    }
    if let Some(d) = max_shift {
        out.push(Filter::MaxShift(super::positive("--max-shift", d)?));
    }
    Ok(out)
}

/// `--rtol` as Newton's limits: [`crate::analysis::SURVEY`] at that tolerance.
fn limits(rtol: Option<f64>) -> Result<crate::analysis::Limits> {
    Ok(crate::analysis::Limits {
        rtol: self::rtol(rtol)?,
        ..crate::analysis::SURVEY
    })
}

/// `--rtol` checked to lie in [1e-14, 1e-3]; default
/// [`crate::analysis::RTOL`].
pub(super) fn rtol(rtol: Option<f64>) -> Result<f64> {
    match rtol {
        None => Ok(crate::analysis::RTOL),
        Some(r) if r.is_finite() && (1e-14..=1e-3).contains(&r) => Ok(r),
        Some(r) => Err(option_error(
            "--rtol",
            format!("must lie in [1e-14, 1e-3], got {r}"),
        )),
    }
}

/// `--period` as an expression of the parameters.
pub(super) fn period(text: Option<&str>, params: &[String]) -> Result<Period> {
    match text {
        None => Ok(Period::Forcing),
        Some(t) => Ok(Period::Given(of_parameters("--period", t, params)?)),
    }
}

/// The value of `option`, an expression of the parameters `params` (`pi`
/// allowed).
pub(super) fn of_parameters(
    option: &'static str,
    text: &str,
    params: &[String],
) -> Result<crate::expr::Expr> {
    let e = crate::expr::parse(text)
        .map_err(|e| option_error(option, format!("'{text}': {}", e.message)))?;
    match e
        .symbols()
        .into_iter()
        .find(|(s, _)| s != "pi" && !params.contains(s))
    {
        Some((s, _)) => Err(option_error(
            option,
            format!("'{s}' is not a parameter ({})", params.join(", ")),
        )),
        None => Ok(e),
    }
}

/// `--set` checked against the equations' parameters: none of the
/// `varied` ones (each refused as "'k' {phrase}: it cannot be set too"),
/// every other one exactly once.
pub(super) fn fixed_values(
    set: Option<&Assignments>,
    (varied, phrase): (&[&str], &str),
    params: &[String],
) -> Result<HashMap<String, f64>> {
    let mut fixed = HashMap::new();
    for (k, v) in set.map_or(&[][..], |s| &s.values[..]) {
        if varied.contains(&k.as_str()) {
            return Err(option_error(
                "--set",
                format!("'{k}' {phrase}: it cannot be set too"),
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
    let unset = params
        .iter()
        .find(|p| !fixed.contains_key(*p) && !varied.contains(&p.as_str()));
    if let Some(p) = unset {
        return Err(option_error(
            "--set",
            format!("no value for the parameter '{p}' ({})", params.join(", ")),
        ));
    }
    Ok(fixed)
}

/// Run `pendula chart`.
fn chart(model: &Path, o: ChartOptions) -> Result<()> {
    let m = super::load_model(model)?;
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
    let names: Vec<&str> = swept.iter().map(|a| a.name.as_str()).collect();
    let fixed = fixed_values(o.set.as_ref(), (&names, "is swept"), &params)?;
    let state = crate::symbolic::names::state_names(&d.scaled.coordinates);
    let request = ChartRequest {
        x: o.x.clone(),
        y: o.y.clone(),
        fixed,
        period: period(o.period.as_deref(), &params)?,
        start: super::start::parse(o.initial.as_deref(), &state, &params)?,
        limits: limits(o.rtol)?,
        filters: filters(o.max_state.as_deref(), o.max_shift, &params)?,
        threads: o.threads,
    };
    let problem = PortableProblem::of(&d).map_err(|e| analysis_error(model, e))?;
    let mut fixed: Vec<Fixed> = request
        .fixed
        .iter()
        .map(|(name, value)| Fixed {
            name: name.clone(),
            value: *value,
        })
        .collect();
    fixed.sort_by(|a, b| a.name.cmp(&b.name));
    let header = crate::report::chart::ChartHeader {
        command: command_line(model, &o),
        model: m.name.clone(),
        variant: variant.clone(),
        grid: crate::report::chart::Grid {
            x: o.x.clone(),
            y: o.y.clone(),
        },
        fixed,
        filters: request.filters.clone(),
        resonances: problem.resonances.clone(),
        model_hash: format!("{:016x}", crate::model::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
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
