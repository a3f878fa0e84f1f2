//! The value parsers of the command line's options (`--set`, the axes, the
//! ranges, shards, `--parametric`, `--lindstedt`): a malformed value is
//! rejected before any work, by the option's name.

/// `I/N` with 1 ≤ I ≤ N: shard I of N (the value parser of `--shard`).
pub fn parse_shard(s: &str) -> Result<crate::report::chart::Shard, String> {
    let bad = || format!("'{s}' is not I/N (shard I of N, e.g. 2/8)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index == 0 || index > count {
        return Err(format!("'{s}': shards are numbered 1 to N"));
    }
    Ok(crate::report::chart::Shard { index, count })
}

/// Parse `NAME=FROM:TO:N` (the value parser of `--x` and `--y`).
pub fn parse_axis(s: &str) -> Result<crate::analysis::Axis, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("'{s}' is not NAME=FROM:TO:N"))?;
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not NAME=FROM:TO:N"));
    }
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(parts[0])?, num(parts[1])?);
    let n: usize = parts[2].trim().parse().map_err(|_| {
        format!(
            "the count '{}' in '{s}' is not a whole number",
            parts[2].trim()
        )
    })?;
    if n < 2 {
        return Err(format!("'{s}': a sweep needs N >= 2 values"));
    }
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok(crate::analysis::Axis {
        name: name.trim().to_string(),
        from,
        to,
        n,
    })
}

/// `NAME=FROM:TO` with FROM ≠ TO, finite (the value parser of `--vary`).
pub fn parse_range(s: &str) -> Result<(String, f64, f64), String> {
    let bad = || format!("'{s}' is not NAME=FROM:TO");
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    let (a, b) = range.split_once(':').ok_or_else(bad)?;
    let num = |t: &str| -> Result<f64, String> {
        match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("'{}' in '{s}' is not a finite number", t.trim())),
        }
    };
    let (from, to) = (num(a)?, num(b)?);
    if from == to {
        return Err(format!("'{s}': FROM and TO are equal"));
    }
    Ok((name.trim().to_string(), from, to))
}

/// `NAME=VALUE,NAME=VALUE`: finite values, each name once, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignments {
    /// The values, in the order given.
    pub values: Vec<(String, f64)>,
    /// The text as given (documents quote it).
    pub text: String,
}

impl Assignments {
    /// The values, all but `skip`, as exact rationals: each f64 as its
    /// shortest decimal (`0.1` and `1e-1` both give 1/10).
    pub fn exact_values(&self, skip: &str) -> Vec<(String, symbolica::atom::Atom)> {
        self.values
            .iter()
            .filter(|(k, _)| k != skip)
            .map(|(k, v)| (k.clone(), crate::solve::hill::decimal(*v)))
            .collect()
    }
}

/// `NAME:ORDER` of `--parametric` (the value parser of clap).
pub fn parse_parametric(s: &str) -> Result<(String, u32), crate::model::ParametricError> {
    crate::solve::SolveOptions::parse_parametric(s)
}

/// `Q:A` of `--lindstedt`: two names (the value parser of clap).
pub fn parse_lindstedt(s: &str) -> Result<(String, String), String> {
    let name = |n: &str| {
        let mut c = n.chars();
        c.next().is_some_and(|f| f.is_ascii_alphabetic())
            && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
    };
    match s.split_once(':') {
        Some((q, a)) if name(q) && name(a) => Ok((q.to_string(), a.to_string())),
        _ => Err(format!(
            "'{s}' is not COORDINATE:AMPLITUDE (two names, e.g. q:A)"
        )),
    }
}

/// Parse the value of `--set` (the value parser of clap).
pub fn parse_set(s: &str) -> Result<Assignments, String> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for p in s.split(',') {
        if p.trim().is_empty() {
            return Err(format!("empty entry in '{s}'"));
        }
        let (k, v) = p
            .split_once('=')
            .ok_or_else(|| format!("'{p}' is not NAME=VALUE"))?;
        let k = k.trim();
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("'{}' in '{p}' is not a number", v.trim()))?;
        if !x.is_finite() {
            return Err(format!("'{p}' is not finite"));
        }
        if out.iter().any(|(n, _)| n == k) {
            return Err(format!("'{k}' is given twice"));
        }
        out.push((k.to_string(), x));
    }
    Ok(Assignments {
        values: out,
        text: s.to_string(),
    })
}

impl std::fmt::Display for Assignments {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}
