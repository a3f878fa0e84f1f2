//! Trigonometric polynomials in several angles β₁ … β_N with exact
//! coefficients: Σ c · cos(n·β) + d · sin(n·β), n an integer vector. The
//! polar form of a coupled slow flow is one: with Xᵢ = aᵢ cos βᵢ,
//! Yᵢ = aᵢ sin βᵢ, each monomial of the Cartesian flow reduces, by the
//! product-to-sum rules, to harmonics of the resonant angles (for a 1:2
//! resonance, 2β₁ − β₂).

use crate::solve::fourier::Kind;
use std::collections::BTreeMap;
use symbolica::atom::{Atom, AtomCore};

/// A harmonic vector n, normalised so that its first nonzero entry is positive.
pub type Harmonic = Vec<i64>;

/// A trigonometric polynomial in N angles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Angles {
    /// (n, kind) → coefficient; no (0, Sin).
    pub terms: BTreeMap<(Harmonic, Kind), Atom>,
}

impl Angles {
    /// `c`, a constant in `n` angles.
    pub fn constant(n: usize, c: Atom) -> Angles {
        let mut t = Angles::default();
        t.add(vec![0; n], Kind::Cos, c);
        t
    }

    /// cos βᵢ or sin βᵢ of `n` angles.
    pub fn single(n: usize, i: usize, kind: Kind) -> Angles {
        let mut h = vec![0; n];
        h[i] = 1;
        let mut t = Angles::default();
        t.add(h, kind, Atom::num(1));
        t
    }

    /// Add `c · kind(h·β)`, h of any sign.
    pub fn add(&mut self, mut h: Harmonic, kind: Kind, mut c: Atom) {
        if h.iter().find(|x| **x != 0).is_some_and(|x| *x < 0) {
            h.iter_mut().for_each(|x| *x = -*x);
            if kind == Kind::Sin {
                c = -c;
            }
        }
        if kind == Kind::Sin && h.iter().all(|x| *x == 0) {
            return;
        }
        let key = (h, kind);
        let sum = match self.terms.remove(&key) {
            Some(old) => old + c,
            None => c,
        };
        if !sum.is_zero() {
            self.terms.insert(key, sum);
        }
    }

    /// self · other, reduced to harmonics.
    pub fn mul(&self, other: &Angles) -> Angles {
        let half = Atom::num(1) / Atom::num(2);
        let mut out = Angles::default();
        for ((n, a), x) in &self.terms {
            for ((m, b), y) in &other.terms {
                let c = x * y * &half;
                let sum: Harmonic = n.iter().zip(m).map(|(p, q)| p + q).collect();
                let diff: Harmonic = n.iter().zip(m).map(|(p, q)| p - q).collect();
                match (a, b) {
                    (Kind::Cos, Kind::Cos) => {
                        out.add(diff, Kind::Cos, c.clone());
                        out.add(sum, Kind::Cos, c);
                    }
                    (Kind::Sin, Kind::Sin) => {
                        out.add(diff, Kind::Cos, c.clone());
                        out.add(sum, Kind::Cos, -c);
                    }
                    // sin n cos m = ½[sin(n+m) + sin(n−m)]
                    (Kind::Sin, Kind::Cos) => {
                        out.add(sum, Kind::Sin, c.clone());
                        out.add(diff, Kind::Sin, c);
                    }
                    // cos n sin m = ½[sin(n+m) − sin(n−m)]
                    (Kind::Cos, Kind::Sin) => {
                        out.add(sum, Kind::Sin, c.clone());
                        out.add(diff, Kind::Sin, -c);
                    }
                }
            }
        }
        out
    }

    /// self + other.
    pub fn plus(&self, other: &Angles) -> Angles {
        let mut out = self.clone();
        for ((h, k), c) in &other.terms {
            out.add(h.clone(), *k, c.clone());
        }
        out
    }

    /// Each coefficient brought to canonical form; zeros dropped.
    pub fn together(&self) -> Angles {
        Angles {
            terms: self
                .terms
                .iter()
                .map(|(k, c)| (k.clone(), c.together()))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
        }
    }

    /// The harmonics other than the constant: the resonant angles.
    pub fn harmonics(&self) -> Vec<Harmonic> {
        let mut out: Vec<Harmonic> = self
            .terms
            .keys()
            .map(|(h, _)| h.clone())
            .filter(|h| h.iter().any(|x| *x != 0))
            .collect();
        out.dedup();
        out
    }

    /// The atom Σ c · kind(h·β), with `names` the angles.
    pub fn to_atom(&self, names: &[String]) -> Atom {
        self.terms.iter().fold(Atom::num(0), |acc, ((h, k), c)| {
            if h.iter().all(|x| *x == 0) {
                return acc + c;
            }
            let arg = combination(h, names);
            acc + c * crate::symbolic::parse(&format!("{}({arg})", k.name()))
        })
    }
}

/// h·β as text: `2*beta1 - beta2`.
pub fn combination(h: &[i64], names: &[String]) -> String {
    let mut out = String::new();
    for (x, name) in h.iter().zip(names) {
        let (sign, m) = (if *x < 0 { "-" } else { "+" }, x.unsigned_abs());
        if m == 0 {
            continue;
        }
        let term = if m == 1 {
            name.clone()
        } else {
            format!("{m}*{name}")
        };
        out += &match (out.is_empty(), sign) {
            (true, "+") => term,
            (true, _) => format!("-{term}"),
            (false, s) => format!(" {s} {term}"),
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cos_squared_times_sin_of_another_angle_reduces_to_harmonics() {
        crate::symbolic::session::ensure();
        // cos²β₁ sin β₂ = ½ sin β₂ + ¼ sin(2β₁ + β₂) − ¼ sin(2β₁ − β₂)
        let c1 = Angles::single(2, 0, Kind::Cos);
        let s2 = Angles::single(2, 1, Kind::Sin);
        let t = c1.mul(&c1).mul(&s2).together();
        let names = ["b1".to_string(), "b2".to_string()];
        let got = t.to_atom(&names);
        let want = crate::symbolic::parse("sin(b2)/2 + sin(2*b1 + b2)/4 - sin(2*b1 - b2)/4");
        assert_eq!((got - want).expand(), Atom::num(0));
        assert_eq!(combination(&[2, -1], &names), "2*b1 - b2");
    }
}
