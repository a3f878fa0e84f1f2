//! The plain expression syntax of model files.
//!
//! `+ - * / ^`, parentheses, unary minus, decimal and integer literals (kept
//! exact: `0.17` is the rational `17/100`), identifiers and the functions
//! `sin cos tan exp log sqrt`. Every node carries its byte span in the source
//! string, so that later stages can report `line:column`.

pub mod dual;
mod parse;

pub use parse::{SyntaxError, line_col, parse};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};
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

/// Why an expression has no numeric value.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvalError {
    /// A symbol has no value.
    #[error("no value for '{0}'")]
    Unbound(String),
    /// A function the evaluator does not know.
    #[error("{0}()")]
    UnknownFunction(String),
    /// A function called with the wrong number of arguments.
    #[error("{name} with {arity} arguments")]
    Arity {
        /// The function.
        name: String,
        /// Arguments given.
        arity: usize,
    },
    /// A number that is not a rational.
    #[error("not a rational number: {0}")]
    NotRational(String),
}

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
    pub fn eval(&self, env: &HashMap<String, f64>) -> Result<f64, EvalError> {
        Ok(match &self.kind {
            ExprKind::Number(r) => r.to_f64().unwrap_or(f64::NAN),
            ExprKind::Symbol(s) => *env.get(s).ok_or_else(|| EvalError::Unbound(s.clone()))?,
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

/// An expression is written as its text ([`fmt::Display`], which parses
/// back to the same value) in JSON documents.
impl serde::Serialize for Expr {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Expr {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Expr, D::Error> {
        let text = String::deserialize(d)?;
        parse(&text).map_err(|e| serde::de::Error::custom(format!("'{text}': {}", e.message)))
    }
}

impl schemars::JsonSchema for Expr {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Expr".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "string",
            "description": "An expression in model-file syntax (numbers, parameter names, + - * / ^, sin cos tan exp log sqrt, pi)."
        })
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
