//! How multipliers leave the unit circle, decided from the orbit itself.
//!
//! Liouville's formula gives det M = exp(∮ tr ∂f/∂y dt) for the monodromy
//! matrix M. An orbit of a flow that preserves volume (a Hamiltonian one,
//! forced or not: its (q, q̇) volume is det(mass matrix) dq dq̇, which returns
//! with the orbit) has det M = 1, and then its multipliers come in pairs
//! λ, 1/λ: a stable multiplier lies on the circle, and a pair leaves it at
//! ±1 (fold, period doubling) or, beyond one degree of freedom, where two
//! pairs on the circle collide and split off it into a quadruple λ, λ̄, 1/λ,
//! 1/λ̄ (a Krein collision). Elsewhere (det M ≠ 1: damping, a non-potential
//! force) a complex pair crosses the circle alone (Neimark–Sacker).
//!
//! The Krein test: with ρ = λ + 1/λ the characteristic polynomial of the 2k
//! multipliers is p(λ) = λᵏ q(ρ), q of degree k, whose roots are real in
//! (−2, 2) for pairs on the circle. Two of them meet and turn complex where
//! two pairs collide, so the discriminant Π_{i<j} (ρᵢ − ρⱼ)² of q changes
//! sign there, continuously in M (a symmetric function of the roots), where
//! |μ| − 1 of multipliers on the circle is rounding noise.

use nalgebra::{Complex, DMatrix};

/// How far det M may be from 1, per unit of conditioning (the largest
/// |λ|², which the rounding of the smallest multipliers grows with), for the
/// orbit to count as volume preserving.
const LIOUVILLE_TOLERANCE: f64 = 1e-7;

/// Below this |Π (|μ|² − 1)| at both ends of a step, a change of sign of
/// the torus test is rounding, not a pair crossing the circle.
pub(super) const TORUS_TOLERANCE: f64 = 1e-7;

/// Whether the orbit of monodromy `m` and multipliers `all` preserves
/// volume: |det M − 1| ≤ 10⁻⁷ max(1, |λ|²max).
pub(super) fn volume_preserving(m: &DMatrix<f64>, all: &[Complex<f64>]) -> bool {
    let largest = all.iter().map(|z| z.norm()).fold(1.0, f64::max);
    (m.determinant() - 1.0).abs() <= LIOUVILLE_TOLERANCE * largest * largest
}

/// Π (|μ|² − 1) over the complex pairs (one of each, Im μ > 10⁻⁷) and their
/// count: the Neimark–Sacker test of a dissipative orbit.
pub(super) fn torus(kept: &[Complex<f64>]) -> (f64, usize) {
    let pairs: Vec<&Complex<f64>> = kept.iter().filter(|z| z.im > 1e-7).collect();
    let product = pairs.iter().map(|z| z.norm_sqr() - 1.0).product();
    (product, pairs.len())
}

/// Krein's test of a volume-preserving orbit's multipliers `kept` (2k of
/// them, closed under λ → 1/λ): the discriminant of q (1 for k ≤ 1), and
/// whether the two closest roots ρ meet in (−2, 2) (a collision of two pairs
/// on the unit circle, not of two real pairs off it).
pub(super) fn krein(kept: &[Complex<f64>]) -> (f64, bool) {
    let (discriminant, meet) = discriminant(&reduced_roots(kept));
    (discriminant, meet.re.abs() < 2.0)
}

/// Π_{i<j} (rᵢ − rⱼ)² of `roots` (its real part: the roots of a real
/// polynomial) and the mean of the two closest (1 and NaN for fewer than
/// two roots).
pub(super) fn discriminant(roots: &[Complex<f64>]) -> (f64, Complex<f64>) {
    let mut product = Complex::new(1.0, 0.0);
    let mut closest = (f64::INFINITY, Complex::new(f64::NAN, 0.0));
    for i in 0..roots.len() {
        for j in i + 1..roots.len() {
            let d = roots[i] - roots[j];
            product *= d * d;
            if d.norm() < closest.0 {
                closest = (d.norm(), 0.5 * (roots[i] + roots[j]));
            }
        }
    }
    (product.re, closest.1)
}

/// The coefficients of Π (x − zᵢ) over `roots`, lowest degree first.
pub(super) fn coefficients(roots: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let mut c = vec![Complex::new(0.0, 0.0); roots.len() + 1];
    c[0] = Complex::new(1.0, 0.0);
    for (deg, z) in roots.iter().enumerate() {
        for i in (0..=deg + 1).rev() {
            let lower = match i > 0 {
                true => c[i - 1],
                false => Complex::new(0.0, 0.0),
            };
            c[i] = lower - z * c[i];
        }
    }
    c
}

/// The roots of the real polynomial Σ qᵢ xⁱ (lowest degree first, degree ≥
/// 1): the eigenvalues of its companion matrix.
pub(super) fn roots_of(q: &[f64]) -> Vec<Complex<f64>> {
    let k = q.len() - 1;
    let lead = q[k];
    let companion = DMatrix::from_fn(k, k, |i, j| match (i, j) {
        (_, j) if j == k - 1 => -q[i] / lead,
        (i, j) if i == j + 1 => 1.0,
        _ => 0.0,
    });
    companion.complex_eigenvalues().iter().copied().collect()
}

/// The roots of q(ρ), λᵏ q(λ + 1/λ) = Π (λ − λᵢ): p's coefficients made
/// palindromic (their mean with their mirror), q's from
/// λ⁻ᵏ p = c_k + Σⱼ c_{k+j} (λʲ + λ⁻ʲ), λʲ + λ⁻ʲ = sⱼ(ρ), s₀ = 2, s₁ = ρ,
/// sⱼ₊₁ = ρ sⱼ − sⱼ₋₁; the roots the eigenvalues of q's companion matrix.
fn reduced_roots(kept: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let n = kept.len();
    let k = n / 2;
    if k == 0 {
        return Vec::new();
    }
    let c = coefficients(kept);
    // real and palindromic, up to rounding
    let p: Vec<f64> = (0..=n).map(|i| 0.5 * (c[i].re + c[n - i].re)).collect();
    // q(ρ) = p[k] + Σ_{j=1..k} p[k+j] s_j(ρ), polynomials lowest degree first
    let mut q = vec![0.0; k + 1];
    q[0] = p[k];
    let (mut s_prev, mut s) = (vec![2.0], vec![0.0, 1.0]);
    for j in 1..=k {
        for (i, v) in s.iter().enumerate() {
            q[i] += p[k + j] * v;
        }
        let mut next = vec![0.0; s.len() + 1];
        for (i, v) in s.iter().enumerate() {
            next[i + 1] += v;
        }
        for (i, v) in s_prev.iter().enumerate() {
            next[i] -= v;
        }
        (s_prev, s) = (s, next);
    }
    roots_of(&q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair_on_circle(theta: f64) -> [Complex<f64>; 2] {
        [
            Complex::from_polar(1.0, theta),
            Complex::from_polar(1.0, -theta),
        ]
    }

    #[test]
    fn the_reduced_roots_are_two_cosines_of_pairs_on_the_circle() {
        let kept: Vec<_> = [pair_on_circle(0.7), pair_on_circle(2.1)].concat();
        let mut roots: Vec<f64> = reduced_roots(&kept).iter().map(|z| z.re).collect();
        roots.sort_by(f64::total_cmp);
        assert!((roots[0] - 2.0 * 2.1f64.cos()).abs() < 1e-12, "{roots:?}");
        assert!((roots[1] - 2.0 * 0.7f64.cos()).abs() < 1e-12, "{roots:?}");
        let (d, _) = krein(&kept);
        let expected = (2.0 * 0.7f64.cos() - 2.0 * 2.1f64.cos()).powi(2);
        assert!((d - expected).abs() < 1e-12, "{d} against {expected}");
    }

    #[test]
    fn a_quadruple_off_the_circle_has_a_negative_discriminant_at_its_collision() {
        // λ = r e^{iθ} with its conjugate and inverses: ρ = λ + 1/λ complex
        let (r, theta) = (1.01f64, 1.2f64);
        let l = Complex::from_polar(r, theta);
        let kept = [l, l.conj(), 1.0 / l, 1.0 / l.conj()];
        let (d, on_circle) = krein(&kept);
        let rho = l + 1.0 / l;
        assert!((d + (2.0 * rho.im).powi(2)).abs() < 1e-12, "{d}");
        assert!(
            rho.re.abs() < 2.0 && on_circle,
            "the pairs met at ρ = {rho}"
        );
        // two real pairs off the circle meeting: ρ beyond 2
        let (a, b) = (1.5f64, 1.6f64);
        let real = [a, 1.0 / a, b, 1.0 / b].map(|x| Complex::new(x, 0.0));
        assert!(!krein(&real).1);
    }

    #[test]
    fn a_damped_orbit_is_not_volume_preserving_and_a_rotation_is() {
        let rotation = DMatrix::from_row_slice(2, 2, &[0.6, -0.8, 0.8, 0.6]);
        assert!(volume_preserving(&rotation, &pair_on_circle(0.9273)));
        let damped = rotation.clone() * 0.999;
        let z = Complex::from_polar(0.999, 0.9273);
        assert!(!volume_preserving(&damped, &[z, z.conj()]));
    }
}
