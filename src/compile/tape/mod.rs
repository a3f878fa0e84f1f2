//! A register machine for straight-line formulas: the portable evaluator.
//!
//! A [`Tape`] is compiled from formulas in the model-file syntax (parsed by
//! [`crate::expr`], no Symbolica): named inputs, named temporaries in
//! dependency order, outputs. Every operation writes one register of a flat
//! `f64` array, in the order of the tape; equal subtrees share a register
//! (hash-consing), constants are folded, integer powers become
//! multiplications or `powi`. The trailing inputs may be *fixed* (a system's
//! parameters): what depends on them alone is computed once, when a
//! register file is made ([`Tape::registers`]), and products and sums bring
//! their fixed factors and terms together so that it can be. Evaluating
//! needs no allocation and no lock, so a tape serves any number of threads
//! (each with its own [`Registers`]).
//!
//! [`Tape::run`] runs the tape's machine code (`jit`, compiled with the
//! tape unless [`crate::compile::interpret_only`] is set, as the command line does with
//! `PENDULA_INTERPRET`, or the host has no Cranelift back end) or else
//! interprets it (`exec`): the two agree bit for bit.

mod build;
mod fuse;
mod hoist;
mod jit;

use build::Builder;
use std::collections::HashMap;

/// One operation on registers; operation k writes register `base + k`
/// (`SinCos` writes k and k + 1, the following `Skip` nothing). The tape
/// is built with the arithmetic operations below `Lin` and run with each
/// of them lowered to one `Lin` (`fuse::lower`): the evaluation loop then
/// takes the same branch for nearly every operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Op {
    /// ±(a·b) ± c: bit 0 of the flags negates the product, bit 1 the sum's
    /// second term.
    Lin(u32, u32, u32, u8),
    Add(u32, u32),
    /// a·b + c
    MulAdd(u32, u32, u32),
    /// a·b − c
    MulSub(u32, u32, u32),
    /// a − b·c
    SubMul(u32, u32, u32),
    SinCos(u32),
    Skip,
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Powi(u32, i32),
    Pow(u32, u32),
    Sqrt(u32),
    Sin(u32),
    Cos(u32),
    Tan(u32),
    Exp(u32),
    Log(u32),
}

/// The signs of a `Lin`'s product and second term, by its flags.
const SIGNS: [[f64; 2]; 4] = [[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]];

/// Why formulas could not be compiled.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TapeError {
    /// A formula does not parse.
    #[error("{what}: '{text}' does not parse: {message}")]
    Syntax {
        /// Which formula.
        what: String,
        /// Its text.
        text: String,
        /// The parser's message.
        message: String,
    },
    /// A formula names what is neither an input nor an earlier temporary.
    #[error("{what}: '{symbol}' is neither an input nor an earlier temporary")]
    UnknownSymbol {
        /// Which formula.
        what: String,
        /// The symbol.
        symbol: String,
    },
    /// A function the tape does not know.
    #[error("{what}: unknown function {name}()")]
    UnknownFunction {
        /// Which formula.
        what: String,
        /// The function.
        name: String,
    },
}

/// Compiled formulas: inputs, constants, then one register per operation.
#[derive(Clone, Debug)]
pub struct Tape {
    inputs: usize,
    /// Inputs `fixed_from..inputs` are fixed.
    fixed_from: usize,
    consts: Vec<f64>,
    ops: Vec<Op>,
    /// `ops[..prelude]` read only constants and fixed inputs.
    prelude: usize,
    outputs: Vec<u32>,
    /// The tape as machine code, where the host has a Cranelift back end.
    native: Option<std::sync::Arc<jit::Jit>>,
}

/// The register file of one evaluation thread.
#[derive(Clone, Debug)]
pub struct Registers(Vec<f64>);

impl Tape {
    /// Compile `outputs` over `inputs`, the last `fixed` of them fixed per
    /// register file, with `temps` (name, formula) bound in order: each
    /// formula may use the inputs and earlier temporaries.
    pub fn compile(
        inputs: &[String],
        fixed: usize,
        temps: &[(String, String)],
        outputs: &[String],
    ) -> Result<Tape, TapeError> {
        Self::build(inputs, fixed, temps, outputs, true)
    }

    /// As [`Tape::compile`], without machine code: interpreted.
    pub fn compile_interpreted(
        inputs: &[String],
        fixed: usize,
        temps: &[(String, String)],
        outputs: &[String],
    ) -> Result<Tape, TapeError> {
        Self::build(inputs, fixed, temps, outputs, false)
    }

    fn build(
        inputs: &[String],
        fixed: usize,
        temps: &[(String, String)],
        outputs: &[String],
        native: bool,
    ) -> Result<Tape, TapeError> {
        assert!(
            fixed <= inputs.len(),
            "{fixed} fixed of {} inputs",
            inputs.len()
        );
        let mut b = Builder {
            names: inputs
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i as u32))
                .collect(),
            consts: Vec::new(),
            const_index: HashMap::new(),
            ops: Vec::new(),
            op_index: HashMap::new(),
            inputs: inputs.len(),
            fixed_from: inputs.len() - fixed,
            fixed_ops: Vec::new(),
            what: String::new(),
        };
        let parse = |what: &str, text: &str| {
            crate::expr::parse(text).map_err(|e| TapeError::Syntax {
                what: what.to_string(),
                text: text.to_string(),
                message: e.message,
            })
        };
        for (name, text) in temps {
            let e = parse(name, text)?;
            b.what = name.clone();
            let r = b.expr(&e)?;
            let r = b.reg(r);
            b.names.insert(name.clone(), r);
        }
        let mut out = Vec::with_capacity(outputs.len());
        for (i, text) in outputs.iter().enumerate() {
            let what = format!("output {i}");
            let e = parse(&what, text)?;
            b.what = what.clone();
            let r = b.expr(&e)?;
            out.push(b.reg(r));
        }
        let mut tape = b.finish(out);
        if native && !crate::compile::interpreted_only() {
            // a host without a back end runs the interpreter
            tape.native = jit::compile(&tape).ok().map(std::sync::Arc::new);
        }
        Ok(tape)
    }
}

impl Tape {
    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Whether output `i` is the constant zero (known when compiled).
    pub fn output_is_zero(&self, i: usize) -> bool {
        let r = self.outputs[i] as usize;
        (self.inputs..self.inputs + self.consts.len()).contains(&r)
            && self.consts[r - self.inputs] == 0.0
    }

    /// A register file for this tape with the fixed inputs set to `fixed`
    /// (and what depends on them alone computed), constants in place, the
    /// other inputs zero.
    pub fn registers(&self, fixed: &[f64]) -> Registers {
        assert_eq!(fixed.len(), self.inputs - self.fixed_from, "fixed inputs");
        let mut r = vec![0.0; self.inputs + self.consts.len() + self.ops.len()];
        r[self.fixed_from..self.inputs].copy_from_slice(fixed);
        r[self.inputs..self.inputs + self.consts.len()].copy_from_slice(&self.consts);
        self.exec(&mut r, 0..self.prelude);
        Registers(r)
    }

    /// Set inputs `at..at + values.len()`, below the fixed ones.
    pub fn set_inputs(&self, regs: &mut Registers, at: usize, values: &[f64]) {
        assert!(at + values.len() <= self.fixed_from, "a fixed input set");
        regs.0[at..at + values.len()].copy_from_slice(values);
    }

    /// Whether [`Tape::run`] runs machine code (else the interpreter).
    pub fn is_native(&self) -> bool {
        self.native.is_some()
    }

    /// This tape without its machine code: [`Tape::run`] interprets.
    pub fn interpreted(&self) -> Tape {
        Tape {
            native: None,
            ..self.clone()
        }
    }

    /// Run the tape on the inputs already set and write the outputs.
    pub fn run(&self, regs: &mut Registers, out: &mut [f64]) {
        if let Some(native) = &self.native {
            let r = &regs.0;
            self.check(r, out);
            let varying = &r[..self.fixed_from];
            let x0 = varying.first().copied().unwrap_or(0.0);
            // SAFETY: `check`ed, and `varying[1..]` holds the inputs after
            // the first below the fixed ones
            unsafe { native.call(r, x0, varying.get(1..).unwrap_or(&[]), out) };
            return;
        }
        self.interpret(regs, out);
    }

    /// Run with the varying inputs `(x0, rest)` given here, not set in the
    /// register file (`rest` the inputs 1, 2, … below the fixed ones).
    pub fn run_with(&self, regs: &mut Registers, x0: f64, rest: &[f64], out: &mut [f64]) {
        assert_eq!(rest.len() + 1, self.fixed_from, "varying inputs");
        if let Some(native) = &self.native {
            self.check(&regs.0, out);
            // SAFETY: `check`ed, and `rest` holds every varying input after
            // the first (asserted)
            unsafe { native.call(&regs.0, x0, rest, out) };
            return;
        }
        regs.0[0] = x0;
        regs.0[1..self.fixed_from].copy_from_slice(rest);
        self.interpret(regs, out);
    }

    /// That `r` is this tape's register file and `out` holds every output.
    fn check(&self, r: &[f64], out: &[f64]) {
        assert_eq!(r.len(), self.inputs + self.consts.len() + self.ops.len());
        assert!(out.len() >= self.outputs.len(), "too few outputs");
    }

    fn interpret(&self, regs: &mut Registers, out: &mut [f64]) {
        let r = regs.0.as_mut_slice();
        self.exec(r, self.prelude..self.ops.len());
        for (o, i) in out.iter_mut().zip(&self.outputs) {
            *o = r[*i as usize];
        }
    }

    /// Run `ops[range]`.
    fn exec(&self, r: &mut [f64], range: std::ops::Range<usize>) {
        assert_eq!(r.len(), self.inputs + self.consts.len() + self.ops.len());
        let base = self.inputs + self.consts.len();
        // every operand names a register below the op's own (checked when the
        // tape was built, `fuse::check`), and every op's own register is in
        // the file (asserted above), so the reads and writes stay in bounds
        let get = |r: &[f64], i: u32| unsafe { *r.get_unchecked(i as usize) };
        let start = range.start;
        for (i, op) in self.ops[range].iter().enumerate() {
            let k = start + i;
            let v = match *op {
                Op::Lin(a, b, c, flags) => {
                    // multiplying by ±1 is exact
                    let [sp, sc] = SIGNS[usize::from(flags & 3)];
                    sp * (get(r, a) * get(r, b)) + sc * get(r, c)
                }
                Op::Add(..)
                | Op::Sub(..)
                | Op::Mul(..)
                | Op::MulAdd(..)
                | Op::MulSub(..)
                | Op::SubMul(..)
                | Op::Neg(..) => unreachable!("lowered to Lin when the tape was built"),
                Op::Div(a, b) => get(r, a) / get(r, b),
                Op::Powi(a, n) => get(r, a).powi(n),
                Op::Pow(a, b) => crate::expr::pow_f64(get(r, a), get(r, b)),
                Op::Sqrt(a) => get(r, a).sqrt(),
                Op::Sin(a) => get(r, a).sin(),
                Op::Cos(a) => get(r, a).cos(),
                Op::SinCos(a) => {
                    let (s, c) = get(r, a).sin_cos();
                    // the `Skip` after a `SinCos` owns register base + k + 1
                    unsafe { *r.get_unchecked_mut(base + k + 1) = c };
                    s
                }
                Op::Skip => continue,
                Op::Tan(a) => get(r, a).tan(),
                Op::Exp(a) => get(r, a).exp(),
                Op::Log(a) => get(r, a).ln(),
            };
            unsafe { *r.get_unchecked_mut(base + k) = v };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_tape_evaluates_what_the_expression_evaluates() {
        let inputs = names(&["t", "x", "y", "a"]);
        let temps = vec![
            ("c0".to_string(), "sin(x)*cos(t)".to_string()),
            ("c1".to_string(), "(x + y)^2 - 1/6*a*x^3".to_string()),
        ];
        let outputs = names(&[
            "c0 + c1/(1 + y^2)",
            "sqrt(1 + a^2)^-1 + exp(-x)*log(2 + y) - tan(x/3)",
            "(x + y)^2 + 2^3 + pi",
            "a^(3/2) - x^-2",
        ]);
        let tape = Tape::compile(&inputs, 1, &temps, &outputs).unwrap();
        let values = [0.3, -0.7, 1.9, 0.8];
        let mut regs = tape.registers(&values[3..]);
        tape.set_inputs(&mut regs, 0, &values[..3]);
        let mut out = [0.0; 4];
        tape.run(&mut regs, &mut out);
        let mut env: HashMap<String, f64> = inputs.iter().cloned().zip(values).collect();
        for (n, t) in &temps {
            let v = crate::expr::parse(t).unwrap().eval(&env).unwrap();
            env.insert(n.clone(), v);
        }
        env.insert("pi".into(), std::f64::consts::PI);
        for (i, t) in outputs.iter().enumerate() {
            let want = crate::expr::parse(t).unwrap().eval(&env).unwrap();
            assert!(
                (out[i] - want).abs() <= 1e-14 * (1.0 + want.abs()),
                "{t}: {} vs {want}",
                out[i]
            );
        }
        // x + y is computed once (hash-consing); 2^3 + pi, the constant
        // terms of a sum, summed to one constant
        let sums = tape
            .ops
            .iter()
            .filter(|o| matches!(o, Op::Lin(1, _, 2, 0) | Op::Lin(2, _, 1, 0)))
            .count();
        assert_eq!(sums, 1, "{:?}", tape.ops);
        let c = 8.0 + std::f64::consts::PI;
        assert!(tape.consts.contains(&c), "{:?}", tape.consts);
    }

    #[test]
    fn what_reads_only_fixed_inputs_runs_once_per_register_file() {
        // x varies; a, b are fixed
        let inputs = names(&["x", "a", "b"]);
        let outputs = names(&[
            "a*(b*(x + 1))",
            "x*a*x*b*2",
            "x - a + 3 - b",
            "sin(a)*cos(b) + x",
        ]);
        let tape = Tape::compile(&inputs, 2, &[], &outputs).unwrap();
        let want = |x: f64, a: f64, b: f64| {
            [
                a * (b * (x + 1.0)),
                x * a * x * b * 2.0,
                x - a + 3.0 - b,
                a.sin() * b.cos() + x,
            ]
        };
        for (a, b) in [(0.7, -1.3), (2.0, 0.25)] {
            let mut regs = tape.registers(&[a, b]);
            for x in [0.3, -4.0] {
                tape.set_inputs(&mut regs, 0, &[x]);
                let mut out = [0.0; 4];
                tape.run(&mut regs, &mut out);
                for (o, w) in out.iter().zip(want(x, a, b)) {
                    assert!((o - w).abs() <= 1e-14 * (1.0 + w.abs()), "{o} vs {w}");
                }
            }
        }
        // per evaluation: x + 1 and its product by a·b (2); x·(x·2ab) (2);
        // x + (3 − a − b) (1); sin(a)·cos(b), fixed, plus x (1): 6, and the
        // parts of the parameters alone in the prelude
        assert_eq!(tape.ops.len() - tape.prelude, 6, "{:?}", tape.ops);
        assert!(tape.prelude >= 4, "{:?}", tape.ops);
        let fixed_read = |op: &Op| fuse::operands(op).iter().all(|&r| r >= 1);
        assert!(tape.ops[..tape.prelude].iter().all(fixed_read));
    }

    #[test]
    fn a_deeply_nested_horner_form_compiles_to_one_operation_a_level() {
        // x·(1 + x·(1 + …)): 60 levels, each a product and a sum fused to
        // one x·y + 1; compiling a product's factors twice, as a first
        // version did, doubles the work at every level (2⁶⁰ here)
        let mut text = "x".to_string();
        for _ in 0..60 {
            text = format!("x*(1 + {text})");
        }
        let tape = Tape::compile(&names(&["x"]), 0, &[], &[text]).unwrap();
        let mut regs = tape.registers(&[]);
        tape.set_inputs(&mut regs, 0, &[0.5]);
        let mut out = [0.0];
        tape.run(&mut regs, &mut out);
        // the partial sums of x + x² + … + x⁶¹ at x = 1/2
        let want = (1..=61).map(|k| 0.5f64.powi(k)).sum::<f64>();
        assert!((out[0] - want).abs() < 1e-15, "{} vs {want}", out[0]);
        assert_eq!(tape.ops.len(), 61, "{:?}", tape.ops);
    }

    #[test]
    fn lowered_arithmetic_is_bit_for_bit_ieee_signed_zeros_included() {
        let inputs = names(&["x", "y", "z"]);
        let outputs = names(&[
            "x + y", "x - y", "x*y", "-x", "x*y + z", "x*y - z", "z - x*y",
        ]);
        let tape = Tape::compile(&inputs, 0, &[], &outputs).unwrap();
        assert!(
            tape.ops.iter().all(|o| matches!(o, Op::Lin(..))),
            "{:?}",
            tape.ops
        );
        let values = [0.0, -0.0, 1.5, -2.25, 1e-310, f64::INFINITY, 3.0e300];
        let mut regs = tape.registers(&[]);
        for &x in &values {
            for &y in &values {
                for &z in &values[..4] {
                    tape.set_inputs(&mut regs, 0, &[x, y, z]);
                    let mut out = [0.0; 7];
                    tape.run(&mut regs, &mut out);
                    let want = [x + y, x - y, x * y, -x, x * y + z, x * y - z, z - x * y];
                    for (k, (o, w)) in out.iter().zip(want).enumerate() {
                        let same = o.to_bits() == w.to_bits() || (o.is_nan() && w.is_nan());
                        assert!(
                            same,
                            "{} at ({x:e}, {y:e}, {z:e}): {o:e} vs {w:e}",
                            outputs[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn machine_code_is_the_interpreter_bit_for_bit_for_every_operation() {
        // every kind of operation, operands from inputs, constants, the
        // prelude (a, b fixed) and earlier results; outputs that are an input,
        // a constant and a prelude value alone
        let inputs = names(&["x", "y", "a", "b"]);
        let temps = vec![
            ("s".to_string(), "sin(x)*cos(x) + tan(y/3)".to_string()),
            ("k".to_string(), "exp(a) - log(b) + sqrt(b)".to_string()),
        ];
        let outputs = names(&[
            "s*k - x/y",
            "x^5 + y^(-3) - 2*x^2",
            "(x*x + 1)^(1/3) + b^y",
            "sqrt(x*x + y*y) - a*b*x",
            "-(x*y) - k",
            "exp(-x*x)*log(1 + y*y)",
            "y",
            "7/4",
            "k",
        ]);
        let native = Tape::compile(&inputs, 2, &temps, &outputs).unwrap();
        if cfg!(any(target_arch = "x86_64", target_arch = "aarch64")) {
            assert!(native.is_native());
        }
        let interpreted = native.interpreted();
        assert!(!interpreted.is_native());
        let kinds: std::collections::HashSet<_> = native.ops[native.prelude..]
            .iter()
            .map(std::mem::discriminant)
            .collect();
        assert!(kinds.len() >= 9, "{:?}", native.ops);
        let values = [0.0, -0.0, 0.3, -1.7, 2.5, 1e-300, -4e5, f64::INFINITY];
        let mut checked = 0;
        for (a, b) in [(0.5, 2.0), (-1.25, 0.75)] {
            let (mut ra, mut rb) = (native.registers(&[a, b]), interpreted.registers(&[a, b]));
            for &x in &values {
                for &y in &values {
                    native.set_inputs(&mut ra, 0, &[x, y]);
                    interpreted.set_inputs(&mut rb, 0, &[x, y]);
                    let (mut oa, mut ob) = ([0.0; 9], [1.0; 9]);
                    native.run(&mut ra, &mut oa);
                    interpreted.run(&mut rb, &mut ob);
                    // the inputs passed, not set: the same values
                    let (mut oc, mut od) = ([2.0; 9], [3.0; 9]);
                    native.run_with(&mut ra, x, &[y], &mut oc);
                    interpreted.run_with(&mut rb, x, &[y], &mut od);
                    assert_eq!(oa.map(f64::to_bits), oc.map(f64::to_bits));
                    assert_eq!(ob.map(f64::to_bits), od.map(f64::to_bits));
                    for (k, (p, q)) in oa.iter().zip(&ob).enumerate() {
                        let same = p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan());
                        assert!(same, "{} at ({x:e}, {y:e}): {p:e} vs {q:e}", outputs[k]);
                    }
                    assert_eq!(oa[6].to_bits(), y.to_bits());
                    assert_eq!(oa[7], 1.75);
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 2 * values.len() * values.len());
    }

    #[test]
    fn unknown_names_and_bad_syntax_are_errors() {
        let inputs = names(&["x"]);
        let e = Tape::compile(&inputs, 0, &[], &names(&["x + z"])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "output 0: 'z' is neither an input nor an earlier temporary"
        );
        let e = Tape::compile(&inputs, 0, &[], &names(&["x +"])).unwrap_err();
        assert!(matches!(e, TapeError::Syntax { .. }), "{e}");
    }

    /// Resident memory of this process, bytes (`/proc/self/statm`).
    fn resident() -> usize {
        let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
        let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
        pages * 4096
    }

    #[test]
    fn machine_code_is_freed_with_its_tape() {
        // 64 outputs of a few dozen operations each: each module's code and
        // data take pages of their own
        let inputs = names(&["t", "x", "y"]);
        let outputs: Vec<String> = (0..64)
            .map(|k| format!("sin({k}*x + t)*cos(y - {k}) + (x*y + {k})^3/(1 + x^2) + exp(-{k}*t)"))
            .collect();
        let compile = || {
            let tape = Tape::compile(&inputs, 0, &[], &outputs).unwrap();
            assert!(tape.is_native() || crate::compile::interpreted_only());
            let mut regs = tape.registers(&[]);
            tape.set_inputs(&mut regs, 0, &[0.1, 0.2, 0.3]);
            let mut out = vec![0.0; outputs.len()];
            tape.run(&mut regs, &mut out);
            assert!(out.iter().all(|v| v.is_finite()));
        };
        // warm up the allocator and Cranelift's own caches
        for _ in 0..20 {
            compile();
        }
        let before = resident();
        for _ in 0..400 {
            compile();
        }
        let grown = resident().saturating_sub(before);
        // measured (2026-12-23): 36 kB with the modules freed; 8 MB (20 kB
        // a module) when the module is dropped without `free_memory`, 13 MB
        // when it is leaked whole
        assert!(
            grown < 2 << 20,
            "resident memory grew by {} kB over 400 tapes",
            grown >> 10
        );
    }
}
