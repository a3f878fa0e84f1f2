//! The TOML schema of model files as read (serde), before validation; every
//! string keeps its span for located errors.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawModel {
    pub(super) name: Spanned<String>,
    #[serde(default)]
    pub(super) description: String,
    pub(super) time: Spanned<String>,
    pub(super) coordinates: Spanned<Vec<Spanned<String>>>,
    pub(super) parameters: Spanned<Vec<Spanned<String>>>,
    pub(super) bodies: Spanned<Vec<RawBody>>,
    #[serde(default)]
    pub(super) potentials: Vec<RawPotential>,
    #[serde(default)]
    pub(super) scaling: Option<Spanned<RawScaling>>,
    #[serde(default)]
    pub(super) default_variant: Option<Spanned<String>>,
    #[serde(default)]
    pub(super) variants: BTreeMap<String, Spanned<RawVariant>>,
    #[serde(default)]
    pub(super) checks: Vec<RawCheck>,
    #[serde(default)]
    pub(super) dissipation: Option<Spanned<RawDissipation>>,
    #[serde(default)]
    pub(super) forces: Vec<RawForce>,
    #[serde(default)]
    pub(super) solve: Option<Spanned<RawSolve>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolve {
    pub(super) parametric: Option<Spanned<String>>,
    pub(super) order: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDissipation {
    #[serde(rename = "R")]
    pub(super) r: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawForce {
    pub(super) coordinate: Spanned<String>,
    #[serde(rename = "Q")]
    pub(super) q: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBody {
    pub(super) name: String,
    pub(super) mass: Spanned<String>,
    pub(super) position: Spanned<Vec<Spanned<String>>>,
    pub(super) angle: Option<Spanned<String>>,
    pub(super) inertia: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPotential {
    pub(super) kind: Spanned<String>,
    pub(super) g: Option<Spanned<String>>,
    pub(super) direction: Option<Spanned<Vec<Spanned<String>>>>,
    pub(super) stiffness: Option<Spanned<String>>,
    pub(super) rest_length: Option<Spanned<String>>,
    pub(super) length: Option<Spanned<String>>,
    pub(super) from: Option<Spanned<Vec<Spanned<String>>>>,
    pub(super) to: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(rename = "V")]
    pub(super) v: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScaling {
    pub(super) time: Spanned<String>,
    pub(super) time_factor: Spanned<String>,
    pub(super) large_parameter: Spanned<String>,
    pub(super) parameters: Spanned<Vec<Spanned<String>>>,
    #[serde(default)]
    pub(super) substitute: BTreeMap<String, Spanned<String>>,
    #[serde(default)]
    pub(super) coordinates: BTreeMap<String, Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVariant {
    #[serde(default)]
    pub(super) description: String,
    pub(super) potentials: Option<Vec<RawPotential>>,
    #[serde(default)]
    pub(super) substitute: BTreeMap<String, Spanned<String>>,
    pub(super) truncate: Option<Spanned<i64>>,
    #[serde(default)]
    pub(super) coordinates: BTreeMap<String, Spanned<String>>,
    #[serde(default)]
    pub(super) checks: Vec<RawCheck>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCheck {
    pub(super) coordinate: Spanned<String>,
    pub(super) acceleration: Option<Spanned<String>>,
    pub(super) equation: Option<Spanned<String>>,
}
