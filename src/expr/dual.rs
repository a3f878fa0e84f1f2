//! Exact derivatives without Symbolica: the model-file expressions evaluated
//! over multidual numbers a + Σ b_S ε_S, S ⊆ {ε₀, ε₁, ε₂}, with εᵢ² = 0. Each
//! generator carries one first derivative; the coefficient of ε₀ε₁ is the mixed
//! second derivative, exact to rounding (no step size, no truncation error).
//! Used as the independent check of the Euler–Lagrange equations
//! (the `check` module of the derive stage): no Symbolica, no step size.

use crate::expr::{BinOp, EvalError, Expr, ExprKind};
use std::collections::HashMap;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Coefficients indexed by the bit set S of generators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Md(pub [f64; 8]);

impl Md {
    /// A constant.
    pub fn c(x: f64) -> Md {
        let mut a = [0.0; 8];
        a[0] = x;
        Md(a)
    }
    /// x + d εₖ.
    pub fn var(x: f64, k: usize, d: f64) -> Md {
        let mut m = Md::c(x);
        m.0[1 << k] = d;
        m
    }
    /// The real part.
    pub fn re(self) -> f64 {
        self.0[0]
    }
    /// The coefficient of the product of the generators in `set` (bits).
    pub fn part(self, set: usize) -> f64 {
        self.0[set]
    }
    /// The coefficient of ε_k as a multidual in the other generators:
    /// Σ_{S ∌ k} b_{S ∪ k} ε_S.
    pub fn d(self, k: usize) -> Md {
        let bit = 1 << k;
        let mut out = [0.0; 8];
        for (s, v) in out.iter_mut().enumerate() {
            if s & bit == 0 {
                *v = self.0[s | bit];
            }
        }
        Md(out)
    }
    /// f(a + n) = Σ f⁽ʲ⁾(a) nʲ/j! for the nilpotent part n (n⁴ = 0), from
    /// the value and the first three derivatives of f at a.
    fn apply(self, f: [f64; 4]) -> Md {
        let mut n = self;
        n.0[0] = 0.0;
        let n2 = n * n;
        let n3 = n2 * n;
        Md::c(f[0]) + n * Md::c(f[1]) + n2 * Md::c(f[2] / 2.0) + n3 * Md::c(f[3] / 6.0)
    }
    fn sin(self) -> Md {
        let (s, c) = self.re().sin_cos();
        self.apply([s, c, -s, -c])
    }
    fn cos(self) -> Md {
        let (s, c) = self.re().sin_cos();
        self.apply([c, -s, -c, s])
    }
    fn exp(self) -> Md {
        let e = self.re().exp();
        self.apply([e; 4])
    }
    fn ln(self) -> Md {
        let x = self.re();
        self.apply([x.ln(), 1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x)])
    }
    fn powf(self, p: f64) -> Md {
        let x = self.re();
        self.apply([
            x.powf(p),
            p * x.powf(p - 1.0),
            p * (p - 1.0) * x.powf(p - 2.0),
            p * (p - 1.0) * (p - 2.0) * x.powf(p - 3.0),
        ])
    }
    /// The square root.
    pub fn sqrt(self) -> Md {
        self.powf(0.5)
    }
    fn recip(self) -> Md {
        self.powf(-1.0)
    }
}

impl Add for Md {
    type Output = Md;
    fn add(self, o: Md) -> Md {
        Md(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }
}
impl Sub for Md {
    type Output = Md;
    fn sub(self, o: Md) -> Md {
        Md(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }
}
impl Neg for Md {
    type Output = Md;
    fn neg(self) -> Md {
        Md(self.0.map(|x| -x))
    }
}
impl Mul for Md {
    type Output = Md;
    fn mul(self, o: Md) -> Md {
        let mut out = [0.0; 8];
        for (a, x) in self.0.iter().enumerate() {
            if *x == 0.0 {
                continue;
            }
            for (b, y) in o.0.iter().enumerate() {
                if a & b == 0 {
                    out[a | b] += x * y;
                }
            }
        }
        Md(out)
    }
}
impl Div for Md {
    type Output = Md;
    // division is multiplication by the reciprocal (a Taylor series)
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Md) -> Md {
        self * o.recip()
    }
}

/// Evaluate a model-file expression over multiduals; `Err` names a symbol
/// without a value.
pub fn eval(e: &Expr, env: &HashMap<String, Md>) -> Result<Md, EvalError> {
    Ok(match &e.kind {
        ExprKind::Number(r) => Md::c(num_traits::ToPrimitive::to_f64(r).unwrap_or(f64::NAN)),
        ExprKind::Symbol(s) => *env.get(s).ok_or_else(|| EvalError::Unbound(s.clone()))?,
        ExprKind::Neg(a) => -eval(a, env)?,
        ExprKind::Binary(op, a, b) => {
            let x = eval(a, env)?;
            match op {
                BinOp::Add => x + eval(b, env)?,
                BinOp::Sub => x - eval(b, env)?,
                BinOp::Mul => x * eval(b, env)?,
                BinOp::Div => x / eval(b, env)?,
                BinOp::Pow => {
                    let y = eval(b, env)?;
                    let constant = y.0[1..].iter().all(|v| *v == 0.0);
                    match y.re() {
                        // integer powers by repeated products: exact, and valid for x < 0
                        p if constant && p.fract() == 0.0 && p.abs() <= 16.0 => {
                            let mut out = Md::c(1.0);
                            for _ in 0..p.abs() as u32 {
                                out = out * x;
                            }
                            if p < 0.0 { out.recip() } else { out }
                        }
                        p if constant => x.powf(p),
                        _ => (y * x.ln()).exp(),
                    }
                }
            }
        }
        ExprKind::Call(f, a) => {
            let x = eval(a, env)?;
            match f.as_str() {
                "sin" => x.sin(),
                "cos" => x.cos(),
                "tan" => x.sin() / x.cos(),
                "exp" => x.exp(),
                "log" => x.ln(),
                "sqrt" => x.powf(0.5),
                other => return Err(EvalError::UnknownFunction(other.to_string())),
            }
        }
    })
}

#[cfg(test)]
#[test]
fn multiduals_give_exact_derivatives() {
    // f(x, y) = sin(x y) + x^3/y: ∂f/∂x, ∂f/∂y and ∂²f/∂x∂y against the closed forms
    let e = crate::expr::parse("sin(x*y) + x^3/y").unwrap();
    let (x, y) = (0.7, 1.3);
    let env: HashMap<String, Md> = [
        ("x".to_string(), Md::var(x, 0, 1.0)),
        ("y".to_string(), Md::var(y, 1, 1.0)),
    ]
    .into();
    let v = eval(&e, &env).unwrap();
    let fx = y * (x * y).cos() + 3.0 * x * x / y;
    let fy = x * (x * y).cos() - x.powi(3) / (y * y);
    let fxy = (x * y).cos() - x * y * (x * y).sin() - 3.0 * x * x / (y * y);
    assert!((v.part(1) - fx).abs() < 1e-14);
    assert!((v.part(2) - fy).abs() < 1e-14);
    assert!((v.part(3) - fxy).abs() < 1e-14);
    assert_eq!(v.d(0).part(2), v.part(3));
}
