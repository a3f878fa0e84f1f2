//! Sums printed in greedy multivariate Horner form, x·(…) + rest, as Rust
//! (the generated modules) or in the model-file syntax (the portable form):
//! fewer multiplications, and subexpressions a register machine shares.

use crate::symbolic::{Printer, Style};
use symbolica::atom::{Atom, AtomView};

/// The syntax a Horner form is printed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dialect {
    /// Rust: `f64` literals, `x.powi(n)`.
    Rust,
    /// The model-file syntax: exact rationals, `x^n`.
    Plain,
}

impl Dialect {
    fn style(self) -> Style {
        match self {
            Dialect::Rust => Style::Rust,
            Dialect::Plain => Style::Plain,
        }
    }
}

/// A term of a sum: rational coefficient and factors (printed base → power).
type Monomial = (
    num_rational::BigRational,
    std::collections::BTreeMap<String, u32>,
);

fn monomials(a: &Atom, dialect: Dialect) -> Option<Vec<Monomial>> {
    let p = Printer::default();
    let style = dialect.style();
    let AtomView::Add(s) = a.as_view() else {
        return None;
    };
    let mut out = Vec::new();
    for t in s.iter() {
        let factors: Vec<AtomView<'_>> = match t {
            AtomView::Mul(m) => m.iter().collect(),
            _ => vec![t],
        };
        let mut coef = num_rational::BigRational::from_integer(1.into());
        let mut fs = std::collections::BTreeMap::new();
        for f in factors {
            if let Some(r) = crate::symbolic::rational(f) {
                coef *= r;
                continue;
            }
            let (base, n) = match f {
                AtomView::Pow(pw) => {
                    let (b, e) = pw.get_base_exp();
                    match crate::symbolic::rational(e)
                        .filter(|r| r.is_integer())
                        .and_then(|r| num_traits::ToPrimitive::to_u32(&r.to_integer()))
                    {
                        Some(n) => (b.to_owned(), n),
                        None => (f.to_owned(), 1),
                    }
                }
                _ => (f.to_owned(), 1),
            };
            let key = match (base.as_view(), dialect) {
                (AtomView::Add(_), _) | (AtomView::Pow(_), Dialect::Plain) => {
                    format!("({})", p.print(&base, style))
                }
                _ => p.print(&base, style),
            };
            *fs.entry(key).or_insert(0) += n;
        }
        out.push((coef, fs));
    }
    // Symbolica's term order depends on the process: sort by the printed term
    out.sort_by_cached_key(|m| {
        let (neg, t) = print_monomial(m, dialect);
        (t, neg)
    });
    Some(out)
}

fn print_monomial(m: &Monomial, dialect: Dialect) -> (bool, String) {
    let (c, fs) = m;
    let neg = num_traits::Signed::is_negative(c);
    let c = num_traits::Signed::abs(c);
    let mut parts: Vec<String> = Vec::new();
    if !num_traits::One::is_one(&c) || fs.is_empty() {
        parts.push(match dialect {
            Dialect::Rust => crate::symbolic::f64_literal(&c),
            Dialect::Plain => crate::expr::fmt_rational(&c),
        });
    }
    for (b, n) in fs {
        parts.push(match (*n, dialect) {
            (1, _) => b.clone(),
            (n, Dialect::Rust) => format!("{b}.powi({n})"),
            (n, Dialect::Plain) => format!("{b}^{n}"),
        });
    }
    (neg, parts.join(" * "))
}

/// A sum printed in greedy multivariate Horner form: the factor common to most
/// terms is pulled out, recursively (x·(…) + rest).
fn horner_terms(terms: Vec<Monomial>, dialect: Dialect) -> Vec<(bool, String)> {
    let mut count: std::collections::BTreeMap<&String, usize> = std::collections::BTreeMap::new();
    for (_, fs) in &terms {
        for b in fs.keys() {
            *count.entry(b).or_insert(0) += 1;
        }
    }
    let best = count
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
        .map(|(b, n)| ((*b).clone(), *n));
    match best {
        Some((b, n)) if n > 1 => {
            let (mut with, without): (Vec<Monomial>, Vec<Monomial>) =
                terms.into_iter().partition(|(_, fs)| fs.contains_key(&b));
            for (_, fs) in with.iter_mut() {
                let e = fs.get_mut(&b).expect("present");
                *e -= 1;
                if *e == 0 {
                    fs.remove(&b);
                }
            }
            let inner = join(&horner_terms(with, dialect));
            let mut out = vec![(false, format!("{b} * ({inner})"))];
            out.extend(horner_terms(without, dialect));
            out
        }
        _ => terms.iter().map(|m| print_monomial(m, dialect)).collect(),
    }
}

fn join(terms: &[(bool, String)]) -> String {
    let mut o = String::new();
    for (i, (neg, t)) in terms.iter().enumerate() {
        match (i, neg) {
            (0, true) => o.push('-'),
            (0, false) => {}
            (_, true) => o.push_str(" - "),
            (_, false) => o.push_str(" + "),
        }
        o.push_str(t);
    }
    o
}

/// An atom as an expression of `dialect`, sums in Horner form.
pub(crate) fn horner(a: &Atom, dialect: Dialect) -> String {
    match monomials(a, dialect) {
        Some(terms) => join(&horner_terms(terms, dialect)),
        None => Printer::default().print(a, dialect.style()),
    }
}
