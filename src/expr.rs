//! The plain expression syntax of model files.
//!
//! `+ - * / ^`, parentheses, unary minus, decimal and integer literals (kept
//! exact: `0.17` is the rational `17/100`), identifiers and the functions
//! `sin cos tan exp log sqrt`. Every node carries its byte span in the source
//! string, so that later stages can report `line:column`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::{BTreeSet, HashMap};
use std::fmt;

/// Functions the syntax knows.
pub const FUNCTIONS: &[&str] = &["sin", "cos", "tan", "exp", "log", "sqrt"];

/// The deepest expression tree accepted (operations nested in operations).
/// Every later stage walks the tree recursively; this bound keeps those walks
/// well inside any thread's stack.
pub const MAX_DEPTH: usize = 400;

/// The deepest nesting of parentheses, signs and exponents the parser follows
/// (its own recursion). Larger than [`MAX_DEPTH`], so that every accepted tree,
/// printed fully parenthesised, reads back.
pub const MAX_NESTING: usize = 4 * MAX_DEPTH;

/// A parsed expression with byte spans.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What the node is.
    pub kind: ExprKind,
    /// Byte range of the node in the source string.
    pub span: (usize, usize),
}

/// The node kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// An exact rational literal.
    Number(BigRational),
    /// A symbol.
    Symbol(String),
    /// `-x`.
    Neg(Box<Expr>),
    /// A binary operation.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(x)` for one of [`FUNCTIONS`].
    Call(String, Box<Expr>),
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// A syntax error at a byte offset of the source string.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SyntaxError {
    /// Byte offset where the error was detected.
    pub offset: usize,
    /// What went wrong.
    pub message: String,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(BigRational),
    Ident(String),
    Op(char),
}

fn tokenize(src: &str) -> Result<Vec<(Tok, usize, usize)>, SyntaxError> {
    let bytes = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit())
        {
            let start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            let int_part = &src[start..i];
            let mut frac_part = "";
            if i < bytes.len() && bytes[i] == b'.' {
                i += 1;
                let fs = i;
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
                frac_part = &src[fs..i];
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                return Err(SyntaxError {
                    offset: i,
                    message: "exponent notation is not supported; write the number as a decimal or a fraction".into(),
                });
            }
            let digits = format!("{int_part}{frac_part}");
            let numer: BigInt = if digits.is_empty() {
                BigInt::zero()
            } else {
                digits.parse().expect("digits")
            };
            let denom = BigInt::from(10u32).pow(frac_part.len() as u32);
            out.push((Tok::Num(BigRational::new(numer, denom)), start, i));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push((Tok::Ident(src[start..i].to_string()), start, i));
        } else if "+-*/^(),".contains(c) {
            out.push((Tok::Op(c), i, i + 1));
            i += 1;
        } else {
            let ch = src[i..].chars().next().unwrap_or('?');
            return Err(SyntaxError {
                offset: i,
                message: format!("unexpected character '{ch}'"),
            });
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: &'a [(Tok, usize, usize)],
    pos: usize,
    end: usize,
    /// Current recursion depth of `unary` (every nesting goes through it).
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }
    fn offset(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end, |t| t.1)
    }
    fn eat(&mut self, op: char) -> bool {
        if self.peek() == Some(&Tok::Op(op)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn err<T>(&self, message: impl Into<String>) -> Result<T, SyntaxError> {
        Err(SyntaxError {
            offset: self.offset(),
            message: message.into(),
        })
    }
    fn sum(&mut self) -> Result<Expr, SyntaxError> {
        let mut terms = vec![(BinOp::Add, self.product()?)];
        loop {
            let op = if self.eat('+') {
                BinOp::Add
            } else if self.eat('-') {
                BinOp::Sub
            } else {
                return Ok(chain(terms));
            };
            terms.push((op, self.product()?));
        }
    }
    fn product(&mut self) -> Result<Expr, SyntaxError> {
        let mut factors = vec![(BinOp::Mul, self.unary()?)];
        loop {
            let op = if self.eat('*') {
                BinOp::Mul
            } else if self.eat('/') {
                BinOp::Div
            } else {
                return Ok(chain(factors));
            };
            factors.push((op, self.unary()?));
        }
    }
    fn unary(&mut self) -> Result<Expr, SyntaxError> {
        if self.depth >= MAX_NESTING {
            return self.err(format!(
                "expression nested deeper than {MAX_NESTING} levels of parentheses, signs and powers"
            ));
        }
        self.depth += 1;
        // every level of nesting passes here: grow the stack on the heap when
        // it runs low, so that deep input is a syntax error at MAX_NESTING on
        // any thread and in any build (debug frames are large)
        let e = stacker::maybe_grow(64 * 1024, 1024 * 1024, || self.unary_inner());
        self.depth -= 1;
        e
    }
    fn unary_inner(&mut self) -> Result<Expr, SyntaxError> {
        let start = self.offset();
        if self.eat('-') {
            let inner = self.unary()?;
            let span = (start, inner.span.1);
            return Ok(Expr {
                kind: ExprKind::Neg(Box::new(inner)),
                span,
            });
        }
        if self.eat('+') {
            return self.unary();
        }
        self.power()
    }
    fn power(&mut self) -> Result<Expr, SyntaxError> {
        let base = self.atom()?;
        if self.eat('^') {
            // right associative; the exponent may carry a sign: x^-1
            let exp = self.unary()?;
            let span = (base.span.0, exp.span.1);
            return Ok(Expr {
                kind: ExprKind::Binary(BinOp::Pow, Box::new(base), Box::new(exp)),
                span,
            });
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Expr, SyntaxError> {
        let Some((tok, s, e)) = self.toks.get(self.pos).cloned() else {
            return self.err("unexpected end of expression");
        };
        match tok {
            Tok::Num(n) => {
                self.pos += 1;
                Ok(Expr {
                    kind: ExprKind::Number(n),
                    span: (s, e),
                })
            }
            Tok::Ident(name) => {
                self.pos += 1;
                if self.eat('(') {
                    if !FUNCTIONS.contains(&name.as_str()) {
                        return Err(SyntaxError {
                            offset: s,
                            message: format!(
                                "unknown function '{name}' (known: {})",
                                FUNCTIONS.join(", ")
                            ),
                        });
                    }
                    let arg = self.sum()?;
                    if self.eat(',') {
                        return self.err(format!("'{name}' takes one argument"));
                    }
                    if !self.eat(')') {
                        return self.err("expected ')'");
                    }
                    let end = self.toks[self.pos - 1].2;
                    Ok(Expr {
                        kind: ExprKind::Call(name, Box::new(arg)),
                        span: (s, end),
                    })
                } else {
                    if FUNCTIONS.contains(&name.as_str()) {
                        return Err(SyntaxError {
                            offset: s,
                            message: format!("function '{name}' needs an argument in parentheses"),
                        });
                    }
                    Ok(Expr {
                        kind: ExprKind::Symbol(name),
                        span: (s, e),
                    })
                }
            }
            Tok::Op('(') => {
                self.pos += 1;
                let inner = self.sum()?;
                if !self.eat(')') {
                    return self.err("expected ')'");
                }
                Ok(inner)
            }
            Tok::Op(c) => self.err(format!("unexpected '{c}'")),
        }
    }
}

/// Parse an expression of the plain syntax.
///
/// ```
/// let e = pendula::expr::parse("-1/2*phi^2 + 0.17").unwrap();
/// assert_eq!(e.to_string(), "(((-1)/2)*(phi^2))+(17/100)");
/// let env = [("phi".to_string(), 2.0)].into();
/// assert!((e.eval(&env).unwrap() + 1.83).abs() < 1e-12);
/// ```
pub fn parse(src: &str) -> Result<Expr, SyntaxError> {
    let toks = tokenize(src)?;
    if toks.is_empty() {
        return Err(SyntaxError {
            offset: 0,
            message: "empty expression".into(),
        });
    }
    let mut p = Parser {
        toks: &toks,
        pos: 0,
        end: src.len(),
        depth: 0,
    };
    let e = p.sum()?;
    if p.pos < toks.len() {
        return p.err("unexpected token after the end of the expression");
    }
    // long sums and products nest to the left without recursion in the parser
    if let Some(offset) = too_deep_at(&e) {
        return Err(SyntaxError {
            offset,
            message: too_deep(),
        });
    }
    Ok(e)
}

/// Operands longer than this in one sum or product are combined as a balanced
/// tree rather than nested to the left.
const LONG_CHAIN: usize = 32;

/// `a ∘ b ∘ c …` from operands with their operators (the first one's is
/// ignored). Short chains nest to the left, as written; a long chain becomes
/// a balanced tree of `+` (`*`) with subtracted terms negated (divisors raised
/// to −1), the same value with a depth of log₂ n instead of n, so that a sum of
/// thousands of terms (printed derivations) reads back.
fn chain(items: Vec<(BinOp, Expr)>) -> Expr {
    let node = |op, a: Expr, b: Expr| {
        let span = (a.span.0, b.span.1);
        Expr {
            kind: ExprKind::Binary(op, Box::new(a), Box::new(b)),
            span,
        }
    };
    if items.len() <= LONG_CHAIN {
        let mut it = items.into_iter();
        let (_, first) = it.next().expect("one operand");
        return it.fold(first, |acc, (op, e)| node(op, acc, e));
    }
    let (plus, operands): (BinOp, Vec<Expr>) = match items[1].0 {
        BinOp::Add | BinOp::Sub => (
            BinOp::Add,
            items
                .into_iter()
                .enumerate()
                .map(|(i, (op, e))| {
                    if i > 0 && op == BinOp::Sub {
                        let span = e.span;
                        Expr {
                            kind: ExprKind::Neg(Box::new(e)),
                            span,
                        }
                    } else {
                        e
                    }
                })
                .collect(),
        ),
        _ => (
            BinOp::Mul,
            items
                .into_iter()
                .enumerate()
                .map(|(i, (op, e))| {
                    if i > 0 && op == BinOp::Div {
                        let span = e.span;
                        let minus_one = Expr {
                            kind: ExprKind::Neg(Box::new(Expr {
                                kind: ExprKind::Number(BigRational::one()),
                                span,
                            })),
                            span,
                        };
                        node(BinOp::Pow, e, minus_one)
                    } else {
                        e
                    }
                })
                .collect(),
        ),
    };
    let mut level = operands;
    while level.len() > 1 {
        let mut next = Vec::with_capacity(level.len().div_ceil(2));
        let mut it = level.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => node(plus, a, b),
                None => a,
            });
        }
        level = next;
    }
    level.pop().expect("one operand")
}

fn too_deep() -> String {
    format!("expression deeper than {MAX_DEPTH} levels of nested operations")
}

/// The start of the first node deeper than [`MAX_DEPTH`], found without recursion.
fn too_deep_at(e: &Expr) -> Option<usize> {
    let mut stack = vec![(e, 1usize)];
    while let Some((node, depth)) = stack.pop() {
        // a negative or fractional literal prints as an operation, `(-1/2)`:
        // count it as such, so that every accepted tree reads back
        let printed = match &node.kind {
            ExprKind::Number(r) => {
                depth + usize::from(r.is_negative()) + usize::from(!r.denom().is_one())
            }
            _ => depth,
        };
        if printed > MAX_DEPTH {
            return Some(node.span.0);
        }
        match &node.kind {
            ExprKind::Neg(a) | ExprKind::Call(_, a) => stack.push((a, depth + 1)),
            ExprKind::Binary(_, a, b) => {
                stack.push((a, depth + 1));
                stack.push((b, depth + 1));
            }
            ExprKind::Number(_) | ExprKind::Symbol(_) => {}
        }
    }
    None
}

impl Expr {
    /// The symbols the expression uses, with the span of their first use.
    pub fn symbols(&self) -> Vec<(String, (usize, usize))> {
        let mut seen = BTreeSet::new();
        let mut out = Vec::new();
        self.walk(&mut |e| {
            if let ExprKind::Symbol(s) = &e.kind
                && seen.insert(s.clone())
            {
                out.push((s.clone(), e.span));
            }
        });
        out
    }

    fn walk(&self, f: &mut impl FnMut(&Expr)) {
        f(self);
        match &self.kind {
            ExprKind::Neg(a) | ExprKind::Call(_, a) => a.walk(f),
            ExprKind::Binary(_, a, b) => {
                a.walk(f);
                b.walk(f);
            }
            _ => {}
        }
    }

    /// Evaluate with `f64` arithmetic; `None` names a missing symbol.
    pub fn eval(&self, env: &HashMap<String, f64>) -> Result<f64, String> {
        Ok(match &self.kind {
            ExprKind::Number(r) => r.to_f64().unwrap_or(f64::NAN),
            ExprKind::Symbol(s) => *env.get(s).ok_or_else(|| s.clone())?,
            ExprKind::Neg(a) => -a.eval(env)?,
            ExprKind::Binary(op, a, b) => {
                let (x, y) = (a.eval(env)?, b.eval(env)?);
                match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => x / y,
                    BinOp::Pow => pow_f64(x, y),
                }
            }
            ExprKind::Call(f, a) => apply_function(f, a.eval(env)?),
        })
    }
}

/// `x^y` that keeps integer powers exact in sign (`(-2)^3 = -8`).
pub fn pow_f64(x: f64, y: f64) -> f64 {
    if y.fract() == 0.0 && y.abs() < 64.0 {
        x.powi(y as i32)
    } else {
        x.powf(y)
    }
}

/// Apply one of [`FUNCTIONS`] to a float.
pub fn apply_function(f: &str, x: f64) -> f64 {
    match f {
        "sin" => x.sin(),
        "cos" => x.cos(),
        "tan" => x.tan(),
        "exp" => x.exp(),
        "log" => x.ln(),
        "sqrt" => x.sqrt(),
        _ => f64::NAN,
    }
}

/// Format a rational as `p/q` (or `p`).
pub fn fmt_rational(r: &BigRational) -> String {
    if r.denom().is_one() {
        r.numer().to_string()
    } else {
        format!("{}/{}", r.numer(), r.denom())
    }
}

/// The nearest simple rational to `r` (continued fraction, denominator at most `max_den`).
pub fn nearest_simple_rational(r: &BigRational, max_den: u64) -> BigRational {
    let x = r.to_f64().unwrap_or(0.0);
    let neg = x < 0.0;
    let x = x.abs();
    let (mut h0, mut h1, mut k0, mut k1) = (0i64, 1i64, 1i64, 0i64);
    let mut y = x;
    let mut best = BigRational::from_integer(BigInt::from(x.round() as i64));
    for _ in 0..32 {
        let a = y.floor() as i64;
        let h2 = a * h1 + h0;
        let k2 = a * k1 + k0;
        if k2 as u64 > max_den {
            break;
        }
        best = BigRational::new(BigInt::from(h2), BigInt::from(k2));
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        let frac = y - a as f64;
        if frac.abs() < 1e-12 {
            break;
        }
        y = 1.0 / frac;
    }
    if neg { -best } else { best }
}

impl fmt::Display for Expr {
    /// Fully parenthesised form in the same syntax (re-parsable, also by Symbolica).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ExprKind::Number(r) => {
                if r.denom().is_one() && !r.is_negative() {
                    write!(f, "{}", r.numer())
                } else {
                    write!(f, "({})", fmt_rational(r))
                }
            }
            ExprKind::Symbol(s) => write!(f, "{s}"),
            ExprKind::Neg(a) if matches!(a.kind, ExprKind::Binary(..)) => write!(f, "(-({a}))"),
            ExprKind::Neg(a) => write!(f, "(-{a})"),
            ExprKind::Binary(op, a, b) => {
                let o = match op {
                    BinOp::Add => '+',
                    BinOp::Sub => '-',
                    BinOp::Mul => '*',
                    BinOp::Div => '/',
                    BinOp::Pow => '^',
                };
                let wrap = |e: &Expr| matches!(e.kind, ExprKind::Binary(..));
                let l = if wrap(a) {
                    format!("({a})")
                } else {
                    a.to_string()
                };
                let r = if wrap(b) {
                    format!("({b})")
                } else {
                    b.to_string()
                };
                write!(f, "{l}{o}{r}")
            }
            ExprKind::Call(n, a) => write!(f, "{n}({a})"),
        }
    }
}

/// Random but reproducible sample values for the symbols `names` (seeded):
/// parameters in [0.6, 1.9], everything else in [−0.9, 0.9].
pub fn sample_point(
    names: impl IntoIterator<Item = String>,
    parameters: &[String],
    seed: u64,
) -> HashMap<String, f64> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64) / ((1u64 << 53) as f64)
    };
    names
        .into_iter()
        .map(|n| {
            let u = next();
            let v = if parameters.contains(&n) {
                0.6 + 1.3 * u
            } else {
                -0.9 + 1.8 * u
            };
            (n, v)
        })
        .collect()
}

/// Byte offset → 1-based (line, column) in `src`.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    // an offset inside a multi-byte character (a string with escapes) counts
    // from the character's start
    let mut offset = offset.min(src.len());
    while !src.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

impl Expr {
    /// The same expression with every number replaced by `f(number)`.
    pub fn map_numbers(&self, f: &impl Fn(&BigRational) -> BigRational) -> Expr {
        let kind = match &self.kind {
            ExprKind::Number(r) => ExprKind::Number(f(r)),
            ExprKind::Symbol(s) => ExprKind::Symbol(s.clone()),
            ExprKind::Neg(a) => ExprKind::Neg(Box::new(a.map_numbers(f))),
            ExprKind::Binary(op, a, b) => {
                ExprKind::Binary(*op, Box::new(a.map_numbers(f)), Box::new(b.map_numbers(f)))
            }
            ExprKind::Call(n, a) => ExprKind::Call(n.clone(), Box::new(a.map_numbers(f))),
        };
        Expr {
            kind,
            span: self.span,
        }
    }

    /// Whether any number literal is a decimal that is not a simple fraction
    /// (denominator above `max_den`).
    pub fn has_inexact_decimals(&self, max_den: u64) -> bool {
        let mut found = false;
        self.walk(&mut |e| {
            if let ExprKind::Number(r) = &e.kind
                && r.denom() > &BigInt::from(max_den)
            {
                found = true;
            }
        });
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_stay_exact() {
        let e = parse("0.17").unwrap();
        assert_eq!(
            e.kind,
            ExprKind::Number(BigRational::new(17.into(), 100.into()))
        );
    }

    #[test]
    fn precedence_and_power_sign() {
        let env: HashMap<String, f64> = [("x".to_string(), 2.0)].into();
        assert_eq!(parse("-x^2").unwrap().eval(&env).unwrap(), -4.0);
        assert_eq!(parse("x^-1").unwrap().eval(&env).unwrap(), 0.5);
        assert_eq!(parse("2^3^2").unwrap().eval(&env).unwrap(), 512.0);
        assert_eq!(parse("1-2-3").unwrap().eval(&env).unwrap(), -4.0);
        assert_eq!(parse("8/2/2").unwrap().eval(&env).unwrap(), 2.0);
    }

    #[test]
    fn display_reparses_to_the_same_value() {
        let env: HashMap<String, f64> = [
            ("x".to_string(), 0.7),
            ("y".to_string(), -1.3),
            ("h".to_string(), 2.1),
        ]
        .into();
        for src in [
            "-(x + y)/h",
            "-(x - y)^2",
            "x - (y - h)",
            "-x^-2*(y + 1)",
            "2^-(x + 1)",
            "-(-(x*y))",
            "x/(y*h)",
            "-0.17*(x - y)^3",
        ] {
            let e = parse(src).unwrap();
            let again = parse(&e.to_string()).unwrap();
            let (a, b) = (e.eval(&env).unwrap(), again.eval(&env).unwrap());
            assert!(
                (a - b).abs() < 1e-12 * (1.0 + a.abs()),
                "{src} -> {e}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn errors_carry_offsets() {
        assert_eq!(parse("x + * y").unwrap_err().offset, 4);
        assert_eq!(parse("sinh(x)").unwrap_err().offset, 0);
        assert_eq!(parse("(x").unwrap_err().offset, 2);
        assert_eq!(parse("x $").unwrap_err().offset, 2);
    }

    #[test]
    fn nearest_rationals() {
        let r = |p: i64, q: i64| BigRational::new(p.into(), q.into());
        assert_eq!(nearest_simple_rational(&r(17, 100), 12), r(1, 6));
        assert_eq!(nearest_simple_rational(&r(33, 100), 12), r(1, 3));
        assert_eq!(nearest_simple_rational(&r(-1, 2), 12), r(-1, 2));
    }

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("ab", 0), (1, 1));
    }
}
