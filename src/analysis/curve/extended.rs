//! The extended system of a curve: the shooting residual F(x; α, β) of a
//! family with the curve's condition g(x; α, β) = 0 appended (one scalar,
//! [`Condition::value`]), the first parameter α an unknown beside x and the
//! second β the continuation's λ. Of rest (x = 0 an orbit at every
//! parameter, a parametric model's trivial solution) F vanishes
//! identically and the state is no unknown: g(α; β) = 0 alone.
//!
//! ∂F/∂α by central differences of F, the row ∂g/∂(x, α) by forward
//! differences of g: they steer Newton only, the zero is g's and F's own.

use crate::analysis::continuation::Orbits;
use crate::numeric::continuation::{Branch, Evaluation};
use crate::numeric::curve::Condition;
use crate::numeric::floquet::ShootingError;
use nalgebra::DMatrix;

/// The extended residual of one curve.
pub(in crate::analysis) struct Extended<'a> {
    /// The family's shooting residual, λ the second parameter.
    pub(super) orbits: Orbits<'a>,
    /// α's name.
    first: String,
    /// The interval of α the curve is followed in.
    range: (f64, f64),
    /// The curve's condition.
    pub(super) condition: Condition,
    /// Of rest: the number of the family's unknowns, all held at 0.
    pub(super) rest: Option<usize>,
}

impl<'a> Extended<'a> {
    /// The extended residual of `orbits` (λ = β) with α = `first` free in
    /// `range`.
    pub(super) fn new(
        orbits: Orbits<'a>,
        first: &str,
        range: (f64, f64),
        condition: Condition,
        rest: bool,
    ) -> Extended<'a> {
        let m = orbits.unknowns();
        Extended {
            orbits,
            first: first.into(),
            range: (range.0.min(range.1), range.0.max(range.1)),
            condition,
            rest: rest.then_some(m),
        }
    }

    /// The family's unknowns x and α of the extended unknowns z.
    pub(super) fn split(&self, z: &[f64]) -> (Vec<f64>, f64) {
        let alpha = z[z.len() - 1];
        match self.rest {
            Some(m) => (vec![0.0; m], alpha),
            None => (z[..z.len() - 1].to_vec(), alpha),
        }
    }

    /// α into the family's parameter values (there since the start: the
    /// request holds it at its FROM; no key allocated per evaluation).
    fn set_alpha(&mut self, alpha: f64) {
        match self.orbits.values.get_mut(&self.first) {
            Some(v) => *v = alpha,
            None => {
                self.orbits.values.insert(self.first.clone(), alpha);
            }
        }
    }

    /// The family's evaluation (F, ∂F/∂x, M) at (x; α, β).
    pub(super) fn inner(
        &mut self,
        x: &[f64],
        alpha: f64,
        beta: f64,
    ) -> Result<Evaluation, ShootingError> {
        self.set_alpha(alpha);
        self.orbits.evaluate(x, beta)
    }

    /// F alone at (x; α, β).
    pub(super) fn residual(
        &mut self,
        x: &[f64],
        alpha: f64,
        beta: f64,
    ) -> Result<Vec<f64>, ShootingError> {
        self.set_alpha(alpha);
        self.orbits.value(x, beta)
    }

    /// g and the family's evaluation at (x; α, β).
    fn condition_at(
        &mut self,
        x: &[f64],
        alpha: f64,
        beta: f64,
    ) -> Result<(f64, Evaluation), ShootingError> {
        let e = self.inner(x, alpha, beta)?;
        let g = self.condition.value(&e.fx, &e.monodromy);
        match g.is_finite() {
            true => Ok((g, e)),
            false => Err(ShootingError::Outside(format!(
                "the curve's condition is not finite at {} = {alpha}",
                self.first
            ))),
        }
    }
}

impl Branch for Extended<'_> {
    fn unknowns(&self) -> usize {
        match self.rest {
            Some(_) => 1,
            None => self.orbits.unknowns() + 1,
        }
    }

    fn evaluate(&mut self, z: &[f64], beta: f64) -> Result<Evaluation, ShootingError> {
        let (x, alpha) = self.split(z);
        let (g, e) = self.condition_at(&x, alpha, beta)?;
        let d = |v: f64| 1e-6 * (1.0 + v.abs());
        let da = d(alpha);
        let ga = (self.condition_at(&x, alpha + da, beta)?.0 - g) / da;
        if self.rest.is_some() {
            return Ok(Evaluation {
                f: vec![g],
                fx: DMatrix::from_element(1, 1, ga),
                monodromy: e.monodromy,
            });
        }
        let m = x.len();
        let r = e.f.len();
        let (up, down) = (
            self.residual(&x, alpha + da, beta)?,
            self.residual(&x, alpha - da, beta)?,
        );
        let mut fx = DMatrix::zeros(r + 1, m + 1);
        fx.view_mut((0, 0), (r, m)).copy_from(&e.fx);
        for i in 0..r {
            fx[(i, m)] = (up[i] - down[i]) / (2.0 * da);
        }
        for j in 0..m {
            let mut xj = x.clone();
            let dj = d(x[j]);
            xj[j] += dj;
            fx[(r, j)] = (self.condition_at(&xj, alpha, beta)?.0 - g) / dj;
        }
        fx[(r, m)] = ga;
        let mut f = e.f;
        f.push(g);
        Ok(Evaluation {
            f,
            fx,
            monodromy: e.monodromy,
        })
    }

    fn value(&mut self, z: &[f64], beta: f64) -> Result<Vec<f64>, ShootingError> {
        let (x, alpha) = self.split(z);
        let (g, e) = self.condition_at(&x, alpha, beta)?;
        let mut f = match self.rest {
            Some(_) => vec![],
            None => e.f,
        };
        f.push(g);
        Ok(f)
    }

    fn interrupted(&self) -> bool {
        self.orbits.interrupted()
    }

    fn found(&self, points: usize) {
        self.orbits.found(points)
    }

    fn outside(&self, z: &[f64]) -> bool {
        let alpha = z[z.len() - 1];
        !(alpha >= self.range.0 && alpha <= self.range.1)
    }
}
