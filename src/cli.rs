//! The command line: a thin layer over the library.
//!
//! Machine-readable output goes through `--out FILE` (written atomically), since
//! an unlicensed Symbolica prints its notice on standard output.

use crate::derive::{DeriveError, derive};
use crate::model::Model;
use crate::paper;
use crate::report::{self, Format};
use std::io::Write;
use std::path::{Path, PathBuf};

/// CLI errors: each is one line on stderr and exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A derivation failed.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// A paper reference file is wrong.
    #[error(transparent)]
    Paper(#[from] paper::PaperError),
    /// The perturbation solver failed.
    #[error("{file}: {source}")]
    Perturbation {
        /// Model file.
        file: String,
        /// Why.
        source: Box<crate::perturbation::PerturbationError>,
    },
    /// The tables could not be computed.
    #[error(transparent)]
    Tables(crate::tables::TablesError),
    /// A command-line option has a wrong value: `--set: 'g' is not a parameter …`.
    #[error("{option}: {message}")]
    Option {
        /// The option, e.g. `--set`.
        option: &'static str,
        /// What is wrong with its value.
        message: String,
    },
    /// Numeric work failed: an integration, a shooting or a Floquet analysis.
    #[error("{context}: {message}")]
    Numeric {
        /// What was being computed, e.g. the model file and the parameters.
        context: String,
        /// Why it failed.
        message: String,
    },
    /// A figure could not be computed or drawn.
    #[error("figure {name}: {message}")]
    Figure {
        /// The figure's file stem.
        name: String,
        /// Why.
        message: String,
    },
    /// The bundled models or data cannot be found, or a given folder is missing.
    #[error("{path}: {message}")]
    Locate {
        /// The path looked for.
        path: String,
        /// What is missing and how to give it.
        message: String,
    },
    /// Code could not be exported.
    #[error(transparent)]
    Export(#[from] crate::export::ExportError),
    /// Writing the output failed.
    #[error("{path}: cannot write: {message}")]
    Write {
        /// Target.
        path: String,
        /// Why.
        message: String,
    },
}

/// Fail early, before any work, when files cannot be written under `dir`:
/// its first existing ancestor must be a folder we can create files in.
pub fn check_writable(dir: &Path) -> Result<(), CliError> {
    let err = |m: String| CliError::Write {
        path: dir.display().to_string(),
        message: m,
    };
    let base = dir
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || a.exists())
        .filter(|a| !a.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !base.is_dir() {
        return Err(err(format!("{} is a file, not a folder", base.display())));
    }
    tempfile::tempfile_in(base).map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Temporary files of [`write_atomic`] are named `.pendula-tmp-PID-XXXXXX`.
pub const TEMP_PREFIX: &str = ".pendula-tmp-";

/// Remove temporary files in `dir` left by a pendula process that no longer
/// runs (killed while writing); those of live processes are left alone.
pub fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(TEMP_PREFIX)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            // best effort: a file another cleaner removed first is fine
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Write `contents` to `path` atomically: a temporary file in the same
/// directory, renamed over the target when complete. Missing folders are
/// created; stale temporaries of killed runs in that folder are removed.
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), CliError> {
    write_atomic_bytes(path, contents.as_bytes())
}

/// [`write_atomic`] for bytes.
pub fn write_atomic_bytes(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    let err = |m: String| CliError::Write {
        path: path.display().to_string(),
        message: m,
    };
    if path.is_dir() {
        return Err(err("is a directory".into()));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| err(e.to_string()))?;
    remove_stale_temporaries(&dir);
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!("{TEMP_PREFIX}{}-", std::process::id()))
        .tempfile_in(&dir)
        .map_err(|e| err(e.to_string()))?;
    tmp.write_all(contents).map_err(|e| err(e.to_string()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(|e| err(e.to_string()))?;
    }
    tmp.persist(path).map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// The variant asked for (`--variant`), or the base variant; an unknown name
/// is an error naming the option and the variants there are.
pub fn variant_of(m: &Model, variant: Option<&str>) -> Result<String, CliError> {
    match variant {
        None => Ok(m.default_variant.clone()),
        Some(v) if m.variant_names().iter().any(|n| n == v) => Ok(v.to_string()),
        Some(v) => Err(option_error(
            "--variant",
            format!(
                "{} has no variant '{v}' (variants: {})",
                m.file.display(),
                m.variant_names().join(", ")
            ),
        )),
    }
}

/// `--order` must lie in 0..=[`crate::expansion::MAX_ORDER`].
pub fn check_order(order: i64) -> Result<i64, CliError> {
    let max = crate::expansion::MAX_ORDER;
    if (0..=max).contains(&order) {
        Ok(order)
    } else {
        Err(option_error(
            "--order",
            format!("{order} is out of range (0 to {max})"),
        ))
    }
}

/// `pendula check`: the `[[checks]]` bound to the variant and the
/// Euler–Lagrange equations against exact derivatives (every variant asked
/// for), a verdict per check on the document; a failed check is an error.
pub fn run_check(model: &Path, variant: Option<&str>, out: Option<&Path>) -> Result<(), CliError> {
    let m = Model::load(model).map_err(DeriveError::from)?;
    let variant = variant_of(&m, variant)?;
    let d = crate::derive::derive_unchecked(&m, &variant, 0)?;
    let textbook = crate::check::textbook(&d.model, &d.accelerations);
    let el = crate::check::euler_lagrange(&d.model, &d.equations);
    let mut doc = format!("# {} — variant {variant}: checks\n\n", m.name);
    if textbook.is_empty() {
        doc += if m.checks.is_empty() {
            "no [[checks]] in the model file\n"
        } else {
            "the model's [[checks]] bind the base variant, and this variant declares none\n"
        };
    }
    for o in textbook.iter().chain(&el) {
        doc += &format!(
            "{}: {} (worst: derived {:e}, expected {:e} at {})\n",
            o.what,
            if o.passed { "ok" } else { "FAILED" },
            o.derived,
            o.expected,
            o.point
        );
    }
    let failed = textbook.iter().chain(&el).filter(|o| !o.passed).count();
    doc += &format!(
        "verdict: {}\n",
        if failed == 0 {
            format!("all {} checks pass", textbook.len() + el.len())
        } else {
            format!("{failed} of {} checks fail", textbook.len() + el.len())
        }
    );
    if let Some((k, o)) = textbook.iter().enumerate().find(|(_, o)| !o.passed) {
        print!("{doc}");
        return Err(DeriveError::from(crate::derive::check_error(&d.model, k, o)).into());
    }
    if let Some(o) = el.iter().find(|o| !o.passed) {
        print!("{doc}");
        return Err(CliError::Numeric {
            context: format!("{}: {}", model.display(), o.what),
            message: format!(
                "the derived residual is {:e}, exact derivatives give {:e} at {}",
                o.derived, o.expected, o.point
            ),
        });
    }
    emit(&doc, out)
}

/// `pendula derive`.
pub fn run_derive(
    model: &Path,
    variant: Option<&str>,
    order: i64,
    format: Format,
    compare_paper: bool,
    out: Option<&Path>,
) -> Result<(), CliError> {
    check_order(order)?;
    let m = Model::load(model).map_err(DeriveError::from)?;
    let variant = variant_of(&m, variant)?;
    let doc = if compare_paper {
        let refs = paper::load_for(&m)?;
        if refs.is_empty() {
            return Err(option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed equation of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            ));
        }
        let top = order.max(paper::required_order(&refs));
        let all = crate::derive::derive_all(&m, top)?;
        let cmp = paper::compare_all(&refs, &all)?;
        match format {
            Format::Json => serde_json::to_string_pretty(&paper::json(&cmp)).expect("json") + "\n",
            _ => paper::text(&cmp),
        }
    } else {
        let d = derive(&m, &variant, order)?;
        report::render(&d, format)
    };
    emit(&doc, out)
}

/// The audit of the printed solutions of a model against every variant's
/// solution (variants whose hierarchy cannot be solved are named with the reason).
pub fn solution_audit(m: &Model, order: i64) -> Result<Option<String>, CliError> {
    let printed = paper::load_solutions_for(m)?;
    if printed.is_empty() {
        return Ok(None);
    }
    let top = printed
        .iter()
        .flat_map(|p| p.orders.keys().copied())
        .max()
        .unwrap_or(0)
        .max(order);
    let mut cmp = Vec::new();
    let mut unsolved = String::new();
    for v in m.variant_names() {
        let d = derive(m, &v, top)?;
        match crate::perturbation::solve(&d.series, &d.quasilinear) {
            Ok(sol) => cmp.extend(paper::compare_solutions(&printed, &sol, &v)),
            Err(e) => {
                unsolved +=
                    &format!("\nVariant `{v}` has no periodic solution by this method: {e}.\n")
            }
        }
    }
    Ok(Some(format!("{}{unsolved}", paper::solutions_text(&cmp))))
}

/// `pendula solve`: the periodic solution of the hierarchy (`format` `None`: Rust source).
pub fn run_solve(
    model: &Path,
    variant: Option<&str>,
    order: i64,
    format: Option<Format>,
    compare_paper: bool,
    set: Option<&str>,
    out: Option<&Path>,
) -> Result<(), CliError> {
    check_order(order)?;
    let m = Model::load(model).map_err(DeriveError::from)?;
    if compare_paper {
        let doc = solution_audit(&m, order)?.ok_or_else(|| {
            option_error(
                "--compare-paper",
                format!(
                    "{} holds no transcription of a printed solution of '{}'",
                    paper::reference_dir(&m).display(),
                    m.name
                ),
            )
        })?;
        return emit(&doc, out);
    }
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order)?;
    if let Some(t) = d.truncate.filter(|t| order > *t) {
        return Err(option_error(
            "--order",
            format!(
                "{order} exceeds the truncation of variant '{variant}' (its equations stop at {}^-{t}); solve to --order {t} at most",
                d.scaled.large_parameter
            ),
        ));
    }
    let fail = |source| CliError::Perturbation {
        file: model.display().to_string(),
        source: Box::new(source),
    };
    let sol = crate::perturbation::solve(&d.series, &d.quasilinear).map_err(fail)?;
    let values = match set {
        Some(s) => {
            let v = parameter_values(s, &sol.parameters, &sol.large_parameter, false)?;
            for w in sol.check_parameters(&v).map_err(fail)? {
                eprintln!("pendula: warning: {w}");
            }
            let numbers = crate::solution_report::numeric_coefficients(&sol, &v).map_err(|e| {
                CliError::Numeric {
                    context: model.display().to_string(),
                    message: e,
                }
            })?;
            Some((v, numbers))
        }
        None => None,
    };
    // `None` is the Rust source
    let Some(format) = format else {
        return emit(&crate::solution_report::rust(&sol, &m.name, &variant)?, out);
    };
    let doc = match format {
        Format::Text => {
            let mut t = crate::solution_report::text(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                t += &crate::solution_report::values_text(&sol, v, numbers);
            }
            t
        }
        Format::Latex => crate::solution_report::latex(&sol, &m.name, &variant),
        Format::Json => {
            let mut j = crate::solution_report::json(&sol, &m.name, &variant);
            if let Some((v, numbers)) = &values {
                j["values"] = crate::solution_report::values_json(&sol, v, numbers);
            }
            serde_json::to_string_pretty(&j).expect("json") + "\n"
        }
    };
    emit(&doc, out)
}

/// An error about the value of a command-line option.
pub fn option_error(option: &'static str, message: impl Into<String>) -> CliError {
    CliError::Option {
        option,
        message: message.into(),
    }
}

/// Parse `NAME=VALUE,NAME=VALUE` (finite values, each name once) in the order given.
pub fn parse_set(s: &str) -> Result<Vec<(String, f64)>, CliError> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for p in s.split(',') {
        if p.trim().is_empty() {
            return Err(option_error("--set", format!("empty entry in '{s}'")));
        }
        let (k, v) = p
            .split_once('=')
            .ok_or_else(|| option_error("--set", format!("'{p}' is not NAME=VALUE")))?;
        let k = k.trim();
        let x: f64 = v.trim().parse().map_err(|_| {
            option_error("--set", format!("'{}' in '{p}' is not a number", v.trim()))
        })?;
        if !x.is_finite() {
            return Err(option_error("--set", format!("'{p}' is not finite")));
        }
        if out.iter().any(|(n, _)| n == k) {
            return Err(option_error("--set", format!("'{k}' is given twice")));
        }
        out.push((k.to_string(), x));
    }
    Ok(out)
}

/// The values of `--set` checked against the parameters of the equations: each
/// given name must be a parameter, every parameter needs a value, and the large
/// parameter must be nonzero (the scaled equations divide by it).
pub fn parameter_values(
    set: &str,
    parameters: &[String],
    large_parameter: &str,
    large_required: bool,
) -> Result<std::collections::HashMap<String, f64>, CliError> {
    let given = parse_set(set)?;
    for (k, _) in &given {
        if !parameters.contains(k) {
            return Err(option_error(
                "--set",
                format!(
                    "'{k}' is not a parameter of the scaled equations (parameters: {})",
                    parameters.join(", ")
                ),
            ));
        }
    }
    for p in parameters {
        if (large_required || p != large_parameter) && !given.iter().any(|(k, _)| k == p) {
            return Err(option_error(
                "--set",
                format!(
                    "no value for the parameter '{p}' (parameters: {})",
                    parameters.join(", ")
                ),
            ));
        }
    }
    if given.iter().any(|(k, v)| k == large_parameter && *v == 0.0) {
        return Err(option_error(
            "--set",
            format!("{large_parameter} = 0: the large parameter must be nonzero"),
        ));
    }
    Ok(given.into_iter().collect())
}

fn emit(doc: &str, out: Option<&Path>) -> Result<(), CliError> {
    match out {
        Some(p) => write_atomic(p, doc),
        None => {
            print!("{doc}");
            Ok(())
        }
    }
}

/// `pendula tables`: Tables 1–5 recomputed (`format`: md, csv or json).
pub fn run_tables(
    derivations: Option<&Path>,
    data: Option<&Path>,
    format: &str,
    out: Option<&Path>,
) -> Result<(), CliError> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let data = bundled_path(data, "--data", "data/paper_tables.csv")?;
    let m = Model::load(&derivations.join("elliptic_pendulum.toml")).map_err(DeriveError::from)?;
    let rows = crate::tables::load_paper_rows(&data).map_err(CliError::Tables)?;
    let computed = crate::tables::compute(&m, &rows).map_err(CliError::Tables)?;
    let doc = match format {
        "csv" => crate::tables::csv(&computed),
        "json" => {
            serde_json::to_string_pretty(&crate::tables::json(&computed)).expect("json") + "\n"
        }
        _ => crate::tables::markdown(&computed),
    };
    emit(&doc, out)
}

/// `pendula stability`: the 2π-periodic orbit of the exact scaled equations by
/// shooting (started from the series where the hierarchy solves), and its
/// Floquet multipliers.
pub fn run_stability(
    model: &Path,
    variant: Option<&str>,
    set: &str,
    json: bool,
    out: Option<&Path>,
) -> Result<(), CliError> {
    let m = Model::load(model).map_err(DeriveError::from)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, 3)?;
    let params = parameter_values(set, &d.scaled.parameters, &d.scaled.large_parameter, true)?;
    let n = d.scaled.coordinates.len();
    let guess = series_initial_state(model, &d, &params)?.unwrap_or_else(|| vec![0.0; 2 * n]);
    let period = std::f64::consts::TAU;
    let numeric = |message: String| CliError::Numeric {
        context: format!("{} at {set}", model.display()),
        message,
    };
    let mut sys = crate::system::system_for(&d, None, &params).map_err(numeric)?;
    let orbit = crate::analysis::floquet(sys.as_mut(), period, &guess)
        .map_err(|e| numeric(e.to_string()))?;
    let finite = orbit.initial.iter().all(|x| x.is_finite())
        && orbit
            .multipliers
            .iter()
            .all(|z| z.re.is_finite() && z.im.is_finite());
    if !finite {
        return Err(numeric(
            "the orbit or its Floquet multipliers are not finite".into(),
        ));
    }
    let stable = orbit.stable(1e-6);
    let mut at: Vec<(&String, &f64)> = params.iter().collect();
    at.sort_by(|a, b| a.0.cmp(b.0));
    let doc = if json {
        let v = serde_json::json!({
            "model": m.name,
            "variant": variant,
            "parameters": at.iter().map(|(k, v)| serde_json::json!({"name": k, "value": v})).collect::<Vec<_>>(),
            "period": period,
            "initial_state": orbit.initial,
            "multipliers": orbit.multipliers.iter().map(|z| serde_json::json!({"re": z.re, "im": z.im})).collect::<Vec<_>>(),
            "stable": stable,
        });
        serde_json::to_string_pretty(&v).expect("json") + "\n"
    } else {
        let mut o = format!(
            "# {} — variant {variant}: periodic orbit at {set}\n\n",
            m.name
        );
        o += &format!(
            "initial state ({}): {:?}\n",
            d.scaled
                .coordinates
                .iter()
                .chain(d.scaled.coordinates.iter())
                .enumerate()
                .map(|(i, q)| if i < n { q.clone() } else { format!("{q}_t") })
                .collect::<Vec<_>>()
                .join(", "),
            orbit.initial
        );
        for z in &orbit.multipliers {
            o += &format!(
                "multiplier {:+.12} {:+.12}i  |λ| = {:.12}\n",
                z.re,
                z.im,
                z.norm()
            );
        }
        o += &format!(
            "verdict: {}\n",
            if stable {
                "stable (no multiplier outside the unit circle)"
            } else {
                "unstable"
            }
        );
        o
    };
    emit(&doc, out)
}

/// The checkout this binary belongs to: the folder above the executable (as in
/// `target/release/pendula`) that holds `Cargo.toml` and `derivations/`, else
/// the folder it was built from, when that still exists.
pub fn checkout_root() -> Option<PathBuf> {
    let is_root = |d: &Path| d.join("Cargo.toml").is_file() && d.join("derivations").is_dir();
    let exe = std::env::current_exe()
        .ok()
        .and_then(|e| e.canonicalize().ok());
    if let Some(root) = exe
        .as_deref()
        .and_then(|e| e.ancestors().skip(1).find(|d| is_root(d)))
    {
        return Some(root.to_path_buf());
    }
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    is_root(&built).then_some(built)
}

/// A path given by `option`, which must exist, or by default `relative` in the
/// checkout ([`checkout_root`]), so that the bundled models and data are found
/// from any working directory.
pub fn bundled_path(
    given: Option<&Path>,
    option: &'static str,
    relative: &str,
) -> Result<PathBuf, CliError> {
    match given {
        Some(p) if p.exists() => Ok(p.to_path_buf()),
        Some(p) => Err(option_error(
            option,
            format!("{}: no such file or folder", p.display()),
        )),
        None => {
            let root = checkout_root().ok_or_else(|| CliError::Locate {
                path: relative.to_string(),
                message: format!(
                    "cannot find the pendula checkout that holds it (the executable is outside one); pass {option}"
                ),
            })?;
            let p = root.join(relative);
            if p.exists() {
                Ok(p)
            } else {
                Err(CliError::Locate {
                    path: p.display().to_string(),
                    message: format!("not found in the checkout; pass {option}"),
                })
            }
        }
    }
}

/// The `.toml` files of a directory (not recursive), sorted by name.
pub fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// `pendula export`: the Rust module or the LaTeX document of a model.
pub fn run_export(
    model: &Path,
    variant: Option<&str>,
    order: Option<i64>,
    to: &str,
    out: Option<&Path>,
) -> Result<(), CliError> {
    if let Some(o) = order {
        check_order(o)?;
    }
    let m = Model::load(model).map_err(DeriveError::from)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, order.unwrap_or(crate::export::BUNDLED_ORDER))?;
    let sol = crate::perturbation::solve(&d.series, &d.quasilinear);
    let sol = sol.as_ref().map_err(|e| e.to_string());
    let doc = match to {
        "rust" => {
            let truncate = order.or(crate::evaluate::variant_truncation(&d));
            crate::export::rust_module(&d, truncate, sol)?
        }
        _ => crate::export::latex_document(&d, sol),
    };
    emit(&doc, out)
}

/// `pendula generate`: rewrite the generated modules of the bundled models.
pub fn run_generate(derivations: Option<&Path>, out: Option<&Path>) -> Result<(), CliError> {
    let derivations = bundled_path(derivations, "--derivations", "derivations")?;
    let out = match out {
        Some(o) => o.to_path_buf(),
        None => bundled_path(None, "--out", "src/generated")?,
    };
    for (name, text) in crate::export::bundled(&derivations)? {
        write_atomic(&out.join(&name), &text)?;
        eprintln!("pendula: wrote {}", out.join(&name).display());
    }
    Ok(())
}

/// The closed-form series at τ = 0 as an initial state (warning near a
/// resonance, an error at one), or `None` where the hierarchy does not solve.
fn series_initial_state(
    model: &Path,
    d: &crate::derive::Derivation,
    params: &std::collections::HashMap<String, f64>,
) -> Result<Option<Vec<f64>>, CliError> {
    let Ok(sol) = crate::perturbation::solve(&d.series, &d.quasilinear) else {
        return Ok(None);
    };
    let fail = |source| CliError::Perturbation {
        file: model.display().to_string(),
        source: Box::new(source),
    };
    for w in sol.check_parameters(params).map_err(fail)? {
        eprintln!("pendula: warning: {w}");
    }
    let y = sol
        .state_at(0.0, params)
        .map_err(|message| CliError::Numeric {
            context: format!("{}: the series at {} = 0", model.display(), sol.time),
            message,
        })?;
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(CliError::Numeric {
            context: format!("{}: the series at {} = 0", model.display(), sol.time),
            message: format!("state component {i} is {}", y[i]),
        });
    }
    Ok(Some(y))
}

/// `--initial a,b,…`: one finite number per state variable.
fn parse_initial(s: &str, state: &[String]) -> Result<Vec<f64>, CliError> {
    let v = s
        .split(',')
        .map(|x| {
            let x = x.trim();
            match x.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(option_error("--initial", format!("'{x}' is not finite"))),
                Err(_) => Err(option_error("--initial", format!("'{x}' is not a number"))),
            }
        })
        .collect::<Result<Vec<f64>, CliError>>()?;
    if v.len() != state.len() {
        return Err(option_error(
            "--initial",
            format!(
                "needs {} values ({}), got {}",
                state.len(),
                state.join(", "),
                v.len()
            ),
        ));
    }
    Ok(v)
}

/// Options of `pendula simulate`.
#[derive(Clone, Debug)]
pub struct SimulateOptions<'a> {
    /// Integrator.
    pub method: crate::study::Method,
    /// End time.
    pub t_end: f64,
    /// Output intervals.
    pub samples: usize,
    /// Initial state as `a,b,...`.
    pub initial: Option<&'a str>,
}

/// `pendula simulate`: integrate the scaled exact equations (or the variant's
/// truncated series) and write `time,state...` as CSV.
pub fn run_simulate(
    model: &Path,
    variant: Option<&str>,
    set: &str,
    opts: SimulateOptions<'_>,
    out: Option<&Path>,
) -> Result<(), CliError> {
    let m = Model::load(model).map_err(DeriveError::from)?;
    let variant = variant_of(&m, variant)?;
    let d = derive(&m, &variant, crate::export::BUNDLED_ORDER)?;
    let truncate = crate::evaluate::variant_truncation(&d);
    let f = crate::evaluate::first_order(&d, truncate);
    let params = parameter_values(set, &f.params, &d.scaled.large_parameter, true)?;
    if !(opts.t_end.is_finite() && opts.t_end > 0.0) {
        return Err(option_error(
            "--t-end",
            format!("must be a positive number, got {}", opts.t_end),
        ));
    }
    if opts.samples == 0 {
        return Err(option_error("--samples", "must be at least 1"));
    }
    match opts.method {
        crate::study::Method::Rk4 {
            steps_per_period: 0,
        } => {
            return Err(option_error("--steps", "must be at least 1"));
        }
        crate::study::Method::Dop853 { rtol } if !(rtol > 0.0 && rtol < 1.0) => {
            return Err(option_error(
                "--rtol",
                format!("must lie strictly between 0 and 1, got {rtol}"),
            ));
        }
        _ => {}
    }
    let y0: Vec<f64> = match opts.initial {
        Some(s) => parse_initial(s, &f.state)?,
        None => {
            series_initial_state(model, &d, &params)?.unwrap_or_else(|| vec![0.0; f.state.len()])
        }
    };
    let numeric = |message: String| CliError::Numeric {
        context: format!("{} at {set}", model.display()),
        message,
    };
    let mut sys = crate::system::system_for(&d, truncate, &params).map_err(numeric)?;
    let rows = crate::study::simulate(sys.as_mut(), &y0, opts.t_end, opts.method, opts.samples)
        .map_err(|e| numeric(e.to_string()))?;
    let mut doc = format!("{},{}\n", f.time, f.state.join(","));
    for (t, y) in rows {
        let ys: Vec<String> = y.iter().map(|v| format!("{v:e}")).collect();
        doc += &format!("{t:e},{}\n", ys.join(","));
    }
    emit(&doc, out)
}
