//! Evaluators, generated modules and exported Rust against direct substitution.

use super::{model, models};
use pendula::compile::evaluate::{
    Backend, Evaluator, Formulas, first_order, jacobian, solution, tree_walk,
};
use pendula::derive::derive;
use pendula::derive::euler_lagrange::sample_point;
use pendula::export::{BUNDLED_ORDER, bundled, rust_module};
use pendula::solve::solve;
use pendula::symbolic::magnitude;
use std::collections::HashMap;
use std::path::PathBuf;

/// A random point: (t, state, params) and the environment of all inputs.
fn point(f: &Formulas, seed: u64) -> (f64, Vec<f64>, Vec<f64>, HashMap<String, f64>) {
    let env = sample_point(f.inputs(), &f.params, seed);
    let t = 6.0 * env[&f.time];
    let mut env = env;
    env.insert(f.time.clone(), t);
    let state = f.state.iter().map(|s| env[s]).collect();
    let params = f.params.iter().map(|s| env[s]).collect();
    (t, state, params, env)
}

/// |got − want| within `rtol` of the expression's magnitude at the point (plus
/// 10⁻⁶ of the largest magnitude of the vector: an entry that is exactly zero,
/// computed through a linear solve, is zero only to rounding).
fn close(f: &Formulas, got: &[f64], env: &HashMap<String, f64>, rtol: f64, what: &str) {
    let t = env[&f.time];
    let state: Vec<f64> = f.state.iter().map(|s| env[s]).collect();
    let params: Vec<f64> = f.params.iter().map(|s| env[s]).collect();
    let want = tree_walk(f, t, &state, &params);
    let mags: Vec<f64> = f.exprs.iter().map(|e| magnitude(e, env).unwrap()).collect();
    let floor = 1e-6 * mags.iter().cloned().fold(0.0, f64::max);
    for i in 0..f.exprs.len() {
        let scale = (mags[i] + floor).max(1e-300);
        assert!(
            (got[i] - want[i]).abs() <= rtol * scale,
            "{what}: output {i}: {} vs {} (scale {scale:e})",
            got[i],
            want[i]
        );
    }
}

#[test]
fn evaluators_match_direct_substitution_for_every_model() {
    let mut checked = 0;
    let mut solutions = 0;
    for m in models() {
        for v in m.variant_names() {
            let d = derive(&m, &v, BUNDLED_ORDER).unwrap();
            let rhs = first_order(&d, d.rhs_truncation());
            let mut sets = vec![rhs.clone(), jacobian(&rhs)];
            // the solution `pendula solve` gives (a Hill operator through the
            // model's [solve] parametric, at the lower order of its tests)
            let low = derive(&m, &v, crate::test_order(&m)).unwrap();
            let d_sol = if m.parametric.is_some() { &low } else { &d };
            if let Some(sol) = crate::solution_of(d_sol) {
                sets.push(solution(&sol, &rhs.params));
                solutions += 1;
            }
            for f in &sets {
                for backend in [Backend::Interpreted, Backend::Jit] {
                    let mut ev = Evaluator::new(f, &HashMap::new(), backend).unwrap();
                    let mut out = vec![0.0; ev.outputs()];
                    for seed in 0..4 {
                        let (t, state, params, env) = point(f, seed);
                        ev.call(t, &state, &params, &mut out);
                        close(f, &out, &env, 1e-11, &format!("{} {v} {backend:?}", m.name));
                        checked += 1;
                    }
                }
            }
        }
    }
    // and a Hill operator by harmonic balance (numeric coefficients)
    let (d, sol) = crate::model2_by_harmonic_balance(1);
    let f = solution(&sol, &d.scaled.parameters);
    for backend in [Backend::Interpreted, Backend::Jit] {
        let mut ev = Evaluator::new(&f, &HashMap::new(), backend).unwrap();
        let mut out = vec![0.0; ev.outputs()];
        for seed in 0..4 {
            let (t, state, params, env) = point(&f, seed);
            ev.call(t, &state, &params, &mut out);
            close(
                &f,
                &out,
                &env,
                1e-11,
                &format!("model 2 harmonic balance {backend:?}"),
            );
            checked += 1;
        }
    }
    assert_eq!(solutions, 18, "every solution pendula solve gives");
    assert!(checked > 100, "{checked}");
}

#[test]
fn fixed_parameters_are_folded_in_exactly() {
    let m = model("elliptic_pendulum");
    let d = derive(&m, "exact", 3).unwrap();
    let f = first_order(&d, None);
    let fixed: HashMap<String, f64> = [("nu".to_string(), 0.8)].into_iter().collect();
    let mut folded = Evaluator::new(&f, &fixed, Backend::Jit).unwrap();
    assert_eq!(folded.params, ["Omega", "mu"]);
    let mut full = Evaluator::new(&f, &HashMap::new(), Backend::Interpreted).unwrap();
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    folded.call(1.3, &[0.2, -0.1], &[0.6, 5.0], &mut a);
    full.call(1.3, &[0.2, -0.1], &[0.6, 0.8, 5.0], &mut b);
    assert!(
        (a[1] - b[1]).abs() < 1e-14 * b[1].abs().max(1.0),
        "{a:?} {b:?}"
    );
    // a value for something that is not a parameter is an error naming it
    let bad: HashMap<String, f64> = [("nope".to_string(), 1.0)].into_iter().collect();
    let e = Evaluator::new(&f, &bad, Backend::Jit).err().unwrap();
    assert!(e.to_string().contains("'nope' is not a parameter"), "{e}");
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn generated_modules_are_current() {
    let files = bundled(&root().join("derivations")).unwrap();
    let dir = root().join("src/generated");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    let mut want: Vec<String> = files.iter().map(|f| f.0.clone()).collect();
    want.sort();
    assert_eq!(
        names, want,
        "src/generated has other files than `pendula generate` writes"
    );
    for (name, text) in files {
        let on_disk = std::fs::read_to_string(dir.join(&name)).unwrap();
        assert!(
            on_disk == text,
            "src/generated/{name} is stale: run `cargo run --release -- generate`"
        );
    }
}

#[test]
fn generated_modules_match_the_evaluators() {
    for m in models() {
        for v in m.variant_names() {
            let c = pendula::compile::native::find(&m, &v)
                .unwrap_or_else(|| panic!("no current generated module for {} {v}", m.name));
            let d = derive(&m, &v, BUNDLED_ORDER).unwrap();
            let f = first_order(&d, d.rhs_truncation());
            assert_eq!(c.state, f.state.as_slice());
            assert_eq!(c.params, f.params.as_slice());
            let j = jacobian(&f);
            let sol = solve(&d.series, &d.quasilinear).ok();
            assert_eq!(c.solution.is_some(), sol.is_some());
            for seed in 10..14 {
                let (t, state, params, env) = point(&f, seed);
                let mut out = vec![0.0; f.exprs.len()];
                (c.rhs)(t, &state, &params, &mut out);
                close(&f, &out, &env, 1e-12, &format!("{} {v} rhs", m.name));
                let mut jo = vec![0.0; j.exprs.len()];
                (c.jacobian)(t, &state, &params, &mut jo);
                close(&j, &jo, &env, 1e-12, &format!("{} {v} jacobian", m.name));
                if let (Some(s), Some((order, g))) = (&sol, c.solution) {
                    assert_eq!(order, s.order);
                    let sf = solution(s, &f.params);
                    let mut so = vec![0.0; sf.exprs.len()];
                    g(t, &params, &mut so);
                    close(&sf, &so, &env, 1e-12, &format!("{} {v} solution", m.name));
                }
            }
        }
    }
}

/// The portable form (formulas as text, compiled to tapes without
/// Symbolica), written to JSON and read back, against direct substitution
/// for every bundled model and variant: right-hand side, Jacobian and the
/// closed-form solution, by the same route as the generated modules (the
/// mass-matrix form solved numerically for coupled systems).
#[test]
fn portable_form_matches_direct_substitution_for_every_model() {
    use pendula::System;
    use pendula::compile::portable::PortableModel;
    let mut checked = 0;
    for m in models() {
        for v in m.variant_names() {
            let d = derive(&m, &v, BUNDLED_ORDER).unwrap();
            let sol = solve(&d.series, &d.quasilinear).ok();
            let portable = PortableModel::new(&d, d.rhs_truncation(), sol.as_ref());
            let text = serde_json::to_string(&portable).unwrap();
            let back: PortableModel = serde_json::from_str(&text).unwrap();
            assert_eq!(back, portable);
            let compiled = back.compile().unwrap();
            assert_eq!(compiled.has_solution(), sol.is_some());
            let f = first_order(&d, d.rhs_truncation());
            let j = jacobian(&f);
            for seed in 20..24 {
                let (t, state, params, env) = point(&f, seed);
                let mut sys = compiled.system(&params);
                let mut out = vec![0.0; f.exprs.len()];
                sys.rhs(t, &state, &mut out);
                close(
                    &f,
                    &out,
                    &env,
                    1e-11,
                    &format!("{} {v} portable rhs", m.name),
                );
                let mut jo = vec![0.0; j.exprs.len()];
                sys.jacobian(t, &state, &mut jo);
                close(
                    &j,
                    &jo,
                    &env,
                    1e-11,
                    &format!("{} {v} portable jacobian", m.name),
                );
                if let Some(s) = &sol {
                    let sf = solution(s, &f.params);
                    let got = compiled.solution(t, &params).unwrap();
                    close(
                        &sf,
                        &got,
                        &env,
                        1e-11,
                        &format!("{} {v} portable solution", m.name),
                    );
                }
                checked += 1;
            }
        }
    }
    let variants: usize = models().iter().map(|m| m.variant_names().len()).sum();
    assert!(variants >= 16, "{variants} bundled variants");
    assert_eq!(checked, 4 * variants, "every bundled variant");
}

/// The native route (each tape compiled to machine code by Cranelift)
/// against the interpreter of the same tapes, bit for bit: right-hand side,
/// Jacobian and solution of every bundled variant, at points of the state
/// space and far outside it (where rounding differences would show first).
#[test]
fn the_machine_code_of_every_model_is_the_interpreter_bit_for_bit() {
    use pendula::System;
    use pendula::compile::portable::PortableModel;
    let same = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
    };
    let mut checked = 0;
    for m in models() {
        for v in m.variant_names() {
            let d = derive(&m, &v, BUNDLED_ORDER).unwrap();
            let sol = solve(&d.series, &d.quasilinear).ok();
            let native = PortableModel::new(&d, d.rhs_truncation(), sol.as_ref())
                .compile()
                .unwrap();
            if cfg!(any(target_arch = "x86_64", target_arch = "aarch64")) {
                assert!(native.is_native(), "{} {v}: no machine code", m.name);
            }
            let interpreted = native.interpreted();
            assert!(!interpreted.is_native());
            let f = first_order(&d, d.rhs_truncation());
            let j = jacobian(&f);
            for seed in 0..40 {
                let (t, mut state, params, _) = point(&f, seed);
                if seed % 2 == 1 {
                    state.iter_mut().for_each(|y| *y *= 1e3);
                }
                let (mut a, mut b) = (native.system(&params), interpreted.system(&params));
                let (mut ra, mut rb) = (vec![0.0; f.exprs.len()], vec![1.0; f.exprs.len()]);
                a.rhs(t, &state, &mut ra);
                b.rhs(t, &state, &mut rb);
                assert!(same(&ra, &rb), "{} {v} rhs: {ra:?} vs {rb:?}", m.name);
                let (mut ja, mut jb) = (vec![0.0; j.exprs.len()], vec![1.0; j.exprs.len()]);
                a.jacobian(t, &state, &mut ja);
                b.jacobian(t, &state, &mut jb);
                assert!(same(&ja, &jb), "{} {v} jacobian", m.name);
                assert!(ra.iter().chain(&ja).any(|x| *x != 0.0));
                let (sa, sb) = (
                    native.solution(t, &params),
                    interpreted.solution(t, &params),
                );
                assert_eq!(sa.is_some(), sol.is_some());
                if let (Some(sa), Some(sb)) = (sa, sb) {
                    assert!(same(&sa, &sb), "{} {v} solution", m.name);
                }
                checked += 1;
            }
        }
    }
    let variants: usize = models().iter().map(|m| m.variant_names().len()).sum();
    assert_eq!(checked, 40 * variants, "every bundled variant");
}

#[test]
fn exported_module_compiles_alone_with_rustc_and_matches_the_jit() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, variant) in [
        ("elliptic_pendulum", "exact"),
        ("spring_body_ellipse", "exact"),
    ] {
        let m = model(name);
        let d = derive(&m, variant, 3).unwrap();
        let sol = solve(&d.series, &d.quasilinear);
        let src = rust_module(&d, None, sol.as_ref()).unwrap();
        let dir = tmp.path().join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("model.rs"), &src).unwrap();
        let bin = crate::compiled::compile(
            &dir,
            "mod model;\nfn main() {\n    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();\n    let n = model::STATE.len();\n    let mut d = vec![0.0; n];\n    model::rhs(a[0], &a[1..1 + n], &a[1 + n..], &mut d);\n    let s: Vec<String> = d.iter().map(|x| format!(\"{x:e}\")).collect();\n    println!(\"{}\", s.join(\" \"));\n}\n",
        );
        let f = first_order(&d, None);
        let mut jit = Evaluator::new(&f, &HashMap::new(), Backend::Jit).unwrap();
        for seed in 0..3 {
            let (t, state, params, _) = point(&f, seed);
            let args: Vec<String> = std::iter::once(t)
                .chain(state.iter().copied())
                .chain(params.iter().copied())
                .map(|x| format!("{x:e}"))
                .collect();
            // a crashing or silent binary fails here, not by zipping over nothing
            let got = crate::compiled::run_values(&bin, &args, f.exprs.len());
            let mut want = vec![0.0; f.exprs.len()];
            jit.call(t, &state, &params, &mut want);
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                    "{name}: {got:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn latex_document_compiles_with_pdflatex() {
    let m = model("elliptic_pendulum");
    let d = derive(&m, "exact", 3).unwrap();
    let sol = solve(&d.series, &d.quasilinear);
    let doc = pendula::export::latex_document(&d, sol.as_ref());
    assert!(doc.contains("\\usepackage{amsmath}") && doc.contains("\\Omega"));
    assert!(doc.contains("\\varphi") || doc.contains("\\phi"));
    // pdflatex is a test requirement (.ci/run installs texlive-latex-base):
    // without it this test fails rather than passing unseen
    let v = std::process::Command::new("pdflatex")
        .arg("--version")
        .output();
    assert!(
        v.is_ok_and(|o| o.status.success()),
        "pdflatex is needed by this test: apt-get install texlive-latex-base"
    );
    // every bundled model and variant (a coordinate with a subscript of its
    // own, x1, once gave x_{1}_{0}: a double subscript TeX refuses): the
    // standalone document, and the derivation's and the solution's fragments
    // in a default article (345 pt of text, narrower than the document's 16 cm)
    let worst = crate::compiled::widest_overfull;
    let (mut compiled, mut overfull) = (0, Vec::<String>::new());
    for m in crate::models() {
        let name = m.name.clone();
        let variants: Vec<String> = std::iter::once(m.default_variant.clone())
            .chain(m.variants.keys().cloned())
            .collect();
        for variant in variants {
            let order = match (m.scaling.physical, m.coordinates.len()) {
                (true, _) => 0,
                (false, n) if n > 2 => 2,
                _ => 3,
            };
            let d = derive(&m, &variant, order).unwrap();
            let sol = solve(&d.series, &d.quasilinear);
            let doc = pendula::export::latex_document(&d, sol.as_ref());
            let tmp = tempfile::tempdir().unwrap();
            std::fs::write(tmp.path().join("doc.tex"), doc).unwrap();
            let o = std::process::Command::new("pdflatex")
                .args(["-interaction=nonstopmode", "-halt-on-error", "doc.tex"])
                .current_dir(tmp.path())
                .output()
                .unwrap();
            let log = String::from_utf8_lossy(&o.stdout);
            assert!(
                o.status.success() && tmp.path().join("doc.pdf").exists(),
                "{name}/{variant}: pdflatex failed: {log}"
            );
            let mut results = vec![(format!("{name}/{variant}"), worst(&log))];
            let mut fragments = vec![("derivation", pendula::report::latex(&d))];
            if let Ok(sol) = &sol {
                fragments.push((
                    "solution",
                    pendula::report::solution::latex(sol, &name, &variant),
                ));
            }
            // model 2's Hill operator as a series in b (what reproduce writes)
            if let Some(p) = pendula::SolveOptions::of_model(&m).parametric
                && sol.is_err()
                && variant == m.default_variant
            {
                let d1 = derive(&m, &variant, 1).unwrap();
                let options = pendula::SolveOptions {
                    parametric: Some(p),
                    ..Default::default()
                };
                let sol = pendula::solve_with(&d1.series, &d1.quasilinear, &options).unwrap();
                fragments.push((
                    "parametric solution",
                    pendula::report::solution::latex(&sol, &name, &variant),
                ));
            }
            for (what, body) in fragments {
                let tmp = tempfile::tempdir().unwrap();
                let log = crate::compiled::pdflatex(tmp.path(), &body);
                results.push((format!("{name}/{variant} {what}"), worst(&log)));
            }
            for (label, w) in results {
                compiled += 1;
                if w > 10.0 {
                    overfull.push(format!("{label}: {w} pt"));
                }
            }
        }
    }
    // 21 model variants: 21 documents, 21 derivations, 12 solutions, model 2's
    assert!(compiled >= 55, "{compiled} documents");
    assert!(
        overfull.is_empty(),
        "documents running more than 10 pt past the margin: {overfull:?}"
    );
}

#[test]
fn hand_written_equations_agree_with_the_generated_modules() {
    use super::hand_written::{model1_exact_rhs, model1_paper_rhs, model2_exact_rhs};
    use pendula::generated::{
        elliptic_pendulum_exact, elliptic_pendulum_paper, spring_body_ellipse_exact,
    };
    type F = fn(f64, &[f64], &[f64], &mut [f64]);
    let cases: [(&str, F, F, &[f64]); 3] = [
        (
            "model 1 paper",
            model1_paper_rhs,
            elliptic_pendulum_paper::rhs,
            &[0.7, 0.9, 5.0],
        ),
        (
            "model 1 exact",
            model1_exact_rhs,
            elliptic_pendulum_exact::rhs,
            &[0.7, 0.9, 5.0],
        ),
        (
            "model 2 exact",
            model2_exact_rhs,
            spring_body_ellipse_exact::rhs,
            &[0.3, 0.5, 1.1, 2.0, 1.7, 0.4, 1.3, 6.0],
        ),
    ];
    for (what, hand, generated, params) in cases {
        let n = if what.starts_with("model 2") { 6 } else { 2 };
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let y: Vec<f64> = (0..n)
                .map(|i| ((k * 7 + i * 3) as f64).sin() * 0.8)
                .collect();
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            hand(t, &y, params, &mut a);
            generated(t, &y, params, &mut b);
            for i in 0..n {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-12 * (1.0 + b[i].abs()),
                    "{what}: component {i} at t = {t}: hand {} vs generated {}",
                    a[i],
                    b[i]
                );
            }
        }
    }
}

/// A generated module whose model file has changed is never used: the
/// registry finds none for the edited text, and the system falls back to
/// Symbolica's JIT with the same values.
#[test]
fn a_stale_generated_module_is_not_used_and_the_jit_takes_over() {
    use pendula::compile::native::find;
    use pendula::compile::system::system_for;
    let current = model("elliptic_pendulum");
    let mut edited = current.clone();
    edited
        .source
        .push_str("\n# an edit after `pendula generate`\n");
    assert!(find(&current, "exact").is_some());
    assert!(find(&edited, "exact").is_none());
    let params: HashMap<String, f64> = [("Omega", 2.5), ("nu", 0.8), ("mu", 5.0)]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    let (d, e) = (
        derive(&current, "exact", 0).unwrap(),
        derive(&edited, "exact", 0).unwrap(),
    );
    let (mut native, mut jit) = (
        system_for(&d, None, &params).unwrap(),
        system_for(&e, None, &params).unwrap(),
    );
    let y = [0.3, -0.2];
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    native.rhs(0.7, &y, &mut a);
    jit.rhs(0.7, &y, &mut b);
    for i in 0..2 {
        assert!(
            (a[i] - b[i]).abs() < 1e-12 * (1.0 + a[i].abs()),
            "{a:?} {b:?}"
        );
    }
}
