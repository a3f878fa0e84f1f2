//! Stage 1: model files (`derivations/*.toml`) → a validated [`Model`].
//!
//! The file format is documented in `derivations/README.md`. Every expression
//! is parsed once; an error names the file, the field and the `line:column`
//! of the offending text.

mod checks;
mod error;
mod forces;
mod parametric;
mod parts;
mod scaling;
mod schema;
mod suggest;
mod validate;
pub mod values;

pub use error::ModelError;

/// 64-bit FNV-1a of a model file's text: generated modules record it, so a
/// module is known to be stale once the file changes.
pub fn source_hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
pub use parametric::{MAX_PARAMETRIC_ORDER, Parametric, ParametricError};

use crate::expr::{self, Expr};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A parsed expression together with where it came from.
#[derive(Clone, Debug)]
pub struct Located {
    /// The expression.
    pub expr: Expr,
    /// Field name for messages.
    pub field: String,
    /// Byte offset of the expression text in the file.
    pub offset: usize,
    /// The text as written.
    pub text: String,
}

/// A body of the model.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name (for messages and reports).
    pub name: String,
    /// The body's mass (an expression of the parameters).
    pub mass: Located,
    /// Position of the centre of mass, one expression per axis.
    pub position: Vec<Located>,
    /// Rigid bodies: orientation angle and moment of inertia about the centre.
    pub rotation: Option<(Located, Located)>,
}

/// A potential-energy term.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum Potential {
    /// Uniform gravity of strength `g` acting along the unit vector `direction`:
    /// `V = −Σ m g (direction · r)`.
    Gravity {
        /// The gravitational acceleration g.
        g: Located,
        /// Unit vector along which gravity pulls.
        direction: Vec<Located>,
    },
    /// A linear spring `V = ½ k (L − L₀)²`.
    Spring {
        /// Stiffness k.
        stiffness: Located,
        /// Rest length L₀.
        rest_length: Located,
        /// Length L (given, or |to − from|).
        length: SpringLength,
    },
    /// A free-form potential term.
    Expression(Located),
}

/// How a spring's length is given.
#[derive(Clone, Debug)]
pub enum SpringLength {
    /// An expression for the length.
    Given(Located),
    /// Between two points.
    Between(Vec<Located>, Vec<Located>),
}

/// The nondimensional scaling.
#[derive(Clone, Debug)]
pub struct Scaling {
    /// Name of the new time.
    pub time: String,
    /// κ in τ = κ t.
    pub time_factor: Located,
    /// The large parameter μ.
    pub large_parameter: String,
    /// Parameters of the scaled equations.
    pub parameters: Vec<String>,
    /// Substitutions of physical parameters, applied until none is left.
    pub substitute: BTreeMap<String, Located>,
    /// Physical coordinate → (scaled name, expression in the scaled coordinate).
    pub coordinates: Vec<(String, String, Located)>,
    /// No `[scaling]` in the file: the identity, the equations stay in the
    /// physical variables, and there is no large parameter to expand in.
    pub physical: bool,
}

/// The name of the large parameter of a model without `[scaling]`: reserved
/// (no model may declare a `pendula_` name), it appears in no expression.
pub const NO_LARGE_PARAMETER: &str = "pendula_no_large_parameter";

impl Scaling {
    /// The identity scaling of a model without `[scaling]`: the physical time
    /// and parameters, no substitution, no large parameter.
    pub fn physical(time: &str, coordinates: &[String], parameters: &[String]) -> Scaling {
        let located = |text: &str, field: &str| Located {
            expr: expr::parse(text).expect("a name or a number parses"),
            field: field.into(),
            offset: 0,
            text: text.into(),
        };
        Scaling {
            time: time.to_string(),
            time_factor: located("1", "scaling.time_factor"),
            large_parameter: NO_LARGE_PARAMETER.to_string(),
            parameters: parameters.to_vec(),
            substitute: BTreeMap::new(),
            coordinates: coordinates
                .iter()
                .map(|q| (q.clone(), q.clone(), located(q, "scaling.coordinates")))
                .collect(),
            physical: true,
        }
    }
}

/// The highest order of a series in 1/μ that a derivation or a solution
/// goes to.
pub const MAX_ORDER: i64 = 30;

/// A named variant: overrides applied to the base model.
#[derive(Clone, Debug)]
pub struct Variant {
    /// What the variant assumes.
    pub description: String,
    /// Replacement potential terms (when given).
    pub potentials: Option<Vec<Potential>>,
    /// Extra/overriding substitutions of the scaling.
    pub substitute: BTreeMap<String, Located>,
    /// Keep only the orders `≤ truncate` of the series.
    pub truncate: Option<i64>,
    /// Overriding scalings of coordinates (physical name → expression in the
    /// base variant's scaled name): another expansion point or size.
    pub coordinates: BTreeMap<String, Located>,
    /// The variant's own `[[variants.NAME.checks]]`; `None`: the base
    /// variant's checks do not apply to it.
    pub checks: Option<Vec<Check>>,
}

/// A known textbook answer to check the derivation against.
#[derive(Clone, Debug)]
pub struct Check {
    /// Physical coordinate.
    pub coordinate: String,
    /// The expression, in physical variables: the coordinate's acceleration
    /// q̈ᵢ(q, q̇, t), or an equation of motion E(q, q̇, q̈, t) = 0.
    pub expr: Located,
    /// Which of the two the expression is.
    pub form: CheckForm,
}

/// What a [`Check`] states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckForm {
    /// `acceleration = "…"`: q̈ᵢ = expr (uncoupled answers).
    Acceleration,
    /// `equation = "…"`: expr = 0 once the derived accelerations are
    /// substituted; it depends on some q̈ (coupled systems, where solving for
    /// the accelerations by hand is impractical).
    Equation,
}

/// A generalized force Qᵢ on one coordinate (non-conservative: driving, friction).
#[derive(Clone, Debug)]
pub struct Force {
    /// The coordinate it acts on.
    pub coordinate: String,
    /// Qᵢ(q, q̇, t) in physical variables.
    pub force: Located,
}

/// A validated model.
///
/// ```
/// let m = pendula::Model::load("derivations/simple_pendulum.toml".as_ref()).unwrap();
/// assert_eq!(m.coordinates, ["theta"]);
/// assert_eq!(m.scaling.large_parameter, "mu");
/// ```
#[derive(Clone, Debug)]
pub struct Model {
    /// Model name.
    pub name: String,
    /// One-paragraph description.
    pub description: String,
    /// Source file.
    pub file: PathBuf,
    /// File text (for positions).
    pub source: String,
    /// Time symbol.
    pub time: String,
    /// Physical generalized coordinates.
    pub coordinates: Vec<String>,
    /// Physical parameters.
    pub parameters: Vec<String>,
    /// The bodies: point masses and rigid bodies, with their positions.
    pub bodies: Vec<Body>,
    /// Potential terms.
    pub potentials: Vec<Potential>,
    /// Scaling to nondimensional form.
    pub scaling: Scaling,
    /// Name of the base variant.
    pub default_variant: String,
    /// Further variants.
    pub variants: BTreeMap<String, Variant>,
    /// Known answers.
    pub checks: Vec<Check>,
    /// The Rayleigh dissipation function R(q, q̇, t) ≥ 0, when given.
    pub dissipation: Option<Located>,
    /// Generalized forces, at most one per coordinate.
    pub forces: Vec<Force>,
    /// `[solve] parametric = "NAME:ORDER"`: how `solve` treats an operator
    /// with periodic coefficients (a Hill equation) by default, as a series
    /// in the scaled parameter NAME cut after NAME^ORDER.
    pub parametric: Option<Parametric>,
    /// `[solve] order = N`: the order `solve` solves through by default
    /// (where the next order costs more than a default should: model 2).
    pub solve_order: Option<i64>,
    /// Byte offsets of the top-level sections (`bodies`, `scaling`), for
    /// errors that concern a section as a whole.
    pub sections: BTreeMap<String, usize>,
}
/// All expressions of a potential term.
pub fn potential_exprs(p: &Potential) -> Vec<&Located> {
    match p {
        Potential::Gravity { g, direction } => std::iter::once(g).chain(direction).collect(),
        Potential::Spring {
            stiffness,
            rest_length,
            length,
        } => {
            let mut v = vec![stiffness, rest_length];
            match length {
                SpringLength::Given(l) => v.push(l),
                SpringLength::Between(a, b) => v.extend(a.iter().chain(b)),
            }
            v
        }
        Potential::Expression(l) => vec![l],
    }
}

impl Model {
    /// The declared parameters that no expression of the physics uses
    /// (bodies, potentials, also a variant's, dissipation, forces, the
    /// scaling's time factor, substitutions and coordinate scalings): most
    /// likely a slip, such as a stiffness
    /// declared and then written as a number. Checks do not count: they
    /// state answers, not physics.
    pub fn unused_parameters(&self) -> Vec<String> {
        let mut exprs: Vec<&Located> = Vec::new();
        for b in &self.bodies {
            exprs.push(&b.mass);
            exprs.extend(&b.position);
            if let Some((angle, inertia)) = &b.rotation {
                exprs.extend([angle, inertia]);
            }
        }
        let variant_potentials = self.variants.values().filter_map(|v| v.potentials.as_ref());
        for p in self.potentials.iter().chain(variant_potentials.flatten()) {
            exprs.extend(potential_exprs(p));
        }
        exprs.extend(&self.dissipation);
        exprs.extend(self.forces.iter().map(|f| &f.force));
        exprs.push(&self.scaling.time_factor);
        // a parameter the scaling puts into the equations is used
        exprs.extend(self.scaling.substitute.values());
        exprs.extend(self.scaling.coordinates.iter().map(|(_, _, e)| e));
        exprs.extend(self.variants.values().flat_map(|v| v.substitute.values()));
        exprs.extend(self.variants.values().flat_map(|v| v.coordinates.values()));
        let used: std::collections::BTreeSet<String> = exprs
            .iter()
            .flat_map(|l| l.expr.symbols())
            .map(|(s, _)| s)
            .collect();
        self.parameters
            .iter()
            .filter(|p| !used.contains(*p))
            .cloned()
            .collect()
    }

    /// Read and validate a model file.
    pub fn load(path: &Path) -> Result<Model, ModelError> {
        let file = path.display().to_string();
        let whole = |m: String| ModelError::whole_file(file.clone(), "file", m);
        if path.is_dir() {
            return Err(whole("is a directory, not a model file".into()));
        }
        let src = std::fs::read_to_string(path).map_err(|e| whole(format!("cannot read: {e}")))?;
        Model::from_source(&src, path)
    }

    /// All variant names, the base one first.
    pub fn variant_names(&self) -> Vec<String> {
        std::iter::once(self.default_variant.clone())
            .chain(self.variants.keys().cloned())
            .collect()
    }

    /// An error about this model's file.
    pub fn error_at(
        &self,
        l: Option<&Located>,
        field: &str,
        message: impl Into<String>,
    ) -> ModelError {
        let offset = match l {
            Some(l) => Some(l.offset),
            None => self
                .sections
                .get(field.split('.').next().unwrap_or(field))
                .copied(),
        };
        let field = l.map_or(field.to_string(), |l| l.field.clone());
        ModelError::at(
            &self.file.display().to_string(),
            &self.source,
            offset,
            &field,
            message,
        )
    }
}

impl Model {
    /// The model with a variant's overrides applied, and the variant's truncation order.
    pub fn with_variant(&self, name: &str) -> Result<(Model, Option<i64>), ModelError> {
        if name == self.default_variant {
            return Ok((self.clone(), None));
        }
        let Some(v) = self.variants.get(name) else {
            return Err(ModelError::whole_file(
                self.file.display().to_string(),
                "variants",
                format!(
                    "no variant '{name}' (known: {})",
                    self.variant_names().join(", ")
                ),
            ));
        };
        let mut m = self.clone();
        if let Some(p) = &v.potentials {
            m.potentials = p.clone();
        }
        // checks bind the base variant unless this one declares its own
        m.checks = v.checks.clone().unwrap_or_default();
        for (k, e) in &v.substitute {
            m.scaling.substitute.insert(k.clone(), e.clone());
        }
        for (physical, _, e) in &mut m.scaling.coordinates {
            if let Some(own) = v.coordinates.get(physical) {
                *e = own.clone();
            }
        }
        Ok((m, v.truncate))
    }
}

/// Seeded sample points for numeric checks of a model's expressions: every
/// symbol of `exprs` gets a value in [0.6, 1.9] (a fixed sequence, so that the
/// same file always gives the same verdict).
fn sample_points<'a>(
    exprs: impl IntoIterator<Item = &'a Expr>,
    count: u64,
) -> Vec<std::collections::HashMap<String, f64>> {
    let names: Vec<String> = exprs
        .into_iter()
        .flat_map(|e| e.symbols().into_iter().map(|s| s.0))
        .collect::<std::collections::BTreeSet<String>>()
        .into_iter()
        .collect();
    (0..count)
        .map(|seed| expr::sample_point(names.iter().cloned(), &names, seed + 101))
        .collect()
}
