//! The documents of `pendula continue --curve`: JSON `{"header",
//! "complete", "reason", "curves"}`, CSV one row per point of every curve,
//! and the figure of the curves in the (A, B) plane with their
//! codimension-two points marked.

use crate::analysis::curve::{Curve, CurvePoint};
use crate::report::chart::Fixed;
use crate::report::stability::Complex;
use serde::{Deserialize, Serialize};

/// A parameter of the curve and its interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SpanJson {
    /// Its name.
    pub name: String,
    /// FROM.
    pub from: f64,
    /// TO.
    pub to: f64,
}

/// What the curves were computed from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CurveHeader {
    /// The command line (without `--out`, `--plot`, `--format`).
    pub command: String,
    /// The model's name.
    pub model: String,
    /// The variant.
    pub variant: String,
    /// The curves' condition: `fold` (a multiplier +1), `PD` (−1) or `NS`
    /// (a pair μμ' = 1).
    pub condition: String,
    /// A: free along the curves within its interval; the start's branch
    /// goes over it.
    pub first: SpanJson,
    /// B: from FROM (where the curves start) toward TO.
    pub second: SpanJson,
    /// Every other parameter, by name.
    pub fixed: Vec<Fixed>,
    /// The orbits: `forced` or `isolated`.
    pub family: String,
    /// The state's names: coordinates, then velocities.
    pub state: Vec<String>,
    /// FNV-1a hash of the model file (hex).
    pub model_hash: String,
    /// The pendula version.
    pub version: String,
}

/// The header of a curve's document: `command` the command line that asks
/// it, the two parameters and their intervals, the fixed values, the
/// family's name and the state's.
pub fn header(
    m: &crate::model::Model,
    variant: &str,
    request: &crate::analysis::CurveRequest,
    state: &[String],
    command: String,
) -> CurveHeader {
    let span = |s: &crate::analysis::Span| SpanJson {
        name: s.name.clone(),
        from: s.from,
        to: s.to,
    };
    CurveHeader {
        command,
        model: m.name.clone(),
        variant: variant.to_string(),
        condition: request.condition.name().into(),
        first: span(&request.first),
        second: span(&request.second),
        fixed: Fixed::sorted(&request.fixed),
        family: crate::report::continuation::family_name(&request.family, state),
        state: state.to_vec(),
        model_hash: format!("{:016x}", crate::model::source_hash(&m.source)),
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}

/// A point of a curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CurvePointJson {
    /// A.
    pub first: f64,
    /// B.
    pub second: f64,
    /// The orbit's period.
    pub period: f64,
    /// Its state at time 0, by the header's state names.
    pub state: Vec<f64>,
    /// The Floquet multipliers (the trivial ones left out), largest modulus
    /// first.
    pub multipliers: Vec<Complex>,
    /// The test functions' values, by the curve's `tests`.
    pub tests: Vec<f64>,
    /// Of an NS curve: whether the pair μμ' = 1 is on the unit circle (a
    /// torus bifurcation) rather than real (a neutral saddle, not a
    /// bifurcation); absent on other curves.
    pub torus: Option<bool>,
    /// The codimension-two point located here: `CP` (cusp), `LPPD`
    /// (fold-flip), `GPD` (generalized period doubling), `R1`…`R4` (strong
    /// resonances 1:k), `turn` (B turns back: a tongue's tip), or empty.
    pub tag: String,
}

/// A curve followed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CurveJson {
    /// Which point of its kind it started from (1 the first along A).
    pub start: usize,
    /// Whether it is a curve of rest (the trivial orbit of a parametric
    /// model: the state is no unknown).
    pub rest: bool,
    /// The test functions watched along it, by the tag each locates.
    pub tests: Vec<String>,
    /// Whether it got where it was asked (B's TO, B's FROM again, or out of
    /// A's interval).
    pub complete: bool,
    /// Why it ended.
    pub reason: String,
    /// Its points in order of arclength, the located ones among them.
    pub points: Vec<CurvePointJson>,
}

/// The JSON document of `continue --curve`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CurvesJson {
    /// What they were computed from.
    pub header: CurveHeader,
    /// Whether every curve is complete (else the exit code is 4).
    pub complete: bool,
    /// Why the first curve ended.
    pub reason: String,
    /// One curve per start asked for (`--from`).
    pub curves: Vec<CurveJson>,
}

fn point(p: &CurvePoint) -> CurvePointJson {
    CurvePointJson {
        first: p.first,
        second: p.second,
        period: p.period,
        state: p.state.clone(),
        multipliers: p
            .multipliers
            .iter()
            .map(|z| Complex { re: z.re, im: z.im })
            .collect(),
        tests: p.tests.clone(),
        torus: p.torus,
        tag: p.tag.map_or(String::new(), |t| t.name()),
    }
}

/// The document of `curves` (each with the index it started from) under
/// `header`.
pub fn json(header: CurveHeader, curves: &[(usize, Curve)]) -> CurvesJson {
    let curves: Vec<CurveJson> = curves
        .iter()
        .map(|(start, c)| CurveJson {
            start: *start,
            rest: c.rest,
            tests: c.tests.iter().map(|t| t.name()).collect(),
            complete: c.complete(),
            reason: c.reason(),
            points: c.points.iter().map(point).collect(),
        })
        .collect();
    CurvesJson {
        header,
        complete: curves.iter().all(|c| c.complete),
        reason: curves.first().map_or(String::new(), |c| c.reason.clone()),
        curves,
    }
}

/// The CSV: `curve` (its start), A's and B's names, `period`, `test_<tag>`
/// per test function, `torus`, `tag`, then the state by its names.
pub fn csv(doc: &CurvesJson) -> String {
    let h = &doc.header;
    let tests = doc.curves.first().map_or(&[][..], |c| &c.tests[..]);
    let mut head = vec![
        "curve".to_string(),
        h.first.name.clone(),
        h.second.name.clone(),
    ];
    head.push("period".into());
    head.extend(tests.iter().map(|t| format!("test_{t}")));
    head.extend(["torus".into(), "tag".into()]);
    head.extend(h.state.iter().cloned());
    let mut out = head.join(",") + "\n";
    for c in &doc.curves {
        for p in &c.points {
            let mut row = vec![
                c.start.to_string(),
                p.first.to_string(),
                p.second.to_string(),
            ];
            row.push(p.period.to_string());
            row.extend(p.tests.iter().map(|v| v.to_string()));
            row.push(p.torus.map_or(String::new(), |t| t.to_string()));
            row.push(p.tag.clone());
            row.extend(p.state.iter().map(|v| v.to_string()));
            out += &(row.join(",") + "\n");
        }
    }
    out
}

/// A curve's name: its condition, of rest or of orbits, and its start.
#[cfg(feature = "figures")]
fn name(h: &CurveHeader, c: &CurveJson) -> String {
    let of = if c.rest { "of rest" } else { "" };
    let kind = match h.condition.as_str() {
        "fold" if c.rest => "multiplier +1",
        "fold" => "fold",
        "PD" => "period doubling",
        _ => "Neimark-Sacker",
    };
    format!("{kind} {of} from point {}", c.start).replace("  ", " ")
}

/// The figure: every curve in the (A, B) plane, named; on an NS curve the
/// neutral saddle's stretches dashed (drawn as "unstable"); the
/// codimension-two points marked with their tags and values.
#[cfg(feature = "figures")]
pub fn figure(doc: &CurvesJson) -> crate::report::figures::ResponseFigure {
    let h = &doc.header;
    let (a, b) = (&h.first.name, &h.second.name);
    let branches = doc
        .curves
        .iter()
        .map(|c| {
            let pts = c
                .points
                .iter()
                .map(|p| (p.first, p.second, p.torus.unwrap_or(true)))
                .collect();
            (name(h, c), pts)
        })
        .collect();
    // a point two curves share (one curve started twice) marked once
    let mut marks: Vec<(f64, f64, String)> = Vec::new();
    for p in doc.curves.iter().flat_map(|c| c.points.iter()) {
        let label = format!("{} {a} = {:.5}, {b} = {:.5}", p.tag, p.first, p.second);
        if !p.tag.is_empty() && marks.iter().all(|m| m.2 != label) {
            marks.push((p.first, p.second, label));
        }
    }
    let what = format!("{} curves", h.condition);
    crate::report::figures::ResponseFigure {
        title: crate::report::continuation::title_of((&h.model, &h.variant), &h.fixed, &what),
        x_axis: a.clone(),
        y_axis: b.clone(),
        branches,
        marks,
        curves: vec![],
        // dashed: a neutral saddle's stretch of an NS curve
        stability: (h.condition == "NS").then_some(["torus", "neutral saddle"]),
        from_zero: false,
    }
}

/// A chart's JSON document as read back (`chart --format json`).
#[cfg_attr(not(feature = "figures"), allow(dead_code))] // the cells are drawn only
#[derive(Deserialize)]
struct ChartRead {
    header: crate::report::chart::ChartHeader,
    cells: Vec<crate::analysis::Cell>,
}

/// The chart of `text` read back and whether its axes are (B, A) rather
/// than (A, B): an error in words where the text is not a chart of two
/// parameters or its axes are not `a` and `b`.
fn chart_under((a, b): &(String, String), text: &str) -> Result<(ChartRead, bool), String> {
    let read: ChartRead =
        serde_json::from_str(text).map_err(|e| format!("not a chart document: {e}"))?;
    let x = &read.header.grid.x;
    let y = read.header.grid.y.as_ref();
    let y = y.ok_or("a chart over one parameter: the curves need two")?;
    let swapped = match (x.name == *a && y.name == *b, x.name == *b && y.name == *a) {
        (true, _) => false,
        (_, true) => true,
        _ => {
            return Err(format!(
                "the chart is over ({}, {}), the curves over ({a}, {b})",
                x.name, y.name
            ));
        }
    };
    Ok((read, swapped))
}

/// Whether `text` is a chart over A and B (either way round), before the
/// curves are drawn over it: the error of [`over_chart`] if not.
pub fn check_over(a: &str, b: &str, text: &str) -> Result<(), String> {
    chart_under(&(a.into(), b.into()), text).map(|_| ())
}

/// The curves drawn over the chart of `chart_text` (a `chart --format
/// json` document over the same two parameters, either way round): its
/// largest modulus per cell, each curve in dots with its legend entry, the
/// codimension-two points as marks of their A. An error in words where the
/// text is not a chart of two parameters or its axes are not A and B.
#[cfg(feature = "figures")]
pub fn over_chart(
    doc: &CurvesJson,
    chart_text: &str,
) -> Result<crate::report::figures::StabilityChart, String> {
    let h = &doc.header;
    let axes = (h.first.name.clone(), h.second.name.clone());
    let (read, swapped) = chart_under(&axes, chart_text)?;
    let (x, y) = (
        &read.header.grid.x,
        read.header.grid.y.as_ref().expect("two axes"),
    );
    let chart = crate::analysis::Chart {
        x: x.clone(),
        y: Some(y.clone()),
        cells: read.cells,
    };
    let title = format!(
        "{} ({}): {} curves over the largest Floquet modulus",
        h.model, h.variant, h.condition
    );
    let mut f = crate::report::chart::figure(&chart, title);
    let place = |p: &CurvePointJson| match swapped {
        false => (p.first, p.second),
        true => (p.second, p.first),
    };
    f.curves = doc
        .curves
        .iter()
        .map(|c| (name(h, c), c.points.iter().map(place).collect()))
        .collect();
    f.marks = doc
        .curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| !p.tag.is_empty())
        .map(|p| (place(p).0, p.tag.clone()))
        .collect();
    Ok(f)
}

/// What a run found, a line per curve: its points, the codimension-two
/// points located and why it ended.
pub fn summary(doc: &CurvesJson) -> Vec<String> {
    let (a, b) = (&doc.header.first.name, &doc.header.second.name);
    doc.curves
        .iter()
        .map(|c| {
            let tags: Vec<String> = c
                .points
                .iter()
                .filter(|p| !p.tag.is_empty())
                .map(|p| format!("{} {a} = {:.6}, {b} = {:.6}", p.tag, p.first, p.second))
                .collect();
            let located = match tags.is_empty() {
                true => "no codimension-two point located".to_string(),
                false => tags.join("; "),
            };
            format!(
                "{} curve from point {}: {} points; {located}; {}",
                doc.header.condition,
                c.start,
                c.points.len(),
                c.reason
            )
        })
        .collect()
}
