//! A register machine for straight-line formulas: the portable evaluator.
//!
//! A [`Tape`] is compiled from formulas in the model-file syntax (parsed by
//! [`crate::expr`], no Symbolica): named inputs, named temporaries in
//! dependency order, outputs. Every operation writes one register of a flat
//! `f64` array, in the order of the tape; equal subtrees share a register
//! (hash-consing), constants are folded, integer powers become
//! multiplications or `powi`. Evaluating needs no allocation and no lock, so
//! a tape serves any number of threads (each with its own [`Registers`]).

mod build;
mod fuse;

use build::Builder;
use std::collections::HashMap;

/// One operation on registers; operation k writes register `base + k`
/// (`SinCos` writes k and k + 1, the following `Skip` nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Op {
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
    consts: Vec<f64>,
    ops: Vec<Op>,
    outputs: Vec<u32>,
}

/// The register file of one evaluation thread.
#[derive(Clone, Debug)]
pub struct Registers(Vec<f64>);

impl Tape {
    /// Compile `outputs` over `inputs`, with `temps` (name, formula) bound in
    /// order: each formula may use the inputs and earlier temporaries.
    pub fn compile(
        inputs: &[String],
        temps: &[(String, String)],
        outputs: &[String],
    ) -> Result<Tape, TapeError> {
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
        Ok(b.finish(out))
    }
}

impl Tape {
    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// A register file for this tape, constants in place, inputs zero.
    pub fn registers(&self) -> Registers {
        let mut r = vec![0.0; self.inputs + self.consts.len() + self.ops.len()];
        r[self.inputs..self.inputs + self.consts.len()].copy_from_slice(&self.consts);
        Registers(r)
    }

    /// Set inputs `at..at + values.len()` (e.g. the parameters, once).
    pub fn set_inputs(&self, regs: &mut Registers, at: usize, values: &[f64]) {
        regs.0[at..at + values.len()].copy_from_slice(values);
    }

    /// Run the tape on the inputs already set and write the outputs.
    pub fn run(&self, regs: &mut Registers, out: &mut [f64]) {
        let r = regs.0.as_mut_slice();
        assert_eq!(r.len(), self.inputs + self.consts.len() + self.ops.len());
        let base = self.inputs + self.consts.len();
        // every operand names a register below the op's own (checked when the
        // tape was built, `fuse::check`), so the reads stay in bounds
        let get = |r: &[f64], i: u32| unsafe { *r.get_unchecked(i as usize) };
        for (k, op) in self.ops.iter().enumerate() {
            let v = match *op {
                Op::Add(a, b) => get(r, a) + get(r, b),
                Op::Sub(a, b) => get(r, a) - get(r, b),
                Op::Mul(a, b) => get(r, a) * get(r, b),
                Op::Div(a, b) => get(r, a) / get(r, b),
                Op::MulAdd(a, b, c) => get(r, a) * get(r, b) + get(r, c),
                Op::MulSub(a, b, c) => get(r, a) * get(r, b) - get(r, c),
                Op::SubMul(a, b, c) => get(r, a) - get(r, b) * get(r, c),
                Op::Neg(a) => -get(r, a),
                Op::Powi(a, n) => get(r, a).powi(n),
                Op::Pow(a, b) => crate::expr::pow_f64(get(r, a), get(r, b)),
                Op::Sqrt(a) => get(r, a).sqrt(),
                Op::Sin(a) => get(r, a).sin(),
                Op::Cos(a) => get(r, a).cos(),
                Op::SinCos(a) => {
                    let (s, c) = get(r, a).sin_cos();
                    r[base + k + 1] = c;
                    s
                }
                Op::Skip => continue,
                Op::Tan(a) => get(r, a).tan(),
                Op::Exp(a) => get(r, a).exp(),
                Op::Log(a) => get(r, a).ln(),
            };
            r[base + k] = v;
        }
        for (o, i) in out.iter_mut().zip(&self.outputs) {
            *o = r[*i as usize];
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
        let tape = Tape::compile(&inputs, &temps, &outputs).unwrap();
        let mut regs = tape.registers();
        let values = [0.3, -0.7, 1.9, 0.8];
        tape.set_inputs(&mut regs, 0, &values);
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
        // x + y is computed once (hash-consing), 2^3 folded to a constant
        let sums = tape.ops.iter().filter(|o| **o == Op::Add(1, 2)).count();
        assert_eq!(sums, 1, "{:?}", tape.ops);
        assert!(tape.consts.contains(&8.0), "{:?}", tape.consts);
    }

    #[test]
    fn unknown_names_and_bad_syntax_are_errors() {
        let inputs = names(&["x"]);
        let e = Tape::compile(&inputs, &[], &names(&["x + z"])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "output 0: 'z' is neither an input nor an earlier temporary"
        );
        let e = Tape::compile(&inputs, &[], &names(&["x +"])).unwrap_err();
        assert!(matches!(e, TapeError::Syntax { .. }), "{e}");
    }
}
