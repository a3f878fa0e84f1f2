//! Validation of a model file: names, symbols, dimensions, potentials and
//! checks, each expression parsed once and checked numerically at seeded
//! sample points (divisions by zero, unit gravity directions), without
//! Symbolica.

use super::sample_points;
use super::schema::*;
use super::*;
use crate::expr::{BinOp, ExprKind};
use std::collections::BTreeSet;
use toml::Spanned;

/// What a symbol of the physics may be, for its error.
pub(super) const PHYSICAL_SYMBOLS: &str = "not the time, a coordinate or a parameter";

/// Names no model may declare.
pub(super) const RESERVED: &[&str] = &["pi", "e", "i", "E", "I"];

/// The file being validated: its name and text, for located errors.
pub(super) struct Ctx<'a> {
    pub(super) file: String,
    pub(super) src: &'a str,
}

impl Ctx<'_> {
    pub(super) fn err(
        &self,
        offset: Option<usize>,
        field: &str,
        message: impl Into<String>,
    ) -> ModelError {
        ModelError::at(&self.file, self.src, offset, field, message)
    }

    /// Parse the expression in a string field. Offsets inside the string map to
    /// the file assuming a basic one-line string (one opening quote).
    pub(super) fn expr(&self, s: &Spanned<String>, field: &str) -> Result<Located, ModelError> {
        let base = s.span().start + 1;
        let l = expr::parse(s.get_ref())
            .map(|e| Located {
                expr: e,
                field: field.to_string(),
                offset: base,
                text: s.get_ref().clone(),
            })
            .map_err(|e| {
                let text = s.get_ref();
                let shown = if text.chars().count() > 60 {
                    format!("{}…", text.chars().take(60).collect::<String>())
                } else {
                    text.clone()
                };
                self.err(
                    Some(base + e.offset),
                    field,
                    format!("{} in '{shown}'", e.message),
                )
            })?;
        self.check_divisions(&l)?;
        Ok(l)
    }

    pub(super) fn name(&self, s: &Spanned<String>, field: &str) -> Result<String, ModelError> {
        let n = s.get_ref();
        let ok = !n.is_empty()
            && n.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(self.err(
                Some(s.span().start),
                field,
                format!("'{n}' is not a valid name (letters, digits, '_', starting with a letter)"),
            ));
        }
        if n.ends_with("_t") || n.ends_with("_tt") || n.starts_with("pendula_") {
            return Err(self.err(
                Some(s.span().start),
                field,
                format!("'{n}' is reserved: names ending in _t/_tt denote time derivatives"),
            ));
        }
        if RESERVED.contains(&n.as_str()) || expr::FUNCTIONS.contains(&n.as_str()) {
            return Err(self.err(
                Some(s.span().start),
                field,
                format!("'{n}' is a reserved name"),
            ));
        }
        Ok(n.clone())
    }

    pub(super) fn check_symbols(
        &self,
        l: &Located,
        allowed: &BTreeSet<String>,
        what: &str,
    ) -> Result<(), ModelError> {
        for (s, span) in l.expr.symbols() {
            if !allowed.contains(&s) {
                let near = super::suggest::nearest(&s, allowed)
                    .map(|n| format!("; did you mean '{n}'?"))
                    .unwrap_or_default();
                return Err(self.err(
                    Some(l.offset + span.0),
                    &l.field,
                    format!("unknown symbol '{s}' ({what}){near}"),
                ));
            }
        }
        Ok(())
    }

    /// A gravity direction must be a unit vector (else it silently scales g):
    /// |d|² = 1 at seeded sample points of its symbols.
    pub(super) fn check_unit(
        &self,
        d: &[Located],
        offset: usize,
        field: &str,
    ) -> Result<(), ModelError> {
        for p in sample_points(d.iter().map(|l| &l.expr), 3) {
            let mut n2 = 0.0;
            for l in d {
                let x = l.expr.eval(&p).unwrap_or(f64::NAN);
                n2 += x * x;
            }
            // NaN (a direction that cannot be evaluated) fails too
            if (n2 - 1.0).abs() > 1e-12 || n2.is_nan() {
                return Err(self.err(
                    Some(offset),
                    field,
                    format!(
                        "is not a unit vector (|direction|² = {n2}); give the strength in 'g' and a unit direction"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Divisions by an expression that is zero at every sample point (`1/0`,
    /// `x/(a - a)`, `0^-1`): an error at the divisor.
    pub(super) fn check_divisions(&self, l: &Located) -> Result<(), ModelError> {
        let mut bad: Option<&Expr> = None;
        find_zero_divisor(&l.expr, &mut bad);
        match bad {
            Some(d) => Err(self.err(
                Some(l.offset + d.span.0),
                &l.field,
                format!(
                    "division by zero: '{}' is 0",
                    l.text.get(d.span.0..d.span.1).unwrap_or("?")
                ),
            )),
            None => Ok(()),
        }
    }

    /// `[[checks]]` entries (of the model, or of a variant under `prefix`).
    pub(super) fn vector(
        &self,
        v: &Spanned<Vec<Spanned<String>>>,
        field: &str,
        dim: Option<usize>,
    ) -> Result<Vec<Located>, ModelError> {
        if v.get_ref().is_empty() {
            return Err(self.err(Some(v.span().start), field, "empty vector"));
        }
        if let Some(d) = dim
            && v.get_ref().len() != d
        {
            return Err(self.err(
                Some(v.span().start),
                field,
                format!(
                    "has {} components, the bodies' positions have {d}",
                    v.get_ref().len()
                ),
            ));
        }
        v.get_ref()
            .iter()
            .enumerate()
            .map(|(i, s)| self.expr(s, &format!("{field}[{i}]")))
            .collect()
    }

    pub(super) fn potentials(
        &self,
        raw: &[RawPotential],
        prefix: &str,
        dim: usize,
        allowed: &BTreeSet<String>,
    ) -> Result<Vec<Potential>, ModelError> {
        let what = PHYSICAL_SYMBOLS;
        raw.iter()
            .enumerate()
            .map(|(i, p)| {
                let f = format!("{prefix}[{i}]");
                let kind = p.kind.get_ref().as_str();
                let koff = Some(p.kind.span().start);
                let need = |v: &Option<Spanned<String>>, name: &str| {
                    v.clone().ok_or_else(|| {
                        self.err(koff, &f, format!("a '{kind}' potential needs '{name}'"))
                    })
                };
                let allowed_fields: &[&str] = match kind {
                    "gravity" => &["g", "direction"],
                    "spring" => &["stiffness", "rest_length", "length", "from", "to"],
                    "expression" => &["V"],
                    _ => return Err(self.err(
                        koff,
                        &format!("{f}.kind"),
                        format!(
                            "unknown potential kind '{kind}' (known: gravity, spring, expression)"
                        ),
                    )),
                };
                let present = [
                    ("g", p.g.is_some()),
                    ("direction", p.direction.is_some()),
                    ("stiffness", p.stiffness.is_some()),
                    ("rest_length", p.rest_length.is_some()),
                    ("length", p.length.is_some()),
                    ("from", p.from.is_some()),
                    ("to", p.to.is_some()),
                    ("V", p.v.is_some()),
                ];
                if let Some((extra, _)) = present
                    .iter()
                    .find(|(n, there)| *there && !allowed_fields.contains(n))
                {
                    return Err(self.err(
                        koff,
                        &f,
                        format!("field '{extra}' does not belong to a '{kind}' potential"),
                    ));
                }
                let out = match kind {
                    "gravity" => Potential::Gravity {
                        g: self.expr(&need(&p.g, "g")?, &format!("{f}.g"))?,
                        direction: match &p.direction {
                            Some(d) => {
                                let v = self.vector(d, &format!("{f}.direction"), Some(dim))?;
                                self.check_unit(&v, d.span().start, &format!("{f}.direction"))?;
                                v
                            }
                            None => {
                                return Err(self.err(
                                    koff,
                                    &f,
                                    "a 'gravity' potential needs 'direction'",
                                ));
                            }
                        },
                    },
                    "spring" => {
                        let stiffness = need(&p.stiffness, "stiffness")?;
                        let rest_length = need(&p.rest_length, "rest_length")?;
                        let length = match (&p.length, &p.from, &p.to) {
                            (Some(l), None, None) => {
                                SpringLength::Given(self.expr(l, &format!("{f}.length"))?)
                            }
                            (None, Some(a), Some(b)) => SpringLength::Between(
                                self.vector(a, &format!("{f}.from"), Some(dim))?,
                                self.vector(b, &format!("{f}.to"), Some(dim))?,
                            ),
                            _ => {
                                return Err(self.err(
                                    koff,
                                    &f,
                                    "a spring needs either 'length' or both 'from' and 'to'",
                                ));
                            }
                        };
                        Potential::Spring {
                            stiffness: self.expr(&stiffness, &format!("{f}.stiffness"))?,
                            rest_length: self.expr(&rest_length, &format!("{f}.rest_length"))?,
                            length,
                        }
                    }
                    _ => Potential::Expression(self.expr(&need(&p.v, "V")?, &format!("{f}.V"))?),
                };
                for l in potential_exprs(&out) {
                    self.check_symbols(l, allowed, what)?;
                }
                Ok(out)
            })
            .collect()
    }
}

/// The first divisor in `e` that is zero at every sample point.
fn find_zero_divisor<'a>(e: &'a Expr, out: &mut Option<&'a Expr>) {
    if out.is_some() {
        return;
    }
    let zero = |d: &Expr| {
        let points = sample_points([d], 3);
        points.iter().all(|p| d.eval(p).is_ok_and(|v| v == 0.0))
    };
    match &e.kind {
        ExprKind::Binary(BinOp::Div, a, b) => {
            if zero(b) {
                *out = Some(b);
                return;
            }
            find_zero_divisor(a, out);
            find_zero_divisor(b, out);
        }
        ExprKind::Binary(BinOp::Pow, a, b) => {
            let p = &sample_points([b.as_ref()], 1)[0];
            let negative = b.eval(p).is_ok_and(|v| v < 0.0);
            if negative && zero(a) {
                *out = Some(a);
                return;
            }
            find_zero_divisor(a, out);
            find_zero_divisor(b, out);
        }
        ExprKind::Binary(_, a, b) => {
            find_zero_divisor(a, out);
            find_zero_divisor(b, out);
        }
        ExprKind::Neg(a) | ExprKind::Call(_, a) => find_zero_divisor(a, out),
        ExprKind::Number(_) | ExprKind::Symbol(_) => {}
    }
}

impl Model {
    /// Validate a model from its text (`path` is used in messages).
    pub fn from_source(src: &str, path: &Path) -> Result<Model, ModelError> {
        let cx = Ctx {
            file: path.display().to_string(),
            src,
        };
        let raw = cx.raw_model()?;
        let name = raw.name.get_ref().clone();
        let (time, coordinates, parameters) = cx.declared_names(&raw)?;
        let physical: BTreeSet<String> = std::iter::once(time.clone())
            .chain(coordinates.iter().cloned())
            .chain(parameters.iter().cloned())
            .collect();

        if raw.bodies.get_ref().is_empty() {
            return Err(cx.err(
                Some(raw.bodies.span().start),
                "bodies",
                "a model needs at least one body",
            ));
        }
        let dim = raw.bodies.get_ref()[0].position.get_ref().len();
        let bodies = raw
            .bodies
            .get_ref()
            .iter()
            .enumerate()
            .map(|(i, b)| cx.body(i, b, dim, &physical))
            .collect::<Result<Vec<_>, _>>()?;
        let potentials = cx.potentials(&raw.potentials, "potentials", dim, &physical)?;

        let spans: Vec<usize> = raw
            .coordinates
            .get_ref()
            .iter()
            .map(|c| c.span().start)
            .collect();
        cx.coordinates_enter(&coordinates, &spans, &bodies, &potentials)?;

        let scaling = match &raw.scaling {
            Some(sc) => {
                super::scaling::scaling(&cx, sc.get_ref(), &time, &coordinates, &parameters)?
            }
            None => Scaling::physical(&time, &coordinates, &parameters),
        };

        let mut variants = BTreeMap::new();
        let default_variant = raw
            .default_variant
            .as_ref()
            .map_or("exact".to_string(), |s| s.get_ref().clone());
        let scaled_names: BTreeSet<String> = scaling.parameters.iter().cloned().collect();
        for (vname, spanned) in &raw.variants {
            if *vname == default_variant {
                return Err(cx.err(
                    Some(spanned.span().start),
                    &format!("variants.{vname}"),
                    format!("'{vname}' is the name of the base variant"),
                ));
            }
            let names = (parameters.as_slice(), &scaled_names, &physical);
            variants.insert(
                vname.clone(),
                cx.variant(vname, spanned.get_ref(), dim, names, &scaling.coordinates)?,
            );
        }

        let checks = cx.checks(&raw.checks, "checks", &coordinates, &physical)?;
        for (vname, spanned) in &raw.variants {
            let f = format!("variants.{vname}.checks");
            let declared = cx.checks(&spanned.get_ref().checks, &f, &coordinates, &physical)?;
            if let Some(v) = variants.get_mut(vname) {
                v.checks = (!declared.is_empty()).then_some(declared);
            }
        }

        let dissipation = cx.dissipation(raw.dissipation.as_ref(), &coordinates, &physical)?;
        let forces = cx.forces(&raw.forces, &coordinates, &physical)?;
        let parametric = match raw
            .solve
            .as_ref()
            .and_then(|s| s.get_ref().parametric.as_ref())
        {
            Some(p) => Some(cx.parametric(p, &scaling)?),
            None => None,
        };
        let solve_order = match raw.solve.as_ref().and_then(|s| s.get_ref().order.as_ref()) {
            Some(o) if !(0..=MAX_ORDER).contains(o.get_ref()) => {
                return Err(cx.err(
                    Some(o.span().start),
                    "solve.order",
                    format!("{} is out of range (0 to {MAX_ORDER})", o.get_ref()),
                ));
            }
            Some(o) => Some(*o.get_ref()),
            None => None,
        };
        Ok(Model {
            name,
            description: raw.description,
            file: path.to_path_buf(),
            source: src.to_string(),
            time,
            coordinates,
            parameters,
            bodies,
            potentials,
            scaling,
            default_variant,
            variants,
            checks,
            dissipation,
            forces,
            parametric,
            solve_order,
            sections: [
                ("bodies".to_string(), raw.bodies.span().start),
                (
                    "scaling".to_string(),
                    raw.scaling.as_ref().map_or(0, |s| s.span().start),
                ),
            ]
            .into(),
        })
    }
}
