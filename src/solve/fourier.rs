//! Trigonometric polynomials in τ with exact coefficients:
//! f(τ) = Σₙ aₙ cos(nτ) + bₙ sin(nτ), the coefficients being Symbolica atoms
//! (rational functions of the parameters). Symbolica has no trigonometric
//! simplification, so products are reduced here with the product-to-sum rules
//! cos a cos b = ½[cos(a−b) + cos(a+b)], sin a sin b = ½[cos(a−b) − cos(a+b)],
//! sin a cos b = ½[sin(a+b) + sin(a−b)].

use crate::symbolic::{diff, rational, symbols};
use std::collections::BTreeMap;
use symbolica::atom::{Atom, AtomCore, AtomView};

/// Which function of a harmonic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// cos(nτ) (n = 0 is the constant term).
    Cos,
    /// sin(nτ), n ≥ 1.
    Sin,
}

impl Kind {
    /// `cos` or `sin`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Cos => "cos",
            Kind::Sin => "sin",
        }
    }
}

/// A trigonometric polynomial with exact coefficients.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trig {
    /// (n, kind) → coefficient; no zero coefficients, no (0, Sin).
    pub terms: BTreeMap<(u32, Kind), Atom>,
}

/// Why an atom is not a trigonometric polynomial in τ.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("not a trigonometric polynomial in {time}: {term}")]
pub struct NotTrig {
    /// The time symbol.
    pub time: String,
    /// The offending term.
    pub term: String,
}

impl Trig {
    /// The zero polynomial.
    pub fn zero() -> Trig {
        Trig::default()
    }

    /// `c · kind(nτ)`.
    pub fn single(n: i64, kind: Kind, c: Atom) -> Trig {
        let mut t = Trig::zero();
        t.add_term(n, kind, c);
        t
    }

    /// A constant.
    pub fn constant(c: Atom) -> Trig {
        Trig::single(0, Kind::Cos, c)
    }

    /// Add `c · kind(nτ)`, with n of any sign (sin(−x) = −sin x).
    pub fn add_term(&mut self, n: i64, kind: Kind, c: Atom) {
        let (n, c) = match (n < 0, kind) {
            (true, Kind::Sin) => (-n, -c),
            (true, Kind::Cos) => (-n, c),
            _ => (n, c),
        };
        if n == 0 && kind == Kind::Sin {
            return;
        }
        let key = (n as u32, kind);
        // no normalisation here: callers bring coefficients to a canonical
        // form with `together` once per stage (expanding rational functions
        // term by term is what makes high orders slow)
        let sum = match self.terms.remove(&key) {
            Some(old) => old + c,
            None => c,
        };
        if !sum.is_zero() {
            self.terms.insert(key, sum);
        }
    }

    /// Whether every coefficient vanishes identically (as a rational function).
    pub fn is_zero(&self) -> bool {
        self.terms.values().all(|c| c.together().is_zero())
    }

    /// self + other.
    pub fn add(&self, other: &Trig) -> Trig {
        let mut out = self.clone();
        for (&(n, k), c) in &other.terms {
            out.add_term(n as i64, k, c.clone());
        }
        out
    }

    /// c · self.
    pub fn scale(&self, c: &Atom) -> Trig {
        let mut out = Trig::zero();
        for (&(n, k), a) in &self.terms {
            out.add_term(n as i64, k, a * c);
        }
        out
    }

    /// self · other, reduced to harmonics.
    pub fn mul(&self, other: &Trig) -> Trig {
        let half = Atom::num(1) / Atom::num(2);
        let mut out = Trig::zero();
        for (&(n, a), x) in &self.terms {
            for (&(m, b), y) in &other.terms {
                let c = x * y * &half;
                let (n, m) = (n as i64, m as i64);
                match (a, b) {
                    (Kind::Cos, Kind::Cos) => {
                        out.add_term(n - m, Kind::Cos, c.clone());
                        out.add_term(n + m, Kind::Cos, c);
                    }
                    (Kind::Sin, Kind::Sin) => {
                        out.add_term(n - m, Kind::Cos, c.clone());
                        out.add_term(n + m, Kind::Cos, -c);
                    }
                    (Kind::Sin, Kind::Cos) => {
                        out.add_term(n + m, Kind::Sin, c.clone());
                        out.add_term(n - m, Kind::Sin, c);
                    }
                    (Kind::Cos, Kind::Sin) => {
                        out.add_term(m + n, Kind::Sin, c.clone());
                        out.add_term(m - n, Kind::Sin, c);
                    }
                }
            }
        }
        out
    }

    /// selfᵖ.
    pub fn pow(&self, p: u32) -> Trig {
        (0..p).fold(Trig::constant(Atom::num(1)), |acc, _| acc.mul(self))
    }

    /// d/dτ.
    pub fn derivative(&self) -> Trig {
        let mut out = Trig::zero();
        for (&(n, k), c) in &self.terms {
            let w = Atom::num(n as i64);
            match k {
                Kind::Cos => out.add_term(n as i64, Kind::Sin, -(c * &w)),
                Kind::Sin => out.add_term(n as i64, Kind::Cos, c * &w),
            }
        }
        out
    }

    /// Every coefficient over a common denominator.
    pub fn together(&self) -> Trig {
        Trig {
            terms: self
                .terms
                .iter()
                .map(|(k, c)| (*k, c.together()))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
        }
    }

    /// The atom Σ cₙ kind(n τ).
    pub fn to_atom(&self, time: &str) -> Atom {
        self.terms.iter().fold(Atom::num(0), |acc, (&(n, k), c)| {
            let f = if n == 0 {
                Atom::num(1)
            } else {
                crate::symbolic::parse(&format!("{}({n}*{time})", k.name()))
            };
            acc + c * f
        })
    }

    /// Read an atom that is a polynomial in sin(mτ), cos(mτ) (integer m) with
    /// coefficients free of τ.
    pub fn from_atom(a: &Atom, time: &str) -> Result<Trig, NotTrig> {
        let err = |t: AtomView<'_>| NotTrig {
            time: time.to_string(),
            term: t.to_string(),
        };
        let e = a.expand();
        let terms: Vec<AtomView<'_>> = match e.as_view() {
            AtomView::Add(s) => s.iter().collect(),
            v => vec![v],
        };
        let mut out = Trig::zero();
        for t in terms {
            let factors: Vec<AtomView<'_>> = match t {
                AtomView::Mul(m) => m.iter().collect(),
                v => vec![v],
            };
            let mut coef = Atom::num(1);
            let mut product = Trig::constant(Atom::num(1));
            for f in factors {
                if !symbols(&f.to_owned()).contains(time) {
                    coef *= f.to_owned();
                    continue;
                }
                let (base, power) = match f {
                    AtomView::Pow(p) => {
                        let (b, x) = p.get_base_exp();
                        let n = rational(x)
                            .filter(|r| r.is_integer() && num_traits::Signed::is_positive(r))
                            .ok_or_else(|| err(t))?;
                        (
                            b,
                            num_traits::ToPrimitive::to_u32(&n.to_integer())
                                .ok_or_else(|| err(t))?,
                        )
                    }
                    v => (v, 1),
                };
                let AtomView::Fun(fun) = base else {
                    return Err(err(t));
                };
                let name = crate::symbolic::name_of(fun.get_symbol());
                let kind = match name.as_str() {
                    "sin" => Kind::Sin,
                    "cos" => Kind::Cos,
                    _ => return Err(err(t)),
                };
                let arg = fun.iter().next().ok_or_else(|| err(t))?.to_owned();
                let m = diff(&arg, time).expand();
                let m = rational(m.as_view())
                    .filter(|r| r.is_integer())
                    .ok_or_else(|| err(t))?;
                let m = num_traits::ToPrimitive::to_i64(&m.to_integer()).ok_or_else(|| err(t))?;
                let rest = (arg - Atom::num(m) * crate::symbolic::var(time)).expand();
                if !rest.is_zero() {
                    return Err(err(t));
                }
                product = product.mul(&Trig::single(m, kind, Atom::num(1)).pow(power));
            }
            out = out.add(&product.scale(&coef));
        }
        Ok(out)
    }
}

impl Trig {
    /// The harmonics with numeric coefficients at the given symbol values.
    pub fn numeric(
        &self,
        env: &std::collections::HashMap<String, f64>,
    ) -> Result<Vec<(u32, Kind, f64)>, crate::expr::EvalError> {
        self.terms
            .iter()
            .map(|(&(n, k), c)| Ok((n, k, crate::symbolic::eval(c, env)?)))
            .collect()
    }
}

/// Value, first and second τ-derivative of Σ c · kind(nτ) at τ.
pub fn eval_harmonics(harmonics: &[(u32, Kind, f64)], tau: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(n, k, c) in harmonics {
        let w = n as f64;
        let (s, co) = (w * tau).sin_cos();
        let (f, df, ddf) = match k {
            Kind::Cos => (co, -w * s, -w * w * co),
            Kind::Sin => (s, w * co, -w * w * s),
        };
        out[0] += c * f;
        out[1] += c * df;
        out[2] += c * ddf;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Trig {
        Trig::from_atom(&crate::symbolic::parse(s), "tau").unwrap()
    }

    #[test]
    fn product_to_sum() {
        // sin τ cos τ = ½ sin 2τ; sin²τ = ½ − ½ cos 2τ; cos³τ = ¾ cos τ + ¼ cos 3τ
        assert!(t("sin(tau)*cos(tau)").add(&t("-1/2*sin(2*tau)")).is_zero());
        assert!(t("sin(tau)^2").add(&t("-1/2 + 1/2*cos(2*tau)")).is_zero());
        assert!(
            t("cos(tau)^3")
                .add(&t("-3/4*cos(tau) - 1/4*cos(3*tau)"))
                .is_zero()
        );
        assert!(t("sin(-tau) + sin(tau)").is_zero());
    }

    #[test]
    fn derivative_and_round_trip() {
        let f = t("x*sin(2*tau) + y*cos(tau) + z");
        let d = f.derivative();
        assert!(d.add(&t("-2*x*cos(2*tau) + y*sin(tau)")).is_zero());
        let back = Trig::from_atom(&f.to_atom("tau"), "tau").unwrap();
        assert!(back.add(&f.scale(&Atom::num(-1))).is_zero());
    }

    #[test]
    fn rejects_what_is_not_a_trig_polynomial() {
        assert!(Trig::from_atom(&crate::symbolic::parse("sin(tau/2)"), "tau").is_err());
        assert!(Trig::from_atom(&crate::symbolic::parse("tau*sin(tau)"), "tau").is_err());
        assert!(Trig::from_atom(&crate::symbolic::parse("exp(tau)"), "tau").is_err());
    }
}
