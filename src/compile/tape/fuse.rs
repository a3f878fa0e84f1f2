//! A peephole pass over a built tape: a product used once, by a sum or a
//! difference, becomes one fused operation (a·b + c, a·b − c, a − b·c: one
//! dispatch instead of two); sin and cos of one argument become one
//! `sin_cos`; registers are renumbered without the operations fused away.

use super::Op;
use std::collections::HashMap;

pub(super) fn operands(op: &Op) -> Vec<u32> {
    match *op {
        Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) | Op::Pow(a, b) => {
            vec![a, b]
        }
        Op::MulAdd(a, b, c) | Op::MulSub(a, b, c) | Op::SubMul(a, b, c) | Op::Lin(a, b, c, _) => {
            vec![a, b, c]
        }
        Op::Neg(a)
        | Op::Powi(a, _)
        | Op::Sqrt(a)
        | Op::Sin(a)
        | Op::Cos(a)
        | Op::SinCos(a)
        | Op::Tan(a)
        | Op::Exp(a)
        | Op::Log(a) => vec![a],
        Op::Skip => vec![],
    }
}

pub(super) fn remap(op: Op, f: impl Fn(u32) -> u32) -> Op {
    match op {
        Op::Add(a, b) => Op::Add(f(a), f(b)),
        Op::Sub(a, b) => Op::Sub(f(a), f(b)),
        Op::Mul(a, b) => Op::Mul(f(a), f(b)),
        Op::Div(a, b) => Op::Div(f(a), f(b)),
        Op::Pow(a, b) => Op::Pow(f(a), f(b)),
        Op::MulAdd(a, b, c) => Op::MulAdd(f(a), f(b), f(c)),
        Op::MulSub(a, b, c) => Op::MulSub(f(a), f(b), f(c)),
        Op::SubMul(a, b, c) => Op::SubMul(f(a), f(b), f(c)),
        Op::Lin(a, b, c, s) => Op::Lin(f(a), f(b), f(c), s),
        Op::Neg(a) => Op::Neg(f(a)),
        Op::Powi(a, k) => Op::Powi(f(a), k),
        Op::Sqrt(a) => Op::Sqrt(f(a)),
        Op::Sin(a) => Op::Sin(f(a)),
        Op::Cos(a) => Op::Cos(f(a)),
        Op::SinCos(a) => Op::SinCos(f(a)),
        Op::Tan(a) => Op::Tan(f(a)),
        Op::Exp(a) => Op::Exp(f(a)),
        Op::Log(a) => Op::Log(f(a)),
        Op::Skip => Op::Skip,
    }
}

/// Fuse and renumber `ops` (operation k writes register `base + k`).
pub(super) fn fuse(base: u32, ops: Vec<Op>, outputs: Vec<u32>) -> (Vec<Op>, Vec<u32>) {
    let n = ops.len();
    let index = |r: u32| (r >= base).then(|| (r - base) as usize);
    let mut uses = vec![0usize; n];
    for r in ops.iter().flat_map(operands).chain(outputs.iter().copied()) {
        if let Some(i) = index(r) {
            uses[i] += 1;
        }
    }
    let mut dead = vec![false; n];
    let mut fused = ops.clone();
    for k in 0..n {
        let product = |r: u32, dead: &mut Vec<bool>| -> Option<(u32, u32)> {
            let i = index(r)?;
            match ops[i] {
                Op::Mul(p, q) if uses[i] == 1 && !dead[i] => {
                    dead[i] = true;
                    Some((p, q))
                }
                _ => None,
            }
        };
        fused[k] = match ops[k] {
            Op::Add(x, y) => match product(x, &mut dead) {
                Some((p, q)) => Op::MulAdd(p, q, y),
                None => match product(y, &mut dead) {
                    Some((p, q)) => Op::MulAdd(p, q, x),
                    None => ops[k],
                },
            },
            Op::Sub(x, y) => match product(x, &mut dead) {
                Some((p, q)) => Op::MulSub(p, q, y),
                None => match product(y, &mut dead) {
                    Some((p, q)) => Op::SubMul(x, p, q),
                    None => ops[k],
                },
            },
            op => op,
        };
    }
    // sin and cos of the same argument
    let mut sin_of: HashMap<u32, usize> = HashMap::new();
    let mut cos_of: HashMap<u32, usize> = HashMap::new();
    for (k, op) in fused.iter().enumerate() {
        match *op {
            Op::Sin(a) => {
                sin_of.entry(a).or_insert(k);
            }
            Op::Cos(a) => {
                cos_of.entry(a).or_insert(k);
            }
            _ => {}
        }
    }
    let mut map = vec![u32::MAX; n];
    let mut out: Vec<Op> = Vec::with_capacity(n);
    let placed = |r: u32, map: &[u32]| {
        if r < base {
            r
        } else {
            map[(r - base) as usize]
        }
    };
    for k in 0..n {
        if dead[k] || map[k] != u32::MAX {
            continue;
        }
        let pair = match fused[k] {
            Op::Sin(a) | Op::Cos(a) => sin_of.get(&a).zip(cos_of.get(&a)).map(|(s, c)| (a, *s, *c)),
            _ => None,
        };
        let at = base + out.len() as u32;
        match pair {
            Some((a, s, c)) => {
                out.push(Op::SinCos(placed(a, &map)));
                out.push(Op::Skip);
                map[s] = at;
                map[c] = at + 1;
            }
            None => {
                out.push(remap(fused[k], |r| placed(r, &map)));
                map[k] = at;
            }
        }
    }
    let outputs = outputs.into_iter().map(|r| placed(r, &map)).collect();
    check(base, &out);
    (out, outputs)
}

/// Every arithmetic operation as one `Lin` (±a·b ± c), exactly: x + y as
/// x·1 + y, x − y as −(y·1) + x, x·y as x·y + (−0), −x as −(x·1) + (−0)
/// (−0 the sum's identity: x + (−0) = x for every x, ±0 included), given
/// the registers holding 1 and −0. One operation each, renumbering none.
pub(super) fn lower(ops: &mut [Op], one: u32, minus_zero: u32) {
    for op in ops.iter_mut() {
        *op = match *op {
            Op::Add(a, b) => Op::Lin(a, one, b, 0),
            Op::Sub(a, b) => Op::Lin(b, one, a, 1),
            Op::Mul(a, b) => Op::Lin(a, b, minus_zero, 0),
            Op::Neg(a) => Op::Lin(a, one, minus_zero, 1),
            Op::MulAdd(a, b, c) => Op::Lin(a, b, c, 0),
            Op::MulSub(a, b, c) => Op::Lin(a, b, c, 2),
            Op::SubMul(a, b, c) => Op::Lin(b, c, a, 1),
            other => other,
        };
    }
}

/// Every operand names a register below its operation's own: what lets
/// `Tape::run` read registers without bounds checks.
pub(super) fn check(base: u32, ops: &[Op]) {
    for (k, op) in ops.iter().enumerate() {
        for r in operands(op) {
            assert!(r < base + k as u32, "tape operation {k} reads register {r}");
        }
    }
}
