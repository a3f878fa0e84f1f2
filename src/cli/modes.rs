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
    let found = modes(&m, &request).map_err(|e| match e {
        LinearError::Model(e) => Error::Model(e),
        LinearError::Lock(e) => Error::Derive(e.into()),
        LinearError::Invalid { field, why } => {
            option_error(if field == "at" { "--at" } else { "--set" }, why)
        }
        source => Error::Linear {
            file: file.clone(),
            source,
        },
    })?;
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
    let doc = match a.format {
        ModesFormat::Text => crate::report::modes::text(&command, &found),
        ModesFormat::Latex => crate::report::modes::latex(&command, &found),
        ModesFormat::Json => crate::report::json_text(&crate::report::modes::json(command, &found)),
    };
    emit(&doc, a.out.as_deref())
}
