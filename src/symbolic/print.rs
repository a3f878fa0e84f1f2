//! The canonical printer: model-file syntax (which parses back to the same
//! value), LaTeX and Rust; terms ordered by their degree in the dynamic
//! symbols, numbers as exact rationals (`1/6`, never `0.1666…`), fractional
//! powers as `^(1/2)`, Greek names as Greek letters in LaTeX.

use super::*;

/// Output style of the [`Printer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// The plain syntax of model files (re-parsable).
    Plain,
    /// LaTeX math.
    Latex,
    /// A Rust `f64` expression (rationals as `f64` literals, `powi`, `.sin()`).
    Rust,
}

/// A rational as an `f64` literal with the `_f64` suffix (round-trip precision).
///
/// # Panics
/// When `r` has no finite `f64` value (beyond ±1.8e308). Code export checks
/// every number first with [`non_finite_number`] and reports such a number as
/// an error, so that no `inf` or `NaN` literal (invalid Rust) is ever written.
pub fn f64_literal(r: &num_rational::BigRational) -> String {
    let v = num_traits::ToPrimitive::to_f64(r)
        .filter(|v| v.is_finite())
        .expect("a finite f64: checked by non_finite_number before export");
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') {
        format!("{s}_f64")
    } else {
        format!("{s}.0_f64")
    }
}

/// The first number in `a` that has no finite `f64` value — a rational beyond
/// the range of `f64`, or a number that is not rational at all (an infinity
/// from a division by zero, a float) — as Symbolica prints it.
pub fn non_finite_number(a: &Atom) -> Option<String> {
    fn walk(v: AtomView<'_>) -> Option<String> {
        match v {
            AtomView::Num(_) => match rational(v) {
                Some(r) if num_traits::ToPrimitive::to_f64(&r).is_some_and(|x| x.is_finite()) => {
                    None
                }
                _ => Some(v.to_string()),
            },
            AtomView::Var(_) => None,
            AtomView::Fun(f) => f.iter().find_map(walk),
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                walk(b).or_else(|| walk(e))
            }
            AtomView::Mul(m) => m.iter().find_map(walk),
            AtomView::Add(s) => s.iter().find_map(walk),
        }
    }
    walk(a.as_view())
}

/// A canonical printer. Terms of a sum are sorted by (degree in the
/// `dynamic` symbols, text); factors by text. Numbers are exact rationals.
#[derive(Clone, Debug, Default)]
pub struct Printer {
    /// Symbols counted for the degree of a term (coordinates and velocities).
    pub dynamic: BTreeSet<String>,
    /// Highest degree first (polynomials in the parameters, `Omega^2 - 4`).
    pub descending: bool,
    /// LaTeX: time derivatives `q_t`, `q_tt` as \dot q, \ddot q (the physical
    /// time's) instead of primes (the scaled time's).
    pub dots: bool,
}

struct Term {
    negative: bool,
    body: String,
    degree: usize,
}

impl Printer {
    /// A printer that orders terms by their degree in `dynamic`.
    pub fn new(dynamic: impl IntoIterator<Item = String>) -> Printer {
        Printer {
            dynamic: dynamic.into_iter().collect(),
            descending: false,
            dots: false,
        }
    }

    /// Print an atom.
    pub fn print(&self, a: &Atom, style: Style) -> String {
        self.view(a.as_view(), style)
    }

    fn view(&self, v: AtomView<'_>, style: Style) -> String {
        match v {
            AtomView::Add(_) => {
                let mut terms = self.terms(v, style);
                self.sort(&mut terms);
                let mut out = String::new();
                for (i, t) in terms.iter().enumerate() {
                    match (i, t.negative) {
                        (0, true) => out.push('-'),
                        (0, false) => {}
                        (_, true) => out.push_str(" - "),
                        (_, false) => out.push_str(" + "),
                    }
                    out.push_str(&t.body);
                }
                out
            }
            _ => {
                let t = self.term(v, style);
                if t.negative {
                    format!("-{}", t.body)
                } else {
                    t.body
                }
            }
        }
    }

    fn terms(&self, v: AtomView<'_>, style: Style) -> Vec<Term> {
        match v {
            AtomView::Add(s) => s.iter().map(|t| self.term(t, style)).collect(),
            _ => vec![self.term(v, style)],
        }
    }

    fn degree(&self, v: AtomView<'_>) -> usize {
        match v {
            AtomView::Var(x) => usize::from(self.dynamic.contains(&name_of(x.get_symbol()))),
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let n = rational(e)
                    .and_then(|r| num_traits::ToPrimitive::to_i64(&r.to_integer()))
                    .unwrap_or(1);
                self.degree(b) * n.unsigned_abs() as usize
            }
            AtomView::Mul(m) => m.iter().map(|f| self.degree(f)).sum(),
            AtomView::Fun(f) => f.iter().map(|a| self.degree(a)).max().unwrap_or(0),
            _ => 0,
        }
    }

    /// A single term: sign, text without the sign, degree.
    fn term(&self, v: AtomView<'_>, style: Style) -> Term {
        let degree = self.degree(v);
        let factors: Vec<AtomView<'_>> = match v {
            AtomView::Mul(m) => m.iter().collect(),
            _ => vec![v],
        };
        let mut coef = num_rational::BigRational::from_integer(1.into());
        let mut num: Vec<(u8, String)> = Vec::new();
        let mut den: Vec<String> = Vec::new();
        for f in factors {
            if let Some(r) = rational(f) {
                coef *= r;
                continue;
            }
            // a sum's sign depends on Symbolica's variable order: print it with its
            // leading term positive, moving the sign into the coefficient
            let (owned, flip) = self.positive_sum(f, style);
            if flip {
                coef = -coef;
            }
            let f = owned.as_ref().map_or(f, |a| a.as_view());
            if let AtomView::Pow(p) = f {
                let (b, e) = p.get_base_exp();
                if let Some(r) = rational(e)
                    && num_traits::Signed::is_negative(&r)
                {
                    let pos = -r;
                    den.push(self.power(b, &pos, style));
                    continue;
                }
            }
            num.push((self.factor_class(f), self.factor(f, style)));
        }
        let num: Vec<String> = {
            num.sort();
            num.into_iter().map(|x| x.1).collect()
        };
        den.sort();
        let negative = num_traits::Signed::is_negative(&coef);
        let coef = num_traits::Signed::abs(&coef);
        let (cn, cd) = (coef.numer().to_string(), coef.denom().to_string());
        let one = |s: &str| s == "1";
        let body = match style {
            Style::Plain => {
                let mut top: Vec<String> = Vec::new();
                if !(one(&cn) && one(&cd)) || num.is_empty() {
                    top.push(if one(&cd) {
                        cn.clone()
                    } else {
                        format!("{cn}/{cd}")
                    });
                }
                top.extend(num);
                let mut s = top.join("*");
                if !den.is_empty() {
                    let d = den.join("*");
                    if den.len() > 1 {
                        s = format!("{s}/({d})")
                    } else {
                        s = format!("{s}/{d}")
                    }
                }
                s
            }
            Style::Rust => {
                let mut top: Vec<String> = Vec::new();
                if !(one(&cn) && one(&cd)) || num.is_empty() {
                    top.push(f64_literal(&coef));
                }
                top.extend(num);
                let mut s = top.join(" * ");
                if !den.is_empty() {
                    s = format!("{s} / ({})", den.join(" * "));
                }
                s
            }
            Style::Latex => {
                let body = match (num.is_empty(), den.is_empty()) {
                    (_, true) => num.join(" "),
                    (true, false) => super::layout::fraction("1", &den),
                    (false, false) => super::layout::fraction(&num.join(" "), &den),
                };
                match (one(&cn), one(&cd), num.is_empty() && den.is_empty()) {
                    (_, true, true) => cn.clone(),
                    (true, true, false) => body,
                    (_, true, false) => format!("{cn} {body}"),
                    (_, false, true) => format!("\\frac{{{cn}}}{{{cd}}}"),
                    (_, false, false) => format!("\\frac{{{cn}}}{{{cd}}} {body}"),
                }
            }
        };
        Term {
            negative,
            body,
            degree,
        }
    }

    fn sort(&self, terms: &mut [Term]) {
        terms.sort_by(|a, b| {
            let (da, db) = if self.descending {
                (b.degree, a.degree)
            } else {
                (a.degree, b.degree)
            };
            (da, &a.body, a.negative).cmp(&(db, &b.body, b.negative))
        });
    }

    /// Whether the leading term of a sum (in print order) is negative.
    fn leads_negative(&self, v: AtomView<'_>, style: Style) -> bool {
        let mut terms = self.terms(v, style);
        self.sort(&mut terms);
        terms.first().is_some_and(|t| t.negative)
    }

    /// For a sum `s` or a power `s^n` whose sum leads with a negative term: the
    /// same factor with `−s`, and whether the overall sign flips (odd `n`).
    fn positive_sum(&self, f: AtomView<'_>, style: Style) -> (Option<Atom>, bool) {
        match f {
            AtomView::Add(_) if self.leads_negative(f, style) => {
                (Some((Atom::num(-1) * f.to_owned()).expand()), true)
            }
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let n = rational(e)
                    .filter(|r| r.is_integer())
                    .and_then(|r| num_traits::ToPrimitive::to_i64(&r.to_integer()));
                match (b, n) {
                    (AtomView::Add(_), Some(n)) if self.leads_negative(b, style) => {
                        let neg = (Atom::num(-1) * b.to_owned()).expand();
                        (Some(neg.pow(e.to_owned())), n % 2 != 0)
                    }
                    _ => (None, false),
                }
            }
            _ => (None, false),
        }
    }

    /// Factors print parameters first, then coordinates, then functions.
    fn factor_class(&self, f: AtomView<'_>) -> u8 {
        let base = match f {
            AtomView::Pow(p) => p.get_base_exp().0,
            _ => f,
        };
        match base {
            AtomView::Var(_) if self.degree(base) == 0 => 0,
            AtomView::Var(_) => 1,
            _ => 2,
        }
    }

    /// `base^exp` for a positive rational exponent.
    fn power(&self, b: AtomView<'_>, e: &num_rational::BigRational, style: Style) -> String {
        let base = self.base(b, style);
        if num_traits::One::is_one(e) {
            return self.factor(b, style);
        }
        let half = num_rational::BigRational::new(1.into(), 2.into());
        match style {
            // `x^1/2` would read back as `(x^1)/2`: a fraction exponent is parenthesised
            Style::Plain if e.is_integer() => format!("{base}^{}", e.numer()),
            Style::Plain => format!("{base}^({})", expr::fmt_rational(e)),
            Style::Rust if *e == half => format!("{base}.sqrt()"),
            Style::Rust if e.is_integer() => format!("{base}.powi({})", e.numer()),
            Style::Rust => format!("{base}.powf({})", f64_literal(e)),
            Style::Latex if *e == half => format!("\\sqrt{{{}}}", self.view(b, style)),
            Style::Latex => match b {
                // cos²τ is `\cos^{2} \tau`, not `\cos \tau^{2}` (which reads as cos(τ²))
                AtomView::Fun(fun) if fun.get_nargs() == 1 => {
                    let n = name_of(fun.get_symbol());
                    let arg = fun
                        .iter()
                        .next()
                        .map(|a| self.view(a, style))
                        .unwrap_or_default();
                    let ex = expr::fmt_rational(e);
                    match fun.iter().next() {
                        Some(AtomView::Var(_)) => format!("\\{n}^{{{ex}}} {arg}"),
                        _ => format!("\\{n}^{{{ex}}}\\left({arg}\\right)"),
                    }
                }
                _ => format!("{base}^{{{}}}", expr::fmt_rational(e)),
            },
        }
    }

    /// The base of a power: a factor, with a power or a negative number
    /// parenthesised (`(x^2)^(1/2)`, `(-2.0_f64).powi(3)`).
    fn base(&self, b: AtomView<'_>, style: Style) -> String {
        let f = self.factor(b, style);
        let negative_number = rational(b).is_some_and(|r| num_traits::Signed::is_negative(&r));
        match (b, style) {
            (AtomView::Pow(_), Style::Latex) => format!("\\left({f}\\right)"),
            (AtomView::Pow(_), _) => format!("({f})"),
            (_, Style::Rust) if negative_number => format!("({f})"),
            _ => f,
        }
    }

    /// A factor: wrapped in parentheses when it is a sum.
    fn factor(&self, f: AtomView<'_>, style: Style) -> String {
        match f {
            AtomView::Add(_) => match style {
                Style::Plain | Style::Rust => format!("({})", self.view(f, style)),
                Style::Latex => format!("\\left({}\\right)", self.view(f, style)),
            },
            AtomView::Var(x) => {
                let n = name_of(x.get_symbol());
                match style {
                    Style::Plain | Style::Rust => n,
                    Style::Latex if self.dots => latex_name_dotted(&n),
                    Style::Latex => latex_name(&n),
                }
            }
            AtomView::Fun(fun) => {
                let n = name_of(fun.get_symbol());
                let n = n.as_str();
                let args: Vec<String> = fun.iter().map(|a| self.view(a, style)).collect();
                match style {
                    Style::Plain => format!("{n}({})", args.join(", ")),
                    Style::Rust => format!("({}).{n}()", args.join(", ")),
                    Style::Latex
                        if fun.get_nargs() == 1
                            && matches!(fun.iter().next(), Some(AtomView::Var(_))) =>
                    {
                        format!("\\{n} {}", args[0])
                    }
                    Style::Latex => format!("\\{n}\\left({}\\right)", args.join(", ")),
                }
            }
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                match rational(e) {
                    Some(r) if !num_traits::Signed::is_negative(&r) => self.power(b, &r, style),
                    _ => {
                        let base = self.base(b, style);
                        let ex = self.view(e, style);
                        match style {
                            Style::Plain => format!("{base}^({ex})"),
                            Style::Rust => format!("{base}.powf({ex})"),
                            Style::Latex => format!("{base}^{{{ex}}}"),
                        }
                    }
                }
            }
            AtomView::Num(_) => {
                // a number that is not rational (a float, or an infinity from 1/0) prints as Symbolica has it
                let Some(r) = rational(f) else {
                    return format!("({f})");
                };
                match style {
                    Style::Plain
                        if num_traits::One::is_one(r.denom())
                            && !num_traits::Signed::is_negative(&r) =>
                    {
                        r.numer().to_string()
                    }
                    Style::Plain => format!("({})", expr::fmt_rational(&r)),
                    Style::Rust => f64_literal(&r),
                    Style::Latex => {
                        if num_traits::One::is_one(r.denom()) {
                            r.numer().to_string()
                        } else {
                            format!("\\frac{{{}}}{{{}}}", r.numer(), r.denom())
                        }
                    }
                }
            }
            AtomView::Mul(_) => match style {
                Style::Plain | Style::Rust => format!("({})", self.view(f, style)),
                Style::Latex => format!("\\left({}\\right)", self.view(f, style)),
            },
        }
    }
}

const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi",
    "Omega",
];

/// LaTeX for a symbol name: Greek letters as Greek, `q_t` as `q'`, `q_tt` as `q''`,
/// a trailing digit group or `_x` as a subscript, `ell` as `\ell`, `lam` and `eps`
/// as `\lambda` and `\varepsilon`.
pub fn latex_name(n: &str) -> String {
    if let Some(b) = n.strip_suffix("_tt") {
        return format!("{}''", latex_name(b));
    }
    if let Some(b) = n.strip_suffix("_t") {
        return format!("{}'", latex_name(b));
    }
    if let Some((head, sub)) = n.split_once('_') {
        return format!("{}_{{{}}}", latex_name(head), latex_name(sub));
    }
    let digits = n.trim_start_matches(|c: char| !c.is_ascii_digit());
    if !digits.is_empty() && digits.len() < n.len() && digits.chars().all(|c| c.is_ascii_digit()) {
        let head = &n[..n.len() - digits.len()];
        return format!("{}_{{{digits}}}", latex_name(head));
    }
    match n {
        "phi" => "\\varphi".into(),
        "ell" => "\\ell".into(),
        // the usual abbreviations of Greek names
        "lam" => "\\lambda".into(),
        "eps" => "\\varepsilon".into(),
        _ if GREEK.contains(&n) => format!("\\{n}"),
        _ if n.len() > 1 => format!("\\mathrm{{{n}}}"),
        _ => n.to_string(),
    }
}

/// [`latex_name`] with time derivatives dotted: `q_t` as `\dot{q}`, `q_tt` as
/// `\ddot{q}` (derivatives in the physical time, told apart from the primes
/// of the scaled time's).
pub fn latex_name_dotted(n: &str) -> String {
    if let Some(b) = n.strip_suffix("_tt") {
        return format!("\\ddot{{{}}}", latex_name(b));
    }
    if let Some(b) = n.strip_suffix("_t") {
        return format!("\\dot{{{}}}", latex_name(b));
    }
    latex_name(n)
}

/// `name` (LaTeX) with the subscript `sub`: `q_{2}`, or `{x_{1}}_{2}` where
/// the name has a subscript of its own (TeX refuses a double subscript).
pub fn latex_subscript(name: &str, sub: &str) -> String {
    if name.contains('_') {
        format!("{{{name}}}_{{{sub}}}")
    } else {
        format!("{name}_{{{sub}}}")
    }
}
