//! The equilibria of the static equations fᵢ(q, 0) = 0, in closed form.
//!
//! The equations are polynomials in the non-angle coordinates and in the
//! (c, s) of each angle ([`super::trig`]). One is factored over the
//! rationals; where every factor holds a single coordinate at degree ≤ 2
//! (in c or s for an angle), its roots split the search, each branch is
//! substituted into the others, and the search goes on. A factor free of
//! the coordinates is taken as nonzero (true for generic parameters). An
//! equation left with factors in several coordinates is named as unsolved.

use super::trig::{among, circle_names, coefficients, factors, is_zero, reduce};
use crate::symbolic::{parse, subs};
use symbolica::atom::{Atom, AtomCore};

/// The value of one coordinate at an equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub enum Position {
    /// An angle θ, by its cosine and sine.
    Angle {
        /// cos θ.
        cos: Atom,
        /// sin θ.
        sin: Atom,
    },
    /// A coordinate that is not an angle.
    Value(Atom),
    /// Not fixed by the equations (a family of equilibria); linearized at 0.
    Free,
}

/// An equilibrium: one position per coordinate, and where it exists.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// In the model's coordinate order.
    pub positions: Vec<Position>,
    /// It exists where each of these is ≥ 0 (a cosine's 1 − c², a
    /// discriminant); empty: for all parameters.
    pub conditions: Vec<Atom>,
}

/// An equation the closed form does not reach.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsolved {
    /// The equation left, in model-file syntax (c, s of an angle θ written
    /// as cos(θ), sin(θ)).
    pub equation: String,
}

/// The unknowns of the static equations.
#[derive(Clone, Debug)]
pub struct Unknowns {
    /// The coordinates, in order.
    pub coordinates: Vec<String>,
    /// Those that are angles.
    pub angles: Vec<String>,
}

impl Unknowns {
    fn is_angle(&self, q: &str) -> bool {
        self.angles.iter().any(|a| a == q)
    }

    /// The polynomial variables: q, or (c, s) of an angle.
    fn variables(&self) -> Vec<String> {
        self.coordinates
            .iter()
            .flat_map(|q| match self.is_angle(q) {
                true => {
                    let (c, s) = circle_names(q);
                    vec![c, s]
                }
                false => vec![q.clone()],
            })
            .collect()
    }

    /// The coordinate a polynomial variable belongs to.
    fn owner(&self, v: &str) -> usize {
        self.coordinates
            .iter()
            .position(|q| v == q || [circle_names(q).0, circle_names(q).1].contains(&v.to_string()))
            .unwrap_or(0)
    }

    /// `a` with the known positions of `p` put in.
    pub fn substitute(&self, a: &Atom, positions: &[Option<Position>]) -> Atom {
        let mut out = a.clone();
        for (q, p) in self.coordinates.iter().zip(positions) {
            let (c, s) = circle_names(q);
            match p {
                Some(Position::Angle { cos, sin }) => {
                    out = subs(&subs(&out, &c, cos), &s, sin);
                }
                Some(Position::Value(v)) => out = subs(&out, q, v),
                Some(Position::Free) => {
                    out = subs(
                        &subs(&subs(&out, &c, &Atom::num(1)), &s, &Atom::num(0)),
                        q,
                        &Atom::num(0),
                    );
                }
                None => {}
            }
        }
        reduce(&out, &self.angles)
    }

    /// Model-file text of a circle-form expression (c, s as cos(θ), sin(θ)).
    pub fn text(&self, a: &Atom) -> String {
        let mut out = a.clone();
        for q in &self.angles {
            let (c, s) = circle_names(q);
            out = subs(&out, &c, &parse(&format!("cos({q})")));
            out = subs(&out, &s, &parse(&format!("sin({q})")));
        }
        crate::symbolic::Printer::new(self.coordinates.iter().cloned())
            .print(&out, crate::symbolic::Style::Plain)
    }
}

/// Every equilibrium of `statics` (circle form), or the equation that stops
/// the closed form.
pub fn equilibria(statics: &[Atom], u: &Unknowns) -> Result<Vec<Point>, Unsolved> {
    let start = vec![None; u.coordinates.len()];
    let mut found = branch(statics, u, start, Vec::new())?;
    let mut unique: Vec<Point> = Vec::new();
    for p in found.drain(..) {
        if !unique.iter().any(|q| same(q, &p)) {
            unique.push(p);
        }
    }
    Ok(unique)
}

fn same(a: &Point, b: &Point) -> bool {
    a.positions
        .iter()
        .zip(&b.positions)
        .all(|(x, y)| match (x, y) {
            (Position::Angle { cos: c1, sin: s1 }, Position::Angle { cos: c2, sin: s2 }) => {
                is_zero(&(c1 - c2)) && is_zero(&(s1 - s2))
            }
            (Position::Value(v), Position::Value(w)) => is_zero(&(v - w)),
            (Position::Free, Position::Free) => true,
            _ => false,
        })
}

/// One branch of the search: `known` positions so far.
fn branch(
    statics: &[Atom],
    u: &Unknowns,
    known: Vec<Option<Position>>,
    conditions: Vec<Atom>,
) -> Result<Vec<Point>, Unsolved> {
    let vars = u.variables();
    let mut left: Vec<Atom> = Vec::new();
    for e in statics {
        let e = u.substitute(e, &known).expand();
        if is_zero(&e) {
            continue;
        }
        if among(&e, &vars).is_empty() {
            return Ok(Vec::new()); // a nonzero constant: no equilibrium here
        }
        left.push(e);
    }
    // each branch fixes one more coordinate (the known ones are gone from `left`)
    if left.is_empty() {
        let positions = known
            .into_iter()
            .map(|p| p.unwrap_or(Position::Free))
            .collect();
        return Ok(vec![Point {
            positions,
            conditions,
        }]);
    }
    left.sort_by_key(|e| among(e, &vars).len());
    for e in &left {
        let Some(roots) = factor_roots(e, u) else {
            continue;
        };
        let mut out = Vec::new();
        for (k, position, condition) in roots {
            let mut next = known.clone();
            next[k] = Some(position);
            let mut cond = conditions.clone();
            cond.extend(condition);
            out.extend(branch(statics, u, next, cond)?);
        }
        return Ok(out);
    }
    Err(Unsolved {
        equation: format!("{} = 0", u.text(&left[0])),
    })
}

/// The roots of every factor of `a`, each a coordinate, its position and
/// its condition; `None` if a factor is beyond the closed form.
fn factor_roots(a: &Atom, u: &Unknowns) -> Option<Vec<(usize, Position, Vec<Atom>)>> {
    let vars = u.variables();
    let mut out = Vec::new();
    // the numerators' factors: a denominator never vanishes at an equilibrium
    for (f, _) in factors(a).into_iter().filter(|(_, k)| *k > 0) {
        let held = among(&f, &vars);
        if held.is_empty() {
            continue;
        }
        let k = u.owner(&held[0]);
        if held.iter().any(|v| u.owner(v) != k) {
            return None;
        }
        let q = &u.coordinates[k];
        let roots = match u.is_angle(q) {
            true => angle_roots(&f, q)?,
            false => quadratic_roots(&f, q)?
                .into_iter()
                .map(|(x, c)| (Position::Value(x), c))
                .collect(),
        };
        out.extend(roots.into_iter().map(|(p, c)| (k, p, c)));
    }
    Some(out)
}

/// The roots of a polynomial of degree ≤ 2 in `x`, each with the
/// discriminant it needs ≥ 0.
fn quadratic_roots(f: &Atom, x: &str) -> Option<Vec<(Atom, Vec<Atom>)>> {
    let a = coefficients(f, x, 2)?;
    Some(match a.len() {
        2 => vec![((-&a[0] / &a[1]).together(), Vec::new())],
        3 => {
            let disc = (&a[1] * &a[1] - Atom::num(4) * &a[2] * &a[0]).expand();
            let root = super::spectrum::square_root(&disc);
            let two_a = Atom::num(2) * &a[2];
            let cond: Vec<Atom> = (!is_number(&disc))
                .then(|| disc.clone())
                .into_iter()
                .collect();
            if is_number(&disc) && number(&disc) < 0.0 {
                return Some(Vec::new());
            }
            vec![
                ((-&a[1] - &root) / &two_a, cond.clone()),
                ((-&a[1] + &root) / &two_a, cond),
            ]
            .into_iter()
            .map(|(r, c)| (r.expand(), c))
            .collect()
        }
        _ => return None,
    })
}

/// The points of the circle where `f`, a polynomial in one angle's (c, s),
/// vanishes: f linear in s with a constant coefficient, or free of s.
fn angle_roots(f: &Atom, q: &str) -> Option<Vec<(Position, Vec<Atom>)>> {
    let (c, s) = circle_names(q);
    let held = among(f, &[c.clone(), s.clone()]);
    let on_circle = |cos: Atom, sin_sq: Atom| -> Vec<(Position, Vec<Atom>)> {
        let sin = super::spectrum::square_root(&sin_sq);
        if is_zero(&sin) {
            return vec![(Position::Angle { cos, sin }, Vec::new())];
        }
        // a number below 0 stays as the condition that fails: reported absent
        let cond: Vec<Atom> = (!is_number(&sin_sq) || number(&sin_sq) < 0.0)
            .then(|| sin_sq.clone())
            .into_iter()
            .collect();
        vec![
            (
                Position::Angle {
                    cos: cos.clone(),
                    sin: sin.clone(),
                },
                cond.clone(),
            ),
            (Position::Angle { cos, sin: -sin }, cond),
        ]
    };
    if held.contains(&s) {
        // a + b s = 0, a and b free of c
        let a = coefficients(f, &s, 1)?;
        if a.len() != 2
            || !among(&a[1], std::slice::from_ref(&c)).is_empty()
            || !among(&a[0], std::slice::from_ref(&c)).is_empty()
        {
            return None;
        }
        let sin = (-&a[0] / &a[1]).together();
        let cos_sq = (Atom::num(1) - &sin * &sin).together();
        let cos = super::spectrum::square_root(&cos_sq);
        if is_zero(&cos) {
            return Some(vec![(Position::Angle { cos, sin }, Vec::new())]);
        }
        let cond: Vec<Atom> = (!is_number(&cos_sq) || number(&cos_sq) < 0.0)
            .then(|| cos_sq.clone())
            .into_iter()
            .collect();
        return Some(vec![
            (
                Position::Angle {
                    cos: cos.clone(),
                    sin: sin.clone(),
                },
                cond.clone(),
            ),
            (Position::Angle { cos: -cos, sin }, cond),
        ]);
    }
    let mut out = Vec::new();
    for (cos, cond) in quadratic_roots(f, &c)? {
        let cos = cos.together();
        let sin_sq = (Atom::num(1) - &cos * &cos).together();
        for (p, c2) in on_circle(cos.clone(), sin_sq) {
            out.push((p, cond.iter().cloned().chain(c2).collect()));
        }
    }
    Some(out)
}

/// Whether `a` is a number.
pub fn is_number(a: &Atom) -> bool {
    crate::symbolic::symbols(a).is_empty()
}

/// The value of a numeric atom.
pub fn number(a: &Atom) -> f64 {
    crate::symbolic::eval(a, &Default::default()).unwrap_or(f64::NAN)
}

/// Each coordinate's value as text: angles as `0`, `pi`, `pi/2`, `-pi/2`,
/// `acos(c)`, `-acos(c)` (the sine a root), `asin(s)`, `pi - asin(s)` (the
/// cosine a root); `any` where free. For reading only: the machine-readable
/// values are the (cos, sin) pairs.
pub fn labels(p: &Point) -> Vec<String> {
    let printer = crate::symbolic::Printer::default();
    let show = |a: &Atom| printer.print(a, crate::symbolic::Style::Plain);
    let root = |t: &str| t.contains("sqrt") || t.contains("^(1/2)");
    p.positions
        .iter()
        .map(|x| match x {
            Position::Free => "any".to_string(),
            Position::Value(v) => show(v),
            Position::Angle { cos, sin } => {
                let (c, s) = (show(cos), show(sin));
                let exact = [
                    ("1", "0", "0"),
                    ("-1", "0", "pi"),
                    ("0", "1", "pi/2"),
                    ("0", "-1", "-pi/2"),
                ];
                if let Some((_, _, l)) = exact.iter().find(|(a, b, _)| *a == c && *b == s) {
                    return l.to_string();
                }
                let given = c
                    .strip_prefix("cos(")
                    .and_then(|r| r.strip_suffix(')'))
                    .filter(|v| s == format!("sin({v})"));
                match given {
                    Some(v) => v.to_string(),
                    None if root(&s) && s.starts_with('-') => format!("-acos({c})"),
                    None if root(&s) => format!("acos({c})"),
                    None if root(&c) && c.starts_with('-') => format!("pi - asin({s})"),
                    None if root(&c) => format!("asin({s})"),
                    None => format!("atan2({s}, {c})"),
                }
            }
        })
        .collect()
}
