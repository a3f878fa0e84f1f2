//! Equilibria and their linearization (the stage after `solve`, from the same
//! exact equations): M(q) q̈ = f(q, q̇) in the physical variables.
//!
//! The equilibria are the zeros of f(q, 0), in closed form where the static
//! equations factor ([`equilibria`]; angles as points (cos θ, sin θ) of the
//! circle, [`trig`]). At each: M δq̈ + (C + G) δq̇ + (K + N) δq = 0
//! ([`linearize`]), the characteristic polynomial factored over the
//! rationals with its closed-form roots and mode shapes ([`spectrum`]), and,
//! at numbers, the eigenvalues and the verdict of Lyapunov's indirect method
//! ([`verdict`]).
//!
//! ```
//! let m = pendula::Model::load("derivations/simple_pendulum.toml".as_ref()).unwrap();
//! let r = pendula::linear::ModesRequest::new("exact");
//! let e = pendula::linear::modes(&m, &r).unwrap();
//! // hanging (theta = 0) and inverted (theta = pi)
//! assert_eq!(e.points.len(), 2);
//! ```

pub mod drawing;
pub mod equilibria;
pub mod hopf;
pub mod linearize;
pub mod spectrum;
pub mod trig;
pub mod verdict;

use crate::derive::euler_lagrange::{EquationsOfMotion, euler_lagrange};
use crate::model::{Model, ModelError};
use crate::symbolic::{subs, symbols};
use equilibria::{Point, Unknowns};
use linearize::Linearization;
use spectrum::Spectrum;
use symbolica::atom::{Atom, AtomCore};
pub use verdict::{Numbers, Verdict};

/// What `modes` is asked.
#[derive(Clone, Debug, PartialEq)]
pub struct ModesRequest {
    /// The variant.
    pub variant: String,
    /// One point to linearize at instead of every equilibrium: an
    /// expression per coordinate (an angle may be a multiple of `pi/2`).
    pub at: Vec<(String, String)>,
    /// Parameter values, substituted exactly (each as its shortest decimal).
    pub values: Vec<(String, f64)>,
}

impl ModesRequest {
    /// Every equilibrium of `variant`, all parameters symbolic.
    pub fn new(variant: &str) -> ModesRequest {
        ModesRequest {
            variant: variant.to_string(),
            at: Vec::new(),
            values: Vec::new(),
        }
    }
}

/// Why there are no modes.
#[derive(Clone, Debug, thiserror::Error)]
pub enum LinearError {
    /// The model file, or its time dependence (located at the forcing).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The Symbolica lock.
    #[error(transparent)]
    Lock(#[from] crate::symbolic::session::LockError),
    /// An expression of the coordinates that is neither polynomial nor a
    /// sin or cos of an integer combination of angles.
    #[error(
        "the equations hold {call}: the equilibria are found in closed form for equations polynomial in the coordinates and in sin and cos of integer combinations of the angles"
    )]
    NotTrigonometric {
        /// The call.
        call: String,
    },
    /// A coordinate both inside a sin or cos and outside them: the static
    /// equations are transcendental in it.
    #[error(
        "the equations hold {coordinate} both inside {call} and outside sin and cos: their equilibria are not found in closed form here; linearize at a point with --at, or follow them numerically with `pendula continue --equilibria`"
    )]
    Mixed {
        /// The coordinate.
        coordinate: String,
        /// A sin or cos of it.
        call: String,
    },
    /// The closed form stops at an equation.
    #[error(
        "the equilibria are not found in closed form: {equation} does not factor into factors of one coordinate each of degree <= 2 (tried: factoring over the rationals, each coordinate's roots substituted into the other equations); linearize at a point with --at"
    )]
    Unsolved {
        /// The equation left.
        equation: String,
    },
    /// A bad request, naming its field (`at`, `values`).
    #[error("{why}")]
    Invalid {
        /// `at` or `values`.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// det M = 0 at an equilibrium.
    #[error(
        "the mass matrix is singular at the equilibrium {point} (det M = 0): no linearization there"
    )]
    SingularMass {
        /// The point, `q = value` pairs.
        point: String,
    },
    /// No equilibrium exists at the values.
    #[error("no equilibrium exists at these values ({why})")]
    NoEquilibrium {
        /// The conditions that fail.
        why: String,
    },
}

/// One equilibrium and its modes.
#[derive(Clone, Debug)]
pub struct Equilibrium {
    /// Where.
    pub point: Point,
    /// Each coordinate's value as text (`0`, `pi`, `acos(g/(r*omega^2))`).
    pub labels: Vec<String>,
    /// M, C, G, K, N.
    pub linear: Linearization,
    /// The characteristic polynomial and its roots.
    pub spectrum: Spectrum,
    /// At numbers (every parameter given): eigenvalues, frequencies, shapes, verdict.
    pub numbers: Option<Numbers>,
    /// One coordinate: the Hopf point where the linear damping vanishes,
    /// with its first Lyapunov coefficient in closed form.
    pub hopf: Option<hopf::HopfForm>,
}

/// The equilibria of a model and their modes.
#[derive(Clone, Debug)]
pub struct Equilibria {
    /// Model name.
    pub model: String,
    /// Variant.
    pub variant: String,
    /// The coordinates.
    pub coordinates: Vec<String>,
    /// Those that are angles.
    pub angles: Vec<String>,
    /// The values put in.
    pub values: Vec<(String, f64)>,
    /// The parameters left symbolic.
    pub parameters: Vec<String>,
    /// fᵢ(q, 0) = 0, model-file syntax.
    pub statics: Vec<String>,
    /// The equilibria (or the one point asked for).
    pub points: Vec<Equilibrium>,
    /// Equilibria that do not exist at the values, with the condition that fails.
    pub absent: Vec<(Vec<String>, String)>,
}

/// The equilibria of `model` and their linearizations and modes.
pub fn modes(model: &Model, request: &ModesRequest) -> Result<Equilibria, LinearError> {
    crate::symbolic::session::acquire_lock()?;
    let (m, _) = model.with_variant(&request.variant)?;
    let unknown: Vec<&String> = request
        .values
        .iter()
        .map(|(k, _)| k)
        .filter(|k| !m.parameters.contains(k))
        .collect();
    if let Some(k) = unknown.first() {
        return Err(LinearError::Invalid {
            field: "values",
            why: format!(
                "'{k}' is not a parameter of {} (parameters: {})",
                m.name,
                m.parameters.join(", ")
            ),
        });
    }
    let eom = time_independent(
        &m,
        euler_lagrange(&crate::derive::lagrangian::lagrangian(&m)),
    )?;
    let eom = at_values(eom, &request.values);
    let statics: Vec<Atom> = eom
        .forcing
        .iter()
        .map(|f| at_rest(f, &eom.coordinates))
        .collect();
    // the equations the angles are read from and a mixed coordinate is
    // refused from, the static ones first (their calls name it)
    let equations: Vec<Atom> = statics
        .iter()
        .chain(&eom.forcing)
        .chain(eom.mass_matrix.iter().flatten())
        .cloned()
        .collect();
    let u = Unknowns {
        coordinates: eom.coordinates.clone(),
        angles: trig::angles(&equations, &eom.coordinates),
    };
    let mixed = u
        .coordinates
        .iter()
        .find_map(|q| trig::mixed(&equations, q).map(|c| (q.clone(), c)));
    if let (true, Some((q, call))) = (request.at.is_empty(), mixed) {
        let printer = crate::symbolic::Printer::new(u.coordinates.iter().cloned());
        return Err(LinearError::Mixed {
            coordinate: q,
            call: printer.print(&call, crate::symbolic::Style::Plain),
        });
    }
    let circle: Vec<Atom> = statics
        .iter()
        .map(|f| trig::to_circle(f, &u.angles))
        .collect::<Result<_, _>>()
        .map_err(|e| LinearError::NotTrigonometric { call: e.call })?;
    let found = match request.at.is_empty() {
        true => equilibria::equilibria(&circle, &u).map_err(|e| LinearError::Unsolved {
            equation: e.equation,
        })?,
        false => vec![verdict::given_point(
            &u,
            &circle,
            &request.at,
            &request.values,
        )?],
    };
    let set: std::collections::HashMap<String, f64> = request.values.iter().cloned().collect();
    let symbolic: Vec<String> = m
        .parameters
        .iter()
        .filter(|p| !set.contains_key(*p))
        .cloned()
        .collect();
    let mut points = Vec::new();
    let mut absent = Vec::new();
    for p in found {
        let labels = equilibria::labels(&p);
        if let Some(why) = verdict::fails(&p) {
            if !absent.contains(&(labels.clone(), why.clone())) {
                absent.push((labels, why));
            }
            continue;
        }
        let linear = linearize::linearize(&eom, &u, &p)
            .map_err(|e| LinearError::NotTrigonometric { call: e.call })?;
        let det = crate::derive::euler_lagrange::determinant(&linear.mass);
        if trig::is_zero(&det) {
            return Err(LinearError::SingularMass {
                point: pairs(&u.coordinates, &labels),
            });
        }
        let spectrum = spectrum::spectrum(&linear);
        let numbers =
            verdict::numbers(&linear, &spectrum).map_err(|_| LinearError::SingularMass {
                point: pairs(&u.coordinates, &labels),
            })?;
        let hopf = hopf::hopf_form(&eom, &u, &p, &linear, &symbolic)
            .map_err(|e| LinearError::NotTrigonometric { call: e.call })?;
        points.push(Equilibrium {
            point: p,
            labels,
            linear,
            spectrum,
            numbers,
            hopf,
        });
    }
    if points.is_empty() {
        return Err(LinearError::NoEquilibrium {
            why: absent
                .iter()
                .map(|(l, w)| format!("{}: {w}", pairs(&u.coordinates, l)))
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    let printer = crate::symbolic::Printer::new(u.coordinates.iter().cloned());
    Ok(Equilibria {
        model: m.name.clone(),
        variant: request.variant.clone(),
        coordinates: u.coordinates.clone(),
        angles: u.angles.clone(),
        values: request.values.clone(),
        parameters: symbolic,
        statics: statics
            .iter()
            .map(|f| printer.print(f, crate::symbolic::Style::Plain))
            .collect(),
        points,
        absent,
    })
}

/// `q = value` pairs.
pub fn pairs(coordinates: &[String], labels: &[String]) -> String {
    coordinates
        .iter()
        .zip(labels)
        .map(|(q, v)| format!("{q} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// f(q, 0): the velocities set to zero.
fn at_rest(f: &Atom, coordinates: &[String]) -> Atom {
    let mut a = f.clone();
    for q in coordinates {
        a = subs(&a, &crate::symbolic::names::velocity(q), &Atom::num(0));
    }
    a.expand()
}

/// The equations with the values put in, exactly.
fn at_values(mut eom: EquationsOfMotion, values: &[(String, f64)]) -> EquationsOfMotion {
    let put = |a: &mut Atom| *a = at_values_atom(a, values);
    eom.forcing.iter_mut().for_each(put);
    eom.mass_matrix.iter_mut().flatten().for_each(put);
    eom
}

/// `a` with the values put in, exactly, expanded.
pub(crate) fn at_values_atom(a: &Atom, values: &[(String, f64)]) -> Atom {
    let mut a = a.clone();
    for (k, v) in values {
        a = subs(&a, k, &crate::solve::hill::decimal(*v));
    }
    a.expand()
}

/// The equations of a model that does not depend on time, with the time
/// put to 0 where it only seems to (a rotating frame's cos² + sin²); a
/// model that does is refused at its forcing.
fn time_independent(
    m: &Model,
    mut eom: EquationsOfMotion,
) -> Result<EquationsOfMotion, LinearError> {
    let t = eom.time.clone();
    let holds = |eom: &EquationsOfMotion| {
        eom.forcing
            .iter()
            .chain(eom.mass_matrix.iter().flatten())
            .any(|a| symbols(a).contains(&t))
    };
    if !holds(&eom) {
        return Ok(eom);
    }
    let all: Vec<&Atom> = eom
        .forcing
        .iter()
        .chain(eom.mass_matrix.iter().flatten())
        .collect();
    if all.iter().all(|a| verdict::independent_of(a, &t)) {
        let put = |a: &mut Atom| *a = subs(a, &t, &Atom::num(0)).expand();
        eom.forcing.iter_mut().for_each(put);
        eom.mass_matrix.iter_mut().flatten().for_each(put);
        return Ok(eom);
    }
    Err(time_dependence(
        m,
        &t,
        "equilibria and modes need a model that does not (its periodic orbits: `pendula stability`)",
    )
    .into())
}

/// The error of a model whose equations depend on the time `t`, located at
/// what brings it in (a force, else a body's position, else the potential),
/// ending with `consequence`.
pub fn time_dependence(m: &Model, t: &str, consequence: &str) -> ModelError {
    let mentions = |l: &crate::model::Located| l.expr.symbols().iter().any(|(n, _)| *n == t);
    let (located, what) = match m.forces.iter().find(|f| mentions(&f.force)) {
        Some(f) => (Some(&f.force), format!("the force on {}", f.coordinate)),
        None => match m.bodies.iter().find(|b| b.position.iter().any(mentions)) {
            Some(b) => (
                b.position.iter().find(|p| mentions(p)),
                format!("the position of body '{}'", b.name),
            ),
            None => (None, "the potential".to_string()),
        },
    };
    m.error_at(
        located,
        "",
        format!("the equations depend on the time {t} through {what}: {consequence}"),
    )
}
