//! The mass-matrix form M(Q, τ) Q'' = f solved inside the formulas, for
//! n ≤ 3 coordinates: the right-hand side and the Jacobian as programs whose
//! outputs are y' and ∂y'/∂y themselves, so that one tape (one piece of
//! machine code) computes each, the solve included.
//!
//! With C the adjugate of M and d = det M (Cramer's rule, as the generated
//! modules solve): Q'' = C f / d; the Jacobian's column j is
//! M⁻¹(∂f/∂yⱼ − ∂M/∂yⱼ Q''), over the entries of ∂M/∂yⱼ and ∂f/∂yⱼ that
//! are not identically zero only. Larger systems are solved after the tape
//! ran: [`assemble`], [`eliminate`].

use super::portable::Program;
use super::tape::Tape;

/// The largest n solved inside the formulas.
pub(super) const MAX: usize = 3;

/// Names of the new temporaries: a prefix no input or temporary starts with.
struct Names(String);

impl Names {
    fn new<'a>(used: impl Iterator<Item = &'a String> + Clone) -> Names {
        let mut p = "_M".to_string();
        while used.clone().any(|u| u.starts_with(&p)) {
            p.insert(0, '_');
        }
        Names(p)
    }

    fn get(&self, what: &str) -> String {
        format!("{}{what}", self.0)
    }
}

/// The adjugate's entries (i, k) of an n×n matrix named by `m(i, k)`, as
/// formulas, and the determinant.
fn adjugate(n: usize, m: &dyn Fn(usize, usize) -> String) -> (Vec<String>, String) {
    match n {
        1 => (vec!["1".into()], m(0, 0)),
        2 => (
            vec![
                m(1, 1),
                format!("-{}", m(0, 1)),
                format!("-{}", m(1, 0)),
                m(0, 0),
            ],
            format!("{}*{} - {}*{}", m(0, 0), m(1, 1), m(0, 1), m(1, 0)),
        ),
        3 => {
            // cofactor c(r, s) of entry (r, s); adj(i, k) = c(k, i)
            let c = |r: usize, s: usize| {
                let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
                let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
                format!("{}*{} - {}*{}", m(r1, s1), m(r2, s2), m(r1, s2), m(r2, s1))
            };
            let adj = (0..9).map(|e| c(e % 3, e / 3)).collect();
            let det = format!(
                "{}*({}) + {}*({}) + {}*({})",
                m(0, 0),
                c(0, 0),
                m(0, 1),
                c(0, 1),
                m(0, 2),
                c(0, 2)
            );
            (adj, det)
        }
        _ => unreachable!("n = {n} > {MAX}"),
    }
}

/// Temporaries naming w = (M row-major, f), the program's first outputs,
/// the adjugate of M and 1/det M.
fn matrix(n: usize, p: &Program, names: &Names, temps: &mut Vec<(String, String)>) {
    for (e, text) in p.outputs[..n * n + n].iter().enumerate() {
        temps.push((names.get(&format!("w{e}")), text.clone()));
    }
    let m = |i: usize, k: usize| names.get(&format!("w{}", i * n + k));
    let (adj, det) = adjugate(n, &m);
    for (e, a) in adj.into_iter().enumerate() {
        temps.push((names.get(&format!("adj{e}")), a));
    }
    temps.push((names.get("inv"), format!("1/({det})")));
}

/// y' = (y_{n..2n}, C f / d) from the right-hand side program of the mass-
/// matrix form (outputs M row-major, then f); `state` the state names.
pub(super) fn rhs(n: usize, state: &[String], rhs: &Program) -> Program {
    let names = Names::new(state.iter().chain(rhs.temps.iter().map(|t| &t.0)));
    let mut temps = rhs.temps.clone();
    matrix(n, rhs, &names, &mut temps);
    let mut outputs: Vec<String> = state[n..2 * n].to_vec();
    for i in 0..n {
        let sum: Vec<String> = (0..n)
            .map(|k| {
                format!(
                    "{}*{}",
                    names.get(&format!("adj{}", i * n + k)),
                    names.get(&format!("w{}", n * n + k))
                )
            })
            .collect();
        outputs.push(format!("({})*{}", sum.join(" + "), names.get("inv")));
    }
    Program { temps, outputs }
}

/// ∂y'/∂y, row-major 2n×2n, from the Jacobian program of the mass-matrix
/// form (outputs w, ∂w/∂y₀, …, w = (M row-major, f)), over the entries
/// `columns` lists ([`Column::all`] of that program's tape).
pub(super) fn jacobian(n: usize, state: &[String], jac: &Program, columns: &[Column]) -> Program {
    let names = Names::new(state.iter().chain(jac.temps.iter().map(|t| &t.0)));
    let name = |s: String| names.get(&s);
    let mut temps = jac.temps.clone();
    matrix(n, jac, &names, &mut temps);
    // M⁻¹ = C / d, and Q'' = M⁻¹ f
    for e in 0..n * n {
        temps.push((
            name(format!("minv{e}")),
            format!("{}*{}", name(format!("adj{e}")), name("inv".into())),
        ));
    }
    let minv_times = |i: usize, v: &dyn Fn(usize) -> String| {
        (0..n)
            .map(|k| format!("{}*{}", name(format!("minv{}", i * n + k)), v(k)))
            .collect::<Vec<_>>()
            .join(" + ")
    };
    for i in 0..n {
        let f = |k: usize| name(format!("w{}", n * n + k));
        temps.push((name(format!("a{i}")), minv_times(i, &f)));
    }
    let ny = 2 * n;
    let mut outputs = vec!["0".to_string(); ny * ny];
    for i in 0..n {
        outputs[i * ny + n + i] = "1".into();
    }
    for (j, col) in columns.iter().enumerate() {
        if col.mass.is_empty() && col.forcing.is_empty() {
            continue;
        }
        // r = ∂f/∂yⱼ − ∂M/∂yⱼ Q'', from the entries not identically zero
        let mut r = vec![Vec::new(); n];
        for &(i, at) in &col.forcing {
            r[i].push(format!("({})", jac.outputs[at]));
        }
        for &(i, k, at) in &col.mass {
            r[i].push(format!("-({})*{}", jac.outputs[at], name(format!("a{k}"))));
        }
        for (i, ri) in r.iter().enumerate() {
            let text = if ri.is_empty() {
                "0".into()
            } else {
                ri.join(" ")
            };
            temps.push((name(format!("r{j}_{i}")), text));
        }
        for i in 0..n {
            let rk = |k: usize| name(format!("r{j}_{k}"));
            outputs[(n + i) * ny + j] = minv_times(i, &rk);
        }
    }
    Program { temps, outputs }
}

// Beyond n = 3: M factored after the tape ran.

/// Where ∂M/∂yⱼ and ∂f/∂yⱼ of one state component yⱼ are not identically
/// zero: the entries the Jacobian's column j is assembled from.
pub(super) struct Column {
    /// (i, k, index in the Jacobian tape's outputs) of ∂Mᵢₖ/∂yⱼ.
    pub(super) mass: Vec<(usize, usize, usize)>,
    /// (i, index) of ∂fᵢ/∂yⱼ.
    pub(super) forcing: Vec<(usize, usize)>,
}

impl Column {
    /// The columns of a mass-matrix Jacobian tape of n coordinates (outputs
    /// w, ∂w/∂y₀, …, w = (M row-major, f)).
    pub(super) fn all(jacobian: &Tape, n: usize) -> Vec<Column> {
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

/// The Jacobian of the mass-matrix form from w, ∂w/∂y₀, … (the Jacobian
/// tape's outputs): M⁻¹ once (into `minv`); Q'' = M⁻¹ f (into `a`), then
/// column j of ∂Q''/∂y is M⁻¹(∂f/∂yⱼ − ∂M/∂yⱼ Q''), from the entries not
/// identically zero only ([`Column`]).
pub(super) fn assemble(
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

/// The inverse of m (row-major n×n) into `out`, by Gaussian elimination of
/// the identity's columns (n > 3: smaller systems are solved inside the
/// formulas).
fn invert(m: &[f64], out: &mut [f64], n: usize) {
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

/// Gaussian elimination with partial pivoting (m overwritten, b becomes x).
pub(super) fn eliminate(m: &mut [f64], b: &mut [f64], n: usize) {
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
