//! Curves of bifurcations of periodic orbits in two parameters: the scalar
//! condition appended to the shooting residual (a minimally augmented
//! system), and the test functions of the codimension-two points along
//! each curve.
//!
//! The condition g = 0 is one equation whatever the dimension: for the
//! matrix A that is singular on the curve,
//!
//! g(A) = det A / (σ₁ ⋯ σₙ₋₁) / (1 + σ₁) = ± σₙ(A)/(1 + σ₁(A)),
//!
//! the smallest singular value with the determinant's sign, relative to
//! the largest (a monodromy matrix of entries 10² is accurate to 10² times
//! the integration's tolerance, and so is its σₙ). It is smooth where
//! σ₁ > σ₂ and σₙ₋₁ > σₙ (a simple zero, the generic case on a
//! codimension-one curve), scaled like the distance to the curve, and needs no border
//! vectors to update from point to point (the bordered form of Govaerts'
//! minimal augmentation gives the same zero set; for the few degrees of
//! freedom of the models here the SVD costs nothing beside the shooting).
//! A is
//! - fold: ∂F/∂x, the shooting Jacobian (M − I for a forced orbit);
//! - period doubling: M + I;
//! - Neimark–Sacker: M⊙M − I, M⊙M the second compound matrix (the 2 × 2
//!   minors of M, eigenvalues μᵢμⱼ, i < j): singular where a pair has
//!   μᵢμⱼ = 1, on the unit circle (a torus) or real (a neutral saddle,
//!   told apart by the multipliers).

use nalgebra::{Complex, DMatrix, DVector};

/// Which bifurcation a curve is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Condition {
    /// A multiplier +1 (a fold of the orbit, or a branch point of rest).
    Fold,
    /// A multiplier −1.
    Doubling,
    /// A pair μᵢμⱼ = 1 (a complex pair on the unit circle).
    Torus,
}

impl Condition {
    /// The short name: `fold`, `PD`, `NS`.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Fold => "fold",
            Condition::Doubling => "PD",
            Condition::Torus => "NS",
        }
    }

    /// g on the shooting Jacobian `fx` and the monodromy matrix `m`.
    pub fn value(self, fx: &DMatrix<f64>, m: &DMatrix<f64>) -> f64 {
        let n = m.nrows();
        match self {
            Condition::Fold => signed_smallest(fx),
            Condition::Doubling => signed_smallest(&(m + DMatrix::identity(n, n))),
            Condition::Torus => {
                let c = compound(m);
                let k = c.nrows();
                signed_smallest(&(c - DMatrix::identity(k, k)))
            }
        }
    }
}

/// det A / (σ₁ ⋯ σₙ₋₁) / (1 + σ₁): the smallest singular value of the
/// square A with the sign of its determinant, relative to 1 + the largest.
pub fn signed_smallest(a: &DMatrix<f64>) -> f64 {
    let mut s: Vec<f64> = a.singular_values().iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    let det = a.determinant();
    let others: f64 = s[..s.len().saturating_sub(1)].iter().product();
    match others > 0.0 {
        true => det / others / (1.0 + s[0]),
        false => 0.0,
    }
}

/// The second compound matrix M⊙M of the n × n M: the n(n−1)/2 × n(n−1)/2
/// matrix of its 2 × 2 minors, (i, j), (k, l) ↦ MᵢₖMⱼₗ − MᵢₗMⱼₖ over pairs
/// i < j, k < l; its eigenvalues are the products μᵢμⱼ, i < j.
pub fn compound(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    DMatrix::from_fn(pairs.len(), pairs.len(), |r, c| {
        let ((i, j), (k, l)) = (pairs[r], pairs[c]);
        m[(i, k)] * m[(j, l)] - m[(i, l)] * m[(j, k)]
    })
}

/// The unit right null vector of the nearly singular A: the right singular
/// vector of its smallest singular value. (Of the left one, the right null
/// vector of Aᵀ: for 2 × 2 matrices nalgebra's U of a tiny singular value
/// is not accurate, its V is.)
fn right_null(a: &DMatrix<f64>) -> DVector<f64> {
    let svd = a.clone().svd(false, true);
    let k = (0..svd.singular_values.len())
        .min_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
        .expect("a singular value");
    svd.v_t.as_ref().expect("V").row(k).transpose()
}

/// The right and left null vectors (q, p) of the nearly singular A: q a
/// unit vector, p scaled so that pᵀq = 1 where they are not orthogonal (a
/// simple zero), else a unit vector.
pub fn null_vectors(a: &DMatrix<f64>) -> (DVector<f64>, DVector<f64>) {
    let (q, p) = (right_null(a), right_null(&a.transpose()));
    let pq = p.dot(&q);
    match pq.abs() > 1e-8 {
        true => (q, p / pq),
        false => (q, p),
    }
}

/// The multipliers of a point of a curve without the one (or the pair) the
/// curve's condition puts on the unit circle: the one closest to +1 (fold),
/// to −1 (period doubling), or the complex pair of modulus closest to 1
/// (torus; none removed where every pair is real).
pub fn others(condition: Condition, mut all: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    let closest = |all: &[Complex<f64>], to: f64| {
        (0..all.len()).min_by(|&a, &b| (all[a] - to).norm().total_cmp(&(all[b] - to).norm()))
    };
    match condition {
        Condition::Fold | Condition::Doubling => {
            let to = if condition == Condition::Fold {
                1.0
            } else {
                -1.0
            };
            if let Some(i) = closest(&all, to) {
                all.remove(i);
            }
        }
        Condition::Torus => {
            if let Some(i) = critical_pair(&all) {
                let z = all.remove(i);
                if let Some(j) =
                    (0..all.len()).find(|&j| (all[j] - z.conj()).norm() < 1e-9 * (1.0 + z.norm()))
                {
                    all.remove(j);
                }
            }
        }
    }
    all
}

/// The multiplier of positive imaginary part whose modulus is closest to 1
/// (the torus curve's pair e^{±iθ}), if any pair is complex.
pub fn critical_pair(all: &[Complex<f64>]) -> Option<usize> {
    (0..all.len())
        .filter(|&i| all[i].im > 1e-12 * (1.0 + all[i].norm()))
        .min_by(|&a, &b| {
            (all[a].norm() - 1.0)
                .abs()
                .total_cmp(&(all[b].norm() - 1.0).abs())
        })
}

/// Re Π (μ − s) over `others`: it changes sign where a real one of them
/// passes s (two complex conjugates give |μ − s|² > 0).
pub fn passes(others: &[Complex<f64>], s: f64) -> f64 {
    others
        .iter()
        .fold(Complex::new(1.0, 0.0), |acc, z| acc * (z - s))
        .re
}

/// The unit right and left null vectors (q, p) of a fold, oriented.
pub type NullPair = (DVector<f64>, DVector<f64>);

/// The fold's quadratic coefficient ⟨p, B(q, q)⟩/2 of F at x, B(q, q) by
/// the central second difference (F(x + hq) − 2F(x) + F(x − hq))/h², h =
/// `step`; q, p the unit right and left null vectors of ∂F/∂x there. It
/// vanishes at a cusp. (Unit vectors, not ⟨p, q⟩ = 1: where the fold
/// meets a second multiplier +1, a Jordan block, ⟨p, q⟩ → 0 and the
/// normalised coefficient would pass through infinity.) It changes sign
/// with q and with p: each is oriented along its `reference` (the previous
/// point's, so that the coefficient is continuous along a curve), and both
/// are returned.
pub fn fold_coefficient<E>(
    mut f: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    x: &[f64],
    fx: &DMatrix<f64>,
    step: f64,
    reference: Option<&NullPair>,
) -> Result<(f64, NullPair), E> {
    let (mut q, mut p) = (right_null(fx), right_null(&fx.transpose()));
    if let Some((rq, rp)) = reference {
        if rq.dot(&q) < 0.0 {
            q = -q;
        }
        if rp.dot(&p) < 0.0 {
            p = -p;
        }
    }
    let at = |s: f64| -> Vec<f64> { x.iter().zip(q.iter()).map(|(a, b)| a + s * b).collect() };
    let (up, mid, down) = (f(&at(step))?, f(x)?, f(&at(-step))?);
    let b = DVector::from_fn(mid.len(), |i, _| {
        (up[i] - 2.0 * mid[i] + down[i]) / (step * step)
    });
    Ok((p.dot(&b) / 2.0, (q, p)))
}

/// The period doubling's cubic coefficient of the map P at its fixed point
/// x (Kuznetsov, Elements of Applied Bifurcation Theory, eq. 8.49):
///
/// c = ⟨p, C(q, q, q) + 3 B(q, (I − A)⁻¹ B(q, q))⟩ / 6,
///
/// A = ∂P/∂x, Aq = −q, Aᵀp = −p, ⟨p, q⟩ = 1; B and C by central
/// differences of P with step h. It vanishes at a generalized period
/// doubling; its sign says on which side the period-2 orbits bifurcate.
pub fn doubling_coefficient<E>(
    mut map: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    x: &[f64],
    a: &DMatrix<f64>,
    step: f64,
) -> Result<f64, E> {
    let n = x.len();
    let (q, p) = null_vectors(&(a + DMatrix::identity(n, n)));
    let shifted = |u: &DVector<f64>, s: f64, v: &DVector<f64>, t: f64| -> Vec<f64> {
        (0..n).map(|i| x[i] + s * u[i] + t * v[i]).collect()
    };
    let zero = DVector::zeros(n);
    let h = step;
    let mut at = |s: f64| map(&shifted(&q, s * h, &zero, 0.0));
    let (p2, p1, p0, m1, m2) = (at(2.0)?, at(1.0)?, at(0.0)?, at(-1.0)?, at(-2.0)?);
    let bqq = DVector::from_fn(n, |i, _| (p1[i] - 2.0 * p0[i] + m1[i]) / (h * h));
    let cqqq = DVector::from_fn(n, |i, _| {
        (p2[i] - 2.0 * p1[i] + 2.0 * m1[i] - m2[i]) / (2.0 * h * h * h)
    });
    let w = (DMatrix::identity(n, n) - a)
        .lu()
        .solve(&bqq)
        .unwrap_or_else(|| DVector::from_element(n, f64::NAN));
    let mut mixed = |s: f64, t: f64| map(&shifted(&q, s * h, &w, t * h));
    let (pp, pm, mp, mm) = (
        mixed(1.0, 1.0)?,
        mixed(1.0, -1.0)?,
        mixed(-1.0, 1.0)?,
        mixed(-1.0, -1.0)?,
    );
    let bqw = DVector::from_fn(n, |i, _| (pp[i] - pm[i] - mp[i] + mm[i]) / (4.0 * h * h));
    Ok(p.dot(&(cqqq + 3.0 * bqw)) / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_smallest_is_the_smallest_singular_value_with_the_determinants_sign() {
        // relative to 1 + the largest, 3
        let a = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, -0.5]);
        assert!((signed_smallest(&a) + 0.5 / 4.0).abs() < 1e-15);
        let r = DMatrix::from_row_slice(2, 2, &[0.6, -0.8, 0.8, 0.6]);
        assert!((signed_smallest(&(&r * &a)) + 0.5 / 4.0).abs() < 1e-14);
    }

    #[test]
    fn the_compound_matrix_has_the_products_of_pairs_of_eigenvalues() {
        // upper triangular: eigenvalues 2, 3, 5 on the diagonal
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 4.0, 0.0, 3.0, -1.0, 0.0, 0.0, 5.0]);
        let mut got: Vec<f64> = compound(&m)
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .collect();
        got.sort_by(f64::total_cmp);
        for (g, w) in got.iter().zip([6.0, 10.0, 15.0]) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
    }

    #[test]
    fn the_doubling_coefficient_of_a_cubic_map_is_its_normal_forms() {
        // P(x, y) = (−x + c x³ + x y, y/2 + x²): on the centre manifold
        // y = 2x²/(1 − (−1)²·... ) the reduced map is −x + (c − ...)x³;
        // Kuznetsov's formula: B(q, q) = (0, 2), (I − A)⁻¹B = (0, 4),
        // B(q, w) = (4, 0)·½·2 … here c₀ = (6c + 3·4)/6 = c + 2
        let c = 0.7;
        let map = |z: &[f64]| -> Result<Vec<f64>, ()> {
            Ok(vec![
                -z[0] + c * z[0].powi(3) + z[0] * z[1],
                z[1] / 2.0 + z[0] * z[0],
            ])
        };
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 0.5]);
        let got = doubling_coefficient(map, &[0.0, 0.0], &a, 1e-2).unwrap();
        assert!((got - (c + 2.0)).abs() < 1e-9, "{got}");
    }
}
