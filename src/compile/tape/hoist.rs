//! Hoisting: the operations that read only constants and the fixed inputs
//! (a system's parameters) move to a prelude, run once when a register file
//! is made, not on every evaluation.

use super::Op;
use super::fuse::{check, operands, remap};

/// Partition `ops` (operation k writes register `base + k`) into the prelude
/// and the rest, each in its original order, and renumber. `leaf_fixed`
/// says which registers below `base` (inputs, constants) are fixed. Returns
/// the operations, the prelude's length and the outputs renumbered.
pub(super) fn hoist(
    base: u32,
    ops: Vec<Op>,
    outputs: Vec<u32>,
    leaf_fixed: impl Fn(u32) -> bool,
) -> (Vec<Op>, usize, Vec<u32>) {
    let n = ops.len();
    let mut fixed = vec![false; n];
    for k in 0..n {
        fixed[k] = match ops[k] {
            // written by the `SinCos` before it
            Op::Skip => fixed[k - 1],
            op => operands(&op).iter().all(|&r| {
                if r < base {
                    leaf_fixed(r)
                } else {
                    fixed[(r - base) as usize]
                }
            }),
        };
    }
    let order: Vec<usize> = (0..n)
        .filter(|&k| fixed[k])
        .chain((0..n).filter(|&k| !fixed[k]))
        .collect();
    let mut map = vec![0u32; n];
    for (p, &k) in order.iter().enumerate() {
        map[k] = base + p as u32;
    }
    let place = |r: u32| {
        if r < base {
            r
        } else {
            map[(r - base) as usize]
        }
    };
    let out: Vec<Op> = order.iter().map(|&k| remap(ops[k], place)).collect();
    check(base, &out);
    let prelude = fixed.iter().filter(|f| **f).count();
    (out, prelude, outputs.into_iter().map(place).collect())
}
