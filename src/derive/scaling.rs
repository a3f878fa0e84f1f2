//! The nondimensional scaling: τ = κt and Qᵢ = cᵢ qᵢ (+ const), so that
//! d/dt = κ d/dτ and qᵢ'' = Q̈ᵢ / (cᵢ κ²); the parameter substitutions are
//! applied until none is left. One coordinate: its acceleration rewritten.
//! Coupled systems: the mass-matrix form rewritten, M̃ Q'' = f̃, and the
//! accelerations by Cramer's rule on it (numerators and determinant
//! expanded, the quotients not normal-formed).

use crate::derive::euler_lagrange::{
    Accelerations, EquationsOfMotion, cramer_numerators, determinant, sample_point,
};
use crate::derive::expansion::ExpansionError;
use crate::model::Model;
use crate::symbolic::names::velocity;
use crate::symbolic::{atom, diff, eval, subs, symbols, var};
use std::collections::{BTreeSet, HashMap};
use symbolica::atom::{Atom, AtomCore};

/// The equations in scaled variables.
#[derive(Clone, Debug)]
pub struct ScaledSystem {
    /// New time τ.
    pub time: String,
    /// Scaled coordinates.
    pub coordinates: Vec<String>,
    /// Parameters of the scaled equations.
    pub parameters: Vec<String>,
    /// The large parameter μ.
    pub large_parameter: String,
    /// qᵢ'' exactly, in the scaled variables.
    pub accelerations: Vec<Atom>,
    /// Coupled systems: the scaled mass-matrix form the accelerations are
    /// solved from (`None` for one coordinate).
    pub mass_form: Option<MassForm>,
}

/// The scaled equations M̃(Q, τ) Q'' = f̃(Q, Q', τ), physical symbols that
/// cancel from M̃⁻¹ f̃ set to 1, and their solution by Cramer's rule,
/// Qᵢ'' = 𝒩ᵢ / (cᵢκ² 𝒟) with 𝒟 = det M̂, 𝒩ᵢ = det M̂ᵢ (column i replaced by f̃)
/// and M̂ᵢⱼ = M̃ᵢⱼ/(cⱼκ²) the physical mass matrix in the scaled variables.
#[derive(Clone, Debug)]
pub struct MassForm {
    /// M̃ᵢⱼ = Mᵢⱼ cⱼ κ² in the scaled variables.
    pub mass_matrix: Vec<Vec<Atom>>,
    /// f̃ᵢ in the scaled variables.
    pub forcing: Vec<Atom>,
    /// The column factors cᵢκ², expanded (filled in by [`scale`]).
    pub column_factors: Vec<Atom>,
    /// 𝒩ᵢ = det M̂ᵢ, expanded (filled in by [`scale`]).
    pub numerators: Vec<Atom>,
    /// 𝒟 = det M̂, expanded (filled in by [`scale`]).
    pub determinant: Atom,
}

fn scaling_err(
    model: &Model,
    l: Option<&crate::model::Located>,
    field: &str,
    msg: String,
) -> ExpansionError {
    ExpansionError::Scaling(model.error_at(l, field, msg))
}

/// The change of variables alone: Qᵢ = expr(qᵢ), Q̇ᵢ = cᵢ κ qᵢ', t = τ/κ, applied
/// to `exprs`. Returns the transformed expressions and the factors cᵢ = ∂Qᵢ/∂qᵢ.
pub fn change_variables(
    exprs: &[Atom],
    time: &str,
    model: &Model,
) -> Result<(Vec<Atom>, Vec<Atom>), ExpansionError> {
    let s = &model.scaling;
    let kappa = atom(&s.time_factor.expr);
    let mut exprs = exprs.to_vec();
    let mut factors = Vec::new();
    for (old, new, by) in &s.coordinates {
        let e = atom(&by.expr);
        let c = diff(&e, new).expand();
        if symbols(&c).contains(new) {
            return Err(scaling_err(
                model,
                Some(by),
                "",
                format!("the scaling of '{old}' must be affine in '{new}'"),
            ));
        }
        if c.is_zero() {
            return Err(scaling_err(
                model,
                Some(by),
                "",
                format!("the scaling of '{old}' does not depend on '{new}'"),
            ));
        }
        let v_new = &c * &kappa * var(&velocity(new));
        for x in exprs.iter_mut() {
            *x = subs(x, &velocity(old), &v_new);
            *x = subs(x, old, &e);
        }
        factors.push(c);
    }
    let t_old = var(&s.time) / &kappa;
    for x in exprs.iter_mut() {
        *x = subs(x, time, &t_old);
    }
    Ok((exprs, factors))
}

/// The scaling's parameter substitutions, applied until none is left (a cycle
/// of substitutions is an error).
pub fn substitute_parameters(exprs: &mut [Atom], model: &Model) -> Result<(), ExpansionError> {
    let s = &model.scaling;
    // a substitution that leads back to its own symbol never terminates
    for start in s.substitute.keys() {
        let mut stack: Vec<String> = vec![start.clone()];
        let mut seen = BTreeSet::new();
        while let Some(p) = stack.pop() {
            let Some(e) = s.substitute.get(&p) else {
                continue;
            };
            for (n, _) in e.expr.symbols() {
                if n == *start {
                    return Err(scaling_err(
                        model,
                        Some(e),
                        "",
                        format!("the substitutions of '{start}' form a cycle (through '{p}')"),
                    ));
                }
                if seen.insert(n.clone()) {
                    stack.push(n);
                }
            }
        }
    }
    // parameter substitutions, until none is left
    for _ in 0..=s.substitute.len() + 1 {
        let mut changed = false;
        for (p, e) in &s.substitute {
            let e = atom(&e.expr);
            for x in exprs.iter_mut() {
                if symbols(x).contains(p) {
                    *x = subs(x, p, &e);
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    Ok(())
}

/// The physical M q̈ = f in the scaled variables, the parameter substitutions
/// applied (the matrix M̂ = M, unscaled columns, and f̃), with the column
/// factors cⱼκ² of q̈ⱼ = cⱼ κ² Qⱼ'' (so M̃ᵢⱼ = M̂ᵢⱼ cⱼκ²). Physical symbols left
/// over are kept: they must cancel from the accelerations ([`scale`] checks
/// it and sets them to 1).
fn scaled_mass_form_raw(
    eom: &EquationsOfMotion,
    model: &Model,
) -> Result<(MassForm, Vec<Atom>), ExpansionError> {
    let n = eom.coordinates.len();
    let kappa = atom(&model.scaling.time_factor.expr);
    let flat: Vec<Atom> = eom
        .mass_matrix
        .iter()
        .flatten()
        .chain(eom.forcing.iter())
        .cloned()
        .collect();
    let (mut xs, factors) = change_variables(&flat, &eom.time, model)?;
    // the column factors cⱼκ², substituted with the rest
    xs.extend(factors.iter().map(|c| c * &kappa * &kappa));
    substitute_parameters(&mut xs, model)?;
    for x in xs.iter_mut() {
        *x = x.expand();
    }
    let columns = xs.split_off(n * n + n);
    let forcing = xs.split_off(n * n);
    let mass_matrix = xs.chunks(n).map(|r| r.to_vec()).collect();
    Ok((
        MassForm {
            mass_matrix,
            forcing,
            column_factors: Vec::new(),
            numerators: Vec::new(),
            determinant: Atom::num(0),
        },
        columns,
    ))
}

/// The scaled coordinates, and every symbol the scaled equations may use:
/// time, coordinates, velocities, parameters.
fn scaled_symbols(model: &Model) -> (Vec<String>, BTreeSet<String>) {
    let s = &model.scaling;
    let coordinates: Vec<String> = s.coordinates.iter().map(|c| c.1.clone()).collect();
    let allowed = std::iter::once(s.time.clone())
        .chain(coordinates.iter().cloned())
        .chain(coordinates.iter().map(|q| velocity(q)))
        .chain(s.parameters.iter().cloned())
        .collect();
    (coordinates, allowed)
}

/// Apply the model's scaling. One coordinate: the physical acceleration
/// rewritten, qᵢ'' = q̈ᵢ/(cᵢ κ²), expanded. Coupled systems: the scaled
/// mass-matrix form, and the accelerations by Cramer's rule on it,
/// Qᵢ'' = 𝒩ᵢ / (cᵢκ² 𝒟) ([`MassForm`]; numerators and determinant expanded,
/// the quotient not normal-formed).
pub fn scale(
    eom: &EquationsOfMotion,
    acc: &Accelerations,
    model: &Model,
) -> Result<ScaledSystem, ExpansionError> {
    let s = &model.scaling;
    let kappa = atom(&s.time_factor.expr);
    let (coordinates, allowed) = scaled_symbols(model);
    let mut form = None;
    let mut columns = Vec::new();
    let mut exprs = Vec::new();
    if acc.coordinates.len() > 1 {
        let raw;
        (raw, columns) = scaled_mass_form_raw(eom, model)?;
        form = Some(raw);
    } else {
        let factors;
        (exprs, factors) = change_variables(&acc.exprs, &acc.time, model)?;
        for (x, c) in exprs.iter_mut().zip(&factors) {
            *x = (x.clone() / (c * &kappa * &kappa)).expand();
        }
        substitute_parameters(&mut exprs, model)?;
        for x in exprs.iter_mut() {
            *x = x.expand();
        }
    }
    // every symbol of the accelerations (of the whole mass form when
    // coupled), and their values at a point
    let names: BTreeSet<String> = match &form {
        Some(f) => f
            .mass_matrix
            .iter()
            .flatten()
            .chain(&f.forcing)
            .chain(&columns)
            .flat_map(symbols)
            .collect(),
        None => exprs.iter().flat_map(symbols).collect(),
    };
    let values = |env: &HashMap<String, f64>| -> Option<Vec<f64>> {
        match &form {
            // M̂ x = f̃, Qᵢ'' = xᵢ/(cᵢκ²)
            Some(f) => f
                .solve_at(env)?
                .iter()
                .zip(&columns)
                .map(|(x, c)| Some(x / eval(c, env).ok()?))
                .collect(),
            None => exprs.iter().map(|x| eval(x, env).ok()).collect(),
        }
    };
    let mut cancelled = BTreeSet::new();
    for leftover in names.difference(&allowed) {
        if s.substitute.contains_key(leftover) {
            return Err(scaling_err(
                model,
                None,
                "scaling.substitute",
                format!("the substitutions of '{leftover}' form a cycle"),
            ));
        }
        // A physical symbol may cancel without appearing to (x·y/(x·z)):
        // check numerically that the values do not depend on it, then drop it.
        for seed in 0..3 {
            let mut env = sample_point(names.iter().cloned(), &s.parameters, seed);
            env.insert(leftover.clone(), 1.0);
            let a = values(&env);
            env.insert(leftover.clone(), 1.7);
            let b = values(&env);
            let same = |i: usize| match (&a, &b) {
                (Some(a), Some(b)) => (a[i] - b[i]).abs() <= 1e-10 * (1.0 + a[i].abs()),
                _ => false,
            };
            if let Some(q) = (0..coordinates.len())
                .find(|&i| !same(i))
                .map(|i| &coordinates[i])
            {
                return Err(scaling_err(
                    model,
                    None,
                    "scaling",
                    format!(
                        "after scaling, the acceleration of '{q}' still depends on '{leftover}': add a substitution for it to scaling.substitute or list it in scaling.parameters"
                    ),
                ));
            }
        }
        cancelled.insert(leftover.clone());
    }
    let one = Atom::num(1);
    let cancel = |x: &mut Atom| {
        for c in &cancelled {
            *x = subs(x, c, &one);
        }
        *x = x.expand();
    };
    if let Some(f) = form.as_mut() {
        f.mass_matrix.iter_mut().flatten().for_each(cancel);
        f.forcing.iter_mut().for_each(cancel);
        columns.iter_mut().for_each(cancel);
        // Qᵢ'' = det M̂ᵢ / (cᵢκ² det M̂), then M̃ = M̂ with its columns scaled
        f.determinant = determinant(&f.mass_matrix);
        f.numerators = cramer_numerators(&f.mass_matrix, &f.forcing);
        exprs = f
            .numerators
            .iter()
            .zip(&columns)
            .map(|(x, c)| x / (c * &f.determinant))
            .collect();
        for row in f.mass_matrix.iter_mut() {
            for (e, c) in row.iter_mut().zip(&columns) {
                *e = (&*e * c).expand();
            }
        }
        f.column_factors = columns;
    } else {
        exprs.iter_mut().for_each(cancel);
    }
    Ok(ScaledSystem {
        time: s.time.clone(),
        coordinates,
        parameters: s.parameters.clone(),
        large_parameter: s.large_parameter.clone(),
        accelerations: exprs,
        mass_form: form,
    })
}

impl MassForm {
    /// The solution x = M⁻¹ f of this form at a point (LU with partial
    /// pivoting; for M̃ the accelerations Q''); `None` where an entry does not
    /// evaluate or the matrix is singular.
    pub fn solve_at(&self, env: &HashMap<String, f64>) -> Option<Vec<f64>> {
        let n = self.forcing.len();
        let mut m = nalgebra::DMatrix::zeros(n, n);
        for (i, row) in self.mass_matrix.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                m[(i, j)] = eval(e, env).ok()?;
            }
        }
        let f: Vec<f64> = self
            .forcing
            .iter()
            .map(|e| eval(e, env).ok())
            .collect::<Option<_>>()?;
        let x = m.lu().solve(&nalgebra::DVector::from_vec(f))?;
        x.iter()
            .all(|v| v.is_finite())
            .then(|| x.iter().copied().collect())
    }
}
