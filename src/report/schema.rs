//! JSON Schemas of the documents pendula writes, generated from the structs
//! that serialise them (schemars, draft 2020-12, properties in field order,
//! each described by the field's doc comment; objects admit no other
//! properties, so an undocumented key fails validation). `pendula schemas` writes
//! them to `schemas/`; a test checks that the files there are current and
//! validates every command's output against them.

use schemars::{JsonSchema, Schema, SchemaGenerator};

/// One document: its schema file and the commands that write it.
#[derive(Clone, Debug)]
pub struct Document {
    /// File name under `schemas/`, e.g. `derivation.schema.json`.
    pub file: &'static str,
    /// The commands whose `--format json` output this is.
    pub written_by: &'static str,
    /// The schema.
    pub schema: Schema,
}

impl Document {
    /// The schema of `T`, with a title naming the commands.
    pub fn of<T: JsonSchema>(file: &'static str, written_by: &'static str) -> Self {
        let mut value = SchemaGenerator::default()
            .into_root_schema_for::<T>()
            .to_value();
        closed(&mut value);
        let mut schema = Schema::try_from(value).expect("a schema is an object");
        schema.insert(
            "description".into(),
            format!("The document of `pendula {written_by}`.").into(),
        );
        Document {
            file,
            written_by,
            schema,
        }
    }

    /// The schema as pretty JSON with a final newline (the file's contents).
    pub fn text(&self) -> String {
        serde_json::to_string_pretty(&self.schema).expect("schemas serialise") + "\n"
    }
}

/// Every object schema (one with `properties`) admits no other property;
/// descriptions keep a doc comment's text, not its code examples.
fn closed(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            if m.contains_key("properties") && !m.contains_key("additionalProperties") {
                m.insert("additionalProperties".into(), false.into());
            }
            if let Some(serde_json::Value::String(d)) = m.get_mut("description")
                && let Some(at) = d.find("\n\n```")
            {
                d.truncate(at);
            }
            m.values_mut().for_each(closed);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(closed),
        _ => {}
    }
}

/// The documents of the stages below the paper: derive, solve, stability,
/// simulate, chart (and a sharded chart's plan and parts), continue.
pub fn documents() -> Vec<Document> {
    vec![
        Document::of::<super::DerivationJson>("derivation.schema.json", "derive --format json"),
        Document::of::<super::solution::SolutionJson>(
            "solution.schema.json",
            "solve --format json",
        ),
        Document::of::<super::stability::Stability>(
            "stability.schema.json",
            "stability --format json",
        ),
        Document::of::<super::trajectory::Trajectory>(
            "trajectory.schema.json",
            "simulate --format json",
        ),
        Document::of::<super::chart::ChartJson>(
            "chart.schema.json",
            "chart --format json` and `pendula merge --format json",
        ),
        Document::of::<super::chart::PlanJson>(
            "plan.schema.json",
            "chart MODEL ... --prepare PLAN",
        ),
        Document::of::<super::chart::PartJson>("part.schema.json", "chart --plan PLAN --shard I/N"),
        Document::of::<super::continuation::ContinuationJson>(
            "continuation.schema.json",
            "continue --format json",
        ),
        Document::of::<super::curve::CurvesJson>(
            "curves.schema.json",
            "continue --curve KIND --vary A=FROM:TO --vary B=FROM:TO --format json",
        ),
        Document::of::<super::lindstedt::FreeOscillationJson>(
            "free_oscillation.schema.json",
            "solve --lindstedt Q:A --format json",
        ),
        Document::of::<super::slow::SlowFlowJson>(
            "slow_flow.schema.json",
            "solve --resonance \"P = P0 + SIGMA*mu^-K\" --format json",
        ),
        Document::of::<super::coupled::CoupledFlowJson>(
            "coupled_flow.schema.json",
            "solve --resonance \"P = P0 + SIGMA*mu^-K\" [--resonance ...] --format json (several coordinates or declarations)",
        ),
        Document::of::<super::steady::SteadyJson>(
            "steady.schema.json",
            "response MODEL --resonance ... [--resonance ...] --vary SIGMA=FROM:TO --format json (a coupled flow)",
        ),
        Document::of::<super::modes::ModesJson>(
            "modes.schema.json",
            "modes MODEL [--at Q=VALUE,...] [--set NAME=VALUE,...] --format json",
        ),
        Document::of::<super::equilibria::EquilibriaJson>(
            "equilibria.schema.json",
            "continue MODEL --equilibria --vary NAME=FROM:TO [--switch BP] --format json",
        ),
        Document::of::<super::response::ResponseJson>(
            "response.schema.json",
            "response MODEL --resonance \"P = P0 + SIGMA*mu^-K\" --vary SIGMA=FROM:TO --format json",
        ),
    ]
}
