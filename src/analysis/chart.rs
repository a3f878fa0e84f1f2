//! A stability chart: the periodic orbit and its largest Floquet modulus at
//! every cell of a grid over one or two parameters, on every core.
//!
//! Pass 1 solves every cell from the requested start; pass 2 gives each
//! failed cell a second try from the orbit of its left neighbour in the same
//! row, rows in parallel and each row left to right, so the result does not
//! depend on the number of threads or their scheduling. Newton's limits are
//! the request's ([`super::orbit::SURVEY`], 12 iterations of at most 20 000
//! steps each at rtol 1e-12, unless given). A filter of the request marks
//! orbits found but left out (`filtered`); they get no second try, and a
//! filtered neighbour gives none.

use super::AnalysisError;
use super::orbit::{OrbitProblem, Period, Start};
use super::watch::{Unwatched, Watch};
use crate::expr::Expr;
use crate::numeric::floquet::Limits;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most cells a chart may have (10⁶: split larger sweeps).
pub const MAX_CELLS: usize = 1_000_000;

/// One swept parameter: its name and values (increasing).
///
/// ```
/// let a = pendula::Axis { name: "Omega".into(), from: 0.5, to: 2.0, n: 4 };
/// assert_eq!(a.values(), [0.5, 1.0, 1.5, 2.0]);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Axis {
    /// The parameter.
    pub name: String,
    /// From.
    pub from: f64,
    /// To.
    pub to: f64,
    /// Number of values, ≥ 2.
    pub n: usize,
}

impl Axis {
    /// The values from `from` to `to`, `n` of them, equally spaced.
    pub fn values(&self) -> Vec<f64> {
        (0..self.n)
            .map(|i| self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64)
            .collect()
    }
}

/// What a chart asks for.
///
/// ```
/// use pendula::analysis::{Period, Start};
/// use pendula::{Axis, ChartRequest};
/// // Mathieu's equation over a at q = 0.3, from rest, the forcing's period, two threads
/// let req = ChartRequest {
///     x: Axis { name: "a".into(), from: 0.0, to: 2.0, n: 5 },
///     y: None,
///     fixed: [("q".to_string(), 0.3)].into(),
///     period: Period::Forcing,
///     start: Start::Zero,
///     limits: pendula::analysis::SURVEY,
///     filters: Vec::new(),
///     threads: Some(2),
/// };
/// assert_eq!(req.x.values()[2], 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct ChartRequest {
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis (`None`: a one-parameter sweep).
    pub y: Option<Axis>,
    /// Every other parameter's value.
    pub fixed: HashMap<String, f64>,
    /// The period of the orbits.
    pub period: Period,
    /// Where Newton starts at every cell.
    pub start: Start,
    /// Newton's limits and the integration's tolerance ([`super::orbit::SURVEY`] by default).
    pub limits: Limits,
    /// Orbits left out (`filtered`): none unless given.
    pub filters: Vec<Filter>,
    /// Threads (`None`: one per core).
    pub threads: Option<usize>,
}

impl ChartRequest {
    /// A chart over `x` (and `y`) of equations with these `parameters`, the
    /// defaults besides: no fixed values yet, the forcing's period, from the
    /// series, [`super::orbit::SURVEY`]'s limits, no filters, one thread per
    /// core. Each axis must be a parameter, the two different, and the
    /// cells at most [`MAX_CELLS`].
    ///
    /// ```
    /// use pendula::{Axis, ChartRequest};
    /// let params = ["a".to_string(), "q".to_string()];
    /// let axis = |name: &str, n| Axis { name: name.into(), from: 0.0, to: 1.0, n };
    /// assert!(ChartRequest::new(&params, axis("a", 5), Some(axis("q", 4))).is_ok());
    /// let e = ChartRequest::new(&params, axis("a", 5), Some(axis("a", 4))).unwrap_err();
    /// assert_eq!(e.to_string(), "'a' is swept by the x axis already");
    /// ```
    pub fn new(parameters: &[String], x: Axis, y: Option<Axis>) -> Result<ChartRequest, AxisError> {
        for (a, which) in std::iter::once(&x)
            .zip([Which::X])
            .chain(y.iter().zip([Which::Y]))
        {
            if !parameters.contains(&a.name) {
                return Err(AxisError::NotParameter {
                    which,
                    name: a.name.clone(),
                    parameters: parameters.to_vec(),
                });
            }
        }
        if let Some(y) = &y
            && y.name == x.name
        {
            return Err(AxisError::Same {
                name: y.name.clone(),
            });
        }
        let cells = x.n * y.as_ref().map_or(1, |y| y.n);
        if cells > MAX_CELLS {
            return Err(AxisError::TooMany { cells });
        }
        Ok(ChartRequest {
            x,
            y,
            fixed: HashMap::new(),
            period: Period::Forcing,
            start: Start::Series,
            limits: super::orbit::SURVEY,
            filters: Vec::new(),
            threads: None,
        })
    }
}

/// Which axis of a chart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The horizontal one.
    X,
    /// The vertical one.
    Y,
}

/// Why a chart's axes are refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AxisError {
    /// An axis is not a parameter of the equations.
    #[error("'{name}' is not a parameter of the equations ({})", .parameters.join(", "))]
    NotParameter {
        /// The axis.
        which: Which,
        /// Its name.
        name: String,
        /// The parameters.
        parameters: Vec<String>,
    },
    /// The two axes sweep the same parameter.
    #[error("'{name}' is swept by the x axis already")]
    Same {
        /// The parameter.
        name: String,
    },
    /// More cells than one run computes.
    #[error("{cells} cells: at most {} in one run (split the sweep)", MAX_CELLS)]
    TooMany {
        /// The cells asked for.
        cells: usize,
    },
}

/// Which orbits a chart leaves out: found, but not the orbit the chart is
/// about (a coexisting one that the start fell onto).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Filter {
    /// An orbit with a state component at τ = 0 beyond this bound in
    /// modulus, an expression of the parameters (`--max-state`).
    MaxState(Expr),
    /// An orbit farther than this from its start at τ = 0, max norm
    /// (`--max-shift`).
    MaxShift(f64),
}

impl Filter {
    /// Whether the orbit `state` found from `guess` at `values` is left out.
    fn leaves_out(&self, values: &HashMap<String, f64>, guess: &[f64], state: &[f64]) -> bool {
        match self {
            Filter::MaxState(bound) => {
                let bound = bound
                    .eval(&super::orbit::with_pi(values))
                    .unwrap_or(f64::NAN);
                // a bound that cannot be evaluated leaves nothing in
                !state.iter().all(|y| y.abs() < bound)
            }
            Filter::MaxShift(d) => {
                let shift = state
                    .iter()
                    .zip(guess)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                shift.is_nan() || shift > *d
            }
        }
    }
}

/// A cell's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CellClass {
    /// No multiplier outside the unit circle (to 1e-6).
    Stable,
    /// A multiplier outside it.
    Unstable,
    /// An orbit found, but left out by a filter of the request.
    Filtered,
    /// No orbit found from either start.
    Failed,
}

/// One cell of a chart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Cell {
    /// The horizontal parameter's value.
    pub x: f64,
    /// The vertical one's (absent in a one-parameter sweep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
    /// The largest Floquet modulus (absent where the cell failed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_modulus: Option<f64>,
    /// The verdict.
    pub class: CellClass,
    /// The start that converged: `series`, `zero`, `given` or `neighbour`
    /// (`none` where the cell failed).
    pub start: String,
    /// The orbit's state at τ = 0 (empty where the cell failed).
    pub state: Vec<f64>,
}

/// A chart: its cells, rows of x at each y.
#[derive(Clone, Debug)]
pub struct Chart {
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Option<Axis>,
    /// `cells[j * nx + i]` at (xᵢ, yⱼ).
    pub cells: Vec<Cell>,
}

fn start_name(s: &Start) -> &'static str {
    match s {
        Start::Series => "series",
        Start::Zero => "zero",
        Start::State(_) | Start::Expressions(_) => "given",
    }
}

/// A cell left out of an interrupted batch (the batch is dropped).
fn skipped((x, y): (f64, Option<f64>), label: &str) -> Cell {
    Cell {
        x,
        y,
        max_modulus: None,
        class: CellClass::Failed,
        start: label.to_string(),
        state: Vec::new(),
    }
}

/// One cell from `start`.
fn solve_cell(
    problem: &OrbitProblem,
    req: &ChartRequest,
    (x, y): (f64, Option<f64>),
    start: &Start,
    label: &str,
) -> Cell {
    let mut values = req.fixed.clone();
    values.insert(req.x.name.clone(), x);
    if let (Some(a), Some(v)) = (&req.y, y) {
        values.insert(a.name.clone(), v);
    }
    let failed = Cell {
        x,
        y,
        max_modulus: None,
        class: CellClass::Failed,
        start: "none".into(),
        state: Vec::new(),
    };
    let run = || -> Result<Cell, AnalysisError> {
        let o = problem.solve(&values, &req.period, start, req.limits)?;
        let f = o.floquet;
        let class = if req
            .filters
            .iter()
            .any(|filter| filter.leaves_out(&values, &o.guess, &f.initial))
        {
            CellClass::Filtered
        } else if f.stable(1e-6) {
            CellClass::Stable
        } else {
            CellClass::Unstable
        };
        Ok(Cell {
            x,
            y,
            max_modulus: Some(f.largest()),
            class,
            start: label.to_string(),
            state: f.initial,
        })
    };
    run().unwrap_or(failed)
}

/// The chart of `req` (see the module doc). Every cell failed is an error.
///
/// ```
/// use pendula::analysis::{Axis, CellClass, ChartRequest, OrbitProblem, Period, Start, chart};
/// // Mathieu's x'' + (a - 2q cos 2t) x = 0: at q = 0.2, a = 0.1 and 0.4 lie
/// // between the tongues of a = 0 and a = 1 (stable), a = 1 inside (unstable)
/// let m = pendula::Model::load("derivations/mathieu.toml".as_ref()).unwrap();
/// let problem = OrbitProblem::new(&pendula::derive(&m, "exact", 0).unwrap()).unwrap();
/// let req = ChartRequest {
///     x: Axis { name: "a".into(), from: 0.1, to: 1.0, n: 4 },
///     y: None,
///     fixed: [("q".to_string(), 0.2)].into(),
///     period: Period::Forcing,
///     start: Start::Series,
///     limits: pendula::analysis::SURVEY,
///     filters: Vec::new(),
///     threads: Some(1),
/// };
/// let c = chart(&problem, &req).unwrap();
/// let classes: Vec<CellClass> = c.cells.iter().map(|cell| cell.class).collect();
/// assert_eq!(classes, [CellClass::Stable, CellClass::Stable, CellClass::Stable, CellClass::Unstable]);
/// ```
pub fn chart(problem: &OrbitProblem, req: &ChartRequest) -> Result<Chart, AnalysisError> {
    chart_watched(problem, req, &Unwatched)
}

/// [`chart`] telling `watch` of every cell done, and stopping with
/// [`AnalysisError::Interrupted`] soon after `watch` asks (the cells under
/// way finish; no other starts).
pub fn chart_watched(
    problem: &OrbitProblem,
    req: &ChartRequest,
    watch: &dyn Watch,
) -> Result<Chart, AnalysisError> {
    let rows: Vec<usize> = (0..req.y.as_ref().map_or(1, |a| a.n)).collect();
    let mut cells = Vec::new();
    stream_watched(problem, req, &rows, watch, |batch| {
        cells.extend_from_slice(batch);
        Ok::<(), AnalysisError>(())
    })?;
    if cells.iter().all(|c| c.class == CellClass::Failed) {
        return Err(AnalysisError::AllFailed { cells: cells.len() });
    }
    Ok(Chart {
        x: req.x.clone(),
        y: req.y.clone(),
        cells,
    })
}

/// The cells of the rows `rows` (indices of y values; 0 for a
/// one-parameter sweep), row after row in the order given, computed a batch
/// of rows at a time (about 8192 cells each, so that every core has work and
/// memory stays flat) and handed to `sink` in order: the path of [`chart`]
/// and of the command line's streamed documents. A row's cells do not depend
/// on the other rows (both passes work within a row), so a shard of a chart
/// computes some rows, and the rows of all shards are the chart.
pub fn stream<E>(
    problem: &OrbitProblem,
    req: &ChartRequest,
    rows: &[usize],
    sink: impl FnMut(&[Cell]) -> Result<(), E>,
) -> Result<(), E> {
    // never interrupted: no error to report
    batches(problem, req, rows, &Unwatched, sink).map(|_| ())
}

/// [`stream`] under a [`Watch`]: progress in cells of all `rows`, and
/// [`AnalysisError::Interrupted`] (the batch under way not handed to `sink`)
/// once `watch` asks.
pub fn stream_watched<E: From<AnalysisError>>(
    problem: &OrbitProblem,
    req: &ChartRequest,
    rows: &[usize],
    watch: &dyn Watch,
    sink: impl FnMut(&[Cell]) -> Result<(), E>,
) -> Result<(), E> {
    match batches(problem, req, rows, watch, sink)? {
        Some(interrupted) => Err(interrupted.into()),
        None => Ok(()),
    }
}

/// The batches of [`stream`]; `Some` when `watch` interrupted them.
fn batches<E>(
    problem: &OrbitProblem,
    req: &ChartRequest,
    rows: &[usize],
    watch: &dyn Watch,
    mut sink: impl FnMut(&[Cell]) -> Result<(), E>,
) -> Result<Option<AnalysisError>, E> {
    let per_batch = (8192 / req.x.n).max(1);
    let pool = pool(req);
    let count = Count {
        done: AtomicUsize::new(0),
        total: rows.len() * req.x.n,
        watch,
    };
    for batch in rows.chunks(per_batch) {
        let cells = chart_rows_in(&pool, problem, req, batch, &count);
        if watch.interrupted() {
            return Ok(Some(AnalysisError::Interrupted {
                done: count.done.load(Ordering::Relaxed),
                total: count.total,
            }));
        }
        sink(&cells)?;
    }
    Ok(None)
}

/// Cells done of a chart's total, told to a watch.
pub(crate) struct Count<'a> {
    done: AtomicUsize,
    total: usize,
    watch: &'a dyn Watch,
}

impl Count<'_> {
    fn one_done(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.watch.progress(done, self.total);
    }
}

/// The thread pool of a chart: `req.threads` threads (`None`: one per core).
pub fn pool(req: &ChartRequest) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(req.threads.unwrap_or(0))
        .thread_name(|i| format!("pendula-chart-{i}"))
        .build()
        .expect("a thread pool for the chart")
}

/// The cells of `rows` on a given pool (a caller computing rows batch after
/// batch builds its pool once).
pub(crate) fn chart_rows_in(
    pool: &rayon::ThreadPool,
    problem: &OrbitProblem,
    req: &ChartRequest,
    rows: &[usize],
    count: &Count<'_>,
) -> Vec<Cell> {
    let xs = req.x.values();
    let ys: Vec<Option<f64>> = match &req.y {
        Some(a) => a.values().into_iter().map(Some).collect(),
        None => vec![None],
    };
    let points: Vec<(f64, Option<f64>)> = rows
        .iter()
        .flat_map(|j| {
            let y = ys[*j];
            xs.iter().map(move |x| (*x, y))
        })
        .collect();
    use rayon::prelude::*;
    let label = start_name(&req.start);
    let first: Vec<Cell> = pool.install(|| {
        points
            .par_iter()
            .map(|pt| {
                // once interrupted, the cells left are skipped (and the batch dropped)
                if count.watch.interrupted() {
                    return skipped(*pt, label);
                }
                let cell = solve_cell(problem, req, *pt, &req.start, label);
                count.one_done();
                cell
            })
            .collect()
    });
    // pass 2: failed cells from their left neighbour's orbit, row by row
    let nx = xs.len();
    let rows: Vec<Vec<Cell>> = pool.install(|| {
        first
            .par_chunks(nx)
            .map(|row| {
                let mut row = row.to_vec();
                for i in 1..row.len() {
                    if row[i].class == CellClass::Failed
                        && matches!(row[i - 1].class, CellClass::Stable | CellClass::Unstable)
                        && !count.watch.interrupted()
                    {
                        let from = Start::State(row[i - 1].state.clone());
                        row[i] = solve_cell(problem, req, (row[i].x, row[i].y), &from, "neighbour");
                    }
                }
                row
            })
            .collect()
    });
    rows.into_iter().flatten().collect()
}
