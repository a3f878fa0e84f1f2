//! The documents of `pendula continue`: JSON `{"header", "complete",
//! "reason", "branches"}`, CSV one row per point, and the figure of the
//! amplitude (or, for a backbone, the period) against the parameter.

use crate::analysis::continuation::{BranchOrbit, Continuation};
use crate::report::chart::Fixed;
use crate::report::stability::Complex;
use serde::{Deserialize, Serialize};

/// What a continuation was computed from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ContinuationHeader {
    /// The command line (without `--out`, `--plot`, `--format`).
    pub command: String,
    /// The model's name.
    pub model: String,
    /// The variant.
    pub variant: String,
    /// The parameter varied (a coordinate's name for a backbone).
    pub vary: String,
    /// Its value at the start.
    pub from: f64,
    /// Its value where the run was asked to end.
    pub to: f64,
    /// Every other parameter, by name.
    pub fixed: Vec<Fixed>,
    /// The orbits followed: `forced`, `isolated`, `amplitude q=A`, `energy E=value` or `backbone q`; or `equilibria`.
    pub family: String,
    /// The state's names: coordinates, then velocities.
    pub state: Vec<String>,
    /// FNV-1a hash of the model file (hex).
    pub model_hash: String,
    /// The pendula version.
    pub version: String,
}

/// The header of a branch's document: `command` the command line that asks
/// it (documents quote it), the parameter varied, the fixed values, the
/// family's name and the state's.
pub fn header(
    m: &crate::model::Model,
    variant: &str,
    request: &crate::analysis::ContinuationRequest,
    state: &[String],
    command: String,
) -> ContinuationHeader {
    let range = (request.vary.as_str(), request.from, request.to);
    let family = family_name(&request.family, state);
    header_of(m, variant, range, &request.fixed, family, state, command)
}

/// The header of a run in `vary` from `from` to `to` of what `family`
/// names (`equilibria` for a branch of equilibria).
pub fn header_of(
    m: &crate::model::Model,
    variant: &str,
    (vary, from, to): (&str, f64, f64),
    fixed: &std::collections::HashMap<String, f64>,
    family: String,
    state: &[String],
    command: String,
) -> ContinuationHeader {
    ContinuationHeader {
        command,
        model: m.name.clone(),
        variant: variant.to_string(),
        vary: vary.to_string(),
        from,
        to,
        fixed: Fixed::sorted(fixed),
        family,
        state: state.to_vec(),
        model_hash: format!("{:016x}", crate::model::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}

/// A family's name in documents: `forced`, `isolated`, `amplitude q=0.5`,
/// `backbone q`, `energy E=0.1` (`state` the state's names, coordinates first).
pub fn family_name(f: &crate::analysis::Family, state: &[String]) -> String {
    use crate::analysis::Family;
    match f {
        Family::Forced(_) => "forced".into(),
        Family::Isolated { .. } => "isolated".into(),
        Family::Amplitude { coordinate, value } => {
            format!("amplitude {}={value}", state[*coordinate])
        }
        Family::Backbone { coordinate } => format!("backbone {}", state[*coordinate]),
        Family::Energy { value, .. } => format!("energy E={value}"),
    }
}

/// A point of a branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PointJson {
    /// The varied parameter's value.
    pub value: f64,
    /// The orbit's period.
    pub period: f64,
    /// The state at time 0, by the header's state names.
    pub state: Vec<f64>,
    /// max |qᵢ| over the orbit, per coordinate.
    pub max: Vec<f64>,
    /// The Floquet multipliers (those equal to 1 whatever the orbit left
    /// out), largest modulus first.
    pub multipliers: Vec<Complex>,
    /// No multiplier outside the unit circle (to 1e-6).
    pub stable: bool,
    /// The bifurcation located at this point: `fold`, `PD`, `NS` (a complex
    /// pair through the unit circle of an orbit that does not preserve
    /// volume), `BP`, `Krein` (two pairs colliding on the unit circle of a
    /// volume-preserving orbit, leaving it or coming back), or empty.
    pub tag: String,
}

/// A branch followed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BranchJson {
    /// Forcing periods per orbit period: 1, or 2 on the branch switched to
    /// at a period doubling (`--switch`).
    pub multiple: usize,
    /// Whether it got where it was asked (`to`, or the start's value
    /// again); a branch stopped by `--max-points` short of them is not.
    pub complete: bool,
    /// Why it ended.
    pub reason: String,
    /// Its points in order of arclength.
    pub points: Vec<PointJson>,
}

/// The JSON document of a continuation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ContinuationJson {
    /// What it was computed from.
    pub header: ContinuationHeader,
    /// Whether every branch is complete (else the exit code is 4).
    pub complete: bool,
    /// Why the first branch ended.
    pub reason: String,
    /// The branch from the start, then the one switched to: with `--switch`
    /// (`PD`) the period-2 branch from the first period doubling, with
    /// `--switch BP` the branch crossing at the first branch point.
    pub branches: Vec<BranchJson>,
}

fn point(p: &BranchOrbit) -> PointJson {
    PointJson {
        value: p.value,
        period: p.period,
        state: p.state.clone(),
        max: p.max.clone(),
        multipliers: p
            .multipliers
            .iter()
            .map(|z| Complex { re: z.re, im: z.im })
            .collect(),
        stable: p.stable,
        tag: p.tag.map_or(String::new(), |t| t.name().to_string()),
    }
}

/// The document of `branches` under `header`.
pub fn json(header: ContinuationHeader, branches: &[Continuation]) -> ContinuationJson {
    let branches: Vec<BranchJson> = branches
        .iter()
        .map(|b| BranchJson {
            multiple: b.multiple,
            complete: b.complete(),
            reason: b.reason(),
            points: b.points.iter().map(point).collect(),
        })
        .collect();
    ContinuationJson {
        header,
        complete: branches.iter().all(|b| b.complete),
        reason: branches.first().map_or(String::new(), |b| b.reason.clone()),
        branches,
    }
}

/// The CSV: the varied name, `period`, `max_<coordinate>` for each
/// coordinate, `stable`, `tag`, the state by its names, then `multiple`
/// (1, or 2 on a switched branch).
pub fn csv(doc: &ContinuationJson) -> String {
    let h = &doc.header;
    let half = h.state.len() / 2;
    let mut head = vec![h.vary.clone(), "period".into()];
    head.extend(h.state[..half].iter().map(|q| format!("max_{q}")));
    head.extend(["stable".into(), "tag".into()]);
    head.extend(h.state.iter().cloned());
    head.push("multiple".into());
    let mut out = head.join(",") + "\n";
    for b in &doc.branches {
        for p in &b.points {
            let mut row = vec![p.value.to_string(), p.period.to_string()];
            row.extend(p.max.iter().map(|v| v.to_string()));
            row.extend([p.stable.to_string(), p.tag.clone()]);
            row.extend(p.state.iter().map(|v| v.to_string()));
            row.push(b.multiple.to_string());
            out += &(row.join(",") + "\n");
        }
    }
    out
}

/// The figure: max |q₀| of forced orbits (the period of autonomous ones)
/// against the varied parameter (a backbone: its amplitude), every branch,
/// its bifurcations named; the title names the family and the fixed values.
#[cfg(feature = "figures")]
pub fn figure(doc: &ContinuationJson) -> crate::report::figures::ResponseFigure {
    let h = &doc.header;
    let backbone = h.family.starts_with("backbone");
    // what tells the orbits apart: a forced orbit's extent (its period is
    // the forcing's), an autonomous one's period (a limit cycle's extent
    // barely moves while its period grows; a family member's amplitude is
    // fixed)
    let by_period = h.family != "forced";
    let y = |p: &PointJson| if by_period { p.period } else { p.max[0] };
    let q = &h.state[0];
    // "period-k" counts forcing periods: autonomous orbits are just orbits
    let orbits = match h.family == "forced" {
        true => "period-1 orbits",
        false => "orbits",
    };
    let crossed = doc.branches.first().and_then(|b| {
        b.points
            .iter()
            .find(|p| p.tag == "BP")
            .map(|p| format!("{orbits} crossing at BP {} = {:.5}", h.vary, p.value))
    });
    let branches = doc
        .branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let name = match (b.multiple, i, &crossed) {
                (1, 1.., Some(crossing)) => crossing.clone(),
                (1, _, _) => orbits.to_string(),
                (k, _, _) => format!("period-{k} orbits"),
            };
            (
                name,
                b.points.iter().map(|p| (p.value, y(p), p.stable)).collect(),
            )
        })
        .collect();
    let marks = doc
        .branches
        .iter()
        .flat_map(|b| b.points.iter())
        .filter(|p| !p.tag.is_empty())
        .map(|p| {
            (
                p.value,
                y(p),
                format!("{} {} = {:.5}", p.tag, h.vary, p.value),
            )
        })
        .collect();
    let family = match h.family.as_str() {
        "forced" => "forced orbits".to_string(),
        "isolated" => "limit cycles".to_string(),
        f => format!("the {f} family"),
    };
    crate::report::figures::ResponseFigure {
        title: title(h, &family),
        x_axis: match backbone {
            true => format!("amplitude {q}(0)"),
            false => h.vary.clone(),
        },
        y_axis: match by_period {
            true => "period".into(),
            false => format!("max |{q}| over the orbit"),
        },
        branches,
        marks,
        curves: vec![],
        stability: Some(crate::report::figures::STABILITY),
        // the values as they are: a cascade within 3.10..3.25 is not flat
        from_zero: false,
    }
}

/// A figure's title: the model, its variant, what is drawn and the fixed
/// values.
pub fn title(h: &ContinuationHeader, what: &str) -> String {
    title_of((&h.model, &h.variant), &h.fixed, what)
}

/// [`title`] of a model and variant with `fixed` values.
pub fn title_of((model, variant): (&str, &str), fixed: &[Fixed], what: &str) -> String {
    let fixed: Vec<String> = fixed
        .iter()
        .map(|f| format!("{} = {}", f.name, f.value))
        .collect();
    match fixed.is_empty() {
        true => format!("{model} ({variant}): {what}"),
        false => format!("{model} ({variant}): {what}, {}", fixed.join(", ")),
    }
}

/// What a run found, a line per branch: its points, the bifurcations
/// located (tag and parameter value) and why it ended.
pub fn summary(doc: &ContinuationJson) -> Vec<String> {
    let vary = &doc.header.vary;
    doc.branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let tags: Vec<String> = b
                .points
                .iter()
                .filter(|p| !p.tag.is_empty())
                .map(|p| format!("{} {vary} = {:.6}", p.tag, p.value))
                .collect();
            let stable = b.points.iter().filter(|p| p.stable).count();
            let counts = (b.points.len(), "points", stable);
            branch_line(i, counts, &tags, &b.reason)
        })
        .collect()
}

/// A summary's line for branch `i` (from 0): its `(count, noun, stable)`
/// points, the bifurcations located, why it ended.
pub fn branch_line(
    i: usize,
    (count, noun, stable): (usize, &str, usize),
    tags: &[String],
    reason: &str,
) -> String {
    let located = match tags.is_empty() {
        true => "no bifurcation located".to_string(),
        false => tags.join(", "),
    };
    format!(
        "branch {}: {count} {noun} ({stable} stable), {located}; {reason}",
        i + 1
    )
}
