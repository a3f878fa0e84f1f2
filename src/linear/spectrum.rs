//! The characteristic polynomial of a linearization and its roots.
//!
//! Without damping, gyroscopic or circulatory terms: P(λ) = det(K − λM),
//! λ = ω² (the natural frequencies squared). Otherwise P(s) = det(Ms² + Ds + S),
//! s the eigenvalues of δq ∝ e^{st}. P is factored over the rationals (its
//! coefficients rational functions of the parameters); each factor of
//! degree ≤ 2 gives its roots in closed form (square roots with their
//! square factors taken out), so does an even quartic (a quadratic in s²:
//! an undamped system with gyroscopic or circulatory terms, as a column
//! under a follower force), a factor of higher degree is kept as the
//! polynomial whose roots they are (exact algebraic numbers, located at
//! numbers). A mode shape is a nonzero column of adj(K − λM) at its root.

use super::equilibria::{is_number, number};
use super::linearize::{Linearization, Matrix, simplify};
use super::trig::{coefficients, factors, is_zero};
use crate::derive::euler_lagrange::determinant;
use crate::symbolic::{parse, var};
use num_traits::Signed;
use symbolica::atom::{Atom, AtomCore, AtomView};

/// The internal name of the spectral variable (λ or s).
pub const VARIABLE: &str = "pendula_lambda";

/// Which polynomial the spectrum is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// det(K − λM), λ = ω².
    FrequencySquared,
    /// det(Ms² + Ds + S), s an eigenvalue.
    Eigenvalue,
}

/// One irreducible factor of P and its roots.
#[derive(Clone, Debug)]
pub struct Factor {
    /// The factor, a polynomial in [`VARIABLE`].
    pub polynomial: Atom,
    /// Its degree.
    pub degree: usize,
    /// Its roots in closed form (degree ≤ 2), else `None`.
    pub roots: Option<Vec<Atom>>,
}

/// One mode: a root and, without damping, its shape.
#[derive(Clone, Debug)]
pub struct Mode {
    /// λ = ω² (or s).
    pub root: Atom,
    /// The shape, normalized so that its first nonzero entry is 1 (empty
    /// for an eigenvalue of a damped system).
    pub shape: Vec<Atom>,
}

/// The characteristic polynomial, factored, and the modes.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// What the variable is.
    pub kind: Kind,
    /// P, expanded.
    pub polynomial: Atom,
    /// Its factors with the variable (the constant content dropped).
    pub factors: Vec<Factor>,
    /// One per closed-form root, in factor order.
    pub modes: Vec<Mode>,
    /// The shape as a function of λ (undamped only): a column of adj(K − λM).
    pub shape_of_root: Vec<Atom>,
}

/// The spectrum of a linearization.
pub fn spectrum(l: &Linearization) -> Spectrum {
    let x = var(VARIABLE);
    let n = l.mass.len();
    let kind = match l.conservative() {
        true => Kind::FrequencySquared,
        false => Kind::Eigenvalue,
    };
    let d = l.velocity_matrix();
    let s = l.position_matrix();
    let a: Matrix = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| match kind {
                    Kind::FrequencySquared => (&s[i][j] - &(&x * &l.mass[i][j])).expand(),
                    Kind::Eigenvalue => {
                        (&l.mass[i][j] * &x * &x + &d[i][j] * &x + &s[i][j]).expand()
                    }
                })
                .collect()
        })
        .collect();
    let polynomial = determinant(&a).expand();
    let numerator = polynomial.together();
    let factors: Vec<Factor> = factor_list(&numerator)
        .into_iter()
        .filter_map(|f| {
            let c = coefficients(&f, VARIABLE, 2 * n)?;
            let degree = c.len().saturating_sub(1);
            (degree > 0).then(|| Factor {
                roots: roots(&c),
                polynomial: f,
                degree,
            })
        })
        .collect();
    let shape_of_root = match kind {
        Kind::FrequencySquared => normalized(adjugate_column(&a, None)),
        Kind::Eigenvalue => Vec::new(),
    };
    let modes = factors
        .iter()
        .flat_map(|f| f.roots.clone().unwrap_or_default())
        .map(|root| Mode {
            shape: match kind {
                Kind::FrequencySquared => shape_at(&a, &root),
                Kind::Eigenvalue => Vec::new(),
            },
            root,
        })
        .collect();
    Spectrum {
        kind,
        polynomial,
        factors,
        modes,
        shape_of_root,
    }
}

/// The factors of a polynomial that hold [`VARIABLE`] (with their multiplicity).
fn factor_list(a: &Atom) -> Vec<Atom> {
    factors(a)
        .into_iter()
        .filter(|(f, k)| *k > 0 && crate::symbolic::symbols(f).contains(VARIABLE))
        .flat_map(|(f, k)| std::iter::repeat_n(f, k as usize))
        .collect()
}

/// The roots of c₀ + c₁x (+ c₂x²), ascending where they are numbers, and
/// of an even quartic c₀ + c₂x² + c₄x⁴ (an undamped system with
/// gyroscopic or circulatory terms): ±√ of the roots of c₀ + c₂y + c₄y².
fn roots(c: &[Atom]) -> Option<Vec<Atom>> {
    match c.len() {
        5 if is_zero(&c[1]) && is_zero(&c[3]) => {
            let squares = roots(&[c[0].clone(), c[2].clone(), c[4].clone()])?;
            Some(
                squares
                    .iter()
                    .flat_map(|y| {
                        let r = square_root(y);
                        [-r.clone(), r]
                    })
                    .collect(),
            )
        }
        2 => Some(vec![simplify(&(-&c[0] / &c[1]))]),
        3 => {
            let disc = (&c[1] * &c[1] - Atom::num(4) * &c[2] * &c[0]).together();
            let r = square_root(&disc);
            let two = Atom::num(2) * &c[2];
            // not expanded: the root keeps its factored radicand
            let tidy = |x: Atom| match is_number(&x) {
                true => simplify(&x),
                false => x,
            };
            Some(vec![tidy((-&c[1] - &r) / &two), tidy((-&c[1] + &r) / &two)])
        }
        _ => None,
    }
}

/// √a with the square factors of `a` taken out (a is factored; for
/// positive factors √(f²g) = f√g, and the sign is immaterial where the root
/// comes with ±).
pub fn square_root(a: &Atom) -> Atom {
    let t = a.together();
    if t.is_zero() {
        return Atom::num(0);
    }
    let (mut outside, mut inside) = (Atom::num(1), Atom::num(1));
    for (b, k) in factors(&t) {
        match crate::symbolic::rational(b.as_view()).filter(|_| k == 1) {
            Some(r) => match square_of(&r) {
                Some((o, i)) => {
                    outside *= o;
                    inside *= i;
                }
                None => inside *= b,
            },
            None => {
                outside *= pow(&b, k.div_euclid(2));
                inside *= pow(&b, k.rem_euclid(2));
            }
        }
    }
    if inside == Atom::num(1) {
        return outside;
    }
    outside * parse(&format!("({inside})^(1/2)"))
}

fn pow(b: &Atom, k: i64) -> Atom {
    match k {
        0 => Atom::num(1),
        1 => b.clone(),
        k => parse(&format!("({b})^({k})")),
    }
}

/// r = o² i: o the square part taken out of the numerator and the
/// denominator (trial division), i the rest, over an integer.
fn square_of(r: &num_rational::BigRational) -> Option<(Atom, Atom)> {
    let (a, b) = square_part(&r.numer().abs())?;
    let (c, e) = square_part(r.denom())?;
    let sign = if r.is_negative() { "-" } else { "" };
    // √(a²b/(c²e)) = a/(c e) · √(b e)
    Some((
        parse(&format!("{a}/({c}*{e})")),
        parse(&format!("{sign}{}", &b * &e)),
    ))
}

/// n = a² b with b free of the squares of primes below 10⁴.
fn square_part(n: &num_bigint::BigInt) -> Option<(num_bigint::BigInt, num_bigint::BigInt)> {
    use num_bigint::BigInt;
    if n.sqrt().pow(2) == *n {
        return Some((n.sqrt(), BigInt::from(1)));
    }
    let (mut a, mut b) = (BigInt::from(1), n.clone());
    for p in 2u32..10_000 {
        let p2 = BigInt::from(p * p);
        if p2 > b {
            break;
        }
        while (&b % &p2) == BigInt::from(0) {
            b /= &p2;
            a *= p;
        }
    }
    Some((a, b))
}

/// A nonzero column of adj(a), a's rows deleted in turn (`root`: nonzero
/// there); empty when every one vanishes.
fn adjugate_column(a: &Matrix, root: Option<&Atom>) -> Vec<Atom> {
    let n = a.len();
    if n == 1 {
        return vec![Atom::num(1)];
    }
    for i in 0..n {
        let column: Vec<Atom> = (0..n)
            .map(|j| {
                let minor: Matrix = (0..n)
                    .filter(|r| *r != i)
                    .map(|r| {
                        (0..n)
                            .filter(|c| *c != j)
                            .map(|c| a[r][c].clone())
                            .collect()
                    })
                    .collect();
                let sign = if (i + j) % 2 == 0 { 1 } else { -1 };
                (Atom::num(sign) * determinant(&minor)).expand()
            })
            .collect();
        let at = |x: &Atom| match root {
            Some(r) => crate::symbolic::subs(x, VARIABLE, r),
            None => x.clone(),
        };
        if column.iter().any(|x| !is_zero(&at(x))) {
            return column.iter().map(at).collect();
        }
    }
    Vec::new()
}

/// The shape at a root, first nonzero entry 1; from the null space where
/// the root is multiple (every column of the adjugate vanishes).
fn shape_at(a: &Matrix, root: &Atom) -> Vec<Atom> {
    let mut v = adjugate_column(a, Some(root));
    if v.is_empty() {
        let at: Matrix = a
            .iter()
            .map(|r| {
                r.iter()
                    .map(|x| crate::symbolic::subs(x, VARIABLE, root))
                    .collect()
            })
            .collect();
        v = crate::symbolic::null_space(&at, a.len())
            .into_iter()
            .next()
            .unwrap_or_default();
    }
    let Some(lead) = v.iter().find(|x| !is_zero(x)).cloned() else {
        return v;
    };
    v.iter()
        .map(|x| rationalized(&simplify(&(x / &lead))))
        .collect()
}

/// a/b with b = c + d√D made rational: a(c − d√D)/(c² − d²D).
pub fn rationalized(x: &Atom) -> Atom {
    let t = x.together();
    let AtomView::Mul(m) = t.as_view() else {
        return t;
    };
    let inverse = m.iter().find_map(|f| match f {
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            (crate::symbolic::rational(e)
                == Some(num_rational::BigRational::from_integer((-1).into())))
            .then(|| b.to_owned())
        }
        _ => None,
    });
    let Some(den) = inverse else { return t };
    let Some(root) = square_roots(&den).into_iter().next() else {
        return t;
    };
    let r = var("pendula_root");
    let d_r = den.replace(root.clone()).with(r.clone()).expand();
    let d = crate::symbolic::diff(&d_r, "pendula_root");
    let c = crate::symbolic::subs(&d_r, "pendula_root", &Atom::num(0));
    if crate::symbolic::symbols(&d).contains("pendula_root") {
        return t;
    }
    let conjugate = (&c - &(&d * &root)).expand();
    let num = (&t * &den * &conjugate).expand();
    let new_den = (&c * &c - &(&d * &d * &root * &root)).expand();
    simplify(&(num / new_den))
}

/// The square roots x^(1/2) in `a`.
fn square_roots(a: &Atom) -> Vec<Atom> {
    fn walk(v: AtomView<'_>, out: &mut Vec<Atom>) {
        match v {
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                if crate::symbolic::rational(e)
                    == Some(num_rational::BigRational::new(1.into(), 2.into()))
                {
                    out.push(v.to_owned());
                }
                walk(b, out);
            }
            AtomView::Mul(m) => m.iter().for_each(|x| walk(x, out)),
            AtomView::Add(m) => m.iter().for_each(|x| walk(x, out)),
            AtomView::Fun(f) => f.iter().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(a.as_view(), &mut out);
    out
}

/// `v` over its first nonzero entry.
fn normalized(v: Vec<Atom>) -> Vec<Atom> {
    let Some(lead) = v.iter().find(|x| !is_zero(x)).cloned() else {
        return v;
    };
    v.iter().map(|x| simplify(&(x / &lead))).collect()
}

/// The numeric value of a root, if it is a real number.
pub fn value(a: &Atom) -> Option<f64> {
    is_number(a).then(|| number(a)).filter(|v| v.is_finite())
}
