//! Trigonometric polynomials in the coordinates as ordinary polynomials:
//! each angle θ becomes the pair c = cos θ, s = sin θ on the circle
//! c² + s² = 1, so that the static equations can be factored and solved and
//! a point (c, s) substituted exactly.
//!
//! cos(Σ kᵢθᵢ + r) and sin(…) (integer kᵢ, r free of the coordinates) are
//! Re and Im of e^{ir} Πᵢ (cᵢ + i sᵢ)^{kᵢ}; the result is reduced to degree
//! ≤ 1 in each sᵢ by sᵢ² = 1 − cᵢ².

use crate::symbolic::{calls_of, diff, name_of, parse, rational, symbols, var};
use num_traits::{One, ToPrimitive};
use std::collections::BTreeSet;
use symbolica::atom::{Atom, AtomCore, AtomView};

/// The names standing for cos θ and sin θ of a coordinate θ.
pub fn circle_names(q: &str) -> (String, String) {
    (format!("pendula_cos_{q}"), format!("pendula_sin_{q}"))
}

/// Why an expression is not a polynomial in the coordinates and the
/// cosines and sines of integer combinations of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotTrigonometric {
    /// The call that is not (e.g. `sin(theta^2)`, `sqrt(1 + x^2)`).
    pub call: String,
}

/// The coordinates that appear inside a sin or cos of `exprs` and nowhere
/// outside one: the angles.
pub fn angles(exprs: &[Atom], coordinates: &[String]) -> Vec<String> {
    coordinates
        .iter()
        .filter(|q| exprs.iter().any(|e| !trig_calls(e, q).is_empty()))
        .filter(|q| mixed(exprs, q).is_none())
        .cloned()
        .collect()
}

/// A sin or cos of `q` in `exprs` where `q` also appears outside every sin
/// and cos (θ and sin θ together, as a torsion spring's θ² beside a
/// follower force's sin θ): such a coordinate is no angle of the circle.
pub fn mixed(exprs: &[Atom], q: &str) -> Option<Atom> {
    let call = exprs.iter().flat_map(|e| trig_calls(e, q)).next()?;
    let outside = exprs.iter().any(|e| {
        let mut a = e.clone();
        for c in trig_calls(e, q) {
            a = a.replace(c).with(var("pendula_trig_call"));
        }
        symbols(&a).contains(q)
    });
    outside.then_some(call)
}

/// The sin and cos calls of `a` that hold `q`.
fn trig_calls(a: &Atom, q: &str) -> Vec<Atom> {
    calls_of(a, q)
        .into_iter()
        .filter(|c| match c.as_view() {
            AtomView::Fun(f) => matches!(name_of(f.get_symbol()).as_str(), "sin" | "cos"),
            _ => false,
        })
        .collect()
}

/// `a` with every sin and cos of the `angles` written in their (c, s) and
/// reduced on the circle; an error names a call of a coordinate that is not
/// such a sin or cos.
pub fn to_circle(a: &Atom, angles: &[String]) -> Result<Atom, NotTrigonometric> {
    let mut out = a.expand();
    // innermost calls first: a call whose argument holds no other call of a coordinate
    for _ in 0..8 {
        let calls: Vec<Atom> = angles
            .iter()
            .flat_map(|q| calls_of(&out, q))
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let Some(call) = calls.into_iter().find(|c| innermost(c, angles)) else {
            return Ok(reduce(&out, angles));
        };
        let by = rewrite(&call, angles)?;
        out = out.replace(call).with(by).expand();
    }
    Err(NotTrigonometric {
        call: out.to_string(),
    })
}

/// The call's argument holds no call of an angle.
fn innermost(call: &Atom, angles: &[String]) -> bool {
    let AtomView::Fun(f) = call.as_view() else {
        return false;
    };
    f.iter().all(|arg| {
        angles
            .iter()
            .all(|q| calls_of(&arg.to_owned(), q).is_empty())
    })
}

/// cos or sin of Σ kᵢθᵢ + r as a polynomial in the (cᵢ, sᵢ).
fn rewrite(call: &Atom, angles: &[String]) -> Result<Atom, NotTrigonometric> {
    let refuse = || NotTrigonometric {
        call: call.to_string(),
    };
    let AtomView::Fun(f) = call.as_view() else {
        return Err(refuse());
    };
    let name = name_of(f.get_symbol());
    let args: Vec<Atom> = f.iter().map(|a| a.to_owned()).collect();
    if !matches!(name.as_str(), "sin" | "cos") || args.len() != 1 {
        return Err(refuse());
    }
    let arg = &args[0];
    let mut rest = arg.clone();
    let (mut re, mut im) = (Atom::num(1), Atom::num(0));
    for q in angles {
        let k = diff(arg, q);
        let k = rational(k.as_view())
            .filter(|r| r.is_integer())
            .and_then(|r| r.to_integer().to_i64())
            .ok_or_else(refuse)?;
        if k == 0 {
            continue;
        }
        rest = (rest - Atom::num(k) * var(q)).expand();
        let (c, s) = circle_names(q);
        let (c, s) = (var(&c), if k > 0 { var(&s) } else { -var(&s) });
        for _ in 0..k.unsigned_abs() {
            (re, im) = (&re * &c - &im * &s, &re * &s + &im * &c);
        }
    }
    if angles.iter().any(|q| symbols(&rest).contains(q)) {
        return Err(refuse());
    }
    if !rest.is_zero() {
        let (cr, sr) = (
            parse(&format!("cos({rest})")),
            parse(&format!("sin({rest})")),
        );
        (re, im) = (&re * &cr - &im * &sr, &re * &sr + &im * &cr);
    }
    Ok(if name == "cos" { re } else { im }.expand())
}

/// sᵢⁿ → sᵢ^(n mod 2) (1 − cᵢ²)^(n div 2), expanded: one representative
/// on the circle.
pub fn reduce(a: &Atom, angles: &[String]) -> Atom {
    let mut out = a.expand();
    for q in angles {
        let (c, s) = circle_names(q);
        for n in (2..=16).rev() {
            let pat = parse(&format!("{s}^{n}"));
            let rhs = parse(&format!("{s}^{}*(1-{c}^2)^{}", n % 2, n / 2));
            out = out.replace(pat).with(rhs);
        }
    }
    out.expand()
}

/// The coefficients a₀, a₁, … of `a` as a polynomial in the symbol `x`
/// (aₖ = (∂ᵏa/∂xᵏ)(0)/k!); `None` beyond degree `max` (or not a polynomial).
pub fn coefficients(a: &Atom, x: &str, max: usize) -> Option<Vec<Atom>> {
    let mut out = Vec::new();
    let mut d = a.expand();
    let mut factorial = num_rational::BigRational::one();
    for k in 0..=max + 1 {
        if d.is_zero() {
            return Some(out);
        }
        if k == max + 1 {
            return None;
        }
        if k > 0 {
            factorial *= num_rational::BigRational::from_integer(k.into());
        }
        let at0 = crate::symbolic::subs(&d, x, &Atom::num(0));
        let inv = crate::symbolic::parse(&format!("1/{}", factorial.numer()));
        out.push((at0 * inv).expand());
        d = diff(&d, x).expand();
    }
    None
}

/// The factors of `a` over the rationals (Symbolica's `factor`), each with
/// its integer exponent (f^k as (f, k), a denominator's k < 0); numbers and
/// other powers as (x, 1).
pub fn factors(a: &Atom) -> Vec<(Atom, i64)> {
    let f = a.factor();
    let parts: Vec<Atom> = match f.as_view() {
        AtomView::Mul(m) => m.iter().map(|x| x.to_owned()).collect(),
        _ => vec![f.clone()],
    };
    parts
        .into_iter()
        .map(|x| match x.as_view() {
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                match rational(e)
                    .filter(|r| r.is_integer())
                    .and_then(|r| r.to_integer().to_i64())
                {
                    Some(k) => (b.to_owned(), k),
                    None => (x.clone(), 1),
                }
            }
            _ => (x, 1),
        })
        .collect()
}

/// Whether `a` is exactly zero: expanded, then put over one denominator.
pub fn is_zero(a: &Atom) -> bool {
    let e = a.expand();
    e.is_zero() || e.together().is_zero()
}

/// The symbols of `a` among `names`.
pub fn among(a: &Atom, names: &[String]) -> Vec<String> {
    let s = symbols(a);
    names.iter().filter(|n| s.contains(*n)).cloned().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_difference_of_angles_expands_by_the_addition_theorem() {
        crate::symbolic::session::acquire_lock().unwrap();
        let qs = ["a".to_string(), "b".to_string()];
        let got = to_circle(&parse("cos(a - b) + sin(2*a)"), &qs).unwrap();
        let want = parse(
            "pendula_cos_a*pendula_cos_b + pendula_sin_a*pendula_sin_b + 2*pendula_sin_a*pendula_cos_a",
        );
        assert!(is_zero(&(got - want)));
        // sin^2 + cos^2 is one on the circle
        let one = to_circle(&parse("sin(a)^2 + cos(a)^2"), &qs).unwrap();
        assert!(is_zero(&(one - Atom::num(1))));
        assert!(to_circle(&parse("sin(a^2)"), &qs).is_err());
    }

    #[test]
    fn the_coefficients_of_a_quadratic_are_read_off() {
        crate::symbolic::session::acquire_lock().unwrap();
        let c = coefficients(&parse("3*x^2 - y*x + 1/2"), "x", 4).unwrap();
        assert_eq!(c.len(), 3);
        assert!(is_zero(&(c[1].clone() + var("y"))));
        assert!(is_zero(&(c[2].clone() - Atom::num(3))));
        assert!(coefficients(&parse("x^5"), "x", 4).is_none());
    }
}
