//! Equilibria and modes pinned as snapshots: the self-excited oscillator's
//! Hopf point with its first Lyapunov coefficient in closed form, and the
//! undamped upright Ziegler column's linearization under the follower force with the
//! closed-form roots of its even quartic. The independent checks (the
//! continuation's numeric l1, Guckenheimer and Holmes' formula, Ziegler's
//! published loads and the Routh-Hurwitz root) are in tests/cli/hopf.rs and
//! tests/cli/flutter.rs.

use pendula::linear::{ModesRequest, modes};

#[test]
fn hopf_point_and_follower_force_modes_pinned() {
    let self_excited = crate::model("self_excited");
    let found = modes(&self_excited, &ModesRequest::new("exact")).unwrap();
    let column = crate::model("ziegler");
    let upright = ModesRequest {
        at: vec![("phi1".into(), "0".into()), ("phi2".into(), "0".into())],
        values: vec![("c".into(), 0.0)],
        ..ModesRequest::new("exact")
    };
    let flutter = modes(&column, &upright).unwrap();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        insta::assert_snapshot!(
            "self_excited.exact.modes.text",
            pendula::report::modes::text("pendula modes derivations/self_excited.toml", &found)
        );
        insta::assert_snapshot!(
            "ziegler.exact.modes.text",
            pendula::report::modes::text(
                "pendula modes derivations/ziegler.toml --at phi1=0,phi2=0 --set c=0",
                &flutter
            )
        );
    });
}
