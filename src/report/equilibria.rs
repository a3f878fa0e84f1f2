//! The documents of `pendula continue --equilibria`: JSON `{"header",
//! "complete", "reason", "branches"}` (each point's coordinates,
//! eigenvalues, stability, tag and, at a Hopf point, its frequency and first
//! Lyapunov coefficient), CSV one row per point, and the figure of a
//! coordinate against the parameter.

use crate::analysis::equilibria::{BranchEquilibrium, EquilibriumBranch};
use crate::report::continuation::ContinuationHeader;
use crate::report::stability::Complex;
use serde::{Deserialize, Serialize};

/// A Hopf point's cycle, to first order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct HopfJson {
    /// ω, the pair's imaginary part: the cycle's frequency at birth.
    pub frequency: f64,
    /// The first Lyapunov coefficient l₁ (Kuznetsov's normalisation: the
    /// eigenvector of unit length, l₁ = Re c₁/ω).
    pub lyapunov: f64,
    /// `supercritical` (l₁ < 0), `subcritical` (l₁ > 0) or `degenerate`
    /// (|l₁| ≤ 1e-7).
    pub criticality: String,
}

/// An equilibrium of a branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EquilibriumJson {
    /// The varied parameter's value.
    pub value: f64,
    /// The coordinates, by the header's state names (the velocities are zero).
    pub coordinates: Vec<f64>,
    /// The eigenvalues of the first-order system's Jacobian, largest real
    /// part first.
    pub eigenvalues: Vec<Complex>,
    /// No eigenvalue with a positive real part (to 1e-8): stable, or neutral
    /// to first order where some lie on the imaginary axis.
    pub stable: bool,
    /// The bifurcation located here: `fold`, `BP`, `Hopf` (a complex pair
    /// through the imaginary axis), `Krein` (two pairs on the axis of a
    /// volume-preserving flow colliding), or empty.
    pub tag: String,
    /// At a Hopf point, the cycle born there.
    pub hopf: Option<HopfJson>,
}

/// A branch of equilibria.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EquilibriumBranchJson {
    /// Whether it got where it was asked.
    pub complete: bool,
    /// Why it ended.
    pub reason: String,
    /// Its points in order of arclength.
    pub points: Vec<EquilibriumJson>,
}

/// The JSON document of a continuation of equilibria.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EquilibriaJson {
    /// What it was computed from (`family` is `equilibria`).
    pub header: ContinuationHeader,
    /// Whether every branch is complete (else the exit code is 4).
    pub complete: bool,
    /// Why the first branch ended.
    pub reason: String,
    /// The branch from the start, then (`--switch BP`) the one crossing it at
    /// its first branch point.
    pub branches: Vec<EquilibriumBranchJson>,
    /// With `--switch Hopf`: the limit cycles born at the first Hopf point,
    /// the document `continue` writes for them.
    pub cycles: Option<crate::report::continuation::ContinuationJson>,
}

fn point(p: &BranchEquilibrium) -> EquilibriumJson {
    EquilibriumJson {
        value: p.value,
        coordinates: p.coordinates.clone(),
        eigenvalues: p
            .eigenvalues
            .iter()
            .map(|z| Complex { re: z.re, im: z.im })
            .collect(),
        stable: p.stable,
        tag: p.tag.map_or(String::new(), |t| t.name().to_string()),
        hopf: p.hopf.map(|h| HopfJson {
            frequency: h.frequency,
            lyapunov: h.lyapunov,
            criticality: h.criticality().name().to_string(),
        }),
    }
}

/// The document of `branches` under `header`, with the cycles born at a
/// Hopf point where they were followed.
pub fn json(
    header: ContinuationHeader,
    branches: &[EquilibriumBranch],
    cycles: Option<crate::report::continuation::ContinuationJson>,
) -> EquilibriaJson {
    let branches: Vec<EquilibriumBranchJson> = branches
        .iter()
        .map(|b| EquilibriumBranchJson {
            complete: b.complete(),
            reason: b.reason(),
            points: b.points.iter().map(point).collect(),
        })
        .collect();
    EquilibriaJson {
        header,
        complete: branches.iter().all(|b| b.complete) && cycles.as_ref().is_none_or(|c| c.complete),
        reason: branches.first().map_or(String::new(), |b| b.reason.clone()),
        branches,
        cycles,
    }
}

/// The CSV: the varied name, the coordinates by name, `stable`, `tag`,
/// `max_re` (the largest real part of an eigenvalue), `lyapunov` (at a Hopf
/// point, else empty), `branch` (1, or 2 for the crossing branch).
pub fn csv(doc: &EquilibriaJson) -> String {
    let h = &doc.header;
    let half = h.state.len() / 2;
    let mut head = vec![h.vary.clone()];
    head.extend(h.state[..half].iter().cloned());
    head.extend(["stable", "tag", "max_re", "lyapunov", "branch"].map(String::from));
    let mut out = head.join(",") + "\n";
    for (i, b) in doc.branches.iter().enumerate() {
        for p in &b.points {
            let mut row = vec![p.value.to_string()];
            row.extend(p.coordinates.iter().map(|v| v.to_string()));
            let max_re = p.eigenvalues.first().map_or(f64::NAN, |z| z.re);
            row.extend([p.stable.to_string(), p.tag.clone(), max_re.to_string()]);
            row.push(
                p.hopf
                    .as_ref()
                    .map_or(String::new(), |h| h.lyapunov.to_string()),
            );
            row.push((i + 1).to_string());
            out += &(row.join(",") + "\n");
        }
    }
    out
}

#[cfg(feature = "figures")]
/// The coordinate that moves most over the branches (the first where none
/// does).
fn shown(doc: &EquilibriaJson) -> usize {
    let half = doc.header.state.len() / 2;
    let spread = |k: usize| {
        let values = doc
            .branches
            .iter()
            .flat_map(|b| &b.points)
            .map(|p| p.coordinates[k]);
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        hi - lo
    };
    (0..half)
        .max_by(|&a, &b| spread(a).total_cmp(&spread(b)).then(b.cmp(&a)))
        .unwrap_or(0)
}

/// The figure: the coordinate that moves most against the parameter, every
/// branch (stable solid, unstable dashed), the bifurcations named.
#[cfg(feature = "figures")]
pub fn figure(doc: &EquilibriaJson) -> crate::report::figures::ResponseFigure {
    let h = &doc.header;
    let k = shown(doc);
    let branches = doc
        .branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let name = match i {
                0 => "equilibria".to_string(),
                _ => "equilibria crossing at BP".to_string(),
            };
            let points = b
                .points
                .iter()
                .map(|p| (p.value, p.coordinates[k], p.stable));
            (name, points.collect())
        })
        .chain(doc.cycles.iter().flat_map(|c| &c.branches).map(|b| {
            let q = &h.state[k];
            let points = b.points.iter().map(|p| (p.value, p.max[k], p.stable));
            (format!("limit cycles, max |{q}|"), points.collect())
        }))
        .collect();
    let marks = doc
        .branches
        .iter()
        .flat_map(|b| b.points.iter())
        .filter(|p| !p.tag.is_empty())
        .map(|p| {
            let name = match &p.hopf {
                Some(hopf) => format!(
                    "Hopf {} = {:.5} ({})",
                    h.vary,
                    located(p.value),
                    hopf.criticality
                ),
                None => format!("{} {} = {:.5}", p.tag, h.vary, located(p.value)),
            };
            (p.value, p.coordinates[k], name)
        })
        .collect();
    crate::report::figures::ResponseFigure {
        title: crate::report::continuation::title(h, "equilibria"),
        x_axis: h.vary.clone(),
        y_axis: match doc.cycles {
            Some(_) => format!("{0} at the equilibrium, max |{0}| on the cycle", h.state[k]),
            None => format!("{} at the equilibrium", h.state[k]),
        },
        branches,
        marks,
        curves: vec![],
        stability: Some(crate::report::figures::STABILITY),
        from_zero: false,
    }
}

/// A located value as printed: within 5·10⁻⁷ of 0 it is 0 (not −0.000000).
fn located(v: f64) -> f64 {
    match v.abs() < 5e-7 {
        true => 0.0,
        false => v,
    }
}

/// What a run found, a line per branch: its points, the bifurcations
/// located (a Hopf point with its criticality) and why it ended.
pub fn summary(doc: &EquilibriaJson) -> Vec<String> {
    let vary = &doc.header.vary;
    doc.branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let tags: Vec<String> = b
                .points
                .iter()
                .filter(|p| !p.tag.is_empty())
                .map(|p| match &p.hopf {
                    Some(h) => format!(
                        "Hopf {vary} = {:.6} (omega = {:.6}, l1 = {:.4e}, {})",
                        located(p.value),
                        h.frequency,
                        h.lyapunov,
                        h.criticality
                    ),
                    None => format!("{} {vary} = {:.6}", p.tag, located(p.value)),
                })
                .collect();
            let stable = b.points.iter().filter(|p| p.stable).count();
            let counts = (b.points.len(), "equilibria", stable);
            crate::report::continuation::branch_line(i, counts, &tags, &b.reason)
        })
        .collect()
}
