//! The fixed points of a coupled slow flow at numbers, all of them, over a
//! range of one detuning: at each sample every isolated solution of the
//! polynomial system dXᵢ/dT = dYᵢ/dT = 0 ([`crate::numeric::homotopy`]:
//! total-degree homotopy, so no branch is missed between samples that a
//! Newton continuation would need a guess for), each with its stability
//! from the Jacobian's eigenvalues and its kind (the rest, one mode alone,
//! or coupled); and the bifurcations told between samples: a change in the
//! count of one kind (a fold; a pitchfork where a coupled pair is born while
//! a single-mode state changes stability), and a stability change along a
//! matched state whose critical eigenvalues are a complex pair (a Hopf of the
//! slow flow: a modulated response).

use super::AnalysisError;
use crate::expr::Expr;
use crate::numeric::homotopy::{Polynomial, jacobian, solve};
use crate::solve::scales::CoupledFlow;
use crate::symbolic::{Printer, Style, var};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// What to trace: the values of the flow's parameters and the detuning's range.
#[derive(Clone, Debug)]
pub struct SteadyRequest {
    /// Every parameter of the flow (and every detuning but the varied one).
    pub values: HashMap<String, f64>,
    /// The detuning varied.
    pub vary: String,
    /// Its range.
    pub range: (f64, f64),
    /// Samples, equal steps including both ends (≥ 2).
    pub points: usize,
}

/// One fixed point.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyState {
    /// The detuning.
    pub detuning: f64,
    /// (X₁, Y₁, X₂, Y₂, …).
    pub cartesian: Vec<f64>,
    /// aᵢ = √(Xᵢ² + Yᵢ²).
    pub amplitudes: Vec<f64>,
    /// Every eigenvalue of the Jacobian with a negative real part.
    pub stable: bool,
    /// The largest real part of the eigenvalues, and the imaginary part with it.
    pub critical: (f64, f64),
    /// `rest`, `mode I` (only mode I nonzero) or `coupled`.
    pub kind: String,
}

/// A bifurcation between two samples.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyEvent {
    /// Midway between the samples.
    pub detuning: f64,
    /// `fold`, `pitchfork` or `hopf`.
    pub kind: String,
    /// The kind of fixed point concerned.
    pub on: String,
}

/// The traced fixed points.
#[derive(Clone, Debug)]
pub struct SteadyStates {
    /// Every fixed point, by sample.
    pub states: Vec<SteadyState>,
    /// The bifurcations found between samples.
    pub events: Vec<SteadyEvent>,
    /// The homotopy's paths per sample (Bézout's number).
    pub paths: usize,
    /// Paths that ran off to infinity, over all samples.
    pub diverged: usize,
    /// Paths that failed, over all samples (a solution may be missing where
    /// this is not 0).
    pub failed: usize,
}

/// The polynomial system of a flow, its coefficients as expressions of the
/// parameters (no Symbolica call per sample).
struct System {
    rows: Vec<Vec<(Expr, Vec<u32>)>>,
}

impl System {
    fn of(flow: &CoupledFlow) -> Result<System, AnalysisError> {
        let names: Vec<String> = flow.cartesian.iter().flatten().cloned().collect();
        let vars: Vec<Atom> = names.iter().map(|n| var(n)).collect();
        let printer = Printer::default();
        let mut rows = Vec::new();
        for f in flow.cartesian_flow.iter().flatten() {
            let mut row = Vec::new();
            for (key, c) in f.expand().coefficient_list::<u8>(&vars).iter() {
                let e = crate::symbolic::monomial_exponents(key, &names).ok_or_else(|| {
                    AnalysisError::Invalid {
                        field: "flow",
                        why: format!("not a polynomial in {}", names.join(", ")),
                    }
                })?;
                let text = printer.print(c, Style::Plain);
                let c = crate::expr::parse(&text).map_err(|e| AnalysisError::Invalid {
                    field: "flow",
                    why: format!("{text}: {e}"),
                })?;
                row.push((c, e));
            }
            rows.push(row);
        }
        Ok(System { rows })
    }

    fn at(&self, env: &HashMap<String, f64>) -> Result<Vec<Polynomial>, AnalysisError> {
        self.rows
            .iter()
            .map(|row| {
                let terms = row
                    .iter()
                    .map(|(c, e)| {
                        let v = c.eval(env).map_err(|e| AnalysisError::Invalid {
                            field: "values",
                            why: e.to_string(),
                        })?;
                        Ok((v, e.clone()))
                    })
                    .collect::<Result<Vec<_>, AnalysisError>>()?;
                Ok(Polynomial { terms })
            })
            .collect()
    }
}

/// Every fixed point of `flow` over the request's range.
pub fn steady_states(
    flow: &CoupledFlow,
    request: &SteadyRequest,
) -> Result<SteadyStates, AnalysisError> {
    check(flow, request)?;
    let system = System::of(flow)?;
    let n = flow.cartesian.len();
    let (mut states, mut paths, mut diverged, mut failed) = (Vec::new(), 0, 0, 0);
    let mut samples: Vec<Vec<SteadyState>> = Vec::new();
    for k in 0..request.points {
        let (a, b) = request.range;
        let s = a + (b - a) * k as f64 / (request.points - 1) as f64;
        let mut env = request.values.clone();
        env.insert(request.vary.clone(), s);
        let f = system.at(&env)?;
        let found = solve(&f);
        paths = found.paths;
        failed += found.failed;
        diverged += found.diverged;
        let here: Vec<SteadyState> = found.real.iter().map(|x| state(&f, x, s, n)).collect();
        samples.push(here.clone());
        states.extend(here);
    }
    Ok(SteadyStates {
        events: events(&samples),
        states,
        paths,
        diverged,
        failed,
    })
}

/// The request against the flow: the varied name a detuning, every other
/// symbol given a finite value, a forcing (else the fixed points are not
/// isolated: a free flow's come in circles of the phase).
fn check(flow: &CoupledFlow, r: &SteadyRequest) -> Result<(), AnalysisError> {
    let invalid = |field, why: String| Err(AnalysisError::Invalid { field, why });
    let detunings: Vec<&String> = flow.detunings.iter().map(|d| &d.detuning).collect();
    if !detunings.contains(&&r.vary) {
        return invalid(
            "vary",
            format!(
                "'{}' is not a detuning (declared: {})",
                r.vary,
                detunings
                    .iter()
                    .map(|d| d.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
    }
    if !flow.forced {
        return invalid(
            "flow",
            "the flow has no forcing: its fixed points are not isolated (the phase is free), and its free oscillations are the flow itself".into(),
        );
    }
    let (a, b) = r.range;
    if !(a.is_finite() && b.is_finite() && a < b) {
        return invalid(
            "range",
            format!("{a}:{b} is not an increasing finite range"),
        );
    }
    if r.points < 2 {
        return invalid("points", format!("{} samples: at least 2", r.points));
    }
    let mut needed: Vec<String> = flow.parameters();
    needed.extend(
        detunings
            .iter()
            .filter(|d| **d != &r.vary)
            .map(|d| d.to_string()),
    );
    needed.sort();
    if let Some(p) = needed
        .iter()
        .find(|p| !r.values.get(*p).is_some_and(|v| v.is_finite()))
    {
        return invalid(
            "values",
            format!(
                "'{p}' needs a finite value (the flow's parameters: {})",
                needed.join(", ")
            ),
        );
    }
    if let Some(k) = r.values.keys().find(|k| !needed.contains(k)) {
        return invalid(
            "values",
            format!(
                "'{k}' does not enter the slow flow (its parameters: {})",
                needed.join(", ")
            ),
        );
    }
    Ok(())
}

/// A fixed point's amplitudes, stability and kind.
fn state(f: &[Polynomial], x: &[f64], detuning: f64, n: usize) -> SteadyState {
    let amplitudes: Vec<f64> = (0..n).map(|i| x[2 * i].hypot(x[2 * i + 1])).collect();
    let scale = amplitudes.iter().fold(1.0f64, |m, a| m.max(*a));
    let present: Vec<usize> = (0..n).filter(|i| amplitudes[*i] > 1e-8 * scale).collect();
    let kind = match present.as_slice() {
        [] => "rest".to_string(),
        [i] => format!("mode {}", i + 1),
        _ => "coupled".to_string(),
    };
    let eig = jacobian(f, x).complex_eigenvalues();
    let critical = eig
        .iter()
        .map(|z| (z.re, z.im.abs()))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |m, z| if z.0 > m.0 { z } else { m },
        );
    SteadyState {
        detuning,
        cartesian: x.to_vec(),
        amplitudes,
        stable: critical.0 < 0.0,
        critical,
        kind,
    }
}

/// The bifurcations between consecutive samples.
fn events(samples: &[Vec<SteadyState>]) -> Vec<SteadyEvent> {
    let mut out = Vec::new();
    for w in samples.windows(2) {
        let (before, after) = (&w[0], &w[1]);
        let (Some(s0), Some(s1)) = (before.first(), after.first()) else {
            continue;
        };
        let mid = 0.5 * (s0.detuning + s1.detuning);
        let mut kinds: Vec<&String> = before.iter().chain(after).map(|s| &s.kind).collect();
        kinds.sort();
        kinds.dedup();
        let matched = |s: &SteadyState| {
            after
                .iter()
                .filter(|t| t.kind == s.kind)
                .min_by(|a, b| distance(s, a).total_cmp(&distance(s, b)))
        };
        let single_flips = before
            .iter()
            .filter(|s| s.kind != "coupled")
            .any(|s| matched(s).is_some_and(|t| t.stable != s.stable));
        for kind in kinds {
            let count = |v: &[SteadyState]| v.iter().filter(|s| &s.kind == kind).count();
            if count(before) != count(after) {
                let what = if kind == "coupled" && single_flips {
                    "pitchfork"
                } else {
                    "fold"
                };
                out.push(SteadyEvent {
                    detuning: mid,
                    kind: what.into(),
                    on: kind.clone(),
                });
            }
        }
        for s in before {
            if let Some(t) = matched(s)
                && t.stable != s.stable
                && s.critical.1 > 1e-9
                && t.critical.1 > 1e-9
                && count_same(before, after, &s.kind)
            {
                let e = SteadyEvent {
                    detuning: mid,
                    kind: "hopf".into(),
                    on: s.kind.clone(),
                };
                // a symmetric pair (±X) changes together: one event
                if !out.contains(&e) {
                    out.push(e);
                }
            }
        }
    }
    out
}

fn count_same(a: &[SteadyState], b: &[SteadyState], kind: &str) -> bool {
    a.iter().filter(|s| s.kind == kind).count() == b.iter().filter(|s| s.kind == kind).count()
}

fn distance(a: &SteadyState, b: &SteadyState) -> f64 {
    a.cartesian
        .iter()
        .zip(&b.cartesian)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
