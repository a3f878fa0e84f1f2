//! At numbers: the eigenvalues of the first-order system
//! (δq, δq̇)' = [[0, I], [−M⁻¹S, −M⁻¹D]] (δq, δq̇) (nalgebra), the natural
//! frequencies and shapes, and what Lyapunov's indirect method decides.
//! Also the request's point (`--at`) and the existence conditions.

use super::LinearError;
use super::equilibria::{Point, Position, Unknowns, is_number, number};
use super::linearize::{Linearization, Matrix};
use super::spectrum::{Kind, Spectrum};
use super::trig::is_zero;
use crate::symbolic::{diff, eval, parse, symbols};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// What the linearization decides.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Every eigenvalue has Re s < 0.
    AsymptoticallyStable,
    /// Conservative with K positive definite (Lagrange–Dirichlet).
    Stable,
    /// An eigenvalue with Re s > 0.
    Unstable,
    /// Eigenvalues on the imaginary axis that the linearization cannot
    /// decide about; the reason.
    Inconclusive(String),
}

impl Verdict {
    /// One word: `stable`, `asymptotically stable`, `unstable`, `inconclusive`.
    pub fn word(&self) -> &'static str {
        match self {
            Verdict::AsymptoticallyStable => "asymptotically stable",
            Verdict::Stable => "stable",
            Verdict::Unstable => "unstable",
            Verdict::Inconclusive(_) => "inconclusive",
        }
    }

    /// Why, in a sentence.
    pub fn reason(&self) -> String {
        match self {
            Verdict::AsymptoticallyStable => {
                "every eigenvalue has Re s < 0 (Lyapunov's indirect method)".into()
            }
            Verdict::Stable => "K is positive definite and there is no damping, gyroscopic or circulatory term: the potential has a strict minimum (Lagrange-Dirichlet)".into(),
            Verdict::Unstable => "an eigenvalue has Re s > 0 (Lyapunov's indirect method)".into(),
            Verdict::Inconclusive(why) => why.clone(),
        }
    }
}

/// The numbers of one equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    /// The 2n eigenvalues s (re, im), by ascending real then imaginary part.
    pub eigenvalues: Vec<(f64, f64)>,
    /// Undamped: λ = ω² of each closed-form mode, in mode order.
    pub squared: Vec<f64>,
    /// Undamped: each mode's shape at numbers.
    pub shapes: Vec<Vec<f64>>,
    /// What the linearization decides.
    pub verdict: Verdict,
}

fn numeric(m: &Matrix) -> Option<nalgebra::DMatrix<f64>> {
    let n = m.len();
    let env = HashMap::new();
    let v: Option<Vec<f64>> = m.iter().flatten().map(|a| eval(a, &env).ok()).collect();
    Some(nalgebra::DMatrix::from_row_slice(n, n, &v?))
}

/// M is singular at numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularMass;

/// The numbers, where every entry is a number (`Ok(None)` otherwise); `Err`
/// where M is singular there.
pub fn numbers(l: &Linearization, s: &Spectrum) -> Result<Option<Numbers>, SingularMass> {
    let (Some(m), Some(d), Some(k)) = (
        numeric(&l.mass),
        numeric(&l.velocity_matrix()),
        numeric(&l.position_matrix()),
    ) else {
        return Ok(None);
    };
    let n = m.nrows();
    let minv = m.clone().try_inverse().ok_or(SingularMass)?;
    let mut a = nalgebra::DMatrix::<f64>::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n))
        .copy_from(&nalgebra::DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &d));
    let mut eigenvalues: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    eigenvalues.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let value = |x: &Atom| is_number(x).then(|| number(x));
    let squared: Vec<f64> = match s.kind {
        Kind::FrequencySquared => s.modes.iter().filter_map(|m| value(&m.root)).collect(),
        Kind::Eigenvalue => Vec::new(),
    };
    let shapes = s
        .modes
        .iter()
        .filter(|_| s.kind == Kind::FrequencySquared)
        .map(|m| {
            m.shape
                .iter()
                .map(|x| value(x).unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let ks = (&k + k.transpose()) / 2.0;
    let positive = ks.symmetric_eigen().eigenvalues.iter().all(|x| *x > 0.0)
        && m.clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .all(|x| *x > 0.0);
    let verdict = decide(&eigenvalues, l, positive);
    Ok(Some(Numbers {
        eigenvalues,
        squared,
        shapes,
        verdict,
    }))
}

/// Lyapunov's indirect method, and what it leaves open.
fn decide(eig: &[(f64, f64)], l: &Linearization, k_positive: bool) -> Verdict {
    let scale = eig.iter().map(|(r, i)| r.hypot(*i)).fold(1.0, f64::max);
    let tol = 1e-9 * scale;
    if eig.iter().any(|(r, _)| *r > tol) {
        return Verdict::Unstable;
    }
    if eig.iter().all(|(r, _)| *r < -tol) {
        return Verdict::AsymptoticallyStable;
    }
    let zero = |m: &Matrix| m.iter().flatten().all(|x| x.is_zero());
    if eig.iter().any(|(r, i)| r.hypot(*i) <= tol) {
        return Verdict::Inconclusive(
            "a zero eigenvalue (a zero frequency): the terms beyond the linear ones decide".into(),
        );
    }
    if l.conservative() && k_positive {
        return Verdict::Stable;
    }
    if !zero(&l.gyroscopic) && !k_positive {
        return Verdict::Inconclusive(
            "gyroscopic stabilization: K is not positive definite, yet the gyroscopic terms put every eigenvalue on the imaginary axis; the linearization does not decide, and damping may destabilize (Kelvin-Tait-Chetaev)".into(),
        );
    }
    if !zero(&l.circulatory) {
        return Verdict::Inconclusive(
            "eigenvalues on the imaginary axis under circulatory forces: stable to first order only".into(),
        );
    }
    Verdict::Inconclusive(
        "eigenvalues on the imaginary axis: the linearization does not decide".into(),
    )
}

/// The first condition of `p` that is a number below 0 (the values put in).
pub fn fails(p: &Point) -> Option<String> {
    let _printer = crate::symbolic::Printer::default();
    p.conditions.iter().find_map(|c| {
        let v = eval(c, &HashMap::new()).ok().filter(|_| is_number(c))?;
        (v < 0.0).then(|| format!("a condition of its existence (a sine or cosine squared, or a discriminant) is {v} < 0"))
    })
}

/// Whether `a` does not depend on `t` (∂a/∂t zero exactly, or at seeded
/// sample points).
pub fn independent_of(a: &Atom, t: &str) -> bool {
    let d = diff(a, t);
    if is_zero(&d) {
        return true;
    }
    let names: Vec<String> = symbols(a).into_iter().collect();
    (0..6).all(|seed| {
        let env = crate::expr::sample_point(names.iter().cloned(), &names, seed + 301);
        let scale = crate::symbolic::magnitude(a, &env).unwrap_or(1.0).max(1.0);
        eval(&d, &env).is_ok_and(|v| v.abs() <= 1e-9 * scale)
    })
}

/// The point `--at` names, checked to be an equilibrium.
pub fn given_point(
    u: &Unknowns,
    statics: &[Atom],
    at: &[(String, String)],
    values: &[(String, f64)],
) -> Result<Point, LinearError> {
    let bad = |why: String| LinearError::Invalid { field: "at", why };
    if let Some((q, _)) = at.iter().find(|(q, _)| !u.coordinates.contains(q)) {
        return Err(bad(format!(
            "'{q}' is not a coordinate (coordinates: {})",
            u.coordinates.join(", ")
        )));
    }
    let mut positions = Vec::new();
    for q in &u.coordinates {
        let Some((_, text)) = at.iter().find(|(k, _)| k == q) else {
            return Err(bad(format!(
                "no value for the coordinate {q} (give every coordinate)"
            )));
        };
        let e = crate::expr::parse(text).map_err(|e| bad(format!("{q} = {text}: {e}")))?;
        let v = super::at_values_atom(&crate::symbolic::atom(&e), values);
        positions.push(position(q, u, &v).ok_or_else(|| {
            bad(format!(
                "{q} = {text}: an angle is given as a multiple of pi/2 or an expression without pi"
            ))
        })?);
    }
    let p = Point {
        positions,
        conditions: Vec::new(),
    };
    let known: Vec<_> = p.positions.iter().cloned().map(Some).collect();
    for (q, f) in u.coordinates.iter().zip(statics) {
        let r = u.substitute(f, &known);
        if is_zero(&r) {
            continue;
        }
        let small = is_number(&r) && {
            let scale = crate::symbolic::magnitude(f, &HashMap::new())
                .unwrap_or(1.0)
                .max(1.0);
            number(&r).abs() <= 1e-9 * scale
        };
        if !small {
            let printer = crate::symbolic::Printer::default();
            return Err(bad(format!(
                "not an equilibrium: the generalized force on {q} is {} there, not 0",
                printer.print(&r, crate::symbolic::Style::Plain)
            )));
        }
    }
    Ok(p)
}

/// A coordinate's position from its value: an angle's (cos, sin) exactly
/// at multiples of π/2, else cos(v), sin(v) of a value without π.
fn position(q: &str, u: &Unknowns, v: &Atom) -> Option<Position> {
    let holds_pi = symbols(v).contains("pi");
    if !u.angles.iter().any(|a| a == q) {
        return (!holds_pi).then(|| Position::Value(v.clone()));
    }
    if !holds_pi {
        return Some(Position::Angle {
            cos: parse(&format!("cos({v})")),
            sin: parse(&format!("sin({v})")),
        });
    }
    let k = crate::symbolic::rational(diff(v, "pi").as_view())?;
    let rest = (v - &(parse(&format!("{k}")) * crate::symbolic::var("pi"))).expand();
    let quarter = k * num_rational::BigRational::from_integer(2.into());
    if !rest.is_zero() || !quarter.is_integer() {
        return None;
    }
    let turns = num_traits::ToPrimitive::to_i64(&quarter.to_integer())?.rem_euclid(4);
    let (c, s) = [(1, 0), (0, 1), (-1, 0), (0, -1)][turns as usize];
    Some(Position::Angle {
        cos: Atom::num(c),
        sin: Atom::num(s),
    })
}
