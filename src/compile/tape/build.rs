//! Compiling an expression tree to tape operations: hash-consing, constant
//! folding, integer powers as multiplications or `powi`, square roots, and
//! products and sums with their fixed factors and terms gathered (so that
//! the hoisting pass computes those once).

use super::{Op, Tape, TapeError};
use crate::expr::{BinOp, Expr, ExprKind, FUNCTIONS};
use num_traits::{Signed, ToPrimitive};
use std::collections::HashMap;

pub(super) struct Builder {
    pub(super) names: HashMap<String, u32>,
    pub(super) consts: Vec<f64>,
    pub(super) const_index: HashMap<u64, u32>,
    pub(super) ops: Vec<Op>,
    pub(super) op_index: HashMap<Op, u32>,
    pub(super) inputs: usize,
    /// Inputs `fixed_from..inputs` are fixed.
    pub(super) fixed_from: usize,
    /// Whether each operation reads only constants and fixed inputs.
    pub(super) fixed_ops: Vec<bool>,
    pub(super) what: String,
}

impl Builder {
    /// The register of a constant (consts come after the inputs).
    fn constant(&mut self, v: f64) -> Reg {
        Reg::Const(v)
    }

    pub(super) fn reg(&mut self, r: Reg) -> u32 {
        match r {
            Reg::At(i) => i,
            Reg::Const(v) => {
                if let Some(i) = self.const_index.get(&v.to_bits()) {
                    return *i;
                }
                let i = self.consts.len() as u32;
                self.consts.push(v);
                // provisional: consts are renumbered after the inputs at the end
                let id = CONST_FLAG | i;
                self.const_index.insert(v.to_bits(), id);
                id
            }
        }
    }

    fn push(&mut self, op: Op) -> Reg {
        if let Some(i) = self.op_index.get(&op) {
            return Reg::At(*i);
        }
        let i = OP_FLAG | self.ops.len() as u32;
        let fixed = super::fuse::operands(&op)
            .into_iter()
            .all(|r| self.is_fixed(Reg::At(r)));
        self.ops.push(op);
        self.fixed_ops.push(fixed);
        self.op_index.insert(op, i);
        Reg::At(i)
    }

    /// Whether `r` depends on constants and fixed inputs only.
    fn is_fixed(&self, r: Reg) -> bool {
        match r {
            Reg::Const(_) => true,
            Reg::At(i) if i & OP_FLAG != 0 => self.fixed_ops[(i & !OP_FLAG) as usize],
            Reg::At(i) => i & CONST_FLAG != 0 || i as usize >= self.fixed_from,
        }
    }

    fn mul(&mut self, a: Reg, b: Reg) -> Reg {
        self.binary(a, b, |x, y| x * y, Op::Mul)
    }

    /// A product: its factors (through nested products) with fixed and
    /// varying ones both present become v₁·(v₂·(…·(vₙ·K))), K the product
    /// of the fixed ones; otherwise the product as written.
    fn product(&mut self, a: &Expr, b: &Expr) -> Result<Reg, TapeError> {
        let mut leaves = Vec::new();
        factors(a, &mut leaves);
        factors(b, &mut leaves);
        let mut fixed = Vec::new();
        let mut varying = Vec::new();
        for e in leaves {
            let r = self.expr(e)?;
            if self.is_fixed(r) {
                fixed.push(r);
            } else {
                varying.push(r);
            }
        }
        if fixed.is_empty() || varying.is_empty() {
            // the product as written, from the factors compiled once (each
            // compiled again here would cost twice per level of nesting)
            let mut regs = fixed.into_iter().chain(varying);
            let a = self.rebuild(a, &mut regs);
            let b = self.rebuild(b, &mut regs);
            return Ok(self.mul(a, b));
        }
        let mut k = fixed[0];
        for f in &fixed[1..] {
            k = self.mul(k, *f);
        }
        let mut acc = k;
        for v in varying.iter().rev() {
            acc = self.mul(*v, acc);
        }
        Ok(acc)
    }

    /// `e`'s product tree over its factors' registers, taken in order.
    fn rebuild(&mut self, e: &Expr, regs: &mut impl Iterator<Item = Reg>) -> Reg {
        match &e.kind {
            ExprKind::Binary(BinOp::Mul, a, b) => {
                let a = self.rebuild(a, regs);
                let b = self.rebuild(b, regs);
                self.mul(a, b)
            }
            _ => regs.next().expect("one register per factor"),
        }
    }

    /// A sum or difference: its terms along the left (as `a + b - c`
    /// parses), with two fixed terms or more and a varying one, become the
    /// varying terms in order plus the fixed ones summed; otherwise the
    /// terms in order.
    fn sum(&mut self, e: &Expr) -> Result<Reg, TapeError> {
        let mut leaves = Vec::new();
        terms(e, true, &mut leaves);
        let mut compiled = Vec::with_capacity(leaves.len());
        for (plus, t) in leaves {
            let r = self.expr(t)?;
            compiled.push((plus, r, self.is_fixed(r)));
        }
        let fixed = compiled.iter().filter(|t| t.2).count();
        let add = |b: &mut Self, acc: Option<Reg>, (plus, r): (bool, Reg)| {
            Some(match (acc, plus) {
                (None, true) => r,
                (None, false) => b.unary(r, |x| -x, Op::Neg),
                (Some(a), true) => b.binary(a, r, |x, y| x + y, Op::Add),
                (Some(a), false) => b.binary(a, r, |x, y| x - y, Op::Sub),
            })
        };
        let mut acc = None;
        if fixed < 2 || fixed == compiled.len() {
            for (plus, r, _) in compiled {
                acc = add(self, acc, (plus, r));
            }
        } else {
            let mut k = None;
            for (plus, r, _) in compiled.iter().filter(|t| t.2) {
                k = add(self, k, (*plus, *r));
            }
            for (plus, r, _) in compiled.iter().filter(|t| !t.2) {
                acc = add(self, acc, (*plus, *r));
            }
            acc = add(self, acc, (true, k.expect("two fixed terms")));
        }
        Ok(acc.expect("a sum has terms"))
    }

    fn unary(&mut self, a: Reg, f: fn(f64) -> f64, op: fn(u32) -> Op) -> Reg {
        match a {
            Reg::Const(x) => self.constant(f(x)),
            _ => {
                let a = self.reg(a);
                self.push(op(a))
            }
        }
    }

    fn binary(&mut self, a: Reg, b: Reg, f: fn(f64, f64) -> f64, op: fn(u32, u32) -> Op) -> Reg {
        match (a, b) {
            (Reg::Const(x), Reg::Const(y)) => self.constant(f(x, y)),
            _ => {
                let (a, b) = (self.reg(a), self.reg(b));
                self.push(op(a, b))
            }
        }
    }

    fn power(&mut self, base: Reg, e: &Expr) -> Result<Reg, TapeError> {
        // a rational exponent known at compile time: integer powers and square roots
        let exact = match &e.kind {
            ExprKind::Number(r) => Some(r.clone()),
            ExprKind::Neg(inner) => match &inner.kind {
                ExprKind::Number(r) => Some(-r.clone()),
                _ => None,
            },
            _ => None,
        };
        if let Some(r) = exact {
            if r.is_integer()
                && let Some(k) = r.to_integer().to_i32()
            {
                return Ok(match k {
                    0 => self.constant(1.0),
                    1 => base,
                    2 => self.binary(base, base, |x, y| x * y, Op::Mul),
                    k => self.unary_powi(base, k),
                });
            }
            if r.abs() == num_rational::BigRational::new(1.into(), 2.into()) {
                let s = self.unary(base, f64::sqrt, Op::Sqrt);
                return Ok(if r.is_positive() {
                    s
                } else {
                    let one = self.constant(1.0);
                    self.binary(one, s, |x, y| x / y, Op::Div)
                });
            }
        }
        let e = self.expr(e)?;
        Ok(self.binary(base, e, crate::expr::pow_f64, Op::Pow))
    }

    fn unary_powi(&mut self, base: Reg, k: i32) -> Reg {
        match base {
            Reg::Const(x) => self.constant(x.powi(k)),
            _ => {
                let a = self.reg(base);
                self.push(Op::Powi(a, k))
            }
        }
    }

    pub(super) fn expr(&mut self, e: &Expr) -> Result<Reg, TapeError> {
        Ok(match &e.kind {
            ExprKind::Number(r) => self.constant(r.to_f64().unwrap_or(f64::NAN)),
            ExprKind::Symbol(s) => match self.names.get(s) {
                Some(i) => Reg::At(*i),
                None if s == "pi" => self.constant(std::f64::consts::PI),
                None => {
                    return Err(TapeError::UnknownSymbol {
                        what: self.what.clone(),
                        symbol: s.clone(),
                    });
                }
            },
            ExprKind::Neg(a) => {
                let a = self.expr(a)?;
                self.unary(a, |x| -x, Op::Neg)
            }
            ExprKind::Binary(BinOp::Pow, a, b) => {
                let a = self.expr(a)?;
                self.power(a, b)?
            }
            ExprKind::Binary(BinOp::Add | BinOp::Sub, _, _) => self.sum(e)?,
            ExprKind::Binary(BinOp::Mul, a, b) => self.product(a, b)?,
            ExprKind::Binary(BinOp::Div, a, b) => {
                let (a, b) = (self.expr(a)?, self.expr(b)?);
                self.binary(a, b, |x, y| x / y, Op::Div)
            }
            ExprKind::Call(f, a) => {
                let a = self.expr(a)?;
                let (g, op): Unary = match f.as_str() {
                    "sin" => (f64::sin, Op::Sin),
                    "cos" => (f64::cos, Op::Cos),
                    "tan" => (f64::tan, Op::Tan),
                    "exp" => (f64::exp, Op::Exp),
                    "log" => (f64::ln, Op::Log),
                    "sqrt" => (f64::sqrt, Op::Sqrt),
                    _ => {
                        debug_assert!(!FUNCTIONS.contains(&f.as_str()));
                        return Err(TapeError::UnknownFunction {
                            what: self.what.clone(),
                            name: f.clone(),
                        });
                    }
                };
                self.unary(a, g, op)
            }
        })
    }
}

/// The factors of a product, through nested products.
fn factors<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match &e.kind {
        ExprKind::Binary(BinOp::Mul, a, b) => {
            factors(a, out);
            factors(b, out);
        }
        _ => out.push(e),
    }
}

/// The terms of a sum along its left operands, with their signs (`true`:
/// added).
fn terms<'e>(e: &'e Expr, plus: bool, out: &mut Vec<(bool, &'e Expr)>) {
    match &e.kind {
        ExprKind::Binary(BinOp::Add, a, b) => {
            terms(a, plus, out);
            out.push((plus, b));
        }
        ExprKind::Binary(BinOp::Sub, a, b) => {
            terms(a, plus, out);
            out.push((!plus, b));
        }
        _ => out.push((plus, e)),
    }
}

/// A function of one argument: its value at a constant, and its operation.
type Unary = (fn(f64) -> f64, fn(u32) -> Op);

/// A value during compilation: a register, or a constant not yet placed.
#[derive(Clone, Copy, Debug)]
pub(super) enum Reg {
    At(u32),
    Const(f64),
}

const CONST_FLAG: u32 = 1 << 30;
const OP_FLAG: u32 = 1 << 31;

impl Builder {
    /// Renumber: inputs, then constants, then operations.
    pub(super) fn finish(mut self, outputs: Vec<u32>) -> Tape {
        // the constants the lowering to `Lin` reads
        let one = self.reg(Reg::Const(1.0)) & !CONST_FLAG;
        let minus_zero = self.reg(Reg::Const(-0.0)) & !CONST_FLAG;
        let (ni, nc) = (self.inputs as u32, self.consts.len() as u32);
        let place = |r: u32| -> u32 {
            if r & OP_FLAG != 0 {
                ni + nc + (r & !OP_FLAG)
            } else if r & CONST_FLAG != 0 {
                ni + (r & !CONST_FLAG)
            } else {
                r
            }
        };
        let ops = self
            .ops
            .iter()
            .map(|op| super::fuse::remap(*op, place))
            .collect();
        let base = ni + nc;
        let (ops, outputs) = super::fuse::fuse(base, ops, outputs.into_iter().map(place).collect());
        let fixed_from = self.fixed_from as u32;
        let (mut ops, prelude, outputs) =
            super::hoist::hoist(base, ops, outputs, |r| r >= fixed_from);
        super::fuse::lower(&mut ops, ni + one, ni + minus_zero);
        Tape {
            inputs: self.inputs,
            fixed_from: self.fixed_from,
            consts: self.consts,
            ops,
            prelude,
            outputs,
            native: None,
        }
    }
}
