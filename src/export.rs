//! Stage 6 (third part): code export. A model's first-order system, its
//! Jacobian and its closed-form solution as one self-contained Rust module;
//! the whole derivation as a standalone LaTeX document.

use crate::codegen::{cse, rust_body};
use crate::derive::Derivation;
use crate::evaluate::{Formulas, first_order, jacobian, solution};
use crate::perturbation::PeriodicSolution;
use symbolica::atom::Atom;

/// Why code could not be exported.
#[derive(Clone, Debug, thiserror::Error)]
pub enum ExportError {
    /// A formula holds a number with no finite `f64` literal (`inf` and `NaN`
    /// are not Rust).
    #[error("`{function}`, formula {index}: the number {number} has no finite f64 value")]
    NonFinite {
        /// The generated function.
        function: String,
        /// Which output.
        index: usize,
        /// The number as Symbolica prints it.
        number: String,
    },
    /// The bundled models could not be derived.
    #[error(transparent)]
    Derive(#[from] crate::derive::DeriveError),
}

/// Every number of `exprs` must print as a finite `f64` literal.
fn check_numbers(function: &str, exprs: &[Atom]) -> Result<(), ExportError> {
    for (index, e) in exprs.iter().enumerate() {
        if let Some(number) = crate::symbolic::non_finite_number(e) {
            return Err(ExportError::NonFinite {
                function: function.to_string(),
                index,
                number,
            });
        }
    }
    Ok(())
}

/// 64-bit FNV-1a of a model file's text: generated modules record it, so a
/// module is known to be stale once the file changes.
pub fn source_hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn quote(v: &[String]) -> String {
    v.iter()
        .map(|s| format!("{s:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One Rust function `name(t, [state,] params, target)` computing `f`.
pub fn rust_function(
    name: &str,
    doc: &str,
    f: &Formulas,
    target: &str,
) -> Result<String, ExportError> {
    check_numbers(name, &f.exprs)?;
    let prog = cse(&f.exprs);
    let state_arg = if f.state.is_empty() {
        String::new()
    } else {
        "state: &[f64], ".to_string()
    };
    let mut o = String::new();
    for line in doc.lines() {
        o += &format!("/// {line}\n");
    }
    o += &format!(
        "#[allow(unused_variables, non_snake_case, clippy::all)]\npub fn {name}(t: f64, {state_arg}params: &[f64], {target}: &mut [f64]) {{\n"
    );
    o += &bindings(f);
    o += &rust_body(&prog, target, "    ");
    o += "}\n";
    Ok(o)
}

/// Gaussian elimination emitted into modules whose right-hand side solves the
/// mass-matrix form numerically.
const SOLVE: &str = "/// Solves m x = b by Gaussian elimination with partial pivoting; b becomes x.
fn solve<const N: usize>(mut m: [[f64; N]; N], b: &mut [f64; N]) {
    for c in 0..N {
        let mut p = c;
        for r in c + 1..N {
            if m[r][c].abs() > m[p][c].abs() {
                p = r;
            }
        }
        m.swap(c, p);
        b.swap(c, p);
        for r in c + 1..N {
            let l = m[r][c] / m[c][c];
            for k in c..N {
                m[r][k] -= l * m[c][k];
            }
            b[r] -= l * b[c];
        }
    }
    for c in (0..N).rev() {
        let mut s = b[c];
        for k in c + 1..N {
            s -= m[c][k] * b[k];
        }
        b[c] = s / m[c][c];
    }
}
";

fn bindings(f: &Formulas) -> String {
    let mut o = String::new();
    if f.time != "t" {
        o += &format!("    let {} = t;\n", f.time);
    }
    for (i, s) in f.state.iter().enumerate() {
        o += &format!("    let {s} = state[{i}];\n");
    }
    for (i, p) in f.params.iter().enumerate() {
        o += &format!("    let {p} = params[{i}];\n");
    }
    o
}

/// `rhs` and `jacobian` that assemble M̃ Q'' = f̃ and solve it numerically
/// (the Jacobian as M̃⁻¹(∂f̃/∂yⱼ − ∂M̃/∂yⱼ Q'')): far smaller than the solved,
/// expanded accelerations when there are several coordinates.
fn rust_mass_matrix_system(
    f: &Formulas,
    mass: &[Vec<symbolica::atom::Atom>],
    forcing: &[symbolica::atom::Atom],
    doc: &str,
) -> Result<String, ExportError> {
    use crate::symbolic::diff;
    let n = mass.len();
    let ny = 2 * n;
    let flat: Vec<_> = mass.iter().flatten().chain(forcing).cloned().collect();
    check_numbers("rhs", &flat)?;
    let head = |name: &str, target: &str, doc: &str| {
        format!(
            "{}#[allow(unused_variables, non_snake_case, clippy::all)]\npub fn {name}(t: f64, state: &[f64], params: &[f64], {target}: &mut [f64]) {{\n{}",
            doc.lines()
                .map(|l| format!("/// {l}\n"))
                .collect::<String>(),
            bindings(f)
        )
    };
    let unpack = |w: &str, off: usize| {
        format!(
            "    let mut m = [[0.0_f64; {n}]; {n}];\n    let mut a = [0.0_f64; {n}];\n    for i in 0..{n} {{\n        for k in 0..{n} {{\n            m[i][k] = {w}[{off} + i * {n} + k];\n        }}\n        a[i] = {w}[{off} + {nn} + i];\n    }}\n",
            nn = n * n
        )
    };
    let mut o = head("rhs", "dstate", doc);
    o += &format!("    let mut w = [0.0_f64; {}];\n", flat.len());
    o += &rust_body(&cse(&flat), "w", "    ");
    o += &unpack("w", 0);
    o += &format!(
        "    solve(m, &mut a);\n    dstate[..{n}].copy_from_slice(&state[{n}..]);\n    dstate[{n}..].copy_from_slice(&a);\n}}\n\n"
    );
    // the Jacobian: M, f, then ∂(M, f)/∂y_j for every state variable y_j
    let mut all = flat.clone();
    for y in &f.state {
        all.extend(flat.iter().map(|e| diff(e, y)));
    }
    let block = flat.len();
    o += &head(
        "jacobian",
        "jac",
        &format!("The Jacobian ∂fᵢ/∂yⱼ of `rhs`, row-major ({ny}×{ny}: `jac[i * {ny} + j]`)."),
    );
    o += &format!("    let mut w = [0.0_f64; {}];\n", all.len());
    o += &rust_body(&cse(&all), "w", "    ");
    o += &unpack("w", 0);
    o += &format!(
        "    solve(m, &mut a);\n    jac.fill(0.0);\n    for i in 0..{n} {{\n        jac[i * {ny} + {n} + i] = 1.0;\n    }}\n    for j in 0..{ny} {{\n        let off = {block} * (j + 1);\n        let mut r = [0.0_f64; {n}];\n        for i in 0..{n} {{\n            r[i] = w[off + {nn} + i];\n            for k in 0..{n} {{\n                r[i] -= w[off + i * {n} + k] * a[k];\n            }}\n        }}\n        solve(m, &mut r);\n        for i in 0..{n} {{\n            jac[({n} + i) * {ny} + j] = r[i];\n        }}\n    }}\n}}\n\n",
        nn = n * n
    );
    o += SOLVE;
    Ok(o)
}

/// What a module's right-hand side is.
pub fn rhs_description(d: &Derivation, truncate: Option<i64>) -> String {
    match truncate {
        None => "the exact scaled equations of motion".to_string(),
        Some(n) => format!(
            "the series of the equations of motion through {}^-{n}",
            d.scaled.large_parameter
        ),
    }
}

/// The Rust module of a derivation: `STATE`, `PARAMS`, `rhs`, `jacobian`, and
/// `solution` when the perturbation hierarchy was solved (`Err` says why not).
pub fn rust_module(
    d: &Derivation,
    truncate: Option<i64>,
    sol: Result<&PeriodicSolution, String>,
) -> Result<String, ExportError> {
    let m = &d.model;
    let f = first_order(d, truncate);
    let n = f.state.len();
    let mut o = format!(
        "//! Generated by pendula from `{}` (model `{}`, variant `{}`): do not edit.\n//!\n//! Right-hand side: {}. Self-contained, no dependencies.\n#![allow(clippy::all, non_snake_case, unused)]\n\n",
        file_name(d),
        m.name,
        d.variant,
        rhs_description(d, truncate)
    );
    o += &format!(
        "/// 64-bit FNV-1a hash of the model file this module was generated from.\npub const SOURCE_HASH: u64 = 0x{:016x};\n",
        source_hash(&m.source)
    );
    o += &format!(
        "/// State variables, in the order `state` holds them: coordinates, then their derivatives.\npub const STATE: &[&str] = &[{}];\n",
        quote(&f.state)
    );
    o += &format!(
        "/// Parameters, in the order `params` takes them.\npub const PARAMS: &[&str] = &[{}];\n",
        quote(&f.params)
    );
    o += &format!(
        "/// Series order of the right-hand side (`None`: exact).\npub const RHS_ORDER: Option<i64> = {truncate:?};\n\n"
    );
    let doc = format!(
        "The first-order system y' = f({}, y), y = STATE: {}.",
        f.time,
        rhs_description(d, truncate)
    );
    let mass_form = match truncate {
        None if d.scaled.coordinates.len() > 1 => {
            crate::expansion::scaled_mass_matrix_form(&d.equations, &d.model).ok()
        }
        _ => None,
    };
    if let Some((mass, forcing)) = mass_form {
        o += &rust_mass_matrix_system(
            &f,
            &mass,
            &forcing,
            &format!(
                "{doc}\nAssembles the mass-matrix form M(Q, {}) Q'' = f and solves it.",
                f.time
            ),
        )?;
    } else {
        o += &rust_function("rhs", &doc, &f, "dstate")?;
        o += "\n";
        o += &rust_function(
            "jacobian",
            &format!("The Jacobian ∂fᵢ/∂yⱼ of `rhs`, row-major ({n}×{n}: `jac[i * {n} + j]`)."),
            &jacobian(&f),
            "jac",
        )?;
        o += "\n";
    }
    match sol {
        Ok(s) => {
            o += &format!(
                "/// Order in {} of the closed-form solution.\npub const SOLUTION_ORDER: i64 = {};\n\n",
                s.large_parameter, s.order
            );
            o += &rust_function(
                "solution",
                &format!(
                    "The periodic solution q = Σₖ {mu}⁻ᵏ qₖ({t}) through {mu}^-{k}: `out` = coordinates, then their derivatives.\nResonant denominators: {r}.",
                    mu = s.large_parameter,
                    t = s.time,
                    k = s.order,
                    r = resonance_list(s)
                ),
                &solution(s, &f.params),
                "out",
            )?;
        }
        Err(why) => {
            o += &format!("// No closed-form solution: {}\n", why.replace('\n', " "));
        }
    }
    Ok(o)
}

fn resonance_list(s: &PeriodicSolution) -> String {
    if s.resonances.is_empty() {
        return "none".into();
    }
    let p = crate::symbolic::Printer {
        descending: true,
        ..Default::default()
    };
    s.resonances
        .iter()
        .map(|r| p.print(&r.denominator, crate::symbolic::Style::Plain))
        .collect::<Vec<_>>()
        .join(", ")
}

fn file_name(d: &Derivation) -> String {
    d.model
        .file
        .file_name()
        .map(|f| format!("derivations/{}", f.to_string_lossy()))
        .unwrap_or_default()
}

/// The file name of a generated module.
pub fn module_name(model_file: &std::path::Path, variant: &str) -> String {
    let stem = model_file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    format!("{stem}_{variant}").replace('-', "_")
}

/// Order of the bundled modules' series and solutions.
pub const BUNDLED_ORDER: i64 = 3;

/// The generated modules of every model file in `dir` and every variant, with
/// the registry `mod.rs`: `(file name, contents)`, in a fixed order.
pub fn bundled(dir: &std::path::Path) -> Result<Vec<(String, String)>, ExportError> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| {
            crate::derive::DeriveError::from(crate::model::ModelError::whole_file(
                dir.display().to_string(),
                "",
                e.to_string(),
            ))
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    let mut registry = String::from(
        "//! Generated by `pendula generate` from `derivations/*.toml`: do not edit.\n//! A test fails when a module is stale.\n\n",
    );
    let mut entries = String::new();
    for f in &files {
        let m = crate::model::Model::load(f).map_err(crate::derive::DeriveError::from)?;
        for v in m.variant_names() {
            let d = crate::derive::derive(&m, &v, BUNDLED_ORDER)?;
            let sol = crate::perturbation::solve(&d.series, &d.quasilinear);
            let name = module_name(f, &v);
            let module = rust_module(
                &d,
                crate::evaluate::variant_truncation(&d),
                sol.as_ref().map_err(|e| e.to_string()),
            )?;
            registry += &format!("#[rustfmt::skip]\npub mod {name};\n");
            let solution = if sol.is_ok() {
                format!("Some(({name}::SOLUTION_ORDER, {name}::solution))")
            } else {
                "None".into()
            };
            entries += &format!(
                "    Compiled {{\n        model: {:?},\n        variant: {:?},\n        source_hash: {name}::SOURCE_HASH,\n        state: {name}::STATE,\n        params: {name}::PARAMS,\n        rhs_order: {name}::RHS_ORDER,\n        rhs: {name}::rhs,\n        jacobian: {name}::jacobian,\n        solution: {solution},\n    }},\n",
                m.name, v
            );
            out.push((format!("{name}.rs"), module));
        }
    }
    registry += "\nuse crate::native::Compiled;\n\n/// Every generated module.\npub const ALL: &[Compiled] = &[\n";
    registry += &entries;
    registry += "];\n";
    out.push(("mod.rs".into(), registry));
    Ok(out)
}

/// Escape text for LaTeX.
fn tex_text(s: &str) -> String {
    let mut o = String::new();
    for c in s.chars() {
        match c {
            '\\' => o += "\\textbackslash{}",
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                o.push('\\');
                o.push(c)
            }
            '~' => o += "\\textasciitilde{}",
            '^' => o += "\\textasciicircum{}",
            _ => o.push(c),
        }
    }
    o
}

/// A standalone LaTeX document (amsmath): the model, its Lagrangian, the
/// exact scaled equations, their series, and the periodic solution with its
/// resonances, in the paper's notation.
pub fn latex_document(d: &Derivation, sol: Result<&PeriodicSolution, String>) -> String {
    use crate::symbolic::{Printer, Style, atom, latex_name};
    let m = &d.model;
    let p = Printer::new(m.coordinates.clone());
    let mut o = String::from(
        "\\documentclass[10pt]{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n\\setlength{\\textwidth}{16cm}\\setlength{\\oddsidemargin}{0cm}\n",
    );
    o += &format!(
        "\\title{{{}: variant {}}}\n\\author{{generated by pendula from \\texttt{{{}}}}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle\n\n",
        tex_text(&m.name),
        tex_text(&d.variant),
        tex_text(&file_name(d))
    );
    o += &format!("\\section{{Model}}\n{}\n\n", tex_text(&m.description));
    let names = |v: &[String]| {
        v.iter()
            .map(|s| format!("${}$", latex_name(s)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    o += &format!(
        "Generalized coordinates: {}; time ${}$; parameters: {}.\n\n",
        names(&m.coordinates),
        latex_name(&m.time),
        names(&m.parameters)
    );
    o += "Body positions:\n\\begin{align*}\n";
    let rows: Vec<String> = m
        .bodies
        .iter()
        .map(|b| {
            let comps: Vec<String> = b
                .position
                .iter()
                .map(|c| p.print(&atom(&c.expr), Style::Latex))
                .collect();
            format!(
                "\\mathbf{{r}}_{{\\mathrm{{{}}}}} &= \\left({}\\right)",
                tex_text(&b.name),
                comps.join(",\\; ")
            )
        })
        .collect();
    o += &rows.join(" \\\\\n");
    o += "\n\\end{align*}\n";
    let s = &m.scaling;
    o += &format!(
        "Scaling: ${} = {}\\, {}$, large parameter ${}$, parameters {}.\n\n",
        latex_name(&s.time),
        p.print(&atom(&s.time_factor.expr), Style::Latex),
        latex_name(&m.time),
        latex_name(&s.large_parameter),
        names(&s.parameters)
    );
    o += "\\section{Lagrangian, exact equations and their series}\n";
    o += &crate::report::latex(d);
    o += "\n\\section{Periodic solution}\n";
    match sol {
        Ok(sol) => {
            o += &format!(
                "$q = \\sum_k {}^{{-k}} q_k$ through order {}.\n",
                latex_name(&sol.large_parameter),
                sol.order
            );
            o += &crate::solution_report::latex(sol, &m.name, &d.variant);
            if sol.resonances.is_empty() {
                o += "\nNo resonant denominators.\n";
            } else {
                let rp = Printer {
                    descending: true,
                    ..Default::default()
                };
                o += "\nResonant denominators (the solution does not exist where one vanishes):\n\\begin{itemize}\n";
                for r in &sol.resonances {
                    o += &format!(
                        "\\item ${} = 0$ (harmonic {}, from order {})\n",
                        rp.print(&r.factored, Style::Latex),
                        r.harmonic,
                        r.order
                    );
                }
                o += "\\end{itemize}\n";
            }
        }
        Err(why) => o += &format!("No closed-form solution: {}\n", tex_text(&why)),
    }
    o += "\\end{document}\n";
    break_long_rows(&o, 220)
}

/// Break `align*` rows longer than `width` at top-level `+`/`−` signs into
/// continuation lines (`\\ &\quad …`): TeX reads lines of bounded length and
/// a page has a width.
pub fn break_long_rows(doc: &str, width: usize) -> String {
    let mut out = String::new();
    for line in doc.lines() {
        let Some(eq) = line.find("&=") else {
            out += line;
            out.push('\n');
            continue;
        };
        if line.len() <= width {
            out += line;
            out.push('\n');
            continue;
        }
        let (head, body) = line.split_at(eq + 2);
        let bytes = body.as_bytes();
        let mut depth: i64 = 0;
        let mut cuts = Vec::new();
        let mut last = 0;
        let mut i = 0;
        while i < bytes.len() {
            let rest = &body[i..];
            if rest.starts_with("\\left") {
                depth += 1;
                i += 5;
                continue;
            }
            if rest.starts_with("\\right") {
                depth -= 1;
                i += 6;
                continue;
            }
            match bytes[i] {
                b'{' => depth += 1,
                b'}' => depth -= 1,
                b' ' if depth == 0
                    && (rest.starts_with(" + ") || rest.starts_with(" - "))
                    && i - last > width =>
                {
                    cuts.push(i);
                    last = i;
                }
                _ => {}
            }
            i += 1;
        }
        out += head;
        let mut start = 0;
        for c in cuts {
            out += &body[start..c];
            out += " \\\\\n&\\quad";
            start = c;
        }
        out += &body[start..];
        out.push('\n');
    }
    out
}
