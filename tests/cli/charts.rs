//! What a chart takes beyond a grid: a start given as expressions of the
//! parameters, filters, Newton's tolerance; and the resonant denominators
//! of the series it records and draws.

use super::{assert_follows_schema, json_document, pendula};
use std::path::Path;

/// Model 1 at μ = 5: the header records the series' resonant denominators,
/// Ω² − n² for n = 1 … 4 (the order-3 series: harmonics up to 4), and
/// the filter given; every cell is `filtered` exactly where its orbit has a
/// state component of modulus ≥ μ/10, as the filter says; the figure marks
/// the zeros inside the sweep (Ω = 1 and 2) and no other.
#[test]
fn a_chart_records_its_filters_and_marks_the_resonances_of_the_series() {
    let tmp = tempfile::tempdir().unwrap();
    let (json, svg) = (tmp.path().join("c.json"), tmp.path().join("c.svg"));
    let o = pendula(&[
        "chart",
        "derivations/elliptic_pendulum.toml",
        "--x",
        "Omega=0.7:2.3:9",
        "--y",
        "nu=0:2:3",
        "--set",
        "mu=5",
        "--initial",
        "0,1/(Omega^2 - 1)",
        "--max-state",
        "mu/10",
        "--out",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_follows_schema("chart.schema.json", &v);
    let header = &v["header"];
    let denominators: Vec<&str> = header["resonances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["denominator"].as_str().unwrap())
        .collect();
    let want: Vec<String> = (1..=4).map(|n| format!("Omega^2 - {}", n * n)).collect();
    assert_eq!(denominators, want);
    assert_eq!(
        header["filters"],
        serde_json::json!([{"max_state": "mu/10"}])
    );
    assert_eq!(
        header["fixed"],
        serde_json::json!([{"name": "mu", "value": 5.0}])
    );
    let mut filtered = 0;
    for c in v["cells"].as_array().unwrap() {
        let state: Vec<f64> = c["state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        if c["class"] == "failed" {
            assert!(state.is_empty());
            continue;
        }
        let beyond = state.iter().any(|y| y.abs() >= 0.5);
        assert_eq!(c["class"] == "filtered", beyond, "{c}");
        filtered += beyond as usize;
    }
    assert!(filtered > 0, "the filter left out no cell");
    let figure = std::fs::read_to_string(&svg).unwrap();
    for (label, drawn) in [
        ("Omega^2 - 1 = 0", true),
        ("Omega^2 - 4 = 0", true),
        ("Omega^2 - 9 = 0", false),
        ("Omega^2 - 16 = 0", false),
    ] {
        assert_eq!(figure.contains(label), drawn, "{label}");
    }
    assert!(figure.contains("left out: a state component beyond"));
}

/// `--initial` as expressions of the parameters is the state they evaluate
/// to: `stability` from 0,1/(Omega^2 - 1) at Ω = 2.5 writes the document it
/// writes from 0,0.19047619047619047 (= 1/5.25).
#[test]
fn an_initial_state_of_expressions_is_the_state_they_evaluate_to() {
    let run = |initial: &str| {
        json_document(&[
            "stability",
            "derivations/elliptic_pendulum.toml",
            "--set",
            "Omega=2.5,nu=1,mu=5",
            "--initial",
            initial,
            "--format",
            "json",
        ])
    };
    assert_eq!(1.0 / 5.25, 0.19047619047619047);
    assert_eq!(run("0,1/(Omega^2 - 1)"), run("0,0.19047619047619047"));
}

/// `--rtol` loosens the shooting: at rtol 1e-8 each cell's modulus is the
/// one at the default 1e-12 to within 3.5e-8 relative (the integration error
/// of the monodromy matrix: measured 2026-12-23 at most 3.5e-9, 10 times
/// that), it differs somewhere (the option reaches the integration), and
/// the class is the same away from |λ| = 1.
#[test]
fn a_looser_rtol_gives_the_same_chart_to_its_tolerance() {
    let run = |extra: &[&str]| {
        let args = [
            "chart",
            "derivations/mathieu.toml",
            "--x",
            "a=-0.5:1.5:9",
            "--set",
            "q=0.6",
            "--initial",
            "zero",
        ];
        json_document(&[&args[..], extra].concat())["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| (c["class"].clone(), c["max_modulus"].as_f64().unwrap()))
            .collect::<Vec<_>>()
    };
    let (fine, loose) = (run(&[]), run(&["--rtol", "1e-8"]));
    assert_eq!(fine.len(), 9);
    let largest = fine
        .iter()
        .zip(&loose)
        .map(|(a, b)| (a.1 - b.1).abs() / a.1)
        .fold(0.0, f64::max);
    assert!(largest > 1e-12, "--rtol changed nothing: {largest:e}");
    for (a, b) in fine.iter().zip(&loose) {
        assert!((a.1 - b.1).abs() < 3.5e-8 * a.1, "{a:?} vs {b:?}");
        // away from a boundary (|lambda| not within 1e-4 of 1) the class is the same
        if (a.1 - 1.0).abs() > 1e-4 {
            assert_eq!(a.0, b.0);
        }
    }
}

/// A model nobody bundled (the Mathieu copy in `benches/models/`) charts on
/// its portable form: by the tapes' machine code, and with
/// `PENDULA_INTERPRET` set by their interpreter; the two CSV files are the
/// same bytes (every cell's class, start, modulus and state), and the chart
/// has stable and unstable cells, so that a difference would show.
#[test]
fn a_users_chart_by_machine_code_is_the_interpreted_chart_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let chart = |out: &std::path::Path, interpret: bool| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_pendula"));
        c.args([
            "chart",
            "benches/models/mathieu.toml",
            "--x",
            "a=-1:6:8",
            "--y",
            "q=0.25:2:4",
            "--initial",
            "zero",
            "--format",
            "csv",
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(super::root());
        if interpret {
            c.env("PENDULA_INTERPRET", "1");
        } else {
            c.env_remove("PENDULA_INTERPRET");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let native = chart(&tmp.path().join("native.csv"), false);
    let interpreted = chart(&tmp.path().join("interpreted.csv"), true);
    assert_eq!(native, interpreted);
    let rows: Vec<&str> = native.lines().skip(1).collect();
    assert_eq!(rows.len(), 32, "{native}");
    for class in [",stable,", ",unstable,"] {
        assert!(
            rows.iter().any(|r| r.contains(class)),
            "no {class} cell: {native}"
        );
    }
}

/// `pendula chart` as a user runs it: JSON with its header, the same cells
/// as CSV, the same bytes on one thread and on two (the result does not
/// depend on scheduling), a figure, and exit code 3 with nothing written
/// where no cell has an orbit.
#[test]
fn chart_writes_the_same_cells_on_any_number_of_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "chart",
        "derivations/mathieu.toml",
        "--x",
        "a=-0.5:1.5:9",
        "--y",
        "q=0.2:1:3",
        "--initial",
        "zero",
    ];
    let run = |extra: &[&str], out: &Path| {
        let o = pendula(&[&args[..], extra, &["--out", out.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let plot = tmp.path().join("chart.png");
    let one = run(
        &["--threads", "1", "--plot", plot.to_str().unwrap()],
        &tmp.path().join("1.json"),
    );
    let two = run(&["--threads", "2"], &tmp.path().join("2.json"));
    assert_eq!(one, two, "one thread and two give the same document");
    let png = std::fs::read(&plot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 5000);
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_follows_schema("chart.schema.json", &v);
    let header = &v["header"];
    assert_eq!(header["model"], "mathieu");
    assert!(
        header["command"]
            .as_str()
            .unwrap()
            .starts_with("pendula chart derivations/mathieu.toml --x a=-0.5:1.5:9 --y q=0.2:1:3")
    );
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 27);
    // the unforced equation's orbit is rest; at a = -0.5 it is unstable, at
    // a = 0.5, q = 0.2 (between a0 and b1) stable
    assert_eq!(cells[0]["class"], "unstable");
    assert_eq!(cells[4]["class"], "stable");
    assert_eq!(cells[4]["state"], serde_json::json!([0.0, 0.0]));
    let csv = run(&["--format", "csv"], &tmp.path().join("c.csv"));
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("a,q,max_modulus,class,start,w,w_t"));
    for (line, cell) in lines.zip(cells) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[3], cell["class"].as_str().unwrap());
        let m: f64 = f[2].parse().unwrap();
        assert_eq!(m, cell["max_modulus"].as_f64().unwrap());
    }
    // a one-parameter sweep: no y in the cells, its figure |lambda|max against a
    let svg = tmp.path().join("sweep.svg");
    let sweep: serde_json::Value = serde_json::from_str(&run(
        &["--plot", svg.to_str().unwrap()][..],
        &tmp.path().join("s.json"),
    ))
    .unwrap();
    assert_eq!(sweep["cells"].as_array().unwrap().len(), 27);
    let o = pendula(&[
        "chart",
        "derivations/mathieu.toml",
        "--x",
        "a=-0.5:1.5:5",
        "--set",
        "q=0.2",
        "--plot",
        svg.to_str().unwrap(),
        "--out",
        tmp.path().join("one.json").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let one_d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("one.json")).unwrap())
            .unwrap();
    assert!(
        one_d["cells"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c.get("y").is_none())
    );
    assert!(one_d["header"]["grid"].get("y").is_none());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("<svg") && text.contains("largest Floquet modulus"),
        "sweep figure"
    );
    // no orbit anywhere: from a state far out Newton fails at every cell
    let out = tmp.path().join("none.json");
    let o = pendula(&[
        "chart",
        "derivations/damped_duffing.toml",
        "--x",
        "Omega=0.5:1.5:3",
        "--set",
        "delta=0.2,beta3=1,f=1,mu=1",
        "--initial",
        "1e8,0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no cell of the chart has an orbit (3 cells failed)"),
        "{err}"
    );
}
