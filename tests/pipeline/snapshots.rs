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
