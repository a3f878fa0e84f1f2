//! `pendula continue --curve`: a curve of bifurcations in two parameters as
//! a user runs it, from another folder, its CSV, JSON and figure; the
//! refusals, one line each, exit 2, nothing written. (The curves' numbers
//! against independent values: tests/pipeline/curves.rs.)

use super::{expect_error, json_document, root};

/// The damped Mathieu oscillator's first tongue at c = 0.05 from ε = 0.3
/// down to its tip and back, run from a temporary folder: the CSV has the
/// two parameters, the period 2π, the test columns and a `turn` row at the
/// tip, whose ε is the pumping threshold c to 2 % and whose δ is 1/4 to
/// 1e-2; every row's δ lies within the closed form's first-order tongue
/// edges 1/4 ± √(ε² − c²)/2 to 0.15 ε²; the PNG is written.
#[test]
fn damped_mathieu_tongue_as_csv_and_figure_from_another_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let model = root().join("derivations/damped_mathieu.toml");
    let out = tmp.path().join("tongue.csv");
    let png = tmp.path().join("tongue.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_pendula"))
        .args(["continue", model.to_str().unwrap(), "--curve", "PD"])
        .args([
            "--vary",
            "delta=0:0.6",
            "--vary",
            "eps=0.3:0",
            "--set",
            "c=0.05",
        ])
        .args(["--format", "csv", "--out", out.to_str().unwrap()])
        .args(["--plot", png.to_str().unwrap()])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "curve,delta,eps,period,test_LPPD,test_R2,test_turn,torus,tag,x,x_t"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 20);
    let c = 0.05;
    let mut tips = 0;
    for r in &rows {
        let (d, e, t): (f64, f64, f64) = (
            r[1].parse().unwrap(),
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
        );
        assert!((t - std::f64::consts::TAU).abs() < 1e-12);
        if r[8] == "turn" {
            tips += 1;
            assert!(
                (e / c - 1.0).abs() < 0.02 && (d - 0.25).abs() < 1e-2,
                "tip {d} {e}"
            );
        } else if e > 1.5 * c {
            let gap = (d - 0.25).abs() - (e * e - c * c).sqrt() / 2.0;
            assert!(gap.abs() < 0.15 * e * e, "{d} {e}");
        }
    }
    assert_eq!(tips, 1);
}

/// The forced van der Pol oscillator's torus curve as JSON: one curve, its
/// header naming the condition and both parameters, the tests R1–R4 and
/// turn, the two 1:1 points where it turns into a neutral saddle's curve
/// (`torus` false between them, true outside), the document complete.
#[test]
fn forced_van_der_pol_torus_curve_document() {
    let doc = json_document(&[
        "continue",
        "derivations/forced_van_der_pol.toml",
        "--curve",
        "NS",
        "--vary",
        "w=0.89:1.09",
        "--vary",
        "F=0.15:0.05",
        "--set",
        "eps=0.1",
    ]);
    assert_eq!(doc["header"]["condition"], "NS");
    assert_eq!(doc["header"]["first"]["name"], "w");
    assert_eq!(doc["header"]["second"]["name"], "F");
    assert_eq!(doc["complete"], true);
    let curves = doc["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 1);
    let tests: Vec<&str> = curves[0]["tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert_eq!(tests, ["R1", "R2", "R3", "R4", "turn"]);
    let points = curves[0]["points"].as_array().unwrap();
    let tagged: Vec<&str> = points
        .iter()
        .map(|p| p["tag"].as_str().unwrap())
        .filter(|t| !t.is_empty())
        .collect();
    assert_eq!(tagged, ["R1", "turn", "R1"]);
    let mut inside = false;
    for p in points {
        if p["tag"] == "R1" {
            inside = !inside;
        } else if p["tag"] == "" {
            assert_eq!(p["torus"], !inside, "{p}");
        }
    }
}

/// Mathieu's first three multiplier +1 curves of rest in one run (`--from
/// 1,2,3`): three curves in order a₀ < b₂ < a₂ at every q they share, each
/// reaching q = 2.
#[test]
fn mathieu_curves_from_several_starts() {
    let doc = json_document(&[
        "continue",
        "derivations/mathieu.toml",
        "--curve",
        "fold",
        "--from",
        "1,2,3",
        "--vary",
        "a=-4:8",
        "--vary",
        "q=0.5:2",
    ]);
    let curves = doc["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    let last: Vec<f64> = curves
        .iter()
        .map(|c| {
            assert_eq!(c["rest"], true);
            assert_eq!(c["complete"], true);
            let p = c["points"].as_array().unwrap().last().unwrap();
            assert!((p["second"].as_f64().unwrap() - 2.0).abs() < 1e-12);
            p["first"].as_f64().unwrap()
        })
        .collect();
    assert!(last[0] < last[1] && last[1] < last[2], "{last:?}");
}

/// Each refusal: one line on stderr naming the option, exit 2, nothing
/// written. One --vary with --curve, a varied name also set, a start that
/// is not there (the third doubling of a tongue that has two; a fold on a
/// response that has none), NS on a volume-preserving model, one name
/// varied twice, a point numbered 0, two --vary without --curve.
#[test]
fn curve_refusals_name_the_option() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never.json");
    let tongue = "continue derivations/damped_mathieu.toml --curve PD --vary delta=0:0.6";
    let cases = [
        (
            format!("{tongue} --set c=0.05"),
            "--vary: given 1 time(s): a curve needs two parameters, --vary A=FROM:TO --vary B=FROM:TO".to_string(),
        ),
        (
            format!("{tongue} --vary eps=0.3:0 --set c=0.05,eps=1"),
            "--set: 'eps' is varied by --vary: it cannot be set too".into(),
        ),
        (
            format!("{tongue} --vary eps=0.3:0 --set c=0.05 --from 3"),
            "--from: derivations/damped_mathieu.toml: rest has 2 PD point(s) with delta in [0, 0.6] at eps = 0.3 (1000 samples of its condition), so no point number 3: a wider interval of the first parameter, or another value of the second's FROM, may cross a period doubling".into(),
        ),
        (
            "continue derivations/mathieu.toml --curve NS --vary a=0:2 --vary q=0.5:1".into(),
            "--curve: derivations/mathieu.toml: the orbits at q = 0.5 preserve volume (det M = 1): their multipliers stay on the unit circle or leave it in pairs where two collide (Krein), so there is no Neimark-Sacker curve; a model with dissipation has one".into(),
        ),
        (
            "continue derivations/forced_duffing.toml --curve fold --vary w=0.9:1.3 --vary F=0.003:0.02 --set c=0.02,gamma=1".into(),
            "--from: derivations/forced_duffing.toml: the branch in w from 0.9 to 1.3 at F = 0.003 has 0 fold point(s), so no point number 1 (it reached w = 1.3; its points: none tagged): a wider interval of the first parameter, or another value of the second's FROM, may cross a fold".into(),
        ),
        (
            format!("{tongue} --vary delta=0.3:0 --set c=0.05"),
            "--vary: 'delta' is varied twice: a curve needs two parameters".into(),
        ),
        (
            format!("{tongue} --vary eps=0.3:0 --set c=0.05 --from 0"),
            "--from: '0' is not a point's number: K[,K...], counted from 1 along the first parameter".into(),
        ),
        (
            "continue derivations/damped_mathieu.toml --vary delta=0:0.6 --vary eps=0.3:0 --set c=0.05".into(),
            "--vary: given 2 times: a branch varies one parameter (two go with --curve)".into(),
        ),
    ];
    for (command, message) in cases {
        let mut args: Vec<&str> = command.split(' ').collect();
        args.extend(["--out", out.to_str().unwrap()]);
        expect_error(&args, &message, &out);
    }
}

/// `--over`: the tongue drawn over the chart of the same plane, read from
/// its JSON document (a PNG written); a chart over other parameters
/// refused, one line, exit 2, neither the document nor the figure written.
#[test]
fn curves_drawn_over_a_chart_of_their_plane() {
    let tmp = tempfile::tempdir().unwrap();
    let path = |name: &str| tmp.path().join(name).to_str().unwrap().to_string();
    let (chart, other) = (path("chart.json"), path("other.json"));
    let mathieu = "derivations/damped_mathieu.toml";
    for (file, y) in [(&chart, "eps=0.02:0.3:8"), (&other, "c=0.01:0.1:3")] {
        let set = if y.starts_with("eps") {
            "c=0.05"
        } else {
            "eps=0.2"
        };
        let o = super::pendula(&[
            "chart",
            mathieu,
            "--x",
            "delta=0:0.6:13",
            "--y",
            y,
            "--set",
            set,
            "--initial",
            "zero",
            "--format",
            "json",
            "--out",
            file,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (png, out) = (path("over.png"), path("curve.json"));
    let curve = |over: &str, png: &str| {
        vec![
            "continue",
            mathieu,
            "--curve",
            "PD",
            "--vary",
            "delta=0:0.6",
            "--vary",
            "eps=0.3:0",
            "--set",
            "c=0.05",
            "--over",
            over,
            "--plot",
            png,
            "--out",
            &out,
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<String>>()
    };
    let args = curve(&chart, &png);
    let o = super::pendula(&args.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    std::fs::remove_file(&out).unwrap();
    let refused = path("refused.png");
    let args = curve(&other, &refused);
    expect_error(
        &args.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &format!("--over: {other}: the chart is over (delta, c), the curves over (delta, eps)"),
        std::path::Path::new(&out),
    );
    assert!(!std::path::Path::new(&refused).exists());
}
