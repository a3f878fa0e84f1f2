//! The scaling of a model file to its nondimensional form: τ = κ t, each
//! physical coordinate an affine function of one scaled coordinate, the
//! physical parameters substituted until only the scaled ones remain.

use super::sample_points;
use super::schema::*;
use super::validate::Ctx;
use super::*;
use std::collections::BTreeSet;
use toml::Spanned;

pub(super) fn substitutions(
    cx: &Ctx,
    raw: &BTreeMap<String, Spanned<String>>,
    field: &str,
    parameters: &[String],
    scaled: &BTreeSet<String>,
    physical: &BTreeSet<String>,
) -> Result<BTreeMap<String, Located>, ModelError> {
    let allowed: BTreeSet<String> = physical.union(scaled).cloned().collect();
    let mut out = BTreeMap::new();
    for (k, v) in raw {
        let f = format!("{field}.{k}");
        if !parameters.contains(k) {
            return Err(cx.err(
                Some(v.span().start),
                &f,
                format!("'{k}' is not a physical parameter"),
            ));
        }
        let l = cx.expr(v, &f)?;
        cx.check_symbols(&l, &allowed, "not a physical or scaled parameter")?;
        out.insert(k.clone(), l);
    }
    Ok(out)
}

pub(super) fn scaling(
    cx: &Ctx,
    s: &RawScaling,
    time: &str,
    coordinates: &[String],
    parameters: &[String],
) -> Result<Scaling, ModelError> {
    let tname = cx.name(&s.time, "scaling.time")?;
    let mut scaled_params = Vec::new();
    for (i, p) in s.parameters.get_ref().iter().enumerate() {
        let n = cx.name(p, &format!("scaling.parameters[{i}]"))?;
        if n == tname || coordinates.contains(&n) || n == time {
            return Err(cx.err(
                Some(p.span().start),
                &format!("scaling.parameters[{i}]"),
                format!("'{n}' is the time or a coordinate"),
            ));
        }
        scaled_params.push(n);
    }
    let mu = s.large_parameter.get_ref().clone();
    if !scaled_params.contains(&mu) {
        return Err(cx.err(
            Some(s.large_parameter.span().start),
            "scaling.large_parameter",
            format!("'{mu}' is not one of scaling.parameters"),
        ));
    }
    let physical: BTreeSet<String> = std::iter::once(time.to_string())
        .chain(coordinates.iter().cloned())
        .chain(parameters.iter().cloned())
        .collect();
    let scaled: BTreeSet<String> = scaled_params.iter().cloned().collect();
    let time_factor = cx.expr(&s.time_factor, "scaling.time_factor")?;
    let points = sample_points([&time_factor.expr], 3);
    if points
        .iter()
        .all(|p| time_factor.expr.eval(p).is_ok_and(|v| v == 0.0))
    {
        return Err(cx.err(
            Some(time_factor.offset),
            "scaling.time_factor",
            format!(
                "'{}' is zero: tau = kappa*t needs a nonzero kappa",
                time_factor.text
            ),
        ));
    }
    let params: BTreeSet<String> = parameters
        .iter()
        .cloned()
        .chain(scaled.iter().cloned())
        .collect();
    cx.check_symbols(&time_factor, &params, "not a parameter")?;
    let substitute = substitutions(
        cx,
        &s.substitute,
        "scaling.substitute",
        parameters,
        &scaled,
        &physical,
    )?;
    let mut coords = Vec::new();
    let mut new_names = BTreeSet::new();
    for (k, v) in &s.coordinates {
        let f = format!("scaling.coordinates.{k}");
        if !coordinates.contains(k) {
            return Err(cx.err(
                Some(v.span().start),
                &f,
                format!("'{k}' is not a coordinate"),
            ));
        }
        let l = cx.expr(v, &f)?;
        let fresh: Vec<_> = l
            .expr
            .symbols()
            .into_iter()
            .filter(|(n, _)| !params.contains(n))
            .collect();
        let [(new, _)] = fresh.as_slice() else {
            return Err(cx.err(
                Some(v.span().start),
                &f,
                "the scaling must contain exactly one new coordinate name besides parameters",
            ));
        };
        if (coordinates.contains(new) && new != k)
            || *new == tname
            || !new_names.insert(new.clone())
        {
            return Err(cx.err(
                Some(v.span().start),
                &f,
                format!("scaled name '{new}' clashes with another name"),
            ));
        }
        coords.push((k.clone(), new.clone(), l));
    }
    for c in coordinates {
        if !s.coordinates.contains_key(c) {
            if !new_names.insert(c.clone()) {
                return Err(cx.err(
                    Some(s.parameters.span().start),
                    "scaling.coordinates",
                    format!("'{c}' is used twice"),
                ));
            }
            coords.push((
                c.clone(),
                c.clone(),
                Located {
                    expr: expr::parse(c).expect("name"),
                    field: "scaling.coordinates".into(),
                    offset: 0,
                    text: c.clone(),
                },
            ));
        }
    }
    // keep the order of the model's coordinates
    coords.sort_by_key(|(k, _, _)| coordinates.iter().position(|c| c == k));
    Ok(Scaling {
        time: tname,
        time_factor,
        large_parameter: mu,
        parameters: scaled_params,
        substitute,
        coordinates: coords,
        physical: false,
    })
}
