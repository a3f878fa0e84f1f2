//! Straight-line programs of derived formulas, with
//! common subexpressions shared, and their Rust source.
//!
//! A [`Program`] computes outputs y₁ … yₘ from named inputs through temporaries
//! `cse0, cse1, …`, each a subexpression that occurs at least twice. The
//! traversal is canonical (children in the order of their printed text), so
//! the program is the same whatever Symbolica's internal term order is.

use crate::symbolic::{Printer, Style, symbols, var};
use std::collections::{BTreeSet, HashMap};
use symbolica::atom::{Atom, AtomCore, AtomView};

/// A straight-line program: temporaries in dependency order, then outputs.
#[derive(Clone, Debug)]
pub struct Program {
    /// `(name, expression)` of each temporary; an expression uses only inputs
    /// and earlier temporaries.
    pub temps: Vec<(String, Atom)>,
    /// The outputs in terms of inputs and temporaries.
    pub outputs: Vec<Atom>,
}

/// The prefix of temporaries, made unique against the symbols used.
fn temp_prefix(exprs: &[Atom]) -> String {
    let used: BTreeSet<String> = exprs.iter().flat_map(symbols).collect();
    let mut prefix = String::from("cse");
    while used.iter().any(|s| s.starts_with(&prefix)) {
        prefix.push('_');
    }
    prefix
}

struct Cse {
    key: HashMap<Atom, String>,
    count: HashMap<Atom, usize>,
}

impl Cse {
    fn key(&mut self, v: AtomView<'_>) -> String {
        let a = v.to_owned();
        if let Some(k) = self.key.get(&a) {
            return k.clone();
        }
        let k = Printer::default().print(&a, Style::Plain);
        self.key.insert(a, k.clone());
        k
    }

    fn children<'a>(&mut self, v: AtomView<'a>) -> Vec<AtomView<'a>> {
        let mut c: Vec<AtomView<'a>> = match v {
            AtomView::Add(s) => s.iter().collect(),
            AtomView::Mul(m) => m.iter().collect(),
            AtomView::Fun(f) => return f.iter().collect(),
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                return vec![b, e];
            }
            _ => vec![],
        };
        let mut keyed: Vec<(String, AtomView<'a>)> =
            c.drain(..).map(|x| (self.key(x), x)).collect();
        keyed.sort_by(|a, b| a.0.cmp(&b.0));
        keyed.into_iter().map(|x| x.1).collect()
    }

    /// Count every compound node; the children of a node are counted once
    /// per occurrence of the node.
    fn count(&mut self, v: AtomView<'_>) {
        if matches!(v, AtomView::Num(_) | AtomView::Var(_)) {
            return;
        }
        let n = self.count.entry(v.to_owned()).or_insert(0);
        *n += 1;
        if *n > 1 {
            return;
        }
        for c in self.children(v) {
            self.count(c);
        }
    }
}

/// Rebuild `v` with the nodes named in `names` replaced by their variables.
fn rebuild(v: AtomView<'_>, names: &HashMap<Atom, Atom>, top: bool) -> Atom {
    let owned = v.to_owned();
    if !top && let Some(t) = names.get(&owned) {
        return t.clone();
    }
    match v {
        AtomView::Num(_) | AtomView::Var(_) => owned,
        AtomView::Add(s) => s
            .iter()
            .fold(Atom::num(0), |acc, x| acc + rebuild(x, names, false)),
        AtomView::Mul(m) => m
            .iter()
            .fold(Atom::num(1), |acc, x| acc * rebuild(x, names, false)),
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            rebuild(b, names, false).pow(rebuild(e, names, false))
        }
        AtomView::Fun(f) => {
            let args: Vec<Atom> = f.iter().map(|x| rebuild(x, names, false)).collect();
            let mut fb = symbolica::atom::FunctionBuilder::new(f.get_symbol());
            for a in &args {
                fb = fb.add_arg(a);
            }
            fb.finish()
        }
    }
}

/// `b^-k` of a variable b as `(1/b)^k`, the reciprocal computed once: one
/// division per variable instead of one per term.
fn reciprocals(exprs: &[Atom], prefix: &str) -> (Vec<(String, Atom)>, Vec<Atom>) {
    fn go(v: AtomView<'_>, prefix: &str, found: &mut BTreeSet<String>) -> Atom {
        match v {
            AtomView::Num(_) | AtomView::Var(_) => v.to_owned(),
            AtomView::Add(s) => s
                .iter()
                .fold(Atom::num(0), |acc, x| acc + go(x, prefix, found)),
            AtomView::Mul(m) => m
                .iter()
                .fold(Atom::num(1), |acc, x| acc * go(x, prefix, found)),
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                // a negative integer power k of a variable, as (1/x)^|k|
                let k = crate::symbolic::rational(e)
                    .filter(|r| r.is_integer() && num_traits::Signed::is_negative(r))
                    .and_then(|r| num_traits::ToPrimitive::to_i64(&-r.to_integer()));
                match (b, k) {
                    (AtomView::Var(x), Some(k)) => {
                        let name =
                            format!("{prefix}_inv_{}", crate::symbolic::name_of(x.get_symbol()));
                        found.insert(name.clone());
                        var(&name).pow(Atom::num(k))
                    }
                    _ => go(b, prefix, found).pow(go(e, prefix, found)),
                }
            }
            AtomView::Fun(f) => {
                let mut fb = symbolica::atom::FunctionBuilder::new(f.get_symbol());
                for a in f.iter() {
                    fb = fb.add_arg(go(a, prefix, found));
                }
                fb.finish()
            }
        }
    }
    let mut found = BTreeSet::new();
    let out = exprs
        .iter()
        .map(|e| go(e.as_view(), prefix, &mut found))
        .collect();
    let temps = found
        .into_iter()
        .map(|n| {
            let base = n[prefix.len() + "_inv_".len()..].to_string();
            (n, Atom::num(1) / var(&base))
        })
        .collect();
    (temps, out)
}

/// Share the subexpressions of `exprs` that occur more than once.
pub fn cse(exprs: &[Atom]) -> Program {
    let prefix = temp_prefix(exprs);
    let (inverses, exprs) = reciprocals(exprs, &prefix);
    let exprs = exprs.as_slice();
    let mut c = Cse {
        key: HashMap::new(),
        count: HashMap::new(),
    };
    for e in exprs {
        c.count(e.as_view());
    }
    // name the repeated nodes in canonical post-order
    let mut names: HashMap<Atom, Atom> = HashMap::new();
    let mut temps: Vec<(String, Atom)> = inverses;
    fn visit(
        v: AtomView<'_>,
        c: &mut Cse,
        prefix: &str,
        names: &mut HashMap<Atom, Atom>,
        temps: &mut Vec<(String, Atom)>,
    ) {
        if matches!(v, AtomView::Num(_) | AtomView::Var(_)) || names.contains_key(&v.to_owned()) {
            return;
        }
        for ch in c.children(v) {
            visit(ch, c, prefix, names, temps);
        }
        let repeated = c.count.get(&v.to_owned()).copied().unwrap_or(0) > 1;
        if (repeated || has_partner(v, c)) && !is_negation(v) {
            let name = format!("{prefix}{}", names.len());
            let body = rebuild(v, names, true);
            names.insert(v.to_owned(), var(&name));
            temps.push((name, body));
        }
    }
    for e in exprs {
        visit(e.as_view(), &mut c, &prefix, &mut names, &mut temps);
    }
    let outputs = exprs
        .iter()
        .map(|e| rebuild(e.as_view(), &names, false))
        .collect();
    Program { temps, outputs }
}

/// sin(x) and cos(x) of the same argument: both are computed by one `sin_cos`.
fn trig_pair(v: AtomView<'_>) -> Option<(bool, Atom)> {
    let AtomView::Fun(f) = v else { return None };
    let name = crate::symbolic::name_of(f.get_symbol());
    let is_sin = match name.as_str() {
        "sin" => true,
        "cos" => false,
        _ => return None,
    };
    (f.get_nargs() == 1).then(|| {
        (
            is_sin,
            f.iter().next().map(|a| a.to_owned()).unwrap_or_default(),
        )
    })
}

fn has_partner(v: AtomView<'_>, c: &Cse) -> bool {
    let Some((is_sin, arg)) = trig_pair(v) else {
        return false;
    };
    let partner = if is_sin { arg.cos() } else { arg.sin() };
    c.count.contains_key(&partner)
}

/// `−x` (a number times one factor) is not worth a temporary.
fn is_negation(v: AtomView<'_>) -> bool {
    match v {
        AtomView::Mul(m) => m.get_nargs() == 2 && m.iter().any(|f| matches!(f, AtomView::Num(_))),
        _ => false,
    }
}

/// The body of a Rust function evaluating `prog`: `let` lines for the
/// temporaries, then `target[i] = …;` for each output. Inputs must be bound
/// by the caller under their own names.
pub fn rust_body(prog: &Program, target: &str, indent: &str) -> String {
    let p = Printer::default();
    let mut o = String::new();
    let mut done: BTreeSet<&str> = BTreeSet::new();
    for (i, (name, e)) in prog.temps.iter().enumerate() {
        if done.contains(name.as_str()) {
            continue;
        }
        // a sin/cos pair of one argument: one sin_cos call where the first is due
        if let Some((is_sin, arg)) = trig_pair(e.as_view()) {
            let partner = prog.temps[i + 1..].iter().find(|(_, o)| {
                trig_pair(o.as_view()).is_some_and(|(s2, a2)| s2 != is_sin && a2 == arg)
            });
            if let Some((other, _)) = partner {
                let (s, c) = if is_sin { (name, other) } else { (other, name) };
                o += &format!(
                    "{indent}let ({s}, {c}) = ({}).sin_cos();\n",
                    p.print(&arg, Style::Rust)
                );
                done.insert(other.as_str());
                continue;
            }
        }
        o += &format!(
            "{indent}let {name} = {};\n",
            super::horner::horner(e, super::horner::Dialect::Rust)
        );
    }
    for (i, e) in prog.outputs.iter().enumerate() {
        o += &format!(
            "{indent}{target}[{i}] = {};\n",
            super::horner::horner(e, super::horner::Dialect::Rust)
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::eval;

    #[test]
    fn shared_subexpressions_become_temporaries_and_values_are_kept() {
        let a = crate::symbolic::parse("sin(x)*(y+x)^2 + cos(sin(x)) + 3*(y+x)^2");
        let b = crate::symbolic::parse("sin(x)^2/(y+x)^2");
        let prog = cse(&[a.clone(), b.clone()]);
        assert!(prog.temps.len() >= 2, "{:?}", prog.temps);
        // evaluate the program and compare
        let mut env: HashMap<String, f64> = [("x".into(), 0.7), ("y".into(), -1.9)]
            .into_iter()
            .collect();
        for (n, e) in &prog.temps {
            let v = eval(e, &env).unwrap();
            env.insert(n.clone(), v);
        }
        for (o, e) in prog.outputs.iter().zip([a, b]) {
            let want = eval(&e, &env).unwrap();
            assert!((eval(o, &env).unwrap() - want).abs() < 1e-12 * want.abs());
        }
    }
}
