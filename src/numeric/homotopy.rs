//! All isolated solutions of a square polynomial system F(x) = 0 by
//! total-degree homotopy continuation.
//!
//! H(x, t) = (1 − t) γ G(x) + t F(x), Gᵢ = xᵢ^{dᵢ} − 1 (dᵢ the degree of Fᵢ),
//! starts from the Π dᵢ (Bézout's number) solutions of G, the products of
//! roots of unity, and follows each to t = 1 (an Euler predictor, Newton
//! corrections, the step halved where Newton does not settle), in projective
//! coordinates (x = z/z₀ in a fixed affine chart) so that no path runs off
//! to infinity. With γ a
//! random complex number, no path meets a singular point before t = 1 with
//! probability one (the "gamma trick"), so every isolated solution of F is
//! the end of some path: no branch is missed, which Newton from guesses
//! cannot promise. Paths that end at z₀ = 0 (the solutions of the system's
//! homogenisation at infinity, often singular: their last steps stall as
//! z₀ → 0, and a path that stalls past t = 0.999 with |z₀| below 5 % of |z|
//! is taken to end there) are dropped. Real solutions are
//! the ends whose imaginary parts vanish (to a tolerance), polished by Newton
//! on the real system.

use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

/// A polynomial Σ c · Π xⱼ^{eⱼ} with real coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    /// (c, exponents), exponents over the unknowns.
    pub terms: Vec<(f64, Vec<u32>)>,
}

impl Polynomial {
    /// The total degree.
    pub fn degree(&self) -> u32 {
        self.terms
            .iter()
            .map(|(_, e)| e.iter().sum())
            .max()
            .unwrap_or(0)
    }

    fn value(&self, x: &[C]) -> C {
        self.terms.iter().fold(C::new(0.0, 0.0), |acc, (c, e)| {
            acc + x
                .iter()
                .zip(e)
                .fold(C::new(*c, 0.0), |p, (xi, ei)| p * xi.powu(*ei))
        })
    }

    /// ∂/∂xⱼ at x.
    fn partial(&self, x: &[C], j: usize) -> C {
        self.terms.iter().fold(C::new(0.0, 0.0), |acc, (c, e)| {
            if e[j] == 0 {
                return acc;
            }
            let mut p = C::new(*c * f64::from(e[j]), 0.0);
            for (i, (xi, ei)) in x.iter().zip(e).enumerate() {
                let k = if i == j { ei - 1 } else { *ei };
                p *= xi.powu(k);
            }
            acc + p
        })
    }
}

/// What the homotopy found.
#[derive(Clone, Debug)]
pub struct Solutions {
    /// The real solutions, distinct, sorted.
    pub real: Vec<Vec<f64>>,
    /// The number of paths (Bézout's number).
    pub paths: usize,
    /// Paths that ended at finite points (real or complex).
    pub finite: usize,
    /// Paths that ended at infinity (z₀ → 0: solutions of the homogenised
    /// system that are not the system's).
    pub diverged: usize,
    /// Paths that failed (the step fell below its floor at a finite point),
    /// and those past [`MAX_PATHS`], not tracked.
    pub failed: usize,
}

/// The largest Bézout number tried.
pub const MAX_PATHS: usize = 100_000;

/// The projective homotopy: z = (z₀, x₁z₀, …) in a fixed affine chart
/// Σ aⱼzⱼ = 1, so that paths to solutions at infinity stay bounded (their
/// ends have z₀ = 0 and are dropped).
struct Projective {
    /// Fᵢ homogenised with z₀.
    f: Vec<Polynomial>,
    /// Gᵢ = zᵢ^{dᵢ} − z₀^{dᵢ}.
    g: Vec<Polynomial>,
    /// The chart's coefficients.
    chart: Vec<f64>,
    gamma: C,
}

impl Projective {
    fn new(f: &[Polynomial], degrees: &[u32]) -> Projective {
        let n = f.len();
        let homogenised = f
            .iter()
            .zip(degrees)
            .map(|(p, d)| Polynomial {
                terms: p
                    .terms
                    .iter()
                    .map(|(c, e)| {
                        let mut h = vec![d - e.iter().sum::<u32>()];
                        h.extend(e);
                        (*c, h)
                    })
                    .collect(),
            })
            .collect();
        let g = degrees
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let (mut a, mut b) = (vec![0; n + 1], vec![0; n + 1]);
                a[i + 1] = d;
                b[0] = d;
                Polynomial {
                    terms: vec![(1.0, a), (-1.0, b)],
                }
            })
            .collect();
        // fixed "random" numbers: the results are reproducible
        let chart = (0..=n)
            .map(|j| 0.5 + ((j as f64 + 1.0) * 0.618_033_988_749_895).fract())
            .collect();
        let gamma = C::from_polar(1.0, 2.0 * std::f64::consts::PI * 0.358_714_281_9);
        Projective {
            f: homogenised,
            g,
            chart,
            gamma,
        }
    }

    /// H, H_z and H_t at (z, t).
    fn at(&self, z: &[C], t: f64) -> (DVector<C>, DMatrix<C>, DVector<C>) {
        let n = self.f.len();
        let (a, b) = (self.gamma * (1.0 - t), C::new(t, 0.0));
        let mut h = DVector::zeros(n + 1);
        let mut jac = DMatrix::zeros(n + 1, n + 1);
        let mut ht = DVector::zeros(n + 1);
        for i in 0..n {
            let (g, f) = (self.g[i].value(z), self.f[i].value(z));
            h[i] = a * g + b * f;
            ht[i] = f - self.gamma * g;
            for j in 0..=n {
                jac[(i, j)] = a * self.g[i].partial(z, j) + b * self.f[i].partial(z, j);
            }
        }
        h[n] = z
            .iter()
            .zip(&self.chart)
            .fold(C::new(-1.0, 0.0), |acc, (zj, aj)| acc + zj * *aj);
        for j in 0..=n {
            jac[(n, j)] = C::new(self.chart[j], 0.0);
        }
        (h, jac, ht)
    }

    /// The start point of path k: z₀ = 1, xᵢ roots of unity, in the chart.
    fn start(&self, degrees: &[u32], mut k: usize) -> Vec<C> {
        let mut z = vec![C::new(1.0, 0.0)];
        for &d in degrees {
            let j = k % d as usize;
            k /= d as usize;
            z.push(C::from_polar(
                1.0,
                2.0 * std::f64::consts::PI * j as f64 / f64::from(d),
            ));
        }
        let s: C = z.iter().zip(&self.chart).map(|(zj, aj)| zj * *aj).sum();
        z.iter().map(|zj| zj / s).collect()
    }
}

/// All isolated real solutions of `f` (n polynomials in n unknowns).
pub fn solve(f: &[Polynomial]) -> Solutions {
    let degrees: Vec<u32> = f.iter().map(|p| p.degree().max(1)).collect();
    let paths: usize = degrees.iter().map(|d| *d as usize).product();
    let system = Projective::new(f, &degrees);
    let (mut ends, mut diverged) = (Vec::new(), 0);
    let mut failed = paths.saturating_sub(MAX_PATHS);
    for k in 0..paths.min(MAX_PATHS) {
        match track(&system, system.start(&degrees, k)) {
            End::At(z) => {
                let size = z.iter().map(|v| v.norm()).fold(0.0, f64::max);
                if z[0].norm() <= 1e-9 * size {
                    diverged += 1;
                } else {
                    ends.push(z[1..].iter().map(|v| v / z[0]).collect::<Vec<C>>());
                }
            }
            End::Infinity => diverged += 1,
            End::Failed => failed += 1,
        }
    }
    let finite = ends.len();
    let mut real: Vec<Vec<f64>> = Vec::new();
    for x in ends {
        let scale = x.iter().map(|z| z.norm()).fold(1.0, f64::max);
        if x.iter().any(|z| z.im.abs() > 1e-6 * scale) {
            continue;
        }
        let Some(r) = polish(f, x.iter().map(|z| z.re).collect()) else {
            continue;
        };
        let near = |s: &Vec<f64>| s.iter().zip(&r).all(|(a, b)| (a - b).abs() <= 1e-7 * scale);
        if !real.iter().any(near) {
            real.push(r);
        }
    }
    real.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    Solutions {
        real,
        paths,
        finite,
        diverged,
        failed,
    }
}

/// How a path ended.
enum End {
    /// At a point of the chart (z₀ may be 0).
    At(Vec<C>),
    /// Stalled on its way to z₀ = 0.
    Infinity,
    /// Stalled elsewhere.
    Failed,
}

/// One path from t = 0 to 1 (an Euler predictor, Newton corrections, the
/// step halved where they do not settle).
fn track(h: &Projective, mut z: Vec<C>) -> End {
    let (mut t, mut dt) = (0.0f64, 0.01f64);
    let size = |x: &[C]| x.iter().map(|v| v.norm()).fold(1.0, f64::max);
    while t < 1.0 {
        if dt < 1e-13 {
            let at_infinity = t > 0.999 && z[0].norm() < 0.05 * size(&z);
            return if at_infinity {
                End::Infinity
            } else {
                End::Failed
            };
        }
        let step = dt.min(1.0 - t);
        let (_, jac, ht) = h.at(&z, t);
        let Some(v) = jac.lu().solve(&(-ht)) else {
            dt /= 2.0;
            continue;
        };
        let mut y: Vec<C> = z.iter().zip(v.iter()).map(|(a, b)| a + b * step).collect();
        let t1 = t + step;
        let mut settled = false;
        for _ in 0..4 {
            let (r, jac, _) = h.at(&y, t1);
            let Some(dx) = jac.lu().solve(&(-&r)) else {
                break;
            };
            for (yi, di) in y.iter_mut().zip(dx.iter()) {
                *yi += di;
            }
            if dx.norm() < 1e-10 * size(&y) {
                settled = true;
                break;
            }
        }
        if settled {
            (z, t) = (y, t1);
            dt = (dt * 1.5).min(0.05);
        } else {
            dt /= 2.0;
        }
    }
    // the end: Newton at t = 1 (it may not converge fast at a singular end)
    for _ in 0..20 {
        let (r, jac, _) = h.at(&z, 1.0);
        let Some(dx) = jac.lu().solve(&(-&r)) else {
            break;
        };
        for (zi, di) in z.iter_mut().zip(dx.iter()) {
            *zi += di;
        }
        if dx.norm() < 1e-14 * size(&z) {
            break;
        }
    }
    match z.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
        true => End::At(z),
        false => End::Failed,
    }
}

/// Newton on the real system from `x`; `None` where it does not settle.
fn polish(f: &[Polynomial], mut x: Vec<f64>) -> Option<Vec<f64>> {
    let n = x.len();
    for _ in 0..30 {
        let z: Vec<C> = x.iter().map(|v| C::new(*v, 0.0)).collect();
        let r = DVector::from_iterator(n, f.iter().map(|p| p.value(&z).re));
        let j = DMatrix::from_fn(n, n, |i, k| f[i].partial(&z, k).re);
        let dx = j.lu().solve(&(-&r))?;
        for (xi, di) in x.iter_mut().zip(dx.iter()) {
            *xi += di;
        }
        let size = x.iter().map(|v| v.abs()).fold(1.0, f64::max);
        if dx.norm() < 1e-13 * size {
            return Some(x);
        }
    }
    None
}

/// The Jacobian ∂Fᵢ/∂xⱼ at a real point.
pub fn jacobian(f: &[Polynomial], x: &[f64]) -> DMatrix<f64> {
    let z: Vec<C> = x.iter().map(|v| C::new(*v, 0.0)).collect();
    DMatrix::from_fn(f.len(), x.len(), |i, k| f[i].partial(&z, k).re)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_meets_hyperbola_in_four_real_points_and_a_parabola_in_none() {
        // x² + y² = 4, x y = 1: x² = 2 ± √3, four real points
        let circle = Polynomial {
            terms: vec![(1.0, vec![2, 0]), (1.0, vec![0, 2]), (-4.0, vec![0, 0])],
        };
        let hyperbola = Polynomial {
            terms: vec![(1.0, vec![1, 1]), (-1.0, vec![0, 0])],
        };
        let s = solve(&[circle.clone(), hyperbola]);
        assert_eq!((s.paths, s.failed), (4, 0));
        assert_eq!(s.real.len(), 4, "{:?}", s.real);
        for r in &s.real {
            let x2 = r[0] * r[0];
            assert!(
                (x2 - (2.0 + 3f64.sqrt())).abs() < 1e-12
                    || (x2 - (2.0 - 3f64.sqrt())).abs() < 1e-12
            );
            assert!((r[0] * r[1] - 1.0).abs() < 1e-12);
        }
        // y = x² + 3 misses the circle: four complex ends, no real one
        let parabola = Polynomial {
            terms: vec![(1.0, vec![0, 1]), (-1.0, vec![2, 0]), (-3.0, vec![0, 0])],
        };
        let s = solve(&[circle, parabola]);
        assert_eq!(s.real.len(), 0, "{:?}", s.real);
        assert_eq!(s.finite, 4);
    }
}
