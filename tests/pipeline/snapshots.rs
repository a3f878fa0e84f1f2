//! Snapshots of every bundled model's derivation (text, LaTeX, JSON), pinned
//! at a fixed order. The independent checks are in `euler_lagrange.rs` and
//! `series.rs`.

use pendula::derive::derive;
use pendula::report::{Format, render};

#[test]
fn derivations_of_every_bundled_model() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for m in crate::models() {
            let order = crate::test_order(&m);
            for v in m.variant_names() {
                let d = derive(&m, &v, order).unwrap();
                for (ext, f) in [
                    ("text", Format::Text),
                    ("latex", Format::Latex),
                    ("json", Format::Json),
                ] {
                    insta::assert_snapshot!(format!("{}.{v}.{ext}", m.name), render(&d, f));
                }
            }
        }
    });
}

#[test]
fn audits_against_the_paper() {
    // pinned here; the findings are checked independently in series.rs
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for m in crate::models() {
            let refs = pendula::paper::equations::load_for(&m).unwrap();
            if refs.is_empty() {
                continue;
            }
            let order = pendula::paper::equations::required_order(&refs);
            let all = pendula::derive::derive_all(&m, order).unwrap();
            let cmp = pendula::paper::equations::compare_all(&refs, &all).unwrap();
            insta::assert_snapshot!(
                format!("{}.audit", m.name),
                pendula::paper::equations::text(&cmp)
            );
        }
    });
}

#[test]
fn periodic_solutions_of_model_1() {
    // pinned here; the residual certificate is in perturbation.rs
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    let m = crate::model("elliptic_pendulum");
    settings.bind(|| {
        // the paper variant's equation is cut at mu^-3: its solution is pinned
        // through that order only (`solve` refuses to go further)
        for (variant, orders) in [("exact", &[3, 5][..]), ("paper", &[3][..])] {
            for &order in orders {
                let d = derive(&m, variant, order).unwrap();
                let sol = pendula::solve::solve(&d.series, &d.quasilinear).unwrap();
                insta::assert_snapshot!(
                    format!("elliptic_pendulum.{variant}.solution{order}.text"),
                    pendula::report::solution::text(&sol, &m.name, variant)
                );
                insta::assert_snapshot!(
                    format!("elliptic_pendulum.{variant}.solution{order}.json"),
                    serde_json::to_string_pretty(&pendula::report::solution::json(
                        &sol, &m.name, variant
                    ))
                    .unwrap()
                );
            }
        }
    });
}

#[test]
fn periodic_solution_of_model_2() {
    // pinned here; the residual certificate and the shooting comparison are
    // in perturbation.rs (model2_is_solved_block_by_block_...)
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    let m = crate::model("spring_body_ellipse");
    settings.bind(|| {
        let d = derive(&m, "exact", 2).unwrap();
        let options = pendula::solve::SolveOptions {
            parametric: Some(("b".into(), 2)),
            ..Default::default()
        };
        let sol = pendula::solve::solve_below_top(&d.series, &d.quasilinear, &options).unwrap();
        insta::assert_snapshot!(
            "spring_body_ellipse.exact.solution1_b2.text",
            pendula::report::solution::text(&sol, &m.name, "exact")
        );
    });
}

#[test]
fn periodic_solutions_of_the_damped_models() {
    // pinned here; the independent checks are in damping.rs: the textbook
    // linear response (pendulum) and the periodic orbit by shooting (Duffing)
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for name in ["damped_driven_pendulum", "damped_duffing"] {
            let m = crate::model(name);
            let d = derive(&m, "exact", 2).unwrap();
            let sol = pendula::solve::solve(&d.series, &d.quasilinear).unwrap();
            insta::assert_snapshot!(
                format!("{name}.exact.solution2.text"),
                pendula::report::solution::text(&sol, &m.name, "exact")
            );
        }
    });
}

#[test]
fn exports_of_every_bundled_model() {
    // pinned here; the values are checked against direct substitution, the JIT,
    // rustc-compiled code and hand-written equations in evaluate.rs
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for m in crate::models() {
            for v in m.variant_names() {
                let d = derive(&m, &v, pendula::export::BUNDLED_ORDER).unwrap();
                let sol = pendula::solve::solve(&d.series, &d.quasilinear);
                let sol = sol.as_ref();
                insta::assert_snapshot!(
                    format!("{}.{v}.export.rs", m.name),
                    pendula::export::rust_module(&d, d.rhs_truncation(), sol).unwrap()
                );
                insta::assert_snapshot!(
                    format!("{}.{v}.export.tex", m.name),
                    pendula::export::latex_document(&d, sol)
                );
            }
        }
    });
}
