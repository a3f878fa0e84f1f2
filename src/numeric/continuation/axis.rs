//! How eigenvalues of an equilibrium leave the left half-plane, decided
//! from the Jacobian itself: the equilibrium counterpart of `circle.rs`.
//!
//! At an equilibrium of y' = f(y; λ) with Jacobian J = ∂f/∂y:
//! - a real eigenvalue through 0 makes J singular: a fold (t_λ = 0) or a
//!   branch point (det [J; tᵀ] = 0), the tests every branch has;
//! - a complex pair through the imaginary axis is a Hopf point, where the
//!   product Π Re μ over the complex pairs (one of each) changes sign;
//! - a flow that preserves volume (tr J = 0: no damping; a mechanical
//!   system's tr J = −tr M⁻¹(C + G), and tr M⁻¹G = 0 for skew G) has a
//!   spectrum closed under μ → −μ, so that a pair on the axis cannot leave it
//!   alone: it leaves where two pairs on the axis collide and split into a
//!   quadruple ±a ± ib (a Krein collision, a Hamiltonian Hopf: the flutter
//!   of an undamped system). With s = μ² the characteristic polynomial is
//!   even, p(μ) = q(μ²), q's roots are real and negative (s = −ω²) for pairs
//!   on the axis, and two of them meet and turn complex at the collision: the
//!   discriminant Π_{i<j} (sᵢ − sⱼ)² of q changes sign there.

use super::circle;
use nalgebra::{Complex, DMatrix};

/// How far tr J may be from 0, per unit of the spectrum's size (the largest
/// |μ|), for the flow to count as volume preserving.
const TRACE_TOLERANCE: f64 = 1e-9;

/// Eigenvalues of a Jacobian, largest real part first (ties: larger
/// imaginary part first).
pub fn eigenvalues(j: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut v: Vec<Complex<f64>> = j.complex_eigenvalues().iter().copied().collect();
    v.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    v
}

/// Whether the flow of Jacobian `j` with eigenvalues `all` preserves
/// volume: |tr J| ≤ 10⁻⁹ max(1, |μ|max).
pub(super) fn volume_preserving(j: &DMatrix<f64>, all: &[Complex<f64>]) -> bool {
    let largest = all.iter().map(|z| z.norm()).fold(1.0, f64::max);
    j.trace().abs() <= TRACE_TOLERANCE * largest
}

/// Π Re μ over the complex pairs (one of each, Im μ > 10⁻⁷ max(1, |μ|max))
/// and their count: the Hopf test of a dissipative equilibrium.
pub(super) fn hopf(all: &[Complex<f64>]) -> (f64, usize) {
    let largest = all.iter().map(|z| z.norm()).fold(1.0, f64::max);
    let pairs: Vec<&Complex<f64>> = all.iter().filter(|z| z.im > 1e-7 * largest).collect();
    (pairs.iter().map(|z| z.re).product(), pairs.len())
}

/// Krein's test of a volume-preserving equilibrium's eigenvalues `all` (2k
/// of them, closed under μ → −μ): the discriminant of q (1 for k ≤ 1), and
/// whether the two closest roots s meet on the negative axis (a collision
/// of two pairs on the imaginary axis, not of two real pairs).
pub(super) fn krein(all: &[Complex<f64>]) -> (f64, bool) {
    let (discriminant, meet) = circle::discriminant(&reduced_roots(all));
    (discriminant, meet.re < 0.0)
}

/// The roots of q(s), p(μ) = q(μ²) = Π (μ − μᵢ): p's coefficients from the
/// eigenvalues, its odd ones (rounding, for a spectrum closed under
/// μ → −μ) dropped, q's the even ones; the roots the eigenvalues of q's
/// companion matrix.
fn reduced_roots(all: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let n = all.len();
    let k = n / 2;
    if k == 0 {
        return Vec::new();
    }
    let c = circle::coefficients(all);
    // q(s) = Σ p[2j] s^j, with p's constant term at the right parity: n even
    let q: Vec<f64> = (0..=k).map(|j| c[2 * j + n % 2].re).collect();
    circle::roots_of(&q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair_on_axis(omega: f64) -> [Complex<f64>; 2] {
        [Complex::new(0.0, omega), Complex::new(0.0, -omega)]
    }

    #[test]
    fn the_reduced_roots_are_minus_the_squared_frequencies() {
        let all: Vec<_> = [pair_on_axis(0.7), pair_on_axis(2.1)].concat();
        let mut roots: Vec<f64> = reduced_roots(&all).iter().map(|z| z.re).collect();
        roots.sort_by(f64::total_cmp);
        assert!((roots[0] + 2.1f64.powi(2)).abs() < 1e-12, "{roots:?}");
        assert!((roots[1] + 0.7f64.powi(2)).abs() < 1e-12, "{roots:?}");
        let (d, on_axis) = krein(&all);
        let expected = (2.1f64.powi(2) - 0.7f64.powi(2)).powi(2);
        assert!((d - expected).abs() < 1e-10, "{d} against {expected}");
        assert!(on_axis);
    }

    #[test]
    fn a_quadruple_off_the_axis_has_a_negative_discriminant() {
        // ±a ± ib: s = (a ± ib)² = a² − b² ± 2iab, a complex pair
        let (a, b) = (0.01f64, 1.3f64);
        let all = [
            Complex::new(a, b),
            Complex::new(a, -b),
            Complex::new(-a, b),
            Complex::new(-a, -b),
        ];
        let (d, on_axis) = krein(&all);
        assert!((d + (4.0 * a * b).powi(2)).abs() < 1e-12, "{d}");
        assert!(on_axis, "the pair met at s = a² − b² < 0");
    }

    #[test]
    fn a_damped_oscillator_is_not_volume_preserving_and_its_pair_counts_for_hopf() {
        // y'' + c y' + y = 0: J = [[0, 1], [−1, −c]], μ = −c/2 ± i√(1 − c²/4)
        let c = 0.2;
        let j = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -c]);
        let all = eigenvalues(&j);
        assert!(!volume_preserving(&j, &all));
        let (product, pairs) = hopf(&all);
        assert_eq!(pairs, 1);
        assert!((product + c / 2.0).abs() < 1e-12, "{product}");
        let undamped = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert!(volume_preserving(&undamped, &eigenvalues(&undamped)));
    }
}
