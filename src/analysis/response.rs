//! The closed-form response of a slow flow ([`crate::solve::scales`]) at
//! numbers: the fixed points a > 0 of the frequency-response relation
//! R(a, σ) = 0, traced along a (R is a polynomial in σ, whose real roots
//! each a gives), each with its stability from the Cartesian flow's Jacobian
//! (stable where its trace is negative and its determinant positive).

use super::AnalysisError;
use crate::solve::fourier::{Kind, Trig};
use crate::solve::scales::SlowFlow;
use crate::symbolic::var;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// An atom's value at `env`, its failure a [`AnalysisError::Response`].
fn eval(a: &Atom, env: &HashMap<String, f64>) -> Result<f64, AnalysisError> {
    crate::symbolic::eval(a, env).map_err(|e| AnalysisError::Response(e.to_string()))
}

/// One fixed point of the slow flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResponsePoint {
    /// The detuning σ.
    pub sigma: f64,
    /// The amplitude a > 0.
    pub amplitude: f64,
    /// Whether the fixed point is stable.
    pub stable: bool,
}

/// The fixed points for a on `n` equal steps of (0, `a_max`] and σ in
/// `sigmas`, at `values` of the other parameters, as pieces of curve: each
/// root continues the piece whose last σ is nearest.
pub fn response_curve(
    flow: &SlowFlow,
    values: &HashMap<String, f64>,
    a_max: f64,
    n: usize,
    sigmas: (f64, f64),
) -> Result<Vec<Vec<ResponsePoint>>, AnalysisError> {
    let fail = |why: String| AnalysisError::Response(why);
    let r = flow
        .response
        .as_ref()
        .ok_or_else(|| fail("the slow flow has no frequency-response relation".into()))?;
    let sigma = &flow.detuning.detuning;
    let s = var(sigma);
    // R = Σ c_k(a) σ^k
    let mut coefficients: Vec<(u32, Atom)> = Vec::new();
    for (key, c) in r
        .expand()
        .coefficient_list::<u8>(std::slice::from_ref(&s))
        .iter()
    {
        let e = crate::symbolic::monomial_exponents(key, std::slice::from_ref(sigma))
            .ok_or_else(|| fail(format!("R is not a polynomial in {sigma}")))?;
        coefficients.push((e[0], c.clone()));
    }
    let degree = coefficients.iter().map(|c| c.0).max().unwrap_or(0) as usize;
    let polar = flow
        .polar_flow
        .each_ref()
        .map(|p| Trig::from_atom(p, &flow.polar[1]).map_err(|e| fail(e.to_string())));
    let [radial, angular] = [polar[0].clone()?, polar[1].clone()?];
    let m = radial
        .terms
        .keys()
        .chain(angular.terms.keys())
        .map(|k| k.0)
        .find(|h| *h > 0)
        .ok_or_else(|| fail("the phase does not enter the slow flow".into()))?;
    // pieces: each root joins the open piece whose last σ is nearest (within
    // a tenth of the σ range); pieces left without a root close
    let reach = 0.1 * (sigmas.1 - sigmas.0);
    let mut pieces: Vec<Vec<ResponsePoint>> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for i in 1..=n {
        let a = a_max * i as f64 / n as f64;
        let mut env = values.clone();
        env.insert(flow.polar[0].clone(), a);
        let mut c = vec![0.0; degree + 1];
        for (k, atom) in &coefficients {
            c[*k as usize] += eval(atom, &env)?;
        }
        let mut roots = real_roots(&c);
        roots.retain(|x| (sigmas.0..=sigmas.1).contains(x));
        roots.sort_by(f64::total_cmp);
        let mut next = Vec::new();
        let mut free = open.clone();
        for x in roots {
            env.insert(sigma.clone(), x);
            let point = ResponsePoint {
                sigma: x,
                amplitude: a,
                stable: stable(flow, &radial, &angular, m, &env)?,
            };
            let near = free
                .iter()
                .enumerate()
                .map(|(j, &k)| {
                    (
                        j,
                        (pieces[k]
                            .last()
                            .map_or(f64::INFINITY, |p| (p.sigma - x).abs())),
                    )
                })
                .filter(|(_, d)| *d <= reach)
                .min_by(|u, v| u.1.total_cmp(&v.1));
            let k = match near {
                Some((j, _)) => free.swap_remove(j),
                None => {
                    pieces.push(Vec::new());
                    pieces.len() - 1
                }
            };
            pieces[k].push(point);
            next.push(k);
        }
        open = next;
    }
    pieces.retain(|p| !p.is_empty());
    Ok(pieces)
}

/// The real roots of Σ cₖ xᵏ (companion matrix).
fn real_roots(c: &[f64]) -> Vec<f64> {
    let mut c = c.to_vec();
    while c.len() > 1 && c[c.len() - 1] == 0.0 {
        c.pop();
    }
    let d = c.len() - 1;
    if d == 0 {
        return Vec::new();
    }
    let lead = c[d];
    let companion = nalgebra::DMatrix::from_fn(d, d, |i, j| {
        if j == d - 1 {
            -c[i] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    companion
        .complex_eigenvalues()
        .iter()
        .filter(|z| z.im.abs() <= 1e-9 * (1.0 + z.re.abs()))
        .map(|z| z.re)
        .collect()
}

/// The fixed point's stability: its phase from the polar flow (linear in
/// cos mβ, sin mβ), then the Cartesian Jacobian's trace and determinant.
fn stable(
    flow: &SlowFlow,
    radial: &Trig,
    angular: &Trig,
    m: u32,
    env: &HashMap<String, f64>,
) -> Result<bool, AnalysisError> {
    let c = |t: &Trig, key| -> Result<f64, AnalysisError> {
        Ok(match t.terms.get(&key) {
            Some(a) => eval(a, env)?,
            None => 0.0,
        })
    };
    let (p0, p1, p2) = (
        c(radial, (0, Kind::Cos))?,
        c(radial, (m, Kind::Cos))?,
        c(radial, (m, Kind::Sin))?,
    );
    let (q0, q1, q2) = (
        c(angular, (0, Kind::Cos))?,
        c(angular, (m, Kind::Cos))?,
        c(angular, (m, Kind::Sin))?,
    );
    let det = p1 * q2 - p2 * q1;
    let (cm, sm) = ((-p0 * q2 + q0 * p2) / det, (-p1 * q0 + q1 * p0) / det);
    let beta = sm.atan2(cm) / m as f64;
    let a = env[&flow.polar[0]];
    let mut env = env.clone();
    env.insert(flow.cartesian[0].clone(), a * beta.cos());
    env.insert(flow.cartesian[1].clone(), a * beta.sin());
    let j = |r: usize, k: usize| eval(&flow.jacobian[r][k], &env);
    let (trace, det) = (
        j(0, 0)? + j(1, 1)?,
        j(0, 0)? * j(1, 1)? - j(0, 1)? * j(1, 0)?,
    );
    Ok(trace < 0.0 && det > 0.0)
}
