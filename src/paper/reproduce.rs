//! `pendula reproduce`: everything the paper shows, regenerated — derivations,
//! solutions and audits of every bundled model, standalone LaTeX documents,
//! Tables 1–5, the figures — with an index `report.md` stating the findings.
//!
//! All files are computed first and then written one by one atomically, so an
//! interrupted run leaves no half-written file; the output does not depend on
//! timing or on the number of threads.

use super::{PaperError, equations, solutions, tables};
use crate::io::{IoError, check_writable, toml_files, write_atomic, write_atomic_bytes};
use crate::model::Model;
use crate::report::figures::{Figure, StabilityCell, StabilityChart, render};
use crate::report::{self, Format};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

pub(super) enum Content {
    Text(String),
    Bytes(Vec<u8>),
}

/// The files of a run, written only once all are computed.
pub(super) struct Output {
    files: Vec<(PathBuf, Content)>,
    root: PathBuf,
}

impl Output {
    pub(super) fn text(&mut self, name: &str, s: String) {
        self.files.push((self.root.join(name), Content::Text(s)));
    }
    pub(super) fn figure<F: Figure>(&mut self, stem: &str, fig: &F) -> Result<(), PaperError> {
        let (svg, png) = render(fig).map_err(|source| PaperError::Draw {
            name: stem.to_string(),
            source,
        })?;
        self.files
            .push((self.root.join(format!("{stem}.svg")), Content::Text(svg)));
        self.files
            .push((self.root.join(format!("{stem}.png")), Content::Bytes(png)));
        Ok(())
    }
}

/// A figure's computation failed.
pub(super) fn figure_error(stem: &str, e: PaperError) -> PaperError {
    PaperError::Figure {
        name: stem.to_string(),
        source: Box::new(e),
    }
}

/// A figure's section of the report: heading, the PNG, what it shows.
pub(super) fn figure_paragraph(heading: &str, alt: &str, stem: &str, text: &str) -> String {
    format!("### {heading}\n\n![{alt}]({stem}.png)\n\n{text}\n\n")
}

/// x intervals where the row of the chart nearest `y` is unstable, as text
/// (`a–b`; an interval of one grid cell is that cell's x).
pub(super) fn tongues(chart: &StabilityChart, y: f64) -> Vec<String> {
    let j = (0..chart.y.len())
        .min_by(|a, b| (chart.y[*a] - y).abs().total_cmp(&(chart.y[*b] - y).abs()))
        .unwrap_or(0);
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for (i, v) in chart.values[j].iter().enumerate() {
        let unstable = matches!(v, StabilityCell::Modulus(x) if *x > 1.0 + 1e-6);
        match (unstable, open) {
            (true, None) => open = Some(chart.x[i]),
            (false, Some(a)) => {
                out.push((a, chart.x[i - 1]));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(a) = open {
        out.push((a, chart.x[chart.x.len() - 1]));
    }
    out.iter()
        .map(|(a, b)| {
            if a == b {
                format!("{a:.3}")
            } else {
                format!("{a:.3}–{b:.3}")
            }
        })
        .collect()
}

/// The report's parts, filled in stage by stage and joined by [`Parts::index`].
#[derive(Default)]
pub(super) struct Parts {
    /// Rows of the derivations table.
    derivation_rows: String,
    /// One line per audit file.
    audits: String,
    /// Lines of the findings.
    pub(super) findings: String,
    /// The figures' paragraphs.
    pub(super) figures: String,
    /// The tables' paragraph.
    pub(super) tables: String,
    model2: String,
    /// Paragraphs of "Beyond the paper".
    beyond: String,
}

/// The paths a run reads, checked before anything is computed.
struct Inputs {
    models: Vec<PathBuf>,
    model1: PathBuf,
    model2: PathBuf,
    pendulum: PathBuf,
    duffing: PathBuf,
}

impl Inputs {
    fn locate(derivations: &Path, data: &Path) -> Result<Self, PaperError> {
        let models = toml_files(derivations);
        if models.is_empty() {
            return Err(IoError::Locate {
                path: derivations.display().to_string(),
                message: "no model file (*.toml) here; pass --derivations DIR".into(),
            }
            .into());
        }
        if !data.is_file() {
            return Err(IoError::Locate {
                path: data.display().to_string(),
                message: "not found (the printed Tables 1-5); pass --data FILE".into(),
            }
            .into());
        }
        Ok(Inputs {
            models,
            model1: derivations.join(super::MODEL1_FILE),
            model2: derivations.join(super::MODEL2_FILE),
            pendulum: derivations.join("simple_pendulum.toml"),
            duffing: derivations.join("damped_duffing.toml"),
        })
    }

    /// The progress bar's length: one step per model and per figure stage.
    fn steps(&self) -> u64 {
        self.models.len() as u64
            + if self.model1.is_file() { 5 + 5 } else { 0 }
            + 2
            + u64::from(self.pendulum.is_file())
            + u64::from(self.duffing.is_file())
    }
}

/// Run it: `derivations` holds the model files, `data` the printed tables.
pub fn run(derivations: &Path, data: &Path, out: &Path, order: i64) -> Result<(), PaperError> {
    check_writable(out)?;
    let started = std::time::Instant::now();
    let inputs = Inputs::locate(derivations, data)?;
    let pb = ProgressBar::new(inputs.steps());
    pb.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut o = Output {
        files: Vec::new(),
        root: out.to_path_buf(),
    };
    let mut parts = Parts::default();
    // model 1's solutions, kept for the tables when derived at their order
    let mut model1_solutions = None;
    for path in &inputs.models {
        let m = Model::load(path).map_err(crate::derive::DeriveError::from)?;
        pb.set_message(format!("derivations: {}", m.name));
        let role = (*path == inputs.model1, *path == inputs.model2);
        let found = derivations_of(&mut o, &mut parts, &m, order, role)?;
        if *path == inputs.model1 {
            model1_solutions = found;
        }
        pb.inc(1);
    }
    if !inputs.model1.is_file() {
        let why = format!(
            "Not made: {} holds no `elliptic_pendulum.toml` (the paper's model 1).\n",
            derivations.display()
        );
        parts.tables = why.clone();
        parts.figures = why;
    } else {
        let m = Model::load(&inputs.model1).map_err(crate::derive::DeriveError::from)?;
        super::model1_report::model1(
            &mut o,
            &mut parts,
            &m,
            data,
            model1_solutions.as_deref(),
            &pb,
        )?;
    }
    pb.set_message("model 2: solution, cases, stability chart");
    if inputs.model2.is_file() {
        let m = Model::load(&inputs.model2).map_err(crate::derive::DeriveError::from)?;
        model2(&mut o, &mut parts, &m)?;
    }
    pb.inc(1);
    pb.set_message("report.md");
    if inputs.pendulum.is_file() {
        pb.set_message("beyond the paper: the pendulum's backbone");
        let m = Model::load(&inputs.pendulum).map_err(crate::derive::DeriveError::from)?;
        parts.beyond += &backbone(&mut o, &m)?;
        pb.inc(1);
    }
    if inputs.duffing.is_file() {
        pb.set_message("beyond the paper: the weak Duffing response");
        let m = Model::load(&inputs.duffing).map_err(crate::derive::DeriveError::from)?;
        parts.beyond += &weak_duffing(&mut o, &m)?;
        pb.inc(1);
    }
    o.text("report.md", parts.index());
    pb.inc(1);
    let n = o.files.len();
    o.write()?;
    pb.finish_and_clear();
    eprintln!(
        "pendula: wrote {n} files under {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

impl Output {
    /// A periodic solution's text, LaTeX and JSON files `stem.{txt,tex,json}`.
    pub(super) fn solution(
        &mut self,
        stem: &str,
        sol: &crate::solve::PeriodicSolution,
        (model, variant): (&str, &str),
    ) {
        use crate::report::solution::{json, latex, text};
        self.text(&format!("{stem}.txt"), text(sol, model, variant));
        self.text(&format!("{stem}.tex"), latex(sol, model, variant));
        let doc = report::json_text(&json(sol, model, variant));
        self.text(&format!("{stem}.json"), doc);
    }

    /// Write every file, each atomically.
    fn write(&self) -> Result<(), PaperError> {
        for (p, c) in &self.files {
            match c {
                Content::Text(s) => write_atomic(p, s)?,
                Content::Bytes(b) => write_atomic_bytes(p, b)?,
            }
        }
        Ok(())
    }
}

impl Parts {
    /// `report.md`: findings, audits, tables, figures, model 2, beyond the
    /// paper, and the table of derivations.
    fn index(&self) -> String {
        let mut index = String::from(
            "# pendula report\n\nRegenerated by `pendula reproduce` from the model files in `derivations/` and the printed tables in `data/paper_tables.csv`.\n\n## Findings\n\n",
        );
        index += &self.findings;
        if !self.audits.is_empty() {
            index +=
                "- The printed equations against the derivation (details in the audit files):\n";
            for l in self.audits.lines() {
                index += &format!("  {l}\n");
            }
        }
        if !self.tables.is_empty() {
            index += &format!("\n## Tables 1–5\n\n{}", self.tables);
        }
        if !self.figures.is_empty() {
            index += &format!(
                "\n## Figures\n\nSVG files next to each PNG.\n\n{}",
                self.figures
            );
        }
        if !self.model2.is_empty() {
            index += &format!("\n## Model 2\n\n{}", self.model2);
        }
        if !self.beyond.is_empty() {
            index += &format!("\n## Beyond the paper\n\n{}", self.beyond);
        }
        index += "\n## Derivations, solutions and LaTeX documents\n\n| model | variant | derivation | periodic solution | LaTeX |\n|---|---|---|---|---|\n";
        index += &self.derivation_rows;
        index
    }
}

/// The solution of each variant of a model, by name.
type Solved = (
    String,
    Result<crate::solve::PeriodicSolution, crate::solve::PerturbationError>,
);

/// One model's derivations, solutions, LaTeX documents and audits; for the
/// paper's model 1 (`is_model1`) returns the solutions of Tables 1–5's
/// variants when derived at the bundled order.
fn derivations_of(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    order: i64,
    (is_model1, is_model2): (bool, bool),
) -> Result<Option<Vec<crate::solve::PeriodicSolution>>, PaperError> {
    let refs = equations::load_for(m)?;
    let top = order.max(equations::required_order(&refs));
    let all = crate::derive::derive_all(m, top)?;
    // each variant's hierarchy is solved once, for its documents and the audit
    let solved: Vec<_> = all
        .iter()
        .map(|d| crate::solve::solve(&d.series, &d.quasilinear))
        .collect();
    for (d, sol) in all.iter().zip(&solved) {
        parts.derivation_rows += &variant_files(o, m, d, sol, is_model2);
    }
    if !refs.is_empty() {
        let cmp = equations::compare_all(&refs, &all)?;
        let name = format!("audit/{}.md", m.name);
        o.text(&name, equations::text(&cmp));
        parts.audits += &format!("- [{}]({name}): {}\n", m.name, equations::summary(&cmp));
    }
    let pairs = || -> Vec<Solved> {
        all.iter()
            .zip(&solved)
            .map(|(d, s)| (d.variant.clone(), s.clone()))
            .collect()
    };
    let found = (is_model1 && top == crate::export::BUNDLED_ORDER)
        .then(|| {
            let wanted = tables::variants(m);
            let found: Vec<_> = wanted
                .iter()
                .filter_map(|v| {
                    all.iter()
                        .zip(&solved)
                        .find(|(d, _)| d.variant == *v)
                        .and_then(|(_, s)| s.as_ref().ok().cloned())
                })
                .collect();
            (found.len() == wanted.len()).then_some(found)
        })
        .flatten();
    solution_audit(o, parts, m, (order, top), pairs)?;
    Ok(found)
}

/// A variant's derivation, solution and LaTeX files; returns its row of the
/// derivations table.
fn variant_files(
    o: &mut Output,
    m: &Model,
    d: &crate::derive::Derivation,
    sol: &Result<crate::solve::PeriodicSolution, crate::solve::PerturbationError>,
    is_model2: bool,
) -> String {
    let v = &d.variant;
    let stem = format!("derivations/{}.{}", m.name, v);
    for (ext, f) in [
        ("txt", Format::Text),
        ("tex", Format::Latex),
        ("json", Format::Json),
    ] {
        o.text(&format!("{stem}.{ext}"), report::render(d, f));
    }
    let solution = match sol {
        Ok(sol) => {
            let sstem = format!("solutions/{}.{}", m.name, v);
            o.solution(&sstem, sol, (&m.name, v));
            format!("[txt]({sstem}.txt) [tex]({sstem}.tex) [json]({sstem}.json)")
        }
        Err(e @ crate::solve::PerturbationError::TimeDependentOperator { .. }) if is_model2 => {
            format!("none as it stands ({e}); with Φ as a series in b: see Model 2 below")
                .replace('|', "/")
        }
        Err(e) => format!("none: {e}").replace('|', "/"),
    };
    let doc = format!("latex/{}.{}.tex", m.name, v);
    o.text(&doc, crate::export::latex_document(d, sol.as_ref()));
    format!(
        "| {} | {v} | [txt]({stem}.txt) [tex]({stem}.tex) [json]({stem}.json) | {solution} | [document]({doc}) |\n",
        m.name
    )
}

/// The printed periodic solutions of `m` (if any) against its variants'.
fn solution_audit(
    o: &mut Output,
    parts: &mut Parts,
    m: &Model,
    (order, top): (i64, i64),
    pairs: impl FnOnce() -> Vec<Solved>,
) -> Result<(), PaperError> {
    let printed = solutions::load_solutions_for(m)?;
    let doc = if printed.is_empty() {
        None
    } else if printed.iter().any(|p| p.parametric.is_some()) {
        // solved with a Hill operator as a series: only through the printed orders
        solutions::audit(m, 0)?
    } else if solutions::audit_order(&printed, order) == top {
        Some(solutions::audit_text(m, top, &printed, &pairs())?)
    } else {
        solutions::audit(m, order)?
    };
    let Some(doc) = doc else {
        return Ok(());
    };
    let name = format!("audit/{}.solutions.md", m.name);
    o.text(&name, doc);
    let mut labels: Vec<&str> = printed
        .iter()
        .map(|p| p.label.split(',').next().unwrap_or(&p.label))
        .collect();
    labels.dedup();
    parts.audits += &format!(
        "- [{} solutions]({name}): the printed periodic solutions ({}) against each variant's solution\n",
        m.name,
        labels.join(", ")
    );
    Ok(())
}

/// Model 2's section, from its cases.
fn model2(o: &mut Output, parts: &mut Parts, m: &Model) -> Result<(), PaperError> {
    match super::model2::load_cases(m)? {
        Some(cases) => {
            let sec = super::model2::report::section(o, m, &cases)?;
            parts.findings += &sec.findings;
            parts.model2 = sec.text;
        }
        None => {
            parts.model2 = format!(
                "Not made: {} holds no cases of model 2.\n",
                super::reference_dir(m).display()
            )
        }
    }
    Ok(())
}

/// The free pendulum's backbone: continued orbits against Lindstedt.
fn backbone(o: &mut Output, m: &Model) -> Result<String, PaperError> {
    let stem = "figures/backbone_pendulum";
    let b = super::backbone::backbone(m).map_err(|e| figure_error(stem, e))?;
    o.figure(stem, &b.figure)?;
    let errors: Vec<String> = b
        .errors
        .iter()
        .map(|(n, e)| format!("{e:.1e} through μ⁻{}", super::backbone::superscript(*n)))
        .collect();
    Ok(figure_paragraph(
        "The free pendulum's backbone",
        "pendulum backbone",
        stem,
        &format!(
            "The frequency of the simple pendulum's free oscillation against its amplitude θ₀: {} periodic orbits continued in θ₀ from 0.05 to 3 (`pendula continue derivations/simple_pendulum.toml --vary q=0.05:3 --set mu=1`), and the Lindstedt–Poincaré series (`pendula solve derivations/simple_pendulum.toml --lindstedt q:A --convention initial --order 8`, θ₀ = A/μ). For θ₀ ≤ 1 the series' largest relative error against the orbits is {}; towards θ₀ = π, where the period diverges, every truncation leaves the backbone.",
            b.branch.points.len(),
            errors.join(", ")
        ),
    ))
}

/// The weak Duffing oscillator: slow-flow fixed points against continuation.
fn weak_duffing(o: &mut Output, m: &Model) -> Result<String, PaperError> {
    let stem = "figures/response_weak_duffing";
    let mu = 10.0;
    let r = super::weak_response::weak_response(m, mu).map_err(|e| figure_error(stem, e))?;
    o.figure(stem, &r.figure)?;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let continued: Vec<f64> = r
        .branch
        .points
        .iter()
        .filter(|p| p.tag == Some(crate::numeric::continuation::Tag::Fold))
        .map(|p| mu * mu * (p.value - 1.0))
        .collect();
    Ok(figure_paragraph(
        "The weak damped Duffing oscillator through its primary resonance",
        "weak Duffing response",
        stem,
        &format!(
            "The variant `weak` of `damped_duffing.toml` (X'' + Ω²X = μ⁻²(f cos τ − δX' − β₃X³)) near Ω = 1 + σ/μ², δ = 0.5, f = 1, β₃ = 1: the fixed points of the first-order slow flow (`pendula solve derivations/damped_duffing.toml --variant weak --resonance \"Omega = 1 + sigma*mu^-2\"`), stable solid and unstable dashed by the slow flow's Jacobian, and the 2π-periodic orbits of the exact equations continued in Ω at μ = {mu} (stability by their Floquet multipliers). The closed form folds at σ = {}, the continuation at σ = {}; the difference falls as μ⁻² (tested at μ = 5, 10, 20).",
            list(&r.closed_folds),
            list(&continued)
        ),
    ))
}
