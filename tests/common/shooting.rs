//! Periodic orbits and their Floquet multipliers without pendula: the
//! classical RK4 on a fixed grid, the monodromy matrix by central
//! differences of the flow, Newton on y(T) − y(0). The independent side of
//! the tests that check what `continue` and `stability` locate.

use nalgebra::{DMatrix, DVector};

/// y(T) from `y0` by RK4 on `steps` equal steps of [0, T].
pub fn flow<const N: usize>(
    rhs: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    period: f64,
    y0: &[f64; N],
    steps: usize,
) -> [f64; N] {
    let h = period / steps as f64;
    let add = |y: &[f64; N], k: &[f64; N], a: f64| std::array::from_fn(|i| y[i] + a * k[i]);
    let mut y = *y0;
    for n in 0..steps {
        let t = n as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + h / 2.0, &add(&y, &k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, &add(&y, &k2, h / 2.0));
        let k4 = rhs(t + h, &add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y
}

/// The monodromy matrix at `y0` by central differences (1e-6) of the flow.
pub fn monodromy<const N: usize>(
    rhs: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    period: f64,
    y0: &[f64; N],
    steps: usize,
) -> DMatrix<f64> {
    let eps = 1e-6;
    let mut m = DMatrix::zeros(N, N);
    for j in 0..N {
        let (mut up, mut down) = (*y0, *y0);
        up[j] += eps;
        down[j] -= eps;
        let (a, b) = (
            flow(rhs, period, &up, steps),
            flow(rhs, period, &down, steps),
        );
        for i in 0..N {
            m[(i, j)] = (a[i] - b[i]) / (2.0 * eps);
        }
    }
    m
}

/// The periodic orbit of period `period` near `guess` (Newton on y(T) − y(0),
/// at most 16 steps, to 1e-12) and its monodromy matrix; the test fails
/// where the orbit does not close to `closure` (Newton converges slowly next
/// to a multiplier +1, where y(T) − y(0) has a singular Jacobian).
pub fn orbit<const N: usize>(
    rhs: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    period: f64,
    guess: &[f64; N],
    (steps, closure): (usize, f64),
) -> ([f64; N], DMatrix<f64>) {
    let mut y = *guess;
    for _ in 0..16 {
        let end = flow(rhs, period, &y, steps);
        let gap: Vec<f64> = end.iter().zip(&y).map(|(a, b)| a - b).collect();
        if gap.iter().all(|g| g.abs() < 1e-12) {
            break;
        }
        let j = monodromy(rhs, period, &y, steps) - DMatrix::identity(N, N);
        let dy = j
            .lu()
            .solve(&DVector::from_vec(gap))
            .expect("a regular Newton step");
        y = std::array::from_fn(|i| y[i] - dy[i]);
    }
    let end = flow(rhs, period, &y, steps);
    let gap = end
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < closure, "no orbit near {guess:?}: closure {gap:e}");
    (y, monodromy(rhs, period, &y, steps))
}

/// The moduli of the multipliers, largest first.
pub fn moduli(m: &DMatrix<f64>) -> Vec<f64> {
    let mut v: Vec<f64> = m.complex_eigenvalues().iter().map(|z| z.norm()).collect();
    v.sort_by(|a, b| b.total_cmp(a));
    v
}
