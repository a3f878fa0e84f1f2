//! The slow flow near a resonance pinned as a snapshot (the independent
//! checks, against the continuation's folds, the textbook's response
//! relation and Lindstedt's backbone, are in tests/cli/resonance.rs), and the
//! detuning's declaration read as documented.

use pendula::derive::derive;
use pendula::solve::scales::{Detuning, slow_flow};

#[test]
fn weak_duffing_slow_flow_pinned() {
    let m = crate::model("damped_duffing");
    let d = derive(&m, "weak", 2).unwrap();
    let det = Detuning::parse(
        "Omega = 1 + sigma/mu^2",
        &d.scaled.parameters,
        &d.scaled.large_parameter,
    )
    .unwrap();
    assert_eq!((det.order, det.detuning.as_str()), (2, "sigma"));
    let s = slow_flow(&d.series, &d.quasilinear, &det).unwrap();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::assert_snapshot!(
            "damped_duffing.weak.slow_flow.text",
            pendula::report::slow::text(&s, &m.name, "weak", "tau", "mu")
        );
    });
}

#[test]
fn detunings_that_are_not_declarations_are_refused() {
    let params: Vec<String> = ["Omega", "delta", "mu"].map(String::from).into();
    for (text, why) in [
        ("Omega = 1 + sigma*mu^-2", ""),
        ("Omega 1 + sigma", "is not NAME = VALUE"),
        ("nu = 1 + sigma*mu^-2", "is not a parameter"),
        ("Omega = 1 + sigma*mu^2", "with K >= 1"),
        ("Omega = delta + sigma*mu^-2", "one new name"),
        ("Omega = 1 + sigma*tau*mu^-2", "one new name"),
        ("Omega = 1 + sigma*mu^-2 + sigma^2*mu^-4", "not 1 + sigma"),
    ] {
        match Detuning::parse(text, &params, "mu") {
            Ok(_) => assert!(why.is_empty(), "{text} accepted"),
            Err(e) => assert!(!why.is_empty() && e.contains(why), "{text}: {e}"),
        }
    }
}
