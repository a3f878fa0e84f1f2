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
//! solved numerically, its Jacobian M⁻¹(∂f/∂yⱼ − ∂M/∂yⱼ Q''). For n ≤ 3
//! coordinates the solve is written into the formulas when they are compiled
//! (Cramer's rule, `compile::assembly`: one tape computes y', one ∂y'/∂y);
//! beyond, M is factored after the tape ran (Gaussian elimination with
//! partial pivoting).
//!
//! Each tape runs as machine code, compiled when the model is (Cranelift),
//! bit for bit what the tape's interpreter computes;
//! [`CompiledModel::interpreted`] runs the interpreter instead, as does a
//! host without a Cranelift back end or a process that called
//! [`crate::compile::interpret_only`] (the command line does with
//! `PENDULA_INTERPRET` set).

use super::assembly::{self, Column, assemble, eliminate};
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

    /// The tape over `inputs`, interpreted (no machine code made).
    fn compile_interpreted(&self, inputs: &[String], fixed: usize) -> Result<Tape, TapeError> {
        Tape::compile_interpreted(inputs, fixed, &self.temps, &self.outputs)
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
        self.compile_solving(assembly::MAX)
    }

    /// Compile, with the mass-matrix form of up to `assembled` coordinates
    /// solved inside the formulas (larger ones after the tape ran).
    fn compile_solving(&self, assembled: usize) -> Result<CompiledModel, TapeError> {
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
                coordinates: n,
                rhs,
                jacobian,
            } if *n <= assembled => {
                // solved inside the formulas: one tape computes y' (∂y'/∂y)
                // the entries not identically zero, from the tape of w, ∂w/∂y
                let columns = Column::all(&jacobian.compile_interpreted(&inputs, fixed)?, *n);
                let jacobian = assembly::jacobian(*n, &self.state, jacobian, &columns);
                CompiledRhs::Explicit {
                    rhs: assembly::rhs(*n, &self.state, rhs).compile(&inputs, fixed)?,
                    jacobian: jacobian.compile(&inputs, fixed)?,
                }
            }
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

impl CompiledRhs {
    /// The right-hand side's tape and the Jacobian's.
    fn tapes(&self) -> (&Tape, &Tape) {
        match self {
            CompiledRhs::Explicit { rhs, jacobian }
            | CompiledRhs::MassMatrix { rhs, jacobian, .. } => (rhs, jacobian),
        }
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
        let (rhs, jac) = self.0.rhs.tapes();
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

    /// Whether every tape runs as machine code (the native route: a host
    /// with a Cranelift back end, [`crate::compile::interpret_only`]
    /// not set).
    pub fn is_native(&self) -> bool {
        let (rhs, jacobian) = self.0.rhs.tapes();
        rhs.is_native()
            && jacobian.is_native()
            && self.0.solution.as_ref().is_none_or(Tape::is_native)
    }

    /// This model with every tape interpreted: the reference the machine
    /// code is checked against, bit for bit.
    pub fn interpreted(&self) -> CompiledModel {
        let rhs = match &self.0.rhs {
            CompiledRhs::Explicit { rhs, jacobian } => CompiledRhs::Explicit {
                rhs: rhs.interpreted(),
                jacobian: jacobian.interpreted(),
            },
            CompiledRhs::MassMatrix {
                n, rhs, jacobian, ..
            } => CompiledRhs::MassMatrix {
                n: *n,
                rhs: rhs.interpreted(),
                columns: Column::all(jacobian, *n),
                jacobian: jacobian.interpreted(),
            },
        };
        CompiledModel(Arc::new(Inner {
            state: self.0.state,
            params: self.0.params.clone(),
            rhs,
            solution: self.0.solution.as_ref().map(Tape::interpreted),
        }))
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

impl System for TapeSystem {
    fn dim(&self) -> usize {
        self.model.0.state
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        match &self.model.0.rhs {
            CompiledRhs::Explicit { rhs, .. } => {
                rhs.run_with(&mut self.rhs_regs, t, y, dy);
            }
            CompiledRhs::MassMatrix { n, rhs, .. } => {
                let n = *n;
                rhs.run_with(&mut self.rhs_regs, t, y, &mut self.w);
                self.m.copy_from_slice(&self.w[..n * n]);
                dy[..n].copy_from_slice(&y[n..]);
                dy[n..].copy_from_slice(&self.w[n * n..]);
                eliminate(&mut self.m, &mut dy[n..], n);
            }
        }
    }

    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) {
        match &self.model.0.rhs {
            CompiledRhs::Explicit { jacobian, .. } => {
                jacobian.run_with(&mut self.jac_regs, t, y, jac);
            }
            CompiledRhs::MassMatrix {
                n,
                jacobian,
                columns,
                ..
            } => {
                jacobian.run_with(&mut self.jac_regs, t, y, &mut self.dw);
                let (w, m, a, r) = (&self.dw, &mut self.m, &mut self.a, &mut self.r);
                assemble(*n, w, columns, m, a, r, jac);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    /// M = [[2, cos x], [cos x, 3 + p]], f = (v² − sin x, −p y + x v):
    /// w and its derivatives by x, y, u, v written out by hand.
    fn coupled() -> PortableModel {
        let w = [
            "2",
            "cos(x)",
            "cos(x)",
            "3 + p",
            "v^2 - sin(x)",
            "-p*y + x*v",
        ];
        let dx = ["0", "-sin(x)", "-sin(x)", "0", "-cos(x)", "v"];
        let dy = ["0", "0", "0", "0", "0", "-p"];
        let du = ["0"; 6];
        let dv = ["0", "0", "0", "0", "2*v", "x"];
        let jac: Vec<&str> = [w, dx, dy, du, dv].concat();
        PortableModel {
            time: "t".into(),
            state: texts(&["x", "y", "u", "v"]),
            params: texts(&["p"]),
            rhs_order: None,
            rhs: RhsForm::MassMatrix {
                coordinates: 2,
                rhs: Program {
                    temps: vec![],
                    outputs: texts(&w),
                },
                jacobian: Program {
                    temps: vec![],
                    outputs: texts(&jac),
                },
            },
            solution: None,
        }
    }

    #[test]
    fn the_solve_inside_the_formulas_is_the_solve_after_the_tape() {
        let m = coupled();
        let (inside, after) = (m.compile().unwrap(), m.compile_solving(0).unwrap());
        assert!(matches!(inside.0.rhs, CompiledRhs::Explicit { .. }));
        assert!(matches!(after.0.rhs, CompiledRhs::MassMatrix { .. }));
        let p = 0.7;
        let (mut a, mut b) = (inside.system(&[p]), after.system(&[p]));
        for (i, y) in [[0.3, -0.2, 0.5, 1.1], [2.0, 0.4, -1.3, 0.2]]
            .iter()
            .enumerate()
        {
            let (x, yy, u, v) = (y[0], y[1], y[2], y[3]);
            // Q'' by Cramer's rule, by hand
            let (m01, m11) = (f64::cos(x), 3.0 + p);
            let (f0, f1) = (v * v - x.sin(), -p * yy + x * v);
            let det = 2.0 * m11 - m01 * m01;
            let want = [
                u,
                v,
                (m11 * f0 - m01 * f1) / det,
                (2.0 * f1 - m01 * f0) / det,
            ];
            let (mut da, mut db) = ([0.0; 4], [0.0; 4]);
            a.rhs(0.0, y, &mut da);
            b.rhs(0.0, y, &mut db);
            for k in 0..4 {
                assert!(
                    (da[k] - want[k]).abs() < 1e-14,
                    "{i} {k}: {da:?} vs {want:?}"
                );
                assert!(
                    (db[k] - want[k]).abs() < 1e-14,
                    "{i} {k}: {db:?} vs {want:?}"
                );
            }
            // the Jacobian against central differences of the right-hand side
            let (mut ja, mut jb) = ([0.0; 16], [0.0; 16]);
            a.jacobian(0.0, y, &mut ja);
            b.jacobian(0.0, y, &mut jb);
            for j in 0..4 {
                let h = 1e-6;
                let (mut yp, mut ym) = (*y, *y);
                yp[j] += h;
                ym[j] -= h;
                let (mut fp, mut fm) = ([0.0; 4], [0.0; 4]);
                a.rhs(0.0, &yp, &mut fp);
                a.rhs(0.0, &ym, &mut fm);
                for r in 0..4 {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    assert!(
                        (ja[r * 4 + j] - fd).abs() < 1e-8,
                        "{i} ({r}, {j}): {} vs {fd}",
                        ja[r * 4 + j]
                    );
                    assert!(
                        (ja[r * 4 + j] - jb[r * 4 + j]).abs() < 1e-14,
                        "{i} ({r}, {j})"
                    );
                }
            }
        }
    }
}
