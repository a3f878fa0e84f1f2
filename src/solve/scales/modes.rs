//! The linear modes of the O(1) operator q'' = K q at P₀, in exact
//! arithmetic: the frequencies ωᵢ (ωᵢ² the eigenvalues of −K), the mode
//! shapes Φ (q = Φ η, η'' + Ω² η = 0) and Φ⁻¹, and the resonances among them.
//!
//! The eigenvalues are located in floating point (nalgebra), each rounded to
//! the nearest p/r with r ≤ [`MAX_DENOMINATOR`], and kept only where the exact
//! matrix −K − (p/r)² I is singular over the rationals; the shapes are that
//! matrix's exact null space. So every frequency and shape is exact, and a
//! model whose frequencies are not rational is refused with them named.

use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// The largest denominator r of a frequency p/r tried.
pub const MAX_DENOMINATOR: u64 = 24;

/// A square matrix of exact rationals, by rows.
pub type Matrix = Vec<Vec<BigRational>>;

/// The O(1) modes.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// ωᵢ, ascending (repeated where a frequency is multiple).
    pub frequencies: Vec<BigRational>,
    /// Φ: column i is mode i's shape (`shapes[j][i]`, coordinate j).
    pub shapes: Matrix,
    /// Φ⁻¹ (η = Φ⁻¹ q).
    pub inverse: Matrix,
}

/// Why the modes are not found in closed form.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ModesError {
    /// An entry of K(P₀) holds parameters.
    #[error(
        "the O(1) stiffness K[{row}][{column}] = {entry} is not a number at P0: the modes are found at numbers (declare {symbols} = VALUE + SIGMA*mu^-K too)"
    )]
    NotNumber {
        /// Row (1-based).
        row: usize,
        /// Column (1-based).
        column: usize,
        /// The entry, model-file syntax.
        entry: String,
        /// Its symbols.
        symbols: String,
    },
    /// A frequency that is not real and positive, or not rational.
    #[error(
        "the O(1) frequencies are {frequencies}: {why} (tried: the eigenvalues of -K rounded to (p/r)^2, r <= {MAX_DENOMINATOR}, each checked exactly)"
    )]
    NotRational {
        /// The frequencies found in floating point.
        frequencies: String,
        /// What fails.
        why: String,
    },
}

/// The modes of q'' = K q, K exact.
pub fn modes(k: &Matrix) -> Result<Modes, ModesError> {
    let n = k.len();
    let f: Vec<f64> = k
        .iter()
        .flatten()
        .map(|x| -x.to_f64().unwrap_or(f64::NAN))
        .collect();
    let eig = nalgebra::DMatrix::from_row_slice(n, n, &f).complex_eigenvalues();
    let mut approx: Vec<(f64, f64)> = eig.iter().map(|z| (z.re, z.im)).collect();
    approx.sort_by(|a, b| a.0.total_cmp(&b.0));
    let said = approx
        .iter()
        .enumerate()
        .map(|(i, &(re, im))| {
            let w = if im.abs() < 1e-9 && re > 0.0 {
                trimmed(re.sqrt())
            } else {
                format!("sqrt({})", trimmed(re))
            };
            format!("w{} = {w}", i + 1)
        })
        .collect::<Vec<_>>()
        .join(", ");
    let refuse = |why: String| ModesError::NotRational {
        frequencies: said.clone(),
        why,
    };
    if let Some(&(re, im)) = approx
        .iter()
        .find(|(re, im)| im.abs() > 1e-9 || *re <= 1e-12)
    {
        return Err(refuse(format!(
            "the eigenvalue {} + {}i of -K is not positive (no oscillation about the state at rest)",
            trimmed(re),
            trimmed(im)
        )));
    }
    let mut frequencies = Vec::new();
    let mut columns: Vec<Vec<BigRational>> = Vec::new();
    let mut tried: Vec<BigRational> = Vec::new();
    for &(re, _) in &approx {
        let w = crate::expr::nearest_simple_rational(&from_f64(re.sqrt()), MAX_DENOMINATOR);
        if tried.contains(&w) {
            continue;
        }
        tried.push(w.clone());
        let shifted: Matrix = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let d = if i == j { &w * &w } else { BigRational::zero() };
                        -&k[i][j] - d
                    })
                    .collect()
            })
            .collect();
        for v in null_space(&shifted) {
            frequencies.push(w.clone());
            columns.push(v);
        }
    }
    if columns.len() < n {
        return Err(refuse(format!(
            "{} of {n} are rational multiples p/r of the unit frequency (of the forcing, or of the scaled time)",
            columns.len()
        )));
    }
    let shapes: Matrix = (0..n)
        .map(|j| columns.iter().map(|c| c[j].clone()).collect())
        .collect();
    let inverse = invert(&shapes).ok_or_else(|| refuse("the mode shapes are dependent".into()))?;
    Ok(Modes {
        frequencies,
        shapes,
        inverse,
    })
}

fn from_f64(x: f64) -> BigRational {
    BigRational::from_float(x).unwrap_or_else(BigRational::zero)
}

/// A float printed with six decimals, trailing zeros dropped.
fn trimmed(x: f64) -> String {
    let t = format!("{x:.6}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The reduced row echelon form of `a` and its pivot columns.
fn echelon(a: &Matrix) -> (Matrix, Vec<usize>) {
    let mut m = a.clone();
    let (rows, cols) = (m.len(), m.first().map_or(0, Vec::len));
    let mut pivots = Vec::new();
    let mut r = 0;
    for c in 0..cols {
        let Some(p) = (r..rows).find(|&i| !m[i][c].is_zero()) else {
            continue;
        };
        m.swap(r, p);
        let lead = m[r][c].clone();
        for x in &mut m[r] {
            *x = &*x / &lead;
        }
        let pivot = m[r].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i != r && !row[c].is_zero() {
                let f = row[c].clone();
                for (x, p) in row.iter_mut().zip(&pivot) {
                    *x -= &f * p;
                }
            }
        }
        pivots.push(c);
        r += 1;
        if r == rows {
            break;
        }
    }
    (m, pivots)
}

/// A basis of {v : a v = 0}, each vector's last free entry 1.
pub fn null_space(a: &Matrix) -> Vec<Vec<BigRational>> {
    let cols = a.first().map_or(0, Vec::len);
    let (m, pivots) = echelon(a);
    (0..cols)
        .filter(|c| !pivots.contains(c))
        .map(|free| {
            let mut v = vec![BigRational::zero(); cols];
            v[free] = BigRational::one();
            for (row, &p) in pivots.iter().enumerate() {
                v[p] = -&m[row][free];
            }
            v
        })
        .collect()
}

/// a⁻¹, or `None` where a is singular.
pub fn invert(a: &Matrix) -> Option<Matrix> {
    let n = a.len();
    let augmented: Matrix = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend((0..n).map(|j| {
                if i == j {
                    BigRational::one()
                } else {
                    BigRational::zero()
                }
            }));
            r
        })
        .collect();
    let (m, pivots) = echelon(&augmented);
    (pivots.len() >= n && pivots[..n].iter().enumerate().all(|(i, &p)| i == p))
        .then(|| m.into_iter().map(|r| r[n..].to_vec()).collect())
}

/// A resonance among the O(1) frequencies (and the forcing's, 1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// `internal`, `combination` or `external`.
    pub kind: &'static str,
    /// The relation, e.g. `w2 = 2*w1`, `w3 = w1 + w2`, `w1 = 1/2`.
    pub relation: String,
}

impl Modes {
    /// The resonances among the frequencies: ωⱼ = (p/r) ωᵢ with p, r ≤ 3
    /// (internal), ωₖ = ωᵢ + ωⱼ (combination), and, with a forcing,
    /// ωᵢ = p/r (p, r ≤ 3) in forcing frequencies (external).
    pub fn resonances(&self, forced: bool) -> Vec<Found> {
        let w = &self.frequencies;
        let small = |r: &BigRational| {
            r.numer().to_u64().is_some_and(|p| p <= 3) && r.denom().to_u64().is_some_and(|q| q <= 3)
        };
        let times = |r: &BigRational, i: usize| {
            if r.is_one() {
                format!("w{}", i + 1)
            } else {
                format!("{}*w{}", crate::expr::fmt_rational(r), i + 1)
            }
        };
        let mut out = Vec::new();
        for i in 0..w.len() {
            for j in i + 1..w.len() {
                let ratio = &w[j] / &w[i];
                if small(&ratio) {
                    out.push(Found {
                        kind: "internal",
                        relation: format!("w{} = {}", j + 1, times(&ratio, i)),
                    });
                }
            }
        }
        for i in 0..w.len() {
            for j in i + 1..w.len() {
                for (l, wl) in w.iter().enumerate() {
                    if l != i && l != j && *wl == &w[i] + &w[j] {
                        out.push(Found {
                            kind: "combination",
                            relation: format!("w{} = w{} + w{}", l + 1, i + 1, j + 1),
                        });
                    }
                }
            }
        }
        if forced {
            for (i, wi) in w.iter().enumerate() {
                if small(wi) && wi.is_positive() {
                    out.push(Found {
                        kind: "external",
                        relation: format!("w{} = {}", i + 1, crate::expr::fmt_rational(wi)),
                    });
                }
            }
        }
        out
    }

    /// The common denominator r of the frequencies (each ωᵢ = pᵢ/r) and the
    /// forcing's 1: the slow flow's means are over r forcing periods.
    pub fn periods(&self) -> u64 {
        self.frequencies
            .iter()
            .map(|w| w.denom().to_u64().unwrap_or(1))
            .fold(1, num_integer::lcm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(p: i64, r: i64) -> BigRational {
        BigRational::new(p.into(), r.into())
    }

    #[test]
    fn two_masses_between_springs_have_frequencies_one_and_sqrt3_refused() {
        // q'' = [[-2, 1], [1, -2]] q: ω² = 1, 3
        let k = vec![vec![q(-2, 1), q(1, 1)], vec![q(1, 1), q(-2, 1)]];
        let e = modes(&k).unwrap_err().to_string();
        assert!(e.contains("w1 = 1, w2 = 1.732051"), "{e}");
        assert!(e.contains("1 of 2 are rational"), "{e}");
    }

    #[test]
    fn symmetric_pair_modes_are_exact_and_invert() {
        // q'' = [[-5/2, 3/2], [3/2, -5/2]] q: ω² = 1 (in phase), 4 (out of phase)
        let k = vec![vec![q(-5, 2), q(3, 2)], vec![q(3, 2), q(-5, 2)]];
        let m = modes(&k).unwrap();
        assert_eq!(m.frequencies, vec![q(1, 1), q(2, 1)]);
        // K φ = −ω² φ column by column
        for (i, w) in m.frequencies.iter().enumerate() {
            for (j, row) in k.iter().enumerate() {
                let kphi: BigRational = (0..2).map(|l| &row[l] * &m.shapes[l][i]).sum();
                assert_eq!(kphi, -(w * w * &m.shapes[j][i]));
            }
        }
        assert_eq!(m.shapes[0][0], m.shapes[1][0]);
        assert_eq!(m.shapes[0][1], -m.shapes[1][1].clone());
        let found = m.resonances(false);
        assert_eq!(found[0].relation, "w2 = 2*w1");
    }

    #[test]
    fn repeated_frequency_keeps_two_shapes() {
        let k = vec![vec![q(-1, 1), q(0, 1)], vec![q(0, 1), q(-1, 1)]];
        let m = modes(&k).unwrap();
        assert_eq!(m.frequencies, vec![q(1, 1), q(1, 1)]);
        assert_eq!(m.resonances(true)[0].relation, "w2 = w1");
        assert_eq!(m.periods(), 1);
    }
}
