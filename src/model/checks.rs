//! `[[checks]]`: a coordinate's known acceleration, or an equation of its
//! motion that must vanish with the derived accelerations; validated here
//! (symbols, and an equation's dependence on an acceleration).

use super::schema::RawCheck;
use super::validate::Ctx;
use super::{Check, CheckForm, Located, ModelError};
use std::collections::{BTreeSet, HashMap};

impl Ctx<'_> {
    pub(super) fn checks(
        &self,
        raw: &[RawCheck],
        prefix: &str,
        coordinates: &[String],
        physical: &BTreeSet<String>,
    ) -> Result<Vec<Check>, ModelError> {
        let allowed: BTreeSet<String> = physical
            .iter()
            .cloned()
            .chain(
                coordinates
                    .iter()
                    .map(|q| crate::symbolic::names::velocity(q)),
            )
            .collect();
        let mut checks = Vec::new();
        for (i, c) in raw.iter().enumerate() {
            let f = format!("{prefix}[{i}]");
            if !coordinates.contains(c.coordinate.get_ref()) {
                return Err(self.err(
                    Some(c.coordinate.span().start),
                    &format!("{f}.coordinate"),
                    format!("'{}' is not a coordinate", c.coordinate.get_ref()),
                ));
            }
            let (text, form, key) = match (&c.acceleration, &c.equation) {
                (Some(a), None) => (a, CheckForm::Acceleration, "acceleration"),
                (None, Some(e)) => (e, CheckForm::Equation, "equation"),
                _ => {
                    return Err(self.err(
                        Some(c.coordinate.span().start),
                        &f,
                        "give exactly one of `acceleration` and `equation`",
                    ));
                }
            };
            let field = format!("{f}.{key}");
            let a = self.expr(text, &field)?;
            match form {
                CheckForm::Acceleration => {
                    self.check_symbols(&a, &allowed, "not a physical symbol or velocity")?
                }
                CheckForm::Equation => {
                    let with_accelerations: BTreeSet<String> = allowed
                        .iter()
                        .cloned()
                        .chain(
                            coordinates
                                .iter()
                                .map(|q| crate::symbolic::names::acceleration(q)),
                        )
                        .collect();
                    self.check_symbols(
                        &a,
                        &with_accelerations,
                        "not a physical symbol, velocity or acceleration",
                    )?;
                    self.depends_on_accelerations(&a, coordinates, physical)?;
                }
            }
            checks.push(Check {
                coordinate: c.coordinate.get_ref().clone(),
                expr: a,
                form,
            });
        }
        Ok(checks)
    }

    /// An equation check must depend on an acceleration: ∂E/∂q̈ⱼ ≠ 0 for some
    /// j at each seeded sample point (exact, over multiduals), so that
    /// `equation = "0"` or a kinematic identity cannot pass for a check.
    fn depends_on_accelerations(
        &self,
        e: &Located,
        coordinates: &[String],
        physical: &BTreeSet<String>,
    ) -> Result<(), ModelError> {
        use crate::expr::dual::{self, Md};
        use crate::symbolic::names::{acceleration, velocity};
        let names: Vec<String> = physical
            .iter()
            .cloned()
            .chain(
                coordinates
                    .iter()
                    .flat_map(|q| [velocity(q), acceleration(q)]),
            )
            .collect();
        let params: Vec<String> = physical.iter().cloned().collect();
        for seed in 0..3 {
            let p = crate::expr::sample_point(names.iter().cloned(), &params, seed + 41);
            let env: HashMap<String, Md> = p.iter().map(|(k, v)| (k.clone(), Md::c(*v))).collect();
            let moves = coordinates.iter().any(|q| {
                let mut env = env.clone();
                let a = acceleration(q);
                env.insert(a.clone(), Md::var(p[&a], 0, 1.0));
                dual::eval(&e.expr, &env).is_ok_and(|v| v.part(0b001) != 0.0)
            });
            if !moves {
                return Err(self.err(
                    Some(e.offset),
                    &e.field,
                    "the equation does not depend on an acceleration (its derivative by every q_tt is 0 at the sample points): it cannot check the equations of motion",
                ));
            }
        }
        Ok(())
    }
}
