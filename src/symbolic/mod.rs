//! Glue to Symbolica: atoms from model expressions, symbol sets, numeric
//! evaluation, and a canonical printer (plain text and LaTeX).
//!
//! Symbolica orders terms by the order in which symbols were first registered
//! in the process. Everything printed by pendula goes through [`Printer`],
//! which sorts terms and factors by keys of its own, so output is the same
//! whatever ran before in the process.

pub mod layout;
pub mod names;
mod print;
pub mod profile;
pub mod session;

pub use layout::break_long_rows;
pub use print::{
    Printer, Style, f64_literal, latex_name, latex_name_dotted, latex_subscript, non_finite_number,
};

use crate::expr::{self, Expr};
use std::collections::{BTreeSet, HashMap};
use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

/// The Symbolica symbol of a pendula name.
pub fn sym(name: &str) -> Symbol {
    crate::symbolic::session::ensure();
    symbolica::symbol!(name)
}

/// The atom of a single variable.
pub fn var(name: &str) -> Atom {
    Atom::var(sym(name))
}

/// Parse text in Symbolica's input syntax (our plain syntax is a subset).
pub fn parse(text: &str) -> Atom {
    crate::symbolic::session::ensure();
    symbolica::parse!(text)
}

/// The atom of a model expression.
pub fn atom(e: &Expr) -> Atom {
    parse(&e.to_string())
}

/// Strip the namespace Symbolica prefixes to a symbol name.
pub(crate) fn plain_name(full: &str) -> &str {
    full.rsplit("::").next().unwrap_or(full)
}

/// The pendula name of a Symbolica symbol.
pub fn name_of(s: Symbol) -> String {
    plain_name(s.get_name()).to_string()
}

/// The dynamic symbols of the scaled equations as atoms, each coordinate
/// followed by its velocity ([`names::interleaved_state`]): the variables of
/// monomials in normal forms and comparisons.
pub fn dynamic_symbols(coordinates: &[String]) -> Vec<Atom> {
    names::interleaved_state(coordinates)
        .iter()
        .map(|n| var(n))
        .collect()
}

/// The exponents of a monomial `key` (as `coefficient_list` returns it:
/// `1`, `x`, `x^2*y`, …) over the symbols `names`; `None` when a factor is
/// not a listed symbol to a non-negative integer power.
pub fn monomial_exponents(key: &Atom, names: &[String]) -> Option<Vec<u32>> {
    let mut e = vec![0u32; names.len()];
    let factors: Vec<AtomView<'_>> = match key.as_view() {
        AtomView::Mul(m) => m.iter().collect(),
        v => vec![v],
    };
    for f in factors {
        let (base, p) = match f {
            AtomView::Num(_) => continue,
            AtomView::Pow(pw) => {
                let (b, x) = pw.get_base_exp();
                let r = rational(x)?;
                (b, num_traits::ToPrimitive::to_u32(&r.to_integer())?)
            }
            v => (v, 1),
        };
        let AtomView::Var(v) = base else { return None };
        let i = names.iter().position(|n| *n == name_of(v.get_symbol()))?;
        e[i] += p;
    }
    Some(e)
}

/// Replace a symbol by an expression everywhere.
pub fn subs(a: &Atom, name: &str, by: &Atom) -> Atom {
    a.replace(var(name)).with(by.clone())
}

/// ∂a/∂name.
pub fn diff(a: &Atom, name: &str) -> Atom {
    a.derivative(sym(name))
}

/// The set of symbol names in an atom.
pub fn symbols(a: &Atom) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    collect(a.as_view(), &mut out);
    out
}

fn collect(v: AtomView<'_>, out: &mut BTreeSet<String>) {
    match v {
        AtomView::Num(_) => {}
        AtomView::Var(x) => {
            out.insert(name_of(x.get_symbol()));
        }
        AtomView::Fun(f) => f.iter().for_each(|a| collect(a, out)),
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            collect(b, out);
            collect(e, out);
        }
        AtomView::Mul(m) => m.iter().for_each(|a| collect(a, out)),
        AtomView::Add(s) => s.iter().for_each(|a| collect(a, out)),
    }
}

/// The distinct function calls in `a` whose arguments contain the symbol `name`
/// (e.g. `sin(tau)`, `cos(2*tau)` for the time), in a deterministic order.
pub fn calls_of(a: &Atom, name: &str) -> Vec<Atom> {
    fn walk(v: AtomView<'_>, name: &str, out: &mut Vec<Atom>) {
        match v {
            AtomView::Fun(f) => {
                let owned = v.to_owned();
                if symbols(&owned).contains(name) && !out.contains(&owned) {
                    out.push(owned);
                }
                f.iter().for_each(|x| walk(x, name, out));
            }
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                walk(b, name, out);
                walk(e, name, out);
            }
            AtomView::Mul(m) => m.iter().for_each(|x| walk(x, name, out)),
            AtomView::Add(m) => m.iter().for_each(|x| walk(x, name, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(a.as_view(), name, &mut out);
    out.sort_by_key(|x| x.to_string());
    out
}

/// What makes `a` not a polynomial in the symbols `names`: the function
/// calls of them (e.g. `sin(Theta)`), or, when there are none, the
/// denominators that hold them; distinct, in a deterministic order.
pub fn non_polynomial_factors(a: &Atom, names: &BTreeSet<String>) -> Vec<Atom> {
    let mut calls: Vec<Atom> = names.iter().flat_map(|n| calls_of(a, n)).collect();
    calls.sort_by_key(|x| x.to_string());
    calls.dedup();
    if !calls.is_empty() {
        return calls;
    }
    fn walk(v: AtomView<'_>, names: &BTreeSet<String>, out: &mut Vec<Atom>) {
        match v {
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let negative = rational(e)
                    .is_some_and(|r| r < num_rational::BigRational::from_integer(0.into()));
                let owned = b.to_owned();
                if negative && !symbols(&owned).is_disjoint(names) && !out.contains(&owned) {
                    out.push(owned);
                }
                walk(b, names, out);
            }
            AtomView::Mul(m) => m.iter().for_each(|x| walk(x, names, out)),
            AtomView::Add(m) => m.iter().for_each(|x| walk(x, names, out)),
            AtomView::Fun(f) => f.iter().for_each(|x| walk(x, names, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(a.as_view(), names, &mut out);
    out.sort_by_key(|x| x.to_string());
    out.into_iter().map(|b| Atom::num(1) / b).collect()
}

/// Whether `a` divides by an expression that vanishes at the point `env`
/// (a power with a negative exponent whose base evaluates to 0 there): then
/// substituting that point is singular. Evaluated in floating point.
pub fn divides_by_zero_at(a: &Atom, env: &HashMap<String, f64>) -> bool {
    fn walk(v: AtomView<'_>, env: &HashMap<String, f64>) -> bool {
        match v {
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let negative = rational(e).is_none_or(|r| num_traits::Signed::is_negative(&r));
                let vanishes = eval_view(b, env).map_or(true, |x| x.abs() < 1e-12);
                (negative && vanishes) || walk(b, env) || walk(e, env)
            }
            AtomView::Fun(f) => f.iter().any(|x| walk(x, env)),
            AtomView::Mul(m) => m.iter().any(|x| walk(x, env)),
            AtomView::Add(m) => m.iter().any(|x| walk(x, env)),
            _ => false,
        }
    }
    walk(a.as_view(), env)
}

/// The first divisor of `a` (the base of a negative power) that depends on
/// the symbols of `values` only and vanishes there: substituting those values
/// would divide by zero (and make Symbolica warn on standard output), so
/// callers check first.
pub fn zero_divisor_at(a: &Atom, values: &HashMap<String, f64>) -> Option<Atom> {
    fn walk(v: AtomView<'_>, values: &HashMap<String, f64>) -> Option<Atom> {
        match v {
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let negative = rational(e).is_some_and(|r| num_traits::Signed::is_negative(&r));
                let base = b.to_owned();
                let known = symbols(&base).iter().all(|s| values.contains_key(s));
                if negative && known && eval_view(b, values).is_ok_and(|x| x == 0.0) {
                    return Some(base);
                }
                walk(b, values).or_else(|| walk(e, values))
            }
            AtomView::Fun(f) => f.iter().find_map(|x| walk(x, values)),
            AtomView::Mul(m) => m.iter().find_map(|x| walk(x, values)),
            AtomView::Add(m) => m.iter().find_map(|x| walk(x, values)),
            _ => None,
        }
    }
    walk(a.as_view(), values)
}

/// The exact value of a numeric atom as a rational, when it is one.
pub fn rational(v: AtomView<'_>) -> Option<num_rational::BigRational> {
    let AtomView::Num(_) = v else { return None };
    let s = v.to_string();
    match expr::parse(&s).ok()?.kind {
        expr::ExprKind::Number(r) => Some(r),
        expr::ExprKind::Neg(inner) => match inner.kind {
            expr::ExprKind::Number(r) => Some(-r),
            _ => None,
        },
        expr::ExprKind::Binary(expr::BinOp::Div, a, b) => {
            let num = |e: &Expr| match &e.kind {
                expr::ExprKind::Number(r) => Some(r.clone()),
                expr::ExprKind::Neg(i) => match &i.kind {
                    expr::ExprKind::Number(r) => Some(-r.clone()),
                    _ => None,
                },
                _ => None,
            };
            Some(num(&a)? / num(&b)?)
        }
        _ => None,
    }
}

/// Numeric value of an atom (tree walk, `f64`).
pub fn eval(a: &Atom, env: &HashMap<String, f64>) -> Result<f64, expr::EvalError> {
    eval_view(a.as_view(), env)
}

/// The scale of an atom's value for rounding-error tolerances: the tree walk
/// with every sum replaced by the sum of its terms' absolute values.
pub fn magnitude(a: &Atom, env: &HashMap<String, f64>) -> Result<f64, expr::EvalError> {
    fn go(v: AtomView<'_>, env: &HashMap<String, f64>) -> Result<f64, expr::EvalError> {
        Ok(match v {
            AtomView::Add(s) => s.iter().map(|t| go(t, env)).sum::<Result<f64, _>>()?,
            AtomView::Mul(m) => m.iter().map(|t| go(t, env)).product::<Result<f64, _>>()?,
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let e = eval_view(e, env)?;
                if e > 0.0 {
                    go(b, env)?.powf(e)
                } else {
                    eval_view(b, env)?.abs().powf(e)
                }
            }
            _ => eval_view(v, env)?.abs(),
        })
    }
    go(a.as_view(), env)
}

fn eval_view(v: AtomView<'_>, env: &HashMap<String, f64>) -> Result<f64, expr::EvalError> {
    use num_traits::ToPrimitive;
    Ok(match v {
        AtomView::Num(_) => rational(v)
            .and_then(|r| r.to_f64())
            .ok_or_else(|| expr::EvalError::NotRational(v.to_string()))?,
        AtomView::Var(x) => {
            let n = name_of(x.get_symbol());
            let n = n.as_str();
            match env.get(n) {
                Some(x) => *x,
                None if n == "pi" || n == "𝜋" => std::f64::consts::PI,
                None => return Err(expr::EvalError::Unbound(n.to_string())),
            }
        }
        AtomView::Fun(f) => {
            let name = name_of(f.get_symbol());
            let args: Vec<f64> = f
                .iter()
                .map(|a| eval_view(a, env))
                .collect::<Result<_, _>>()?;
            let [x] = args.as_slice() else {
                return Err(expr::EvalError::Arity {
                    name,
                    arity: args.len(),
                });
            };
            expr::apply_function(&name, *x)
        }
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            expr::pow_f64(eval_view(b, env)?, eval_view(e, env)?)
        }
        AtomView::Mul(m) => m
            .iter()
            .map(|a| eval_view(a, env))
            .product::<Result<f64, _>>()?,
        AtomView::Add(s) => s
            .iter()
            .map(|a| eval_view(a, env))
            .sum::<Result<f64, _>>()?,
    })
}

/// Reduce polynomials in sin and cos of one argument to degree ≤ 1 in sin:
/// sin(x)^n → sin(x)^(n mod 2) (1 − cos(x)²)^(n div 2), then expand.
/// This is an identity, so the result is equal to `a`; it removes
/// `sin² + cos²` from kinetic energies.
pub fn trig_normal(a: &Atom) -> Atom {
    let mut out = a.expand();
    for n in (2..=12).rev() {
        let pat = parse(&format!("sin(pendula_x_)^{n}"));
        let rhs = parse(&format!(
            "sin(pendula_x_)^{}*(1-cos(pendula_x_)^2)^{}",
            n % 2,
            n / 2
        ));
        out = out.replace(pat).with(rhs);
    }
    out.expand()
}

/// An atom as our printer writes it, read back by our parser: `together`
/// writes a fraction of several parameters as A/B or as (−A)/(−B) depending
/// on the order in which the process created its symbols; this form does not
/// depend on it (the printer's is canonical), so documents and generated code
/// made from it are the same in every process.
pub fn canonical(a: &Atom) -> Atom {
    let text = Printer::default().print(a, Style::Plain);
    match crate::expr::parse(&text) {
        Ok(e) => atom(&e),
        Err(_) => a.clone(),
    }
}

/// A basis of the null space {c : Σⱼ rowsᵢⱼ cⱼ = 0 for every i} over the
/// rational functions of the symbols (`n` unknowns), each vector scaled so
/// that its first nonzero entry is 1; exact (zero tested after `together`).
pub fn null_space(rows: &[Vec<Atom>], n: usize) -> Vec<Vec<Atom>> {
    let mut m: Vec<Vec<Atom>> = rows
        .iter()
        .map(|r| r.iter().map(|x| x.together()).collect())
        .collect();
    let mut pivots = Vec::new();
    let mut r = 0;
    for c in 0..n {
        let Some(p) = (r..m.len()).find(|&i| !m[i][c].is_zero()) else {
            continue;
        };
        m.swap(r, p);
        let lead = m[r][c].clone();
        let pivot: Vec<Atom> = m[r].iter().map(|x| (x / &lead).together()).collect();
        for (i, row) in m.iter_mut().enumerate() {
            let f = row[c].clone();
            if i != r && !f.is_zero() {
                for (x, y) in row.iter_mut().zip(&pivot) {
                    *x = (&*x - &f * y).together();
                }
            }
        }
        m[r] = pivot;
        pivots.push(c);
        r += 1;
        if r == m.len() {
            break;
        }
    }
    (0..n)
        .filter(|c| !pivots.contains(c))
        .map(|free| {
            let mut v = vec![Atom::num(0); n];
            v[free] = Atom::num(1);
            for (row, &p) in pivots.iter().enumerate() {
                v[p] = (-&m[row][free]).together();
            }
            let lead = v
                .iter()
                .find(|x| !x.is_zero())
                .cloned()
                .unwrap_or_else(|| Atom::num(1));
            v.iter().map(|x| (x / &lead).together()).collect()
        })
        .collect()
}
