//! The native route: a tape compiled to machine code with Cranelift.
//!
//! One function `f(registers, x₀, (x₁, …), out)` per tape: it takes the
//! varying inputs as arguments, reads what is fixed (and what the prelude
//! computed) from the register file, keeps every intermediate value in
//! machine registers (spilled by Cranelift's allocator where they do not
//! fit) and stores the outputs. Each operation becomes the IEEE operation
//! the interpreter performs, in the same order, so that the two agree bit
//! for bit: `Lin` is a multiplication, a negation where its flags say, and
//! an addition or subtraction (Cranelift never contracts them into a fused
//! multiply-add); `sin`, `cos`, `sin_cos`, `tan`, `exp`, `ln`, `powi` and
//! `pow` call the same Rust functions the interpreter calls. Two identities
//! exact in IEEE arithmetic are used: `x·1 = x` and `x + (−0) = x` (the
//! lowering's stand-ins for a plain sum and a plain product).

use super::{Op, Tape};
use cranelift_codegen::ir::{
    AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, StackSlotData, StackSlotKind, Value,
    types,
};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{Linkage, Module};

/// `f(registers, x₀, (x₁, x₂, …), out)`: the first input by value, the
/// other varying inputs from their own array, what is fixed from the
/// register file.
type Code = extern "C" fn(*const f64, f64, *const f64, *mut f64);

/// Machine code of one tape.
pub(super) struct Jit {
    /// Owns the executable memory `f` points into (freed on drop).
    module: Option<JITModule>,
    f: Code,
}

impl Drop for Jit {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: dropped, this `Jit` can no longer be called, and no
            // call runs (a call borrows it)
            unsafe { m.free_memory() };
        }
    }
}

// SAFETY: after `finalize_definitions` the module's memory is never written
// again, and `f` keeps no state of its own: any number of threads may call it
// at once, each on its own register file.
unsafe impl Send for Jit {}
unsafe impl Sync for Jit {}

impl std::fmt::Debug for Jit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Jit(..)")
    }
}

impl Jit {
    /// Run with the varying inputs `x0, rest` (the register file's values
    /// of them unread) into `out`.
    ///
    /// # Safety
    /// `regs` must hold the tape's whole register file, `rest` every varying
    /// input after the first, and `out` at least as many values as the tape
    /// has outputs.
    pub(super) unsafe fn call(&self, regs: &[f64], x0: f64, rest: &[f64], out: &mut [f64]) {
        (self.f)(regs.as_ptr(), x0, rest.as_ptr(), out.as_mut_ptr());
    }
}

extern "C" fn sin(x: f64) -> f64 {
    x.sin()
}
extern "C" fn cos(x: f64) -> f64 {
    x.cos()
}
/// sin x and cos x into `out[0]`, `out[1]`, as `f64::sin_cos` gives them
/// (one `sincos` call where the compiler merges the two).
extern "C" fn sin_cos(x: f64, out: *mut f64) {
    let (s, c) = x.sin_cos();
    // SAFETY: `out` is the generated code's 16-byte stack slot
    unsafe {
        *out = s;
        *out.add(1) = c;
    }
}
extern "C" fn tan(x: f64) -> f64 {
    x.tan()
}
extern "C" fn exp(x: f64) -> f64 {
    x.exp()
}
extern "C" fn ln(x: f64) -> f64 {
    x.ln()
}
extern "C" fn powi(x: f64, n: i32) -> f64 {
    x.powi(n)
}
extern "C" fn pow(x: f64, y: f64) -> f64 {
    crate::expr::pow_f64(x, y)
}

/// The functions the machine code calls: name, signature, address (`emit`
/// calls them by their index here).
fn calls() -> [(&'static str, Shape, *const u8); 8] {
    [
        ("pendula_sin", Shape::Unary, sin as *const u8),
        ("pendula_cos", Shape::Unary, cos as *const u8),
        ("pendula_tan", Shape::Unary, tan as *const u8),
        ("pendula_exp", Shape::Unary, exp as *const u8),
        ("pendula_ln", Shape::Unary, ln as *const u8),
        ("pendula_powi", Shape::Powi, powi as *const u8),
        ("pendula_pow", Shape::Binary, pow as *const u8),
        ("pendula_sin_cos", Shape::SinCos, sin_cos as *const u8),
    ]
}

#[derive(Clone, Copy)]
enum Shape {
    Unary,
    Binary,
    Powi,
    /// (x, pointer to two results) -> ()
    SinCos,
}

/// Why a tape could not be compiled to machine code (the interpreter runs
/// it then).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum JitError {
    /// Cranelift does not support this host, or its settings were refused.
    #[error("the host: {0}")]
    Host(String),
    /// Cranelift refused a function of the module.
    #[error("the module: {0}")]
    Module(String),
}

/// Compile `tape` for the host, or say why it cannot be (an unsupported
/// host, a Cranelift error).
pub(super) fn compile(tape: &Tape) -> Result<Jit, JitError> {
    let mut flags = settings::builder();
    flags
        .set("opt_level", "speed")
        .map_err(|e| JitError::Host(e.to_string()))?;
    let isa = cranelift_native::builder()
        .map_err(|e| JitError::Host(e.to_string()))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| JitError::Host(e.to_string()))?;
    let mut jb = JITBuilder::with_isa(isa, cranelift_module::default_libcall_names());
    for (name, _, address) in calls() {
        jb.symbol(name, address);
    }
    let mut module = JITModule::new(jb);
    let ptr = module.target_config().pointer_type();
    let mut imports = Vec::new();
    for (name, shape, _) in calls() {
        let sig = call_signature(&module, shape);
        let id = module
            .declare_function(name, Linkage::Import, &sig)
            .map_err(|e| JitError::Module(e.to_string()))?;
        imports.push(id);
    }
    let mut sig = module.make_signature();
    sig.params.push(AbiParam::new(ptr));
    sig.params.push(AbiParam::new(types::F64));
    sig.params.push(AbiParam::new(ptr));
    sig.params.push(AbiParam::new(ptr));
    let id = module
        .declare_function("tape", Linkage::Local, &sig)
        .map_err(|e| JitError::Module(e.to_string()))?;
    let mut ctx = module.make_context();
    ctx.func.signature = sig;
    let mut fbc = FunctionBuilderContext::new();
    {
        let mut b = FunctionBuilder::new(&mut ctx.func, &mut fbc);
        let refs: Vec<FuncRef> = imports
            .iter()
            .map(|id| module.declare_func_in_func(*id, b.func))
            .collect();
        emit(tape, &mut b, &refs);
        b.finalize(module.target_config());
    }
    module
        .define_function(id, &mut ctx)
        .map_err(|e| JitError::Module(format!("{e:?}")))?;
    module.clear_context(&mut ctx);
    module
        .finalize_definitions()
        .map_err(|e| JitError::Module(e.to_string()))?;
    let code = module.get_finalized_function(id);
    // SAFETY: `code` is the function just defined, with the signature of
    // `Code` in the host's C calling convention.
    let f = unsafe { std::mem::transmute::<*const u8, Code>(code) };
    Ok(Jit {
        module: Some(module),
        f,
    })
}

fn call_signature(module: &JITModule, shape: Shape) -> Signature {
    let mut sig = module.make_signature();
    sig.params.push(AbiParam::new(types::F64));
    match shape {
        Shape::Unary => {}
        Shape::Binary => sig.params.push(AbiParam::new(types::F64)),
        Shape::Powi => sig.params.push(AbiParam::new(types::I32)),
        Shape::SinCos => {
            let ptr = module.target_config().pointer_type();
            sig.params.push(AbiParam::new(ptr));
            return sig;
        }
    }
    sig.returns.push(AbiParam::new(types::F64));
    sig
}

/// The SSA value of every register read so far.
struct Values<'t> {
    tape: &'t Tape,
    /// The register file's address.
    regs: Value,
    /// The first input, and the address of the other varying ones.
    x0: Value,
    rest: Value,
    values: Vec<Option<Value>>,
}

impl Values<'_> {
    fn base(&self) -> usize {
        self.tape.inputs + self.tape.consts.len()
    }

    /// The constant register `r` holds, if it holds one.
    fn constant(&self, r: u32) -> Option<f64> {
        let (r, t) = (r as usize, self.tape);
        (t.inputs..self.base())
            .contains(&r)
            .then(|| t.consts[r - t.inputs])
    }

    /// Whether register `r` is the constant `c`, sign of zero included.
    fn is(&self, r: u32, c: f64) -> bool {
        self.constant(r).is_some_and(|k| k.to_bits() == c.to_bits())
    }

    /// Register `r`: an immediate for a constant, a load for an input or a
    /// prelude result (once), else the operation's value already emitted.
    fn get(&mut self, b: &mut FunctionBuilder, r: u32) -> Value {
        if let Some(v) = self.values[r as usize] {
            return v;
        }
        let computed = self.base() + self.tape.prelude;
        assert!(
            (r as usize) < computed,
            "register {r} read before it is written"
        );
        let mem = MemFlagsData::trusted();
        let v = match self.constant(r) {
            Some(c) => b.ins().f64const(c),
            None if (r as usize) < self.tape.fixed_from => match r {
                0 => self.x0,
                _ => b.ins().load(types::F64, mem, self.rest, 8 * (r as i32 - 1)),
            },
            None => b.ins().load(types::F64, mem, self.regs, 8 * r as i32),
        };
        self.values[r as usize] = Some(v);
        v
    }
}

/// The function's body: loads of what the call does not compute, the
/// operations after the prelude, the stores of the outputs.
fn emit(tape: &Tape, b: &mut FunctionBuilder, refs: &[FuncRef]) {
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    b.seal_block(block);
    let [regs, x0, rest, out] = b.block_params(block) else {
        unreachable!("four parameters")
    };
    let (regs, x0, rest, out) = (*regs, *x0, *rest, *out);
    // where `sin_cos` writes its two results
    let pair = b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 16, 3));
    let ptr = b.func.dfg.value_type(regs);
    let base = tape.inputs + tape.consts.len();
    let mut e = Values {
        tape,
        regs,
        x0,
        rest,
        values: vec![None; base + tape.ops.len()],
    };
    let call = |b: &mut FunctionBuilder, f: usize, args: &[Value]| -> Value {
        let inst = b.ins().call(refs[f], args);
        b.inst_results(inst)[0]
    };
    for k in tape.prelude..tape.ops.len() {
        let v = match tape.ops[k] {
            Op::Lin(x, y, c, flags) => {
                let p = if e.is(y, 1.0) {
                    e.get(b, x)
                } else if e.is(x, 1.0) {
                    e.get(b, y)
                } else {
                    let (x, y) = (e.get(b, x), e.get(b, y));
                    b.ins().fmul(x, y)
                };
                let p = if flags & 1 != 0 { b.ins().fneg(p) } else { p };
                // x + (−0) = x: c is −0 added or +0 subtracted
                let zero = if flags & 2 != 0 { 0.0 } else { -0.0 };
                if e.is(c, zero) {
                    p
                } else {
                    // IEEE defines x − y as x + (−y)
                    let c = e.get(b, c);
                    if flags & 2 != 0 {
                        b.ins().fsub(p, c)
                    } else {
                        b.ins().fadd(p, c)
                    }
                }
            }
            Op::Div(x, y) => {
                let (x, y) = (e.get(b, x), e.get(b, y));
                b.ins().fdiv(x, y)
            }
            Op::Sqrt(x) => {
                let x = e.get(b, x);
                b.ins().sqrt(x)
            }
            Op::Sin(x) | Op::Cos(x) | Op::Tan(x) | Op::Exp(x) | Op::Log(x) => {
                // the index in `calls()`
                let f = match tape.ops[k] {
                    Op::Sin(_) => 0,
                    Op::Cos(_) => 1,
                    Op::Tan(_) => 2,
                    Op::Exp(_) => 3,
                    _ => 4,
                };
                let x = e.get(b, x);
                call(b, f, &[x])
            }
            Op::SinCos(x) => {
                let x = e.get(b, x);
                let at = b.ins().stack_addr(ptr, pair, 0);
                b.ins().call(refs[7], &[x, at]);
                e.values[base + k + 1] = Some(b.ins().stack_load(ptr, types::F64, pair, 8));
                b.ins().stack_load(ptr, types::F64, pair, 0)
            }
            Op::Skip => continue,
            Op::Powi(x, n) => {
                let x = e.get(b, x);
                let n = b.ins().iconst(types::I32, i64::from(n));
                call(b, 5, &[x, n])
            }
            Op::Pow(x, y) => {
                let (x, y) = (e.get(b, x), e.get(b, y));
                call(b, 6, &[x, y])
            }
            Op::Add(..)
            | Op::Sub(..)
            | Op::Mul(..)
            | Op::MulAdd(..)
            | Op::MulSub(..)
            | Op::SubMul(..)
            | Op::Neg(..) => unreachable!("lowered to Lin when the tape was built"),
        };
        e.values[base + k] = Some(v);
    }
    for (i, r) in tape.outputs.iter().enumerate() {
        let v = e.get(b, *r);
        b.ins().store(MemFlagsData::trusted(), v, out, 8 * i as i32);
    }
    b.ins().return_(&[]);
}
