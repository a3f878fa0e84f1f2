//! The closed-form response of a slow flow ([`crate::solve::scales`]) at
//! numbers: the fixed points a > 0 of the frequency-response relation
//! R(a, σ) = 0, traced along a (R is a polynomial in σ, whose real roots
//! each a gives), each with its stability from the Cartesian flow's Jacobian
//! (stable where its trace is negative, or zero at an undamped flow's
//! centres, and its determinant positive).

use super::{AnalysisError, ResponseError};
use crate::solve::fourier::{Kind, Trig};
use crate::solve::scales::SlowFlow;
use crate::symbolic::var;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore};

/// An atom's value at `env`, its failure a [`AnalysisError::Response`].
fn eval(a: &Atom, env: &HashMap<String, f64>) -> Result<f64, AnalysisError> {
    crate::symbolic::eval(a, env).map_err(|e| ResponseError::Symbolic(e.to_string()).into())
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

/// R(a, σ) = Σ c_k(a) σ^k and the slow flow's polar form, ready to be
/// evaluated at numbers.
struct Relation<'a> {
    flow: &'a SlowFlow,
    coefficients: Vec<(u32, Atom)>,
    degree: usize,
    radial: Trig,
    angular: Trig,
    /// The harmonic m of the phase in the polar flow.
    m: u32,
}

impl<'a> Relation<'a> {
    fn new(flow: &'a SlowFlow) -> Result<Relation<'a>, AnalysisError> {
        let r = flow.response.as_ref().ok_or(ResponseError::NoRelation)?;
        let sigma = &flow.detuning.detuning;
        let s = var(sigma);
        let mut coefficients: Vec<(u32, Atom)> = Vec::new();
        for (key, c) in r
            .expand()
            .coefficient_list::<u8>(std::slice::from_ref(&s))
            .iter()
        {
            let e = crate::symbolic::monomial_exponents(key, std::slice::from_ref(sigma))
                .ok_or_else(|| ResponseError::NotPolynomial {
                    sigma: sigma.clone(),
                })?;
            coefficients.push((e[0], c.clone()));
        }
        let degree = coefficients.iter().map(|c| c.0).max().unwrap_or(0) as usize;
        let polar = flow.polar_flow.each_ref().map(|p| {
            Trig::from_atom(p, &flow.polar[1]).map_err(|e| ResponseError::Symbolic(e.to_string()))
        });
        let [radial, angular] = [polar[0].clone()?, polar[1].clone()?];
        let m = radial
            .terms
            .keys()
            .chain(angular.terms.keys())
            .map(|k| k.0)
            .find(|h| *h > 0)
            .ok_or(ResponseError::NoPhase)?;
        Ok(Relation {
            flow,
            coefficients,
            degree,
            radial,
            angular,
            m,
        })
    }

    /// The real σ in `sigmas` with R(a, σ) = 0, ascending.
    fn roots(
        &self,
        a: f64,
        values: &HashMap<String, f64>,
        sigmas: (f64, f64),
    ) -> Result<Vec<f64>, AnalysisError> {
        let mut env = values.clone();
        env.insert(self.flow.polar[0].clone(), a);
        let mut c = vec![0.0; self.degree + 1];
        for (k, atom) in &self.coefficients {
            c[*k as usize] += eval(atom, &env)?;
        }
        if let Some(bad) = c.iter().find(|x| !x.is_finite()) {
            return Err(ResponseError::NotFinite {
                value: *bad,
                amplitude: a,
            }
            .into());
        }
        let mut roots = real_roots(&c);
        roots.retain(|x| (sigmas.0..=sigmas.1).contains(x));
        roots.sort_by(f64::total_cmp);
        Ok(roots)
    }

    /// The fixed point (σ, a) with its stability.
    fn point(
        &self,
        sigma: f64,
        a: f64,
        values: &HashMap<String, f64>,
    ) -> Result<ResponsePoint, AnalysisError> {
        let mut env = values.clone();
        env.insert(self.flow.polar[0].clone(), a);
        env.insert(self.flow.detuning.detuning.clone(), sigma);
        Ok(ResponsePoint {
            sigma,
            amplitude: a,
            stable: stable(self.flow, &self.radial, &self.angular, self.m, &env)?,
        })
    }
}

/// The closed-form response asked for: the other parameters' values, the
/// detuning's range, the amplitudes traced.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseRequest {
    /// Every parameter of the slow flow but the detuning.
    pub values: HashMap<String, f64>,
    /// The detuning's range, increasing.
    pub sigmas: (f64, f64),
    /// The largest amplitude traced (`None`: [`amplitude_reach`]).
    pub amplitude_max: Option<f64>,
    /// Amplitudes traced, in equal steps of (0, amplitude_max].
    pub points: usize,
}

impl ResponseRequest {
    /// The command line's defaults: the reach found, 1000 amplitudes.
    pub fn new(values: HashMap<String, f64>, sigmas: (f64, f64)) -> ResponseRequest {
        ResponseRequest {
            values,
            sigmas,
            amplitude_max: None,
            points: 1000,
        }
    }

    /// The request's own numbers in range: a finite increasing range, a
    /// positive amplitude, 10 to 10⁶ points.
    pub fn check(&self) -> Result<(), AnalysisError> {
        let invalid = |field: &'static str, why: String| AnalysisError::Invalid { field, why };
        let (from, to) = self.sigmas;
        if !(from.is_finite() && to.is_finite() && from < to) {
            return Err(invalid(
                "sigmas",
                format!("the range {from}:{to} must be finite and increasing"),
            ));
        }
        if let Some(a) = self.amplitude_max.filter(|a| !(a.is_finite() && *a > 0.0)) {
            return Err(invalid(
                "amplitude_max",
                format!("must be a positive number, got {a}"),
            ));
        }
        if !(10..=1_000_000).contains(&self.points) {
            return Err(invalid(
                "points",
                format!("must lie in 10..=1000000, got {}", self.points),
            ));
        }
        Ok(())
    }
}

/// The response traced: its pieces, their folds and the backbone.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// The largest amplitude traced.
    pub amplitude_max: f64,
    /// The fixed points, as pieces of curve ([`response_curve`]).
    pub pieces: Vec<Vec<ResponsePoint>>,
    /// Where the pieces fold ([`folds`]).
    pub folds: Vec<ResponsePoint>,
    /// The backbone σ(a) at the amplitudes traced, as (σ, a) within the
    /// range (empty where the flow has none).
    pub backbone: Vec<[f64; 2]>,
}

/// The response `request` asks of `flow`: the amplitude reach (unless
/// given), the fixed points, the folds and the backbone.
///
/// ```
/// # pendula::symbolic::session::ensure();
/// use pendula::analysis::response::{ResponseRequest, response};
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/damped_duffing.toml");
/// let m = pendula::Model::load(std::path::Path::new(file)).unwrap();
/// let (_, flow) = pendula::slow_flow_near(&m, "weak", "Omega = 1 + sigma*mu^-2").unwrap();
/// let values = [("delta", 0.1), ("beta3", 1.0), ("f", 0.1)].map(|(k, v)| (k.to_string(), v));
/// let traced = response(&flow, &ResponseRequest::new(values.into(), (-1.0, 1.0))).unwrap();
/// // the weak Duffing X'' + Ω² X = μ⁻²(f cos τ − δ X' − β₃ X³) near Ω = 1: at the
/// // top of the response the drive balances the damping, δ a = f, so a = f/δ = 1
/// let top = traced.pieces.iter().flatten().map(|p| p.amplitude).fold(0.0, f64::max);
/// assert!((top - 1.0).abs() < 2e-3, "{top}");
/// assert_eq!(traced.folds.len(), 2); // the hysteresis loop's two folds
/// ```
pub fn response(flow: &SlowFlow, request: &ResponseRequest) -> Result<Response, AnalysisError> {
    request.check()?;
    let (values, sigmas) = (&request.values, request.sigmas);
    let a_max = match request.amplitude_max {
        Some(a) => a,
        None => {
            amplitude_reach(flow, values, sigmas)?.ok_or(ResponseError::Empty { a_max: None })?
        }
    };
    let pieces = response_curve(flow, values, a_max, request.points, sigmas)?;
    if pieces.is_empty() {
        return Err(ResponseError::Empty { a_max: Some(a_max) }.into());
    }
    let backbone = match &flow.backbone {
        Some(b) => (1..=request.points)
            .map(|i| {
                let a = a_max * i as f64 / request.points as f64;
                let mut env = values.clone();
                env.insert(flow.polar[0].clone(), a);
                crate::symbolic::eval(b, &env).map(|s| [s, a])
            })
            .filter(|p| {
                p.as_ref()
                    .map_or(true, |p| (sigmas.0..=sigmas.1).contains(&p[0]))
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ResponseError::Backbone(e.to_string()))?,
        None => Vec::new(),
    };
    Ok(Response {
        amplitude_max: a_max,
        folds: folds(&pieces),
        pieces,
        backbone,
    })
}

/// The largest amplitude worth tracing: 1.1 times the largest a on a
/// geometric grid of [1e-6, 1e6] (20 points a decade) at which R(a, σ) = 0
/// has a root in `sigmas`; `None` where no a has one, an error where the
/// grid's last one still has (the response is unbounded in the range).
pub fn amplitude_reach(
    flow: &SlowFlow,
    values: &HashMap<String, f64>,
    sigmas: (f64, f64),
) -> Result<Option<f64>, AnalysisError> {
    let relation = Relation::new(flow)?;
    let grid = (0..=240).map(|i| 1e-6 * 10f64.powf(i as f64 / 20.0));
    let mut reach = None;
    for a in grid {
        if !relation.roots(a, values, sigmas)?.is_empty() {
            reach = Some(a);
        }
    }
    match reach {
        Some(a) if a >= 1e6 * (1.0 - 1e-9) => Err(ResponseError::Unbounded { sigmas }.into()),
        a => Ok(a.map(|a| 1.1 * a)),
    }
}

/// The fixed points for a on `n` equal steps of (0, `a_max`] and σ in
/// `sigmas`, at `values` of the other parameters, as pieces of curve: each
/// root continues the piece whose last σ is nearest; pieces that end at the
/// same point (two roots merging, as the response's two sides at its top)
/// are joined into one.
pub fn response_curve(
    flow: &SlowFlow,
    values: &HashMap<String, f64>,
    a_max: f64,
    n: usize,
    sigmas: (f64, f64),
) -> Result<Vec<Vec<ResponsePoint>>, AnalysisError> {
    let relation = Relation::new(flow)?;
    // pieces: each root joins the open piece whose last σ is nearest (within
    // a tenth of the σ range); pieces left without a root close
    let reach = 0.1 * (sigmas.1 - sigmas.0);
    let mut pieces: Vec<Vec<ResponsePoint>> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for i in 1..=n {
        let a = a_max * i as f64 / n as f64;
        let mut next = Vec::new();
        let mut free = open.clone();
        for x in relation.roots(a, values, sigmas)? {
            let point = relation.point(x, a, values)?;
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
    Ok(joined(pieces, 0.1 * reach))
}

/// Pieces that start at the same amplitude within `gap` in σ (two roots
/// born together, as a subharmonic's two branches at their lowest amplitude)
/// joined into one, the first reversed; then those that end so (two roots
/// merging, as a primary response's two sides at its top), the second
/// reversed.
fn joined(mut pieces: Vec<Vec<ResponsePoint>>, gap: f64) -> Vec<Vec<ResponsePoint>> {
    let meet = |p: &ResponsePoint, q: &ResponsePoint| {
        p.amplitude == q.amplitude && (p.sigma - q.sigma).abs() < gap
    };
    let mut i = 0;
    while i < pieces.len() {
        let j = (i + 1..pieces.len()).find(
            |&j| matches!((pieces[i].first(), pieces[j].first()), (Some(p), Some(q)) if meet(p, q)),
        );
        match j {
            Some(j) => {
                let b = pieces.remove(j);
                pieces[i].reverse();
                pieces[i].extend(b);
            }
            None => i += 1,
        }
    }
    let mut i = 0;
    while i < pieces.len() {
        let j = (i + 1..pieces.len()).find(
            |&j| matches!((pieces[i].last(), pieces[j].last()), (Some(p), Some(q)) if meet(p, q)),
        );
        match j {
            Some(j) => {
                let b = pieces.remove(j);
                pieces[i].extend(b.into_iter().rev());
            }
            None => i += 1,
        }
    }
    pieces
}

/// The folds of a response: the points where σ turns along a piece,
/// σ descending.
pub fn folds(pieces: &[Vec<ResponsePoint>]) -> Vec<ResponsePoint> {
    let mut out = Vec::new();
    for p in pieces {
        for w in p.windows(3) {
            let (d0, d1) = (w[1].sigma - w[0].sigma, w[2].sigma - w[1].sigma);
            if d0 * d1 < 0.0 {
                out.push(w[1]);
            }
        }
    }
    out.sort_by(|a, b| b.sigma.total_cmp(&a.sigma));
    out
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
/// cos mβ, sin mβ), then the Cartesian Jacobian's trace and determinant
/// (stable where the trace is negative, or zero as in an undamped flow's
/// centres, and the determinant positive).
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
    // a centre (trace zero: an undamped slow flow) is neutrally stable
    let scale = j(0, 0)?.abs() + j(1, 1)?.abs() + 1.0;
    Ok(trace <= 1e-12 * scale && det > 0.0)
}
