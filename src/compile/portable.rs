//! The portable compiled form of a model: its first-order system, the
//! Jacobian and the closed-form solution as straight-line programs in the
//! model-file syntax, common subexpressions named (`compile::cse`).
//!
//! A [`PortableModel`] is built once from a derivation (Symbolica, one
//! thread), can be written to a file as JSON and read back, and compiles to
//! tapes (`compile::tape`) without Symbolica: [`CompiledModel::system`] then gives a
//! [`System`] for any parameter values that any thread can run. It evaluates
//! what the generated Rust module of the same derivation evaluates, by the
//! same route: a coupled system's mass-matrix form M(Q, τ) Q'' = f is
//! assembled and solved numerically (Gaussian elimination with partial
//! pivoting), its Jacobian M⁻¹(∂f/∂yⱼ − ∂M/∂yⱼ Q'').

use super::cse::cse;
use super::evaluate::{first_order, jacobian, solution};
use super::horner::{Dialect, horner};
use super::system::System;
use super::tape::{Registers, Tape, TapeError};
use crate::derive::Derivation;
use crate::solve::PeriodicSolution;
use crate::symbolic::diff;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use symbolica::atom::Atom;

/// Formulas as text: temporaries `(name, formula)` in dependency order, then
/// the outputs; every formula in the model-file syntax.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Program {
    /// The named common subexpressions.
    pub temps: Vec<(String, String)>,
    /// The outputs.
    pub outputs: Vec<String>,
}

impl Program {
    /// The program of `exprs` with repeated subexpressions named.
    pub fn of(exprs: &[Atom]) -> Program {
        let prog = cse(exprs);
        let print = |e: &Atom| horner(e, Dialect::Plain);
        Program {
            temps: prog
                .temps
                .iter()
                .map(|(n, e)| (n.clone(), print(e)))
                .collect(),
            outputs: prog.outputs.iter().map(print).collect(),
        }
    }

    /// The tape over `inputs`, the last `fixed` of them fixed per system.
    fn compile(&self, inputs: &[String], fixed: usize) -> Result<Tape, TapeError> {
        Tape::compile(inputs, fixed, &self.temps, &self.outputs)
    }
}

/// How the right-hand side is computed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RhsForm {
    /// y' = f(t, y) and ∂f/∂y written out.
    Explicit {
        /// f.
        rhs: Program,
        /// ∂fᵢ/∂yⱼ, row-major.
        jacobian: Program,
    },
    /// The mass-matrix form of `coordinates` unknowns: `rhs` computes
    /// w = (M row-major, f), `jacobian` w and then ∂w/∂yⱼ for every j.
    MassMatrix {
        /// Number of coordinates n (the state has 2n entries).
        coordinates: usize,
        /// w.
        rhs: Program,
        /// w, ∂w/∂y₀, …, ∂w/∂y₂ₙ₋₁.
        jacobian: Program,
    },
}

/// A model's equations and closed form, portable: see the module doc.
///
/// ```
/// use pendula::{System, compile::portable::PortableModel};
/// let m = pendula::Model::load("derivations/elliptic_pendulum.toml".as_ref()).unwrap();
/// let portable = PortableModel::new(&pendula::derive(&m, "exact", 0).unwrap(), None, None);
/// // the JSON round trip, then compiled without Symbolica
/// let back: PortableModel = serde_json::from_str(&serde_json::to_string(&portable).unwrap()).unwrap();
/// let compiled = back.compile().unwrap();
/// assert_eq!(compiled.params(), ["Omega", "nu", "mu"]);
/// // phi'' = -Omega^2 mu sin(phi/mu) + cos(phi/mu) sin(tau) - nu cos(tau) sin(phi/mu)
/// let rhs = |t: f64, y: [f64; 2], (om, nu, mu): (f64, f64, f64)| {
///     [y[1], -om * om * mu * (y[0] / mu).sin() + (y[0] / mu).cos() * t.sin()
///         - nu * t.cos() * (y[0] / mu).sin()]
/// };
/// let (t, y) = (0.7, [0.3, -0.2]);
/// let mut dy = [0.0; 2];
/// compiled.system(&[2.5, 0.8, 5.0]).rhs(t, &y, &mut dy);
/// let want = rhs(t, y, (2.5, 0.8, 5.0));
/// assert!((dy[0] - want[0]).abs() < 1e-14 && (dy[1] - want[1]).abs() < 1e-13);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PortableModel {
    /// The time symbol.
    pub time: String,
    /// State names: coordinates, then velocities.
    pub state: Vec<String>,
    /// Parameter names in the order [`CompiledModel::system`] takes them.
    pub params: Vec<String>,
    /// Series order of the right-hand side (`None`: the exact equations).
    pub rhs_order: Option<i64>,
    /// The right-hand side.
    pub rhs: RhsForm,
    /// The closed-form solution (coordinates, then velocities) at (t,
    /// params), when there is one.
    pub solution: Option<Program>,
}

impl PortableModel {
    /// The portable form of a derivation's right-hand side (the exact
    /// equations, or their series through μ⁻ᴺ for `truncate = Some(N)`) and
    /// of `sol`.
    pub fn new(
        d: &Derivation,
        truncate: Option<i64>,
        sol: Option<&PeriodicSolution>,
    ) -> PortableModel {
        let f = first_order(d, truncate);
        let mass = match truncate {
            None => d.scaled.mass_form.as_ref(),
            Some(_) => None,
        };
        let rhs = match mass {
            Some(form) => {
                let w: Vec<Atom> = form
                    .mass_matrix
                    .iter()
                    .flatten()
                    .chain(&form.forcing)
                    .cloned()
                    .collect();
                let mut all = w.clone();
                for y in &f.state {
                    all.extend(w.iter().map(|e| diff(e, y)));
                }
                RhsForm::MassMatrix {
                    coordinates: form.forcing.len(),
                    rhs: Program::of(&w),
                    jacobian: Program::of(&all),
                }
            }
            None => RhsForm::Explicit {
                rhs: Program::of(&f.exprs),
                jacobian: Program::of(&jacobian(&f).exprs),
            },
        };
        PortableModel {
            time: f.time.clone(),
            state: f.state.clone(),
            params: f.params.clone(),
            rhs_order: truncate,
            rhs,
            solution: sol.map(|s| Program::of(&solution(s, &f.params).exprs)),
        }
    }

    /// Compile every program to a tape (no Symbolica).
    pub fn compile(&self) -> Result<CompiledModel, TapeError> {
        let inputs: Vec<String> = std::iter::once(self.time.clone())
            .chain(self.state.iter().cloned())
            .chain(self.params.iter().cloned())
            .collect();
        let fixed = self.params.len();
        let rhs = match &self.rhs {
            RhsForm::Explicit { rhs, jacobian } => CompiledRhs::Explicit {
                rhs: rhs.compile(&inputs, fixed)?,
                jacobian: jacobian.compile(&inputs, fixed)?,
            },
            RhsForm::MassMatrix {
                coordinates,
                rhs,
                jacobian,
            } => {
                let jacobian = jacobian.compile(&inputs, fixed)?;
                CompiledRhs::MassMatrix {
                    n: *coordinates,
                    rhs: rhs.compile(&inputs, fixed)?,
                    columns: Column::all(&jacobian, *coordinates),
                    jacobian,
                }
            }
        };
        // the solution takes (t, params): its state inputs are left at zero
        let solution = match &self.solution {
            Some(p) => Some(p.compile(&inputs, fixed)?),
            None => None,
        };
        Ok(CompiledModel(Arc::new(Inner {
            state: self.state.len(),
            params: self.params.clone(),
            rhs,
            solution,
        })))
    }
}

enum CompiledRhs {
    Explicit {
        rhs: Tape,
        jacobian: Tape,
    },
    MassMatrix {
        n: usize,
        rhs: Tape,
        jacobian: Tape,
        columns: Vec<Column>,
    },
}

/// Where ∂M/∂yⱼ and ∂f/∂yⱼ of one state component yⱼ are not identically
/// zero: the entries the Jacobian's column j is assembled from.
struct Column {
    /// (i, k, index in the Jacobian tape's outputs) of ∂Mᵢₖ/∂yⱼ.
    mass: Vec<(usize, usize, usize)>,
    /// (i, index) of ∂fᵢ/∂yⱼ.
    forcing: Vec<(usize, usize)>,
}

impl Column {
    /// The columns of a mass-matrix Jacobian tape of n coordinates (outputs
    /// w, ∂w/∂y₀, …, w = (M row-major, f)).
    fn all(jacobian: &Tape, n: usize) -> Vec<Column> {
        let block = n * n + n;
        (0..2 * n)
            .map(|j| {
                let off = block * (j + 1);
                let nonzero = |at: usize| !jacobian.output_is_zero(at);
                Column {
                    mass: (0..n * n)
                        .filter(|e| nonzero(off + e))
                        .map(|e| (e / n, e % n, off + e))
                        .collect(),
                    forcing: (0..n)
                        .filter(|i| nonzero(off + n * n + i))
                        .map(|i| (i, off + n * n + i))
                        .collect(),
                }
            })
            .collect()
    }
}

struct Inner {
    state: usize,
    params: Vec<String>,
    rhs: CompiledRhs,
    solution: Option<Tape>,
}

/// A [`PortableModel`] compiled: cheap to clone, shared by threads.
#[derive(Clone)]
pub struct CompiledModel(Arc<Inner>);

impl std::fmt::Debug for CompiledModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "CompiledModel({} state, {:?})",
            self.0.state, self.0.params
        )
    }
}

impl CompiledModel {
    /// The parameter names, in the order [`CompiledModel::system`] takes them.
    pub fn params(&self) -> &[String] {
        &self.0.params
    }

    /// Whether a closed-form solution was compiled.
    pub fn has_solution(&self) -> bool {
        self.0.solution.is_some()
    }

    /// The system at parameter values `params` (in [`Self::params`] order).
    pub fn system(&self, params: &[f64]) -> TapeSystem {
        let (rhs, jac) = match &self.0.rhs {
            CompiledRhs::Explicit { rhs, jacobian }
            | CompiledRhs::MassMatrix { rhs, jacobian, .. } => (rhs, jacobian),
        };
        let q = match &self.0.rhs {
            CompiledRhs::MassMatrix { n, .. } => *n,
            CompiledRhs::Explicit { .. } => 0,
        };
        TapeSystem {
            model: self.clone(),
            rhs_regs: rhs.registers(params),
            jac_regs: jac.registers(params),
            w: vec![0.0; rhs.outputs()],
            dw: vec![0.0; jac.outputs()],
            m: vec![0.0; q * q],
            a: vec![0.0; q],
            r: vec![0.0; q],
        }
    }

    /// The closed-form solution's state at τ = `t` (`None`: no solution).
    pub fn solution(&self, t: f64, params: &[f64]) -> Option<Vec<f64>> {
        let tape = self.0.solution.as_ref()?;
        let mut regs = tape.registers(params);
        tape.set_inputs(&mut regs, 0, &[t]);
        let mut out = vec![0.0; tape.outputs()];
        tape.run(&mut regs, &mut out);
        Some(out)
    }
}

/// A [`CompiledModel`] at fixed parameter values, with its own registers.
#[derive(Clone)]
pub struct TapeSystem {
    model: CompiledModel,
    rhs_regs: Registers,
    jac_regs: Registers,
    w: Vec<f64>,
    dw: Vec<f64>,
    // scratch of the mass-matrix solves: M (overwritten), Q'', a column
    m: Vec<f64>,
    a: Vec<f64>,
    r: Vec<f64>,
}

impl TapeSystem {
    fn inputs(tape: &Tape, regs: &mut Registers, t: f64, y: &[f64]) {
        tape.set_inputs(regs, 0, &[t]);
        tape.set_inputs(regs, 1, y);
    }
}

impl System for TapeSystem {
    fn dim(&self) -> usize {
        self.model.0.state
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        match &self.model.0.rhs {
            CompiledRhs::Explicit { rhs, .. } => {
                Self::inputs(rhs, &mut self.rhs_regs, t, y);
                rhs.run(&mut self.rhs_regs, dy);
            }
            CompiledRhs::MassMatrix { n, rhs, .. } => {
                let n = *n;
                Self::inputs(rhs, &mut self.rhs_regs, t, y);
                rhs.run(&mut self.rhs_regs, &mut self.w);
                self.m.copy_from_slice(&self.w[..n * n]);
                dy[..n].copy_from_slice(&y[n..]);
                dy[n..].copy_from_slice(&self.w[n * n..]);
                solve_in_place(&mut self.m, &mut dy[n..], n);
            }
        }
    }

    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) {
        match &self.model.0.rhs {
            CompiledRhs::Explicit { jacobian, .. } => {
                Self::inputs(jacobian, &mut self.jac_regs, t, y);
                jacobian.run(&mut self.jac_regs, jac);
            }
            CompiledRhs::MassMatrix {
                n,
                jacobian,
                columns,
                ..
            } => {
                Self::inputs(jacobian, &mut self.jac_regs, t, y);
                jacobian.run(&mut self.jac_regs, &mut self.dw);
                let (w, m, a, r) = (&self.dw, &mut self.m, &mut self.a, &mut self.r);
                // n spelled out where it is small, so that the loops unroll
                match *n {
                    1 => assemble(1, w, columns, m, a, r, jac),
                    2 => assemble(2, w, columns, m, a, r, jac),
                    3 => assemble(3, w, columns, m, a, r, jac),
                    n => assemble(n, w, columns, m, a, r, jac),
                }
            }
        }
    }
}

/// The Jacobian of the mass-matrix form from w, ∂w/∂y₀, … (the Jacobian
/// tape's outputs): M⁻¹ once (into `minv`); Q'' = M⁻¹ f (into `a`), then
/// column j of ∂Q''/∂y is M⁻¹(∂f/∂yⱼ − ∂M/∂yⱼ Q''), from the entries not
/// identically zero only ([`Column`]).
#[inline(always)]
fn assemble(
    n: usize,
    w: &[f64],
    columns: &[Column],
    minv: &mut [f64],
    a: &mut [f64],
    r: &mut [f64],
    jac: &mut [f64],
) {
    let ny = 2 * n;
    invert(&w[..n * n], minv, n);
    let times =
        |minv: &[f64], v: &[f64], i: usize| (0..n).map(|k| minv[i * n + k] * v[k]).sum::<f64>();
    for (i, ai) in a.iter_mut().enumerate() {
        *ai = times(minv, &w[n * n..n * n + n], i);
    }
    jac.fill(0.0);
    for i in 0..n {
        jac[i * ny + n + i] = 1.0;
    }
    for (j, col) in columns.iter().enumerate() {
        if col.mass.is_empty() && col.forcing.is_empty() {
            continue;
        }
        r.fill(0.0);
        for &(i, at) in &col.forcing {
            r[i] = w[at];
        }
        for &(i, k, at) in &col.mass {
            r[i] -= w[at] * a[k];
        }
        for i in 0..n {
            jac[(n + i) * ny + j] = times(minv, r, i);
        }
    }
}

/// The inverse of m (row-major n×n) into `out`: the adjugate over the
/// determinant for n = 1, 2 and 3 (as the generated modules solve), Gaussian
/// elimination of the identity's columns beyond.
fn invert(m: &[f64], out: &mut [f64], n: usize) {
    match n {
        1 => out[0] = 1.0 / m[0],
        2 => {
            let inv = 1.0 / (m[0] * m[3] - m[1] * m[2]);
            out.copy_from_slice(&[m[3] * inv, -m[1] * inv, -m[2] * inv, m[0] * inv]);
        }
        3 => {
            let (c, inv) = adjugate3(m);
            for (o, x) in out.iter_mut().zip(c) {
                *o = x * inv;
            }
        }
        _ => {
            let mut work = m.to_vec();
            let mut col = vec![0.0; n];
            for k in 0..n {
                col.fill(0.0);
                col[k] = 1.0;
                work.copy_from_slice(m);
                eliminate(&mut work, &mut col, n);
                for i in 0..n {
                    out[i * n + k] = col[i];
                }
            }
        }
    }
}

/// The adjugate of a 3×3 matrix (row-major: entry (i, k) is the cofactor
/// of (k, i)) and 1/det.
fn adjugate3(m: &[f64]) -> ([f64; 9], f64) {
    let c00 = m[4] * m[8] - m[5] * m[7];
    let c01 = m[5] * m[6] - m[3] * m[8];
    let c02 = m[3] * m[7] - m[4] * m[6];
    let inv = 1.0 / (m[0] * c00 + m[1] * c01 + m[2] * c02);
    let c10 = m[2] * m[7] - m[1] * m[8];
    let c11 = m[0] * m[8] - m[2] * m[6];
    let c12 = m[1] * m[6] - m[0] * m[7];
    let c20 = m[1] * m[5] - m[2] * m[4];
    let c21 = m[2] * m[3] - m[0] * m[5];
    let c22 = m[0] * m[4] - m[1] * m[3];
    ([c00, c10, c20, c01, c11, c21, c02, c12, c22], inv)
}

/// Solve m x = b (m row-major n×n, may be overwritten); b becomes x. As the
/// generated modules do: Cramer's rule with the adjugate for n = 2 and 3
/// (one division, no branch), Gaussian elimination with partial pivoting
/// beyond.
fn solve_in_place(m: &mut [f64], b: &mut [f64], n: usize) {
    match n {
        2 => {
            let inv = 1.0 / (m[0] * m[3] - m[1] * m[2]);
            let (x, y) = (
                (m[3] * b[0] - m[1] * b[1]) * inv,
                (m[0] * b[1] - m[2] * b[0]) * inv,
            );
            b[0] = x;
            b[1] = y;
        }
        3 => {
            let (c, inv) = adjugate3(m);
            let x = [
                (c[0] * b[0] + c[1] * b[1] + c[2] * b[2]) * inv,
                (c[3] * b[0] + c[4] * b[1] + c[5] * b[2]) * inv,
                (c[6] * b[0] + c[7] * b[1] + c[8] * b[2]) * inv,
            ];
            b.copy_from_slice(&x);
        }
        _ => eliminate(m, b, n),
    }
}

/// Gaussian elimination with partial pivoting (m overwritten, b becomes x).
fn eliminate(m: &mut [f64], b: &mut [f64], n: usize) {
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| m[i * n + c].abs().total_cmp(&m[j * n + c].abs()))
            .unwrap_or(c);
        if p != c {
            for k in 0..n {
                m.swap(c * n + k, p * n + k);
            }
            b.swap(c, p);
        }
        for r in c + 1..n {
            let l = m[r * n + c] / m[c * n + c];
            for k in c..n {
                m[r * n + k] -= l * m[c * n + k];
            }
            b[r] -= l * b[c];
        }
    }
    for c in (0..n).rev() {
        let s = b[c] - (c + 1..n).map(|k| m[c * n + k] * b[k]).sum::<f64>();
        b[c] = s / m[c * n + c];
    }
}
