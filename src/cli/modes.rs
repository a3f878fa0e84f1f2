//! `pendula modes`: the equilibria of the exact equations, each with its
//! linearization, characteristic polynomial, modes and stability.

use super::args::{ModesArgs, ModesFormat};
use super::{emit, option_error, variant_of};
use crate::error::{Error, Result};
use crate::linear::{LinearError, ModesRequest, modes};

/// `Q=VALUE,...` of `--at`, each coordinate once.
fn parse_at(text: &str) -> Result<Vec<(String, String)>> {
    let mut out: Vec<(String, String)> = Vec::new();
    for part in text.split(',') {
        let Some((q, v)) = part.split_once('=') else {
            return Err(option_error("--at", format!("'{part}' is not Q=VALUE")));
        };
        let (q, v) = (q.trim(), v.trim());
        if out.iter().any(|(k, _)| k == q) {
            return Err(option_error("--at", format!("{q} is given twice")));
        }
        out.push((q.to_string(), v.to_string()));
    }
    Ok(out)
}

/// Run `pendula modes`.
pub(super) fn run(a: ModesArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        super::output::figure_kind(p)?;
    }
    let m = super::load_model(&a.model)?;
    let variant = variant_of(&m, a.variant.as_deref())?;
    let at =
        a.at.as_deref()
            .map(parse_at)
            .transpose()?
            .unwrap_or_default();
    let request = ModesRequest {
        variant: variant.clone(),
        at,
        values: a.set.as_ref().map(|s| s.values.clone()).unwrap_or_default(),
    };
    let file = a.model.display().to_string();
    let error = |e| match e {
        LinearError::Model(e) => Error::Model(e),
        LinearError::Lock(e) => Error::Derive(e.into()),
        LinearError::Invalid { field, why } => {
            option_error(if field == "at" { "--at" } else { "--set" }, why)
        }
        source => Error::Linear {
            file: file.clone(),
            source,
        },
    };
    let found = modes(&m, &request).map_err(error)?;
    let mut command = format!("pendula modes {file}");
    if variant != m.default_variant {
        command += &format!(" --variant {variant}");
    }
    if let Some(at) = &a.at {
        command += &format!(" --at {at}");
    }
    if let Some(s) = &a.set {
        command += &format!(" --set {}", s.text);
    }
    // the drawing first: nothing is written where it cannot be made
    let figure = match &a.plot {
        Some(_) => {
            let drawings =
                crate::linear::drawing::mode_drawings(&m, &found).map_err(|e| match e {
                    LinearError::Invalid { why, .. } => option_error("--plot", why),
                    e => error(e),
                })?;
            if drawings.is_empty() {
                return Err(option_error(
                    "--plot",
                    "no mode has a shape to draw (modes with damping, gyroscopic or circulatory terms have none here)",
                ));
            }
            Some(crate::report::modes::figure(&found, &drawings))
        }
        None => None,
    };
    let doc = match a.format {
        ModesFormat::Text => crate::report::modes::text(&command, &found),
        ModesFormat::Latex => crate::report::modes::latex(&command, &found),
        ModesFormat::Json => crate::report::json_text(&crate::report::modes::json(command, &found)),
    };
    let rendered = figure
        .as_ref()
        .map(|f| {
            crate::report::figures::render(f).map_err(|e| option_error("--plot", e.to_string()))
        })
        .transpose()?;
    emit(&doc, a.out.as_deref())?;
    if let (Some(plot), Some((svg, png))) = (&a.plot, &rendered) {
        super::output::write_figure_file(plot, (svg, png))?;
        eprintln!("pendula: drew {}", plot.display());
    }
    Ok(())
}
