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
    /// Every parameter that is not swept, by name.
    pub fixed: Vec<Fixed>,
    /// The orbits left out (class `filtered`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub filters: Vec<crate::analysis::Filter>,
    /// The resonant denominators of the closed-form series (the start):
    /// where one vanishes the series has a pole (marked on the figure).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub resonances: Vec<crate::analysis::orbit::Denominator>,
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

impl Fixed {
    /// Values sorted by name, as documents list them.
    pub fn sorted(values: &std::collections::HashMap<String, f64>) -> Vec<Fixed> {
        let mut v: Vec<Fixed> = values
            .iter()
            .map(|(name, value)| Fixed {
                name: name.clone(),
                value: *value,
            })
            .collect();
        v.sort_by(|a, b| a.name.cmp(&b.name));
        v
    }
}

/// The header of a chart's document: `command` the command line that asks
/// it (documents quote it), the grid, the fixed values, the filters and the
/// resonances of the series the cells start from.
pub fn header(
    m: &crate::model::Model,
    variant: &str,
    request: &crate::analysis::ChartRequest,
    problem: &crate::analysis::PortableProblem,
    command: String,
) -> ChartHeader {
    ChartHeader {
        command,
        model: m.name.clone(),
        variant: variant.to_string(),
        grid: Grid {
            x: request.x.clone(),
            y: request.y.clone(),
        },
        fixed: Fixed::sorted(&request.fixed),
        filters: request.filters.clone(),
        resonances: problem.resonances.clone(),
        model_hash: format!("{:016x}", crate::model::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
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
    /// `--period` as given (absent: the forcing period).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<String>,
    /// Where Newton starts at every cell.
    pub start: crate::analysis::Start,
    /// Newton's limits and the integration's tolerance.
    pub limits: crate::numeric::floquet::Limits,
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
    let mut o = csv_head(&chart.x, chart.y.as_ref(), state);
    for c in &chart.cells {
        o += &csv_row(c, state.len());
    }
    o
}

/// The CSV's header line.
pub fn csv_head(x: &Axis, y: Option<&Axis>, state: &[String]) -> String {
    let mut head = vec![x.name.clone()];
    if let Some(y) = y {
        head.push(y.name.clone());
    }
    head.extend(["max_modulus", "class", "start"].map(String::from));
    head.extend(state.iter().cloned());
    head.join(",") + "\n"
}

/// One cell's CSV line (`state` values of a model with `n` of them).
pub fn csv_row(c: &crate::analysis::Cell, n: usize) -> String {
    let mut row = vec![format!("{:e}", c.x)];
    if let Some(y) = c.y {
        row.push(format!("{y:e}"));
    }
    row.push(c.max_modulus.map_or(String::new(), |m| format!("{m:e}")));
    row.push(
        match c.class {
            CellClass::Stable => "stable",
            CellClass::Unstable => "unstable",
            CellClass::Filtered => "filtered",
            CellClass::Failed => "failed",
        }
        .into(),
    );
    row.push(c.start.clone());
    if c.state.is_empty() {
        row.extend(std::iter::repeat_n(String::new(), n));
    } else {
        row.extend(c.state.iter().map(|v| format!("{v:e}")));
    }
    row.join(",") + "\n"
}

/// A JSON document whose last field is `cells`, written cell by cell: the
/// text of `doc` (whose `cells` is empty) up to the opening bracket. Then
/// [`cells_json_item`] for each cell and [`CELLS_JSON_END`]; together they
/// are [`crate::report::json_text`] of the document with its cells, byte for
/// byte.
pub fn cells_json_open<T: Serialize>(doc: &T) -> String {
    let text = crate::report::json_text(doc);
    let open = text
        .strip_suffix("[]\n}\n")
        .expect("a document ending with an empty `cells`");
    open.to_string() + "["
}

/// One cell of a streamed document (see [`cells_json_open`]); `first` for
/// the first cell.
pub fn cells_json_item(c: &crate::analysis::Cell, first: bool) -> String {
    let text = serde_json::to_string_pretty(c).expect("cells serialize");
    let mut o = String::from(if first { "\n" } else { ",\n" });
    for (k, line) in text.lines().enumerate() {
        if k > 0 {
            o.push('\n');
        }
        o += "    ";
        o += line;
    }
    o
}

/// The end of a streamed document after its last cell.
pub const CELLS_JSON_END: &str = "\n  ]\n}\n";

/// The chart as a figure: the largest modulus per cell, filtered cells
/// light, failed cells dark (no marks or curves: see [`resonance_zeros`]).
#[cfg(feature = "figures")]
pub fn figure(chart: &Chart, title: String) -> StabilityChart {
    let xs = chart.x.values();
    let ys = chart.y.as_ref().map_or(vec![0.0], |a| a.values());
    let values = chart
        .cells
        .chunks(xs.len())
        .map(|row| {
            row.iter()
                .map(|c| match (c.class, c.max_modulus) {
                    (CellClass::Filtered, _) => StabilityCell::Filtered,
                    (_, Some(m)) => StabilityCell::Modulus(m),
                    (_, None) => StabilityCell::Failed,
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
        curves: Vec::new(),
        values,
        filtered_means: "filtered".into(),
    }
}

/// What the filters leave out, for a legend (empty without filters).
pub fn filtered_means(filters: &[crate::analysis::Filter]) -> String {
    use crate::analysis::Filter;
    let parts: Vec<String> = filters
        .iter()
        .map(|f| match f {
            Filter::MaxState(e) => format!("a state component beyond {e}"),
            Filter::MaxShift(d) => format!("farther than {d} from its start"),
        })
        .collect();
    match parts.is_empty() {
        true => String::new(),
        false => format!("left out: {}", parts.join(" or ")),
    }
}

/// Where each distinct resonant denominator of `header` vanishes on the
/// chart's plane: the sign changes of Dₙ between neighbouring points of a
/// grid four times finer than the chart's, along its rows and its columns,
/// placed by linear interpolation (a one-parameter sweep: the points on its
/// axis, at y = 0). A denominator without a zero in the chart is left out.
pub fn resonance_zeros(header: &ChartHeader) -> Vec<(String, Vec<(f64, f64)>)> {
    let fine = |a: &Axis| {
        Axis {
            n: 4 * (a.n - 1) + 1,
            ..a.clone()
        }
        .values()
    };
    let xs = fine(&header.grid.x);
    let ys = header.grid.y.as_ref().map_or(vec![0.0], fine);
    let mut env: std::collections::HashMap<String, f64> = header
        .fixed
        .iter()
        .map(|f| (f.name.clone(), f.value))
        .collect();
    env.insert("pi".into(), std::f64::consts::PI);
    let mut out: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in &header.resonances {
        if out.iter().any(|(t, _)| *t == r.denominator) {
            continue;
        }
        let Ok(e) = crate::expr::parse(&r.denominator) else {
            continue;
        };
        let mut at = |x: f64, y: f64| {
            env.insert(header.grid.x.name.clone(), x);
            if let Some(a) = &header.grid.y {
                env.insert(a.name.clone(), y);
            }
            e.eval(&env).unwrap_or(f64::NAN)
        };
        let d: Vec<Vec<f64>> = ys
            .iter()
            .map(|y| xs.iter().map(|x| at(*x, *y)).collect())
            .collect();
        let mut points = Vec::new();
        let cross = |a: f64, b: f64| a.is_finite() && b.is_finite() && (a == 0.0 || a * b < 0.0);
        for (j, row) in d.iter().enumerate() {
            for i in 1..xs.len() {
                if cross(row[i - 1], row[i]) {
                    let t = row[i - 1] / (row[i - 1] - row[i]);
                    points.push((xs[i - 1] + t * (xs[i] - xs[i - 1]), ys[j]));
                }
            }
        }
        for i in 0..xs.len() {
            for j in 1..ys.len() {
                let (a, b) = (d[j - 1][i], d[j][i]);
                if cross(a, b) {
                    let t = a / (a - b);
                    points.push((xs[i], ys[j - 1] + t * (ys[j] - ys[j - 1])));
                }
            }
        }
        if !points.is_empty() {
            out.push((r.denominator.clone(), points));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Cell;

    fn cells() -> Vec<Cell> {
        let cell = |x: f64, y: Option<f64>, m: Option<f64>, state: Vec<f64>| Cell {
            x,
            y,
            max_modulus: m,
            class: if m.is_some() {
                CellClass::Stable
            } else {
                CellClass::Failed
            },
            start: if m.is_some() { "series" } else { "none" }.into(),
            state,
        };
        vec![
            cell(0.1, Some(2.0), Some(1.0), vec![0.25, -1e-300]),
            cell(0.2, Some(2.0), None, vec![]),
            cell(0.3, None, Some(1.5), vec![3.0, 4.5]),
        ]
    }

    fn header() -> ChartHeader {
        let axis = |name: &str| Axis {
            name: name.into(),
            from: 0.0,
            to: 1.0,
            n: 2,
        };
        ChartHeader {
            command: "pendula chart m.toml --x a=0:1:2".into(),
            model: "m".into(),
            variant: "exact".into(),
            grid: Grid {
                x: axis("a"),
                y: Some(axis("b")),
            },
            fixed: vec![Fixed {
                name: "c".into(),
                value: 0.5,
            }],
            filters: Vec::new(),
            resonances: Vec::new(),
            model_hash: "0123456789abcdef".into(),
            version: "0.1.0".into(),
        }
    }

    /// The streamed text of a document, cell by cell.
    fn streamed(open: String, cells: &[Cell]) -> String {
        let mut o = open;
        for (i, c) in cells.iter().enumerate() {
            o += &cells_json_item(c, i == 0);
        }
        o + CELLS_JSON_END
    }

    #[test]
    fn a_streamed_chart_is_the_serialised_chart_byte_for_byte() {
        let cells = cells();
        let whole = crate::report::json_text(&ChartJson {
            header: header(),
            cells: &cells,
        });
        let open = cells_json_open(&ChartJson {
            header: header(),
            cells: &[],
        });
        assert_eq!(streamed(open, &cells), whole);
    }

    #[test]
    fn a_streamed_part_is_the_serialised_part_byte_for_byte() {
        let part = |cells: Vec<Cell>| PartJson {
            plan: "00ff".into(),
            header: header(),
            state: vec!["q".into(), "q_t".into()],
            shard: Shard { index: 2, count: 3 },
            rows: vec![1, 4],
            cells,
        };
        let whole = crate::report::json_text(&part(cells()));
        assert_eq!(
            streamed(cells_json_open(&part(Vec::new())), &cells()),
            whole
        );
    }

    #[test]
    fn the_csv_is_its_head_and_one_row_per_cell() {
        let chart = Chart {
            x: header().grid.x,
            y: header().grid.y,
            cells: cells()[..2].to_vec(),
        };
        let state = ["q".to_string(), "q_t".to_string()];
        assert_eq!(
            csv(&chart, &state),
            "a,b,max_modulus,class,start,q,q_t\n1e-1,2e0,1e0,stable,series,2.5e-1,-1e-300\n2e-1,2e0,,failed,none,,\n"
        );
    }
}
