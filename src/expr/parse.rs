//! The parser of the expression syntax: a tokenizer and a precedence-climbing
//! parser (`^` right-associative and above unary minus, then `*` `/`, then
//! `+` `-`), with bounded nesting on a growable stack, long flat chains built
//! as balanced trees, and errors at byte offsets.

use super::*;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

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
