//! The documents of `pendula chart`: JSON `{"header", "cells"}`, CSV one row
//! per cell, and the heat map of the largest Floquet modulus.

use crate::analysis::{Axis, CellClass, Chart};
#[cfg(feature = "figures")]
use crate::report::figures::{StabilityCell, StabilityChart};
use serde::{Deserialize, Serialize};

/// What a chart was computed from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ChartHeader {
    /// The command line that computed it (without `--out`, `--plot`, `--format`).
    pub command: String,
    /// The model's name.
    pub model: String,
    /// The variant.
    pub variant: String,
    /// The grid: the swept parameters.
    pub grid: Grid,
    /// FNV-1a hash of the model file (hex).
    pub model_hash: String,
    /// The pendula version.
    pub version: String,
}

/// The swept parameters of a chart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Grid {
    /// Horizontal.
    pub x: Axis,
    /// Vertical (absent in a one-parameter sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<Axis>,
}

/// The JSON document of a chart.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ChartJson<'a> {
    /// What it was computed from.
    pub header: ChartHeader,
    /// Every cell, rows of x at each y.
    pub cells: &'a [crate::analysis::Cell],
}

/// A parameter held fixed over the chart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Fixed {
    /// The parameter.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// The plan of a chart (`pendula chart … --prepare PLAN`): everything a
/// shard needs to compute its rows without Symbolica, on any machine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PlanJson {
    /// The chart's header: the command (without `--prepare`), the grid, the
    /// model's hash and the pendula version the plan needs.
    pub header: ChartHeader,
    /// The model file's absolute path when the plan was written (a shard
    /// that finds it changed refuses to run).
    pub model_file: String,
    /// Every parameter that is not swept, by name.
    pub fixed: Vec<Fixed>,
    /// `--period` as given (absent: the forcing period).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<String>,
    /// Where Newton starts at every cell.
    pub start: crate::analysis::Start,
    /// The orbit problem: the right-hand side and the series start in the
    /// portable form, the forcing period.
    pub problem: crate::analysis::PortableProblem,
}

/// Shard `index` of `count`: the rows (y values, from 0) `index - 1`,
/// `index - 1 + count`, ….
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Shard {
    /// From 1 to `count`.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
}

impl Shard {
    /// The rows of this shard among `rows` rows.
    pub fn rows(&self, rows: usize) -> Vec<usize> {
        (self.index - 1..rows).step_by(self.count).collect()
    }
}

/// The part a shard writes (`pendula chart --plan PLAN --shard I/N`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PartJson {
    /// FNV-1a hash of the plan file (hex): parts of one plan share it.
    pub plan: String,
    /// The chart's header, as in the plan.
    pub header: ChartHeader,
    /// The model's state names (the columns of the CSV).
    pub state: Vec<String>,
    /// Which shard this is.
    pub shard: Shard,
    /// The rows computed, in order.
    pub rows: Vec<usize>,
    /// Their cells, row after row.
    pub cells: Vec<crate::analysis::Cell>,
}

/// The CSV: the swept names, `max_modulus`, `class`, `start`, then the state
/// by the model's state names (empty fields where a cell failed).
pub fn csv(chart: &Chart, state: &[String]) -> String {
    let mut head = vec![chart.x.name.clone()];
    if let Some(y) = &chart.y {
        head.push(y.name.clone());
    }
    head.extend(["max_modulus", "class", "start"].map(String::from));
    head.extend(state.iter().cloned());
    let mut o = head.join(",") + "\n";
    for c in &chart.cells {
        let mut row = vec![format!("{:e}", c.x)];
        if let Some(y) = c.y {
            row.push(format!("{y:e}"));
        }
        row.push(c.max_modulus.map_or(String::new(), |m| format!("{m:e}")));
        row.push(
            match c.class {
                CellClass::Stable => "stable",
                CellClass::Unstable => "unstable",
                CellClass::Failed => "failed",
            }
            .into(),
        );
        row.push(c.start.clone());
        if c.state.is_empty() {
            row.extend(std::iter::repeat_n(String::new(), state.len()));
        } else {
            row.extend(c.state.iter().map(|v| format!("{v:e}")));
        }
        o += &(row.join(",") + "\n");
    }
    o
}

/// The chart as a figure: the largest modulus per cell, failed cells dark.
#[cfg(feature = "figures")]
pub fn figure(chart: &Chart, title: String) -> StabilityChart {
    let xs = chart.x.values();
    let ys = chart.y.as_ref().map_or(vec![0.0], |a| a.values());
    let values = chart
        .cells
        .chunks(xs.len())
        .map(|row| {
            row.iter()
                .map(|c| match c.max_modulus {
                    Some(m) => StabilityCell::Modulus(m),
                    None => StabilityCell::Failed,
                })
                .collect()
        })
        .collect();
    StabilityChart {
        title,
        x: xs,
        y: ys,
        axes: (
            chart.x.name.clone(),
            chart
                .y
                .as_ref()
                .map_or("(one-parameter sweep)".into(), |a| a.name.clone()),
        ),
        marks: Vec::new(),
        values,
        filtered_means: "filtered (none in a chart)".into(),
    }
}
