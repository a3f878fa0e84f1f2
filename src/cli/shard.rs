//! A chart from its plan, without Symbolica (`pendula chart --plan PLAN
//! [--shard I/N]`), and the join of the shards' parts (`pendula merge`) into
//! the document an unsharded run writes, byte for byte.

use super::args::ChartFormat;
use super::args::ChartOutput as Output;
use super::errors::analysis_error;
use super::option_error;
use super::sink::open;
use super::sink::{Sink, stream_rows};
use super::values::period;
use crate::analysis::ChartRequest;
use crate::error::Result;
use crate::report::chart::{PartJson, PlanJson, Shard, cells_json_open};
use std::path::{Path, PathBuf};

/// Read a plan and check that this pendula and the model file fit it.
fn load_plan(path: &Path) -> Result<(PlanJson, String)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| option_error("--plan", format!("{}: cannot read it: {e}", path.display())))?;
    let plan: PlanJson = serde_json::from_str(&text).map_err(|e| {
        option_error(
            "--plan",
            format!(
                "{}: not a plan of `pendula chart --prepare`: {e}",
                path.display()
            ),
        )
    })?;
    let version = env!("CARGO_PKG_VERSION");
    if plan.header.version != version {
        return Err(option_error(
            "--plan",
            format!(
                "{}: written by pendula {}, this is pendula {version}: prepare it again",
                path.display(),
                plan.header.version
            ),
        ));
    }
    // the model file as it is now, where the plan says it was (a shard on
    // another machine without it runs from the plan alone)
    if let Ok(source) = std::fs::read_to_string(&plan.model_file) {
        let now = format!("{:016x}", crate::model::source_hash(&source));
        if now != plan.header.model_hash {
            return Err(option_error(
                "--plan",
                format!(
                    "{}: {} has changed since the plan was written: prepare it again",
                    path.display(),
                    plan.model_file
                ),
            ));
        }
    }
    let hash = format!("{:016x}", crate::model::source_hash(&text));
    Ok((plan, hash))
}

/// `pendula chart --plan PLAN [--shard I/N]`.
pub(super) fn run(
    path: &Path,
    shard: Option<Shard>,
    threads: Option<usize>,
    output: Output,
) -> Result<()> {
    let (plan, hash) = load_plan(path)?;
    let problem = plan
        .problem
        .problem()
        .map_err(|e| analysis_error(path, e))?;
    let request = ChartRequest {
        x: plan.header.grid.x.clone(),
        y: plan.header.grid.y.clone(),
        fixed: plan
            .header
            .fixed
            .iter()
            .map(|f| (f.name.clone(), f.value))
            .collect(),
        period: period(plan.period.as_deref(), &problem.params)?,
        start: plan.start.clone(),
        limits: plan.limits,
        filters: plan.header.filters.clone(),
        threads,
    };
    let ny = request.y.as_ref().map_or(1, |a| a.n);
    let Some(shard) = shard else {
        let mut sink = open(&plan.header, &problem.state, &output)?;
        stream_rows(&problem, &request, &(0..ny).collect::<Vec<_>>(), &mut sink)?;
        return sink.finish(&plan.header, &output, Some(&path.display().to_string()));
    };
    if output.plot.is_some() {
        return Err(option_error(
            "--plot",
            "a part is not a chart: plot the merged chart (`pendula merge ... --plot FILE`)",
        ));
    }
    if output.format != ChartFormat::Json {
        return Err(option_error(
            "--format",
            "a part is JSON: give the format to `pendula merge`",
        ));
    }
    let rows = shard.rows(ny);
    let part = PartJson {
        plan: hash,
        header: plan.header.clone(),
        state: problem.state.clone(),
        shard,
        rows: rows.clone(),
        cells: Vec::new(),
    };
    let mut sink = Sink::open(
        cells_json_open(&part),
        String::new(),
        problem.state.len(),
        &output,
    )?;
    stream_rows(&problem, &request, &rows, &mut sink)?;
    sink.finish(&plan.header, &output, None)
}

/// `pendula merge PART...`: the parts of one plan, every shard once, joined.
pub(super) fn merge(parts: &[PathBuf], output: Output) -> Result<()> {
    let mut read: Vec<(PathBuf, PartJson)> = Vec::new();
    for p in parts {
        let text = std::fs::read_to_string(p)
            .map_err(|e| option_error("PART", format!("{}: cannot read it: {e}", p.display())))?;
        let part: PartJson = serde_json::from_str(&text).map_err(|e| {
            option_error(
                "PART",
                format!("{}: not a part of a sharded chart: {e}", p.display()),
            )
        })?;
        read.push((p.clone(), part));
    }
    let (first_path, first) = &read[0];
    for (p, part) in &read[1..] {
        if part.plan != first.plan || part.header != first.header {
            return Err(option_error(
                "PART",
                format!(
                    "{} and {} are parts of different plans",
                    first_path.display(),
                    p.display()
                ),
            ));
        }
        if part.shard.count != first.shard.count {
            return Err(option_error(
                "PART",
                format!(
                    "{} is a shard of {}, {} of {}: shard the plan one way",
                    first_path.display(),
                    first.shard.count,
                    p.display(),
                    part.shard.count
                ),
            ));
        }
    }
    let count = first.shard.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (k, (p, part)) in read.iter().enumerate() {
        let slot = &mut by_index[part.shard.index - 1];
        if let Some(other) = *slot {
            return Err(option_error(
                "PART",
                format!(
                    "shard {}/{count} is given twice: {} and {}",
                    part.shard.index,
                    read[other].0.display(),
                    p.display()
                ),
            ));
        }
        *slot = Some(k);
    }
    let missing: Vec<String> = (1..=count)
        .filter(|i| by_index[i - 1].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(option_error(
            "PART",
            format!(
                "missing shard{} {}",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", ")
            ),
        ));
    }
    let header = &first.header;
    let (nx, ny) = (header.grid.x.n, header.grid.y.as_ref().map_or(1, |a| a.n));
    let mut sink = open(header, &first.state, &output)?;
    for j in 0..ny {
        let (p, part) = &read[by_index[j % count].expect("every shard is there")];
        let r = j / count;
        if part.rows.get(r) != Some(&j) || part.cells.len() != part.rows.len() * nx {
            return Err(option_error(
                "PART",
                format!(
                    "{}: its rows are not those of shard {}/{count}",
                    p.display(),
                    part.shard.index
                ),
            ));
        }
        sink.push(&part.cells[r * nx..(r + 1) * nx])?;
    }
    sink.finish(header, &output, Some(&first_path.display().to_string()))
}
