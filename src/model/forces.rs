//! Validation of the non-conservative terms: the Rayleigh dissipation
//! function R(q, q̇, t) and generalized forces Qᵢ(q, q̇, t), which enter the
//! Euler–Lagrange equations as d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ + ∂R/∂q̇ᵢ = Qᵢ.

use super::sample_points;
use super::schema::{RawDissipation, RawForce};
use super::validate::Ctx;
use super::{Force, Located, ModelError};
use crate::symbolic::names::{acceleration, velocity};
use std::collections::BTreeSet;
use toml::Spanned;

impl Ctx<'_> {
    /// Symbols of a non-conservative term: physical ones and velocities; an
    /// acceleration is named as such.
    fn rate_symbols(
        &self,
        l: &Located,
        coordinates: &[String],
        physical: &BTreeSet<String>,
        what: &str,
    ) -> Result<(), ModelError> {
        for (s, span) in l.expr.symbols() {
            if coordinates.iter().any(|q| acceleration(q) == s) {
                return Err(self.err(
                    Some(l.offset + span.0),
                    &l.field,
                    format!("'{s}' is an acceleration: {what} depends on the coordinates, velocities and time only"),
                ));
            }
        }
        let allowed: BTreeSet<String> = physical
            .iter()
            .cloned()
            .chain(coordinates.iter().map(|q| velocity(q)))
            .collect();
        self.check_symbols(l, &allowed, "not a physical symbol or velocity")
    }

    /// `[dissipation] R = "..."`: a function of the velocities, non-negative
    /// at seeded sample points (a negative R pumps energy in).
    pub(super) fn dissipation(
        &self,
        raw: Option<&Spanned<RawDissipation>>,
        coordinates: &[String],
        physical: &BTreeSet<String>,
    ) -> Result<Option<Located>, ModelError> {
        let Some(raw) = raw else { return Ok(None) };
        let r = self.expr(&raw.get_ref().r, "dissipation.R")?;
        let what = "a Rayleigh function";
        self.rate_symbols(&r, coordinates, physical, what)?;
        let velocities: Vec<String> = coordinates.iter().map(|q| velocity(q)).collect();
        if !r.expr.symbols().iter().any(|s| velocities.contains(&s.0)) {
            return Err(self.err(
                Some(r.offset),
                &r.field,
                format!(
                    "R is not a function of the velocities ({}): its forces are −∂R/∂q̇",
                    velocities.join(", ")
                ),
            ));
        }
        for p in sample_points([&r.expr], 6) {
            if let Ok(v) = r.expr.eval(&p)
                && v < 0.0
            {
                let mut at: Vec<String> = p.iter().map(|(k, x)| format!("{k} = {x:.3}")).collect();
                at.sort();
                return Err(self.err(
                    Some(r.offset),
                    &r.field,
                    format!(
                        "R = {v:.4} < 0 at {}: a Rayleigh function is non-negative (negative damping)",
                        at.join(", ")
                    ),
                ));
            }
        }
        Ok(Some(r))
    }

    /// `[[forces]]`: one generalized force per coordinate.
    pub(super) fn forces(
        &self,
        raw: &[RawForce],
        coordinates: &[String],
        physical: &BTreeSet<String>,
    ) -> Result<Vec<Force>, ModelError> {
        let mut out: Vec<Force> = Vec::new();
        for (i, f) in raw.iter().enumerate() {
            let field = format!("forces[{i}]");
            let c = f.coordinate.get_ref();
            if !coordinates.contains(c) {
                return Err(self.err(
                    Some(f.coordinate.span().start),
                    &format!("{field}.coordinate"),
                    format!("'{c}' is not a coordinate ({})", coordinates.join(", ")),
                ));
            }
            if out.iter().any(|o| o.coordinate == *c) {
                return Err(self.err(
                    Some(f.coordinate.span().start),
                    &format!("{field}.coordinate"),
                    format!("a force on '{c}' is already given: write their sum once"),
                ));
            }
            let q = self.expr(&f.q, &format!("{field}.Q"))?;
            self.rate_symbols(&q, coordinates, physical, "a generalized force")?;
            out.push(Force {
                coordinate: c.clone(),
                force: q,
            });
        }
        Ok(out)
    }
}
