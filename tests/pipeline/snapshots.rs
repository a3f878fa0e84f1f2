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
            let refs = pendula::paper::load_for(&m).unwrap();
            if refs.is_empty() {
                continue;
            }
            let order = pendula::paper::required_order(&refs);
            let all: Vec<_> = m
                .variant_names()
                .iter()
                .map(|v| derive(&m, v, order).unwrap())
                .collect();
            let cmp = pendula::paper::compare_all(&refs, &all).unwrap();
            insta::assert_snapshot!(format!("{}.audit", m.name), pendula::paper::text(&cmp));
        }
    });
}
