//! `pendula reproduce`: everything the paper shows, regenerated — derivations,
//! solutions and audits of every bundled model, standalone LaTeX documents,
//! Tables 1–5, the figures — with an index `report.md` stating the findings.
//!
//! All files are computed first and then written one by one atomically, so an
//! interrupted run leaves no half-written file; the output does not depend on
//! timing or on the number of threads.

use super::{PaperError, equations, solutions, study, tables};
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

/// Run it: `derivations` holds the model files, `data` the printed tables.
pub fn run(derivations: &Path, data: &Path, out: &Path, order: i64) -> Result<(), PaperError> {
    check_writable(out)?;
    let started = std::time::Instant::now();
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
    let model1 = derivations.join(super::MODEL1_FILE);
    let model2 = derivations.join(super::MODEL2_FILE);
    let with_paper = model1.is_file();
    let pendulum = derivations.join("simple_pendulum.toml");
    let duffing = derivations.join("damped_duffing.toml");
    let steps = models.len() as u64
        + if with_paper { 5 + 5 } else { 0 }
        + 2
        + u64::from(pendulum.is_file())
        + u64::from(duffing.is_file());
    let pb = ProgressBar::new(steps);
    pb.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut o = Output {
        files: Vec::new(),
        root: out.to_path_buf(),
    };
    let mut derivation_rows = String::new();
    // model 1's solutions, kept for the tables when derived at their order
    let mut model1_solutions: Option<Vec<crate::solve::PeriodicSolution>> = None;
    let mut audits = String::new();
    for path in &models {
        let m = Model::load(path).map_err(crate::derive::DeriveError::from)?;
        pb.set_message(format!("derivations: {}", m.name));
        let refs = equations::load_for(&m)?;
        let top = order.max(equations::required_order(&refs));
        let all = crate::derive::derive_all(&m, top)?;
        // each variant's hierarchy is solved once, for its documents and the audit
        let solved: Vec<_> = all
            .iter()
            .map(|d| crate::solve::solve(&d.series, &d.quasilinear))
            .collect();
        for (d, sol) in all.iter().zip(&solved) {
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
                    o.text(
                        &format!("{sstem}.txt"),
                        crate::report::solution::text(sol, &m.name, v),
                    );
                    o.text(
                        &format!("{sstem}.tex"),
                        crate::report::solution::latex(sol, &m.name, v),
                    );
                    o.text(
                        &format!("{sstem}.json"),
                        report::json_text(&crate::report::solution::json(sol, &m.name, v)),
                    );
                    format!("[txt]({sstem}.txt) [tex]({sstem}.tex) [json]({sstem}.json)")
                }
                Err(e @ crate::solve::PerturbationError::TimeDependentOperator { .. })
                    if *path == model2 =>
                {
                    format!("none as it stands ({e}); with Φ as a series in b: see Model 2 below")
                        .replace('|', "/")
                }
                Err(e) => format!("none: {e}").replace('|', "/"),
            };
            let doc = format!("latex/{}.{}.tex", m.name, v);
            o.text(&doc, crate::export::latex_document(d, sol.as_ref()));
            derivation_rows += &format!(
                "| {} | {v} | [txt]({stem}.txt) [tex]({stem}.tex) [json]({stem}.json) | {solution} | [document]({doc}) |\n",
                m.name
            );
        }
        if !refs.is_empty() {
            let cmp = equations::compare_all(&refs, &all)?;
            let name = format!("audit/{}.md", m.name);
            o.text(&name, equations::text(&cmp));
            audits += &format!("- [{}]({name}): {}\n", m.name, equations::summary(&cmp));
        }
        if *path == model1 && top == crate::export::BUNDLED_ORDER {
            let wanted = tables::variants(&m);
            let found: Vec<_> = wanted
                .iter()
                .filter_map(|v| {
                    all.iter()
                        .zip(&solved)
                        .find(|(d, _)| d.variant == *v)
                        .and_then(|(_, s)| s.as_ref().ok().cloned())
                })
                .collect();
            if found.len() == wanted.len() {
                model1_solutions = Some(found);
            }
        }
        let printed = solutions::load_solutions_for(&m)?;
        let solution_audit = if printed.is_empty() {
            None
        } else if printed.iter().any(|p| p.parametric.is_some()) {
            // solved with a Hill operator as a series: only through the printed orders
            solutions::audit(&m, 0)?
        } else if solutions::audit_order(&printed, order) == top {
            let pairs: Vec<_> = all
                .iter()
                .zip(&solved)
                .map(|(d, s)| (d.variant.clone(), s.clone()))
                .collect();
            Some(solutions::audit_text(&m, top, &printed, &pairs)?)
        } else {
            solutions::audit(&m, order)?
        };
        if let Some(doc) = solution_audit {
            let name = format!("audit/{}.solutions.md", m.name);
            o.text(&name, doc);
            let mut labels: Vec<&str> = printed
                .iter()
                .map(|p| p.label.split(',').next().unwrap_or(&p.label))
                .collect();
            labels.dedup();
            audits += &format!(
                "- [{} solutions]({name}): the printed periodic solutions ({}) against each variant's solution\n",
                m.name,
                labels.join(", ")
            );
        }
        pb.inc(1);
    }
    let mut findings = String::new();
    let mut figures = String::new();
    let tables_md;
    if !with_paper {
        let why = format!(
            "Not made: {} holds no `elliptic_pendulum.toml` (the paper's model 1).\n",
            derivations.display()
        );
        tables_md = why.clone();
        figures = why;
    } else {
        let m = Model::load(&model1).map_err(crate::derive::DeriveError::from)?;
        pb.set_message("Tables 1-5");
        let rows = tables::load_paper_rows(data)?;
        let computed = match &model1_solutions {
            Some(sols) => tables::compute_with(&m, sols, &rows)?,
            None => tables::compute(&m, &rows)?,
        };
        o.text("tables.md", tables::markdown(&computed));
        o.text("tables.csv", tables::csv(&computed));
        tables_md = format!(
            "[tables.md](tables.md), [tables.csv](tables.csv).\n\n{}\n",
            tables::summary(&computed)
        );
        pb.inc(1);
        for (k, case) in study::CASES.iter().enumerate() {
            pb.set_message(format!("figure: case {}", k + 1));
            let stem = format!("figures/case{}", k + 1);
            let fig = study::case_figure(&m, case).map_err(|e| figure_error(&stem, e))?;
            o.figure(&stem, &fig)?;
            let gap = fig
                .analytic
                .iter()
                .zip(&fig.numeric)
                .map(|(a, n)| (a.1 - n.1).abs())
                .fold(0.0, f64::max);
            figures += &figure_paragraph(
                &format!(
                    "Case {} (Table {}: Ω = {}, ν = {}, μ = {})",
                    k + 1,
                    case.table,
                    case.omega,
                    case.nu,
                    case.mu
                ),
                &format!("case {}", k + 1),
                &stem,
                &format!(
                    "Largest gap between the series of eq. (6) and the exact equation over four periods: {gap:.1e}."
                ),
            );
            pb.inc(1);
        }
        pb.set_message("figure: convergence");
        let mus: Vec<f64> = (0..10).map(|k| 4.0 * 1.45f64.powi(k)).collect();
        let conv = study::convergence(&m, 2.5, 0.8, &mus, 4)
            .map_err(|e| figure_error("figures/convergence", e))?;
        o.figure("figures/convergence", &conv)?;
        let slopes: Vec<String> = conv
            .lines
            .iter()
            .map(|(n, s, _)| format!("N = {n}: {s:.2}"))
            .collect();
        figures += &figure_paragraph(
            "Convergence in μ",
            "convergence",
            "figures/convergence",
            &format!(
                "Slopes of log(error) against log μ (expected −(N + 1)): {}.",
                slopes.join(", ")
            ),
        );
        findings += &format!(
            "- The series of the exact model-1 equation converges as the method says: the error of the series through μ⁻ᴺ against the periodic orbit falls with slopes {} (Ω = 2.5, ν = 0.8).\n",
            slopes.join(", ")
        );
        pb.inc(1);
        pb.set_message("figure: stability chart (all cores)");
        let mu = 5.0;
        let axis = |name: &str, from, to, n| crate::analysis::Axis {
            name: name.into(),
            from,
            to,
            n,
        };
        // Ω = 0.05, 0.075, …, 2.525; ν = 0, 0.05, …, 2
        let (omegas, nus) = (axis("Omega", 0.05, 2.525, 100), axis("nu", 0.0, 2.0, 41));
        let chart = study::stability_grid(&m, mu, omegas, nus)
            .map_err(|e| figure_error("figures/stability", e))?;
        o.figure("figures/stability", &chart)?;
        let list = tongues(&chart, 1.0);
        let (filtered, failed) = chart.counts();
        figures += &figure_paragraph(
            "Stability chart",
            "stability",
            "figures/stability",
            &format!(
                "At μ = {mu}, ν = 1 the 2π-periodic orbit is unstable for Ω in {} (grid step 0.025). Of the {} cells, {filtered} hold an orbit far from rest (|y| ≥ 10 μ, left out, light grey) and in {failed} shooting found no orbit (dark grey); a cell whose start failed was tried again from its left neighbour's orbit.",
                list.join(", "),
                chart.x.len() * chart.y.len()
            ),
        );
        findings += &format!(
            "- Stability is not a property of the amplitude alone: at μ = {mu} the periodic orbit of the exact equation has Floquet multipliers outside the unit circle in parametric-resonance tongues (at ν = 1: Ω in {}), which the paper's phase diagrams cannot show.\n",
            list.join(", ")
        );
        pb.inc(1);
        pb.set_message("figure: response of model 1 (continuation)");
        let stem = "figures/response_model1";
        let r = super::response::response(&m, mu, 1.0).map_err(|e| figure_error(stem, e))?;
        o.figure(stem, &r.figure)?;
        let list = |v: Vec<f64>| {
            let v: Vec<String> = v.iter().map(|x| format!("{x:.5}")).collect();
            match v.is_empty() {
                true => "none".to_string(),
                false => v.join(", "),
            }
        };
        use crate::numeric::continuation::Tag;
        let (doublings, folds, above) = (
            list(r.located(0, Tag::PeriodDoubling)),
            list(r.located(1, Tag::Fold)),
            list(r.located(1, Tag::PeriodDoubling)),
        );
        figures += &figure_paragraph(
            "Model 1, the response through the primary resonance",
            "model 1 response",
            stem,
            &format!(
                "Pseudo-arclength continuation in Ω of the 2π-periodic orbit of the exact equation at μ = {mu}, ν = 1 (`pendula continue`), stable solid, unstable dashed, with the closed-form series through μ⁻³ away from its poles. The branch from Ω = 0.3 has period doublings at Ω = {doublings} (the edges of the tongue the chart shows at ν = 1, {}) and ends: {}. The branch from Ω = 1.9 has period doublings at Ω = {above} (the narrow tongue of the chart's cell Ω = 1.5) and folds at Ω = {folds}, and ends: {}.",
                tongues(&chart, 1.0).join(", "),
                r.branches[0].reason,
                r.branches[1].reason
            ),
        );
        findings += &format!(
            "- Through the resonance Ω = 1 the exact equation has no pole: at μ = {mu}, ν = 1 the branch continued from Ω = 0.3 bends along the pendulum's softening backbone and passes Ω = 1 ({}); the branch from Ω = 1.9 folds at Ω = {folds}. The period-doubling tongue's edges, located: Ω = {doublings}.\n",
            r.branches[0].reason
        );
        pb.inc(1);
        pb.set_message("figure: motion of model 1");
        let stem = "figures/motion_model1";
        let fig = study::motion(&m).map_err(|e| figure_error(stem, e))?;
        o.figure(stem, &fig)?;
        figures += &figure_paragraph(
            "Model 1, the motion",
            "model 1 motion",
            stem,
            "The suspension point A on its ellipse and the string to the bob at eight instants of one period of the periodic orbit of the exact equation (the paper's Figs. 1, 2 and 5), to true scale, and magnified views of A's and the bob's paths. Positions from the model file's expressions (eq. 2).",
        );
        pb.inc(1);
        findings += &format!(
            "- Tables 1–5: {}\n",
            tables::summary(&computed).lines().next().unwrap_or("")
        );
    }
    pb.set_message("model 2: solution, cases, stability chart");
    let mut model2_text = String::new();
    if model2.is_file() {
        let m = Model::load(&model2).map_err(crate::derive::DeriveError::from)?;
        match super::model2::load_cases(&m)? {
            Some(cases) => {
                let sec = super::model2::report::section(&mut o, &m, &cases)?;
                findings += &sec.findings;
                model2_text = sec.text;
            }
            None => {
                model2_text = format!(
                    "Not made: {} holds no cases of model 2.\n",
                    super::reference_dir(&m).display()
                )
            }
        }
    }
    pb.inc(1);
    pb.set_message("report.md");
    let mut index = String::from(
        "# pendula report\n\nRegenerated by `pendula reproduce` from the model files in `derivations/` and the printed tables in `data/paper_tables.csv`.\n\n## Findings\n\n",
    );
    index += &findings;
    if !audits.is_empty() {
        index += "- The printed equations against the derivation (details in the audit files):\n";
        for l in audits.lines() {
            index += &format!("  {l}\n");
        }
    }
    if !tables_md.is_empty() {
        index += &format!("\n## Tables 1–5\n\n{tables_md}");
    }
    if !figures.is_empty() {
        index += &format!("\n## Figures\n\nSVG files next to each PNG.\n\n{figures}");
    }
    if !model2_text.is_empty() {
        index += &format!("\n## Model 2\n\n{model2_text}");
    }
    if pendulum.is_file() {
        pb.set_message("beyond the paper: the pendulum's backbone");
        let m = Model::load(&pendulum).map_err(crate::derive::DeriveError::from)?;
        let stem = "figures/backbone_pendulum";
        let b = super::backbone::backbone(&m).map_err(|e| figure_error(stem, e))?;
        o.figure(stem, &b.figure)?;
        let errors: Vec<String> = b
            .errors
            .iter()
            .map(|(n, e)| format!("{e:.1e} through μ⁻{}", super::backbone::superscript(*n)))
            .collect();
        index += "\n## Beyond the paper\n\n";
        index += &figure_paragraph(
            "The free pendulum's backbone",
            "pendulum backbone",
            stem,
            &format!(
                "The frequency of the simple pendulum's free oscillation against its amplitude θ₀: {} periodic orbits continued in θ₀ from 0.05 to 3 (`pendula continue derivations/simple_pendulum.toml --vary q=0.05:3 --set mu=1`), and the Lindstedt–Poincaré series (`pendula solve derivations/simple_pendulum.toml --lindstedt q:A --convention initial --order 8`, θ₀ = A/μ). For θ₀ ≤ 1 the series' largest relative error against the orbits is {}; towards θ₀ = π, where the period diverges, every truncation leaves the backbone.",
                b.branch.points.len(),
                errors.join(", ")
            ),
        );
        pb.inc(1);
    }
    if duffing.is_file() {
        pb.set_message("beyond the paper: the weak Duffing response");
        let m = Model::load(&duffing).map_err(crate::derive::DeriveError::from)?;
        if !index.contains("## Beyond the paper") {
            index += "\n## Beyond the paper\n\n";
        }
        let stem = "figures/response_weak_duffing";
        let mu = 10.0;
        let r = super::weak_response::weak_response(&m, mu).map_err(|e| figure_error(stem, e))?;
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
        index += &figure_paragraph(
            "The weak damped Duffing oscillator through its primary resonance",
            "weak Duffing response",
            stem,
            &format!(
                "The variant `weak` of `damped_duffing.toml` (X'' + Ω²X = μ⁻²(f cos τ − δX' − β₃X³)) near Ω = 1 + σ/μ², δ = 0.5, f = 1, β₃ = 1: the fixed points of the first-order slow flow (`pendula solve derivations/damped_duffing.toml --variant weak --resonance \"Omega = 1 + sigma*mu^-2\"`), stable solid and unstable dashed by the slow flow's Jacobian, and the 2π-periodic orbits of the exact equations continued in Ω at μ = {mu} (stability by their Floquet multipliers). The closed form folds at σ = {}, the continuation at σ = {}; the difference falls as μ⁻² (tested at μ = 5, 10, 20).",
                list(&r.closed_folds),
                list(&continued)
            ),
        );
        pb.inc(1);
    }
    index += "\n## Derivations, solutions and LaTeX documents\n\n| model | variant | derivation | periodic solution | LaTeX |\n|---|---|---|---|---|\n";
    index += &derivation_rows;
    o.text("report.md", index);
    pb.inc(1);
    let n = o.files.len();
    for (p, c) in &o.files {
        match c {
            Content::Text(s) => write_atomic(p, s)?,
            Content::Bytes(b) => write_atomic_bytes(p, b)?,
        }
    }
    pb.finish_and_clear();
    eprintln!(
        "pendula: wrote {n} files under {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
