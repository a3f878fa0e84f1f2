//! `pendula reproduce`, `tables` and `generate`: the paper's outputs from
//! any folder, byte for byte again; bad inputs refused before anything is
//! written.

use super::*;

#[test]
fn reproduce_from_another_folder_writes_tables_figures_latex_and_an_index_byte_for_byte_again() {
    // run from a folder outside the checkout, with a relative --out: the
    // bundled models and data are found from the executable
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(["reproduce", "--out", "report"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(walk(&out).len() > 70, "only {} files", walk(&out).len());
    for f in [
        "report.md",
        "tables.md",
        "tables.csv",
        "latex/elliptic_pendulum.exact.tex",
        "latex/spring_body_ellipse.exact.tex",
        "audit/elliptic_pendulum.md",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let figures = [
        "case1",
        "case2",
        "case3",
        "case4",
        "case5",
        "convergence",
        "stability",
        "backbone_pendulum",
        "response_weak_duffing",
    ];
    for stem in figures {
        let png = std::fs::read(out.join(format!("figures/{stem}.png"))).unwrap();
        assert!(
            png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000,
            "{stem}.png"
        );
        let svg = std::fs::read_to_string(out.join(format!("figures/{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("dimensionless"),
            "{stem}.svg"
        );
    }
    // model 2: the four cases, the chart, and the drawings of both models
    for stem in [
        "model2_case1",
        "model2_case2",
        "model2_case3",
        "model2_case4",
        "model2_stability",
        "motion_model1",
        "motion_model2",
    ] {
        let png = std::fs::read(out.join(format!("figures/{stem}.png"))).unwrap();
        assert!(
            png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000,
            "{stem}.png"
        );
        let svg = std::fs::read_to_string(out.join(format!("figures/{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("Model"), "{stem}.svg");
    }
    // no label of any figure runs into another, and labels were read: a
    // title, axis descriptions and ticks at least (none parsed would pass
    // the overlap check with nothing checked)
    let mut checked = 0;
    for f in walk(&out) {
        if f.extension().is_some_and(|e| e == "svg") {
            let svg = std::fs::read_to_string(&f).unwrap();
            let read = labels::boxes(&svg).len();
            assert!(read >= 8, "{}: {read} labels read", f.display());
            checked += 1;
            let clashes = labels::overlaps(&svg);
            assert!(clashes.is_empty(), "{}: {clashes:?}", f.display());
        }
    }
    assert!(checked >= 17, "{checked} figures checked");
    for k in 1..=4 {
        let csv = std::fs::read_to_string(out.join(format!("figures/model2_case{k}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 3 + 18, "{header:?}");
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 2 * 801, "two values of mu, 801 samples each");
        for r in &rows {
            for v in r.split(',').skip(1) {
                assert!(v.parse::<f64>().unwrap().is_finite(), "{r}");
            }
        }
    }
    let index = std::fs::read_to_string(out.join("report.md")).unwrap();

    assert!(index.contains("## Findings") && index.contains("figures/stability.png"));
    assert!(index.contains("## Model 2") && index.contains("figures/model2_stability.png"));
    assert!(
        index.contains("Case (iv) (a = 0), μ = 20: Θ = Φ = 0 holds"),
        "the check of case (iv) is in the findings"
    );
    for f in [
        "solutions/spring_body_ellipse.exact.b2.txt",
        "solutions/spring_body_ellipse.exact.b2.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // the convergence slopes reported are those of the method: −(N + 1) for
    // N = 0..=4, each to 0.05 (a slope of −N, the order before, fails)
    for n in 0..=4 {
        let needle = format!("N = {n}: ");
        let at = index
            .find(&needle)
            .unwrap_or_else(|| panic!("{needle} not in the findings"));
        let slope: f64 = index[at + needle.len()..]
            .split([',', ' ', ')'])
            .next()
            .unwrap()
            .parse()
            .unwrap_or_else(|e| panic!("the slope after '{needle}': {e}"));
        assert!(
            (slope + (n as f64 + 1.0)).abs() < 0.05,
            "N = {n}: slope {slope}, not -{}",
            n + 1
        );
    }
    // beyond the paper: the pendulum's Lindstedt series approach its
    // numerical backbone as the order rises (theta_0 <= 1)
    let at = index
        .find("largest relative error against the orbits is ")
        .expect("the backbone's paragraph");
    let errors: Vec<f64> = index[at..]
        .split(" is ")
        .nth(1)
        .unwrap()
        .split(';')
        .next()
        .unwrap()
        .split(", ")
        .map(|e| e.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(errors.len(), 3, "{errors:?}");
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2] && errors[2] < 1e-6,
        "{errors:?}"
    );
    // nothing half-written is left behind
    let leftovers: Vec<_> = walk(&out).into_iter().filter(|p| is_temporary(p)).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // the whole output again, from the checkout with an absolute --out: the
    // same files, byte for byte (the README's claim of determinism)
    let again = tmp.path().join("again");
    let o = pendula(&["reproduce", "--out", again.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (fa, fb) = (walk(&out), walk(&again));
    let names = |files: &[PathBuf], base: &Path| -> Vec<PathBuf> {
        files
            .iter()
            .map(|p| p.strip_prefix(base).unwrap().to_path_buf())
            .collect()
    };
    assert_eq!(names(&fa, &out), names(&fb, &again));
    for (x, y) in fa.iter().zip(&fb) {
        assert!(
            std::fs::read(x).unwrap() == std::fs::read(y).unwrap(),
            "{} differs between two runs",
            x.strip_prefix(&out).unwrap().display()
        );
    }
}

#[test]
fn reproduce_names_a_bad_value_in_the_cases_file_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let models = tmp.path().join("models");
    std::fs::create_dir_all(models.join("paper")).unwrap();
    std::fs::copy(
        root().join("derivations/spring_body_ellipse.toml"),
        models.join("spring_body_ellipse.toml"),
    )
    .unwrap();
    let cases = std::fs::read_to_string(root().join("derivations/paper/cases_model2.toml"))
        .unwrap()
        .replace(
            "values = { a = 0.1, b = 0.2 }",
            "values = { a = 0.1, bb = 0.2 }",
        );
    std::fs::write(models.join("paper/cases_model2.toml"), &cases).unwrap();
    let line = cases.lines().position(|l| l.contains("bb = 0.2")).unwrap() + 1;
    let out = tmp.path().join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
        .arg("reproduce")
        .arg("--derivations")
        .arg(&models)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("pendula:") && !l.contains("waiting for it"))
        .collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains(&format!("cases_model2.toml:{line}:"))
            && lines[0].contains("cases.list[2].values")
            && lines[0].contains("'bb' is not a scaled parameter"),
        "{}",
        lines[0]
    );
    assert!(!out.exists() || walk(&out).is_empty(), "nothing written");
}

/// A folder with two small bundled models (no paper model: a quick `reproduce`).
pub(crate) fn small_model_folder(tmp: &Path) -> PathBuf {
    let models = tmp.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for m in ["simple_pendulum", "coupled_oscillators"] {
        std::fs::copy(
            root().join(format!("derivations/{m}.toml")),
            models.join(format!("{m}.toml")),
        )
        .unwrap();
    }
    models
}

#[test]
fn reproduce_of_a_folder_without_the_paper_says_why_and_repeats_itself() {
    // two runs over a small model directory give byte-identical files (the
    // whole bundled output is compared in reproduce_from_another_folder_…)
    let tmp = tempfile::tempdir().unwrap();
    let models = small_model_folder(tmp.path());
    let run = |name: &str| {
        let out = tmp.path().join(name);
        let o = pendula(&[
            "reproduce",
            "--derivations",
            models.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (a, b) = (run("a"), run("b"));
    // no section is dropped silently: without model 1 the report says why
    let index = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(
        index.contains("holds no `elliptic_pendulum.toml` (the paper's model 1)"),
        "{index}"
    );
    let (fa, fb) = (walk(&a), walk(&b));
    assert_eq!(fa.len(), fb.len());
    assert!(fa.len() > 5);
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.strip_prefix(&a).unwrap(), y.strip_prefix(&b).unwrap());
        assert_eq!(
            std::fs::read(x).unwrap(),
            std::fs::read(y).unwrap(),
            "{}",
            x.display()
        );
    }
}

#[test]
fn tables_and_generate_work_from_another_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_pendula"))
            .args(args)
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    run(&["tables", "--format", "csv", "--out", "t.csv"]);
    let rows = std::fs::read_to_string(tmp.path().join("t.csv")).unwrap();
    assert_eq!(
        rows.lines().count(),
        1 + 67,
        "a header and the 67 printed rows"
    );
    // the README's finding: none of the 67 printed values reproduces to its
    // printed digits, by any of the five computations
    run(&["tables", "--format", "json", "--out", "t.json"]);
    let text = std::fs::read_to_string(tmp.path().join("t.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 67);
    let data = std::fs::read_to_string(root().join("data/paper_tables.csv")).unwrap();
    let printed: Vec<Vec<&str>> = data
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let digits = |s: &str| s.split_once('.').map_or(0, |(_, d)| d.len() as i32);
    let agrees =
        |x: f64, s: &str| (x - s.parse::<f64>().unwrap()).abs() <= 0.5 * 10f64.powi(-digits(s));
    let mut reproduced = 0;
    for (r, p) in rows.iter().zip(&printed) {
        for (key, column) in [
            ("analytic", 4),
            ("analytic_exact", 4),
            ("numeric", 5),
            ("numeric_exact", 5),
            ("rk4", 5),
        ] {
            reproduced += usize::from(agrees(r[key].as_f64().unwrap(), p[column]));
        }
    }
    assert_eq!(reproduced, 0, "{reproduced} printed values reproduce");
    // generate into a folder of ours: the modules equal the bundled ones
    run(&["generate", "--out", "gen"]);
    let bundled = walk(&root().join("src/generated"));
    assert!(bundled.len() >= 12);
    for f in &bundled {
        let name = f.file_name().unwrap();
        assert_eq!(
            std::fs::read_to_string(tmp.path().join("gen").join(name)).unwrap(),
            std::fs::read_to_string(f).unwrap(),
            "{} is stale or differs",
            name.to_string_lossy()
        );
    }
}

#[test]
fn tables_refuse_a_stale_generated_module_and_write_nothing() {
    // a copy of the bundled models with model 1's file edited after
    // `pendula generate`: the tables (on all cores, generated code only) stop
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("derivations");
    std::fs::create_dir(&dir).unwrap();
    for e in std::fs::read_dir(root().join("derivations")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let file = dir.join("elliptic_pendulum.toml");
    let text = std::fs::read_to_string(&file).unwrap() + "\n# edited\n";
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("t.md");
    let args = [
        "tables",
        "--derivations",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = pendula(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("is stale: run `pendula generate` and rebuild"),
        "{stderr}"
    );
    assert!(!out.exists());
}
