//! Stage 9: the seed paper, and only it: its printed equations and solutions,
//! transcribed into `derivations/paper/*.toml` and audited against the
//! derivation ([`equations`], [`solutions`]); its Tables 1–5 recomputed
//! ([`tables`]); the studies behind its figures ([`study`]); and `pendula
//! reproduce`, which regenerates all of it ([`reproduce`]). Everything that
//! knows a model of the paper by name — the file of model 1, its variant of
//! eq. (6), its parameters Ω, ν, μ, the cases of the tables — lives here.

pub mod backbone;
pub mod continued_response;
pub mod equations;
mod model1_report;
pub mod model2;
pub mod motion;
pub mod reproduce;
pub mod solutions;
pub mod study;
pub mod tables;
pub mod unsolved;
pub mod weak_response;

/// The JSON documents of the paper's commands: `derive --compare-paper` and
/// `tables` (see [`crate::report::schema`]).
pub fn schema_documents() -> Vec<crate::report::schema::Document> {
    use crate::report::schema::Document;
    vec![
        Document::of::<Vec<equations::ComparisonJson<'static>>>(
            "comparison.schema.json",
            "derive --compare-paper --format json",
        ),
        Document::of::<Vec<tables::RowJson>>("tables.schema.json", "tables --format json"),
    ]
}

use crate::model::{Model, ModelError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Errors of the paper's audit, tables, figures and report.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// The printed tables' data file is malformed.
    #[error("{file}:{line}: {message}")]
    Data {
        /// The data file's path.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A derivation failed.
    #[error(transparent)]
    Derive(#[from] crate::derive::DeriveError),
    /// A perturbation hierarchy has no solution, or parameters are resonant.
    #[error(transparent)]
    Solve(#[from] crate::solve::PerturbationError),
    /// The generated module of a model is older than its file.
    #[error(
        "the generated module of {model} ({variant}) is stale: run `pendula generate` and rebuild"
    )]
    Stale {
        /// Model name.
        model: String,
        /// The variant's name.
        variant: String,
    },
    /// A generated module has no closed-form solution.
    #[error("{variant}: no generated solution")]
    NoGeneratedSolution {
        /// The variant's name.
        variant: String,
    },
    /// Numeric work failed (context: the table row, the parameter values).
    #[error("{context}: {source}")]
    Numeric {
        /// What was being computed: the table row, the case or the parameter values.
        context: String,
        /// What went wrong, as the failing stage says it.
        source: crate::numeric::NumericError,
    },
    /// An orbit problem or a chart failed.
    #[error(transparent)]
    Analysis(#[from] crate::analysis::AnalysisError),
    /// A drawing of the motion cannot be made from the model: a position
    /// that cannot be evaluated, a parameter without a value, no body.
    #[error("drawing: {0}")]
    Sketch(String),
    /// A drawing's expression (written in the paper's sketches) does not parse.
    #[error("drawing: '{text}': {source}")]
    SketchSyntax {
        /// The expression.
        text: String,
        /// The parser's error.
        source: crate::expr::SyntaxError,
    },
    /// A figure could not be computed.
    #[error("figure {name}: {source}")]
    Figure {
        /// The figure's file stem.
        name: String,
        /// What went wrong, as the failing stage says it.
        source: Box<PaperError>,
    },
    /// A figure could not be drawn.
    #[error("figure {name}: {source}")]
    Draw {
        /// The figure's file stem.
        name: String,
        /// What went wrong, as the failing stage says it.
        source: crate::report::figures::FigureError,
    },
    /// The output could not be written, or the inputs found.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// A reference file is malformed.
    #[error(transparent)]
    File(#[from] ModelError),
    /// A derivation stops below the printed orders.
    #[error(
        "the derivation of variant '{variant}' stops at order {order}; the print needs {needed}"
    )]
    OrderTooLow {
        /// The variant's name.
        variant: String,
        /// Its order.
        order: i64,
        /// The highest printed order.
        needed: i64,
    },
}

/// The file of the paper's model 1 (point mass on a string) in the model folder.
pub const MODEL1_FILE: &str = "elliptic_pendulum.toml";

/// The file of the paper's model 2 (rigid body on a spring) in the model folder.
pub const MODEL2_FILE: &str = "spring_body_ellipse.toml";

/// The variant of model 1 that holds the paper's own eq. (6).
pub const MODEL1_EQ6_VARIANT: &str = "paper";

/// Model 1's parameters (Ω, ν, μ) by the names its model file gives them.
pub fn model1_parameters(omega: f64, nu: f64, mu: f64) -> std::collections::HashMap<String, f64> {
    [("Omega", omega), ("nu", nu), ("mu", mu)]
        .iter()
        .map(|(k, v)| (k.to_string(), *v))
        .collect()
}

/// The generated module of a model's variant, or an error when it is stale.
pub fn generated_module(
    model: &Model,
    variant: &str,
) -> Result<&'static crate::compile::native::Compiled, PaperError> {
    crate::compile::native::find(model, variant).ok_or_else(|| PaperError::Stale {
        model: model.name.clone(),
        variant: variant.to_string(),
    })
}

/// A transcription file of `derivations/paper/`: the model it concerns,
/// its printed equations and solutions.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFile {
    pub(crate) model: String,
    #[serde(default)]
    pub(crate) equations: Vec<equations::RawEquation>,
    #[serde(default)]
    pub(crate) solutions: Vec<solutions::RawSolution>,
    /// `NAME:K`: the printed solutions are compared with the hierarchy solved
    /// with a Hill operator as a series in NAME through NAME^K.
    #[serde(default)]
    pub(crate) parametric: Option<toml::Spanned<String>>,
    /// Parameter values of the paper's cases (model 2's section 4.2).
    #[serde(default)]
    pub(crate) cases: Option<model2::RawCases>,
    /// The variants that are readings of the paper, compared with its
    /// equations and solutions (default: every variant).
    #[serde(default)]
    pub(crate) readings: Option<toml::Spanned<Vec<String>>>,
}

/// The `readings` of a transcription file, each a variant of `model`, or a
/// located error.
pub(crate) fn readings_of(
    raw: &RawFile,
    model: &Model,
    (file, src): (&str, &str),
) -> Result<Option<Vec<String>>, PaperError> {
    let Some(r) = &raw.readings else {
        return Ok(None);
    };
    let names = model.variant_names();
    if let Some(v) = r.get_ref().iter().find(|v| !names.contains(v)) {
        return Err(ModelError::at(
            file,
            src,
            Some(r.span().start),
            "readings",
            format!(
                "'{v}' is not a variant of {} (variants: {})",
                model.name,
                names.join(", ")
            ),
        )
        .into());
    }
    Ok(Some(r.get_ref().clone()))
}

/// The reference files of `paper/` next to the model's file that concern this model:
/// (file name, text, parsed contents).
pub(crate) fn reference_files(model: &Model) -> Result<Vec<(String, String, RawFile)>, PaperError> {
    let mut out = Vec::new();
    for path in crate::io::toml_files(&reference_dir(model)) {
        let file = path.display().to_string();
        let src = std::fs::read_to_string(&path)
            .map_err(|e| ModelError::whole_file(file.clone(), "file", e.to_string()))?;
        let raw: RawFile = toml::from_str(&src).map_err(|e| {
            ModelError::at(
                &file,
                &src,
                e.span().map(|s| s.start),
                "toml",
                e.message().to_string(),
            )
        })?;
        if raw.model == model.name {
            out.push((file, src, raw));
        }
    }
    Ok(out)
}

/// The folder of the paper's transcriptions for a model (`derivations/paper/`).
pub fn reference_dir(model: &Model) -> PathBuf {
    model.file.parent().unwrap_or(Path::new(".")).join("paper")
}
