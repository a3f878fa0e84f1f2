//! The JSON documents: each follows the schema `pendula schemas` writes,
//! key for key and in order, and the schemas in the repository are those.

use super::*;

#[test]
fn derive_json_follows_the_schema() {
    let v = json_document(&[
        "derive",
        "derivations/elliptic_pendulum.toml",
        "--variant",
        "paper",
        "--format",
        "json",
    ]);
    assert_follows_schema("derivation.schema.json", &v);
    assert_eq!(v["model"], "elliptic_pendulum");
    assert_eq!(v["time"], "tau");
    assert_eq!(v["large_parameter"], "mu");
    let acc = &v["accelerations"][0];
    assert_eq!(acc["coordinate"], "phi");
    // every expression is in the plain syntax, re-parsable by the model-file parser
    for s in acc["series"].as_array().unwrap() {
        pendula::expr::parse(s["expr"].as_str().unwrap()).unwrap();
    }
    assert_eq!(acc["series"][2]["expr"], "-1/2*phi^2*sin(tau)");
}

/// A schema in schemas/ (written by `pendula schemas` from the structs).
fn schema(file: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("schemas").join(file))
        .unwrap_or_else(|e| panic!("schemas/{file}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// The schema `s` that applies to `v`: a `$ref` into `$defs` followed, and
/// of `anyOf`/`oneOf` branches (an optional value, an enum with data) the
/// first that is not null and, for an object, has every key of `v`.
fn resolve<'a>(
    root: &'a serde_json::Value,
    s: &'a serde_json::Value,
    v: &serde_json::Value,
) -> &'a serde_json::Value {
    if let Some(r) = s.get("$ref").and_then(|r| r.as_str()) {
        let name = r.strip_prefix("#/$defs/").expect("a local reference");
        return resolve(root, &root["$defs"][name], v);
    }
    let branches = s
        .get("anyOf")
        .or_else(|| s.get("oneOf"))
        .and_then(|a| a.as_array());
    if let Some(branches) = branches {
        let fits = |b: &&serde_json::Value| {
            let b = resolve(root, b, v);
            if b.get("type").and_then(|t| t.as_str()) == Some("null") {
                return false;
            }
            match (
                v.as_object(),
                b.get("properties").and_then(|p| p.as_object()),
            ) {
                (Some(m), Some(props)) => m.keys().all(|k| props.contains_key(k)),
                (Some(_), None) => false,
                _ => true,
            }
        };
        if let Some(b) = branches.iter().find(fits) {
            return resolve(root, b, v);
        }
    }
    s
}

/// The keys of every object of `v` come in the order of its schema's
/// `properties` (JSON Schema cannot say that; the structs' field order is
/// the documented order).
fn assert_key_order(
    root: &serde_json::Value,
    s: &serde_json::Value,
    v: &serde_json::Value,
    path: &str,
) {
    let s = resolve(root, s, v);
    match v {
        serde_json::Value::Object(m) => {
            let props = s["properties"]
                .as_object()
                .unwrap_or_else(|| panic!("{path}: an object where the schema has none"));
            let order: Vec<&String> = props.keys().collect();
            let at: Vec<usize> = m
                .keys()
                .map(|k| {
                    order
                        .iter()
                        .position(|o| *o == k)
                        .unwrap_or_else(|| panic!("{path}.{k}: not in the schema"))
                })
                .collect();
            assert!(
                at.windows(2).all(|w| w[0] < w[1]),
                "{path}: keys {:?} are not in the schema's order {order:?}",
                m.keys().collect::<Vec<_>>()
            );
            for (k, child) in m {
                assert_key_order(root, &props[k], child, &format!("{path}.{k}"));
            }
        }
        serde_json::Value::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                // a list's `items`, or a tuple's `prefixItems`
                let item = s
                    .get("items")
                    .or_else(|| s.get("prefixItems").and_then(|p| p.get(i)))
                    .unwrap_or_else(|| panic!("{path}: an array schema has items"));
                assert_key_order(root, item, e, &format!("{path}[{i}]"));
            }
        }
        _ => {}
    }
}

/// Why `v` does not follow schemas/`file`: validation errors (jsonschema)
/// and, if it validates, a key out of the schema's order. `None` if it follows.
pub(crate) fn schema_violation(file: &str, v: &serde_json::Value) -> Option<String> {
    let root = schema(file);
    let validator = jsonschema::validator_for(&root).expect("a valid schema");
    let errors: Vec<String> = validator
        .iter_errors(v)
        .map(|e| format!("{e} at '{}'", e.instance_path()))
        .collect();
    if !errors.is_empty() {
        return Some(errors.join("; "));
    }
    std::panic::catch_unwind(|| assert_key_order(&root, &root, v, ""))
        .err()
        .map(|p| {
            p.downcast_ref::<String>()
                .cloned()
                .unwrap_or_else(|| "key order".into())
        })
}

/// A document follows its schema: valid, and keys in the documented order.
pub(crate) fn assert_follows_schema(file: &str, v: &serde_json::Value) {
    if let Some(why) = schema_violation(file, v) {
        panic!("schemas/{file}: {why}");
    }
}

/// The ordered keys of each object level of a JSON value, by path (the
/// first object seen at a path; every other must have the same keys).
fn actual_keys(v: &serde_json::Value) -> std::collections::BTreeMap<String, Vec<String>> {
    fn walk(
        v: &serde_json::Value,
        path: &str,
        out: &mut std::collections::BTreeMap<String, Vec<String>>,
    ) {
        match v {
            serde_json::Value::Object(m) => {
                let keys: Vec<String> = m.keys().cloned().collect();
                let seen = out.entry(path.to_string()).or_insert_with(|| keys.clone());
                assert_eq!(*seen, keys, "two objects at {path} differ in their keys");
                for (k, child) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(child, &p, out);
                }
            }
            serde_json::Value::Array(a) => {
                for e in a {
                    walk(e, &format!("{path}[]"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = Default::default();
    walk(v, "", &mut out);
    out
}

#[test]
fn tables_json_has_the_documented_fields() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("t.json");
    let o = pendula(&[
        "tables",
        "--format",
        "json",
        "--data",
        "tests/models/two_rows.csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    // every key documented, in the documented order, none more
    assert_follows_schema("tables.schema.json", &v);
    assert_eq!(actual_keys(&v)["[]"].len(), 16);
    for r in rows {
        let d = r["paper_numeric"].as_f64().unwrap() - r["numeric"].as_f64().unwrap();
        assert!((r["numeric_difference"].as_f64().unwrap() - d).abs() < 1e-15);
    }
    // Omega = 1.5: phi_max = 1/(Omega^2 - 1) = 0.8 to O(mu^-2)
    assert!((rows[0]["analytic"].as_f64().unwrap() - 0.8).abs() < 1e-6);
}

#[test]
fn stability_json_follows_the_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("st.json");
    let o = pendula(&[
        "stability",
        "derivations/elliptic_pendulum.toml",
        "--set",
        "Omega=2.5,nu=0.8,mu=50",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_follows_schema("stability.schema.json", &v);
    assert_eq!(actual_keys(&v)[""].len(), 11);
    assert_eq!(v["period_source"], "forcing");
    assert!(v["trivial_multipliers"].as_array().unwrap().is_empty());
    assert_eq!(v["stable"], true);
    // a conservative system: the two multipliers multiply to 1; at Omega = 2.5 they sit near -1
    let z: Vec<(f64, f64)> = v["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["re"].as_f64().unwrap(), m["im"].as_f64().unwrap()))
        .collect();
    let (re, im) = (
        z[0].0 * z[1].0 - z[0].1 * z[1].1,
        z[0].0 * z[1].1 + z[0].1 * z[1].0,
    );
    assert!((re - 1.0).abs() < 1e-6 && im.abs() < 1e-6, "{z:?}");
    // the same multipliers by the hand shooting on the equation written by
    // hand, from the leading-order orbit phi = sin(tau)/(Omega^2 - 1)
    let (omega, nu, mu) = (2.5, 0.8, 50.0);
    let rhs = |t: f64, y: &[f64; 2]| {
        let mut dy = [0.0; 2];
        hand_written::model1_exact_rhs(t, y, &[omega, nu, mu], &mut dy);
        dy
    };
    let guess = [0.0, 1.0 / (omega * omega - 1.0)];
    let (_, mm) = shooting::orbit(&rhs, std::f64::consts::TAU, &guess, (4000, 1e-10));
    for w in mm.complex_eigenvalues().iter() {
        let nearest = z
            .iter()
            .map(|(re, im)| (w.re - re).hypot(w.im - im))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-6, "{w} against {z:?}");
    }
    // near -1: the variational equation is d'' + (Omega^2 cos(phi/mu) + nu
    // cos(tau)/mu + ...) d = 0, whose multipliers are exp(+-2 pi i w) with w
    // = Omega = 5/2 up to O((nu/mu)^2, (phi/mu)^2) ~ 3e-4
    for (re, im) in &z {
        let angle = im.atan2(*re).abs();
        assert!(
            (angle - std::f64::consts::PI).abs() < 2.0 * std::f64::consts::PI * 1e-3,
            "{re} + {im} i"
        );
    }
}

#[test]
fn the_schemas_in_the_repository_are_what_pendula_schemas_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let o = pendula(&["schemas", "--out", tmp.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let written = names(tmp.path());
    assert_eq!(
        written,
        names(&root().join("schemas")),
        "run `pendula schemas`"
    );
    assert_eq!(written.len(), 18);
    for n in &written {
        assert_eq!(
            std::fs::read_to_string(tmp.path().join(n)).unwrap(),
            std::fs::read_to_string(root().join("schemas").join(n)).unwrap(),
            "schemas/{n} is stale: run `pendula schemas`"
        );
    }
}

#[test]
fn the_schema_check_rejects_an_extra_key_a_missing_key_and_a_swapped_order() {
    let v = json_document(&[
        "derive",
        "derivations/simple_pendulum.toml",
        "--order",
        "2",
        "--format",
        "json",
    ]);
    let file = "derivation.schema.json";
    assert_eq!(schema_violation(file, &v), None);
    let mut extra = v.clone();
    extra["accelerations"][0]["undocumented"] = 1.into();
    let why = schema_violation(file, &extra).expect("an extra key is a violation");
    assert!(why.contains("undocumented"), "{why}");
    let mut missing = v.clone();
    missing.as_object_mut().unwrap().shift_remove("model");
    let why = schema_violation(file, &missing).expect("a missing key is a violation");
    assert!(why.contains("model"), "{why}");
    let m = v.as_object().unwrap();
    let mut swapped = serde_json::Map::new();
    let keys: Vec<&String> = m.keys().collect();
    swapped.insert(keys[1].clone(), m[keys[1]].clone());
    for k in keys.iter().filter(|k| **k != keys[1]) {
        swapped.insert((*k).clone(), m[*k].clone());
    }
    let why = schema_violation(file, &serde_json::Value::Object(swapped))
        .expect("a swapped key order is a violation");
    assert!(why.contains("schema's order"), "{why}");
}

#[test]
fn every_json_document_follows_its_schema() {
    let cases: [(&[&str], &str); 16] = [
        (
            &["derive", "derivations/mathieu.toml", "--format", "json"],
            "derivation.schema.json",
        ),
        (
            &[
                "derive",
                "derivations/elliptic_pendulum.toml",
                "--compare-paper",
                "--format",
                "json",
            ],
            "comparison.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/elliptic_pendulum.toml",
                "--order",
                "2",
                "--format",
                "json",
            ],
            "solution.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/spring_body_ellipse.toml",
                "--order",
                "0",
                "--set",
                "a=0.1,b=0.1,sigma=2.3,omega_n=3.2,gamma=0.5,h=1,G=1,mu=20",
                "--format",
                "json",
            ],
            "solution.schema.json",
        ),
        (
            &[
                "simulate",
                "derivations/damped_driven_pendulum.toml",
                "--set",
                "Omega=1.5,delta=0.2,f=1,mu=5",
                "--t-end",
                "2",
                "--samples",
                "5",
                "--format",
                "json",
            ],
            "trajectory.schema.json",
        ),
        (
            &[
                "chart",
                "derivations/mathieu.toml",
                "--x",
                "a=0.1:0.4:2",
                "--set",
                "q=0.2",
            ],
            "chart.schema.json",
        ),
        (
            &[
                "continue",
                "derivations/damped_driven_pendulum.toml",
                "--vary",
                "f=0.5:1",
                "--set",
                "Omega=2,delta=0.2,mu=1",
                "--initial",
                "zero",
            ],
            "continuation.schema.json",
        ),
        (
            &[
                "continue",
                "derivations/damped_mathieu.toml",
                "--curve",
                "PD",
                "--vary",
                "delta=0:0.6",
                "--vary",
                "eps=0.3:0.1",
                "--set",
                "c=0.05",
            ],
            "curves.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/van_der_pol_weak.toml",
                "--lindstedt",
                "q:A",
                "--order",
                "2",
                "--set",
                "mu=4",
                "--format",
                "json",
            ],
            "free_oscillation.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/damped_duffing.toml",
                "--variant",
                "weak",
                "--resonance",
                "Omega = 1 + sigma*mu^-2",
                "--format",
                "json",
            ],
            "slow_flow.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/damped_duffing.toml",
                "--variant",
                "weak",
                "--resonance",
                "Omega = 1 + sigma*mu^-2",
                "--order",
                "2",
                "--format",
                "json",
            ],
            "slow_flow.schema.json",
        ),
        (
            &[
                "solve",
                "derivations/quadratic_pair.toml",
                "--resonance",
                "w2 = 1 + s2*mu^-1",
                "--resonance",
                "w1 = 1/2 + s1*mu^-1",
                "--format",
                "json",
            ],
            "coupled_flow.schema.json",
        ),
        (
            &[
                "response",
                "derivations/quadratic_pair.toml",
                "--resonance",
                "w2 = 1 + s2*mu^-1",
                "--resonance",
                "w1 = 1/2 + s1*mu^-1",
                "--vary",
                "s2=-1:1",
                "--set",
                "c=1,d1=0.1,d2=0.1,s1=0.2,f=0.3",
                "--points",
                "10",
            ],
            "steady.schema.json",
        ),
        (
            &[
                "response",
                "derivations/damped_duffing.toml",
                "--variant",
                "weak",
                "--resonance",
                "Omega = 1 + sigma*mu^-2",
                "--vary",
                "sigma=-4:1",
                "--set",
                "delta=0.5,f=1,beta3=1",
                "--points",
                "50",
            ],
            "response.schema.json",
        ),
        (
            &[
                "modes",
                "derivations/bead_on_hoop.toml",
                "--set",
                "m=1,g=1,r=1,omega=2",
                "--format",
                "json",
            ],
            "modes.schema.json",
        ),
        (
            &[
                "continue",
                "derivations/self_excited.toml",
                "--equilibria",
                "--vary",
                "mu=-0.5:0.5",
                "--set",
                "a=1,b=2",
            ],
            "equilibria.schema.json",
        ),
    ];
    for (args, file) in cases {
        let v = json_document(args);
        if let Some(why) = schema_violation(file, &v) {
            panic!("{args:?} against schemas/{file}: {why}");
        }
    }
    // the solve document with --set carries its values, the one without does not
    let with = json_document(cases[3].0);
    assert!(with.get("values").is_some());
    assert!(json_document(cases[2].0).get("values").is_none());
}
