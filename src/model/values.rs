//! Values given for a model's parameters, checked by name: each one a
//! parameter, each parameter given (the large parameter μ only where asked,
//! and never 0), none that is swept or varied. The command line's `--set`
//! and the Python package's `set=` both check here and word the option.

use std::collections::HashMap;

/// Why given values do not fit the parameters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValuesError {
    /// A name that is not a parameter of the scaled equations.
    #[error("'{name}' is not a parameter of the scaled equations (parameters: {list})")]
    NotParameter {
        /// The name given.
        name: String,
        /// The parameters, comma separated.
        list: String,
    },
    /// A parameter with no value.
    #[error("no value for the parameter '{name}' (parameters: {list})")]
    Missing {
        /// The parameter.
        name: String,
        /// The parameters, comma separated.
        list: String,
    },
    /// μ = 0.
    #[error("{name} = 0: the large parameter must be nonzero")]
    ZeroLarge {
        /// μ's name.
        name: String,
    },
    /// An expression that does not parse.
    #[error("'{text}': {message}")]
    Expression {
        /// The text given.
        text: String,
        /// What the parser says.
        message: String,
    },
    /// A name in an expression that is not a parameter (nor `pi`).
    #[error("'{name}' is not a parameter ({list})")]
    Unknown {
        /// The name.
        name: String,
        /// The parameters, comma separated.
        list: String,
    },
    /// A value for a parameter that is swept or varied (`why` says which).
    #[error("'{name}' {why}: it cannot be set too")]
    Taken {
        /// The parameter.
        name: String,
        /// `is swept`, `is varied by --vary`, …
        why: String,
    },
}

fn list(parameters: &[String]) -> String {
    parameters.join(", ")
}

/// Every parameter's value from `given` (the large one `large` only when
/// `large_required`; μ = 0 refused).
pub fn assigned(
    given: &[(String, f64)],
    parameters: &[String],
    large: &str,
    large_required: bool,
) -> Result<HashMap<String, f64>, ValuesError> {
    if let Some((k, _)) = given.iter().find(|(k, _)| !parameters.contains(k)) {
        return Err(ValuesError::NotParameter {
            name: k.clone(),
            list: list(parameters),
        });
    }
    if let Some(p) = parameters
        .iter()
        .find(|p| (large_required || *p != large) && !given.iter().any(|(k, _)| k == *p))
    {
        return Err(ValuesError::Missing {
            name: p.clone(),
            list: list(parameters),
        });
    }
    if given.iter().any(|(k, v)| k == large && *v == 0.0) {
        return Err(ValuesError::ZeroLarge {
            name: large.to_string(),
        });
    }
    Ok(given.iter().cloned().collect())
}

/// The values of the parameters that are neither swept nor varied (`taken`,
/// which `why` names): none of `taken` given, every other parameter given.
pub fn fixed(
    given: &[(String, f64)],
    (taken, why): (&[&str], &str),
    parameters: &[String],
) -> Result<HashMap<String, f64>, ValuesError> {
    let mut out = HashMap::new();
    for (k, v) in given {
        if taken.contains(&k.as_str()) {
            return Err(ValuesError::Taken {
                name: k.clone(),
                why: why.to_string(),
            });
        }
        if !parameters.contains(k) {
            return Err(ValuesError::NotParameter {
                name: k.clone(),
                list: list(parameters),
            });
        }
        out.insert(k.clone(), *v);
    }
    let unset = parameters
        .iter()
        .find(|p| !out.contains_key(*p) && !taken.contains(&p.as_str()));
    match unset {
        Some(p) => Err(ValuesError::Missing {
            name: p.clone(),
            list: list(parameters),
        }),
        None => Ok(out),
    }
}

/// An expression of the parameters (`pi` allowed): a period, a start, a bound.
pub fn expression(text: &str, parameters: &[String]) -> Result<crate::expr::Expr, ValuesError> {
    let e = crate::expr::parse(text).map_err(|e| ValuesError::Expression {
        text: text.to_string(),
        message: e.message,
    })?;
    match e
        .symbols()
        .into_iter()
        .find(|(s, _)| s != "pi" && !parameters.contains(s))
    {
        Some((name, _)) => Err(ValuesError::Unknown {
            name,
            list: list(parameters),
        }),
        None => Ok(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn assigned_names_the_stray_the_missing_and_a_zero_mu() {
        let p = names(&["a", "mu"]);
        let v = |pairs: &[(&str, f64)]| -> Vec<(String, f64)> {
            pairs.iter().map(|(k, x)| (k.to_string(), *x)).collect()
        };
        assert_eq!(
            assigned(&v(&[("a", 1.0), ("b", 2.0)]), &p, "mu", false),
            Err(ValuesError::NotParameter {
                name: "b".into(),
                list: "a, mu".into()
            })
        );
        assert!(matches!(
            assigned(&v(&[("a", 1.0)]), &p, "mu", true),
            Err(ValuesError::Missing { name, .. }) if name == "mu"
        ));
        assert_eq!(
            assigned(&v(&[("a", 1.0)]), &p, "mu", false).unwrap().len(),
            1
        );
        assert!(matches!(
            assigned(&v(&[("a", 1.0), ("mu", 0.0)]), &p, "mu", true),
            Err(ValuesError::ZeroLarge { .. })
        ));
        assert!(matches!(
            fixed(&v(&[("a", 1.0)]), (&["a"], "is swept"), &p),
            Err(ValuesError::Taken { name, .. }) if name == "a"
        ));
        assert_eq!(
            fixed(&v(&[("mu", 3.0)]), (&["a"], "is swept"), &p).unwrap()["mu"],
            3.0
        );
    }
}
