//! The paper's Tables 1–5 (φ_max of model 1), recomputed: the closed-form
//! series of both variants (maximum located by Newton on φ' = 0) and the
//! periodic orbits of the exact equation and of eq. (6) (Newton shooting, RK4),
//! each compared with the printed values to their printed digits.

use crate::analysis::periodic_orbit;
use crate::derive::{Derivation, derive};
use crate::integrate::rk4;
use crate::model::Model;
use crate::perturbation::{PeriodicSolution, solve};
use crate::symbolic::eval;
use serde_json::json;
use std::collections::HashMap;

/// Errors of the table computation.
#[derive(Debug, thiserror::Error)]
pub enum TablesError {
    /// The data file is malformed.
    #[error("{file}:{line}: {message}")]
    Data {
        /// File.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A derivation or solution failed.
    #[error("{0}")]
    Pipeline(String),
}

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
}

/// Read `table,Omega,nu,mu,phi_max_analytical,phi_max_numerical` rows.
pub fn load_paper_rows(path: &std::path::Path) -> Result<Vec<PaperRow>, TablesError> {
    let file = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| TablesError::Data {
        file: file.clone(),
        line: 0,
        message: e.to_string(),
    })?;
    let mut rows = Vec::new();
    for (i, line) in src.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let bad = |m: String| TablesError::Data {
            file: file.clone(),
            line: i + 1,
            message: m,
        };
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let [t, o, n, m, a, num] = f.as_slice() else {
            return Err(bad(format!("expected 6 fields, found {}", f.len())));
        };
        let num_of = |s: &str, what: &str| {
            s.parse::<f64>()
                .map_err(|_| bad(format!("{what} '{s}' is not a number")))
        };
        rows.push(PaperRow {
            table: t
                .parse()
                .map_err(|_| bad(format!("table '{t}' is not an integer")))?,
            omega: num_of(o, "Omega")?,
            nu: num_of(n, "nu")?,
            mu: num_of(m, "mu")?,
            analytic: a.to_string(),
            numeric: num.to_string(),
        });
    }
    Ok(rows)
}

/// max over τ of the series Σₖ μ⁻ᵏ φₖ(τ): the best of a 720-point grid,
/// refined by Newton on φ'(τ) = 0.
pub fn series_max(
    sol: &PeriodicSolution,
    coordinate: usize,
    params: &HashMap<String, f64>,
) -> Result<f64, TablesError> {
    let mu = params[&sol.large_parameter];
    let mut coefficients = Vec::new();
    for (k, t) in sol.orders[coordinate].iter().enumerate() {
        let scale = mu.powi(-(k as i32));
        coefficients.extend(
            t.numeric(params)
                .map_err(TablesError::Pipeline)?
                .into_iter()
                .map(|(n, kind, c)| (n, kind, c * scale)),
        );
    }
    let f = |tau: f64| crate::fourier::eval_harmonics(&coefficients, tau);
    let grid = 720;
    let mut best = (0.0, f64::NEG_INFINITY);
    for j in 0..grid {
        let tau = j as f64 * std::f64::consts::TAU / grid as f64;
        let v = f(tau)[0];
        if v > best.1 {
            best = (tau, v);
        }
    }
    let mut tau = best.0;
    for _ in 0..50 {
        let [_, d1, d2] = f(tau);
        if d2 >= 0.0 {
            break;
        }
        let step = d1 / d2;
        tau -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    Ok(f(tau)[0].max(best.1))
}

/// max over one period of the first coordinate on the 2π-periodic orbit of
/// q'' = a(q, q', τ), found by shooting from `guess`; the maximum is refined
/// by a parabola through the three samples around the largest one.
pub fn orbit_max(
    d: &Derivation,
    params: &HashMap<String, f64>,
    guess: [f64; 2],
    steps: usize,
) -> Result<f64, TablesError> {
    let s = &d.scaled;
    let (q, v) = (s.coordinates[0].clone(), format!("{}_t", s.coordinates[0]));
    let accel = &s.accelerations[0];
    let mut env = params.clone();
    let time = s.time.clone();
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        env.insert(q.clone(), y[0]);
        env.insert(v.clone(), y[1]);
        env.insert(time.clone(), t);
        dy[0] = y[1];
        dy[1] = eval(accel, &env).unwrap_or(f64::NAN);
    };
    let period = std::f64::consts::TAU;
    let y0 = periodic_orbit(&mut rhs, period, &guess, steps)
        .map_err(|e| TablesError::Pipeline(e.to_string()))?;
    let mut samples = Vec::with_capacity(steps + 1);
    rk4(&mut rhs, 0.0, &y0, period, steps, |_, y| samples.push(y[0]))
        .map_err(|e| TablesError::Pipeline(e.to_string()))?;
    let (i, _) =
        samples.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |b, (i, &x)| if x > b.1 { (i, x) } else { b },
        );
    let n = samples.len() - 1; // samples[n] = samples[0] (periodic)
    let (a, b, c) = (
        samples[(i + n - 1) % n],
        samples[i % n],
        samples[(i + 1) % n],
    );
    let denom = a - 2.0 * b + c;
    Ok(if denom < 0.0 {
        b - (a - c).powi(2) / (8.0 * denom)
    } else {
        b
    })
}

/// One recomputed row.
#[derive(Clone, Debug)]
pub struct Row {
    /// The printed row.
    pub paper: PaperRow,
    /// Series of the `paper` variant (eq. 6).
    pub analytic_paper: f64,
    /// Series of the exact equation.
    pub analytic_exact: f64,
    /// Periodic orbit of eq. (6).
    pub numeric_paper: f64,
    /// Periodic orbit of the exact equation.
    pub numeric_exact: f64,
}

/// Printed digits after the decimal point.
fn decimals(s: &str) -> i32 {
    s.split_once('.').map_or(0, |(_, d)| d.len() as i32)
}

/// Whether `x` equals the printed `s` to its printed digits.
pub fn reproduces(x: f64, s: &str) -> bool {
    let p: f64 = s.parse().unwrap_or(f64::NAN);
    (x - p).abs() <= 0.5 * 10f64.powi(-decimals(s)) + 1e-15
}

/// Recompute every row, the series through `order`.
pub fn compute(model: &Model, rows: &[PaperRow], order: i64) -> Result<Vec<Row>, TablesError> {
    let pipeline = |v: &str| -> Result<(Derivation, PeriodicSolution), TablesError> {
        let d = derive(model, v, order).map_err(|e| TablesError::Pipeline(e.to_string()))?;
        let s =
            solve(&d.series, &d.quasilinear).map_err(|e| TablesError::Pipeline(e.to_string()))?;
        Ok((d, s))
    };
    let (dp, sp) = pipeline("paper")?;
    let (de, se) = pipeline(&model.default_variant)?;
    rows.iter()
        .map(|r| {
            let params: HashMap<String, f64> = [("Omega", r.omega), ("nu", r.nu), ("mu", r.mu)]
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect();
            for s in [&sp, &se] {
                s.check_parameters(&params)
                    .map_err(|e| TablesError::Pipeline(e.to_string()))?;
            }
            // the series at τ = 0 gives the initial guess for the shooting
            let guess = |s: &PeriodicSolution| -> Result<[f64; 2], TablesError> {
                let mut y = [0.0; 2];
                for (k, t) in s.orders[0].iter().enumerate() {
                    let v = crate::fourier::eval_harmonics(
                        &t.numeric(&params).map_err(TablesError::Pipeline)?,
                        0.0,
                    );
                    y[0] += v[0] * r.mu.powi(-(k as i32));
                    y[1] += v[1] * r.mu.powi(-(k as i32));
                }
                Ok(y)
            };
            Ok(Row {
                paper: r.clone(),
                analytic_paper: series_max(&sp, 0, &params)?,
                analytic_exact: series_max(&se, 0, &params)?,
                numeric_paper: orbit_max(&dp, &params, guess(&sp)?, 2000)?,
                numeric_exact: orbit_max(&de, &params, guess(&se)?, 2000)?,
            })
        })
        .collect()
}

fn verdict(x: f64, s: &str) -> &'static str {
    if reproduces(x, s) { "yes" } else { "no" }
}

/// The tables as Markdown, with a summary.
pub fn markdown(rows: &[Row]) -> String {
    let mut o = String::from(
        "# Tables 1–5: φ_max of model 1\n\nColumns: the paper's printed values; φ_max of the closed-form series (through the solved order) of eq. (6) (variant `paper`) and of the exact equation; φ_max of the 2π-periodic orbit (Newton shooting, RK4, 2000 steps per period) of eq. (6) and of the exact equation. \"repr.\": the printed value is reproduced to its printed digits by the column named.\n",
    );
    let mut current = 0;
    for r in rows {
        if r.paper.table != current {
            current = r.paper.table;
            o += &format!(
                "\n## Table {current}\n\n| Ω | ν | μ | paper analytic | series eq. (6) | series exact | repr. (eq. 6) | paper numeric | orbit eq. (6) | orbit exact | repr. (orbit eq. 6) |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
            );
        }
        let p = &r.paper;
        o += &format!(
            "| {} | {} | {} | {} | {:.7} | {:.7} | {} | {} | {:.7} | {:.7} | {} |\n",
            p.omega,
            p.nu,
            p.mu,
            p.analytic,
            r.analytic_paper,
            r.analytic_exact,
            verdict(r.analytic_paper, &p.analytic),
            p.numeric,
            r.numeric_paper,
            r.numeric_exact,
            verdict(r.numeric_paper, &p.numeric),
        );
    }
    o += &format!("\n{}\n", summary(rows));
    o
}

/// How many printed values each computation reproduces.
pub fn summary(rows: &[Row]) -> String {
    let count = |f: &dyn Fn(&Row) -> bool| rows.iter().filter(|r| f(r)).count();
    let n = rows.len();
    format!(
        "Reproduced to the printed digits: analytic column {} of {n} by the series of eq. (6), {} of {n} by the series of the exact equation; numeric column {} of {n} by the periodic orbit of eq. (6), {} of {n} by that of the exact equation.",
        count(&|r| reproduces(r.analytic_paper, &r.paper.analytic)),
        count(&|r| reproduces(r.analytic_exact, &r.paper.analytic)),
        count(&|r| reproduces(r.numeric_paper, &r.paper.numeric)),
        count(&|r| reproduces(r.numeric_exact, &r.paper.numeric)),
    )
}

/// The tables as CSV.
pub fn csv(rows: &[Row]) -> String {
    let mut o = String::from(
        "table,Omega,nu,mu,paper_analytic,paper_numeric,analytic,analytic_exact,numeric,numeric_exact,analytic_reproduced,numeric_reproduced\n",
    );
    for r in rows {
        let p = &r.paper;
        o += &format!(
            "{},{},{},{},{},{},{:.10},{:.10},{:.10},{:.10},{},{}\n",
            p.table,
            p.omega,
            p.nu,
            p.mu,
            p.analytic,
            p.numeric,
            r.analytic_paper,
            r.analytic_exact,
            r.numeric_paper,
            r.numeric_exact,
            reproduces(r.analytic_paper, &p.analytic),
            reproduces(r.numeric_paper, &p.numeric)
        );
    }
    o
}

/// The tables as JSON rows (fields of DESIGN.md and more).
pub fn json(rows: &[Row]) -> serde_json::Value {
    serde_json::Value::Array(
        rows.iter()
            .map(|r| {
                let p = &r.paper;
                json!({
                    "table": p.table, "Omega": p.omega, "nu": p.nu, "mu": p.mu,
                    "analytic": r.analytic_paper, "numeric": r.numeric_paper,
                    "analytic_exact": r.analytic_exact, "numeric_exact": r.numeric_exact,
                    "paper_analytic": p.analytic.parse::<f64>().ok(), "paper_numeric": p.numeric.parse::<f64>().ok(),
                    "analytic_reproduced": reproduces(r.analytic_paper, &p.analytic),
                    "numeric_reproduced": reproduces(r.numeric_paper, &p.numeric),
                })
            })
            .collect(),
    )
}
