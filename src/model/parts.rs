//! Validation of a model's TOML, bodies and variants, and the check that
//! every coordinate enters the energies: the parts of
//! [`super::Model::from_source`] that concern one entry each.

use super::schema::{RawBody, RawModel, RawVariant};
use super::validate::{Ctx, PHYSICAL_SYMBOLS};
use super::{Body, Located, ModelError, Potential, Variant, potential_exprs};
use std::collections::{BTreeMap, BTreeSet};

impl Ctx<'_> {
    /// The file's TOML as the model schema reads it: an error on a file
    /// with nothing but comments and blanks, or at the first TOML error.
    pub(super) fn raw_model(&self) -> Result<RawModel, ModelError> {
        if toml::from_str::<toml::Table>(self.src).is_ok_and(|t| t.is_empty()) {
            return Err(self.err(
                None,
                "file",
                "is empty: a model file declares at least `name`, `time`, `coordinates`, `parameters` and `[[bodies]]` (see derivations/README.md of the pendula checkout)".to_string(),
            ));
        }
        toml::from_str(self.src).map_err(|e| {
            let off = e.span().map(|s| s.start);
            let msg = e
                .message()
                .lines()
                .next()
                .unwrap_or("invalid TOML")
                .to_string();
            self.err(off, "toml", msg)
        })
    }

    /// The time, the coordinates and the parameters, each a valid name
    /// declared once, and at least one coordinate.
    pub(super) fn declared_names(
        &self,
        raw: &RawModel,
    ) -> Result<(String, Vec<String>, Vec<String>), ModelError> {
        let time = self.name(&raw.time, "time")?;
        let mut declared: BTreeMap<String, String> = BTreeMap::new();
        let mut declare = |n: &str, field: &str, off: usize| -> Result<(), ModelError> {
            if let Some(prev) = declared.insert(n.to_string(), field.to_string()) {
                return Err(self.err(
                    Some(off),
                    field,
                    format!("'{n}' is already declared in {prev}"),
                ));
            }
            Ok(())
        };
        declare(&time, "time", raw.time.span().start)?;
        if raw.coordinates.get_ref().is_empty() {
            return Err(self.err(
                Some(raw.coordinates.span().start),
                "coordinates",
                "a model needs at least one coordinate",
            ));
        }
        let mut coordinates = Vec::new();
        for (i, c) in raw.coordinates.get_ref().iter().enumerate() {
            let f = format!("coordinates[{i}]");
            let n = self.name(c, &f)?;
            declare(&n, &f, c.span().start)?;
            coordinates.push(n);
        }
        let mut parameters = Vec::new();
        for (i, c) in raw.parameters.get_ref().iter().enumerate() {
            let f = format!("parameters[{i}]");
            let n = self.name(c, &f)?;
            declare(&n, &f, c.span().start)?;
            parameters.push(n);
        }
        Ok((time, coordinates, parameters))
    }

    /// Body `i` in `dim` dimensions: mass, position, and for a rigid body
    /// both angle and inertia, every symbol one of `physical`.
    pub(super) fn body(
        &self,
        i: usize,
        b: &RawBody,
        dim: usize,
        physical: &BTreeSet<String>,
    ) -> Result<Body, ModelError> {
        let f = format!("bodies[{i}]");
        let mass = self.expr(&b.mass, &format!("{f}.mass"))?;
        let position = self.vector(&b.position, &format!("{f}.position"), Some(dim))?;
        let both = "a rigid body needs both 'angle' and 'inertia'";
        let rotation = match (&b.angle, &b.inertia) {
            (Some(a), Some(j)) => Some((
                self.expr(a, &format!("{f}.angle"))?,
                self.expr(j, &format!("{f}.inertia"))?,
            )),
            (None, None) => None,
            (Some(a), None) => {
                return Err(self.err(Some(a.span().start), &format!("{f}.angle"), both));
            }
            (None, Some(j)) => {
                return Err(self.err(Some(j.span().start), &format!("{f}.inertia"), both));
            }
        };
        for l in std::iter::once(&mass)
            .chain(&position)
            .chain(rotation.iter().flat_map(|(a, j)| [a, j]))
        {
            self.check_symbols(l, physical, PHYSICAL_SYMBOLS)?;
        }
        Ok(Body {
            name: b.name.clone(),
            mass,
            position,
            rotation,
        })
    }

    /// Every coordinate enters the kinetic or the potential energy: a
    /// position, an angle or a potential (`spans`: where each is declared).
    pub(super) fn coordinates_enter(
        &self,
        coordinates: &[String],
        spans: &[usize],
        bodies: &[Body],
        potentials: &[Potential],
    ) -> Result<(), ModelError> {
        let mut used = BTreeSet::new();
        let exprs = bodies
            .iter()
            .flat_map(|b| b.position.iter().chain(b.rotation.iter().map(|r| &r.0)))
            .chain(potentials.iter().flat_map(potential_exprs));
        for l in exprs {
            used.extend(l.expr.symbols().into_iter().map(|s| s.0));
        }
        match coordinates.iter().position(|c| !used.contains(c)) {
            Some(i) => Err(self.err(
                Some(spans[i]),
                &format!("coordinates[{i}]"),
                format!(
                    "coordinate '{}' appears in no position, angle or potential",
                    coordinates[i]
                ),
            )),
            None => Ok(()),
        }
    }

    /// Variant `name`: its potentials, substitutions (of `parameters`, into
    /// the `scaled` names, symbols of `physical`) and truncation; its checks
    /// are read with the model's.
    pub(super) fn variant(
        &self,
        name: &str,
        v: &RawVariant,
        dim: usize,
        (parameters, scaled, physical): (&[String], &BTreeSet<String>, &BTreeSet<String>),
        base: &[(String, String, Located)],
    ) -> Result<Variant, ModelError> {
        let f = format!("variants.{name}");
        let potentials = match &v.potentials {
            Some(p) => Some(self.potentials(p, &format!("{f}.potentials"), dim, physical)?),
            None => None,
        };
        let substitute = super::scaling::substitutions(
            self,
            &v.substitute,
            &format!("{f}.substitute"),
            parameters,
            scaled,
            physical,
        )?;
        let truncate = match &v.truncate {
            Some(t) if *t.get_ref() < 0 => {
                return Err(self.err(
                    Some(t.span().start),
                    &format!("{f}.truncate"),
                    "must be a non-negative order",
                ));
            }
            Some(t) => Some(*t.get_ref()),
            None => None,
        };
        let mut coordinates = BTreeMap::new();
        for (k, text) in &v.coordinates {
            let field = format!("{f}.coordinates.{k}");
            let at = Some(text.span().start);
            let Some((_, name, _)) = base.iter().find(|(c, _, _)| c == k) else {
                return Err(self.err(at, &field, format!("'{k}' is not a coordinate")));
            };
            let l = self.expr(text, &field)?;
            let fresh: Vec<String> = l
                .expr
                .symbols()
                .into_iter()
                .map(|(n, _)| n)
                .filter(|n| !scaled.contains(n) && !parameters.contains(n))
                .collect();
            if fresh != [name.clone()] {
                return Err(self.err(
                    at,
                    &field,
                    format!(
                        "the scaling must hold the base variant's scaled name '{name}' and the scaled parameters only"
                    ),
                ));
            }
            coordinates.insert(k.clone(), l);
        }
        Ok(Variant {
            description: v.description.clone(),
            potentials,
            substitute,
            truncate,
            coordinates,
            checks: None,
        })
    }
}
