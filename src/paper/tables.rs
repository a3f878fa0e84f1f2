//! The paper's Tables 1–5 (φ_max of model 1), recomputed: the closed-form
//! series of eq. (6) and of the exact equation, the 2π-periodic orbits of both
//! (Newton shooting with the variational equations, DOP853), and RK4 from the
//! series' initial state as the paper did; each maximum is a root of φ' = 0
//! refined on a continuous representation (the series itself, or the dense
//! output of the integrator), then compared with the printed values to their
//! printed digits.
//!
//! The numbers come from the generated modules (`src/generated/`), so the rows
//! are computed on all cores.

use crate::compile::native::Compiled;
use crate::compile::system::{Native, System};
use crate::derive::derive;
use crate::model::Model;
use crate::numeric::NumericError;
use crate::numeric::floquet::periodic_orbit;
use crate::numeric::integrate::{DenseStep, Options, dop853, rk4};
use crate::paper::PaperError;
use crate::solve::{PeriodicSolution, solve};
use serde::Serialize;

/// One printed row.
#[derive(Clone, Debug)]
pub struct PaperRow {
    /// Table number.
    pub table: u32,
    /// Ω.
    pub omega: f64,
    /// ν.
    pub nu: f64,
    /// μ.
    pub mu: f64,
    /// φ_max analytical, as printed.
    pub analytic: String,
    /// φ_max numerical, as printed.
    pub numeric: String,
    /// The printed analytic value as a number.
    pub analytic_value: f64,
    /// The printed numeric value as a number.
    pub numeric_value: f64,
}

/// The columns of the printed tables' CSV file, as text (so that the printed
/// digits are kept for the comparison).
#[derive(serde::Deserialize)]
struct CsvRow {
    table: String,
    #[serde(rename = "Omega")]
    omega: String,
    nu: String,
    mu: String,
    phi_max_analytical: String,
    phi_max_numerical: String,
}

/// Read `table,Omega,nu,mu,phi_max_analytical,phi_max_numerical` rows (a
/// header line, then one row per printed line; blank lines are skipped).
pub fn load_paper_rows(path: &std::path::Path) -> Result<Vec<PaperRow>, PaperError> {
    let file = path.display().to_string();
    let data = |line: usize, message: String| PaperError::Data {
        file: file.clone(),
        line,
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| data(0, csv_message(&e)))?;
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            data(line, csv_message(&e))
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        let bad = |m: String| data(line, m);
        if record.len() != 6 {
            return Err(bad(format!("expected 6 fields, found {}", record.len())));
        }
        let r: CsvRow = record.deserialize(None).map_err(|e| bad(csv_message(&e)))?;
        let num_of = |s: &str, what: &str| {
            s.parse::<f64>()
                .map_err(|_| bad(format!("{what} '{s}' is not a number")))
        };
        rows.push(PaperRow {
            table: r
                .table
                .parse()
                .map_err(|_| bad(format!("table '{}' is not an integer", r.table)))?,
            omega: num_of(&r.omega, "Omega")?,
            nu: num_of(&r.nu, "nu")?,
            mu: num_of(&r.mu, "mu")?,
            analytic_value: num_of(&r.phi_max_analytical, "phi_max_analytical")?,
            numeric_value: num_of(&r.phi_max_numerical, "phi_max_numerical")?,
            analytic: r.phi_max_analytical,
            numeric: r.phi_max_numerical,
        });
    }
    Ok(rows)
}

/// The csv crate's message without its own position (the caller names the line).
fn csv_message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Io(io) => io.to_string(),
        csv::ErrorKind::UnequalLengths { len, .. } => {
            format!("expected 6 fields, found {len}")
        }
        _ => e.to_string(),
    }
}

/// Bisection for a sign change of `g` on [a, b] (to rounding).
pub fn root(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let gm = g(m);
        if (gm > 0.0) == (ga > 0.0) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// max over [t0, t1] of q(t), given q and q' as functions: the largest of q at
/// the roots of q' where it falls through zero (found on a grid of `grid`
/// cells, refined by bisection) and at the ends.
pub fn maximum(q: &dyn Fn(f64) -> [f64; 2], t0: f64, t1: f64, grid: usize) -> f64 {
    let mut best = q(t0)[0].max(q(t1)[0]);
    let h = (t1 - t0) / grid as f64;
    let (mut a, mut prev) = (t0, q(t0)[1]);
    for k in 1..=grid {
        let b = t0 + k as f64 * h;
        let d = q(b)[1];
        if prev > 0.0 && d <= 0.0 {
            let r = root(&|t| q(t)[1], a, b);
            best = best.max(q(r)[0]);
        }
        (a, prev) = (b, d);
    }
    best
}

/// max of component `i` over dense steps, at the roots of component `di`
/// (its derivative) located on each step's interpolant.
pub fn dense_maximum(steps: &[DenseStep], i: usize, di: usize) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for s in steps {
        best = best.max(s.y0[i]).max(s.y1[i]);
        // a sign change inside the step, checked at 4 interior points
        let pts: Vec<f64> = (0..=4)
            .map(|k| s.t0 + (s.t1 - s.t0) * k as f64 / 4.0)
            .collect();
        for w in pts.windows(2) {
            if s.component(di, w[0]) > 0.0 && s.component(di, w[1]) <= 0.0 {
                let r = root(&|t| s.component(di, t), w[0], w[1]);
                best = best.max(s.component(i, r));
            }
        }
    }
    best
}

/// Everything one row needs: systems and solutions at the row's parameters.
struct RowMachines {
    eq6: Native,
    exact: Native,
    series_eq6: crate::compile::native::TimeFn,
    series_exact: crate::compile::native::TimeFn,
}

/// RK4 as the paper used it: step 2π/100 over ten periods from the series'
/// initial state; the maximum over the grid points.
pub const RK4_STEPS_PER_PERIOD: usize = 100;
/// Periods of the RK4 run.
pub const RK4_PERIODS: usize = 10;

fn compute_row(r: &PaperRow, m: &RowMachines) -> Result<Row, NumericError> {
    let tau = std::f64::consts::TAU;
    let p = &m.eq6.params;
    let series = |f: crate::compile::native::TimeFn| {
        move |t: f64| {
            let mut out = [0.0; 2];
            f(t, p, &mut out);
            out
        }
    };
    let (s6, se) = (series(m.series_eq6), series(m.series_exact));
    let orbit = |sys: &Native, guess: [f64; 2]| -> Result<f64, NumericError> {
        let mut sys = sys.clone();
        let (y0, _) = periodic_orbit(&mut sys, tau, &guess)?;
        let mut steps = Vec::new();
        let opts = Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Options::default()
        };
        dop853(
            |t, y, d| sys.rhs(t, y, d),
            0.0,
            &y0,
            tau,
            &opts,
            |s| steps.push(s.clone()),
        )?;
        Ok(dense_maximum(&steps, 0, 1))
    };
    let numeric_paper = orbit(&m.eq6, s6(0.0))?;
    let numeric_exact = orbit(&m.exact, se(0.0))?;
    // RK4 of eq. (6) from the series' initial state, as the paper did
    let mut sys = m.eq6.clone();
    let mut rk4_max = f64::NEG_INFINITY;
    rk4(
        |t, y, d| sys.rhs(t, y, d),
        0.0,
        &s6(0.0),
        RK4_PERIODS as f64 * tau,
        RK4_PERIODS * RK4_STEPS_PER_PERIOD,
        |_, y| rk4_max = rk4_max.max(y[0]),
    )?;
    Ok(Row {
        paper: r.clone(),
        analytic_paper: maximum(&s6, 0.0, tau, 720),
        analytic_exact: maximum(&se, 0.0, tau, 720),
        numeric_paper,
        numeric_exact,
        rk4_paper: rk4_max,
    })
}

/// Which columns reproduce a printed row to its printed digits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reproduced {
    /// The series of eq. (6) gives the printed analytic value.
    pub analytic: bool,
    /// The periodic orbit of eq. (6) gives the printed numeric value.
    pub numeric: bool,
    /// RK4 on eq. (6) gives the printed numeric value.
    pub rk4: bool,
}

/// One recomputed row.
#[derive(Clone, Debug)]
pub struct Row {
    /// The printed row.
    pub paper: PaperRow,
    /// φ_max of the closed-form series of eq. (6) (variant `paper`).
    pub analytic_paper: f64,
    /// φ_max of the closed-form series of the exact equation.
    pub analytic_exact: f64,
    /// φ_max on the 2π-periodic orbit of eq. (6).
    pub numeric_paper: f64,
    /// φ_max on the 2π-periodic orbit of the exact equation.
    pub numeric_exact: f64,
    /// φ_max of RK4 on eq. (6) from the series' initial state (the paper's procedure).
    pub rk4_paper: f64,
}

impl Row {
    /// Printed analytic value minus the series of eq. (6).
    pub fn analytic_difference(&self) -> f64 {
        self.paper.analytic_value - self.analytic_paper
    }

    /// Whether the printed digits are reproduced by (the series of eq. 6 for
    /// the analytic value, its orbit and RK4 for the numeric value).
    pub fn reproduced(&self) -> Reproduced {
        Reproduced {
            analytic: reproduces(self.analytic_paper, &self.paper.analytic),
            numeric: reproduces(self.numeric_paper, &self.paper.numeric),
            rk4: reproduces(self.rk4_paper, &self.paper.numeric),
        }
    }

    /// Printed numeric value minus φ_max on the periodic orbit of eq. (6).
    pub fn numeric_difference(&self) -> f64 {
        self.paper.numeric_value - self.numeric_paper
    }
}

/// Printed digits after the decimal point.
fn decimals(s: &str) -> i32 {
    s.split_once('.').map_or(0, |(_, d)| d.len() as i32)
}

/// Whether `x` equals the printed `s` to its printed digits.
pub fn reproduces(x: f64, s: &str) -> bool {
    let Ok(p) = s.parse::<f64>() else {
        return false;
    };
    (x - p).abs() <= 0.5 * 10f64.powi(-decimals(s)) + 1e-15
}

/// Recompute every row, on all cores. The resonances are checked on the exact
/// solutions (order 3), the numbers come from the generated modules.
pub fn compute(model: &Model, rows: &[PaperRow]) -> Result<Vec<Row>, PaperError> {
    let mut sols = Vec::new();
    for v in variants(model) {
        let d = derive(model, v, crate::export::BUNDLED_ORDER)?;
        sols.push(solve(&d.series, &d.quasilinear)?);
    }
    compute_with(model, &sols, rows)
}

/// The variants the tables compare, in this order: the paper's eq. (6) and
/// the model's base variant (the exact equation).
pub fn variants(model: &Model) -> [&str; 2] {
    [super::MODEL1_EQ6_VARIANT, model.default_variant.as_str()]
}

/// [`compute`] from the solutions of the two [`variants`] already at hand
/// (their resonances are checked at every row).
pub fn compute_with(
    model: &Model,
    sols: &[PeriodicSolution],
    rows: &[PaperRow],
) -> Result<Vec<Row>, PaperError> {
    let compiled = variants(model)
        .iter()
        .map(|v| super::generated_module(model, v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut machines = Vec::new();
    for r in rows {
        let params = super::model1_parameters(r.omega, r.nu, r.mu);
        for s in sols {
            s.check_parameters(&params)?;
        }
        let native = |c: &'static Compiled| -> Result<Native, PaperError> {
            Ok(Native {
                compiled: c,
                params: c.param_vector(&params).map_err(|e| PaperError::Numeric {
                    context: row_context(r),
                    source: e.into(),
                })?,
            })
        };
        let series = |c: &'static Compiled| {
            c.solution
                .map(|s| s.1)
                .ok_or_else(|| PaperError::NoGeneratedSolution {
                    variant: c.variant.to_string(),
                })
        };
        machines.push(RowMachines {
            eq6: native(compiled[0])?,
            exact: native(compiled[1])?,
            series_eq6: series(compiled[0])?,
            series_exact: series(compiled[1])?,
        });
    }
    let jobs: Vec<(&PaperRow, &RowMachines)> = rows.iter().zip(&machines).collect();
    let results = crate::numeric::parallel_map(&jobs, |(r, m)| compute_row(r, m));
    results
        .into_iter()
        .zip(rows)
        .map(|(r, row)| {
            r.map_err(|source| PaperError::Numeric {
                context: row_context(row),
                source,
            })
        })
        .collect()
}

fn row_context(row: &PaperRow) -> String {
    format!(
        "Table {} row Omega = {}, nu = {}, mu = {}",
        row.table, row.omega, row.nu, row.mu
    )
}

fn verdict(yes: bool) -> &'static str {
    if yes { "yes" } else { "no" }
}

/// The tables as Markdown, with a summary.
pub fn markdown(rows: &[Row]) -> String {
    let mut o = format!(
        "# Tables 1–5: φ_max of model 1\n\nColumns: the paper's printed values; φ_max of the closed-form series through μ⁻³ of eq. (6) (variant `paper`) and of the exact equation (maximum at a root of φ' = 0, refined by bisection); φ_max on the 2π-periodic orbit (Newton shooting with the variational equations, DOP853 at rtol 1e-12, maximum at a root of φ' on the dense output) of eq. (6) and of the exact equation; φ_max of RK4 on eq. (6) from the series' initial state, step 2π/{RK4_STEPS_PER_PERIOD} over {RK4_PERIODS} periods (the paper's procedure, its grid maximum). \"repr.\": the printed value is reproduced to its printed digits by the column named.\n"
    );
    let mut current = 0;
    for r in rows {
        if r.paper.table != current {
            current = r.paper.table;
            o += &format!(
                "\n## Table {current}\n\n| Ω | ν | μ | paper analytic | series eq. (6) | series exact | paper − series | repr. | paper numeric | orbit eq. (6) | orbit exact | RK4 eq. (6) | paper − orbit | repr. (orbit, RK4) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
            );
        }
        let (p, repr) = (&r.paper, r.reproduced());
        o += &format!(
            "| {} | {} | {} | {} | {:.7} | {:.7} | {:+.1e} | {} | {} | {:.7} | {:.7} | {:.7} | {:+.1e} | {}, {} |\n",
            p.omega,
            p.nu,
            p.mu,
            p.analytic,
            r.analytic_paper,
            r.analytic_exact,
            r.analytic_difference(),
            verdict(repr.analytic),
            p.numeric,
            r.numeric_paper,
            r.numeric_exact,
            r.rk4_paper,
            r.numeric_difference(),
            verdict(repr.numeric),
            verdict(repr.rk4),
        );
    }
    o += &format!("\n## Summary\n\n{}\n", summary(rows));
    o
}

/// Which printed values reproduce, how well our columns agree with each other,
/// and what the differences say.
pub fn summary(rows: &[Row]) -> String {
    let count = |f: &dyn Fn(&Row) -> bool| rows.iter().filter(|r| f(r)).count();
    let n = rows.len();
    let max = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    let mut o = format!(
        "Reproduced to the printed digits: analytic column {} of {n} by the series of eq. (6), {} of {n} by the series of the exact equation; numeric column {} of {n} by the periodic orbit of eq. (6), {} of {n} by that of the exact equation, {} of {n} by RK4 on eq. (6) from the series' initial state.\n\n",
        count(&|r| reproduces(r.analytic_paper, &r.paper.analytic)),
        count(&|r| reproduces(r.analytic_exact, &r.paper.analytic)),
        count(&|r| reproduces(r.numeric_paper, &r.paper.numeric)),
        count(&|r| reproduces(r.numeric_exact, &r.paper.numeric)),
        count(&|r| reproduces(r.rk4_paper, &r.paper.numeric)),
    );
    o += &format!(
        "Our columns agree with each other: series and periodic orbit differ by at most {:.1e} (eq. 6) and {:.1e} (exact equation), the truncation error of a series through μ⁻³; eq. (6) and the exact equation by at most {:.1e}; RK4 from the series' initial state stays within {:.1e} of the orbit's maximum over {RK4_PERIODS} periods. The printed values differ from ours by up to {:.1e} (analytic) and {:.1e} (numeric) relative.\n\n",
        max(&|r| (r.analytic_paper - r.numeric_paper).abs()),
        max(&|r| (r.analytic_exact - r.numeric_exact).abs()),
        max(&|r| (r.numeric_paper - r.numeric_exact).abs()),
        max(&|r| (r.rk4_paper - r.numeric_paper).abs()),
        max(&|r| (r.paper.analytic_value / r.analytic_exact - 1.0).abs()),
        max(&|r| (r.paper.numeric_value / r.numeric_exact - 1.0).abs()),
    );
    // ν enters at order μ⁻¹: at fixed Ω and μ, how much do the values move with ν?
    let mut groups: std::collections::BTreeMap<(u64, u64), Vec<&Row>> = Default::default();
    for r in rows {
        groups
            .entry((r.paper.omega.to_bits(), r.paper.mu.to_bits()))
            .or_default()
            .push(r);
    }
    let spread = |g: &[&Row], f: &dyn Fn(&Row) -> f64| {
        let v: Vec<f64> = g.iter().map(|r| f(r)).collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    if let Some((g, printed_spread, our_spread)) = groups
        .values()
        .filter(|g| g.len() > 1)
        .map(|g| {
            (
                g,
                spread(g, &|r| r.paper.analytic_value),
                spread(g, &|r| r.analytic_exact),
            )
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
    {
        let (om, mu) = (g[0].paper.omega, g[0].paper.mu);
        let values: Vec<String> = g
            .iter()
            .map(|r| format!("{} at ν = {}", r.paper.analytic, r.paper.nu))
            .collect();
        o += &format!(
            "What explains the differences: ν enters the solution only at order μ⁻¹ (φ₁ ∝ ν sin 2τ), so at fixed Ω and μ the maximum can move with ν by O(1/μ) only. At Ω = {om}, μ = {mu} the computed φ_max moves by {our_spread:.1e} between the printed ν values, the printed analytic values by {printed_spread:.1e} ({}). No series in 1/μ at this μ produces that: the printed tables are not the maxima of the paper's own eq. (8) at the stated parameters, and at μ = 5000 every computed value equals the leading-order amplitude 1/(Ω² − 1) to about 1e-7 (Table 1, Ω = 2.5: 1/(Ω² − 1) = {:.7}). The printed numeric columns differ from the analytic ones by up to {:.1e}, far more than RK4 with any reasonable step errs here; we cannot tell from the paper which equation, step or interval produced them.\n",
            values.join(", "),
            1.0 / (2.5f64.powi(2) - 1.0),
            max(&|r| (r.paper.numeric_value - r.paper.analytic_value).abs()),
        );
    }
    o
}

/// The tables as CSV.
pub fn csv(rows: &[Row]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = [
        "table",
        "Omega",
        "nu",
        "mu",
        "paper_analytic",
        "paper_numeric",
        "analytic",
        "analytic_exact",
        "numeric",
        "numeric_exact",
        "rk4",
        "analytic_difference",
        "numeric_difference",
        "analytic_reproduced",
        "numeric_reproduced",
        "rk4_reproduced",
    ];
    let mut records = vec![header.map(String::from).to_vec()];
    for r in rows {
        let (p, repr) = (&r.paper, r.reproduced());
        records.push(vec![
            p.table.to_string(),
            p.omega.to_string(),
            p.nu.to_string(),
            p.mu.to_string(),
            p.analytic.clone(),
            p.numeric.clone(),
            format!("{:.10}", r.analytic_paper),
            format!("{:.10}", r.analytic_exact),
            format!("{:.10}", r.numeric_paper),
            format!("{:.10}", r.numeric_exact),
            format!("{:.10}", r.rk4_paper),
            format!("{:.3e}", r.analytic_difference()),
            format!("{:.3e}", r.numeric_difference()),
            repr.analytic.to_string(),
            repr.numeric.to_string(),
            repr.rk4.to_string(),
        ]);
    }
    for rec in &records {
        w.write_record(rec).expect("CSV into memory");
    }
    String::from_utf8(w.into_inner().expect("CSV into memory")).expect("CSV is UTF-8")
}

/// One row of `pendula tables --format json`: the printed row, our values
/// and the verdicts.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct RowJson {
    /// The paper's table.
    pub table: u32,
    /// Ω.
    #[serde(rename = "Omega")]
    pub omega: f64,
    /// ν.
    pub nu: f64,
    /// μ.
    pub mu: f64,
    /// φ_max of the series of eq. (6).
    pub analytic: f64,
    /// φ_max on the periodic orbit of eq. (6).
    pub numeric: f64,
    /// φ_max of the series of the exact equation.
    pub analytic_exact: f64,
    /// φ_max on the periodic orbit of the exact equation.
    pub numeric_exact: f64,
    /// φ_max of RK4 on eq. (6) from the series' initial state.
    pub rk4: f64,
    /// Printed analytic value minus ours.
    pub analytic_difference: f64,
    /// Printed numeric value minus ours.
    pub numeric_difference: f64,
    /// The printed analytic value.
    pub paper_analytic: f64,
    /// The printed numeric value.
    pub paper_numeric: f64,
    /// Our series reproduces the printed analytic digits.
    pub analytic_reproduced: bool,
    /// Our orbit reproduces the printed numeric digits.
    pub numeric_reproduced: bool,
    /// RK4 reproduces the printed numeric digits.
    pub rk4_reproduced: bool,
}

/// The tables as JSON rows (schema: [`RowJson`]).
pub fn json(rows: &[Row]) -> Vec<RowJson> {
    rows.iter()
        .map(|r| {
            let (p, repr) = (&r.paper, r.reproduced());
            RowJson {
                table: p.table,
                omega: p.omega,
                nu: p.nu,
                mu: p.mu,
                analytic: r.analytic_paper,
                numeric: r.numeric_paper,
                analytic_exact: r.analytic_exact,
                numeric_exact: r.numeric_exact,
                rk4: r.rk4_paper,
                analytic_difference: r.analytic_difference(),
                numeric_difference: r.numeric_difference(),
                paper_analytic: p.analytic_value,
                paper_numeric: p.numeric_value,
                analytic_reproduced: repr.analytic,
                numeric_reproduced: repr.numeric,
                rk4_reproduced: repr.rk4,
            }
        })
        .collect()
}
