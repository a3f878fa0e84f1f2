//! `pendula continue --equilibria`: branches of equilibria against closed
//! forms evaluated in the test: the bead on a rotating hoop (the pitchfork
//! at omega^2 = g/r, the tilted equilibria cos(theta) = g/(r omega^2) and
//! their frequency omega sin(theta), the eigenvalues +-sqrt(omega^2 - g/r)
//! at the bottom), the self-excited oscillator's Hopf point at mu = 0 with
//! the first Lyapunov coefficient of Guckenheimer and Holmes' planar formula,
//! (a b - 1)/4, and the van der Pol oscillator's degenerate Hopf point (its
//! equations are linear at eps = 0). Bad input: one line, exit 2.

use super::{expect_error, json_document};

fn eigenvalues(p: &serde_json::Value) -> Vec<(f64, f64)> {
    p["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| (z["re"].as_f64().unwrap(), z["im"].as_f64().unwrap()))
        .collect()
}

fn tagged<'a>(branch: &'a serde_json::Value, tag: &str) -> Vec<&'a serde_json::Value> {
    let points = branch["points"].as_array().unwrap();
    points.iter().filter(|p| p["tag"] == tag).collect()
}

#[test]
fn the_bead_on_a_hoop_branches_at_omega_squared_g_over_r_onto_cos_theta_g_over_r_omega_squared() {
    // g/r = 4: the pitchfork at omega = 2 (not at 1, as unit values would have it)
    let (g, r) = (2.0_f64, 0.5_f64);
    let doc = json_document(&[
        "continue",
        "derivations/bead_on_hoop.toml",
        "--equilibria",
        "--vary",
        "omega=1:3",
        "--set",
        "m=1.5,g=2,r=0.5",
        "--switch",
        "BP",
    ]);
    assert_eq!(doc["complete"], true, "{}", doc["reason"]);
    let (bottom, tilted) = (&doc["branches"][0], &doc["branches"][1]);
    let bp = tagged(bottom, "BP");
    assert_eq!(bp.len(), 1, "one branch point on the bottom branch");
    let at = bp[0]["value"].as_f64().unwrap();
    assert!((at - (g / r).sqrt()).abs() < 1e-8, "BP at omega = {at}");
    for p in bottom["points"].as_array().unwrap() {
        let w = p["value"].as_f64().unwrap();
        assert!(p["coordinates"][0].as_f64().unwrap().abs() < 1e-12);
        // theta'' = (omega^2 - g/r) theta: mu = +-sqrt(omega^2 - g/r)
        let s = w * w - g / r;
        let expected = s.abs().sqrt();
        let e = eigenvalues(p);
        let (re, im) = e[0];
        match s > 1e-6 {
            true => assert!(
                (re - expected).abs() < 1e-9 && im.abs() < 1e-12,
                "{w}: {e:?}"
            ),
            // at the branch point itself |s| ~ 1e-14: sqrt(s) ~ 1e-7
            false => assert!(
                re.abs() < 1e-6 && (im.abs() - expected).abs() < 1e-6,
                "{w}: {e:?}"
            ),
        }
        // the branch point is where stability changes: no verdict asserted there
        if p["tag"] != "BP" {
            assert_eq!(p["stable"], s < 0.0, "omega = {w}");
        }
    }
    let points = tilted["points"].as_array().unwrap();
    assert!(points.len() > 10, "{} points", points.len());
    let mut beyond = 0;
    for p in points {
        let w = p["value"].as_f64().unwrap();
        let theta = p["coordinates"][0].as_f64().unwrap();
        assert!(
            (theta.abs().cos() - g / (r * w * w)).abs() < 1e-9,
            "omega = {w}: theta = {theta}"
        );
        // the tilted rest's frequency: omega^2 sin^2(theta)
        let e = eigenvalues(p);
        let f = w * theta.sin().abs();
        assert!(
            (e[0].1.abs() - f).abs() < 1e-7 && e[0].0.abs() < 1e-7,
            "{w}: {e:?}"
        );
        beyond += (w > 2.5) as usize;
    }
    assert!(beyond > 0, "the tilted branch reaches omega = 3");
}

#[test]
fn the_self_excited_oscillator_has_its_hopf_point_at_mu_zero_with_the_planar_lyapunov_coefficient()
{
    for (a, b, criticality) in [
        (1.0, 2.0, "subcritical"),
        (0.5, -1.0, "supercritical"),
        (0.0, 0.0, "supercritical"),
    ] {
        let set = format!("a={a},b={b}");
        let doc = json_document(&[
            "continue",
            "derivations/self_excited.toml",
            "--equilibria",
            "--vary",
            "mu=-0.5:0.7",
            "--set",
            &set,
        ]);
        let branch = &doc["branches"][0];
        let hopf = tagged(branch, "Hopf");
        assert_eq!(hopf.len(), 1, "{set}: one Hopf point");
        let h = hopf[0];
        assert!(
            h["value"].as_f64().unwrap().abs() < 1e-9,
            "{set}: {}",
            h["value"]
        );
        let l1 = h["hopf"]["lyapunov"].as_f64().unwrap();
        assert!((l1 - (a * b - 1.0) / 4.0).abs() < 1e-7, "{set}: l1 = {l1}");
        assert_eq!(h["hopf"]["criticality"], criticality, "{set}");
        assert!((h["hopf"]["frequency"].as_f64().unwrap() - 1.0).abs() < 1e-9);
        // at rest x = 0: mu/2 +- i sqrt(1 - mu^2/4), stable for mu < 0
        for p in branch["points"].as_array().unwrap() {
            let mu = p["value"].as_f64().unwrap();
            let (re, im) = eigenvalues(p)[0];
            assert!((re - mu / 2.0).abs() < 1e-12, "{mu}: {re}");
            assert!(
                (im - (1.0 - mu * mu / 4.0).sqrt()).abs() < 1e-12,
                "{mu}: {im}"
            );
            assert_eq!(p["stable"], mu < 1e-8, "mu = {mu}");
            assert_eq!(p["hopf"].is_null(), p["tag"] != "Hopf");
        }
    }
}

#[test]
fn van_der_pols_hopf_point_at_eps_zero_is_degenerate() {
    let doc = json_document(&[
        "continue",
        "derivations/van_der_pol.toml",
        "--equilibria",
        "--vary",
        "eps=-0.5:0.5",
    ]);
    let hopf = tagged(&doc["branches"][0], "Hopf");
    assert_eq!(hopf.len(), 1);
    assert!(hopf[0]["value"].as_f64().unwrap().abs() < 1e-9);
    // x'' - eps (1 - x^2) x' + x = 0: l1 = -eps/4, zero where the pair crosses
    assert_eq!(hopf[0]["hopf"]["criticality"], "degenerate");
    assert!(hopf[0]["hopf"]["lyapunov"].as_f64().unwrap().abs() < 1e-7);
}

#[test]
fn bad_equilibrium_requests_get_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("eq.json");
    let o = out.to_str().unwrap();
    let push = tmp.path().join("push.toml");
    std::fs::write(
        &push,
        "name = \"push\"\ndescription = \"a constant force\"\ntime = \"t\"\ncoordinates = [\"x\"]\nparameters = [\"c\"]\n\n[[bodies]]\nname = \"mass\"\nmass = \"1\"\nposition = [\"x\"]\n\n[[potentials]]\nkind = \"expression\"\nV = \"c*x\"\n",
    )
    .unwrap();
    let push = push.to_str().unwrap();
    let forced = super::root().join("derivations/damped_driven_pendulum.toml");
    let forced = forced.to_str().unwrap();
    expect_error(
        &[
            "continue",
            forced,
            "--equilibria",
            "--vary",
            "delta=0:1",
            "--out",
            o,
        ],
        &format!(
            "{forced}:30:6: forces[0].Q: the equations depend on the time t through the force on theta: equilibria need a model that does not (its periodic orbits: `pendula continue` without --equilibria)"
        ),
        &out,
    );
    // x'' = -c has no rest: Newton's residual at its end is no claim, the
    // start of the line is
    let args = [
        "continue",
        push,
        "--equilibria",
        "--vary",
        "c=1:2",
        "--out",
        o,
    ];
    let run = super::pendula(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let start = format!(
        "pendula: --initial: {push}: no equilibrium found near the start at c = 1: Newton did not converge in 12 iterations"
    );
    assert!(stderr.starts_with(&start), "{stderr}");
    assert!(!out.exists());
    let model = "derivations/self_excited.toml";
    expect_error(
        &[
            "continue",
            model,
            "--equilibria",
            "--vary",
            "mu=-1:1",
            "--switch",
            "--out",
            o,
        ],
        "--switch: equilibria have no period doubling: --switch BP follows the branch crossing at a branch point",
        &out,
    );
    expect_error(
        &[
            "continue",
            model,
            "--equilibria",
            "--vary",
            "mu=-1:1",
            "--switch",
            "BP",
            "--set",
            "a=0,b=0",
            "--out",
            o,
        ],
        "--switch: no branch point was found on the branch from mu = -1: nothing to switch to",
        &out,
    );
    expect_error(
        &[
            "continue",
            model,
            "--equilibria",
            "--vary",
            "x=-1:1",
            "--out",
            o,
        ],
        "--vary: 'x' is not a parameter of derivations/self_excited.toml (parameters: mu, a, b)",
        &out,
    );
    let bead = [
        "continue",
        "derivations/bead_on_hoop.toml",
        "--equilibria",
        "--vary",
        "omega=0.5:2",
        "--set",
        "m=1,g=1,r=1",
        "--switch",
        "Hopf",
        "--out",
        o,
    ];
    expect_error(
        &bead,
        "--switch: no Hopf point was found on the branch from omega = 0.5: no cycles to follow",
        &out,
    );
    // van der Pol's Hopf point is degenerate: no amplitude to set out with
    let vdp = [
        "continue",
        "derivations/van_der_pol.toml",
        "--equilibria",
        "--vary",
        "eps=-0.5:0.5",
        "--switch",
        "Hopf",
        "--out",
        o,
    ];
    let run = super::pendula(&vdp);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let start = "pendula: --switch: derivations/van_der_pol.toml: the Hopf point at ";
    assert!(stderr.starts_with(start), "{stderr}");
    assert!(stderr.contains(" is degenerate (l1 = "), "{stderr}");
    assert!(!out.exists());
    let orbits = [
        "continue",
        "derivations/van_der_pol.toml",
        "--vary",
        "eps=0.5:1",
        "--switch",
        "Hopf",
        "--out",
        o,
    ];
    expect_error(
        &orbits,
        "--switch: periodic orbits have no Hopf point: --switch Hopf goes with --equilibria",
        &out,
    );
}

#[test]
fn the_cycles_born_at_the_supercritical_hopf_point_are_van_der_pols_scaled_by_the_root_of_mu() {
    // a = b = 0: x = sqrt(mu) X turns the equation into van der Pol's with eps
    // = mu, whose cycle has amplitude 2 (1 + O(eps^2)) and period
    // 2 pi (1 + eps^2/16 + O(eps^4)): max |x| = 2 sqrt(mu) to 0.5 % up to mu = 0.5
    let doc = json_document(&[
        "continue",
        "derivations/self_excited.toml",
        "--equilibria",
        "--vary",
        "mu=-0.5:0.5",
        "--set",
        "a=0,b=0",
        "--switch",
        "Hopf",
    ]);
    let cycles = &doc["cycles"];
    assert_eq!(cycles["complete"], true, "{}", cycles["reason"]);
    assert_eq!(cycles["header"]["family"], "isolated");
    // the cycles' document quotes the command that asks them
    assert_eq!(cycles["header"]["command"], doc["header"]["command"]);
    let command = doc["header"]["command"].as_str().unwrap();
    assert!(
        command.ends_with(" --switch Hopf --equilibria"),
        "{command}"
    );
    let points = cycles["branches"][0]["points"].as_array().unwrap();
    assert!(points.len() > 5);
    let first = points[0]["value"].as_f64().unwrap();
    assert!(
        first > 0.0 && first < 0.01,
        "set out just past the Hopf point: {first}"
    );
    for p in points {
        let mu = p["value"].as_f64().unwrap();
        let amplitude = p["max"][0].as_f64().unwrap();
        let period = p["period"].as_f64().unwrap();
        let expected = 2.0 * mu.sqrt();
        assert!(
            (amplitude - expected).abs() < 5e-3 * expected,
            "{mu}: {amplitude} against {expected}"
        );
        let t = std::f64::consts::TAU * (1.0 + mu * mu / 16.0);
        assert!((period - t).abs() < 2e-3 * t, "{mu}: {period} against {t}");
        assert_eq!(p["stable"], true, "a supercritical cycle is stable: {mu}");
    }
    assert!((points.last().unwrap()["value"].as_f64().unwrap() - 0.5).abs() < 1e-12);
}

#[test]
fn the_cycles_born_at_a_subcritical_hopf_point_are_unstable_and_surround_the_stable_rest() {
    // a = 1, b = 2: l1 = 1/4 > 0, the cycles exist for mu < 0 around the stable
    // rest, of amplitude sqrt(2) |z|, |z|^2 = -alpha/(l1 omega) = -(mu/2)/(1/4)
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cycles.json");
    let args = [
        "continue",
        "derivations/self_excited.toml",
        "--equilibria",
        "--vary",
        "mu=-0.02:0.02",
        "--set",
        "a=1,b=2",
        "--switch",
        "Hopf",
        "--max-points",
        "20",
        "--out",
        out.to_str().unwrap(),
    ];
    let run = super::pendula(&args);
    // the family runs on toward a homoclinic loop: 20 points do not reach -0.02
    assert!(
        matches!(run.status.code(), Some(0 | 4)),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let points = doc["cycles"]["branches"][0]["points"].as_array().unwrap();
    assert!(points.len() >= 10);
    for p in &points[..5] {
        let mu = p["value"].as_f64().unwrap();
        assert!(mu < 0.0, "on the stable side of the rest: {mu}");
        let largest = &p["multipliers"][0];
        assert!(
            largest["re"].as_f64().unwrap() > 1.0,
            "{mu}: unstable, {largest}"
        );
        assert_eq!(p["stable"], false);
        let predicted = 2f64.sqrt() * (-(mu / 2.0) / 0.25).sqrt();
        let amplitude = p["max"][0].as_f64().unwrap();
        assert!(
            (amplitude - predicted).abs() < 0.1 * predicted,
            "{mu}: {amplitude} against {predicted}"
        );
    }
}

#[test]
fn a_coupled_models_hopf_point_is_where_the_routh_hurwitz_determinant_vanishes() {
    // x'' - (mu - x^2) x' + (1 + k) x - k y = 0, y'' + c y' + (w + k) y - k x = 0,
    // a model no generated module knows (the portable form): at rest the
    // characteristic polynomial (s^2 - mu s + K1)(s^2 + c s + K2) - k^2 =
    // s^4 + a3 s^3 + a2 s^2 + a1 s + a0 has a pair on the axis where
    // a3 a2 a1 - a1^2 - a3^2 a0 = 0, at omega^2 = a1/a3
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("pair.toml");
    std::fs::write(
        &model,
        r#"name = "excited_pair"
description = "A self-excited oscillator coupled to a damped one"
time = "t"
coordinates = ["x", "y"]
parameters = ["mu", "c", "k", "w"]

[[bodies]]
name = "first"
mass = "1"
position = ["x"]

[[bodies]]
name = "second"
mass = "1"
position = ["y"]

[[potentials]]
kind = "expression"
V = "x^2/2 + w*y^2/2 + k*(x - y)^2/2"

[dissipation]
R = "c*y_t^2/2"

[[forces]]
coordinate = "x"
Q = "(mu - x^2)*x_t"
"#,
    )
    .unwrap();
    let (c, k, w) = (0.3, 0.5, 2.0);
    let (k1, k2) = (1.0 + k, w + k);
    let coefficients = |mu: f64| {
        let a3 = c - mu;
        let a2 = k1 + k2 - mu * c;
        let a1 = c * k1 - mu * k2;
        let a0 = k1 * k2 - k * k;
        (a3, a2, a1, a0)
    };
    let hurwitz = |mu: f64| {
        let (a3, a2, a1, a0) = coefficients(mu);
        a3 * a2 * a1 - a1 * a1 - a3 * a3 * a0
    };
    // its one root in (-0.5, 1) by bisection
    let (mut lo, mut hi) = (-0.5, 1.0);
    assert!(hurwitz(lo) * hurwitz(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        match hurwitz(lo) * hurwitz(mid) <= 0.0 {
            true => hi = mid,
            false => lo = mid,
        }
    }
    let (a3, _, a1, _) = coefficients(lo);
    let omega = (a1 / a3).sqrt();
    let doc = json_document(&[
        "continue",
        model.to_str().unwrap(),
        "--equilibria",
        "--vary",
        "mu=-0.5:1",
        "--set",
        "c=0.3,k=0.5,w=2",
    ]);
    let branch = &doc["branches"][0];
    let hopf = tagged(branch, "Hopf");
    assert_eq!(hopf.len(), 1);
    let at = hopf[0]["value"].as_f64().unwrap();
    assert!((at - lo).abs() < 1e-8, "Hopf at {at}, Routh-Hurwitz {lo}");
    let frequency = hopf[0]["hopf"]["frequency"].as_f64().unwrap();
    assert!(
        (frequency - omega).abs() < 1e-8,
        "{frequency} against {omega}"
    );
    for p in branch["points"].as_array().unwrap() {
        let mu = p["value"].as_f64().unwrap();
        assert_eq!(eigenvalues(p).len(), 4);
        if (mu - lo).abs() > 1e-6 {
            assert_eq!(p["stable"], mu < lo, "mu = {mu}");
        }
    }
}

#[test]
fn an_equilibrium_where_the_mass_matrix_is_singular_is_named() {
    // a bead at height x^2/2: T = x^2 x_t^2/2, M = x^2 vanishes at the rest x = 0
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("singular.toml");
    std::fs::write(
        &model,
        "name = \"singular\"\ndescription = \"a mass that vanishes at rest\"\ntime = \"t\"\ncoordinates = [\"x\"]\nparameters = [\"c\"]\n\n[[bodies]]\nname = \"bead\"\nmass = \"1\"\nposition = [\"x^2/2\"]\n\n[[potentials]]\nkind = \"expression\"\nV = \"c*x^2/2\"\n",
    )
    .unwrap();
    let m = model.to_str().unwrap();
    let out = tmp.path().join("eq.json");
    expect_error(
        &[
            "continue",
            m,
            "--equilibria",
            "--vary",
            "c=1:2",
            "--out",
            out.to_str().unwrap(),
        ],
        &format!(
            "--initial: {m}: no equilibrium found near the start at c = 1: the equations are not finite at x = 0 (a singular mass matrix there, det M = 0, or a division by zero)"
        ),
        &out,
    );
    expect_error(
        &["modes", m, "--out", out.to_str().unwrap()],
        &format!(
            "{m}: the mass matrix is singular at the equilibrium x = 0 (det M = 0): no linearization there"
        ),
        &out,
    );
}
