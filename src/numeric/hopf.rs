//! The first Lyapunov coefficient at a Hopf point of y' = f(y)
//! (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §3.5):
//! with A = ∂f/∂y, eigenvalues ±iω, A q = iω q, Aᵀ p = −iω p, ⟨q, q⟩ = 1,
//! ⟨p, q⟩ = 1 (⟨u, v⟩ = ūᵀv),
//!
//! l₁ = Re[⟨p, C(q, q, q̄)⟩ − 2⟨p, B(q, A⁻¹B(q, q̄))⟩
//!       + ⟨p, B(q̄, (2iω I − A)⁻¹ B(q, q))⟩] / (2ω),
//!
//! B and C the second and third derivatives of f there. The normal form on
//! the centre manifold is ż = (α + iω) z + c₁ z|z|², l₁ = Re c₁ / ω: l₁ < 0,
//! supercritical (a stable cycle born where the equilibrium loses
//! stability, of amplitude |z| ≈ √(−α / Re c₁)); l₁ > 0, subcritical (an
//! unstable cycle, around the stable equilibrium).
//!
//! B and C come from central differences of the Jacobian along real
//! directions, Richardson-extrapolated (error O(h⁴)): B(u, v) = ∂J/∂y·u applied to v,
//! C(u, u, v) = ∂²J/∂y² along u twice, applied to v; complex arguments by multilinearity.

use super::floquet::ShootingError;
use crate::compile::system::System;
use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

/// A Hopf point's frequency and first Lyapunov coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hopf {
    /// ω, the imaginary part of the pair on the axis.
    pub frequency: f64,
    /// l₁ in the normalisation above.
    pub lyapunov: f64,
}

/// Whether the cycle born at a Hopf point is stable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criticality {
    /// l₁ < 0: a stable cycle, on the side where the equilibrium is unstable.
    Supercritical,
    /// l₁ > 0: an unstable cycle, around the stable equilibrium.
    Subcritical,
    /// |l₁| ≤ 10⁻⁷, zero to the accuracy of the differences: the cycle's
    /// stability is decided at higher order (or the flow is linear there).
    Degenerate,
}

impl Criticality {
    /// `supercritical`, `subcritical` or `degenerate`.
    pub fn name(self) -> &'static str {
        match self {
            Criticality::Supercritical => "supercritical",
            Criticality::Subcritical => "subcritical",
            Criticality::Degenerate => "degenerate",
        }
    }
}

impl Hopf {
    /// The sign of l₁, zero within 10⁻⁷.
    pub fn criticality(&self) -> Criticality {
        match self.lyapunov {
            l if l.abs() <= 1e-7 => Criticality::Degenerate,
            l if l < 0.0 => Criticality::Supercritical,
            _ => Criticality::Subcritical,
        }
    }
}

/// The first Lyapunov coefficient of `sys` at the equilibrium `y` (at time
/// 0), the pair of eigenvalues nearest the imaginary axis with positive
/// imaginary part taken as the Hopf pair.
pub fn first_lyapunov(sys: &mut dyn System, y: &[f64]) -> Result<Hopf, ShootingError> {
    let n = y.len();
    let a = jacobian_at(sys, y);
    let pair = a
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|z| z.im > 0.0)
        .min_by(|x, z| x.re.abs().total_cmp(&z.re.abs()))
        .ok_or(ShootingError::Singular)?;
    let omega = pair.im;
    let i_omega = C::new(0.0, omega);
    let ac = a.map(|v| C::new(v, 0.0));
    let shift = |w: C| DMatrix::<C>::identity(n, n).map(|v| v * w);
    let q = eigenvector(&a, omega)?;
    let p = null_vector(&(ac.transpose() + shift(i_omega)))?;
    // ⟨p, q⟩ = 1
    let pq = p.dotc(&q);
    let p = p.map(|v| v / pq.conj());
    let mut d = Derivatives { sys, y, n };
    let qbar = q.conjugate();
    let b_qqbar = d.b(&q, &qbar);
    let r = a
        .clone()
        .lu()
        .solve(&b_qqbar.map(|v| v.re))
        .ok_or(ShootingError::Singular)?
        .map(|v| C::new(v, 0.0));
    let b_qq = d.b(&q, &q);
    let s = (shift(i_omega * 2.0) - &ac)
        .lu()
        .solve(&b_qq)
        .ok_or(ShootingError::Singular)?;
    let sum = p.dotc(&d.c_qqqbar(&q)) - p.dotc(&d.b(&q, &r)) * 2.0 + p.dotc(&d.b(&qbar, &s));
    let lyapunov = sum.re / (2.0 * omega);
    match lyapunov.is_finite() {
        true => Ok(Hopf {
            frequency: omega,
            lyapunov,
        }),
        false => Err(ShootingError::Singular),
    }
}

/// The unit eigenvector of `a` for the eigenvalue iω: the null vector of
/// A − iωI (its right singular vector of the smallest singular value).
pub fn eigenvector(a: &DMatrix<f64>, omega: f64) -> Result<DVector<C>, ShootingError> {
    let n = a.nrows();
    let shift = DMatrix::<C>::identity(n, n).map(|v| v * C::new(0.0, omega));
    null_vector(&(a.map(|v| C::new(v, 0.0)) - shift))
}

/// ∂f/∂y at `y`, time 0.
fn jacobian_at(sys: &mut dyn System, y: &[f64]) -> DMatrix<f64> {
    let n = y.len();
    let mut jac = vec![0.0; n * n];
    sys.jacobian(0.0, y, &mut jac);
    DMatrix::from_row_slice(n, n, &jac)
}

/// The unit vector of the smallest singular value of `m` (its null vector
/// where it is singular).
fn null_vector(m: &DMatrix<C>) -> Result<DVector<C>, ShootingError> {
    let svd = m.clone().svd(false, true);
    let v_t = svd.v_t.ok_or(ShootingError::Singular)?;
    let k = svd.singular_values.argmin().0;
    // M = U Σ V*: V's column k is the conjugate of V*'s row k
    let v = v_t.row(k).transpose().conjugate();
    let norm = v.norm();
    Ok(v.map(|c| c / norm))
}

/// Directional derivatives of the Jacobian at a point.
struct Derivatives<'a> {
    sys: &'a mut dyn System,
    y: &'a [f64],
    n: usize,
}

impl Derivatives<'_> {
    fn at(&mut self, u: &DVector<f64>, s: f64) -> DMatrix<f64> {
        let shifted: Vec<f64> = self
            .y
            .iter()
            .zip(u.iter())
            .map(|(a, b)| a + s * b)
            .collect();
        jacobian_at(self.sys, &shifted)
    }

    /// The step for direction `u`: 10⁻² of the point's scale, per unit |u|.
    fn step(&self, u: &DVector<f64>) -> f64 {
        let scale = 1.0 + self.y.iter().map(|v| v.abs()).fold(0.0, f64::max);
        1e-2 * scale / u.norm().max(1e-300)
    }

    /// ∂J[u] (first) and ∂²J[u, u] (second), Richardson-extrapolated.
    fn along(&mut self, u: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let h = self.step(u);
        let j0 = jacobian_at(self.sys, self.y);
        let mut diff = |h: f64| {
            let (up, down) = (self.at(u, h), self.at(u, -h));
            ((&up - &down) / (2.0 * h), (up + down - &j0 * 2.0) / (h * h))
        };
        let (d1, s1) = diff(h);
        let (d2, s2) = diff(0.5 * h);
        ((d2 * 4.0 - d1) / 3.0, (s2 * 4.0 - s1) / 3.0)
    }

    /// B(u, v), u and v real.
    fn b_real(&mut self, u: &DVector<f64>, v: &DVector<f64>) -> DVector<f64> {
        if u.norm() == 0.0 {
            return DVector::zeros(self.n);
        }
        self.along(u).0 * v
    }

    /// B(u, v) by bilinearity: B(a, c) − B(b, d) + i (B(a, d) + B(b, c)).
    fn b(&mut self, u: &DVector<C>, v: &DVector<C>) -> DVector<C> {
        let (a, b) = (u.map(|z| z.re), u.map(|z| z.im));
        let (c, d) = (v.map(|z| z.re), v.map(|z| z.im));
        let re = self.b_real(&a, &c) - self.b_real(&b, &d);
        let im = self.b_real(&a, &d) + self.b_real(&b, &c);
        re.zip_map(&im, C::new)
    }

    /// C(q, q, q̄) = C(a,a,a) + C(a,b,b) + i (C(a,a,b) + C(b,b,b)), q = a + ib.
    fn c_qqqbar(&mut self, q: &DVector<C>) -> DVector<C> {
        let (a, b) = (q.map(|z| z.re), q.map(|z| z.im));
        let second = |d: &mut Self, u: &DVector<f64>| match u.norm() == 0.0 {
            true => DMatrix::zeros(d.n, d.n),
            false => d.along(u).1,
        };
        let (caa, cbb) = (second(self, &a), second(self, &b));
        let re = &caa * &a + &cbb * &a;
        let im = &caa * &b + &cbb * &b;
        re.zip_map(&im, C::new)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x'' = μ x' − x + a x x' + b x² − x² x' at μ = 0.
    struct Oscillator {
        a: f64,
        b: f64,
    }

    impl System for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let (x, v) = (y[0], y[1]);
            dy[0] = v;
            dy[1] = -x + self.a * x * v + self.b * x * x - x * x * v;
        }
        fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) {
            let (x, v) = (y[0], y[1]);
            j.copy_from_slice(&[
                0.0,
                1.0,
                -1.0 + self.a * v + 2.0 * self.b * x - 2.0 * x * v,
                self.a * x - x * x,
            ]);
        }
    }

    #[test]
    fn the_coefficient_is_guckenheimer_and_holmes_planar_formula() {
        // in X = x, Y = −x': X' = −Y, Y' = X + g, g = a X Y − b X² − X² Y;
        // Guckenheimer–Holmes (3.4.11): 16 a_GH = g_XXY + g_YYY − g_XY (g_XX
        // + g_YY) = −2 + 2ab, and with |q| = 1 (q = (1, −i)/√2 against their
        // z = X + iY) l₁ = 2 a_GH / ω = (ab − 1)/4
        for (a, b) in [(0.0, 0.0), (1.0, 2.0), (0.5, -1.0), (1.0, 1.0)] {
            let h = first_lyapunov(&mut Oscillator { a, b }, &[0.0, 0.0]).unwrap();
            let expected = (a * b - 1.0) / 4.0;
            assert!((h.frequency - 1.0).abs() < 1e-12, "{h:?}");
            assert!(
                (h.lyapunov - expected).abs() < 1e-8,
                "a = {a}, b = {b}: {h:?}"
            );
        }
    }
}
