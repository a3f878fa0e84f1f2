//! The documents as a reader follows them: the tutorial's and the front
//! page's commands run and print what they say; every relative link resolves.

use super::*;

#[test]
fn the_tutorial_commands_run_and_print_what_it_says() {
    // the ```sh block of derivations/README.md's step-by-step section, run
    // from the checkout as a user would
    let guide = std::fs::read_to_string(root().join("derivations/README.md")).unwrap();
    let section = guide
        .split("## A model step by step")
        .nth(1)
        .expect("the tutorial section");
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("its commands");
    let commands: Vec<&str> = block
        .lines()
        .filter(|l| l.starts_with("pendula "))
        .collect();
    let verbs: Vec<&str> = commands
        .iter()
        .map(|c| c.split_whitespace().nth(1).unwrap())
        .collect();
    assert_eq!(verbs, ["check", "derive", "solve", "stability", "simulate"]);
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let json = |text: &str| -> serde_json::Value {
        serde_json::from_str(&text[text.find('{').expect("a JSON document")..]).unwrap()
    };
    // the parameters of the tutorial's commands, and the textbook linear response
    let set = "Omega=1.5,delta=0.2,f=1,mu=5";
    let (omega, delta, f, mu) = (1.5f64, 0.2f64, 1.0f64, 5.0f64);
    let den = (omega * omega - 1.0).powi(2) + delta * delta;
    let linear = |tau: f64| f * ((omega * omega - 1.0) * tau.cos() + delta * tau.sin()) / den;
    // the mu^-2 term of the closed form at these values: (kind, coefficient)
    let sol = json(&run(&[
        "solve",
        "derivations/damped_driven_pendulum.toml",
        "--order",
        "2",
        "--set",
        set,
        "--format",
        "json",
    ]));
    let second_order: Vec<(String, f64)> = sol["values"]["solutions"][0]["orders"][2]["harmonics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| {
            (
                h["kind"].as_str().unwrap().to_string(),
                h["value"].as_f64().unwrap(),
            )
        })
        .collect();
    assert!(!second_order.is_empty());
    for c in &commands {
        let args: Vec<&str> = c.split_whitespace().skip(1).collect();
        let out = run(&args);
        match args[0] {
            "check" => {
                // one textbook check and one Euler–Lagrange check, both ok
                let oks = out.lines().filter(|l| l.contains(": ok (worst:")).count();
                assert_eq!(oks, 2, "{out}");
                assert!(out.contains("verdict: all 2 checks pass"), "{out}");
            }
            "derive" => assert!(
                out.contains("R = 1/2*c*theta_t^2") && out.contains("Q[theta] = F*cos(omega*t)"),
                "{out}"
            ),
            "solve" => {
                // the numbers the tutorial quotes, and the textbook's formula
                for needle in ["7.8003120125e-1*cos(tau)", "1.2480499220e-1*sin(tau)"] {
                    assert!(
                        out.contains(needle)
                            && section.contains(
                                &needle
                                    .replace("*cos(tau)", " cos τ")
                                    .replace("*sin(tau)", "")
                            ),
                        "{needle} in {out}"
                    );
                }
                assert!((f * (omega * omega - 1.0) / den - 7.8003120125e-1).abs() < 1e-11);
                assert!((f * delta / den - 1.2480499220e-1).abs() < 1e-11);
                assert!(section.contains(&format!("amplitude {:.5}", f / den.sqrt())));
            }
            "stability" => {
                let j = json(&run(&[args.as_slice(), &["--format", "json"]].concat()));
                assert_eq!(j["stable"], serde_json::Value::Bool(true));
                // Liouville: the trace of the Jacobian is -delta
                let expected = (-std::f64::consts::TAU * delta).exp();
                for key in ["determinant", "liouville"] {
                    let v = j[key].as_f64().unwrap();
                    assert!((v - expected).abs() < 1e-9, "{key} {v} vs {expected}");
                }
                // the orbit against the linear response: off by about the
                // mu^-2 term of the closed form (from `solve --order 2`)
                let second: f64 = second_order
                    .iter()
                    .filter(|(kind, _)| *kind == "cos")
                    .map(|(_, v)| v)
                    .sum::<f64>()
                    / (mu * mu);
                let theta0 = j["initial_state"][0].as_f64().unwrap();
                let gap = theta0 - linear(0.0);
                assert!(
                    gap > 0.5 * second && gap < 1.5 * second,
                    "orbit {theta0} - linear {} = {gap:e}, the mu^-2 term {second:e}",
                    linear(0.0)
                );
                assert!(
                    (gap - second).abs() < 0.1 * gap.abs(),
                    "{gap:e} vs {second:e}"
                );
            }
            "simulate" => {
                // from the series' state the motion stays on the orbit: within
                // twice the mu^-2 term's largest size of the linear response
                let j = json(&run(&[args.as_slice(), &["--format", "json"]].concat()));
                assert_eq!(j["columns"], serde_json::json!(["tau", "Theta", "Theta_t"]));
                let rows = j["rows"].as_array().unwrap();
                assert_eq!(rows.len(), 1001);
                let bound =
                    2.0 * second_order.iter().map(|(_, v)| v.abs()).sum::<f64>() / (mu * mu);
                for r in rows {
                    let tau = r[0].as_f64().unwrap();
                    let theta = r[1].as_f64().unwrap();
                    assert!(
                        (theta - linear(tau)).abs() < bound,
                        "tau = {tau}: {theta} vs {}",
                        linear(tau)
                    );
                }
                assert!((rows[1000][0].as_f64().unwrap() - 20.0).abs() < 1e-12);
            }
            other => panic!("unexpected command {other}"),
        }
    }
}

/// The fenced code blocks of a markdown text: (info string, body).
fn fenced_blocks(text: &str) -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    let mut open: Option<(String, String)> = None;
    for line in text.lines() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => open = Some((info.trim().to_string(), String::new())),
            (Some(_), Some("")) => blocks.push(open.take().unwrap()),
            (Some((_, body)), _) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "an unclosed code block");
    blocks
}

/// The text outside fenced code blocks.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

#[test]
fn the_front_page_runs_as_written() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        readme.lines().count() <= 200,
        "the front page is read in five minutes"
    );
    let blocks = fenced_blocks(&readme);
    // the two commands, and CI runs the second
    let first = blocks.iter().find(|b| b.0 == "sh").unwrap();
    let commands: Vec<&str> = first
        .1
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .collect();
    assert_eq!(
        commands,
        ["cargo run --release -- reproduce", "scripts/test.sh"]
    );
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "scripts/test.sh"));
    // which runs the Rust tests in check mode, then the Python package's
    let script = std::fs::read_to_string(root().join("scripts/test.sh")).unwrap();
    assert!(
        script
            .lines()
            .any(|l| l.trim() == "INSTA_UPDATE=no cargo test")
    );
    assert!(script.contains("-m pytest"));
    // the model file, and what derive and solve print for it, from its folder
    let tmp = tempfile::tempdir().unwrap();
    let model = blocks.iter().find(|b| b.0 == "toml").unwrap();
    std::fs::write(tmp.path().join("shaken.toml"), &model.1).unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(tmp.path())
            .output()
            .unwrap()
    };
    let mut printed = 0;
    for pair in blocks.windows(2) {
        let (command, output) = (&pair[0], &pair[1]);
        if command.0 != "sh" || !command.1.starts_with("pendula ") || output.0 != "text" {
            continue;
        }
        let args: Vec<&str> = command.1.split_whitespace().skip(1).collect();
        let o = run(&[&args[..], &["--out", "out.txt"]].concat());
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let got = std::fs::read_to_string(tmp.path().join("out.txt")).unwrap();
        assert_eq!(got, output.1, "README: what `{}` prints", command.1.trim());
        printed += 1;
    }
    assert_eq!(printed, 2, "derive and solve with their output");
    // a pin shows the page is current; what the pinned blocks say is
    // checked against the model by hand: the exact acceleration from the
    // positions (theta'' = (b omega^2 cos(omega t) cos(theta) - g
    // sin(theta))/l, scaled), and phi_2 from phi_0 = A cos(tau), A = 1/(Omega^2
    // - 1): the mu^-2 forcing is A^2 (3 - 2 Omega^2)/(6 (Omega^2 - 1)) cos^3(tau),
    // cos^3 = (3 cos(tau) + cos(3 tau))/4, each harmonic h over Omega^2 - h^2
    let line = |start: &str| -> String {
        let l = blocks
            .iter()
            .filter(|b| b.0 == "text")
            .flat_map(|b| b.1.lines())
            .find(|l| l.trim_start().starts_with(start))
            .unwrap_or_else(|| panic!("no line {start:?} in the README's output"));
        l.split_once(" = ").unwrap().1.to_string()
    };
    let (exact, phi2) = (line("phi_tt = "), line("phi_2 = "));
    let at = |text: &str, v: &[(&str, f64)]| -> f64 {
        let env = v.iter().map(|(k, x)| (k.to_string(), *x)).collect();
        pendula::expr::parse(text).unwrap().eval(&env).unwrap()
    };
    for (w, tau, phi, mu) in [(2.5f64, 0.3f64, 0.7f64, 20.0f64), (0.4, 2.1, -1.3, 5.0)] {
        let by_hand = tau.cos() * (phi / mu).cos() - mu * w * w * (phi / mu).sin();
        let got = at(
            &exact,
            &[("Omega", w), ("tau", tau), ("phi", phi), ("mu", mu)],
        );
        assert!(
            (got - by_hand).abs() < 1e-12,
            "{exact}: {got} against {by_hand}"
        );
        let (w2, c) = (w * w, (3.0 - 2.0 * w * w) / (6.0 * (w * w - 1.0).powi(3)));
        let by_hand = 0.75 * c / (w2 - 1.0) * tau.cos() + 0.25 * c / (w2 - 9.0) * (3.0 * tau).cos();
        let got = at(&phi2, &[("Omega", w), ("tau", tau)]);
        assert!(
            (got - by_hand).abs() < 1e-12 * by_hand.abs().max(1.0),
            "{phi2}: {got} against {by_hand}"
        );
    }
    // every command quoted in the prose runs (the model's folder as working folder)
    let text = prose(&readme);
    let quoted: Vec<String> = text
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|span| span.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|span| span.starts_with("pendula ") && span.contains("shaken.toml"))
        .collect();
    assert!(quoted.len() >= 4, "{quoted:?}");
    for c in &quoted {
        let args: Vec<&str> = c.split(' ').skip(1).collect();
        let o = run(&args);
        assert!(
            o.status.success(),
            "`{c}`: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // the printed phi_2, evaluated at Omega = 2 against the hand computation:
    // the mu^-2 forcing -phi_0^2 cos(tau)/2 + Omega^2 phi_0^3/6 with
    // phi_0 = A cos(tau), A = 1/3, over the operator -n^2 + Omega^2:
    // cos(tau): A^3 (3 - 2 Omega^2)/8 / 3 = -5/648; cos(3 tau): A^3 (3 - 2 Omega^2)/24 / (-5) = 1/648
    let o = run(&[
        "solve",
        "shaken.toml",
        "--order",
        "2",
        "--set",
        "Omega=2,mu=20",
        "--format",
        "json",
        "--out",
        "s.json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("s.json")).unwrap()).unwrap();
    let phi2 = &v["values"]["solutions"][0]["orders"][2]["harmonics"];
    let value = |kind: &str, n: u64| {
        phi2.as_array()
            .unwrap()
            .iter()
            .find(|h| h["kind"] == kind && h["n"] == n)
            .unwrap_or_else(|| panic!("{kind} {n} in {phi2}"))["value"]
            .as_f64()
            .unwrap()
    };
    assert!((value("cos", 1) + 5.0 / 648.0).abs() < 1e-14);
    assert!((value("cos", 3) - 1.0 / 648.0).abs() < 1e-14);
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

#[test]
fn every_relative_link_in_the_documents_resolves() {
    let mut files = vec![
        root().join("README.md"),
        root().join("derivations/README.md"),
        root().join("derivations/paper/README.md"),
    ];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    let anchors = |file: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(file).unwrap();
        prose(&text)
            .lines()
            .filter_map(|l| {
                l.trim_start_matches('#')
                    .strip_prefix(' ')
                    .filter(|_| l.starts_with('#'))
            })
            .map(anchor)
            .collect()
    };
    let mut links = 0;
    for file in &files {
        let text = prose(&std::fs::read_to_string(file).unwrap());
        for piece in text.split("](").skip(1) {
            let target = piece.split(')').next().unwrap();
            if target.starts_with("http://") || target.starts_with("https://") {
                continue;
            }
            let (path, fragment) = target.split_once('#').unwrap_or((target, ""));
            let resolved = if path.is_empty() {
                file.clone()
            } else {
                file.parent().unwrap().join(path)
            };
            assert!(
                resolved.exists(),
                "{}: the link ({target}) leads nowhere",
                file.display()
            );
            if !fragment.is_empty() {
                assert!(
                    anchors(&resolved).iter().any(|a| a == fragment),
                    "{}: no heading #{fragment} in {}",
                    file.display(),
                    resolved.display()
                );
            }
            links += 1;
        }
    }
    assert!(links >= 15, "only {links} links found");
}

/// The label check of `reproduce`'s figures fails for the axis the old
/// true-scale panel had: `-10.000` and `-8.000` at 9.68 px, 43 px apart
/// (0.9 em between them), and passes at 60 px.
#[test]
fn the_label_check_catches_labels_that_run_into_each_other() {
    let axis = |step: f64| {
        let text = |x: f64, s: &str| {
            format!(
                r#"<text x="{x}" y="500" dy="0.76em" text-anchor="middle" font-family="sans-serif" font-size="9.67741935483871">{s}</text>"#
            )
        };
        format!(
            "<svg>{}{}</svg>",
            text(100.0, "-10.000"),
            text(100.0 + step, "-8.000")
        )
    };
    assert_eq!(labels::overlaps(&axis(43.0)).len(), 1);
    assert!(labels::overlaps(&axis(60.0)).is_empty());
}
